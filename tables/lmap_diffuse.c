/* tables/lmap_diffuse.c: K_ms / K_d zonal tables, tabulated kernels, brute-force convolution and
 * the small L_ms / L_d maps. */
#include "tables/lmap_diffuse.h"

#include <math.h>
#include <string.h>

#include "platform/mem.h"
#include "shading/model.h"

#define S_FLOOR 0.05 /* K_ms below this s uses the s = 0.05 shape, see the header */

typedef struct {
    double s, r, eavg;
    int d;
} kparams;

static double kernel(double mu, void *ctx)
{
    const kparams *p = ctx;
    double e = p->d ? lt_model_Espec_ex(mu, p->s, p->r, 0.0, p->eavg) : lt_model_E(mu, p->s);
    double k = (1.0 - e) * mu;
    return k > 0 ? k : 0.0;
}

static kparams params(double s, double r, int d)
{
    kparams p = {(!d && s < S_FLOOR) ? S_FLOOR : s, r, 0, d};
    if (d) p.eavg = lt_model_Eavg(p.s);
    return p;
}

typedef struct {
    lt_zonal_table *t;
    int d;
} ztask;

static void zonal_row(void *ctx, int i, int worker)
{
    (void)worker;
    ztask *z = ctx;
    lt_zonal_table *t = z->t;
    double s = t->ns > 1 ? (double)i / (t->ns - 1) : 0.0;
    kparams p = params(s, 0, z->d);
    for (int j = 0; j < t->nr; j++) {
        p.r = t->nr > 1 ? LT_R_MAX * (double)j / (t->nr - 1) : 0.0;
        double A[3];
        lt_zonal_coeffs(kernel, &p, A);
        for (int l = 0; l < 3; l++) t->A[((size_t)i * t->nr + j) * 3 + l] = (float)A[l];
    }
}

static int zonal_build(lt_zonal_table *t, int ns, int nr, int d, lt_pool *pool)
{
    memset(t, 0, sizeof *t);
    if (ns < 2 || nr < 1 || ns > 1024 || nr > 1024) return -1;
    t->A = lt_malloc((size_t)ns * nr * 3 * sizeof(float));
    if (!t->A) return -1;
    t->ns = ns;
    t->nr = nr;
    ztask z = {t, d};
    if (pool) lt_pool_for(pool, ns, zonal_row, &z);
    else
        for (int i = 0; i < ns; i++) zonal_row(&z, i, 0);
    return 0;
}

int lt_zonal_table_ms(lt_zonal_table *t, int ns, lt_pool *pool) { return zonal_build(t, ns, 1, 0, pool); }
int lt_zonal_table_d(lt_zonal_table *t, int ns, int nr, lt_pool *pool) { return zonal_build(t, ns, nr, 1, pool); }

void lt_zonal_table_free(lt_zonal_table *t)
{
    if (!t) return;
    lt_free(t->A);
    memset(t, 0, sizeof *t);
}

void lt_zonal_lookup(const lt_zonal_table *t, float s, float r, float A[3])
{
    float fs = (s > 0 ? (s < 1 ? s : 1) : 0) * (float)(t->ns - 1);
    int i0 = (int)fs;
    if (i0 > t->ns - 2) i0 = t->ns - 2;
    float ts = fs - (float)i0;
    int j0 = 0;
    float tr = 0;
    if (t->nr > 1) {
        float fr = (r > 0 ? (r < (float)LT_R_MAX ? r : (float)LT_R_MAX) : 0) / (float)LT_R_MAX * (float)(t->nr - 1);
        j0 = (int)fr;
        if (j0 > t->nr - 2) j0 = t->nr - 2;
        tr = fr - (float)j0;
    }
    int j1 = t->nr > 1 ? j0 + 1 : j0;
    for (int l = 0; l < 3; l++) {
        float a = t->A[((size_t)i0 * t->nr + j0) * 3 + l], b = t->A[((size_t)i0 * t->nr + j1) * 3 + l];
        float c = t->A[((size_t)(i0 + 1) * t->nr + j0) * 3 + l], d = t->A[((size_t)(i0 + 1) * t->nr + j1) * 3 + l];
        float lo = a + (b - a) * tr, hi = c + (d - c) * tr;
        A[l] = lo + (hi - lo) * ts;
    }
}

void lt_sh9_eval_table(const lt_sh9 *sh, const lt_zonal_table *t, float s, float r, const float n[3], float rgb[3])
{
    float A[3];
    lt_zonal_lookup(t, s, r, A);
    lt_sh9_eval(sh, A, n, rgb);
}

static void ktab_fill(lt_ktab *t, lt_zonal_fn K, void *ctx)
{
    double acc = 0, raw[LT_KTAB_N + 1];
    for (int i = 0; i <= LT_KTAB_N; i++) raw[i] = K((double)i / LT_KTAB_N, ctx);
    /* normalise by the same Gauss-Legendre integral the zonal coefficients use */
    double A[3];
    acc = lt_zonal_coeffs(K, ctx, A);
    for (int i = 0; i <= LT_KTAB_N; i++) t->k[i] = acc > 0 ? (float)(raw[i] / acc) : (float)((double)i / LT_KTAB_N / 3.14159265358979323846);
}

void lt_ktab_ms(lt_ktab *t, double s)
{
    kparams p = params(s, 0, 0);
    ktab_fill(t, kernel, &p);
}

void lt_ktab_d(lt_ktab *t, double s, double r)
{
    kparams p = params(s, r, 1);
    ktab_fill(t, kernel, &p);
}

void lt_ktab_cos(lt_ktab *t) { ktab_fill(t, lt_zonal_clamped_cosine, NULL); }

static float ktab_at(const lt_ktab *t, float mu)
{
    if (!(mu > 0)) return 0;
    float f = mu * LT_KTAB_N;
    int i = (int)f;
    if (i >= LT_KTAB_N) return t->k[LT_KTAB_N];
    float a = f - (float)i;
    return t->k[i] + (t->k[i + 1] - t->k[i]) * a;
}

static double ktab_eval(double mu, void *ctx) { return ktab_at(ctx, (float)mu); }

void lt_ktab_coeffs(const lt_ktab *t, double A[3]) { lt_zonal_coeffs(ktab_eval, (void *)t, A); }

int lt_conv_src_make(lt_conv_src *c, const lt_image *env)
{
    memset(c, 0, sizeof *c);
    size_t n = (size_t)env->w * env->h;
    c->dir = lt_malloc(n * 3 * sizeof(float));
    c->rgb = lt_malloc(n * 3 * sizeof(float));
    c->omega = lt_malloc(n * sizeof(float));
    if (!c->dir || !c->rgb || !c->omega) {
        lt_conv_src_free(c);
        return -1;
    }
    c->n = (int)n;
    c->w = env->w;
    for (int y = 0; y < env->h; y++) {
        double om = lt_env_texel_solid_angle(env->w, env->h, y);
        for (int x = 0; x < env->w; x++) {
            size_t i = (size_t)y * env->w + x;
            double d[3];
            lt_env_dir_from_uv((x + 0.5) / env->w, (y + 0.5) / env->h, d);
            for (int k = 0; k < 3; k++) {
                c->dir[3 * i + k] = (float)d[k];
                c->rgb[3 * i + k] = env->rgb[3 * i + k];
            }
            c->omega[i] = (float)om;
        }
    }
    return 0;
}

void lt_conv_src_free(lt_conv_src *c)
{
    if (!c) return;
    lt_free(c->dir);
    lt_free(c->rgb);
    lt_free(c->omega);
    memset(c, 0, sizeof *c);
}

void lt_conv_brute(const lt_conv_src *c, const lt_ktab *k, const float n[3], float rgb[3])
{
    double acc[3] = {0, 0, 0}, wsum = 0;
    float r = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float nn[3] = {n[0] / r, n[1] / r, n[2] / r};
    for (int i = 0; i < c->n; i++) {
        const float *d = c->dir + 3 * (size_t)i;
        float mu = nn[0] * d[0] + nn[1] * d[1] + nn[2] * d[2];
        if (mu <= 0) continue;
        double w = (double)ktab_at(k, mu) * c->omega[i];
        const float *l = c->rgb + 3 * (size_t)i;
        acc[0] += w * l[0];
        acc[1] += w * l[1];
        acc[2] += w * l[2];
        wsum += w;
    }
    for (int q = 0; q < 3; q++) {
        double v = wsum > 0 ? acc[q] / wsum : 0;
        rgb[q] = (float)(v < 3.0e38 ? v : 3.0e38);
    }
}

void lt_conv_brute3(const lt_conv_src *c, const lt_ktab *const k[3], const float n[3], float rgb[3])
{
    /* float sums per texel row of the source: the inner loop is the whole cost of a map build
     * (docs/accuracy.md), and a row of at most a few hundred terms loses nothing in float; the
     * rows are summed in double. One kernel index per texel serves the three channels. */
    double acc[3] = {0, 0, 0}, wsum[3] = {0, 0, 0};
    float r = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float nn[3] = {n[0] / r, n[1] / r, n[2] / r};
    const float *k0 = k[0]->k, *k1 = k[1]->k, *k2 = k[2]->k;
    const int row = c->w > 0 ? c->w : c->n;
    for (int i0 = 0; i0 < c->n; i0 += row) {
        float a[3] = {0, 0, 0}, ws[3] = {0, 0, 0};
        const int i1 = i0 + row < c->n ? i0 + row : c->n;
        for (int i = i0; i < i1; i++) {
            const float *d = c->dir + 3 * (size_t)i;
            float mu = nn[0] * d[0] + nn[1] * d[1] + nn[2] * d[2];
            if (!(mu > 0)) continue;
            float f = mu * LT_KTAB_N;
            int j = (int)f;
            if (j >= LT_KTAB_N) j = LT_KTAB_N - 1;
            float t = f - (float)j, om = c->omega[i];
            const float *l = c->rgb + 3 * (size_t)i;
            float w0 = (k0[j] + (k0[j + 1] - k0[j]) * t) * om;
            float w1 = (k1[j] + (k1[j + 1] - k1[j]) * t) * om;
            float w2 = (k2[j] + (k2[j + 1] - k2[j]) * t) * om;
            a[0] += w0 * l[0], a[1] += w1 * l[1], a[2] += w2 * l[2];
            ws[0] += w0, ws[1] += w1, ws[2] += w2;
        }
        for (int q = 0; q < 3; q++) acc[q] += a[q], wsum[q] += ws[q];
    }
    for (int q = 0; q < 3; q++) {
        double v = wsum[q] > 0 ? acc[q] / wsum[q] : 0;
        rgb[q] = (float)(v < 3.0e38 ? v : 3.0e38);
    }
}

typedef struct {
    lt_ktab *k;
    int m, nmaps, d;
    const double *eavg; /* per level, for K_d */
} ktask;

static void ktab_task(void *ctx, int index, int worker)
{
    (void)worker;
    ktask *t = ctx;
    int j = index / t->m, l = index % t->m;
    double s = t->m > 1 ? (double)l / (t->m - 1) : 0.0, r = t->nmaps > 1 ? LT_R_MAX * (double)j / (t->nmaps - 1) : 0.0;
    kparams p = params(s, r, 0);
    if (t->d) {
        p = (kparams){s, r, t->eavg[l], 1};
        ktab_fill(&t->k[index], kernel, &p);
    } else {
        ktab_fill(&t->k[index], kernel, &p);
    }
}

static void eavg_task(void *ctx, int l, int worker)
{
    (void)worker;
    ktask *t = ctx;
    double s = t->m > 1 ? (double)l / (t->m - 1) : 0.0;
    ((double *)t->eavg)[l] = lt_model_Eavg(s);
}

typedef struct {
    lt_lmap *maps;
    int nmaps, m, n;
    const lt_conv_src *c;
    const lt_ktab *k; /* [map * m + level] */
} mtask;

static void map_row(void *ctx, int index, int worker)
{
    (void)worker;
    mtask *t = ctx;
    int row = index % t->n, rest = index / t->n, level = rest % t->m, map = rest / t->m;
    for (int col = 0; col < t->n; col++) {
        float d[3], rgb[3];
        lt_octa_to_dir(((float)col + 0.5f) / (float)t->n, ((float)row + 0.5f) / (float)t->n, d);
        lt_conv_brute(t->c, &t->k[map * t->m + level], d, rgb);
        lt_lmap_set(&t->maps[map], level, col + 1, row + 1, rgb);
    }
}

static int build_maps(lt_lmap *out, int nmaps, const lt_conv_src *c, int n, int m, int d, lt_pool *pool)
{
    if (n < 2 || m < 1 || m > LT_LMAP_MAX_LEVELS || nmaps < 1) return -1;
    lt_ktab *k = lt_malloc((size_t)nmaps * m * sizeof(lt_ktab));
    if (!k) return -1;
    int sizes[LT_LMAP_MAX_LEVELS];
    for (int l = 0; l < m; l++) sizes[l] = n;
    for (int j = 0; j < nmaps; j++) {
        if (lt_lmap_alloc(&out[j], LT_LFMT_F32, m, sizes) != 0) {
            for (int q = 0; q < j; q++) lt_lmap_free(&out[q]);
            lt_free(k);
            return -1;
        }
    }
    double eavg[LT_LMAP_MAX_LEVELS];
    ktask kt = {k, m, nmaps, d, eavg};
    if (d) {
        if (pool) lt_pool_for(pool, m, eavg_task, &kt);
        else
            for (int l = 0; l < m; l++) eavg_task(&kt, l, 0);
    }
    if (pool) lt_pool_for(pool, nmaps * m, ktab_task, &kt);
    else
        for (int i = 0; i < nmaps * m; i++) ktab_task(&kt, i, 0);
    mtask t = {out, nmaps, m, n, c, k};
    int count = nmaps * m * n;
    if (pool) lt_pool_for(pool, count, map_row, &t);
    else
        for (int i = 0; i < count; i++) map_row(&t, i, 0);
    for (int j = 0; j < nmaps; j++)
        for (int l = 0; l < m; l++) lt_lmap_fill_border(&out[j], l);
    lt_free(k);
    return 0;
}

int lt_lms_maps(lt_lmap *out, const lt_conv_src *c, int n, int m, lt_pool *pool) { return build_maps(out, 1, c, n, m, 0, pool); }
int lt_ld_maps(lt_lmap *out, int nr, const lt_conv_src *c, int n, int m, lt_pool *pool) { return build_maps(out, nr, c, n, m, 1, pool); }

void lt_ld_sample(const lt_lmap *maps, int nr, const float n[3], float s, float r, float rgb[3])
{
    if (nr <= 1) {
        lt_lmap_sample(&maps[0], n, s, rgb);
        return;
    }
    float fr = (r > 0 ? (r < (float)LT_R_MAX ? r : (float)LT_R_MAX) : 0) / (float)LT_R_MAX * (float)(nr - 1);
    int j = (int)fr;
    if (j > nr - 2) j = nr - 2;
    float t = fr - (float)j, a[3], b[3];
    lt_lmap_sample(&maps[j], n, s, a);
    lt_lmap_sample(&maps[j + 1], n, s, b);
    for (int q = 0; q < 3; q++) rgb[q] = a[q] + (b[q] - a[q]) * t;
}
