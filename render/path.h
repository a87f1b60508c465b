/* render/path.h: the one contract every shading path implements, and the one way to prepare a
 * path. The frame (render/frame.c) calls a path the way llvmpipe's rasterizer calls its fragment
 * shader: it owns the tiles, the visibility buffer, the grouping of covered pixels into runs of
 * one draw (so one material), the AOVs and the timing; the path owns its tables and its
 * arithmetic.
 *
 *   lt_path *p = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_U16, .env = &env,
 *                                                .mats = mats, .nmat = n}, err, sizeof err);
 *   lt_frame_render(frame, &scene, p, pool, err, sizeof err);   // as often as wanted
 *   lt_path_bytes(p), lt_path_si(p);
 *   lt_path_release(p);
 *
 * Every field of lt_path_opts left zero means its default. What the caller already holds (si
 * tables, an is context, prepared is materials, a background map) can be lent instead of built;
 * a lent part must outlive the path, and the path never frees it. The measuring verbs lend the
 * tables they cache, so that going back and forth between paths costs nothing.
 *
 * A path's ops (render/path_*.c), in the order the frame calls them:
 *   prepare      from the options: the path's state and its bytes (once);
 *   begin_frame  per frame, before any tile: per-frame conversions (si-fixed: vertices and camera
 *                to integers), per-worker scratch;
 *   background   per tile: the environment into every background pixel of the tile's rows;
 *   shade_run    per run: n covered pixels of one draw (one material), written to the framebuffer;
 *   release      frees what prepare built.
 * Paths run on any worker; a path writes only the pixels it is handed, so frames are
 * bit-identical for any thread count.
 *
 * Adding a path: its ops in one file of render/, and one line in render/paths.def. */
#ifndef LT_RENDER_PATH_H
#define LT_RENDER_PATH_H

#include <stddef.h>
#include <stdint.h>

#include "platform/threads.h"
#include "render/is.h"
#include "render/material.h"
#include "render/si.h"
#include "tables/env_image.h"
#include "tables/lmap_spec.h"

typedef enum lt_render_path {
#define LT_PATH_DEF(e, name, ops, dfmt) LT_PATH_##e,
#include "render/paths.def"
#undef LT_PATH_DEF
    LT_PATH_COUNT
} lt_render_path;

const char *lt_render_path_name(lt_render_path p); /* "is", "fis", "si-f32", ... */
int lt_render_path_parse(const char *s);           /* -1 if unknown */
int lt_render_path_is_si(lt_render_path p);        /* reads Split Integral tables */
lt_tab_format lt_render_path_dfmt(lt_render_path p); /* the D-table format of an si path */
/* "is|fis|si-f32|..." in registration order (for option choices and messages). */
const char *lt_render_path_choices(void);

/* The samples per pixel of is and fis when nothing says otherwise (the L_spec size:
 * LT_LSPEC_DEFAULT_SIZE, tables/lmap_spec.h). */
#define LT_PATH_SPP 16

typedef struct lt_path_opts {
    lt_render_path path;
    const lt_image *env;         /* the environment (sanitized equirect) */
    const lt_material *mats;     /* the scene's materials */
    int nmat;
    lt_pool *pool;               /* for the bakes (NULL: this thread) */
    /* is, fis */
    int spp;                     /* 0: LT_PATH_SPP */
    uint32_t seed;
    lt_model_kind model;         /* the diffuse lobe (si: reduced only) */
    /* si paths */
    int mu_res;                  /* D-slice nodes along mu (0: LT_SI_MU_RES) */
    int lspec_size;              /* L_spec level-0 size, also the background's (0: LT_LSPEC_DEFAULT_SIZE) */
    int lfmt;                    /* 0: the path's default L format, else 1 + lt_lfmt */
    lt_si_reflect reflect;       /* 0: the centroid direction */
    lt_si_diffuse diffuse;       /* L_ms / L_d: 0 small maps, or SH9 (render/si.h) */
    /* lent parts: used as they are instead of built */
    const lt_si_tables *si;      /* si paths: tables for these materials in the path's D format */
    const lt_si_tables *si_base; /* si paths, when si is not lent: its L_spec and SH are used, only the
                                    D slices are baked again at mu_res (a resolution sweep) */
    const lt_is_ctx *is;         /* is, fis */
    const lt_is_mat *is_mats;    /* is, fis: nmat prepared materials */
    const lt_si_lmap *background; /* is, fis: the background map (si: the tables' L_spec) */
    const struct lt_sifx_tables *sifx; /* si-fixed: its integer tables as they are (e.g. over the
                                          const arrays of `lutra tables emit-c`); needs no si */
} lt_path_opts;

typedef struct lt_path lt_path;

/* Prepares a path. Returns NULL with why in err (bad options, out of memory). */
lt_path *lt_path_prepare(const lt_path_opts *o, char *err, size_t errn);
void lt_path_release(lt_path *p);
lt_render_path lt_path_kind(const lt_path *p);
/* Bytes of the tables the path reads per pixel (si: D slices + L_spec + SH; si-fixed: its
 * integer set; is, fis: 0, they read the source environment). */
size_t lt_path_bytes(const lt_path *p);
double lt_path_prep_ms(const lt_path *p);   /* what prepare built, in ms (0 when all was lent) */
const lt_si_tables *lt_path_si(const lt_path *p); /* the float si tables it reads (si paths), or NULL */
int lt_path_nmat(const lt_path *p);         /* materials it can shade */

/* ---- the contract between the frame and a path ---- */

struct lt_render_scene;

/* Per frame, before any tile. */
typedef struct lt_path_frame {
    const struct lt_render_scene *scene;
    const float *wv;     /* every draw's world vertices: position and unnormalised normal, 6 floats each */
    size_t nv;
    int width, height;
} lt_path_frame;

/* A run: n covered pixels of one draw, in tile order. Pixels are indexed in the tile's buffers:
 * pix = j * stride + i is frame pixel (x0 + i, y0 + j) (lt_path_run_pixel). */
typedef struct lt_path_run {
    int material, n;
    const int32_t *pix;       /* tile pixel indices */
    int x0, y0, stride, width; /* the tile's origin and row stride, the frame's width */
    /* LT_PATH_WORLD paths: perspective-correct world position and unnormalised normal in SoA,
     * valid for n rounded up to 16 (the tail holds harmless values); otherwise NULL */
    const float *const *p, *const *nrm;
    /* the tile's visibility buffer and the draw, for paths that interpolate for themselves */
    const uint32_t *tri;      /* triangle per tile pixel */
    const float *b1, *b2;     /* perspective-correct barycentrics per tile pixel */
    const uint32_t *indices;  /* the draw's triangles, 3 vertex indices each */
    size_t vfirst;            /* the draw's first vertex in lt_path_frame.wv */
    const float *eye;         /* the camera's world position */
    float *rgba;              /* the tile's colour: the path writes (r, g, b, 1) at each pix */
    void *scratch;            /* the worker's, ops->scratch bytes per tile pixel, 64-byte aligned */
} lt_path_run;

/* The frame pixel index y * width + x of the run's pixel i (is and fis seed their samples with it,
 * so an image does not depend on the tile size). */
static inline uint32_t lt_path_run_pixel(const lt_path_run *r, int i)
{
    const int p = r->pix[i];
    return (uint32_t)(r->y0 + p / r->stride) * (uint32_t)r->width + (uint32_t)(r->x0 + p % r->stride);
}

enum { LT_PATH_WORLD = 1, /* the frame interpolates world position and normal for every run */
       LT_PATH_SI = 2     /* reads Split Integral tables */ };

/* What a path's prepare made. */
typedef struct lt_path_made {
    void *state;
    size_t bytes;             /* lt_path_bytes */
    const lt_si_tables *si;   /* lt_path_si */
    int nmat;                 /* materials it can shade */
} lt_path_made;

typedef struct lt_path_ops {
    int flags;          /* LT_PATH_* */
    size_t scratch;     /* per-worker scratch in bytes per tile pixel (0: none) */
    int (*prepare)(lt_path_made *out, const lt_path_opts *o, char *err, size_t errn);
    int (*begin_frame)(void *state, const lt_path_frame *f, char *err, size_t errn); /* may be NULL */
    /* the environment into every background pixel of r; returns how many */
    int (*background)(void *state, const lt_tile_bg *r, void *scratch);
    void (*shade_run)(void *state, const lt_path_run *run);
    void (*release)(void *state);
} lt_path_ops;

/* A prepared path, as the frame sees it (read through the functions above elsewhere). */
struct lt_path {
    const lt_path_ops *ops;
    lt_path_made made;
    lt_render_path kind;
    double prep_ms;
};

#endif
