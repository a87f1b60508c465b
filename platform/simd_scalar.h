/* platform/simd_scalar.h: the portable backend, 4 lanes of plain C. It is the reference that
 * the other backends are tested against, so each op is written to state the exact semantics of
 * platform/simd.h. Compiled with -fno-tree-vectorize so "scalar" means no vector instructions. */
#ifndef LT_PLATFORM_SIMD_SCALAR_H
#define LT_PLATFORM_SIMD_SCALAR_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#define LT_W 4
#define LT_SIMD_NAME "scalar"
#define LT_SIMD_ALIGN 16

typedef struct { float v[LT_W]; } lt_vf;
typedef struct { int32_t v[LT_W]; } lt_vi;

#define LT_SC_MAPF(expr) lt_vf r; for (int i = 0; i < LT_W; i++) r.v[i] = (expr); return r
#define LT_SC_MAPI(expr) lt_vi r; for (int i = 0; i < LT_W; i++) r.v[i] = (expr); return r

static inline uint32_t lt_sc_u(int32_t x) { return (uint32_t)x; }
static inline int32_t lt_sc_i(uint32_t x) { return (int32_t)x; }
static inline int32_t lt_sc_mask(int c) { return c ? -1 : 0; }
static inline int32_t lt_sc_f2i_bits(float f) { int32_t i; memcpy(&i, &f, 4); return i; }
static inline float lt_sc_i2f_bits(int32_t i) { float f; memcpy(&f, &i, 4); return f; }
static inline int32_t lt_sc_cvt_trunc(float f)
{
    if (!(f >= -2147483648.0f && f < 2147483648.0f)) return INT32_MIN;
    return (int32_t)f;
}
static inline int32_t lt_sc_cvt_round(float f)
{
    if (!(f >= -2147483648.0f && f < 2147483648.0f)) return INT32_MIN;
    return (int32_t)nearbyintf(f); /* default rounding mode: to nearest even */
}

/* load / store */
static inline lt_vf lt_vf_load(const float *p) { lt_vf r; memcpy(r.v, p, sizeof r.v); return r; }
static inline lt_vf lt_vf_loadu(const float *p) { return lt_vf_load(p); }
static inline void lt_vf_store(float *p, lt_vf a) { memcpy(p, a.v, sizeof a.v); }
static inline void lt_vf_storeu(float *p, lt_vf a) { lt_vf_store(p, a); }
static inline lt_vi lt_vi_load(const int32_t *p) { lt_vi r; memcpy(r.v, p, sizeof r.v); return r; }
static inline lt_vi lt_vi_loadu(const int32_t *p) { return lt_vi_load(p); }
static inline void lt_vi_store(int32_t *p, lt_vi a) { memcpy(p, a.v, sizeof a.v); }
static inline void lt_vi_storeu(int32_t *p, lt_vi a) { lt_vi_store(p, a); }
static inline lt_vf lt_vf_load_mask(const float *p, lt_vi m) { LT_SC_MAPF(m.v[i] ? p[i] : 0.0f); }
static inline void lt_vf_store_mask(float *p, lt_vi m, lt_vf a)
{ for (int i = 0; i < LT_W; i++) if (m.v[i]) p[i] = a.v[i]; }
static inline lt_vi lt_vi_load_mask(const int32_t *p, lt_vi m) { LT_SC_MAPI(m.v[i] ? p[i] : 0); }
static inline void lt_vi_store_mask(int32_t *p, lt_vi m, lt_vi a)
{ for (int i = 0; i < LT_W; i++) if (m.v[i]) p[i] = a.v[i]; }

/* construction */
static inline lt_vf lt_vf_set1(float x) { LT_SC_MAPF(x); }
static inline lt_vf lt_vf_zero(void) { return lt_vf_set1(0.0f); }
static inline lt_vf lt_vf_iota(void) { LT_SC_MAPF((float)i); }
static inline lt_vi lt_vi_set1(int32_t x) { LT_SC_MAPI(x); }
static inline lt_vi lt_vi_zero(void) { return lt_vi_set1(0); }
static inline lt_vi lt_vi_iota(void) { LT_SC_MAPI(i); }
static inline float lt_vf_lane(lt_vf a, int i) { return a.v[i]; }
static inline int32_t lt_vi_lane(lt_vi a, int i) { return a.v[i]; }

/* float arithmetic */
static inline lt_vf lt_vf_add(lt_vf a, lt_vf b) { LT_SC_MAPF(a.v[i] + b.v[i]); }
static inline lt_vf lt_vf_sub(lt_vf a, lt_vf b) { LT_SC_MAPF(a.v[i] - b.v[i]); }
static inline lt_vf lt_vf_mul(lt_vf a, lt_vf b) { LT_SC_MAPF(a.v[i] * b.v[i]); }
static inline lt_vf lt_vf_div(lt_vf a, lt_vf b) { LT_SC_MAPF(a.v[i] / b.v[i]); }
static inline lt_vf lt_vf_fma(lt_vf a, lt_vf b, lt_vf c) { LT_SC_MAPF(a.v[i] * b.v[i] + c.v[i]); }
static inline lt_vf lt_vf_min(lt_vf a, lt_vf b) { LT_SC_MAPF(a.v[i] < b.v[i] ? a.v[i] : b.v[i]); }
static inline lt_vf lt_vf_max(lt_vf a, lt_vf b) { LT_SC_MAPF(a.v[i] > b.v[i] ? a.v[i] : b.v[i]); }
static inline lt_vf lt_vf_sqrt(lt_vf a) { LT_SC_MAPF(sqrtf(a.v[i])); }
static inline lt_vf lt_vf_rcp(lt_vf a) { LT_SC_MAPF(1.0f / a.v[i]); }
static inline lt_vf lt_vf_rsqrt(lt_vf a) { LT_SC_MAPF(1.0f / sqrtf(a.v[i])); }
static inline lt_vf lt_vf_abs(lt_vf a) { LT_SC_MAPF(lt_sc_i2f_bits(lt_sc_f2i_bits(a.v[i]) & 0x7fffffff)); }
static inline lt_vf lt_vf_neg(lt_vf a) { LT_SC_MAPF(lt_sc_i2f_bits(lt_sc_i(lt_sc_u(lt_sc_f2i_bits(a.v[i])) ^ 0x80000000u))); }
static inline lt_vf lt_vf_floor(lt_vf a) { LT_SC_MAPF(floorf(a.v[i])); }

/* float compares -> masks */
static inline lt_vi lt_vf_eq(lt_vf a, lt_vf b) { LT_SC_MAPI(lt_sc_mask(a.v[i] == b.v[i])); }
static inline lt_vi lt_vf_ne(lt_vf a, lt_vf b) { LT_SC_MAPI(lt_sc_mask(a.v[i] != b.v[i])); }
static inline lt_vi lt_vf_lt(lt_vf a, lt_vf b) { LT_SC_MAPI(lt_sc_mask(a.v[i] < b.v[i])); }
static inline lt_vi lt_vf_le(lt_vf a, lt_vf b) { LT_SC_MAPI(lt_sc_mask(a.v[i] <= b.v[i])); }
static inline lt_vi lt_vf_gt(lt_vf a, lt_vf b) { LT_SC_MAPI(lt_sc_mask(a.v[i] > b.v[i])); }
static inline lt_vi lt_vf_ge(lt_vf a, lt_vf b) { LT_SC_MAPI(lt_sc_mask(a.v[i] >= b.v[i])); }

/* select: m ? a : b, lane by lane */
static inline lt_vf lt_vf_select(lt_vi m, lt_vf a, lt_vf b) { LT_SC_MAPF(m.v[i] ? a.v[i] : b.v[i]); }
static inline lt_vi lt_vi_select(lt_vi m, lt_vi a, lt_vi b) { LT_SC_MAPI(m.v[i] ? a.v[i] : b.v[i]); }

/* bitwise (int lanes; float bit patterns via the casts) */
static inline lt_vi lt_vi_and(lt_vi a, lt_vi b) { LT_SC_MAPI(a.v[i] & b.v[i]); }
static inline lt_vi lt_vi_or(lt_vi a, lt_vi b) { LT_SC_MAPI(a.v[i] | b.v[i]); }
static inline lt_vi lt_vi_xor(lt_vi a, lt_vi b) { LT_SC_MAPI(a.v[i] ^ b.v[i]); }
static inline lt_vi lt_vi_andnot(lt_vi a, lt_vi b) { LT_SC_MAPI(~a.v[i] & b.v[i]); } /* ~a & b */
static inline lt_vi lt_vf_as_vi(lt_vf a) { LT_SC_MAPI(lt_sc_f2i_bits(a.v[i])); }
static inline lt_vf lt_vi_as_vf(lt_vi a) { LT_SC_MAPF(lt_sc_i2f_bits(a.v[i])); }

/* int arithmetic (wrapping) */
static inline lt_vi lt_vi_add(lt_vi a, lt_vi b) { LT_SC_MAPI(lt_sc_i(lt_sc_u(a.v[i]) + lt_sc_u(b.v[i]))); }
static inline lt_vi lt_vi_sub(lt_vi a, lt_vi b) { LT_SC_MAPI(lt_sc_i(lt_sc_u(a.v[i]) - lt_sc_u(b.v[i]))); }
static inline lt_vi lt_vi_mullo(lt_vi a, lt_vi b) { LT_SC_MAPI(lt_sc_i(lt_sc_u(a.v[i]) * lt_sc_u(b.v[i]))); }
static inline lt_vi lt_vi_min(lt_vi a, lt_vi b) { LT_SC_MAPI(a.v[i] < b.v[i] ? a.v[i] : b.v[i]); }
static inline lt_vi lt_vi_max(lt_vi a, lt_vi b) { LT_SC_MAPI(a.v[i] > b.v[i] ? a.v[i] : b.v[i]); }
static inline lt_vi lt_vi_eq(lt_vi a, lt_vi b) { LT_SC_MAPI(lt_sc_mask(a.v[i] == b.v[i])); }
static inline lt_vi lt_vi_gt(lt_vi a, lt_vi b) { LT_SC_MAPI(lt_sc_mask(a.v[i] > b.v[i])); }
static inline lt_vi lt_vi_lt(lt_vi a, lt_vi b) { LT_SC_MAPI(lt_sc_mask(a.v[i] < b.v[i])); }
/* shifts by a compile-time or run-time count in 0..31 */
static inline lt_vi lt_vi_sll(lt_vi a, int n) { LT_SC_MAPI(lt_sc_i(lt_sc_u(a.v[i]) << n)); }
static inline lt_vi lt_vi_srl(lt_vi a, int n) { LT_SC_MAPI(lt_sc_i(lt_sc_u(a.v[i]) >> n)); }
static inline lt_vi lt_vi_sra(lt_vi a, int n)
{ LT_SC_MAPI(a.v[i] < 0 ? lt_sc_i(~(~lt_sc_u(a.v[i]) >> n)) : lt_sc_i(lt_sc_u(a.v[i]) >> n)); }

/* per-lane counts: a << n and floor(a / 2^n) for n in 0..31 per lane */
static inline lt_vi lt_vi_sllv(lt_vi a, lt_vi n) { LT_SC_MAPI(lt_sc_i(lt_sc_u(a.v[i]) << n.v[i])); }
static inline lt_vi lt_vi_srav(lt_vi a, lt_vi n)
{ LT_SC_MAPI(a.v[i] < 0 ? lt_sc_i(~(~lt_sc_u(a.v[i]) >> n.v[i])) : lt_sc_i(lt_sc_u(a.v[i]) >> n.v[i])); }
/* leading zero bits of a as uint32, 32 for 0 */
static inline int32_t lt_sc_clz(uint32_t x)
{
    int32_t n = 0;
    if (!x) return 32;
    while (!(x & 0x80000000u)) { x <<= 1; n++; }
    return n;
}
static inline lt_vi lt_vi_clz(lt_vi a) { LT_SC_MAPI(lt_sc_clz(lt_sc_u(a.v[i]))); }
/* widening multiply, rounding shift: low 32 bits of (a * b + 2^(n-1)) >> n, int64, n in 1..32 */
static inline int32_t lt_sc_mulshr(int32_t a, int32_t b, int n)
{
    /* |a b| <= 2^62, so the sum does not overflow; for n <= 32 the low 32 bits of the arithmetic
     * shift are those of the logical one */
    uint64_t p = (uint64_t)((int64_t)a * b) + ((uint64_t)1 << (n - 1));
    return lt_sc_i((uint32_t)(p >> n));
}
static inline lt_vi lt_vi_mulshr(lt_vi a, lt_vi b, int n) { LT_SC_MAPI(lt_sc_mulshr(a.v[i], b.v[i], n)); }

/* conversions */
static inline lt_vf lt_vi_to_vf(lt_vi a) { LT_SC_MAPF((float)a.v[i]); }
static inline lt_vi lt_vf_to_vi(lt_vf a) { LT_SC_MAPI(lt_sc_cvt_trunc(a.v[i])); }
static inline lt_vi lt_vf_round_vi(lt_vf a) { LT_SC_MAPI(lt_sc_cvt_round(a.v[i])); }

/* movemask: bit i = sign bit of lane i */
static inline int lt_vi_movemask(lt_vi m)
{
    int bits = 0;
    for (int i = 0; i < LT_W; i++) bits |= (int)(lt_sc_u(m.v[i]) >> 31) << i;
    return bits;
}

/* gather */
static inline __attribute__((always_inline)) lt_vf lt_vf_gather(const float *base, lt_vi idx) { LT_SC_MAPF(base[idx.v[i]]); }
static inline __attribute__((always_inline)) lt_vi lt_vi_gather(const int32_t *base, lt_vi idx) { LT_SC_MAPI(base[idx.v[i]]); }
static inline __attribute__((always_inline)) void lt_vi_gather4(const int32_t *base, lt_vi idx, lt_vi out[4])
{
    for (int i = 0; i < LT_W; i++)
        for (int k = 0; k < 4; k++) out[k].v[i] = base[idx.v[i] + k];
}
static inline lt_vf lt_vf_gather_mask(const float *base, lt_vi idx, lt_vi m)
{ LT_SC_MAPF(m.v[i] ? base[idx.v[i]] : 0.0f); }

/* horizontal */
/* hsum adds lane i to lane i + n/2, halving n until one lane is left: the order every backend uses */
static inline float lt_vf_hsum(lt_vf a)
{
    for (int n = LT_W / 2; n > 0; n /= 2)
        for (int i = 0; i < n; i++) a.v[i] = a.v[i] + a.v[i + n];
    return a.v[0];
}

#undef LT_SC_MAPF
#undef LT_SC_MAPI
#endif
