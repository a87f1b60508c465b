/* raster/setup.simd.c: the integer part of triangle setup over a batch of triangles, LT_W lanes
 * at a time, one source compiled per SIMD backend.
 *
 * Per lane it computes exactly what setup_tri (raster.c) computes for a triangle whose vertex box
 * is under 2^14 subpixels a side: the pixel box, the small flag, the canonical vertex order, the
 * doubled area and the three edge functions. Every value is an int32 that cannot overflow there
 * (|dx|, |dy| < 2^14, |E| < 2^29, |area| < 2^29), so the lanes give the scalar integers bit for
 * bit, on every backend. Lanes with a larger box are flagged (narrow = 0) and set up by the
 * caller in int64; their other outputs wrap and mean nothing. The depth and barycentric planes
 * stay per triangle in double in raster.c (simd.h has no double lanes, and float planes would
 * change the visibility buffer). */
#include <string.h>

#include "platform/simd.h"
#include "raster/raster_internal.h"

#if LT_RS_BATCH % LT_W != 0
#error "the batch must be a whole number of vectors"
#endif

/* (y_i, x_i) < (y_j, x_j): the order of setup_tri's 64-bit keys y * 2^32 + x + 2^31 */
static inline lt_vi key_lt(lt_vi xi, lt_vi yi, lt_vi xj, lt_vi yj)
{
    return lt_vi_or(lt_vi_lt(yi, yj), lt_vi_and(lt_vi_eq(yi, yj), lt_vi_lt(xi, xj)));
}

/* the value of input vertex 0, 1 or 2 at each lane's canonical position j (m0j: pos0 == j,
 * m1j: pos1 == j; otherwise it is vertex 2) */
static inline lt_vi pick(lt_vi m0j, lt_vi m1j, lt_vi v0, lt_vi v1, lt_vi v2)
{
    return lt_vi_select(m0j, v0, lt_vi_select(m1j, v1, v2));
}

/* Edge from a to b at the anchor centre (cx, cy), as setup_tri's edge_small: c = (E - bias) >> 4
 * with bias 0 on top-left edges (dy < 0, or dy == 0 and dx > 0) and 1 on the others. */
static inline void edge(lt_rs_batch *b, int k, int i, lt_vi ax, lt_vi ay, lt_vi bx, lt_vi by, lt_vi cx, lt_vi cy)
{
    const lt_vi zero = lt_vi_zero();
    const lt_vi dx = lt_vi_sub(bx, ax), dy = lt_vi_sub(by, ay);
    const lt_vi e = lt_vi_sub(lt_vi_mullo(dx, lt_vi_sub(cy, ay)), lt_vi_mullo(dy, lt_vi_sub(cx, ax)));
    const lt_vi topleft = lt_vi_or(lt_vi_lt(dy, zero), lt_vi_and(lt_vi_eq(dy, zero), lt_vi_gt(dx, zero)));
    /* topleft is -1 or 0, so e - 1 - topleft is e - (topleft ? 0 : 1) */
    const lt_vi c = lt_vi_sra(lt_vi_sub(lt_vi_sub(e, lt_vi_set1(1)), topleft), 4);
    lt_vi_storeu(&b->c[k][i], c);
    lt_vi_storeu(&b->dx[k][i], dx);
    lt_vi_storeu(&b->dy[k][i], dy);
    lt_vi_storeu(&b->e[k][i], e);
}

/* The depth and barycentric planes of every lane: the expressions of planes() in raster.c for an
 * unclipped triangle, written once more over lanes, term for term and in the same order. They are
 * plain C double arithmetic, which C (Annex F, no -ffast-math, -ffp-contract=off) evaluates
 * exactly as written, correctly rounded, whether the compiler keeps it scalar or puts it in
 * double vector lanes (SSE2, AVX2, aarch64 NEON); so the bits are those of the scalar setup on
 * every backend and target. simd.h has no double lanes; these loops have no branches so that the
 * compiler may use its own. Wide and padding lanes compute garbage (a2 may be 0: IEEE gives
 * Inf or NaN, no trap) that is never rounded to an integer nor read. */
/* One of three doubles by a lane's index k (0, 1 or 2), as bit masks rather than a branch or a
 * blend: exact for every value (signed zeros and NaNs included), and SSE2 and NEON, which have
 * no blend of doubles the vectorizer uses, can still keep the loop in vector lanes. */
static inline double sel3(int k, double a, double b, double c)
{
    uint64_t ua, ub, uc;
    memcpy(&ua, &a, sizeof ua);
    memcpy(&ub, &b, sizeof ub);
    memcpy(&uc, &c, sizeof uc);
    const uint64_t ma = 0 - (uint64_t)(k == 0), mb = 0 - (uint64_t)(k == 1);
    const uint64_t u = (ua & ma) | (ub & mb) | (uc & ~(ma | mb));
    double d;
    memcpy(&d, &u, sizeof d);
    return d;
}

/* Column j of the barycentric planes of lane i: n = sum_k q_k * pl_k[j] / area with
 * q = (b1, b2, 1) / w_k, as planes() in raster.c: a_k = iw_k * pl_k[j]; n1 and n2 take the one
 * term of input vertices 1 and 2 (canonical p1 and p2), nw sums the three in canonical order. */
static inline void bary(lt_rs_batch *b, int j, int i, double c0, double c1, double c2, double iw0, double iw1,
                        double iw2, int p1, int p2, double inv)
{
    const double a0 = iw0 * c0, a1 = iw1 * c1, a2 = iw2 * c2;
    const double t1 = sel3(p1, a0, a1, a2), t2 = sel3(p2, a0, a1, a2);
    b->n1[j][i] = (float)(t1 * inv);
    b->n2[j][i] = (float)(t2 * inv);
    b->nw[j][i] = (float)((((0.0 + a0) + a1) + a2) * inv);
}

static void planes(lt_rs_batch *b)
{
    const double zs = (double)LT_RASTER_DEPTH_ONE;
    const double slim = 1099511627776.0; /* 2^40 */
    for (int i = 0; i < LT_RS_BATCH; i++) {
        /* the canonical vertices' depth and 1 / w */
        const int s0 = b->s[0][i], s1 = b->s[1][i], s2 = b->s[2][i];
        const double zc0 = sel3(s0, b->z[0][i], b->z[1][i], b->z[2][i]);
        const double zc1 = sel3(s1, b->z[0][i], b->z[1][i], b->z[2][i]);
        const double zc2 = sel3(s2, b->z[0][i], b->z[1][i], b->z[2][i]);
        const double iw0 = sel3(s0, b->iw[0][i], b->iw[1][i], b->iw[2][i]);
        const double iw1 = sel3(s1, b->iw[0][i], b->iw[1][i], b->iw[2][i]);
        const double iw2 = sel3(s2, b->iw[0][i], b->iw[1][i], b->iw[2][i]);
        const int32_t X0 = b->VX[0][i], X1 = b->VX[1][i], X2 = b->VX[2][i];
        const int32_t Y0 = b->VY[0][i], Y1 = b->VY[1][i], Y2 = b->VY[2][i];
        double u0 = ((double)X0 - LT_RS_HALF) * 0.0625, w0 = ((double)Y0 - LT_RS_HALF) * 0.0625;
        double du1 = ((double)X1 - X0) * 0.0625, dv1 = ((double)Y1 - Y0) * 0.0625;
        double du2 = ((double)X2 - X0) * 0.0625, dv2 = ((double)Y2 - Y0) * 0.0625;
        double z0 = zc0 * zs, dz1 = zc1 * zs - z0, dz2 = zc2 * zs - z0;
        double D = (double)b->a2[i] * 0.00390625;
        double za = (dz1 * dv2 - dz2 * dv1) / D, zb = (du1 * dz2 - du2 * dz1) / D;
        za = lt_rs_clampd(za, -slim, slim);
        zb = lt_rs_clampd(zb, -slim, slim);
        double zo = lt_rs_clampd(z0 + za * ((double)b->minx[i] - u0) + zb * ((double)b->miny[i] - w0), -4.0e18, 4.0e18);
        b->zo_d[i] = zo;
        b->za_d[i] = za;
        b->zb_d[i] = zb;
        const double inv = 1.0 / (double)b->a2[i];
        /* pl[k] = (E_k, -16 dy_k, 16 dx_k), one column j at a time (no local arrays, so the
         * loop over lanes stays one block the vectorizer can take) */
        const int p1 = b->pos[1][i], p2 = b->pos[2][i];
        bary(b, 0, i, (double)b->e[0][i], (double)b->e[1][i], (double)b->e[2][i], iw0, iw1, iw2, p1, p2, inv);
        bary(b, 1, i, -16.0 * (double)b->dy[0][i], -16.0 * (double)b->dy[1][i], -16.0 * (double)b->dy[2][i], iw0, iw1, iw2,
             p1, p2, inv);
        bary(b, 2, i, 16.0 * (double)b->dx[0][i], 16.0 * (double)b->dx[1][i], 16.0 * (double)b->dx[2][i], iw0, iw1, iw2, p1,
             p2, inv);
    }
    /* double to int64 has no vector form before AVX-512: lane by lane, and only where it means
     * something (a NaN or out-of-range conversion would be undefined) */
    for (int i = 0; i < LT_RS_BATCH; i++) {
        if (!b->narrow[i] || !b->live[i]) continue;
        b->za[i] = lt_rs_round_even(b->zo_d[i]);
        b->zx[i] = lt_rs_round_even(b->za_d[i]);
        b->zy[i] = lt_rs_round_even(b->zb_d[i]);
    }
}

void LT_SIMD_FN(lt_rs_setup_batch)(lt_rs_batch *b)
{
    const lt_vi zero = lt_vi_zero(), one = lt_vi_set1(1), two = lt_vi_set1(2), three = lt_vi_set1(3);
    const lt_vi c16 = lt_vi_set1(16), lim14 = lt_vi_set1(16384), half = lt_vi_set1(LT_RS_HALF);
    const lt_vi wmax = lt_vi_set1(b->width - 1), hmax = lt_vi_set1(b->height - 1);
    const int sh = b->tshift;
    for (int i = 0; i < LT_RS_BATCH; i += LT_W) {
        const lt_vi x0 = lt_vi_loadu(&b->X[0][i]), x1 = lt_vi_loadu(&b->X[1][i]), x2 = lt_vi_loadu(&b->X[2][i]);
        const lt_vi y0 = lt_vi_loadu(&b->Y[0][i]), y1 = lt_vi_loadu(&b->Y[1][i]), y2 = lt_vi_loadu(&b->Y[2][i]);
        const lt_vi xmin = lt_vi_min(lt_vi_min(x0, x1), x2), xmax = lt_vi_max(lt_vi_max(x0, x1), x2);
        const lt_vi ymin = lt_vi_min(lt_vi_min(y0, y1), y2), ymax = lt_vi_max(lt_vi_max(y0, y1), y2);
        /* pixels whose centre (16 p + 8) lies in [min, max]: floor division by shifts */
        const lt_vi uminx = lt_vi_sra(lt_vi_add(xmin, lt_vi_set1(15 - LT_RS_HALF)), 4);
        const lt_vi umaxx = lt_vi_sra(lt_vi_sub(xmax, half), 4);
        const lt_vi uminy = lt_vi_sra(lt_vi_add(ymin, lt_vi_set1(15 - LT_RS_HALF)), 4);
        const lt_vi umaxy = lt_vi_sra(lt_vi_sub(ymax, half), 4);
        const lt_vi minx = lt_vi_max(uminx, zero), miny = lt_vi_max(uminy, zero);
        const lt_vi maxx = lt_vi_min(umaxx, wmax), maxy = lt_vi_min(umaxy, hmax);
        lt_vi_storeu(&b->minx[i], minx);
        lt_vi_storeu(&b->miny[i], miny);
        lt_vi_storeu(&b->maxx[i], maxx);
        lt_vi_storeu(&b->maxy[i], maxy);
        lt_vi_storeu(&b->live[i], lt_vi_andnot(lt_vi_or(lt_vi_gt(minx, maxx), lt_vi_gt(miny, maxy)), lt_vi_set1(-1)));
        /* |X|, |Y| < 2^30, so these differences cannot wrap */
        lt_vi_storeu(&b->narrow[i], lt_vi_and(lt_vi_lt(lt_vi_sub(xmax, xmin), lim14), lt_vi_lt(lt_vi_sub(ymax, ymin), lim14)));
        /* the whole (unclamped) box at most 16x16 pixels and inside one tile */
        const lt_vi small = lt_vi_and(lt_vi_and(lt_vi_lt(lt_vi_sub(umaxx, uminx), c16), lt_vi_lt(lt_vi_sub(umaxy, uminy), c16)),
                                      lt_vi_and(lt_vi_eq(lt_vi_sra(uminx, sh), lt_vi_sra(umaxx, sh)),
                                                lt_vi_eq(lt_vi_sra(uminy, sh), lt_vi_sra(umaxy, sh))));
        lt_vi_storeu(&b->flags[i], lt_vi_and(small, lt_vi_set1(LT_RS_SMALL)));
        /* canonical order by (Y, X): each vertex's rank among the three keys (they differ, the
         * area is not zero); a compare gives -1 for true, so the rank is minus the sum */
        const lt_vi pos0 = lt_vi_sub(lt_vi_sub(zero, key_lt(x1, y1, x0, y0)), key_lt(x2, y2, x0, y0));
        const lt_vi pos1 = lt_vi_sub(lt_vi_sub(zero, key_lt(x0, y0, x1, y1)), key_lt(x2, y2, x1, y1));
        const lt_vi pos2 = lt_vi_sub(lt_vi_sub(three, pos0), pos1);
        const lt_vi m00 = lt_vi_eq(pos0, zero), m10 = lt_vi_eq(pos1, zero);
        const lt_vi m01 = lt_vi_eq(pos0, one), m11 = lt_vi_eq(pos1, one);
        const lt_vi m02 = lt_vi_eq(pos0, two), m12 = lt_vi_eq(pos1, two);
        const lt_vi vx0 = pick(m00, m10, x0, x1, x2), vy0 = pick(m00, m10, y0, y1, y2);
        lt_vi vx1 = pick(m01, m11, x0, x1, x2), vy1 = pick(m01, m11, y0, y1, y2);
        lt_vi vx2 = pick(m02, m12, x0, x1, x2), vy2 = pick(m02, m12, y0, y1, y2);
        const lt_vi s0 = pick(m00, m10, zero, one, two);
        lt_vi s1 = pick(m01, m11, zero, one, two), s2 = pick(m02, m12, zero, one, two);
        lt_vi a2 = lt_vi_sub(lt_vi_mullo(lt_vi_sub(vx1, vx0), lt_vi_sub(vy2, vy0)),
                             lt_vi_mullo(lt_vi_sub(vy1, vy0), lt_vi_sub(vx2, vx0)));
        /* clockwise: swap canonical vertices 1 and 2, so the input vertices there trade
         * positions (pos 1 <-> 2, that is 3 - pos) */
        const lt_vi neg = lt_vi_lt(a2, zero);
        const lt_vi tx = vx1, ty = vy1, ts = s1;
        vx1 = lt_vi_select(neg, vx2, vx1);
        vy1 = lt_vi_select(neg, vy2, vy1);
        s1 = lt_vi_select(neg, s2, s1);
        vx2 = lt_vi_select(neg, tx, vx2);
        vy2 = lt_vi_select(neg, ty, vy2);
        s2 = lt_vi_select(neg, ts, s2);
        a2 = lt_vi_select(neg, lt_vi_sub(zero, a2), a2);
        lt_vi_storeu(&b->a2[i], a2);
        lt_vi_storeu(&b->s[0][i], s0);
        lt_vi_storeu(&b->s[1][i], s1);
        lt_vi_storeu(&b->s[2][i], s2);
        lt_vi_storeu(&b->pos[0][i], lt_vi_select(lt_vi_andnot(m00, neg), lt_vi_sub(three, pos0), pos0));
        lt_vi_storeu(&b->pos[1][i], lt_vi_select(lt_vi_andnot(m10, neg), lt_vi_sub(three, pos1), pos1));
        lt_vi_storeu(&b->pos[2][i], lt_vi_select(lt_vi_andnot(lt_vi_eq(pos2, zero), neg), lt_vi_sub(three, pos2), pos2));
        /* edge k runs from canonical vertex k + 1 to k - 1, at the anchor pixel's centre */
        const lt_vi cx = lt_vi_add(lt_vi_mullo(minx, c16), half), cy = lt_vi_add(lt_vi_mullo(miny, c16), half);
        edge(b, 0, i, vx1, vy1, vx2, vy2, cx, cy);
        edge(b, 1, i, vx2, vy2, vx0, vy0, cx, cy);
        edge(b, 2, i, vx0, vy0, vx1, vy1, cx, cy);
        lt_vi_storeu(&b->VX[0][i], vx0);
        lt_vi_storeu(&b->VX[1][i], vx1);
        lt_vi_storeu(&b->VX[2][i], vx2);
        lt_vi_storeu(&b->VY[0][i], vy0);
        lt_vi_storeu(&b->VY[1][i], vy1);
        lt_vi_storeu(&b->VY[2][i], vy2);
    }
    planes(b);
}
