/* io/hdr.c: Radiance RGBE (.hdr) through stb_image, and the one stb_image implementation in
 * lutra. stb converts RGBE to float exactly (ldexp of the mantissa bytes), so the ZIP/PIZ half
 * EXRs converted from the same .hdr match it bit for bit. */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define STBI_ONLY_HDR
#define STBI_ONLY_PNG /* tests and `lutra dump convert` read back the PNGs lutra writes */
#define STB_IMAGE_IMPLEMENTATION
#define STBI_MALLOC(sz) lt_malloc(sz)
#define STBI_REALLOC(p, newsz) lt_realloc(p, newsz)
#define STBI_FREE(p) lt_free(p)
#include "platform/mem.h"
#include "io/stb_begin.h"
#include <stb/stb_image.h>
#include "io/stb_end.h"

#include "io/file.h"
#include "io/image.h"
#include "io/file.h"

/* stb_image 2.x loops forever on an RLE count byte of 0 (truncated or corrupt files give one), so
 * the file is read into memory and its structure walked first, exactly as stbi__hdr_load will read
 * it; stb then decodes only files that are complete and well formed. Returns 0, or -1 with why. */
static int validate(const unsigned char *b, size_t n, int *pw, int *ph, char *why, size_t whyn)
{
    size_t o = 0;
    char line[1100];
    int lineno = 0, fmt_ok = 0;
    for (;;) { /* header lines up to the empty one */
        size_t k = 0;
        while (o < n && b[o] != '\n' && b[o] != 0 && k < sizeof line - 1) line[k++] = (char)b[o++];
        if (o >= n) { snprintf(why, whyn, "truncated in the header (line %d)", lineno + 1); return -1; }
        /* stb ends the header at a line that starts with NUL, where this reading would go on: the
         * two would disagree on where the pixels start (a fuzzed file then looped in stb) */
        if (b[o] == 0) { snprintf(why, whyn, "NUL byte in header line %d (byte %zu)", lineno + 1, o); return -1; }
        if (b[o] != '\n') { snprintf(why, whyn, "header line %d longer than %zu bytes", lineno + 1, sizeof line - 1); return -1; }
        o++;
        line[k] = 0;
        if (lineno == 0 && strcmp(line, "#?RADIANCE") != 0 && strcmp(line, "#?RGBE") != 0) {
            snprintf(why, whyn, "first line is not #?RADIANCE or #?RGBE");
            return -1;
        }
        if (strcmp(line, "FORMAT=32-bit_rle_rgbe") == 0) fmt_ok = 1;
        if (k == 0) break;
        lineno++;
    }
    if (!fmt_ok) { snprintf(why, whyn, "no FORMAT=32-bit_rle_rgbe line (only RGBE is read, not XYZE)"); return -1; }
    size_t k = 0;
    while (o < n && b[o] != '\n' && k < sizeof line - 1) line[k++] = (char)b[o++];
    if (o >= n) { snprintf(why, whyn, "truncated at the resolution line (byte %zu)", o); return -1; }
    o++;
    line[k] = 0;
    int h = 0, w = 0;
    char tail;
    if (sscanf(line, "-Y %d +X %d%c", &h, &w, &tail) != 2) {
        snprintf(why, whyn, "resolution line '%.60s' is not '-Y H +X W' (other orientations are not read)", line);
        return -1;
    }
    if (w < 1 || h < 1 || w > LT_IMAGE_MAX_DIM || h > LT_IMAGE_MAX_DIM || (uint64_t)w * (uint64_t)h > LT_IMAGE_MAX_PIXELS) {
        snprintf(why, whyn, "size %dx%d is empty or larger than lutra accepts", w, h);
        return -1;
    }
    *pw = w;
    *ph = h;
    uint64_t flat_need = (uint64_t)w * (uint64_t)h * 4;
    if (w < 8 || w >= 32768) {
        if (n - o < flat_need) { snprintf(why, whyn, "truncated: %zu pixel bytes, %llu needed", n - o, (unsigned long long)flat_need); return -1; }
        return 0;
    }
    for (int j = 0; j < h; j++) {
        if (n - o < 4) { snprintf(why, whyn, "truncated at scanline %d (byte %zu)", j, o); return -1; }
        if (b[o] != 2 || b[o + 1] != 2 || (b[o + 2] & 0x80)) {
            /* not RLE: stb reads the rest of the image flat from here */
            uint64_t need = ((uint64_t)(h - j) * (uint64_t)w) * 4;
            if (n - o < need) { snprintf(why, whyn, "truncated in flat scanline data from scanline %d (byte %zu)", j, o); return -1; }
            return 0;
        }
        int len = (b[o + 2] << 8) | b[o + 3];
        if (len != w) { snprintf(why, whyn, "scanline %d (byte %zu) says width %d, header %d", j, o, len, w); return -1; }
        o += 4;
        for (int c = 0; c < 4; c++) {
            int i = 0;
            while (i < w) {
                if (o >= n) { snprintf(why, whyn, "truncated in scanline %d, channel %d (byte %zu)", j, c, o); return -1; }
                int count = b[o++];
                if (count == 0) { snprintf(why, whyn, "zero run length in scanline %d, channel %d (byte %zu)", j, c, o - 1); return -1; }
                if (count > 128) {
                    count -= 128;
                    if (count > w - i) { snprintf(why, whyn, "run past the end of scanline %d (byte %zu)", j, o - 1); return -1; }
                    if (o >= n) { snprintf(why, whyn, "truncated in scanline %d (byte %zu)", j, o); return -1; }
                    o++;
                } else {
                    if (count > w - i) { snprintf(why, whyn, "literal past the end of scanline %d (byte %zu)", j, o - 1); return -1; }
                    if (n - o < (size_t)count) { snprintf(why, whyn, "truncated in scanline %d (byte %zu)", j, o); return -1; }
                    o += (size_t)count;
                }
                i += count;
            }
        }
    }
    return 0;
}

int lt_io_load_hdr(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn)
{
    memset(img, 0, sizeof *img);
    size_t n;
    unsigned char *buf = lt_io_read_file(path, LT_IO_MAX_HDR_FILE, "Radiance .hdr file", &n, err, errn);
    if (!buf) return -1;
    char why[256];
    int w = 0, h = 0, n3 = 0;
    if (validate(buf, n, &w, &h, why, sizeof why) != 0) {
        lt_free(buf);
        snprintf(err, errn, "%s: not a valid Radiance .hdr: %s", path, why);
        return -1;
    }
    float *px = n <= (size_t)INT32_MAX ? stbi_loadf_from_memory(buf, (int)n, &w, &h, &n3, 3) : NULL;
    lt_free(buf);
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
