/**
 * @file material.h
 * @brief Macro Burger's model of the asphalt mastic: creep response, stress histories,
 *        calibration on creep data, laboratory CSV reader and the macro -> micro conversion.
 *
 * The Burger's model is a Maxwell element (spring E1, dashpot eta1) in series with a Kelvin
 * element (spring E2 parallel to dashpot eta2). Under a stress history sigma(t) the strain is
 *
 *     eps(t) = sigma(t)/E1 + eps_m(t) + eps_k(t),
 *     d eps_m/dt = sigma/eta1,   d eps_k/dt = (sigma - E2 eps_k)/eta2,
 *
 * with eps_m = eps_k = 0 at the start of the history. Under a constant stress sigma0 applied at
 * t = 0 the creep compliance is eps/sigma0 = 1/E1 + t/eta1 + (1/E2)(1 - exp(-E2 t/eta2)).
 * The sign convention is the caller's: a positive stress gives a positive strain.
 *
 * The macro -> micro conversion follows Liu, Dai & You (2009) for balls in contact; see
 * adem_burgers_micro_from_macro().
 */
#ifndef ASPHALTDEM_MATERIAL_H
#define ASPHALTDEM_MATERIAL_H

#include <asphaltdem/base.h>

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* Burger's parameters and the analytic creep curve                                         */
/* ---------------------------------------------------------------------------------------- */

/** Macro parameters of the Burger's model. All four must be finite and > 0. */
typedef struct adem_burgers_params {
    double E1;   /**< Maxwell spring modulus, Pa (no default; e.g. 50e6 for SBS mastic at 60 C) */
    double eta1; /**< Maxwell dashpot viscosity, Pa s (no default; e.g. 5e9) */
    double E2;   /**< Kelvin spring modulus, Pa (no default; e.g. 12e6) */
    double eta2; /**< Kelvin dashpot viscosity, Pa s (no default; e.g. 180e6) */
} adem_burgers_params;

/**
 * Analytic creep strain under a constant stress sigma0 applied as a step at t = 0:
 * out_strain[i] = sigma0 [1/E1 + t_i/eta1 + (1/E2)(1 - exp(-E2 t_i/eta2))].
 *
 * @param out_strain  caller buffer of n strains (dimensionless)
 * @param params      Burger's parameters (all finite and > 0)
 * @param sigma0      applied stress, Pa (finite, any sign)
 * @param t           n times since the load step, s (finite and >= 0, any order)
 * @param n           number of times (> 0)
 * @return ADEM_OK, ADEM_ERR_NULL or ADEM_ERR_INVALID (the message names the bad value; also a
 *         strain that overflows)
 */
ADEM_API adem_status adem_burgers_creep_analytic(double *out_strain,
                                                 const adem_burgers_params *params,
                                                 double sigma0, const double *t, size_t n);

/* ---------------------------------------------------------------------------------------- */
/* Stress histories                                                                          */
/* ---------------------------------------------------------------------------------------- */

/**
 * A piecewise linear stress history (opaque handle): knots (t_k, sigma_k) with t_k
 * non-decreasing. The stress is linear between knots and constant (sigma of the last knot)
 * after the last one. Two knots at the same time make a jump; the history is right-continuous
 * there (the stress at the jump time is the later knot's). The material is at rest (no
 * viscous or delayed strain) at the first knot's time, which is where every response starts.
 */
typedef struct adem_stress_history adem_stress_history;

/**
 * History from caller knots (copied).
 *
 * @param out    receives the new history; NULL on failure. Free with
 *               adem_stress_history_destroy().
 * @param t      n knot times, s (finite, non-decreasing, at most two equal in a row)
 * @param sigma  n knot stresses, Pa (finite)
 * @param n      number of knots (> 0)
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_INVALID or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_stress_history_create(adem_stress_history **out, const double *t,
                                                const double *sigma, size_t n);

/**
 * Creep loading: linear ramp from 0 at t = 0 to sigma0 at t = t_ramp, then held forever.
 * t_ramp = 0 gives a step (a jump at t = 0).
 *
 * @param out     receives the new history; NULL on failure
 * @param sigma0  hold stress, Pa (finite, != 0)
 * @param t_ramp  loading time, s (finite, >= 0)
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_INVALID or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_stress_history_ramp_hold(adem_stress_history **out, double sigma0,
                                                   double t_ramp);

/**
 * Creep-recovery loading: ramp from 0 to sigma0 over [0, t_ramp], hold until t_unload,
 * unload linearly to 0 over [t_unload, t_unload + t_ramp] (same ramp time), then 0 forever.
 * t_ramp = 0 gives step loading and step unloading.
 *
 * @param out       receives the new history; NULL on failure
 * @param sigma0    hold stress, Pa (finite, != 0)
 * @param t_ramp    loading and unloading time, s (finite, >= 0)
 * @param t_unload  start of unloading, s (finite, >= t_ramp)
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_INVALID or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_stress_history_creep_recovery(adem_stress_history **out,
                                                        double sigma0, double t_ramp,
                                                        double t_unload);

/** Pulse shape of a cyclic history. */
typedef enum adem_pulse_shape {
    /** sigma_rest + (sigma_peak - sigma_rest) sin^2(pi t / t_pulse), sampled at n_segments + 1
     *  points per pulse and joined linearly. */
    ADEM_PULSE_HAVERSINE = 0,
    /** Block pulse at sigma_peak for t_pulse, with linear edges of t_edge (0 = jumps). */
    ADEM_PULSE_SQUARE = 1
} adem_pulse_shape;

/** Definition of a cyclic (repeated-load) history; fill with adem_cyclic_load_def_init(). */
typedef struct adem_cyclic_load_def {
    uint32_t version;       /**< set by adem_cyclic_load_def_init() to ADEM_DEF_VERSION */
    adem_pulse_shape shape; /**< pulse shape (default ADEM_PULSE_HAVERSINE) */
    double sigma_peak;      /**< peak stress, Pa (default 1e5; finite) */
    double sigma_rest;      /**< stress between pulses, Pa (default 0; finite) */
    double t_pulse;         /**< pulse duration, s (default 0.1; > 0) */
    double t_rest;          /**< rest between pulses, s (default 0.9; >= 0) */
    size_t n_cycles;        /**< number of pulses, starting at t = 0 (default 1; 1 .. 1e8,
                                 and at most 1e8 knots in all: n_cycles x (n_segments + 1)
                                 for haversine pulses, 4 n_cycles for square ones) */
    size_t n_segments;      /**< linear pieces per haversine pulse (default 16; 2 .. 1e5) */
    double t_edge;          /**< square pulse rise and fall time, s (default 0 = jumps;
                                 0 <= t_edge <= t_pulse / 2) */
} adem_cyclic_load_def;

/** Fills def with the defaults above and version = ADEM_DEF_VERSION. NULL is a no-op. */
ADEM_API void adem_cyclic_load_def_init(adem_cyclic_load_def *def);

/**
 * Cyclic history: n_cycles pulses of period t_pulse + t_rest, the first starting at t = 0,
 * ending with the rest after the last pulse, then sigma_rest forever.
 *
 * @param out  receives the new history; NULL on failure
 * @param def  definition (initialised by adem_cyclic_load_def_init())
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_UNINIT, ADEM_ERR_INVALID or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_stress_history_cyclic(adem_stress_history **out,
                                                const adem_cyclic_load_def *def);

/** Frees a history. NULL is a no-op. */
ADEM_API void adem_stress_history_destroy(adem_stress_history *history);

/** Number of knots of a history (0 for NULL, with the last error naming the argument). */
ADEM_API size_t adem_stress_history_count(const adem_stress_history *history);

/**
 * Copies the knots into caller buffers.
 *
 * @param out_t      buffer for the knot times, s (capacity entries)
 * @param out_sigma  buffer for the knot stresses, Pa (capacity entries; may be NULL)
 * @param capacity   size of the buffers; ADEM_ERR_CAPACITY (nothing written) if smaller than
 *                   adem_stress_history_count()
 * @param history    the history
 * @return ADEM_OK, ADEM_ERR_NULL or ADEM_ERR_CAPACITY
 */
ADEM_API adem_status adem_stress_history_knots(double *out_t, double *out_sigma,
                                               size_t capacity,
                                               const adem_stress_history *history);

/**
 * Stress at time t (right-continuous at jumps; sigma of the first knot before it, of the
 * last knot after it).
 *
 * @param out_sigma  receives the stress, Pa
 * @param history    the history
 * @param t          time, s (finite)
 * @return ADEM_OK, ADEM_ERR_NULL or ADEM_ERR_INVALID
 */
ADEM_API adem_status adem_stress_history_eval(double *out_sigma,
                                              const adem_stress_history *history, double t);

/* ---------------------------------------------------------------------------------------- */
/* Response to a stress history (SUNDIALS CVODES)                                           */
/* ---------------------------------------------------------------------------------------- */

/** Settings of the CVODES integration; fill with adem_burgers_solver_def_init(). */
typedef struct adem_burgers_solver_def {
    uint32_t version; /**< set by adem_burgers_solver_def_init() to ADEM_DEF_VERSION */
    double rtol;      /**< relative tolerance of the two internal strains (default 1e-10;
                           1e-14 <= rtol <= 1e-2) */
    double atol;      /**< absolute tolerance of the internal strains, dimensionless (default 0
                           = automatic: 1e-3 rtol max|sigma| / max(E1, E2), i.e. a thousandth
                           of the tolerance on the smallest natural strain of the history;
                           finite and >= 0) */
    long max_steps;   /**< most internal steps between two knots or outputs (default 100000;
                           > 0) */
} adem_burgers_solver_def;

/** Fills def with the defaults above and version = ADEM_DEF_VERSION. NULL is a no-op. */
ADEM_API void adem_burgers_solver_def_init(adem_burgers_solver_def *def);

/**
 * Strain response to a stress history, integrated with CVODES (BDF, dense Newton). The
 * integration is restarted at every knot so that the kinks of the history are resolved.
 * Optionally also the sensitivities with respect to the logarithms of the parameters
 * (CVODES forward sensitivities): out_sens[4 i + j] = p_j d eps_i / d p_j with
 * p = (E1, eta1, E2, eta2).
 *
 * @param out_strain  caller buffer of n strains (dimensionless)
 * @param out_sens    caller buffer of 4 n sensitivities (dimensionless), or NULL
 * @param params      Burger's parameters (all finite and > 0)
 * @param history     stress history
 * @param t           n output times, s (finite, non-decreasing, >= the first knot's time)
 * @param n           number of output times (> 0)
 * @param def         solver settings, or NULL for the defaults
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_UNINIT, ADEM_ERR_INVALID, ADEM_ERR_NOMEM or
 *         ADEM_ERR_SOLVER (CVODES failed; its message is in adem_last_error())
 */
ADEM_API adem_status adem_burgers_response(double *out_strain, double *out_sens,
                                           const adem_burgers_params *params,
                                           const adem_stress_history *history,
                                           const double *t, size_t n,
                                           const adem_burgers_solver_def *def);

/* ---------------------------------------------------------------------------------------- */
/* Calibration (Levenberg-Marquardt on creep data)                                          */
/* ---------------------------------------------------------------------------------------- */

/** How the residuals of a fit are weighted. */
typedef enum adem_fit_weighting {
    /** Residual = (model - data) / max(|data|, relative_floor max|data|): right for
     *  multiplicative (percent) noise and for data spanning decades of strain. */
    ADEM_FIT_RELATIVE = 0,
    /** Residual = model - data: right for noise of constant size (e.g. LVDT resolution). */
    ADEM_FIT_ABSOLUTE = 1
} adem_fit_weighting;

/** Settings of adem_burgers_fit(); fill with adem_burgers_fit_def_init(). */
typedef struct adem_burgers_fit_def {
    uint32_t version;              /**< set by adem_burgers_fit_def_init() */
    adem_burgers_params initial;   /**< starting point (default all 0 = estimated from the
                                        data: instantaneous strain -> E1, late slope -> eta1,
                                        remaining delayed strain -> E2, its time constant ->
                                        eta2; the estimate needs >= 3 points during a
                                        constant-stress hold). Either all 0 or all > 0. */
    adem_fit_weighting weighting;  /**< residual weighting (default ADEM_FIT_RELATIVE) */
    double relative_floor;         /**< floor of the relative weights as a fraction of
                                        max|data| (default 1e-3; 0 < f <= 1) */
    int max_iter;                  /**< most Jacobian evaluations (default 100; > 0) */
    double xtol;                   /**< converged when every log-parameter step is below
                                        xtol, i.e. relative parameter change (default 1e-9;
                                        > 0) */
    double ftol;                   /**< converged when an accepted step lowers the sum of
                                        squares by less than ftol relative (default 1e-12;
                                        > 0) */
    double gtol;                   /**< converged when the cosine between the residual and
                                        every Jacobian column is below gtol (default 1e-10;
                                        > 0) */
    double max_condition;          /**< largest condition number of the scaled (correlation)
                                        matrix J^T J at the solution before the fit is called
                                        ill-posed (default 1e10; > 1) */
    adem_burgers_solver_def solver; /**< CVODES settings (defaults of
                                         adem_burgers_solver_def_init()) */
} adem_burgers_fit_def;

/** Fills def with the defaults above and version = ADEM_DEF_VERSION. NULL is a no-op. */
ADEM_API void adem_burgers_fit_def_init(adem_burgers_fit_def *def);

/** Result of adem_burgers_fit() (output only: no defaults). */
typedef struct adem_burgers_fit_result {
    adem_burgers_params params;    /**< fitted parameters, Pa and Pa s */
    adem_burgers_params std_error; /**< standard errors, Pa and Pa s: p_j sqrt(C_jj) with C
                                        the covariance of the log-parameters (delta method) */
    double log_cov[4][4];          /**< C = s^2 (J^T J)^-1 of (ln E1, ln eta1, ln E2, ln eta2),
                                        s^2 = weighted sum of squares / (n - 4), J the weighted
                                        Jacobian in log space */
    adem_burgers_params initial;   /**< starting point used (given or estimated) */
    double rms;                    /**< RMS of model - data, strain (unweighted) */
    double rms_weighted;           /**< RMS of the weighted residual (relative for
                                        ADEM_FIT_RELATIVE) */
    double r2;                     /**< coefficient of determination 1 - SSR/SST of the
                                        unweighted strains */
    double condition;              /**< condition number of the scaled J^T J at the end */
    int iterations;                /**< Jacobian evaluations used */
    int converged;                 /**< 1 if a convergence test was met, else 0 */
    size_t n;                      /**< number of data points */
} adem_burgers_fit_result;

/**
 * Fits (E1, eta1, E2, eta2) to measured strains under a known stress history by
 * Levenberg-Marquardt in the logarithms of the parameters (which keeps them positive), with
 * the Jacobian from CVODES forward sensitivities.
 *
 * @param out      receives the result. When the fit ran (iterations > 0) it holds the last
 *                 iterate also on ADEM_ERR_NOT_CONVERGED and ADEM_ERR_ILL_POSED, so that the
 *                 condition number and the standard errors can be inspected; otherwise zeros
 * @param history  the stress history of the test (e.g. adem_stress_history_ramp_hold())
 * @param t        n measurement times, s (finite, non-decreasing, >= the first knot's time)
 * @param strain   n measured strains (finite)
 * @param n        number of points (>= 5, and > 4 for the standard errors)
 * @param def      settings (initialised by adem_burgers_fit_def_init()), or NULL for the
 *                 defaults
 * @return ADEM_OK; ADEM_ERR_NULL, ADEM_ERR_UNINIT, ADEM_ERR_INVALID for bad arguments;
 *         ADEM_ERR_ILL_POSED when the data cannot determine the four parameters (fewer than
 *         5 points, all times equal, constant strain, zero stress, a parameter without
 *         influence, or a condition number above def->max_condition);
 *         ADEM_ERR_NOT_CONVERGED when max_iter is reached; ADEM_ERR_SOLVER if CVODES fails
 *         at the starting point.
 */
ADEM_API adem_status adem_burgers_fit(adem_burgers_fit_result *out,
                                      const adem_stress_history *history, const double *t,
                                      const double *strain, size_t n,
                                      const adem_burgers_fit_def *def);

/* ---------------------------------------------------------------------------------------- */
/* Laboratory creep data (CSV)                                                              */
/* ---------------------------------------------------------------------------------------- */

/** What the second measured column holds. */
typedef enum adem_creep_column {
    ADEM_CREEP_STRAIN = 0,         /**< strain, dimensionless */
    ADEM_CREEP_DEFORMATION_MM = 1  /**< deformation in mm; strain = deformation / height */
} adem_creep_column;

/** Unit of the optional stress column. */
typedef enum adem_stress_unit {
    ADEM_STRESS_PA = 0,  /**< Pa */
    ADEM_STRESS_KPA = 1, /**< kPa */
    ADEM_STRESS_MPA = 2  /**< MPa */
} adem_stress_unit;

/**
 * Settings of the creep CSV reader; fill with adem_creep_csv_def_init().
 *
 * File format: one record per line. Lines whose first non-blank character is '#' and blank
 * lines are comments; text after a '#' on a data line is a comment too. The first
 * non-comment line may be a header: it is one only if none of its fields is a number. Every
 * other line must have numbers (strtod syntax, finite) in the used columns; time strictly
 * increasing; the strain and stress must stay finite when converted to SI units (a stress in
 * MPa of 1e305 does not). A UTF-8 byte order mark at the start of the file is skipped; a NUL
 * byte anywhere is an error. Anything else is ADEM_ERR_FORMAT with the file name and line
 * number.
 */
typedef struct adem_creep_csv_def {
    uint32_t version;           /**< set by adem_creep_csv_def_init() */
    char delimiter;             /**< ',', ';', ' ' (any run of blanks and tabs) or 0 =
                                     detect from the first data line: ';' if present, else
                                     ',' if present, else blanks (default 0) */
    int time_column;            /**< 0-based column of the time in s (default 0) */
    int strain_column;          /**< 0-based column of the strain or deformation
                                     (default 1) */
    int stress_column;          /**< 0-based column of the stress, or -1 for none
                                     (default -1) */
    adem_creep_column strain_kind; /**< meaning of strain_column (default ADEM_CREEP_STRAIN) */
    double height;              /**< specimen height, m, used for ADEM_CREEP_DEFORMATION_MM
                                     (default 0 = unset; then finite and > 0) */
    adem_stress_unit stress_unit; /**< unit of the stress column (default ADEM_STRESS_PA) */
} adem_creep_csv_def;

/** Fills def with the defaults above and version = ADEM_DEF_VERSION. NULL is a no-op. */
ADEM_API void adem_creep_csv_def_init(adem_creep_csv_def *def);

/**
 * Creep data read from a file (output only: no defaults); the arrays belong to the caller
 * (adem_creep_data_free()). To fit with the measured stress instead of a nominal history,
 * make the history from the records: adem_stress_history_create(&h, d.t, d.stress, d.n).
 */
typedef struct adem_creep_data {
    size_t n;       /**< number of records */
    double *t;      /**< n times, s, strictly increasing */
    double *strain; /**< n strains, dimensionless */
    double *stress; /**< n stresses, Pa, or NULL when the def names no stress column */
} adem_creep_data;

/**
 * Reads a creep CSV file.
 *
 * @param out   receives the data (zeroed on failure, nothing to free then)
 * @param path  file name (also used in messages: "path:line: ...")
 * @param def   reader settings, or NULL for the defaults (time, strain; detected delimiter)
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_UNINIT, ADEM_ERR_INVALID (bad def), ADEM_ERR_IO
 *         (cannot open or read), ADEM_ERR_FORMAT (bad line: its number and content are in
 *         the message; also a file with no data) or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_creep_data_read(adem_creep_data *out, const char *path,
                                          const adem_creep_csv_def *def);

/**
 * Reads a creep CSV file into caller buffers.
 *
 * @param out_n      receives the number of records (also on ADEM_ERR_CAPACITY, then the
 *                   capacity needed)
 * @param t          buffer of capacity times, s
 * @param strain     buffer of capacity strains
 * @param stress     buffer of capacity stresses, Pa, or NULL (required when the def names a
 *                   stress column)
 * @param capacity   size of each buffer; nothing is written to them when too small
 * @param path       file name
 * @param def        reader settings, or NULL for the defaults
 * @return as adem_creep_data_read(), plus ADEM_ERR_CAPACITY
 */
ADEM_API adem_status adem_creep_data_read_into(size_t *out_n, double *t, double *strain,
                                               double *stress, size_t capacity,
                                               const char *path,
                                               const adem_creep_csv_def *def);

/** Frees the arrays of data and zeroes it. NULL is a no-op. */
ADEM_API void adem_creep_data_free(adem_creep_data *data);

/**
 * The stress history of creep data (it needs the stress column) from rest at t = 0: a knot
 * (0, 0) and then the records, joined linearly (so a first record at t > 0 is reached by a
 * linear rise from 0, one at t = 0 with a stress by a jump). The response then starts from
 * rest at t = 0, as the test did, not at the first record. Where the test is a ramp and
 * hold, adem_creep_data_ramp_get() and adem_stress_history_ramp_hold() give the load
 * without the records' corner error (the ramp's end lies between two records).
 *
 * @param out   receives the new history; NULL on failure
 * @param data  creep data with stresses
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_INVALID (no records, no stress column, a record
 *         before t = 0, or what adem_stress_history_create() refuses) or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_creep_data_history_create(adem_stress_history **out,
                                                    const adem_creep_data *data);

/**
 * The ramp and hold of creep data (it needs the stress column), for a test loaded from rest
 * at t = 0 by a linear ramp to a hold stress: the hold stress is the median stress of the
 * records at t >= t_last / 2; the ramp is the line from (0, 0) fitted by least squares to
 * the records whose stress is above 0 and below 98 % of the hold (the records near the
 * corner are left out), and ends where it reaches the hold. For an exact linear ramp that is
 * its end to the rounding of the records, wherever the records fall; with no record on the
 * ramp, the time of the first record at the hold (where a linear rise from rest through the
 * records ends).
 *
 * @param out_ramp_time  receives the ramp time, s
 * @param out_stress     receives the hold stress, Pa (signed as the data)
 * @param data           creep data with stresses
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_INVALID (as adem_creep_data_history_create()),
 *         ADEM_ERR_ILL_POSED (a zero hold stress, or no record at 98 % of it) or ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_creep_data_ramp_get(double *out_ramp_time, double *out_stress,
                                              const adem_creep_data *data);

/* ---------------------------------------------------------------------------------------- */
/* Macro -> micro conversion (Liu, Dai & You 2009)                                          */
/* ---------------------------------------------------------------------------------------- */

/** Burger's contact parameters (normal n and shear s; Maxwell m and Kelvin k); output of the
 *  conversions below, no defaults. */
typedef struct adem_burgers_micro {
    double K_mn; /**< Maxwell normal spring, N/m */
    double C_mn; /**< Maxwell normal dashpot, N s/m */
    double K_kn; /**< Kelvin normal spring, N/m */
    double C_kn; /**< Kelvin normal dashpot, N s/m */
    double K_ms; /**< Maxwell shear spring, N/m */
    double C_ms; /**< Maxwell shear dashpot, N s/m */
    double K_ks; /**< Kelvin shear spring, N/m */
    double C_ks; /**< Kelvin shear dashpot, N s/m */
} adem_burgers_micro;

/**
 * Micro parameters of a mastic-mastic contact between two balls of diameter L:
 * K_mn = E1 L, C_mn = eta1 L, K_kn = E2 L, C_kn = eta2 L, and each shear value = the normal
 * value / (2 (1 + nu)). This is an approximation; a virtual creep test of the DEM specimen
 * measures how far its creep curve is from the macro curve.
 *
 * @param out     receives the micro parameters (zeroed on failure)
 * @param macro   Burger's macro parameters (all finite and > 0)
 * @param L       ball diameter 2R, m (finite and > 0)
 * @param nu      Poisson's ratio of the mastic (finite, -1 < nu < 0.5)
 * @return ADEM_OK, ADEM_ERR_NULL or ADEM_ERR_INVALID
 */
ADEM_API adem_status adem_burgers_micro_from_macro(adem_burgers_micro *out,
                                                   const adem_burgers_params *macro, double L,
                                                   double nu);

/**
 * Micro parameters of a mastic-aggregate contact: only the Maxwell springs are combined in
 * series with the aggregate's contact stiffness, K_mn' = 1/(1/K_mn + 1/k_n_agg) and
 * K_ms' = 1/(1/K_ms + 1/k_s_agg); the dashpots and the Kelvin springs are those of the
 * mastic. An infinite aggregate stiffness (rigid aggregate) leaves the springs unchanged.
 *
 * @param out       receives the micro parameters (zeroed on failure)
 * @param mastic    mastic-mastic parameters (all finite and > 0)
 * @param k_n_agg   aggregate normal contact stiffness, N/m (> 0, may be +INFINITY)
 * @param k_s_agg   aggregate shear contact stiffness, N/m (> 0, may be +INFINITY)
 * @return ADEM_OK, ADEM_ERR_NULL or ADEM_ERR_INVALID
 */
ADEM_API adem_status adem_burgers_micro_mastic_aggregate(adem_burgers_micro *out,
                                                         const adem_burgers_micro *mastic,
                                                         double k_n_agg, double k_s_agg);

#ifdef __cplusplus
}
#endif

#endif /* ASPHALTDEM_MATERIAL_H */
