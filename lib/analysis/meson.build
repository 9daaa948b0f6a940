# sources of lib/analysis
