/* render/si_fixed_px.nofp.c: the per-pixel kernels of si-fixed (render/si_fixed.h), integers only.
 * Compiled with -mgeneral-regs-only on x86-64 and aarch64 (the Makefile's *.nofp.c rule): any
 * float operation here fails the build; tests/cli/test_nofp.sh disassembles the object as well.
 *
 * Formats: unit vectors Q1.30 (int32, 1.0 = 2^30); products and sums int64 (on armv7 and i386 a
 * 32 x 32 -> 64 multiply is one instruction: smull / imul). Radiance Q16.16. D slices unorm16,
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
#include "render/si_fixed.h"

#define ONE30 ((int64_t)1 << 30)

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

/* 1/sqrt(m / 2^32) in Q1.30, m in [2^30, 2^32): the table core plus one Newton step. */
static inline int64_t rsqrt_nr(uint32_t m)
{
    int64_t r = lt_fx_rsqrt_m(m);
    int64_t t = (int64_t)(((uint64_t)m * (uint64_t)r) >> 32); /* x r, Q1.30 */
    int64_t t2 = (t * r) >> 30;                                /* x r^2, Q1.30 */
    int64_t e = ONE30 - t2;
    return r + rnd64(r * e, 31);
}

/* 2^62 / m (1/x in Q1.30 for x = m / 2^32), m in [2^31, 2^32): table core plus one Newton step. */
static inline int64_t rcp_nr(uint32_t m)
{
    int64_t r = lt_fx_rcp_m(m);
    int64_t e = ((int64_t)1 << 62) - (int64_t)((uint64_t)m * (uint64_t)r);
    return r + rnd64(sra64(e, 20) * r, 42);
}

/* c / |c| in Q1.30; |c_i| < 2^31. Returns 0 for the zero vector (o untouched). */
static int norm30(const int64_t c[3], int32_t o[3])
{
    uint64_t L2 = (uint64_t)(c[0] * c[0]) + (uint64_t)(c[1] * c[1]) + (uint64_t)(c[2] * c[2]);
    if (L2 == 0) return 0;
    int r = 32 - clz64(L2); /* right shift putting the top bit at 31 */
    if (r & 1) r++;         /* even: top bit at 30 or 31 */
    uint32_t m = r >= 0 ? (uint32_t)(L2 >> r) : (uint32_t)(L2 << -r);
    int64_t rs = rsqrt_nr(m); /* 1/sqrt(L2) = rs 2^-30 2^-(16 + r/2) */
    int sh = 16 + r / 2;
    for (int i = 0; i < 3; i++) o[i] = (int32_t)rnd64(c[i] * rs, sh);
    return 1;
}

/* Octahedral (a, b) in Q1.30 of tables/lmap.h's map (fold axis +y), before the (x + 1) / 2. */
static void octa_ab(const int64_t d[3], int64_t *A, int64_t *B)
{
    uint64_t L1 = abs64(d[0]) + abs64(d[1]) + abs64(d[2]);
    int64_t a = 0, b = 0;
    if (L1) {
        int s = 32 - clz64(L1); /* right shift putting the top bit at 31 */
        uint32_t m = s >= 0 ? (uint32_t)(L1 >> s) : (uint32_t)(L1 << -s);
        int64_t dx = s >= 0 ? sra64(d[0], s) : d[0] * ((int64_t)1 << -s);
        int64_t dz = s >= 0 ? sra64(d[2], s) : d[2] * ((int64_t)1 << -s);
        int64_t r = rcp_nr(m); /* 2^62 / m */
        a = rnd64(dx * r, 32);
        b = rnd64(dz * r, 32);
    }
    if (d[1] < 0) {
        int64_t fa = (ONE30 - (b < 0 ? -b : b)) * (a < 0 ? -1 : 1);
        int64_t fb = (ONE30 - (a < 0 ? -a : a)) * (b < 0 ? -1 : 1);
        a = fa;
        b = fb;
    }
    *A = a < -ONE30 ? -ONE30 : a > ONE30 ? ONE30 : a;
    *B = b < -ONE30 ? -ONE30 : b > ONE30 ? ONE30 : b;
}

/* Q1.30 octahedral coordinate -> padded texel coordinate u N + 1/2 in Q16.16 */
static inline int32_t texel_of(int64_t a, int32_t N) { return (int32_t)rnd64((a + ONE30) * N, 15) + 32768; }

void lt_sifx_octa_texel(const int64_t d[3], int32_t N, int32_t *x, int32_t *y)
{
    int64_t a, b;
    octa_ab(d, &a, &b);
    *x = texel_of(a, N);
    *y = texel_of(b, N);
}

/* Slice q's value from its fetch u (Q16w): off + rng u in Q2.30, >= 0 */
static inline int64_t dval(const lt_sifx_mat *mm, int q, int32_t u)
{
    int64_t v = mm->off30[q] + rnd64((int64_t)mm->rng30[q] * u, 16);
    return v > 0 ? v : 0;
}

static inline int32_t sat_q16(int64_t x) { return x <= 0 ? 0 : x >= INT32_MAX ? INT32_MAX : (int32_t)x; }

#define CHUNK 64

/* Per chunk of up to CHUNK pixels: the geometry per pixel here (int64, scalar), then the table
 * and map fetches as arrays on the active SIMD backend's int32 lanes (lt_fx_hdr_bilinear_n,
 * lt_fx_lut_fetch_n: bit-identical to the scalar fetches on every backend), then the sums. */
void lt_sifx_shade_px(const lt_sifx_tables *t, int m, int n, const int32_t *vert, const int32_t *tri,
                      const int32_t *b, int32_t *out)
{
    const lt_sifx_mat *mm = &t->mat[m];
    const int lobes = mm->lobes;
    const int32_t nmu = t->mu_res - 1;
    const lt_fx_hdrmap *map0 = &t->lvl[mm->lvl[0]], *map1 = &t->lvl[mm->lvl[1]];
    const int32_t n0 = t->lvl_n[mm->lvl[0]], n1 = t->lvl_n[mm->lvl[1]];
    const int two = mm->lvl_t > 0;
    int32_t cmu[CHUNK], X0[CHUNK], Y0[CHUNK], X1[CHUNK], Y1[CHUNK], L0[3][CHUNK], L1[3][CHUNK], U[CHUNK];
    int32_t E[2][3][CHUNK];
    for (int i0 = 0; i0 < n; i0 += CHUNK) {
        const int k = n - i0 < CHUNK ? n - i0 : CHUNK;
        for (int j = 0; j < k; j++) {
            const int i = i0 + j;
            const int32_t *v0 = vert + 6 * (size_t)tri[3 * i], *v1 = vert + 6 * (size_t)tri[3 * i + 1];
            const int32_t *v2 = vert + 6 * (size_t)tri[3 * i + 2];
            const int64_t b1 = b[2 * i], b2 = b[2 * i + 1];
            int64_t a[6];
            for (int q = 0; q < 6; q++)
                a[q] = v0[q] + rnd64(((int64_t)v1[q] - v0[q]) * b1 + ((int64_t)v2[q] - v0[q]) * b2, 30);
            int64_t vv[3] = {-a[0], -a[1], -a[2]};
            int32_t v[3] = {0, 0, 1 << 30}, nn[3];
            norm30(vv, v);
            if (!norm30(a + 3, nn)) nn[0] = v[0], nn[1] = v[1], nn[2] = v[2];
            int64_t d = rnd64((int64_t)nn[0] * v[0] + (int64_t)nn[1] * v[1] + (int64_t)nn[2] * v[2], 30);
            int64_t mu = d < 0 ? 0 : d > ONE30 ? ONE30 : d;
            cmu[j] = (int32_t)rnd64(mu * nmu, 14); /* mu (N - 1) in Q16.16 */
            if (lobes & LT_SI_LOBE_SS) {
                int64_t R[3];
                for (int q = 0; q < 3; q++) R[q] = rnd64(2 * d * nn[q], 30) - v[q];
                int64_t oa, ob;
                octa_ab(R, &oa, &ob);
                X0[j] = texel_of(oa, n0);
                Y0[j] = texel_of(ob, n0);
                X1[j] = texel_of(oa, n1);
                Y1[j] = texel_of(ob, n1);
            }
            if (lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) {
                const int64_t x = nn[0], y = nn[1], z = nn[2];
                int64_t p[9];
                p[0] = ONE30;
                p[1] = y;
                p[2] = z;
                p[3] = x;
                p[4] = rnd64(x * y, 30);
                p[5] = rnd64(y * z, 30);
                p[6] = rnd64(3 * z * z, 30) - ONE30;
                p[7] = rnd64(x * z, 30);
                p[8] = rnd64(x * x - y * y, 30);
                for (int lobe = 0; lobe < 2; lobe++) {
                    if (!(lobes & (lobe ? LT_SI_LOBE_D : LT_SI_LOBE_MS))) continue;
                    for (int c = 0; c < 3; c++) {
                        const int32_t *co = mm->sh[lobe][c];
                        int64_t s = 0;
                        for (int q = 0; q < 9; q++) s += co[q] * p[q];
                        E[lobe][c][j] = sat_q16(rnd64(s, 30)); /* max(0, .): SH ringing can go negative */
                    }
                }
            }
        }
        int64_t acc[3][CHUNK];
        for (int c = 0; c < 3; c++)
            for (int j = 0; j < k; j++) acc[c][j] = 0;
        const int32_t *cm[1] = {cmu};
        if (lobes & LT_SI_LOBE_SS) {
            int32_t *o0[3] = {L0[0], L0[1], L0[2]}, *o1[3] = {L1[0], L1[1], L1[2]};
            lt_fx_hdr_bilinear_n(map0, k, X0, Y0, o0);
            if (two) {
                lt_fx_hdr_bilinear_n(map1, k, X1, Y1, o1);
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
        int64_t a, b;
        octa_ab(d, &a, &b);
        lt_fx_hdr_bilinear(map, texel_of(a, N), texel_of(b, N), out + 3 * i);
    }
}
