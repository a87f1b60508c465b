/* fixedpoint/rsqrt.nofp.c: scalar integer rsqrt / rcp / sqrt / normalize / octahedral map.
 * Compiled with -mgeneral-regs-only where supported: no float can appear here. */
#include "fixedpoint/rsqrt.h"

int32_t lt_fx_rsqrt_q16(uint32_t x)
{
    if (x == 0) return INT32_MAX;
    int k = lt_fx_clz32(x) & ~1;
    uint32_t r = (uint32_t)lt_fx_rsqrt_m(x << k);
    int sh = 22 - k / 2; /* 7..22 */
    return (int32_t)((r + (1u << (sh - 1))) >> sh);
}

int32_t lt_fx_rcp_q16(int32_t x)
{
    if (x == 0) return INT32_MAX;
    uint32_t ax = lt_fx_abs(x);
    int k = lt_fx_clz32(ax);
    if (k == 31) return x < 0 ? -INT32_MAX : INT32_MAX; /* 1/2^-16 = 65536 does not fit */
    uint32_t r = (uint32_t)lt_fx_rcp_m(ax << k);
    if (k < 30) {
        int sh = 30 - k;
        r = (r + (1u << (sh - 1))) >> sh;
    }
    return x < 0 ? -(int32_t)r : (int32_t)r;
}

uint32_t lt_fx_isqrt32(uint32_t x)
{
    uint32_t r = 0, bit = 1u << 30, v = x;
    while (bit > v) bit >>= 2;
    while (bit) {
        if (v >= r + bit) {
            v -= r + bit;
            r = (r >> 1) + bit;
        } else {
            r >>= 1;
        }
        bit >>= 2;
    }
    /* r = floor(sqrt(x)), v = x - r^2; round: sqrt(x) >= r + 1/2 iff x - r^2 > r */
    return r + (v > r);
}

int32_t lt_fx_sqrt_unit(int32_t x)
{
    if (x <= 0) return 0;
    if (x >= LT_FX_ONE) return LT_FX_ONE;
    return (int32_t)lt_fx_isqrt32((uint32_t)x << 16);
}

void lt_fx_normalize3(const int32_t v[3], int32_t out[3])
{
    uint32_t a = lt_fx_abs(v[0]);
    if (lt_fx_abs(v[1]) > a) a = lt_fx_abs(v[1]);
    if (lt_fx_abs(v[2]) > a) a = lt_fx_abs(v[2]);
    if (a == 0) {
        out[0] = out[1] = out[2] = 0;
        return;
    }
    int s = (31 - lt_fx_clz32(a)) - 15; /* -15..16 */
    int32_t c[3];
    uint32_t L = 0;
    for (int i = 0; i < 3; i++) {
        int32_t t;
        if (s > 0) t = lt_fx_clamp(lt_fx_sra(lt_fx_sra(v[i], s - 1) + 1, 1), -65535, 65535); /* round half up */
        else t = (int32_t)((uint32_t)v[i] << -s);
        c[i] = t;
        uint32_t at = lt_fx_abs(t);
        L += (at * at) >> 2;
    }
    int k = L < (1u << 30);
    uint32_t r = (uint32_t)lt_fx_rsqrt_m(k ? L << 2 : L);
    uint32_t rh = r >> 16, rl = r & 0xffffu;
    for (int i = 0; i < 3; i++) {
        uint32_t ac = lt_fx_abs(c[i]);
        uint32_t p = ac * rh + ((ac * rl) >> 16); /* floor(|c| r / 2^16) */
        uint32_t q = ((p >> (15 - k)) + 1u) >> 1;
        out[i] = c[i] < 0 ? -(int32_t)q : (int32_t)q;
    }
}

static int32_t octa_ratio(uint32_t c, int k, uint32_t r15)
{
    uint32_t xm = c << k;
    uint32_t x16 = (xm >> 16) + ((xm >> 15) & 1u);
    uint32_t a = (x16 * r15 + 0x4000u) >> 15;
    return a > (uint32_t)LT_FX_ONE ? LT_FX_ONE : (int32_t)a;
}

void lt_fx_octa_uv(const int32_t d[3], int32_t *u, int32_t *v)
{
    uint32_t ax = lt_fx_abs(d[0]), ay = lt_fx_abs(d[1]), az = lt_fx_abs(d[2]);
    uint32_t s = ax + ay + az;
    if (s == 0) {
        *u = *v = LT_FX_HALF;
        return;
    }
    int k = lt_fx_clz32(s);
    uint32_t r = (uint32_t)lt_fx_rcp_m(s << k);
    uint32_t r15 = (r + 0x4000u) >> 15;
    int32_t a = octa_ratio(ax, k, r15), b = octa_ratio(az, k, r15);
    if (d[1] < 0) {
        int32_t ta = LT_FX_ONE - b, tb = LT_FX_ONE - a;
        a = ta;
        b = tb;
    }
    if (d[0] < 0) a = -a;
    if (d[2] < 0) b = -b;
    *u = (a + LT_FX_ONE + 1) >> 1;
    *v = (b + LT_FX_ONE + 1) >> 1;
}
