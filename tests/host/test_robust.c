/* Robustness regressions (issue 17): each test is one defect the fuzzing campaign or the review
 * found, checked against what a correct loader must do (a clean error naming the problem, no
 * crash, no hang, no allocation the file cannot justify), plus the io/file.h helpers. Memory is
 * measured through platform/mem.h's peak counter, which every loader's buffers go through. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io/exr_write.h"
#include "io/fb_dump.h"
#include "io/file.h"
#include "io/image.h"
#include "io/lmap_file.h"
#include "io/mesh.h"
#include "io/scene.h"
#include "platform/mem.h"
#include "tables/lut_file.h"

static char tmpdir[256];

static const char *tpath(const char *name)
{
    static char buf[8][512];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", tmpdir, name);
    return buf[k];
}

static int setup(void **st)
{
    (void)st;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/lt_robust_%ld", (long)getpid());
    mkdir(tmpdir, 0700);
    return 0;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : 0;
}

static void write_bytes(const char *path, const void *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(p, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define EXPECT_ERR(err, text)                                                                      \
    do {                                                                                           \
        if (!strstr((err), (text))) fail_msg("message '%s' does not contain '%s'", (err), (text)); \
    } while (0)

/* ---- capped reads ---- */

static void test_read_caps(void **st)
{
    (void)st;
    char err[512];
    size_t n;
    lt_mem_reset_peak();
    size_t before = lt_mem_get_stats().current;
    /* /dev/zero has no size: the cap is what stops it (the scene loader grew past 2 GB) */
    double t0 = now_s();
    assert_null(lt_io_read_file("/dev/zero", (size_t)1 << 20, "scene file", &n, err, sizeof err));
    assert_true(now_s() - t0 < 2.0);
    EXPECT_ERR(err, "/dev/zero: scene file is larger than 1 MiB");
    assert_true(lt_mem_get_stats().peak - before <= ((size_t)2 << 20) + 4); /* realloc holds old + new */
    lt_scene sc;
    assert_int_equal(lt_scene_load_file("/dev/zero", NULL, &sc, err, sizeof err), -1);
    EXPECT_ERR(err, "/dev/zero: scene file is larger than 16 MiB");
    assert_true(lt_mem_get_stats().peak - before <= 2 * LT_IO_MAX_SCENE_FILE + 4);
    /* a directory names itself */
    assert_null(lt_io_read_file(tmpdir, 100, "mesh file", &n, err, sizeof err));
    EXPECT_ERR(err, "is a directory, expected a mesh file");
    lt_image im;
    assert_int_equal(lt_io_load_image(tmpdir, &im, NULL, err, sizeof err), -1);
    EXPECT_ERR(err, "is a directory");
    assert_true(strstr(err, "shorter than 4 bytes") == NULL);
    /* exact cap: max bytes pass, max + 1 fail */
    unsigned char b[100];
    memset(b, 'x', sizeof b);
    write_bytes(tpath("100"), b, 100);
    unsigned char *p = lt_io_read_file(tpath("100"), 100, "file", &n, err, sizeof err);
    assert_non_null(p);
    assert_int_equal(n, 100);
    assert_int_equal(p[100], 0);
    lt_free(p);
    assert_null(lt_io_read_file(tpath("100"), 99, "file", &n, err, sizeof err));
    EXPECT_ERR(err, "file is larger than 99 bytes");
    write_bytes(tpath("empty"), b, 0);
    p = lt_io_read_file(tpath("empty"), 99, "file", &n, err, sizeof err);
    assert_non_null(p);
    assert_int_equal(n, 0);
    lt_free(p);
    assert_int_equal(lt_mem_get_stats().current, before);
}

/* ---- framebuffer-dump sidecar ---- */

/* fuzz_sidecar finding: a lutra_version with an escaped tab (or quote, backslash, byte >= 127)
 * parsed, but lt_fb_sidecar_format wrote it back raw, which does not parse. */
static void test_sidecar_version(void **st)
{
    (void)st;
    static const char *const bad[] = {"a\\tb", "a\\\"b", "a\\\\b", "a\xff" "b"};
    char err[512], js[1024], out[2048];
    lt_fb_info in;
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int k = snprintf(js, sizeof js,
                         "{\"format\": \"rgba8888\", \"width\": 3, \"height\": 2, \"stride\": 12, "
                         "\"byte_order\": \"little-endian\", \"colour_space\": \"srgb\", \"lutra_version\": \"%s\"}",
                         bad[i]);
        assert_int_equal(lt_fb_sidecar_parse("s.json", js, (size_t)k, &in, err, sizeof err), -1);
        EXPECT_ERR(err, "lutra_version has a character that is not printable ASCII");
    }
    /* the writer refuses what the parser would refuse */
    memset(&in, 0, sizeof in);
    in.format = LT_FB_RGBA8888, in.width = 3, in.height = 2, in.stride = 12;
    snprintf(in.version, sizeof in.version, "0.1\t0");
    assert_int_equal(lt_fb_sidecar_format(&in, out, sizeof out), -1);
    /* round trip: format -> parse -> the same fields -> the same text */
    snprintf(in.version, sizeof in.version, "0.1.0 (test)");
    in.exposure = -1.25;
    int n1 = lt_fb_sidecar_format(&in, out, sizeof out);
    assert_true(n1 > 0);
    lt_fb_info back;
    if (lt_fb_sidecar_parse("rt.json", out, (size_t)n1, &back, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(back.format, in.format);
    assert_int_equal(back.width, 3);
    assert_int_equal(back.stride, 12);
    assert_true(back.exposure == -1.25);
    assert_string_equal(back.version, in.version);
    char again[2048];
    assert_int_equal(lt_fb_sidecar_format(&back, again, sizeof again), n1);
    assert_memory_equal(again, out, (size_t)n1);
}

/* ---- outputs checked before a run ---- */

static void test_check_outputs(void **st)
{
    (void)st;
    char err[512];
    const char *ok[] = {tpath("a.exr"), NULL, tpath("b.png")};
    assert_int_equal(lt_io_check_outputs(ok, 3, err, sizeof err), 0);
    struct stat sb;
    assert_int_equal(stat(tpath("a.exr"), &sb), -1); /* creates nothing */
    const char *nodir[] = {tpath("a.exr"), tpath("nodir/b.png")};
    assert_int_equal(lt_io_check_outputs(nodir, 2, err, sizeof err), -1);
    EXPECT_ERR(err, "nodir/b.png: cannot write: folder '");
    EXPECT_ERR(err, "nodir' does not exist");
    const char *isdir[] = {tmpdir};
    assert_int_equal(lt_io_check_outputs(isdir, 1, err, sizeof err), -1);
    EXPECT_ERR(err, "cannot write: it is a directory");
    write_bytes(tpath("file"), "x", 1);
    const char *notdir[] = {tpath("file/b.png")};
    assert_int_equal(lt_io_check_outputs(notdir, 1, err, sizeof err), -1);
    EXPECT_ERR(err, "is not a folder");
    const char *twice[] = {tpath("x.png"), tpath("x.png")};
    assert_int_equal(lt_io_check_outputs(twice, 2, err, sizeof err), -1);
    EXPECT_ERR(err, "named as two different outputs");
    const char *empty[] = {""};
    assert_int_equal(lt_io_check_outputs(empty, 1, err, sizeof err), -1);
    EXPECT_ERR(err, "output path is empty");
    const char *slash[] = {"out/"};
    assert_int_equal(lt_io_check_outputs(slash, 1, err, sizeof err), -1);
    EXPECT_ERR(err, "names a directory");
    const char *bare[] = {"relative-name.png"}; /* folder '.', the test's working directory */
    assert_int_equal(lt_io_check_outputs(bare, 1, err, sizeof err), access(".", W_OK) == 0 ? 0 : -1);
    if (geteuid() != 0) { /* root writes anywhere */
        mkdir(tpath("ro"), 0500);
        const char *ro[] = {tpath("ro/a.exr")};
        assert_int_equal(lt_io_check_outputs(ro, 1, err, sizeof err), -1);
        EXPECT_ERR(err, "is not writable");
    }
}

/* ---- PLY ---- */

/* A vertex with u but no v (or v but no u): the loader allocated no uv array (it needs both)
 * but still stored the one it found, through a null pointer. */
static void test_ply_half_uv(void **st)
{
    (void)st;
    static const char *const props[] = {"u", "v", "s", "t", "texture_u", "texture_v"};
    for (size_t i = 0; i < sizeof props / sizeof props[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "property float %s\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0 0.5\n1 0 0 0.25\n0 1 0 1\n3 0 1 2\n",
                 props[i]);
        lt_mesh m;
        char err[256];
        if (lt_mesh_parse_ply("half.ply", (const unsigned char *)text, strlen(text), &m, err, sizeof err) != 0)
            fail_msg("%s: %s", props[i], err);
        assert_null(m.uvs); /* one coordinate is not a uv */
        assert_int_equal(m.nv, 3);
        assert_int_equal(m.nt, 1);
        assert_true(m.positions[3] == 1.0f && m.positions[7] == 1.0f);
        lt_mesh_free(&m);
    }
    /* binary, both orders */
    for (int order = 0; order < 2; order++) {
        unsigned char buf[512];
        int k = snprintf((char *)buf, sizeof buf,
                         "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float %s\nproperty float x\n"
                         "property float y\nproperty float z\nelement face 1\nproperty list uchar uint vertex_indices\n"
                         "end_header\n",
                         order ? "v" : "texture_u");
        float vtx[12] = {0.5f, 0, 0, 0, 0.5f, 1, 0, 0, 0.5f, 0, 1, 0};
        memcpy(buf + k, vtx, sizeof vtx);
        k += (int)sizeof vtx;
        buf[k++] = 3;
        uint32_t idx[3] = {0, 1, 2};
        memcpy(buf + k, idx, sizeof idx);
        k += (int)sizeof idx;
        lt_mesh m;
        char err[256];
        if (lt_mesh_parse_ply("halfb.ply", buf, (size_t)k, &m, err, sizeof err) != 0) fail_msg("%s", err);
        assert_null(m.uvs);
        assert_int_equal(m.nt, 1);
        lt_mesh_free(&m);
    }
}

/* An element with no properties and a huge count was looped over item by item (a hang); counts
 * past 2^64 saturated to 2^64 - 1 instead of failing. */
static void test_ply_counts(void **st)
{
    (void)st;
    static const struct { const char *count; const char *want; } cases[] = {
        {"18446744073709551615", "more than lutra reads"},
        {"18446744073709551616", "expected 'element NAME COUNT'"},  /* 2^64: ERANGE */
        {"99999999999999999999999", "expected 'element NAME COUNT'"},
        {"4000000000", "more than lutra reads"},
        {"1000000", "has 1000000 items but no properties"},
        {"+5", "expected 'element NAME COUNT'"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[512];
        snprintf(text, sizeof text,
                 "ply\nformat binary_little_endian 1.0\nelement empty %s\nelement vertex 3\nproperty float x\n"
                 "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
                 cases[i].count);
        lt_mesh m;
        char err[256] = "";
        double t0 = now_s();
        assert_int_equal(lt_mesh_parse_ply("c.ply", (const unsigned char *)text, strlen(text), &m, err, sizeof err), -1);
        assert_true(now_s() - t0 < 1.0);
        EXPECT_ERR(err, cases[i].want);
    }
    /* an empty element with count 0 is legal and harmless */
    const char ok[] = "ply\nformat ascii 1.0\nelement empty 0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    lt_mesh m;
    char err[256];
    if (lt_mesh_parse_ply("ok.ply", (const unsigned char *)ok, sizeof ok - 1, &m, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(m.nt, 1);
    lt_mesh_free(&m);
}

/* Normals and uvs are stored as floats and shaded: NaN or beyond float range is refused, as
 * positions always were (a NaN normal rendered NaN pixels). */
static void test_ply_finite_attributes(void **st)
{
    (void)st;
    static const struct { const char *props, *row, *want; } cases[] = {
        {"property float nx\nproperty float ny\nproperty float nz\n", "0 nan 1", "vertex 1: normal is not a finite float"},
        {"property double nx\nproperty double ny\nproperty double nz\n", "0 0 1e39", "vertex 1: normal is not a finite float"},
        {"property float u\nproperty float v\n", "inf 0", "vertex 1: texture coordinate is not a finite float"},
        {"property double x2\n", "1e39", NULL}, /* an unused property may hold anything */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[1024];
        snprintf(text, sizeof text,
                 "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n%s"
                 "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                 "0 0 0 %s\n1 0 0 %s\n0 1 0 %s\n3 0 1 2\n",
                 cases[i].props, i == 2 ? "0 0" : i == 3 ? "0" : "0 0 1", cases[i].row, i == 2 ? "0 0" : i == 3 ? "0" : "0 0 1");
        lt_mesh m;
        char err[256] = "";
        int rc = lt_mesh_parse_ply("f.ply", (const unsigned char *)text, strlen(text), &m, err, sizeof err);
        if (!cases[i].want) {
            if (rc != 0) fail_msg("case %zu: %s", i, err);
            lt_mesh_free(&m);
            continue;
        }
        assert_int_equal(rc, -1);
        EXPECT_ERR(err, cases[i].want);
    }
}

/* ---- EXR ---- */

/* Sets the dataWindow box of a small EXR to 0,0..w-1,h-1 in place. */
static void patch_data_window(const char *path, int w, int h)
{
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    unsigned char buf[4096];
    size_t n = fread(buf, 1, sizeof buf, f);
    const char key[] = "dataWindow\0box2i";
    unsigned char *p = NULL;
    for (size_t i = 0; i + sizeof key + 20 < n && !p; i++)
        if (memcmp(buf + i, key, sizeof key) == 0) p = buf + i + sizeof key + 4; /* skip the size field */
    assert_non_null(p);
    int32_t box[4] = {0, 0, w - 1, h - 1};
    memcpy(p, box, sizeof box); /* EXR is little-endian, so is every host lutra's host tests run on */
    assert_int_equal(fseek(f, (long)(p - buf), SEEK_SET), 0);
    assert_int_equal(fwrite(box, 1, sizeof box, f), sizeof box);
    assert_int_equal(fclose(f), 0);
}

/* The header's data window was allocated (and zeroed) before checking that the file holds it:
 * a few hundred bytes cost 3 GB and seconds. Now the chunks are checked first. */
static void test_exr_window_before_alloc(void **st)
{
    (void)st;
    static const char *const comps[] = {"none", "zip", "piz", "rle", "b44"};
    for (size_t c = 0; c < sizeof comps / sizeof comps[0]; c++)
        for (int tiled = 0; tiled < 2; tiled++) {
            lt_image im;
            assert_int_equal(lt_image_alloc(&im, 8, 8), 0);
            for (int i = 0; i < 8 * 8 * 3; i++) im.rgb[i] = 0.25f;
            char err[1024];
            lt_exr_write_opts o = {comps[c], tiled ? 8 : 0};
            const char *path = tpath("win.exr");
            if (lt_io_write_exr_image(path, &im, LT_EXR_HALF, 0, &o, err, sizeof err) != 0) fail_msg("%s", err);
            lt_image_free(&im);
            patch_data_window(path, 16384, 16384); /* 2^28 pixels: the largest window lutra accepts */
            struct stat sb;
            assert_int_equal(stat(path, &sb), 0);
            assert_true(sb.st_size < 4000);
            lt_mem_reset_peak();
            size_t before = lt_mem_get_stats().current;
            double t0 = now_s();
            lt_io_image_info info;
            assert_int_equal(lt_io_load_image(path, &im, &info, err, sizeof err), -1);
            double dt = now_s() - t0;
            if (!strstr(err, "truncated or corrupt EXR") && !strstr(err, "bad tile description"))
                fail_msg("%s %s: %s", comps[c], tiled ? "tiled" : "scanline", err);
            assert_true(lt_mem_get_stats().peak - before < ((size_t)16 << 20));
            assert_true(dt < 2.0);
            assert_int_equal(lt_mem_get_stats().current, before);
        }
}

/* The chunk check must not refuse valid files: a constant image compresses best, so each
 * compression's constant 1024x1024 (and a zero one) still loads, exactly. */
static void test_exr_compressible_still_loads(void **st)
{
    (void)st;
    static const char *const comps[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a"};
    lt_image im;
    assert_int_equal(lt_image_alloc(&im, 1024, 1024), 0);
    for (int v = 0; v < 2; v++) {
        for (size_t i = 0; i < (size_t)1024 * 1024 * 3; i++) im.rgb[i] = v ? 0.5f : 0.0f;
        for (size_t c = 0; c < sizeof comps / sizeof comps[0]; c++) {
            char err[1024];
            lt_exr_write_opts o = {comps[c], 0};
            if (lt_io_write_exr_image(tpath("const.exr"), &im, LT_EXR_HALF, 0, &o, err, sizeof err) != 0) fail_msg("%s", err);
            lt_image back;
            if (lt_io_load_image(tpath("const.exr"), &back, NULL, err, sizeof err) != 0) fail_msg("%s: %s", comps[c], err);
            assert_int_equal(back.w, 1024);
            assert_true(back.rgb[12345] == (v ? 0.5f : 0.0f));
            lt_image_free(&back);
        }
        for (int d = 0; d < 2; d++) { /* DWAA / DWAB through ImfCRgbaFile */
            char err[1024];
            const char *name = d ? "dwab" : "dwaa";
            if (lt_io_write_exr_rgba_half(tpath("const.exr"), &im, lt_io_exr_compression_parse(name), err, sizeof err) != 0)
                fail_msg("%s", err);
            lt_image back;
            if (lt_io_load_image(tpath("const.exr"), &back, NULL, err, sizeof err) != 0) fail_msg("%s: %s", name, err);
            assert_int_equal(back.h, 1024);
            lt_image_free(&back);
        }
    }
    lt_image_free(&im);
}

/* ---- .ltlm ---- */

static void put32(unsigned char *b, uint32_t v) { for (int i = 0; i < 4; i++) b[i] = (unsigned char)(v >> (8 * i)); }
static void put64(unsigned char *b, uint64_t v) { for (int i = 0; i < 8; i++) b[i] = (unsigned char)(v >> (8 * i)); }

/* A 178-byte file naming 16 levels of 8192^2 cost about 900 MB before "truncated". */
static void test_ltlm_before_alloc(void **st)
{
    (void)st;
    unsigned char h[178];
    memset(h, 0, sizeof h);
    memcpy(h, "LTLMAP\0\1", 8);
    put32(h + 8, LT_LFMT_RGBE8);
    put32(h + 12, 16);
    uint64_t texels = 0;
    for (int k = 0; k < 16; k++) {
        put32(h + 24 + 4 * k, 8192);
        texels += 8194ull * 8194ull;
    }
    put64(h + 152, texels);
    put64(h + 160, texels * 4);
    write_bytes(tpath("big.ltlm"), h, sizeof h);
    lt_lmap m;
    char err[512];
    lt_mem_reset_peak();
    size_t before = lt_mem_get_stats().current;
    assert_int_equal(lt_io_read_lmap(tpath("big.ltlm"), &m, NULL, NULL, err, sizeof err), -1);
    EXPECT_ERR(err, "truncated data");
    assert_true(lt_mem_get_stats().peak - before < ((size_t)1 << 20));

    /* a well-formed map whose texel is NaN (valid checksum) is refused */
    lt_lmap ok;
    int sizes[1] = {2};
    assert_int_equal(lt_lmap_alloc(&ok, LT_LFMT_F32, 1, sizes), 0);
    float *px = ok.data;
    px[7] = NAN;
    assert_int_equal(lt_io_write_lmap(tpath("nan.ltlm"), &ok, LT_LMAP_KIND_SPEC, 0.0f, err, sizeof err), 0);
    assert_int_equal(lt_io_read_lmap(tpath("nan.ltlm"), &m, NULL, NULL, err, sizeof err), -1);
    EXPECT_ERR(err, "texel 2 is not a finite non-negative radiance");
    px[7] = 0.5f;
    assert_int_equal(lt_io_write_lmap(tpath("ok.ltlm"), &ok, LT_LMAP_KIND_SPEC, 0.0f, err, sizeof err), 0);
    if (lt_io_read_lmap(tpath("ok.ltlm"), &m, NULL, NULL, err, sizeof err) != 0) fail_msg("%s", err);
    assert_memory_equal(m.data, ok.data, lt_lmap_bytes(&ok));
    lt_lmap_free(&m);
    /* trailing bytes */
    FILE *f = fopen(tpath("ok.ltlm"), "ab");
    fputc(0, f);
    fclose(f);
    assert_int_equal(lt_io_read_lmap(tpath("ok.ltlm"), &m, NULL, NULL, err, sizeof err), -1);
    EXPECT_ERR(err, "trailing bytes");
    lt_lmap_free(&ok);
}

/* ---- scene values are checked as the float that is stored ---- */

static void test_scene_float_ranges(void **st)
{
    (void)st;
    char err[512];
    lt_scene sc;
    /* 1e-50 passed (0, 180) as a double and was stored as 0: a background-only image */
    const char fov[] = "camera eye 0 0 5 target 0 0 0 fov 1e-50\nmaterial m\nmesh s sphere 8\ninstance s m\n";
    assert_int_equal(lt_scene_parse("f.scene", fov, sizeof fov - 1, NULL, &sc, err, sizeof err), -1);
    EXPECT_ERR(err, "f.scene:1:35: fov 1e-50 (stored as the float 0) is outside (0, 180)");
    const char fov2[] = "camera eye 0 0 5 target 0 0 0 fov 179.999999999\nmaterial m\nmesh s sphere 8\ninstance s m\n";
    assert_int_equal(lt_scene_parse("f.scene", fov2, sizeof fov2 - 1, NULL, &sc, err, sizeof err), -1);
    EXPECT_ERR(err, "stored as the float 180");
    const char near[] = "camera eye 0 0 5 target 0 0 0 near 1e-46 far 10\nmaterial m\nmesh s sphere 8\ninstance s m\n";
    assert_int_equal(lt_scene_parse("f.scene", near, sizeof near - 1, NULL, &sc, err, sizeof err), -1);
    EXPECT_ERR(err, "near 1e-46 (stored as the float 0)");
    /* scale 1e-6 is stored as 9.99999997e-07, which `dump scene` writes: it must parse again */
    const char scale[] = "material m\nmesh s sphere 8\ninstance s m scale 1e-6\n";
    if (lt_scene_parse("s.scene", scale, sizeof scale - 1, NULL, &sc, err, sizeof err) != 0) fail_msg("%s", err);
    char *text = NULL;
    size_t tn = 0;
    FILE *mf = open_memstream(&text, &tn);
    assert_non_null(mf);
    assert_int_equal(lt_scene_write(mf, &sc), 0);
    fclose(mf);
    assert_non_null(strstr(text, "scale 9.99999997e-07"));
    lt_scene again;
    if (lt_scene_parse("again.scene", text, tn, NULL, &again, err, sizeof err) != 0) fail_msg("%s\n%s", err, text);
    assert_true(again.instances[0].scale[0] == sc.instances[0].scale[0]);
    assert_true(again.instances[0].scale[0] == 1e-6f);
    lt_scene_free(&again);
    lt_scene_free(&sc);
    free(text);
    const char tiny[] = "material m\nmesh s sphere 8\ninstance s m scale 9.9e-7\n";
    assert_int_equal(lt_scene_parse("s.scene", tiny, sizeof tiny - 1, NULL, &sc, err, sizeof err), -1);
    EXPECT_ERR(err, "scale 9.9e-07 is outside 1e-6..1e6");
}

/* ---- .lut ---- */

static void make_table(lt_tab *t, lt_tab_format f)
{
    lt_tab_axis ax[2] = {{LT_P_MU, LT_MAP_LINEAR, 4, 0.0f, 1.0f}, {LT_P_S, LT_MAP_SQUARE, 3, 0.0f, 1.0f}};
    assert_int_equal(lt_tab_alloc(t, LT_TQ_E, f, 2, ax), 0);
    double v[12];
    for (int i = 0; i < 12; i++) v[i] = 0.05 + 0.08 * i;
    lt_tab_store(t, v, 0);
}

/* Re-sums both checksums after an edit, as another tool writing the format would. */
static void resum(unsigned char *p, size_t n)
{
    uint32_t d = lt_tab_crc32(p + LT_TAB_HEADER_SIZE, n - LT_TAB_HEADER_SIZE);
    put32(p + 160, d);
    put32(p + 164, lt_tab_crc32(p, 164));
}

static void test_lut_values(void **st)
{
    (void)st;
    char err[512];
    for (int f = 0; f < LT_TAB_FORMATS; f++) {
        lt_tab t, back;
        make_table(&t, (lt_tab_format)f);
        void *buf;
        size_t len;
        assert_int_equal(lt_tab_encode(&t, &buf, &len, err, sizeof err), 0);
        /* round trip: same header fields and bytes */
        if (lt_tab_decode(buf, len, &back, err, sizeof err) != 0) fail_msg("%s", err);
        assert_int_equal(back.count, t.count);
        assert_memory_equal(back.data, t.data, t.bytes);
        assert_true(back.scale == t.scale && back.offset == t.offset);
        lt_tab_free(&back);
        unsigned char *p = buf;
        /* NaN decode scale with valid checksums */
        float nanf_ = NAN;
        memcpy(p + 128, &nanf_, 4);
        resum(p, len);
        assert_int_equal(lt_tab_decode(buf, len, &back, err, sizeof err), -1);
        EXPECT_ERR(err, "decode scale");
        float one = 1.0f;
        memcpy(p + 128, &one, 4);
        /* absurd offset: every value decodes to 1e30 */
        float big = 1e30f;
        memcpy(p + 132, &big, 4);
        resum(p, len);
        assert_int_equal(lt_tab_decode(buf, len, &back, err, sizeof err), -1);
        float zero = 0.0f;
        memcpy(p + 132, &zero, 4);
        /* axis range outside the parameter's domain */
        float lo = -5.0f;
        memcpy(p + 32 + 12, &lo, 4);
        resum(p, len);
        assert_int_equal(lt_tab_decode(buf, len, &back, err, sizeof err), -1);
        EXPECT_ERR(err, "axis 0 (mu) range -5..1 is outside 0..1");
        memcpy(p + 32 + 12, &zero, 4);
        resum(p, len);
        if (lt_tab_decode(buf, len, &back, err, sizeof err) != 0) fail_msg("restored: %s", err);
        lt_tab_free(&back);
        /* a NaN element (f32 and f16 only can hold one) */
        if (f == LT_TAB_F32 || f == LT_TAB_F16) {
            unsigned char *d = p + LT_TAB_HEADER_SIZE + 5 * lt_tab_format_size((lt_tab_format)f);
            if (f == LT_TAB_F32) memcpy(d, &nanf_, 4);
            else d[0] = 0x00, d[1] = 0x7e;
            resum(p, len);
            assert_int_equal(lt_tab_decode(buf, len, &back, err, sizeof err), -1);
            EXPECT_ERR(err, "element 5 decodes to nan");
        }
        /* fuzz_lut finding: junk in an unused axis slot (ndims is 2 here), re-summed, was accepted
         * and re-encoded as zeros */
        p[32 + 20 * 3 + 15] = 0x24;
        resum(p, len);
        assert_int_equal(lt_tab_decode(buf, len, &back, err, sizeof err), -1);
        EXPECT_ERR(err, "unused axis 3 is not zero (byte 107)");
        p[32 + 20 * 3 + 15] = 0;
        /* fixed value NaN */
        memcpy(p + 112 + 8, &nanf_, 4);
        resum(p, len);
        assert_int_equal(lt_tab_decode(buf, len, &back, err, sizeof err), -1);
        lt_free(buf);
        lt_tab_free(&t);
    }
    /* /dev/zero and a directory: no unbounded read */
    lt_tab t;
    lt_mem_reset_peak();
    size_t before = lt_mem_get_stats().current;
    assert_int_equal(lt_tab_read("/dev/zero", &t, err, sizeof err), -1);
    EXPECT_ERR(err, "bad magic");
    assert_true(lt_mem_get_stats().peak - before < 4096);
    assert_int_equal(lt_tab_read(tmpdir, &t, err, sizeof err), -1);
    EXPECT_ERR(err, "is a directory");
    /* a 168-byte header claiming 2 GiB of data: the reader allocated the claim before reading */
    unsigned char h[LT_TAB_HEADER_SIZE];
    memset(h, 0, sizeof h);
    memcpy(h, "LUTRATAB", 8);
    put64(h + 144, (uint64_t)1 << 31);
    write_bytes(tpath("claim.lut"), h, sizeof h);
    lt_mem_reset_peak();
    assert_int_equal(lt_tab_read(tpath("claim.lut"), &t, err, sizeof err), -1);
    assert_true(lt_mem_get_stats().peak - before < ((size_t)1 << 17));
    /* file round trip */
    lt_tab a, b;
    make_table(&a, LT_TAB_U16);
    assert_int_equal(lt_tab_write(tpath("a.lut"), &a, err, sizeof err), 0);
    if (lt_tab_read(tpath("a.lut"), &b, err, sizeof err) != 0) fail_msg("%s", err);
    assert_memory_equal(a.data, b.data, a.bytes);
    lt_tab_free(&b);
    FILE *f = fopen(tpath("a.lut"), "ab");
    fputc(0, f);
    fclose(f);
    assert_int_equal(lt_tab_read(tpath("a.lut"), &b, err, sizeof err), -1);
    EXPECT_ERR(err, "1 trailing bytes");
    lt_tab_free(&a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_caps),
        cmocka_unit_test(test_check_outputs),
        cmocka_unit_test(test_sidecar_version),
        cmocka_unit_test(test_ply_half_uv),
        cmocka_unit_test(test_ply_counts),
        cmocka_unit_test(test_ply_finite_attributes),
        cmocka_unit_test(test_exr_window_before_alloc),
        cmocka_unit_test(test_exr_compressible_still_loads),
        cmocka_unit_test(test_ltlm_before_alloc),
        cmocka_unit_test(test_scene_float_ranges),
        cmocka_unit_test(test_lut_values),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
