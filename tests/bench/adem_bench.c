/* adem-bench: libasphaltdem on the two scenes of the peer benchmark (shared/peers).
 *
 *   adem-bench --scene settle|dense --n 10000|100000 [--steps S] [--threads T]
 *              [--inputs DIR] [--reps R] [--quiet]
 *
 * Reads DIR/A_N.xyz (settle) or DIR/B_N.xyz (dense): first line "# N Lx Ly Lz" (walls at 0 and
 * L), then "x y z vx vy vz" per sphere, SI. The physics is that of shared/peers/params.py:
 * R = 1 mm, rho = 2650, linear law kn = 1e5 N/m, ks = 2/7 kn, mu = 0.5, restitution 0.5 for
 * pairs and walls (c_n = 2 zeta sqrt(m_eff kn), m_eff = m/2 pair, m wall), attractive normal
 * force kept (clip_attraction = 0, as LAMMPS), gravity 9.81 m/s2 along -z, dt = 1e-6 s,
 * skin 0.2 mm, a box of six walls at 0 and L.
 *
 * Timed: adem_integrator_run_steps() only. Reading, set-up, the first neighbour build and the
 * first force evaluation (done by adem_integrator_critical_dt() before the clock starts) are
 * excluded, as LAMMPS's "Loop time" excludes its setup.
 *
 * Before the scene it measures the normal damping coefficient that the library really applies
 * (a two-ball and a ball-wall probe world, force at the set-up evaluation) and checks it against
 * params.py's CN_PP = 0.321023 and CN_PW = 0.453995 N s/m; a mismatch is an error (exit 3).
 *
 * Prints exactly one line per run on stdout:
 *   scene=dense n=10000 steps=5000 threads=1 seconds=... particle_steps_per_s=...
 *   contacts_per_particle=... ke=... ke_rot=... mean_z=...
 * contacts_per_particle = 2 x (sphere-sphere contacts with overlap > 0) / N (walls excluded, as
 * LAMMPS compute contact/atom); ke = translational kinetic energy (J); mean_z in m. Details
 * (set-up time, rebuilds, neighbour pairs, wall contacts) go to stderr unless --quiet; the CPU
 * time of the run loop (process CPU clock, all threads) always goes to stderr as
 * "adem-bench: cpu_seconds=... cpu_use=...%": with other load on the machine, cpu_use of a
 * 1-thread run drops below 100 % and the wall-clock figure is inflated.
 * With --reps R the scene is re-read and re-run R times (one line each).
 *
 * With --interleave K (Linux; T = --threads >= 2) it measures thread scaling on a host whose
 * speed drifts from minute to minute (a shared cloud machine): one world per CPU of the
 * process, run by one thread pinned to that CPU, and one world run by T threads, all from
 * the same initial state, take turns in blocks of K steps (the order of the turns rotating
 * from block to block) until each has made S steps. They follow the same trajectory, bit for
 * bit (checked at the end: their state hashes must be equal), so each block of every world
 * meets the same physics and the same neighbour rebuilds, within seconds of the others.
 * Prints one line on stdout:
 *   interleave: scene=... n=... steps=... block=K threads=T cpuK_1t=<rate>... rate_T=<rate>
 *   speedup=rate_T/max(cpu rates) capacity=sum/max efficiency=speedup/capacity hash=equal
 * (rates in particle-steps/s; capacity: what perfect balance over these CPUs would give).
 */
#define _GNU_SOURCE /* sched_setaffinity (--interleave) */
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#if defined(__linux__)
#include <sched.h>
#define BENCH_AFFINITY 1
#endif

#ifndef ADEM_BENCH_INPUTS
#define ADEM_BENCH_INPUTS "../shared/peers/inputs"
#endif

/* params.py */
#define P_R 1.0e-3
#define P_RHO 2650.0
#define P_KN 1.0e5
#define P_KT (2.0 / 7.0 * P_KN)
#define P_MU 0.5
#define P_E 0.5
#define P_G 9.81
#define P_DT 1.0e-6
#define P_SKIN 0.2e-3
#define P_CN_PP 0.321023 /* params.py, printed with 6 digits */
#define P_CN_PW 0.453995

#define CHECK(call)                                                                       \
    do {                                                                                  \
        adem_status st_ = (call);                                                         \
        if (st_) {                                                                        \
            fprintf(stderr, "adem-bench: %s failed: %s (%s)\n", #call,                    \
                    adem_status_name(st_), adem_last_error());                            \
            exit(1);                                                                      \
        }                                                                                 \
    } while (0)

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static double now_s(void) { return clock_s(CLOCK_MONOTONIC); }
static double cpu_s(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

typedef struct scene {
    size_t n;
    double L[3];
    double *pos, *vel; /* 3n each */
} scene;

static int read_scene(const char *path, scene *sc)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "adem-bench: cannot open %s\n", path);
        return -1;
    }
    long long n = 0;
    if (fscanf(f, " # %lld %lf %lf %lf", &n, &sc->L[0], &sc->L[1], &sc->L[2]) != 4 || n <= 0) {
        fprintf(stderr, "adem-bench: %s: first line must be '# N Lx Ly Lz'\n", path);
        fclose(f);
        return -1;
    }
    sc->n = (size_t)n;
    sc->pos = malloc(3 * sc->n * sizeof(double));
    sc->vel = malloc(3 * sc->n * sizeof(double));
    if (!sc->pos || !sc->vel) {
        fprintf(stderr, "adem-bench: out of memory for %lld spheres\n", n);
        fclose(f);
        return -1;
    }
    for (size_t i = 0; i < sc->n; ++i) {
        double *x = sc->pos + 3 * i, *v = sc->vel + 3 * i;
        if (fscanf(f, "%lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &v[0], &v[1], &v[2]) !=
            6) {
            fprintf(stderr, "adem-bench: %s: line %zu is not 'x y z vx vy vz'\n", path, i + 2);
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return 0;
}

/* A world with the benchmark's material, contact model and box [0, L]. */
static adem_world *make_world(const double L[3], int threads, adem_fixture **box)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[0] = 0.0, wd.gravity[1] = 0.0, wd.gravity[2] = -P_G;
    for (int d = 0; d < 3; ++d) wd.lo[d] = 0.0, wd.hi[d] = L[d];
    wd.threads = threads;
    wd.skin = P_SKIN;
    adem_world *w;
    CHECK(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = P_RHO;
    md.name = "glass";
    int32_t mat;
    CHECK(adem_world_add_material(w, &md, &mat));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.stiffness_mode = ADEM_STIFFNESS_CONTACT;
    ld.kn = P_KN;
    ld.ks = P_KT;
    ld.friction = P_MU;
    ld.damping_mode = ADEM_DAMPING_RESTITUTION;
    ld.damping = P_E;
    ld.clip_attraction = 0;
    adem_contact_model *lin;
    CHECK(adem_contact_model_linear_create(&lin, &ld));
    CHECK(adem_world_set_contact_model(w, mat, mat, lin)); /* pairs and walls (same material) */
    adem_contact_model_destroy(lin);
    double lo[3] = {0, 0, 0};
    CHECK(adem_fixture_box_create(box, w, lo, L, mat));
    return w;
}

static adem_integrator *make_integrator(adem_world *w)
{
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = P_DT;
    adem_integrator *it;
    CHECK(adem_integrator_create(&it, w, &id));
    return it;
}

/* Measures the normal damping coefficient the library applies: a probe world without gravity,
 * balls overlapping by `delta` and approaching at `vn`; force at the set-up evaluation
 * F = kn delta + c_n vn  ->  c_n = (F - kn delta) / vn. */
static double probe_cn(int wall)
{
    const double L[3] = {0.02, 0.02, 0.02}, delta = 1e-6, vn = 0.1;
    adem_fixture *box;
    adem_world *w = make_world(L, 1, &box);
    double g0[3] = {0, 0, 0};
    CHECK(adem_world_set_gravity(w, g0));
    double F;
    if (wall) {
        /* one ball touching the floor (z = 0) */
        double x[3] = {0.01, 0.01, P_R - delta}, v[3] = {0, 0, -vn};
        CHECK(adem_world_add_ball(w, 0, x, P_R, NULL));
        CHECK(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 1, v));
        adem_integrator *it = make_integrator(w);
        double dtc;
        CHECK(adem_integrator_critical_dt(it, &dtc));
        double f[3];
        CHECK(adem_world_get_state(w, ADEM_STATE_FORCE, 0, 1, f, 3));
        F = f[2];
        adem_integrator_destroy(it);
    } else {
        /* two balls along x, each approaching at vn / 2 */
        double x[6] = {0.01 - P_R + 0.5 * delta, 0.01, 0.01, 0.01 + P_R - 0.5 * delta, 0.01, 0.01};
        double v[6] = {0.5 * vn, 0, 0, -0.5 * vn, 0, 0};
        double r[2] = {P_R, P_R};
        CHECK(adem_world_add_balls(w, 0, 2, x, r, NULL));
        CHECK(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 2, v));
        adem_integrator *it = make_integrator(w);
        double dtc;
        CHECK(adem_integrator_critical_dt(it, &dtc));
        double f[6];
        CHECK(adem_world_get_state(w, ADEM_STATE_FORCE, 0, 2, f, 6));
        F = f[3]; /* on the right ball, +x */
        adem_integrator_destroy(it);
    }
    adem_world_destroy(w);
    return (F - P_KN * delta) / vn;
}

static int check_damping(int quiet)
{
    double cpp = probe_cn(0), cpw = probe_cn(1);
    double m = 4.0 / 3.0 * 3.14159265358979323846 * P_R * P_R * P_R * P_RHO;
    double le = log(P_E), zeta = -le / sqrt(3.14159265358979323846 * 3.14159265358979323846 + le * le);
    double epp = 2.0 * zeta * sqrt(0.5 * m * P_KN), epw = 2.0 * zeta * sqrt(m * P_KN);
    int ok = fabs(cpp - P_CN_PP) < 1e-6 && fabs(cpw - P_CN_PW) < 1e-6;
    if (!quiet || !ok)
        fprintf(stderr,
                "adem-bench: measured c_n pair %.6f N s/m (params.py %.6f, formula %.7f), "
                "wall %.6f N s/m (params.py %.6f, formula %.7f)%s\n",
                cpp, P_CN_PP, epp, cpw, P_CN_PW, epw, ok ? "" : "  MISMATCH");
    return ok;
}

/* A world with scene sc on `threads` threads, set up (first neighbour build and forces). */
static adem_world *scene_world(const scene *sc, int threads, adem_integrator **it,
                               int64_t *first, double *dtc)
{
    adem_fixture *box;
    adem_world *w = make_world(sc->L, threads, &box);
    double *rad = malloc(sc->n * sizeof(double));
    if (!rad) exit(1);
    for (size_t i = 0; i < sc->n; ++i) rad[i] = P_R;
    CHECK(adem_world_add_balls(w, 0, sc->n, sc->pos, rad, first));
    CHECK(adem_world_set_state(w, ADEM_STATE_VELOCITY, *first, (int64_t)sc->n, sc->vel));
    free(rad);
    *it = make_integrator(w);
    CHECK(adem_integrator_critical_dt(*it, dtc));
    return w;
}

#ifdef BENCH_AFFINITY
/* --interleave: see the header. */
static int interleave(const scene *sc, const char *scene_name, long long n, long long steps,
                      int threads, long long block)
{
    cpu_set_t all;
    if (sched_getaffinity(0, sizeof all, &all)) {
        perror("adem-bench: sched_getaffinity");
        return 1;
    }
    int cpus[CPU_SETSIZE], ncpu = 0;
    for (int c = 0; c < CPU_SETSIZE; ++c)
        if (CPU_ISSET(c, &all)) cpus[ncpu++] = c;
    int nw = ncpu + 1; /* one world per CPU (1 thread), then the T-thread world */
    adem_world **w = calloc((size_t)nw, sizeof *w);
    adem_integrator **it = calloc((size_t)nw, sizeof *it);
    double *secs = calloc((size_t)nw, sizeof *secs);
    if (!w || !it || !secs) return 1;
    /* the T-thread world first, with every CPU allowed: its team's threads are made now */
    int64_t first;
    double dtc;
    w[ncpu] = scene_world(sc, threads, &it[ncpu], &first, &dtc);
    for (int k = 0; k < ncpu; ++k) w[k] = scene_world(sc, 1, &it[k], &first, &dtc);
    for (long long done = 0, b = 0; done < steps; done += block, ++b) {
        long long m = steps - done < block ? steps - done : block;
        for (int q = 0; q < nw; ++q) {
            /* rotate the order of the turns, and reverse it every other block */
            int k = (int)((b % 2 ? nw - 1 - q : q) + b / 2) % nw;
            cpu_set_t one;
            CPU_ZERO(&one);
            if (k < ncpu) CPU_SET(cpus[k], &one);
            if (sched_setaffinity(0, sizeof all, k < ncpu ? &one : &all)) {
                perror("adem-bench: sched_setaffinity");
                return 1;
            }
            double t0 = now_s();
            CHECK(adem_integrator_run_steps(it[k], m, NULL, NULL));
            secs[k] += now_s() - t0;
        }
    }
    sched_setaffinity(0, sizeof all, &all);
    uint64_t h = adem_world_state_hash(w[0]);
    int equal = 1;
    for (int k = 1; k < nw; ++k) equal &= adem_world_state_hash(w[k]) == h;
    double best = 0.0, sum = 0.0, ps = (double)n * (double)steps;
    printf("interleave: scene=%s n=%lld steps=%lld block=%lld threads=%d", scene_name, n, steps,
           block, threads);
    for (int k = 0; k < ncpu; ++k) {
        double r = ps / secs[k];
        printf(" cpu%d_1t=%.4e", cpus[k], r);
        best = r > best ? r : best;
        sum += r;
    }
    double rt = ps / secs[ncpu];
    printf(" rate_%d=%.4e speedup=%.3f capacity=%.3f efficiency=%.3f hash=%s\n", threads, rt,
           rt / best, sum / best, (rt / best) / (sum / best), equal ? "equal" : "DIFFERENT");
    for (int k = 0; k < nw; ++k) adem_integrator_destroy(it[k]), adem_world_destroy(w[k]);
    free(w), free(it), free(secs);
    return equal ? 0 : 4;
}
#endif

static void usage(FILE *f, const char *argv0)
{
    fprintf(f,
            "usage: %s --scene settle|dense --n N [--steps S] [--threads T] [--inputs DIR]\n"
            "          [--reps R] [--quiet] [--interleave K]\n"
            "  defaults: steps as the peers (settle 20000 @10k / 3000 @100k, dense 5000 @10k /\n"
            "  1000 @100k), threads 1, inputs %s\n",
            argv0, ADEM_BENCH_INPUTS);
}

int main(int argc, char **argv)
{
    const char *scene_name = "settle", *inputs = ADEM_BENCH_INPUTS;
    long long n = 10000, steps = -1;
    int threads = 1, reps = 1, quiet = 0;
    long long block = 0;
    static const char *prog = "adem-bench";
    static const struct option opts[] = {{"scene", required_argument, 0, 's'},
                                         {"n", required_argument, 0, 'n'},
                                         {"steps", required_argument, 0, 'S'},
                                         {"threads", required_argument, 0, 't'},
                                         {"inputs", required_argument, 0, 'i'},
                                         {"reps", required_argument, 0, 'r'},
                                         {"interleave", required_argument, 0, 'I'},
                                         {"quiet", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o, bad = 0;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (o) {
        case 'h':
            usage(stdout, argv[0]);
            return 0;
        case 's':
            scene_name = optarg;
            break;
        case 'n':
            bad = ex_parse_int(prog, "n", optarg, 1, 100000000, &n);
            break;
        case 'S':
            bad = ex_parse_int(prog, "steps", optarg, 0, 1000000000, &steps);
            break;
        case 't':
            bad = ex_parse_int32(prog, "threads", optarg, 1, 4096, &threads);
            break;
        case 'i':
            inputs = optarg;
            break;
        case 'r':
            bad = ex_parse_int32(prog, "reps", optarg, 1, 1000000, &reps);
            break;
        case 'I':
            bad = ex_parse_int(prog, "interleave", optarg, 0, 1000000000, &block);
            break;
        case 'q':
            quiet = 1;
            break;
        default:
            bad = 1;
        }
    }
    if (bad || optind < argc) {
        usage(stderr, argv[0]);
        return 2;
    }
    char letter;
    if (!strcmp(scene_name, "settle") || !strcmp(scene_name, "A")) scene_name = "settle", letter = 'A';
    else if (!strcmp(scene_name, "dense") || !strcmp(scene_name, "B")) scene_name = "dense", letter = 'B';
    else {
        usage(stderr, argv[0]);
        return 2;
    }
    if (n <= 0 || threads < 1 || reps < 1 || block < 0 || (block > 0 && threads < 2)) {
        usage(stderr, argv[0]);
        return 2;
    }
    if (steps < 0) {
        if (letter == 'A') steps = n >= 100000 ? 3000 : 20000;
        else steps = n >= 100000 ? 1000 : 5000;
    }
    if (!check_damping(quiet)) return 3;

    char path[4096];
    snprintf(path, sizeof path, "%s/%c_%lld.xyz", inputs, letter, n);
    if (block > 0) {
#ifdef BENCH_AFFINITY
        scene sc;
        if (read_scene(path, &sc)) return 1;
        int rc = interleave(&sc, scene_name, n, steps, threads, block);
        free(sc.pos), free(sc.vel);
        return rc;
#else
        fprintf(stderr, "adem-bench: --interleave needs Linux (CPU affinity)\n");
        return 2;
#endif
    }
    for (int rep = 0; rep < reps; ++rep) {
        double t0 = now_s();
        scene sc;
        if (read_scene(path, &sc)) return 1;
        if ((long long)sc.n != n) {
            fprintf(stderr, "adem-bench: %s holds %zu spheres, not %lld\n", path, sc.n, n);
            return 1;
        }
        double t_read = now_s() - t0;
        t0 = now_s();
        /* set-up outside the clock: first neighbour build and force evaluation */
        int64_t first;
        adem_integrator *it;
        double dtc;
        adem_world *w = scene_world(&sc, threads, &it, &first, &dtc);
        adem_world_stats s0;
        CHECK(adem_world_get_stats(w, &s0));
        double t_setup = now_s() - t0;

        double c0 = cpu_s();
        CHECK(adem_world_reset_timings(w));
        t0 = now_s();
        CHECK(adem_integrator_run_steps(it, steps, NULL, NULL));
        double secs = now_s() - t0;
        double cpu = cpu_s() - c0;

        adem_world_stats s;
        CHECK(adem_world_get_stats(w, &s));
        CHECK(adem_world_get_state(w, ADEM_STATE_POSITION, first, (int64_t)sc.n, sc.pos,
                                   3 * sc.n));
        double zsum = 0.0;
        for (size_t i = 0; i < sc.n; ++i) zsum += sc.pos[3 * i + 2];
        double mean_z = zsum / (double)sc.n;
        double zc = 2.0 * (double)s.contacts / (double)sc.n;
        if (!quiet)
            fprintf(stderr,
                    "adem-bench: %s: read %.2f s, set-up %.3f s (critical dt %.3e s; at step 0: "
                    "ke %.8g J, Z %.4f); run: %lld rebuilds, %lld neighbour pairs, %lld wall "
                    "contacts at the end\n",
                    path, t_read, t_setup, dtc, s0.ke_trans, 2.0 * (double)s0.contacts / sc.n,
                    (long long)(s.rebuilds - s0.rebuilds), (long long)s.neighbour_pairs,
                    (long long)s.wall_contacts);
        adem_world_timings tm;
        CHECK(adem_world_get_timings(w, &tm));
        if (!quiet && tm.total > 0)
            fprintf(stderr,
                    "adem-bench: time of the steps: integrate %.1f %%, neighbour %.1f %%, pair "
                    "%.1f %%, wall %.1f %%, fixture %.1f %%, other %.1f %% (%.2f us/step)\n",
                    100 * tm.integrate / tm.total, 100 * tm.neighbour / tm.total,
                    100 * tm.pair / tm.total, 100 * tm.wall / tm.total,
                    100 * tm.fixture / tm.total,
                    100 * (tm.total - tm.integrate - tm.neighbour - tm.pair - tm.wall -
                           tm.fixture) / tm.total,
                    1e6 * tm.total / (double)tm.steps);
        if (!quiet && tm.busy > 0)
            fprintf(stderr,
                    "adem-bench: threads busy %.1f %% of the steps on average, the busiest "
                    "%.1f %% (imbalance %.1f %%)\n",
                    100 * tm.busy / tm.total, 100 * tm.busy_max / tm.total,
                    100 * (tm.busy_max / tm.busy - 1));
        /* always (also with --quiet): compare_lammps.sh reads it to see contention */
        fprintf(stderr, "adem-bench: cpu_seconds=%.4f cpu_use=%.1f%% (all threads, spin-waits "
                "included; 100%% x threads = no contention)\n", cpu, 100.0 * cpu / secs);
        printf("scene=%s n=%lld steps=%lld threads=%d seconds=%.4f particle_steps_per_s=%.5e "
               "contacts_per_particle=%.4f ke=%.8g ke_rot=%.8g mean_z=%.10g\n",
               scene_name, n, steps, threads, secs, (double)n * (double)steps / secs, zc,
               s.ke_trans, s.ke_rot, mean_z);
        fflush(stdout);
        adem_integrator_destroy(it);
        adem_world_destroy(w);
        free(sc.pos), free(sc.vel);
    }
    return 0;
}
