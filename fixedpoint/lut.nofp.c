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
