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

/* Which diffuse lobe: the paper's reduced (1-g) D0 (default, what the si paths render) or the
 * original Imageworks f_d with E_spec at the material's own g. */
typedef enum lt_model_kind { LT_MODEL_REDUCED = 0, LT_MODEL_ORIGINAL = 1 } lt_model_kind;

#endif
