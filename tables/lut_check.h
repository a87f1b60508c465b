/* tables/lut_check.h: the two energy checks of the model: the paper's reduction bound f(g)
 * (eq. 3 with the erratum) and the white furnace. Both run on explicit parameter lists so the
 * extremes of DESIGN.md section 7 are in the sweep. */
#ifndef LT_TABLES_LUT_CHECK_H
#define LT_TABLES_LUT_CHECK_H

#include "platform/threads.h"
#include "tables/lut.h"

typedef struct lt_sweep {
    int n[LT_P_COUNT];          /* values per parameter (mu, s, r, g) */
    const double *v[LT_P_COUNT];
} lt_sweep;

/* A default dense sweep: res uniform nodes per parameter plus the extremes
 * mu in {0, 1e-7, 1}, s in {0, 1e-6, 1}, r in {0, LT_R_MAX}, g multiples of 0.05 (fg) or
 * uniform (furnace). Fills storage (caller's, >= res + 3 per parameter). */
void lt_sweep_default(lt_sweep *sw, double *storage[LT_P_COUNT], const int res[LT_P_COUNT], int g_step20);

typedef struct lt_fg_row {
    double g;
    double f;           /* min over (mu, s, r) of D'(mu, s, r, g) / D0(mu, s, r) */
    double mu, s, r;    /* argmin */
    double weight;      /* the diffuse weight the model uses, lt_model_diffuse_weight_d(g) */
} lt_fg_row;

/* rows[sw->n[G]]. Points with D0 < 1e-9 (the mirror at mu = 0, where D' = D0 = 0) impose no
 * constraint and are skipped. Returns 0 or -1 (out of memory). */
int lt_fg_compute(const lt_sweep *sw, lt_fg_row *rows, lt_pool *pool);

/* The per-(r, g) bound: f_rg[ir + n_r ig] = min over the sweep's (mu, s) of D'/D0 at the sweep's
 * r and g nodes (the points lt_fg_compute skips are skipped; +Inf where nothing constrains). This
 * is what the `bound` diffuse variant scales D0 by (tables/fbound.h). Returns 0 or -1. */
int lt_fg_compute_rg(const lt_sweep *sw, double *f_rg, lt_pool *pool);

/* Least-squares cubic c0 + c1 g + c2 g^2 + c3 g^3 through (g, f). */
void lt_fg_cubic(const lt_fg_row *rows, int n, double c[4]);

typedef struct lt_furnace_stat {
    double max_total, max_at[LT_P_COUNT];  /* rho = 1 */
    double min_total, min_all_at[LT_P_COUNT]; /* rho = 1, every g */
    double mean_total;                     /* rho = 1, over every point */
    double min_total_g0, min_at[LT_P_COUNT]; /* rho = 1, g = 0 */
    double max_loss, loss_at[LT_P_COUNT];  /* rho = 0, conductors (r >= 0.5, g >= 0.5): 1 - E_spec */
    double mean_loss;
    double max_loss_ss;                    /* the same without the multiple-scattering lobe */
    long points, nloss;
} lt_furnace_stat;

/* The diffuse variants of render/material.h: the original and `albedo` have the same albedo
 * rho D' (they differ in the incoming side's shape, which no albedo sees); `bound` scales D0 by
 * f(r, g) from tables/fbound.h. */
typedef struct lt_furnace {
    lt_furnace_stat orig, reduced, bound, albedo;
} lt_furnace;

/* The furnace as the Split Integral renderer sees it: every albedo read from the tables
 * t[LT_TQ_E], t[LT_TQ_EAVG], t[LT_TQ_FAVG], t[LT_TQ_ESS], t[LT_TQ_D0] (full-axis tables indexed by
 * quantity, sampled multilinearly at the sweep points, which are mostly off-grid). Per point:
 *   spec = E_ss^F + F_ms(F_avg, E_avg) (1 - E)
 *   original: spec + max(0, 1 - spec)      (rho D', D' = 1 - E_spec)
 *   reduced:  spec + w(g) D0               (w = lt_model_diffuse_weight)
 *   bound:    spec + f(r, g) D0            (f = lt_fbound)
 *   albedo:   as original
 * Loss (rho = 0, conductors: r >= 0.5 and g >= 0.5) = 1 - spec. Returns 0 or -1. */
int lt_furnace_run(const lt_sweep *sw, const lt_tab *t, lt_furnace *out, lt_pool *pool);

#endif
