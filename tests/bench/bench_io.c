/* Output and restart costs (io.h): snapshot write time and size per 1e5 spheres for several
 * deflate levels (0 = off), with and without the contacts; checkpoint write and restore time
 * and size for 1e4 and 1e5 balls, against the cost of a step (the restart overhead); with
 * --specimen also the specimen file of the default slab (adem_specimen_save / _load).
 *
 * The scene: N balls of radius 0.8-1.2 mm (fixed pseudo-random draw) on a jittered cubic
 * lattice of spacing 1.9 mm, so that neighbours overlap (about 3 contacts per ball), a
 * frictional linear law, gravity, 10 steps run before the first write (positions, velocities,
 * forces and the contact history are all non-trivial data, as in a run).
 *
 *   adem-bench-io [--n N] [--threads T] [--dir DIR] [--specimen]
 *     --n: spheres of the snapshot scene (default 100000); --threads: the world's (default 2);
 *     --dir: where the files go (default $TMPDIR or /tmp; removed afterwards);
 *     --specimen: generate the default slab (about 75 s) and time its file
 *
 * Times are wall-clock seconds on this machine's file system (the page cache: a checkpoint
 * also waits for fsync, a snapshot does not); sizes are bytes on disk. */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#endif
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define CHECK(call)                                                                                \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "%s failed: %s (%s)\n", #call, adem_status_name(st_),                  \
                    adem_last_error());                                                            \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static long long file_size(const char *path)
{
    struct stat s;
    return stat(path, &s) ? -1 : (long long)s.st_size;
}

typedef struct scene {
    adem_world *w;
    adem_integrator *it;
    adem_contact_model *m;
} scene;

/* The scene of n balls (the same every call: a restore target is built the same way). */
static void scene_make(scene *s, size_t n, int threads)
{
    const double a = 1.9e-3;
    size_t side = (size_t)ceil(cbrt((double)n));
    double *x = malloc(3 * n * sizeof *x), *r = malloc(n * sizeof *r);
    uint64_t h = 0x9E3779B97F4A7C15ull;
#define RND() ((double)((h = h * 6364136223846793005ull + 1442695040888963407ull) >> 11) * 0x1p-53)
    for (size_t i = 0; i < n; ++i) {
        size_t ix = i % side, iy = i / side % side, iz = i / (side * side);
        x[3 * i] = a * (double)ix + 1e-4 * (RND() - 0.5);
        x[3 * i + 1] = a * (double)iy + 1e-4 * (RND() - 0.5);
        x[3 * i + 2] = a * (double)iz + 1e-4 * (RND() - 0.5);
        r[i] = 1e-3 * (0.8 + 0.4 * RND());
    }
#undef RND
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int k = 0; k < 3; ++k)
        wd.lo[k] = -0.01, wd.hi[k] = a * (double)side + 0.01;
    wd.threads = threads;
    CHECK(adem_world_create(&s->w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = 2500;
    int32_t mat;
    CHECK(adem_world_add_material(s->w, &md, &mat));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = 1e5, ld.ks = 4e4, ld.friction = 0.5, ld.damping = 0.2;
    CHECK(adem_contact_model_linear_create(&s->m, &ld));
    CHECK(adem_world_set_contact_model(s->w, mat, mat, s->m));
    int64_t first;
    CHECK(adem_world_add_balls(s->w, mat, n, x, r, &first));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-6;
    id.local_damping = 0.7;
    CHECK(adem_integrator_create(&s->it, s->w, &id));
    free(x), free(r);
}

static void scene_free(scene *s)
{
    adem_integrator_destroy(s->it);
    adem_world_destroy(s->w);
    adem_contact_model_destroy(s->m);
}

static void path_in(char *buf, size_t n, const char *dir, const char *name)
{
    snprintf(buf, n, "%s/adem_bench_io_%ld_%s", dir, (long)getpid(), name);
}

/* One snapshot series of 3 writes (2 steps apart) at `level`: seconds a write, bytes a step. */
static void bench_snapshot(scene *s, const char *dir, int level, int contacts, double *sec,
                           double *bytes)
{
    char h5[600], xdmf[600];
    path_in(h5, sizeof h5, dir, "snap.h5");
    path_in(xdmf, sizeof xdmf, dir, "snap.xdmf");
    adem_snapshot_def sd;
    adem_snapshot_def_init(&sd);
    sd.deflate = level;
    sd.contacts = contacts;
    adem_snapshot *snap;
    CHECK(adem_snapshot_create(&snap, h5, &sd));
    long long empty = file_size(h5);
    double t = 0;
    const int writes = 3;
    for (int k = 0; k < writes; ++k) {
        CHECK(adem_integrator_run_steps(s->it, 2, NULL, NULL));
        adem_world_stats ws;
        CHECK(adem_world_get_stats(s->w, &ws));
        double t0 = now();
        CHECK(adem_snapshot_write(snap, s->w, ws.time));
        t += now() - t0;
    }
    adem_snapshot_close(snap);
    *sec = t / writes;
    *bytes = (double)(file_size(h5) - empty) / writes;
    remove(h5);
    remove(xdmf);
}

static void specimen_file(const char *dir)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    adem_specimen *s = NULL, *t = NULL;
    double t0 = now();
    CHECK(adem_specimen_generate(&s, &d));
    double t1 = now();
    char h5[600], xdmf[600];
    path_in(h5, sizeof h5, dir, "slab.h5");
    path_in(xdmf, sizeof xdmf, dir, "slab.xdmf");
    CHECK(adem_specimen_save(s, h5));
    double t2 = now();
    CHECK(adem_specimen_load(&t, h5));
    double t3 = now();
    adem_specimen_stats o;
    CHECK(adem_specimen_stats_get(s, &o));
    printf("\nspecimen file of the default slab (schema %d; %lld aggregates, %lld pebbles, %lld "
           "mastic balls, %lld bonds; generated in %.1f s):\n"
           "  save %.2f s  load %.2f s  %lld bytes (%.1f MB)\n",
           ADEM_SPECIMEN_SCHEMA_VERSION, (long long)o.aggregates, (long long)o.pebbles,
           (long long)o.mastic_balls, (long long)o.bonds, t1 - t0, t2 - t1, t3 - t2, file_size(h5),
           1e-6 * (double)file_size(h5));
    adem_specimen_destroy(s);
    adem_specimen_destroy(t);
    remove(h5);
    remove(xdmf);
}

int main(int argc, char **argv)
{
    size_t n = 100000;
    int threads = 2, specimen = 0;
    const char *dir = getenv("TMPDIR");
    if (!dir || !*dir) dir = "/tmp";
    static const char *prog = "adem-bench-io";
    static const char *usage = "Usage: adem-bench-io [--n N] [--threads T] [--dir DIR] "
                               "[--specimen]\nSnapshot and checkpoint write/restore times and "
                               "sizes.\n";
    static const struct option opts[] = {
        {"n", required_argument, 0, 'n'},   {"threads", required_argument, 0, 't'},
        {"dir", required_argument, 0, 'd'}, {"specimen", no_argument, 0, 's'},
        {"help", no_argument, 0, 'h'},      {0, 0, 0, 0}};
    int o, bad = 0;
    long long nn = (long long)n;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 'n')
            bad = ex_parse_int(prog, "n", optarg, 8, 100000000, &nn);
        else if (o == 't')
            bad = ex_parse_int32(prog, "threads", optarg, 0, 4096, &threads);
        else if (o == 'd')
            dir = optarg;
        else if (o == 's')
            specimen = 1;
        else
            bad = o != 'h';
        if (o == 'h' || bad) return ex_usage(usage, bad);
    }
    if (optind < argc) return ex_usage(usage, 1);
    n = (size_t)nn;
    if (n < 8) n = 8;
    printf("adem-bench-io: library %s, %d threads, files in %s\n", adem_version(), threads, dir);

    /* ---- snapshots */
    scene s;
    scene_make(&s, n, threads);
    CHECK(adem_integrator_run_steps(s.it, 10, NULL, NULL));
    adem_world_stats ws;
    CHECK(adem_world_get_stats(s.w, &ws));
    const double per = 1e5 / (double)n;
    printf("\nsnapshots: %zu spheres, %lld contacts; per write (mean of 3), scaled to 1e5 "
           "spheres:\n",
           n, (long long)ws.contacts);
    printf("  %-8s %-8s %12s %14s %14s\n", "deflate", "contacts", "write (s)", "size (MB)",
           "bytes/sphere");
    const int levels[] = {0, 1, 4, 6, 9};
    for (int c = 1; c >= 0; --c)
        for (size_t k = 0; k < sizeof levels / sizeof *levels; ++k) {
            if (!c && levels[k] != 0 && levels[k] != 4) continue;
            double sec, bytes;
            bench_snapshot(&s, dir, levels[k], c, &sec, &bytes);
            printf("  %-8d %-8s %12.4f %14.2f %14.1f%s\n", levels[k], c ? "yes" : "no", sec * per,
                   1e-6 * bytes * per, bytes / (double)n,
                   levels[k] == 4 && c ? "   (the default)" : "");
        }
    scene_free(&s);

    /* ---- checkpoints */
    printf("\ncheckpoints (write: crash-safe with fsync; restore: into a world built the same "
           "way; a step for comparison):\n");
    printf("  %-8s %10s %12s %12s %12s %12s %16s\n", "balls", "contacts", "write (s)",
           "restore (s)", "size (MB)", "step (s)", "write+restore in steps");
    const size_t sizes[2] = {10000, 100000};
    for (int k = 0; k < 2; ++k) {
        char ck[600];
        path_in(ck, sizeof ck, dir, "ckpt.h5");
        scene a, b;
        scene_make(&a, sizes[k], threads);
        CHECK(adem_integrator_run_steps(a.it, 10, NULL, NULL));
        double t0 = now();
        CHECK(adem_integrator_run_steps(a.it, 10, NULL, NULL));
        double step = (now() - t0) / 10;
        double tw = INFINITY;
        for (int r = 0; r < 3; ++r) {
            t0 = now();
            CHECK(adem_io_checkpoint_write(ck, a.w, a.it, NULL, 0));
            tw = fmin(tw, now() - t0);
        }
        long long size = file_size(ck);
        scene_make(&b, sizes[k], threads);
        t0 = now();
        CHECK(adem_io_checkpoint_restore(b.w, b.it, ck));
        double tr = now() - t0;
        CHECK(adem_integrator_run_steps(a.it, 5, NULL, NULL));
        CHECK(adem_integrator_run_steps(b.it, 5, NULL, NULL));
        int same = adem_world_state_hash(a.w) == adem_world_state_hash(b.w);
        CHECK(adem_world_get_stats(a.w, &ws));
        printf("  %-8zu %10lld %12.4f %12.4f %12.2f %12.5f %16.1f%s\n", sizes[k],
               (long long)ws.contacts, tw, tr, 1e-6 * (double)size, step, (tw + tr) / step,
               same ? "" : "   RESTORED RUN DIFFERS");
        scene_free(&a);
        scene_free(&b);
        remove(ck);
        if (!same) return 1;
    }
    if (specimen) specimen_file(dir);
    return 0;
}
