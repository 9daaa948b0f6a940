#include "contact/law.h"

#include <string.h>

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
    return model ? model->ops->law : ADEM_LAW_LINEAR;
}

adem_status contact_model_clone(const adem_contact_model *m, adem_contact_model **out)
{
    return model_new(out, m->ops, m->params);
}
