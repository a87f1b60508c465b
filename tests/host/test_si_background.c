/* The si background at the source's own resolution (render/si.h, lt_si_lmap.equi; docs/accuracy.md
 * part 2) against the source sampled bilinearly at pixel centres, computed here in double
 * (atan2 / acos of each primary ray, wrap in u, clamp in v): display PSNR (8-bit sRGB after the
 * PNG tone map) >= 45 dB per L format on the real venice_sunset map, looking at the sun, the
 * horizon and straight up and down. Skips when the data folder is absent. The former lookup (the
 * octahedral level 0, 64^2 here) is printed beside it for scale. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/image.h"
#include "platform/mem.h"
#include "render/si.h"
#include "render/tonemap.h"

#define W 160
#define H 90
#define PI_D 3.14159265358979323846

static void ref_bilinear(const lt_image *im, double u, double v, double rgb[3])
{
    double fx = u * im->w - 0.5, fy = v * im->h - 0.5;
    double flx = floor(fx), fly = floor(fy), tx = fx - flx, ty = fy - fly;
    int x0 = ((int)flx % im->w + im->w) % im->w, x1 = (x0 + 1) % im->w;
    int y0 = (int)fly, y1 = y0 + 1;
    y0 = y0 < 0 ? 0 : y0 > im->h - 1 ? im->h - 1 : y0;
    y1 = y1 < 0 ? 0 : y1 > im->h - 1 ? im->h - 1 : y1;
    for (int c = 0; c < 3; c++) {
        double a = im->rgb[3 * ((size_t)y0 * im->w + x0) + c], b = im->rgb[3 * ((size_t)y0 * im->w + x1) + c];
        double cc = im->rgb[3 * ((size_t)y1 * im->w + x0) + c], d = im->rgb[3 * ((size_t)y1 * im->w + x1) + c];
        double top = a + (b - a) * tx, bot = cc + (d - cc) * tx;
        rgb[c] = top + (bot - top) * ty;
    }
}

/* A 90-degree view along (yaw, pitch): base, ystep, step as the frame's lt_tile_bg. */
static void view(lt_tile_bg *r, double yaw, double pitch, uint32_t *draw, float *rgba)
{
    double f[3] = {cos(pitch) * sin(yaw), sin(pitch), -cos(pitch) * cos(yaw)};
    double up0[3] = {0, 1, 0}, rt[3], up[3];
    if (fabs(f[1]) > 0.99) up0[1] = 0, up0[2] = -1;
    rt[0] = f[1] * up0[2] - f[2] * up0[1], rt[1] = f[2] * up0[0] - f[0] * up0[2], rt[2] = f[0] * up0[1] - f[1] * up0[0];
    double l = sqrt(rt[0] * rt[0] + rt[1] * rt[1] + rt[2] * rt[2]);
    for (int k = 0; k < 3; k++) rt[k] /= l;
    up[0] = rt[1] * f[2] - rt[2] * f[1], up[1] = rt[2] * f[0] - rt[0] * f[2], up[2] = rt[0] * f[1] - rt[1] * f[0];
    memset(r, 0, sizeof *r);
    r->x1 = W, r->y1 = H, r->stride = W, r->draw = draw, r->rgba = rgba;
    const double sx = 2.0 / W, sy = 2.0 * H / W / H; /* square pixels, 90 degrees across */
    for (int k = 0; k < 3; k++) {
        r->base[k] = (float)(f[k] - rt[k] + up[k] * (double)H / W);
        r->step[k] = (float)(rt[k] * sx);
        r->ystep[k] = (float)(-up[k] * sy);
    }
}

static double psnr_view(const lt_si_lmap *map, const lt_image *env, const lt_tile_bg *r0, uint32_t *draw, float *rgba)
{
    lt_tile_bg r = *r0;
    r.draw = draw, r.rgba = rgba;
    assert_int_equal(lt_tile_background(map, &r), W * H);
    double se = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            double d[3];
            for (int k = 0; k < 3; k++) d[k] = (double)r.base[k] + (y + 0.5) * r.ystep[k] + (x + 0.5) * r.step[k];
            double len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double u = atan2(d[0], -d[2]) / (2 * PI_D) + 0.5, v = acos(d[1] / len) / PI_D, want[3];
            if (u >= 1) u -= 1;
            ref_bilinear(env, u, v, want);
            for (int c = 0; c < 3; c++) {
                double e = (double)lt_tonemap_to_srgb8(rgba[4 * (y * W + x) + c], 0) - lt_tonemap_to_srgb8(want[c], 0);
                se += e * e;
            }
        }
    double mse = se / (3.0 * W * H);
    return mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : 99.0;
}

static void test_background_vs_bilinear_source(void **state)
{
    (void)state;
    const char *path = LT_TEST_DATA "/envmaps/venice_sunset_1k.hdr";
    if (access(path, R_OK) != 0) {
        print_message("SKIP: %s absent\n", path);
        skip();
    }
    lt_image env;
    char err[512];
    assert_int_equal(lt_io_load_image(path, &env, NULL, err, sizeof err), 0);
    lt_material m;
    memset(&m, 0, sizeof m);
    m.s = 0.5f;
    for (int c = 0; c < 3; c++) m.r[c] = 0.04f;
    static uint32_t draw[W * H];
    static float rgba[4 * W * H];
    for (int i = 0; i < W * H; i++) draw[i] = 0xffffffffu; /* every pixel background */
    /* the sun (venice: low, in the -z half), the horizon both ways, up, down */
    static const double views[][2] = {{0.0, 0.05}, {PI_D, 0.0}, {1.2, -0.1}, {0.3, 1.5}, {-2.0, -1.5}};
    static const lt_tab_format dfmt[3] = {LT_TAB_F32, LT_TAB_F16, LT_TAB_U8};
    for (int f = 0; f < 3; f++) {
        lt_si_opts o = {.dfmt = dfmt[f], .lfmt = (lt_lfmt)-1, .lspec_size = 64, .lspec_samples = 4,
                        .diffuse = LT_SI_DIFFUSE_SH9};
        lt_si_tables t;
        assert_int_equal(lt_si_build(&t, &env, &m, 1, &o, err, sizeof err), 0);
        assert_int_equal(t.lspec.equi_w, env.w);
        lt_si_lmap octa = t.lspec;
        octa.equi = NULL, octa.equi_w = 0; /* the octahedral level 0 alone */
        double worst = 99, worst_octa = 99;
        for (size_t v = 0; v < sizeof views / sizeof views[0]; v++) {
            lt_tile_bg r;
            view(&r, views[v][0], views[v][1], draw, rgba);
            double p = psnr_view(&t.lspec, &env, &r, draw, rgba), q = psnr_view(&octa, &env, &r, draw, rgba);
            worst = p < worst ? p : worst;
            worst_octa = q < worst_octa ? q : worst_octa;
        }
        print_message("background %s: worst view %.1f dB display PSNR (octahedral 64^2 level 0: %.1f dB)\n",
                      lt_lfmt_name(t.lspec.fmt), worst, worst_octa);
        assert_true(worst >= 45.0);
        lt_si_free(&t);
    }
    lt_image_free(&env);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_background_vs_bilinear_source),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
