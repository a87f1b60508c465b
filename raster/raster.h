/* raster/raster.h: the tile-based rasterizer. Setup once per frame, then raster tile by tile.
 *
 *   lt_raster *r = lt_raster_create(&(lt_raster_config){.width = 1280, .height = 720});
 *   per frame:
 *     lt_raster_setup(r, &cam, draws, ndraws, pool);   // vertex, clip, snap, bin
 *     lt_raster_run(r, pool);                          // or, per pool task:
 *         lt_raster_tile(r, tile, worker);  then shade the tile's pixels of lt_raster_vis_get(r)
 *
 * Conventions (docs/raster.md has the derivations):
 *  - Matrices are float[16], column-major: m[col * 4 + row], so a translation sits in m[12..14].
 *    clip = proj * view * model * (x, y, z, 1). The projection is OpenGL style: z_ndc in [-1, 1],
 *    visible where -w <= z <= w, front faces counter-clockwise in NDC.
 *  - Window: pixel (x, y) has its centre at (x + 0.5, y + 0.5); row 0 is the top (+y NDC up).
 *  - Vertices snap to 1/16 pixel (LT_RASTER_SUBPIXEL_BITS); coverage is exact integer edge
 *    functions with the top-left fill rule, so the visibility buffer is bit-identical for every
 *    SIMD backend, tile size, thread count and architecture.
 *  - Depth: uint32 window depth in units of 2^-30 (0 = near plane, 2^30 = far plane), an exact
 *    integer plane per triangle, tested "less than". Empty pixels hold LT_RASTER_DEPTH_CLEAR.
 *  - Barycentrics are perspective-correct and refer to the draw's original triangle
 *    (b0 = 1 - b1 - b2 belongs to indices[3t], b1 to indices[3t+1], b2 to indices[3t+2]),
 *    also for triangles clipped at the near plane or the guard band.
 *  - No allocation inside per-frame loops: buffers grow in lt_raster_setup when a frame needs
 *    more than any before it, and are reused afterwards. */
#ifndef LT_RASTER_RASTER_H
#define LT_RASTER_RASTER_H

#include <stdint.h>

#include "platform/threads.h"
#include "raster/fixed.h"

#define LT_RASTER_SUBPIXEL_BITS 4
#define LT_RASTER_NONE 0xffffffffu           /* draw/tri of an empty pixel */
#define LT_RASTER_DEPTH_ONE (1u << 30)       /* window depth 1.0 (far plane) */
#define LT_RASTER_DEPTH_CLEAR 0xffffffffu    /* depth of an empty pixel */
#define LT_RASTER_MAX_SIZE 16384             /* largest viewport side */

typedef struct lt_raster_config {
    int width, height;
    int tile_size; /* 32 or 64; 0 = LT_RASTER_DEFAULT_TILE */
    int workers;   /* how many threads may call lt_raster_tile at once (worker < workers); 0 = 1 */
    int overdraw;  /* also fill vis.overdraw: fragments passing coverage, before the depth test */
    int tile_only; /* no frame-sized visibility buffer: tiles are only rastered with lt_raster_tile_into
                      (lt_raster_vis_get then holds NULL arrays) */
    int fixed;     /* the integer raster of raster/fixed.h after the vertex snap: no clipping (a
                      triangle needing it is dropped, counted as clipped), sides up to
                      LT_RFX_MAX_SIZE, no overdraw; the draws' indices must then stay valid until
                      the frame's tiles are rastered (docs/firmware.md) */
} lt_raster_config;
#define LT_RASTER_DEFAULT_TILE 32 /* measured ~6% faster than 64 on the chart (docs/render.md) */

typedef struct lt_raster_draw {
    const float *positions;   /* 3 * nv floats, object space */
    const uint32_t *indices;  /* 3 * nt, counter-clockwise front faces */
    uint32_t nv, nt;
    float model[16];          /* column-major object -> world */
    int cull_back;            /* drop back-facing triangles */
} lt_raster_draw;

typedef struct lt_raster_camera {
    float view[16]; /* column-major world -> camera (right-handed, camera looks down -z) */
    float proj[16]; /* column-major camera -> clip, OpenGL depth range */
} lt_raster_camera;

/* The visibility buffer: width * height pixels each, row-major, row 0 at the top. */
typedef struct lt_raster_vis {
    int width, height;
    uint32_t *draw;     /* index into the draws of lt_raster_setup, or LT_RASTER_NONE */
    uint32_t *tri;      /* triangle index within that draw, or LT_RASTER_NONE */
    float *b1, *b2;     /* perspective-correct barycentrics; 0 on empty pixels */
    uint32_t *depth;    /* 0 .. LT_RASTER_DEPTH_ONE, or LT_RASTER_DEPTH_CLEAR */
    uint32_t *overdraw; /* NULL unless config.overdraw */
} lt_raster_vis;

typedef struct lt_raster_stats {
    uint64_t tris_in;       /* triangles submitted */
    uint64_t bad_index;     /* dropped: an index >= nv */
    uint64_t nonfinite;     /* dropped: a NaN or Inf clip coordinate */
    uint64_t outside;       /* dropped: wholly outside one frustum plane */
    uint64_t clipped;       /* needed near/far/guard-band clipping */
    uint64_t culled;        /* back-facing, dropped */
    uint64_t degenerate;    /* zero area after snapping */
    uint64_t no_pixel;      /* covers no pixel centre's bounding box */
    uint64_t setup_tris;    /* triangles binned (after clipping) */
    uint64_t bin_entries;   /* (triangle, tile) pairs */
    uint64_t fragments;     /* pixels passing coverage (summed over tiles rastered) */
    double vertex_ms, bin_ms, raster_ms; /* last lt_raster_setup / lt_raster_run */
} lt_raster_stats;

typedef struct lt_raster lt_raster;

/* NULL when the config is invalid (size outside 1..LT_RASTER_MAX_SIZE, tile not 32/64) or out of
 * memory; err (may be NULL) gets why. */
lt_raster *lt_raster_create(const lt_raster_config *cfg, char *err, unsigned long errn);
void lt_raster_destroy(lt_raster *r);

/* Vertex transform, clipping, snapping and binning. pool may be NULL (runs on this thread).
 * draws[i].positions and .indices must stay valid during the call only. Picks the SIMD kernel
 * from lt_simd_active() for the tiles of this frame. Returns 0, or -1 when memory for the frame
 * cannot be had (the frame then rasters as empty). */
int lt_raster_setup(lt_raster *r, const lt_raster_camera *cam, const lt_raster_draw *draws, int ndraws,
                    lt_pool *pool);

/* Per-vertex work of the caller's own (a renderer's world-space transform) run inside the vertex
 * pass of every following lt_raster_setup, so that a frame pays one fork/join for both:
 * fn(ctx, piece, npieces) once for each piece, on whichever worker runs that piece of the
 * vertices. fn NULL removes it. */
typedef void (*lt_raster_vertex_fn)(void *ctx, int piece, int npieces);
void lt_raster_set_vertex_hook(lt_raster *r, lt_raster_vertex_fn fn, void *ctx);

int lt_raster_tile_size(const lt_raster *r);
int lt_raster_tile_count(const lt_raster *r);
/* The pixel rectangle [x0, x1) x [y0, y1) of a tile (tiles are row-major). */
void lt_raster_tile_rect(const lt_raster *r, int tile, int *x0, int *y0, int *x1, int *y1);

/* A visibility buffer to raster a tile into: each array points at the tile's pixel (x0, y0), and
 * pixel (x0 + i, y0 + j) sits at [j * stride + i]. overdraw may be NULL (it is only written when
 * config.overdraw is set).
 *
 * With cov set, the covered pixels also come out left-packed, in row order, as tile pixel
 * indices j * stride + i in cov (room for the tile's pixels plus 8), *ncov their count and *one
 * their common draw (LT_RASTER_NONE when several, or none): a renderer's list of the pixels to
 * shade, made while the resolve has them in registers. */
typedef struct lt_raster_view {
    uint32_t *draw, *tri;
    float *b1, *b2;
    uint32_t *depth, *overdraw;
    int stride;
    int32_t *cov;
    int *ncov;
    uint32_t *one;
} lt_raster_view;

/* Rasterizes one tile into the frame's visibility buffer: safe to call concurrently for different
 * tiles with different worker indices in 0..workers-1, after lt_raster_setup has returned. */
void lt_raster_tile(lt_raster *r, int tile, int worker);
/* The same into any buffer, for example one of tile size that the caller shades while it is in
 * cache (the values are the same bits as lt_raster_tile's). */
void lt_raster_tile_into(lt_raster *r, int tile, int worker, const lt_raster_view *out);
/* Every tile on the pool (NULL: this thread). Sets stats.raster_ms. A pool with more threads than
 * config.workers has scratch slots for runs on this thread instead. */
void lt_raster_run(lt_raster *r, lt_pool *pool);

const lt_raster_vis *lt_raster_vis_get(const lt_raster *r);
/* Fixed mode: the snapped integer vertices of the last lt_raster_setup, draw after draw (what a
 * firmware reads from flash to raster the same frame); *n their count. NULL otherwise. */
const lt_rfx_vert *lt_raster_fixed_verts(const lt_raster *r, size_t *n);
lt_raster_stats lt_raster_stats_get(const lt_raster *r);

/* Matrix helpers, column-major. */
void lt_raster_mat_identity(float m[16]);
void lt_raster_mat_mul(float out[16], const float a[16], const float b[16]); /* a * b */
/* OpenGL gluPerspective: fovy in degrees. */
void lt_raster_mat_perspective(float m[16], double fovy_deg, double aspect, double znear, double zfar);
/* World -> camera for an eye looking at target; the camera looks down its -z with +y up. */
void lt_raster_mat_look_at(float m[16], const float eye[3], const float target[3], const float up[3]);
/* Uniform scale s then translation t. */
void lt_raster_mat_translate_scale(float m[16], float tx, float ty, float tz, float s);

#endif
