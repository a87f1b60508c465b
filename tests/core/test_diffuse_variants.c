/* The diffuse variants of render/material.h (issue 19): names, the bound's weight (never below
 * 1 - g, conserving against the double model off the table grid), the si D slices of every
 * variant against the double model's own albedos, and the is lobe of every variant integrated
 * over the hemisphere by quadrature against the albedo it claims. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "render/is_eval.h"
#include "render/material.h"
#include "render/si.h"
#include "shading/model.h"
#include "tables/fbound.h"

/* D'/D0 and E_spec through the _ex forms: E_avg (the slow part) once per roughness. */
static double espec(double mu, double s, double r, double g, double eavg) { return lt_model_Espec_ex(mu, s, r, g, eavg); }
static double dalb(int out_g, double mu, double s, double r, double g, double eavg)
{
    double d = 1.0 - espec(mu, s, r, out_g ? g : 0.0, eavg);
    return d > 0.0 ? d : 0.0;
}

static void test_names(void **state)
{
    (void)state;
    for (int k = 0; k < LT_MODEL_COUNT; k++) {
        const char *n = lt_model_kind_name((lt_model_kind)k);
        assert_non_null(n);
        assert_int_equal(lt_model_kind_parse(n), k);
        assert_non_null(strstr(LT_MODEL_CHOICES, n));
    }
    assert_int_equal(lt_model_kind_parse("Reduced"), -1);
    assert_int_equal(lt_model_kind_parse(""), -1);
    assert_int_equal(lt_model_kind_parse(NULL), -1);
    assert_null(lt_model_kind_name(LT_MODEL_COUNT));
}

/* Off the table's grid, the bound is at least the paper's 1 - g, at most 1, and still conserves
 * energy: E_spec + w D0 <= 1 at every (mu, s) of a grid that includes the extremes, with E_spec
 * and D0 from the double model (not from tables/fbound.c's node sums). */
static void test_bound_conserves(void **state)
{
    (void)state;
    static const double rg[][2] = {{0.03, 0.97}, {0.37, 0.41}, {0.61, 0.77}, {0.9, 0.13}, {0.2, 0.8}, {0.04, 0.5}};
    static const double mus[] = {1e-7, 0.05, 0.3, 0.7, 1.0}, ss[] = {0.0, 1e-6, 0.1, 0.45, 1.0};
    int gained = 0;
    double eavg[5];
    for (int b = 0; b < 5; b++) eavg[b] = lt_model_Eavg(ss[b]);
    for (size_t i = 0; i < sizeof rg / sizeof *rg; i++) {
        double r = rg[i][0], g = rg[i][1], w = lt_fbound(r, g);
        assert_true(w >= 1.0 - g - 1e-12);
        assert_true(w <= 1.0);
        gained += w > 1.0 - g + 0.01;
        for (size_t a = 0; a < sizeof mus / sizeof *mus; a++)
            for (size_t b = 0; b < sizeof ss / sizeof *ss; b++) {
                double tot = espec(mus[a], ss[b], r, g, eavg[b]) + w * dalb(0, mus[a], ss[b], r, g, eavg[b]);
                if (!(tot <= 1.0 + 1e-7)) fprintf(stderr, "r %g g %g mu %g s %g: total %.9f\n", r, g, mus[a], ss[b], tot);
                assert_true(tot <= 1.0 + 1e-7);
            }
    }
    assert_true(gained >= 3); /* it keeps energy the paper's 1 - g throws away */
    assert_true(lt_fbound(0.5, 0.0) == 1.0);
    assert_true(lt_fbound(NAN, NAN) == 1.0);
    assert_true(lt_fbound(2.0, 2.0) >= 0.0 && lt_fbound(2.0, 2.0) <= 1.0);
    assert_true(lt_model_kind_weight(LT_MODEL_REDUCED, 0.5, 0.25) == 0.75);
    assert_true(lt_model_kind_weight(LT_MODEL_ALBEDO, 0.5, 0.25) == 1.0);
}

/* The si diffuse slice of each variant at its mu nodes equals rho w D from the double model:
 * D0 for reduced and bound, D' for albedo and original. */
static void test_si_slices(void **state)
{
    (void)state;
    lt_material m = {{0.8f, 0.6f, 0.4f}, 0.5f, {0.5f, 0.2f, 0.04f}, {0.5f, 0.8f, 0.5f}};
    lt_image env;
    assert_int_equal(lt_image_alloc(&env, 32, 16), 0);
    for (int i = 0; i < 32 * 16 * 3; i++) env.rgb[i] = 1.0f;
    double first_d[LT_MODEL_COUNT], eavg = lt_model_Eavg(m.s);
    for (int k = 0; k < LT_MODEL_COUNT; k++) {
        lt_si_tables t;
        lt_si_opts o = {.dfmt = LT_TAB_F32, .lfmt = (lt_lfmt)-1, .lspec_size = 16, .lspec_samples = 16, .model = (lt_model_kind)k};
        char err[256];
        assert_int_equal(lt_si_build(&t, &env, &m, 1, &o, err, sizeof err), 0);
        assert_int_equal((int)t.model, k);
        assert_int_equal(t.mat[0].lobes, LT_SI_LOBE_SS | LT_SI_LOBE_MS | LT_SI_LOBE_D);
        const int N = t.mu_res;
        for (int c = 0; c < 3; c++) {
            const float *d = (const float *)t.d + t.mat[0].dbase + (size_t)(6 + c) * N;
            double w = lt_model_kind_weight((lt_model_kind)k, m.r[c], m.g[c]);
            for (int i = 0; i < N; i += 5) {
                double mu = (double)i / (N - 1);
                double D = dalb(lt_model_kind_out_g((lt_model_kind)k), mu, m.s, m.r[c], m.g[c], eavg);
                double want = m.rho[c] * w * D;
                if (!(fabs(d[i] - want) < 2e-5)) fprintf(stderr, "%s c%d mu %g: %.7f vs %.7f\n", lt_model_kind_name((lt_model_kind)k), c, mu, d[i], want);
                assert_true(fabs(d[i] - want) < 2e-5);
            }
        }
        first_d[k] = ((const float *)t.d)[t.mat[0].dbase + (size_t)6 * N + N / 2];
        lt_si_free(&t);
    }
    /* the variants differ where g > 0; albedo and original share their slice */
    assert_true(first_d[LT_MODEL_BOUND] > first_d[LT_MODEL_REDUCED] + 1e-3);
    assert_true(first_d[LT_MODEL_ALBEDO] > first_d[LT_MODEL_BOUND] + 1e-3);
    assert_true(first_d[LT_MODEL_ALBEDO] == first_d[LT_MODEL_ORIGINAL]);
    lt_image_free(&env);
}

/* Integral over the hemisphere of the is diffuse lobe times mu_i (Gauss-Legendre in mu_i: the
 * lobe is isotropic) against rho w D(mu_o) of the double model; and reciprocity, exact for the
 * original and broken (by measurable amounts) only by `albedo` with g > 0. */
static void test_is_lobe_albedo(void **state)
{
    (void)state;
    lt_material m = {{1.0f, 1.0f, 1.0f}, 0.6f, {0.5f, 0.2f, 0.04f}, {0.5f, 0.8f, 0.0f}};
    lt_is_mat pm;
    assert_int_equal(lt_is_mat_prepare(&m, LT_MODEL_REDUCED, &pm), 0);
    enum { NQ = 64 };
    double x[NQ], wq[NQ]; /* Gauss-Legendre on [0, 1] by Newton on P_n */
    for (int i = 0; i < NQ; i++) {
        double z = cos(3.14159265358979323846 * (i + 0.75) / (NQ + 0.5)), pp = 0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1, p1 = z;
            for (int n = 2; n <= NQ; n++) {
                double p2 = ((2 * n - 1) * z * p1 - (n - 1) * p0) / n;
                p0 = p1, p1 = p2;
            }
            pp = NQ * (z * p1 - p0) / (z * z - 1);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-15) break;
        }
        x[i] = 0.5 * (z + 1), wq[i] = 1.0 / ((1 - z * z) * pp * pp);
    }
    const float n[3] = {0, 0, 1};
    const double eavg = lt_model_Eavg(m.s);
    for (int k = 0; k < LT_MODEL_COUNT; k++) {
        lt_is_mat_set_model(&pm, (lt_model_kind)k);
        const double muo = 0.7;
        const float v[3] = {(float)sqrt(1 - muo * muo), 0.0f, (float)muo};
        lt_isx_px px;
        assert_int_equal(lt_isx_setup(&px, &pm, n, v, LT_IS_LOBE_D), 0);
        double alb[3] = {0, 0, 0};
        for (int i = 0; i < NQ; i++) {
            double wi[3] = {sqrt(1 - x[i] * x[i]), 0.0, x[i]}, fss[3], fcos[3], pv;
            lt_isx_eval(&px, wi, fss, fcos, &pv, NULL, NULL);
            for (int c = 0; c < 3; c++) alb[c] += 2.0 * 3.14159265358979323846 * wq[i] * fcos[c] * x[i];
        }
        for (int c = 0; c < 3; c++) {
            double D = dalb(lt_model_kind_out_g((lt_model_kind)k), px.mu_o, m.s, m.r[c], m.g[c], eavg);
            double want = lt_model_kind_weight((lt_model_kind)k, m.r[c], m.g[c]) * D;
            if (!(fabs(alb[c] - want) < 2e-3)) fprintf(stderr, "%s c%d: %.6f vs %.6f\n", lt_model_kind_name((lt_model_kind)k), c, alb[c], want);
            assert_true(fabs(alb[c] - want) < 2e-3);
        }
        /* reciprocity: swap mu_o and mu_i = 0.3 */
        double wi[3] = {sqrt(1 - 0.09), 0.0, 0.3}, fss[3], f1[3], f2[3], pv;
        lt_isx_eval(&px, wi, fss, f1, &pv, NULL, NULL);
        const float v2[3] = {(float)wi[0], 0.0f, (float)wi[2]};
        lt_isx_px px2;
        assert_int_equal(lt_isx_setup(&px2, &pm, n, v2, LT_IS_LOBE_D), 0);
        double wo[3] = {px.wo[0], 0.0, px.wo[2]};
        lt_isx_eval(&px2, wo, fss, f2, &pv, NULL, NULL);
        for (int c = 0; c < 3; c++) {
            double rel = fabs(f1[c] - f2[c]) / (f1[c] + f2[c]);
            int broken = k == LT_MODEL_ALBEDO && m.g[c] > 0.0f;
            if (broken) assert_true(rel > 1e-3);
            else assert_true(rel < 1e-5);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_bound_conserves),
        cmocka_unit_test(test_si_slices),
        cmocka_unit_test(test_is_lobe_albedo),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
