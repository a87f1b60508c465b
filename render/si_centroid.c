/* render/si_centroid.c: the lobe's centroid direction for --reflect centroid (render/si.h,
 * docs/accuracy.md part 3).
 *
 * For a material of roughness s (alpha = s^2) and a view at mu = n.v, the single-scattering lobe
 * f_ss (n.l) with F = 1 has a mean direction C = int f_ss (n.l) l dl, which lies in the plane of n
 * and v. L_spec is read along the direction mix(R, n, w) that points along C: the same form as
 * the dominant direction (w = s^2 for every mu), with w tabulated over mu instead. Why: at grazing
 * views the true lobe leans toward n by more than s^2 says and is cut by the horizon; issue 14
 * measured +0.5 dB (studio) and +2.4 dB (venice) for this direction with exact tables.
 *
 * C by importance sampling of the distribution of normals on a fixed 64 x 64 midpoint grid (so
 * the table is deterministic): h from D(h)(n.h), l = reflect(-v, h), weight
 * f (n.l) / pdf = G2 (v.h) / (mu (n.h)). Then, with t = tan(angle from n to C),
 * w = k / (k + t), k = sin(theta_v) - t mu, clamped to [0, 1]. The angle functions are
 * platform/dmath.h's (si-fixed reads these weights: the same table bits on every target). */
#include <math.h>

#include "platform/dmath.h"
#include "render/si.h"
#include "shading/ggx.h"

#define GRID 64
#define PI_D 3.14159265358979323846

void lt_si_centroid_weights(double s, int n, float *w)
{
    const double a = s * s;
    for (int i = 0; i < n; i++) {
        double mu = n > 1 ? (double)i / (n - 1) : 1.0;
        if (mu < 0.01) mu = 0.01; /* the grazing node: the lobe of mu = 0.01 */
        if (a < 1e-3) {            /* a near-mirror lobe is R itself, within the grid's resolution */
            w[i] = (float)a;
            continue;
        }
        const double sv = sqrt(1.0 - mu * mu), v[3] = {sv, 0.0, mu};
        double cx = 0, cz = 0;
        for (int j1 = 0; j1 < GRID; j1++) {
            double u1 = (j1 + 0.5) / GRID, th = lt_dm_atan2(a * sqrt(u1 / (1.0 - u1)), 1.0);
            double st = lt_dm_sin(th), ct = lt_dm_cos(th);
            for (int j2 = 0; j2 < GRID; j2++) {
                double ph = 2.0 * PI_D * (j2 + 0.5) / GRID;
                double h[3] = {st * lt_dm_cos(ph), st * lt_dm_sin(ph), ct};
                double vh = v[0] * h[0] + v[2] * h[2];
                if (vh <= 0) continue;
                double l[3] = {2 * vh * h[0] - v[0], 2 * vh * h[1], 2 * vh * h[2] - v[2]};
                if (l[2] <= 0) continue;
                double wt = lt_ggx_G2(a, mu, l[2]) * vh / (mu * ct);
                cx += wt * l[0];
                cz += wt * l[2];
            }
        }
        /* R = (-sv, 0, mu): the angle from n toward R's side */
        double t = cz > 0 ? -cx / cz : 1e9;
        double k = sv - t * mu, den = k + t, ww = den > 0 ? k / den : 1.0;
        w[i] = (float)(ww < 0 ? 0 : ww > 1 ? 1 : ww);
    }
}
