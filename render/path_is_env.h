/* render/path_is_env.h: what the is and fis paths read besides their materials: the source
 * environment's mip pyramid (fis), its importance distribution (is), and the background map (a
 * one-level mirror L_spec of the pyramid). Built once per environment; the measuring verbs build
 * one and lend it to every is and fis path they prepare. */
#ifndef LT_RENDER_PATH_IS_ENV_H
#define LT_RENDER_PATH_IS_ENV_H

#include "platform/threads.h"
#include "render/is.h"
#include "render/si.h"

typedef struct lt_path_is_env {
    lt_env_pyramid pyr;
    lt_env_dist dist; /* built only with need_dist */
    lt_si_lmap bg;
    lt_is_ctx ctx;    /* env, dist (or NULL), pyr */
} lt_path_is_env;

/* lspec_size: the background's size (0: LT_LSPEC_DEFAULT_SIZE). Returns 0 or -1 with why. */
int lt_path_is_env_build(lt_path_is_env *e, const lt_image *env, int lspec_size, int need_dist, lt_pool *pool,
                         char *err, size_t errn);
void lt_path_is_env_free(lt_path_is_env *e);

#endif
