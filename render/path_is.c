/* render/path_is.c: the is and fis paths (render/path.h): Monte Carlo per pixel over the
 * frame's interpolated world attributes, one pixel at a time (render/is.h, render/fis.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "platform/mem.h"
#include "render/fis.h"
#include "render/path.h"
#include "render/path_is_env.h"
#include "tables/lmap_spec.h"

typedef struct is_state {
    lt_render_path kind;
    int spp;
    uint32_t seed;
    const lt_is_ctx *ctx;
    const lt_is_mat *mats;
    const lt_si_lmap *bg;
    lt_path_is_env env; /* when not lent */
    int own_env;
    lt_is_mat *own_mats;
} is_state;

int lt_path_is_env_build(lt_path_is_env *e, const lt_image *env, int lspec_size, int need_dist, lt_pool *pool,
                         char *err, size_t errn)
{
    memset(e, 0, sizeof *e);
    if (lt_env_pyramid_build(&e->pyr, env) != 0) {
        if (err && errn) snprintf(err, errn, "out of memory preparing the environment");
        return -1;
    }
    if (need_dist && lt_env_dist_build(&e->dist, env) != 0) {
        lt_env_pyramid_free(&e->pyr);
        if (err && errn) snprintf(err, errn, "out of memory preparing the environment");
        return -1;
    }
    lt_lspec_opts lo = {lspec_size > 0 ? lspec_size : LT_LSPEC_DEFAULT_SIZE, 1, 1, pool, NULL, NULL};
    lt_lmap m0;
    int bad = lt_lspec_build(&m0, &e->pyr, &lo) != 0;
    if (!bad) {
        bad = lt_si_lmap_from(&e->bg, &m0, LT_LFMT_F32) != 0;
        lt_lmap_free(&m0);
    }
    if (bad) {
        lt_path_is_env_free(e);
        if (err && errn) snprintf(err, errn, "cannot build the background map");
        return -1;
    }
    e->ctx.env = env;
    e->ctx.dist = need_dist ? &e->dist : NULL;
    e->ctx.pyr = &e->pyr;
    return 0;
}

void lt_path_is_env_free(lt_path_is_env *e)
{
    lt_env_pyramid_free(&e->pyr);
    if (e->dist.p_uv) lt_env_dist_free(&e->dist);
    lt_si_lmap_free(&e->bg);
    memset(e, 0, sizeof *e);
}

static void release(void *state)
{
    is_state *s = state;
    if (!s) return;
    if (s->own_env) lt_path_is_env_free(&s->env);
    lt_free(s->own_mats);
    lt_free(s);
}

static int prepare(lt_path_made *out, const lt_path_opts *o, char *err, size_t errn)
{
    is_state *s = lt_calloc(1, sizeof *s);
    if (!s) {
        if (err && errn) snprintf(err, errn, "out of memory");
        return -1;
    }
    s->kind = o->path;
    s->spp = o->spp > 0 ? o->spp : LT_PATH_SPP;
    s->seed = o->seed;
    s->ctx = o->is;
    s->bg = o->background;
    if (!s->ctx || !s->bg) {
        if (!o->env) {
            release(s);
            if (err && errn) snprintf(err, errn, "the %s path needs an environment", lt_render_path_name(o->path));
            return -1;
        }
        if (lt_path_is_env_build(&s->env, o->env, o->lspec_size, o->path == LT_PATH_IS, o->pool, err, errn) != 0) {
            release(s);
            return -1;
        }
        s->own_env = 1;
        if (!s->ctx) s->ctx = &s->env.ctx;
        if (!s->bg) s->bg = &s->env.bg;
    }
    s->mats = o->is_mats;
    if (!s->mats) {
        s->own_mats = lt_malloc((size_t)(o->nmat > 0 ? o->nmat : 1) * sizeof *s->own_mats);
        if (!s->own_mats || lt_is_mats_prepare(o->mats, o->nmat, o->model, s->own_mats) != 0) {
            release(s);
            if (err && errn) snprintf(err, errn, "out of memory preparing the materials");
            return -1;
        }
        s->mats = s->own_mats;
    }
    out->state = s;
    out->nmat = o->nmat;
    return 0;
}

static int background(void *state, const lt_tile_bg *r, void *scratch)
{
    (void)scratch;
    const is_state *s = state;
    return lt_tile_background(s->bg, r);
}

static void shade_run(void *state, const lt_path_run *run)
{
    const is_state *s = state;
    const lt_is_mat *m = &s->mats[run->material];
    const float *eye = run->eye;
    for (int i = 0; i < run->n; i++) {
        float nn[3] = {run->nrm[0][i], run->nrm[1][i], run->nrm[2][i]};
        float v[3] = {eye[0] - run->p[0][i], eye[1] - run->p[1][i], eye[2] - run->p[2][i]};
        float lv = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        float ln = sqrtf(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        for (int k = 0; k < 3; k++) {
            v[k] = lv > 0 ? v[k] / lv : (k == 2);
            nn[k] = ln > 0 && isfinite(ln) ? nn[k] / ln : v[k];
        }
        float rgb[3] = {0, 0, 0};
        if (s->kind == LT_PATH_IS)
            lt_is_shade(s->ctx, nn, v, m, lt_path_run_pixel(run, i), s->seed, s->spp, rgb);
        else
            lt_fis_shade(s->ctx, nn, v, m, lt_path_run_pixel(run, i), s->seed, s->spp, rgb);
        float *px = run->rgba + (size_t)run->pix[i] * 4;
        for (int k = 0; k < 3; k++) px[k] = isfinite(rgb[k]) && rgb[k] > 0 ? (rgb[k] < 3e38f ? rgb[k] : 3e38f) : 0;
        px[3] = 1.0f;
    }
}

const lt_path_ops lt_path_is_ops = {LT_PATH_WORLD, 0, prepare, NULL, background, shade_run, release};
const lt_path_ops lt_path_fis_ops = {LT_PATH_WORLD, 0, prepare, NULL, background, shade_run, release};
