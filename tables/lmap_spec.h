/* tables/lmap_spec.h: building L_spec, the GGX-prefiltered specular radiance, under n = v = r,
 * weighted by N.L (Karis 2013), by filtered importance sampling (Colbert and Krivanek, GPU Gems 3
 * ch. 20) from the source's mip pyramid: each of S Hammersley GGX samples reads the pyramid at
 * lod = max(0, log2(Omega_s / Omega_p) / 2 + 1), Omega_s = 1 / (S pdf), pdf = D / 4 (n = v),
 * Omega_p the level-0 texel's solid angle there. Deterministic (fixed sample set; each texel
 * written by one task), multi-threaded over rows with lt_pool_for.
 *
 * Level 0 (s = 0) is the mirror: the source area-averaged over each octahedral texel (pyramid
 * lod from the texel's solid angle). Level sizes: N_0 = N; N_k = the power of two >= 5.45/alpha_k
 * (the texel is at most half the lobe's half-width at half maximum), clamped to [8, N]. */
#ifndef LT_TABLES_LMAP_SPEC_H
#define LT_TABLES_LMAP_SPEC_H

#include "platform/threads.h"
#include "tables/env_mip.h"
#include "tables/lmap.h"

/* The level-0 size of every L_spec map (and of the background, its level 0) when nothing says
 * otherwise: the one definition, used by the bakes, the paths and the verbs. */
#define LT_LSPEC_DEFAULT_SIZE 256

typedef struct lt_lspec_opts {
    int size;     /* N (default LT_LSPEC_DEFAULT_SIZE); a power of two is not required */
    int levels;   /* M (default 8) */
    int samples;  /* S per texel (default 128) */
    lt_pool *pool; /* NULL: single-threaded */
    void (*progress)(void *ctx, double done); /* called on worker 0 with done in [0,1]; may be NULL */
    void *progress_ctx;
} lt_lspec_opts;

/* The level sizes for N, M (sizes[M]). */
void lt_lspec_sizes(int n, int m, int *sizes);
/* Builds an f32 L_spec map. Returns 0 or -1 (bad options, out of memory). */
int lt_lspec_build(lt_lmap *out, const lt_env_pyramid *src, const lt_lspec_opts *o);

#endif
