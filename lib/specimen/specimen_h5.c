#include "specimen/specimen_impl.h"

#include <hdf5.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/atomic.h"
#include "io/h5util.h"

#define FORMAT_NAME "asphaltdem-specimen"

/* The definition's fields as attributes of /def: one table for writing and reading. */
typedef enum { F_DOUBLE, F_INT, F_ENUM, F_U64, F_I64 } field_kind;
typedef struct def_field {
    const char *name;
    field_kind kind;
    int count;
    size_t offset;
} def_field;

#define DF(name, kind, count)                                                                      \
    {                                                                                              \
#name, kind, count, offsetof(adem_specimen_def, name)                                      \
    }
static const def_field def_fields[] = {
    DF(n_sieves, F_INT, 1),
    DF(sieve_size, F_DOUBLE, ADEM_SPECIMEN_MAX_SIEVES),
    DF(passing_pct, F_DOUBLE, ADEM_SPECIMEN_MAX_SIEVES),
    DF(coarse_limit, F_DOUBLE, 1),
    DF(size_distribution, F_ENUM, 1),
    DF(asphalt_content_pct, F_DOUBLE, 1),
    DF(aggregate_density, F_DOUBLE, 1),
    DF(binder_density, F_DOUBLE, 1),
    DF(mastic_density, F_DOUBLE, 1),
    DF(air_voids_pct, F_DOUBLE, 1),
    DF(coarse_fraction, F_DOUBLE, 1),
    DF(mould, F_ENUM, 1),
    DF(mould_size, F_DOUBLE, 3),
    DF(shape_points, F_INT, 1),
    DF(elongation_mean, F_DOUBLE, 1),
    DF(elongation_sd, F_DOUBLE, 1),
    DF(elongation_min, F_DOUBLE, 1),
    DF(flatness_mean, F_DOUBLE, 1),
    DF(flatness_sd, F_DOUBLE, 1),
    DF(flatness_min, F_DOUBLE, 1),
    DF(pebble_grid, F_INT, 1),
    DF(pebble_max, F_INT, 1),
    DF(pebble_min_ratio, F_DOUBLE, 1),
    DF(pebble_volume_tol, F_DOUBLE, 1),
    DF(pebble_fit, F_ENUM, 1),
    DF(packing, F_ENUM, 1),
    DF(placement_attempts, F_INT, 1),
    DF(aggregate_gap, F_DOUBLE, 1),
    DF(loose_height_factor, F_DOUBLE, 1),
    DF(fill_mastic, F_INT, 1),
    DF(mastic_radius, F_DOUBLE, 1),
    DF(lattice, F_ENUM, 1),
    DF(mastic_overlap_ratio, F_DOUBLE, 1),
    DF(mastic_relocate, F_INT, 1),
    DF(bond_gap_ratio, F_DOUBLE, 1),
    DF(seed, F_U64, 1),
    DF(threads, F_INT, 1),
    DF(clump_resolution, F_INT, 1),
};
#undef DF
#define N_DEF_FIELDS (sizeof def_fields / sizeof def_fields[0])
_Static_assert(sizeof(adem_mould_type) == sizeof(int) && sizeof(adem_size_dist) == sizeof(int) &&
                   sizeof(adem_lattice) == sizeof(int) &&
                   sizeof(adem_packing_mode) == sizeof(int) &&
                   sizeof(adem_pebble_fit) == sizeof(int),
               "enum fields of the def are stored as int32");

/* The scalars of a plane section, attributes of /section: one table for writing and reading. */
#define PF(name, kind, count)                                                                      \
    {                                                                                              \
#name, kind, count, offsetof(adem_spc_plane, name)                                         \
    }
static const def_field plane_fields[] = {
    PF(axis, F_INT, 1),
    PF(position, F_DOUBLE, 1),
    PF(rect_lo, F_DOUBLE, 2),
    PF(rect_hi, F_DOUBLE, 2),
    PF(air_target_pct, F_DOUBLE, 1),
    PF(min_chip_area, F_DOUBLE, 1),
    PF(pebble_max, F_INT, 1),
    PF(rows, F_INT, 1),
    PF(seed, F_U64, 1),
    PF(row_spacing_ratio, F_DOUBLE, 1),
    PF(area_before, F_DOUBLE, 1),
    PF(base_void_area, F_DOUBLE, 1),
    PF(chips_removed, F_I64, 1),
    PF(lattice_sites, F_I64, 1),
    PF(relocated, F_I64, 1),
    PF(gap_filled, F_I64, 1),
    PF(relaxed, F_I64, 1),
    PF(deleted, F_I64, 1),
    PF(stray_deleted, F_I64, 1),
    PF(attach_added, F_I64, 1),
    PF(attach_moved, F_I64, 1),
    PF(dropped, F_I64, 1),
};
#undef PF
#define N_PLANE_FIELDS (sizeof plane_fields / sizeof plane_fields[0])

/* ---------------------------------------------------------------- writing */

static int write_ds(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int64_t n, int width,
                    const void *data)
{
    hsize_t dims[2] = {(hsize_t)n, (hsize_t)width};
    hid_t sp = H5Screate_simple(width > 1 ? 2 : 1, dims, NULL);
    if (sp < 0) return -1;
    hid_t d = H5Dcreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = d < 0;
    if (!bad && n > 0) bad = H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0;
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    return bad ? -1 : 0;
}

static int write_fields(hid_t g, const void *base, const def_field *fields, size_t nfields)
{
    for (size_t i = 0; i < nfields; ++i) {
        const def_field *f = &fields[i];
        const char *p = (const char *)base + f->offset;
        int n = f->count == 1 ? 0 : f->count, bad;
        if (f->kind == F_DOUBLE)
            bad = adem_h5_write_attr(g, f->name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, n, p);
        else if (f->kind == F_U64)
            bad = adem_h5_write_attr(g, f->name, H5T_STD_U64LE, H5T_NATIVE_UINT64, n, p);
        else if (f->kind == F_I64)
            bad = adem_h5_write_attr(g, f->name, H5T_STD_I64LE, H5T_NATIVE_INT64, n, p);
        else {
            int iv;
            memcpy(&iv, p, sizeof iv); /* ints and enums (all of int size) */
            int32_t v = (int32_t)iv;
            bad = adem_h5_write_attr(g, f->name, H5T_STD_I32LE, H5T_NATIVE_INT32, 0, &v);
        }
        if (bad) return -1;
    }
    return 0;
}

static int write_file(const adem_specimen *s, hid_t fid)
{
    const hid_t D = H5T_IEEE_F64LE, MD = H5T_NATIVE_DOUBLE, L = H5T_STD_I64LE,
                ML = H5T_NATIVE_INT64, I = H5T_STD_I32LE, MI = H5T_NATIVE_INT32;
    int32_t schema = ADEM_SPECIMEN_SCHEMA_VERSION, loose = s->loose;
    if (adem_h5_write_string_attr(fid, "format", FORMAT_NAME) ||
        adem_h5_write_attr(fid, "schema_version", I, MI, 0, &schema) ||
        adem_h5_write_string_attr(fid, "library_version", adem_version()) ||
        adem_h5_write_attr(fid, "loose", I, MI, 0, &loose) ||
        adem_h5_write_attr(fid, "lo", D, MD, 3, s->lo) ||
        adem_h5_write_attr(fid, "hi", D, MD, 3, s->hi) ||
        adem_h5_write_attr(fid, "unplaced", L, ML, 0, &s->unplaced) ||
        adem_h5_write_attr(fid, "mastic_sites", L, ML, 0, &s->mastic_sites) ||
        adem_h5_write_attr(fid, "mastic_deleted", L, ML, 0, &s->mastic_deleted) ||
        adem_h5_write_attr(fid, "share_volume", D, MD, 0, &s->share_volume) ||
        adem_h5_write_attr(fid, "compaction_steps", L, ML, 0, &s->compaction_steps))
        return -1;
    hid_t g = H5Gcreate2(fid, "def", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    int bad = write_fields(g, &s->def, def_fields, N_DEF_FIELDS);
    H5Gclose(g);
    if (bad) return -1;

    const int64_t na = s->n_agg;
    g = H5Gcreate2(fid, "aggregates", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = write_ds(g, "sieve_size", D, MD, na, 1, s->agg_size) ||
          write_ds(g, "volume", D, MD, na, 1, s->agg_volume) ||
          write_ds(g, "volume_error", D, MD, na, 1, s->agg_err) ||
          write_ds(g, "shape_error", D, MD, na, 1, s->agg_shape_err) ||
          write_ds(g, "centroid", D, MD, na, 3, s->agg_centroid) ||
          write_ds(g, "extent", D, MD, na, 3, s->agg_extent) ||
          write_ds(g, "angularity", D, MD, na, 1, s->agg_angularity) ||
          write_ds(g, "pebble_offset", L, ML, na + 1, 1, s->peb_off) ||
          write_ds(g, "vertex_offset", L, ML, na + 1, 1, s->vert_off) ||
          write_ds(g, "face_offset", L, ML, na + 1, 1, s->face_off) ||
          write_ds(g, "vertices", D, MD, s->n_vert, 3, s->vert) ||
          write_ds(g, "faces", I, MI, s->n_face, 3, s->face);
    H5Gclose(g);
    if (bad) return -1;

    g = H5Gcreate2(fid, "pebbles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = write_ds(g, "position", D, MD, s->n_peb, 3, s->peb_pos) ||
          write_ds(g, "radius", D, MD, s->n_peb, 1, s->peb_rad);
    H5Gclose(g);
    if (bad) return -1;

    g = H5Gcreate2(fid, "mastic", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = adem_h5_write_attr(g, "radius", D, MD, 0, &s->def.mastic_radius) ||
          write_ds(g, "position", D, MD, s->n_mastic, 3, s->mastic_pos);
    H5Gclose(g);
    if (bad) return -1;

    g = H5Gcreate2(fid, "bonds", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = write_ds(g, "body", L, ML, s->n_bond, 2, s->bond_body) ||
          write_ds(g, "pebble", I, MI, s->n_bond, 2, s->bond_peb) ||
          write_ds(g, "type", I, MI, s->n_bond, 1, s->bond_type);
    H5Gclose(g);
    if (bad) return -1;

    if (s->is_section) {
        g = H5Gcreate2(fid, "section", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (g < 0) return -1;
        int32_t axis = s->cut_axis;
        bad = adem_h5_write_attr(g, "point", D, MD, 3, s->sec_point) ||
              adem_h5_write_attr(g, "normal", D, MD, 3, s->sec_normal) ||
              adem_h5_write_attr(g, "thickness", D, MD, 0, &s->sec_thickness) ||
              adem_h5_write_attr(g, "cut_axis", I, MI, 0, &axis) ||
              adem_h5_write_attr(g, "max_protrusion", D, MD, 0, &s->sec_protrusion);
        if (!bad && s->plane.on) {
            const adem_spc_plane *P = &s->plane;
            int32_t one = 1;
            bad = adem_h5_write_attr(g, "plane", I, MI, 0, &one) ||
                  write_fields(g, P, plane_fields, N_PLANE_FIELDS) ||
                  write_ds(g, "polygon_offset", L, ML, na + 1, 1, P->poly_off) ||
                  write_ds(g, "polygon_vertices", D, MD, P->n_poly_v, 3, P->poly_v) ||
                  write_ds(g, "polygon_area", D, MD, na, 1, P->poly_area) ||
                  write_ds(g, "union_area", D, MD, na, 1, P->union_area) ||
                  write_ds(g, "union_volume", D, MD, na, 1, P->union_volume) ||
                  write_ds(g, "polygon_shape_error", D, MD, na, 1, P->shape_err);
        }
        H5Gclose(g);
        if (bad) return -1;
    }
    return 0;
}

adem_status adem_specimen_save(const adem_specimen *spec, const char *path)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(path);
    /* written beside the target and renamed over it (io/atomic.h): a crash leaves the old
     * file or the new one, never a part */
    io_atomic a;
    adem_status st = io_atomic_begin(&a, path, __func__);
    if (st) return st;
    adem_h5_quiet q;
    adem_h5_quiet_begin(&q);
    hid_t fid = H5Fcreate(a.tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (fid < 0) {
        st = adem_fail(ADEM_ERR_IO, "%s: cannot create '%s'", __func__, a.tmp);
        io_atomic_abort(&a);
        goto done;
    }
    int bad = write_file(spec, fid);
    if (H5Fclose(fid) < 0) bad = 1;
    if (bad) {
        st = adem_fail(ADEM_ERR_IO, "%s: writing '%s' failed", __func__, a.tmp);
        io_atomic_abort(&a);
        goto done;
    }
    st = io_atomic_commit(&a, __func__);
done:
    adem_h5_quiet_end(&q);
    return st;
}

/* ---------------------------------------------------------------- reading */

typedef struct reader {
    const char *path;
    adem_status st;
} reader;

/* Reads attribute `name` of `loc` with `n` elements (0 = scalar or 1 element). */
static int read_attr(reader *r, hid_t loc, const char *where, const char *name, hid_t mtype, int n,
                     void *data)
{
    if (r->st) return -1;
    if (H5Aexists(loc, name) <= 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': attribute %s/%s is "
                          "missing",
                          r->path, where, name);
        return -1;
    }
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1;
    hssize_t cnt = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    int bad = cnt != (n == 0 ? 1 : n) || H5Aread(a, mtype, data) < 0;
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Aclose(a);
    if (bad)
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': attribute %s/%s has %lld "
                          "elements or an unreadable type (expected %d)",
                          r->path, where, name, (long long)cnt, n == 0 ? 1 : n);
    return bad ? -1 : 0;
}

static int read_string_attr(reader *r, hid_t loc, const char *name, char *buf, size_t cap)
{
    if (r->st) return -1;
    buf[0] = '\0';
    if (H5Aexists(loc, name) <= 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': attribute /%s is missing "
                          "(not a specimen file)",
                          r->path, name);
        return -1;
    }
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t ft = a >= 0 ? H5Aget_type(a) : -1;
    int bad = ft < 0 || H5Tget_class(ft) != H5T_STRING || H5Tis_variable_str(ft) > 0;
    size_t sz = bad ? 0 : H5Tget_size(ft);
    if (!bad && sz + 1 <= cap) {
        hid_t mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, sz);
        bad = H5Aread(a, mt, buf) < 0;
        H5Tclose(mt);
        buf[sz] = '\0';
    } else
        bad = 1;
    if (ft >= 0) H5Tclose(ft);
    if (a >= 0) H5Aclose(a);
    if (bad)
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': attribute /%s is not a "
                          "short fixed-length string",
                          r->path, name);
    return bad ? -1 : 0;
}

/* Reads dataset `name` into a new buffer: shape (n) if width == 1, else (n, width); n must
 * equal `expect` unless expect < 0, and comes back in *n_out. */
static void *read_ds(reader *r, hid_t loc, const char *where, const char *name, hid_t mtype,
                     size_t esize, int width, int64_t expect, int64_t *n_out)
{
    if (r->st) return NULL;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': dataset %s/%s is "
                          "missing",
                          r->path, where, name);
        return NULL;
    }
    hid_t d = H5Dopen2(loc, name, H5P_DEFAULT);
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    hsize_t dims[2] = {0, 0};
    if (rank >= 1 && rank <= 2) H5Sget_simple_extent_dims(sp, dims, NULL);
    int shape_ok = (width == 1 ? rank == 1 : rank == 2 && dims[1] == (hsize_t)width) &&
                   (expect < 0 || dims[0] == (hsize_t)expect);
    void *buf = NULL;
    if (!shape_ok) {
        char shape[64];
        if (rank == 2)
            snprintf(shape, sizeof shape, "(%llu, %llu)", (unsigned long long)dims[0],
                     (unsigned long long)dims[1]);
        else if (rank == 1)
            snprintf(shape, sizeof shape, "(%llu)", (unsigned long long)dims[0]);
        else
            snprintf(shape, sizeof shape, "of rank %d", rank);
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': dataset %s/%s has shape "
                          "%s, expected (%lld%s)",
                          r->path, where, name, shape, (long long)expect,
                          width == 1   ? ""
                          : width == 2 ? ", 2"
                                       : ", 3");
    } else {
        size_t n = (size_t)dims[0];
        buf = malloc((n + 1) * (size_t)width * esize);
        if (!buf)
            r->st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_load: out of memory");
        else if (n > 0 && H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
            r->st = adem_fail(ADEM_ERR_FORMAT,
                              "adem_specimen_load: '%s': dataset %s/%s cannot "
                              "be read (truncated file?)",
                              r->path, where, name);
            free(buf);
            buf = NULL;
        }
        if (n_out) *n_out = (int64_t)n;
    }
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return buf;
}

static int read_fields(reader *r, hid_t g, const char *where, void *base, const def_field *fields,
                       size_t nfields)
{
    for (size_t i = 0; i < nfields && !r->st; ++i) {
        const def_field *f = &fields[i];
        char *p = (char *)base + f->offset;
        int n = f->count == 1 ? 0 : f->count;
        if (f->kind == F_DOUBLE)
            read_attr(r, g, where, f->name, H5T_NATIVE_DOUBLE, n, p);
        else if (f->kind == F_U64)
            read_attr(r, g, where, f->name, H5T_NATIVE_UINT64, n, p);
        else if (f->kind == F_I64)
            read_attr(r, g, where, f->name, H5T_NATIVE_INT64, n, p);
        else {
            int32_t v = 0;
            if (read_attr(r, g, where, f->name, H5T_NATIVE_INT32, 0, &v)) break;
            int iv = (int)v;
            memcpy(p, &iv, sizeof iv);
        }
    }
    return r->st ? -1 : 0;
}

static int check_offsets(reader *r, const int64_t *off, int64_t n, int64_t total, const char *name)
{
    if (r->st) return -1;
    int ok = off[0] == 0 && off[n] == total;
    for (int64_t i = 0; i < n && ok; ++i)
        ok = off[i] <= off[i + 1];
    if (!ok)
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': /aggregates/%s is not a "
                          "non-decreasing offset table from 0 to %lld",
                          r->path, name, (long long)total);
    return ok ? 0 : -1;
}

static void read_file(reader *r, hid_t fid, adem_specimen *s)
{
    char fmt[64];
    int32_t schema = 0, loose = 0;
    if (read_string_attr(r, fid, "format", fmt, sizeof fmt)) return;
    if (strcmp(fmt, FORMAT_NAME) != 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "adem_specimen_load: '%s' is a '%s' file, not '%s'",
                          r->path, fmt, FORMAT_NAME);
        return;
    }
    if (read_attr(r, fid, "", "schema_version", H5T_NATIVE_INT32, 0, &schema)) return;
    if (schema != ADEM_SPECIMEN_SCHEMA_VERSION) {
        r->st = adem_fail(ADEM_ERR_VERSION,
                          "adem_specimen_load: '%s' has schema_version %d; "
                          "this library reads %d",
                          r->path, schema, ADEM_SPECIMEN_SCHEMA_VERSION);
        return;
    }
    read_attr(r, fid, "", "loose", H5T_NATIVE_INT32, 0, &loose);
    read_attr(r, fid, "", "lo", H5T_NATIVE_DOUBLE, 3, s->lo);
    read_attr(r, fid, "", "hi", H5T_NATIVE_DOUBLE, 3, s->hi);
    read_attr(r, fid, "", "unplaced", H5T_NATIVE_INT64, 0, &s->unplaced);
    read_attr(r, fid, "", "mastic_sites", H5T_NATIVE_INT64, 0, &s->mastic_sites);
    read_attr(r, fid, "", "mastic_deleted", H5T_NATIVE_INT64, 0, &s->mastic_deleted);
    read_attr(r, fid, "", "share_volume", H5T_NATIVE_DOUBLE, 0, &s->share_volume);
    read_attr(r, fid, "", "compaction_steps", H5T_NATIVE_INT64, 0, &s->compaction_steps);
    if (r->st) return;
    s->loose = loose != 0;
    const char *groups[] = {"def", "aggregates", "pebbles", "mastic", "bonds"};
    for (size_t i = 0; i < sizeof groups / sizeof *groups; ++i)
        if (H5Lexists(fid, groups[i], H5P_DEFAULT) <= 0) {
            r->st = adem_fail(ADEM_ERR_FORMAT, "adem_specimen_load: '%s': group /%s is missing",
                              r->path, groups[i]);
            return;
        }
    hid_t g = H5Gopen2(fid, "def", H5P_DEFAULT);
    adem_specimen_def_init(&s->def);
    read_fields(r, g, "/def", &s->def, def_fields, N_DEF_FIELDS);
    H5Gclose(g);
    if (r->st) return;
    adem_status st = adem_spc_validate(&s->def, &s->design);
    if (st) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s", adem_last_error());
        r->st = adem_fail(ADEM_ERR_FORMAT, "adem_specimen_load: '%s': /def is invalid: %s", r->path,
                          msg);
        return;
    }

    g = H5Gopen2(fid, "aggregates", H5P_DEFAULT);
    int64_t na = 0, nv = 0, nf = 0, np = 0, nm = 0, nb = 0, n1 = 0;
    const hid_t MD = H5T_NATIVE_DOUBLE, ML = H5T_NATIVE_INT64, MI = H5T_NATIVE_INT32;
    const char *A = "/aggregates";
    s->agg_size = read_ds(r, g, A, "sieve_size", MD, sizeof(double), 1, -1, &na);
    s->agg_volume = read_ds(r, g, A, "volume", MD, sizeof(double), 1, na, NULL);
    s->agg_err = read_ds(r, g, A, "volume_error", MD, sizeof(double), 1, na, NULL);
    s->agg_shape_err = read_ds(r, g, A, "shape_error", MD, sizeof(double), 1, na, NULL);
    s->agg_centroid = read_ds(r, g, A, "centroid", MD, sizeof(double), 3, na, NULL);
    s->agg_extent = read_ds(r, g, A, "extent", MD, sizeof(double), 3, na, NULL);
    s->agg_angularity = read_ds(r, g, A, "angularity", MD, sizeof(double), 1, na, NULL);
    s->peb_off = read_ds(r, g, A, "pebble_offset", ML, sizeof(int64_t), 1, na + 1, &n1);
    s->vert_off = read_ds(r, g, A, "vertex_offset", ML, sizeof(int64_t), 1, na + 1, NULL);
    s->face_off = read_ds(r, g, A, "face_offset", ML, sizeof(int64_t), 1, na + 1, NULL);
    s->vert = read_ds(r, g, A, "vertices", MD, sizeof(double), 3, -1, &nv);
    s->face = read_ds(r, g, A, "faces", MI, sizeof(int32_t), 3, -1, &nf);
    H5Gclose(g);
    s->n_agg = na;
    s->n_vert = nv;
    s->n_face = nf;
    g = H5Gopen2(fid, "pebbles", H5P_DEFAULT);
    s->peb_pos = read_ds(r, g, "/pebbles", "position", MD, sizeof(double), 3, -1, &np);
    s->peb_rad = read_ds(r, g, "/pebbles", "radius", MD, sizeof(double), 1, np, NULL);
    H5Gclose(g);
    s->n_peb = np;
    g = H5Gopen2(fid, "mastic", H5P_DEFAULT);
    double rm = 0;
    read_attr(r, g, "/mastic", "radius", MD, 0, &rm);
    s->mastic_pos = read_ds(r, g, "/mastic", "position", MD, sizeof(double), 3, -1, &nm);
    H5Gclose(g);
    s->n_mastic = nm;
    g = H5Gopen2(fid, "bonds", H5P_DEFAULT);
    s->bond_body = read_ds(r, g, "/bonds", "body", ML, sizeof(int64_t), 2, -1, &nb);
    s->bond_peb = read_ds(r, g, "/bonds", "pebble", MI, sizeof(int32_t), 2, nb, NULL);
    s->bond_type = read_ds(r, g, "/bonds", "type", MI, sizeof(int32_t), 1, nb, NULL);
    H5Gclose(g);
    s->n_bond = nb;
    if (r->st) return;
    if (rm != s->def.mastic_radius) {
        r->st = adem_fail(ADEM_ERR_FORMAT,
                          "adem_specimen_load: '%s': /mastic radius %g m "
                          "differs from /def mastic_radius %g m",
                          r->path, rm, s->def.mastic_radius);
        return;
    }
    check_offsets(r, s->peb_off, na, np, "pebble_offset");
    check_offsets(r, s->vert_off, na, nv, "vertex_offset");
    check_offsets(r, s->face_off, na, nf, "face_offset");
    if (r->st) return;
    for (int64_t a = 0; a < na; ++a)
        for (int64_t f = 3 * s->face_off[a]; f < 3 * s->face_off[a + 1]; ++f)
            if (s->face[f] < 0 || s->face[f] >= s->vert_off[a + 1] - s->vert_off[a]) {
                r->st = adem_fail(ADEM_ERR_FORMAT,
                                  "adem_specimen_load: '%s': /aggregates/faces "
                                  "row %lld refers to vertex %d outside aggregate %lld",
                                  r->path, (long long)(f / 3), s->face[f], (long long)a);
                return;
            }
    for (int64_t b = 0; b < nb; ++b)
        for (int k = 0; k < 2; ++k) {
            int64_t body = s->bond_body[2 * b + k];
            int32_t p = s->bond_peb[2 * b + k];
            int ok = body >= 0 && body < na + nm &&
                     (body < na ? p >= 0 && p < s->peb_off[body + 1] - s->peb_off[body] : p == -1);
            ok = ok && (s->bond_type[b] == ADEM_BOND_MASTIC_MASTIC ||
                        s->bond_type[b] == ADEM_BOND_MASTIC_AGGREGATE);
            if (!ok) {
                r->st = adem_fail(ADEM_ERR_FORMAT,
                                  "adem_specimen_load: '%s': bond %lld "
                                  "(body %lld, pebble %d, type %d) is out of range",
                                  r->path, (long long)b, (long long)body, p, s->bond_type[b]);
                return;
            }
        }
    if (H5Lexists(fid, "section", H5P_DEFAULT) > 0) {
        g = H5Gopen2(fid, "section", H5P_DEFAULT);
        int32_t axis = -1;
        read_attr(r, g, "/section", "point", MD, 3, s->sec_point);
        read_attr(r, g, "/section", "normal", MD, 3, s->sec_normal);
        read_attr(r, g, "/section", "thickness", MD, 0, &s->sec_thickness);
        read_attr(r, g, "/section", "cut_axis", MI, 0, &axis);
        read_attr(r, g, "/section", "max_protrusion", MD, 0, &s->sec_protrusion);
        s->is_section = 1;
        s->cut_axis = axis;
        if (!r->st && H5Aexists(g, "plane") > 0) {
            adem_spc_plane *P = &s->plane;
            const char *S = "/section";
            int64_t npv = 0;
            read_fields(r, g, S, P, plane_fields, N_PLANE_FIELDS);
            P->poly_off = read_ds(r, g, S, "polygon_offset", ML, sizeof(int64_t), 1, na + 1, NULL);
            P->poly_v = read_ds(r, g, S, "polygon_vertices", MD, sizeof(double), 3, -1, &npv);
            P->poly_area = read_ds(r, g, S, "polygon_area", MD, sizeof(double), 1, na, NULL);
            P->union_area = read_ds(r, g, S, "union_area", MD, sizeof(double), 1, na, NULL);
            P->union_volume = read_ds(r, g, S, "union_volume", MD, sizeof(double), 1, na, NULL);
            P->shape_err = read_ds(r, g, S, "polygon_shape_error", MD, sizeof(double), 1, na, NULL);
            P->n_poly_v = npv;
            if (!r->st && (P->axis < 0 || P->axis > 2 || P->axis != axis))
                r->st = adem_fail(ADEM_ERR_FORMAT,
                                  "adem_specimen_load: '%s': /section axis %d is not the cut "
                                  "axis %d",
                                  r->path, P->axis, axis);
            if (!r->st) {
                int ok = P->poly_off[0] == 0 && P->poly_off[na] == npv;
                for (int64_t a = 0; a < na && ok; ++a)
                    ok = P->poly_off[a + 1] - P->poly_off[a] >= 3;
                if (!ok)
                    r->st = adem_fail(ADEM_ERR_FORMAT,
                                      "adem_specimen_load: '%s': /section/polygon_offset is not "
                                      "an offset table from 0 to %lld with 3 or more vertices "
                                      "per polygon",
                                      r->path, (long long)npv);
            }
            if (!r->st) {
                P->on = 1;
                P->iu = axis == 0 ? 1 : 0;
                P->iv = axis == 2 ? 1 : 2;
            }
        }
        H5Gclose(g);
    }
}

adem_status adem_specimen_load(adem_specimen **out, const char *path)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(path);
    io_atomic_clean(path); /* the temporaries of writers that died */
    FILE *fp = fopen(path, "rb");
    if (!fp) return adem_fail(ADEM_ERR_IO, "adem_specimen_load: cannot open '%s'", path);
    fclose(fp);
    adem_h5_quiet q;
    adem_h5_quiet_begin(&q);
    reader r = {path, ADEM_OK};
    adem_specimen *s = NULL;
    hid_t fid = -1;
    if (H5Fis_hdf5(path) <= 0) {
        r.st = adem_fail(ADEM_ERR_FORMAT, "adem_specimen_load: '%s' is not an HDF5 file", path);
        goto done;
    }
    fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (fid < 0) {
        r.st = adem_fail(ADEM_ERR_FORMAT,
                         "adem_specimen_load: '%s' cannot be opened as HDF5 "
                         "(truncated or corrupt)",
                         path);
        goto done;
    }
    s = adem_spc_alloc();
    if (!s) {
        r.st = ADEM_ERR_NOMEM;
        goto done;
    }
    read_file(&r, fid, s);
done:
    if (fid >= 0) H5Fclose(fid);
    adem_h5_quiet_end(&q);
    if (r.st) {
        adem_specimen_destroy(s);
        return r.st;
    }
    *out = s;
    return ADEM_OK;
}
