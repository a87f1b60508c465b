/* render/is.c: the is path. Per sample pair: one environment sample (tables/env_dist.h) and one
 * BSDF sample (lobe chosen by albedo: GGX visible normals, or cosine for f_ms + f_d), combined by
 * multi-sample MIS (Veach) with the power (default) or balance heuristic. The BSDF technique's
 * density is the mixture q_ss p_vndf + q_cos mu/pi, so MIS sees one BSDF technique. The s = 0
 * mirror is a delta: no other technique can produce its direction, so it is added exactly, F(mu_o)
 * times the radiance in the mirror direction, outside MIS. Sums are in double. */
#include "render/is.h"

#include <math.h>

#include "render/is_eval.h"
#include "render/sampling.h"

#define PI_D 3.14159265358979323846

static void env_radiance(const lt_is_ctx *c, const double d[3], double L[3])
{
    const lt_image *im = c->env;
    double u, v;
    lt_env_uv_from_dir(d, &u, &v);
    if (c->env_filter == LT_IS_ENV_BILINEAR) {
        float rgb[3];
        lt_env_bilinear(im, (float)u, (float)v, rgb);
        L[0] = rgb[0], L[1] = rgb[1], L[2] = rgb[2];
        return;
    }
    int x = (int)(u * im->w), y = (int)(v * im->h);
    if (x >= im->w) x = im->w - 1;
    if (y >= im->h) y = im->h - 1;
    if (x < 0) x = 0;
    if (y < 0) y = 0;
    const float *p = im->rgb + ((size_t)y * (size_t)im->w + (size_t)x) * 3;
    L[0] = p[0], L[1] = p[1], L[2] = p[2];
}

/* MIS weight of technique a against b, densities pa, pb (pa > 0). */
static double mis_w(int mode, double pa, double pb)
{
    if (mode == LT_IS_MIS_BALANCE) return pa / (pa + pb);
    double r = pb / pa;
    return 1.0 / (1.0 + r * r); /* power heuristic, overflow-free */
}

int lt_is_shade(const lt_is_ctx *c, const float n[3], const float v[3], const lt_is_mat *m, uint32_t pixel_index,
                uint32_t seed, int spp, float out_rgb[3])
{
    lt_isx_px p;
    if (lt_isx_setup(&p, m, n, v, c->lobes) != 0) {
        out_rgb[0] = out_rgb[1] = out_rgb[2] = 0.0f;
        return LT_IS_BAD_INPUT;
    }
    if (spp < 1) spp = 1;
    double acc[3] = {0, 0, 0}, mirror[3] = {0, 0, 0};
    if (p.delta) {
        double d[3], F[3], L[3];
        lt_isx_mirror(&p, d, F);
        env_radiance(c, d, L);
        for (int k = 0; k < 3; k++) mirror[k] = F[k] * L[k];
    }
    int smooth = p.q_ss + p.q_cos > 0.0;
    int use_env = smooth && c->mis != LT_IS_MIS_BSDF_ONLY;
    int use_bsdf = smooth && c->mis != LT_IS_MIS_ENV_ONLY;
    int mis = c->mis == LT_IS_MIS_BALANCE || c->mis == LT_IS_MIS_POWER;
    uint32_t key = lt_smp_hash2(pixel_index, seed);
    uint32_t k_env = lt_smp_hash2(key, 1u), k_bsdf = lt_smp_hash2(key, 2u);
    for (int i = 0; i < spp && smooth; i++) {
        if (use_env) {
            double u[2], dl[3], fss[3], fcos[3], pv, L[3];
            float dir[3];
            lt_smp_sobol2((uint32_t)i, k_env, u);
            double pe = lt_env_dist_sample(c->dist, (float)u[0], (float)u[1], dir);
            double dw[3] = {dir[0], dir[1], dir[2]};
            lt_isx_to_local(&p, dw, dl);
            if (pe > 0.0 && dl[2] > 0.0) {
                lt_isx_eval(&p, dl, fss, fcos, &pv, NULL, NULL);
                double pb = p.q_ss * pv + p.q_cos * lt_smp_cosine_pdf(dl[2]);
                double w = mis ? mis_w(c->mis, pe, pb) : 1.0;
                double mu = dl[2] > 1.0 ? 1.0 : dl[2];
                env_radiance(c, dw, L);
                for (int k = 0; k < 3; k++) acc[k] += (fss[k] + fcos[k]) * mu * L[k] * (w / pe);
            }
        }
        if (use_bsdf) {
            double u[2], wi[3], fss[3], fcos[3], pv, L[3], dw[3];
            lt_smp_sobol2((uint32_t)i, k_bsdf, u);
            /* The lobe is chosen by u[0] and u[0] rescaled, so each lobe's samples stay a
             * stratified subset of the 2D point set (a separate 1D choice would break that). */
            if (u[0] < p.q_ss) {
                double h[3];
                lt_smp_ggx_vndf(m->alpha, p.wo, u[0] / p.q_ss, u[1], h);
                lt_smp_reflect(p.wo, h, wi);
            } else {
                double u0 = p.q_cos > 0.0 ? (u[0] - p.q_ss) / p.q_cos : 0.0;
                lt_smp_cosine(u0 < 1.0 ? u0 : 0.9999999999999999, u[1], wi);
            }
            if (!(wi[2] > 0.0)) continue;
            lt_isx_eval(&p, wi, fss, fcos, &pv, NULL, NULL);
            double pb = p.q_ss * pv + p.q_cos * lt_smp_cosine_pdf(wi[2]);
            if (!(pb > 0.0)) continue;
            lt_isx_to_world(&p, wi, dw);
            double w = 1.0;
            if (mis) {
                float df[3] = {(float)dw[0], (float)dw[1], (float)dw[2]};
                double pe = lt_env_dist_pdf(c->dist, df);
                w = mis_w(c->mis, pb, pe);
            }
            double mu = wi[2] > 1.0 ? 1.0 : wi[2];
            env_radiance(c, dw, L);
            for (int k = 0; k < 3; k++) acc[k] += (fss[k] + fcos[k]) * mu * L[k] * (w / pb);
        }
    }
    for (int k = 0; k < 3; k++) acc[k] = mirror[k] + acc[k] / spp;
    return lt_isx_finish(acc, out_rgb);
}
