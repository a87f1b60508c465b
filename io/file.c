/* io/file.c: capped whole-file reads and output-path checks (io/file.h). */
#include "io/file.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "platform/mem.h"

static void size_text(size_t max, char *buf, size_t n)
{
    if (max >= ((size_t)1 << 20) && max % ((size_t)1 << 20) == 0) snprintf(buf, n, "%zu MiB", max >> 20);
    else snprintf(buf, n, "%zu bytes", max);
}

unsigned char *lt_io_read_file(const char *path, size_t max, const char *what, size_t *n, char *err, size_t errn)
{
    *n = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errn, "%s: cannot open: %s", path, strerror(errno));
        return NULL;
    }
    struct stat st;
    int have_st = fstat(fileno(f), &st) == 0;
    if (have_st && S_ISDIR(st.st_mode)) {
        fclose(f);
        snprintf(err, errn, "%s: is a directory, expected a %s", path, what);
        return NULL;
    }
    char lim[32];
    size_text(max, lim, sizeof lim);
    /* a regular file's size is known: refuse before reading anything */
    if (have_st && S_ISREG(st.st_mode) && (unsigned long long)st.st_size > (unsigned long long)max) {
        fclose(f);
        snprintf(err, errn, "%s: %s is larger than %s (%lld bytes)", path, what, lim, (long long)st.st_size);
        return NULL;
    }
    unsigned char *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len > max) break; /* max + 1 bytes read: enough to know it is too large */
        if (len + 1 >= cap) {
            size_t nc = cap ? cap * 2 : (size_t)1 << 16;
            if (nc > max + 2) nc = max + 2; /* room for max + 1 bytes and the NUL */
            unsigned char *nb = lt_realloc(buf, nc);
            if (!nb) {
                lt_free(buf);
                fclose(f);
                snprintf(err, errn, "%s: out of memory reading the %s (%zu bytes)", path, what, nc);
                return NULL;
            }
            buf = nb;
            cap = nc;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, f);
        len += got;
        if (got == 0) break;
    }
    int bad = ferror(f), e = errno;
    fclose(f);
    if (bad) {
        lt_free(buf);
        snprintf(err, errn, "%s: read error: %s", path, e == EISDIR ? "is a directory" : strerror(e));
        return NULL;
    }
    if (len > max) {
        lt_free(buf);
        snprintf(err, errn, "%s: %s is larger than %s", path, what, lim);
        return NULL;
    }
    if (!buf) {
        buf = lt_malloc(1);
        if (!buf) {
            snprintf(err, errn, "%s: out of memory", path);
            return NULL;
        }
    }
    buf[len] = 0;
    *n = len;
    return buf;
}

int lt_io_check_input(const char *path, char *err, size_t errn)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        snprintf(err, errn, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    if (S_ISDIR(st.st_mode)) {
        snprintf(err, errn, "%s: is a directory, expected a file", path);
        return -1;
    }
    if (access(path, R_OK) != 0) {
        snprintf(err, errn, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    return 0;
}

static int check_one(const char *path, char *err, size_t errn)
{
    size_t len = strlen(path);
    if (len == 0) {
        snprintf(err, errn, "output path is empty");
        return -1;
    }
    if (len + 32 >= 4096) { /* lt_io_atomic's temporary name must fit */
        snprintf(err, errn, "%.64s...: output path is longer than %d bytes", path, 4096 - 32);
        return -1;
    }
    if (path[len - 1] == '/') {
        snprintf(err, errn, "%s: output path names a directory, expected a file name", path);
        return -1;
    }
    struct stat st;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            snprintf(err, errn, "%s: cannot write: it is a directory", path);
            return -1;
        }
    } else if (errno != ENOENT && errno != ENOTDIR) { /* ENOTDIR: the folder check below names it */
        snprintf(err, errn, "%s: cannot write: %s", path, strerror(errno));
        return -1;
    }
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, sizeof dir, ".");
    else if (slash == path) snprintf(dir, sizeof dir, "/");
    else snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    if (stat(dir, &st) != 0) {
        snprintf(err, errn, "%s: cannot write: folder '%s' %s", path, dir,
                 errno == ENOENT ? "does not exist" : strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        snprintf(err, errn, "%s: cannot write: '%s' is not a folder", path, dir);
        return -1;
    }
    /* the temporary is created in that folder and renamed over the target */
    if (access(dir, W_OK | X_OK) != 0) {
        snprintf(err, errn, "%s: cannot write: folder '%s' is not writable (%s)", path, dir, strerror(errno));
        return -1;
    }
    return 0;
}

int lt_io_check_outputs(const char *const *paths, int n, char *err, size_t errn)
{
    for (int i = 0; i < n; i++) {
        if (!paths[i]) continue;
        if (check_one(paths[i], err, errn) != 0) return -1;
        for (int j = 0; j < i; j++)
            if (paths[j] && strcmp(paths[i], paths[j]) == 0) {
                snprintf(err, errn, "%s: named as two different outputs", paths[i]);
                return -1;
            }
    }
    return 0;
}

int lt_io_exe_dir(char *out, size_t n, char *err, size_t errn)
{
    char exe[4096];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k <= 0) {
        snprintf(err, errn, "cannot find the lutra executable's folder: /proc/self/exe: %s", strerror(errno));
        return -1;
    }
    exe[k] = 0;
    char *slash = strrchr(exe, '/');
    if (!slash) {
        snprintf(err, errn, "cannot find the lutra executable's folder: /proc/self/exe is '%s'", exe);
        return -1;
    }
    *slash = 0;
    if (snprintf(out, n, "%s", slash == exe ? "/" : exe) >= (int)n) {
        snprintf(err, errn, "the lutra executable's folder is a path longer than %zu bytes", n - 1);
        return -1;
    }
    return 0;
}
