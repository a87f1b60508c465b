/* render/material.h: a material as the shading paths see it (DESIGN.md section 1), per channel.
 * Plain data: per-pixel kernels read arrays of these. */
#ifndef LT_RENDER_MATERIAL_H
#define LT_RENDER_MATERIAL_H

typedef struct lt_material {
    float rho[3]; /* base colour, diffuse albedo, [0,1] */
    float s;      /* roughness [0,1]; alpha = s^2; 0 is an exact mirror */
    float r[3];   /* reflectivity at normal incidence, [0,1) (clamped to LT_R_MAX by the model) */
    float g[3];   /* edgetint [0,1]; 0 = dielectric */
} lt_material;

/* Which diffuse lobe (docs/model.md section 6 measures them; the original is the default: exact in
 * energy, reciprocal, and on the si paths no dearer than the paper's reduction, since they bake per
 * material anyway). With E_spec0 = E_spec at g = 0,
 * D0 = 1 - E_spec0 and D' = 1 - E_spec at the material's g:
 *   reduced:  rho (1 - g) D0(mu_o) (1 - E_spec0,i) / ...   the paper's reduction
 *   bound:    rho f(r, g) D0, f = min over (mu, s) of D'/D0 (tables/fbound.h), still conserving
 *   albedo:   rho D'(mu_o) (1 - E_spec0,i) / (pi (1 - E_spec0,avg)): the exact albedo, with the
 *             paper's g = 0 shape on the incoming side (not reciprocal)
 *   original: the Imageworks f_d = rho (1 - E_spec,o)(1 - E_spec,i) / (pi (1 - E_spec,avg))
 * Zero is the default. */
typedef enum lt_model_kind {
    LT_MODEL_ORIGINAL = 0,
    LT_MODEL_REDUCED = 1,
    LT_MODEL_BOUND = 2,
    LT_MODEL_ALBEDO = 3,
    LT_MODEL_COUNT = 4
} lt_model_kind;

#define LT_MODEL_DEFAULT LT_MODEL_ORIGINAL
#define LT_MODEL_CHOICES "original|reduced|bound|albedo"

/* "reduced", "bound", "albedo", "original" (NULL out of range) and back (-1 unknown). */
const char *lt_model_kind_name(lt_model_kind k);
int lt_model_kind_parse(const char *name);
/* Whether the outgoing side (the diffuse albedo) uses E_spec at the material's g, else at g = 0. */
int lt_model_kind_out_g(lt_model_kind k);
/* Whether the incoming side (and so the L_d kernel) uses E_spec at the material's g. */
int lt_model_kind_in_g(lt_model_kind k);
/* The scalar weight on the diffuse albedo: 1 - g (reduced), f(r, g) (bound), 1 otherwise. */
double lt_model_kind_weight(lt_model_kind k, double r, double g);

#endif
