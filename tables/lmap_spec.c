/* tables/lmap_spec.c: the GGX prefilter with filtered importance sampling. */
#include "tables/lmap_spec.h"

#include <math.h>
#include <stdatomic.h>
#include <string.h>

#include "platform/dmath.h"
#include "platform/mem.h"
#include "shading/ggx.h"

#define PI 3.14159265358979323846

void lt_lspec_sizes(int n, int m, int *sizes)
{
    for (int k = 0; k < m; k++) {
        if (k == 0 || m == 1) {
            sizes[k] = n;
            continue;
        }
        double s = (double)k / (m - 1), alpha = s * s, want = 5.45 / alpha;
        int p = 8;
        while (p < want && p < n) p *= 2;
        sizes[k] = p < n ? p : n;
        if (sizes[k] < 8) sizes[k] = n < 8 ? n : 8;
    }
}

typedef struct {
    float l[3];  /* local direction, z = n = v = r */
    float nol;
    float log2_omega_s;
} fis_sample;

typedef struct {
    lt_lmap *out;
    const lt_env_pyramid *src;
    fis_sample *smp[LT_LMAP_MAX_LEVELS];
    int nsmp[LT_LMAP_MAX_LEVELS];
    int row_base[LT_LMAP_MAX_LEVELS + 1]; /* task index of level k's first row */
    /* per level-0 row of the source: log2 of its texel solid angle, as is (the mirror level)
     * and clamped at 1e-12 (the samples): per row, not per sample, since the solid angle
     * depends on the row alone */
    float *lg_sr, *lg_sr_clamped;
    atomic_int done;
    int total;
    const lt_lspec_opts *o;
} job;

static double radical_inverse(unsigned i)
{
    i = (i << 16) | (i >> 16);
    i = ((i & 0x55555555u) << 1) | ((i & 0xAAAAAAAAu) >> 1);
    i = ((i & 0x33333333u) << 2) | ((i & 0xCCCCCCCCu) >> 2);
    i = ((i & 0x0F0F0F0Fu) << 4) | ((i & 0xF0F0F0F0u) >> 4);
    i = ((i & 0x00FF00FFu) << 8) | ((i & 0xFF00FF00u) >> 8);
    return (double)i * (1.0 / 4294967296.0);
}

static int make_samples(double alpha, int n, fis_sample *out)
{
    int k = 0;
    for (int i = 0; i < n; i++) {
        double u1 = (i + 0.5) / n, u2 = radical_inverse((unsigned)i);
        double ct = sqrt((1 - u1) / (1 + (alpha * alpha - 1) * u1)), st = sqrt(fmax(0.0, 1 - ct * ct));
        double ph = 2 * PI * u2;
        double h[3] = {st * lt_dm_cos(ph), st * lt_dm_sin(ph), ct};
        /* l = reflect(-v, h) with v = (0,0,1): l = 2 (v.h) h - v */
        double l[3] = {2 * ct * h[0], 2 * ct * h[1], 2 * ct * h[2] - 1};
        double nol = l[2];
        if (nol <= 0) continue;
        double pdf = lt_ggx_D(alpha, ct) / 4.0; /* D (n.h) / (4 v.h), n.h = v.h */
        if (!(pdf > 0)) continue;
        out[k].l[0] = (float)l[0];
        out[k].l[1] = (float)l[1];
        out[k].l[2] = (float)l[2];
        out[k].nol = (float)nol;
        out[k].log2_omega_s = (float)(-lt_dm_log2((double)n * pdf));
        k++;
    }
    return k;
}

static void frame(const float n[3], float t[3], float b[3])
{
    /* Duff et al. 2017, branchless orthonormal basis */
    float sign = n[2] >= 0 ? 1.0f : -1.0f;
    float a = -1.0f / (sign + n[2]), bb = n[0] * n[1] * a;
    t[0] = 1.0f + sign * n[0] * n[0] * a;
    t[1] = sign * bb;
    t[2] = -sign * n[0];
    b[0] = bb;
    b[1] = sign + n[1] * n[1] * a;
    b[2] = -n[1];
}

static void row_task(void *ctx, int index, int worker)
{
    job *j = ctx;
    int k = 0;
    while (index >= j->row_base[k + 1]) k++;
    int row = index - j->row_base[k], n = j->out->size[k];
    const lt_env_pyramid *p = j->src;
    float omega0_log2 = 0;
    if (k == 0) omega0_log2 = (float)lt_dm_log2(4 * PI / ((double)n * n));
    for (int col = 0; col < n; col++) {
        float r[3];
        lt_octa_to_dir(((float)col + 0.5f) / (float)n, ((float)row + 0.5f) / (float)n, r);
        float rgb[3];
        if (k == 0 || j->nsmp[k] == 0) {
            float lod = 0.5f * (omega0_log2 - j->lg_sr[lt_env_pyramid_row(p, r)]);
            lt_env_pyramid_sample(p, r, lod, rgb);
        } else {
            float t[3], b[3];
            frame(r, t, b);
            double acc[3] = {0, 0, 0}, wsum = 0;
            const fis_sample *s = j->smp[k];
            for (int i = 0; i < j->nsmp[k]; i++) {
                float l[3];
                for (int c = 0; c < 3; c++) l[c] = t[c] * s[i].l[0] + b[c] * s[i].l[1] + r[c] * s[i].l[2];
                float lod = 0.5f * (s[i].log2_omega_s - j->lg_sr_clamped[lt_env_pyramid_row(p, l)]) + 1.0f;
                float v[3];
                lt_env_pyramid_sample(p, l, lod, v);
                for (int c = 0; c < 3; c++) acc[c] += (double)v[c] * s[i].nol;
                wsum += s[i].nol;
            }
            for (int c = 0; c < 3; c++) {
                double x = acc[c] / wsum;
                rgb[c] = (float)(x < 3.0e38 ? x : 3.0e38);
            }
        }
        lt_lmap_set(j->out, k, col + 1, row + 1, rgb);
    }
    int d = atomic_fetch_add(&j->done, 1) + 1;
    if (worker == 0 && j->o->progress) j->o->progress(j->o->progress_ctx, (double)d / j->total);
}

static void run_one(void *ctx, int count, lt_pool *pool)
{
    if (pool) lt_pool_for(pool, count, row_task, ctx);
    else
        for (int i = 0; i < count; i++) row_task(ctx, i, 0);
}

int lt_lspec_build(lt_lmap *out, const lt_env_pyramid *src, const lt_lspec_opts *o)
{
    lt_lspec_opts d = {0};
    if (!o) o = &d;
    int n = o->size > 0 ? o->size : LT_LSPEC_DEFAULT_SIZE, m = o->levels > 0 ? o->levels : 8, ns = o->samples > 0 ? o->samples : 128;
    if (m > LT_LMAP_MAX_LEVELS || n > 8192 || ns > 1 << 20) return -1;
    int sizes[LT_LMAP_MAX_LEVELS];
    lt_lspec_sizes(n, m, sizes);
    if (lt_lmap_alloc(out, LT_LFMT_F32, m, sizes) != 0) return -1;
    job j;
    memset(&j, 0, sizeof j);
    j.out = out;
    j.src = src;
    j.o = o;
    int h = src->lv[0].h;
    j.lg_sr = lt_malloc(2 * (size_t)h * sizeof(float));
    if (!j.lg_sr) {
        lt_lmap_free(out);
        return -1;
    }
    j.lg_sr_clamped = j.lg_sr + h;
    for (int y = 0; y < h; y++) {
        float sr = (float)lt_env_texel_solid_angle(src->lv[0].w, h, y);
        j.lg_sr[y] = lt_dm_log2f(sr);
        j.lg_sr_clamped[y] = lt_dm_log2f(sr < 1e-12f ? 1e-12f : sr);
    }
    int rows = 0;
    for (int k = 0; k < m; k++) {
        j.row_base[k] = rows;
        rows += sizes[k];
        if (k == 0) continue;
        double s = out->s[k];
        j.smp[k] = lt_malloc((size_t)ns * sizeof(fis_sample));
        if (!j.smp[k]) {
            for (int q = 0; q < k; q++) lt_free(j.smp[q]);
            lt_free(j.lg_sr);
            lt_lmap_free(out);
            return -1;
        }
        j.nsmp[k] = make_samples(s * s, ns, j.smp[k]);
    }
    j.row_base[m] = rows;
    j.total = rows;
    atomic_init(&j.done, 0);
    run_one(&j, rows, o->pool);
    lt_free(j.lg_sr);
    for (int k = 0; k < m; k++) {
        lt_free(j.smp[k]);
        lt_lmap_fill_border(out, k);
    }
    return 0;
}
