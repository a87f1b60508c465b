/* render/si.h: the Split Integral tables of one scene (DESIGN.md section 2), built for the scene's
 * own materials, and the per-pixel SI kernels (si_shade.simd.c, one source per SIMD backend).
 *
 * Per channel c, with mu = n.v and R = reflect(-v, n):
 *   L = L_spec(R, s) Ess_c(mu) + L_ms(n, s) MS_c(mu) + L_d(n, s, r_c) DF_c(mu)
 *   Ess_c(mu) = E_ss^F(mu, s, r_c, g_c)
 *   MS_c(mu)  = F_ms(r_c, g_c, s) (1 - E(mu, s))
 *   DF_c(mu)  = rho_c (1 - g_c) D0(mu, s, r_c)            (the reduced diffuse; render/material.h
 *               has the other variants: rho f(r, g) D0, rho D')
 *
 * "Model only what a scene requires": a material fixes (s, r, g, rho), so every D term above is a
 * function of mu alone. The builder bakes, per material, these 9 mu slices (3 lobes x RGB) straight
 * from shading/model.h in double, then quantizes them to the path's format (f32, f16, u16, u8;
 * unorm codes spend their range on each slice's own [min, max]). A lobe no material needs has no
 * slice (rho = 0 everywhere: no diffuse; s = 0 everywhere: no multiple scattering). The lerp
 * endpoints of a mu interval share one 32-bit word (16-bit formats) so a lookup is one gather.
 *
 * L_ms and L_d (render/si_diffuse.c, docs/accuracy.md) are, by default, small octahedral maps
 * (LT_SI_DIFFUSE_SIZE^2, padded as tables/lmap.h) convolved by brute force with each material's
 * own kernels (K_ms = (1 - E(mu, s)) mu, one kernel for RGB; K_d = (1 - E_spec0(mu, s, r_c)) mu,
 * one per channel), one map per distinct kernel set in the scene: materials sharing s share their
 * L_ms map, sharing (s, r_RGB) their L_d map. Both are read at n by one bilinear lookup each,
 * in L_spec's format. --env-diffuse sh9 keeps the former scheme: SH9 with zonal coefficients of
 * the same kernels (by 32-point Gauss-Legendre), folded into the environment's SH9 once per
 * scene, 2 x 3 x 9 floats per material. L_spec is an octahedral
 * GGX-prefiltered map (tables/lmap_spec.h) whose roughness levels are chosen to hit the scene's
 * roughness values where possible (chart: s = k/6, 7 levels), so most materials read one level.
 * L formats: si-f32 -> f32 RGB, si-f16 and si-u16 -> f16 RGB padded to 8 bytes, si-u8 -> RGB9E5.
 * docs/render.md has the bytes per scene and the measured errors. */
#ifndef LT_RENDER_SI_H
#define LT_RENDER_SI_H

#include <stddef.h>
#include <stdint.h>

#include "platform/threads.h"
#include "render/material.h"
#include "tables/env_image.h"
#include "tables/lmap.h"
#include "tables/lut.h"
#include "render/tile.h"

#define LT_SI_MU_RES 32 /* mu nodes per slice (DESIGN.md: 32) */
#define LT_SI_Q 9       /* quantities per material: [lobe * 3 + channel], lobes ss, ms, d */

enum { LT_SI_LOBE_SS = 1, LT_SI_LOBE_MS = 2, LT_SI_LOBE_D = 4 };

#define LT_SI_CEN_N 32 /* mu nodes of a material's centroid weights (--reflect centroid) */

/* Per-material constants, computed once per scene (never per pixel). */
typedef struct lt_si_mat {
    float sh[2][3][9];            /* [ms|d][channel][basis]: A_l(band of basis) * the env SH9 */
    float doff[LT_SI_Q], dscale[LT_SI_Q]; /* decode of each slice: off + scale * d(code) */
    int32_t dbase;                /* first element (f32) or word (others) of this material's slices */
    int32_t lvl_off[2], lvl_n[2]; /* the two L_spec levels read: first padded texel, interior size */
    float lvl_t;                  /* weight of the second level (0: one level only) */
    int lobes;                    /* LT_SI_LOBE_* present */
    float dom;                    /* L_spec is read along mix(R, n, dom): s^2 (dominant), or 0 (mirror; and centroid) */
    int32_t dmap_off[2];          /* LT_SI_DIFFUSE_MAP: first padded texel of the [ms|d] map in ldiff */
    int equi;                     /* level 0 is read from lspec's equirect source (lvl_off[0] is level 0) */
    int cen;                      /* --reflect centroid, width, taps: read along mix(R, n, cenw(mu)), not dom */
    float cenw[LT_SI_CEN_N];
    int lw;                       /* LT_SI_LW_WIDTH | LT_SI_LW_TAPS (si_lobe_width.c): L_spec's level from lw_s(mu)
                                     per pixel instead of lvl_*, and with TAPS two lookups at +-lw_d(mu) */
    float lw_s[LT_SI_CEN_N];      /* the roughness L_spec is read at, per mu node */
    float lw_d[LT_SI_CEN_N];      /* the taps' offset along the n-v plane's axis (unit-vector units) */
    int grey;                     /* its SS and MS slices are the same in R, G and B (lt_si_classify sets
                                     it from the slices; never stored, and 0 is always safe) */
} lt_si_mat;

/* An L map in the kernels' layout: texel t of f32 is floats [3t, 3t+3); of f16 the words
 * [2t] = R | G << 16 and [2t + 1] = B; of RGB9E5 the word [t]. */
typedef struct lt_si_lmap {
    lt_lfmt fmt;
    int levels;
    int32_t off[LT_LMAP_MAX_LEVELS], n[LT_LMAP_MAX_LEVELS];
    float s[LT_LMAP_MAX_LEVELS];
    void *data; /* lt_malloc_aligned */
    size_t bytes;
    /* The mirror level at the source's own resolution (docs/accuracy.md part 2): when equi_w > 0,
     * the background and every level-0 read of an s = 0 material take the equirect source itself
     * (u = atan2(x, -z) / 2pi + 1/2, v = acos(y) / pi: tables/env_image.h), bilinear, wrapping in
     * u and clamped in v exactly as lt_env_bilinear, instead of level 0's octahedral grid. Layout:
     * equi_h rows of equi_w + 2 texels in fmt, column 0 repeating source column equi_w - 1 and
     * column equi_w + 1 source column 0, so the wrap costs no per-sample logic. */
    int equi_w, equi_h;
    void *equi;
    size_t equi_bytes;
} lt_si_lmap;

typedef struct lt_si_tables {
    lt_tab_format dfmt;
    lt_model_kind model; /* the diffuse variant the slices and kernels were baked for */
    int mu_res;
    int nmat;
    lt_si_mat *mat;   /* nmat */
    void *d;          /* the D slices, lt_malloc_aligned */
    size_t d_bytes;
    int lobes;        /* union over materials */
    lt_si_lmap lspec;
    size_t sh_bytes;  /* the per-material SH coefficients actually used (LT_SI_DIFFUSE_SH9) */
    int diffuse;      /* lt_si_diffuse */
    lt_si_lmap ldiff; /* LT_SI_DIFFUSE_MAP: the L_ms and L_d maps, in lspec's format (off/n unused) */
    int32_t ldiff_n;  /* their interior size */
    int ldiff_maps;   /* how many */
    double ldiff_ms;  /* time to build them (part of build_ms) */
    double build_ms;  /* time to build everything here */
    double lspec_ms;  /* of which the L_spec prefilter */
} lt_si_tables;

/* The direction L_spec is read along. The default is the lobe's centroid, which measured better
 * than the dominant direction on the chart under studio and venice (docs/accuracy.md). Before it,
 * the dominant direction. The split sum prefilters with n = v = R, so at grazing
 * angles on rough surfaces the lobe the tables assume points along R while the real one leans
 * toward n; reading along mix(R, n, alpha), alpha = s^2 (Filament's specular dominant direction;
 * Lagarde and de Rousiers 2014, section 4.9.3), measured on chart under venice_sunset against
 * is at 4096 spp: 23.3 -> 26.4 dB (25.2 -> 33.6 dB clamped to [0, 1]); under studio clamped
 * 21.4 -> 25.0 dB, unclamped 4.0 -> 3.3 dB (its tiny 5000 sun); docs/render.md. */
typedef enum lt_si_reflect {
    LT_SI_REFLECT_TAPS = 0,     /* the default: the centroid direction, L_spec's level matched to the lobe's
                                   width across the n-v plane, and two taps along it (si_lobe_width.c;
                                   docs/accuracy.md part 3b) */
    LT_SI_REFLECT_MIRROR = 1,   /* the plain mirror direction R, for measuring the difference */
    LT_SI_REFLECT_DOMINANT = 2, /* mix(R, n, s^2), the default before the centroid */
    LT_SI_REFLECT_CENTROID = 3, /* mix(R, n, w(mu)) along the lobe's centroid, w tabulated per material
                                   over mu (si_centroid.c; docs/accuracy.md part 3), one level per material */
    LT_SI_REFLECT_WIDTH = 4,    /* the centroid and the width-matched level, one lookup */
} lt_si_reflect;

/* w(mu_i), mu_i = i / (n - 1), for roughness s: L_spec read along mix(R, n, w) points along the
 * lobe's centroid (si_centroid.c). */
void lt_si_centroid_weights(double s, int n, float *w);

/* The lobe's width and taps (si_lobe_width.c). */
enum { LT_SI_LW_WIDTH = 1, LT_SI_LW_TAPS = 2 }; /* lt_si_mat.lw */
#define LT_SI_LW_KS 65    /* roughness nodes of the prefilter kernel's moment */
#define LT_SI_LW_K 0.5    /* the taps' offset in units of the missing in-plane deviation */
#define LT_SI_LW_S0 0.6   /* s' and d blend back to s and 0 from here ... */
#define LT_SI_LW_S1 0.8   /* ... to here */
/* The prefilter kernel's second moment per axis at s_i = i / (KS - 1). */
void lt_si_lw_kernel_moments(double km[LT_SI_LW_KS]);
/* The s whose kernel has moment m (0 below km[0], 1 above km[KS - 1]). */
double lt_si_lw_s_of_moment(const double km[LT_SI_LW_KS], double m);
/* ls[i], ld[i] at mu_i = i / (n - 1): the roughness to read L_spec at and the taps' offset. */
void lt_si_lw_tables(const double km[LT_SI_LW_KS], double s, int n, float *ls, float *ld);

/* How L_ms and L_d are read (the header's comment; docs/accuracy.md has bytes and errors). */
typedef enum lt_si_diffuse {
    LT_SI_DIFFUSE_MAP = 0, /* the default: small prefiltered maps per kernel */
    LT_SI_DIFFUSE_SH9 = 1, /* SH9, 27 floats per lobe and material */
} lt_si_diffuse;
#define LT_SI_DIFFUSE_SIZE 32 /* interior size of the L_ms / L_d maps (docs/accuracy.md) */

typedef struct lt_si_opts {
    lt_tab_format dfmt;
    lt_lfmt lfmt;      /* <0: the path's default (lt_si_default_lfmt) */
    int lspec_size;    /* level-0 size (0: LT_LSPEC_DEFAULT_SIZE) */
    int lspec_samples; /* per texel (0: 128) */
    int lspec_levels;  /* 0: chosen from the materials' roughness */
    lt_pool *pool;
    lt_si_reflect reflect; /* 0: the centroid direction with the lobe's width and taps */
    lt_si_diffuse diffuse; /* 0: maps */
    int diffuse_size;      /* L_ms / L_d map size (0: LT_SI_DIFFUSE_SIZE) */
    lt_model_kind model;   /* the diffuse variant (0: the original Imageworks diffuse) */
} lt_si_opts;

lt_lfmt lt_si_default_lfmt(lt_tab_format dfmt);
/* The number of L_spec levels M (2..16) for which every material's s lies on a level
 * (|s (M-1) - k| < 1e-4), smallest first; 8 when none does. */
int lt_si_choose_levels(const lt_material *mats, int n);

/* Builds everything for these materials under env. Returns 0, or -1 with why in err. */
int lt_si_build(lt_si_tables *t, const lt_image *env, const lt_material *mats, int nmat, const lt_si_opts *o,
                char *err, size_t errn);
void lt_si_free(lt_si_tables *t);
/* The D slices of base again at mu_res nodes (the same bake and layout as lt_si_build), for
 * resolution sweeps: out shares base's L_spec and SH (the lobes stay base's), owns only its
 * slices, and is freed with lt_si_free_d while base lives. Returns 0 or -1 with why. */
int lt_si_rebuild_d(lt_si_tables *out, const lt_si_tables *base, const lt_material *mats, int mu_res, lt_pool *pool,
                    char *err, size_t errn);
void lt_si_free_d(lt_si_tables *t);
size_t lt_si_bytes(const lt_si_tables *t); /* D slices + L_spec + SH coefficients or L_ms / L_d maps */

/* si_diffuse.c: the L_ms / L_d maps of t's materials (t->mat[].lobes set) from env's pyramid
 * level at most 4 size wide, in format fmt; fills t->ldiff*, t->mat[].dmap_off. 0 or -1. */
struct lt_env_pyramid;
int lt_si_diffuse_build(lt_si_tables *t, const struct lt_env_pyramid *pyr, const lt_material *mats, int size,
                        lt_lfmt fmt, lt_pool *pool);
/* Stores texel t of a kernel-layout map (the layouts of lt_si_lmap) from rgb (>= 0, finite). */
void lt_si_lmap_put(void *data, lt_lfmt fmt, size_t t, const float rgb[3]);

/* Adds env (equirect) to m as its level-0 source (the layout above), in m's format. 0 or -1. */
int lt_si_lmap_add_equi(lt_si_lmap *m, const lt_image *env);

/* Converts an f32 lt_lmap into the kernel layout in fmt. */
int lt_si_lmap_from(lt_si_lmap *out, const lt_lmap *src, lt_lfmt fmt);
void lt_si_lmap_free(lt_si_lmap *m);

/* ---- material classes (si_class.c, docs/render.md "Specialised kernels") ----
 * A class is what the kernel must run for a material; each has its own instantiation of the
 * kernel template (si_shade_tmp.h), with no branch on material properties in its loop. Features: */
enum {
    LT_SIK_MIRROR = 1, /* s = 0: SS (and D) only, one L_spec level, read along R from the equirect source */
    LT_SIK_D = 2,      /* the diffuse lobe is present */
    LT_SIK_GREY = 4    /* the SS and MS slices are equal in R, G and B: one fetch each, not three */
};                     /* (without MIRROR: L_spec read the default way, --reflect taps) */
#define LT_SI_KERNELS 9 /* kernel indices 0 (general) .. 8 (1 + every combination of the bits) */
typedef enum lt_si_class {
    LT_SI_CLASS_GENERAL = 0,   /* anything else: the general kernel (a non-default --reflect or
                                  --env-diffuse, no SS lobe, a single L_spec level) */
    LT_SI_CLASS_DIELECTRIC,    /* s > 0, diffuse, grey Fresnel (g = 0 and one r, e.g. plastic) */
    LT_SI_CLASS_SEMICONDUCTOR, /* s > 0, diffuse, chromatic Fresnel (0 < g < 1, or r differs per channel) */
    LT_SI_CLASS_CONDUCTOR,     /* s > 0, no diffuse (rho = 0 or g = 1), chromatic Fresnel (metals) */
    LT_SI_CLASS_DIFFUSE_FREE,  /* s > 0, no diffuse, grey Fresnel (a clear coat: rho = 0, g = 0) */
    LT_SI_CLASS_MIRROR,        /* s = 0: no MS lobe, one level */
    LT_SI_CLASSES
} lt_si_class;
/* The kernel index of material m of t: 0 general, else 1 + its LT_SIK_* bits. Cheap (a few field
 * tests), so the kernel entry asks it once per run and a class always matches the fields as they
 * are; only grey is cached, by lt_si_classify. */
int lt_si_kernel_of(const lt_si_tables *t, int m);
/* Sets every material's grey from its slices; lt_si_build, lt_si_rebuild_d and the .ltset reader
 * call it. */
void lt_si_classify(lt_si_tables *t);
lt_si_class lt_si_kernel_class(int kern);
const char *lt_si_class_name(lt_si_class c); /* "general", "dielectric", ... */

/* ---- kernels (si_shade.simd.c), dispatched on lt_simd_active() ----
 * Shades n pixels of material m: positions p (world) and unnormalised normals nrm (world) in SoA
 * (p[0][i], p[1][i], p[2][i]); eye the camera position; out[c][i] linear radiance, finite and >= 0.
 * The arrays hold at least n rounded up to 16 entries (the tail lanes are computed and ignored). */
void lt_si_shade(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                 const float eye[3], float *const out[3]);
/* The same, writing (r, g, b, 1) of slot i straight to rgba + 4 pix[i] for i < n (nothing else),
 * by the kernel of the material's class (lt_si_kernel_of; lt_si_shade is the general kernel). */
void lt_si_shade_rgba(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                      const float eye[3], const int32_t *pix, float *rgba);
/* The background lookup: level 0 of map (the mirror level, bilinear; its equirect source when it
 * has one) into every background pixel of the rectangle, along its primary rays; returns how many. */
int lt_tile_background(const lt_si_lmap *map, const lt_tile_bg *r);
/* Background: n directions d (SoA, need not be unit) -> level 0 of map (the mirror level, or its
 * equirect source). */
void lt_si_background(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3]);

#endif
