/* tables/lut_bake.h: baking the directional-albedo tables from shading/model.h, multi-threaded,
 * in double, then quantizing (tables/lut.h).
 *
 * "Model only what a scene requires": a spec names one quantity, its format, and which of the
 * quantity's parameters are axes (with resolution, range and node map); the others are fixed
 * values, so a material with fixed (r, g) gets a 2D (mu, s) slice of E_ss^F, or a 1D mu slice if s
 * is fixed too. lt_tab_bake bakes exactly the specs given.
 *
 * Deterministic: every grid value is a fixed quadrature (shading/albedo.c) evaluated in double,
 * written only by its own work item, so the result is bit-identical for any thread count. */
#ifndef LT_TABLES_LUT_BAKE_H
#define LT_TABLES_LUT_BAKE_H

#include "platform/threads.h"
#include "tables/lut.h"

typedef struct lt_tab_spec {
    int quantity;         /* lt_tab_quantity */
    lt_tab_format format;
    int ndims;            /* axes below, in storage order (axis 0 fastest) */
    lt_tab_axis axis[LT_TAB_MAX_DIMS];
    float fixed[LT_P_COUNT]; /* values for the quantity's parameters that are not axes */
    int remap;            /* store unorm codes over the table's own [min, max] */
} lt_tab_spec;

/* The quantity's parameters, natural order (e.g. Ess: mu, s, r, g). Returns how many. */
int lt_tab_quantity_params(int quantity, int params[LT_P_COUNT]);
/* Default range of a parameter: [0, 1], r: [0, LT_R_MAX]. */
void lt_tab_param_range(int param, float *lo, float *hi);
/* Resolution of DESIGN.md section 2: mu 32, s 32, r 16 (32 for F_avg), g 16 (32 for F_avg). */
int lt_tab_default_res(int quantity, int param);

/* Fills a spec with the quantity's full axes. res[param] <= 0 means the default. Node maps:
 * LT_MAP_SQUARE for mu (mu_i = (i/(n-1))^2), LT_MAP_SQUARE_HI for r (denser towards the clamp),
 * LT_MAP_LINEAR for s and g. */
void lt_tab_spec_full(lt_tab_spec *sp, int quantity, lt_tab_format format, const int res[LT_P_COUNT]);

/* Checks a spec: known quantity and format, axes that are distinct parameters of the quantity,
 * res in 2..4096, ranges inside the parameter's range. Returns 0 or -1 with a message. */
int lt_tab_spec_check(const lt_tab_spec *sp, char *err, size_t errlen);

/* Bakes the values (double, before quantization) of one spec into values[count]. pool may be
 * NULL (single thread). Returns 0, or -1 on a bad spec or out of memory. */
int lt_tab_bake_values(const lt_tab_spec *sp, double *values, lt_pool *pool, char *err, size_t errlen);
/* Bakes n specs into out[0..n-1] (allocated here; free each with lt_tab_free). On failure every
 * out[] is freed and -1 returned with a message. */
int lt_tab_bake(lt_tab *out, const lt_tab_spec *specs, int n, lt_pool *pool, char *err, size_t errlen);

/* The compacted quadrature of E(mu, s) (lt_model_ss_nodes with nodes merged in 0.5% bins of
 * c = w_o.h; error in sum w F(c) < 1e-6) into growing lt_malloc buffers *c, *w of *cap. Returns the
 * node count, or 0 when out of memory. E = sum w, E_ss^F = sum w F(c). */
size_t lt_tab_nodes(double mu, double s, double **c, double **w, size_t *cap);

/* Double-precision value of a quantity at parameters p[LT_P_COUNT] (by lt_tab_param), straight
 * from shading/model.h. Slow for the averaged quantities (E_avg, D0, E_spec0,avg: ~20-150 ms). */
double lt_tab_eval(int quantity, const double p[LT_P_COUNT]);

#endif
