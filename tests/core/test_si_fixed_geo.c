/* si-fixed geometry (render/si_fixed_geo.h): the int32 lanes of every available backend give the
 * scalar kernel's bits (lt_sifx_geo_px, si_fixed_px.nofp.c) on random and edge inputs: zero
 * positions and normals, axis-aligned vectors (the reflection straight down the fold axis), the
 * negative-y fold, the largest (2^29 - 1) and smallest (+-1) components, barycentrics at 0, 1 and
 * both 1, and partial last vectors. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdint.h>
#include <string.h>

#include "render/si_fixed_geo.h"

#define NV 512
#define NPX LT_SIFX_CHUNK
#define BIG ((1 << 29) - 1)

static uint64_t rng = 0x5369666978656432ull;
static uint32_t rnd(void)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)(rng >> 32);
}
/* a component of any magnitude below 2^29, or an edge value */
static int32_t comp(void)
{
    static const int32_t e[] = {0, 0, 1, -1, BIG, -BIG, 2, -2, 1 << 28, -(1 << 28)};
    uint32_t k = rnd() % 8;
    if (k == 0) return e[rnd() % 10];
    int32_t x = (int32_t)(rnd() >> (3 + rnd() % 29)); /* 0 .. 2^29 - 1 (shifts 3..31: no UB) */
    return (rnd() & 1) ? -x : x;
}

static void make_vertices(int32_t *vert)
{
    for (int i = 0; i < NV; i++)
        for (int q = 0; q < 6; q++) vert[6 * i + q] = comp();
    /* axis-aligned: position and normal along one axis, R = the axis (y < 0: the fold corner) */
    for (int ax = 0; ax < 3; ax++)
        for (int sg = 0; sg < 2; sg++) {
            int32_t *v = vert + 6 * (2 * ax + sg);
            memset(v, 0, 6 * sizeof(int32_t));
            v[ax] = sg ? BIG : -BIG;
            v[3 + ax] = sg ? -1 : 1;
        }
    memset(vert + 6 * 6, 0, 6 * sizeof(int32_t));                   /* zero position and normal */
    int32_t grazing[6] = {BIG, 1, 0, 0, 0, BIG};                    /* n . v = 0 */
    memcpy(vert + 6 * 7, grazing, sizeof grazing);
}

static void make_pixels(int32_t *tri, int32_t *b, int case_)
{
    for (int i = 0; i < NPX; i++) {
        for (int j = 0; j < 3; j++) tri[3 * i + j] = case_ == 0 && i < 16 ? i % 8 : (int32_t)(rnd() % NV);
        uint32_t k = rnd() % 8;
        int32_t b1 = (int32_t)(rnd() >> 2), b2 = (int32_t)(rnd() >> 2);
        if (b1 + (int64_t)b2 > (1 << 30)) b2 = (1 << 30) - b1;
        if (k == 0) b1 = b2 = 0;
        else if (k == 1) b1 = 1 << 30, b2 = 0;
        else if (k == 2) b1 = 0, b2 = 1 << 30;
        else if (k == 3) b1 = b2 = 1 << 30; /* both clamped to 1 */
        b[2 * i] = b1;
        b[2 * i + 1] = b2;
    }
}

static void make_tables(lt_sifx_tables *t, lt_sifx_mat *mm)
{
    memset(t, 0, sizeof *t);
    memset(mm, 0, sizeof *mm);
    t->nmat = 1;
    t->mat = mm;
    t->mu_res = 32;
    t->lvl_n[0] = 256;
    t->lvl_n[1] = 64;
    mm->lvl[0] = 0;
    mm->lvl[1] = 1;
    mm->lobes = LT_SI_LOBE_SS | LT_SI_LOBE_MS | LT_SI_LOBE_D;
    /* L_ms / L_d: the small maps (n's texel coordinates) or SH9 (the sums) */
    t->diffuse = rnd() % 2 ? LT_SI_DIFFUSE_SH9 : LT_SI_DIFFUSE_MAP;
    t->dmap_n = 32;
    /* the direction weight: the centroid table (random, non-decreasing is not needed) or dom30 */
    mm->cen = rnd() % 2;
    for (int i = 0; i < LT_SI_CEN_N; i++) mm->cenw30[i] = (int32_t)(rnd() % ((1u << 30) + 1));
    /* the dominant-direction weight s^2: 0 (mirror), 1 (the normal itself), or random */
    uint32_t wsel = rnd() % 4;
    mm->dom30 = wsel == 0 ? 0 : wsel == 1 ? (1 << 30) : (int32_t)(rnd() % ((1u << 30) + 1));
    for (int l = 0; l < 2; l++)
        for (int c = 0; c < 3; c++)
            for (int q = 0; q < 9; q++) {
                int32_t x = (int32_t)(rnd() >> (5 + rnd() % 27)); /* |co| < 2^27 (the build's clamp) */
                mm->sh[l][c][q] = q == 0 && c == 0 ? (1 << 27) : (rnd() & 1) ? -x : x;
            }
}

static int compare(const lt_sifx_tables *t, const lt_sifx_geo *want, const lt_sifx_geo *got, int k, const char *name)
{
    const int32_t *arr_w[] = {want->cmu, want->x0, want->y0, want->x1, want->y1, want->xn, want->yn};
    const int32_t *arr_g[] = {got->cmu, got->x0, got->y0, got->x1, got->y1, got->xn, got->yn};
    static const char *const names[] = {"cmu", "x0", "y0", "x1", "y1", "xn", "yn"};
    const int maps = t->diffuse == LT_SI_DIFFUSE_MAP;
    int bad = 0;
    for (int a = 0; a < (maps ? 7 : 5); a++)
        for (int j = 0; j < k; j++)
            if (arr_w[a][j] != arr_g[a][j] && bad++ < 8)
                print_message("%s: %s[%d] = %d, scalar %d\n", name, names[a], j, arr_g[a][j], arr_w[a][j]);
    for (int l = 0; l < (maps ? 0 : 2); l++)
        for (int c = 0; c < 3; c++)
            for (int j = 0; j < k; j++)
                if (want->e[l][c][j] != got->e[l][c][j] && bad++ < 8)
                    print_message("%s: e[%d][%d][%d] = %d, scalar %d\n", name, l, c, j, got->e[l][c][j],
                                  want->e[l][c][j]);
    return bad;
}

/* one set of inputs: vertices, pixels (case 0 puts the edge vertices in the first pixels), tables */
typedef struct geo_case {
    int32_t vert[6 * NV], tri[3 * NPX], b[2 * NPX];
    lt_sifx_tables t;
    lt_sifx_mat mm;
} geo_case;

static void make_case(geo_case *c, int case_)
{
    make_vertices(c->vert);
    make_tables(&c->t, &c->mm);
    make_pixels(c->tri, c->b, case_);
}

static void test_lanes_equal_scalar(void **state)
{
    (void)state;
    static geo_case c;
    static const int ks[] = {NPX, 1, 7, NPX - 3, 13};
    int bad = 0, checked = 0, backends = 0;
    for (int round = 0; round < 400; round++) {
        make_case(&c, round % 4);
        int k = ks[round % 5];
        lt_sifx_geo want, got;
        lt_sifx_geo_px(&c.t, 0, k, c.vert, c.tri, c.b, &want);
        backends = 0;
        for (int be = 0; be < LT_SIMD_COUNT; be++) {
            if (!lt_simd_available((lt_simd_backend)be)) continue;
            memset(&got, 0x5a, sizeof got);
            lt_sifx_geo_lanes((lt_simd_backend)be, &c.t, 0, k, c.vert, c.tri, c.b, &got);
            bad += compare(&c.t, &want, &got, k, lt_simd_name((lt_simd_backend)be));
            checked += k;
            backends++;
        }
    }
    print_message("si-fixed geometry: %d pixels on %d backends, %d differ\n", checked, backends, bad);
    assert_true(backends >= 1);
    assert_int_equal(bad, 0);
}

/* the edge pixels give the expected directions: straight down -y (the fold corner) maps to
 * a = b = +1, i.e. texel N + 1/2 on both axes; a zero normal takes v (mu = 1) */
static void test_edges(void **state)
{
    (void)state;
    static geo_case c;
    make_case(&c, 0);
    for (int j = 0; j < 3; j++) c.tri[j] = 3, c.tri[3 + j] = 6; /* pixel 0: the +y vertex, pixel 1: all zero */
    c.t.diffuse = LT_SI_DIFFUSE_MAP; /* n's texel in the 32^2 L_ms / L_d maps too */
    lt_sifx_geo g;
    lt_sifx_geo_px(&c.t, 0, 2, c.vert, c.tri, c.b, &g);
    /* vertex 3: position (0, 2^29 - 1, 0), normal (0, -1, 0): v = n = -y, R = -y */
    assert_int_equal(g.x0[0], 256 * 65536 + 32768);
    assert_int_equal(g.y0[0], 256 * 65536 + 32768);
    assert_int_equal(g.cmu[0], 31 * 65536);
    /* vertex 6: zero position (v = +z) and zero normal (n = v): R = +z, a = 0, b = 1 */
    assert_int_equal(g.cmu[1], 31 * 65536);
    assert_int_equal(g.x0[1], 128 * 65536 + 32768);
    assert_int_equal(g.y0[1], 256 * 65536 + 32768);
    assert_int_equal(g.xn[0], 32 * 65536 + 32768); /* n = -y */
    assert_int_equal(g.yn[0], 32 * 65536 + 32768);
    assert_int_equal(g.xn[1], 16 * 65536 + 32768); /* n = v = +z */
    assert_int_equal(g.yn[1], 32 * 65536 + 32768);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lanes_equal_scalar),
        cmocka_unit_test(test_edges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
