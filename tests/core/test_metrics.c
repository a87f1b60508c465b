/* Image error figures on images whose errors are known by construction. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "render/metrics.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_offset),
        cmocka_unit_test(test_percentile_and_identical),
        cmocka_unit_test(test_nonfinite_is_an_error),
        cmocka_unit_test(test_clamped),
    };
    return cmocka_run_group_tests_name("metrics", tests, NULL, NULL);
}
