/* fixedpoint/hdr and fixedpoint/out: RGBM16 round trip across 1e-4..32767 (suns included), 0,
 * negatives, NaN, Inf and saturation; RGB9E5 integer decode against the tables' float decode;
 * the integer bilinear fetch against double (and SIMD = scalar on every backend); per-tile
 * output conversion: the sRGB thresholds recomputed, every input encoded exactly, endpoints. */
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
#include "fixedpoint/out.h"
#include "platform/simd_backend.h"
#include "tables/lmap.h"
#include "tables/lut.h"

static uint32_t rng_state = 4242u;
static uint32_t rnd(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return rng_state = x;
}
static double urand(void) { return (rnd() >> 8) / 16777216.0; }

static double bound(const double c[3])
{
    double mx = fmax(c[0], fmax(c[1], c[2]));
    return fmax(1.0 / 131072.0, mx / 65535.5);
}

static void check_rt(const float rgb[3], double *worst_rel)
{
    uint16_t t[4];
    int32_t q[3];
    lt_fx_rgbm16_encode(rgb, t);
    lt_fx_rgbm16_decode(t, q);
    assert_true(t[3] >= 1 && (t[3] & (t[3] - 1)) == 0);
    double c[3];
    for (int i = 0; i < 3; i++) {
        double x = (double)rgb[i];
        c[i] = !(x > 0) ? 0 : x > 32767.5 ? 32767.5 : x;
    }
    double b = bound(c);
    for (int i = 0; i < 3; i++) {
        double e = fabs(q[i] / 65536.0 - c[i]);
        assert_true(e <= b * (1 + 1e-9));
        if (c[i] >= 1.0 && c[i] == fmax(c[0], fmax(c[1], c[2]))) {
            double r = e / c[i];
            if (r > *worst_rel) *worst_rel = r;
        }
    }
}

static void test_rgbm16_roundtrip(void **state)
{
    (void)state;
    double worst = 0;
    for (int n = 0; n < 60000; n++) {
        float rgb[3];
        for (int i = 0; i < 3; i++) rgb[i] = (float)pow(10.0, -4.0 + 8.5 * urand()); /* 1e-4 .. 3e4 */
        if (n % 5 == 0) rgb[n % 3] = 0.0f;
        check_rt(rgb, &worst);
    }
    /* the suns and friends */
    const float suns[][3] = {{6500, 5800, 4200}, {6500.25f, 0.01f, 1e-4f}, {3000, 3000, 3000}, {1, 1, 1},
                             {0.01f, 10, 0.5f}, {32767.5f, 0, 0}, {0, 0, 0}, {1e-9f, 0, 0}};
    for (size_t k = 0; k < sizeof suns / sizeof *suns; k++) check_rt(suns[k], &worst);
    printf("rgbm16: worst relative error of the max channel above 1: %.4g (bound 1/65535.5 = %.4g)\n", worst, 1 / 65535.5);
    uint16_t t[4];
    int32_t q[3];
    /* exact: anything of the form k / 65536 below 1, and the Q16.16 grid above with 16 bits */
    float ex[3] = {0.5f, 0.25f, 1.0f / 65536.0f};
    lt_fx_rgbm16_encode(ex, t);
    lt_fx_rgbm16_decode(t, q);
    assert_true(q[0] == 32768 && q[1] == 16384 && q[2] == 1);
    float sun[3] = {6500.0f, 6500.0f, 6500.0f};
    lt_fx_rgbm16_encode(sun, t);
    lt_fx_rgbm16_decode(t, q);
    assert_true(q[0] == 6500 * 65536 && t[3] == 8192);
    /* negatives, NaN -> 0; +Inf and out of range saturate at 32767.5 */
    float bad[3] = {-1.0f, NAN, INFINITY};
    lt_fx_rgbm16_encode(bad, t);
    lt_fx_rgbm16_decode(t, q);
    assert_true(q[0] == 0 && q[1] == 0 && q[2] == LT_FX_RGBM16_MAX_Q16);
    float big[3] = {65504.0f, 1e30f, 40000.0f};
    lt_fx_rgbm16_encode(big, t);
    lt_fx_rgbm16_decode(t, q);
    assert_true(q[0] == LT_FX_RGBM16_MAX_Q16 && q[1] == LT_FX_RGBM16_MAX_Q16 && q[2] == LT_FX_RGBM16_MAX_Q16);
    float neg0[3] = {-0.0f, -INFINITY, 0.0f};
    lt_fx_rgbm16_encode(neg0, t);
    assert_true(t[0] == 0 && t[1] == 0 && t[2] == 0 && t[3] == 1);
}

static void test_rgb9e5_decode(void **state)
{
    (void)state;
    for (uint32_t e = 0; e < 32; e++)
        for (uint32_t m = 0; m < 512; m++) {
            uint32_t v = m | ((511u - m) << 9) | ((m * 7u) & 511u) << 18 | e << 27;
            float f[3];
            int32_t q[3];
            lt_rgb9e5_decode(v, f);
            lt_fx_rgb9e5_decode_q16(v, q);
            for (int i = 0; i < 3; i++) {
                double x = (double)f[i] * 65536.0;
                if (x > 2147483647.0) assert_int_equal(q[i], INT32_MAX);
                else assert_true(fabs(q[i] - x) <= 0.5);
            }
        }
}

/* f16 -> Q16.16 for every code, scalar against the tables' decode, lanes against scalar */
static void test_half_decode(void **state)
{
    (void)state;
    static uint16_t h[65536];
    static int32_t ref[65536], got[65536];
    for (uint32_t c = 0; c < 65536; c++) {
        h[c] = (uint16_t)c;
        int32_t q = ref[c] = lt_fx_half_to_q16(c);
        double x = (double)lt_tab_half_to_float((uint16_t)c) * 65536.0;
        if (c & 0x8000u) assert_int_equal(q, 0);
        else if (((c >> 10) & 31u) == 31u || x >= 2147483647.0) assert_int_equal(q, INT32_MAX);
        else if (x >= 1024.0) assert_true((double)q == x); /* >= 2^-6: exact */
        else assert_int_equal(q, (int32_t)floor(x + 0.5));
    }
    for (int b = 0; b < LT_SIMD_COUNT; b++) {
        if (!lt_simd_available((lt_simd_backend)b)) continue;
        lt_fx_half_to_q16_n_b((lt_simd_backend)b, 65535, h, got);
        for (int c = 0; c < 65535; c++) assert_int_equal(got[c], ref[c]);
    }
}

static void ref_bilinear(const lt_fx_hdrmap *m, int32_t x, int32_t y, double out[3])
{
    double fx = x / 65536.0, fy = y / 65536.0;
    fx = fmin(fmax(fx, 0), m->w - 1);
    fy = fmin(fmax(fy, 0), m->h - 1);
    int ix = (int)floor(fx), iy = (int)floor(fy);
    if (ix > m->w - 2) ix = m->w - 2;
    if (iy > m->h - 2) iy = m->h - 2;
    double tx = fx - ix, ty = fy - iy;
    for (int c = 0; c < 3; c++) {
        double v[4];
        for (int k = 0; k < 4; k++) {
            const uint16_t *t = m->texels + 4 * ((size_t)(iy + (k >> 1)) * (size_t)m->stride + (size_t)(ix + (k & 1)));
            v[k] = (double)t[c] * t[3];
        }
        out[c] = (v[0] * (1 - tx) + v[1] * tx) * (1 - ty) + (v[2] * (1 - tx) + v[3] * tx) * ty;
    }
}

static uint16_t *make_map(lt_fx_hdrmap *m, int w, int h, int stride)
{
    uint16_t *tex = malloc(sizeof(uint16_t) * 4 * (size_t)(stride * (h - 1) + w)); /* exact: last row unpadded */
    assert_non_null(tex);
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++) {
            float rgb[3];
            for (int c = 0; c < 3; c++) rgb[c] = (rnd() % 17u == 0) ? 6500.0f * (float)urand() : (float)pow(10.0, -4 + 5 * urand());
            lt_fx_rgbm16_encode(rgb, tex + 4 * ((size_t)j * (size_t)stride + (size_t)i));
        }
    m->texels = tex;
    m->w = w;
    m->h = h;
    m->stride = stride;
    return tex;
}

static int32_t rnd_c(int32_t n)
{
    switch (rnd() % 6u) {
    case 0: return -(int32_t)(rnd() % 200000u);
    case 1: return ((n - 1) << 16) + (int32_t)(rnd() % 200000u);
    case 2: return (int32_t)(rnd() % (uint32_t)n) << 16;
    default: return (int32_t)(rnd() % ((uint32_t)(n - 1) << 16));
    }
}

static void test_bilinear(void **state)
{
    (void)state;
    enum { N = 2051 };
    static int32_t xs[N], ys[N], ref[3][N], got[3][N];
    double emax = 0;
    int runs = 0;
    for (int rep = 0; rep < 8; rep++) {
        lt_fx_hdrmap m;
        int w = 2 + (int)(rnd() % 20u), h = 2 + (int)(rnd() % 20u);
        uint16_t *tex = make_map(&m, w, h, w + (int)(rnd() % 3u));
        for (int i = 0; i < N; i++) {
            xs[i] = rnd_c(w);
            ys[i] = rnd_c(h);
            int32_t o[3];
            double d[3];
            lt_fx_hdr_bilinear(&m, xs[i], ys[i], o);
            ref_bilinear(&m, xs[i], ys[i], d);
            for (int c = 0; c < 3; c++) {
                ref[c][i] = o[c];
                double e = fabs(o[c] - d[c]);
                if (e > emax) emax = e;
            }
        }
        int32_t *gp[3] = {got[0], got[1], got[2]};
        for (int b = 0; b < LT_SIMD_COUNT; b++) {
            if (!lt_simd_available((lt_simd_backend)b)) continue;
            for (int n = N - 2; n <= N; n++) {
                lt_fx_hdr_bilinear_n_b((lt_simd_backend)b, &m, n, xs, ys, gp);
                for (int c = 0; c < 3; c++)
                    for (int i = 0; i < n; i++) assert_int_equal(got[c][i], ref[c][i]);
            }
            runs++;
        }
        lt_fx_hdr_bilinear_n(&m, N, xs, ys, gp);
        for (int i = 0; i < N; i++) assert_int_equal(got[0][i], ref[0][i]);
        free(tex);
    }
    printf("hdr bilinear: max |fixed - double| = %.4f Q16.16 LSB; SIMD = scalar on %d backend runs\n", emax, runs);
    assert_true(emax <= 1.0);
}

/* ---- output ---- */
static double srgb(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1 / 2.4) - 0.055; }

static void test_out_channels(void **state)
{
    (void)state;
    const int bits[3] = {8, 6, 5};
    const int32_t *thr[3] = {lt_fx_srgb_thr8, lt_fx_srgb_thr6, lt_fx_srgb_thr5};
    int k[3] = {1, 1, 1};
    for (int32_t y = 0; y <= 65536; y++) {
        double e = srgb(y / 65536.0); /* once per input: pow is slow under qemu */
        for (int b = 0; b < 3; b++) {
            int mx = (1 << bits[b]) - 1;
            int ref = (int)floor(e * mx + 0.5);
            while (k[b] <= mx && ref >= k[b]) assert_int_equal(thr[b][k[b]++], y); /* the committed table */
            assert_int_equal(lt_fx_encode_channel(y, bits[b], 1), ref);
            assert_int_equal(lt_fx_encode_channel(y, bits[b], 0), (int)floor((double)y * mx / 65536.0 + 0.5));
        }
    }
    for (int b = 0; b < 3; b++) {
        int mx = (1 << bits[b]) - 1;
        assert_int_equal(k[b], mx + 1);
        assert_int_equal(lt_fx_encode_channel(0, bits[b], 1), 0);
        assert_int_equal(lt_fx_encode_channel(65536, bits[b], 1), mx);
        assert_int_equal(lt_fx_encode_channel(-5, bits[b], 1), 0);
        assert_int_equal(lt_fx_encode_channel(1 << 30, bits[b], 0), mx);
    }
}

static void test_out_tiles(void **state)
{
    (void)state;
    enum { N = 64 };
    int32_t rgb[3 * N];
    for (int i = 0; i < 3 * N; i++) rgb[i] = (int32_t)(rnd() >> 1) >> (rnd() % 31u);
    rgb[0] = 0, rgb[1] = 65536, rgb[2] = INT32_MAX, rgb[3] = -100;
    lt_fx_tone tones[3] = {{65536, 0, 1}, {32768, 3, 1}, {65536, 0, 0}};
    for (int k = 0; k < 3; k++) {
        uint8_t o8[4 * N];
        uint16_t o565[N];
        lt_fx_out_rgba8888(rgb, N, &tones[k], o8);
        lt_fx_out_rgb565(rgb, N, &tones[k], o565);
        for (int i = 0; i < N; i++) {
            int c8[3], c5[3];
            for (int c = 0; c < 3; c++) {
                double e = tones[k].w / 65536.0 * (double)(1 << tones[k].shift);
                double y = fmin(1.0, fmax(0.0, rgb[3 * i + c] / 65536.0 * e));
                int depth = c == 1 ? 63 : 31;
                double enc = tones[k].srgb ? srgb(y) : y;
                c8[c] = (int)floor(enc * 255 + 0.5);
                c5[c] = (int)floor(enc * depth + 0.5);
                /* the tone step rounds x w to Q16 first: allow one code where that crosses a step */
                assert_true(abs(o8[4 * i + c] - c8[c]) <= 1);
            }
            assert_int_equal(o8[4 * i + 3], 255);
            int r = o565[i] >> 11, g = (o565[i] >> 5) & 63, b = o565[i] & 31;
            assert_true(abs(r - c5[0]) <= 1 && abs(g - c5[1]) <= 1 && abs(b - c5[2]) <= 1);
        }
        /* endpoints exactly */
        assert_true(o8[0] == 0 && o8[1] == 255 && o8[2] == 255 && o8[4] == 0);
        assert_int_equal(o565[0] >> 11, 0);
        assert_int_equal((o565[0] >> 5) & 63, 63);
        assert_int_equal(o565[0] & 31, 31);
    }
    float f[4];
    int32_t q[4] = {0, 65536, -32768, 6500 * 65536};
    lt_fx_out_float(q, 4, f);
    assert_true(f[0] == 0.0f && f[1] == 1.0f && f[2] == -0.5f && f[3] == 6500.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rgbm16_roundtrip),
        cmocka_unit_test(test_rgb9e5_decode),
        cmocka_unit_test(test_half_decode),
        cmocka_unit_test(test_bilinear),
        cmocka_unit_test(test_out_channels),
        cmocka_unit_test(test_out_tiles),
    };
    return cmocka_run_group_tests_name("fx_hdr", tests, NULL, NULL);
}
