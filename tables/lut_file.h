/* tables/lut_file.h: the lutra table file (".lut"), one table per file, little-endian on disk
 * whatever the host. Layout (offsets in bytes, all integers u32/u64 little-endian, floats IEEE
 * binary32 little-endian):
 *
 *     0  magic "LUTRATAB"                 8 bytes
 *     8  version (1)                      u32
 *    12  endian tag 0x01020304            u32 (reads as 04 03 02 01 on disk)
 *    16  header size (168)                u32
 *    20  quantity (lt_tab_quantity)       u32
 *    24  format (lt_tab_format)           u32
 *    28  ndims                            u32
 *    32  axis[4] {param, map, res u32; lo, hi f32}   4 x 20 bytes (unused axes zero)
 *   112  fixed[4] (mu, s, r, g)           f32 x 4
 *   128  scale, offset                    f32 x 2
 *   136  count, bytes                     u64 x 2
 *   152  model version (1), r clamp       u32, f32
 *   160  CRC-32 of the data               u32
 *   164  CRC-32 of bytes 0..163           u32
 *   168  data: count elements, axis 0 fastest (f32 / f16 / u16 little-endian, or u8)
 *
 * The reader checks every field and names the first thing wrong: not a table file, version,
 * endianness, sizes, truncation, trailing bytes, either checksum, and a model mismatch (a file
 * baked with another r clamp or model version). Writes go to a temporary name and are renamed. */
#ifndef LT_TABLES_LUT_FILE_H
#define LT_TABLES_LUT_FILE_H

#include <stddef.h>
#include <stdint.h>

#include "tables/lut.h"

#define LT_TAB_FILE_VERSION 1
#define LT_TAB_MODEL_VERSION 1
#define LT_TAB_HEADER_SIZE 168
/* Largest data section read (the same cap as lt_tab_alloc), and the range every decoded value
 * must fall in: the quantities are albedos in [0, 1], these leave margin for quantisation. */
#define LT_TAB_MAX_BYTES ((uint64_t)1 << 31)
#define LT_TAB_VALUE_MIN (-0.0625f)
#define LT_TAB_VALUE_MAX 2.0f

uint32_t lt_tab_crc32(const void *data, size_t n);

/* Serialises into a new buffer (lt_malloc; free with lt_free). */
int lt_tab_encode(const lt_tab *t, void **buf, size_t *len, char *err, size_t errlen);
/* Parses a buffer into t (which then owns a copy of the data). 0, or -1 with the reason. */
int lt_tab_decode(const void *buf, size_t len, lt_tab *t, char *err, size_t errlen);

int lt_tab_write(const char *path, const lt_tab *t, char *err, size_t errlen);
int lt_tab_read(const char *path, lt_tab *t, char *err, size_t errlen);

#endif
