/* render/si_fixed_chart.c: the chart scene in core code (render/si_fixed_chart.h). */
#include "render/si_fixed_chart.h"

#include <math.h>
#include <string.h>

#include "platform/dmath.h"
#include "platform/mem.h"

void lt_sifx_chart_free(lt_sifx_chart *c)
{
    lt_free(c->pos);
    lt_free(c->nrm);
    lt_free(c->idx);
    memset(c, 0, sizeof *c);
}

int lt_sifx_chart_make(lt_sifx_chart *c, int segments, int width, int height)
{
    memset(c, 0, sizeof *c);
    if (segments < 4 || segments > 512 || (segments & 1) || width < 1 || height < 1) return -1;
    const int S = segments, L = S / 2;
    c->nv = (uint32_t)((L + 1) * (S + 1));
    c->pos = lt_malloc(sizeof(float) * 3 * c->nv);
    c->nrm = lt_malloc(sizeof(float) * 3 * c->nv);
    c->idx = lt_malloc(sizeof(uint32_t) * 3 * (size_t)(S * (S - 2)));
    if (!c->pos || !c->nrm || !c->idx) {
        lt_sifx_chart_free(c);
        return -1;
    }
    const double pi = 3.14159265358979323846;
    for (int r = 0; r <= L; r++)
        for (int k = 0; k <= S; k++) {
            double th = pi * r / L, ph = 2.0 * pi * k / S;
            float *p = c->pos + 3 * (size_t)(r * (S + 1) + k);
            p[0] = (float)(lt_dm_sin(th) * lt_dm_cos(ph));
            p[1] = (float)lt_dm_cos(th);
            p[2] = (float)(-lt_dm_sin(th) * lt_dm_sin(ph));
            memcpy(c->nrm + 3 * (size_t)(r * (S + 1) + k), p, 3 * sizeof(float));
        }
    uint32_t n = 0;
    for (int r = 0; r < L; r++)
        for (int k = 0; k < S; k++) {
            uint32_t a = (uint32_t)(r * (S + 1) + k), b = a + 1, d = (uint32_t)((r + 1) * (S + 1) + k), e = d + 1;
            if (r != 0) c->idx[n++] = a, c->idx[n++] = d, c->idx[n++] = b;
            if (r != L - 1) c->idx[n++] = b, c->idx[n++] = d, c->idx[n++] = e;
        }
    c->nt = n / 3;
    static const double rho0 = 0.8, r0 = 0.04, g0 = 0.0, rho1 = 0.0;
    static const double r1[3] = {0.955, 0.638, 0.538}, g1[3] = {0.9, 0.6, 0.5};
    for (int row = 0; row < 7; row++)
        for (int col = 0; col < 7; col++) {
            int i = row * 7 + col;
            lt_material *m = &c->mats[i];
            double t = col / 6.0;
            m->s = (float)(row / 6.0);
            for (int k = 0; k < 3; k++) {
                m->rho[k] = (float)((1 - t) * rho0 + t * rho1);
                m->r[k] = (float)((1 - t) * r0 + t * r1[k]);
                m->g[k] = (float)((1 - t) * g0 + t * g1[k]);
            }
            lt_render_draw *dr = &c->draws[i];
            dr->raster.positions = c->pos;
            dr->raster.indices = c->idx;
            dr->raster.nv = c->nv;
            dr->raster.nt = c->nt;
            dr->raster.cull_back = 1;
            dr->normals = c->nrm;
            dr->material = (uint32_t)i;
            lt_raster_mat_translate_scale(dr->raster.model, (float)((col - 3) * 2.5), (float)((3 - row) * 2.5), 0.0f, 1.0f);
        }
    lt_render_scene *sc = &c->scene;
    sc->draws = c->draws;
    sc->ndraws = 49;
    sc->materials = c->mats;
    sc->nmaterials = 49;
    float eye[3] = {0, 0, 25.5f}, at[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(sc->camera.raster.view, eye, at, up);
    lt_raster_mat_perspective(sc->camera.raster.proj, 40.0, (double)width / height, 0.1, 100.0);
    memcpy(sc->camera.eye, eye, sizeof eye);
    sc->camera.fov_deg = 40;
    return 0;
}
