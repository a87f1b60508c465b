/* tables/lmap_diffuse.h: L_ms and L_d, the environment convolved with the multiple-scattering and
 * reduced-diffuse kernels of DESIGN.md section 2:
 *   K_ms(mu; s)    proportional to (1 - E(mu, s)) mu
 *   K_d(mu; s, r)  proportional to (1 - E_spec0(mu, s, r)) mu,
 * normalised so that the convolution of a constant is that constant. Two representations:
 *  - SH9 with zonal coefficients A_l(s[, r]) (tables/sh_env.h): 27 floats of environment plus a
 *    small coefficient table; cheap, but rings around sharp HDR lights (docs/env.md measures it);
 *  - small prefiltered octahedral maps (tables/lmap.h), one level per s (and one map per r for
 *    L_d), made by brute-force convolution of a reduced source: accurate, a few KB each.
 * The s -> level mapping is L_spec's: level = s (M - 1). r levels: r_j = LT_R_MAX j / (R - 1).
 *
 * K_ms vanishes as s -> 0 (E -> 1), and so does F_ms (1 - E): L_ms carries no energy there, and
 * 1 - E below s ~ 0.05 is ~1e-5, down in the albedo quadrature's noise. So K_ms for s < 0.05 is
 * the s = 0.05 kernel (every L stays a weighted mean of the environment). K_d needs no floor: at
 * s = 0, E_spec0 = F(mu) and 1 - F is well defined. */
#ifndef LT_TABLES_LMAP_DIFFUSE_H
#define LT_TABLES_LMAP_DIFFUSE_H

#include "platform/threads.h"
#include "tables/env_image.h"
#include "tables/lmap.h"
#include "tables/sh_env.h"

/* Zonal coefficients on a grid: s_i = i/(ns-1), r_j = LT_R_MAX j/(nr-1) (nr = 1: r unused). */
typedef struct lt_zonal_table {
    int ns, nr;
    float *A; /* [(i * nr + j) * 3 + l] */
} lt_zonal_table;

int lt_zonal_table_ms(lt_zonal_table *t, int ns, lt_pool *pool);
int lt_zonal_table_d(lt_zonal_table *t, int ns, int nr, lt_pool *pool);
void lt_zonal_table_free(lt_zonal_table *t);
/* Bilinear in (s, r). */
void lt_zonal_lookup(const lt_zonal_table *t, float s, float r, float A[3]);
/* Convolved radiance by SH9: A from the table, then lt_sh9_eval. */
void lt_sh9_eval_table(const lt_sh9 *sh, const lt_zonal_table *t, float s, float r, const float n[3], float rgb[3]);

/* A normalised kernel tabulated at mu_i = i / LT_KTAB_N (mu < 0 gives 0), linear in between. */
#define LT_KTAB_N 64
typedef struct lt_ktab {
    float k[LT_KTAB_N + 1];
} lt_ktab;
void lt_ktab_ms(lt_ktab *t, double s);
void lt_ktab_d(lt_ktab *t, double s, double r);
void lt_ktab_cos(lt_ktab *t);
/* A_l of a tabulated kernel (for tests against lt_zonal_coeffs). */
void lt_ktab_coeffs(const lt_ktab *t, double A[3]);

/* A source prepared for brute-force convolution: every texel's direction, radiance, solid angle. */
typedef struct lt_conv_src {
    int n, w; /* texels, and per source row (lt_conv_brute3 sums a row at a time) */
    float *dir, *rgb, *omega;
} lt_conv_src;
int lt_conv_src_make(lt_conv_src *c, const lt_image *env);
void lt_conv_src_free(lt_conv_src *c);
/* sum L K(n.w) dw / sum K(n.w) dw over the source's texels. */
void lt_conv_brute(const lt_conv_src *c, const lt_ktab *k, const float n[3], float rgb[3]);
/* The same with one kernel per channel (channel q weighted by k[q]; RGB reflectivities give each
 * channel its own K_d): rgb[q] = sum L_q K_q(n.w) dw / sum K_q(n.w) dw. */
void lt_conv_brute3(const lt_conv_src *c, const lt_ktab *const k[3], const float n[3], float rgb[3]);

/* Small maps: octahedral N x N at every one of M levels (s_k = k/(M-1)); L_ms one map, L_d nr
 * maps (out[j] for r_j). Brute-force convolution of c (reduce the source first, e.g. to 128x64). */
int lt_lms_maps(lt_lmap *out, const lt_conv_src *c, int n, int m, lt_pool *pool);
int lt_ld_maps(lt_lmap *out, int nr, const lt_conv_src *c, int n, int m, lt_pool *pool);
/* Sample L_d maps at (n, s, r): lerp between the two nearest r maps. */
void lt_ld_sample(const lt_lmap *maps, int nr, const float n[3], float s, float r, float rgb[3]);

#endif
