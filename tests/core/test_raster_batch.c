/* The batched triangle setup (raster/setup.simd.c) on every backend this machine runs, lane by
 * lane against an independent int64 reference of what setup_tri computes: pixel box, small flag,
 * canonical order (an insertion sort here, ranks there), doubled area and the three edge
 * functions with the fill rule's bias. The random triangles cover tiny, small and near-limit
 * boxes (2^14 subpixels a side is where int32 stops being exact and a lane must say narrow = 0),
 * ties in Y and in X, negative coordinates, boxes off the viewport and both orientations. The
 * golden visibility-buffer hash (test_raster_clip.c) checks the whole path; this pins down the
 * lanes themselves, padding lanes included. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "platform/simd_backend.h"
#include "raster/raster_internal.h"

static uint64_t rng_state = 0x0ddba11cafef00dull;
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
static int32_t rndi(int32_t lo, int32_t hi) { return lo + (int32_t)(rnd() % (uint64_t)((int64_t)hi - lo + 1)); }

static int64_t floordiv(int64_t a, int64_t b) { return a / b - (a % b != 0 && (a < 0) != (b < 0)); }

typedef struct ref {
    int live, narrow, small;
    int32_t minx, miny, maxx, maxy;
    int s[3], pos[3];
    int64_t a2, c[3], dx[3], dy[3], e[3];
} ref;

static void reference(const int32_t X[3], const int32_t Y[3], int W, int H, int sh, ref *o)
{
    int64_t xmin = X[0], xmax = X[0], ymin = Y[0], ymax = Y[0];
    for (int k = 1; k < 3; k++) {
        if (X[k] < xmin) xmin = X[k];
        if (X[k] > xmax) xmax = X[k];
        if (Y[k] < ymin) ymin = Y[k];
        if (Y[k] > ymax) ymax = Y[k];
    }
    /* pixel p's centre is 16 p + 8: the pixels with min <= 16 p + 8 <= max */
    int64_t uminx = -floordiv(-(xmin - 8), 16), umaxx = floordiv(xmax - 8, 16);
    int64_t uminy = -floordiv(-(ymin - 8), 16), umaxy = floordiv(ymax - 8, 16);
    int64_t minx = uminx < 0 ? 0 : uminx, miny = uminy < 0 ? 0 : uminy;
    int64_t maxx = umaxx > W - 1 ? W - 1 : umaxx, maxy = umaxy > H - 1 ? H - 1 : umaxy;
    o->live = minx <= maxx && miny <= maxy;
    o->narrow = xmax - xmin < 16384 && ymax - ymin < 16384;
    o->small = umaxx - uminx < 16 && umaxy - uminy < 16 && floordiv(uminx, (int64_t)1 << sh) == floordiv(umaxx, (int64_t)1 << sh) &&
               floordiv(uminy, (int64_t)1 << sh) == floordiv(umaxy, (int64_t)1 << sh);
    o->minx = (int32_t)minx, o->miny = (int32_t)miny, o->maxx = (int32_t)maxx, o->maxy = (int32_t)maxy;
    int s[3] = {0, 1, 2};
    for (int i = 1; i < 3; i++)
        for (int j = i; j > 0 && (Y[s[j]] < Y[s[j - 1]] || (Y[s[j]] == Y[s[j - 1]] && X[s[j]] < X[s[j - 1]])); j--) {
            int t = s[j];
            s[j] = s[j - 1];
            s[j - 1] = t;
        }
    int64_t a2 = ((int64_t)X[s[1]] - X[s[0]]) * ((int64_t)Y[s[2]] - Y[s[0]]) -
                 ((int64_t)Y[s[1]] - Y[s[0]]) * ((int64_t)X[s[2]] - X[s[0]]);
    if (a2 < 0) {
        int t = s[1];
        s[1] = s[2];
        s[2] = t;
        a2 = -a2;
    }
    o->a2 = a2;
    for (int j = 0; j < 3; j++) {
        o->s[j] = s[j];
        o->pos[s[j]] = j;
    }
    const int64_t cx = 16 * minx + 8, cy = 16 * miny + 8;
    for (int k = 0; k < 3; k++) {
        const int a = s[(k + 1) % 3], b = s[(k + 2) % 3];
        const int64_t dx = (int64_t)X[b] - X[a], dy = (int64_t)Y[b] - Y[a];
        const int64_t e = dx * (cy - Y[a]) - dy * (cx - X[a]);
        const int topleft = dy < 0 || (dy == 0 && dx > 0);
        o->dx[k] = dx;
        o->dy[k] = dy;
        o->e[k] = e;
        o->c[k] = floordiv(e - (topleft ? 0 : 1), 16);
    }
}

/* A random triangle of non-zero area in one of several regimes. */
static void random_tri(int32_t X[3], int32_t Y[3], int W, int H)
{
    for (;;) {
        const int regime = (int)(rnd() % 6);
        const int32_t cx = rndi(-600, 16 * W), cy = rndi(-600, 16 * H);
        int32_t span = regime == 0 ? 40 : regime == 1 ? 300 : regime == 2 ? 3000 : 16384;
        for (int k = 0; k < 3; k++) {
            X[k] = cx + rndi(0, span);
            Y[k] = cy + rndi(0, span);
        }
        if (regime == 3) { /* a box of exactly 16383 or 16384 subpixels a side: the int32 limit */
            X[1] = X[0] + 16383 + (int32_t)(rnd() % 2);
            Y[2] = Y[0] + 16383 + (int32_t)(rnd() % 2);
            Y[1] = Y[0] + rndi(0, 16383);
            X[2] = X[0] + rndi(0, 16383);
        }
        if (regime == 4) Y[1] = Y[0];                 /* a horizontal edge: ties in Y */
        if (regime == 5) X[2] = X[0], Y[1] = Y[2];    /* a vertical edge and a Y tie */
        if ((rnd() & 3) == 0) { /* far off: the wide path's business, but its lanes must say so */
            X[0] = rndi(-(1 << 29), 1 << 29);
        }
        const int64_t a = ((int64_t)X[1] - X[0]) * ((int64_t)Y[2] - Y[0]) - ((int64_t)Y[1] - Y[0]) * ((int64_t)X[2] - X[0]);
        if (a != 0) return;
    }
}

static void test_batch_lanes(void **state)
{
    (void)state;
    const int W = 640, H = 360;
    int nb = 0;
    for (int bi = 0; bi < LT_SIMD_COUNT; bi++) {
        const lt_simd_backend be = (lt_simd_backend)bi;
        if (!lt_simd_available(be)) continue;
        nb++;
        const lt_rs_setup_batch_fn fn = LT_SIMD_PICK(be, lt_rs_setup_batch);
        long narrow = 0, wide = 0, swapped = 0, small = 0, dead = 0, limit_in = 0, limit_out = 0, bad = 0;
        rng_state = 0x0ddba11cafef00dull; /* the same triangles on every backend */
        for (int round = 0; round < 20000; round++) {
            lt_rs_batch b;
            memset(&b, 0x5a, sizeof b); /* outputs must not depend on what was there */
            b.width = W;
            b.height = H;
            b.tshift = round % 2 ? 6 : 5;
            ref rf[LT_RS_BATCH];
            for (int i = 0; i < LT_RS_BATCH; i++) {
                int32_t X[3], Y[3];
                random_tri(X, Y, W, H);
                for (int k = 0; k < 3; k++) {
                    b.X[k][i] = X[k];
                    b.Y[k][i] = Y[k];
                }
                reference(X, Y, W, H, b.tshift, &rf[i]);
            }
            fn(&b);
            for (int i = 0; i < LT_RS_BATCH; i++) {
                const ref *o = &rf[i];
                int ok = (b.narrow[i] != 0) == o->narrow && (b.live[i] != 0) == o->live;
                if (o->narrow) {
                    narrow++;
                    const int32_t dX = b.X[0][i] > b.X[1][i] ? b.X[0][i] - b.X[1][i] : b.X[1][i] - b.X[0][i];
                    if (dX == 16383) limit_in++;
                    swapped += o->s[1] > o->s[2];
                    ok = ok && b.minx[i] == o->minx && b.miny[i] == o->miny && b.maxx[i] == o->maxx && b.maxy[i] == o->maxy &&
                         b.a2[i] == o->a2 && b.flags[i] == (o->small ? LT_RS_SMALL : 0);
                    small += o->small;
                    dead += !o->live;
                    for (int k = 0; k < 3; k++)
                        ok = ok && b.s[k][i] == o->s[k] && b.pos[k][i] == o->pos[k] && b.c[k][i] == o->c[k] &&
                             b.dx[k][i] == o->dx[k] && b.dy[k][i] == o->dy[k] && b.e[k][i] == o->e[k];
                } else {
                    wide++;
                    const int32_t dX = b.X[0][i] > b.X[1][i] ? b.X[0][i] - b.X[1][i] : b.X[1][i] - b.X[0][i];
                    if (dX == 16384) limit_out++;
                }
                if (!ok && bad++ < 5)
                    print_error("%s round %d lane %d: X %d %d %d Y %d %d %d\n", lt_simd_name(be), round, i, b.X[0][i], b.X[1][i],
                                b.X[2][i], b.Y[0][i], b.Y[1][i], b.Y[2][i]);
            }
        }
        printf("%s: %ld narrow (%ld oriented by a swap, %ld small, %ld with no pixel), %ld wide, %ld / %ld at the 2^14 limit\n",
               lt_simd_name(be), narrow, swapped, small, dead, wide, limit_in, limit_out);
        assert_int_equal(bad, 0);
        /* the regimes were all reached */
        assert_true(swapped > 10000 && narrow - swapped > 10000);
        assert_true(small > 10000 && narrow - small - dead > 10000);
        assert_true(dead > 1000 && wide > 10000 && limit_in > 100 && limit_out > 100);
    }
    assert_true(nb >= 1);
}

static double rndd(double lo, double hi) { return lo + (hi - lo) * (double)(rnd() >> 11) * (1.0 / 9007199254740992.0); }

/* The planes are plain C double arithmetic that the compiler may put in vector lanes (it does for
 * AVX2): every backend must give the scalar backend's bits, in every narrow live lane. */
static void test_batch_planes_backends(void **state)
{
    (void)state;
    const int W = 640, H = 360;
    rng_state = 0xfeedfacef00dull;
    long lanes = 0, bad = 0, others = 0;
    for (int round = 0; round < 20000; round++) {
        lt_rs_batch in;
        memset(&in, 0, sizeof in);
        in.width = W;
        in.height = H;
        in.tshift = 6;
        for (int i = 0; i < LT_RS_BATCH; i++) {
            int32_t X[3], Y[3];
            random_tri(X, Y, W, H);
            for (int k = 0; k < 3; k++) {
                in.X[k][i] = X[k];
                in.Y[k][i] = Y[k];
                /* depths anywhere in [0, 1], some equal; 1 / w over four decades */
                in.z[k][i] = (rnd() & 7) == 0 ? 0.5 : rndd(0.0, 1.0);
                in.iw[k][i] = rndd(0.01, 100.0);
            }
        }
        lt_rs_batch want = in;
        lt_rs_setup_batch_scalar(&want);
        for (int bi = 1; bi < LT_SIMD_COUNT; bi++) {
            const lt_simd_backend be = (lt_simd_backend)bi;
            if (!lt_simd_available(be)) continue;
            lt_rs_batch b = in;
            LT_SIMD_PICK(be, lt_rs_setup_batch)(&b);
            others++;
            for (int i = 0; i < LT_RS_BATCH; i++) {
                if (!want.narrow[i] || !want.live[i]) continue;
                lanes++;
                int ok = b.za[i] == want.za[i] && b.zx[i] == want.zx[i] && b.zy[i] == want.zy[i];
                for (int k = 0; k < 3; k++)
                    ok = ok && memcmp(&b.n1[k][i], &want.n1[k][i], sizeof(float)) == 0 &&
                         memcmp(&b.n2[k][i], &want.n2[k][i], sizeof(float)) == 0 &&
                         memcmp(&b.nw[k][i], &want.nw[k][i], sizeof(float)) == 0;
                if (!ok && bad++ < 5) print_error("%s round %d lane %d: planes differ from scalar\n", lt_simd_name(be), round, i);
            }
        }
    }
    printf("%ld narrow live lanes compared with the scalar backend's planes\n", lanes);
    assert_int_equal(bad, 0);
    if (others > 0) assert_true(lanes > 10000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_batch_lanes),
        cmocka_unit_test(test_batch_planes_backends),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
