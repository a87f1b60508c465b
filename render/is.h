/* render/is.h: the `is` shading path, the float Monte Carlo reference of the full Imageworks model
 * (DESIGN.md sections 1 and 3) under an equirect environment: f_ss (GGX, height-correlated G2,
 * artist-friendly Fresnel) + f_ms + the diffuse lobe, reduced ((1-g) D0, what the si paths render)
 * or original (E_spec at the material's own g). docs/is.md has the estimators and the numbers.
 *
 * Use:
 *   1. lt_is_mats_prepare(): once per scene (or per material set), outside the frame loop. It
 *      runs the model's double quadratures (shading/model.h, through tables/lut_bake.h's compacted
 *      nodes) into an lt_is_mat per material: E, E_ss^F and the diffuse's E_spec as functions of mu
 *      on the model's own 88-node mu rule plus mu = 0 and 1, and E_avg, F_ms, E_spec,avg. Materials
 *      sharing a roughness share the expensive part; cost ~20 ms (s = 1) to ~150 ms (s -> 0) per
 *      distinct s, single-threaded; ~0 for s = 0.
 *   2. fill an lt_is_ctx with the environment: the sanitized source image, its lt_env_dist (for
 *      is), its lt_env_pyramid (for fis, render/fis.h).
 *   3. per pixel: lt_is_shade() (or lt_fis_shade()). Thread-safe; no allocation; deterministic:
 *      the result is a function of (inputs, pixel_index, seed, spp) only.
 *
 * Directions are world space, unit length: n the shading normal, v towards the viewer. A v below
 * the shading hemisphere (interpolated normals) is treated as grazing (mu_o = 0). */
#ifndef LT_RENDER_IS_H
#define LT_RENDER_IS_H

#include <stdint.h>

#include "render/material.h"
#include "shading/model.h"
#include "tables/env_dist.h"
#include "tables/env_image.h"
#include "tables/env_mip.h"

/* mu nodes of the prepared albedo curves: 0, the 88 nodes of lt_model_avg_nodes, 1. */
#define LT_IS_MU_N (LT_MODEL_AVG_NODES + 2)

/* A material prepared for the is/fis paths. Both diffuse models are prepared; `model` says which
 * one the shade functions render (lt_is_mat_set_model switches it for free). Plain data (~8.7 KB),
 * copyable. */
typedef struct lt_is_mat {
    int model;          /* lt_model_kind rendered by lt_is_shade / lt_fis_shade */
    float rho[3], s, r[3], g[3];
    float wd[3];        /* the model's diffuse weight, lt_model_kind_weight(model, r, g) */
    double alpha;       /* s^2; 0 is the exact mirror */
    lt_nk nk[3];        /* artist-friendly (n, k) per channel */
    float Eavg;         /* E_avg(s) */
    float Fms[3];       /* F_ms(r, g, s), the multiple-scattering lobe's colour */
    float Esd_avg[2][3]; /* [at g]: E_spec,avg at the diffuse's g: [0] g = 0, [1] the material's g */
    float mu[LT_IS_MU_N];      /* ascending, mu[0] = 0, mu[LT_IS_MU_N - 1] = 1 */
    float E[LT_IS_MU_N];       /* E(mu, s) */
    float Ess[3][LT_IS_MU_N];  /* E_ss^F(mu, s, r, g), the single-scatter albedo */
    float Esd[2][3][LT_IS_MU_N]; /* [at g]: E_spec(mu, s, r, g_d) of the diffuse, g_d = 0 or g */
    /* d/dmu of the curves at the nodes (3-point parabolic estimates): run time interpolates by
     * cubic Hermite, within ~1e-5 of the model where linear interpolation is off by 5e-4. */
    float dE[LT_IS_MU_N], dEss[3][LT_IS_MU_N], dEsd[2][3][LT_IS_MU_N];
} lt_is_mat;

/* Prepares n materials, rendering `model` (both models are prepared either way). Returns 0, or -1
 * when out of memory (out[] is then unusable). Inputs are clamped like shading/model.h (NaN -> 0,
 * r to LT_R_MAX). */
int lt_is_mats_prepare(const lt_material *m, int n, lt_model_kind model, lt_is_mat *out);
/* One material (no sharing). */
int lt_is_mat_prepare(const lt_material *m, lt_model_kind model, lt_is_mat *out);
/* Which diffuse lobe a prepared material renders (no recomputation). */
void lt_is_mat_set_model(lt_is_mat *m, lt_model_kind model);
/* Changes rho of a prepared material (rho enters no precomputed curve). */
void lt_is_mat_set_rho(lt_is_mat *m, const float rho[3]);

/* Prepared albedos at mu (cubic Hermite in mu between the nodes), for m->model: E, E_ss^F, E_spec of
 * the diffuse, and the lobes' albedos (what a white furnace returns, per lobe). Tests and AOVs. */
typedef struct lt_is_albedo {
    float E, Ess[3], Esd[3];
    float ss[3], ms[3], d[3]; /* E_ss^F, F_ms (1 - E), diffuse weight * (1 - E_spec_d) */
} lt_is_albedo;
void lt_is_mat_albedo(const lt_is_mat *m, float mu, lt_is_albedo *a);

/* Lobe mask (for tests, AOVs and measuring one lobe). The s = 0 mirror belongs to SS. */
enum { LT_IS_LOBE_SS = 1, LT_IS_LOBE_MS = 2, LT_IS_LOBE_D = 4, LT_IS_LOBE_ALL = 7 };

/* How the is path combines its two techniques. */
typedef enum lt_is_mis {
    LT_IS_MIS_POWER = 0,  /* default: one env sample + one BSDF sample per spp, power heuristic */
    LT_IS_MIS_BALANCE,    /* the same, balance heuristic */
    LT_IS_MIS_ENV_ONLY,   /* environment importance sampling alone (tests) */
    LT_IS_MIS_BSDF_ONLY   /* BSDF sampling alone (tests) */
} lt_is_mis;

/* How is reads radiance from the source image. */
typedef enum lt_is_env_filter {
    LT_IS_ENV_NEAREST = 0, /* default: the texel the direction falls in (piecewise constant, the
                              function lt_env_dist samples exactly) */
    LT_IS_ENV_BILINEAR     /* lt_env_bilinear on env (matches fis and the pyramid at lod 0) */
} lt_is_env_filter;

typedef struct lt_is_ctx {
    const lt_image *env;         /* sanitized equirect source: radiance for is */
    const lt_env_dist *dist;     /* lt_env_dist_build(env): env importance sampling for is */
    const lt_env_pyramid *pyr;   /* lt_env_pyramid_build(env): for fis only (may be NULL for is) */
    int mis;                     /* lt_is_mis */
    int env_filter;              /* lt_is_env_filter */
    int lobes;                   /* LT_IS_LOBE_* mask; 0 means all */
    int fis_rotate;              /* fis: Cranley-Patterson rotate the Hammersley set per pixel */
} lt_is_ctx;

/* Bits of the value the shade functions return. 0 is the normal case. */
enum {
    LT_IS_CLAMPED = 1, /* a channel exceeded FLT_MAX (radiance near 3e38) and was clamped to it */
    LT_IS_NONFINITE = 2, /* a NaN was replaced by 0 (never seen; kept as a guard) */
    LT_IS_BAD_INPUT = 4  /* n or v not finite or zero: 0 was written */
};

/* Outgoing radiance towards v (diffuse lobe: m->model), spp sample pairs (each one environment and one BSDF sample, so
 * 2 spp radiance reads; the s = 0 mirror adds one exact read). spp < 1 counts as 1. */
int lt_is_shade(const lt_is_ctx *c, const float n[3], const float v[3], const lt_is_mat *m, uint32_t pixel_index,
                uint32_t seed, int spp, float out_rgb[3]);

#endif
