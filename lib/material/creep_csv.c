#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* getline */
#endif
#include <asphaltdem/material.h>

#include "core/core.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FIELDS 64

void adem_creep_csv_def_init(adem_creep_csv_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->delimiter = 0;
    def->time_column = 0;
    def->strain_column = 1;
    def->stress_column = -1;
    def->strain_kind = ADEM_CREEP_STRAIN;
    def->height = 0.0;
    def->stress_unit = ADEM_STRESS_PA;
}

static adem_status check_csv_def(const char *fn, const adem_creep_csv_def *def)
{
    if (def->version != ADEM_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: 'def' was not initialised by adem_creep_csv_def_init (version "
                         "field 0x%x)", fn, (unsigned)def->version);
    const char d = def->delimiter;
    if (d != 0 && d != ',' && d != ';' && d != ' ' && d != '\t')
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->delimiter = '%c' (%d) must be ',', ';', ' ', '\\t' or 0",
                         fn, d > 31 ? d : '?', (int)d);
    if (def->time_column < 0 || def->time_column >= MAX_FIELDS)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->time_column = %d must be in 0..%d", fn,
                         def->time_column, MAX_FIELDS - 1);
    if (def->strain_column < 0 || def->strain_column >= MAX_FIELDS ||
        def->strain_column == def->time_column)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->strain_column = %d must be in 0..%d and differ from "
                         "time_column = %d", fn, def->strain_column, MAX_FIELDS - 1,
                         def->time_column);
    if (def->stress_column < -1 || def->stress_column >= MAX_FIELDS ||
        (def->stress_column >= 0 && (def->stress_column == def->time_column ||
                                     def->stress_column == def->strain_column)))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->stress_column = %d must be -1 or in 0..%d and differ from "
                         "the time and strain columns", fn, def->stress_column,
                         MAX_FIELDS - 1);
    if (def->strain_kind != ADEM_CREEP_STRAIN && def->strain_kind != ADEM_CREEP_DEFORMATION_MM)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->strain_kind = %d is not an "
                         "adem_creep_column", fn, (int)def->strain_kind);
    if (def->strain_kind == ADEM_CREEP_DEFORMATION_MM && !adem_pos(def->height))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->height = %g m must be finite and > 0 to convert a "
                         "deformation to strain", fn, def->height);
    if (def->stress_unit != ADEM_STRESS_PA && def->stress_unit != ADEM_STRESS_KPA &&
        def->stress_unit != ADEM_STRESS_MPA)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->stress_unit = %d is not an "
                         "adem_stress_unit", fn, (int)def->stress_unit);
    return ADEM_OK;
}

static int is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

static char *trim(char *s)
{
    while (is_blank(*s)) ++s;
    size_t n = strlen(s);
    while (n > 0 && is_blank(s[n - 1])) s[--n] = '\0';
    return s;
}

static char detect_delimiter(const char *s)
{
    if (strchr(s, ';')) return ';';
    if (strchr(s, ',')) return ',';
    return ' ';
}

/* Splits s in place; returns the number of fields (at most MAX_FIELDS, the rest uncounted). */
static int split(char *s, char delim, char *field[MAX_FIELDS])
{
    int nf = 0;
    if (delim == ' ' || delim == '\t') {
        char *p = s;
        while (*p && nf < MAX_FIELDS) {
            while (*p == ' ' || *p == '\t') ++p;
            if (!*p) break;
            field[nf++] = p;
            while (*p && *p != ' ' && *p != '\t') ++p;
            if (*p) *p++ = '\0';
        }
        return nf;
    }
    char *p = s;
    for (;;) {
        char *q = strchr(p, delim);
        if (q) *q = '\0';
        if (nf < MAX_FIELDS) field[nf++] = trim(p);
        if (!q) break;
        p = q + 1;
    }
    return nf;
}

/* strtod of a whole field; 1 if it is a finite number. */
static int parse_number(const char *s, double *v)
{
    if (!*s) return 0;
    char *end = NULL;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0' || !isfinite(x)) return 0;
    *v = x;
    return 1;
}

/* The line as it appeared (no newline), shortened for messages. */
static void quote_line(char *dst, size_t cap, const char *line)
{
    size_t n = strcspn(line, "\r\n");
    if (n + 1 > cap) {
        snprintf(dst, cap, "%.*s...", (int)(cap - 4), line);
    } else {
        memcpy(dst, line, n);
        dst[n] = '\0';
    }
}

static adem_status read_file(const char *fn, adem_creep_data *out, const char *path,
                             const adem_creep_csv_def *def)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return adem_fail(ADEM_ERR_IO, "%s: cannot open '%s': %s", fn, path, strerror(errno));
    adem_status st = ADEM_OK;
    char *line = NULL, *work = NULL;
    size_t line_cap = 0, work_cap = 0, cap_t = 0, cap_e = 0, cap_s = 0;
    size_t lineno = 0, prev_lineno = 0;
    char delim = def->delimiter, shown[160];
    int header_allowed = 1;
    const int want_stress = def->stress_column >= 0;
    const int used = want_stress ? 3 : 2;
    int need = def->time_column > def->strain_column ? def->time_column : def->strain_column;
    if (def->stress_column > need) need = def->stress_column;
    ++need;
    const double stress_scale = def->stress_unit == ADEM_STRESS_MPA   ? 1e6
                                : def->stress_unit == ADEM_STRESS_KPA ? 1e3
                                                                      : 1.0;
    ssize_t len;
    while ((len = getline(&line, &line_cap, f)) != -1) {
        ++lineno;
        /* a UTF-8 byte order mark (spreadsheets write one) is not data */
        if (lineno == 1 && len >= 3 && memcmp(line, "\xEF\xBB\xBF", 3) == 0) {
            memmove(line, line + 3, (size_t)len - 2);
            len -= 3;
        }
        /* a NUL byte would cut the line short unseen */
        size_t nul = strlen(line);
        if (nul < (size_t)len) {
            st = adem_fail(ADEM_ERR_FORMAT, "%s: %s:%zu: a NUL byte at column %zu", fn, path,
                           lineno, nul + 1);
            goto done;
        }
        if ((size_t)len + 1 > work_cap) {
            char *w = realloc(work, (size_t)len + 1);
            if (!w) {
                st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory reading '%s'", fn, path);
                goto done;
            }
            work = w, work_cap = (size_t)len + 1;
        }
        memcpy(work, line, (size_t)len + 1);
        char *hash = strchr(work, '#');
        if (hash) *hash = '\0';
        char *s = trim(work);
        if (!*s) continue;
        quote_line(shown, sizeof shown, line);

        char *field[MAX_FIELDS];
        if (header_allowed) {
            header_allowed = 0;
            char tmp[sizeof shown];
            snprintf(tmp, sizeof tmp, "%s", s);
            int nf = split(tmp, delim ? delim : detect_delimiter(s), field);
            int numeric = 0;
            double v;
            for (int k = 0; k < nf; ++k) numeric += parse_number(field[k], &v);
            if (numeric == 0) continue; /* the header line */
        }
        if (!delim) delim = detect_delimiter(s);
        const int nf = split(s, delim, field);
        if (nf < need) {
            st = adem_fail(ADEM_ERR_FORMAT,
                           "%s: %s:%zu: expected %d numeric columns, got '%s' (%d column%s "
                           "found, column %d needed)", fn, path, lineno, used, shown, nf,
                           nf == 1 ? "" : "s", need - 1);
            goto done;
        }
        const int col[3] = {def->time_column, def->strain_column, def->stress_column};
        double v[3] = {0, 0, 0};
        for (int c = 0; c < used; ++c)
            if (!parse_number(field[col[c]], &v[c])) {
                st = adem_fail(ADEM_ERR_FORMAT,
                               "%s: %s:%zu: expected %d numeric columns, got '%s' (column %d "
                               "'%s' is not a finite number)", fn, path, lineno, used, shown,
                               col[c], field[col[c]]);
                goto done;
            }
        if (out->n > 0 && !(v[0] > out->t[out->n - 1])) {
            st = adem_fail(ADEM_ERR_FORMAT,
                           "%s: %s:%zu: time %g s is not greater than %g s on line %zu "
                           "(times must increase), got '%s'", fn, path, lineno, v[0],
                           out->t[out->n - 1], prev_lineno, shown);
            goto done;
        }
        if (adem_grow((void **)&out->t, &cap_t, out->n + 1, sizeof *out->t) ||
            adem_grow((void **)&out->strain, &cap_e, out->n + 1, sizeof *out->strain) ||
            (want_stress &&
             adem_grow((void **)&out->stress, &cap_s, out->n + 1, sizeof *out->stress))) {
            st = adem_fail_in(ADEM_ERR_NOMEM, fn);
            goto done;
        }
        const double strain = def->strain_kind == ADEM_CREEP_DEFORMATION_MM
                                  ? v[1] * 1e-3 / def->height
                                  : v[1];
        const double stress = v[2] * stress_scale;
        if (!isfinite(strain) || !isfinite(stress)) {
            st = adem_fail(ADEM_ERR_FORMAT,
                           "%s: %s:%zu: the %s %g overflows in SI units (%g), got '%s'", fn,
                           path, lineno, isfinite(strain) ? "stress" : "deformation",
                           isfinite(strain) ? v[2] : v[1], isfinite(strain) ? stress : strain,
                           shown);
            goto done;
        }
        out->t[out->n] = v[0];
        out->strain[out->n] = strain;
        if (want_stress) out->stress[out->n] = stress;
        out->n++;
        prev_lineno = lineno;
    }
    if (ferror(f)) {
        st = adem_fail(ADEM_ERR_IO, "%s: error reading '%s' after line %zu", fn, path, lineno);
        goto done;
    }
    if (out->n == 0)
        st = adem_fail(ADEM_ERR_FORMAT, "%s: %s: no data lines in %zu lines", fn, path,
                       lineno);
done:
    free(line);
    free(work);
    fclose(f);
    if (st != ADEM_OK) adem_creep_data_free(out);
    return st;
}

adem_status adem_creep_data_read(adem_creep_data *out, const char *path,
                                 const adem_creep_csv_def *def)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(path);
    adem_creep_csv_def dflt;
    if (!def) {
        adem_creep_csv_def_init(&dflt);
        def = &dflt;
    }
    adem_status st = check_csv_def(__func__, def);
    if (st != ADEM_OK) return st;
    return read_file(__func__, out, path, def);
}

adem_status adem_creep_data_read_into(size_t *out_n, double *t, double *strain, double *stress,
                                      size_t capacity, const char *path,
                                      const adem_creep_csv_def *def)
{
    ADEM_CHECK_NULL(out_n);
    *out_n = 0;
    ADEM_CHECK_NULL(t);
    ADEM_CHECK_NULL(strain);
    ADEM_CHECK_NULL(path);
    adem_creep_csv_def dflt;
    if (!def) {
        adem_creep_csv_def_init(&dflt);
        def = &dflt;
    }
    adem_status st = check_csv_def(__func__, def);
    if (st != ADEM_OK) return st;
    if (def->stress_column >= 0 && !stress)
        return adem_fail(ADEM_ERR_NULL,
                         "%s: argument 'stress' is NULL but def->stress_column = %d", __func__,
                         def->stress_column);
    adem_creep_data d = {0};
    if ((st = read_file(__func__, &d, path, def)) != ADEM_OK) return st;
    *out_n = d.n;
    if (d.n > capacity) {
        st = adem_fail(ADEM_ERR_CAPACITY, "%s: capacity = %zu is less than the %zu records of "
                       "'%s'", __func__, capacity, d.n, path);
    } else {
        memcpy(t, d.t, d.n * sizeof *t);
        memcpy(strain, d.strain, d.n * sizeof *strain);
        if (d.stress) memcpy(stress, d.stress, d.n * sizeof *stress);
    }
    adem_creep_data_free(&d);
    return st;
}

void adem_creep_data_free(adem_creep_data *data)
{
    if (!data) return;
    free(data->t);
    free(data->strain);
    free(data->stress);
    memset(data, 0, sizeof *data);
}

/* ---- the load of a creep test, from rest at t = 0 --------------------------------------- */

static adem_status check_loaded(const char *fn, const adem_creep_data *d)
{
    if (!d) return adem_fail(ADEM_ERR_NULL, "%s: argument 'data' is NULL", fn);
    if (d->n == 0 || !d->t || !d->strain)
        return adem_fail(ADEM_ERR_INVALID, "%s: data holds no records (n = %zu)", fn, d->n);
    if (!d->stress)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: data has no stress column (set adem_creep_csv_def.stress_column "
                         "when reading it)", fn);
    if (!(d->t[0] >= 0.0))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: data.t[0] = %g s: the load starts from rest at t = 0, so no "
                         "record may come before it", fn, d->t[0]);
    return ADEM_OK;
}

adem_status adem_creep_data_history_create(adem_stress_history **out, const adem_creep_data *data)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    adem_status st = check_loaded(__func__, data);
    if (st) return st;
    /* a knot (0, 0) before the records: from rest at t = 0, linear to the first record (a
     * jump at t = 0 if the first record is at t = 0 with a stress) */
    const size_t n = data->n;
    int lead = data->t[0] > 0.0 || data->stress[0] != 0.0;
    double *t = malloc((n + 1) * sizeof *t), *s = malloc((n + 1) * sizeof *s);
    if (!t || !s) {
        free(t), free(s);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %zu knots", __func__, n + 1);
    }
    t[0] = 0.0, s[0] = 0.0;
    memcpy(t + lead, data->t, n * sizeof *t);
    memcpy(s + lead, data->stress, n * sizeof *s);
    st = adem_stress_history_create(out, t, s, n + (size_t)lead);
    free(t), free(s);
    return st;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

adem_status adem_creep_data_ramp_get(double *out_ramp_time, double *out_stress,
                                     const adem_creep_data *data)
{
    ADEM_CHECK_NULL(out_ramp_time);
    ADEM_CHECK_NULL(out_stress);
    *out_ramp_time = *out_stress = 0.0;
    adem_status st = check_loaded(__func__, data);
    if (st) return st;
    const size_t n = data->n;
    const double *t = data->t, *s = data->stress;
    /* the hold: the median stress of the records in the later half of the test */
    const double t_half = 0.5 * t[n - 1];
    size_t nh = 0;
    double *hold = malloc(n * sizeof *hold);
    if (!hold) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    for (size_t i = 0; i < n; ++i)
        if (t[i] >= t_half) hold[nh++] = s[i];
    qsort(hold, nh, sizeof *hold, cmp_double);
    const double s0 = nh % 2 ? hold[nh / 2] : 0.5 * (hold[nh / 2 - 1] + hold[nh / 2]);
    free(hold);
    if (!(s0 != 0.0))
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: the hold stress (median over t >= %g s) is 0: no creep load in "
                         "the data", __func__, t_half);
    /* the ramp: a line from rest at t = 0 through the records between 0 and 98 % of the
     * hold (least squares through the origin: exact for an exact linear ramp, averaging
     * for a noisy one; the records near the corner of the ramp are left out) */
    double stt = 0.0, sts = 0.0;
    size_t nr = 0, first_hold = n;
    for (size_t i = 0; i < n; ++i) {
        double r = s[i] / s0; /* (the sign of the load does not matter) */
        if (r >= 0.98) {
            if (first_hold == n) first_hold = i;
            break;
        }
        if (t[i] > 0.0 && r > 0.0) stt += t[i] * t[i], sts += t[i] * r, ++nr;
    }
    if (first_hold == n)
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: no record reaches 98 %% of the hold stress %g Pa", __func__, s0);
    /* no record on the ramp: the records ramp linearly from rest to the first at the hold
     * (adem_creep_data_history_create's history), which is then where the ramp ends */
    *out_ramp_time = nr ? stt / sts : t[first_hold];
    *out_stress = s0;
    return ADEM_OK;
}
