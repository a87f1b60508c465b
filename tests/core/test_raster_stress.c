/* Rasterizer stress test: 10^4 random fans and strips that tile a closed box around the eye, so
 * every pixel centre of the view sees the surface exactly once. The box's faces come close to
 * the eye, so their triangles are huge on screen and have vertices behind the camera (clipped at
 * the near plane); fan centres next to a face's border make slivers; and every face also carries
 * degenerate triangles (repeated vertices) that must cover nothing.
 *
 * What "exactly once" can mean after snapping: a triangle thinner on screen than the 1/16-pixel
 * snap grid (a sliver, or any triangle seen edge-on) may flip its orientation when its vertices
 * snap, and then overlaps its neighbour. What watertight integer rasterization guarantees is the
 * winding number: with every triangle facing the eye, at every pixel centre the front-facing
 * coverage minus the back-facing coverage is exactly 1, with no exception. So each scene is drawn
 * twice with back faces culled (the overdraw AOV counts fragments passing coverage), once as is
 * and once with every triangle reversed, and front - back must be 1 at every pixel; where no
 * triangle flipped, front is 1 and back 0, which covers nearly every pixel (checked too).
 * Checked on every backend this machine runs, tile sizes 32 and 64, one and two threads, and the
 * visibility buffers must be identical across all of them. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/simd_backend.h"
#include "platform/threads.h"
#include "raster/raster.h"

static uint64_t rng_state = 0x5eed5eed12345678ull;
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
static double rndu(void) { return (double)(rnd() >> 11) * (1.0 / 9007199254740992.0); }
static double rnds(double a, double b) { return a + (b - a) * rndu(); }

#define N 8                         /* segments per cube edge: boundary vertices at -1 + 2i/N, exact */
#define MAXV (6 * (N + 1) * (N + 1) + 6 * 8)
#define MAXT (6 * (2 * N * N + 4 * N + 3))

typedef struct mesh {
    float pos[3 * MAXV];
    uint32_t idx[3 * MAXT], rev[3 * MAXT]; /* rev: every triangle reversed */
    uint32_t nv, nt;
    int fans, strips, degenerate;
} mesh;

/* The point (u, v) of face f (u, v in [-1, 1]); faces are the planes x, y, z = +-1. The same
 * (u, v) on a shared edge gives the same floats on both faces, so the box is closed exactly. */
static uint32_t vert(mesh *m, int f, double u, double v)
{
    const int axis = f / 2;
    const double s = f % 2 ? -1.0 : 1.0;
    double c[3];
    c[axis] = s;
    c[(axis + 1) % 3] = u;
    c[(axis + 2) % 3] = v;
    for (int k = 0; k < 3; k++) m->pos[3 * m->nv + (uint32_t)k] = (float)c[k];
    return m->nv++;
}

/* A triangle of face f, wound to face the inside of the box (where the eye is). */
static void tri(mesh *m, int f, uint32_t a, uint32_t b, uint32_t c)
{
    const float *pa = &m->pos[3 * a], *pb = &m->pos[3 * b], *pc = &m->pos[3 * c];
    double u[3], v[3];
    for (int k = 0; k < 3; k++) {
        u[k] = (double)pb[k] - pa[k];
        v[k] = (double)pc[k] - pa[k];
    }
    const int axis = f / 2;
    const double n = u[(axis + 1) % 3] * v[(axis + 2) % 3] - u[(axis + 2) % 3] * v[(axis + 1) % 3];
    const double inward = f % 2 ? 1.0 : -1.0; /* face at +1 has its inside towards -axis */
    if (n * inward < 0) {
        uint32_t t = b;
        b = c;
        c = t;
    }
    uint32_t *o = &m->idx[3 * m->nt], *r = &m->rev[3 * m->nt];
    o[0] = r[0] = a;
    o[1] = r[2] = b;
    o[2] = r[1] = c;
    m->nt++;
}

static double grid(int i) { return -1.0 + 2.0 * i / N; }

/* A face as one fan around a random interior centre over its 4N border vertices. A centre near
 * the border makes slivers; the face is a convex square, so the fan never folds. */
static void face_fan(mesh *m, int f)
{
    double cu = rnds(-0.9, 0.9), cv = rnds(-0.9, 0.9);
    if (rnd() % 3 == 0) cu = (rnd() & 1 ? 1.0 : -1.0) * (1.0 - rnds(1e-4, 1e-2)); /* slivers */
    uint32_t c = vert(m, f, cu, cv);
    uint32_t ring[4 * N];
    int n = 0;
    for (int i = 0; i < N; i++) ring[n++] = vert(m, f, grid(i), -1.0);
    for (int i = 0; i < N; i++) ring[n++] = vert(m, f, 1.0, grid(i));
    for (int i = N; i > 0; i--) ring[n++] = vert(m, f, grid(i), 1.0);
    for (int i = N; i > 0; i--) ring[n++] = vert(m, f, -1.0, grid(i));
    for (int i = 0; i < n; i++) tri(m, f, c, ring[i], ring[(i + 1) % n]);
    m->fans++;
}

/* A face as N triangle strips, one per row of an N x N grid whose inner vertices are jittered in
 * the face's plane by less than a quarter cell (quads stay convex, so neither diagonal folds);
 * border vertices stay on the grid so that neighbouring faces share them. */
static void face_strips(mesh *m, int f)
{
    uint32_t g[N + 1][N + 1];
    const double j = 0.24 * 2.0 / N;
    for (int y = 0; y <= N; y++)
        for (int x = 0; x <= N; x++) {
            double u = grid(x), v = grid(y);
            if (x > 0 && x < N && y > 0 && y < N) {
                u += rnds(-j, j);
                v += rnds(-j, j);
            }
            g[y][x] = vert(m, f, u, v);
        }
    for (int y = 0; y < N; y++) {
        /* strip order: g[y][0], g[y+1][0], g[y][1], g[y+1][1], ...; triangle i of a strip is
         * (s_i, s_i+1, s_i+2) */
        uint32_t s[2 * (N + 1)];
        for (int x = 0; x <= N; x++) {
            s[2 * x] = g[y][x];
            s[2 * x + 1] = g[y + 1][x];
        }
        for (int i = 0; i + 2 < 2 * (N + 1); i++) {
            tri(m, f, s[i], s[i + 1], s[i + 2]); /* tri() winds it */
        }
        m->strips++;
    }
}

/* Zero-area triangles on a face: a repeated vertex, in each position. (Three distinct collinear
 * points would not do: snapping may give their images a sliver of area.) */
static void face_degenerate(mesh *m, int f)
{
    uint32_t a = vert(m, f, rnds(-1, 1), rnds(-1, 1)), b = vert(m, f, rnds(-1, 1), rnds(-1, 1));
    tri(m, f, a, a, b);
    tri(m, f, a, b, b);
    tri(m, f, b, a, b);
    m->degenerate += 3;
}

static void make_box(mesh *m)
{
    m->nv = m->nt = 0;
    for (int f = 0; f < 6; f++) {
        if (rnd() % 2) face_fan(m, f);
        else face_strips(m, f);
        face_degenerate(m, f);
    }
}

/* A camera inside the box, at least 0.35 from every face: the nearest visible point then has a
 * view depth >= 0.35 * cos(63 deg) > 0.15 (the widest frustum corner below), beyond the near
 * plane at 0.05, and the farthest (< 3.5) is inside the far plane. */
static void make_camera(lt_raster_camera *cam, int W, int H)
{
    float eye[3], at[3], up[3] = {0, 1, 0};
    for (int k = 0; k < 3; k++) eye[k] = (float)rnds(-0.65, 0.65);
    double d[3], l2;
    do {
        for (int k = 0; k < 3; k++) d[k] = rnds(-1, 1);
        l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    } while (l2 < 0.1 || l2 > 1.0);
    for (int k = 0; k < 3; k++) at[k] = eye[k] + (float)d[k];
    if (d[1] * d[1] > 0.8 * l2) {
        up[0] = 1.0f;
        up[1] = 0.0f;
    }
    lt_raster_mat_look_at(cam->view, eye, at, up);
    lt_raster_mat_perspective(cam->proj, rnds(40.0, 100.0), (double)W / H, 0.05, 10.0);
}

static lt_simd_backend backends[LT_SIMD_COUNT];
static int nbackends;

static void test_exactly_once(void **state)
{
    (void)state;
    const int W = 61, H = 37; /* odd sizes: partial tiles at the right and bottom */
    const size_t npx = (size_t)W * H;
    for (int b = 0; b < LT_SIMD_COUNT; b++)
        if (lt_simd_available((lt_simd_backend)b)) backends[nbackends++] = (lt_simd_backend)b;
    assert_true(nbackends >= 1);
    const lt_simd_backend saved = lt_simd_active();
    lt_raster *rs[3];
    const int tiles[3] = {32, 64, 32}, threads[3] = {1, 1, 2};
    for (int i = 0; i < 3; i++) {
        lt_raster_config c = {W, H, tiles[i], threads[i], 1, 0, 0};
        rs[i] = lt_raster_create(&c, NULL, 0);
        assert_non_null(rs[i]);
    }
    lt_pool *pool = lt_pool_create(2);
    assert_non_null(pool);
    static mesh m;
    uint32_t *front = malloc(npx * 4), *ref_tri = malloc(npx * 4), *ref_depth = malloc(npx * 4);
    float *ref_b1 = malloc(npx * 4), *ref_b2 = malloc(npx * 4);
    assert_true(front && ref_tri && ref_depth && ref_b1 && ref_b2);
    int fans = 0, strips = 0;
    uint64_t clipped = 0, degenerate = 0, setup = 0, flipped_px = 0, px_checked = 0;
    for (int scene = 0; fans + strips < 10000; scene++) {
        make_box(&m);
        fans += m.fans;
        strips += m.strips;
        m.fans = m.strips = m.degenerate = 0;
        lt_raster_camera cam;
        make_camera(&cam, W, H);
        lt_raster_draw d = {m.pos, m.idx, m.nv, m.nt, {0}, 1}, dr = d;
        lt_raster_mat_identity(d.model);
        lt_raster_mat_identity(dr.model);
        dr.indices = m.rev;
        int first = 1;
        for (int b = 0; b < nbackends; b++)
            for (int i = 0; i < 3; i++) {
                lt_simd_set(backends[b]);
                lt_pool *p = threads[i] > 1 ? pool : NULL;
                const lt_raster_vis *v = lt_raster_vis_get(rs[i]);
                /* as wound (facing the eye), then reversed: front and back coverage */
                assert_int_equal(lt_raster_setup(rs[i], &cam, &dr, 1, p), 0);
                lt_raster_run(rs[i], p);
                memcpy(front, v->overdraw, npx * 4); /* the reversed pass's "front" is the back */
                uint64_t flipped = 0;
                for (size_t k = 0; k < npx; k++) flipped += front[k] != 0;
                assert_int_equal(lt_raster_setup(rs[i], &cam, &d, 1, p), 0);
                lt_raster_run(rs[i], p);
                for (size_t k = 0; k < npx; k++)
                    if (v->overdraw[k] != front[k] + 1 || v->draw[k] != 0)
                        fail_msg("scene %d, %s, tile %d, %d threads: pixel (%d,%d) covered %u times facing the "
                                 "eye and %u times facing away (expected one more facing it)",
                                 scene, lt_simd_name(backends[b]), tiles[i], threads[i], (int)(k % (size_t)W),
                                 (int)(k / (size_t)W), v->overdraw[k], front[k]);
                lt_raster_stats st = lt_raster_stats_get(rs[i]);
                /* not equal: stats.fragments also counts covered lanes past the viewport's edge in
                 * partial tiles (how many depends on the lane count) */
                assert_true(st.fragments >= npx);
                if (first) {
                    memcpy(ref_tri, v->tri, npx * 4);
                    memcpy(ref_depth, v->depth, npx * 4);
                    memcpy(ref_b1, v->b1, npx * 4);
                    memcpy(ref_b2, v->b2, npx * 4);
                    clipped += st.clipped;
                    degenerate += st.degenerate;
                    setup += st.setup_tris;
                    flipped_px += flipped;
                    px_checked += npx;
                    first = 0;
                } else if (memcmp(ref_tri, v->tri, npx * 4) || memcmp(ref_depth, v->depth, npx * 4) ||
                           memcmp(ref_b1, v->b1, npx * 4) || memcmp(ref_b2, v->b2, npx * 4)) {
                    fail_msg("scene %d: %s, tile %d, %d threads: visibility buffer differs", scene,
                             lt_simd_name(backends[b]), tiles[i], threads[i]);
                }
            }
    }
    lt_simd_set(saved);
    printf("stress: %d fans, %d strips; %llu clipped, %llu degenerate, %llu set up; %llu of %llu pixels under a "
           "triangle flipped by snapping\n",
           fans, strips, (unsigned long long)clipped, (unsigned long long)degenerate, (unsigned long long)setup,
           (unsigned long long)flipped_px, (unsigned long long)px_checked);
    /* the cases the test is for did occur: near-plane clipping, zero-area triangles; and plain
     * "exactly once" (no flipped sliver over the pixel) holds nearly everywhere */
    assert_true(clipped > 1000);
    assert_true(degenerate > 1000);
    assert_true(setup > 10000);
    assert_true(flipped_px * 1000 < px_checked);
    free(front);
    free(ref_tri);
    free(ref_depth);
    free(ref_b1);
    free(ref_b2);
    lt_pool_destroy(pool);
    for (int i = 0; i < 3; i++) lt_raster_destroy(rs[i]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exactly_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
