/* io/heatmap.c: false-colour error maps with a labelled scale bar. */
#include "io/heatmap.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/png.h"
#include "platform/mem.h"

/* Key points of a perceptually ordered black-purple-orange-yellow ramp (after matplotlib's
 * inferno), interpolated linearly: dark is small error, bright is large. */
static const float ramp[9][3] = {{0.001f, 0.000f, 0.014f}, {0.087f, 0.044f, 0.225f}, {0.258f, 0.039f, 0.406f},
                                 {0.416f, 0.090f, 0.433f}, {0.578f, 0.148f, 0.404f}, {0.735f, 0.216f, 0.330f},
                                 {0.865f, 0.317f, 0.226f}, {0.954f, 0.469f, 0.098f}, {0.988f, 0.998f, 0.645f}};

void lt_io_heat_colour(float t, unsigned char rgb[3])
{
    if (!(t > 0)) t = 0;
    if (t > 1) t = 1;
    float x = t * 8.0f;
    int i = (int)x;
    if (i > 7) i = 7;
    float f = x - (float)i;
    for (int c = 0; c < 3; c++) {
        float v = ramp[i][c] + (ramp[i + 1][c] - ramp[i][c]) * f;
        rgb[c] = (unsigned char)lrintf(v * 255.0f);
    }
}

/* 3x5 glyphs, one row per 3 bits, top row first. */
static const char glyph_chars[] = "0123456789.-+e";
static const unsigned char glyphs[][5] = {
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
    {0, 0, 0, 0, 2}, {0, 0, 7, 0, 0}, {0, 2, 7, 2, 0}, {0, 7, 5, 6, 7}};

static void draw_text(unsigned char *img, int w, int h, int x, int y, const char *s, int scale)
{
    for (; *s; s++, x += 4 * scale) {
        const char *p = strchr(glyph_chars, *s);
        if (!p) continue;
        const unsigned char *g = glyphs[p - glyph_chars];
        for (int gy = 0; gy < 5 * scale; gy++)
            for (int gx = 0; gx < 3 * scale; gx++) {
                if (!((g[gy / scale] >> (2 - gx / scale)) & 1)) continue;
                int px = x + gx, py = y + gy;
                if (px < 0 || py < 0 || px >= w || py >= h) continue;
                memset(img + ((size_t)py * (size_t)w + (size_t)px) * 4, 255, 3);
            }
    }
}

static float to_t(float v, float vmax, int log_scale)
{
    if (!(vmax > 0)) return 0;
    if (!log_scale) return v / vmax;
    float lo = vmax * 1e-4f;
    if (v <= lo) return 0;
    return log10f(v / lo) / 4.0f;
}

int lt_io_write_heatmap_png(const char *path, const float *heat, int w, int h, float vmax, int log_scale,
                            char *err, size_t errn)
{
    size_t n = (size_t)w * (size_t)h;
    if (vmax <= 0)
        for (size_t i = 0; i < n; i++)
            if (heat[i] > vmax) vmax = heat[i];
    /* the 3x5 glyphs scaled to 9x15 pixels from 300 pixels wide up (the report's 480x270 maps):
     * at 100 % zoom 6x10 was hard to read; three labels of up to 9 characters still fit */
    int scale = w >= 300 ? 3 : w >= 160 ? 2 : 1, bar = 10 * scale, text = 7 * scale, pad = 3 * scale;
    int H = h + pad + bar + pad + text + pad;
    unsigned char *img = lt_calloc((size_t)w * (size_t)H, 4);
    if (!img) {
        snprintf(err, errn, "%s: out of memory for a %dx%d heat map", path, w, H);
        return -1;
    }
    for (size_t i = 0; i < (size_t)w * (size_t)H; i++) img[i * 4 + 3] = 255;
    for (size_t i = 0; i < n; i++) lt_io_heat_colour(to_t(heat[i], vmax, log_scale), img + i * 4);
    int margin = w / 20;
    for (int y = h + pad; y < h + pad + bar; y++)
        for (int x = margin; x < w - margin; x++) {
            float t = (float)(x - margin) / (float)(w - 2 * margin - 1);
            lt_io_heat_colour(t, img + ((size_t)y * (size_t)w + (size_t)x) * 4);
        }
    char lab[32];
    int ty = h + pad + bar + pad;
    float mid = log_scale ? vmax * 1e-2f : vmax * 0.5f;
    snprintf(lab, sizeof lab, "%.3g", log_scale ? vmax * 1e-4f : 0.0f);
    draw_text(img, w, H, margin, ty, lab, scale);
    snprintf(lab, sizeof lab, "%.3g", mid);
    draw_text(img, w, H, w / 2 - (int)strlen(lab) * 2 * scale, ty, lab, scale);
    snprintf(lab, sizeof lab, "%.3g", vmax);
    draw_text(img, w, H, w - margin - (int)strlen(lab) * 4 * scale, ty, lab, scale);
    int rc = lt_io_write_png_rgba8(path, w, H, img, 0, err, errn);
    lt_free(img);
    return rc;
}
