/* shading/brdf.c: the run-time (float) lobes of the Imageworks model. */
#include <math.h>

#include "shading/model.h"

#define PI_F 3.14159265358979f

float lt_model_fss(lt_vec3f wo, lt_vec3f wi, float s, lt_nkf nk)
{
    if (!(s > 0.0f) || !(wo.z > 0.0f) || !(wi.z > 0.0f)) return 0.0f;
    if (s > 1.0f) s = 1.0f;
    float hx = wo.x + wi.x, hy = wo.y + wi.y, hz = wo.z + wi.z;
    float l = sqrtf(hx * hx + hy * hy + hz * hz);
    if (!(l > 0.0f)) return 0.0f;
    hx /= l, hy /= l, hz /= l;
    float oh = wo.x * hx + wo.y * hy + wo.z * hz;
    float alpha = s * s;
    return lt_fresnel_conductorf(nk, oh) * lt_ggx_Df(alpha, hz) * lt_ggx_Vf(alpha, wo.z, wi.z);
}

float lt_model_fms(float Fms, float E_o, float E_i, float Eavg)
{
    float d = 1.0f - Eavg;
    if (!(d >= 1e-6f)) return 0.0f;
    float a = 1.0f - E_o, b = 1.0f - E_i;
    if (a < 0.0f) a = 0.0f;
    if (b < 0.0f) b = 0.0f;
    return Fms * (a * b) / (PI_F * d); /* a * b: symmetric in (o, i) bit for bit */
}

float lt_model_fd(float rho, float Es_o, float Es_i, float Es_avg) { return lt_model_fms(rho, Es_o, Es_i, Es_avg); }

float lt_model_fd_reduced(float rho, float g, float E0_o, float E0_i, float E0_avg)
{
    return lt_model_fms(rho * lt_model_diffuse_weight(g), E0_o, E0_i, E0_avg);
}

float lt_model_Fmsf(float Favg, float Eavg)
{
    float d = 1.0f - Favg * (1.0f - Eavg);
    return d > 0.0f ? Favg * Favg * Eavg / d : 0.0f;
}

double lt_model_diffuse_weight_d(double g)
{
    if (!(g > 0.0)) return 1.0;
    if (g >= 1.0) return 0.0;
    return 1.0 - g;
}

float lt_model_diffuse_weight(float g) { return (float)lt_model_diffuse_weight_d((double)g); }
