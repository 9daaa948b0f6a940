#include "specimen/specimen_impl.h"

#include <hdf5.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/atomic.h"
#include "io/h5util.h"
#include "io/xdmf.h"

#define FORMAT_NAME "asphaltdem-specimen"
/* Datasets are chunked by this many rows (384 KiB chunks of positions), shuffled, deflated
 * at this level and checksummed (a damaged chunk reads as an error); the level was measured
 * against the file size of the default slab (tests/bench/README.md, adem-bench-io). */
#define CHUNK_ROWS ((size_t)16384)
#define DEFLATE_LEVEL 4
/* The oldest schema the loader reads (1: contiguous datasets without units or ids). */
#define OLDEST_SCHEMA 1
/* The loader refuses datasets of more rows (ADEM_SPECIMEN_MAX_FILE_ROWS in specimen.h). */
#define MAX_ROWS ((hsize_t)ADEM_SPECIMEN_MAX_FILE_ROWS)
/* Deflate packs at most 1032 bytes into one (a run of one byte value): a dataset that claims
 * more than this many bytes per stored byte is not backed by its file. */
#define DEFLATE_MAX_RATIO 1100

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
/* Fields of the def added after the first schema 2 files: written always, read where the file
 * has them (a file without one keeps adem_specimen_def_init's value, which it was made with). */
static const def_field def_fields_late[] = {
    DF(mastic_fill_spacing, F_DOUBLE, 1),
};
#undef DF
#define N_DEF_FIELDS (sizeof def_fields / sizeof def_fields[0])
#define N_DEF_FIELDS_LATE (sizeof def_fields_late / sizeof def_fields_late[0])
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

/* A dataset of n rows of `width` values (width 1: 1-D), chunked, shuffled, deflated and
 * checksummed, with a `units` attribute unless units is NULL. */
static int write_ds(hid_t loc, const char *name, io_dtype t, int64_t n, int width,
                    const char *units, const void *data)
{
    hid_t ftype = t == IO_F64 ? H5T_IEEE_F64LE : t == IO_I64 ? H5T_STD_I64LE : H5T_STD_I32LE;
    hid_t mtype = t == IO_F64   ? H5T_NATIVE_DOUBLE
                  : t == IO_I64 ? H5T_NATIVE_INT64
                                : H5T_NATIVE_INT32;
    return adem_h5_write_chunked(loc, name, H5P_DEFAULT, ftype, mtype, (size_t)n,
                                 width > 1 ? (size_t)width : 0, CHUNK_ROWS, DEFLATE_LEVEL, 1, units,
                                 data);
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

/* The vertex cells of n points for the XDMF (0, 1, ..., n - 1) and, for the mastic, the
 * radius of each ball: datasets for viewing that the loader does not read. */
static int write_view(hid_t g, int64_t n, const double *radius)
{
    int64_t *id = malloc(((size_t)n + 1) * sizeof *id);
    double *r = radius ? malloc(((size_t)n + 1) * sizeof *r) : NULL;
    int bad = !id || (radius && !r);
    for (int64_t i = 0; i < n && !bad; ++i) {
        id[i] = i;
        if (r) r[i] = *radius;
    }
    bad = bad || write_ds(g, "id", IO_I64, n, 1, NULL, id) ||
          (r && write_ds(g, "radius", IO_F64, n, 1, "m", r));
    free(id), free(r);
    return bad ? -1 : 0;
}

static int write_file(const adem_specimen *s, hid_t fid)
{
    const hid_t D = H5T_IEEE_F64LE, MD = H5T_NATIVE_DOUBLE, L = H5T_STD_I64LE,
                ML = H5T_NATIVE_INT64, I = H5T_STD_I32LE, MI = H5T_NATIVE_INT32;
    const io_dtype F64 = IO_F64, I64 = IO_I64, I32 = IO_I32;
    int32_t schema = ADEM_SPECIMEN_SCHEMA_VERSION, loose = s->loose;
    if (adem_h5_write_string_attr(fid, "format", FORMAT_NAME) ||
        adem_h5_write_attr(fid, "schema_version", I, MI, 0, &schema) ||
        adem_h5_write_string_attr(fid, "library_version", adem_version()) ||
        adem_h5_write_string_attr(fid, "units",
                                  "SI: m, m^2, m^3, kg/m^3; each dataset with a unit carries "
                                  "its own 'units' attribute") ||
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
    int bad = write_fields(g, &s->def, def_fields, N_DEF_FIELDS) ||
              write_fields(g, &s->def, def_fields_late, N_DEF_FIELDS_LATE);
    H5Gclose(g);
    if (bad) return -1;

    const int64_t na = s->n_agg;
    g = H5Gcreate2(fid, "aggregates", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = write_ds(g, "sieve_size", F64, na, 1, "m", s->agg_size) ||
          write_ds(g, "volume", F64, na, 1, "m^3", s->agg_volume) ||
          write_ds(g, "volume_error", F64, na, 1, "1", s->agg_err) ||
          write_ds(g, "shape_error", F64, na, 1, "1", s->agg_shape_err) ||
          write_ds(g, "centroid", F64, na, 3, "m", s->agg_centroid) ||
          write_ds(g, "extent", F64, na, 3, "m", s->agg_extent) ||
          write_ds(g, "angularity", F64, na, 1, "1", s->agg_angularity) ||
          write_ds(g, "pebble_offset", I64, na + 1, 1, NULL, s->peb_off) ||
          write_ds(g, "vertex_offset", I64, na + 1, 1, NULL, s->vert_off) ||
          write_ds(g, "face_offset", I64, na + 1, 1, NULL, s->face_off) ||
          write_ds(g, "vertices", F64, s->n_vert, 3, "m", s->vert) ||
          write_ds(g, "faces", I32, s->n_face, 3, NULL, s->face);
    H5Gclose(g);
    if (bad) return -1;

    g = H5Gcreate2(fid, "pebbles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = write_ds(g, "position", F64, s->n_peb, 3, "m", s->peb_pos) ||
          write_ds(g, "radius", F64, s->n_peb, 1, "m", s->peb_rad) || write_view(g, s->n_peb, NULL);
    H5Gclose(g);
    if (bad) return -1;

    g = H5Gcreate2(fid, "mastic", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = adem_h5_write_attr(g, "radius", D, MD, 0, &s->def.mastic_radius) ||
          write_ds(g, "position", F64, s->n_mastic, 3, "m", s->mastic_pos) ||
          write_ds(g, "void_position", F64, s->n_void_sites, 3, "m", s->void_pos) ||
          write_view(g, s->n_mastic, &s->def.mastic_radius);
    H5Gclose(g);
    if (bad) return -1;

    g = H5Gcreate2(fid, "bonds", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    bad = write_ds(g, "body", I64, s->n_bond, 2, NULL, s->bond_body) ||
          write_ds(g, "pebble", I32, s->n_bond, 2, NULL, s->bond_peb) ||
          write_ds(g, "type", I32, s->n_bond, 1, NULL, s->bond_type);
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
                  write_ds(g, "polygon_offset", I64, na + 1, 1, NULL, P->poly_off) ||
                  write_ds(g, "polygon_vertices", F64, P->n_poly_v, 3, "m", P->poly_v) ||
                  write_ds(g, "polygon_area", F64, na, 1, "m^2", P->poly_area) ||
                  write_ds(g, "union_area", F64, na, 1, "m^2", P->union_area) ||
                  write_ds(g, "union_volume", F64, na, 1, "m^3", P->union_volume) ||
                  write_ds(g, "polygon_shape_error", F64, na, 1, "1", P->shape_err);
        }
        H5Gclose(g);
        if (bad) return -1;
    }
    return 0;
}

/* The XDMF beside the file: pebbles and mastic balls as points with their radius. */
static adem_status write_xdmf(const adem_specimen *s, const char *h5, const char *fn)
{
    char *path = io_path_with(h5, ".xdmf");
    if (!path) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", fn);
    io_text b = {0};
    const char *file = io_base_name(h5);
    const struct {
        const char *grp;
        int64_t n;
    } grids[2] = {{"pebbles", s->n_peb}, {"mastic", s->n_mastic}};
    for (int k = 0; k < 2; ++k) {
        size_t n = (size_t)grids[k].n;
        if (!n) continue;
        io_xdmf x = {&b, file, grids[k].grp};
        io_xdmf_grid_head(&x, grids[k].grp, "Polyvertex", n, 1, "id", 0, "position", n);
        io_xdmf_attr(&x, "radius", "Scalar", "Node", "radius", IO_F64, n, 0);
        io_text_printf(&b, "        </Grid>\n");
    }
    adem_status st = io_xdmf_save(path, "Spatial", &b, fn);
    free(b.s);
    free(path);
    return st;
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
    if (!st) st = write_xdmf(spec, path, __func__);
done:
    adem_h5_quiet_end(&q);
    return st;
}

/* ---------------------------------------------------------------- reading */

typedef struct reader {
    const char *path;
    adem_status st;
} reader;

static void fail(reader *r, adem_status st, const char *fmt, ...) ADEM_PRINTF(3, 4);

/* Sets the reader's status (once) with "adem_specimen_load: 'path': " and the message. */
static void fail(reader *r, adem_status st, const char *fmt, ...)
{
    if (r->st) return;
    char msg[768];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    r->st = adem_fail(st, "adem_specimen_load: '%s': %s", r->path, msg);
}

/* Reads attribute `name` of `loc` with `n` elements (0 = scalar or 1 element). */
static int read_attr(reader *r, hid_t loc, const char *where, const char *name, hid_t mtype, int n,
                     void *data)
{
    if (r->st) return -1;
    if (H5Aexists(loc, name) <= 0) {
        fail(r, ADEM_ERR_FORMAT, "attribute %s/%s is missing", where, name);
        return -1;
    }
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1;
    hssize_t cnt = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    int bad = cnt != (n == 0 ? 1 : n) || H5Aread(a, mtype, data) < 0;
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Aclose(a);
    if (bad)
        fail(r, ADEM_ERR_FORMAT,
             "attribute %s/%s has %lld elements or an unreadable type (expected %d)", where, name,
             (long long)cnt, n == 0 ? 1 : n);
    return bad ? -1 : 0;
}

static int read_string_attr(reader *r, hid_t loc, const char *name, char *buf, size_t cap)
{
    if (r->st) return -1;
    buf[0] = '\0';
    if (H5Aexists(loc, name) <= 0) {
        fail(r, ADEM_ERR_FORMAT, "attribute /%s is missing (not a specimen file)", name);
        return -1;
    }
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t ft = a >= 0 ? H5Aget_type(a) : -1, sp = a >= 0 ? H5Aget_space(a) : -1;
    /* (one string: an array of them would be read past buf) */
    int bad = ft < 0 || sp < 0 || H5Sget_simple_extent_npoints(sp) != 1 ||
              H5Tget_class(ft) != H5T_STRING || H5Tis_variable_str(ft) > 0;
    if (sp >= 0) H5Sclose(sp);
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
    if (bad) fail(r, ADEM_ERR_FORMAT, "attribute /%s is not a short fixed-length string", name);
    return bad ? -1 : 0;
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

/* The datasets the loader reads, in this order. Each has a row count: the first dataset of
 * a count fixes it (C_FIRST...), the others must match, all before anything is allocated. */
enum { C_AGG, C_VERT, C_FACE, C_PEB, C_MASTIC, C_BOND, C_POLY_V, N_COUNTS, C_AGG1 = N_COUNTS };
typedef struct ds_spec {
    const char *grp, *name;
    io_dtype t;
    int width;
    int count;  /* C_AGG ... C_POLY_V, or C_AGG1 for n_agg + 1 rows */
    size_t dst; /* offset of the array pointer in adem_specimen */
    int plane;  /* only in plane sections */
} ds_spec;

#define DS(grp, name, t, width, count, field, plane)                                               \
    {                                                                                              \
        grp, name, t, width, count, offsetof(adem_specimen, field), plane                          \
    }
static const ds_spec datasets[] = {
    DS("aggregates", "sieve_size", IO_F64, 1, C_AGG, agg_size, 0),
    DS("aggregates", "volume", IO_F64, 1, C_AGG, agg_volume, 0),
    DS("aggregates", "volume_error", IO_F64, 1, C_AGG, agg_err, 0),
    DS("aggregates", "shape_error", IO_F64, 1, C_AGG, agg_shape_err, 0),
    DS("aggregates", "centroid", IO_F64, 3, C_AGG, agg_centroid, 0),
    DS("aggregates", "extent", IO_F64, 3, C_AGG, agg_extent, 0),
    DS("aggregates", "angularity", IO_F64, 1, C_AGG, agg_angularity, 0),
    DS("aggregates", "pebble_offset", IO_I64, 1, C_AGG1, peb_off, 0),
    DS("aggregates", "vertex_offset", IO_I64, 1, C_AGG1, vert_off, 0),
    DS("aggregates", "face_offset", IO_I64, 1, C_AGG1, face_off, 0),
    DS("aggregates", "vertices", IO_F64, 3, C_VERT, vert, 0),
    DS("aggregates", "faces", IO_I32, 3, C_FACE, face, 0),
    DS("pebbles", "position", IO_F64, 3, C_PEB, peb_pos, 0),
    DS("pebbles", "radius", IO_F64, 1, C_PEB, peb_rad, 0),
    DS("mastic", "position", IO_F64, 3, C_MASTIC, mastic_pos, 0),
    DS("bonds", "body", IO_I64, 2, C_BOND, bond_body, 0),
    DS("bonds", "pebble", IO_I32, 2, C_BOND, bond_peb, 0),
    DS("bonds", "type", IO_I32, 1, C_BOND, bond_type, 0),
    DS("section", "polygon_offset", IO_I64, 1, C_AGG1, plane.poly_off, 1),
    DS("section", "polygon_vertices", IO_F64, 3, C_POLY_V, plane.poly_v, 1),
    DS("section", "polygon_area", IO_F64, 1, C_AGG, plane.poly_area, 1),
    DS("section", "union_area", IO_F64, 1, C_AGG, plane.union_area, 1),
    DS("section", "union_volume", IO_F64, 1, C_AGG, plane.union_volume, 1),
    DS("section", "polygon_shape_error", IO_F64, 1, C_AGG, plane.shape_err, 1),
};
#undef DS
#define N_DATASETS (sizeof datasets / sizeof datasets[0])

static const char *type_name(io_dtype t)
{
    return t == IO_F64 ? "float64" : t == IO_I64 ? "int64" : "int32";
}

/* Opens dataset grp/name of spec `d` and checks, without reading it, its type, its shape
 * (rows, d->width), a row count within MAX_ROWS and storage in the file that can hold it.
 * Returns the dataset (the caller closes it) with *rows, or -1 with the reader failed. */
static hid_t ds_open(reader *r, hid_t fid, const ds_spec *d, hsize_t *rows)
{
    char full[96];
    snprintf(full, sizeof full, "%s/%s", d->grp, d->name);
    if (H5Lexists(fid, full, H5P_DEFAULT) <= 0) {
        fail(r, ADEM_ERR_FORMAT, "dataset /%s is missing", full);
        return -1;
    }
    hid_t ds = H5Dopen2(fid, full, H5P_DEFAULT);
    hid_t sp = ds >= 0 ? H5Dget_space(ds) : -1, ft = ds >= 0 ? H5Dget_type(ds) : -1;
    hid_t dcpl = ds >= 0 ? H5Dget_create_plist(ds) : -1;
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    hsize_t dims[2] = {0, 0};
    if (rank >= 1 && rank <= 2) H5Sget_simple_extent_dims(sp, dims, NULL);
    H5T_class_t cls = ft >= 0 ? H5Tget_class(ft) : H5T_NO_CLASS;
    size_t esize = ft >= 0 ? H5Tget_size(ft) : 0;
    int filtered = dcpl >= 0 && H5Pget_nfilters(dcpl) > 0;
    hsize_t stored = ds >= 0 ? H5Dget_storage_size(ds) : 0;
    if (sp >= 0) H5Sclose(sp);
    if (ft >= 0) H5Tclose(ft);
    if (dcpl >= 0) H5Pclose(dcpl);
    size_t want = d->t == IO_I32 ? 4 : 8;
    if (ds < 0 || rank < 0)
        fail(r, ADEM_ERR_FORMAT, "dataset /%s cannot be opened", full);
    else if (!(d->t == IO_F64 ? cls == H5T_FLOAT : cls == H5T_INTEGER) || esize > want)
        fail(r, ADEM_ERR_FORMAT,
             "dataset /%s holds %s of %zu bytes, expected %s (an HDF5 %s of at most %zu "
             "bytes)",
             full,
             cls == H5T_INTEGER ? "integers"
             : cls == H5T_FLOAT ? "floats"
                                : "non-numbers",
             esize, type_name(d->t), d->t == IO_F64 ? "float" : "integer", want);
    else if (d->width == 1 ? rank != 1 : rank != 2 || dims[1] != (hsize_t)d->width) {
        char shape[64];
        if (rank == 2)
            snprintf(shape, sizeof shape, "(%llu, %llu)", (unsigned long long)dims[0],
                     (unsigned long long)dims[1]);
        else if (rank == 1)
            snprintf(shape, sizeof shape, "(%llu)", (unsigned long long)dims[0]);
        else
            snprintf(shape, sizeof shape, "of rank %d", rank);
        fail(r, ADEM_ERR_FORMAT, "dataset /%s has shape %s, expected (n%s)", full, shape,
             d->width == 1   ? ""
             : d->width == 2 ? ", 2"
                             : ", 3");
    } else if (dims[0] > MAX_ROWS)
        fail(r, ADEM_ERR_FORMAT, "dataset /%s claims %llu rows, more than the limit %llu", full,
             (unsigned long long)dims[0], (unsigned long long)MAX_ROWS);
    else {
        /* what the file holds must be able to hold it: exactly so without filters, at
         * deflate's best ratio with them */
        double bytes = (double)dims[0] * (double)d->width * (double)esize;
        double room = (double)stored * (filtered ? DEFLATE_MAX_RATIO : 1) + 4096.0;
        if (bytes > room)
            fail(r, ADEM_ERR_FORMAT,
                 "dataset /%s claims %llu rows (%.0f bytes) but the file stores %llu bytes of "
                 "it",
                 full, (unsigned long long)dims[0], bytes, (unsigned long long)stored);
    }
    if (r->st) {
        if (ds >= 0) H5Dclose(ds);
        return -1;
    }
    *rows = dims[0];
    return ds;
}

/* Opens and checks every dataset, matches their row counts, then allocates and reads them
 * into s (n_agg ... n_bond, plane.n_poly_v set). */
static void read_datasets(reader *r, hid_t fid, adem_specimen *s, int plane)
{
    hid_t ds[N_DATASETS];
    hsize_t rows[N_DATASETS] = {0}, count[N_COUNTS] = {0};
    int have[N_COUNTS] = {0};
    size_t i;
    for (i = 0; i < N_DATASETS; ++i)
        ds[i] = -1;
    for (i = 0; i < N_DATASETS && !r->st; ++i) {
        const ds_spec *d = &datasets[i];
        if (d->plane && !plane) continue;
        ds[i] = ds_open(r, fid, d, &rows[i]);
        if (r->st) break;
        int c = d->count == C_AGG1 ? C_AGG : d->count;
        hsize_t n = d->count == C_AGG1 ? rows[i] - 1 : rows[i];
        if (d->count == C_AGG1 && rows[i] == 0) {
            fail(r, ADEM_ERR_FORMAT, "dataset /%s/%s has 0 rows, expected n_aggregates + 1", d->grp,
                 d->name);
            break;
        }
        if (!have[c]) {
            have[c] = 1, count[c] = n;
        } else if (n != count[c]) {
            const ds_spec *f = datasets;
            while (f->count != c)
                ++f;
            fail(r, ADEM_ERR_FORMAT, "dataset /%s/%s has %llu rows, expected %llu%s (as /%s/%s)",
                 d->grp, d->name, (unsigned long long)rows[i],
                 (unsigned long long)(count[c] + (d->count == C_AGG1)),
                 d->count == C_AGG1 ? " = n_aggregates + 1" : "", f->grp, f->name);
        }
    }
    for (i = 0; i < N_DATASETS && !r->st; ++i) {
        const ds_spec *d = &datasets[i];
        if (ds[i] < 0) continue;
        size_t esize = d->t == IO_I32 ? 4 : 8, n = (size_t)rows[i] * (size_t)d->width;
        void *buf = malloc((n + 1) * esize);
        if (!buf) {
            r->st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_load: out of memory for /%s/%s",
                              d->grp, d->name);
            break;
        }
        memcpy((char *)s + d->dst, &buf, sizeof buf);
        hid_t mt = d->t == IO_F64   ? H5T_NATIVE_DOUBLE
                   : d->t == IO_I64 ? H5T_NATIVE_INT64
                                    : H5T_NATIVE_INT32;
        if (n > 0 && H5Dread(ds[i], mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0)
            fail(r, ADEM_ERR_FORMAT, "dataset /%s/%s cannot be read (truncated or damaged file?)",
                 d->grp, d->name);
    }
    for (i = 0; i < N_DATASETS; ++i)
        if (ds[i] >= 0) H5Dclose(ds[i]);
    if (r->st) return;
    s->n_agg = (int64_t)count[C_AGG];
    s->n_vert = (int64_t)count[C_VERT];
    s->n_face = (int64_t)count[C_FACE];
    s->n_peb = (int64_t)count[C_PEB];
    s->n_mastic = (int64_t)count[C_MASTIC];
    s->n_bond = (int64_t)count[C_BOND];
    if (plane) s->plane.n_poly_v = (int64_t)count[C_POLY_V];
}

/* /mastic/void_position: the deleted lattice sites, the other sites of the true air-void
 * measure (adem_specimen_stats.air_voids_true_pct, the ball density). Written since the true
 * measure came; a file without it loads with none (its measure then counts the kept balls'
 * cells only). At most mastic_deleted rows, checked before reading. */
static void read_void_sites(reader *r, hid_t fid, adem_specimen *s)
{
    s->void_pos = NULL, s->n_void_sites = 0;
    if (H5Lexists(fid, "mastic/void_position", H5P_DEFAULT) <= 0) return;
    const ds_spec d = {"mastic", "void_position", IO_F64, 3, C_MASTIC, 0, 0};
    hsize_t rows = 0;
    hid_t ds = ds_open(r, fid, &d, &rows);
    if (!r->st && rows > (hsize_t)s->mastic_deleted)
        fail(r, ADEM_ERR_FORMAT, "dataset /mastic/void_position has %llu rows, more than the "
             "%lld deleted sites", (unsigned long long)rows, (long long)s->mastic_deleted);
    if (!r->st) {
        s->void_pos = malloc(((size_t)rows + 1) * 3 * sizeof(double));
        if (!s->void_pos)
            r->st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_load: out of memory for "
                              "/mastic/void_position");
        else if (rows > 0 &&
                 H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s->void_pos) < 0)
            fail(r, ADEM_ERR_FORMAT, "dataset /mastic/void_position cannot be read (truncated or "
                 "damaged file?)");
        else
            s->n_void_sites = (int64_t)rows;
    }
    if (ds >= 0) H5Dclose(ds);
}

/* The first value of v[0..n) that is not finite (or not > 0 if positive), or -1. */
static int64_t first_bad(const double *v, int64_t n, int positive)
{
    for (int64_t i = 0; i < n; ++i)
        if (!isfinite(v[i]) || (positive && !(v[i] > 0.0))) return i;
    return -1;
}

static void check_values(reader *r, const char *name, const double *v, int64_t rows, int width,
                         int positive)
{
    int64_t i = r->st ? -1 : first_bad(v, rows * width, positive);
    if (i >= 0)
        fail(r, ADEM_ERR_FORMAT, "%s row %lld holds %g, which must be finite%s", name,
             (long long)(i / width), v[i], positive ? " and > 0" : "");
}

/* The first row of the points v[0..3 rows) outside the box [lo - e, hi + e] with e = hi - lo
 * (far beyond anything a specimen holds: the grids and rasters built on the box then stay
 * within an int), or -1. */
static int64_t first_far(const double *v, int64_t rows, const double *lo, const double *hi)
{
    for (int64_t i = 0; i < rows; ++i)
        for (int k = 0; k < 3; ++k) {
            double e = hi[k] - lo[k];
            if (!(v[3 * i + k] >= lo[k] - e && v[3 * i + k] <= hi[k] + e)) return i;
        }
    return -1;
}

static void check_near(reader *r, const adem_specimen *s, const char *name, const double *v,
                       int64_t rows)
{
    int64_t i = r->st ? -1 : first_far(v, rows, s->lo, s->hi);
    if (i >= 0)
        fail(r, ADEM_ERR_FORMAT,
             "%s row %lld (%g, %g, %g) m lies far outside the box [%g, %g] x [%g, %g] x "
             "[%g, %g] m",
             name, (long long)i, v[3 * i], v[3 * i + 1], v[3 * i + 2], s->lo[0], s->hi[0],
             s->lo[1], s->hi[1], s->lo[2], s->hi[2]);
}

/* A sphere larger than the box along its longest side is no part of the specimen (a
 * pebble lies in its aggregate, which lies in the mould; a world's neighbour search would be
 * sized by it). */
static void check_radii(reader *r, const adem_specimen *s, const char *name, const double *v,
                        int64_t rows)
{
    double e = 0;
    for (int k = 0; k < 3; ++k) e = fmax(e, s->hi[k] - s->lo[k]);
    for (int64_t i = 0; i < rows && !r->st; ++i)
        if (!(v[i] <= e))
            fail(r, ADEM_ERR_FORMAT,
                 "%s row %lld holds %g m, more than the box's longest side of %g m", name,
                 (long long)i, v[i], e);
}

static int check_offsets(reader *r, const int64_t *off, int64_t n, int64_t total, const char *name)
{
    if (r->st) return -1;
    int ok = off[0] == 0 && off[n] == total;
    for (int64_t i = 0; i < n && ok; ++i)
        ok = off[i] <= off[i + 1];
    if (!ok)
        fail(r, ADEM_ERR_FORMAT,
             "/aggregates/%s is not a non-decreasing offset table from 0 to %lld", name,
             (long long)total);
    return ok ? 0 : -1;
}

static void read_file(reader *r, hid_t fid, adem_specimen *s)
{
    char fmt[64];
    int32_t schema = 0, loose = 0;
    if (read_string_attr(r, fid, "format", fmt, sizeof fmt)) return;
    if (strcmp(fmt, FORMAT_NAME) != 0) {
        fail(r, ADEM_ERR_FORMAT, "a '%s' file, not '%s'", fmt, FORMAT_NAME);
        return;
    }
    if (read_attr(r, fid, "", "schema_version", H5T_NATIVE_INT32, 0, &schema)) return;
    if (schema > ADEM_SPECIMEN_SCHEMA_VERSION) {
        fail(r, ADEM_ERR_VERSION,
             "schema_version %d is newer than this library (%s), which reads %d to %d", schema,
             adem_version(), OLDEST_SCHEMA, ADEM_SPECIMEN_SCHEMA_VERSION);
        return;
    }
    if (schema < OLDEST_SCHEMA) {
        fail(r, ADEM_ERR_FORMAT, "schema_version %d is not a specimen schema (%d to %d)", schema,
             OLDEST_SCHEMA, ADEM_SPECIMEN_SCHEMA_VERSION);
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
    if (loose != 0 && loose != 1)
        fail(r, ADEM_ERR_FORMAT, "attribute /loose = %d is not 0 or 1", loose);
    for (int k = 0; k < 3; ++k)
        if (!(isfinite(s->lo[k]) && isfinite(s->hi[k]) && s->lo[k] < s->hi[k]))
            fail(r, ADEM_ERR_FORMAT,
                 "the box /lo, /hi [%g, %g] m along axis %d is not finite "
                 "and increasing",
                 s->lo[k], s->hi[k], k);
    if (s->unplaced < 0 || s->mastic_sites < 0 || s->mastic_deleted < 0 ||
        s->compaction_steps < 0 || !(isfinite(s->share_volume) && s->share_volume >= 0.0))
        fail(r, ADEM_ERR_FORMAT,
             "a negative count or share_volume in the root attributes (unplaced %lld, "
             "mastic_sites %lld, mastic_deleted %lld, compaction_steps %lld, share_volume %g)",
             (long long)s->unplaced, (long long)s->mastic_sites, (long long)s->mastic_deleted,
             (long long)s->compaction_steps, s->share_volume);
    if (r->st) return;
    s->loose = loose;
    const char *groups[] = {"def", "aggregates", "pebbles", "mastic", "bonds"};
    for (size_t i = 0; i < sizeof groups / sizeof *groups; ++i)
        if (H5Lexists(fid, groups[i], H5P_DEFAULT) <= 0) {
            fail(r, ADEM_ERR_FORMAT, "group /%s is missing", groups[i]);
            return;
        }
    hid_t g = H5Gopen2(fid, "def", H5P_DEFAULT);
    if (g < 0) {
        fail(r, ADEM_ERR_FORMAT, "/def is not a group");
        return;
    }
    adem_specimen_def_init(&s->def);
    read_fields(r, g, "/def", &s->def, def_fields, N_DEF_FIELDS);
    for (size_t i = 0; i < N_DEF_FIELDS_LATE && !r->st; ++i)
        if (H5Aexists(g, def_fields_late[i].name) > 0)
            read_fields(r, g, "/def", &s->def, def_fields_late + i, 1);
    H5Gclose(g);
    if (r->st) return;
    adem_status st = adem_spc_validate(&s->def, &s->design);
    if (st) {
        char msg[600];
        snprintf(msg, sizeof msg, "%s", adem_last_error());
        fail(r, ADEM_ERR_FORMAT, "/def is invalid: %s", msg);
        return;
    }
    double rm = 0;
    g = H5Gopen2(fid, "mastic", H5P_DEFAULT);
    if (g < 0) {
        fail(r, ADEM_ERR_FORMAT, "/mastic is not a group");
        return;
    }
    read_attr(r, g, "/mastic", "radius", H5T_NATIVE_DOUBLE, 0, &rm);
    H5Gclose(g);
    if (!r->st && rm != s->def.mastic_radius)
        fail(r, ADEM_ERR_FORMAT, "/mastic radius %g m differs from /def mastic_radius %g m", rm,
             s->def.mastic_radius);

    /* the section's attributes first: a plane section has datasets of its own */
    int plane = 0;
    if (!r->st && H5Lexists(fid, "section", H5P_DEFAULT) > 0) {
        g = H5Gopen2(fid, "section", H5P_DEFAULT);
        if (g < 0) {
            fail(r, ADEM_ERR_FORMAT, "/section is not a group");
            return;
        }
        int32_t axis = -1;
        read_attr(r, g, "/section", "point", H5T_NATIVE_DOUBLE, 3, s->sec_point);
        read_attr(r, g, "/section", "normal", H5T_NATIVE_DOUBLE, 3, s->sec_normal);
        read_attr(r, g, "/section", "thickness", H5T_NATIVE_DOUBLE, 0, &s->sec_thickness);
        read_attr(r, g, "/section", "cut_axis", H5T_NATIVE_INT32, 0, &axis);
        read_attr(r, g, "/section", "max_protrusion", H5T_NATIVE_DOUBLE, 0, &s->sec_protrusion);
        s->is_section = 1;
        s->cut_axis = axis;
        plane = !r->st && H5Aexists(g, "plane") > 0;
        if (plane) read_fields(r, g, "/section", &s->plane, plane_fields, N_PLANE_FIELDS);
        H5Gclose(g);
        const double *p = s->sec_point, *nv = s->sec_normal;
        double nn = nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2];
        if (!r->st && (axis < -1 || axis > 2))
            fail(r, ADEM_ERR_FORMAT, "/section cut_axis %d is not -1 (oblique), 0, 1 or 2", axis);
        if (!r->st &&
            !(isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]) && isfinite(nn) &&
              fabs(nn - 1.0) < 1e-9 && isfinite(s->sec_thickness) && s->sec_thickness >= 0.0 &&
              isfinite(s->sec_protrusion) && s->sec_protrusion >= 0.0))
            fail(r, ADEM_ERR_FORMAT,
                 "/section point (%g, %g, %g) m, normal (%g, %g, %g), thickness %g m or "
                 "max_protrusion %g m is not finite, unit or >= 0",
                 p[0], p[1], p[2], nv[0], nv[1], nv[2], s->sec_thickness, s->sec_protrusion);
        if (!r->st && axis >= 0 && !(fabs(fabs(nv[axis]) - 1.0) <= 1e-12))
            fail(r, ADEM_ERR_FORMAT, "/section normal (%g, %g, %g) is not along the cut axis %d",
                 nv[0], nv[1], nv[2], axis);
        /* (the slab's box is the mould's cut down to it: it must meet the mould) */
        if (!r->st && axis >= 0 &&
            !(p[axis] - 0.5 * s->sec_thickness <= s->hi[axis] &&
              p[axis] + 0.5 * s->sec_thickness >= s->lo[axis]))
            fail(r, ADEM_ERR_FORMAT,
                 "/section point %g m +- thickness / 2 = %g m along the cut axis %d misses the "
                 "box [%g, %g] m",
                 p[axis], 0.5 * s->sec_thickness, axis, s->lo[axis], s->hi[axis]);
        if (plane && !r->st && (s->plane.axis < 0 || s->plane.axis > 2 || s->plane.axis != axis))
            fail(r, ADEM_ERR_FORMAT, "/section axis %d is not the cut axis %d", s->plane.axis,
                 axis);
    }
    if (r->st) return;
    /* a box specimen's volumes are its box's: the mould's for a generated one (the same
     * numbers: lo = 0, hi = the mould's size), a slice's own (adem_specimen_slice_create keeps
     * the source's def) */
    if (!s->is_section && !s->loose && !s->design.cylinder) {
        s->design.mould_volume = 1.0;
        for (int k = 0; k < 3; ++k) {
            s->design.mould_size[k] = s->hi[k] - s->lo[k];
            s->design.mould_volume *= s->design.mould_size[k];
        }
    }

    read_datasets(r, fid, s, plane);
    if (r->st) return;
    read_void_sites(r, fid, s);
    if (r->st) return;
    const int64_t na = s->n_agg, np = s->n_peb;
    check_values(r, "/aggregates/sieve_size", s->agg_size, na, 1, 1);
    check_values(r, "/aggregates/volume", s->agg_volume, na, 1, 1);
    check_values(r, "/aggregates/volume_error", s->agg_err, na, 1, 0);
    check_values(r, "/aggregates/shape_error", s->agg_shape_err, na, 1, 0);
    check_values(r, "/aggregates/centroid", s->agg_centroid, na, 3, 0);
    check_values(r, "/aggregates/extent", s->agg_extent, na, 3, 0);
    check_values(r, "/aggregates/angularity", s->agg_angularity, na, 1, 0);
    check_values(r, "/aggregates/vertices", s->vert, s->n_vert, 3, 0);
    check_values(r, "/pebbles/position", s->peb_pos, np, 3, 0);
    check_values(r, "/pebbles/radius", s->peb_rad, np, 1, 1);
    check_radii(r, s, "/pebbles/radius", s->peb_rad, np);
    check_values(r, "/mastic/position", s->mastic_pos, s->n_mastic, 3, 0);
    check_values(r, "/mastic/void_position", s->void_pos, s->n_void_sites, 3, 0);
    check_near(r, s, "/aggregates/centroid", s->agg_centroid, na);
    check_near(r, s, "/aggregates/vertices", s->vert, s->n_vert);
    check_near(r, s, "/pebbles/position", s->peb_pos, np);
    check_near(r, s, "/mastic/position", s->mastic_pos, s->n_mastic);
    check_near(r, s, "/mastic/void_position", s->void_pos, s->n_void_sites);
    for (int k = 0; k < 3 && !r->st; ++k)
        if (!((s->hi[k] - s->lo[k]) / s->def.mastic_radius <= 1e6))
            fail(r, ADEM_ERR_FORMAT,
                 "the box is %g m along axis %d, more than 1e6 mastic radii of %g m", s->hi[k] - s->lo[k],
                 k, s->def.mastic_radius);
    check_offsets(r, s->peb_off, na, np, "pebble_offset");
    check_offsets(r, s->vert_off, na, s->n_vert, "vertex_offset");
    check_offsets(r, s->face_off, na, s->n_face, "face_offset");
    if (r->st) return;
    for (int64_t a = 0; a < na; ++a)
        for (int64_t f = 3 * s->face_off[a]; f < 3 * s->face_off[a + 1]; ++f)
            if (s->face[f] < 0 || s->face[f] >= s->vert_off[a + 1] - s->vert_off[a]) {
                fail(r, ADEM_ERR_FORMAT,
                     "/aggregates/faces row %lld refers to vertex %d outside aggregate %lld",
                     (long long)(f / 3), s->face[f], (long long)a);
                return;
            }
    const int64_t nm = s->n_mastic;
    for (int64_t b = 0; b < s->n_bond; ++b)
        for (int k = 0; k < 2; ++k) {
            int64_t body = s->bond_body[2 * b + k];
            int32_t p = s->bond_peb[2 * b + k];
            int ok = body >= 0 && body < na + nm &&
                     (body < na ? p >= 0 && p < s->peb_off[body + 1] - s->peb_off[body] : p == -1);
            ok = ok && (s->bond_type[b] == ADEM_BOND_MASTIC_MASTIC ||
                        s->bond_type[b] == ADEM_BOND_MASTIC_AGGREGATE);
            if (!ok) {
                fail(r, ADEM_ERR_FORMAT,
                     "/bonds row %lld (body %lld, pebble %d, type %d) is out of range",
                     (long long)b, (long long)body, p, s->bond_type[b]);
                return;
            }
        }
    if (plane) {
        adem_spc_plane *P = &s->plane;
        check_values(r, "/section/polygon_vertices", P->poly_v, P->n_poly_v, 3, 0);
        check_near(r, s, "/section/polygon_vertices", P->poly_v, P->n_poly_v);
        check_values(r, "/section/polygon_area", P->poly_area, na, 1, 0);
        check_values(r, "/section/union_area", P->union_area, na, 1, 0);
        check_values(r, "/section/union_volume", P->union_volume, na, 1, 0);
        check_values(r, "/section/polygon_shape_error", P->shape_err, na, 1, 0);
        if (r->st) return;
        int ok = P->poly_off[0] == 0 && P->poly_off[na] == P->n_poly_v;
        for (int64_t a = 0; a < na && ok; ++a)
            ok = P->poly_off[a + 1] - P->poly_off[a] >= 3;
        if (!ok) {
            fail(r, ADEM_ERR_FORMAT,
                 "/section/polygon_offset is not an offset table from 0 to %lld with 3 or more "
                 "vertices per polygon",
                 (long long)P->n_poly_v);
            return;
        }
        P->iu = P->axis == 0 ? 1 : 0;
        P->iv = P->axis == 2 ? 1 : 2;
        /* the section's rectangle lies in the mould's box, and its raster (pixels of a
         * twentieth of the mastic radius, adem_plane_section_stats) within 32768 pixels a
         * side: a 1 GB raster at most (the default slab's is 6000 x 1000) */
        const int ax[2] = {P->iu, P->iv};
        const double px = s->def.mastic_radius / 20.0;
        for (int k = 0; k < 2 && !r->st; ++k) {
            double lo = P->rect_lo[k], hi = P->rect_hi[k];
            double tol = s->def.mastic_radius + 1e-9 * (s->hi[ax[k]] - s->lo[ax[k]]);
            if (!(isfinite(lo) && isfinite(hi) && lo < hi && lo >= s->lo[ax[k]] - tol &&
                  hi <= s->hi[ax[k]] + tol && (hi - lo) / px <= 32768.0))
                fail(r, ADEM_ERR_FORMAT,
                     "/section rect [%g, %g] m along axis %d is not increasing inside the box "
                     "[%g, %g] m (or its raster is over 32768 pixels)",
                     lo, hi, ax[k], s->lo[ax[k]], s->hi[ax[k]]);
        }
        const int64_t cnt[] = {P->chips_removed, P->lattice_sites, P->relocated,
                               P->gap_filled,    P->relaxed,       P->deleted,
                               P->stray_deleted, P->attach_added,  P->attach_moved,
                               P->dropped};
        int fine = !r->st && isfinite(P->position) && adem_nonneg(P->min_chip_area) &&
                 adem_nonneg(P->air_target_pct) && P->air_target_pct < 100.0 &&
                 P->pebble_max >= 1 && P->pebble_max <= 1000 && P->rows >= 0 &&
                 adem_nonneg(P->row_spacing_ratio) && adem_nonneg(P->area_before) &&
                 adem_nonneg(P->base_void_area);
        for (size_t k = 0; k < sizeof cnt / sizeof cnt[0]; ++k) fine = fine && cnt[k] >= 0;
        if (!r->st && !fine) {
            fail(r, ADEM_ERR_FORMAT,
                 "/section: a plane-section attribute is out of range (position %g m, "
                 "air_target_pct %g, min_chip_area %g m^2, pebble_max %d, rows %d, or a "
                 "negative count or area)",
                 P->position, P->air_target_pct, P->min_chip_area, (int)P->pebble_max,
                 (int)P->rows);
            return;
        }
        if (r->st) return;
        P->on = 1;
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
        r.st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_load: out of memory");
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
