/* fixedpoint/hdr_encode.c: RGBM16 encode, at bake time (float allowed here; the decode and the
 * fetch are integer-only). */
#include "fixedpoint/hdr.h"

#include <math.h>

static double clampc(float x)
{
    double d = (double)x;
    if (!(d > 0.0)) return 0.0; /* negative, -0 and NaN */
    return d > 32767.5 ? 32767.5 : d;
}

void lt_fx_rgbm16_encode(const float rgb[3], uint16_t out[4])
{
    double c[3] = {clampc(rgb[0]), clampc(rgb[1]), clampc(rgb[2])};
    double mx = c[0] > c[1] ? c[0] : c[1];
    if (c[2] > mx) mx = c[2];
    int s = 0;
    while (s < 15 && floor(ldexp(mx, 16 - s) + 0.5) > 65535.0) s++;
    for (int i = 0; i < 3; i++) {
        double q = floor(ldexp(c[i], 16 - s) + 0.5);
        out[i] = (uint16_t)(q > 65535.0 ? 65535.0 : q);
    }
    out[3] = (uint16_t)(1u << s);
}

void lt_fx_rgbm16_encode_n(const float *rgb, size_t n, uint16_t *out)
{
    for (size_t i = 0; i < n; i++) lt_fx_rgbm16_encode(rgb + 3 * i, out + 4 * i);
}
