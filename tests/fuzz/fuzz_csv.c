/* libFuzzer target: the creep CSV reader (adem_creep_data_read, _read_into). The first two
 * bytes of an input choose the reader's settings (delimiter, columns, deformation or strain,
 * stress unit), the rest is the file. An accepted file must give what the reader documents:
 * n >= 1 records, finite values, strictly increasing times, the same records through
 * adem_creep_data_read_into, and ADEM_ERR_CAPACITY for a buffer one record short. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 2) return 0;
    static const char delim[5] = {0, ',', ';', ' ', '\t'};
    static const int perm[6][3] = {{0, 1, 2}, {1, 0, 2}, {0, 2, 1}, {2, 0, 1}, {1, 2, 0}, {2, 1, 0}};
    adem_creep_csv_def def;
    adem_creep_csv_def_init(&def);
    def.delimiter = delim[data[0] % 5];
    def.strain_kind = (data[0] >> 3) & 1 ? ADEM_CREEP_DEFORMATION_MM : ADEM_CREEP_STRAIN;
    def.height = 0.15;
    def.stress_unit = (adem_stress_unit)((data[0] >> 5) % 3);
    const int *c = perm[data[1] % 6];
    def.time_column = c[0], def.strain_column = c[1];
    def.stress_column = (data[1] >> 4) & 1 ? c[2] : -1;
    const char *path = fz_path("in.csv");
    fz_write_file(path, data + 2, size - 2);

    adem_creep_data d;
    adem_status st = adem_creep_data_read(&d, path, &def);
    if (st) {
        FZ_ASSERT(d.n == 0 && !d.t && !d.strain && !d.stress, "data left on failure %d", st);
        FZ_ASSERT(adem_last_error()[0] != '\0', "no message for %s", adem_status_name(st));
        return 0;
    }
    FZ_ASSERT(d.n >= 1 && d.t && d.strain, "n = %zu", d.n);
    FZ_ASSERT((def.stress_column >= 0) == (d.stress != NULL), "stress column");
    for (size_t i = 0; i < d.n; ++i) {
        FZ_ASSERT(isfinite(d.t[i]) && isfinite(d.strain[i]), "record %zu not finite", i);
        FZ_ASSERT(!d.stress || isfinite(d.stress[i]), "stress %zu = %g", i, d.stress[i]);
        FZ_ASSERT(i == 0 || d.t[i] > d.t[i - 1], "times %zu not increasing", i);
    }
    double *t = malloc(d.n * sizeof *t), *e = malloc(d.n * sizeof *e);
    double *s = malloc(d.n * sizeof *s);
    size_t n = 0;
    st = adem_creep_data_read_into(&n, t, e, s, d.n, path, &def);
    FZ_ASSERT(st == ADEM_OK && n == d.n, "read_into: %s, n %zu of %zu", adem_status_name(st), n,
              d.n);
    FZ_ASSERT(!memcmp(t, d.t, n * sizeof *t) && !memcmp(e, d.strain, n * sizeof *e), "records");
    st = adem_creep_data_read_into(&n, t, e, s, d.n - 1, path, &def);
    FZ_ASSERT(st == ADEM_ERR_CAPACITY && n == d.n, "capacity: %s", adem_status_name(st));
    free(t), free(e), free(s);
    adem_creep_data_free(&d);
    return 0;
}
