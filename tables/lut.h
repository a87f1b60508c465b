/* tables/lut.h: the run-time directional-albedo tables (Split Integral "D" tables): an N-D
 * (1..4 axes) grid of one model quantity, stored as f32, f16, unorm16 or unorm8, with an optional
 * per-table range remap, and a scalar reference sampler (nearest or multilinear, clamp to edge).
 *
 * The struct is plain data (no callbacks) so SIMD samplers can be written against it: element
 * (i0, i1, i2, i3) lives at data[i0 * stride[0] + i1 * stride[1] + ...], axis 0 varies fastest
 * (stride[0] = 1). Node i of an axis sits at lt_tab_node(axis, i):
 *   LT_MAP_LINEAR: x_i = lo + (hi - lo) * i / (res - 1)
 *   LT_MAP_SQUARE: x_i = lo + (hi - lo) * (i / (res - 1))^2       (denser towards lo)
 *   LT_MAP_SQUARE_HI: x_i = hi - (hi - lo) * (1 - i / (res - 1))^2 (denser towards hi)
 * so both ends are samples (mu = 0 and s = 0 are stored, not extrapolated). A stored value q
 * decodes to  offset + scale * d(q),  d(q) = q for f32/f16, q / 65535 for unorm16, q / 255 for
 * unorm8. The quantizer rounds to nearest (ties away from 0 for unorm, to even for f16) and clamps.
 * docs/model.md has the inventory, the resolutions and the measured errors. */
#ifndef LT_TABLES_LUT_H
#define LT_TABLES_LUT_H

#include <stddef.h>
#include <stdint.h>

#define LT_TAB_MAX_DIMS 4

typedef enum lt_tab_format { LT_TAB_F32 = 0, LT_TAB_F16 = 1, LT_TAB_U16 = 2, LT_TAB_U8 = 3, LT_TAB_FORMATS } lt_tab_format;

/* The model parameters a table axis (or a fixed value) can be. */
typedef enum lt_tab_param { LT_P_MU = 0, LT_P_S = 1, LT_P_R = 2, LT_P_G = 3, LT_P_COUNT } lt_tab_param;

typedef enum lt_tab_map { LT_MAP_LINEAR = 0, LT_MAP_SQUARE = 1, LT_MAP_SQUARE_HI = 2 } lt_tab_map;

/* The tabulated quantities (DESIGN.md section 2) and their natural axes:
 *   E(mu, s)  E_avg(s)  F_avg(r, g)  E_ss^F(mu, s, r, g)  D0(mu, s, r)  E_spec0,avg(s, r) */
typedef enum lt_tab_quantity {
    LT_TQ_E = 0,
    LT_TQ_EAVG,
    LT_TQ_FAVG,
    LT_TQ_ESS,
    LT_TQ_D0,
    LT_TQ_ESPEC0AVG,
    LT_TQ_COUNT
} lt_tab_quantity;

typedef struct lt_tab_axis {
    int param; /* lt_tab_param */
    int map;   /* lt_tab_map */
    int res;   /* >= 2 */
    float lo, hi;
} lt_tab_axis;

typedef struct lt_tab {
    int quantity;         /* lt_tab_quantity */
    lt_tab_format format;
    int ndims;            /* 1..LT_TAB_MAX_DIMS */
    lt_tab_axis axis[LT_TAB_MAX_DIMS];
    size_t stride[LT_TAB_MAX_DIMS]; /* in elements */
    float fixed[LT_P_COUNT]; /* values of the parameters that are not an axis (a slice), else 0 */
    float scale, offset;  /* decode: offset + scale * d(q) */
    size_t count;         /* elements */
    size_t bytes;         /* count * element size */
    void *data;           /* 64-byte aligned (lt_malloc_aligned), owned by the table */
} lt_tab;

typedef enum lt_tab_filter { LT_TAB_NEAREST = 0, LT_TAB_LINEAR = 1 } lt_tab_filter;

const char *lt_tab_format_name(lt_tab_format f); /* "f32", "f16", "u16", "u8" */
int lt_tab_format_parse(const char *s);          /* -1 if unknown; accepts unorm16/unorm8 too */
size_t lt_tab_format_size(lt_tab_format f);
const char *lt_tab_quantity_name(int q);         /* "E", "Eavg", "Favg", "Ess", "D0", "Espec0avg" */
int lt_tab_quantity_parse(const char *s);        /* -1 if unknown (case-insensitive) */
const char *lt_tab_param_name(int p);            /* "mu", "s", "r", "g" */

/* Allocates the storage (zeroed) for the given axes; scale = 1, offset = 0. Returns 0, or -1 on
 * bad axes or out of memory (the table is then left empty and lt_tab_free is still safe). */
int lt_tab_alloc(lt_tab *t, int quantity, lt_tab_format format, int ndims, const lt_tab_axis *axes);
void lt_tab_free(lt_tab *t);

double lt_tab_node(const lt_tab_axis *a, int i);
/* Continuous grid coordinate of x on the axis, clamped to [0, res - 1]. */
float lt_tab_coord(const lt_tab_axis *a, float x);

/* Quantizes count = t->count doubles into t. remap != 0 sets offset = min, scale = max - min
 * (when max > min) so unorm formats spend their codes on the table's own range; otherwise
 * offset = 0, scale = 1 and unorm values clamp to [0, 1]. */
void lt_tab_store(lt_tab *t, const double *values, int remap);
/* Decoded value of element i. */
float lt_tab_get(const lt_tab *t, size_t i);
/* The size of one code step (LSB) in decoded units: scale/255, scale/65535; for f16 and f32 the
 * spacing of values in [0.5, 1): 2^-11 and 2^-24 (times scale). */
double lt_tab_lsb(const lt_tab *t);

/* Samples at parameter values x[0..ndims-1] (x[d] for axis d, in parameter units). */
float lt_tab_sample(const lt_tab *t, const float *x, lt_tab_filter filter);

/* IEEE binary16, round to nearest even, saturating at 65504 (tables hold no Inf). */
uint16_t lt_tab_half_from_float(float f);
float lt_tab_half_to_float(uint16_t h);

#endif
