/* render/chart_scene.h: the chart (render/chart.h) as a ready lt_render_scene in core code, so
 * core-only programs (tests/core/test_si_fixed.c, bench/cross_render.c under qemu) render it
 * with no io/ layer. The same bits as io's built-in chart. */
#ifndef LT_RENDER_CHART_SCENE_H
#define LT_RENDER_CHART_SCENE_H

#include "render/chart.h"
#include "render/frame.h"

typedef struct lt_chart_scene {
    float *pos, *nrm;
    uint32_t *idx;
    uint32_t nv, nt;
    lt_material mats[49];
    lt_render_draw draws[49];
    lt_render_scene scene;
} lt_chart_scene;

/* segments: even, 4..512 (the chart's default is LT_CHART_SEGMENTS). Returns 0 or -1 (memory / bad value). */
int lt_chart_scene_make(lt_chart_scene *c, int segments, int width, int height);
void lt_chart_scene_free(lt_chart_scene *c);

#endif
