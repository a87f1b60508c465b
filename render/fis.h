/* render/fis.h: the fis shading path, filtered importance sampling (Colbert and Krivanek, GPU Gems 3
 * ch. 20; DESIGN.md section 3) of the same model as render/is.h (reduced or original diffuse:
 * m->model).
 *
 * spp samples are split between the GGX lobe (visible-normal sampling) and the cosine lobes
 * (f_ms + f_d) in proportion to their albedos at mu_o (each live lobe gets >= 1 sample, so up to
 * spp + 1 in total). Lobe k's N_k samples are the Hammersley set ((i + 0.5)/N_k, radinv(i)),
 * optionally Cranley-Patterson rotated per pixel (c->fis_rotate: offsets hashed from pixel_index
 * and seed); each reads c->pyr at
 *     lod = max(0, 1/2 log2(Omega_s / Omega_p) + 1),  Omega_s = 1 / (N_k pdf),
 * Omega_p = the level-0 texel solid angle of the equirect in that direction
 * (lt_env_pyramid_texel_sr). The GGX weight is F G2/G1 (D cancels); the cosine weight pi (f_ms +
 * f_d). The s = 0 mirror reads the pyramid at lod 0 in the mirror direction, weight F(mu_o).
 * Deterministic; without rotation the result does not depend on pixel_index or seed at all.
 * Needs c->pyr; c->dist and c->env are not read. Returns LT_IS_* bits like lt_is_shade. */
#ifndef LT_RENDER_FIS_H
#define LT_RENDER_FIS_H

#include "render/is.h"

int lt_fis_shade(const lt_is_ctx *c, const float n[3], const float v[3], const lt_is_mat *m, uint32_t pixel_index,
                 uint32_t seed, int spp, float out_rgb[3]);

/* The lod formula, exposed for tests: pdf per steradian, N samples, Omega_p in sr. */
float lt_fis_lod(double pdf, int N, double omega_p);

#endif
