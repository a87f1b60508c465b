/* Tone mapping: the filmic curve's properties (0 -> 0, strictly increasing, below 1, NaN/Inf safe),
 * the sRGB OETF against its definition, 8-bit rounding and exposure, and the PNG writer. */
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
#include <unistd.h>

#include <stb/stb_image.h>

#include "io/tonemap.h"

static void test_curve(void **state)
{
    (void)state;
    assert_true(lt_tonemap_filmic(0) == 0);
    assert_true(lt_tonemap_filmic(-0.0) == 0);
    assert_true(lt_tonemap_filmic(-1) == 0);
    assert_true(lt_tonemap_filmic(NAN) == 0);
    assert_true(lt_tonemap_filmic(-INFINITY) == 0);
    assert_true(lt_tonemap_filmic(INFINITY) == 1);
    assert_true(lt_tonemap_filmic(FLT_MAX) <= 1);
    assert_true(lt_tonemap_filmic(DBL_MAX) <= 1);
    /* strictly increasing and below 1 over 1e-8 .. 1e6, non-decreasing beyond */
    double prev = 0;
    for (double x = 1e-8; x < 1e30; x *= 1.01) {
        double v = lt_tonemap_filmic(x);
        assert_true(v >= 0 && v <= 1);
        if (x < 1e6) {
            assert_true(v < 1);
            if (!(v > prev)) fail_msg("not increasing at %g: %.17g <= %.17g", x, v, prev);
        } else {
            assert_true(v >= prev);
        }
        prev = v;
    }
    /* the curve is Hable's, normalised to its asymptote: check one value against the formula */
    double x = 0.18 * 2, h = (x * (0.15 * x + 0.05) + 0.004) / (x * (0.15 * x + 0.5) + 0.06) - 0.02 / 0.3;
    assert_true(fabs(lt_tonemap_filmic(0.18) - h / (1 - 0.02 / 0.3)) < 1e-15);
    /* near 0 it is linear with a positive slope, no toe clipping */
    assert_true(lt_tonemap_filmic(1e-12) > 0);
    assert_true(lt_tonemap_filmic(1e6) < 1);
    assert_true(lt_tonemap_filmic(1e6) > 0.9999);
}

static void test_srgb(void **state)
{
    (void)state;
    assert_true(lt_tonemap_srgb_oetf(0) == 0);
    assert_true(lt_tonemap_srgb_oetf(1) == 1);
    assert_true(lt_tonemap_srgb_oetf(2) == 1);
    assert_true(lt_tonemap_srgb_oetf(NAN) == 0);
    assert_true(lt_tonemap_srgb_oetf(-1) == 0);
    assert_true(fabs(lt_tonemap_srgb_oetf(0.001) - 0.01292) < 1e-12);
    assert_true(fabs(lt_tonemap_srgb_oetf(0.5) - (1.055 * pow(0.5, 1 / 2.4) - 0.055)) < 1e-15);
    /* continuous at the knee, and the EOTF inverts it */
    assert_true(fabs(lt_tonemap_srgb_oetf(0.0031308) - 0.04045) < 1e-5);
    for (double v = 0; v <= 1; v += 1.0 / 1024) assert_true(fabs(lt_tonemap_srgb_eotf(lt_tonemap_srgb_oetf(v)) - v) < 1e-12);
}

static void test_srgb8(void **state)
{
    (void)state;
    assert_int_equal(lt_tonemap_to_srgb8(0, 0), 0);
    assert_int_equal(lt_tonemap_to_srgb8(NAN, 0), 0);
    assert_int_equal(lt_tonemap_to_srgb8(-5, 0), 0);
    assert_int_equal(lt_tonemap_to_srgb8(INFINITY, 0), 255);
    assert_int_equal(lt_tonemap_to_srgb8(1e30, 0), 255);
    assert_int_equal(lt_tonemap_to_srgb8(1, NAN), lt_tonemap_to_srgb8(1, 0));
    /* the whole chain for one value, written out */
    for (double x = 0.001; x < 100; x *= 1.37) {
        double v = lt_tonemap_srgb_oetf(lt_tonemap_filmic(x));
        assert_int_equal(lt_tonemap_to_srgb8(x, 0), (int)floor(v * 255 + 0.5));
        /* exposure is a power-of-two scale */
        assert_int_equal(lt_tonemap_to_srgb8(x, 1), lt_tonemap_to_srgb8(2 * x, 0));
        assert_int_equal(lt_tonemap_to_srgb8(x, -2), lt_tonemap_to_srgb8(x / 4, 0));
    }
    /* monotonic in 8 bits */
    int prev = 0;
    for (double x = 1e-6; x < 1e9; x *= 1.05) {
        int q = lt_tonemap_to_srgb8(x, 0);
        assert_true(q >= prev);
        prev = q;
    }
    assert_int_equal(prev, 255);
}

static void test_png(void **state)
{
    (void)state;
    enum { W = 7, H = 3 };
    float px[W * H * 4];
    const float vals[W] = {0, NAN, INFINITY, -1, 0.18f, 1, 1e30f};
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            for (int k = 0; k < 4; k++) px[(y * W + x) * 4 + k] = k == 3 ? 0.5f : vals[x] * (float)(y + 1);
    char dir[] = "/tmp/lutra-tm-XXXXXX", path[256], err[512];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/t.png", dir);
    assert_int_equal(lt_tonemap_write_png(path, px, W, H, 0, 0.5, err, sizeof err), 0);
    int w, h, n;
    unsigned char *img = stbi_load(path, &w, &h, &n, 4);
    assert_non_null(img);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    for (int i = 0; i < W * H; i++) {
        for (int k = 0; k < 3; k++) assert_int_equal(img[4 * i + k], lt_tonemap_to_srgb8(px[4 * i + k], 0.5));
        assert_int_equal(img[4 * i + 3], 255);
    }
    stbi_image_free(img);
    remove(path);
    /* a failed write leaves nothing behind */
    snprintf(path, sizeof path, "%s/missing/t.png", dir);
    assert_int_equal(lt_tonemap_write_png(path, px, W, H, 0, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "missing/t.png"));
    assert_int_equal(rmdir(dir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_curve),
        cmocka_unit_test(test_srgb),
        cmocka_unit_test(test_srgb8),
        cmocka_unit_test(test_png),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
