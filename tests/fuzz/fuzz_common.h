/* Shared parts of the libFuzzer targets (tests/fuzz/README.md): a scratch folder, an input
 * written to a file (the readers take paths), the small specimens and the world whose files
 * are the seeds, the byte stream an edit script is read from, and the structure-aware HDF5
 * editor. */
#ifndef ADEM_FUZZ_COMMON_H
#define ADEM_FUZZ_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include <asphaltdem/asphaltdem.h>

/* Stops the fuzzer with a report when an invariant of an accepted input fails: a reader that
 * said ADEM_OK to data it should have refused (or returned inconsistent data). */
#define FZ_ASSERT(c, ...)                                                                          \
    do {                                                                                           \
        if (!(c)) fz_fail(__FILE__, __LINE__, #c, __VA_ARGS__);                                    \
    } while (0)
void fz_fail(const char *file, int line, const char *cond, const char *fmt, ...);

/* A private scratch folder (removed at exit) and a path in it. */
const char *fz_dir(void);
const char *fz_path(const char *name);

/* Writes data[0..n) to `path` (created or truncated); reads a whole file (malloc'd). */
void fz_write_file(const char *path, const uint8_t *data, size_t n);
uint8_t *fz_read_file(const char *path, size_t *n);

/* The seed files, written to `path`: kind 0 a 12 x 12 x 8 mm box with mastic and bonds, 1 an
 * axis-aligned slab section of it, 2 its plane section. */
void fz_make_specimen(const char *path, int kind);

/* The world of the checkpoint target: balls, a clump, a plane, a box, linear and Burger's
 * models and bonds, after a few steps; the same make-up every call. */
void fz_make_world(adem_world **w, adem_integrator **it);
/* Writes its checkpoint (with an extra array "servo") to `path`. */
void fz_make_checkpoint(const char *path);

/* Bytes of an edit script. */
typedef struct fz_stream {
    const uint8_t *p;
    size_t n;
} fz_stream;
unsigned fz_u8(fz_stream *s);
uint32_t fz_u32(fz_stream *s);
/* a value that breaks readers: 0, -1, NaN, inf, huge, tiny, or raw bits from the stream */
double fz_special(fz_stream *s);

/* Fails (FZ_ASSERT) if HDF5 objects are left open: a reader must close every file, dataset,
 * attribute, type and space it opened, on every path. */
void fz_h5_closed(const char *who);

/* Applies up to 8 edits of the stream to the HDF5 file at `path` (opened read-write): values
 * of datasets and attributes, their shapes, types and sizes, deletions, renames, extra
 * datasets, attributes and groups. The objects are those the file had at the first call. */
void fz_h5_edit(const char *path, fz_stream *s);

#endif
