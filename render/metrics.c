/* render/metrics.c: error figures over covered pixels. */
#include "render/metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "render/tonemap.h"

static int cmp_float(const void *x, const void *y)
{
    float a = *(const float *)x, b = *(const float *)y;
    return (a > b) - (a < b);
}

static double clampd(double x, double hi) { return x < 0 ? 0 : x > hi ? hi : x; }

int lt_metrics_compare(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                       lt_metrics *out, float *heat)
{
    return lt_metrics_compare_clamped(a, b, w, h, channels, mask, INFINITY, out, heat);
}

int lt_metrics_compare_clamped(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                               double clamp, lt_metrics *out, float *heat)
{
    const int clip = clamp < INFINITY;
    size_t n = (size_t)w * (size_t)h;
    float *errs = lt_malloc(n * 3 * sizeof *errs + 1);
    if (!errs) return -1;
    size_t k = 0;
    double sum2 = 0, sum1 = 0, mx = 0;
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        if (heat) heat[i] = 0;
        if (mask && !mask[i]) continue;
        double pix = 0;
        for (int c = 0; c < 3; c++) {
            double x = a[i * (size_t)channels + (size_t)c], y = b[i * (size_t)channels + (size_t)c];
            if (!isfinite(x) || !isfinite(y)) bad = 1;
            if (clip) x = clampd(x, clamp), y = clampd(y, clamp);
            double e = fabs(x - y);
            sum2 += e * e;
            sum1 += e;
            pix += e;
            if (e > mx) mx = e;
            errs[k++] = (float)e;
        }
        if (heat) heat[i] = (float)(pix / 3.0);
    }
    lt_metrics m = {0};
    m.pixels = k / 3;
    if (k) {
        m.rmse = sqrt(sum2 / (double)k);
        m.mean_abs = sum1 / (double)k;
        m.max = mx;
        qsort(errs, k, sizeof *errs, cmp_float);
        size_t rank = (size_t)ceil(0.99 * (double)k);
        m.p99 = errs[rank ? rank - 1 : 0];
    }
    m.psnr = m.rmse > 0 ? 20.0 * log10(1.0 / m.rmse) : INFINITY;
    lt_free(errs);
    *out = m;
    return bad ? -1 : 0;
}

void lt_display_metrics_finish(lt_display_metrics *m)
{
    if (!m->pixels) {
        m->psnr = m->mre = NAN;
        return;
    }
    double mse = m->sum_se8 / (3.0 * (double)m->pixels);
    m->psnr = mse > 0 ? 10.0 * log10(255.0 * 255.0 / mse) : INFINITY;
    m->mre = m->sum_rel / (double)m->pixels;
}

void lt_display_metrics_merge(lt_display_metrics *dst, const lt_display_metrics *src)
{
    dst->pixels += src->pixels;
    dst->sum_se8 += src->sum_se8;
    dst->sum_rel += src->sum_rel;
    lt_display_metrics_finish(dst);
}

int lt_metrics_display_groups(const float *a, const float *b, int w, int h, int channels, const uint32_t *group,
                              int ngroups, double exposure, lt_display_metrics *per_group, lt_display_metrics *all)
{
    lt_tonemap_lut *t = lt_malloc(sizeof *t);
    if (!t) return -1;
    lt_tonemap_lut_make(t, exposure);
    for (int g = 0; g < ngroups; g++) memset(&per_group[g], 0, sizeof per_group[g]);
    size_t n = (size_t)w * (size_t)h;
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        uint32_t g = group ? group[i] : 0;
        if (g >= (uint32_t)ngroups) continue;
        const float *x = a + i * (size_t)channels, *y = b + i * (size_t)channels;
        double se = 0, num = 0, den = 0;
        for (int c = 0; c < 3; c++) {
            if (!isfinite(x[c]) || !isfinite(y[c])) bad = 1;
            double d = (double)lt_tonemap_lut_apply(t, x[c]) - (double)lt_tonemap_lut_apply(t, y[c]);
            se += d * d;
            num += fabs((double)x[c] - (double)y[c]);
            den += (double)y[c];
        }
        if (den < 3.0 * LT_METRICS_REL_FLOOR) den = 3.0 * LT_METRICS_REL_FLOOR;
        lt_display_metrics *m = &per_group[g];
        m->pixels++;
        m->sum_se8 += se;
        m->sum_rel += num / den;
    }
    lt_free(t);
    lt_display_metrics tot = {0};
    for (int g = 0; g < ngroups; g++) {
        lt_display_metrics_finish(&per_group[g]);
        lt_display_metrics_merge(&tot, &per_group[g]);
    }
    lt_display_metrics_finish(&tot);
    if (all) *all = tot;
    return bad ? -1 : 0;
}

int lt_metrics_display(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                       double exposure, lt_display_metrics *out)
{
    size_t n = (size_t)w * (size_t)h;
    uint32_t *g = NULL;
    if (mask) {
        g = lt_malloc(n * sizeof *g + 1);
        if (!g) return -1;
        for (size_t i = 0; i < n; i++) g[i] = mask[i] ? 0u : 1u;
    }
    int rc = lt_metrics_display_groups(a, b, w, h, channels, g, 1, exposure, out, NULL);
    lt_free(g);
    return rc;
}

double lt_metrics_noise_psnr(double psnr_ab) { return psnr_ab + 10.0 * log10(2.0); }
double lt_metrics_noise_mre(double mre_ab) { return mre_ab / sqrt(2.0); }

void lt_display_metrics_grid(const lt_display_metrics *cells, int nrows, int ncols, lt_display_metrics *rows,
                             lt_display_metrics *cols)
{
    for (int r = 0; r < nrows; r++) memset(&rows[r], 0, sizeof rows[r]), lt_display_metrics_finish(&rows[r]);
    for (int c = 0; c < ncols; c++) memset(&cols[c], 0, sizeof cols[c]), lt_display_metrics_finish(&cols[c]);
    for (int r = 0; r < nrows; r++)
        for (int c = 0; c < ncols; c++) {
            lt_display_metrics_merge(&rows[r], &cells[r * ncols + c]);
            lt_display_metrics_merge(&cols[c], &cells[r * ncols + c]);
        }
}
