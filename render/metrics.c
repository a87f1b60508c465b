/* render/metrics.c: error figures over covered pixels. */
#include "render/metrics.h"

#include <math.h>
#include <stdlib.h>

#include "platform/mem.h"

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
