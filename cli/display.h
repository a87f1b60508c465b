/* cli/display.h: the error as a viewer sees it, shared by `lutra error`, `lutra budget` and
 * `lutra report`: display PSNR and mean relative error (render/metrics.h) over the covered
 * pixels, and on the chart per sphere, per roughness row and per material column, with the
 * reference's own noise beside them (docs/measuring.md, "Display metrics"). */
#ifndef LT_CLI_DISPLAY_H
#define LT_CLI_DISPLAY_H

#include <stdio.h>

#include "cli/cmd_model.h"
#include "cli/session.h"
#include "io/json.h"
#include "render/chart.h"
#include "render/metrics.h"

/* The default is reference samples of error, budget and report: measured so that the
 * reference's own display noise sits >= 10 dB above si-f32's error on the chart at 320x180
 * (docs/measuring.md, "Choosing the reference spp"). */
#define LT_CLI_REFERENCE_SPP 1024
#define LT_CLI_STR_(x) #x
#define LT_CLI_STR(x) LT_CLI_STR_(x)

typedef struct lt_cli_display {
    lt_display_metrics all;
    int grid; /* the scene is the chart: cells, rows and cols are set */
    lt_display_metrics cells[LT_CHART_ROWS * LT_CHART_COLS], rows[LT_CHART_ROWS], cols[LT_CHART_COLS];
} lt_cli_display;

/* img against ref over the last frame's covered pixels (its draw per pixel; on the chart, draw
 * row * 7 + col is that cell's sphere), at the PNG's exposure 0. Returns 0 or -1 with why. */
int lt_cli_display_measure(lt_session *s, const float *img, const float *ref, lt_cli_display *out, char *err,
                           size_t errn);
/* The reference's noise from a second reference of another seed: every figure of
 * lt_cli_display_measure(ref2, ref) turned by lt_metrics_noise_psnr / _mre into the noise of one
 * reference. */
int lt_cli_display_noise(lt_session *s, const float *ref2, const float *ref, lt_cli_display *out, char *err,
                         size_t errn);
/* A PSNR at or above the noise cap cannot be told from the reference: printed with '*'. */
int lt_cli_display_capped(double psnr, double cap);

/* The grid as text: per sphere "PSNR/MRE%", the row and column totals, and (noise may be NULL)
 * the reference's noise per row and overall; '*' marks figures at or above the noise. */
void lt_cli_display_print_grid(FILE *f, const char *title, const lt_cli_display *d, const lt_cli_display *noise);
/* JSON: {"display_psnr", "mean_rel_error", "pixels"} under key, and with grid "rows", "cols",
 * "cells" arrays of the same. */
void lt_cli_display_json(lt_json *j, const char *key, const lt_cli_display *d);
void lt_cli_display_json_one(lt_json *j, const char *key, const lt_display_metrics *m);
/* The grid as an HTML table (noise may be NULL). */
void lt_cli_display_html(lt_text *h, const char *title, const lt_cli_display *d, const lt_cli_display *noise);

#endif
