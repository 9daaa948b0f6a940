#include "world/world_ckpt.h"

#include <string.h>

#include "contact/law.h"
#include "world/world_link.h"
#include "world/world_priv.h"

#define FN "adem_io_checkpoint_restore"

/* FNV-1a over a model's law and parameter block: equal models, equal hashes. */
static int64_t model_hash(const adem_contact_model *m)
{
    uint64_t h = 0xCBF29CE484222325ull;
    const unsigned char *c = m->params;
    for (size_t k = 0; k < m->ops->param_size; ++k) h = (h ^ c[k]) * 0x100000001B3ull;
    return (int64_t)(h >> 1);
}

adem_status world_ckpt_save(const adem_world *w, ck_set *out)
{
    if (w->unstable)
        return adem_fail(ADEM_ERR_STATE, "adem_io_checkpoint_write: the world became unstable "
                         "at step %lld; set its state again first", (long long)w->steps);
    const adem_store *s = &w->s;
    const size_t ns = s->ns, nc = s->nc, nb = s->nb, nm = (size_t)w->nmat;
    adem_status st;
    int64_t counts[6] = {(int64_t)nb, (int64_t)ns, (int64_t)nc, (int64_t)s->npeb, w->nmat,
                         s->next_sid};
    int64_t flags[4] = {s->sphere_order_changed, s->f_zero, w->forces_valid, w->half_done};
    double scal[8] = {w->time,    w->dt_last,    w->skin,      w->drift,
                      w->half_dt, w->half_drift, w->half_peb2, w->wall_disp0};
    double *dens = malloc((nm + 1) * sizeof *dens);
    int64_t *law = malloc((nm * nm + 1) * sizeof *law), *hash = malloc((nm * nm + 1) * 8);
    if (dens && law && hash)
        for (size_t a = 0; a < nm; ++a) {
            dens[a] = w->mats[a].density;
            for (size_t b = 0; b < nm; ++b) {
                const adem_contact_model *m = w->table[a * (size_t)w->capmat + b];
                law[a * nm + b] = m ? (int64_t)m->ops->law : -1;
                hash[a * nm + b] = m ? model_hash(m) : 0;
            }
        }
    /* (the owned buffers first: each goes to the set, or is freed after a failure) */
    st = ck_put_owned(out, "world/material_density", "kg/m^3", CK_F64, nm, dens);
    if (st) free(law);
    else st = ck_put_owned(out, "world/model_law", NULL, CK_I64, nm * nm, law);
    if (st) free(hash);
    else st = ck_put_owned(out, "world/model_hash", NULL, CK_I64, nm * nm, hash);
    if (st || (st = ck_put_copy(out, "world/counts", NULL, CK_I64, 6, counts)) ||
        (st = ck_put_copy(out, "world/flags", NULL, CK_I64, 4, flags)) ||
        (st = ck_put_i1(out, "world/steps", w->steps)) ||
        (st = ck_put_copy(out, "world/scalars", "s, s, m, m, s, m, m^2, m", CK_F64, 8, scal)) ||
        (st = ck_put(out, "world/gravity", "m/s^2", CK_F64, 3, w->def.gravity)) ||
        /* spheres, in the store's order */
        (st = ck_put(out, "world/x", "m", CK_F64, 3 * ns, s->x)) ||
        (st = ck_put(out, "world/v", "m/s", CK_F64, 3 * ns, s->v)) ||
        (st = ck_put(out, "world/w", "rad/s", CK_F64, 3 * ns, s->w)) ||
        (st = ck_put(out, "world/f", "N", CK_F64, 3 * ns, s->f)) ||
        (st = ck_put(out, "world/t", "N m", CK_F64, 3 * ns, s->t)) ||
        (st = ck_put(out, "world/r", "m", CK_F64, ns, s->r)) ||
        (st = ck_put(out, "world/m_dyn", "kg", CK_F64, ns, s->m_dyn)) ||
        (st = ck_put(out, "world/inv_m", "1/kg", CK_F64, ns, s->inv_m)) ||
        (st = ck_put(out, "world/inv_i", "1/(kg m^2)", CK_F64, ns, s->inv_i)) ||
        (st = ck_put(out, "world/inv_mb", "1/kg", CK_F64, ns, s->inv_mb)) ||
        (st = ck_put(out, "world/kstiff", "N/m", CK_F64, ns, s->kstiff)) ||
        (st = ck_put_i32(out, "world/mat", ns, s->mat)) ||
        (st = ck_put_i32(out, "world/clump", ns, s->clump)) ||
        (st = ck_put(out, "world/sid", NULL, CK_I64, ns, s->sid)) ||
        (st = ck_put(out, "world/body", NULL, CK_I64, ns, s->body)) ||
        /* clumps */
        (st = ck_put(out, "world/clump_x", "m", CK_F64, 3 * nc, s->cx)) ||
        (st = ck_put(out, "world/clump_v", "m/s", CK_F64, 3 * nc, s->cv)) ||
        (st = ck_put(out, "world/clump_L", "kg m^2/s", CK_F64, 3 * nc, s->cL)) ||
        (st = ck_put(out, "world/clump_w", "rad/s", CK_F64, 3 * nc, s->cw)) ||
        (st = ck_put(out, "world/clump_q", "1", CK_F64, 4 * nc, s->cq)) ||
        (st = ck_put(out, "world/clump_I", "kg m^2", CK_F64, 3 * nc, s->cI)) ||
        (st = ck_put(out, "world/clump_m", "kg", CK_F64, nc, s->cm)) ||
        (st = ck_put(out, "world/clump_vol", "m^3", CK_F64, nc, s->cvol)) ||
        (st = ck_put(out, "world/clump_rad", "m", CK_F64, nc, s->crad)) ||
        (st = ck_put(out, "world/clump_f", "N", CK_F64, 3 * nc, s->cf)) ||
        (st = ck_put(out, "world/clump_t", "N m", CK_F64, 3 * nc, s->ct)) ||
        (st = ck_put_u8(out, "world/clump_fixed", nc, s->cfixed)) ||
        (st = ck_put(out, "world/clump_body", NULL, CK_I64, nc, s->cbody)) ||
        (st = s->peb_start ? ck_put_sz(out, "world/peb_start", nc + 1, s->peb_start)
                           : ck_put_i1(out, "world/peb_start", 0)) || /* (no clump yet) */
        (st = ck_put_sz(out, "world/peb_idx", s->npeb, s->peb_idx)) ||
        (st = ck_put(out, "world/peb_b", "m", CK_F64, 3 * s->npeb, s->peb_b)) ||
        /* bodies, by id */
        (st = ck_put_u8(out, "world/body_kind", nb, s->bkind)) ||
        (st = ck_put_sz(out, "world/body_idx", nb, s->bidx)) ||
        (st = ck_put(out, "world/body_x0", "m", CK_F64, 3 * nb, s->bx0)) ||
        (st = ck_put(out, "world/body_ext", "N, N m", CK_F64, s->bext ? 6 * nb : 0, s->bext)) ||
        (st = ck_put_u8(out, "world/body_fixed", nb, s->bfixed)) ||
        (st = motion_ckpt_save(&w->ws, s, out)) ||
        (st = bp_ckpt_save(w->bp, s, w->table, w->nmat, w->capmat, out)) ||
        (st = fs_ckpt_save(w->fs, out)))
        return st;
    return ADEM_OK;
}

static adem_status get_finite(const ck_set *in, const char *name, size_t n, const ck_array **a)
{
    adem_status st = ck_get(in, name, CK_F64, n, a);
    return st ? st : ck_finite(*a);
}

static adem_status get_range(const ck_set *in, const char *name, size_t n, int64_t lo, int64_t hi,
                             const ck_array **a)
{
    adem_status st = ck_get(in, name, CK_I64, n, a);
    return st ? st : ck_range(*a, lo, hi);
}

static int differs(double a, double b) { return !(fabs(a - b) <= 1e-12 * fabs(b)); }

/* same_params: the contact models must equal the checkpoint's (else only their laws); *equal
 * (may be NULL) gets whether they all do. */
static adem_status ckpt_check(const adem_world *w, const ck_set *in, int same_params,
                              int *equal)
{
    const adem_store *s = &w->s;
    const size_t ns = s->ns, nc = s->nc, nb = s->nb, nm = (size_t)w->nmat;
    adem_status st;
    const ck_array *a;
    /* 1. the make-up */
    if ((st = ck_get(in, "world/counts", CK_I64, 6, &a))) return st;
    const int64_t *cnt = a->data;
    static const char *const what[6] = {"bodies", "spheres", "clumps", "pebbles", "materials",
                                        "stable sphere ids"};
    const int64_t have[6] = {(int64_t)nb, (int64_t)ns, (int64_t)nc, (int64_t)s->npeb, w->nmat,
                             s->next_sid};
    for (int k = 0; k < 6; ++k)
        if (cnt[k] != have[k])
            return adem_fail(ADEM_ERR_STATE, "%s: the checkpoint has %lld %s, the world %lld", FN,
                             (long long)cnt[k], what[k], (long long)have[k]);
    if ((st = get_finite(in, "world/material_density", nm, &a))) return st;
    for (size_t m = 0; m < nm; ++m)
        if (differs(((const double *)a->data)[m], w->mats[m].density))
            return adem_fail(ADEM_ERR_STATE, "%s: material %zu has density %g kg/m^3 in the "
                             "checkpoint, %g in the world", FN, m,
                             ((const double *)a->data)[m], w->mats[m].density);
    const int64_t *law = ck_i64(in, "world/model_law", nm * nm, &st),
                  *hash = ck_i64(in, "world/model_hash", nm * nm, &st);
    if (st) return st;
    int all_equal = 1;
    for (size_t p = 0; p < nm * nm; ++p) {
        const adem_contact_model *m = w->table[(p / nm) * (size_t)w->capmat + p % nm];
        int same = !m || hash[p] == model_hash(m);
        all_equal &= same;
        if (law[p] != (m ? (int64_t)m->ops->law : -1) || (same_params && !same))
            return adem_fail(ADEM_ERR_STATE, "%s: the contact model of materials (%zu, %zu) "
                             "differs from the checkpoint's%s", FN, p / nm, p % nm,
                             same_params ? "" : " in its law");
    }
    if (equal) *equal = all_equal;
    /* 2. spheres: the same spheres (by stable id), in the stored order */
    static const char *const v3[] = {"world/x", "world/v", "world/w", "world/f", "world/t"};
    for (int k = 0; k < 5; ++k)
        if ((st = get_finite(in, v3[k], 3 * ns, &a))) return st;
    static const char *const v1[] = {"world/r", "world/m_dyn", "world/inv_m", "world/inv_i",
                                     "world/inv_mb", "world/kstiff"};
    for (int k = 0; k < 6; ++k)
        if ((st = get_finite(in, v1[k], ns, &a))) return st;
    const ck_array *sid, *mat, *clump, *body, *rad;
    if ((st = get_range(in, "world/sid", ns, 0, s->next_sid - 1, &sid)) ||
        (st = get_range(in, "world/mat", ns, 0, (int64_t)nm - 1, &mat)) ||
        (st = get_range(in, "world/clump", ns, -1, (int64_t)nc - 1, &clump)) ||
        (st = get_range(in, "world/body", ns, 0, (int64_t)nb - 1, &body)) ||
        (st = ck_get(in, "world/r", CK_F64, ns, &rad)))
        return st;
    int64_t *at = malloc(((size_t)s->next_sid + 1) * sizeof *at); /* world sphere of a sid */
    if (!at) return ADEM_ERR_NOMEM;
    for (int64_t q = 0; q < s->next_sid; ++q) at[q] = -1;
    for (size_t i = 0; i < ns; ++i) at[s->sid[i]] = (int64_t)i;
    const int64_t *SID = sid->data, *MAT = mat->data, *CL = clump->data, *BO = body->data;
    const double *R = rad->data;
    for (size_t k = 0; k < ns && !st; ++k) {
        int64_t i = at[SID[k]];
        if (i < 0) {
            st = adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'world/sid' value %zu = %lld "
                           "is repeated or unknown", k, (long long)SID[k]);
        } else if (differs(R[k], s->r[i]) || MAT[k] != s->mat[i] || CL[k] != s->clump[i] ||
                   BO[k] != s->body[i]) {
            st = adem_fail(ADEM_ERR_STATE, "%s: sphere %lld (body %lld) differs: radius %g m, "
                           "material %lld in the checkpoint; %g m, %d in the world", FN,
                           (long long)SID[k], (long long)s->body[i], R[k], (long long)MAT[k],
                           s->r[i], (int)s->mat[i]);
        }
        if (i >= 0) at[SID[k]] = -1; /* (each once) */
    }
    free(at);
    if (st) return st;
    /* 3. clumps */
    static const char *const c3[] = {"world/clump_x", "world/clump_v", "world/clump_L",
                                     "world/clump_w", "world/clump_I", "world/clump_f",
                                     "world/clump_t"};
    for (int k = 0; k < 7; ++k)
        if ((st = get_finite(in, c3[k], 3 * nc, &a))) return st;
    if ((st = get_finite(in, "world/clump_q", 4 * nc, &a)) ||
        (st = get_finite(in, "world/clump_vol", nc, &a)) ||
        (st = get_finite(in, "world/clump_rad", nc, &a)) ||
        (st = get_range(in, "world/clump_fixed", nc, 0, 1, &a)) ||
        (st = get_finite(in, "world/peb_b", 3 * s->npeb, &a)) ||
        (st = get_finite(in, "world/clump_m", nc, &a)))
        return st;
    for (size_t c = 0; c < nc; ++c)
        if (differs(((const double *)a->data)[c], s->cm[c]))
            return adem_fail(ADEM_ERR_STATE, "%s: clump %zu (body %lld) has mass %g kg in the "
                             "checkpoint, %g kg in the world", FN, c, (long long)s->cbody[c],
                             ((const double *)a->data)[c], s->cm[c]);
    const int64_t *cbody = ck_i64(in, "world/clump_body", nc, &st),
                  *pst = ck_i64(in, "world/peb_start", nc + 1, &st);
    if (st) return st;
    for (size_t c = 0; c < nc; ++c)
        if (cbody[c] != s->cbody[c] || pst[c + 1] != (int64_t)s->peb_start[c + 1])
            return adem_fail(ADEM_ERR_STATE, "%s: clump %zu differs (body %lld, pebbles %lld to "
                             "%lld in the checkpoint)", FN, c, (long long)cbody[c],
                             (long long)pst[c], (long long)pst[c + 1]);
    if ((st = get_range(in, "world/peb_idx", s->npeb, 0, (int64_t)ns - 1, &a))) return st;
    const int64_t *pidx = a->data;
    for (size_t c = 0; c < nc; ++c)
        for (size_t p = s->peb_start[c]; p < s->peb_start[c + 1]; ++p)
            if (CL[pidx[p]] != (int64_t)c)
                return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'world/peb_idx' pebble "
                                 "%zu is not a sphere of clump %zu", p, c);
    /* 4. bodies */
    const ck_array *kind, *bidx;
    if ((st = get_range(in, "world/body_kind", nb, 0, 1, &kind)) ||
        (st = get_range(in, "world/body_idx", nb, 0, (int64_t)(ns > nc ? ns : nc), &bidx)) ||
        (st = get_finite(in, "world/body_x0", 3 * nb, &a)) ||
        (st = get_range(in, "world/body_fixed", nb, 0, 1, &a)) ||
        (st = ck_get(in, "world/body_ext", CK_F64, CK_ANY, &a)) || (st = ck_finite(a)))
        return st;
    if (a->n != 0 && a->n != 6 * nb)
        return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'world/body_ext' has %zu values, "
                         "want 0 or %zu", a->n, 6 * nb);
    const int64_t *K = kind->data, *BI = bidx->data;
    for (size_t b = 0; b < nb; ++b) {
        if (K[b] != s->bkind[b])
            return adem_fail(ADEM_ERR_STATE, "%s: body %zu is a %s in the checkpoint, a %s in "
                             "the world", FN, b, K[b] ? "clump" : "ball",
                             s->bkind[b] ? "clump" : "ball");
        int ok = K[b] ? BI[b] < (int64_t)nc && cbody[BI[b]] == (int64_t)b
                      : BI[b] < (int64_t)ns && BO[BI[b]] == (int64_t)b && CL[BI[b]] == -1;
        if (!ok)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'world/body_idx' value %zu = "
                             "%lld does not lead to body %zu", b, (long long)BI[b], b);
    }
    /* 5. counters and flags */
    if ((st = get_range(in, "world/steps", 1, 0, INT64_MAX, &a)) ||
        (st = get_range(in, "world/flags", 4, 0, 1, &a)) ||
        (st = get_finite(in, "world/gravity", 3, &a)) ||
        (st = get_finite(in, "world/scalars", 8, &a)))
        return st;
    const double *sc = a->data;
    for (int k = 1; k < 8; ++k)
        if (sc[k] < 0.0)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'world/scalars' value %d = %g "
                             "must be >= 0", k, sc[k]);
    /* 6. the other modules */
    if ((st = motion_ckpt_check(in, ns, nc)) ||
        (st = bp_ckpt_check(in, ns, w->table, w->nmat, w->capmat)) ||
        (st = fs_ckpt_check(w->fs, in, ns, SID, MAT, w->table, w->capmat)))
        return st;
    return ADEM_OK;
}

adem_status world_ckpt_check(const adem_world *w, const ck_set *in)
{
    return ckpt_check(w, in, 1, NULL);
}

adem_status world_ckpt_check_laws(const adem_world *w, const ck_set *in, int *equal)
{
    return ckpt_check(w, in, 0, equal);
}

adem_status world_ckpt_load(adem_world *w, const ck_set *in)
{
    adem_store *s = &w->s;
    const size_t ns = s->ns, nc = s->nc, nb = s->nb;
    adem_status st = ADEM_OK;
    const ck_array *ext;
    if ((st = ck_get(in, "world/body_ext", CK_F64, CK_ANY, &ext))) return st;
    /* room first: nothing changes before all of it is there */
    if (ext->n && !s->bext) {
        s->bext = adem_calloc(6 * (s->cap_b ? s->cap_b : 1), sizeof(double));
        if (!s->bext) return ADEM_ERR_NOMEM; /* (zeros: no external load, as before) */
    }
    if ((st = motion_ckpt_reserve(&w->ws, ns, nc)) || (st = bp_ckpt_reserve(w->bp, s, in)) ||
        (st = fs_ckpt_reserve(w->fs, in)))
        return st;
#define F64(field, name, n)                                                                 \
    do {                                                                                    \
        const double *q_ = ck_f64(in, name, n, &st);                                        \
        if ((n) > 0) memcpy(s->field, q_, (n) * sizeof(double));                            \
    } while (0)
#define I64(field, name, n, type)                                                           \
    do {                                                                                    \
        const int64_t *q_ = ck_i64(in, name, n, &st);                                       \
        for (size_t k_ = 0; k_ < (n); ++k_) s->field[k_] = (type)q_[k_];                    \
    } while (0)
    F64(x, "world/x", 3 * ns);
    F64(v, "world/v", 3 * ns);
    F64(w, "world/w", 3 * ns);
    F64(f, "world/f", 3 * ns);
    F64(t, "world/t", 3 * ns);
    F64(r, "world/r", ns);
    F64(m_dyn, "world/m_dyn", ns);
    F64(inv_m, "world/inv_m", ns);
    F64(inv_i, "world/inv_i", ns);
    F64(inv_mb, "world/inv_mb", ns);
    F64(kstiff, "world/kstiff", ns);
    /* (the instability check's history is not saved: it starts again, as in a new run) */
    memset(s->alt, 0, 2 * ns * sizeof(double));
    memset(s->alt_n, 0, ns);
    I64(mat, "world/mat", ns, int32_t);
    I64(clump, "world/clump", ns, int32_t);
    I64(sid, "world/sid", ns, int64_t);
    I64(body, "world/body", ns, int64_t);
    F64(cx, "world/clump_x", 3 * nc);
    F64(cv, "world/clump_v", 3 * nc);
    F64(cL, "world/clump_L", 3 * nc);
    F64(cw, "world/clump_w", 3 * nc);
    F64(cq, "world/clump_q", 4 * nc);
    F64(cI, "world/clump_I", 3 * nc);
    F64(cm, "world/clump_m", nc);
    F64(cvol, "world/clump_vol", nc);
    F64(crad, "world/clump_rad", nc);
    F64(cf, "world/clump_f", 3 * nc);
    F64(ct, "world/clump_t", 3 * nc);
    I64(cfixed, "world/clump_fixed", nc, uint8_t);
    I64(peb_idx, "world/peb_idx", s->npeb, size_t);
    F64(peb_b, "world/peb_b", 3 * s->npeb);
    I64(bidx, "world/body_idx", nb, size_t);
    F64(bx0, "world/body_x0", 3 * nb);
    I64(bfixed, "world/body_fixed", nb, uint8_t);
#undef F64
#undef I64
    if (ext->n) memcpy(s->bext, ext->data, 6 * nb * sizeof(double));
    else if (s->bext) memset(s->bext, 0, 6 * nb * sizeof(double));
    const int64_t *fl = ck_i64(in, "world/flags", 4, &st);
    s->sphere_order_changed = (int)fl[0], s->f_zero = (int)fl[1];
    w->forces_valid = (int)fl[2], w->half_done = (int)fl[3];
    w->steps = *ck_i64(in, "world/steps", 1, &st);
    const double *sc = ck_f64(in, "world/scalars", 8, &st);
    w->time = sc[0], w->dt_last = sc[1], w->skin = sc[2], w->drift = sc[3];
    w->half_dt = sc[4], w->half_drift = sc[5], w->half_peb2 = sc[6], w->wall_disp0 = sc[7];
    memcpy(w->def.gravity, ck_f64(in, "world/gravity", 3, &st), sizeof w->def.gravity);
    w->unstable = 0;
    motion_ckpt_apply(&w->ws, in);
    bp_ckpt_apply(w->bp, s, in, w->table, w->nmat, w->capmat);
    fs_ckpt_apply(w->fs, in, s, w->table, w->capmat);
    world_free_retired(w); /* no list refers to a replaced model any more */
    return st;
}
