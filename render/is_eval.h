/* render/is_eval.h: internals shared by the is and fis paths (not for callers): the shading
 * frame, the prepared curves at mu, the smooth lobes and their sampling densities, the mirror. */
#ifndef LT_RENDER_IS_EVAL_H
#define LT_RENDER_IS_EVAL_H

#include "render/is.h"

typedef struct lt_isx_px {
    const lt_is_mat *m;
    int model;               /* lt_model_kind: which diffuse */
    double t[3], b[3], n[3]; /* world frame; the local x axis is the azimuth of v */
    double wo[3];            /* v in the local frame: (sqrt(1 - mu_o^2), 0, mu_o) */
    double mu_o, a_o;        /* a_o = sqrt(mu_o^2 + alpha^2 (1 - mu_o^2)), alpha clamped */
    float E_o, Esd_o[3];
    int lobes;               /* effective LT_IS_LOBE_* mask */
    int ss_smooth;           /* the GGX lobe is a function (s > 0) and enabled */
    int delta;               /* the s = 0 mirror, enabled */
    double alb_ss[3], alb_cos[3]; /* lobe albedos at mu_o (cos: ms + diffuse) */
    double q_ss, q_cos;      /* BSDF lobe selection probabilities (sum 1, or both 0: no smooth lobe) */
} lt_isx_px;

/* Returns 0, or -1 when n or v is not usable (then nothing is shaded). */
int lt_isx_setup(lt_isx_px *p, const lt_is_mat *m, const float n[3], const float v[3], int lobes);
void lt_isx_to_world(const lt_isx_px *p, const double l[3], double w[3]);
void lt_isx_to_local(const lt_isx_px *p, const double w[3], double l[3]);
/* The smooth lobes at local wi (wi[2] = mu_i): fss = f_ss, fcos = f_ms + f_d (per channel,
 * 0 for disabled lobes and mu_i <= 0), and the VNDF sampling density of wi (0 when the GGX lobe is
 * off). g21 (may be NULL) gets G2/G1(mu_o) = f_ss mu_i / (F p_vndf), the VNDF sample weight
 * without Fresnel; fr (may be NULL) the Fresnel F(wo.h). */
void lt_isx_eval(const lt_isx_px *p, const double wi[3], double fss[3], double fcos[3], double *p_vndf,
                 double *g21, double fr[3]);
/* The s = 0 mirror: the reflected direction (world) and its weight F(mu_o) per channel. */
void lt_isx_mirror(const lt_isx_px *p, double dir[3], double F[3]);
/* The segment of the prepared mu curves holding mu, and the fraction within it. */
void lt_isx_seg(const lt_is_mat *m, double mu, int *i, float *t);
/* Final guard of a radiance sum: NaN -> 0, above FLT_MAX -> FLT_MAX; returns LT_IS_* bits. */
int lt_isx_finish(const double acc[3], float out[3]);

#endif
