/* io/tonemap.c: tone-mapped 8-bit images and PNGs (io/tonemap.h). */
#include "io/tonemap.h"

#include <stdio.h>

#include "io/png.h"
#include "platform/mem.h"

void lt_tonemap_rgba_to_srgb8(const float *rgba, int w, int h, size_t stride, double exposure, uint8_t *out,
                              size_t out_stride)
{
    if (!stride) stride = 16 * (size_t)w;
    if (!out_stride) out_stride = 4 * (size_t)w;
    lt_tonemap_lut t;
    lt_tonemap_lut_make(&t, exposure);
    for (int y = 0; y < h; y++) {
        const float *src = (const float *)((const unsigned char *)rgba + (size_t)y * stride);
        uint8_t *dst = out + (size_t)y * out_stride;
        for (int x = 0; x < w; x++) {
            for (int k = 0; k < 3; k++) dst[4 * x + k] = lt_tonemap_lut_apply(&t, src[4 * x + k]);
            dst[4 * x + 3] = 255;
        }
    }
}

int lt_tonemap_write_png(const char *path, const float *rgba, int w, int h, size_t stride, double exposure,
                         char *err, size_t errn)
{
    size_t n;
    if (w <= 0 || h <= 0 || lt_size_mul((size_t)w * 4, (size_t)h, &n) != 0) {
        snprintf(err, errn, "%s: bad image size %dx%d", path, w, h);
        return -1;
    }
    uint8_t *px = lt_malloc(n);
    if (!px) {
        snprintf(err, errn, "%s: out of memory for a %dx%d PNG", path, w, h);
        return -1;
    }
    lt_tonemap_rgba_to_srgb8(rgba, w, h, stride, exposure, px, 0);
    int rc = lt_io_write_png_rgba8(path, w, h, px, 0, err, errn);
    lt_free(px);
    return rc;
}
