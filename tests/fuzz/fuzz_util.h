/* tests/fuzz/fuzz_util.h: what the fuzz targets share. Loaders that only take a path read the
 * input through an in-memory file (memfd), so no target touches the disk per input; stderr goes
 * to /dev/null so messages do not slow the run (sanitizer reports write to fd 2 directly). */
#ifndef LT_FUZZ_UTIL_H
#define LT_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

/* A path that reads as data[0..n): /proc/self/fd/N of a memfd, rewritten per input. */
static inline const char *fuzz_file(const uint8_t *data, size_t n)
{
    static int fd = -1;
    static char path[64];
    if (fd < 0) {
        fd = memfd_create("lutra-fuzz", 0);
        if (fd < 0) abort();
        snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    }
    if (ftruncate(fd, 0) != 0 || pwrite(fd, data, n, 0) != (ssize_t)n) abort();
    return path;
}

/* Where FUZZ_CHECK reports: the process's stderr before fuzz_quiet. */
static FILE *fuzz_report;

/* Points the stdio streams lutra prints to at /dev/null without touching fds 1 and 2: libFuzzer
 * captured its own stream before this runs and the sanitizers write to fd 2 directly, so their
 * reports still appear. which: 1 stdout, 2 stderr, 3 both. */
static inline void fuzz_quiet(int which)
{
    fuzz_report = stderr;
    if (getenv("LUTRA_FUZZ_VERBOSE")) return;
    FILE *null = fopen("/dev/null", "w");
    if (!null) abort();
    if (which & 1) stdout = null;
    if (which & 2) stderr = null;
}

/* A property a target checks (a round trip): abort, so libFuzzer records the input. */
#define FUZZ_CHECK(c)                                                                         \
    do {                                                                                      \
        if (!(c)) {                                                                           \
            fprintf(fuzz_report, "fuzz check failed: %s (%s:%d)\n", #c, __FILE__, __LINE__);  \
            fflush(fuzz_report);                                                              \
            abort();                                                                          \
        }                                                                                     \
    } while (0)

#endif
