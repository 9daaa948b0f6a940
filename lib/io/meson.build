# sources of lib/io: crash-safe writes, checkpoint/restart
adem_sources += files('atomic.c', 'checkpoint.c', 'ckset.c')
