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

/* ---- error as a viewer sees it (docs/measuring.md, "Display metrics") ----
 * Display PSNR: both images through the PNG's own chain (render/tonemap.h: exposure, filmic,
 * sRGB, round to 8 bits; exactly the bytes lt_tonemap_write_png stores), then
 * 20 log10(255 / RMSE) over the R, G, B bytes of the compared pixels.
 * Mean relative error: the mean over compared pixels of sum_c |a_c - b_c| / max(sum_c b_c,
 * 3 LT_METRICS_REL_FLOOR), in linear radiance, b the reference: a pixel's L1 colour error relative
 * to its brightness; pixels darker than the floor count their absolute error over the floor
 * (so black pixels cannot blow the mean up).
 * The sums are kept, so cells merge into rows, columns and the whole image exactly (a pixel-
 * weighted mean, not a mean of per-cell figures). */
#define LT_METRICS_REL_FLOOR 0.01

typedef struct lt_display_metrics {
    uint64_t pixels;
    double sum_se8; /* sum of squared byte errors over R, G, B */
    double sum_rel; /* sum of the per-pixel relative errors */
    double psnr;    /* display PSNR, dB (+Inf: identical bytes; NaN: no pixels) */
    double mre;     /* mean relative error, a fraction (NaN: no pixels) */
} lt_display_metrics;

/* Recomputes psnr and mre from the sums. */
void lt_display_metrics_finish(lt_display_metrics *m);
/* dst += src (sums), then finish. */
void lt_display_metrics_merge(lt_display_metrics *dst, const lt_display_metrics *src);

/* The display figures of a against the reference b, per group: group[i] (one per pixel; NULL:
 * every pixel is group 0) selects per_group[group[i]] when < ngroups; any other value (such as
 * LT_RASTER_NONE on the background) is not compared. all (may be NULL) receives the merge of
 * every group. exposure: stops, as the PNG's. Returns 0, or -1 when out of memory or when a
 * compared value is not finite. */
int lt_metrics_display_groups(const float *a, const float *b, int w, int h, int channels, const uint32_t *group,
                              int ngroups, double exposure, lt_display_metrics *per_group, lt_display_metrics *all);
/* Rows and columns of a grid of cells (cells[r * ncols + c]; the chart: r = roughness row, c =
 * material column): rows[r] merges row r's cells, cols[c] column c's. */
void lt_display_metrics_grid(const lt_display_metrics *cells, int nrows, int ncols, lt_display_metrics *rows,
                             lt_display_metrics *cols);
/* One group from a byte mask (non-zero = compare; NULL: every pixel). */
int lt_metrics_display(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                       double exposure, lt_display_metrics *out);

/* ---- the reference's own noise (docs/measuring.md, "The reference's noise") ----
 * Two renders a, b of the same spp with independent seeds, each the truth plus zero-mean noise
 * of variance v per value: E[(a - b)^2] = 2v, and a's own error against the truth is v. So the
 * reference's noise PSNR is PSNR(a, b) + 10 log10 2 (+3.01 dB); for an absolute (L1) figure
 * under Gaussian noise E|a - b| = sqrt 2 E|a - t|, so its relative error is MRE(a, b) / sqrt 2.
 * In display space the same holds to first order (the tone curve is smooth on the scale of the
 * noise; docs/measuring.md has the test on synthetic noise). */
double lt_metrics_noise_psnr(double psnr_ab);
double lt_metrics_noise_mre(double mre_ab);

#endif
