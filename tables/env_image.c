/* tables/env_image.c: lt_image storage, sanitizing and the equirect convention. */
#include "tables/env_image.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "platform/dmath.h"
#include "platform/mem.h"

int lt_image_alloc(lt_image *im, int w, int h)
{
    memset(im, 0, sizeof *im);
    if (w <= 0 || h <= 0 || w > LT_IMAGE_MAX_DIM || h > LT_IMAGE_MAX_DIM) return -1;
    if ((uint64_t)w * (uint64_t)h > LT_IMAGE_MAX_PIXELS) return -1;
    im->rgb = lt_calloc((size_t)w * (size_t)h * 3, sizeof(float));
    if (!im->rgb) return -1;
    im->w = w;
    im->h = h;
    return 0;
}

void lt_image_free(lt_image *im)
{
    if (!im) return;
    lt_free(im->rgb);
    memset(im, 0, sizeof *im);
}

void lt_image_sanitize(lt_image *im, lt_sanitize_counts *c)
{
    lt_sanitize_counts k = {0};
    size_t n = (size_t)im->w * (size_t)im->h * 3;
    for (size_t i = 0; i < n; i++) {
        float x = im->rgb[i];
        if (x >= 0.0f && x <= FLT_MAX) continue; /* the common case: finite, non-negative */
        if (isnan(x)) { k.nan++; x = 0.0f; }
        else if (isinf(x)) { if (x > 0) { k.pos_inf++; x = FLT_MAX; } else { k.neg_inf++; x = 0.0f; } }
        else if (x < 0.0f) { k.neg++; x = 0.0f; }
        im->rgb[i] = x;
    }
    if (c) { c->nan += k.nan; c->pos_inf += k.pos_inf; c->neg_inf += k.neg_inf; c->neg += k.neg; }
}

uint64_t lt_sanitize_total(const lt_sanitize_counts *c) { return c->nan + c->pos_inf + c->neg_inf + c->neg; }

void lt_env_dir_from_uv(double u, double v, double d[3])
{
    const double pi = 3.14159265358979323846;
    double phi = 2.0 * pi * (u - 0.5), theta = pi * v;
    double st = lt_dm_sin(theta);
    d[0] = st * lt_dm_sin(phi);
    d[1] = lt_dm_cos(theta);
    d[2] = -st * lt_dm_cos(phi);
}

void lt_env_uv_from_dir(const double d[3], double *u, double *v)
{
    const double pi = 3.14159265358979323846;
    double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(r > 0.0)) { *u = 0.5; *v = 0.5; return; }
    double y = d[1] / r;
    if (y > 1.0) y = 1.0;
    if (y < -1.0) y = -1.0;
    double phi = lt_dm_atan2(d[0], -d[2]); /* (-pi, pi]; 0 along -z */
    double uu = phi / (2.0 * pi) + 0.5;
    if (uu >= 1.0) uu -= 1.0;
    if (uu < 0.0) uu = 0.0;
    *u = uu;
    *v = lt_dm_acos(y) / pi;
}

double lt_env_texel_solid_angle(int w, int h, int y)
{
    const double pi = 3.14159265358979323846;
    double t0 = pi * y / h, t1 = pi * (y + 1) / h;
    return 2.0 * pi / w * (lt_dm_cos(t0) - lt_dm_cos(t1));
}
