/* io.h snapshots: a small scene (balls, a clump, a floor plane, a moving cylinder, contacts)
 * written for 3 steps; the file read back with the HDF5 C API (format, schema, groups,
 * shapes, units, every value against the world at that write), the XDMF checked to be
 * well-formed and to point at datasets of the right shapes, one file per step, and bad input.
 * Values are compared exactly: the writer copies the world's doubles without arithmetic, but
 * for the contact force split and the fixture meshes (checked to 1e-12 relative: a few
 * roundings of a product of unit vectors). */
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <hdf5.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/scene.h"

Suite *snapshot_suite(void);

typedef struct snap_scene {
    adem_world *w;
    adem_integrator *it;
    adem_fixture *floor, *wheel;
    int64_t clump;
} snap_scene;

/* 3 x 3 x 3 balls stacked on a floor (infinite plane z = 0) under a strong gravity (so that
 * the columns press on each other: contacts), a 3-pebble clump falling on top, and a cylinder
 * (a wheel, axis y) moving along x above them. */
static snap_scene scene_make(void)
{
    snap_scene s = {0};
    const double g[3] = {0, 0, -200.0}, lo[3] = {-0.02, -0.02, -0.01}, hi[3] = {0.04, 0.04, 0.05};
    s.w = sc_world(g, lo, hi);
    int32_t mastic = sc_material(s.w, 2000.0), agg = sc_material(s.w, 2650.0);
    int32_t steel = sc_material(s.w, 7800.0);
    for (int32_t a = 0; a < 3; ++a)
        for (int32_t b = a; b < 3; ++b)
            sc_assign(s.w, a, b, sc_linear(1e4, 4e3, 0.4, 0.2));
    const double r = 0.002;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) {
                double c[3] = {0.004 * i, 0.004 * j, r + 0.004 * k};
                ADEM_OK_OR_FAIL(adem_world_add_ball(s.w, mastic, c, r, NULL));
            }
    double pp[9] = {0.002, 0.004, 0.014, 0.0045, 0.004, 0.014, 0.006, 0.004, 0.0155};
    double pr[3] = {0.0018, 0.0015, 0.0012};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = agg;
    cd.n_pebbles = 3;
    cd.pebble_pos = pp;
    cd.pebble_radius = pr;
    cd.resolution = 32;
    ADEM_OK_OR_FAIL(adem_world_add_clump(s.w, &cd, &s.clump));
    const double w[3] = {0, 0, 30};
    sc_set3(s.w, ADEM_STATE_ANGVEL, s.clump, w);
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = steel;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&s.floor, s.w, &pd));
    adem_cylinder_def cyl;
    adem_cylinder_def_init(&cyl);
    cyl.centre[0] = 0.004, cyl.centre[1] = 0.004, cyl.centre[2] = 0.035;
    cyl.radius = 0.01;
    cyl.half_length = 0.005;
    cyl.velocity[0] = 0.5;
    cyl.material = steel;
    ADEM_OK_OR_FAIL(adem_fixture_cylinder_create(&s.wheel, s.w, &cyl));
    s.it = sc_integrator(s.w, 1e-5, 0.1);
    return s;
}

static void scene_free(snap_scene *s)
{
    adem_integrator_destroy(s->it);
    adem_world_destroy(s->w);
}

static void make_dir(char *dir, size_t cap)
{
    snprintf(dir, cap, "/tmp/adem-snap-XXXXXX");
    ck_assert_msg(mkdtemp(dir) != NULL, "mkdtemp: %s", strerror(errno));
}

static void cleanup_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char p[512];
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
    closedir(d);
    rmdir(dir);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    ck_assert_msg(f != NULL, "cannot open %s", path);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    ck_assert(s != NULL);
    ck_assert(fread(s, 1, (size_t)n, f) == (size_t)n);
    s[n] = '\0';
    fclose(f);
    return s;
}

static int count_of(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle))
        ++n;
    return n;
}

/* ---------------------------------------------------------------- reading back */

/* What the world held at one write. */
typedef struct expect {
    double time;
    size_t n, nb, nc;
    double *x, *r, *v, *bx, *bq;
    int64_t *body;
    int32_t *mat;
    adem_contact_info *c;
    double wheel_p[3];
} expect;

static expect expect_take(const snap_scene *s, double time)
{
    expect e = {.time = time};
    ADEM_OK_OR_FAIL(adem_world_spheres_get(NULL, NULL, NULL, NULL, NULL, 0, &e.n, s->w));
    e.x = malloc(3 * e.n * sizeof *e.x), e.v = malloc(3 * e.n * sizeof *e.v);
    e.r = malloc(e.n * sizeof *e.r), e.body = malloc(e.n * sizeof *e.body);
    e.mat = malloc(e.n * sizeof *e.mat);
    ADEM_OK_OR_FAIL(adem_world_spheres_get(e.x, e.r, e.v, e.body, e.mat, e.n, &e.n, s->w));
    e.nb = (size_t)adem_world_body_count(s->w);
    e.bx = malloc(3 * e.nb * sizeof *e.bx), e.bq = malloc(4 * e.nb * sizeof *e.bq);
    ADEM_OK_OR_FAIL(
        adem_world_get_state(s->w, ADEM_STATE_POSITION, 0, (int64_t)e.nb, e.bx, 3 * e.nb));
    ADEM_OK_OR_FAIL(
        adem_world_get_state(s->w, ADEM_STATE_ORIENTATION, 0, (int64_t)e.nb, e.bq, 4 * e.nb));
    ADEM_OK_OR_FAIL(adem_world_get_contacts(s->w, NULL, 0, &e.nc));
    e.c = malloc((e.nc + 1) * sizeof *e.c);
    ADEM_OK_OR_FAIL(adem_world_get_contacts(s->w, e.c, e.nc, &e.nc));
    ADEM_OK_OR_FAIL(adem_fixture_position(s->wheel, 0, e.wheel_p));
    return e;
}

static void expect_free(expect *e)
{
    free(e->x), free(e->r), free(e->v), free(e->bx), free(e->bq), free(e->body), free(e->mat);
    free(e->c);
}

static void check_str_attr(hid_t loc, const char *name, const char *want, const char *where)
{
    ck_assert_msg(H5Aexists(loc, name) > 0, "%s: no attribute '%s'", where, name);
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a);
    char buf[128] = "";
    ck_assert(H5Tget_class(t) == H5T_STRING && H5Tget_size(t) < sizeof buf);
    ck_assert(H5Aread(a, t, buf) >= 0);
    ck_assert_msg(!strcmp(buf, want), "%s: attribute %s = '%s', expected '%s'", where, name, buf,
                  want);
    H5Tclose(t);
    H5Aclose(a);
}

/* Reads dataset grp/name, checking its shape (rows x cols, cols 0: 1-D), its units attribute
 * (NULL: none) and that it is chunked and deflated at level `deflate` (0: not). */
static void *read_ds(hid_t g, const char *name, hid_t mtype, size_t rows, size_t cols,
                     const char *units, int deflate)
{
    ck_assert_msg(H5Lexists(g, name, H5P_DEFAULT) > 0, "no dataset '%s'", name);
    hid_t ds = H5Dopen2(g, name, H5P_DEFAULT), sp = H5Dget_space(ds);
    hsize_t dim[2] = {0, 0};
    int rank = H5Sget_simple_extent_dims(sp, dim, NULL);
    ck_assert_msg(rank == (cols ? 2 : 1) && dim[0] == rows && (!cols || dim[1] == cols),
                  "'%s': rank %d, %llu x %llu; expected %zu x %zu", name, rank,
                  (unsigned long long)dim[0], (unsigned long long)dim[1], rows, cols);
    if (units) {
        check_str_attr(ds, "units", units, name);
    } else {
        ck_assert_msg(H5Aexists(ds, "units") == 0, "'%s' has units but is an index", name);
    }
    hid_t pl = H5Dget_create_plist(ds);
    ck_assert_msg(H5Pget_layout(pl) == H5D_CHUNKED, "'%s' is not chunked", name);
    int nf = H5Pget_nfilters(pl), found = 0;
    for (int k = 0; k < nf; ++k) {
        unsigned flags, cd[4];
        size_t ncd = 4;
        char fname[64];
        if (H5Pget_filter2(pl, (unsigned)k, &flags, &ncd, cd, sizeof fname, fname, NULL) ==
                H5Z_FILTER_DEFLATE &&
            ncd >= 1 && cd[0] == (unsigned)deflate)
            found = 1;
    }
    ck_assert_msg(found == (deflate > 0), "'%s': deflate level %d not found (%d filters)", name,
                  deflate, nf);
    H5Pclose(pl);
    size_t w = cols ? cols : 1;
    void *buf = malloc(rows * w * 8 + 8);
    if (rows) ck_assert(H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0);
    H5Sclose(sp);
    H5Dclose(ds);
    return buf;
}

static void check_step(hid_t fid, int64_t k, const expect *e, int deflate, int contacts)
{
    char grp[64];
    snprintf(grp, sizeof grp, "step_%06lld", (long long)k);
    ck_assert_msg(H5Lexists(fid, grp, H5P_DEFAULT) > 0, "no group %s", grp);
    hid_t g = H5Gopen2(fid, grp, H5P_DEFAULT);
    double t = -1;
    hid_t a = H5Aopen(g, "time", H5P_DEFAULT);
    ck_assert(H5Aread(a, H5T_NATIVE_DOUBLE, &t) >= 0);
    H5Aclose(a);
    ck_assert_msg(t == e->time, "%s: time %g, expected %g", grp, t, e->time);
    check_str_attr(g, "time_units", "s", grp);

    hid_t sg = H5Gopen2(g, "spheres", H5P_DEFAULT);
    double *x = read_ds(sg, "position", H5T_NATIVE_DOUBLE, e->n, 3, "m", deflate);
    double *r = read_ds(sg, "radius", H5T_NATIVE_DOUBLE, e->n, 0, "m", deflate);
    double *v = read_ds(sg, "velocity", H5T_NATIVE_DOUBLE, e->n, 3, "m/s", deflate);
    int64_t *body = read_ds(sg, "body", H5T_NATIVE_INT64, e->n, 0, NULL, deflate);
    int32_t *mat = read_ds(sg, "material", H5T_NATIVE_INT32, e->n, 0, NULL, deflate);
    ck_assert_msg(!memcmp(x, e->x, 3 * e->n * sizeof *x), "%s: sphere positions differ", grp);
    ck_assert_msg(!memcmp(r, e->r, e->n * sizeof *r), "%s: radii differ", grp);
    ck_assert_msg(!memcmp(v, e->v, 3 * e->n * sizeof *v), "%s: sphere velocities differ", grp);
    ck_assert_msg(!memcmp(body, e->body, e->n * sizeof *body), "%s: sphere bodies differ", grp);
    ck_assert_msg(!memcmp(mat, e->mat, e->n * sizeof *mat), "%s: sphere materials differ", grp);
    int64_t *sid = read_ds(sg, "id", H5T_NATIVE_INT64, e->n, 0, NULL, deflate);
    for (size_t i = 0; i < e->n; ++i) ck_assert(sid[i] == (int64_t)i);
    free(sid);
    free(x), free(r), free(v), free(body), free(mat);
    H5Gclose(sg);

    hid_t bg = H5Gopen2(g, "bodies", H5P_DEFAULT);
    double *bx = read_ds(bg, "position", H5T_NATIVE_DOUBLE, e->nb, 3, "m", deflate);
    double *bq = read_ds(bg, "orientation", H5T_NATIVE_DOUBLE, e->nb, 4, "1", deflate);
    free(read_ds(bg, "velocity", H5T_NATIVE_DOUBLE, e->nb, 3, "m/s", deflate));
    free(read_ds(bg, "angular_velocity", H5T_NATIVE_DOUBLE, e->nb, 3, "rad/s", deflate));
    int32_t *type = read_ds(bg, "type", H5T_NATIVE_INT32, e->nb, 0, NULL, deflate);
    int32_t *bmat = read_ds(bg, "material", H5T_NATIVE_INT32, e->nb, 0, NULL, deflate);
    int64_t *bid = read_ds(bg, "id", H5T_NATIVE_INT64, e->nb, 0, NULL, deflate);
    for (size_t i = 0; i < e->nb; ++i) ck_assert(bid[i] == (int64_t)i);
    free(bid);
    ck_assert_msg(!memcmp(bx, e->bx, 3 * e->nb * sizeof *bx), "%s: body positions differ", grp);
    ck_assert_msg(!memcmp(bq, e->bq, 4 * e->nb * sizeof *bq), "%s: orientations differ", grp);
    for (size_t b = 0; b < e->nb; ++b) {
        int want = b + 1 == e->nb ? 1 : 0; /* the clump is the last body */
        ck_assert_msg(type[b] == want && bmat[b] == want, "%s: body %zu type %d material %d", grp,
                      b, type[b], bmat[b]);
    }
    free(bx), free(bq), free(type), free(bmat);
    H5Gclose(bg);

    ck_assert_msg((H5Lexists(g, "contacts", H5P_DEFAULT) > 0) == contacts,
                  "%s: contacts group present = %d", grp, !contacts);
    if (contacts) {
        hid_t cg = H5Gopen2(g, "contacts", H5P_DEFAULT);
        int64_t *cb = read_ds(cg, "body", H5T_NATIVE_INT64, e->nc, 2, NULL, deflate);
        int32_t *bond = read_ds(cg, "bonded", H5T_NATIVE_INT32, e->nc, 0, NULL, deflate);
        double *fn = read_ds(cg, "normal_force", H5T_NATIVE_DOUBLE, e->nc, 0, "N", deflate);
        double *fs = read_ds(cg, "shear_force", H5T_NATIVE_DOUBLE, e->nc, 0, "N", deflate);
        double *pt = read_ds(cg, "point", H5T_NATIVE_DOUBLE, e->nc, 3, "m", deflate);
        for (size_t q = 0; q < e->nc; ++q) {
            const adem_contact_info *c = &e->c[q];
            double n = sc_dot(c->force, c->normal), f2 = sc_dot(c->force, c->force);
            ck_assert(cb[2 * q] == c->body[0] && cb[2 * q + 1] == c->body[1]);
            ck_assert(bond[q] == c->bond);
            ck_assert_msg(fn[q] == n, "%s: contact %zu normal force %g, expected %g", grp, q, fn[q],
                          n);
            /* |F|^2 = Fn^2 + Fs^2 to 1e-12 of |F|^2 (roundings of the split) */
            ck_assert_msg(fabs(fn[q] * fn[q] + fs[q] * fs[q] - f2) <= 1e-12 * f2 + 1e-300,
                          "%s: contact %zu: Fn %g, Fs %g do not make |F| = %g", grp, q, fn[q],
                          fs[q], sqrt(f2));
            ck_assert(!memcmp(pt + 3 * q, c->point, sizeof c->point));
        }
        free(cb), free(bond), free(fn), free(fs), free(pt);
        H5Gclose(cg);
    }

    hid_t fg = H5Gopen2(g, "fixtures", H5P_DEFAULT);
    ck_assert_msg(fg >= 0, "%s: no fixtures group", grp);
    /* the floor: an infinite plane, clipped to a rectangle in z = 0 around the spheres */
    hid_t fl = H5Gopen2(fg, "floor", H5P_DEFAULT);
    double *p = read_ds(fl, "points", H5T_NATIVE_DOUBLE, 4, 3, "m", deflate);
    int64_t *tri = read_ds(fl, "triangles", H5T_NATIVE_INT64, 2, 3, NULL, deflate);
    free(read_ds(fl, "wall", H5T_NATIVE_INT32, 2, 0, NULL, deflate));
    double xlo = INFINITY, xhi = -INFINITY;
    for (int q = 0; q < 4; ++q) {
        ck_assert_msg(p[3 * q + 2] == 0.0, "%s: floor point %d not in z = 0", grp, q);
        xlo = fmin(xlo, p[3 * q]), xhi = fmax(xhi, p[3 * q]);
    }
    ck_assert_msg(xlo < -0.002 && xhi > 0.01 && xhi - xlo < 0.1,
                  "%s: floor spans x %g .. %g m, not the spheres' box", grp, xlo, xhi);
    for (int q = 0; q < 6; ++q)
        ck_assert(tri[q] >= 0 && tri[q] < 4);
    free(p), free(tri);
    H5Gclose(fl);
    /* the wheel: 48 segments, vertices at R from the axis (y through its current centre) */
    hid_t wh = H5Gopen2(fg, "wheel", H5P_DEFAULT);
    p = read_ds(wh, "points", H5T_NATIVE_DOUBLE, 98, 3, "m", deflate);
    tri = read_ds(wh, "triangles", H5T_NATIVE_INT64, 192, 3, NULL, deflate);
    for (int q = 0; q < 96; ++q) {
        double dx = p[3 * q] - e->wheel_p[0], dz = p[3 * q + 2] - e->wheel_p[2];
        double dy = fabs(p[3 * q + 1] - e->wheel_p[1]);
        ck_assert_msg(fabs(hypot(dx, dz) - 0.01) <= 1e-12 && fabs(dy - 0.005) <= 1e-12,
                      "%s: wheel vertex %d at %g from the axis, %g along it", grp, q, hypot(dx, dz),
                      dy);
    }
    for (int q = 0; q < 3 * 192; ++q)
        ck_assert(tri[q] >= 0 && tri[q] < 98);
    free(p), free(tri);
    H5Gclose(wh);
    H5Gclose(fg);
    H5Gclose(g);
}

/* ---------------------------------------------------------------- XDMF */

/* Minimal well-formedness: every <tag> is closed in order, attributes are quoted. Returns the
 * number of elements. */
static int xml_check(const char *s)
{
    char stack[64][32];
    int depth = 0, elements = 0;
    for (const char *p = strchr(s, '<'); p; p = strchr(p, '<')) {
        const char *end = strchr(p, '>');
        ck_assert_msg(end != NULL, "unterminated tag");
        if (p[1] == '?' || p[1] == '!') {
            p = end;
            continue;
        }
        int closing = p[1] == '/';
        const char *n = p + 1 + closing;
        size_t len = strcspn(n, " \t\n/>");
        ck_assert(len > 0 && len < 32);
        int quotes = 0;
        for (const char *q = p; q < end; ++q)
            quotes += *q == '"';
        ck_assert_msg(quotes % 2 == 0, "unbalanced quotes in a tag");
        if (closing) {
            ck_assert_msg(depth > 0 && strlen(stack[depth - 1]) == len &&
                              !strncmp(stack[depth - 1], n, len),
                          "closing tag </%.*s> does not match", (int)len, n);
            --depth;
        } else {
            ++elements;
            if (end[-1] != '/') {
                ck_assert(depth < 64);
                memcpy(stack[depth], n, len);
                stack[depth++][len] = '\0';
            }
        }
        p = end;
    }
    ck_assert_msg(depth == 0, "%d elements left open", depth);
    return elements;
}

/* Every DataItem "file:/path" names a dataset of its Dimensions in dir/file. Returns how
 * many there are. */
static int xdmf_items_check(const char *xml, const char *dir)
{
    int n = 0;
    for (const char *p = strstr(xml, "<DataItem "); p; p = strstr(p + 1, "<DataItem ")) {
        const char *d = strstr(p, "Dimensions=\"");
        const char *gt = strchr(p, '>'), *lt = strchr(gt, '<');
        ck_assert(d && gt && lt && d < gt);
        unsigned long long dim[2] = {0, 0};
        int rank = sscanf(d + 12, "%llu %llu", &dim[0], &dim[1]);
        char ref[512];
        size_t len = (size_t)(lt - gt - 1);
        ck_assert(len < sizeof ref);
        memcpy(ref, gt + 1, len);
        ref[len] = '\0';
        char *colon = strchr(ref, ':');
        ck_assert_msg(colon && colon[1] == '/', "DataItem '%s' is not file:/path", ref);
        *colon = '\0';
        char file[640];
        snprintf(file, sizeof file, "%s/%s", dir, ref);
        hid_t fid = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
        ck_assert_msg(fid >= 0, "XDMF names '%s', which does not open", file);
        /* each link along the path must exist (H5Lexists wants its parents) */
        char path[512] = "";
        for (char *tok = strtok(colon + 1, "/"); tok; tok = strtok(NULL, "/")) {
            strcat(path, "/");
            strcat(path, tok);
            ck_assert_msg(H5Lexists(fid, path, H5P_DEFAULT) > 0, "XDMF names %s:%s: absent", ref,
                          path);
        }
        hid_t ds = H5Dopen2(fid, path, H5P_DEFAULT), sp = H5Dget_space(ds);
        hsize_t hd[2] = {0, 0};
        int hr = H5Sget_simple_extent_dims(sp, hd, NULL);
        ck_assert_msg(hr == rank && hd[0] == dim[0] && (rank == 1 || hd[1] == dim[1]),
                      "XDMF says %s is %llu x %llu, the file %llu x %llu", path, dim[0], dim[1],
                      (unsigned long long)hd[0], (unsigned long long)hd[1]);
        H5Sclose(sp);
        H5Dclose(ds);
        H5Fclose(fid);
        ++n;
    }
    return n;
}

/* ---------------------------------------------------------------- tests */

static void series(int one_file_per_step, int contacts, int deflate)
{
    char dir[64], path[128], xdmf[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/run.h5", dir);
    snprintf(xdmf, sizeof xdmf, "%s/run.xdmf", dir);
    snap_scene s = scene_make();
    adem_snapshot_def def;
    adem_snapshot_def_init(&def);
    def.one_file_per_step = one_file_per_step;
    def.contacts = contacts;
    def.deflate = deflate;
    adem_snapshot *snap = NULL;
    ADEM_OK_OR_FAIL(adem_snapshot_create(&snap, path, &def));
    ADEM_OK_OR_FAIL(adem_snapshot_fixture_add(snap, s.floor, "floor"));
    ADEM_OK_OR_FAIL(adem_snapshot_fixture_add(snap, s.wheel, "wheel"));
    expect e[3];
    size_t max_nc = 0;
    for (int k = 0; k < 3; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(s.it, k ? 200 : 300, NULL, NULL));
        double t = sc_stats(s.w).time;
        e[k] = expect_take(&s, t);
        max_nc = e[k].nc > max_nc ? e[k].nc : max_nc;
        ADEM_OK_OR_FAIL(adem_snapshot_write(snap, s.w, t));
        ck_assert_int_eq(adem_snapshot_step_count(snap), k + 1);
        /* before close: the XDMF lists the steps written so far (a crash leaves it so) */
        char *x = slurp(xdmf);
        ck_assert_int_eq(count_of(x, "<Time "), k + 1);
        xml_check(x);
        free(x);
    }
    ck_assert_msg(max_nc >= 10, "only %zu contacts: the scene should have some", max_nc);
    ck_assert_msg(e[2].wheel_p[0] > e[0].wheel_p[0], "the wheel should have moved");
    adem_snapshot_close(snap);

    for (int k = 0; k < 3; ++k) {
        char file[160];
        if (one_file_per_step)
            snprintf(file, sizeof file, "%s/run_%06d.h5", dir, k);
        else
            snprintf(file, sizeof file, "%s", path);
        hid_t fid = H5Fopen(file, H5F_ACC_RDONLY, H5P_DEFAULT);
        ck_assert_msg(fid >= 0, "cannot open %s", file);
        check_str_attr(fid, "format", "asphaltdem-snapshot", file);
        int schema = 0;
        hid_t a = H5Aopen(fid, "schema_version", H5P_DEFAULT);
        ck_assert(H5Aread(a, H5T_NATIVE_INT, &schema) >= 0);
        H5Aclose(a);
        ck_assert_int_eq(schema, ADEM_SNAPSHOT_SCHEMA_VERSION);
        check_step(fid, k, &e[k], deflate, contacts);
        H5Fclose(fid);
    }
    if (one_file_per_step) {
        struct stat sb;
        ck_assert_msg(stat(path, &sb) != 0, "one file per step should not write %s", path);
    }

    char *x = slurp(xdmf);
    int elements = xml_check(x);
    ck_assert_msg(elements > 30, "the XDMF has only %d elements", elements);
    ck_assert_int_eq(count_of(x, "CollectionType=\"Temporal\""), 1);
    ck_assert_int_eq(count_of(x, "<Time "), 3);
    ck_assert_int_eq(count_of(x, "TopologyType=\"Polyvertex\""), 6); /* spheres, bodies */
    ck_assert_int_eq(count_of(x, "TopologyType=\"Triangle\""), 6);   /* floor, wheel */
    int lines = 0;
    for (int k = 0; k < 3; ++k)
        lines += e[k].nc > 0;
    ck_assert_int_eq(count_of(x, "TopologyType=\"Polyline\""), contacts ? lines : 0);
    char tv[64];
    snprintf(tv, sizeof tv, "<Time Value=\"%.17g\"/>", e[2].time);
    ck_assert_msg(strstr(x, tv) != NULL, "no %s in the XDMF", tv);
    int items = xdmf_items_check(x, dir);
    ck_assert_msg(items >= 3 * 15, "only %d DataItems", items);
    free(x);

    for (int k = 0; k < 3; ++k)
        expect_free(&e[k]);
    scene_free(&s);
    cleanup_dir(dir);
}

START_TEST(test_series) { series(0, 1, 4); }
END_TEST

START_TEST(test_series_plain) { series(0, 0, 0); }
END_TEST

START_TEST(test_one_file_per_step) { series(1, 1, 9); }
END_TEST

START_TEST(test_box_and_spheres_get)
{
    snap_scene s = scene_make();
    /* the accessor: creation order, a clump's pebbles in its def's order */
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_world_spheres_get(NULL, NULL, NULL, NULL, NULL, 0, &n, s.w));
    ck_assert_uint_eq(n, 30);
    double x[90], r[30];
    int64_t body[30];
    ADEM_ASSERT_FAILS(adem_world_spheres_get(x, r, NULL, body, NULL, 29, &n, s.w),
                      ADEM_ERR_CAPACITY, "cap = 29");
    ADEM_OK_OR_FAIL(adem_world_spheres_get(x, r, NULL, body, NULL, 30, &n, s.w));
    ck_assert(r[27] == 0.0018 && r[28] == 0.0015 && r[29] == 0.0012);
    ck_assert(body[0] == 0 && body[26] == 26 && body[27] == s.clump && body[29] == s.clump);
    ck_assert(x[3 * 28] == 0.0045 && x[3 * 28 + 2] == 0.014); /* (before any step) */
    ADEM_ASSERT_FAILS(adem_world_spheres_get(x, NULL, NULL, NULL, NULL, 30, NULL, s.w),
                      ADEM_ERR_NULL, "count");
    ADEM_ASSERT_FAILS(adem_world_spheres_get(x, NULL, NULL, NULL, NULL, 30, &n, NULL),
                      ADEM_ERR_NULL, "world");
    /* a box: six finite faces of its size */
    adem_fixture *box = NULL;
    const double lo[3] = {-0.01, -0.01, 0}, hi[3] = {0.02, 0.03, 0.04};
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, s.w, lo, hi, 2));
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/box.h5", dir);
    adem_snapshot_def def;
    adem_snapshot_def_init(&def);
    adem_snapshot *snap = NULL;
    ADEM_OK_OR_FAIL(adem_snapshot_create(&snap, path, &def));
    ADEM_OK_OR_FAIL(adem_snapshot_fixture_add(snap, box, "box"));
    ADEM_OK_OR_FAIL(adem_snapshot_write(snap, s.w, 0.0));
    adem_snapshot_close(snap);
    hid_t fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t g = H5Gopen2(fid, "step_000000/fixtures/box", H5P_DEFAULT);
    double *p = read_ds(g, "points", H5T_NATIVE_DOUBLE, 24, 3, "m", 4);
    int32_t *wall = read_ds(g, "wall", H5T_NATIVE_INT32, 12, 0, NULL, 4);
    for (int q = 0; q < 24; ++q)
        for (int d = 0; d < 3; ++d) {
            double v = p[3 * q + d];
            /* the corners of the box, to roundings of centre +- half size */
            ck_assert_msg(fabs(v - lo[d]) <= 1e-15 || fabs(v - hi[d]) <= 1e-15,
                          "box vertex %d coordinate %d = %g is no corner", q, d, v);
        }
    for (int q = 0; q < 12; ++q)
        ck_assert_int_eq(wall[q], q / 2);
    free(p), free(wall);
    H5Gclose(g);
    H5Fclose(fid);
    cleanup_dir(dir);
    scene_free(&s);
}
END_TEST

START_TEST(test_bad_input)
{
    snap_scene s = scene_make(), other = scene_make();
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/bad.h5", dir);
    adem_snapshot_def def;
    adem_snapshot_def_init(&def);
    ck_assert(def.version == ADEM_SNAPSHOT_DEF_VERSION && def.one_file_per_step == 0 &&
              def.contacts == 1 && def.deflate == 4);
    adem_snapshot *snap = (adem_snapshot *)&def; /* must come back NULL */
    ADEM_ASSERT_FAILS(adem_snapshot_create(NULL, path, &def), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, NULL, &def), ADEM_ERR_NULL, "path_h5");
    ck_assert(snap == NULL);
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, path, NULL), ADEM_ERR_NULL, "def");
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, "", &def), ADEM_ERR_INVALID, "empty");
    adem_snapshot_def raw;
    memset(&raw, 0, sizeof raw);
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, path, &raw), ADEM_ERR_UNINIT,
                      "adem_snapshot_def_init");
    def.deflate = 10;
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, path, &def), ADEM_ERR_INVALID,
                      "def->deflate = 10");
    def.deflate = -1;
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, path, &def), ADEM_ERR_INVALID,
                      "def->deflate = -1");
    def.deflate = 4;
    def.contacts = 2;
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, path, &def), ADEM_ERR_INVALID,
                      "def->contacts = 2");
    def.contacts = 1;
    def.one_file_per_step = -1;
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, path, &def), ADEM_ERR_INVALID,
                      "def->one_file_per_step = -1");
    def.one_file_per_step = 0;
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, "/nonexistent-adem-dir/x.h5", &def), ADEM_ERR_IO,
                      "/nonexistent-adem-dir/x.h5");
    ck_assert(snap == NULL);
    def.one_file_per_step = 1;
    ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, "/nonexistent-adem-dir/x.h5", &def), ADEM_ERR_IO,
                      "/nonexistent-adem-dir/x.xdmf");
    if (geteuid() != 0) { /* (root writes anywhere) */
        char ro[96], rop[128];
        snprintf(ro, sizeof ro, "%s/ro", dir);
        ck_assert(mkdir(ro, 0500) == 0);
        snprintf(rop, sizeof rop, "%s/x.h5", ro);
        def.one_file_per_step = 0;
        ADEM_ASSERT_FAILS(adem_snapshot_create(&snap, rop, &def), ADEM_ERR_IO, rop);
        rmdir(ro);
    }
    def.one_file_per_step = 0;
    ADEM_OK_OR_FAIL(adem_snapshot_create(&snap, path, &def));
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(NULL, s.floor, "a"), ADEM_ERR_NULL, "s");
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, NULL, "a"), ADEM_ERR_NULL, "fixture");
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, s.floor, NULL), ADEM_ERR_NULL, "name");
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, s.floor, "a/b"), ADEM_ERR_INVALID, "a/b");
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, s.floor, ""), ADEM_ERR_INVALID, "''");
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, s.floor, "x<y"), ADEM_ERR_INVALID, "x<y");
    ADEM_OK_OR_FAIL(adem_snapshot_fixture_add(snap, s.floor, "floor"));
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, s.wheel, "floor"), ADEM_ERR_INVALID,
                      "'floor' is taken");
    ADEM_ASSERT_FAILS(adem_snapshot_fixture_add(snap, s.floor, "floor2"), ADEM_ERR_INVALID,
                      "already added as 'floor'");
    ADEM_ASSERT_FAILS(adem_snapshot_write(NULL, s.w, 0.0), ADEM_ERR_NULL, "s");
    ADEM_ASSERT_FAILS(adem_snapshot_write(snap, NULL, 0.0), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_snapshot_write(snap, s.w, NAN), ADEM_ERR_INVALID, "time = nan");
    ADEM_ASSERT_FAILS(adem_snapshot_write(snap, other.w, 0.0), ADEM_ERR_INVALID,
                      "fixture 'floor' belongs to another world");
    ck_assert_int_eq(adem_snapshot_step_count(snap), 0);
    ADEM_OK_OR_FAIL(adem_snapshot_write(snap, s.w, 0.0));
    ck_assert_int_eq(adem_snapshot_step_count(snap), 1);
    ck_assert_int_eq(adem_snapshot_step_count(NULL), 0);
    adem_snapshot_close(snap);
    adem_snapshot_close(NULL);
    adem_snapshot_def_init(NULL);
    cleanup_dir(dir);
    scene_free(&s);
    scene_free(&other);
}
END_TEST

Suite *snapshot_suite(void)
{
    Suite *s = suite_create("snapshot");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"series", test_series},
        {"series_plain", test_series_plain},
        {"one_file_per_step", test_one_file_per_step},
        {"box_and_spheres_get", test_box_and_spheres_get},
        {"bad_input", test_bad_input},
    };
    for (size_t k = 0; k < sizeof cases / sizeof *cases; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
