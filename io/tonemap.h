/* io/tonemap.h: tone-mapped 8-bit images and PNGs from float framebuffers; the chain itself
 * (exposure, filmic, sRGB, 8 bits) and its exact table are render/tonemap.h. */
#ifndef LT_IO_TONEMAP_H
#define LT_IO_TONEMAP_H

#include <stddef.h>
#include <stdint.h>

#include "render/tonemap.h"

/* An RGBA float framebuffer (row 0 at the top; stride in bytes, 0: 16 * w) to 8-bit sRGB RGBA
 * (out_stride in bytes, 0: 4 * w); alpha is 255. Exact per value (through lt_tonemap_lut, which
 * equals the double chain). */
void lt_tonemap_rgba_to_srgb8(const float *rgba, int w, int h, size_t stride, double exposure, uint8_t *out,
                              size_t out_stride);

/* Tone-maps and writes a PNG atomically (io/png.h). Returns 0 or -1 with why in err. */
int lt_tonemap_write_png(const char *path, const float *rgba, int w, int h, size_t stride, double exposure,
                         char *err, size_t errn);

#endif
