/* tables/env_dist.h: environment importance sampling for the IS reference: a piecewise-constant
 * 2D distribution over the equirect's texels with weight luminance x sin(theta) (theta at the
 * texel centre), a marginal CDF over rows and a conditional CDF per row (PBRT's Distribution2D).
 *
 * sample(u1, u2) picks a texel and a uniform point inside it in (u, v); its density there is
 * p_uv / (2 pi^2 sin theta) per steradian, which lt_env_dist_pdf returns for any direction, so
 * sample and pdf agree exactly. A black map falls back to uniform weights (sin theta alone). */
#ifndef LT_TABLES_ENV_DIST_H
#define LT_TABLES_ENV_DIST_H

#include "tables/env_image.h"

typedef struct lt_env_dist {
    int w, h;
    float *p_uv;     /* w*h: density over [0,1]^2 of each texel (mean 1) */
    float *row_cdf;  /* h+1: marginal CDF over rows, row_cdf[h] = 1 */
    float *col_cdf;  /* h*(w+1): per-row conditional CDF */
    double total;    /* sum of luminance*sin(theta) over texels, before normalising (0: fallback) */
} lt_env_dist;

int lt_env_dist_build(lt_env_dist *d, const lt_image *env);
void lt_env_dist_free(lt_env_dist *d);
/* u1, u2 in [0,1). Writes a unit direction; returns its pdf per steradian (> 0). */
float lt_env_dist_sample(const lt_env_dist *d, float u1, float u2, float dir[3]);
/* pdf per steradian of a direction (need not be normalised). */
float lt_env_dist_pdf(const lt_env_dist *d, const float dir[3]);
/* The probability of choosing texel (x, y): for tests. */
double lt_env_dist_texel_prob(const lt_env_dist *d, int x, int y);

#endif
