/* io/png.c: PNG writing, and the one stb_image_write implementation in lutra. */
#include "io/png.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include <zlib.h>

#include "io/atomic.h"
#include "platform/mem.h"

#ifndef LT_IO_PNG_ZLIB_LEVEL
#define LT_IO_PNG_ZLIB_LEVEL 2
#endif

/* stb's PNG writer with zlib's deflate instead of stb's own: at level 2, 2.8x fewer instructions
 * and 14 % fewer bytes on the chart (docs/outputs.md has the sweep); stb's quality is unused */
static unsigned char *zlib_compress(unsigned char *data, int len, int *out_len, int quality);
#define STBIW_ZLIB_COMPRESS zlib_compress

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#define STBIW_MALLOC(sz) lt_malloc(sz)
#define STBIW_REALLOC(p, newsz) lt_realloc(p, newsz)
#define STBIW_FREE(p) lt_free(p)
#include "io/stb_begin.h"
#include <stb/stb_image_write.h>
#include "io/stb_end.h"

static unsigned char *zlib_compress(unsigned char *data, int len, int *out_len, int quality)
{
    (void)quality;
    if (len < 0) return NULL;
    uLongf n = compressBound((uLong)len);
    unsigned char *out = lt_malloc((size_t)n);
    if (!out) return NULL;
    if (compress2(out, &n, data, (uLong)len, LT_IO_PNG_ZLIB_LEVEL) != Z_OK || n > (uLongf)0x7fffffff) {
        lt_free(out);
        return NULL;
    }
    *out_len = (int)n;
    return out;
}

typedef struct {
    FILE *f;
    int bad;
} sink;

static void put(void *ctx, void *data, int size)
{
    sink *s = ctx;
    if (size > 0 && fwrite(data, 1, (size_t)size, s->f) != (size_t)size) s->bad = 1;
}

int lt_io_write_png_rgba8(const char *path, int w, int h, const uint8_t *rgba, size_t stride, char *err, size_t errn)
{
    if (w <= 0 || h <= 0 || w > 65536 || h > 65536) {
        snprintf(err, errn, "%s: bad PNG size %dx%d", path, w, h);
        return -1;
    }
    if (!stride) stride = 4 * (size_t)w;
    lt_io_atomic a;
    if (lt_io_atomic_open(&a, path, err, errn) != 0) return -1;
    sink s = {a.f, 0};
    /* the "up" filter on every row, instead of stb's default (each row tried with all five
     * filters): on chart 1280x720 at stb's quality 4, 55.8 ms and 450 KB against 91.6 ms and
     * 442 KB (docs/outputs.md has the whole sweep) */
    stbi_write_force_png_filter = 2;
    stbi_write_png_compression_level = 4;
    int ok = stbi_write_png_to_func(put, &s, w, h, 4, rgba, (int)stride);
    if (!ok || s.bad) {
        snprintf(err, errn, "%s: PNG write failed: %s", path, s.bad ? strerror(errno) : "encoder error");
        lt_io_atomic_abort(&a);
        return -1;
    }
    return lt_io_atomic_commit(&a, err, errn);
}
