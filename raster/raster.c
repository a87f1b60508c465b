/* raster/raster.c: frame setup (vertex transform, clipping, snapping, binning), tile dispatch and
 * the per-tile resolve of barycentrics. docs/raster.md explains the numbers used here. */
#include "raster/raster.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "platform/clock.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "raster/raster_internal.h"

#define MAX_CHUNKS 64
#define CHUNK_MAX_TRIS ((uint64_t)1 << 21) /* x8 from clipping still fits a 24-bit ref index */
#define WEPS 8.67361737988403547e-19f      /* 2^-60: clip plane w >= WEPS */

enum {
    OC_XL = 1 << 0, OC_XR = 1 << 1, OC_YB = 1 << 2, OC_YT = 1 << 3,
    OC_NEAR = 1 << 4, OC_FAR = 1 << 5, OC_W = 1 << 6,
    OC_GXL = 1 << 7, OC_GXR = 1 << 8, OC_GYB = 1 << 9, OC_GYT = 1 << 10,
    OC_NAN = 1 << 11,
};
#define OC_REJECT (OC_XL | OC_XR | OC_YB | OC_YT | OC_NEAR | OC_FAR | OC_W)
#define OC_CLIP (OC_NEAR | OC_FAR | OC_W | OC_GXL | OC_GXR | OC_GYB | OC_GYT)
#define NPLANES 11

/* A snapped vertex: what triangle setup reads. */
typedef struct snapv {
    int32_t X, Y; /* window position in subpixels */
    double z;     /* window depth in [0, 1] */
    double iw;    /* 1 / w */
} snapv;

typedef struct rs_vert {
    float c[4];
    snapv s; /* set when the vertex needs no clipping */
    uint32_t oc;
} rs_vert;

typedef struct rs_chunk {
    lt_rs_tri *tris;
    size_t ntris, cap;
    uint32_t *counts; /* ntiles + 1: counts, then offsets after the prefix sum */
    uint32_t *entries;
    size_t nentries, ecap;
    uint64_t t0, t1;  /* global triangle range */
    int overflow;
    int failed;       /* out of memory growing the chunk's arrays */
    lt_raster_stats st;
} rs_chunk;

typedef struct rs_worker {
    int32_t *depth;
    uint32_t *ref, *overdraw;
    const lt_rs_tri **list;
    uint32_t *refs;
    size_t lcap;
    uint64_t fragments;
} rs_worker;

struct lt_raster {
    lt_raster_config cfg;
    int T, tshift, tiles_x, tiles_y, ntiles; /* T = 1 << tshift */
    float gx, gy;
    double sw, sh;
    rs_vert *verts;
    size_t vcap;
    uint64_t *vbase, *tbase;
    float *mvp;
    int dcap;
    rs_chunk chunks[MAX_CHUNKS];
    int nchunks;
    rs_worker *ws;
    lt_rs_kernel_fn kernel; /* chosen in lt_raster_setup, on the caller's thread */
    lt_rs_resolve_fn resolve;
    lt_rs_setup_batch_fn setup_batch;
    lt_raster_vertex_fn hook;
    void *hook_ctx;
    lt_raster_vis vis;
    lt_raster_stats st;
    lt_rfx_vert *fxv; /* fixed mode: the integer vertices of the frame */
    size_t fxcap;
    /* the frame being set up */
    const lt_raster_draw *draws;
    int ndraws;
    uint64_t nv_total, nt_total;
    int vpieces;
};

static lt_rs_kernel_fn kernel_for(lt_simd_backend b);
static lt_rs_resolve_fn resolve_for(lt_simd_backend b);
static lt_rs_setup_batch_fn setup_batch_for(lt_simd_backend b);

/* ---- small helpers ---- */

/* floor(v / 16): an arithmetic shift (right shifts of negative values are arithmetic with every
 * compiler lutra supports, and the tests' golden hash would catch one that is not) */
static int64_t floor_div16(int64_t v) { return v >> 4; }

static int grow(void **p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap) return 0;
    size_t n = *cap ? *cap : 64;
    while (n < need) n *= 2;
    size_t bytes;
    if (lt_size_mul(n, elem, &bytes) != 0) return -1;
    void *q = lt_realloc(*p, bytes);
    if (!q) return -1;
    *p = q;
    *cap = n;
    return 0;
}

static uint32_t outcode(const float c[4], float gx, float gy)
{
    float x = c[0], y = c[1], z = c[2], w = c[3];
    if (!isfinite(x) || !isfinite(y) || !isfinite(z) || !isfinite(w)) return OC_NAN;
    uint32_t oc = 0;
    if (x + w < 0.0f) oc |= OC_XL;
    if (w - x < 0.0f) oc |= OC_XR;
    if (y + w < 0.0f) oc |= OC_YB;
    if (w - y < 0.0f) oc |= OC_YT;
    if (z + w < 0.0f) oc |= OC_NEAR;
    if (w - z < 0.0f) oc |= OC_FAR;
    if (w - WEPS < 0.0f) oc |= OC_W;
    if (x + gx * w < 0.0f) oc |= OC_GXL;
    if (gx * w - x < 0.0f) oc |= OC_GXR;
    if (y + gy * w < 0.0f) oc |= OC_GYB;
    if (gy * w - y < 0.0f) oc |= OC_GYT;
    return oc;
}

/* Signed distance to clip plane p (bit 4 + p of the outcode); the same expressions as outcode(). */
static float plane_dist(int p, const float c[4], float gx, float gy)
{
    switch (p) {
    case 0: return c[2] + c[3];
    case 1: return c[3] - c[2];
    case 2: return c[3] - WEPS;
    case 3: return c[0] + gx * c[3];
    case 4: return gx * c[3] - c[0];
    case 5: return c[1] + gy * c[3];
    default: return gy * c[3] - c[1];
    }
}

/* Window position in subpixels, window depth and 1/w, all in double so that every
 * architecture gets the same bits. */
static void snap(const lt_raster *r, const float c[4], int32_t *X, int32_t *Y, double *z, double *iw)
{
    double w = (double)c[3];
    double xn = (double)c[0] / w, yn = (double)c[1] / w, zn = (double)c[2] / w;
    const double lim = (double)(LT_RS_COORD_MAX - 1);
    double xs = lt_rs_clampd((xn * 0.5 + 0.5) * r->sw, -lim, lim);
    double ys = lt_rs_clampd((0.5 - yn * 0.5) * r->sh, -lim, lim);
    *X = (int32_t)lt_rs_round_even(xs);
    *Y = (int32_t)lt_rs_round_even(ys);
    *z = lt_rs_clampd(zn * 0.5 + 0.5, 0.0, 1.0);
    *iw = 1.0 / w;
}

/* ---- create / destroy ---- */

static void vis_free(lt_raster_vis *v)
{
    lt_free_aligned(v->draw);
    lt_free_aligned(v->tri);
    lt_free_aligned(v->b1);
    lt_free_aligned(v->b2);
    lt_free_aligned(v->depth);
    lt_free_aligned(v->overdraw);
}

lt_raster *lt_raster_create(const lt_raster_config *cfg, char *err, unsigned long errn)
{
    char dummy[8];
    if (!err) {
        err = dummy;
        errn = sizeof dummy;
    }
    if (!cfg || cfg->width < 1 || cfg->height < 1 || cfg->width > LT_RASTER_MAX_SIZE || cfg->height > LT_RASTER_MAX_SIZE) {
        snprintf(err, errn, "raster: viewport must be 1..%d pixels a side", LT_RASTER_MAX_SIZE);
        return NULL;
    }
    int T = cfg->tile_size ? cfg->tile_size : LT_RASTER_DEFAULT_TILE;
    if (T != 32 && T != 64) {
        snprintf(err, errn, "raster: tile size %d (expected 32 or 64)", cfg->tile_size);
        return NULL;
    }
    if (cfg->fixed && (cfg->width > LT_RFX_MAX_SIZE || cfg->height > LT_RFX_MAX_SIZE || cfg->overdraw)) {
        snprintf(err, errn, "raster: the fixed mode takes viewports up to %d pixels a side and no overdraw",
                 LT_RFX_MAX_SIZE);
        return NULL;
    }
    if (cfg->workers < 0 || cfg->workers > 1024) {
        snprintf(err, errn, "raster: workers %d (expected 0..1024)", cfg->workers);
        return NULL;
    }
    lt_raster *r = lt_calloc(1, sizeof *r);
    if (!r) goto oom;
    r->cfg = *cfg;
    r->cfg.tile_size = T;
    r->cfg.workers = cfg->workers ? cfg->workers : 1;
    r->T = T;
    r->tshift = T == 32 ? 5 : 6;
    r->tiles_x = (cfg->width + T - 1) / T;
    r->tiles_y = (cfg->height + T - 1) / T;
    r->ntiles = r->tiles_x * r->tiles_y;
    r->gx = (float)(LT_RS_GUARD_PX / (0.5 * cfg->width));
    r->gy = (float)(LT_RS_GUARD_PX / (0.5 * cfg->height));
    r->sw = (double)cfg->width * LT_RS_SUB;
    r->sh = (double)cfg->height * LT_RS_SUB;
    size_t npx = (size_t)cfg->width * (size_t)cfg->height;
    lt_raster_vis *v = &r->vis;
    v->width = cfg->width;
    v->height = cfg->height;
    if (!cfg->tile_only) {
        v->draw = lt_malloc_aligned(npx * 4, 64);
        v->tri = lt_malloc_aligned(npx * 4, 64);
        v->b1 = lt_malloc_aligned(npx * 4, 64);
        v->b2 = lt_malloc_aligned(npx * 4, 64);
        v->depth = lt_malloc_aligned(npx * 4, 64);
        if (cfg->overdraw) v->overdraw = lt_malloc_aligned(npx * 4, 64);
        if (!v->draw || !v->tri || !v->b1 || !v->b2 || !v->depth || (cfg->overdraw && !v->overdraw)) goto oom;
        for (size_t i = 0; i < npx; i++) {
            v->draw[i] = v->tri[i] = LT_RASTER_NONE;
            v->b1[i] = v->b2[i] = 0.0f;
            v->depth[i] = LT_RASTER_DEPTH_CLEAR;
            if (v->overdraw) v->overdraw[i] = 0;
        }
    }
    r->ws = lt_calloc((size_t)r->cfg.workers, sizeof *r->ws);
    if (!r->ws) goto oom;
    size_t tt = (size_t)T * (size_t)T;
    for (int i = 0; i < r->cfg.workers; i++) {
        rs_worker *w = &r->ws[i];
        w->depth = lt_malloc_aligned(tt * 4, 64);
        w->ref = lt_malloc_aligned(tt * 4, 64);
        if (cfg->overdraw) w->overdraw = lt_malloc_aligned(tt * 4, 64);
        if (!w->depth || !w->ref || (cfg->overdraw && !w->overdraw)) goto oom;
    }
    for (int c = 0; c < MAX_CHUNKS; c++) {
        r->chunks[c].counts = NULL;
    }
    return r;
oom:
    snprintf(err, errn, "raster: out of memory for a %dx%d viewport", cfg->width, cfg->height);
    lt_raster_destroy(r);
    return NULL;
}

void lt_raster_destroy(lt_raster *r)
{
    if (!r) return;
    vis_free(&r->vis);
    if (r->ws) {
        for (int i = 0; i < r->cfg.workers; i++) {
            lt_free_aligned(r->ws[i].depth);
            lt_free_aligned(r->ws[i].ref);
            lt_free_aligned(r->ws[i].overdraw);
            lt_free((void *)r->ws[i].list);
            lt_free(r->ws[i].refs);
        }
        lt_free(r->ws);
    }
    for (int c = 0; c < MAX_CHUNKS; c++) {
        lt_free(r->chunks[c].tris);
        lt_free(r->chunks[c].counts);
        lt_free(r->chunks[c].entries);
    }
    lt_free(r->verts);
    lt_free(r->vbase);
    lt_free(r->tbase);
    lt_free(r->mvp);
    lt_free(r->fxv);
    lt_free(r);
}

int lt_raster_tile_size(const lt_raster *r) { return r->T; }
int lt_raster_tile_count(const lt_raster *r) { return r->ntiles; }
const lt_raster_vis *lt_raster_vis_get(const lt_raster *r) { return &r->vis; }

void lt_raster_tile_rect(const lt_raster *r, int tile, int *x0, int *y0, int *x1, int *y1)
{
    int tx = (tile % r->tiles_x) * r->T, ty = (tile / r->tiles_x) * r->T;
    *x0 = tx;
    *y0 = ty;
    *x1 = tx + r->T < r->cfg.width ? tx + r->T : r->cfg.width;
    *y1 = ty + r->T < r->cfg.height ? ty + r->T : r->cfg.height;
}

/* ---- vertex stage ---- */

static void mat_mul_d(double out[16], const double a[16], const double b[16])
{
    for (int c = 0; c < 4; c++)
        for (int rr = 0; rr < 4; rr++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) s += a[k * 4 + rr] * b[c * 4 + k];
            out[c * 4 + rr] = s;
        }
}

static int draw_of_vertex(const lt_raster *r, uint64_t v)
{
    int lo = 0, hi = r->ndraws - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (r->vbase[mid] <= v) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

void lt_raster_set_vertex_hook(lt_raster *r, lt_raster_vertex_fn fn, void *ctx)
{
    r->hook = fn;
    r->hook_ctx = ctx;
}

static void vertex_task(void *ctx, int piece, int worker)
{
    (void)worker;
    lt_raster *r = ctx;
    if (r->hook) r->hook(r->hook_ctx, piece, r->vpieces);
    uint64_t v0 = r->nv_total * (uint64_t)piece / (uint64_t)r->vpieces;
    uint64_t v1 = r->nv_total * (uint64_t)(piece + 1) / (uint64_t)r->vpieces;
    if (v0 >= v1) return;
    int d = draw_of_vertex(r, v0);
    const float gx = r->gx, gy = r->gy;
    for (uint64_t v = v0; v < v1;) {
        while (v >= r->vbase[d + 1]) d++;
        /* one draw's run of vertices with its matrix in locals: the stores through o cannot then
         * force reloads of r's fields every vertex */
        const uint64_t vend = v1 < r->vbase[d + 1] ? v1 : r->vbase[d + 1];
        float m[16];
        memcpy(m, &r->mvp[d * 16], sizeof m);
        const float *p = &r->draws[d].positions[3 * (v - r->vbase[d])];
        rs_vert *o = &r->verts[v];
        for (; v < vend; v++, p += 3, o++) {
            const float px = p[0], py = p[1], pz = p[2];
            for (int k = 0; k < 4; k++) o->c[k] = m[k] * px + m[4 + k] * py + m[8 + k] * pz + m[12 + k];
            o->oc = outcode(o->c, gx, gy);
            if (!(o->oc & (OC_CLIP | OC_NAN))) snap(r, o->c, &o->s.X, &o->s.Y, &o->s.z, &o->s.iw);
        }
    }
}

/* ---- triangle setup ---- */

/* A vertex of a clipped polygon with its barycentrics in the original triangle. */
typedef struct sv {
    snapv s;
    double b1, b2;
} sv;

static int64_t area2(const snapv *a, const snapv *b, const snapv *c)
{
    return ((int64_t)b->X - a->X) * ((int64_t)c->Y - a->Y) - ((int64_t)b->Y - a->Y) * ((int64_t)c->X - a->X);
}

/* Bounding boxes are clamped to the viewport, so they are never negative: the tile index is a
 * shift, not a division. */
static inline void bin_count(const lt_raster *r, rs_chunk *ch, const lt_rs_tri *t)
{
    const int sh = r->tshift;
    int tx0 = t->minx >> sh, tx1 = t->maxx >> sh, ty0 = t->miny >> sh, ty1 = t->maxy >> sh;
    if (t->flags & LT_RS_SMALL) { /* one tile, no loop */
        ch->counts[ty0 * r->tiles_x + tx0]++;
        ch->nentries++;
        return;
    }
    for (int ty = ty0; ty <= ty1; ty++)
        for (int tx = tx0; tx <= tx1; tx++) ch->counts[ty * r->tiles_x + tx]++;
    ch->nentries += (size_t)((tx1 - tx0 + 1) * (ty1 - ty0 + 1));
}

/* Edge k of t from a to b, for a box under 2^14 subpixels a side (see setup_tri): int32. The
 * fill rule's bias and the 1/16 scaling are folded into c; returns E at the anchor centre. */
static inline double edge_small(lt_rs_tri *t, int k, const snapv *a, const snapv *b, int32_t cx, int32_t cy)
{
    const int32_t dx = b->X - a->X, dy = b->Y - a->Y;
    const int32_t e = dx * (cy - a->Y) - dy * (cx - a->X);
    const int topleft = dy < 0 || (dy == 0 && dx > 0);
    t->c[k] = (e - (topleft ? 0 : 1)) >> 4;
    t->dx[k] = dx;
    t->dy[k] = dy;
    return (double)e;
}

/* The same in int64, for any box within the 2^30 budget; flags edges too long for 32-bit lanes. */
static inline double edge_wide(lt_rs_tri *t, int k, const snapv *a, const snapv *b, int64_t cx, int64_t cy)
{
    const int64_t dx = (int64_t)b->X - a->X, dy = (int64_t)b->Y - a->Y;
    const int64_t e = dx * (cy - a->Y) - dy * (cx - a->X);
    const int topleft = dy < 0 || (dy == 0 && dx > 0);
    t->c[k] = floor_div16(e - (topleft ? 0 : 1));
    t->dx[k] = (int32_t)dx;
    t->dy[k] = (int32_t)dy;
    if (dx >= LT_RS_EDGE32 || dx <= -LT_RS_EDGE32 || dy >= LT_RS_EDGE32 || dy <= -LT_RS_EDGE32) t->flags |= LT_RS_BIG;
    return (double)e;
}

/* The depth plane and the barycentric planes of t, whose integer fields are set: in double, so
 * every architecture gets the same bits. v: the canonical vertices, a2 > 0 their doubled area,
 * eo the edges at the anchor centre; pos and s map input and canonical positions both ways. The
 * batch (setup.simd.c, planes) repeats the unclipped branch term for term, in the same order. */
static inline void planes(lt_rs_tri *t, const snapv *const v[3], int64_t a2, const double eo[3], const int pos[3],
                   const int s[3], const double *bc)
{
    /* depth plane in units of 2^-30, through the canonical vertices, anchored at (ox, oy) */
    const double zs = (double)LT_RASTER_DEPTH_ONE;
    /* scaling by powers of two is exact, so multiplying by 1/16 and 1/256 gives the bits of the
     * divisions it replaces, at a fraction of their latency */
    double u0 = ((double)v[0]->X - LT_RS_HALF) * 0.0625, w0 = ((double)v[0]->Y - LT_RS_HALF) * 0.0625;
    double du1 = ((double)v[1]->X - v[0]->X) * 0.0625, dv1 = ((double)v[1]->Y - v[0]->Y) * 0.0625;
    double du2 = ((double)v[2]->X - v[0]->X) * 0.0625, dv2 = ((double)v[2]->Y - v[0]->Y) * 0.0625;
    double z0 = v[0]->z * zs, dz1 = v[1]->z * zs - z0, dz2 = v[2]->z * zs - z0;
    double D = (double)a2 * 0.00390625;
    double za = (dz1 * dv2 - dz2 * dv1) / D, zb = (du1 * dz2 - du2 * dz1) / D;
    const double slim = 1099511627776.0; /* 2^40 */
    za = lt_rs_clampd(za, -slim, slim);
    zb = lt_rs_clampd(zb, -slim, slim);
    double zo = lt_rs_clampd(z0 + za * ((double)t->ox - u0) + zb * ((double)t->oy - w0), -4.0e18, 4.0e18);
    t->za = lt_rs_round_even(zo);
    t->zx = lt_rs_round_even(za);
    t->zy = lt_rs_round_even(zb);
    /* barycentric planes: n = sum_k q_k * E_k / area, with q = (b1, b2, 1) / w of vertex k; the
     * terms are written out (no loops over k and j) but summed in the same order, so the bits are
     * those of the loops they replace */
    const double inv = 1.0 / (double)a2;
    const double pl[3][3] = {{eo[0], -16.0 * (double)t->dy[0], 16.0 * (double)t->dx[0]},
                             {eo[1], -16.0 * (double)t->dy[1], 16.0 * (double)t->dx[1]},
                             {eo[2], -16.0 * (double)t->dy[2], 16.0 * (double)t->dx[2]}};
    const double iw0 = v[0]->iw, iw1 = v[1]->iw, iw2 = v[2]->iw;
    if (!bc) {
        /* unclipped: b1 and b2 are input vertices 1 and 2, so n1 and n2 have one term each (the
         * general sum below adds only exact zeros to it, so both give the same bits) */
        const double a[3][3] = {{iw0 * pl[0][0], iw0 * pl[0][1], iw0 * pl[0][2]},
                                {iw1 * pl[1][0], iw1 * pl[1][1], iw1 * pl[1][2]},
                                {iw2 * pl[2][0], iw2 * pl[2][1], iw2 * pl[2][2]}};
        const double *a1 = a[pos[1]], *a2r = a[pos[2]];
        for (int j = 0; j < 3; j++) {
            t->n1[j] = (float)(a1[j] * inv);
            t->n2[j] = (float)(a2r[j] * inv);
            t->nw[j] = (float)((((0.0 + a[0][j]) + a[1][j]) + a[2][j]) * inv);
        }
    } else {
        double n[3][3] = {{0}};
        for (int k = 0; k < 3; k++) {
            double q[3] = {bc[2 * s[k]] * v[k]->iw, bc[2 * s[k] + 1] * v[k]->iw, v[k]->iw};
            for (int m = 0; m < 3; m++)
                for (int j = 0; j < 3; j++) n[m][j] += q[m] * pl[k][j];
        }
        for (int j = 0; j < 3; j++) {
            t->n1[j] = (float)(n[0][j] * inv);
            t->n2[j] = (float)(n[1][j] * inv);
            t->nw[j] = (float)(n[2][j] * inv);
        }
    }
}

/* Sets up one triangle of non-zero integer area (the caller has computed it, and culled). p: its
 * snapped vertices in input order; bc: their barycentrics in the draw's original triangle (b1, b2
 * of vertex k at bc[2k], bc[2k+1]), or NULL when it is that triangle (vertex k has b_k = 1).
 * Returns 0, or -1 when the chunk's array is full. */
static int setup_tri(const lt_raster *r, rs_chunk *ch, const snapv *const p[3], const double *bc, uint32_t draw,
                     uint32_t tri)
{
    /* |X|, |Y| < 2^30, so the box and its pixel rounding fit in int32 */
    const int32_t x0 = p[0]->X, x1 = p[1]->X, x2 = p[2]->X, y0 = p[0]->Y, y1 = p[1]->Y, y2 = p[2]->Y;
    const int32_t xmin = x0 < x1 ? (x0 < x2 ? x0 : x2) : (x1 < x2 ? x1 : x2);
    const int32_t xmax = x0 > x1 ? (x0 > x2 ? x0 : x2) : (x1 > x2 ? x1 : x2);
    const int32_t ymin = y0 < y1 ? (y0 < y2 ? y0 : y2) : (y1 < y2 ? y1 : y2);
    const int32_t ymax = y0 > y1 ? (y0 > y2 ? y0 : y2) : (y1 > y2 ? y1 : y2);
    /* pixels whose centre (16 p + 8) lies in [min, max]; arithmetic shifts are floor division */
    const int32_t uminx = (xmin - LT_RS_HALF + 15) >> 4, umaxx = (xmax - LT_RS_HALF) >> 4;
    const int32_t uminy = (ymin - LT_RS_HALF + 15) >> 4, umaxy = (ymax - LT_RS_HALF) >> 4;
    const int32_t minx = uminx < 0 ? 0 : uminx, miny = uminy < 0 ? 0 : uminy;
    const int32_t maxx = umaxx > r->cfg.width - 1 ? r->cfg.width - 1 : umaxx;
    const int32_t maxy = umaxy > r->cfg.height - 1 ? r->cfg.height - 1 : umaxy;
    if (minx > maxx || miny > maxy) {
        ch->st.no_pixel++;
        return 0;
    }
    if (ch->ntris >= ch->cap) {
        ch->overflow = 1;
        return -1;
    }
    /* canonical order: by (Y, X), then oriented so that area > 0. The three keys differ (the area
     * is not zero), so each vertex's rank is the number of keys below its own. */
    const int64_t key0 = (int64_t)y0 * 4294967296 + ((int64_t)x0 + 2147483648),
                  key1 = (int64_t)y1 * 4294967296 + ((int64_t)x1 + 2147483648),
                  key2 = (int64_t)y2 * 4294967296 + ((int64_t)x2 + 2147483648);
    int pos[3]; /* canonical position of input vertex i */
    pos[0] = (key1 < key0) + (key2 < key0);
    pos[1] = (key0 < key1) + (key2 < key1);
    pos[2] = 3 - pos[0] - pos[1];
    int s[3]; /* input vertex at canonical position j */
    s[pos[0]] = 0;
    s[pos[1]] = 1;
    s[pos[2]] = 2;
    const snapv *v[3] = {p[s[0]], p[s[1]], p[s[2]]};
    int64_t a2 = area2(v[0], v[1], v[2]);
    if (a2 < 0) {
        const snapv *tmp = v[1];
        v[1] = v[2];
        v[2] = tmp;
        int ts = s[1];
        s[1] = s[2];
        s[2] = ts;
        pos[s[1]] = 1;
        pos[s[2]] = 2;
        a2 = -a2;
    }
    lt_rs_tri *t = &ch->tris[ch->ntris];
    t->ox = minx;
    t->oy = miny;
    t->minx = minx;
    t->miny = miny;
    t->maxx = maxx;
    t->maxy = maxy;
    t->draw = draw;
    t->tri = tri;
    /* The whole (unclamped) box at most 16x16 pixels and inside one tile: the kernel's small
     * path rasters it in one pass with no classification against the tile (its only one), in
     * int32 (its edges are shorter than 17 * 16 subpixels). */
    const int sh = r->tshift;
    t->flags = umaxx - uminx < 16 && umaxy - uminy < 16 && (uminx >> sh) == (umaxx >> sh) && (uminy >> sh) == (umaxy >> sh)
                   ? LT_RS_SMALL
                   : 0;
    double eo[3];
    /* Edge k runs from v[k+1] to v[k-1]. E at the anchor centre (cx, cy), which lies inside the
     * vertex box: with the box under 2^14 subpixels a side, |E| < 2 * 2^14 * 2^14 = 2^29, so
     * int32 is exact (as llvmpipe's 32-bit path when the box allows); larger boxes take int64. */
    if ((int64_t)xmax - xmin < 16384 && (int64_t)ymax - ymin < 16384) {
        const int32_t cx = 16 * minx + LT_RS_HALF, cy = 16 * miny + LT_RS_HALF;
        eo[0] = edge_small(t, 0, v[1], v[2], cx, cy);
        eo[1] = edge_small(t, 1, v[2], v[0], cx, cy);
        eo[2] = edge_small(t, 2, v[0], v[1], cx, cy);
    } else {
        const int64_t cx = 16 * (int64_t)minx + LT_RS_HALF, cy = 16 * (int64_t)miny + LT_RS_HALF;
        eo[0] = edge_wide(t, 0, v[1], v[2], cx, cy);
        eo[1] = edge_wide(t, 1, v[2], v[0], cx, cy);
        eo[2] = edge_wide(t, 2, v[0], v[1], cx, cy);
    }
    planes(t, v, a2, eo, pos, s, bc);
    ch->ntris++;
    ch->st.setup_tris++;
    bin_count(r, ch, t);
    return 0;
}

/* A batch of unclipped triangles waiting for setup: their integer inputs in lanes, and what the
 * per-triangle part needs (vertex pointers, ids). */
typedef struct rs_pend {
    lt_rs_batch b;
    const snapv *p[LT_RS_BATCH][3];
    uint32_t draw[LT_RS_BATCH], tri[LT_RS_BATCH];
    int n;
} rs_pend;

/* Sets up the batch's triangles in submission order: the integer part and the planes for all of
 * them at once (setup.simd.c), then per triangle its record and bins. A lane whose
 * vertex box needs int64 edges goes through setup_tri whole. Returns 0, or -1 when the chunk's
 * array may not hold the batch (the caller then grows it and runs the chunk again). */
static int flush(const lt_raster *r, rs_chunk *ch, rs_pend *q)
{
    const int n = q->n;
    if (n == 0) return 0;
    q->n = 0;
    if (ch->ntris + (size_t)n > ch->cap) {
        ch->overflow = 1;
        return -1;
    }
    lt_rs_batch *b = &q->b;
    for (int i = n; i < LT_RS_BATCH; i++) /* padding: a copy of lane 0, whose results are unused */
        for (int k = 0; k < 3; k++) {
            b->X[k][i] = b->X[k][0];
            b->Y[k][i] = b->Y[k][0];
            b->z[k][i] = b->z[k][0];
            b->iw[k][i] = b->iw[k][0];
        }
    r->setup_batch(b);
    for (int i = 0; i < n; i++) {
        if (!b->narrow[i]) {
            if (setup_tri(r, ch, q->p[i], NULL, q->draw[i], q->tri[i]) != 0) return -1;
            continue;
        }
        if (!b->live[i]) {
            ch->st.no_pixel++;
            continue;
        }
        lt_rs_tri *t = &ch->tris[ch->ntris];
        t->ox = t->minx = b->minx[i];
        t->oy = t->miny = b->miny[i];
        t->maxx = b->maxx[i];
        t->maxy = b->maxy[i];
        t->draw = q->draw[i];
        t->tri = q->tri[i];
        t->flags = (uint32_t)b->flags[i];
        for (int k = 0; k < 3; k++) {
            t->c[k] = b->c[k][i];
            t->dx[k] = b->dx[k][i];
            t->dy[k] = b->dy[k][i];
            t->n1[k] = b->n1[k][i];
            t->n2[k] = b->n2[k][i];
            t->nw[k] = b->nw[k][i];
        }
        t->za = b->za[i];
        t->zx = b->zx[i];
        t->zy = b->zy[i];
        ch->ntris++;
        ch->st.setup_tris++;
        bin_count(r, ch, t);
    }
    return 0;
}

typedef struct cv {
    float c[4];
    float b1, b2;
} cv;

static void cv_lerp(cv *o, const cv *in, const cv *out, float t)
{
    for (int k = 0; k < 4; k++) o->c[k] = in->c[k] + t * (out->c[k] - in->c[k]);
    o->b1 = in->b1 + t * (out->b1 - in->b1);
    o->b2 = in->b2 + t * (out->b2 - in->b2);
}

/* Sutherland-Hodgman in clip space against the planes in mask. An intersection is always
 * computed from the inside vertex towards the outside one, so an edge shared by two triangles
 * gives the same new vertex in both: clipping keeps meshes watertight. */
static int clip_tri(const lt_raster *r, rs_chunk *ch, const rs_vert *const vin[3], uint32_t mask, int cull,
                    uint32_t draw, uint32_t tri)
{
    cv buf[2][3 + NPLANES];
    int n = 3;
    static const float b1s[3] = {0, 1, 0}, b2s[3] = {0, 0, 1};
    for (int k = 0; k < 3; k++) {
        memcpy(buf[0][k].c, vin[k]->c, sizeof buf[0][k].c);
        buf[0][k].b1 = b1s[k];
        buf[0][k].b2 = b2s[k];
    }
    int cur = 0;
    for (int p = 0; p < 7; p++) {
        if (!(mask & (OC_NEAR << p))) continue;
        cv *src = buf[cur], *dst = buf[cur ^ 1];
        int m = 0;
        for (int i = 0; i < n; i++) {
            const cv *a = &src[(i + n - 1) % n], *b = &src[i];
            float da = plane_dist(p, a->c, r->gx, r->gy), db = plane_dist(p, b->c, r->gx, r->gy);
            int ina = da >= 0.0f, inb = db >= 0.0f;
            if (ina != inb) {
                if (ina) cv_lerp(&dst[m++], a, b, da / (da - db));
                else cv_lerp(&dst[m++], b, a, db / (db - da));
            }
            if (inb) dst[m++] = *b;
        }
        n = m;
        cur ^= 1;
        if (n < 3) return 0;
    }
    sv s[3 + NPLANES];
    for (int i = 0; i < n; i++) {
        snap(r, buf[cur][i].c, &s[i].s.X, &s[i].s.Y, &s[i].s.z, &s[i].s.iw);
        s[i].b1 = buf[cur][i].b1;
        s[i].b2 = buf[cur][i].b2;
    }
    for (int i = 1; i + 1 < n; i++) {
        const snapv *t3[3] = {&s[0].s, &s[i].s, &s[i + 1].s};
        int64_t area = area2(t3[0], t3[1], t3[2]);
        if (area == 0) {
            ch->st.degenerate++;
            continue;
        }
        /* front faces are counter-clockwise in NDC, which is area < 0 with y pointing down */
        if (cull && area > 0) {
            ch->st.culled++;
            continue;
        }
        const double bc[6] = {s[0].b1, s[0].b2, s[i].b1, s[i].b2, s[i + 1].b1, s[i + 1].b2};
        if (setup_tri(r, ch, t3, bc, draw, tri) != 0) return -1;
    }
    return 0;
}

static void setup_task(void *ctx, int ci, int worker)
{
    (void)worker;
    lt_raster *r = ctx;
    rs_chunk *ch = &r->chunks[ci];
    memset(&ch->st, 0, sizeof ch->st);
    memset(ch->counts, 0, (size_t)(r->ntiles + 1) * sizeof *ch->counts);
    ch->ntris = 0;
    ch->nentries = 0;
    ch->overflow = 0;
    if (ch->t0 >= ch->t1) return;
    int d = 0;
    const int batched = r->setup_batch != NULL;
    rs_pend q;
    q.n = 0;
    q.b.width = r->cfg.width;
    q.b.height = r->cfg.height;
    q.b.tshift = r->tshift;
    /* one draw's run of triangles at a time, with its vertex base, index pointer, cull flag and
     * the drop counters in locals: the stores of setup then cannot force reloads of them */
    for (uint64_t g = ch->t0; g < ch->t1;) {
        while (g >= r->tbase[d + 1]) d++;
        const lt_raster_draw *dr = &r->draws[d];
        const uint64_t gend = ch->t1 < r->tbase[d + 1] ? ch->t1 : r->tbase[d + 1];
        const rs_vert *vb = &r->verts[r->vbase[d]];
        const uint32_t nv = dr->nv;
        const int cull = dr->cull_back;
        uint32_t t = (uint32_t)(g - r->tbase[d]);
        const uint32_t *ix = &dr->indices[3 * (size_t)t];
        uint64_t bad = 0, nonfinite = 0, outside = 0, degenerate = 0, culled = 0;
        int rc = 0;
        ch->st.tris_in += gend - g;
        for (; g < gend; g++, t++, ix += 3) {
            const uint32_t i0 = ix[0], i1 = ix[1], i2 = ix[2];
            if (i0 >= nv || i1 >= nv || i2 >= nv) {
                bad++;
                continue;
            }
            const rs_vert *vv[3] = {&vb[i0], &vb[i1], &vb[i2]};
            const uint32_t o0 = vv[0]->oc, o1 = vv[1]->oc, o2 = vv[2]->oc;
            if ((o0 | o1 | o2) & OC_NAN) {
                nonfinite++;
                continue;
            }
            if (o0 & o1 & o2 & OC_REJECT) {
                outside++;
                continue;
            }
            const uint32_t clip = (o0 | o1 | o2) & OC_CLIP;
            if (clip) {
                ch->st.clipped++;
                /* the batch first: triangles are stored in submission order */
                rc = flush(r, ch, &q);
                if (rc == 0) rc = clip_tri(r, ch, vv, clip, cull, (uint32_t)d, t);
            } else {
                /* cull before touching anything else: about half of a closed mesh goes here */
                const snapv *p[3] = {&vv[0]->s, &vv[1]->s, &vv[2]->s};
                const int64_t area = area2(p[0], p[1], p[2]);
                if (area == 0) {
                    degenerate++;
                    continue;
                }
                if (cull && area > 0) {
                    culled++;
                    continue;
                }
                if (!batched) {
                    rc = setup_tri(r, ch, p, NULL, (uint32_t)d, t);
                } else {
                    const int i = q.n++;
                    for (int k = 0; k < 3; k++) {
                        q.p[i][k] = p[k];
                        q.b.X[k][i] = p[k]->X;
                        q.b.Y[k][i] = p[k]->Y;
                        q.b.z[k][i] = p[k]->z;
                        q.b.iw[k][i] = p[k]->iw;
                    }
                    q.draw[i] = (uint32_t)d;
                    q.tri[i] = t;
                    if (q.n == LT_RS_BATCH) rc = flush(r, ch, &q);
                }
            }
            if (rc != 0) break; /* array full: the caller grows it and runs the chunk again */
        }
        ch->st.bad_index += bad;
        ch->st.nonfinite += nonfinite;
        ch->st.outside += outside;
        ch->st.degenerate += degenerate;
        ch->st.culled += culled;
        if (rc != 0) return;
    }
    (void)flush(r, ch, &q); /* on overflow it has set ch->overflow */
}

static void bin_task(void *ctx, int ci, int worker)
{
    (void)worker;
    lt_raster *r = ctx;
    rs_chunk *ch = &r->chunks[ci];
    uint32_t sum = 0;
    for (int i = 0; i <= r->ntiles; i++) {
        uint32_t c = ch->counts[i];
        ch->counts[i] = sum;
        sum += c;
    }
    /* counts[i] is now the start of tile i; filling advances it to the start of tile i + 1 */
    for (size_t i = 0; i < ch->ntris; i++) {
        const lt_rs_tri *t = &ch->tris[i];
        const int sh = r->tshift;
        int tx0 = t->minx >> sh, tx1 = t->maxx >> sh, ty0 = t->miny >> sh, ty1 = t->maxy >> sh;
        if (t->flags & LT_RS_SMALL) {
            ch->entries[ch->counts[ty0 * r->tiles_x + tx0]++] = (uint32_t)i;
            continue;
        }
        for (int ty = ty0; ty <= ty1; ty++)
            for (int tx = tx0; tx <= tx1; tx++) ch->entries[ch->counts[ty * r->tiles_x + tx]++] = (uint32_t)i;
    }
    for (int i = r->ntiles; i > 0; i--) ch->counts[i] = ch->counts[i - 1];
    ch->counts[0] = 0;
}

/* Setup then binning of one chunk in one task: binning reads only its own chunk's triangles and
 * counts, so no barrier between the two is needed, and a frame pays one fork/join for both. A
 * chunk whose triangle array fills (clipping can make up to 8 of one) grows it and runs again. */
static void setup_bin_task(void *ctx, int ci, int worker)
{
    lt_raster *r = ctx;
    rs_chunk *ch = &r->chunks[ci];
    ch->failed = 0;
    setup_task(ctx, ci, worker);
    while (ch->overflow) {
        if (grow((void **)&ch->tris, &ch->cap, ch->cap * 2, sizeof *ch->tris) != 0) {
            ch->failed = 1;
            return;
        }
        setup_task(ctx, ci, worker);
    }
    if (ch->nentries > 0xffffffffu || grow((void **)&ch->entries, &ch->ecap, ch->nentries, sizeof *ch->entries) != 0) {
        ch->failed = 1;
        return;
    }
    bin_task(ctx, ci, worker);
}

static void run_pool(lt_pool *pool, int count, lt_pool_fn fn, void *ctx)
{
    if (pool) lt_pool_for(pool, count, fn, ctx);
    else
        for (int i = 0; i < count; i++) fn(ctx, i, 0);
}

/* ---- fixed mode (raster/fixed.h) ---- */

/* The snapped vertices as lt_rfx_vert (float allowed: this is the host's side of the integer
 * boundary), and the triangle counts of the frame. */
static int fixed_setup(lt_raster *r)
{
    const size_t nv = (size_t)r->nv_total;
    if (grow((void **)&r->fxv, &r->fxcap, nv ? nv : 1, sizeof *r->fxv) != 0) {
        r->nchunks = 0;
        return -1;
    }
    for (size_t i = 0; i < nv; i++) {
        const rs_vert *s = &r->verts[i];
        lt_rfx_vert *o = &r->fxv[i];
        o->x = LT_RFX_INVALID;
        o->y = o->z = o->iw = 0;
        if (s->oc & (OC_CLIP | OC_NAN)) continue;
        double iw = lt_rs_clampd(s->s.iw * LT_RFX_IW_ONE, 0.0, 2147483647.0);
        int32_t w = (int32_t)lt_rs_round_even(iw);
        if (w < 1 || w > (1 << 30) || s->s.X < -LT_RFX_COORD_MAX || s->s.X > LT_RFX_COORD_MAX ||
            s->s.Y < -LT_RFX_COORD_MAX || s->s.Y > LT_RFX_COORD_MAX)
            continue;
        o->x = s->s.X;
        o->y = s->s.Y;
        o->z = (int32_t)lt_rs_round_even(s->s.z * LT_RASTER_DEPTH_ONE);
        o->iw = w;
    }
    for (int d = 0; d < r->ndraws; d++) {
        const lt_raster_draw *dr = &r->draws[d];
        const lt_rfx_vert *v = &r->fxv[r->vbase[d]];
        r->st.tris_in += dr->nt;
        for (uint32_t t = 0; t < dr->nt; t++) {
            const uint32_t *ix = &dr->indices[3 * (size_t)t];
            if (ix[0] >= dr->nv || ix[1] >= dr->nv || ix[2] >= dr->nv) {
                r->st.bad_index++;
                continue;
            }
            if (v[ix[0]].x == LT_RFX_INVALID || v[ix[1]].x == LT_RFX_INVALID || v[ix[2]].x == LT_RFX_INVALID) {
                r->st.clipped++; /* the fixed mode drops what would need clipping */
                continue;
            }
            r->st.setup_tris++;
        }
    }
    r->nchunks = 0;
    r->st.bin_ms = 0;
    return 0;
}

/* One tile: every draw's triangles through lt_rfx_draw into the view, then the barycentrics of
 * each covered pixel and the packed list, as the float resolve hands them over. */
static void fixed_tile(lt_raster *r, int tile, int worker, const lt_raster_view *out)
{
    int x0, y0, x1, y1;
    lt_raster_tile_rect(r, tile, &x0, &y0, &x1, &y1);
    const size_t S = (size_t)out->stride;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            size_t o = (size_t)(y - y0) * S + (size_t)(x - x0);
            out->depth[o] = LT_RASTER_DEPTH_CLEAR;
            out->draw[o] = out->tri[o] = LT_RASTER_NONE;
            out->b1[o] = out->b2[o] = 0.0f;
        }
    lt_rfx_count c = {0, 0, 0, 0};
    for (int d = 0; d < r->ndraws; d++) {
        const lt_raster_draw *dr = &r->draws[d];
        lt_rfx_draw(&r->fxv[r->vbase[d]], dr->nv, dr->indices, dr->nt, dr->cull_back, (uint32_t)d, x0, y0, x1, y1, S,
                    out->depth, out->draw, out->tri, &c);
    }
    r->ws[worker].fragments += c.fragments;
    int n = 0;
    uint32_t one = 0xfffffffeu;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            size_t o = (size_t)(y - y0) * S + (size_t)(x - x0);
            const uint32_t d = out->draw[o];
            if (d == LT_RASTER_NONE) continue;
            const lt_rfx_vert *v = &r->fxv[r->vbase[d]];
            const uint32_t *ix = &r->draws[d].indices[3 * (size_t)out->tri[o]];
            int32_t b[2];
            lt_rfx_bary(&v[ix[0]], &v[ix[1]], &v[ix[2]], x, y, b);
            /* exact: b has at most 24 significant bits (lt_rfx_round24) */
            out->b1[o] = (float)b[0] * (1.0f / 1073741824.0f);
            out->b2[o] = (float)b[1] * (1.0f / 1073741824.0f);
            if (out->cov) out->cov[n++] = (int32_t)o;
            one = one == 0xfffffffeu || one == d ? d : LT_RASTER_NONE;
        }
    if (out->cov) {
        *out->ncov = n;
        *out->one = one == 0xfffffffeu ? LT_RASTER_NONE : one;
    }
}

const lt_rfx_vert *lt_raster_fixed_verts(const lt_raster *r, size_t *n)
{
    if (!r->cfg.fixed) return NULL;
    if (n) *n = (size_t)r->nv_total;
    return r->fxv;
}

int lt_raster_setup(lt_raster *r, const lt_raster_camera *cam, const lt_raster_draw *draws, int ndraws,
                    lt_pool *pool)
{
    uint64_t t0 = lt_clock_ns();
    memset(&r->st, 0, sizeof r->st);
    r->kernel = kernel_for(lt_simd_active());
    r->resolve = resolve_for(lt_simd_active());
    r->setup_batch = setup_batch_for(lt_simd_active());
    for (int i = 0; i < r->cfg.workers; i++) r->ws[i].fragments = 0;
    r->draws = draws;
    r->ndraws = ndraws < 0 ? 0 : ndraws;
    if (r->ndraws + 1 > r->dcap) {
        size_t n = (size_t)r->ndraws + 1;
        uint64_t *vb = lt_realloc(r->vbase, n * sizeof *vb), *tb = vb ? lt_realloc(r->tbase, n * sizeof *tb) : NULL;
        if (vb) r->vbase = vb;
        if (tb) r->tbase = tb;
        float *mv = tb ? lt_realloc(r->mvp, n * 16 * sizeof *mv) : NULL;
        if (!mv) goto fail;
        r->mvp = mv;
        r->dcap = r->ndraws + 1;
    }
    double pv[16], P[16], V[16];
    for (int i = 0; i < 16; i++) {
        P[i] = cam->proj[i];
        V[i] = cam->view[i];
    }
    mat_mul_d(pv, P, V);
    uint64_t nv = 0, nt = 0;
    for (int d = 0; d < r->ndraws; d++) {
        r->vbase[d] = nv;
        r->tbase[d] = nt;
        nv += draws[d].nv;
        nt += draws[d].nt;
        double M[16], mvp[16];
        for (int i = 0; i < 16; i++) M[i] = draws[d].model[i];
        mat_mul_d(mvp, pv, M);
        for (int i = 0; i < 16; i++) r->mvp[d * 16 + i] = (float)mvp[i];
    }
    r->vbase[r->ndraws] = nv;
    r->tbase[r->ndraws] = nt;
    r->nv_total = nv;
    r->nt_total = nt;
    if (grow((void **)&r->verts, &r->vcap, (size_t)nv, sizeof *r->verts) != 0) goto fail;
    int threads = pool ? lt_pool_threads(pool) : 1;
    r->vpieces = nv ? threads * 4 : 0;
    run_pool(pool, r->vpieces, vertex_task, r);
    uint64_t t1 = lt_clock_ns();
    r->st.vertex_ms = (double)(t1 - t0) / 1e6;
    if (r->cfg.fixed) return fixed_setup(r);

    /* setup and binning: chunks of the triangle sequence, each kept in submission order */
    int nch = threads > 1 ? threads * 2 : 1;
    while ((uint64_t)nch * CHUNK_MAX_TRIS < nt && nch < MAX_CHUNKS) nch++;
    if ((uint64_t)nch * CHUNK_MAX_TRIS < nt) goto fail;
    if (nch > MAX_CHUNKS) nch = MAX_CHUNKS;
    r->nchunks = nch;
    for (int c = 0; c < nch; c++) {
        rs_chunk *ch = &r->chunks[c];
        ch->t0 = nt * (uint64_t)c / (uint64_t)nch;
        ch->t1 = nt * (uint64_t)(c + 1) / (uint64_t)nch;
        if (!ch->counts) {
            ch->counts = lt_malloc((size_t)(r->ntiles + 1) * sizeof *ch->counts);
            if (!ch->counts) goto fail;
        }
        size_t want = (size_t)(ch->t1 - ch->t0) + 16;
        if (grow((void **)&ch->tris, &ch->cap, want, sizeof *ch->tris) != 0) goto fail;
    }
    run_pool(pool, nch, setup_bin_task, r);
    for (int c = 0; c < nch; c++)
        if (r->chunks[c].failed) goto fail;
    size_t maxlist = 0;
    for (int t = 0; t < r->ntiles; t++) {
        size_t n = 0;
        for (int c = 0; c < nch; c++) n += r->chunks[c].counts[t + 1] - r->chunks[c].counts[t];
        if (n > maxlist) maxlist = n;
    }
    for (int i = 0; i < r->cfg.workers; i++) {
        rs_worker *w = &r->ws[i];
        size_t cap = w->lcap;
        if (grow((void **)&w->list, &cap, maxlist, sizeof *w->list) != 0) goto fail;
        cap = w->lcap;
        if (grow((void **)&w->refs, &cap, maxlist, sizeof *w->refs) != 0) goto fail;
        w->lcap = cap;
    }
    for (int c = 0; c < nch; c++) {
        const lt_raster_stats *s = &r->chunks[c].st;
        r->st.tris_in += s->tris_in;
        r->st.bad_index += s->bad_index;
        r->st.nonfinite += s->nonfinite;
        r->st.outside += s->outside;
        r->st.clipped += s->clipped;
        r->st.culled += s->culled;
        r->st.degenerate += s->degenerate;
        r->st.no_pixel += s->no_pixel;
        r->st.setup_tris += s->setup_tris;
        r->st.bin_entries += r->chunks[c].nentries;
    }
    r->st.vertex_ms = (double)(t1 - t0) / 1e6;
    r->st.bin_ms = (double)(lt_clock_ns() - t1) / 1e6;
    return 0;
fail:
    r->nchunks = 0;
    return -1;
}

/* ---- tiles ---- */

static lt_rs_kernel_fn kernel_for(lt_simd_backend b) { return LT_SIMD_PICK(b, lt_rs_kernel); }

static lt_rs_resolve_fn resolve_for(lt_simd_backend b) { return LT_SIMD_PICK(b, lt_rs_resolve); }

/* The batched setup where it was measured to pay (callgrind, chart128, one frame, setup_task:
 * avx2 238.7 M instructions per triangle at a time -> 170.2 M batched). Elsewhere each triangle
 * goes through setup_tri as before: batched, the scalar backend (whose lanes are loops) took
 * 922 M, and sse2 (no 32-bit multiply, blend or 64-bit compare) 248 M; neon is not measured yet
 * (no callgrind for it here). Every backend's batch is built and tested bit for bit
 * (test_raster_batch), and both ways give the same records. */
static lt_rs_setup_batch_fn setup_batch_for(lt_simd_backend b)
{
#ifdef LT_HAVE_AVX2
    if (b == LT_SIMD_AVX2) return lt_rs_setup_batch_avx2;
#endif
    (void)b;
    return NULL;
}

void lt_raster_tile_into(lt_raster *r, int tile, int worker, const lt_raster_view *out)
{
    if (tile < 0 || tile >= r->ntiles || worker < 0 || worker >= r->cfg.workers) return;
    if (r->cfg.fixed) {
        fixed_tile(r, tile, worker, out);
        return;
    }
    rs_worker *w = &r->ws[worker];
    const int T = r->T;
    int x0, y0, x1, y1;
    lt_raster_tile_rect(r, tile, &x0, &y0, &x1, &y1);
    int n = 0;
    for (int c = 0; c < r->nchunks; c++) {
        const rs_chunk *ch = &r->chunks[c];
        for (uint32_t e = ch->counts[tile]; e < ch->counts[tile + 1]; e++) {
            uint32_t i = ch->entries[e];
            w->list[n] = &ch->tris[i];
            w->refs[n] = (uint32_t)c << LT_RS_REF_CHUNK_SHIFT | i;
            n++;
        }
    }
    lt_rs_job job = {T, x0, y0, w->list, w->refs, n, w->depth, w->ref, w->overdraw, 0};
    r->kernel(&job); /* clears the tile buffers first */
    w->fragments += job.fragments;

    /* resolve: ids, perspective-correct barycentrics and depth for each pixel, once */
    const lt_rs_tri *ctris[MAX_CHUNKS];
    for (int c = 0; c < r->nchunks; c++) ctris[c] = r->chunks[c].tris;
    const size_t S = (size_t)out->stride;
    lt_rs_resolve_job rj = {T, x0, y0, x1, y1, w->ref, w->depth, ctris, out->draw, out->tri, out->depth, out->b1, out->b2, S,
                            out->cov, out->ncov, out->one};
    r->resolve(&rj);
    if (w->overdraw && out->overdraw)
        for (int y = y0; y < y1; y++)
            memcpy(&out->overdraw[(size_t)(y - y0) * S], &w->overdraw[(size_t)(y - y0) * (size_t)T],
                   (size_t)(x1 - x0) * sizeof *out->overdraw);
}

void lt_raster_tile(lt_raster *r, int tile, int worker)
{
    lt_raster_vis *v = &r->vis;
    if (!v->draw || tile < 0 || tile >= r->ntiles) return;
    int x0, y0, x1, y1;
    lt_raster_tile_rect(r, tile, &x0, &y0, &x1, &y1);
    const size_t W = (size_t)v->width, o0 = (size_t)y0 * W + (size_t)x0;
    lt_raster_view out = {v->draw + o0, v->tri + o0, v->b1 + o0, v->b2 + o0, v->depth + o0,
                          v->overdraw ? v->overdraw + o0 : NULL, v->width, NULL, NULL, NULL};
    lt_raster_tile_into(r, tile, worker, &out);
}

typedef struct { lt_raster *r; } run_ctx;

static void tile_task(void *ctx, int tile, int worker) { lt_raster_tile(((run_ctx *)ctx)->r, tile, worker); }

void lt_raster_run(lt_raster *r, lt_pool *pool)
{
    uint64_t t0 = lt_clock_ns();
    run_ctx c = {r};
    if (pool && lt_pool_threads(pool) > r->cfg.workers) pool = NULL; /* not enough scratch slots */
    run_pool(pool, r->ntiles, tile_task, &c);
    r->st.raster_ms = (double)(lt_clock_ns() - t0) / 1e6;
}

lt_raster_stats lt_raster_stats_get(const lt_raster *r)
{
    lt_raster_stats s = r->st;
    s.fragments = 0;
    for (int i = 0; i < r->cfg.workers; i++) s.fragments += r->ws[i].fragments;
    return s;
}

/* ---- matrices ---- */

void lt_raster_mat_identity(float m[16])
{
    for (int i = 0; i < 16; i++) m[i] = (i % 5 == 0) ? 1.0f : 0.0f;
}

void lt_raster_mat_mul(float out[16], const float a[16], const float b[16])
{
    double A[16], B[16], O[16];
    for (int i = 0; i < 16; i++) {
        A[i] = a[i];
        B[i] = b[i];
    }
    mat_mul_d(O, A, B);
    for (int i = 0; i < 16; i++) out[i] = (float)O[i];
}

void lt_raster_mat_perspective(float m[16], double fovy_deg, double aspect, double znear, double zfar)
{
    double f = 1.0 / tan(fovy_deg * 3.14159265358979323846 / 360.0);
    for (int i = 0; i < 16; i++) m[i] = 0.0f;
    m[0] = (float)(f / aspect);
    m[5] = (float)f;
    m[10] = (float)((zfar + znear) / (znear - zfar));
    m[11] = -1.0f;
    m[14] = (float)(2.0 * zfar * znear / (znear - zfar));
}

static void norm3(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (l > 0) {
        v[0] /= l;
        v[1] /= l;
        v[2] /= l;
    }
}

void lt_raster_mat_look_at(float m[16], const float eye[3], const float target[3], const float up[3])
{
    double f[3] = {(double)target[0] - eye[0], (double)target[1] - eye[1], (double)target[2] - eye[2]};
    norm3(f);
    double s[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
    norm3(s);
    double u[3] = {s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]};
    double e[3] = {eye[0], eye[1], eye[2]};
    float out[16] = {(float)s[0], (float)u[0], (float)-f[0], 0, (float)s[1], (float)u[1], (float)-f[1], 0,
                     (float)s[2], (float)u[2], (float)-f[2], 0,
                     (float)-(s[0] * e[0] + s[1] * e[1] + s[2] * e[2]),
                     (float)-(u[0] * e[0] + u[1] * e[1] + u[2] * e[2]),
                     (float)(f[0] * e[0] + f[1] * e[1] + f[2] * e[2]), 1};
    memcpy(m, out, sizeof out);
}

void lt_raster_mat_translate_scale(float m[16], float tx, float ty, float tz, float s)
{
    lt_raster_mat_identity(m);
    m[0] = m[5] = m[10] = s;
    m[12] = tx;
    m[13] = ty;
    m[14] = tz;
}
