/* Scenes: the built-ins against DESIGN.md section 6/7, the scene files of scenes/ against the
 * built-ins, every parser error class with its exact FILE:LINE:COL, matrices, mesh loading and
 * automatic framing, and a fuzz loop of mutated and truncated files (run it under ASan). */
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

#include "io/scene.h"
#include "platform/mem.h"

static char err[2048];

static int have_data(void) { return access(LT_TEST_DATA "/meshes/bun_zipper_res4.ply", R_OK) == 0; }
static const lt_scene_opts data_opts = {0, LT_TEST_DATA};

static void assert_scene_equal(const lt_scene *a, const lt_scene *b)
{
    assert_int_equal(a->width, b->width);
    assert_int_equal(a->height, b->height);
    assert_string_equal(a->env, b->env);
    assert_int_equal(a->cull_back, b->cull_back);
    assert_int_equal(a->camera.automatic, b->camera.automatic);
    assert_memory_equal(a->camera.up, b->camera.up, sizeof a->camera.up);
    assert_true(a->camera.fov_deg == b->camera.fov_deg);
    if (a->camera.automatic) {
        assert_memory_equal(a->camera.dir, b->camera.dir, sizeof a->camera.dir);
    } else {
        assert_memory_equal(a->camera.eye, b->camera.eye, sizeof a->camera.eye);
        assert_memory_equal(a->camera.target, b->camera.target, sizeof a->camera.target);
        assert_true(a->camera.znear == b->camera.znear && a->camera.zfar == b->camera.zfar);
    }
    assert_int_equal(a->nmaterials, b->nmaterials);
    for (int i = 0; i < a->nmaterials; i++) {
        const lt_scene_material *x = &a->materials[i], *y = &b->materials[i];
        assert_string_equal(x->name, y->name);
        assert_memory_equal(x->rho, y->rho, sizeof x->rho);
        assert_true(x->s == y->s);
        assert_memory_equal(x->r, y->r, sizeof x->r);
        assert_memory_equal(x->g, y->g, sizeof x->g);
    }
    assert_int_equal(a->nmeshes, b->nmeshes);
    for (int i = 0; i < a->nmeshes; i++) {
        const lt_scene_mesh *x = &a->meshes[i], *y = &b->meshes[i];
        assert_string_equal(x->name, y->name);
        assert_int_equal(x->kind, y->kind);
        assert_int_equal(x->n, y->n);
        assert_int_equal(x->fit, y->fit);
        if (x->kind == LT_SCENE_MESH_FILE) assert_string_equal(x->spec, y->spec);
    }
    assert_int_equal(a->ninstances, b->ninstances);
    for (int i = 0; i < a->ninstances; i++) {
        const lt_scene_instance *x = &a->instances[i], *y = &b->instances[i];
        assert_int_equal(x->mesh, y->mesh);
        assert_int_equal(x->material, y->material);
        assert_memory_equal(x->translate, y->translate, sizeof x->translate);
        assert_memory_equal(x->rotate, y->rotate, sizeof x->rotate);
        assert_memory_equal(x->scale, y->scale, sizeof x->scale);
        assert_memory_equal(x->model, y->model, sizeof x->model);
    }
}

/* ---- the chart, exactly as DESIGN.md section 6 ---- */

static void test_chart(void **state)
{
    (void)state;
    lt_scene sc;
    assert_int_equal(lt_scene_builtin("chart", NULL, &sc, err, sizeof err), 0);
    assert_int_equal(sc.width, 1280);
    assert_int_equal(sc.height, 720);
    assert_string_equal(sc.env, "studio");
    assert_int_equal(sc.cull_back, 1);
    const lt_scene_camera *c = &sc.camera;
    assert_int_equal(c->automatic, 0);
    assert_true(c->eye[0] == 0 && c->eye[1] == 0 && c->eye[2] == 25.5f);
    assert_true(c->target[0] == 0 && c->target[1] == 0 && c->target[2] == 0);
    assert_true(c->up[0] == 0 && c->up[1] == 1 && c->up[2] == 0);
    assert_true(c->fov_deg == 40 && c->znear == 0.1f && c->zfar == 100);
    assert_int_equal(sc.nmeshes, 1);
    assert_int_equal(sc.meshes[0].kind, LT_SCENE_MESH_SPHERE);
    assert_int_equal(sc.meshes[0].n, 32);
    assert_int_equal(sc.ninstances, 49);
    const double r1[3] = {0.955, 0.638, 0.538}, g1[3] = {0.9, 0.6, 0.5};
    for (int i = 0; i < 49; i++) {
        const lt_scene_instance *in = &sc.instances[i];
        int row = i / 7, col = i % 7;
        /* row 0 at the top, centres 2.5 apart in z = 0, radius 1 */
        assert_true(in->translate[0] == (float)(2.5 * (col - 3)));
        assert_true(in->translate[1] == (float)(2.5 * (3 - row)));
        assert_true(in->translate[2] == 0);
        assert_true(in->scale[0] == 1 && in->scale[1] == 1 && in->scale[2] == 1);
        assert_true(in->model[0] == 1 && in->model[5] == 1 && in->model[10] == 1 && in->model[15] == 1);
        assert_true(in->model[12] == in->translate[0] && in->model[13] == in->translate[1]);
        const lt_scene_material *m = &sc.materials[in->material];
        assert_true(fabs(m->s - row / 6.0) < 1e-7);
        double t = col / 6.0;
        for (int k = 0; k < 3; k++) {
            assert_true(fabs(m->rho[k] - (1 - t) * 0.8) < 1e-7);
            assert_true(fabs(m->r[k] - ((1 - t) * 0.04 + t * r1[k])) < 1e-7);
            assert_true(fabs(m->g[k] - t * g1[k]) < 1e-7);
        }
        char buf[128];
        assert_null(lt_scene_material_check(m, buf, sizeof buf));
    }
    /* the ends and the midpoint of the blend, written out */
    const lt_scene_material *d = &sc.materials[sc.instances[0].material];
    assert_true(d->rho[0] == 0.8f && d->r[0] == 0.04f && d->g[0] == 0 && d->s == 0);
    const lt_scene_material *cu = &sc.materials[sc.instances[48].material];
    assert_true(cu->rho[1] == 0 && cu->r[0] == 0.955f && cu->r[1] == 0.638f && cu->r[2] == 0.538f);
    assert_true(cu->g[0] == 0.9f && cu->g[1] == 0.6f && cu->g[2] == 0.5f && cu->s == 1);
    const lt_scene_material *mid = &sc.materials[sc.instances[3 * 7 + 3].material];
    const float want_r[3] = {0.4975f, 0.339f, 0.289f}, want_g[3] = {0.45f, 0.3f, 0.25f};
    for (int k = 0; k < 3; k++) {
        assert_true(fabsf(mid->rho[k] - 0.4f) < 1e-7f);
        assert_true(fabsf(mid->r[k] - want_r[k]) < 1e-7f);
        assert_true(fabsf(mid->g[k] - want_g[k]) < 1e-7f);
    }
    assert_true(mid->s == 0.5f);
    lt_scene_free(&sc);

    lt_scene_opts o = {128, NULL};
    assert_int_equal(lt_scene_builtin("chart", &o, &sc, err, sizeof err), 0);
    assert_int_equal(sc.meshes[0].n, 128);
    lt_scene_free(&sc);
    o.segments = 33;
    assert_int_equal(lt_scene_builtin("chart", &o, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "33"));
}

/* Projects world point p with the scene camera to pixel coordinates; returns w. */
static double project(const lt_raster_camera *cam, int W, int H, const double p[3], double *px, double *py)
{
    double v[4], c[4];
    for (int r = 0; r < 4; r++) {
        v[r] = cam->view[12 + r];
        for (int k = 0; k < 3; k++) v[r] += (double)cam->view[k * 4 + r] * p[k];
    }
    for (int r = 0; r < 4; r++) {
        c[r] = 0;
        for (int k = 0; k < 4; k++) c[r] += (double)cam->proj[k * 4 + r] * v[k];
    }
    *px = (c[0] / c[3] * 0.5 + 0.5) * W;
    *py = (0.5 - c[1] / c[3] * 0.5) * H;
    return c[3];
}

/* Every sphere of a scene lies inside the image and in front of the camera. */
static void assert_spheres_visible(const lt_scene *sc)
{
    lt_raster_camera cam;
    lt_scene_camera_matrices(sc, &cam);
    for (int i = 0; i < sc->ninstances; i++) {
        const lt_scene_instance *in = &sc->instances[i];
        if (sc->meshes[in->mesh].kind != LT_SCENE_MESH_SPHERE) continue;
        for (int k = 0; k < 6; k++) {
            double p[3] = {in->translate[0], in->translate[1], in->translate[2]};
            p[k / 2] += (k & 1) ? in->scale[0] : -in->scale[0];
            double x, y;
            assert_true(project(&cam, sc->width, sc->height, p, &x, &y) > 0);
            if (!(x > 0 && x < sc->width && y > 0 && y < sc->height))
                fail_msg("%s: sphere %d point %d projects to (%g, %g)", sc->name, i, k, x, y);
        }
    }
}

static void test_chart_camera(void **state)
{
    (void)state;
    lt_scene sc;
    assert_int_equal(lt_scene_builtin("chart", NULL, &sc, err, sizeof err), 0);
    assert_spheres_visible(&sc);
    lt_raster_camera cam;
    lt_scene_camera_matrices(&sc, &cam);
    /* the primary-ray convention of DESIGN.md: the centre sphere sits at the image centre, row 0
     * col 0 at the top left; the vertical extent matches tan(fov/2) */
    double x, y, p0[3] = {0, 0, 0}, p1[3] = {-7.5, 7.5, 0};
    project(&cam, 1280, 720, p0, &x, &y);
    assert_true(fabs(x - 640) < 1e-3 && fabs(y - 360) < 1e-3);
    project(&cam, 1280, 720, p1, &x, &y);
    double t = tan(20 * 3.14159265358979323846 / 180);
    double ndc_y = 7.5 / 25.5 / t, ndc_x = -7.5 / 25.5 / (t * 1280 / 720);
    assert_true(fabs(y - (1 - ndc_y) * 360) < 1e-2);
    assert_true(fabs(x - (ndc_x + 1) * 640) < 1e-2);
    /* clip z is -w at the near plane and +w at the far plane */
    double nearp[3] = {0, 0, 25.5 - 0.1}, farp[3] = {0, 0, 25.5 - 100};
    for (int k = 0; k < 2; k++) {
        const double *p = k ? farp : nearp;
        double v[4], c[4];
        for (int r = 0; r < 4; r++) {
            v[r] = cam.view[12 + r];
            for (int j = 0; j < 3; j++) v[r] += (double)cam.view[j * 4 + r] * p[j];
        }
        for (int r = 0; r < 4; r++) {
            c[r] = 0;
            for (int j = 0; j < 4; j++) c[r] += (double)cam.proj[j * 4 + r] * v[j];
        }
        assert_true(fabs(c[2] / c[3] - (k ? 1 : -1)) < 1e-4);
    }
    lt_scene_free(&sc);
}

static void test_extremes(void **state)
{
    (void)state;
    lt_scene sc;
    assert_int_equal(lt_scene_builtin("extremes", NULL, &sc, err, sizeof err), 0);
    /* every (s, r, g, rho) corner exactly once among the sphere materials */
    const float S[3] = {0, 1e-6f, 1}, R[3] = {0, 0.99f, nextafterf(1, 0)}, G[2] = {0, 1}, P[2] = {0, 1};
    int found[3][3][2][2] = {{{{0}}}};
    int spheres = 0;
    for (int i = 0; i < sc.ninstances; i++) {
        const lt_scene_instance *in = &sc.instances[i];
        if (sc.meshes[in->mesh].kind != LT_SCENE_MESH_SPHERE) continue;
        spheres++;
        const lt_scene_material *m = &sc.materials[in->material];
        char buf[128];
        assert_null(lt_scene_material_check(m, buf, sizeof buf));
        int a = -1, b = -1, c = -1, d = -1;
        for (int k = 0; k < 3; k++) {
            if (m->s == S[k]) a = k;
            if (m->r[0] == R[k] && m->r[1] == R[k] && m->r[2] == R[k]) b = k;
        }
        for (int k = 0; k < 2; k++) {
            if (m->g[0] == G[k] && m->g[2] == G[k]) c = k;
            if (m->rho[0] == P[k] && m->rho[2] == P[k]) d = k;
        }
        assert_true(a >= 0 && b >= 0 && c >= 0 && d >= 0);
        found[a][b][c][d]++;
    }
    assert_int_equal(spheres, 36);
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 2; c++)
                for (int d = 0; d < 2; d++) assert_int_equal(found[a][b][c][d], 1);
    assert_spheres_visible(&sc);
    /* grazing: the floor is visible at the horizon, where mu = n.v -> 0. The floor point seen at
     * the image's horizon row, 100 units out, is viewed at mu = height / distance < 0.02. */
    int planes = 0;
    for (int i = 0; i < sc.ninstances; i++) {
        const lt_scene_instance *in = &sc.instances[i];
        if (sc.meshes[in->mesh].kind != LT_SCENE_MESH_PLANE) continue;
        planes++;
        double h = sc.camera.eye[1] - in->translate[1];
        assert_true(h > 0 && h < 2);
        double far_pt[3] = {in->translate[0], in->translate[1], sc.camera.eye[2] - 100};
        assert_true(fabs(far_pt[2] - in->translate[2]) <= in->scale[2]);
        lt_raster_camera cam;
        lt_scene_camera_matrices(&sc, &cam);
        double x, y;
        far_pt[0] = 0;
        assert_true(project(&cam, sc.width, sc.height, far_pt, &x, &y) > 0);
        assert_true(y > 0 && y < sc.height);
        double dist = sqrt(h * h + 100.0 * 100.0);
        assert_true(h / dist < 0.02);
        assert_true(sc.camera.zfar > dist);
    }
    assert_int_equal(planes, 2);
    lt_scene_free(&sc);
}

static void test_mesh_builtins(void **state)
{
    (void)state;
    if (!have_data()) skip();
    const char *names[2] = {"bunny", "dragon"};
    for (int i = 0; i < 2; i++) {
        lt_scene sc;
        assert_int_equal(lt_scene_builtin(names[i], &data_opts, &sc, err, sizeof err), 0);
        assert_true(sc.camera.automatic);
        assert_true(sc.nmaterials >= 3 && sc.ninstances >= 3);
        assert_int_equal(sc.meshes[0].fit, 1);
        if (i == 0) {
            lt_mesh *ms;
            assert_int_equal(lt_scene_meshes_load(&sc, &ms, err, sizeof err), 0);
            assert_int_equal(ms[0].nv, 453);
            assert_int_equal(ms[0].nt, 948);
            float lo[3], hi[3];
            lt_mesh_bounds(&ms[0], lo, hi);
            float ext = 0;
            for (int k = 0; k < 3; k++) {
                assert_true(fabsf(lo[k] + hi[k]) < 1e-5f);
                if (hi[k] - lo[k] > ext) ext = hi[k] - lo[k];
            }
            assert_true(fabsf(ext - 2) < 1e-5f);
            assert_int_equal(sc.camera.automatic, 1);
            /* framed: every instance's box corners inside the image */
            lt_raster_camera cam;
            lt_scene_camera_matrices(&sc, &cam);
            for (int j = 0; j < sc.ninstances; j++) {
                for (int corner = 0; corner < 8; corner++) {
                    double p[3] = {sc.instances[j].translate[0] + (corner & 1 ? 1 : -1),
                                   (corner & 2 ? 1 : -1), (corner & 4 ? 1 : -1)};
                    double x, y;
                    assert_true(project(&cam, sc.width, sc.height, p, &x, &y) > sc.camera.znear);
                    assert_true(x > 0 && x < sc.width && y > 0 && y < sc.height);
                }
            }
            lt_raster_draw draws[3];
            lt_scene_draws(&sc, ms, draws);
            assert_int_equal(draws[1].nt, 948);
            assert_int_equal(draws[1].cull_back, 1);
            assert_memory_equal(draws[2].model, sc.instances[2].model, sizeof draws[2].model);
            lt_scene_meshes_free(ms, sc.nmeshes);
        }
        lt_scene_free(&sc);
    }
}

static void test_data_missing(void **state)
{
    (void)state;
    lt_scene sc;
    lt_scene_opts o = {0, "/nonexistent/lutra-data"};
    assert_int_equal(lt_scene_builtin("bunny", &o, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/lutra-data"));
    setenv("LUTRA_DATA", "/nonexistent/env-data", 1);
    assert_int_equal(lt_scene_builtin("dragon", NULL, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "LUTRA_DATA=/nonexistent/env-data"));
    char dir[1024];
    assert_int_equal(lt_scene_data_dir(dir, sizeof dir, err, sizeof err), -1);
    if (have_data()) {
        setenv("LUTRA_DATA", LT_TEST_DATA, 1);
        assert_int_equal(lt_scene_data_dir(dir, sizeof dir, err, sizeof err), 0);
        assert_string_equal(dir, LT_TEST_DATA);
    }
    unsetenv("LUTRA_DATA");
    assert_int_equal(lt_scene_builtin("nosuch", NULL, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown built-in scene 'nosuch'"));
    assert_int_equal(lt_scene_load("nosuch", NULL, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "neither a built-in"));
}

/* ---- the scene files ---- */

static void test_files_match_builtins(void **state)
{
    (void)state;
    const char *names[4] = {"chart", "extremes", "bunny", "dragon"};
    for (int i = 0; i < 4; i++) {
        if (i >= 2 && !have_data()) continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/scenes/%s.scene", LT_SOURCE_DIR, names[i]);
        lt_scene a, b;
        assert_int_equal(lt_scene_builtin(names[i], &data_opts, &a, err, sizeof err), 0);
        if (lt_scene_load_file(path, &data_opts, &b, err, sizeof err) != 0) fail_msg("%s", err);
        assert_string_equal(b.name, names[i]);
        assert_scene_equal(&a, &b);
        lt_scene_free(&a);
        lt_scene_free(&b);
    }
    if (!have_data()) skip();
    lt_scene sc;
    char path[1024];
    snprintf(path, sizeof path, "%s/scenes/example.scene", LT_SOURCE_DIR);
    if (lt_scene_load(path, &data_opts, &sc, err, sizeof err) != 0) fail_msg("%s", err);
    assert_int_equal(sc.width, 960);
    assert_int_equal(sc.ninstances, 4);
    assert_int_equal(sc.meshes[2].kind, LT_SCENE_MESH_FILE);
    assert_true(strstr(sc.meshes[2].path, "bun_zipper_res4.ply") != NULL);
    lt_mesh *ms;
    assert_int_equal(lt_scene_meshes_load(&sc, &ms, err, sizeof err), 0);
    lt_scene_meshes_free(ms, sc.nmeshes);
    lt_scene_free(&sc);
}

static void test_write_round_trip(void **state)
{
    (void)state;
    const char *names[2] = {"chart", "extremes"};
    for (int i = 0; i < 2; i++) {
        lt_scene a, b;
        assert_int_equal(lt_scene_builtin(names[i], NULL, &a, err, sizeof err), 0);
        char *buf = NULL;
        size_t n = 0;
        FILE *f = open_memstream(&buf, &n);
        assert_non_null(f);
        assert_int_equal(lt_scene_write(f, &a), 0);
        fclose(f);
        if (lt_scene_parse("mem.scene", buf, n, NULL, &b, err, sizeof err) != 0) fail_msg("%s", err);
        assert_scene_equal(&a, &b);
        free(buf);
        lt_scene_free(&a);
        lt_scene_free(&b);
    }
}

static void test_syntax(void **state)
{
    (void)state;
    const char *t = "# comment only line\n"
                    "\n"
                    "  size   64 32   # trailing comment\r\n"
                    "cull none\n"
                    "camera auto dir 1 0 0 fov 60\n"
                    "material \"a\" rho 0.1 0.2 0.3 roughness 1e-6 reflectivity 0 edgetint 1\n"
                    "material b\n"
                    "mesh s sphere 8\n"
                    "mesh p plane 2\n"
                    "instance s a translate 1 2 3 rotate 0 90 0 scale 2\n"
                    "instance p b scale 1 2 3";
    lt_scene sc;
    if (lt_scene_parse("dir/t.scene", t, strlen(t), NULL, &sc, err, sizeof err) != 0) fail_msg("%s", err);
    assert_string_equal(sc.name, "t");
    assert_int_equal(sc.width, 64);
    assert_int_equal(sc.height, 32);
    assert_int_equal(sc.cull_back, 0);
    assert_int_equal(sc.camera.automatic, 1);
    assert_true(sc.camera.dir[0] == 1 && sc.camera.fov_deg == 60);
    assert_true(sc.materials[0].rho[2] == 0.3f && sc.materials[0].s == 1e-6f && sc.materials[0].g[1] == 1);
    assert_true(sc.materials[1].rho[0] == 0.8f && sc.materials[1].s == 0.5f && sc.materials[1].r[0] == 0.04f);
    assert_true(sc.instances[1].scale[1] == 2 && sc.instances[0].scale[2] == 2);
    /* rotate 90 about y takes +x to -z: column 0 of the model is (0, 0, -1) * scale 2 */
    const float *m = sc.instances[0].model;
    assert_true(fabsf(m[0]) < 1e-6f && fabsf(m[2] + 2) < 1e-6f && fabsf(m[8] - 2) < 1e-6f);
    assert_true(m[12] == 1 && m[13] == 2 && m[14] == 3);
    /* automatic framing: two meshes at known places */
    lt_mesh *ms;
    assert_int_equal(lt_scene_meshes_load(&sc, &ms, err, sizeof err), 0);
    assert_int_equal(ms[0].nt, 8 * 6);
    assert_int_equal(ms[1].nt, 8);
    assert_int_equal(ms[1].nv, 9);
    /* the plane is counter-clockwise seen from +y */
    const float *P = ms[1].positions;
    const uint32_t *I = ms[1].indices;
    float e1[3], e2[3];
    for (int k = 0; k < 3; k++) e1[k] = P[3 * I[1] + k] - P[3 * I[0] + k], e2[k] = P[3 * I[2] + k] - P[3 * I[0] + k];
    assert_true(e1[2] * e2[0] - e1[0] * e2[2] > 0);
    assert_true(sc.camera.eye[0] > sc.camera.target[0] && sc.camera.znear > 0 && sc.camera.zfar > sc.camera.znear);
    lt_scene_meshes_free(ms, sc.nmeshes);
    lt_scene_free(&sc);
}

static void test_instance_matrix(void **state)
{
    (void)state;
    float m[16];
    /* Rz * Ry * Rx: rotate x by 90 then z by 90 takes +y -> +z -> +z, and +z -> -y -> +x */
    const float t[3] = {0, 0, 0}, r[3] = {90, 0, 90}, s[3] = {1, 1, 1};
    lt_scene_instance_matrix(t, r, s, m);
    /* column 1 = image of +y, column 2 = image of +z */
    assert_true(fabsf(m[4]) < 1e-6f && fabsf(m[5]) < 1e-6f && fabsf(m[6] - 1) < 1e-6f);
    assert_true(fabsf(m[8] - 1) < 1e-6f && fabsf(m[9]) < 1e-6f && fabsf(m[10]) < 1e-6f);
    assert_true(m[3] == 0 && m[7] == 0 && m[11] == 0 && m[15] == 1);
}

/* ---- errors: exact file:line:col and what was expected ---- */

typedef struct {
    const char *text;
    const char *want; /* the error starts with this */
} err_case;

static void test_errors(void **state)
{
    (void)state;
    static const err_case cases[] = {
        {"size 1280 abc\n", "t.scene:1:11: expected an integer for the image height, got 'abc'"},
        {"size 0 720\n", "t.scene:1:6: the image width 0 is outside 1..16384"},
        {"size 100000 720\n", "t.scene:1:6: the image width 100000 is outside 1..16384"},
        {"size 99999999999999999999 720\n", "t.scene:1:6: expected an integer for the image width"},
        {"size 1280\n", "t.scene:1:10: expected an integer for the image height, got end of line"},
        {"size 10 10 extra\n", "t.scene:1:12: expected end of line after size W H, got 'extra'"},
        {"size 10 10\nsize 10 10\n", "t.scene:2:1: duplicate 'size' (first given at line 1)"},
        {"material m roughness abc\n", "t.scene:1:22: expected a number for roughness, got 'abc'"},
        {"material m roughness 1.5\n", "t.scene:1:22: roughness 1.5 is outside [0, 1]"},
        {"material m roughness nan\n", "t.scene:1:22: expected a finite number for roughness, got 'nan'"},
        {"material m roughness\n", "t.scene:1:21: expected a number for roughness, got end of line"},
        {"material m rho 1e400\n", "t.scene:1:16: expected a finite number for rho, got '1e400'"},
        {"material m rho -0.1\n", "t.scene:1:16: rho -0.1 is outside [0, 1]"},
        {"material m reflectivity 1\n", "t.scene:1:25: reflectivity 1 is outside [0, 1)"},
        {"material m edgetint inf\n", "t.scene:1:21: expected a finite number for edgetint, got 'inf'"},
        {"material m rho 0.5 0.5\n", "t.scene:1:23: expected a number for rho (blue;"},
        {"material m rho 0.5 0.5 2\n", "t.scene:1:24: rho (blue; give 1 value for grey or 3 for RGB) 2 is outside"},
        {"material m rho 0.5 rho 0.5\n", "t.scene:1:20: duplicate rho (already given at column 12)"},
        {"material m shiny 1\n", "t.scene:1:12: expected a material property (rho, roughness, reflectivity, "
                                 "edgetint), got 'shiny'"},
        {"material m\nmaterial m\n", "t.scene:2:10: duplicate material 'm'"},
        {"material bad/name\n", "t.scene:1:13: expected a name (letters, digits, '_', '-', '.') for the material"},
        {"material\n", "t.scene:1:9: expected a name for the material, got end of line"},
        {"foo 1\n", "t.scene:1:1: expected a keyword (size, environment, camera, cull, material, mesh, instance), "
                    "got 'foo'"},
        {"  Size 1 1\n", "t.scene:1:3: expected a keyword"},
        {"instance a b\n", "t.scene:1:10: undefined mesh 'a' (define it with a 'mesh' line before this)"},
        {"mesh s sphere 32\ninstance s nomat\n", "t.scene:2:12: undefined material 'nomat'"},
        {"mesh s sphere 33\n", "t.scene:1:15: sphere segments 33 must be even"},
        {"mesh s sphere 100000\n", "t.scene:1:15: sphere segments 100000 is outside 4..4096"},
        {"mesh s sphere x\n", "t.scene:1:15: expected an integer for sphere segments, got 'x'"},
        {"mesh s plane 0\n", "t.scene:1:14: plane subdivisions 0 is outside 1..1024"},
        {"mesh s cube 1\n", "t.scene:1:8: expected 'sphere N', 'plane N' or 'file PATH' for mesh 's', got 'cube'"},
        {"mesh s file missing.obj\n", "t.scene:1:13: cannot read mesh file 'missing.obj' (resolved to missing.obj)"},
        {"mesh s file x.stl\n", "t.scene:1:13: expected a .obj or .ply file for mesh 's', got 'x.stl'"},
        {"mesh s sphere 8\nmesh s plane 1\n", "t.scene:2:6: duplicate mesh 's'"},
        {"mesh s sphere 8 9\n", "t.scene:1:17: expected end of line after the mesh, got '9'"},
        {"environment nope.exr\n", "t.scene:1:13: cannot read environment 'nope.exr'"},
        {"environment \"unterminated\n", "t.scene:1:13: unterminated quoted string"},
        {"environment \"a\"b\n", "t.scene:1:16: expected a space after the closing '\"'"},
        {"environment\n", "t.scene:1:12: expected a file path for environment, got end of line"},
        {"cull sometimes\n", "t.scene:1:6: expected 'back' or 'none' for cull, got 'sometimes'"},
        {"camera eye 0 0 1\n", "t.scene:1:17: expected target X Y Z for the camera, got end of line"},
        {"camera eye 0 0 1 target 0 0 1\n", "t.scene:1:18: the camera target must differ from the eye"},
        {"camera eye 0 0 5 target 0 0 0 up 0 0 1\n", "t.scene:1:31: camera up (0 0 1) is zero or parallel"},
        {"camera eye 0 0 5 target 0 0 0 fov 180\n", "t.scene:1:35: fov 180 is outside (0, 180)"},
        {"camera eye 0 0 5 target 0 0 0 near 10 far 1\n", "t.scene:1:39: far 1 must be greater than near 10"},
        {"camera eye 0 0 5 target 0 0 0 near 1e-9 far 1e6\n", "t.scene:1:41: far/near"},
        {"camera eye 0 0 5 target 0 0 0 eye 1 1 1\n", "t.scene:1:31: duplicate eye (already given at column 8)"},
        {"camera eye 0 0 1e9 target 0 0 0\n", "t.scene:1:16: the camera eye 1e+09 is outside [-1e+06, 1e+06]"},
        {"camera auto dir 0 0 0\n", "t.scene:1:13: camera dir must not be zero"},
        {"camera auto near 1\n", "t.scene:1:13: expected a camera property (dir, up, fov), got 'near'"},
        {"camera auto\ncamera auto\n", "t.scene:2:1: duplicate 'camera' (first given at line 1)"},
        {"mesh s sphere 8\nmaterial m\ninstance s m scale 0\n", "t.scene:3:20: scale 0 is outside 1e-6..1e6"},
        {"mesh s sphere 8\nmaterial m\ninstance s m translate 1 2\n",
         "t.scene:3:27: expected a number for translate, got end of line"},
        {"mesh s sphere 8\nmaterial m\ninstance s m spin 1\n",
         "t.scene:3:14: expected a instance property (translate, rotate, scale), got 'spin'"},
        {"material m\x01\n", "t.scene:1:11: unexpected control character 0x01"},
        {"material m\n\n\nmaterial n roughness 2\n", "t.scene:4:22: roughness 2 is outside [0, 1]"},
        {"material m\n", "t.scene: no instances: expected at least one 'instance MESH MATERIAL' line"},
        {"", "t.scene: no instances"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        lt_scene sc;
        size_t before = lt_mem_get_stats().current;
        int rc = lt_scene_parse("t.scene", cases[i].text, strlen(cases[i].text), NULL, &sc, err, sizeof err);
        if (rc == 0) fail_msg("case %zu parsed, expected: %s", i, cases[i].want);
        if (strncmp(err, cases[i].want, strlen(cases[i].want)) != 0)
            fail_msg("case %zu:\n  got:  %s\n  want: %s", i, err, cases[i].want);
        assert_null(sc.materials);
        assert_int_equal(lt_mem_get_stats().current, before);
    }
    /* a NUL byte in the middle of a line */
    const char nul[] = "size 1 1\nmat\0erial m\n";
    lt_scene sc;
    assert_int_equal(lt_scene_parse("t.scene", nul, sizeof nul - 1, NULL, &sc, err, sizeof err), -1);
    assert_string_equal(err, "t.scene:2:4: unexpected NUL byte (is this a text file?)");
    /* a line too long */
    size_t n = 9000;
    char *lng = lt_malloc(n + 1);
    memset(lng, 'x', n);
    lng[n] = 0;
    assert_int_equal(lt_scene_parse("t.scene", lng, n, NULL, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "t.scene:1:8193: line is longer than 8192 bytes"));
    lt_free(lng);
    /* a missing file */
    assert_int_equal(lt_scene_load_file("/nonexistent/x.scene", NULL, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.scene"));
    /* a relative mesh path is relative to the scene file: the error shows where it looked */
    const char *rel = "mesh s file sub/m.obj\n";
    assert_int_equal(lt_scene_parse("/some/dir/t.scene", rel, strlen(rel), NULL, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "resolved to /some/dir/sub/m.obj"));
    /* $data/ without a data folder */
    const char *dat = "mesh s file $data/meshes/none.obj\n";
    lt_scene_opts o = {0, "/nonexistent/data"};
    assert_int_equal(lt_scene_parse("t.scene", dat, strlen(dat), &o, &sc, err, sizeof err), -1);
    assert_non_null(strstr(err, "t.scene:1:13: mesh file '$data/meshes/none.obj'"));
    assert_non_null(strstr(err, "/nonexistent/data"));
}

/* A mesh file that loads but is bad is reported by lt_scene_meshes_load, naming the file. */
static void test_bad_mesh_file(void **state)
{
    (void)state;
    char dir[] = "/tmp/lutra-scene-XXXXXX";
    assert_non_null(mkdtemp(dir));
    char obj[256], scn[256];
    snprintf(obj, sizeof obj, "%s/bad.obj", dir);
    snprintf(scn, sizeof scn, "%s/s.scene", dir);
    FILE *f = fopen(obj, "w");
    fputs("v 0 0 0\nf 1 2 3\n", f);
    fclose(f);
    f = fopen(scn, "w");
    fputs("mesh m file bad.obj\nmaterial x\ninstance m x\n", f);
    fclose(f);
    lt_scene sc;
    if (lt_scene_load(scn, NULL, &sc, err, sizeof err) != 0) fail_msg("%s", err);
    lt_mesh *ms;
    size_t before = lt_mem_get_stats().current;
    assert_int_equal(lt_scene_meshes_load(&sc, &ms, err, sizeof err), -1);
    assert_non_null(strstr(err, "bad.obj"));
    assert_null(ms);
    assert_int_equal(lt_mem_get_stats().current, before);
    lt_scene_free(&sc);
    remove(obj);
    remove(scn);
    rmdir(dir);
}

/* Mutated and truncated scene files: never a crash or a leak, always a message naming the file. */
static void test_fuzz(void **state)
{
    (void)state;
    lt_scene base;
    assert_int_equal(lt_scene_builtin("extremes", NULL, &base, err, sizeof err), 0);
    char *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&text, &n);
    lt_scene_write(f, &base);
    fclose(f);
    lt_scene_free(&base);
    char *buf = malloc(n + 64);
    uint32_t seed = 12345;
    static const char alphabet[] = " \t\n#\"\\0123456789.-+eEnaix/$\x01\x7f";
    int ok = 0, bad = 0;
    size_t before = lt_mem_get_stats().current;
    for (int it = 0; it < 3000; it++) {
        memcpy(buf, text, n);
        size_t len = n;
        int kind = it % 4;
        seed = seed * 1664525u + 1013904223u;
        if (kind == 0) {
            len = (seed >> 8) % (n + 1); /* truncate */
        } else {
            int edits = 1 + (int)((seed >> 4) % 4);
            for (int e = 0; e < edits; e++) {
                seed = seed * 1664525u + 1013904223u;
                size_t at = (seed >> 8) % len;
                seed = seed * 1664525u + 1013904223u;
                char ch = alphabet[(seed >> 8) % (sizeof alphabet - 1)];
                if (kind == 1) buf[at] = ch;                         /* replace */
                else if (kind == 2 && len + 1 < n + 64) {            /* insert */
                    memmove(buf + at + 1, buf + at, len - at);
                    buf[at] = ch;
                    len++;
                } else if (len > 1) {                                /* delete */
                    memmove(buf + at, buf + at + 1, len - at - 1);
                    len--;
                }
            }
        }
        lt_scene sc;
        if (lt_scene_parse("f.scene", buf, len, NULL, &sc, err, sizeof err) == 0) {
            ok++;
            for (int i = 0; i < sc.nmaterials; i++) {
                char b[128];
                assert_null(lt_scene_material_check(&sc.materials[i], b, sizeof b));
            }
            for (int i = 0; i < sc.ninstances; i++) {
                assert_true(sc.instances[i].mesh >= 0 && sc.instances[i].mesh < sc.nmeshes);
                assert_true(sc.instances[i].material >= 0 && sc.instances[i].material < sc.nmaterials);
            }
            lt_scene_free(&sc);
        } else {
            bad++;
            assert_true(strncmp(err, "f.scene:", 8) == 0);
        }
    }
    assert_int_equal(lt_mem_get_stats().current, before);
    assert_true(ok > 0 && bad > 0);
    free(buf);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_chart),           cmocka_unit_test(test_chart_camera),
        cmocka_unit_test(test_extremes),        cmocka_unit_test(test_mesh_builtins),
        cmocka_unit_test(test_data_missing),    cmocka_unit_test(test_files_match_builtins),
        cmocka_unit_test(test_write_round_trip), cmocka_unit_test(test_syntax),
        cmocka_unit_test(test_instance_matrix), cmocka_unit_test(test_errors),
        cmocka_unit_test(test_bad_mesh_file),   cmocka_unit_test(test_fuzz),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
