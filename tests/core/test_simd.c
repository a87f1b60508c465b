/* The SIMD backends op by op. The scalar backend is checked against plain C written here (the
 * semantics of platform/simd.h spelled out again), and every other backend this machine can
 * run is checked against the scalar backend, bit for bit except where simd.h allows a
 * difference: fma fusion, rcp/rsqrt precision, NaN payloads of arithmetic results and the
 * armv7 NEON denormal flush. Inputs: ~10^5 random values of mixed magnitude (fixed seed) plus
 * every pair of a list of edge values. Hand-written answers for the edges run on every backend,
 * so a build with only the scalar backend still tests something. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "platform/simd_backend.h"
#include "platform/simd_selftest.h"

/* simd.h: rcp and rsqrt have relative error below 2^-21 on normal inputs with normal results. */
#define RCP_TOL 0x1p-21

#define N_RANDOM 100000
#define SHIFT_N 2048

/* ---------- bits and classification ---------- */

static uint32_t f2u(float f) { uint32_t u; memcpy(&u, &f, 4); return u; }
static float u2f(uint32_t u) { float f; memcpy(&f, &u, 4); return f; }
static int32_t u2i(uint32_t u) { int32_t i; memcpy(&i, &u, 4); return i; }
static uint32_t i2u(int32_t i) { return (uint32_t)i; }
static int is_denormal(float x) { return fpclassify(x) == FP_SUBNORMAL; }
/* Denormal, or so small that an intermediate (b - a in lerp) may be: where armv7 may flush. */
static int is_tiny(float x) { return x != 0.0f && fabsf(x) < 0x1p-120f; }
static float ftz(float x) { return is_denormal(x) ? copysignf(0.0f, x) : x; }
static int same_bits(float x, float y) { return f2u(x) == f2u(y); }
static int same_or_nan(float x, float y) { return (isnan(x) && isnan(y)) || same_bits(x, y); }
static int neg(double x) { return signbit(x) != 0; }

static int armv7_neon(lt_simd_backend b) { return b == LT_SIMD_NEON && strcmp(LT_ARCH, "armv7") == 0; }

/* ---------- random inputs (fixed seed) ---------- */

static uint64_t rng_state;
static uint32_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return (uint32_t)((z ^ (z >> 31)) >> 32);
}

static const float *edge_f(int *n);
static const int32_t *edge_i(int *n);

static float rand_float(void)
{
    uint32_t k = rnd() % 100;
    if (k < 30) return u2f(rnd()); /* any bit pattern: every exponent, some NaN, Inf, denormals */
    if (k < 60) {                  /* [-1, 1) scaled by 2^-20 .. 2^20 */
        float u = (float)(int32_t)rnd() * 0x1p-31f;
        return ldexpf(u, (int)(rnd() % 41) - 20);
    }
    if (k < 75) return (float)((int)(rnd() % 401) - 200) * 0.5f; /* integers and halves */
    if (k < 85) {                                               /* around 2^23, 2^24 and 2^31 */
        static const float around[] = {8388608.0f, 16777216.0f, 2147483648.0f, 4194304.0f};
        float base = around[rnd() % 4];
        float x = u2f(f2u(base) + (rnd() % 9) - 4);
        return (rnd() & 1) ? -x : x;
    }
    int n;
    const float *e = edge_f(&n);
    return e[rnd() % (uint32_t)n];
}

static int32_t rand_int(void)
{
    uint32_t k = rnd() % 100;
    if (k < 60) return u2i(rnd());
    if (k < 80) return (int32_t)(rnd() % 201) - 100;
    if (k < 90) return u2i(rnd() >> (rnd() % 32));
    int n;
    const int32_t *e = edge_i(&n);
    return e[rnd() % (uint32_t)n];
}

/* ---------- edge values ---------- */

static const float *edge_f(int *n)
{
    static float e[80];
    static int count;
    if (!count) {
        const float v[] = {
            0.0f, -0.0f, 1.0f, -1.0f, 0.5f, -0.5f, 1.5f, -1.5f, 2.5f, -2.5f, 3.5f, -3.5f,
            0.49999997f, -0.49999997f, 0.50000006f, 0.1f, 3.0f, -7.25f, 100.0f, 1e10f, -1e10f,
            1e-10f, 4.0f, 0.25f,
            8388607.5f, -8388607.5f, 8388608.0f, -8388608.0f, 8388609.0f, 4194304.5f, -4194304.5f,
            4194305.5f, 16777216.0f, 16777218.0f,
            2147483520.0f, -2147483520.0f, 2147483648.0f, -2147483648.0f, -2147483904.0f,
            2147483904.0f, 4294967296.0f, 1073741824.5f,
            FLT_MAX, -FLT_MAX, FLT_MIN, -FLT_MIN, 0x1.000002p-126f, 0x1p-149f, -0x1p-149f,
            0x1.fffffcp-127f, -0x1.fffffcp-127f, 0x1p-130f, -0x1p-140f,
            0x1p126f, 0x1.8p126f, -0x1p127f, 0x1p-125f, 0x1p-63f, 0x1p64f,
            INFINITY, -INFINITY,
        };
        const uint32_t nans[] = {0x7fc00000u, 0xffc00000u, 0x7fc12345u, 0xffc54321u, 0x7fffffffu, 0x7fc00001u};
        for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) e[count++] = v[i];
        for (size_t i = 0; i < sizeof nans / sizeof nans[0]; i++) e[count++] = u2f(nans[i]);
    }
    *n = count;
    return e;
}

static const int32_t *edge_i(int *n)
{
    static const int32_t e[] = {
        0, 1, -1, 2, -2, 3, 31, 32, -31, 100, INT32_MIN, INT32_MIN + 1, INT32_MAX, INT32_MAX - 1,
        0x55555555, -0x55555556 /* 0xaaaaaaaa */, 0x0000ffff, 0x00010000, -65536, 46341, -46341,
        0x7f800000, 0x7fc00000, INT32_MIN + 1 + 0x7f, -0x7fffffff, 16777217, 16777219, -16777217, 0x01000003,
        2147483584, 2147483520, 123456789, -987654321, 0x40000000, -0x40000000,
    };
    *n = (int)(sizeof e / sizeof e[0]);
    return e;
}

/* ---------- the inputs: random, then every pair of edge values ---------- */

static int n_all;
static float *fa, *fb, *fc;
static int32_t *ia, *ib, *mk;
static float *fout, *fexp;
static int32_t *iout, *iexp;

static int mask_of(uint32_t r) { return (r & 1) ? -1 : 0; }

static int setup(void **state)
{
    (void)state;
    int ne, nie;
    const float *e = edge_f(&ne);
    const int32_t *ie = edge_i(&nie);
    int pairs = ne * ne > nie * nie ? ne * ne : nie * nie;
    n_all = N_RANDOM + pairs;
    size_t n = (size_t)n_all;
    fa = calloc(n, 4); fb = calloc(n, 4); fc = calloc(n, 4);
    ia = calloc(n, 4); ib = calloc(n, 4); mk = calloc(n, 4);
    fout = calloc(n, 4); fexp = calloc(n, 4); iout = calloc(n, 4); iexp = calloc(n, 4);
    if (!fa || !fb || !fc || !ia || !ib || !mk || !fout || !fexp || !iout || !iexp) return -1;
    rng_state = 0x6c757472615f7369ull; /* fixed seed */
    for (int i = 0; i < N_RANDOM; i++) {
        float a = rand_float(), b = rand_float(), c = rand_float();
        uint32_t k = rnd() % 10;
        if (k == 0) b = a;
        else if (k == 1) b = -a;
        else if (k == 2) c = -(a * b); /* fma exposes the rounding of a*b */
        else if (k == 3) c = a;
        fa[i] = a; fb[i] = b; fc[i] = c;
        ia[i] = rand_int();
        ib[i] = (rnd() % 10 == 0) ? ia[i] : rand_int();
        mk[i] = mask_of(rnd());
    }
    for (int i = 0; i < pairs; i++) {
        int x = i % ne, y = (i / ne) % ne;
        fa[N_RANDOM + i] = e[x];
        fb[N_RANDOM + i] = e[y];
        fc[N_RANDOM + i] = e[(x * 7 + y * 3) % ne];
        ia[N_RANDOM + i] = ie[i % nie];
        ib[N_RANDOM + i] = ie[(i / nie) % nie];
        mk[N_RANDOM + i] = mask_of((uint32_t)(x + y));
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(fa); free(fb); free(fc); free(ia); free(ib); free(mk);
    free(fout); free(fexp); free(iout); free(iexp);
    return 0;
}

/* Backends this machine runs; always at least scalar. */
static int backends(lt_simd_backend *out)
{
    int n = 0;
    for (int b = 0; b < LT_SIMD_COUNT; b++)
        if (lt_simd_available((lt_simd_backend)b)) {
            assert_non_null(lt_simd_selftest_get((lt_simd_backend)b));
            out[n++] = (lt_simd_backend)b;
        }
    assert_true(n >= 1);
    assert_int_equal(out[0], LT_SIMD_SCALAR);
    return n;
}

/* ---------- plain C reference: the semantics of simd.h ---------- */

static int32_t cmask(int c) { return c ? -1 : 0; }
static float ref_min(float a, float b) { return a < b ? a : b; }
static float ref_max(float a, float b) { return a > b ? a : b; }
static int32_t ref_trunc(float f)
{
    if (!(f >= -2147483648.0f && f < 2147483648.0f)) return INT32_MIN;
    return (int32_t)f;
}
static int32_t ref_round(float f)
{
    if (!(f >= -2147483648.0f && f < 2147483648.0f)) return INT32_MIN;
    return (int32_t)nearbyintf(f);
}

static float ref_f(int op, float a, float b, float c, int32_t m)
{
    switch (op) {
    case LT_ST_F_ADD: return a + b;
    case LT_ST_F_SUB: return a - b;
    case LT_ST_F_MUL: return a * b;
    case LT_ST_F_DIV: return a / b;
    case LT_ST_F_FMA: return a * b + c; /* -ffp-contract=off: rounded twice, like scalar */
    case LT_ST_F_MIN: return ref_min(a, b);
    case LT_ST_F_MAX: return ref_max(a, b);
    case LT_ST_F_SQRT: return sqrtf(a);
    case LT_ST_F_RCP: return 1.0f / a;
    case LT_ST_F_RSQRT: return 1.0f / sqrtf(a);
    case LT_ST_F_ABS: return u2f(f2u(a) & 0x7fffffffu);
    case LT_ST_F_NEG: return u2f(f2u(a) ^ 0x80000000u);
    case LT_ST_F_FLOOR: return floorf(a);
    case LT_ST_F_CLAMP: return ref_min(ref_max(a, b), c);
    case LT_ST_F_LERP: return c * (b - a) + a;
    case LT_ST_F_SELECT: return m ? a : b;
    default: return 0.0f;
    }
}

static int32_t ref_c(int op, float a, float b)
{
    switch (op) {
    case LT_ST_C_EQ: return cmask(a == b);
    case LT_ST_C_NE: return cmask(a != b);
    case LT_ST_C_LT: return cmask(a < b);
    case LT_ST_C_LE: return cmask(a <= b);
    case LT_ST_C_GT: return cmask(a > b);
    case LT_ST_C_GE: return cmask(a >= b);
    case LT_ST_C_TO_VI: return ref_trunc(a);
    case LT_ST_C_ROUND_VI: return ref_round(a);
    case LT_ST_C_AS_VI: return u2i(f2u(a));
    default: return 0;
    }
}

static int32_t ref_sra(int32_t a, int s) { return a < 0 ? u2i(~(~i2u(a) >> s)) : u2i(i2u(a) >> s); }
/* plain int64: low 32 bits of floor((a b + 2^(n-1)) / 2^n) */
static int32_t ref_mulshr(int32_t a, int32_t b, int n)
{
    int64_t p = (int64_t)a * b + ((int64_t)1 << (n - 1));
    int64_t q = p >= 0 ? p >> n : ~(~p >> n);
    return u2i((uint32_t)(uint64_t)q);
}
static int32_t ref_clz(uint32_t x)
{
    int32_t n = 0;
    for (uint32_t bit = 0x80000000u; bit && !(x & bit); bit >>= 1) n++;
    return n;
}

static int32_t ref_i(int op, int32_t a, int32_t b, int32_t m, int s)
{
    switch (op) {
    case LT_ST_I_ADD: return u2i(i2u(a) + i2u(b));
    case LT_ST_I_SUB: return u2i(i2u(a) - i2u(b));
    case LT_ST_I_MULLO: return u2i(i2u(a) * i2u(b));
    case LT_ST_I_MIN: return a < b ? a : b;
    case LT_ST_I_MAX: return a > b ? a : b;
    case LT_ST_I_EQ: return cmask(a == b);
    case LT_ST_I_GT: return cmask(a > b);
    case LT_ST_I_LT: return cmask(a < b);
    case LT_ST_I_AND: return a & b;
    case LT_ST_I_OR: return a | b;
    case LT_ST_I_XOR: return a ^ b;
    case LT_ST_I_ANDNOT: return ~a & b;
    case LT_ST_I_SELECT: return m ? a : b;
    case LT_ST_I_SLL: case LT_ST_I_SLL_IMM: return u2i(i2u(a) << s);
    case LT_ST_I_SRL: case LT_ST_I_SRL_IMM: return u2i(i2u(a) >> s);
    case LT_ST_I_SRA: case LT_ST_I_SRA_IMM: return ref_sra(a, s);
    case LT_ST_I_MULSHR: return ref_mulshr(a, b, s);
    case LT_ST_I_SLLV: return u2i(i2u(a) << b);
    case LT_ST_I_SRAV: return ref_sra(a, b);
    case LT_ST_I_CLZ: return ref_clz(i2u(a));
    default: return 0;
    }
}

static const char *const fop_names[LT_ST_F_COUNT] = {
    "add", "sub", "mul", "div", "fma", "min", "max", "sqrt", "rcp", "rsqrt", "abs", "neg", "floor",
    "clamp", "lerp", "select"};
static const char *const cop_names[LT_ST_C_COUNT] = {"eq", "ne", "lt", "le", "gt", "ge", "to_vi", "round_vi", "as_vi"};
static const char *const iop_names[LT_ST_I_COUNT] = {
    "add", "sub", "mullo", "min", "max", "eq", "gt", "lt", "and", "or", "xor", "andnot", "select",
    "sll", "srl", "sra", "sll(imm)", "srl(imm)", "sra(imm)", "mulshr", "sllv", "srav", "clz"};

/* Ops whose result is a pure selection or bit operation: exact to the bit, NaN payload too. */
static int fop_bitexact(int op)
{
    return op == LT_ST_F_MIN || op == LT_ST_F_MAX || op == LT_ST_F_ABS || op == LT_ST_F_NEG ||
           op == LT_ST_F_CLAMP || op == LT_ST_F_SELECT;
}
/* Ops that armv7 NEON computes in flush-to-zero vector arithmetic (div and sqrt go through
 * VFP there, abs/neg/select are integer ops: those must stay exact). */
static int fop_may_flush(int op)
{
    return op != LT_ST_F_DIV && op != LT_ST_F_SQRT && op != LT_ST_F_ABS && op != LT_ST_F_NEG &&
           op != LT_ST_F_SELECT;
}

/* ---------- allowed differences ---------- */

static double ulp_of(double x)
{
    int e;
    if (x == 0.0 || !isfinite(x)) return 0x1p-149;
    frexp(x, &e); /* x = f * 2^e, 0.5 <= |f| < 1: the float ulp is 2^(e-24), at least 2^-149 */
    return e - 24 < -149 ? 0x1p-149 : ldexp(1.0, e - 24);
}

/* fma: the unfused scalar result, the correctly rounded fused one (libm fmaf), or within
 * 1 ulp of the exact a*b + c plus the rounding of the unfused product. */
static int fma_ok(float a, float b, float c, float r)
{
    float unfused = a * b + c;
    float fused = fmaf(a, b, c);
    if (same_or_nan(r, unfused) || same_or_nan(r, fused)) return 1;
    if (isnan(r) || !isfinite(r) || !isfinite(fused)) return 0;
    double exact = (double)a * (double)b + (double)c;
    double prod_err = fabs((double)(a * b) - (double)a * (double)b);
    return fabs((double)r - exact) <= ulp_of(exact) + prod_err;
}

static double max_rel_err[LT_SIMD_COUNT][2];

/* rcp/rsqrt: exact edges; on normal inputs with normal results a relative error < RCP_TOL;
 * on denormal inputs or results either the hardware flush (±0, ±Inf) or that precision. */
static int approx_ok(lt_simd_backend be, int op, float a, float r)
{
    double exact;
    if (isnan(a)) return isnan(r);
    /* the x86 and NEON estimates may read a denormal input as zero of its sign */
    if (is_denormal(a) && approx_ok(be, op, ftz(a), r)) return 1;
    if (op == LT_ST_F_RCP) {
        if (a == 0.0f) return isinf(r) && neg(r) == neg(a);
        if (isinf(a)) return r == 0.0f && neg(r) == neg(a);
        exact = 1.0 / (double)a;
    } else {
        if (a == 0.0f) return isinf(r) && neg(r) == neg(a); /* rsqrt(-0) = -Inf */
        if (a < 0.0f) return isnan(r);
        if (isinf(a)) return r == 0.0f && !neg(r);
        exact = 1.0 / sqrt((double)a);
    }
    if (isnan(r) || neg(r) != neg(exact)) return 0;
    double err = fabs((double)r - exact) / fabs(exact);
    double m = fabs(exact);
    if (fpclassify(a) == FP_NORMAL && m >= 0x1p-125 && m <= 0x1p127) {
        double *worst = &max_rel_err[be][op == LT_ST_F_RSQRT];
        if (err > *worst) *worst = err;
        return err < RCP_TOL;
    }
    /* denormal results (or inputs): the flush to 0 or Inf, or the same precision */
    return r == 0.0f || isinf(r) || err < RCP_TOL || fabs((double)r - exact) <= 0x1p-148;
}

static int accept_f(lt_simd_backend be, int op, float a, float b, float c, int32_t m, float r, float want)
{
    if (fop_bitexact(op) ? same_bits(r, want) : same_or_nan(r, want)) return 1;
    if (be == LT_SIMD_SCALAR) return 0; /* the reference itself: no allowance */
    if (op == LT_ST_F_FMA && fma_ok(a, b, c, r)) return 1;
    if (op == LT_ST_F_LERP && fma_ok(c, b - a, a, r)) return 1;
    if ((op == LT_ST_F_RCP || op == LT_ST_F_RSQRT) && approx_ok(be, op, a, r)) return 1;
    if (armv7_neon(be) && fop_may_flush(op) && (is_tiny(a) || is_tiny(b) || is_tiny(c) || is_tiny(want))) {
        float xa = ftz(a), xb = ftz(b), xc = ftz(c), xr = ftz(r), xw = ftz(ref_f(op, xa, xb, xc, m));
        if (same_or_nan(xr, xw)) return 1;
        /* the flush looks at the result before rounding: one that rounds up to ±FLT_MIN is 0 */
        if (xr == 0.0f && (fabsf(xw) == FLT_MIN || fabsf(want) == FLT_MIN) && neg(xr) == neg(want)) return 1;
        if (op == LT_ST_F_FMA && fma_ok(xa, xb, xc, xr)) return 1;
        if (op == LT_ST_F_LERP && fma_ok(xc, ftz(xb - xa), xa, xr)) return 1;
        if ((op == LT_ST_F_RCP || op == LT_ST_F_RSQRT) && approx_ok(be, op, xa, xr)) return 1;
    }
    return 0;
}

#define MAX_REPORT 6

/* ---------- element-wise ops ---------- */

static void test_float_ops(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), total_bad = 0;
    const lt_simd_selftest *sc = lt_simd_selftest_get(LT_SIMD_SCALAR);
    for (int op = 0; op < LT_ST_F_COUNT; op++) {
        /* expected: plain C for scalar, the scalar backend for the rest */
        sc->fop(op, fa, fb, fc, mk, fexp, n_all);
        for (int k = 0; k < nb; k++) {
            const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
            int bad = 0;
            memset(fout, 0x5a, sizeof(float) * (size_t)n_all);
            t->fop(op, fa, fb, fc, mk, fout, n_all);
            for (int i = 0; i < n_all; i++) {
                float want = bs[k] == LT_SIMD_SCALAR ? ref_f(op, fa[i], fb[i], fc[i], mk[i]) : fexp[i];
                if (accept_f(bs[k], op, fa[i], fb[i], fc[i], mk[i], fout[i], want)) continue;
                if (bad++ < MAX_REPORT)
                    print_message("%s %s(%a [%08x], %a, %a, m=%d) = %a [%08x], want %a [%08x]\n", t->name,
                                  fop_names[op], (double)fa[i], f2u(fa[i]), (double)fb[i], (double)fc[i],
                                  mk[i], (double)fout[i], f2u(fout[i]), (double)want, f2u(want));
            }
            if (bad) print_message("%s %s: %d of %d lanes differ\n", t->name, fop_names[op], bad, n_all);
            total_bad += bad;
        }
    }
    for (int k = 1; k < nb; k++)
        print_message("%s: worst relative error rcp %.3g (2^%.2f), rsqrt %.3g (2^%.2f)\n", lt_simd_name(bs[k]),
                      max_rel_err[bs[k]][0], log2(max_rel_err[bs[k]][0] + 1e-300), max_rel_err[bs[k]][1],
                      log2(max_rel_err[bs[k]][1] + 1e-300));
    assert_int_equal(total_bad, 0);
}

static int accept_c(lt_simd_backend be, int op, float a, float b, int32_t r, int32_t want)
{
    if (r == want) return 1;
    if (armv7_neon(be) && op <= LT_ST_C_GE && (is_denormal(a) || is_denormal(b)))
        return r == ref_c(op, ftz(a), ftz(b));
    return 0;
}

static void test_compare_convert_ops(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), total_bad = 0;
    const lt_simd_selftest *sc = lt_simd_selftest_get(LT_SIMD_SCALAR);
    for (int op = 0; op < LT_ST_C_COUNT; op++) {
        sc->cop(op, fa, fb, iexp, n_all);
        for (int k = 0; k < nb; k++) {
            const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
            int bad = 0;
            t->cop(op, fa, fb, iout, n_all);
            for (int i = 0; i < n_all; i++) {
                int32_t want = bs[k] == LT_SIMD_SCALAR ? ref_c(op, fa[i], fb[i]) : iexp[i];
                if (accept_c(bs[k], op, fa[i], fb[i], iout[i], want)) continue;
                if (bad++ < MAX_REPORT)
                    print_message("%s %s(%a [%08x], %a) = %d, want %d\n", t->name, cop_names[op], (double)fa[i],
                                  f2u(fa[i]), (double)fb[i], iout[i], want);
            }
            if (bad) print_message("%s %s: %d of %d lanes differ\n", t->name, cop_names[op], bad, n_all);
            total_bad += bad;
        }
    }
    assert_int_equal(total_bad, 0);
}

static int run_iop(lt_simd_backend be, const lt_simd_selftest *t, int op, int s, int n)
{
    int bad = 0;
    lt_simd_selftest_get(LT_SIMD_SCALAR)->iop(op, ia, ib, mk, s, iexp, n);
    t->iop(op, ia, ib, mk, s, iout, n);
    for (int i = 0; i < n; i++) {
        int32_t want = be == LT_SIMD_SCALAR ? ref_i(op, ia[i], ib[i], mk[i], s) : iexp[i];
        if (iout[i] == want) continue;
        if (bad++ < MAX_REPORT)
            print_message("%s %s(%d, %d, m=%d, s=%d) = %d, want %d\n", t->name, iop_names[op], ia[i], ib[i], mk[i],
                          s, iout[i], want);
    }
    if (bad) print_message("%s %s (s=%d): %d of %d lanes differ\n", t->name, iop_names[op], s, bad, n);
    return bad;
}

static void test_int_ops(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        for (int op = 0; op < LT_ST_I_SLL; op++) bad += run_iop(bs[k], t, op, 0, n_all);
        /* shifts: every count on random values, then the edge values at the end of the arrays */
        for (int s = 0; s < 32; s++)
            for (int op = LT_ST_I_SLL; op <= LT_ST_I_SRA; op++) bad += run_iop(bs[k], t, op, s, SHIFT_N);
        static const int imm[] = {0, 1, 13, 31};
        for (int j = 0; j < 4; j++)
            for (int op = LT_ST_I_SLL_IMM; op <= LT_ST_I_SRA_IMM; op++) bad += run_iop(bs[k], t, op, imm[j], n_all);
    }
    assert_int_equal(bad, 0);
}

/* the widening multiply for every n on the random values and all edge pairs (INT32_MIN^2 too);
 * the per-lane shifts with counts b & 31; clz on random values of every magnitude and the edges */
static void test_mulshr_var_shift_clz(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    int32_t *keep = malloc(sizeof(int32_t) * (size_t)n_all);
    assert_non_null(keep);
    memcpy(keep, ib, sizeof(int32_t) * (size_t)n_all);
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        for (int n = 1; n <= 32; n++) bad += run_iop(bs[k], t, LT_ST_I_MULSHR, n, n_all);
        bad += run_iop(bs[k], t, LT_ST_I_CLZ, 0, n_all);
        for (int i = 0; i < n_all; i++) ib[i] &= 31;
        bad += run_iop(bs[k], t, LT_ST_I_SLLV, 0, n_all) + run_iop(bs[k], t, LT_ST_I_SRAV, 0, n_all);
        memcpy(ib, keep, sizeof(int32_t) * (size_t)n_all);
    }
    free(keep);
    assert_int_equal(bad, 0);
}

static void test_shift_edges(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), nie, bad = 0;
    const int32_t *e = edge_i(&nie);
    int32_t a[64], out[64];
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        for (int s = 0; s < 32; s++)
            for (int op = LT_ST_I_SLL; op <= LT_ST_I_SRA; op++) {
                memcpy(a, e, sizeof(int32_t) * (size_t)nie);
                t->iop(op, a, NULL, NULL, s, out, nie);
                for (int i = 0; i < nie; i++)
                    if (out[i] != ref_i(op, a[i], 0, 0, s) && bad++ < MAX_REPORT)
                        print_message("%s %s(%d, %d) = %d, want %d\n", t->name, iop_names[op], a[i], s, out[i],
                                      ref_i(op, a[i], 0, 0, s));
            }
    }
    assert_int_equal(bad, 0);
}

static void test_int_to_float_ops(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        for (int op = 0; op < LT_ST_IF_COUNT; op++) {
            lt_simd_selftest_get(LT_SIMD_SCALAR)->i2f(op, ia, fexp, n_all);
            t->i2f(op, ia, fout, n_all);
            for (int i = 0; i < n_all; i++) {
                float want = bs[k] != LT_SIMD_SCALAR ? fexp[i]
                             : op == LT_ST_IF_AS_VF ? u2f(i2u(ia[i])) : (float)ia[i];
                if (same_bits(fout[i], want)) continue;
                if (bad++ < MAX_REPORT)
                    print_message("%s %s(%d) = %a [%08x], want %a\n", t->name, op ? "as_vf" : "to_vf", ia[i],
                                  (double)fout[i], f2u(fout[i]), (double)want);
            }
        }
    }
    assert_int_equal(bad, 0);
}

/* ---------- hand-written answers on every backend ---------- */

static int kat_bad;
static void kat_f(const lt_simd_selftest *t, int op, float a, float b, float c, int32_t m, float want)
{
    float r;
    t->fop(op, &a, &b, &c, &m, &r, 1);
    int ok = isnan(want) ? isnan(r) : same_bits(r, want);
    if (!ok && kat_bad++ < 20)
        print_message("%s %s(%a, %a, %a) = %a, want %a\n", t->name, fop_names[op], (double)a, (double)b, (double)c,
                      (double)r, (double)want);
}
static void kat_c(const lt_simd_selftest *t, int op, float a, float b, int32_t want)
{
    int32_t r;
    t->cop(op, &a, &b, &r, 1);
    if (r != want && kat_bad++ < 20)
        print_message("%s %s(%a, %a) = %d, want %d\n", t->name, cop_names[op], (double)a, (double)b, r, want);
}
static void kat_i(const lt_simd_selftest *t, int op, int32_t a, int32_t b, int s, int32_t want)
{
    int32_t r, m = -1;
    t->iop(op, &a, &b, &m, s, &r, 1);
    if (r != want && kat_bad++ < 20)
        print_message("%s %s(%d, %d, s=%d) = %d, want %d\n", t->name, iop_names[op], a, b, s, r, want);
}

static void test_known_answers(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs);
    const float nan = u2f(0x7fc00000u), inf = INFINITY;
    kat_bad = 0;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        /* round to nearest even; NaN and out of range give INT32_MIN */
        const float rin[] = {0.5f, 1.5f, 2.5f, -0.5f, -1.5f, -2.5f, 0.49999997f, 8388607.5f, -8388607.5f,
                             4194304.5f, 2147483520.0f, -2147483648.0f, 2147483648.0f, -2147483904.0f, 1e10f,
                             nan, inf, -inf, -0.0f};
        const int32_t rout[] = {0, 2, 2, 0, -2, -2, 0, 8388608, -8388608, 4194304, 2147483520, INT32_MIN,
                                INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN, 0};
        for (size_t i = 0; i < sizeof rin / sizeof rin[0]; i++) kat_c(t, LT_ST_C_ROUND_VI, rin[i], 0, rout[i]);
        const float tin[] = {1.9f, -1.9f, -0.5f, 2147483520.0f, -2147483520.0f, 2147483648.0f, -2147483904.0f,
                             nan, -inf, 8388607.5f};
        const int32_t tout[] = {1, -1, 0, 2147483520, -2147483520, INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN, 8388607};
        for (size_t i = 0; i < sizeof tin / sizeof tin[0]; i++) kat_c(t, LT_ST_C_TO_VI, tin[i], 0, tout[i]);
        /* compares with NaN are false, except ne */
        kat_c(t, LT_ST_C_NE, nan, nan, -1);
        kat_c(t, LT_ST_C_EQ, nan, nan, 0);
        kat_c(t, LT_ST_C_LT, nan, 1.0f, 0);
        kat_c(t, LT_ST_C_GE, 1.0f, nan, 0);
        kat_c(t, LT_ST_C_EQ, 0.0f, -0.0f, -1);
        kat_c(t, LT_ST_C_LE, -inf, -FLT_MAX, -1);
        /* min/max: x86 semantics, the second operand when either is NaN or both are zero */
        kat_f(t, LT_ST_F_MIN, nan, 1.0f, 0, 0, 1.0f);
        kat_f(t, LT_ST_F_MIN, 1.0f, nan, 0, 0, nan);
        kat_f(t, LT_ST_F_MAX, nan, 1.0f, 0, 0, 1.0f);
        kat_f(t, LT_ST_F_MAX, 1.0f, nan, 0, 0, nan);
        kat_f(t, LT_ST_F_MIN, 0.0f, -0.0f, 0, 0, -0.0f);
        kat_f(t, LT_ST_F_MIN, -0.0f, 0.0f, 0, 0, 0.0f);
        kat_f(t, LT_ST_F_MAX, 0.0f, -0.0f, 0, 0, -0.0f);
        kat_f(t, LT_ST_F_CLAMP, nan, 0.0f, 1.0f, 0, 0.0f); /* so clamp maps NaN to lo */
        kat_f(t, LT_ST_F_CLAMP, 5.0f, 0.0f, 1.0f, 0, 1.0f);
        kat_f(t, LT_ST_F_CLAMP, -inf, 0.0f, 1.0f, 0, 0.0f);
        kat_f(t, LT_ST_F_CLAMP, 0.25f, 0.0f, 1.0f, 0, 0.25f);
        kat_f(t, LT_ST_F_LERP, 1.0f, 3.0f, 0.5f, 0, 2.0f);
        kat_f(t, LT_ST_F_LERP, 1.0f, 3.0f, 0.0f, 0, 1.0f);
        kat_f(t, LT_ST_F_LERP, 1.0f, 3.0f, 1.0f, 0, 3.0f);
        /* floor keeps -0 and rounds down */
        kat_f(t, LT_ST_F_FLOOR, -0.0f, 0, 0, 0, -0.0f);
        kat_f(t, LT_ST_F_FLOOR, -0.5f, 0, 0, 0, -1.0f);
        kat_f(t, LT_ST_F_FLOOR, 0.5f, 0, 0, 0, 0.0f);
        kat_f(t, LT_ST_F_FLOOR, -3.0f, 0, 0, 0, -3.0f);
        kat_f(t, LT_ST_F_FLOOR, 8388607.5f, 0, 0, 0, 8388607.0f);
        kat_f(t, LT_ST_F_FLOOR, -8388607.5f, 0, 0, 0, -8388608.0f);
        kat_f(t, LT_ST_F_FLOOR, 1e10f, 0, 0, 0, 1e10f);
        kat_f(t, LT_ST_F_FLOOR, -inf, 0, 0, 0, -inf);
        kat_f(t, LT_ST_F_FLOOR, nan, 0, 0, 0, nan);
        if (!armv7_neon(bs[k])) kat_f(t, LT_ST_F_FLOOR, -0x1p-149f, 0, 0, 0, -1.0f);
        /* reciprocal edges */
        kat_f(t, LT_ST_F_RCP, 0.0f, 0, 0, 0, inf);
        kat_f(t, LT_ST_F_RCP, -0.0f, 0, 0, 0, -inf);
        kat_f(t, LT_ST_F_RCP, inf, 0, 0, 0, 0.0f);
        kat_f(t, LT_ST_F_RCP, -inf, 0, 0, 0, -0.0f);
        kat_f(t, LT_ST_F_RCP, nan, 0, 0, 0, nan);
        kat_f(t, LT_ST_F_RSQRT, 0.0f, 0, 0, 0, inf);
        kat_f(t, LT_ST_F_RSQRT, -0.0f, 0, 0, 0, -inf);
        kat_f(t, LT_ST_F_RSQRT, inf, 0, 0, 0, 0.0f);
        kat_f(t, LT_ST_F_RSQRT, -1.0f, 0, 0, 0, nan);
        kat_f(t, LT_ST_F_RSQRT, -inf, 0, 0, 0, nan);
        kat_f(t, LT_ST_F_RSQRT, nan, 0, 0, 0, nan);
        /* IEEE sqrt and div */
        kat_f(t, LT_ST_F_SQRT, -0.0f, 0, 0, 0, -0.0f);
        kat_f(t, LT_ST_F_SQRT, -1.0f, 0, 0, 0, nan);
        kat_f(t, LT_ST_F_SQRT, 2.0f, 0, 0, 0, 1.41421354f);
        kat_f(t, LT_ST_F_SQRT, inf, 0, 0, 0, inf);
        kat_f(t, LT_ST_F_DIV, 1.0f, 0.0f, 0, 0, inf);
        kat_f(t, LT_ST_F_DIV, -1.0f, 0.0f, 0, 0, -inf);
        kat_f(t, LT_ST_F_DIV, 0.0f, 0.0f, 0, 0, nan);
        kat_f(t, LT_ST_F_DIV, 1.0f, 3.0f, 0, 0, 0.333333343f);
        kat_f(t, LT_ST_F_ABS, -0.0f, 0, 0, 0, 0.0f);
        kat_f(t, LT_ST_F_NEG, 0.0f, 0, 0, 0, -0.0f);
        kat_f(t, LT_ST_F_ADD, inf, -inf, 0, 0, nan);
        kat_f(t, LT_ST_F_FMA, 2.0f, 3.0f, 4.0f, 0, 10.0f);
        /* int arithmetic wraps; shifts */
        kat_i(t, LT_ST_I_MULLO, INT32_MAX, 2, 0, -2);
        kat_i(t, LT_ST_I_MULLO, 65536, 65536, 0, 0);
        kat_i(t, LT_ST_I_MULLO, -1, -1, 0, 1);
        kat_i(t, LT_ST_I_MULLO, 46341, 46341, 0, -2147479015);
        kat_i(t, LT_ST_I_MULLO, -7, 3, 0, -21);
        kat_i(t, LT_ST_I_ADD, INT32_MAX, 1, 0, INT32_MIN);
        kat_i(t, LT_ST_I_SUB, INT32_MIN, 1, 0, INT32_MAX);
        kat_i(t, LT_ST_I_MIN, INT32_MIN, INT32_MAX, 0, INT32_MIN);
        kat_i(t, LT_ST_I_MAX, INT32_MIN, -1, 0, -1);
        kat_i(t, LT_ST_I_ANDNOT, 0x0f0f, 0xffff, 0, 0xf0f0);
        kat_i(t, LT_ST_I_GT, 0, INT32_MIN, 0, -1);
        kat_i(t, LT_ST_I_LT, 0, INT32_MIN, 0, 0);
        kat_i(t, LT_ST_I_SRA, INT32_MIN, 0, 31, -1);
        kat_i(t, LT_ST_I_SRL, INT32_MIN, 0, 31, 1);
        kat_i(t, LT_ST_I_SLL, 1, 0, 31, INT32_MIN);
        kat_i(t, LT_ST_I_SRA, -5, 0, 1, -3);
        kat_i(t, LT_ST_I_SRL, -1, 0, 0, -1);
        kat_i(t, LT_ST_I_SRA_IMM, -5, 0, 1, -3);
        kat_i(t, LT_ST_I_SRL_IMM, -1, 0, 31, 1);
        kat_i(t, LT_ST_I_MULSHR, INT32_MIN, INT32_MIN, 32, 1 << 30);
        kat_i(t, LT_ST_I_MULSHR, INT32_MIN, INT32_MIN, 31, INT32_MIN); /* 2^31 wraps */
        kat_i(t, LT_ST_I_MULSHR, INT32_MAX, INT32_MIN, 32, -(1 << 30) + 1); /* -2^62 + 2^31 */
        kat_i(t, LT_ST_I_MULSHR, -3, 1, 1, -1); /* -1.5 rounds half up */
        kat_i(t, LT_ST_I_MULSHR, 3, 1, 1, 2);
        kat_i(t, LT_ST_I_MULSHR, -1, 1, 32, 0);
        kat_i(t, LT_ST_I_MULSHR, 1 << 30, 1 << 30, 30, 1 << 30);
        kat_i(t, LT_ST_I_SLLV, 3, 30, 0, INT32_MIN + (1 << 30));
        kat_i(t, LT_ST_I_SRAV, INT32_MIN, 31, 0, -1);
        kat_i(t, LT_ST_I_SRAV, -5, 1, 0, -3);
        kat_i(t, LT_ST_I_CLZ, 0, 0, 0, 32);
        kat_i(t, LT_ST_I_CLZ, 1, 0, 0, 31);
        kat_i(t, LT_ST_I_CLZ, -1, 0, 0, 0);
        kat_i(t, LT_ST_I_CLZ, 0x00010000, 0, 0, 15);
        /* int -> float rounds to nearest even */
        {
            const int32_t in[] = {16777217, 16777219, INT32_MAX, INT32_MIN, -16777217, 0};
            const float want[] = {16777216.0f, 16777220.0f, 2147483648.0f, -2147483648.0f, -16777216.0f, 0.0f};
            float r[6];
            t->i2f(LT_ST_IF_TO_VF, in, r, 6);
            for (int i = 0; i < 6; i++)
                if (!same_bits(r[i], want[i]) && kat_bad++ < 20)
                    print_message("%s to_vf(%d) = %a\n", t->name, in[i], (double)r[i]);
        }
        /* hsum order: lane i + lane i + n/2, halving; a sequential sum gives 1 here */
        {
            float v[LT_SIMD_MAX_W] = {1e8f, 1.0f, -1e8f, 1.0f}, r;
            t->hsum(v, &r, 1);
            if (r != 2.0f && kat_bad++ < 20) print_message("%s hsum(1e8, 1, -1e8, 1) = %g, want 2\n", t->name, (double)r);
        }
    }
    assert_int_equal(kat_bad, 0);
}

/* ---------- masked load/store, gather, movemask, hsum, construction ---------- */

#define CANARY 0x5a5a5a5au

static void test_masked_load_store(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        int w = t->lanes;
        for (int pat = 0; pat < (1 << w); pat++) {
            int32_t m[LT_SIMD_MAX_W], src_i[LT_SIMD_MAX_W], out_i[LT_SIMD_MAX_W], buf_i[LT_SIMD_MAX_W + 4];
            float src[LT_SIMD_MAX_W], out[LT_SIMD_MAX_W], buf[LT_SIMD_MAX_W + 4];
            for (int i = 0; i < w; i++) {
                m[i] = (pat >> i) & 1 ? -1 : 0;
                src[i] = u2f(0x7fc00000u + (uint32_t)i * 77u + (uint32_t)pat); /* NaN payloads stay */
                src_i[i] = (int32_t)(pat * 1000 + i);
            }
            t->load_mask(src, m, out);
            t->load_mask_i(src_i, m, out_i);
            for (int i = 0; i < w; i++) {
                if (!same_bits(out[i], m[i] ? src[i] : 0.0f)) bad++;
                if (out_i[i] != (m[i] ? src_i[i] : 0)) bad++;
            }
            for (int i = 0; i < w + 4; i++) {
                buf[i] = u2f(CANARY);
                buf_i[i] = u2i(CANARY);
            }
            t->store_mask(buf + 2, m, src); /* canaries on both sides and in the off lanes */
            t->store_mask_i(buf_i + 2, m, src_i);
            for (int i = 0; i < w + 4; i++) {
                int lane = i - 2, on = lane >= 0 && lane < w && m[lane];
                if (f2u(buf[i]) != (on ? f2u(src[lane]) : CANARY)) bad++;
                if (buf_i[i] != (on ? src_i[lane] : u2i(CANARY))) bad++;
            }
            if (bad && bad < 4) print_message("%s masked load/store wrong for mask pattern 0x%x\n", t->name, pat);
        }
    }
    assert_int_equal(bad, 0);
}

/* Three pages: [no access][read-write][no access]. An op that touches a lane it was told to
 * leave alone faults here instead of passing by luck. */
static unsigned char *guard_map(size_t *page)
{
    long ps = sysconf(_SC_PAGESIZE);
    *page = ps > 0 ? (size_t)ps : 4096;
    void *p = mmap(NULL, 3 * *page, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p == MAP_FAILED) return NULL;
    if (mprotect((unsigned char *)p + *page, *page, PROT_READ | PROT_WRITE) != 0) {
        munmap(p, 3 * *page);
        return NULL;
    }
    return (unsigned char *)p + *page;
}

static void test_masked_ops_at_page_edges(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    size_t page;
    unsigned char *rw = guard_map(&page);
    if (!rw) skip();
    float *pf = (float *)(void *)rw;
    int32_t *pi = (int32_t *)(void *)rw;
    int nf = (int)(page / 4);
    for (int i = 0; i < nf; i++) pf[i] = (float)i;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        int w = t->lanes;
        for (int j = 1; j < w; j++) {
            int32_t m[LT_SIMD_MAX_W], v[LT_SIMD_MAX_W];
            float out[LT_SIMD_MAX_W], a[LT_SIMD_MAX_W];
            /* the last j lanes before the end of the page; lanes j.. lie in the guard page */
            for (int i = 0; i < w; i++) {
                m[i] = i < j ? -1 : 0;
                a[i] = -(float)(i + 1);
                v[i] = -(i + 1);
            }
            t->load_mask(pf + nf - j, m, out);
            for (int i = 0; i < w; i++)
                if (!same_bits(out[i], i < j ? (float)(nf - j + i) : 0.0f)) bad++;
            t->store_mask(pf + nf - j, m, a);
            for (int i = 0; i < j; i++)
                if (pf[nf - j + i] != a[i]) bad++;
            t->store_mask_i(pi + nf - j, m, v);
            t->load_mask_i(pi + nf - j, m, v);
            for (int i = 0; i < j; i++)
                if (v[i] != -(i + 1)) bad++;
            for (int i = 0; i < nf; i++) pf[i] = (float)i;
            /* and the first w - j lanes after the start, lanes 0..j-1 in the guard page before */
            for (int i = 0; i < w; i++) m[i] = i >= j ? -1 : 0;
            t->load_mask(pf - j, m, out);
            for (int i = 0; i < w; i++)
                if (!same_bits(out[i], i >= j ? (float)(i - j) : 0.0f)) bad++;
            t->store_mask(pf - j, m, a);
            for (int i = j; i < w; i++)
                if (pf[i - j] != a[i]) bad++;
            for (int i = 0; i < nf; i++) pf[i] = (float)i;
        }
        /* masked gather: the off lanes hold indices into the guard pages and far away */
        const int32_t wild[] = {-1, -2, nf, nf + 5, INT32_MAX, INT32_MIN, 0x40000000, -nf / 2};
        for (int rep = 0; rep < 64; rep++) {
            int32_t idx[LT_SIMD_MAX_W], m[LT_SIMD_MAX_W];
            float out[LT_SIMD_MAX_W];
            for (int i = 0; i < w; i++) {
                m[i] = mask_of(rnd());
                idx[i] = m[i] ? (int32_t)(rnd() % (uint32_t)nf) : wild[rnd() % 8];
            }
            t->gather(pf, idx, m, out, w);
            for (int i = 0; i < w; i++)
                if (!same_bits(out[i], m[i] ? (float)idx[i] : 0.0f)) bad++;
        }
    }
    munmap(rw - page, 3 * page);
    assert_int_equal(bad, 0);
}

static void test_gather(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    enum { TABLE = 1000, N = 4096 };
    static float tf[TABLE];
    static int32_t ti[TABLE], idx[N], m[N], oi[N];
    static float of[N];
    for (int i = 0; i < TABLE; i++) {
        tf[i] = rand_float(); /* NaN payloads too: a gather is a load, bit exact */
        ti[i] = rand_int();
    }
    for (int i = 0; i < N; i++) {
        idx[i] = (int32_t)(rnd() % TABLE);
        m[i] = mask_of(rnd());
    }
    idx[0] = 0;
    idx[1] = TABLE - 1;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        t->gather(tf, idx, NULL, of, N);
        t->gather_i(ti, idx, oi, N);
        for (int i = 0; i < N; i++) {
            if (!same_bits(of[i], tf[idx[i]])) bad++;
            if (oi[i] != ti[idx[i]]) bad++;
        }
        t->gather(tf, idx, m, of, N);
        for (int i = 0; i < N; i++)
            if (!same_bits(of[i], m[i] ? tf[idx[i]] : 0.0f)) bad++;
        /* the row gather: four consecutive words per lane (idx < TABLE - 3 keeps them in bounds) */
        static int32_t o4[4 * N];
        for (int i = 0; i < N; i++) idx[i] = idx[i] % (TABLE - 3);
        t->gather4(ti, idx, o4, N);
        for (int i = 0; i < N; i++)
            for (int q = 0; q < 4; q++)
                if (o4[4 * i + q] != ti[idx[i] + q]) bad++;
        t->gather(tf, idx, NULL, of, 13); /* a partial vector */
        for (int i = 0; i < 13; i++)
            if (!same_bits(of[i], tf[idx[i]])) bad++;
        if (bad) print_message("%s gather: %d wrong\n", t->name, bad);
    }
    assert_int_equal(bad, 0);
}

/* Left-packing: every mask of the backend's width, against a loop. */
static void test_compress(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    enum { MAXW = 8, NV = 256 };
    static int32_t a[NV * MAXW], m[NV], out[NV * MAXW];
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        const int L = t->lanes, nm = 1 << L;
        for (int v = 0; v < nm; v++) {
            m[v] = v;
            for (int i = 0; i < L; i++) a[v * L + i] = rand_int();
        }
        t->compress(a, m, out, nm);
        for (int v = 0; v < nm; v++) {
            int n = 0;
            for (int i = 0; i < L; i++)
                if (v >> i & 1) bad += out[v * L + n++] != a[v * L + i];
        }
        if (bad) print_message("%s compress: %d wrong\n", t->name, bad);
    }
    assert_int_equal(bad, 0);
}

static void test_movemask_any_all(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    enum { NV = 2048 };
    static int32_t m[NV * LT_SIMD_MAX_W], out[3 * NV];
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        int w = t->lanes, npat = 1 << w;
        /* every pattern of proper masks, then arbitrary ints (the sign bit counts) */
        for (int v = 0; v < NV; v++)
            for (int i = 0; i < w; i++)
                m[v * w + i] = v < npat ? ((v >> i) & 1 ? -1 : 0) : rand_int();
        t->movemask(m, out, NV);
        for (int v = 0; v < NV; v++) {
            int want = 0;
            for (int i = 0; i < w; i++) want |= (int)(i2u(m[v * w + i]) >> 31) << i;
            if (out[3 * v] != want || out[3 * v + 1] != (want != 0) || out[3 * v + 2] != (want == npat - 1)) {
                if (bad++ < MAX_REPORT)
                    print_message("%s movemask/any/all vector %d: %d %d %d, want %d\n", t->name, v, out[3 * v],
                                  out[3 * v + 1], out[3 * v + 2], want);
            }
        }
    }
    assert_int_equal(bad, 0);
}

static float tree_sum(const float *a, int w, int flush)
{
    float v[LT_SIMD_MAX_W];
    for (int i = 0; i < w; i++) v[i] = flush ? ftz(a[i]) : a[i];
    for (int n = w / 2; n > 0; n /= 2)
        for (int i = 0; i < n; i++) v[i] = flush ? ftz(v[i] + v[i + n]) : v[i] + v[i + n];
    return v[0];
}

static void test_hsum(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    enum { NV = 4096 };
    static float a[NV * LT_SIMD_MAX_W], out[NV];
    for (int i = 0; i < NV * LT_SIMD_MAX_W; i++) {
        a[i] = rand_float();
        if (i % 3 == 0) a[i] = ldexpf(a[i], -(int)(rnd() % 30)); /* more cancellation and rounding */
    }
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        int w = t->lanes;
        t->hsum(a, out, NV);
        for (int v = 0; v < NV; v++) {
            float want = tree_sum(a + v * w, w, 0);
            if (same_or_nan(out[v], want)) continue;
            if (armv7_neon(bs[k]) && same_or_nan(ftz(out[v]), tree_sum(a + v * w, w, 1))) continue;
            if (bad++ < MAX_REPORT) print_message("%s hsum vector %d = %a, want %a\n", t->name, v, (double)out[v], (double)want);
        }
    }
    assert_int_equal(bad, 0);
}

static void test_construction_and_lanes(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs), bad = 0;
    for (int k = 0; k < nb; k++) {
        const lt_simd_selftest *t = lt_simd_selftest_get(bs[k]);
        int w = t->lanes;
        assert_int_equal(w, lt_simd_lanes(bs[k]));
        assert_string_equal(t->name, lt_simd_name(bs[k]));
        assert_true(t->align >= 16 && t->align >= 4 * w);
        float a[LT_SIMD_MAX_W], fo[5 * LT_SIMD_MAX_W];
        int32_t ai[LT_SIMD_MAX_W], io[5 * LT_SIMD_MAX_W];
        for (int i = 0; i < w; i++) {
            a[i] = u2f(0x7fc00000u + 3u * (uint32_t)i); /* NaN payloads must survive lanes and stores */
            ai[i] = INT32_MIN + i;
        }
        a[1] = -0.0f;
        t->basic(a, ai, fo, io);
        for (int i = 0; i < w; i++) {
            bad += !same_bits(fo[i], (float)i) + !same_bits(fo[w + i], 0.0f) + !same_bits(fo[2 * w + i], a[0]) +
                   !same_bits(fo[3 * w + i], a[i]) + !same_bits(fo[4 * w + i], a[i]);
            bad += (io[i] != i) + (io[w + i] != 0) + (io[2 * w + i] != ai[0]) + (io[3 * w + i] != ai[i]) +
                   (io[4 * w + i] != ai[i]);
        }
        if (bad) print_message("%s construction/lane/store: %d wrong\n", t->name, bad);
    }
    assert_int_equal(bad, 0);
}

/* The build holds the backends its architecture should have, and the machine runs them. */
static void test_backends_present(void **state)
{
    (void)state;
    lt_simd_backend bs[LT_SIMD_COUNT];
    int nb = backends(bs);
    for (int b = 0; b < LT_SIMD_COUNT; b++)
        assert_true((lt_simd_selftest_get((lt_simd_backend)b) != NULL) == (lt_simd_compiled((lt_simd_backend)b) != 0));
#if defined(LT_HAVE_SSE2) && defined(__x86_64__)
    assert_true(lt_simd_available(LT_SIMD_SSE2));
#endif
#if defined(LT_HAVE_NEON)
    assert_true(lt_simd_available(LT_SIMD_NEON));
#endif
    char list[64] = "";
    for (int k = 0; k < nb; k++) {
        strcat(list, " ");
        strcat(list, lt_simd_name(bs[k]));
    }
    print_message("arch %s, backends tested:%s\n", LT_ARCH, list);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_backends_present),
        cmocka_unit_test(test_known_answers),
        cmocka_unit_test(test_float_ops),
        cmocka_unit_test(test_compare_convert_ops),
        cmocka_unit_test(test_int_ops),
        cmocka_unit_test(test_shift_edges),
        cmocka_unit_test(test_mulshr_var_shift_clz),
        cmocka_unit_test(test_int_to_float_ops),
        cmocka_unit_test(test_masked_load_store),
        cmocka_unit_test(test_masked_ops_at_page_edges),
        cmocka_unit_test(test_gather),
        cmocka_unit_test(test_compress),
        cmocka_unit_test(test_movemask_any_all),
        cmocka_unit_test(test_hsum),
        cmocka_unit_test(test_construction_and_lanes),
    };
    return cmocka_run_group_tests_name("simd", tests, setup, teardown);
}
