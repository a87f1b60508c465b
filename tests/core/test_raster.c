/* Rasterizer: fill rule and subpixel moves against a scalar 64-bit reference, large coordinates,
 * degenerate and non-finite input, vertex-order invariance of depth, culling. In the style of
 * dEQP's fill-rule cases and piglit's triangle-rasterization tests. Viewports are small so the
 * suite stays fast under qemu. */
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

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
static int64_t rnd_range(int64_t lo, int64_t hi) { return lo + (int64_t)(rnd() % (uint64_t)(hi - lo + 1)); }

/* ---- the reference: exact 64-bit edge functions at pixel centres, top-left rule ---- */

typedef struct { int64_t X, Y; } ip;

static int ref_topleft(int64_t dx, int64_t dy) { return dy < 0 || (dy == 0 && dx > 0); }

/* Fills cov[W*H] with 1 where the triangle covers a pixel centre. Returns the pixel count.
 * cull: drop when back-facing (front = counter-clockwise in NDC = negative area here). */
static int ref_raster(const ip v_in[3], int cull, int W, int H, uint8_t *cov)
{
    memset(cov, 0, (size_t)W * (size_t)H);
    ip v[3] = {v_in[0], v_in[1], v_in[2]};
    int64_t area = (v[1].X - v[0].X) * (v[2].Y - v[0].Y) - (v[1].Y - v[0].Y) * (v[2].X - v[0].X);
    if (area == 0 || (cull && area > 0)) return 0;
    if (area < 0) {
        ip t = v[1];
        v[1] = v[2];
        v[2] = t;
    }
    int n = 0;
    for (int py = 0; py < H; py++)
        for (int px = 0; px < W; px++) {
            int64_t Px = 16 * (int64_t)px + 8, Py = 16 * (int64_t)py + 8;
            int in = 1;
            for (int k = 0; k < 3 && in; k++) {
                const ip *a = &v[(k + 1) % 3], *b = &v[(k + 2) % 3];
                int64_t dx = b->X - a->X, dy = b->Y - a->Y;
                int64_t e = dx * (Py - a->Y) - dy * (Px - a->X);
                if (!(e > 0 || (e == 0 && ref_topleft(dx, dy)))) in = 0;
            }
            cov[py * W + px] = (uint8_t)in;
            n += in;
        }
    return n;
}

/* ---- drawing triangles given in subpixels, identity camera (w = 1) ---- */

static lt_raster_camera cam_identity(void)
{
    lt_raster_camera c;
    lt_raster_mat_identity(c.view);
    lt_raster_mat_identity(c.proj);
    return c;
}

/* Exact for power-of-two W, H: snap((X / (8W) - 1) ...) gives back X. */
static void sub_to_ndc(int64_t X, int64_t Y, int W, int H, float *out)
{
    out[0] = (float)((double)X / (8.0 * W) - 1.0);
    out[1] = (float)(1.0 - (double)Y / (8.0 * H));
}

static lt_raster *mk(int W, int H, int T, int workers)
{
    lt_raster_config c = {W, H, T, workers, 1, 0, 0};
    lt_raster *r = lt_raster_create(&c, NULL, 0);
    assert_non_null(r);
    return r;
}

static void draw_one(lt_raster *r, const float *pos, uint32_t nv, const uint32_t *idx, uint32_t nt, int cull)
{
    lt_raster_camera cam = cam_identity();
    lt_raster_draw d = {pos, idx, nv, nt, {0}, cull};
    lt_raster_mat_identity(d.model);
    assert_int_equal(lt_raster_setup(r, &cam, &d, 1, NULL), 0);
    lt_raster_run(r, NULL);
}

static int draw_sub_tri(lt_raster *r, const ip v[3], float z, int cull, int W, int H)
{
    float pos[9];
    for (int k = 0; k < 3; k++) {
        sub_to_ndc(v[k].X, v[k].Y, W, H, &pos[3 * k]);
        pos[3 * k + 2] = z;
    }
    static const uint32_t idx[3] = {0, 1, 2};
    draw_one(r, pos, 3, idx, 1, cull);
    const lt_raster_vis *vis = lt_raster_vis_get(r);
    int n = 0;
    for (int i = 0; i < W * H; i++) n += vis->draw[i] != LT_RASTER_NONE;
    return n;
}

static int compare_cov(lt_raster *r, const uint8_t *cov, int W, int H, const ip v[3])
{
    const lt_raster_vis *vis = lt_raster_vis_get(r);
    for (int i = 0; i < W * H; i++) {
        int got = vis->draw[i] != LT_RASTER_NONE;
        if (got != cov[i] || vis->overdraw[i] != cov[i]) {
            printf("mismatch at (%d,%d): got %d (overdraw %u) want %d; tri (%lld,%lld) (%lld,%lld) (%lld,%lld)\n",
                   i % W, i / W, got, vis->overdraw[i], cov[i], (long long)v[0].X, (long long)v[0].Y,
                   (long long)v[1].X, (long long)v[1].Y, (long long)v[2].X, (long long)v[2].Y);
            return 0;
        }
    }
    return 1;
}

static void random_tri(ip v[3], int W, int H, int mode)
{
    int64_t span = 16 * (int64_t)W;
    for (int k = 0; k < 3; k++) {
        v[k].X = rnd_range(-span / 4, span + span / 4);
        v[k].Y = rnd_range(-span / 4, 16 * (int64_t)H + span / 4);
        if (mode & 1) v[k].X = (v[k].X & ~15) + 8; /* on pixel centres: centres exactly on edges */
        if (mode & 1) v[k].Y = (v[k].Y & ~15) + 8;
    }
    if (mode & 2) v[1].Y = v[0].Y; /* horizontal edge */
    if (mode & 4) v[2].X = v[0].X; /* vertical edge */
    if (mode & 8) {                /* small */
        for (int k = 1; k < 3; k++) {
            v[k].X = v[0].X + rnd_range(-40, 40);
            v[k].Y = v[0].Y + rnd_range(-40, 40);
        }
    }
}

static void test_fill_rule(void **state)
{
    (void)state;
    const int W = 64, H = 64;
    uint8_t *cov = malloc((size_t)W * H);
    for (int T = 32; T <= 64; T += 32) {
        lt_raster *r = mk(W, H, T, 1);
        for (int i = 0; i < 1500; i++) {
            ip v[3];
            int mode = (int)(rnd() % 16);
            random_tri(v, W, H, mode);
            int cull = (int)(rnd() % 2);
            ref_raster(v, cull, W, H, cov);
            draw_sub_tri(r, v, 0.25f, cull, W, H);
            if (!compare_cov(r, cov, W, H, v)) fail_msg("fill rule mismatch, case %d, T %d", i, T);
        }
        lt_raster_destroy(r);
    }
    free(cov);
}

/* Two triangles sharing an edge whose pixel centres lie exactly on it: each centre is drawn once. */
static void test_shared_edge_on_centres(void **state)
{
    (void)state;
    const int W = 32, H = 32;
    lt_raster *r = mk(W, H, 32, 1);
    /* a square split along its diagonal, corners on pixel centres; diagonal passes centres */
    for (int flip = 0; flip < 2; flip++) {
        float pos[12];
        ip q[4] = {{8 + 16 * 2, 8 + 16 * 2}, {8 + 16 * 20, 8 + 16 * 2}, {8 + 16 * 20, 8 + 16 * 20}, {8 + 16 * 2, 8 + 16 * 20}};
        for (int k = 0; k < 4; k++) {
            sub_to_ndc(q[k].X, q[k].Y, W, H, &pos[3 * k]);
            pos[3 * k + 2] = 0.0f;
        }
        uint32_t idx0[6] = {0, 1, 2, 0, 2, 3}, idx1[6] = {0, 1, 3, 1, 2, 3};
        draw_one(r, pos, 4, flip ? idx1 : idx0, 2, 0);
        const lt_raster_vis *vis = lt_raster_vis_get(r);
        int n = 0;
        for (int i = 0; i < W * H; i++) {
            assert_true(vis->overdraw[i] <= 1);
            n += (int)vis->overdraw[i];
        }
        /* centres from 2 to 19 inclusive on the left/top, right and bottom edges excluded: 18 x 18 */
        assert_int_equal(n, 18 * 18);
    }
    lt_raster_destroy(r);
}

/* Moving a vertex by one subpixel changes exactly the pixels whose centre the edge crosses. */
static void test_subpixel_moves(void **state)
{
    (void)state;
    const int W = 32, H = 32;
    uint8_t *c0 = malloc((size_t)W * H), *c1 = malloc((size_t)W * H);
    uint8_t *g0 = malloc((size_t)W * H);
    lt_raster *r = mk(W, H, 32, 1);
    int changed_total = 0;
    for (int i = 0; i < 400; i++) {
        ip v[3];
        random_tri(v, W, H, (int)(rnd() % 2));
        ref_raster(v, 0, W, H, c0);
        draw_sub_tri(r, v, 0.0f, 0, W, H);
        assert_true(compare_cov(r, c0, W, H, v));
        const lt_raster_vis *vis = lt_raster_vis_get(r);
        for (int p = 0; p < W * H; p++) g0[p] = vis->draw[p] != LT_RASTER_NONE;
        int k = (int)(rnd() % 3);
        ip w[3] = {v[0], v[1], v[2]};
        switch (rnd() % 4) {
        case 0: w[k].X++; break;
        case 1: w[k].X--; break;
        case 2: w[k].Y++; break;
        default: w[k].Y--; break;
        }
        ref_raster(w, 0, W, H, c1);
        draw_sub_tri(r, w, 0.0f, 0, W, H);
        assert_true(compare_cov(r, c1, W, H, w));
        for (int p = 0; p < W * H; p++) {
            int got = vis->draw[p] != LT_RASTER_NONE;
            if (got == g0[p]) continue;
            changed_total++;
            /* the centre must lie between the old and new position of an edge at vertex k: on
             * or across it, so the old and new edge functions differ in sign or one is zero */
            int64_t Px = 16 * (int64_t)(p % W) + 8, Py = 16 * (int64_t)(p / W) + 8;
            int crossed = 0;
            for (int j = 0; j < 3; j++) {
                if (j == k) continue;
                int64_t eo = (v[k].X - v[j].X) * (Py - v[j].Y) - (v[k].Y - v[j].Y) * (Px - v[j].X);
                int64_t en = (w[k].X - w[j].X) * (Py - w[j].Y) - (w[k].Y - w[j].Y) * (Px - w[j].X);
                if ((eo <= 0 && en >= 0) || (eo >= 0 && en <= 0)) crossed = 1;
            }
            assert_true(crossed);
        }
    }
    assert_true(changed_total > 0);
    lt_raster_destroy(r);
    free(c0);
    free(c1);
    free(g0);
}

/* Vertices 10^5 screen widths away (the 64-bit edge path) match the reference exactly. */
static void test_large_coordinates(void **state)
{
    (void)state;
    const int W = 64, H = 64;
    uint8_t *cov = malloc((size_t)W * H);
    lt_raster *r = mk(W, H, 64, 1);
    const int64_t far = (int64_t)100000 * 16 * W;
    int drawn = 0;
    for (int i = 0; i < 300; i++) {
        ip v[3];
        random_tri(v, W, H, 0);
        int nfar = 1 + (int)(rnd() % 2);
        for (int k = 0; k < nfar; k++) {
            v[k].X = (rnd() & 1) ? far + rnd_range(0, 1 << 20) : -far - rnd_range(0, 1 << 20);
            v[k].Y = rnd_range(-far, far);
        }
        /* snap works in float NDC: keep the coordinates representable so the test compares
         * rasterization, not input rounding */
        for (int k = 0; k < 3; k++) {
            float p[2];
            sub_to_ndc(v[k].X, v[k].Y, W, H, p);
            v[k].X = (int64_t)llrint(((double)p[0] * 0.5 + 0.5) * 16.0 * W);
            v[k].Y = (int64_t)llrint((0.5 - (double)p[1] * 0.5) * 16.0 * H);
        }
        int n = ref_raster(v, 0, W, H, cov);
        draw_sub_tri(r, v, 0.5f, 0, W, H);
        drawn += n > 0;
        if (!compare_cov(r, cov, W, H, v)) fail_msg("large-coordinate mismatch, case %d", i);
    }
    assert_true(drawn > 50);
    lt_raster_destroy(r);
    free(cov);
}

static void test_degenerate(void **state)
{
    (void)state;
    const int W = 32, H = 32;
    uint8_t *cov = malloc((size_t)W * H);
    lt_raster *r = mk(W, H, 32, 1);
    /* zero area: repeated and collinear vertices */
    ip z1[3] = {{100, 100}, {100, 100}, {300, 200}}, z2[3] = {{8, 8}, {208, 108}, {408, 208}};
    assert_int_equal(draw_sub_tri(r, z1, 0, 0, W, H), 0);
    assert_int_equal(lt_raster_stats_get(r).degenerate, 1);
    assert_int_equal(draw_sub_tri(r, z2, 0, 0, W, H), 0);
    assert_int_equal(lt_raster_stats_get(r).degenerate, 1);
    /* slivers and sub-pixel triangles match the reference */
    for (int i = 0; i < 400; i++) {
        ip v[3];
        random_tri(v, W, H, 0);
        if (i % 2) { /* sliver: third vertex one subpixel off the line of the first two */
            v[2].X = (v[0].X + v[1].X) / 2 + 1;
            v[2].Y = (v[0].Y + v[1].Y) / 2;
        } else { /* sub-pixel */
            v[1].X = v[0].X + rnd_range(-12, 12);
            v[1].Y = v[0].Y + rnd_range(-12, 12);
            v[2].X = v[0].X + rnd_range(-12, 12);
            v[2].Y = v[0].Y + rnd_range(-12, 12);
        }
        ref_raster(v, 0, W, H, cov);
        draw_sub_tri(r, v, 0, 0, W, H);
        assert_true(compare_cov(r, cov, W, H, v));
    }
    lt_raster_destroy(r);
    free(cov);
}

static void test_nonfinite(void **state)
{
    (void)state;
    const int W = 32, H = 32;
    lt_raster *r = mk(W, H, 32, 1);
    float pos[] = {-0.9f, -0.9f, 0, 0.9f, -0.9f, 0, 0, 0.9f, 0, NAN, 0, 0, INFINITY, 0, 0, 0, -INFINITY, 0,
                   0, 0, NAN};
    uint32_t idx[] = {0, 1, 2, 0, 1, 3, 4, 1, 2, 0, 5, 2, 6, 1, 2, 3, 4, 5, 2, 1, 0};
    draw_one(r, pos, 7, idx, 7, 0);
    lt_raster_stats s = lt_raster_stats_get(r);
    assert_int_equal(s.nonfinite, 5);
    assert_int_equal(s.setup_tris, 2); /* the good triangle, twice (once per winding) */
    const lt_raster_vis *vis = lt_raster_vis_get(r);
    int n = 0;
    for (int i = 0; i < W * H; i++) {
        if (vis->draw[i] == LT_RASTER_NONE) continue;
        n++;
        assert_true(vis->tri[i] == 0 || vis->tri[i] == 6);
        assert_false(isnan(vis->b1[i]) || isnan(vis->b2[i]));
    }
    assert_true(n > 100);
    /* an out-of-range index is dropped and counted */
    uint32_t bad[] = {0, 1, 99};
    draw_one(r, pos, 3, bad, 1, 0);
    assert_int_equal(lt_raster_stats_get(r).bad_index, 1);
    lt_raster_destroy(r);
}

static void test_culling(void **state)
{
    (void)state;
    const int W = 32, H = 32;
    lt_raster *r = mk(W, H, 32, 1);
    float ccw[] = {-0.8f, -0.8f, 0, 0.8f, -0.8f, 0, 0, 0.8f, 0}; /* counter-clockwise in NDC: front */
    uint32_t f[] = {0, 1, 2}, b[] = {0, 2, 1};
    draw_one(r, ccw, 3, f, 1, 1);
    assert_int_equal(lt_raster_stats_get(r).culled, 0);
    assert_true(lt_raster_stats_get(r).fragments > 100);
    draw_one(r, ccw, 3, b, 1, 1);
    assert_int_equal(lt_raster_stats_get(r).culled, 1);
    assert_int_equal(lt_raster_stats_get(r).fragments, 0);
    draw_one(r, ccw, 3, b, 1, 0);
    assert_true(lt_raster_stats_get(r).fragments > 100);
    lt_raster_destroy(r);
}

/* Depth and barycentrics do not depend on vertex order; a coplanar mesh with shared edges gets
 * the same depth buffer whatever the order of each triangle's vertices, and depth follows the
 * plane. */
static void test_depth_order_invariance(void **state)
{
    (void)state;
    enum { N = 6 };
    const int W = 64, H = 64;
    lt_raster *r = mk(W, H, 32, 1);
    lt_raster_camera cam;
    lt_raster_mat_identity(cam.view);
    lt_raster_mat_perspective(cam.proj, 60.0, 1.0, 0.1, 50.0);
    /* a tilted plane of (N+1)^2 jittered vertices */
    float pos[3 * (N + 1) * (N + 1)];
    for (int j = 0; j <= N; j++)
        for (int i = 0; i <= N; i++) {
            float x = -1.5f + 3.0f * (float)i / N + (i > 0 && i < N ? (float)(rnd() % 100) * 0.002f : 0.0f);
            float y = -1.5f + 3.0f * (float)j / N + (j > 0 && j < N ? (float)(rnd() % 100) * 0.002f : 0.0f);
            float *p = &pos[3 * (j * (N + 1) + i)];
            p[0] = x;
            p[1] = y;
            p[2] = -3.0f - 0.4f * x - 0.25f * y;
        }
    uint32_t idx[6 * N * N], idx2[6 * N * N];
    int nt = 0;
    for (int j = 0; j < N; j++)
        for (int i = 0; i < N; i++) {
            uint32_t a = (uint32_t)(j * (N + 1) + i), b = a + 1, c = a + (uint32_t)N + 1, d = c + 1;
            uint32_t t[6] = {a, b, d, a, d, c};
            memcpy(&idx[3 * nt], t, sizeof t);
            nt += 2;
        }
    lt_raster_draw dr = {pos, idx, (uint32_t)((N + 1) * (N + 1)), (uint32_t)nt, {0}, 0};
    lt_raster_mat_identity(dr.model);
    assert_int_equal(lt_raster_setup(r, &cam, &dr, 1, NULL), 0);
    lt_raster_run(r, NULL);
    const lt_raster_vis *vis = lt_raster_vis_get(r);
    uint32_t *d0 = malloc(sizeof(uint32_t) * W * H), *t0 = malloc(sizeof(uint32_t) * W * H);
    memcpy(d0, vis->depth, sizeof(uint32_t) * W * H);
    memcpy(t0, vis->tri, sizeof(uint32_t) * W * H);
    for (int i = 0; i < W * H; i++) assert_true(vis->overdraw[i] <= 1);
    for (int rep = 0; rep < 8; rep++) {
        for (int t = 0; t < nt; t++) {
            int rot = (int)(rnd() % 3), refl = (int)(rnd() % 2);
            uint32_t v[3] = {idx[3 * t + rot], idx[3 * t + (rot + 1) % 3], idx[3 * t + (rot + 2) % 3]};
            if (refl) {
                uint32_t tmp = v[1];
                v[1] = v[2];
                v[2] = tmp;
            }
            memcpy(&idx2[3 * t], v, sizeof v);
        }
        dr.indices = idx2;
        assert_int_equal(lt_raster_setup(r, &cam, &dr, 1, NULL), 0);
        lt_raster_run(r, NULL);
        assert_memory_equal(vis->depth, d0, sizeof(uint32_t) * W * H);
        assert_memory_equal(vis->tri, t0, sizeof(uint32_t) * W * H);
    }
    /* depth follows the plane: z_win from the plane equation of the camera-space plane */
    int covered = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            uint32_t z = vis->depth[y * W + x];
            if (vis->tri[y * W + x] == LT_RASTER_NONE) continue;
            covered++;
            double f = 1.0 / tan(30.0 * 3.14159265358979 / 180.0);
            double nx = (2.0 * (x + 0.5) / W - 1.0) / f, ny = (1.0 - 2.0 * (y + 0.5) / H) / f;
            /* ray (nx, ny, -1) t hits z = -3 - 0.4x - 0.25y */
            double t = 3.0 / (1.0 - 0.4 * nx - 0.25 * ny);
            double ze = -t, n = 0.1, fa = 50.0;
            double zn = ((fa + n) / (n - fa) * ze + 2.0 * fa * n / (n - fa)) / -ze;
            double want = (zn * 0.5 + 0.5) * (double)LT_RASTER_DEPTH_ONE;
            /* snapping moves a vertex up to 1/32 px along a slope of ~3e-4 per pixel */
            if (!(fabs((double)z - want) < 2e-5 * (double)LT_RASTER_DEPTH_ONE)) fail_msg("depth at (%d,%d) %u want %.1f", x, y, z, want);
        }
    assert_true(covered > W * H / 4);
    free(d0);
    free(t0);
    lt_raster_destroy(r);
}

/* The nearer of two overlapping triangles wins, whatever the draw order; equal depth keeps the
 * first drawn (less-than test). */
static void test_depth_test(void **state)
{
    (void)state;
    const int W = 32, H = 32;
    lt_raster *r = mk(W, H, 32, 1);
    float pos[] = {-0.9f, -0.9f, 0.5f, 0.9f, -0.9f, 0.5f, 0, 0.9f, 0.5f,
                   -0.9f, 0.9f, -0.5f, 0, -0.9f, -0.5f, 0.9f, 0.9f, -0.5f};
    uint32_t a[] = {0, 1, 2, 3, 4, 5}, b[] = {3, 4, 5, 0, 1, 2};
    draw_one(r, pos, 6, a, 2, 0);
    const lt_raster_vis *vis = lt_raster_vis_get(r);
    int both = 0;
    for (int i = 0; i < W * H; i++)
        if (vis->overdraw[i] == 2) {
            both++;
            assert_int_equal(vis->tri[i], 1);
            assert_int_equal(vis->depth[i], (uint32_t)(0.25 * LT_RASTER_DEPTH_ONE));
        }
    assert_true(both > 50);
    draw_one(r, pos, 6, b, 2, 0);
    for (int i = 0; i < W * H; i++)
        if (vis->overdraw[i] == 2) assert_int_equal(vis->tri[i], 0);
    lt_raster_destroy(r);
}

static void test_config(void **state)
{
    (void)state;
    char err[128];
    lt_raster_config bad = {0, 10, 32, 1, 0, 0, 0};
    assert_null(lt_raster_create(&bad, err, sizeof err));
    assert_non_null(strstr(err, "viewport"));
    lt_raster_config bad2 = {10, 10, 48, 1, 0, 0, 0};
    assert_null(lt_raster_create(&bad2, err, sizeof err));
    assert_non_null(strstr(err, "tile size 48"));
    lt_raster_config ok = {37, 29, 0, 0, 0, 0, 0};
    lt_raster *r = lt_raster_create(&ok, err, sizeof err);
    assert_non_null(r);
    const int T = LT_RASTER_DEFAULT_TILE;
    assert_int_equal(lt_raster_tile_size(r), T);
    assert_int_equal(lt_raster_tile_count(r), ((37 + T - 1) / T) * ((29 + T - 1) / T));
    assert_null(lt_raster_vis_get(r)->overdraw);
    /* an empty frame clears the buffer */
    lt_raster_camera cam = cam_identity();
    assert_int_equal(lt_raster_setup(r, &cam, NULL, 0, NULL), 0);
    lt_raster_run(r, NULL);
    assert_int_equal(lt_raster_vis_get(r)->draw[0], LT_RASTER_NONE);
    assert_int_equal(lt_raster_vis_get(r)->depth[37 * 29 - 1], LT_RASTER_DEPTH_CLEAR);
    lt_raster_destroy(r);
}

/* A tile rastered into a buffer of its own (lt_raster_tile_into, stride = tile size) holds the
 * bits of the frame-sized buffer, and its left-packed covered pixels are exactly the covered ones
 * in row order, with their common draw only where one draw covers the tile: every backend, both
 * tile sizes, an 80 x 72 viewport (partial tiles), two overlapping draws. */
static void test_tile_into(void **state)
{
    (void)state;
    const int W = 80, H = 72;
    float pos[] = {-1.4f, -1.2f, -3.0f, 1.3f, -1.0f, -3.2f, 0.2f, 1.4f, -2.8f, -0.3f, -0.6f, -2.0f, 0.9f, -0.2f, -2.2f, 0.1f, 0.8f, -2.1f};
    uint32_t idx0[] = {0, 1, 2}, idx1[] = {3, 4, 5};
    lt_raster_draw dr[2] = {{pos, idx0, 6, 1, {0}, 0}, {pos, idx1, 6, 1, {0}, 0}};
    lt_raster_mat_identity(dr[0].model);
    lt_raster_mat_identity(dr[1].model);
    lt_raster_camera cam;
    lt_raster_mat_identity(cam.view);
    lt_raster_mat_perspective(cam.proj, 60.0, (double)W / H, 0.1, 50.0);
    const lt_simd_backend keep = lt_simd_active();
    int checked = 0, single = 0, mixed = 0;
    for (int b = 0; b < LT_SIMD_COUNT; b++) {
        if (!lt_simd_available((lt_simd_backend)b)) continue;
        lt_simd_set((lt_simd_backend)b);
        for (int T = 32; T <= 64; T *= 2) {
            lt_raster *r = mk(W, H, T, 1);
            assert_int_equal(lt_raster_setup(r, &cam, dr, 2, NULL), 0);
            lt_raster_run(r, NULL);
            const lt_raster_vis *v = lt_raster_vis_get(r);
            uint32_t dw[64 * 64], tr[64 * 64], dp[64 * 64], od[64 * 64];
            float b1[64 * 64], b2[64 * 64];
            int32_t cov[64 * 64 + 8];
            for (int t = 0; t < lt_raster_tile_count(r); t++) {
                int x0, y0, x1, y1, nc = -1;
                uint32_t one = 7;
                lt_raster_tile_rect(r, t, &x0, &y0, &x1, &y1);
                const lt_raster_view view = {dw, tr, b1, b2, dp, od, T, cov, &nc, &one};
                lt_raster_tile_into(r, t, 0, &view);
                int n = 0;
                uint32_t d0 = LT_RASTER_NONE;
                int several = 0;
                for (int y = y0; y < y1; y++)
                    for (int x = x0; x < x1; x++) {
                        const size_t g = (size_t)y * W + (size_t)x;
                        const int l = (y - y0) * T + (x - x0);
                        if (dw[l] != v->draw[g] || tr[l] != v->tri[g] || dp[l] != v->depth[g] || od[l] != v->overdraw[g] ||
                            memcmp(&b1[l], &v->b1[g], 4) != 0 || memcmp(&b2[l], &v->b2[g], 4) != 0)
                            fail_msg("%s T %d pixel (%d, %d): the tile differs from the frame", lt_simd_name((lt_simd_backend)b), T, x, y);
                        if (v->draw[g] == LT_RASTER_NONE) continue;
                        if (n >= nc || cov[n] != l) fail_msg("pixel (%d, %d): not the %d-th packed", x, y, n);
                        n++;
                        if (d0 == LT_RASTER_NONE) d0 = v->draw[g];
                        else if (d0 != v->draw[g]) several = 1;
                    }
                assert_int_equal(n, nc);
                assert_int_equal(one, several ? LT_RASTER_NONE : d0);
                single += !several && n > 0;
                mixed += several;
                checked++;
            }
            lt_raster_destroy(r);
        }
    }
    lt_simd_set(keep);
    assert_true(checked > 0 && single > 0 && mixed > 0);
}

/* The vertex hook runs inside the vertex pass: every piece exactly once, with one count, whether
 * the pass runs on a pool or on this thread; removed, it runs no more. */
typedef struct hook_log {
    int calls[64], npieces, bad;
} hook_log;
static void hook_fn(void *ctx, int piece, int npieces)
{
    hook_log *h = ctx;
    const int seen = __atomic_exchange_n(&h->npieces, npieces, __ATOMIC_RELAXED);
    if (piece < 0 || piece >= 64 || (seen && npieces != seen)) __atomic_fetch_add(&h->bad, 1, __ATOMIC_RELAXED);
    else __atomic_fetch_add(&h->calls[piece], 1, __ATOMIC_RELAXED);
}
static void test_vertex_hook(void **state)
{
    (void)state;
    float pos[] = {-1, -1, -3, 1, -1, -3, 0, 1, -3};
    uint32_t idx[] = {0, 1, 2};
    lt_raster_draw dr = {pos, idx, 3, 1, {0}, 0};
    lt_raster_mat_identity(dr.model);
    lt_raster_camera cam;
    lt_raster_mat_identity(cam.view);
    lt_raster_mat_perspective(cam.proj, 60.0, 1.0, 0.1, 50.0);
    lt_pool *pool = lt_pool_create(2);
    assert_non_null(pool);
    for (int p = 0; p < 2; p++) {
        lt_raster *r = mk(32, 32, 32, 2);
        hook_log h;
        memset(&h, 0, sizeof h);
        lt_raster_set_vertex_hook(r, hook_fn, &h);
        assert_int_equal(lt_raster_setup(r, &cam, &dr, 1, p ? pool : NULL), 0);
        assert_int_equal(h.bad, 0);
        assert_true(h.npieces >= 1 && h.npieces <= 64);
        for (int i = 0; i < h.npieces; i++) assert_int_equal(h.calls[i], 1);
        lt_raster_set_vertex_hook(r, NULL, NULL);
        assert_int_equal(lt_raster_setup(r, &cam, &dr, 1, p ? pool : NULL), 0);
        for (int i = 0; i < h.npieces; i++) assert_int_equal(h.calls[i], 1);
        lt_raster_destroy(r);
    }
    lt_pool_destroy(pool);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fill_rule),
        cmocka_unit_test(test_shared_edge_on_centres),
        cmocka_unit_test(test_subpixel_moves),
        cmocka_unit_test(test_large_coordinates),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_nonfinite),
        cmocka_unit_test(test_culling),
        cmocka_unit_test(test_depth_order_invariance),
        cmocka_unit_test(test_depth_test),
        cmocka_unit_test(test_config),
        cmocka_unit_test(test_tile_into),
        cmocka_unit_test(test_vertex_hook),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
