# sources of lib/io: crash-safe writes
adem_sources += files('atomic.c')
