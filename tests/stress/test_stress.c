/* Stress runs (see meson.build): long, and across the limits of the time step. */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"
#include "world/world_priv.h"

Suite *stress_suite(void);

/* ---- energy of an undamped frictionless pack, long, at three steps ------------------- */

typedef struct elog {
    double e0, worst, first, last;
    int64_t nfirst, nlast, total, every;
} elog;

static int log_e(adem_world *w, int64_t step, double time, void *user)
{
    (void)time;
    elog *l = user;
    if (step % l->every) return 0;
    adem_world_stats st;
    if (adem_world_get_stats(w, &st)) return 1;
    double e = st.ke_trans + st.ke_rot + st.pe_gravity + st.pe_elastic - l->e0;
    l->worst = fmax(l->worst, fabs(e));
    if (step <= l->total / 10) l->first += e, l->nfirst++;
    if (step > l->total - l->total / 10) l->last += e, l->nlast++;
    return 0;
}

/* 125 balls bouncing in a box under gravity, linear springs only: worst |E - E0| and the drift
 * (mean of the last tenth minus mean of the first) over `tcs` contact times at dt = tc / div,
 * relative to the initial kinetic energy. */
static void pack_energy(double div, double tcs, double *worst, double *drift)
{
    double tc;
    adem_world *w = sc_bouncing_pack(7, 1e4, &tc);
    double dt = tc / div;
    adem_integrator *it = sc_integrator(w, dt, 0.0);
    adem_world_stats st0 = sc_stats(w);
    elog l = {0};
    l.e0 = st0.ke_trans + st0.ke_rot + st0.pe_gravity + st0.pe_elastic;
    l.total = (int64_t)(tcs * div);
    l.every = (int64_t)(div / 5); /* five samples per contact time */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, l.total, log_e, &l));
    *worst = l.worst / st0.ke_trans;
    *drift = (l.last / l.nlast - l.first / l.nfirst) / st0.ke_trans;
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}

START_TEST(test_energy_long_and_order)
{
    /* 4000 contact times (the validation suite runs 1000 at tc/100). Between impacts Verlet
     * keeps a shadow energy (an O((w dt)^2) oscillation), but each impact starts mid-step,
     * where the spring force jumps from zero: an O(dt) error per impact, so over a fixed
     * simulated time the energy error falls at least as dt (measured: 2.6x and 4.5x per
     * halving; >= 1.6x is asserted, the worst sample of a chaotic run being noisy) and
     * wanders rather than drifts. Bounds at tc/100 over 4000 contact times: every sample
     * within 1e-3 Ek0 (measured 5.8e-4), first-to-last-tenth drift within 1e-3 Ek0 (5.6e-4). */
    const double divs[3] = {25, 50, 100};
    double worst[3], drift[3];
    for (int k = 0; k < 3; ++k) {
        pack_energy(divs[k], 4000.0, &worst[k], &drift[k]);
        sc_note("energy, dt = tc/%g, 4000 tc: worst |E - E0| %.3e Ek0, drift %.3e Ek0", divs[k],
                worst[k], drift[k]);
    }
    ck_assert_msg(worst[0] / worst[1] > 1.6 && worst[1] / worst[2] > 1.6,
                  "energy error does not fall as dt^2: %.3e, %.3e, %.3e", worst[0], worst[1],
                  worst[2]);
    ck_assert_msg(fabs(drift[2]) < 1e-3, "drift %.3e Ek0 at tc/100", drift[2]);
    ck_assert_msg(worst[2] < 1e-3, "worst error at tc/100 %.3e Ek0", worst[2]);
}
END_TEST

/* ---- across the stability limit ------------------------------------------------------ */

START_TEST(test_time_step_sweep)
{
    /* A pack settled under gravity with damping and friction (20000 steps at the default
     * 0.2 x the estimate), then run at s x the critical step estimate for s from 0.2 to 20. Below the limit the run completes; above it the world
     * reports ADEM_ERR_UNSTABLE (never a NaN state: positions stay finite) and every run at
     * a larger s fails too. Where the limit falls is the estimate's business (sqrt(m / K)
     * with K the summed contact stiffness is conservative by design): s = 0.2 must pass,
     * s = 20 must fail. */
    const double s_list[] = {0.2, 0.5, 0.9, 1.3, 2.0, 3.0, 5.0, 10.0, 20.0};
    const int ns = sizeof s_list / sizeof s_list[0];
    int first_fail = ns;
    for (int q = 0; q < ns; ++q) {
        const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {0.06, 0.06, 0.2};
        adem_world *w = sc_world(g, lo, hi);
        int32_t m = sc_material(w, 2650.0);
        sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.2));
        adem_fixture *box = NULL;
        ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, lo, hi, m));
        uint64_t seed = 3;
        double p[3 * 200], r[200];
        for (int k = 0; k < 200; ++k) {
            p[3 * k] = 0.006 + 0.012 * (k % 5) + 0.001 * sc_rand(&seed);
            p[3 * k + 1] = 0.006 + 0.012 * (k / 5 % 5) + 0.001 * sc_rand(&seed);
            p[3 * k + 2] = 0.006 + 0.0115 * (k / 25);
            r[k] = 0.005 + 0.0008 * sc_rand(&seed);
        }
        ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 200, p, r, NULL));
        adem_integrator_def id;
        adem_integrator_def_init(&id);
        adem_integrator *it = NULL;
        ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
        /* the estimate with the pack settled (contacts formed): a first run at 0.2 x */
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 20000, NULL, NULL));
        double dtc;
        ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dtc));
        ADEM_OK_OR_FAIL(adem_integrator_set_dt(it, s_list[q] * dtc));
        adem_status st = adem_integrator_run_steps(it, 20000, NULL, NULL);
        double x[600];
        ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_POSITION, 0, 200, x, 600));
        int finite = 1;
        for (int k = 0; k < 600; ++k) finite &= isfinite(x[k]);
        sc_note("dt sweep: safety %.1f -> %s", s_list[q], adem_status_name(st));
        ck_assert_msg(finite, "safety %.1f left a non-finite position", s_list[q]);
        ck_assert_msg(st == ADEM_OK || st == ADEM_ERR_UNSTABLE, "safety %.1f: %s (%s)",
                      s_list[q], adem_status_name(st), adem_last_error());
        if (st == ADEM_ERR_UNSTABLE) {
            ck_assert(strlen(adem_last_error()) > 20); /* names step, body and cause */
            if (first_fail == ns) first_fail = q;
        } else {
            ck_assert_msg(first_fail == ns, "safety %.1f passes after %.1f failed", s_list[q],
                          s_list[first_fail]);
        }
        adem_integrator_destroy(it);
        adem_world_destroy(w);
    }
    ck_assert_msg(first_fail > 0, "the smallest step (safety 0.2) was unstable");
    ck_assert_msg(first_fail < ns, "even 20 x the critical step ran stably");
}
END_TEST

/* ---- a long compressed run, bit-identical for any thread count ----------------------- */

static uint64_t compressed_run(int threads, double skew, int64_t *contacts)
{
    const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {0.05, 0.05, 0.2};
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int d = 0; d < 3; ++d) wd.gravity[d] = g[d], wd.lo[d] = lo[d], wd.hi[d] = hi[d];
    wd.threads = threads;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    if (skew > 0.0) {
        ADEM_OK_OR_FAIL(adem_split_reset(&w->split, threads));
        w->split.cut[1] = skew;
        w->split.frozen = 1;
    }
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(2e4, 8e3, 0.5, 0.3));
    adem_fixture *box = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, lo, hi, m));
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.point[2] = 0.06, pd.normal[2] = -1.0, pd.material = m;
    adem_fixture *lid = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&lid, w, &pd));
    uint64_t seed = 12345;
    /* a 10 x 10 x 12 lattice (spacing 4.5 mm) of balls, every 8th site a two-pebble clump */
    enum { NS = 1200 };
    static double p[3 * NS], r[NS];
    int nb = 0;
    for (int k = 0; k < NS; ++k) {
        double x = 0.0025 + 0.0045 * (k % 10) + 0.0004 * sc_rand(&seed);
        double y = 0.0025 + 0.0045 * (k / 10 % 10) + 0.0004 * sc_rand(&seed);
        double z = 0.0025 + 0.0045 * (k / 100);
        if (k % 8 == 3) {
            double pp[6] = {x - 0.0008, y, z, x + 0.0008, y, z}, rr[2] = {0.0012, 0.0012};
            adem_clump_def cd;
            adem_clump_def_init(&cd);
            cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = rr;
            ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
            continue;
        }
        p[3 * nb] = x, p[3 * nb + 1] = y, p[3 * nb + 2] = z;
        r[nb++] = 0.0015 + 0.0006 * sc_rand(&seed);
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, nb, p, r, NULL));
    adem_integrator *it = sc_integrator(w, 5e-6, 0.1);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10000, NULL, NULL));
    /* the lid (6 cm) comes down at 0.5 m/s by 2.5 cm onto the pack, then stops */
    const double vlid[3] = {0, 0, -0.5}, zero[3] = {0, 0, 0};
    ADEM_OK_OR_FAIL(adem_fixture_set_velocity(lid, vlid));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10000, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_fixture_set_velocity(lid, zero));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 4000, NULL, NULL));
    *contacts = sc_stats(w).contacts;
    uint64_t h = adem_world_state_hash(w);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return h;
}

START_TEST(test_long_compressed_determinism)
{
    /* 1050 balls and 150 clumps, 24000 steps: settling, a moving lid, rest; the state hash
     * must be the same for 1, 2 and 3 threads and for 2 threads with fixed 70/30 shares */
    int64_t c1, c2, c3, cs;
    uint64_t h1 = compressed_run(1, 0.0, &c1), h2 = compressed_run(2, 0.0, &c2);
    uint64_t h3 = compressed_run(3, 0.0, &c3), hs = compressed_run(2, 0.7, &cs);
    sc_note("compressed pack: %lld contacts at the end; hashes %016llx %016llx %016llx %016llx",
            (long long)c1, (unsigned long long)h1, (unsigned long long)h2,
            (unsigned long long)h3, (unsigned long long)hs);
    ck_assert_msg(c1 > 1000, "the pack is not compressed (%lld contacts)", (long long)c1);
    ck_assert(h1 == h2 && h1 == h3 && h1 == hs);
    ck_assert(c1 == c2 && c1 == c3 && c1 == cs);
}
END_TEST

Suite *stress_suite(void)
{
    Suite *s = suite_create("stress");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"energy_long_and_order", test_energy_long_and_order},
        {"time_step_sweep", test_time_step_sweep},
        {"long_compressed_determinism", test_long_compressed_determinism},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_set_timeout(tc, 900);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
