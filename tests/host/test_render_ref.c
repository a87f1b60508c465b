/* The split integral against the reference: si-f32 against `is` at high spp through the same frame
 * renderer, on a diffuse-only sphere (the diffuse split is exact: what remains is the SH9 error of
 * L_d and the Monte Carlo noise) and on a metal-only sphere (the n = v = r split-sum error of the
 * single-scattering lobe), under the studio environment without its sun (a smooth map, so the
 * reference converges at 256 spp). And the white furnace of `is` itself. Stated bounds beside
 * each check; docs/render.md records the measured values. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/threads.h"
#include "render/frame.h"
#include "render/is.h"
#include "tables/env_dist.h"
#include "tables/env_mip.h"
#include "tables/env_studio.h"
#include "tables/lmap_spec.h"

#define W 40
#define H 40
#define PI_D 3.14159265358979323846

typedef struct scene1 {
    float *pos, *nrm;
    uint32_t *idx;
    uint32_t nv, nt;
    lt_render_draw draw;
    lt_render_scene sc;
    lt_material mat;
} scene1;

static void scene_make(scene1 *s, const lt_material *m)
{
    memset(s, 0, sizeof *s);
    int seg = 48, rows = seg / 2;
    s->nv = (uint32_t)((rows + 1) * (seg + 1));
    s->nt = (uint32_t)(2 * seg * rows);
    s->pos = malloc(sizeof(float) * 3 * s->nv);
    s->nrm = malloc(sizeof(float) * 3 * s->nv);
    s->idx = malloc(sizeof(uint32_t) * 3 * s->nt);
    for (int r = 0; r <= rows; r++)
        for (int c = 0; c <= seg; c++) {
            double th = PI_D * r / rows, ph = 2 * PI_D * c / seg;
            float *p = s->pos + 3 * (r * (seg + 1) + c);
            p[0] = (float)(sin(th) * sin(ph));
            p[1] = (float)cos(th);
            p[2] = (float)(sin(th) * cos(ph));
            memcpy(s->nrm + 3 * (r * (seg + 1) + c), p, 3 * sizeof(float));
        }
    uint32_t *t = s->idx;
    for (int r = 0; r < rows; r++)
        for (int c = 0; c < seg; c++) {
            uint32_t a = (uint32_t)(r * (seg + 1) + c), b = a + 1, d = a + (uint32_t)(seg + 1), e = d + 1;
            *t++ = a, *t++ = d, *t++ = b;
            *t++ = b, *t++ = d, *t++ = e;
        }
    s->mat = *m;
    s->draw.raster = (lt_raster_draw){s->pos, s->idx, s->nv, s->nt, {0}, 1};
    lt_raster_mat_identity(s->draw.raster.model);
    s->draw.normals = s->nrm;
    s->draw.material = 0;
    s->sc.draws = &s->draw;
    s->sc.ndraws = 1;
    s->sc.materials = &s->mat;
    s->sc.nmaterials = 1;
    float eye[3] = {0, 0, 3.0f}, at[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(s->sc.camera.raster.view, eye, at, up);
    lt_raster_mat_perspective(s->sc.camera.raster.proj, 45.0, 1.0, 0.1, 100.0);
    memcpy(s->sc.camera.eye, eye, sizeof eye);
    s->sc.camera.fov_deg = 45;
}

static void scene_free(scene1 *s)
{
    free(s->pos);
    free(s->nrm);
    free(s->idx);
}

static int smooth_kind = 1;

static void env_smooth(lt_image *env)
{
    assert_int_equal(lt_image_alloc(env, 128, 64), 0);
    for (int y = 0; y < env->h; y++)
        for (int x = 0; x < env->w; x++) {
            double d[3], rgb[3];
            lt_env_dir_from_uv((x + 0.5) / env->w, (y + 0.5) / env->h, d);
            if (smooth_kind == 0) {
                lt_env_studio_radiance(d, 0, rgb);
            } else {
                rgb[0] = 1.0 + 0.8 * d[1] + 0.3 * d[0];
                rgb[1] = 1.0 + 0.6 * d[1] - 0.2 * d[2];
                rgb[2] = 1.0 + 0.4 * d[1] * d[1] + 0.2 * d[0] * d[2];
                /* kind 2: with sharp-edged strips, softboxes whose edges a grazing lobe smears */
                double strip = smooth_kind == 2 && ((d[1] > 0.3 && d[1] < 0.45) || fabs(d[0]) < 0.12) ? 6.0 : 0.0;
                for (int c = 0; c < 3; c++) rgb[c] += strip;
            }
            for (int c = 0; c < 3; c++) env->rgb[3 * (y * env->w + x) + c] = (float)rgb[c];
        }
}

/* Renders the sphere with si-f32 and with is at spp; returns the relative mean absolute error
 * sum|si - is| / sum is over covered pixels, and the worst per-pixel |si - is| / mean(is). */
static void compare_rf(const lt_material *m, const lt_image *env, int spp, lt_si_reflect rf, double *rel_mean, double *rel_max,
                       lt_pool *pool)
{
    scene1 s;
    scene_make(&s, m);
    char err[256];
    lt_si_tables t;
    lt_si_opts o = {LT_TAB_F32, (lt_lfmt)-1, 64, 128, 0, pool, rf, LT_SI_DIFFUSE_MAP, 0, LT_MODEL_DEFAULT};
    assert_int_equal(lt_si_build(&t, env, &s.mat, 1, &o, err, sizeof err), 0);
    lt_frame_config fc = {W, H, 32, pool ? lt_pool_threads(pool) : 1, LT_AOV_DRAW | LT_AOV_ID, LT_COLOR_F32, 0};
    lt_frame *a = lt_frame_create(&fc, err, sizeof err), *b = lt_frame_create(&fc, err, sizeof err);
    assert_non_null(a);
    assert_non_null(b);
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_F32, .si = &t}, err, sizeof err);
    assert_non_null(sh);
    assert_int_equal(lt_frame_render(a, &s.sc, sh, pool, err, sizeof err), 0);
    lt_path_release(sh);

    lt_env_dist dist;
    assert_int_equal(lt_env_dist_build(&dist, env), 0);
    lt_is_mat im;
    assert_int_equal(lt_is_mats_prepare(&s.mat, 1, LT_MODEL_DEFAULT, &im), 0);
    lt_is_ctx isc = {env, &dist, NULL, 0, 0, 0, 0};
    lt_path *shi = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_IS, .nmat = 1, .spp = spp, .seed = 7, .is = &isc,
                                                   .is_mats = &im, .background = &t.lspec},
                                   err, sizeof err);
    assert_non_null(shi);
    assert_int_equal(lt_frame_render(b, &s.sc, shi, pool, err, sizeof err), 0);
    lt_path_release(shi);
    const float *x = lt_frame_rgba(a), *y = lt_frame_rgba(b);
    const uint32_t *dr = lt_frame_draw(a);
    double se = 0, sr = 0, worst = 0;
    long n = 0;
    for (int i = 0; i < W * H; i++) {
        if (dr[i] == LT_RASTER_NONE) continue;
        for (int c = 0; c < 3; c++) {
            assert_true(isfinite(x[4 * i + c]) && isfinite(y[4 * i + c]));
            se += fabs((double)x[4 * i + c] - y[4 * i + c]);
            sr += y[4 * i + c];
        }
        n++;
    }
    double mean = sr / (3.0 * n);
    for (int i = 0; i < W * H; i++) {
        if (dr[i] == LT_RASTER_NONE) continue;
        for (int c = 0; c < 3; c++) {
            double e = fabs((double)x[4 * i + c] - y[4 * i + c]) / mean;
            if (e > worst) worst = e;
        }
    }
    *rel_mean = se / sr;
    *rel_max = worst;
    lt_env_dist_free(&dist);
    lt_frame_destroy(a);
    lt_frame_destroy(b);
    lt_si_free(&t);
    scene_free(&s);
}

static void compare(const lt_material *m, const lt_image *env, int spp, double *rel_mean, double *rel_max, lt_pool *pool)
{
    compare_rf(m, env, spp, LT_SI_REFLECT_DOMINANT, rel_mean, rel_max, pool);
}

static void test_diffuse_sphere(void **state)
{
    (void)state;
    lt_image env;
    env_smooth(&env);
    lt_pool *pool = lt_pool_create(2);
    /* r = 0: the specular lobes carry only the grazing Fresnel; rho = 0.8 diffuse */
    lt_material m = {{0.8f, 0.8f, 0.8f}, 1.0f, {0.0f, 0.0f, 0.0f}, {0, 0, 0}};
    double mean, mx;
    compare(&m, &env, 256, &mean, &mx, pool);
    print_message("diffuse sphere: si-f32 vs is 256 spp: mean |diff| / mean = %.4f, worst pixel %.4f of the mean\n", mean, mx);
    /* bounds: the map is quadratic in the direction, so SH9 holds it exactly and what remains is
     * Monte Carlo noise at 256 spp and the mu-slice interpolation: measured 0.33% mean, 2.7% worst */
    assert_true(mean < 0.01);
    assert_true(mx < 0.06);
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

static void test_metal_sphere(void **state)
{
    (void)state;
    lt_image env;
    env_smooth(&env);
    lt_pool *pool = lt_pool_create(2);
    lt_material m = {{0, 0, 0}, 0.5f, {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}};
    double mean, mx;
    compare(&m, &env, 256, &mean, &mx, pool);
    print_message("metal sphere (s 0.5): si-f32 vs is 256 spp: mean |diff| / mean = %.4f, worst pixel %.4f of the mean\n", mean, mx);
    /* the split-sum (n = v = r) error of the single-scattering lobe, largest at grazing angles:
     * measured 1.6% mean, 11% at the worst (silhouette) pixel read along the dominant direction
     * (2.3% and 27% along the mirror direction) */
    assert_true(mean < 0.03);
    assert_true(mx < 0.25);
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

/* Reading L_spec along the dominant direction mix(R, n, s^2) instead of R (render/si.h) must bring
 * rough metal closer to the reference, on average and at the worst (grazing) pixel. */
static void test_dominant_direction(void **state)
{
    (void)state;
    lt_image env;
    env_smooth(&env);
    lt_pool *pool = lt_pool_create(2);
    for (int k = 0; k < 2; k++) {
        float s = k ? 0.8f : 0.5f;
        lt_material m = {{0, 0, 0}, s, {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}};
        double md, xd, mm, xm, mc, xc;
        compare_rf(&m, &env, 256, LT_SI_REFLECT_DOMINANT, &md, &xd, pool);
        compare_rf(&m, &env, 256, LT_SI_REFLECT_MIRROR, &mm, &xm, pool);
        compare_rf(&m, &env, 256, LT_SI_REFLECT_CENTROID, &mc, &xc, pool);
        print_message("metal sphere (s %.1f): mean |diff| / mean: dominant %.4f, mirror %.4f, centroid %.4f; "
                      "worst pixel %.4f, %.4f, %.4f\n", (double)s, md, mm, mc, xd, xm, xc);
        assert_true(md < mm);
        assert_true(xd < xm);
        /* the centroid direction, the default: a smaller worst pixel at both s, and a mean at most
         * 5 % above the dominant one's (measured: 0.0088 vs 0.0157 at s 0.5, 0.0077 vs 0.0075 at 0.8) */
        assert_true(xc < xd);
        assert_true(mc < 1.05 * md);
    }
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

/* The lobe's width and taps (--reflect taps, the default; render/si_lobe_width.c) against the
 * centroid at the material's own level, on a map of sharp-edged strips, where the centroid blurs
 * a grazing reflection across the plane of n and v by about 1/mu too much: the mean and the worst
 * pixel both fall at s = 0.3, where the chart's error lived (docs/accuracy.md part 3b). */
static void test_lobe_width(void **state)
{
    (void)state;
    smooth_kind = 2;
    lt_image env;
    env_smooth(&env);
    lt_pool *pool = lt_pool_create(2);
    lt_material m = {{0, 0, 0}, 0.3f, {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}};
    double mt, xt, mw, xw, mc, xc;
    compare_rf(&m, &env, 256, LT_SI_REFLECT_TAPS, &mt, &xt, pool);
    compare_rf(&m, &env, 256, LT_SI_REFLECT_WIDTH, &mw, &xw, pool);
    compare_rf(&m, &env, 256, LT_SI_REFLECT_CENTROID, &mc, &xc, pool);
    print_message("metal sphere (s 0.3) under strips: mean |diff| / mean: taps %.4f, width %.4f, centroid %.4f; "
                  "worst pixel %.4f, %.4f, %.4f\n", mt, mw, mc, xt, xw, xc);
    assert_true(mt < mc);
    assert_true(mw < mc);
    assert_true(xt < xc);
    smooth_kind = 1;
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

/* The same comparison under the studio map without its sun (softboxes of radiance 10..40 with
 * sharp edges): printed for docs/render.md, not asserted, since SH9 rings on those edges. */
static void test_studio_report(void **state)
{
    (void)state;
    smooth_kind = 0;
    lt_image env;
    env_smooth(&env);
    lt_pool *pool = lt_pool_create(2);
    lt_material d = {{0.8f, 0.8f, 0.8f}, 1.0f, {0.0f, 0.0f, 0.0f}, {0, 0, 0}};
    lt_material m = {{0, 0, 0}, 0.5f, {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}};
    double mean, mx;
    compare(&d, &env, 256, &mean, &mx, pool);
    print_message("studio (no sun), diffuse sphere: mean |diff| / mean = %.4f, worst %.4f\n", mean, mx);
    compare(&m, &env, 256, &mean, &mx, pool);
    print_message("studio (no sun), metal sphere: mean |diff| / mean = %.4f, worst %.4f\n", mean, mx);
    smooth_kind = 1;
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

static void test_is_furnace(void **state)
{
    (void)state;
    lt_image env;
    assert_int_equal(lt_image_alloc(&env, 64, 32), 0);
    for (int i = 0; i < 64 * 32 * 3; i++) env.rgb[i] = 1.0f;
    lt_pool *pool = lt_pool_create(2);
    lt_material m = {{1, 1, 1}, 0.5f, {0.04f, 0.04f, 0.04f}, {0, 0, 0}};
    scene1 s;
    scene_make(&s, &m);
    lt_env_dist dist;
    assert_int_equal(lt_env_dist_build(&dist, &env), 0);
    lt_is_mat im;
    assert_int_equal(lt_is_mats_prepare(&s.mat, 1, LT_MODEL_DEFAULT, &im), 0);
    lt_is_ctx isc = {&env, &dist, NULL, 0, 0, 0, 0};
    /* background map: a 1-level mirror map of the environment */
    lt_env_pyramid pyr;
    assert_int_equal(lt_env_pyramid_build(&pyr, &env), 0);
    lt_lspec_opts lo = {16, 1, 1, NULL, NULL, NULL};
    lt_lmap m0;
    assert_int_equal(lt_lspec_build(&m0, &pyr, &lo), 0);
    lt_si_lmap bg;
    assert_int_equal(lt_si_lmap_from(&bg, &m0, LT_LFMT_F32), 0);
    lt_lmap_free(&m0);
    char err[256];
    lt_frame_config fc = {W, H, 32, 2, LT_AOV_DRAW, LT_COLOR_F32, 0};
    lt_frame *fr = lt_frame_create(&fc, err, sizeof err);
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_IS, .nmat = 1, .spp = 256, .seed = 3, .is = &isc,
                                                  .is_mats = &im, .background = &bg},
                                  err, sizeof err);
    assert_non_null(sh);
    assert_int_equal(lt_frame_render(fr, &s.sc, sh, pool, err, sizeof err), 0);
    lt_path_release(sh);
    const float *px = lt_frame_rgba(fr);
    double worst = 0, sum = 0;
    long n = 0;
    for (int i = 0; i < W * H * 4; i++) {
        if (i % 4 == 3) continue;
        double e = fabs(px[i] - 1.0);
        worst = e > worst ? e : worst;
        sum += px[i];
        n++;
    }
    print_message("is furnace 256 spp: worst |L - 1| = %.4f, mean L = %.5f\n", worst, sum / n);
    assert_true(worst < 0.05);          /* per pixel: Monte Carlo noise at 256 spp */
    assert_true(fabs(sum / n - 1) < 5e-3); /* mean: unbiased */
    lt_frame_destroy(fr);
    lt_si_lmap_free(&bg);
    lt_env_pyramid_free(&pyr);
    lt_env_dist_free(&dist);
    scene_free(&s);
    lt_pool_destroy(pool);
    lt_image_free(&env);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_diffuse_sphere),
        cmocka_unit_test(test_metal_sphere),
        cmocka_unit_test(test_dominant_direction),
        cmocka_unit_test(test_lobe_width),
        cmocka_unit_test(test_studio_report),
        cmocka_unit_test(test_is_furnace),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
