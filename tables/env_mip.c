/* tables/env_mip.c: equirect pyramid, solid-angle-weighted box reduction, trilinear sampling. */
#include "tables/env_mip.h"

#include <math.h>
#include <string.h>

#include "platform/dmath.h"

#define PI 3.14159265358979323846

void lt_env_pyramid_free(lt_env_pyramid *p)
{
    for (int i = 0; i < p->levels; i++) lt_image_free(&p->lv[i]);
    memset(p, 0, sizeof *p);
}

static void reduce(const lt_image *a, lt_image *b)
{
    for (int y = 0; y < b->h; y++) {
        int y0 = (int)((long)y * a->h / b->h), y1 = (int)((long)(y + 1) * a->h / b->h);
        for (int x = 0; x < b->w; x++) {
            int x0 = (int)((long)x * a->w / b->w), x1 = (int)((long)(x + 1) * a->w / b->w);
            double acc[3] = {0, 0, 0}, wsum = 0;
            for (int yy = y0; yy < y1; yy++) {
                double wr = lt_dm_cos(PI * yy / a->h) - lt_dm_cos(PI * (yy + 1) / a->h);
                for (int xx = x0; xx < x1; xx++) {
                    const float *s = a->rgb + ((size_t)yy * a->w + xx) * 3;
                    for (int c = 0; c < 3; c++) acc[c] += wr * s[c];
                    wsum += wr;
                }
            }
            float *o = b->rgb + ((size_t)y * b->w + x) * 3;
            for (int c = 0; c < 3; c++) {
                double v = acc[c] / wsum;
                o[c] = (float)(v < 3.4e38 ? v : 3.4e38);
            }
        }
    }
}

int lt_env_pyramid_build(lt_env_pyramid *p, const lt_image *src)
{
    memset(p, 0, sizeof *p);
    if (lt_image_alloc(&p->lv[0], src->w, src->h) != 0) return -1;
    memcpy(p->lv[0].rgb, src->rgb, (size_t)src->w * src->h * 3 * sizeof(float));
    p->levels = 1;
    while (p->levels < LT_ENV_MIP_MAX) {
        const lt_image *a = &p->lv[p->levels - 1];
        if (a->w == 1 && a->h == 1) break;
        int w = a->w > 1 ? a->w / 2 : 1, h = a->h > 1 ? a->h / 2 : 1;
        if (lt_image_alloc(&p->lv[p->levels], w, h) != 0) {
            lt_env_pyramid_free(p);
            return -1;
        }
        reduce(a, &p->lv[p->levels]);
        p->levels++;
    }
    return 0;
}

/* v of a direction: its polar angle / pi. The prefilter needs only this for the texel solid
 * angle, once per sample, so it does not pay for u's atan2 there. */
static float v_from_dirf(const float d[3])
{
    float r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    float y = r2 > 0 ? d[1] / sqrtf(r2) : 0.0f;
    y = y > 1 ? 1 : y < -1 ? -1 : y;
    return lt_dm_acosf(y) * (float)(1.0 / PI);
}

void lt_env_uv_from_dirf(const float d[3], float *u, float *v)
{
    float uu = lt_dm_atan2f(d[0], -d[2]) * (float)(0.5 / PI) + 0.5f;
    if (uu >= 1.0f) uu -= 1.0f;
    if (uu < 0.0f) uu = 0.0f;
    *u = uu;
    *v = v_from_dirf(d);
}

void lt_env_bilinear(const lt_image *im, float u, float v, float rgb[3])
{
    float fx = u * (float)im->w - 0.5f, fy = v * (float)im->h - 0.5f;
    float flx = floorf(fx), fly = floorf(fy);
    float tx = fx - flx, ty = fy - fly;
    int x0 = (int)flx, y0 = (int)fly;
    int x1 = x0 + 1, y1 = y0 + 1;
    x0 %= im->w;
    if (x0 < 0) x0 += im->w;
    x1 %= im->w;
    if (x1 < 0) x1 += im->w;
    if (y0 < 0) y0 = 0;
    if (y0 > im->h - 1) y0 = im->h - 1;
    if (y1 < 0) y1 = 0;
    if (y1 > im->h - 1) y1 = im->h - 1;
    const float *a = im->rgb + ((size_t)y0 * im->w + x0) * 3, *b = im->rgb + ((size_t)y0 * im->w + x1) * 3;
    const float *c = im->rgb + ((size_t)y1 * im->w + x0) * 3, *d = im->rgb + ((size_t)y1 * im->w + x1) * 3;
    for (int k = 0; k < 3; k++) {
        float top = a[k] + (b[k] - a[k]) * tx, bot = c[k] + (d[k] - c[k]) * tx;
        rgb[k] = top + (bot - top) * ty;
    }
}

void lt_env_pyramid_sample(const lt_env_pyramid *p, const float dir[3], float lod, float rgb[3])
{
    float u, v;
    lt_env_uv_from_dirf(dir, &u, &v);
    if (!(lod > 0)) lod = 0;
    float maxl = (float)(p->levels - 1);
    if (lod > maxl) lod = maxl;
    int l0 = (int)lod;
    float t = lod - (float)l0;
    lt_env_bilinear(&p->lv[l0], u, v, rgb);
    if (t > 0 && l0 + 1 < p->levels) {
        float b[3];
        lt_env_bilinear(&p->lv[l0 + 1], u, v, b);
        for (int k = 0; k < 3; k++) rgb[k] = rgb[k] + (b[k] - rgb[k]) * t;
    }
}

int lt_env_pyramid_row(const lt_env_pyramid *p, const float dir[3])
{
    int y = (int)(v_from_dirf(dir) * (float)p->lv[0].h);
    return y < p->lv[0].h ? y : p->lv[0].h - 1;
}

float lt_env_pyramid_texel_sr(const lt_env_pyramid *p, const float dir[3])
{
    return (float)lt_env_texel_solid_angle(p->lv[0].w, p->lv[0].h, lt_env_pyramid_row(p, dir));
}
