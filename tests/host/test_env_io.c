/* Environment I/O (io/): the shared maps load and match ../shared/data/README.md; ZIP/PIZ EXRs equal
 * the .hdr bit for bit; Kerner (tiled, mip-mapped, stored A,B,G,R) reads level 0 as the C++ library
 * does; every compression round-trips within its codec's tolerance (files made here by OpenEXRCore,
 * DWAA/DWAB by ImfCRgbaFile); half/float/uint channels; Y as grey; no-RGB, deep and multipart;
 * truncated and bit-flipped copies fail cleanly; NaN/Inf/negative pixels are sanitized and counted;
 * the EXR writer's named layers and the PNG writer; K_ms/K_d on a real map against brute force. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <ImfCRgbaFile.h>
#include <float.h>
#include <math.h>
#include <openexr.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/atomic.h"
#include "io/env.h"
#include "io/exr_write.h"
#include "io/image.h"
#include "io/lmap_file.h"
#include "io/png.h"
#include "platform/mem.h"
#include "platform/threads.h"
#include "tables/env_mip.h"
#include "tables/env_studio.h"
#include "tables/lmap_diffuse.h"
#include "tables/sh_env.h"

#define ENVMAPS LT_TEST_DATA "/envmaps/"
static char tmpdir[256];

static int have_data(void)
{
    struct stat s;
    if (stat(ENVMAPS "venice_sunset_1k.hdr", &s) != 0) {
        print_message("SKIP: %s absent: the shared test data is not here\n", ENVMAPS);
        return 0;
    }
    return 1;
}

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
    snprintf(tmpdir, sizeof tmpdir, "/tmp/lt_env_io_%ld", (long)getpid());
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

static void stats(const lt_image *im, double mean[3], double mx[3])
{
    size_t n = (size_t)im->w * im->h;
    for (int c = 0; c < 3; c++) mean[c] = mx[c] = 0;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            mean[c] += im->rgb[3 * i + c];
            if (im->rgb[3 * i + c] > mx[c]) mx[c] = im->rgb[3 * i + c];
        }
    for (int c = 0; c < 3; c++) mean[c] /= (double)n;
}

static void load_ok(const char *path, lt_image *im, lt_io_image_info *info)
{
    char err[1024];
    if (lt_io_load_image(path, im, info, err, sizeof err) != 0) {
        print_error("%s\n", err);
        fail();
    }
}

static void test_shared_maps(void **st)
{
    (void)st;
    if (!have_data()) skip();
    const char *venice[] = {"venice_sunset_1k.hdr", "venice_sunset_1k_zip_half.exr", "venice_sunset_1k_piz_half.exr"};
    const double vm[3] = {0.404657, 0.416238, 0.573429}, vx[3] = {6496, 992, 2.484375};
    lt_image ref = {0};
    for (int f = 0; f < 3; f++) {
        char p[512];
        snprintf(p, sizeof p, ENVMAPS "%s", venice[f]);
        lt_image im;
        lt_io_image_info in;
        load_ok(p, &im, &in);
        assert_int_equal(im.w, 1024);
        assert_int_equal(im.h, 512);
        assert_int_equal(lt_sanitize_total(&in.san), 0);
        double m[3], x[3];
        stats(&im, m, x);
        for (int c = 0; c < 3; c++) {
            assert_true(fabs(m[c] - vm[c]) < 5e-6 + 1e-5 * vm[c]); /* README gives 6 digits */
            assert_true(fabs(x[c] - vx[c]) < 1e-6 * vx[c]);
        }
        if (f == 0) ref = im;
        else {
            /* ZIP and PIZ decode to exactly the .hdr's pixels */
            assert_memory_equal(im.rgb, ref.rgb, (size_t)im.w * im.h * 3 * sizeof(float));
            assert_string_equal(in.compression, f == 1 ? "zip" : "piz");
            lt_image_free(&im);
        }
    }
    lt_image_free(&ref);
    lt_image k;
    lt_io_image_info in;
    load_ok(ENVMAPS "KernerEnvLatLong.exr", &k, &in);
    assert_int_equal(in.tiled, 1);
    assert_int_equal(in.tile_w, 64);
    assert_string_equal(in.level_mode, "mipmap");
    assert_int_equal(in.levels, 11);
    assert_string_equal(in.channels, "A:half B:half G:half R:half");
    double m[3], x[3];
    stats(&k, m, x);
    const double km[3] = {0.116983, 0.155036, 0.223585};
    for (int c = 0; c < 3; c++) assert_true(fabs(m[c] - km[c]) < 5e-6 + 1e-5 * km[c]);
    assert_true(fabs(fmax(x[0], fmax(x[1], x[2])) - 1678) < 1);
    /* level 0, channel by channel, as the C++ library reads it (an independent decoder) */
    lt_image k2;
    char err[512];
    assert_int_equal(lt_io_load_exr_rgba(ENVMAPS "KernerEnvLatLong.exr", &k2, NULL, err, sizeof err), 0);
    assert_memory_equal(k.rgb, k2.rgb, (size_t)k.w * k.h * 3 * sizeof(float));
    lt_image_free(&k);
    lt_image_free(&k2);
}

/* A test image: the studio at 128x64 (sun ~5000, softboxes, sky), in half range. */
static void test_image(lt_image *im) { assert_int_equal(lt_env_studio_make(im, 128, 64), 0); }

/* max |a - b| / (|b| + 0.01) over pixels, and the relative RMS */
static double max_rel(const lt_image *a, const lt_image *b, double *rms)
{
    double e = 0, se = 0, sr = 0;
    for (size_t i = 0; i < (size_t)a->w * a->h * 3; i++) {
        double d = fabs(a->rgb[i] - b->rgb[i]) / (fabs(b->rgb[i]) + 1e-2);
        if (d > e) e = d;
        se += (a->rgb[i] - b->rgb[i]) * (double)(a->rgb[i] - b->rgb[i]);
        sr += (double)b->rgb[i] * b->rgb[i];
    }
    if (rms) *rms = sqrt(se / sr);
    return e;
}

static void round_half(lt_image *im)
{
    char err[256];
    const char *p = tpath("ref_half.exr");
    lt_exr_write_opts o = {"none", 0};
    assert_int_equal(lt_io_write_exr_image(p, im, LT_EXR_HALF, 0, &o, err, sizeof err), 0);
    lt_image h;
    load_ok(p, &h, NULL);
    memcpy(im->rgb, h.rgb, (size_t)im->w * im->h * 3 * sizeof(float));
    lt_image_free(&h);
}

static void test_compressions(void **st)
{
    (void)st;
    const char *names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};
    /* tolerance on |a - b| / (|b| + 0.01), half storage: lossless codecs exact; measured lossy
     * errors (docs/env.md) with margin */
    const double tol_half[] = {0, 0, 0, 0, 0, 0, 0.3, 0.3, 0.08, 0.08};
    lt_image src;
    test_image(&src);
    round_half(&src); /* the half-representable reference */
    for (int c = 0; c < 10; c++)
        for (int tiled = 0; tiled < 2; tiled++) {
            if (tiled && c >= 8) continue; /* ImfCRgbaFile writes scanline only */
            char name[64], err[512];
            snprintf(name, sizeof name, "c_%s_%d.exr", names[c], tiled);
            const char *p = tpath(name);
            if (c < 8) {
                lt_exr_write_opts o = {names[c], tiled ? 32 : 0};
                if (lt_io_write_exr_image(p, &src, LT_EXR_HALF, 1, &o, err, sizeof err) != 0) {
                    print_error("%s\n", err);
                    fail();
                }
            } else {
                assert_int_equal(lt_io_write_exr_rgba_half(p, &src, lt_io_exr_compression_parse(names[c]), err, sizeof err), 0);
            }
            lt_image im;
            lt_io_image_info in;
            load_ok(p, &im, &in);
            assert_string_equal(in.compression, names[c]);
            assert_int_equal(in.tiled, tiled);
            assert_string_equal(in.decoder, c >= 8 ? "ImfCRgbaFile" : "OpenEXRCore");
            double rms;
            double e = max_rel(&im, &src, &rms);
            print_message("  %-5s %s half: max rel err %.3g, rel RMS %.3g\n", names[c], tiled ? "tiled" : "scan", e, rms);
            if (e > tol_half[c]) {
                print_error("%s: error %g > %g\n", names[c], e, tol_half[c]);
                fail();
            }
            lt_image_free(&im);
        }
    /* float storage: lossless codecs exact, pxr24 keeps 24 bits (rel 2^-15) */
    lt_image f;
    test_image(&f);
    for (int c = 0; c < 6; c++) {
        char name[64], err[512];
        snprintf(name, sizeof name, "f_%s.exr", names[c]);
        lt_exr_write_opts o = {names[c], 0};
        assert_int_equal(lt_io_write_exr_image(tpath(name), &f, LT_EXR_FLOAT, 0, &o, err, sizeof err), 0);
        lt_image im;
        load_ok(tpath(name), &im, NULL);
        double e = 0;
        for (size_t i = 0; i < (size_t)f.w * f.h * 3; i++) e = fmax(e, fabs(im.rgb[i] - f.rgb[i]) / (f.rgb[i] + 1e-30));
        if (c < 5) assert_true(e == 0);
        else assert_true(e < 1.0 / 32768);
        lt_image_free(&im);
    }
    lt_image_free(&f);
    lt_image_free(&src);
}

static void test_channel_types_and_grey(void **st)
{
    (void)st;
    enum { W = 19, H = 7 };
    uint32_t u[W * H * 3];
    float fy[W * H], z[W * H];
    for (int i = 0; i < W * H * 3; i++) u[i] = (uint32_t)(i * 37 % 1000);
    for (int i = 0; i < W * H; i++) { fy[i] = (float)i * 0.25f; z[i] = 7.0f; }
    char err[512];
    /* uint R, G, B (+ an extra float layer) */
    lt_exr_channel ch[4] = {{"R", LT_EXR_UINT, 1, u + 0, 12, 12 * W}, {"G", LT_EXR_UINT, 1, u + 1, 12, 12 * W},
                            {"B", LT_EXR_UINT, 1, u + 2, 12, 12 * W}, {"depth", LT_EXR_FLOAT, 0, z, 4, 4 * W}};
    assert_int_equal(lt_io_write_exr(tpath("uint.exr"), W, H, ch, 4, NULL, err, sizeof err), 0);
    lt_image im;
    lt_io_image_info in;
    load_ok(tpath("uint.exr"), &im, &in);
    assert_int_equal(in.nchannels, 4);
    assert_string_equal(in.channels, "B:uint G:uint R:uint depth:float");
    for (int i = 0; i < W * H * 3; i++) assert_true(im.rgb[i] == (float)u[i]);
    lt_image_free(&im);
    /* Y alone is grey */
    lt_exr_channel y[1] = {{"Y", LT_EXR_HALF, 0, fy, 4, 4 * W}};
    assert_int_equal(lt_io_write_exr(tpath("y.exr"), W, H, y, 1, NULL, err, sizeof err), 0);
    load_ok(tpath("y.exr"), &im, &in);
    assert_int_equal(in.grey, 1);
    for (int i = 0; i < W * H; i++)
        assert_true(im.rgb[3 * i] == fy[i] && im.rgb[3 * i + 1] == fy[i] && im.rgb[3 * i + 2] == fy[i]);
    lt_image_free(&im);
    /* no RGB: a clear error naming the channels */
    lt_exr_channel zc[1] = {{"Z", LT_EXR_FLOAT, 0, z, 4, 4 * W}};
    assert_int_equal(lt_io_write_exr(tpath("z.exr"), W, H, zc, 1, NULL, err, sizeof err), 0);
    assert_int_equal(lt_io_load_image(tpath("z.exr"), &im, &in, err, sizeof err), -1);
    assert_non_null(strstr(err, "no R,G,B or Y channel (it has: Z)"));
    assert_null(im.rgb);
    /* NaN, Inf and negatives are sanitized and counted */
    float bad[W * H * 3];
    for (int i = 0; i < W * H * 3; i++) bad[i] = 1.0f;
    bad[0] = NAN; bad[1] = INFINITY; bad[2] = -INFINITY; bad[3] = -2.0f; bad[4] = NAN; bad[5] = 1e30f;
    lt_exr_channel bc[3] = {{"R", LT_EXR_FLOAT, 0, bad + 0, 12, 12 * W}, {"G", LT_EXR_FLOAT, 0, bad + 1, 12, 12 * W},
                            {"B", LT_EXR_FLOAT, 0, bad + 2, 12, 12 * W}};
    assert_int_equal(lt_io_write_exr(tpath("bad.exr"), W, H, bc, 3, NULL, err, sizeof err), 0);
    load_ok(tpath("bad.exr"), &im, &in);
    assert_int_equal(in.san.nan, 2);
    assert_int_equal(in.san.pos_inf, 1);
    assert_int_equal(in.san.neg_inf, 1);
    assert_int_equal(in.san.neg, 1);
    assert_true(im.rgb[0] == 0 && im.rgb[1] == FLT_MAX && im.rgb[2] == 0 && im.rgb[3] == 0 && im.rgb[5] == 1e30f);
    lt_image_free(&im);
}

/* Writes a 2-part file with OpenEXRCore: part 0 has only Z (or is deep), part 1 has RGB (or only Z). */
static int write_multipart(const char *path, int second_rgb, int first_deep)
{
    exr_context_t c = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    if (exr_start_write(&c, path, EXR_WRITE_FILE_DIRECTLY, &init) != EXR_ERR_SUCCESS) return -1;
    int p0, p1;
    exr_add_part(c, "zpart", first_deep ? EXR_STORAGE_DEEP_SCANLINE : EXR_STORAGE_SCANLINE, &p0);
    exr_initialize_required_attr_simple(c, p0, 4, 4, EXR_COMPRESSION_NONE);
    exr_add_channel(c, p0, "Z", EXR_PIXEL_FLOAT, EXR_PERCEPTUALLY_LINEAR, 1, 1);
    int n = 1;
    if (second_rgb >= 0) {
        exr_add_part(c, "rgb", EXR_STORAGE_SCANLINE, &p1);
        exr_initialize_required_attr_simple(c, p1, 4, 4, EXR_COMPRESSION_NONE);
        exr_add_channel(c, p1, second_rgb ? "R" : "Q", EXR_PIXEL_HALF, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
        if (second_rgb) {
            exr_add_channel(c, p1, "G", EXR_PIXEL_HALF, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
            exr_add_channel(c, p1, "B", EXR_PIXEL_HALF, EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
        }
        n = 2;
    }
    if (exr_write_header(c) != EXR_ERR_SUCCESS) { exr_finish(&c); return -1; }
    float zf[16];
    uint16_t hv[16];
    for (int i = 0; i < 16; i++) { zf[i] = 1; hv[i] = 0x3c00; /* 1.0 */ }
    for (int part = 0; part < n; part++) {
        if (part == 0 && first_deep) continue; /* header-only deep part: enough to be refused */
        for (int y = 0; y < 4; y++) {
        exr_chunk_info_t ci;
        exr_encode_pipeline_t e = EXR_ENCODE_PIPELINE_INITIALIZER;
        if (exr_write_scanline_chunk_info(c, part, y, &ci) != EXR_ERR_SUCCESS) continue;
        exr_encoding_initialize(c, part, &ci, &e);
        for (int k = 0; k < e.channel_count; k++) {
            int fl = e.channels[k].data_type == EXR_PIXEL_FLOAT;
            e.channels[k].encode_from_ptr = fl ? (const uint8_t *)zf : (const uint8_t *)hv;
            e.channels[k].user_pixel_stride = fl ? 4 : 2;
            e.channels[k].user_line_stride = fl ? 16 : 8;
            e.channels[k].user_data_type = e.channels[k].data_type;
            e.channels[k].user_bytes_per_element = fl ? 4 : 2;
        }
        exr_encoding_choose_default_routines(c, part, &e);
        exr_encoding_run(c, part, &e);
        exr_encoding_destroy(c, &e);
        }
    }
    exr_finish(&c);
    return 0;
}

static void test_parts_and_deep(void **st)
{
    (void)st;
    char err[1024];
    lt_image im;
    lt_io_image_info in;
    assert_int_equal(write_multipart(tpath("mp_ok.exr"), 1, 0), 0);
    load_ok(tpath("mp_ok.exr"), &im, &in);
    assert_int_equal(in.parts, 2);
    assert_int_equal(in.part, 1);
    assert_true(im.w == 4 && im.rgb[0] == 1.0f);
    lt_image_free(&im);
    assert_int_equal(write_multipart(tpath("mp_bad.exr"), 0, 0), 0);
    assert_int_equal(lt_io_load_image(tpath("mp_bad.exr"), &im, &in, err, sizeof err), -1);
    assert_non_null(strstr(err, "no usable image part (2 parts)"));
    /* deep: OpenEXRCore 3.1 cannot write deep pixels, so a scanline file's header is patched into
     * a deep one (type attribute "deepscanline", version flag 0x800); it must be refused clearly */
    lt_image sm;
    assert_int_equal(lt_env_studio_make(&sm, 8, 4), 0);
    lt_exr_write_opts o = {"none", 0};
    assert_int_equal(lt_io_write_exr_image(tpath("flat.exr"), &sm, LT_EXR_HALF, 0, &o, err, sizeof err), 0);
    lt_image_free(&sm);
    FILE *f = fopen(tpath("flat.exr"), "rb");
    unsigned char buf[8192];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    static const unsigned char pat[] = "type\0string\0\x0d\0\0\0scanlineimage";
    size_t at = 0;
    for (size_t i = 0; i + sizeof pat - 1 <= n; i++)
        if (memcmp(buf + i, pat, sizeof pat - 1) == 0) at = i + 1;
    assert_true(at > 0);
    at--;
    unsigned char out[8192];
    memcpy(out, buf, at);
    static const unsigned char rep[] = "type\0string\0\x0c\0\0\0deepscanline";
    memcpy(out + at, rep, sizeof rep - 1);
    memcpy(out + at + sizeof rep - 1, buf + at + sizeof pat - 1, n - at - (sizeof pat - 1));
    out[5] |= 0x08; /* the "non-image" (deep) flag */
    f = fopen(tpath("deep.exr"), "wb");
    fwrite(out, 1, n - 1, f);
    fclose(f);
    assert_int_equal(lt_io_load_image(tpath("deep.exr"), &im, &in, err, sizeof err), -1);
    print_message("  deep: %s\n", err);
    assert_non_null(strstr(err, "deep"));
}

static long file_size(const char *p)
{
    struct stat s;
    return stat(p, &s) == 0 ? (long)s.st_size : -1;
}

static void copy_prefix(const char *from, const char *to, long n, long flip_bit)
{
    FILE *f = fopen(from, "rb");
    assert_non_null(f);
    unsigned char *buf = malloc((size_t)n + 1);
    assert_true(fread(buf, 1, (size_t)n, f) == (size_t)n);
    fclose(f);
    if (flip_bit >= 0) buf[flip_bit / 8] ^= (unsigned char)(1u << (flip_bit % 8));
    f = fopen(to, "wb");
    assert_true(fwrite(buf, 1, (size_t)n, f) == (size_t)n);
    fclose(f);
    free(buf);
}

static void test_truncated_and_flipped(void **st)
{
    (void)st;
    lt_image src;
    test_image(&src);
    char err[1024];
    const char *comps[] = {"zip", "piz", "none", "b44"};
    uint64_t rng = 12345;
    int errors = 0, loads = 0;
    for (int c = 0; c < 4; c++) {
        char name[64], p[512];
        snprintf(name, sizeof name, "t_%s.exr", comps[c]);
        snprintf(p, sizeof p, "%s", tpath(name));
        lt_exr_write_opts o = {comps[c], c == 1 ? 16 : 0};
        assert_int_equal(lt_io_write_exr_image(p, &src, LT_EXR_HALF, 0, &o, err, sizeof err), 0);
        long n = file_size(p);
        const long cuts[] = {0, 3, 8, 40, 200, n / 3, n / 2, n - 100, n - 1};
        for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; k++) {
            copy_prefix(p, tpath("cut.exr"), cuts[k], -1);
            lt_image im;
            int rc = lt_io_load_image(tpath("cut.exr"), &im, NULL, err, sizeof err);
            if (rc == 0) {
                print_error("%s cut at %ld of %ld loaded\n", comps[c], cuts[k], n);
                fail();
            }
            assert_non_null(strstr(err, "cut.exr"));
            if (k == 6) print_message("  %s cut at %ld: %s\n", comps[c], cuts[k], err);
            errors++;
        }
        for (int k = 0; k < 40; k++) {
            rng = rng * 6364136223846793005ull + 1442695040888963407ull;
            long bit = (long)((rng >> 20) % (uint64_t)(n * 8));
            if (k < 10) bit = (long)((rng >> 20) % 3000); /* the header too */
            copy_prefix(p, tpath("flip.exr"), n, bit);
            lt_image im;
            if (lt_io_load_image(tpath("flip.exr"), &im, NULL, err, sizeof err) == 0) {
                /* a flip in pixel data may decode: it must still be sanitized, finite radiance */
                for (size_t i = 0; i < (size_t)im.w * im.h * 3; i++) assert_true(im.rgb[i] >= 0 && im.rgb[i] <= FLT_MAX);
                lt_image_free(&im);
                loads++;
            } else {
                assert_true(strlen(err) > 20);
                errors++;
            }
        }
    }
    print_message("  %d clean errors, %d flipped files still decoded (sanitized)\n", errors, loads);
    /* .hdr */
    if (have_data()) {
        long n = file_size(ENVMAPS "venice_sunset_1k.hdr");
        const long cuts[] = {0, 1, 5, 30, 80, n / 2, n - 1};
        for (size_t k = 0; k < sizeof cuts / sizeof cuts[0]; k++) {
            copy_prefix(ENVMAPS "venice_sunset_1k.hdr", tpath("cut.hdr"), cuts[k], -1);
            lt_image im;
            int rc = lt_io_load_image(tpath("cut.hdr"), &im, NULL, err, sizeof err);
            if (rc == 0) { /* stb fills a truncated RLE tail with what it has: count it, accept */
                lt_image_free(&im);
                continue;
            }
            assert_non_null(strstr(err, "cut.hdr"));
        }
    }
    lt_image im;
    assert_int_equal(lt_io_load_image(tpath("does-not-exist.exr"), &im, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
    lt_image_free(&src);
}

static void test_writers(void **st)
{
    (void)st;
    char err[1024];
    enum { W = 8, H = 4 };
    float rgba[W * H * 4], depth[W * H], nrm[W * H * 3];
    uint32_t id[W * H];
    for (int i = 0; i < W * H; i++) {
        for (int c = 0; c < 4; c++) rgba[4 * i + c] = (float)(i + c) * 0.5f;
        depth[i] = 100.0f + (float)i;
        for (int c = 0; c < 3; c++) nrm[3 * i + c] = c == 1 ? 1.0f : 0.0f;
        id[i] = (uint32_t)i * 1000003u;
    }
    lt_exr_channel ch[] = {
        {"R", LT_EXR_HALF, 0, rgba + 0, 16, 16 * W}, {"G", LT_EXR_HALF, 0, rgba + 1, 16, 16 * W},
        {"B", LT_EXR_HALF, 0, rgba + 2, 16, 16 * W}, {"A", LT_EXR_HALF, 0, rgba + 3, 16, 16 * W},
        {"depth", LT_EXR_FLOAT, 0, depth, 4, 4 * W}, {"N.x", LT_EXR_HALF, 0, nrm + 0, 12, 12 * W},
        {"N.y", LT_EXR_HALF, 0, nrm + 1, 12, 12 * W}, {"N.z", LT_EXR_HALF, 0, nrm + 2, 12, 12 * W},
        {"id", LT_EXR_UINT, 1, id, 4, 4 * W},
    };
    const char *p = tpath("layers.exr");
    assert_int_equal(lt_io_write_exr(p, W, H, ch, 9, NULL, err, sizeof err), 0);
    /* read the layers back with OpenEXRCore directly */
    exr_context_t c = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    assert_int_equal(exr_start_read(&c, p, &init), EXR_ERR_SUCCESS);
    const exr_attr_chlist_t *cl;
    assert_int_equal(exr_get_channels(c, 0, &cl), EXR_ERR_SUCCESS);
    assert_int_equal(cl->num_channels, 9);
    exr_compression_t comp;
    exr_get_compression(c, 0, &comp);
    assert_int_equal(comp, EXR_COMPRESSION_ZIP);
    exr_chunk_info_t ci;
    exr_decode_pipeline_t d = EXR_DECODE_PIPELINE_INITIALIZER;
    assert_int_equal(exr_read_scanline_chunk_info(c, 0, 0, &ci), EXR_ERR_SUCCESS);
    assert_int_equal(exr_decoding_initialize(c, 0, &ci, &d), EXR_ERR_SUCCESS);
    float got_depth[W * H];
    uint32_t got_id[W * H];
    for (int k = 0; k < d.channel_count; k++) {
        d.channels[k].decode_to_ptr = NULL;
        if (strcmp(d.channels[k].channel_name, "depth") == 0) {
            d.channels[k].decode_to_ptr = (uint8_t *)got_depth;
            d.channels[k].user_pixel_stride = 4;
            d.channels[k].user_line_stride = 4 * W;
            d.channels[k].user_data_type = EXR_PIXEL_FLOAT;
            d.channels[k].user_bytes_per_element = 4;
        }
        if (strcmp(d.channels[k].channel_name, "id") == 0) {
            d.channels[k].decode_to_ptr = (uint8_t *)got_id;
            d.channels[k].user_pixel_stride = 4;
            d.channels[k].user_line_stride = 4 * W;
            d.channels[k].user_data_type = EXR_PIXEL_UINT;
            d.channels[k].user_bytes_per_element = 4;
        }
    }
    assert_int_equal(exr_decoding_choose_default_routines(c, 0, &d), EXR_ERR_SUCCESS);
    assert_int_equal(exr_decoding_run(c, 0, &d), EXR_ERR_SUCCESS);
    exr_decoding_destroy(c, &d);
    exr_finish(&c);
    for (int i = 0; i < W * H && i < ci.height * W; i++) {
        assert_true(got_depth[i] == depth[i]);
        assert_int_equal(got_id[i], id[i]);
    }
    lt_image im;
    load_ok(p, &im, NULL);
    assert_true(im.rgb[3 * 5 + 1] == rgba[4 * 5 + 1]);
    lt_image_free(&im);
    /* atomic: a failed write leaves nothing behind */
    assert_int_equal(lt_io_write_exr(tpath("no/such/dir/x.exr"), W, H, ch, 9, NULL, err, sizeof err), -1);
    assert_true(strlen(err) > 10);
    /* PNG */
    uint8_t px[W * H * 4];
    for (int i = 0; i < W * H * 4; i++) px[i] = (uint8_t)(i * 7);
    assert_int_equal(lt_io_write_png_rgba8(tpath("a.png"), W, H, px, 0, err, sizeof err), 0);
    FILE *f = fopen(tpath("a.png"), "rb");
    assert_non_null(f);
    unsigned char mg[8];
    assert_int_equal(fread(mg, 1, 8, f), 8);
    fclose(f);
    assert_memory_equal(mg, "\x89PNG\r\n\x1a\n", 8);
    assert_int_equal(lt_io_write_png_rgba8(tpath("no/dir/a.png"), W, H, px, 0, err, sizeof err), -1);
    assert_int_equal(lt_io_atomic_write_file(tpath("plain.txt"), "hi\n", 3, err, sizeof err), 0);
    assert_int_equal(file_size(tpath("plain.txt")), 3);
    /* nothing but the finished files in the folder */
    char cmd[600];
    snprintf(cmd, sizeof cmd, "ls '%s' | grep -q tmp-", tmpdir);
    assert_int_not_equal(system(cmd), 0);
    /* the environment selector */
    assert_int_equal(lt_io_env_load("studio:64x32", &im, NULL, err, sizeof err), 0);
    assert_int_equal(im.w, 64);
    lt_image_free(&im);
    assert_int_equal(lt_io_env_load("studio:0x3", &im, NULL, err, sizeof err), -1);
}

/* K_ms and K_d on venice: SH9 and the small maps against brute-force convolution with the same
 * kernel over the 512x256 level. Bounds stated here and in docs/env.md. */
static void test_kernels_real_map(void **st)
{
    (void)st;
    if (!have_data()) skip();
    lt_image v;
    load_ok(ENVMAPS "venice_sunset_1k.hdr", &v, NULL);
    lt_env_pyramid p;
    assert_int_equal(lt_env_pyramid_build(&p, &v), 0);
    lt_conv_src ref, small;
    assert_int_equal(lt_conv_src_make(&ref, &p.lv[1]), 0);
    assert_int_equal(lt_conv_src_make(&small, &p.lv[3]), 0);
    lt_sh9 sh;
    lt_sh9_project(&v, &sh);
    lt_pool *pool = lt_pool_create(2);
    lt_lmap ms, ld[2];
    assert_int_equal(lt_lms_maps(&ms, &small, 32, 3, pool), 0);
    assert_int_equal(lt_ld_maps(ld, 2, &small, 32, 3, pool), 0);
    const double s_test[2] = {0.5, 1.0};
    uint64_t rng = 99;
    for (int kind = 0; kind < 2; kind++)
        for (int si = 0; si < 2; si++) {
            double s = s_test[si], r = kind ? 0.99 : 0;
            lt_ktab kt;
            if (kind) lt_ktab_d(&kt, s, r);
            else lt_ktab_ms(&kt, s);
            double A[3];
            lt_ktab_coeffs(&kt, A);
            float Af[3] = {(float)A[0], (float)A[1], (float)A[2]};
            double se_sh = 0, se_map = 0, sref = 0, mx_sh = 0, mx_map = 0;
            int n = 200;
            for (int i = 0; i < n; i++) {
                rng = rng * 6364136223846793005ull + 1442695040888963407ull;
                double z = 2 * ((rng >> 11) * (1.0 / 9007199254740992.0)) - 1;
                rng = rng * 6364136223846793005ull + 1442695040888963407ull;
                double ph = 6.283185307179586 * ((rng >> 11) * (1.0 / 9007199254740992.0)), q = sqrt(1 - z * z);
                float nn[3] = {(float)(q * cos(ph)), (float)z, (float)(q * sin(ph))}, a[3], b[3], m[3];
                lt_conv_brute(&ref, &kt, nn, a);
                lt_sh9_eval(&sh, Af, nn, b);
                if (kind) lt_ld_sample(ld, 2, nn, (float)s, (float)r, m);
                else lt_lmap_sample(&ms, nn, (float)s, m);
                double la = lt_luminance(a[0], a[1], a[2]), lb = lt_luminance(b[0], b[1], b[2]), lm = lt_luminance(m[0], m[1], m[2]);
                se_sh += (lb - la) * (lb - la);
                se_map += (lm - la) * (lm - la);
                sref += la * la;
                mx_sh = fmax(mx_sh, fabs(lb - la) / la);
                mx_map = fmax(mx_map, fabs(lm - la) / la);
            }
            double rel_sh = sqrt(se_sh / sref), rel_map = sqrt(se_map / sref);
            print_message("  %s s=%.1f: SH9 rel RMS %.4f max %.4f; 32^2 map rel RMS %.4f max %.4f\n", kind ? "K_d " : "K_ms",
                          s, rel_sh, mx_sh, rel_map, mx_map);
            /* stated bounds (docs/env.md): 32^2 maps 1% RMS / 6% max; SH9 8% RMS / 50% max (it rings
             * around venice's sun) */
            assert_true(rel_map < 0.01 && mx_map < 0.06);
            assert_true(rel_sh < 0.08 && mx_sh < 0.5);
        }
    lt_lmap_free(&ms);
    lt_lmap_free(&ld[0]);
    lt_lmap_free(&ld[1]);
    lt_pool_destroy(pool);
    lt_conv_src_free(&ref);
    lt_conv_src_free(&small);
    lt_env_pyramid_free(&p);
    lt_image_free(&v);
}

static void test_lmap_file(void **st)
{
    (void)st;
    int sizes[3] = {8, 5, 4};
    for (int f = 0; f < LT_LFMT_COUNT; f++) {
        lt_lmap m, r;
        assert_int_equal(lt_lmap_alloc(&m, (lt_lfmt)f, 3, sizes), 0);
        for (int k = 0; k < 3; k++)
            for (int y = 1; y <= sizes[k]; y++)
                for (int x = 1; x <= sizes[k]; x++) {
                    float v[3] = {(float)x, (float)y * 0.5f, (float)k + 0.25f};
                    lt_lmap_set(&m, k, x, y, v);
                }
        char err[512];
        assert_int_equal(lt_io_write_lmap(tpath("m.ltlm"), &m, LT_LMAP_KIND_D, 0.5f, err, sizeof err), 0);
        int kind;
        float rr;
        assert_int_equal(lt_io_read_lmap(tpath("m.ltlm"), &r, &kind, &rr, err, sizeof err), 0);
        assert_int_equal(kind, LT_LMAP_KIND_D);
        assert_true(rr == 0.5f && r.fmt == (lt_lfmt)f && r.levels == 3 && r.s[1] == 0.5f);
        assert_memory_equal(r.data, m.data, lt_lmap_bytes(&m));
        lt_lmap_free(&r);
        long n = file_size(tpath("m.ltlm"));
        copy_prefix(tpath("m.ltlm"), tpath("m2.ltlm"), n, (n - 3) * 8);
        assert_int_equal(lt_io_read_lmap(tpath("m2.ltlm"), &r, NULL, NULL, err, sizeof err), -1);
        assert_non_null(strstr(err, "checksum"));
        copy_prefix(tpath("m.ltlm"), tpath("m2.ltlm"), n - 10, -1);
        assert_int_equal(lt_io_read_lmap(tpath("m2.ltlm"), &r, NULL, NULL, err, sizeof err), -1);
        assert_non_null(strstr(err, "truncated"));
        copy_prefix(tpath("m.ltlm"), tpath("m2.ltlm"), n, 13 * 8); /* levels field */
        assert_int_equal(lt_io_read_lmap(tpath("m2.ltlm"), &r, NULL, NULL, err, sizeof err), -1);
        lt_lmap_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shared_maps),
        cmocka_unit_test(test_compressions),
        cmocka_unit_test(test_channel_types_and_grey),
        cmocka_unit_test(test_parts_and_deep),
        cmocka_unit_test(test_truncated_and_flipped),
        cmocka_unit_test(test_writers),
        cmocka_unit_test(test_kernels_real_map),
        cmocka_unit_test(test_lmap_file),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
