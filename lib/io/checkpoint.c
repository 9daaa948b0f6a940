/* Checkpoint/restart (io.h): the modules' flat state (io/ckset.h) to HDF5 and back. */
#include <asphaltdem/io.h>

#include <hdf5.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "integrate/integrator_ckpt.h"
#include "io/atomic.h"
#include "io/ckset.h"
#include "io/h5util.h"
#include "world/world_ckpt.h"

#define FORMAT_NAME "asphaltdem-checkpoint"
#define MAX_DATASETS 4096
#define CHUNK_MAX ((size_t)1 << 16) /* values per chunk */

/* ---------------------------------------------------------------- writing */

/* One 1-D dataset, chunked, shuffled, deflated and checksummed. */
static int write_dataset(hid_t fid, hid_t lcpl, const char *name, const char *units, ck_type t,
                         size_t n, const void *data)
{
    hid_t ftype = t == CK_F64 ? H5T_IEEE_F64LE : H5T_STD_I64LE;
    hid_t mtype = t == CK_F64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    return adem_h5_write_chunked(fid, name, lcpl, ftype, mtype, n, 0, CHUNK_MAX, 1, 1, units,
                                 data);
}

static adem_status check_extras(const adem_io_extra *extra, size_t n_extra, const char *fn)
{
    if (n_extra && !extra)
        return adem_fail(ADEM_ERR_NULL, "%s: argument 'extra' is NULL with n_extra = %zu", fn,
                         n_extra);
    size_t bytes;
    adem_status st = adem_size_mul(&bytes, n_extra, sizeof *extra, fn, "n_extra x sizeof(adem_io_extra)");
    if (st) return st;
    for (size_t k = 0; k < n_extra; ++k) {
        const char *nm = extra[k].name;
        if (!nm || !*nm || strlen(nm) > 63 || strchr(nm, '/') || !strcmp(nm, ".") ||
            !strcmp(nm, ".."))
            return adem_fail(ADEM_ERR_INVALID, "%s: extra[%zu].name '%s' must have 1 to 63 "
                             "characters and no '/'", fn, k, nm ? nm : "(NULL)");
        if (extra[k].n && !extra[k].data)
            return adem_fail(ADEM_ERR_NULL, "%s: extra[%zu].data ('%s') is NULL with n = %zu",
                             fn, k, nm, extra[k].n);
        if ((st = adem_size_mul(&bytes, extra[k].n, sizeof(double), fn,
                                "extra[k].n x sizeof(double)")))
            return st;
        for (size_t q = 0; q < k; ++q)
            if (!strcmp(extra[q].name, nm))
                return adem_fail(ADEM_ERR_INVALID, "%s: extra[%zu].name '%s' repeats "
                                 "extra[%zu]", fn, k, nm, q);
    }
    return ADEM_OK;
}

adem_status adem_io_checkpoint_write(const char *path, const adem_world *world,
                                     const adem_integrator *it, const adem_io_extra *extra,
                                     size_t n_extra)
{
    ADEM_CHECK_NULL(path);
    ADEM_CHECK_NULL(world);
    ADEM_CHECK_NULL(it);
    if (integrator_world(it) != world)
        return adem_fail(ADEM_ERR_INVALID, "%s: the integrator 'it' belongs to another world",
                         __func__);
    adem_status st = check_extras(extra, n_extra, __func__);
    if (st) return st;
    ck_set set = {0};
    if ((st = world_ckpt_save(world, &set)) || (st = integrator_ckpt_save(it, &set))) {
        ck_free(&set);
        return adem_fail_in(st, __func__);
    }
    io_atomic a;
    if ((st = io_atomic_begin(&a, path, __func__))) {
        ck_free(&set);
        return st;
    }
    adem_h5_quiet q;
    adem_h5_quiet_begin(&q);
    hid_t fid = H5Fcreate(a.tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    int bad = fid < 0 || lcpl < 0 || H5Pset_create_intermediate_group(lcpl, 1) < 0;
    if (!bad) {
        int schema = ADEM_CHECKPOINT_SCHEMA_VERSION;
        adem_world_stats ws;
        adem_world_get_stats(world, &ws);
        double time = ws.time;
        int64_t steps = ws.steps;
        bad = adem_h5_write_string_attr(fid, "format", FORMAT_NAME) ||
              adem_h5_write_num_attr(fid, "schema_version", H5T_STD_I32LE, H5T_NATIVE_INT,
                                     &schema) ||
              adem_h5_write_string_attr(fid, "library_version", adem_version()) ||
              adem_h5_write_num_attr(fid, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time) ||
              adem_h5_write_num_attr(fid, "steps", H5T_STD_I64LE, H5T_NATIVE_INT64, &steps);
    }
    for (size_t k = 0; k < set.n && !bad; ++k) {
        const ck_array *c = &set.a[k];
        bad = write_dataset(fid, lcpl, c->name, c->units, c->type, c->n, c->data);
    }
    for (size_t k = 0; k < n_extra && !bad; ++k) {
        char name[80];
        snprintf(name, sizeof name, "extra/%s", extra[k].name);
        bad = write_dataset(fid, lcpl, name, NULL, CK_F64, extra[k].n, extra[k].data);
    }
    if (lcpl >= 0) H5Pclose(lcpl);
    if (fid >= 0 && H5Fclose(fid) < 0) bad = 1;
    if (bad) {
        st = adem_fail(ADEM_ERR_IO, "%s: writing '%s' failed", __func__, a.tmp);
        io_atomic_abort(&a);
    } else {
        st = io_atomic_commit(&a, __func__);
    }
    adem_h5_quiet_end(&q);
    ck_free(&set);
    return st;
}

/* ---------------------------------------------------------------- reading */

typedef struct reader {
    const char *path, *fn;
    adem_status st;
    ck_set *set;
    double limit; /* the most bytes a dataset may expand to (its file's size x deflate's
                     largest ratio), so that a damaged size does not make us allocate */
    size_t count;
} reader;

/* Opens path as a checkpoint and checks its format and schema. */
static hid_t open_checkpoint(reader *r)
{
    struct stat sb;
    if (stat(r->path, &sb) != 0) {
        r->st = adem_fail(ADEM_ERR_IO, "%s: cannot open '%s'", r->fn, r->path);
        return -1;
    }
    r->limit = 1100.0 * (double)sb.st_size + 65536.0;
    if (H5Fis_hdf5(r->path) <= 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s' is not an HDF5 file (truncated or "
                          "damaged?)", r->fn, r->path);
        return -1;
    }
    hid_t fid = H5Fopen(r->path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (fid < 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s' cannot be opened as HDF5 (truncated or "
                          "damaged)", r->fn, r->path);
        return -1;
    }
    char fmt[64] = "";
    hid_t a = H5Aexists(fid, "format") > 0 ? H5Aopen(fid, "format", H5P_DEFAULT) : -1;
    hid_t t = a >= 0 ? H5Aget_type(a) : -1, fsp = a >= 0 ? H5Aget_space(a) : -1;
    /* (one string: an array of them would be read past fmt) */
    int ok = t >= 0 && fsp >= 0 && H5Sget_simple_extent_npoints(fsp) == 1 &&
             H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) == 0 &&
             H5Tget_size(t) < sizeof fmt && H5Aread(a, t, fmt) >= 0;
    fmt[sizeof fmt - 1] = '\0';
    if (fsp >= 0) H5Sclose(fsp);
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    if (!ok || strcmp(fmt, FORMAT_NAME) != 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s' is not an asphaltdem checkpoint (attribute "
                          "'format' is '%s')", r->fn, r->path, ok ? fmt : "(missing)");
        H5Fclose(fid);
        return -1;
    }
    int schema = -1;
    a = H5Aexists(fid, "schema_version") > 0 ? H5Aopen(fid, "schema_version", H5P_DEFAULT) : -1;
    hid_t sp = a >= 0 ? H5Aget_space(a) : -1;
    ok = sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1 &&
         H5Aread(a, H5T_NATIVE_INT, &schema) >= 0;
    if (sp >= 0) H5Sclose(sp);
    if (a >= 0) H5Aclose(a);
    if (!ok || schema < 1) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s' has no valid attribute 'schema_version'",
                          r->fn, r->path);
    } else if (schema > ADEM_CHECKPOINT_SCHEMA_VERSION) {
        r->st = adem_fail(ADEM_ERR_VERSION, "%s: '%s' has schema version %d; this library "
                          "reads up to %d", r->fn, r->path, schema,
                          ADEM_CHECKPOINT_SCHEMA_VERSION);
    }
    if (r->st) {
        H5Fclose(fid);
        return -1;
    }
    return fid;
}

/* Reads the 1-D dataset `ds` called `name`: *type and *n, and the values into a new buffer
 * (NULL with *n = 0 allowed); FORMAT naming it if it is not one of ours. want_n: check the
 * length against a capacity first (extra_get). */
static void *read_dataset(reader *r, hid_t ds, const char *name, ck_type *type, size_t *n)
{
    hid_t sp = H5Dget_space(ds), t = H5Dget_type(ds);
    hssize_t npts = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    H5T_class_t cls = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
    size_t size = t >= 0 ? H5Tget_size(t) : 0;
    if (sp >= 0) H5Sclose(sp);
    if (t >= 0) H5Tclose(t);
    void *buf = NULL;
    if (rank != 1 || npts < 0 || size != 8 || (cls != H5T_FLOAT && cls != H5T_INTEGER)) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': dataset '%s' is not a 1-D array of "
                          "float64 or int64", r->fn, r->path, name);
        return NULL;
    }
    if ((double)npts * 8.0 > r->limit) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': dataset '%s' claims %lld values, more "
                          "than the file can hold (damaged)", r->fn, r->path, name,
                          (long long)npts);
        return NULL;
    }
    *type = cls == H5T_FLOAT ? CK_F64 : CK_I64;
    *n = (size_t)npts;
    buf = malloc((size_t)npts * 8 + 8);
    if (!buf) {
        r->st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for dataset '%s'", r->fn, name);
        return NULL;
    }
    hid_t mt = *type == CK_F64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
    if (npts && H5Dread(ds, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
        free(buf);
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': dataset '%s' cannot be read (truncated "
                          "or damaged)", r->fn, r->path, name);
        return NULL;
    }
    return buf;
}

static herr_t visit(hid_t g, const char *name, const H5L_info_t *info, void *user)
{
    (void)info;
    reader *r = user;
    if (!strcmp(name, "extra") || !strncmp(name, "extra/", 6)) return 0; /* the caller's */
    if (++r->count > MAX_DATASETS) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s' has more than %d items (damaged)", r->fn,
                          r->path, MAX_DATASETS);
        return -1;
    }
    hid_t o = H5Oopen(g, name, H5P_DEFAULT);
    if (o < 0) {
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': item '%s' cannot be opened (damaged)",
                          r->fn, r->path, name);
        return -1;
    }
    H5I_type_t kind = H5Iget_type(o);
    if (kind == H5I_GROUP) {
        H5Oclose(o);
        return 0;
    }
    if (kind != H5I_DATASET || strlen(name) >= sizeof r->set->a[0].name) {
        H5Oclose(o);
        r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': item '%s' is not a dataset of a "
                          "checkpoint", r->fn, r->path, name);
        return -1;
    }
    ck_type type = CK_F64;
    size_t n = 0;
    void *buf = read_dataset(r, o, name, &type, &n);
    H5Oclose(o);
    if (!buf) return -1;
    for (size_t k = 0; k < r->set->n; ++k)
        if (!strcmp(r->set->a[k].name, name)) {
            free(buf);
            r->st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': dataset '%s' repeats", r->fn, r->path,
                              name);
            return -1;
        }
    if ((r->st = ck_put_owned(r->set, name, NULL, type, n, buf))) return -1;
    return 0;
}

adem_status adem_io_checkpoint_restore(adem_world *world, adem_integrator *it, const char *path)
{
    ADEM_CHECK_NULL(world);
    ADEM_CHECK_NULL(it);
    ADEM_CHECK_NULL(path);
    if (integrator_world(it) != world)
        return adem_fail(ADEM_ERR_INVALID, "%s: the integrator 'it' belongs to another world",
                         __func__);
    io_atomic_clean(path); /* the temporaries of writers that died */
    ck_set set = {0};
    reader r = {.path = path, .fn = __func__, .set = &set};
    adem_h5_quiet q;
    adem_h5_quiet_begin(&q);
    hid_t fid = open_checkpoint(&r);
    if (fid >= 0) {
        herr_t e = H5Lvisit(fid, H5_INDEX_NAME, H5_ITER_INC, visit, &r);
        if (e < 0 && !r.st)
            r.st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': its items cannot be listed (damaged)",
                             __func__, path);
        H5Fclose(fid);
    }
    adem_h5_quiet_end(&q);
    adem_status st = r.st;
    /* all checked before anything changes */
    if (!st) st = world_ckpt_check(world, &set);
    if (!st) st = integrator_ckpt_check(it, &set);
    if (!st) st = world_ckpt_load(world, &set);
    if (!st) integrator_ckpt_apply(it, &set);
    ck_free(&set);
    return adem_fail_in(st, __func__);
}

adem_status adem_io_checkpoint_extra_get(double *out, size_t cap, size_t *count,
                                         const char *path, const char *name)
{
    ADEM_CHECK_NULL(count);
    ADEM_CHECK_NULL(path);
    ADEM_CHECK_NULL(name);
    *count = 0;
    if (!*name || strlen(name) > 63 || strchr(name, '/'))
        return adem_fail(ADEM_ERR_INVALID, "%s: name '%s' must have 1 to 63 characters and no "
                         "'/'", __func__, name);
    io_atomic_clean(path);
    ck_set set = {0};
    reader r = {.path = path, .fn = __func__, .set = &set};
    adem_h5_quiet q;
    adem_h5_quiet_begin(&q);
    hid_t fid = open_checkpoint(&r);
    if (fid >= 0) {
        char full[80];
        snprintf(full, sizeof full, "extra/%s", name);
        if (H5Lexists(fid, "extra", H5P_DEFAULT) <= 0 || H5Lexists(fid, full, H5P_DEFAULT) <= 0) {
            r.st = adem_fail(ADEM_ERR_RANGE, "%s: '%s' has no extra array '%s'", __func__, path,
                             name);
        } else {
            hid_t ds = H5Dopen2(fid, full, H5P_DEFAULT);
            ck_type type = CK_F64;
            size_t n = 0;
            double *buf = NULL;
            if (ds < 0)
                r.st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': dataset '%s' cannot be opened",
                                 __func__, path, full);
            else
                buf = read_dataset(&r, ds, full, &type, &n);
            if (ds >= 0) H5Dclose(ds);
            if (buf && type != CK_F64)
                r.st = adem_fail(ADEM_ERR_FORMAT, "%s: '%s': dataset '%s' holds integers, not "
                                 "doubles", __func__, path, full);
            if (!r.st) {
                *count = n;
                if (out && cap < n)
                    r.st = adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu < %zu values of '%s'",
                                     __func__, cap, n, name);
                else if (out && n)
                    memcpy(out, buf, n * sizeof *out);
            }
            free(buf);
        }
        H5Fclose(fid);
    }
    adem_h5_quiet_end(&q);
    return r.st;
}
