/**
 * @file base.h
 * @brief Export macro, version, status codes and error messages of libasphaltdem.
 *
 * Conventions (all headers): every function that can fail returns an ::adem_status
 * (0 = ADEM_OK, negative on failure) and leaves a message naming the bad value that
 * adem_last_error() returns on the same thread. Objects are opaque handles made from a
 * definition struct filled with defaults by its `_def_init` function. Output parameters come
 * first and are called `out`; on failure `*out` is set to NULL. `_destroy(NULL)` is a no-op.
 * Units are SI (m, kg, s, N, Pa) throughout.
 */
#ifndef ASPHALTDEM_BASE_H
#define ASPHALTDEM_BASE_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32) && defined(ADEM_BUILDING_SHARED)
#define ADEM_API __declspec(dllexport)
#elif defined(_WIN32) && defined(ADEM_USING_SHARED)
#define ADEM_API __declspec(dllimport)
#elif defined(__GNUC__) || defined(__clang__)
#define ADEM_API __attribute__((visibility("default")))
#else
#define ADEM_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ADEM_VERSION_MAJOR, _MINOR, _PATCH: generated from meson's project version. */
#include <asphaltdem/version.h>

/** Version as one integer: major * 10000 + minor * 100 + patch. */
#define ADEM_VERSION_NUMBER \
    (ADEM_VERSION_MAJOR * 10000 + ADEM_VERSION_MINOR * 100 + ADEM_VERSION_PATCH)

/**
 * The status codes: X(NAME, value, "message"). Values are never renumbered; new codes
 * are appended with the next free negative number.
 */
#define ADEM_STATUS_LIST(X)                                                              \
    X(ADEM_OK, 0, "success")                                                             \
    X(ADEM_ERR_NULL, -1, "a required pointer argument is NULL")                          \
    X(ADEM_ERR_INVALID, -2, "an argument has an invalid value")                          \
    X(ADEM_ERR_NOMEM, -3, "out of memory")                                               \
    X(ADEM_ERR_UNINIT, -4, "a definition struct was not initialised by its _def_init")  \
    X(ADEM_ERR_RANGE, -5, "an index or id is out of range")                              \
    X(ADEM_ERR_CAPACITY, -6, "a caller buffer is too small")                             \
    X(ADEM_ERR_UNSTABLE, -7, "the simulation became numerically unstable")               \
    X(ADEM_ERR_STATE, -8, "the operation is not allowed in the object's current state")  \
    X(ADEM_ERR_IO, -9, "a file could not be read or written")                            \
    X(ADEM_ERR_FORMAT, -10, "input data is malformed")                                   \
    X(ADEM_ERR_NOT_CONVERGED, -11, "an iterative method did not converge")               \
    X(ADEM_ERR_SOLVER, -12, "the ODE solver (SUNDIALS) reported a failure")              \
    X(ADEM_ERR_ILL_POSED, -13, "the data cannot determine the requested quantities")     \
    X(ADEM_ERR_VERSION, -14, "a file or struct has an unsupported version")              \
    X(ADEM_ERR_UNSUPPORTED, -15, "the feature is not available in this build")           \
    X(ADEM_ERR_CALLBACK, -16, "a user callback asked to stop or reported a failure")

/** Status returned by every fallible function: ADEM_OK (0) or a negative code. */
typedef int adem_status;

/** Named status codes (see ADEM_STATUS_LIST). */
enum adem_status_code {
#define ADEM_X_ENUM(name, value, msg) name = value,
    ADEM_STATUS_LIST(ADEM_X_ENUM)
#undef ADEM_X_ENUM
    ADEM_STATUS_LAST_ = -17
};

/** Static description of a status code ("unknown status" for codes not in the list). */
ADEM_API const char *adem_status_str(adem_status status);

/** Name of a status code, e.g. "ADEM_ERR_INVALID" ("ADEM_UNKNOWN" otherwise). */
ADEM_API const char *adem_status_name(adem_status status);

/**
 * Message of the last failure on the calling thread, naming the bad value, e.g.
 * "adem_world_add_ball: radius -0.001 m must be > 0". Empty string if none. The pointer stays
 * valid until the next failing call on this thread.
 */
ADEM_API const char *adem_last_error(void);

/** Clears the calling thread's last error message. */
ADEM_API void adem_clear_error(void);

/** Run-time version string "major.minor.patch". */
ADEM_API const char *adem_version(void);

/** Run-time version number, major * 10000 + minor * 100 + patch. */
ADEM_API int adem_version_number(void);

/**
 * Largest magnitude of a coordinate and largest length (m) that the library accepts: body
 * positions, radii, domain corners, wall points and sizes beyond it are ADEM_ERR_INVALID, so
 * that squared distances and the neighbour grid stay finite.
 */
#define ADEM_MAX_LENGTH 1e12

/** Magic stored in the `version` field of definition structs by their `_def_init`. */
#define ADEM_DEF_VERSION 0x41440001u

#ifdef __cplusplus
}
#endif

#endif /* ASPHALTDEM_BASE_H */
