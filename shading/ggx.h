/* shading/ggx.h: the isotropic GGX (Trowbridge-Reitz) microfacet distribution and its Smith
 * masking, in double (for baking and references) and float (for run time).
 *
 * alpha = s^2. alpha == 0 is a perfect mirror: D is a delta there, which no finite function can
 * return, so lt_ggx_D(0, .) returns 0 and callers that integrate handle the mirror exactly (see
 * shading/model.h). For 0 < alpha < LT_ALPHA_MIN the formulas use LT_ALPHA_MIN, which keeps every
 * intermediate finite in float (1/alpha^2 = 1e24) and changes no albedo by more than 1e-12. */
#ifndef LT_SHADING_GGX_H
#define LT_SHADING_GGX_H

#define LT_ALPHA_MIN 1e-12

/* GGX NDF D(h) = alpha^2 / (pi (alpha^2 cos^2 + sin^2)^2); cos_h = n.h, clamped to [0,1]. */
double lt_ggx_D(double alpha, double cos_h);
float lt_ggx_Df(float alpha, float cos_h);

/* Smith Lambda(mu) = (sqrt(1 + alpha^2 (1/mu^2 - 1)) - 1) / 2; +Inf-free: returns a large finite
 * value at mu = 0 (use lt_ggx_G1/G2/V, which are exact there). */
double lt_ggx_lambda(double alpha, double mu);
float lt_ggx_lambdaf(float alpha, float mu);

/* G1(mu) = 1/(1 + Lambda(mu)), written as 2 mu / (mu + sqrt(mu^2 + alpha^2 (1 - mu^2))). */
double lt_ggx_G1(double alpha, double mu);
float lt_ggx_G1f(float alpha, float mu);

/* Height-correlated G2 = 1/(1 + Lambda(mu_o) + Lambda(mu_i)), in the cancellation-free form
 * 2 mu_o mu_i / (mu_i a_o + mu_o a_i), a = sqrt(mu^2 + alpha^2 (1 - mu^2)). 0 when either mu is 0. */
double lt_ggx_G2(double alpha, double mu_o, double mu_i);
float lt_ggx_G2f(float alpha, float mu_o, float mu_i);

/* The visibility term V = G2 / (4 mu_o mu_i) = 1 / (2 (mu_i a_o + mu_o a_i)), finite unless both
 * mu are 0 (then 0 is returned). */
double lt_ggx_V(double alpha, double mu_o, double mu_i);
float lt_ggx_Vf(float alpha, float mu_o, float mu_i);

#endif
