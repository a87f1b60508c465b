/* The si paths' L_ms and L_d maps (render/si_diffuse.c) against an independent evaluation: the
 * environment convolved by direct summation over its own texels with kernels made here from
 * shading/model.h's closed entry points (K_ms = (1 - lt_model_E) mu, K_d = (1 - lt_model_Espec_ex) mu, per
 * channel r), not from the bake's quadrature nodes; and the sharing of maps between materials
 * with equal kernels. Stated bound (docs/accuracy.md): relative error < 3 % per channel at random
 * normals on a smooth environment with a bright lobe; a 32^2 map from a 64 x 32 source. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "render/si.h"
#include "shading/model.h"
#include "tables/env_image.h"
#include "tables/lmap.h"

#define EW 64
#define EH 32
#define KT 129 /* kernel table nodes in mu, here */

/* Smooth, with a bright soft lobe (peak about 20 times the floor) and colour. */
static void make_env(lt_image *im)
{
    assert_int_equal(lt_image_alloc(im, EW, EH), 0);
    const double L[3] = {0.48, 0.6, 0.64};
    for (int y = 0; y < EH; y++)
        for (int x = 0; x < EW; x++) {
            double d[3];
            lt_env_dir_from_uv((x + 0.5) / EW, (y + 0.5) / EH, d);
            double c = d[0] * L[0] + d[1] * L[1] + d[2] * L[2];
            double lobe = exp(8.0 * (c - 1.0));
            float *p = im->rgb + 3 * ((size_t)y * EW + x);
            p[0] = (float)(0.2 + 4.0 * lobe);
            p[1] = (float)(0.3 + 2.0 * lobe + 0.2 * d[1]);
            p[2] = (float)(0.5 + 1.0 * lobe);
        }
}

static double ktab_at(const double *k, double mu)
{
    if (!(mu > 0)) return 0;
    double f = mu * (KT - 1);
    int i = (int)f;
    if (i >= KT - 1) return k[KT - 1];
    return k[i] + (k[i + 1] - k[i]) * (f - i);
}

/* sum L K / sum K over the texels, channel c */
static double conv(const lt_image *im, const double *k, const double n[3], int c)
{
    double a = 0, w = 0;
    for (int y = 0; y < EH; y++) {
        double om = lt_env_texel_solid_angle(EW, EH, y);
        for (int x = 0; x < EW; x++) {
            double d[3];
            lt_env_dir_from_uv((x + 0.5) / EW, (y + 0.5) / EH, d);
            double kw = ktab_at(k, n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) * om;
            a += kw * im->rgb[3 * ((size_t)y * EW + x) + c];
            w += kw;
        }
    }
    return a / w;
}

/* bilinear on the padded f32 map at texel offset off (tables/lmap.h layout) */
static void sample_map(const lt_si_tables *t, int32_t off, const float n[3], float rgb[3])
{
    float u, v;
    lt_octa_from_dir(n, &u, &v);
    const int N = t->ldiff_n, S = N + 2;
    float fx = u * N + 0.5f, fy = v * N + 0.5f;
    int x0 = (int)floorf(fx), y0 = (int)floorf(fy);
    float tx = fx - x0, ty = fy - y0;
    const float *m = (const float *)t->ldiff.data + 3 * (size_t)off;
    for (int c = 0; c < 3; c++) {
        float a = m[3 * (y0 * S + x0) + c], b = m[3 * (y0 * S + x0 + 1) + c];
        float cc = m[3 * ((y0 + 1) * S + x0) + c], d = m[3 * ((y0 + 1) * S + x0 + 1) + c];
        rgb[c] = (a + (b - a) * tx) + ((cc + (d - cc) * tx) - (a + (b - a) * tx)) * ty;
    }
}

static void test_maps_vs_direct(void **state)
{
    (void)state;
    lt_image env;
    make_env(&env);
    /* two materials with the same s and r (one map each lobe between them), one rougher conductor */
    lt_material mats[3];
    memset(mats, 0, sizeof mats);
    const float s[3] = {0.25f, 0.25f, 0.8f};
    const float r[3][3] = {{0.04f, 0.04f, 0.04f}, {0.04f, 0.04f, 0.04f}, {0.9f, 0.6f, 0.3f}};
    for (int m = 0; m < 3; m++) {
        mats[m].s = s[m];
        for (int c = 0; c < 3; c++) mats[m].r[c] = r[m][c], mats[m].rho[c] = 0.8f;
    }
    lt_si_opts o = {.dfmt = LT_TAB_F32, .lfmt = LT_LFMT_F32, .lspec_size = 16, .lspec_samples = 8};
    lt_si_tables t;
    char err[256];
    assert_int_equal(lt_si_build(&t, &env, mats, 3, &o, err, sizeof err), 0);
    assert_int_equal(t.diffuse, LT_SI_DIFFUSE_MAP);
    assert_int_equal(t.ldiff_n, LT_SI_DIFFUSE_SIZE);
    assert_int_equal(t.ldiff_maps, 4); /* L_ms at 0.25 and 0.8, L_d at (0.25, 0.04) and (0.8, r) */
    assert_int_equal(t.mat[0].dmap_off[0], t.mat[1].dmap_off[0]);
    assert_int_equal(t.mat[0].dmap_off[1], t.mat[1].dmap_off[1]);
    assert_true(t.mat[0].dmap_off[1] != t.mat[2].dmap_off[1]);
    double worst = 0;
    srand(7);
    for (int m = 0; m < 3; m += 2) {
        double kms[KT], kd[3][KT], eavg = lt_model_Eavg(s[m]);
        for (int i = 0; i < KT; i++) {
            double mu = (double)i / (KT - 1);
            kms[i] = (1.0 - lt_model_E(mu, s[m])) * mu;
            /* D0 = 1 - E_spec(g = 0), with E_avg once (lt_model_D0 would redo it per call) */
            for (int c = 0; c < 3; c++) kd[c][i] = (1.0 - lt_model_Espec_ex(mu, s[m], r[m][c], 0.0, eavg)) * mu;
        }
        for (int q = 0; q < 12; q++) {
            double n[3], l = 0;
            do {
                for (int k = 0; k < 3; k++) n[k] = 2.0 * rand() / RAND_MAX - 1.0;
                l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            } while (l < 0.2 || l > 1);
            for (int k = 0; k < 3; k++) n[k] /= l;
            float nf[3] = {(float)n[0], (float)n[1], (float)n[2]}, got[2][3];
            sample_map(&t, t.mat[m].dmap_off[0], nf, got[0]);
            sample_map(&t, t.mat[m].dmap_off[1], nf, got[1]);
            for (int c = 0; c < 3; c++) {
                double ems = conv(&env, kms, n, c), ed = conv(&env, kd[c], n, c);
                double e0 = fabs(got[0][c] - ems) / ems, e1 = fabs(got[1][c] - ed) / ed;
                worst = e0 > worst ? e0 : worst;
                worst = e1 > worst ? e1 : worst;
            }
        }
    }
    print_message("L_ms / L_d maps vs direct convolution: worst relative error %.4f\n", worst);
    assert_true(worst < 0.03);
    lt_si_free(&t);
    lt_image_free(&env);
}

/* --env-diffuse sh9 keeps SH9: no maps, SH bytes counted */
static void test_sh9_selectable(void **state)
{
    (void)state;
    lt_image env;
    make_env(&env);
    lt_material m;
    memset(&m, 0, sizeof m);
    m.s = 0.5f;
    for (int c = 0; c < 3; c++) m.r[c] = 0.04f, m.rho[c] = 0.5f;
    lt_si_opts o = {.dfmt = LT_TAB_F32, .lfmt = LT_LFMT_F32, .lspec_size = 16, .lspec_samples = 8,
                    .diffuse = LT_SI_DIFFUSE_SH9};
    lt_si_tables t;
    char err[256];
    assert_int_equal(lt_si_build(&t, &env, &m, 1, &o, err, sizeof err), 0);
    assert_int_equal(t.diffuse, LT_SI_DIFFUSE_SH9);
    assert_int_equal(t.ldiff_maps, 0);
    assert_true(t.ldiff.bytes == 0 && t.sh_bytes == 2 * 27 * sizeof(float));
    lt_si_free(&t);
    lt_image_free(&env);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_maps_vs_direct),
        cmocka_unit_test(test_sh9_selectable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
