/* The lobe-width tables of --reflect width|taps (render/si_lobe_width.c) against an independent
 * evaluation: the moments integrated directly over a (theta_l, phi_l) grid of the hemisphere of
 * l, with f_ss (n.l) = D(h) G2 / (4 mu_o) at h = normalize(v + l), rather than by the tables'
 * importance grid over the half vector. Checked: the prefilter kernel's moment, the roughness the
 * tables choose (its kernel must have the true lobe's moment across the n-v plane), the taps'
 * offset (K times the in-plane deviation the narrower kernel lacks), and the limits (mu = 1: no
 * stretch; grazing: a narrower level; past the blend: s itself). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>

#include "render/si.h"
#include "shading/ggx.h"

#define NT 768
#define NP 1536
#define PI_D 3.14159265358979323846

/* Second moments about the lobe's mean direction: in the n-v plane (par) and across it (perp).
 * kern: the prefilter kernel (v = n, density D(h) n.l in l) instead of the lobe at mu. */
static void direct_moments(double s, double mu, int kern, double *par, double *perp)
{
    const double a = s * s, sv = sqrt(1.0 - mu * mu);
    const double v[3] = {kern ? 0.0 : sv, 0.0, kern ? 1.0 : mu};
    double w0 = 0, mx = 0, mz = 0, sp = 0, sq = 0;
    for (int pass = 0; pass < 2; pass++) {
        double cx = 0, cz = 0;
        if (pass) {
            double r = sqrt(mx * mx + mz * mz);
            cx = mx / r, cz = mz / r;
        }
        for (int i = 0; i < NT; i++) {
            double th = (i + 0.5) * (PI_D / 2) / NT, st = sin(th), ct = cos(th);
            for (int j = 0; j < NP; j++) {
                double ph = (j + 0.5) * 2 * PI_D / NP;
                double l[3] = {st * cos(ph), st * sin(ph), ct};
                double h[3] = {v[0] + l[0], v[1] + l[1], v[2] + l[2]};
                double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
                double D = lt_ggx_D(a, h[2] / hn);
                double w = (kern ? D * ct : D * lt_ggx_G2(a, v[2], ct) / (4 * v[2])) * st;
                if (!pass) {
                    w0 += w, mx += w * l[0], mz += w * l[2];
                } else {
                    double p = l[0] * cz - l[2] * cx;
                    sp += w * p * p, sq += w * l[1] * l[1];
                }
            }
        }
    }
    *par = sp / w0;
    *perp = sq / w0;
}

static void test_kernel_moments(void **state)
{
    (void)state;
    double km[LT_SI_LW_KS];
    lt_si_lw_kernel_moments(km);
    for (int i = 1; i < LT_SI_LW_KS; i++) assert_true(km[i] > km[i - 1]); /* the inversion needs it */
    const int nodes[] = {16, 32, 48};
    for (int k = 0; k < 3; k++) {
        double s = (double)nodes[k] / (LT_SI_LW_KS - 1), p, q;
        direct_moments(s, 1.0, 1, &p, &q);
        double want = 0.5 * (p + q);
        print_message("kernel moment at s %.3f: table %.6f, direct %.6f\n", s, km[nodes[k]], want);
        assert_true(fabs(km[nodes[k]] / want - 1) < 0.02);
        assert_true(fabs(p / q - 1) < 0.01); /* round at n = v */
        assert_true(fabs(lt_si_lw_s_of_moment(km, want) - s) < 0.01);
    }
}

/* The table's roughness at mu has the true lobe's moment across the plane; its offset is K times
 * what the kernel lacks in the plane. */
static void test_width_matches_lobe(void **state)
{
    (void)state;
    double km[LT_SI_LW_KS];
    lt_si_lw_kernel_moments(km);
    const double ss[] = {0.3, 0.5};
    const int nodes[] = {LT_SI_CEN_N - 1, 16, 6}; /* mu = 1, 0.516, 0.194 */
    for (int a = 0; a < 2; a++) {
        float ls[LT_SI_CEN_N], ld[LT_SI_CEN_N];
        lt_si_lw_tables(km, ss[a], LT_SI_CEN_N, ls, ld);
        for (int k = 0; k < 3; k++) {
            const int i = nodes[k];
            double mu = (double)i / (LT_SI_CEN_N - 1), par, perp, kp, kq;
            direct_moments(ss[a], mu, 0, &par, &perp);
            direct_moments(ls[i], 1.0, 1, &kp, &kq);
            double kern = 0.5 * (kp + kq), want_d = LT_SI_LW_K * sqrt(par > kern ? par - kern : 0);
            print_message("s %.1f mu %.3f: level s' %.4f (kernel %.6f vs lobe across %.6f), offset %.4f vs %.4f\n",
                          ss[a], mu, (double)ls[i], kern, perp, (double)ld[i], want_d);
            assert_true(fabs(kern / perp - 1) < 0.05);
            assert_true(fabs(ld[i] - want_d) < 0.05 * want_d + 2e-3);
            if (k == 0) { /* no stretch at mu = 1, the taps together; the kernel's n.l weight makes
                             it narrower than the lobe (issue 14: 5-7 % in width), so s' >= s */
                assert_true(ls[i] >= ss[a] && ls[i] < 1.2 * ss[a]);
                assert_true(ld[i] < 0.2 * sqrt(par));
            }
        }
        /* narrower across the plane than at mu = 1, and farther apart, toward grazing (not
         * monotone in mu: near grazing the horizon cuts a rough lobe, which widens it again) */
        assert_true(ls[6] < 0.8f * ls[LT_SI_CEN_N - 1] && ls[16] < 0.8f * ls[LT_SI_CEN_N - 1]);
        assert_true(ld[6] > ld[16]);
    }
}

/* Past LT_SI_LW_S1 the tables are s and 0 (rough lobes: cut by the horizon more than stretched). */
static void test_rough_blend(void **state)
{
    (void)state;
    double km[LT_SI_LW_KS];
    lt_si_lw_kernel_moments(km);
    float ls[LT_SI_CEN_N], ld[LT_SI_CEN_N], ls2[LT_SI_CEN_N], ld2[LT_SI_CEN_N];
    lt_si_lw_tables(km, 0.9, LT_SI_CEN_N, ls, ld);
    for (int i = 0; i < LT_SI_CEN_N; i++) {
        assert_true(ls[i] == 0.9f);
        assert_true(ld[i] == 0.0f);
    }
    /* halfway through the blend: between the unblended width and s */
    const double sm = 0.5 * (LT_SI_LW_S0 + LT_SI_LW_S1);
    lt_si_lw_tables(km, sm, LT_SI_CEN_N, ls, ld);
    lt_si_lw_tables(km, LT_SI_LW_S0, LT_SI_CEN_N, ls2, ld2);
    assert_true(ls[6] > ls2[6] * (float)(sm / LT_SI_LW_S0) * 0.9f && ls[6] < (float)sm);
    assert_true(ld[6] > 0 && ld[6] < ld2[6]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kernel_moments),
        cmocka_unit_test(test_width_matches_lobe),
        cmocka_unit_test(test_rough_blend),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
