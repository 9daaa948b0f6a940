#include "testutil.h"

#include <string.h>

int adem_test_contains(const char *hay, const char *needle)
{
    return hay && needle && strstr(hay, needle) != NULL;
}

int32_t adem_test_elastic_material(adem_world *w, double kn, double ks)
{
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t mat;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &mat));
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    bd.K_mn = kn, bd.C_mn = INFINITY, bd.K_kn = INFINITY, bd.C_kn = 0.0;
    bd.K_ms = ks, bd.C_ms = INFINITY, bd.K_ks = INFINITY, bd.C_ks = 0.0;
    adem_contact_model *m;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&m, &bd));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, mat, mat, m));
    adem_contact_model_destroy(m);
    return mat;
}
