/* Small HDF5 helpers shared by the library's writers and readers (lib/io, lib/specimen). */
#ifndef ADEM_IO_H5UTIL_H
#define ADEM_IO_H5UTIL_H

#include <hdf5.h>
#include <stddef.h>

/* HDF5 prints its own error stack by default; the library reports through adem_fail, so the
 * printing is switched off for the duration of a call and restored afterwards. */
typedef struct adem_h5_quiet {
    H5E_auto2_t fn;
    void *data;
} adem_h5_quiet;

void adem_h5_quiet_begin(adem_h5_quiet *q);
void adem_h5_quiet_end(const adem_h5_quiet *q);

/* Attribute `name` of `loc`: `n` values (n = 0: a scalar) stored as ftype, given as mtype.
 * These return 0, or -1 on failure. */
int adem_h5_write_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int n,
                       const void *data);

/* A scalar attribute: adem_h5_write_attr with n = 0. */
int adem_h5_write_num_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype, const void *v);

/* A fixed-length, NUL-terminated string attribute. */
int adem_h5_write_string_attr(hid_t loc, const char *name, const char *value);

/* A dataset of `rows` x `cols` values (cols = 0: 1-D), extensible in rows, chunked by at most
 * `chunk_rows` rows, shuffled and deflated at `level` (0: neither), Fletcher-32 checksummed if
 * `checksum`, created with the link creation properties `lcpl` (H5P_DEFAULT for none) and given
 * a `units` attribute unless units is NULL. */
int adem_h5_write_chunked(hid_t loc, const char *name, hid_t lcpl, hid_t ftype, hid_t mtype,
                          size_t rows, size_t cols, size_t chunk_rows, int level, int checksum,
                          const char *units, const void *data);

#endif
