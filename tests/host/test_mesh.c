/* Mesh loaders (OBJ, PLY ASCII and binary) on the real files of ../shared/data/meshes and on
 * malformed input made here; the chart's UV sphere. */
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

#include "io/mesh.h"

static char err[512];

static int have(const char *path)
{
    return access(path, R_OK) == 0;
}

static void expect_obj_error(const char *text, const char *pattern)
{
    lt_mesh m;
    int rc = lt_mesh_parse_obj("bad.obj", text, strlen(text), &m, err, sizeof err);
    if (rc == 0) fail_msg("expected an error matching '%s' for:\n%s", pattern, text);
    if (!strstr(err, pattern)) fail_msg("error '%s' does not contain '%s'", err, pattern);
    assert_null(m.positions);
}

static void test_obj_basic(void **state)
{
    (void)state;
    const char *quad = "# a quad and a pentagon\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n"
                       "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 2\n"
                       "o thing\ng group\ns off\nusemtl missing\n"
                       "f 1/1/1 2/2/1 3/3/1 4/4/1\nf -5//1 -4//1 -3//1 -1//1 -2//1\n";
    lt_mesh m;
    assert_int_equal(lt_mesh_parse_obj("q.obj", quad, strlen(quad), &m, err, sizeof err), 0);
    assert_int_equal(m.nt, 2 + 3);
    /* (v, vt, vn) combos: 4 with uvs, then 1..5 without: 9 distinct */
    assert_int_equal(m.nv, 9);
    assert_non_null(m.uvs);
    assert_int_equal(m.normals_generated, 0);
    for (uint32_t i = 0; i < m.nv; i++) assert_true(fabsf(m.normals[3 * i + 2] - 1.0f) < 1e-6f);
    uint32_t want[6] = {0, 1, 2, 0, 2, 3};
    assert_memory_equal(m.indices, want, sizeof want);
    lt_mesh_free(&m);
    /* shared corners are one vertex */
    const char *shared = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 3 2 4\n";
    assert_int_equal(lt_mesh_parse_obj("s.obj", shared, strlen(shared), &m, err, sizeof err), 0);
    assert_int_equal(m.nv, 4);
    assert_int_equal(m.nt, 2);
    assert_null(m.uvs);
    assert_int_equal(m.normals_generated, 1);
    lt_mesh_free(&m);
}

/* Area weighting: a fold of a big and a small triangle at a shared vertex. */
static void test_obj_normals_area_weighted(void **state)
{
    (void)state;
    const char *fold = "v 0 0 0\nv 4 0 0\nv 0 4 0\nv 0 0 1\nv 1 0 0\nf 1 2 3\nf 1 4 5\n";
    lt_mesh m;
    assert_int_equal(lt_mesh_parse_obj("f.obj", fold, strlen(fold), &m, err, sizeof err), 0);
    /* vertex 1: face A (area 8) normal +z, face B (area 0.5) normal (0 0 1)x(1 0 0) = +y */
    const float *n = &m.normals[0];
    float l = sqrtf(16.0f * 16.0f + 1.0f);
    assert_true(fabsf(n[0]) < 1e-6f);
    assert_true(fabsf(n[1] - 1.0f / l) < 1e-5f);
    assert_true(fabsf(n[2] - 16.0f / l) < 1e-5f);
    lt_mesh_free(&m);
}

static void test_obj_errors(void **state)
{
    (void)state;
    expect_obj_error("v 1 2\nf 1 1 1\n", "bad.obj:1: expected 3 coordinates after 'v'");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "bad.obj:4: vertex index 4 is out of range");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "bad.obj:4: vertex index -4 is out of range");
    expect_obj_error("v 0 0 0\nf 0 1 1\n", "bad.obj:2: vertex index 0");
    expect_obj_error("v 0 0 nan\n", "bad.obj:1: expected 3 coordinates after 'v' (a finite float)");
    expect_obj_error("v 0 0 1e39\n", "finite float");
    expect_obj_error("v 0 0 0\nv 1 0 0\nf 1 2\n", "bad.obj:3: expected a face of at least 3 vertices");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n", "bad.obj:4: expected a texture index");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n", "texture coordinate index 1 is out of range");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//2 2 3\n", "normal index 2 is out of range");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3x\n", "expected v, v/vt, v//vn or v/vt/vn");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n", "vertex index too large");
    expect_obj_error("", "bad.obj: no faces");
    expect_obj_error("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2", "bad.obj:4: expected a face of at least 3");
    expect_obj_error("vt\n", "bad.obj:1: expected a u coordinate after 'vt'");
    /* truncated files: every prefix of a good file parses or fails cleanly */
    const char *good = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.5\nvn 0 0 1\nf 1/1/1 2/1/1 3/1/1\n";
    for (size_t n = 0; n < strlen(good); n++) {
        lt_mesh m;
        if (lt_mesh_parse_obj("t.obj", good, n, &m, err, sizeof err) == 0) lt_mesh_free(&m);
    }
}

static void test_obj_files(void **state)
{
    (void)state;
    const char *dir = LT_TEST_DATA "/meshes";
    char path[512];
    snprintf(path, sizeof path, "%s/dragon_100k.obj", dir);
    if (!have(path)) skip();
    lt_mesh m;
    assert_int_equal(lt_mesh_load(path, &m, err, sizeof err), 0);
    assert_int_equal(m.nt, 100000);
    assert_int_equal(m.nv, 50000);
    assert_int_equal(m.normals_generated, 1);
    for (uint32_t i = 0; i < m.nv; i++) {
        const float *n = &m.normals[3 * i];
        assert_true(fabsf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] - 1.0f) < 1e-4f);
    }
    lt_mesh_free(&m);
    snprintf(path, sizeof path, "%s/spot_triangulated.obj", dir);
    assert_int_equal(lt_mesh_load(path, &m, err, sizeof err), 0);
    assert_int_equal(m.nt, 5856);
    assert_true(m.nv >= 3225 && m.nv <= 3 * 5856); /* 2930 positions, 3225 uvs: one vertex per pair */
    assert_non_null(m.uvs);
    lt_mesh_free(&m);
    snprintf(path, sizeof path, "%s/teapot.obj", dir);
    assert_int_equal(lt_mesh_load(path, &m, err, sizeof err), 0);
    assert_int_equal(m.nt, 6320);
    assert_int_equal(m.nv, 3644);
    lt_mesh_free(&m);
}

/* PLY: the same small mesh as ASCII, binary little- and big-endian */
static size_t ply_binary(unsigned char *out, int big)
{
    const char *hdr = big ? "ply\nformat binary_big_endian 1.0\n" : "ply\nformat binary_little_endian 1.0\n";
    const char *rest = "comment test\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                       "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
                       "property int flags\nend_header\n";
    size_t n = 0;
    memcpy(out, hdr, strlen(hdr));
    n += strlen(hdr);
    memcpy(out + n, rest, strlen(rest));
    n += strlen(rest);
    float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (int i = 0; i < 4; i++) {
        for (int k = 0; k < 3; k++) {
            unsigned char b[4];
            memcpy(b, &v[i][k], 4);
            for (int j = 0; j < 4; j++) out[n++] = b[big ? 3 - j : j];
        }
        out[n++] = 200;
    }
    int faces[2][5] = {{3, 0, 1, 2, 7}, {3, 0, 2, 3, 7}};
    for (int f = 0; f < 2; f++) {
        out[n++] = (unsigned char)faces[f][0];
        for (int k = 1; k < 5; k++) {
            uint32_t x = (uint32_t)faces[f][k];
            for (int j = 0; j < 4; j++) out[n++] = (unsigned char)(x >> (8 * (big ? 3 - j : j)));
        }
    }
    return n;
}

static void expect_ply_error(const unsigned char *data, size_t n, const char *pattern)
{
    lt_mesh m;
    if (lt_mesh_parse_ply("bad.ply", data, n, &m, err, sizeof err) == 0) fail_msg("expected error '%s'", pattern);
    if (!strstr(err, pattern)) fail_msg("error '%s' does not contain '%s'", err, pattern);
}

static void test_ply(void **state)
{
    (void)state;
    const char *ascii = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                        "property float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\n"
                        "end_header\n0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n1 1 0 0 0 1 1 1\n0 1 0 0 0 1 0 1\n4 0 1 2 3\n";
    lt_mesh a, b;
    assert_int_equal(lt_mesh_parse_ply("a.ply", (const unsigned char *)ascii, strlen(ascii), &a, err, sizeof err), 0);
    assert_int_equal(a.nv, 4);
    assert_int_equal(a.nt, 2);
    assert_non_null(a.uvs);
    assert_int_equal(a.normals_generated, 0);
    unsigned char buf[1024];
    for (int big = 0; big < 2; big++) {
        size_t n = ply_binary(buf, big);
        assert_int_equal(lt_mesh_parse_ply("b.ply", buf, n, &b, err, sizeof err), 0);
        assert_int_equal(b.nv, 4);
        assert_int_equal(b.nt, 2);
        assert_memory_equal(a.positions, b.positions, 12 * sizeof(float));
        assert_memory_equal(a.indices, b.indices, 6 * sizeof(uint32_t));
        assert_int_equal(b.normals_generated, 1);
        assert_true(fabsf(b.normals[2] - 1.0f) < 1e-6f);
        lt_mesh_free(&b);
        /* truncated: every prefix fails cleanly */
        for (size_t k = 0; k < n; k++) {
            if (lt_mesh_parse_ply("t.ply", buf, k, &b, err, sizeof err) == 0) fail_msg("prefix %zu parsed", k);
        }
        expect_ply_error(buf, n - 3, "file truncated at byte");
    }
    lt_mesh_free(&a);
#define S(x) (const unsigned char *)(x), strlen(x)
    expect_ply_error(S("obj\n"), "bad.ply:1: expected 'ply'");
    expect_ply_error(S("ply\nformat ascii 2.0\nend_header\n"), "bad.ply:2: expected 'format ascii");
    expect_ply_error(S("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"), "header ends early");
    expect_ply_error(S("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\nxx"),
                     "element 'vertex' count 1000000000 does not fit");
    expect_ply_error(S("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                     "bad.ply:13: face 0: vertex index 3 out of range");
    expect_ply_error(S("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n"),
                     "bad.ply:11: expected vertex property 'y', found 'zz'");
    expect_ply_error(S("ply\nformat ascii 1.0\nelement vertex 3\nproperty float y\nproperty float z\n"
                       "element face 0\nproperty list uchar int vertex_indices\nend_header\n"),
                     "needs properties x, y and z");
    expect_ply_error(S("ply\nformat ascii 1.0\nelement vertex 1\nproperty flt x\nend_header\n"),
                     "bad.ply:4: expected 'property TYPE NAME' with a known type, found 'flt'");
    expect_ply_error(S("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
                     "face 0 has 2 vertices");
#undef S
}

static void test_ply_file(void **state)
{
    (void)state;
    const char *path = LT_TEST_DATA "/meshes/bun_zipper_res4.ply";
    if (!have(path)) skip();
    lt_mesh m;
    assert_int_equal(lt_mesh_load(path, &m, err, sizeof err), 0);
    assert_int_equal(m.nv, 453);
    assert_int_equal(m.nt, 948);
    assert_int_equal(m.normals_generated, 1);
    lt_mesh_free(&m);
}

static void test_load_dispatch(void **state)
{
    (void)state;
    lt_mesh m;
    assert_int_equal(lt_mesh_load("/nonexistent/x.obj", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.obj: cannot open"));
    assert_int_equal(lt_mesh_load("mesh.stl", &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown mesh format"));
    char path[] = "/tmp/lutra_meshXXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    const char *t = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    assert_int_equal(write(fd, t, strlen(t)), (ssize_t)strlen(t));
    close(fd);
    char p2[64];
    snprintf(p2, sizeof p2, "%s.OBJ", path);
    assert_int_equal(rename(path, p2), 0);
    assert_int_equal(lt_mesh_load(p2, &m, err, sizeof err), 0);
    assert_int_equal(m.nt, 1);
    lt_mesh_free(&m);
    unlink(p2);
}

/* Random byte damage to valid files: every result is a mesh or a message, never a crash (run
 * under ASan/UBSan by the sanitizer build). */
static void test_mutations(void **state)
{
    (void)state;
    uint64_t x = 12345;
    unsigned char bin[1024], buf[1024];
    size_t nb = ply_binary(bin, 0);
    const char *obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/1/1 4/2/1\nf -1 -2 -3\n";
    const char *ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                        "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    static const unsigned char junk[] = {'0', '9', '-', '/', ' ', '\n', 0, 0xff, 'e', 'x', 200, 3};
    for (int it = 0; it < 3000; it++) {
        int kind = it % 3;
        const unsigned char *src = kind == 0 ? bin : (const unsigned char *)(kind == 1 ? obj : ascii);
        size_t n = kind == 0 ? nb : strlen((const char *)src);
        memcpy(buf, src, n);
        int edits = 1 + it % 4;
        for (int e = 0; e < edits; e++) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            buf[(x >> 33) % n] = junk[(x >> 20) % sizeof junk];
        }
        lt_mesh m;
        int rc = kind == 1 ? lt_mesh_parse_obj("m.obj", (const char *)buf, n, &m, err, sizeof err)
                           : lt_mesh_parse_ply("m.ply", buf, n, &m, err, sizeof err);
        if (rc == 0) {
            for (uint32_t i = 0; i < 3 * m.nt; i++) assert_true(m.indices[i] < m.nv);
            lt_mesh_free(&m);
        } else {
            assert_true(strlen(err) > 0);
        }
    }
}

static void test_uv_sphere(void **state)
{
    (void)state;
    lt_mesh m;
    int segs[] = {32, 128};
    for (int i = 0; i < 2; i++) {
        int S = segs[i];
        assert_int_equal(lt_mesh_uv_sphere(S, &m, err, sizeof err), 0);
        assert_int_equal(m.nv, (uint32_t)((S / 2 + 1) * (S + 1)));
        assert_int_equal(m.nt, (uint32_t)(S * (S - 2))); /* 960 and 16128, as the llvmpipe peer */
        for (uint32_t v = 0; v < m.nv; v++) {
            const float *p = &m.positions[3 * v];
            assert_true(fabsf(p[0] * p[0] + p[1] * p[1] + p[2] * p[2] - 1.0f) < 1e-5f);
            assert_memory_equal(p, &m.normals[3 * v], 3 * sizeof(float));
        }
        for (uint32_t t = 0; t < m.nt; t++) { /* counter-clockwise seen from outside */
            const float *a = &m.positions[3 * m.indices[3 * t]], *b = &m.positions[3 * m.indices[3 * t + 1]],
                        *c = &m.positions[3 * m.indices[3 * t + 2]];
            float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
            float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
            float ctr[3] = {a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]};
            assert_true(n[0] * ctr[0] + n[1] * ctr[1] + n[2] * ctr[2] > 0.0f);
        }
        lt_mesh_free(&m);
    }
    assert_int_equal(lt_mesh_uv_sphere(7, &m, err, sizeof err), -1);
    assert_non_null(strstr(err, "7 segments"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_obj_basic),
        cmocka_unit_test(test_obj_normals_area_weighted),
        cmocka_unit_test(test_obj_errors),
        cmocka_unit_test(test_obj_files),
        cmocka_unit_test(test_ply),
        cmocka_unit_test(test_ply_file),
        cmocka_unit_test(test_load_dispatch),
        cmocka_unit_test(test_mutations),
        cmocka_unit_test(test_uv_sphere),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
