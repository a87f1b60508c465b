/* fixedpoint/out.nofp.c: per-tile integer output conversion (float-free). */
#include "fixedpoint/out.h"

static int32_t search(const int32_t *thr, int levels, int32_t y)
{
    int32_t c = 0;
    for (int step = (levels + 1) >> 1; step; step >>= 1)
        if (y >= thr[c + step]) c += step;
    return c;
}

int32_t lt_fx_encode_channel(int32_t y, int bits, int srgb)
{
    y = lt_fx_clamp(y, 0, LT_FX_ONE);
    if (srgb) {
        if (bits == 8) return search(lt_fx_srgb_thr8, 255, y);
        if (bits == 6) return search(lt_fx_srgb_thr6, 63, y);
        if (bits == 5) return search(lt_fx_srgb_thr5, 31, y);
    }
    uint32_t mx = (1u << bits) - 1u; /* round(y * mx / 65536): y * mx < 2^32 for bits <= 16 */
    return (int32_t)(((uint32_t)y * mx + 0x8000u) >> 16);
}

void lt_fx_out_rgba8888(const int32_t *rgb, size_t n, const lt_fx_tone *t, uint8_t *out)
{
    for (size_t i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++)
            out[4 * i + (size_t)c] = (uint8_t)lt_fx_encode_channel(lt_fx_tone_apply(t, rgb[3 * i + (size_t)c]), 8, t->srgb);
        out[4 * i + 3] = 255;
    }
}

void lt_fx_out_rgb565(const int32_t *rgb, size_t n, const lt_fx_tone *t, uint16_t *out)
{
    for (size_t i = 0; i < n; i++) {
        uint32_t r = (uint32_t)lt_fx_encode_channel(lt_fx_tone_apply(t, rgb[3 * i]), 5, t->srgb);
        uint32_t g = (uint32_t)lt_fx_encode_channel(lt_fx_tone_apply(t, rgb[3 * i + 1]), 6, t->srgb);
        uint32_t b = (uint32_t)lt_fx_encode_channel(lt_fx_tone_apply(t, rgb[3 * i + 2]), 5, t->srgb);
        out[i] = (uint16_t)(r << 11 | g << 5 | b);
    }
}
