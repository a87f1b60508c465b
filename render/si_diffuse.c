/* render/si_diffuse.c: the si paths' L_ms and L_d maps (render/si.h, docs/accuracy.md).
 *
 * Which kernels: every material reads its own. K_ms depends on s only (below s = 0.05 the
 * s = 0.05 kernel, tables/lmap_diffuse.h), K_d on s and the channel's r (and g, for the diffuse
 * models whose incoming side is at the material's g: render/material.h). So the scene needs one
 * L_ms map per distinct s and one L_d map per distinct (s, r, g) triple; chart: 48 maps in all. Maps
 * per roughness level and r level, interpolated, would be fewer but would blur exactly the
 * dependence on s that K_ms has most of (it narrows toward grazing as s falls), and a scene
 * rarely has many materials.
 *
 * How: brute-force convolution (lt_conv_brute3) of the first pyramid level at most 2 N wide
 * (64 x 32 for N = 32; docs/accuracy.md measured the chart at 2 N, 4 N and 8 N source widths and
 * 8..64 map sizes), a map row per task, then the padded border of tables/lmap.h and the format
 * of L_spec (the kernel reads both with one instance). The kernels come from the D-slice bake's
 * quadrature nodes, shared per roughness. */
#include <math.h>
#include <string.h>

#include "platform/mem.h"
#include "render/si.h"
#include "shading/model.h"
#include "tables/env_mip.h"
#include "tables/lmap_diffuse.h"
#include "tables/lut_bake.h"

#define KMS_S_FLOOR 0.05

typedef struct {
    double s, r, g; /* r < 0: K_ms; g: the kernel's edgetint (0 unless the model's incoming side has it) */
} kkey;

typedef struct {
    int k[3]; /* kernel per channel */
} mapkey;

typedef struct {
    const lt_conv_src *src;
    const lt_ktab *kt;
    const mapkey *maps;
    lt_lmap *out; /* one single-level map per map */
    int n;
    const kkey *keys;
    int nk;
    const double *svals; /* the distinct s of keys */
    lt_nk *nk0;          /* per key (K_d): Fresnel at the key's g, and F_ms at it */
    double *fms0;
} dtask;

/* The kernels of every key with roughness svals[i], at mu_j = j / LT_KTAB_N, from the quadrature
 * nodes of the D-slice bake (lt_tab_nodes, once per (s, mu_j) for all of that s's keys: they are
 * the cost): K_ms = (1 - E) mu, K_d = (1 - E_ss^F(g) - F_ms(g) (1 - E)) mu, clamped at 0. Not
 * normalised: lt_conv_brute3 divides by the kernel's own sum. */
static void ktab_task(void *ctx, int i, int worker)
{
    (void)worker;
    dtask *d = ctx;
    const double s = d->svals[i];
    size_t cap = 4096;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w);
    double eavg = s > 0 ? lt_model_Eavg(s) : 1.0;
    for (int k = 0; k < d->nk; k++) /* per key once: F_avg is a quadrature of its own */
        if (d->keys[k].s == s && d->keys[k].r >= 0) {
            d->nk0[k] = lt_fresnel_nk(d->keys[k].r, d->keys[k].g);
            d->fms0[k] = s > 0 ? lt_model_Fms_ex(lt_model_Favg(d->keys[k].r, d->keys[k].g), eavg) : 0.0;
        }
    for (int j = 0; j <= LT_KTAB_N; j++) {
        double mu = (double)j / LT_KTAB_N, E = 0;
        size_t n = c && w ? lt_tab_nodes(mu, s, &c, &w, &cap) : 0;
        for (size_t q = 0; q < n; q++) E += w[q];
        for (int k = 0; k < d->nk; k++) {
            const kkey *kk = &d->keys[k];
            if (kk->s != s) continue;
            lt_ktab *kt = (lt_ktab *)&d->kt[k];
            if (n == 0) { /* out of memory: the cosine kernel (a valid, if wrong, weighting) */
                kt->k[j] = (float)mu;
                continue;
            }
            double v = 1.0 - E;
            if (kk->r >= 0) {
                double ess0 = 0;
                for (size_t q = 0; q < n; q++) ess0 += w[q] * lt_fresnel_conductor(d->nk0[k], c[q]);
                v = 1.0 - ess0 - d->fms0[k] * (s > 0 ? 1.0 - E : 0.0);
            }
            kt->k[j] = v > 0 ? (float)(v * mu) : 0.0f;
        }
    }
    lt_free(c);
    lt_free(w);
}

static void row_task(void *ctx, int index, int worker)
{
    (void)worker;
    dtask *d = ctx;
    int row = index % d->n, map = index / d->n;
    const lt_ktab *k3[3] = {&d->kt[d->maps[map].k[0]], &d->kt[d->maps[map].k[1]], &d->kt[d->maps[map].k[2]]};
    for (int col = 0; col < d->n; col++) {
        float dir[3], rgb[3];
        lt_octa_to_dir(((float)col + 0.5f) / (float)d->n, ((float)row + 0.5f) / (float)d->n, dir);
        lt_conv_brute3(d->src, k3, dir, rgb);
        lt_lmap_set(&d->out[map], 0, col + 1, row + 1, rgb);
    }
}

static int key_index(kkey *keys, int *nk, double s, double r, double g)
{
    for (int i = 0; i < *nk; i++)
        if (keys[i].s == s && keys[i].r == r && keys[i].g == g) return i;
    keys[*nk] = (kkey){s, r, g};
    return (*nk)++;
}

static int map_index(mapkey *maps, int *nm, const int k[3])
{
    for (int i = 0; i < *nm; i++)
        if (maps[i].k[0] == k[0] && maps[i].k[1] == k[1] && maps[i].k[2] == k[2]) return i;
    maps[*nm] = (mapkey){{k[0], k[1], k[2]}};
    return (*nm)++;
}

static double clamp01(double x) { return x > 0 ? (x < 1 ? x : 1) : 0; }

int lt_si_diffuse_build(lt_si_tables *t, const lt_env_pyramid *pyr, const lt_material *mats, int size, lt_lfmt fmt,
                        lt_pool *pool)
{
    if (size < 2 || size > 1024 || pyr->levels < 1) return -1;
    const int nmat = t->nmat;
    kkey *keys = lt_malloc((size_t)nmat * 4 * sizeof *keys);
    mapkey *maps = lt_malloc((size_t)nmat * 2 * sizeof *maps);
    int *mid = lt_malloc((size_t)nmat * 2 * sizeof *mid);
    lt_ktab *kt = NULL;
    lt_lmap *out = NULL;
    int nk = 0, nm = 0, rc = -1;
    if (!keys || !maps || !mid) goto done;
    for (int m = 0; m < nmat; m++) {
        double s = clamp01(mats[m].s);
        mid[2 * m] = mid[2 * m + 1] = -1;
        if (t->mat[m].lobes & LT_SI_LOBE_MS) {
            int k = key_index(keys, &nk, s < KMS_S_FLOOR ? KMS_S_FLOOR : s, -1.0, 0.0);
            int k3[3] = {k, k, k};
            mid[2 * m] = map_index(maps, &nm, k3);
        }
        if (t->mat[m].lobes & LT_SI_LOBE_D) {
            int k3[3];
            for (int c = 0; c < 3; c++) {
                double g = lt_model_kind_in_g(t->model) ? clamp01(mats[m].g[c]) : 0.0;
                k3[c] = key_index(keys, &nk, s, lt_fresnel_clamp_r(mats[m].r[c]), g);
            }
            mid[2 * m + 1] = map_index(maps, &nm, k3);
        }
    }
    if (nm == 0) {
        rc = 0;
        goto done;
    }
    kt = lt_malloc((size_t)nk * sizeof *kt);
    out = lt_calloc((size_t)nm, sizeof *out);
    if (!kt || !out) goto done;
    int sizes[1] = {size};
    for (int i = 0; i < nm; i++)
        if (lt_lmap_alloc(&out[i], LT_LFMT_F32, 1, sizes) != 0) goto done;
    /* the source: the first level at most 2 size wide (docs/accuracy.md: 4 size gives the same
     * chart within 0.01 dB at 4 times the cost) */
    int l = 0;
    while (l + 1 < pyr->levels && pyr->lv[l].w > 2 * size) l++;
    lt_conv_src src;
    if (lt_conv_src_make(&src, &pyr->lv[l]) != 0) goto done;
    double *svals = lt_malloc((size_t)nk * sizeof *svals), *fms0 = lt_malloc((size_t)nk * sizeof *fms0);
    lt_nk *nk0 = lt_malloc((size_t)nk * sizeof *nk0);
    if (!svals || !fms0 || !nk0) {
        lt_free(svals);
        lt_free(fms0);
        lt_free(nk0);
        lt_conv_src_free(&src);
        goto done;
    }
    int ns = 0;
    for (int i = 0; i < nk; i++) {
        int seen = 0;
        for (int j = 0; j < ns && !seen; j++) seen = svals[j] == keys[i].s;
        if (!seen) svals[ns++] = keys[i].s;
    }
    dtask d = {&src, kt, maps, out, size, keys, nk, svals, nk0, fms0};
    if (pool) {
        lt_pool_for(pool, ns, ktab_task, &d);
        lt_pool_for(pool, nm * size, row_task, &d);
    } else {
        for (int i = 0; i < ns; i++) ktab_task(&d, i, 0);
        for (int i = 0; i < nm * size; i++) row_task(&d, i, 0);
    }
    lt_conv_src_free(&src);
    lt_free(svals);
    lt_free(fms0);
    lt_free(nk0);
    /* into the kernel layout: map i at texel i (size + 2)^2 */
    const size_t per = (size_t)(size + 2) * (size + 2);
    size_t tb = fmt == LT_LFMT_F32 ? 12 : fmt == LT_LFMT_F16 ? 8 : 4;
    lt_si_lmap *L = &t->ldiff;
    memset(L, 0, sizeof *L);
    L->data = lt_malloc_aligned(per * nm * tb + 64, 64); /* + 64: as lt_si_lmap_from */
    if (!L->data) goto done;
    memset(L->data, 0, per * nm * tb + 64);
    L->fmt = fmt;
    L->bytes = per * nm * tb;
    for (int i = 0; i < nm; i++) {
        lt_lmap_fill_border(&out[i], 0);
        for (size_t q = 0; q < per; q++) lt_si_lmap_put(L->data, fmt, per * i + q, (const float *)out[i].data + 3 * q);
    }
    for (int m = 0; m < nmat; m++)
        for (int j = 0; j < 2; j++) t->mat[m].dmap_off[j] = mid[2 * m + j] >= 0 ? (int32_t)(per * mid[2 * m + j]) : 0;
    t->ldiff_n = size;
    t->ldiff_maps = nm;
    rc = 0;
done:
    if (out)
        for (int i = 0; i < nm; i++) lt_lmap_free(&out[i]);
    lt_free(out);
    lt_free(kt);
    lt_free(keys);
    lt_free(maps);
    lt_free(mid);
    return rc;
}
