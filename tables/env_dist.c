/* tables/env_dist.c: the 2D luminance x sin(theta) distribution. Built in double, stored float. */
#include "tables/env_dist.h"

#include <math.h>
#include <string.h>

#include "platform/dmath.h"
#include "platform/mem.h"

#define PI 3.14159265358979323846

void lt_env_dist_free(lt_env_dist *d)
{
    if (!d) return;
    lt_free(d->p_uv);
    lt_free(d->row_cdf);
    lt_free(d->col_cdf);
    memset(d, 0, sizeof *d);
}

int lt_env_dist_build(lt_env_dist *d, const lt_image *env)
{
    memset(d, 0, sizeof *d);
    int w = env->w, h = env->h;
    size_t n = (size_t)w * (size_t)h;
    d->p_uv = lt_malloc(n * sizeof(float));
    d->row_cdf = lt_malloc(((size_t)h + 1) * sizeof(float));
    d->col_cdf = lt_malloc((size_t)h * ((size_t)w + 1) * sizeof(float));
    double *f = lt_malloc(n * sizeof(double)), *rows = lt_malloc((size_t)h * sizeof(double));
    if (!d->p_uv || !d->row_cdf || !d->col_cdf || !f || !rows) {
        lt_free(f);
        lt_free(rows);
        lt_env_dist_free(d);
        return -1;
    }
    d->w = w;
    d->h = h;
    double total = 0;
    for (int y = 0; y < h; y++) {
        double st = lt_dm_sin(PI * (y + 0.5) / h), r = 0;
        for (int x = 0; x < w; x++) {
            const float *p = env->rgb + ((size_t)y * (size_t)w + (size_t)x) * 3;
            double l = lt_luminance(p[0], p[1], p[2]);
            if (!(l > 0) || !isfinite(l)) l = 0; /* sanitized maps have no NaN; be safe anyway */
            f[(size_t)y * w + x] = l * st;
            r += l * st;
        }
        rows[y] = r;
        total += r;
    }
    d->total = total;
    if (!(total > 0) || !isfinite(total)) { /* black (or absurd) map: uniform over the sphere */
        total = 0;
        for (int y = 0; y < h; y++) {
            double st = lt_dm_sin(PI * (y + 0.5) / h);
            for (int x = 0; x < w; x++) f[(size_t)y * w + x] = st;
            rows[y] = st * w;
            total += rows[y];
        }
        d->total = 0;
    }
    double acc = 0;
    d->row_cdf[0] = 0;
    for (int y = 0; y < h; y++) {
        acc += rows[y];
        d->row_cdf[y + 1] = (float)(acc / total);
        float *c = d->col_cdf + (size_t)y * ((size_t)w + 1);
        double ra = 0;
        c[0] = 0;
        for (int x = 0; x < w; x++) {
            ra += f[(size_t)y * w + x];
            c[x + 1] = rows[y] > 0 ? (float)(ra / rows[y]) : (float)(x + 1) / (float)w;
        }
        c[w] = 1.0f;
        for (int x = 0; x < w; x++) d->p_uv[(size_t)y * w + x] = (float)(f[(size_t)y * w + x] / total * (double)n);
    }
    d->row_cdf[h] = 1.0f;
    lt_free(f);
    lt_free(rows);
    return 0;
}

/* Largest i in [0, n) with cdf[i] <= u and cdf[i+1] > u (cdf has n+1 entries, cdf[n] = 1). */
static int find(const float *cdf, int n, float u, float *frac)
{
    int lo = 0, hi = n; /* invariant: cdf[lo] <= u < cdf[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (cdf[mid] <= u) lo = mid;
        else hi = mid;
    }
    float w = cdf[lo + 1] - cdf[lo];
    float t = w > 0 ? (u - cdf[lo]) / w : 0.5f;
    *frac = t < 0 ? 0 : t >= 1 ? 0.99999994f : t;
    return lo;
}

float lt_env_dist_sample(const lt_env_dist *d, float u1, float u2, float dir[3])
{
    if (!(u1 >= 0)) u1 = 0;
    if (u1 >= 1) u1 = 0.99999994f;
    if (!(u2 >= 0)) u2 = 0;
    if (u2 >= 1) u2 = 0.99999994f;
    float fy, fx;
    int y = find(d->row_cdf, d->h, u1, &fy);
    int x = find(d->col_cdf + (size_t)y * ((size_t)d->w + 1), d->w, u2, &fx);
    double u = (x + fx) / d->w, v = (y + fy) / d->h;
    double dd[3];
    lt_env_dir_from_uv(u, v, dd);
    dir[0] = (float)dd[0];
    dir[1] = (float)dd[1];
    dir[2] = (float)dd[2];
    double st = lt_dm_sin(PI * v);
    double p = d->p_uv[(size_t)y * d->w + x];
    return st > 0 ? (float)(p / (2.0 * PI * PI * st)) : 0.0f;
}

float lt_env_dist_pdf(const lt_env_dist *d, const float dir[3])
{
    double dd[3] = {dir[0], dir[1], dir[2]}, u, v;
    lt_env_uv_from_dir(dd, &u, &v);
    int x = (int)(u * d->w), y = (int)(v * d->h);
    if (x >= d->w) x = d->w - 1;
    if (y >= d->h) y = d->h - 1;
    double st = lt_dm_sin(PI * v);
    return st > 0 ? (float)(d->p_uv[(size_t)y * d->w + x] / (2.0 * PI * PI * st)) : 0.0f;
}

double lt_env_dist_texel_prob(const lt_env_dist *d, int x, int y)
{
    return (double)d->p_uv[(size_t)y * d->w + x] / ((double)d->w * d->h);
}
