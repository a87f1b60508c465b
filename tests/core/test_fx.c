/* fixedpoint/: Q primitives against int64 references, the rsqrt/rcp tables and cores (bit
 * exactness against an independent int64 evaluation, maximum error against double), the Q16.16
 * wrappers, isqrt, normalize, reflect, the octahedral map, and SIMD lanes = scalar on every
 * available backend. LT_FX_EXHAUSTIVE=1 widens the sweeps to every distinct core input (the
 * numbers in docs/fixedpoint.md); the default sweeps keep the suite fast under qemu. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixedpoint/fx_simd.h"
#include "fixedpoint/hdr.h"
#include "fixedpoint/lut.h"
#include "fixedpoint/out.h"
#include "fixedpoint/q.h"
#include "fixedpoint/rsqrt.h"
#include "platform/simd_backend.h"
#include "tables/lmap.h"

static int exhaustive(void)
{
    const char *e = getenv("LT_FX_EXHAUSTIVE");
    return e && *e && *e != '0';
}

static uint32_t rng_state = 12345u;
static uint32_t rnd(void) /* xorshift32: the same sequence on every target */
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return rng_state = x;
}

/* ---- independent int64 references ---- */
static int64_t floordiv(int64_t n, int64_t d)
{
    int64_t q = n / d;
    if ((n % d) != 0 && n < 0) q--;
    return q;
}
static int32_t ref_mulw(int32_t a, int32_t w) { return (int32_t)floordiv((int64_t)a * w + 32768, 65536); }
static int32_t ref_lerp(int32_t a, int32_t b, int32_t f)
{
    return (int32_t)((int64_t)a + floordiv(((int64_t)b - a) * f + 32768, 65536));
}

static uint32_t fnv(uint32_t h, uint32_t v)
{
    for (int i = 0; i < 4; i++) h = (h ^ ((v >> (8 * i)) & 255u)) * 16777619u;
    return h;
}

static void test_q_primitives(void **state)
{
    (void)state;
    const int32_t as[] = {0, 1, -1, 2, 32767, 32768, 65535, 65536, -65536, 0x7fff0000, INT32_MAX, INT32_MIN, -0x7fff0001, 123456789, -987654321};
    const int32_t ws[] = {0, 1, 2, 32767, 32768, 32769, 65535, 65536};
    for (size_t i = 0; i < sizeof as / sizeof *as; i++)
        for (size_t j = 0; j < sizeof ws / sizeof *ws; j++) {
            assert_int_equal(lt_fx_mulw(as[i], ws[j]), ref_mulw(as[i], ws[j]));
            if (as[i] >= 0)
                for (size_t k = 0; k < sizeof as / sizeof *as; k++)
                    if (as[k] >= 0) assert_int_equal(lt_fx_lerp(as[i], as[k], ws[j]), ref_lerp(as[i], as[k], ws[j]));
        }
    for (int n = 0; n < 200000; n++) {
        int32_t a = (int32_t)rnd(), b = (int32_t)(rnd() >> 1), c = (int32_t)(rnd() >> 1), w = (int32_t)(rnd() % 65537u);
        assert_int_equal(lt_fx_mulw(a, w), ref_mulw(a, w));
        assert_int_equal(lt_fx_lerp(b, c, w), ref_lerp(b, c, w));
        int32_t l = lt_fx_lerp(b, c, w);
        assert_true(l >= (b < c ? b : c) && l <= (b < c ? c : b));
        int64_t s = (int64_t)a + (int32_t)rnd(), sat = s > INT32_MAX ? INT32_MAX : s < INT32_MIN ? INT32_MIN : s;
        assert_int_equal(lt_fx_addsat(a, (int32_t)(s - a)), (int32_t)sat);
        int32_t y = (int32_t)rnd();
        int64_t d = (int64_t)a - y, dsat = d > INT32_MAX ? INT32_MAX : d < INT32_MIN ? INT32_MIN : d;
        assert_int_equal(lt_fx_subsat(a, y), (int32_t)dsat);
        assert_int_equal(lt_fx_sra(a, n & 31), (int32_t)floordiv(a, (int64_t)1 << (n & 31)));
        int32_t p = (int32_t)(rnd() % 65537u) - 32768, q = (int32_t)(rnd() % 65537u) - 32768;
        assert_int_equal(lt_fx_mul15(p, q), (int32_t)floordiv((int64_t)p * q + 16384, 32768));
        int32_t m1 = (int32_t)rnd(), m2 = (int32_t)rnd();
        int64_t mm = floordiv((int64_t)m1 * m2 + 32768, 65536);
        assert_int_equal(lt_fx_mul(m1, m2), (int32_t)(mm > INT32_MAX ? INT32_MAX : mm < INT32_MIN ? INT32_MIN : mm));
    }
    assert_int_equal(lt_fx_addsat_pos(INT32_MAX, 1), INT32_MAX);
    assert_int_equal(lt_fx_addsat_pos(INT32_MAX - 5, 5), INT32_MAX);
    assert_int_equal(lt_fx_addsat_pos(100, 23), 123);
    /* unorm16 <-> Q16w: correctly rounded both ways, every code */
    for (uint32_t u = 0; u <= 65535; u++) {
        int32_t q = lt_fx_unorm16_to_q16(u);
        assert_int_equal(q, (int32_t)floor((double)u * 65536.0 / 65535.0 + 0.5));
        assert_int_equal(lt_fx_q16_to_unorm16(q), (int32_t)u);
    }
    for (int32_t x = 0; x <= 65536; x++)
        assert_int_equal(lt_fx_q16_to_unorm16(x), (int32_t)floor((double)x * 65535.0 / 65536.0 + 0.5));
    assert_int_equal(lt_fx_q16_to_unorm16(-5), 0);
    assert_int_equal(lt_fx_q16_to_unorm16(1 << 20), 65535);
}

/* The tables are what the header says: correctly rounded 2^30/sqrt(x_i), 2^30/x_i. */
static void test_tables(void **state)
{
    (void)state;
    for (int i = 0; i <= 768; i++) {
        double v = floor(1073741824.0 / sqrt((256.0 + i) / 1024.0) + 0.5);
        if (v > 2147483647.0) v = 2147483647.0;
        assert_true(fabs((double)lt_fx_rsqrt_tab[i] - v) <= 0.0); /* exact */
    }
    for (int i = 0; i <= 512; i++) {
        double v = floor(1073741824.0 * 1024.0 / (512.0 + i) + 0.5);
        if (v > 2147483647.0) v = 2147483647.0;
        assert_true((double)lt_fx_rcp_tab[i] == v);
    }
}

static int32_t ref_rsqrt_m(uint32_t m)
{
    uint32_t i = (m >> 22) - 256u;
    return ref_lerp(lt_fx_rsqrt_tab[i], lt_fx_rsqrt_tab[i + 1], (int32_t)((m >> 6) & 0xffffu));
}
static int32_t ref_rcp_m(uint32_t m)
{
    uint32_t i = (m >> 22) - 512u;
    return ref_lerp(lt_fx_rcp_tab[i], lt_fx_rcp_tab[i + 1], (int32_t)((m >> 6) & 0xffffu));
}

/* Every output of the cores depends on m >> 6 only; within such a block the exact value is
 * monotonic, so the block's two ends bound its error: "exhaustive" visits every block. */
static void test_rsqrt_rcp_cores(void **state)
{
    (void)state;
    uint32_t stride = exhaustive() ? 1u : 997u;
    double emax_s = 0, emax_r = 0;
    uint32_t h = 2166136261u;
    for (uint32_t blk = (1u << 30) >> 6; blk < (1u << 26); blk += stride) {
        for (int end = 0; end < 2; end++) {
            uint32_t m = (blk << 6) | (end ? 63u : 0u);
            int32_t y = lt_fx_rsqrt_m(m);
            if (!end) {
                assert_int_equal(y, ref_rsqrt_m(m));
                h = fnv(h, (uint32_t)y);
            }
            double ex = 1073741824.0 / sqrt((double)m / 4294967296.0);
            double e = fabs((double)y - ex) / ex;
            if (e > emax_s) emax_s = e;
            if (m >= 0x80000000u) {
                int32_t r = lt_fx_rcp_m(m);
                if (!end) {
                    assert_int_equal(r, ref_rcp_m(m));
                    h = fnv(h, (uint32_t)r);
                }
                double exr = 1073741824.0 / ((double)m / 4294967296.0);
                double er = fabs((double)r - exr) / exr;
                if (er > emax_r) emax_r = er;
            }
        }
    }
    printf("rsqrt_m max relative error %.4g (2^%.2f), rcp_m %.4g (2^%.2f)%s; checksum %08x\n", emax_s,
           log2(emax_s), emax_r, log2(emax_r), exhaustive() ? " [exhaustive]" : "", h);
    assert_true(emax_s < 1.46e-6);
    assert_true(emax_r < 9.9e-7);
}

static void test_q16_wrappers(void **state)
{
    (void)state;
    double es = 0, er = 0;
    int n = exhaustive() ? 20000000 : 300000;
    for (int k = 0; k < n; k++) {
        uint32_t x = rnd() >> (rnd() % 32u);
        if (x == 0) x = 1;
        double X = x / 65536.0;
        /* rsqrt: relative error bound plus half an output LSB */
        int32_t r = lt_fx_rsqrt_q16(x);
        double ex = 65536.0 / sqrt(X), e = fabs(r - ex) - 0.5;
        double rel = e / ex;
        if (rel > es) es = rel;
        assert_true(fabs(r - ex) <= ex * 1.45e-6 + 0.5 + 1e-9);
        /* rcp, both signs */
        int32_t xs = (int32_t)(x >> 1) * ((k & 1) ? -1 : 1);
        if (xs == 0) continue;
        int32_t q = lt_fx_rcp_q16(xs);
        double exq = 65536.0 * 65536.0 / xs;
        if (fabs(exq) >= 2147483647.0) {
            assert_int_equal(q, xs < 0 ? -INT32_MAX : INT32_MAX);
            continue;
        }
        double eq = (fabs(q - exq) - 0.5) / fabs(exq);
        if (eq > er) er = eq;
        assert_true(fabs(q - exq) <= fabs(exq) * 9.6e-7 + 0.5 + 1e-9);
    }
    printf("rsqrt_q16: |err| <= %.3g relative + 0.5 LSB; rcp_q16: %.3g relative + 0.5 LSB\n", es, er);
    assert_int_equal(lt_fx_rsqrt_q16(0), INT32_MAX);
    assert_int_equal(lt_fx_rsqrt_q16(65536), 65536);
    assert_int_equal(lt_fx_rsqrt_q16(4 * 65536), 32768);
    assert_int_equal(lt_fx_rcp_q16(0), INT32_MAX);
    assert_int_equal(lt_fx_rcp_q16(1), INT32_MAX);
    assert_int_equal(lt_fx_rcp_q16(-1), -INT32_MAX);
    assert_int_equal(lt_fx_rcp_q16(65536), 65536);
    assert_int_equal(lt_fx_rcp_q16(-2 * 65536), -32768);
    assert_int_equal(lt_fx_rcp_q16(INT32_MIN), -2); /* -1/32768 */
}

static void test_isqrt(void **state)
{
    (void)state;
    for (uint32_t x = 0; x < 200000; x++) assert_int_equal(lt_fx_isqrt32(x), (uint32_t)floor(sqrt((double)x) + 0.5));
    for (int k = 0; k < 200000; k++) {
        uint32_t x = rnd();
        assert_int_equal(lt_fx_isqrt32(x), (uint32_t)floor(sqrt((double)x) + 0.5));
    }
    assert_int_equal(lt_fx_isqrt32(UINT32_MAX), 65536u);
    for (int32_t x = -3; x <= 65540; x++) {
        double c = x < 0 ? 0 : x > 65536 ? 65536 : x;
        assert_int_equal(lt_fx_sqrt_unit(x), (int32_t)floor(sqrt(c / 65536.0) * 65536.0 + 0.5));
    }
}

static void rnd_vec(int32_t v[3], int k)
{
    int sh = (int)(rnd() % 31u);
    for (int i = 0; i < 3; i++) v[i] = lt_fx_sra((int32_t)rnd(), sh);
    if (k % 97 == 0) v[k % 3] = INT32_MIN;
    if (k % 89 == 0) { v[0] = v[1] = 0; }
}

static void test_normalize(void **state)
{
    (void)state;
    double emax = 0, lmax = 0;
    int n = exhaustive() ? 5000000 : 200000;
    for (int k = 0; k < n; k++) {
        int32_t v[3], o[3];
        rnd_vec(v, k);
        lt_fx_normalize3(v, o);
        double l = sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]);
        if (l == 0) {
            assert_true(o[0] == 0 && o[1] == 0 && o[2] == 0);
            continue;
        }
        double ol = 0;
        for (int i = 0; i < 3; i++) {
            double e = fabs(o[i] - v[i] / l * 32768.0);
            if (e > emax) emax = e;
            ol += (double)o[i] * o[i];
            assert_true(o[i] >= -32768 && o[i] <= 32768);
        }
        ol = fabs(sqrt(ol) - 32768.0);
        if (ol > lmax) lmax = ol;
    }
    printf("normalize3: max component error %.4f LSB (Q1.15), max length error %.3f LSB\n", emax, lmax);
    assert_true(emax <= 1.1);
    int32_t z[3] = {0, 0, 0}, o[3];
    lt_fx_normalize3(z, o);
    assert_true(o[0] == 0 && o[1] == 0 && o[2] == 0);
    int32_t ax[3] = {0, -7, 0};
    lt_fx_normalize3(ax, o);
    assert_true(o[0] == 0 && o[1] == -32768 && o[2] == 0);
    int32_t big[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
    lt_fx_normalize3(big, o);
    for (int i = 0; i < 3; i++) assert_true(abs(o[i] + 18919) <= 1); /* -1/sqrt(3) */
}

static void test_dot_reflect(void **state)
{
    (void)state;
    double emax = 0;
    for (int k = 0; k < 100000; k++) {
        int32_t a[3], b[3], n[3], v[3], r[3];
        rnd_vec(a, k + 1);
        rnd_vec(b, k + 2);
        lt_fx_normalize3(a, n);
        lt_fx_normalize3(b, v);
        if (!(n[0] | n[1] | n[2]) || !(v[0] | v[1] | v[2])) continue;
        int32_t d = lt_fx_dot3(n, v);
        double dd = ((double)n[0] * v[0] + (double)n[1] * v[1] + (double)n[2] * v[2]) / 32768.0;
        assert_true(fabs(d - dd) <= 0.5);
        lt_fx_reflect(v, n, r);
        for (int i = 0; i < 3; i++) {
            double ex = 2.0 * d * n[i] / 32768.0 - v[i];
            double e = fabs(r[i] - ex);
            if (e > emax) emax = e;
        }
    }
    assert_true(emax <= 0.5);
}

static void test_octa(void **state)
{
    (void)state;
    double emax = 0;
    for (int k = 0; k < 200000; k++) {
        int32_t v[3], d[3], u, w;
        rnd_vec(v, k + 5);
        lt_fx_normalize3(v, d);
        if (k & 1) for (int i = 0; i < 3; i++) d[i] = lt_fx_sra(d[i] * ((k >> 1) % 2 + 1), 0); /* lengths 1, 2 */
        if (!(d[0] | d[1] | d[2])) continue;
        lt_fx_octa_uv(d, &u, &w);
        float df[3] = {(float)d[0], (float)d[1], (float)d[2]}, fu, fv;
        lt_octa_from_dir(df, &fu, &fv);
        /* the double octahedral map of the same integer direction */
        double l1 = fabs((double)d[0]) + fabs((double)d[1]) + fabs((double)d[2]);
        double a = d[0] / l1, b = d[2] / l1;
        if (d[1] < 0) {
            double ta = (1 - fabs(b)) * (a < 0 ? -1 : 1), tb = (1 - fabs(a)) * (b < 0 ? -1 : 1);
            a = ta;
            b = tb;
        }
        double eu = fabs(u - (a * 0.5 + 0.5) * 65536.0), ev = fabs(w - (b * 0.5 + 0.5) * 65536.0);
        if (eu > emax) emax = eu;
        if (ev > emax) emax = ev;
        assert_true(fabs(u / 65536.0 - fu) < 4e-5 && fabs(w / 65536.0 - fv) < 4e-5);
        assert_true(u >= 0 && u <= 65536 && w >= 0 && w <= 65536);
    }
    printf("octa_uv: max error %.3f Q16 LSB against double\n", emax);
    assert_true(emax <= 2.0);
    int32_t z[3] = {0, 0, 0}, u, w;
    lt_fx_octa_uv(z, &u, &w);
    assert_true(u == 32768 && w == 32768);
    int32_t up[3] = {0, 32768, 0}, dn[3] = {0, -32768, 0}, px[3] = {32768, 0, 0};
    lt_fx_octa_uv(up, &u, &w);
    assert_true(u == 32768 && w == 32768);
    lt_fx_octa_uv(dn, &u, &w);
    assert_true(u == 65536 && w == 65536);
    lt_fx_octa_uv(px, &u, &w);
    assert_true(u == 65536 && w == 32768);
}

/* The SIMD lanes give the scalar bits on every available backend, for n not a multiple of the
 * width too. */
static void test_simd_identity(void **state)
{
    (void)state;
    enum { N = 4099 };
    static uint32_t m[N], m2[N];
    static int32_t v[3][N], d[3][N], ref[4][N], got[4][N];
    for (int i = 0; i < N; i++) {
        m[i] = (rnd() | 0x40000000u);
        m2[i] = rnd() | 0x80000000u;
        int32_t a[3];
        rnd_vec(a, i);
        for (int c = 0; c < 3; c++) v[c][i] = a[c];
        int32_t nn[3];
        lt_fx_normalize3(a, nn);
        for (int c = 0; c < 3; c++) d[c][i] = nn[c];
    }
    if (N > 10) { v[0][3] = INT32_MIN; v[1][3] = INT32_MIN; v[2][3] = 5; d[0][7] = d[1][7] = d[2][7] = 0; }
    const int32_t *vin[3] = {v[0], v[1], v[2]}, *din[3] = {d[0], d[1], d[2]};
    int32_t *go[3] = {got[0], got[1], got[2]};
    int tested = 0;
    for (int b = 0; b < LT_SIMD_COUNT; b++) {
        if (!lt_simd_available((lt_simd_backend)b)) continue;
        tested++;
        lt_fx_rsqrt_m_n_b((lt_simd_backend)b, N, m, got[0]);
        lt_fx_rcp_m_n_b((lt_simd_backend)b, N, m2, got[1]);
        for (int i = 0; i < N; i++) {
            assert_int_equal(got[0][i], lt_fx_rsqrt_m(m[i]));
            assert_int_equal(got[1][i], lt_fx_rcp_m(m2[i]));
        }
        lt_fx_normalize3_n_b((lt_simd_backend)b, N, vin, go);
        for (int i = 0; i < N; i++) {
            int32_t a[3] = {v[0][i], v[1][i], v[2][i]}, o[3];
            lt_fx_normalize3(a, o);
            for (int c = 0; c < 3; c++) ref[c][i] = o[c];
            for (int c = 0; c < 3; c++) assert_int_equal(got[c][i], ref[c][i]);
        }
        lt_fx_octa_uv_n_b((lt_simd_backend)b, N, din, got[0], got[1]);
        for (int i = 0; i < N; i++) {
            int32_t a[3] = {d[0][i], d[1][i], d[2][i]}, u, w;
            lt_fx_octa_uv(a, &u, &w);
            assert_int_equal(got[0][i], u);
            assert_int_equal(got[1][i], w);
        }
        /* reflect(-v, n) with v = d (unit) and n = the normalised v of the next lane */
        const int32_t *nin[3] = {d[0] + 1, d[1] + 1, d[2] + 1};
        lt_fx_reflect_n_b((lt_simd_backend)b, N - 1, din, nin, go);
        for (int i = 0; i < N - 1; i++) {
            int32_t a[3] = {d[0][i], d[1][i], d[2][i]}, nn[3] = {d[0][i + 1], d[1][i + 1], d[2][i + 1]}, r[3];
            lt_fx_reflect(a, nn, r);
            for (int c = 0; c < 3; c++) assert_int_equal(got[c][i], r[c]);
        }
        printf("simd %s: rsqrt/rcp/normalize/octa/reflect lanes = scalar\n", lt_simd_name((lt_simd_backend)b));
    }
    assert_true(tested >= 1);
}

/* One checksum over a fixed integer sweep of every kernel (inputs from xorshift, tables built
 * from integers), printed so the logs of x86-64, i386, armv7 and aarch64 can be compared; each
 * kernel's values are also checked against independent references in the tests above and in
 * test_fx_lut / test_fx_hdr, on every target. */
static void test_golden(void **state)
{
    (void)state;
    uint32_t saved = rng_state, h = 2166136261u;
    rng_state = 0x9e3779b9u;
    for (int k = 0; k < 20000; k++) {
        int32_t a = (int32_t)rnd(), w = (int32_t)(rnd() % 65537u);
        h = fnv(h, (uint32_t)lt_fx_mulw(a, w));
        int32_t la = (int32_t)(rnd() >> 1);
        int32_t lb = (int32_t)(rnd() >> 1); /* separate statements: argument order is unspecified */
        h = fnv(h, (uint32_t)lt_fx_lerp(la, lb, w));
        h = fnv(h, (uint32_t)lt_fx_rsqrt_q16(rnd()));
        h = fnv(h, (uint32_t)lt_fx_rcp_q16((int32_t)rnd()));
        h = fnv(h, lt_fx_isqrt32(rnd()));
        h = fnv(h, (uint32_t)lt_fx_sqrt_unit(w));
        int32_t v[3], o[3], u, t;
        rnd_vec(v, k);
        lt_fx_normalize3(v, o);
        for (int i = 0; i < 3; i++) h = fnv(h, (uint32_t)o[i]);
        lt_fx_octa_uv(o, &u, &t);
        h = fnv(h, (uint32_t)u);
        h = fnv(h, (uint32_t)t);
        int32_t r[3];
        lt_fx_reflect(o, o, r);
        h = fnv(h, (uint32_t)(r[0] ^ r[1] ^ r[2]));
    }
    static uint16_t tab[7 * 5 * 4 * 3], map[4 * 9 * 6];
    for (size_t i = 0; i < sizeof tab / sizeof *tab; i++) tab[i] = (uint16_t)rnd();
    for (size_t i = 0; i < 9 * 6; i++) {
        map[4 * i] = (uint16_t)rnd(), map[4 * i + 1] = (uint16_t)rnd(), map[4 * i + 2] = (uint16_t)rnd();
        map[4 * i + 3] = (uint16_t)(1u << (rnd() % 16u));
    }
    const int32_t lres[4] = {7, 5, 4, 3};
    lt_fx_lut lut;
    assert_int_equal(lt_fx_lut_init(&lut, tab, 4, lres, NULL), 0);
    lt_fx_hdrmap hm = {map, 9, 6, 9};
    lt_fx_tone tone = {40000, 2, 1};
    for (int k = 0; k < 20000; k++) {
        int32_t c[4]; /* one draw per statement: initializer lists are indeterminately sequenced */
        c[0] = (int32_t)(rnd() % (8u << 16)) - 32768;
        c[1] = (int32_t)(rnd() % (5u << 16));
        c[2] = (int32_t)(rnd() % (4u << 16));
        c[3] = (int32_t)(rnd() % (3u << 16));
        for (int nd = 1; nd <= 4; nd++) {
            lut.ndims = nd;
            h = fnv(h, (uint32_t)lt_fx_lut_fetch(&lut, c));
        }
        int32_t o[3];
        int32_t hx = (int32_t)(rnd() % (10u << 16)) - 32768;
        int32_t hy = (int32_t)(rnd() % (7u << 16)) - 32768;
        lt_fx_hdr_bilinear(&hm, hx, hy, o);
        uint8_t px[4];
        uint16_t p5;
        lt_fx_out_rgba8888(o, 1, &tone, px);
        lt_fx_out_rgb565(o, 1, &tone, &p5);
        for (int i = 0; i < 3; i++) h = fnv(h, (uint32_t)o[i]);
        h = fnv(h, (uint32_t)(px[0] | px[1] << 8 | px[2] << 16) ^ ((uint32_t)p5 << 24));
    }
    printf("fx golden checksum %08x (" LT_ARCH ")\n", h);
    rng_state = saved;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_q_primitives),
        cmocka_unit_test(test_tables),
        cmocka_unit_test(test_rsqrt_rcp_cores),
        cmocka_unit_test(test_q16_wrappers),
        cmocka_unit_test(test_isqrt),
        cmocka_unit_test(test_normalize),
        cmocka_unit_test(test_dot_reflect),
        cmocka_unit_test(test_octa),
        cmocka_unit_test(test_simd_identity),
        cmocka_unit_test(test_golden),
    };
    return cmocka_run_group_tests_name("fx", tests, NULL, NULL);
}
