/* io/svgplot.h: small line/scatter plots as SVG text, for reports that a person opens in a
 * browser: axes with ticks, optional log10 x axis, several named series, point labels. */
#ifndef LT_IO_SVGPLOT_H
#define LT_IO_SVGPLOT_H

#include <stddef.h>

#define LT_SVG_MAX_SERIES 16

typedef struct lt_svg_series {
    const char *name;
    const double *x, *y;
    const char *const *labels; /* NULL or one per point */
    int n;
    int lines;                 /* join the points in order */
} lt_svg_series;

typedef struct lt_svg_plot {
    const char *title, *xlabel, *ylabel;
    int width, height; /* 0: 720 x 460 */
    int log_x;
    lt_svg_series series[LT_SVG_MAX_SERIES];
    int nseries;
    /* A ceiling on y (has_cap): the reference's own noise. Points above it are drawn on it, hollow,
     * titled "at or above <cap_label>" (the reference cannot tell them from better); the line is
     * drawn dashed and labelled. */
    int has_cap;
    double y_cap;
    const char *cap_label;
} lt_svg_plot;

/* Round-number ticks for [lo, hi]: a step of 1, 2 or 5 times a power of ten, chosen so about
 * `target` (>= 2) steps span the range; writes the multiples of the step within [lo, hi] to
 * ticks (at most max) and the step to *step. Returns the count (0 when lo, hi are not finite or
 * hi < lo; hi == lo is widened by one unit). */
int lt_svg_nice_ticks(double lo, double hi, int target, double *ticks, int max, double *step);

/* Renders into buf (size n). Returns the length, or -1 when it does not fit. Non-finite points
 * are skipped. */
long lt_svg_render(const lt_svg_plot *p, char *buf, size_t n);
/* Renders and writes atomically. Returns 0 or -1 with why in err. */
int lt_svg_write(const char *path, const lt_svg_plot *p, char *err, size_t errn);

#endif
