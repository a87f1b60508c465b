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

/* A 90-degree view along (yaw, pitch), w x h pixels: base, ystep, step as the frame's lt_tile_bg. */
static void view_wh(lt_tile_bg *r, double yaw, double pitch, uint32_t *draw, float *rgba, int w, int h)
{
    double f[3] = {cos(pitch) * sin(yaw), sin(pitch), -cos(pitch) * cos(yaw)};
    double up0[3] = {0, 1, 0}, rt[3], up[3];
    if (fabs(f[1]) > 0.99) up0[1] = 0, up0[2] = -1;
    rt[0] = f[1] * up0[2] - f[2] * up0[1], rt[1] = f[2] * up0[0] - f[0] * up0[2], rt[2] = f[0] * up0[1] - f[1] * up0[0];
    double l = sqrt(rt[0] * rt[0] + rt[1] * rt[1] + rt[2] * rt[2]);
    for (int k = 0; k < 3; k++) rt[k] /= l;
    up[0] = rt[1] * f[2] - rt[2] * f[1], up[1] = rt[2] * f[0] - rt[0] * f[2], up[2] = rt[0] * f[1] - rt[1] * f[0];
    memset(r, 0, sizeof *r);
    r->x1 = w, r->y1 = h, r->stride = w, r->draw = draw, r->rgba = rgba;
    const double sx = 2.0 / w, sy = 2.0 * h / w / h; /* square pixels, 90 degrees across */
    for (int k = 0; k < 3; k++) {
        r->base[k] = (float)(f[k] - rt[k] + up[k] * (double)h / w);
        r->step[k] = (float)(rt[k] * sx);
        r->ystep[k] = (float)(-up[k] * sy);
    }
}

static void view(lt_tile_bg *r, double yaw, double pitch, uint32_t *draw, float *rgba)
{
    view_wh(r, yaw, pitch, draw, rgba, W, H);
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

/* venice_sunset and a rough dielectric to build the tables with; skips the test without the map. */
static void venice(lt_image *env, lt_material *m)
{
    const char *path = LT_TEST_DATA "/envmaps/venice_sunset_1k.hdr";
    if (access(path, R_OK) != 0) {
        print_message("SKIP: %s absent\n", path);
        skip();
    }
    char err[512];
    assert_int_equal(lt_io_load_image(path, env, NULL, err, sizeof err), 0);
    memset(m, 0, sizeof *m);
    m->s = 0.5f;
    for (int c = 0; c < 3; c++) m->r[c] = 0.04f;
}

static void test_background_vs_bilinear_source(void **state)
{
    (void)state;
    lt_image env;
    lt_material m;
    char err[512];
    venice(&env, &m);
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

/* The background's spans (render/si_shade.simd.c): at 1280 pixels across 90 degrees, where most
 * 8-pixel spans lerp (u, v) between exact knots, a row of tiles through each view against the
 * exact lookup: within 2 display codes and >= 60 dB display PSNR, and not bit-identical (the spans did run):
 * against the same tile with lt_tile_bg.exact set, so both read the very same float directions.
 * Views: the sun, the seam (looking along +z, where u wraps), the horizon, near the zenith and
 * the nadir, where spans fall back to the exact path. On venice_sunset; skips without it. */
#define SW 64
#define SH 16
#define SFULL 1280
static void test_spans_match_exact(void **state)
{
    (void)state;
    lt_image env;
    lt_material m;
    char err[512];
    venice(&env, &m);
    lt_si_opts o = {.dfmt = LT_TAB_F16, .lfmt = (lt_lfmt)-1, .lspec_size = 64, .lspec_samples = 4,
                    .diffuse = LT_SI_DIFFUSE_SH9};
    lt_si_tables t;
    assert_int_equal(lt_si_build(&t, &env, &m, 1, &o, err, sizeof err), 0);
    static uint32_t draw[SFULL * SH];
    static float rgba[4 * SW * SH], exact[4 * SW * SH];
    for (int i = 0; i < SFULL * SH; i++) draw[i] = 0xffffffffu;
    static const double views[][2] = {{0.0, 0.05}, {PI_D, 0.0}, {1.2, -0.1}, {0.3, 1.3}, {-2.0, -1.45}, {2.5, 0.7}};
    int differ = 0, worst_all = 0;
    double psnr_all = 99.0;
    for (size_t vi = 0; vi < sizeof views / sizeof views[0]; vi++) {
        lt_tile_bg full, r;
        view_wh(&full, views[vi][0], views[vi][1], draw, rgba, SFULL, SFULL * 9 / 16);
        for (int tx = 0; tx < SFULL; tx += SW) { /* a row of tiles through the middle of the view */
            r = full;
            r.x0 = tx, r.x1 = tx + SW, r.y0 = SFULL * 9 / 32, r.y1 = r.y0 + SH, r.stride = SW;
            assert_int_equal(lt_tile_background(&t.lspec, &r), SW * SH);
            r.rgba = exact, r.exact = 1;
            assert_int_equal(lt_tile_background(&t.lspec, &r), SW * SH);
            double se = 0;
            int worst = 0;
            for (int i = 0; i < SW * SH; i++)
                for (int c = 0; c < 3; c++) {
                    float a = rgba[4 * i + c], b = exact[4 * i + c];
                    differ += a != b;
                    int e = abs(lt_tonemap_to_srgb8(a, 0) - lt_tonemap_to_srgb8(b, 0));
                    worst = e > worst ? e : worst;
                    se += (double)e * e;
                }
            double p = se > 0 ? 10 * log10(255.0 * 255.0 / (se / (3.0 * SW * SH))) : 99.0;
            worst_all = worst > worst_all ? worst : worst_all;
            psnr_all = p < psnr_all ? p : psnr_all;
            if (worst > 2 || p < 60.0)
                fail_msg("view %zu tile x %d: spans against the exact lookup: %d codes, %.1f dB", vi, tx, worst, p);
        }
    }
    print_message("spans: %d of %d channel values differ from the exact lookup's bits; worst tile %d codes, %.1f dB\n",
                  differ, (int)(sizeof views / sizeof views[0]) * 3 * SFULL * SH, worst_all, psnr_all);
    assert_true(differ > 0);
    lt_si_free(&t);
    lt_image_free(&env);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_background_vs_bilinear_source),
        cmocka_unit_test(test_spans_match_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
