/* render/chart.c: render/chart.h. */
#include "render/chart.h"

#include <string.h>

#include "platform/dmath.h"

void lt_chart_material(int row, int col, lt_material *m)
{
    static const double rho0 = 0.8, r0 = 0.04, g0 = 0.0, rho1 = 0.0;
    static const double r1[3] = {0.955, 0.638, 0.538}, g1[3] = {0.9, 0.6, 0.5};
    double t = col / 6.0;
    m->s = (float)(row / 6.0);
    for (int k = 0; k < 3; k++) {
        m->rho[k] = (float)((1 - t) * rho0 + t * rho1);
        m->r[k] = (float)((1 - t) * r0 + t * r1[k]);
        m->g[k] = (float)((1 - t) * g0 + t * g1[k]);
    }
}

void lt_chart_centre(int row, int col, float c[3])
{
    c[0] = (float)((col - 3) * LT_CHART_SPACING);
    c[1] = (float)((3 - row) * LT_CHART_SPACING);
    c[2] = 0.0f;
}

static int bad(int segments) { return segments < 4 || segments > 4096 || (segments & 1); }

uint32_t lt_chart_sphere_nv(int segments) { return bad(segments) ? 0 : (uint32_t)((segments / 2 + 1) * (segments + 1)); }
uint32_t lt_chart_sphere_nt(int segments) { return bad(segments) ? 0 : (uint32_t)(segments * (segments - 2)); }

int lt_chart_sphere(int segments, float *pos, float *nrm, float *uv, uint32_t *idx)
{
    if (bad(segments)) return -1;
    const int S = segments, L = S / 2;
    const double pi = 3.14159265358979323846;
    for (int r = 0; r <= L; r++)
        for (int k = 0; k <= S; k++) {
            double th = pi * r / L, ph = 2.0 * pi * k / S;
            size_t v = (size_t)(r * (S + 1) + k);
            float *p = pos + 3 * v;
            p[0] = (float)(lt_dm_sin(th) * lt_dm_cos(ph));
            p[1] = (float)lt_dm_cos(th);
            p[2] = (float)(-lt_dm_sin(th) * lt_dm_sin(ph));
            memcpy(nrm + 3 * v, p, 3 * sizeof(float));
            if (uv) {
                uv[2 * v] = (float)k / (float)S;
                uv[2 * v + 1] = (float)r / (float)L;
            }
        }
    uint32_t n = 0;
    for (int r = 0; r < L; r++)
        for (int k = 0; k < S; k++) {
            uint32_t a = (uint32_t)(r * (S + 1) + k), b = a + 1, d = (uint32_t)((r + 1) * (S + 1) + k), e = d + 1;
            if (r != 0) idx[n++] = a, idx[n++] = d, idx[n++] = b;
            if (r != L - 1) idx[n++] = b, idx[n++] = d, idx[n++] = e;
        }
    return (int)(n / 3);
}
