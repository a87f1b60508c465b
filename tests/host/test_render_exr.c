/* The render's EXR as compositors read it (cli/render_exr.h): `lutra render --aov
 * depth,normal,id --alpha` read back through OpenEXRCore. Z is linear camera depth (the chart's
 * nearest sphere pole at 25.5 - 1 = 24.5 at the centre, the far plane on the background),
 * windowDepth is beside it, A is coverage (0 and black RGB on the background), instanceId is the
 * draw (the centre sphere is draw 24 of the 7x7 grid) beside triangleId, and the header's
 * worldToCamera / worldToNDC map the world origin to (0, 0, 25.5) and to the image centre. The
 * attributes are also checked with exrheader in tests/cli/test_outputs.sh. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <openexr.h>

#include "cli/common.h"
#include "cli/render_exr.h"

enum { W = 96, H = 64 };
static char path[64];

/* The whole of one channel as float or uint32 (decoded by OpenEXRCore into out, W*H values). */
static void read_channel(exr_context_t c, const char *name, exr_pixel_type_t as, void *out)
{
    int32_t spc = 0;
    assert_int_equal(exr_get_scanlines_per_chunk(c, 0, &spc), EXR_ERR_SUCCESS);
    int found = 0;
    for (int y = 0; y < H; y += spc) {
        exr_chunk_info_t ci;
        exr_decode_pipeline_t d = EXR_DECODE_PIPELINE_INITIALIZER;
        assert_int_equal(exr_read_scanline_chunk_info(c, 0, y, &ci), EXR_ERR_SUCCESS);
        assert_int_equal(exr_decoding_initialize(c, 0, &ci, &d), EXR_ERR_SUCCESS);
        for (int k = 0; k < d.channel_count; k++) {
            d.channels[k].decode_to_ptr = NULL;
            if (strcmp(d.channels[k].channel_name, name) != 0) continue;
            found = 1;
            d.channels[k].decode_to_ptr = (uint8_t *)out + (size_t)ci.start_y * W * 4;
            d.channels[k].user_pixel_stride = 4;
            d.channels[k].user_line_stride = 4 * W;
            d.channels[k].user_data_type = as;
            d.channels[k].user_bytes_per_element = 4;
        }
        assert_int_equal(exr_decoding_choose_default_routines(c, 0, &d), EXR_ERR_SUCCESS);
        assert_int_equal(exr_decoding_run(c, 0, &d), EXR_ERR_SUCCESS);
        exr_decoding_destroy(c, &d);
    }
    if (!found) fail_msg("no channel %s", name);
}

static void apply(const float m[16], const float p[3], double out[4])
{
    /* OpenEXR's row-vector convention: out = (p, 1) * M, M stored row-major */
    for (int j = 0; j < 4; j++) out[j] = p[0] * m[0 * 4 + j] + p[1] * m[1 * 4 + j] + p[2] * m[2 * 4 + j] + m[3 * 4 + j];
}

static void test_render_exr(void **state)
{
    (void)state;
    char sz[16];
    snprintf(sz, sizeof sz, "%dx%d", W, H);
    char *argv[] = {"render", "--size", sz, "--lspec-size", "32", "--env", "studio:128x64", "--aov", "depth,normal,id",
                    "--alpha", "--float", "--quiet", "--threads", "1", "-o", path, NULL};
    assert_int_equal(lt_cmd_render((int)(sizeof argv / sizeof argv[0]) - 1, argv), 0);
    exr_context_t c = NULL;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    assert_int_equal(exr_start_read(&c, path, &init), EXR_ERR_SUCCESS);
    static float z[W * H], wd[W * H], a[W * H], r[W * H], nx[W * H];
    static uint32_t inst[W * H], tri[W * H];
    read_channel(c, "Z", EXR_PIXEL_FLOAT, z);
    read_channel(c, "windowDepth", EXR_PIXEL_FLOAT, wd);
    read_channel(c, "A", EXR_PIXEL_FLOAT, a);
    read_channel(c, "R", EXR_PIXEL_FLOAT, r);
    read_channel(c, "N.X", EXR_PIXEL_FLOAT, nx);
    read_channel(c, "instanceId", EXR_PIXEL_UINT, inst);
    read_channel(c, "triangleId", EXR_PIXEL_UINT, tri);
    /* the centre pixel sees the centre sphere's front pole region */
    int ctr = (H / 2) * W + W / 2;
    if (!(z[ctr] >= 24.5f && z[ctr] < 24.6f)) fail_msg("Z at the centre is %g, expected 24.5..24.6", z[ctr]);
    assert_true(fabs(lt_cli_linear_depth(wd[ctr], 0.1, 100.0) - z[ctr]) < 1e-3);
    assert_int_equal(inst[ctr], 24);
    assert_true(tri[ctr] != 0xffffffffu);
    assert_true(a[ctr] == 1.0f);
    /* the top-left corner is background between the spheres */
    assert_int_equal(inst[0], 0xffffffffu);
    assert_true(a[0] == 0.0f && r[0] == 0.0f);
    assert_true(fabsf(z[0] - 100.0f) < 0.01f); /* the far plane */
    size_t covered = 0, bad = 0;
    for (int i = 0; i < W * H; i++) {
        int cov = inst[i] != 0xffffffffu;
        covered += (size_t)cov;
        bad += (size_t)((a[i] == 1.0f) != cov) + (size_t)(cov != (tri[i] != 0xffffffffu));
        if (cov) bad += (size_t)!(z[i] >= 24.49f && z[i] <= 26.5f); /* the spheres span z in [-1, 1] */
    }
    assert_int_equal(bad, 0);
    assert_true(covered > (size_t)(W * H) / 10);
    /* the camera attributes */
    const exr_attr_m44f_t *w2c = NULL, *w2n = NULL;
    const exr_attribute_t *at = NULL;
    assert_int_equal(exr_get_attribute_by_name(c, 0, "worldToCamera", &at), EXR_ERR_SUCCESS);
    w2c = at->m44f;
    assert_int_equal(exr_get_attribute_by_name(c, 0, "worldToNDC", &at), EXR_ERR_SUCCESS);
    w2n = at->m44f;
    double o[4];
    const float origin[3] = {0, 0, 0}, top[3] = {0, 7.5f, 0};
    apply(w2c->m, origin, o);
    assert_true(fabs(o[0]) < 1e-5 && fabs(o[1]) < 1e-5 && fabs(o[2] - 25.5) < 1e-4 && o[3] == 1.0);
    apply(w2n->m, origin, o);
    assert_true(fabs(o[0] / o[3] - 0.5) < 1e-6 && fabs(o[1] / o[3] - 0.5) < 1e-6);
    apply(w2n->m, top, o); /* the top row's centres, above the origin: upper half, y down */
    assert_true(o[1] / o[3] < 0.5 && o[1] / o[3] > 0.0);
    const char *s = NULL;
    assert_int_equal(exr_attr_get_string(c, 0, "software", NULL, &s), EXR_ERR_SUCCESS);
    assert_non_null(strstr(s, "lutra " LT_VERSION));
    assert_int_equal(exr_attr_get_string(c, 0, "lutra:path", NULL, &s), EXR_ERR_SUCCESS);
    assert_string_equal(s, "si-u16");
    assert_int_equal(exr_attr_get_string(c, 0, "lutra:environment", NULL, &s), EXR_ERR_SUCCESS);
    assert_string_equal(s, "studio:128x64");
    int32_t spp = -1;
    assert_int_equal(exr_attr_get_int(c, 0, "lutra:spp", &spp), EXR_ERR_SUCCESS);
    assert_int_equal(spp, 0);
    exr_finish(&c);
    unlink(path);
}

static void test_linear_depth(void **state)
{
    (void)state;
    assert_true(fabs(lt_cli_linear_depth(0.0, 0.1, 100.0) - 0.1) < 1e-12);
    assert_true(fabs(lt_cli_linear_depth(1.0, 0.1, 100.0) - 100.0) < 1e-9);
    /* the inverse of the OpenGL projection's window depth at camera distance d */
    for (double d = 0.1; d < 100; d *= 1.7) {
        double n = 0.1, f = 100, zndc = ((f + n) * d - 2 * f * n) / ((f - n) * d), wd = 0.5 * zndc + 0.5;
        assert_true(fabs(lt_cli_linear_depth(wd, n, f) - d) < 1e-9 * d);
    }
}

int main(void)
{
    snprintf(path, sizeof path, "/tmp/lutra-render-exr-%d.exr", (int)getpid());
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_linear_depth), cmocka_unit_test(test_render_exr)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
