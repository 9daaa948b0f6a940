#include "world/store.h"

#include <string.h>

#include "core/omp.h"
#include "core/vec.h"

#define GROW(field, count, elem)                                                       \
    do {                                                                               \
        void *p_ = adem_realloc(s->field, (count), (elem));                            \
        if (!p_) return ADEM_ERR_NOMEM;                                                \
        s->field = p_;                                                                 \
    } while (0)

adem_status store_reserve_spheres(adem_store *s, size_t n)
{
    if (n <= s->cap_s) return ADEM_OK;
    size_t c = s->cap_s ? s->cap_s : 64;
    while (c < n) c += c / 2;
    GROW(x, 3 * c, sizeof(double));
    GROW(v, 3 * c, sizeof(double));
    GROW(w, 3 * c, sizeof(double));
    GROW(f, 3 * c, sizeof(double));
    GROW(t, 3 * c, sizeof(double));
    GROW(r, c, sizeof(double));
    GROW(m_dyn, c, sizeof(double));
    GROW(inv_m, c, sizeof(double));
    GROW(inv_i, c, sizeof(double));
    GROW(inv_mb, c, sizeof(double));
    GROW(kstiff, c, sizeof(double));
    GROW(alt, 2 * c, sizeof(double));
    GROW(alt_n, c, 1);
    GROW(mat, c, sizeof(int32_t));
    GROW(clump, c, sizeof(int32_t));
    GROW(sid, c, sizeof(int64_t));
    GROW(body, c, sizeof(int64_t));
    s->cap_s = c;
    return ADEM_OK;
}

adem_status store_reserve_bodies(adem_store *s, size_t n)
{
    if (n <= s->cap_b) return ADEM_OK;
    size_t c = s->cap_b ? s->cap_b : 64;
    while (c < n) c += c / 2;
    GROW(bkind, c, 1);
    GROW(bidx, c, sizeof(size_t));
    GROW(bx0, 3 * c, sizeof(double));
    GROW(bfixed, c, 1);
    if (s->bext) {
        GROW(bext, 6 * c, sizeof(double));
        memset(s->bext + 6 * s->cap_b, 0, 6 * (c - s->cap_b) * sizeof(double));
    }
    s->cap_b = c;
    return ADEM_OK;
}

adem_status store_reserve_clumps(adem_store *s, size_t nc, size_t npeb)
{
    if (nc > s->cap_c) {
        size_t c = s->cap_c ? s->cap_c : 16;
        while (c < nc) c += c / 2;
        GROW(cx, 3 * c, sizeof(double));
        GROW(cv, 3 * c, sizeof(double));
        GROW(cL, 3 * c, sizeof(double));
        GROW(cw, 3 * c, sizeof(double));
        GROW(cq, 4 * c, sizeof(double));
        GROW(cI, 3 * c, sizeof(double));
        GROW(cm, c, sizeof(double));
        GROW(cvol, c, sizeof(double));
        GROW(crad, c, sizeof(double));
        GROW(cf, 3 * c, sizeof(double));
        GROW(ct, 3 * c, sizeof(double));
        GROW(cfixed, c, 1);
        GROW(cbody, c, sizeof(int64_t));
        GROW(peb_start, c + 1, sizeof(size_t));
        s->cap_c = c;
    }
    if (npeb > s->cap_peb) {
        size_t c = s->cap_peb ? s->cap_peb : 64;
        while (c < npeb) c += c / 2;
        GROW(peb_idx, c, sizeof(size_t));
        GROW(peb_b, 3 * c, sizeof(double));
        s->cap_peb = c;
    }
    if (!s->peb_start) {
        GROW(peb_start, 1, sizeof(size_t));
    }
    return ADEM_OK;
}

void store_free(adem_store *s)
{
    void *ptrs[] = {s->x, s->v, s->w, s->f, s->t, s->r, s->m_dyn, s->inv_m, s->inv_i,
                    s->inv_mb, s->kstiff, s->alt, s->alt_n, s->mat, s->clump, s->sid, s->body,
                    s->cx, s->cv, s->cL, s->cw, s->cq, s->cI, s->cm, s->cvol, s->crad, s->cf,
                    s->ct, s->cfixed, s->cbody, s->peb_start, s->peb_idx, s->peb_b, s->bkind,
                    s->bidx, s->bx0, s->bext, s->bfixed, s->scratch};
    for (size_t k = 0; k < sizeof ptrs / sizeof ptrs[0]; ++k) free(ptrs[k]);
    memset(s, 0, sizeof *s);
}

/* base[k] = old base[perm[k]], through tmp (n * elem bytes); a memcpy of a constant size per
 * element for the sizes the store uses (the compiler makes moves of them; a call per
 * element cost more than the copy) */
static void permute_array(void *base, size_t elem, size_t n, const size_t *perm, void *tmp)
{
    const char *src = base;
    char *t = tmp;
#define PERMUTE(sz)                                                                       \
    for (size_t k = 0; k < n; ++k) memcpy(t + k * (sz), src + perm[k] * (sz), (sz))
    if (elem == 3 * sizeof(double)) PERMUTE(3 * sizeof(double));
    else if (elem == sizeof(double)) PERMUTE(sizeof(double));
    else if (elem == sizeof(int32_t)) PERMUTE(sizeof(int32_t));
    else PERMUTE(elem);
#undef PERMUTE
    memcpy(base, tmp, n * elem);
}

adem_status store_permute(adem_store *s, const size_t *perm, int threads)
{
    size_t n = s->ns;
    struct { void *p; size_t elem; } arrs[] = {
        {s->x, 3 * sizeof(double)},   {s->v, 3 * sizeof(double)},
        {s->w, 3 * sizeof(double)},   {s->f, 3 * sizeof(double)},
        {s->t, 3 * sizeof(double)},   {s->r, sizeof(double)},
        {s->m_dyn, sizeof(double)},   {s->inv_m, sizeof(double)},
        {s->inv_i, sizeof(double)},   {s->inv_mb, sizeof(double)},
        {s->kstiff, sizeof(double)},  {s->alt, 2 * sizeof(double)},
        {s->alt_n, 1},                {s->mat, sizeof(int32_t)},
        {s->clump, sizeof(int32_t)},  {s->sid, sizeof(int64_t)},
        {s->body, sizeof(int64_t)},
    };
    /* one buffer per thread for the largest element (the first also for the inverse
     * permutation), kept: a reordering comes with every neighbour-list rebuild */
    const int na = (int)(sizeof arrs / sizeof arrs[0]);
    if (threads > na) threads = na;
    if (threads < 1) threads = 1;
    size_t one = (3 * sizeof(double) * n + 63) / 64 * 64 + 64;
    size_t need = one * (size_t)threads;
    if (need > s->cap_scratch) {
        void *q = realloc(s->scratch, need);
        if (!q) return adem_fail(ADEM_ERR_NOMEM, "out of memory reordering %zu spheres", n);
        s->scratch = q, s->cap_scratch = need;
    }
    char *tmp0 = s->scratch;
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1) if (threads > 1)
    for (int a = 0; a < na; ++a)
        permute_array(arrs[a].p, arrs[a].elem, n, perm, tmp0 + one * (size_t)adem_omp_thread());
    void *tmp = tmp0;
    /* inverse permutation: old index -> new index (in the same buffer: 3 doubles >= one
     * size_t per sphere) */
    size_t *inv = tmp;
    for (size_t k = 0; k < n; ++k) inv[perm[k]] = k;
    for (size_t p = 0; p < s->npeb; ++p) s->peb_idx[p] = inv[s->peb_idx[p]];
    for (size_t b = 0; b < s->nb; ++b)
        if (s->bkind[b] == 0) s->bidx[b] = inv[s->bidx[b]];
    s->sphere_order_changed = 1;
    return ADEM_OK;
}

void store_clump_update_omega(adem_store *s, size_t c)
{
    double R[9], lb[3];
    quat_to_mat(s->cq + 4 * c, R);
    mat_tvec(R, s->cL + 3 * c, lb);
    for (int k = 0; k < 3; ++k) lb[k] /= s->cI[3 * c + k];
    mat_vec(R, lb, s->cw + 3 * c);
}

void store_clump_update_pebbles(adem_store *s, size_t c)
{
    double R[9];
    quat_to_mat(s->cq + 4 * c, R);
    const double *X = s->cx + 3 * c, *V = s->cv + 3 * c, *W = s->cw + 3 * c;
    for (size_t p = s->peb_start[c]; p < s->peb_start[c + 1]; ++p) {
        size_t i = s->peb_idx[p];
        double a[3], wa[3];
        mat_vec(R, s->peb_b + 3 * p, a);
        v3_cross(W, a, wa);
        for (int k = 0; k < 3; ++k) {
            s->x[3 * i + k] = X[k] + a[k];
            s->v[3 * i + k] = V[k] + wa[k];
            s->w[3 * i + k] = W[k];
        }
    }
}
