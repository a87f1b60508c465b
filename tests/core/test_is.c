/* The is and fis shading paths (render/is.h, render/fis.h) and their sampling helpers
 * (render/sampling.h): white furnace over (s, r, mu) with stated tolerances, conductors and the
 * original model <= 1, each lobe's albedo against shading/model.h's double quadrature, one lobe
 * against brute-force quadrature under a non-constant environment with env-only, BSDF-only and
 * MIS estimators agreeing, determinism, every DESIGN.md section 7 extreme finite, the VNDF
 * sampler's density (chi-square on a histogram, and it integrates to 1), the cosine density,
 * Owen-scrambled Sobol stratification and the FIS lod formula. No file I/O. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "render/fis.h"
#include "render/is.h"
#include "render/sampling.h"
#include "shading/model.h"
#include "tables/env_dist.h"
#include "tables/env_image.h"
#include "tables/env_mip.h"

#define PI 3.14159265358979323846

typedef struct env3 {
    lt_image im;
    lt_env_dist dist;
    lt_env_pyramid pyr;
} env3;

static void env_make(env3 *e, int w, int h, float v)
{
    assert_int_equal(lt_image_alloc(&e->im, w, h), 0);
    for (size_t i = 0; i < (size_t)w * h * 3; i++) e->im.rgb[i] = v;
}

static void env_finish(env3 *e)
{
    assert_int_equal(lt_env_dist_build(&e->dist, &e->im), 0);
    assert_int_equal(lt_env_pyramid_build(&e->pyr, &e->im), 0);
}

static void env_free(env3 *e)
{
    lt_env_dist_free(&e->dist);
    lt_env_pyramid_free(&e->pyr);
    lt_image_free(&e->im);
}

static lt_is_ctx ctx_of(const env3 *e, int mis)
{
    lt_is_ctx c;
    memset(&c, 0, sizeof c);
    c.env = &e->im;
    c.dist = &e->dist;
    c.pyr = &e->pyr;
    c.mis = mis;
    return c;
}

static lt_material mat(float rho, float s, float r, float g)
{
    lt_material m = {{rho, rho, rho}, s, {r, r, r}, {g, g, g}};
    return m;
}

/* v at angle acos(mu) from n = +y, in the xy plane. */
static void view_of(float mu, float v[3])
{
    v[0] = sqrtf(fmaxf(0.0f, 1.0f - mu * mu));
    v[1] = mu;
    v[2] = 0.0f;
}

static const float NY[3] = {0.0f, 1.0f, 0.0f};

/* ---- sampling helpers ---- */

static void test_sobol_stratified(void **st)
{
    (void)st;
    /* Every power-of-two prefix of a shuffled Owen-scrambled (0,2)-sequence is stratified:
     * 2^k points put one point in each of 2^k equal intervals of either coordinate, and in each
     * elementary 2^a x 2^(k-a) box. */
    for (uint32_t seed = 1; seed < 6; seed++)
        for (int k = 2; k <= 8; k += 3) {
            uint32_t n = 1u << k;
            int cnt[256];
            for (int a = 0; a <= k; a++) {
                memset(cnt, 0, sizeof cnt);
                for (uint32_t i = 0; i < n; i++) {
                    double u[2];
                    lt_smp_sobol2(i, seed * 7919u, u);
                    assert_true(u[0] >= 0.0 && u[0] < 1.0 && u[1] >= 0.0 && u[1] < 1.0);
                    int bx = (int)(u[0] * (1 << a)), by = (int)(u[1] * (1 << (k - a)));
                    cnt[bx * (1 << (k - a)) + by]++;
                }
                for (uint32_t b = 0; b < n; b++) assert_int_equal(cnt[b], 1);
            }
            memset(cnt, 0, sizeof cnt);
            for (uint32_t i = 0; i < n; i++) cnt[(int)(lt_smp_sobol1(i, seed) * n)]++;
            for (uint32_t b = 0; b < n; b++) assert_int_equal(cnt[b], 1);
        }
    /* different seeds give different points */
    double a[2], b[2];
    lt_smp_sobol2(3, 1, a);
    lt_smp_sobol2(3, 2, b);
    assert_true(a[0] != b[0] || a[1] != b[1]);
    /* Hammersley: in (0,1), first coordinate (i + 0.5)/n */
    double h[2];
    lt_smp_hammersley(3, 8, h);
    assert_true(fabs(h[0] - 3.5 / 8) < 1e-15 && h[1] > 0.0 && h[1] < 1.0);
}

static void test_cosine_pdf(void **st)
{
    (void)st;
    /* the density integrates to 1 over the hemisphere (midpoint rule in mu, exact in phi) */
    double sum = 0.0;
    int n = 4096;
    for (int i = 0; i < n; i++) {
        double mu = (i + 0.5) / n;
        sum += lt_smp_cosine_pdf(mu) * 2.0 * PI / n;
    }
    assert_true(fabs(sum - 1.0) < 1e-6);
    assert_true(lt_smp_cosine_pdf(-0.5) == 0.0);
    /* samples: unit, upper hemisphere, E[mu] = 2/3, E[mu^2] = 1/2 */
    lt_pcg32 r;
    lt_pcg32_seed(&r, 42, 1);
    double m1 = 0, m2 = 0;
    int N = 100000;
    for (int i = 0; i < N; i++) {
        double w[3];
        double u1 = lt_pcg32_u01(&r), u2 = lt_pcg32_u01(&r); /* in order: arguments are unsequenced */
        lt_smp_cosine(u1, u2, w);
        assert_true(fabs(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - 1.0) < 1e-12 && w[2] >= 0.0);
        m1 += w[2], m2 += w[2] * w[2];
    }
    assert_true(fabs(m1 / N - 2.0 / 3.0) < 4e-3);
    assert_true(fabs(m2 / N - 0.5) < 4e-3);
}

/* The density of reflected directions, over the whole sphere (0 where h is below the surface). */
static double vndf_pdf_dir(double alpha, const double wo[3], const double wi[3])
{
    double h[3] = {wo[0] + wi[0], wo[1] + wi[1], wo[2] + wi[2]};
    double l = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    if (!(l > 0.0)) return 0.0;
    if (!(h[2] / l > 0.0)) return 0.0;
    if (!((wo[0] * h[0] + wo[1] * h[1] + wo[2] * h[2]) > 0.0)) return 0.0;
    return lt_smp_ggx_vndf_pdf(alpha, wo[2], h[2] / l);
}

static void vndf_chi2(double alpha, double mu_o, uint64_t seed)
{
    enum { NZ = 16, NP = 16, SUB = 40 };
    double wo[3] = {sqrt(1.0 - mu_o * mu_o), 0.0, mu_o};
    static double expct[NZ * NP];
    static int obs[NZ * NP];
    double tot = 0.0;
    for (int iz = 0; iz < NZ; iz++)
        for (int ip = 0; ip < NP; ip++) {
            double acc = 0.0;
            for (int a = 0; a < SUB; a++)
                for (int b = 0; b < SUB; b++) {
                    double z = -1.0 + 2.0 * (iz + (a + 0.5) / SUB) / NZ;
                    double ph = 2.0 * PI * (ip + (b + 0.5) / SUB) / NP;
                    double sz = sqrt(fmax(0.0, 1.0 - z * z));
                    double wi[3] = {sz * cos(ph), sz * sin(ph), z};
                    acc += vndf_pdf_dir(alpha, wo, wi);
                }
            expct[iz * NP + ip] = acc * (2.0 / NZ) * (2.0 * PI / NP) / (SUB * SUB); /* dw = dz dphi */
            tot += expct[iz * NP + ip];
        }
    assert_true(fabs(tot - 1.0) < 2e-3); /* the density integrates to 1 */
    memset(obs, 0, sizeof obs);
    lt_pcg32 r;
    lt_pcg32_seed(&r, seed, 3);
    int N = 200000;
    for (int i = 0; i < N; i++) {
        double h[3], wi[3];
        double u1 = lt_pcg32_u01(&r), u2 = lt_pcg32_u01(&r);
        lt_smp_ggx_vndf(alpha, wo, u1, u2, h);
        assert_true(fabs(h[0] * h[0] + h[1] * h[1] + h[2] * h[2] - 1.0) < 1e-9 && h[2] >= 0.0);
        lt_smp_reflect(wo, h, wi);
        double z = wi[2] < -1.0 ? -1.0 : (wi[2] > 1.0 ? 1.0 : wi[2]);
        double ph = atan2(wi[1], wi[0]);
        if (ph < 0.0) ph += 2.0 * PI;
        int iz = (int)((z + 1.0) * 0.5 * NZ), ip = (int)(ph / (2.0 * PI) * NP);
        if (iz >= NZ) iz = NZ - 1;
        if (ip >= NP) ip = NP - 1;
        obs[iz * NP + ip]++;
    }
    /* chi-square, bins with expected count < 5 pooled */
    double chi = 0.0, pe = 0.0;
    int po = 0, dof = -1;
    for (int b = 0; b < NZ * NP; b++) {
        double e = expct[b] * N;
        if (e < 5.0) {
            pe += e, po += obs[b];
            continue;
        }
        chi += (obs[b] - e) * (obs[b] - e) / e;
        dof++;
    }
    if (pe >= 5.0) chi += (po - pe) * (po - pe) / pe, dof++;
    /* 99.9% quantile of chi^2(dof), Wilson-Hilferty */
    double z = 3.09, k = dof, q = k * pow(1.0 - 2.0 / (9.0 * k) + z * sqrt(2.0 / (9.0 * k)), 3.0);
    print_message("vndf alpha %.2f mu_o %.2f: chi2 %.1f dof %d (limit %.1f)\n", alpha, mu_o, chi, dof, q);
    assert_true(chi < q);
}

static void test_vndf_chi2(void **st)
{
    (void)st;
    vndf_chi2(0.5, 0.6, 11);
    vndf_chi2(0.25, 0.2, 12);
    vndf_chi2(1.0, 0.9, 13);
    vndf_chi2(0.5, 0.0, 14); /* grazing view */
}

/* ---- furnace ---- */

static void test_furnace_is_fis(void **st)
{
    (void)st;
    static const float ss[] = {0.0f, 0.05f, 0.3f, 0.6f, 1.0f};
    static const float rs[] = {0.0f, 0.04f, 0.5f, 0.9f};
    static const float mus[] = {1e-7f, 0.05f, 0.5f, 1.0f};
    lt_material ms[20];
    static lt_is_mat pm[20];
    int nm = 0;
    for (int i = 0; i < 5; i++)
        for (int j = 0; j < 4; j++) ms[nm++] = mat(1.0f, ss[i], rs[j], 0.0f);
    assert_int_equal(lt_is_mats_prepare(ms, nm, LT_MODEL_REDUCED, pm), 0);
    env3 e;
    env_make(&e, 32, 16, 1.0f);
    env_finish(&e);
    lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
    double worst = 0.0, worstf = 0.0, rms = 0.0;
    for (int k = 0; k < nm; k++)
        for (int q = 0; q < 4; q++) {
            float v[3], o[3], of[3];
            view_of(mus[q], v);
            assert_int_equal(lt_is_shade(&c, NY, v, &pm[k], (uint32_t)(k * 4 + q), 9u, 1024, o), 0);
            assert_int_equal(lt_fis_shade(&c, NY, v, &pm[k], 0u, 0u, 256, of), 0);
            for (int ch = 0; ch < 3; ch++) {
                worst = fmax(worst, fabs(o[ch] - 1.0));
                worstf = fmax(worstf, fabs(of[ch] - 1.0));
            }
            rms += (o[0] - 1.0) * (o[0] - 1.0);
        }
    print_message("furnace (rho 1, g 0, %d configs): is 1024 spp max |L - 1| %.4f rms %.4f; fis 256 max %.4f\n",
                  nm * 4, worst, sqrt(rms / (nm * 4)), worstf);
    assert_true(worst < 0.01);  /* is, 1024 sample pairs: measured 0.004 */
    assert_true(worstf < 0.02); /* fis, 256 Hammersley samples: measured 0.008 */
    env_free(&e);
}

static void test_furnace_conductors_original(void **st)
{
    (void)st;
    /* g = 1 (no diffuse in the reduced model) and the original model at g in {0.5, 1}: energy
     * <= 1 within the statistical tolerance. Original at g = 0 is the reduced model bit for bit. */
    static const float rs[] = {0.04f, 0.5f, 0.9f, (float)LT_R_MAX};
    lt_material ms[8];
    static lt_is_mat pm[8];
    for (int j = 0; j < 4; j++) {
        ms[j] = mat(1.0f, 0.5f, rs[j], 1.0f);
        ms[4 + j] = mat(1.0f, 0.5f, rs[j], 0.5f);
    }
    assert_int_equal(lt_is_mats_prepare(ms, 8, LT_MODEL_REDUCED, pm), 0);
    env3 e;
    env_make(&e, 32, 16, 1.0f);
    env_finish(&e);
    lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
    double mx = 0.0;
    for (int k = 0; k < 8; k++)
        for (int q = 0; q < 3; q++) {
            float v[3], o[3];
            view_of(q == 0 ? 0.02f : (q == 1 ? 0.4f : 1.0f), v);
            for (int w = 0; w < 2; w++) {
                lt_is_mat_set_model(&pm[k], w ? LT_MODEL_ORIGINAL : LT_MODEL_REDUCED);
                lt_is_shade(&c, NY, v, &pm[k], (uint32_t)q, 5u, 512, o);
                for (int ch = 0; ch < 3; ch++) mx = fmax(mx, o[ch]);
                lt_fis_shade(&c, NY, v, &pm[k], 0u, 0u, 128, o);
                for (int ch = 0; ch < 3; ch++) mx = fmax(mx, o[ch]);
            }
        }
    print_message("conductors / original: max furnace %.4f\n", mx);
    assert_true(mx < 1.01);
    /* original == reduced at g = 0 */
    lt_material m0 = mat(0.8f, 0.4f, 0.3f, 0.0f);
    static lt_is_mat a;
    assert_int_equal(lt_is_mat_prepare(&m0, LT_MODEL_REDUCED, &a), 0);
    float v[3], oa[3], ob[3];
    view_of(0.6f, v);
    lt_is_shade(&c, NY, v, &a, 3u, 4u, 64, oa);
    lt_is_mat_set_model(&a, LT_MODEL_ORIGINAL);
    lt_is_shade(&c, NY, v, &a, 3u, 4u, 64, ob);
    assert_memory_equal(oa, ob, sizeof oa);
    env_free(&e);
}

/* Each lobe's furnace value against the model's double quadrature (independent of the prepared
 * curves): SS -> E_ss^F(mu_o), MS -> F_ms (1 - E(mu_o)), D -> rho w(g) D0(mu_o) (reduced) or
 * rho D'(mu_o, g) (original). */
static void test_lobe_albedos(void **st)
{
    (void)st;
    lt_material m = {{0.7f, 0.5f, 0.3f}, 0.5f, {0.3f, 0.5f, 0.8f}, {0.2f, 0.4f, 0.6f}};
    static lt_is_mat pm;
    assert_int_equal(lt_is_mat_prepare(&m, LT_MODEL_REDUCED, &pm), 0);
    env3 e;
    env_make(&e, 32, 16, 1.0f);
    env_finish(&e);
    static const float mus[] = {0.1f, 0.45f, 0.9f};
    double worst_is = 0.0, worst_fis = 0.0, worst_tab = 0.0, Eavg = lt_model_Eavg(m.s);
    for (int q = 0; q < 3; q++) {
        double mu = mus[q], E = lt_model_E(mu, m.s);
        float v[3];
        view_of(mus[q], v);
        for (int lobe = 0; lobe < 4; lobe++) {
            int mask = lobe == 3 ? LT_IS_LOBE_D : (1 << lobe);
            lt_is_mat_set_model(&pm, lobe == 3 ? LT_MODEL_ORIGINAL : LT_MODEL_REDUCED);
            lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
            c.lobes = mask;
            float o[3], of[3];
            lt_is_shade(&c, NY, v, &pm, 17u, 1u, 2048, o);
            lt_fis_shade(&c, NY, v, &pm, 0u, 0u, 512, of);
            lt_is_albedo al;
            lt_is_mat_albedo(&pm, mus[q], &al);
            for (int ch = 0; ch < 3; ch++) {
                double r = m.r[ch], g = m.g[ch], ref, tab;
                if (lobe == 0) ref = lt_model_Ess(mu, m.s, r, g), tab = al.ss[ch];
                else if (lobe == 1) ref = lt_model_Fms_ex(lt_model_Favg(r, g), Eavg) * (1.0 - E), tab = al.ms[ch];
                else if (lobe == 2) /* D0 = D'(g = 0) = 1 - E_spec(g = 0), E_avg passed in (lt_model_D0 recomputes it) */
                    ref = m.rho[ch] * lt_model_diffuse_weight_d(g) * (1.0 - lt_model_Espec_ex(mu, m.s, r, 0.0, Eavg)), tab = al.d[ch];
                else ref = m.rho[ch] * (1.0 - lt_model_Espec_ex(mu, m.s, r, g, Eavg)), tab = al.d[ch];
                worst_is = fmax(worst_is, fabs(o[ch] - ref));
                worst_fis = fmax(worst_fis, fabs(of[ch] - ref));
                worst_tab = fmax(worst_tab, fabs(tab - ref));
            }
        }
    }
    print_message("lobe albedos vs model: prepared curves %.2e, is 2048 spp %.4f, fis 512 %.4f\n", worst_tab, worst_is,
                  worst_fis);
    assert_true(worst_tab < 3e-5); /* cubic Hermite between the 90 nodes: measured 5e-6 */
    assert_true(worst_is < 4e-3);
    assert_true(worst_fis < 6e-3);
    env_free(&e);
}

/* ---- a non-constant environment: brute force quadrature of f_ss ---- */

/* l = max(0, y) at the texel centre, plus a bright rectangle. */
static void env_sky(env3 *e)
{
    env_make(e, 64, 32, 0.0f);
    for (int y = 0; y < 32; y++)
        for (int x = 0; x < 64; x++) {
            double d[3];
            lt_env_dir_from_uv((x + 0.5) / 64, (y + 0.5) / 32, d);
            float l = (float)fmax(0.0, d[1]);
            if (x >= 36 && x < 40 && y >= 8 && y < 11) l += 30.0f;
            for (int c = 0; c < 3; c++) e->im.rgb[((size_t)y * 64 + x) * 3 + c] = l * (c == 0 ? 1.0f : (c == 1 ? 0.8f : 0.5f));
        }
    env_finish(e);
}

static void norm3(float v[3])
{
    float l = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] /= l, v[1] /= l, v[2] /= l;
}

/* int f_ss(wo, wi) mu_i L(wi) dwi, texel by texel (the radiance is constant on each texel), with
 * an SUB x SUB midpoint rule in (u, v) inside each texel; f from shading/model.h's float lobe. */
static void brute_ss(const env3 *e, const float n[3], const float v[3], const lt_material *m, double out[3])
{
    enum { SUB = 10 };
    /* local frame */
    double nn[3] = {n[0], n[1], n[2]}, vv[3] = {v[0], v[1], v[2]}, t[3], b[3];
    double mu = nn[0] * vv[0] + nn[1] * vv[1] + nn[2] * vv[2];
    for (int k = 0; k < 3; k++) t[k] = vv[k] - mu * nn[k];
    double lt = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
    for (int k = 0; k < 3; k++) t[k] /= lt;
    b[0] = nn[1] * t[2] - nn[2] * t[1], b[1] = nn[2] * t[0] - nn[0] * t[2], b[2] = nn[0] * t[1] - nn[1] * t[0];
    lt_vec3f wo = {(float)lt, 0.0f, (float)mu};
    lt_nkf nk[3];
    for (int c = 0; c < 3; c++) nk[c] = lt_fresnel_nkf(m->r[c], m->g[c]);
    int W = e->im.w, H = e->im.h;
    out[0] = out[1] = out[2] = 0.0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const float *L = e->im.rgb + ((size_t)y * W + x) * 3;
            if (!(L[0] > 0.0f)) continue;
            double acc[3] = {0, 0, 0};
            for (int a = 0; a < SUB; a++)
                for (int bb = 0; bb < SUB; bb++) {
                    double u = (x + (bb + 0.5) / SUB) / W, vq = (y + (a + 0.5) / SUB) / H, d[3];
                    lt_env_dir_from_uv(u, vq, d);
                    double dw = sin(PI * vq) * (2.0 * PI / W) * (PI / H) / (SUB * SUB);
                    lt_vec3f wi = {(float)(d[0] * t[0] + d[1] * t[1] + d[2] * t[2]),
                                   (float)(d[0] * b[0] + d[1] * b[1] + d[2] * b[2]),
                                   (float)(d[0] * nn[0] + d[1] * nn[1] + d[2] * nn[2])};
                    if (!(wi.z > 0.0f)) continue;
                    for (int c = 0; c < 3; c++) acc[c] += lt_model_fss(wo, wi, m->s, nk[c]) * wi.z * dw;
                }
            for (int c = 0; c < 3; c++) out[c] += acc[c] * L[c];
        }
}

static void test_quadrature_and_mis(void **st)
{
    (void)st;
    env3 e;
    env_sky(&e);
    lt_material m = mat(0.0f, 0.5f, 0.6f, 0.5f);
    static lt_is_mat pm;
    assert_int_equal(lt_is_mat_prepare(&m, LT_MODEL_REDUCED, &pm), 0);
    float n[3] = {0.3f, 1.0f, 0.2f}, v[3] = {-0.5f, 0.6f, 0.7f};
    norm3(n), norm3(v);
    double ref[3];
    brute_ss(&e, n, v, &m, ref);
    static const char *names[] = {"power", "balance", "env only", "bsdf only"};
    enum { K = 12, SPP = 256 };
    for (int mode = 0; mode < 4; mode++) {
        lt_is_ctx c = ctx_of(&e, mode);
        c.lobes = LT_IS_LOBE_SS;
        double s1[3] = {0, 0, 0}, s2[3] = {0, 0, 0};
        for (int k = 0; k < K; k++) {
            float o[3];
            assert_int_equal(lt_is_shade(&c, n, v, &pm, (uint32_t)k, 1234u, SPP, o), 0);
            for (int ch = 0; ch < 3; ch++) s1[ch] += o[ch], s2[ch] += (double)o[ch] * o[ch];
        }
        for (int ch = 0; ch < 3; ch++) {
            double mean = s1[ch] / K, se = sqrt(fmax(0.0, s2[ch] / K - mean * mean) / (K - 1));
            if (ch == 0)
                print_message("ss lobe, sky + rectangle, %s: %.5f +- %.5f (quadrature %.5f)\n", names[mode], mean, se,
                              ref[ch]);
            /* 4 standard errors, plus the quadrature's own error (~1e-3 relative) */
            assert_true(fabs(mean - ref[ch]) < 4.0 * se + 2e-3 * ref[ch]);
        }
    }
    /* fis converges to the same value as its lod -> 0 with many samples (the filtering bias
     * shrinks as Omega_s does): at 4096 samples within 3% */
    lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
    c.lobes = LT_IS_LOBE_SS;
    float of[3];
    lt_fis_shade(&c, n, v, &pm, 0u, 0u, 4096, of);
    print_message("fis 4096: %.5f\n", of[0]);
    assert_true(fabs(of[0] - ref[0]) < 0.03 * ref[0]);
    env_free(&e);
}

/* ---- determinism ---- */

static void test_determinism(void **st)
{
    (void)st;
    env3 e;
    env_sky(&e);
    lt_material m = mat(0.6f, 0.35f, 0.1f, 0.3f);
    static lt_is_mat pm;
    assert_int_equal(lt_is_mat_prepare(&m, LT_MODEL_REDUCED, &pm), 0);
    lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
    float n[3] = {0.1f, 0.9f, 0.3f}, v[3] = {0.2f, 0.5f, 0.8f};
    norm3(n), norm3(v);
    float a[3], b[3], d[3];
    lt_is_shade(&c, n, v, &pm, 1000u, 7u, 16, a);
    lt_is_shade(&c, n, v, &pm, 1000u, 7u, 16, b);
    assert_memory_equal(a, b, sizeof a);
    lt_is_shade(&c, n, v, &pm, 1001u, 7u, 16, d);
    assert_true(memcmp(a, d, sizeof a) != 0); /* another pixel: other samples */
    lt_is_shade(&c, n, v, &pm, 1000u, 8u, 16, d);
    assert_true(memcmp(a, d, sizeof a) != 0); /* another seed */
    /* a copy of the material shades identically (plain data, no hidden state) */
    static lt_is_mat cp;
    memcpy(&cp, &pm, sizeof cp);
    lt_is_shade(&c, n, v, &cp, 1000u, 7u, 16, d);
    assert_memory_equal(a, d, sizeof a);
    /* fis: fixed set, pixel-independent without rotation; per-pixel with */
    lt_fis_shade(&c, n, v, &pm, 1u, 0u, 16, a);
    lt_fis_shade(&c, n, v, &pm, 2u, 5u, 16, b);
    assert_memory_equal(a, b, sizeof a);
    c.fis_rotate = 1;
    lt_fis_shade(&c, n, v, &pm, 1u, 0u, 16, a);
    lt_fis_shade(&c, n, v, &pm, 2u, 0u, 16, b);
    lt_fis_shade(&c, n, v, &pm, 1u, 0u, 16, d);
    assert_true(memcmp(a, b, sizeof a) != 0);
    assert_memory_equal(a, d, sizeof a);
    env_free(&e);
}

/* ---- DESIGN.md section 7 ---- */

static int finite3(const float o[3]) { return isfinite(o[0]) && isfinite(o[1]) && isfinite(o[2]); }

static void test_extremes_finite(void **st)
{
    (void)st;
    static const float ss[] = {0.0f, 1e-6f, 1.0f}, mus[] = {0.0f, 1e-7f, 1.0f}, rs[] = {0.0f, (float)LT_R_MAX, 1.0f};
    static const float gs[] = {0.0f, 1.0f}, rhos[] = {0.0f, 1.0f};
    lt_material ms[18];
    static lt_is_mat pm[18];
    int nm = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 2; k++) ms[nm++] = mat(1.0f, ss[i], rs[j], gs[k]);
    assert_int_equal(lt_is_mats_prepare(ms, nm, LT_MODEL_REDUCED, pm), 0);
    for (int k = 0; k < nm; k++) {
        const lt_is_mat *p = &pm[k];
        for (int j = 0; j < LT_IS_MU_N; j++) {
            assert_true(isfinite(p->E[j]) && p->E[j] >= 0.0f && p->E[j] <= 1.0f + 1e-6f);
            for (int c = 0; c < 3; c++)
                assert_true(isfinite(p->Esd[0][c][j]) && isfinite(p->Esd[1][c][j]) && isfinite(p->Ess[c][j]));
        }
    }
    static const float envv[] = {1.0f, 65504.0f, 1e30f};
    double worst = 0.0;
    int flagged = 0;
    for (int ev = 0; ev < 4; ev++) {
        env3 e;
        if (ev < 3) env_make(&e, 16, 8, envv[ev]);
        else {
            env_make(&e, 16, 8, 1.0f); /* one 1e30 texel and one FLT_MAX texel (a sanitized +Inf) */
            for (int c = 0; c < 3; c++) e.im.rgb[(3 * 16 + 5) * 3 + c] = 1e30f, e.im.rgb[(6 * 16 + 9) * 3 + c] = FLT_MAX;
        }
        env_finish(&e);
        for (int model = 0; model < 2; model++)
            for (int k = 0; k < nm; k++)
                for (int q = 0; q < 3; q++)
                    for (int rh = 0; rh < 2; rh++) {
                        lt_is_mat *p = &pm[k];
                        lt_is_mat_set_model(p, model ? LT_MODEL_ORIGINAL : LT_MODEL_REDUCED);
                        float rho[3] = {rhos[rh], rhos[rh], rhos[rh]}, v[3], o[3];
                        lt_is_mat_set_rho(p, rho);
                        view_of(mus[q], v);
                        for (int path = 0; path < 2; path++) {
                            lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
                            int fl = path ? lt_fis_shade(&c, NY, v, p, 3u, 1u, 8, o)
                                          : lt_is_shade(&c, NY, v, p, (uint32_t)k, 1u, 8, o);
                            assert_true(finite3(o));
                            assert_true(o[0] >= 0.0f && o[1] >= 0.0f && o[2] >= 0.0f);
                            if (fl) flagged++;
                            if (ev < 3)
                                for (int ch = 0; ch < 3; ch++) worst = fmax(worst, o[ch] / envv[ev]);
                        }
                    }
        env_free(&e);
    }
    print_message("extremes: max furnace ratio %.4f (8 spp), %d shades flagged clamped\n", worst, flagged);
    assert_true(worst < 1.2); /* 8 samples: finite and bounded, not converged */
    /* bad input: zero normal, NaN view; a view below the shading horizon is grazing */
    env3 e;
    env_make(&e, 16, 8, 1.0f);
    env_finish(&e);
    lt_is_ctx c = ctx_of(&e, LT_IS_MIS_POWER);
    float z[3] = {0, 0, 0}, nanv[3] = {NAN, 1, 0}, below[3] = {0.6f, -0.8f, 0.0f}, o[3];
    assert_int_equal(lt_is_shade(&c, z, NY, &pm[0], 0u, 0u, 4, o), LT_IS_BAD_INPUT);
    assert_true(o[0] == 0.0f && o[1] == 0.0f && o[2] == 0.0f);
    assert_int_equal(lt_fis_shade(&c, NY, nanv, &pm[0], 0u, 0u, 4, o), LT_IS_BAD_INPUT);
    assert_int_equal(lt_is_shade(&c, NY, below, &pm[12], 0u, 0u, 4, o), 0);
    assert_true(finite3(o));
    /* FLT_MAX radiance in a mirror: the sum is clamped and flagged */
    env_free(&e);
    env_make(&e, 16, 8, FLT_MAX);
    env_finish(&e);
    c = ctx_of(&e, LT_IS_MIS_POWER);
    lt_material hot = mat(1.0f, 0.3f, 0.5f, 0.0f);
    static lt_is_mat ph;
    assert_int_equal(lt_is_mat_prepare(&hot, LT_MODEL_REDUCED, &ph), 0);
    float v[3];
    view_of(0.5f, v);
    int fl = lt_is_shade(&c, NY, v, &ph, 0u, 0u, 16, o);
    assert_true(finite3(o));
    print_message("FLT_MAX environment: flags %d, L %.3g\n", fl, (double)o[0]);
    env_free(&e);
}

static void test_fis_lod(void **st)
{
    (void)st;
    /* lod = max(0, 1/2 log2(Omega_s / Omega_p) + 1), Omega_s = 1/(N pdf) */
    double op = 1e-3;
    assert_true(fabs(lt_fis_lod(1.0 / (16 * op * 4.0), 16, op) - 2.0f) < 1e-5); /* ratio 4: 1 + 1 */
    assert_true(lt_fis_lod(1e30, 16, op) == 0.0f);                               /* a sharp lobe: level 0 */
    assert_true(lt_fis_lod(0.0, 16, op) >= 1e8f);                                /* no density: coarsest */
    /* the texel solid angle the formula uses is the pyramid's: the sum over a row equals the row */
    env3 e;
    env_make(&e, 64, 32, 1.0f);
    env_finish(&e);
    float d[3] = {0.0f, 0.0f, -1.0f};
    double sr = lt_env_pyramid_texel_sr(&e.pyr, d);
    assert_true(fabs(sr - lt_env_texel_solid_angle(64, 32, 16)) < 1e-9);
    env_free(&e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sobol_stratified),
        cmocka_unit_test(test_cosine_pdf),
        cmocka_unit_test(test_vndf_chi2),
        cmocka_unit_test(test_furnace_is_fis),
        cmocka_unit_test(test_furnace_conductors_original),
        cmocka_unit_test(test_lobe_albedos),
        cmocka_unit_test(test_quadrature_and_mis),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_extremes_finite),
        cmocka_unit_test(test_fis_lod),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
