/* Crash-safe replacement of a file, for every writer of the library (lib/io, lib/specimen).
 *
 * A file is written under a temporary name in the target's folder, path + ".tmp.<pid>",
 * fsync'ed, renamed over the target (atomic on POSIX) and the folder fsync'ed: whoever opens
 * the target sees the old file or the new one, whole, whenever the writer dies. A writer
 * killed before the rename leaves its temporary behind; the next save or open of the same
 * target removes the temporaries of that name whose process is gone. */
#ifndef ADEM_IO_ATOMIC_H
#define ADEM_IO_ATOMIC_H

#include "core/core.h"

typedef struct io_atomic {
    char *path; /* the target */
    char *tmp;  /* path.tmp.<pid>: what the writer writes */
} io_atomic;

/* Removes the stale temporaries of `path` (path.tmp.<pid> with no such process; this
 * process's own are in use). Returns how many it removed. */
int io_atomic_clean(const char *path);

/* Cleans the stale temporaries and names the temporary; `fn` names the public function in
 * messages. */
adem_status io_atomic_begin(io_atomic *a, const char *path, const char *fn);

/* The temporary is written and closed: fsync it, rename it over the target, fsync the
 * folder. On failure the temporary is removed and the target is left as it was. Frees a. */
adem_status io_atomic_commit(io_atomic *a, const char *fn);

/* Removes the temporary and frees a (after a failed write). */
void io_atomic_abort(io_atomic *a);

#endif
