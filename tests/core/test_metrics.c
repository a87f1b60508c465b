/* Image error figures on images whose errors are known by construction. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "render/metrics.h"
#include "render/tonemap.h"

static void test_constant_offset(void **state)
{
    (void)state;
    enum { W = 16, H = 8 };
    float a[W * H * 4], b[W * H * 4], heat[W * H];
    uint8_t mask[W * H];
    for (int i = 0; i < W * H; i++) {
        mask[i] = (uint8_t)(i % 3 != 0);
        for (int c = 0; c < 4; c++) {
            a[i * 4 + c] = 0.25f * (float)c + 0.01f * (float)i;
            /* uncovered pixels differ wildly: they must not count */
            b[i * 4 + c] = a[i * 4 + c] + (mask[i] ? (c == 3 ? 7.0f : 0.125f) : 100.0f);
        }
    }
    lt_metrics m;
    assert_int_equal(lt_metrics_compare(a, b, W, H, 4, mask, &m, heat), 0);
    int covered = 0;
    for (int i = 0; i < W * H; i++) covered += mask[i] != 0;
    assert_int_equal(m.pixels, covered);
    assert_true(fabs(m.rmse - 0.125) < 1e-6);
    assert_true(fabs(m.max - 0.125) < 1e-6);
    assert_true(fabs(m.p99 - 0.125) < 1e-6);
    assert_true(fabs(m.psnr - 20.0 * log10(8.0)) < 1e-4);
    for (int i = 0; i < W * H; i++) assert_true(fabs(heat[i] - (mask[i] ? 0.125 : 0.0)) < 1e-6);
}

static void test_percentile_and_identical(void **state)
{
    (void)state;
    /* 100 pixels, error k/1000 in R only for pixel k-1: channel errors are 0 (200 of them) and
     * 0.001..0.1; the 99th percentile by nearest rank of 300 values is the 297th smallest. */
    enum { N = 100 };
    float a[N * 3] = {0}, b[N * 3] = {0};
    for (int k = 1; k <= N; k++) b[(k - 1) * 3] = (float)k / 1000.0f;
    lt_metrics m;
    assert_int_equal(lt_metrics_compare(a, b, N, 1, 3, NULL, &m, NULL), 0);
    assert_true(fabs(m.p99 - 0.097) < 1e-6);
    assert_true(fabs(m.max - 0.1) < 1e-6);
    double s2 = 0;
    for (int k = 1; k <= N; k++) s2 += (k / 1000.0) * (k / 1000.0);
    assert_true(fabs(m.rmse - sqrt(s2 / 300.0)) < 1e-7);
    assert_int_equal(lt_metrics_compare(a, a, N, 1, 3, NULL, &m, NULL), 0);
    assert_true(m.rmse == 0 && isinf(m.psnr));
}

static void test_nonfinite_is_an_error(void **state)
{
    (void)state;
    float a[6] = {0, 0, 0, 1, 1, 1}, b[6] = {0, 0, 0, 1, NAN, 1};
    lt_metrics m;
    assert_int_equal(lt_metrics_compare(a, b, 2, 1, 3, NULL, &m, NULL), -1);
    uint8_t mask[2] = {1, 0};
    assert_int_equal(lt_metrics_compare(a, b, 2, 1, 3, mask, &m, NULL), 0);
}

static void test_clamped(void **state)
{
    (void)state;
    /* a glint of 5000 against 0.5, a pixel of 0.75 against 0.25, and negatives against 0: clamped
     * to [0, 1] the errors are exactly 0.5, 0.5 and 0 per channel */
    float a[9] = {5000, 5000, 5000, 0.75f, 0.75f, 0.75f, -3, -3, -3}, b[9] = {0.5f, 0.5f, 0.5f, 0.25f, 0.25f, 0.25f, 0, 0, 0};
    lt_metrics m, u;
    assert_int_equal(lt_metrics_compare_clamped(a, b, 3, 1, 3, NULL, 1.0, &m, NULL), 0);
    assert_true(fabs(m.max - 0.5) < 1e-7);
    assert_true(fabs(m.rmse - sqrt(6 * 0.25 / 9)) < 1e-7);
    assert_int_equal(lt_metrics_compare_clamped(a, b, 3, 1, 3, NULL, INFINITY, &u, NULL), 0);
    assert_true(fabs(u.max - 4999.5) < 1e-3);
    /* clamping both images is a contraction: on random HDR images the PSNR never drops */
    enum { N = 4096 };
    static float x[N * 3], y[N * 3];
    srand(7);
    for (int i = 0; i < N * 3; i++) {
        x[i] = (float)rand() / (float)RAND_MAX * (i % 97 == 0 ? 3000.0f : 2.0f);
        y[i] = x[i] + ((float)rand() / (float)RAND_MAX - 0.5f) * (i % 89 == 0 ? 500.0f : 0.2f);
    }
    for (int k = 0; k < 3; k++) {
        double cl = k == 0 ? 0.5 : k == 1 ? 1.0 : 8.0;
        assert_int_equal(lt_metrics_compare_clamped(x, y, N, 1, 3, NULL, cl, &m, NULL), 0);
        assert_int_equal(lt_metrics_compare(x, y, N, 1, 3, NULL, &u, NULL), 0);
        assert_true(m.psnr >= u.psnr && m.max <= cl);
    }
    float nan_px[3] = {NAN, 0, 0}, z[3] = {0, 0, 0};
    assert_int_equal(lt_metrics_compare_clamped(nan_px, z, 1, 1, 3, NULL, 1.0, &m, NULL), -1);
}

/* ---- display metrics, against an independent evaluation: the double chain per value
 * (lt_tonemap_to_srgb8, not the table the metric uses) and sums written out here ---- */
static void ref_display(const float *a, const float *b, size_t n, const uint8_t *mask, double *psnr, double *mre)
{
    double se = 0, rel = 0;
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (mask && !mask[i]) continue;
        double num = 0, den = 0;
        for (int c = 0; c < 3; c++) {
            double d = (double)lt_tonemap_to_srgb8(a[i * 3 + c], 0.0) - (double)lt_tonemap_to_srgb8(b[i * 3 + c], 0.0);
            se += d * d;
            num += fabs((double)a[i * 3 + c] - (double)b[i * 3 + c]);
            den += b[i * 3 + c];
        }
        rel += num / fmax(den, 0.03);
        k++;
    }
    *psnr = 10.0 * log10(255.0 * 255.0 * 3.0 * (double)k / se);
    *mre = rel / (double)k;
}

static void test_display_known_answer(void **state)
{
    (void)state;
    /* covered pixels: half identical, half black against a huge value (bytes 0 vs 255 in every
     * channel): MSE = 255^2 / 2, display PSNR = 10 log10 2 exactly. Uncovered pixels differ
     * too and must not count. */
    enum { N = 64 };
    float a[N * 3], b[N * 3];
    uint8_t mask[N];
    for (int i = 0; i < N; i++) {
        mask[i] = (uint8_t)(i % 4 != 3);
        for (int c = 0; c < 3; c++) {
            a[i * 3 + c] = 0.0f;
            b[i * 3 + c] = !mask[i] ? 1e30f : (i % 2 ? 1e30f : 0.0f);
        }
    }
    /* of the 48 covered pixels (i % 4 in 0..2), the odd ones differ: i % 4 == 1, 16 of them */
    assert_int_equal(lt_tonemap_to_srgb8(1e30, 0.0), 255);
    lt_display_metrics m;
    assert_int_equal(lt_metrics_display(a, b, N, 1, 3, mask, 0.0, &m), 0);
    assert_int_equal(m.pixels, 48);
    assert_true(fabs(m.psnr - 10.0 * log10(3.0)) < 1e-9); /* MSE = 255^2 * 16 / 48 */
    /* relative error: the differing pixels are 0 against 1e30 (relative error 1), the rest 0 */
    assert_true(fabs(m.mre - 16.0 / 48.0) < 1e-12);
    /* no mask: every pixel counts, 32 of 64 differ */
    assert_int_equal(lt_metrics_display(a, b, N, 1, 3, NULL, 0.0, &m), 0);
    assert_true(fabs(m.psnr - 10.0 * log10(2.0)) < 1e-9);
    /* identical images: +Inf, relative error 0 */
    assert_int_equal(lt_metrics_display(a, a, N, 1, 3, mask, 0.0, &m), 0);
    assert_true(isinf(m.psnr) && m.psnr > 0 && m.mre == 0);
    /* a relative error known by hand: 0.55 against 0.5 is 10 %; 0.003 against black is
     * 3 * 0.003 / (3 * 0.01) = 30 % (the floor) */
    float x[6] = {0.55f, 0.55f, 0.55f, 0.003f, 0.003f, 0.003f}, y[6] = {0.5f, 0.5f, 0.5f, 0, 0, 0};
    assert_int_equal(lt_metrics_display(x, y, 1, 1, 3, NULL, 0.0, &m), 0);
    assert_true(fabs(m.mre - 0.1) < 1e-6);
    assert_int_equal(lt_metrics_display(x + 3, y + 3, 1, 1, 3, NULL, 0.0, &m), 0);
    assert_true(fabs(m.mre - 0.3) < 1e-6);
    float nan_px[3] = {NAN, 0, 0};
    assert_int_equal(lt_metrics_display(nan_px, y, 1, 1, 3, NULL, 0.0, &m), -1);
}

static void test_display_random_against_double_chain(void **state)
{
    (void)state;
    enum { N = 5000 };
    static float a[N * 3], b[N * 3];
    static uint8_t mask[N];
    srand(11);
    for (int i = 0; i < N; i++) {
        mask[i] = (uint8_t)(rand() % 5 != 0);
        for (int c = 0; c < 3; c++) {
            float t = (float)rand() / (float)RAND_MAX;
            b[i * 3 + c] = t * t * (i % 50 == 0 ? 200.0f : 2.0f);
            a[i * 3 + c] = b[i * 3 + c] * (0.8f + 0.4f * (float)rand() / (float)RAND_MAX) + (c == 1 ? 0.002f : 0.0f);
        }
    }
    double want_psnr, want_mre;
    ref_display(a, b, N, mask, &want_psnr, &want_mre);
    lt_display_metrics m;
    assert_int_equal(lt_metrics_display(a, b, N, 1, 3, mask, 0.0, &m), 0);
    assert_true(fabs(m.psnr - want_psnr) < 1e-9);
    assert_true(fabs(m.mre - want_mre) < 1e-9);
    assert_true(m.psnr > 20 && m.psnr < 60); /* a 20 % spread: a real, finite figure */
}

static void test_display_grid_rows_and_columns(void **state)
{
    (void)state;
    /* a 2 x 3 grid of cells of different sizes on a 30 x 4 image: pixel x belongs to cell
     * (y / 2) * 3 + x / 10 when x % 10 < 3 + (x / 10) (3, 4, 5 pixels wide), else background. The
     * row and column figures must be those of their pixels pooled (computed directly here), not
     * a mean of the cells' figures. */
    enum { W = 30, H = 4, R = 2, C = 3 };
    static float a[W * H * 3], b[W * H * 3];
    uint32_t group[W * H];
    srand(5);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int i = y * W + x, col = x / 10;
            group[i] = x % 10 < 3 + col ? (uint32_t)((y / 2) * C + col) : 0xffffffffu;
            for (int c = 0; c < 3; c++) {
                b[i * 3 + c] = 0.1f + 0.8f * (float)rand() / (float)RAND_MAX;
                a[i * 3 + c] = b[i * 3 + c] * (1.0f + 0.05f * (float)(col + 1) * (float)(y + 1) * ((float)rand() / (float)RAND_MAX - 0.5f));
            }
        }
    lt_display_metrics cells[R * C], rows[R], cols[C], all;
    assert_int_equal(lt_metrics_display_groups(a, b, W, H, 3, group, R * C, 0.0, cells, &all), 0);
    lt_display_metrics_grid(cells, R, C, rows, cols);
    uint8_t mask[W * H];
    double p, e;
    for (int r = 0; r < R; r++) {
        for (int i = 0; i < W * H; i++) mask[i] = group[i] != 0xffffffffu && (int)group[i] / C == r;
        ref_display(a, b, W * H, mask, &p, &e);
        assert_true(fabs(rows[r].psnr - p) < 1e-9 && fabs(rows[r].mre - e) < 1e-12);
        assert_int_equal(rows[r].pixels, 2 * (3 + 4 + 5));
    }
    for (int c = 0; c < C; c++) {
        for (int i = 0; i < W * H; i++) mask[i] = group[i] != 0xffffffffu && (int)group[i] % C == c;
        ref_display(a, b, W * H, mask, &p, &e);
        assert_true(fabs(cols[c].psnr - p) < 1e-9 && fabs(cols[c].mre - e) < 1e-12);
        assert_int_equal(cols[c].pixels, 4 * (3 + c));
    }
    for (int i = 0; i < W * H; i++) mask[i] = group[i] != 0xffffffffu;
    ref_display(a, b, W * H, mask, &p, &e);
    assert_true(fabs(all.psnr - p) < 1e-9 && fabs(all.mre - e) < 1e-12);
    /* the pooled figure differs from the mean of the cells' PSNRs (the error grows by cell) */
    double mean_cells = 0;
    for (int k = 0; k < R * C; k++) mean_cells += cells[k].psnr / (R * C);
    assert_true(fabs(mean_cells - all.psnr) > 0.1);
}

static double gauss(void)
{
    double u = ((double)rand() + 1.0) / ((double)RAND_MAX + 2.0), v = (double)rand() / ((double)RAND_MAX + 1.0);
    return sqrt(-2.0 * log(u)) * cos(6.283185307179586 * v);
}

static void test_noise_estimator(void **state)
{
    (void)state;
    /* the truth t, two "references" a, b = t + independent Gaussian noise of known sigma. The
     * estimator, from a and b alone, must give a's error against t: linear PSNR 20 log10(1 /
     * sigma), display PSNR and relative error as measured against t itself. */
    enum { N = 65536 };
    static float t[N * 3], a[N * 3], b[N * 3];
    const double sigma = 0.01;
    srand(3);
    for (int i = 0; i < N * 3; i++) {
        t[i] = 0.1f + 0.5f * (float)rand() / (float)RAND_MAX;
        a[i] = (float)(t[i] + sigma * gauss());
        b[i] = (float)(t[i] + sigma * gauss());
    }
    lt_metrics ab, at;
    assert_int_equal(lt_metrics_compare(a, b, N, 1, 3, NULL, &ab, NULL), 0);
    assert_int_equal(lt_metrics_compare(a, t, N, 1, 3, NULL, &at, NULL), 0);
    double est = lt_metrics_noise_psnr(ab.psnr);
    assert_true(fabs(est - 20.0 * log10(1.0 / sigma)) < 0.05); /* 40 dB, from the known variance */
    assert_true(fabs(est - at.psnr) < 0.05);
    assert_true(fabs(ab.psnr + 3.0103 - est) < 1e-3);
    lt_display_metrics dab, dat;
    assert_int_equal(lt_metrics_display(a, b, N, 1, 3, NULL, 0.0, &dab), 0);
    assert_int_equal(lt_metrics_display(a, t, N, 1, 3, NULL, 0.0, &dat), 0);
    assert_true(fabs(lt_metrics_noise_psnr(dab.psnr) - dat.psnr) < 0.25);
    assert_true(fabs(lt_metrics_noise_mre(dab.mre) / dat.mre - 1.0) < 0.03);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_offset),
        cmocka_unit_test(test_percentile_and_identical),
        cmocka_unit_test(test_nonfinite_is_an_error),
        cmocka_unit_test(test_clamped),
        cmocka_unit_test(test_display_known_answer),
        cmocka_unit_test(test_display_random_against_double_chain),
        cmocka_unit_test(test_display_grid_rows_and_columns),
        cmocka_unit_test(test_noise_estimator),
    };
    return cmocka_run_group_tests_name("metrics", tests, NULL, NULL);
}
