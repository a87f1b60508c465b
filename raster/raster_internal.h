/* raster/raster_internal.h: what setup hands the per-tile kernel. Not for users of raster/. */
#ifndef LT_RASTER_INTERNAL_H
#define LT_RASTER_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "raster/raster.h" /* LT_RASTER_DEPTH_ONE */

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

/* The two double helpers of setup, shared by raster.c and setup.simd.c so that both run the same
 * operations. lt_rs_clampd(v, lo, hi) = v < lo ? lo : v > hi ? hi : v (NaN passes through). */
static inline double lt_rs_clampd(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

/* Round half to even, as nearbyint() in the default mode but without its floating-point
 * environment save/restore: adding and subtracting 1.5 * 2^52 leaves the nearest integer in
 * IEEE double arithmetic (SSE2 on x86 including i386, VFP/NEON scalar on ARM). Larger values are
 * clamped plane values, already integral or garbage anyway; truncation keeps them deterministic. */
static inline int64_t lt_rs_round_even(double v)
{
    const double magic = 6755399441055744.0;
    if (v > -2251799813685248.0 && v < 2251799813685248.0) {
        double t = v + magic; /* C without -ffast-math never reassociates this away */
        return (int64_t)(t - magic);
    }
    return (int64_t)v;
}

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

/* One tile's resolve into a visibility buffer (row stride W). */
typedef struct lt_rs_resolve_job {
    int T, x0, y0, x1, y1;
    const uint32_t *ref;              /* T*T tile buffers */
    const int32_t *depth;
    const lt_rs_tri *const *chunk_tris; /* tris of each chunk, indexed by ref >> LT_RS_REF_CHUNK_SHIFT */
    uint32_t *draw, *tri, *vdepth;    /* at the tile origin */
    float *b1, *b2;
    size_t W;
    /* the left-packed covered pixels (lt_raster_view.cov), or cov NULL */
    int32_t *cov;
    int *ncov;      /* out: covered pixels */
    uint32_t *one;  /* out: their common draw, or LT_RASTER_NONE */
} lt_rs_resolve_job;

/* Setup of a batch of LT_RS_BATCH unclipped, front-facing triangles of non-zero area: the
 * integer part (box, pixel box, small flag, canonical order, area, int32 edges) in SIMD lanes,
 * LT_W triangles at a time (setup.simd.c). Inputs and outputs are structures of arrays, lane i
 * = triangle i; lanes past n are padding whose outputs mean nothing. */
#define LT_RS_BATCH 8
typedef struct lt_rs_batch {
    int32_t X[3][LT_RS_BATCH], Y[3][LT_RS_BATCH]; /* in: snapped vertices in input order */
    double z[3][LT_RS_BATCH], iw[3][LT_RS_BATCH]; /* in: their window depth and 1 / w */
    int32_t width, height, tshift;                /* in: viewport and tile shift */
    /* out: pixel box clamped to the viewport; live = the box holds a pixel centre; narrow = the
     * vertex box is under 2^14 subpixels a side, so everything below is exact in int32 (the
     * caller sets up the other lanes in int64) */
    int32_t minx[LT_RS_BATCH], miny[LT_RS_BATCH], maxx[LT_RS_BATCH], maxy[LT_RS_BATCH];
    int32_t live[LT_RS_BATCH], narrow[LT_RS_BATCH], flags[LT_RS_BATCH];
    int32_t s[3][LT_RS_BATCH];   /* input vertex at canonical position j (after orienting) */
    int32_t pos[3][LT_RS_BATCH]; /* canonical position of input vertex i */
    int32_t a2[LT_RS_BATCH];     /* twice the area of the canonical triangle, > 0 */
    int32_t c[3][LT_RS_BATCH], dx[3][LT_RS_BATCH], dy[3][LT_RS_BATCH];
    int32_t e[3][LT_RS_BATCH]; /* edge k at the anchor centre, before bias and scaling */
    int32_t VX[3][LT_RS_BATCH], VY[3][LT_RS_BATCH]; /* the canonical vertices */
    /* out, for the narrow live lanes: the depth plane and the barycentric planes (lt_rs_tri) */
    int64_t za[LT_RS_BATCH], zx[LT_RS_BATCH], zy[LT_RS_BATCH];
    float n1[3][LT_RS_BATCH], n2[3][LT_RS_BATCH], nw[3][LT_RS_BATCH];
    double zo_d[LT_RS_BATCH], za_d[LT_RS_BATCH], zb_d[LT_RS_BATCH]; /* scratch: before rounding */
} lt_rs_batch;
typedef void (*lt_rs_setup_batch_fn)(lt_rs_batch *b);
void lt_rs_setup_batch_scalar(lt_rs_batch *b);
void lt_rs_setup_batch_sse2(lt_rs_batch *b);
void lt_rs_setup_batch_avx2(lt_rs_batch *b);
void lt_rs_setup_batch_neon(lt_rs_batch *b);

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
