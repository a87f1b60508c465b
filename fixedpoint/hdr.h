/* fixedpoint/hdr.h: the integer HDR environment encoding of si-fixed, RGBM16, its integer
 * decode to linear Q16.16 radiance, and integer bilinear fetch over maps of it.
 *
 * RGBM16: 4 x uint16 per texel {r, g, b, M} with M = 2^s, s in 0..15 (a shared power-of-two
 * multiplier; 8 bytes). Radiance per channel = c * M / 65536, so the Q16.16 value is exactly
 * c * M: decoding is one 16 x 16 -> 32-bit multiply per channel (or the shift c << s), never
 * lossy, and lands in the Q16.16 format the shader computes in.
 *   range       0 .. 65535 * 32768 / 65536 = 32767.5 (above saturates: the sun of venice_sunset,
 *               ~6500, and the studio sun, thousands, fit with 2+ stops to spare)
 *   resolution  2^-16 = 1.5e-5 absolute while the texel's brightest channel is < 1 (M = 1);
 *               above, a step of M/65536 <= 2 * max(r, g, b) / 65535 (16-bit mantissa), so
 *               |decode(encode(x)) - x| <= max(2^-17, max(r, g, b) / 65535.5) per channel:
 *               2^-17 absolute in 0.01..1 and <= 1.53e-5 relative (of the max) in 1..10.
 * Why: RGB9E5 (tables/lmap.h, 4 bytes) has 9-bit mantissas (0.2 % steps, 3 % for a channel at a
 * tenth of the max), which would show in si-fixed against si-u16; f16 has 11 bits and needs a
 * per-channel exponent. RGBM16 is finer than both, decodes by one multiply with no rounding, and
 * its integers are exactly the Q16.16 radiance, so bilinear filtering is exact lerps.
 * lt_fx_rgb9e5_decode_q16 also reads tables' RGB9E5 texels for the 4-byte option.
 *
 * Maps: w x h texels (w, h >= 2), row j at texels + 4 * j * stride, texel (i, j) at Q16.16
 * coordinate (i << 16, j << 16); coordinates clamp to the edge texels. For a padded octahedral
 * level of tables/lmap.h (w = h = N + 2, 1-texel border), p = lt_fx_coord_centre(u, N) + 65536
 * is the coordinate of uv, as lmap's bilinear (u * N + 1/2). Bilinear = lerp in x, then in y,
 * each exactly rounded (lt_fx_lerp): within 1 Q16.16 LSB of the exact bilinear of the decoded
 * texels. The SIMD version (fixedpoint/simd_fx.h) returns the same bits. */
#ifndef LT_FIXEDPOINT_HDR_H
#define LT_FIXEDPOINT_HDR_H

#include <stddef.h>
#include <stdint.h>

#include "fixedpoint/q.h"

#define LT_FX_RGBM16_MAX_Q16 (65535 * 32768) /* 32767.5 in Q16.16 */

static inline void lt_fx_rgbm16_decode(const uint16_t t[4], int32_t out[3])
{
    uint32_t m = t[3];
    out[0] = (int32_t)(t[0] * m);
    out[1] = (int32_t)(t[1] * m);
    out[2] = (int32_t)(t[2] * m);
}

/* Bake-time encode (float; in hdr_encode.c, not for per-pixel code): round to nearest with the
 * smallest M that holds the brightest channel; negative and NaN -> 0, above 32767.5 (and +Inf)
 * saturates. */
void lt_fx_rgbm16_encode(const float rgb[3], uint16_t out[4]);
void lt_fx_rgbm16_encode_n(const float *rgb, size_t n, uint16_t *out); /* n texels */

/* An RGB9E5 texel (tables/lmap.h layout: 9-bit r, g, b, 5-bit exponent, bias 15) -> Q16.16,
 * exact where representable (values >= 2^-16 * 2^(E-8)), else rounded half up; E = 31
 * saturates at INT32_MAX. */
void lt_fx_rgb9e5_decode_q16(uint32_t v, int32_t out[3]);

/* An IEEE binary16 (tables' f16 maps and tables) -> Q16.16 by shifts: exact for values >= 2^-6
 * that fit, rounded half up below (to 2^-16), negative -> 0, >= 32768 and Inf/NaN saturate at
 * INT32_MAX. Lets si-fixed read the very f16 data si-u16 reads. Lane twin: lt_fx_v_half_to_q16. */
static inline int32_t lt_fx_half_to_q16(uint32_t h)
{
    if (h & 0x8000u) return 0;
    int32_t e = (int32_t)(h >> 10), m = (int32_t)(h & 1023u);
    if (e >= 30) return INT32_MAX;
    if (e == 0) return (m + 128) >> 8;          /* m 2^-24 */
    int32_t sig = 1024 + m, sh = e - 9;          /* sig 2^(e - 25) = sig 2^(e - 9) in Q16.16 */
    if (sh >= 0) return sig << sh;
    return (sig + (1 << (-sh - 1))) >> -sh;
}

typedef struct lt_fx_hdrmap {
    const uint16_t *texels; /* 4 x uint16 per texel, 4-byte aligned (SIMD reads 32-bit words) */
    int32_t w, h;           /* >= 2 */
    int32_t stride;         /* texels between rows (>= w) */
} lt_fx_hdrmap;

/* Bilinear radiance at Q16.16 texel coordinates (x, y): out[3] in Q16.16. */
void lt_fx_hdr_bilinear(const lt_fx_hdrmap *m, int32_t x, int32_t y, int32_t out[3]);
/* Array form on the active SIMD backend; out is planar: out[c][0..n-1]. */
void lt_fx_hdr_bilinear_n(const lt_fx_hdrmap *m, int n, const int32_t *x, const int32_t *y,
                          int32_t *const *out);

#endif
