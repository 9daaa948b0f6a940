/* The virtual wheel tracking test, built on the public API of the specimen, world, contact,
 * fixture and integrator modules (the wheel is lib/fixture/wheel.c). */
#include <asphaltdem/asphaltdem.h>
#include <asphaltdem/io.h>
#include <asphaltdem/wheel_tracking.h>

#include <stdlib.h>
#include <string.h>

#include "core/core.h"
#include "core/omp.h"
#include "core/vec.h"
#include "analysis/lattice.h"
#include "analysis/rubber.h"
#include "fixture/wheel_check.h"

#define MAX_MOULD 5

struct adem_wheel_tracking {
    adem_wheel_tracking_def def;
    adem_specimen *spec; /* what runs: a plane section, or the 3-D specimen */
    adem_world *world;
    adem_integrator *it;
    adem_fixture *wheel, *cyl, *mould[MAX_MOULD];
    int n_mould;
    int32_t mat_agg, mat_mastic, mat_mould, mat_wheel, mat_side;
    int64_t first_id, n_agg, n_mastic;
    adem_wheel_tracking_info info;
    double load, pass_time, travel, x_centre, y_plane, start_delay;
    int64_t delay_steps;
    /* surface bodies under the wheel path and their heights at the start */
    int64_t *surf;
    double *surf_z0;
    size_t n_surf;
    /* aggregates at the start */
    double *agg_x0, *agg_q0, *agg_size;
    /* results */
    adem_wheel_tracking_pass *res;
    size_t nres, capres;
    double h_first;
    /* world steps before this test's schedule began: nonzero after a state transfer
     * (adem_wheel_tracking_state_transfer), whose world has its own step count */
    int64_t step_base;
    /* the crossing seen by the step callback */
    int64_t crossings_seen;
    double patch_cross;
    adem_wall_contact_info *wc;
    size_t capwc;
    adem_contact_info *ci;
    size_t capci;
};

void adem_wheel_tracking_def_init(adem_wheel_tracking_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_WHEEL_TRACKING_DEF_VERSION;
    def->specimen = ADEM_WHEEL_TRACKING_SECTION;
    def->slice_width = 0.06;
    def->slice_thickness = 0.01;
    def->min_chip_area = 0.5e-6;
    def->seed = 1;
    def->macro.E1 = 50e6, def->macro.eta1 = 5e9, def->macro.E2 = 12e6, def->macro.eta2 = 180e6;
    def->nu = 0.35;
    def->aggregate_stiffness_ratio = 100.0;
    def->aggregate_friction = 0.5;
    adem_wheel_def_init(&def->wheel);
    def->patch_length = 0.022;
    def->wheel_friction = 0.5;
    def->mould_friction = 0.5;
    def->minutes = 60.0;
    def->passes_per_minute = 42.0;
    def->lambda = 50.0;
    def->density_scale = 1.0;
    def->raise_light_bodies = 1;
    def->safety = 0.5;
    def->local_damping = 0.7;
}

static adem_status check_def(const adem_wheel_tracking_def *d, const char *fn)
{
    if (d->version != ADEM_WHEEL_TRACKING_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: 'def' was not initialised by adem_wheel_tracking_def_init "
                         "(version field 0x%x)",
                         fn, (unsigned)d->version);
    if (d->specimen != ADEM_WHEEL_TRACKING_SECTION && d->specimen != ADEM_WHEEL_TRACKING_SLAB &&
        d->specimen != ADEM_WHEEL_TRACKING_SLICE)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->specimen = %d is not an "
                         "adem_wheel_tracking_specimen",
                         fn, (int)d->specimen);
#define POS(f, unit)                                                                               \
    if (!adem_pos(d->f))                                                                           \
        return adem_fail(ADEM_ERR_INVALID, "%s: def->" #f " = %g " unit " must be finite and > 0", \
                         fn, (double)d->f);
#define NONNEG(f, unit)                                                                            \
    if (!adem_nonneg(d->f))                                                                        \
        return adem_fail(ADEM_ERR_INVALID,                                                         \
                         "%s: def->" #f " = %g " unit " must be finite and >= 0", fn,              \
                         (double)d->f);
    POS(slice_width, "m")
    POS(slice_thickness, "m")
    NONNEG(section_thickness, "m")
    NONNEG(min_chip_area, "m^2")
    POS(macro.E1, "Pa") POS(macro.eta1, "Pa s") POS(macro.E2, "Pa") POS(macro.eta2, "Pa s")
        NONNEG(micro_lambda, "") NONNEG(aggregate_stiffness, "N/m")
            POS(aggregate_stiffness_ratio, "") NONNEG(aggregate_friction, "") POS(patch_length, "m")
                NONNEG(wheel_friction, "") NONNEG(mould_friction, "") POS(minutes, "min")
                    POS(passes_per_minute, "1/min") NONNEG(dt, "s") NONNEG(local_damping, "")
#undef POS
#undef NONNEG
                        if (!(isfinite(d->nu) && d->nu > -1.0 && d->nu < 0.5)) return adem_fail(
                            ADEM_ERR_INVALID, "%s: def->nu = %g must be in (-1, 0.5)", fn, d->nu);
    if (!(isfinite(d->lambda) && d->lambda >= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->lambda = %g must be finite and >= 1", fn,
                         d->lambda);
    if (!(isfinite(d->density_scale) && d->density_scale >= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->density_scale = %g must be finite and >= 1",
                         fn, d->density_scale);
    if (d->specimen == ADEM_WHEEL_TRACKING_SLICE && !d->source && d->slice_thickness > d->slice_width)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->slice_thickness = %g m is more than def->slice_width = %g m "
                         "(the box it is cut from)",
                         fn, d->slice_thickness, d->slice_width);
    if (d->micro_lambda > 0.0 && d->micro_lambda != d->lambda)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->micro was corrected at lambda = %g (def->micro_lambda) and "
                         "carries it: run at def->lambda = %g, or give uncorrected parameters",
                         fn, d->micro_lambda, d->lambda);
    if (d->micro_basis != ADEM_MICRO_AS_GIVEN && d->micro_basis != ADEM_MICRO_BULK)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->micro_basis = %d is not an adem_micro_basis", fn,
                         (int)d->micro_basis);
    if (d->rubber_fit != ADEM_RUBBER_FIT_PATH && d->rubber_fit != ADEM_RUBBER_FIT_CENTRE)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->rubber_fit = %d is not an adem_rubber_fit",
                         fn, (int)d->rubber_fit);
    if (d->passes < 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->passes = %lld must be >= 0", fn,
                         (long long)d->passes);
    if (!(isfinite(d->safety) && d->safety > 0.0 && d->safety <= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->safety = %g must be in (0, 1]", fn, d->safety);
    if (d->local_damping >= 1.0)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->local_damping = %g must be < 1", fn,
                         d->local_damping);
    if (d->raise_light_bodies != 0 && d->raise_light_bodies != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->raise_light_bodies = %d must be 0 or 1", fn,
                         d->raise_light_bodies);
    if (d->threads < 0 || d->threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->threads = %d must be in 0..%d", fn,
                         d->threads, ADEM_WORLD_MAX_THREADS);
    adem_status st = wheel_def_check(&d->wheel, fn, "def->wheel.");
    if (st) return st;
    const double *bm = &d->micro.K_mn;
    int any = 0;
    for (int k = 0; k < 8; ++k) {
        if (bm[k] != 0.0) any = 1;
        if (!(bm[k] >= 0.0)) /* NaN or negative */
            return adem_fail(ADEM_ERR_INVALID, "%s: def->micro field %d = %g must be >= 0", fn, k,
                             bm[k]);
    }
    if (any)
        for (int k = 0; k < 8; ++k)
            if (!(bm[k] > 0.0))
                return adem_fail(ADEM_ERR_INVALID,
                                 "%s: def->micro field %d = %g: give all eight parameters > 0 or "
                                 "none",
                                 fn, k, bm[k]);
    return ADEM_OK;
}

static void micro_scale(adem_burgers_micro *m, double f)
{
    double *v = &m->K_mn;
    for (int k = 0; k < 8; ++k)
        v[k] *= f;
}

static adem_status make_specimen(adem_wheel_tracking *wt)
{
    const adem_wheel_tracking_def *d = &wt->def;
    adem_status st;
    adem_specimen *src = NULL;
    const adem_specimen *use = d->source;
    if (use) {
        adem_section_info si;
        if ((st = adem_specimen_section_info(use, &si))) return st;
        if (adem_specimen_is_loose(use))
            return adem_fail(ADEM_ERR_INVALID,
                             "adem_wheel_tracking_create: def->source is loose (compact it first)");
        adem_specimen_def sd;
        if ((st = adem_specimen_get_def(use, &sd))) return st;
        if (si.is_section) {
            if (d->specimen != ADEM_WHEEL_TRACKING_SECTION)
                return adem_fail(ADEM_ERR_INVALID,
                                 "adem_wheel_tracking_create: def->source is a section but "
                                 "def->specimen is %s",
                                 d->specimen == ADEM_WHEEL_TRACKING_SLAB ? "SLAB" : "SLICE");
            /* a section given as it is: run it (a copy through save would cost a file; the
             * test keeps only a pointer it does not free) */
            wt->spec = (adem_specimen *)use;
            return ADEM_OK;
        }
    } else {
        adem_specimen_def sd;
        adem_specimen_def_init(&sd);
        sd.seed = d->seed;
        sd.threads = d->threads;
        if (d->specimen != ADEM_WHEEL_TRACKING_SLAB) {
            sd.mould = ADEM_MOULD_BOX;
            sd.mould_size[0] = 0.3, sd.mould_size[1] = d->slice_width, sd.mould_size[2] = 0.05;
            sd.fill_mastic = 0; /* the section and the slice fill their own mastic */
        }
        if ((st = adem_specimen_generate(&src, &sd))) return st;
        use = src;
    }
    if (d->specimen == ADEM_WHEEL_TRACKING_SLICE) {
        double lo[3], hi[3];
        if ((st = adem_specimen_bounds(use, lo, hi))) goto slice_done;
        if (!src && fabs(hi[1] - lo[1] - d->slice_thickness) <= 1e-9 * d->slice_thickness) {
            wt->spec = (adem_specimen *)use; /* a slice already: kept by the caller */
            return ADEM_OK;
        }
        adem_slice_def cd;
        adem_slice_def_init(&cd);
        cd.thickness = d->slice_thickness;
        st = adem_specimen_slice_create(&wt->spec, use, &cd);
    slice_done:
        adem_specimen_destroy(src);
        return adem_fail_in(st, "adem_wheel_tracking_create");
    }
    if (d->specimen == ADEM_WHEEL_TRACKING_SLAB) {
        wt->spec = src; /* NULL for a given 3-D specimen: kept by the caller */
        if (!src) wt->spec = (adem_specimen *)use;
        return ADEM_OK;
    }
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.normal_axis = 1;
    pd.thickness = d->section_thickness;
    pd.min_chip_area = d->min_chip_area;
    pd.seed = d->seed;
    st = adem_specimen_plane_section_create(&wt->spec, use, &pd);
    adem_specimen_destroy(src);
    return st;
}

static int spec_owned(const adem_wheel_tracking *wt)
{
    return wt->spec && wt->spec != wt->def.source;
}

void adem_wheel_tracking_destroy(adem_wheel_tracking *wt)
{
    if (!wt) return;
    adem_integrator_destroy(wt->it);
    if (wt->wheel) adem_fixture_wheel_destroy(wt->wheel);
    adem_world_destroy(wt->world);
    if (spec_owned(wt)) adem_specimen_destroy(wt->spec);
    void *p[] = {wt->surf,     wt->surf_z0, wt->agg_x0, wt->agg_q0,
                 wt->agg_size, wt->res,     wt->wc,     wt->ci};
    for (size_t k = 0; k < sizeof p / sizeof p[0]; ++k)
        free(p[k]);
    free(wt);
}

static adem_status linear_model(adem_world *w, int32_t a, int32_t b, double kn, double ks,
                                double mu)
{
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = kn, ld.ks = ks, ld.friction = mu;
    adem_contact_model *m;
    adem_status st = adem_contact_model_linear_create(&m, &ld);
    if (st) return st;
    st = adem_world_set_contact_model(w, a, b, m);
    adem_contact_model_destroy(m);
    return st;
}

static adem_status burgers_model(adem_world *w, int32_t a, int32_t b, const adem_burgers_micro *m,
                                 double lambda)
{
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    bd.K_mn = m->K_mn, bd.C_mn = m->C_mn / lambda, bd.K_kn = m->K_kn, bd.C_kn = m->C_kn / lambda;
    bd.K_ms = m->K_ms, bd.C_ms = m->C_ms / lambda, bd.K_ks = m->K_ks, bd.C_ks = m->C_ks / lambda;
    adem_contact_model *cm;
    adem_status st = adem_contact_model_burgers_create(&cm, &bd);
    if (st) return st;
    st = adem_world_set_contact_model(w, a, b, cm);
    adem_contact_model_destroy(cm);
    return st;
}

static adem_status add_plane(adem_wheel_tracking *wt, double px, double py, double pz, double nx,
                             double ny, double nz, int32_t material)
{
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.point[0] = px, pd.point[1] = py, pd.point[2] = pz;
    pd.normal[0] = nx, pd.normal[1] = ny, pd.normal[2] = nz;
    pd.material = material;
    return adem_fixture_plane_create(&wt->mould[wt->n_mould++], wt->world, &pd);
}

/* All spheres of the specimen (pebbles, then mastic balls) with their body index. */
typedef struct sphere_set {
    double *x, *r;
    int64_t *body;
    size_t n;
} sphere_set;

static void spheres_free(sphere_set *s) { free(s->x), free(s->r), free(s->body); }

static adem_status spheres_of(const adem_specimen *spec, sphere_set *out)
{
    memset(out, 0, sizeof *out);
    size_t np = 0, nm = 0;
    adem_status st = adem_specimen_get_pebbles(spec, NULL, NULL, NULL, 0, &np);
    if (!st) st = adem_specimen_get_mastic(spec, NULL, 0, &nm);
    if (st) return st;
    size_t n = np + nm;
    out->x = malloc((n ? n : 1) * 3 * sizeof(double));
    out->r = malloc((n ? n : 1) * sizeof(double));
    out->body = malloc((n ? n : 1) * sizeof(int64_t));
    if (!out->x || !out->r || !out->body) {
        spheres_free(out);
        return ADEM_ERR_NOMEM;
    }
    if ((st = adem_specimen_get_pebbles(spec, out->x, out->r, out->body, np, &np)) ||
        (st = adem_specimen_get_mastic(spec, out->x + 3 * np, nm, &nm))) {
        spheres_free(out);
        return st;
    }
    int64_t na = adem_specimen_aggregate_count(spec);
    double rm = adem_specimen_mastic_radius(spec);
    for (size_t k = 0; k < nm; ++k)
        out->r[np + k] = rm, out->body[np + k] = na + (int64_t)k;
    out->n = n;
    return ADEM_OK;
}

/* The surface under the wheel path: in bins of one mastic radius along x over the travel (and a
 * patch length beyond its ends), the
 * body with the highest sphere top (for the settlement) and, counted once each, the spheres
 * whose top is within a quarter radius of their bin's highest (their mean spacing sets the
 * rubber's stiffness); the axle height at which the wheel touches the surface at x_start. */
static adem_status surface_of(adem_wheel_tracking *wt, const sphere_set *S, double rm,
                              double x_start, double R, double *spacing, double *z_touch)
{
    /* the travel and a patch length beyond each end (where the wheel stands at reversal) */
    double ext = 0.5 * wt->travel + wt->def.patch_length;
    double x0 = wt->x_centre - ext, x1 = wt->x_centre + ext;
    size_t nb = (size_t)ceil((x1 - x0) / rm);
    double *top = malloc(nb * sizeof *top);
    int64_t *who = malloc(nb * sizeof *who);
    uint8_t *seen = calloc(S->n ? S->n : 1, 1);
    wt->surf = malloc(nb * sizeof *wt->surf);
    wt->surf_z0 = malloc(nb * sizeof *wt->surf_z0);
    if (!top || !who || !seen || !wt->surf || !wt->surf_z0) {
        free(top), free(who), free(seen);
        return adem_fail(ADEM_ERR_NOMEM, "adem_wheel_tracking_create: out of memory");
    }
    double half_w = 0.5 * wt->def.wheel.width;
    for (size_t b = 0; b < nb; ++b)
        top[b] = -INFINITY, who[b] = -1;
    double zt = -INFINITY;
    for (size_t i = 0; i < S->n; ++i) {
        const double *x = S->x + 3 * i;
        if (fabs(x[1] - wt->y_plane) > half_w) continue;
        double dxs = x[0] - x_start, reach = R + S->r[i];
        if (fabs(dxs) < reach) {
            double z = x[2] + sqrt(reach * reach - dxs * dxs);
            if (z > zt) zt = z;
        }
        if (x[0] < x0 || x[0] >= x1) continue;
        size_t b = (size_t)((x[0] - x0) / rm);
        if (b >= nb) b = nb - 1;
        double t = x[2] + S->r[i];
        if (t > top[b]) top[b] = t, who[b] = (int64_t)i;
    }
    size_t ns = 0, nsurf = 0;
    for (size_t i = 0; i < S->n; ++i) {
        const double *x = S->x + 3 * i;
        if (x[0] < x0 || x[0] >= x1 || fabs(x[1] - wt->y_plane) > half_w) continue;
        size_t b = (size_t)((x[0] - x0) / rm);
        if (b >= nb) b = nb - 1;
        if (x[2] + S->r[i] >= top[b] - 0.25 * rm && !seen[i]) seen[i] = 1, ns++;
    }
    const double reach = 0.5 * wt->travel + 0.5 * wt->def.patch_length; /* the loaded path */
    for (size_t b = 0; b < nb; ++b) {
        if (who[b] < 0 || fabs(x0 + ((double)b + 0.5) * rm - wt->x_centre) > reach) continue;
        int64_t body = S->body[who[b]];
        int dup = 0;
        for (size_t q = 0; q < nsurf && !dup; ++q)
            dup = wt->surf[q] == body;
        if (!dup) wt->surf[nsurf++] = body;
    }
    wt->n_surf = nsurf;
    *spacing = ns ? (x1 - x0) / (double)ns : 2.0 * rm;
    *z_touch = zt;
    free(top), free(who), free(seen);
    return ADEM_OK;
}

static adem_status body_z(const adem_wheel_tracking *wt, int64_t body, double *z)
{
    double p[3];
    adem_status st =
        adem_world_get_state(wt->world, ADEM_STATE_POSITION, wt->first_id + body, 1, p, 3);
    *z = p[2];
    return st;
}

adem_status adem_wheel_tracking_create(adem_wheel_tracking **out,
                                       const adem_wheel_tracking_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(def);
    adem_status st = check_def(def, __func__);
    if (st) return st;
    adem_wheel_tracking *wt = adem_calloc(1, sizeof *wt);
    if (!wt) return ADEM_ERR_NOMEM;
    wt->def = *def;
    const adem_wheel_tracking_def *d = &wt->def;
    adem_wheel_tracking_info *I = &wt->info;
    const int section = d->specimen == ADEM_WHEEL_TRACKING_SECTION;
    const int slice = d->specimen == ADEM_WHEEL_TRACKING_SLICE;
    /* the section and the slice carry the wheel's load per width of the sample */
    const int thin = section || slice;
#define TRY(call)                                                                                  \
    do {                                                                                           \
        if ((st = (call))) {                                                                       \
            adem_wheel_tracking_destroy(wt);                                                       \
            return st;                                                                             \
        }                                                                                          \
    } while (0)
    TRY(make_specimen(wt));
    const adem_specimen *sp = wt->spec;
    double lo[3], hi[3];
    TRY(adem_specimen_bounds(sp, lo, hi));
    for (int k = 0; k < 3; ++k)
        I->lo[k] = lo[k], I->hi[k] = hi[k];
    const double rm = adem_specimen_mastic_radius(sp);
    adem_specimen_def sdef;
    TRY(adem_specimen_get_def(sp, &sdef));
    double thickness = hi[1] - lo[1];
    if (section) {
        adem_section_info si;
        TRY(adem_specimen_section_info(sp, &si));
        thickness = si.thickness;
    }
    I->thickness = thickness;
    wt->y_plane = 0.5 * (lo[1] + hi[1]);
    wt->travel = d->wheel.travel;
    wt->x_centre = 0.5 * (lo[0] + hi[0]);
    double R = d->wheel.radius;
    if (wt->travel + 2.0 * rm > hi[0] - lo[0]) {
        double travel = wt->travel; /* (d is wt's, gone with it) */
        adem_wheel_tracking_destroy(wt);
        return adem_fail(ADEM_ERR_INVALID,
                         "adem_wheel_tracking_create: def->wheel.travel = %g m is longer than the "
                         "specimen (%g m along x)",
                         travel, hi[0] - lo[0]);
    }
    /* ---- densities: the specimen's, times the density factor */
    double rho_m = 0.0, rho_a = 0.0;
    if (section) {
        adem_plane_section_stats ps;
        TRY(adem_specimen_plane_section_stats_get(&ps, sp));
        rho_m = ps.mastic_ball_density, rho_a = ps.aggregate_clump_density;
    } else {
        adem_specimen_stats ss;
        TRY(adem_specimen_stats_get(sp, &ss));
        rho_m = ss.mastic_ball_density, rho_a = ss.aggregate_clump_density;
    }
    const double f = d->density_scale;
    /* ---- world */
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = -9.81 / f; /* weights as without the density factor */
    for (int k = 0; k < 3; ++k)
        wd.lo[k] = lo[k] - 0.01, wd.hi[k] = hi[k] + 0.01;
    wd.hi[2] = hi[2] + 0.02;
    wd.threads = d->threads;
    /* (adem_specimen_add_to_world bonds at any distance; the skin is kept at 1.2 x the bond
     * reach, the value it had when the bonding needed it, so that runs stay comparable) */
    double gap = sdef.bond_gap_ratio * rm;
    wd.skin = 1.2 * gap > 0.2 * rm ? 1.2 * gap : 0.2 * rm;
    TRY(adem_world_create(&wt->world, &wd));
    adem_world *w = wt->world;
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = rho_a * f, md.name = "aggregate";
    TRY(adem_world_add_material(w, &md, &wt->mat_agg));
    md.density = rho_m * f, md.name = "mastic";
    TRY(adem_world_add_material(w, &md, &wt->mat_mastic));
    md.density = 7850.0, md.name = "mould";
    TRY(adem_world_add_material(w, &md, &wt->mat_mould));
    md.density = 1000.0, md.name = "wheel";
    TRY(adem_world_add_material(w, &md, &wt->mat_wheel));
    if (slice) {
        md.density = 7850.0, md.name = "side wall";
        TRY(adem_world_add_material(w, &md, &wt->mat_side));
    }
    /* ---- contact parameters */
    /* The lattice's own factor f over Liu/Dai/You's K = E L (L = 2 r): the monolayer's
     * plane-strain modulus in the section, the bulk FCC lattice's Young's modulus in 3-D
     * (SLICE, SLAB: 0.564 at b = 1/2.7). It applies to the parameters made from `macro`;
     * given bulk FCC parameters (ADEM_MICRO_BULK) carry the FCC one already, so the section
     * takes f times it and 3-D nothing; parameters as given take nothing. */
    adem_burgers_micro mm = d->micro;
    const int given = mm.K_mn != 0.0;
    if (!given) TRY(adem_burgers_micro_from_macro(&mm, &d->macro, 2.0 * rm, d->nu));
    const double b = mm.K_ms / mm.K_mn;
    const double f_section = (1.0 / (1.0 - d->nu * d->nu)) / adem_hex_modulus_factor(b);
    if (!given)
        I->lattice_factor = section ? f_section : 1.0 / adem_fcc_modulus_factor(b);
    else if (d->micro_basis == ADEM_MICRO_BULK && section)
        I->lattice_factor = f_section * adem_fcc_modulus_factor(b);
    else
        I->lattice_factor = 1.0;
    micro_scale(&mm, I->lattice_factor);
    I->micro = mm;
    double ka = d->aggregate_stiffness > 0.0 ? d->aggregate_stiffness
                                             : d->aggregate_stiffness_ratio * mm.K_mn;
    I->aggregate_stiffness = ka;
    adem_burgers_micro ma;
    TRY(adem_burgers_micro_mastic_aggregate(&ma, &mm, ka, ka / 2.5));
    TRY(linear_model(w, wt->mat_agg, wt->mat_agg, ka, ka / 2.5, d->aggregate_friction));
    TRY(burgers_model(w, wt->mat_mastic, wt->mat_mastic, &mm, d->lambda));
    TRY(burgers_model(w, wt->mat_mastic, wt->mat_agg, &ma, d->lambda));
    TRY(linear_model(w, wt->mat_mould, wt->mat_agg, ka, ka / 2.5, d->mould_friction));
    TRY(linear_model(w, wt->mat_mould, wt->mat_mastic, mm.K_mn, mm.K_ms, d->mould_friction));
    if (slice) {
        /* frictionless side walls: normal springs only (the plane-strain constraint) */
        TRY(linear_model(w, wt->mat_side, wt->mat_agg, ka, 0.0, 0.0));
        TRY(linear_model(w, wt->mat_side, wt->mat_mastic, mm.K_mn, 0.0, 0.0));
    }
    wt->load = thin ? d->wheel.load * thickness / d->wheel.width : d->wheel.load;
    I->wheel_load = wt->load;
    sphere_set S;
    TRY(spheres_of(sp, &S));
    double x_start = wt->x_centre - 0.5 * wt->travel, spacing = 0.0, z_touch = 0.0;
    if ((st = surface_of(wt, &S, rm, x_start, R, &spacing, &z_touch))) {
        spheres_free(&S);
        adem_wheel_tracking_destroy(wt);
        return st;
    }
    /* ---- the rubber: the stiffness at which the wheel makes the patch on the frozen surface
     * (the standard's rigid plate is the specimen's own surface: rubber.h), over positions
     * 1 mm apart along the loaded path (5 mm in the slab, whose band is 25 times wider) */
    rubber_surface rs = {.x = S.x, .r = S.r, .n = S.n, .y_centre = wt->y_plane,
                         .half_width = 0.5 * (thin ? thickness : d->wheel.width),
                         .x_from = wt->x_centre - 0.5 * wt->travel,
                         .x_to = wt->x_centre + 0.5 * wt->travel, .radius = R, .load = wt->load};
    rs.samples = 1 + (int)floor(wt->travel / (thin ? 1e-3 : 5e-3));
    if (d->rubber_fit == ADEM_RUBBER_FIT_CENTRE) {
        rs.x_from = wt->x_centre - 0.5 * d->patch_length;
        rs.x_to = wt->x_centre + 0.5 * d->patch_length;
        rs.samples = 1 + (int)floor(d->patch_length / 1e-3);
    }
    rubber_fit rf;
    st = rubber_fit_compute(&rf, &rs, d->patch_length);
    spheres_free(&S);
    TRY(st);
    double kw = rf.stiffness;
    I->wheel_stiffness = kw, I->surface_spacing = spacing;
    I->rubber_patch_mean = rf.patch_mean, I->rubber_patch_sd = rf.patch_sd;
    I->rubber_pressure = wt->load / (rf.patch_mean * (thin ? thickness : d->wheel.width));
    I->rubber_deflection = rf.sink_mean;
    TRY(linear_model(w, wt->mat_wheel, wt->mat_agg, kw, kw * 2.0 / 7.0, d->wheel_friction));
    TRY(linear_model(w, wt->mat_wheel, wt->mat_mastic, kw, kw * 2.0 / 7.0, d->wheel_friction));
    /* ---- bodies and their bonds */
    TRY(adem_specimen_add_to_world(wt->spec, w, wt->mat_agg, wt->mat_mastic, &wt->first_id));
    wt->n_agg = adem_specimen_aggregate_count(sp);
    wt->n_mastic = adem_specimen_mastic_count(sp);
    TRY(adem_world_bond_counts(w, &I->bonds, NULL));
    I->bodies = adem_world_body_count(w);
    I->spheres = adem_world_sphere_count(w);
    I->aggregates = wt->n_agg, I->mastic_balls = wt->n_mastic;
    /* ---- mould: bottom and the two ends (and the two sides of a slab) */
    TRY(add_plane(wt, 0, 0, lo[2], 0, 0, 1, wt->mat_mould));
    TRY(add_plane(wt, lo[0], 0, 0, 1, 0, 0, wt->mat_mould));
    TRY(add_plane(wt, hi[0], 0, 0, -1, 0, 0, wt->mat_mould));
    if (!section) {
        int32_t side = slice ? wt->mat_side : wt->mat_mould;
        TRY(add_plane(wt, 0, lo[1], 0, 0, 1, 0, side));
        TRY(add_plane(wt, 0, hi[1], 0, 0, -1, 0, side));
    }
    /* ---- initial state for the kinematics and the settlement */
    size_t na = (size_t)wt->n_agg;
    wt->agg_x0 = malloc((na ? na : 1) * 3 * sizeof(double));
    wt->agg_q0 = malloc((na ? na : 1) * 4 * sizeof(double));
    wt->agg_size = malloc((na ? na : 1) * sizeof(double));
    if (!wt->agg_x0 || !wt->agg_q0 || !wt->agg_size) TRY(ADEM_ERR_NOMEM);
    if (na) {
        TRY(adem_world_get_state(w, ADEM_STATE_POSITION, wt->first_id, wt->n_agg, wt->agg_x0,
                                 3 * na));
        TRY(adem_world_get_state(w, ADEM_STATE_ORIENTATION, wt->first_id, wt->n_agg, wt->agg_q0,
                                 4 * na));
    }
    for (size_t k = 0; k < na; ++k) {
        adem_aggregate_info ai;
        TRY(adem_specimen_get_aggregate(sp, (int64_t)k, &ai));
        wt->agg_size[k] = ai.sieve_size;
    }
    for (size_t k = 0; k < wt->n_surf; ++k)
        TRY(body_z(wt, wt->surf[k], &wt->surf_z0[k]));
    /* ---- time step: safety x the critical step of a mastic ball (six bonded neighbours) or
     * of the lightest body */
    double m_ball = rho_m * f * 4.0 / 3.0 * ADEM_PI * rm * rm * rm;
    double tau_ball = sqrt(m_ball / (6.0 * (mm.K_mn + mm.K_ms)));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.local_damping = d->local_damping;
    id.safety = d->safety;
    id.plane_axis = section ? 1 : -1;
    double dt = d->dt;
    if (dt == 0.0) {
        if (d->raise_light_bodies) {
            dt = d->safety * tau_ball;
        } else {
            adem_integrator *probe;
            TRY(adem_integrator_create(&probe, w, &id));
            double dc = 0.0;
            st = adem_integrator_critical_dt(probe, &dc);
            adem_integrator_destroy(probe);
            if (st) {
                adem_wheel_tracking_destroy(wt);
                return st;
            }
            dt = d->safety * dc;
            if (tau_ball * d->safety < dt) dt = tau_ball * d->safety;
        }
    }
    wt->pass_time = 60.0 / d->passes_per_minute / d->lambda;
    int64_t nstep = (int64_t)ceil(wt->pass_time / dt * (1.0 - 1e-12));
    if (nstep < 1) nstep = 1;
    dt = wt->pass_time / (double)nstep;
    I->dt = dt, I->steps_per_pass = nstep;
    id.dt = dt;
    if (d->raise_light_bodies) id.density_scaling = ADEM_DENSITY_SCALING_RAISE;
    TRY(adem_integrator_create(&wt->it, w, &id));
    /* ---- the wheel */
    adem_wheel_def whd = d->wheel;
    whd.pass_time = wt->pass_time;
    whd.load = wt->load;
    wt->delay_steps = (int64_t)ceil(d->wheel.start_delay / d->lambda / dt);
    if (wt->delay_steps < 1) wt->delay_steps = 1;
    wt->start_delay = (double)wt->delay_steps * dt;
    whd.start_delay = wt->start_delay;
    whd.load_ramp_time = d->wheel.start_delay > 0.0
                             ? d->wheel.load_ramp_time / d->wheel.start_delay * wt->start_delay
                             : 0.0;
    whd.centre[0] = wt->x_centre, whd.centre[1] = wt->y_plane, whd.centre[2] = z_touch;
    whd.axis[0] = 0, whd.axis[1] = 1, whd.axis[2] = 0;
    whd.direction[0] = 1, whd.direction[1] = 0, whd.direction[2] = 0;
    whd.contact_stiffness = kw;
    whd.material = wt->mat_wheel;
    /* the servo's speed: the wheel starts in the air with the gain of one contact, and an
     * unbounded first approach would drive it through the rubber into the specimen; a quarter
     * of the travel's plateau speed (the surface's slopes under a rolling wheel are a few per
     * cent), and at least what presses the rubber to its patch deflection in a quarter of the
     * load ramp */
    if (whd.max_velocity == 0.0) {
        double V = wt->travel / (wt->pass_time * (1.0 - whd.reversal_fraction));
        double ramp = whd.load_ramp_time > 0.0 ? whd.load_ramp_time : wt->start_delay;
        whd.max_velocity = fmax(0.25 * V, 4.0 * rf.sink_mean / ramp);
    }
    if (!isfinite(z_touch)) {
        adem_wheel_tracking_destroy(wt);
        return adem_fail(ADEM_ERR_STATE,
                         "adem_wheel_tracking_create: no sphere under the "
                         "wheel's start position x = %g m",
                         x_start);
    }
    TRY(adem_fixture_wheel_create(&wt->wheel, w, &whd));
    TRY(adem_fixture_wheel_cylinder_get(&wt->cyl, wt->wheel));
    /* ---- the protocol */
    I->passes_planned =
        d->passes > 0 ? d->passes : (int64_t)llround(d->minutes * d->passes_per_minute);
    if (I->passes_planned < 1) I->passes_planned = 1;
    I->lab_minutes = (double)I->passes_planned / d->passes_per_minute;
    I->lambda = d->lambda, I->density_scale = f, I->acceleration = d->lambda * sqrt(f);
    I->plane_mode = section;
    wt->h_first = NAN;
#undef TRY
    *out = wt;
    return ADEM_OK;
}

adem_status adem_wheel_tracking_info_get(adem_wheel_tracking_info *out,
                                         const adem_wheel_tracking *wt)
{
    ADEM_CHECK_NULL(out);
    ADEM_CHECK_NULL(wt);
    *out = wt->info;
    /* the masses of the last step (none before one: the zeros stay) */
    double add = 0.0, mx = 1.0;
    if (wt->def.raise_light_bodies && !adem_integrator_mass_scaling_get(&add, &mx, wt->it))
        out->mass_added_fraction = add, out->mass_max_factor = mx;
    return ADEM_OK;
}

/* The active contacts of wall fixture fx into wt->wc (grown as needed); *n gets their count. */
static adem_status wall_contacts_now(adem_wheel_tracking *wt, const adem_fixture *fx, size_t *n)
{
    adem_status st = adem_fixture_contacts_get(NULL, 0, n, fx);
    if (st) return st;
    if (*n > wt->capwc) {
        free(wt->wc);
        wt->capwc = *n + *n / 2 + 16;
        wt->wc = malloc(wt->capwc * sizeof *wt->wc);
        if (!wt->wc) {
            wt->capwc = 0;
            return adem_fail(ADEM_ERR_NOMEM, "out of memory for the wall contacts");
        }
    }
    return adem_fixture_contacts_get(wt->wc, wt->capwc, n, fx);
}

/* The extent of the wheel's contacts along the travel, m. */
static adem_status patch_now(adem_wheel_tracking *wt, double *out)
{
    size_t n = 0;
    adem_status st = wall_contacts_now(wt, wt->cyl, &n);
    if (st) return st;
    double a = INFINITY, b = -INFINITY;
    for (size_t k = 0; k < n; ++k) {
        if (wt->wc[k].point[0] < a) a = wt->wc[k].point[0];
        if (wt->wc[k].point[0] > b) b = wt->wc[k].point[0];
    }
    *out = n ? b - a : 0.0;
    return ADEM_OK;
}

static int on_step(adem_world *world, int64_t step, double time, void *user)
{
    (void)world, (void)step, (void)time;
    adem_wheel_tracking *wt = user;
    adem_wheel_state s;
    if (adem_fixture_wheel_state_get(&s, wt->wheel)) return 1;
    if (s.crossings != wt->crossings_seen) {
        wt->crossings_seen = s.crossings;
        if (patch_now(wt, &wt->patch_cross)) return 1;
    }
    return 0;
}

static adem_status record_pass(adem_wheel_tracking *wt, double wall)
{
    adem_wheel_pass P;
    adem_status st = adem_fixture_wheel_pass_get(&P, wt->wheel);
    if (st) return st;
    if (adem_grow((void **)&wt->res, &wt->capres, wt->nres + 1, sizeof *wt->res))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for the pass results");
    adem_wheel_tracking_pass *r = &wt->res[wt->nres];
    memset(r, 0, sizeof *r);
    r->pass = P.pass;
    r->lab_minutes = (double)P.pass / wt->def.passes_per_minute;
    if (isnan(wt->h_first)) wt->h_first = P.crossing_height;
    r->rut = wt->h_first - P.crossing_height;
    double s = 0.0;
    for (size_t k = 0; k < wt->n_surf; ++k) {
        double z;
        if ((st = body_z(wt, wt->surf[k], &z))) return st;
        s += wt->surf_z0[k] - z;
    }
    r->settlement = wt->n_surf ? s / (double)wt->n_surf : 0.0;
    r->load_mean = P.load_mean;
    r->load_error_mean = (P.load_mean - wt->load) / wt->load;
    r->load_error_crossing = (P.crossing_load - wt->load) / wt->load;
    r->patch = wt->patch_cross;
    r->pressure = r->patch > 0.0 ? P.crossing_load / (r->patch * wt->info.thickness) : NAN;
    adem_world_stats ws;
    if ((st = adem_world_get_stats(wt->world, &ws))) return st;
    r->ke_ratio = ws.pe_elastic > 0.0 ? (ws.ke_trans + ws.ke_rot) / ws.pe_elastic : NAN;
    r->steps = ws.steps - wt->step_base;
    r->wall_seconds = wall;
    wt->nres++;
    return ADEM_OK;
}

adem_status adem_wheel_tracking_run(adem_wheel_tracking *wt, int64_t passes,
                                    adem_wheel_tracking_pass_fn fn, void *user)
{
    ADEM_CHECK_NULL(wt);
    if (passes < 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: passes = %lld must be >= 0", __func__,
                         (long long)passes);
    if (passes == 0) passes = wt->info.passes_planned;
    adem_status st;
    while ((int64_t)wt->nres < passes) {
        double t0 = adem_omp_time();
        adem_world_stats ws;
        if ((st = adem_world_get_stats(wt->world, &ws))) return st;
        int64_t end =
            wt->step_base + wt->delay_steps + ((int64_t)wt->nres + 1) * wt->info.steps_per_pass;
        if ((st = adem_integrator_run_steps(wt->it, end - ws.steps, on_step, wt))) return st;
        if ((st = record_pass(wt, adem_omp_time() - t0))) return st;
        if (fn && fn(wt, &wt->res[wt->nres - 1], user))
            return adem_fail(ADEM_ERR_CALLBACK,
                             "%s: the pass callback stopped the run after pass "
                             "%lld",
                             __func__, (long long)wt->nres);
    }
    return ADEM_OK;
}

adem_status adem_wheel_tracking_passes_get(adem_wheel_tracking_pass *out, size_t cap, size_t *count,
                                           const adem_wheel_tracking *wt)
{
    ADEM_CHECK_NULL(count);
    ADEM_CHECK_NULL(wt);
    *count = wt->nres;
    if (!out) return ADEM_OK;
    size_t n = wt->nres < cap ? wt->nres : cap;
    memcpy(out, wt->res, n * sizeof *out);
    if (cap < wt->nres)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu < %zu passes", __func__, cap, wt->nres);
    return ADEM_OK;
}

adem_status adem_wheel_tracking_ds_compute(double *out, double d45, double d60,
                                           double passes_per_minute)
{
    ADEM_CHECK_NULL(out);
    *out = NAN;
    if (!isfinite(d45) || !isfinite(d60))
        return adem_fail(ADEM_ERR_INVALID, "%s: d45 = %g m and d60 = %g m must be finite", __func__,
                         d45, d60);
    ADEM_CHECK_POS(passes_per_minute, "1/min");
    if (!(d60 > d45)) {
        *out = INFINITY;
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: d60 = %g m <= d45 = %g m: no rutting between minutes 45 and 60, DS "
                         "is infinite",
                         __func__, d60, d45);
    }
    *out = 15.0 * passes_per_minute / ((d60 - d45) * 1e3);
    if (!isfinite(*out))
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: d60 - d45 = %g m is too small for a finite DS (%g passes/mm)",
                         __func__, d60 - d45, *out);
    return ADEM_OK;
}

adem_status adem_wheel_tracking_parts_get(adem_world **world, adem_fixture **wheel,
                                          adem_fixture **mould, const adem_wheel_tracking *wt)
{
    ADEM_CHECK_NULL(wt);
    if (world) *world = wt->world;
    if (wheel) *wheel = wt->wheel;
    if (mould) *mould = wt->mould[0];
    return ADEM_OK;
}

adem_status adem_wheel_tracking_mould_get(adem_fixture **out, size_t cap, size_t *count,
                                          const adem_wheel_tracking *wt)
{
    if (count) *count = 0;
    ADEM_CHECK_NULL(wt);
    if (cap > 0 && !out)
        return adem_fail(ADEM_ERR_NULL, "%s: argument 'out' is NULL with cap = %zu", __func__,
                         cap);
    for (int k = 0; k < wt->n_mould && (size_t)k < cap; ++k)
        out[k] = wt->mould[k];
    if (count) *count = (size_t)wt->n_mould;
    return ADEM_OK;
}

adem_status adem_wheel_tracking_specimen_get(const adem_specimen **out,
                                             const adem_wheel_tracking *wt)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(wt);
    *out = wt->spec;
    return ADEM_OK;
}

/* ---------------------------------------------------------------- checkpoints */

#define PASS_FIELDS 12
#define WHEEL_FIELDS 12

static void pass_pack(const adem_wheel_tracking_pass *p, double *v)
{
    double f[PASS_FIELDS] = {(double)p->pass,    p->lab_minutes,   p->rut,
                             p->settlement,      p->load_mean,     p->load_error_crossing,
                             p->load_error_mean, p->patch,         p->pressure,
                             p->ke_ratio,        (double)p->steps, p->wall_seconds};
    memcpy(v, f, sizeof f);
}

static void pass_unpack(const double *v, adem_wheel_tracking_pass *p)
{
    p->pass = (int64_t)v[0], p->lab_minutes = v[1], p->rut = v[2], p->settlement = v[3];
    p->load_mean = v[4], p->load_error_crossing = v[5], p->load_error_mean = v[6];
    p->patch = v[7], p->pressure = v[8], p->ke_ratio = v[9], p->steps = (int64_t)v[10];
    p->wall_seconds = v[11];
}

adem_status adem_wheel_tracking_checkpoint_write(const adem_wheel_tracking *wt, const char *path)
{
    ADEM_CHECK_NULL(wt);
    ADEM_CHECK_NULL(path);
    adem_wheel_state s;
    adem_status st = adem_fixture_wheel_state_get(&s, wt->wheel);
    if (st) return adem_fail_in(st, __func__);
    double wv[WHEEL_FIELDS] = {
        s.position[0],    s.position[1],         s.position[2],       s.clock,
        s.servo_integral, (double)s.passes_done, (double)s.crossings, s.crossing_height,
        s.crossing_time,  s.crossing_load,       (double)s.contacts,  0.0};
    double tv[5] = {wt->h_first, (double)wt->crossings_seen, wt->patch_cross, (double)wt->nres,
                    (double)wt->step_base};
    double *rv = malloc((wt->nres ? wt->nres : 1) * PASS_FIELDS * sizeof *rv);
    if (!rv) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    for (size_t k = 0; k < wt->nres; ++k)
        pass_pack(&wt->res[k], rv + PASS_FIELDS * k);
    adem_io_extra ex[3] = {{"wheel_tracking_state", tv, 5},
                           {"wheel_state", wv, WHEEL_FIELDS},
                           {"wheel_tracking_passes", rv, wt->nres * PASS_FIELDS}};
    st = adem_io_checkpoint_write(path, wt->world, wt->it, ex, 3);
    free(rv);
    return adem_fail_in(st, __func__);
}

static adem_status extra_exact(double *out, size_t n, const char *path, const char *name)
{
    size_t got = 0;
    adem_status st = adem_io_checkpoint_extra_get(out, n, &got, path, name);
    if (st) return st;
    if (got != n)
        return adem_fail(ADEM_ERR_FORMAT,
                         "adem_wheel_tracking_checkpoint_restore: %s: extra '%s' has %zu values, "
                         "expected %zu",
                         path, name, got, n);
    return ADEM_OK;
}

adem_status adem_wheel_tracking_checkpoint_restore(adem_wheel_tracking *wt, const char *path)
{
    ADEM_CHECK_NULL(wt);
    ADEM_CHECK_NULL(path);
    if (wt->nres > 0)
        return adem_fail(ADEM_ERR_STATE,
                         "%s: the test has run %zu passes already: restore into a new one",
                         __func__, wt->nres);
    /* everything read and checked before anything changes */
    /* the test's state: 4 values, or 5 with the step base (written since the transfers) */
    double tv[5] = {0, 0, 0, 0, 0}, wv[WHEEL_FIELDS];
    size_t ntv = 0;
    adem_status st = adem_io_checkpoint_extra_get(tv, 5, &ntv, path, "wheel_tracking_state");
    if (!st && ntv != 4 && ntv != 5)
        st = adem_fail(ADEM_ERR_FORMAT, "%s: %s: extra 'wheel_tracking_state' has %zu values, "
                       "expected 4 or 5", __func__, path, ntv);
    if (!st) st = extra_exact(wv, WHEEL_FIELDS, path, "wheel_state");
    if (st) return adem_fail_in(st, __func__);
    if (!(fabs(tv[4]) <= 1e18 && tv[4] == floor(tv[4])))
        return adem_fail(ADEM_ERR_FORMAT, "%s: %s: step base %g is not a whole number of steps",
                         __func__, path, tv[4]);
    for (int k = 0; k < WHEEL_FIELDS; ++k)
        if (!isfinite(wv[k]) && !(k >= 7 && k <= 9))
            return adem_fail(ADEM_ERR_FORMAT, "%s: %s: wheel_state[%d] = %g is not finite",
                             __func__, path, k, wv[k]);
    if (!(tv[3] >= 0.0 && tv[3] <= 1e9 && tv[3] == floor(tv[3])))
        return adem_fail(ADEM_ERR_FORMAT, "%s: %s: pass count %g", __func__, path, tv[3]);
    size_t np = (size_t)tv[3];
    double *rv = malloc((np ? np : 1) * PASS_FIELDS * sizeof *rv);
    adem_wheel_tracking_pass *res = malloc((np ? np : 1) * sizeof *res);
    if (!rv || !res) {
        free(rv), free(res);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    }
    if ((st = extra_exact(rv, np * PASS_FIELDS, path, "wheel_tracking_passes"))) {
        free(rv), free(res);
        return adem_fail_in(st, __func__);
    }
    for (size_t k = 0; k < np; ++k) {
        pass_unpack(rv + PASS_FIELDS * k, &res[k]);
        if (res[k].pass != (int64_t)k + 1) {
            long long got = (long long)res[k].pass;
            free(rv), free(res);
            return adem_fail(ADEM_ERR_FORMAT, "%s: %s: pass record %zu is numbered %lld", __func__,
                             path, k, got);
        }
    }
    free(rv);
    if ((st = adem_io_checkpoint_restore(wt->world, wt->it, path))) {
        free(res);
        return adem_fail_in(st, __func__);
    }
    adem_wheel_state s;
    memset(&s, 0, sizeof s);
    for (int k = 0; k < 3; ++k)
        s.position[k] = wv[k];
    s.clock = wv[3], s.servo_integral = wv[4];
    s.passes_done = (int64_t)wv[5], s.crossings = (int64_t)wv[6];
    s.crossing_height = wv[7], s.crossing_time = wv[8], s.crossing_load = wv[9];
    s.contacts = (int64_t)wv[10];
    if ((st = adem_fixture_wheel_state_set(wt->wheel, &s))) {
        free(res);
        return adem_fail_in(st, __func__);
    }
    free(wt->res);
    wt->res = res, wt->nres = wt->capres = np;
    wt->h_first = tv[0], wt->crossings_seen = (int64_t)tv[1], wt->patch_cross = tv[2];
    wt->step_base = (int64_t)tv[4];
    return ADEM_OK;
}

/* ---------------------------------------------------------------- state transfer */

#define XFN "adem_wheel_tracking_state_transfer"

static int differs_rel(double a, double b) { return !(fabs(a - b) <= 1e-12 * fabs(b)); }

/* The make-up both tests must share. */
static adem_status transfer_check(const adem_wheel_tracking *dst, const adem_wheel_tracking *src)
{
    if (dst->nres > 0)
        return adem_fail(ADEM_ERR_STATE, "%s: dst has run %zu passes already: transfer into a "
                         "new test", XFN, dst->nres);
    if (src->nres == 0)
        return adem_fail(ADEM_ERR_STATE, "%s: src has not completed a pass", XFN);
    adem_world_stats a, b;
    adem_status st = adem_world_get_stats(dst->world, &a);
    if (!st) st = adem_world_get_stats(src->world, &b);
    if (st) return st;
    if (a.steps != 0)
        return adem_fail(ADEM_ERR_STATE, "%s: dst's world has taken %lld steps: transfer into a "
                         "new test", XFN, (long long)a.steps);
    if (a.bodies != b.bodies || a.spheres != b.spheres || dst->n_agg != src->n_agg ||
        dst->first_id != src->first_id)
        return adem_fail(ADEM_ERR_STATE, "%s: dst has %lld bodies, %lld spheres and %lld "
                         "aggregates, src %lld, %lld and %lld: not the same specimen", XFN,
                         (long long)a.bodies, (long long)a.spheres, (long long)dst->n_agg,
                         (long long)b.bodies, (long long)b.spheres, (long long)src->n_agg);
    if (memcmp(dst->agg_x0, src->agg_x0, 3 * (size_t)src->n_agg * sizeof(double)))
        return adem_fail(ADEM_ERR_STATE, "%s: the aggregates of dst and src start at other "
                         "places: not the same specimen", XFN);
    if (differs_rel(dst->def.passes_per_minute, src->def.passes_per_minute) ||
        differs_rel(dst->load, src->load) || differs_rel(dst->travel, src->travel))
        return adem_fail(ADEM_ERR_STATE, "%s: the protocols differ (passes per minute %g and %g, "
                         "load %g and %g N, travel %g and %g m)", XFN,
                         dst->def.passes_per_minute, src->def.passes_per_minute, dst->load,
                         src->load, dst->travel, src->travel);
    return ADEM_OK;
}

adem_status adem_wheel_tracking_state_transfer(adem_wheel_tracking *dst,
                                               const adem_wheel_tracking *src)
{
    ADEM_CHECK_NULL(dst);
    ADEM_CHECK_NULL(src);
    adem_status st = transfer_check(dst, src);
    if (st) return st;
    const double r = dst->def.lambda / src->def.lambda; /* velocities: dst's over src's */
    adem_wheel_state ws;
    adem_wheel_tracking_pass *res = malloc(src->nres * sizeof *res);
    if (!res) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", XFN);
    memcpy(res, src->res, src->nres * sizeof *res);
    adem_world_stats sstat, dstat;
    if ((st = adem_fixture_wheel_state_get(&ws, src->wheel)) ||
        (st = adem_world_get_stats(src->world, &sstat)) ||
        /* the world: bodies, contacts with their histories, walls (the wheel's cylinder) */
        (st = adem_world_state_copy(dst->world, src->world, r)) ||
        (st = adem_world_get_stats(dst->world, &dstat))) {
        free(res);
        return adem_fail_in(st, XFN);
    }
    /* the wheel's drive and servo on dst's schedule, the end of the passes done (on the same
     * schedule the clock stays as it is, so that the run goes on bit-identically) */
    const int64_t n = (int64_t)src->nres;
    if (!(r == 1.0 && src->info.dt == dst->info.dt && src->delay_steps == dst->delay_steps)) {
        /* on a clock that starts with the wheel's (so that dst's checkpoints give the clock
         * back exactly, as a run's from the start do) */
        ws.clock = dst->start_delay + (double)n * dst->pass_time;
        if ((st = adem_world_time_set(dst->world, ws.clock))) {
            free(res);
            return adem_fail_in(st, XFN);
        }
        if (isfinite(ws.crossing_time))
            ws.crossing_time = ws.clock - (sstat.time - ws.crossing_time) / r;
    }
    ws.servo_integral *= r;
    if ((st = adem_fixture_wheel_state_set(dst->wheel, &ws))) {
        free(res);
        return adem_fail_in(st, XFN);
    }
    free(dst->res);
    dst->res = res, dst->nres = dst->capres = src->nres;
    dst->h_first = src->h_first, dst->crossings_seen = src->crossings_seen;
    dst->patch_cross = src->patch_cross;
    dst->step_base = dstat.steps - (dst->delay_steps + n * dst->info.steps_per_pass);
    return ADEM_OK;
}

/* ---------------------------------------------------------------- micromechanics */

adem_status adem_wheel_tracking_aggregates_get(adem_wheel_tracking_aggregate *out, size_t cap,
                                               size_t *count, const adem_wheel_tracking *wt)
{
    ADEM_CHECK_NULL(count);
    ADEM_CHECK_NULL(wt);
    size_t n = (size_t)wt->n_agg;
    *count = n;
    if (!out) return ADEM_OK;
    if (cap < n)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu < %zu aggregates", __func__, cap, n);
    for (size_t k = 0; k < n; ++k) {
        double x[3], q[4];
        int64_t id = wt->first_id + (int64_t)k;
        adem_status st = adem_world_get_state(wt->world, ADEM_STATE_POSITION, id, 1, x, 3);
        if (!st) st = adem_world_get_state(wt->world, ADEM_STATE_ORIENTATION, id, 1, q, 4);
        if (st) return st;
        adem_wheel_tracking_aggregate *a = &out[k];
        a->body = id;
        a->sieve_size = wt->agg_size[k];
        const double *q0 = wt->agg_q0 + 4 * k;
        for (int d = 0; d < 3; ++d)
            a->x0[d] = wt->agg_x0[3 * k + d], a->dx[d] = x[d] - a->x0[d];
        /* the rotation since the start: q q0^-1 as an axis times an angle in (-pi, pi] */
        double qi[4] = {q0[0], -q0[1], -q0[2], -q0[3]}, r[4];
        quat_mul(q, qi, r);
        if (r[0] < 0.0)
            for (int d = 0; d < 4; ++d)
                r[d] = -r[d];
        double sn = sqrt(r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
        double ang = 2.0 * atan2(sn, r[0]);
        for (int d = 0; d < 3; ++d)
            a->rotation[d] = sn > 0.0 ? ang * r[1 + d] / sn : 0.0;
    }
    return ADEM_OK;
}

static adem_status contacts_now(adem_wheel_tracking *wt, size_t *n)
{
    adem_status st = adem_world_get_contacts(wt->world, NULL, 0, n);
    if (st) return st;
    if (*n > wt->capci) {
        free(wt->ci);
        wt->capci = *n + *n / 2 + 16;
        wt->ci = malloc(wt->capci * sizeof *wt->ci);
        if (!wt->ci) return adem_fail(ADEM_ERR_NOMEM, "out of memory for the contact list");
    }
    return adem_world_get_contacts(wt->world, wt->ci, wt->capci, n);
}

/* The normal component (along the unit normal n) and the shear magnitude of a force F. */
static void split_force(const double F[3], const double n[3], double *fn, double *fs)
{
    double f = v3_dot(F, n), t[3];
    for (int d = 0; d < 3; ++d)
        t[d] = F[d] - f * n[d];
    *fn = f, *fs = v3_norm(t);
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Statistics of the normal forces fn[0..n) (sorted in place) and shear forces fs. */
static void stats_of(adem_wheel_tracking_contacts *c, double *fn, const double *fs, size_t n)
{
    c->count = (int64_t)n;
    if (!n) return;
    double s = 0.0, t = 0.0;
    for (size_t k = 0; k < n; ++k)
        s += fn[k], t += fs[k];
    qsort(fn, n, sizeof *fn, cmp_d);
    c->fn_mean = s / (double)n, c->fs_mean = t / (double)n;
    c->fn_max = fn[n - 1];
    size_t q = (size_t)ceil(0.95 * (double)n);
    c->fn_p95 = fn[q > 0 ? q - 1 : 0];
}

adem_status adem_wheel_tracking_contacts_get(adem_wheel_tracking_contacts *out, size_t cap,
                                             int64_t *broken, double *coordination,
                                             const adem_wheel_tracking *wt_c)
{
    ADEM_CHECK_NULL(out);
    ADEM_CHECK_NULL(wt_c);
    if (cap < 2 * ADEM_WT_CONTACT_TYPES)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu < %d", __func__, cap,
                         2 * ADEM_WT_CONTACT_TYPES);
    adem_wheel_tracking *wt = (adem_wheel_tracking *)wt_c; /* scratch buffers only */
    size_t n = 0;
    adem_status st = contacts_now(wt, &n);
    if (st) return st;
    size_t nw = 0, nm = 0, cnt;
    if ((st = adem_fixture_contacts_get(NULL, 0, &nw, wt->cyl))) return st;
    for (int k = 0; k < wt->n_mould; ++k) {
        if ((st = adem_fixture_contacts_get(NULL, 0, &cnt, wt->mould[k]))) return st;
        nm += cnt;
    }
    size_t tot = n + nw + nm;
    double *fn = malloc((tot ? tot : 1) * sizeof *fn), *fs = malloc((tot ? tot : 1) * sizeof *fs);
    int *cls = malloc((tot ? tot : 1) * sizeof *cls);
    if (!fn || !fs || !cls) {
        free(fn), free(fs), free(cls);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    }
    int64_t agg_contacts = 0;
    for (size_t k = 0; k < n; ++k) {
        const adem_contact_info *c = &wt->ci[k];
        int a0 = c->material[0] == wt->mat_agg, a1 = c->material[1] == wt->mat_agg;
        int type = a0 && a1   ? ADEM_WT_CONTACT_AGG_AGG
                   : a0 || a1 ? ADEM_WT_CONTACT_AGG_MASTIC
                              : ADEM_WT_CONTACT_MASTIC_MASTIC;
        if (type == ADEM_WT_CONTACT_AGG_AGG) agg_contacts++;
        /* force on side 1 along the normal from 0 to 1: compression pushes side 1 away */
        split_force(c->force, c->normal, &fn[k], &fs[k]);
        cls[k] = 2 * type + (c->bond == 1);
    }
    size_t m = n;
    for (int q = -1; q < wt->n_mould; ++q) {
        adem_fixture *fx = q < 0 ? wt->cyl : wt->mould[q];
        size_t c = 0;
        if ((st = wall_contacts_now(wt, fx, &c))) break;
        for (size_t k = 0; k < c && m < tot; ++k) {
            split_force(wt->wc[k].force, wt->wc[k].normal, &fn[m], &fs[m]);
            cls[m++] = 2 * (q < 0 ? ADEM_WT_CONTACT_WHEEL : ADEM_WT_CONTACT_MOULD);
        }
    }
    if (!st) {
        double *bfn = malloc((m ? m : 1) * sizeof *bfn), *bfs = malloc((m ? m : 1) * sizeof *bfs);
        if (!bfn || !bfs) st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
        for (int g = 0; g < 2 * ADEM_WT_CONTACT_TYPES && !st; ++g) {
            size_t c = 0;
            for (size_t k = 0; k < m; ++k)
                if (cls[k] == g) bfn[c] = fn[k], bfs[c++] = fs[k];
            adem_wheel_tracking_contacts *o = &out[g];
            memset(o, 0, sizeof *o);
            o->type = g / 2, o->bonded = g % 2;
            stats_of(o, bfn, bfs, c);
        }
        free(bfn), free(bfs);
    }
    free(fn), free(fs), free(cls);
    if (st) return st;
    if (broken) {
        int64_t intact = 0;
        if ((st = adem_world_bond_counts(wt->world, &intact, broken))) return st;
    }
    if (coordination)
        *coordination = wt->n_agg ? 2.0 * (double)agg_contacts / (double)wt->n_agg : 0.0;
    return ADEM_OK;
}

adem_status adem_wheel_tracking_chains_get(adem_wheel_tracking_chain *out, size_t cap,
                                           size_t *count, double *fn_mean,
                                           const adem_wheel_tracking *wt_c)
{
    ADEM_CHECK_NULL(count);
    ADEM_CHECK_NULL(wt_c);
    adem_wheel_tracking *wt = (adem_wheel_tracking *)wt_c; /* scratch buffers only */
    size_t n = 0;
    adem_status st = contacts_now(wt, &n);
    if (st) return st;
    double s = 0.0;
    for (size_t k = 0; k < n; ++k)
        s += fabs(v3_dot(wt->ci[k].force, wt->ci[k].normal));
    double mean = n ? s / (double)n : 0.0;
    if (fn_mean) *fn_mean = mean;
    size_t c = 0;
    for (size_t k = 0; k < n; ++k) {
        const adem_contact_info *ci = &wt->ci[k];
        double f_n = fabs(v3_dot(ci->force, ci->normal));
        if (!(f_n > mean)) continue;
        if (out && c < cap) {
            out[c].body[0] = ci->body[0], out[c].body[1] = ci->body[1];
            for (int d = 0; d < 3; ++d)
                out[c].point[d] = ci->point[d];
            out[c].fn = f_n;
        }
        c++;
    }
    *count = c;
    if (out && c > cap)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu < %zu chain links", __func__, cap, c);
    return ADEM_OK;
}
