# sources of lib/io: crash-safe writes, the flat state sets of checkpoints
adem_sources += files('atomic.c', 'ckset.c')
