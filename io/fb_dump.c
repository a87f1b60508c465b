/* io/fb_dump.c: device framebuffer dumps (io/fb_dump.h), their sidecar, and conversion to PNG/EXR.
 * Half conversion is tables/env_half.h (round to nearest even, saturating at 65504); atomic
 * writes are io/atomic.h. */
#include "io/fb_dump.h"
#include "io/file.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/atomic.h"
#include "io/exr_write.h"
#include "io/mesh.h"
#include "io/png.h"
#include "io/tonemap.h"
#include "platform/mem.h"
#include "tables/env_half.h"

#define SIDECAR_MAX 65536

static const struct {
    const char *name;
    int bpp;
    const char *space;
    lt_fb_layout lay;
} fmts[LT_FB_FORMAT_END] = {
    [LT_FB_RGB565] = {"rgb565", 2, "srgb", {{11, 5, 0, 0}, {5, 6, 5, 0}, 0, "RG16"}},
    [LT_FB_RGBA8888] = {"rgba8888", 4, "srgb", {{0, 8, 16, 24}, {8, 8, 8, 8}, 0, "AB24"}},
    [LT_FB_BGRA8888] = {"bgra8888", 4, "srgb", {{16, 8, 0, 24}, {8, 8, 8, 8}, 0, "AR24"}},
    [LT_FB_ARGB8888] = {"argb8888", 4, "srgb", {{8, 16, 24, 0}, {8, 8, 8, 8}, 0, "BA24"}},
    [LT_FB_RGB888] = {"rgb888", 3, "srgb", {{0, 8, 16, 0}, {8, 8, 8, 0}, 0, "BG24"}},
    [LT_FB_BGR888] = {"bgr888", 3, "srgb", {{16, 8, 0, 0}, {8, 8, 8, 0}, 0, "RG24"}},
    [LT_FB_RGBA16F] = {"rgba16f", 8, "linear", {{0, 16, 32, 48}, {16, 16, 16, 16}, 1, "AB4H"}},
};

static int valid(lt_fb_format f) { return f >= LT_FB_RGB565 && f < LT_FB_FORMAT_END; }

lt_fb_format lt_fb_format_parse(const char *name)
{
    for (int f = LT_FB_RGB565; f < LT_FB_FORMAT_END; f++)
        if (name && strcmp(name, fmts[f].name) == 0) return (lt_fb_format)f;
    return (lt_fb_format)0;
}
const char *lt_fb_format_name(lt_fb_format f) { return valid(f) ? fmts[f].name : NULL; }
int lt_fb_format_bpp(lt_fb_format f) { return valid(f) ? fmts[f].bpp : 0; }
const char *lt_fb_colour_space(lt_fb_format f) { return valid(f) ? fmts[f].space : NULL; }
const lt_fb_layout *lt_fb_format_layout(lt_fb_format f) { return valid(f) ? &fmts[f].lay : NULL; }

/* ---- pixels ---- */

static unsigned rnd_div255(unsigned q, unsigned m) { return (q * m + 127u) / 255u; }

uint16_t lt_fb_pack565(uint8_t r8, uint8_t g8, uint8_t b8)
{
    return (uint16_t)(rnd_div255(r8, 31) << 11 | rnd_div255(g8, 63) << 5 | rnd_div255(b8, 31));
}

void lt_fb_unpack565(uint16_t v, uint8_t *r8, uint8_t *g8, uint8_t *b8)
{
    unsigned r = v >> 11, g = (v >> 5) & 63u, b = v & 31u;
    *r8 = (uint8_t)((r * 255u + 15u) / 31u);
    *g8 = (uint8_t)((g * 255u + 31u) / 63u);
    *b8 = (uint8_t)((b * 255u + 15u) / 31u);
}

static void put_word(uint8_t *p, uint64_t v, int bytes)
{
    for (int k = 0; k < bytes; k++) p[k] = (uint8_t)(v >> (8 * k));
}
static uint64_t get_word(const uint8_t *p, int bytes)
{
    uint64_t v = 0;
    for (int k = 0; k < bytes; k++) v |= (uint64_t)p[k] << (8 * k);
    return v;
}

/* The file row that holds image row y. */
static size_t file_row(const lt_fb_info *in, int y) { return (size_t)(in->bottom_up ? in->height - 1 - y : y); }

/* One pixel's word from 8-bit sRGB q (alpha q[3]) for the unorm formats: each channel
 * round(q (2^bits - 1) / 255), so 8-bit channels keep q exactly and rgb565 is lt_fb_pack565. */
static uint64_t pack_unorm(const lt_fb_layout *l, const uint8_t q[4])
{
    uint64_t v = 0;
    for (int c = 0; c < 4; c++)
        if (l->bits[c]) v |= (uint64_t)rnd_div255(q[c], (1u << l->bits[c]) - 1u) << l->shift[c];
    return v;
}

static void encode_rows(lt_fb_format f, const float *rgba, int w, int h, size_t src_stride, double exposure, uint8_t *dst,
                        size_t dst_stride, int bottom_up)
{
    int bpp = lt_fb_format_bpp(f);
    if (!bpp || w <= 0 || h <= 0) return;
    const lt_fb_layout *l = &fmts[f].lay;
    if (!src_stride) src_stride = 16 * (size_t)w;
    if (!dst_stride) dst_stride = (size_t)bpp * (size_t)w;
    lt_fb_info in = {f, w, h, dst_stride, exposure, bottom_up, ""};
    uint8_t *line = l->is_half ? NULL : lt_malloc(4 * (size_t)w);
    for (int y = 0; y < h; y++) {
        const float *s = (const float *)((const unsigned char *)rgba + (size_t)y * src_stride);
        uint8_t *d = dst + file_row(&in, y) * dst_stride;
        size_t used = (size_t)bpp * (size_t)w;
        if (l->is_half) {
            for (int x = 0; x < w; x++) {
                uint64_t v = 0;
                for (int k = 0; k < 4; k++) {
                    float c = s[4 * x + k];
                    v |= (uint64_t)lt_half_from_float(isnan(c) ? 0.0f : c) << l->shift[k];
                }
                put_word(d + (size_t)bpp * (size_t)x, v, bpp);
            }
        } else {
            /* a row at a time into the scratch line, or pixel by pixel when it could not be had */
            if (line) lt_tonemap_rgba_to_srgb8(s, w, 1, 0, exposure, line, 0);
            for (int x = 0; x < w; x++) {
                uint8_t one[4];
                const uint8_t *q = one;
                if (line) q = line + 4 * x;
                else lt_tonemap_rgba_to_srgb8(s + 4 * x, 1, 1, 0, exposure, one, 0);
                put_word(d + (size_t)bpp * (size_t)x, pack_unorm(l, q), bpp);
            }
        }
        if (dst_stride > used) memset(d + used, 0, dst_stride - used);
    }
    lt_free(line);
}

void lt_fb_encode(lt_fb_format f, const float *rgba, int w, int h, size_t src_stride, double exposure, uint8_t *dst,
                  size_t dst_stride)
{
    encode_rows(f, rgba, w, h, src_stride, exposure, dst, dst_stride, 0);
}

/* Channel c of the word as 8 bits (unorm widened by rounding; absent alpha 255). */
static uint8_t unorm8(const lt_fb_layout *l, uint64_t v, int c)
{
    if (!l->bits[c]) return 255;
    unsigned m = (1u << l->bits[c]) - 1u, x = (unsigned)(v >> l->shift[c]) & m;
    return (uint8_t)((x * 255u + m / 2u) / m);
}

void lt_fb_decode_linear(const lt_fb_info *in, const uint8_t *data, float *rgba)
{
    const lt_fb_layout *l = lt_fb_format_layout(in->format);
    if (!l) return;
    int bpp = fmts[in->format].bpp;
    for (int y = 0; y < in->height; y++) {
        const uint8_t *s = data + file_row(in, y) * in->stride;
        float *d = rgba + (size_t)y * 4 * (size_t)in->width;
        for (int x = 0; x < in->width; x++) {
            uint64_t v = get_word(s + (size_t)bpp * (size_t)x, bpp);
            for (int k = 0; k < 4; k++) {
                if (l->is_half) d[4 * x + k] = lt_half_to_float((uint16_t)(v >> l->shift[k]));
                else if (k < 3) d[4 * x + k] = (float)lt_tonemap_srgb_eotf(unorm8(l, v, k) / 255.0);
                else d[4 * x + k] = unorm8(l, v, k) / 255.0f;
            }
        }
    }
}

void lt_fb_decode_srgb8(const lt_fb_info *in, const uint8_t *data, double exposure, uint8_t *rgba8)
{
    const lt_fb_layout *l = lt_fb_format_layout(in->format);
    if (!l) return;
    int bpp = fmts[in->format].bpp;
    for (int y = 0; y < in->height; y++) {
        const uint8_t *s = data + file_row(in, y) * in->stride;
        uint8_t *d = rgba8 + (size_t)y * 4 * (size_t)in->width;
        for (int x = 0; x < in->width; x++) {
            uint64_t v = get_word(s + (size_t)bpp * (size_t)x, bpp);
            for (int k = 0; k < 3; k++)
                d[4 * x + k] = l->is_half ? lt_tonemap_to_srgb8(lt_half_to_float((uint16_t)(v >> l->shift[k])), exposure)
                                          : unorm8(l, v, k);
            d[4 * x + 3] = l->is_half ? 255 : unorm8(l, v, 3);
        }
    }
}

/* ---- files ---- */

static int sidecar_path(const char *path, char *out, size_t n, char *err, size_t errn)
{
    if (snprintf(out, n, "%s.json", path) >= (int)n) {
        snprintf(err, errn, "%s: path too long", path);
        return -1;
    }
    return 0;
}

int lt_fb_dump_write(const char *path, lt_fb_format f, const float *rgba, int w, int h, size_t src_stride,
                     double exposure, size_t dst_stride, char *err, size_t errn)
{
    lt_fb_write_opts o = {f, exposure, dst_stride, 0, NULL};
    return lt_fb_dump_write_opts(path, rgba, w, h, src_stride, &o, err, errn);
}

int lt_fb_dump_write_opts(const char *path, const float *rgba, int w, int h, size_t src_stride,
                          const lt_fb_write_opts *o, char *err, size_t errn)
{
    lt_fb_format f = o->format;
    int bpp = lt_fb_format_bpp(f);
    if (!bpp) {
        snprintf(err, errn, "%s: invalid dump format %d", path, (int)f);
        return -1;
    }
    if (w < 1 || h < 1 || w > LT_FB_MAX_DIM || h > LT_FB_MAX_DIM) {
        snprintf(err, errn, "%s: bad framebuffer size %dx%d", path, w, h);
        return -1;
    }
    if (!isfinite(o->exposure)) {
        snprintf(err, errn, "%s: exposure is not finite", path);
        return -1;
    }
    size_t minstride = (size_t)bpp * (size_t)w, dst_stride = o->stride;
    if (!dst_stride) dst_stride = minstride;
    if (dst_stride < minstride || dst_stride > minstride + 4096) {
        snprintf(err, errn, "%s: stride %zu is outside %zu..%zu", path, dst_stride, minstride, minstride + 4096);
        return -1;
    }
    char side[4200];
    if (sidecar_path(path, side, sizeof side, err, errn) != 0) return -1;
    size_t bytes;
    if (lt_size_mul(dst_stride, (size_t)h, &bytes) != 0) {
        snprintf(err, errn, "%s: dump too large", path);
        return -1;
    }
    uint8_t *buf = lt_malloc(bytes);
    char *js = lt_malloc(SIDECAR_MAX);
    int rc = -1;
    if (!buf || !js) {
        snprintf(err, errn, "%s: out of memory for a %zu-byte dump", path, bytes);
        goto done;
    }
    encode_rows(f, rgba, w, h, src_stride, o->exposure, buf, dst_stride, o->bottom_up);
    lt_fb_info in = {f, w, h, dst_stride, o->exposure, o->bottom_up, ""};
    snprintf(in.version, sizeof in.version, "%s", LT_VERSION);
    int jn = lt_fb_sidecar_format_meta(&in, o->meta, js, SIDECAR_MAX);
    if (jn < 0) snprintf(err, errn, "%s: sidecar too long", path);
    else if (lt_io_atomic_write_file(path, buf, bytes, err, errn) == 0) {
        if (lt_io_atomic_write_file(side, js, (size_t)jn, err, errn) == 0) rc = 0;
        else remove(path); /* a raw without its sidecar cannot be read: leave neither */
    }
done:
    lt_free(buf);
    lt_free(js);
    return rc;
}

int lt_fb_dump_read(const char *path, lt_fb_info *info, uint8_t **data, char *err, size_t errn)
{
    *data = NULL;
    memset(info, 0, sizeof *info);
    char side[4200];
    if (sidecar_path(path, side, sizeof side, err, errn) != 0) return -1;
    FILE *f = fopen(side, "rb");
    if (!f) {
        snprintf(err, errn, "%s: cannot open the sidecar %s: %s", path, side, strerror(errno));
        return -1;
    }
    char *js = lt_malloc(SIDECAR_MAX + 1);
    size_t jn = js ? fread(js, 1, SIDECAR_MAX + 1, f) : 0;
    int bad = !js || ferror(f);
    fclose(f);
    if (bad || jn > SIDECAR_MAX) {
        lt_free(js);
        snprintf(err, errn, "%s: %s", side, bad ? "cannot read" : "larger than 64 KiB: not a lutra sidecar");
        return -1;
    }
    int rc = lt_fb_sidecar_parse(side, js, jn, info, err, errn);
    lt_free(js);
    if (rc != 0) return -1;
    size_t n;
    size_t want = info->stride * (size_t)info->height;
    char what[160];
    snprintf(what, sizeof what, "framebuffer dump (the sidecar says stride %zu x height %d = %zu bytes)", info->stride,
             info->height, want);
    /* capped at the size the sidecar gives, so a wrong sidecar cannot make us read a huge file */
    uint8_t *raw = lt_io_read_file(path, want, what, &n, err, errn);
    if (!raw) return -1;
    if (n != want) {
        lt_free(raw);
        snprintf(err, errn, "%s: %zu bytes, but the sidecar says stride %zu x height %d = %zu", path, n, info->stride,
                 info->height, want);
        return -1;
    }
    *data = raw;
    return 0;
}

static int ends_with_ci(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    if (a < b) return 0;
    for (size_t k = 0; k < b; k++) {
        char c = s[a - b + k];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != suf[k]) return 0;
    }
    return 1;
}

int lt_fb_convert(const char *raw_path, const char *out_path, double exposure, char *err, size_t errn)
{
    int png = ends_with_ci(out_path, ".png"), exr = ends_with_ci(out_path, ".exr");
    if (!png && !exr) {
        snprintf(err, errn, "%s: unknown output type (expected a .png or .exr file)", out_path);
        return -1;
    }
    lt_fb_info in;
    uint8_t *data;
    if (lt_fb_dump_read(raw_path, &in, &data, err, errn) != 0) return -1;
    size_t np = (size_t)in.width * (size_t)in.height;
    int rc = -1;
    if (png) {
        uint8_t *px = lt_malloc(4 * np);
        if (px) {
            lt_fb_decode_srgb8(&in, data, exposure, px);
            rc = lt_io_write_png_rgba8(out_path, in.width, in.height, px, 0, err, errn);
        } else {
            snprintf(err, errn, "%s: out of memory", out_path);
        }
        lt_free(px);
    } else {
        float *lin = lt_malloc(16 * np);
        if (lin) {
            lt_fb_decode_linear(&in, data, lin);
            lt_exr_channel ch[4] = {{"R", LT_EXR_HALF, 0, lin + 0, 16, 0},
                                    {"G", LT_EXR_HALF, 0, lin + 1, 16, 0},
                                    {"B", LT_EXR_HALF, 0, lin + 2, 16, 0},
                                    {"A", LT_EXR_HALF, 0, lin + 3, 16, 0}};
            rc = lt_io_write_exr(out_path, in.width, in.height, ch, 4, NULL, err, errn);
        } else {
            snprintf(err, errn, "%s: out of memory", out_path);
        }
        lt_free(lin);
    }
    lt_free(data);
    return rc;
}
