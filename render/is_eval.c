/* render/is_eval.c: the shading frame, prepared curves, smooth lobes and the mirror of is/fis. */
#include "render/is_eval.h"

#include <float.h>
#include <math.h>

#include "render/sampling.h"

#define PI_D 3.14159265358979323846

void lt_isx_seg(const lt_is_mat *m, double mu, int *i, float *t)
{
    float x = !(mu > 0.0) ? 0.0f : (mu < 1.0 ? (float)mu : 1.0f);
    int lo = 0, hi = LT_IS_MU_N - 1; /* mu[lo] <= x <= mu[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (m->mu[mid] <= x) lo = mid;
        else hi = mid;
    }
    float d = m->mu[hi] - m->mu[lo];
    float f = d > 0.0f ? (x - m->mu[lo]) / d : 0.0f;
    *i = lo;
    *t = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
}

/* Cubic Hermite on segment i of the mu nodes: values v, node derivatives dv. */
static float curve_at(const lt_is_mat *m, const float *v, const float *dv, int i, float t)
{
    float h = m->mu[i + 1] - m->mu[i], t2 = t * t, t3 = t2 * t;
    float h00 = 2.0f * t3 - 3.0f * t2 + 1.0f, h10 = t3 - 2.0f * t2 + t, h01 = -2.0f * t3 + 3.0f * t2, h11 = t3 - t2;
    float y = h00 * v[i] + h10 * h * dv[i] + h01 * v[i + 1] + h11 * h * dv[i + 1];
    return y > 0.0f ? (y < 1.0f ? y : 1.0f) : 0.0f; /* every curve is an albedo; no overshoot */
}

/* The albedos at mu for the diffuse variant `kind` (render/material.h). */
static void albedo_md(const lt_is_mat *m, int kind, float mu, lt_is_albedo *a)
{
    const int md = lt_model_kind_out_g((lt_model_kind)kind);
    int i;
    float t;
    lt_isx_seg(m, mu, &i, &t);
    a->E = curve_at(m, m->E, m->dE, i, t);
    for (int c = 0; c < 3; c++) {
        a->Ess[c] = curve_at(m, m->Ess[c], m->dEss[c], i, t);
        a->Esd[c] = curve_at(m, m->Esd[md][c], m->dEsd[md][c], i, t);
        a->ss[c] = a->Ess[c];
        a->ms[c] = m->s > 0.0f ? m->Fms[c] * (1.0f - a->E) : 0.0f;
        float dp = 1.0f - a->Esd[c];
        a->d[c] = m->rho[c] * m->wd[c] * (dp > 0.0f ? dp : 0.0f);
    }
}

void lt_is_mat_albedo(const lt_is_mat *m, float mu, lt_is_albedo *a)
{
    albedo_md(m, m->model, mu, a);
}

int lt_isx_setup(lt_isx_px *p, const lt_is_mat *m, const float n[3], const float v[3], int lobes)
{
    p->m = m;
    p->model = m->model; /* the variant m was prepared for (lt_is_mat_set_model): m->wd follows it */
    p->lobes = lobes ? (lobes & LT_IS_LOBE_ALL) : LT_IS_LOBE_ALL;
    double nn[3] = {n[0], n[1], n[2]}, vv[3] = {v[0], v[1], v[2]};
    double ln = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
    double lv = sqrt(vv[0] * vv[0] + vv[1] * vv[1] + vv[2] * vv[2]);
    if (!(ln > 1e-20) || !(lv > 1e-20) || !(ln < 1e300) || !(lv < 1e300)) return -1;
    for (int k = 0; k < 3; k++) nn[k] /= ln, vv[k] /= lv;
    double mu = nn[0] * vv[0] + nn[1] * vv[1] + nn[2] * vv[2];
    double tx = vv[0] - mu * nn[0], ty = vv[1] - mu * nn[1], tz = vv[2] - mu * nn[2];
    double lt = sqrt(tx * tx + ty * ty + tz * tz);
    for (int k = 0; k < 3; k++) p->n[k] = nn[k];
    if (lt > 1e-7) {
        p->t[0] = tx / lt, p->t[1] = ty / lt, p->t[2] = tz / lt;
        p->b[0] = nn[1] * p->t[2] - nn[2] * p->t[1];
        p->b[1] = nn[2] * p->t[0] - nn[0] * p->t[2];
        p->b[2] = nn[0] * p->t[1] - nn[1] * p->t[0];
    } else {
        lt_smp_onb(nn, p->t, p->b); /* v along n: any azimuth */
    }
    /* mu_o from the tangent length where that is the better conditioned of the two */
    double mo = mu > 0.0 ? (mu < 1.0 ? mu : 1.0) : 0.0;
    double so = lt > 1e-7 && mu > 0.0 ? (lt < 1.0 ? lt : 1.0) : sqrt(1.0 - mo * mo);
    if (mu <= 0.0) so = 1.0;
    p->wo[0] = so, p->wo[1] = 0.0, p->wo[2] = mo;
    p->mu_o = mo;
    double a = lt_smp_ggx_alpha(m->alpha);
    p->a_o = sqrt(mo * mo + a * a * (1.0 - mo * mo));

    lt_is_albedo al;
    albedo_md(m, p->model, (float)mo, &al);
    p->E_o = al.E;
    for (int c = 0; c < 3; c++) p->Esd_o[c] = al.Esd[c];
    p->delta = m->s > 0.0f ? 0 : (p->lobes & LT_IS_LOBE_SS) != 0;
    p->ss_smooth = m->s > 0.0f && (p->lobes & LT_IS_LOBE_SS);
    double ass = 0.0, acs = 0.0;
    for (int c = 0; c < 3; c++) {
        p->alb_ss[c] = p->ss_smooth ? al.ss[c] : 0.0;
        p->alb_cos[c] = ((p->lobes & LT_IS_LOBE_MS) ? al.ms[c] : 0.0f) + ((p->lobes & LT_IS_LOBE_D) ? al.d[c] : 0.0f);
        ass += p->alb_ss[c];
        acs += p->alb_cos[c];
    }
    /* Lobe choice by albedo (mean over channels), each live lobe kept at >= 25%: the GGX lobe of
     * a dielectric has a small albedo but carries the environment's highlights, which dominate the
     * error (docs/is.md: the 25% floor halves fis's RMSE and cuts is's by 30% against a 5% floor). */
    int live_ss = p->ss_smooth, live_cos = acs > 0.0;
    if (!live_ss && !live_cos) p->q_ss = p->q_cos = 0.0;
    else if (!live_cos) p->q_ss = 1.0, p->q_cos = 0.0;
    else if (!live_ss) p->q_ss = 0.0, p->q_cos = 1.0;
    else {
        double q = ass / (ass + acs);
        q = q < 0.25 ? 0.25 : (q > 0.75 ? 0.75 : q);
        p->q_ss = q, p->q_cos = 1.0 - q;
    }
    return 0;
}

void lt_isx_to_world(const lt_isx_px *p, const double l[3], double w[3])
{
    for (int k = 0; k < 3; k++) w[k] = l[0] * p->t[k] + l[1] * p->b[k] + l[2] * p->n[k];
}

void lt_isx_to_local(const lt_isx_px *p, const double w[3], double l[3])
{
    l[0] = w[0] * p->t[0] + w[1] * p->t[1] + w[2] * p->t[2];
    l[1] = w[0] * p->b[0] + w[1] * p->b[1] + w[2] * p->b[2];
    l[2] = w[0] * p->n[0] + w[1] * p->n[1] + w[2] * p->n[2];
}

void lt_isx_eval(const lt_isx_px *p, const double wi[3], double fss[3], double fcos[3], double *p_vndf,
                 double *g21, double fr[3])
{
    const lt_is_mat *m = p->m;
    for (int c = 0; c < 3; c++) fss[c] = fcos[c] = 0.0;
    if (fr) fr[0] = fr[1] = fr[2] = 0.0;
    *p_vndf = 0.0;
    if (g21) *g21 = 0.0;
    double mi = wi[2];
    if (!(mi > 0.0)) return;
    if (mi > 1.0) mi = 1.0;
    if (p->ss_smooth) {
        double hx = p->wo[0] + wi[0], hy = p->wo[1] + wi[1], hz = p->wo[2] + wi[2];
        double l = sqrt(hx * hx + hy * hy + hz * hz);
        if (l > 0.0) {
            hx /= l, hy /= l, hz /= l;
            double oh = p->wo[0] * hx + p->wo[1] * hy + p->wo[2] * hz;
            oh = oh > 0.0 ? (oh < 1.0 ? oh : 1.0) : 0.0;
            double a = lt_smp_ggx_alpha(m->alpha);
            double D = lt_ggx_D(a, hz), V = lt_ggx_V(a, p->mu_o, mi);
            double ai = sqrt(mi * mi + a * a * (1.0 - mi * mi));
            double den = mi * p->a_o + p->mu_o * ai;
            if (g21) *g21 = den > 0.0 ? mi * (p->mu_o + p->a_o) / den : 0.0;
            *p_vndf = D / (2.0 * (p->mu_o + p->a_o));
            for (int c = 0; c < 3; c++) {
                double F = lt_fresnel_conductor(m->nk[c], oh);
                if (fr) fr[c] = F;
                fss[c] = F * D * V;
            }
        }
    }
    if (p->lobes & (LT_IS_LOBE_MS | LT_IS_LOBE_D)) {
        int i;
        float t;
        lt_isx_seg(m, mi, &i, &t);
        float Ei = curve_at(m, m->E, m->dE, i, t);
        for (int c = 0; c < 3; c++) {
            float f = 0.0f;
            if ((p->lobes & LT_IS_LOBE_MS) && m->s > 0.0f) f += lt_model_fms(m->Fms[c], p->E_o, Ei, m->Eavg);
            if (p->lobes & LT_IS_LOBE_D) {
                int md = lt_model_kind_in_g((lt_model_kind)p->model);
                float Esi = curve_at(m, m->Esd[md][c], m->dEsd[md][c], i, t);
                f += lt_model_fd(m->rho[c] * m->wd[c], p->Esd_o[c], Esi, m->Esd_avg[md][c]);
            }
            fcos[c] = f;
        }
    }
}

void lt_isx_mirror(const lt_isx_px *p, double dir[3], double F[3])
{
    double l[3] = {-p->wo[0], -p->wo[1], p->wo[2]};
    lt_isx_to_world(p, l, dir);
    for (int c = 0; c < 3; c++) F[c] = lt_fresnel_conductor(p->m->nk[c], p->mu_o);
}

int lt_isx_finish(const double acc[3], float out[3])
{
    int flags = 0;
    for (int c = 0; c < 3; c++) {
        double x = acc[c];
        if (x != x) {
            x = 0.0;
            flags |= LT_IS_NONFINITE;
        } else if (x > (double)FLT_MAX) {
            x = (double)FLT_MAX;
            flags |= LT_IS_CLAMPED;
        } else if (x < 0.0) {
            x = 0.0;
        }
        out[c] = (float)x;
    }
    return flags;
}
