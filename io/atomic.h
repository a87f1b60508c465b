/* io/atomic.h: write a file under a temporary name in the same folder, then rename it, so a
 * failed or interrupted run never leaves a partial file at the final path. Any writer can use it:
 * either through a FILE * (lt_io_atomic_open / _commit / _abort) or, for libraries that open by
 * name (OpenEXR), through a temporary name (lt_io_atomic_tmpname / lt_io_atomic_rename). */
#ifndef LT_IO_ATOMIC_H
#define LT_IO_ATOMIC_H

#include <stdio.h>
#include <stddef.h>

typedef struct lt_io_atomic {
    FILE *f;
    char path[4096];
    char tmp[4096 + 32];
} lt_io_atomic;

/* Opens a temporary file beside path for writing ("wb"). Returns 0, or -1 with why in err. */
int lt_io_atomic_open(lt_io_atomic *a, const char *path, char *err, size_t errn);
/* Flushes, closes and renames onto the final path. On any failure removes the temporary,
 * returns -1 and says why in err. */
int lt_io_atomic_commit(lt_io_atomic *a, char *err, size_t errn);
/* Closes and removes the temporary. Safe to call twice or after commit. */
void lt_io_atomic_abort(lt_io_atomic *a);

/* A unique temporary name beside path ("<path>.tmp-<pid>-<n>"). Returns 0 or -1 if too long. */
int lt_io_atomic_tmpname(const char *path, char *tmp, size_t n);
/* rename(tmp, path); on failure removes tmp and returns -1 with why in err. */
int lt_io_atomic_rename(const char *tmp, const char *path, char *err, size_t errn);

/* Writes a whole buffer atomically. */
int lt_io_atomic_write_file(const char *path, const void *data, size_t n, char *err, size_t errn);

#endif
