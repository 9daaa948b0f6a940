adem_sources += files('model.c', 'linear.c', 'burgers.c')
