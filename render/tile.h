/* render/tile.h: the frame's per-tile helpers, shared by every shading path (render/tile.simd.c,
 * one source per SIMD backend, dispatched on lt_simd_active()): the collection of a tile's
 * covered pixels, the interpolation of a run's world attributes, and the rectangle the
 * background lookup fills (the lookup itself reads an L map: lt_tile_background, render/si.h). */
#ifndef LT_RENDER_TILE_H
#define LT_RENDER_TILE_H

#include <stdint.h>

/* Perspective-correct world attributes of n pixels of one draw: out[k][i] =
 * b0 V[6 i0 + k] + b1 V[6 i1 + k] + b2 V[6 i2 + k] (k < 6: position, normal), with (b1, b2) and the
 * triangle of pixel pix[i] from the visibility buffer arrays, (i0, i1, i2) = indices[3 tri ..],
 * b0 = 1 - b1 - b2; evaluated unfused in this order, so bit-identical on every backend. Writes
 * only slots < n. */
void lt_tile_interp(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2,
                    const uint32_t *indices, const float *V, float *const out[6]);
/* The covered pixels (draw != LT_RASTER_NONE) of [x0, x1) x [y0, y1) in row order, as pixel
 * indices y stride + x, into order (room for the rectangle's area + 16); returns how many. *one is
 * their common draw, or LT_RASTER_NONE when they are several (or none). */
int lt_tile_collect(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order, uint32_t *one);
/* A rectangle of the frame for the background pass: the ray through pixel centre
 * (x + 1/2, y + 1/2) is base + (y + 1/2) ystep + (x + 1/2) step (world, not unit). Frame pixel
 * (x, y) sits at (y - y0) stride + (x - x0) of draw and rgba. */
typedef struct lt_tile_bg {
    int x0, y0, x1, y1;      /* [x0, x1) x [y0, y1), frame pixels */
    int stride;              /* pixels per row of draw and rgba */
    const uint32_t *draw;    /* the visibility buffer's draw per pixel (LT_RASTER_NONE = background), at (x0, y0) */
    float *rgba;             /* the colour, 4 floats per pixel, at (x0, y0) */
    float base[3], ystep[3], step[3];
    int exact;               /* 1: every pixel takes the exact (u, v), no spans (0, the default: spans) */
} lt_tile_bg;

#endif
