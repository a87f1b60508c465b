/* io/tables_dir.h: baked si tables as files, one per path in a folder: DIR/<path>.ltset
 * (`lutra tables bake` writes them, `lutra render --tables DIR` and the measuring verbs read them
 * through cli/session.c). The file holds the blob list of render/path_tables_io.h with a key that
 * says what the set was baked for: the path, mu resolution, L_spec size, reflection direction, diffuse model,
 * a hash of the materials, a hash of the environment's pixels and the code version. A reader
 * refuses a set whose key differs from what it is about to render, naming the first field that
 * differs. The byte layout is docs/tables-format.md. */
#ifndef LT_IO_TABLES_DIR_H
#define LT_IO_TABLES_DIR_H

#include <stddef.h>
#include <stdint.h>

#include "render/material.h"
#include "render/path_tables_io.h"
#include "tables/env_image.h"

#define LT_TABLES_FILE_VERSION 1
#define LT_TABLES_HEADER_SIZE 256
#define LT_TABLES_ENTRY_SIZE 80
#define LT_TABLES_MAX_BYTES ((size_t)1 << 31)

typedef struct lt_tables_key {
    char path[16];          /* "si-u16", ... */
    int32_t mu_res, lspec_size, reflect;
    int32_t lfmt;           /* the L_spec format (lt_lfmt) */
    int32_t model;          /* the diffuse variant (lt_model_kind): the D slices and kernels differ */
    int32_t diffuse;        /* lt_si_diffuse: L_ms / L_d from maps (0) or SH9 (1) */
    uint64_t mat_hash, env_hash;
    char code[64];          /* "lutra <version> (<git revision>)" */
} lt_tables_key;

/* FNV-1a 64 over each material's rho[3], s, r[3], g[3] as little-endian f32. */
uint64_t lt_tables_hash_materials(const lt_material *m, int n);
/* FNV-1a 64 over w, h (u32) and the w * h * 3 pixel floats, little-endian. */
uint64_t lt_tables_hash_env(const lt_image *env);
/* The --reflect value of an lt_si_reflect ("centroid", "mirror", "dominant"). */
const char *lt_tables_reflect_name(int r);
/* The code version every file is stamped with (and must match to be read for rendering). */
const char *lt_tables_code_version(void);
/* DIR/<path>.ltset */
int lt_tables_file(char *out, size_t n, const char *dir, const char *path_name);

int lt_tables_write(const char *file, const lt_tables_key *k, const lt_blobs *b, char *err, size_t errn);
/* Reads and checks (magic, version, endianness, sizes, both checksums) a file into *buf (free with
 * lt_free): b's blobs point into it. Returns 0 or -1 with "FILE: why" in err. */
int lt_tables_read(const char *file, lt_tables_key *k, lt_blobs *b, void **buf, char *err, size_t errn);
/* 0 when have (the file's) matches want (what is about to render); else -1 with the first field
 * that differs, both values and the command that re-bakes, in err. */
int lt_tables_key_check(const char *file, const lt_tables_key *have, const lt_tables_key *want, const char *rebake, char *err,
                        size_t errn);

#endif
