/* Shared parts of the libFuzzer targets (see fuzz_common.h). */
#include "fuzz_common.h"

#include <hdf5.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---------------------------------------------------------------- failures, files */

void fz_fail(const char *file, int line, const char *cond, const char *fmt, ...)
{
    fprintf(stderr, "\n%s:%d: invariant '%s' failed: ", file, line, cond);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n(last error: %s)\n", adem_last_error());
    abort();
}

static char dir_[128];

static void remove_dir(void)
{
    if (!dir_[0]) return;
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir_);
    if (system(cmd) != 0) fprintf(stderr, "fuzz: could not remove %s\n", dir_);
}

const char *fz_dir(void)
{
    if (!dir_[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(dir_, sizeof dir_, "%s/adem-fuzz-XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(dir_)) {
            perror("fuzz: mkdtemp");
            abort();
        }
        atexit(remove_dir);
        /* libhdf5 callocs its metadata cache (megabytes) at every file open; its free lists
         * give blocks larger than their limits back at once, and ASan's allocator maps and
         * unmaps each one: page faults and zeroing were 60 % of a checkpoint input's time.
         * Without limits the lists keep the block for the next open (the readers run the
         * same code). */
        H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
    }
    return dir_;
}

const char *fz_path(const char *name)
{
    static char p[4][256];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", fz_dir(), name);
    return p[k];
}

void fz_write_file(const char *path, const uint8_t *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || (n && fwrite(data, 1, n, f) != n) || fclose(f) != 0) {
        perror("fuzz: writing the input");
        abort();
    }
}

uint8_t *fz_read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f || fseek(f, 0, SEEK_END) != 0) abort();
    long len = ftell(f);
    uint8_t *buf = len >= 0 ? malloc((size_t)len + 1) : NULL;
    if (!buf || fseek(f, 0, SEEK_SET) != 0 || fread(buf, 1, (size_t)len, f) != (size_t)len) abort();
    fclose(f);
    *n = (size_t)len;
    return buf;
}

#define MUST(call)                                                                                 \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "fuzz: %s failed: %s\n", #call, adem_last_error());                    \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

/* ---------------------------------------------------------------- seed files */

void fz_make_specimen(const char *path, int kind)
{
    adem_specimen_def sd;
    adem_specimen_def_init(&sd);
    /* a fine gradation in a 12 x 12 x 8 mm box: a handful of aggregates, some hundred mastic
     * balls and their bonds, so that a file is some tens of kB and loads fast */
    static const double sieve[6] = {4.75e-3, 3.35e-3, 2.36e-3, 1.18e-3, 0.3e-3, 0.075e-3};
    static const double pass[6] = {100, 75, 45, 25, 10, 4};
    sd.n_sieves = 6;
    memcpy(sd.sieve_size, sieve, sizeof sieve);
    memcpy(sd.passing_pct, pass, sizeof pass);
    sd.coarse_limit = 2.36e-3;
    sd.mastic_radius = 0.8e-3;
    sd.mould = ADEM_MOULD_BOX;
    sd.mould_size[0] = 0.012, sd.mould_size[1] = 0.012, sd.mould_size[2] = 0.008;
    sd.seed = 5, sd.threads = 1;
    adem_specimen *s = NULL, *t = NULL;
    MUST(adem_specimen_generate(&s, &sd));
    if (kind == 1) {
        MUST(adem_specimen_section(&t, s, (double[3]){0.006, 0.006, 0.004}, (double[3]){0, 1, 0},
                                   0.003));
    } else if (kind == 2) {
        adem_plane_section_def pd;
        adem_plane_section_def_init(&pd);
        pd.threads = 1;
        MUST(adem_specimen_plane_section_create(&t, s, &pd));
    }
    MUST(adem_specimen_save(t ? t : s, path));
    adem_specimen_destroy(t);
    adem_specimen_destroy(s);
    /* the XDMF beside it is for viewing: not a seed */
    char x[300];
    snprintf(x, sizeof x, "%.*s.xdmf", (int)strlen(path) - 3, path);
    unlink(x);
}

void fz_make_world(adem_world **w, adem_integrator **it)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.threads = 1;
    wd.lo[0] = wd.lo[1] = wd.lo[2] = 0.0;
    wd.hi[0] = wd.hi[1] = wd.hi[2] = 0.1;
    MUST(adem_world_create(w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t m0, m1, m2;
    MUST(adem_world_add_material(*w, &md, &m0)); /* balls */
    MUST(adem_world_add_material(*w, &md, &m1)); /* clumps */
    MUST(adem_world_add_material(*w, &md, &m2)); /* walls */
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.damping = 0.2;
    adem_contact_model *lin = NULL, *bur = NULL;
    MUST(adem_contact_model_linear_create(&lin, &ld));
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    MUST(adem_contact_model_burgers_create(&bur, &bd));
    MUST(adem_world_set_contact_model(*w, m0, m0, bur));
    MUST(adem_world_set_contact_model(*w, m0, m1, lin));
    MUST(adem_world_set_contact_model(*w, m1, m1, lin));
    MUST(adem_world_set_contact_model(*w, m0, m2, lin));
    MUST(adem_world_set_contact_model(*w, m1, m2, lin));
    double pos[3 * 27], rad[27];
    for (int k = 0; k < 27; ++k) {
        pos[3 * k] = 0.03 + 0.0099 * (k % 3);
        pos[3 * k + 1] = 0.03 + 0.0099 * ((k / 3) % 3);
        pos[3 * k + 2] = 0.006 + 0.0099 * (k / 9);
        rad[k] = 0.005;
    }
    MUST(adem_world_add_balls(*w, m0, 27, pos, rad, NULL));
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    const double pp[9] = {0.07, 0.07, 0.03, 0.076, 0.07, 0.03, 0.073, 0.075, 0.033};
    const double pr[3] = {0.005, 0.004, 0.0045};
    cd.material = m1, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
    cd.resolution = 16;
    MUST(adem_world_add_clump(*w, &cd, NULL));
    MUST(adem_world_bond_contacts(*w, m0, m0, 1e-4, NULL));
    adem_fixture *floor = NULL, *box = NULL;
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = m2;
    MUST(adem_fixture_plane_create(&floor, *w, &pd));
    MUST(adem_fixture_box_create(&box, *w, (double[3]){-0.01, -0.01, -0.01},
                                 (double[3]){0.11, 0.11, 0.11}, m2));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    MUST(adem_integrator_create(it, *w, &id));
    MUST(adem_integrator_run_steps(*it, 20, NULL, NULL));
    adem_contact_model_destroy(lin);
    adem_contact_model_destroy(bur);
}

void fz_make_checkpoint(const char *path)
{
    adem_world *w = NULL;
    adem_integrator *it = NULL;
    fz_make_world(&w, &it);
    const double x[3] = {1.0, -2.5, 3e-3};
    adem_io_extra e = {"servo", x, 3};
    MUST(adem_io_checkpoint_write(path, w, it, &e, 1));
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}

/* ---------------------------------------------------------------- the byte stream */

unsigned fz_u8(fz_stream *s)
{
    if (!s->n) return 0;
    s->n--;
    return *s->p++;
}

uint32_t fz_u32(fz_stream *s)
{
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = v << 8 | fz_u8(s);
    return v;
}

double fz_special(fz_stream *s)
{
    static const double table[] = {0.0,     -0.0,    -1.0,   1.0,      NAN,     INFINITY,
                                   -INFINITY, 1e300, -1e300, 1e-300,   5e-324,  1e12,
                                   2147483648.0, 9.3e18, -9.3e18, 0.5, 1e-3, 100.0};
    unsigned k = fz_u8(s);
    if (k < sizeof table / sizeof table[0]) return table[k];
    uint64_t bits = (uint64_t)fz_u32(s) << 32 | fz_u32(s);
    double v;
    memcpy(&v, &bits, sizeof v);
    return v;
}

static int64_t fz_special_int(fz_stream *s)
{
    static const int64_t table[] = {0, -1, 1, 2, 3, -2147483648LL, 2147483647, 2147483648LL,
                                    INT64_MAX, INT64_MIN, 1000000000, 7};
    unsigned k = fz_u8(s);
    if (k < sizeof table / sizeof table[0]) return table[k];
    return (int64_t)((uint64_t)fz_u32(s) << 32 | fz_u32(s));
}

/* ---------------------------------------------------------------- the HDF5 editor */

#define MAX_OBJ 256
#define MAX_ATTR 512
static char obj_path[MAX_OBJ][128];
static int obj_is_group[MAX_OBJ];
static int n_obj;
static char attr_obj[MAX_ATTR][128], attr_name[MAX_ATTR][64];
static int n_attr;

static herr_t attr_cb(hid_t loc, const char *name, const H5A_info_t *info, void *op)
{
    (void)loc, (void)info;
    if (n_attr < MAX_ATTR && strlen(name) < 64) {
        snprintf(attr_obj[n_attr], sizeof attr_obj[n_attr], "%s", (const char *)op);
        snprintf(attr_name[n_attr], sizeof attr_name[n_attr], "%s", name);
        n_attr++;
    }
    return 0;
}

static herr_t obj_cb(hid_t loc, const char *name, const H5O_info_t *info, void *op)
{
    (void)op;
    if (n_obj >= MAX_OBJ || strlen(name) > 120) return 0;
    if (info->type != H5O_TYPE_GROUP && info->type != H5O_TYPE_DATASET) return 0;
    snprintf(obj_path[n_obj], sizeof obj_path[n_obj], "/%s", strcmp(name, ".") ? name : "");
    obj_is_group[n_obj] = info->type == H5O_TYPE_GROUP;
    hid_t o = H5Oopen(loc, name, H5P_DEFAULT);
    if (o >= 0) {
        H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_INC, NULL, attr_cb, obj_path[n_obj]);
        H5Oclose(o);
    }
    n_obj++;
    return 0;
}

static void enumerate(hid_t fid)
{
    if (n_obj) return;
    H5Ovisit2(fid, H5_INDEX_NAME, H5_ITER_INC, obj_cb, NULL, H5O_INFO_BASIC);
}

static const char *pick_obj(fz_stream *s, int want_group)
{
    if (!n_obj) return NULL;
    for (int tries = 0; tries < 4; ++tries) {
        int k = (int)(fz_u8(s) % (unsigned)n_obj);
        if (want_group < 0 || obj_is_group[k] == want_group) return obj_path[k];
    }
    return NULL;
}

static hid_t pick_type(fz_stream *s, size_t *size)
{
    static const int n = 9;
    switch (fz_u8(s) % n) {
    case 0: *size = 8; return H5Tcopy(H5T_IEEE_F64LE);
    case 1: *size = 4; return H5Tcopy(H5T_IEEE_F32LE);
    case 2: *size = 4; return H5Tcopy(H5T_STD_I32LE);
    case 3: *size = 8; return H5Tcopy(H5T_STD_I64LE);
    case 4: *size = 1; return H5Tcopy(H5T_STD_U8LE);
    case 5: *size = 2; return H5Tcopy(H5T_STD_I16LE);
    case 6: *size = 8; return H5Tcopy(H5T_IEEE_F64BE);
    case 7: *size = 8; return H5Tcopy(H5T_STD_U64LE);
    default: {
        hid_t t = H5Tcopy(H5T_C_S1);
        *size = 1 + fz_u8(s) % 16;
        H5Tset_size(t, *size);
        return t;
    }
    }
}

/* Fills `buf` of `n` elements of the (file) type `t` with values from the stream. */
static void fill(fz_stream *s, hid_t t, void *buf, size_t n)
{
    H5T_class_t c = H5Tget_class(t);
    size_t es = H5Tget_size(t);
    int same = fz_u8(s) & 1; /* one value everywhere, or one per element */
    double dv = fz_special(s);
    int64_t iv = fz_special_int(s);
    for (size_t i = 0; i < n; ++i) {
        if (!same && i) dv = fz_special(s), iv = fz_special_int(s);
        char *e = (char *)buf + i * es;
        if (c == H5T_FLOAT && es == 8) {
            memcpy(e, &dv, 8);
        } else if (c == H5T_FLOAT) {
            float fv = (float)dv;
            memcpy(e, &fv, 4);
        } else if (c == H5T_INTEGER) {
            memcpy(e, &iv, es < 8 ? es : 8); /* little end of it */
        } else {
            for (size_t b = 0; b < es; ++b) e[b] = (char)fz_u8(s);
        }
    }
}

static void set_values(hid_t fid, fz_stream *s, int one)
{
    const char *p = pick_obj(s, 0);
    if (!p) return;
    hid_t d = H5Dopen2(fid, p, H5P_DEFAULT);
    if (d < 0) return;
    hid_t sp = H5Dget_space(d), t = H5Dget_type(d);
    hssize_t np = H5Sget_simple_extent_npoints(sp);
    size_t es = H5Tget_size(t);
    if (np > 0 && np <= 4000000 && es <= 64) {
        if (one) {
            int rank = H5Sget_simple_extent_ndims(sp);
            hsize_t dims[8] = {0}, coord[8] = {0};
            if (rank >= 1 && rank <= 8) {
                H5Sget_simple_extent_dims(sp, dims, NULL);
                uint64_t idx = fz_u32(s) % (uint64_t)np;
                for (int r = rank - 1; r >= 0; --r) coord[r] = idx % dims[r], idx /= dims[r];
                H5Sselect_elements(sp, H5S_SELECT_SET, 1, coord);
                hid_t ms = H5Screate(H5S_SCALAR);
                char buf[64];
                fill(s, t, buf, 1);
                H5Dwrite(d, t, ms, sp, H5P_DEFAULT, buf);
                H5Sclose(ms);
            }
        } else {
            void *buf = malloc((size_t)np * es);
            if (buf) {
                fill(s, t, buf, (size_t)np);
                H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
                free(buf);
            }
        }
    }
    H5Tclose(t), H5Sclose(sp), H5Dclose(d);
}

static void make_dataset(hid_t loc, const char *name, fz_stream *s)
{
    static const hsize_t rows_table[] = {0, 1, 2, 3, 5, 17, 100, 1000, 1u << 20,
                                         (hsize_t)1 << 33, (hsize_t)1 << 61};
    hsize_t rows = rows_table[fz_u8(s) % (sizeof rows_table / sizeof rows_table[0])];
    hsize_t cols = fz_u8(s) % 5; /* 0: 1-D */
    int rank = cols ? 2 : 1;
    size_t es;
    hid_t t = pick_type(s, &es);
    hsize_t dims[2] = {rows, cols}, maxd[2] = {H5S_UNLIMITED, cols}, chunk[2] = {64, cols};
    hid_t sp = H5Screate_simple(rank, dims, maxd), pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(pl, rank, chunk);
    if (fz_u8(s) & 1) H5Pset_deflate(pl, 1);
    hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    size_t n = (size_t)rows * (cols ? (size_t)cols : 1);
    if (d >= 0 && rows <= 1000 && n > 0 && !(fz_u8(s) % 4 == 0)) {
        void *buf = malloc(n * es);
        if (buf) {
            fill(s, t, buf, n);
            H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
            free(buf);
        }
    }
    if (d >= 0) H5Dclose(d);
    H5Pclose(pl), H5Sclose(sp), H5Tclose(t);
}

static void make_attr(hid_t obj, const char *name, fz_stream *s)
{
    size_t es;
    hid_t t = pick_type(s, &es);
    unsigned k = fz_u8(s) % 5; /* 0: scalar, else an array of k - 1 ... */
    hsize_t dim = k == 4 ? 1000 : k;
    hid_t sp = k == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, NULL);
    hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
        size_t n = k == 0 ? 1 : (size_t)dim;
        void *buf = malloc(n * es);
        if (buf) {
            fill(s, t, buf, n);
            H5Awrite(a, t, buf);
            free(buf);
        }
        H5Aclose(a);
    }
    H5Sclose(sp), H5Tclose(t);
}

static void edit_attr(hid_t fid, fz_stream *s, int op)
{
    if (!n_attr) return;
    int k = (int)(fz_u8(s) % (unsigned)n_attr);
    hid_t o = H5Oopen(fid, attr_obj[k][0] ? attr_obj[k] : "/", H5P_DEFAULT);
    if (o < 0) return;
    if (op == 0) { /* new values of its own type and shape */
        hid_t a = H5Aopen(o, attr_name[k], H5P_DEFAULT);
        if (a >= 0) {
            hid_t t = H5Aget_type(a), sp = H5Aget_space(a);
            hssize_t np = H5Sget_simple_extent_npoints(sp);
            size_t es = H5Tget_size(t);
            if (np > 0 && np < 100000 && es <= 256) {
                void *buf = malloc((size_t)np * es);
                if (buf) {
                    fill(s, t, buf, (size_t)np);
                    H5Awrite(a, t, buf);
                    free(buf);
                }
            }
            H5Tclose(t), H5Sclose(sp), H5Aclose(a);
        }
    } else {
        H5Adelete(o, attr_name[k]);
        if (op == 1) make_attr(o, attr_name[k], s); /* another type or shape */
    }
    H5Oclose(o);
}

void fz_h5_closed(const char *who)
{
    ssize_t n = H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL);
    FZ_ASSERT(n == 0, "%s left %zd HDF5 objects open", who, n);
}

void fz_h5_edit(const char *path, fz_stream *s)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (fid < 0) return;
    enumerate(fid);
    for (int e = 0; e < 8 && s->n; ++e) {
        unsigned op = fz_u8(s) % 14;
        const char *p;
        switch (op) {
        case 0: set_values(fid, s, 1); break;
        case 1: set_values(fid, s, 0); break;
        case 2: /* a dataset of another shape, type or size in its place */
            if ((p = pick_obj(s, 0))) {
                H5Ldelete(fid, p, H5P_DEFAULT);
                make_dataset(fid, p, s);
            }
            break;
        case 3:
            if ((p = pick_obj(s, 0))) H5Ldelete(fid, p, H5P_DEFAULT);
            break;
        case 4: edit_attr(fid, s, 0); break;
        case 5: edit_attr(fid, s, 1); break;
        case 6: edit_attr(fid, s, 2); break;
        case 7: /* an extra dataset, named after an existing object or not */
            if ((p = pick_obj(s, 1))) {
                hid_t g = H5Gopen2(fid, p[0] && p[1] ? p : "/", H5P_DEFAULT);
                if (g >= 0) {
                    const char *q = pick_obj(s, -1);
                    const char *base = q ? strrchr(q, '/') : NULL;
                    char name[80];
                    snprintf(name, sizeof name, "%s",
                             base && base[1] && (fz_u8(s) & 1) ? base + 1 : "extra");
                    make_dataset(g, name, s);
                    H5Gclose(g);
                }
            }
            break;
        case 8: /* an extra attribute, named after an existing one or not */
            if ((p = pick_obj(s, -1)) && n_attr) {
                hid_t o = H5Oopen(fid, p[0] && p[1] ? p : "/", H5P_DEFAULT);
                if (o >= 0) {
                    const char *name = attr_name[fz_u8(s) % (unsigned)n_attr];
                    if (H5Aexists(o, name) > 0) H5Adelete(o, name);
                    make_attr(o, name, s);
                    H5Oclose(o);
                }
            }
            break;
        case 9:
            if ((p = pick_obj(s, 1)) && p[1]) H5Ldelete(fid, p, H5P_DEFAULT);
            break;
        case 10: /* a dataset moved over another name */
            if ((p = pick_obj(s, 0))) {
                const char *q = pick_obj(s, -1);
                if (q && q[1] && strcmp(p, q)) {
                    H5Ldelete(fid, q, H5P_DEFAULT);
                    H5Lmove(fid, p, fid, q, H5P_DEFAULT, H5P_DEFAULT);
                }
            }
            break;
        case 11: /* a group replaced by a dataset */
            if ((p = pick_obj(s, 1)) && p[1]) {
                H5Ldelete(fid, p, H5P_DEFAULT);
                make_dataset(fid, p, s);
            }
            break;
        case 12: /* a soft link (to itself, or to another object) in place of an object */
            if ((p = pick_obj(s, -1)) && p[1]) {
                const char *q = fz_u8(s) & 1 ? pick_obj(s, -1) : p;
                H5Ldelete(fid, p, H5P_DEFAULT);
                H5Lcreate_soft(q && q[0] ? q : p, fid, p, H5P_DEFAULT, H5P_DEFAULT);
            }
            break;
        default: /* an external link to a file that is not there */
            if ((p = pick_obj(s, -1)) && p[1]) {
                H5Ldelete(fid, p, H5P_DEFAULT);
                H5Lcreate_external("missing.h5", "/x", fid, p, H5P_DEFAULT, H5P_DEFAULT);
            }
            break;
        }
    }
    H5Fclose(fid);
}
