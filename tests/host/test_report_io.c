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

static void test_heatmap_png(void **state)
{
    (void)state;
    enum { W = 64, H = 32 };
    static float heat[W * H];
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) heat[y * W + x] = (float)x / (W - 1) * 0.5f;
    char path[] = "/tmp/lutra-heat-XXXXXX", err[256];
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(lt_io_write_heatmap_png(path, heat, W, H, 0, 0, err, sizeof err), 0);
    int w, h, n;
    unsigned char *img = stbi_load(path, &w, &h, &n, 4);
    assert_non_null(img);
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
    unlink(path);
    assert_int_equal(lt_io_write_heatmap_png("/nonexistent-dir/x.png", heat, W, H, 1, 0, err, sizeof err), -1);
    assert_true(strlen(err) > 0);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heatmap_png),
        cmocka_unit_test(test_svg_plot),
    };
    return cmocka_run_group_tests_name("report_io", tests, NULL, NULL);
}
