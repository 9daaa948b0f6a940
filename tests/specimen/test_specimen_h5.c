/* The specimen file (adem_specimen_save / adem_specimen_load, schema in specimen.h): round
 * trips bit for bit (a box, a section, a plane section, and a file of the previous schema 1);
 * the layout (chunked, deflated, checksummed datasets with units, the XDMF beside it); and
 * hostile files, each edited with the HDF5 API from a good one, that must each give an error
 * status and a message naming adem_specimen_load and what is wrong, never a crash (the suite
 * runs under ASan in CI). */
#include "testutil.h"

#include "specimen/specimen_impl.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

Suite *specimen_h5_suite(void);

static adem_specimen *g_box, *g_sec, *g_plane;

/* A small box as tests/python/test_specimen.py's (a fraction of a second), an axis cut of
 * it and its plane section. */
static void setup(void)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    d.mould = ADEM_MOULD_BOX;
    d.mould_size[0] = 0.03, d.mould_size[1] = 0.03, d.mould_size[2] = 0.025;
    d.pebble_max = 8;
    d.mastic_fill_spacing = 1.7; /* (not the default: the file must keep it) */
    adem_specimen_generate(&g_box, &d);
    if (!g_box) return;
    const double point[3] = {0.015, 0.015, 0.012}, nz[3] = {0, 0, 1};
    adem_specimen_section(&g_sec, g_box, point, nz, 0);
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    adem_specimen_plane_section_create(&g_plane, g_box, &pd);
}

static void teardown(void)
{
    adem_specimen_destroy(g_box);
    adem_specimen_destroy(g_sec);
    adem_specimen_destroy(g_plane);
    g_box = g_sec = g_plane = NULL;
}

static void tmp_path(char *buf, size_t n, const char *name)
{
    const char *dir = getenv("TMPDIR");
    snprintf(buf, n, "%s/adem_spch5_%ld_%s", dir && *dir ? dir : "/tmp", (long)getpid(), name);
}

/* ---------------------------------------------------------------- bit for bit */

#define SAME(field)                                                                                \
    ck_assert_msg(memcmp(&a->field, &b->field, sizeof a->field) == 0, #field " differs")
#define SAME_ARR(field, n)                                                                         \
    ck_assert_msg((n) == 0 || memcmp(a->field, b->field, (size_t)(n) * sizeof *a->field) == 0,     \
                  #field " differs")

/* Every field of the two specimens that a file holds, byte for byte. */
static void assert_same(const adem_specimen *a, const adem_specimen *b)
{
    SAME(def);
    SAME(design);
    SAME(lo);
    SAME(hi);
    SAME(loose);
    SAME(unplaced);
    SAME(compaction_steps);
    SAME(n_agg);
    SAME(n_peb);
    SAME(n_vert);
    SAME(n_face);
    SAME(n_mastic);
    SAME(n_bond);
    SAME(mastic_sites);
    SAME(mastic_deleted);
    SAME(share_volume);
    const int64_t na = a->n_agg;
    SAME_ARR(agg_size, na);
    SAME_ARR(agg_volume, na);
    SAME_ARR(agg_err, na);
    SAME_ARR(agg_shape_err, na);
    SAME_ARR(agg_centroid, 3 * na);
    SAME_ARR(agg_extent, 3 * na);
    SAME_ARR(agg_angularity, na);
    SAME_ARR(peb_off, na + 1);
    SAME_ARR(vert_off, na + 1);
    SAME_ARR(face_off, na + 1);
    SAME_ARR(peb_pos, 3 * a->n_peb);
    SAME_ARR(peb_rad, a->n_peb);
    SAME_ARR(vert, 3 * a->n_vert);
    SAME_ARR(face, 3 * a->n_face);
    SAME_ARR(mastic_pos, 3 * a->n_mastic);
    SAME(n_void_sites);
    SAME_ARR(void_pos, 3 * a->n_void_sites);
    SAME_ARR(bond_body, 2 * a->n_bond);
    SAME_ARR(bond_peb, 2 * a->n_bond);
    SAME_ARR(bond_type, a->n_bond);
    SAME(is_section);
    SAME(cut_axis);
    SAME(sec_point);
    SAME(sec_normal);
    SAME(sec_thickness);
    SAME(sec_protrusion);
    SAME(plane.on);
    if (!a->plane.on) return;
    SAME(plane.axis);
    SAME(plane.iu);
    SAME(plane.iv);
    SAME(plane.position);
    SAME(plane.rect_lo);
    SAME(plane.rect_hi);
    SAME(plane.air_target_pct);
    SAME(plane.min_chip_area);
    SAME(plane.pebble_max);
    SAME(plane.rows);
    SAME(plane.seed);
    SAME(plane.row_spacing_ratio);
    SAME(plane.area_before);
    SAME(plane.base_void_area);
    SAME(plane.chips_removed);
    SAME(plane.lattice_sites);
    SAME(plane.relocated);
    SAME(plane.gap_filled);
    SAME(plane.relaxed);
    SAME(plane.deleted);
    SAME(plane.stray_deleted);
    SAME(plane.attach_added);
    SAME(plane.attach_moved);
    SAME(plane.dropped);
    SAME(plane.n_poly_v);
    SAME_ARR(plane.poly_area, na);
    SAME_ARR(plane.union_area, na);
    SAME_ARR(plane.union_volume, na);
    SAME_ARR(plane.shape_err, na);
    SAME_ARR(plane.poly_off, na + 1);
    SAME_ARR(plane.poly_v, 3 * a->plane.n_poly_v);
}

static void round_trip(const adem_specimen *s, const char *name)
{
    char path[512];
    tmp_path(path, sizeof path, name);
    ADEM_OK_OR_FAIL(adem_specimen_save(s, path));
    adem_specimen *t = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_load(&t, path));
    assert_same(s, t);
    adem_specimen_destroy(t);
    remove(path);
    char *x = malloc(strlen(path) + 8);
    strcpy(x, path);
    strcpy(x + strlen(x) - 3, ".xdmf");
    remove(x);
    free(x);
}

START_TEST(test_round_trip_bit_for_bit)
{
    ck_assert_ptr_nonnull(g_box);
    ck_assert_ptr_nonnull(g_sec);
    ck_assert_ptr_nonnull(g_plane);
    ck_assert(g_box->n_mastic > 0 && g_box->n_bond > 0 && g_sec->cut_axis == 2 &&
              g_plane->plane.on);
    round_trip(g_box, "box.h5");
    round_trip(g_sec, "sec.h5");
    round_trip(g_plane, "plane.h5");
    /* a def field added after the first schema 2 files (mastic_fill_spacing): a file without
     * it loads with adem_specimen_def_init's value */
    char path[512];
    tmp_path(path, sizeof path, "late.h5");
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    ck_assert(f >= 0);
    ck_assert(H5Adelete_by_name(f, "def", "mastic_fill_spacing", H5P_DEFAULT) >= 0);
    H5Fclose(f);
    adem_specimen *t = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_load(&t, path));
    adem_specimen_def d0, dt;
    adem_specimen_def_init(&d0);
    ADEM_OK_OR_FAIL(adem_specimen_get_def(t, &dt));
    ck_assert(dt.mastic_fill_spacing == d0.mastic_fill_spacing && d0.mastic_fill_spacing != 1.7);
    adem_specimen_destroy(t);
    remove(path);
    strcpy(path + strlen(path) - 3, ".xdmf");
    remove(path);
}
END_TEST

/* ---------------------------------------------------------------- the layout */

static int has_string_attr(hid_t loc, const char *name, const char *value)
{
    if (H5Aexists(loc, name) <= 0) return 0;
    char buf[256] = {0};
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a);
    int ok = H5Tget_class(t) == H5T_STRING && H5Tget_size(t) < sizeof buf &&
             H5Aread(a, t, buf) >= 0 && strcmp(buf, value) == 0;
    H5Tclose(t);
    H5Aclose(a);
    return ok;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    size_t got = fread(s, 1, (size_t)n, f);
    s[got] = '\0';
    fclose(f);
    return s;
}

START_TEST(test_layout_and_xdmf)
{
    ck_assert_ptr_nonnull(g_box);
    char path[512], xdmf[520];
    tmp_path(path, sizeof path, "layout.h5");
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    hid_t fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    ck_assert(fid >= 0);
    int32_t schema = 0;
    hid_t a = H5Aopen(fid, "schema_version", H5P_DEFAULT);
    H5Aread(a, H5T_NATIVE_INT32, &schema);
    H5Aclose(a);
    ck_assert_int_eq(schema, ADEM_SPECIMEN_SCHEMA_VERSION);
    ck_assert_int_eq(schema, 2);
    static const struct {
        const char *path, *units;
    } ds[] = {{"/pebbles/position", "m"},    {"/pebbles/radius", "m"},
              {"/mastic/position", "m"},     {"/mastic/radius", "m"},
              {"/aggregates/volume", "m^3"}, {"/aggregates/shape_error", "1"},
              {"/bonds/body", NULL},         {"/aggregates/faces", NULL}};
    for (size_t i = 0; i < sizeof ds / sizeof *ds; ++i) {
        hid_t d = H5Dopen2(fid, ds[i].path, H5P_DEFAULT);
        ck_assert_msg(d >= 0, "%s is missing", ds[i].path);
        hid_t p = H5Dget_create_plist(d);
        ck_assert_msg(H5Pget_layout(p) == H5D_CHUNKED, "%s is not chunked", ds[i].path);
        int deflate = 0, fletcher = 0, shuffle = 0, nf = H5Pget_nfilters(p);
        for (int k = 0; k < nf; ++k) {
            unsigned flags, cd[8];
            size_t ncd = 8;
            H5Z_filter_t f = H5Pget_filter2(p, (unsigned)k, &flags, &ncd, cd, 0, NULL, NULL);
            deflate |= f == H5Z_FILTER_DEFLATE, fletcher |= f == H5Z_FILTER_FLETCHER32;
            shuffle |= f == H5Z_FILTER_SHUFFLE;
        }
        ck_assert_msg(deflate && fletcher && shuffle,
                      "%s: filters deflate %d fletcher32 %d shuffle %d", ds[i].path, deflate,
                      fletcher, shuffle);
        if (ds[i].units)
            ck_assert_msg(has_string_attr(d, "units", ds[i].units), "%s has no units '%s'",
                          ds[i].path, ds[i].units);
        else
            ck_assert_msg(H5Aexists(d, "units") == 0, "%s (indices) has units", ds[i].path);
        H5Pclose(p);
        H5Dclose(d);
    }
    /* the vertex cells and the mastic's radii for viewing */
    int64_t n = g_box->n_mastic, *id = malloc((size_t)n * sizeof *id);
    double *r = malloc((size_t)n * sizeof *r);
    hid_t d = H5Dopen2(fid, "/mastic/id", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, id);
    H5Dclose(d);
    d = H5Dopen2(fid, "/mastic/radius", H5P_DEFAULT);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r);
    H5Dclose(d);
    for (int64_t i = 0; i < n; ++i)
        ck_assert(id[i] == i && r[i] == g_box->def.mastic_radius);
    free(id), free(r);
    H5Fclose(fid);

    /* the XDMF: both grids with their counts and datasets (ParaView loads it in the paraview
     * suite, tests/python/paraview_specimen.py) */
    snprintf(xdmf, sizeof xdmf, "%.*s.xdmf", (int)(strlen(path) - 3), path);
    char *x = slurp(xdmf);
    ck_assert_msg(x != NULL, "%s was not written", xdmf);
    const char *base = strrchr(path, '/') + 1;
    char want[4][700];
    snprintf(want[0], sizeof want[0], "NumberOfElements=\"%lld\"", (long long)g_box->n_peb);
    snprintf(want[1], sizeof want[1], "NumberOfElements=\"%lld\"", (long long)g_box->n_mastic);
    snprintf(want[2], sizeof want[2], "%s:/pebbles/radius", base);
    snprintf(want[3], sizeof want[3], "%s:/mastic/position", base);
    for (int k = 0; k < 4; ++k)
        ck_assert_msg(strstr(x, want[k]) != NULL, "the XDMF lacks '%s'", want[k]);
    ck_assert(strstr(x, "</Xdmf>") != NULL);
    free(x);
    remove(xdmf);
    remove(path);
}
END_TEST

/* ---------------------------------------------------------------- the previous schema */

/* Rewrites a file of this library as schema 1 had it: every dataset contiguous, no filters,
 * no units, no ids, no mastic radius dataset, no root units. */
static const char *const all_ds[] = {"/aggregates/sieve_size",
                                     "/aggregates/volume",
                                     "/aggregates/volume_error",
                                     "/aggregates/shape_error",
                                     "/aggregates/centroid",
                                     "/aggregates/extent",
                                     "/aggregates/angularity",
                                     "/aggregates/pebble_offset",
                                     "/aggregates/vertex_offset",
                                     "/aggregates/face_offset",
                                     "/aggregates/vertices",
                                     "/aggregates/faces",
                                     "/pebbles/position",
                                     "/pebbles/radius",
                                     "/mastic/position",
                                     "/bonds/body",
                                     "/bonds/pebble",
                                     "/bonds/type"};

static void to_schema1(const char *path)
{
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    ck_assert(fid >= 0);
    for (size_t i = 0; i < sizeof all_ds / sizeof *all_ds; ++i) {
        hid_t d = H5Dopen2(fid, all_ds[i], H5P_DEFAULT);
        hid_t ft = H5Dget_type(d), sp = H5Dget_space(d);
        hid_t mt = H5Tget_native_type(ft, H5T_DIR_DEFAULT);
        hssize_t n = H5Sget_simple_extent_npoints(sp);
        int rank = H5Sget_simple_extent_ndims(sp);
        hsize_t dims[2];
        H5Sget_simple_extent_dims(sp, dims, NULL);
        void *buf = malloc((size_t)n * H5Tget_size(mt) + 1);
        if (n) H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
        H5Dclose(d);
        H5Sclose(sp);
        H5Ldelete(fid, all_ds[i], H5P_DEFAULT);
        sp = H5Screate_simple(rank, dims, NULL);
        d = H5Dcreate2(fid, all_ds[i], ft, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        ck_assert(d >= 0);
        if (n) ck_assert(H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0);
        H5Dclose(d);
        H5Sclose(sp);
        H5Tclose(mt);
        H5Tclose(ft);
        free(buf);
    }
    H5Ldelete(fid, "/pebbles/id", H5P_DEFAULT);
    H5Ldelete(fid, "/mastic/id", H5P_DEFAULT);
    H5Ldelete(fid, "/mastic/radius", H5P_DEFAULT);
    H5Adelete(fid, "units");
    int32_t one = 1;
    hid_t a = H5Aopen(fid, "schema_version", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT32, &one);
    H5Aclose(a);
    H5Fclose(fid);
}

START_TEST(test_previous_schema_loads)
{
    ck_assert_ptr_nonnull(g_box);
    char path[512];
    tmp_path(path, sizeof path, "schema1.h5");
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    to_schema1(path);
    hid_t fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(fid, "/pebbles/position", H5P_DEFAULT), p = H5Dget_create_plist(d);
    ck_assert(H5Pget_layout(p) == H5D_CONTIGUOUS && H5Aexists(d, "units") == 0);
    H5Pclose(p), H5Dclose(d), H5Fclose(fid);
    adem_specimen *t = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_load(&t, path));
    assert_same(g_box, t);
    adem_specimen_destroy(t);
    remove(path);
    char xdmf[520];
    snprintf(xdmf, sizeof xdmf, "%.*s.xdmf", (int)(strlen(path) - 3), path);
    remove(xdmf);
}
END_TEST

/* ---------------------------------------------------------------- hostile files */

static char g_good[512], g_bad[512];

static void copy_file(const char *from, const char *to)
{
    FILE *f = fopen(from, "rb"), *g = fopen(to, "wb");
    ck_assert(f && g);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        ck_assert(fwrite(buf, 1, n, g) == n);
    fclose(f);
    fclose(g);
}

/* Sets element `index` (a flat index) of a dataset to *v of memory type mtype. */
static void set_elem(hid_t fid, const char *path, hsize_t index, hid_t mtype, const void *v)
{
    hid_t d = H5Dopen2(fid, path, H5P_DEFAULT), sp = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    size_t es = H5Tget_size(mtype);
    ck_assert((hsize_t)n > index);
    char *buf = malloc((size_t)n * es);
    H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
    memcpy(buf + index * es, v, es);
    ck_assert(H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0);
    free(buf);
    H5Sclose(sp);
    H5Dclose(d);
}

static void set_f64(hid_t fid, const char *path, hsize_t index, double v)
{
    set_elem(fid, path, index, H5T_NATIVE_DOUBLE, &v);
}

static void set_i64(hid_t fid, const char *path, hsize_t index, int64_t v)
{
    set_elem(fid, path, index, H5T_NATIVE_INT64, &v);
}

static void set_i32_attr(hid_t loc, const char *name, int32_t v)
{
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    ck_assert(a >= 0 && H5Awrite(a, H5T_NATIVE_INT32, &v) >= 0);
    H5Aclose(a);
}

/* Replaces `path` by a dataset of `type` and dims (rows, cols; cols 0: 1-D); chunked and
 * extensible, holding `data` (NULL: nothing written, no chunk allocated). */
static void replace_ds(hid_t fid, const char *path, hid_t type, hsize_t rows, hsize_t cols,
                       const void *data)
{
    H5Ldelete(fid, path, H5P_DEFAULT);
    hsize_t dims[2] = {rows, cols}, maxd[2] = {H5S_UNLIMITED, cols}, chunk[2] = {1024, cols};
    int rank = cols ? 2 : 1;
    hid_t sp = H5Screate_simple(rank, dims, maxd), p = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(p, rank, chunk);
    hid_t d = H5Dcreate2(fid, path, type, sp, H5P_DEFAULT, p, H5P_DEFAULT);
    ck_assert(d >= 0);
    if (data) ck_assert(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    H5Dclose(d);
    H5Pclose(p);
    H5Sclose(sp);
}

static hsize_t ds_rows(hid_t fid, const char *path)
{
    hid_t d = H5Dopen2(fid, path, H5P_DEFAULT), sp = H5Dget_space(d);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(sp, dims, NULL);
    H5Sclose(sp);
    H5Dclose(d);
    return dims[0];
}

static void e_radius_negative(hid_t f) { set_f64(f, "/pebbles/radius", 5, -1e-3); }
static void e_radius_nan(hid_t f) { set_f64(f, "/pebbles/radius", 0, NAN); }
static void e_radius_zero(hid_t f) { set_f64(f, "/pebbles/radius", 7, 0.0); }
static void e_position_inf(hid_t f) { set_f64(f, "/mastic/position", 4, INFINITY); }
static void e_vertex_nan(hid_t f) { set_f64(f, "/aggregates/vertices", 10, NAN); }
static void e_volume_negative(hid_t f) { set_f64(f, "/aggregates/volume", 1, -1e-9); }
static void e_bond_body(hid_t f)
{
    set_i64(f, "/bonds/body", 1, (int64_t)(g_box->n_agg + g_box->n_mastic));
}
static void e_bond_body_negative(hid_t f) { set_i64(f, "/bonds/body", 0, -3); }
static void e_bond_type(hid_t f)
{
    int32_t *t = malloc((size_t)g_box->n_bond * sizeof *t);
    memcpy(t, g_box->bond_type, (size_t)g_box->n_bond * sizeof *t);
    t[2] = 7;
    replace_ds(f, "/bonds/type", H5T_NATIVE_INT32, (hsize_t)g_box->n_bond, 0, t);
    free(t);
}
static void e_face_index(hid_t f)
{
    int32_t *t = malloc((size_t)(3 * g_box->n_face) * sizeof *t);
    memcpy(t, g_box->face, (size_t)(3 * g_box->n_face) * sizeof *t);
    t[4] = 100000;
    replace_ds(f, "/aggregates/faces", H5T_NATIVE_INT32, (hsize_t)g_box->n_face, 3, t);
    free(t);
}
static void e_offsets_decrease(hid_t f)
{
    set_i64(f, "/aggregates/pebble_offset", 2, g_box->peb_off[3] + 1);
}
static void e_offsets_total(hid_t f)
{
    set_i64(f, "/aggregates/vertex_offset", (hsize_t)g_box->n_agg, g_box->n_vert + 50);
}
static void e_huge_dims(hid_t f)
{
    /* a billion rows that the file does not store (no chunk written) */
    replace_ds(f, "/pebbles/radius", H5T_IEEE_F64LE, 1000000000ull, 0, NULL);
}
static void e_dims_over_limit(hid_t f)
{
    replace_ds(f, "/bonds/body", H5T_STD_I64LE, 3000000000ull, 2, NULL);
}
static void e_dims_inconsistent(hid_t f)
{
    replace_ds(f, "/pebbles/radius", H5T_NATIVE_DOUBLE, (hsize_t)g_box->n_peb - 1, 0,
               g_box->peb_rad);
}
static void e_agg_dims_inconsistent(hid_t f)
{
    replace_ds(f, "/aggregates/pebble_offset", H5T_NATIVE_INT64, (hsize_t)g_box->n_agg, 0,
               g_box->peb_off);
}
static void e_wrong_width(hid_t f)
{
    replace_ds(f, "/pebbles/position", H5T_NATIVE_DOUBLE, (hsize_t)g_box->n_peb, 2, g_box->peb_pos);
}
static void e_missing_ds(hid_t f) { H5Ldelete(f, "/aggregates/vertices", H5P_DEFAULT); }
static void e_missing_group(hid_t f) { H5Ldelete(f, "/bonds", H5P_DEFAULT); }
static void e_wrong_dtype(hid_t f)
{
    hsize_t n = ds_rows(f, "/pebbles/radius");
    int32_t *v = calloc(n, sizeof *v);
    replace_ds(f, "/pebbles/radius", H5T_NATIVE_INT32, n, 0, v);
    free(v);
}
static void e_wrong_int_size(hid_t f)
{
    /* int64 where the reader wants int32: values would be clamped */
    hsize_t n = ds_rows(f, "/bonds/type");
    int64_t *v = calloc(n, sizeof *v);
    replace_ds(f, "/bonds/type", H5T_NATIVE_INT64, n, 0, v);
    free(v);
}
static void e_string_dtype(hid_t f)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 8);
    hsize_t n = ds_rows(f, "/pebbles/radius");
    char *v = calloc(n, 8);
    replace_ds(f, "/pebbles/radius", t, n, 0, v);
    free(v);
    H5Tclose(t);
}
static void e_newer_schema(hid_t f) { set_i32_attr(f, "schema_version", 3); }
static void e_schema_zero(hid_t f) { set_i32_attr(f, "schema_version", 0); }
static void e_no_schema(hid_t f) { H5Adelete(f, "schema_version"); }
static void e_def_enum(hid_t f)
{
    hid_t g = H5Gopen2(f, "def", H5P_DEFAULT);
    set_i32_attr(g, "mould", 9);
    H5Gclose(g);
}
static void e_box_inverted(hid_t f)
{
    double hi[3] = {-1, 0.03, 0.025};
    hid_t a = H5Aopen(f, "hi", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, hi);
    H5Aclose(a);
}
static void e_cut_axis(hid_t f)
{
    hid_t g = H5Gopen2(f, "section", H5P_DEFAULT);
    set_i32_attr(g, "cut_axis", 5);
    H5Gclose(g);
}
static void e_cut_axis_7(hid_t f)
{
    /* issue 15: a cut axis of 7 indexed the 3-vectors of adem_specimen_bounds out of bounds */
    hid_t g = H5Gopen2(f, "section", H5P_DEFAULT);
    set_i32_attr(g, "cut_axis", 7);
    H5Gclose(g);
}
static void e_dims_2p61(hid_t f)
{
    /* issue 15: 2^61 rows x 8 bytes wrap to 0 in size_t */
    replace_ds(f, "/pebbles/radius", H5T_IEEE_F64LE, (hsize_t)1 << 61, 0, NULL);
}
static void set_f64_attr(hid_t loc, const char *name, double v)
{
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    ck_assert(a >= 0 && H5Awrite(a, H5T_NATIVE_DOUBLE, &v) >= 0);
    H5Aclose(a);
}
/* issue 15: a mastic radius of 0 or NaN made adem_spc_max_overlap loop forever */
static void e_mastic_radius(hid_t f, double r)
{
    hid_t g = H5Gopen2(f, "def", H5P_DEFAULT);
    set_f64_attr(g, "mastic_radius", r);
    H5Gclose(g);
    g = H5Gopen2(f, "mastic", H5P_DEFAULT);
    set_f64_attr(g, "radius", r);
    H5Gclose(g);
}
static void e_mastic_radius_zero(hid_t f) { e_mastic_radius(f, 0.0); }
static void e_mastic_radius_nan(hid_t f) { e_mastic_radius(f, NAN); }
/* found by tests/fuzz: a slab point outside the mould gave a bounding box with lo > hi */
static void e_cut_point_outside(hid_t f)
{
    double pt[3] = {0.01, 0.01, 5.0};
    hid_t g = H5Gopen2(f, "section", H5P_DEFAULT), a = H5Aopen(g, "point", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, pt);
    H5Aclose(a);
    H5Gclose(g);
}
/* found by tests/fuzz: a section rectangle of 1e9 m made the statistics' raster overflow an
 * int (UBSan) and ask for 1e24 pixels */
static void e_plane_rect_huge(hid_t f)
{
    double hi[2] = {1e9, 1e9};
    hid_t g = H5Gopen2(f, "section", H5P_DEFAULT), a = H5Aopen(g, "rect_hi", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, hi);
    H5Aclose(a);
    H5Gclose(g);
}
/* found by tests/fuzz: a polygon vertex 1e9 m away overflowed the raster's int indices */
static void e_plane_polygon_far(hid_t f) { set_f64(f, "/section/polygon_vertices", 4, 1e9); }
static void e_pebble_far(hid_t f) { set_f64(f, "/pebbles/position", 3, -1e6); }
/* found by tests/fuzz: a 'format' of two strings was read past its 64-byte buffer (ASan) */
static void e_format_array(hid_t f)
{
    H5Adelete(f, "format");
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 60);
    hsize_t two = 2;
    hid_t sp = H5Screate_simple(1, &two, NULL);
    hid_t a = H5Acreate2(f, "format", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    char v[120];
    memset(v, 'x', sizeof v);
    ck_assert(a >= 0 && H5Awrite(a, t, v) >= 0);
    H5Aclose(a), H5Sclose(sp), H5Tclose(t);
}
/* found by tests/fuzz: a pebble radius of 1e12 m in a 12 mm specimen was loaded, and the
 * world's neighbour search cast its reach in cells (1e15) to an int (UBSan) */
static void e_pebble_radius_huge(hid_t f) { set_f64(f, "/pebbles/radius", 3, 1e12); }
/* found by tests/fuzz: a /def threads of 2^31 - 1 was loaded and used as the OpenMP team of
 * the statistics (gcc's libgomp ends the process: out of memory for the team) */
static void e_threads_huge(hid_t f)
{
    hid_t g = H5Gopen2(f, "def", H5P_DEFAULT);
    set_i32_attr(g, "threads", 2147483647);
    H5Gclose(g);
}
static void e_cut_normal(hid_t f)
{
    double n[3] = {0, 0, NAN};
    hid_t g = H5Gopen2(f, "section", H5P_DEFAULT), a = H5Aopen(g, "normal", H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, n);
    H5Aclose(a);
    H5Gclose(g);
}
static void e_plane_polygon(hid_t f)
{
    set_i64(f, "/section/polygon_offset", 1, 1); /* a polygon of one vertex */
}
/* Flips 16 bytes in the middle of the first chunk of `ds`: the Fletcher-32 checksum fails. */
static void damage_chunk(const char *path, const char *ds)
{
    hid_t fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(fid, ds, H5P_DEFAULT), sp = H5Dget_space(d);
    hsize_t off[2] = {0, 0}, size = 0;
    haddr_t addr = 0;
    unsigned mask = 0;
    ck_assert(H5Dget_chunk_info(d, sp, 0, off, &mask, &addr, &size) >= 0 && size > 64);
    H5Sclose(sp), H5Dclose(d), H5Fclose(fid);
    FILE *fp = fopen(path, "r+b");
    ck_assert(fp != NULL);
    fseek(fp, (long)(addr + size / 2), SEEK_SET);
    unsigned char buf[16];
    ck_assert(fread(buf, 1, sizeof buf, fp) == sizeof buf);
    for (size_t k = 0; k < sizeof buf; ++k)
        buf[k] ^= 0x5a;
    fseek(fp, (long)(addr + size / 2), SEEK_SET);
    fwrite(buf, 1, sizeof buf, fp);
    fclose(fp);
}

typedef struct hostile_case {
    const char *what;
    int source;              /* 0 the box, 1 the axis cut, 2 the plane section */
    void (*edit)(hid_t fid); /* NULL: damage_chunk(/pebbles/position) instead */
    adem_status want;
    const char *needle; /* besides "adem_specimen_load" */
} hostile_case;

static const hostile_case cases[] = {
    {"negative radius", 0, e_radius_negative, ADEM_ERR_FORMAT, "/pebbles/radius row 5"},
    {"NaN radius", 0, e_radius_nan, ADEM_ERR_FORMAT, "/pebbles/radius row 0"},
    {"zero radius", 0, e_radius_zero, ADEM_ERR_FORMAT, "/pebbles/radius row 7"},
    {"infinite position", 0, e_position_inf, ADEM_ERR_FORMAT, "/mastic/position row 1"},
    {"NaN vertex", 0, e_vertex_nan, ADEM_ERR_FORMAT, "/aggregates/vertices row 3"},
    {"negative volume", 0, e_volume_negative, ADEM_ERR_FORMAT, "/aggregates/volume row 1"},
    {"bond body out of range", 0, e_bond_body, ADEM_ERR_FORMAT, "/bonds row 0"},
    {"negative bond body", 0, e_bond_body_negative, ADEM_ERR_FORMAT, "/bonds row 0"},
    {"bad bond type", 0, e_bond_type, ADEM_ERR_FORMAT, "type 7"},
    {"face index out of range", 0, e_face_index, ADEM_ERR_FORMAT, "/aggregates/faces row 1"},
    {"offsets not monotone", 0, e_offsets_decrease, ADEM_ERR_FORMAT, "pebble_offset"},
    {"offsets past the total", 0, e_offsets_total, ADEM_ERR_FORMAT, "vertex_offset"},
    {"dims claimed huge", 0, e_huge_dims, ADEM_ERR_FORMAT, "the file stores"},
    {"dims over the limit", 0, e_dims_over_limit, ADEM_ERR_FORMAT, "more than the limit"},
    {"dims inconsistent", 0, e_dims_inconsistent, ADEM_ERR_FORMAT, "/pebbles/radius has"},
    {"offset table short", 0, e_agg_dims_inconsistent, ADEM_ERR_FORMAT, "n_aggregates + 1"},
    {"wrong width", 0, e_wrong_width, ADEM_ERR_FORMAT, "/pebbles/position has shape"},
    {"missing dataset", 0, e_missing_ds, ADEM_ERR_FORMAT, "/aggregates/vertices is missing"},
    {"missing group", 0, e_missing_group, ADEM_ERR_FORMAT, "group /bonds is missing"},
    {"integer radius", 0, e_wrong_dtype, ADEM_ERR_FORMAT, "expected float64"},
    {"int64 bond type", 0, e_wrong_int_size, ADEM_ERR_FORMAT, "expected int32"},
    {"string radius", 0, e_string_dtype, ADEM_ERR_FORMAT, "expected float64"},
    {"newer schema", 0, e_newer_schema, ADEM_ERR_VERSION, "schema_version 3 is newer"},
    {"schema 0", 0, e_schema_zero, ADEM_ERR_FORMAT, "schema_version 0"},
    {"no schema", 0, e_no_schema, ADEM_ERR_FORMAT, "schema_version is missing"},
    {"bad mould enum", 0, e_def_enum, ADEM_ERR_FORMAT, "def->mould = 9"},
    {"inverted box", 0, e_box_inverted, ADEM_ERR_FORMAT, "along axis 0"},
    {"damaged chunk", 0, NULL, ADEM_ERR_FORMAT, "/pebbles/position cannot be read"},
    {"bad cut axis", 1, e_cut_axis, ADEM_ERR_FORMAT, "cut_axis 5"},
    {"cut axis 7", 1, e_cut_axis_7, ADEM_ERR_FORMAT, "cut_axis 7"},
    {"2^61 rows", 0, e_dims_2p61, ADEM_ERR_FORMAT, "more than the limit"},
    {"zero mastic radius", 0, e_mastic_radius_zero, ADEM_ERR_FORMAT, "mastic_radius"},
    {"NaN mastic radius", 0, e_mastic_radius_nan, ADEM_ERR_FORMAT, "mastic_radius"},
    {"NaN normal", 1, e_cut_normal, ADEM_ERR_FORMAT, "/section point"},
    {"one-vertex polygon", 2, e_plane_polygon, ADEM_ERR_FORMAT, "polygon_offset"},
    {"slab outside the mould", 1, e_cut_point_outside, ADEM_ERR_FORMAT, "misses the box"},
    {"huge section rectangle", 2, e_plane_rect_huge, ADEM_ERR_FORMAT, "/section rect"},
    {"far polygon vertex", 2, e_plane_polygon_far, ADEM_ERR_FORMAT, "lies far outside the box"},
    {"far pebble", 0, e_pebble_far, ADEM_ERR_FORMAT, "/pebbles/position row 1"},
    {"format of two strings", 0, e_format_array, ADEM_ERR_FORMAT, "format"},
    {"huge pebble radius", 0, e_pebble_radius_huge, ADEM_ERR_FORMAT, "/pebbles/radius row 3"},
    {"huge thread count", 0, e_threads_huge, ADEM_ERR_FORMAT, "def->threads = 2147483647"},
};
#define N_CASES ((int)(sizeof cases / sizeof cases[0]))

START_TEST(test_hostile_file)
{
    const hostile_case *c = &cases[_i];
    const adem_specimen *src = c->source == 0 ? g_box : c->source == 1 ? g_sec : g_plane;
    ck_assert_ptr_nonnull(src);
    char good[540], bad[540];
    snprintf(good, sizeof good, "%s_%d", g_good, _i);
    snprintf(bad, sizeof bad, "%s_%d", g_bad, _i);
    ADEM_OK_OR_FAIL(adem_specimen_save(src, good));
    copy_file(good, bad);
    if (c->edit) {
        hid_t fid = H5Fopen(bad, H5F_ACC_RDWR, H5P_DEFAULT);
        ck_assert(fid >= 0);
        c->edit(fid);
        ck_assert(H5Fclose(fid) >= 0);
    } else {
        damage_chunk(bad, "/pebbles/position");
    }
    adem_specimen *s = (adem_specimen *)&s;
    adem_clear_error();
    adem_status st = adem_specimen_load(&s, bad);
    ck_assert_msg(st == c->want, "%s: load returned %s, expected %s (%s)", c->what,
                  adem_status_name(st), adem_status_name(c->want), adem_last_error());
    ck_assert_msg(adem_test_contains(adem_last_error(), "adem_specimen_load") &&
                      adem_test_contains(adem_last_error(), c->needle),
                  "%s: message '%s' does not name adem_specimen_load and '%s'", c->what,
                  adem_last_error(), c->needle);
    ck_assert_ptr_null(s);
    /* the good file still loads */
    ADEM_OK_OR_FAIL(adem_specimen_load(&s, good));
    adem_specimen_destroy(s);
    remove(good);
    remove(bad);
    char x[560];
    snprintf(x, sizeof x, "%s_%d", g_good, _i);
    strcat(x, ".xdmf"); /* (the name has no .h5 ending: .xdmf appended) */
    remove(x);
}
END_TEST

Suite *specimen_h5_suite(void)
{
    tmp_path(g_good, sizeof g_good, "good.h5");
    tmp_path(g_bad, sizeof g_bad, "bad.h5");
    Suite *s = suite_create("specimen_h5");
    TCase *tc = tcase_create("file");
    tcase_add_unchecked_fixture(tc, setup, teardown);
    tcase_add_test(tc, test_round_trip_bit_for_bit);
    tcase_add_test(tc, test_layout_and_xdmf);
    tcase_add_test(tc, test_previous_schema_loads);
    tcase_add_loop_test(tc, test_hostile_file, 0, N_CASES);
    suite_add_tcase(s, tc);
    return s;
}
