/* The virtual wheel tracking test of the study (AC13, 60 C): rut depth curve, dynamic stability
 * and the micromechanics of the aggregate skeleton, on the central longitudinal section of the
 * slab (default) or the slab itself.
 *
 *   adem-wheel-tracking [options]      (--help lists them)
 *
 * Outputs in --out DIR (lengths mm, forces N, angles degrees, times lab minutes): rut.csv,
 * summary.json, aggregates.csv, aggregate_stats.csv (by depth layer and inside/outside the
 * travel), contacts.csv, force_chains.csv, specimen.h5 (the specimen it
 * ran, for --specimen-file; specimen.xdmf beside it opens it in ParaView) and, where /usr/bin/python3 has matplotlib, rut.png,
 * aggregates.png and force_network.png. */
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* Passes of the default run: the full 2520 of the protocol need the cycle jumping of a later
 * release; the first lab minute (42 passes) fits in ~5 minutes on two cores (README). */
#define DEFAULT_PASSES 42

static const double PI_ = 3.14159265358979323846;

#define CHECK(call)                                                                                \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "adem-wheel-tracking: %s failed: %s (%s)\n", #call,                    \
                    adem_status_name(st_), adem_last_error());                                     \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(
        f,
        "Usage: adem-wheel-tracking [options]\n"
        "Virtual wheel tracking test (AC13, 60 C, 765 N rubber wheel at 0.7 MPa, 230 mm travel,\n"
        "42 passes a minute): rut depth, dynamic stability DS and the aggregate skeleton.\n\n"
        "  --specimen section|slab|slice\n"
        "                           the central x-z section as a 2-D sample in plane mode\n"
        "                           (default), the 3-D slab in its mould (slow), or a 3-D\n"
        "                           slice along the path with its stones cut flat, between\n"
        "                           frictionless side walls (experimental)\n"
        "  --slice-thickness T      the slice's thickness, mm (default 10)\n"
        "  --rubber-fit path|centre tune the rubber's 22 mm patch on the frozen surface over\n"
        "                           the whole travel (default) or within half a patch of the\n"
        "                           centre, where the rut gauge reads\n"
        "  --specimen-file FILE     run this specimen (a 3-D specimen, or a plane section such\n"
        "                           as DIR/specimen.h5 of an earlier run) instead of generating\n"
        "  --minutes M              lab minutes to run (default: %d passes, see below)\n"
        "  --passes N               passes to run (overrides --minutes); the study's protocol\n"
        "                           is 60 minutes = 2520 passes\n"
        "  --acceleration A         lambda sqrt(density scale) (default 50: lambda = A)\n"
        "  --lambda L               time scaling (wins over --acceleration)\n"
        "  --density-scale F        density factor f >= 1 (with --acceleration: lambda = A /\n"
        "                           sqrt f)\n"
        "  --safety S               time step as a fraction of the critical one (default 0.5)\n"
        "  --drive constant|crank   constant speed with smooth reversal (default) or the crank\n"
        "  --sliding                the wheel slides instead of rolling\n"
        "  --seed N                 specimen seed (default 1)\n"
        "  --threads N              OpenMP threads (default 2)\n"
        "  --burgers FILE           contact parameters written by adem-creep-calibration\n"
        "                           (PREFIX_burgers.txt, with its lambda: its bulk_*\n"
        "                           parameters, mapped onto the specimen's lattice)\n"
        "  --output-every K         aggregate/contact outputs every K passes (default 4)\n"
        "  --out DIR                output folder (default ./wheel_tracking_out)\n"
        "  --checkpoint-every S     keep DIR/checkpoint.h5 current every S wall seconds (default\n"
        "                           300; also at the end and on SIGINT/SIGTERM, which stop)\n"
        "  --resume FILE            go on from a checkpoint (give the options of the first run;\n"
        "                           --passes N or --minutes M is the total to reach); the CSV\n"
        "                           files in DIR continue where the checkpoint stopped\n"
        "  --resume-acceleration A0 the checkpoint was written at acceleration A0 (lambda\n"
        "                           A0 / sqrt f, the other options as now): its state goes on at\n"
        "                           this run's acceleration (experimental)\n"
        "  --snapshot-every N       DIR/snapshots.h5 + .xdmf for ParaView (spheres, contacts, the\n"
        "                           wheel and the mould) at the start and every N passes\n"
        "                           (default 0: none; a resumed run starts a new series)\n"
        "  --quiet                  no progress lines\n"
        "  --no-plot                no PNG plots\n"
        "  -h, --help               this text\n",
        DEFAULT_PASSES);
}

typedef struct run_ctx {
    FILE *rut, *agg, *aggs_stats, *con, *chains;
    double lo[3], hi[3], travel;
    int every, quiet;
    int64_t planned;
    double t0, thickness;
    adem_wheel_tracking_aggregate *aggs;
    size_t n_aggs;
    adem_wheel_tracking_chain *ch;
    size_t cap_ch;
    char ckpt[4096];              /* DIR/checkpoint.h5 */
    double ckpt_every, ckpt_last; /* wall seconds between checkpoints; time of the last */
    int64_t first_pass;           /* passes done when this process started (a resumed run) */
    adem_snapshot *snap;          /* DIR/snapshots.h5 (--snapshot-every), or NULL */
    int64_t snap_every;
} run_ctx;

static volatile sig_atomic_t g_stop; /* SIGINT / SIGTERM: checkpoint after the pass and stop */

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static void checkpoint(adem_wheel_tracking *wt, run_ctx *c, int64_t pass)
{
    if (adem_wheel_tracking_checkpoint_write(wt, c->ckpt))
        fprintf(stderr, "adem-wheel-tracking: checkpoint %s failed: %s\n", c->ckpt,
                adem_last_error());
    else if (!c->quiet)
        fprintf(stderr, "checkpoint after pass %lld: %s\n", (long long)pass, c->ckpt);
    c->ckpt_last = now();
}

static void snapshot(adem_wheel_tracking *wt, run_ctx *c)
{
    adem_world *w = NULL;
    adem_world_stats ws;
    CHECK(adem_wheel_tracking_parts_get(&w, NULL, NULL, wt));
    CHECK(adem_world_get_stats(w, &ws));
    if (adem_snapshot_write(c->snap, w, ws.time))
        fprintf(stderr, "adem-wheel-tracking: snapshot failed: %s\n", adem_last_error());
}

static const char *type_name[ADEM_WT_CONTACT_TYPES] = {"agg-agg", "agg-mastic", "mastic-mastic",
                                                       "wheel", "mould"};

static void write_outputs(adem_wheel_tracking *wt, const adem_wheel_tracking_pass *p, run_ctx *c)
{
    size_t n = 0;
    CHECK(adem_wheel_tracking_aggregates_get(c->aggs, c->n_aggs, &n, wt));
    for (size_t k = 0; k < n; ++k) {
        const adem_wheel_tracking_aggregate *a = &c->aggs[k];
        fprintf(c->agg, "%lld,%.4f,%lld,%.3f,%.4f,%.4f,%.6f,%.6f,%.5f\n", (long long)p->pass,
                p->lab_minutes, (long long)a->body, 1e3 * a->sieve_size, 1e3 * a->x0[0],
                1e3 * a->x0[2], 1e3 * a->dx[0], 1e3 * a->dx[2], a->rotation[1] * 180.0 / PI_);
    }
    /* by depth layer (5 layers of the height, from the top) and by zone along x: under the
     * travel (|x - centre| <= travel / 2) or outside it */
    enum { NL = 5 };
    double sum[NL][2][5] = {{{0}}};
    const double H = c->hi[2] - c->lo[2], xc = 0.5 * (c->lo[0] + c->hi[0]);
    for (size_t k = 0; k < n; ++k) {
        const adem_wheel_tracking_aggregate *a = &c->aggs[k];
        int l = (int)((c->hi[2] - a->x0[2]) / H * NL);
        l = l < 0 ? 0 : l >= NL ? NL - 1 : l;
        int z = fabs(a->x0[0] - xc) <= 0.5 * c->travel ? 0 : 1;
        double rot = a->rotation[1] * 180.0 / PI_;
        double *q = sum[l][z];
        q[0] += 1, q[1] += a->dx[0], q[2] += a->dx[2], q[3] += fabs(rot), q[4] += rot * rot;
    }
    for (int l = 0; l < NL; ++l)
        for (int z = 0; z < 2; ++z) {
            const double *q = sum[l][z];
            if (q[0] == 0) continue;
            fprintf(c->aggs_stats, "%lld,%.4f,%.1f,%.1f,%s,%d,%.6f,%.6f,%.5f,%.5f\n",
                    (long long)p->pass, p->lab_minutes, 1e3 * H * l / NL, 1e3 * H * (l + 1) / NL,
                    z ? "outside" : "under_travel", (int)q[0], 1e3 * q[1] / q[0], 1e3 * q[2] / q[0],
                    q[3] / q[0], sqrt(q[4] / q[0]));
        }
    adem_wheel_tracking_contacts cs[2 * ADEM_WT_CONTACT_TYPES];
    int64_t broken = 0;
    double coord = 0.0;
    CHECK(adem_wheel_tracking_contacts_get(cs, 2 * ADEM_WT_CONTACT_TYPES, &broken, &coord, wt));
    for (int g = 0; g < 2 * ADEM_WT_CONTACT_TYPES; ++g) {
        if (cs[g].type >= ADEM_WT_CONTACT_WHEEL && cs[g].bonded) continue;
        fprintf(c->con, "%lld,%.4f,%s,%d,%lld,%.6g,%.6g,%.6g,%.6g,%lld,%.4f\n", (long long)p->pass,
                p->lab_minutes, type_name[cs[g].type], cs[g].bonded, (long long)cs[g].count,
                cs[g].fn_mean, cs[g].fn_p95, cs[g].fn_max, cs[g].fs_mean, (long long)broken, coord);
    }
    size_t nc = 0;
    double mean = 0.0;
    CHECK(adem_wheel_tracking_chains_get(NULL, 0, &nc, &mean, wt));
    if (nc > c->cap_ch) {
        free(c->ch);
        c->cap_ch = nc + nc / 2 + 16;
        c->ch = malloc(c->cap_ch * sizeof *c->ch);
        if (!c->ch) {
            fprintf(stderr, "adem-wheel-tracking: out of memory\n");
            exit(1);
        }
    }
    CHECK(adem_wheel_tracking_chains_get(c->ch, c->cap_ch, &nc, &mean, wt));
    adem_world *w = NULL;
    CHECK(adem_wheel_tracking_parts_get(&w, NULL, NULL, wt));
    for (size_t k = 0; k < nc; ++k) {
        double a[3], b[3];
        CHECK(adem_world_get_state(w, ADEM_STATE_POSITION, c->ch[k].body[0], 1, a, 3));
        CHECK(adem_world_get_state(w, ADEM_STATE_POSITION, c->ch[k].body[1], 1, b, 3));
        fprintf(c->chains, "%lld,%.4f,%lld,%lld,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6g\n",
                (long long)p->pass, p->lab_minutes, (long long)c->ch[k].body[0],
                (long long)c->ch[k].body[1], 1e3 * a[0], 1e3 * a[2], 1e3 * b[0], 1e3 * b[2],
                1e3 * c->ch[k].point[0], 1e3 * c->ch[k].point[1], 1e3 * c->ch[k].point[2],
                c->ch[k].fn);
    }
}

static int on_pass(adem_wheel_tracking *wt, const adem_wheel_tracking_pass *p, void *user)
{
    run_ctx *c = user;
    fprintf(c->rut, "%lld,%.5f,%.6f,%.6f,%.6g,%.6g,%.4f,%.6g\n", (long long)p->pass, p->lab_minutes,
            1e3 * p->rut, 1e3 * p->settlement, p->load_mean, p->pressure / 1e6, 1e3 * p->patch,
            p->ke_ratio);
    fflush(c->rut);
    if (p->pass == 1 || p->pass % c->every == 0 || p->pass == c->planned) {
        write_outputs(wt, p, c);
        fflush(c->agg), fflush(c->aggs_stats), fflush(c->con), fflush(c->chains);
    }
    if (!c->quiet) {
        double el = now() - c->t0, done = (double)(p->pass - c->first_pass);
        double eta = el / (done > 0 ? done : 1) * (double)(c->planned - p->pass);
        fprintf(stderr,
                "pass %4lld/%lld  lab %6.3f min  rut %7.4f mm  settlement %7.4f mm  load %+6.2f %%"
                "  p %.3f MPa  patch %5.1f mm  KE/E %.2e  %5.1f s/pass  ETA %.0f s\n",
                (long long)p->pass, (long long)c->planned, p->lab_minutes, 1e3 * p->rut,
                1e3 * p->settlement, 100.0 * p->load_error_mean, p->pressure / 1e6, 1e3 * p->patch,
                p->ke_ratio, p->wall_seconds, eta);
    }
    if (c->snap && p->pass % c->snap_every == 0) snapshot(wt, c);
    if (g_stop || now() - c->ckpt_last >= c->ckpt_every) checkpoint(wt, c, p->pass);
    return g_stop ? 1 : 0;
}

/* PREFIX_burgers.txt of adem-creep-calibration: "name value" lines (K_mn ... C_ks, lambda, and
 * bulk_K_mn ... bulk_C_ks, the bulk lattice's, in files of this release). With the bulk ones
 * present they are what the test gets (*bulk = 1): the others are those of the calibration's
 * own small cylinder, stiffer by its size factor. */
static int read_burgers(const char *path, adem_burgers_micro *m, double *lambda, int *bulk)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "adem-wheel-tracking: --burgers %s: %s\n", path, strerror(errno));
        return 1;
    }
    const char *names[8] = {"K_mn", "C_mn", "K_kn", "C_kn", "K_ms", "C_ms", "K_ks", "C_ks"};
    double *v = &m->K_mn, vb[8];
    int got = 0, got_bulk = 0, line_no = 0;
    char line[512];
    *lambda = 0.0;
    while (fgets(line, sizeof line, f)) {
        line_no++;
        char key[64];
        double x;
        if (line[0] == '#' || sscanf(line, "%63s %lf", key, &x) != 2) continue;
        if (!isfinite(x) || x <= 0.0) {
            fprintf(stderr, "adem-wheel-tracking: --burgers %s line %d: %s = %g must be > 0\n",
                    path, line_no, key, x);
            fclose(f);
            return 1;
        }
        for (int k = 0; k < 8; ++k) {
            if (!strcmp(key, names[k])) v[k] = x, got |= 1 << k;
            if (!strncmp(key, "bulk_", 5) && !strcmp(key + 5, names[k]))
                vb[k] = x, got_bulk |= 1 << k;
        }
        if (!strcmp(key, "lambda")) *lambda = x;
    }
    fclose(f);
    if (got != 0xff) {
        fprintf(stderr,
                "adem-wheel-tracking: --burgers %s lacks some of K_mn C_mn K_kn C_kn "
                "K_ms C_ms K_ks C_ks\n",
                path);
        return 1;
    }
    *bulk = got_bulk == 0xff;
    if (*bulk)
        memcpy(v, vb, sizeof vb);
    else
        fprintf(stderr,
                "adem-wheel-tracking: --burgers %s has no bulk_* parameters (a file of an older "
                "release): its K_mn ... are its creep specimen's, used as they are\n",
                path);
    return 0;
}

static FILE *open_out(const char *dir, const char *name, const char *head, int append)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, append ? "a" : "w");
    if (!f) {
        fprintf(stderr, "adem-wheel-tracking: %s: %s\n", path, strerror(errno));
        exit(1);
    }
    /* a new file gets its header, also when a resumed run appends (into another DIR) */
    if (!append || ftell(f) == 0) fprintf(f, "%s\n", head);
    return f;
}

/* Keeps the header and the rows of passes <= max_pass of DIR/name (a resumed run goes on from
 * its checkpoint; rows written after it are dropped). */
static void csv_keep(const char *dir, const char *name, int64_t max_pass)
{
    char path[4096], tmp[4200], line[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    snprintf(tmp, sizeof tmp, "%s.resume", path);
    FILE *in = fopen(path, "r");
    if (!in) return;
    FILE *o = fopen(tmp, "w");
    if (!o) {
        fclose(in);
        return;
    }
    int first = 1;
    while (fgets(line, sizeof line, in)) {
        if (first || atoll(line) <= max_pass) fputs(line, o);
        first = 0;
    }
    fclose(in);
    fclose(o);
    rename(tmp, path);
}

static void cpu_name(char *out, size_t n)
{
    snprintf(out, n, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "model name", 10)) {
            char *c = strchr(line, ':');
            if (c) {
                c += 2;
                c[strcspn(c, "\n")] = 0;
                snprintf(out, n, "%s", c);
            }
            break;
        }
    fclose(f);
}

int main(int argc, char **argv)
{
    adem_wheel_tracking_def d;
    adem_wheel_tracking_def_init(&d);
    d.threads = 2;
    const char *out_dir = "wheel_tracking_out", *spec_file = NULL, *burgers = NULL, *resume = NULL;
    double ckpt_every = 300.0;
    double minutes = 0.0, accel = 0.0, lambda = 0.0, fscale = 0.0, resume_accel = 0.0;
    long long passes = 0, snap_every = 0;
    int every = 4, quiet = 0, plots = 1;
    enum {
        O_SPEC = 256,
        O_SPECF,
        O_MIN,
        O_PASSES,
        O_ACC,
        O_LAM,
        O_DS,
        O_SAFE,
        O_DRIVE,
        O_SLIDE,
        O_SEED,
        O_THR,
        O_BURG,
        O_EVERY,
        O_OUT,
        O_QUIET,
        O_RESUME,
        O_CKPT,
        O_SNAP,
        O_NOPLOT,
        O_SLICET,
        O_RFIT,
        O_RACC
    };
    static const struct option opts[] = {{"specimen", required_argument, 0, O_SPEC},
                                         {"specimen-file", required_argument, 0, O_SPECF},
                                         {"minutes", required_argument, 0, O_MIN},
                                         {"passes", required_argument, 0, O_PASSES},
                                         {"acceleration", required_argument, 0, O_ACC},
                                         {"lambda", required_argument, 0, O_LAM},
                                         {"density-scale", required_argument, 0, O_DS},
                                         {"safety", required_argument, 0, O_SAFE},
                                         {"drive", required_argument, 0, O_DRIVE},
                                         {"sliding", no_argument, 0, O_SLIDE},
                                         {"seed", required_argument, 0, O_SEED},
                                         {"threads", required_argument, 0, O_THR},
                                         {"burgers", required_argument, 0, O_BURG},
                                         {"output-every", required_argument, 0, O_EVERY},
                                         {"out", required_argument, 0, O_OUT},
                                         {"quiet", no_argument, 0, O_QUIET},
                                         {"resume", required_argument, 0, O_RESUME},
                                         {"checkpoint-every", required_argument, 0, O_CKPT},
                                         {"snapshot-every", required_argument, 0, O_SNAP},
                                         {"no-plot", no_argument, 0, O_NOPLOT},
                                         {"slice-thickness", required_argument, 0, O_SLICET},
                                         {"rubber-fit", required_argument, 0, O_RFIT},
                                         {"resume-acceleration", required_argument, 0, O_RACC},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o;
    static const char *prog = "adem-wheel-tracking";
#define DBL(name, lo, hi, dst)                                                                     \
    if (ex_parse_double(prog, name, optarg, lo, hi, &(dst))) return 2
#define INT(name, lo, hi, dst)                                                                     \
    if (ex_parse_int(prog, name, optarg, lo, hi, &(dst))) return 2
    while ((o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (o) {
        case 'h':
            usage(stdout);
            return 0;
        case O_SPEC:
            if (!strcmp(optarg, "section"))
                d.specimen = ADEM_WHEEL_TRACKING_SECTION;
            else if (!strcmp(optarg, "slab"))
                d.specimen = ADEM_WHEEL_TRACKING_SLAB;
            else if (!strcmp(optarg, "slice"))
                d.specimen = ADEM_WHEEL_TRACKING_SLICE;
            else {
                fprintf(stderr, "adem-wheel-tracking: --specimen %s: use section, slab or slice\n",
                        optarg);
                return 2;
            }
            break;
        case O_SPECF:
            spec_file = optarg;
            break;
        case O_RFIT:
            if (!strcmp(optarg, "path"))
                d.rubber_fit = ADEM_RUBBER_FIT_PATH;
            else if (!strcmp(optarg, "centre") || !strcmp(optarg, "center"))
                d.rubber_fit = ADEM_RUBBER_FIT_CENTRE;
            else {
                fprintf(stderr, "adem-wheel-tracking: --rubber-fit %s: use path or centre\n",
                        optarg);
                return 2;
            }
            break;
        case O_SLICET:
            DBL("slice-thickness", 1.0, 300.0, d.slice_thickness);
            d.slice_thickness *= 1e-3;
            break;
        case O_MIN:
            DBL("minutes", 0.0, 1e5, minutes);
            break;
        case O_PASSES:
            INT("passes", 0, 1000000000, passes);
            break;
        case O_ACC:
            DBL("acceleration", 0.0, 1e6, accel);
            break;
        case O_LAM:
            DBL("lambda", 0.0, 1e9, lambda);
            break;
        case O_DS:
            DBL("density-scale", 0.0, 1e12, fscale);
            break;
        case O_SAFE:
            DBL("safety", 1e-6, 1.0, d.safety);
            break;
        case O_DRIVE:
            if (!strcmp(optarg, "constant"))
                d.wheel.drive = ADEM_WHEEL_DRIVE_CONSTANT;
            else if (!strcmp(optarg, "crank"))
                d.wheel.drive = ADEM_WHEEL_DRIVE_CRANK;
            else {
                fprintf(stderr, "adem-wheel-tracking: --drive %s: use constant or crank\n", optarg);
                return 2;
            }
            break;
        case O_SLIDE:
            d.wheel.rolling = 0;
            break;
        case O_SEED: {
            long long s;
            INT("seed", 0, 9000000000000000000LL, s);
            d.seed = (uint64_t)s;
            break;
        }
        case O_THR: {
            long long t;
            INT("threads", 0, 4096, t);
            d.threads = (int)t;
            break;
        }
        case O_BURG:
            burgers = optarg;
            break;
        case O_EVERY: {
            long long e;
            INT("output-every", 1, 1000000000, e);
            every = (int)e;
            break;
        }
        case O_OUT:
            out_dir = optarg;
            break;
        case O_RESUME:
            resume = optarg;
            break;
        case O_RACC:
            DBL("resume-acceleration", 1e-9, 1e6, resume_accel);
            break;
        case O_CKPT:
            DBL("checkpoint-every", 0.0, 1e9, ckpt_every);
            break;
        case O_SNAP:
            INT("snapshot-every", 0, 1000000000, snap_every);
            break;
        case O_QUIET:
            quiet = 1;
            break;
        case O_NOPLOT:
            plots = 0;
            break;
        default:
            usage(stderr);
            return 2;
        }
    }
#undef DBL
#undef INT
    if (optind < argc) {
        fprintf(stderr, "adem-wheel-tracking: unexpected argument '%s' (see --help)\n",
                argv[optind]);
        return 2;
    }
    if (every < 1 || passes < 0 || minutes < 0 || accel < 0 || lambda < 0 || fscale < 0) {
        fprintf(stderr, "adem-wheel-tracking: --output-every, --passes, --minutes, --acceleration, "
                        "--lambda and --density-scale must be positive\n");
        return 2;
    }
    /* the acceleration and how it splits: explicit --lambda / --density-scale win */
    double f = fscale > 0.0 ? fscale : 1.0;
    if (lambda > 0.0)
        d.lambda = lambda;
    else if (accel > 0.0)
        d.lambda = accel / sqrt(f);
    d.density_scale = f;
    if (passes > 0)
        d.passes = passes;
    else if (minutes > 0.0)
        d.minutes = minutes;
    else
        d.passes = DEFAULT_PASSES;
    int bulk = 0;
    if (burgers && read_burgers(burgers, &d.micro, &d.micro_lambda, &bulk)) return 2;
    if (bulk) d.micro_basis = ADEM_MICRO_BULK;
    if (burgers && d.micro_lambda > 0.0 && lambda == 0.0 && accel == 0.0)
        d.lambda = d.micro_lambda; /* corrected parameters carry their lambda */
    if (resume_accel > 0.0 && !resume) {
        fprintf(stderr, "adem-wheel-tracking: --resume-acceleration needs --resume FILE\n");
        return 2;
    }
    if (mkdir(out_dir, 0777) && errno != EEXIST) {
        fprintf(stderr, "adem-wheel-tracking: --out %s: %s\n", out_dir, strerror(errno));
        return 1;
    }
    adem_specimen *given = NULL;
    if (spec_file) {
        CHECK(adem_specimen_load(&given, spec_file));
        d.source = given;
    }
    double t_start = now();
    if (!quiet)
        fprintf(stderr, "building the %s (generation of the specimen included) ...\n",
                d.specimen == ADEM_WHEEL_TRACKING_SECTION ? "central section"
                : d.specimen == ADEM_WHEEL_TRACKING_SLICE ? "central slice"
                                                          : "slab");
    adem_wheel_tracking *wt;
    CHECK(adem_wheel_tracking_create(&wt, &d));
    double t_built = now();
    adem_wheel_tracking_info info;
    CHECK(adem_wheel_tracking_info_get(&info, wt));
    if (!given) {
        /* the specimen it ran, for --specimen-file */
        char path[4096];
        snprintf(path, sizeof path, "%s/specimen.h5", out_dir);
        const adem_specimen *sp = NULL;
        CHECK(adem_wheel_tracking_specimen_get(&sp, wt));
        if (adem_specimen_save(sp, path))
            fprintf(stderr, "adem-wheel-tracking: could not save %s (%s)\n", path,
                    adem_last_error());
    }
    int64_t planned = info.passes_planned;
    fflush(stdout);
    printf("protocol: %s, %lld passes = %.3f lab minutes of the study's 60 (2520 passes)%s\n",
           info.plane_mode ? "central x-z section in plane mode"
           : d.specimen == ADEM_WHEEL_TRACKING_SLICE
               ? "central 3-D slice between frictionless side walls"
               : "3-D slab",
           (long long)planned,
           info.lab_minutes,
           planned < 2520 ? "; the full protocol needs cycle jumping (not in this release)" : "");
    printf("specimen: %lld bodies (%lld aggregates, %lld mastic balls), %lld spheres, %lld bonds, "
           "thickness %.2f mm; built in %.1f s\n",
           (long long)info.bodies, (long long)info.aggregates, (long long)info.mastic_balls,
           (long long)info.spheres, (long long)info.bonds, 1e3 * info.thickness, t_built - t_start);
    printf("acceleration %.4g = lambda %.4g x sqrt(density scale %.4g); dt %.3e s, %lld steps a "
           "pass; wheel load %.3f N, rubber %.4g N/m per contact (surface spacing %.3f mm), "
           "aggregate k_n %.4g N/m = %.4g x K_mn, lattice factor %.4f\n",
           info.acceleration, info.lambda, info.density_scale, info.dt,
           (long long)info.steps_per_pass, info.wheel_load, info.wheel_stiffness,
           1e3 * info.surface_spacing, info.aggregate_stiffness,
           info.aggregate_stiffness / info.micro.K_mn, info.lattice_factor);
    printf("rubber tuned on the frozen surface (%s): patch %.2f +- %.2f mm (sd over the "
           "positions), "
           "pressure %.3f MPa, deflection %.3f mm\n",
           d.rubber_fit == ADEM_RUBBER_FIT_CENTRE ? "at the centre" : "over the path",
           1e3 * info.rubber_patch_mean, 1e3 * info.rubber_patch_sd, 1e-6 * info.rubber_pressure,
           1e3 * info.rubber_deflection);
    fflush(stdout);

    adem_plane_section_stats ps;
    int have_ps = 0;
    if (info.plane_mode) {
        const adem_specimen *sp = NULL;
        CHECK(adem_wheel_tracking_specimen_get(&sp, wt));
        CHECK(adem_specimen_plane_section_stats_get(&ps, sp));
        have_ps = 1;
        printf("section: aggregate area %.4f (%.4f before dropping %lld chips < %.2g mm^2), mastic "
               "%.4f, air voids %.2f %% (target %.1f %%; %.2f %% is space no 1 mm ball reaches), "
               "bonded cluster %.4f of the balls and %lld of %lld aggregates\n",
               ps.aggregate_area_fraction, ps.aggregate_area_fraction_before,
               (long long)ps.chips_removed, d.min_chip_area * 1e6, ps.mastic_area_fraction,
               ps.air_voids_pct, ps.air_voids_target_pct, ps.air_voids_unfillable_pct,
               ps.cluster_mastic_fraction, (long long)ps.cluster_aggregates,
               (long long)ps.aggregates);
        fflush(stdout);
    }
    if (d.specimen == ADEM_WHEEL_TRACKING_SLICE) {
        const adem_specimen *sp = NULL;
        CHECK(adem_wheel_tracking_specimen_get(&sp, wt));
        adem_specimen_stats ss;
        adem_specimen_connectivity cn;
        CHECK(adem_specimen_stats_get(sp, &ss));
        CHECK(adem_specimen_connectivity_get(&cn, sp));
        adem_slice_stats sl;
        if (adem_specimen_slice_stats_get(&sl, sp) == ADEM_OK)
            printf("slice: %lld stones whole, %lld cut flat at the faces, %lld chips dropped "
                   "(%.4f of the volume; aggregate fraction %.4f before, %.4f after)\n",
                   (long long)sl.aggregates_whole, (long long)sl.aggregates_cut,
                   (long long)sl.chips_dropped, sl.chip_fraction, sl.aggregate_fraction_cut,
                   sl.aggregate_fraction);
        printf("slice: true air voids %.2f %% (target %.1f %%), mastic-mastic cluster %.4f of the "
               "balls, bonded network %.4f of the balls with %lld of %lld aggregates\n",
               ss.air_voids_true_pct, ss.air_voids_target_pct, cn.largest_cluster_fraction,
               cn.joint_cluster_fraction, (long long)cn.joint_cluster_aggregates,
               (long long)cn.aggregates);
        fflush(stdout);
    }
    run_ctx c = {0};
    c.every = every, c.quiet = quiet, c.planned = planned, c.thickness = info.thickness;
    snprintf(c.ckpt, sizeof c.ckpt, "%s/checkpoint.h5", out_dir);
    c.ckpt_every = ckpt_every > 0.0 ? ckpt_every : 300.0;
    int append = 0;
    if (resume && resume_accel > 0.0) {
        /* the checkpoint into a test of its own acceleration (on the specimen this one runs),
         * then its state into this one */
        adem_wheel_tracking_def d0 = d;
        const adem_specimen *sp = NULL;
        CHECK(adem_wheel_tracking_specimen_get(&sp, wt));
        d0.source = sp;
        d0.lambda = resume_accel / sqrt(d.density_scale);
        adem_wheel_tracking *w0;
        CHECK(adem_wheel_tracking_create(&w0, &d0));
        CHECK(adem_wheel_tracking_checkpoint_restore(w0, resume));
        CHECK(adem_wheel_tracking_state_transfer(wt, w0));
        adem_wheel_tracking_destroy(w0);
    } else if (resume) {
        CHECK(adem_wheel_tracking_checkpoint_restore(wt, resume));
    }
    if (resume) {
        size_t done = 0;
        CHECK(adem_wheel_tracking_passes_get(NULL, 0, &done, wt));
        c.first_pass = (int64_t)done;
        if (resume_accel > 0.0)
            printf("resumed from %s (acceleration %.4g) after pass %zu; going on at acceleration "
                   "%.4g\n", resume, resume_accel, done, info.acceleration);
        else
            printf("resumed from %s after pass %zu\n", resume, done);
        fflush(stdout);
        const char *files[] = {"rut.csv", "aggregates.csv", "aggregate_stats.csv", "contacts.csv",
                               "force_chains.csv"};
        for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k)
            csv_keep(out_dir, files[k], (int64_t)done);
        append = 1;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    c.ckpt_last = now();
    c.rut = open_out(out_dir, "rut.csv",
                     "pass,lab_time_min,rut_mm,settlement_mm,wheel_force_N,contact_pressure_MPa,"
                     "patch_mm,ke_ratio",
                     append);
    c.agg = open_out(out_dir, "aggregates.csv",
                     "pass,lab_time_min,id,sieve_size_mm,x0_mm,z0_mm,dx_mm,dz_mm,rot_deg", append);
    c.aggs_stats = open_out(out_dir, "aggregate_stats.csv",
                            "pass,lab_time_min,depth_from_mm,depth_to_mm,zone,count,dx_mean_mm,"
                            "dz_mean_mm,rot_abs_mean_deg,rot_rms_deg",
                            append);
    for (int k = 0; k < 3; ++k)
        c.lo[k] = info.lo[k], c.hi[k] = info.hi[k];
    c.travel = d.wheel.travel;
    c.con = open_out(out_dir, "contacts.csv",
                     "pass,lab_time_min,type,bonded,count,fn_mean_N,fn_p95_N,fn_max_N,fs_mean_N,"
                     "broken_bonds,agg_coordination",
                     append);
    c.chains = open_out(out_dir, "force_chains.csv",
                        "pass,lab_time_min,body0,body1,x0_mm,z0_mm,x1_mm,z1_mm,x_mm,y_mm,z_mm,fn_N",
                        append);
    c.n_aggs = (size_t)info.aggregates;
    c.aggs = malloc((c.n_aggs ? c.n_aggs : 1) * sizeof *c.aggs);
    if (!c.aggs) return 1;
    if (snap_every > 0) {
        char sp[4096];
        snprintf(sp, sizeof sp, "%s/snapshots.h5", out_dir);
        adem_snapshot_def sd;
        adem_snapshot_def_init(&sd);
        adem_fixture *wheel = NULL, *cyl = NULL, *mould = NULL;
        CHECK(adem_wheel_tracking_parts_get(NULL, &wheel, &mould, wt));
        CHECK(adem_fixture_wheel_cylinder_get(&cyl, wheel));
        CHECK(adem_snapshot_create(&c.snap, sp, &sd));
        CHECK(adem_snapshot_fixture_add(c.snap, cyl, "wheel"));
        CHECK(adem_snapshot_fixture_add(c.snap, mould, "mould"));
        c.snap_every = snap_every;
        snapshot(wt, &c);
    }
    c.t0 = now();
    adem_status rst = adem_wheel_tracking_run(wt, planned, on_pass, &c);
    adem_snapshot_close(c.snap);
    if (rst == ADEM_ERR_CALLBACK && g_stop) {
        printf("stopped by a signal; go on with --resume %s (and the same options)\n", c.ckpt);
        fclose(c.rut), fclose(c.agg), fclose(c.aggs_stats), fclose(c.con), fclose(c.chains);
        adem_wheel_tracking_destroy(wt);
        adem_specimen_destroy(given);
        return 130;
    }
    CHECK(rst);
    checkpoint(wt, &c, planned);
    double t_end = now();
    fclose(c.rut), fclose(c.agg), fclose(c.aggs_stats), fclose(c.con), fclose(c.chains);

    /* DS from the rut at lab minutes 45 and 60, where the run reached them */
    size_t np = 0;
    CHECK(adem_wheel_tracking_passes_get(NULL, 0, &np, wt));
    adem_wheel_tracking_pass *P = malloc((np ? np : 1) * sizeof *P);
    if (!P) return 1;
    CHECK(adem_wheel_tracking_passes_get(P, np, &np, wt));
    double d45 = NAN, d60 = NAN, ds = NAN;
    int64_t p45 = llround(45.0 * d.passes_per_minute), p60 = llround(60.0 * d.passes_per_minute);
    const char *ds_reason = NULL;
    if ((int64_t)np >= p60) {
        d45 = P[p45 - 1].rut, d60 = P[p60 - 1].rut;
        if (adem_wheel_tracking_ds_compute(&ds, d45, d60, d.passes_per_minute))
            ds_reason = "no rut between minutes 45 and 60";
    } else {
        ds_reason = "the run is shorter than 60 lab minutes";
    }
    CHECK(adem_wheel_tracking_info_get(&info, wt));
    adem_world *w = NULL;
    CHECK(adem_wheel_tracking_parts_get(&w, NULL, NULL, wt));
    char cpu[256];
    cpu_name(cpu, sizeof cpu);
    char path[4096];
    snprintf(path, sizeof path, "%s/summary.json", out_dir);
    FILE *js = fopen(path, "w");
    if (!js) {
        fprintf(stderr, "adem-wheel-tracking: %s: %s\n", path, strerror(errno));
        return 1;
    }
    const adem_wheel_tracking_pass *last = np ? &P[np - 1] : NULL;
    fprintf(js,
            "{\n  \"protocol\": {\"minutes\": %.6g, \"passes\": %lld, \"full_protocol_passes\": "
            "2520, \"specimen\": \"%s\", \"section_mode\": \"%s\", \"drive\": \"%s\", "
            "\"rolling\": %s},\n",
            info.lab_minutes, (long long)planned,
            info.plane_mode                            ? "section"
            : d.specimen == ADEM_WHEEL_TRACKING_SLICE ? "slice"
                                                      : "slab",
            info.plane_mode                            ? "plane"
            : d.specimen == ADEM_WHEEL_TRACKING_SLICE ? "side walls"
                                                      : "none",
            d.wheel.drive == ADEM_WHEEL_DRIVE_CRANK ? "crank" : "constant",
            d.wheel.rolling ? "true" : "false");
    fprintf(js,
            "  \"lambda\": %.6g,\n  \"density_scale\": %.6g,\n  \"acceleration\": %.6g,\n"
            "  \"dt_s\": %.6e,\n  \"steps_per_pass\": %lld,\n",
            info.lambda, info.density_scale, info.acceleration, info.dt,
            (long long)info.steps_per_pass);
    if (resume_accel > 0.0)
        fprintf(js, "  \"resumed_from\": {\"pass\": %lld, \"acceleration\": %.6g},\n",
                (long long)c.first_pass, resume_accel);
    fprintf(js, "  \"mass_added_fraction\": %.6g,\n  \"mass_max_factor\": %.6g,\n",
            info.mass_added_fraction, info.mass_max_factor);
    fprintf(js,
            "  \"rubber\": {\"fit\": \"%s\", \"stiffness_N_per_m\": %.6g, \"patch_mm\": %.4f, "
            "\"patch_sd_mm\": %.4f, \"pressure_MPa\": %.4f, \"deflection_mm\": %.4f},\n",
            d.rubber_fit == ADEM_RUBBER_FIT_CENTRE ? "centre" : "path", info.wheel_stiffness, 1e3 * info.rubber_patch_mean, 1e3 * info.rubber_patch_sd,
            1e-6 * info.rubber_pressure, 1e3 * info.rubber_deflection);
    fprintf(js, "  \"rut_mm\": %.6f,\n  \"settlement_mm\": %.6f,\n", last ? 1e3 * last->rut : 0.0,
            last ? 1e3 * last->settlement : 0.0);
    if (isnan(d45))
        fprintf(js, "  \"d45_mm\": null,\n  \"d60_mm\": null,\n");
    else
        fprintf(js, "  \"d45_mm\": %.6f,\n  \"d60_mm\": %.6f,\n", 1e3 * d45, 1e3 * d60);
    if (ds_reason)
        fprintf(js, "  \"ds_passes_per_mm\": null,\n  \"ds_reason\": \"%s\",\n", ds_reason);
    else
        fprintf(js, "  \"ds_passes_per_mm\": %.6g,\n", ds);
    if (have_ps)
        fprintf(js,
                "  \"section\": {\"aggregate_area_fraction\": %.6g, "
                "\"aggregate_area_fraction_before_chips\": %.6g, \"chips_removed\": %lld, "
                "\"mastic_area_fraction\": %.6g, \"air_voids_pct\": %.4g, "
                "\"air_voids_unreachable_pct\": %.4g, \"cluster_mastic_fraction\": %.6g, "
                "\"cluster_aggregates\": %lld, \"aggregates\": %lld},\n",
                ps.aggregate_area_fraction, ps.aggregate_area_fraction_before,
                (long long)ps.chips_removed, ps.mastic_area_fraction, ps.air_voids_pct,
                ps.air_voids_unfillable_pct, ps.cluster_mastic_fraction,
                (long long)ps.cluster_aggregates, (long long)ps.aggregates);
    fprintf(js, "  \"bodies\": %lld,\n  \"spheres\": %lld,\n  \"bonds\": %lld,\n",
            (long long)info.bodies, (long long)info.spheres, (long long)info.bonds);
    fprintf(js,
            "  \"build_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"threads\": %d,\n  \"cpu\": \"%s\",\n"
            "  \"state_hash\": \"%016llx\"\n}\n",
            t_built - t_start, t_end - t_start, d.threads, cpu,
            (unsigned long long)adem_world_state_hash(w));
    fclose(js);
    printf(
        "ran %zu passes in %.1f s (%.2f s a pass); rut %.4f mm, settlement %.4f mm after %.3f lab "
        "minutes\n",
        np - (size_t)c.first_pass, t_end - c.t0,
        np > (size_t)c.first_pass ? (t_end - c.t0) / (double)(np - (size_t)c.first_pass) : 0.0,
        last ? 1e3 * last->rut : 0.0,
        last ? 1e3 * last->settlement : 0.0, last ? last->lab_minutes : 0.0);
    if (ds_reason)
        printf("DS: not computed (%s)\n", ds_reason);
    else
        printf("d45 %.4f mm, d60 %.4f mm, DS %.0f passes/mm\n", 1e3 * d45, 1e3 * d60, ds);
    printf("wrote %s/{rut.csv,summary.json,aggregates.csv,aggregate_stats.csv,contacts.csv,"
           "force_chains.csv,specimen.h5,specimen.xdmf}\n",
           out_dir);

    char cmd[8192], script[4096];
    if (!plots) {
        /* (asked) */
    } else if (system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
        printf("plots skipped: /usr/bin/python3 with matplotlib is not available\n");
    } else if (ex_data_file(script, sizeof script, prog, "plot_wheel_tracking.py")) {
        printf("plots skipped: plot_wheel_tracking.py not found\n");
    } else {
        snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s'", script, out_dir);
        if (system(cmd) == 0)
            printf("wrote %s/{rut.png,aggregates.png,force_network.png}\n", out_dir);
        else
            printf("plots failed (%s)\n", cmd);
    }
    free(P), free(c.aggs), free(c.ch);
    adem_wheel_tracking_destroy(wt);
    adem_specimen_destroy(given);
    return 0;
}
