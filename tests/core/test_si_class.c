/* The material-class kernels of the si paths (render/si_class.c, render/si_shade_tmp.h) against
 * the general kernel: every class on its own materials, in every D format (f32, f16, u16, u8,
 * which also covers the three L formats f32, f16, RGB9E5) and under the options no class covers
 * (--reflect dominant|mirror|centroid|width, --env-diffuse sh9: those materials must take the general kernel),
 * on every SIMD backend this machine runs, must give the same bits as the general kernel (lt_si_shade, which is the template with
 * every feature read at run time). The class each material gets is checked against a rule made
 * here from (s, r, g, rho) alone, not from the build's fields. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/simd_backend.h"
#include "render/si.h"
#include "tables/env_image.h"

#define EW 64
#define EH 32
#define NPX 61 /* not a multiple of any lane count: the tail is exercised */
#define LEVELS 5 /* L_spec levels at s = 0, 0.25, 0.5, 0.75, 1 */

static void make_env(lt_image *im)
{
    assert_int_equal(lt_image_alloc(im, EW, EH), 0);
    for (int y = 0; y < EH; y++)
        for (int x = 0; x < EW; x++) {
            double d[3];
            lt_env_dir_from_uv((x + 0.5) / EW, (y + 0.5) / EH, d);
            double lobe = exp(12.0 * (d[0] * 0.48 + d[1] * 0.6 + d[2] * 0.64 - 1.0));
            float *p = im->rgb + 3 * ((size_t)y * EW + x);
            p[0] = (float)(0.2 + 40.0 * lobe + 0.1 * d[0]);
            p[1] = (float)(0.3 + 20.0 * lobe + 0.2 * d[1]);
            p[2] = (float)(0.5 + 10.0 * lobe);
        }
}

typedef struct {
    float s, rho[3], r[3], g[3];
} mdef;

#define GREY3(v) {v, v, v}
static const mdef defs[] = {
    /* one level (s on a level) */
    {0.5f, {0.8f, 0.5f, 0.2f}, GREY3(0.04f), GREY3(0.0f)},        /* dielectric */
    {0.5f, {0.6f, 0.6f, 0.6f}, {0.5f, 0.3f, 0.2f}, {0.5f, 0.4f, 0.3f}}, /* semiconductor */
    {0.5f, GREY3(0.0f), {0.955f, 0.638f, 0.538f}, {0.9f, 0.6f, 0.5f}},  /* conductor */
    {0.5f, GREY3(0.0f), GREY3(0.04f), GREY3(0.0f)},               /* diffuse-free (clear coat) */
    {1.0f, GREY3(0.3f), GREY3(0.04f), GREY3(0.0f)},               /* dielectric, the last level */
    /* two levels (s between levels) */
    {0.6f, {0.8f, 0.5f, 0.2f}, GREY3(0.04f), GREY3(0.0f)},
    {0.6f, {0.6f, 0.6f, 0.6f}, {0.5f, 0.3f, 0.2f}, {0.5f, 0.4f, 0.3f}},
    {0.6f, GREY3(0.0f), {0.955f, 0.638f, 0.538f}, {0.9f, 0.6f, 0.5f}},
    {0.6f, GREY3(0.0f), GREY3(0.04f), GREY3(0.0f)},
    {0.9f, GREY3(0.5f), GREY3(0.9f), GREY3(0.99f)}, /* grey conductor-like, with a thin diffuse */
    /* mirrors */
    {0.0f, GREY3(0.8f), GREY3(0.04f), GREY3(0.0f)},
    {0.0f, {0.5f, 0.4f, 0.3f}, {0.5f, 0.3f, 0.2f}, {0.3f, 0.3f, 0.2f}},
    {0.0f, GREY3(0.0f), GREY3(0.9f), GREY3(0.0f)},
    {0.0f, GREY3(0.0f), {0.955f, 0.638f, 0.538f}, {0.9f, 0.6f, 0.5f}},
    {0.0f, GREY3(0.0f), GREY3(0.9f), GREY3(1.0f)}, /* g = 1: no diffuse even with rho */
    /* r = g = 0 still reflects at grazing angles (the SS lobe exists): a dielectric */
    {0.5f, GREY3(0.9f), GREY3(0.0f), GREY3(0.0f)},
    /* s below the first level: the default lookup reads octahedral level 0 (a class); under
     * --reflect centroid the source under a second level (the general kernel) */
    {0.1f, GREY3(0.5f), GREY3(0.04f), GREY3(0.0f)},
};
#define NM ((int)(sizeof defs / sizeof defs[0]))

/* The tables' options: the defaults in every format, and the options no class covers. */
typedef struct {
    lt_tab_format dfmt;
    lt_si_reflect reflect;
    lt_si_diffuse diffuse;
} config;
static const config configs[] = {
    {LT_TAB_F32, LT_SI_REFLECT_TAPS, LT_SI_DIFFUSE_MAP},      {LT_TAB_F16, LT_SI_REFLECT_TAPS, LT_SI_DIFFUSE_MAP},
    {LT_TAB_U16, LT_SI_REFLECT_TAPS, LT_SI_DIFFUSE_MAP},      {LT_TAB_U8, LT_SI_REFLECT_TAPS, LT_SI_DIFFUSE_MAP},
    {LT_TAB_U16, LT_SI_REFLECT_DOMINANT, LT_SI_DIFFUSE_MAP},  {LT_TAB_F32, LT_SI_REFLECT_MIRROR, LT_SI_DIFFUSE_MAP},
    {LT_TAB_U16, LT_SI_REFLECT_CENTROID, LT_SI_DIFFUSE_MAP},  {LT_TAB_F32, LT_SI_REFLECT_WIDTH, LT_SI_DIFFUSE_MAP},
    {LT_TAB_U16, LT_SI_REFLECT_TAPS, LT_SI_DIFFUSE_SH9},
};
#define NCFG ((int)(sizeof configs / sizeof configs[0]))

/* The class from (s, r, g, rho) and the options, independently of the build. */
static lt_si_class expect_class(const mdef *d, const config *cf)
{
    const int grey = d->r[0] == d->r[1] && d->r[1] == d->r[2] && d->g[0] == d->g[1] && d->g[1] == d->g[2];
    int diffuse = 0;
    for (int c = 0; c < 3; c++) diffuse |= d->rho[c] > 0 && d->g[c] < 1;
    if (cf->diffuse != LT_SI_DIFFUSE_MAP && (d->s > 0 || diffuse)) return LT_SI_CLASS_GENERAL;
    if (d->s == 0) return LT_SI_CLASS_MIRROR;
    /* rough: the default lookup (per-pixel level, two taps) only, wherever s lies between levels */
    if (cf->reflect != LT_SI_REFLECT_TAPS) return LT_SI_CLASS_GENERAL;
    if (diffuse) return grey ? LT_SI_CLASS_DIELECTRIC : LT_SI_CLASS_SEMICONDUCTOR;
    return grey ? LT_SI_CLASS_DIFFUSE_FREE : LT_SI_CLASS_CONDUCTOR;
}

/* Points on a unit sphere seen from (0, 0, 4), normals the sphere's own, jittered, some turned
 * away (mu clamps to 0) and one zero (the kernel's fallback). */
static void make_pixels(float *p[3], float *n[3], unsigned seed)
{
    srand(seed);
    for (int i = 0; i < 64; i++) {
        double th = 3.14159 * rand() / RAND_MAX, ph = 6.28318 * rand() / RAND_MAX;
        double x = sin(th) * cos(ph), y = cos(th), z = fabs(sin(th) * sin(ph));
        p[0][i] = (float)x, p[1][i] = (float)y, p[2][i] = (float)z;
        double j = (i % 7 == 3) ? -1.0 : 1.0;
        n[0][i] = (float)(j * x + 0.05 * (rand() / (double)RAND_MAX - 0.5));
        n[1][i] = (float)(j * y + 0.05 * (rand() / (double)RAND_MAX - 0.5));
        n[2][i] = (float)(j * z);
    }
    n[0][9] = n[1][9] = n[2][9] = 0.0f;
}

static void test_classes_match_general(void **state)
{
    (void)state;
    lt_image env;
    make_env(&env);
    lt_material mats[NM];
    memset(mats, 0, sizeof mats);
    for (int m = 0; m < NM; m++) {
        mats[m].s = defs[m].s;
        for (int c = 0; c < 3; c++) mats[m].rho[c] = defs[m].rho[c], mats[m].r[c] = defs[m].r[c], mats[m].g[c] = defs[m].g[c];
    }
    static float buf[6][64];
    float *p[3] = {buf[0], buf[1], buf[2]}, *n[3] = {buf[3], buf[4], buf[5]};
    make_pixels(p, n, 15);
    static float gen[3][64], rgba[4 * 64];
    int32_t pix[64];
    for (int i = 0; i < 64; i++) pix[i] = i;
    const float eye[3] = {0.0f, 0.0f, 4.0f};
    const lt_simd_backend saved = lt_simd_active();
    int seen[LT_SI_CLASSES] = {0}, runs = 0;
    for (int f = 0; f < NCFG; f++) {
        const config *cf = &configs[f];
        lt_si_opts o = {.dfmt = cf->dfmt, .lfmt = lt_si_default_lfmt(cf->dfmt), .lspec_size = 16, .lspec_samples = 8,
                        .lspec_levels = LEVELS, .diffuse_size = 8, .reflect = cf->reflect, .diffuse = cf->diffuse};
        lt_si_tables t;
        char err[256];
        assert_int_equal(lt_si_build(&t, &env, mats, NM, &o, err, sizeof err), 0);
        for (int m = 0; m < NM; m++) {
            const lt_si_class want = expect_class(&defs[m], cf);
            const int k = lt_si_kernel_of(&t, m);
            if (lt_si_kernel_class(k) != want)
                fail_msg("config %d material %d: kernel %d (%s), expected %s", f, m, k,
                         lt_si_class_name(lt_si_kernel_class(k)), lt_si_class_name(want));
            seen[want]++;
            for (int b = 0; b < LT_SIMD_COUNT; b++) {
                if (!lt_simd_available((lt_simd_backend)b)) continue;
                lt_simd_set((lt_simd_backend)b);
                float *out[3] = {gen[0], gen[1], gen[2]};
                lt_si_shade(&t, m, NPX, (const float *const *)p, (const float *const *)n, eye, out);
                memset(rgba, 0xff, sizeof rgba);
                lt_si_shade_rgba(&t, m, NPX, (const float *const *)p, (const float *const *)n, eye, pix, rgba);
                for (int i = 0; i < NPX; i++)
                    for (int c = 0; c < 3; c++)
                        if (memcmp(&rgba[4 * i + c], &gen[c][i], sizeof(float)) != 0)
                            fail_msg("%s, config %d, material %d (%s), pixel %d channel %d: %.9g vs general %.9g",
                                     lt_simd_name((lt_simd_backend)b), f, m, lt_si_class_name(want), i, c,
                                     (double)rgba[4 * i + c], (double)gen[c][i]);
                /* and they are images, not zeros: every pixel facing the eye is lit */
                assert_true(rgba[4 * 0 + 0] + rgba[4 * 0 + 1] + rgba[4 * 0 + 2] > 0);
                runs++;
            }
        }
        lt_si_free(&t);
    }
    lt_simd_set(saved);
    for (int c = 0; c < LT_SI_CLASSES; c++) assert_true(seen[c] > 0);
    printf("si classes: %d (material, format, backend) runs bit-identical to the general kernel\n", runs);
    lt_image_free(&env);
}

/* Grey is read from the slices: a material whose channels differ in r by one float step is not
 * grey, and the class kernel for it stays chromatic (it would be wrong otherwise). */
static void test_grey_is_exact(void **state)
{
    (void)state;
    lt_image env;
    make_env(&env);
    lt_material mats[2];
    memset(mats, 0, sizeof mats);
    for (int m = 0; m < 2; m++) {
        mats[m].s = 0.5f;
        for (int c = 0; c < 3; c++) mats[m].rho[c] = 0.5f, mats[m].r[c] = 0.5f;
    }
    mats[1].r[2] = nextafterf(0.5f, 1.0f);
    lt_si_opts o = {.dfmt = LT_TAB_F32, .lfmt = LT_LFMT_F32, .lspec_size = 16, .lspec_samples = 8,
                    .lspec_levels = LEVELS, .diffuse_size = 8};
    lt_si_tables t;
    char err[256];
    assert_int_equal(lt_si_build(&t, &env, mats, 2, &o, err, sizeof err), 0);
    assert_int_equal(t.mat[0].grey, 1);
    assert_int_equal(t.mat[1].grey, 0);
    assert_int_equal(lt_si_kernel_class(lt_si_kernel_of(&t, 1)), LT_SI_CLASS_SEMICONDUCTOR);
    lt_si_free(&t);
    lt_image_free(&env);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_classes_match_general),
        cmocka_unit_test(test_grey_is_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
