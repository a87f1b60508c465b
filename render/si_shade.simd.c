/* render/si_shade.simd.c: the Split Integral per-pixel kernel and the background lookup, written
 * once against platform/simd.h and compiled per backend (scalar is the reference).
 *
 * One call shades pixels of one material, so every per-material constant (decode, SH, L_spec
 * levels) is a broadcast, and only the per-pixel lookups gather: one gather per D quantity for the
 * 16-bit formats (both lerp endpoints share a word), a half per 8-bit quantity, two for f32;
 * 2 (f16), 1 (RGB9E5) or 3 (f32) per L_spec texel. Every index is clamped before it is used,
 * so no input, not even NaN, reads outside the tables; every output is finite and >= 0. */
#include <stdint.h>

#include "platform/simd.h"
#include "render/si.h"

#define K_2P112 0x1p112f /* 2^112: rebias a half's exponent field to float's */

/* The D and L formats are compile-time arguments of every fetch below: each entry point is
 * instantiated per format pair (FORMATS at the end), so a chunk carries no format switch and no
 * call, and the lanes' indices are extracted once for all the gathers that share them (callgrind:
 * docs/render.md). L formats other than f32 and f16 take the RGB9E5 branch, as before. */
#define LT_FETCH static inline __attribute__((always_inline))

void LT_SIMD_FN(lt_si_shade_k)(const lt_si_tables *t, int m, int n, const float *const p[3],
                               const float *const nrm[3], const float eye[3], float *const out[3]);
void LT_SIMD_FN(lt_si_background_k)(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3]);
int LT_SIMD_FN(lt_tile_background_k)(const lt_si_lmap *map, const lt_tile_bg *r);
void LT_SIMD_FN(lt_si_shade_rgba_k)(const lt_si_tables *t, int m, int n, const float *const p[3],
                                    const float *const nrm[3], const float eye[3], const int32_t *pix, float *rgba);

/* Non-negative halves in the low / high 16 bits of each lane (the tables hold no sign or Inf). */
static inline lt_vf half_lo(lt_vi w)
{
    lt_vi h = lt_vi_and(w, lt_vi_set1(0x7fff));
    return lt_vf_mul(lt_vi_as_vf(lt_vi_sll(h, 13)), lt_vf_set1(K_2P112));
}
static inline lt_vf half_hi(lt_vi w)
{
    lt_vi h = lt_vi_and(lt_vi_srl(w, 16), lt_vi_set1(0x7fff));
    return lt_vf_mul(lt_vi_as_vf(lt_vi_sll(h, 13)), lt_vf_set1(K_2P112));
}

typedef struct {
    lt_vf r, g, b;
} rgb_v;

LT_FETCH rgb_v texel(const lt_si_lmap *map, const int lf, lt_vi idx)
{
    rgb_v o;
    if (lf == LT_LFMT_F32) {
        const float *f = map->data;
        lt_vi i3 = lt_vi_add(lt_vi_add(idx, idx), idx);
        o.r = lt_vf_gather(f, i3);
        o.g = lt_vf_gather(f, lt_vi_add(i3, lt_vi_set1(1)));
        o.b = lt_vf_gather(f, lt_vi_add(i3, lt_vi_set1(2)));
    } else if (lf == LT_LFMT_F16) {
        const int32_t *w = map->data;
        lt_vi i2 = lt_vi_add(idx, idx);
        lt_vi w0 = lt_vi_gather(w, i2), w1 = lt_vi_gather(w, lt_vi_add(i2, lt_vi_set1(1)));
        o.r = half_lo(w0);
        o.g = half_hi(w0);
        o.b = half_lo(w1);
    } else { /* RGB9E5: value = code * 2^(E - 15 - 9) */
        lt_vi w = lt_vi_gather((const int32_t *)map->data, idx);
        lt_vi e = lt_vi_srl(w, 27);
        lt_vf sc = lt_vi_as_vf(lt_vi_sll(lt_vi_add(e, lt_vi_set1(127 - 24)), 23));
        lt_vi m9 = lt_vi_set1(511);
        o.r = lt_vf_mul(lt_vi_to_vf(lt_vi_and(w, m9)), sc);
        o.g = lt_vf_mul(lt_vi_to_vf(lt_vi_and(lt_vi_srl(w, 9), m9)), sc);
        o.b = lt_vf_mul(lt_vi_to_vf(lt_vi_and(lt_vi_srl(w, 18), m9)), sc);
    }
    return o;
}

/* Texels i and i + 1 (the two taps of one row of a bilinear lookup), as they are stored next to
 * each other: f32 and f16 with two row gathers of four words (tables/lmap.h layouts), RGB9E5 with
 * two plain gathers (a row gather could read past the last level's end). The same bits as two
 * texel() calls. */
LT_FETCH void texel_pair(const lt_si_lmap *map, const int lf, lt_vi idx, rgb_v *a, rgb_v *b)
{
    if (lf == LT_LFMT_F32) {
        const int32_t *f = map->data;
        lt_vi i3 = lt_vi_add(lt_vi_add(idx, idx), idx), p[4], q[4];
        lt_vi_gather4(f, i3, p);                         /* a.r a.g a.b b.r */
        lt_vi_gather4(f, lt_vi_add(i3, lt_vi_set1(2)), q); /* a.b b.r b.g b.b */
        a->r = lt_vi_as_vf(p[0]);
        a->g = lt_vi_as_vf(p[1]);
        a->b = lt_vi_as_vf(p[2]);
        b->r = lt_vi_as_vf(q[1]);
        b->g = lt_vi_as_vf(q[2]);
        b->b = lt_vi_as_vf(q[3]);
    } else if (lf == LT_LFMT_F16) {
        lt_vi p[4];
        lt_vi_gather4((const int32_t *)map->data, lt_vi_add(idx, idx), p); /* a.w0 a.w1 b.w0 b.w1 */
        a->r = half_lo(p[0]);
        a->g = half_hi(p[0]);
        a->b = half_lo(p[1]);
        b->r = half_lo(p[2]);
        b->g = half_hi(p[2]);
        b->b = half_lo(p[3]);
    } else {
        *a = texel(map, lf, idx);
        *b = texel(map, lf, lt_vi_add(idx, lt_vi_set1(1)));
    }
}

/* Octahedral (u, v) of a direction (tables/lmap.h), clamped to [0, 1] (NaN -> 0). */
static inline void octa(lt_vf x, lt_vf y, lt_vf z, lt_vf *u, lt_vf *v)
{
    lt_vf l1 = lt_vf_add(lt_vf_add(lt_vf_abs(x), lt_vf_abs(y)), lt_vf_abs(z));
    lt_vi ok = lt_vf_gt(l1, lt_vf_zero());
    lt_vf inv = lt_vf_div(lt_vf_set1(1.0f), lt_vf_select(ok, l1, lt_vf_set1(1.0f)));
    lt_vf a = lt_vf_select(ok, lt_vf_mul(x, inv), lt_vf_zero());
    lt_vf b = lt_vf_select(ok, lt_vf_mul(z, inv), lt_vf_zero());
    lt_vf one = lt_vf_set1(1.0f), mone = lt_vf_set1(-1.0f);
    lt_vf sa = lt_vf_select(lt_vf_lt(a, lt_vf_zero()), mone, one);
    lt_vf sb = lt_vf_select(lt_vf_lt(b, lt_vf_zero()), mone, one);
    lt_vf fa = lt_vf_mul(lt_vf_sub(one, lt_vf_abs(b)), sa);
    lt_vf fb = lt_vf_mul(lt_vf_sub(one, lt_vf_abs(a)), sb);
    lt_vi low = lt_vf_lt(y, lt_vf_zero());
    a = lt_vf_select(low, fa, a);
    b = lt_vf_select(low, fb, b);
    lt_vf h = lt_vf_set1(0.5f);
    *u = lt_vf_clamp(lt_vf_fma(a, h, h), lt_vf_zero(), one);
    *v = lt_vf_clamp(lt_vf_fma(b, h, h), lt_vf_zero(), one);
}

/* Bilinear on one padded level (tables/lmap.c's sampler), per lane: first padded texel off and
 * interior size n. */
LT_FETCH rgb_v bilinear_lv(const lt_si_lmap *map, const int lf, lt_vi off, lt_vi n, lt_vf u, lt_vf v)
{
    lt_vf nf = lt_vi_to_vf(n), h = lt_vf_set1(0.5f);
    lt_vf fx = lt_vf_fma(u, nf, h), fy = lt_vf_fma(v, nf, h);
    lt_vf flx = lt_vf_floor(fx), fly = lt_vf_floor(fy);
    lt_vf tx = lt_vf_sub(fx, flx), ty = lt_vf_sub(fy, fly);
    lt_vi x0 = lt_vf_to_vi(flx), y0 = lt_vf_to_vi(fly);
    lt_vi stride = lt_vi_add(n, lt_vi_set1(2));
    lt_vi i00 = lt_vi_add(off, lt_vi_add(lt_vi_mullo(y0, stride), x0));
    lt_vi i01 = lt_vi_add(i00, stride); /* the taps: i00, i00 + 1, i01, i01 + 1 */
    rgb_v a, b, c, d;
    texel_pair(map, lf, i00, &a, &b);
    texel_pair(map, lf, i01, &c, &d);
    rgb_v o;
    lt_vf top, bot;
    top = lt_vf_lerp(a.r, b.r, tx);
    bot = lt_vf_lerp(c.r, d.r, tx);
    o.r = lt_vf_lerp(top, bot, ty);
    top = lt_vf_lerp(a.g, b.g, tx);
    bot = lt_vf_lerp(c.g, d.g, tx);
    o.g = lt_vf_lerp(top, bot, ty);
    top = lt_vf_lerp(a.b, b.b, tx);
    bot = lt_vf_lerp(c.b, d.b, tx);
    o.b = lt_vf_lerp(top, bot, ty);
    return o;
}

/* The same on one level for every lane (the material's). */
LT_FETCH rgb_v bilinear(const lt_si_lmap *map, const int lf, int32_t off, int32_t n, lt_vf u, lt_vf v)
{
    return bilinear_lv(map, lf, lt_vi_set1(off), lt_vi_set1(n), u, v);
}

/* atan2(y, x) in [-pi, pi]: the argument reduced to a = min / max in [0, 1], atan(a) by
 * Abramowitz and Stegun 4.4.49 (degree 16, |error| <= 2e-8 rad, below float rounding of the result),
 * then the octant. (0, 0) and NaN give 0. At the 1024-wide venice map 2e-8 rad is 3e-6 texel. */
static inline lt_vf atan2_v(lt_vf y, lt_vf x)
{
    const lt_vf zero = lt_vf_zero(), one = lt_vf_set1(1.0f);
    lt_vf ax = lt_vf_abs(x), ay = lt_vf_abs(y);
    lt_vf mx = lt_vf_max(ax, ay), mn = lt_vf_min(ax, ay);
    lt_vi ok = lt_vf_gt(mx, zero);
    lt_vf a = lt_vf_select(ok, lt_vf_div(mn, lt_vf_select(ok, mx, one)), zero);
    lt_vf s = lt_vf_mul(a, a);
    lt_vf p = lt_vf_set1(0.0028662257f);
    p = lt_vf_fma(p, s, lt_vf_set1(-0.0161657367f));
    p = lt_vf_fma(p, s, lt_vf_set1(0.0429096138f));
    p = lt_vf_fma(p, s, lt_vf_set1(-0.0752896400f));
    p = lt_vf_fma(p, s, lt_vf_set1(0.1065626393f));
    p = lt_vf_fma(p, s, lt_vf_set1(-0.1420889944f));
    p = lt_vf_fma(p, s, lt_vf_set1(0.1999355085f));
    p = lt_vf_fma(p, s, lt_vf_set1(-0.3333314528f));
    p = lt_vf_fma(p, s, one);
    lt_vf r = lt_vf_mul(a, p);
    r = lt_vf_select(lt_vf_gt(ay, ax), lt_vf_sub(lt_vf_set1(1.57079632679489662f), r), r);
    r = lt_vf_select(lt_vf_lt(x, zero), lt_vf_sub(lt_vf_set1(3.14159265358979324f), r), r);
    return lt_vf_select(lt_vf_lt(y, zero), lt_vf_sub(zero, r), r);
}

/* lt_env_uv_from_dirf's equirect (u, v) of (x, y, z) (need not be unit), not yet clamped. */
static inline void equi_uv(lt_vf x, lt_vf y, lt_vf z, lt_vf *u, lt_vf *v)
{
    const lt_vf zero = lt_vf_zero();
    *u = lt_vf_fma(atan2_v(x, lt_vf_sub(zero, z)), lt_vf_set1(0.159154943091895336f), lt_vf_set1(0.5f));
    lt_vf rxz = lt_vf_sqrt(lt_vf_fma(x, x, lt_vf_mul(z, z)));
    *v = lt_vf_mul(atan2_v(rxz, y), lt_vf_set1(0.318309886183790672f));
}

/* Bilinear on map's equirect source at (u, v), clamped to [0, 1] first: lt_env_bilinear on the
 * padded layout of render/si.h. */
LT_FETCH rgb_v equi_fetch(const lt_si_lmap *map, const int lf, lt_vf u, lt_vf v)
{
    const lt_vf zero = lt_vf_zero(), one = lt_vf_set1(1.0f), h = lt_vf_set1(0.5f);
    const int W = map->equi_w, H = map->equi_h;
    u = lt_vf_clamp(u, zero, one);
    v = lt_vf_clamp(v, zero, one);
    lt_vf fx = lt_vf_fma(u, lt_vf_set1((float)W), h);              /* padded column: source + 1 */
    lt_vf fy = lt_vf_fma(v, lt_vf_set1((float)H), lt_vf_set1(-0.5f));
    lt_vf flx = lt_vf_floor(fx), fly = lt_vf_floor(fy);
    lt_vf tx = lt_vf_sub(fx, flx), ty = lt_vf_sub(fy, fly);
    lt_vi x0 = lt_vi_min(lt_vi_max(lt_vf_to_vi(flx), lt_vi_zero()), lt_vi_set1(W));
    lt_vi yi = lt_vf_to_vi(fly), ymax = lt_vi_set1(H - 1);
    lt_vi y0 = lt_vi_min(lt_vi_max(yi, lt_vi_zero()), ymax);
    lt_vi y1 = lt_vi_min(lt_vi_max(lt_vi_add(yi, lt_vi_set1(1)), lt_vi_zero()), ymax);
    lt_vi stride = lt_vi_set1(W + 2);
    lt_si_lmap view = *map;
    view.data = map->equi;
    rgb_v a, b, c, d;
    texel_pair(&view, lf, lt_vi_add(lt_vi_mullo(y0, stride), x0), &a, &b);
    texel_pair(&view, lf, lt_vi_add(lt_vi_mullo(y1, stride), x0), &c, &d);
    rgb_v o;
    o.r = lt_vf_lerp(lt_vf_lerp(a.r, b.r, tx), lt_vf_lerp(c.r, d.r, tx), ty);
    o.g = lt_vf_lerp(lt_vf_lerp(a.g, b.g, tx), lt_vf_lerp(c.g, d.g, tx), ty);
    o.b = lt_vf_lerp(lt_vf_lerp(a.b, b.b, tx), lt_vf_lerp(c.b, d.b, tx), ty);
    return o;
}

/* Bilinear on map's equirect source along (x, y, z) (need not be unit). */
LT_FETCH rgb_v equi_bilinear(const lt_si_lmap *map, const int lf, lt_vf x, lt_vf y, lt_vf z)
{
    lt_vf u, v;
    equi_uv(x, y, z, &u, &v);
    return equi_fetch(map, lf, u, v);
}

/* Lerped slice value of one D quantity in present-slot order. */
LT_FETCH lt_vf dfetch(const lt_si_tables *t, const int df, const lt_si_mat *mm, int slot, int q, lt_vi i, lt_vf f)
{
    int N = t->mu_res;
    lt_vf a, b;
    switch (df) {
    case LT_TAB_F32: {
        const float *d = (const float *)t->d + mm->dbase + slot * N;
        a = lt_vf_gather(d, i);
        b = lt_vf_gather(d, lt_vi_add(i, lt_vi_set1(1)));
        return lt_vf_lerp(a, b, f);
    }
    case LT_TAB_F16: {
        lt_vi w = lt_vi_gather((const int32_t *)t->d + mm->dbase + slot * (N - 1), i);
        return lt_vf_lerp(half_lo(w), half_hi(w), f);
    }
    case LT_TAB_U16: {
        lt_vi w = lt_vi_gather((const int32_t *)t->d + mm->dbase + slot * (N - 1), i);
        a = lt_vi_to_vf(lt_vi_and(w, lt_vi_set1(0xffff)));
        b = lt_vi_to_vf(lt_vi_srl(w, 16));
        break;
    }
    default: {
        lt_vi w = lt_vi_gather((const int32_t *)t->d + mm->dbase + (slot / 2) * (N - 1), i);
        if (slot & 1) w = lt_vi_srl(w, 16);
        a = lt_vi_to_vf(lt_vi_and(w, lt_vi_set1(0xff)));
        b = lt_vi_to_vf(lt_vi_and(lt_vi_srl(w, 8), lt_vi_set1(0xff)));
        break;
    }
    }
    return lt_vf_fma(lt_vf_lerp(a, b, f), lt_vf_set1(mm->dscale[q]), lt_vf_set1(mm->doff[q]));
}

/* Normalises (x, y, z) where its squared length is a positive finite number, else gives (fx, fy, fz). */
static inline void normalize_or(lt_vf *x, lt_vf *y, lt_vf *z, lt_vf fx, lt_vf fy, lt_vf fz)
{
    lt_vf l2 = lt_vf_fma(*x, *x, lt_vf_fma(*y, *y, lt_vf_mul(*z, *z)));
    lt_vi ok = lt_vi_and(lt_vf_gt(l2, lt_vf_set1(1e-30f)), lt_vf_lt(l2, lt_vf_set1(1e30f)));
    lt_vf s = lt_vf_rsqrt(lt_vf_select(ok, l2, lt_vf_set1(1.0f)));
    *x = lt_vf_select(ok, lt_vf_mul(*x, s), fx);
    *y = lt_vf_select(ok, lt_vf_mul(*y, s), fy);
    *z = lt_vf_select(ok, lt_vf_mul(*z, s), fz);
}

static inline lt_vf sh_dot(const float c[9], const lt_vf b[9])
{
    lt_vf s = lt_vf_mul(lt_vf_set1(c[0]), b[0]);
    for (int j = 1; j < 9; j++) s = lt_vf_fma(lt_vf_set1(c[j]), b[j], s);
    return lt_vf_max(s, lt_vf_zero()); /* SH ringing can go negative */
}

static inline lt_vf finite_pos(lt_vf x) { return lt_vf_min(lt_vf_max(x, lt_vf_zero()), lt_vf_set1(3.0e38f)); }

/* Pixels' (r, g, b, 1) interleaved: AVX2 and SSE2 transpose in registers. */
#if defined(LT_SIMD_BACKEND_AVX2)
#include <immintrin.h>
static inline void px_vectors(rgb_v c, __m128 px[8])
{
    __m256 a = _mm256_set1_ps(1.0f);
    __m256 t0 = _mm256_unpacklo_ps(c.r, c.g), t1 = _mm256_unpackhi_ps(c.r, c.g);
    __m256 t2 = _mm256_unpacklo_ps(c.b, a), t3 = _mm256_unpackhi_ps(c.b, a);
    __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    px[0] = _mm256_castps256_ps128(u0);
    px[1] = _mm256_castps256_ps128(u1);
    px[2] = _mm256_castps256_ps128(u2);
    px[3] = _mm256_castps256_ps128(u3);
    px[4] = _mm256_extractf128_ps(u0, 1);
    px[5] = _mm256_extractf128_ps(u1, 1);
    px[6] = _mm256_extractf128_ps(u2, 1);
    px[7] = _mm256_extractf128_ps(u3, 1);
}
/* LT_W contiguous pixels at dst */
static inline void store_rgba_row(float *dst, rgb_v c)
{
    __m256 a = _mm256_set1_ps(1.0f);
    __m256 t0 = _mm256_unpacklo_ps(c.r, c.g), t1 = _mm256_unpackhi_ps(c.r, c.g);
    __m256 t2 = _mm256_unpacklo_ps(c.b, a), t3 = _mm256_unpackhi_ps(c.b, a);
    __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    _mm256_storeu_ps(dst, _mm256_permute2f128_ps(u0, u1, 0x20));
    _mm256_storeu_ps(dst + 8, _mm256_permute2f128_ps(u2, u3, 0x20));
    _mm256_storeu_ps(dst + 16, _mm256_permute2f128_ps(u0, u1, 0x31));
    _mm256_storeu_ps(dst + 24, _mm256_permute2f128_ps(u2, u3, 0x31));
}
/* the first k (<= LT_W) pixels to rgba + 4 pix[j] */
static inline void store_rgba_scatter(float *rgba, const int32_t *pix, int k, rgb_v c)
{
    __m256 a = _mm256_set1_ps(1.0f);
    __m256 t0 = _mm256_unpacklo_ps(c.r, c.g), t1 = _mm256_unpackhi_ps(c.r, c.g);
    __m256 t2 = _mm256_unpacklo_ps(c.b, a), t3 = _mm256_unpackhi_ps(c.b, a);
    __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    if (k == 8) { /* straight-line: no spill of the eight pixel vectors */
        _mm_storeu_ps(rgba + (size_t)pix[0] * 4, _mm256_castps256_ps128(u0));
        _mm_storeu_ps(rgba + (size_t)pix[1] * 4, _mm256_castps256_ps128(u1));
        _mm_storeu_ps(rgba + (size_t)pix[2] * 4, _mm256_castps256_ps128(u2));
        _mm_storeu_ps(rgba + (size_t)pix[3] * 4, _mm256_castps256_ps128(u3));
        _mm_storeu_ps(rgba + (size_t)pix[4] * 4, _mm256_extractf128_ps(u0, 1));
        _mm_storeu_ps(rgba + (size_t)pix[5] * 4, _mm256_extractf128_ps(u1, 1));
        _mm_storeu_ps(rgba + (size_t)pix[6] * 4, _mm256_extractf128_ps(u2, 1));
        _mm_storeu_ps(rgba + (size_t)pix[7] * 4, _mm256_extractf128_ps(u3, 1));
        return;
    }
    __m128 px[8];
    px_vectors(c, px);
    for (int j = 0; j < k; j++) _mm_storeu_ps(rgba + (size_t)pix[j] * 4, px[j]);
}
#elif defined(LT_SIMD_BACKEND_SSE2)
#include <emmintrin.h>
static inline void store_rgba_row(float *dst, rgb_v c)
{
    __m128 r = c.r, g = c.g, b = c.b, a = _mm_set1_ps(1.0f);
    _MM_TRANSPOSE4_PS(r, g, b, a);
    _mm_storeu_ps(dst, r);
    _mm_storeu_ps(dst + 4, g);
    _mm_storeu_ps(dst + 8, b);
    _mm_storeu_ps(dst + 12, a);
}
static inline void store_rgba_scatter(float *rgba, const int32_t *pix, int k, rgb_v c)
{
    __m128 r = c.r, g = c.g, b = c.b, a = _mm_set1_ps(1.0f);
    _MM_TRANSPOSE4_PS(r, g, b, a);
    __m128 px[4] = {r, g, b, a};
    for (int j = 0; j < k; j++) _mm_storeu_ps(rgba + (size_t)pix[j] * 4, px[j]);
}
#else
static inline void store_rgba_scatter(float *rgba, const int32_t *pix, int k, rgb_v c)
{
    float tr[LT_W], tg[LT_W], tb[LT_W];
    lt_vf_storeu(tr, c.r);
    lt_vf_storeu(tg, c.g);
    lt_vf_storeu(tb, c.b);
    for (int j = 0; j < k; j++) {
        float *px = rgba + (size_t)pix[j] * 4;
        px[0] = tr[j];
        px[1] = tg[j];
        px[2] = tb[j];
        px[3] = 1.0f;
    }
}
static inline void store_rgba_row(float *dst, rgb_v c)
{
    int32_t seq[LT_W];
    for (int j = 0; j < LT_W; j++) seq[j] = j;
    store_rgba_scatter(dst, seq, LT_W, c);
}
#endif

/* The two L_spec levels around roughness sl (M - 1) per lane, and the weight of the upper one;
 * level 0 is the octahedral level there (the source serves s = 0 alone). */
typedef struct {
    lt_vi off0, n0, off1, n1;
    lt_vf t;
} lvl_pair;

static inline lvl_pair lvl_pair_at(const lt_si_lmap *map, lt_vf sl)
{
    const float top = (float)(map->levels - 1);
    lt_vf p = lt_vf_mul(lt_vf_clamp(sl, lt_vf_zero(), lt_vf_set1(1.0f)), lt_vf_set1(top));
    lt_vf pf = lt_vf_min(lt_vf_floor(p), lt_vf_set1(top - 1.0f));
    lt_vi k0 = lt_vf_to_vi(pf), k1 = lt_vi_add(k0, lt_vi_set1(1));
    lvl_pair q = {lt_vi_gather(map->off, k0), lt_vi_gather(map->n, k0), lt_vi_gather(map->off, k1),
                  lt_vi_gather(map->n, k1), lt_vf_sub(p, pf)};
    return q;
}

/* L_spec on a level pair along (x, y, z): each level bilinear, lerped. */
LT_FETCH rgb_v lspec_pair(const lt_si_lmap *map, const int lf, const lvl_pair *q, lt_vf x, lt_vf y, lt_vf z)
{
    lt_vf u, v;
    octa(x, y, z, &u, &v);
    rgb_v a = bilinear_lv(map, lf, q->off0, q->n0, u, v);
    rgb_v b = bilinear_lv(map, lf, q->off1, q->n1, u, v);
    a.r = lt_vf_lerp(a.r, b.r, q->t);
    a.g = lt_vf_lerp(a.g, b.g, q->t);
    a.b = lt_vf_lerp(a.b, b.b, q->t);
    return a;
}

/* L_spec for the lobe's width (render/si_lobe_width.c): at roughness lw_s(mu), along the centroid
 * direction (rx, ry, rz), or (taps) the mean of two reads at C +- lw_d(mu) b, b the unit vector
 * of the n-v plane normal to C, pointing toward n. ci, cw: mu's node and weight in the tables. */
LT_FETCH rgb_v lw_lookup(const lt_si_lmap *map, const int lf, const lt_si_mat *mm, const int lw, lt_vf nx, lt_vf ny,
                         lt_vf nz, lt_vf rx, lt_vf ry, lt_vf rz, lt_vi ci, lt_vf cw)
{
    const lt_vi c1 = lt_vi_add(ci, lt_vi_set1(1));
    const lvl_pair q = lvl_pair_at(map, lt_vf_lerp(lt_vf_gather(mm->lw_s, ci), lt_vf_gather(mm->lw_s, c1), cw));
    if (lw != LT_SI_LW_TAPS) return lspec_pair(map, lf, &q, rx, ry, rz);
    const lt_vf zero = lt_vf_zero(), d = lt_vf_lerp(lt_vf_gather(mm->lw_d, ci), lt_vf_gather(mm->lw_d, c1), cw);
    normalize_or(&rx, &ry, &rz, nx, ny, nz);
    lt_vf nc = lt_vf_fma(nx, rx, lt_vf_fma(ny, ry, lt_vf_mul(nz, rz)));
    lt_vf bx = lt_vf_sub(nx, lt_vf_mul(nc, rx)), by = lt_vf_sub(ny, lt_vf_mul(nc, ry));
    lt_vf bz = lt_vf_sub(nz, lt_vf_mul(nc, rz));
    normalize_or(&bx, &by, &bz, zero, zero, zero); /* C along n: no axis, the taps meet */
    bx = lt_vf_mul(bx, d), by = lt_vf_mul(by, d), bz = lt_vf_mul(bz, d);
    rgb_v A = lspec_pair(map, lf, &q, lt_vf_add(rx, bx), lt_vf_add(ry, by), lt_vf_add(rz, bz));
    rgb_v B = lspec_pair(map, lf, &q, lt_vf_sub(rx, bx), lt_vf_sub(ry, by), lt_vf_sub(rz, bz));
    const lt_vf h = lt_vf_set1(0.5f);
    A.r = lt_vf_mul(lt_vf_add(A.r, B.r), h);
    A.g = lt_vf_mul(lt_vf_add(A.g, B.g), h);
    A.b = lt_vf_mul(lt_vf_add(A.b, B.b), h);
    return A;
}

typedef void (*shade_rgba_fn)(const lt_si_tables *, int, int, const float *const[3], const float *const[3],
                              const float[3], const int32_t *, float *);

/* The general kernel: every feature read from the material at run time. It shades any material no
 * class fits, and is what every class is tested against. */
#define SIK_NAME general /* no SIK_BITS: every feature read at run time */
#include "render/si_shade_tmp.h"

#ifndef LT_SIMD_BACKEND_SCALAR
/* The eight classes (render/si_class.c picks one per material, docs/render.md says what each
 * saves): dielectric, semiconductor, conductor and diffuse-free, which read L_spec the default way
 * (the lobe's width and taps), and mirror with or without the diffuse lobe, grey or chromatic. */
#define SIK_NAME dielectric
#define SIK_BITS (LT_SIK_D | LT_SIK_GREY)
#include "render/si_shade_tmp.h"
#define SIK_NAME semiconductor
#define SIK_BITS LT_SIK_D
#include "render/si_shade_tmp.h"
#define SIK_NAME conductor
#define SIK_BITS 0
#include "render/si_shade_tmp.h"
#define SIK_NAME dfree
#define SIK_BITS LT_SIK_GREY
#include "render/si_shade_tmp.h"
#define SIK_NAME mirror
#define SIK_BITS LT_SIK_MIRROR
#include "render/si_shade_tmp.h"
#define SIK_NAME mirror_grey
#define SIK_BITS (LT_SIK_MIRROR | LT_SIK_GREY)
#include "render/si_shade_tmp.h"
#define SIK_NAME mirror_d
#define SIK_BITS (LT_SIK_MIRROR | LT_SIK_D)
#include "render/si_shade_tmp.h"
#define SIK_NAME mirror_d_grey
#define SIK_BITS (LT_SIK_MIRROR | LT_SIK_D | LT_SIK_GREY)
#include "render/si_shade_tmp.h"

#endif

/* By kernel index (lt_si_kernel_of: 0 general, else 1 + LT_SIK_* bits). */
typedef const shade_rgba_fn (*kernel_rows)[3];
#ifdef LT_SIMD_BACKEND_SCALAR
/* The scalar backend keeps the general kernel alone: it is the fallback, not a fast path, and its
 * class instances (twelve then) took 3 min 20 s to compile in each build (2.1 MB of code) against 45-50 s
 * for a SIMD backend's. Its runs take the general kernel, which gives every class's bits. */
static const kernel_rows kernels[LT_SI_KERNELS] = {row_general};
#else
static const kernel_rows kernels[LT_SI_KERNELS] = {
    row_general,
    [1 + 0] = row_conductor,
    [1 + LT_SIK_GREY] = row_dfree,
    [1 + LT_SIK_D] = row_semiconductor,
    [1 + (LT_SIK_D | LT_SIK_GREY)] = row_dielectric,
    [1 + LT_SIK_MIRROR] = row_mirror,
    [1 + (LT_SIK_MIRROR | LT_SIK_GREY)] = row_mirror_grey,
    [1 + (LT_SIK_MIRROR | LT_SIK_D)] = row_mirror_d,
    [1 + (LT_SIK_MIRROR | LT_SIK_D | LT_SIK_GREY)] = row_mirror_d_grey,
};
#endif

static int lclass(int lf) { return lf == LT_LFMT_F32 ? 0 : lf == LT_LFMT_F16 ? 1 : 2; }
static int dclass(int df) { return df >= LT_TAB_F32 && df <= LT_TAB_U8 ? df : LT_TAB_U8; }

/* The SoA entry (tests and tools): the general kernel. */
#define LT_SI_LOOPS(DF, LF, sfx)                                                                                 \
    static void shade_##sfx(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3], \
                            const float eye[3], float *const out[3])                                           \
    {                                                                                                          \
        const lt_si_mat *mm = &t->mat[m];                                                                      \
        for (int i = 0; i < n; i += LT_W) {                                                                    \
            rgb_v c = chunk_general(t, DF, LF, mm, p, nrm, eye, i);                                            \
            lt_vf_storeu(out[0] + i, c.r);                                                                     \
            lt_vf_storeu(out[1] + i, c.g);                                                                     \
            lt_vf_storeu(out[2] + i, c.b);                                                                     \
        }                                                                                                      \
    }
#define LT_SI_LOOPS_L(DF, dn)                                                                                    \
    LT_SI_LOOPS(DF, LT_LFMT_F32, dn##_lf32)                                                                    \
    LT_SI_LOOPS(DF, LT_LFMT_F16, dn##_lf16)                                                                    \
    LT_SI_LOOPS(DF, LT_LFMT_RGB9E5, dn##_le5)
LT_SI_LOOPS_L(LT_TAB_F32, f32)
LT_SI_LOOPS_L(LT_TAB_F16, f16)
LT_SI_LOOPS_L(LT_TAB_U16, u16)
LT_SI_LOOPS_L(LT_TAB_U8, u8)
#undef LT_SI_LOOPS_L
#undef LT_SI_LOOPS

typedef void (*shade_fn)(const lt_si_tables *, int, int, const float *const[3], const float *const[3], const float[3],
                         float *const[3]);

void LT_SIMD_FN(lt_si_shade_k)(const lt_si_tables *t, int m, int n, const float *const p[3],
                               const float *const nrm[3], const float eye[3], float *const out[3])
{
    static const shade_fn fns[4][3] = {{shade_f32_lf32, shade_f32_lf16, shade_f32_le5},
                                       {shade_f16_lf32, shade_f16_lf16, shade_f16_le5},
                                       {shade_u16_lf32, shade_u16_lf16, shade_u16_le5},
                                       {shade_u8_lf32, shade_u8_lf16, shade_u8_le5}};
    fns[dclass(t->dfmt)][lclass(t->lspec.fmt)](t, m, n, p, nrm, eye, out);
}

/* The run's one choice: the material's class instantiation (render/si_class.c). */
void LT_SIMD_FN(lt_si_shade_rgba_k)(const lt_si_tables *t, int m, int n, const float *const p[3],
                                    const float *const nrm[3], const float eye[3], const int32_t *pix, float *rgba)
{
    const int k = lt_si_kernel_of(t, m);
    const kernel_rows rows = k > 0 && k < LT_SI_KERNELS && kernels[k] ? kernels[k] : row_general;
    rows[dclass(t->dfmt)][lclass(t->lspec.fmt)](t, m, n, p, nrm, eye, pix, rgba);
}

/* Directions to L_spec level 0, n of them (SoA). */
LT_FETCH void background_dirs(const lt_si_lmap *map, const int lf, int n, const float *const d[3], float *const out[3])
{
    for (int i = 0; i < n; i += LT_W) {
        lt_vf u, v;
        lt_vf x = lt_vf_loadu(d[0] + i), y = lt_vf_loadu(d[1] + i), z = lt_vf_loadu(d[2] + i);
        rgb_v L;
        if (map->equi) {
            L = equi_bilinear(map, lf, x, y, z);
        } else {
            octa(x, y, z, &u, &v);
            L = bilinear(map, lf, map->off[0], map->n[0], u, v);
        }
        lt_vf_storeu(out[0] + i, finite_pos(L.r));
        lt_vf_storeu(out[1] + i, finite_pos(L.g));
        lt_vf_storeu(out[2] + i, finite_pos(L.b));
    }
}

void LT_SIMD_FN(lt_si_background_k)(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3])
{
    switch (lclass(map->fmt)) {
    case 0: background_dirs(map, LT_LFMT_F32, n, d, out); break;
    case 1: background_dirs(map, LT_LFMT_F16, n, d, out); break;
    default: background_dirs(map, LT_LFMT_RGB9E5, n, d, out); break;
    }
}

/* Background spans (docs/render.md, "The background's spans"). Along a row the ray direction is
 * linear in x, so the equirect (u, v) is smooth there: it is computed exactly (equi_uv) at knots
 * every SPAN pixels and lerped between them, which takes the two atan2 and the sqrt off 7 pixels
 * of 8. A span is lerped only where a bound on the lerp's error (the second derivatives of the
 * azimuth and polar angle along a straight line of directions, bounded from the two knots) is
 * within SPAN_TOL texels of the source in u and in v; elsewhere (near the poles, where the
 * azimuth turns fast, or on rays that are not finite) its pixels take the exact path. Knot
 * pixels get the exact bits; u wraps across the seam. */
#define SPAN 8
#define SPAN_MAX 32 /* spans per row: rows up to 256 pixels, more than the largest tile */
#define SPAN_TOL (1.0f / 128.0f)

typedef struct {
    float u[SPAN_MAX + 2 * LT_W], v[SPAN_MAX + 2 * LT_W];
    float du[SPAN_MAX + LT_W], dv[SPAN_MAX + LT_W];
    int32_t lerp[SPAN_MAX + LT_W];
} row_knots;

/* The bound for the spans between knots A and B (directions, not unit), per lane: all ones where
 * the span may be lerped. */
static inline lt_vi span_ok(const lt_vf A[3], const lt_vf B[3], lt_vf wt, lt_vf ht)
{
    const lt_vf zero = lt_vf_zero(), h = lt_vf_set1(0.5f);
    lt_vf cx = lt_vf_sub(B[0], A[0]), cy = lt_vf_sub(B[1], A[1]), cz = lt_vf_sub(B[2], A[2]);
    lt_vf c2 = lt_vf_fma(cx, cx, lt_vf_mul(cz, cz)), c3 = lt_vf_fma(cy, cy, c2);
    lt_vf pa2 = lt_vf_fma(A[0], A[0], lt_vf_mul(A[2], A[2])), pb2 = lt_vf_fma(B[0], B[0], lt_vf_mul(B[2], B[2]));
    lt_vf la = lt_vf_sqrt(lt_vf_fma(A[1], A[1], pa2)), lb = lt_vf_sqrt(lt_vf_fma(B[1], B[1], pb2));
    /* the least distance from the y axis (pmin) and from the origin (dmin) along the chord */
    lt_vf pmin = lt_vf_sub(lt_vf_sqrt(lt_vf_min(pa2, pb2)), lt_vf_mul(h, lt_vf_sqrt(c2)));
    lt_vf dmin = lt_vf_sub(lt_vf_min(la, lb), lt_vf_mul(h, lt_vf_sqrt(c3)));
    lt_vi pos = lt_vi_and(lt_vf_gt(pmin, zero), lt_vf_gt(dmin, zero));
    pmin = lt_vf_select(pos, pmin, lt_vf_set1(1.0f));
    dmin = lt_vf_select(pos, dmin, lt_vf_set1(1.0f));
    lt_vf ymax = lt_vf_max(lt_vf_abs(A[1]), lt_vf_abs(B[1]));
    lt_vf eu = lt_vf_div(lt_vf_mul(wt, c2), lt_vf_mul(lt_vf_set1(4.0f), lt_vf_mul(pmin, pmin))); /* azimuth */
    lt_vf ev = lt_vf_mul(lt_vf_div(lt_vf_mul(ht, c3), lt_vf_mul(lt_vf_set1(8.0f), lt_vf_mul(dmin, dmin))),
                         lt_vf_add(lt_vf_div(ymax, pmin), lt_vf_set1(2.0f))); /* polar angle */
    lt_vf tol = lt_vf_set1(SPAN_TOL);
    /* NaN fails every comparison, so a span of non-finite rays takes the exact path */
    return lt_vi_and(pos, lt_vi_and(lt_vf_lt(eu, tol), lt_vf_lt(ev, tol)));
}

/* The ray directions at knots j .. j + LT_W - 1 of the row: frame pixels x0 + SPAN j, ... */
static inline void knot_dirs(int x0, int j, const lt_vf b[3], const lt_vf st[3], lt_vf d[3])
{
    lt_vi px = lt_vi_add(lt_vi_mullo(lt_vi_iota(), lt_vi_set1(SPAN)), lt_vi_set1(x0 + SPAN * j));
    lt_vf fx = lt_vf_add(lt_vi_to_vf(px), lt_vf_set1(0.5f));
    for (int c = 0; c < 3; c++) d[c] = lt_vf_fma(fx, st[c], b[c]);
}

/* The knots of the row (j = 0..ns), and each span's deltas and verdict. b: the row's base
 * direction, st: the step per pixel. */
static void row_knots_make(row_knots *k, int x0, int ns, const lt_vf b[3], const lt_vf st[3], lt_vf wt, lt_vf ht)
{
    int j = 0;
    for (; j <= ns; j += LT_W) {
        lt_vf d[3], u, v;
        knot_dirs(x0, j, b, st, d);
        equi_uv(d[0], d[1], d[2], &u, &v);
        lt_vf_storeu(k->u + j, u);
        lt_vf_storeu(k->v + j, v);
    }
    /* the lanes past knot ns that the spans' loads below read: defined, and never used */
    lt_vf_storeu(k->u + j, lt_vf_zero());
    lt_vf_storeu(k->v + j, lt_vf_zero());
    const lt_vf half = lt_vf_set1(0.5f), one = lt_vf_set1(1.0f);
    for (j = 0; j < ns; j += LT_W) {
        lt_vf A[3], B[3];
        knot_dirs(x0, j, b, st, A);
        knot_dirs(x0, j + 1, b, st, B);
        lt_vf du = lt_vf_sub(lt_vf_loadu(k->u + j + 1), lt_vf_loadu(k->u + j)); /* across the seam: the short way */
        du = lt_vf_select(lt_vf_gt(du, half), lt_vf_sub(du, one), lt_vf_select(lt_vf_lt(du, lt_vf_neg(half)), lt_vf_add(du, one), du));
        lt_vf_storeu(k->du + j, du);
        lt_vf_storeu(k->dv + j, lt_vf_sub(lt_vf_loadu(k->v + j + 1), lt_vf_loadu(k->v + j)));
        lt_vi_storeu(k->lerp + j, span_ok(A, B, wt, ht));
    }
}

/* Background over a rectangle of the framebuffer: chunks of LT_W pixels of a row, skipped when
 * every pixel is covered; ray directions made in registers (d = base_y + (x + 1/2) step); only the
 * uncovered lanes are written. Returns the number of pixels written. */
LT_FETCH int tile_background(const lt_si_lmap *map, const int lf, const lt_tile_bg *r)
{
    int written = 0;
    const int ns = (r->x1 - r->x0 + SPAN - 1) / SPAN;
    const int spans = map->equi && ns <= SPAN_MAX && !r->exact;
    const lt_vf wt = lt_vf_set1((float)map->equi_w * 0.159154943f), ht = lt_vf_set1((float)map->equi_h * 0.318309886f);
    row_knots k;
    const lt_vi none = lt_vi_set1((int32_t)0xffffffff);
    const lt_vf sx = lt_vf_set1(r->step[0]), sy = lt_vf_set1(r->step[1]), sz = lt_vf_set1(r->step[2]);
    float tr[LT_W], tg[LT_W], tb[LT_W];
    int32_t tm[LT_W];
    for (int y = r->y0; y < r->y1; y++) {
        /* the row, indexed by frame x */
        const int32_t *drow = (const int32_t *)r->draw + (size_t)(y - r->y0) * r->stride - r->x0;
        float *frow = r->rgba + ((size_t)(y - r->y0) * r->stride - (size_t)r->x0) * 4;
        float fy = (float)y + 0.5f;
        lt_vf bx = lt_vf_set1(r->base[0] + fy * r->ystep[0]);
        lt_vf by = lt_vf_set1(r->base[1] + fy * r->ystep[1]);
        lt_vf bz = lt_vf_set1(r->base[2] + fy * r->ystep[2]);
        int knots = 0; /* made on the row's first background chunk */
        for (int x = r->x0; x < r->x1; x += LT_W) {
            int left = r->x1 - x;
            lt_vi lane = lt_vi_lt(lt_vi_iota(), lt_vi_set1(left < LT_W ? left : LT_W));
            lt_vi d = lt_vi_load_mask(drow + x, lane);
            lt_vi bg = lt_vi_and(lane, lt_vi_eq(d, none));
            if (!lt_vi_any(bg)) continue;
            lt_vf fx = lt_vf_add(lt_vi_to_vf(lt_vi_add(lt_vi_iota(), lt_vi_set1(x))), lt_vf_set1(0.5f));
            lt_vf u, v, dx = lt_vf_fma(fx, sx, bx), dy = lt_vf_fma(fx, sy, by), dz = lt_vf_fma(fx, sz, bz);
            rgb_v L;
            const int j = (x - r->x0) / SPAN;
            if (spans && !knots) {
                const lt_vf b3[3] = {bx, by, bz}, s3[3] = {sx, sy, sz};
                row_knots_make(&k, r->x0, ns, b3, s3, wt, ht);
                knots = 1;
            }
            if (spans && k.lerp[j]) {
                lt_vf t = lt_vf_mul(lt_vf_add(lt_vf_iota(), lt_vf_set1((float)(x - r->x0 - SPAN * j))),
                                    lt_vf_set1(1.0f / SPAN));
                u = lt_vf_fma(t, lt_vf_set1(k.du[j]), lt_vf_set1(k.u[j]));
                u = lt_vf_sub(u, lt_vf_floor(u)); /* the seam */
                v = lt_vf_fma(t, lt_vf_set1(k.dv[j]), lt_vf_set1(k.v[j]));
                L = equi_fetch(map, lf, u, v);
            } else if (map->equi) {
                L = equi_bilinear(map, lf, dx, dy, dz);
            } else {
                octa(dx, dy, dz, &u, &v);
                L = bilinear(map, lf, map->off[0], map->n[0], u, v);
            }
            if (lt_vi_all(bg)) { /* the common case: LT_W background pixels in a row */
                rgb_v c = {finite_pos(L.r), finite_pos(L.g), finite_pos(L.b)};
                store_rgba_row(frow + (size_t)x * 4, c);
                written += LT_W;
                continue;
            }
            lt_vf_storeu(tr, finite_pos(L.r));
            lt_vf_storeu(tg, finite_pos(L.g));
            lt_vf_storeu(tb, finite_pos(L.b));
            lt_vi_storeu(tm, bg);
            for (int i = 0; i < LT_W; i++) {
                if (!tm[i]) continue;
                float *px = frow + (size_t)(x + i) * 4;
                px[0] = tr[i];
                px[1] = tg[i];
                px[2] = tb[i];
                px[3] = 1.0f;
                written++;
            }
        }
    }
    return written;
}

int LT_SIMD_FN(lt_tile_background_k)(const lt_si_lmap *map, const lt_tile_bg *r)
{
    switch (lclass(map->fmt)) {
    case 0: return tile_background(map, LT_LFMT_F32, r);
    case 1: return tile_background(map, LT_LFMT_F16, r);
    default: return tile_background(map, LT_LFMT_RGB9E5, r);
    }
}
