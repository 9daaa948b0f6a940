/* A loading protocol of one's own on the wheel tracking model: the wheel stands at the centre of
 * the section, loads it for a while (creep), then nearly unloads (recovery), and the axle's
 * height is printed as it goes. Everything is public API: the test builds the model
 * (adem_wheel_tracking_create), its world and wheel are handed out (adem_wheel_tracking_parts_get),
 * and the protocol is a loop of integrator runs and wheel calls.
 *
 *   adem-wheel-custom [--lambda L] [--load N] [--out FILE.csv]    (--help)
 */
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(call)                                                                                \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "adem-wheel-custom: %s failed: %s (%s)\n", #call,                      \
                    adem_status_name(st_), adem_last_error());                                     \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

int main(int argc, char **argv)
{
    double lambda = 100.0, load = 765.0;
    const char *out = "wheel_custom.csv";
    static const struct option opts[] = {{"lambda", required_argument, 0, 'l'},
                                         {"load", required_argument, 0, 'f'},
                                         {"out", required_argument, 0, 'o'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o, bad = 0, help = 0;
    while (!bad && !help && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 'l')
            bad = ex_parse_double("adem-wheel-custom", "lambda", optarg, 1.0, 1e6, &lambda);
        else if (o == 'f')
            bad = ex_parse_double("adem-wheel-custom", "load", optarg, 1e-3, 1e6, &load);
        else if (o == 'o')
            out = optarg;
        else if (o == 'h')
            help = 1;
        else
            bad = 1;
    }
    if (!bad && !help && optind < argc) {
        fprintf(stderr, "adem-wheel-custom: unexpected argument '%s'\n", argv[optind]);
        bad = 1;
    }
    if (bad || help) {
        fprintf(bad ? stderr : stdout,
                "Usage: adem-wheel-custom [--lambda L] [--load N per 50 mm] [--out FILE.csv]\n"
                "A standing wheel on the central section: 0.5 lab s of creep under the load,\n"
                "then 0.5 lab s of recovery at 1 %% of it; prints the axle height.\n\n"
                "  --lambda L    time scaling (default 100)\n"
                "  --load N      wheel load, N per 50 mm of width (default 765)\n"
                "  --out FILE    CSV of the axle height (default wheel_custom.csv)\n"
                "  -h, --help    this text\n");
        return bad ? 2 : 0;
    }
    adem_wheel_tracking_def d;
    adem_wheel_tracking_def_init(&d);
    d.lambda = lambda;
    d.threads = 2;
    d.wheel.load = load;
    d.wheel.travel = 1e-6; /* a wheel that stays at the centre */
    adem_wheel_tracking *wt;
    CHECK(adem_wheel_tracking_create(&wt, &d));
    adem_world *w;
    adem_fixture *wheel;
    adem_integrator *it = NULL;
    CHECK(adem_wheel_tracking_parts_get(&w, &wheel, NULL, wt));
    adem_wheel_tracking_info info;
    CHECK(adem_wheel_tracking_info_get(&info, wt));
    /* the test's integrator is its own: make one of ours with the same step and plane mode */
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = info.dt, id.local_damping = d.local_damping, id.plane_axis = 1, id.safety = d.safety;
    id.density_scaling = ADEM_DENSITY_SCALING_RAISE;
    CHECK(adem_integrator_create(&it, w, &id));
    FILE *f = fopen(out, "w");
    if (!f) {
        perror(out);
        return 1;
    }
    fprintf(f, "lab_time_s,stage,load_N,axle_height_mm\n");
    const double stage_lab = 0.5; /* lab seconds */
    const int64_t n = (int64_t)(stage_lab / lambda / info.dt);
    double z0 = 0.0;
    for (int stage = 0; stage < 2; ++stage) {
        if (stage == 1) CHECK(adem_fixture_wheel_load_set(wheel, 0.01 * info.wheel_load));
        for (int k = 0; k < 20; ++k) {
            CHECK(adem_integrator_run_steps(it, n / 20, NULL, NULL));
            adem_world_stats ws;
            adem_wheel_state s;
            CHECK(adem_world_get_stats(w, &ws));
            CHECK(adem_fixture_wheel_state_get(&s, wheel));
            if (stage == 0 && k == 0) z0 = s.position[2];
            fprintf(f, "%.5f,%s,%.4f,%.6f\n", ws.time * lambda, stage ? "recovery" : "creep",
                    s.load, 1e3 * s.position[2]);
            printf("lab %.3f s  %-8s  load %7.3f N  axle %+.4f mm from the start of loading\n",
                   ws.time * lambda, stage ? "recovery" : "creep", s.load,
                   1e3 * (s.position[2] - z0));
        }
    }
    fclose(f);
    printf("wrote %s\n", out);
    adem_integrator_destroy(it);
    adem_wheel_tracking_destroy(wt);
    return 0;
}
