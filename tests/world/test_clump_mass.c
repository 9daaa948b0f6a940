/* Clump mass properties against closed forms. The union of two overlapping spheres is the
 * two spheres minus their lens, and the lens is two spherical caps, so volume, centre of mass
 * and the moment about the line of centres are known exactly. The library integrates the
 * union column by column (world.h: relative volume error ~1e-4 at resolution 128); without
 * overlap it sums the spheres exactly. */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"

Suite *clump_mass_suite(void);

/* Spherical cap of height h of a sphere of radius R: volume, distance of its centroid from
 * the sphere's centre, moment about its axis per unit density. */
static double cap_vol(double R, double h) { return SC_PI * h * h * (3 * R - h) / 3.0; }
static double cap_zbar(double R, double h)
{
    return 3.0 * (2 * R - h) * (2 * R - h) / (4.0 * (3 * R - h));
}
static double cap_iaxis(double R, double h)
{
    return SC_PI * h * h * h * (20 * R * R - 15 * R * h + 3 * h * h) / 30.0;
}

typedef struct union_ref {
    double vol, xbar, iaxis; /* union volume, centroid on the axis from centre 1, axial moment */
    double lens;
} union_ref;

/* Two spheres R (at 0) and r (at d on the axis), |R - r| < d < R + r. */
static union_ref union_two(double R, double r, double d)
{
    double a = (d * d + R * R - r * r) / (2 * d); /* plane of the lens from centre 1 */
    double h1 = R - a, h2 = r - (d - a);
    double v1 = cap_vol(R, h1), v2 = cap_vol(r, h2);
    double x1 = cap_zbar(R, h1), x2 = d - cap_zbar(r, h2);
    double V1 = 4.0 / 3.0 * SC_PI * R * R * R, V2 = 4.0 / 3.0 * SC_PI * r * r * r;
    union_ref u;
    u.lens = v1 + v2;
    u.vol = V1 + V2 - u.lens;
    u.xbar = (V2 * d - v1 * x1 - v2 * x2) / u.vol;
    u.iaxis = 0.4 * V1 * R * R + 0.4 * V2 * r * r - cap_iaxis(R, h1) - cap_iaxis(r, h2);
    return u;
}

/* Closed form of the lens (the textbook formula) to cross-check the caps above. */
static double lens_formula(double R, double r, double d)
{
    double t = R + r - d;
    return SC_PI * t * t * (d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R) /
           (12 * d);
}

typedef struct clump_err {
    double vol, cen, iax, axis; /* relative volume, centre / R, axial moment; 1 - |e1 . u| */
    double mass_rel;            /* |m - rho V| / m */
    double I[3];                /* principal moments */
} clump_err;

static clump_err measure(double R, double r, double d, int res)
{
    const double rho = 2500.0;
    adem_world *w = NULL;
    {
        const double g[3] = {0, 0, 0}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
        w = sc_world(g, lo, hi);
    }
    int32_t m = sc_material(w, rho);
    /* an oblique axis, so that no grid direction is special */
    double u[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
    const double c1[3] = {0.011, -0.023, 0.037};
    double pp[6], pr[2] = {R, r};
    for (int k = 0; k < 3; ++k) pp[k] = c1[k], pp[3 + k] = c1[k] + d * u[k];
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;
    cd.resolution = res;
    int64_t id = -1;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, &id));
    adem_mass_props mp;
    ADEM_OK_OR_FAIL(adem_world_body_mass_props(w, id, &mp));
    union_ref ref = union_two(R, r, d);
    clump_err e;
    e.vol = fabs(mp.volume - ref.vol) / ref.vol;
    double dc = 0.0;
    for (int k = 0; k < 3; ++k) {
        double want = c1[k] + ref.xbar * u[k];
        dc += (mp.centre[k] - want) * (mp.centre[k] - want);
    }
    e.cen = sqrt(dc) / R;
    /* the smallest principal moment is the axial one (an elongated body of revolution) */
    e.iax = fabs(mp.inertia[0] - rho * ref.iaxis) / (rho * ref.iaxis);
    const double *q = mp.orientation; /* body x axis = first column of R(q) */
    double ex[3] = {1 - 2 * (q[2] * q[2] + q[3] * q[3]), 2 * (q[1] * q[2] + q[0] * q[3]),
                    2 * (q[1] * q[3] - q[0] * q[2])};
    e.axis = 1.0 - fabs(sc_dot(ex, u));
    e.mass_rel = fabs(mp.mass - rho * mp.volume) / mp.mass;
    for (int k = 0; k < 3; ++k) e.I[k] = mp.inertia[k];
    adem_world_destroy(w);
    return e;
}

START_TEST(test_lens_reference_self_check)
{
    /* the cap decomposition must agree with the textbook lens formula (rounding, 1e-13) */
    const double cases[][3] = {{1, 1, 1.2}, {1, 0.6, 1.2}, {1, 0.3, 0.9}, {0.5, 1, 1.4}};
    for (int k = 0; k < 4; ++k) {
        union_ref u = union_two(cases[k][0], cases[k][1], cases[k][2]);
        ADEM_ASSERT_REL(u.lens, lens_formula(cases[k][0], cases[k][1], cases[k][2]), 1e-13,
                        "caps vs lens formula");
    }
    /* and it degenerates correctly: touching spheres (d = R + r) have no lens */
    union_ref t = union_two(1.0, 0.5, 1.5 - 1e-12);
    ck_assert(t.lens < 1e-20);
}
END_TEST

static void check_pair(double R, double r, double d, const char *what)
{
    /* Tolerances at resolution 128. world.h documents a relative volume error of ~1e-4 there;
     * the midpoint rule on the spheres' rims is not monotone in the resolution (measured
     * 1.5e-5 .. 1.8e-4 over several geometries), so 3e-4 = 3x the documented figure. The
     * centre is a ratio of integrals of the same kind (measured <= 5e-5 R): 1e-4 R. The
     * axial moment weights the rims most (measured <= 5e-4): 6e-4. The smallest principal
     * axis must be the line of centres: an integration error eps of the inertia tensor tilts
     * it by ~ eps I_2 / (I_1 - I_0); with eps = 6e-4 as for the moment this is the bound
     * (measured 1e-4 .. 6e-4 rad). A frame error (an improper rotation) gives an O(1) angle. */
    clump_err e = measure(R, r, d, 128);
    sc_note("clump %s res 128: volume %.3e centre %.3e R axial moment %.3e axis tilt %.1e rad "
            "(bound %.1e)", what, e.vol, e.cen, e.iax, sqrt(2.0 * e.axis),
            6e-4 * e.I[2] / (e.I[1] - e.I[0]));
    ck_assert_msg(e.vol < 3e-4, "%s: volume error %.3e >= 3e-4 at resolution 128", what, e.vol);
    ck_assert_msg(e.cen < 1e-4, "%s: centre error %.3e R >= 1e-4 R", what, e.cen);
    ck_assert_msg(e.iax < 6e-4, "%s: axial moment error %.3e >= 6e-4", what, e.iax);
    double tilt = sqrt(2.0 * e.axis), tilt_max = 6e-4 * e.I[2] / (e.I[1] - e.I[0]);
    ck_assert_msg(tilt < tilt_max, "%s: smallest principal axis off the line of centres by "
                  "%.3e rad >= %.3e", what, tilt, tilt_max);
    ck_assert_msg(e.mass_rel < 1e-14, "%s: mass != density x volume (%.3e)", what, e.mass_rel);
    /* Convergence. The axial moment converges cleanly (~h^2): it must fall at every doubling
     * from 32 to 512. The volume error oscillates, so compare bands: the worst of 32 and 64
     * must be at least 10x the worst of 256 and 512 (measured 48x-100x). */
    const int res[5] = {32, 64, 128, 256, 512};
    clump_err ev[5];
    for (int k = 0; k < 5; ++k) ev[k] = measure(R, r, d, res[k]);
    sc_note("clump %s volume error at res 32..512: %.2e %.2e %.2e %.2e %.2e", what, ev[0].vol,
            ev[1].vol, ev[2].vol, ev[3].vol, ev[4].vol);
    sc_note("clump %s axial moment error at res 32..512: %.2e %.2e %.2e %.2e %.2e", what,
            ev[0].iax, ev[1].iax, ev[2].iax, ev[3].iax, ev[4].iax);
    for (int k = 1; k < 5; ++k)
        ck_assert_msg(ev[k].iax < ev[k - 1].iax, "%s: axial moment error grew from %.3e "
                      "(res %d) to %.3e (res %d)", what, ev[k - 1].iax, res[k - 1], ev[k].iax,
                      res[k]);
    double coarse = fmax(ev[0].vol, ev[1].vol), fine = fmax(ev[3].vol, ev[4].vol);
    ck_assert_msg(fine * 10.0 < coarse, "%s: volume error at 256/512 (%.3e) not 10x below "
                  "32/64 (%.3e)", what, fine, coarse);
}

START_TEST(test_two_equal_pebbles)
{
    check_pair(0.01, 0.01, 0.012, "equal radii");
}
END_TEST

START_TEST(test_two_unequal_pebbles)
{
    check_pair(0.01, 0.006, 0.011, "unequal radii");
    check_pair(0.01, 0.008, 0.004, "unequal radii, deep overlap");
}
END_TEST

/* Three spheres that do not overlap: sum of spheres and parallel axes, exact (1e-12). */
START_TEST(test_non_overlapping_exact)
{
    const double rho = 2700.0;
    const double g[3] = {0, 0, 0}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, rho);
    const double pp[9] = {0.0, 0.0, 0.0, 0.031, 0.002, -0.004, 0.01, 0.027, 0.011};
    const double pr[3] = {0.012, 0.008, 0.01};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
    cd.resolution = 8; /* ignored without overlap: the result must still be exact */
    int64_t id = -1;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, &id));
    adem_mass_props mp;
    ADEM_OK_OR_FAIL(adem_world_body_mass_props(w, id, &mp));
    double V = 0, c[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
        double v = 4.0 / 3.0 * SC_PI * pr[i] * pr[i] * pr[i];
        V += v;
        for (int k = 0; k < 3; ++k) c[k] += v * pp[3 * i + k];
    }
    for (int k = 0; k < 3; ++k) c[k] /= V;
    ADEM_ASSERT_REL(mp.volume, V, 1e-12, "sum of three spheres, exact");
    ADEM_ASSERT_REL(mp.mass, rho * V, 1e-12, "density x volume, exact");
    for (int k = 0; k < 3; ++k)
        ck_assert_msg(fabs(mp.centre[k] - c[k]) < 1e-12 * 0.03, "centre[%d] %.17g vs %.17g "
                      "(exact up to rounding)", k, mp.centre[k], c[k]);
    /* inertia tensor about the centre: sum of 2/5 m r^2 I + m (|a|^2 I - a a^T) */
    double J[9] = {0};
    for (int i = 0; i < 3; ++i) {
        double mi = rho * 4.0 / 3.0 * SC_PI * pr[i] * pr[i] * pr[i];
        double a[3] = {pp[3 * i] - c[0], pp[3 * i + 1] - c[1], pp[3 * i + 2] - c[2]};
        double a2 = sc_dot(a, a);
        for (int p = 0; p < 3; ++p)
            for (int q = 0; q < 3; ++q)
                J[3 * p + q] += (p == q ? 0.4 * mi * pr[i] * pr[i] + mi * a2 : 0.0) -
                                mi * a[p] * a[q];
    }
    /* compare with R diag(I) R^T from the reported principal moments and orientation */
    const double *q = mp.orientation;
    double w0 = q[0], x = q[1], y = q[2], z = q[3];
    double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w0 * z), 2 * (x * z + w0 * y),
                   2 * (x * y + w0 * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w0 * x),
                   2 * (x * z - w0 * y), 2 * (y * z + w0 * x), 1 - 2 * (x * x + y * y)};
    double tr = J[0] + J[4] + J[8];
    for (int p = 0; p < 3; ++p)
        for (int s = 0; s < 3; ++s) {
            double Jr = 0.0;
            for (int k = 0; k < 3; ++k) Jr += R[3 * p + k] * mp.inertia[k] * R[3 * s + k];
            ck_assert_msg(fabs(Jr - J[3 * p + s]) < 1e-12 * tr, "inertia tensor (%d,%d) %.15g "
                          "vs %.15g (exact up to rounding and the eigen-solver, 1e-12 of the "
                          "trace)", p, s, Jr, J[3 * p + s]);
        }
    ck_assert(mp.inertia[0] <= mp.inertia[1] && mp.inertia[1] <= mp.inertia[2]); /* ascending */
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_pebbles_never_contact)
{
    /* the pebbles of one clump overlap by 8 mm but must not push each other apart */
    const double g[3] = {0, 0, 0}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 3e4, 0.5, 0.0));
    const double pp[9] = {0, 0, 0, 0.012, 0, 0, 0.006, 0.01, 0}, pr[3] = {0.01, 0.01, 0.01};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
    adem_integrator *it = sc_integrator(w, 1e-5, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10, NULL, NULL));
    size_t n = 99;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &n));
    ck_assert_uint_eq(n, 0);
    double v[3], om[3];
    sc_get3(w, ADEM_STATE_VELOCITY, 0, v), sc_get3(w, ADEM_STATE_ANGVEL, 0, om);
    ck_assert_msg(sc_norm(v) == 0.0 && sc_norm(om) == 0.0, "a lone clump started moving "
                  "(v %g, w %g): its pebbles interacted", sc_norm(v), sc_norm(om));
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* A clump's pebbles stay where they were given: probe balls touching each pebble of an
 * oblique two-pebble clump by 1e-4 m report that overlap. The body frame is the principal
 * frame, so the pebbles are stored in body coordinates and placed again from the centre and
 * the orientation: a wrong orientation moves them. */
static void check_pebbles_in_place(double R, double r, double d)
{
    const double g[3] = {0, 0, 0}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 0.0, 0.0, 0.0));
    const double u[3] = {1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
    const double np[3] = {2.0 / 3.0, 1.0 / 3.0, -2.0 / 3.0}; /* unit, normal to u */
    const double c1[3] = {0.011, -0.023, 0.037}, rp = 0.002, ov = 1e-4;
    double pp[6], pr[2] = {R, r}, probe[6], prr[2] = {rp, rp};
    for (int k = 0; k < 3; ++k) {
        pp[k] = c1[k], pp[3 + k] = c1[k] + d * u[k];
        probe[k] = c1[k] - (R + rp - ov) * np[k];         /* beside pebble 0, off the axis */
        probe[3 + k] = pp[3 + k] + (r + rp - ov) * np[k]; /* beside pebble 1, other side */
    }
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, probe, prr, NULL));
    adem_integrator *it = sc_integrator(w, 1e-7, 0.0);
    double dc;
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc)); /* force evaluation, no motion */
    adem_contact_info ci[4];
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, ci, 4, &n));
    ck_assert_msg(n == 2, "R %g r %g: %zu contacts, want one per probe", R, r, n);
    for (size_t k = 0; k < n; ++k)
        /* positions are exact up to rounding (1e-17 m) of a rotation and its inverse: the
         * 1e-4 m overlap to 1e-8 relative */
        ADEM_ASSERT_REL(ci[k].overlap, ov, 1e-8, "probe overlap: the pebble is where given");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}

START_TEST(test_pebbles_stay_in_place)
{
    check_pebbles_in_place(0.01, 0.01, 0.012);
    check_pebbles_in_place(0.01, 0.006, 0.011);
    check_pebbles_in_place(0.01, 0.0099999, 0.012);
}
END_TEST

Suite *clump_mass_suite(void)
{
    Suite *s = suite_create("clump_mass");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"lens_reference", test_lens_reference_self_check},
        {"two_equal_pebbles", test_two_equal_pebbles},
        {"two_unequal_pebbles", test_two_unequal_pebbles},
        {"non_overlapping_exact", test_non_overlapping_exact},
        {"pebbles_never_contact", test_pebbles_never_contact},
        {"pebbles_stay_in_place", test_pebbles_stay_in_place},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
