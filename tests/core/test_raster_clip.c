/* Rasterizer: watertightness (fans, grids, fans with an off-screen or behind-the-eye centre,
 * 10^4 random fans), the near plane (1, 2, 3 vertices behind it, w <= 0), perspective-correct
 * barycentrics, and bit-identical visibility buffers for every backend, tile size and thread
 * count, checked against a golden hash so that every architecture agrees too. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/simd_backend.h"
#include "platform/threads.h"
#include "raster/raster.h"

static uint64_t rng_state = 0x1234567887654321ull;
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
static double rndu(void) { return (double)(rnd() >> 11) * (1.0 / 9007199254740992.0); }
static double rnds(double a, double b) { return a + (b - a) * rndu(); }

/* A fixed projection (no libm, so every architecture builds the same bits): fovy 60, aspect a. */
static void proj60(float m[16], double aspect, double n, double f)
{
    const double cot = 1.7320508075688772; /* 1 / tan(30 deg) */
    memset(m, 0, 16 * sizeof *m);
    m[0] = (float)(cot / aspect);
    m[5] = (float)cot;
    m[10] = (float)((f + n) / (n - f));
    m[11] = -1.0f;
    m[14] = (float)(2.0 * f * n / (n - f));
}

/* ---- the ideal reference: the triangle clipped at the near plane and projected in double;
 * a pixel centre is surely inside (1), surely outside (-1), or too close to call (0) ---- */

typedef struct { double x, y; } dp;

static int ideal_poly(const float proj[16], const float *p0, const float *p1, const float *p2, int W, int H,
                      dp *out)
{
    double c[3][4];
    const float *p[3] = {p0, p1, p2};
    for (int k = 0; k < 3; k++)
        for (int r = 0; r < 4; r++)
            c[k][r] = (double)proj[r] * p[k][0] + (double)proj[4 + r] * p[k][1] + (double)proj[8 + r] * p[k][2] +
                      (double)proj[12 + r];
    double poly[8][4];
    int n = 0;
    for (int i = 0; i < 3; i++) {
        const double *a = c[(i + 2) % 3], *b = c[i];
        double da = a[2] + a[3], db = b[2] + b[3];
        if ((da >= 0) != (db >= 0)) {
            double t = da / (da - db);
            for (int r = 0; r < 4; r++) poly[n][r] = a[r] + t * (b[r] - a[r]);
            n++;
        }
        if (db >= 0) {
            memcpy(poly[n], b, sizeof poly[n]);
            n++;
        }
    }
    for (int i = 0; i < n; i++) {
        out[i].x = (poly[i][0] / poly[i][3] * 0.5 + 0.5) * W;
        out[i].y = (0.5 - poly[i][1] / poly[i][3] * 0.5) * H;
    }
    return n;
}

/* The polygon as inward unit-normal lines and a bounding box, so classifying is cheap. */
typedef struct ideal { int n; double a[8], b[8], c[8], x0, y0, x1, y1; } ideal;

static void ideal_make(const dp *q, int n, ideal *o)
{
    o->n = 0;
    o->x0 = o->y0 = 1e300;
    o->x1 = o->y1 = -1e300;
    if (n < 3) return;
    double area = 0;
    for (int i = 0; i < n; i++) area += q[i].x * q[(i + 1) % n].y - q[(i + 1) % n].x * q[i].y;
    if (fabs(area) < 1e-9) return;
    for (int i = 0; i < n; i++) {
        const dp *a = &q[i], *b = &q[(i + 1) % n];
        double ex = b->x - a->x, ey = b->y - a->y, len = sqrt(ex * ex + ey * ey);
        if (len == 0) continue;
        double sgn = area > 0 ? 1.0 : -1.0;
        /* d(p) = (ex * (py - ay) - ey * (px - ax)) / len * sgn */
        o->a[o->n] = -ey / len * sgn;
        o->b[o->n] = ex / len * sgn;
        o->c[o->n] = (ey * a->x - ex * a->y) / len * sgn;
        o->n++;
        o->x0 = fmin(o->x0, a->x);
        o->y0 = fmin(o->y0, a->y);
        o->x1 = fmax(o->x1, a->x);
        o->y1 = fmax(o->y1, a->y);
    }
}

static int ideal_test(const ideal *o, double px, double py, double margin)
{
    if (o->n < 3 || px < o->x0 - margin || px > o->x1 + margin || py < o->y0 - margin || py > o->y1 + margin) return -1;
    int sure = 1;
    for (int i = 0; i < o->n; i++) {
        double d = o->a[i] * px + o->b[i] * py + o->c[i];
        if (d < -margin) return -1;
        if (d <= margin) sure = 0;
    }
    return sure ? 1 : 0;
}

static int ideal_classify(const dp *q, int n, double px, double py, double margin)
{
    ideal o;
    ideal_make(q, n, &o);
    return ideal_test(&o, px, py, margin);
}

static lt_raster *mk(int W, int H, int T, int workers)
{
    lt_raster_config c = {W, H, T, workers, 1, 0, 0};
    lt_raster *r = lt_raster_create(&c, NULL, 0);
    assert_non_null(r);
    return r;
}

/* Draws a camera-space mesh (view = model = identity) with projection proj, then checks every
 * pixel: count <= 1 everywhere; 1 where the ideal triangle surely covers it; 0 where every
 * triangle surely misses it. Returns the covered pixel count. */
static int check_watertight(lt_raster *r, const float proj[16], const float *pos, uint32_t nv, const uint32_t *idx,
                            uint32_t nt, int W, int H, double margin)
{
    lt_raster_camera cam;
    lt_raster_mat_identity(cam.view);
    memcpy(cam.proj, proj, sizeof cam.proj);
    lt_raster_draw d = {pos, idx, nv, nt, {0}, 0};
    lt_raster_mat_identity(d.model);
    assert_int_equal(lt_raster_setup(r, &cam, &d, 1, NULL), 0);
    lt_raster_run(r, NULL);
    const lt_raster_vis *vis = lt_raster_vis_get(r);
    static ideal polys[4096];
    assert_true(nt <= 4096);
    for (uint32_t t = 0; t < nt; t++) {
        dp q[8];
        int qn = ideal_poly(proj, &pos[3 * idx[3 * t]], &pos[3 * idx[3 * t + 1]], &pos[3 * idx[3 * t + 2]], W, H, q);
        ideal_make(q, qn, &polys[t]);
    }
    int covered = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint32_t c = vis->overdraw[y * W + x];
            if (c > 1) fail_msg("pixel (%d,%d) drawn %u times", x, y, c);
            covered += (int)c;
            int any_in = 0, all_out = 1;
            for (uint32_t t = 0; t < nt; t++) {
                int k = ideal_test(&polys[t], x + 0.5, y + 0.5, margin);
                if (k > 0) any_in = 1;
                if (k >= 0) all_out = 0;
            }
            if (any_in && c != 1) fail_msg("hole at (%d,%d)", x, y);
            if (all_out && c != 0) fail_msg("pixel (%d,%d) drawn outside the mesh", x, y);
        }
    return covered;
}

/* A fan around a centre (cx, cy) at depth z, rim of m vertices on a jittered circle; closed
 * fans wrap around. Positions in camera space. */
static uint32_t make_fan(float *pos, uint32_t *idx, int m, double cx, double cy, double cz, double rad, int closed,
                         double ztilt)
{
    pos[0] = (float)cx;
    pos[1] = (float)cy;
    pos[2] = (float)cz;
    double a0 = rnds(0, 6.283185307179586);
    for (int i = 0; i < m; i++) {
        double a = a0 + 6.283185307179586 * (i + rnds(0.1, 0.9)) / m;
        double rr = rad * rnds(0.5, 1.5);
        /* cos/sin only place the vertices; the checks use the floats as stored */
        double x = cx + rr * cos(a), y = cy + rr * sin(a);
        pos[3 * (i + 1)] = (float)x;
        pos[3 * (i + 1) + 1] = (float)y;
        pos[3 * (i + 1) + 2] = (float)(cz + ztilt * rnds(-1, 1));
    }
    uint32_t nt = 0;
    for (int i = 0; i < m; i++) {
        if (!closed && i == m - 1) break;
        idx[3 * nt] = 0;
        idx[3 * nt + 1] = (uint32_t)(1 + i);
        idx[3 * nt + 2] = (uint32_t)(1 + (i + 1) % m);
        nt++;
    }
    return nt;
}

static void test_watertight_fans(void **state)
{
    (void)state;
    const int W = 32, H = 24;
    lt_raster *r = mk(W, H, 32, 1);
    float proj[16];
    proj60(proj, (double)W / H, 0.1, 100.0);
    float pos[3 * 17];
    uint32_t idx[3 * 16];
    int drawn = 0;
    for (int i = 0; i < 10000; i++) {
        int m = 4 + (int)(rnd() % 12); /* >= 4: no angular gap reaches 180 degrees */
        int kind = (int)(rnd() % 4);
        double z = -rnds(0.5, 4.0);
        double cx = rnds(-0.6, 0.6) * -z, cy = rnds(-0.4, 0.4) * -z, rad = rnds(0.1, 1.5) * -z, tilt = 0.0;
        if (kind == 1) { /* centre off screen */
            cx = (rnd() & 1 ? 1.0 : -1.0) * rnds(1.0, 3.0) * -z;
            rad = rnds(1.0, 4.0) * -z;
        } else if (kind == 2) { /* crosses the near plane: rim vertices in front and behind */
            z = -rnds(0.05, 0.4);
            tilt = rnds(0.2, 2.0);
        } else if (kind == 3) { /* centre behind the eye */
            z = rnds(0.0, 1.0);
            tilt = rnds(1.0, 4.0);
        }
        uint32_t nt = make_fan(pos, idx, m, cx, cy, z, rad, (int)(rnd() % 4 != 0), 0.0);
        if (kind >= 2) { /* a tilted plane through the centre: planar, so its image never folds */
            double sa = rnds(-tilt, tilt), sb = rnds(-tilt, tilt);
            for (int v = 1; v <= m; v++)
                pos[3 * v + 2] = (float)(z + sa * ((double)pos[3 * v] - cx) + sb * ((double)pos[3 * v + 1] - cy));
        }
        drawn += check_watertight(r, proj, pos, (uint32_t)m + 1, idx, nt, W, H, 0.06) > 0;
    }
    assert_true(drawn > 5000);
    lt_raster_destroy(r);
}

/* A jittered grid in perspective, partly behind the eye and reaching far off screen. */
static void test_watertight_grids(void **state)
{
    (void)state;
    enum { N = 24 };
    const int W = 61, H = 47; /* not a multiple of either tile size */
    float proj[16];
    proj60(proj, (double)W / H, 0.2, 50.0);
    static float pos[3 * (N + 1) * (N + 1)];
    static uint32_t idx[6 * N * N];
    for (int T = 32; T <= 64; T += 32) {
        lt_raster *r = mk(W, H, T, 1);
        for (int rep = 0; rep < 6; rep++) {
            double tilt = rnds(-0.6, 0.6), ext = rnds(2.0, 40.0), zc = -rnds(1.0, 6.0);
            for (int j = 0; j <= N; j++)
                for (int i = 0; i <= N; i++) {
                    double jx = (i > 0 && i < N) ? rnds(-0.3, 0.3) : 0, jy = (j > 0 && j < N) ? rnds(-0.3, 0.3) : 0;
                    double x = ext * ((i + jx) / N - 0.5), y = ext * ((j + jy) / N - 0.5);
                    float *p = &pos[3 * (j * (N + 1) + i)];
                    p[0] = (float)x;
                    p[1] = (float)y;
                    p[2] = (float)(zc + tilt * y + rnds(-0.05, 0.05));
                }
            int nt = 0;
            for (int j = 0; j < N; j++)
                for (int i = 0; i < N; i++) {
                    uint32_t a = (uint32_t)(j * (N + 1) + i), b = a + 1, c = a + N + 1, d = c + 1;
                    uint32_t t[6] = {a, b, d, a, d, c};
                    if (rnd() & 1) {
                        uint32_t u[6] = {a, b, c, b, d, c};
                        memcpy(t, u, sizeof t);
                    }
                    memcpy(&idx[3 * nt], t, sizeof t);
                    nt += 2;
                }
            int n = check_watertight(r, proj, pos, (N + 1) * (N + 1), idx, (uint32_t)nt, W, H, 0.06);
            assert_true(n > 0);
        }
        lt_raster_destroy(r);
    }
}

/* Möller-Trumbore in double: barycentrics (u, v) of the ray from the eye through (dx, dy, -1). */
static int ray_bary(const float *a, const float *b, const float *c, double dx, double dy, double *u, double *v,
                    double *t)
{
    double e1[3] = {(double)b[0] - a[0], (double)b[1] - a[1], (double)b[2] - a[2]};
    double e2[3] = {(double)c[0] - a[0], (double)c[1] - a[1], (double)c[2] - a[2]};
    double d[3] = {dx, dy, -1.0};
    double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0]};
    double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (fabs(det) < 1e-14) return 0;
    double s[3] = {-(double)a[0], -(double)a[1], -(double)a[2]};
    *u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) / det;
    double q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0]};
    *v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) / det;
    *t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) / det;
    return 1;
}

/* Triangles with 1, 2 or 3 vertices behind the near plane, some at w = 0 or behind the eye:
 * coverage matches the ideal clipped triangle and the barycentrics are perspective-correct. */
static void test_near_plane(void **state)
{
    (void)state;
    const int W = 37, H = 29; /* odd sizes: partial tiles; ASan catches any write past them */
    const double n = 0.5, f = 20.0, aspect = (double)W / H, cot = 1.7320508075688772;
    float proj[16];
    proj60(proj, aspect, n, f);
    lt_raster *r = mk(W, H, 32, 1);
    int checked = 0;
    for (int behind = 0; behind <= 3; behind++) {
        for (int i = 0; i < 150; i++) {
            float pos[9];
            for (int k = 0; k < 3; k++) {
                double z = k < behind ? rnds(-0.49, 3.0) : -rnds(0.6, 8.0);
                if (k < behind && i % 5 == 0) z = 0.0; /* w = 0 exactly */
                pos[3 * k] = (float)(rnds(-2, 2) * (fabs(z) + 0.5));
                pos[3 * k + 1] = (float)(rnds(-2, 2) * (fabs(z) + 0.5));
                pos[3 * k + 2] = (float)z;
            }
            uint32_t idx[3] = {0, 1, 2};
            int cov = check_watertight(r, proj, pos, 3, idx, 1, W, H, 0.06);
            const lt_raster_vis *vis = lt_raster_vis_get(r);
            double wmin = 1e30, wmax = 0;
            for (int k = 0; k < 3; k++) {
                double w = fmax(-(double)pos[3 * k + 2], n);
                wmin = fmin(wmin, w);
                wmax = fmax(wmax, w);
            }
            const double tol = 2e-3 + 2e-3 * wmax / wmin;
            dp ip[8];
            int ipn = ideal_poly(proj, &pos[0], &pos[3], &pos[6], W, H, ip);
            if (behind == 3) assert_int_equal(cov, 0);
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    int p = y * W + x;
                    if (vis->draw[p] == LT_RASTER_NONE) continue;
                    double dx = (2.0 * (x + 0.5) / W - 1.0) * aspect / cot, dy = (1.0 - 2.0 * (y + 0.5) / H) / cot;
                    double u, v, t, zwant = -1;
                    if (!ray_bary(&pos[0], &pos[3], &pos[6], dx, dy, &u, &v, &t)) continue;
                    if (u < 0.02 || v < 0.02 || 1 - u - v < 0.02) continue; /* snapping moves edges */
                    if (ideal_classify(ip, ipn, x + 0.5, y + 0.5, 0.1) <= 0) continue; /* near a clipped edge */
                    if (behind == 0) {
                        /* unclipped: the perspective-correct barycentrics of the snapped triangle */
                        double sx[3], sy[3], iw[3];
                        for (int k = 0; k < 3; k++) {
                            double w = -(double)pos[3 * k + 2];
                            double xn = (double)proj[0] * pos[3 * k] / w, yn = (double)proj[5] * pos[3 * k + 1] / w;
                            sx[k] = nearbyint((xn * 0.5 + 0.5) * 16.0 * W) / 16.0;
                            sy[k] = nearbyint((0.5 - yn * 0.5) * 16.0 * H) / 16.0;
                            iw[k] = 1.0 / w;
                        }
                        double px = x + 0.5, py = y + 0.5, l[3];
                        for (int k = 0; k < 3; k++) {
                            int a = (k + 1) % 3, c = (k + 2) % 3;
                            l[k] = (sx[c] - sx[a]) * (py - sy[a]) - (sy[c] - sy[a]) * (px - sx[a]);
                        }
                        double s = l[0] * iw[0] + l[1] * iw[1] + l[2] * iw[2];
                        u = l[1] * iw[1] / s;
                        v = l[2] * iw[2] / s;
                        double zsum = 0;
                        for (int k = 0; k < 3; k++) {
                            double zc = (double)proj[10] * pos[3 * k + 2] + (double)proj[14];
                            zsum += l[k] * (zc / -(double)pos[3 * k + 2] * 0.5 + 0.5);
                        }
                        zwant = zsum / (l[0] + l[1] + l[2]) * (double)LT_RASTER_DEPTH_ONE;
                    }
                    /* clipped: snapping moves the new vertices by up to 1/32 px, and perspective
                     * amplifies that by w_max / w_min */
                    if (fabs(vis->b1[p] - u) > (behind ? tol : 2e-5) || fabs(vis->b2[p] - v) > (behind ? tol : 2e-5))
                        fail_msg("barycentrics at (%d,%d): (%g, %g) want (%g, %g), %d behind", x, y, vis->b1[p],
                                 vis->b2[p], u, v, behind);
                    double zerr;
                    if (zwant >= 0) {
                        zerr = fabs((double)vis->depth[p] - zwant) / (double)LT_RASTER_DEPTH_ONE;
                    } else { /* clipped: compare eye distances, relative to the same tolerance */
                        double zn = 2.0 * vis->depth[p] / (double)LT_RASTER_DEPTH_ONE - 1.0;
                        double tr = 2.0 * f * n / ((f + n) - zn * (f - n));
                        /* snapping moves the clipped vertices by up to 1/32 px: allow the eye
                         * distance to move by the plane's gradient over 0.1 px */
                        double g = 0, uu, vv, t2;
                        for (int k = 0; k < 4; k++) {
                            double ox = k == 0 ? 0.5 : k == 1 ? -0.5 : 0, oy = k == 2 ? 0.5 : k == 3 ? -0.5 : 0;
                            double ddx = (2.0 * (x + 0.5 + ox) / W - 1.0) * aspect / cot, ddy = (1.0 - 2.0 * (y + 0.5 + oy) / H) / cot;
                            if (ray_bary(&pos[0], &pos[3], &pos[6], ddx, ddy, &uu, &vv, &t2)) g = fmax(g, fabs(t2 - t) * 2.0);
                        }
                        zerr = fabs(tr - t) <= 0.1 * g + 1e-4 * t ? 0.0 : 1.0;
                    }
                    if (zerr > 1e-6)
                        fail_msg("depth at (%d,%d): %u, eye distance %g (%d behind)", x, y, vis->depth[p], t, behind);
                    checked++;
                }
        }
    }
    assert_true(checked > 1000);
    lt_raster_destroy(r);
}

/* ---- bit-identical output ---- */

/* A sphere by normalizing a subdivided cube (sqrt only, so every architecture makes the same
 * floats), 6*N*N*2 triangles, counter-clockwise from outside. */
static uint32_t cube_sphere(int N, float *pos, uint32_t *idx)
{
    static const int ax[6][3] = {{0, 1, 2}, {0, 1, 2}, {1, 2, 0}, {1, 2, 0}, {2, 0, 1}, {2, 0, 1}};
    uint32_t nv = 0, nt = 0;
    for (int face = 0; face < 6; face++) {
        double s = face % 2 ? -1.0 : 1.0;
        uint32_t base = nv;
        for (int j = 0; j <= N; j++)
            for (int i = 0; i <= N; i++) {
                double c[3];
                c[ax[face][0]] = (2.0 * i / N - 1.0) * s;
                c[ax[face][1]] = 2.0 * j / N - 1.0;
                c[ax[face][2]] = s;
                double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
                for (int k = 0; k < 3; k++) pos[3 * nv + (uint32_t)k] = (float)(c[k] / l);
                nv++;
            }
        for (int j = 0; j < N; j++)
            for (int i = 0; i < N; i++) {
                uint32_t a = base + (uint32_t)(j * (N + 1) + i), b = a + 1, c = a + (uint32_t)N + 1, d = c + 1;
                uint32_t t[6] = {a, b, d, a, d, c};
                memcpy(&idx[3 * nt], t, sizeof t);
                nt += 2;
            }
    }
    return nt;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 0x100000001b3ull;
    return h;
}

enum { SN = 6, NSPH = 5, NEXTRA = 40 };
static float sph_pos[3 * 6 * (SN + 1) * (SN + 1)];
static uint32_t sph_idx[3 * 6 * SN * SN * 2];
static float ex_pos[3 * 3 * NEXTRA];
static uint32_t ex_idx[3 * NEXTRA];

static uint64_t render_hash(int T, int threads, lt_simd_backend b)
{
    const int W = 150, H = 100;
    lt_simd_set(b);
    lt_raster_config cfg = {W, H, T, threads, 1, 0, 0};
    lt_raster *r = lt_raster_create(&cfg, NULL, 0);
    assert_non_null(r);
    lt_pool *pool = threads > 1 ? lt_pool_create(threads) : NULL;
    lt_raster_camera cam;
    float eye[3] = {0.3f, 0.5f, 4.0f}, at[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(cam.view, eye, at, up);
    proj60(cam.proj, (double)W / H, 0.25, 30.0);
    lt_raster_draw d[NSPH + 1];
    uint32_t snt = 6 * SN * SN * 2;
    for (int i = 0; i < NSPH; i++) {
        d[i] = (lt_raster_draw){sph_pos, sph_idx, 6 * (SN + 1) * (SN + 1), snt, {0}, i != 2};
        lt_raster_mat_translate_scale(d[i].model, -2.0f + 1.0f * (float)i, 0.25f * (float)(i % 2), -0.5f * (float)i,
                                      0.6f + 0.1f * (float)i);
    }
    d[NSPH] = (lt_raster_draw){ex_pos, ex_idx, 3 * NEXTRA, NEXTRA, {0}, 0};
    lt_raster_mat_identity(d[NSPH].model);
    uint64_t h = 0xcbf29ce484222325ull;
    for (int frame = 0; frame < 2; frame++) { /* the second frame reuses every buffer */
        assert_int_equal(lt_raster_setup(r, &cam, d, NSPH + 1, pool), 0);
        lt_raster_run(r, pool);
    }
    const lt_raster_vis *v = lt_raster_vis_get(r);
    size_t n = (size_t)W * H * 4;
    h = fnv(h, v->draw, n);
    h = fnv(h, v->tri, n);
    h = fnv(h, v->b1, n);
    h = fnv(h, v->b2, n);
    h = fnv(h, v->depth, n);
    h = fnv(h, v->overdraw, n);
    lt_raster_stats s = lt_raster_stats_get(r);
    assert_true(s.culled > 0);
    assert_true(s.clipped > 0);
    assert_int_equal(s.nonfinite, 1);
    if (pool) lt_pool_destroy(pool);
    lt_raster_destroy(r);
    return h;
}

/* The golden hash of render_hash(): computed on x86-64 and required of every architecture. */
#define GOLDEN 0xdda501b8a3acd0ecull

static void test_bit_identical(void **state)
{
    (void)state;
    cube_sphere(SN, sph_pos, sph_idx);
    uint64_t save = rng_state;
    rng_state = 77;
    for (int i = 0; i < NEXTRA; i++) {
        for (int k = 0; k < 3; k++) {
            float *p = &ex_pos[9 * i + 3 * k];
            /* random triangles around the scene, some crossing the near plane or far away */
            p[0] = (float)((double)(int)(rnd() % 2001 - 1000) / 250.0);
            p[1] = (float)((double)(int)(rnd() % 2001 - 1000) / 250.0);
            p[2] = (float)((double)(int)(rnd() % 2001 - 1000) / 200.0);
            if (i == 7 && k == 0) p[0] = 1e6f;
        }
        ex_idx[3 * i] = (uint32_t)(3 * i);
        ex_idx[3 * i + 1] = (uint32_t)(3 * i + 1);
        ex_idx[3 * i + 2] = (uint32_t)(3 * i + 2);
    }
    ex_pos[3 * 5 + 1] = NAN;
    rng_state = save;
    lt_simd_backend keep = lt_simd_active();
    uint64_t ref = render_hash(64, 1, LT_SIMD_SCALAR);
    int runs = 0;
    for (int b = 0; b < LT_SIMD_COUNT; b++) {
        if (!lt_simd_available((lt_simd_backend)b)) continue;
        for (int T = 32; T <= 64; T += 32)
            for (int th = 1; th <= 3; th++) {
                uint64_t h = render_hash(T, th, (lt_simd_backend)b);
                fprintf(stderr, "  %s tile %d threads %d: %016llx\n", lt_simd_name((lt_simd_backend)b), T, th,
                        (unsigned long long)h);
                if (h != ref)
                    fail_msg("backend %s, tile %d, %d threads: hash %016llx, scalar/64/1 gave %016llx",
                             lt_simd_name((lt_simd_backend)b), T, th, (unsigned long long)h, (unsigned long long)ref);
                runs++;
            }
    }
    lt_simd_set(keep);
    printf("visibility hash %016llx over %d backend x tile x thread runs (%s)\n", (unsigned long long)ref, runs, LT_ARCH);
    if (GOLDEN != 0x0ull && ref != GOLDEN)
        fail_msg("visibility hash %016llx differs from the x86-64 golden %016llx", (unsigned long long)ref,
                 (unsigned long long)GOLDEN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_watertight_fans),
        cmocka_unit_test(test_watertight_grids),
        cmocka_unit_test(test_near_plane),
        cmocka_unit_test(test_bit_identical),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
