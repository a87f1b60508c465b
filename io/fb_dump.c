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
} fmts[] = {{NULL, 0, NULL}, {"rgb565", 2, "srgb"}, {"rgba8888", 4, "srgb"}, {"rgba16f", 8, "linear"}};

static int valid(lt_fb_format f) { return f >= LT_FB_RGB565 && f <= LT_FB_RGBA16F; }

lt_fb_format lt_fb_format_parse(const char *name)
{
    for (int f = LT_FB_RGB565; f <= LT_FB_RGBA16F; f++)
        if (name && strcmp(name, fmts[f].name) == 0) return (lt_fb_format)f;
    return (lt_fb_format)0;
}
const char *lt_fb_format_name(lt_fb_format f) { return valid(f) ? fmts[f].name : NULL; }
int lt_fb_format_bpp(lt_fb_format f) { return valid(f) ? fmts[f].bpp : 0; }
const char *lt_fb_colour_space(lt_fb_format f) { return valid(f) ? fmts[f].space : NULL; }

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

static void put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xff);
    p[1] = (uint8_t)(v >> 8);
}
static uint16_t get16(const uint8_t *p) { return (uint16_t)(p[0] | p[1] << 8); }

void lt_fb_encode(lt_fb_format f, const float *rgba, int w, int h, size_t src_stride, double exposure, uint8_t *dst,
                  size_t dst_stride)
{
    int bpp = lt_fb_format_bpp(f);
    if (!bpp || w <= 0 || h <= 0) return;
    if (!src_stride) src_stride = 16 * (size_t)w;
    if (!dst_stride) dst_stride = (size_t)bpp * (size_t)w;
    uint8_t *line = f == LT_FB_RGBA16F ? NULL : lt_malloc(4 * (size_t)w);
    for (int y = 0; y < h; y++) {
        const float *s = (const float *)((const unsigned char *)rgba + (size_t)y * src_stride);
        uint8_t *d = dst + (size_t)y * dst_stride;
        size_t used = (size_t)bpp * (size_t)w;
        if (f == LT_FB_RGBA16F) {
            for (int x = 0; x < w; x++)
                for (int k = 0; k < 4; k++) {
                    float v = s[4 * x + k];
                    put16(d + 8 * x + 2 * k, lt_half_from_float(isnan(v) ? 0.0f : v));
                }
        } else {
            /* a row at a time into the scratch line, or pixel by pixel when it could not be had */
            if (line) lt_tonemap_rgba_to_srgb8(s, w, 1, 0, exposure, line, 0);
            for (int x = 0; x < w; x++) {
                uint8_t one[4];
                const uint8_t *q = one;
                if (line) q = line + 4 * x;
                else lt_tonemap_rgba_to_srgb8(s + 4 * x, 1, 1, 0, exposure, one, 0);
                if (f == LT_FB_RGB565) put16(d + 2 * x, lt_fb_pack565(q[0], q[1], q[2]));
                else memcpy(d + 4 * x, q, 4);
            }
        }
        if (dst_stride > used) memset(d + used, 0, dst_stride - used);
    }
    lt_free(line);
}

void lt_fb_decode_linear(const lt_fb_info *in, const uint8_t *data, float *rgba)
{
    for (int y = 0; y < in->height; y++) {
        const uint8_t *s = data + (size_t)y * in->stride;
        float *d = rgba + (size_t)y * 4 * (size_t)in->width;
        for (int x = 0; x < in->width; x++) {
            uint8_t c[4] = {0, 0, 0, 255};
            switch (in->format) {
            case LT_FB_RGBA16F:
                for (int k = 0; k < 4; k++) d[4 * x + k] = lt_half_to_float(get16(s + 8 * x + 2 * k));
                continue;
            case LT_FB_RGB565: lt_fb_unpack565(get16(s + 2 * x), &c[0], &c[1], &c[2]); break;
            case LT_FB_RGBA8888: memcpy(c, s + 4 * x, 4); break;
            default: break;
            }
            for (int k = 0; k < 3; k++) d[4 * x + k] = (float)lt_tonemap_srgb_eotf(c[k] / 255.0);
            d[4 * x + 3] = c[3] / 255.0f;
        }
    }
}

void lt_fb_decode_srgb8(const lt_fb_info *in, const uint8_t *data, double exposure, uint8_t *rgba8)
{
    for (int y = 0; y < in->height; y++) {
        const uint8_t *s = data + (size_t)y * in->stride;
        uint8_t *d = rgba8 + (size_t)y * 4 * (size_t)in->width;
        for (int x = 0; x < in->width; x++) {
            switch (in->format) {
            case LT_FB_RGBA16F:
                for (int k = 0; k < 3; k++)
                    d[4 * x + k] = lt_tonemap_to_srgb8(lt_half_to_float(get16(s + 8 * x + 2 * k)), exposure);
                d[4 * x + 3] = 255;
                break;
            case LT_FB_RGB565:
                lt_fb_unpack565(get16(s + 2 * x), &d[4 * x], &d[4 * x + 1], &d[4 * x + 2]);
                d[4 * x + 3] = 255;
                break;
            case LT_FB_RGBA8888: memcpy(d + 4 * x, s + 4 * x, 4); break;
            default: memset(d + 4 * x, 0, 4); break;
            }
        }
    }
}

/* ---- sidecar ---- */

int lt_fb_sidecar_format(const lt_fb_info *in, char *buf, size_t n)
{
    if (!valid(in->format)) return -1;
    /* the version is written unescaped, so only what the parser accepts back may be written */
    for (const char *q = in->version; *q; q++)
        if ((unsigned char)*q < 32 || (unsigned char)*q > 126 || *q == '"' || *q == '\\') return -1;
    int k = snprintf(buf, n,
                     "{\n  \"format\": \"%s\",\n  \"width\": %d,\n  \"height\": %d,\n  \"stride\": %zu,\n"
                     "  \"bytes_per_pixel\": %d,\n  \"byte_order\": \"little-endian\",\n"
                     "  \"row_order\": \"top-down\",\n  \"colour_space\": \"%s\",\n  \"tone_map\": \"%s\",\n"
                     "  \"exposure\": %.17g,\n  \"lutra_version\": \"%s\"\n}\n",
                     fmts[in->format].name, in->width, in->height, in->stride, fmts[in->format].bpp,
                     fmts[in->format].space, in->format == LT_FB_RGBA16F ? "none" : "lutra-filmic", in->exposure,
                     in->version);
    return (k < 0 || (size_t)k >= n) ? -1 : k;
}

typedef struct jp {
    const char *name, *s;
    size_t n, p;
    char *err;
    size_t errn;
} jp;

__attribute__((format(printf, 2, 3))) static int jfail(jp *j, const char *fmt, ...)
{
    int k = snprintf(j->err, j->errn, "%s: ", j->name);
    if (k >= 0 && (size_t)k < j->errn) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(j->err + k, j->errn - (size_t)k, fmt, ap);
        va_end(ap);
    }
    return -1;
}

static void ws(jp *j)
{
    while (j->p < j->n && (j->s[j->p] == ' ' || j->s[j->p] == '\t' || j->s[j->p] == '\n' || j->s[j->p] == '\r'))
        j->p++;
}

static int jstring(jp *j, char *out, size_t n)
{
    if (j->p >= j->n || j->s[j->p] != '"') return jfail(j, "byte %zu: expected a string", j->p + 1);
    size_t k = 0, start = j->p++;
    for (;;) {
        if (j->p >= j->n) return jfail(j, "byte %zu: unterminated string", start + 1);
        char c = j->s[j->p++];
        if (c == '"') break;
        if ((unsigned char)c < 32) return jfail(j, "byte %zu: control character in a string", j->p);
        if (c == '\\') {
            if (j->p >= j->n) return jfail(j, "byte %zu: unterminated string", start + 1);
            c = j->s[j->p++];
            if (c == 'n') c = '\n';
            else if (c == 't') c = '\t';
            else if (c != '"' && c != '\\' && c != '/')
                return jfail(j, "byte %zu: unsupported escape '\\%c' in a string", j->p - 1, c);
        }
        if (k + 1 >= n) return jfail(j, "byte %zu: string longer than %zu bytes", start + 1, n - 1);
        out[k++] = c;
    }
    out[k] = 0;
    return 0;
}

/* A JSON number (strict grammar), as text and as a double. */
static int jnumber(jp *j, double *v, int *is_int)
{
    size_t q = j->p;
    const char *s = j->s;
    if (q < j->n && s[q] == '-') q++;
    if (q >= j->n || s[q] < '0' || s[q] > '9') return jfail(j, "byte %zu: expected a number or a string", j->p + 1);
    if (s[q] == '0') q++;
    else
        while (q < j->n && s[q] >= '0' && s[q] <= '9') q++;
    *is_int = 1;
    if (q < j->n && s[q] == '.') {
        *is_int = 0;
        q++;
        if (q >= j->n || s[q] < '0' || s[q] > '9') return jfail(j, "byte %zu: expected a digit after '.'", q + 1);
        while (q < j->n && s[q] >= '0' && s[q] <= '9') q++;
    }
    if (q < j->n && (s[q] == 'e' || s[q] == 'E')) {
        *is_int = 0;
        q++;
        if (q < j->n && (s[q] == '+' || s[q] == '-')) q++;
        if (q >= j->n || s[q] < '0' || s[q] > '9') return jfail(j, "byte %zu: expected an exponent", q + 1);
        while (q < j->n && s[q] >= '0' && s[q] <= '9') q++;
    }
    char buf[64];
    if (q - j->p >= sizeof buf) return jfail(j, "byte %zu: number too long", j->p + 1);
    memcpy(buf, s + j->p, q - j->p);
    buf[q - j->p] = 0;
    *v = strtod(buf, NULL);
    if (!isfinite(*v)) return jfail(j, "byte %zu: number out of range", j->p + 1);
    j->p = q;
    return 0;
}

enum { K_FORMAT, K_WIDTH, K_HEIGHT, K_STRIDE, K_BPP, K_ORDER, K_ROWS, K_SPACE, K_TONE, K_EXPOSURE, K_VERSION, K_N };
static const char *const keys[K_N] = {"format",     "width",     "height",   "stride",   "bytes_per_pixel", "byte_order",
                                      "row_order", "colour_space", "tone_map", "exposure", "lutra_version"};
static const int key_is_string[K_N] = {1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 1};
static const int key_required[K_N] = {1, 1, 1, 1, 0, 1, 0, 1, 0, 0, 1};

int lt_fb_sidecar_parse(const char *name, const char *json, size_t n, lt_fb_info *info, char *err, size_t errn)
{
    memset(info, 0, sizeof *info);
    jp j = {name, json, n, 0, err, errn};
    char sv[K_N][64];
    double nv[K_N];
    int have[K_N] = {0};
    ws(&j);
    if (j.p >= n || json[j.p] != '{') return jfail(&j, "byte %zu: expected '{' (a JSON object)", j.p + 1);
    j.p++;
    ws(&j);
    if (j.p < n && json[j.p] == '}') {
        j.p++;
    } else {
        for (;;) {
            char key[64];
            ws(&j);
            if (jstring(&j, key, sizeof key) != 0) return -1;
            int k = 0;
            while (k < K_N && strcmp(keys[k], key) != 0) k++;
            if (k == K_N) return jfail(&j, "unknown field '%s'", key);
            if (have[k]) return jfail(&j, "duplicate field '%s'", key);
            ws(&j);
            if (j.p >= n || json[j.p] != ':') return jfail(&j, "byte %zu: expected ':' after \"%s\"", j.p + 1, key);
            j.p++;
            ws(&j);
            if (key_is_string[k]) {
                if (j.p >= n || json[j.p] != '"') return jfail(&j, "field '%s': expected a string", key);
                if (jstring(&j, sv[k], sizeof sv[k]) != 0) return -1;
            } else {
                int is_int = 0;
                if (j.p >= n || !(json[j.p] == '-' || (json[j.p] >= '0' && json[j.p] <= '9')))
                    return jfail(&j, "field '%s': expected a number", key);
                if (jnumber(&j, &nv[k], &is_int) != 0) return -1;
                if (k != K_EXPOSURE && (!is_int || nv[k] < 0))
                    return jfail(&j, "field '%s': expected a non-negative integer, got %.17g", key, nv[k]);
            }
            have[k] = 1;
            ws(&j);
            if (j.p < n && json[j.p] == ',') {
                j.p++;
                continue;
            }
            if (j.p < n && json[j.p] == '}') {
                j.p++;
                break;
            }
            return jfail(&j, "byte %zu: expected ',' or '}'", j.p + 1);
        }
    }
    ws(&j);
    if (j.p != n) return jfail(&j, "byte %zu: unexpected text after the object", j.p + 1);
    for (int k = 0; k < K_N; k++)
        if (key_required[k] && !have[k]) return jfail(&j, "missing field '%s'", keys[k]);
    lt_fb_format f = lt_fb_format_parse(sv[K_FORMAT]);
    if (!f) return jfail(&j, "unknown format '%s' (expected rgb565, rgba8888 or rgba16f)", sv[K_FORMAT]);
    if (nv[K_WIDTH] < 1 || nv[K_WIDTH] > LT_FB_MAX_DIM || nv[K_HEIGHT] < 1 || nv[K_HEIGHT] > LT_FB_MAX_DIM)
        return jfail(&j, "size %.0fx%.0f is outside 1..%d", nv[K_WIDTH], nv[K_HEIGHT], LT_FB_MAX_DIM);
    int bpp = fmts[f].bpp;
    if (have[K_BPP] && nv[K_BPP] != bpp)
        return jfail(&j, "bytes_per_pixel %.0f disagrees with format %s (%d)", nv[K_BPP], fmts[f].name, bpp);
    double minstride = (double)bpp * nv[K_WIDTH];
    if (nv[K_STRIDE] < minstride || nv[K_STRIDE] > minstride + 4096)
        return jfail(&j, "stride %.0f is outside %.0f..%.0f (width %.0f x %d bytes, at most 4096 of padding)",
                     nv[K_STRIDE], minstride, minstride + 4096, nv[K_WIDTH], bpp);
    if (strcmp(sv[K_ORDER], "little-endian") != 0)
        return jfail(&j, "byte_order '%s' is not supported (expected little-endian)", sv[K_ORDER]);
    if (have[K_ROWS] && strcmp(sv[K_ROWS], "top-down") != 0)
        return jfail(&j, "row_order '%s' is not supported (expected top-down)", sv[K_ROWS]);
    if (strcmp(sv[K_SPACE], fmts[f].space) != 0)
        return jfail(&j, "colour_space '%s' disagrees with format %s (expected %s)", sv[K_SPACE], fmts[f].name,
                     fmts[f].space);
    const char *tone = f == LT_FB_RGBA16F ? "none" : "lutra-filmic";
    if (have[K_TONE] && strcmp(sv[K_TONE], tone) != 0)
        return jfail(&j, "tone_map '%s' disagrees with format %s (expected %s)", sv[K_TONE], fmts[f].name, tone);
    if (!sv[K_VERSION][0]) return jfail(&j, "lutra_version is empty");
    /* a version is printable ASCII: what the writer emits must parse again (fuzz_sidecar) */
    for (const char *q = sv[K_VERSION]; *q; q++)
        if ((unsigned char)*q < 32 || (unsigned char)*q > 126 || *q == '"' || *q == '\\')
            return jfail(&j, "lutra_version has a character that is not printable ASCII (0x%02x)", (unsigned char)*q);
    info->format = f;
    info->width = (int)nv[K_WIDTH];
    info->height = (int)nv[K_HEIGHT];
    info->stride = (size_t)nv[K_STRIDE];
    info->exposure = have[K_EXPOSURE] ? nv[K_EXPOSURE] : 0;
    if (strlen(sv[K_VERSION]) >= sizeof info->version)
        return jfail(&j, "lutra_version is longer than %zu bytes", sizeof info->version - 1);
    memcpy(info->version, sv[K_VERSION], strlen(sv[K_VERSION]) + 1);
    return 0;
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
    int bpp = lt_fb_format_bpp(f);
    if (!bpp) {
        snprintf(err, errn, "%s: invalid dump format %d", path, (int)f);
        return -1;
    }
    if (w < 1 || h < 1 || w > LT_FB_MAX_DIM || h > LT_FB_MAX_DIM) {
        snprintf(err, errn, "%s: bad framebuffer size %dx%d", path, w, h);
        return -1;
    }
    if (!isfinite(exposure)) {
        snprintf(err, errn, "%s: exposure is not finite", path);
        return -1;
    }
    size_t minstride = (size_t)bpp * (size_t)w;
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
    if (!buf) {
        snprintf(err, errn, "%s: out of memory for a %zu-byte dump", path, bytes);
        return -1;
    }
    lt_fb_encode(f, rgba, w, h, src_stride, exposure, buf, dst_stride);
    lt_fb_info in = {f, w, h, dst_stride, exposure, ""};
    snprintf(in.version, sizeof in.version, "%s", LT_VERSION);
    char js[1024];
    int jn = lt_fb_sidecar_format(&in, js, sizeof js);
    int rc = -1;
    if (jn < 0) snprintf(err, errn, "%s: sidecar too long", path);
    else if (lt_io_atomic_write_file(path, buf, bytes, err, errn) == 0) {
        if (lt_io_atomic_write_file(side, js, (size_t)jn, err, errn) == 0) rc = 0;
        else remove(path); /* a raw without its sidecar cannot be read: leave neither */
    }
    lt_free(buf);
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
