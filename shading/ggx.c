/* shading/ggx.c: GGX D, Lambda, G1, height-correlated G2 and V. */
#include "shading/ggx.h"

#include <math.h>

#define PI_D 3.14159265358979323846

static double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }
static float clamp01f(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); }
static double eff_alpha(double a) { return a < LT_ALPHA_MIN ? LT_ALPHA_MIN : (a > 1.0 ? 1.0 : a); }
static float eff_alphaf(float a) { return a < (float)LT_ALPHA_MIN ? (float)LT_ALPHA_MIN : (a > 1.0f ? 1.0f : a); }

double lt_ggx_D(double alpha, double cos_h)
{
    if (!(alpha > 0.0)) return 0.0;
    double a2 = eff_alpha(alpha) * eff_alpha(alpha);
    double c = clamp01(cos_h), c2 = c * c;
    double x = a2 * c2 + (1.0 - c2);
    /* (a2/x)/(pi x) rather than a2/(pi x^2): x^2 underflows for tiny alpha in float. */
    return (a2 / x) / (PI_D * x);
}

float lt_ggx_Df(float alpha, float cos_h)
{
    if (!(alpha > 0.0f)) return 0.0f;
    float a = eff_alphaf(alpha), a2 = a * a;
    float c = clamp01f(cos_h), c2 = c * c;
    float x = a2 * c2 + (1.0f - c2);
    return (a2 / x) / ((float)PI_D * x);
}

static double a_of(double a2, double mu) { return sqrt(mu * mu + a2 * (1.0 - mu * mu)); }
static float a_off(float a2, float mu) { return sqrtf(mu * mu + a2 * (1.0f - mu * mu)); }

double lt_ggx_lambda(double alpha, double mu)
{
    double a = eff_alpha(alpha), m = clamp01(mu);
    if (m < 1e-300) m = 1e-300;
    return 0.5 * (a_of(a * a, m) - m) / m;
}

float lt_ggx_lambdaf(float alpha, float mu)
{
    float a = eff_alphaf(alpha), m = clamp01f(mu);
    if (m < 1e-30f) m = 1e-30f;
    return 0.5f * (a_off(a * a, m) - m) / m;
}

double lt_ggx_G1(double alpha, double mu)
{
    double a = eff_alpha(alpha), m = clamp01(mu);
    double d = m + a_of(a * a, m);
    return d > 0.0 ? 2.0 * m / d : 0.0;
}

float lt_ggx_G1f(float alpha, float mu)
{
    float a = eff_alphaf(alpha), m = clamp01f(mu);
    float d = m + a_off(a * a, m);
    return d > 0.0f ? 2.0f * m / d : 0.0f;
}

double lt_ggx_G2(double alpha, double mu_o, double mu_i)
{
    double a = eff_alpha(alpha), a2 = a * a, mo = clamp01(mu_o), mi = clamp01(mu_i);
    double d = mi * a_of(a2, mo) + mo * a_of(a2, mi);
    return d > 0.0 ? 2.0 * mo * mi / d : 0.0;
}

float lt_ggx_G2f(float alpha, float mu_o, float mu_i)
{
    float a = eff_alphaf(alpha), a2 = a * a, mo = clamp01f(mu_o), mi = clamp01f(mu_i);
    float d = mi * a_off(a2, mo) + mo * a_off(a2, mi);
    return d > 0.0f ? 2.0f * mo * mi / d : 0.0f;
}

double lt_ggx_V(double alpha, double mu_o, double mu_i)
{
    double a = eff_alpha(alpha), a2 = a * a, mo = clamp01(mu_o), mi = clamp01(mu_i);
    double d = mi * a_of(a2, mo) + mo * a_of(a2, mi);
    return d > 0.0 ? 0.5 / d : 0.0;
}

float lt_ggx_Vf(float alpha, float mu_o, float mu_i)
{
    float a = eff_alphaf(alpha), a2 = a * a, mo = clamp01f(mu_o), mi = clamp01f(mu_i);
    float d = mi * a_off(a2, mo) + mo * a_off(a2, mi);
    return d > 0.0f ? 0.5f / d : 0.0f;
}
