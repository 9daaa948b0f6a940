adem_sources += files('status.c', 'pairmap.c', 'split.c')
