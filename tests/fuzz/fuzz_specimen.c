/* libFuzzer target: the specimen HDF5 loader (adem_specimen_load). FUZZ_STRUCTURE = 0: the
 * input is the file itself (seeds: tests/fuzz/make_seeds); 1: the input is an edit script that
 * fz_h5_edit applies to a good file made at start (datasets' values, shapes, types and sizes,
 * attributes, missing, extra and renamed objects, links). A loaded specimen must be consistent:
 * every accessor succeeds with counts that agree, indices in range, finite geometry, its stats
 * can be computed and it can be added to a world. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "specimen/specimen_impl.h"

#ifndef FUZZ_STRUCTURE
#define FUZZ_STRUCTURE 0
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#if FUZZ_STRUCTURE
static uint8_t *good[3];
static size_t good_n[3];

static void load_good(int kind)
{
    if (good[kind]) return;
    /* the seed file of make_seeds when run.sh names its folder, else made here (slow) */
    static const char *const names[3] = {"box.h5", "section.h5", "plane.h5"};
    const char *seeds = getenv("ADEM_FUZZ_SEEDS");
    char p[512];
    if (seeds && *seeds) {
        snprintf(p, sizeof p, "%s/specimen/%s", seeds, names[kind]);
    } else {
        snprintf(p, sizeof p, "%s", fz_path(names[kind]));
        fz_make_specimen(p, kind);
    }
    good[kind] = fz_read_file(p, &good_n[kind]);
}
#endif

static void check(const adem_specimen *s)
{
    int64_t na = adem_specimen_aggregate_count(s), np = adem_specimen_pebble_count(s);
    int64_t nm = adem_specimen_mastic_count(s), nb = adem_specimen_bond_count(s);
    FZ_ASSERT(na >= 0 && np >= 0 && nm >= 0 && nb >= 0, "counts %lld %lld %lld %lld",
              (long long)na, (long long)np, (long long)nm, (long long)nb);
    FZ_ASSERT(np >= na, "%lld pebbles for %lld aggregates", (long long)np, (long long)na);
    double lo[3], hi[3];
    FZ_ASSERT(adem_specimen_bounds(s, lo, hi) == ADEM_OK, "bounds");
    for (int k = 0; k < 3; ++k)
        FZ_ASSERT(isfinite(lo[k]) && isfinite(hi[k]) && lo[k] <= hi[k], "bounds axis %d", k);
    FZ_ASSERT(adem_specimen_mastic_radius(s) > 0, "mastic radius");
    int64_t *off = malloc(((size_t)na + 1) * sizeof *off);
    FZ_ASSERT(adem_specimen_get_pebble_offsets(s, off, (size_t)na + 1) == ADEM_OK, "offsets");
    FZ_ASSERT(off[0] == 0 && off[na] == np, "offset ends");
    for (int64_t a = 0; a < na; ++a) {
        adem_aggregate_info ai;
        FZ_ASSERT(adem_specimen_get_aggregate(s, a, &ai) == ADEM_OK, "aggregate %lld",
                  (long long)a);
        FZ_ASSERT(ai.first_pebble == off[a] && ai.n_pebbles == off[a + 1] - off[a] &&
                      ai.n_pebbles >= 1 && ai.volume > 0,
                  "aggregate %lld", (long long)a);
        size_t nv = 3 * (size_t)(ai.n_vertices > 0 ? ai.n_vertices : 0);
        size_t nf = 3 * (size_t)(ai.n_faces > 0 ? ai.n_faces : 0);
        double *v = malloc((nv + 1) * sizeof *v);
        int32_t *fc = malloc((nf + 1) * sizeof *fc);
        FZ_ASSERT(adem_specimen_get_aggregate_shape(s, a, v, nv, fc, nf) == ADEM_OK, "shape");
        for (size_t k = 0; k < nf; ++k)
            FZ_ASSERT(fc[k] >= 0 && fc[k] < ai.n_vertices, "face index %d", fc[k]);
        free(v), free(fc);
    }
    free(off);
    double *pp = malloc(((size_t)np + 1) * 3 * sizeof *pp), *pr = malloc(((size_t)np + 1) * 8);
    int64_t *pa = malloc(((size_t)np + 1) * sizeof *pa);
    size_t n = 0;
    FZ_ASSERT(adem_specimen_get_pebbles(s, pp, pr, pa, (size_t)np, &n) == ADEM_OK &&
                  n == (size_t)np,
              "pebbles");
    for (size_t i = 0; i < n; ++i)
        FZ_ASSERT(pr[i] > 0 && isfinite(pr[i]) && pa[i] >= 0 && pa[i] < na, "pebble %zu", i);
    free(pp), free(pr), free(pa);
    double *mp = malloc(((size_t)nm + 1) * 3 * sizeof *mp);
    FZ_ASSERT(adem_specimen_get_mastic(s, mp, (size_t)nm, &n) == ADEM_OK && n == (size_t)nm,
              "mastic");
    for (size_t i = 0; i < 3 * n; ++i) FZ_ASSERT(isfinite(mp[i]), "mastic %zu", i / 3);
    free(mp);
    int64_t *bb = malloc(((size_t)nb + 1) * 2 * sizeof *bb);
    int32_t *bp = malloc(((size_t)nb + 1) * 2 * sizeof *bp), *bt = malloc(((size_t)nb + 1) * 4);
    FZ_ASSERT(adem_specimen_get_bonds(s, bb, bp, bt, (size_t)nb, &n) == ADEM_OK &&
                  n == (size_t)nb,
              "bonds");
    for (size_t i = 0; i < 2 * n; ++i)
        FZ_ASSERT(bb[i] >= 0 && bb[i] < na + nm, "bond body %lld", (long long)bb[i]);
    free(bb), free(bp), free(bt);
    /* the statistics, as adem_specimen_stats_get computes them, with 4096 samples of the true
     * volumetrics instead of its 1e6 (which take 16 s here) */
    adem_specimen_stats st;
    FZ_ASSERT(adem_spc_stats(s, 4096, &st) == ADEM_OK, "stats");
    adem_section_info si;
    FZ_ASSERT(adem_specimen_section_info(s, &si) == ADEM_OK, "section info");
    /* into a world: every sphere the file gives must pass the world's own checks */
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.threads = 1;
    adem_world *w = NULL;
    FZ_ASSERT(adem_world_create(&w, &wd) == ADEM_OK, "world");
    adem_material_def md;
    adem_material_def_init(&md);
    adem_world_add_material(w, &md, NULL); /* 0: aggregates */
    adem_world_add_material(w, &md, NULL); /* 1: mastic */
    /* the models the bonds need (Burger's between mastic and anything) */
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    adem_contact_model *lin = NULL, *bur = NULL;
    FZ_ASSERT(adem_contact_model_linear_create(&lin, &ld) == ADEM_OK &&
                  adem_contact_model_burgers_create(&bur, &bd) == ADEM_OK,
              "models");
    adem_world_set_contact_model(w, 0, 0, lin);
    adem_world_set_contact_model(w, 0, 1, bur);
    adem_world_set_contact_model(w, 1, 1, bur);
    adem_contact_model_destroy(lin);
    adem_contact_model_destroy(bur);
    adem_status as = adem_specimen_add_to_world((adem_specimen *)s, w, 0, 1, NULL);
    FZ_ASSERT(as == ADEM_OK || as == ADEM_ERR_INVALID || as == ADEM_ERR_NOMEM,
              "add_to_world: %s", adem_status_name(as));
    adem_world_destroy(w);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = fz_path("in.h5");
#if FUZZ_STRUCTURE
    if (size < 1) return 0;
    int kind = data[0] % 3;
    load_good(kind);
    fz_write_file(path, good[kind], good_n[kind]);
    fz_stream st = {data + 1, size - 1};
    fz_h5_edit(path, &st);
#else
    fz_write_file(path, data, size);
#endif
    adem_specimen *s = NULL;
    adem_status r = adem_specimen_load(&s, path);
    fz_h5_closed("adem_specimen_load");
    if (r) {
        FZ_ASSERT(s == NULL, "a specimen on failure");
        FZ_ASSERT(!strncmp(adem_last_error(), "adem_specimen_load:", 19), "message '%s'",
                  adem_last_error());
        return 0;
    }
    check(s);
    adem_specimen_destroy(s);
    return 0;
}
