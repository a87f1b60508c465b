/* tests/host/test_chart.c: io's built-in chart (io/scene.c) is the core chart (render/chart.h,
 * render/chart_scene.h) to the bit: vertices, normals, triangles, materials, model matrices and
 * the camera, so a core-only program (bench/cross_render under qemu) renders what `lutra render`
 * renders. Before render/chart.h they were two definitions, one with libm's sinf. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "io/scene.h"
#include "render/chart_scene.h"

static void check_segments(int seg)
{
    char err[256];
    lt_scene sc;
    lt_scene_opts so = {seg, NULL};
    assert_int_equal(lt_scene_load("chart", &so, &sc, err, sizeof err), 0);
    lt_mesh *meshes = NULL;
    assert_int_equal(lt_scene_meshes_load(&sc, &meshes, err, sizeof err), 0);
    lt_chart_scene ch;
    assert_int_equal(lt_chart_scene_make(&ch, seg, sc.width, sc.height), 0);
    assert_int_equal(sc.width, LT_CHART_WIDTH);
    assert_int_equal(sc.height, LT_CHART_HEIGHT);
    assert_int_equal(sc.ninstances, 49);
    assert_int_equal(sc.nmaterials, 49);
    const lt_mesh *m = &meshes[sc.instances[0].mesh];
    assert_int_equal(m->nv, ch.nv);
    assert_int_equal(m->nt, ch.nt);
    assert_memory_equal(m->positions, ch.pos, sizeof(float) * 3 * ch.nv);
    assert_memory_equal(m->normals, ch.nrm, sizeof(float) * 3 * ch.nv);
    assert_memory_equal(m->indices, ch.idx, sizeof(uint32_t) * 3 * ch.nt);
    lt_raster_draw rd[49];
    lt_scene_draws(&sc, meshes, rd);
    for (int i = 0; i < 49; i++) {
        const lt_scene_material *sm = &sc.materials[sc.instances[i].material];
        const lt_material *cm = &ch.mats[ch.draws[i].material];
        assert_memory_equal(sm->rho, cm->rho, sizeof cm->rho);
        assert_memory_equal(sm->r, cm->r, sizeof cm->r);
        assert_memory_equal(sm->g, cm->g, sizeof cm->g);
        assert_true(sm->s == cm->s);
        if (memcmp(rd[i].model, ch.draws[i].raster.model, sizeof rd[i].model) != 0)
            for (int k = 0; k < 16; k++)
                if (rd[i].model[k] != ch.draws[i].raster.model[k])
                    fail_msg("instance %d: model matrix element %d %.9g, the core chart's %.9g", i, k, (double)rd[i].model[k],
                             (double)ch.draws[i].raster.model[k]);
    }
    lt_raster_camera cam;
    lt_scene_camera_matrices(&sc, &cam);
    assert_memory_equal(sc.camera.eye, ch.scene.camera.eye, sizeof ch.scene.camera.eye);
    assert_true(sc.camera.fov_deg == ch.scene.camera.fov_deg);
    if (memcmp(cam.view, ch.scene.camera.raster.view, sizeof cam.view) != 0) fail_msg("view matrices differ");
    /* the projection: io stores near/far as float, the core passes the double constants; allow the
     * rounding of 0.1 to float and nothing more */
    for (int k = 0; k < 16; k++)
        if (fabsf(cam.proj[k] - ch.scene.camera.raster.proj[k]) > 1e-6f * (1.0f + fabsf(cam.proj[k])))
            fail_msg("projection element %d: %.9g vs %.9g", k, (double)cam.proj[k], (double)ch.scene.camera.raster.proj[k]);
    lt_chart_scene_free(&ch);
    lt_scene_meshes_free(meshes, sc.nmeshes);
    lt_scene_free(&sc);
}

static void test_io_chart_is_core_chart(void **state)
{
    (void)state;
    check_segments(LT_CHART_SEGMENTS);
    check_segments(8);
    check_segments(128);
}

static int near(const float *a, const float *b)
{
    return fabsf(a[0] - b[0]) < 1e-6f && fabsf(a[1] - b[1]) < 1e-6f && fabsf(a[2] - b[2]) < 1e-6f;
}

/* The sphere is a unit sphere with unit normals, closed: every edge is shared by two triangles. */
static void test_sphere_closed(void **state)
{
    (void)state;
    enum { S = 16 };
    float pos[3 * (S / 2 + 1) * (S + 1)], nrm[3 * (S / 2 + 1) * (S + 1)];
    uint32_t idx[3 * S * (S - 2)];
    assert_int_equal(lt_chart_sphere(S, pos, nrm, NULL, idx), S * (S - 2));
    assert_int_equal(lt_chart_sphere(7, pos, nrm, NULL, idx), -1);
    for (uint32_t v = 0; v < lt_chart_sphere_nv(S); v++) {
        double l = sqrt((double)pos[3 * v] * pos[3 * v] + (double)pos[3 * v + 1] * pos[3 * v + 1] +
                        (double)pos[3 * v + 2] * pos[3 * v + 2]);
        assert_true(fabs(l - 1.0) < 1e-6);
    }
    /* each directed edge (a, b) of a triangle meets its reverse (b, a) exactly once, over the
     * positions (the seam and the poles repeat vertices at positions equal within 1e-6) */
    int nt = S * (S - 2), bad = 0;
    for (int t = 0; t < nt; t++)
        for (int e = 0; e < 3; e++) {
            const float *a = pos + 3 * idx[3 * t + e], *b = pos + 3 * idx[3 * t + (e + 1) % 3];
            int found = 0;
            for (int u = 0; u < nt; u++)
                for (int f = 0; f < 3; f++) {
                    const float *c = pos + 3 * idx[3 * u + f], *d = pos + 3 * idx[3 * u + (f + 1) % 3];
                    found += near(a, d) && near(b, c);
                }
            bad += found != 1 && !near(a, b);
        }
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_io_chart_is_core_chart), cmocka_unit_test(test_sphere_closed)};
    return cmocka_run_group_tests_name("test_chart", tests, NULL, NULL);
}
