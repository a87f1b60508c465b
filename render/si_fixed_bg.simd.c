/* render/si_fixed_bg.simd.c: si-fixed's background (lt_sifx_background_px, si_fixed_px.nofp.c) on
 * the int32 lanes of platform/simd.h, compiled once per backend, bit-identical to the scalar
 * kernel for every input it accepts (tests/core/test_si_fixed_bg.c).
 *
 * The primary ray d = A + x Bx + y By is int64, so each lane holds it as two int32 words (hi
 * signed, lo the low bits) and dir31 of the scalar kernel (|d|_1, its clz, the rounded shift by
 * a count per lane) is done on the pairs. Forming x Bx per lane would need 32 x 64-bit products;
 * instead a vector whose pixels are one row run (x0 .. x0 + LT_W - 1 at one y: nearly every
 * vector of a tile's background) takes d of its first pixel from scalar int64 code and adds the
 * per-call constants j Bx (j < LT_W) with carries; any other vector forms d per lane in scalar
 * int64, exactly as the kernel does. Wrapping 64-bit adds give the kernel's d wherever the
 * kernel's own int64 sum does not overflow. No float: integer lane ops only. */
#include "fixedpoint/simd_fx.h"
#include "render/si_fixed.h"
#include "render/si_fixed_lanes.h"

/* a < b as uint32 */
static inline lt_vi ltu(lt_vi a, lt_vi b) { return lt_vi_lt(lt_vi_xor(a, k_(INT32_MIN)), lt_vi_xor(b, k_(INT32_MIN))); }

/* x << n and x >> n (arithmetic) by a count per lane, or by the one count n1 >= 0 that every lane
 * shares (the rays of neighbouring pixels nearly always do): sse2 and the scalar lanes have no
 * per-lane count (five conditional steps), and one-count shifts are one instruction. avx2
 * (vpsllvd) and neon (vshl) have per-lane counts, where the check would only add instructions
 * (7 % on avx2), so common() says -1 there and the compiler drops the one-count branch. */
#if defined(LT_SIMD_BACKEND_SSE2) || defined(LT_SIMD_BACKEND_SCALAR)
#define ONE_COUNT 1
#else
#define ONE_COUNT 0
#endif
static inline lt_vi sar(lt_vi x, lt_vi n, int n1) { return n1 >= 0 ? lt_vi_sra(x, n1) : lt_vi_srav(x, n); }
static inline int common(lt_vi n)
{
    if (!ONE_COUNT) return -1;
    const int32_t n0 = lt_vi_lane(n, 0);
    return lt_vi_all(lt_vi_eq(n, k_(n0))) ? n0 : -1;
}

/* octa_ab with L1 and clz(L1) from dir31, which knows them for less than a clz costs (it is a
 * binary search on sse2 and avx2), and one-count shifts where every lane shares the count */
static void octa_ab(const lt_vi d[3], lt_vi L1, lt_vi clz, lt_vi *A, lt_vi *B)
{
    lt_sifx_v_octa_ab(d, L1, clz, common(lt_vi_sub(clz, k_(1))), A, B);
}

/* ---- int64 per lane as (hi, lo) ---- */
typedef struct v64 {
    lt_vi hi, lo;
} v64;

static inline v64 v64_set1(int64_t x)
{
    v64 r = {k_((int32_t)(x >> 32)), k_((int32_t)(uint32_t)(uint64_t)x)};
    return r;
}
static inline v64 v64_loadu(const uint64_t *p)
{
    int32_t hi[LT_W], lo[LT_W];
    for (int j = 0; j < LT_W; j++) hi[j] = (int32_t)(uint32_t)(p[j] >> 32), lo[j] = (int32_t)(uint32_t)p[j];
    v64 r = {lt_vi_loadu(hi), lt_vi_loadu(lo)};
    return r;
}
/* a + b modulo 2^64: the carry out of lo is lo < a.lo (a mask of -1, subtracted from hi) */
static inline v64 v64_add(v64 a, v64 b)
{
    v64 r;
    r.lo = lt_vi_add(a.lo, b.lo);
    r.hi = lt_vi_sub(lt_vi_add(a.hi, b.hi), ltu(r.lo, a.lo));
    return r;
}
/* |a| as uint64: -a = (~hi + (lo == 0), -lo) */
static inline v64 v64_abs(v64 a)
{
    lt_vi neg = lt_vi_lt(a.hi, lt_vi_zero());
    v64 r;
    r.lo = neg_if(neg, a.lo);
    r.hi = lt_vi_select(neg, lt_vi_sub(lt_vi_xor(a.hi, k_(-1)), lt_vi_eq(a.lo, lt_vi_zero())), a.hi);
    return r;
}

/* dir31 of si_fixed_px.nofp.c: s = max(34 - clz64(L1), 0) (0 when L1 < 2^30), s <= 33 since
 * L1 < 2^63; o = the low word of round(d / 2^s) half up (the low word of d when s = 0). The
 * general shift serves s in 1..32: bits s .. s + 31 of t = d + 2^(s-1) are lo >> s | hi << (32 - s),
 * with lo >> s (logical) as (lo >> 1) >> (s - 1) so both per-lane counts stay in 0..31; s = 33
 * (L1 >= 2^62) adds its bias to hi and takes hi >> 1.
 * Also o's L1 and its clz for octa_ab: for s = 0, o = d and the clz is clz64(L1) - 32; for s >= 1,
 * L1 / 2^s is in [2^29, 2^30) and each rounding moves it by at most 1/2, so o's L1 is an integer
 * in [2^29 - 1, 2^30 + 1]: clz 1, 2 or 3 by two compares. */
static void dir31(const v64 d[3], lt_vi o[3], lt_vi *oL1, lt_vi *oclz)
{
    v64 L1 = v64_add(v64_add(v64_abs(d[0]), v64_abs(d[1])), v64_abs(d[2]));
    lt_vi hz = lt_vi_eq(L1.hi, lt_vi_zero());
    lt_vi c = lt_vi_add(lt_vi_clz(lt_vi_select(hz, L1.lo, L1.hi)), lt_vi_and(hz, k_(32)));
    lt_vi s = lt_vi_max(lt_vi_sub(k_(34), c), lt_vi_zero());
    lt_vi none = lt_vi_eq(s, lt_vi_zero()), top = lt_vi_eq(s, k_(33));
    lt_vi s1 = lt_vi_sub(lt_fx_v_clamp(s, k_(1), k_(32)), k_(1)); /* s - 1 of the general shift */
    const int s11 = common(s1);
    v64 bias = {lt_vi_and(top, k_(1)), lt_vi_andnot(top, shl(k_(1), s1, s11))};
    for (int i = 0; i < 3; i++) {
        v64 t = v64_add(d[i], bias);
        lt_vi r = lt_vi_or(sar(lt_vi_srl(t.lo, 1), s1, s11), shl(t.hi, lt_vi_sub(k_(31), s1), s11 < 0 ? -1 : 31 - s11));
        r = lt_vi_select(top, lt_vi_sra(t.hi, 1), r);
        o[i] = lt_vi_select(none, d[i].lo, r);
    }
    lt_vi L = lt_vi_add(lt_vi_add(lt_fx_v_absi(o[0]), lt_fx_v_absi(o[1])), lt_fx_v_absi(o[2]));
    lt_vi near = lt_vi_add(lt_vi_add(k_(3), lt_vi_gt(L, k_((1 << 29) - 1))), lt_vi_gt(L, k_(ONE30 - 1)));
    *oL1 = L;
    *oclz = lt_vi_select(none, lt_vi_sub(c, k_(32)), near);
}

/* pixels i .. i + LT_W - 1 of xy are x0 + j at one y (all LT_W of them present) */
static int is_run(const int32_t *xy, int i, int n)
{
    if (n - i < LT_W) return 0;
    const int32_t x0 = xy[2 * i], y0 = xy[2 * i + 1];
    lt_vi lane = lt_vi_iota(), odd = lt_vi_eq(lt_vi_and(lane, k_(1)), k_(1));
    lt_vi e0 = lt_vi_select(odd, k_(y0), lt_vi_add(k_(x0), lt_vi_srl(lane, 1))); /* x0, y0, x0 + 1, y0, ... */
    lt_vi e1 = lt_vi_select(odd, k_(y0), lt_vi_add(k_(x0 + LT_W / 2), lt_vi_srl(lane, 1)));
    lt_vi ok = lt_vi_and(lt_vi_eq(lt_vi_loadu(xy + 2 * i), e0), lt_vi_eq(lt_vi_loadu(xy + 2 * i + LT_W), e1));
    return lt_vi_all(ok);
}

/* lanes 0 .. m - 1 of planar RGB to interleaved */
static inline void put_rgb(int32_t *o, const lt_vi rgb[3], int m)
{
    int32_t c[3][LT_W];
    for (int k = 0; k < 3; k++) lt_vi_storeu(c[k], rgb[k]);
    for (int j = 0; j < m; j++, o += 3) o[0] = c[0][j], o[1] = c[1][j], o[2] = c[2][j];
}

static inline int64_t ray(const int64_t A[3], const int64_t Bx[3], const int64_t By[3], int k, int64_t x, int64_t y)
{
    return A[k] + x * Bx[k] + y * By[k];
}

void LT_SIMD_FN(lt_sifx_background_n)(const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3],
                                      const int64_t By[3], int n, const int32_t *xy, int32_t *out)
{
    const lt_fx_hdrmap *map = &t->lvl[0];
    const int32_t N = t->lvl_n[0];
    v64 jB[3]; /* j Bx in lane j: the run's step from its first pixel */
    for (int k = 0; k < 3; k++) {
        uint64_t v[LT_W];
        for (int j = 0; j < LT_W; j++) v[j] = (uint64_t)j * (uint64_t)Bx[k];
        jB[k] = v64_loadu(v);
    }
    for (int i = 0; i < n; i += LT_W) {
        const int m = n - i < LT_W ? n - i : LT_W;
        v64 d[3];
        if (is_run(xy, i, n)) {
            for (int k = 0; k < 3; k++) d[k] = v64_add(v64_set1(ray(A, Bx, By, k, xy[2 * i], xy[2 * i + 1])), jB[k]);
        } else { /* lanes at or past m repeat pixel i (a valid direction) */
            for (int k = 0; k < 3; k++) {
                uint64_t v[LT_W];
                for (int j = 0; j < LT_W; j++) {
                    const int p = i + (j < m ? j : 0);
                    v[j] = (uint64_t)ray(A, Bx, By, k, xy[2 * p], xy[2 * p + 1]);
                }
                d[k] = v64_loadu(v);
            }
        }
        lt_vi d31[3], L1, clz, a, b, rgb[3];
        dir31(d, d31, &L1, &clz);
        octa_ab(d31, L1, clz, &a, &b);
        lt_fx_v_hdr_bilinear(map, texel_of(a, N), texel_of(b, N), rgb);
        if (m == LT_W) put_rgb(out + 3 * (size_t)i, rgb, LT_W); /* a constant count unrolls */
        else put_rgb(out + 3 * (size_t)i, rgb, m);
    }
}
