/* tables/lmap_fmt.c: the L-map storage formats. */
#include <math.h>
#include <string.h>

#include "tables/env_half.h"
#include "tables/lmap.h"

static const char *const names[LT_LFMT_COUNT] = {"f32", "f16", "rgb9e5", "rgbe8"};

const char *lt_lfmt_name(lt_lfmt f) { return (unsigned)f < LT_LFMT_COUNT ? names[f] : "?"; }

int lt_lfmt_parse(const char *name)
{
    for (int i = 0; i < LT_LFMT_COUNT; i++)
        if (name && strcmp(name, names[i]) == 0) return i;
    return -1;
}

size_t lt_lfmt_bytes(lt_lfmt f)
{
    switch (f) {
    case LT_LFMT_F32: return 12;
    case LT_LFMT_F16: return 6;
    default: return 4;
    }
}

static float clamp0(float x) { return x > 0 ? x : 0.0f; } /* also NaN -> 0 */

/* GL_EXT_texture_shared_exponent: 9-bit mantissas, 5-bit exponent, bias 15. Rounds to nearest. */
uint32_t lt_rgb9e5_encode(const float rgb[3])
{
    float c[3];
    for (int i = 0; i < 3; i++) {
        c[i] = clamp0(rgb[i]);
        if (c[i] > LT_RGB9E5_MAX) c[i] = LT_RGB9E5_MAX;
    }
    float mx = c[0] > c[1] ? c[0] : c[1];
    if (c[2] > mx) mx = c[2];
    if (mx < 1.52587890625e-5f * 0.5f / 512.0f) return 0; /* below half the smallest step */
    int e;
    frexpf(mx, &e);                /* mx = m 2^e, m in [0.5, 1) */
    int es = e < -15 ? -15 : e;    /* shared exponent (unbiased), E in [0, 31] */
    if (es > 16) es = 16;
    float scale = ldexpf(1.0f, 9 - es);
    int mm = (int)floorf(mx * scale + 0.5f);
    if (mm == 512) { es++; scale *= 0.5f; }
    if (es > 16) { es = 16; scale = ldexpf(1.0f, 9 - es); }
    uint32_t q[3];
    for (int i = 0; i < 3; i++) {
        int v = (int)floorf(c[i] * scale + 0.5f);
        q[i] = (uint32_t)(v > 511 ? 511 : v < 0 ? 0 : v);
    }
    return q[0] | (q[1] << 9) | (q[2] << 18) | ((uint32_t)(es + 15) << 27);
}

void lt_rgb9e5_decode(uint32_t v, float rgb[3])
{
    float scale = ldexpf(1.0f, (int)(v >> 27) - 15 - 9);
    rgb[0] = (float)(v & 511u) * scale;
    rgb[1] = (float)((v >> 9) & 511u) * scale;
    rgb[2] = (float)((v >> 18) & 511u) * scale;
}

/* Ward's RGBE with rounding: value = m * 2^(E - 136), m in 0..255; E = 0 is black. */
void lt_rgbe8_encode(const float rgb[3], uint8_t out[4])
{
    float c[3] = {clamp0(rgb[0]), clamp0(rgb[1]), clamp0(rgb[2])};
    for (int i = 0; i < 3; i++) if (c[i] > 3.0e38f) c[i] = 3.0e38f;
    float mx = c[0] > c[1] ? c[0] : c[1];
    if (c[2] > mx) mx = c[2];
    int e;
    frexpf(mx, &e);
    if (mx < 1e-38f || e < -127) {
        out[0] = out[1] = out[2] = out[3] = 0;
        return;
    }
    float scale = ldexpf(1.0f, 8 - e);
    if ((int)floorf(mx * scale + 0.5f) > 255) { e++; scale *= 0.5f; }
    if (e > 127) e = 127;
    for (int i = 0; i < 3; i++) {
        int v = (int)floorf(c[i] * scale + 0.5f);
        out[i] = (uint8_t)(v > 255 ? 255 : v);
    }
    out[3] = (uint8_t)(e + 128);
}

void lt_rgbe8_decode(const uint8_t in[4], float rgb[3])
{
    if (!in[3]) { rgb[0] = rgb[1] = rgb[2] = 0; return; }
    float scale = ldexpf(1.0f, (int)in[3] - 136);
    for (int i = 0; i < 3; i++) rgb[i] = (float)in[i] * scale;
}

void lt_lfmt_encode(lt_lfmt f, const float rgb[3], void *texel)
{
    switch (f) {
    case LT_LFMT_F32: {
        float c[3] = {clamp0(rgb[0]), clamp0(rgb[1]), clamp0(rgb[2])};
        memcpy(texel, c, 12);
        break;
    }
    case LT_LFMT_F16: {
        uint16_t h[3];
        for (int i = 0; i < 3; i++) h[i] = lt_half_from_float(clamp0(rgb[i]));
        memcpy(texel, h, 6);
        break;
    }
    case LT_LFMT_RGB9E5: {
        uint32_t v = lt_rgb9e5_encode(rgb);
        memcpy(texel, &v, 4);
        break;
    }
    default: lt_rgbe8_encode(rgb, texel); break;
    }
}

void lt_lfmt_decode(lt_lfmt f, const void *texel, float rgb[3])
{
    switch (f) {
    case LT_LFMT_F32: memcpy(rgb, texel, 12); break;
    case LT_LFMT_F16: {
        uint16_t h[3];
        memcpy(h, texel, 6);
        for (int i = 0; i < 3; i++) rgb[i] = lt_half_to_float(h[i]);
        break;
    }
    case LT_LFMT_RGB9E5: {
        uint32_t v;
        memcpy(&v, texel, 4);
        lt_rgb9e5_decode(v, rgb);
        break;
    }
    default: lt_rgbe8_decode(texel, rgb); break;
    }
}
