/* tables/lut_check.c: f(g) and the white furnace. */
#include "tables/lut_check.h"

#include <math.h>
#include <stdatomic.h>
#include <string.h>

#include "platform/mem.h"
#include "shading/model.h"
#include "tables/fbound.h"
#include "tables/lut_bake.h"

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int uniq(double *v, int n)
{
    /* insertion sort (n is small), then drop duplicates */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && cmp_d(&v[j - 1], &v[j]) > 0; j--) {
            double t = v[j];
            v[j] = v[j - 1], v[j - 1] = t;
        }
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || v[i] != v[m - 1]) v[m++] = v[i];
    return m;
}

void lt_sweep_default(lt_sweep *sw, double *st[LT_P_COUNT], const int res[LT_P_COUNT], int g_step20)
{
    for (int p = 0; p < LT_P_COUNT; p++) {
        double hi = p == LT_P_R ? LT_R_MAX : 1.0;
        int n = res[p] < 2 ? 2 : res[p], k = 0;
        if (p == LT_P_G && g_step20) n = 21;
        for (int i = 0; i < n; i++) st[p][k++] = hi * i / (n - 1);
        if (p == LT_P_MU) st[p][k++] = 1e-7;
        if (p == LT_P_S) st[p][k++] = 1e-6;
        if (p == LT_P_G && g_step20) /* g multiples of 0.05 exactly */
            for (int i = 0; i < 21; i++) st[p][i] = i / 20.0;
        sw->n[p] = uniq(st[p], k);
        sw->v[p] = st[p];
    }
}

/* ---- f(g) ---- */

typedef struct fgctx {
    const lt_sweep *sw;
    double *eavg;   /* per s */
    double *favg;   /* per (r, g), r fastest */
    lt_nk *nk;      /* per (r, g) */
    double *fmin;   /* per item x g */
    int *argr;      /* per item x g */
    double *frg;    /* optional: per item x (r, g), r fastest */
    atomic_int fail;
} fgctx;

static void fg_eavg(void *ctx, int i, int w)
{
    (void)w;
    fgctx *c = ctx;
    c->eavg[i] = lt_model_Eavg(c->sw->v[LT_P_S][i]);
}

static void fg_item(void *ctx, int index, int worker)
{
    (void)worker;
    fgctx *c = ctx;
    const lt_sweep *sw = c->sw;
    int nm = sw->n[LT_P_MU], nr = sw->n[LT_P_R], ng = sw->n[LT_P_G];
    int im = index % nm, is = index / nm;
    double s = sw->v[LT_P_S][is];
    size_t cap = 4096;
    double *cc = lt_malloc(cap * sizeof *cc), *ww = lt_malloc(cap * sizeof *ww);
    size_t n = cc && ww ? lt_tab_nodes(sw->v[LT_P_MU][im], s, &cc, &ww, &cap) : 0;
    double *fm = c->fmin + (size_t)index * ng;
    int *ar = c->argr + (size_t)index * ng;
    for (int ig = 0; ig < ng; ig++) fm[ig] = INFINITY, ar[ig] = -1;
    if (c->frg)
        for (int k = 0; k < nr * ng; k++) c->frg[(size_t)index * nr * ng + (size_t)k] = INFINITY;
    if (!n) {
        atomic_store(&c->fail, 1);
        lt_free(cc), lt_free(ww);
        return;
    }
    double E = 0.0;
    for (size_t j = 0; j < n; j++) E += ww[j];
    for (int ir = 0; ir < nr; ir++) {
        double d0 = 0.0;
        for (int ig = 0; ig < ng; ig++) {
            const lt_nk *nk = &c->nk[ir + nr * ig];
            double ess = 0.0;
            for (size_t j = 0; j < n; j++) ess += ww[j] * lt_fresnel_conductor(*nk, cc[j]);
            double ms = s > 0.0 ? lt_model_Fms_ex(c->favg[ir + nr * ig], c->eavg[is]) * (1.0 - E) : 0.0;
            double dp = 1.0 - (ess + ms);
            if (ig == 0) d0 = dp;
            if (!(d0 >= 1e-9)) continue; /* mirror at grazing: D' = D0 = 0, no constraint */
            double ratio = dp / d0;
            if (ratio < fm[ig]) fm[ig] = ratio, ar[ig] = ir;
            if (c->frg) c->frg[((size_t)index * ng + ig) * nr + ir] = ratio;
        }
    }
    lt_free(cc), lt_free(ww);
}

/* Runs the ratio D'/D0 over the sweep; c->fmin/argr per item and, when frg_out is set, the
 * minimum over (mu, s) per (r, g) into frg_out[r + nr g]. */
static int fg_run(fgctx *c, const lt_sweep *sw, double *frg_out, lt_pool *pool)
{
    memset(c, 0, sizeof *c);
    c->sw = sw;
    atomic_init(&c->fail, 0);
    int nm = sw->n[LT_P_MU], ns = sw->n[LT_P_S], nr = sw->n[LT_P_R], ng = sw->n[LT_P_G], items = nm * ns;
    /* g must start at 0: D0 is the g = 0 column */
    if (ng < 1 || sw->v[LT_P_G][0] != 0.0) return -1;
    c->eavg = lt_malloc((size_t)ns * sizeof *c->eavg);
    c->favg = lt_malloc((size_t)nr * ng * sizeof *c->favg);
    c->nk = lt_malloc((size_t)nr * ng * sizeof *c->nk);
    c->fmin = lt_malloc((size_t)items * ng * sizeof *c->fmin);
    c->argr = lt_malloc((size_t)items * ng * sizeof *c->argr);
    if (frg_out) c->frg = lt_malloc((size_t)items * ng * nr * sizeof *c->frg);
    if (!c->eavg || !c->favg || !c->nk || !c->fmin || !c->argr || (frg_out && !c->frg)) return -1;
    for (int ig = 0; ig < ng; ig++)
        for (int ir = 0; ir < nr; ir++) {
            c->nk[ir + nr * ig] = lt_fresnel_nk(sw->v[LT_P_R][ir], sw->v[LT_P_G][ig]);
            c->favg[ir + nr * ig] = lt_model_Favg(sw->v[LT_P_R][ir], sw->v[LT_P_G][ig]);
        }
    if (pool) lt_pool_for(pool, ns, fg_eavg, c);
    else
        for (int i = 0; i < ns; i++) fg_eavg(c, i, 0);
    if (pool) lt_pool_for(pool, items, fg_item, c);
    else
        for (int i = 0; i < items; i++) fg_item(c, i, 0);
    if (atomic_load(&c->fail)) return -1;
    for (int k = 0; frg_out && k < nr * ng; k++) {
        double m = INFINITY;
        for (int it = 0; it < items; it++) {
            double v = c->frg[(size_t)it * nr * ng + (size_t)k];
            m = v < m ? v : m;
        }
        frg_out[k] = m;
    }
    return 0;
}

static void fg_free(fgctx *c)
{
    lt_free(c->eavg), lt_free(c->favg), lt_free(c->nk), lt_free(c->fmin), lt_free(c->argr), lt_free(c->frg);
}

int lt_fg_compute(const lt_sweep *sw, lt_fg_row *rows, lt_pool *pool)
{
    fgctx c;
    int rc = -1;
    if (fg_run(&c, sw, NULL, pool) != 0) goto done;
    int nm = sw->n[LT_P_MU], items = nm * sw->n[LT_P_S], ng = sw->n[LT_P_G];
    for (int ig = 0; ig < ng; ig++) {
        lt_fg_row *r = &rows[ig];
        memset(r, 0, sizeof *r);
        r->g = sw->v[LT_P_G][ig];
        r->f = INFINITY;
        r->weight = lt_model_diffuse_weight_d(r->g);
        for (int it = 0; it < items; it++) {
            double v = c.fmin[(size_t)it * ng + ig];
            if (v < r->f) {
                r->f = v;
                r->mu = sw->v[LT_P_MU][it % nm];
                r->s = sw->v[LT_P_S][it / nm];
                r->r = sw->v[LT_P_R][c.argr[(size_t)it * ng + ig]];
            }
        }
    }
    rc = 0;
done:
    fg_free(&c);
    return rc;
}

int lt_fg_compute_rg(const lt_sweep *sw, double *f_rg, lt_pool *pool)
{
    fgctx c;
    int rc = fg_run(&c, sw, f_rg, pool);
    fg_free(&c);
    return rc;
}

void lt_fg_cubic(const lt_fg_row *rows, int n, double c[4])
{
    double A[4][5] = {{0}};
    for (int i = 0; i < n; i++) {
        double x = rows[i].g, y = rows[i].f, p[4] = {1, x, x * x, x * x * x};
        if (!isfinite(y)) continue;
        for (int a = 0; a < 4; a++) {
            for (int b = 0; b < 4; b++) A[a][b] += p[a] * p[b];
            A[a][4] += p[a] * y;
        }
    }
    for (int k = 0; k < 4; k++) { /* Gauss-Jordan with partial pivoting */
        int piv = k;
        for (int i = k + 1; i < 4; i++)
            if (fabs(A[i][k]) > fabs(A[piv][k])) piv = i;
        for (int j = 0; j < 5; j++) {
            double t = A[k][j];
            A[k][j] = A[piv][j], A[piv][j] = t;
        }
        double d = A[k][k];
        if (fabs(d) < 1e-300) {
            c[0] = c[1] = c[2] = c[3] = 0.0;
            return;
        }
        for (int j = 0; j < 5; j++) A[k][j] /= d;
        for (int i = 0; i < 4; i++)
            if (i != k) {
                double f = A[i][k];
                for (int j = 0; j < 5; j++) A[i][j] -= f * A[k][j];
            }
    }
    for (int k = 0; k < 4; k++) c[k] = A[k][4];
}

/* ---- white furnace ---- */

typedef struct fctx {
    const lt_sweep *sw;
    const lt_tab *t;
    lt_furnace *part; /* per s index */
} fctx;

static void stat_init(lt_furnace_stat *s)
{
    memset(s, 0, sizeof *s);
    s->max_total = -INFINITY;
    s->min_total = INFINITY;
    s->min_total_g0 = INFINITY;
    s->max_loss = -INFINITY;
    s->max_loss_ss = -INFINITY;
}

static void at(double dst[LT_P_COUNT], double mu, double s, double r, double g)
{
    dst[LT_P_MU] = mu, dst[LT_P_S] = s, dst[LT_P_R] = r, dst[LT_P_G] = g;
}

static void stat_add(lt_furnace_stat *st, double total, double spec, double ess, double mu, double s, double r, double g)
{
    st->points++;
    st->mean_total += total;
    if (total > st->max_total) st->max_total = total, at(st->max_at, mu, s, r, g);
    if (total < st->min_total) st->min_total = total, at(st->min_all_at, mu, s, r, g);
    if (g == 0.0 && total < st->min_total_g0) st->min_total_g0 = total, at(st->min_at, mu, s, r, g);
    if (g >= 0.5 && r >= 0.5) {
        double loss = 1.0 - spec;
        st->nloss++;
        if (loss > st->max_loss) st->max_loss = loss, at(st->loss_at, mu, s, r, g);
        if (1.0 - ess > st->max_loss_ss) st->max_loss_ss = 1.0 - ess;
        st->mean_loss += loss;
    }
}

static void furnace_s(void *ctx, int is, int worker)
{
    (void)worker;
    fctx *c = ctx;
    const lt_sweep *sw = c->sw;
    const lt_tab *t = c->t;
    lt_furnace *o = &c->part[is];
    stat_init(&o->orig);
    stat_init(&o->reduced);
    stat_init(&o->bound);
    stat_init(&o->albedo);
    float s = (float)sw->v[LT_P_S][is];
    float xs[1] = {s};
    float eavg = lt_tab_sample(&t[LT_TQ_EAVG], xs, LT_TAB_LINEAR);
    for (int ig = 0; ig < sw->n[LT_P_G]; ig++)
        for (int ir = 0; ir < sw->n[LT_P_R]; ir++) {
            float r = (float)sw->v[LT_P_R][ir], g = (float)sw->v[LT_P_G][ig];
            float xrg[2] = {r, g};
            float favg = lt_tab_sample(&t[LT_TQ_FAVG], xrg, LT_TAB_LINEAR);
            float fms = lt_model_Fmsf(favg, eavg), w = lt_model_diffuse_weight(g);
            double wb = lt_fbound(r, g);
            for (int im = 0; im < sw->n[LT_P_MU]; im++) {
                float mu = (float)sw->v[LT_P_MU][im];
                float x2[2] = {mu, s}, x3[3] = {mu, s, r}, x4[4] = {mu, s, r, g};
                float E = lt_tab_sample(&t[LT_TQ_E], x2, LT_TAB_LINEAR);
                float ess = lt_tab_sample(&t[LT_TQ_ESS], x4, LT_TAB_LINEAR);
                float d0 = lt_tab_sample(&t[LT_TQ_D0], x3, LT_TAB_LINEAR);
                /* s = 0: the mirror has no multiple scattering (E = 1 exactly in the table) */
                double spec = (double)ess + (double)fms * (1.0 - (double)E);
                double dorig = 1.0 - spec > 0.0 ? 1.0 - spec : 0.0; /* rho D', never negative */
                stat_add(&o->orig, spec + dorig, spec, ess, mu, s, r, g);
                stat_add(&o->reduced, spec + (double)w * (double)d0, spec, ess, mu, s, r, g);
                stat_add(&o->bound, spec + wb * (double)d0, spec, ess, mu, s, r, g);
                stat_add(&o->albedo, spec + dorig, spec, ess, mu, s, r, g);
            }
        }
}

static void stat_merge(lt_furnace_stat *a, const lt_furnace_stat *b)
{
    if (b->max_total > a->max_total) a->max_total = b->max_total, memcpy(a->max_at, b->max_at, sizeof a->max_at);
    if (b->min_total < a->min_total) a->min_total = b->min_total, memcpy(a->min_all_at, b->min_all_at, sizeof a->min_all_at);
    a->mean_total += b->mean_total;
    if (b->min_total_g0 < a->min_total_g0) a->min_total_g0 = b->min_total_g0, memcpy(a->min_at, b->min_at, sizeof a->min_at);
    if (b->max_loss > a->max_loss) a->max_loss = b->max_loss, memcpy(a->loss_at, b->loss_at, sizeof a->loss_at);
    if (b->max_loss_ss > a->max_loss_ss) a->max_loss_ss = b->max_loss_ss;
    a->mean_loss += b->mean_loss;
    a->points += b->points;
    a->nloss += b->nloss;
}

int lt_furnace_run(const lt_sweep *sw, const lt_tab *t, lt_furnace *out, lt_pool *pool)
{
    if (!t) return -1;
    int ns = sw->n[LT_P_S];
    fctx c = {sw, t, lt_calloc((size_t)ns, sizeof(lt_furnace))};
    if (!c.part) return -1;
    if (pool) lt_pool_for(pool, ns, furnace_s, &c);
    else
        for (int i = 0; i < ns; i++) furnace_s(&c, i, 0);
    lt_furnace_stat *dst[4] = {&out->orig, &out->reduced, &out->bound, &out->albedo};
    for (int v = 0; v < 4; v++) {
        stat_init(dst[v]);
        for (int i = 0; i < ns; i++) { /* in order: deterministic */
            const lt_furnace *p = &c.part[i];
            const lt_furnace_stat *src[4] = {&p->orig, &p->reduced, &p->bound, &p->albedo};
            stat_merge(dst[v], src[v]);
        }
        if (dst[v]->nloss > 0) dst[v]->mean_loss /= (double)dst[v]->nloss;
        if (dst[v]->points > 0) dst[v]->mean_total /= (double)dst[v]->points;
    }
    lt_free(c.part);
    return 0;
}
