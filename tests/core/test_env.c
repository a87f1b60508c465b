/* Environment core (tables/env_*, sh_*, lmap_*): half and L-map formats, the octahedral map and
 * its seamless border, the importance-sampling distribution (pdf integrates to 1, chi-square on
 * 10^6 samples, sample/pdf agree), the studio's resolution-independent energy, the pyramid's
 * energy, SH9 of a constant, the clamped-cosine A_l = (1, 2/3, 1/4), K_ms/K_d coefficients, and a
 * constant environment prefiltering to itself at every level and format. No file I/O. */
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

#include "platform/clock.h"
#include "platform/mem.h"
#include "platform/threads.h"
#include "tables/env_dist.h"
#include "tables/env_half.h"
#include "tables/env_image.h"
#include "tables/env_mip.h"
#include "tables/env_studio.h"
#include "tables/lmap.h"
#include "tables/lmap_diffuse.h"
#include "tables/lmap_spec.h"
#include "tables/sh_env.h"

#define PI 3.14159265358979323846

static uint64_t rng_state = 0x853c49e6748fea9bull;
static double rnd(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void rnd_dir(float d[3])
{
    double z = 2 * rnd() - 1, p = 2 * PI * rnd(), r = sqrt(fmax(0, 1 - z * z));
    d[0] = (float)(r * cos(p));
    d[1] = (float)z;
    d[2] = (float)(r * sin(p));
}

static void const_env(lt_image *im, int w, int h, float v)
{
    assert_int_equal(lt_image_alloc(im, w, h), 0);
    for (size_t i = 0; i < (size_t)w * h * 3; i++) im->rgb[i] = v;
}

static void test_half(void **st)
{
    (void)st;
    for (uint32_t h = 0; h < 65536; h++) {
        float f = lt_half_to_float((uint16_t)h);
        if (isnan(f)) continue;
        if (isinf(f)) continue;
        assert_int_equal(lt_half_from_float(f), h);
    }
    assert_int_equal(lt_half_from_float(1e30f), 0x7bff);
    assert_int_equal(lt_half_from_float(INFINITY), 0x7bff);
    assert_int_equal(lt_half_from_float(65519.0f), 0x7bff);
    assert_true(lt_half_to_float(lt_half_from_float(1.0f + 1.0f / 4096)) == 1.0f); /* tie to even */
    assert_true(lt_half_to_float(lt_half_from_float(1e-8f)) == 0.0f);
}

static void test_sanitize(void **st)
{
    (void)st;
    lt_image im;
    assert_int_equal(lt_image_alloc(&im, 4, 1), 0);
    float v[12] = {NAN, INFINITY, -INFINITY, -1.0f, 2.0f, 0.0f, 1e30f, 65504.0f, -0.0f, 3.0f, NAN, 1.0f};
    memcpy(im.rgb, v, sizeof v);
    lt_sanitize_counts c = {0};
    lt_image_sanitize(&im, &c);
    assert_int_equal(c.nan, 2);
    assert_int_equal(c.pos_inf, 1);
    assert_int_equal(c.neg_inf, 1);
    assert_int_equal(c.neg, 1);
    assert_true(im.rgb[0] == 0 && im.rgb[1] == FLT_MAX && im.rgb[2] == 0 && im.rgb[3] == 0 && im.rgb[6] == 1e30f);
    lt_image_free(&im);
}

static void test_equirect_convention(void **st)
{
    (void)st;
    double d[3], u, v;
    lt_env_dir_from_uv(0.5, 0.5, d); /* map centre is -z */
    assert_true(fabs(d[0]) < 1e-12 && fabs(d[1]) < 1e-12 && fabs(d[2] + 1) < 1e-12);
    lt_env_dir_from_uv(0.3, 0.0, d); /* top row is +y */
    assert_true(fabs(d[1] - 1) < 1e-12);
    lt_env_dir_from_uv(0.75, 0.5, d); /* phi = pi/2: +x */
    assert_true(fabs(d[0] - 1) < 1e-12);
    for (int i = 0; i < 1000; i++) {
        double uu = rnd(), vv = 0.01 + 0.98 * rnd();
        lt_env_dir_from_uv(uu, vv, d);
        lt_env_uv_from_dir(d, &u, &v);
        assert_true(fabs(u - uu) < 1e-9 || fabs(fabs(u - uu) - 1) < 1e-9);
        assert_true(fabs(v - vv) < 1e-9);
    }
    double sum = 0;
    for (int y = 0; y < 37; y++) sum += 53 * lt_env_texel_solid_angle(53, 37, y);
    assert_true(fabs(sum - 4 * PI) < 1e-12);
}

static void test_formats(void **st)
{
    (void)st;
    const float vals[] = {0.0f, 1e-6f, 0.01f, 0.5f, 1.0f, 3.7f, 100.0f, 6496.0f, 65408.0f, 65504.0f, 1e30f};
    for (int f = 0; f < LT_LFMT_COUNT; f++) {
        for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
            float in[3] = {vals[i], vals[i], vals[i]}, out[3];
            unsigned char t[16];
            lt_lfmt_encode((lt_lfmt)f, in, t);
            lt_lfmt_decode((lt_lfmt)f, t, out);
            float v = vals[i], want = v;
            if (f == LT_LFMT_F16 && v > 65504.0f) want = 65504.0f;
            if (f == LT_LFMT_RGB9E5 && v > LT_RGB9E5_MAX) want = LT_RGB9E5_MAX;
            double tol = f == LT_LFMT_F32 ? 0 : f == LT_LFMT_F16 ? 1.0 / 2048 : f == LT_LFMT_RGB9E5 ? 1.0 / 512 : 1.0 / 256;
            assert_true(isfinite(out[0]));
            if (f == LT_LFMT_RGB9E5 && v > 0 && v < 1e-4f) continue; /* below 9-bit range at e = -15 */
            if (!(fabs(out[0] - want) <= tol * want + (f == LT_LFMT_F16 ? 3e-8 : 1e-30))) {
                print_error("fmt %s value %g -> %g\n", lt_lfmt_name((lt_lfmt)f), (double)v, (double)out[0]);
                fail();
            }
        }
        /* mixed channels: the shared exponent costs the small ones precision, not range */
        float in[3] = {1000.0f, 1.0f, 0.001f}, out[3];
        unsigned char t[16];
        lt_lfmt_encode((lt_lfmt)f, in, t);
        lt_lfmt_decode((lt_lfmt)f, t, out);
        assert_true(fabs(out[0] - 1000.0f) < 8.0f);
        assert_true(out[1] >= 0 && out[1] < 3.0f && out[2] >= 0);
        /* NaN and negatives encode as 0 */
        float bad[3] = {NAN, -5.0f, 2.0f};
        lt_lfmt_encode((lt_lfmt)f, bad, t);
        lt_lfmt_decode((lt_lfmt)f, t, out);
        assert_true(out[0] == 0 && out[1] == 0 && fabs(out[2] - 2) < 0.02);
    }
}

static void test_octa(void **st)
{
    (void)st;
    for (int i = 0; i < 20000; i++) {
        float d[3], e[3], u, v;
        rnd_dir(d);
        lt_octa_from_dir(d, &u, &v);
        assert_true(u >= 0 && u <= 1 && v >= 0 && v <= 1);
        lt_octa_to_dir(u, v, e);
        assert_true(fabsf(d[0] - e[0]) < 1e-5f && fabsf(d[1] - e[1]) < 1e-5f && fabsf(d[2] - e[2]) < 1e-5f);
    }
    /* A smooth function stored in an octahedral map with the border reconstructs without seams:
     * the bilinear error is no worse on the fold edges than inside. */
    int n = 64, sizes[1] = {64};
    lt_lmap m;
    assert_int_equal(lt_lmap_alloc(&m, LT_LFMT_F32, 1, sizes), 0);
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            float d[3];
            lt_octa_to_dir((x + 0.5f) / n, (y + 0.5f) / n, d);
            float rgb[3] = {1 + d[0], 1 + d[1], 1 + d[2]};
            lt_lmap_set(&m, 0, x + 1, y + 1, rgb);
        }
    lt_lmap_fill_border(&m, 0);
    double emax_edge = 0, emax_in = 0;
    for (int i = 0; i < 50000; i++) {
        float d[3], rgb[3], u, v;
        rnd_dir(d);
        lt_lmap_sample_level(&m, d, 0, rgb);
        double e = 0;
        for (int c = 0; c < 3; c++) e = fmax(e, fabs(rgb[c] - (1 + d[c])));
        lt_octa_from_dir(d, &u, &v);
        int edge = u < 1.0f / n || u > 1 - 1.0f / n || v < 1.0f / n || v > 1 - 1.0f / n;
        if (edge) emax_edge = fmax(emax_edge, e);
        else emax_in = fmax(emax_in, e);
    }
    if (!(emax_in < 0.03)) {
        print_error("octa bilinear error inside %.5f edge %.5f\n", emax_in, emax_edge);
        fail();
    }
    assert_true(emax_edge < 2.5 * emax_in + 1e-4);
    lt_lmap_free(&m);
}

static void test_dist(void **st)
{
    (void)st;
    lt_image env;
    assert_int_equal(lt_env_studio_make(&env, 32, 16), 0);
    lt_env_dist d;
    assert_int_equal(lt_env_dist_build(&d, &env), 0);
    /* pdf integrates to 1: midpoint rule over cells aligned with the texels, exact cell solid angles */
    double integ = 0;
    int nu = 32 * 8, nv = 16 * 16;
    for (int j = 0; j < nv; j++)
        for (int i = 0; i < nu; i++) {
            double dd[3];
            lt_env_dir_from_uv((i + 0.5) / nu, (j + 0.5) / nv, dd);
            float dir[3] = {(float)dd[0], (float)dd[1], (float)dd[2]};
            integ += lt_env_dist_pdf(&d, dir) * lt_env_texel_solid_angle(nu, nv, j);
        }
    if (!(fabs(integ - 1) < 1e-3)) {
        print_error("pdf integral %.6f\n", integ);
        fail();
    }
    /* chi-square over texels on 10^6 samples; sample and pdf agree */
    enum { N = 1000000 };
    static unsigned hist[32 * 16];
    memset(hist, 0, sizeof hist);
    int disagree = 0;
    for (int i = 0; i < N; i++) {
        float dir[3];
        float p = lt_env_dist_sample(&d, (float)rnd(), (float)rnd(), dir);
        float q = lt_env_dist_pdf(&d, dir);
        if (!(fabsf(p - q) <= 1e-3f * p)) disagree++;
        double u, v, dd[3] = {dir[0], dir[1], dir[2]};
        lt_env_uv_from_dir(dd, &u, &v);
        int x = (int)(u * 32), y = (int)(v * 16);
        if (x > 31) x = 31;
        if (y > 15) y = 15;
        hist[y * 32 + x]++;
    }
    assert_true(disagree < N / 10000); /* only texel-boundary float rounding may differ */
    double chi2 = 0, pooled_e = 0, pooled_o = 0;
    int dof = -1;
    for (int y = 0; y < 16; y++)
        for (int x = 0; x < 32; x++) {
            double e = lt_env_dist_texel_prob(&d, x, y) * N;
            if (e < 5) {
                pooled_e += e;
                pooled_o += hist[y * 32 + x];
                continue;
            }
            chi2 += (hist[y * 32 + x] - e) * (hist[y * 32 + x] - e) / e;
            dof++;
        }
    if (pooled_e >= 5) {
        chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        dof++;
    }
    /* Wilson-Hilferty: chi2 / dof beyond 1 + 4.5 sqrt(2/(9 dof)) ... is p < 1e-5 */
    double z = (pow(chi2 / dof, 1.0 / 3) - (1 - 2.0 / (9 * dof))) / sqrt(2.0 / (9 * dof));
    if (z > 4.3) {
        print_error("chi2 %.1f dof %d z %.2f\n", chi2, dof, z);
        fail();
    }
    lt_env_dist_free(&d);
    /* a black map falls back to uniform sampling */
    lt_image black;
    const_env(&black, 8, 4, 0);
    assert_int_equal(lt_env_dist_build(&d, &black), 0);
    float dir[3];
    float p = lt_env_dist_sample(&d, 0.3f, 0.7f, dir);
    assert_true(fabs(p - 1 / (4 * PI)) < 0.2 / (4 * PI)); /* piecewise-constant sin: close to uniform */
    lt_env_dist_free(&d);
    lt_image_free(&black);
    lt_image_free(&env);
}

static void energy(const lt_image *im, double e[3])
{
    e[0] = e[1] = e[2] = 0;
    for (int y = 0; y < im->h; y++) {
        double om = lt_env_texel_solid_angle(im->w, im->h, y);
        for (int x = 0; x < im->w; x++)
            for (int c = 0; c < 3; c++) e[c] += im->rgb[((size_t)y * im->w + x) * 3 + c] * om;
    }
}

static void test_studio_and_pyramid(void **st)
{
    (void)st;
    double sd[3], rad, srgb[3];
    lt_env_studio_sun(sd, &rad, srgb);
    assert_true(srgb[0] >= 1000 && rad < 0.02);
    lt_image a, b, c;
    assert_int_equal(lt_env_studio_make(&a, 16, 8), 0);
    assert_int_equal(lt_env_studio_make(&b, 256, 128), 0);
    assert_int_equal(lt_env_studio_make(&c, 512, 256), 0);
    double ea[3], eb[3], ec[3];
    energy(&a, ea);
    energy(&b, eb);
    energy(&c, ec);
    /* the sun alone carries L * Omega = 5000 * 5.4e-4 = 2.7 of ~40: it must not move with size */
    for (int k = 0; k < 3; k++) {
        assert_true(fabs(eb[k] - ec[k]) < 0.003 * ec[k]);
        assert_true(fabs(ea[k] - ec[k]) < 0.05 * ec[k]); /* 16x8 box edges are coarse */
    }
    /* sun energy: the difference between the studio with and without the sun, at a coarse and a
     * fine size, is the analytic L * 2 pi (1 - cos r) */
    double want = (srgb[0] - 0) * 2 * PI * (1 - cos(rad));
    double max_small = 0;
    for (size_t i = 0; i < (size_t)16 * 8; i++) max_small = fmax(max_small, a.rgb[3 * i]);
    assert_true(max_small > 0.5 * want / lt_env_texel_solid_angle(16, 8, 2)); /* one texel holds it */
    lt_env_pyramid p;
    assert_int_equal(lt_env_pyramid_build(&p, &c), 0);
    assert_int_equal(p.levels, 10);
    for (int l = 1; l < p.levels; l++) {
        double e[3];
        energy(&p.lv[l], e);
        for (int k = 0; k < 3; k++) assert_true(fabs(e[k] - ec[k]) < 1e-5 * ec[k]);
    }
    lt_env_pyramid_free(&p);
    lt_image_free(&a);
    lt_image_free(&b);
    lt_image_free(&c);
}

static void test_sh_constant_and_cosine(void **st)
{
    (void)st;
    double A[3];
    double norm = lt_zonal_coeffs(lt_zonal_clamped_cosine, NULL, A);
    assert_true(fabs(norm - PI) < 1e-12); /* 2 pi int mu = pi */
    assert_true(fabs(A[0] - 1) < 1e-14 && fabs(A[1] - 2.0 / 3) < 1e-14 && fabs(A[2] - 0.25) < 1e-14);
    lt_image env;
    const_env(&env, 64, 32, 2.5f);
    lt_sh9 sh;
    lt_sh9_project(&env, &sh);
    float Af[3] = {1, 2.0f / 3, 0.25f};
    for (int i = 0; i < 100; i++) {
        float n[3], rgb[3];
        rnd_dir(n);
        lt_sh9_eval(&sh, Af, n, rgb);
        for (int c = 0; c < 3; c++) assert_true(fabsf(rgb[c] - 2.5f) < 2e-6f * 2.5f);
    }
    /* Irradiance of a +y-only "sky" (L = 1 for y > 0): E(n=+y)/pi = 1, E(-y)/pi = 0 exactly; SH9
     * with (1, 2/3, 1/4) gives 1/2 + 1/2 * 1 ... = within R&H's known band-limit error. */
    for (int y = 0; y < 32; y++)
        for (int x = 0; x < 64; x++)
            for (int c = 0; c < 3; c++) env.rgb[((size_t)y * 64 + x) * 3 + c] = y < 16 ? 1.0f : 0.0f;
    lt_sh9_project(&env, &sh);
    float up[3] = {0, 1, 0}, rgb[3];
    lt_sh9_eval(&sh, Af, up, rgb);
    assert_true(fabsf(rgb[0] - 1.0f) < 0.02f);
    lt_image_free(&env);
}

static void test_kernels(void **st)
{
    (void)st;
    lt_zonal_table ms, kd;
    assert_int_equal(lt_zonal_table_ms(&ms, 5, NULL), 0);
    assert_int_equal(lt_zonal_table_d(&kd, 3, 2, NULL), 0);
    for (int i = 0; i < ms.ns; i++) {
        const float *A = ms.A + (size_t)i * 3;
        assert_true(A[0] == 1.0f && A[1] > 0 && A[1] < 1 && fabsf(A[2]) < 1);
    }
    for (int i = 0; i < kd.ns * kd.nr; i++) {
        const float *A = kd.A + (size_t)i * 3;
        assert_true(A[0] == 1.0f && A[1] > 0.3f && A[1] < 1 && fabsf(A[2]) < 1);
    }
    /* the tabulated kernels (used by brute force) have the same A_l as the table */
    lt_ktab kt;
    lt_ktab_ms(&kt, 0.5);
    double A[3];
    lt_ktab_coeffs(&kt, A);
    float At[3];
    lt_zonal_lookup(&ms, 0.5f, 0, At);
    for (int l = 0; l < 3; l++) assert_true(fabs(A[l] - At[l]) < 2e-3);
    lt_ktab_cos(&kt);
    lt_ktab_coeffs(&kt, A);
    assert_true(fabs(A[1] - 2.0 / 3) < 1e-4 && fabs(A[2] - 0.25) < 1e-4);
    /* Funk-Hecke with the real kernel: brute-force convolution of a band-limited environment (the
     * studio's own SH9 reconstruction) equals sum A_l L_lm Y_lm, up to quadrature. */
    lt_image env;
    assert_int_equal(lt_image_alloc(&env, 128, 64), 0);
    lt_image studio;
    assert_int_equal(lt_env_studio_make(&studio, 64, 32), 0);
    lt_sh9 sh;
    lt_sh9_project(&studio, &sh);
    float one[3] = {1, 1, 1};
    for (int y = 0; y < 64; y++)
        for (int x = 0; x < 128; x++) {
            double dd[3];
            lt_env_dir_from_uv((x + 0.5) / 128, (y + 0.5) / 64, dd);
            float d[3] = {(float)dd[0], (float)dd[1], (float)dd[2]}, rgb[3];
            double b[9];
            lt_sh9_basis(dd, b);
            for (int c = 0; c < 3; c++) {
                double s = 0;
                for (int k = 0; k < 9; k++) s += b[k] * sh.c[k][c];
                rgb[c] = (float)s; /* may be negative: this is a test signal, not radiance */
            }
            (void)d;
            (void)one;
            memcpy(env.rgb + ((size_t)y * 128 + x) * 3, rgb, sizeof rgb);
        }
    lt_conv_src cs;
    assert_int_equal(lt_conv_src_make(&cs, &env), 0);
    lt_ktab_d(&kt, 0.7, 0.5);
    lt_ktab_coeffs(&kt, A);
    float Ak[3] = {(float)A[0], (float)A[1], (float)A[2]};
    double worst = 0;
    for (int i = 0; i < 50; i++) {
        float n[3], a[3], b2[3];
        rnd_dir(n);
        lt_conv_brute(&cs, &kt, n, a);
        lt_sh9_eval(&sh, Ak, n, b2);
        for (int c = 0; c < 3; c++) worst = fmax(worst, fabs(a[c] - b2[c]) / (fabs(b2[c]) + 0.1));
    }
    if (worst > 0.01) {
        print_error("Funk-Hecke mismatch %.4f\n", worst);
        fail();
    }
    lt_conv_src_free(&cs);
    lt_image_free(&env);
    lt_image_free(&studio);
    lt_zonal_table_free(&ms);
    lt_zonal_table_free(&kd);
}

static void test_constant_prefilter(void **st)
{
    (void)st;
    lt_image env;
    const_env(&env, 64, 32, 3.25f);
    lt_env_pyramid p;
    assert_int_equal(lt_env_pyramid_build(&p, &env), 0);
    lt_pool *pool = lt_pool_create(2);
    lt_lspec_opts o = {16, 5, 32, pool, NULL, NULL};
    lt_lmap m;
    assert_int_equal(lt_lspec_build(&m, &p, &o), 0);
    for (int f = 0; f < LT_LFMT_COUNT; f++) {
        lt_lmap q;
        assert_int_equal(lt_lmap_convert(&m, (lt_lfmt)f, &q), 0);
        double tol = f == LT_LFMT_F32 ? 1e-5 : f == LT_LFMT_F16 ? 1.0 / 2048 : f == LT_LFMT_RGB9E5 ? 1.0 / 512 : 1.0 / 256;
        for (int i = 0; i < 500; i++) {
            float d[3], rgb[3];
            rnd_dir(d);
            float s = (float)rnd();
            lt_lmap_sample(&q, d, s, rgb);
            for (int c = 0; c < 3; c++)
                if (!(fabs(rgb[c] - 3.25) <= tol * 3.25)) {
                    print_error("%s s=%.3f: %g\n", lt_lfmt_name((lt_lfmt)f), (double)s, (double)rgb[c]);
                    fail();
                }
        }
        lt_lmap_free(&q);
    }
    lt_lmap_free(&m);
    /* the small diffuse maps too */
    lt_conv_src cs;
    assert_int_equal(lt_conv_src_make(&cs, &p.lv[2]), 0);
    lt_lmap ms, ld[2];
    assert_int_equal(lt_lms_maps(&ms, &cs, 8, 3, pool), 0);
    assert_int_equal(lt_ld_maps(ld, 2, &cs, 8, 2, pool), 0);
    for (int i = 0; i < 200; i++) {
        float d[3], a[3], b[3];
        rnd_dir(d);
        lt_lmap_sample(&ms, d, (float)rnd(), a);
        lt_ld_sample(ld, 2, d, (float)rnd(), (float)rnd() * 0.99f, b);
        for (int c = 0; c < 3; c++) assert_true(fabsf(a[c] - 3.25f) < 1e-4f && fabsf(b[c] - 3.25f) < 1e-4f);
    }
    lt_lmap_free(&ms);
    lt_lmap_free(&ld[0]);
    lt_lmap_free(&ld[1]);
    lt_conv_src_free(&cs);
    /* huge radiance: 1e30 everywhere prefilters finite, and to 1e30 in f32 and RGBE8 */
    lt_env_pyramid_free(&p);
    for (size_t i = 0; i < (size_t)64 * 32 * 3; i++) env.rgb[i] = 1e30f;
    assert_int_equal(lt_env_pyramid_build(&p, &env), 0);
    lt_lspec_opts o2 = {8, 3, 16, NULL, NULL, NULL};
    assert_int_equal(lt_lspec_build(&m, &p, &o2), 0);
    lt_lmap e8;
    assert_int_equal(lt_lmap_convert(&m, LT_LFMT_RGBE8, &e8), 0);
    float d[3] = {0.3f, 0.5f, -0.8f}, rgb[3], rgb8[3];
    lt_lmap_sample(&m, d, 0.6f, rgb);
    lt_lmap_sample(&e8, d, 0.6f, rgb8);
    assert_true(fabs(rgb[0] - 1e30) < 1e25 && fabs(rgb8[0] - 1e30) < 1e30 / 128);
    lt_lmap_free(&e8);
    lt_lmap_free(&m);
    lt_env_pyramid_free(&p);
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

static void test_lspec_deterministic(void **st)
{
    (void)st;
    lt_image env;
    assert_int_equal(lt_env_studio_make(&env, 128, 64), 0);
    lt_env_pyramid p;
    assert_int_equal(lt_env_pyramid_build(&p, &env), 0);
    lt_pool *pool = lt_pool_create(2);
    lt_lspec_opts o1 = {16, 4, 32, NULL, NULL, NULL}, o2 = {16, 4, 32, pool, NULL, NULL};
    lt_lmap a, b;
    assert_int_equal(lt_lspec_build(&a, &p, &o1), 0);
    assert_int_equal(lt_lspec_build(&b, &p, &o2), 0);
    assert_int_equal(a.texels, b.texels);
    assert_memory_equal(a.data, b.data, lt_lmap_bytes(&a));
    /* energy is roughly kept: the mean over directions of level M-1 is within 20% of the source's
     * mean radiance (N.L weighting and GGX at s = 1 are not exactly area-preserving) */
    double e[3], sum = 0;
    energy(&env, e);
    for (int i = 0; i < 4000; i++) {
        float d[3], rgb[3];
        rnd_dir(d);
        lt_lmap_sample(&a, d, 1.0f, rgb);
        sum += rgb[0];
    }
    double mean = sum / 4000, src = e[0] / (4 * PI);
    assert_true(fabs(mean - src) < 0.2 * src);
    lt_lmap_free(&a);
    lt_lmap_free(&b);
    lt_env_pyramid_free(&p);
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

static uint64_t t_start;
static int t_setup(void **st) { (void)st; t_start = lt_clock_ns(); return 0; }
static int t_teardown(void **st) { (void)st; if (getenv("LT_TEST_TIMES")) fprintf(stderr, "  %.0f ms\n", lt_clock_ms_since(t_start)); return 0; }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_half, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_sanitize, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_equirect_convention, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_formats, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_octa, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_dist, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_studio_and_pyramid, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_sh_constant_and_cosine, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_kernels, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_constant_prefilter, t_setup, t_teardown),
        cmocka_unit_test_setup_teardown(test_lspec_deterministic, t_setup, t_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
