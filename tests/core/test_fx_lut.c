/* fixedpoint/lut: the integer multilinear unorm16 fetch against a double multilinear reference
 * of the same codes (1D..4D, random sizes, clamping, extreme data), exact grid points, the
 * tables' float sampler (lt_tab_sample) parameterisation, and SIMD = scalar on every backend. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixedpoint/fx_simd.h"
#include "fixedpoint/lut.h"
#include "platform/simd_backend.h"
#include "tables/lut.h"

static uint32_t rng_state = 777u;
static uint32_t rnd(void)
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return rng_state = x;
}

/* double multilinear of the codes at texel coordinates c (clamped), in Q16w units */
static double ref_fetch(const lt_fx_lut *t, const int32_t *c)
{
    int nd = t->ndims;
    int i0[4];
    double f[4];
    for (int d = 0; d < nd; d++) {
        double x = c[d] / 65536.0, hi = t->res[d] - 1;
        if (x < 0) x = 0;
        if (x > hi) x = hi;
        int i = (int)floor(x);
        if (i > t->res[d] - 2) i = t->res[d] - 2;
        i0[d] = i;
        f[d] = x - i;
    }
    double s = 0;
    for (int k = 0; k < (1 << nd); k++) {
        double w = 1;
        int off = 0;
        for (int d = 0; d < nd; d++) {
            int h = (k >> d) & 1;
            w *= h ? f[d] : 1 - f[d];
            off += (i0[d] + h) * t->stride[d];
        }
        s += w * t->data[off];
    }
    return s * 65536.0 / 65535.0;
}

typedef struct {
    lt_fx_lut t;
    uint16_t *buf;
} table;

static void make_table(table *tb, int nd, int kind)
{
    memset(tb, 0, sizeof *tb);
    int count = 1;
    int32_t res[4];
    for (int d = 0; d < nd; d++) {
        res[d] = 2 + (int32_t)(rnd() % (nd >= 3 ? 6u : 30u));
        count *= res[d];
    }
    /* exactly count elements, so ASan sees any read past the end */
    tb->buf = malloc(sizeof(uint16_t) * (size_t)count);
    assert_non_null(tb->buf);
    for (int i = 0; i < count; i++) {
        uint32_t r = rnd();
        tb->buf[i] = kind == 0 ? (uint16_t)r : kind == 1 ? (uint16_t)((r & 1) ? 65535 : 0) : (uint16_t)(65535 - (r & 3));
    }
    assert_int_equal(lt_fx_lut_init(&tb->t, tb->buf, nd, res, NULL), 0);
    assert_int_equal(tb->t.count, count);
}

static int32_t rnd_coord(int32_t res)
{
    uint32_t r = rnd();
    switch (r % 8u) {
    case 0: return (int32_t)(rnd() % (uint32_t)res) << 16;                        /* node */
    case 1: return -(int32_t)(rnd() % 100000u);                                   /* below */
    case 2: return ((res - 1) << 16) + (int32_t)(rnd() % 100000u);                /* above */
    case 3: return ((int32_t)(rnd() % (uint32_t)res) << 16) + 65535;             /* near next node */
    default: return (int32_t)(rnd() % ((uint32_t)(res - 1) << 16 | 1u));
    }
}

static void test_fetch_vs_double(void **state)
{
    (void)state;
    for (int nd = 1; nd <= 4; nd++) {
        double emax = 0;
        for (int rep = 0; rep < 12; rep++) {
            table tb;
            make_table(&tb, nd, rep % 3);
            for (int n = 0; n < 10000; n++) {
                int32_t c[4];
                for (int d = 0; d < nd; d++) c[d] = rnd_coord(tb.t.res[d]);
                int32_t r = lt_fx_lut_fetch(&tb.t, c);
                double e = fabs(r - ref_fetch(&tb.t, c));
                if (e > emax) emax = e;
                assert_true(r >= 0 && r <= 65536);
            }
            free(tb.buf);
        }
        printf("lut %dD: max |fetch - double multilinear| = %.6f Q16 LSB (bound %.6f)\n", nd, emax, 0.5 + (nd + 2) / 32768.0);
        assert_true(emax <= 0.5 + (nd + 2) / 32768.0);
    }
}

static void test_grid_points_exact(void **state)
{
    (void)state;
    for (int nd = 1; nd <= 4; nd++) {
        table tb;
        make_table(&tb, nd, 0);
        int count = 1;
        for (int d = 0; d < nd; d++) count *= tb.t.res[d];
        for (int e = 0; e < count; e++) {
            int32_t c[4];
            int rem = e;
            for (int d = 0; d < nd; d++) {
                c[d] = (rem % tb.t.res[d]) << 16;
                rem /= tb.t.res[d];
            }
            assert_int_equal(lt_fx_lut_fetch(&tb.t, c), lt_fx_unorm16_to_q16(tb.buf[e]));
        }
        free(tb.buf);
    }
    /* constant tables stay constant, 0 and 1 exactly */
    uint16_t ones[16], zeros[16];
    for (int i = 0; i < 16; i++) ones[i] = 65535, zeros[i] = 0;
    const int32_t r2[4] = {2, 2, 2, 2};
    lt_fx_lut t1, t0;
    assert_int_equal(lt_fx_lut_init(&t1, ones, 4, r2, NULL), 0);
    assert_int_equal(lt_fx_lut_init(&t0, zeros, 4, r2, NULL), 0);
    for (int n = 0; n < 1000; n++) {
        int32_t c[4] = {(int32_t)rnd(), (int32_t)rnd(), (int32_t)(rnd() % 65537u), (int32_t)(rnd() % 65537u)};
        assert_int_equal(lt_fx_lut_fetch(&t1, c), 65536);
        assert_int_equal(lt_fx_lut_fetch(&t0, c), 0);
    }
}

/* The tables' own float sampler over an LT_MAP_LINEAR [0, 1] axis at x = X / 65536 agrees with
 * lt_fx_lut_fetch at lt_fx_coord_nodes(X, res): the same parameterisation. */
static void test_matches_tables_sampler(void **state)
{
    (void)state;
    lt_tab_axis ax[2] = {{LT_P_MU, LT_MAP_LINEAR, 17, 0.0f, 1.0f}, {LT_P_S, LT_MAP_LINEAR, 9, 0.0f, 1.0f}};
    lt_tab tab;
    assert_int_equal(lt_tab_alloc(&tab, LT_TQ_E, LT_TAB_U16, 2, ax), 0);
    double *vals = malloc(sizeof(double) * tab.count);
    assert_non_null(vals);
    for (size_t i = 0; i < tab.count; i++) vals[i] = (rnd() % 65536u) / 65535.0;
    lt_tab_store(&tab, vals, 0);
    const int32_t rs[2] = {17, 9}, st[2] = {(int32_t)tab.stride[0], (int32_t)tab.stride[1]};
    lt_fx_lut t;
    assert_int_equal(lt_fx_lut_init(&t, (const uint16_t *)tab.data, 2, rs, st), 0);
    double emax = 0;
    for (int n = 0; n < 20000; n++) {
        int32_t X[2] = {(int32_t)(rnd() % 65537u), (int32_t)(rnd() % 65537u)};
        float x[2] = {(float)X[0] / 65536.0f, (float)X[1] / 65536.0f};
        int32_t c[2] = {lt_fx_coord_nodes(X[0], 17), lt_fx_coord_nodes(X[1], 9)};
        double e = fabs(lt_fx_lut_fetch(&t, c) / 65536.0 - (double)lt_tab_sample(&tab, x, LT_TAB_LINEAR));
        if (e > emax) emax = e;
    }
    printf("lut vs lt_tab_sample (float): max %.3g\n", emax);
    assert_true(emax < 0.5 / 65536.0 + 1e-6); /* the fetch rounds to Q16 (half an LSB) + float rounding */
    free(vals);
    lt_tab_free(&tab);
    /* coordinate helpers */
    assert_int_equal(lt_fx_coord_nodes(65536, 32), 31 << 16);
    assert_int_equal(lt_fx_coord_nodes(-1, 32), 0);
    assert_int_equal(lt_fx_coord_centre(0, 8), -32768);
    assert_int_equal(lt_fx_coord_centre(65536, 8), 8 * 65536 - 32768);
}

static void test_simd_identity(void **state)
{
    (void)state;
    enum { N = 1031 };
    static int32_t cc[4][N], ref[N], got[N];
    const int32_t *cp[4] = {cc[0], cc[1], cc[2], cc[3]};
    int tested = 0;
    for (int nd = 1; nd <= 4; nd++)
        for (int rep = 0; rep < 6; rep++) {
            table tb;
            make_table(&tb, nd, rep % 3);
            for (int i = 0; i < N; i++) {
                int32_t c[4];
                for (int d = 0; d < nd; d++) cc[d][i] = c[d] = rnd_coord(tb.t.res[d]);
                ref[i] = lt_fx_lut_fetch(&tb.t, c);
            }
            for (int b = 0; b < LT_SIMD_COUNT; b++) {
                if (!lt_simd_available((lt_simd_backend)b)) continue;
                for (int n = N - 3; n <= N; n++) { /* partial vectors */
                    memset(got, 0x55, sizeof got);
                    lt_fx_lut_fetch_n_b((lt_simd_backend)b, &tb.t, n, cp, got);
                    for (int i = 0; i < n; i++) assert_int_equal(got[i], ref[i]);
                    if (n < N) assert_int_equal(got[n], 0x55555555);
                }
                tested++;
            }
            free(tb.buf);
        }
    /* the active-backend form */
    static const uint16_t ramp[2] = {0, 65535};
    const int32_t r1[1] = {2};
    lt_fx_lut t;
    assert_int_equal(lt_fx_lut_init(&t, ramp, 1, r1, NULL), 0);
    const int32_t bad[1] = {1}, big[4] = {32767, 32767, 32767, 2};
    assert_int_equal(lt_fx_lut_init(&t, ramp, 0, r1, NULL), -1);
    assert_int_equal(lt_fx_lut_init(&t, ramp, 1, bad, NULL), -1);
    lt_fx_lut tbig;
    assert_int_equal(lt_fx_lut_init(&tbig, ramp, 4, big, NULL), -1);
    int32_t x[5] = {0, 16384, 32768, 65536, 70000}, *xp[1] = {x}, o[5];
    lt_fx_lut_fetch_n(&t, 5, (const int32_t *const *)xp, o);
    assert_true(o[0] == 0 && o[1] == 16384 && o[2] == 32768 && o[3] == 65536 && o[4] == 65536);
    printf("lut SIMD = scalar on %d backend runs\n", tested);
    assert_true(tested >= 24);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fetch_vs_double),
        cmocka_unit_test(test_grid_points_exact),
        cmocka_unit_test(test_matches_tables_sampler),
        cmocka_unit_test(test_simd_identity),
    };
    return cmocka_run_group_tests_name("fx_lut", tests, NULL, NULL);
}
