/* platform/simd_avx2.h: 8 lanes of AVX2 with FMA (compiled with -mavx2 -mfma, run only where
 * CPUID and XGETBV say so). fma is fused, gathers and masked loads/stores are the hardware
 * ones. Semantics are those of platform/simd.h; simd_scalar.h is the reference. */
#ifndef LT_PLATFORM_SIMD_AVX2_H
#define LT_PLATFORM_SIMD_AVX2_H

#include <immintrin.h>
#include <stdint.h>

#define LT_W 8
#define LT_SIMD_NAME "avx2"
#define LT_SIMD_ALIGN 32

typedef __m256 lt_vf;
typedef __m256i lt_vi;

static inline __m256 lt_avx2_sign(void) { return _mm256_castsi256_ps(_mm256_set1_epi32(INT32_MIN)); }

/* load / store */
static inline lt_vf lt_vf_load(const float *p) { return _mm256_load_ps(p); }
static inline lt_vf lt_vf_loadu(const float *p) { return _mm256_loadu_ps(p); }
static inline void lt_vf_store(float *p, lt_vf a) { _mm256_store_ps(p, a); }
static inline void lt_vf_storeu(float *p, lt_vf a) { _mm256_storeu_ps(p, a); }
static inline lt_vi lt_vi_load(const int32_t *p) { return _mm256_load_si256((const __m256i *)(const void *)p); }
static inline lt_vi lt_vi_loadu(const int32_t *p) { return _mm256_loadu_si256((const __m256i *)(const void *)p); }
static inline void lt_vi_store(int32_t *p, lt_vi a) { _mm256_store_si256((__m256i *)(void *)p, a); }
static inline void lt_vi_storeu(int32_t *p, lt_vi a) { _mm256_storeu_si256((__m256i *)(void *)p, a); }
/* vmaskmov/vpmaskmov: lanes that are off (sign bit clear) are neither read nor written and
 * never fault, so they may lie past the end of a buffer. */
static inline lt_vf lt_vf_load_mask(const float *p, lt_vi m) { return _mm256_maskload_ps(p, m); }
static inline void lt_vf_store_mask(float *p, lt_vi m, lt_vf a) { _mm256_maskstore_ps(p, m, a); }
static inline lt_vi lt_vi_load_mask(const int32_t *p, lt_vi m) { return _mm256_maskload_epi32((const int *)p, m); }
static inline void lt_vi_store_mask(int32_t *p, lt_vi m, lt_vi a) { _mm256_maskstore_epi32((int *)p, m, a); }

/* construction */
static inline lt_vf lt_vf_set1(float x) { return _mm256_set1_ps(x); }
static inline lt_vf lt_vf_zero(void) { return _mm256_setzero_ps(); }
static inline lt_vf lt_vf_iota(void) { return _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f); }
static inline lt_vi lt_vi_set1(int32_t x) { return _mm256_set1_epi32(x); }
static inline lt_vi lt_vi_zero(void) { return _mm256_setzero_si256(); }
static inline lt_vi lt_vi_iota(void) { return _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7); }
static inline float lt_vf_lane(lt_vf a, int i)
{
    float t[8];
    _mm256_storeu_ps(t, a);
    return t[i];
}
static inline int32_t lt_vi_lane(lt_vi a, int i)
{
    int32_t t[8];
    lt_vi_storeu(t, a);
    return t[i];
}

/* float arithmetic */
static inline lt_vf lt_vf_add(lt_vf a, lt_vf b) { return _mm256_add_ps(a, b); }
static inline lt_vf lt_vf_sub(lt_vf a, lt_vf b) { return _mm256_sub_ps(a, b); }
static inline lt_vf lt_vf_mul(lt_vf a, lt_vf b) { return _mm256_mul_ps(a, b); }
static inline lt_vf lt_vf_div(lt_vf a, lt_vf b) { return _mm256_div_ps(a, b); }
static inline lt_vf lt_vf_fma(lt_vf a, lt_vf b, lt_vf c) { return _mm256_fmadd_ps(a, b, c); } /* fused */
/* vminps/vmaxps return the second operand when either is NaN or both are zero: a < b ? a : b. */
static inline lt_vf lt_vf_min(lt_vf a, lt_vf b) { return _mm256_min_ps(a, b); }
static inline lt_vf lt_vf_max(lt_vf a, lt_vf b) { return _mm256_max_ps(a, b); }
static inline lt_vf lt_vf_sqrt(lt_vf a) { return _mm256_sqrt_ps(a); }
static inline lt_vf lt_vf_abs(lt_vf a) { return _mm256_andnot_ps(lt_avx2_sign(), a); }
static inline lt_vf lt_vf_neg(lt_vf a) { return _mm256_xor_ps(a, lt_avx2_sign()); }

/* The estimate is exact at the edges (±0 -> ±Inf, ±Inf -> ±0, and the flushes of denormal
 * inputs and results), where the Newton step would make 0 * Inf = NaN: keep it there. */
static inline __m256 lt_avx2_keep_estimate(__m256 x)
{
    __m256 inf = _mm256_castsi256_ps(_mm256_set1_epi32(0x7f800000));
    return _mm256_or_ps(_mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_EQ_OQ),
                        _mm256_cmp_ps(_mm256_andnot_ps(lt_avx2_sign(), x), inf, _CMP_EQ_OQ));
}
static inline lt_vf lt_vf_rcp(lt_vf a)
{
    __m256 x = _mm256_rcp_ps(a);
    __m256 e = _mm256_fnmadd_ps(a, x, _mm256_set1_ps(1.0f)); /* 1 - a*x, one rounding */
    __m256 r = _mm256_fmadd_ps(x, e, x);                     /* x + x*e */
    return _mm256_blendv_ps(r, x, lt_avx2_keep_estimate(x));
}
static inline lt_vf lt_vf_rsqrt(lt_vf a)
{
    __m256 y = _mm256_rsqrt_ps(a);
    __m256 ay = _mm256_mul_ps(a, y);
    __m256 e = _mm256_fnmadd_ps(ay, y, _mm256_set1_ps(1.0f));             /* 1 - a*y*y */
    __m256 r = _mm256_fmadd_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), y), e, y); /* y + y/2*e */
    return _mm256_blendv_ps(r, y, lt_avx2_keep_estimate(y));
}
static inline lt_vf lt_vf_floor(lt_vf a) { return _mm256_floor_ps(a); }

/* float compares -> masks: ordered and quiet, except ne (unordered: true for NaN) */
static inline lt_vi lt_vf_eq(lt_vf a, lt_vf b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_EQ_OQ)); }
static inline lt_vi lt_vf_ne(lt_vf a, lt_vf b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_NEQ_UQ)); }
static inline lt_vi lt_vf_lt(lt_vf a, lt_vf b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_LT_OQ)); }
static inline lt_vi lt_vf_le(lt_vf a, lt_vf b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_LE_OQ)); }
static inline lt_vi lt_vf_gt(lt_vf a, lt_vf b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_GT_OQ)); }
static inline lt_vi lt_vf_ge(lt_vf a, lt_vf b) { return _mm256_castps_si256(_mm256_cmp_ps(a, b, _CMP_GE_OQ)); }

/* select: m ? a : b, lane by lane (blendv reads the sign bit) */
static inline lt_vf lt_vf_select(lt_vi m, lt_vf a, lt_vf b) { return _mm256_blendv_ps(b, a, _mm256_castsi256_ps(m)); }
static inline lt_vi lt_vi_select(lt_vi m, lt_vi a, lt_vi b) { return _mm256_blendv_epi8(b, a, m); }

/* bitwise */
static inline lt_vi lt_vi_and(lt_vi a, lt_vi b) { return _mm256_and_si256(a, b); }
static inline lt_vi lt_vi_or(lt_vi a, lt_vi b) { return _mm256_or_si256(a, b); }
static inline lt_vi lt_vi_xor(lt_vi a, lt_vi b) { return _mm256_xor_si256(a, b); }
static inline lt_vi lt_vi_andnot(lt_vi a, lt_vi b) { return _mm256_andnot_si256(a, b); } /* ~a & b */
static inline lt_vi lt_vf_as_vi(lt_vf a) { return _mm256_castps_si256(a); }
static inline lt_vf lt_vi_as_vf(lt_vi a) { return _mm256_castsi256_ps(a); }

/* int arithmetic (wrapping) */
static inline lt_vi lt_vi_add(lt_vi a, lt_vi b) { return _mm256_add_epi32(a, b); }
static inline lt_vi lt_vi_sub(lt_vi a, lt_vi b) { return _mm256_sub_epi32(a, b); }
static inline lt_vi lt_vi_mullo(lt_vi a, lt_vi b) { return _mm256_mullo_epi32(a, b); }
static inline lt_vi lt_vi_min(lt_vi a, lt_vi b) { return _mm256_min_epi32(a, b); }
static inline lt_vi lt_vi_max(lt_vi a, lt_vi b) { return _mm256_max_epi32(a, b); }
static inline lt_vi lt_vi_eq(lt_vi a, lt_vi b) { return _mm256_cmpeq_epi32(a, b); }
static inline lt_vi lt_vi_gt(lt_vi a, lt_vi b) { return _mm256_cmpgt_epi32(a, b); }
static inline lt_vi lt_vi_lt(lt_vi a, lt_vi b) { return _mm256_cmpgt_epi32(b, a); }
/* The count goes in a register so a run-time n works; a constant n still folds to vpslld imm. */
static inline lt_vi lt_vi_sll(lt_vi a, int n) { return _mm256_sll_epi32(a, _mm_cvtsi32_si128(n)); }
static inline lt_vi lt_vi_srl(lt_vi a, int n) { return _mm256_srl_epi32(a, _mm_cvtsi32_si128(n)); }
static inline lt_vi lt_vi_sra(lt_vi a, int n) { return _mm256_sra_epi32(a, _mm_cvtsi32_si128(n)); }

/* per-lane counts: vpsllvd / vpsravd (counts 0..31 here) */
static inline lt_vi lt_vi_sllv(lt_vi a, lt_vi n) { return _mm256_sllv_epi32(a, n); }
static inline lt_vi lt_vi_srav(lt_vi a, lt_vi n) { return _mm256_srav_epi32(a, n); }
/* no vplzcntd before AVX-512: binary search, where the top b bits are zero count b and shift
 * them out (written out so every shift has an immediate count) */
#define LT_AVX2_CLZSTEP(a, cnt, b)                                                         \
    do {                                                                                   \
        __m256i z_ = _mm256_cmpeq_epi32(_mm256_srli_epi32(a, 32 - (b)), _mm256_setzero_si256()); \
        cnt = _mm256_add_epi32(cnt, _mm256_and_si256(z_, _mm256_set1_epi32(b)));           \
        a = _mm256_blendv_epi8(a, _mm256_slli_epi32(a, b), z_);                            \
    } while (0)
static inline lt_vi lt_vi_clz(lt_vi a)
{
    __m256i n = _mm256_setzero_si256();
    LT_AVX2_CLZSTEP(a, n, 16); LT_AVX2_CLZSTEP(a, n, 8); LT_AVX2_CLZSTEP(a, n, 4);
    LT_AVX2_CLZSTEP(a, n, 2); LT_AVX2_CLZSTEP(a, n, 1);
    return _mm256_sub_epi32(n, _mm256_cmpeq_epi32(a, _mm256_setzero_si256())); /* a = 0 now only for 0 */
}
#undef LT_AVX2_CLZSTEP
/* vpmuldq on the even and odd lanes, the rounding add, a logical 64-bit shift (its low 32 bits
 * equal the arithmetic shift's for n <= 32), the low halves merged back */
static inline lt_vi lt_vi_mulshr(lt_vi a, lt_vi b, int n)
{
    __m256i rnd = _mm256_set1_epi64x((long long)1 << (n - 1));
    __m128i cnt = _mm_cvtsi32_si128(n);
    __m256i even = _mm256_mul_epi32(a, b);
    __m256i odd = _mm256_mul_epi32(_mm256_srli_epi64(a, 32), _mm256_srli_epi64(b, 32));
    even = _mm256_srl_epi64(_mm256_add_epi64(even, rnd), cnt);
    odd = _mm256_srl_epi64(_mm256_add_epi64(odd, rnd), cnt);
    return _mm256_blend_epi32(even, _mm256_slli_epi64(odd, 32), 0xaa);
}

/* conversions: vcvttps2dq / vcvtps2dq give 0x80000000 for NaN and out-of-range */
static inline lt_vf lt_vi_to_vf(lt_vi a) { return _mm256_cvtepi32_ps(a); }
static inline lt_vi lt_vf_to_vi(lt_vf a) { return _mm256_cvttps_epi32(a); }
static inline lt_vi lt_vf_round_vi(lt_vf a) { return _mm256_cvtps_epi32(a); }

/* movemask: bit i = sign bit of lane i */
static inline int lt_vi_movemask(lt_vi m) { return _mm256_movemask_ps(_mm256_castsi256_ps(m)); }

/* gather. The hardware gathers (vgatherdps / vpgatherdd) are slower than eight scalar loads on
 * the CPUs measured here (AMD Zen-class: a gather from L1 4.0-4.9 ns per 8 lanes, eight loads
 * 2.9 ns; whole si-u16 frames: docs/simd.md), so the default is the loads, which give the same
 * bits; -DLT_AVX2_HW_GATHER=1 builds the hardware form to measure it again. The masked form
 * stays the hardware one: it must read no memory for lanes that are off. */
#ifndef LT_AVX2_HW_GATHER
#define LT_AVX2_HW_GATHER 0
#endif
#if LT_AVX2_HW_GATHER
static inline lt_vf lt_vf_gather(const float *base, lt_vi idx) { return _mm256_i32gather_ps(base, idx, 4); }
static inline lt_vi lt_vi_gather(const int32_t *base, lt_vi idx)
{
    return _mm256_i32gather_epi32((const int *)base, idx, 4);
}
#else
static inline lt_vi lt_vi_gather(const int32_t *base, lt_vi idx)
{
    __m128i lo = _mm256_castsi256_si128(idx), hi = _mm256_extracti128_si256(idx, 1);
    /* two indices per 64-bit extract: the low half sign-extended by the cast, the high by the shift */
    long long a = _mm_cvtsi128_si64(lo), b = _mm_extract_epi64(lo, 1);
    long long c = _mm_cvtsi128_si64(hi), d = _mm_extract_epi64(hi, 1);
    return _mm256_setr_epi32(base[(int32_t)a], base[a >> 32], base[(int32_t)b], base[b >> 32], base[(int32_t)c],
                             base[c >> 32], base[(int32_t)d], base[d >> 32]);
}
static inline lt_vf lt_vf_gather(const float *base, lt_vi idx)
{
    return _mm256_castsi256_ps(lt_vi_gather((const int32_t *)base, idx));
}
#endif
/* four consecutive words per lane: eight 16-byte loads paired into 256-bit rows (lanes i and
 * i + 4) and a 4x4 transpose in each half */
static inline void lt_vi_gather4(const int32_t *base, lt_vi idx, lt_vi out[4])
{
    int32_t i[8];
    _mm256_storeu_si256((__m256i *)i, idx);
#define LT_AVX2_ROW(a, b)                                                                                     \
    _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)(base + i[a]))),          \
                            _mm_loadu_si128((const __m128i *)(base + i[b])), 1)
    __m256i r0 = LT_AVX2_ROW(0, 4), r1 = LT_AVX2_ROW(1, 5), r2 = LT_AVX2_ROW(2, 6), r3 = LT_AVX2_ROW(3, 7);
#undef LT_AVX2_ROW
    __m256i t0 = _mm256_unpacklo_epi32(r0, r1), t1 = _mm256_unpackhi_epi32(r0, r1);
    __m256i t2 = _mm256_unpacklo_epi32(r2, r3), t3 = _mm256_unpackhi_epi32(r2, r3);
    out[0] = _mm256_unpacklo_epi64(t0, t2);
    out[1] = _mm256_unpackhi_epi64(t0, t2);
    out[2] = _mm256_unpacklo_epi64(t1, t3);
    out[3] = _mm256_unpackhi_epi64(t1, t3);
}
static inline lt_vf lt_vf_gather_mask(const float *base, lt_vi idx, lt_vi m)
{
    return _mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, idx, _mm256_castsi256_ps(m), 4);
}

/* horizontal: lane i + lane i+4, then i + i+2, then 0 + 1: the order of simd_scalar.h */
static inline float lt_vf_hsum(lt_vf a)
{
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    s = _mm_add_ss(s, _mm_shuffle_ps(s, s, _MM_SHUFFLE(1, 1, 1, 1)));
    return _mm_cvtss_f32(s);
}

#endif
