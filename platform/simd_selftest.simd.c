/* platform/simd_selftest.simd.c: each op of platform/simd.h over arrays, compiled once per
 * backend; the table it exports is looked up by lt_simd_selftest_get (simd_selftest.c). */
#include "platform/simd_selftest.h"

#include <string.h>

#include "platform/simd.h"

/* Copies the k <= LT_W elements at src into a zero-padded vector-sized buffer. */
static const float *pad_f(const float *src, int k, float *tmp)
{
    if (k == LT_W) return src;
    memset(tmp, 0, sizeof(float) * LT_W);
    memcpy(tmp, src, sizeof(float) * (size_t)k);
    return tmp;
}
static const int32_t *pad_i(const int32_t *src, int k, int32_t *tmp)
{
    if (k == LT_W) return src;
    memset(tmp, 0, sizeof(int32_t) * LT_W);
    memcpy(tmp, src, sizeof(int32_t) * (size_t)k);
    return tmp;
}
static void out_f(float *dst, int k, lt_vf r)
{
    float t[LT_W];
    if (k == LT_W) {
        lt_vf_storeu(dst, r);
        return;
    }
    lt_vf_storeu(t, r);
    memcpy(dst, t, sizeof(float) * (size_t)k);
}
static void out_i(int32_t *dst, int k, lt_vi r)
{
    int32_t t[LT_W];
    if (k == LT_W) {
        lt_vi_storeu(dst, r);
        return;
    }
    lt_vi_storeu(t, r);
    memcpy(dst, t, sizeof(int32_t) * (size_t)k);
}

static lt_vf do_fop(int op, lt_vf a, lt_vf b, lt_vf c, lt_vi m)
{
    switch (op) {
    case LT_ST_F_ADD: return lt_vf_add(a, b);
    case LT_ST_F_SUB: return lt_vf_sub(a, b);
    case LT_ST_F_MUL: return lt_vf_mul(a, b);
    case LT_ST_F_DIV: return lt_vf_div(a, b);
    case LT_ST_F_FMA: return lt_vf_fma(a, b, c);
    case LT_ST_F_MIN: return lt_vf_min(a, b);
    case LT_ST_F_MAX: return lt_vf_max(a, b);
    case LT_ST_F_SQRT: return lt_vf_sqrt(a);
    case LT_ST_F_RCP: return lt_vf_rcp(a);
    case LT_ST_F_RSQRT: return lt_vf_rsqrt(a);
    case LT_ST_F_ABS: return lt_vf_abs(a);
    case LT_ST_F_NEG: return lt_vf_neg(a);
    case LT_ST_F_FLOOR: return lt_vf_floor(a);
    case LT_ST_F_CLAMP: return lt_vf_clamp(a, b, c);
    case LT_ST_F_LERP: return lt_vf_lerp(a, b, c);
    case LT_ST_F_SELECT: return lt_vf_select(m, a, b);
    default: return lt_vf_zero();
    }
}

static void st_fop(int op, const float *a, const float *b, const float *c, const int32_t *m, float *out, int n)
{
    float ta[LT_W], tb[LT_W], tc[LT_W];
    int32_t tm[LT_W];
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vf va = lt_vf_loadu(pad_f(a + i, k, ta));
        lt_vf vb = b ? lt_vf_loadu(pad_f(b + i, k, tb)) : lt_vf_zero();
        lt_vf vc = c ? lt_vf_loadu(pad_f(c + i, k, tc)) : lt_vf_zero();
        lt_vi vm = m ? lt_vi_loadu(pad_i(m + i, k, tm)) : lt_vi_zero();
        out_f(out + i, k, do_fop(op, va, vb, vc, vm));
    }
}

static lt_vi do_cop(int op, lt_vf a, lt_vf b)
{
    switch (op) {
    case LT_ST_C_EQ: return lt_vf_eq(a, b);
    case LT_ST_C_NE: return lt_vf_ne(a, b);
    case LT_ST_C_LT: return lt_vf_lt(a, b);
    case LT_ST_C_LE: return lt_vf_le(a, b);
    case LT_ST_C_GT: return lt_vf_gt(a, b);
    case LT_ST_C_GE: return lt_vf_ge(a, b);
    case LT_ST_C_TO_VI: return lt_vf_to_vi(a);
    case LT_ST_C_ROUND_VI: return lt_vf_round_vi(a);
    case LT_ST_C_AS_VI: return lt_vf_as_vi(a);
    default: return lt_vi_zero();
    }
}

static void st_cop(int op, const float *a, const float *b, int32_t *out, int n)
{
    float ta[LT_W], tb[LT_W];
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vf va = lt_vf_loadu(pad_f(a + i, k, ta));
        lt_vf vb = b ? lt_vf_loadu(pad_f(b + i, k, tb)) : lt_vf_zero();
        out_i(out + i, k, do_cop(op, va, vb));
    }
}

/* Shifts with a literal count, so constant folding picks the immediate forms. */
#define LT_ST_SHIFT_IMM(fn, a, s) \
    ((s) == 0 ? fn(a, 0) : (s) == 1 ? fn(a, 1) : (s) == 13 ? fn(a, 13) : fn(a, 31))

static lt_vi do_iop(int op, lt_vi a, lt_vi b, lt_vi m, int s)
{
    switch (op) {
    case LT_ST_I_ADD: return lt_vi_add(a, b);
    case LT_ST_I_SUB: return lt_vi_sub(a, b);
    case LT_ST_I_MULLO: return lt_vi_mullo(a, b);
    case LT_ST_I_MIN: return lt_vi_min(a, b);
    case LT_ST_I_MAX: return lt_vi_max(a, b);
    case LT_ST_I_EQ: return lt_vi_eq(a, b);
    case LT_ST_I_GT: return lt_vi_gt(a, b);
    case LT_ST_I_LT: return lt_vi_lt(a, b);
    case LT_ST_I_AND: return lt_vi_and(a, b);
    case LT_ST_I_OR: return lt_vi_or(a, b);
    case LT_ST_I_XOR: return lt_vi_xor(a, b);
    case LT_ST_I_ANDNOT: return lt_vi_andnot(a, b);
    case LT_ST_I_SELECT: return lt_vi_select(m, a, b);
    case LT_ST_I_SLL: return lt_vi_sll(a, s);
    case LT_ST_I_SRL: return lt_vi_srl(a, s);
    case LT_ST_I_SRA: return lt_vi_sra(a, s);
    case LT_ST_I_SLL_IMM: return LT_ST_SHIFT_IMM(lt_vi_sll, a, s);
    case LT_ST_I_SRL_IMM: return LT_ST_SHIFT_IMM(lt_vi_srl, a, s);
    case LT_ST_I_SRA_IMM: return LT_ST_SHIFT_IMM(lt_vi_sra, a, s);
    case LT_ST_I_MULSHR: return lt_vi_mulshr(a, b, s);
    case LT_ST_I_SLLV: return lt_vi_sllv(a, b);
    case LT_ST_I_SRAV: return lt_vi_srav(a, b);
    case LT_ST_I_CLZ: return lt_vi_clz(a);
    default: return lt_vi_zero();
    }
}

static void st_iop(int op, const int32_t *a, const int32_t *b, const int32_t *m, int s, int32_t *out, int n)
{
    int32_t ta[LT_W], tb[LT_W], tm[LT_W];
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi va = lt_vi_loadu(pad_i(a + i, k, ta));
        lt_vi vb = b ? lt_vi_loadu(pad_i(b + i, k, tb)) : lt_vi_zero();
        lt_vi vm = m ? lt_vi_loadu(pad_i(m + i, k, tm)) : lt_vi_zero();
        out_i(out + i, k, do_iop(op, va, vb, vm, s));
    }
}

static void st_i2f(int op, const int32_t *a, float *out, int n)
{
    int32_t ta[LT_W];
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi va = lt_vi_loadu(pad_i(a + i, k, ta));
        out_f(out + i, k, op == LT_ST_IF_AS_VF ? lt_vi_as_vf(va) : lt_vi_to_vf(va));
    }
}

static void st_load_mask(const float *p, const int32_t *m, float *out)
{
    lt_vf_storeu(out, lt_vf_load_mask(p, lt_vi_loadu(m)));
}
static void st_store_mask(float *p, const int32_t *m, const float *a)
{
    lt_vf_store_mask(p, lt_vi_loadu(m), lt_vf_loadu(a));
}
static void st_load_mask_i(const int32_t *p, const int32_t *m, int32_t *out)
{
    lt_vi_storeu(out, lt_vi_load_mask(p, lt_vi_loadu(m)));
}
static void st_store_mask_i(int32_t *p, const int32_t *m, const int32_t *a)
{
    lt_vi_store_mask(p, lt_vi_loadu(m), lt_vi_loadu(a));
}

static void st_gather(const float *base, const int32_t *idx, const int32_t *m, float *out, int n)
{
    int32_t ti[LT_W], tm[LT_W];
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi vi = lt_vi_loadu(pad_i(idx + i, k, ti));
        if (m)
            out_f(out + i, k, lt_vf_gather_mask(base, vi, lt_vi_loadu(pad_i(m + i, k, tm))));
        else if (k == LT_W)
            out_f(out + i, k, lt_vf_gather(base, vi));
        else /* a partial vector: the padding lanes must not be read */
            out_f(out + i, k, lt_vf_gather_mask(base, vi, lt_vi_lt(lt_vi_iota(), lt_vi_set1(k))));
    }
}

static void st_gather4(const int32_t *base, const int32_t *idx, int32_t *out, int n)
{
    int32_t t[4][LT_W];
    for (int i = 0; i + LT_W <= n; i += LT_W) {
        lt_vi o[4];
        lt_vi_gather4(base, lt_vi_loadu(idx + i), o);
        for (int k = 0; k < 4; k++) lt_vi_storeu(t[k], o[k]);
        for (int l = 0; l < LT_W; l++)
            for (int k = 0; k < 4; k++) out[4 * (i + l) + k] = t[k][l];
    }
}
static void st_gather_i(const int32_t *base, const int32_t *idx, int32_t *out, int n)
{
    for (int i = 0; i + LT_W <= n; i += LT_W) lt_vi_storeu(out + i, lt_vi_gather(base, lt_vi_loadu(idx + i)));
}

static void st_movemask(const int32_t *m, int32_t *out, int nvec)
{
    for (int v = 0; v < nvec; v++) {
        lt_vi x = lt_vi_loadu(m + v * LT_W);
        out[3 * v] = lt_vi_movemask(x);
        out[3 * v + 1] = lt_vi_any(x);
        out[3 * v + 2] = lt_vi_all(x);
    }
}

static void st_hsum(const float *a, float *out, int nvec)
{
    for (int v = 0; v < nvec; v++) out[v] = lt_vf_hsum(lt_vf_loadu(a + v * LT_W));
}

static void st_basic(const float *a, const int32_t *ai, float *fout, int32_t *iout)
{
    _Alignas(LT_SIMD_ALIGN) float fa[LT_W];
    _Alignas(LT_SIMD_ALIGN) float fs[LT_W];
    _Alignas(LT_SIMD_ALIGN) int32_t ia[LT_W];
    _Alignas(LT_SIMD_ALIGN) int32_t is[LT_W];
    memcpy(fa, a, sizeof fa);
    memcpy(ia, ai, sizeof ia);
    lt_vf vf = lt_vf_load(fa);
    lt_vi vi = lt_vi_load(ia);
    lt_vf_storeu(fout, lt_vf_iota());
    lt_vf_storeu(fout + LT_W, lt_vf_zero());
    lt_vf_storeu(fout + 2 * LT_W, lt_vf_set1(a[0]));
    lt_vi_storeu(iout, lt_vi_iota());
    lt_vi_storeu(iout + LT_W, lt_vi_zero());
    lt_vi_storeu(iout + 2 * LT_W, lt_vi_set1(ai[0]));
    for (int i = 0; i < LT_W; i++) {
        fout[3 * LT_W + i] = lt_vf_lane(vf, i);
        iout[3 * LT_W + i] = lt_vi_lane(vi, i);
    }
    lt_vf_store(fs, vf);
    lt_vi_store(is, vi);
    memcpy(fout + 4 * LT_W, fs, sizeof fs);
    memcpy(iout + 4 * LT_W, is, sizeof is);
}

static void st_compress(const int32_t *a, const int32_t *m, int32_t *out, int nvec)
{
    for (int v = 0; v < nvec; v++) lt_vi_storeu(out + v * LT_W, lt_vi_compress(lt_vi_loadu(a + v * LT_W), m[v]));
}

const lt_simd_selftest LT_SIMD_FN(lt_simd_selftest_table) = {
    LT_SIMD_NAME, LT_W, LT_SIMD_ALIGN,
    st_fop, st_cop, st_iop, st_i2f,
    st_load_mask, st_store_mask, st_load_mask_i, st_store_mask_i,
    st_gather, st_gather_i, st_gather4, st_movemask, st_hsum, st_basic, st_compress,
};
