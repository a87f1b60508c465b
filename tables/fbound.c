/* tables/fbound.c: tables/fbound.h. */
#include "tables/fbound.h"

#include <math.h>

#include "shading/fresnel.h"

static double clampd(double x, double hi) { return x > 0.0 ? (x < hi ? x : hi) : 0.0; }

double lt_fbound(double r, double g)
{
    double x = clampd(r, LT_R_MAX) / LT_R_MAX * (LT_FBOUND_NR - 1);
    double y = clampd(g, 1.0) * (LT_FBOUND_NG - 1);
    int i = (int)x, j = (int)y;
    if (i > LT_FBOUND_NR - 2) i = LT_FBOUND_NR - 2;
    if (j > LT_FBOUND_NG - 2) j = LT_FBOUND_NG - 2;
    /* On a node line the cell beside it adds nothing: read the line alone. */
    int i1 = x > i ? i + 1 : i, j1 = y > j ? j + 1 : j;
    /* The smallest margin f - (1 - g) of the cell's corners, added to 1 - g: never below the
     * paper's 1 - g (itself proven safe, docs/model.md section 3), and exact on the nodes. */
    const float *t = lt_fbound_table;
    const int ii[4] = {i, i1, i, i1}, jj[4] = {j, j, j1, j1};
    double m = INFINITY;
    for (int k = 0; k < 4; k++) {
        double gk = (double)jj[k] / (LT_FBOUND_NG - 1);
        double mk = (double)t[jj[k] * LT_FBOUND_NR + ii[k]] - (1.0 - gk);
        m = mk < m ? mk : m;
    }
    double w = (1.0 - clampd(g, 1.0)) + (m > 0.0 ? m : 0.0);
    return w < 1.0 ? w : 1.0;
}

void lt_fbound_sweep(lt_sweep *sw, double *st[LT_P_COUNT])
{
    static const int res[LT_P_COUNT] = {33, 33, 2, 2};
    lt_sweep_default(sw, st, res, 0);
    for (int i = 0; i < LT_FBOUND_NR; i++) st[LT_P_R][i] = LT_R_MAX * i / (LT_FBOUND_NR - 1);
    for (int j = 0; j < LT_FBOUND_NG; j++) st[LT_P_G][j] = (double)j / (LT_FBOUND_NG - 1);
    sw->n[LT_P_R] = LT_FBOUND_NR;
    sw->n[LT_P_G] = LT_FBOUND_NG;
}

int lt_fbound_compute(float *out, lt_pool *pool)
{
    double st[LT_P_COUNT][40];
    double *stp[LT_P_COUNT] = {st[0], st[1], st[2], st[3]};
    double f[LT_FBOUND_NG * LT_FBOUND_NR];
    lt_sweep sw;
    lt_fbound_sweep(&sw, stp);
    if (lt_fg_compute_rg(&sw, f, pool) != 0) return -1;
    for (int k = 0; k < LT_FBOUND_NG * LT_FBOUND_NR; k++) {
        double v = f[k] < 1.0 ? (f[k] > 0.0 ? f[k] : 0.0) : 1.0; /* +Inf (no constraint): 1 */
        float x = (float)v;
        out[k] = (double)x > v ? nextafterf(x, 0.0f) : x;
    }
    return 0;
}
