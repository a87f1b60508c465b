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
} lt_svg_plot;

/* Renders into buf (size n). Returns the length, or -1 when it does not fit. Non-finite points
 * are skipped. */
long lt_svg_render(const lt_svg_plot *p, char *buf, size_t n);
/* Renders and writes atomically. Returns 0 or -1 with why in err. */
int lt_svg_write(const char *path, const lt_svg_plot *p, char *err, size_t errn);

#endif
