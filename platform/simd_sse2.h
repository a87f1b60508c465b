/* platform/simd_sse2.h: 4 lanes of SSE2 (the x86-64 baseline; i386 with -msse2). Nothing newer
 * than SSE2 is used, so the SSE4.1 ops (mullo, int min/max, blend, floor) are emulated.
 * Semantics are those of platform/simd.h; simd_scalar.h is the reference. float->int rounding
 * (lt_vf_round_vi) follows MXCSR, which lutra never changes from round-to-nearest-even. */
#ifndef LT_PLATFORM_SIMD_SSE2_H
#define LT_PLATFORM_SIMD_SSE2_H

#include <emmintrin.h>
#include <stdint.h>

#define LT_W 4
#define LT_SIMD_NAME "sse2"
#define LT_SIMD_ALIGN 16

typedef __m128 lt_vf;
typedef __m128i lt_vi;

static inline __m128 lt_sse2_sign(void) { return _mm_castsi128_ps(_mm_set1_epi32(INT32_MIN)); }
static inline __m128 lt_sse2_blend(__m128 m, __m128 a, __m128 b)
{
    return _mm_or_ps(_mm_and_ps(m, a), _mm_andnot_ps(m, b));
}
static inline __m128i lt_sse2_blendi(__m128i m, __m128i a, __m128i b)
{
    return _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b));
}

/* load / store */
static inline lt_vf lt_vf_load(const float *p) { return _mm_load_ps(p); }
static inline lt_vf lt_vf_loadu(const float *p) { return _mm_loadu_ps(p); }
static inline void lt_vf_store(float *p, lt_vf a) { _mm_store_ps(p, a); }
static inline void lt_vf_storeu(float *p, lt_vf a) { _mm_storeu_ps(p, a); }
static inline lt_vi lt_vi_load(const int32_t *p) { return _mm_load_si128((const __m128i *)(const void *)p); }
static inline lt_vi lt_vi_loadu(const int32_t *p) { return _mm_loadu_si128((const __m128i *)(const void *)p); }
static inline void lt_vi_store(int32_t *p, lt_vi a) { _mm_store_si128((__m128i *)(void *)p, a); }
static inline void lt_vi_storeu(int32_t *p, lt_vi a) { _mm_storeu_si128((__m128i *)(void *)p, a); }

/* Masked lanes are chosen by the sign bit (masks are all ones or zero). SSE2 has no masked
 * load, and maskmovdqu is a non-temporal store, so both go lane by lane unless all are set:
 * lanes that are off are never touched, so they may lie past the end of a buffer. */
static inline lt_vf lt_vf_load_mask(const float *p, lt_vi m)
{
    int bits = _mm_movemask_ps(_mm_castsi128_ps(m));
    if (bits == 0xf) return _mm_loadu_ps(p);
    float t[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    for (int i = 0; i < 4; i++)
        if (bits & (1 << i)) t[i] = p[i];
    return _mm_loadu_ps(t);
}
static inline void lt_vf_store_mask(float *p, lt_vi m, lt_vf a)
{
    int bits = _mm_movemask_ps(_mm_castsi128_ps(m));
    if (bits == 0xf) {
        _mm_storeu_ps(p, a);
        return;
    }
    float t[4];
    _mm_storeu_ps(t, a);
    for (int i = 0; i < 4; i++)
        if (bits & (1 << i)) p[i] = t[i];
}
static inline lt_vi lt_vi_load_mask(const int32_t *p, lt_vi m)
{
    int bits = _mm_movemask_ps(_mm_castsi128_ps(m));
    if (bits == 0xf) return lt_vi_loadu(p);
    int32_t t[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; i++)
        if (bits & (1 << i)) t[i] = p[i];
    return lt_vi_loadu(t);
}
static inline void lt_vi_store_mask(int32_t *p, lt_vi m, lt_vi a)
{
    int bits = _mm_movemask_ps(_mm_castsi128_ps(m));
    if (bits == 0xf) {
        lt_vi_storeu(p, a);
        return;
    }
    int32_t t[4];
    lt_vi_storeu(t, a);
    for (int i = 0; i < 4; i++)
        if (bits & (1 << i)) p[i] = t[i];
}

/* construction */
static inline lt_vf lt_vf_set1(float x) { return _mm_set1_ps(x); }
static inline lt_vf lt_vf_zero(void) { return _mm_setzero_ps(); }
static inline lt_vf lt_vf_iota(void) { return _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f); }
static inline lt_vi lt_vi_set1(int32_t x) { return _mm_set1_epi32(x); }
static inline lt_vi lt_vi_zero(void) { return _mm_setzero_si128(); }
static inline lt_vi lt_vi_iota(void) { return _mm_setr_epi32(0, 1, 2, 3); }
static inline float lt_vf_lane(lt_vf a, int i)
{
    float t[4];
    _mm_storeu_ps(t, a);
    return t[i];
}
static inline int32_t lt_vi_lane(lt_vi a, int i)
{
    int32_t t[4];
    lt_vi_storeu(t, a);
    return t[i];
}

/* float arithmetic */
static inline lt_vf lt_vf_add(lt_vf a, lt_vf b) { return _mm_add_ps(a, b); }
static inline lt_vf lt_vf_sub(lt_vf a, lt_vf b) { return _mm_sub_ps(a, b); }
static inline lt_vf lt_vf_mul(lt_vf a, lt_vf b) { return _mm_mul_ps(a, b); }
static inline lt_vf lt_vf_div(lt_vf a, lt_vf b) { return _mm_div_ps(a, b); }
/* No FMA in SSE2: rounded twice, exactly like the scalar backend. */
static inline lt_vf lt_vf_fma(lt_vf a, lt_vf b, lt_vf c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
/* minps/maxps return the second operand when either is NaN or both are zero: a < b ? a : b. */
static inline lt_vf lt_vf_min(lt_vf a, lt_vf b) { return _mm_min_ps(a, b); }
static inline lt_vf lt_vf_max(lt_vf a, lt_vf b) { return _mm_max_ps(a, b); }
static inline lt_vf lt_vf_sqrt(lt_vf a) { return _mm_sqrt_ps(a); }
static inline lt_vf lt_vf_abs(lt_vf a) { return _mm_andnot_ps(lt_sse2_sign(), a); }
static inline lt_vf lt_vf_neg(lt_vf a) { return _mm_xor_ps(a, lt_sse2_sign()); }

/* The estimate is exact at the edges (±0 -> ±Inf, ±Inf -> ±0, and the flushes of denormal
 * inputs and results), where the Newton step would make 0 * Inf = NaN: keep it there. */
static inline __m128 lt_sse2_keep_estimate(__m128 x)
{
    __m128 inf = _mm_castsi128_ps(_mm_set1_epi32(0x7f800000));
    return _mm_or_ps(_mm_cmpeq_ps(x, _mm_setzero_ps()), _mm_cmpeq_ps(_mm_andnot_ps(lt_sse2_sign(), x), inf));
}
static inline lt_vf lt_vf_rcp(lt_vf a)
{
    __m128 x = _mm_rcp_ps(a);
    __m128 e = _mm_sub_ps(_mm_set1_ps(1.0f), _mm_mul_ps(a, x)); /* 1 - a*x */
    __m128 r = _mm_add_ps(x, _mm_mul_ps(x, e));                /* x + x*e */
    return lt_sse2_blend(lt_sse2_keep_estimate(x), x, r);
}
static inline lt_vf lt_vf_rsqrt(lt_vf a)
{
    __m128 y = _mm_rsqrt_ps(a);
    __m128 e = _mm_sub_ps(_mm_set1_ps(1.0f), _mm_mul_ps(_mm_mul_ps(a, y), y)); /* 1 - a*y*y */
    __m128 r = _mm_add_ps(y, _mm_mul_ps(_mm_mul_ps(_mm_set1_ps(0.5f), y), e));  /* y + y/2*e */
    return lt_sse2_blend(lt_sse2_keep_estimate(y), y, r);
}

/* floor without SSE4.1: |a| < 2^23 goes through a truncating conversion, corrected by one
 * where that rounded up; the sign of a is kept so floor(-0) = -0. Larger |a|, Inf and NaN are
 * integers (or NaN) already and pass through. */
static inline lt_vf lt_vf_floor(lt_vf a)
{
    __m128 small = _mm_cmplt_ps(lt_vf_abs(a), _mm_set1_ps(8388608.0f));
    __m128 t = _mm_cvtepi32_ps(_mm_cvttps_epi32(a));
    t = _mm_sub_ps(t, _mm_and_ps(_mm_cmpgt_ps(t, a), _mm_set1_ps(1.0f)));
    t = _mm_or_ps(t, _mm_and_ps(a, lt_sse2_sign()));
    return lt_sse2_blend(small, t, a);
}

/* float compares -> masks */
static inline lt_vi lt_vf_eq(lt_vf a, lt_vf b) { return _mm_castps_si128(_mm_cmpeq_ps(a, b)); }
static inline lt_vi lt_vf_ne(lt_vf a, lt_vf b) { return _mm_castps_si128(_mm_cmpneq_ps(a, b)); }
static inline lt_vi lt_vf_lt(lt_vf a, lt_vf b) { return _mm_castps_si128(_mm_cmplt_ps(a, b)); }
static inline lt_vi lt_vf_le(lt_vf a, lt_vf b) { return _mm_castps_si128(_mm_cmple_ps(a, b)); }
static inline lt_vi lt_vf_gt(lt_vf a, lt_vf b) { return _mm_castps_si128(_mm_cmpgt_ps(a, b)); }
static inline lt_vi lt_vf_ge(lt_vf a, lt_vf b) { return _mm_castps_si128(_mm_cmpge_ps(a, b)); }

/* select: m ? a : b, lane by lane */
static inline lt_vf lt_vf_select(lt_vi m, lt_vf a, lt_vf b) { return lt_sse2_blend(_mm_castsi128_ps(m), a, b); }
static inline lt_vi lt_vi_select(lt_vi m, lt_vi a, lt_vi b) { return lt_sse2_blendi(m, a, b); }

/* bitwise */
static inline lt_vi lt_vi_and(lt_vi a, lt_vi b) { return _mm_and_si128(a, b); }
static inline lt_vi lt_vi_or(lt_vi a, lt_vi b) { return _mm_or_si128(a, b); }
static inline lt_vi lt_vi_xor(lt_vi a, lt_vi b) { return _mm_xor_si128(a, b); }
static inline lt_vi lt_vi_andnot(lt_vi a, lt_vi b) { return _mm_andnot_si128(a, b); } /* ~a & b */
static inline lt_vi lt_vf_as_vi(lt_vf a) { return _mm_castps_si128(a); }
static inline lt_vf lt_vi_as_vf(lt_vi a) { return _mm_castsi128_ps(a); }

/* int arithmetic (wrapping) */
static inline lt_vi lt_vi_add(lt_vi a, lt_vi b) { return _mm_add_epi32(a, b); }
static inline lt_vi lt_vi_sub(lt_vi a, lt_vi b) { return _mm_sub_epi32(a, b); }
/* pmulld is SSE4.1: two 32x32->64 multiplies of the even and odd lanes, low halves kept. */
static inline lt_vi lt_vi_mullo(lt_vi a, lt_vi b)
{
    __m128i even = _mm_mul_epu32(a, b);
    __m128i odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), _mm_srli_epi64(b, 32));
    return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                              _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
}
static inline lt_vi lt_vi_min(lt_vi a, lt_vi b) { return lt_sse2_blendi(_mm_cmplt_epi32(a, b), a, b); }
static inline lt_vi lt_vi_max(lt_vi a, lt_vi b) { return lt_sse2_blendi(_mm_cmpgt_epi32(a, b), a, b); }
static inline lt_vi lt_vi_eq(lt_vi a, lt_vi b) { return _mm_cmpeq_epi32(a, b); }
static inline lt_vi lt_vi_gt(lt_vi a, lt_vi b) { return _mm_cmpgt_epi32(a, b); }
static inline lt_vi lt_vi_lt(lt_vi a, lt_vi b) { return _mm_cmplt_epi32(a, b); }
/* The count goes in a register so a run-time n works; a constant n still folds to pslld imm. */
static inline lt_vi lt_vi_sll(lt_vi a, int n) { return _mm_sll_epi32(a, _mm_cvtsi32_si128(n)); }
static inline lt_vi lt_vi_srl(lt_vi a, int n) { return _mm_srl_epi32(a, _mm_cvtsi32_si128(n)); }
static inline lt_vi lt_vi_sra(lt_vi a, int n) { return _mm_sra_epi32(a, _mm_cvtsi32_si128(n)); }

/* Per-lane counts: no variable shift before AVX2, so five conditional steps (16, 8, 4, 2, 1) on
 * the bits of n, written out so every shift has an immediate count. */
static inline __m128i lt_sse2_bit(__m128i n, int b) { return _mm_cmpeq_epi32(_mm_and_si128(n, _mm_set1_epi32(b)), _mm_set1_epi32(b)); }
#define LT_SSE2_VSTEP(op, a, n, b) a = lt_sse2_blendi(lt_sse2_bit(n, b), op(a, b), a)
static inline lt_vi lt_vi_sllv(lt_vi a, lt_vi n)
{
    LT_SSE2_VSTEP(_mm_slli_epi32, a, n, 16); LT_SSE2_VSTEP(_mm_slli_epi32, a, n, 8);
    LT_SSE2_VSTEP(_mm_slli_epi32, a, n, 4); LT_SSE2_VSTEP(_mm_slli_epi32, a, n, 2);
    LT_SSE2_VSTEP(_mm_slli_epi32, a, n, 1);
    return a;
}
static inline lt_vi lt_vi_srav(lt_vi a, lt_vi n)
{
    LT_SSE2_VSTEP(_mm_srai_epi32, a, n, 16); LT_SSE2_VSTEP(_mm_srai_epi32, a, n, 8);
    LT_SSE2_VSTEP(_mm_srai_epi32, a, n, 4); LT_SSE2_VSTEP(_mm_srai_epi32, a, n, 2);
    LT_SSE2_VSTEP(_mm_srai_epi32, a, n, 1);
    return a;
}
#undef LT_SSE2_VSTEP
/* clz by binary search: where the top b bits are zero, count b and shift them out */
#define LT_SSE2_CLZSTEP(a, cnt, b)                                                   \
    do {                                                                             \
        __m128i z_ = _mm_cmpeq_epi32(_mm_srli_epi32(a, 32 - (b)), _mm_setzero_si128()); \
        cnt = _mm_add_epi32(cnt, _mm_and_si128(z_, _mm_set1_epi32(b)));              \
        a = lt_sse2_blendi(z_, _mm_slli_epi32(a, b), a);                             \
    } while (0)
static inline lt_vi lt_vi_clz(lt_vi a)
{
    __m128i n = _mm_setzero_si128();
    LT_SSE2_CLZSTEP(a, n, 16); LT_SSE2_CLZSTEP(a, n, 8); LT_SSE2_CLZSTEP(a, n, 4);
    LT_SSE2_CLZSTEP(a, n, 2); LT_SSE2_CLZSTEP(a, n, 1);
    return _mm_sub_epi32(n, _mm_cmpeq_epi32(a, _mm_setzero_si128())); /* a = 0 now only for 0: 31 + 1 */
}
#undef LT_SSE2_CLZSTEP
/* pmuldq is SSE4.1: pmuludq on the even and odd lanes, the unsigned product corrected to the
 * signed one (minus b 2^32 when a < 0, minus a 2^32 when b < 0), then the rounding add and a
 * logical 64-bit shift (its low 32 bits equal the arithmetic shift's for n <= 32). */
static inline lt_vi lt_vi_mulshr(lt_vi a, lt_vi b, int n)
{
    __m128i corr = _mm_add_epi32(_mm_and_si128(_mm_srai_epi32(a, 31), b), _mm_and_si128(_mm_srai_epi32(b, 31), a));
    __m128i hi = _mm_set_epi32(-1, 0, -1, 0), rnd = _mm_set1_epi64x((long long)1 << (n - 1));
    __m128i cnt = _mm_cvtsi32_si128(n);
    __m128i even = _mm_sub_epi64(_mm_mul_epu32(a, b), _mm_slli_epi64(corr, 32));
    __m128i odd = _mm_sub_epi64(_mm_mul_epu32(_mm_srli_epi64(a, 32), _mm_srli_epi64(b, 32)), _mm_and_si128(corr, hi));
    even = _mm_srl_epi64(_mm_add_epi64(even, rnd), cnt);
    odd = _mm_srl_epi64(_mm_add_epi64(odd, rnd), cnt);
    return _mm_or_si128(_mm_andnot_si128(hi, even), _mm_slli_epi64(odd, 32));
}

/* conversions: cvttps2dq / cvtps2dq give 0x80000000 for NaN and out-of-range, as simd.h says */
static inline lt_vf lt_vi_to_vf(lt_vi a) { return _mm_cvtepi32_ps(a); }
static inline lt_vi lt_vf_to_vi(lt_vf a) { return _mm_cvttps_epi32(a); }
static inline lt_vi lt_vf_round_vi(lt_vf a) { return _mm_cvtps_epi32(a); }

/* movemask: bit i = sign bit of lane i */
static inline int lt_vi_movemask(lt_vi m) { return _mm_movemask_ps(_mm_castsi128_ps(m)); }

/* gather: no hardware gather before AVX2, so lane by lane */
static inline __attribute__((always_inline)) lt_vf lt_vf_gather(const float *base, lt_vi idx)
{
    int32_t i[4];
    lt_vi_storeu(i, idx);
    return _mm_setr_ps(base[i[0]], base[i[1]], base[i[2]], base[i[3]]);
}
static inline __attribute__((always_inline)) lt_vi lt_vi_gather(const int32_t *base, lt_vi idx)
{
    int32_t i[4];
    lt_vi_storeu(i, idx);
    return _mm_setr_epi32(base[i[0]], base[i[1]], base[i[2]], base[i[3]]);
}
/* four consecutive words per lane: four loads and a 4x4 transpose */
static inline __attribute__((always_inline)) void lt_vi_gather4(const int32_t *base, lt_vi idx, lt_vi out[4])
{
    int32_t i[4];
    lt_vi_storeu(i, idx);
    __m128i r0 = _mm_loadu_si128((const __m128i *)(base + i[0])), r1 = _mm_loadu_si128((const __m128i *)(base + i[1]));
    __m128i r2 = _mm_loadu_si128((const __m128i *)(base + i[2])), r3 = _mm_loadu_si128((const __m128i *)(base + i[3]));
    __m128i t0 = _mm_unpacklo_epi32(r0, r1), t1 = _mm_unpackhi_epi32(r0, r1);
    __m128i t2 = _mm_unpacklo_epi32(r2, r3), t3 = _mm_unpackhi_epi32(r2, r3);
    out[0] = _mm_unpacklo_epi64(t0, t2);
    out[1] = _mm_unpackhi_epi64(t0, t2);
    out[2] = _mm_unpacklo_epi64(t1, t3);
    out[3] = _mm_unpackhi_epi64(t1, t3);
}
static inline lt_vf lt_vf_gather_mask(const float *base, lt_vi idx, lt_vi m)
{
    int32_t i[4];
    float t[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    int bits = _mm_movemask_ps(_mm_castsi128_ps(m));
    lt_vi_storeu(i, idx);
    for (int k = 0; k < 4; k++)
        if (bits & (1 << k)) t[k] = base[i[k]];
    return _mm_loadu_ps(t);
}

/* horizontal: (0+2, 1+3), then (0+2)+(1+3), the order of simd_scalar.h */
static inline float lt_vf_hsum(lt_vf a)
{
    __m128 s = _mm_add_ps(a, _mm_movehl_ps(a, a));
    s = _mm_add_ss(s, _mm_shuffle_ps(s, s, _MM_SHUFFLE(1, 1, 1, 1)));
    return _mm_cvtss_f32(s);
}

#endif
