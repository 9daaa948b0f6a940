/* Small HDF5 helpers shared by the library's writers and readers (h5util.h). */
#include "io/h5util.h"

#include <string.h>

void adem_h5_quiet_begin(adem_h5_quiet *q)
{
    H5Eget_auto2(H5E_DEFAULT, &q->fn, &q->data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

void adem_h5_quiet_end(const adem_h5_quiet *q) { H5Eset_auto2(H5E_DEFAULT, q->fn, q->data); }

int adem_h5_write_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int n,
                       const void *data)
{
    hsize_t dim = (hsize_t)n;
    hid_t sp = n == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, NULL);
    if (sp < 0) return -1;
    hid_t a = H5Acreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT);
    int bad = a < 0 || H5Awrite(a, mtype, data) < 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return bad ? -1 : 0;
}

int adem_h5_write_num_attr(hid_t loc, const char *name, hid_t ftype, hid_t mtype, const void *v)
{
    return adem_h5_write_attr(loc, name, ftype, mtype, 0, v);
}

int adem_h5_write_string_attr(hid_t loc, const char *name, const char *value)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return -1;
    int bad = H5Tset_size(t, strlen(value) + 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0 ||
              adem_h5_write_attr(loc, name, t, t, 0, value) < 0;
    H5Tclose(t);
    return bad ? -1 : 0;
}

int adem_h5_write_chunked(hid_t loc, const char *name, hid_t lcpl, hid_t ftype, hid_t mtype,
                          size_t rows, size_t cols, size_t chunk_rows, int level, int checksum,
                          const char *units, const void *data)
{
    hsize_t dim[2] = {rows, cols}, maxd[2] = {H5S_UNLIMITED, cols};
    size_t crow = rows < 1 ? 1 : rows > chunk_rows ? chunk_rows : rows;
    hsize_t chunk[2] = {crow, cols};
    int rank = cols ? 2 : 1;
    hid_t sp = H5Screate_simple(rank, dim, maxd), dcpl = H5Pcreate(H5P_DATASET_CREATE);
    int bad = sp < 0 || dcpl < 0 || H5Pset_chunk(dcpl, rank, chunk) < 0;
    if (!bad && level > 0)
        bad = H5Pset_shuffle(dcpl) < 0 || H5Pset_deflate(dcpl, (unsigned)level) < 0;
    if (!bad && checksum) bad = H5Pset_fletcher32(dcpl) < 0;
    hid_t ds = bad ? -1 : H5Dcreate2(loc, name, ftype, sp, lcpl, dcpl, H5P_DEFAULT);
    if (ds < 0) bad = 1;
    if (!bad && rows && H5Dwrite(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) bad = 1;
    if (!bad && units && adem_h5_write_string_attr(ds, "units", units)) bad = 1;
    if (ds >= 0) H5Dclose(ds);
    if (dcpl >= 0) H5Pclose(dcpl);
    if (sp >= 0) H5Sclose(sp);
    return bad ? -1 : 0;
}
