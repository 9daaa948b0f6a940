/* specimen.h: the virtual AC13 specimen. Gradation, volume fractions and air voids against the
 * mix design; geometry (no overlaps, inside the mould, pebbles against their polyhedra);
 * reproducibility; moulds and sections; HDF5 round trip; bad input; world and compaction
 * through the engine. Moulds are scaled down to keep the suite short; the full slab and the
 * creep cylinder are in tests/bench/bench_specimen.c. */
#include "testutil.h"

#include "specimen/aperture.h"
#include "specimen/geom.h"
#include "specimen/specimen_impl.h"

#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

Suite *specimen_suite(void);

/* ---------------------------------------------------------------- helpers */

static void box_def(adem_specimen_def *d, double lx, double ly, double lz)
{
    adem_specimen_def_init(d);
    d->mould = ADEM_MOULD_BOX;
    d->mould_size[0] = lx, d->mould_size[1] = ly, d->mould_size[2] = lz;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t i = 0; i < n; ++i)
        h = (h ^ c[i]) * 0x100000001b3ull;
    return h;
}

/* Hash of every generated array, read through the public accessors. */
static uint64_t specimen_hash(const adem_specimen *s)
{
    uint64_t h = 0xcbf29ce484222325ull;
    size_t np = 0, nm = 0, nb = 0;
    ADEM_OK_OR_FAIL(adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np));
    ADEM_OK_OR_FAIL(adem_specimen_get_mastic(s, NULL, 0, &nm));
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, NULL, NULL, NULL, 0, &nb));
    double *pp = malloc((3 * np + 1) * sizeof *pp), *pr = malloc((np + 1) * sizeof *pr);
    double *mp = malloc((3 * nm + 1) * sizeof *mp);
    int64_t *bb = malloc((2 * nb + 1) * sizeof *bb);
    int32_t *bp = malloc((2 * nb + 1) * sizeof *bp), *bt = malloc((nb + 1) * sizeof *bt);
    ADEM_OK_OR_FAIL(adem_specimen_get_pebbles(s, pp, pr, NULL, np, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_mastic(s, mp, nm, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, bb, bp, bt, nb, NULL));
    h = fnv(h, pp, 3 * np * sizeof *pp);
    h = fnv(h, pr, np * sizeof *pr);
    h = fnv(h, mp, 3 * nm * sizeof *mp);
    h = fnv(h, bb, 2 * nb * sizeof *bb);
    h = fnv(h, bp, 2 * nb * sizeof *bp);
    h = fnv(h, bt, nb * sizeof *bt);
    int64_t na = adem_specimen_aggregate_count(s);
    for (int64_t a = 0; a < na; ++a) {
        adem_aggregate_info in;
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate(s, a, &in));
        h = fnv(h, &in, sizeof in);
        double v[3 * 256];
        int32_t f[3 * 512];
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate_shape(s, a, v, 3 * 256, f, 3 * 512));
        h = fnv(h, v, 3 * (size_t)in.n_vertices * sizeof *v);
        h = fnv(h, f, 3 * (size_t)in.n_faces * sizeof *f);
    }
    free(pp);
    free(pr);
    free(mp);
    free(bb);
    free(bp);
    free(bt);
    return h;
}

static adem_specimen *generate_ok(const adem_specimen_def *d)
{
    adem_specimen *s = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_generate(&s, d));
    ck_assert_ptr_nonnull(s);
    return s;
}

typedef struct sweep_key {
    double lo;
    size_t i;
} sweep_key;

static int cmp_key(const void *a, const void *b)
{
    double x = ((const sweep_key *)a)->lo, y = ((const sweep_key *)b)->lo;
    return (x > y) - (x < y);
}

/* Largest overlap of two pebbles of different aggregates, by sweep and prune along x
 * (independent of the library's hash grid). */
static double brute_overlap(const adem_specimen *s)
{
    size_t np = 0;
    adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np);
    double *p = malloc((3 * np + 1) * sizeof *p), *r = malloc((np + 1) * sizeof *r);
    int64_t *own = malloc((np + 1) * sizeof *own);
    adem_specimen_get_pebbles(s, p, r, own, np, NULL);
    sweep_key *k = malloc((np + 1) * sizeof *k);
    for (size_t i = 0; i < np; ++i)
        k[i] = (sweep_key){p[3 * i] - r[i], i};
    qsort(k, np, sizeof *k, cmp_key);
    double worst = 0;
    for (size_t a = 0; a < np; ++a) {
        size_t i = k[a].i;
        double hi = p[3 * i] + r[i];
        for (size_t b = a + 1; b < np && k[b].lo < hi; ++b) {
            size_t j = k[b].i;
            if (own[i] == own[j]) continue;
            double dx = p[3 * i] - p[3 * j], dy = p[3 * i + 1] - p[3 * j + 1],
                   dz = p[3 * i + 2] - p[3 * j + 2];
            double ov = r[i] + r[j] - sqrt(dx * dx + dy * dy + dz * dz);
            worst = ov > worst ? ov : worst;
        }
    }
    free(k);
    free(p);
    free(r);
    free(own);
    return worst;
}

/* Largest distance by which any sphere leaves the mould [lo, hi] (cylinder if cyl). */
static double mould_excess(const adem_specimen *s, int cyl)
{
    double lo[3], hi[3], ex = -1e300;
    adem_specimen_bounds(s, lo, hi);
    size_t np = 0, nm = 0;
    adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np);
    adem_specimen_get_mastic(s, NULL, 0, &nm);
    double *p = malloc((3 * (np + nm) + 1) * sizeof *p), *r = malloc((np + nm + 1) * sizeof *r);
    adem_specimen_get_pebbles(s, p, r, NULL, np, NULL);
    adem_specimen_get_mastic(s, p + 3 * np, nm, NULL);
    for (size_t i = np; i < np + nm; ++i)
        r[i] = adem_specimen_mastic_radius(s);
    double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]), R = 0.5 * (hi[0] - lo[0]);
    for (size_t i = 0; i < np + nm; ++i) {
        const double *x = p + 3 * i;
        for (int k = cyl ? 2 : 0; k < 3; ++k) {
            ex = fmax(ex, lo[k] - (x[k] - r[i]));
            ex = fmax(ex, x[k] + r[i] - hi[k]);
        }
        if (cyl)
            ex = fmax(ex, sqrt((x[0] - cx) * (x[0] - cx) + (x[1] - cy) * (x[1] - cy)) + r[i] - R);
    }
    free(p);
    free(r);
    return ex;
}

static double max_coarse_error(const adem_specimen_stats *st)
{
    double e = 0;
    for (int i = 0; i < st->n_sieves; ++i)
        if (st->sieve_size[i] >= 2.36e-3 - 1e-12)
            e = fmax(e, fabs(st->coarse_passing_pct[i] - st->coarse_passing_target_pct[i]));
    return e;
}

/* ---------------------------------------------------------------- defaults and mix design */

START_TEST(test_defaults_ac13)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    ck_assert_uint_eq(d.version, ADEM_DEF_VERSION);
    ck_assert_int_eq(d.n_sieves, 10);
    static const double mm[10] = {16, 13.2, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
    static const double pass[10] = {100, 96.8, 80.5, 60.6, 40.5, 22.7, 16.8, 10.3, 7.4, 5.5};
    for (int i = 0; i < 10; ++i) {
        ADEM_ASSERT_REL(d.sieve_size[i], mm[i] * 1e-3, 1e-12, "AC13 sieve, DESIGN.md 6");
        ADEM_ASSERT_REL(d.passing_pct[i], pass[i], 1e-12, "AC13 passing, DESIGN.md 6");
    }
    ADEM_ASSERT_REL(d.asphalt_content_pct, 4.8, 1e-12, "study's asphalt content");
    ADEM_ASSERT_REL(d.air_voids_pct, 4.0, 1e-12, "study's design air voids");
    ADEM_ASSERT_REL(d.mastic_radius, 1e-3, 1e-12, "DESIGN.md: mastic ball 1 mm");
    ck_assert_int_eq(d.mould, ADEM_MOULD_SLAB);
    /* Mix design by hand: Pb = 0.048, agg 0.952 / 2700, binder 0.048 / 1030 per kg of mix. */
    double va = 0.952 / 2700, vb = 0.048 / 1030, fagg = 0.96 * va / (va + vb);
    double coarse = fagg * 0.595, ffine = fagg * 0.405, fbin = 0.96 * vb / (va + vb);
    double rho_m = (2700 * ffine + 1030 * fbin) / (ffine + fbin);
    box_def(&d, 0.04, 0.04, 0.03);
    d.fill_mastic = 0;
    adem_specimen *s = generate_ok(&d);
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    ADEM_ASSERT_REL(st.aggregate_fraction_target, coarse, 1e-12, "closed-form mix design");
    ADEM_ASSERT_REL(st.mastic_fraction_target, 0.96 - coarse, 1e-12, "1 - coarse - air");
    ADEM_ASSERT_REL(st.mastic_density, rho_m, 1e-12, "fines + binder, no air");
    ck_assert_msg(fabs(st.mastic_density - 2289) < 1,
                  "AC13 mastic density %g, about 2289 "
                  "kg/m^3",
                  st.mastic_density);
    adem_specimen_destroy(s);
}
END_TEST

/* ---------------------------------------------------------------- gradation */

START_TEST(test_gradation)
{
    /* Default resolution, a 60 x 60 x 50 mm box: every coarse sieve within 2 points. */
    adem_specimen_def d;
    box_def(&d, 0.06, 0.06, 0.05);
    d.fill_mastic = 0;
    adem_specimen *s = generate_ok(&d);
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    ck_assert_int_eq(st.aggregates_unplaced, 0);
    for (int i = 0; i < st.n_sieves; ++i) {
        if (st.sieve_size[i] < 2.36e-3 - 1e-12) continue;
        printf("specimen gradation 60x60x50 mm: %6.2f mm coarse passing %6.2f %% (target "
               "%6.2f), whole %6.2f %% (target %6.2f)\n",
               st.sieve_size[i] * 1e3, st.coarse_passing_pct[i], st.coarse_passing_target_pct[i],
               st.passing_pct[i], st.passing_target_pct[i]);
        ck_assert_msg(fabs(st.coarse_passing_pct[i] - st.coarse_passing_target_pct[i]) <= 2.0,
                      "sieve %g mm: coarse passing %g %%, target %g %% (within 2 points: each "
                      "class stops within half a particle of its mass)",
                      st.sieve_size[i] * 1e3, st.coarse_passing_pct[i],
                      st.coarse_passing_target_pct[i]);
        ck_assert_msg(fabs(st.passing_pct[i] - st.passing_target_pct[i]) <= 2.0,
                      "sieve %g mm: passing %g %%, target %g %%", st.sieve_size[i] * 1e3,
                      st.passing_pct[i], st.passing_target_pct[i]);
    }
    ADEM_ASSERT_REL(st.aggregate_fraction, st.aggregate_fraction_target, 0.03,
                    "coarse volume within 3 % of the mix design (one particle per class)");
    adem_specimen_destroy(s);

    /* Closer as the specimen grows: the worst sieve error, averaged over three seeds, of a
     * 40 x 40 x 30 box and of a box 4.2 times larger (the per-class error is at most half a
     * particle, so it shrinks like 1 / volume). */
    double small = 0, large = 0;
    for (uint64_t seed = 11; seed < 14; ++seed) {
        box_def(&d, 0.04, 0.04, 0.03);
        d.fill_mastic = 0;
        d.seed = seed;
        s = generate_ok(&d);
        ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
        small += max_coarse_error(&st) / 3;
        adem_specimen_destroy(s);
        box_def(&d, 0.08, 0.07, 0.038);
        d.fill_mastic = 0;
        d.seed = seed;
        s = generate_ok(&d);
        ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
        large += max_coarse_error(&st) / 3;
        adem_specimen_destroy(s);
    }
    printf("specimen gradation: mean worst coarse-sieve error %.3f points (40x40x30 mm), "
           "%.3f points (80x70x38 mm)\n",
           small, large);
    ck_assert_msg(large < small,
                  "worst sieve error %g points for the larger specimen is not "
                  "below %g for the smaller",
                  large, small);
}
END_TEST

/* ---------------------------------------------------------------- sieve size by aperture */

/* The 8 corners of an a x b x c box centred at the origin, turned by the unit quaternion q. */
static void box_corners(double a, double b, double c, const double q[4], double v[24])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                   2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                   2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
    for (int i = 0; i < 8; ++i) {
        double p[3] = {(i & 1 ? 0.5 : -0.5) * a, (i & 2 ? 0.5 : -0.5) * b,
                       (i & 4 ? 0.5 : -0.5) * c};
        for (int j = 0; j < 3; ++j)
            v[3 * i + j] = R[3 * j] * p[0] + R[3 * j + 1] * p[1] + R[3 * j + 2] * p[2];
    }
}

START_TEST(test_aperture_known_shapes)
{
    /* Sphere of diameter d: 4000 points on it (Fibonacci). Their hull lies inside the sphere
     * and contains the ball of radius R cos(alpha), alpha = 0.0405 rad the largest angular gap
     * between the points (measured on 20000 random directions), so the aperture is in
     * [d (1 - 8.2e-4), d]. */
    const int N = 4000;
    const double d = 0.012;
    double *sp = malloc(3 * N * sizeof *sp);
    for (int i = 0; i < N; ++i) {
        double z = 1.0 - (i + 0.5) * 2.0 / N, rho = sqrt(1 - z * z),
               phi = ADEM_SPC_PI * (3 - sqrt(5.0)) * i;
        sp[3 * i] = 0.5 * d * rho * cos(phi), sp[3 * i + 1] = 0.5 * d * rho * sin(phi);
        sp[3 * i + 2] = 0.5 * d * z;
    }
    double ap = 0, n[3];
    ADEM_OK_OR_FAIL(adem_specimen_aperture_compute(&ap, n, sp, (size_t)N));
    printf("aperture: sphere d = %g m: %.9g m\n", d, ap);
    ck_assert_msg(ap <= d * (1 + 1e-12) && ap >= d * (1 - 1e-3),
                  "sphere of diameter %g: aperture %.9g outside [d (1 - 1e-3), d] (the "
                  "4000-point hull lies between the sphere and its ball shrunk by 8.2e-4)",
                  d, ap);
    ADEM_ASSERT_REL(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12, "unit passage");
    free(sp);

    /* Cube and boxes: min(b, (b + c) / sqrt 2) for a >= b >= c; both regimes (c/b above and
     * below sqrt 2 - 1). Along the points' frame axes the search finds the optimum exactly;
     * turned arbitrarily, the local search stops at steps of 1e-4 rad near a V-shaped
     * minimum of slope about the diagonal: 2e-4 relative (measured worst 9e-5 over 300
     * turns). */
    static const double boxes[][3] = {{1, 1, 1},   {3, 2, 1},   {3, 2, 0.5}, {3, 2, 0.3},
                                      {5, 1, 0.9}, {2, 2, 0.2}, {1, 1, 0.5}};
    const double id[4] = {1, 0, 0, 0};
    for (size_t t = 0; t < sizeof boxes / sizeof boxes[0]; ++t) {
        double a = 4e-3 * boxes[t][0], b = 4e-3 * boxes[t][1], c = 4e-3 * boxes[t][2];
        double want = fmin(b, (b + c) / sqrt(2.0)), v[24];
        box_corners(a, b, c, id, v);
        ADEM_OK_OR_FAIL(adem_specimen_aperture_compute(&ap, NULL, v, 8));
        ADEM_ASSERT_REL(ap, want, 1e-12, "box along its axes: exact");
        for (int r = 0; r < 8; ++r) {
            double q[4] = {sin(1.3 * r + 1 + t), cos(0.7 * r + t), sin(2.1 * r),
                           cos(1.9 * r + 0.3)};
            double l = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
            for (int k = 0; k < 4; ++k)
                q[k] /= l;
            box_corners(a, b, c, q, v);
            ADEM_OK_OR_FAIL(adem_specimen_aperture_compute(&ap, NULL, v, 8));
            ck_assert_msg(ap >= want * (1 - 1e-12) && ap <= want * (1 + 2e-4),
                          "box %g x %g x %g turned (%d): aperture %.9g, expected %.9g (never "
                          "below it, at most 2e-4 above: the local search's last step)",
                          a, b, c, r, ap, want);
        }
    }

    /* Bad input names the argument and the value. */
    ADEM_ASSERT_FAILS(adem_specimen_aperture_compute(&ap, NULL, boxes[0], 0), ADEM_ERR_INVALID,
                      "n_points = 0");
    double bad[6] = {0, 0, 0, 1, NAN, 0};
    ADEM_ASSERT_FAILS(adem_specimen_aperture_compute(&ap, NULL, bad, 2), ADEM_ERR_INVALID,
                      "points[4]");
    ck_assert_msg(isnan(ap), "aperture %g after a failure, expected NaN", ap);
    ADEM_ASSERT_FAILS(adem_specimen_aperture_compute(NULL, NULL, bad, 2), ADEM_ERR_NULL, "out");
}
END_TEST

START_TEST(test_aperture_generated)
{
    /* The default generator's aggregates against a search 60 times finer: 4000 directions on
     * the half sphere, each with the exact smallest square. That grid's best is an upper
     * bound of the true aperture; the library's global + local search must come within 5e-3
     * of it (its measured worst against a 20000-direction search with 12 local searches is
     * 2.9e-3, the mean 5e-5) and be the exact square of its own direction. */
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    double work[10 * 256 + 8], uv[512], sum = 0, worst = 0;
    const int n_shapes = 24, grid = 4000;
    for (int i = 0; i < n_shapes; ++i) {
        adem_spc_agg a;
        ADEM_OK_OR_FAIL(adem_spc_shape_make(&a, &d, (uint64_t)(1000 + i)));
        double n[3];
        double ap = adem_spc_aperture(a.v, a.nv, work, n);
        double best = 1e300;
        for (int k = 0; k <= grid; ++k) {
            double m[3];
            if (k < grid) {
                double z = 1.0 - (k + 0.5) / grid, rho = sqrt(1.0 - z * z);
                double phi = ADEM_SPC_PI * (3.0 - sqrt(5.0)) * k;
                m[0] = rho * cos(phi), m[1] = rho * sin(phi), m[2] = z;
            } else
                memcpy(m, n, sizeof m); /* last: the library's own direction */
            double e1[3] = {fabs(m[0]) < 0.9 ? 1 : 0, fabs(m[0]) < 0.9 ? 0 : 1, 0}, e2[3];
            double dt = e1[0] * m[0] + e1[1] * m[1] + e1[2] * m[2], l = 0;
            for (int j = 0; j < 3; ++j)
                e1[j] -= dt * m[j], l += e1[j] * e1[j];
            for (int j = 0; j < 3; ++j)
                e1[j] /= sqrt(l);
            e2[0] = m[1] * e1[2] - m[2] * e1[1], e2[1] = m[2] * e1[0] - m[0] * e1[2];
            e2[2] = m[0] * e1[1] - m[1] * e1[0];
            for (int q = 0; q < a.nv; ++q) {
                const double *x = a.v + 3 * q;
                uv[2 * q] = e1[0] * x[0] + e1[1] * x[1] + e1[2] * x[2];
                uv[2 * q + 1] = e2[0] * x[0] + e2[1] * x[1] + e2[2] * x[2];
            }
            double f = adem_spc_square2(uv, a.nv, work);
            if (k == grid)
                ADEM_ASSERT_REL(ap, f, 1e-12, "the result is its direction's exact square");
            else
                best = fmin(best, f);
        }
        double rel = (ap - best) / best;
        sum += rel / n_shapes;
        worst = fmax(worst, rel);
        ck_assert_msg(rel <= 5e-3,
                      "aggregate %d: aperture %.9g, a 4000-direction search finds "
                      "%.9g (more than 5e-3 lower)",
                      i, ap, best);
        adem_spc_agg_free(&a);
    }
    printf("aperture: %d default aggregates against a 4000-direction search: mean %.2e, worst "
           "%.2e (negative: the library lower)\n",
           n_shapes, sum, worst);

    /* Generation: every aggregate's sieve size is the aperture of its polyhedron, recomputed
     * in the world frame, where the search's grid meets the body in another orientation and
     * may stop in another local minimum: the two agree within the search's accuracy (mean
     * below 1e-3; at most 2e-2, the worst seen 0.9 % over 4000 aggregates in 5 frames each)
     * and the size lies in one sieve class. */
    adem_specimen_def g;
    box_def(&g, 0.05, 0.05, 0.04);
    g.fill_mastic = 0;
    adem_specimen *s = generate_ok(&g);
    int64_t na = adem_specimen_aggregate_count(s);
    double mean = 0, wmax = 0;
    for (int64_t k = 0; k < na; ++k) {
        adem_aggregate_info in;
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate(s, k, &in));
        double v[3 * 256], ap;
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate_shape(s, k, v, 3 * 256, NULL, 0));
        ADEM_OK_OR_FAIL(adem_specimen_aperture_compute(&ap, NULL, v, (size_t)in.n_vertices));
        double rel = fabs(ap - in.sieve_size) / in.sieve_size;
        mean += rel / (double)na;
        wmax = fmax(wmax, rel);
        ck_assert_msg(rel <= 3e-2,
                      "aggregate %lld: sieve size %.9g m, aperture of its "
                      "polyhedron %.9g m",
                      (long long)k, in.sieve_size, ap);
        ck_assert_msg(in.sieve_size >= g.coarse_limit && in.sieve_size < g.sieve_size[0],
                      "aggregate %lld: sieve size %g m outside [%g, %g)", (long long)k,
                      in.sieve_size, g.coarse_limit, g.sieve_size[0]);
        ck_assert_msg(in.extent[1] > in.sieve_size,
                      "aggregate %lld: intermediate extent %g m not above its aperture %g m "
                      "(a rounded cross-section passes a square turned on it)",
                      (long long)k, in.extent[1], in.sieve_size);
    }
    printf("aperture: %lld aggregates of a 50x50x40 mm box: |sieve size - aperture in the "
           "world frame| mean %.2e, worst %.2e\n",
           (long long)na, mean, wmax);
    ck_assert_msg(mean <= 1e-3, "mean |sieve size - aperture| %g above 1e-3", mean);
    adem_specimen_destroy(s);
}
END_TEST

/* ---------------------------------------------------------------- volumes, voids, geometry */

static adem_specimen *g_box; /* 50 x 50 x 40 mm AC13 with mastic, shared by a TCase */

static void box_setup(void)
{
    adem_specimen_def d;
    box_def(&d, 0.05, 0.05, 0.04);
    /* An unchecked fixture runs in the parent before Check forks the tests; an OpenMP thread
     * pool made there would hang libgomp in the children, so the parent stays serial. */
    d.threads = 1;
    adem_specimen_generate(&g_box, &d);
}

static void box_teardown(void)
{
    adem_specimen_destroy(g_box);
    g_box = NULL;
}

START_TEST(test_air_voids_and_fractions)
{
    ck_assert_ptr_nonnull(g_box);
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(g_box, &st));
    printf("specimen 50x50x40 mm: air voids %.4f %% (target %.2f), aggregate %.4f (target "
           "%.4f), pebbles %.4f, mastic %.4f, mastic fill ratio %.3f, %lld mastic balls, "
           "%lld bonds (%lld mastic-mastic, %lld mastic-aggregate)\n",
           st.air_voids_pct, st.air_voids_target_pct, st.aggregate_fraction,
           st.aggregate_fraction_target, st.pebble_fraction, st.mastic_fraction,
           st.mastic_fill_ratio, (long long)st.mastic_balls, (long long)st.bonds,
           (long long)st.bonds_mastic_mastic, (long long)st.bonds_mastic_aggregate);
    printf("specimen 50x50x40 mm: true air voids %.3f %% (+- %.3f, unreached %.3f), mastic "
           "%.4f, ball density %.1f kg/m^3 (%.3f x the mastic's), polyhedra %.4f mm deep at most, "
           "coarse passing at 9.5 mm %.2f %% (target %.2f, sampling SE %.2f)\n",
           st.air_voids_true_pct, st.air_voids_true_se_pct, st.air_voids_unreached_pct,
           st.mastic_true_fraction, st.mastic_ball_density,
           st.mastic_ball_density / st.mastic_density, st.max_polyhedron_penetration * 1e3,
           st.coarse_passing_pct[2], st.coarse_passing_target_pct[2], st.coarse_passing_se_pct[2]);
    /* True air voids at the target: the deletion stops within one cell (~6e-9 m^3, 0.006 % of
     * the box) of it on its own sample (8 points a site, standard error ~0.05 points), and the
     * stats measure them on an independent one (~0.02 points): 0.25 points is 4.5 combined
     * standard errors. The floor, what no site reaches, must be below the target. */
    ck_assert_msg(fabs(st.air_voids_true_pct - 4.0) <= 0.25,
                  "true air voids %g %% (+- %g), target 4 %% within 0.25 points",
                  st.air_voids_true_pct, st.air_voids_true_se_pct);
    ck_assert_msg(st.air_voids_unreached_pct < 4.0, "unreached %g %%", st.air_voids_unreached_pct);
    ck_assert_msg(st.air_voids_true_se_pct > 0 && st.air_voids_true_se_pct < 0.05, "SE %g",
                  st.air_voids_true_se_pct);
    /* aggregates + mastic + voids = 1 (the sample's aggregate volume against the polyhedra's:
     * within 3 of its standard errors, ~0.0015) */
    ck_assert_msg(fabs(st.aggregate_fraction + st.mastic_true_fraction +
                       st.air_voids_true_pct / 100 - 1) < 0.0015,
                  "aggregates %g + true mastic %g + true voids %g %% != 1", st.aggregate_fraction,
                  st.mastic_true_fraction, st.air_voids_true_pct);
    /* The balls weigh what the mastic they account for does, and nothing more. */
    ADEM_ASSERT_REL(st.mastic_ball_density * st.mastic_solid_fraction,
                    st.mastic_density * st.mastic_true_fraction, 1e-9,
                    "ball mass = mastic density x the true mastic volume");
    /* No polyhedron corner deeper than placement's 0.05 mm in another (1e-12 m rounding). */
    ck_assert_msg(st.max_polyhedron_penetration <= 5e-5 + 1e-12, "penetration %g m",
                  st.max_polyhedron_penetration);
    /* Each site is an equal share of the volume the polyhedra leave: the parts add up. */
    double sum = st.aggregate_fraction + st.mastic_fraction + st.air_voids_pct / 100;
    ck_assert_msg(fabs(sum - 1.0) < 1e-9,
                  "aggregate + mastic + voids = %.15g, expected 1 (by "
                  "construction, rounding only)",
                  sum);
    ck_assert_int_eq(st.mastic_balls + st.mastic_deleted, st.mastic_sites);
    ck_assert_int_gt(st.bonds_mastic_mastic, 0);
    ck_assert_int_gt(st.bonds_mastic_aggregate, 0);
    ck_assert_int_eq(st.bonds, st.bonds_mastic_mastic + st.bonds_mastic_aggregate);
    ck_assert_msg(st.mastic_fill_ratio > 0.1 && st.mastic_fill_ratio <= 1.5, "mastic fill ratio %g",
                  st.mastic_fill_ratio);
}
END_TEST

/* A complete FCC lattice of balls in a box, no aggregates: an interior site's Voronoi cell is
 * the rhombic dodecahedron of volume 4 sqrt(2) r^3, all within sqrt(2) r of it, so deleting k
 * interior sites adds exactly k 4 sqrt(2) r^3 of true air voids (the points of the sample in
 * those cells: binomial, the test allows 4 standard errors); with none deleted the voids are
 * the pockets at the walls no site reaches (the lattice's first layer is r from them). */
START_TEST(test_true_voids_lattice)
{
    const double r = 1e-3, a = sqrt(2.0) * r, L = 16 * a + 2 * r;
    adem_specimen *s = adem_spc_alloc();
    adem_specimen_def_init(&s->def);
    s->def.threads = 1;
    for (int k = 0; k < 3; ++k)
        s->lo[k] = 0, s->hi[k] = L;
    int64_t n = 0;
    s->mastic_pos = malloc(17 * 17 * 17 * 3 * sizeof(double));
    s->void_pos = malloc(17 * 17 * 17 * 3 * sizeof(double));
    int64_t nv = 0;
    for (int k = 0; k <= 16; ++k)
        for (int j = 0; j <= 16; ++j)
            for (int i = 0; i <= 16; ++i) {
                if ((i + j + k) & 1) continue;
                double x[3] = {r + i * a, r + j * a, r + k * a};
                /* delete the sites of a central 6 x 6 x 6 block whose index sum is 0 mod 4 */
                int inner = i >= 5 && i <= 10 && j >= 5 && j <= 10 && k >= 5 && k <= 10;
                double *dst = inner && (i + j + k) % 4 == 0 ? s->void_pos + 3 * nv++
                                                            : s->mastic_pos + 3 * n++;
                memcpy(dst, x, sizeof x);
            }
    s->n_mastic = n, s->n_void_sites = s->mastic_deleted = nv, s->mastic_sites = n + nv;
    adem_spc_voids with, none;
    ADEM_OK_OR_FAIL(adem_spc_true_voids(s, 1000000, &with));
    /* the same sites, none deleted */
    memcpy(s->mastic_pos + 3 * n, s->void_pos, (size_t)nv * 3 * sizeof(double));
    s->n_mastic = n + nv, s->n_void_sites = s->mastic_deleted = 0;
    ADEM_OK_OR_FAIL(adem_spc_true_voids(s, 1000000, &none));
    const double V = L * L * L, cell = 4.0 * sqrt(2.0) * r * r * r;
    const double want = (double)nv * cell / V, got = with.void_frac - none.void_frac;
    const double se = sqrt(want / (double)with.samples);
    printf("true voids of an FCC lattice (%lld sites, %lld interior deleted): %.5f %% more, "
           "expected %.5f %% (+- %.5f); unreached with none deleted %.4f %%\n",
           (long long)(n + nv), (long long)nv, 100 * got, 100 * want, 100 * se,
           100 * none.unreached_frac);
    ck_assert_msg(fabs(got - want) <= 4 * se, "deleted cells %g of the volume, expected %g +- %g",
                  got, want, se);
    ADEM_ASSERT_REL(none.void_frac, none.unreached_frac, 1e-12, "nothing deleted: all unreached");
    ADEM_ASSERT_REL(with.unreached_frac, none.unreached_frac, 1e-12,
                    "deletions change which cells are void, not what the sites reach");
    ADEM_ASSERT_REL(none.mastic_frac + none.void_frac, 1.0, 1e-12, "no aggregates");
    adem_specimen_destroy(s);
}
END_TEST

START_TEST(test_no_overlap_inside_mould)
{
    ck_assert_ptr_nonnull(g_box);
    double ov = brute_overlap(g_box);
    /* Placement accepts only zero overlap; 1e-12 m allows rounding of the pose. */
    ck_assert_msg(ov <= 1e-12, "pebbles of different aggregates overlap by %g m", ov);
    double ex = mould_excess(g_box, 0);
    ck_assert_msg(ex <= 1e-12, "a sphere leaves the mould by %g m", ex);
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(g_box, &st));
    ck_assert_msg(st.max_aggregate_overlap <= 1e-12, "stats overlap %g", st.max_aggregate_overlap);
    ck_assert_msg(st.max_mould_excess <= 1e-12, "stats excess %g", st.max_mould_excess);
    /* Bonds: every pair within r1 + r2 + bond gap (0.25 r), indices consistent. */
    size_t nb = 0, nm = 0, np = 0;
    adem_specimen_get_bonds(g_box, NULL, NULL, NULL, 0, &nb);
    adem_specimen_get_mastic(g_box, NULL, 0, &nm);
    adem_specimen_get_pebbles(g_box, NULL, NULL, NULL, 0, &np);
    int64_t na = adem_specimen_aggregate_count(g_box);
    int64_t *bb = malloc(2 * nb * sizeof *bb), *off = malloc((size_t)(na + 1) * sizeof *off);
    int32_t *bp = malloc(2 * nb * sizeof *bp), *bt = malloc(nb * sizeof *bt);
    double *mp = malloc(3 * nm * sizeof *mp), *pp = malloc(3 * np * sizeof *pp),
           *pr = malloc(np * sizeof *pr);
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(g_box, bb, bp, bt, nb, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_mastic(g_box, mp, nm, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_pebbles(g_box, pp, pr, NULL, np, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_pebble_offsets(g_box, off, (size_t)na + 1));
    double r = adem_specimen_mastic_radius(g_box), worst = -1;
    for (size_t b = 0; b < nb; ++b) {
        ck_assert(bb[2 * b] < bb[2 * b + 1]);
        ck_assert(bb[2 * b + 1] >= na && bb[2 * b + 1] < na + (int64_t)nm);
        const double *x1 = mp + 3 * (bb[2 * b + 1] - na), *x0;
        double r0;
        if (bt[b] == ADEM_BOND_MASTIC_AGGREGATE) {
            ck_assert(bb[2 * b] < na && bp[2 * b] >= 0 && bp[2 * b + 1] == -1);
            int64_t p = off[bb[2 * b]] + bp[2 * b];
            ck_assert(p < off[bb[2 * b] + 1]);
            x0 = pp + 3 * p, r0 = pr[p];
        } else {
            ck_assert_int_eq(bt[b], ADEM_BOND_MASTIC_MASTIC);
            ck_assert(bb[2 * b] >= na && bp[2 * b] == -1 && bp[2 * b + 1] == -1);
            x0 = mp + 3 * (bb[2 * b] - na), r0 = r;
        }
        double d = sqrt((x0[0] - x1[0]) * (x0[0] - x1[0]) + (x0[1] - x1[1]) * (x0[1] - x1[1]) +
                        (x0[2] - x1[2]) * (x0[2] - x1[2]));
        worst = fmax(worst, d - r0 - r);
        if (b > 0) /* sorted by (side 0, its pebble, side 1) */
            ck_assert(bb[2 * b - 2] < bb[2 * b] ||
                      (bb[2 * b - 2] == bb[2 * b] &&
                       (bp[2 * b - 2] < bp[2 * b] ||
                        (bp[2 * b - 2] == bp[2 * b] && bb[2 * b - 1] < bb[2 * b + 1]))));
    }
    ck_assert_msg(worst <= 0.25 * r * (1 + 1e-12), "a bond spans a gap of %g m > 0.25 r", worst);
    /* Mastic balls overlap pebbles by at most the gap rule's 0.5 r. */
    double mo = 0;
    for (size_t i = 0; i < nm; ++i)
        for (size_t p = 0; p < np; ++p) {
            const double *x = mp + 3 * i, *y = pp + 3 * p;
            double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
            double lim = r + pr[p];
            if (dx * dx + dy * dy + dz * dz >= lim * lim) continue;
            mo = fmax(mo, lim - sqrt(dx * dx + dy * dy + dz * dz));
        }
    adem_specimen_def def;
    adem_specimen_get_def(g_box, &def);
    ck_assert_msg(mo <= def.mastic_overlap_ratio * r * (1 + 1e-9),
                  "a mastic ball overlaps a pebble by %g m, more than the gap rule's %g r", mo,
                  def.mastic_overlap_ratio);
    free(bb);
    free(off);
    free(bp);
    free(bt);
    free(mp);
    free(pp);
    free(pr);
}
END_TEST

/* Fraction of Monte-Carlo points of aggregate a's box inside its polyhedron, and inside the
 * union of its pebbles (an estimate independent of the library's grids). */
static void mc_volumes(const adem_specimen *s, int64_t a, int n, double *v_poly, double *v_union,
                       double *v_sym, int *pebbles_inside, double *v_box)
{
    adem_aggregate_info in;
    ADEM_OK_OR_FAIL(adem_specimen_get_aggregate(s, a, &in));
    double v[3 * 256], planes[4 * 512];
    int32_t f[3 * 512];
    ADEM_OK_OR_FAIL(
        adem_specimen_get_aggregate_shape(s, a, v, sizeof v / sizeof *v, f, sizeof f / sizeof *f));
    size_t np = 0;
    adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np);
    double *pp = malloc(3 * np * sizeof *pp), *pr = malloc(np * sizeof *pr);
    adem_specimen_get_pebbles(s, pp, pr, NULL, np, NULL);
    const double *P = pp + 3 * in.first_pebble, *R = pr + in.first_pebble;
    for (int k = 0; k < in.n_faces; ++k) {
        const double *A = v + 3 * f[3 * k], *B = v + 3 * f[3 * k + 1], *C = v + 3 * f[3 * k + 2];
        double e1[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]},
               e2[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
        double nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                        e1[0] * e2[1] - e1[1] * e2[0]};
        double l = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        for (int j = 0; j < 3; ++j)
            planes[4 * k + j] = nn[j] / l;
        planes[4 * k + 3] = (nn[0] * A[0] + nn[1] * A[1] + nn[2] * A[2]) / l;
    }
    *pebbles_inside = 1;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int i = 0; i < in.n_vertices; ++i)
        for (int j = 0; j < 3; ++j)
            lo[j] = fmin(lo[j], v[3 * i + j]), hi[j] = fmax(hi[j], v[3 * i + j]);
    for (int p = 0; p < in.n_pebbles; ++p) {
        for (int j = 0; j < 3; ++j)
            lo[j] = fmin(lo[j], P[3 * p + j] - R[p]), hi[j] = fmax(hi[j], P[3 * p + j] + R[p]);
        for (int k = 0; k < in.n_faces; ++k) {
            double dist =
                planes[4 * k + 3] - (planes[4 * k] * P[3 * p] + planes[4 * k + 1] * P[3 * p + 1] +
                                     planes[4 * k + 2] * P[3 * p + 2]);
            if (dist < R[p] - 1e-12 * R[p]) *pebbles_inside = 0;
        }
    }
    uint64_t x = 0x9e3779b97f4a7c15ull ^ (uint64_t)a;
    int n_in = 0, n_u = 0, n_x = 0;
    for (int i = 0; i < n; ++i) {
        double q[3];
        for (int j = 0; j < 3; ++j) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            q[j] = lo[j] + (hi[j] - lo[j]) * ((double)(x >> 11) * 0x1.0p-53);
        }
        int in_p = 1, in_u = 0;
        for (int k = 0; k < in.n_faces && in_p; ++k)
            in_p = planes[4 * k] * q[0] + planes[4 * k + 1] * q[1] + planes[4 * k + 2] * q[2] <
                   planes[4 * k + 3];
        for (int p = 0; p < in.n_pebbles && !in_u; ++p) {
            double dx = q[0] - P[3 * p], dy = q[1] - P[3 * p + 1], dz = q[2] - P[3 * p + 2];
            in_u = dx * dx + dy * dy + dz * dz <= R[p] * R[p];
        }
        n_in += in_p;
        n_u += in_u;
        n_x += in_p != in_u;
    }
    double box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    *v_box = box;
    *v_poly = box * n_in / n;
    *v_union = box * n_u / n;
    *v_sym = box * n_x / n;
    free(pp);
    free(pr);
}

START_TEST(test_pebble_volume_error)
{
    /* Both fits. The reported per-aggregate error must agree with an independent Monte-Carlo
     * estimate (40000 points in the box: sigma about 0.004): the library samples one point
     * per cell of its cover grid, about 400 points inside the smallest aggregates, a standard
     * error of about 0.022 there, so a single aggregate within 0.07 (3 sigma) and the mean of
     * the sample (12 aggregates) within 0.02 (3 sigma of the mean: no bias); the reported
     * mean and max must be those of the aggregates. */
    for (int fit = 0; fit < 2; ++fit) {
        adem_specimen_def d;
        box_def(&d, 0.04, 0.04, 0.03);
        d.fill_mastic = 0;
        d.pebble_fit = fit ? ADEM_PEBBLE_VOLUME_MATCHED : ADEM_PEBBLE_INSCRIBED;
        adem_specimen *s = generate_ok(&d);
        adem_specimen_stats st;
        ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
        int64_t na = adem_specimen_aggregate_count(s);
        double mean = 0, mx = -1e300, worst_dev = 0, mc_mean = 0, dev_mean = 0;
        int nsample = 0;
        for (int64_t a = 0; a < na; ++a) {
            adem_aggregate_info in;
            ADEM_OK_OR_FAIL(adem_specimen_get_aggregate(s, a, &in));
            mean += in.volume_error / (double)na;
            mx = fmax(mx, in.volume_error);
            if (a % (na / 12 + 1) != 0) continue;
            double vp, vu, vx, vb;
            int inside;
            mc_volumes(s, a, 40000, &vp, &vu, &vx, &inside, &vb);
            double err_mc = 1.0 - vu / in.volume;
            worst_dev = fmax(worst_dev, fabs(err_mc - in.volume_error));
            mc_mean += err_mc;
            dev_mean += err_mc - in.volume_error;
            ++nsample;
            /* the MC volume's relative error: sqrt((1 - p) / (p n)), p the polyhedron's share
             * of its box (0.5 % for a box half filled, 1.5 % for a slender stone turned in it) */
            double pb = in.volume / vb, sig = sqrt((1 - pb) / (pb * 40000));
            ADEM_ASSERT_REL(vp, in.volume, 4 * sig, "MC volume of the polyhedron (4 sigma)");
            if (!fit) {
                ck_assert_msg(inside,
                              "aggregate %lld: a pebble pokes out of its polyhedron "
                              "(INSCRIBED)",
                              (long long)a);
                ck_assert_msg(in.volume_error >= 0, "inscribed volume error %g < 0",
                              in.volume_error);
            }
        }
        printf("specimen pebbles (%s): volume error mean %.4f max %.4f (Monte-Carlo mean of "
               "%d sampled %.4f, worst deviation %.4f); shape error mean %.4f max %.4f; "
               "%.1f pebbles per aggregate (%d..%d)\n",
               fit ? "volume-matched" : "inscribed", st.volume_error_mean, st.volume_error_max,
               nsample, mc_mean / nsample, worst_dev, st.shape_error_mean, st.shape_error_max,
               st.pebbles_per_aggregate_mean, st.pebbles_per_aggregate_min,
               st.pebbles_per_aggregate_max);
        ck_assert_msg(worst_dev <= 0.07,
                      "reported volume error off the Monte-Carlo estimate "
                      "by %g",
                      worst_dev);
        ck_assert_msg(fabs(dev_mean / nsample) <= 0.02,
                      "reported volume errors biased by %g "
                      "against Monte Carlo",
                      dev_mean / nsample);
        ADEM_ASSERT_REL(st.volume_error_mean, mean, 1e-9, "stats mean of the aggregates");
        ADEM_ASSERT_REL(st.volume_error_max, mx, 1e-12, "stats max of the aggregates");
        if (fit) {
            ck_assert_msg(fabs(st.volume_error_mean) <= 0.01,
                          "volume-matched mean error %g "
                          "(the fit matches on the grid, within its resolution)",
                          st.volume_error_mean);
            ADEM_ASSERT_REL(st.pebble_fraction, st.aggregate_fraction, 0.02,
                            "volume-matched clumps have the aggregates' volume");
        } else {
            ck_assert_msg(st.volume_error_max < 0.6, "inscribed max error %g", st.volume_error_max);
            ADEM_ASSERT_REL(st.aggregate_clump_density * st.pebble_fraction,
                            2700 * st.aggregate_fraction, 1e-9,
                            "the clump density restores the aggregates' mass");
        }
        ck_assert_msg(st.elongation_mean > 0.55 && st.elongation_mean < 0.9 &&
                          st.flatness_mean > 0.55 && st.flatness_mean < 0.9,
                      "shape indices I/L %g, S/I %g near the def's 0.72, 0.70", st.elongation_mean,
                      st.flatness_mean);
        ck_assert_msg(st.angularity_mean > 1.0 && st.angularity_mean < 1.4,
                      "angularity %g: a polyhedron has more area than its ellipsoid",
                      st.angularity_mean);
        adem_specimen_destroy(s);
    }
}
END_TEST

/* ---------------------------------------------------------------- reproducibility */

START_TEST(test_determinism)
{
    adem_specimen_def d;
    box_def(&d, 0.04, 0.04, 0.03);
    d.threads = 1;
    adem_specimen *a = generate_ok(&d);
    d.threads = 2;
    adem_specimen *b = generate_ok(&d);
    d.seed = 2;
    adem_specimen *c = generate_ok(&d);
    uint64_t ha = specimen_hash(a), hb = specimen_hash(b), hc = specimen_hash(c);
    ck_assert_msg(ha == hb, "same seed, 1 and 2 threads: hashes %016llx and %016llx differ",
                  (unsigned long long)ha, (unsigned long long)hb);
    ck_assert_msg(ha != hc, "seeds 1 and 2 give the same hash %016llx", (unsigned long long)ha);
    adem_specimen_destroy(a);
    adem_specimen_destroy(b);
    adem_specimen_destroy(c);
}
END_TEST

/* ---------------------------------------------------------------- moulds */

START_TEST(test_moulds)
{
    adem_specimen_def d;
    adem_specimen_stats st;
    /* Cylinder, scaled down (60 mm x 40 mm): nothing outside the circle. */
    adem_specimen_def_init(&d);
    d.mould = ADEM_MOULD_CYLINDER;
    d.mould_size[0] = 0.06, d.mould_size[2] = 0.04;
    adem_specimen *s = generate_ok(&d);
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    double ex = mould_excess(s, 1);
    ck_assert_msg(ex <= 1e-12, "cylinder: a sphere leaves the mould by %g m", ex);
    ADEM_ASSERT_REL(st.mould_volume, 0.25 * 3.14159265358979 * 0.06 * 0.06 * 0.04, 1e-12,
                    "cylinder volume");
    /* as the box (test_air_voids_and_fractions), smaller: at the target, or every site kept
     * where more than it is unreached (a small mould: the pockets at its wall) */
    ck_assert_msg(fabs(st.air_voids_true_pct - fmax(4.0, st.air_voids_unreached_pct)) <= 0.3,
                  "cylinder true air voids %g (unreached %g)", st.air_voids_true_pct,
                  st.air_voids_unreached_pct);
    ck_assert_msg(st.max_aggregate_overlap <= 1e-12, "cylinder overlap %g",
                  st.max_aggregate_overlap);
    double lo[3], hi[3];
    ADEM_OK_OR_FAIL(adem_specimen_bounds(s, lo, hi));
    ADEM_ASSERT_REL(hi[0], 0.06, 1e-12, "cylinder bounding box [0, D]");
    printf("specimen cylinder 60x40 mm: %lld aggregates, aggregate fraction %.4f (target %.4f), "
           "air voids %.3f %%\n",
           (long long)st.aggregates, st.aggregate_fraction, st.aggregate_fraction_target,
           st.air_voids_pct);
    adem_specimen_destroy(s);

    /* Standard beam 250 x 30 x 35 mm, aggregates only. */
    adem_specimen_def_init(&d);
    d.mould = ADEM_MOULD_BEAM;
    d.fill_mastic = 0;
    s = generate_ok(&d);
    ADEM_OK_OR_FAIL(adem_specimen_bounds(s, lo, hi));
    ADEM_ASSERT_REL(hi[0], 0.25, 1e-12, "beam x");
    ADEM_ASSERT_REL(hi[1], 0.03, 1e-12, "beam y");
    ADEM_ASSERT_REL(hi[2], 0.035, 1e-12, "beam z");
    ex = mould_excess(s, 0);
    ck_assert_msg(ex <= 1e-12, "beam: a sphere leaves the mould by %g m", ex);
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    printf("specimen beam: %lld aggregates (%lld unplaced), aggregate fraction %.4f (target "
           "%.4f)\n",
           (long long)st.aggregates, (long long)st.aggregates_unplaced, st.aggregate_fraction,
           st.aggregate_fraction_target);
    adem_specimen_destroy(s);

    /* The default slab's mould comes from def_init (the full slab is generated by the
     * benchmark): a custom box with the slab's thickness and a HCP lattice. */
    box_def(&d, 0.06, 0.05, 0.05);
    d.lattice = ADEM_LATTICE_HCP;
    s = generate_ok(&d);
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    ck_assert_msg(fabs(st.air_voids_true_pct - fmax(4.0, st.air_voids_unreached_pct)) <= 0.3,
                  "HCP true air voids %g (unreached %g)", st.air_voids_true_pct,
                  st.air_voids_unreached_pct); /* as the cylinder */
    ck_assert_int_gt(st.bonds_mastic_mastic, 0);
    ex = mould_excess(s, 0);
    ck_assert_msg(ex <= 1e-12, "HCP: a sphere leaves the mould by %g m", ex);
    adem_specimen_destroy(s);
}
END_TEST

/* ---------------------------------------------------------------- sections */

START_TEST(test_section)
{
    ck_assert_ptr_nonnull(g_box);
    const double point[3] = {0.025, 0.025, 0.02}, ny[3] = {0, -2, 0};
    adem_specimen *sec = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_section(&sec, g_box, point, ny, 0));
    adem_section_info si;
    ADEM_OK_OR_FAIL(adem_specimen_section_info(sec, &si));
    ck_assert_int_eq(si.is_section, 1);
    ck_assert_int_eq(si.cut_axis, 1);
    double r = adem_specimen_mastic_radius(g_box);
    ADEM_ASSERT_REL(si.thickness, 2 * r, 1e-12, "thickness 0 = one mastic ball diameter");
    ADEM_ASSERT_REL(fabs(si.normal[1]), 1.0, 1e-15, "normal normalised");
    double lo[3], hi[3];
    ADEM_OK_OR_FAIL(adem_specimen_bounds(sec, lo, hi));
    ADEM_ASSERT_REL(hi[1] - lo[1], 2 * r, 1e-9, "section box along the cut axis");
    /* Mastic centres inside the slab; every kept pebble intersects it. */
    size_t nm = 0, np = 0;
    adem_specimen_get_mastic(sec, NULL, 0, &nm);
    adem_specimen_get_pebbles(sec, NULL, NULL, NULL, 0, &np);
    ck_assert_int_gt(nm, 0);
    ck_assert_int_gt(np, 0);
    double *mp = malloc(3 * nm * sizeof *mp), *pp = malloc(3 * np * sizeof *pp),
           *pr = malloc(np * sizeof *pr);
    adem_specimen_get_mastic(sec, mp, nm, NULL);
    adem_specimen_get_pebbles(sec, pp, pr, NULL, np, NULL);
    for (size_t i = 0; i < nm; ++i)
        ck_assert(fabs(mp[3 * i + 1] - 0.025) <= r * (1 + 1e-12));
    double prot = 0;
    for (size_t i = 0; i < np; ++i) {
        double dist = fabs(pp[3 * i + 1] - 0.025);
        ck_assert(dist < r + pr[i]);
        prot = fmax(prot, dist + pr[i] - r);
    }
    ADEM_ASSERT_REL(si.max_protrusion, prot, 1e-12, "reported protrusion");
    /* Bonds refer to kept spheres (sizes checked by the accessor) and keep their types. */
    size_t nb = 0;
    adem_specimen_get_bonds(sec, NULL, NULL, NULL, 0, &nb);
    int64_t *bb = malloc((2 * nb + 1) * sizeof *bb);
    adem_specimen_get_bonds(sec, bb, NULL, NULL, nb, NULL);
    int64_t nbody = adem_specimen_aggregate_count(sec) + (int64_t)nm;
    for (size_t b = 0; b < 2 * nb; ++b)
        ck_assert(bb[b] >= 0 && bb[b] < nbody);
    ck_assert_int_lt(adem_specimen_aggregate_count(sec), adem_specimen_aggregate_count(g_box));
    adem_specimen_stats st, st0;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(sec, &st));
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(g_box, &st0));
    ADEM_ASSERT_REL(st.mould_volume, 0.05 * 0.04 * 2 * r, 1e-9, "slab volume inside the box");
    printf("specimen section (y, %g mm): %lld aggregates, %zu pebbles, %zu mastic balls, %zu "
           "bonds, aggregate fraction %.3f (3-D %.3f), protrusion %.2f mm\n",
           si.thickness * 1e3, (long long)st.aggregates, np, nm, nb, st.aggregate_fraction,
           st0.aggregate_fraction, si.max_protrusion * 1e3);
    /* A 2 mm slice samples the skeleton: its aggregate area fraction within 0.15 of 3-D. */
    ck_assert_msg(fabs(st.aggregate_fraction - st0.aggregate_fraction) < 0.15,
                  "section aggregate fraction %g vs %g", st.aggregate_fraction,
                  st0.aggregate_fraction);
    adem_specimen *sec2 = NULL;
    ADEM_ASSERT_FAILS(adem_specimen_section(&sec2, sec, point, ny, 0), ADEM_ERR_STATE,
                      "already a section");
    ck_assert_ptr_null(sec2);
    adem_specimen_destroy(sec);
    /* Oblique cut: no axis. */
    const double nob[3] = {1, 1, 0};
    ADEM_OK_OR_FAIL(adem_specimen_section(&sec, g_box, point, nob, 0.004));
    ADEM_OK_OR_FAIL(adem_specimen_section_info(sec, &si));
    ck_assert_int_eq(si.cut_axis, -1);
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(sec, &st));
    ck_assert(st.mould_volume > 0 && st.aggregate_fraction > 0 && st.aggregate_fraction < 1);
    adem_specimen_destroy(sec);
    free(mp);
    free(pp);
    free(pr);
    free(bb);
}
END_TEST

/* A slice with flat-cut stones (adem_specimen_slice_create), y in [20, 30] mm of the 50 x 50 x
 * 40 mm box: every sphere inside the faces, the pieces' volumes those of the polyhedra clipped
 * to the slice (against the section's stats, another code path), mastic filled to the target
 * air voids by the true measure, one bonded network, and a saved slice loads with its box. */
START_TEST(test_slice)
{
    ck_assert_ptr_nonnull(g_box);
    adem_slice_def d;
    adem_slice_def_init(&d);
    ck_assert_int_eq(d.normal_axis, 1);
    d.thickness = 0.01;
    adem_specimen *sl = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_slice_create(&sl, g_box, &d));
    adem_slice_stats ss;
    ADEM_OK_OR_FAIL(adem_specimen_slice_stats_get(&ss, sl));
    const double y0 = 0.02, y1 = 0.03, r = adem_specimen_mastic_radius(sl);
    ADEM_ASSERT_REL(ss.position, 0.025, 1e-12, "the box's middle");
    double lo[3], hi[3];
    ADEM_OK_OR_FAIL(adem_specimen_bounds(sl, lo, hi));
    ADEM_ASSERT_REL(lo[1], y0, 1e-12, "slice box lo");
    ADEM_ASSERT_REL(hi[1], y1, 1e-12, "slice box hi");
    adem_section_info si;
    ADEM_OK_OR_FAIL(adem_specimen_section_info(sl, &si));
    ck_assert_int_eq(si.is_section, 0);
    /* every sphere inside the faces (the walls' planes), to round-off */
    size_t nm = 0, np = 0;
    adem_specimen_get_mastic(sl, NULL, 0, &nm);
    adem_specimen_get_pebbles(sl, NULL, NULL, NULL, 0, &np);
    ck_assert_int_gt(nm, 100);
    ck_assert_int_gt(np, 10);
    double *mp = malloc(3 * nm * sizeof *mp), *pp = malloc(3 * np * sizeof *pp),
           *pr = malloc(np * sizeof *pr);
    adem_specimen_get_mastic(sl, mp, nm, NULL);
    adem_specimen_get_pebbles(sl, pp, pr, NULL, np, NULL);
    for (size_t i = 0; i < nm; ++i)
        ck_assert_msg(mp[3 * i + 1] - r >= y0 - 1e-12 && mp[3 * i + 1] + r <= y1 + 1e-12,
                      "mastic ball %zu at y = %g", i, mp[3 * i + 1]);
    for (size_t i = 0; i < np; ++i)
        ck_assert_msg(pr[i] > 0 && pp[3 * i + 1] - pr[i] >= y0 - 1e-12 &&
                          pp[3 * i + 1] + pr[i] <= y1 + 1e-12,
                      "pebble %zu at y = %g, r %g", i, pp[3 * i + 1], pr[i]);
    /* every polyhedron vertex inside; at least one stone cut flat (vertices on a face) */
    int64_t na = adem_specimen_aggregate_count(sl), on_face = 0;
    ck_assert_int_eq(na, ss.aggregates_whole + ss.aggregates_cut);
    ck_assert_int_gt(ss.aggregates_cut, 0);
    for (int64_t a = 0; a < na; ++a) {
        adem_aggregate_info ai;
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate(sl, a, &ai));
        double v[3 * 512];
        int32_t f[3 * 1024];
        ck_assert(ai.n_vertices <= 512 && ai.n_faces <= 1024);
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate_shape(sl, a, v, 512, f, 1024));
        int flat = 0;
        for (int k = 0; k < ai.n_vertices; ++k) {
            ck_assert(v[3 * k + 1] >= y0 - 1e-12 && v[3 * k + 1] <= y1 + 1e-12);
            flat += fabs(v[3 * k + 1] - y0) <= 1e-12 || fabs(v[3 * k + 1] - y1) <= 1e-12;
        }
        on_face += flat >= 3;
    }
    ck_assert_int_ge(on_face, ss.aggregates_cut);
    /* volumes: the source's polyhedra clipped to the slab, as the section's stats clip them */
    adem_specimen *sec = NULL;
    const double point[3] = {0.025, 0.025, 0.02}, ny[3] = {0, 1, 0};
    ADEM_OK_OR_FAIL(adem_specimen_section(&sec, g_box, point, ny, 0.01));
    adem_specimen_stats st_sec, st, st0;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(sec, &st_sec));
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(g_box, &st0));
    /* (1e-4: the section counts a polyhedron only where one of its pebbles meets the slab,
     * the slice every one that does; the corners they differ by hold 2.5e-5 of the volume) */
    ADEM_ASSERT_REL(ss.aggregate_fraction_cut, st_sec.aggregate_fraction, 1e-4,
                    "clipped polyhedra vs the section's stats");
    ADEM_ASSERT_REL(ss.aggregate_fraction + ss.chip_fraction, ss.aggregate_fraction_cut, 1e-9,
                    "kept pieces + chips = the clipped polyhedra");
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(sl, &st));
    ADEM_ASSERT_REL(st.mould_volume, 0.05 * 0.01 * 0.04, 1e-12, "the slice's box");
    ADEM_ASSERT_REL(st.aggregate_fraction, ss.aggregate_fraction, 1e-9, "stats = slice stats");
    printf("specimen slice (y, 10 mm): %lld aggregates (%lld whole, %lld cut, %lld chips "
           "dropped: %.4f of the volume), %zu pebbles (largest trim %.3f mm), %zu mastic balls, "
           "aggregate fraction %.4f (3-D %.4f), true air voids %.2f %% (unreached %.2f), ball "
           "density %.3f x the mastic's, pebble overlap between stones %.3g mm (source %.3g; "
           "largest shrink %.3f mm)\n",
           (long long)na, (long long)ss.aggregates_whole, (long long)ss.aggregates_cut,
           (long long)ss.chips_dropped, ss.chip_fraction, np, 1e3 * ss.max_trim, nm,
           st.aggregate_fraction, st_sec.aggregate_fraction, st.air_voids_true_pct,
           st.air_voids_unreached_pct, st.mastic_ball_density / st.mastic_density,
           1e3 * st.max_aggregate_overlap, 1e3 * st0.max_aggregate_overlap,
           1e3 * ss.max_separation);
    ck_assert_msg(st.max_mould_excess <= 1e-12, "a sphere leaves the slice's box by %g m",
                  st.max_mould_excess);
    /* the stones do not overlap, as in the source (placement: 0) */
    ck_assert_msg(st.max_aggregate_overlap <= 1e-12, "pebbles of two stones overlap by %g m",
                  st.max_aggregate_overlap);
    /* air voids: the fill's target by the true measure, as for a mould (test_air_voids) */
    ck_assert_msg(fabs(st.air_voids_true_pct - fmax(4.0, st.air_voids_unreached_pct)) <= 0.3,
                  "slice true air voids %g (unreached %g)", st.air_voids_true_pct,
                  st.air_voids_unreached_pct);
    adem_specimen_connectivity cn;
    ADEM_OK_OR_FAIL(adem_specimen_connectivity_get(&cn, sl));
    ck_assert_msg(cn.joint_cluster_fraction >= 0.99, "bonded network %g",
                  cn.joint_cluster_fraction);
    /* saved and loaded: a specimen in the slice's box */
    char path[512];
    const char *dir = getenv("TMPDIR");
    snprintf(path, sizeof path, "%s/adem_slice_%ld.h5", dir && *dir ? dir : "/tmp",
             (long)getpid());
    ADEM_OK_OR_FAIL(adem_specimen_save(sl, path));
    adem_specimen *ld = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_load(&ld, path));
    adem_specimen_stats st2;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(ld, &st2));
    ADEM_ASSERT_REL(st2.mould_volume, st.mould_volume, 1e-15, "loaded slice's box");
    ADEM_ASSERT_REL(st2.aggregate_fraction, st.aggregate_fraction, 1e-12, "loaded fraction");
    ck_assert_int_eq(st2.mastic_balls, st.mastic_balls);
    adem_slice_stats ss2;
    ADEM_ASSERT_FAILS(adem_specimen_slice_stats_get(&ss2, ld), ADEM_ERR_INVALID,
                      "adem_specimen_slice_stats_get");
    remove(path);
    char x[600];
    snprintf(x, sizeof x, "%.*s.xdmf", (int)(strlen(path) - 3), path);
    remove(x);
    adem_specimen_destroy(ld);
    /* bad input */
    adem_specimen *bad = NULL;
    d.thickness = 3.9 * r;
    ADEM_ASSERT_FAILS(adem_specimen_slice_create(&bad, g_box, &d), ADEM_ERR_INVALID,
                      "def->thickness");
    d.thickness = 0.01, d.position = 0.046;
    ADEM_ASSERT_FAILS(adem_specimen_slice_create(&bad, g_box, &d), ADEM_ERR_INVALID,
                      "leaves the source's box");
    d.position = NAN, d.normal_axis = 3;
    ADEM_ASSERT_FAILS(adem_specimen_slice_create(&bad, g_box, &d), ADEM_ERR_INVALID,
                      "def->normal_axis");
    d.normal_axis = 1, d.min_chip_volume = -1;
    ADEM_ASSERT_FAILS(adem_specimen_slice_create(&bad, g_box, &d), ADEM_ERR_INVALID,
                      "def->min_chip_volume");
    adem_slice_def_init(&d);
    ADEM_ASSERT_FAILS(adem_specimen_slice_create(&bad, sec, &d), ADEM_ERR_INVALID,
                      "is a section");
    d.version = 0;
    ADEM_ASSERT_FAILS(adem_specimen_slice_create(&bad, g_box, &d), ADEM_ERR_UNINIT,
                      "adem_slice_def_init");
    ck_assert_ptr_null(bad);
    adem_specimen_destroy(sec);
    adem_specimen_destroy(sl);
    free(mp);
    free(pp);
    free(pr);
}
END_TEST

/* ---------------------------------------------------------------- HDF5 */

static void tmp_path(char *buf, size_t n, const char *name)
{
    const char *dir = getenv("TMPDIR");
    snprintf(buf, n, "%s/adem_spec_%ld_%s", dir && *dir ? dir : "/tmp", (long)getpid(), name);
}

/* Removes a saved specimen: path (*.h5) and the XDMF that adem_specimen_save writes beside it. */
static void remove_saved(const char *path)
{
    char x[600];
    snprintf(x, sizeof x, "%.*s.xdmf", (int)(strlen(path) - 3), path);
    remove(path);
    remove(x);
}

START_TEST(test_hdf5_round_trip)
{
    ck_assert_ptr_nonnull(g_box);
    char path[512], tmp[600];
    tmp_path(path, sizeof path, "round.h5");
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    /* (the writer's temporary, io/atomic.h: path.tmp.<pid>) */
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    ck_assert_msg(access(tmp, F_OK) != 0, "the .tmp file is left behind");
    adem_specimen *s = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_load(&s, path));
    ck_assert_msg(specimen_hash(s) == specimen_hash(g_box), "loaded arrays differ");
    adem_specimen_stats a, b;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(g_box, &a));
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &b));
    /* the file keeps the deleted sites (/mastic/void_position): the true volumetrics, the
     * ball density and the gradation come back as they were */
    ck_assert(!isnan(b.air_voids_true_pct) && !isnan(b.mastic_true_fraction));
    ck_assert_msg(memcmp(&a, &b, sizeof a) == 0, "stats of the loaded specimen differ");
    adem_specimen_def d0, d1;
    adem_specimen_get_def(g_box, &d0);
    adem_specimen_get_def(s, &d1);
    ck_assert_msg(memcmp(&d0, &d1, sizeof d0) == 0, "definition differs after loading");
    adem_specimen_destroy(s);

    /* A section keeps its cut. */
    const double point[3] = {0.025, 0.025, 0.02}, nz[3] = {0, 0, 1};
    adem_specimen *sec = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_section(&sec, g_box, point, nz, 0));
    ADEM_OK_OR_FAIL(adem_specimen_save(sec, path));
    ADEM_OK_OR_FAIL(adem_specimen_load(&s, path));
    adem_section_info i0, i1;
    adem_specimen_section_info(sec, &i0);
    adem_specimen_section_info(s, &i1);
    ck_assert(memcmp(&i0, &i1, sizeof i0) == 0 && i1.cut_axis == 2);
    ck_assert(specimen_hash(s) == specimen_hash(sec));
    adem_specimen_destroy(s);
    adem_specimen_destroy(sec);

    /* Saving over a file: the temporary's path is a directory, so the write fails and the
     * previous file stays readable. */
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    ck_assert_int_eq(mkdir(tmp, 0700), 0);
    ADEM_ASSERT_FAILS(adem_specimen_save(g_box, path), ADEM_ERR_IO, ".tmp");
    rmdir(tmp);
    ADEM_OK_OR_FAIL(adem_specimen_load(&s, path));
    ck_assert(specimen_hash(s) == specimen_hash(g_box));
    adem_specimen_destroy(s);
    remove_saved(path);
}
END_TEST

START_TEST(test_hdf5_bad_files)
{
    ck_assert_ptr_nonnull(g_box);
    char path[512], bad[512];
    tmp_path(path, sizeof path, "good.h5");
    tmp_path(bad, sizeof bad, "bad.h5");
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    adem_specimen *s = (adem_specimen *)&s;
    ADEM_ASSERT_FAILS(adem_specimen_load(&s, "/nonexistent/dir/x.h5"), ADEM_ERR_IO, "cannot open");
    ck_assert_ptr_null(s);
    ADEM_ASSERT_FAILS(adem_specimen_load(NULL, path), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_specimen_save(NULL, path), ADEM_ERR_NULL, "spec");
    ADEM_ASSERT_FAILS(adem_specimen_save(g_box, "/nonexistent/dir/x.h5"), ADEM_ERR_IO,
                      "cannot create");
    /* Not HDF5. */
    FILE *fp = fopen(bad, "wb");
    fputs("sieve,passing\n16,100\n", fp);
    fclose(fp);
    ADEM_ASSERT_FAILS(adem_specimen_load(&s, bad), ADEM_ERR_FORMAT, "not an HDF5 file");
    /* Truncated: the first half of a good file. */
    fp = fopen(path, "rb");
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *buf = malloc((size_t)n);
    ck_assert_int_eq(fread(buf, 1, (size_t)n, fp), n);
    fclose(fp);
    fp = fopen(bad, "wb");
    fwrite(buf, 1, (size_t)n / 2, fp);
    fclose(fp);
    free(buf);
    adem_clear_error();
    adem_status st = adem_specimen_load(&s, bad);
    ck_assert_msg(st == ADEM_ERR_FORMAT, "truncated file: %s (%s)", adem_status_name(st),
                  adem_last_error());
    ck_assert_ptr_null(s);
    /* Wrong schema version, and a mis-shaped dataset, written with the HDF5 API. */
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t a = H5Aopen(fid, "schema_version", H5P_DEFAULT);
    int32_t v = 99;
    H5Awrite(a, H5T_NATIVE_INT32, &v);
    H5Aclose(a);
    H5Fclose(fid);
    ADEM_ASSERT_FAILS(adem_specimen_load(&s, path), ADEM_ERR_VERSION, "schema_version 99");
    ck_assert_ptr_null(s);
    ADEM_OK_OR_FAIL(adem_specimen_save(g_box, path));
    fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(fid, "/pebbles/radius", H5P_DEFAULT);
    hsize_t dims[1] = {3};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t ds = H5Dcreate2(fid, "/pebbles/radius", H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT);
    double three[3] = {1, 2, 3};
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, three);
    H5Dclose(ds);
    H5Sclose(sp);
    H5Ldelete(fid, "/bonds/type", H5P_DEFAULT);
    H5Fclose(fid);
    ADEM_ASSERT_FAILS(adem_specimen_load(&s, path), ADEM_ERR_FORMAT, "/pebbles/radius");
    ck_assert_ptr_null(s);
    remove_saved(path);
    remove(bad);
}
END_TEST

/* ---------------------------------------------------------------- bad input */

START_TEST(test_bad_input)
{
    adem_specimen_def d;
    adem_specimen *s = (adem_specimen *)&d;
    ADEM_ASSERT_FAILS(adem_specimen_generate(NULL, &d), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_specimen_generate(&s, NULL), ADEM_ERR_NULL, "def");
    ck_assert_ptr_null(s);
    memset(&d, 0x55, sizeof d);
    ADEM_ASSERT_FAILS(adem_specimen_generate(&s, &d), ADEM_ERR_UNINIT, "0x55555555");
    ck_assert_ptr_null(s);
#define BAD(stmt, code, needle)                                                                    \
    do {                                                                                           \
        box_def(&d, 0.04, 0.04, 0.03);                                                             \
        stmt;                                                                                      \
        s = (adem_specimen *)&d;                                                                   \
        ADEM_ASSERT_FAILS(adem_specimen_generate(&s, &d), code, needle);                           \
        ck_assert_ptr_null(s);                                                                     \
    } while (0)
    BAD(d.passing_pct[3] = 85.0, ADEM_ERR_INVALID, "non-monotonic gradation");
    BAD(d.passing_pct[1] = 101.0, ADEM_ERR_INVALID, "passing_pct[1] = 101");
    BAD(d.passing_pct[9] = -1.0, ADEM_ERR_INVALID, "passing_pct[9] = -1");
    BAD(d.passing_pct[0] = 99.0, ADEM_ERR_INVALID, "passing_pct[0] = 99");
    BAD(d.sieve_size[2] = 0.014, ADEM_ERR_INVALID, "strictly decreasing");
    BAD(d.sieve_size[4] = -0.001, ADEM_ERR_INVALID, "sieve_size[4] = -0.001");
    BAD(d.n_sieves = 17, ADEM_ERR_INVALID, "n_sieves = 17");
    BAD(d.coarse_limit = 3e-3, ADEM_ERR_INVALID, "coarse_limit = 0.003");
    /* impossible packing fractions */
    BAD(d.coarse_fraction = 0.8, ADEM_ERR_INVALID, "impossible packing");
    BAD((d.coarse_fraction = 0.7, d.air_voids_pct = 40), ADEM_ERR_INVALID, "impossible packing");
    BAD((d.asphalt_content_pct = 1, d.air_voids_pct = 0.5, d.passing_pct[4] = 0,
         d.passing_pct[5] = d.passing_pct[6] = d.passing_pct[7] = d.passing_pct[8] =
             d.passing_pct[9] = 0),
        ADEM_ERR_INVALID, "impossible packing");
    BAD(d.air_voids_pct = 100, ADEM_ERR_INVALID, "air_voids_pct = 100");
    /* mastic ball larger than the smallest aggregate, mould too small */
    BAD(d.mastic_radius = 1.5e-3, ADEM_ERR_INVALID, "mastic ball larger than the smallest");
    BAD((d.mould_size[0] = 0.015), ADEM_ERR_INVALID, "mould too small");
    BAD((d.mould = ADEM_MOULD_CYLINDER, d.mould_size[0] = 0.012, d.mould_size[2] = 0.1),
        ADEM_ERR_INVALID, "diameter");
    BAD((d.mould_size[0] = d.mould_size[1] = d.mould_size[2] = 0), ADEM_ERR_INVALID,
        "ADEM_MOULD_BOX needs");
    BAD(d.mould = (adem_mould_type)9, ADEM_ERR_INVALID, "mould = 9");
    /* NaN anywhere */
    BAD(d.asphalt_content_pct = NAN, ADEM_ERR_INVALID, "nan");
    BAD(d.aggregate_density = NAN, ADEM_ERR_INVALID, "aggregate_density = nan");
    BAD(d.binder_density = INFINITY, ADEM_ERR_INVALID, "binder_density = inf");
    BAD(d.air_voids_pct = NAN, ADEM_ERR_INVALID, "air_voids_pct = nan");
    BAD(d.mastic_radius = NAN, ADEM_ERR_INVALID, "mastic_radius = nan");
    BAD(d.sieve_size[2] = NAN, ADEM_ERR_INVALID, "sieve_size[2] = nan");
    BAD(d.passing_pct[3] = NAN, ADEM_ERR_INVALID, "passing_pct[3] = nan");
    BAD(d.mould_size[1] = NAN, ADEM_ERR_INVALID, "mould_size[1] = nan");
    BAD(d.elongation_mean = NAN, ADEM_ERR_INVALID, "elongation_mean = nan");
    BAD(d.coarse_fraction = NAN, ADEM_ERR_INVALID, "coarse_fraction = nan");
    BAD(d.mastic_overlap_ratio = NAN, ADEM_ERR_INVALID, "mastic_overlap_ratio = nan");
    BAD(d.aggregate_gap = -1e-3, ADEM_ERR_INVALID, "aggregate_gap = -0.001");
    /* other ranges */
    BAD(d.shape_points = 4, ADEM_ERR_INVALID, "shape_points = 4");
    BAD(d.pebble_max = 0, ADEM_ERR_INVALID, "pebble_max = 0");
    BAD(d.pebble_volume_tol = 1.0, ADEM_ERR_INVALID, "pebble_volume_tol = 1");
    BAD(d.elongation_mean = 0.3, ADEM_ERR_INVALID, "elongation_mean = 0.3");
    BAD(d.placement_attempts = 0, ADEM_ERR_INVALID, "placement_attempts = 0");
    BAD(d.threads = -1, ADEM_ERR_INVALID, "threads = -1");
    BAD(d.lattice = (adem_lattice)5, ADEM_ERR_INVALID, "lattice = 5");
    BAD(d.packing = (adem_packing_mode)7, ADEM_ERR_INVALID, "packing = 7");
    /* STRICT placement that cannot reach the target reports the achieved fraction */
    BAD((d.packing = ADEM_PACKING_STRICT, d.coarse_fraction = 0.62, d.placement_attempts = 2,
         d.fill_mastic = 0),
        ADEM_ERR_NOT_CONVERGED, "of the target 0.6");
#undef BAD
    /* accessors and sections */
    box_def(&d, 0.04, 0.04, 0.03);
    s = generate_ok(&d);
    adem_aggregate_info info;
    ADEM_ASSERT_FAILS(adem_specimen_get_aggregate(s, -1, &info), ADEM_ERR_RANGE, "-1");
    ADEM_ASSERT_FAILS(adem_specimen_get_aggregate(s, adem_specimen_aggregate_count(s), &info),
                      ADEM_ERR_RANGE, "outside");
    ADEM_ASSERT_FAILS(adem_specimen_get_aggregate(NULL, 0, &info), ADEM_ERR_NULL, "spec");
    double one[3];
    ADEM_ASSERT_FAILS(adem_specimen_get_pebbles(s, one, NULL, NULL, 1, NULL), ADEM_ERR_CAPACITY,
                      "cap 1");
    ADEM_ASSERT_FAILS(adem_specimen_get_mastic(s, one, 1, NULL), ADEM_ERR_CAPACITY, "cap 1");
    int64_t ids[2];
    ADEM_ASSERT_FAILS(adem_specimen_get_world_ids(s, 0, 2, ids, 2), ADEM_ERR_STATE, "never added");
    adem_specimen *sec = (adem_specimen *)&d;
    const double p[3] = {0.02, 0.02, 0.015}, n0[3] = {0, 0, 0}, nz[3] = {0, 0, 1},
                 pn[3] = {NAN, 0, 0};
    ADEM_ASSERT_FAILS(adem_specimen_section(&sec, s, p, n0, 0), ADEM_ERR_INVALID, "zero length");
    ck_assert_ptr_null(sec);
    ADEM_ASSERT_FAILS(adem_specimen_section(&sec, s, pn, nz, 0), ADEM_ERR_INVALID, "point[0]");
    ADEM_ASSERT_FAILS(adem_specimen_section(&sec, s, p, nz, -1), ADEM_ERR_INVALID, "thickness");
    ADEM_ASSERT_FAILS(adem_specimen_section(&sec, NULL, p, nz, 0), ADEM_ERR_NULL, "src");
    adem_compact_def cd;
    memset(&cd, 0, sizeof cd);
    ADEM_ASSERT_FAILS(adem_specimen_compact(s, &cd), ADEM_ERR_UNINIT, "def");
    adem_compact_def_init(&cd);
    cd.kn = -1;
    ADEM_ASSERT_FAILS(adem_specimen_compact(s, &cd), ADEM_ERR_INVALID, "kn = -1");
    ADEM_ASSERT_FAILS(adem_specimen_compact(NULL, &cd), ADEM_ERR_NULL, "spec");
    adem_specimen_destroy(s);
    adem_specimen_destroy(NULL);
}
END_TEST

/* ---------------------------------------------------------------- world and compaction */

/* The Burger's models that adem_specimen_add_to_world needs for the specimen's bonds. */
static void bond_models(adem_world *w, int32_t ma, int32_t mm)
{
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    adem_contact_model *m = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&m, &bd));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, mm, mm, m));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, mm, ma, m));
    adem_contact_model_destroy(m);
}

START_TEST(test_add_to_world)
{
    adem_specimen_def d;
    box_def(&d, 0.03, 0.03, 0.025);
    d.pebble_max = 8;
    adem_specimen *s = generate_ok(&d);
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int k = 0; k < 3; ++k)
        wd.hi[k] = 0.05;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = st.aggregate_clump_density;
    int32_t ma, mm;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &ma));
    md.density = st.mastic_ball_density;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &mm));
    ADEM_ASSERT_FAILS(adem_specimen_add_to_world(s, w, 7, mm, NULL), ADEM_ERR_RANGE,
                      "aggregate_material 7");
    ck_assert_int_eq(adem_world_body_count(w), 0);
    bond_models(w, ma, mm);
    int64_t first = -1;
    ADEM_OK_OR_FAIL(adem_specimen_add_to_world(s, w, ma, mm, &first));
    ck_assert_int_eq(first, 0);
    int64_t na = adem_specimen_aggregate_count(s), nm = adem_specimen_mastic_count(s);
    ck_assert_int_eq(adem_world_body_count(w), na + nm);
    ck_assert_int_eq(adem_world_sphere_count(w), adem_specimen_pebble_count(s) + nm);
    int64_t ids[4];
    ADEM_OK_OR_FAIL(adem_specimen_get_world_ids(s, na - 1, 2, ids, 4));
    ck_assert(ids[0] == first + na - 1 && ids[1] == first + na);
    adem_body_kind kind;
    int32_t nsph;
    ADEM_OK_OR_FAIL(adem_world_body_info(w, ids[0], &kind, NULL, &nsph));
    ck_assert_int_eq(kind, ADEM_BODY_CLUMP);
    ADEM_OK_OR_FAIL(adem_world_body_info(w, ids[1], &kind, NULL, &nsph));
    ck_assert_int_eq(kind, ADEM_BODY_BALL);
    /* The clumps' masses: the clump density puts the pebble unions at the aggregates' true
     * mass (2 %: the union volume errors are grid estimates). */
    double m_world = 0, m_true = 0;
    for (int64_t a = 0; a < na; ++a) {
        adem_mass_props mp;
        adem_aggregate_info in;
        ADEM_OK_OR_FAIL(adem_world_body_mass_props(w, first + a, &mp));
        ADEM_OK_OR_FAIL(adem_specimen_get_aggregate(s, a, &in));
        m_world += mp.mass;
        m_true += 2700 * in.volume;
    }
    ADEM_ASSERT_REL(m_world, m_true, 0.02, "clump masses = aggregate masses");
    adem_world_destroy(w);
    adem_specimen_destroy(s);
}
END_TEST

START_TEST(test_compact)
{
    /* Loose placement 1.3 times the mould height, then gravity and the platen. */
    adem_specimen_def d;
    box_def(&d, 0.024, 0.024, 0.02);
    d.packing = ADEM_PACKING_LOOSE;
    d.loose_height_factor = 1.3;
    d.pebble_max = 6;
    adem_specimen *s = generate_ok(&d);
    ck_assert_int_eq(adem_specimen_is_loose(s), 1);
    ck_assert_int_eq(adem_specimen_mastic_count(s), 0);
    double lo[3], hi[3];
    adem_specimen_bounds(s, lo, hi);
    ADEM_ASSERT_REL(hi[2], 0.02 * 1.3, 1e-12, "loose box");
    adem_specimen_stats st0;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st0));
    size_t np = 0;
    adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np);
    double *p0 = malloc(3 * np * sizeof *p0), *p1 = malloc(3 * np * sizeof *p1),
           *r = malloc(np * sizeof *r);
    int64_t *own = malloc(np * sizeof *own);
    adem_specimen_get_pebbles(s, p0, r, own, np, NULL);
    adem_compact_def cd;
    adem_compact_def_init(&cd);
    cd.platen_speed = 0.5;
    cd.max_steps = 100000;
    ADEM_OK_OR_FAIL(adem_specimen_compact(s, &cd));
    ck_assert_int_eq(adem_specimen_is_loose(s), 0);
    adem_specimen_bounds(s, lo, hi);
    ADEM_ASSERT_REL(hi[2], 0.02, 1e-12, "compacted into the mould height");
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    printf("specimen compaction 24x24x20 mm from 1.3 H: %lld steps, aggregate fraction %.4f "
           "(target %.4f), overlap %.3g m, mould excess %.3g m, air voids %.3f %%, %lld mastic "
           "balls, deepest polyhedron corner %.3g m\n",
           (long long)st.compaction_steps, st.aggregate_fraction, st.aggregate_fraction_target,
           st.max_aggregate_overlap, st.max_mould_excess, st.air_voids_pct,
           (long long)st.mastic_balls, st.max_polyhedron_penetration);
    ck_assert_int_gt(st.compaction_steps, 0);
    /* Soft contacts (kn = 2e5 N/m) under the platen: overlaps of microns; 0.05 mm (a sixth
     * of the smallest pebble radius) bounds them. */
    ck_assert_msg(st.max_aggregate_overlap < 5e-5, "overlap %g m", st.max_aggregate_overlap);
    ck_assert_msg(st.max_mould_excess < 5e-5, "mould excess %g m", st.max_mould_excess);
    /* 24 x 24 x 20 mm: one cell is 0.05 % of it, the sample's error ~0.03 points; at the
     * target, or every site kept where more than it is unreached (its walls' pockets) */
    ck_assert_msg(fabs(st.air_voids_true_pct - fmax(4.0, st.air_voids_unreached_pct)) <= 0.4,
                  "true air voids %g (unreached %g)", st.air_voids_true_pct,
                  st.air_voids_unreached_pct);
    ck_assert_int_gt(st.mastic_balls, 0);
    ADEM_ASSERT_REL(st.aggregate_fraction, st0.aggregate_fraction, 1e-9,
                    "same aggregates; a loose specimen's fractions are of its final mould");
    /* Each aggregate moved rigidly: pebble distances within an aggregate kept (1e-9 m). */
    adem_specimen_get_pebbles(s, p1, NULL, NULL, np, NULL);
    double worst = 0;
    for (size_t i = 1; i < np; ++i) {
        if (own[i] != own[i - 1]) continue;
        double d0 = 0, d1 = 0;
        for (int k = 0; k < 3; ++k) {
            d0 += (p0[3 * i + k] - p0[3 * i - 3 + k]) * (p0[3 * i + k] - p0[3 * i - 3 + k]);
            d1 += (p1[3 * i + k] - p1[3 * i - 3 + k]) * (p1[3 * i + k] - p1[3 * i - 3 + k]);
        }
        worst = fmax(worst, fabs(sqrt(d0) - sqrt(d1)));
    }
    ck_assert_msg(worst < 1e-9, "a clump deformed by %g m", worst);
    free(p0);
    free(p1);
    free(r);
    free(own);
    adem_specimen_destroy(s);
}
END_TEST

/* ---------------------------------------------------------------- plane sections */

/* Cross-sections of a cube and a tetrahedron against closed forms. */
START_TEST(test_plane_polygon)
{
    double cube[24];
    for (int i = 0; i < 8; ++i) {
        cube[3 * i] = i & 1 ? 2.0 : 0.0; /* 2 x 3 x 4 box */
        cube[3 * i + 1] = i & 2 ? 3.0 : 0.0;
        cube[3 * i + 2] = i & 4 ? 4.0 : 0.0;
    }
    int32_t f[3 * 12];
    int nf = adem_spc_hull(cube, 8, f, 1e-9);
    ck_assert_int_eq(nf, 12);
    double uv[2 * 64];
    /* every axis through the middle: the rectangle of the other two extents, counter-
     * clockwise (positive area); exact up to rounding (1e-12 relative) */
    const double want[3] = {12.0, 8.0, 6.0};
    for (int axis = 0; axis < 3; ++axis) {
        double mid = cube[3 * 7 + axis] / 2;
        int n = adem_spc_section_polygon(cube, f, nf, axis, mid, uv, 64);
        ck_assert_int_eq(n, 4);
        ADEM_ASSERT_REL(adem_spc_polygon_area(uv, n), want[axis], 1e-12, "box cut: a rectangle");
    }
    /* a plane just outside: empty (one through a face gives that face, which generation
     * never asks for: the plane must lie strictly between a polyhedron's extremes) */
    ck_assert_int_eq(adem_spc_section_polygon(cube, f, nf, 2, 4.0 + 1e-9, uv, 64), 0);
    ck_assert_int_eq(adem_spc_section_polygon(cube, f, nf, 2, -1.0, uv, 64), 0);
    /* a cube rotated 45 degrees about z, cut at mid-height: the square of side 1 */
    double rot[24];
    for (int i = 0; i < 8; ++i) {
        double x = (i & 1 ? 0.5 : -0.5), y = (i & 2 ? 0.5 : -0.5), z = (i & 4 ? 0.5 : -0.5);
        rot[3 * i] = (x - y) / sqrt(2.0), rot[3 * i + 1] = (x + y) / sqrt(2.0), rot[3 * i + 2] = z;
    }
    nf = adem_spc_hull(rot, 8, f, 1e-9);
    int n = adem_spc_section_polygon(rot, f, nf, 2, 0.1, uv, 64);
    ck_assert_int_eq(n, 4);
    ADEM_ASSERT_REL(adem_spc_polygon_area(uv, n), 1.0, 1e-12, "rotated unit cube, z cut");
    /* the tetrahedron 0, e1, e2, e3 cut at z = s: the right triangle of legs 1 - s */
    const double tet[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    nf = adem_spc_hull(tet, 4, f, 1e-9);
    ck_assert_int_eq(nf, 4);
    for (double sz = 0.1; sz < 0.95; sz += 0.2) {
        n = adem_spc_section_polygon(tet, f, nf, 2, sz, uv, 64);
        ck_assert_int_eq(n, 3);
        ADEM_ASSERT_REL(adem_spc_polygon_area(uv, n), 0.5 * (1 - sz) * (1 - sz), 1e-12,
                        "tetrahedron cut: (1 - s)^2 / 2");
    }
    /* x cut at s: the triangle y + z <= 1 - s */
    n = adem_spc_section_polygon(tet, f, nf, 0, 0.25, uv, 64);
    ck_assert_int_eq(n, 3);
    ADEM_ASSERT_REL(adem_spc_polygon_area(uv, n), 0.5 * 0.75 * 0.75, 1e-12, "tetrahedron, x");
}
END_TEST

/* The target of the plane tests: 15 % of the section area. With 1 mm balls 9-12 % of a 2-D
 * section lies in gaps no ball reaches (reported as air_voids_unfillable_pct: 9.7 % in this
 * box's section), so the default 4 % is out of reach; 15 % exercises the deletion. */
#define PLANE_AIR 15.0

static adem_specimen *plane_ok(const adem_specimen *src, int threads)
{
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.air_voids_pct = PLANE_AIR;
    pd.threads = threads;
    adem_specimen *p = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_create(&p, src, &pd));
    ck_assert_ptr_nonnull(p);
    return p;
}

START_TEST(test_plane_section)
{
    ck_assert_ptr_nonnull(g_box);
    adem_specimen *p = plane_ok(g_box, 1);
    const double r = adem_specimen_mastic_radius(p), yc = 0.025;
    adem_plane_section_stats ps;
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_stats_get(&ps, p));
    printf("plane section (50 x 40 mm, y = 25 mm): %lld aggregates, %lld disks, %lld balls, "
           "%lld bonds (mm %lld, ma %lld), aggregate area %.3f (disks %.3f, area error %.4f), "
           "mastic %.3f, air voids %.2f %% (target %.1f, unfillable %.2f, raster error %.3f), "
           "cluster %.4f of the balls with %lld of %lld aggregates, lattice %lld, relocated "
           "%lld, gap fill %lld, relaxation moves %lld, deleted %lld, stray %lld, attached "
           "+%lld/moved %lld, dropped "
           "%lld, lightest body %.3g kg\n",
           (long long)ps.aggregates, (long long)ps.disks, (long long)ps.mastic_balls,
           (long long)ps.bonds, (long long)ps.bonds_mastic_mastic,
           (long long)ps.bonds_mastic_aggregate, ps.aggregate_area_fraction, ps.disk_fraction,
           ps.disk_area_error, ps.mastic_area_fraction, ps.air_voids_pct, ps.air_voids_target_pct,
           ps.air_voids_unfillable_pct, ps.air_voids_raster_error_pct, ps.cluster_mastic_fraction,
           (long long)ps.cluster_aggregates, (long long)ps.aggregates, (long long)ps.lattice_sites,
           (long long)ps.relocated, (long long)ps.gap_filled, (long long)ps.relaxed,
           (long long)ps.deleted, (long long)ps.stray_deleted, (long long)ps.attach_added,
           (long long)ps.attach_moved, (long long)ps.aggregates_dropped,
           ps.lightest_aggregate_mass);
    /* every sphere lies in the plane: exactly (the coordinate is assigned, not computed) */
    size_t np = 0, nm = 0;
    adem_specimen_get_pebbles(p, NULL, NULL, NULL, 0, &np);
    adem_specimen_get_mastic(p, NULL, 0, &nm);
    ck_assert_int_gt(np, 0);
    ck_assert_int_gt(nm, 0);
    double *pp = malloc(3 * np * sizeof *pp), *pr = malloc(np * sizeof *pr),
           *mp = malloc(3 * nm * sizeof *mp);
    int64_t *pa = malloc(np * sizeof *pa);
    ADEM_OK_OR_FAIL(adem_specimen_get_pebbles(p, pp, pr, pa, np, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_mastic(p, mp, nm, NULL));
    for (size_t i = 0; i < np; ++i)
        ck_assert(pp[3 * i + 1] == yc);
    for (size_t i = 0; i < nm; ++i)
        ck_assert(mp[3 * i + 1] == yc);
    /* no two aggregates overlap (the 3-D polyhedra may interpenetrate; their disks are
     * separated): to the rounding of the distance, 1e-12 m */
    double worst = 0.0;
    for (size_t i = 0; i < np; ++i)
        for (size_t j = i + 1; j < np; ++j) {
            if (pa[i] == pa[j]) continue;
            double dx = pp[3 * i] - pp[3 * j], dz = pp[3 * i + 2] - pp[3 * j + 2];
            worst = fmax(worst, pr[i] + pr[j] - sqrt(dx * dx + dz * dz));
        }
    ck_assert_msg(worst <= 1e-12, "aggregates overlap by %g m", worst);
    /* a section: cut axis y, thickness one ball diameter, bounds the mould in x and z */
    adem_section_info si;
    ADEM_OK_OR_FAIL(adem_specimen_section_info(p, &si));
    ck_assert_int_eq(si.is_section, 1);
    ck_assert_int_eq(si.cut_axis, 1);
    ADEM_ASSERT_REL(si.thickness, 2 * r, 1e-15, "thickness 0 = one mastic ball diameter");
    double lo[3], hi[3];
    ADEM_OK_OR_FAIL(adem_specimen_bounds(p, lo, hi));
    ck_assert(lo[0] == 0 && hi[0] == 0.05 && lo[2] == 0 && hi[2] == 0.04);
    ADEM_ASSERT_REL(lo[1], yc - r, 1e-12, "bounds: position - t/2");
    ADEM_ASSERT_REL(hi[1], yc + r, 1e-12, "bounds: position + t/2");
    /* polygons in the plane; their areas are the aggregate area fraction (same sums) */
    int64_t na = adem_specimen_aggregate_count(p);
    ck_assert_int_eq(na, ps.aggregates);
    double area = 0;
    for (int64_t a = 0; a < na; ++a) {
        double v[3 * 128];
        int32_t n = 0;
        ADEM_OK_OR_FAIL(adem_specimen_get_section_polygon(p, a, v, 128, &n));
        ck_assert_int_ge(n, 3);
        double uv[2 * 128];
        for (int k = 0; k < n; ++k) {
            ck_assert(v[3 * k + 1] == yc);
            uv[2 * k] = v[3 * k], uv[2 * k + 1] = v[3 * k + 2];
        }
        double A = adem_spc_polygon_area(uv, n);
        ck_assert(A > 0);
        area += A;
    }
    ADEM_ASSERT_REL(area / ps.section_area, ps.aggregate_area_fraction, 1e-12, "polygon sums");
    ADEM_ASSERT_REL(ps.section_area, 0.05 * 0.04, 1e-12, "section of the 50 x 40 mm box");
    ck_assert_int_eq(ps.chips_removed, 0);
    /* disk covers: at most pebble_max disks; the union's area matches the polygons' within
     * 6 % overall (the growth stops where a disk would reach 0.1 mm into a neighbour's
     * polygon, which costs a few % in a dense section; the sample's own error is < 0.3 %) */
    ck_assert_int_le(ps.disks_per_aggregate_max, 16);
    ck_assert_msg(fabs(ps.disk_area_error) < 0.06, "disk area error %g", ps.disk_area_error);
    /* the lattice: bottom row on z = 0, top row touching z = H (to rounding, 1e-12 m), rows
     * within 5 % of sqrt(3) r */
    ck_assert_msg(fabs(ps.top_gap) <= 1e-12, "top gap %g m", ps.top_gap);
    ck_assert_msg(fabs(ps.bottom_gap) <= 1e-12, "bottom gap %g m", ps.bottom_gap);
    ck_assert(fabs(ps.row_spacing_ratio - 1) < 0.05);
    /* connectivity: one cluster holding every aggregate and >= 99 % of the balls */
    ck_assert_msg(ps.cluster_mastic_fraction >= 0.99, "cluster %g", ps.cluster_mastic_fraction);
    ck_assert_int_eq(ps.cluster_aggregates, ps.aggregates);
    ck_assert_int_eq(ps.isolated_balls, 0);
    /* true air voids (the Voronoi rule): within 0.5 points of the target (one deletion
     * changes them by its cell, about 2 sqrt(3) r^2 / section area = 0.09 points here), the
     * raster's own error well below that; today's rule (a kept ball within sqrt(2) r) can
     * only count less */
    ck_assert_msg(ps.air_voids_unreached_pct < PLANE_AIR, "unreached %g",
                  ps.air_voids_unreached_pct);
    ck_assert_msg(fabs(ps.air_voids_true_pct - PLANE_AIR) <= 0.5, "true air voids %g %%",
                  ps.air_voids_true_pct);
    ck_assert_msg(ps.air_voids_true_raster_error_pct < 0.1, "raster error %g",
                  ps.air_voids_true_raster_error_pct);
    ck_assert_msg(ps.air_voids_pct <= ps.air_voids_true_pct + 1e-9, "today's %g > true %g",
                  ps.air_voids_pct, ps.air_voids_true_pct);
    /* aggregate + mastic + voids = the section (the raster counts the polygons' pixels, the
     * fractions use the exact polygon areas, so up to the raster's error) */
    ck_assert(fabs(ps.aggregate_area_fraction + ps.mastic_true_area_fraction +
                   ps.air_voids_true_pct / 100 - 1) < 0.01);
    /* the balls weigh what the true mastic area they account for does, in thickness t */
    ADEM_ASSERT_REL(ps.mastic_ball_mass * (double)ps.mastic_balls,
                    ps.mastic_density * ps.mastic_true_area_fraction * ps.section_area *
                        ps.thickness,
                    1e-9, "ball mass = mastic density x true mastic area x t");
    /* gradation of the cut: each coarse sieve within 3 sampling standard errors of Table 1
     * (a 50 mm cut holds a few dozen stones; 3 SE so that the check is about the
     * construction, not the draw), the error itself from the stones' areas */
    for (int i = 0; i < ps.n_sieves; ++i) {
        if (ps.sieve_size[i] < 2.36e-3 - 1e-12) continue;
        ck_assert_msg(fabs(ps.coarse_passing_pct[i] - ps.coarse_passing_target_pct[i]) <=
                          3 * ps.coarse_passing_se_pct[i] + 1e-9,
                      "section sieve %g mm: coarse passing %g %%, target %g, SE %g",
                      ps.sieve_size[i] * 1e3, ps.coarse_passing_pct[i],
                      ps.coarse_passing_target_pct[i], ps.coarse_passing_se_pct[i]);
    }
    /* bonds: every pair within the bond reach (1e-12 m rounding), types as documented */
    size_t nb = 0;
    adem_specimen_get_bonds(p, NULL, NULL, NULL, 0, &nb);
    ck_assert_int_eq(nb, ps.bonds);
    int64_t *bb = malloc(2 * nb * sizeof *bb);
    int32_t *bp = malloc(2 * nb * sizeof *bp), *bt = malloc(nb * sizeof *bt);
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(p, bb, bp, bt, nb, NULL));
    int64_t off[4096];
    ck_assert_int_lt(na + 1, 4096);
    ADEM_OK_OR_FAIL(adem_specimen_get_pebble_offsets(p, off, 4096));
    adem_specimen_def sd;
    ADEM_OK_OR_FAIL(adem_specimen_get_def(p, &sd));
    for (size_t b = 0; b < nb; ++b) {
        const double *x, *y = mp + 3 * (bb[2 * b + 1] - na);
        double rx;
        if (bt[b] == ADEM_BOND_MASTIC_AGGREGATE) {
            int64_t q = off[bb[2 * b]] + bp[2 * b];
            x = pp + 3 * q, rx = pr[q];
        } else
            x = mp + 3 * (bb[2 * b] - na), rx = r;
        double gap = sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[2] - y[2]) * (x[2] - y[2])) - rx - r;
        ck_assert_msg(gap <= sd.bond_gap_ratio * r + 1e-12, "bond %zu gap %g", b, gap);
    }
    /* the generic statistics agree */
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(p, &st));
    ADEM_ASSERT_REL(st.aggregate_fraction, ps.aggregate_area_fraction, 1e-12, "same polygons");
    ADEM_ASSERT_REL(st.air_voids_pct, ps.air_voids_pct, 1e-12, "same area measure");
    ADEM_ASSERT_REL(st.mould_volume, ps.section_area * si.thickness, 1e-12, "area x t");
    ck_assert(ps.mastic_ball_density > 0 && ps.aggregate_clump_density > 0);
    ck_assert(ps.clump_factor_min <= ps.clump_factor_max && ps.lightest_aggregate_mass > 0);
    /* into a world: one clump per aggregate, the balls after them */
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int k = 0; k < 3; ++k)
        wd.hi[k] = 0.06;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t ma, mm;
    md.density = ps.aggregate_clump_density;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &ma));
    md.density = ps.mastic_ball_density;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &mm));
    bond_models(w, ma, mm);
    ADEM_OK_OR_FAIL(adem_specimen_add_to_world(p, w, ma, mm, NULL));
    ck_assert_int_eq(adem_world_body_count(w), na + (int64_t)nm);
    ck_assert_int_eq(adem_world_sphere_count(w), (int64_t)(np + nm));
    adem_world_destroy(w);
    free(pp);
    free(pr);
    free(pa);
    free(mp);
    free(bb);
    free(bp);
    free(bt);
    adem_specimen_destroy(p);
}
END_TEST

START_TEST(test_plane_determinism_and_file)
{
    ck_assert_ptr_nonnull(g_box);
    adem_specimen *p1 = plane_ok(g_box, 1), *p2 = plane_ok(g_box, 2), *p3 = plane_ok(g_box, 1);
    uint64_t h1 = specimen_hash(p1);
    ck_assert_uint_eq(h1, specimen_hash(p2)); /* 1 vs 2 threads: bit for bit */
    ck_assert_uint_eq(h1, specimen_hash(p3)); /* the same def twice */
    adem_plane_section_stats a, b;
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_stats_get(&a, p1));
    char path[512];
    tmp_path(path, sizeof path, "plane.h5");
    ADEM_OK_OR_FAIL(adem_specimen_save(p1, path));
    adem_specimen *q = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_load(&q, path));
    remove_saved(path);
    ck_assert_uint_eq(specimen_hash(q), h1);
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_stats_get(&b, q));
    /* the file keeps the deleted sites: the true measure comes back (as the 3-D round trip) */
    ck_assert(!isnan(b.air_voids_true_pct) && !isnan(b.mastic_true_area_fraction));
    ck_assert_msg(memcmp(&a, &b, sizeof a) == 0, "plane statistics change through the file");
    adem_section_info s1, s2;
    ADEM_OK_OR_FAIL(adem_specimen_section_info(p1, &s1));
    ADEM_OK_OR_FAIL(adem_specimen_section_info(q, &s2));
    ck_assert(memcmp(&s1, &s2, sizeof s1) == 0);
    int64_t na = adem_specimen_aggregate_count(q);
    for (int64_t i = 0; i < na; ++i) {
        double v1[3 * 128], v2[3 * 128];
        int32_t n1, n2;
        ADEM_OK_OR_FAIL(adem_specimen_get_section_polygon(p1, i, v1, 128, &n1));
        ADEM_OK_OR_FAIL(adem_specimen_get_section_polygon(q, i, v2, 128, &n2));
        ck_assert(n1 == n2 && memcmp(v1, v2, 3 * (size_t)n1 * sizeof *v1) == 0);
    }
    /* a different seed deletes other balls */
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.air_voids_pct = PLANE_AIR;
    pd.seed = 99;
    adem_specimen *p4 = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_create(&p4, g_box, &pd));
    ck_assert_uint_ne(specimen_hash(p4), h1);
    adem_specimen_destroy(p1);
    adem_specimen_destroy(p2);
    adem_specimen_destroy(p3);
    adem_specimen_destroy(p4);
    adem_specimen_destroy(q);
}
END_TEST

START_TEST(test_plane_bad_input)
{
    ck_assert_ptr_nonnull(g_box);
    adem_plane_section_def pd;
    adem_specimen *p = (adem_specimen *)&pd;
    adem_plane_section_def_init(NULL); /* a no-op */
    adem_plane_section_def_init(&pd);
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(NULL, g_box, &pd), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, NULL, &pd), ADEM_ERR_NULL, "src");
    ck_assert_ptr_null(p);
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, g_box, NULL), ADEM_ERR_NULL, "def");
    memset(&pd, 0x55, sizeof pd);
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, g_box, &pd), ADEM_ERR_UNINIT,
                      "0x55555555");
#define PBAD(stmt, code, needle)                                                                   \
    do {                                                                                           \
        adem_plane_section_def_init(&pd);                                                          \
        stmt;                                                                                      \
        p = (adem_specimen *)&pd;                                                                  \
        ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, g_box, &pd), code, needle);       \
        ck_assert_ptr_null(p);                                                                     \
        ck_assert(adem_test_contains(adem_last_error(), "adem_specimen_plane_section_create"));    \
    } while (0)
    PBAD(pd.normal_axis = 3, ADEM_ERR_INVALID, "normal_axis = 3");
    PBAD(pd.normal_axis = -1, ADEM_ERR_INVALID, "normal_axis = -1");
    PBAD(pd.thickness = -1e-3, ADEM_ERR_INVALID, "thickness = -0.001");
    PBAD(pd.thickness = NAN, ADEM_ERR_INVALID, "thickness = nan");
    PBAD(pd.position = INFINITY, ADEM_ERR_INVALID, "position = inf");
    PBAD(pd.position = 0.06, ADEM_ERR_INVALID, "misses the mould");
    PBAD(pd.mastic_radius = NAN, ADEM_ERR_INVALID, "mastic_radius = nan");
    PBAD(pd.mastic_radius = -1e-3, ADEM_ERR_INVALID, "mastic_radius = -0.001");
    PBAD(pd.mastic_radius = 1.5e-3, ADEM_ERR_INVALID, "coarse_limit"); /* 3 mm > 2.36 mm */
    PBAD(pd.air_voids_pct = 100, ADEM_ERR_INVALID, "air_voids_pct = 100");
    PBAD(pd.air_voids_pct = -1, ADEM_ERR_INVALID, "air_voids_pct = -1");
    PBAD(pd.bond_gap_ratio = 1, ADEM_ERR_INVALID, "bond_gap_ratio = 1");
    PBAD(pd.pebble_max = 0, ADEM_ERR_INVALID, "pebble_max = 0");
    PBAD(pd.min_chip_area = -1, ADEM_ERR_INVALID, "min_chip_area = -1");
    PBAD(pd.min_chip_area = NAN, ADEM_ERR_INVALID, "min_chip_area = nan");
    PBAD(pd.threads = -2, ADEM_ERR_INVALID, "threads = -2");
#undef PBAD
    /* a source that is already a section, or loose */
    adem_plane_section_def_init(&pd);
    const double point[3] = {0.025, 0.025, 0.02}, ny[3] = {0, 1, 0};
    adem_specimen *sec = NULL, *pl = plane_ok(g_box, 1);
    ADEM_OK_OR_FAIL(adem_specimen_section(&sec, g_box, point, ny, 0));
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, sec, &pd), ADEM_ERR_STATE,
                      "already a section");
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, pl, &pd), ADEM_ERR_STATE,
                      "already a section");
    adem_specimen_def d;
    box_def(&d, 0.03, 0.03, 0.025);
    d.packing = ADEM_PACKING_LOOSE;
    d.threads = 1;
    adem_specimen *loose = generate_ok(&d);
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_create(&p, loose, &pd), ADEM_ERR_STATE, "loose");
    ck_assert_ptr_null(p);
    /* the statistics and the polygons want a plane section */
    adem_plane_section_stats ps;
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_stats_get(&ps, sec), ADEM_ERR_STATE,
                      "not a plane section");
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_stats_get(NULL, pl), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_specimen_plane_section_stats_get(&ps, NULL), ADEM_ERR_NULL, "spec");
    double v[3];
    int32_t n = 0;
    ADEM_ASSERT_FAILS(adem_specimen_get_section_polygon(g_box, 0, v, 1, &n), ADEM_ERR_STATE,
                      "not a plane section");
    ADEM_ASSERT_FAILS(adem_specimen_get_section_polygon(pl, -1, v, 1, &n), ADEM_ERR_RANGE, "-1");
    ADEM_ASSERT_FAILS(adem_specimen_get_section_polygon(pl, 0, v, 1, &n), ADEM_ERR_CAPACITY,
                      "cap 1");
    ADEM_OK_OR_FAIL(adem_specimen_get_section_polygon(pl, 0, NULL, 0, &n));
    ck_assert_int_ge(n, 3);
    adem_specimen_destroy(loose);
    adem_specimen_destroy(sec);
    adem_specimen_destroy(pl);
}
END_TEST

Suite *specimen_suite(void)
{
    Suite *s = suite_create("specimen");
    TCase *tc = tcase_create("defaults");
    tcase_add_test(tc, test_defaults_ac13);
    suite_add_tcase(s, tc);
    tc = tcase_create("gradation");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_gradation);
    suite_add_tcase(s, tc);
    tc = tcase_create("aperture");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_aperture_known_shapes);
    tcase_add_test(tc, test_aperture_generated);
    suite_add_tcase(s, tc);
    tc = tcase_create("box");
    tcase_set_timeout(tc, 300);
    tcase_add_unchecked_fixture(tc, box_setup, box_teardown);
    tcase_add_test(tc, test_air_voids_and_fractions);
    tcase_add_test(tc, test_true_voids_lattice);
    tcase_add_test(tc, test_no_overlap_inside_mould);
    tcase_add_test(tc, test_section);
    tcase_add_test(tc, test_slice);
    tcase_add_test(tc, test_hdf5_round_trip);
    tcase_add_test(tc, test_hdf5_bad_files);
    tcase_add_test(tc, test_plane_section);
    tcase_add_test(tc, test_plane_determinism_and_file);
    tcase_add_test(tc, test_plane_bad_input);
    suite_add_tcase(s, tc);
    tc = tcase_create("plane_polygon");
    tcase_add_test(tc, test_plane_polygon);
    suite_add_tcase(s, tc);
    tc = tcase_create("pebbles");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_pebble_volume_error);
    suite_add_tcase(s, tc);
    tc = tcase_create("determinism");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_determinism);
    suite_add_tcase(s, tc);
    tc = tcase_create("moulds");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_moulds);
    suite_add_tcase(s, tc);
    tc = tcase_create("bad_input");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_bad_input);
    suite_add_tcase(s, tc);
    tc = tcase_create("world");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_add_to_world);
    tcase_add_test(tc, test_compact);
    suite_add_tcase(s, tc);
    return s;
}
