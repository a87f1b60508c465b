/* fixedpoint/hdr.nofp.c: integer RGB9E5 decode and the scalar RGBM16 bilinear fetch. */
#include "fixedpoint/hdr.h"

void lt_fx_rgb9e5_decode_q16(uint32_t v, int32_t out[3])
{
    int sh = (int)(v >> 27) - 8; /* value * 2^16 = m * 2^(E - 8) */
    for (int i = 0; i < 3; i++) {
        uint32_t m = (v >> (9 * i)) & 511u;
        if (sh >= 0) out[i] = (sh >= 23 && m >= 256u) ? INT32_MAX : (int32_t)(m << sh);
        else out[i] = (int32_t)((m + (1u << (-sh - 1))) >> -sh);
    }
}

static void split(int32_t c, int32_t n, int32_t *i, int32_t *f)
{
    c = lt_fx_clamp(c, 0, (n - 1) << 16);
    int32_t i0 = lt_fx_min(c >> 16, n - 2);
    *i = i0;
    *f = c - (i0 << 16);
}

void lt_fx_hdr_bilinear(const lt_fx_hdrmap *m, int32_t x, int32_t y, int32_t out[3])
{
    int32_t ix, fx, iy, fy;
    split(x, m->w, &ix, &fx);
    split(y, m->h, &iy, &fy);
    const uint16_t *t0 = m->texels + 4 * ((size_t)iy * (size_t)m->stride + (size_t)ix);
    const uint16_t *t1 = t0 + 4 * (size_t)m->stride;
    int32_t a[3], b[3], c[3], d[3];
    lt_fx_rgbm16_decode(t0, a);
    lt_fx_rgbm16_decode(t0 + 4, b);
    lt_fx_rgbm16_decode(t1, c);
    lt_fx_rgbm16_decode(t1 + 4, d);
    for (int k = 0; k < 3; k++) out[k] = lt_fx_lerp(lt_fx_lerp(a[k], b[k], fx), lt_fx_lerp(c[k], d[k], fx), fy);
}
