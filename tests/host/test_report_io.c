/* Heat-map PNGs and SVG plots: decoded back and checked against what was drawn. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <stb/stb_image.h>

#include "io/heatmap.h"
#include "io/svgplot.h"

/* Writes heat as a heat-map PNG to a temporary file and decodes it (RGBA); the file is removed. */
static unsigned char *heat_roundtrip(const float *heat, int W, int H, float vmax, int *w, int *h)
{
    char path[] = "/tmp/lutra-heat-XXXXXX", err[256];
    int fd = mkstemp(path), n;
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(lt_io_write_heatmap_png(path, heat, W, H, vmax, 0, err, sizeof err), 0);
    unsigned char *img = stbi_load(path, w, h, &n, 4);
    assert_non_null(img);
    unlink(path);
    return img;
}

static void test_heatmap_png(void **state)
{
    (void)state;
    enum { W = 64, H = 32 };
    static float heat[W * H];
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) heat[y * W + x] = (float)x / (W - 1) * 0.5f;
    int w, h;
    unsigned char *img = heat_roundtrip(heat, W, H, 0, &w, &h);
    assert_int_equal(w, W);
    assert_true(h > H + 10); /* the scale bar and labels sit below the image */
    unsigned char lo[3], hi[3];
    lt_io_heat_colour(0, lo);
    lt_io_heat_colour(1, hi);
    assert_memory_equal(img, lo, 3);                       /* (0,0): zero error */
    assert_memory_equal(img + (W - 1) * 4, hi, 3);         /* (W-1,0): the maximum */
    for (int x = 1; x < W; x++) /* the ramp brightens left to right along the top row */
        assert_true(img[x * 4] + img[x * 4 + 1] + img[x * 4 + 2] >= img[(x - 1) * 4] + img[(x - 1) * 4 + 1] + img[(x - 1) * 4 + 2] - 2);
    int white = 0; /* label glyphs are white */
    for (int y = H; y < h; y++)
        for (int x = 0; x < W; x++) white += img[(y * W + x) * 4] == 255 && img[(y * W + x) * 4 + 1] == 255;
    assert_true(white > 10);
    stbi_image_free(img);
    char err[256];
    assert_int_equal(lt_io_write_heatmap_png("/nonexistent-dir/x.png", heat, W, H, 1, 0, err, sizeof err), -1);
    assert_true(strlen(err) > 0);
}

/* The labels under a report-sized map are drawn at least 15 pixels tall (3x the 5-pixel font). */
static void test_heatmap_labels_readable(void **state)
{
    (void)state;
    enum { W = 480, H = 270 };
    static float heat[W * H];
    for (int i = 0; i < W * H; i++) heat[i] = (float)(i % W) / W;
    int w, h;
    unsigned char *img = heat_roundtrip(heat, W, H, 0.75f, &w, &h);
    int top = -1, bottom = -1;
    for (int y = H; y < h; y++)
        for (int x = 0; x < w; x++) {
            const unsigned char *p = img + ((size_t)y * (size_t)w + (size_t)x) * 4;
            if (p[0] == 255 && p[1] == 255 && p[2] == 255) {
                if (top < 0) top = y;
                bottom = y;
            }
        }
    assert_true(top > 0 && bottom - top + 1 >= 15);
    stbi_image_free(img);
}

static int count(const char *s, const char *needle)
{
    int n = 0;
    for (const char *p = strstr(s, needle); p; p = strstr(p + 1, needle)) n++;
    return n;
}

static void test_svg_plot(void **state)
{
    (void)state;
    double x[4] = {1, 10, 100, NAN}, y[4] = {20, 30, 45, 50};
    const char *labels[4] = {"a", "b<c", "c", "d"};
    lt_svg_plot p = {.title = "t & u", .xlabel = "ms", .ylabel = "PSNR", .log_x = 1};
    p.series[0] = (lt_svg_series){"is", x, y, labels, 4, 1};
    p.series[1] = (lt_svg_series){"si", x, y, NULL, 2, 0};
    p.nseries = 2;
    static char buf[1 << 16];
    long len = lt_svg_render(&p, buf, sizeof buf);
    assert_true(len > 0);
    assert_int_equal(count(buf, "<circle"), 3 + 2); /* the NaN point is skipped */
    assert_int_equal(count(buf, "<svg"), 1);
    assert_int_equal(count(buf, "</svg>"), 1);
    assert_non_null(strstr(buf, "t &amp; u"));
    assert_non_null(strstr(buf, "b&lt;c"));
    assert_null(strstr(buf, "b<c"));
    assert_int_equal(lt_svg_render(&p, buf, 100), -1);
}

/* A step of 1, 2 or 5 times a power of ten (checked by its decimal mantissa). */
static int round_step(double st)
{
    double m = st / pow(10, floor(log10(st) + 1e-12));
    return fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 5) < 1e-9;
}

static void test_nice_ticks(void **state)
{
    (void)state;
    double t[64], st;
    /* known answers */
    int n = lt_svg_nice_ticks(0, 1, 5, t, 64, &st);
    assert_int_equal(n, 6);
    assert_true(fabs(st - 0.2) < 1e-15);
    for (int i = 0; i < n; i++) assert_true(fabs(t[i] - 0.2 * i) < 1e-12);
    n = lt_svg_nice_ticks(23.7, 41.2, 5, t, 64, &st); /* raw step 3.5 -> 5: 25, 30, 35, 40 */
    assert_int_equal(n, 4);
    assert_true(st == 5 && t[0] == 25 && t[3] == 40);
    /* every range: round steps, ticks exact multiples inside the range, about target of them */
    srand(9);
    for (int k = 0; k < 2000; k++) {
        double lo = ((double)rand() / RAND_MAX - 0.5) * pow(10, rand() % 9 - 4);
        double hi = lo + (double)rand() / RAND_MAX * pow(10, rand() % 9 - 4) + 1e-6;
        int target = 2 + rand() % 8;
        n = lt_svg_nice_ticks(lo, hi, target, t, 64, &st);
        assert_true(round_step(st));
        assert_true(n >= 1 && n <= 2 * target + 2);
        for (int i = 0; i < n; i++) {
            double q = t[i] / st;
            assert_true(fabs(q - floor(q + 0.5)) < 1e-6);
            assert_true(t[i] >= lo - 1e-9 * st && t[i] <= hi + 1e-9 * st);
            if (i) assert_true(fabs(t[i] - t[i - 1] - st) < 1e-9 * fabs(st) + 1e-12 * fabs(t[i]));
        }
        /* no gap at either end wider than a step */
        assert_true(t[0] - lo < st * (1 + 1e-9) && hi - t[n - 1] < st * (1 + 1e-9));
    }
    assert_int_equal(lt_svg_nice_ticks(NAN, 1, 5, t, 64, &st), 0);
    assert_int_equal(lt_svg_nice_ticks(2, 1, 5, t, 64, &st), 0);
    assert_true(lt_svg_nice_ticks(3, 3, 5, t, 64, &st) >= 2);
}

/* The tick labels of an SVG's y axis (text-anchor end) are round numbers; a point above the cap
 * is drawn hollow on the cap line. */
static void test_svg_ticks_and_cap(void **state)
{
    (void)state;
    double x[3] = {1, 10, 100}, y[3] = {23.7, 31.3, 58.9};
    lt_svg_plot p = {.title = "t", .xlabel = "ms", .ylabel = "dB", .log_x = 1, .has_cap = 1, .y_cap = 41.3,
                     .cap_label = "reference noise"};
    p.series[0] = (lt_svg_series){"si", x, y, NULL, 3, 0};
    p.nseries = 1;
    static char buf[1 << 16];
    assert_true(lt_svg_render(&p, buf, sizeof buf) > 0);
    int labels = 0;
    for (const char *q = strstr(buf, "text-anchor=\"end\" font-size=\"12\">"); q;
         q = strstr(q + 1, "text-anchor=\"end\" font-size=\"12\">")) {
        double v = atof(strchr(q, '>') + 1);
        assert_true(fabs(v / 5 - floor(v / 5 + 0.5)) < 1e-9); /* 25, 30, ... for a range of ~20 */
        labels++;
    }
    assert_true(labels >= 3);
    assert_int_equal(count(buf, "fill=\"white\" stroke="), 1); /* 58.9 is above the cap */
    assert_non_null(strstr(buf, "stroke-dasharray"));
    assert_non_null(strstr(buf, "at or above reference noise"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heatmap_png),
        cmocka_unit_test(test_heatmap_labels_readable),
        cmocka_unit_test(test_svg_plot),
        cmocka_unit_test(test_nice_ticks),
        cmocka_unit_test(test_svg_ticks_and_cap),
    };
    return cmocka_run_group_tests_name("report_io", tests, NULL, NULL);
}
