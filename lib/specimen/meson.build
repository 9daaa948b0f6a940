# sources of lib/specimen
adem_sources += files('gradation.c', 'shape.c', 'geom.c', 'pack.c', 'mastic.c', 'specimen.c',
                      'specimen_h5.c', 'compact.c', 'plane.c', 'bonds.c', 'aperture.c', 'slice.c')
