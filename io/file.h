/* io/file.h: reading whole input files under a size cap, and checking output paths before a
 * long run starts. Every loader reads through lt_io_read_file so that /dev/zero, a fifo or a
 * huge file fails with "larger than N MiB" after at most N + 1 bytes, instead of growing a buffer
 * until memory runs out; and a directory fails as "is a directory", not as a short read. */
#ifndef LT_IO_FILE_H
#define LT_IO_FILE_H

#include <stddef.h>

/* Documented caps (docs/errors.md, "What it covers"). */
#define LT_IO_MAX_SCENE_FILE ((size_t)16 << 20)  /* scene files: 16 MiB */
#define LT_IO_MAX_MESH_FILE ((size_t)1 << 30)    /* .obj / .ply: 1 GiB */
#define LT_IO_MAX_HDR_FILE ((size_t)1 << 30)     /* Radiance .hdr: 1 GiB (2^28 pixels x 4 bytes + header) */

/* Reads all of path into a new lt_malloc'd buffer with a NUL after the data (*n excludes it).
 * Fails (NULL, message "PATH: what is wrong" in err) when the path cannot be opened, is a
 * directory, cannot be read, or holds more than max bytes; what names the kind of file in that
 * message ("scene file", "mesh"). Never reads more than max + 1 bytes. */
unsigned char *lt_io_read_file(const char *path, size_t max, const char *what, size_t *n, char *err, size_t errn);

/* 0 when path can be opened for reading and is not a directory, else -1 with why in err. */
int lt_io_check_input(const char *path, char *err, size_t errn);

/* Before rendering: checks that each non-NULL path in paths[0..n-1] can be written by
 * lt_io_atomic_*: it is not empty, not a directory, not named twice, its folder exists, is a
 * folder and is writable (and the file, if it exists, is writable). Creates nothing. Returns 0,
 * or -1 with "PATH: why" in err for the first bad one. */
int lt_io_check_outputs(const char *const *paths, int n, char *err, size_t errn);

/* The folder of the running executable (from /proc/self/exe): where files that belong to the
 * build go (bench --peer builds its peer in <that folder>/peer), never the current folder.
 * Returns 0, or -1 with why in err when the system does not say. */
int lt_io_exe_dir(char *out, size_t n, char *err, size_t errn);

#endif
