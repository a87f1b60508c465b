/* render/si_build.c: building a scene's Split Integral tables (render/si.h). */
#include "render/si.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "platform/clock.h"
#include "platform/mem.h"
#include "shading/model.h"
#include "tables/env_half.h"
#include "tables/env_mip.h"
#include "tables/lmap_spec.h"
#include "tables/lut_bake.h"
#include "tables/sh_env.h"

#define KMS_S_FLOOR 0.05 /* as tables/lmap_diffuse.h: K_ms below s = 0.05 is the s = 0.05 kernel */

lt_lfmt lt_si_default_lfmt(lt_tab_format dfmt)
{
    switch (dfmt) {
    case LT_TAB_F32: return LT_LFMT_F32;
    case LT_TAB_U8: return LT_LFMT_RGB9E5;
    default: return LT_LFMT_F16;
    }
}

int lt_si_choose_levels(const lt_material *mats, int n)
{
    for (int m = 2; m <= LT_LMAP_MAX_LEVELS; m++) {
        int ok = 1;
        for (int i = 0; i < n && ok; i++) {
            double s = mats[i].s > 0 ? (mats[i].s < 1 ? mats[i].s : 1) : 0;
            double x = s * (m - 1);
            if (fabs(x - floor(x + 0.5)) > 1e-4) ok = 0;
        }
        if (ok) return m;
    }
    return 8;
}

/* ---- L map layout ---- */

void lt_si_lmap_free(lt_si_lmap *m)
{
    if (m->data) lt_free_aligned(m->data);
    if (m->equi) lt_free_aligned(m->equi);
    memset(m, 0, sizeof *m);
}

int lt_si_lmap_from(lt_si_lmap *out, const lt_lmap *src, lt_lfmt fmt)
{
    memset(out, 0, sizeof *out);
    size_t tb = fmt == LT_LFMT_F32 ? 12 : fmt == LT_LFMT_F16 ? 8 : 4;
    if (fmt != LT_LFMT_F32 && fmt != LT_LFMT_F16 && fmt != LT_LFMT_RGB9E5) return -1;
    if (src->texels > (size_t)INT32_MAX / 4) return -1;
    /* + 64 bytes: a SIMD gather may read a word past the last texel of a padded pair */
    out->data = lt_malloc_aligned(src->texels * tb + 64, 64);
    if (!out->data) return -1;
    memset(out->data, 0, src->texels * tb + 64);
    out->fmt = fmt;
    out->levels = src->levels;
    out->bytes = src->texels * tb;
    for (int k = 0; k < src->levels; k++) {
        out->off[k] = (int32_t)src->offset[k];
        out->n[k] = src->size[k];
        out->s[k] = src->s[k];
    }
    for (size_t t = 0; t < src->texels; t++) {
        float rgb[3];
        lt_lfmt_decode(src->fmt, (const unsigned char *)src->data + t * lt_lfmt_bytes(src->fmt), rgb);
        lt_si_lmap_put(out->data, fmt, t, rgb);
    }
    return 0;
}

int lt_si_lmap_add_equi(lt_si_lmap *m, const lt_image *env)
{
    const lt_lfmt fmt = m->fmt;
    size_t tb = fmt == LT_LFMT_F32 ? 12 : fmt == LT_LFMT_F16 ? 8 : 4;
    if (env->w < 1 || env->h < 1 || env->w > (1 << 16) || env->h > (1 << 16)) return -1;
    const int W = env->w, H = env->h, S = W + 2;
    size_t texels = (size_t)S * H;
    if (texels > (size_t)INT32_MAX / 4) return -1;
    void *d = lt_malloc_aligned(texels * tb + 64, 64); /* + 64: a gather pair past the last texel */
    if (!d) return -1;
    memset(d, 0, texels * tb + 64);
    for (int y = 0; y < H; y++)
        for (int c = 0; c < S; c++) {
            int x = c == 0 ? W - 1 : c == S - 1 ? 0 : c - 1;
            lt_si_lmap_put(d, fmt, (size_t)y * S + c, env->rgb + 3 * ((size_t)y * W + x));
        }
    if (m->equi) lt_free_aligned(m->equi);
    m->equi = d;
    m->equi_w = W;
    m->equi_h = H;
    m->equi_bytes = texels * tb;
    return 0;
}

void lt_si_lmap_put(void *data, lt_lfmt fmt, size_t t, const float in[3])
{
    float rgb[3];
    for (int c = 0; c < 3; c++) rgb[c] = in[c] >= 0 ? in[c] : 0; /* also NaN */
    if (fmt == LT_LFMT_F32) {
        float *f = (float *)data + 3 * t;
        for (int c = 0; c < 3; c++) f[c] = rgb[c] < 3.0e38f ? rgb[c] : 3.0e38f;
    } else if (fmt == LT_LFMT_F16) {
        uint32_t *w = (uint32_t *)data + 2 * t;
        w[0] = (uint32_t)lt_half_from_float(rgb[0]) | ((uint32_t)lt_half_from_float(rgb[1]) << 16);
        w[1] = (uint32_t)lt_half_from_float(rgb[2]);
    } else {
        ((uint32_t *)data)[t] = lt_rgb9e5_encode(rgb);
    }
}

/* ---- per-material baking ---- */

typedef struct {
    const lt_material *mats;
    int nmat;
    const double *svals; /* distinct roughness values */
    double *vals;        /* nmat * LT_SI_Q * mu_res */
    double *A;           /* nmat * 2 lobes * 3 channels * 3 bands */
    int mu_res;
    int failed;
    lt_model_kind model; /* the diffuse variant */
} bake_ctx;

static double clamp01(double x) { return x > 0 ? (x < 1 ? x : 1) : 0; }
static double mat_s(const lt_material *m) { return clamp01(m->s); }

/* Per material, per channel: what the bake needs besides the node sets. */
typedef struct {
    lt_nk nk[3], nk0[3]; /* nk0: the L_d kernel's (at g = 0, or at g for the original model) */
    double favg[3], favg0[3], wd[3], rho[3];
    double ess0_gl[LT_GL_N][3];
} mat_prep;

/* One task per distinct roughness: the node sets of E(mu, s) (the expensive part) are shared by
 * every material with that s; per material only Fresnel sums remain. E_avg comes from the same
 * 32-point Gauss-Legendre nodes the zonal kernels use (2 sum w E mu), not another quadrature. */
static void bake_roughness(void *vctx, int si, int worker)
{
    (void)worker;
    bake_ctx *bc = vctx;
    const double s = bc->svals[si];
    const int N = bc->mu_res;
    int nm = 0;
    for (int m = 0; m < bc->nmat; m++) nm += mat_s(&bc->mats[m]) == s;
    size_t cap = 4096;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w);
    int *ids = lt_malloc((size_t)nm * sizeof *ids);
    mat_prep *mp = lt_malloc((size_t)nm * sizeof *mp);
    if (!c || !w || !ids || !mp) goto oom;
    nm = 0;
    for (int m = 0; m < bc->nmat; m++) {
        if (mat_s(&bc->mats[m]) != s) continue;
        ids[nm] = m;
        mat_prep *p = &mp[nm++];
        const lt_material *mt = &bc->mats[m];
        for (int k = 0; k < 3; k++) {
            double r = lt_fresnel_clamp_r(mt->r[k]), g = clamp01(mt->g[k]);
            p->rho[k] = clamp01(mt->rho[k]);
            p->nk[k] = lt_fresnel_nk(r, g);
            double gk = lt_model_kind_in_g(bc->model) ? g : 0.0;
            p->nk0[k] = lt_fresnel_nk(r, gk);
            int same = k > 0 && mt->r[k] == mt->r[k - 1] && mt->g[k] == mt->g[k - 1];
            p->favg[k] = same ? p->favg[k - 1] : lt_model_Favg(r, g);
            p->favg0[k] = same ? p->favg0[k - 1] : lt_model_Favg(r, gk);
            p->wd[k] = lt_model_kind_weight(bc->model, r, g);
        }
    }
    double gx[LT_GL_N], gw[LT_GL_N], Egl[LT_GL_N], Emsgl[LT_GL_N];
    lt_gl_rule(gx, gw);
    const double sms = s < KMS_S_FLOOR ? KMS_S_FLOOR : s;
    double eavg = 0;
    for (int j = 0; j < LT_GL_N; j++) {
        size_t n = lt_tab_nodes(gx[j], s, &c, &w, &cap);
        if (n == 0) goto oom;
        double e = 0;
        for (size_t q = 0; q < n; q++) e += w[q];
        Egl[j] = e;
        eavg += 2.0 * gw[j] * gx[j] * e;
        for (int i = 0; i < nm; i++)
            for (int k = 0; k < 3; k++) {
                double a = 0;
                for (size_t q = 0; q < n; q++) a += w[q] * lt_fresnel_conductor(mp[i].nk0[k], c[q]);
                mp[i].ess0_gl[j][k] = a;
            }
        Emsgl[j] = e;
        if (sms != s) {
            n = lt_tab_nodes(gx[j], sms, &c, &w, &cap);
            if (n == 0) goto oom;
            e = 0;
            for (size_t q = 0; q < n; q++) e += w[q];
            Emsgl[j] = e;
        }
    }
    if (!(s > 0)) eavg = 1.0;
    for (int i = 0; bc->A && i < nm; i++) {
        mat_prep *p = &mp[i];
        double fms0[3];
        for (int k = 0; k < 3; k++) fms0[k] = lt_model_Fms_ex(p->favg0[k], eavg);
        /* zonal coefficients of K_ms and K_d, normalised: A_l = int K P_l / int K */
        double sum[2][3][3];
        memset(sum, 0, sizeof sum);
        for (int j = 0; j < LT_GL_N; j++) {
            double mu = gx[j], P[3] = {1.0, mu, 0.5 * (3 * mu * mu - 1)};
            double kms = (1.0 - Emsgl[j]) * mu;
            if (kms < 0) kms = 0;
            for (int k = 0; k < 3; k++) {
                double kd = (1.0 - p->ess0_gl[j][k] - fms0[k] * (s > 0 ? 1.0 - Egl[j] : 0.0)) * mu;
                if (kd < 0) kd = 0;
                for (int l = 0; l < 3; l++) {
                    sum[0][k][l] += gw[j] * kms * P[l];
                    sum[1][k][l] += gw[j] * kd * P[l];
                }
            }
        }
        double *A = bc->A + (size_t)ids[i] * 18;
        static const double cosA[3] = {1.0, 2.0 / 3.0, 0.25};
        for (int lobe = 0; lobe < 2; lobe++)
            for (int k = 0; k < 3; k++) {
                double n0 = sum[lobe][k][0];
                for (int l = 0; l < 3; l++) A[(lobe * 3 + k) * 3 + l] = n0 > 1e-12 ? sum[lobe][k][l] / n0 : cosA[l];
            }
    }
    const int out_g = lt_model_kind_out_g(bc->model);
    for (int t = 0; t < N; t++) {
        double mu = (double)t / (N - 1);
        size_t n = lt_tab_nodes(mu, s, &c, &w, &cap);
        if (n == 0) goto oom;
        double E = 0;
        for (size_t q = 0; q < n; q++) E += w[q];
        double oneE = s > 0 ? clamp01(1.0 - E) : 0.0;
        for (int i = 0; i < nm; i++) {
            mat_prep *p = &mp[i];
            double *v = bc->vals + (size_t)ids[i] * LT_SI_Q * N;
            for (int k = 0; k < 3; k++) {
                double ess = 0, ess0 = 0;
                for (size_t q = 0; q < n; q++) {
                    ess += w[q] * lt_fresnel_conductor(p->nk[k], c[q]);
                    ess0 += w[q] * lt_fresnel_conductor(p->nk0[k], c[q]);
                }
                double fms = lt_model_Fms_ex(p->favg[k], eavg), fms0 = lt_model_Fms_ex(p->favg0[k], eavg);
                /* D0 at g = 0, or D' = 1 - E_spec at g for the variants whose albedo is exact */
                double d0 = out_g ? clamp01(1.0 - ess - fms * oneE) : clamp01(1.0 - ess0 - fms0 * oneE);
                v[(0 * 3 + k) * N + t] = clamp01(ess);
                v[(1 * 3 + k) * N + t] = clamp01(fms * oneE);
                v[(2 * 3 + k) * N + t] = p->rho[k] * p->wd[k] * d0;
            }
        }
    }
    lt_free(c);
    lt_free(w);
    lt_free(ids);
    lt_free(mp);
    return;
oom:
    bc->failed = 1;
    lt_free(c);
    lt_free(w);
    lt_free(ids);
    lt_free(mp);
}

/* Bakes every material's slices at N mu nodes into vals ([m][q][N]) and, when A is not NULL,
 * the zonal coefficients of K_ms and K_d: one pool task per distinct roughness. */
static int bake_slices(const lt_material *mats, int nmat, int N, double *vals, double *A, lt_model_kind model, lt_pool *pool)
{
    double *svals = lt_malloc((size_t)nmat * sizeof *svals);
    if (!svals) return -1;
    int ns = 0;
    for (int m = 0; m < nmat; m++) {
        double sm = mat_s(&mats[m]);
        int seen = 0;
        for (int k = 0; k < ns && !seen; k++) seen = svals[k] == sm;
        if (!seen) svals[ns++] = sm;
    }
    bake_ctx bc = {mats, nmat, svals, vals, A, N, 0, model};
    if (pool)
        lt_pool_for(pool, ns, bake_roughness, &bc);
    else
        for (int k = 0; k < ns; k++) bake_roughness(&bc, k, 0);
    lt_free(svals);
    return bc.failed ? -1 : 0;
}

static uint32_t quant(lt_tab_format f, double x, double off, double scale)
{
    double q = scale > 0 ? (x - off) / scale : 0.0;
    q = clamp01(q);
    switch (f) {
    case LT_TAB_F16: return lt_half_from_float((float)x);
    case LT_TAB_U16: return (uint32_t)floor(q * 65535.0 + 0.5);
    case LT_TAB_U8: return (uint32_t)floor(q * 255.0 + 0.5);
    default: return 0;
    }
}

/* Quantizes the baked slices vals ([m][q][N] doubles) into t->d for the lobes t->mat[] holds.
 * Word layout: f32 [m][q][N] floats; f16/u16 [m][q][N-1] words (code_i | code_i+1 << 16);
 * u8 [m][q/2][N-1] words (q even: bytes 0, 1; q odd: bytes 2, 3). Absent lobes take no space. */
static int quantize_slices(lt_si_tables *t, const double *vals, lt_tab_format dfmt)
{
    const int N = t->mu_res;
    size_t words = 0;
    for (int m = 0; m < t->nmat; m++) {
        int nq = 0;
        for (int q = 0; q < LT_SI_Q; q++) nq += (t->mat[m].lobes >> (q / 3)) & 1;
        t->mat[m].dbase = (int32_t)words;
        if (dfmt == LT_TAB_F32) words += (size_t)nq * N;
        else if (dfmt == LT_TAB_U8) words += (size_t)((nq + 1) / 2) * (N - 1);
        else words += (size_t)nq * (N - 1);
    }
    t->d_bytes = words * 4;
    t->d = lt_malloc_aligned(words * 4 + 64, 64);
    if (!t->d) return -1;
    memset(t->d, 0, words * 4 + 64);
    for (int m = 0; m < t->nmat; m++) {
        lt_si_mat *mm = &t->mat[m];
        int slot = 0;
        for (int q = 0; q < LT_SI_Q; q++) {
            if (!((mm->lobes >> (q / 3)) & 1)) {
                mm->doff[q] = 0;
                mm->dscale[q] = 0;
                continue;
            }
            const double *v = vals + ((size_t)m * LT_SI_Q + q) * N;
            double lo = v[0], hi = v[0];
            for (int i = 1; i < N; i++) {
                lo = v[i] < lo ? v[i] : lo;
                hi = v[i] > hi ? v[i] : hi;
            }
            int unorm = dfmt == LT_TAB_U16 || dfmt == LT_TAB_U8;
            double off = unorm ? lo : 0.0, scale = unorm ? hi - lo : 1.0;
            mm->doff[q] = (float)off;
            mm->dscale[q] = (float)(unorm ? scale / (dfmt == LT_TAB_U16 ? 65535.0 : 255.0) : 1.0);
            if (dfmt == LT_TAB_F32) {
                float *f = (float *)t->d + mm->dbase + (size_t)slot * N;
                for (int i = 0; i < N; i++) f[i] = (float)v[i];
            } else if (dfmt == LT_TAB_U8) {
                uint32_t *wd = (uint32_t *)t->d + mm->dbase + (size_t)(slot / 2) * (N - 1);
                int sh = (slot & 1) * 16;
                for (int i = 0; i < N - 1; i++)
                    wd[i] |= (quant(dfmt, v[i], off, scale) | quant(dfmt, v[i + 1], off, scale) << 8) << sh;
            } else {
                uint32_t *wd = (uint32_t *)t->d + mm->dbase + (size_t)slot * (N - 1);
                for (int i = 0; i < N - 1; i++)
                    wd[i] = quant(dfmt, v[i], off, scale) | quant(dfmt, v[i + 1], off, scale) << 16;
            }
            slot++;
        }
        /* The kernel addresses slices by present-slot order: record it by compacting the decode
         * constants into slot order (absent quantities get scale 0 and are skipped). */
    }
    return 0;
}

void lt_si_free(lt_si_tables *t)
{
    lt_free(t->mat);
    if (t->d) lt_free_aligned(t->d);
    lt_si_lmap_free(&t->lspec);
    lt_si_lmap_free(&t->ldiff);
    memset(t, 0, sizeof *t);
}

size_t lt_si_bytes(const lt_si_tables *t)
{
    return t->d_bytes + t->lspec.bytes + t->lspec.equi_bytes + t->sh_bytes + t->ldiff.bytes;
}

static int fail(char *err, size_t errn, const char *msg)
{
    if (err && errn) snprintf(err, errn, "split integral tables: %s", msg);
    return -1;
}

/* Material m's tables over mu (the centroid's weights, the lobe's width), which depend on s
 * alone (s clamped to [0, 1]): copied from an earlier material of the same s (a chart row shares
 * one), else computed. */
static void mu_tables(lt_si_tables *t, const lt_material *mats, int m, float s, const double *km)
{
    lt_si_mat *mm = &t->mat[m];
    for (int j = 0; j < m; j++) {
        const lt_si_mat *mj = &t->mat[j];
        if (mats[j].s != mats[m].s || mj->cen != mm->cen || mj->lw != mm->lw) continue;
        memcpy(mm->cenw, mj->cenw, sizeof mm->cenw);
        memcpy(mm->lw_s, mj->lw_s, sizeof mm->lw_s);
        memcpy(mm->lw_d, mj->lw_d, sizeof mm->lw_d);
        return;
    }
    if (mm->cen) lt_si_centroid_weights(s, LT_SI_CEN_N, mm->cenw);
    if (mm->lw) lt_si_lw_tables(km, s, LT_SI_CEN_N, mm->lw_s, mm->lw_d);
}

int lt_si_build(lt_si_tables *t, const lt_image *env, const lt_material *mats, int nmat, const lt_si_opts *o,
                char *err, size_t errn)
{
    uint64_t t0 = lt_clock_ns();
    memset(t, 0, sizeof *t);
    if (nmat < 1 || nmat > (1 << 20)) return fail(err, errn, "no materials (or too many)");
    if ((unsigned)o->dfmt >= LT_TAB_FORMATS) return fail(err, errn, "unknown table format");
    lt_lfmt lfmt = (int)o->lfmt < 0 ? lt_si_default_lfmt(o->dfmt) : o->lfmt;
    int N = LT_SI_MU_RES;
    t->dfmt = o->dfmt;
    t->model = (unsigned)o->model < LT_MODEL_COUNT ? o->model : LT_MODEL_DEFAULT;
    t->mu_res = N;
    t->nmat = nmat;
    t->mat = lt_calloc((size_t)nmat, sizeof *t->mat);
    double *vals = lt_malloc((size_t)nmat * LT_SI_Q * N * sizeof(double));
    double *A = lt_malloc((size_t)nmat * 18 * sizeof(double));
    if (!t->mat || !vals || !A) {
        lt_free(vals);
        lt_free(A);
        lt_si_free(t);
        return fail(err, errn, "out of memory");
    }
    if (bake_slices(mats, nmat, N, vals, A, o->model, o->pool) != 0) {
        lt_free(vals);
        lt_free(A);
        lt_si_free(t);
        return fail(err, errn, "out of memory baking the material slices");
    }

    /* Which lobes exist, per material and in the scene. */
    for (int m = 0; m < nmat; m++) {
        int lobes = 0;
        for (int q = 0; q < LT_SI_Q; q++) {
            const double *v = vals + ((size_t)m * LT_SI_Q + q) * N;
            double mx = 0;
            for (int i = 0; i < N; i++) mx = v[i] > mx ? v[i] : mx;
            if (mx > 0) lobes |= 1 << (q / 3);
        }
        t->mat[m].lobes = lobes;
        t->lobes |= lobes;
    }

    if (quantize_slices(t, vals, o->dfmt) != 0) {
        lt_free(vals);
        lt_free(A);
        lt_si_free(t);
        return fail(err, errn, "out of memory");
    }
    lt_free(vals);

    /* Environment: SH9 and L_spec. */
    lt_sh9 sh;
    lt_sh9_project(env, &sh);
    static const int band[9] = {0, 1, 1, 1, 2, 2, 2, 2, 2};
    int nsh = 0;
    for (int m = 0; m < nmat; m++) {
        lt_si_mat *mm = &t->mat[m];
        const double *Am = A + (size_t)m * 18;
        for (int lobe = 0; lobe < 2; lobe++) {
            if (mm->lobes & (lobe ? LT_SI_LOBE_D : LT_SI_LOBE_MS)) nsh++;
            for (int k = 0; k < 3; k++)
                for (int j = 0; j < 9; j++) mm->sh[lobe][k][j] = (float)(Am[(lobe * 3 + k) * 3 + band[j]] * sh.c[j][k]);
        }
    }
    lt_free(A);
    t->diffuse = o->diffuse == LT_SI_DIFFUSE_SH9 ? LT_SI_DIFFUSE_SH9 : LT_SI_DIFFUSE_MAP;
    if (t->diffuse == LT_SI_DIFFUSE_SH9) t->sh_bytes = (size_t)nsh * 27 * sizeof(float);

    uint64_t tl = lt_clock_ns();
    lt_env_pyramid pyr;
    if (lt_env_pyramid_build(&pyr, env) != 0) {
        lt_si_free(t);
        return fail(err, errn, "out of memory building the environment pyramid");
    }
    int M = (t->lobes & LT_SI_LOBE_SS) ? (o->lspec_levels > 0 ? o->lspec_levels : lt_si_choose_levels(mats, nmat)) : 1;
    lt_lspec_opts lo = {o->lspec_size > 0 ? o->lspec_size : LT_LSPEC_DEFAULT_SIZE, M, o->lspec_samples > 0 ? o->lspec_samples : 128,
                        o->pool, NULL, NULL};
    lt_lmap ls;
    int rc = lt_lspec_build(&ls, &pyr, &lo);
    if (rc == 0 && t->diffuse == LT_SI_DIFFUSE_MAP && (t->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D))) {
        uint64_t td = lt_clock_ns();
        int ds = o->diffuse_size > 0 ? o->diffuse_size : LT_SI_DIFFUSE_SIZE;
        if (lt_si_diffuse_build(t, &pyr, mats, ds, lfmt, o->pool) != 0) {
            lt_lmap_free(&ls);
            lt_env_pyramid_free(&pyr);
            lt_si_free(t);
            return fail(err, errn, "cannot build the L_ms / L_d maps (bad size or out of memory)");
        }
        t->ldiff_ms = lt_clock_ms_since(td);
    }
    lt_env_pyramid_free(&pyr);
    if (rc != 0) {
        lt_si_free(t);
        return fail(err, errn, "cannot build L_spec (bad options or out of memory)");
    }
    rc = lt_si_lmap_from(&t->lspec, &ls, lfmt);
    lt_lmap_free(&ls);
    if (rc == 0) rc = lt_si_lmap_add_equi(&t->lspec, env);
    if (rc != 0) {
        lt_si_free(t);
        return fail(err, errn, "out of memory converting L_spec");
    }
    t->lspec_ms = lt_clock_ms_since(tl) - t->ldiff_ms;
    const int lw = o->reflect == LT_SI_REFLECT_TAPS ? LT_SI_LW_TAPS : o->reflect == LT_SI_REFLECT_WIDTH ? LT_SI_LW_WIDTH : 0;
    double km[LT_SI_LW_KS];
    if (lw) lt_si_lw_kernel_moments(km);
    for (int m = 0; m < nmat; m++) {
        lt_si_mat *mm = &t->mat[m];
        float s = mats[m].s > 0 ? (mats[m].s < 1 ? mats[m].s : 1) : 0;
        float x = s * (float)(M - 1);
        int k0 = (int)x;
        if (k0 > M - 1) k0 = M - 1;
        float ft = x - (float)k0;
        if (fabsf(x - floorf(x + 0.5f)) < 1e-4f) {
            k0 = (int)floorf(x + 0.5f);
            ft = 0;
        }
        int k1 = k0 + 1 < M ? k0 + 1 : k0;
        if (k1 == k0) ft = 0;
        mm->lvl_off[0] = t->lspec.off[k0];
        mm->lvl_n[0] = t->lspec.n[k0];
        mm->lvl_off[1] = t->lspec.off[k1];
        mm->lvl_n[1] = t->lspec.n[k1];
        mm->lvl_t = ft;
        mm->equi = k0 == 0 && t->lspec.equi != NULL;
        mm->dom = o->reflect == LT_SI_REFLECT_DOMINANT ? s * s : 0.0f;
        mm->cen = (o->reflect == LT_SI_REFLECT_CENTROID || lw) && s > 0;
        /* the per-pixel level lerps two levels, so it needs two; a mirror reads R at level 0 */
        mm->lw = mm->cen && M >= 2 ? lw : 0;
        mu_tables(t, mats, m, s, km);
    }
    lt_si_classify(t);
    t->build_ms = lt_clock_ms_since(t0);
    return 0;
}

void lt_si_free_d(lt_si_tables *t)
{
    lt_free(t->mat);
    if (t->d) lt_free_aligned(t->d);
    t->mat = NULL;
    t->d = NULL;
}

int lt_si_rebuild_d(lt_si_tables *out, const lt_si_tables *base, const lt_material *mats, int mu_res, lt_pool *pool,
                    char *err, size_t errn)
{
    if (mu_res < 2 || mu_res > 4096) return fail(err, errn, "mu resolution out of 2..4096");
    *out = *base;
    out->mu_res = mu_res;
    out->d = NULL;
    out->mat = lt_malloc((size_t)base->nmat * sizeof *out->mat);
    double *vals = lt_malloc((size_t)base->nmat * LT_SI_Q * (size_t)mu_res * sizeof *vals);
    if (out->mat) memcpy(out->mat, base->mat, (size_t)base->nmat * sizeof *out->mat);
    if (!out->mat || !vals || bake_slices(mats, base->nmat, mu_res, vals, NULL, base->model, pool) != 0 ||
        quantize_slices(out, vals, base->dfmt) != 0) {
        lt_free(vals);
        lt_si_free_d(out);
        return fail(err, errn, "out of memory rebaking the material slices");
    }
    lt_free(vals);
    lt_si_classify(out); /* grey is a property of the slices, which changed */
    return 0;
}
