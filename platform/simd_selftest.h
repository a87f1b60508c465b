/* platform/simd_selftest.h: every op of platform/simd.h applied across plain arrays, once per
 * compiled backend, so a test (tests/core/test_simd.c) or a self-check (`lutra cpu`) can run
 * a backend against the scalar reference element by element. Arrays hold any number n of
 * elements unless stated; a partial last vector is padded with zeros and its extra lanes are
 * not written back. Masks are int32 lanes of all ones or zero. */
#ifndef LT_PLATFORM_SIMD_SELFTEST_H
#define LT_PLATFORM_SIMD_SELFTEST_H

#include <stdint.h>

#include "platform/simd_backend.h"

/* The widest backend: enough lanes for any per-vector array below. */
#define LT_SIMD_MAX_W 8

/* float inputs, float results: out[i] = op(a[i], b[i], c[i]); m is the mask for SELECT */
typedef enum lt_simd_st_fop {
    LT_ST_F_ADD, LT_ST_F_SUB, LT_ST_F_MUL, LT_ST_F_DIV, LT_ST_F_FMA, /* fma(a, b, c) */
    LT_ST_F_MIN, LT_ST_F_MAX, LT_ST_F_SQRT, LT_ST_F_RCP, LT_ST_F_RSQRT,
    LT_ST_F_ABS, LT_ST_F_NEG, LT_ST_F_FLOOR,
    LT_ST_F_CLAMP,  /* clamp(a, lo = b, hi = c) */
    LT_ST_F_LERP,   /* lerp(a, b, t = c) */
    LT_ST_F_SELECT, /* m ? a : b */
    LT_ST_F_COUNT
} lt_simd_st_fop;

/* float inputs, int results: compares (masks), conversions, the bit cast */
typedef enum lt_simd_st_cop {
    LT_ST_C_EQ, LT_ST_C_NE, LT_ST_C_LT, LT_ST_C_LE, LT_ST_C_GT, LT_ST_C_GE,
    LT_ST_C_TO_VI, LT_ST_C_ROUND_VI, LT_ST_C_AS_VI,
    LT_ST_C_COUNT
} lt_simd_st_cop;

/* int inputs, int results; shifts use the count s (0..31). The _IMM shifts call the op with a
 * literal count (s must be 0, 1, 13 or 31) so the constant-count code path is covered too. */
typedef enum lt_simd_st_iop {
    LT_ST_I_ADD, LT_ST_I_SUB, LT_ST_I_MULLO, LT_ST_I_MIN, LT_ST_I_MAX,
    LT_ST_I_EQ, LT_ST_I_GT, LT_ST_I_LT,
    LT_ST_I_AND, LT_ST_I_OR, LT_ST_I_XOR, LT_ST_I_ANDNOT, LT_ST_I_SELECT, /* m ? a : b */
    LT_ST_I_SLL, LT_ST_I_SRL, LT_ST_I_SRA,
    LT_ST_I_SLL_IMM, LT_ST_I_SRL_IMM, LT_ST_I_SRA_IMM,
    LT_ST_I_MULSHR,             /* mulshr(a, b, n = s), s in 1..32 */
    LT_ST_I_SLLV, LT_ST_I_SRAV, /* a << b, a >> b (arithmetic) per lane, b in 0..31 */
    LT_ST_I_CLZ,                /* clz(a) */
    LT_ST_I_COUNT
} lt_simd_st_iop;

/* int inputs, float results */
typedef enum lt_simd_st_i2f {
    LT_ST_IF_TO_VF, LT_ST_IF_AS_VF,
    LT_ST_IF_COUNT
} lt_simd_st_i2f;

typedef struct lt_simd_selftest {
    const char *name; /* LT_SIMD_NAME of the backend */
    int lanes;        /* LT_W */
    int align;        /* LT_SIMD_ALIGN */
    void (*fop)(int op, const float *a, const float *b, const float *c, const int32_t *m, float *out, int n);
    void (*cop)(int op, const float *a, const float *b, int32_t *out, int n);
    void (*iop)(int op, const int32_t *a, const int32_t *b, const int32_t *m, int s, int32_t *out, int n);
    void (*i2f)(int op, const int32_t *a, float *out, int n);
    /* One vector of `lanes` elements at p: the masked load writes all lanes of out (0 where m
     * is off); the masked store writes p[i] = a[i] where m[i] is on and nothing else. */
    void (*load_mask)(const float *p, const int32_t *m, float *out);
    void (*store_mask)(float *p, const int32_t *m, const float *a);
    void (*load_mask_i)(const int32_t *p, const int32_t *m, int32_t *out);
    void (*store_mask_i)(int32_t *p, const int32_t *m, const int32_t *a);
    /* out[i] = base[idx[i]], or with m non-NULL m[i] ? base[idx[i]] : 0 (lt_vf_gather_mask).
     * n must be a multiple of `lanes` for the unmasked forms. */
    void (*gather)(const float *base, const int32_t *idx, const int32_t *m, float *out, int n);
    void (*gather_i)(const int32_t *base, const int32_t *idx, int32_t *out, int n);
    /* out[4 i + k] = base[idx[i] + k] (lt_vi_gather4); n a multiple of `lanes`. */
    void (*gather4)(const int32_t *base, const int32_t *idx, int32_t *out, int n);
    /* For each of nvec vectors of masks: out[3v] = movemask, out[3v+1] = any, out[3v+2] = all. */
    void (*movemask)(const int32_t *m, int32_t *out, int nvec);
    /* out[v] = hsum of a[v*lanes .. v*lanes+lanes). */
    void (*hsum)(const float *a, float *out, int nvec);
    /* Construction and lane access, lanes elements per block: fout = [iota | zero | set1(a[0])
     * | lane(i) of the aligned load of a | aligned store of it], iout likewise from ai. a and
     * ai hold lanes elements (any alignment: they are copied to aligned memory first). */
    void (*basic)(const float *a, const int32_t *ai, float *fout, int32_t *iout);
    /* For each vector v of `lanes` values: lt_vi_compress(a[v], m[v]) into out[v * lanes ..]. */
    void (*compress)(const int32_t *a, const int32_t *m, int32_t *out, int nvec);
} lt_simd_selftest;

/* One table per compiled backend (platform/simd_selftest.simd.c, LT_SIMD_FN). */
extern const lt_simd_selftest lt_simd_selftest_table_scalar, lt_simd_selftest_table_sse2,
    lt_simd_selftest_table_avx2, lt_simd_selftest_table_neon;

/* The table of a backend compiled into this build, NULL otherwise. Being compiled does not
 * mean the CPU can run it: check lt_simd_available() first. */
const lt_simd_selftest *lt_simd_selftest_get(lt_simd_backend b);

#endif
