/* Cube-map environments (io/env_cube.h): the lookup's faces and orientation (the +Z face is what
 * the default camera sees, not mirrored), crosses (horizontal and vertical, with the vertical
 * one's -Z turned) and six faces made from a smooth function of direction and resampled into an
 * equirect that must reproduce it, the files through lt_io_env_load ("cross:", "cube:"), and the
 * errors. The faces are made here by the GL spec's inverse table, not by the code under test. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/env.h"
#include "io/env_cube.h"
#include "io/exr_write.h"
#include "platform/mem.h"

/* A smooth, asymmetric function of direction: any wrong face, flip or turn shows. */
static void fn(const double d[3], float out[3])
{
    out[0] = (float)(0.5 + 0.5 * d[0]);
    out[1] = (float)(0.5 + 0.5 * d[1]);
    out[2] = (float)(0.5 + 0.5 * d[2] + 0.25 * d[0] * d[1]);
}

/* The lutra direction of face f at (sc, tc) in [-1, 1]: the GL table inverted, then z flipped. */
static void face_dir(int f, double sc, double tc, double d[3])
{
    double c[3];
    switch (f) {
    case LT_CUBE_PX: c[0] = 1, c[1] = -tc, c[2] = -sc; break;
    case LT_CUBE_NX: c[0] = -1, c[1] = -tc, c[2] = sc; break;
    case LT_CUBE_PY: c[0] = sc, c[1] = 1, c[2] = tc; break;
    case LT_CUBE_NY: c[0] = sc, c[1] = -1, c[2] = -tc; break;
    case LT_CUBE_PZ: c[0] = sc, c[1] = -tc, c[2] = 1; break;
    default: c[0] = -sc, c[1] = -tc, c[2] = -1; break;
    }
    double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    d[0] = c[0] / l, d[1] = c[1] / l, d[2] = -c[2] / l;
}

static float *make_face(int f, int n)
{
    float *p = malloc((size_t)n * (size_t)n * 3 * sizeof(float));
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            double d[3];
            face_dir(f, 2.0 * (x + 0.5) / n - 1, 2.0 * (y + 0.5) / n - 1, d);
            fn(d, p + ((size_t)y * (size_t)n + (size_t)x) * 3);
        }
    return p;
}

/* Every texel of the equirect against fn at its own direction (DESIGN.md Conventions). */
static double max_error(const lt_image *e)
{
    double worst = 0;
    const double pi = 3.14159265358979323846;
    for (int y = 0; y < e->h; y++)
        for (int x = 0; x < e->w; x++) {
            double th = pi * (y + 0.5) / e->h, ph = 2 * pi * ((x + 0.5) / e->w - 0.5);
            double d[3] = {sin(th) * sin(ph), cos(th), -sin(th) * cos(ph)};
            float want[3];
            fn(d, want);
            for (int c = 0; c < 3; c++) {
                double err = fabs(e->rgb[((size_t)y * (size_t)e->w + (size_t)x) * 3 + (size_t)c] - want[c]);
                if (err > worst) worst = err;
            }
        }
    return worst;
}

static void test_lookup(void **state)
{
    (void)state;
    static const struct {
        float d[3];
        int face;
    } axes[] = {{{0, 0, -1}, LT_CUBE_PZ}, {{0, 0, 1}, LT_CUBE_NZ}, {{1, 0, 0}, LT_CUBE_PX},
                {{-1, 0, 0}, LT_CUBE_NX}, {{0, 1, 0}, LT_CUBE_PY}, {{0, -1, 0}, LT_CUBE_NY}};
    for (size_t i = 0; i < 6; i++) {
        float s, t;
        assert_int_equal(lt_io_cube_lookup(axes[i].d, &s, &t), axes[i].face);
        assert_true(fabsf(s - 0.5f) < 1e-6f && fabsf(t - 0.5f) < 1e-6f);
    }
    /* the default camera looks along -z with +x to its right and +y up: on the +Z face, right is
     * s > 1/2 and up is t < 1/2 (row 0 at the top), so the face is seen as it is, not mirrored */
    float s, t;
    const float right[3] = {0.2f, 0, -1}, up[3] = {0, 0.2f, -1};
    assert_int_equal(lt_io_cube_lookup(right, &s, &t), LT_CUBE_PZ);
    assert_true(s > 0.55f && fabsf(t - 0.5f) < 1e-6f);
    assert_int_equal(lt_io_cube_lookup(up, &s, &t), LT_CUBE_PZ);
    assert_true(t < 0.45f && fabsf(s - 0.5f) < 1e-6f);
    /* looking along +x, +z is to the right */
    const float px_right[3] = {1, 0, 0.2f};
    assert_int_equal(lt_io_cube_lookup(px_right, &s, &t), LT_CUBE_PX);
    assert_true(s > 0.55f);
    const float zero[3] = {0, 0, 0};
    lt_io_cube_lookup(zero, &s, &t);
    assert_true(s == 0.5f && t == 0.5f);
}

static void test_faces_and_crosses(void **state)
{
    (void)state;
    enum { N = 32 };
    float *f[6];
    for (int i = 0; i < 6; i++) f[i] = make_face(i, N);
    char err[512];
    lt_image e;
    const float *cf[6] = {f[0], f[1], f[2], f[3], f[4], f[5]};
    assert_int_equal(lt_io_cube_to_equirect(cf, N, &e, err, sizeof err), 0);
    assert_int_equal(e.w, 4 * N);
    assert_int_equal(e.h, 2 * N);
    double me = max_error(&e);
    if (me > 0.03) fail_msg("six faces: max error %g", me);
    lt_image_free(&e);
    /* crosses, assembled here by the layouts of io/env_cube.h */
    static const int hpos[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
    static const int vpos[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {1, 3}};
    for (int v = 0; v < 2; v++) {
        lt_image c;
        assert_int_equal(lt_image_alloc(&c, v ? 3 * N : 4 * N, v ? 4 * N : 3 * N), 0);
        memset(c.rgb, 0, (size_t)c.w * (size_t)c.h * 3 * sizeof(float));
        for (int i = 0; i < 6; i++) {
            const int *p = v ? vpos[i] : hpos[i];
            int turn = v && i == LT_CUBE_NZ;
            for (int y = 0; y < N; y++)
                for (int x = 0; x < N; x++) {
                    int sx = turn ? N - 1 - x : x, sy = turn ? N - 1 - y : y;
                    memcpy(c.rgb + ((size_t)(p[1] * N + y) * (size_t)c.w + (size_t)(p[0] * N + x)) * 3,
                           f[i] + ((size_t)sy * N + (size_t)sx) * 3, 3 * sizeof(float));
                }
        }
        assert_int_equal(lt_io_cross_to_equirect("c", &c, &e, err, sizeof err), 0);
        me = max_error(&e);
        if (me > 0.03) fail_msg("%s cross: max error %g", v ? "vertical" : "horizontal", me);
        lt_image_free(&e);
        /* the same cross through a file and lt_io_env_load */
        char path[64], spec[80];
        snprintf(path, sizeof path, "/tmp/lutra-cross-%d-%d.exr", (int)getpid(), v);
        assert_int_equal(lt_io_write_exr_image(path, &c, LT_EXR_FLOAT, 0, NULL, err, sizeof err), 0);
        snprintf(spec, sizeof spec, "cross:%s", path);
        lt_io_image_info in;
        assert_int_equal(lt_io_env_load(spec, &e, &in, err, sizeof err), 0);
        assert_string_equal(in.format, "cross");
        assert_true(max_error(&e) <= 0.03);
        lt_image_free(&e);
        unlink(path);
        lt_image_free(&c);
    }
    /* a swapped pair of faces is caught: the test can fail */
    const float *bad[6] = {f[1], f[0], f[2], f[3], f[4], f[5]};
    assert_int_equal(lt_io_cube_to_equirect(bad, N, &e, err, sizeof err), 0);
    assert_true(max_error(&e) > 0.5);
    lt_image_free(&e);
    /* six files */
    char names[6][64], spec[512] = "cube:";
    for (int i = 0; i < 6; i++) {
        lt_image im = {N, N, f[i]};
        snprintf(names[i], sizeof names[i], "/tmp/lutra-face-%d-%d.exr", (int)getpid(), i);
        assert_int_equal(lt_io_write_exr_image(names[i], &im, LT_EXR_FLOAT, 0, NULL, err, sizeof err), 0);
        strcat(spec, names[i]);
        if (i < 5) strcat(spec, ",");
    }
    assert_int_equal(lt_io_env_load(spec, &e, NULL, err, sizeof err), 0);
    assert_true(max_error(&e) <= 0.03);
    lt_image_free(&e);
    /* errors */
    char five[512];
    snprintf(five, sizeof five, "cube:%s,%s,%s,%s,%s", names[0], names[1], names[2], names[3], names[4]);
    assert_int_equal(lt_io_env_load(five, &e, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "expected cube:PX,NX,PY,NY,PZ,NZ (six face files, OpenGL's order), got 5"));
    snprintf(five, sizeof five, "cube:%s,%s,%s,%s,%s,%s", names[0], names[1], names[2], names[3], names[4], "/nonexistent/x.exr");
    assert_int_equal(lt_io_env_load(five, &e, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.exr"));
    lt_image wide = {2 * N, N, NULL};
    assert_int_equal(lt_image_alloc(&wide, 2 * N, N), 0);
    assert_int_equal(lt_io_cross_to_equirect("w.exr", &wide, &e, err, sizeof err), -1);
    assert_non_null(strstr(err, "w.exr is 64x32: a cross is 4:3 (horizontal) or 3:4 (vertical)"));
    snprintf(names[5], sizeof names[5], "/tmp/lutra-face-%d-wide.exr", (int)getpid());
    assert_int_equal(lt_io_write_exr_image(names[5], &wide, LT_EXR_FLOAT, 0, NULL, err, sizeof err), 0);
    snprintf(five, sizeof five, "cube:%s,%s,%s,%s,%s,%s", names[0], names[1], names[2], names[3], names[4], names[5]);
    assert_int_equal(lt_io_env_load(five, &e, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "is 64x32: a cube face must be square"));
    lt_image_free(&wide);
    for (int i = 0; i < 6; i++) unlink(names[i]);
    for (int i = 0; i < 5; i++) {
        snprintf(names[i], sizeof names[i], "/tmp/lutra-face-%d-%d.exr", (int)getpid(), i);
        unlink(names[i]);
    }
    for (int i = 0; i < 6; i++) free(f[i]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_lookup), cmocka_unit_test(test_faces_and_crosses)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
