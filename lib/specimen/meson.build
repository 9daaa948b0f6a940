# sources of lib/specimen
