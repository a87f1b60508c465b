/* render/si_fixed_chart.h: the chart scene of DESIGN.md section 6 (7 x 7 UV spheres, s = row / 6,
 * dielectric -> copper across the columns, camera at (0, 0, 25.5), fov 40) built in core code, so
 * core-only programs (tests/core/test_si_fixed.c, bench/cross_render.c under qemu) render it with
 * no io/ layer. Same geometry as io/'s built-in chart; the vertices are computed in double and
 * rounded to float, so they are the same bits on every target. */
#ifndef LT_RENDER_SI_FIXED_CHART_H
#define LT_RENDER_SI_FIXED_CHART_H

#include "render/frame.h"

typedef struct lt_sifx_chart {
    float *pos, *nrm;
    uint32_t *idx;
    uint32_t nv, nt;
    lt_material mats[49];
    lt_render_draw draws[49];
    lt_render_scene scene;
} lt_sifx_chart;

/* segments: even, 4..512 (the chart's default is 32). Returns 0 or -1 (memory / bad value). */
int lt_sifx_chart_make(lt_sifx_chart *c, int segments, int width, int height);
void lt_sifx_chart_free(lt_sifx_chart *c);

#endif
