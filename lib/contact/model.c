#include "contact/law.h"

#include <string.h>

#include "contact/burgers.h"
#include "contact/linear.h"

void adem_linear_def_init(adem_linear_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->stiffness_mode = ADEM_STIFFNESS_CONTACT;
    def->kn = 1e5;
    def->ks = 1e5 * 2.0 / 7.0;
    def->emod = 55.5e9;
    def->kratio = 2.5;
    def->friction = 0.5;
    def->damping_mode = ADEM_DAMPING_RATIO;
    def->damping = 0.0;
    def->clip_attraction = 0;
}

static adem_status model_new(adem_contact_model **out, const law_ops *ops, const void *params)
{
    adem_contact_model *m = adem_calloc(1, sizeof *m);
    if (!m) return ADEM_ERR_NOMEM;
    m->params = adem_calloc(1, ops->param_size);
    if (!m->params) {
        free(m);
        return ADEM_ERR_NOMEM;
    }
    memcpy(m->params, params, ops->param_size);
    m->ops = ops;
    *out = m;
    return ADEM_OK;
}

adem_status adem_contact_model_linear_create(adem_contact_model **out,
                                             const adem_linear_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    linear_params p = {0};
    p.mode = def->stiffness_mode;
    if (p.mode == ADEM_STIFFNESS_CONTACT) {
        ADEM_CHECK_POS(def->kn, "N/m");
        ADEM_CHECK_NONNEG(def->ks, "N/m");
    } else if (p.mode == ADEM_STIFFNESS_MODULUS) {
        ADEM_CHECK_POS(def->emod, "Pa");
        ADEM_CHECK_POS(def->kratio, "(-)");
    } else {
        return adem_fail(ADEM_ERR_INVALID, "%s: stiffness_mode %d is not a known mode",
                         __func__, (int)def->stiffness_mode);
    }
    ADEM_CHECK_NONNEG(def->friction, "(-)");
    p.kn = def->kn, p.ks = def->ks, p.emod = def->emod, p.kratio = def->kratio;
    p.mu = def->friction;
    if (def->clip_attraction != 0 && def->clip_attraction != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->clip_attraction = %d must be 0 or 1",
                         __func__, def->clip_attraction);
    p.clip = def->clip_attraction != 0;
    if (def->damping_mode == ADEM_DAMPING_RATIO) {
        ADEM_CHECK_NONNEG(def->damping, "(ratio)");
        p.zeta = def->damping;
    } else if (def->damping_mode == ADEM_DAMPING_RESTITUTION) {
        double e = def->damping;
        if (!(isfinite(e) && e > 0.0 && e <= 1.0))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: restitution def->damping = %g must be in (0, 1]", __func__,
                             e);
        double le = log(e);
        p.zeta = -le / sqrt(3.14159265358979323846 * 3.14159265358979323846 + le * le);
    } else {
        return adem_fail(ADEM_ERR_INVALID, "%s: damping_mode %d is not a known mode",
                         __func__, (int)def->damping_mode);
    }
    return model_new(out, &adem_linear_ops, &p);
}

void adem_contact_model_destroy(adem_contact_model *model)
{
    if (!model) return;
    free(model->params);
    free(model);
}

adem_contact_law adem_contact_model_law(const adem_contact_model *model)
{
    ADEM_NULL_RETURN(model, ADEM_LAW_NONE);
    return model->ops->law;
}

adem_status contact_model_clone(const adem_contact_model *m, adem_contact_model **out)
{
    return model_new(out, m->ops, m->params);
}

void adem_burgers_def_init(adem_burgers_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->K_mn = 1e5, def->C_mn = 1e7, def->K_kn = 2.4e4, def->C_kn = 3.6e5;
    def->K_ms = def->K_mn / 2.7, def->C_ms = def->C_mn / 2.7;
    def->K_ks = def->K_kn / 2.7, def->C_ks = def->C_kn / 2.7;
    def->friction = 0.5;
    def->tension_mode = ADEM_TENSION_BONDED;
    def->kelvin_update = ADEM_KELVIN_TRAPEZOIDAL;
}

/* spring: > 0, INFINITY allowed; dashpot: >= 0 (Kelvin) or > 0 with INFINITY (Maxwell) */
static adem_status branch(bg_branch *b, double km, double cm, double kk, double ck,
                          const char *what)
{
    if (!(km > 0.0) || isnan(km))
        return adem_fail(ADEM_ERR_INVALID, "adem_contact_model_burgers_create: K_m%s = %g N/m "
                         "must be > 0 (INFINITY = rigid)", what, km);
    if (!(cm > 0.0) || isnan(cm))
        return adem_fail(ADEM_ERR_INVALID, "adem_contact_model_burgers_create: C_m%s = %g N s/m "
                         "must be > 0 (INFINITY = no Maxwell dashpot)", what, cm);
    if (!(kk > 0.0) || isnan(kk))
        return adem_fail(ADEM_ERR_INVALID, "adem_contact_model_burgers_create: K_k%s = %g N/m "
                         "must be > 0 (INFINITY = no Kelvin element)", what, kk);
    if (!(ck >= 0.0) || !isfinite(ck))
        return adem_fail(ADEM_ERR_INVALID, "adem_contact_model_burgers_create: C_k%s = %g N s/m "
                         "must be finite and >= 0", what, ck);
    if (isinf(km) && isinf(cm) && isinf(kk))
        return adem_fail(ADEM_ERR_INVALID, "adem_contact_model_burgers_create: the %s branch is "
                         "rigid (K_m, C_m and K_k all infinite)", what[0] ? "shear" : "normal");
    b->inv_km = isinf(km) ? 0.0 : 1.0 / km;
    b->inv_cm = isinf(cm) ? 0.0 : 1.0 / cm;
    b->inv_kk = isinf(kk) ? 0.0 : 1.0 / kk;
    b->ck = ck;
    return ADEM_OK;
}

adem_status adem_contact_model_burgers_create(adem_contact_model **out,
                                              const adem_burgers_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    burgers_params p;
    memset(&p, 0, sizeof p);
    adem_status st = branch(&p.n, def->K_mn, def->C_mn, def->K_kn, def->C_kn, "n");
    if (st) return st;
    if ((st = branch(&p.s, def->K_ms, def->C_ms, def->K_ks, def->C_ks, "s"))) return st;
    ADEM_CHECK_NONNEG(def->friction, "(-)");
    ADEM_CHECK_NONNEG(def->tensile_strength, "N");
    ADEM_CHECK_NONNEG(def->shear_strength, "N");
    if (def->tension_mode < ADEM_TENSION_BONDED || def->tension_mode > ADEM_TENSION_NONE)
        return adem_fail(ADEM_ERR_INVALID, "%s: tension_mode %d is not a known mode", __func__,
                         (int)def->tension_mode);
    if (def->kelvin_update != ADEM_KELVIN_TRAPEZOIDAL && def->kelvin_update != ADEM_KELVIN_EXPONENTIAL)
        return adem_fail(ADEM_ERR_INVALID, "%s: kelvin_update %d is not a known option", __func__,
                         (int)def->kelvin_update);
    p.mu = def->friction;
    p.tension = def->tension_mode;
    p.tensile = def->tensile_strength;
    p.shear = def->shear_strength;
    p.exact = def->kelvin_update == ADEM_KELVIN_EXPONENTIAL;
    return model_new(out, &adem_burgers_ops, &p);
}
