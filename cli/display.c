/* cli/display.c: display metrics per covered pixel, sphere, row and column (cli/display.h). */
#include "cli/display.h"

#include <math.h>
#include <string.h>

#include "platform/mem.h"
#include "raster/raster.h"
#include "render/frame.h"

static int is_chart(lt_session *s)
{
    const lt_scene *sc = lt_session_scene(s);
    return strcmp(sc->name, "chart") == 0 && sc->ninstances == LT_CHART_ROWS * LT_CHART_COLS;
}

int lt_cli_display_measure(lt_session *s, const float *img, const float *ref, lt_cli_display *out, char *err,
                           size_t errn)
{
    memset(out, 0, sizeof *out);
    const uint32_t *draw = lt_frame_draw(lt_session_frame(s));
    if (!draw) return snprintf(err, errn, "display metrics: the frame keeps no coverage"), -1;
    int W = lt_session_width(s), H = lt_session_height(s), rc;
    out->grid = is_chart(s);
    if (out->grid) {
        rc = lt_metrics_display_groups(img, ref, W, H, 4, draw, LT_CHART_ROWS * LT_CHART_COLS, 0.0, out->cells, &out->all);
        lt_display_metrics_grid(out->cells, LT_CHART_ROWS, LT_CHART_COLS, out->rows, out->cols);
    } else {
        /* any other scene: every covered pixel one group (the draw index is no grid there) */
        size_t n = (size_t)W * (size_t)H;
        uint8_t *mask = lt_malloc(n + 1);
        if (!mask) return snprintf(err, errn, "out of memory"), -1;
        for (size_t i = 0; i < n; i++) mask[i] = draw[i] != LT_RASTER_NONE;
        rc = lt_metrics_display(img, ref, W, H, 4, mask, 0.0, &out->all);
        lt_free(mask);
    }
    if (rc != 0) return snprintf(err, errn, "display metrics: a compared value is not finite (or out of memory)"), -1;
    return 0;
}

static void to_noise(lt_display_metrics *m)
{
    m->psnr = lt_metrics_noise_psnr(m->psnr);
    m->mre = lt_metrics_noise_mre(m->mre);
}

int lt_cli_display_noise(lt_session *s, const float *ref2, const float *ref, lt_cli_display *out, char *err,
                         size_t errn)
{
    if (lt_cli_display_measure(s, ref2, ref, out, err, errn) != 0) return -1;
    to_noise(&out->all);
    for (int i = 0; i < LT_CHART_ROWS * LT_CHART_COLS; i++) to_noise(&out->cells[i]);
    for (int i = 0; i < LT_CHART_ROWS; i++) to_noise(&out->rows[i]);
    for (int i = 0; i < LT_CHART_COLS; i++) to_noise(&out->cols[i]);
    return 0;
}

int lt_cli_display_capped(double psnr, double cap) { return isfinite(cap) && psnr >= cap; }

static void cell_text(char *b, size_t n, const lt_display_metrics *m, double cap)
{
    snprintf(b, n, "%5.1f/%4.1f%%%s", m->psnr, 100.0 * m->mre, lt_cli_display_capped(m->psnr, cap) ? "*" : " ");
}

void lt_cli_display_print_grid(FILE *f, const char *title, const lt_cli_display *d, const lt_cli_display *noise)
{
    char b[48];
    double cap = noise ? noise->all.psnr : NAN;
    fprintf(f, "\n%s: display PSNR dB / mean relative error, overall %.2f dB / %.2f %%%s\n", title, d->all.psnr,
            100.0 * d->all.mre, lt_cli_display_capped(d->all.psnr, cap) ? " (* at or above the reference's noise)" : "");
    if (!d->grid) return;
    fprintf(f, "rows: roughness s = row / 6; columns: dielectric (0) to copper (6)\n%-6s", "s");
    for (int c = 0; c < LT_CHART_COLS; c++) fprintf(f, " %12s%d", "col ", c);
    fprintf(f, " %13s", "row");
    if (noise) fprintf(f, " %13s", "ref noise");
    fputc('\n', f);
    for (int r = 0; r < LT_CHART_ROWS; r++) {
        fprintf(f, "%-6.3f", r / 6.0);
        for (int c = 0; c < LT_CHART_COLS; c++) {
            int k = r * LT_CHART_COLS + c;
            cell_text(b, sizeof b, &d->cells[k], noise ? noise->cells[k].psnr : NAN);
            fprintf(f, " %13s", b);
        }
        cell_text(b, sizeof b, &d->rows[r], noise ? noise->rows[r].psnr : NAN);
        fprintf(f, " %13s", b);
        if (noise) cell_text(b, sizeof b, &noise->rows[r], NAN), fprintf(f, " %13s", b);
        fputc('\n', f);
    }
    fprintf(f, "%-6s", "col");
    for (int c = 0; c < LT_CHART_COLS; c++) {
        cell_text(b, sizeof b, &d->cols[c], noise ? noise->cols[c].psnr : NAN);
        fprintf(f, " %13s", b);
    }
    cell_text(b, sizeof b, &d->all, cap);
    fprintf(f, " %13s", b);
    if (noise) cell_text(b, sizeof b, &noise->all, NAN), fprintf(f, " %13s", b);
    fputc('\n', f);
    if (noise) {
        fprintf(f, "%-6s", "noise");
        for (int c = 0; c < LT_CHART_COLS; c++) cell_text(b, sizeof b, &noise->cols[c], NAN), fprintf(f, " %13s", b);
        fputc('\n', f);
        fprintf(f, "(* at or above the reference's own noise in that cell: not measurably better than shown)\n");
    }
}

void lt_cli_display_json_one(lt_json *j, const char *key, const lt_display_metrics *m)
{
    lt_json_object(j, key);
    lt_json_uint(j, "pixels", m->pixels);
    lt_json_numf(j, "display_psnr", m->psnr, 6);
    lt_json_numf(j, "mean_rel_error", m->mre, 6);
    lt_json_end(j);
}

static void json_list(lt_json *j, const char *key, const lt_display_metrics *m, int n)
{
    lt_json_array(j, key);
    for (int i = 0; i < n; i++) lt_cli_display_json_one(j, NULL, &m[i]);
    lt_json_end(j);
}

void lt_cli_display_json(lt_json *j, const char *key, const lt_cli_display *d)
{
    lt_json_object(j, key);
    lt_json_uint(j, "pixels", d->all.pixels);
    lt_json_numf(j, "display_psnr", d->all.psnr, 6);
    lt_json_numf(j, "mean_rel_error", d->all.mre, 6);
    if (d->grid) {
        json_list(j, "rows", d->rows, LT_CHART_ROWS);
        json_list(j, "cols", d->cols, LT_CHART_COLS);
        json_list(j, "cells", d->cells, LT_CHART_ROWS * LT_CHART_COLS);
    }
    lt_json_end(j);
}

static void html_cell(lt_text *h, const lt_display_metrics *m, double cap, const char *tag)
{
    int capped = lt_cli_display_capped(m->psnr, cap);
    lt_text_printf(h, "<%s%s>%.1f&nbsp;dB<br>%.1f&nbsp;%%%s</%s>", tag, capped ? " class=\"capped\"" : "", m->psnr,
                   100.0 * m->mre, capped ? "&nbsp;*" : "", tag);
}

void lt_cli_display_html(lt_text *h, const char *title, const lt_cli_display *d, const lt_cli_display *noise)
{
    lt_text_printf(h, "<h3>%s</h3>\n", title);
    if (!d->grid) {
        lt_text_printf(h, "<p>Display PSNR %.2f dB, mean relative error %.2f %% (the scene is not the chart: no grid).</p>\n",
                       d->all.psnr, 100.0 * d->all.mre);
        return;
    }
    lt_text_printf(h, "<table>\n<tr><th>s \\ column</th>");
    for (int c = 0; c < LT_CHART_COLS; c++)
        lt_text_printf(h, "<th>%d%s</th>", c, c == 0 ? " dielectric" : c == LT_CHART_COLS - 1 ? " copper" : "");
    lt_text_printf(h, "<th>row</th>%s</tr>\n", noise ? "<th>reference noise</th>" : "");
    for (int r = 0; r < LT_CHART_ROWS; r++) {
        lt_text_printf(h, "<tr><th>%.3f</th>", r / 6.0);
        for (int c = 0; c < LT_CHART_COLS; c++) {
            int k = r * LT_CHART_COLS + c;
            html_cell(h, &d->cells[k], noise ? noise->cells[k].psnr : NAN, "td");
        }
        html_cell(h, &d->rows[r], noise ? noise->rows[r].psnr : NAN, "th");
        if (noise) html_cell(h, &noise->rows[r], NAN, "td");
        lt_text_printf(h, "</tr>\n");
    }
    lt_text_printf(h, "<tr><th>column</th>");
    for (int c = 0; c < LT_CHART_COLS; c++) html_cell(h, &d->cols[c], noise ? noise->cols[c].psnr : NAN, "th");
    html_cell(h, &d->all, noise ? noise->all.psnr : NAN, "th");
    if (noise) html_cell(h, &noise->all, NAN, "td");
    lt_text_printf(h, "</tr>\n");
    if (noise) {
        lt_text_printf(h, "<tr><th>reference noise</th>");
        for (int c = 0; c < LT_CHART_COLS; c++) html_cell(h, &noise->cols[c], NAN, "td");
        lt_text_printf(h, "<td></td><td></td></tr>\n");
    }
    lt_text_printf(h, "</table>\n<p>Display PSNR (8-bit sRGB after the PNG's tone map) and mean relative error per "
                      "sphere, over its covered pixels; rows: roughness s, columns: materials.%s</p>\n",
                   noise ? " *: at or above the reference's own noise in that cell, so not measurably better than "
                           "the noise (shown greyed)." : "");
}
