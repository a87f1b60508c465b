/* raster/tile.simd.c: the per-tile kernel, one source compiled per SIMD backend.
 *
 * In the manner of llvmpipe's lp_rast_tri_tmp.h: per triangle, the part of its bounding box in
 * the tile is classified against each edge (rejected, trivially inside, or partial); the
 * rectangle is then walked in 8x8 blocks, each again rejected, accepted whole, or tested pixel
 * by pixel with the edge functions in SIMD lanes (LT_W consecutive pixels of a row). All of it is
 * integer arithmetic, so every backend gives the same bits. Edges too long for 32-bit lanes
 * (LT_RS_BIG, only for vertices hundreds of thousands of pixels away) use a scalar 64-bit loop. */
#include "platform/simd.h"
#include "raster/raster_internal.h"

#if LT_RS_BLOCK % LT_W != 0
#error "block width must be a multiple of the SIMD width"
#endif

static inline int32_t wrap32(int64_t v) { return (int32_t)(uint32_t)(uint64_t)v; }

typedef struct edge32 {
    int32_t e, sx, sy; /* value at the block origin, step per +x pixel, per +y pixel */
} edge32;

/* The tile buffers in locals: stores through them then cannot force reloads of job's fields. */
typedef struct tilebuf {
    int32_t *depth, *ref, *overdraw;
    int T;
} tilebuf;

static inline tilebuf tilebuf_of(const lt_rs_job *job)
{
    tilebuf b = {job->depth, (int32_t *)(void *)job->ref, (int32_t *)(void *)job->overdraw, job->T};
    return b;
}

/* Depth test and write for the lanes in cov (all ones = candidate). The caller counts the
 * fragments by subtracting cov (-1 per covered lane) from a lane counter, summed once at the
 * end: no per-vector popcount (SSE2 and NEON baselines have none). */
static inline void frag(const tilebuf *b, int off, lt_vi cov, lt_vi z, lt_vi refv)
{
    int32_t *dp = b->depth + off, *rp = b->ref + off;
    lt_vi zb = lt_vi_load(dp);
    lt_vi pass = lt_vi_and(cov, lt_vi_lt(z, zb));
    lt_vi_store(dp, lt_vi_select(pass, z, zb));
    lt_vi_store(rp, lt_vi_select(pass, refv, lt_vi_load(rp)));
    if (b->overdraw) {
        int32_t *op = b->overdraw + off;
        lt_vi_store(op, lt_vi_sub(lt_vi_load(op), cov));
    }
}

/* Sum of the lanes of a fragment counter (each lane at most 64 * 64). */
static inline uint64_t lanes_sum(lt_vi cnt)
{
    int32_t l[LT_W];
    lt_vi_storeu(l, cnt);
    int32_t s = 0;
    for (int i = 0; i < LT_W; i++) s += l[i];
    return (uint64_t)(uint32_t)s;
}

/* The crop (rows r0..r1, lane groups from c0 to c1 inclusive, within the 8x8 block) skips pixels
 * outside the triangle's bounding box; coverage there is zero either way. */
typedef struct crop { int r0, r1, c0, c1; } crop;

static void block_full(lt_rs_job *job, int bx, int by, int32_t z0, int32_t zx, int32_t zy, lt_vi refv, crop k)
{
    const tilebuf b = tilebuf_of(job);
    const int T = b.T;
    lt_vi ones = lt_vi_set1(-1);
    lt_vi zlane = lt_vi_mullo(lt_vi_iota(), lt_vi_set1(zx));
    int n = 0;
    for (int r = k.r0; r <= k.r1; r++) {
        int32_t zr = (int32_t)((uint32_t)z0 + (uint32_t)zy * (uint32_t)r);
        for (int v = k.c0; v <= k.c1; v += LT_W) {
            int32_t zv = (int32_t)((uint32_t)zr + (uint32_t)zx * (uint32_t)v);
            lt_vi z = lt_vi_add(lt_vi_set1(zv), zlane);
            frag(&b, (by + r) * T + bx + v, ones, z, refv);
            n += LT_W;
        }
    }
    job->fragments += (uint64_t)n;
}

static inline int32_t at(const edge32 *e, int c, int r)
{
    return (int32_t)((uint32_t)e->e + (uint32_t)e->sx * (uint32_t)c + (uint32_t)e->sy * (uint32_t)r);
}

static void block_partial(lt_rs_job *job, int bx, int by, const edge32 *ed, int32_t z0, int32_t zx, int32_t zy,
                          lt_vi refv, crop k)
{
    const tilebuf b = tilebuf_of(job);
    const int T = b.T;
    lt_vi iota = lt_vi_iota();
    lt_vi zlane = lt_vi_mullo(iota, lt_vi_set1(zx));
    lt_vi e0 = lt_vi_add(lt_vi_set1(at(&ed[0], k.c0, k.r0)), lt_vi_mullo(iota, lt_vi_set1(ed[0].sx)));
    lt_vi e1 = lt_vi_add(lt_vi_set1(at(&ed[1], k.c0, k.r0)), lt_vi_mullo(iota, lt_vi_set1(ed[1].sx)));
    lt_vi e2 = lt_vi_add(lt_vi_set1(at(&ed[2], k.c0, k.r0)), lt_vi_mullo(iota, lt_vi_set1(ed[2].sx)));
    lt_vi s0 = lt_vi_set1(ed[0].sy), s1 = lt_vi_set1(ed[1].sy), s2 = lt_vi_set1(ed[2].sy);
    lt_vi w0 = lt_vi_set1((int32_t)((uint32_t)ed[0].sx * LT_W));
    lt_vi w1 = lt_vi_set1((int32_t)((uint32_t)ed[1].sx * LT_W));
    lt_vi w2 = lt_vi_set1((int32_t)((uint32_t)ed[2].sx * LT_W));
    lt_vi ones = lt_vi_set1(-1), cnt = lt_vi_zero();
    for (int r = k.r0; r <= k.r1; r++) {
        int32_t zr = (int32_t)((uint32_t)z0 + (uint32_t)zy * (uint32_t)r);
        lt_vi a0 = e0, a1 = e1, a2 = e2;
        for (int v = k.c0; v <= k.c1; v += LT_W) {
            /* sign bit set where any edge function is negative: outside */
            lt_vi out = lt_vi_sra(lt_vi_or(lt_vi_or(a0, a1), a2), 31);
            if (lt_vi_movemask(out) != (1 << LT_W) - 1) {
                int32_t zv = (int32_t)((uint32_t)zr + (uint32_t)zx * (uint32_t)v);
                lt_vi z = lt_vi_add(lt_vi_set1(zv), zlane);
                lt_vi cov = lt_vi_xor(out, ones);
                frag(&b, (by + r) * T + bx + v, cov, z, refv);
                cnt = lt_vi_sub(cnt, cov);
            }
            a0 = lt_vi_add(a0, w0);
            a1 = lt_vi_add(a1, w1);
            a2 = lt_vi_add(a2, w2);
        }
        e0 = lt_vi_add(e0, s0);
        e1 = lt_vi_add(e1, s1);
        e2 = lt_vi_add(e2, s2);
    }
    job->fragments += lanes_sum(cnt);
}

/* Exact 64-bit loop for triangles with very long edges: scalar, rare. */
static void rect_big(lt_rs_job *job, const lt_rs_tri *t, uint32_t ref, int x0, int y0, int x1, int y1)
{
    const int T = job->T;
    uint64_t n = 0;
    for (int y = y0; y <= y1; y++) {
        int64_t py = job->ty + y - t->oy;
        for (int x = x0; x <= x1; x++) {
            int64_t px = job->tx + x - t->ox;
            int in = 1;
            for (int k = 0; k < 3; k++)
                if (t->c[k] + (int64_t)t->dx[k] * py - (int64_t)t->dy[k] * px < 0) in = 0;
            if (!in) continue;
            n++;
            int32_t z = wrap32((int64_t)((uint64_t)t->za + (uint64_t)t->zx * (uint64_t)px + (uint64_t)t->zy * (uint64_t)py));
            int o = y * T + x;
            if (job->overdraw) job->overdraw[o]++;
            if (z < job->depth[o]) {
                job->depth[o] = z;
                job->ref[o] = ref;
            }
        }
    }
    job->fragments += n;
}

/* The small-triangle path (LT_RS_SMALL): the whole bounding box is at most 16x16 pixels and lies
 * in this tile (the only one it was binned to), and its edges are shorter than 17 * 16 subpixels,
 * so every edge value over the box fits int32. One pass over the box rows from its lane-aligned
 * corner (one or two vectors per row with 8 lanes), with no classification against the tile and
 * no 64-bit arithmetic. Each pixel gets the exact edge and depth values of the general path (the
 * same integers modulo 2^32), so the bits are the same. */
static void raster_small(lt_rs_job *job, const lt_rs_tri *t, uint32_t ref)
{
    const int x0 = t->minx - job->tx, y0 = t->miny - job->ty, x1 = t->maxx - job->tx, y1 = t->maxy - job->ty;
    const int cx0 = x0 & ~(LT_W - 1);
    const uint32_t ox = (uint32_t)(cx0 - x0); /* -(0..LT_W-1) modulo 2^32: the anchor is (x0, y0) */
    const int32_t zx = wrap32(t->zx), zy = wrap32(t->zy);
    if (x1 - cx0 >= LT_W) {
        /* more than one vector per row: the general box walk */
        edge32 eb[3];
        for (int k = 0; k < 3; k++) {
            eb[k].sx = -t->dy[k];
            eb[k].sy = t->dx[k];
            eb[k].e = (int32_t)((uint32_t)wrap32(t->c[k]) + (uint32_t)eb[k].sx * ox);
        }
        const int32_t zb = (int32_t)((uint32_t)wrap32(t->za) + (uint32_t)zx * ox);
        const crop ck = {0, y1 - y0, 0, x1 - cx0};
        block_partial(job, cx0, y0, eb, zb, zx, zy, lt_vi_set1((int32_t)ref), ck);
        return;
    }
    /* one vector per row (every such box with 8 lanes, most with 4): lane i is pixel
     * (cx0 + i, y0 + r), at ox + i from the anchor in x and r in y */
    const tilebuf b = tilebuf_of(job);
    const lt_vi lx = lt_vi_add(lt_vi_iota(), lt_vi_set1((int32_t)ox));
    lt_vi e0 = lt_vi_add(lt_vi_set1(wrap32(t->c[0])), lt_vi_mullo(lx, lt_vi_set1(-t->dy[0])));
    lt_vi e1 = lt_vi_add(lt_vi_set1(wrap32(t->c[1])), lt_vi_mullo(lx, lt_vi_set1(-t->dy[1])));
    lt_vi e2 = lt_vi_add(lt_vi_set1(wrap32(t->c[2])), lt_vi_mullo(lx, lt_vi_set1(-t->dy[2])));
    lt_vi z = lt_vi_add(lt_vi_set1(wrap32(t->za)), lt_vi_mullo(lx, lt_vi_set1(zx)));
    const lt_vi s0 = lt_vi_set1(t->dx[0]), s1 = lt_vi_set1(t->dx[1]), s2 = lt_vi_set1(t->dx[2]), sz = lt_vi_set1(zy);
    const lt_vi refv = lt_vi_set1((int32_t)ref), ones = lt_vi_set1(-1);
    lt_vi cnt = lt_vi_zero();
    int off = y0 * b.T + cx0;
    for (int r = y0; r <= y1; r++, off += b.T) {
        const lt_vi out = lt_vi_sra(lt_vi_or(lt_vi_or(e0, e1), e2), 31);
        if (lt_vi_movemask(out) != (1 << LT_W) - 1) {
            const lt_vi cov = lt_vi_xor(out, ones);
            frag(&b, off, cov, z, refv);
            cnt = lt_vi_sub(cnt, cov);
        }
        e0 = lt_vi_add(e0, s0);
        e1 = lt_vi_add(e1, s1);
        e2 = lt_vi_add(e2, s2);
        z = lt_vi_add(z, sz);
    }
    job->fragments += lanes_sum(cnt);
}

static void raster_tri(lt_rs_job *job, const lt_rs_tri *t, uint32_t ref)
{
    if (t->flags & LT_RS_SMALL) {
        raster_small(job, t, ref);
        return;
    }
    const int T = job->T;
    int x0 = t->minx - job->tx, y0 = t->miny - job->ty;
    int x1 = t->maxx - job->tx, y1 = t->maxy - job->ty;
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > T - 1) x1 = T - 1;
    if (y1 > T - 1) y1 = T - 1;
    if (x0 > x1 || y0 > y1) return;
    const int cx0 = x0 & ~(LT_W - 1), cy0 = y0, cx1 = x1, cy1 = y1; /* the box, lane-aligned */
    /* Whole blocks: the block grid is aligned to the screen, so depth and coverage never depend
     * on the tile size. */
    x0 &= ~(LT_RS_BLOCK - 1);
    y0 &= ~(LT_RS_BLOCK - 1);
    x1 |= LT_RS_BLOCK - 1;
    y1 |= LT_RS_BLOCK - 1;
    const int64_t px0 = job->tx + x0 - t->ox, py0 = job->ty + y0 - t->oy;
    const int64_t w = x1 - x0, h = y1 - y0;
    edge32 ed[3];
    int partial = 0, big = 0;
    for (int k = 0; k < 3; k++) {
        int64_t sx = -(int64_t)t->dy[k], sy = t->dx[k];
        int64_t e = t->c[k] + sy * py0 + sx * px0;
        int64_t emax = e + (sx > 0 ? sx * w : 0) + (sy > 0 ? sy * h : 0);
        int64_t emin = e + (sx < 0 ? sx * w : 0) + (sy < 0 ? sy * h : 0);
        if (emax < 0) return;
        if (emin >= 0) {
            ed[k].e = ed[k].sx = ed[k].sy = 0;
            continue;
        }
        partial |= 1 << k;
        if (t->flags & LT_RS_BIG) {
            big = 1;
            ed[k].e = ed[k].sx = ed[k].sy = 0;
        } else {
            ed[k].e = (int32_t)e;
            ed[k].sx = (int32_t)sx;
            ed[k].sy = (int32_t)sy;
        }
    }
    if (big) {
        rect_big(job, t, ref, x0, y0, x1, y1);
        return;
    }
    const int32_t z0 = wrap32((int64_t)((uint64_t)t->za + (uint64_t)t->zx * (uint64_t)px0 + (uint64_t)t->zy * (uint64_t)py0));
    const int32_t zx = wrap32(t->zx), zy = wrap32(t->zy);
    const lt_vi refv = lt_vi_set1((int32_t)ref);
    const int B = LT_RS_BLOCK;
    if (cx1 - cx0 < 2 * B && cy1 - cy0 < 2 * B) {
        /* small box (lane-aligned in x, at most 16x16: nearly every chart triangle): one pass
         * over the box from its corner, without the 8x8 block classification, which costs more
         * than it saves at this size. Every pixel is evaluated exactly either way, so coverage
         * and depth are the same; the box lies inside the rectangle, so the 32-bit budget holds. */
        const uint32_t ox = (uint32_t)(cx0 - x0), oy = (uint32_t)(cy0 - y0);
        const int32_t zb = (int32_t)((uint32_t)z0 + (uint32_t)zx * ox + (uint32_t)zy * oy);
        crop ck = {0, cy1 - cy0, 0, cx1 - cx0};
        if (!partial) {
            block_full(job, cx0, cy0, zb, zx, zy, refv, ck);
            return;
        }
        edge32 eb[3];
        for (int k = 0; k < 3; k++) {
            eb[k] = ed[k];
            eb[k].e = (int32_t)((uint32_t)ed[k].e + (uint32_t)ed[k].sx * ox + (uint32_t)ed[k].sy * oy);
        }
        block_partial(job, cx0, cy0, eb, zb, zx, zy, refv, ck);
        return;
    }
    for (int by = y0; by <= y1; by += B) {
        for (int bx = x0; bx <= x1; bx += B) {
            uint32_t ox = (uint32_t)(bx - x0), oy = (uint32_t)(by - y0);
            int32_t zb = (int32_t)((uint32_t)z0 + (uint32_t)zx * ox + (uint32_t)zy * oy);
            crop ck = {cy0 > by ? cy0 - by : 0, cy1 < by + B - 1 ? cy1 - by : B - 1, cx0 > bx ? cx0 - bx : 0,
                      cx1 < bx + B - 1 ? cx1 - bx : B - 1};
            if (!partial) {
                block_full(job, bx, by, zb, zx, zy, refv, ck);
                continue;
            }
            edge32 eb[3];
            int reject = 0, part = 0;
            for (int k = 0; k < 3; k++) {
                eb[k] = ed[k];
                if (!(partial >> k & 1)) continue;
                int32_t e = (int32_t)((uint32_t)ed[k].e + (uint32_t)ed[k].sx * ox + (uint32_t)ed[k].sy * oy);
                int32_t sx7 = ed[k].sx * (B - 1), sy7 = ed[k].sy * (B - 1);
                int32_t emax = e + (sx7 > 0 ? sx7 : 0) + (sy7 > 0 ? sy7 : 0);
                int32_t emin = e + (sx7 < 0 ? sx7 : 0) + (sy7 < 0 ? sy7 : 0);
                if (emax < 0) {
                    reject = 1;
                    break;
                }
                if (emin >= 0) {
                    eb[k].e = eb[k].sx = eb[k].sy = 0;
                } else {
                    eb[k].e = e;
                    part = 1;
                }
            }
            if (reject) continue;
            if (!part)
                block_full(job, bx, by, zb, zx, zy, refv, ck);
            else
                block_partial(job, bx, by, eb, zb, zx, zy, refv, ck);
        }
    }
}

void LT_SIMD_FN(lt_rs_kernel)(lt_rs_job *job)
{
    /* clear: 0x7f7f7f7f is beyond every depth (at most 2^30 plus rounding); 0xffffffff is
     * LT_RASTER_NONE. Vector stores (T*T is a multiple of LT_W), not memset: its rep stos costs
     * one instruction per byte in the counts. */
    const int tt = job->T * job->T;
    const lt_vi far = lt_vi_set1(0x7f7f7f7f), none = lt_vi_set1(-1), zero = lt_vi_zero();
    for (int i = 0; i < tt; i += LT_W) {
        lt_vi_storeu(job->depth + i, far);
        lt_vi_storeu((int32_t *)(void *)(job->ref + i), none);
    }
    if (job->overdraw)
        for (int i = 0; i < tt; i += LT_W) lt_vi_storeu((int32_t *)(void *)(job->overdraw + i), zero);
    for (int i = 0; i < job->ntris; i++) raster_tri(job, job->tris[i], job->refs[i]);
}

/* ---- resolve: ids, perspective-correct barycentrics and depth, once per pixel ----
 *
 * IEEE float mul, add and div lane by lane, in the order of the scalar formula (no fma), so every
 * backend gives the bits of resolve_px. armv7 NEON flushes denormals in vector arithmetic, so it
 * keeps the scalar loop, as does the scalar backend (its emulated selects cost more than they save). */
static inline float clamp01(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

/* Appends a covered pixel to the left-packed list (lt_raster_view.cov). */
static inline void pack_px(const lt_rs_resolve_job *job, int o, uint32_t draw)
{
    job->cov[(*job->ncov)++] = o;
    if (*job->one == 0xfffffffeu) *job->one = draw;
    else if (*job->one != draw) *job->one = 0xffffffffu;
}

static inline void resolve_px(const lt_rs_resolve_job *job, size_t o, int x, int y, uint32_t ref, int32_t z)
{
    if (ref == 0xffffffffu) {
        job->draw[o] = job->tri[o] = 0xffffffffu;
        job->b1[o] = job->b2[o] = 0.0f;
        job->vdepth[o] = 0xffffffffu;
        return;
    }
    const lt_rs_tri *t = &job->chunk_tris[ref >> LT_RS_REF_CHUNK_SHIFT][ref & LT_RS_REF_INDEX_MASK];
    float fu = (float)(x - t->ox), fv = (float)(y - t->oy);
    float n1 = t->n1[0] + t->n1[1] * fu + t->n1[2] * fv;
    float n2 = t->n2[0] + t->n2[1] * fu + t->n2[2] * fv;
    float nw = t->nw[0] + t->nw[1] * fu + t->nw[2] * fv;
    float b1 = 0.0f, b2 = 0.0f;
    if (nw > 0.0f) {
        float rw = 1.0f / nw;
        b1 = clamp01(n1 * rw);
        b2 = clamp01(n2 * rw);
    }
    job->draw[o] = t->draw;
    job->tri[o] = t->tri;
    job->b1[o] = b1;
    job->b2[o] = b2;
    job->vdepth[o] = z < 0 ? 0u : z > (int32_t)(1u << 30) ? (1u << 30) : (uint32_t)z;
    if (job->cov) pack_px(job, (int)o, t->draw);
}

#if (defined(LT_SIMD_BACKEND_NEON) && !defined(__aarch64__)) || defined(LT_SIMD_BACKEND_SCALAR)
#define LT_RS_SCALAR_RESOLVE 1
#endif

#ifndef LT_RS_SCALAR_RESOLVE
static inline lt_vf vclamp01(lt_vf v)
{
    lt_vf zero = lt_vf_zero(), one = lt_vf_set1(1.0f);
    return lt_vf_select(lt_vf_gt(v, zero), lt_vf_select(lt_vf_lt(v, one), v, one), zero);
}
#endif

void LT_SIMD_FN(lt_rs_resolve)(const lt_rs_resolve_job *job)
{
    const int T = job->T, nx = job->x1 - job->x0;
    const int pack = job->cov != NULL;
    if (pack) {
        *job->ncov = 0;
        *job->one = 0xfffffffeu; /* none yet */
    }
    for (int y = job->y0; y < job->y1; y++) {
        const size_t ro = (size_t)(y - job->y0) * job->W;
        const uint32_t *lr = &job->ref[(size_t)(y - job->y0) * (size_t)T];
        const int32_t *ld = &job->depth[(size_t)(y - job->y0) * (size_t)T];
        int i = 0;
#ifndef LT_RS_SCALAR_RESOLVE
        const lt_vi none = lt_vi_set1(-1), iota = lt_vi_iota();
        const lt_vi zmax = lt_vi_set1((int32_t)(1u << 30)), zmin = lt_vi_zero();
        for (; i + LT_W <= nx; i += LT_W) {
            const size_t o = ro + (size_t)i;
            lt_vi rv = lt_vi_loadu((const int32_t *)(const void *)(lr + i));
            lt_vi zv = lt_vi_min(lt_vi_max(lt_vi_loadu(ld + i), zmin), zmax);
            lt_vi_storeu((int32_t *)(void *)(job->vdepth + o), lt_vi_select(lt_vi_eq(rv, none), none, zv));
            const int covered = ~lt_vi_movemask(lt_vi_eq(rv, none)) & ((1 << LT_W) - 1);
            int todo = covered;
            lt_vi dv = none, tv = none;
            lt_vf b1 = lt_vf_zero(), b2 = lt_vf_zero();
            while (todo) {
                const uint32_t ref = lr[i + __builtin_ctz((unsigned)todo)];
                const lt_rs_tri *t = &job->chunk_tris[ref >> LT_RS_REF_CHUNK_SHIFT][ref & LT_RS_REF_INDEX_MASK];
                lt_vi m = lt_vi_eq(rv, lt_vi_set1((int32_t)ref));
                todo &= ~lt_vi_movemask(m);
                lt_vf fu = lt_vi_to_vf(lt_vi_add(iota, lt_vi_set1(job->x0 + i - t->ox)));
                lt_vf fv = lt_vf_set1((float)(y - t->oy));
                lt_vf n1 = lt_vf_add(lt_vf_add(lt_vf_set1(t->n1[0]), lt_vf_mul(lt_vf_set1(t->n1[1]), fu)),
                                     lt_vf_mul(lt_vf_set1(t->n1[2]), fv));
                lt_vf n2 = lt_vf_add(lt_vf_add(lt_vf_set1(t->n2[0]), lt_vf_mul(lt_vf_set1(t->n2[1]), fu)),
                                     lt_vf_mul(lt_vf_set1(t->n2[2]), fv));
                lt_vf nw = lt_vf_add(lt_vf_add(lt_vf_set1(t->nw[0]), lt_vf_mul(lt_vf_set1(t->nw[1]), fu)),
                                     lt_vf_mul(lt_vf_set1(t->nw[2]), fv));
                lt_vf rw = lt_vf_div(lt_vf_set1(1.0f), nw);
                lt_vi ok = lt_vf_gt(nw, lt_vf_zero());
                /* this triangle's barycentrics (0 where 1/w is not positive) */
                lt_vf c1 = lt_vf_select(ok, vclamp01(lt_vf_mul(n1, rw)), lt_vf_zero());
                lt_vf c2 = lt_vf_select(ok, vclamp01(lt_vf_mul(n2, rw)), lt_vf_zero());
                b1 = lt_vf_select(m, c1, b1);
                b2 = lt_vf_select(m, c2, b2);
                dv = lt_vi_select(m, lt_vi_set1((int32_t)t->draw), dv);
                tv = lt_vi_select(m, lt_vi_set1((int32_t)t->tri), tv);
            }
            lt_vi_storeu((int32_t *)(void *)(job->draw + o), dv);
            lt_vi_storeu((int32_t *)(void *)(job->tri + o), tv);
            lt_vf_storeu(job->b1 + o, b1);
            lt_vf_storeu(job->b2 + o, b2);
            if (pack && covered) {
                const int n = *job->ncov;
                lt_vi_storeu(job->cov + n, lt_vi_compress(lt_vi_add(iota, lt_vi_set1((int32_t)o)), covered));
                *job->ncov = n + __builtin_popcount((unsigned)covered);
                /* the draw of every covered lane: the first one's, or none when they differ */
                const uint32_t d0 = *job->one == 0xfffffffeu ? (uint32_t)lt_vi_lane(dv, __builtin_ctz((unsigned)covered))
                                                             : *job->one;
                const int same = lt_vi_movemask(lt_vi_eq(dv, lt_vi_set1((int32_t)d0))) & covered;
                *job->one = same == covered ? d0 : 0xffffffffu;
            }
        }
#endif
        for (; i < nx; i++) resolve_px(job, ro + (size_t)i, job->x0 + i, y, lr[i], ld[i]);
    }
    if (pack && *job->one == 0xfffffffeu) *job->one = 0xffffffffu; /* nothing covered */
}
