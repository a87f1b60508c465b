/* tables/lut_bake.c: bake specs into tables. E_ss^F, D0 and E_spec0,avg share one quadrature per
 * (mu, s) across all (r, g) (lt_model_ss_nodes), which makes the 4D table cost about what the
 * Fresnel evaluations cost. */
#include "tables/lut_bake.h"

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "platform/dmath.h"
#include "platform/mem.h"
#include "shading/model.h"

static const int qparams[LT_TQ_COUNT][LT_P_COUNT + 1] = {
    {2, LT_P_MU, LT_P_S}, {1, LT_P_S}, {2, LT_P_R, LT_P_G}, {4, LT_P_MU, LT_P_S, LT_P_R, LT_P_G},
    {3, LT_P_MU, LT_P_S, LT_P_R}, {2, LT_P_S, LT_P_R},
};

int lt_tab_quantity_params(int q, int params[LT_P_COUNT])
{
    if ((unsigned)q >= LT_TQ_COUNT) return 0;
    for (int i = 0; i < qparams[q][0]; i++) params[i] = qparams[q][1 + i];
    return qparams[q][0];
}

void lt_tab_param_range(int param, float *lo, float *hi)
{
    *lo = 0.0f;
    *hi = param == LT_P_R ? (float)LT_R_MAX : 1.0f;
}

int lt_tab_default_res(int q, int param)
{
    if (q == LT_TQ_FAVG) return 32;
    return (param == LT_P_R || param == LT_P_G) ? 16 : 32;
}

void lt_tab_spec_full(lt_tab_spec *sp, int q, lt_tab_format format, const int res[LT_P_COUNT])
{
    memset(sp, 0, sizeof *sp);
    sp->quantity = q;
    sp->format = format;
    int ps[LT_P_COUNT];
    sp->ndims = lt_tab_quantity_params(q, ps);
    for (int d = 0; d < sp->ndims; d++) {
        lt_tab_axis *a = &sp->axis[d];
        a->param = ps[d];
        /* mu: square map, nodes (i/(n-1))^2, because E(mu) dips to ~0.89 at mu ~ alpha (grazing
         * shadowing of smooth surfaces) and linear nodes miss that for s < ~0.3: at 32 x 32 the
         * square map cuts the off-grid error of E from 9.5e-2 to 2.9e-2 max, 3.3e-3 to 4.9e-4 rms. */
        /* r: denser towards the clamp (nodes 0.99 (1 - (1 - i/(n-1))^2)), where n_max = (1+sqrt r)/(1-sqrt r)
         * runs from 20 to 398 and moves the grazing Fresnel dip: E_ss^F 32x32x16x16 off-grid error
         * 2.6e-3 -> 1.7e-3 rms, 7.1e-2 -> 5.0e-2 max. */
        a->map = ps[d] == LT_P_MU ? LT_MAP_SQUARE : ps[d] == LT_P_R ? LT_MAP_SQUARE_HI : LT_MAP_LINEAR;
        a->res = res && res[ps[d]] > 0 ? res[ps[d]] : lt_tab_default_res(q, ps[d]);
        lt_tab_param_range(ps[d], &a->lo, &a->hi);
    }
}

int lt_tab_spec_check(const lt_tab_spec *sp, char *err, size_t errlen)
{
    if ((unsigned)sp->quantity >= LT_TQ_COUNT) return snprintf(err, errlen, "unknown table quantity %d", sp->quantity), -1;
    if ((unsigned)sp->format >= LT_TAB_FORMATS) return snprintf(err, errlen, "unknown table format %d", (int)sp->format), -1;
    int ps[LT_P_COUNT], np = lt_tab_quantity_params(sp->quantity, ps);
    if (sp->ndims < 1 || sp->ndims > np)
        return snprintf(err, errlen, "%s: %d axes (it has %d parameters; 1..%d may be axes)", lt_tab_quantity_name(sp->quantity),
                        sp->ndims, np, np), -1;
    for (int d = 0; d < sp->ndims; d++) {
        const lt_tab_axis *a = &sp->axis[d];
        int ok = 0;
        for (int i = 0; i < np; i++) ok |= ps[i] == a->param;
        for (int e = 0; e < d; e++)
            if (sp->axis[e].param == a->param) ok = 0;
        if (!ok)
            return snprintf(err, errlen, "%s: axis %d (%s) is not a distinct parameter of it", lt_tab_quantity_name(sp->quantity), d,
                            lt_tab_param_name(a->param)), -1;
        float lo, hi;
        lt_tab_param_range(a->param, &lo, &hi);
        if (a->res < 2 || a->res > 4096)
            return snprintf(err, errlen, "%s: axis %s resolution %d is outside 2..4096", lt_tab_quantity_name(sp->quantity),
                            lt_tab_param_name(a->param), a->res), -1;
        if (!(a->lo >= lo) || !(a->hi <= hi) || !(a->hi > a->lo) || (unsigned)a->map > LT_MAP_SQUARE_HI)
            return snprintf(err, errlen, "%s: axis %s range [%g, %g] is outside [%g, %g] or empty", lt_tab_quantity_name(sp->quantity),
                            lt_tab_param_name(a->param), (double)a->lo, (double)a->hi, (double)lo, (double)hi), -1;
    }
    return 0;
}

double lt_tab_eval(int q, const double p[LT_P_COUNT])
{
    switch (q) {
    case LT_TQ_E: return lt_model_E(p[LT_P_MU], p[LT_P_S]);
    case LT_TQ_EAVG: return lt_model_Eavg(p[LT_P_S]);
    case LT_TQ_FAVG: return lt_model_Favg(p[LT_P_R], p[LT_P_G]);
    case LT_TQ_ESS: return lt_model_Ess(p[LT_P_MU], p[LT_P_S], p[LT_P_R], p[LT_P_G]);
    case LT_TQ_D0: return lt_model_D0(p[LT_P_MU], p[LT_P_S], p[LT_P_R]);
    case LT_TQ_ESPEC0AVG: return lt_model_Espec0avg(p[LT_P_S], p[LT_P_R]);
    default: return 0.0;
    }
}

/* ---- the grid of one spec ---- */

typedef struct bake {
    const lt_tab_spec *sp;
    double *out;
    int nval[LT_P_COUNT];
    double *val[LT_P_COUNT];
    size_t pstride[LT_P_COUNT]; /* 0 for a fixed parameter */
    double *eavg;               /* per s index */
    double *favg0;              /* per r index, F_avg(r, 0) */
    lt_nk *nk;                  /* per (r, g) index, r fastest */
    atomic_int fail;
} bake;

/* Merges nodes whose c = w_o.h lie within 0.5% of each other (bins uniform in ln c above 1e-6),
 * keeping each bin's weight and mean c. Both the albedo sum and the first moment are exact, so the
 * error in sum w F(c) is (1/2) F'' var(c) per bin: relative bins keep it ~1e-6 even across the
 * Brewster dip of a large-n dielectric (width ~1/n). Shrinks ~5000-20000 nodes to <= 2800 (measured error <= 7e-7). */
#define BIN_LOG_STEP 0.00498754151 /* ln 1.005 */
#define BINS 2800
static size_t compress(double *c, double *w, size_t n)
{
    double W[BINS] = {0}, C[BINS] = {0};
    for (size_t j = 0; j < n; j++) {
        int b = c[j] < 1e-6 ? 0 : 1 + (int)(lt_dm_log(c[j] * 1e6) / BIN_LOG_STEP);
        if (b >= BINS) b = BINS - 1;
        W[b] += w[j];
        C[b] += w[j] * c[j];
    }
    size_t m = 0;
    for (int b = 0; b < BINS; b++)
        if (W[b] > 0.0) c[m] = C[b] / W[b], w[m] = W[b], m++;
    return m;
}

size_t lt_tab_nodes(double mu, double s, double **c, double **w, size_t *cap)
{
    for (;;) {
        size_t n = lt_model_ss_nodes(mu, s, *c, *w, *cap);
        if (n <= *cap) return compress(*c, *w, n);
        size_t nc = n + n / 4;
        double *a = lt_realloc(*c, nc * sizeof **c), *b = a ? lt_realloc(*w, nc * sizeof **w) : NULL;
        if (a) *c = a;
        if (b) *w = b;
        if (!a || !b) return 0;
        *cap = nc;
    }
}

static double fresnel_sum(const lt_nk *nk, const double *c, const double *w, size_t n)
{
    double s = 0.0;
    for (size_t j = 0; j < n; j++) s += w[j] * lt_fresnel_conductor(*nk, c[j]);
    return s;
}

static double wsum(const double *w, size_t n)
{
    double s = 0.0;
    for (size_t j = 0; j < n; j++) s += w[j];
    return s;
}

static void job_eavg(void *ctx, int i, int worker)
{
    (void)worker;
    bake *b = ctx;
    b->eavg[i] = lt_model_Eavg(b->val[LT_P_S][i]);
}

/* E, E_avg, F_avg: one point per item. */
static void job_point(void *ctx, int index, int worker)
{
    (void)worker;
    bake *b = ctx;
    int ps[LT_P_COUNT], np = lt_tab_quantity_params(b->sp->quantity, ps), rest = index;
    double p[LT_P_COUNT] = {0};
    size_t idx = 0;
    for (int i = 0; i < np; i++) {
        int k = rest % b->nval[ps[i]];
        rest /= b->nval[ps[i]];
        p[ps[i]] = b->val[ps[i]][k];
        idx += (size_t)k * b->pstride[ps[i]];
    }
    b->out[idx] = lt_tab_eval(b->sp->quantity, p);
}

/* E_ss^F and D0: one (mu, s) per item, every (r, g) inside. */
static void job_mus(void *ctx, int index, int worker)
{
    (void)worker;
    bake *b = ctx;
    int im = index % b->nval[LT_P_MU], is = index / b->nval[LT_P_MU];
    size_t cap = 4096;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w);
    size_t n = c && w ? lt_tab_nodes(b->val[LT_P_MU][im], b->val[LT_P_S][is], &c, &w, &cap) : 0;
    if (!n) {
        atomic_store(&b->fail, 1);
        lt_free(c), lt_free(w);
        return;
    }
    size_t base = (size_t)im * b->pstride[LT_P_MU] + (size_t)is * b->pstride[LT_P_S];
    int nr = b->nval[LT_P_R];
    if (b->sp->quantity == LT_TQ_ESS) {
        for (int ig = 0; ig < b->nval[LT_P_G]; ig++)
            for (int ir = 0; ir < nr; ir++)
                b->out[base + (size_t)ir * b->pstride[LT_P_R] + (size_t)ig * b->pstride[LT_P_G]] =
                    fresnel_sum(&b->nk[ir + nr * ig], c, w, n);
    } else { /* D0 = 1 - E_ss^F(g=0) - F_ms (1 - E) */
        double E = wsum(w, n), s = b->val[LT_P_S][is];
        for (int ir = 0; ir < nr; ir++) {
            double ess = fresnel_sum(&b->nk[ir], c, w, n);
            double ms = s > 0.0 ? lt_model_Fms_ex(b->favg0[ir], b->eavg[is]) * (1.0 - E) : 0.0;
            b->out[base + (size_t)ir * b->pstride[LT_P_R]] = 1.0 - (ess + ms);
        }
    }
    lt_free(c), lt_free(w);
}

/* E_spec0,avg(s, r): one s per item, the avg mu nodes inside, every r inside those. */
static void job_s(void *ctx, int is, int worker)
{
    (void)worker;
    bake *b = ctx;
    double mu[LT_MODEL_AVG_NODES], mw[LT_MODEL_AVG_NODES], s = b->val[LT_P_S][is];
    int nm = lt_model_avg_nodes(mu, mw, LT_MODEL_AVG_NODES), nr = b->nval[LT_P_R];
    double *acc = lt_calloc((size_t)nr, sizeof *acc);
    size_t cap = 4096;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w), Eavg = 0.0, Eacc[LT_MODEL_AVG_NODES];
    if (!acc || !c || !w) goto fail;
    for (int i = 0; i < nm; i++) {
        size_t n = lt_tab_nodes(mu[i], s, &c, &w, &cap);
        if (!n) goto fail;
        Eacc[i] = wsum(w, n);
        Eavg += mw[i] * Eacc[i];
        for (int ir = 0; ir < nr; ir++) acc[ir] += mw[i] * fresnel_sum(&b->nk[ir], c, w, n);
    }
    if (!(s > 0.0)) Eavg = 1.0;
    for (int ir = 0; ir < nr; ir++) {
        double fms = s > 0.0 ? lt_model_Fms_ex(b->favg0[ir], Eavg) : 0.0, msum = 0.0;
        for (int i = 0; i < nm; i++) msum += mw[i] * (1.0 - Eacc[i]);
        b->out[(size_t)is * b->pstride[LT_P_S] + (size_t)ir * b->pstride[LT_P_R]] = acc[ir] + fms * msum;
    }
    lt_free(acc), lt_free(c), lt_free(w);
    return;
fail:
    atomic_store(&b->fail, 1);
    lt_free(acc), lt_free(c), lt_free(w);
}

static void run(lt_pool *pool, int count, lt_pool_fn fn, void *ctx)
{
    if (pool) lt_pool_for(pool, count, fn, ctx);
    else
        for (int i = 0; i < count; i++) fn(ctx, i, 0);
}

int lt_tab_bake_values(const lt_tab_spec *sp, double *values, lt_pool *pool, char *err, size_t errlen)
{
    if (lt_tab_spec_check(sp, err, errlen) != 0) return -1;
    bake b;
    memset(&b, 0, sizeof b);
    b.sp = sp;
    b.out = values;
    atomic_init(&b.fail, 0);
    int ps[LT_P_COUNT], np = lt_tab_quantity_params(sp->quantity, ps), rc = -1;
    for (int p = 0; p < LT_P_COUNT; p++) b.nval[p] = 1;
    for (int i = 0; i < np; i++) {
        int p = ps[i], d = -1;
        for (int e = 0; e < sp->ndims; e++)
            if (sp->axis[e].param == p) d = e;
        b.nval[p] = d >= 0 ? sp->axis[d].res : 1;
        b.val[p] = lt_malloc((size_t)b.nval[p] * sizeof(double));
        if (!b.val[p]) goto done;
        if (d >= 0) {
            size_t st = 1;
            for (int e = 0; e < d; e++) st *= (size_t)sp->axis[e].res;
            b.pstride[p] = st;
            for (int k = 0; k < b.nval[p]; k++) b.val[p][k] = lt_tab_node(&sp->axis[d], k);
        } else {
            double v = sp->fixed[p], lo = 0.0, hi = p == LT_P_R ? LT_R_MAX : 1.0;
            b.val[p][0] = !(v > lo) ? lo : (v > hi ? hi : v);
        }
    }
    for (int p = 0; p < LT_P_COUNT; p++)
        if (!b.val[p]) {
            b.val[p] = lt_malloc(sizeof(double));
            if (!b.val[p]) goto done;
            b.val[p][0] = 0.0;
        }
    int q = sp->quantity, nr = b.nval[LT_P_R], ng = b.nval[LT_P_G], ns = b.nval[LT_P_S], nm = b.nval[LT_P_MU];
    if (q == LT_TQ_ESS || q == LT_TQ_D0 || q == LT_TQ_ESPEC0AVG) {
        b.nk = lt_malloc((size_t)nr * (size_t)ng * sizeof *b.nk);
        b.favg0 = lt_malloc((size_t)nr * sizeof *b.favg0);
        if (!b.nk || !b.favg0) goto done;
        for (int ig = 0; ig < ng; ig++)
            for (int ir = 0; ir < nr; ir++)
                b.nk[ir + nr * ig] = lt_fresnel_nk(b.val[LT_P_R][ir], q == LT_TQ_ESS ? b.val[LT_P_G][ig] : 0.0);
        for (int ir = 0; ir < nr; ir++) b.favg0[ir] = lt_model_Favg(b.val[LT_P_R][ir], 0.0);
    }
    if (q == LT_TQ_D0) {
        b.eavg = lt_malloc((size_t)ns * sizeof *b.eavg);
        if (!b.eavg) goto done;
        run(pool, ns, job_eavg, &b);
    }
    if (q == LT_TQ_ESS || q == LT_TQ_D0) run(pool, nm * ns, job_mus, &b);
    else if (q == LT_TQ_ESPEC0AVG) run(pool, ns, job_s, &b);
    else {
        int count = 1;
        for (int i = 0; i < np; i++) count *= b.nval[ps[i]];
        run(pool, count, job_point, &b);
    }
    rc = atomic_load(&b.fail) ? -1 : 0;
    if (rc) snprintf(err, errlen, "%s: out of memory while baking", lt_tab_quantity_name(q));
done:
    if (rc && !atomic_load(&b.fail)) snprintf(err, errlen, "out of memory while baking");
    for (int p = 0; p < LT_P_COUNT; p++) lt_free(b.val[p]);
    lt_free(b.eavg), lt_free(b.favg0), lt_free(b.nk);
    return rc;
}

int lt_tab_bake(lt_tab *out, const lt_tab_spec *specs, int n, lt_pool *pool, char *err, size_t errlen)
{
    for (int i = 0; i < n; i++) memset(&out[i], 0, sizeof out[i]);
    for (int i = 0; i < n; i++) {
        const lt_tab_spec *sp = &specs[i];
        if (lt_tab_spec_check(sp, err, errlen) != 0) goto fail;
        if (lt_tab_alloc(&out[i], sp->quantity, sp->format, sp->ndims, sp->axis) != 0) {
            snprintf(err, errlen, "%s: cannot allocate the table", lt_tab_quantity_name(sp->quantity));
            goto fail;
        }
        for (int p = 0; p < LT_P_COUNT; p++) out[i].fixed[p] = sp->fixed[p];
        for (int d = 0; d < sp->ndims; d++) out[i].fixed[sp->axis[d].param] = 0.0f;
        double *v = lt_malloc(out[i].count * sizeof *v);
        if (!v) {
            snprintf(err, errlen, "%s: out of memory", lt_tab_quantity_name(sp->quantity));
            goto fail;
        }
        int rc = lt_tab_bake_values(sp, v, pool, err, errlen);
        if (rc == 0) lt_tab_store(&out[i], v, sp->remap);
        lt_free(v);
        if (rc) goto fail;
    }
    return 0;
fail:
    for (int i = 0; i < n; i++) lt_tab_free(&out[i]);
    return -1;
}
