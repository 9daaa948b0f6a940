# sources of lib/io: crash-safe writes, checkpoint/restart, snapshots for viewing
adem_sources += files('atomic.c', 'checkpoint.c', 'ckset.c', 'h5util.c', 'snapshot.c', 'xdmf.c')
