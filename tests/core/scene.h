/* Small scene builders shared by the engine suites (world, contact, integrate, fixture).
 * Everything is static inline so that a suite that uses only part of it stays warning-free.
 * Each helper fails the current Check test with the library's message on error. */
#ifndef ADEM_TEST_SCENE_H
#define ADEM_TEST_SCENE_H

#include "testutil.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

static const double SC_PI = 3.14159265358979323846;

/* Prints a measured figure when ADEM_TEST_VERBOSE is set (the figures quoted in reviews). */
static inline void sc_note(const char *fmt, ...)
{
    if (!getenv("ADEM_TEST_VERBOSE")) return;
    va_list ap;
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    putchar('\n');
    fflush(stdout);
}

/* A world over [lo, hi] with gravity g, no periodic axes, one thread (the figures of the
 * validation tests do not depend on the thread count, and one thread keeps them cheap). */
static inline adem_world *sc_world(const double g[3], const double lo[3], const double hi[3])
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int d = 0; d < 3; ++d) {
        wd.gravity[d] = g[d];
        wd.lo[d] = lo[d];
        wd.hi[d] = hi[d];
    }
    wd.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    return w;
}

static inline int32_t sc_material(adem_world *w, double density)
{
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = density;
    int32_t id = -1;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &id));
    return id;
}

/* Linear model in CONTACT mode with the given stiffnesses, friction and damping ratio. */
static inline adem_contact_model *sc_linear(double kn, double ks, double mu, double zeta)
{
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = kn;
    ld.ks = ks;
    ld.friction = mu;
    ld.damping = zeta;
    adem_contact_model *m = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&m, &ld));
    return m;
}

/* Assigns `m` to the pair (a, b) and destroys the handle (the world keeps a copy). */
static inline void sc_assign(adem_world *w, int32_t a, int32_t b, adem_contact_model *m)
{
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, a, b, m));
    adem_contact_model_destroy(m);
}

static inline adem_integrator *sc_integrator(adem_world *w, double dt, double alpha)
{
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = dt;
    id.local_damping = alpha;
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    return it;
}

static inline void sc_get3(const adem_world *w, adem_state_field f, int64_t id, double out[3])
{
    ADEM_OK_OR_FAIL(adem_world_get_state(w, f, id, 1, out, 3));
}

static inline void sc_set3(adem_world *w, adem_state_field f, int64_t id, const double v[3])
{
    ADEM_OK_OR_FAIL(adem_world_set_state(w, f, id, 1, v));
}

static inline double sc_mass(const adem_world *w, int64_t id)
{
    double m = 0.0;
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_MASS, id, 1, &m, 1));
    return m;
}

static inline adem_world_stats sc_stats(const adem_world *w)
{
    adem_world_stats st;
    ADEM_OK_OR_FAIL(adem_world_get_stats(w, &st));
    return st;
}

/* Total mechanical energy of a world (J): kinetic + gravity + elastic. */
static inline double sc_energy(const adem_world *w)
{
    adem_world_stats st = sc_stats(w);
    return st.ke_trans + st.ke_rot + st.pe_gravity + st.pe_elastic;
}

/* Uniform random number in [0, 1) from a 64-bit LCG state (reproducible across platforms). */
static inline double sc_rand(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

static inline double sc_dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline double sc_norm(const double *a) { return sqrt(sc_dot(a, a)); }

/* 125 balls (radii 8-9.5 mm, 2650 kg/m3) on a 5 x 5 x 5 lattice in a 0.1 m box under gravity,
 * random velocities up to 0.3 m/s, linear springs k_n = kn without shear, damping or friction
 * (an undamped pack for energy tests). *tc (if not NULL): the contact time of the lightest
 * possible pair, pi / sqrt(kn / (m_min / 2)). *boxp (if not NULL): the box. */
static inline adem_world *sc_bouncing_pack_box(uint64_t seed, double kn, double *tc,
                                               adem_fixture **boxp)
{
    const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {0.1, 0.1, 0.1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(kn, 0.0, 0.0, 0.0));
    adem_fixture *box = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, lo, hi, m));
    if (boxp) *boxp = box;
    double p[375], r[125], v[375];
    for (int k = 0; k < 125; ++k) {
        p[3 * k] = 0.01 + 0.02 * (k % 5), p[3 * k + 1] = 0.01 + 0.02 * (k / 5 % 5);
        p[3 * k + 2] = 0.01 + 0.02 * (k / 25);
        r[k] = 0.008 + 0.0015 * sc_rand(&seed);
        for (int d = 0; d < 3; ++d) v[3 * k + d] = 0.6 * (sc_rand(&seed) - 0.5);
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 125, p, r, NULL));
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 125, v));
    double mmin = 2650.0 * 4.0 / 3.0 * SC_PI * 0.008 * 0.008 * 0.008;
    if (tc) *tc = SC_PI / sqrt(kn / (0.5 * mmin));
    return w;
}

/* sc_bouncing_pack_box without the box handle (the world owns the box). */
static inline adem_world *sc_bouncing_pack(uint64_t seed, double kn, double *tc)
{
    return sc_bouncing_pack_box(seed, kn, tc, NULL);
}

#endif
