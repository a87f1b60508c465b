/* shading/model.h: the Imageworks model (Kulla & Conty 2017) with the artist-friendly Fresnel:
 * the BRDF lobes (float, for run time) and their directional albedos (double, for baking and
 * references). DESIGN.md section 1 has the formulas; docs/model.md has the parameterisation.
 *
 * Arguments: mu = n.w in [0,1], s = roughness in [0,1] (alpha = s^2), r = reflectivity (clamped to
 * LT_R_MAX, see shading/fresnel.h), g = edgetint in [0,1]. Out-of-range inputs are clamped, NaN
 * inputs are treated as 0. Every function is finite for every input.
 *
 * s = 0 is a perfect mirror, handled exactly: E = 1, E_ss^F(mu) = F(mu), E_avg = 1, and the
 * multiple-scattering lobe vanishes (1 - E = 0).
 *
 * The double albedos integrate in half-vector space (see shading/albedo.c): deterministic,
 * thread-safe, no state, accurate to ~1e-7 absolute or better (checked against the alpha = 1
 * closed forms and against higher-order quadrature in tests/core/test_model.c). Cost: E ~ 0.1 ms,
 * E_avg ~ 5 ms; the _ex forms take a precomputed E_avg for callers that loop. */
#ifndef LT_SHADING_MODEL_H
#define LT_SHADING_MODEL_H

#include <stddef.h>

#include "shading/fresnel.h"
#include "shading/ggx.h"

/* ---- directional albedos, double ---- */

/* Albedo of f_ss with F = 1. E(0, s) = 1 for every s (height-correlated Smith). */
double lt_model_E(double mu, double s);
/* 2 int_0^1 E(mu) mu dmu. */
double lt_model_Eavg(double s);
/* Albedo of f_ss with the AFF Fresnel F(w_o . h). */
double lt_model_Ess(double mu, double s, double r, double g);
/* The quadrature of E behind lt_model_E/Ess, as nodes: E = sum w_j and E_ss^F = sum w_j F(c_j),
 * with c_j = w_o . h_j. Lets a baker evaluate many (r, g) per (mu, s) for the cost of the
 * Fresnel alone. Writes at most cap nodes and returns how many there are (call again with a
 * bigger buffer when the return exceeds cap). s = 0 gives the single node (mu, 1). */
size_t lt_model_ss_nodes(double mu, double s, double *cos_oh, double *weight, size_t cap);
/* The mu quadrature behind every _avg: 2 int_0^1 f(mu) mu dmu = sum w_i f(mu_i) (weights include
 * the 2 mu). Returns the count, LT_MODEL_AVG_NODES; writes at most cap. */
#define LT_MODEL_AVG_NODES 88
int lt_model_avg_nodes(double *mu, double *w, int cap);
/* F_avg(r, g) = 2 int F mu dmu (= lt_fresnel_avg). */
double lt_model_Favg(double r, double g);
/* F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg)). */
double lt_model_Fms(double r, double g, double s);
double lt_model_Fms_ex(double Favg, double Eavg);
/* E_spec = E_ss^F + F_ms (1 - E). */
double lt_model_Espec(double mu, double s, double r, double g);
double lt_model_Espec_ex(double mu, double s, double r, double g, double Eavg);
/* E_spec at g = 0, r scalar (one channel). */
double lt_model_Espec0(double mu, double s, double r);
/* E_spec0,avg(s, r) = 2 int E_spec(mu, s, r, 0) mu dmu. */
double lt_model_Espec0avg(double s, double r);
/* General E_spec,avg(s, r, g), the normaliser of the original diffuse. */
double lt_model_Especavg(double s, double r, double g);
/* D'(mu, s, r, g) = 1 - E_spec: the diffuse albedo (per unit rho) of the original model. */
double lt_model_Dprime(double mu, double s, double r, double g);
/* D0(mu, s, r) = D'(mu, s, r, 0). */
double lt_model_D0(double mu, double s, double r);

/* Ratio D'/D0 used by f(g) (eq. 3 with the erratum). Where D0 = 0 (only at s = 0, mu = 0, where
 * D' = 0 too) the ratio is the limit along mu -> 0, returned as +1 (no constraint: 0 <= 0). */
double lt_model_ratio(double Dprime, double D0);

/* ---- BRDF lobes, float, for run time ----
 * Directions are in the shading frame (z = normal); the lobes return f (without the cosine).
 * Albedo-dependent lobes take the albedos (from tables) as arguments so no integral runs per
 * pixel. Reciprocal in (wo, wi) when the albedos are (tests/core/test_model.c). */

typedef struct lt_vec3f {
    float x, y, z;
} lt_vec3f;

/* Single scattering f_ss = F(wo.h) D(h) G2 / (4 mu_o mu_i). s = 0 returns 0 (the mirror is a delta;
 * a renderer treats it by reflection, with weight F(mu_o)). */
float lt_model_fss(lt_vec3f wo, lt_vec3f wi, float s, lt_nkf nk);
/* Multiple scattering f_ms = F_ms (1 - E_o)(1 - E_i) / (pi (1 - E_avg)); 0 when 1 - E_avg < 1e-6
 * (then (1-E) is < 1e-6 too, so the lobe carries no energy). */
float lt_model_fms(float Fms, float E_o, float E_i, float Eavg);
/* Original diffuse f_d = rho (1 - Es_o)(1 - Es_i) / (pi (1 - Es_avg)); same guard. */
float lt_model_fd(float rho, float Es_o, float Es_i, float Es_avg);
/* Reduced diffuse: rho w(g) (1 - E0_o)(1 - E0_i) / (pi (1 - E0_avg)), E0 = E_spec at g = 0, with
 * the diffuse weight w(g) from lt_model_diffuse_weight. Its albedo is rho w(g) D0(mu_o). */
float lt_model_fd_reduced(float rho, float g, float E0_o, float E0_i, float E0_avg);
/* The reduced model's diffuse weight w(g). The paper's f'(g) = 1 - g; see docs/model.md for why
 * and where lutra lowers it (min(1 - g, f(g)), f from a proven bound). */
float lt_model_diffuse_weight(float g);
double lt_model_diffuse_weight_d(double g);
/* F_ms from F_avg and E_avg, float. */
float lt_model_Fmsf(float Favg, float Eavg);

#endif
