/* cli/session_tables.c: cli/session_tables.h. */
#include "cli/session_tables.h"

#include <stdio.h>
#include <string.h>

#include "platform/clock.h"
#include "platform/mem.h"

void lt_baked_want(lt_tables_key *k, lt_render_path path, const lt_material *mats, int nmat, const lt_image *env, int mu_res,
                   int lspec_size, int lfmt, int reflect, lt_model_kind model, int diffuse)
{
    memset(k, 0, sizeof *k);
    snprintf(k->path, sizeof k->path, "%s", lt_render_path_name(path));
    k->mu_res = mu_res > 0 ? mu_res : LT_SI_MU_RES;
    k->lspec_size = lspec_size > 0 ? lspec_size : LT_LSPEC_DEFAULT_SIZE;
    k->lfmt = lfmt > 0 ? lfmt - 1 : (int)lt_si_default_lfmt(path == LT_PATH_SI_FIXED ? LT_TAB_U16 : lt_render_path_dfmt(path));
    k->reflect = reflect;
    k->model = model;
    k->diffuse = diffuse;
    k->mat_hash = lt_tables_hash_materials(mats, nmat);
    k->env_hash = lt_tables_hash_env(env);
    snprintf(k->code, sizeof k->code, "%s", lt_tables_code_version());
}

int lt_baked_get(lt_baked *b, const char *dir, const lt_tables_key *want, lt_render_path path, const char *rebake,
                 const lt_si_tables **out, char *err, size_t errn)
{
    if ((unsigned)path >= LT_PATH_COUNT || !lt_render_path_is_si(path)) return snprintf(err, errn, "--tables: %s reads no si tables", lt_render_path_name(path)), -1;
    if (b->have[path]) {
        *out = &b->t[path];
        return 0;
    }
    uint64_t t0 = lt_clock_ns();
    char file[4096], e2[512];
    if (lt_tables_file(file, sizeof file, dir, lt_render_path_name(path)) != 0) return snprintf(err, errn, "--tables %s: path too long", dir), -1;
    lt_tables_key have;
    lt_blobs bl;
    void *buf;
    if (lt_tables_read(file, &have, &bl, &buf, e2, sizeof e2) != 0) {
        snprintf(err, errn, "--tables: %s (bake it with: %s)", e2, rebake);
        return -1;
    }
    int rc = lt_tables_key_check(file, &have, want, rebake, err, errn);
    if (rc == 0 && lt_si_from_blobs(&b->t[path], &bl, e2, sizeof e2) != 0) {
        snprintf(err, errn, "--tables: %s: %s", file, e2);
        rc = -1;
    }
    lt_free(buf);
    if (rc != 0) return -1;
    const lt_tab_format dfmt = path == LT_PATH_SI_FIXED ? LT_TAB_U16 : lt_render_path_dfmt(path);
    if (b->t[path].dfmt != dfmt || (int)b->t[path].lspec.fmt != want->lfmt) {
        lt_si_free(&b->t[path]);
        return snprintf(err, errn, "--tables: %s: its D or L format is not %s's", file, lt_render_path_name(path)), -1;
    }
    b->have[path] = 1;
    b->load_ms += lt_clock_ms_since(t0);
    *out = &b->t[path];
    return 0;
}

void lt_baked_free(lt_baked *b)
{
    for (int i = 0; i < LT_PATH_COUNT; i++)
        if (b->have[i]) lt_si_free(&b->t[i]);
    memset(b, 0, sizeof *b);
}
