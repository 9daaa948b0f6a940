/* Demo: a pack of balls and two-pebble clumps settling under gravity in a box.
 * Prints the figures of the settled pack: kinetic energy, mean height, contacts, wall load.
 *   adem-settle [--n N] [--threads T] [--time SECONDS]    (--help)
 */
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CHECK(call)                                                                      \
    do {                                                                                 \
        adem_status st_ = (call);                                                        \
        if (st_) {                                                                       \
            fprintf(stderr, "%s failed: %s (%s)\n", #call, adem_status_name(st_),       \
                    adem_last_error());                                                  \
            exit(1);                                                                     \
        }                                                                                \
    } while (0)

typedef struct progress {
    int64_t every;
    double t_end;
} progress;

static int report(adem_world *w, int64_t step, double t, void *user)
{
    const progress *p = user;
    if (step % p->every) return 0;
    adem_world_stats s;
    adem_world_get_stats(w, &s);
    fprintf(stderr, "  t = %.4f / %.4f s  KE = %.3e J  contacts = %lld\n", t, p->t_end,
            s.ke_trans + s.ke_rot, (long long)s.contacts);
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "Usage: adem-settle [--n N] [--threads T] [--time S]\n"
               "Balls and two-pebble clumps (every third body) settling under gravity in a\n"
               "30 x 30 mm box: prints the critical step, the step used (0.2 of it), the\n"
               "settled pack's energies and contacts, and the floor load against the weight.\n\n"
               "  --n N        bodies (default 2000; 1e3 is 1000)\n"
               "  --threads T  OpenMP threads (default 0: OpenMP's default)\n"
               "  --time S     simulated time, s (default 0.25)\n"
               "  -h, --help   this text\n");
}

int main(int argc, char **argv)
{
    static const char *prog = "adem-settle";
    int n = 2000, threads = 0;
    double t_end = 0.25;
    static const struct option opts[] = {{"n", required_argument, 0, 'n'},
                                         {"threads", required_argument, 0, 't'},
                                         {"time", required_argument, 0, 'T'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o, bad = 0;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 'h') {
            usage(stdout);
            return 0;
        } else if (o == 'n')
            bad = ex_parse_int32(prog, "n", optarg, 1, 1000000, &n);
        else if (o == 't')
            bad = ex_parse_int32(prog, "threads", optarg, 0, 4096, &threads);
        else if (o == 'T')
            bad = ex_parse_double(prog, "time", optarg, 0.0, 100.0, &t_end);
        else
            bad = 1;
    }
    if (!bad && optind < argc) {
        fprintf(stderr, "%s: unexpected argument '%s'\n", prog, argv[optind]);
        bad = 1;
    }
    if (bad) {
        usage(stderr);
        return 2;
    }
    const double R = 1e-3, L = 0.03;
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.threads = threads;
    for (int d = 0; d < 3; ++d) wd.lo[d] = 0, wd.hi[d] = L;
    wd.hi[2] = 0.2;
    adem_world *w;
    CHECK(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = 2650;
    int32_t grain;
    CHECK(adem_world_add_material(w, &md, &grain));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = 1e5, ld.ks = 1e5 * 2.0 / 7.0, ld.friction = 0.5;
    ld.damping_mode = ADEM_DAMPING_RESTITUTION, ld.damping = 0.5;
    adem_contact_model *lin;
    CHECK(adem_contact_model_linear_create(&lin, &ld));
    CHECK(adem_world_set_contact_model(w, grain, grain, lin));
    adem_contact_model_destroy(lin);
    adem_fixture *box;
    double lo[3] = {0, 0, 0}, hi[3] = {L, L, 0.2};
    CHECK(adem_fixture_box_create(&box, w, lo, hi, grain));

    /* a loose lattice: every third site a two-pebble clump, otherwise a ball */
    int per = (int)(L / (3.2 * R));
    int placed = 0, clumps = 0;
    for (int k = 0; placed < n; ++k) {
        int ix = k % per, iy = (k / per) % per, iz = k / (per * per);
        double c[3] = {(ix + 0.5) * L / per, (iy + 0.5) * L / per, 2 * R + iz * 3.2 * R};
        if (k % 3 == 0) {
            double pp[6] = {c[0] - 0.5 * R, c[1], c[2], c[0] + 0.5 * R, c[1], c[2]};
            double pr[2] = {R, R};
            adem_clump_def cd;
            adem_clump_def_init(&cd);
            cd.material = grain, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;
            CHECK(adem_world_add_clump(w, &cd, NULL));
            ++clumps;
        } else {
            CHECK(adem_world_add_ball(w, grain, c, R * (0.8 + 0.2 * ((k * 7919) % 11) / 10.0), NULL));
        }
        ++placed;
    }
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.safety = 0.2;
    adem_integrator *it;
    CHECK(adem_integrator_create(&it, w, &id));
    double dtc;
    CHECK(adem_integrator_critical_dt(it, &dtc));
    /* the step it runs with: the safety factor times the estimate, fixed for the run (the
     * automatic step would be the same: auto_dt_interval 0 estimates it once) */
    CHECK(adem_integrator_set_dt(it, id.safety * dtc));
    printf("settle: %d bodies (%d clumps of 2 pebbles), box %.0f x %.0f mm, critical dt %.3e s, "
           "dt %.3e s (%.1f x critical)\n",
           placed, clumps, L * 1e3, L * 1e3, dtc, adem_integrator_dt(it), id.safety);
    progress pr = {.every = 20000, .t_end = t_end};
    clock_t c0 = clock();
    CHECK(adem_integrator_run_until(it, t_end, report, &pr));
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    adem_world_stats s;
    CHECK(adem_world_get_stats(w, &s));
    double zsum = 0;
    double *pos = malloc(3 * sizeof(double) * (size_t)s.bodies);
    CHECK(adem_world_get_state(w, ADEM_STATE_POSITION, 0, s.bodies, pos, 3 * (size_t)s.bodies));
    for (int64_t b = 0; b < s.bodies; ++b) zsum += pos[3 * b + 2];
    free(pos);
    double floor_f[3];
    CHECK(adem_fixture_wall_force(box, 4, floor_f));
    double weight = 0;
    double *mass = malloc(sizeof(double) * (size_t)s.bodies);
    CHECK(adem_world_get_state(w, ADEM_STATE_MASS, 0, s.bodies, mass, (size_t)s.bodies));
    for (int64_t b = 0; b < s.bodies; ++b) weight += mass[b] * 9.81;
    free(mass);
    printf("steps=%lld dt=%.3e s time=%.4f s cpu=%.2f s\n", (long long)s.steps, s.dt_last, s.time, cpu);
    printf("ke_trans=%.4e J ke_rot=%.4e J mean_z=%.3f mm contacts=%lld wall_contacts=%lld rebuilds=%lld\n",
           s.ke_trans, s.ke_rot, 1e3 * zsum / s.bodies, (long long)s.contacts,
           (long long)s.wall_contacts, (long long)s.rebuilds);
    printf("floor load %.5f N, weight of the pack %.5f N (ratio %.4f)\n", -floor_f[2], weight,
           -floor_f[2] / weight);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return 0;
}
