/* tables/env_mip.h: the mip pyramid of an equirect source, and its bilinear / trilinear sampler.
 * Filtered importance sampling (Colbert and Krivanek) reads it; so can the renderer's fis path.
 *
 * Level k+1 is max(1, w_k/2) x max(1, h_k/2); each texel is the solid-angle-weighted mean of the
 * level-k texels it covers (integer ranges, so odd sizes work), which keeps sum(L * solid angle)
 * equal at every level: a sun keeps its energy as it blurs. Bilinear wraps in u and clamps in v. */
#ifndef LT_TABLES_ENV_MIP_H
#define LT_TABLES_ENV_MIP_H

#include "tables/env_image.h"

#define LT_ENV_MIP_MAX 20

typedef struct lt_env_pyramid {
    int levels;
    lt_image lv[LT_ENV_MIP_MAX]; /* lv[0] is a copy of the source */
} lt_env_pyramid;

int lt_env_pyramid_build(lt_env_pyramid *p, const lt_image *src);
void lt_env_pyramid_free(lt_env_pyramid *p);
/* Bilinear at (u, v) of one image. */
void lt_env_bilinear(const lt_image *im, float u, float v, float rgb[3]);
/* Trilinear: bilinear on levels floor(lod) and floor(lod)+1, lerped; lod clamped to the pyramid. */
void lt_env_pyramid_sample(const lt_env_pyramid *p, const float dir[3], float lod, float rgb[3]);
/* Solid angle of one level-0 texel at direction dir (its row's exact value). */
float lt_env_pyramid_texel_sr(const lt_env_pyramid *p, const float dir[3]);
/* The level-0 row of dir that solid angle belongs to, so a caller that needs it per sample can
 * look up a per-row value it computed once (the prefilter's log2 of it). */
int lt_env_pyramid_row(const lt_env_pyramid *p, const float dir[3]);
/* Direction -> (u, v) in float (the per-sample cost the map-type benchmark measures). */
void lt_env_uv_from_dirf(const float d[3], float *u, float *v);

#endif
