/* render/chart.h: the chart of DESIGN.md section 6, defined once for every user (io's built-in
 * scene, the core-only programs, the raster bench): 7 x 7 unit UV spheres 2.5 apart in z = 0, row
 * 0 at the top, roughness s = row / 6, dielectric -> copper across the columns; the camera at
 * (0, 0, 25.5) looking at the origin, fov 40, 1280 x 720.
 *
 * The sphere is computed in double with platform/dmath.h and rounded to float, so its vertices
 * are the same bits on every target (libm's sinf/cosf differ between them). */
#ifndef LT_RENDER_CHART_H
#define LT_RENDER_CHART_H

#include <stdint.h>

#include "render/material.h"

#define LT_CHART_ROWS 7
#define LT_CHART_COLS 7
#define LT_CHART_SPACING 2.5
#define LT_CHART_SEGMENTS 32   /* sphere segments around (rings: half as many) */
#define LT_CHART_EYE_Z 25.5f
#define LT_CHART_FOV_DEG 40.0
#define LT_CHART_ZNEAR 0.1
#define LT_CHART_ZFAR 100.0
#define LT_CHART_WIDTH 1280
#define LT_CHART_HEIGHT 720

/* The material of a cell. */
void lt_chart_material(int row, int col, lt_material *m);
/* The centre of a cell's sphere (radius 1). */
void lt_chart_centre(int row, int col, float c[3]);

/* The UV sphere of `segments` (even, 4..4096): (segments/2 + 1)(segments + 1) vertices and
 * segments (segments - 2) triangles, counter-clockwise seen from outside, one triangle per
 * segment at the poles. Fills pos and nrm (3 floats per vertex), uv (2, may be NULL) and idx (3
 * per triangle); returns the triangle count, or -1 for a bad segment count. */
int lt_chart_sphere(int segments, float *pos, float *nrm, float *uv, uint32_t *idx);
uint32_t lt_chart_sphere_nv(int segments);
uint32_t lt_chart_sphere_nt(int segments);

#endif
