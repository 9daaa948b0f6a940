/* Snapshots for viewing (io.h): one HDF5 group per write and the XDMF that lists them. */
#include <asphaltdem/io.h>

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixture/fixture_set.h"
#include "io/atomic.h"
#include "io/h5util.h"
#include "io/xdmf.h"

#define FORMAT_NAME "asphaltdem-snapshot"
#define CHUNK_ROWS ((size_t)16384)
#define CYL_SEGMENTS 48
#define PI_ 3.14159265358979323846

typedef struct snap_fixture {
    const adem_fixture *f;
    char name[64];
    size_t np, nt; /* of the step being written */
} snap_fixture;

struct adem_snapshot {
    adem_snapshot_def def;
    char *h5, *xdmf, *stem; /* the .h5 and .xdmf paths; the .h5 path without ".h5" */
    hid_t fid;              /* the time series' file; -1 with one_file_per_step */
    int64_t nsteps;
    snap_fixture *fx;
    size_t nfx, capfx;
    int clip_set;                /* 1: clip box set, 2: no spheres at the first write */
    double clip_c[3], clip_h[3]; /* infinite planes are clipped to this box */
    io_text grids;               /* the XDMF grids of the steps written */
};

/* ---------------------------------------------------------------- HDF5 */

/* A dataset of `rows` x `cols` values (cols = 0: 1-D), chunked by rows, shuffled and
 * deflated at `level` (0: neither), with a `units` attribute unless units is NULL. */
static int write_ds(hid_t loc, const char *name, const char *units, io_dtype t, size_t rows,
                    size_t cols, const void *data, int level)
{
    hid_t ftype = t == IO_F64 ? H5T_IEEE_F64LE : t == IO_I64 ? H5T_STD_I64LE : H5T_STD_I32LE;
    hid_t mtype = t == IO_F64   ? H5T_NATIVE_DOUBLE
                  : t == IO_I64 ? H5T_NATIVE_INT64
                                : H5T_NATIVE_INT32;
    return adem_h5_write_chunked(loc, name, H5P_DEFAULT, ftype, mtype, rows, cols, CHUNK_ROWS,
                                 level, 0, units, data);
}

static int write_root_attrs(hid_t fid)
{
    int schema = ADEM_SNAPSHOT_SCHEMA_VERSION;
    return adem_h5_write_string_attr(fid, "format", FORMAT_NAME) ||
           adem_h5_write_num_attr(fid, "schema_version", H5T_STD_I32LE, H5T_NATIVE_INT, &schema) ||
           adem_h5_write_string_attr(fid, "library_version", adem_version());
}

/* ---------------------------------------------------------------- one step */

typedef struct step_data {
    size_t n, nb, nc;
    double *x, *r, *v; /* spheres */
    int64_t *sbody;
    int32_t *smat;
    double *bx, *bv, *bq, *bw; /* bodies */
    int32_t *btype, *bmat;
    int64_t *cbody; /* contacts */
    int32_t *cbond;
    double *cfn, *cfs, *cpt;
    int64_t *iota; /* 0, 1, ... max(n, nb) - 1: the vertex cells of the XDMF */
    double *fp;    /* the surfaces of all fixtures, one after the other */
    int64_t *ft;
    int32_t *fw;
    size_t fnp, fnt;
} step_data;

static void step_free(step_data *d)
{
    void *p[] = {d->x,   d->r,   d->v,     d->sbody, d->smat,  d->bx,    d->bv,
                 d->bq,  d->bw,  d->btype, d->bmat,  d->cbody, d->cbond, d->cfn,
                 d->cfs, d->cpt, d->iota,  d->fp,    d->ft,    d->fw};
    for (size_t k = 0; k < sizeof p / sizeof *p; ++k)
        free(p[k]);
}

static void set_clip(adem_snapshot *s, const step_data *d)
{
    if (s->clip_set) return;
    if (!d->n) {
        s->clip_set = 2;
        return;
    }
    double lo[3], hi[3], rmax = 0.0;
    for (int k = 0; k < 3; ++k)
        lo[k] = INFINITY, hi[k] = -INFINITY;
    for (size_t i = 0; i < d->n; ++i) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = fmin(lo[k], d->x[3 * i + k] - d->r[i]);
            hi[k] = fmax(hi[k], d->x[3 * i + k] + d->r[i]);
        }
        rmax = fmax(rmax, d->r[i]);
    }
    for (int k = 0; k < 3; ++k) {
        s->clip_c[k] = 0.5 * (lo[k] + hi[k]);
        s->clip_h[k] = 0.6 * (hi[k] - lo[k]) + rmax;
    }
    s->clip_set = 1;
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Points and triangles of one wall appended at d->fp + 3 np, d->ft + 3 nt. */
static void wall_mesh(const adem_snapshot *s, const fixture_wall_shape *w, int32_t wall,
                      step_data *d)
{
    double *P = d->fp + 3 * d->fnp;
    int64_t *T = d->ft + 3 * d->fnt, b = (int64_t)d->fnp;
    int32_t *W = d->fw + d->fnt;
    size_t np, nt;
    if (w->kind == 0) {
        double c[3], h[2];
        for (int k = 0; k < 3; ++k)
            c[k] = w->p[k];
        for (int e = 0; e < 2; ++e) {
            const double *ax = e ? w->e2 : w->e1;
            h[e] = w->half[e];
            if (h[e] > 0.0) continue;
            if (s->clip_set == 1) {
                double rel[3] = {s->clip_c[0] - w->p[0], s->clip_c[1] - w->p[1],
                                 s->clip_c[2] - w->p[2]};
                double along = dot3(rel, ax);
                for (int k = 0; k < 3; ++k)
                    c[k] += along * ax[k];
                h[e] = fabs(ax[0]) * s->clip_h[0] + fabs(ax[1]) * s->clip_h[1] +
                       fabs(ax[2]) * s->clip_h[2];
            } else {
                h[e] = 0.5;
            }
        }
        static const double sg[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (int q = 0; q < 4; ++q)
            for (int k = 0; k < 3; ++k)
                P[3 * q + k] = c[k] + sg[q][0] * h[0] * w->e1[k] + sg[q][1] * h[1] * w->e2[k];
        int64_t tri[6] = {0, 1, 2, 0, 2, 3};
        for (int q = 0; q < 6; ++q)
            T[q] = b + tri[q];
        np = 4, nt = 2;
    } else {
        const int S = CYL_SEGMENTS;
        for (int j = 0; j < S; ++j) {
            double th = 2.0 * PI_ * j / S, cs = cos(th), sn = sin(th);
            for (int k = 0; k < 3; ++k) {
                double rad = w->R * (cs * w->e1[k] + sn * w->e2[k]);
                P[3 * j + k] = w->p[k] - w->H * w->n[k] + rad;
                P[3 * (S + j) + k] = w->p[k] + w->H * w->n[k] + rad;
            }
        }
        for (int k = 0; k < 3; ++k) {
            P[3 * (2 * S) + k] = w->p[k] - w->H * w->n[k];
            P[3 * (2 * S + 1) + k] = w->p[k] + w->H * w->n[k];
        }
        int64_t *t = T;
        for (int j = 0; j < S; ++j) {
            int64_t j1 = (j + 1) % S, b0 = b + j, b1 = b + j1, t0 = b + S + j, t1 = b + S + j1;
            int64_t cb = b + 2 * S, ct = cb + 1;
            int64_t tri[12] = {b0, b1, t1, b0, t1, t0, cb, b1, b0, ct, t0, t1};
            memcpy(t, tri, sizeof tri);
            t += 12;
        }
        np = (size_t)(2 * S + 2), nt = (size_t)(4 * S);
    }
    for (size_t q = 0; q < nt; ++q)
        W[q] = wall;
    d->fnp += np;
    d->fnt += nt;
}

static adem_status gather(adem_snapshot *s, const adem_world *w, step_data *d, const char *fn)
{
    adem_status st = ADEM_OK;
    size_t n = 0;
    if ((st = adem_world_spheres_get(NULL, NULL, NULL, NULL, NULL, 0, &n, w))) return st;
    int64_t nb = adem_world_body_count(w);
    d->n = n, d->nb = (size_t)nb;
    size_t m = n ? n : 1, mb = nb ? (size_t)nb : 1;
    d->x = malloc(3 * m * sizeof *d->x), d->v = malloc(3 * m * sizeof *d->v);
    d->r = malloc(m * sizeof *d->r);
    d->sbody = malloc(m * sizeof *d->sbody), d->smat = malloc(m * sizeof *d->smat);
    d->bx = malloc(3 * mb * sizeof *d->bx), d->bv = malloc(3 * mb * sizeof *d->bv);
    d->bw = malloc(3 * mb * sizeof *d->bw), d->bq = malloc(4 * mb * sizeof *d->bq);
    d->btype = malloc(mb * sizeof *d->btype), d->bmat = malloc(mb * sizeof *d->bmat);
    d->iota = malloc((m > mb ? m : mb) * sizeof *d->iota);
    if (!d->iota || !d->x || !d->v || !d->r || !d->sbody || !d->smat || !d->bx || !d->bv ||
        !d->bw || !d->bq || !d->btype || !d->bmat)
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %zu spheres", fn, n);
    if ((st = adem_world_spheres_get(d->x, d->r, d->v, d->sbody, d->smat, n, &n, w))) return st;
    for (size_t i = 0; i < (m > mb ? m : mb); ++i)
        d->iota[i] = (int64_t)i;
    if (nb && ((st = adem_world_get_state(w, ADEM_STATE_POSITION, 0, nb, d->bx, 3 * mb)) ||
               (st = adem_world_get_state(w, ADEM_STATE_VELOCITY, 0, nb, d->bv, 3 * mb)) ||
               (st = adem_world_get_state(w, ADEM_STATE_ANGVEL, 0, nb, d->bw, 3 * mb)) ||
               (st = adem_world_get_state(w, ADEM_STATE_ORIENTATION, 0, nb, d->bq, 4 * mb))))
        return st;
    for (int64_t id = 0; id < nb; ++id) {
        adem_body_kind kind = ADEM_BODY_BALL;
        if ((st = adem_world_body_info(w, id, &kind, &d->bmat[id], NULL))) return st;
        d->btype[id] = kind == ADEM_BODY_CLUMP ? 1 : 0;
    }
    if (s->def.contacts) {
        size_t nc = 0;
        if ((st = adem_world_get_contacts(w, NULL, 0, &nc))) return st;
        adem_contact_info *ci = malloc((nc ? nc : 1) * sizeof *ci);
        size_t mc = nc ? nc : 1;
        d->cbody = malloc(2 * mc * sizeof *d->cbody), d->cbond = malloc(mc * sizeof *d->cbond);
        d->cfn = malloc(mc * sizeof *d->cfn), d->cfs = malloc(mc * sizeof *d->cfs);
        d->cpt = malloc(3 * mc * sizeof *d->cpt);
        if (!ci || !d->cbody || !d->cbond || !d->cfn || !d->cfs || !d->cpt) {
            free(ci);
            return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %zu contacts", fn, nc);
        }
        if ((st = adem_world_get_contacts(w, ci, nc, &nc))) {
            free(ci);
            return st;
        }
        for (size_t k = 0; k < nc; ++k) {
            const adem_contact_info *c = &ci[k];
            double fn_ = dot3(c->force, c->normal), t[3];
            for (int q = 0; q < 3; ++q)
                t[q] = c->force[q] - fn_ * c->normal[q];
            d->cbody[2 * k] = c->body[0], d->cbody[2 * k + 1] = c->body[1];
            d->cbond[k] = c->bond;
            d->cfn[k] = fn_;
            d->cfs[k] = sqrt(dot3(t, t));
            for (int q = 0; q < 3; ++q)
                d->cpt[3 * k + q] = c->point[q];
        }
        free(ci);
        d->nc = nc;
    }
    set_clip(s, d);
    size_t np = 0, nt = 0;
    for (size_t k = 0; k < s->nfx; ++k) {
        size_t nw = fixture_wall_count(s->fx[k].f);
        for (size_t q = 0; q < nw; ++q) {
            fixture_wall_shape sh;
            fixture_wall_shape_get(s->fx[k].f, q, &sh);
            np += sh.kind ? 2 * CYL_SEGMENTS + 2 : 4;
            nt += sh.kind ? 4 * CYL_SEGMENTS : 2;
        }
    }
    d->fp = malloc((3 * np + 1) * sizeof *d->fp), d->ft = malloc((3 * nt + 1) * sizeof *d->ft);
    d->fw = malloc((nt + 1) * sizeof *d->fw);
    if (!d->fp || !d->ft || !d->fw)
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for the fixtures", fn);
    for (size_t k = 0; k < s->nfx; ++k) {
        snap_fixture *f = &s->fx[k];
        size_t p0 = d->fnp, t0 = d->fnt, nw = fixture_wall_count(f->f);
        for (size_t q = 0; q < nw; ++q) {
            fixture_wall_shape sh;
            fixture_wall_shape_get(f->f, q, &sh);
            wall_mesh(s, &sh, (int32_t)q, d);
        }
        for (size_t e = 3 * t0; e < 3 * d->fnt; ++e)
            d->ft[e] -= (int64_t)p0; /* its own points */
        f->np = d->fnp - p0, f->nt = d->fnt - t0;
    }
    return ADEM_OK;
}

/* Writes group `grp` of the step into fid; nonzero on an HDF5 failure. */
static int write_step(const adem_snapshot *s, hid_t fid, const char *grp, const step_data *d,
                      const adem_world *w, double time)
{
    const int L = s->def.deflate;
    hid_t g = H5Gcreate2(fid, grp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    adem_world_stats ws;
    adem_world_get_stats(w, &ws);
    int64_t idx = s->nsteps;
    int bad = adem_h5_write_num_attr(g, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &time) ||
              adem_h5_write_string_attr(g, "time_units", "s") ||
              adem_h5_write_num_attr(g, "steps", H5T_STD_I64LE, H5T_NATIVE_INT64, &ws.steps) ||
              adem_h5_write_num_attr(g, "index", H5T_STD_I64LE, H5T_NATIVE_INT64, &idx);
    hid_t sg = bad ? -1 : H5Gcreate2(g, "spheres", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad = bad || sg < 0 || write_ds(sg, "position", "m", IO_F64, d->n, 3, d->x, L) ||
          write_ds(sg, "radius", "m", IO_F64, d->n, 0, d->r, L) ||
          write_ds(sg, "velocity", "m/s", IO_F64, d->n, 3, d->v, L) ||
          write_ds(sg, "body", NULL, IO_I64, d->n, 0, d->sbody, L) ||
          write_ds(sg, "material", NULL, IO_I32, d->n, 0, d->smat, L) ||
          write_ds(sg, "id", NULL, IO_I64, d->n, 0, d->iota, L);
    if (sg >= 0) H5Gclose(sg);
    hid_t bg = bad ? -1 : H5Gcreate2(g, "bodies", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad = bad || bg < 0 || write_ds(bg, "position", "m", IO_F64, d->nb, 3, d->bx, L) ||
          write_ds(bg, "velocity", "m/s", IO_F64, d->nb, 3, d->bv, L) ||
          write_ds(bg, "orientation", "1", IO_F64, d->nb, 4, d->bq, L) ||
          write_ds(bg, "angular_velocity", "rad/s", IO_F64, d->nb, 3, d->bw, L) ||
          write_ds(bg, "type", NULL, IO_I32, d->nb, 0, d->btype, L) ||
          write_ds(bg, "material", NULL, IO_I32, d->nb, 0, d->bmat, L) ||
          write_ds(bg, "id", NULL, IO_I64, d->nb, 0, d->iota, L);
    if (bg >= 0) H5Gclose(bg);
    if (!bad && s->def.contacts) {
        hid_t cg = H5Gcreate2(g, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad = cg < 0 || write_ds(cg, "body", NULL, IO_I64, d->nc, 2, d->cbody, L) ||
              write_ds(cg, "bonded", NULL, IO_I32, d->nc, 0, d->cbond, L) ||
              write_ds(cg, "normal_force", "N", IO_F64, d->nc, 0, d->cfn, L) ||
              write_ds(cg, "shear_force", "N", IO_F64, d->nc, 0, d->cfs, L) ||
              write_ds(cg, "point", "m", IO_F64, d->nc, 3, d->cpt, L);
        if (cg >= 0) H5Gclose(cg);
    }
    if (!bad && s->nfx) {
        hid_t fg = H5Gcreate2(g, "fixtures", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad = fg < 0;
        size_t p0 = 0, t0 = 0;
        for (size_t k = 0; k < s->nfx && !bad; ++k) {
            const snap_fixture *f = &s->fx[k];
            hid_t h = H5Gcreate2(fg, f->name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            bad = h < 0 || write_ds(h, "points", "m", IO_F64, f->np, 3, d->fp + 3 * p0, L) ||
                  write_ds(h, "triangles", NULL, IO_I64, f->nt, 3, d->ft + 3 * t0, L) ||
                  write_ds(h, "wall", NULL, IO_I32, f->nt, 0, d->fw + t0, L);
            if (h >= 0) H5Gclose(h);
            p0 += f->np, t0 += f->nt;
        }
        if (fg >= 0) H5Gclose(fg);
    }
    H5Gclose(g);
    return bad ? -1 : 0;
}

/* ---------------------------------------------------------------- XDMF */

static void xd_step(adem_snapshot *s, const char *file, const char *grp, double time,
                    const step_data *d)
{
    io_text *b = &s->grids;
    io_xdmf x = {b, file, grp};
    io_text_printf(b,
                   "      <Grid Name=\"%s\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
                   "        <Time Value=\"%.17g\"/>\n",
                   grp, time);
    if (d->n) {
        io_xdmf_grid_head(&x, "spheres", "Polyvertex", d->n, 1, "spheres/id", 0, "spheres/position",
                          d->n);
        io_xdmf_attr(&x, "radius", "Scalar", "Node", "spheres/radius", IO_F64, d->n, 0);
        io_xdmf_attr(&x, "velocity", "Vector", "Node", "spheres/velocity", IO_F64, d->n, 3);
        io_xdmf_attr(&x, "body", "Scalar", "Node", "spheres/body", IO_I64, d->n, 0);
        io_xdmf_attr(&x, "material", "Scalar", "Node", "spheres/material", IO_I32, d->n, 0);
        io_text_printf(b, "        </Grid>\n");
    }
    if (d->nb) {
        io_xdmf_grid_head(&x, "bodies", "Polyvertex", d->nb, 1, "bodies/id", 0, "bodies/position",
                          d->nb);
        io_xdmf_attr(&x, "velocity", "Vector", "Node", "bodies/velocity", IO_F64, d->nb, 3);
        io_xdmf_attr(&x, "angular_velocity", "Vector", "Node", "bodies/angular_velocity", IO_F64,
                     d->nb, 3);
        io_xdmf_attr(&x, "orientation", "Matrix", "Node", "bodies/orientation", IO_F64, d->nb, 4);
        io_xdmf_attr(&x, "type", "Scalar", "Node", "bodies/type", IO_I32, d->nb, 0);
        io_xdmf_attr(&x, "material", "Scalar", "Node", "bodies/material", IO_I32, d->nb, 0);
        io_text_printf(b, "        </Grid>\n");
    }
    if (s->def.contacts && d->nc && d->nb) {
        io_xdmf_grid_head(&x, "contacts", "Polyline", d->nc, 2, "contacts/body", 2,
                          "bodies/position", d->nb);
        io_xdmf_attr(&x, "bonded", "Scalar", "Cell", "contacts/bonded", IO_I32, d->nc, 0);
        io_xdmf_attr(&x, "normal_force", "Scalar", "Cell", "contacts/normal_force", IO_F64, d->nc,
                     0);
        io_xdmf_attr(&x, "shear_force", "Scalar", "Cell", "contacts/shear_force", IO_F64, d->nc, 0);
        io_xdmf_attr(&x, "point", "Vector", "Cell", "contacts/point", IO_F64, d->nc, 3);
        io_text_printf(b, "        </Grid>\n");
    }
    for (size_t k = 0; k < s->nfx; ++k) {
        const snap_fixture *f = &s->fx[k];
        if (!f->nt) continue;
        char p[128], t[128], wl[128];
        snprintf(p, sizeof p, "fixtures/%s/points", f->name);
        snprintf(t, sizeof t, "fixtures/%s/triangles", f->name);
        snprintf(wl, sizeof wl, "fixtures/%s/wall", f->name);
        io_xdmf_grid_head(&x, f->name, "Triangle", f->nt, 3, t, 3, p, f->np);
        io_xdmf_attr(&x, "wall", "Scalar", "Cell", wl, IO_I32, f->nt, 0);
        io_text_printf(b, "        </Grid>\n");
    }
    io_text_printf(b, "      </Grid>\n");
}

/* Replaces the XDMF (crash-safe) by the steps written so far. */
static adem_status xdmf_write(adem_snapshot *s, const char *fn)
{
    return io_xdmf_save(s->xdmf, "Temporal", &s->grids, fn);
}

/* ---------------------------------------------------------------- API */

void adem_snapshot_def_init(adem_snapshot_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_SNAPSHOT_DEF_VERSION;
    def->contacts = 1;
    def->deflate = 4;
}

void adem_snapshot_close(adem_snapshot *s)
{
    if (!s) return;
    if (s->fid >= 0) {
        adem_h5_quiet q;
        adem_h5_quiet_begin(&q);
        H5Fclose(s->fid);
        adem_h5_quiet_end(&q);
    }
    free(s->h5), free(s->xdmf), free(s->stem), free(s->fx), free(s->grids.s);
    free(s);
}

adem_status adem_snapshot_create(adem_snapshot **out, const char *path_h5,
                                 const adem_snapshot_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(path_h5);
    ADEM_CHECK_NULL(def);
    if (def->version != ADEM_SNAPSHOT_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: 'def' was not initialised by "
                         "adem_snapshot_def_init (version field 0x%x)",
                         __func__, (unsigned)def->version);
    if (!*path_h5) return adem_fail(ADEM_ERR_INVALID, "%s: path_h5 is empty", __func__);
    if (def->one_file_per_step != 0 && def->one_file_per_step != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->one_file_per_step = %d must be 0 or 1",
                         __func__, def->one_file_per_step);
    if (def->contacts != 0 && def->contacts != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->contacts = %d must be 0 or 1", __func__,
                         def->contacts);
    if (def->deflate < 0 || def->deflate > 9)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->deflate = %d must be 0 to 9", __func__,
                         def->deflate);
    adem_snapshot *s = adem_calloc(1, sizeof *s);
    if (!s) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    s->def = *def;
    s->fid = -1;
    size_t n = strlen(path_h5);
    s->h5 = malloc(n + 1);
    s->xdmf = io_path_with(path_h5, ".xdmf");
    s->stem = io_path_with(path_h5, "");
    if (!s->h5 || !s->xdmf || !s->stem) {
        adem_snapshot_close(s);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    }
    memcpy(s->h5, path_h5, n + 1);
    adem_status st = ADEM_OK;
    if (!def->one_file_per_step) {
        adem_h5_quiet q;
        adem_h5_quiet_begin(&q);
        s->fid = H5Fcreate(s->h5, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        int bad = s->fid < 0 || write_root_attrs(s->fid) || H5Fflush(s->fid, H5F_SCOPE_GLOBAL) < 0;
        adem_h5_quiet_end(&q);
        if (bad) {
            st = adem_fail(ADEM_ERR_IO, "%s: cannot create '%s'", __func__, s->h5);
            if (s->fid >= 0) remove(s->h5);
            adem_snapshot_close(s);
            return st;
        }
    }
    if ((st = xdmf_write(s, __func__))) {
        if (s->fid >= 0) remove(s->h5);
        adem_snapshot_close(s);
        return st;
    }
    *out = s;
    return ADEM_OK;
}

adem_status adem_snapshot_fixture_add(adem_snapshot *s, const adem_fixture *fixture,
                                      const char *name)
{
    ADEM_CHECK_NULL(s);
    ADEM_CHECK_NULL(fixture);
    ADEM_CHECK_NULL(name);
    if (adem_fixture_user_info(fixture, NULL, NULL) == ADEM_OK)
        return adem_fail(ADEM_ERR_INVALID, "%s: '%s' is a user fixture, which has no surface",
                         __func__, name);
    size_t n = strlen(name);
    int ok = n >= 1 && n <= 63 && strcmp(name, ".") && strcmp(name, "..");
    for (size_t k = 0; k < n && ok; ++k) {
        char c = name[k];
        ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
             c == '_' || c == '-' || c == '.';
    }
    if (!ok)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: name '%s' must have 1 to 63 characters of "
                         "A-Z a-z 0-9 _ - .",
                         __func__, name);
    for (size_t k = 0; k < s->nfx; ++k) {
        if (!strcmp(s->fx[k].name, name))
            return adem_fail(ADEM_ERR_INVALID, "%s: name '%s' is taken", __func__, name);
        if (s->fx[k].f == fixture)
            return adem_fail(ADEM_ERR_INVALID, "%s: the fixture is already added as '%s'", __func__,
                             s->fx[k].name);
    }
    if (s->nfx == s->capfx) {
        size_t cap = 2 * s->capfx + 4;
        snap_fixture *fx = realloc(s->fx, cap * sizeof *fx);
        if (!fx) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
        s->fx = fx, s->capfx = cap;
    }
    snap_fixture *f = &s->fx[s->nfx++];
    memset(f, 0, sizeof *f);
    f->f = fixture;
    memcpy(f->name, name, n + 1);
    return ADEM_OK;
}

int64_t adem_snapshot_step_count(const adem_snapshot *s)
{
    ADEM_NULL_RETURN(s, 0);
    return s->nsteps;
}

adem_status adem_snapshot_write(adem_snapshot *s, const adem_world *world, double time)
{
    ADEM_CHECK_NULL(s);
    ADEM_CHECK_NULL(world);
    if (!isfinite(time))
        return adem_fail(ADEM_ERR_INVALID, "%s: time = %g s must be finite", __func__, time);
    for (size_t k = 0; k < s->nfx; ++k)
        if (fixture_world(s->fx[k].f) != world)
            return adem_fail(ADEM_ERR_INVALID, "%s: fixture '%s' belongs to another world",
                             __func__, s->fx[k].name);
    if (s->nsteps >= 1000000)
        return adem_fail(ADEM_ERR_STATE, "%s: a series holds at most 1000000 steps", __func__);
    step_data d;
    memset(&d, 0, sizeof d);
    adem_status st = gather(s, world, &d, __func__);
    if (st) {
        step_free(&d);
        return st;
    }
    char grp[32];
    snprintf(grp, sizeof grp, "step_%06lld", (long long)s->nsteps);
    adem_h5_quiet q;
    adem_h5_quiet_begin(&q);
    char *file = NULL;
    if (!s->def.one_file_per_step) {
        if (write_step(s, s->fid, grp, &d, world, time) || H5Fflush(s->fid, H5F_SCOPE_GLOBAL) < 0) {
            H5Ldelete(s->fid, grp, H5P_DEFAULT); /* a later write may use the name again */
            st = adem_fail(ADEM_ERR_IO, "%s: writing step %lld to '%s' failed", __func__,
                           (long long)s->nsteps, s->h5);
        }
    } else {
        size_t n = strlen(s->stem) + 16;
        file = malloc(n);
        io_atomic a;
        if (!file) {
            st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
        } else {
            snprintf(file, n, "%s_%06lld.h5", s->stem, (long long)s->nsteps);
            st = io_atomic_begin(&a, file, __func__);
        }
        if (!st) {
            hid_t fid = H5Fcreate(a.tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
            int bad = fid < 0 || write_root_attrs(fid) || write_step(s, fid, grp, &d, world, time);
            if (fid >= 0 && H5Fclose(fid) < 0) bad = 1;
            if (bad) {
                st = adem_fail(ADEM_ERR_IO, "%s: writing '%s' failed", __func__, a.tmp);
                io_atomic_abort(&a);
            } else {
                st = io_atomic_commit(&a, __func__);
            }
        }
    }
    adem_h5_quiet_end(&q);
    if (!st) {
        /* (if the XDMF cannot be replaced now, the step is in the .h5 and the next XDMF
         * lists it) */
        xd_step(s, io_base_name(file ? file : s->h5), grp, time, &d);
        ++s->nsteps;
        st = xdmf_write(s, __func__);
    }
    free(file);
    step_free(&d);
    return st;
}
