/* Small helpers shared by the Check suites. */
#ifndef ADEM_TESTUTIL_H
#define ADEM_TESTUTIL_H
#include <check.h>
#include <math.h>
#include <asphaltdem/asphaltdem.h>

/* Fails the test with the library's message if a call did not return ADEM_OK. */
#define ADEM_OK_OR_FAIL(call)                                                        \
    do {                                                                             \
        adem_status st_ = (call);                                                    \
        ck_assert_msg(st_ == ADEM_OK, "%s returned %s: %s", #call,                   \
                      adem_status_name(st_), adem_last_error());                     \
    } while (0)

/* Asserts |got - want| <= tol * |want| with a message that states the reason. */
#define ADEM_ASSERT_REL(got, want, tol, why)                                         \
    do {                                                                             \
        double g_ = (got), w_ = (want);                                              \
        ck_assert_msg(fabs(g_ - w_) <= (tol) * fabs(w_),                             \
                      "%s = %.12g, expected %.12g within %g relative (%s)", #got, g_, \
                      w_, (double)(tol), why);                                       \
    } while (0)

/* Asserts that `call` fails with `code` and leaves a message containing `needle`. */
#define ADEM_ASSERT_FAILS(call, code, needle)                                        \
    do {                                                                             \
        adem_clear_error();                                                          \
        adem_status st_ = (call);                                                    \
        ck_assert_msg(st_ == (code), "%s returned %s, expected %s (%s)", #call,      \
                      adem_status_name(st_), adem_status_name(code), adem_last_error()); \
        ck_assert_msg(adem_test_contains(adem_last_error(), needle),                 \
                      "%s: message '%s' does not name '%s'", #call, adem_last_error(), \
                      needle);                                                       \
    } while (0)

int adem_test_contains(const char *hay, const char *needle);

/* Adds a material to `w` whose self-contact is the Burger's model reduced to its Maxwell
 * springs (normal kn, shear ks: C_m = K_k = INFINITY, C_k = 0), a linear elastic bond. */
int32_t adem_test_elastic_material(adem_world *w, double kn, double ks);

#endif
