#include "broadphase/broadphase.h"

#include <stdatomic.h>
#include <string.h>

#include "core/omp.h"
#include "core/pairmap.h"
#include "core/spinbar.h"

typedef struct bp_bucket {
    const adem_contact_model *model;
    size_t off, n;
    double *state;
    size_t *chunk, nchunk; /* chunk q: pairs [chunk[q], chunk[q + 1]), whole owners */
} bp_bucket;

/* Pairs per kernel chunk (at least; a chunk ends where an owner does). */
#define BP_CHUNK 256

/* rebuild scratch buffers (adem_broadphase.sc) */
enum {
    SC_FILL, SC_TI, SC_TJ, SC_TG, SC_TST, SC_CELLFILL, SC_MATCHED,
    SC_FCELL, SC_FSTART, SC_FITEM, SC_FOFF, SC_FREC, SC_FPACK, SC_FCLUMP, /* the fine search */
    SC_N
};

/* The bonds waiting in a rebuild (bp_queue_bonds), by their lower stable id: pair q of
 * those of id a is ord[start[a] .. start[a + 1]); which of them are made; for each pair
 * listed after the search's in a bucket, its q. */
typedef struct pend_index {
    size_t *start, *ord, *q_of;
    uint8_t *found;
} pend_index;

typedef struct bp_flag {
    _Alignas(64) _Atomic uint64_t done; /* one cache line per thread */
} bp_flag;

/* The pairs of one thread of the fine search: lower index a; key << 32 | upper index b */
typedef struct fine_pairs {
    size_t n, cap;
    uint32_t *a;
    uint64_t *rec;
} fine_pairs;

typedef struct tl_pairs {
    size_t n, cap;
    uint32_t *i, *j;
    int32_t *bk;
    int64_t *tag;
} tl_pairs;

struct adem_broadphase {
    int valid;
    int64_t rebuilds;
    bp_bucket *bk;
    int nbk;
    size_t np, cap_p;
    uint32_t *pi, *pj; /* side 1 (the owner: lower stable id) and side 2 */
    double *shift; /* NULL without periodic axes */
    int64_t *tag;
    double *out, *kst, *ov, *pc; /* out: PAIR_OUT doubles per pair */
    size_t *gstart, cap_gs, cap_ge; /* per sphere: the pairs where it is side 2, */
    uint32_t *gent;                 /* in pair order */
    double *own;   /* per bucket, OWN_W per sphere (pair_batch.own; all markers zero
                      between force evaluations) */
    size_t cap_ownb, own_stride; /* spheres x buckets allocated; spheres per bucket block */
    uint32_t *span; /* 2 per sphere: lowest and highest of its index and its pairs' owners'
                       where it is side 2 (pair_batch.span) */
    uint32_t *nonlocal; /* per sphere: the list of a thread's spheres that gather (at the
                           start of its range) */
    size_t reach_lo, reach_hi; /* the largest i - span[2i] and span[2i + 1] - i: a sphere
                                  of a range [i0, i1) that gathers lies within reach_lo of
                                  i0 or within reach_hi of i1 */
    bp_flag *flag; /* per thread of the team: the last evaluation whose pairs it has run */
    int nflag;
    uint8_t *near; /* per sphere: 1 if it is in some pair */
    size_t cap_own;
    double *x0;
    size_t cap_x0;
    size_t *cell_of, *perm, *cell_start, cap_cells, cap_sph;
    int32_t *img; /* 3 per sphere: periodic image of the sphere's position */
    tl_pairs *tl;
    int ntl;
    fine_pairs *fp; /* per thread of the fine search */
    int nfp;
    pairmap hist;
    int periodic_any;
    double plen[3];
    int64_t broken_gone; /* broken bonds that have left the list */
    int search_mode;     /* bp_search_mode */
    int search_used;     /* the search of the last rebuild: BP_SEARCH_GRID or _FINE */
    /* bonds asked for (bp_bond_pairs) that the list does not hold yet: the next rebuild adds
     * them (stable ids, lower first, and image tag of each) */
    int64_t *pend_sid, *pend_tag;
    size_t npend;
    int64_t pend_added; /* bonds that the last rebuild with some waiting made */
    pend_index pend;    /* their index during a rebuild */
    /* sparse gather: skip the pairs apart while fewer than a quarter of the pairs act (a
     * loose scene); a dense step re-checks every 64 steps. Skipping adds nothing that is not
     * zero, and the switch depends only on global counts, so results do not depend on the
     * thread count. */
    /* written after every evaluation: a line of their own */
    ADEM_LINE_PAD(pad0_);
    uint64_t epoch; /* evaluations with a team so far (bp_forces_end) */
    int sparse, dense_steps;
    ADEM_LINE_PAD(pad1_);
    /* rebuild scratch kept between rebuilds (allocating and freeing ~1 MB per rebuild let
     * the allocator hand pages back and fault them in again: ~1.5 ms per rebuild of 10k
     * spheres on a virtual machine) */
    void *sc[SC_N];
    size_t sc_cap[SC_N];
    double *spool[2]; /* the buckets' states: the current list's and the next one's */
    size_t spool_cap[2];
    int spool_cur;
    /* the buckets of a checkpoint being restored, between bp_ckpt_reserve and _apply */
    bp_bucket *ck_bk;
    int ck_nbk;
};

static void *scratch(adem_broadphase *bp, int k, size_t bytes)
{
    if (bytes > bp->sc_cap[k]) {
        size_t c = bytes + bytes / 4 + 64;
        void *q = realloc(bp->sc[k], c); /* the contents are not kept */
        if (!q) return NULL;
        bp->sc[k] = q, bp->sc_cap[k] = c;
    }
    return bp->sc[k];
}

#define TAG_BIAS 1024
static inline int64_t tag_pack(int a, int b, int c)
{
    return (int64_t)(a + TAG_BIAS) | ((int64_t)(b + TAG_BIAS) << 11) |
           ((int64_t)(c + TAG_BIAS) << 22);
}
static inline void tag_unpack(int64_t t, int *a, int *b, int *c)
{
    *a = (int)(t & 2047) - TAG_BIAS;
    *b = (int)((t >> 11) & 2047) - TAG_BIAS;
    *c = (int)((t >> 22) & 2047) - TAG_BIAS;
}

static void pend_index_free(pend_index *x)
{
    free(x->start), free(x->ord), free(x->q_of), free(x->found);
    memset(x, 0, sizeof *x);
}

adem_status bp_create(adem_broadphase **out)
{
    *out = adem_calloc(1, sizeof **out);
    return *out ? ADEM_OK : ADEM_ERR_NOMEM;
}

/* (the states live in the broadphase's pools) */
static void free_buckets(bp_bucket *bk, int n)
{
    for (int b = 0; b < n; ++b) free(bk[b].chunk);
    free(bk);
}

void bp_destroy(adem_broadphase *bp)
{
    if (!bp) return;
    free_buckets(bp->bk, bp->nbk);
    void *p[] = {bp->pi, bp->pj, bp->shift, bp->tag, bp->out, bp->kst, bp->pc,
                 bp->ov, bp->gstart, bp->gent, bp->x0, bp->cell_of, bp->perm,
                 bp->cell_start, bp->img, bp->own, bp->near, bp->span,
                 bp->nonlocal, bp->flag};
    for (size_t k = 0; k < sizeof p / sizeof p[0]; ++k) free(p[k]);
    for (int k = 0; k < SC_N; ++k) free(bp->sc[k]);
    free(bp->spool[0]), free(bp->spool[1]);
    if (bp->ck_bk) free_buckets(bp->ck_bk, bp->ck_nbk);
    for (int t = 0; t < bp->ntl; ++t) {
        free(bp->tl[t].i), free(bp->tl[t].j), free(bp->tl[t].bk), free(bp->tl[t].tag);
    }
    free(bp->tl);
    for (int t = 0; t < bp->nfp; ++t) free(bp->fp[t].a), free(bp->fp[t].rec);
    free(bp->fp);
    free(bp->pend_sid), free(bp->pend_tag);
    pend_index_free(&bp->pend);
    pairmap_free(&bp->hist);
    free(bp);
}

void bp_invalidate(adem_broadphase *bp) { bp->valid = 0; }

adem_status bp_reserve_threads(adem_broadphase *bp, int threads)
{
    if (threads <= bp->nflag) return ADEM_OK;
    bp_flag *f = aligned_alloc(64, (size_t)threads * sizeof *f);
    if (!f) return adem_fail(ADEM_ERR_NOMEM, "out of memory for %d threads", threads);
    for (int t = 0; t < threads; ++t)
        atomic_init(&f[t].done, t < bp->nflag ? atomic_load(&bp->flag[t].done) : 0);
    free(bp->flag);
    bp->flag = f, bp->nflag = threads;
    return ADEM_OK;
}
int64_t bp_rebuilds(const adem_broadphase *bp) { return bp->rebuilds; }
size_t bp_pairs(const adem_broadphase *bp) { return bp->np; }

size_t bp_active(const adem_broadphase *bp)
{
    size_t n = 0;
    for (size_t c = 0; c < bp->np; ++c) n += bp->kst[c] > 0.0;
    return n;
}

static double max_travel2(const adem_store *s, const double *x0, int threads)
{
    double m = 0.0;
    const double *x = s->x;
    size_t n = s->ns;
#pragma omp parallel for num_threads(threads) reduction(max : m) schedule(static)
    for (size_t i = 0; i < n; ++i) {
        double dx = x[3 * i] - x0[3 * i], dy = x[3 * i + 1] - x0[3 * i + 1],
               dz = x[3 * i + 2] - x0[3 * i + 2];
        double d2 = dx * dx + dy * dy + dz * dz;
        if (!(d2 <= m)) m = d2; /* NaN propagates as "rebuild", and is caught later */
    }
    return m;
}

static adem_status grow_pairs(adem_broadphase *bp, size_t n, int periodic)
{
    if (n <= bp->cap_p && (!periodic || bp->shift)) return ADEM_OK;
    size_t c = bp->cap_p > n ? bp->cap_p : n + n / 4 + 64;
#define G(f, k)                                                                       \
    do {                                                                              \
        void *q_ = adem_realloc(bp->f, c *(k), sizeof *bp->f);                        \
        if (!q_) return ADEM_ERR_NOMEM;                                               \
        bp->f = q_;                                                                   \
    } while (0)
    G(pi, 1); G(pj, 1); G(tag, 1); G(kst, 1); G(ov, 1); G(pc, 1); G(out, PAIR_OUT);
    if (periodic) G(shift, 3);
#undef G
    bp->cap_p = c;
    return ADEM_OK;
}

static adem_status tl_push(tl_pairs *t, uint32_t i, uint32_t j, int32_t b, int64_t tag)
{
    if (t->n == t->cap) {
        size_t c = t->cap ? 2 * t->cap : 1024;
        uint32_t *ni = realloc(t->i, c * sizeof *ni);
        if (ni) t->i = ni;
        uint32_t *nj = realloc(t->j, c * sizeof *nj);
        if (nj) t->j = nj;
        int32_t *nb = realloc(t->bk, c * sizeof *nb);
        if (nb) t->bk = nb;
        int64_t *ng = realloc(t->tag, c * sizeof *ng);
        if (ng) t->tag = ng;
        if (!ni || !nj || !nb || !ng) return ADEM_ERR_NOMEM;
        t->cap = c;
    }
    t->i[t->n] = i, t->j[t->n] = j, t->bk[t->n] = b, t->tag[t->n] = tag;
    t->n++;
    return ADEM_OK;
}

const double *bp_reference(const adem_broadphase *bp, const adem_store *s)
{
    return (bp->valid && !s->sphere_order_changed) ? bp->x0 : NULL;
}

/* Sorts the pairs of each bucket by owner (stably: the search order stays within an owner)
 * and cuts each bucket into chunks of whole owners, so that a kernel call owns its owners. */
static adem_status sort_by_owner(adem_broadphase *bp, bp_bucket *bk, int nb, size_t ns)
{
    size_t nmax = 0, smax = 0;
    for (int b = 0; b < nb; ++b) {
        if (bk[b].n > nmax) nmax = bk[b].n;
        size_t ss = bk[b].model->ops->state_size;
        if (bk[b].n * ss > smax) smax = bk[b].n * ss;
    }
    size_t *fill = scratch(bp, SC_FILL, (ns + 1) * sizeof *fill);
    uint32_t *ti = scratch(bp, SC_TI, (nmax + 1) * sizeof *ti);
    uint32_t *tj = scratch(bp, SC_TJ, (nmax + 1) * sizeof *tj);
    int64_t *tg = scratch(bp, SC_TG, (nmax + 1) * sizeof *tg);
    double *tst = scratch(bp, SC_TST, (smax + 1) * sizeof *tst);
    adem_status st = ADEM_OK;
    if (!fill || !ti || !tj || !tg || !tst) {
        st = adem_fail(ADEM_ERR_NOMEM, "out of memory sorting %zu contact pairs", nmax);
        goto done;
    }
    for (int b = 0; b < nb; ++b) {
        bp_bucket *B = &bk[b];
        size_t ss = B->model->ops->state_size, off = B->off, n = B->n;
        if (n) { /* (no pairs: the arrays may not exist yet) */
            memset(fill, 0, (ns + 1) * sizeof *fill);
            for (size_t k = 0; k < n; ++k) fill[bp->pi[off + k] + 1]++;
            for (size_t i = 0; i < ns; ++i) fill[i + 1] += fill[i];
            for (size_t k = 0; k < n; ++k) {
                size_t d = fill[bp->pi[off + k]]++;
                ti[d] = bp->pi[off + k], tj[d] = bp->pj[off + k], tg[d] = bp->tag[off + k];
                for (size_t q = 0; q < ss; ++q) tst[ss * d + q] = B->state[ss * k + q];
            }
            memcpy(bp->pi + off, ti, n * sizeof *ti);
            memcpy(bp->pj + off, tj, n * sizeof *tj);
            memcpy(bp->tag + off, tg, n * sizeof *tg);
            if (ss) memcpy(B->state, tst, n * ss * sizeof(double));
        }
        /* chunks */
        B->chunk = malloc((n / BP_CHUNK + 2) * sizeof *B->chunk);
        if (!B->chunk) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu contact pairs", n);
            goto done;
        }
        size_t q = 0;
        B->chunk[q++] = off;
        for (size_t k = 1; k < n; ++k)
            if (off + k - B->chunk[q - 1] >= BP_CHUNK && bp->pi[off + k] != bp->pi[off + k - 1])
                B->chunk[q++] = off + k;
        B->chunk[q] = off + n;
        B->nchunk = n ? q : 0;
    }
done:
    return st;
}

int bp_holds(const adem_broadphase *bp, const adem_store *s, double skin,
             double extra_travel, double bound2)
{
    double half = 0.5 * skin - extra_travel;
    return bp->valid && !s->sphere_order_changed && half > 0.0 && bound2 >= 0.0 &&
           bound2 <= half * half;
}

/* Room for the per-sphere arrays of ns spheres (cell of each, the permutation, periodic
 * images, reference positions); what is there is kept. Nonzero: out of memory. */
static int grow_spheres(adem_broadphase *bp, size_t ns)
{
    if (ns + 1 <= bp->cap_sph) return 0;
    size_t c = ns + ns / 4 + 64;
    void *a = realloc(bp->cell_of, c * sizeof(size_t));
    if (a) bp->cell_of = a;
    void *b2 = realloc(bp->perm, c * sizeof(size_t));
    if (b2) bp->perm = b2;
    void *d = realloc(bp->img, 3 * c * sizeof(int32_t));
    if (d) bp->img = d;
    void *e = realloc(bp->x0, 3 * c * sizeof(double));
    if (e) bp->x0 = e;
    if (!a || !b2 || !d || !e) return 1;
    bp->cap_sph = c;
    return 0;
}

/* Room for the per-sphere gather lists of ns spheres, pos pairs and nb buckets (what
 * fill_gather writes); what is there is kept. */
static adem_status reserve_gather(adem_broadphase *bp, size_t ns, size_t pos, int nb)
{
    if (ns + 1 > bp->cap_gs) {
        void *a = realloc(bp->gstart, (ns + 1) * sizeof(size_t));
        if (!a) return adem_fail(ADEM_ERR_NOMEM, "out of memory for gather lists");
        bp->gstart = a;
        bp->cap_gs = ns + 1;
    }
    if (pos + 1 > bp->cap_ge) {
        if (pos > (size_t)UINT32_MAX)
            return adem_fail(ADEM_ERR_CAPACITY, "%zu contact pairs exceed the limit of %lu", pos,
                             (unsigned long)UINT32_MAX);
        void *a = realloc(bp->gent, (pos + 1) * sizeof(uint32_t));
        if (!a) return adem_fail(ADEM_ERR_NOMEM, "out of memory for gather lists");
        bp->gent = a;
        bp->cap_ge = pos + 1;
    }
    if (ns + 1 > bp->cap_own) {
        size_t c = ns + ns / 4 + 64;
        uint8_t *nr = malloc(c);
        uint32_t *sp = malloc(2 * c * sizeof *sp), *nl = malloc(c * sizeof *nl);
        if (!nr || !sp || !nl) {
            free(nr), free(sp), free(nl);
            return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu spheres", ns);
        }
        /* (kept: the store points to it until fill_gather writes it again) */
        if (bp->near) memcpy(nr, bp->near, bp->cap_own);
        free(bp->near), free(bp->span), free(bp->nonlocal);
        bp->near = nr, bp->span = sp, bp->nonlocal = nl, bp->cap_own = c;
    }
    /* the run sums of the owners a thread does not add at once: one block per bucket (zero
     * pages until used: only spheres near the ends of the threads' ranges are) */
    size_t nown = (ns + 1) * (size_t)(nb > 0 ? nb : 1);
    if (nown > bp->cap_ownb) {
        double *o = adem_calloc(nown * OWN_W, sizeof *o);
        if (!o) return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu spheres", ns);
        free(bp->own);
        bp->own = o, bp->cap_ownb = nown;
    }
    return ADEM_OK;
}

/* The per-sphere gather lists: the pairs where the sphere is side 2, in pair order; the
 * owner sums; which spheres have neighbours (after reserve_gather; bp->perm has room for
 * ns + 1). */
static void fill_gather(adem_broadphase *bp, adem_store *s, size_t ns, size_t pos)
{
    bp->own_stride = ns + 1;
    for (size_t i = 0; i < ns; ++i) bp->span[2 * i] = bp->span[2 * i + 1] = (uint32_t)i;
    memset(bp->near, 0, ns);
    memset(bp->gstart, 0, (ns + 1) * sizeof(size_t));
    for (size_t c = 0; c < pos; ++c) {
        uint32_t i = bp->pi[c], j = bp->pj[c];
        bp->gstart[j + 1]++;
        bp->near[i] = bp->near[j] = 1;
        if (i < bp->span[2 * j]) bp->span[2 * j] = i;
        if (i > bp->span[2 * j + 1]) bp->span[2 * j + 1] = i;
    }
    size_t rlo = 0, rhi = 0;
    for (size_t i = 0; i < ns; ++i) {
        size_t a = i - bp->span[2 * i], b = bp->span[2 * i + 1] - i;
        rlo = a > rlo ? a : rlo, rhi = b > rhi ? b : rhi;
    }
    bp->reach_lo = rlo, bp->reach_hi = rhi;
    for (size_t i = 0; i < ns; ++i) bp->gstart[i + 1] += bp->gstart[i];
    size_t *fillg = bp->perm; /* reuse as the fill pointers */
    memcpy(fillg, bp->gstart, ns * sizeof(size_t));
    for (size_t c = 0; c < pos; ++c) bp->gent[fillg[bp->pj[c]]++] = (uint32_t)c;
    s->near = bp->near;
}

/* What both pair searches read: the spheres (sorted by cell of the grid below), the model
 * buckets, the grid (cells >= 2 r_max + skin, `nc` per axis over [lo, hi]) and each
 * sphere's cell in it. */
typedef struct search_ctx {
    adem_broadphase *bp;
    const adem_store *s;
    const bp_config *cfg;
    const int32_t *bk_of; /* bucket of the material pair (m1 nm + m2), -1: none */
    int nm;
    int nc[3];
    double lo[3], hi[3];
    const size_t *cell_of, *cstart;
} search_ctx;

/* The pair search on the grid itself: each sphere i visits the 27 cells around its own and
 * lists the pairs (i, j > i) closer than r_i + r_j + skin, by cell of the stencil (z, y, x
 * offsets -1, 0, 1 in that order) and by j. Thread t lists the pairs of its static chunk of
 * spheres in bp->tl[t]. Nonzero: out of memory. */
static int coarse_search(const search_ctx *sc, int threads)
{
    adem_broadphase *bp = sc->bp;
    const adem_store *s = sc->s;
    const bp_config *cfg = sc->cfg;
    const int32_t *bk_of = sc->bk_of;
    const int nm = sc->nm;
    const int *nc = sc->nc;
    const size_t *cell_of = sc->cell_of, *cstart = sc->cstart;
    const size_t ns = s->ns;
    const double skin = cfg->skin;
    int oom = 0;
#pragma omp parallel num_threads(threads) reduction(| : oom)
    {
        int tid = adem_omp_thread();
        tl_pairs *tl = &bp->tl[tid];
#pragma omp for schedule(static)
        for (size_t i = 0; i < ns; ++i) {
            size_t c = cell_of[i];
            int cx = (int)(c % nc[0]), cy = (int)((c / nc[0]) % nc[1]),
                cz = (int)(c / ((size_t)nc[0] * nc[1]));
            const double *xi = s->x + 3 * i;
            double ri = s->r[i];
            int32_t mi = s->mat[i], gi = s->clump[i];
            for (int oz = -1; oz <= 1; ++oz) {
                int qz = cz + oz, sz = 0;
                if (qz < 0 || qz >= nc[2]) {
                    if (!cfg->periodic[2]) continue;
                    sz = qz < 0 ? -1 : 1;
                    qz -= sz * nc[2];
                }
                for (int oy = -1; oy <= 1; ++oy) {
                    int qy = cy + oy, sy = 0;
                    if (qy < 0 || qy >= nc[1]) {
                        if (!cfg->periodic[1]) continue;
                        sy = qy < 0 ? -1 : 1;
                        qy -= sy * nc[1];
                    }
                    for (int ox = -1; ox <= 1; ++ox) {
                        int qx = cx + ox, sx = 0;
                        if (qx < 0 || qx >= nc[0]) {
                            if (!cfg->periodic[0]) continue;
                            sx = qx < 0 ? -1 : 1;
                            qx -= sx * nc[0];
                        }
                        /* with one or two cells on a periodic axis, the same cell is met with
                         * different image shifts: each (cell, shift) is a distinct image */
                        size_t q = ((size_t)qz * nc[1] + qy) * nc[0] + qx;
                        int tg[3] = {sx, sy, sz};
                        /* each pair once, from its lower index: j > i (a sphere never
                         * touches its own image) */
                        for (size_t j = cstart[q] > i ? cstart[q] : i + 1; j < cstart[q + 1];
                             ++j) {
                            if (gi >= 0 && s->clump[j] == gi) continue;
                            int32_t b = bk_of[mi * nm + s->mat[j]];
                            if (b < 0) continue;
                            double d[3], d2 = 0.0;
                            int T[3];
                            for (int k = 0; k < 3; ++k) {
                                T[k] = 0;
                                d[k] = s->x[3 * j + k] - xi[k];
                                if (cfg->periodic[k]) {
                                    T[k] = tg[k] - bp->img[3 * j + k] + bp->img[3 * i + k];
                                    d[k] += T[k] * bp->plen[k];
                                }
                                d2 += d[k] * d[k];
                            }
                            double rc = ri + s->r[j] + skin;
                            if (d2 >= rc * rc) continue;
                            size_t a1 = i, a2 = j;
                            if (s->sid[j] < s->sid[i]) {
                                a1 = j, a2 = i;
                                T[0] = -T[0], T[1] = -T[1], T[2] = -T[2];
                            }
                            if (tl_push(tl, (uint32_t)a1, (uint32_t)a2, b,
                                        tag_pack(T[0], T[1], T[2])))
                                oom = 1;
                        }
                    }
                }
            }
        }
    }
    return oom;
}

/* The cell of the fine search (fine_search), or 0 where the grid's own search is the one to
 * use. The grid's cells are sized by the largest sphere: among spheres of very different
 * sizes (aggregate pebbles of several millimetres and 1 mm mastic balls) a small sphere meets
 * hundreds of others in its 27 cells, nearly all too far. The fine cell is sized by the
 * median sphere (2 r_med + skin, r_med from a sample of at most 1024 spheres in store
 * order); it is used where the grid's cells are at least twice as wide. */
static double fine_cell(const adem_broadphase *bp, const adem_store *s, double skin, double cut)
{
    if (bp->search_mode == BP_SEARCH_GRID || s->ns < 2) return 0.0;
    enum { NSAMPLE = 1024 };
    double r[NSAMPLE];
    size_t step = s->ns / NSAMPLE + 1, n = 0;
    for (size_t i = 0; i < s->ns && n < NSAMPLE; i += step) r[n++] = s->r[i];
    for (size_t i = 1; i < n; ++i) /* (insertion sort: a few hundred thousand steps at most) */
        for (size_t k = i; k > 0 && r[k - 1] > r[k]; --k) {
            double t = r[k];
            r[k] = r[k - 1], r[k - 1] = t;
        }
    double h = 2.0 * r[n / 2] + skin;
    if (bp->search_mode == BP_SEARCH_FINE) return h;
    return cut >= 2.0 * h ? h : 0.0;
}

/* The cell of a sphere along one axis of n cells: floor(t) clamped to [0, n), t the distance
 * from the grid's low end in cells. The clamp is made in double, before the cast: along an
 * axis where every centre has the same coordinate (a plane section, a single sphere) the
 * extent and the cell size are 0 and t is 0/0 = NaN, which lands in cell 0 (casting a NaN
 * to an integer is undefined). */
static inline long cell_index(double t, int n)
{
    t = floor(t);
    return t >= 1.0 ? (t < (double)n ? (long)t : n - 1) : 0;
}

static inline int floor_div(int q, int n) { return q >= 0 ? q / n : -((n - 1 - q) / n); }

/* Distance from x to the interval [c, c + h] (0 inside). */
static inline double box_gap(double x, double c, double h)
{
    return x < c ? c - x : x > c + h ? x - c - h : 0.0;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

/* The pair search on a finer grid (cells of about hf), with the result of coarse_search to
 * the bit: the same pairs, tags and order. Each pair is found from its larger sphere (of
 * equal radii, the lower index), which visits the fine cells within 2 r + skin of its centre
 * (any partner is no larger); so a small sphere looks at 27 small cells and only the few
 * large ones look farther. Each pair then gets the key of coarse_search's order, (lower
 * index a, stencil cell of the grid seen from a, upper index b): the distance test is
 * written as coarse_search writes it from a (the same doubles), a pair whose grid cells are
 * not neighbours (which coarse_search cannot see) is left out, and the pairs are sorted by
 * key: counted per a in a first pass, placed in a second, sorted within each a. */
static int fine_search(const search_ctx *sc, double hf, int threads)
{
    adem_broadphase *bp = sc->bp;
    const adem_store *s = sc->s;
    const bp_config *cfg = sc->cfg;
    const size_t ns = s->ns;
    const int32_t *bk_of = sc->bk_of;
    const int nm = sc->nm;
    const int *nc = sc->nc;
    const size_t *cell_of = sc->cell_of;
    const int32_t *img = bp->img;
    const double skin = cfg->skin;
    int nf[3];
    double hk[3];
    for (int k = 0; k < 3; ++k) {
        /* (the ratio in double: spheres far apart would overflow an int) */
        double len = sc->hi[k] - sc->lo[k], q = len / hf;
        nf[k] = !(len > hf) ? 1 : q >= 1000000.0 ? 1000000 : (int)q;
    }
    while ((size_t)nf[0] * nf[1] * nf[2] > 4 * ns + 64)
        for (int k = 0; k < 3; ++k)
            if (nf[k] > 1) nf[k] = (nf[k] * 4) / 5 > 0 ? (nf[k] * 4) / 5 : 1;
    for (int k = 0; k < 3; ++k) hk[k] = (sc->hi[k] - sc->lo[k]) / nf[k];
    const size_t ncf = (size_t)nf[0] * nf[1] * nf[2];
    size_t *fcell = scratch(bp, SC_FCELL, (ns + 1) * sizeof *fcell);
    size_t *fstart = scratch(bp, SC_FSTART, (ncf + 2) * sizeof *fstart);
    uint32_t *fitem = scratch(bp, SC_FITEM, (ns + 1) * sizeof *fitem);
    size_t *off = scratch(bp, SC_FOFF, (ns + 2) * sizeof *off);
    double *fpk = scratch(bp, SC_FPACK, (4 * ns + 4) * sizeof *fpk);
    int32_t *fgc = scratch(bp, SC_FCLUMP, (ns + 1) * sizeof *fgc);
    if (!fcell || !fstart || !fitem || !off || !fpk || !fgc) return 1;
    for (size_t i = 0; i < ns; ++i) {
        size_t q[3];
        for (int k = 0; k < 3; ++k) {
            double xk = s->x[3 * i + k];
            if (cfg->periodic[k]) xk -= floor((xk - sc->lo[k]) / bp->plen[k]) * bp->plen[k];
            q[k] = (size_t)cell_index((xk - sc->lo[k]) / hk[k], nf[k]);
        }
        fcell[i] = (q[2] * nf[1] + q[1]) * nf[0] + q[0];
    }
    memset(fstart, 0, (ncf + 2) * sizeof *fstart);
    for (size_t i = 0; i < ns; ++i) fstart[fcell[i] + 2]++;
    for (size_t c = 0; c < ncf; ++c) fstart[c + 2] += fstart[c + 1];
    for (size_t i = 0; i < ns; ++i) fitem[fstart[fcell[i] + 1]++] = (uint32_t)i;
    /* (now fstart[c] is the start of cell c: spheres in increasing index within a cell);
     * what the candidate tests read, in that order: centre and radius, clump */
    for (size_t e = 0; e < ns; ++e) {
        size_t i = fitem[e];
        fpk[4 * e] = s->x[3 * i], fpk[4 * e + 1] = s->x[3 * i + 1];
        fpk[4 * e + 2] = s->x[3 * i + 2], fpk[4 * e + 3] = s->r[i];
        fgc[e] = s->clump[i];
    }
    const int periodic_any = cfg->periodic[0] || cfg->periodic[1] || cfg->periodic[2];
    /* the pairs as each thread finds them: (a, key << 32 | b) */
    if (bp->nfp < threads) {
        fine_pairs *t = realloc(bp->fp, threads * sizeof *t);
        if (!t) return 1;
        memset(t + bp->nfp, 0, (threads - bp->nfp) * sizeof *t);
        bp->fp = t, bp->nfp = threads;
    }
    int oom = 0;
#pragma omp parallel num_threads(threads) reduction(| : oom)
    {
        fine_pairs *fp = &bp->fp[adem_omp_thread()];
        fp->n = 0;
        /* (u in the order of the fine cells: neighbours share the cells they visit) */
#pragma omp for schedule(dynamic, 256)
        for (size_t eu = 0; eu < ns; ++eu) {
            const size_t u = fitem[eu];
            const double ru = s->r[u], R = 2.0 * ru + skin;
            const int32_t gu = s->clump[u];
            const double *xu = s->x + 3 * u;
            int cu[3], lo[3], hi[3];
            size_t fc = fcell[u];
            cu[0] = (int)(fc % nf[0]), cu[1] = (int)((fc / nf[0]) % nf[1]);
            cu[2] = (int)(fc / ((size_t)nf[0] * nf[1]));
            /* u's centre in the frame of the cells (periodic axes: wrapped as for its cell),
             * so that cells farther than the reach (with a margin for rounding) are skipped */
            double xw[3];
            const double Rc = 1.000001 * R + 1e-12;
            for (int k = 0; k < 3; ++k) {
                xw[k] = xu[k];
                if (cfg->periodic[k])
                    xw[k] -= floor((xw[k] - sc->lo[k]) / bp->plen[k]) * bp->plen[k];
            }
            for (int k = 0; k < 3; ++k) {
                /* (an axis of one cell: all its spheres in it; the extent may be 0, the
                 * spheres of a plane section. The reach in cells in double: a sphere many
                 * cells across would overflow an int; nf + 1 cells reach every cell, and on a
                 * periodic axis R <= the period, so there it is never more than nf + 1) */
                double reach = ceil(R / hk[k]);
                int n = nf[k] == 1 && !cfg->periodic[k] ? 0
                        : reach < (double)nf[k] + 1.0   ? (int)reach
                                                        : nf[k] + 1;
                lo[k] = cu[k] - n, hi[k] = cu[k] + n;
                if (!cfg->periodic[k]) {
                    if (lo[k] < 0) lo[k] = 0;
                    if (hi[k] > nf[k] - 1) hi[k] = nf[k] - 1;
                }
            }
            for (int fz = lo[2]; fz <= hi[2]; ++fz) {
                int sf[3], q[3];
                sf[2] = floor_div(fz, nf[2]), q[2] = fz - sf[2] * nf[2];
                double gz = box_gap(xw[2], sc->lo[2] + fz * hk[2], hk[2]);
                if (gz > Rc) continue;
                for (int fy = lo[1]; fy <= hi[1]; ++fy) {
                    sf[1] = floor_div(fy, nf[1]), q[1] = fy - sf[1] * nf[1];
                    double gy = box_gap(xw[1], sc->lo[1] + fy * hk[1], hk[1]);
                    if (gz * gz + gy * gy > Rc * Rc) continue;
                    for (int fx = lo[0]; fx <= hi[0]; ++fx) {
                        sf[0] = floor_div(fx, nf[0]), q[0] = fx - sf[0] * nf[0];
                        double gx = box_gap(xw[0], sc->lo[0] + fx * hk[0], hk[0]);
                        if (gz * gz + gy * gy + gx * gx > Rc * Rc) continue;
                        size_t cell = ((size_t)q[2] * nf[1] + q[1]) * nf[0] + q[0];
                        for (size_t e = fstart[cell]; e < fstart[cell + 1]; ++e) {
                            const double *pv = fpk + 4 * e;
                            const double rv = pv[3];
                            size_t v = fitem[e];
                            if (rv > ru || (rv == ru && v <= u)) continue;
                            if (gu >= 0 && fgc[e] == gu) continue;
                            /* a cheap first test, from u (the exact one follows) */
                            double g2 = 0.0;
                            for (int k = 0; k < 3; ++k) {
                                double d = pv[k] - xu[k];
                                if (periodic_any && cfg->periodic[k])
                                    d += (sf[k] - img[3 * v + k] + img[3 * u + k]) * bp->plen[k];
                                g2 += d * d;
                            }
                            double rg = 1.000001 * (ru + rv + skin);
                            if (g2 >= rg * rg) continue;
                            size_t a = u < v ? u : v, b = u < v ? v : u;
                            if (bk_of[s->mat[a] * nm + s->mat[b]] < 0) continue;
                            /* as coarse_search tests the pair from a */
                            double d2 = 0.0;
                            int T[3];
                            for (int k = 0; k < 3; ++k) {
                                T[k] = 0;
                                double d = s->x[3 * b + k] - s->x[3 * a + k];
                                if (cfg->periodic[k]) {
                                    int t = sf[k] - img[3 * v + k] + img[3 * u + k];
                                    T[k] = a == u ? t : -t;
                                    d += T[k] * bp->plen[k];
                                }
                                d2 += d * d;
                            }
                            double rc = s->r[a] + s->r[b] + skin;
                            if (d2 >= rc * rc) continue;
                            /* the grid's stencil cell of b's image seen from a */
                            size_t ca = cell_of[a], cb = cell_of[b];
                            int key = 0, near = 1;
                            for (int k = 2; k >= 0; --k) {
                                size_t div = k == 0 ? 1 : k == 1 ? (size_t)nc[0]
                                                                 : (size_t)nc[0] * nc[1];
                                int ia = (int)((ca / div) % nc[k]), ib = (int)((cb / div) % nc[k]);
                                int tg = cfg->periodic[k]
                                             ? T[k] + img[3 * b + k] - img[3 * a + k]
                                             : 0;
                                int o = ib + tg * nc[k] - ia;
                                near &= o >= -1 && o <= 1;
                                key = 3 * key + o + 1;
                            }
                            if (!near) continue;
                            if (fp->n == fp->cap) {
                                size_t c = fp->cap ? 2 * fp->cap : 4096;
                                uint32_t *na = realloc(fp->a, c * sizeof *na);
                                if (na) fp->a = na;
                                uint64_t *nr = realloc(fp->rec, c * sizeof *nr);
                                if (nr) fp->rec = nr;
                                if (!na || !nr) {
                                    oom = 1;
                                    continue;
                                }
                                fp->cap = c;
                            }
                            fp->a[fp->n] = (uint32_t)a;
                            fp->rec[fp->n++] = ((uint64_t)key << 32) | (uint64_t)b;
                        }
                    }
                }
            }
        }
    }
    if (oom) return 1;
    /* counting sort by a */
    memset(off, 0, (ns + 2) * sizeof *off);
    for (int t = 0; t < threads; ++t)
        for (size_t k = 0; k < bp->fp[t].n; ++k) off[bp->fp[t].a[k] + 1]++;
    for (size_t a = 0; a < ns; ++a) off[a + 1] += off[a];
    uint64_t *rec = scratch(bp, SC_FREC, (off[ns] + 1) * sizeof *rec);
    if (!rec) return 1;
    for (int t = 0; t < threads; ++t)
        for (size_t k = 0; k < bp->fp[t].n; ++k) rec[off[bp->fp[t].a[k]]++] = bp->fp[t].rec[k];
    /* now the pairs of a are rec[a ? off[a - 1] : 0 .. off[a]) */
#pragma omp parallel for num_threads(threads) schedule(dynamic, 256)
    for (size_t a = 0; a < ns; ++a) {
        size_t g0 = a ? off[a - 1] : 0, n = off[a] - g0;
        uint64_t *g = rec + g0;
        if (n > 32) {
            qsort(g, n, sizeof *g, cmp_u64);
        } else {
            for (size_t i = 1; i < n; ++i)
                for (size_t k = i; k > 0 && g[k - 1] > g[k]; --k) {
                    uint64_t t = g[k];
                    g[k] = g[k - 1], g[k - 1] = t;
                }
        }
    }
#pragma omp parallel num_threads(threads) reduction(| : oom)
    {
        tl_pairs *tl = &bp->tl[adem_omp_thread()];
#pragma omp for schedule(static)
        for (size_t a = 0; a < ns; ++a) {
            size_t ca = cell_of[a];
            int ia[3] = {(int)(ca % nc[0]), (int)((ca / nc[0]) % nc[1]),
                         (int)(ca / ((size_t)nc[0] * nc[1]))};
            for (size_t e = a ? off[a - 1] : 0; e < off[a]; ++e) {
                size_t b = (size_t)(rec[e] & 0xffffffffu), cb = cell_of[b];
                int key = (int)(rec[e] >> 32);
                int o[3] = {key % 3 - 1, (key / 3) % 3 - 1, key / 9 - 1};
                int ib[3] = {(int)(cb % nc[0]), (int)((cb / nc[0]) % nc[1]),
                             (int)(cb / ((size_t)nc[0] * nc[1]))};
                int T[3];
                for (int k = 0; k < 3; ++k)
                    T[k] = cfg->periodic[k] ? (ia[k] + o[k] - ib[k]) / nc[k] - img[3 * b + k] +
                                                  img[3 * a + k]
                                            : 0;
                int32_t bk = bk_of[s->mat[a] * nm + s->mat[b]];
                size_t a1 = a, a2 = b;
                if (s->sid[b] < s->sid[a]) {
                    a1 = b, a2 = a;
                    T[0] = -T[0], T[1] = -T[1], T[2] = -T[2];
                }
                if (tl_push(tl, (uint32_t)a1, (uint32_t)a2, bk, tag_pack(T[0], T[1], T[2])))
                    oom = 1;
            }
        }
    }
    return oom;
}

void bp_set_search(adem_broadphase *bp, bp_search_mode mode)
{
    bp->search_mode = mode;
    bp->valid = 0;
}

bp_search_mode bp_search_used(const adem_broadphase *bp)
{
    return (bp_search_mode)bp->search_used;
}

uint64_t bp_list_hash(const adem_broadphase *bp, const adem_store *s)
{
    uint64_t h = 0xCBF29CE484222325ull;
    for (int b = 0; b < bp->nbk; ++b)
        for (size_t k = 0; k < bp->bk[b].n; ++k) {
            size_t c = bp->bk[b].off + k;
            uint64_t v[4] = {(uint64_t)b, (uint64_t)s->sid[bp->pi[c]],
                             (uint64_t)s->sid[bp->pj[c]], (uint64_t)bp->tag[c]};
            for (int q = 0; q < 4; ++q) h = (h ^ v[q]) * 0x100000001B3ull;
        }
    return h;
}

/* The gap |x2 - x1 + image| - r1 - r2 of spheres i1, i2 with image tag `tag`. */
static double pair_gap(const adem_broadphase *bp, const adem_store *s, const bp_config *cfg,
                       size_t i1, size_t i2, int64_t tag)
{
    int T[3];
    tag_unpack(tag, &T[0], &T[1], &T[2]);
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
        double d = s->x[3 * i2 + k] - s->x[3 * i1 + k];
        if (cfg->periodic[k]) d += T[k] * bp->plen[k];
        d2 += d * d;
    }
    return sqrt(d2) - s->r[i1] - s->r[i2];
}

static adem_status pend_index_make(pend_index *x, const adem_broadphase *bp, int64_t nsid)
{
    const size_t n = bp->npend;
    x->start = calloc((size_t)nsid + 2, sizeof *x->start);
    x->ord = malloc((n + 1) * sizeof *x->ord);
    x->q_of = malloc((n + 1) * sizeof *x->q_of);
    x->found = calloc(n + 1, 1);
    if (!x->start || !x->ord || !x->q_of || !x->found) {
        pend_index_free(x);
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu new bonds", n);
    }
    for (size_t q = 0; q < n; ++q) x->start[bp->pend_sid[2 * q] + 2]++;
    for (int64_t a = 0; a < nsid; ++a) x->start[a + 2] += x->start[a + 1];
    for (size_t q = 0; q < n; ++q) x->ord[x->start[bp->pend_sid[2 * q] + 1]++] = q;
    return ADEM_OK;
}

/* The waiting pair (a, b, tag), or SIZE_MAX. */
static size_t pend_find(const pend_index *x, const adem_broadphase *bp, int64_t a, int64_t b,
                        int64_t tag)
{
    for (size_t e = x->start[a]; e < x->start[a + 1]; ++e) {
        size_t q = x->ord[e];
        if (bp->pend_sid[2 * q + 1] == b && bp->pend_tag[q] == tag) return q;
    }
    return SIZE_MAX;
}

/* The new bonds (bp_queue_bonds) of bucket B in a rebuild: the pairs the search found
 * ([off, off + nfound)) that wait to be bonded are bonded where they are; the others were
 * listed at [pend0, pend1) (pair c is the waiting pair x->q_of[c - pend0]): they move down
 * to `kept` as bonds at their present distance. Returns the end of the bucket's pairs. */
static size_t new_bonds(adem_broadphase *bp, const adem_store *s, const bp_config *cfg,
                        bp_bucket *B, size_t nfound, size_t pend0, size_t pend1, size_t kept,
                        pend_index *x, int64_t *added)
{
    if (!bp->npend) return kept;
    const law_ops *ops = B->model->ops;
    const size_t ss = ops->state_size;
    uint8_t *found = x->found;
    for (size_t k = 0; k < nfound; ++k) {
        size_t c = B->off + k;
        size_t q = pend_find(x, bp, s->sid[bp->pi[c]], s->sid[bp->pj[c]], bp->tag[c]);
        if (q == SIZE_MAX) continue;
        found[q] = 1;
        double *st = B->state + ss * k;
        if (!ops->bond || ops->bond_state(st) != 0) continue;
        ops->bond(B->model->params, st, -pair_gap(bp, s, cfg, bp->pi[c], bp->pj[c], bp->tag[c]));
        ++*added;
    }
    for (size_t c = pend0; c < pend1; ++c) {
        size_t q = x->q_of[c - pend0];
        if (found[q] || !ops->bond) continue;
        found[q] = 1; /* (a pair asked for twice is bonded once) */
        bp->pi[kept] = bp->pi[c], bp->pj[kept] = bp->pj[c], bp->tag[kept] = bp->tag[c];
        double *st = B->state + ss * (kept - B->off);
        memset(st, 0, ss * sizeof(double));
        ops->bond(B->model->params, st, -pair_gap(bp, s, cfg, bp->pi[c], bp->pj[c], bp->tag[c]));
        ++*added;
        ++kept;
    }
    return kept;
}

/* First pair of bucket B whose owner is at or after sphere i (B->off + B->n if none). */
static size_t pair_at(const adem_broadphase *bp, const bp_bucket *B, size_t i);

adem_status bp_bond_pairs(adem_broadphase *bp, const adem_store *s, const int64_t *sid_pairs,
                          const int64_t *tags, size_t n, int64_t *bonded, size_t *waiting)
{
    *bonded = 0, *waiting = 0;
    int64_t *idx = malloc(((size_t)s->next_sid + 1) * sizeof *idx);
    size_t *wait = malloc((n + 1) * sizeof *wait);
    if (!idx || !wait) {
        free(idx), free(wait);
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu bonds", n);
    }
    for (int64_t q = 0; q < s->next_sid; ++q) idx[q] = -1;
    for (size_t i = 0; i < s->ns; ++i) idx[s->sid[i]] = (int64_t)i;
    size_t nw = 0;
    int64_t nb = 0;
    for (size_t q = 0; q < n; ++q) {
        /* the pair in the list: among its owner's pairs (the lists are sorted by owner) */
        int64_t i = idx[sid_pairs[2 * q]], j = idx[sid_pairs[2 * q + 1]];
        bp_bucket *B = NULL;
        size_t c = 0;
        for (int b = 0; b < bp->nbk && !B && i >= 0 && j >= 0; ++b) {
            const bp_bucket *C = &bp->bk[b];
            for (size_t e = pair_at(bp, C, (size_t)i); e < C->off + C->n && bp->pi[e] == i; ++e)
                if (bp->pj[e] == j && bp->tag[e] == tags[q]) {
                    B = &bp->bk[b], c = e;
                    break;
                }
        }
        if (!B) {
            wait[nw++] = q;
            continue;
        }
        size_t k = c - B->off;
        const law_ops *ops = B->model->ops;
        double *sv = B->state + ops->state_size * k;
        if (!ops->bond || ops->bond_state(sv) != 0) continue;
        double d2 = 0.0;
        for (int d = 0; d < 3; ++d) {
            double x = s->x[3 * bp->pj[c] + d] - s->x[3 * bp->pi[c] + d] +
                       (bp->periodic_any ? bp->shift[3 * c + d] : 0.0);
            d2 += x * x;
        }
        double g = sqrt(d2) - s->r[bp->pi[c]] - s->r[bp->pj[c]]; /* (as bp_bond has it) */
        ops->bond(B->model->params, sv, -g);
        ++nb;
    }
    free(idx);
    adem_status st = ADEM_OK;
    if (nw) {
        /* (the pairs waiting, in a list of their own: wait[] indexes the caller's) */
        int64_t *ws = malloc(2 * nw * sizeof *ws), *wt = malloc(nw * sizeof *wt);
        if (!ws || !wt) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu bonds", nw);
        } else {
            for (size_t k = 0; k < nw; ++k) {
                ws[2 * k] = sid_pairs[2 * wait[k]], ws[2 * k + 1] = sid_pairs[2 * wait[k] + 1];
                wt[k] = tags[wait[k]];
            }
            st = bp_queue_bonds(bp, ws, wt, nw);
        }
        free(ws), free(wt);
    }
    free(wait);
    if (st) return st;
    *bonded = nb, *waiting = nw;
    return ADEM_OK;
}

adem_status bp_queue_bonds(adem_broadphase *bp, const int64_t *sid_pairs, const int64_t *tags,
                           size_t n)
{
    if (!n) return ADEM_OK;
    int64_t *ps = realloc(bp->pend_sid, 2 * n * sizeof *ps);
    if (ps) bp->pend_sid = ps;
    int64_t *pt = realloc(bp->pend_tag, n * sizeof *pt);
    if (pt) bp->pend_tag = pt;
    if (!ps || !pt) return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu bonds", n);
    memcpy(bp->pend_sid, sid_pairs, 2 * n * sizeof *ps);
    memcpy(bp->pend_tag, tags, n * sizeof *pt);
    bp->npend = n, bp->pend_added = 0;
    bp->valid = 0;
    return ADEM_OK;
}

int bp_valid(const adem_broadphase *bp) { return bp->valid; }

int64_t bp_bonds_added(const adem_broadphase *bp) { return bp->pend_added; }

int64_t bp_tag_pack(const int T[3]) { return tag_pack(T[0], T[1], T[2]); }
void bp_tag_unpack(int64_t tag, int T[3]) { tag_unpack(tag, &T[0], &T[1], &T[2]); }

adem_status bp_update(adem_broadphase *bp, adem_store *s, const bp_config *cfg,
                      double extra_travel, double bound2, int *rebuilt, double *exact2)
{
    *rebuilt = 0;
    *exact2 = -1.0;
    size_t ns = s->ns;
    if (bp_holds(bp, s, cfg->skin, extra_travel, bound2)) return ADEM_OK;
    if (bp->valid && !s->sphere_order_changed) {
        double half = 0.5 * cfg->skin - extra_travel;
        /* the bound does not tell: measure */
        double travel2 = *exact2 = max_travel2(s, bp->x0, cfg->threads);
        if (half > 0.0 && travel2 <= half * half) return ADEM_OK;
    }
    int threads = cfg->threads;
    int nm = cfg->nmat;
    if (ns > (size_t)UINT32_MAX)
        return adem_fail(ADEM_ERR_CAPACITY, "neighbour search: %zu spheres exceed the limit of "
                         "%lu", ns, (unsigned long)UINT32_MAX);

    /* 1. buckets: distinct models of the table in order of first appearance */
    bp_bucket *nbk = adem_calloc((size_t)nm * nm + 1, sizeof *nbk);
    int32_t *bk_of = adem_calloc((size_t)nm * nm + 1, sizeof *bk_of);
    if (!nbk || !bk_of) {
        free(nbk), free(bk_of);
        return ADEM_ERR_NOMEM;
    }
    int nb = 0;
    for (int a = 0; a < nm * nm; ++a) {
        const adem_contact_model *m = cfg->table[a];
        bk_of[a] = -1;
        if (!m) continue;
        int b = 0;
        while (b < nb && nbk[b].model != m) ++b;
        if (b == nb) nbk[nb++].model = m;
        bk_of[a] = b;
    }

    /* 2. history of the old list, keyed by stable ids (before any reordering) */
    size_t nhist = 0;
    for (int b = 0; b < bp->nbk; ++b) {
        size_t ss = bp->bk[b].model->ops->state_size;
        for (size_t k = 0; k < bp->bk[b].n; ++k) {
            const double *st = bp->bk[b].state + ss * k;
            for (size_t q = 0; q < ss; ++q)
                if (st[q] != 0.0) {
                    ++nhist;
                    break;
                }
        }
    }
    adem_status st = pairmap_reset(&bp->hist, nhist);
    uint8_t *matched = NULL;
    size_t *pers = NULL, npers = 0; /* old global indices of intact bonds */
    int64_t *pers_sid = NULL;       /* their stable ids (2 each), taken before the reorder */
    int64_t *sid_to_idx = NULL;
    if (st) goto fail;
    matched = scratch(bp, SC_MATCHED, bp->np + 1);
    if (matched) memset(matched, 0, bp->np + 1);
    pers = malloc((nhist + 1) * sizeof *pers);
    pers_sid = malloc((2 * nhist + 1) * sizeof *pers_sid);
    if (!matched || !pers || !pers_sid) {
        st = adem_fail(ADEM_ERR_NOMEM, "out of memory for the contact history");
        goto fail;
    }
    for (int b = 0; b < bp->nbk; ++b) {
        size_t ss = bp->bk[b].model->ops->state_size;
        for (size_t k = 0; k < bp->bk[b].n; ++k) {
            const double *sv = bp->bk[b].state + ss * k;
            int any = 0;
            for (size_t q = 0; q < ss && !any; ++q) any = sv[q] != 0.0;
            if (!any) continue;
            size_t c = bp->bk[b].off + k;
            pair_key key = {s->sid[bp->pi[c]], s->sid[bp->pj[c]], bp->tag[c]};
            pairmap_put(&bp->hist, key, ((size_t)b << 40) | k);
            const law_ops *ops = bp->bk[b].model->ops;
            if (ops->bond_state && ops->bond_state(sv) == 1) {
                pers[npers] = c;
                pers_sid[2 * npers] = key.a, pers_sid[2 * npers + 1] = key.b;
                ++npers;
            }
        }
    }

    /* 3. grid over the spheres' bounding box (periodic axes: the period) */
    double rmax = 0.0, lo[3] = {INFINITY, INFINITY, INFINITY},
           hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < ns; ++i) {
        if (s->r[i] > rmax) rmax = s->r[i];
        for (int k = 0; k < 3; ++k) {
            double xk = s->x[3 * i + k];
            if (!isfinite(xk)) {
                st = adem_fail(ADEM_ERR_UNSTABLE,
                               "neighbour search: body %lld has a non-finite position",
                               (long long)s->body[i]);
                goto fail;
            }
            if (xk < lo[k]) lo[k] = xk;
            if (xk > hi[k]) hi[k] = xk;
        }
    }
    double cut = 2.0 * rmax + cfg->skin;
    int nc[3];
    double csz[3];
    bp->periodic_any = 0;
    for (int k = 0; k < 3; ++k) {
        if (cfg->periodic[k]) {
            lo[k] = cfg->lo[k], hi[k] = cfg->hi[k];
            bp->plen[k] = hi[k] - lo[k];
            bp->periodic_any = 1;
            if (bp->plen[k] < cut) {
                st = adem_fail(ADEM_ERR_INVALID,
                               "periodic length %g m along axis %d is smaller than the "
                               "neighbour cutoff 2 r_max + skin = %g m",
                               bp->plen[k], k, cut);
                goto fail;
            }
        }
        if (ns == 0) lo[k] = 0, hi[k] = 1;
        /* (the ratio in double: a far-flung sphere would overflow an int, and a negative
         * count would never shrink in the loop below) */
        double q = (hi[k] - lo[k]) / cut;
        nc[k] = q >= 1000000.0 ? 1000000 : q > 1.0 ? (int)q : 1;
    }
    size_t maxcells = 8 * ns + 64;
    while ((size_t)nc[0] * nc[1] * nc[2] > maxcells) {
        for (int k = 0; k < 3; ++k)
            if (nc[k] > 1 && !cfg->periodic[k]) nc[k] = (nc[k] * 4) / 5 > 0 ? (nc[k] * 4) / 5 : 1;
        if (!(cfg->periodic[0] || cfg->periodic[1] || cfg->periodic[2])) continue;
        /* periodic axes may be shrunk as well */
        for (int k = 0; k < 3; ++k)
            if (nc[k] > 1) nc[k] = (nc[k] * 4) / 5 > 0 ? (nc[k] * 4) / 5 : 1;
    }
    for (int k = 0; k < 3; ++k) csz[k] = (hi[k] - lo[k]) / nc[k];
    size_t ncell = (size_t)nc[0] * nc[1] * nc[2];

    if (grow_spheres(bp, ns)) {
        st = adem_fail(ADEM_ERR_NOMEM, "out of memory in the neighbour search");
        goto fail;
    }
    if (ncell + 1 > bp->cap_cells) {
        void *a = realloc(bp->cell_start, (ncell + 1) * sizeof(size_t));
        if (!a) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu cells", ncell);
            goto fail;
        }
        bp->cell_start = a;
        bp->cap_cells = ncell + 1;
    }
    size_t *cell_of = bp->cell_of, *cstart = bp->cell_start;
    /* the other parts that threads share (the caller decides: a team for a small scene
     * costs more than it gives) */
    const int rt = cfg->rebuild_threads > 1 ? cfg->rebuild_threads : 1;
#pragma omp parallel for num_threads(rt) schedule(static) if (rt > 1)
    for (size_t i = 0; i < ns; ++i) {
        size_t ci[3];
        for (int k = 0; k < 3; ++k) {
            double xk = s->x[3 * i + k];
            if (cfg->periodic[k]) {
                double im = floor((xk - lo[k]) / bp->plen[k]);
                xk -= im * bp->plen[k];
            }
            ci[k] = (size_t)cell_index((xk - lo[k]) / csz[k], nc[k]);
        }
        cell_of[i] = (ci[2] * nc[1] + ci[1]) * nc[0] + ci[0];
    }
    /* 4. counting sort by cell; reorder the store if the order changed */
    memset(cstart, 0, (ncell + 1) * sizeof *cstart);
    for (size_t i = 0; i < ns; ++i) cstart[cell_of[i] + 1]++;
    for (size_t c = 0; c < ncell; ++c) cstart[c + 1] += cstart[c];
    {
        size_t *fillp = scratch(bp, SC_CELLFILL, (ncell + 1) * sizeof *fillp);
        if (!fillp) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu cells", ncell);
            goto fail;
        }
        memcpy(fillp, cstart, (ncell + 1) * sizeof *fillp);
        int identity = 1;
        for (size_t i = 0; i < ns; ++i) {
            size_t k = fillp[cell_of[i]]++;
            bp->perm[k] = i;
            identity &= k == i;
        }
        if (!identity) {
            st = store_permute(s, bp->perm, rt);
            if (st) goto fail;
            /* sorted by cell: the spheres of cell c are now [cstart[c], cstart[c + 1]) */
            for (size_t c = 0; c < ncell; ++c)
                for (size_t k = cstart[c]; k < cstart[c + 1]; ++k) cell_of[k] = c;
        }
    }
    for (size_t i = 0; i < ns; ++i)
        for (int k = 0; k < 3; ++k)
            bp->img[3 * i + k] =
                cfg->periodic[k]
                    ? (int32_t)floor((s->x[3 * i + k] - lo[k]) / bp->plen[k])
                    : 0;

    /* 5. pair search, thread-local lists in static contiguous chunks of spheres */
    if (bp->ntl < threads) {
        tl_pairs *t = realloc(bp->tl, threads * sizeof *t);
        if (!t) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for thread buffers");
            goto fail;
        }
        memset(t + bp->ntl, 0, (threads - bp->ntl) * sizeof *t);
        bp->tl = t;
        bp->ntl = threads;
    }
    for (int t = 0; t < bp->ntl; ++t) bp->tl[t].n = 0;
    search_ctx sctx = {.bp = bp, .s = s, .cfg = cfg, .bk_of = bk_of, .nm = nm,
                       .nc = {nc[0], nc[1], nc[2]}, .lo = {lo[0], lo[1], lo[2]},
                       .hi = {hi[0], hi[1], hi[2]}, .cell_of = cell_of, .cstart = cstart};
    double hf = fine_cell(bp, s, cfg->skin, cut);
    int oom = hf > 0.0 ? fine_search(&sctx, hf, threads) : coarse_search(&sctx, threads);
    bp->search_used = hf > 0.0 ? BP_SEARCH_FINE : BP_SEARCH_GRID;
    if (oom) {
        st = adem_fail(ADEM_ERR_NOMEM, "out of memory building the neighbour list");
        goto fail;
    }

    /* 6. merge per bucket in thread order (= sphere order), carry history */
    size_t total = npers + bp->npend;
    for (int t = 0; t < bp->ntl; ++t) total += bp->tl[t].n;
    st = grow_pairs(bp, total, bp->periodic_any);
    if (st) goto fail;
    /* the bonds waiting (bp_queue_bonds): by lower id, and which of them are made */
    pend_index *pend = &bp->pend;
    if (bp->npend && (st = pend_index_make(pend, bp, s->next_sid))) goto fail;
    int64_t pend_added = 0;
    if (npers || bp->npend) {
        sid_to_idx = malloc(((size_t)s->next_sid + 1) * sizeof *sid_to_idx);
        if (!sid_to_idx) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for the bond list");
            goto fail;
        }
        for (int64_t q = 0; q < s->next_sid; ++q) sid_to_idx[q] = -1;
        for (size_t i = 0; i < ns; ++i) sid_to_idx[s->sid[i]] = (int64_t)i;
    }
    /* the new states go to the pool the current list does not use */
    const int pool = 1 - bp->spool_cur;
    size_t ssmax = 0, soff = 0;
    for (int b = 0; b < nb; ++b)
        if (nbk[b].model->ops->state_size > ssmax) ssmax = nbk[b].model->ops->state_size;
    if (total * ssmax + 1 > bp->spool_cap[pool]) {
        size_t c = total * ssmax + total * ssmax / 4 + 64;
        double *q = realloc(bp->spool[pool], c * sizeof *q);
        if (!q) {
            st = adem_fail(ADEM_ERR_NOMEM, "out of memory for the history of %zu pairs", total);
            goto fail;
        }
        bp->spool[pool] = q, bp->spool_cap[pool] = c;
    }
    size_t pos = 0;
    for (int b = 0; b < nb; ++b) {
        nbk[b].off = pos;
        size_t ss = nbk[b].model->ops->state_size;
        for (int t = 0; t < bp->ntl; ++t) {
            const tl_pairs *tl = &bp->tl[t];
            for (size_t k = 0; k < tl->n; ++k) {
                if (tl->bk[k] != b) continue;
                bp->pi[pos] = tl->i[k], bp->pj[pos] = tl->j[k], bp->tag[pos] = tl->tag[k];
                ++pos;
            }
        }
        size_t nfound = pos - nbk[b].off;
        /* intact bonds stay in the list however far apart: re-add those not found */
        size_t pers0 = pos;
        for (size_t q = 0; q < npers; ++q) {
            size_t c = pers[q];
            int ob = 0;
            while (ob < bp->nbk && !(c >= bp->bk[ob].off && c < bp->bk[ob].off + bp->bk[ob].n)) ++ob;
            if (ob == bp->nbk || bp->bk[ob].model != nbk[b].model) continue;
            int64_t i1 = sid_to_idx[pers_sid[2 * q]], i2 = sid_to_idx[pers_sid[2 * q + 1]];
            if (i1 < 0 || i2 < 0) continue;
            bp->pi[pos] = (uint32_t)i1, bp->pj[pos] = (uint32_t)i2, bp->tag[pos] = bp->tag[c];
            ++pos;
        }
        /* the new bonds of this bucket, after them */
        size_t pend0 = pos;
        for (size_t q = 0; q < bp->npend; ++q) {
            int64_t i1 = sid_to_idx[bp->pend_sid[2 * q]], i2 = sid_to_idx[bp->pend_sid[2 * q + 1]];
            if (i1 < 0 || i2 < 0 || bk_of[s->mat[i1] * nm + s->mat[i2]] != b) continue;
            bp->pi[pos] = (uint32_t)i1, bp->pj[pos] = (uint32_t)i2, bp->tag[pos] = bp->pend_tag[q];
            pend->q_of[pos - pend0] = q;
            ++pos;
        }
        size_t pend1 = pos;
        nbk[b].n = pos - nbk[b].off;
        nbk[b].state = bp->spool[pool] + soff;
        soff += nbk[b].n * ss;
        memset(nbk[b].state, 0, nbk[b].n * ss * sizeof(double));
        if (ss == 0) continue;
        if (nhist == 0) {
            pos = new_bonds(bp, s, cfg, &nbk[b], nfound, pend0, pend1, pend0, pend,
                            &pend_added);
            nbk[b].n = pos - nbk[b].off;
            continue;
        }
        /* the pairs the search found: each matches a distinct old pair (the keys are
         * unique), in any order */
        const bp_bucket *obk = bp->bk;
        const size_t off = nbk[b].off;
        const adem_contact_model *bm = nbk[b].model;
        double *bst = nbk[b].state;
#pragma omp parallel for num_threads(rt) schedule(static) if (rt > 1)
        for (size_t k = 0; k < nfound; ++k) {
            size_t c = off + k;
            pair_key key = {s->sid[bp->pi[c]], s->sid[bp->pj[c]], bp->tag[c]};
            size_t v = pairmap_get(&bp->hist, key);
            if (v == SIZE_MAX) continue;
            int ob = (int)(v >> 40);
            size_t ok = v & (((size_t)1 << 40) - 1);
            if (obk[ob].model != bm) continue;
            matched[obk[ob].off + ok] = 1;
            memcpy(bst + ss * k, obk[ob].state + ss * ok, ss * sizeof(double));
        }
        /* the intact bonds re-added: kept unless the search found them */
        size_t kept = pers0;
        for (size_t k = nfound; k < pend0 - nbk[b].off; ++k) {
            size_t c = nbk[b].off + k;
            pair_key key = {s->sid[bp->pi[c]], s->sid[bp->pj[c]], bp->tag[c]};
            size_t v = pairmap_get(&bp->hist, key);
            if (v == SIZE_MAX) continue;
            int ob = (int)(v >> 40);
            size_t ok = v & (((size_t)1 << 40) - 1);
            if (bp->bk[ob].model != nbk[b].model) continue;
            size_t oc = bp->bk[ob].off + ok;
            if (matched[oc]) continue; /* found by the search already */
            matched[oc] = 1;
            memcpy(nbk[b].state + ss * k, bp->bk[ob].state + ss * ok, ss * sizeof(double));
            /* compact: keep this re-added bond */
            if (kept != c) {
                size_t dst = kept;
                bp->pi[dst] = bp->pi[c], bp->pj[dst] = bp->pj[c], bp->tag[dst] = bp->tag[c];
                memcpy(nbk[b].state + ss * (dst - nbk[b].off), nbk[b].state + ss * k,
                       ss * sizeof(double));
            }
            ++kept;
        }
        /* re-added bonds that the search had found are dropped (they were duplicates) */
        pos = new_bonds(bp, s, cfg, &nbk[b], nfound, pend0, pend1, kept, pend,
                        &pend_added);
        nbk[b].n = pos - nbk[b].off;
    }
    pend_index_free(pend);
    if (bp->npend) bp->pend_added = pend_added;
    bp->npend = 0;
    bp->np = pos;
    if ((st = sort_by_owner(bp, nbk, nb, ns))) goto fail;
    if (bp->periodic_any)
        for (size_t c = 0; c < pos; ++c) {
            int T[3];
            tag_unpack(bp->tag[c], &T[0], &T[1], &T[2]);
            for (int k = 0; k < 3; ++k)
                bp->shift[3 * c + k] = cfg->periodic[k] ? T[k] * bp->plen[k] : 0.0;
        }
    /* not evaluated yet: apart (kst 0), or -1 where history was carried over (a law may
     * then skip the pairs apart with kst 0: their state is known to be zero); zero outputs;
     * the law's pair constants (each pair alone: shared between the threads) */
    for (int b = 0; b < nb; ++b) {
        const adem_contact_model *m = nbk[b].model;
        const size_t ss = m->ops->state_size, off = nbk[b].off, nk = nbk[b].n;
        const double *bst = nbk[b].state;
        double (*pcf)(const void *, double, double, double, double) = m->ops->pair_const;
#pragma omp parallel for num_threads(rt) schedule(static) if (rt > 1)
        for (size_t k = 0; k < nk; ++k) {
            size_t c = off + k;
            double kst = 0.0;
            for (size_t q = 0; q < ss; ++q)
                if (bst[ss * k + q] != 0.0) {
                    kst = -1.0;
                    break;
                }
            bp->ov[c] = -1.0, bp->kst[c] = kst;
            memset(bp->out + PAIR_OUT * c, 0, PAIR_OUT * sizeof(double));
            bp->pc[c] = pcf ? pcf(m->params, s->r[bp->pi[c]], s->r[bp->pj[c]],
                                  s->inv_mb[bp->pi[c]], s->inv_mb[bp->pj[c]])
                            : 0.0;
        }
    }
    /* broken bonds of the old list that were not carried over are counted as gone */
    for (int b = 0; b < bp->nbk; ++b) {
        const law_ops *ops = bp->bk[b].model->ops;
        if (!ops->bond_state) continue;
        for (size_t k = 0; k < bp->bk[b].n; ++k)
            if (!matched[bp->bk[b].off + k] &&
                ops->bond_state(bp->bk[b].state + ops->state_size * k) == 2)
                bp->broken_gone++;
    }
    free_buckets(bp->bk, bp->nbk);
    bp->bk = nbk;
    bp->nbk = nb;
    bp->spool_cur = pool;
    free(bk_of), free(pers), free(pers_sid), free(sid_to_idx);
    nbk = NULL, bk_of = NULL;

    /* 7. per-sphere gather lists: the pairs where the sphere is side 2, in pair order; the
     * owner sums; which spheres have neighbours */
    if ((st = reserve_gather(bp, ns, pos, nb))) return st;
    fill_gather(bp, s, ns, pos);
    memcpy(bp->x0, s->x, 3 * ns * sizeof(double));
    s->sphere_order_changed = 0;
    bp->valid = 1;
    bp->rebuilds++;
    *rebuilt = 1;
    return ADEM_OK;
fail:
    pend_index_free(&bp->pend);
    if (nbk) free_buckets(nbk, nb);
    free(bk_of), free(pers), free(pers_sid), free(sid_to_idx);
    return st;
}

/* First pair of bucket B whose owner is at or after sphere i (B->off + B->n if none). */
static size_t pair_at(const adem_broadphase *bp, const bp_bucket *B, size_t i)
{
    size_t lo = B->off, hi = B->off + B->n;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (bp->pi[mid] < i) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

/* Runs the kernel of bucket B over its pairs [p0, p1) (whole owners), cut where the chunks
 * end; returns the pairs that act. A kernel's results do not depend on where a call begins
 * or ends as long as it gets whole owners. */
static size_t run_pairs(const bp_bucket *B, const pair_batch *pb, size_t p0, size_t p1,
                        const contact_ctx *ctx)
{
    size_t (*kern)(const void *, const pair_batch *, size_t, size_t, const contact_ctx *) =
        B->model->ops->pair_kernel;
    const void *par = B->model->params;
    const size_t *ch = B->chunk;
    /* the chunk that holds p0: the last q with ch[q] <= p0 */
    size_t lo = 0, hi = B->nchunk;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (ch[mid + 1] <= p0) lo = mid + 1;
        else hi = mid;
    }
    size_t nact = 0;
    for (size_t q = lo, c = p0; c < p1; ++q) {
        size_t e = ch[q + 1] < p1 ? ch[q + 1] : p1;
        nact += kern(par, pb, c, e, ctx);
        c = e;
    }
    return nact;
}

/* Adds to acc (force, torque, stiffness) what the pairs ge[*e] (ascending, until the first
 * at or after pair `upto`) do to their side 2, advancing *e. */
static inline void add_side2(const adem_broadphase *bp, int sparse, size_t *e, size_t e1,
                             size_t upto, double acc[7])
{
    const double *restrict out = bp->out, *restrict kst = bp->kst;
    const uint32_t *restrict ge = bp->gent;
    for (; *e < e1 && ge[*e] < upto; ++*e) {
        size_t c = ge[*e];
        if (sparse && kst[c] == 0.0) continue; /* adds zeros only */
        const double *F = out + PAIR_OUT * c;
        acc[0] += F[0], acc[1] += F[1], acc[2] += F[2];
        acc[3] += F[3], acc[4] += F[4], acc[5] += F[5];
        acc[6] += kst[c];
    }
}

/* One thread alone: every sum is made as the pairs come (pair_batch). */
static size_t forces_alone(adem_broadphase *bp, adem_store *s, const contact_ctx *ctx,
                           adem_split *split, pair_batch pb)
{
    size_t ns = s->ns, nact = 0;
    const int want_k = ctx->want_stiffness;
    double t_start = adem_omp_time();
    if (!s->f_zero) { /* (else the last completion left them zero) */
        memset(s->f, 0, 3 * ns * sizeof(double));
        memset(s->t, 0, 3 * ns * sizeof(double));
    }
    if (want_k) memset(s->kstiff, 0, ns * sizeof(double));
    pb.sk = want_k ? s->kstiff : NULL;
    for (int b = 0; b < bp->nbk; ++b) {
        const bp_bucket *B = &bp->bk[b];
        pb.state = B->state;
        pb.state_offset = B->off;
        for (size_t q = 0; q < B->nchunk; ++q)
            nact += B->model->ops->pair_kernel(B->model->params, &pb, B->chunk[q],
                                               B->chunk[q + 1], ctx);
    }
    adem_split_add(split, 0, 1, adem_omp_time() - t_start);
    return nact;
}

/* The pairs of bucket B whose owners are in [a, b) (of ns spheres). */
static void owners_pairs(const adem_broadphase *bp, const bp_bucket *B, size_t a, size_t b,
                         size_t ns, size_t *p0, size_t *p1)
{
    *p0 = a == 0 ? B->off : pair_at(bp, B, a);
    *p1 = b >= ns ? B->off + B->n : pair_at(bp, B, b);
}

/* Runs every bucket's pairs whose owners are in [a, b), adding at once what goes to the
 * spheres local to [a, b) (pair_batch); returns the pairs that act. */
static size_t run_owners(adem_broadphase *bp, pair_batch *pb, size_t a, size_t b, size_t ns,
                         const contact_ctx *ctx)
{
    if (b <= a) return 0;
    const size_t ostride = OWN_W * bp->own_stride;
    size_t nact = 0;
    pb->lo = (uint32_t)a, pb->hi = (uint32_t)b;
    for (int k = 0; k < bp->nbk; ++k) {
        const bp_bucket *B = &bp->bk[k];
        pb->state = B->state;
        pb->state_offset = B->off;
        pb->own = bp->own + ostride * (size_t)k;
        size_t p0, p1;
        owners_pairs(bp, B, a, b, ns, &p0, &p1);
        nact += run_pairs(B, pb, p0, p1, ctx);
    }
    return nact;
}

/* Completes the sums of the listed spheres from the pairs' outputs and the owners' run
 * sums, in the order one thread adds them. */
static void gather_list(adem_broadphase *bp, adem_store *s, int want_k, const uint32_t *nl,
                        size_t nnl)
{
    const int sparse = bp->sparse;
    const size_t ostride = OWN_W * bp->own_stride;
    double *restrict fo = s->f, *restrict to = s->t;
    const size_t *restrict gs = bp->gstart;
    for (size_t q = 0; q < nnl; ++q) {
        size_t i = nl[q];
        /* side 2 of its pairs in pair order, each bucket's run sum (if it owns a run there)
         * where the run is: the order in which one thread adds them */
        double acc[7] = {0, 0, 0, 0, 0, 0, 0};
        size_t e = gs[i];
        for (int b = 0; b < bp->nbk; ++b) {
            double *o = bp->own + ostride * (size_t)b + OWN_W * i;
            if (!(o[7] > 0.0)) continue; /* no run of its in this bucket */
            add_side2(bp, sparse, &e, gs[i + 1], (size_t)o[7] - 1, acc);
            for (int k = 0; k < 7; ++k) acc[k] += o[k];
            o[7] = 0.0;
        }
        add_side2(bp, sparse, &e, gs[i + 1], SIZE_MAX, acc);
        double *fi = fo + 3 * i, *ti = to + 3 * i;
        fi[0] = acc[0], fi[1] = acc[1], fi[2] = acc[2], ti[0] = acc[3], ti[1] = acc[4],
        ti[2] = acc[5];
        if (want_k) s->kstiff[i] = acc[6];
    }
}

ADEM_HOT_CLONES size_t bp_forces_team(adem_broadphase *bp, adem_store *s,
                                      const contact_ctx *ctx, adem_split *split,
                                      adem_part *gather)
{
    *gather = (adem_part){ADEM_PART_ONLY, NULL, 0};
    pair_batch pb = {.x = s->x, .v = s->v, .w = s->w, .r = s->r, .inv_mb = s->inv_mb,
                     .pi = bp->pi, .pj = bp->pj, .shift = bp->periodic_any ? bp->shift : NULL,
                     .out = bp->out, .kst = bp->kst, .pc = bp->pc, .ov = bp->ov,
                     .own = bp->own, .sf = s->f, .st = s->t};
    const int tid = adem_omp_thread(), nth = adem_omp_nthreads();
    if (nth == 1) return forces_alone(bp, s, ctx, split, pb);
    size_t ns = s->ns, nact = 0;
    const int want_k = ctx->want_stiffness;
    double t_start = adem_omp_time();
    /* Each thread runs the pairs whose owners are its spheres [i0, i1) (the split of the
     * sphere passes, which balances the threads' whole steps), so the owners' data stays in
     * its cache, and adds at once what goes to its local spheres (pair_batch): the sums,
     * term by term, of one thread. The other spheres (near the ends of the range) are summed
     * afterwards, in the same order, by bp_gather_team; then the thread's flag tells the
     * others that it no longer reads their spheres and that what it did to them is written.
     * They look at it only after their own walls and completion (no barrier: it is set long
     * before). */
    size_t i0, i1;
    adem_split_range(split, ns, tid, nth, &i0, &i1);
    double *restrict fo = s->f, *restrict to = s->t;
    if (i1 > i0) {
        if (!s->f_zero) { /* (else the last completion left them zero) */
            memset(fo + 3 * i0, 0, 3 * (i1 - i0) * sizeof(double));
            memset(to + 3 * i0, 0, 3 * (i1 - i0) * sizeof(double));
        }
        if (want_k) memset(s->kstiff + i0, 0, (i1 - i0) * sizeof(double));
    }
    pb.sk = want_k ? s->kstiff : NULL;
    pb.span = bp->span;
    /* every bucket's owners [i0, i1) are this thread's: no barrier between buckets */
    nact += run_owners(bp, &pb, i0, i1, ns, ctx);
    atomic_store_explicit(&bp->flag[tid].done, bp->epoch + 1, memory_order_release);
    /* the spheres whose sums the pairs above left incomplete: near the ends of the range
     * (reach_lo, reach_hi), in ascending order */
    const uint32_t *restrict span = bp->span;
    uint32_t *restrict nl = bp->nonlocal + i0;
    size_t nnl = 0;
    size_t a = i1 - i0 > bp->reach_lo ? i0 + bp->reach_lo : i1;
    size_t b = i1 - i0 > bp->reach_hi ? i1 - bp->reach_hi : i0;
    if (b < a) b = a;
    for (size_t i = i0; i < a; ++i)
        if (span[2 * i] < i0 || span[2 * i + 1] >= i1) nl[nnl++] = (uint32_t)i;
    for (size_t i = b; i < i1; ++i)
        if (span[2 * i] < i0 || span[2 * i + 1] >= i1) nl[nnl++] = (uint32_t)i;
    *gather = (adem_part){ADEM_PART_ONLY, nl, nnl};
    adem_split_add(split, tid, nth, adem_omp_time() - t_start);
    return nact;
}

void bp_gather_team(adem_broadphase *bp, adem_store *s, const contact_ctx *ctx,
                    adem_split *split, const adem_part *gather)
{
    const int tid = adem_omp_thread(), nth = adem_omp_nthreads();
    if (nth == 1) return;
    /* every thread's pairs are done (each thread's flag is set to this evaluation's number
     * after its pairs; bp_forces_end counts the evaluations) */
    const uint64_t want = bp->epoch + 1;
    for (int u = 0; u < nth; ++u) {
        unsigned rounds = 0;
        while (atomic_load_explicit(&bp->flag[u].done, memory_order_acquire) < want)
            adem_spin_round(&rounds);
    }
    if (gather->n == 0) return;
    double t_start = adem_omp_time();
    gather_list(bp, s, ctx->want_stiffness, gather->list, gather->n);
    /* the thread's busy time goes into the balance of the split */
    adem_split_add(split, tid, nth, adem_omp_time() - t_start);
}

void bp_forces_end(adem_broadphase *bp, adem_store *s, size_t nact)
{
    ADEM_SET(s->f_zero, 0); /* f and t hold this evaluation's sums */
    bp->epoch++; /* the next evaluation's number is epoch + 1 */
    /* the gather skips the pairs apart while fewer than a quarter of the pairs act */
    if (bp->sparse) ADEM_SET(bp->sparse, 4 * nact < bp->np);
    else if (++bp->dense_steps >= 64) bp->dense_steps = 0, bp->sparse = 1;
}

typedef struct forces_job {
    adem_broadphase *bp;
    adem_store *s;
    const contact_ctx *ctx;
    adem_split *split;
    size_t nact;
} forces_job;

static void forces_body(void *arg)
{
    forces_job *job = arg;
    adem_part gather;
    size_t n = bp_forces_team(job->bp, job->s, job->ctx, job->split, &gather);
    bp_gather_team(job->bp, job->s, job->ctx, job->split, &gather);
#pragma omp atomic
    job->nact += n;
}

void bp_forces(adem_broadphase *bp, adem_store *s, const contact_ctx *ctx, int threads,
               adem_split *split)
{
    forces_job job = {bp, s, ctx, split, 0};
    /* (one thread gives the same forces, bit for bit, if the flags could not be made) */
    adem_omp_run(bp_reserve_threads(bp, threads) ? 1 : threads, forces_body, &job);
    bp_forces_end(bp, s, job.nact);
}

double bp_elastic_energy(const adem_broadphase *bp, const adem_store *s)
{
    double e = 0.0;
    for (int b = 0; b < bp->nbk; ++b) {
        const bp_bucket *B = &bp->bk[b];
        const law_ops *ops = B->model->ops;
        if (!ops->energy) continue;
        for (size_t k = 0; k < B->n; ++k) {
            size_t c = B->off + k;
            if (!(bp->kst[c] > 0.0)) continue;
            e += ops->energy(B->model->params, s->r[bp->pi[c]], s->r[bp->pj[c]], bp->ov[c],
                             B->state + ops->state_size * k);
        }
    }
    return e;
}

void bp_visit(const adem_broadphase *bp, bp_visit_fn fn, void *user)
{
    /* the buckets hold consecutive ranges of the pairs, in pair order */
    for (int b = 0; b < bp->nbk; ++b) {
        const bp_bucket *B = &bp->bk[b];
        const law_ops *ops = B->model->ops;
        for (size_t k = 0; k < B->n; ++k) {
            size_t c = B->off + k;
            if (!(bp->kst[c] > 0.0)) continue;
            int bond = ops->bond_state ? ops->bond_state(B->state + ops->state_size * k) : 0;
            fn(user, bp->pi[c], bp->pj[c], bp->out + PAIR_OUT * c, bp->ov[c],
               bp->periodic_any ? bp->shift + 3 * c : NULL, bond);
        }
    }
}

adem_status bp_bond(adem_broadphase *bp, const adem_store *s, int32_t ma, int32_t mb,
                    double gap, int64_t *count)
{
    int64_t n = 0;
    for (int b = 0; b < bp->nbk; ++b) {
        const bp_bucket *B = &bp->bk[b];
        const law_ops *ops = B->model->ops;
        for (size_t k = 0; k < B->n; ++k) {
            size_t c = B->off + k, i = bp->pi[c], j = bp->pj[c];
            int32_t m1 = s->mat[i], m2 = s->mat[j];
            if (!((m1 == ma && m2 == mb) || (m1 == mb && m2 == ma))) continue;
            double d2 = 0.0;
            for (int q = 0; q < 3; ++q) {
                double d = s->x[3 * j + q] - s->x[3 * i + q] +
                           (bp->periodic_any ? bp->shift[3 * c + q] : 0.0);
                d2 += d * d;
            }
            double g = sqrt(d2) - s->r[i] - s->r[j];
            if (g > gap) continue;
            if (!ops->bond)
                return adem_fail(ADEM_ERR_INVALID,
                                 "adem_world_bond_contacts: materials (%d, %d) use the %s law, "
                                 "which has no bonds (use a Burger's model)",
                                 (int)ma, (int)mb, ops->name);
            double *st = B->state + ops->state_size * k;
            if (ops->bond_state(st) != 0) continue;
            ops->bond(B->model->params, st, -g);
            ++n;
        }
    }
    if (count) *count = n;
    return ADEM_OK;
}

void bp_bond_counts(const adem_broadphase *bp, int64_t *intact, int64_t *broken)
{
    int64_t a = 0, z = 0;
    for (int b = 0; b < bp->nbk; ++b) {
        const bp_bucket *B = &bp->bk[b];
        const law_ops *ops = B->model->ops;
        if (!ops->bond_state) continue;
        for (size_t k = 0; k < B->n; ++k) {
            int v = ops->bond_state(B->state + ops->state_size * k);
            a += v == 1, z += v == 2;
        }
    }
    *intact = a, *broken = z + bp->broken_gone;
}

double *bp_pair_state(const adem_broadphase *bp, const adem_store *s, size_t c, pair_key *key,
                      const law_ops **ops)
{
    int b = 0;
    while (b + 1 < bp->nbk && c >= bp->bk[b].off + bp->bk[b].n) ++b;
    const bp_bucket *B = &bp->bk[b];
    *ops = B->model->ops;
    key->a = s->sid[bp->pi[c]], key->b = s->sid[bp->pj[c]], key->tag = bp->tag[c];
    if (key->a > key->b) { /* (the owner has the lower id; kept for any order) */
        int64_t t = key->a;
        key->a = key->b, key->b = t;
    }
    size_t ss = B->model->ops->state_size;
    return ss ? B->state + ss * (c - B->off) : NULL;
}

void bp_pair_state_changed(adem_broadphase *bp, size_t c)
{
    if (bp->kst[c] == 0.0) bp->kst[c] = -1.0;
}

/* ------------------------------------------------------------------ checkpoints */

/* The table entry (a * nmat + b, a, b < nmat) where model m first appears, or -1. */
static int64_t model_key(const adem_contact_model *m, adem_contact_model *const *table,
                         int32_t nmat, int32_t capmat)
{
    for (int32_t a = 0; a < nmat; ++a)
        for (int32_t b = 0; b < nmat; ++b)
            if (table[a * capmat + b] == m) return (int64_t)a * nmat + b;
    return -1;
}

adem_status bp_ckpt_save(const adem_broadphase *bp, const adem_store *s,
                         adem_contact_model *const *table, int32_t nmat, int32_t capmat,
                         ck_set *out)
{
    adem_status st = ADEM_OK;
    int64_t *key = malloc(((size_t)bp->nbk + 1) * sizeof *key);
    int64_t *cnt = malloc(((size_t)bp->nbk + 1) * sizeof *cnt);
    size_t nstate = 0;
    for (int b = 0; key && cnt && b < bp->nbk; ++b) {
        key[b] = table ? model_key(bp->bk[b].model, table, nmat, capmat) : -1;
        cnt[b] = (int64_t)bp->bk[b].n;
        nstate += bp->bk[b].n * bp->bk[b].model->ops->state_size;
        if (key[b] < 0 && !st)
            st = adem_fail(ADEM_ERR_STATE, "adem_io_checkpoint_write: the contact models were "
                           "changed since the last step (run a step before writing)");
    }
    if (st || !key || !cnt) {
        free(key), free(cnt);
        return st ? st : ADEM_ERR_NOMEM;
    }
    double *state = malloc((nstate + 1) * sizeof *state);
    if (state) {
        size_t o = 0;
        for (int b = 0; b < bp->nbk; ++b) {
            size_t k = bp->bk[b].n * bp->bk[b].model->ops->state_size;
            if (k) memcpy(state + o, bp->bk[b].state, k * sizeof *state);
            o += k;
        }
    }
    const size_t np = bp->np, ns = s->ns;
    /* (each buffer goes to the set, or is freed after a failure) */
    st = ck_put_owned(out, "bp/bucket_pair", NULL, CK_I64, (size_t)bp->nbk, key);
    if (st) free(cnt);
    else st = ck_put_owned(out, "bp/bucket_n", NULL, CK_I64, (size_t)bp->nbk, cnt);
    if (st) free(state);
    else st = ck_put_owned(out, "bp/state", "law", CK_F64, nstate, state);
    if (st || (st = ck_put_i1(out, "bp/valid", bp->valid)) ||
        (st = ck_put_i1(out, "bp/rebuilds", bp->rebuilds)) ||
        (st = ck_put_i1(out, "bp/broken_gone", bp->broken_gone)) ||
        (st = ck_put_i1(out, "bp/sparse", bp->sparse)) ||
        (st = ck_put_i1(out, "bp/dense_steps", bp->dense_steps)) ||
        (st = ck_put_i1(out, "bp/periodic_any", bp->periodic_any)) ||
        (st = ck_put(out, "bp/plen", "m", CK_F64, 3, bp->plen)) ||
        (st = ck_put_u32(out, "bp/pi", np, bp->pi)) ||
        (st = ck_put_u32(out, "bp/pj", np, bp->pj)) ||
        (st = ck_put(out, "bp/tag", NULL, CK_I64, np, bp->tag)) ||
        (st = ck_put(out, "bp/shift", "m", CK_F64, bp->periodic_any ? 3 * np : 0, bp->shift)) ||
        (st = ck_put(out, "bp/out", "N, N m", CK_F64, PAIR_OUT * np, bp->out)) ||
        (st = ck_put(out, "bp/kst", "N/m", CK_F64, np, bp->kst)) ||
        (st = ck_put(out, "bp/ov", "m", CK_F64, np, bp->ov)) ||
        (st = ck_put(out, "bp/pc", "law", CK_F64, np, bp->pc)) ||
        (st = ck_put(out, "bp/x0", "m", CK_F64, bp->cap_sph >= ns && bp->x0 ? 3 * ns : 0,
                     bp->x0)))
        return st;
    return ADEM_OK;
}

adem_status bp_ckpt_check(const ck_set *in, size_t ns, adem_contact_model *const *table,
                          int32_t nmat, int32_t capmat)
{
    adem_status st = ADEM_OK;
    const ck_array *key, *cnt, *a;
    if ((st = ck_get(in, "bp/bucket_pair", CK_I64, CK_ANY, &key)) ||
        (st = ck_get(in, "bp/bucket_n", CK_I64, key->n, &cnt)))
        return st;
    if (key->n > (size_t)nmat * (size_t)nmat)
        return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'bp/bucket_pair' has %zu buckets "
                         "for %d materials", key->n, (int)nmat);
    if ((st = ck_range(key, 0, (int64_t)nmat * nmat - 1))) return st;
    const int64_t *K = key->data, *C = cnt->data;
    size_t np = 0, nstate = 0;
    for (size_t b = 0; b < key->n; ++b) {
        const adem_contact_model *m = table ? table[(K[b] / nmat) * capmat + K[b] % nmat] : NULL;
        if (!m)
            return adem_fail(ADEM_ERR_STATE, "adem_io_checkpoint_restore: the checkpoint has "
                             "contacts of materials (%lld, %lld), which have no contact model "
                             "in the world", (long long)(K[b] / nmat), (long long)(K[b] % nmat));
        for (size_t q = 0; q < b; ++q)
            if (table[(K[q] / nmat) * capmat + K[q] % nmat] == m)
                return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'bp/bucket_pair' names "
                                 "one model twice (buckets %zu and %zu)", q, b);
        if (C[b] < 0 || C[b] > (int64_t)UINT32_MAX)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'bp/bucket_n' value %zu = "
                             "%lld is out of range", b, (long long)C[b]);
        np += (size_t)C[b];
        nstate += (size_t)C[b] * m->ops->state_size;
    }
    static const char *const flags[] = {"bp/valid", "bp/sparse", "bp/periodic_any"};
    for (int k = 0; k < 3; ++k)
        if ((st = ck_get(in, flags[k], CK_I64, 1, &a)) || (st = ck_range(a, 0, 1))) return st;
    const ck_array *pa;
    if ((st = ck_get(in, "bp/periodic_any", CK_I64, 1, &pa))) return st;
    const int periodic = (int)*(const int64_t *)pa->data;
    if ((st = ck_get(in, "bp/rebuilds", CK_I64, 1, &a)) || (st = ck_range(a, 0, INT64_MAX)) ||
        (st = ck_get(in, "bp/broken_gone", CK_I64, 1, &a)) || (st = ck_range(a, 0, INT64_MAX)) ||
        (st = ck_get(in, "bp/dense_steps", CK_I64, 1, &a)) ||
        (st = ck_range(a, INT32_MIN, INT32_MAX)) ||
        (st = ck_get(in, "bp/plen", CK_F64, 3, &a)) || (st = ck_finite(a)) ||
        (st = ck_get(in, "bp/state", CK_F64, nstate, &a)) || (st = ck_finite(a)) ||
        (st = ck_get(in, "bp/tag", CK_I64, np, &a)) || (st = ck_range(a, 0, ((int64_t)1 << 33))) ||
        (st = ck_get(in, "bp/shift", CK_F64, periodic ? 3 * np : 0, &a)) ||
        (st = ck_finite(a)) ||
        (st = ck_get(in, "bp/out", CK_F64, PAIR_OUT * np, &a)) || (st = ck_finite(a)) ||
        (st = ck_get(in, "bp/kst", CK_F64, np, &a)) || (st = ck_finite(a)) ||
        (st = ck_get(in, "bp/ov", CK_F64, np, &a)) || (st = ck_finite(a)) ||
        (st = ck_get(in, "bp/pc", CK_F64, np, &a)))
        return st;
    /* each law's own check of its states (a Burger's contact's flags) */
    const ck_array *sa;
    if ((st = ck_get(in, "bp/state", CK_F64, nstate, &sa))) return st;
    const double *S = sa->data;
    for (size_t b = 0, off = 0; b < key->n; ++b) {
        const law_ops *ops = table[(K[b] / nmat) * capmat + K[b] % nmat]->ops;
        for (int64_t k = 0; k < C[b]; ++k, off += ops->state_size)
            if (ops->state_valid && !ops->state_valid(S + off))
                return adem_fail(ADEM_ERR_FORMAT,
                                 "checkpoint: dataset 'bp/state' holds a %s state at value %zu "
                                 "that the law cannot have",
                                 ops->name, off);
    }
    if ((st = ck_get(in, "bp/x0", CK_F64, CK_ANY, &a))) return st;
    if (a->n != 0 && a->n != 3 * ns)
        return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'bp/x0' has %zu values, want 0 "
                         "or %zu", a->n, 3 * ns);
    if ((st = ck_finite(a))) return st;
    const ck_array *pi, *pj;
    if ((st = ck_get(in, "bp/pi", CK_I64, np, &pi)) || (st = ck_range(pi, 0, (int64_t)ns - 1)) ||
        (st = ck_get(in, "bp/pj", CK_I64, np, &pj)) || (st = ck_range(pj, 0, (int64_t)ns - 1)))
        return st;
    /* within a bucket the pairs come by owner (the kernels' chunks and ranges rely on it) */
    const int64_t *I = pi->data, *J = pj->data;
    for (size_t b = 0, off = 0; b < key->n; off += (size_t)C[b], ++b)
        for (size_t k = off; k < off + (size_t)C[b]; ++k) {
            if (I[k] == J[k] || (k > off && I[k] < I[k - 1]))
                return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'bp/pi' pair %zu (%lld, "
                                 "%lld) is out of order or joins a sphere to itself", k,
                                 (long long)I[k], (long long)J[k]);
        }
    return ADEM_OK;
}

adem_status bp_ckpt_reserve(adem_broadphase *bp, adem_store *s, const ck_set *in)
{
    adem_status st = ADEM_OK;
    const ck_array *key = NULL, *cnt = NULL, *pa = NULL, *sa = NULL;
    if ((st = ck_get(in, "bp/bucket_pair", CK_I64, CK_ANY, &key)) ||
        (st = ck_get(in, "bp/bucket_n", CK_I64, key->n, &cnt)) ||
        (st = ck_get(in, "bp/periodic_any", CK_I64, 1, &pa)) ||
        (st = ck_get(in, "bp/state", CK_F64, CK_ANY, &sa)))
        return st;
    const int64_t *C = cnt->data;
    const int nb = (int)key->n;
    size_t np = 0, ns = s->ns;
    for (int b = 0; b < nb; ++b) np += (size_t)C[b];
    const uint8_t *old_near = bp->near;
    if ((st = grow_pairs(bp, np, (int)*(const int64_t *)pa->data))) return st;
    if (grow_spheres(bp, ns))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory restoring the neighbour list");
    st = reserve_gather(bp, ns, np, nb);
    if (s->near == old_near) s->near = bp->near; /* (the contents were kept) */
    if (st) return st;
    const int pool = bp->spool_cur;
    if (sa->n + 1 > bp->spool_cap[pool]) {
        /* (the current buckets' states move along: the list stays as it was until _apply) */
        size_t used = 0;
        for (int b = 0; b < bp->nbk; ++b) used += bp->bk[b].n * bp->bk[b].model->ops->state_size;
        size_t cap = (used > sa->n ? used : sa->n) + 1;
        double *q = malloc(cap * sizeof *q);
        if (!q) return adem_fail(ADEM_ERR_NOMEM, "out of memory for the history of %zu pairs",
                                 np);
        for (int b = 0; b < bp->nbk; ++b) {
            size_t k = bp->bk[b].n * bp->bk[b].model->ops->state_size;
            double *moved = q + (bp->bk[b].state - bp->spool[pool]);
            if (k) memcpy(moved, bp->bk[b].state, k * sizeof *q);
            bp->bk[b].state = moved;
        }
        free(bp->spool[pool]);
        bp->spool[pool] = q, bp->spool_cap[pool] = cap;
    }
    if (bp->ck_bk) free_buckets(bp->ck_bk, bp->ck_nbk);
    bp->ck_bk = adem_calloc((size_t)nb + 1, sizeof *bp->ck_bk);
    bp->ck_nbk = 0;
    if (!bp->ck_bk) return ADEM_ERR_NOMEM;
    bp->ck_nbk = nb;
    for (int b = 0; b < nb; ++b) {
        bp->ck_bk[b].chunk = malloc(((size_t)C[b] / BP_CHUNK + 2) * sizeof(size_t));
        if (!bp->ck_bk[b].chunk) return ADEM_ERR_NOMEM;
    }
    return ADEM_OK;
}

void bp_ckpt_apply(adem_broadphase *bp, adem_store *s, const ck_set *in,
                   adem_contact_model *const *table, int32_t nmat, int32_t capmat)
{
    adem_status st = ADEM_OK; /* (checked: every lookup succeeds) */
    const int64_t *K = ck_i64(in, "bp/bucket_pair", CK_ANY, &st);
    const ck_array *cnt;
    ck_get(in, "bp/bucket_n", CK_I64, CK_ANY, &cnt);
    const int64_t *C = cnt->data;
    const double *state = ck_f64(in, "bp/state", CK_ANY, &st);
    const int64_t *I = ck_i64(in, "bp/pi", CK_ANY, &st), *J = ck_i64(in, "bp/pj", CK_ANY, &st);
    const ck_array *x0;
    ck_get(in, "bp/x0", CK_F64, CK_ANY, &x0);
    const int nb = (int)cnt->n;
    size_t np = 0;
    for (int b = 0; b < nb; ++b) np += (size_t)C[b];
    for (size_t c = 0; c < np; ++c) bp->pi[c] = (uint32_t)I[c], bp->pj[c] = (uint32_t)J[c];
    bp->periodic_any = (int)*ck_i64(in, "bp/periodic_any", 1, &st);
    if (np) {
        memcpy(bp->tag, ck_i64(in, "bp/tag", np, &st), np * sizeof *bp->tag);
        if (bp->periodic_any) memcpy(bp->shift, ck_f64(in, "bp/shift", 3 * np, &st), 3 * np * 8);
        memcpy(bp->out, ck_f64(in, "bp/out", PAIR_OUT * np, &st), PAIR_OUT * np * 8);
        memcpy(bp->kst, ck_f64(in, "bp/kst", np, &st), np * sizeof(double));
        memcpy(bp->ov, ck_f64(in, "bp/ov", np, &st), np * sizeof(double));
        memcpy(bp->pc, ck_f64(in, "bp/pc", np, &st), np * sizeof(double));
    }
    memcpy(bp->plen, ck_f64(in, "bp/plen", 3, &st), sizeof bp->plen);
    double *pool = bp->spool[bp->spool_cur];
    size_t off = 0, soff = 0;
    for (int b = 0; b < nb; ++b) {
        bp_bucket *B = &bp->ck_bk[b];
        B->model = table[(K[b] / nmat) * capmat + K[b] % nmat];
        B->off = off, B->n = (size_t)C[b];
        B->state = pool + soff;
        size_t ss = B->model->ops->state_size;
        if (B->n && ss) memcpy(B->state, state + soff, B->n * ss * sizeof(double));
        soff += B->n * ss;
        size_t q = 0;
        B->chunk[q++] = off;
        for (size_t k = 1; k < B->n; ++k)
            if (off + k - B->chunk[q - 1] >= BP_CHUNK && bp->pi[off + k] != bp->pi[off + k - 1])
                B->chunk[q++] = off + k;
        B->chunk[q] = off + B->n;
        B->nchunk = B->n ? q : 0;
        off += B->n;
    }
    free_buckets(bp->bk, bp->nbk);
    bp->bk = bp->ck_bk, bp->nbk = nb;
    bp->ck_bk = NULL, bp->ck_nbk = 0;
    bp->np = np;
    fill_gather(bp, s, s->ns, np);
    if (x0->n) memcpy(bp->x0, x0->data, x0->n * sizeof(double));
    bp->valid = (int)*ck_i64(in, "bp/valid", 1, &st) && x0->n;
    bp->rebuilds = *ck_i64(in, "bp/rebuilds", 1, &st);
    bp->broken_gone = *ck_i64(in, "bp/broken_gone", 1, &st);
    bp->sparse = (int)*ck_i64(in, "bp/sparse", 1, &st);
    bp->dense_steps = (int)*ck_i64(in, "bp/dense_steps", 1, &st);
    (void)st;
}
