/* io/hdr.c: Radiance RGBE (.hdr) through stb_image, and the one stb_image implementation in
 * lutra. stb converts RGBE to float exactly (ldexp of the mantissa bytes), so the ZIP/PIZ half
 * EXRs converted from the same .hdr match it bit for bit. */
#include <stdio.h>
#include <string.h>

#define STBI_ONLY_HDR
#define STBI_ONLY_PNG /* tests and `lutra dump convert` read back the PNGs lutra writes */
#define STB_IMAGE_IMPLEMENTATION
#define STBI_MALLOC(sz) lt_malloc(sz)
#define STBI_REALLOC(p, newsz) lt_realloc(p, newsz)
#define STBI_FREE(p) lt_free(p)
#include "platform/mem.h"
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-prototypes"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wstrict-prototypes"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "io/image.h"

int lt_io_load_hdr(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn)
{
    memset(img, 0, sizeof *img);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errn, "%s: cannot open", path);
        return -1;
    }
    int w = 0, h = 0, n = 0;
    float *px = stbi_loadf_from_file(f, &w, &h, &n, 3);
    fclose(f);
    if (!px) {
        snprintf(err, errn, "%s: Radiance .hdr decode failed: %s", path, stbi_failure_reason());
        return -1;
    }
    if (lt_image_alloc(img, w, h) != 0) {
        snprintf(err, errn, "%s: image %dx%d too large", path, w, h);
        stbi_image_free(px);
        return -1;
    }
    memcpy(img->rgb, px, (size_t)w * (size_t)h * 3 * sizeof(float));
    stbi_image_free(px);
    if (info) {
        memset(info, 0, sizeof *info);
        strcpy(info->format, "hdr");
        strcpy(info->decoder, "stb_image");
        strcpy(info->compression, "rle");
        strcpy(info->level_mode, "single");
        strcpy(info->channels, "R:rgbe G:rgbe B:rgbe");
        info->w = w;
        info->h = h;
        info->nchannels = 3;
        info->levels = 1;
        info->parts = 1;
        lt_image_sanitize(img, &info->san);
    } else {
        lt_image_sanitize(img, NULL);
    }
    return 0;
}
