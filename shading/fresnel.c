/* shading/fresnel.c: artist-friendly (r, g) -> (n, k), the conductor Fresnel, F_avg. */
#include "shading/fresnel.h"

#include <math.h>

#include "shading/quad.h"

double lt_fresnel_clamp_r(double r)
{
    if (!(r > 0.0)) return 0.0; /* also maps NaN to 0 */
    return r > LT_R_MAX ? LT_R_MAX : r;
}

static double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

lt_nk lt_fresnel_nk(double r, double g)
{
    r = lt_fresnel_clamp_r(r);
    g = (g > 0.0) ? (g > 1.0 ? 1.0 : g) : 0.0;
    double sr = sqrt(r);
    double nmin = (1.0 - r) / (1.0 + r), nmax = (1.0 + sr) / (1.0 - sr);
    double n = g * nmin + (1.0 - g) * nmax;
    double k2 = g * (nmax - nmin) * (sr * (n + 1.0) + n - 1.0) / (1.0 + sr);
    lt_nk o = {n, k2 > 0.0 ? sqrt(k2) : 0.0};
    return o;
}

lt_nkf lt_fresnel_nkf(float r, float g)
{
    float rr = !(r > 0.0f) ? 0.0f : (r > (float)LT_R_MAX ? (float)LT_R_MAX : r);
    float gg = (g > 0.0f) ? (g > 1.0f ? 1.0f : g) : 0.0f;
    float sr = sqrtf(rr);
    float nmin = (1.0f - rr) / (1.0f + rr), nmax = (1.0f + sr) / (1.0f - sr);
    float n = gg * nmin + (1.0f - gg) * nmax;
    float k2 = gg * (nmax - nmin) * (sr * (n + 1.0f) + n - 1.0f) / (1.0f + sr);
    lt_nkf o = {n, k2 > 0.0f ? sqrtf(k2) : 0.0f};
    return o;
}

double lt_fresnel_conductor(lt_nk nk, double c)
{
    c = clamp01(c);
    double n = nk.n, t = n * n + nk.k * nk.k, c2 = c * c, nc2 = 2.0 * n * c;
    double rs = (t - nc2 + c2) / (t + nc2 + c2);
    double rp = (t * c2 - nc2 + 1.0) / (t * c2 + nc2 + 1.0);
    return 0.5 * (rs + rp);
}

float lt_fresnel_conductorf(lt_nkf nk, float c)
{
    c = c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
    float n = nk.n, t = n * n + nk.k * nk.k, c2 = c * c, nc2 = 2.0f * n * c;
    float rs = (t - nc2 + c2) / (t + nc2 + c2);
    float rp = (t * c2 - nc2 + 1.0f) / (t * c2 + nc2 + 1.0f);
    return 0.5f * (rs + rp);
}

double lt_fresnel_F(double r, double g, double c) { return lt_fresnel_conductor(lt_fresnel_nk(r, g), c); }
float lt_fresnel_Ff(float r, float g, float c) { return lt_fresnel_conductorf(lt_fresnel_nkf(r, g), c); }

double lt_fresnel_avg(double r, double g)
{
    lt_nk nk = lt_fresnel_nk(r, g);
    lt_gl gl;
    lt_gl_init(&gl, 16);
    /* Panels [0, 2^-20], [2^-20, 2^-19], ..., [1/2, 1]. */
    double sum = 0.0, lo = 0.0;
    for (int j = 20; j >= 0; j--) {
        double hi = ldexp(1.0, -j);
        for (int q = 0; q < gl.n; q++) {
            double mu = lo + (hi - lo) * gl.x[q];
            sum += (hi - lo) * gl.w[q] * lt_fresnel_conductor(nk, mu) * mu;
        }
        lo = hi;
    }
    return 2.0 * sum;
}
