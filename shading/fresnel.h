/* shading/fresnel.h: Gulbrandsen's artist-friendly metallic Fresnel (JCGT 2014), per channel.
 *
 * (r, g) -> (n, k):  n_min = (1-r)/(1+r), n_max = (1+sqrt r)/(1-sqrt r), n = g n_min + (1-g) n_max,
 *                    k^2 = (r (n+1)^2 - (n-1)^2) / (1-r)
 * k^2 is evaluated in the equivalent cancellation-free form
 *                    k^2 = g (n_max - n_min) (sqrt r (n+1) + n - 1) / (1 + sqrt r),
 * which is exactly 0 at g = 0 (the direct form loses every digit near r = 1, in float giving
 * k ~ 1 for a dielectric).
 *
 * r is clamped to [0, LT_R_MAX]. Why: n_max and k^2 diverge as r -> 1 (1/(1 - sqrt r)), so r = 1 has
 * no (n, k). At r = 0.99, n_max = 398 and t = n^2 + k^2 ~ 1.6e5, which float still resolves to
 * 1e-2 absolute (1e-7 relative); measured metals stay below 0.98 (silver). See docs/model.md. */
#ifndef LT_SHADING_FRESNEL_H
#define LT_SHADING_FRESNEL_H

#define LT_R_MAX 0.99

typedef struct lt_nk {
    double n, k;
} lt_nk;
typedef struct lt_nkf {
    float n, k;
} lt_nkf;

double lt_fresnel_clamp_r(double r);
lt_nk lt_fresnel_nk(double r, double g);
lt_nkf lt_fresnel_nkf(float r, float g);

/* Conductor Fresnel, unpolarised: F = (R_perp + R_par)/2 at c = cos theta (clamped to [0,1]).
 * F(0) = 1 for any (n, k); F(1) = r for the (n, k) of lt_fresnel_nk. */
double lt_fresnel_conductor(lt_nk nk, double c);
float lt_fresnel_conductorf(lt_nkf nk, float c);
/* Shorthand: lt_fresnel_conductor(lt_fresnel_nk(r, g), c). */
double lt_fresnel_F(double r, double g, double c);
float lt_fresnel_Ff(float r, float g, float c);

/* F_avg(r, g) = 2 int_0^1 F(mu) mu dmu, by composite Gauss-Legendre on panels graded towards
 * mu = 0 (where the Brewster dip of large-n dielectrics lives). Accurate to ~1e-10. */
double lt_fresnel_avg(double r, double g);

#endif
