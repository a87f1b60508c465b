/* render/is_prep.c: preparing materials for is/fis: the model's albedo curves in mu, by the
 * model's own quadratures (shading/model.h via tables/lut_bake.h's compacted E nodes), once per
 * distinct roughness, for both diffuse models at once. */
#include <math.h>
#include <string.h>

#include "platform/mem.h"
#include "render/is.h"
#include "tables/lut_bake.h"

static float clamp01f(float x) { return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f; } /* NaN -> 0 */

/* The constants of one material that need no E quadrature. */
static void prep_consts(const lt_material *mi, lt_model_kind model, lt_is_mat *o)
{
    memset(o, 0, sizeof *o);
    o->s = clamp01f(mi->s);
    o->alpha = (double)o->s * (double)o->s;
    for (int c = 0; c < 3; c++) {
        o->rho[c] = clamp01f(mi->rho[c]);
        o->r[c] = (float)lt_fresnel_clamp_r((double)mi->r[c]);
        o->g[c] = clamp01f(mi->g[c]);
        o->nk[c] = lt_fresnel_nk(o->r[c], o->g[c]);
    }
    lt_is_mat_set_model(o, model);
    double mu[LT_MODEL_AVG_NODES], w[LT_MODEL_AVG_NODES];
    lt_model_avg_nodes(mu, w, LT_MODEL_AVG_NODES);
    o->mu[0] = 0.0f;
    for (int j = 0; j < LT_MODEL_AVG_NODES; j++) o->mu[j + 1] = (float)mu[j];
    o->mu[LT_IS_MU_N - 1] = 1.0f;
}

/* Accumulates the node set (c, w) of mu node j into material o: E, E_ss^F at g, and E_ss^F at
 * g = 0 (into Esd[0]; finish() adds F_ms (1 - E) to both diffuse curves). */
static void prep_node(lt_is_mat *o, int j, const double *c, const double *w, size_t n)
{
    lt_nk nk0[3];
    for (int ch = 0; ch < 3; ch++) nk0[ch] = lt_fresnel_nk(o->r[ch], 0.0);
    double E = 0.0, ess[3] = {0, 0, 0}, es0[3] = {0, 0, 0};
    for (size_t q = 0; q < n; q++) {
        E += w[q];
        for (int ch = 0; ch < 3; ch++) {
            ess[ch] += w[q] * lt_fresnel_conductor(o->nk[ch], c[q]);
            es0[ch] += w[q] * lt_fresnel_conductor(nk0[ch], c[q]);
        }
    }
    o->E[j] = (float)E;
    for (int ch = 0; ch < 3; ch++) {
        o->Ess[ch][j] = (float)ess[ch];
        o->Esd[0][ch][j] = (float)es0[ch]; /* [0]: at g = 0, [1]: at the material's g */
        o->Esd[1][ch][j] = (float)ess[ch];
    }
}

/* Node derivatives for cubic Hermite: the derivative of the parabola through each node and its
 * neighbours (one-sided parabolas at the ends). */
static void slopes(const float *x, const float *y, float *d)
{
    int n = LT_IS_MU_N;
    for (int i = 0; i < n; i++) {
        int a = i == 0 ? 0 : (i == n - 1 ? n - 3 : i - 1);
        double x0 = x[a], x1 = x[a + 1], x2 = x[a + 2], h0 = x1 - x0, h1 = x2 - x1;
        double d0 = (y[a + 1] - y[a]) / h0, d1 = (y[a + 2] - y[a + 1]) / h1, m;
        if (i == 0) m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        else if (i == n - 1) m = ((2.0 * h1 + h0) * d1 - h1 * d0) / (h0 + h1);
        else m = (h1 * d0 + h0 * d1) / (h0 + h1);
        d[i] = (float)m;
    }
}

/* After all mu nodes: E_avg, F_ms, and the diffuse's E_spec and its average, per model. The
 * averages use the model's own rule (lt_model_avg_nodes), so they match lt_model_Eavg /
 * lt_model_Especavg. */
static void prep_finish(lt_is_mat *o)
{
    double mu[LT_MODEL_AVG_NODES], w[LT_MODEL_AVG_NODES];
    lt_model_avg_nodes(mu, w, LT_MODEL_AVG_NODES);
    double Eavg = 0.0;
    if (o->s > 0.0f)
        for (int j = 0; j < LT_MODEL_AVG_NODES; j++) Eavg += w[j] * (double)o->E[j + 1];
    else
        Eavg = 1.0; /* the mirror, exactly (lt_model_Eavg) */
    o->Eavg = (float)Eavg;
    for (int ch = 0; ch < 3; ch++) {
        o->Fms[ch] = (float)lt_model_Fms_ex(lt_model_Favg(o->r[ch], o->g[ch]), Eavg);
        for (int md = 0; md < 2; md++) {
            double gd = md ? (double)o->g[ch] : 0.0; /* [1]: at the material's g */
            double fmsd = lt_model_Fms_ex(lt_model_Favg(o->r[ch], gd), Eavg);
            double avg = 0.0;
            float *es_row = o->Esd[md][ch];
            for (int j = 0; j < LT_IS_MU_N; j++) {
                double es = (double)es_row[j];
                if (o->s > 0.0f) es += fmsd * (1.0 - (double)o->E[j]);
                if (es > 1.0) es = 1.0;
                es_row[j] = (float)es;
                if (j >= 1 && j <= LT_MODEL_AVG_NODES) avg += w[j - 1] * es;
            }
            o->Esd_avg[md][ch] = (float)avg;
            slopes(o->mu, es_row, o->dEsd[md][ch]);
        }
        slopes(o->mu, o->Ess[ch], o->dEss[ch]);
    }
    slopes(o->mu, o->E, o->dE);
}

int lt_is_mats_prepare(const lt_material *m, int n, lt_model_kind model, lt_is_mat *out)
{
    if (n <= 0) return 0;
    unsigned char *done = lt_calloc((size_t)n, 1);
    if (!done) return -1;
    for (int i = 0; i < n; i++) prep_consts(&m[i], model, &out[i]);
    size_t cap = 4096;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w);
    int rc = (c && w) ? 0 : -1;
    for (int i = 0; i < n && rc == 0; i++) {
        if (done[i]) continue;
        float s = out[i].s;
        for (int j = 0; j < LT_IS_MU_N && rc == 0; j++) {
            size_t k = lt_tab_nodes((double)out[i].mu[j], (double)s, &c, &w, &cap);
            if (!k) {
                rc = -1;
                break;
            }
            for (int q = i; q < n; q++)
                if (!done[q] && out[q].s == s) prep_node(&out[q], j, c, w, k);
        }
        for (int q = i; q < n && rc == 0; q++) {
            if (done[q] || out[q].s != s) continue;
            prep_finish(&out[q]);
            done[q] = 1;
        }
    }
    lt_free(c);
    lt_free(w);
    lt_free(done);
    return rc;
}

int lt_is_mat_prepare(const lt_material *m, lt_model_kind model, lt_is_mat *out)
{
    return lt_is_mats_prepare(m, 1, model, out);
}

void lt_is_mat_set_model(lt_is_mat *m, lt_model_kind model)
{
    m->model = (unsigned)model < LT_MODEL_COUNT ? model : LT_MODEL_DEFAULT;
    for (int c = 0; c < 3; c++) m->wd[c] = (float)lt_model_kind_weight((lt_model_kind)m->model, m->r[c], m->g[c]);
}

void lt_is_mat_set_rho(lt_is_mat *m, const float rho[3])
{
    for (int c = 0; c < 3; c++) m->rho[c] = clamp01f(rho[c]);
}
