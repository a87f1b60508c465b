/* io/atomic.c: temporary-then-rename file writing. */
#include "io/atomic.h"
#include "io/file.h"

#include <errno.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

static atomic_uint tmp_counter;

int lt_io_atomic_tmpname(const char *path, char *tmp, size_t n)
{
    unsigned k = atomic_fetch_add(&tmp_counter, 1u);
    int m = snprintf(tmp, n, "%s.tmp-%ld-%u", path, (long)getpid(), k);
    return (m < 0 || (size_t)m >= n) ? -1 : 0;
}

int lt_io_atomic_rename(const char *tmp, const char *path, char *err, size_t errn)
{
    if (rename(tmp, path) != 0) {
        snprintf(err, errn, "%s: cannot rename the temporary file into place: %s", path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

int lt_io_atomic_open(lt_io_atomic *a, const char *path, char *err, size_t errn)
{
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path) {
        snprintf(err, errn, "output path too long");
        return -1;
    }
    strcpy(a->path, path);
    if (lt_io_atomic_tmpname(path, a->tmp, sizeof a->tmp) != 0) {
        snprintf(err, errn, "%s: output path too long", path);
        return -1;
    }
    /* name the real cause (missing or read-only folder) rather than the temporary; and a
     * directory at the target would only fail at the rename, after all the work */
    const char *target[1] = {path};
    if (lt_io_check_outputs(target, 1, err, errn) != 0) {
        a->tmp[0] = 0;
        return -1;
    }
    a->f = fopen(a->tmp, "wb");
    if (!a->f) {
        snprintf(err, errn, "%s: cannot create %s: %s", path, a->tmp, strerror(errno));
        a->tmp[0] = 0;
        return -1;
    }
    return 0;
}

int lt_io_atomic_commit(lt_io_atomic *a, char *err, size_t errn)
{
    if (!a->f) {
        snprintf(err, errn, "%s: not open", a->path);
        return -1;
    }
    int bad = ferror(a->f);
    int e = errno;
    if (fflush(a->f) != 0) { bad = 1; e = errno; }
    if (fsync(fileno(a->f)) != 0 && errno != EINVAL) { bad = 1; e = errno; }
    if (fclose(a->f) != 0) { bad = 1; e = errno; }
    a->f = NULL;
    if (bad) {
        snprintf(err, errn, "%s: write failed: %s", a->path, strerror(e));
        remove(a->tmp);
        a->tmp[0] = 0;
        return -1;
    }
    int rc = lt_io_atomic_rename(a->tmp, a->path, err, errn);
    a->tmp[0] = 0;
    return rc;
}

void lt_io_atomic_abort(lt_io_atomic *a)
{
    if (a->f) fclose(a->f);
    a->f = NULL;
    if (a->tmp[0]) remove(a->tmp);
    a->tmp[0] = 0;
}

int lt_io_atomic_write_file(const char *path, const void *data, size_t n, char *err, size_t errn)
{
    lt_io_atomic a;
    if (lt_io_atomic_open(&a, path, err, errn) != 0) return -1;
    if (n && fwrite(data, 1, n, a.f) != n) {
        snprintf(err, errn, "%s: write failed: %s", path, strerror(errno));
        lt_io_atomic_abort(&a);
        return -1;
    }
    return lt_io_atomic_commit(&a, err, errn);
}
