/* io/lmap_file.h: the .ltlm file of one L map (tables/lmap.h), as `lutra env prefilter` writes it.
 *
 * Little-endian, 176-byte header then the texels exactly as in memory (lt_lmap.data):
 *   0   char[8]  "LTLMAP\0\1"   magic and version 1
 *   8   u32      format         lt_lfmt: 0 f32, 1 f16, 2 rgb9e5, 3 rgbe8
 *   12  u32      levels         M
 *   16  u32      kind           0 L_spec, 1 L_ms, 2 L_d
 *   20  f32      r              L_d: the reflectivity of this map; else 0
 *   24  u32[16]  size           N_k (interior; stored (N_k + 2)^2 with the border)
 *   88  f32[16]  s              roughness of each level
 *   152 u64      texels
 *   160 u64      data bytes     texels * bytes per texel
 *   168 u64      FNV-1a 64 of the data
 * Written atomically; read with every field and the checksum checked. */
#ifndef LT_IO_LMAP_FILE_H
#define LT_IO_LMAP_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "tables/lmap.h"

enum { LT_LMAP_KIND_SPEC = 0, LT_LMAP_KIND_MS = 1, LT_LMAP_KIND_D = 2 };

uint64_t lt_fnv1a64(const void *data, size_t n);
int lt_io_write_lmap(const char *path, const lt_lmap *m, int kind, float r, char *err, size_t errn);
/* m is allocated; kind and r may be NULL. */
int lt_io_read_lmap(const char *path, lt_lmap *m, int *kind, float *r, char *err, size_t errn);

#endif
