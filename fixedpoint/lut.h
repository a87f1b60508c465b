/* fixedpoint/lut.h: integer multilinear fetch from unorm16 tables (1..4 axes), Q16 weights.
 *
 * Layout: the one of tables/lut.h (lt_tab): element (i0, i1, i2, i3) is
 * data[i0 * stride[0] + i1 * stride[1] + ...]. Fill the struct with lt_fx_lut_init. The SIMD
 * fetch needs stride[0] = 1: it reads neighbouring axis-0 pairs as aligned 32-bit words (data
 * 4-byte aligned, little-endian) and never past the last element: where that element is the
 * low half of a word whose high half lies beyond the table, it uses the copy in `last`.
 *
 * Coordinates are Q16.16 in texel space: c = i << 16 is node i exactly. Each axis clamps c to
 * [0, (res - 1) << 16] (clamp to edge), then i = min(c >> 16, res - 2) and f = c - (i << 16) in
 * [0, 65536], the same split as lt_tab_sample's float path. Helpers below make texel coordinates
 * from unit coordinates in both usual parameterisations.
 *
 * Arithmetic (scalar and SIMD identical, bit for bit): nodes enter as X = code << 15; axis 0 is
 * lerped first (lt_fx_lerp, exactly rounded), then axis 1 on those results, and so on; the final
 * X (code with 15 fraction bits) becomes Q16w by round((X + (X >> 16)) / 2^15), which is
 * X * 65536 / (65535 * 2^15) to within 1.5 * 2^-15. So the result is the exact multilinear
 * interpolation of the unorm16 values, in Q16w (1.0 = 65536), with
 *     |error| <= 0.5 + (ndims + 2) * 2^-15 Q16 LSB  (< 0.5002 LSB = 7.6e-6)
 * and at grid points it is exactly round(code * 65536 / 65535) = lt_fx_unorm16_to_q16(code). */
#ifndef LT_FIXEDPOINT_LUT_H
#define LT_FIXEDPOINT_LUT_H

#include <stdint.h>

#include "fixedpoint/q.h"

#define LT_FX_LUT_MAX_DIMS 4

typedef struct lt_fx_lut {
    const uint16_t *data;
    int ndims;                          /* 1..4 */
    int32_t res[LT_FX_LUT_MAX_DIMS];    /* nodes per axis, 2..32767 */
    int32_t stride[LT_FX_LUT_MAX_DIMS]; /* in elements; stride[0] = 1 for the SIMD fetch */
    int32_t count;                      /* 1 + the largest element index (set by init) */
    int32_t last;                       /* data[count - 1] (set by init) */
} lt_fx_lut;

/* Fills t; strides in elements (NULL: dense, axis 0 fastest, like lt_tab). Returns 0, or -1 if
 * ndims is not 1..4, a res is outside 2..32767 or the table has more than 2^31 elements. */
int lt_fx_lut_init(lt_fx_lut *t, const uint16_t *data, int ndims, const int32_t *res, const int32_t *stride);

/* Texel coordinate of a unit coordinate x (Q16w, clamped to [0, 1]) when node i sits at
 * i / (res - 1): the tables' LT_MAP_LINEAR axis over [0, 1] (lt_tab_coord: u * (res - 1)). */
static inline int32_t lt_fx_coord_nodes(int32_t x, int32_t res)
{
    return lt_fx_clamp(x, 0, LT_FX_ONE) * (res - 1);
}
/* Texel coordinate when texel i is centred at (i + 1/2) / res (image textures): x * res - 1/2.
 * (For tables/lmap.h's padded octahedral levels, whose interior texel i is padded i + 1, use
 * lt_fx_coord_centre(u, N) + 65536.) */
static inline int32_t lt_fx_coord_centre(int32_t x, int32_t res)
{
    return lt_fx_clamp(x, 0, LT_FX_ONE) * res - LT_FX_HALF;
}

/* Multilinear fetch at c[0..ndims-1] (Q16.16 texel space); returns Q16w in [0, 65536]. */
int32_t lt_fx_lut_fetch(const lt_fx_lut *t, const int32_t *c);

/* Per-axis split shared by the scalar and SIMD fetches. */
static inline void lt_fx_lut_axis(int32_t c, int32_t res, int32_t *i, int32_t *f)
{
    c = lt_fx_clamp(c, 0, (res - 1) << 16);
    int32_t i0 = lt_fx_min(c >> 16, res - 2);
    *i = i0;
    *f = c - (i0 << 16);
}
/* The final conversion from X (code << 15 scale) to Q16w. */
static inline int32_t lt_fx_lut_finish(int32_t x)
{
    uint32_t u = (uint32_t)x;
    return (int32_t)((u + (u >> 16) + 0x4000u) >> 15);
}

/* Array form, n points, coordinates per axis c[d][0..n-1], on the active SIMD backend (or the
 * given one: fixedpoint/fx_simd.h). Bit-identical to lt_fx_lut_fetch on every backend. */
void lt_fx_lut_fetch_n(const lt_fx_lut *t, int n, const int32_t *const *c, int32_t *out);

#endif
