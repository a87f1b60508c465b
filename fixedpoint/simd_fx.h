/* fixedpoint/simd_fx.h: the integer kernels of fixedpoint/ on the int32 lanes of
 * platform/simd.h. Include only from a *.simd.c unit (after nothing else SIMD-specific). Every
 * function repeats its scalar counterpart (q.h, rsqrt.h, lut.h, hdr.h) operation for operation,
 * so each lane gives the scalar result bit for bit on every backend (tests/core/test_fx*.c).
 * Uses: add, sub, mullo, and, or, shifts by constants, min, max, compares, select, gather;
 * no float instruction (scripts/check_nofp.sh checks the objects). */
#ifndef LT_FIXEDPOINT_SIMD_FX_H
#define LT_FIXEDPOINT_SIMD_FX_H

#include "fixedpoint/hdr.h"
#include "fixedpoint/lut.h"
#include "fixedpoint/q.h"
#include "fixedpoint/rsqrt.h"
#include "platform/simd.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "fixedpoint/simd_fx.h reads uint16 pairs as little-endian 32-bit words"
#endif

static inline lt_vi lt_fx_v_c(int32_t x) { return lt_vi_set1(x); }
static inline lt_vi lt_fx_v_clamp(lt_vi x, lt_vi lo, lt_vi hi) { return lt_vi_min(lt_vi_max(x, lo), hi); }

/* lt_fx_mulw: round(a * w / 65536), w in [0, 65536] */
static inline lt_vi lt_fx_v_mulw(lt_vi a, lt_vi w)
{
    lt_vi hi = lt_vi_mullo(lt_vi_sra(a, 16), w);
    lt_vi lo = lt_vi_srl(lt_vi_add(lt_vi_mullo(lt_vi_and(a, lt_fx_v_c(0xffff)), w), lt_fx_v_c(0x8000)), 16);
    return lt_vi_add(hi, lo);
}
/* lt_fx_lerp */
static inline lt_vi lt_fx_v_lerp(lt_vi a, lt_vi b, lt_vi f) { return lt_vi_add(a, lt_fx_v_mulw(lt_vi_sub(b, a), f)); }
/* lt_fx_addsat_pos */
static inline lt_vi lt_fx_v_addsat_pos(lt_vi a, lt_vi b)
{
    lt_vi s = lt_vi_add(a, b);
    return lt_vi_select(lt_vi_lt(s, lt_vi_zero()), lt_fx_v_c(INT32_MAX), s);
}
/* lt_fx_unorm16_to_q16 */
static inline lt_vi lt_fx_v_unorm16_to_q16(lt_vi u) { return lt_vi_add(u, lt_vi_srl(u, 15)); }

/* lt_fx_rsqrt_m / lt_fx_rcp_m (m as uint32 bit patterns in the lanes) */
static inline lt_vi lt_fx_v_rsqrt_m(lt_vi m)
{
    lt_vi i = lt_vi_sub(lt_vi_srl(m, 22), lt_fx_v_c(256));
    lt_vi f = lt_vi_and(lt_vi_srl(m, 6), lt_fx_v_c(0xffff));
    lt_vi a = lt_vi_gather(lt_fx_rsqrt_tab, i), b = lt_vi_gather(lt_fx_rsqrt_tab + 1, i);
    return lt_fx_v_lerp(a, b, f);
}
static inline lt_vi lt_fx_v_rcp_m(lt_vi m)
{
    lt_vi i = lt_vi_sub(lt_vi_srl(m, 22), lt_fx_v_c(512));
    lt_vi f = lt_vi_and(lt_vi_srl(m, 6), lt_fx_v_c(0xffff));
    lt_vi a = lt_vi_gather(lt_fx_rcp_tab, i), b = lt_vi_gather(lt_fx_rcp_tab + 1, i);
    return lt_fx_v_lerp(a, b, f);
}

/* lt_fx_lut_axis */
static inline void lt_fx_v_lut_axis(lt_vi c, int32_t res, lt_vi *i, lt_vi *f)
{
    c = lt_fx_v_clamp(c, lt_vi_zero(), lt_fx_v_c((res - 1) << 16));
    lt_vi i0 = lt_vi_min(lt_vi_srl(c, 16), lt_fx_v_c(res - 2));
    *i = i0;
    *f = lt_vi_sub(c, lt_vi_sll(i0, 16));
}

/* The unorm16 pair (e, e + 1) as two lanes, from aligned 32-bit words, never reading past the
 * table: when e + 1 is the last element and the low half of a word running past the end (odd
 * count), the word read is clamped and t->last used instead. */
static inline void lt_fx_v_pair16(const lt_fx_lut *t, lt_vi e, lt_vi *a, lt_vi *b)
{
    const int32_t *w = (const int32_t *)(const void *)t->data;
    lt_vi maxw = lt_fx_v_c(t->count / 2 - 1);
    lt_vi odd = lt_vi_eq(lt_vi_and(e, lt_fx_v_c(1)), lt_fx_v_c(1));
    lt_vi w0 = lt_vi_gather(w, lt_vi_srl(e, 1));
    lt_vi i1 = lt_vi_srl(lt_vi_add(e, lt_fx_v_c(1)), 1);
    lt_vi past = lt_vi_gt(i1, maxw);
    lt_vi w1 = lt_vi_gather(w, lt_vi_min(i1, maxw));
    lt_vi lo = lt_fx_v_c(0xffff);
    *a = lt_vi_select(odd, lt_vi_srl(w0, 16), lt_vi_and(w0, lo));
    *b = lt_vi_select(past, lt_fx_v_c(t->last), lt_vi_select(odd, lt_vi_and(w1, lo), lt_vi_srl(w1, 16)));
}

/* lt_fx_lut_fetch on lanes (t->stride[0] must be 1) */
static inline lt_vi lt_fx_v_lut_fetch(const lt_fx_lut *t, const lt_vi *c)
{
    int nd = t->ndims;
    lt_vi base = lt_vi_zero(), f[LT_FX_LUT_MAX_DIMS];
    for (int d = 0; d < nd; d++) {
        lt_vi i;
        lt_fx_v_lut_axis(c[d], t->res[d], &i, &f[d]);
        base = lt_vi_add(base, lt_vi_mullo(i, lt_fx_v_c(t->stride[d])));
    }
    lt_vi v[1 << (LT_FX_LUT_MAX_DIMS - 1)];
    int pairs = 1 << (nd - 1);
    for (int k = 0; k < pairs; k++) {
        int32_t off = 0;
        for (int d = 1; d < nd; d++)
            if (k & (1 << (d - 1))) off += t->stride[d];
        lt_vi a, b;
        lt_fx_v_pair16(t, lt_vi_add(base, lt_fx_v_c(off)), &a, &b);
        v[k] = lt_fx_v_lerp(lt_vi_sll(a, 15), lt_vi_sll(b, 15), f[0]);
    }
    for (int d = 1; d < nd; d++) {
        int step = 1 << (d - 1);
        for (int k = 0; k < pairs; k += 2 * step) v[k] = lt_fx_v_lerp(v[k], v[k + step], f[d]);
    }
    lt_vi x = v[0];
    return lt_vi_srl(lt_vi_add(lt_vi_add(x, lt_vi_srl(x, 16)), lt_fx_v_c(0x4000)), 15);
}

/* lt_fx_rgbm16_decode of texel index e (two words per texel) */
static inline void lt_fx_v_rgbm16_load(const int32_t *w, lt_vi e, lt_vi out[3])
{
    lt_vi e2 = lt_vi_add(e, e);
    lt_vi w0 = lt_vi_gather(w, e2), w1 = lt_vi_gather(w, lt_vi_add(e2, lt_fx_v_c(1)));
    lt_vi lo = lt_fx_v_c(0xffff), m = lt_vi_srl(w1, 16);
    out[0] = lt_vi_mullo(lt_vi_and(w0, lo), m);
    out[1] = lt_vi_mullo(lt_vi_srl(w0, 16), m);
    out[2] = lt_vi_mullo(lt_vi_and(w1, lo), m);
}

/* lt_fx_hdr_bilinear on lanes */
static inline void lt_fx_v_hdr_bilinear(const lt_fx_hdrmap *m, lt_vi x, lt_vi y, lt_vi out[3])
{
    const int32_t *w = (const int32_t *)(const void *)m->texels;
    lt_vi ix, fx, iy, fy;
    lt_fx_v_lut_axis(x, m->w, &ix, &fx);
    lt_fx_v_lut_axis(y, m->h, &iy, &fy);
    lt_vi e = lt_vi_add(lt_vi_mullo(iy, lt_fx_v_c(m->stride)), ix);
    lt_vi a[3], b[3], c[3], d[3];
    lt_fx_v_rgbm16_load(w, e, a);
    lt_fx_v_rgbm16_load(w, lt_vi_add(e, lt_fx_v_c(1)), b);
    lt_fx_v_rgbm16_load(w, lt_vi_add(e, lt_fx_v_c(m->stride)), c);
    lt_fx_v_rgbm16_load(w, lt_vi_add(e, lt_fx_v_c(m->stride + 1)), d);
    for (int k = 0; k < 3; k++)
        out[k] = lt_fx_v_lerp(lt_fx_v_lerp(a[k], b[k], fx), lt_fx_v_lerp(c[k], d[k], fx), fy);
}

/* ---- per-lane variable shifts and log2 (the lanes have constant-count shifts only) ---- */
static inline lt_vi lt_fx_v_bit(lt_vi n, int b) /* mask: bit b of n set */
{
    return lt_vi_eq(lt_vi_and(n, lt_fx_v_c(b)), lt_fx_v_c(b));
}
/* x << n, n in 0..31 per lane */
static inline lt_vi lt_fx_v_sll_var(lt_vi x, lt_vi n)
{
    x = lt_vi_select(lt_fx_v_bit(n, 16), lt_vi_sll(x, 16), x);
    x = lt_vi_select(lt_fx_v_bit(n, 8), lt_vi_sll(x, 8), x);
    x = lt_vi_select(lt_fx_v_bit(n, 4), lt_vi_sll(x, 4), x);
    x = lt_vi_select(lt_fx_v_bit(n, 2), lt_vi_sll(x, 2), x);
    return lt_vi_select(lt_fx_v_bit(n, 1), lt_vi_sll(x, 1), x);
}
/* floor(x / 2^n), n in 0..31 per lane */
static inline lt_vi lt_fx_v_sra_var(lt_vi x, lt_vi n)
{
    x = lt_vi_select(lt_fx_v_bit(n, 16), lt_vi_sra(x, 16), x);
    x = lt_vi_select(lt_fx_v_bit(n, 8), lt_vi_sra(x, 8), x);
    x = lt_vi_select(lt_fx_v_bit(n, 4), lt_vi_sra(x, 4), x);
    x = lt_vi_select(lt_fx_v_bit(n, 2), lt_vi_sra(x, 2), x);
    return lt_vi_select(lt_fx_v_bit(n, 1), lt_vi_sra(x, 1), x);
}
/* floor(log2 x) of x as uint32 (0 for x = 0): 31 - lt_fx_clz32(x) */
static inline lt_vi lt_fx_v_log2(lt_vi x)
{
    lt_vi e = lt_vi_zero();
    for (int b = 16; b; b >>= 1) {
        lt_vi t = lt_vi_srl(x, b);
        lt_vi nz = lt_vi_andnot(lt_vi_eq(t, lt_vi_zero()), lt_fx_v_c(-1));
        e = lt_vi_add(e, lt_vi_and(nz, lt_fx_v_c(b)));
        x = lt_vi_select(nz, t, x);
    }
    return e;
}
static inline lt_vi lt_fx_v_absi(lt_vi x) { return lt_vi_select(lt_vi_lt(x, lt_vi_zero()), lt_vi_sub(lt_vi_zero(), x), x); }
/* max of uint32 bit patterns */
static inline lt_vi lt_fx_v_maxu(lt_vi a, lt_vi b)
{
    lt_vi bias = lt_fx_v_c(INT32_MIN);
    return lt_vi_select(lt_vi_gt(lt_vi_xor(a, bias), lt_vi_xor(b, bias)), a, b);
}

/* lt_fx_dot3 / lt_fx_reflect on lanes */
static inline lt_vi lt_fx_v_dot3(const lt_vi a[3], const lt_vi b[3])
{
    lt_vi s = lt_vi_add(lt_vi_add(lt_vi_mullo(a[0], b[0]), lt_vi_mullo(a[1], b[1])), lt_vi_mullo(a[2], b[2]));
    return lt_vi_sra(lt_vi_add(s, lt_fx_v_c(0x4000)), 15);
}
static inline void lt_fx_v_reflect(const lt_vi v[3], const lt_vi n[3], lt_vi out[3])
{
    lt_vi d = lt_fx_v_dot3(n, v);
    for (int i = 0; i < 3; i++)
        out[i] = lt_vi_sub(lt_vi_sra(lt_vi_add(lt_vi_mullo(d, n[i]), lt_fx_v_c(0x2000)), 14), v[i]);
}

/* lt_fx_half_to_q16 on lanes (h: the 16-bit code in the low bits, high bits zero) */
static inline lt_vi lt_fx_v_half_to_q16(lt_vi h)
{
    lt_vi zero = lt_vi_zero();
    lt_vi e = lt_vi_srl(h, 10), m = lt_vi_and(h, lt_fx_v_c(1023));
    lt_vi sub = lt_vi_srl(lt_vi_add(m, lt_fx_v_c(128)), 8);
    lt_vi sig = lt_vi_add(m, lt_fx_v_c(1024)), sh = lt_vi_sub(e, lt_fx_v_c(9));
    lt_vi up = lt_fx_v_sll_var(sig, lt_vi_max(sh, zero));
    lt_vi nr = lt_vi_max(lt_vi_sub(lt_fx_v_c(8), e), zero); /* -sh - 1 for sh < 0 */
    lt_vi down = lt_vi_srl(lt_vi_add(lt_fx_v_sra_var(sig, nr), lt_fx_v_c(1)), 1);
    lt_vi r = lt_vi_select(lt_vi_lt(sh, zero), down, up);
    r = lt_vi_select(lt_vi_eq(e, zero), sub, r);
    r = lt_vi_select(lt_vi_gt(e, lt_fx_v_c(29)), lt_fx_v_c(INT32_MAX), r);
    return lt_vi_select(lt_vi_eq(lt_vi_and(h, lt_fx_v_c(0x8000)), zero), r, zero);
}

/* lt_fx_normalize3 on lanes */
static inline void lt_fx_v_normalize3(const lt_vi v[3], lt_vi out[3])
{
    lt_vi a = lt_fx_v_maxu(lt_fx_v_maxu(lt_fx_v_absi(v[0]), lt_fx_v_absi(v[1])), lt_fx_v_absi(v[2]));
    lt_vi s = lt_vi_sub(lt_fx_v_log2(a), lt_fx_v_c(15));
    lt_vi pos = lt_vi_gt(s, lt_vi_zero());
    lt_vi nr = lt_vi_max(lt_vi_sub(s, lt_fx_v_c(1)), lt_vi_zero());
    lt_vi nl = lt_vi_max(lt_vi_sub(lt_vi_zero(), s), lt_vi_zero());
    lt_vi c[3], L = lt_vi_zero();
    for (int i = 0; i < 3; i++) {
        lt_vi down = lt_vi_sra(lt_vi_add(lt_fx_v_sra_var(v[i], nr), lt_fx_v_c(1)), 1);
        down = lt_fx_v_clamp(down, lt_fx_v_c(-65535), lt_fx_v_c(65535));
        c[i] = lt_vi_select(pos, down, lt_fx_v_sll_var(v[i], nl));
        lt_vi ac = lt_fx_v_absi(c[i]);
        L = lt_vi_add(L, lt_vi_srl(lt_vi_mullo(ac, ac), 2));
    }
    lt_vi k = lt_vi_eq(lt_vi_srl(L, 30), lt_vi_zero());
    lt_vi m = lt_vi_select(k, lt_vi_sll(L, 2), L);
    m = lt_vi_select(lt_vi_eq(L, lt_vi_zero()), lt_fx_v_c(1 << 30), m); /* zero vector: any valid index */
    lt_vi r = lt_fx_v_rsqrt_m(m);
    lt_vi rh = lt_vi_srl(r, 16), rl = lt_vi_and(r, lt_fx_v_c(0xffff));
    for (int i = 0; i < 3; i++) {
        lt_vi ac = lt_fx_v_absi(c[i]);
        lt_vi p = lt_vi_add(lt_vi_mullo(ac, rh), lt_vi_srl(lt_vi_mullo(ac, rl), 16));
        lt_vi q = lt_vi_select(k, lt_vi_srl(p, 14), lt_vi_srl(p, 15));
        q = lt_vi_srl(lt_vi_add(q, lt_fx_v_c(1)), 1);
        out[i] = lt_vi_select(lt_vi_lt(c[i], lt_vi_zero()), lt_vi_sub(lt_vi_zero(), q), q);
    }
}

static inline lt_vi lt_fx_v_octa_ratio(lt_vi c, lt_vi k, lt_vi r15)
{
    lt_vi xm = lt_fx_v_sll_var(c, k);
    lt_vi x16 = lt_vi_add(lt_vi_srl(xm, 16), lt_vi_and(lt_vi_srl(xm, 15), lt_fx_v_c(1)));
    lt_vi a = lt_vi_srl(lt_vi_add(lt_vi_mullo(x16, r15), lt_fx_v_c(0x4000)), 15);
    return lt_vi_min(a, lt_fx_v_c(LT_FX_ONE));
}
/* lt_fx_octa_uv on lanes */
static inline void lt_fx_v_octa_uv(const lt_vi d[3], lt_vi *u, lt_vi *v)
{
    lt_vi ax = lt_fx_v_absi(d[0]), ay = lt_fx_v_absi(d[1]), az = lt_fx_v_absi(d[2]);
    lt_vi s = lt_vi_add(lt_vi_add(ax, ay), az);
    lt_vi zero = lt_vi_eq(s, lt_vi_zero());
    s = lt_vi_select(zero, lt_fx_v_c(1), s);
    lt_vi k = lt_vi_sub(lt_fx_v_c(31), lt_fx_v_log2(s));
    lt_vi r15 = lt_vi_srl(lt_vi_add(lt_fx_v_rcp_m(lt_fx_v_sll_var(s, k)), lt_fx_v_c(0x4000)), 15);
    lt_vi a = lt_fx_v_octa_ratio(ax, k, r15), b = lt_fx_v_octa_ratio(az, k, r15);
    lt_vi fold = lt_vi_lt(d[1], lt_vi_zero()), one = lt_fx_v_c(LT_FX_ONE);
    lt_vi ta = lt_vi_select(fold, lt_vi_sub(one, b), a), tb = lt_vi_select(fold, lt_vi_sub(one, a), b);
    a = lt_vi_select(lt_vi_lt(d[0], lt_vi_zero()), lt_vi_sub(lt_vi_zero(), ta), ta);
    b = lt_vi_select(lt_vi_lt(d[2], lt_vi_zero()), lt_vi_sub(lt_vi_zero(), tb), tb);
    lt_vi half = lt_fx_v_c(LT_FX_HALF);
    *u = lt_vi_select(zero, half, lt_vi_sra(lt_vi_add(a, lt_fx_v_c(LT_FX_ONE + 1)), 1));
    *v = lt_vi_select(zero, half, lt_vi_sra(lt_vi_add(b, lt_fx_v_c(LT_FX_ONE + 1)), 1));
}

#endif
