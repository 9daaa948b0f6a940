#include "io/atomic.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

/* The folder and base name of path (folder "." for a bare name); *dir is allocated. */
static int split_path(const char *path, char **dir, const char **base)
{
    const char *slash = strrchr(path, '/');
    size_t n = slash ? (size_t)(slash - path) : 1;
    if (slash && n == 0) n = 1; /* "/name" */
    *dir = malloc(n + 1);
    if (!*dir) return -1;
    if (slash) memcpy(*dir, slash == path ? "/" : path, n);
    else memcpy(*dir, ".", 1);
    (*dir)[n] = '\0';
    *base = slash ? slash + 1 : path;
    return 0;
}

/* The pid of a temporary of `base` (base.tmp.<digits>), or -1. */
static long tmp_pid(const char *name, const char *base)
{
    size_t nb = strlen(base);
    if (strncmp(name, base, nb) != 0 || strncmp(name + nb, ".tmp.", 5) != 0) return -1;
    const char *d = name + nb + 5;
    if (!*d) return -1;
    long pid = 0;
    for (; *d; ++d) {
        if (*d < '0' || *d > '9' || pid > 100000000L) return -1;
        pid = 10 * pid + (*d - '0');
    }
    return pid > 0 ? pid : -1;
}

int io_atomic_clean(const char *path)
{
    if (!path || !*path) return 0;
    char *dir;
    const char *base;
    if (split_path(path, &dir, &base)) return 0;
    int removed = 0;
    DIR *d = opendir(dir);
    if (d) {
        const long me = (long)getpid();
        struct dirent *e;
        while ((e = readdir(d))) {
            long pid = tmp_pid(e->d_name, base);
            if (pid < 0 || pid == me) continue;
            /* a process of that id lives (or is not ours to signal): not stale */
            if (kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
            size_t n = strlen(dir) + strlen(e->d_name) + 2;
            char *full = malloc(n);
            if (!full) break;
            snprintf(full, n, "%s/%s", dir, e->d_name);
            removed += unlink(full) == 0;
            free(full);
        }
        closedir(d);
    }
    free(dir);
    return removed;
}

adem_status io_atomic_begin(io_atomic *a, const char *path, const char *fn)
{
    a->path = a->tmp = NULL;
    if (!path || !*path) return adem_fail(ADEM_ERR_INVALID, "%s: path is empty", fn);
    io_atomic_clean(path);
    size_t n = strlen(path);
    a->path = malloc(n + 1);
    a->tmp = malloc(n + 32);
    if (!a->path || !a->tmp) {
        free(a->path), free(a->tmp);
        a->path = a->tmp = NULL;
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", fn);
    }
    memcpy(a->path, path, n + 1);
    snprintf(a->tmp, n + 32, "%s.tmp.%ld", path, (long)getpid());
    return ADEM_OK;
}

static void release(io_atomic *a)
{
    free(a->path), free(a->tmp);
    a->path = a->tmp = NULL;
}

void io_atomic_abort(io_atomic *a)
{
    if (a->tmp) remove(a->tmp);
    release(a);
}

static int fsync_path(const char *p, int flags)
{
    int fd = open(p, flags);
    if (fd < 0) return -1;
    int bad = fsync(fd) != 0 && errno != EINVAL; /* (a folder on some file systems) */
    return close(fd) != 0 || bad ? -1 : 0;
}

adem_status io_atomic_commit(io_atomic *a, const char *fn)
{
    adem_status st = ADEM_OK;
    if (fsync_path(a->tmp, O_RDONLY) != 0) {
        st = adem_fail(ADEM_ERR_IO, "%s: cannot flush '%s' to disk: %s", fn, a->tmp,
                       strerror(errno));
        io_atomic_abort(a);
        return st;
    }
    if (rename(a->tmp, a->path) != 0) {
        st = adem_fail(ADEM_ERR_IO, "%s: cannot rename '%s' to '%s': %s", fn, a->tmp, a->path,
                       strerror(errno));
        io_atomic_abort(a);
        return st;
    }
    /* the rename itself reaches the disk with the folder */
    char *dir;
    const char *base;
    if (split_path(a->path, &dir, &base) == 0) {
        if (fsync_path(dir, O_RDONLY | O_DIRECTORY) != 0)
            st = adem_fail(ADEM_ERR_IO, "%s: cannot flush the folder '%s' of '%s' to disk: %s",
                           fn, dir, a->path, strerror(errno));
        free(dir);
    }
    release(a);
    return st;
}
