/* tables/env_studio.c: the procedural studio environment. */
#include "tables/env_studio.h"

#include <math.h>

#include "platform/dmath.h"
#include "platform/mem.h"

#define PI 3.14159265358979323846

typedef struct {
    double az, el;      /* centre, degrees (az 0 = -z, the map centre; el 90 = +y) */
    double ha, hb;      /* half extents, degrees, along the box's horizontal and vertical axes */
    double rgb[3];
} softbox;

static const softbox boxes[] = {
    {45, 35, 15, 22, {30.0, 29.0, 27.0}},  /* key */
    {-60, 20, 20, 12, {10.0, 10.5, 11.5}}, /* fill */
    {160, 25, 5, 25, {40.0, 40.0, 40.0}},  /* rim strip */
    {0, 65, 12, 12, {15.0, 15.0, 15.0}},   /* top */
};
#define NBOX (int)(sizeof boxes / sizeof boxes[0])

static const double sun_az = -30, sun_el = 40, sun_radius_deg = 0.75, sun_rgb[3] = {5000.0, 4600.0, 4000.0};

static void dir_of(double az_deg, double el_deg, double d[3])
{
    double az = az_deg * PI / 180, el = el_deg * PI / 180;
    d[0] = lt_dm_cos(el) * lt_dm_sin(az);
    d[1] = lt_dm_sin(el);
    d[2] = -lt_dm_cos(el) * lt_dm_cos(az);
}

/* Box frames, built per call (no shared mutable state, so any thread may call). */
typedef struct {
    double c[NBOX][3], t[NBOX][3], b[NBOX][3], ta[NBOX], tb[NBOX];
} frame_set;

static void frames(frame_set *f)
{
    for (int i = 0; i < NBOX; i++) {
        double *c = f->c[i], *t = f->t[i], *b = f->b[i];
        dir_of(boxes[i].az, boxes[i].el, c);
        /* horizontal axis: perpendicular to c and +y */
        double az = boxes[i].az * PI / 180;
        t[0] = lt_dm_cos(az);
        t[1] = 0;
        t[2] = lt_dm_sin(az);
        b[0] = c[1] * t[2] - c[2] * t[1];
        b[1] = c[2] * t[0] - c[0] * t[2];
        b[2] = c[0] * t[1] - c[1] * t[0];
        f->ta[i] = lt_dm_tan(boxes[i].ha * PI / 180);
        f->tb[i] = lt_dm_tan(boxes[i].hb * PI / 180);
    }
}

void lt_env_studio_sun(double dir[3], double *radius, double rgb[3])
{
    dir_of(sun_az, sun_el, dir);
    *radius = sun_radius_deg * PI / 180;
    for (int c = 0; c < 3; c++) rgb[c] = sun_rgb[c];
}

static void background(const frame_set *f, const double d[3], double rgb[3])
{
    double y = d[1];
    if (y >= 0) {
        static const double hor[3] = {1.0, 0.95, 0.85}, zen[3] = {0.25, 0.40, 0.85};
        double t = sqrt(y);
        for (int c = 0; c < 3; c++) rgb[c] = hor[c] + (zen[c] - hor[c]) * t;
    } else {
        static const double gnd[3] = {0.20, 0.17, 0.14};
        double k = 0.5 + 0.5 * (-y);
        for (int c = 0; c < 3; c++) rgb[c] = gnd[c] * k;
    }
    for (int i = 0; i < NBOX; i++) {
        double dc = d[0] * f->c[i][0] + d[1] * f->c[i][1] + d[2] * f->c[i][2];
        if (dc <= 0) continue;
        double x = (d[0] * f->t[i][0] + d[1] * f->t[i][1] + d[2] * f->t[i][2]) / dc;
        double z = (d[0] * f->b[i][0] + d[1] * f->b[i][1] + d[2] * f->b[i][2]) / dc;
        if (fabs(x) < f->ta[i] && fabs(z) < f->tb[i])
            for (int c = 0; c < 3; c++) rgb[c] = boxes[i].rgb[c];
    }
}

void lt_env_studio_radiance(const double d[3], int include_sun, double rgb[3])
{
    frame_set f;
    frames(&f);
    background(&f, d, rgb);
    if (include_sun) {
        double s[3];
        dir_of(sun_az, sun_el, s);
        if (d[0] * s[0] + d[1] * s[1] + d[2] * s[2] >= lt_dm_cos(sun_radius_deg * PI / 180))
            for (int c = 0; c < 3; c++) rgb[c] = sun_rgb[c];
    }
}

int lt_env_studio_make(lt_image *img, int w, int h)
{
    if (lt_image_alloc(img, w, h) != 0) return -1;
    frame_set fs;
    frames(&fs);
    enum { S = 4 };
    /* sin and cos of every sub-column's phi, once (they do not depend on the row) */
    double *sphi = lt_malloc(2 * (size_t)w * S * sizeof(double)), *cphi = sphi + (size_t)w * S;
    if (!sphi) {
        lt_image_free(img);
        return -1;
    }
    for (int x = 0; x < w; x++)
        for (int i = 0; i < S; i++) {
            double u = (x + (i + 0.5) / S) / w, phi = 2 * PI * (u - 0.5);
            sphi[x * S + i] = lt_dm_sin(phi);
            cphi[x * S + i] = lt_dm_cos(phi);
        }
    for (int y = 0; y < h; y++) {
        double c0 = lt_dm_cos(PI * y / h), c1 = lt_dm_cos(PI * (y + 1) / h);
        for (int x = 0; x < w; x++) {
            /* Supersample in solid angle: stratified in (u, cos theta) within the texel. */
            double acc[3] = {0, 0, 0};
            for (int j = 0; j < S; j++)
                for (int i = 0; i < S; i++) {
                    double ct = c0 + (c1 - c0) * (j + 0.5) / S;
                    double st = sqrt(fmax(0.0, 1 - ct * ct));
                    double d[3] = {st * sphi[x * S + i], ct, -st * cphi[x * S + i]}, rgb[3];
                    background(&fs, d, rgb);
                    for (int c = 0; c < 3; c++) acc[c] += rgb[c];
                }
            float *p = img->rgb + ((size_t)y * (size_t)w + (size_t)x) * 3;
            for (int c = 0; c < 3; c++) p[c] = (float)(acc[c] / (S * S));
        }
    }
    lt_free(sphi);
    /* The sun: the disc replaces the background under it, then its energy is splatted. First
     * remove the background's share under the disc, splatted the same way, so the total is the
     * analytic one at any resolution. */
    double sd[3], t1[3], t2[3];
    dir_of(sun_az, sun_el, sd);
    double rad = sun_radius_deg * PI / 180, cosr = lt_dm_cos(rad), omega = 2 * PI * (1 - cosr);
    /* frame around the sun */
    double up[3] = {0, 1, 0};
    t1[0] = up[1] * sd[2] - up[2] * sd[1];
    t1[1] = up[2] * sd[0] - up[0] * sd[2];
    t1[2] = up[0] * sd[1] - up[1] * sd[0];
    double n1 = sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
    for (int c = 0; c < 3; c++) t1[c] /= n1;
    t2[0] = sd[1] * t1[2] - sd[2] * t1[1];
    t2[1] = sd[2] * t1[0] - sd[0] * t1[2];
    t2[2] = sd[0] * t1[1] - sd[1] * t1[0];
    double u_s, v_s;
    lt_env_uv_from_dir(sd, &u_s, &v_s);
    int ys = (int)(v_s * h);
    if (ys >= h) ys = h - 1;
    double texel = lt_env_texel_solid_angle(w, h, ys);
    long k = (long)ceil(16.0 * omega / texel);
    if (k < 4096) k = 4096;
    if (k > 4000000) k = 4000000;
    const double golden = PI * (3.0 - sqrt(5.0));
    for (long i = 0; i < k; i++) {
        /* uniform in solid angle over the cap: cos uniform in [cosr, 1], Fibonacci azimuth */
        double ct = 1 - (1 - cosr) * (i + 0.5) / (double)k, st = sqrt(fmax(0.0, 1 - ct * ct)), a = golden * (double)i;
        double d[3];
        for (int c = 0; c < 3; c++) d[c] = sd[c] * ct + (t1[c] * lt_dm_cos(a) + t2[c] * lt_dm_sin(a)) * st;
        double u, v, bg[3];
        lt_env_uv_from_dir(d, &u, &v);
        int x = (int)(u * w), y = (int)(v * h);
        if (x >= w) x = w - 1;
        if (y >= h) y = h - 1;
        background(&fs, d, bg);
        double scale = omega / ((double)k * lt_env_texel_solid_angle(w, h, y));
        float *p = img->rgb + ((size_t)y * (size_t)w + (size_t)x) * 3;
        for (int c = 0; c < 3; c++) p[c] += (float)((sun_rgb[c] - bg[c]) * scale);
    }
    lt_image_sanitize(img, NULL); /* float rounding of the background removal could dip below 0 */
    return 0;
}
