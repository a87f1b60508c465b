/* Framebuffer dumps: each format's bytes for known pixels (half against a frexp/ldexp reference,
 * 565 packing written out), stride padding, the sidecar and every validation error, and the
 * round trip raw -> convert -> PNG (decoded with stb_image) and -> EXR. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stb/stb_image.h>

#include "io/fb_dump.h"
#include "io/image.h"
#include "io/tonemap.h"
#include "platform/mem.h"

static char err[2048];
static char dir[64];

static int setup(void **state)
{
    (void)state;
    strcpy(dir, "/tmp/lutra-fb-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *in_dir(const char *name)
{
    static char p[8][256];
    static int k;
    k = (k + 1) % 8;
    snprintf(p[k], sizeof p[k], "%s/%s", dir, name);
    return p[k];
}

/* IEEE binary16 by frexp/ldexp, round to nearest even (the default rounding mode of nearbyint),
 * saturating to 65504; NaN -> 0 as the dump does. */
static uint16_t ref_half(float f)
{
    if (isnan(f)) return 0;
    uint16_t sign = signbit(f) ? 0x8000 : 0;
    double a = fabs((double)f);
    if (a == 0) return sign;
    if (isinf(a)) return sign | 0x7bff;
    int e;
    double m = frexp(a, &e); /* a = m 2^e, m in [0.5, 1) */
    int E = e + 14;          /* biased half exponent of 1.f form */
    if (E >= 1) {
        double r = nearbyint(ldexp(m, 11)); /* 1024 .. 2048 */
        if (r == 2048) {
            r = 1024;
            E++;
        }
        if (E >= 31) return sign | 0x7bff;
        return (uint16_t)(sign | E << 10 | ((int)r - 1024));
    }
    return (uint16_t)(sign | (int)nearbyint(ldexp(a, 24))); /* subnormal (1024 = the smallest normal) */
}

static uint16_t le16(const uint8_t *p) { return (uint16_t)(p[0] | p[1] << 8); }

static uint8_t *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = malloc((size_t)len + 1);
    *n = fread(b, 1, (size_t)len, f);
    fclose(f);
    b[*n] = 0;
    return b;
}

static void write_all(const char *path, const void *d, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(d, 1, n, f), n);
    fclose(f);
}

static void test_half(void **state)
{
    (void)state;
    /* edge values and random bit patterns, through the rgba16f encoder */
    enum { N = 4096 };
    float *px = malloc(N * 4 * sizeof(float));
    static const float edge[] = {0.0f, -0.0f, 1.0f, -1.0f, 65504.0f, 65519.0f, 65520.0f, 1e30f, -1e30f,
                                 FLT_MAX, INFINITY, -INFINITY, NAN, 5.96046448e-8f, 2.98023224e-8f,
                                 2.98023254e-8f, 6.09755516e-5f, 6.10351562e-5f, 1.00048828f, 1.00146484f,
                                 0.333333343f, 1e-10f, 2049.0f, 2051.0f};
    uint32_t seed = 7;
    for (int i = 0; i < N * 4; i++) {
        if (i < (int)(sizeof edge / sizeof edge[0])) px[i] = edge[i];
        else {
            seed = seed * 1664525u + 1013904223u;
            uint32_t bits = seed;
            /* bias toward the half range: exponents 2^-30 .. 2^20 */
            bits = (bits & 0x807fffffu) | ((103u + (bits >> 23) % 50u) << 23);
            memcpy(&px[i], &bits, 4);
        }
    }
    uint8_t *out = malloc(N * 8);
    lt_fb_encode(LT_FB_RGBA16F, px, N, 1, 0, 0, out, 0);
    for (int i = 0; i < N * 4; i++) {
        uint16_t got = le16(out + 2 * i), want = ref_half(px[i]);
        if (got != want) fail_msg("half(%.9g) = 0x%04x, want 0x%04x", px[i], got, want);
    }
    /* the documented specifics */
    assert_int_equal(ref_half(65520.0f), 0x7bff);
    assert_int_equal(le16(out + 2 * 6), 0x7bff); /* 65520 saturates rather than becoming Inf */
    assert_int_equal(le16(out + 2 * 12), 0);     /* NaN -> 0 */
    assert_int_equal(le16(out + 2 * 14), 0);     /* 2^-25 ties to even: 0 */
    assert_int_equal(le16(out + 2 * 15), 1);     /* just above the tie */
    free(px);
    free(out);
}

static void test_565(void **state)
{
    (void)state;
    /* packing, written out for a few 8-bit values */
    assert_int_equal(lt_fb_pack565(0, 0, 0), 0x0000);
    assert_int_equal(lt_fb_pack565(255, 255, 255), 0xffff);
    assert_int_equal(lt_fb_pack565(255, 0, 0), 0xf800);
    assert_int_equal(lt_fb_pack565(0, 255, 0), 0x07e0);
    assert_int_equal(lt_fb_pack565(0, 0, 255), 0x001f);
    /* 128: r5 = round(128*31/255) = round(15.56) = 16, g6 = round(32.38) = 32 */
    assert_int_equal(lt_fb_pack565(128, 128, 128), 16 << 11 | 32 << 5 | 16);
    for (int q = 0; q < 256; q++) {
        uint16_t v = lt_fb_pack565((uint8_t)q, (uint8_t)q, (uint8_t)q);
        int r5 = (int)floor(q * 31.0 / 255 + 0.5), g6 = (int)floor(q * 63.0 / 255 + 0.5);
        assert_int_equal(v, r5 << 11 | g6 << 5 | r5);
        uint8_t r, g, b;
        lt_fb_unpack565(v, &r, &g, &b);
        assert_int_equal(r, (int)floor(r5 * 255.0 / 31 + 0.5));
        assert_int_equal(g, (int)floor(g6 * 255.0 / 63 + 0.5));
        /* widening then packing again is the identity on 565 values */
        assert_int_equal(lt_fb_pack565(r, g, b), v);
    }
    /* through the encoder: known linear pixels, little-endian */
    const float px[4 * 4] = {0, 0, 0, 1, 1e30f, 1e30f, 1e30f, 1, 0.18f, 1.0f, 4.0f, 1, NAN, -1, INFINITY, 1};
    uint8_t out[8];
    lt_fb_encode(LT_FB_RGB565, px, 4, 1, 0, 0, out, 0);
    assert_int_equal(out[0] | out[1] << 8, 0);
    assert_int_equal(out[2], 0xff);
    assert_int_equal(out[3], 0xff);
    uint16_t want = lt_fb_pack565(lt_tonemap_to_srgb8(0.18, 0), lt_tonemap_to_srgb8(1, 0), lt_tonemap_to_srgb8(4, 0));
    assert_int_equal(out[4], want & 0xff);
    assert_int_equal(out[5], want >> 8);
    assert_int_equal(le16(out + 6), 0x001f); /* NaN -> 0, -1 -> 0, Inf -> 255 */
}

static void test_8888_and_stride(void **state)
{
    (void)state;
    enum { W = 3, H = 2 };
    float px[W * H * 4];
    for (int i = 0; i < W * H * 4; i++) px[i] = (float)i * 0.05f;
    /* source stride with padding too: rows 64 bytes apart */
    float src[2 * 16];
    memset(src, 0, sizeof src);
    for (int y = 0; y < H; y++) memcpy(src + 16 * y, px + y * W * 4, W * 16);
    size_t stride = W * 4 + 5;
    uint8_t out[2 * (W * 4 + 5)];
    memset(out, 0xaa, sizeof out);
    lt_fb_encode(LT_FB_RGBA8888, src, W, H, 64, 1.0, out, stride);
    for (int y = 0; y < H; y++) {
        for (int x = 0; x < W; x++) {
            for (int k = 0; k < 3; k++)
                assert_int_equal(out[y * stride + 4 * x + k], lt_tonemap_to_srgb8(px[(y * W + x) * 4 + k], 1.0));
            assert_int_equal(out[y * stride + 4 * x + 3], 255);
        }
        for (size_t p = W * 4; p < stride; p++) assert_int_equal(out[y * stride + p], 0);
    }
}

static float pattern[16 * 9 * 4];
static void fill_pattern(void)
{
    for (int y = 0; y < 9; y++)
        for (int x = 0; x < 16; x++) {
            float *p = pattern + 4 * (y * 16 + x);
            p[0] = (float)x / 3;
            p[1] = (float)y / 8;
            p[2] = (x + y) & 1 ? 70000.0f : 0.001f;
            p[3] = 1;
        }
}

/* The byte order of every format for one pixel of known 8-bit values, as the DRM fourcc reads
 * it: a little-endian word, "[31:0] A:B:G:R" for AB24 and so on (drm_fourcc.h). */
static void test_format_bytes(void **state)
{
    (void)state;
    /* linear values whose tone-mapped q are distinct: found by inverting the chain for q = 200, 100, 30 */
    float px[4] = {0, 0, 0, 1};
    const uint8_t want_q[3] = {200, 100, 30};
    for (int c = 0; c < 3; c++) {
        float lo = 0, hi = 1000;
        for (int it = 0; it < 200; it++) {
            float mid = 0.5f * (lo + hi);
            if (lt_tonemap_to_srgb8(mid, 0) < want_q[c]) lo = mid;
            else hi = mid;
        }
        px[c] = hi;
        assert_int_equal(lt_tonemap_to_srgb8(hi, 0), want_q[c]);
    }
    static const struct {
        lt_fb_format f;
        const char *fourcc;
        int n;
        uint8_t bytes[4];
    } cases[] = {
        {LT_FB_RGBA8888, "AB24", 4, {200, 100, 30, 255}},
        {LT_FB_BGRA8888, "AR24", 4, {30, 100, 200, 255}},
        {LT_FB_ARGB8888, "BA24", 4, {255, 200, 100, 30}},
        {LT_FB_RGB888, "BG24", 3, {200, 100, 30}},
        {LT_FB_BGR888, "RG24", 3, {30, 100, 200}},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        uint8_t out[8] = {0};
        lt_fb_encode(cases[i].f, px, 1, 1, 0, 0, out, 0);
        assert_int_equal(lt_fb_format_bpp(cases[i].f), cases[i].n);
        assert_memory_equal(out, cases[i].bytes, (size_t)cases[i].n);
        assert_string_equal(lt_fb_format_layout(cases[i].f)->fourcc, cases[i].fourcc);
        /* and back */
        lt_fb_info in = {cases[i].f, 1, 1, (size_t)cases[i].n, 0, 0, "x"};
        uint8_t back[4];
        lt_fb_decode_srgb8(&in, out, 0, back);
        assert_int_equal(back[0], 200);
        assert_int_equal(back[1], 100);
        assert_int_equal(back[2], 30);
        assert_int_equal(back[3], 255);
    }
    /* rgb565: one little-endian word R:G:B 5:6:5 */
    uint8_t w565[2];
    lt_fb_encode(LT_FB_RGB565, px, 1, 1, 0, 0, w565, 0);
    uint16_t v = (uint16_t)(w565[0] | w565[1] << 8);
    assert_int_equal(v, lt_fb_pack565(200, 100, 30));
    assert_string_equal(lt_fb_format_layout(LT_FB_RGB565)->fourcc, "RG16");
    assert_string_equal(lt_fb_format_layout(LT_FB_RGBA16F)->fourcc, "AB4H");
}

/* Bottom-up rows: the file's first row is the image's last, and reading undoes it. */
static void test_bottom_up(void **state)
{
    (void)state;
    fill_pattern();
    const char *raw = in_dir("bu.raw");
    lt_fb_write_opts o = {LT_FB_BGR888, 0.5, 52, 1, NULL};
    assert_int_equal(lt_fb_dump_write_opts(raw, pattern, 16, 9, 0, &o, err, sizeof err), 0);
    lt_fb_info in;
    uint8_t *data;
    if (lt_fb_dump_read(raw, &in, &data, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(in.bottom_up, 1);
    assert_int_equal(in.stride, 52);
    uint8_t *top = calloc(52, 9);
    lt_fb_encode(LT_FB_BGR888, pattern, 16, 9, 0, 0.5, top, 52);
    for (int y = 0; y < 9; y++) assert_memory_equal(data + (size_t)y * 52, top + (size_t)(8 - y) * 52, 52);
    uint8_t a[16 * 9 * 4], b[16 * 9 * 4];
    lt_fb_decode_srgb8(&in, data, 0, a);
    in.bottom_up = 0;
    lt_fb_decode_srgb8(&in, top, 0, b);
    assert_memory_equal(a, b, sizeof a);
    size_t jn;
    char *js = (char *)read_all(in_dir("bu.raw.json"), &jn);
    assert_non_null(strstr(js, "\"row_order\": \"bottom-up\""));
    assert_non_null(strstr(js, "\"drm_fourcc\": \"RG24\""));
    free(js);
    free(top);
    lt_free(data);
}

static void test_write_read(void **state)
{
    (void)state;
    fill_pattern();
    const lt_fb_format fs[3] = {LT_FB_RGB565, LT_FB_RGBA8888, LT_FB_RGBA16F};
    for (int i = 0; i < 3; i++) {
        const char *raw = in_dir("a.raw");
        size_t stride = i == 0 ? 36 : 0; /* 565 rows padded to a multiple of 4 + 4 */
        assert_int_equal(lt_fb_dump_write(raw, fs[i], pattern, 16, 9, 0, 0.25, stride, err, sizeof err), 0);
        lt_fb_info in;
        uint8_t *data;
        if (lt_fb_dump_read(raw, &in, &data, err, sizeof err) != 0) fail_msg("%s", err);
        assert_int_equal(in.format, fs[i]);
        assert_int_equal(in.width, 16);
        assert_int_equal(in.height, 9);
        assert_int_equal(in.stride, stride ? stride : 16 * (size_t)lt_fb_format_bpp(fs[i]));
        assert_true(in.exposure == 0.25);
        assert_string_equal(in.version, LT_VERSION);
        /* the file is exactly stride * height */
        struct stat st;
        assert_int_equal(stat(raw, &st), 0);
        assert_int_equal((size_t)st.st_size, in.stride * 9);
        /* the bytes are lt_fb_encode's */
        uint8_t *want = calloc(in.stride, 9);
        lt_fb_encode(fs[i], pattern, 16, 9, 0, 0.25, want, in.stride);
        assert_memory_equal(data, want, in.stride * 9);
        free(want);
        /* the sidecar has every documented field */
        size_t jn;
        char *js = (char *)read_all(in_dir("a.raw.json"), &jn);
        assert_non_null(js);
        const char *fields[] = {"\"format\"", "\"width\": 16", "\"height\": 9", "\"stride\"", "\"bytes_per_pixel\"",
                                "\"byte_order\": \"little-endian\"", "\"row_order\": \"top-down\"",
                                "\"colour_space\"", "\"tone_map\"", "\"exposure\": 0.25", "\"lutra_version\""};
        for (size_t k = 0; k < sizeof fields / sizeof fields[0]; k++)
            if (!strstr(js, fields[k])) fail_msg("sidecar lacks %s:\n%s", fields[k], js);
        free(js);
        lt_free(data);
    }
    /* no temporary files left in the folder */
    char cmd[256];
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -c tmp > /dev/null", dir);
    assert_int_not_equal(system(cmd), 0);
}

typedef struct {
    const char *json;
    const char *want;
} side_case;

static void test_sidecar_errors(void **state)
{
    (void)state;
#define OK_FIELDS "\"width\": 4, \"height\": 2, \"byte_order\": \"little-endian\", \"lutra_version\": \"0.1.0\""
    static const side_case cases[] = {
        {"", "s.json: byte 1: expected '{'"},
        {"[1]", "s.json: byte 1: expected '{'"},
        {"{\"format\": \"rgb565\", " OK_FIELDS ", \"colour_space\": \"srgb\"}", "s.json: missing field 'stride'"},
        {"{\"format\": \"rgb999\", \"stride\": 8, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: unknown format 'rgb999' (expected rgb565, rgba8888, bgra8888, argb8888, rgb888, bgr888 or rgba16f)"},
        {"{\"format\": \"rgb565\", \"stride\": 7, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: stride 7 is outside 8..4104"},
        {"{\"format\": \"rgb565\", \"stride\": 8.5, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: field 'stride': expected a non-negative integer, got 8.5"},
        {"{\"format\": \"rgb565\", \"stride\": -8, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: field 'stride': expected a non-negative integer"},
        {"{\"format\": \"rgb565\", \"stride\": \"8\", \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: field 'stride': expected a number"},
        {"{\"format\": 5, \"stride\": 8, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: field 'format': expected a string"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"linear\", " OK_FIELDS "}",
         "s.json: colour_space 'linear' disagrees with format rgb565 (expected srgb)"},
        {"{\"format\": \"rgba16f\", \"stride\": 32, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: colour_space 'srgb' disagrees with format rgba16f (expected linear)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"bytes_per_pixel\": 4, " OK_FIELDS "}",
         "s.json: bytes_per_pixel 4 disagrees with format rgb565 (2)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"width\": 4, \"height\": 2, "
         "\"byte_order\": \"big-endian\", \"lutra_version\": \"0.1.0\"}",
         "s.json: byte_order 'big-endian' is not supported (expected little-endian)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"row_order\": \"sideways\", " OK_FIELDS
         "}",
         "s.json: row_order 'sideways' is not supported (expected top-down or bottom-up)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"drm_fourcc\": \"AB24\", " OK_FIELDS "}",
         "s.json: drm_fourcc 'AB24' disagrees with format rgb565 (expected RG16)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"schema\": \"lutra-fb-dump/9\", " OK_FIELDS "}",
         "s.json: schema 'lutra-fb-dump/9' is not one this lutra reads (lutra-fb-dump/2)"},
        {"{\"format\": \"rgba16f\", \"stride\": 32, \"colour_space\": \"linear\", \"component_type\": \"unorm\", " OK_FIELDS "}",
         "s.json: component_type 'unorm' disagrees with format rgba16f (expected float16)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"lutra\": {\"a\": [1, }, " OK_FIELDS "}",
         "s.json: byte 78: expected a value"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"lutra\": {1: 2}, " OK_FIELDS "}",
         "s.json: byte 69: expected a string"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"lutra\": \"\\x\", " OK_FIELDS "}",
         "s.json: byte 69: unsupported escape '\\x' in a string"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"tone_map\": \"none\", " OK_FIELDS "}",
         "s.json: tone_map 'none' disagrees with format rgb565 (expected lutra-filmic)"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"gamma\": 2.2, " OK_FIELDS "}",
         "s.json: unknown field 'gamma'"},
        {"{\"format\": \"rgb565\", \"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", " OK_FIELDS "}",
         "s.json: duplicate field 'format'"},
        {"{\"format\": \"rgb565\", \"stride\": 0, \"colour_space\": \"srgb\", \"width\": 0, \"height\": 2, "
         "\"byte_order\": \"little-endian\", \"lutra_version\": \"0.1.0\"}",
         "s.json: size 0x2 is outside 1..65536"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"width\": 4, \"height\": 99999999, "
         "\"byte_order\": \"little-endian\", \"lutra_version\": \"0.1.0\"}",
         "s.json: size 4x99999999 is outside 1..65536"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", " OK_FIELDS "} x",
         "s.json: byte 141: unexpected text after the object"},
        {"{\"format\": \"rgb565\" \"stride\": 8}", "s.json: byte 21: expected ',' or '}'"},
        {"{\"format\" \"rgb565\"}", "s.json: byte 11: expected ':' after \"format\""},
        {"{\"format\": \"rgb565", "s.json: byte 12: unterminated string"},
        {"{\"width\": 1e999}", "s.json: byte 11: number out of range"},
        {"{\"width\": 01}", "s.json: byte 12: expected ',' or '}'"},
        {"{\"exposure\": 1., }", "s.json: byte 16: expected a digit after '.'"},
        {"{\"format\": \"rgb565\", \"stride\": 8, \"colour_space\": \"srgb\", \"width\": 4, \"height\": 2, "
         "\"byte_order\": \"little-endian\", \"lutra_version\": \"\"}",
         "s.json: lutra_version is empty"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        lt_fb_info in;
        int rc = lt_fb_sidecar_parse("s.json", cases[i].json, strlen(cases[i].json), &in, err, sizeof err);
        if (rc == 0) fail_msg("case %zu parsed; want: %s", i, cases[i].want);
        if (strncmp(err, cases[i].want, strlen(cases[i].want)) != 0)
            fail_msg("case %zu:\n  got:  %s\n  want: %s", i, err, cases[i].want);
    }
    /* a good one, fields in any order, with the optional ones */
    const char *good = "{\"lutra_version\": \"9\", \"colour_space\": \"linear\", \"stride\": 40, \"format\": \"rgba16f\","
                       "\"width\": 4, \"height\": 2, \"byte_order\": \"little-endian\", \"exposure\": -1.5e0,"
                       "\"tone_map\": \"none\", \"row_order\": \"top-down\", \"bytes_per_pixel\": 8}";
    lt_fb_info in;
    if (lt_fb_sidecar_parse("s.json", good, strlen(good), &in, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(in.format, LT_FB_RGBA16F);
    assert_int_equal(in.stride, 40);
    assert_true(in.exposure == -1.5);
    /* the writer's text parses back */
    char buf[4096];
    assert_true(lt_fb_sidecar_format(&in, buf, sizeof buf) > 0);
    lt_fb_info back;
    assert_int_equal(lt_fb_sidecar_parse("s.json", buf, strlen(buf), &back, err, sizeof err), 0);
    assert_memory_equal(&back, &in, sizeof in);
}

static void test_file_errors(void **state)
{
    (void)state;
    fill_pattern();
    const char *raw = in_dir("e.raw");
    lt_fb_info in;
    uint8_t *data;
    /* no sidecar */
    write_all(raw, "abcd", 4);
    assert_int_equal(lt_fb_dump_read(raw, &in, &data, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open the sidecar"));
    assert_non_null(strstr(err, "e.raw.json"));
    /* a sidecar that disagrees with the file size */
    assert_int_equal(lt_fb_dump_write(raw, LT_FB_RGBA8888, pattern, 16, 9, 0, 0, 0, err, sizeof err), 0);
    size_t n;
    uint8_t *b = read_all(raw, &n);
    write_all(raw, b, n - 1);
    assert_int_equal(lt_fb_dump_read(raw, &in, &data, err, sizeof err), -1);
    assert_non_null(strstr(err, "575 bytes, but the sidecar says stride 64 x height 9 = 576"));
    write_all(raw, b, n);
    free(b);
    assert_int_equal(lt_fb_dump_read(raw, &in, &data, err, sizeof err), 0);
    lt_free(data);
    /* a bad sidecar names the sidecar */
    write_all(in_dir("e.raw.json"), "{}", 2);
    assert_int_equal(lt_fb_dump_read(raw, &in, &data, err, sizeof err), -1);
    assert_non_null(strstr(err, "e.raw.json: missing field 'format'"));
    /* writer argument checks, and no files on failure */
    const char *bad = in_dir("nodir/x.raw");
    assert_int_equal(lt_fb_dump_write(bad, LT_FB_RGB565, pattern, 16, 9, 0, 0, 0, err, sizeof err), -1);
    assert_int_equal(access(bad, F_OK), -1);
    assert_int_equal(lt_fb_dump_write(raw, (lt_fb_format)9, pattern, 16, 9, 0, 0, 0, err, sizeof err), -1);
    assert_int_equal(lt_fb_dump_write(raw, LT_FB_RGB565, pattern, 0, 9, 0, 0, 0, err, sizeof err), -1);
    assert_int_equal(lt_fb_dump_write(raw, LT_FB_RGB565, pattern, 16, 9, 0, 0, 31, err, sizeof err), -1);
    assert_int_equal(lt_fb_dump_write(raw, LT_FB_RGB565, pattern, 16, 9, 0, NAN, 0, err, sizeof err), -1);
    /* convert: unknown output type */
    assert_int_equal(lt_fb_convert(raw, in_dir("x.tiff"), 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "expected a .png or .exr"));
}

static void test_convert_png(void **state)
{
    (void)state;
    fill_pattern();
    const lt_fb_format fs[3] = {LT_FB_RGB565, LT_FB_RGBA8888, LT_FB_RGBA16F};
    for (int i = 0; i < 3; i++) {
        const char *raw = in_dir("c.raw"), *png = in_dir("c.png");
        assert_int_equal(lt_fb_dump_write(raw, fs[i], pattern, 16, 9, 0, 0, 0, err, sizeof err), 0);
        if (lt_fb_convert(raw, png, 0, err, sizeof err) != 0) fail_msg("%s", err);
        int w, h, nc;
        unsigned char *img = stbi_load(png, &w, &h, &nc, 4);
        assert_non_null(img);
        assert_int_equal(w, 16);
        assert_int_equal(h, 9);
        for (int p = 0; p < 16 * 9; p++) {
            uint8_t q[3];
            for (int k = 0; k < 3; k++) q[k] = lt_tonemap_to_srgb8(pattern[4 * p + k], 0);
            if (fs[i] == LT_FB_RGB565) {
                /* the 565 value widened: within half a 5-bit step of the tone-mapped value */
                uint16_t v = lt_fb_pack565(q[0], q[1], q[2]);
                uint8_t r, g, b;
                lt_fb_unpack565(v, &r, &g, &b);
                assert_int_equal(img[4 * p + 0], r);
                assert_int_equal(img[4 * p + 1], g);
                assert_int_equal(img[4 * p + 2], b);
                assert_true(abs(img[4 * p] - q[0]) <= 4 && abs(img[4 * p + 1] - q[1]) <= 2);
            } else if (fs[i] == LT_FB_RGBA8888) {
                assert_memory_equal(img + 4 * p, q, 3);
            } else {
                /* through half: the tone-mapped value of the half-rounded radiance */
                for (int k = 0; k < 3; k++) {
                    float hv = pattern[4 * p + k] > 65504 ? 65504 : pattern[4 * p + k];
                    uint16_t hb = ref_half(hv);
                    int want = lt_tonemap_to_srgb8(hb == 0x7bff ? 65504.0 : (double)hv, 0);
                    assert_true(abs(img[4 * p + k] - want) <= 1);
                }
            }
            assert_int_equal(img[4 * p + 3], 255);
        }
        stbi_image_free(img);
    }
}

static void test_convert_exr(void **state)
{
    (void)state;
    fill_pattern();
    const char *raw = in_dir("x.raw"), *exr = in_dir("x.exr");
    assert_int_equal(lt_fb_dump_write(raw, LT_FB_RGBA16F, pattern, 16, 9, 0, 0, 0, err, sizeof err), 0);
    if (lt_fb_convert(raw, exr, 0, err, sizeof err) != 0) fail_msg("%s", err);
    lt_image im;
    lt_io_image_info info;
    if (lt_io_load_image(exr, &im, &info, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(im.w, 16);
    assert_int_equal(im.h, 9);
    /* rgba16f -> EXR half is exact */
    lt_fb_info in;
    uint8_t *data;
    assert_int_equal(lt_fb_dump_read(raw, &in, &data, err, sizeof err), 0);
    float *lin = malloc(16 * 16 * 9);
    lt_fb_decode_linear(&in, data, lin);
    for (int p = 0; p < 16 * 9; p++)
        for (int k = 0; k < 3; k++) assert_true(im.rgb[3 * p + k] == lin[4 * p + k]);
    assert_true(lin[4 * 1 + 2] == 65504.0f); /* 70000 saturated */
    free(lin);
    lt_free(data);
    lt_image_free(&im);
    /* rgba8888 -> EXR: display-linear values of the stored bytes */
    assert_int_equal(lt_fb_dump_write(raw, LT_FB_RGBA8888, pattern, 16, 9, 0, 0, 0, err, sizeof err), 0);
    assert_int_equal(lt_fb_convert(raw, exr, 0, err, sizeof err), 0);
    assert_int_equal(lt_io_load_image(exr, &im, &info, err, sizeof err), 0);
    for (int p = 0; p < 16 * 9; p++)
        for (int k = 0; k < 3; k++) {
            double want = lt_tonemap_srgb_eotf(lt_tonemap_to_srgb8(pattern[4 * p + k], 0) / 255.0);
            assert_true(fabs(im.rgb[3 * p + k] - want) <= 1e-3 * want + 1e-7);
        }
    lt_image_free(&im);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_half),           cmocka_unit_test(test_565),
        cmocka_unit_test(test_8888_and_stride), cmocka_unit_test(test_write_read),
        cmocka_unit_test(test_sidecar_errors), cmocka_unit_test(test_file_errors),
        cmocka_unit_test(test_convert_png),    cmocka_unit_test(test_convert_exr),
        cmocka_unit_test(test_format_bytes),   cmocka_unit_test(test_bottom_up),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
