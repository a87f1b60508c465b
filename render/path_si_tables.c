/* render/path_si_tables.c: render/path_si_tables.h. */
#include "render/path_si_tables.h"

#include <stdio.h>
#include <string.h>

static int fail(char *err, size_t errn, const char *msg)
{
    if (err && errn) snprintf(err, errn, "%s", msg);
    return -1;
}

int lt_path_si_tables(lt_path_si_own *s, const lt_path_opts *o, lt_tab_format dfmt, char *err, size_t errn)
{
    memset(s, 0, sizeof *s);
    if ((unsigned)o->model >= LT_MODEL_COUNT) return fail(err, errn, "unknown diffuse model");
    if (o->si) {
        if (o->si->dfmt != dfmt) return fail(err, errn, "the lent si tables are in another D format than the path's");
        if (o->si->model != o->model) return fail(err, errn, "the lent si tables are for another diffuse model");
        s->si = o->si;
        return 0;
    }
    int N = o->mu_res > 0 ? o->mu_res : LT_SI_MU_RES;
    int L = o->lspec_size > 0 ? o->lspec_size : LT_LSPEC_DEFAULT_SIZE;
    if (N < 2 || N > 4096) return fail(err, errn, "mu resolution out of 2..4096");
    if (L < 8 || L > 4096) return fail(err, errn, "L_spec size out of 8..4096");
    if (o->si_base) {
        if (o->si_base->dfmt != dfmt) return fail(err, errn, "the lent si base is in another D format than the path's");
        if (o->si_base->model != o->model) return fail(err, errn, "the lent si base is for another diffuse model");
        if (N == o->si_base->mu_res) {
            s->si = o->si_base;
            return 0;
        }
        if (lt_si_rebuild_d(&s->res, o->si_base, o->mats, N, o->pool, err, errn) != 0) return -1;
        s->own_res = 1;
        s->si = &s->res;
        return 0;
    }
    if (!o->env) return fail(err, errn, "the si paths need an environment");
    lt_si_opts so = {dfmt, o->lfmt > 0 ? (lt_lfmt)(o->lfmt - 1) : (lt_lfmt)-1, L, 0, 0, o->pool, o->reflect, o->diffuse, 0, o->model};
    if (lt_si_build(&s->base, o->env, o->mats, o->nmat, &so, err, errn) != 0) return -1;
    s->own_base = 1;
    s->si = &s->base;
    if (N != s->base.mu_res) {
        if (lt_si_rebuild_d(&s->res, &s->base, o->mats, N, o->pool, err, errn) != 0) {
            lt_path_si_tables_free(s);
            return -1;
        }
        s->own_res = 1;
        s->si = &s->res;
    }
    return 0;
}

void lt_path_si_tables_free(lt_path_si_own *s)
{
    if (s->own_res) lt_si_free_d(&s->res);
    if (s->own_base) lt_si_free(&s->base);
    memset(s, 0, sizeof *s);
}
