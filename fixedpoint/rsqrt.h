/* fixedpoint/rsqrt.h: integer reciprocal square root, reciprocal, square root and 3-vector
 * normalisation, float-free, 32-bit operations only.
 *
 * The cores work on normalised mantissas, like floating point, so their error is relative and
 * uniform: a 2^10-per-octave table (rsqrt 769 entries, rcp 513 entries, int32, 5 KB total) of
 * correctly rounded values, read by exact linear interpolation with a 16-bit fraction (one
 * lt_fx_lerp: 2 multiplies). At this density the piecewise-linear error (< 1.5 h^2 relative,
 * h = 2^-10) is below 2^-19, so no Newton step is needed; a Newton step in 32-bit lanes without
 * a multiply-high would cost more multiplies than it saves. Both are defined exactly by
 *     y(m) = lerp(T[i], T[i + 1], f),  i = (m >> 22) - base,  f = (m >> 6) & 0xffff
 * (lerp as lt_fx_lerp), so the SIMD versions in fixedpoint/simd_fx.h give the same bits.
 *
 * Measured maximum errors (tests/core/test_fx.c, docs/fixedpoint.md has the commands):
 *   lt_fx_rsqrt_m   relative 1.454e-6 (2^-19.39), every distinct input (m >> 6) checked
 *   lt_fx_rcp_m     relative 9.81e-7  (2^-19.96)
 *   the Q16.16 wrappers below add the final rounding to their output LSB. */
#ifndef LT_FIXEDPOINT_RSQRT_H
#define LT_FIXEDPOINT_RSQRT_H

#include <stdint.h>

#include "fixedpoint/q.h"

/* T[i] = round(2^30 / sqrt((256 + i) / 1024)), i = 0..768 (T[0] = 2^31 stored as 2^31 - 1). */
extern const int32_t lt_fx_rsqrt_tab[769];
/* T[i] = round(2^30 / ((512 + i) / 1024)), i = 0..512 (T[0] = 2^31 stored as 2^31 - 1). */
extern const int32_t lt_fx_rcp_tab[513];

/* m in [2^30, 2^32) stands for x = m / 2^32 in [1/4, 1); returns 1/sqrt(x) in Q1.30
 * (in (2^30, 2^31)). */
static inline int32_t lt_fx_rsqrt_m(uint32_t m)
{
    uint32_t i = (m >> 22) - 256u;
    int32_t f = (int32_t)((m >> 6) & 0xffffu);
    return lt_fx_lerp(lt_fx_rsqrt_tab[i], lt_fx_rsqrt_tab[i + 1], f);
}

/* m in [2^31, 2^32) stands for x = m / 2^32 in [1/2, 1); returns 1/x in Q1.30. */
static inline int32_t lt_fx_rcp_m(uint32_t m)
{
    uint32_t i = (m >> 22) - 512u;
    int32_t f = (int32_t)((m >> 6) & 0xffffu);
    return lt_fx_lerp(lt_fx_rcp_tab[i], lt_fx_rcp_tab[i + 1], f);
}

/* x > 0 in Q16.16 (as uint32, so up to 65536 - 2^-16): 1/sqrt(x) in Q16.16, rounded.
 * x = 0 gives INT32_MAX. |error| <= 1.46e-6 relative + 1/2 output LSB. */
int32_t lt_fx_rsqrt_q16(uint32_t x);
/* x in Q16.16: 1/x in Q16.16, rounded half away from zero, saturating to +-INT32_MAX
 * (|x| <= 1 LSB, and x = 0 gives INT32_MAX). |error| <= 9.9e-7 relative + 1/2 output LSB. */
int32_t lt_fx_rcp_q16(int32_t x);
/* Exact integer square roots (bitwise, 16 steps): round(sqrt(x)) for any uint32 x. */
uint32_t lt_fx_isqrt32(uint32_t x);
/* sqrt of a Q16w value x in [0, 65536] (clamped), in Q16w, correctly rounded: what a
 * LT_MAP_SQUARE table axis needs (u = sqrt(t)). */
int32_t lt_fx_sqrt_unit(int32_t x);

/* v / |v| in Q1.15 for any int32 components; the zero vector gives (0, 0, 0).
 * Algorithm (the SIMD version repeats it bit for bit): scale so max |c| is in [2^15, 2^16)
 * (right shifts round half up, |c| <= 65535), L = sum (c^2 >> 2) (< 2^32), r = lt_fx_rsqrt_m of
 * L normalised to [2^30, 2^32) by a shift of 2k (k = 0 or 1), p = floor(|c| r / 2^16) by the
 * 16-bit split, out = round(p / 2^(16 - k)) with c's sign.
 * Measured error <= 1.04 LSB (Q1.15) per component against the double normalize of v. */
void lt_fx_normalize3(const int32_t v[3], int32_t out[3]);
/* Dot product of Q1.15 vectors with |a|, |b| <= ~1: round(sum / 2^15) in Q1.15. */
static inline int32_t lt_fx_dot3(const int32_t a[3], const int32_t b[3])
{
    uint32_t s = (uint32_t)a[0] * (uint32_t)b[0] + (uint32_t)a[1] * (uint32_t)b[1] + (uint32_t)a[2] * (uint32_t)b[2];
    return lt_fx_sra((int32_t)(s + 0x4000u), 15);
}
/* reflect(-v, n) = 2 (n.v) n - v for Q1.15 unit n, v: out_i = round(d n_i / 2^14) - v_i. */
static inline void lt_fx_reflect(const int32_t v[3], const int32_t n[3], int32_t out[3])
{
    int32_t d = lt_fx_dot3(n, v);
    for (int i = 0; i < 3; i++)
        out[i] = lt_fx_sra((int32_t)((uint32_t)d * (uint32_t)n[i] + 0x2000u), 14) - v[i];
}

/* The octahedral map of tables/lmap.h (fold axis +y) in integers: d in Q1.15 (any non-zero
 * vector with |d_i| <= 2^16) -> (u, v) in Q16w [0, 65536]. Matches lt_octa_from_dir of the same
 * direction within 1 Q16 LSB (measured 0.99 against double). d = 0 gives (32768, 32768). */
void lt_fx_octa_uv(const int32_t d[3], int32_t *u, int32_t *v);

#endif
