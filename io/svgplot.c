/* io/svgplot.c: SVG plots by hand: it is only text, and a library would be heavier than this. */
#include "io/svgplot.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "io/atomic.h"
#include "platform/mem.h"

typedef struct { char *b; size_t n, len; int over; } sbuf;

static void out(sbuf *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void out(sbuf *s, const char *fmt, ...)
{
    if (s->over) return;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(s->b + s->len, s->n - s->len, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= s->n - s->len) s->over = 1;
    else s->len += (size_t)k;
}

static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                      "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

static void esc(sbuf *s, const char *t)
{
    for (; t && *t; t++) {
        if (*t == '<') out(s, "&lt;");
        else if (*t == '>') out(s, "&gt;");
        else if (*t == '&') out(s, "&amp;");
        else if (*t == '"') out(s, "&quot;");
        else out(s, "%c", *t);
    }
}

typedef struct { double x0, x1, y0, y1; int L, R, T, B, W, H, logx; double cap; } frame;

static double nice_step(double range, int target)
{
    double raw = range / (target < 2 ? 2 : target), mag = pow(10, floor(log10(raw))), n = raw / mag;
    return (n < 1.5 ? 1 : n < 3 ? 2 : n < 7 ? 5 : 10) * mag;
}

int lt_svg_nice_ticks(double lo, double hi, int target, double *ticks, int max, double *step)
{
    if (!isfinite(lo) || !isfinite(hi) || hi < lo) return 0;
    if (hi == lo) lo -= 0.5, hi += 0.5;
    double st = nice_step(hi - lo, target);
    *step = st;
    /* ticks as integer multiples k * st (no accumulated sums), within a hair of the ends */
    double k0 = ceil(lo / st - 1e-9), k1 = floor(hi / st + 1e-9);
    int n = 0;
    for (double k = k0; k <= k1 && n < max; k++) {
        double t = k * st;
        ticks[n++] = fabs(t) < st * 1e-9 ? 0.0 : t;
    }
    return n;
}

/* Widens [*lo, *hi] to the enclosing multiples of its nice step, so the ends carry ticks. */
static void nice_bounds(double *lo, double *hi, int target)
{
    double st = nice_step(*hi - *lo, target);
    *lo = floor(*lo / st + 1e-9) * st;
    *hi = ceil(*hi / st - 1e-9) * st;
}

static double fx(const frame *f, double x)
{
    double a = f->logx ? log10(x) : x, a0 = f->logx ? log10(f->x0) : f->x0, a1 = f->logx ? log10(f->x1) : f->x1;
    return f->L + (a - a0) / (a1 - a0) * (f->W - f->L - f->R);
}
static double fy(const frame *f, double y) { return f->H - f->B - (y - f->y0) / (f->y1 - f->y0) * (f->H - f->T - f->B); }

static int usable(const frame *f, double x, double y) { return isfinite(x) && isfinite(y) && (!f->logx || x > 0); }

static void bounds(const lt_svg_plot *p, frame *f)
{
    f->x0 = f->y0 = INFINITY;
    f->x1 = f->y1 = -INFINITY;
    for (int s = 0; s < p->nseries; s++)
        for (int i = 0; i < p->series[s].n; i++) {
            double x = p->series[s].x[i], y = p->series[s].y[i];
            if (!usable(f, x, y)) continue;
            if (y > f->cap) y = f->cap;
            f->x0 = fmin(f->x0, x), f->x1 = fmax(f->x1, x), f->y0 = fmin(f->y0, y), f->y1 = fmax(f->y1, y);
        }
    if (!isfinite(f->x0)) f->x0 = f->logx ? 1 : 0, f->x1 = f->logx ? 10 : 1, f->y0 = 0, f->y1 = 1;
    if (f->logx) {
        f->x0 = pow(10, floor(log10(f->x0)));
        f->x1 = pow(10, ceil(log10(f->x1)));
        if (f->x1 <= f->x0) f->x1 = f->x0 * 10;
    } else {
        double dx = f->x1 - f->x0;
        if (dx <= 0) dx = fabs(f->x0) + 1;
        f->x0 -= 0.05 * dx, f->x1 += 0.05 * dx;
        nice_bounds(&f->x0, &f->x1, 5);
    }
    if (isfinite(f->cap) && f->cap > f->y1) f->y1 = f->cap; /* the noise line stays in view */
    double dy = f->y1 - f->y0;
    if (dy <= 0) dy = fabs(f->y0) + 1;
    f->y0 -= 0.04 * dy, f->y1 += 0.04 * dy;
    nice_bounds(&f->y0, &f->y1, 6);
}

static void axes(sbuf *s, const lt_svg_plot *p, const frame *f)
{
    out(s, "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"#333\"/>\n", f->L, f->T,
        f->W - f->L - f->R, f->H - f->T - f->B);
    double t[64], st;
    int nt = lt_svg_nice_ticks(f->y0, f->y1, 6, t, 64, &st);
    for (int i = 0; i < nt; i++) {
        double py = fy(f, t[i]);
        out(s, "<line x1=\"%d\" x2=\"%d\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>", f->L, f->W - f->R, py, py);
        out(s, "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\" font-size=\"12\">%g</text>\n", f->L - 5, py + 4, t[i]);
    }
    if (f->logx) {
        for (double x = f->x0; x <= f->x1 * 1.0001; x *= 10) {
            double px = fx(f, x);
            out(s, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%d\" y2=\"%d\" stroke=\"#ddd\"/>", px, px, f->T, f->H - f->B);
            out(s, "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\" font-size=\"11\">%g</text>\n", px, f->H - f->B + 15, x);
        }
    } else {
        nt = lt_svg_nice_ticks(f->x0, f->x1, 5, t, 64, &st);
        for (int i = 0; i < nt; i++) {
            double px = fx(f, t[i]);
            out(s, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%d\" y2=\"%d\" stroke=\"#ddd\"/>", px, px, f->T, f->H - f->B);
            out(s, "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\" font-size=\"12\">%g</text>\n", px, f->H - f->B + 15, t[i]);
        }
    }
    if (p->has_cap && isfinite(p->y_cap)) {
        double py = fy(f, p->y_cap);
        out(s, "<line x1=\"%d\" x2=\"%d\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" stroke-dasharray=\"6,4\"/>", f->L,
            f->W - f->R, py, py);
        out(s, "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\" font-size=\"11\" fill=\"#555\">", f->W - f->R - 4, py - 4);
        esc(s, p->cap_label);
        out(s, " %.1f</text>\n", p->y_cap);
    }
    out(s, "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\" font-size=\"13\">", (f->L + f->W - f->R) / 2, f->H - 8);
    esc(s, p->xlabel);
    out(s, "</text>\n<text transform=\"translate(14,%d) rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">",
        (f->T + f->H - f->B) / 2);
    esc(s, p->ylabel);
    out(s, "</text>\n<text x=\"%d\" y=\"18\" text-anchor=\"middle\" font-size=\"15\">", f->W / 2);
    esc(s, p->title);
    out(s, "</text>\n");
}

static void series(sbuf *s, const lt_svg_plot *p, const lt_svg_series *se, const frame *f, int k)
{
    const char *c = colours[k % 10];
    if (se->lines) {
        out(s, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\" points=\"", c);
        for (int i = 0; i < se->n; i++)
            if (usable(f, se->x[i], se->y[i])) out(s, "%.1f,%.1f ", fx(f, se->x[i]), fy(f, fmin(se->y[i], f->cap)));
        out(s, "\"/>\n");
    }
    for (int i = 0; i < se->n; i++) {
        if (!usable(f, se->x[i], se->y[i])) continue;
        int over = se->y[i] > f->cap; /* within the reference's noise: drawn on the cap, hollow */
        double px = fx(f, se->x[i]), py = fy(f, over ? f->cap : se->y[i]);
        if (over)
            out(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"white\" stroke=\"%s\" stroke-width=\"1.5\"><title>",
                px, py, c);
        else
            out(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3.5\" fill=\"%s\"><title>", px, py, c);
        esc(s, se->name);
        if (se->labels && se->labels[i]) out(s, " "), esc(s, se->labels[i]);
        out(s, ": %.4g, %.4g", se->x[i], se->y[i]);
        if (over) out(s, " (at or above "), esc(s, p->cap_label), out(s, ")");
        out(s, "</title></circle>");
        if (se->labels && se->labels[i]) {
            out(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" fill=\"%s\">", px + 5, py - 4, c);
            esc(s, se->labels[i]);
            out(s, "</text>");
        }
        out(s, "\n");
    }
    int ly = f->T + 14 + 16 * k;
    out(s, "<rect x=\"%d\" y=\"%d\" width=\"10\" height=\"10\" fill=\"%s\"/><text x=\"%d\" y=\"%d\" font-size=\"12\">",
        f->W - f->R + 10, ly - 9, c, f->W - f->R + 25, ly);
    esc(s, se->name);
    out(s, "</text>\n");
}

long lt_svg_render(const lt_svg_plot *p, char *buf, size_t n)
{
    sbuf s = {buf, n, 0, 0};
    frame f = {0};
    f.W = p->width > 0 ? p->width : 720;
    f.H = p->height > 0 ? p->height : 460;
    f.L = 64, f.R = 150, f.T = 30, f.B = 44, f.logx = p->log_x;
    f.cap = p->has_cap && isfinite(p->y_cap) ? p->y_cap : INFINITY;
    bounds(p, &f);
    out(&s, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
            "font-family=\"sans-serif\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
        f.W, f.H, f.W, f.H);
    axes(&s, p, &f);
    for (int k = 0; k < p->nseries && k < LT_SVG_MAX_SERIES; k++) series(&s, p, &p->series[k], &f, k);
    out(&s, "</svg>\n");
    return s.over ? -1 : (long)s.len;
}

int lt_svg_write(const char *path, const lt_svg_plot *p, char *err, size_t errn)
{
    size_t cap = 1 << 16;
    for (int k = 0; k < p->nseries; k++) cap += (size_t)p->series[k].n * 512;
    char *buf = lt_malloc(cap);
    if (!buf) {
        snprintf(err, errn, "%s: out of memory", path);
        return -1;
    }
    long len = lt_svg_render(p, buf, cap);
    int rc = len < 0 ? -1 : lt_io_atomic_write_file(path, buf, (size_t)len, err, errn);
    if (len < 0) snprintf(err, errn, "%s: plot too large", path);
    lt_free(buf);
    return rc;
}
