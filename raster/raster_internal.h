/* raster/raster_internal.h: what setup hands the per-tile kernel. Not for users of raster/. */
#ifndef LT_RASTER_INTERNAL_H
#define LT_RASTER_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

/* Snapped window coordinates stay within +-2^30 subpixels (2^26 px): the 64-bit budget of
 * docs/raster.md. Clip-space guard planes sit at +-2^25 px from the viewport centre. */
#define LT_RS_SUB 16
#define LT_RS_HALF 8
#define LT_RS_COORD_MAX ((int64_t)1 << 30)
#define LT_RS_GUARD_PX 33554432.0 /* 2^25 */
/* An edge takes the 32-bit SIMD path when |dx| and |dy| are below this (subpixels): within a
 * 64x64 rectangle a partial edge's values then stay below 2^29. */
#define LT_RS_EDGE32 ((int64_t)1 << 22)
#define LT_RS_BLOCK 8
#define LT_RS_REF_CHUNK_SHIFT 24
#define LT_RS_REF_INDEX_MASK 0xffffffu

enum {
    LT_RS_BIG = 1,   /* an edge too long for the 32-bit lanes: the exact 64-bit loop */
    LT_RS_SMALL = 2, /* the whole bounding box is at most 16x16 pixels and lies in one tile */
};

/* One triangle ready to raster, in canonical vertex order (sorted by (y, x), then oriented so
 * that the interior has every edge function >= 0): the same for any input vertex order. */
typedef struct lt_rs_tri {
    /* Edge k: E'(px, py) = c[k] + dx[k] * (py - oy) - dy[k] * (px - ox) >= 0 means covered;
     * the fill rule's bias and the 1/16 scaling are folded into c. */
    int64_t c[3];
    int32_t dx[3], dy[3];
    int32_t ox, oy;                 /* anchor pixel: the bounding box minimum */
    int32_t minx, miny, maxx, maxy; /* pixels whose centre may be covered, clamped to the viewport */
    /* Depth: Z(px, py) = za + zx * (px - ox) + zy * (py - oy), exact modulo 2^32. */
    int64_t za, zx, zy;
    /* Perspective-correct barycentrics: n(px, py) = n_o + n_u * (px - ox) + n_v * (py - oy) for
     * n1, n2 and nw; b1 = n1 / nw, b2 = n2 / nw. */
    float n1[3], n2[3], nw[3];
    uint32_t draw, tri;
    uint32_t flags;
} lt_rs_tri;

/* One tile's work for the kernel. */
typedef struct lt_rs_job {
    int T;                 /* tile size: 32 or 64 */
    int tx, ty;            /* tile origin in pixels */
    const lt_rs_tri *const *tris;
    const uint32_t *refs;  /* ref of each tri, stored in the ref buffer */
    int ntris;
    int32_t *depth;        /* T*T, row stride T */
    uint32_t *ref;         /* T*T */
    uint32_t *overdraw;    /* T*T or NULL */
    uint64_t fragments;    /* out */
} lt_rs_job;

/* One tile's resolve into the frame's visibility buffer (row stride W). */
typedef struct lt_rs_resolve_job {
    int T, x0, y0, x1, y1;
    const uint32_t *ref;              /* T*T tile buffers */
    const int32_t *depth;
    const lt_rs_tri *const *chunk_tris; /* tris of each chunk, indexed by ref >> LT_RS_REF_CHUNK_SHIFT */
    uint32_t *draw, *tri, *vdepth;    /* at the tile origin */
    float *b1, *b2;
    size_t W;
} lt_rs_resolve_job;

typedef void (*lt_rs_kernel_fn)(lt_rs_job *job);
typedef void (*lt_rs_resolve_fn)(const lt_rs_resolve_job *job);
void lt_rs_resolve_scalar(const lt_rs_resolve_job *job);
void lt_rs_resolve_sse2(const lt_rs_resolve_job *job);
void lt_rs_resolve_avx2(const lt_rs_resolve_job *job);
void lt_rs_resolve_neon(const lt_rs_resolve_job *job);
void lt_rs_kernel_scalar(lt_rs_job *job);
void lt_rs_kernel_sse2(lt_rs_job *job);
void lt_rs_kernel_avx2(lt_rs_job *job);
void lt_rs_kernel_neon(lt_rs_job *job);

#endif
