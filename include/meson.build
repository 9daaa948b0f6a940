subdir('asphaltdem')
