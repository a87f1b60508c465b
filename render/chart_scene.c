/* render/chart_scene.c: render/chart_scene.h. */
#include "render/chart_scene.h"

#include <string.h>

#include "platform/mem.h"

void lt_chart_scene_free(lt_chart_scene *c)
{
    lt_free(c->pos);
    lt_free(c->nrm);
    lt_free(c->idx);
    memset(c, 0, sizeof *c);
}

int lt_chart_scene_make(lt_chart_scene *c, int segments, int width, int height)
{
    memset(c, 0, sizeof *c);
    if (segments < 4 || segments > 512 || (segments & 1) || width < 1 || height < 1) return -1;
    c->nv = lt_chart_sphere_nv(segments);
    c->pos = lt_malloc(sizeof(float) * 3 * c->nv);
    c->nrm = lt_malloc(sizeof(float) * 3 * c->nv);
    c->idx = lt_malloc(sizeof(uint32_t) * 3 * lt_chart_sphere_nt(segments));
    if (!c->pos || !c->nrm || !c->idx) {
        lt_chart_scene_free(c);
        return -1;
    }
    c->nt = (uint32_t)lt_chart_sphere(segments, c->pos, c->nrm, NULL, c->idx);
    for (int row = 0; row < LT_CHART_ROWS; row++)
        for (int col = 0; col < LT_CHART_COLS; col++) {
            int i = row * LT_CHART_COLS + col;
            lt_chart_material(row, col, &c->mats[i]);
            lt_render_draw *dr = &c->draws[i];
            dr->raster.positions = c->pos;
            dr->raster.indices = c->idx;
            dr->raster.nv = c->nv;
            dr->raster.nt = c->nt;
            dr->raster.cull_back = 1;
            dr->normals = c->nrm;
            dr->material = (uint32_t)i;
            float ctr[3];
            lt_chart_centre(row, col, ctr);
            lt_raster_mat_translate_scale(dr->raster.model, ctr[0], ctr[1], ctr[2], 1.0f);
        }
    lt_render_scene *sc = &c->scene;
    sc->draws = c->draws;
    sc->ndraws = 49;
    sc->materials = c->mats;
    sc->nmaterials = 49;
    float eye[3] = {0, 0, LT_CHART_EYE_Z}, at[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(sc->camera.raster.view, eye, at, up);
    lt_raster_mat_perspective(sc->camera.raster.proj, LT_CHART_FOV_DEG, (double)width / height, LT_CHART_ZNEAR,
                              LT_CHART_ZFAR);
    memcpy(sc->camera.eye, eye, sizeof eye);
    sc->camera.fov_deg = (float)LT_CHART_FOV_DEG;
    return 0;
}
