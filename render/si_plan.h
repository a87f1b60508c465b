/* render/si_plan.h: what a scene's materials require of the Split Integral tables (issue 15's
 * "plan from the scene"), worked out from the materials and the lobes the si build found, against
 * the full set. Pure arithmetic, no IO: `lutra tables plan` (cli/cmd_tables_plan.c) prints it.
 *
 * Three shapes of the D terms are costed (docs/render.md, "The table plan"):
 *   - full:    the general tables of tables/lut.h at their default resolutions (E_ss^F 4D over
 *              (mu, s, r, g), ...), what a renderer needs when materials vary per pixel; "scene"
 *              drops each table a lobe no material has needs, and each axis whose parameter
 *              takes one value in every material (g = 0 everywhere: E_ss^F is (mu, s, r));
 *   - 2D:      (mu, s) per material, lobe and channel, where (r, g) is fixed per material;
 *   - 1D:      mu slices per material, lobe and channel, where s is fixed too. lutra's materials
 *              are per draw, so this is what the si paths already bake (render/si.h); the plan
 *              reports it, it does not change the bake.
 * Environment: L_spec levels (the mirror level 0 always: the background reads it) and the SH9
 * coefficients of the L_ms and L_d lobes that exist. */
#ifndef LT_RENDER_SI_PLAN_H
#define LT_RENDER_SI_PLAN_H

#include <stddef.h>

#include "render/material.h"
#include "render/path.h"
#include "tables/lut.h"

typedef struct lt_si_plan_tab {
    int quantity;            /* lt_tab_quantity */
    int lobe;                /* LT_SI_LOBE_* that reads it */
    int nfull, res_full[LT_TAB_MAX_DIMS], param[LT_TAB_MAX_DIMS]; /* the full table's axes */
    int nscene, res_scene[LT_TAB_MAX_DIMS], param_scene[LT_TAB_MAX_DIMS]; /* 0 axes + needed 0: dropped */
    int needed;              /* some material has the lobe */
    size_t bytes_full, bytes_scene;
} lt_si_plan_tab;

typedef struct lt_si_plan {
    lt_render_path path;
    int nmat, mu_res;
    int lobes;                     /* union of LT_SI_LOBE_* */
    int n_ss, n_ms, n_d;           /* materials with each lobe */
    int n_conductor;               /* materials with g > 0 in some channel */
    int n_mirror;                  /* materials with s = 0 */
    size_t elem;                   /* bytes of one D element in the path's format */
    lt_si_plan_tab tab[LT_TQ_COUNT];
    size_t full_d, scene_d;        /* sums over tab[] */
    int slices;                    /* present (material, lobe, channel) slices */
    size_t d2_bytes, d1_bytes;     /* 2D (mu, s) and 1D mu slices in the path's layout */
    /* environment */
    int levels;                    /* L_spec levels the si build makes */
    int size[LT_LMAP_MAX_LEVELS];  /* interior size of each */
    float s[LT_LMAP_MAX_LEVELS];
    int used[LT_LMAP_MAX_LEVELS];  /* materials reading each level (level 0 also the background) */
    size_t texel;                  /* bytes per L_spec texel in the path's format */
    size_t lspec_full, lspec_plan;
    size_t sh_full, sh_plan;       /* SH9 coefficients of both lobes for every material / present lobes */
    size_t equi;                   /* the equirect source the float paths' mirror level and background read */
    int dmaps, dmap_n;             /* L_ms / L_d maps the build makes (0: SH9), their interior size */
    size_t dmap_full, dmap_plan;   /* two maps for every material / the distinct kernels' maps */
    size_t total_full, total_si, total_plan; /* full set; what the si path bakes today; the plan */
} lt_si_plan;

/* lobes[m]: LT_SI_LOBE_* of material m as the si build found them (lt_si_tables.mat[m].lobes).
 * lspec_size 0: LT_LSPEC_DEFAULT_SIZE. Returns 0, or -1 for a path that reads no si tables. */
int lt_si_plan_make(lt_si_plan *p, lt_render_path path, const lt_material *mats, const int *lobes, int nmat, int mu_res,
                    int lspec_size);

/* With L_ms / L_d from maps (render/si_diffuse.c): maps distinct kernels of n^2, texel bytes per
 * texel (the si-fixed RGBM16 8, else the L_spec format's). Replaces the SH figures in the totals. */
void lt_si_plan_diffuse_maps(lt_si_plan *p, int maps, int n, size_t texel);
/* The float si paths read the environment itself (w x h) at the mirror level and in the
 * background, with a column of wrap either side (render/si.h): added to every total. si-fixed does not. */
void lt_si_plan_equirect(lt_si_plan *p, int w, int h);

#endif
