/* render/frame.c: the frame renderer (render/frame.h). */
#include "render/frame.h"

#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>

#include "platform/clock.h"
#include "platform/mem.h"
#include "render/tonemap.h"

#define PAD 16 /* SoA arrays hold a multiple of 16 entries: the widest SIMD chunk */

typedef struct worker {
    /* the tile's visibility buffer and colour, row stride = tile size: rastered, shaded and
     * written out by one task while they are in cache */
    uint32_t *vdraw, *vtri, *vdepth, *vover;
    float *vb1, *vb2;
    float *rgba;      /* 4 floats per tile pixel */
    /* SoA scratch for one tile, (tile^2 + PAD) entries each */
    float *a[6];      /* p x y z, n x y z */
    void *scratch;    /* the path's, ops->scratch bytes per slot */
    size_t scratch_bytes;
    int32_t *pix;     /* pixel index per slot */
    int32_t *order;   /* covered pixel indices in tile order */
    uint32_t *count;  /* per draw (ncount), zero between tiles */
    int32_t *start;   /* per draw slot start */
    uint32_t *distinct;
    size_t ncount;
    uint64_t raster_ns, bg_ns, shade_ns, out_ns, shaded, background;
} worker;

struct lt_frame {
    lt_frame_config cfg;
    lt_raster *r;
    float *rgba, *depth, *normal; /* the frame's outputs: each NULL unless asked for */
    uint32_t *id, *draw, *overdraw;
    worker *w;
    int nw;
    /* per draw, per frame: object -> world (3x4 row-major) and the normal matrix (3x3) */
    float *xf;
    lt_raster_draw *rd; /* the raster's view of the draws */
    float *wv;          /* per frame: world-space position and normal of every vertex, 6 floats each */
    size_t *voff;       /* first vertex of each draw in wv */
    size_t nv;          /* vertices of all draws */
    size_t wv_cap;
    int xf_cap;
    const lt_render_scene *sc;
    const lt_path *path;
    float cam_rot[9]; /* camera -> world rotation, row-major */
    float tan_half, aspect;
    atomic_int tiles_done;
    void (*progress)(void *ctx, double done);
    void *progress_ctx;
    lt_frame_stats st;
    uint8_t *srgb8;      /* the display buffer (lt_frame_set_display), or NULL */
    lt_tonemap_lut *lut; /* its tone map */
};

static void worker_free(worker *w)
{
    for (int i = 0; i < 6; i++) lt_free_aligned(w->a[i]);
    lt_free_aligned(w->vdraw);
    lt_free_aligned(w->vtri);
    lt_free_aligned(w->vdepth);
    lt_free_aligned(w->vover);
    lt_free_aligned(w->vb1);
    lt_free_aligned(w->vb2);
    lt_free_aligned(w->rgba);
    lt_free_aligned(w->scratch);
    lt_free_aligned(w->pix);
    lt_free(w->order);
    lt_free(w->count);
    lt_free(w->start);
    lt_free(w->distinct);
    memset(w, 0, sizeof *w);
}

void lt_frame_destroy(lt_frame *f)
{
    if (!f) return;
    lt_raster_destroy(f->r);
    lt_free(f->rgba);
    lt_free(f->depth);
    lt_free(f->normal);
    lt_free(f->id);
    lt_free(f->draw);
    lt_free(f->overdraw);
    for (int i = 0; i < f->nw; i++) worker_free(&f->w[i]);
    lt_free(f->w);
    lt_free(f->xf);
    lt_free(f->rd);
    lt_free(f->wv);
    lt_free(f->voff);
    lt_free(f->srgb8);
    lt_free(f->lut);
    lt_free(f);
}

size_t lt_frame_bytes(const lt_frame_config *cfg)
{
    if (cfg->width <= 0 || cfg->height <= 0) return 0;
    uint64_t px = (uint64_t)cfg->width * (uint64_t)cfg->height;
    /* the visibility buffer is per tile, not per frame: only the outputs asked for are frame-sized */
    const int a = cfg->aovs;
    uint64_t per = (cfg->color == LT_COLOR_F32 ? 16 : 0) + ((a & LT_AOV_DEPTH) ? 4 : 0) + ((a & LT_AOV_NORMAL) ? 12 : 0) +
                   ((a & LT_AOV_ID) ? 4 : 0) + ((a & LT_AOV_DRAW) ? 4 : 0) + ((a & LT_AOV_OVERDRAW) ? 4 : 0);
    uint64_t b = px * per;
    return b > (uint64_t)SIZE_MAX ? SIZE_MAX : (size_t)b;
}

lt_frame *lt_frame_create(const lt_frame_config *cfg, char *err, unsigned long errn)
{
    size_t need = lt_frame_bytes(cfg);
    if (need > LT_FRAME_MAX_BYTES) {
        if (err && errn)
            snprintf(err, errn, "a %dx%d frame needs %.0f MB (colour and AOVs), more than the %.0f MB cap",
                     cfg->width, cfg->height, (double)need / 1048576.0, (double)LT_FRAME_MAX_BYTES / 1048576.0);
        return NULL;
    }
    lt_frame *f = lt_calloc(1, sizeof *f);
    if (!f) {
        if (err && errn) snprintf(err, errn, "out of memory");
        return NULL;
    }
    f->cfg = *cfg;
    if (f->cfg.tile_size == 0) f->cfg.tile_size = LT_RASTER_DEFAULT_TILE;
    if (f->cfg.workers <= 0) f->cfg.workers = 1;
    if (cfg->color < LT_COLOR_F32 || cfg->color > LT_COLOR_NONE) {
        if (err && errn) snprintf(err, errn, "colour format %d (expected LT_COLOR_F32 or LT_COLOR_NONE)", cfg->color);
        lt_free(f);
        return NULL;
    }
    lt_raster_config rc = {cfg->width, cfg->height, f->cfg.tile_size, f->cfg.workers, (cfg->aovs & LT_AOV_OVERDRAW) != 0, 1,
                          cfg->raster_fixed};
    f->r = lt_raster_create(&rc, err, errn);
    if (!f->r) {
        lt_free(f);
        return NULL;
    }
    size_t np = (size_t)cfg->width * (size_t)cfg->height;
    const int a = cfg->aovs;
    int ok = 1;
    if (cfg->color == LT_COLOR_F32) ok = ok && (f->rgba = lt_malloc(np * 4 * sizeof(float))) != NULL;
    if (a & LT_AOV_DEPTH) ok = ok && (f->depth = lt_malloc(np * sizeof(float))) != NULL;
    if (a & LT_AOV_NORMAL) ok = ok && (f->normal = lt_malloc(np * 3 * sizeof(float))) != NULL;
    if (a & LT_AOV_ID) ok = ok && (f->id = lt_malloc(np * sizeof(uint32_t))) != NULL;
    if (a & LT_AOV_DRAW) ok = ok && (f->draw = lt_malloc(np * sizeof(uint32_t))) != NULL;
    if (a & LT_AOV_OVERDRAW) ok = ok && (f->overdraw = lt_malloc(np * sizeof(uint32_t))) != NULL;
    f->nw = f->cfg.workers;
    f->w = lt_calloc((size_t)f->nw, sizeof *f->w);
    ok = ok && f->w;
    size_t tt = (size_t)f->cfg.tile_size * (size_t)f->cfg.tile_size, ts = tt + PAD;
    for (int i = 0; ok && i < f->nw; i++) {
        worker *w = &f->w[i];
        for (int k = 0; k < 6; k++) ok = ok && (w->a[k] = lt_malloc_aligned(ts * sizeof(float), 64)) != NULL;
        w->pix = lt_malloc_aligned(ts * sizeof(int32_t), 64);
        w->order = lt_malloc(ts * sizeof(int32_t));
        w->distinct = lt_malloc(ts * sizeof(uint32_t));
        w->vdraw = lt_malloc_aligned(tt * sizeof(uint32_t), 64);
        w->vtri = lt_malloc_aligned(tt * sizeof(uint32_t), 64);
        w->vdepth = lt_malloc_aligned(tt * sizeof(uint32_t), 64);
        w->vb1 = lt_malloc_aligned(tt * sizeof(float), 64);
        w->vb2 = lt_malloc_aligned(tt * sizeof(float), 64);
        w->rgba = lt_malloc_aligned(tt * 4 * sizeof(float), 64);
        if (a & LT_AOV_OVERDRAW) ok = ok && (w->vover = lt_malloc_aligned(tt * sizeof(uint32_t), 64)) != NULL;
        ok = ok && w->pix && w->order && w->distinct && w->vdraw && w->vtri && w->vdepth && w->vb1 && w->vb2 && w->rgba;
    }
    if (!ok) {
        if (err && errn) snprintf(err, errn, "out of memory for a %dx%d frame", cfg->width, cfg->height);
        lt_frame_destroy(f);
        return NULL;
    }
    return f;
}

int lt_frame_set_display(lt_frame *f, double exposure, char *err, unsigned long errn)
{
    if (!f->srgb8) f->srgb8 = lt_malloc((size_t)f->cfg.width * (size_t)f->cfg.height * 4);
    if (!f->lut) f->lut = lt_malloc(sizeof *f->lut);
    if (!f->srgb8 || !f->lut) {
        if (err && errn) snprintf(err, errn, "out of memory for a %dx%d display buffer", f->cfg.width, f->cfg.height);
        return -1;
    }
    lt_tonemap_lut_make(f->lut, exposure);
    return 0;
}

const uint8_t *lt_frame_srgb8(const lt_frame *f) { return f->srgb8; }

/* The tile into the frame's outputs while it is in cache: the colour in the frame's format, the
 * display buffer, and the AOVs read from the tile's visibility buffer (not inlined: its own entry
 * in callgrind's counts, bench/stage-insn.sh). */
__attribute__((noinline)) static void tile_output(lt_frame *f, const worker *w, int x0, int y0, int x1, int y1)
{
    const size_t W = (size_t)f->cfg.width, T = (size_t)f->cfg.tile_size, nx = (size_t)(x1 - x0);
    for (int y = y0; y < y1; y++) {
        const size_t g = (size_t)y * W + (size_t)x0, l = (size_t)(y - y0) * T;
        const float *src = w->rgba + l * 4;
        if (f->rgba) memcpy(f->rgba + g * 4, src, nx * 4 * sizeof(float));
        if (f->srgb8) lt_tonemap_lut_rgba8(f->lut, src, (int)nx, f->srgb8 + g * 4);
        if (f->id) memcpy(f->id + g, w->vtri + l, nx * sizeof(uint32_t));
        if (f->draw) memcpy(f->draw + g, w->vdraw + l, nx * sizeof(uint32_t));
        if (f->overdraw) memcpy(f->overdraw + g, w->vover + l, nx * sizeof(uint32_t));
        if (f->depth)
            for (size_t x = 0; x < nx; x++) {
                uint32_t d = w->vdepth[l + x];
                f->depth[g + x] = d == LT_RASTER_DEPTH_CLEAR ? 1.0f : (float)d * (1.0f / (float)LT_RASTER_DEPTH_ONE);
            }
        if (f->normal)
            for (size_t x = 0; x < nx; x++)
                if (w->vdraw[l + x] == LT_RASTER_NONE) memset(f->normal + (g + x) * 3, 0, 3 * sizeof(float));
    }
}

void lt_frame_set_progress(lt_frame *f, void (*fn)(void *ctx, double done), void *ctx)
{
    f->progress = fn;
    f->progress_ctx = ctx;
}

/* 3x3 inverse transpose (the normal matrix); a singular matrix gives the matrix itself. */
static void normal_matrix(const float m[16], float out[9])
{
    double a[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) a[r][c] = m[c * 4 + r];
    double cof[3][3];
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
            cof[r][c] = a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1];
        }
    double det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
    /* inverse transpose = cofactor matrix / det; only the direction matters, but keep the sign */
    double s = det != 0 && isfinite(det) ? 1.0 / det : 1.0;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) out[r * 3 + c] = (float)((det != 0 && isfinite(det)) ? cof[r][c] * s : a[r][c]);
}

static int grow(lt_frame *f, const lt_render_scene *sc, size_t scratch_per_slot)
{
    size_t sb = scratch_per_slot * ((size_t)f->cfg.tile_size * (size_t)f->cfg.tile_size + PAD);
    for (int i = 0; i < f->nw; i++) {
        worker *w = &f->w[i];
        if (w->scratch_bytes >= sb) continue;
        void *p = lt_malloc_aligned(sb, 64);
        if (!p) return -1;
        lt_free_aligned(w->scratch);
        w->scratch = p;
        w->scratch_bytes = sb;
    }
    if (sc->ndraws > f->xf_cap) {
        float *x = lt_realloc(f->xf, (size_t)sc->ndraws * 21 * sizeof(float));
        if (x) f->xf = x;
        lt_raster_draw *rd = x ? lt_realloc(f->rd, (size_t)sc->ndraws * sizeof *rd) : NULL;
        if (rd) f->rd = rd;
        size_t *vo = rd ? lt_realloc(f->voff, (size_t)sc->ndraws * sizeof *vo) : NULL;
        if (!vo) return -1;
        f->voff = vo;
        f->xf_cap = sc->ndraws;
    }
    size_t nv = 0;
    for (int i = 0; i < sc->ndraws; i++) nv += sc->draws[i].raster.nv;
    if (nv > f->wv_cap) {
        float *v = lt_realloc(f->wv, nv * 6 * sizeof(float));
        if (!v) return -1;
        f->wv = v;
        f->wv_cap = nv;
    }
    size_t need = (size_t)(sc->ndraws > 0 ? sc->ndraws : 1); /* the tiles count pixels per draw */
    for (int i = 0; i < f->nw; i++) {
        worker *w = &f->w[i];
        if (w->ncount < need) {
            uint32_t *c = lt_calloc(need, sizeof *c);
            int32_t *s = lt_malloc(need * sizeof *s);
            if (!c || !s) {
                lt_free(c);
                lt_free(s);
                return -1;
            }
            lt_free(w->count);
            lt_free(w->start);
            w->count = c;
            w->start = s;
            w->ncount = need;
        }
    }
    return 0;
}

/* The background: the path's environment lookup along the primary rays of the tile's rows.
 * Returns the pixels written. */
static int tile_background(lt_frame *f, worker *w, int x0, int y0, int x1, int y1)
{
    const int W = f->cfg.width;
    const float *R = f->cam_rot;
    const float sx = 2.0f * f->tan_half * f->aspect / (float)W, sy = 2.0f * f->tan_half / (float)f->cfg.height;
    const float ox = f->tan_half * f->aspect;
    /* camera ray (nx, ny, -1) with nx = (x + 1/2) sx - ox, ny = tan - (y + 1/2) sy, rotated to world */
    lt_tile_bg br = {.x0 = x0, .y0 = y0, .x1 = x1, .y1 = y1, .stride = f->cfg.tile_size, .draw = w->vdraw, .rgba = w->rgba};
    for (int i = 0; i < 3; i++) {
        br.base[i] = -ox * R[i * 3] + f->tan_half * R[i * 3 + 1] - R[i * 3 + 2];
        br.ystep[i] = -sy * R[i * 3 + 1];
        br.step[i] = sx * R[i * 3];
    }
    return f->path->ops->background(f->path->made.state, &br, w->scratch);
}

/* For a tile of several draws (the raster hands a tile of one over as it is): the tile's covered
 * pixels into w->pix, grouped into runs of one draw (a draw has one material, and the attributes
 * of a run come from one vertex array): w->distinct[0..nd) the draws in order
 * of first appearance, w->count[d] their pixels. Returns the covered pixel count. */
static int tile_runs(worker *w, int T, int nx, int ny, int *ndraws)
{
    const uint32_t *const vdraw = w->vdraw;
    uint32_t *const count = w->count, *const distinct = w->distinct;
    int32_t *const order = w->order, *const start = w->start, *const pix = w->pix;
    uint32_t one;
    int nc = lt_tile_collect(vdraw, T, 0, 0, nx, ny, order, &one), nd = 0;
    for (int i = 0; i < nc; i++) {
        uint32_t d = vdraw[order[i]];
        if (count[d]++ == 0) distinct[nd++] = d;
    }
    int32_t s = 0;
    for (int k = 0; k < nd; k++) {
        uint32_t d = distinct[k];
        start[d] = s;
        s += (int32_t)count[d];
    }
    for (int i = 0; i < nc; i++) {
        int p = order[i];
        pix[start[vdraw[p]]++] = p;
    }
    *ndraws = nd;
    return nc;
}

static void attributes_tail(lt_frame *f, worker *w, int nc);
static void normal_aov(lt_frame *f, worker *w, int nc, int x0, int y0);

/* World position and normal of every covered pixel, run by run, into the slots (SIMD): for tiles
 * of several draws, whose runs are not in tile order. The tail past the last run gets harmless
 * values. Then the normal AOV. */
static void tile_attributes(lt_frame *f, worker *w, int nc, int nd, int x0, int y0)
{
    const lt_render_scene *sc = f->sc;
    float *const *a = w->a;
    for (int32_t k = 0, base = 0; k < nd; k++) {
        uint32_t d = w->distinct[k];
        int n = (int)w->count[d];
        float *o[6] = {a[0] + base, a[1] + base, a[2] + base, a[3] + base, a[4] + base, a[5] + base};
        lt_tile_interp(n, w->pix + base, w->vtri, w->vb1, w->vb2, sc->draws[d].raster.indices, f->wv + f->voff[d] * 6, o);
        base += n;
    }
    attributes_tail(f, w, nc);
    normal_aov(f, w, nc, x0, y0);
}

/* The slots past the last run get harmless values: the kernels read whole vectors. */
static void attributes_tail(lt_frame *f, worker *w, int nc)
{
    float *const *a = w->a;
    for (int i = nc; i < nc + PAD; i++) {
        for (int k = 0; k < 6; k++) a[k][i] = 0;
        a[5][i] = 1;
        a[2][i] = f->sc->camera.eye[2] - 1;
    }
}

static void normal_aov(lt_frame *f, worker *w, int nc, int x0, int y0)
{
    float *const *a = w->a;
    if (f->normal) {
        const int T = f->cfg.tile_size;
        for (int i = 0; i < nc; i++) {
            const int p = w->pix[i];
            float *o = f->normal + ((size_t)(y0 + p / T) * (size_t)f->cfg.width + (size_t)(x0 + p % T)) * 3;
            float l = sqrtf(a[3][i] * a[3][i] + a[4][i] * a[4][i] + a[5][i] * a[5][i]);
            for (int k = 0; k < 3; k++) o[k] = l > 0 && isfinite(l) ? a[3 + k][i] / l : 0.0f;
        }
    }
}

/* One tile: raster into the tile's visibility buffer, background, the covered pixels in runs,
 * each run shaded by the path into the tile's colour, then the tile into the frame's outputs. */
static void tile_task(void *ctx, int tile, int wi)
{
    lt_frame *f = ctx;
    worker *w = &f->w[wi];
    const lt_render_scene *sc = f->sc;
    const lt_path *path = f->path;
    const int T = f->cfg.tile_size;
    const int world = (path->ops->flags & LT_PATH_WORLD) != 0;
    uint64_t t0 = lt_clock_ns();
    /* the raster hands over the covered pixels left-packed in tile order, which is the run order
     * of a tile of one draw; a tile of several draws is grouped into runs here */
    int nc = 0, nd = 0;
    uint32_t one = LT_RASTER_NONE;
    const lt_raster_view view = {w->vdraw, w->vtri, w->vb1, w->vb2, w->vdepth, w->vover, T, w->pix, &nc, &one};
    lt_raster_tile_into(f->r, tile, wi, &view);
    uint64_t t1 = lt_clock_ns();
    int x0, y0, x1, y1;
    lt_raster_tile_rect(f->r, tile, &x0, &y0, &x1, &y1);
    int nb = tile_background(f, w, x0, y0, x1, y1);
    uint64_t tb = lt_clock_ns();
    if (one != LT_RASTER_NONE) {
        nd = 1;
        w->distinct[0] = one;
        w->count[one] = (uint32_t)nc;
    } else if (nc > 0)
        nc = tile_runs(w, T, x1 - x0, y1 - y0, &nd);
    if (world || f->normal) tile_attributes(f, w, nc, nd, x0, y0);
    lt_path_run run = {0};
    run.tri = w->vtri;
    run.b1 = w->vb1;
    run.b2 = w->vb2;
    run.eye = sc->camera.eye;
    run.rgba = w->rgba;
    run.scratch = w->scratch;
    run.x0 = x0;
    run.y0 = y0;
    run.stride = T;
    run.width = f->cfg.width;
    for (int k = 0, base = 0; k < nd; k++) {
        uint32_t d = w->distinct[k];
        run.n = (int)w->count[d];
        w->count[d] = 0;
        run.material = (int)sc->draws[d].material;
        run.pix = w->pix + base;
        /* the kernels read up to PAD past the end; those slots belong to the next run or the
         * scratch tail, and their results are ignored */
        const float *pp[3] = {w->a[0] + base, w->a[1] + base, w->a[2] + base};
        const float *nn[3] = {w->a[3] + base, w->a[4] + base, w->a[5] + base};
        run.p = world ? pp : NULL;
        run.nrm = world ? nn : NULL;
        run.indices = sc->draws[d].raster.indices;
        run.vfirst = f->voff[d];
        path->ops->shade_run(path->made.state, &run);
        base += run.n;
    }
    uint64_t t2 = lt_clock_ns();
    tile_output(f, w, x0, y0, x1, y1);
    w->out_ns += lt_clock_ns() - t2;
    w->raster_ns += t1 - t0;
    w->bg_ns += tb - t1;
    w->shade_ns += t2 - tb;
    w->shaded += (uint64_t)nc;
    w->background += (uint64_t)nb;
    int done = atomic_fetch_add(&f->tiles_done, 1) + 1;
    if (wi == 0 && f->progress) f->progress(f->progress_ctx, (double)done / lt_raster_tile_count(f->r));
}

/* The shading half of the vertex stage: every vertex to world space once per frame, so a pixel
 * interpolates world attributes directly; run by the raster inside its vertex pass (one fork/join
 * for both), piece by piece of the vertices of all draws. Indices >= nv are dropped by the
 * raster, never read. */
static void world_piece(void *ctx, int piece, int npieces)
{
    lt_frame *f = ctx;
    const lt_render_scene *sc = f->sc;
    const size_t nv = f->nv;
    const size_t v0 = nv * (size_t)piece / (size_t)npieces, v1 = nv * (size_t)(piece + 1) / (size_t)npieces;
    int d = 0;
    while (d + 1 < sc->ndraws && f->voff[d + 1] <= v0) d++;
    for (size_t v = v0; v < v1; d++) {
        const lt_render_draw *dr = &sc->draws[d];
        const size_t vend = f->voff[d] + dr->raster.nv < v1 ? f->voff[d] + dr->raster.nv : v1;
        float M[21]; /* in locals: the stores through o cannot force reloads */
        memcpy(M, f->xf + (size_t)d * 21, sizeof M);
        const float *Nm = M + 12;
        float *o = f->wv + v * 6;
        for (; v < vend; v++, o += 6) {
            const size_t i = v - f->voff[d];
            const float *p = dr->raster.positions + 3 * i, *n = dr->normals + 3 * i;
            for (int k = 0; k < 3; k++) {
                o[k] = M[k * 4] * p[0] + M[k * 4 + 1] * p[1] + M[k * 4 + 2] * p[2] + M[k * 4 + 3];
                o[3 + k] = Nm[k * 3] * n[0] + Nm[k * 3 + 1] * n[1] + Nm[k * 3 + 2] * n[2];
            }
        }
    }
}

int lt_frame_render(lt_frame *f, const lt_render_scene *sc, const lt_path *path, lt_pool *pool, char *err,
                    unsigned long errn)
{
    uint64_t t0 = lt_clock_ns();
    if (pool && lt_pool_threads(pool) > f->nw) {
        if (err && errn) snprintf(err, errn, "the pool has %d threads, the frame was made for %d", lt_pool_threads(pool), f->nw);
        return -1;
    }
    if (!path) {
        if (err && errn) snprintf(err, errn, "no shading path");
        return -1;
    }
    if (path->made.nmat < sc->nmaterials) {
        if (err && errn)
            snprintf(err, errn, "the %s path was prepared for %d materials, the scene has %d", lt_render_path_name(path->kind),
                     path->made.nmat, sc->nmaterials);
        return -1;
    }
    for (int i = 0; i < sc->ndraws; i++)
        if (sc->draws[i].material >= (uint32_t)sc->nmaterials || !sc->draws[i].normals) {
            if (err && errn) snprintf(err, errn, "draw %d: material %u out of range (or no normals)", i, sc->draws[i].material);
            return -1;
        }
    if (grow(f, sc, path->ops->scratch) != 0) {
        if (err && errn) snprintf(err, errn, "out of memory");
        return -1;
    }
    for (int i = 0; i < sc->ndraws; i++) {
        const float *m = sc->draws[i].raster.model;
        float *x = f->xf + (size_t)i * 21;
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 4; c++) x[r * 4 + c] = m[c * 4 + r];
        normal_matrix(m, x + 12);
    }
    const float *v = sc->camera.raster.view;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) f->cam_rot[i * 3 + j] = v[i * 4 + j]; /* R^T: row i = column i of R */
    f->tan_half = (float)tan(sc->camera.fov_deg * 3.14159265358979323846 / 360.0);
    f->aspect = (float)f->cfg.width / (float)f->cfg.height;
    f->sc = sc;
    f->path = path;
    size_t vo = 0;
    for (int i = 0; i < sc->ndraws; i++) {
        f->voff[i] = vo;
        vo += sc->draws[i].raster.nv;
    }
    f->nv = vo;
    for (int i = 0; i < f->nw; i++)
        f->w[i].raster_ns = f->w[i].bg_ns = f->w[i].shade_ns = f->w[i].out_ns = f->w[i].shaded = f->w[i].background = 0;
    atomic_store(&f->tiles_done, 0);

    lt_raster_draw *rd = f->rd;
    for (int i = 0; i < sc->ndraws; i++) rd[i] = sc->draws[i].raster;
    lt_raster_set_vertex_hook(f->r, world_piece, f);
    int rc = lt_raster_setup(f->r, &sc->camera.raster, rd, sc->ndraws, pool);
    lt_raster_set_vertex_hook(f->r, NULL, NULL);
    if (rc != 0) {
        if (err && errn) snprintf(err, errn, "out of memory in the raster setup");
        return -1;
    }
    if (path->ops->begin_frame) {
        lt_path_frame pf = {sc, f->wv, vo, f->cfg.width, f->cfg.height};
        if (path->ops->begin_frame(path->made.state, &pf, err, errn) != 0) return -1;
    }

    int nt = lt_raster_tile_count(f->r);
    if (pool)
        lt_pool_for(pool, nt, tile_task, f);
    else
        for (int t = 0; t < nt; t++) tile_task(f, t, 0);
    lt_raster_stats rs = lt_raster_stats_get(f->r);
    memset(&f->st, 0, sizeof f->st);
    int used = pool ? lt_pool_threads(pool) : 1;
    uint64_t rn = 0, bn = 0, sn = 0, on = 0;
    for (int i = 0; i < f->nw; i++) {
        rn += f->w[i].raster_ns;
        on += f->w[i].out_ns;
        bn += f->w[i].bg_ns;
        sn += f->w[i].shade_ns;
        f->st.shaded += f->w[i].shaded;
        f->st.background += f->w[i].background;
    }
    f->st.vertex_ms = rs.vertex_ms; /* the world transform runs inside it */
    f->st.bin_ms = rs.bin_ms;
    f->st.raster_ms = (double)rn / 1e6 / used;
    f->st.background_ms = (double)bn / 1e6 / used;
    f->st.shade_ms = (double)sn / 1e6 / used;
    f->st.output_ms = (double)on / 1e6 / used;
    f->st.triangles = rs.tris_in;
    f->st.fragments = rs.fragments;
    f->st.total_ms = lt_clock_ms_since(t0);
    return 0;
}

const float *lt_frame_rgba(const lt_frame *f) { return f->rgba; }
const float *lt_frame_depth(const lt_frame *f) { return f->depth; }
const float *lt_frame_normal(const lt_frame *f) { return f->normal; }
const uint32_t *lt_frame_id(const lt_frame *f) { return f->id; }
const uint32_t *lt_frame_overdraw(const lt_frame *f) { return f->overdraw; }
const uint32_t *lt_frame_draw(const lt_frame *f) { return f->draw; }
lt_frame_stats lt_frame_stats_get(const lt_frame *f) { return f->st; }
int lt_frame_width(const lt_frame *f) { return f->cfg.width; }
int lt_frame_height(const lt_frame *f) { return f->cfg.height; }

const lt_raster *lt_frame_raster(const lt_frame *f) { return f->r; }

const float *lt_frame_world(const lt_frame *f, size_t *nv)
{
    if (nv) *nv = f->nv;
    return f->wv;
}
