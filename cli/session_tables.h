/* cli/session_tables.h: the si tables a session reads from a baked folder (`--tables DIR`)
 * instead of baking them: one set per path, loaded on first use and kept, each checked against
 * what the session is about to render (path, materials, environment, code version, mu nodes,
 * L_spec size and format, reflection) before it is lent to the path (render/path.h's o->si).
 * si-fixed reads the u16 float set baked for it and converts it as at run time. */
#ifndef LT_CLI_SESSION_TABLES_H
#define LT_CLI_SESSION_TABLES_H

#include <stddef.h>

#include "io/tables_dir.h"
#include "render/path.h"

/* The --tables option of every verb that renders through the session (render, bench, error,
 * budget, report). var: const char ** defaulting to NULL. */
#define LT_TABLES_OPT(var)                                                                              \
    {"tables", LT_OPT_STRING, (var), "DIR", "si paths read the tables baked in DIR (lutra tables bake) instead of baking", \
     .dst2 = NULL}

typedef struct lt_baked {
    lt_si_tables t[LT_PATH_COUNT];
    int have[LT_PATH_COUNT];
    double load_ms;
} lt_baked;

/* What the session renders: the key a set must carry. lfmt: 0 the path's default, else 1 + lt_lfmt. */
void lt_baked_want(lt_tables_key *k, lt_render_path path, const lt_material *mats, int nmat, const lt_image *env, int mu_res,
                   int lspec_size, int lfmt, int reflect, lt_model_kind model, int diffuse);
/* The tables of path from dir (loading and checking them on first use). rebake: the command
 * named in a refusal. Returns 0 or -1 with why. */
int lt_baked_get(lt_baked *b, const char *dir, const lt_tables_key *want, lt_render_path path, const char *rebake,
                 const lt_si_tables **out, char *err, size_t errn);
void lt_baked_free(lt_baked *b);

#endif
