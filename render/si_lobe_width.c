/* render/si_lobe_width.c: the lobe's width and taps for --reflect width|taps (render/si.h,
 * docs/accuracy.md part 3b).
 *
 * Why: L_spec is prefiltered with n = v, where the lobe is round. At a view of mu = n.v the true
 * single-scattering lobe is as wide as that kernel in the plane of n and v, but about mu times as
 * narrow across it (a half vector tilted by d across the plane turns l by 2 mu d, in the plane
 * by 2 d). One isotropic lookup at s blurs the reflection across the plane by 1/mu too much, which
 * is where the chart's error lived (the rims of rows s = 1/6 to 1/2). So, per material and mu:
 *
 *   - width: read L_spec at the roughness s' whose prefilter kernel has the true lobe's second
 *     moment across the plane (one lookup, its level chosen per pixel);
 *   - taps: the same s', and two lookups at +-d along the plane's axis through the centroid, with
 *     d = LT_SI_LW_K sqrt(m_par - m_kernel(s')): they put back the in-plane width that the
 *     narrower kernel lost. K = 1 matches the second moments; GGX's heavy tails dominate the
 *     moment, and K = 1/2 measured better on all three maps of the data folder (docs/accuracy.md).
 *
 * Above LT_SI_LW_S0 the lobe is cut by the horizon more than it is stretched, and the
 * narrowing measured worse under venice_sunset at s = 0.83, so s' and d blend back to s and 0 by
 * LT_SI_LW_S1 (no step in the image as s varies).
 *
 * Moments by a deterministic importance grid over the normals, as the centroid's (si_centroid.c) but
 * finer in the polar angle, in platform/dmath.h's functions, about the centroid C: m_par = E[(l . b)^2] with b the unit vector
 * of the n-v plane normal to C, m_perp = E[l_y^2]. The kernel's m(s) (n = v, weight n.l, per axis)
 * is tabulated at LT_SI_LW_KS roughness nodes and inverted linearly (it increases with s). */
#include <math.h>

#include "platform/dmath.h"
#include "render/si.h"
#include "shading/ggx.h"

/* The importance grid: GT nodes of the normal's polar angle (where GGX's long tail lives, and
 * which dominates a second moment) by GP of its azimuth; midpoints, so it is deterministic. */
#define GT 256
#define GP 64
#define PI_D 3.14159265358979323846

/* E[w l] (pass 0) and the second moments about its direction (pass 1) of the lobe at mu;
 * kern: the prefilter's kernel (v = n, weight n.l) instead of f_ss (n.l) with F = 1. */
static void moments(double s, double mu, int kern, double *m_par, double *m_perp)
{
    const double a = s * s;
    if (mu < 0.01) mu = 0.01; /* the grazing node, as the centroid's */
    const double sv = sqrt(1.0 - mu * mu), v[3] = {sv, 0.0, mu};
    double st[GT], ct[GT], cp[GP], sp_[GP];
    for (int j = 0; j < GT; j++) {
        double u1 = (j + 0.5) / GT, th = lt_dm_atan2(a * sqrt(u1 / (1.0 - u1)), 1.0);
        st[j] = lt_dm_sin(th), ct[j] = lt_dm_cos(th);
    }
    for (int j = 0; j < GP; j++) {
        double ph = 2.0 * PI_D * (j + 0.5) / GP;
        cp[j] = lt_dm_cos(ph), sp_[j] = lt_dm_sin(ph);
    }
    double sx = 0, sz = 0, cx = 0, cz = 0, sp = 0, sq = 0, sw = 0;
    for (int pass = 0; pass < 2; pass++) {
        if (pass) {
            double r = sqrt(sx * sx + sz * sz);
            if (!(r > 0)) break;
            cx = sx / r, cz = sz / r;
        }
        for (int j1 = 0; j1 < GT; j1++)
            for (int j2 = 0; j2 < GP; j2++) {
                double h[3] = {st[j1] * cp[j2], st[j1] * sp_[j2], ct[j1]};
                double vh = v[0] * h[0] + v[2] * h[2];
                if (vh <= 0) continue;
                double l[3] = {2 * vh * h[0] - v[0], 2 * vh * h[1], 2 * vh * h[2] - v[2]};
                if (l[2] <= 0) continue;
                double wt = kern ? l[2] : lt_ggx_G2(a, mu, l[2]) * vh / (mu * ct[j1]);
                if (!pass) {
                    sx += wt * l[0], sz += wt * l[2];
                    continue;
                }
                double p = l[0] * cz - l[2] * cx;
                sp += wt * p * p, sq += wt * l[1] * l[1], sw += wt;
            }
    }
    *m_par = sw > 0 ? sp / sw : 0;
    *m_perp = sw > 0 ? sq / sw : 0;
}

void lt_si_lw_kernel_moments(double km[LT_SI_LW_KS])
{
    for (int i = 0; i < LT_SI_LW_KS; i++) {
        double p, q;
        moments((double)i / (LT_SI_LW_KS - 1), 1.0, 1, &p, &q);
        km[i] = 0.5 * (p + q);
    }
}

double lt_si_lw_s_of_moment(const double km[LT_SI_LW_KS], double m)
{
    if (!(m > km[0])) return 0;
    for (int i = 1; i < LT_SI_LW_KS; i++)
        if (m <= km[i]) return ((i - 1) + (m - km[i - 1]) / (km[i] - km[i - 1])) / (LT_SI_LW_KS - 1);
    return 1;
}

static double kernel_moment(const double km[LT_SI_LW_KS], double s)
{
    double x = s * (LT_SI_LW_KS - 1);
    int i = (int)x;
    if (i >= LT_SI_LW_KS - 1) return km[LT_SI_LW_KS - 1];
    return km[i] + (x - i) * (km[i + 1] - km[i]);
}

void lt_si_lw_tables(const double km[LT_SI_LW_KS], double s, int n, float *ls, float *ld)
{
    double t = (s - LT_SI_LW_S0) / (LT_SI_LW_S1 - LT_SI_LW_S0);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    for (int i = 0; i < n; i++) {
        double mu = n > 1 ? (double)i / (n - 1) : 1.0, sp = s, d = 0;
        if (s * s >= 1e-3 && t < 1) { /* a near-mirror lobe keeps s, as the centroid keeps w = alpha */
            double par, perp;
            moments(s, mu, 0, &par, &perp);
            sp = lt_si_lw_s_of_moment(km, perp);
            double extra = par - kernel_moment(km, sp);
            d = extra > 0 ? LT_SI_LW_K * sqrt(extra) : 0;
            sp += t * (s - sp);
            d *= 1 - t;
        }
        ls[i] = (float)sp;
        ld[i] = (float)d;
    }
}
