/* tables/fbound.h: the weight of the `bound` diffuse variant (docs/model.md section 6):
 * f(r, g) = min over (mu, s) of D'(mu, s, r, g) / D0(mu, s, r), the largest w(r, g) for which
 * rho w D0 still conserves energy at every (mu, s). The paper's 1 - g is the same bound taken over
 * r as well, which its r -> 1 corner pins to 1 - g for every r (docs/model.md section 3).
 *
 * A 17 x 17 table over r in [0, LT_R_MAX] and g in [0, 1] (1,156 bytes), shipped as constants in
 * tables/fbound_table.c: computing it takes seconds (1,156 E node sets x 289 Fresnel sums), too
 * slow for every render, and a device ships it anyway. `lutra tables fbound` regenerates and
 * checks it. Nodes are rounded down to float, and a lookup adds to 1 - g the smallest margin
 * f - (1 - g) of the enclosing cell's four corners, so w stays at or below the bound wherever the
 * margin is monotone within a cell, and never falls below the paper's 1 - g;
 * `lutra furnace --model bound` measures it off the grid. */
#ifndef LT_TABLES_FBOUND_H
#define LT_TABLES_FBOUND_H

#include "platform/threads.h"
#include "tables/lut_check.h"

#define LT_FBOUND_NR 17
#define LT_FBOUND_NG 17

/* [g][r]: f at r = LT_R_MAX i / 16, g = j / 16. */
extern const float lt_fbound_table[LT_FBOUND_NG * LT_FBOUND_NR];

/* The conservative lookup, r and g clamped like shading/model.h (NaN -> 0). */
double lt_fbound(double r, double g);

/* The sweep the table is computed on: the table's r and g nodes, mu and s on 33 uniform nodes
 * plus mu = 1e-7 and s = 1e-6 (the extremes of `lutra tables fg`). storage: 4 arrays of >= 40. */
void lt_fbound_sweep(lt_sweep *sw, double *storage[LT_P_COUNT]);
/* Computes the table (as floats rounded down) into out[LT_FBOUND_NG * LT_FBOUND_NR]. 0 or -1. */
int lt_fbound_compute(float *out, lt_pool *pool);

#endif
