/* fixedpoint/out_float.c: Q16.16 -> float for the linear float framebuffer (per tile, after the
 * integer shading; float is fine here, this is not a per-pixel shading unit). */
#include "fixedpoint/out.h"

void lt_fx_out_float(const int32_t *q, size_t n, float *out)
{
    for (size_t i = 0; i < n; i++) out[i] = (float)q[i] * (1.0f / 65536.0f); /* exact below 2^24 */
}
