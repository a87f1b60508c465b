/* fixedpoint/out.h: per-tile conversion of shaded Q16.16 linear RGB to output formats, integer
 * only. The shader keeps radiance in Q16.16 per pixel; once a tile is shaded it calls one of
 * these over the tile's pixels (never per pixel inside the shading loop).
 *
 * Tone: y = min(1, x * w * 2^shift), w in Q16w [0, 1], shift 0..15 stops of gain (so any
 * exposure e = w * 2^shift), x clamped at 0; then either the sRGB curve (IEC 61966-2-1) or
 * linear, quantized with round-half-up. The sRGB encode is exact for the Q16w input y: the code
 * is the count of thresholds <= y (binary search over 2^bits precomputed Q16w thresholds), i.e.
 * exactly round(srgb(y / 65536) * (2^bits - 1)) as double evaluates it; endpoints map to 0 and
 * the maximum code. rgba8888: bytes R, G, B, A = 255 in memory order. rgb565: r << 11 | g << 5
 * | b, each channel quantized at its own depth (not truncated from 8 bits). */
#ifndef LT_FIXEDPOINT_OUT_H
#define LT_FIXEDPOINT_OUT_H

#include <stddef.h>
#include <stdint.h>

#include "fixedpoint/q.h"

extern const int32_t lt_fx_srgb_thr8[256];
extern const int32_t lt_fx_srgb_thr6[64];
extern const int32_t lt_fx_srgb_thr5[32];

typedef struct lt_fx_tone {
    int32_t w;   /* Q16w multiplier in [0, 65536] */
    int shift;   /* 0..15 */
    int srgb;    /* 1: sRGB curve, 0: linear */
} lt_fx_tone;

/* Q16.16 radiance -> display Q16w in [0, 65536]. */
static inline int32_t lt_fx_tone_apply(const lt_fx_tone *t, int32_t x)
{
    if (x <= 0) return 0;
    int32_t y = lt_fx_mulw(x, t->w);
    if (y >= (LT_FX_ONE >> t->shift)) return LT_FX_ONE;
    return y << t->shift;
}
/* Display Q16w y in [0, 65536] -> code at 2^bits - 1 levels (bits 5, 6 or 8 for sRGB; any
 * 1..16 for linear). */
int32_t lt_fx_encode_channel(int32_t y, int bits, int srgb);

/* n pixels of interleaved Q16.16 RGB (rgb[3 i + c]). */
void lt_fx_out_rgba8888(const int32_t *rgb, size_t n, const lt_fx_tone *t, uint8_t *out);
void lt_fx_out_rgb565(const int32_t *rgb, size_t n, const lt_fx_tone *t, uint16_t *out);
/* Q16.16 -> float (the linear float framebuffer of the other paths); float, in out_float.c. */
void lt_fx_out_float(const int32_t *q, size_t n, float *out);

#endif
