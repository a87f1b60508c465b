/* cli/session.h: one "set up and render" layer for every verb that renders frames (render, bench,
 * error, report, budget): a scene (built-in name or file), an environment (file
 * or studio), the shading of each path (si tables per format and mu resolution, the is/fis
 * context), one frame and one pool per thread count, and N frames rendered with their times.
 *
 *   lt_session *s = lt_session_open(&(lt_session_opts){.scene = "chart", .env = "studio",
 *                                                      .threads = 2}, err, sizeof err);
 *   lt_session_shade sh = {.path = LT_PATH_SI_U16};
 *   lt_session_select(s, &sh, err, sizeof err);     // builds (once) what the path needs
 *   lt_session_render(s, 10, &t, err, sizeof err);   // t: per-frame total and stage ms
 *   lt_session_rgba(s), lt_session_mask(s), lt_session_stats(s), lt_session_table_bytes(s)
 *   lt_session_close(s);
 *
 * What is built is kept: selecting si-u16 again, or going back and forth between thread counts
 * (as bench's round-robin does), costs nothing. lt_simd_set() stays the caller's choice (global). */
#ifndef LT_CLI_SESSION_H
#define LT_CLI_SESSION_H

#include <stddef.h>
#include <stdint.h>

#include "io/image.h"
#include "io/scene.h"
#include "render/frame.h"

typedef struct lt_session_opts {
    const char *scene;   /* built-in name or scene file; NULL: chart */
    const char *env;     /* file, "studio" or "studio:WxH"; NULL: the scene's own */
    int width, height;   /* 0: the scene's size */
    int segments;        /* chart/extremes sphere segments; 0: 32 */
    int threads;         /* initial thread count (0: 1) */
    int aovs;            /* LT_AOV_* of every frame */
    int lspec_size;      /* L_spec level-0 size (0: LT_LSPEC_DEFAULT_SIZE) */
    const char *data_dir; /* shared data folder (NULL: the scene loader's search) */
    int reflect;         /* si: lt_si_reflect (0: the centroid direction) */
    int tile;            /* tile size 32 or 64 (0: 32) */
    int color;           /* the frames' colour buffer, LT_COLOR_* (0: float RGBA, lt_session_rgba) */
    int no_mask;         /* the frames keep no coverage (LT_AOV_DRAW, lt_session_mask): bench's frames
                            write only what it times */
    const char *tables_dir; /* si paths read the tables baked there (`lutra tables bake`), refusing a
                               set baked for anything else (cli/session_tables.h); NULL: bake */
} lt_session_opts;

/* How the selected path shades. */
typedef struct lt_session_shade {
    lt_render_path path;
    int spp;             /* is / fis (0: 16) */
    uint32_t seed;       /* is / fis (0 is a valid seed) */
    lt_model_kind model; /* is / fis diffuse lobe (si: reduced only) */
    int mu_res;          /* si: D-slice nodes along mu (0: LT_SI_MU_RES = 32) */
    int lspec_size;      /* si: L_spec level-0 size (0: the session's lspec_size) */
    int lfmt;            /* si: 0 the path's L format, else 1 + lt_lfmt */
} lt_session_shade;

/* Times of the frames of one lt_session_render call, in ms (arrays of `frames`). */
typedef struct lt_session_times {
    int frames;
    double *total, *vertex, *bin, *raster, *background, *shade, *output; /* owned by the session; valid until the
                                                                            next render */
} lt_session_times;

typedef struct lt_session lt_session;

lt_session *lt_session_open(const lt_session_opts *o, char *err, size_t errn);
void lt_session_close(lt_session *s);

/* Thread count of the next renders (a pool and a frame per distinct count, kept). */
int lt_session_set_threads(lt_session *s, int threads, char *err, size_t errn);
/* Selects (building on first use) what sh->path needs. Returns 0 or -1 with why. */
int lt_session_select(lt_session *s, const lt_session_shade *sh, char *err, size_t errn);
/* Frees every si table built so far (a sweep over L_spec sizes would otherwise keep them all);
 * the selection is cleared when it was one of them. */
void lt_session_drop_si(lt_session *s);
/* How the si paths read L_ms and L_d (render/si.h lt_si_diffuse; 0, the small maps, when never
 * called). A change drops the si tables built so far. */
/* The frames' raster: 0 float (default), 1 the integer mode (lt_frame_config.raster_fixed,
 * docs/firmware.md). Remakes the session's frames; 0, or -1 (err) when one cannot be made. */
int lt_session_set_raster_fixed(lt_session *s, int fixed, char *err, size_t errn);
void lt_session_set_diffuse(lt_session *s, int diffuse);
/* Renders `frames` frames (>= 0; 0 renders nothing) with the selected shading. times may be NULL. */
int lt_session_render(lt_session *s, int frames, lt_session_times *times, char *err, size_t errn);

const lt_scene *lt_session_scene(const lt_session *s);
const lt_image *lt_session_env(const lt_session *s);
const char *lt_session_env_spec(const lt_session *s); /* what was loaded: "studio" or a path */
int lt_session_width(const lt_session *s);
int lt_session_height(const lt_session *s);
int lt_session_threads(const lt_session *s);
lt_pool *lt_session_pool(const lt_session *s);
lt_frame *lt_session_frame(const lt_session *s);       /* of the current thread count */
const float *lt_session_rgba(const lt_session *s);     /* last frame: w*h*4 floats */
/* Covered pixels of the last frame (lt_frame_draw != LT_RASTER_NONE): w*h bytes, 1 = covered.
 * NULL until a frame has been rendered (a reference read from the cache renders none): callers
 * must not pass that NULL to lt_metrics_compare, where it means "every pixel". */
const uint8_t *lt_session_mask(lt_session *s);
lt_frame_stats lt_session_stats(const lt_session *s);  /* of the last frame */
/* Bytes of the selected path's tables (si: D slices + L_spec + SH; is/fis: 0). */
size_t lt_session_table_bytes(const lt_session *s);
const lt_si_tables *lt_session_si(const lt_session *s); /* selected si tables, or NULL */
const lt_path *lt_session_path(const lt_session *s);    /* the selected path, or NULL */
double lt_session_prep_ms(const lt_session *s);         /* build time of the last select (0 if reused) */
/* The key a baked set for sh must carry to be read by this session (cli/session_tables.h);
 * `lutra tables bake` stamps its files with it. k: an lt_tables_key. */
struct lt_tables_key;
void lt_session_tables_key(const lt_session *s, const lt_session_shade *sh, struct lt_tables_key *k);

/* Median of n values (sorts v). */
double lt_session_median(double *v, int n);

/* ---- the reference cache (lutra error and lutra report) ----
 * An is render at spp samples, kept as a float EXR in dir under a key of scene (name, source,
 * segments), environment (spec + size + mtime of a file), spp, seed, model, size and code version
 * (LT_VERSION + LT_GITREV). On a hit the EXR is read back (*cached = 1); else it is rendered and
 * written (*cached = 0). out: w*h*4 floats (lt_malloc; the caller frees). The mask is the current
 * session's (the reference's covered pixels are the same triangles). */
int lt_session_reference(lt_session *s, const char *dir, int spp, uint32_t seed, lt_model_kind model, float **out,
                         int *cached, char *path_out, size_t path_n, char *err, size_t errn);

/* mkdir -p of one folder level at a time. Returns 0 or -1 with why. */
int lt_session_mkdirs(const char *dir, char *err, size_t errn);

#endif

/* ---- outputs shared by error and report ---- */
/* Writes heat (w*h floats) as a one-channel float EXR ("Y") and a false-colour PNG with a scale
 * bar over [0, vmax] (vmax <= 0: the map's maximum). Either path may be NULL. */
int lt_session_write_heat(const char *exr, const char *png, const float *heat, int w, int h, float vmax, char *err,
                          size_t errn);
/* JSON number, or null when not finite (PSNR of identical images is +Inf). buf >= 32 bytes. */
const char *lt_session_jnum(char *buf, size_t n, double v);
