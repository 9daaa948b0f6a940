/* Table-driven bad input (issue 15): every public function of include/asphaltdem (the list is
 * generated from the headers by tests/headers/check_header.sh --functions, so a new public
 * function without a row fails this test) is called with the classes of bad input that apply
 * to it: NULL, NaN, inf, negative, zero, huge, sizes whose products overflow, ids out of range,
 * uninitialised definitions, calls in the wrong order. A function that returns a status must
 * return an error (not ADEM_OK) and leave a last error that starts with its own name; a
 * function that returns a value must return its documented value for the bad input (0, NULL's
 * sentinel) and name itself in the last error; a destroy or free function must accept NULL.
 *
 * Each module (header) runs in a child process, case after case; a case that crashes (a
 * signal, a sanitizer report) or runs past CASE_TIMEOUT seconds is recorded and the child is
 * started again at the next case. The test prints the table of outcomes per module (refused
 * with a message that names the function; the documented result of a destroy of NULL or of a
 * function that cannot fail; refused unnamed, accepted silently, crashed, hung: as Markdown,
 * tests/harden/README.md) and fails unless the last four are 0. Under ASan/UBSan
 * (build-asan) every case also runs under the sanitizers; a child exits through exit() after
 * freeing its fixtures, so that LeakSanitizer sees leaks of the error paths. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"

/* UBSan: stop at the first report so that the case counts as a crash (a no-op elsewhere). */
const char *__ubsan_default_options(void);
const char *__ubsan_default_options(void) { return "halt_on_error=1:print_stacktrace=1"; }

typedef struct pub_fn {
    const char *name, *module;
} pub_fn;
static const pub_fn public_functions[] = {
#include "harden/public_functions.h"
};
#define N_PUBLIC ((int)(sizeof public_functions / sizeof public_functions[0]))

/* ---------------------------------------------------------------- classes and outcomes */

enum { K_NULL, K_NAN, K_INF, K_NEG, K_ZERO, K_HUGE, K_SIZE, K_RANGE, K_UNINIT, K_ORDER, K_NCLASS };
static const char *class_name[K_NCLASS] = {"null", "nan", "inf", "negative", "zero",
                                           "huge", "size", "range", "uninit", "order"};
/* clear: refused, the message names the function; documented: a destroy of NULL that returns,
 * a function that cannot fail with its documented value; the others are bad outcomes */
enum { O_CLEAR, O_DOC, O_SILENT, O_UNNAMED, O_CRASH, O_HANG, O_NOUT };
static const char *outcome_name[O_NOUT] = {"clear",   "documented", "silent",
                                           "unnamed", "crash",      "hang"};

/* how a case is judged */
enum { M_STATUS, /* returns an adem_status: must not be ADEM_OK, message names the function */
       M_VALUE,  /* an expression that is 1 when the documented value came back; message too */
       M_NOOP,   /* a destroy/free of NULL: must return (no message asked) */
       M_PURE }; /* a function that cannot fail (status strings, version): the value only */

#define END_CASES (-1000)
#define CASE_TIMEOUT 60

typedef struct fx fx;
typedef int (*probe_fn)(fx *f, int i, int *count, const char **what, int *cls, int *mode);

/* Inside a probe: case i of the function. Arguments are evaluated only for the case run. */
#define BEGIN                                                                                      \
    int k_ = 0;                                                                                    \
    (void)f
#define S(c, call)                                                                                 \
    if (i == k_++) {                                                                               \
        *what = #call, *cls = (c), *mode = M_STATUS;                                               \
        return (call);                                                                             \
    }
#define V(c, expr)                                                                                 \
    if (i == k_++) {                                                                               \
        *what = #expr, *cls = (c), *mode = M_VALUE;                                                \
        return (expr) ? 1 : 0;                                                                     \
    }
#define PURE(c, expr)                                                                              \
    if (i == k_++) {                                                                               \
        *what = #expr, *cls = (c), *mode = M_PURE;                                                 \
        return (expr) ? 1 : 0;                                                                     \
    }
#define NOOP(call)                                                                                 \
    if (i == k_++) {                                                                               \
        *what = #call, *cls = K_NULL, *mode = M_NOOP;                                              \
        call;                                                                                      \
        return 1;                                                                                  \
    }
#define END                                                                                        \
    *count = k_;                                                                                   \
    return END_CASES

#define PROBE(name) static int name(fx *f, int i, int *count, const char **what, int *cls, int *mode)
#define UNUSED_OUTS (void)what, (void)cls, (void)mode

static const double NAN3[3] = {NAN, 0, 0}, INF3[3] = {0, INFINITY, 0}, HUGE3[3] = {0, 0, 1e300};
static const double ZERO3[3] = {0, 0, 0}, ONE3[3] = {0.5, 0.5, 0.5};
static const size_t OVER = ((size_t)1 << 61) + 1; /* x 8 bytes wraps */

/* ---------------------------------------------------------------- the fixture */

/* Built lazily in each child process, the first time a case asks for a part. */
struct fx {
    char dir[96];
    adem_world *w, *uw, *cw, *ow;
    adem_integrator *it, *uit, *cit, *oit;
    adem_contact_model *lin, *bur;
    adem_fixture *plane, *box, *cyl, *user, *servo, *servo_f, *wheel;
    adem_stress_history *h;
    adem_specimen *sp, *sec, *psec, *wtsrc;
    adem_wheel_tracking *wt;
    adem_snapshot *snap;
    int ckpt_written, csv_written;
    char ckpt[128], csv[128], spfile[128];
};

static void setup_fail(const char *what)
{
    fprintf(stderr, "badinput: fixture %s failed: %s\n", what, adem_last_error());
    _exit(3);
}
#define MUST(call)                                                                                 \
    do {                                                                                           \
        if ((call) != ADEM_OK) setup_fail(#call);                                                  \
    } while (0)

static int user_fn(adem_fixture *fx_, adem_world *w, double t, double dt, void *u)
{
    (void)fx_, (void)w, (void)t, (void)dt, (void)u;
    return 0;
}

/* A world of 1 m^3 with materials 0 (spheres) and 1 (walls), a linear model on both pairs,
 * 8 balls of 10 mm on a grid and a clump of two overlapping pebbles. */
static adem_world *make_world(void)
{
    adem_world *w = NULL;
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.threads = 1;
    MUST(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    MUST(adem_world_add_material(w, &md, NULL));
    MUST(adem_world_add_material(w, &md, NULL));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_contact_model *lin = NULL;
    MUST(adem_contact_model_linear_create(&lin, &ld));
    MUST(adem_world_set_contact_model(w, 0, 0, lin));
    MUST(adem_world_set_contact_model(w, 0, 1, lin));
    adem_contact_model_destroy(lin);
    double pos[24], rad[8];
    for (int k = 0; k < 8; ++k) {
        pos[3 * k] = 0.4 + 0.019 * (k & 1);
        pos[3 * k + 1] = 0.4 + 0.019 * ((k >> 1) & 1);
        pos[3 * k + 2] = 0.4 + 0.019 * ((k >> 2) & 1);
        rad[k] = 0.01;
    }
    MUST(adem_world_add_balls(w, 0, 8, pos, rad, NULL));
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    const double pp[6] = {0.7, 0.7, 0.7, 0.71, 0.7, 0.7}, pr[2] = {0.01, 0.01};
    cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr, cd.resolution = 16;
    MUST(adem_world_add_clump(w, &cd, NULL));
    return w;
}

static adem_world *W(fx *f)
{
    if (!f->w) {
        f->w = make_world();
        adem_linear_def ld;
        adem_linear_def_init(&ld);
        MUST(adem_contact_model_linear_create(&f->lin, &ld));
    }
    return f->w;
}

static adem_integrator *IT(fx *f)
{
    if (f->it) return f->it;
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    MUST(adem_integrator_create(&f->it, W(f), &id));
    return f->it;
}

static adem_contact_model *BUR(fx *f)
{
    if (f->bur) return f->bur;
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    MUST(adem_contact_model_burgers_create(&f->bur, &bd));
    return f->bur;
}

static adem_fixture *PLANE(fx *f)
{
    if (f->plane) return f->plane;
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = 1;
    MUST(adem_fixture_plane_create(&f->plane, W(f), &pd));
    return f->plane;
}

static adem_fixture *BOX(fx *f)
{
    if (!f->box) MUST(adem_fixture_box_create(&f->box, W(f), ZERO3, (double[3]){1, 1, 1}, 1));
    return f->box;
}

static adem_fixture *CYL(fx *f)
{
    if (f->cyl) return f->cyl;
    adem_cylinder_def cd;
    adem_cylinder_def_init(&cd);
    cd.centre[0] = cd.centre[1] = cd.centre[2] = 0.2;
    cd.material = 1;
    MUST(adem_fixture_cylinder_create(&f->cyl, W(f), &cd));
    return f->cyl;
}

static adem_fixture *USER(fx *f)
{
    if (!f->user) MUST(adem_fixture_user_create(&f->user, W(f), user_fn, NULL));
    return f->user;
}

static adem_fixture *SERVO(fx *f)
{
    if (f->servo) return f->servo;
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.area = 0.01, sd.contact_stiffness = 1e5, sd.material = 1;
    sd.point[2] = 0.9;
    MUST(adem_fixture_servo_create(&f->servo, W(f), &sd));
    return f->servo;
}

/* a servo in force mode without an area: it has no stress */
static adem_fixture *SERVO_F(fx *f)
{
    if (f->servo_f) return f->servo_f;
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.mode = ADEM_SERVO_FORCE, sd.target = 10, sd.contact_stiffness = 1e5, sd.material = 1;
    sd.point[2] = 0.95;
    MUST(adem_fixture_servo_create(&f->servo_f, W(f), &sd));
    return f->servo_f;
}

static adem_fixture *WHEEL(fx *f)
{
    if (f->wheel) return f->wheel;
    adem_wheel_def wd;
    adem_wheel_def_init(&wd);
    wd.centre[0] = 0.5, wd.centre[1] = 0.5, wd.centre[2] = 0.2;
    wd.material = 1;
    MUST(adem_fixture_wheel_create(&f->wheel, W(f), &wd));
    return f->wheel;
}

static adem_stress_history *H(fx *f)
{
    if (!f->h) MUST(adem_stress_history_ramp_hold(&f->h, 1e5, 0.1));
    return f->h;
}

/* a 30 mm box with mastic, bonds and three or four aggregates */
static adem_specimen *SP(fx *f)
{
    if (f->sp) return f->sp;
    adem_specimen_def sd;
    adem_specimen_def_init(&sd);
    sd.mould = ADEM_MOULD_BOX;
    sd.mould_size[0] = sd.mould_size[1] = sd.mould_size[2] = 0.03;
    sd.seed = 3, sd.threads = 1;
    MUST(adem_specimen_generate(&f->sp, &sd));
    return f->sp;
}

static adem_specimen *SEC(fx *f)
{
    if (!f->sec)
        MUST(adem_specimen_section(&f->sec, SP(f), (double[3]){0.015, 0.015, 0.015},
                                   (double[3]){0, 1, 0}, 0.004));
    return f->sec;
}

static adem_specimen *PSEC(fx *f)
{
    if (f->psec) return f->psec;
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.threads = 1;
    MUST(adem_specimen_plane_section_create(&f->psec, SP(f), &pd));
    return f->psec;
}

static const char *SPFILE(fx *f)
{
    if (!f->spfile[0]) {
        snprintf(f->spfile, sizeof f->spfile, "%s/spec.h5", f->dir);
        MUST(adem_specimen_save(SP(f), f->spfile));
    }
    return f->spfile;
}

/* a small box (60 x 30 x 25 mm, no mastic) that the test cuts its section from */
static const adem_specimen *WTSRC(fx *f)
{
    if (!f->wtsrc) {
        adem_specimen_def sd;
        adem_specimen_def_init(&sd);
        sd.mould = ADEM_MOULD_BOX;
        sd.mould_size[0] = 0.06, sd.mould_size[1] = 0.03, sd.mould_size[2] = 0.025;
        sd.fill_mastic = 0, sd.seed = 7, sd.threads = 1;
        MUST(adem_specimen_generate(&f->wtsrc, &sd));
    }
    return f->wtsrc;
}

/* the wheel tracking test of that section */
static adem_wheel_tracking *WT(fx *f)
{
    if (f->wt) return f->wt;
    adem_wheel_tracking_def d;
    adem_wheel_tracking_def_init(&d);
    d.source = WTSRC(f);
    d.wheel.travel = 0.02, d.lambda = 1000.0, d.passes = 1, d.threads = 1;
    MUST(adem_wheel_tracking_create(&f->wt, &d));
    return f->wt;
}

static adem_snapshot *SNAP(fx *f)
{
    if (f->snap) return f->snap;
    char p[160];
    snprintf(p, sizeof p, "%s/snap.h5", f->dir);
    adem_snapshot_def sd;
    adem_snapshot_def_init(&sd);
    MUST(adem_snapshot_create(&f->snap, p, &sd));
    return f->snap;
}

static const char *CKPT(fx *f)
{
    if (!f->ckpt_written) {
        /* a world of the make-up of W (its own, which nothing else touches) */
        snprintf(f->ckpt, sizeof f->ckpt, "%s/ckpt.h5", f->dir);
        f->cw = make_world();
        adem_integrator_def id;
        adem_integrator_def_init(&id);
        MUST(adem_integrator_create(&f->cit, f->cw, &id));
        MUST(adem_integrator_run_steps(f->cit, 2, NULL, NULL));
        const double x[2] = {1, 2};
        adem_io_extra e = {"servo", x, 2};
        MUST(adem_io_checkpoint_write(f->ckpt, f->cw, f->cit, &e, 1));
        f->ckpt_written = 1;
    }
    return f->ckpt;
}

static const char *CSV(fx *f)
{
    if (!f->csv_written) {
        snprintf(f->csv, sizeof f->csv, "%s/creep.csv", f->dir);
        FILE *fp = fopen(f->csv, "w");
        if (!fp) setup_fail("creep.csv");
        fputs("t,strain,stress\n0,0,0\n1,1e-3,7e4\n2,2e-3,7e4\n", fp);
        fclose(fp);
        f->csv_written = 1;
    }
    return f->csv;
}

/* a path in the fixture's folder */
static const char *PATH(fx *f, const char *name)
{
    static char p[200];
    snprintf(p, sizeof p, "%s/%s", f->dir, name);
    return p;
}

/* a file that is not HDF5 */
static const char *JUNK(fx *f)
{
    const char *p = PATH(f, "junk.h5");
    FILE *fp = fopen(p, "w");
    if (fp) fputs("not an hdf5 file\n", fp), fclose(fp);
    return p;
}

static void fx_free(fx *f)
{
    adem_snapshot_close(f->snap);
    adem_wheel_tracking_destroy(f->wt);
    adem_specimen_destroy(f->wtsrc);
    adem_specimen_destroy(f->psec);
    adem_specimen_destroy(f->sec);
    adem_specimen_destroy(f->sp);
    adem_stress_history_destroy(f->h);
    adem_fixture_servo_destroy(f->servo);
    adem_fixture_servo_destroy(f->servo_f);
    adem_integrator_destroy(f->it);
    adem_integrator_destroy(f->uit);
    adem_integrator_destroy(f->cit);
    adem_integrator_destroy(f->oit);
    adem_world_destroy(f->w); /* its fixtures and the wheel with it */
    adem_world_destroy(f->uw);
    adem_world_destroy(f->cw);
    adem_world_destroy(f->ow);
    adem_contact_model_destroy(f->lin);
    adem_contact_model_destroy(f->bur);
    memset(f, 0, sizeof *f);
}

#include "badinput_probes.h"

/* ---------------------------------------------------------------- the driver */

typedef struct rec {
    int32_t row, kase, outcome; /* outcome -1: the case starts */
    char msg[240];
} rec;

static void send_rec(int fd, int row, int kase, int outcome, const char *msg)
{
    rec r;
    memset(&r, 0, sizeof r);
    r.row = row, r.kase = kase, r.outcome = outcome;
    if (msg) snprintf(r.msg, sizeof r.msg, "%s", msg);
    ssize_t n = write(fd, &r, sizeof r);
    (void)n;
}

/* Runs the cases of rows [r0, r1) from (row, kase) on, in this child. */
static void child_run(int fd, const char *dir, int r0, int r1, int row, int kase)
{
    fx f;
    memset(&f, 0, sizeof f);
    snprintf(f.dir, sizeof f.dir, "%s", dir);
    for (int r = row; r < r1; ++r) {
        int n = 0, cls, mode;
        const char *what;
        rows[r].probe(NULL, -1, &n, &what, &cls, &mode);
        for (int i = (r == row ? kase : 0); i < n; ++i) {
            send_rec(fd, r, i, -1, NULL);
            adem_clear_error();
            int dummy;
            int got = rows[r].probe(&f, i, &dummy, &what, &cls, &mode);
            const char *msg = adem_last_error();
            size_t ln = strlen(rows[r].name);
            int named = strncmp(msg, rows[r].name, ln) == 0 && msg[ln] == ':';
            int out;
            if (mode == M_NOOP)
                out = O_DOC;
            else if (mode == M_PURE)
                out = got ? O_DOC : O_SILENT;
            else if (mode == M_VALUE)
                out = !got ? O_SILENT : named ? O_CLEAR : O_UNNAMED;
            else
                out = got == ADEM_OK ? O_SILENT : named ? O_CLEAR : O_UNNAMED;
            char buf[240];
            snprintf(buf, sizeof buf, "%s [%s] -> %s: %s", what, class_name[cls],
                     mode == M_STATUS ? adem_status_name(got) : got ? "expected" : "unexpected",
                     msg);
            send_rec(fd, r, (cls << 16) | i, out, buf);
        }
    }
    (void)r0;
    fx_free(&f);
    send_rec(fd, -1, 0, O_NOUT, NULL); /* done */
    close(fd);
    exit(0); /* through exit(): LeakSanitizer checks the error paths */
}

typedef struct tally {
    int fns, inputs, out[O_NOUT], cls[K_NCLASS];
} tally;

/* Runs rows [r0, r1) (one module) in children; returns the bad outcomes. */
static int run_module(const char *dir, int r0, int r1, tally *t, FILE *log)
{
    int row = r0, kase = 0, bad = 0;
    while (row < r1) {
        int p[2];
        if (pipe(p) != 0) return ++bad;
        fflush(stdout), fflush(stderr), fflush(log);
        pid_t pid = fork();
        if (pid == 0) {
            close(p[0]);
            child_run(p[1], dir, r0, r1, row, kase);
        }
        close(p[1]);
        int cur_row = row, cur_case = kase, in_case = 0, done = 0, timed_out = 0;
        for (;;) {
            struct pollfd pf = {p[0], POLLIN, 0};
            int pr = poll(&pf, 1, CASE_TIMEOUT * 1000);
            if (pr == 0) {
                timed_out = 1;
                kill(pid, SIGKILL);
                break;
            }
            rec r;
            ssize_t n = read(p[0], &r, sizeof r);
            if (n != (ssize_t)sizeof r) break; /* EOF: the child died */
            if (r.row < 0) {
                done = 1;
                continue;
            }
            if (r.outcome < 0) {
                cur_row = r.row, cur_case = r.kase, in_case = 1;
                continue;
            }
            in_case = 0;
            int c = r.kase >> 16;
            t->inputs++, t->out[r.outcome]++, t->cls[c]++;
            if (r.outcome != O_CLEAR && r.outcome != O_DOC) {
                ++bad;
                fprintf(log, "%s: %s: %s\n", outcome_name[r.outcome], rows[r.row].name, r.msg);
            }
        }
        close(p[0]);
        int status = 0;
        waitpid(pid, &status, 0);
        if (done && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
            ++bad;
            fprintf(log, "crash: the %s child exited with status %d after its cases (a leak "
                         "report of LeakSanitizer?)\n",
                    rows[r0].module, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
        }
        if (done) break;
        if (!in_case) {
            /* died between cases (its fixture set-up failed): count one crash and stop */
            ++bad;
            t->inputs++, t->out[O_CRASH]++;
            fprintf(log, "crash: %s child died outside a case (status 0x%x)\n", rows[r0].module,
                    status);
            break;
        }
        int o = timed_out ? O_HANG : O_CRASH;
        int n = 0, cls, mode;
        const char *what = "?";
        rows[cur_row].probe(NULL, -1, &n, &what, &cls, &mode);
        t->inputs++, t->out[o]++;
        ++bad;
        fprintf(log, "%s: %s case %d (%s)\n", outcome_name[o], rows[cur_row].name, cur_case,
                WIFSIGNALED(status) ? strsignal(WTERMSIG(status)) : "exit");
        row = cur_row, kase = cur_case + 1;
    }
    return bad;
}

START_TEST(test_every_public_function_has_a_row)
{
    for (int k = 0; k < N_PUBLIC; ++k) {
        int found = 0;
        for (int r = 0; r < N_ROWS; ++r)
            found += strcmp(rows[r].name, public_functions[k].name) == 0;
        ck_assert_msg(found == 1, "%s (%s.h) has %d rows in tests/harden/badinput_probes.h",
                      public_functions[k].name, public_functions[k].module, found);
    }
    for (int r = 0; r < N_ROWS; ++r) {
        int found = 0;
        for (int k = 0; k < N_PUBLIC; ++k)
            found += strcmp(rows[r].name, public_functions[k].name) == 0 &&
                     strcmp(rows[r].module, public_functions[k].module) == 0;
        ck_assert_msg(found == 1, "row %s (%s) is not a public function of %s.h", rows[r].name,
                      rows[r].module, rows[r].module);
        int n = 0, cls, mode;
        const char *what;
        rows[r].probe(NULL, -1, &n, &what, &cls, &mode);
        ck_assert_msg(n >= 1, "row %s has no case", rows[r].name);
    }
}
END_TEST

START_TEST(test_bad_input_table)
{
    char dir[64];
    snprintf(dir, sizeof dir, "/tmp/adem-badinput-XXXXXX");
    ck_assert(mkdtemp(dir) != NULL);
    char logpath[128];
    snprintf(logpath, sizeof logpath, "%s/failures.txt", dir);
    FILE *log = fopen(logpath, "w+");
    ck_assert(log != NULL);
    tally total;
    memset(&total, 0, sizeof total);
    int bad = 0;
    double total_wall = 0.0;
    /* (a Markdown table: tests/harden/README.md is this output) */
    printf("\nbad input per module (issue 15; cases: %s)\n\n", "tests/harden/badinput_probes.h");
    printf("| module | public functions | bad-input cases | refused, the message names the "
           "function | documented result (destroy of NULL, cannot fail) | refused, unnamed | accepted "
           "(silent) | crashed | hung | wall s |\n");
    printf("|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
    for (int r0 = 0; r0 < N_ROWS;) {
        int r1 = r0;
        while (r1 < N_ROWS && strcmp(rows[r1].module, rows[r0].module) == 0) ++r1;
        tally t;
        memset(&t, 0, sizeof t);
        t.fns = r1 - r0;
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        bad += run_module(dir, r0, r1, &t, log);
        clock_gettime(CLOCK_MONOTONIC, &t1);
        double wall = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        printf("| %s | %d | %d | %d | %d | %d | %d | %d | %d | %.2f |\n", rows[r0].module,
               t.fns, t.inputs, t.out[O_CLEAR], t.out[O_DOC], t.out[O_UNNAMED], t.out[O_SILENT],
               t.out[O_CRASH], t.out[O_HANG], wall);
        total_wall += wall;
        total.fns += t.fns, total.inputs += t.inputs;
        for (int o = 0; o < O_NOUT; ++o) total.out[o] += t.out[o];
        for (int c = 0; c < K_NCLASS; ++c) total.cls[c] += t.cls[c];
        r0 = r1;
    }
    printf("| **all** | %d | %d | %d | %d | %d | %d | %d | %d | %.2f |\n\n", total.fns,
           total.inputs, total.out[O_CLEAR], total.out[O_DOC], total.out[O_UNNAMED],
           total.out[O_SILENT], total.out[O_CRASH], total.out[O_HANG], total_wall);
    printf("bad-input cases by class:");
    for (int c = 0; c < K_NCLASS; ++c) printf(" %s %d", class_name[c], total.cls[c]);
    printf("\n\n");
    fflush(log);
    rewind(log);
    char line[600];
    int shown = 0;
    while (fgets(line, sizeof line, log) && shown++ < 400) fputs(line, stdout);
    fclose(log);
    fflush(stdout);
    char cmd[200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert(system(cmd) == 0);
    ck_assert_msg(bad == 0, "%d bad outcomes (listed above)", bad);
}
END_TEST

Suite *badinput_suite(void);
Suite *badinput_suite(void)
{
    Suite *s = suite_create("badinput");
    TCase *tc = tcase_create("table");
    tcase_add_test(tc, test_every_public_function_has_a_row);
    tcase_add_test(tc, test_bad_input_table);
    tcase_set_timeout(tc, 600);
    suite_add_tcase(s, tc);
    return s;
}
