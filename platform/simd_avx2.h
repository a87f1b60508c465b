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
/* The gathers, on every backend, are always inlined: gcc kept the scalar-load form out of line
 * in the si kernel, which then extracted the same eight indices again for each of its nine D
 * gathers (callgrind: the kernel 99.1 M -> 88.9 M instructions over three chart frames). */
#ifndef LT_AVX2_HW_GATHER
#define LT_AVX2_HW_GATHER 0
#endif
#if LT_AVX2_HW_GATHER
static inline __attribute__((always_inline)) lt_vf lt_vf_gather(const float *base, lt_vi idx) { return _mm256_i32gather_ps(base, idx, 4); }
static inline __attribute__((always_inline)) lt_vi lt_vi_gather(const int32_t *base, lt_vi idx)
{
    return _mm256_i32gather_epi32((const int *)base, idx, 4);
}
#else
static inline __attribute__((always_inline)) lt_vi lt_vi_gather(const int32_t *base, lt_vi idx)
{
    __m128i lo = _mm256_castsi256_si128(idx), hi = _mm256_extracti128_si256(idx, 1);
    /* two indices per 64-bit extract: the low half sign-extended by the cast, the high by the shift */
    long long a = _mm_cvtsi128_si64(lo), b = _mm_extract_epi64(lo, 1);
    long long c = _mm_cvtsi128_si64(hi), d = _mm_extract_epi64(hi, 1);
    return _mm256_setr_epi32(base[(int32_t)a], base[a >> 32], base[(int32_t)b], base[b >> 32], base[(int32_t)c],
                             base[c >> 32], base[(int32_t)d], base[d >> 32]);
}
static inline __attribute__((always_inline)) lt_vf lt_vf_gather(const float *base, lt_vi idx)
{
    return _mm256_castsi256_ps(lt_vi_gather((const int32_t *)base, idx));
}
#endif
/* four consecutive words per lane: eight 16-byte loads paired into 256-bit rows (lanes i and
 * i + 4) and a 4x4 transpose in each half */
static inline __attribute__((always_inline)) void lt_vi_gather4(const int32_t *base, lt_vi idx, lt_vi out[4])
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

/* lt_vi_compress: the lanes of mask (bit i = lane i) moved to the front, in order, by one
 * permute; the table holds each mask's source lanes as nibbles, lowest first (generated, and
 * checked against a loop by test_simd). */
#define LT_SIMD_HAVE_COMPRESS 1
static const uint32_t lt_avx2_compress_lut[256] = {
    0x00000000, 0x00000000, 0x00000001, 0x00000010, 0x00000002, 0x00000020, 0x00000021, 0x00000210,
    0x00000003, 0x00000030, 0x00000031, 0x00000310, 0x00000032, 0x00000320, 0x00000321, 0x00003210,
    0x00000004, 0x00000040, 0x00000041, 0x00000410, 0x00000042, 0x00000420, 0x00000421, 0x00004210,
    0x00000043, 0x00000430, 0x00000431, 0x00004310, 0x00000432, 0x00004320, 0x00004321, 0x00043210,
    0x00000005, 0x00000050, 0x00000051, 0x00000510, 0x00000052, 0x00000520, 0x00000521, 0x00005210,
    0x00000053, 0x00000530, 0x00000531, 0x00005310, 0x00000532, 0x00005320, 0x00005321, 0x00053210,
    0x00000054, 0x00000540, 0x00000541, 0x00005410, 0x00000542, 0x00005420, 0x00005421, 0x00054210,
    0x00000543, 0x00005430, 0x00005431, 0x00054310, 0x00005432, 0x00054320, 0x00054321, 0x00543210,
    0x00000006, 0x00000060, 0x00000061, 0x00000610, 0x00000062, 0x00000620, 0x00000621, 0x00006210,
    0x00000063, 0x00000630, 0x00000631, 0x00006310, 0x00000632, 0x00006320, 0x00006321, 0x00063210,
    0x00000064, 0x00000640, 0x00000641, 0x00006410, 0x00000642, 0x00006420, 0x00006421, 0x00064210,
    0x00000643, 0x00006430, 0x00006431, 0x00064310, 0x00006432, 0x00064320, 0x00064321, 0x00643210,
    0x00000065, 0x00000650, 0x00000651, 0x00006510, 0x00000652, 0x00006520, 0x00006521, 0x00065210,
    0x00000653, 0x00006530, 0x00006531, 0x00065310, 0x00006532, 0x00065320, 0x00065321, 0x00653210,
    0x00000654, 0x00006540, 0x00006541, 0x00065410, 0x00006542, 0x00065420, 0x00065421, 0x00654210,
    0x00006543, 0x00065430, 0x00065431, 0x00654310, 0x00065432, 0x00654320, 0x00654321, 0x06543210,
    0x00000007, 0x00000070, 0x00000071, 0x00000710, 0x00000072, 0x00000720, 0x00000721, 0x00007210,
    0x00000073, 0x00000730, 0x00000731, 0x00007310, 0x00000732, 0x00007320, 0x00007321, 0x00073210,
    0x00000074, 0x00000740, 0x00000741, 0x00007410, 0x00000742, 0x00007420, 0x00007421, 0x00074210,
    0x00000743, 0x00007430, 0x00007431, 0x00074310, 0x00007432, 0x00074320, 0x00074321, 0x00743210,
    0x00000075, 0x00000750, 0x00000751, 0x00007510, 0x00000752, 0x00007520, 0x00007521, 0x00075210,
    0x00000753, 0x00007530, 0x00007531, 0x00075310, 0x00007532, 0x00075320, 0x00075321, 0x00753210,
    0x00000754, 0x00007540, 0x00007541, 0x00075410, 0x00007542, 0x00075420, 0x00075421, 0x00754210,
    0x00007543, 0x00075430, 0x00075431, 0x00754310, 0x00075432, 0x00754320, 0x00754321, 0x07543210,
    0x00000076, 0x00000760, 0x00000761, 0x00007610, 0x00000762, 0x00007620, 0x00007621, 0x00076210,
    0x00000763, 0x00007630, 0x00007631, 0x00076310, 0x00007632, 0x00076320, 0x00076321, 0x00763210,
    0x00000764, 0x00007640, 0x00007641, 0x00076410, 0x00007642, 0x00076420, 0x00076421, 0x00764210,
    0x00007643, 0x00076430, 0x00076431, 0x00764310, 0x00076432, 0x00764320, 0x00764321, 0x07643210,
    0x00000765, 0x00007650, 0x00007651, 0x00076510, 0x00007652, 0x00076520, 0x00076521, 0x00765210,
    0x00007653, 0x00076530, 0x00076531, 0x00765310, 0x00076532, 0x00765320, 0x00765321, 0x07653210,
    0x00007654, 0x00076540, 0x00076541, 0x00765410, 0x00076542, 0x00765420, 0x00765421, 0x07654210,
    0x00076543, 0x00765430, 0x00765431, 0x07654310, 0x00765432, 0x07654320, 0x07654321, 0x76543210};
static inline lt_vi lt_vi_compress(lt_vi v, int mask)
{
    const __m256i nib = _mm256_srlv_epi32(_mm256_set1_epi32((int)lt_avx2_compress_lut[mask & 255]),
                                          _mm256_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28));
    return _mm256_permutevar8x32_epi32(v, _mm256_and_si256(nib, _mm256_set1_epi32(7)));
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
