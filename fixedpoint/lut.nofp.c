/* fixedpoint/lut.nofp.c: the scalar multilinear unorm16 fetch (float-free by construction:
 * compiled with -mgeneral-regs-only where supported). */
#include "fixedpoint/lut.h"

int32_t lt_fx_lut_fetch(const lt_fx_lut *t, const int32_t *c)
{
    int nd = t->ndims;
    int32_t base = 0, f[LT_FX_LUT_MAX_DIMS], v[1 << LT_FX_LUT_MAX_DIMS];
    for (int d = 0; d < nd; d++) {
        int32_t i;
        lt_fx_lut_axis(c[d], t->res[d], &i, &f[d]);
        base += i * t->stride[d];
    }
    int corners = 1 << nd;
    for (int k = 0; k < corners; k++) {
        int32_t off = base;
        for (int d = 0; d < nd; d++)
            if (k & (1 << d)) off += t->stride[d];
        v[k] = (int32_t)((uint32_t)t->data[off] << 15);
    }
    /* axis d merges corner pairs (k, k + 2^d): after all axes v[0] holds the result */
    for (int d = 0; d < nd; d++) {
        int step = 1 << d;
        for (int k = 0; k < corners; k += 2 * step) v[k] = lt_fx_lerp(v[k], v[k + step], f[d]);
    }
    return lt_fx_lut_finish(v[0]);
}

int lt_fx_lut_init(lt_fx_lut *t, const uint16_t *data, int ndims, const int32_t *res, const int32_t *stride)
{
    if (ndims < 1 || ndims > LT_FX_LUT_MAX_DIMS) return -1;
    uint32_t dense = 1, last = 0;
    for (int d = 0; d < ndims; d++) {
        if (res[d] < 2 || res[d] > 32767) return -1;
        uint32_t st = stride ? (uint32_t)stride[d] : dense;
        uint32_t span = (uint32_t)(res[d] - 1);
        if (st != 0 && span > (0x7fffffffu - last) / st) return -1;
        last += span * st;
        if (!stride) {
            if (dense > 0x7fffffffu / (uint32_t)res[d]) return -1;
            dense *= (uint32_t)res[d];
        }
        t->res[d] = res[d];
        t->stride[d] = (int32_t)st;
    }
    for (int d = ndims; d < LT_FX_LUT_MAX_DIMS; d++) t->res[d] = 2, t->stride[d] = 0;
    t->data = data;
    t->ndims = ndims;
    t->count = (int32_t)last + 1;
    t->last = data[last];
    return 0;
}
