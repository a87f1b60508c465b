/* render/si_fixed_build.c: the integer tables of si-fixed from a scene's si-u16 build
 * (render/si_fixed.h). Float is fine here: it runs once per scene, never per pixel. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixedpoint/hdr.h"
#include "platform/mem.h"
#include "render/si_fixed.h"
#include "tables/env_half.h"

#define SH_MAX 134217728.0 /* 2^27 in Q16.16 = 2048 */

static int fail(char *err, size_t errn, const char *msg)
{
    if (err && errn) snprintf(err, errn, "si-fixed tables: %s", msg);
    return -1;
}

void lt_sifx_free(lt_sifx_tables *fx)
{
    lt_free(fx->mat);
    if (fx->d) lt_free_aligned(fx->d);
    if (fx->env) lt_free_aligned(fx->env);
    if (fx->denv) lt_free_aligned(fx->denv);
    memset(fx, 0, sizeof *fx);
}

size_t lt_sifx_bytes(const lt_sifx_tables *fx) { return fx->d_bytes + fx->env_bytes + fx->sh_bytes + fx->denv_bytes; }

/* Texel t of a kernel-layout map (render/si.h), as float RGB. */
static void texel_rgb(const lt_si_lmap *ls, size_t t, float rgb[3])
{
    if (ls->fmt == LT_LFMT_F32) {
        memcpy(rgb, (const float *)ls->data + 3 * t, 3 * sizeof(float));
    } else if (ls->fmt == LT_LFMT_F16) {
        const uint32_t *w = (const uint32_t *)ls->data + 2 * t;
        rgb[0] = lt_half_to_float((uint16_t)(w[0] & 0xffffu));
        rgb[1] = lt_half_to_float((uint16_t)(w[0] >> 16));
        rgb[2] = lt_half_to_float((uint16_t)(w[1] & 0xffffu));
    } else {
        lt_rgb9e5_decode(((const uint32_t *)ls->data)[t], rgb);
    }
}

/* RGBM16 copy of n texels of ls (+ 64 bytes of slack for the SIMD word reads); NULL: out of memory */
static uint16_t *rgbm16_of(const lt_si_lmap *ls, size_t texels)
{
    uint16_t *o = lt_malloc_aligned(texels * 8 + 64, 64);
    if (!o) return NULL;
    memset(o, 0, texels * 8 + 64);
    for (size_t t = 0; t < texels; t++) {
        float rgb[3];
        texel_rgb(ls, t, rgb);
        lt_fx_rgbm16_encode(rgb, o + 4 * t);
    }
    return o;
}

static int32_t q_round(double x, double scale, double lo, double hi)
{
    double v = floor(x * scale + 0.5);
    if (!(v >= lo)) v = lo;
    if (v > hi) v = hi;
    return (int32_t)v;
}

/* The SH9 basis constants folded into the coefficients; the kernel's polynomials are
 * 1, y, z, x, xy, yz, 3z^2 - 1, xz, x^2 - y^2 (render/si_shade.simd.c's b[j] / K_j). */
static const double SH_K[9] = {0.28209479177387814, 0.48860251190291992, 0.48860251190291992,
                               0.48860251190291992, 1.0925484305920792,  1.0925484305920792,
                               0.31539156525252005, 1.0925484305920792,  0.54627421529603959};

int lt_sifx_build(lt_sifx_tables *fx, const lt_si_tables *si, char *err, size_t errn)
{
    memset(fx, 0, sizeof *fx);
    if (!si || si->dfmt != LT_TAB_U16) return fail(err, errn, "needs the si-u16 tables (dfmt u16)");
    const int N = si->mu_res;
    fx->nmat = si->nmat;
    fx->mu_res = N;
    fx->lobes = si->lobes;
    fx->mat = lt_calloc((size_t)si->nmat, sizeof *fx->mat);
    size_t slices = 0;
    for (int m = 0; m < si->nmat; m++)
        for (int q = 0; q < LT_SI_Q; q++) slices += (si->mat[m].lobes >> (q / 3)) & 1;
    size_t dn = slices * (size_t)N;
    fx->d = lt_malloc_aligned(dn * 2 + 64, 64);
    if (!fx->mat || !fx->d) {
        lt_sifx_free(fx);
        return fail(err, errn, "out of memory");
    }
    memset(fx->d, 0, dn * 2 + 64);
    fx->d_bytes = dn * 2;
    size_t at = 0;
    int nsh = 0;
    for (int m = 0; m < si->nmat; m++) {
        const lt_si_mat *sm = &si->mat[m];
        lt_sifx_mat *fm = &fx->mat[m];
        fm->lobes = sm->lobes;
        int slot = 0;
        for (int q = 0; q < LT_SI_Q; q++) {
            if (!((sm->lobes >> (q / 3)) & 1)) continue;
            /* si-u16 words: code_i | code_i+1 << 16, N - 1 per slice, in present-slot order */
            const uint32_t *w = (const uint32_t *)si->d + sm->dbase + (size_t)slot * (N - 1);
            uint16_t *s = fx->d + at;
            for (int i = 0; i < N - 1; i++) s[i] = (uint16_t)(w[i] & 0xffffu);
            s[N - 1] = (uint16_t)(w[N - 2] >> 16);
            int32_t res = N;
            if (lt_fx_lut_init(&fm->d[q], s, 1, &res, NULL) != 0) {
                lt_sifx_free(fx);
                return fail(err, errn, "bad slice size");
            }
            /* the float kernel's decode: doff + dscale * code; here off + rng * code / 65535 */
            fm->off30[q] = q_round((double)sm->doff[q], 1073741824.0, -2147483647.0, 2147483647.0);
            fm->rng30[q] = q_round((double)sm->dscale[q] * 65535.0, 1073741824.0, 0.0, 2147483647.0);
            at += (size_t)N;
            slot++;
        }
        for (int lobe = 0; lobe < 2; lobe++) {
            if (sm->lobes & (lobe ? LT_SI_LOBE_D : LT_SI_LOBE_MS)) nsh++;
            for (int c = 0; c < 3; c++)
                for (int j = 0; j < 9; j++) {
                    double k = SH_K[j];
                    fm->sh[lobe][c][j] = q_round((double)sm->sh[lobe][c][j] * k, 65536.0, -SH_MAX, SH_MAX);
                }
        }
    }
    fx->sh_bytes = (size_t)nsh * 27 * sizeof(int32_t);

    /* L_spec -> RGBM16, every level, same padded layout */
    const lt_si_lmap *ls = &si->lspec;
    size_t texels = 0;
    for (int k = 0; k < ls->levels; k++) {
        size_t e = (size_t)ls->off[k] + (size_t)(ls->n[k] + 2) * (size_t)(ls->n[k] + 2);
        texels = e > texels ? e : texels;
    }
    fx->env = rgbm16_of(ls, texels);
    if (!fx->env) {
        lt_sifx_free(fx);
        return fail(err, errn, "out of memory for the RGBM16 environment");
    }
    fx->env_bytes = texels * 8;
    fx->diffuse = si->diffuse;
    if (si->diffuse == LT_SI_DIFFUSE_MAP && si->ldiff_maps > 0) {
        const int32_t dmn = si->ldiff_n;
        size_t dt = (size_t)si->ldiff_maps * (size_t)(dmn + 2) * (size_t)(dmn + 2);
        fx->denv = rgbm16_of(&si->ldiff, dt);
        if (!fx->denv) {
            lt_sifx_free(fx);
            return fail(err, errn, "out of memory for the RGBM16 L_ms / L_d maps");
        }
        fx->denv_bytes = dt * 8;
        fx->dmap_n = dmn;
        for (int m = 0; m < si->nmat; m++)
            for (int j = 0; j < 2; j++) {
                lt_fx_hdrmap *h = &fx->mat[m].dmap[j];
                h->texels = fx->denv + 4 * (size_t)si->mat[m].dmap_off[j];
                h->w = h->h = h->stride = dmn + 2;
            }
    }
    if (si->diffuse == LT_SI_DIFFUSE_MAP) fx->sh_bytes = 0;
    fx->levels = ls->levels;
    for (int k = 0; k < ls->levels; k++) {
        fx->lvl[k].texels = fx->env + 4 * (size_t)ls->off[k];
        fx->lvl[k].w = fx->lvl[k].h = fx->lvl[k].stride = ls->n[k] + 2;
        fx->lvl_n[k] = ls->n[k];
    }
    for (int m = 0; m < si->nmat; m++) {
        const lt_si_mat *sm = &si->mat[m];
        lt_sifx_mat *fm = &fx->mat[m];
        for (int j = 0; j < 2; j++) {
            fm->lvl[j] = 0;
            for (int k = 0; k < ls->levels; k++)
                if (ls->off[k] == sm->lvl_off[j]) fm->lvl[j] = k;
        }
        fm->lvl_t = q_round((double)sm->lvl_t, 65536.0, 0.0, 65536.0);
        fm->dom30 = q_round((double)sm->dom, 1073741824.0, 0.0, 1073741824.0);
        fm->cen = sm->cen;
        for (int i = 0; i < LT_SI_CEN_N; i++) fm->cenw30[i] = q_round((double)sm->cenw[i], 1073741824.0, 0.0, 1073741824.0);
    }
    return 0;
}
