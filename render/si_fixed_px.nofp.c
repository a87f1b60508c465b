/* render/si_fixed_px.nofp.c: the per-pixel kernels of si-fixed (render/si_fixed.h), integers only.
 * Compiled with -mgeneral-regs-only on x86-64 and aarch64 (the Makefile's *.nofp.c rule): any
 * float operation here fails the build; tests/cli/test_nofp.sh disassembles the object as well.
 *
 * Formats: unit vectors Q1.30 (int32, 1.0 = 2^30). The geometry (render/si_fixed_geo.h) keeps
 * every value in an int32 and rounds every product on its own (mulshr: int64 product, rounded
 * shift, low 32 bits), so the int32 lanes of si_fixed_geo.simd.c repeat it bit for bit; on armv7
 * and i386 the 32 x 32 -> 64 multiply is one instruction (smull / imul). The sums after the
 * fetches stay int64. Radiance Q16.16. D slices unorm16,
 * fetched by lt_fx_lut_fetch (Q16w). L_spec RGBM16, fetched by lt_fx_hdr_bilinear. Why Q1.30 and
 * not the Q1.15 of lt_fx_normalize3: si-fixed is measured against si-u16 (float) with peak 1, and
 * a mirror reflecting the studio sun (5000, ~2 texels of the 256^2 level) turns a direction error
 * of 3e-5 (one Q1.15 LSB) into radiance errors of ~20; at Q1.30 with Newton-refined rsqrt and rcp
 * the same pixels stay within ~0.1 (docs/si-fixed.md). */
#include <stdint.h>

#include "fixedpoint/hdr.h"
#include "fixedpoint/lut.h"
#include "fixedpoint/q.h"
#include "fixedpoint/rsqrt.h"
#include "platform/simd_backend.h"
#include "render/si_fixed.h"
#include "render/si_fixed_geo.h"

#define ONE30 ((int32_t)1 << 30)

static inline int64_t sra64(int64_t x, int n) { return x >= 0 ? x >> n : ~(~x >> n); }
/* round(x / 2^n), half up, n >= 1 */
static inline int64_t rnd64(int64_t x, int n) { return sra64(x + ((int64_t)1 << (n - 1)), n); }
static inline int clz64(uint64_t x)
{
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_clzll(x);
#else
    int n = 0;
    while (!(x & 0x8000000000000000ull)) { x <<= 1; n++; }
    return n;
#endif
}
static inline uint64_t abs64(int64_t x) { return x < 0 ? 0u - (uint64_t)x : (uint64_t)x; }

/* lt_vi_mulshr of platform/simd.h: low 32 bits of round(a b / 2^n), n in 1..32. For n <= 32 the
 * low 32 bits of the shift are bits n .. n + 31 of the 64-bit sum, the same for a logical and an
 * arithmetic shift: no sign handling (imul, add, shr). */
static inline int32_t mulshr(int32_t a, int32_t b, int n)
{
    return (int32_t)(uint32_t)(((uint64_t)((int64_t)a * b) + ((uint64_t)1 << (n - 1))) >> n);
}
/* wrapping int32 add / sub (what the lanes do; no sum here is meant to wrap) */
static inline int32_t add32(int32_t a, int32_t b) { return (int32_t)((uint32_t)a + (uint32_t)b); }
static inline int32_t sub32(int32_t a, int32_t b) { return (int32_t)((uint32_t)a - (uint32_t)b); }
static inline int32_t neg_if(int c, int32_t x) { return c ? -x : x; }
static inline int32_t clamp30(int32_t x) { return x < -ONE30 ? -ONE30 : x > ONE30 ? ONE30 : x; }

/* One Newton step on a table core, kept in the signed range (the lanes' int32): r + min(step,
 * INT32_MAX - r), where the exact value 2^31 (rsqrt of 1/4, rcp of 1/2) becomes 2^31 - 1. */
static inline int32_t newton_add(int32_t r, int32_t step) { return r + (step < INT32_MAX - r ? step : INT32_MAX - r); }
/* 1/sqrt(m / 2^32) in Q1.30, m in [2^30, 2^32): t = x r, e = 1 - x r^2, r (1 + e / 2) */
static inline int32_t rsqrt_nr(uint32_t m)
{
    int32_t r = lt_fx_rsqrt_m(m);
    int32_t t = mulshr((int32_t)(m >> 1), r, 31);
    return newton_add(r, mulshr(r, ONE30 - mulshr(t, r, 30), 31));
}
/* 2^62 / m (1/x in Q1.30, x = m / 2^32), m in [2^31, 2^32): e = 1 - x r, r (1 + e) */
static inline int32_t rcp_nr(uint32_t m)
{
    int32_t r = lt_fx_rcp_m(m);
    return newton_add(r, mulshr(r, ONE30 - mulshr((int32_t)(m >> 1), r, 31), 30));
}

/* c / |c| in Q1.30 for c_i > INT32_MIN; 0 for the zero vector (o untouched). c is shifted so its
 * largest |c_i| is in [2^30, 2^31) (all its bits kept for the direction), the squared length is
 * a sum of three rounded c_i^2 / 2^32 (< 2^32), brought to [2^30, 2^32) by a shift k of 0 or 2
 * for the rsqrt; the k = 0 case halves r so that one shift (31) serves both. */
static int norm30(const int32_t c[3], int32_t o[3])
{
    uint32_t mx = lt_fx_abs(c[0]);
    if (lt_fx_abs(c[1]) > mx) mx = lt_fx_abs(c[1]);
    if (lt_fx_abs(c[2]) > mx) mx = lt_fx_abs(c[2]);
    if (!mx) return 0;
    int s = lt_fx_clz32(mx) - 1;
    int32_t d[3];
    uint32_t L = 0;
    for (int i = 0; i < 3; i++) {
        d[i] = (int32_t)((uint32_t)c[i] << s);
        L += (uint32_t)mulshr(d[i], d[i], 32);
    }
    int k = L < (1u << 30);
    int32_t r = rsqrt_nr(k ? L << 2 : L);
    if (!k) r = (int32_t)(((uint32_t)r + 1u) >> 1);
    for (int i = 0; i < 3; i++) o[i] = mulshr(d[i], r, 31);
    return 1;
}

/* Octahedral (a, b) in Q1.30 of tables/lmap.h's map (fold axis +y), before the (x + 1) / 2;
 * |d0| + |d1| + |d2| < 2^31. L1 is shifted by k to [2^31, 2^32) for the rcp, d_i by k - 1 (it
 * stays below 2^31), so a = d_0 2^(k-1) r / 2^31 = 2^30 d_0 / L1. */
static void octa_ab(const int32_t d[3], int32_t *A, int32_t *B)
{
    uint32_t L1 = lt_fx_abs(d[0]) + lt_fx_abs(d[1]) + lt_fx_abs(d[2]);
    int32_t a = 0, b = 0;
    if (L1) {
        int k = lt_fx_clz32(L1);
        int32_t r = rcp_nr(L1 << k);
        a = mulshr((int32_t)((uint32_t)d[0] << (k - 1)), r, 31);
        b = mulshr((int32_t)((uint32_t)d[2] << (k - 1)), r, 31);
    }
    if (d[1] < 0) {
        int32_t fa = neg_if(a < 0, ONE30 - (b < 0 ? -b : b));
        int32_t fb = neg_if(b < 0, ONE30 - (a < 0 ? -a : a));
        a = fa;
        b = fb;
    }
    *A = clamp30(a);
    *B = clamp30(b);
}

/* Q1.30 octahedral coordinate -> padded texel coordinate u N + 1/2 in Q16.16:
 * round((a + 1) N 2^15) + 2^15, with the exact N 2^15 taken out of the product */
static inline int32_t texel_of(int32_t a, int32_t N) { return mulshr(a, N, 15) + N * 32768 + 32768; }

/* An int64 direction (components < 2^61) rounded down to |d0| + |d1| + |d2| < 2^31 (the top
 * of L1 at bit 29, or unchanged when already below 2^30): the octahedral map's input. */
static void dir31(const int64_t d[3], int32_t o[3])
{
    uint64_t L1 = abs64(d[0]) + abs64(d[1]) + abs64(d[2]);
    int s = L1 >> 30 ? 34 - clz64(L1) : 0;
    for (int i = 0; i < 3; i++) o[i] = (int32_t)(s ? rnd64(d[i], s) : d[i]);
}

void lt_sifx_octa_texel(const int64_t d[3], int32_t N, int32_t *x, int32_t *y)
{
    int32_t d31[3], a, b;
    dir31(d, d31);
    octa_ab(d31, &a, &b);
    *x = texel_of(a, N);
    *y = texel_of(b, N);
}

/* The SH9 basis at a Q1.30 unit normal, each product rounded: y, z, x, xy, yz, z^2, xz, x^2 - y^2
 * (with 1 and 3 z^2 - 1 these are the nine polynomials). */
static void sh_basis(int32_t x, int32_t y, int32_t z, int32_t p[8])
{
    p[0] = y, p[1] = z, p[2] = x;
    p[3] = mulshr(x, y, 30), p[4] = mulshr(y, z, 30), p[5] = mulshr(z, z, 30), p[6] = mulshr(x, z, 30);
    p[7] = sub32(mulshr(x, x, 30), mulshr(y, y, 30));
}
/* SH9 of Q16.16 coefficients co: co0 + co1 y + co2 z + co3 x + co4 xy + co5 yz + co6 (3 z^2 - 1)
 * + co7 xz + co8 (x^2 - y^2), as co0 - co6 + 3 co6 z^2 so that no factor leaves the int32
 * (|co| <= 2^27: the sum stays below 1.5 2^30); each product rounded */
static int32_t sh9(const int32_t co[9], const int32_t p[8])
{
    int32_t s = sub32(co[0], co[6]);
    s = add32(s, add32(mulshr(co[1], p[0], 30), mulshr(co[2], p[1], 30)));
    s = add32(s, add32(mulshr(co[3], p[2], 30), mulshr(co[4], p[3], 30)));
    s = add32(s, add32(mulshr(co[5], p[4], 30), mulshr(3 * co[6], p[5], 30)));
    s = add32(s, add32(mulshr(co[7], p[6], 30), mulshr(co[8], p[7], 30)));
    return s > 0 ? s : 0; /* max(0, .): SH ringing can go negative */
}

/* position and normal of pixel i: v0 + round((v1 - v0) b1) + round((v2 - v0) b2) */
static void interp(const int32_t *vert, const int32_t *tri, const int32_t *b, int i, int32_t a[6])
{
    const int32_t *v0 = vert + 6 * (size_t)tri[3 * i], *v1 = vert + 6 * (size_t)tri[3 * i + 1];
    const int32_t *v2 = vert + 6 * (size_t)tri[3 * i + 2];
    for (int q = 0; q < 6; q++)
        a[q] = add32(v0[q], add32(mulshr(sub32(v1[q], v0[q]), b[2 * i], 30), mulshr(sub32(v2[q], v0[q]), b[2 * i + 1], 30)));
}

/* the SH9 irradiance of the lobes MS and D present, at the unit normal nn */
static void geo_sh(const lt_sifx_mat *mm, const int32_t nn[3], int j, lt_sifx_geo *g)
{
    int32_t p[8];
    sh_basis(nn[0], nn[1], nn[2], p);
    for (int lobe = 0; lobe < 2; lobe++) {
        if (!(mm->lobes & (lobe ? LT_SI_LOBE_D : LT_SI_LOBE_MS))) continue;
        for (int c = 0; c < 3; c++) g->e[lobe][c][j] = sh9(mm->sh[lobe][c], p);
    }
}

static void geo_one(const lt_sifx_tables *t, const lt_sifx_mat *mm, const int32_t *vert, const int32_t *tri,
                    const int32_t *b, int j, lt_sifx_geo *g)
{
    int32_t a[6];
    interp(vert, tri, b, j, a);
    int32_t vv[3] = {-a[0], -a[1], -a[2]}, v[3] = {0, 0, ONE30}, nn[3];
    norm30(vv, v);
    if (!norm30(a + 3, nn)) nn[0] = v[0], nn[1] = v[1], nn[2] = v[2];
    int32_t d = add32(mulshr(nn[0], v[0], 30), add32(mulshr(nn[1], v[1], 30), mulshr(nn[2], v[2], 30)));
    g->cmu[j] = mulshr(d < 0 ? 0 : d > ONE30 ? ONE30 : d, t->mu_res - 1, 14); /* mu (N - 1) in Q16.16 */
    if (mm->lobes & LT_SI_LOBE_SS) {
        int32_t R[3], oa, ob; /* R = 2 (n.v) n - v: |R| = 1, so it fits even where 2 d n_q wraps */
        for (int q = 0; q < 3; q++) R[q] = sub32(mulshr(d, nn[q], 29), v[q]);
        int32_t w = mm->dom30;
        if (mm->cen) { /* the centroid weight w(mu), lerped in its table at mu (CEN_N - 1) in Q16.16 */
            int32_t x = mulshr(d < 0 ? 0 : d > ONE30 ? ONE30 : d, LT_SI_CEN_N - 1, 14), i = x >> 16;
            if (i > LT_SI_CEN_N - 2) i = LT_SI_CEN_N - 2;
            w = add32(mm->cenw30[i], mulshr(sub32(mm->cenw30[i + 1], mm->cenw30[i]), x - (i << 16), 16));
        }
        if (w) /* the dominant or centroid direction (1 - w) R + w n (render/si.h): L1 < sqrt(3) 2^30 */
            for (int q = 0; q < 3; q++) R[q] = add32(mulshr(R[q], ONE30 - w, 30), mulshr(nn[q], w, 30));
        octa_ab(R, &oa, &ob);
        const int32_t n0 = t->lvl_n[mm->lvl[0]], n1 = t->lvl_n[mm->lvl[1]];
        g->x0[j] = texel_of(oa, n0);
        g->y0[j] = texel_of(ob, n0);
        g->x1[j] = texel_of(oa, n1);
        g->y1[j] = texel_of(ob, n1);
    }
    if ((mm->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) && t->diffuse == LT_SI_DIFFUSE_MAP) {
        int32_t na, nb; /* |nn|_1 <= sqrt(3) 2^30 < 2^31, as octa_ab needs */
        octa_ab(nn, &na, &nb);
        g->xn[j] = texel_of(na, t->dmap_n);
        g->yn[j] = texel_of(nb, t->dmap_n);
    } else if (mm->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) {
        geo_sh(mm, nn, j, g);
    }
}

void lt_sifx_geo_px(const lt_sifx_tables *t, int m, int k, const int32_t *vert, const int32_t *tri,
                    const int32_t *b, lt_sifx_geo *g)
{
    for (int j = 0; j < k; j++) geo_one(t, &t->mat[m], vert, tri, b, j, g);
}

/* Slice q's value from its fetch u (Q16w): off + rng u in Q2.30, >= 0 */
static inline int64_t dval(const lt_sifx_mat *mm, int q, int32_t u)
{
    int64_t v = mm->off30[q] + rnd64((int64_t)mm->rng30[q] * u, 16);
    return v > 0 ? v : 0;
}

static inline int32_t sat_q16(int64_t x) { return x <= 0 ? 0 : x >= INT32_MAX ? INT32_MAX : (int32_t)x; }

#define CHUNK LT_SIFX_CHUNK

/* Per chunk of up to CHUNK pixels: the geometry (lt_sifx_geo_run: the active backend's int32 lanes,
 * or lt_sifx_geo_px on the scalar backend), then the table and map fetches as arrays on the
 * lanes (lt_fx_hdr_bilinear_n, lt_fx_lut_fetch_n), then the sums; every step gives the same
 * bits on every backend. */
void lt_sifx_shade_px(const lt_sifx_tables *t, int m, int n, const int32_t *vert, const int32_t *tri,
                      const int32_t *b, int32_t *out)
{
    const lt_sifx_mat *mm = &t->mat[m];
    const int lobes = mm->lobes;
    const lt_fx_hdrmap *map0 = &t->lvl[mm->lvl[0]], *map1 = &t->lvl[mm->lvl[1]];
    const int two = mm->lvl_t > 0;
    const lt_simd_backend be = lt_simd_active();
    int32_t L0[3][CHUNK], L1[3][CHUNK], U[CHUNK];
    lt_sifx_geo g;
    int32_t *cmu = g.cmu, (*E)[3][CHUNK] = g.e;
    for (int i0 = 0; i0 < n; i0 += CHUNK) {
        const int k = n - i0 < CHUNK ? n - i0 : CHUNK;
        lt_sifx_geo_run(be, t, m, k, vert, tri + 3 * i0, b + 2 * i0, &g);
        int64_t acc[3][CHUNK];
        for (int c = 0; c < 3; c++)
            for (int j = 0; j < k; j++) acc[c][j] = 0;
        const int32_t *cm[1] = {cmu};
        if (lobes & LT_SI_LOBE_SS) {
            int32_t *o0[3] = {L0[0], L0[1], L0[2]}, *o1[3] = {L1[0], L1[1], L1[2]};
            lt_fx_hdr_bilinear_n(map0, k, g.x0, g.y0, o0);
            if (two) {
                lt_fx_hdr_bilinear_n(map1, k, g.x1, g.y1, o1);
                for (int c = 0; c < 3; c++)
                    for (int j = 0; j < k; j++) L0[c][j] = lt_fx_lerp(L0[c][j], L1[c][j], mm->lvl_t);
            }
            for (int c = 0; c < 3; c++) {
                lt_fx_lut_fetch_n(&mm->d[c], k, cm, U);
                for (int j = 0; j < k; j++) acc[c][j] = rnd64((int64_t)L0[c][j] * dval(mm, c, U[j]), 30);
            }
        }
        for (int lobe = 0; lobe < 2; lobe++) {
            if (!(lobes & (lobe ? LT_SI_LOBE_D : LT_SI_LOBE_MS))) continue;
            if (t->diffuse == LT_SI_DIFFUSE_MAP) { /* the map in place of the SH9 sums */
                int32_t *o[3] = {E[lobe][0], E[lobe][1], E[lobe][2]};
                lt_fx_hdr_bilinear_n(&mm->dmap[lobe], k, g.xn, g.yn, o);
            }
            for (int c = 0; c < 3; c++) {
                const int q = 3 + 3 * lobe + c;
                lt_fx_lut_fetch_n(&mm->d[q], k, cm, U);
                for (int j = 0; j < k; j++)
                    if (E[lobe][c][j] > 0) acc[c][j] += rnd64((int64_t)E[lobe][c][j] * dval(mm, q, U[j]), 30);
            }
        }
        for (int j = 0; j < k; j++)
            for (int c = 0; c < 3; c++) out[3 * (i0 + j) + c] = sat_q16(acc[c][j]);
    }
}

void lt_sifx_background_px(const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3], const int64_t By[3],
                           int n, const int32_t *xy, int32_t *out)
{
    const lt_fx_hdrmap *map = &t->lvl[0];
    const int32_t N = t->lvl_n[0];
    for (int i = 0; i < n; i++) {
        int64_t x = xy[2 * i], y = xy[2 * i + 1], d[3];
        for (int k = 0; k < 3; k++) d[k] = A[k] + x * Bx[k] + y * By[k];
        int32_t tx, ty;
        lt_sifx_octa_texel(d, N, &tx, &ty);
        lt_fx_hdr_bilinear(map, tx, ty, out + 3 * i);
    }
}
