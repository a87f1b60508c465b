/* render/path_si_tables.h: the si tables of a path, lent or built (shared by the float si paths
 * and si-fixed, which reads the si-u16 build). */
#ifndef LT_RENDER_PATH_SI_TABLES_H
#define LT_RENDER_PATH_SI_TABLES_H

#include "render/path.h"

typedef struct lt_path_si_own {
    const lt_si_tables *si; /* what the path reads: lent, or one of the two below */
    lt_si_tables base;      /* built at LT_SI_MU_RES nodes (its L_spec and SH serve every resolution) */
    lt_si_tables res;       /* the D slices again at the asked resolution, over base */
    int own_base, own_res;
} lt_path_si_own;

/* Lends o->si (its D format must be dfmt) or builds the tables of o->mats under o->env. Returns 0
 * or -1 with why. */
int lt_path_si_tables(lt_path_si_own *s, const lt_path_opts *o, lt_tab_format dfmt, char *err, size_t errn);
void lt_path_si_tables_free(lt_path_si_own *s);

#endif
