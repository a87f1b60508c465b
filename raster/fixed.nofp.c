/* raster/fixed.nofp.c: the integer rasterizer (raster/fixed.h). Compiled with -mgeneral-regs-only
 * on the host (any float here fails the build) and with -mfloat-abi=soft on the firmware, where
 * the no-float check of make firmware-test disassembles it. Every product is int64 of int32-range
 * factors (coordinates within +-LT_RFX_COORD_MAX, so |e| < 2^31, and iw, z <= 2^30). */
#include "raster/fixed.h"

typedef struct tri {
    const lt_rfx_vert *p[3];
    int64_t A;       /* doubled area, > 0 after orientation */
    int sigma;       /* +1 / -1: the orientation that makes A positive */
    int topleft[3];  /* edge k (opposite vertex k) is a top or left edge */
} tri;

/* doubled signed area of (a, b, (px, py)): the edge function of a -> b */
static int64_t edge(const lt_rfx_vert *a, const lt_rfx_vert *b, int64_t px, int64_t py)
{
    return ((int64_t)b->x - a->x) * (py - a->y) - ((int64_t)b->y - a->y) * (px - a->x);
}

/* 0 on success, 1 degenerate; s->A keeps the input order's sign in sgn */
static int setup(tri *s, const lt_rfx_vert *a, const lt_rfx_vert *b, const lt_rfx_vert *c, int64_t *sgn)
{
    s->p[0] = a, s->p[1] = b, s->p[2] = c;
    int64_t A = edge(a, b, c->x, c->y);
    *sgn = A;
    if (A == 0) return 1;
    s->sigma = A > 0 ? 1 : -1;
    s->A = A > 0 ? A : -A;
    for (int k = 0; k < 3; k++) {
        /* the directed edge of the positive orientation: p[k+1] -> p[k+2], or reversed */
        const lt_rfx_vert *f = s->p[(k + 1) % 3], *t = s->p[(k + 2) % 3];
        if (s->sigma < 0) {
            const lt_rfx_vert *x = f;
            f = t;
            t = x;
        }
        int32_t dx = t->x - f->x, dy = t->y - f->y;
        s->topleft[k] = dy < 0 || (dy == 0 && dx > 0); /* the float raster's rule (raster.c edge_small) */
    }
    return 0;
}

static int64_t e_at(const tri *s, int k, int64_t cx, int64_t cy)
{
    return s->sigma * edge(s->p[(k + 1) % 3], s->p[(k + 2) % 3], cx, cy);
}

static int inside(const tri *s, const int64_t e[3])
{
    for (int k = 0; k < 3; k++)
        if (e[k] < 0 || (e[k] == 0 && !s->topleft[k])) return 0;
    return 1;
}

static int32_t min3(int32_t a, int32_t b, int32_t c) { return a < b ? (a < c ? a : c) : (b < c ? b : c); }
static int32_t max3(int32_t a, int32_t b, int32_t c) { return a > b ? (a > c ? a : c) : (b > c ? b : c); }

void lt_rfx_draw(const lt_rfx_vert *v, uint32_t nv, const uint32_t *idx, uint32_t nt, int cull, uint32_t draw,
                 int x0, int y0, int x1, int y1, size_t stride, uint32_t *depth, uint32_t *dbuf, uint32_t *tbuf,
                 lt_rfx_count *c)
{
    lt_rfx_count n = {0, 0, 0, 0};
    for (uint32_t t = 0; t < nt; t++) {
        const uint32_t i0 = idx[3 * t], i1 = idx[3 * t + 1], i2 = idx[3 * t + 2];
        if (i0 >= nv || i1 >= nv || i2 >= nv || v[i0].x == LT_RFX_INVALID || v[i1].x == LT_RFX_INVALID ||
            v[i2].x == LT_RFX_INVALID) {
            n.dropped++;
            continue;
        }
        tri s;
        int64_t sgn;
        if (setup(&s, &v[i0], &v[i1], &v[i2], &sgn)) {
            n.degenerate++;
            continue;
        }
        if (cull && sgn > 0) { /* window y points down: counter-clockwise in NDC has sgn < 0 */
            n.culled++;
            continue;
        }
        /* pixels whose centre 16 p + 8 lies in the vertex box, within the rectangle */
        int32_t bx0 = (min3(s.p[0]->x, s.p[1]->x, s.p[2]->x) - 8 + 15) >> 4, bx1 = (max3(s.p[0]->x, s.p[1]->x, s.p[2]->x) - 8) >> 4;
        int32_t by0 = (min3(s.p[0]->y, s.p[1]->y, s.p[2]->y) - 8 + 15) >> 4, by1 = (max3(s.p[0]->y, s.p[1]->y, s.p[2]->y) - 8) >> 4;
        if (bx0 < x0) bx0 = x0;
        if (by0 < y0) by0 = y0;
        if (bx1 > x1 - 1) bx1 = x1 - 1;
        if (by1 > y1 - 1) by1 = y1 - 1;
        if (bx0 > bx1 || by0 > by1) continue;
        const uint64_t z0 = (uint64_t)s.p[0]->z, z1 = (uint64_t)s.p[1]->z, z2 = (uint64_t)s.p[2]->z;
        const uint64_t A = (uint64_t)s.A;
        for (int32_t py = by0; py <= by1; py++) {
            int64_t e[3];
            for (int k = 0; k < 3; k++) e[k] = e_at(&s, k, 16 * (int64_t)bx0 + 8, 16 * (int64_t)py + 8);
            int64_t step[3]; /* e along +x: 16 times minus dy of the directed edge */
            for (int k = 0; k < 3; k++)
                step[k] = -16 * s.sigma * ((int64_t)s.p[(k + 2) % 3]->y - s.p[(k + 1) % 3]->y);
            size_t o = (size_t)(py - y0) * stride + (size_t)(bx0 - x0);
            for (int32_t px = bx0; px <= bx1; px++, o++) {
                if (inside(&s, e)) {
                    n.fragments++;
                    uint64_t zs = (uint64_t)e[0] * z0 + (uint64_t)e[1] * z1 + (uint64_t)e[2] * z2;
                    uint32_t z = (uint32_t)((zs + A / 2) / A);
                    if (z < depth[o]) {
                        depth[o] = z;
                        dbuf[o] = draw;
                        tbuf[o] = t;
                    }
                }
                for (int k = 0; k < 3; k++) e[k] += step[k];
            }
        }
    }
    if (c) {
        c->fragments += n.fragments;
        c->dropped += n.dropped;
        c->culled += n.culled;
        c->degenerate += n.degenerate;
    }
}

int32_t lt_rfx_round24(int32_t q)
{
    if (q < (1 << 24)) return q;
    int bits = 32 - __builtin_clz((uint32_t)q), sh = bits - 24;
    uint32_t hi = (uint32_t)q >> sh, low = (uint32_t)q & ((1u << sh) - 1u), half = 1u << (sh - 1);
    if (low > half || (low == half && (hi & 1u))) hi++;
    return (int32_t)(hi << sh);
}

/* n / d in Q0.30, rounded, for 0 <= n <= ~d, d > 0, both < 2^63: both are brought below 2^31
 * by one shift so the quotient is a 64 / 32-bit division */
static int32_t ratio30(uint64_t n, uint64_t d, int s)
{
    uint64_t nn = n >> s, dd = d >> s;
    uint64_t q = ((nn << 30) + dd / 2) / dd;
    return q > (1u << 30) ? (int32_t)(1 << 30) : (int32_t)q;
}

void lt_rfx_bary(const lt_rfx_vert *a, const lt_rfx_vert *b, const lt_rfx_vert *c, int px, int py, int32_t out[2])
{
    tri s;
    int64_t sgn, e[3];
    out[0] = out[1] = 0;
    if (setup(&s, a, b, c, &sgn)) return;
    for (int k = 0; k < 3; k++) e[k] = e_at(&s, k, 16 * (int64_t)px + 8, 16 * (int64_t)py + 8);
    if (!inside(&s, e)) return;
    uint64_t w[3];
    for (int k = 0; k < 3; k++) w[k] = (uint64_t)e[k] * (uint64_t)s.p[k]->iw;
    uint64_t D = w[0] + w[1] + w[2];
    if (!D) return;
    int bits = 64 - __builtin_clzll(D), sh = bits > 31 ? bits - 31 : 0;
    out[0] = lt_rfx_round24(ratio30(w[1], D, sh));
    out[1] = lt_rfx_round24(ratio30(w[2], D, sh));
}
