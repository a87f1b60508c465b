/* si-fixed (render/si_fixed.h): the arithmetic error against si-u16 on the chart (PSNR >= 60 dB,
 * peak 1, covered pixels), bit-identical output on every SIMD backend and thread count, the
 * integer octahedral map against double, and finite, saturating output under a huge
 * environment. Small frames and maps so the suite stays well under a second natively; it
 * prints the FNV-1a checksum of its si-fixed image (the same on every target). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "platform/threads.h"
#include "render/frame.h"
#include "render/metrics.h"
#include "render/si_fixed.h"
#include "render/chart_scene.h"
#include "tables/env_image.h"
#include "tables/env_studio.h"

#define W 192
#define H 108

static uint64_t fnv1a(const void *p, size_t n)
{
    const unsigned char *b = p;
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

typedef struct fix {
    lt_chart_scene ch;
    lt_image env;
    lt_si_tables si;
} fix;

static void fix_make(fix *f, float sun_scale)
{
    assert_int_equal(lt_chart_scene_make(&f->ch, 16, W, H), 0);
    assert_int_equal(lt_env_studio_make(&f->env, 128, 64), 0);
    if (sun_scale != 1.0f)
        for (int i = 0; i < 128 * 64 * 3; i++) f->env.rgb[i] *= sun_scale;
    lt_si_opts o = {.dfmt = LT_TAB_U16, .lfmt = (lt_lfmt)-1, .lspec_size = 64, .lspec_samples = 16};
    char err[256];
    assert_int_equal(lt_si_build(&f->si, &f->env, f->ch.mats, 49, &o, err, sizeof err), 0);
}

static void fix_free(fix *f)
{
    lt_si_free(&f->si);
    lt_image_free(&f->env);
    lt_chart_scene_free(&f->ch);
}

static float *render(const fix *f, lt_render_path p, int threads)
{
    char err[256];
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = W, .height = H, .workers = threads, .aovs = LT_AOV_DRAW}, err, sizeof err);
    assert_non_null(fr);
    lt_pool *pool = threads > 1 ? lt_pool_create(threads) : NULL;
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = p, .si = &f->si}, err, sizeof err);
    assert_non_null(sh);
    assert_int_equal(lt_frame_render(fr, &f->ch.scene, sh, pool, err, sizeof err), 0);
    lt_path_release(sh);
    float *img = malloc(sizeof(float) * 4 * W * H);
    memcpy(img, lt_frame_rgba(fr), sizeof(float) * 4 * W * H);
    if (pool) lt_pool_destroy(pool);
    lt_frame_destroy(fr);
    return img;
}

static uint8_t *covered_mask(const fix *f)
{
    char err[256];
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = W, .height = H, .workers = 1, .aovs = LT_AOV_DRAW}, err, sizeof err);
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_FIXED, .si = &f->si}, err, sizeof err);
    assert_non_null(sh);
    assert_int_equal(lt_frame_render(fr, &f->ch.scene, sh, NULL, err, sizeof err), 0);
    lt_path_release(sh);
    uint8_t *m = malloc(W * H);
    const uint32_t *d = lt_frame_draw(fr);
    for (int i = 0; i < W * H; i++) m[i] = d[i] != 0xffffffffu;
    lt_frame_destroy(fr);
    return m;
}

static void test_psnr_vs_u16(void **state)
{
    (void)state;
    fix f;
    fix_make(&f, 1.0f);
    /* si-fixed keeps the octahedral mirror level (docs/accuracy.md part 2): its arithmetic is
     * measured against si-u16 reading that same level, the equirect source switched off */
    void *equi = f.si.lspec.equi;
    f.si.lspec.equi = NULL;
    /* nor the lobe's width and taps (--reflect taps, the default): si-fixed reads each material's
     * own levels along the centroid, which si-u16 does with lw off (--reflect centroid) */
    int lw[49];
    for (int m = 0; m < f.si.nmat; m++) f.si.mat[m].equi = 0, lw[m] = f.si.mat[m].lw, f.si.mat[m].lw = 0;
    float *a = render(&f, LT_PATH_SI_FIXED, 1), *b = render(&f, LT_PATH_SI_U16, 1);
    f.si.lspec.equi = equi;
    for (int m = 0; m < f.si.nmat; m++) f.si.mat[m].lw = lw[m];
    uint8_t *mask = covered_mask(&f);
    lt_metrics m;
    assert_int_equal(lt_metrics_compare(a, b, W, H, 4, mask, &m, NULL), 0);
    printf("si-fixed vs si-u16 (chart %dx%d, studio 128x64, L_spec 64): PSNR %.2f dB, RMSE %.3e, max %.3e, %llu px\n",
           W, H, m.psnr, m.rmse, m.max, (unsigned long long)m.pixels);
    assert_true(m.pixels > 1000);
    assert_true(m.psnr >= 60.0);
    /* the background too (environment level 0 along the primary rays) */
    for (int i = 0; i < W * H; i++) mask[i] = !mask[i];
    assert_int_equal(lt_metrics_compare(a, b, W, H, 4, mask, &m, NULL), 0);
    printf("background: RMSE %.3e, max %.3e\n", m.rmse, m.max);
    assert_true(m.max < 1e-2);
    printf("si-fixed fnv1a %016llx\n", (unsigned long long)fnv1a(a, sizeof(float) * 4 * W * H));
    free(a);
    free(b);
    free(mask);
    fix_free(&f);
}

static void test_bit_identical_backends_threads(void **state)
{
    (void)state;
    fix f;
    fix_make(&f, 1.0f);
    lt_simd_backend keep = lt_simd_active();
    lt_simd_set(LT_SIMD_SCALAR);
    float *ref = render(&f, LT_PATH_SI_FIXED, 1);
    for (int b = 0; b < LT_SIMD_COUNT; b++) {
        if (!lt_simd_available((lt_simd_backend)b)) continue;
        lt_simd_set((lt_simd_backend)b);
        for (int th = 1; th <= 2; th++) {
            float *img = render(&f, LT_PATH_SI_FIXED, th);
            assert_memory_equal(img, ref, sizeof(float) * 4 * W * H);
            free(img);
        }
    }
    lt_simd_set(keep);
    free(ref);
    fix_free(&f);
}

/* every component magnitude, against the double octahedral map of tables/lmap.h */
static void test_octa_texel(void **state)
{
    (void)state;
    uint64_t s = 12345;
    double worst = 0;
    const int32_t N = 256;
    for (int i = 0; i < 200000; i++) {
        double d[3];
        int64_t q[3];
        int e = (int)(i % 50);
        for (int k = 0; k < 3; k++) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            d[k] = ((double)(s >> 11) / 9007199254740992.0 * 2.0 - 1.0);
            q[k] = (int64_t)llround(d[k] * ldexp(1.0, 10 + e));
            d[k] = (double)q[k];
        }
        if (!q[0] && !q[1] && !q[2]) continue;
        double l1 = fabs(d[0]) + fabs(d[1]) + fabs(d[2]), a = d[0] / l1, b = d[2] / l1;
        if (d[1] < 0) {
            double fa = (1 - fabs(b)) * (a < 0 ? -1 : 1), fb = (1 - fabs(a)) * (b < 0 ? -1 : 1);
            a = fa, b = fb;
        }
        double ux = ((a + 1) / 2 * N + 0.5) * 65536, uy = ((b + 1) / 2 * N + 0.5) * 65536;
        int32_t x, y;
        lt_sifx_octa_texel(q, N, &x, &y);
        double ex = fabs(x - ux), ey = fabs(y - uy);
        worst = ex > worst ? ex : worst;
        worst = ey > worst ? ey : worst;
    }
    printf("octa texel (N = 256): max error %.3f Q16 LSB of texel space\n", worst);
    assert_true(worst <= 1.0);
}

/* a 20x brighter studio (sun 100000 > the RGBM16 range): finite, >= 0, saturated not wrapped */
static void test_huge_environment(void **state)
{
    (void)state;
    fix f;
    fix_make(&f, 20.0f);
    float *a = render(&f, LT_PATH_SI_FIXED, 1);
    for (int i = 0; i < W * H * 4; i++) assert_true(isfinite(a[i]) && a[i] >= 0 && a[i] <= 32768.0f);
    free(a);
    fix_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_psnr_vs_u16),
        cmocka_unit_test(test_bit_identical_backends_threads),
        cmocka_unit_test(test_octa_texel),
        cmocka_unit_test(test_huge_environment),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
