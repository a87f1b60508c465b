/* render/fis.c: filtered importance sampling over the prepared model (see fis.h). */
#include "render/fis.h"

#include <math.h>

#include "render/is_eval.h"
#include "render/sampling.h"

#define PI_D 3.14159265358979323846

float lt_fis_lod(double pdf, int N, double omega_p)
{
    if (N < 1) N = 1;
    if (!(pdf > 0.0) || !(omega_p > 0.0)) return 1e9f; /* the coarsest level (clamped by the sampler) */
    double omega_s = 1.0 / ((double)N * pdf);
    double lod = 0.5 * log2(omega_s / omega_p) + 1.0;
    if (!(lod > 0.0)) return 0.0f;
    return lod < 1e9 ? (float)lod : 1e9f;
}

static void pyr_read(const lt_env_pyramid *pyr, const double d[3], double pdf, int N, double L[3])
{
    float df[3] = {(float)d[0], (float)d[1], (float)d[2]}, rgb[3];
    float lod = lt_fis_lod(pdf, N, (double)lt_env_pyramid_texel_sr(pyr, df));
    lt_env_pyramid_sample(pyr, df, lod, rgb);
    L[0] = rgb[0], L[1] = rgb[1], L[2] = rgb[2];
}

static void wrap2(double u[2], const double off[2])
{
    for (int k = 0; k < 2; k++) {
        double x = u[k] + off[k];
        if (x >= 1.0) x -= 1.0;
        u[k] = x;
    }
}

int lt_fis_shade(const lt_is_ctx *c, const float n[3], const float v[3], const lt_is_mat *m, uint32_t pixel_index,
                 uint32_t seed, int spp, float out_rgb[3])
{
    lt_isx_px p;
    if (!c->pyr || lt_isx_setup(&p, m, n, v, c->lobes) != 0) {
        out_rgb[0] = out_rgb[1] = out_rgb[2] = 0.0f;
        return LT_IS_BAD_INPUT;
    }
    if (spp < 1) spp = 1;
    double acc[3] = {0, 0, 0};
    if (p.delta) {
        double d[3], F[3], L[3];
        lt_isx_mirror(&p, d, F);
        pyr_read(c->pyr, d, 1e300, 1, L); /* a delta: lod 0 */
        for (int k = 0; k < 3; k++) acc[k] += F[k] * L[k];
    }
    int nss = 0, ncos = 0;
    if (p.q_ss > 0.0 && p.q_cos > 0.0) {
        nss = (int)floor(p.q_ss * spp + 0.5);
        if (nss < 1) nss = 1;
        ncos = spp - nss;
        if (ncos < 1) ncos = 1;
    } else if (p.q_ss > 0.0) {
        nss = spp;
    } else if (p.q_cos > 0.0) {
        ncos = spp;
    }
    double off_ss[2] = {0, 0}, off_cos[2] = {0, 0};
    if (c->fis_rotate) {
        uint32_t key = lt_smp_hash2(pixel_index, seed);
        off_ss[0] = lt_smp_u01(lt_smp_hash2(key, 11u)), off_ss[1] = lt_smp_u01(lt_smp_hash2(key, 12u));
        off_cos[0] = lt_smp_u01(lt_smp_hash2(key, 13u)), off_cos[1] = lt_smp_u01(lt_smp_hash2(key, 14u));
    }
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < nss; i++) {
        double u[2], h[3], wi[3], fss[3], fcos[3], pv, g21, F[3], dw[3], L[3];
        lt_smp_hammersley((uint32_t)i, (uint32_t)nss, u);
        wrap2(u, off_ss);
        lt_smp_ggx_vndf(m->alpha, p.wo, u[0], u[1], h);
        lt_smp_reflect(p.wo, h, wi);
        if (!(wi[2] > 0.0)) continue;
        lt_isx_eval(&p, wi, fss, fcos, &pv, &g21, F);
        if (!(g21 > 0.0)) continue;
        lt_isx_to_world(&p, wi, dw);
        pyr_read(c->pyr, dw, pv, nss, L);
        for (int k = 0; k < 3; k++) sum[k] += F[k] * g21 * L[k];
    }
    for (int k = 0; k < 3 && nss > 0; k++) acc[k] += sum[k] / nss, sum[k] = 0.0;
    for (int i = 0; i < ncos; i++) {
        double u[2], wi[3], fss[3], fcos[3], pv, dw[3], L[3];
        lt_smp_hammersley((uint32_t)i, (uint32_t)ncos, u);
        wrap2(u, off_cos);
        lt_smp_cosine(u[0], u[1], wi);
        if (!(wi[2] > 0.0)) continue;
        lt_isx_eval(&p, wi, fss, fcos, &pv, NULL, NULL);
        lt_isx_to_world(&p, wi, dw);
        pyr_read(c->pyr, dw, lt_smp_cosine_pdf(wi[2]), ncos, L);
        for (int k = 0; k < 3; k++) sum[k] += fcos[k] * PI_D * L[k];
    }
    for (int k = 0; k < 3 && ncos > 0; k++) acc[k] += sum[k] / ncos;
    return lt_isx_finish(acc, out_rgb);
}
