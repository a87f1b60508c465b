/* render/metrics.h: image error over covered pixels, the figures `lutra error` and `lutra report`
 * print: RMSE, PSNR, maximum and 99th-percentile absolute error.
 *
 * All figures are over every colour channel (R, G, B) of every pixel whose mask is set (the
 * pixels a triangle covers; background pixels show the environment and are not shading error).
 * Values are linear radiance. PSNR = 20 log10(peak / RMSE) with peak = 1, a white diffuse surface
 * under a unit environment; it is +Inf for identical images (RMSE = 0). The 99th percentile is
 * the nearest-rank value: the smallest e with at least 99% of the channel errors <= e. */
#ifndef LT_RENDER_METRICS_H
#define LT_RENDER_METRICS_H

#include <stddef.h>
#include <stdint.h>

typedef struct lt_metrics {
    uint64_t pixels;  /* covered pixels compared */
    double rmse, psnr, max, p99;
    double mean_abs;
} lt_metrics;

/* a, b: interleaved float images with `channels` floats per pixel (3 or 4; the first 3 are
 * compared); mask: one byte per pixel, non-zero = compare (NULL: every pixel). heat (may be
 * NULL): receives per pixel the mean absolute RGB error (0 where not compared). Returns 0, or
 * -1 when out of memory or when a compared value is not finite (which no path may produce). */
int lt_metrics_compare(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                       lt_metrics *out, float *heat);

/* The same over radiance clamped to [0, clamp] first (clamp > 0; INFINITY: no clamp, which is
 * lt_metrics_compare). Clamping both images can only shrink each error, so the PSNR is never
 * lower; it measures the displayable range, where one sub-pixel sun glint (radiance in the
 * thousands, point-sampled by every path) cannot decide the figure. Non-finite values are still
 * an error (-1). */
int lt_metrics_compare_clamped(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                               double clamp, lt_metrics *out, float *heat);

#endif
