/* fixedpoint/q.h: the Q formats of the integer (si-fixed) path and their exact primitives.
 *
 * Every format lives in an int32 (or uint32 where stated); the value is the integer times the
 * resolution. docs/fixedpoint.md has the table with ranges, resolutions and why each exists.
 *
 *   Q16.16   int32, v / 2^16, range [-32768, 32768), resolution 2^-16 = 1.53e-5.
 *            General values, linear radiance (>= 0, so [0, 32768)), texel-space coordinates.
 *   Q16w     int32 in [0, 65536], v / 65536 (1.0 = 65536, representable). Weights, unit
 *            interval coordinates, LUT results, table values used as factors.
 *   unorm16  uint16 u, u / 65535 (the tables' storage). lt_fx_unorm16_to_q16 converts to Q16w
 *            with correct rounding.
 *   Q1.15    int32 in [-32768, 32768], v / 2^15 (1.0 = 32768, representable). Unit-vector
 *            components and dot products of unit vectors; products of two fit an int32 (Q2.30).
 *   Q1.30    uint32 mantissa in [2^30, 2^31), the outputs of the rsqrt / rcp cores (values in
 *            [1, 2)); see fixedpoint/rsqrt.h.
 *
 * All primitives here use only 32-bit operations (no 32x32->64 multiply), so they cost the same
 * on armv7 and i386 as on 64-bit targets and map one-to-one onto the int32 SIMD lanes of
 * platform/simd.h (fixedpoint/simd_fx.h mirrors them op for op, bit for bit). Rounding is half
 * up (towards +inf) everywhere unless stated. Products use the split
 *     a * w / 2^16 = (a >> 16) * w + ((a & 0xffff) * w) / 2^16
 * whose two halves each fit 32 bits: exact, 2 multiplies. Include from any unit, *.nofp.c too. */
#ifndef LT_FIXEDPOINT_Q_H
#define LT_FIXEDPOINT_Q_H

#include <stdint.h>

#define LT_FX_ONE 65536      /* 1.0 in Q16.16 and Q16w */
#define LT_FX_HALF 32768
#define LT_FX_UNIT 32768     /* 1.0 in Q1.15 */
#define LT_FX_Q16_MAX INT32_MAX

/* floor(x / 2^n), n in 0..31, without relying on implementation-defined >> of negatives. */
static inline int32_t lt_fx_sra(int32_t x, int n)
{
    uint32_t u = (uint32_t)x;
    return x >= 0 ? (int32_t)(u >> n) : (int32_t)~(~u >> n);
}

static inline int32_t lt_fx_min(int32_t a, int32_t b) { return a < b ? a : b; }
static inline int32_t lt_fx_max(int32_t a, int32_t b) { return a > b ? a : b; }
static inline int32_t lt_fx_clamp(int32_t x, int32_t lo, int32_t hi) { return lt_fx_min(lt_fx_max(x, lo), hi); }
static inline uint32_t lt_fx_abs(int32_t x) { return x < 0 ? 0u - (uint32_t)x : (uint32_t)x; }

/* Count of leading zero bits of x != 0 (an integer instruction: bsr/lzcnt, clz). */
static inline int lt_fx_clz32(uint32_t x)
{
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_clz(x);
#else
    int n = 0;
    while (!(x & 0x80000000u)) { x <<= 1; n++; }
    return n;
#endif
}

/* round(a * w / 65536), half up; w in [0, 65536], any a. Exact; |result| <= |a| + 1/2. */
static inline int32_t lt_fx_mulw(int32_t a, int32_t w)
{
    uint32_t hi = (uint32_t)lt_fx_sra(a, 16) * (uint32_t)w;
    uint32_t lo = (((uint32_t)a & 0xffffu) * (uint32_t)w + 0x8000u) >> 16;
    return (int32_t)(hi + lo);
}

/* round(a + (b - a) * f / 65536), half up; f in [0, 65536]; b - a must fit an int32 (true when
 * a, b >= 0). Exact: the result lies between a and b, equals a at f = 0 and b at f = 65536. */
static inline int32_t lt_fx_lerp(int32_t a, int32_t b, int32_t f)
{
    int32_t d = (int32_t)((uint32_t)b - (uint32_t)a);
    return (int32_t)((uint32_t)a + (uint32_t)lt_fx_mulw(d, f));
}

/* unorm16 code -> Q16w: round(u * 65536 / 65535) = u + (u >= 32768), exactly. */
static inline int32_t lt_fx_unorm16_to_q16(uint32_t u) { return (int32_t)(u + (u >> 15)); }
/* Q16w in [0, 65536] -> unorm16 code: round(x * 65535 / 65536) = x - (x > 32768), exactly. */
static inline uint16_t lt_fx_q16_to_unorm16(int32_t x)
{
    x = lt_fx_clamp(x, 0, LT_FX_ONE);
    return (uint16_t)(x - (x > LT_FX_HALF));
}

/* Saturating add of two non-negative values (radiance sums): min(a + b, INT32_MAX). */
static inline int32_t lt_fx_addsat_pos(int32_t a, int32_t b)
{
    uint32_t s = (uint32_t)a + (uint32_t)b;
    return s > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)s;
}
/* Saturating add and subtract of any two int32. */
static inline int32_t lt_fx_addsat(int32_t a, int32_t b)
{
    uint32_t s = (uint32_t)a + (uint32_t)b;
    if (((uint32_t)a ^ s) & ((uint32_t)b ^ s) & 0x80000000u) return a < 0 ? INT32_MIN : INT32_MAX;
    return (int32_t)s;
}
static inline int32_t lt_fx_subsat(int32_t a, int32_t b)
{
    uint32_t s = (uint32_t)a - (uint32_t)b;
    if (((uint32_t)a ^ (uint32_t)b) & ((uint32_t)a ^ s) & 0x80000000u) return a < 0 ? INT32_MIN : INT32_MAX;
    return (int32_t)s;
}

/* General Q16.16 x Q16.16 -> Q16.16, round half up, saturating. Uses one 32x32->64 multiply
 * (a library call or 3-4 multiplies on armv7 / i386): keep it out of per-pixel loops there and
 * prefer lt_fx_mulw when one factor is a weight in [0, 1]. */
static inline int32_t lt_fx_mul(int32_t a, int32_t b)
{
    int64_t p = ((int64_t)a * b + 0x8000) >> 16; /* arithmetic on every supported compiler */
    if (p > INT32_MAX) return INT32_MAX;
    if (p < INT32_MIN) return INT32_MIN;
    return (int32_t)p;
}

/* Q1.15 products: round(a * b / 2^15) for |a|, |b| <= 2^15 (the product fits: |ab| <= 2^30). */
static inline int32_t lt_fx_mul15(int32_t a, int32_t b)
{
    return lt_fx_sra((int32_t)((uint32_t)a * (uint32_t)b + 0x4000u), 15);
}

#endif
