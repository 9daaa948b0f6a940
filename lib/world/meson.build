adem_sources += files('store.c', 'world.c', 'clump_mass.c', 'step.c', 'world_ckpt.c',
                     'contact_state.c', 'state_copy.c')
