/* tables/sh_env.c: SH9 projection, evaluation, zonal coefficients. */
#include "tables/sh_env.h"

#include <math.h>

#include "platform/dmath.h"

#define PI 3.14159265358979323846

void lt_sh9_basis(const double d[3], double y[9])
{
    double x = d[0], yy = d[1], z = d[2];
    y[0] = 0.28209479177387814;
    y[1] = 0.48860251190291992 * yy;
    y[2] = 0.48860251190291992 * z;
    y[3] = 0.48860251190291992 * x;
    y[4] = 1.0925484305920792 * x * yy;
    y[5] = 1.0925484305920792 * yy * z;
    y[6] = 0.31539156525252005 * (3 * z * z - 1);
    y[7] = 1.0925484305920792 * x * z;
    y[8] = 0.54627421529603959 * (x * x - yy * yy);
}

/* Exact integrals of the basis over each texel, so the projection is that of the piecewise-constant
 * image itself (a constant map has exactly zero bands 1 and 2, up to rounding). With c = cos(theta)
 * and q = sqrt(1 - c^2): x = q sin(phi), y = c, z = -q cos(phi), d(omega) = dc dphi. */
static double f_q(double c) { return 0.5 * (c * sqrt(fmax(0.0, 1 - c * c)) + lt_dm_asin(c)); } /* int q dc */
static double f_cq(double c) { double t = fmax(0.0, 1 - c * c); return -t * sqrt(t) / 3; } /* int c q dc */

void lt_sh9_project(const lt_image *env, lt_sh9 *out)
{
    double acc[9][3] = {{0}};
    const double k0 = 0.28209479177387814, k1 = 0.48860251190291992, k2 = 1.0925484305920792,
                 k3 = 0.31539156525252005, k4 = 0.54627421529603959;
    for (int y = 0; y < env->h; y++) {
        double ca = lt_dm_cos(PI * (y + 1) / env->h), cb = lt_dm_cos(PI * y / env->h); /* ca < cb */
        double I1 = cb - ca, Ic = 0.5 * (cb * cb - ca * ca), Icc = (cb * cb * cb - ca * ca * ca) / 3;
        double Iq = f_q(cb) - f_q(ca), Icq = f_cq(cb) - f_cq(ca), Iqq = I1 - Icc;
        double row[9][3] = {{0}};
        for (int x = 0; x < env->w; x++) {
            double pa = 2 * PI * ((double)x / env->w - 0.5), pb = 2 * PI * ((double)(x + 1) / env->w - 0.5);
            double P1 = pb - pa, Ps = lt_dm_cos(pa) - lt_dm_cos(pb), Pc = lt_dm_sin(pb) - lt_dm_sin(pa);
            double Pss = 0.5 * P1 - 0.25 * (lt_dm_sin(2 * pb) - lt_dm_sin(2 * pa)), Pcc = P1 - Pss;
            double Psc = 0.5 * (lt_dm_sin(pb) * lt_dm_sin(pb) - lt_dm_sin(pa) * lt_dm_sin(pa));
            double b[9];
            b[0] = k0 * I1 * P1;
            b[1] = k1 * Ic * P1;
            b[2] = -k1 * Iq * Pc;
            b[3] = k1 * Iq * Ps;
            b[4] = k2 * Icq * Ps;
            b[5] = -k2 * Icq * Pc;
            b[6] = k3 * (3 * Iqq * Pcc - I1 * P1);
            b[7] = -k2 * Iqq * Psc;
            b[8] = k4 * (Iqq * Pss - Icc * P1);
            const float *p = env->rgb + ((size_t)y * env->w + x) * 3;
            for (int k = 0; k < 9; k++)
                for (int c = 0; c < 3; c++) row[k][c] += b[k] * p[c];
        }
        for (int k = 0; k < 9; k++)
            for (int c = 0; c < 3; c++) acc[k][c] += row[k][c];
    }
    for (int k = 0; k < 9; k++)
        for (int c = 0; c < 3; c++) {
            double v = acc[k][c];
            out->c[k][c] = (float)(v > 3.0e38 ? 3.0e38 : v < -3.0e38 ? -3.0e38 : v);
        }
}

void lt_sh9_eval(const lt_sh9 *sh, const float A[3], const float n[3], float rgb[3])
{
    double d[3] = {n[0], n[1], n[2]}, r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), b[9];
    if (r > 0) for (int k = 0; k < 3; k++) d[k] /= r;
    lt_sh9_basis(d, b);
    static const int band[9] = {0, 1, 1, 1, 2, 2, 2, 2, 2};
    for (int c = 0; c < 3; c++) {
        double s = 0;
        for (int k = 0; k < 9; k++) s += (double)A[band[k]] * b[k] * sh->c[k][c];
        rgb[c] = s > 0 ? (float)s : 0.0f;
    }
}

void lt_gl_rule(double gl_x[LT_GL_N], double gl_w[LT_GL_N])
{
    /* Newton on P_n for the nodes on [-1, 1], mapped to [0, 1]. Computed per call (cheap), so
     * there is no shared state between threads. */
    int n = LT_GL_N;
    for (int i = 0; i < n; i++) {
        double x = lt_dm_cos(PI * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int it = 0; it < 100; it++) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16) break;
        }
        gl_x[i] = 0.5 * (1 - x);
        gl_w[i] = 1.0 / ((1 - x * x) * dp * dp); /* 2/((1-x^2) P'^2), halved for [0,1] */
    }
}

double lt_zonal_clamped_cosine(double mu, void *ctx)
{
    (void)ctx;
    return mu;
}

double lt_zonal_coeffs(lt_zonal_fn K, void *ctx, double A[3])
{
    double gl_x[LT_GL_N], gl_w[LT_GL_N];
    lt_gl_rule(gl_x, gl_w);
    double s0 = 0, s1 = 0, s2 = 0;
    for (int i = 0; i < LT_GL_N; i++) {
        double mu = gl_x[i], k = K(mu, ctx) * gl_w[i];
        s0 += k;
        s1 += k * mu;
        s2 += k * 0.5 * (3 * mu * mu - 1);
    }
    if (!(s0 > 1e-300)) {
        A[0] = 1;
        A[1] = 2.0 / 3.0;
        A[2] = 0.25;
        return 0;
    }
    A[0] = 1;
    A[1] = s1 / s0;
    A[2] = s2 / s0;
    return 2 * PI * s0;
}
