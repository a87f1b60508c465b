/* render/frame.h: the frame renderer. Plain arrays in (draws with per-vertex normals and a
 * material index, materials, camera, environment assets, tables), a linear float RGBA
 * framebuffer out, plus optional AOVs.
 *
 *   lt_frame *f = lt_frame_create(&(lt_frame_config){.width = 1280, .height = 720, .workers = 2,
 *                                                     .aovs = LT_AOV_DEPTH}, err, sizeof err);
 *   per frame:  lt_frame_render(f, &scene, path, pool);   (path: lt_path_prepare, render/path.h)
 *               lt_frame_rgba(f), lt_frame_aov_*(f), lt_frame_stats_get(f)
 *
 * Per frame: lt_raster_setup (vertex, clip, bin) once, then one pool task per tile: the raster
 * writes a tile-sized visibility buffer (lt_raster_tile_into), and the same task shades it while it
 * is in cache, into a tile-sized colour buffer, then writes the tile into the frame's outputs in
 * their formats (float colour, the 8-bit display buffer, the AOVs asked for). Pixels are shaded
 * once (deferred): grouped by draw
 * (so by material), position and normal interpolated perspective-correctly with (b1, b2) from the
 * world-space vertices, and shaded by the path's kernel; background pixels show the environment (level 0 of
 * the octahedral mirror map, bilinear) along the primary ray of DESIGN.md Conventions.
 *
 * Deterministic: every tile writes only its own pixels and every pixel's value is a function of
 * its inputs alone, so the output bytes are the same for any thread count. The raster is integer
 * and identical on every backend; the si kernels are float SIMD and agree across backends within
 * the tolerance docs/render.md states (FMA and rsqrt differences). No allocation happens inside a
 * frame except when a frame needs more draws than any before it. */
#ifndef LT_RENDER_FRAME_H
#define LT_RENDER_FRAME_H

#include <stdint.h>

#include "platform/threads.h"
#include "raster/raster.h"
#include "render/material.h"
#include "render/path.h"

/* Frame-sized outputs besides the colour. The visibility buffer lives in the tile that shades it;
 * an AOV asks for its frame-sized copy. */
enum { LT_AOV_DEPTH = 1, LT_AOV_NORMAL = 2, LT_AOV_ID = 4, LT_AOV_OVERDRAW = 8,
       LT_AOV_DRAW = 16 /* the draw per pixel: coverage, and the material through the draw */ };

/* The frame's colour buffer. */
enum { LT_COLOR_F32 = 0,  /* linear float RGBA (lt_frame_rgba) */
       LT_COLOR_NONE = 1  /* none: only the display buffer (lt_frame_set_display), if set */ };

typedef struct lt_frame_config {
    int width, height;
    int tile_size; /* 32 or 64 (0: LT_RASTER_DEFAULT_TILE) */
    int workers;   /* threads of the pool that will run frames (0: 1) */
    int aovs;      /* LT_AOV_* */
    int color;     /* LT_COLOR_* */
    int raster_fixed; /* the raster's integer mode (lt_raster_config.fixed, docs/firmware.md) */
} lt_frame_config;

typedef struct lt_render_draw {
    lt_raster_draw raster;   /* positions, indices, model matrix, cull flag */
    const float *normals;    /* 3 * nv object-space normals (need not be unit) */
    uint32_t material;       /* index into the scene's materials */
} lt_render_draw;

typedef struct lt_render_camera {
    lt_raster_camera raster; /* view and projection */
    float eye[3];            /* world position */
    float fov_deg;           /* vertical field of view, for the primary rays */
} lt_render_camera;

typedef struct lt_render_scene {
    const lt_render_draw *draws;
    int ndraws;
    const lt_material *materials;
    int nmaterials;
    lt_render_camera camera;
} lt_render_scene;

typedef struct lt_frame_stats {
    double total_ms;                      /* wall time of lt_frame_render */
    double vertex_ms, bin_ms;             /* wall (lt_raster_setup) */
    double raster_ms, background_ms, shade_ms; /* summed over workers, divided by the worker count;
                                                  shade: the covered pixels (runs, attributes, AOVs) */
    double output_ms;                     /* the tiles into the frame's outputs (colour, display, AOVs), likewise */
    uint64_t shaded, background;          /* pixels */
    uint64_t triangles;                   /* submitted */
    uint64_t fragments;                   /* passing coverage */
} lt_frame_stats;

typedef struct lt_frame lt_frame;

/* The frame-sized memory of a frame of this config (colour and the AOVs asked for; not the
 * per-tile buffers, nor the per-frame triangle storage, which grows with the scene), and the
 * cap lt_frame_create checks it against before allocating anything: 4 GiB (1 GiB where size_t is
 * 32 bits). Returns SIZE_MAX when it does not fit in a size_t. */
#define LT_FRAME_MAX_BYTES (sizeof(size_t) > 4 ? (size_t)4 << 30 : (size_t)1 << 30)
size_t lt_frame_bytes(const lt_frame_config *cfg);

lt_frame *lt_frame_create(const lt_frame_config *cfg, char *err, unsigned long errn);
void lt_frame_destroy(lt_frame *f);
/* Renders one frame. Returns 0, or -1 with why (bad input, out of memory for the raster). A
 * progress callback, when set, is called from worker 0 with the fraction of tiles done. */
int lt_frame_render(lt_frame *f, const lt_render_scene *sc, const lt_path *path, lt_pool *pool, char *err,
                    unsigned long errn);
void lt_frame_set_progress(lt_frame *f, void (*fn)(void *ctx, double done), void *ctx);
/* From the next frame on, each tile also writes its pixels as 8-bit sRGB RGBA (alpha 255) through
 * the tone map at `exposure` stops (render/tonemap.h, exact), while they are in cache: what a PNG
 * or a display takes, without a pass over the float framebuffer afterwards. Returns 0 or -1. */
int lt_frame_set_display(lt_frame *f, double exposure, char *err, unsigned long errn);
const uint8_t *lt_frame_srgb8(const lt_frame *f); /* width * height * 4 bytes, or NULL */

/* The outputs, each NULL unless the config asked for it. */
const float *lt_frame_rgba(const lt_frame *f);     /* LT_COLOR_F32: width * height * 4 floats, row 0 at the top */
const float *lt_frame_depth(const lt_frame *f);    /* LT_AOV_DEPTH: window depth in [0, 1]; 1 on background */
const float *lt_frame_normal(const lt_frame *f);   /* LT_AOV_NORMAL: 3 floats per pixel, world unit normal; 0 on background */
const uint32_t *lt_frame_id(const lt_frame *f);    /* LT_AOV_ID: triangle index, 0xffffffff on background */
const uint32_t *lt_frame_overdraw(const lt_frame *f); /* LT_AOV_OVERDRAW: fragments passing coverage (before depth) */
const uint32_t *lt_frame_draw(const lt_frame *f);  /* LT_AOV_DRAW: draw index per pixel (LT_RASTER_NONE on background) */
lt_frame_stats lt_frame_stats_get(const lt_frame *f);
int lt_frame_width(const lt_frame *f);
/* What the last frame computed, for a program that renders it elsewhere (firmware/gen_frame.c):
 * its raster, and the world-space position and normal of every vertex (6 floats each, draw after
 * draw; *nv their count). */
const lt_raster *lt_frame_raster(const lt_frame *f);
const float *lt_frame_world(const lt_frame *f, size_t *nv);
int lt_frame_height(const lt_frame *f);

#endif
