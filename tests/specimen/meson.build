test_sources += files('test_specimen.c', 'test_specimen_bonds.c')
check_suites += [['specimen', 'validation', 600],
                 ['specimen_bonds', 'unit', 120]]
# the specimen file: round trips bit for bit (box, section, plane section, a schema 1 file),
# its layout and XDMF, and 31 hostile files (each an error naming adem_specimen_load, never a
# crash; run under ASan); unit.
test_sources += files('test_specimen_h5.c')
check_suites += [['specimen_h5', 'unit', 120]]
