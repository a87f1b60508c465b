/* io/fb_sidecar.c: the sidecar of a framebuffer dump (io/fb_dump.h): written through io/json.h,
 * read by a strict small JSON reader (one object; nested values only where a description for
 * other readers lives). */
#include "io/fb_dump.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/json.h"

#define SIDECAR_SCHEMA "lutra-fb-dump/2"

/* The tone curve's parameters as render/tonemap.h defines them (Hable's constants there). */
static void tone_curve(lt_json *j, double exposure)
{
    lt_json_object(j, "tone_curve");
    lt_json_str(j, "chain", "q = round(255 * srgb_oetf(filmic(x * 2^exposure))), then each channel round(q * (2^bits - 1) / 255)");
    lt_json_num(j, "exposure", exposure);
    lt_json_str(j, "filmic", "h(2 v) / (1 - E/F), h(t) = (t (A t + C B) + D E) / (t (A t + B) + D F) - E/F");
    lt_json_num(j, "A", 0.15);
    lt_json_num(j, "B", 0.50);
    lt_json_num(j, "C", 0.10);
    lt_json_num(j, "D", 0.20);
    lt_json_num(j, "E", 0.02);
    lt_json_num(j, "F", 0.30);
    lt_json_num(j, "exposure_bias", 2);
    lt_json_str(j, "oetf", "IEC 61966-2-1: 12.92 f for f <= 0.0031308, else 1.055 f^(1/2.4) - 0.055");
    lt_json_end(j);
}

int lt_fb_sidecar_format_meta(const lt_fb_info *in, const lt_json_meta_info *meta, char *buf, size_t n)
{
    const lt_fb_layout *l = lt_fb_format_layout(in->format);
    if (!l) return -1;
    /* only what the parser accepts back may be written */
    for (const char *q = in->version; *q; q++)
        if ((unsigned char)*q < 32 || (unsigned char)*q > 126 || *q == '"' || *q == '\\') return -1;
    int bpp = lt_fb_format_bpp(in->format);
    lt_json j;
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_str(&j, "schema", SIDECAR_SCHEMA);
    lt_json_str(&j, "format", lt_fb_format_name(in->format));
    lt_json_str(&j, "drm_fourcc", l->fourcc);
    lt_json_int(&j, "width", in->width);
    lt_json_int(&j, "height", in->height);
    lt_json_uint(&j, "stride", in->stride);
    lt_json_int(&j, "bytes_per_pixel", bpp);
    lt_json_str(&j, "byte_order", "little-endian");
    lt_json_str(&j, "row_order", in->bottom_up ? "bottom-up" : "top-down");
    lt_json_str(&j, "component_type", l->is_half ? "float16" : "unorm");
    lt_json_array(&j, "channels");
    static const char *const names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; c++) {
        if (!l->bits[c]) continue;
        lt_json_object(&j, NULL);
        lt_json_str(&j, "name", names[c]);
        lt_json_int(&j, "shift", l->shift[c]);
        lt_json_int(&j, "bits", l->bits[c]);
        lt_json_uint(&j, "mask", (((uint64_t)1 << l->bits[c]) - 1) << l->shift[c]);
        lt_json_end(&j);
    }
    lt_json_end(&j);
    lt_json_str(&j, "colour_space", lt_fb_colour_space(in->format));
    lt_json_str(&j, "tone_map", l->is_half ? "none" : "lutra-filmic");
    if (!l->is_half) tone_curve(&j, in->exposure);
    lt_json_num(&j, "exposure", in->exposure);
    lt_json_str(&j, "lutra_version", in->version);
    lt_json_meta(&j, NULL, meta);
    lt_json_end(&j);
    size_t len;
    const char *t = lt_json_text(&j, &len);
    int k = -1;
    if (t && len < n) {
        memcpy(buf, t, len + 1);
        k = (int)len;
    }
    lt_json_free(&j);
    return k;
}

int lt_fb_sidecar_format(const lt_fb_info *in, char *buf, size_t n) { return lt_fb_sidecar_format_meta(in, NULL, buf, n); }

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

/* Any JSON value, checked for grammar and skipped: the descriptions lutra writes for other readers
 * (channels, tone_curve, lutra), which lutra itself reads from the format. */
static int jskip(jp *j, int depth)
{
    if (depth > 16) return jfail(j, "byte %zu: nested deeper than 16 levels", j->p + 1);
    ws(j);
    if (j->p >= j->n) return jfail(j, "byte %zu: expected a value", j->p + 1);
    char c = j->s[j->p];
    if (c == '"') {
        size_t start = j->p++;
        for (;;) {
            if (j->p >= j->n) return jfail(j, "byte %zu: unterminated string", start + 1);
            unsigned char ch = (unsigned char)j->s[j->p++];
            if (ch == '"') return 0;
            if (ch < 32) return jfail(j, "byte %zu: control character in a string", j->p);
            if (ch != '\\') continue;
            if (j->p >= j->n) return jfail(j, "byte %zu: unterminated string", start + 1);
            ch = (unsigned char)j->s[j->p++];
            if (ch == 'u') {
                for (int k = 0; k < 4; k++, j->p++)
                    if (j->p >= j->n || !((j->s[j->p] >= '0' && j->s[j->p] <= '9') || (j->s[j->p] >= 'a' && j->s[j->p] <= 'f') ||
                                          (j->s[j->p] >= 'A' && j->s[j->p] <= 'F')))
                        return jfail(j, "byte %zu: bad \\u escape", j->p + 1);
            } else if (ch == 0 || !strchr("\"\\/bfnrt", ch))
                return jfail(j, "byte %zu: unsupported escape '\\%c' in a string", j->p - 1, ch);
        }
    }
    if (c == '{' || c == '[') {
        char close = c == '{' ? '}' : ']';
        j->p++;
        ws(j);
        if (j->p < j->n && j->s[j->p] == close) return j->p++, 0;
        for (;;) {
            ws(j);
            if (c == '{') {
                if (j->p >= j->n || j->s[j->p] != '"') return jfail(j, "byte %zu: expected a string", j->p + 1);
                if (jskip(j, depth + 1) != 0) return -1;
                ws(j);
                if (j->p >= j->n || j->s[j->p] != ':') return jfail(j, "byte %zu: expected ':'", j->p + 1);
                j->p++;
            }
            if (jskip(j, depth + 1) != 0) return -1;
            ws(j);
            if (j->p < j->n && j->s[j->p] == ',') {
                j->p++;
                continue;
            }
            if (j->p < j->n && j->s[j->p] == close) return j->p++, 0;
            return jfail(j, "byte %zu: expected ',' or '%c'", j->p + 1, close);
        }
    }
    static const char *const lits[3] = {"true", "false", "null"};
    for (int k = 0; k < 3; k++) {
        size_t l = strlen(lits[k]);
        if (j->n - j->p >= l && memcmp(j->s + j->p, lits[k], l) == 0) return j->p += l, 0;
    }
    if (c != '-' && (c < '0' || c > '9')) return jfail(j, "byte %zu: expected a value", j->p + 1);
    double v;
    int is_int;
    return jnumber(j, &v, &is_int);
}

enum { K_FORMAT, K_WIDTH, K_HEIGHT, K_STRIDE, K_BPP, K_ORDER, K_ROWS, K_SPACE, K_TONE, K_EXPOSURE, K_VERSION,
       K_SCHEMA, K_FOURCC, K_CTYPE, K_CHANNELS, K_CURVE, K_LUTRA, K_N };
static const char *const keys[K_N] = {"format",     "width",     "height",   "stride",   "bytes_per_pixel", "byte_order",
                                      "row_order", "colour_space", "tone_map", "exposure", "lutra_version",
                                      "schema", "drm_fourcc", "component_type", "channels", "tone_curve", "lutra"};
/* 1 string, 0 number, 2 any value (skipped) */
static const int key_is_string[K_N] = {1, 0, 0, 0, 0, 1, 1, 1, 1, 0, 1, 1, 1, 1, 2, 2, 2};
static const int key_required[K_N] = {1, 1, 1, 1, 0, 1, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0};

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
            if (key_is_string[k] == 2) {
                if (jskip(&j, 1) != 0) return -1;
            } else if (key_is_string[k]) {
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
    if (have[K_SCHEMA] && strcmp(sv[K_SCHEMA], SIDECAR_SCHEMA) != 0)
        return jfail(&j, "schema '%s' is not one this lutra reads (%s)", sv[K_SCHEMA], SIDECAR_SCHEMA);
    lt_fb_format f = lt_fb_format_parse(sv[K_FORMAT]);
    if (!f) return jfail(&j, "unknown format '%s' (expected " LT_FB_FORMAT_LIST ")", sv[K_FORMAT]);
    const lt_fb_layout *lay = lt_fb_format_layout(f);
    if (have[K_FOURCC] && strcmp(sv[K_FOURCC], lay->fourcc) != 0)
        return jfail(&j, "drm_fourcc '%s' disagrees with format %s (expected %s)", sv[K_FOURCC], sv[K_FORMAT], lay->fourcc);
    const char *ctype = lay->is_half ? "float16" : "unorm";
    if (have[K_CTYPE] && strcmp(sv[K_CTYPE], ctype) != 0)
        return jfail(&j, "component_type '%s' disagrees with format %s (expected %s)", sv[K_CTYPE], sv[K_FORMAT], ctype);
    if (nv[K_WIDTH] < 1 || nv[K_WIDTH] > LT_FB_MAX_DIM || nv[K_HEIGHT] < 1 || nv[K_HEIGHT] > LT_FB_MAX_DIM)
        return jfail(&j, "size %.0fx%.0f is outside 1..%d", nv[K_WIDTH], nv[K_HEIGHT], LT_FB_MAX_DIM);
    int bpp = lt_fb_format_bpp(f);
    const char *fname = lt_fb_format_name(f), *space = lt_fb_colour_space(f);
    if (have[K_BPP] && nv[K_BPP] != bpp)
        return jfail(&j, "bytes_per_pixel %.0f disagrees with format %s (%d)", nv[K_BPP], fname, bpp);
    double minstride = (double)bpp * nv[K_WIDTH];
    if (nv[K_STRIDE] < minstride || nv[K_STRIDE] > minstride + 4096)
        return jfail(&j, "stride %.0f is outside %.0f..%.0f (width %.0f x %d bytes, at most 4096 of padding)",
                     nv[K_STRIDE], minstride, minstride + 4096, nv[K_WIDTH], bpp);
    if (strcmp(sv[K_ORDER], "little-endian") != 0)
        return jfail(&j, "byte_order '%s' is not supported (expected little-endian)", sv[K_ORDER]);
    if (have[K_ROWS] && strcmp(sv[K_ROWS], "top-down") != 0 && strcmp(sv[K_ROWS], "bottom-up") != 0)
        return jfail(&j, "row_order '%s' is not supported (expected top-down or bottom-up)", sv[K_ROWS]);
    if (strcmp(sv[K_SPACE], space) != 0)
        return jfail(&j, "colour_space '%s' disagrees with format %s (expected %s)", sv[K_SPACE], fname, space);
    const char *tone = lay->is_half ? "none" : "lutra-filmic";
    if (have[K_TONE] && strcmp(sv[K_TONE], tone) != 0)
        return jfail(&j, "tone_map '%s' disagrees with format %s (expected %s)", sv[K_TONE], fname, tone);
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
    info->bottom_up = have[K_ROWS] && strcmp(sv[K_ROWS], "bottom-up") == 0;
    if (strlen(sv[K_VERSION]) >= sizeof info->version)
        return jfail(&j, "lutra_version is longer than %zu bytes", sizeof info->version - 1);
    memcpy(info->version, sv[K_VERSION], strlen(sv[K_VERSION]) + 1);
    return 0;
}

