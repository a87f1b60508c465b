/* si-fixed background (render/si_fixed.h): the int32 lanes of every available backend
 * (lt_sifx_background_lanes, lt_sifx_background_run) give the scalar kernel's bits
 * (lt_sifx_background_px) exactly, on random RGBM16 maps, for:
 *   - cameras built as path_si_fixed.c's begin_frame builds them (A, Bx, By at 2^40, random
 *     rotation and field of view, sizes 1x1 to 4096x2160): the four corner pixels, whole rows,
 *     tiles with covered pixels cut out (runs broken into pieces), scattered pixels;
 *   - constant directions along the axes (both signs), on the fold plane y = 0 and just off it
 *     (+-1), on the planes x = 0 and z = 0, the diagonals, the zero vector;
 *   - rows that cross y = 0 (the fold), x = 0, z = 0 and the zero vector inside one vector, and
 *     rows whose low 32-bit word carries or borrows between lanes;
 *   - L1 at each power-of-two boundary of the rounding shift s (2^30 - 1, 2^30, ..., 2^62) and
 *     exact half-way ties of both signs, up to components of 2^61 - 1 (s = 33);
 *   - components of 2^60 .. 2^61 - 1 (L1 >= 2^62: the largest shift, s = 33);
 *   - random A, Bx, By below 2^60 with |d| < 2^61 (log-uniform magnitudes, random pixels);
 * with partial last vectors, each on a plain map and on a fine one (make_tables). It also checks
 * that every shift s in 0..33 was exercised. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "render/si_fixed.h"

#define MAXPX 8192
#define MAPN 64 /* interior size of the plain map's level 0 */

static uint64_t rng = 0x5369666978626731ull;
static uint32_t rnd(void)
{
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)(rng >> 32);
}
static uint64_t rnd64(void) { return (uint64_t)rnd() << 32 | rnd(); }
static double rndu(void) { return (double)rnd() / 4294967296.0; }
/* a value of magnitude below 2^e (log-uniform below that), random sign; e in 1..62 */
static int64_t rnd_mag(int e)
{
    int b = 1 + (int)(rnd() % (unsigned)e);
    int64_t v = (int64_t)(rnd64() >> (64 - b));
    return (rnd() & 1) ? -v : v;
}

typedef struct bg_case {
    int64_t A[3], Bx[3], By[3];
    int n;
    int32_t xy[2 * MAXPX];
} bg_case;

#define FINEN 16384 /* interior size of the fine map, whose rows overlap (below) */

static union {
    uint32_t align;
    uint16_t t[4 * 2 * (FINEN + 2)];
} map_tex;

/* Two maps. The plain one: a 66 x 66 padded level of random RGBM16 texels, as the path reads.
 * The fine one: N = 16384 with a row stride of one texel, so the 2 (N + 2) texels of a small
 * buffer serve every (x, y) (both kernels read texel y stride + x alike): with a texel step of
 * 2 LSB of the Q1.30 octahedral coordinate and random texels, nearly every bit of the rounded
 * direction reaches the output, which the plain map's 512-LSB steps would hide. */
static void make_tables(lt_sifx_tables *t, int fine)
{
    memset(t, 0, sizeof *t);
    const int n = fine ? 2 * (FINEN + 2) : (MAPN + 2) * (MAPN + 2);
    for (int i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++) map_tex.t[4 * i + c] = (uint16_t)rnd();
        map_tex.t[4 * i + 3] = (uint16_t)(1u << (rnd() % 16));
    }
    t->levels = 1;
    t->lvl[0].texels = map_tex.t;
    t->lvl[0].w = t->lvl[0].h = (fine ? FINEN : MAPN) + 2;
    t->lvl[0].stride = fine ? 1 : MAPN + 2;
    t->lvl_n[0] = fine ? FINEN : MAPN;
}

/* the shift s of the kernel's dir31 (si_fixed_px.nofp.c) for pixel i, for the coverage check */
static int shift_of(const bg_case *c, int i)
{
    uint64_t L1 = 0;
    for (int k = 0; k < 3; k++) {
        int64_t d = c->A[k] + c->xy[2 * i] * c->Bx[k] + c->xy[2 * i + 1] * c->By[k];
        L1 += d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    }
    return L1 >> 30 ? 34 - __builtin_clzll(L1) : 0;
}

/* 1 when every pixel's A + x Bx + y By fits with |d_k| < 2^61 (the kernel's domain) */
static int in_domain(const bg_case *c)
{
    for (int i = 0; i < c->n; i++)
        for (int k = 0; k < 3; k++) {
            int64_t p, q, d;
            if (__builtin_mul_overflow((int64_t)c->xy[2 * i], c->Bx[k], &p) ||
                __builtin_mul_overflow((int64_t)c->xy[2 * i + 1], c->By[k], &q) ||
                __builtin_add_overflow(c->A[k], p, &d) || __builtin_add_overflow(d, q, &d))
                return 0;
            if (d >= ((int64_t)1 << 61) || d <= -((int64_t)1 << 61)) return 0;
        }
    return 1;
}

static void push(bg_case *c, int32_t x, int32_t y)
{
    if (c->n >= MAXPX) return;
    c->xy[2 * c->n] = x;
    c->xy[2 * c->n + 1] = y;
    c->n++;
}

/* begin_frame's camera (path_si_fixed.c) for a random rotation, field of view and size */
static void camera(bg_case *c, int W, int H)
{
    double a1 = rndu() * 6.283185307179586, a2 = (rndu() - 0.5) * 3.141592653589793, a3 = rndu() * 6.283185307179586;
    double c1 = cos(a1), s1 = sin(a1), c2 = cos(a2), s2 = sin(a2), c3 = cos(a3), s3 = sin(a3);
    double R[9] = {c1 * c3 - s1 * s2 * s3, -c2 * s3, s1 * c3 + c1 * s2 * s3, c1 * s3 + s1 * s2 * c3, c2 * c3,
                   s1 * s3 - c1 * s2 * c3, -s1 * c2, s2, c1 * c2};
    double fov = 10.0 + rndu() * 160.0, th = tan(fov * 3.141592653589793 / 360.0), asp = (double)W / (double)H;
    double sx = 2.0 * th * asp / W, sy = 2.0 * th / H, ox = th * asp;
    const double S = 1099511627776.0; /* 2^40 */
    for (int k = 0; k < 3; k++) {
        double a = R[3 * k] * (0.5 * sx - ox) + R[3 * k + 1] * (th - 0.5 * sy) - R[3 * k + 2];
        c->A[k] = (int64_t)floor(a * S + 0.5);
        c->Bx[k] = (int64_t)floor(R[3 * k] * sx * S + 0.5);
        c->By[k] = (int64_t)floor(-R[3 * k + 1] * sy * S + 0.5);
    }
}

static void camera_case(bg_case *c, int kind)
{
    static const int sizes[][2] = {{1280, 720}, {320, 180}, {1, 1}, {17, 5}, {4096, 2160}, {64, 64}, {3, 1000}};
    const int *sz = sizes[rnd() % 7];
    const int W = sz[0], H = sz[1];
    camera(c, W, H);
    c->n = 0;
    push(c, 0, 0), push(c, W - 1, 0), push(c, 0, H - 1), push(c, W - 1, H - 1), push(c, W / 2, H / 2);
    if (kind == 0) { /* whole rows: the first, the last, one at random */
        const int rows[3] = {0, H - 1, (int)(rnd() % (unsigned)H)};
        for (int r = 0; r < 3; r++)
            for (int x = 0; x < W && c->n < MAXPX; x++) push(c, x, rows[r]);
    } else if (kind == 1) { /* a tile's background, in the path's order, a disc covered */
        int tx = (int)(rnd() % (unsigned)W), ty = (int)(rnd() % (unsigned)H), cx = (int)(rnd() % 64),
            cy = (int)(rnd() % 64), r2 = (int)(rnd() % 900);
        for (int y = ty; y < ty + 64 && y < H; y++)
            for (int x = tx; x < tx + 64 && x < W; x++)
                if ((x - tx - cx) * (x - tx - cx) + (y - ty - cy) * (y - ty - cy) >= r2) push(c, x, y);
    } else { /* scattered */
        int m = 1 + (int)(rnd() % 300);
        for (int i = 0; i < m; i++) push(c, (int32_t)(rnd() % (unsigned)W), (int32_t)(rnd() % (unsigned)H));
    }
}

/* one constant direction d (Bx = By = 0) at a few pixels */
static void constant_case(bg_case *c, int64_t d0, int64_t d1, int64_t d2)
{
    c->A[0] = d0, c->A[1] = d1, c->A[2] = d2;
    memset(c->Bx, 0, sizeof c->Bx);
    memset(c->By, 0, sizeof c->By);
    c->n = 0;
    int m = 1 + (int)(rnd() % 20);
    for (int i = 0; i < m; i++) push(c, i, (int32_t)(rnd() % 100));
}

/* the axes, the fold plane and the seams, the diagonals, zero, at magnitudes 2^0 .. 2^60 */
static int edge_case(bg_case *c, int idx)
{
    const int e = idx % 61;
    const int64_t M = ((int64_t)1 << e) + (int64_t)((rnd64() >> (64 - (e ? e : 1))) & ((1ull << e) - 1)); /* [2^e, 2^(e+1)) */
    const int64_t r0 = rnd_mag(e + 1), r1 = rnd_mag(e + 1);
    switch (idx / 61) {
    case 0: { const int ax = (int)(rnd() % 3); int64_t v[3] = {0, 0, 0}; v[ax] = (rnd() & 1) ? -M : M;
        constant_case(c, v[0], v[1], v[2]); return 1; }
    case 1: constant_case(c, r0, 0, r1); return 1;                          /* y = 0: the |a| + |b| = 1 edge */
    case 2: constant_case(c, r0, (rnd() & 1) ? -1 : 1, r1); return 1;       /* just off it, both sides */
    case 3: constant_case(c, 0, r0, r1); return 1;                          /* x = 0 */
    case 4: constant_case(c, r0, r1, 0); return 1;                          /* z = 0 */
    case 5: constant_case(c, (rnd() & 1) ? -M : M, (rnd() & 1) ? -M : M, (rnd() & 1) ? -M : M); return 1;
    case 6: constant_case(c, r0, -M, r1); return 1;                         /* the folded hemisphere */
    case 7: constant_case(c, 0, 0, 0); return 1;
    default: return 0;
    }
}

/* rows crossing a plane or the zero vector, carries and borrows of the low word between lanes */
static void crossing_case(bg_case *c, int idx)
{
    const int e = (int)(rnd() % 48);
    const int64_t step = ((int64_t)1 << e) + (int64_t)(rnd() % 7);
    memset(c->By, 0, sizeof c->By);
    for (int k = 0; k < 3; k++) c->A[k] = rnd_mag(e + 14), c->Bx[k] = rnd_mag(e + 1);
    switch (idx % 4) {
    case 0: c->Bx[1] = step, c->A[1] = -(int64_t)(rnd() % 9) * step; break; /* d_y crosses 0 */
    case 1: c->Bx[0] = -step, c->A[0] = (int64_t)(rnd() % 9) * step; c->Bx[2] = step, c->A[2] = -(int64_t)(rnd() % 9) * step; break;
    case 2: for (int k = 0; k < 3; k++) c->Bx[k] = step, c->A[k] = -3 * step; break; /* through zero at x = 3 */
    case 3: /* the low word wraps inside the vector, up and down */
        for (int k = 0; k < 3; k++) {
            int64_t hi = rnd_mag(28) * ((int64_t)1 << 32);
            c->A[k] = hi + (int64_t)(0xfffffffcu - (rnd() % 4));
            c->Bx[k] = (k == 1 ? -1 : 1) * (int64_t)(1 + rnd() % 3);
        }
        break;
    }
    c->n = 0;
    int y = (int)(rnd() % 5), m = 1 + (int)(rnd() % 40);
    for (int x = 0; x < m; x++) push(c, x, y);
}

/* L1 at the boundaries of s (2^p - 1, 2^p, 2^p + 1 for p = 29 .. 62) and exact ties */
static void boundary_case(bg_case *c, int idx)
{
    const int p = 29 + idx % 34;
    int64_t L = ((int64_t)1 << p) + (idx / 34) % 3 - 1;
    if (p == 62 && L > 3 * (((int64_t)1 << 61) - 1)) L = 3 * (((int64_t)1 << 61) - 1);
    int64_t a = L / 3, b = L / 3, z = L - a - b; /* |z| < 2^61 for L < 3 2^61 */
    const int s = p > 29 ? p - 29 : 1;
    if ((idx / 102) % 2) { /* a tie: a = (odd) 2^(s-1) after the others absorb the difference */
        int64_t h = (int64_t)1 << (s - 1), t = (a >> (s - 1)) | 1;
        int64_t na = t * h;
        z += a - na;
        a = na;
    }
    constant_case(c, (rnd() & 1) ? -a : a, (rnd() & 1) ? -b : b, (rnd() & 1) ? -z : z);
}

/* components of 2^60 .. 2^61 - 1 (L1 >= 2^62 about half the time: s = 33), a short row */
static void huge_case(bg_case *c)
{
    for (int k = 0; k < 3; k++) {
        int64_t v = ((int64_t)1 << 60) + (int64_t)(rnd64() >> 4) - (int64_t)(rnd() % 64);
        c->A[k] = (rnd() & 1) ? -v : v;
        c->Bx[k] = rnd_mag(1 + (int)(rnd() % 40));
    }
    memset(c->By, 0, sizeof c->By);
    c->n = 0;
    int m = 1 + (int)(rnd() % 24);
    for (int x = 0; x < m; x++) push(c, x, 0);
}

static void random_case(bg_case *c)
{
    do {
        for (int k = 0; k < 3; k++) {
            c->A[k] = rnd_mag(1 + (int)(rnd() % 60));
            c->Bx[k] = rnd_mag(1 + (int)(rnd() % 50));
            c->By[k] = rnd_mag(1 + (int)(rnd() % 50));
        }
        c->n = 0;
        int m = 1 + (int)(rnd() % 200), x0 = (int)(rnd() % 2048), y0 = (int)(rnd() % 2048);
        for (int i = 0; i < m; i++) {
            if (rnd() % 4) push(c, x0 + i, y0); /* mostly runs */
            else push(c, (int32_t)(rnd() % 2048), (int32_t)(rnd() % 2048));
        }
    } while (!in_domain(c));
}

static int32_t want[3 * MAXPX], got[3 * MAXPX];

/* the lanes and the dispatcher of every available backend against the scalar kernel */
static int check(const lt_sifx_tables *t, const bg_case *c, int *backends, long *checked, int seen[34])
{
    int bad = 0;
    assert_true(in_domain(c));
    for (int i = 0; i < c->n; i++) seen[shift_of(c, i)] = 1;
    lt_sifx_background_px(t, c->A, c->Bx, c->By, c->n, c->xy, want);
    *backends = 0;
    for (int be = 0; be < LT_SIMD_COUNT; be++) {
        if (!lt_simd_available((lt_simd_backend)be)) continue;
        for (int run = 0; run < 2; run++) {
            memset(got, 0x5a, sizeof(int32_t) * 3 * (size_t)c->n);
            if (run) lt_sifx_background_run((lt_simd_backend)be, t, c->A, c->Bx, c->By, c->n, c->xy, got);
            else lt_sifx_background_lanes((lt_simd_backend)be, t, c->A, c->Bx, c->By, c->n, c->xy, got);
            for (int i = 0; i < 3 * c->n; i++)
                if (got[i] != want[i] && bad++ < 8)
                    print_message("%s%s: pixel %d (%d, %d) channel %d = %d, scalar %d\n", lt_simd_name((lt_simd_backend)be),
                                  run ? " run" : "", i / 3, c->xy[2 * (i / 3)], c->xy[2 * (i / 3) + 1], i % 3, got[i], want[i]);
            *checked += c->n;
        }
        (*backends)++;
    }
    return bad;
}

static void run_all(int fine)
{
    static lt_sifx_tables t;
    static bg_case c;
    make_tables(&t, fine);
    int bad = 0, backends = 0, seen[34] = {0};
    long checked = 0;
    for (int r = 0; r < 300; r++) camera_case(&c, r % 3), bad += check(&t, &c, &backends, &checked, seen);
    for (int r = 0; edge_case(&c, r); r++) bad += check(&t, &c, &backends, &checked, seen);
    for (int r = 0; r < 400; r++) crossing_case(&c, r), bad += check(&t, &c, &backends, &checked, seen);
    for (int r = 0; r < 34 * 3 * 2; r++) boundary_case(&c, r), bad += check(&t, &c, &backends, &checked, seen);
    for (int r = 0; r < 300; r++) huge_case(&c), bad += check(&t, &c, &backends, &checked, seen);
    for (int r = 0; r < 2000; r++) random_case(&c), bad += check(&t, &c, &backends, &checked, seen);
    int missing = 0;
    for (int s = 0; s < 34; s++)
        if (!seen[s]) print_message("shift s = %d never exercised\n", s), missing++;
    print_message("si-fixed background, %s map: %ld pixel results on %d backends, %d differ\n", fine ? "fine" : "plain",
                  checked, backends, bad);
    assert_true(backends >= 1);
    assert_int_equal(missing, 0);
    assert_int_equal(bad, 0);
}

static void test_lanes_equal_scalar(void **state)
{
    (void)state;
    run_all(0);
}

static void test_lanes_equal_scalar_fine(void **state)
{
    (void)state;
    run_all(1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lanes_equal_scalar),
        cmocka_unit_test(test_lanes_equal_scalar_fine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
