/* contact.h: creating models and assigning them, with bad input (a status and a message
 * naming the bad value, never a crash). */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"

Suite *contact_suite(void);

START_TEST(test_linear_create_bad)
{
    adem_linear_def ld;
    adem_contact_model *m = (adem_contact_model *)&ld;
    adem_linear_def_init(&ld);
    ADEM_ASSERT_FAILS(adem_contact_model_linear_create(NULL, &ld), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_contact_model_linear_create(&m, NULL), ADEM_ERR_NULL, "def");
    ck_assert_ptr_null(m);
    memset(&ld, 0x77, sizeof ld);
    m = (adem_contact_model *)&ld;
    ADEM_ASSERT_FAILS(adem_contact_model_linear_create(&m, &ld), ADEM_ERR_UNINIT, "0x77777777");
    ck_assert_ptr_null(m);
#define BAD(field, value, code, needle)                                                \
    do {                                                                               \
        adem_linear_def_init(&ld);                                                     \
        ld.field = value;                                                              \
        ADEM_ASSERT_FAILS(adem_contact_model_linear_create(&m, &ld), code, needle);    \
        ck_assert_ptr_null(m);                                                         \
    } while (0)
    BAD(kn, 0.0, ADEM_ERR_INVALID, "kn = 0");
    BAD(kn, -5.0, ADEM_ERR_INVALID, "kn = -5");
    BAD(kn, NAN, ADEM_ERR_INVALID, "kn = nan");
    BAD(kn, INFINITY, ADEM_ERR_INVALID, "kn = inf");
    BAD(ks, -1.0, ADEM_ERR_INVALID, "ks = -1");
    BAD(ks, NAN, ADEM_ERR_INVALID, "ks = nan");
    BAD(friction, -0.1, ADEM_ERR_INVALID, "friction = -0.1");
    BAD(friction, NAN, ADEM_ERR_INVALID, "friction = nan");
    BAD(damping, -0.2, ADEM_ERR_INVALID, "damping = -0.2");
    BAD(damping, NAN, ADEM_ERR_INVALID, "damping = nan");
    BAD(stiffness_mode, (adem_stiffness_mode)7, ADEM_ERR_INVALID, "stiffness_mode 7");
    BAD(damping_mode, (adem_damping_mode)-3, ADEM_ERR_INVALID, "damping_mode -3");
#undef BAD
    /* restitution must lie in (0, 1] */
    const double bad_e[] = {0.0, -0.5, 1.0000001, NAN};
    const char *needle[] = {"damping = 0", "-0.5", "1", "nan"};
    for (int k = 0; k < 4; ++k) {
        adem_linear_def_init(&ld);
        ld.damping_mode = ADEM_DAMPING_RESTITUTION;
        ld.damping = bad_e[k];
        ADEM_ASSERT_FAILS(adem_contact_model_linear_create(&m, &ld), ADEM_ERR_INVALID,
                          needle[k]);
    }
    /* MODULUS mode checks its own parameters (and ignores kn, ks) */
    adem_linear_def_init(&ld);
    ld.stiffness_mode = ADEM_STIFFNESS_MODULUS;
    ld.kn = -1.0;
    ld.emod = 0.0;
    ADEM_ASSERT_FAILS(adem_contact_model_linear_create(&m, &ld), ADEM_ERR_INVALID, "emod = 0");
    ld.emod = 1e9, ld.kratio = -2.0;
    ADEM_ASSERT_FAILS(adem_contact_model_linear_create(&m, &ld), ADEM_ERR_INVALID,
                      "kratio = -2");
    ld.kratio = 2.0;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&m, &ld));
    ck_assert_int_eq(adem_contact_model_law(m), ADEM_LAW_LINEAR);
    adem_contact_model_destroy(m);
    /* the edges of the valid ranges are accepted: e = 1, ratio 0, mu 0, ks 0 */
    adem_linear_def_init(&ld);
    ld.damping_mode = ADEM_DAMPING_RESTITUTION, ld.damping = 1.0, ld.friction = 0.0;
    ld.ks = 0.0;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&m, &ld));
    adem_contact_model_destroy(m);
}
END_TEST

START_TEST(test_set_contact_model_bad)
{
    const double g[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t a = sc_material(w, 2650.0), b = sc_material(w, 1000.0);
    adem_contact_model *m = sc_linear(1e5, 1e4, 0.5, 0.0);
    ADEM_ASSERT_FAILS(adem_world_set_contact_model(NULL, a, b, m), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_set_contact_model(w, a, 2, m), ADEM_ERR_RANGE, "(0, 2)");
    ADEM_ASSERT_FAILS(adem_world_set_contact_model(w, -1, b, m), ADEM_ERR_RANGE, "(-1, 1)");
    ADEM_ASSERT_FAILS(adem_world_set_contact_model(w, 5, 9, m), ADEM_ERR_RANGE, "2 materials");
    /* the world copies the model: destroying the handle right away is allowed */
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, b, a, m));
    adem_contact_model_destroy(m);
    /* replacing and removing (NULL) an assignment; the same model on the diagonal */
    m = sc_linear(2e5, 1e4, 0.5, 0.0);
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, a, b, m));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, a, a, m));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, b, b, m));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, b, a, NULL));
    adem_contact_model_destroy(m);
    /* adding a material after assignments keeps them (the table grows) */
    for (int k = 0; k < 12; ++k) sc_material(w, 2000.0 + k);
    ck_assert_int_eq(adem_world_material_count(w), 14);
    adem_world_destroy(w); /* frees the copies: ASan checks for leaks and double frees */
}
END_TEST

/* Two balls 1 mm into each other, materials a and b. */
static adem_world *pair_world(int32_t *a, int32_t *b)
{
    const double g[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    *a = sc_material(w, 2650.0), *b = sc_material(w, 2650.0);
    const double pa[3] = {0.5, 0.5, 0.5}, pb[3] = {0.5, 0.5, 0.519};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, *a, pa, 0.01, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, *b, pb, 0.01, NULL));
    return w;
}

static size_t ncontacts(const adem_world *w)
{
    size_t n = 9;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &n));
    return n;
}

START_TEST(test_assignment_selects_pairs)
{
    /* a pair of materials without a model does not interact; with one it does, in either
     * order of the materials, and the copy survives the handle */
    int32_t a, b;
    adem_world *w = pair_world(&a, &b);
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ck_assert_uint_eq(ncontacts(w), 0);
    sc_assign(w, b, a, sc_linear(1e5, 1e4, 0.5, 0.0)); /* takes effect at the next step */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ck_assert_uint_eq(ncontacts(w), 1);
    double f[3];
    sc_get3(w, ADEM_STATE_FORCE, 1, f);
    /* k_n d, d = 1e-3 m; the step moves each ball by ~F dt^2 / m = 9e-9 m: 2e-5 of d */
    ADEM_ASSERT_REL(f[2], 1e5 * 1e-3, 1e-4, "k_n d after one 1e-6 s step");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_model_replaced_between_steps)
{
    /* contact.h: assignments may change between steps and take effect at the next step.
     * Replacing or removing the model of a pair that has live contacts must neither crash
     * nor read the replaced model: the stats (elastic energy of the contacts) right after
     * the change and the next steps work. */
    int32_t a, b;
    adem_world *w = pair_world(&a, &b);
    sc_assign(w, a, b, sc_linear(1e5, 1e4, 0.5, 0.0));
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ck_assert_uint_eq(ncontacts(w), 1);
    sc_assign(w, a, b, sc_linear(3e5, 1e4, 0.5, 0.0)); /* a stiffer model */
    adem_world_stats st = sc_stats(w);                 /* energy of the contact as it was */
    ADEM_ASSERT_REL(st.pe_elastic, 0.5 * 1e5 * 1e-3 * 1e-3, 1e-3,
                    "elastic energy of the last evaluated contact, k d^2 / 2");
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    double f[3];
    sc_get3(w, ADEM_STATE_FORCE, 1, f);
    ADEM_ASSERT_REL(f[2], 3e5 * 1e-3, 1e-3, "the new k_n acts from the next step");
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, a, b, NULL)); /* removed */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ck_assert_uint_eq(ncontacts(w), 0);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

Suite *contact_suite(void)
{
    Suite *s = suite_create("contact");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"linear_create_bad", test_linear_create_bad},
        {"set_contact_model_bad", test_set_contact_model_bad},
        {"assignment_selects_pairs", test_assignment_selects_pairs},
        {"model_replaced_between_steps", test_model_replaced_between_steps},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
