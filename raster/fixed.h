/* raster/fixed.h: the integer rasterizer (the raster's fixed mode, lt_raster_config.fixed), for
 * targets without a floating-point unit and for the host renders that must match them bit for bit
 * (docs/firmware.md). Every step after the vertex snap is integer: edge functions with the
 * top-left fill rule on 1/16-pixel coordinates (the coverage of the float raster, raster.c), an
 * integer depth per fragment, and perspective-correct barycentrics in Q0.30.
 *
 * Input per vertex (lt_rfx_vert): window position in subpixels, window depth in units of 2^-30,
 * and 1/w scaled by LT_RFX_IW_ONE. raster.c makes them from clip coordinates on the host
 * (lt_raster_fixed_verts); a firmware reads them from flash (firmware/). A vertex the fixed mode
 * cannot take (it would need clipping, or lies outside the +-LT_RFX_COORD_MAX band) has
 * x == LT_RFX_INVALID, and every triangle using it is dropped: the fixed mode does not clip.
 *
 * Per pixel of a covered triangle with edge functions e_k >= 0 (e_k opposite vertex k, summing
 * to the doubled area A > 0):
 *   depth = (e0 z0 + e1 z1 + e2 z2 + A / 2) / A                   (floor division, int64)
 *   b_k   = e_k iw_k / (e0 iw0 + e1 iw1 + e2 iw2), in Q0.30, rounded, then rounded to 24
 *           significant bits (ties to even) so that a float holds it exactly: the host's
 *           visibility buffer keeps b1, b2 as floats and the si-fixed path reads them back to the
 *           same Q0.30 integers the firmware uses. */
#ifndef LT_RASTER_FIXED_H
#define LT_RASTER_FIXED_H

#include <stddef.h>
#include <stdint.h>

#define LT_RFX_IW_ONE 67108864     /* 2^26: iw = round(2^26 / w), so w >= 1/16 keeps iw <= 2^30 */
#define LT_RFX_COORD_MAX 16383     /* |x|, |y| in subpixels (+-1023 px): the int64 products fit */
#define LT_RFX_MAX_SIZE 1024       /* the largest viewport side of the fixed mode */
#define LT_RFX_INVALID INT32_MIN   /* x of a vertex the fixed mode drops */

typedef struct lt_rfx_vert {
    int32_t x, y; /* window position, 1/16 pixel; pixel (px, py) has its centre at 16 px + 8 */
    int32_t z;    /* window depth, 0 .. 2^30 */
    int32_t iw;   /* LT_RFX_IW_ONE / w, 1 .. 2^30 */
} lt_rfx_vert;

typedef struct lt_rfx_count {
    uint64_t fragments;  /* pixels passing coverage */
    uint64_t dropped;    /* a vertex index out of range, or an LT_RFX_INVALID vertex */
    uint64_t culled, degenerate;
} lt_rfx_count;

/* Rasters triangles t of one draw (indices idx[3t..3t+2] into v[0..nv)) into the rectangle
 * [x0, x1) x [y0, y1) of the frame: buffers hold pixel (x, y) at [(y - y0) * stride + x - x0].
 * A fragment whose depth is less than depth[] replaces depth, draw and tri there (the first
 * triangle wins a tie, so the order of draws and triangles is the order of submission). cull:
 * drop back faces (counter-clockwise in NDC is front, as the float raster). c may be NULL. */
void lt_rfx_draw(const lt_rfx_vert *v, uint32_t nv, const uint32_t *idx, uint32_t nt, int cull, uint32_t draw,
                 int x0, int y0, int x1, int y1, size_t stride, uint32_t *depth, uint32_t *dbuf, uint32_t *tbuf,
                 lt_rfx_count *c);

/* The perspective-correct barycentrics (b1, b2) in Q0.30 of pixel (px, py) in the triangle
 * (a, b, c) (b1 belongs to b, b2 to c), the pixel being covered by it (else 0, 0). */
void lt_rfx_bary(const lt_rfx_vert *a, const lt_rfx_vert *b, const lt_rfx_vert *c, int px, int py, int32_t out[2]);

/* Round a Q0.30 value in [0, 2^30] to 24 significant bits, ties to even: the value a float holds. */
int32_t lt_rfx_round24(int32_t q);

#endif
