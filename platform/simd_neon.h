/* platform/simd_neon.h: 4 lanes of NEON, for aarch64 and for armv7 (-mfpu=neon-vfpv4).
 * Semantics are those of platform/simd.h; simd_scalar.h is the reference. Where NEON differs
 * from x86 it is corrected here: min/max pick like minps (not vminq, which propagates NaN),
 * float->int gives INT32_MIN for NaN and out-of-range (vcvtq saturates and maps NaN to 0).
 *
 * armv7 lacks vdivq, vsqrtq, vrndmq, vcvtnq and vaddvq. div and sqrt must be IEEE, so there
 * they go lane by lane through VFP (which, unlike armv7 NEON, keeps denormals); floor and
 * round-to-nearest-even are built from the truncating conversion. armv7 NEON arithmetic
 * flushes denormal inputs and results to zero (simd.h allows this); abs, neg, select and the
 * bit casts are integer operations and stay exact.
 *
 * The NEON reciprocal estimates have only 8 bits, so rcp and rsqrt take two Newton steps
 * (vrecps/vrsqrts) to reach the precision simd.h promises; x86 needs one. */
#ifndef LT_PLATFORM_SIMD_NEON_H
#define LT_PLATFORM_SIMD_NEON_H

#include <arm_neon.h>
#include <math.h>
#include <stdint.h>

#define LT_W 4
#define LT_SIMD_NAME "neon"
#define LT_SIMD_ALIGN 16

typedef float32x4_t lt_vf;
typedef int32x4_t lt_vi;

static inline uint32x4_t lt_neon_u(int32x4_t m) { return vreinterpretq_u32_s32(m); }
static inline int32x4_t lt_neon_m(uint32x4_t m) { return vreinterpretq_s32_u32(m); }
/* Lane i of the mask, as a bit (the sign bit: masks are all ones or zero). */
static inline unsigned lt_neon_bits(int32x4_t m)
{
    static const int32_t shift[4] = {0, 1, 2, 3};
    uint32x4_t b = vshlq_u32(vshrq_n_u32(lt_neon_u(m), 31), vld1q_s32(shift));
#if defined(__aarch64__)
    return vaddvq_u32(b);
#else
    uint32x2_t s = vpadd_u32(vget_low_u32(b), vget_high_u32(b));
    s = vpadd_u32(s, s);
    return vget_lane_u32(s, 0);
#endif
}

/* load / store */
static inline lt_vf lt_vf_load(const float *p) { return vld1q_f32(p); }
static inline lt_vf lt_vf_loadu(const float *p) { return vld1q_f32(p); }
static inline void lt_vf_store(float *p, lt_vf a) { vst1q_f32(p, a); }
static inline void lt_vf_storeu(float *p, lt_vf a) { vst1q_f32(p, a); }
static inline lt_vi lt_vi_load(const int32_t *p) { return vld1q_s32(p); }
static inline lt_vi lt_vi_loadu(const int32_t *p) { return vld1q_s32(p); }
static inline void lt_vi_store(int32_t *p, lt_vi a) { vst1q_s32(p, a); }
static inline void lt_vi_storeu(int32_t *p, lt_vi a) { vst1q_s32(p, a); }
/* NEON has no masked load or store: lane by lane unless all are set, so lanes that are off
 * are never touched and may lie past the end of a buffer. */
static inline lt_vf lt_vf_load_mask(const float *p, lt_vi m)
{
    unsigned bits = lt_neon_bits(m);
    if (bits == 0xfu) return vld1q_f32(p);
    float t[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int i = 0; i < 4; i++)
        if (bits & (1u << i)) t[i] = p[i];
    return vld1q_f32(t);
}
static inline void lt_vf_store_mask(float *p, lt_vi m, lt_vf a)
{
    unsigned bits = lt_neon_bits(m);
    if (bits == 0xfu) {
        vst1q_f32(p, a);
        return;
    }
    float t[4];
    vst1q_f32(t, a);
    for (int i = 0; i < 4; i++)
        if (bits & (1u << i)) p[i] = t[i];
}
static inline lt_vi lt_vi_load_mask(const int32_t *p, lt_vi m)
{
    unsigned bits = lt_neon_bits(m);
    if (bits == 0xfu) return vld1q_s32(p);
    int32_t t[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; i++)
        if (bits & (1u << i)) t[i] = p[i];
    return vld1q_s32(t);
}
static inline void lt_vi_store_mask(int32_t *p, lt_vi m, lt_vi a)
{
    unsigned bits = lt_neon_bits(m);
    if (bits == 0xfu) {
        vst1q_s32(p, a);
        return;
    }
    int32_t t[4];
    vst1q_s32(t, a);
    for (int i = 0; i < 4; i++)
        if (bits & (1u << i)) p[i] = t[i];
}

/* construction */
static inline lt_vf lt_vf_set1(float x) { return vdupq_n_f32(x); }
static inline lt_vf lt_vf_zero(void) { return vdupq_n_f32(0.0f); }
static inline lt_vf lt_vf_iota(void)
{
    static const float k[4] = {0.0f, 1.0f, 2.0f, 3.0f};
    return vld1q_f32(k);
}
static inline lt_vi lt_vi_set1(int32_t x) { return vdupq_n_s32(x); }
static inline lt_vi lt_vi_zero(void) { return vdupq_n_s32(0); }
static inline lt_vi lt_vi_iota(void)
{
    static const int32_t k[4] = {0, 1, 2, 3};
    return vld1q_s32(k);
}
static inline float lt_vf_lane(lt_vf a, int i)
{
    float t[4];
    vst1q_f32(t, a);
    return t[i];
}
static inline int32_t lt_vi_lane(lt_vi a, int i)
{
    int32_t t[4];
    vst1q_s32(t, a);
    return t[i];
}

/* bit-level float helpers (integer ops: exact on armv7 too) */
static inline lt_vf lt_vf_abs(lt_vf a)
{
    return vreinterpretq_f32_u32(vandq_u32(vreinterpretq_u32_f32(a), vdupq_n_u32(0x7fffffffu)));
}
static inline lt_vf lt_vf_neg(lt_vf a)
{
    return vreinterpretq_f32_u32(veorq_u32(vreinterpretq_u32_f32(a), vdupq_n_u32(0x80000000u)));
}

/* float arithmetic */
static inline lt_vf lt_vf_add(lt_vf a, lt_vf b) { return vaddq_f32(a, b); }
static inline lt_vf lt_vf_sub(lt_vf a, lt_vf b) { return vsubq_f32(a, b); }
static inline lt_vf lt_vf_mul(lt_vf a, lt_vf b) { return vmulq_f32(a, b); }
static inline lt_vf lt_vf_div(lt_vf a, lt_vf b)
{
#if defined(__aarch64__)
    return vdivq_f32(a, b);
#else
    float x[4], y[4];
    vst1q_f32(x, a);
    vst1q_f32(y, b);
    for (int i = 0; i < 4; i++) x[i] = x[i] / y[i];
    return vld1q_f32(x);
#endif
}
static inline lt_vf lt_vf_fma(lt_vf a, lt_vf b, lt_vf c)
{
#if defined(__aarch64__) || defined(__ARM_FEATURE_FMA)
    return vfmaq_f32(c, a, b); /* fused */
#else
    return vaddq_f32(vmulq_f32(a, b), c);
#endif
}
static inline lt_vf lt_vf_min(lt_vf a, lt_vf b) { return vbslq_f32(vcltq_f32(a, b), a, b); }
static inline lt_vf lt_vf_max(lt_vf a, lt_vf b) { return vbslq_f32(vcgtq_f32(a, b), a, b); }
static inline lt_vf lt_vf_sqrt(lt_vf a)
{
#if defined(__aarch64__)
    return vsqrtq_f32(a);
#else
    float x[4];
    vst1q_f32(x, a);
    for (int i = 0; i < 4; i++) x[i] = sqrtf(x[i]);
    return vld1q_f32(x);
#endif
}

/* The estimate is exact at the edges (±0 -> ±Inf, ±Inf -> ±0, and flushed denormal inputs
 * and results); keep it there rather than trust the step functions with 0 * Inf. */
static inline uint32x4_t lt_neon_keep_estimate(float32x4_t x)
{
    return vorrq_u32(vceqq_f32(x, vdupq_n_f32(0.0f)), vceqq_f32(lt_vf_abs(x), vdupq_n_f32(INFINITY)));
}
static inline lt_vf lt_vf_rcp(lt_vf a)
{
    float32x4_t x0 = vrecpeq_f32(a);
    float32x4_t x = vmulq_f32(x0, vrecpsq_f32(a, x0)); /* x * (2 - a*x) */
    x = vmulq_f32(x, vrecpsq_f32(a, x));
    return vbslq_f32(lt_neon_keep_estimate(x0), x0, x);
}
static inline lt_vf lt_vf_rsqrt(lt_vf a)
{
    float32x4_t y0 = vrsqrteq_f32(a);
    float32x4_t y = vmulq_f32(y0, vrsqrtsq_f32(vmulq_f32(a, y0), y0)); /* y * (3 - a*y*y) / 2 */
    y = vmulq_f32(y, vrsqrtsq_f32(vmulq_f32(a, y), y));
    return vbslq_f32(lt_neon_keep_estimate(y0), y0, y);
}

static inline lt_vf lt_vf_floor(lt_vf a)
{
#if defined(__aarch64__)
    return vrndmq_f32(a);
#else
    /* |a| < 2^23 through the truncating conversion, minus one where that rounded up; the sign
     * of a is kept so floor(-0) = -0. Larger |a|, Inf and NaN pass through. */
    uint32x4_t small = vcltq_f32(lt_vf_abs(a), vdupq_n_f32(8388608.0f));
    float32x4_t t = vcvtq_f32_s32(vcvtq_s32_f32(a));
    t = vsubq_f32(t, vreinterpretq_f32_u32(vandq_u32(vcgtq_f32(t, a), vreinterpretq_u32_f32(vdupq_n_f32(1.0f)))));
    t = vreinterpretq_f32_u32(vorrq_u32(vreinterpretq_u32_f32(t),
                                        vandq_u32(vreinterpretq_u32_f32(a), vdupq_n_u32(0x80000000u))));
    return vbslq_f32(small, t, a);
#endif
}

/* float compares -> masks */
static inline lt_vi lt_vf_eq(lt_vf a, lt_vf b) { return lt_neon_m(vceqq_f32(a, b)); }
static inline lt_vi lt_vf_ne(lt_vf a, lt_vf b) { return lt_neon_m(vmvnq_u32(vceqq_f32(a, b))); }
static inline lt_vi lt_vf_lt(lt_vf a, lt_vf b) { return lt_neon_m(vcltq_f32(a, b)); }
static inline lt_vi lt_vf_le(lt_vf a, lt_vf b) { return lt_neon_m(vcleq_f32(a, b)); }
static inline lt_vi lt_vf_gt(lt_vf a, lt_vf b) { return lt_neon_m(vcgtq_f32(a, b)); }
static inline lt_vi lt_vf_ge(lt_vf a, lt_vf b) { return lt_neon_m(vcgeq_f32(a, b)); }

/* select: m ? a : b, lane by lane */
static inline lt_vf lt_vf_select(lt_vi m, lt_vf a, lt_vf b) { return vbslq_f32(lt_neon_u(m), a, b); }
static inline lt_vi lt_vi_select(lt_vi m, lt_vi a, lt_vi b) { return vbslq_s32(lt_neon_u(m), a, b); }

/* bitwise */
static inline lt_vi lt_vi_and(lt_vi a, lt_vi b) { return vandq_s32(a, b); }
static inline lt_vi lt_vi_or(lt_vi a, lt_vi b) { return vorrq_s32(a, b); }
static inline lt_vi lt_vi_xor(lt_vi a, lt_vi b) { return veorq_s32(a, b); }
static inline lt_vi lt_vi_andnot(lt_vi a, lt_vi b) { return vbicq_s32(b, a); } /* ~a & b */
static inline lt_vi lt_vf_as_vi(lt_vf a) { return vreinterpretq_s32_f32(a); }
static inline lt_vf lt_vi_as_vf(lt_vi a) { return vreinterpretq_f32_s32(a); }

/* int arithmetic (wrapping) */
static inline lt_vi lt_vi_add(lt_vi a, lt_vi b) { return vaddq_s32(a, b); }
static inline lt_vi lt_vi_sub(lt_vi a, lt_vi b) { return vsubq_s32(a, b); }
static inline lt_vi lt_vi_mullo(lt_vi a, lt_vi b) { return vmulq_s32(a, b); }
static inline lt_vi lt_vi_min(lt_vi a, lt_vi b) { return vminq_s32(a, b); }
static inline lt_vi lt_vi_max(lt_vi a, lt_vi b) { return vmaxq_s32(a, b); }
static inline lt_vi lt_vi_eq(lt_vi a, lt_vi b) { return lt_neon_m(vceqq_s32(a, b)); }
static inline lt_vi lt_vi_gt(lt_vi a, lt_vi b) { return lt_neon_m(vcgtq_s32(a, b)); }
static inline lt_vi lt_vi_lt(lt_vi a, lt_vi b) { return lt_neon_m(vcltq_s32(a, b)); }
/* vshl by a register count works for a run-time n; right shifts are left shifts by -n. */
static inline lt_vi lt_vi_sll(lt_vi a, int n) { return vshlq_s32(a, vdupq_n_s32(n)); }
static inline lt_vi lt_vi_srl(lt_vi a, int n)
{
    return vreinterpretq_s32_u32(vshlq_u32(vreinterpretq_u32_s32(a), vdupq_n_s32(-n)));
}
static inline lt_vi lt_vi_sra(lt_vi a, int n) { return vshlq_s32(a, vdupq_n_s32(-n)); }

/* per-lane counts: vshl by a vector (a negative count shifts right, arithmetic for s32) */
static inline lt_vi lt_vi_sllv(lt_vi a, lt_vi n) { return vshlq_s32(a, n); }
static inline lt_vi lt_vi_srav(lt_vi a, lt_vi n) { return vshlq_s32(a, vnegq_s32(n)); }
static inline lt_vi lt_vi_clz(lt_vi a) { return vclzq_s32(a); } /* 32 for 0 */
/* vmull_s32 on each half, vrshl by -n (rounding right shift: adds 2^(n-1) first, without
 * overflow), vmovn keeps the low 32 bits; a register count, so n may be a run-time value */
static inline lt_vi lt_vi_mulshr(lt_vi a, lt_vi b, int n)
{
    int64x2_t c = vdupq_n_s64(-(int64_t)n);
    int64x2_t lo = vrshlq_s64(vmull_s32(vget_low_s32(a), vget_low_s32(b)), c);
    int64x2_t hi = vrshlq_s64(vmull_s32(vget_high_s32(a), vget_high_s32(b)), c);
    return vcombine_s32(vmovn_s64(lo), vmovn_s64(hi));
}

/* conversions. vcvtq saturates and maps NaN to 0; x86 gives INT32_MIN for both. */
static inline lt_vi lt_neon_indefinite(lt_vf a, lt_vi r)
{
    uint32x4_t ok = vandq_u32(vcgeq_f32(a, vdupq_n_f32(-2147483648.0f)), vcltq_f32(a, vdupq_n_f32(2147483648.0f)));
    return vbslq_s32(ok, r, vdupq_n_s32(INT32_MIN));
}
static inline lt_vf lt_vi_to_vf(lt_vi a) { return vcvtq_f32_s32(a); }
static inline lt_vi lt_vf_to_vi(lt_vf a) { return lt_neon_indefinite(a, vcvtq_s32_f32(a)); }
static inline lt_vi lt_vf_round_vi(lt_vf a)
{
#if defined(__aarch64__)
    return lt_neon_indefinite(a, vcvtnq_s32_f32(a));
#else
    /* For |a| < 2^23, a ± 2^23 has no fraction bits left, so the add rounds a to nearest
     * even (NEON always rounds to nearest); larger |a| are integers already. */
    float32x4_t big = vreinterpretq_f32_u32(vorrq_u32(vreinterpretq_u32_f32(vdupq_n_f32(8388608.0f)),
                                                      vandq_u32(vreinterpretq_u32_f32(a), vdupq_n_u32(0x80000000u))));
    float32x4_t r = vsubq_f32(vaddq_f32(a, big), big);
    r = vbslq_f32(vcltq_f32(lt_vf_abs(a), vdupq_n_f32(8388608.0f)), r, a);
    return lt_neon_indefinite(a, vcvtq_s32_f32(r));
#endif
}

/* movemask: bit i = sign bit of lane i */
static inline int lt_vi_movemask(lt_vi m) { return (int)lt_neon_bits(m); }

/* gather: lane by lane */
static inline __attribute__((always_inline)) lt_vf lt_vf_gather(const float *base, lt_vi idx)
{
    int32_t i[4];
    float t[4];
    vst1q_s32(i, idx);
    for (int k = 0; k < 4; k++) t[k] = base[i[k]];
    return vld1q_f32(t);
}
static inline __attribute__((always_inline)) lt_vi lt_vi_gather(const int32_t *base, lt_vi idx)
{
    int32_t i[4], t[4];
    vst1q_s32(i, idx);
    for (int k = 0; k < 4; k++) t[k] = base[i[k]];
    return vld1q_s32(t);
}
/* four consecutive words per lane: four 16-byte loads and a 4x4 transpose */
static inline __attribute__((always_inline)) void lt_vi_gather4(const int32_t *base, lt_vi idx, lt_vi out[4])
{
    int32_t i[4];
    vst1q_s32(i, idx);
    int32x4_t r0 = vld1q_s32(base + i[0]), r1 = vld1q_s32(base + i[1]), r2 = vld1q_s32(base + i[2]),
              r3 = vld1q_s32(base + i[3]);
    int32x4x2_t a = vtrnq_s32(r0, r1), b = vtrnq_s32(r2, r3); /* a0 b0 a2 b2 | a1 b1 a3 b3 */
    out[0] = vcombine_s32(vget_low_s32(a.val[0]), vget_low_s32(b.val[0]));
    out[1] = vcombine_s32(vget_low_s32(a.val[1]), vget_low_s32(b.val[1]));
    out[2] = vcombine_s32(vget_high_s32(a.val[0]), vget_high_s32(b.val[0]));
    out[3] = vcombine_s32(vget_high_s32(a.val[1]), vget_high_s32(b.val[1]));
}
static inline lt_vf lt_vf_gather_mask(const float *base, lt_vi idx, lt_vi m)
{
    int32_t i[4];
    float t[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    unsigned bits = lt_neon_bits(m);
    vst1q_s32(i, idx);
    for (int k = 0; k < 4; k++)
        if (bits & (1u << k)) t[k] = base[i[k]];
    return vld1q_f32(t);
}

/* horizontal: (0+2, 1+3), then (0+2)+(1+3), the order of simd_scalar.h */
static inline float lt_vf_hsum(lt_vf a)
{
    float32x2_t s = vadd_f32(vget_low_f32(a), vget_high_f32(a));
    s = vpadd_f32(s, s);
    return vget_lane_f32(s, 0);
}

#endif
