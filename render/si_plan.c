/* render/si_plan.c: render/si_plan.h. */
#include "render/si_plan.h"

#include <math.h>
#include <string.h>

#include "shading/fresnel.h"
#include "tables/lmap_spec.h"
#include "tables/lut_bake.h"

static double clamp01(double x) { return x > 0 ? (x < 1 ? x : 1) : 0; }

/* The lobe of the kernel sum (render/si.h) each general table serves. */
static int lobe_of(int q)
{
    switch (q) {
    case LT_TQ_ESS: return LT_SI_LOBE_SS;
    case LT_TQ_D0:
    case LT_TQ_ESPEC0AVG: return LT_SI_LOBE_D;
    default: return LT_SI_LOBE_MS; /* E, E_avg, F_avg: F_ms (1 - E) */
    }
}

/* The parameter's value in channel c of material m, clamped as the bake clamps it. */
static double param_value(const lt_material *m, int param, int c)
{
    switch (param) {
    case LT_P_S: return clamp01(m->s);
    case LT_P_R: return lt_fresnel_clamp_r(m->r[c]);
    case LT_P_G: return clamp01(m->g[c]);
    default: return -1; /* mu: always an axis */
    }
}

/* 1: every material with the lobe has one and the same value of param in every channel. */
static int param_constant(const lt_material *mats, const int *lobes, int nmat, int lobe, int param)
{
    if (param == LT_P_MU) return 0;
    int seen = 0;
    double v0 = 0;
    for (int m = 0; m < nmat; m++) {
        if (!(lobes[m] & lobe)) continue;
        for (int c = 0; c < 3; c++) {
            double v = param_value(&mats[m], param, c);
            if (!seen) v0 = v, seen = 1;
            else if (v != v0) return 0;
        }
    }
    return 1;
}

static size_t texel_bytes(lt_render_path path)
{
    if (path == LT_PATH_SI_FIXED) return 8; /* RGBM16 */
    switch (lt_si_default_lfmt(lt_render_path_dfmt(path))) {
    case LT_LFMT_F32: return 12;
    case LT_LFMT_F16: return 8; /* padded to two words */
    default: return 4;
    }
}

/* Bytes of material m's slices in the path's D layout (render/si.h, render/si_fixed.h). */
static size_t slice_bytes(lt_render_path path, int nq, int N)
{
    if (path == LT_PATH_SI_FIXED) return (size_t)nq * (size_t)N * 2;
    switch (lt_render_path_dfmt(path)) {
    case LT_TAB_F32: return (size_t)nq * (size_t)N * 4;
    case LT_TAB_U8: return (size_t)((nq + 1) / 2) * (size_t)(N - 1) * 4;
    default: return (size_t)nq * (size_t)(N - 1) * 4;
    }
}

int lt_si_plan_make(lt_si_plan *p, lt_render_path path, const lt_material *mats, const int *lobes, int nmat, int mu_res,
                    int lspec_size)
{
    memset(p, 0, sizeof *p);
    if (!lt_render_path_is_si(path) || nmat < 1) return -1;
    const int N = mu_res > 0 ? mu_res : LT_SI_MU_RES, L = lspec_size > 0 ? lspec_size : LT_LSPEC_DEFAULT_SIZE;
    p->path = path;
    p->nmat = nmat;
    p->mu_res = N;
    p->elem = path == LT_PATH_SI_FIXED ? 2 : lt_tab_format_size(lt_render_path_dfmt(path));
    for (int m = 0; m < nmat; m++) {
        int nq = 0;
        p->lobes |= lobes[m];
        p->n_ss += !!(lobes[m] & LT_SI_LOBE_SS);
        p->n_ms += !!(lobes[m] & LT_SI_LOBE_MS);
        p->n_d += !!(lobes[m] & LT_SI_LOBE_D);
        p->n_mirror += clamp01(mats[m].s) == 0;
        int cond = 0;
        for (int c = 0; c < 3; c++) cond |= clamp01(mats[m].g[c]) > 0;
        p->n_conductor += cond;
        for (int b = 0; b < 3; b++) nq += (lobes[m] >> b & 1) * 3;
        p->slices += nq;
        p->d1_bytes += slice_bytes(path, nq, N);
        p->d2_bytes += (size_t)nq * (size_t)N * (size_t)lt_tab_default_res(LT_TQ_ESS, LT_P_S) * p->elem;
    }
    /* the general tables: full, and with the scene's constant axes and absent lobes dropped */
    for (int q = 0; q < LT_TQ_COUNT; q++) {
        lt_si_plan_tab *t = &p->tab[q];
        lt_tab_spec sp;
        lt_tab_spec_full(&sp, q, LT_TAB_F32, NULL);
        t->quantity = q;
        t->lobe = lobe_of(q);
        t->needed = (p->lobes & t->lobe) != 0;
        t->nfull = sp.ndims;
        t->bytes_full = p->elem;
        t->bytes_scene = t->needed ? p->elem : 0;
        for (int d = 0; d < sp.ndims; d++) {
            t->param[d] = sp.axis[d].param;
            t->res_full[d] = sp.axis[d].res;
            t->bytes_full *= (size_t)sp.axis[d].res;
            if (t->needed && !param_constant(mats, lobes, nmat, t->lobe, sp.axis[d].param)) {
                t->param_scene[t->nscene] = sp.axis[d].param;
                t->res_scene[t->nscene++] = sp.axis[d].res;
                t->bytes_scene *= (size_t)sp.axis[d].res;
            }
        }
        p->full_d += t->bytes_full;
        p->scene_d += t->bytes_scene;
    }
    /* L_spec: the levels lt_si_build makes, and which of them materials read (as it picks them) */
    p->texel = texel_bytes(path);
    const int M = (p->lobes & LT_SI_LOBE_SS) ? lt_si_choose_levels(mats, nmat) : 1;
    p->levels = M;
    lt_lspec_sizes(L, M, p->size);
    for (int k = 0; k < M; k++) p->s[k] = M > 1 ? (float)k / (float)(M - 1) : 0.0f;
    p->used[0] = 1; /* the background */
    for (int m = 0; m < nmat; m++) {
        if (!(lobes[m] & LT_SI_LOBE_SS)) continue;
        float s = mats[m].s > 0 ? (mats[m].s < 1 ? mats[m].s : 1) : 0, x = s * (float)(M - 1);
        int k0 = (int)x;
        if (k0 > M - 1) k0 = M - 1;
        float ft = x - (float)k0;
        if (fabsf(x - floorf(x + 0.5f)) < 1e-4f) k0 = (int)floorf(x + 0.5f), ft = 0;
        p->used[k0]++;
        if (ft > 0 && k0 + 1 < M) p->used[k0 + 1]++;
    }
    for (int k = 0; k < M; k++) {
        size_t b = (size_t)(p->size[k] + 2) * (size_t)(p->size[k] + 2) * p->texel;
        p->lspec_full += b;
        if (p->used[k]) p->lspec_plan += b;
    }
    p->sh_full = (size_t)nmat * 2 * 27 * 4;
    p->sh_plan = (size_t)(p->n_ms + p->n_d) * 27 * 4;
    p->total_full = p->full_d + p->lspec_full + p->sh_full;
    p->total_si = p->d1_bytes + p->lspec_full + p->sh_plan;
    p->total_plan = p->d1_bytes + p->lspec_plan + p->sh_plan;
    return 0;
}

void lt_si_plan_diffuse_maps(lt_si_plan *p, int maps, int n, size_t texel)
{
    const size_t one = (size_t)(n + 2) * (size_t)(n + 2) * texel;
    p->dmaps = maps, p->dmap_n = n;
    p->dmap_full = (size_t)p->nmat * 2 * one;
    p->dmap_plan = (size_t)maps * one;
    p->total_full += p->dmap_full - p->sh_full;
    p->total_si += p->dmap_plan - p->sh_plan;
    p->total_plan += p->dmap_plan - p->sh_plan;
    p->sh_full = p->sh_plan = 0;
}

void lt_si_plan_equirect(lt_si_plan *p, int w, int h)
{
    if (p->path == LT_PATH_SI_FIXED) return;
    p->equi = (size_t)h * (size_t)(w + 2) * p->texel;
    p->total_full += p->equi;
    p->total_si += p->equi;
    p->total_plan += p->equi;
}
