/* The raster's integer mode (raster/fixed.h) against independent evaluations:
 *  - lt_rfx_round24 against the C conversion int -> float (round to nearest even);
 *  - lt_rfx_bary and the depth of lt_rfx_draw against the closed forms in double
 *    (b_k = e_k iw_k / sum e_j iw_j, z = sum e_k z_k / A) on random triangles, and its coverage
 *    against a brute-force edge test with the top-left rule;
 *  - the whole mode against the float raster on the chart: the same pixels covered by the same
 *    triangles (both snap the same vertices and use the same fill rule), barycentrics within the
 *    bound docs/firmware.md states, depth within a few 2^-30 units. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "raster/fixed.h"
#include "raster/raster.h"
#include "render/chart_scene.h"

static uint64_t rng_state = 0x2545f4914f6cdd1dull;
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
static int64_t rr(int64_t lo, int64_t hi) { return lo + (int64_t)(rnd() % (uint64_t)(hi - lo + 1)); }

static void test_round24(void **st)
{
    (void)st;
    for (int i = 0; i < 200000; i++) {
        int32_t q = (int32_t)rr(0, 1 << 30);
        if (i < 4096) q = (1 << 30) - i; /* the top, where the carry reaches 2^30 */
        assert_int_equal(lt_rfx_round24(q), (int32_t)(float)q);
    }
}

/* doubled area of (a, b, p) */
static double ed(const lt_rfx_vert *a, const lt_rfx_vert *b, double px, double py)
{
    return ((double)b->x - a->x) * (py - a->y) - ((double)b->y - a->y) * (px - a->x);
}

static int tl(double dx, double dy) { return dy < 0 || (dy == 0 && dx > 0); }

static void test_bary_depth_coverage(void **st)
{
    (void)st;
    enum { W = 48, H = 40 };
    static uint32_t depth[W * H], dr[W * H], tr[W * H];
    double worst_b = 0, worst_z = 0;
    long covered = 0;
    for (int it = 0; it < 300; it++) {
        lt_rfx_vert v[3];
        for (int k = 0; k < 3; k++) {
            v[k].x = (int32_t)rr(-200, 16 * W + 200);
            v[k].y = (int32_t)rr(-200, 16 * H + 200);
            v[k].z = (int32_t)rr(0, 1 << 30);
            v[k].iw = (int32_t)rr(1 << 10, 1 << 30);
        }
        for (int i = 0; i < W * H; i++) depth[i] = LT_RASTER_DEPTH_CLEAR, dr[i] = tr[i] = LT_RASTER_NONE;
        const uint32_t idx[3] = {0, 1, 2};
        lt_rfx_draw(v, 3, idx, 1, 0, 7, 0, 0, W, H, W, depth, dr, tr, NULL);
        double A = ed(&v[0], &v[1], v[2].x, v[2].y), s = A > 0 ? 1 : -1;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                const double px = 16.0 * x + 8, py = 16.0 * y + 8;
                double e[3];
                int in = A != 0;
                for (int k = 0; k < 3; k++) {
                    const lt_rfx_vert *f = &v[(k + 1) % 3], *t = &v[(k + 2) % 3];
                    e[k] = s * ed(f, t, px, py);
                    double dx = s * ((double)t->x - f->x), dy = s * ((double)t->y - f->y);
                    if (e[k] < 0 || (e[k] == 0 && !tl(dx, dy))) in = 0;
                }
                const int o = y * W + x;
                assert_int_equal(dr[o] == 7, in);
                int32_t b[2];
                lt_rfx_bary(&v[0], &v[1], &v[2], x, y, b);
                if (!in) {
                    assert_true(b[0] == 0 && b[1] == 0);
                    continue;
                }
                covered++;
                double D = e[0] * v[0].iw + e[1] * v[1].iw + e[2] * v[2].iw;
                for (int k = 0; k < 2; k++) {
                    double ref = e[k + 1] * v[k + 1].iw / D * 1073741824.0;
                    double err = fabs(b[k] - ref) / (1.0 + ref * 0x1p-23);
                    if (err > worst_b) worst_b = err;
                }
                double zr = (e[0] * v[0].z + e[1] * v[1].z + e[2] * v[2].z) / (s * A);
                if (fabs(depth[o] - zr) > worst_z) worst_z = fabs(depth[o] - zr);
            }
    }
    printf("# %ld covered pixels: barycentric error %.3f (units of 1 Q0.30 LSB + 2^-23 relative), depth %.3f LSB\n",
           covered, worst_b, worst_z);
    assert_true(covered > 10000);
    assert_true(worst_b <= 2.0); /* the Q0.30 rounding, the shifted division, then 24 significant bits */
    assert_true(worst_z <= 0.5 + 1e-6);
}

/* the chart through both modes of lt_raster, whole-frame visibility */
static void render_chart(int fixed, lt_raster_vis *out, uint32_t **bufs, float **fb)
{
    enum { W = 160, H = 120 };
    lt_chart_scene ch;
    assert_int_equal(lt_chart_scene_make(&ch, 8, W, H), 0);
    lt_raster_draw d[49];
    for (int i = 0; i < 49; i++) d[i] = ch.draws[i].raster;
    lt_raster_config c = {W, H, 32, 1, 0, 0, fixed};
    char err[200];
    lt_raster *r = lt_raster_create(&c, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(lt_raster_setup(r, &ch.scene.camera.raster, d, 49, NULL), 0);
    lt_raster_run(r, NULL);
    const lt_raster_vis *v = lt_raster_vis_get(r);
    *out = *v;
    for (int k = 0; k < 3; k++) bufs[k] = malloc(W * H * 4);
    for (int k = 0; k < 2; k++) fb[k] = malloc(W * H * 4);
    memcpy(bufs[0], v->draw, W * H * 4);
    memcpy(bufs[1], v->tri, W * H * 4);
    memcpy(bufs[2], v->depth, W * H * 4);
    memcpy(fb[0], v->b1, W * H * 4);
    memcpy(fb[1], v->b2, W * H * 4);
    lt_raster_stats s = lt_raster_stats_get(r);
    printf("# %s: %llu triangles in, %llu clipped, %llu fragments\n", fixed ? "fixed" : "float",
           (unsigned long long)s.tris_in, (unsigned long long)s.clipped, (unsigned long long)s.fragments);
    if (fixed) assert_int_equal(s.clipped, 0);
    lt_raster_destroy(r);
    lt_chart_scene_free(&ch);
}

static void test_chart_vs_float(void **st)
{
    (void)st;
    lt_raster_vis a, b;
    uint32_t *ia[3], *ib[3];
    float *fa[2], *fb[2];
    render_chart(0, &a, ia, fa);
    render_chart(1, &b, ib, fb);
    int n = 0, cov = 0;
    double worst = 0, wz = 0;
    for (int i = 0; i < a.width * a.height; i++) {
        if (ia[0][i] != ib[0][i] || ia[1][i] != ib[1][i]) n++;
        if (ia[0][i] == LT_RASTER_NONE) continue;
        cov++;
        for (int k = 0; k < 2; k++)
            if (fabs((double)fa[k][i] - fb[k][i]) > worst) worst = fabs((double)fa[k][i] - fb[k][i]);
        if (fabs((double)ia[2][i] - ib[2][i]) > wz) wz = fabs((double)ia[2][i] - ib[2][i]);
    }
    printf("# chart 160x120: %d covered pixels, %d differ in draw/triangle; barycentrics within %.3g, depth within %.0f x 2^-30\n",
           cov, n, worst, wz);
    assert_true(cov > 3000);
    assert_int_equal(n, 0);
    assert_true(worst < 1e-5); /* measured 3.5e-6: the float raster's own planes are float */
    assert_true(wz <= 64);
    for (int k = 0; k < 3; k++) free(ia[k]), free(ib[k]);
    for (int k = 0; k < 2; k++) free(fa[k]), free(fb[k]);
}

static void test_config(void **st)
{
    (void)st;
    char err[200];
    lt_raster_config big = {LT_RFX_MAX_SIZE + 1, 10, 32, 1, 0, 0, 1};
    assert_null(lt_raster_create(&big, err, sizeof err));
    assert_non_null(strstr(err, "fixed mode"));
    lt_raster_config od = {64, 64, 32, 1, 1, 0, 1};
    assert_null(lt_raster_create(&od, err, sizeof err));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round24),
        cmocka_unit_test(test_bary_depth_coverage),
        cmocka_unit_test(test_chart_vs_float),
        cmocka_unit_test(test_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
