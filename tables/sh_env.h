/* tables/sh_env.h: SH9 (bands 0..2) of an environment and zonal-kernel convolution
 * (Funk-Hecke), DESIGN.md section 2.
 *
 * A zonal kernel K(mu) on the upper hemisphere (mu = n . w in [0, 1], 0 below) is normalised so
 * that 2 pi Int_0^1 K dmu = 1; its coefficients are A_l = 2 pi Int_0^1 K(mu) P_l(mu) dmu, and the
 * convolved radiance at n is sum_l A_l sum_m L_lm Y_lm(n). A_0 = 1 always. The clamped cosine
 * K = mu / pi gives (1, 2/3, 1/4). The basis is the real orthonormal one (Y_00 = 1/(2 sqrt pi)). */
#ifndef LT_TABLES_SH_ENV_H
#define LT_TABLES_SH_ENV_H

#include "tables/env_image.h"

typedef struct lt_sh9 {
    float c[9][3]; /* [l*l + l + m][rgb] */
} lt_sh9;

void lt_sh9_basis(const double d[3], double y[9]);
/* Projects an equirect with exact per-row texel solid angles, texel-centre quadrature, in double. */
void lt_sh9_project(const lt_image *env, lt_sh9 *out);
/* sum_l A[l] sum_m L_lm Y_lm(n), clamped at 0 (ringing can go negative). n need not be unit. */
void lt_sh9_eval(const lt_sh9 *sh, const float A[3], const float n[3], float rgb[3]);

typedef double (*lt_zonal_fn)(double mu, void *ctx);
/* A_l of K (any positive scale: it is normalised here), by 32-point Gauss-Legendre on [0, 1].
 * Returns the unnormalised 2 pi Int K dmu (0 means K vanished; A is then the clamped cosine's). */
double lt_zonal_coeffs(lt_zonal_fn K, void *ctx, double A[3]);
/* The clamped-cosine kernel mu (for tests and irradiance). */
double lt_zonal_clamped_cosine(double mu, void *ctx);

/* Gauss-Legendre nodes and weights on [0, 1] (n = 32), for anyone integrating over mu. */
#define LT_GL_N 32
void lt_gl_rule(double x[LT_GL_N], double w[LT_GL_N]);

#endif
