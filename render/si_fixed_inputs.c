/* render/si_fixed_inputs.c: render/si_fixed_inputs.h (moved out of path_si_fixed.c's begin_frame,
 * same operations, so the path's output is unchanged). */
#include "render/si_fixed_inputs.h"

#include <math.h>

#include "platform/dmath.h"

/* the power of two that brings max |x| below 2^29 */
static double scale_for(double mx)
{
    if (!(mx > 0) || !isfinite(mx)) return 1.0;
    int e;
    frexp(mx, &e); /* mx < 2^e */
    return ldexp(1.0, 29 - e);
}

static int32_t to_int(double x, double s)
{
    double v = floor(x * s + 0.5);
    if (!(v > -536870912.0)) v = v < 0 ? -536870912.0 : 0.0; /* NaN -> 0 */
    if (v > 536870912.0) v = 536870912.0;
    return (int32_t)v;
}

void lt_sifx_frame_verts(const float *wv, size_t nv, const float eye[3], int32_t *vert)
{
    double pm = 0, nmx = 0;
    for (size_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            double p = fabs((double)wv[6 * i + k] - eye[k]), q = fabs((double)wv[6 * i + 3 + k]);
            if (p > pm && isfinite(p)) pm = p;
            if (q > nmx && isfinite(q)) nmx = q;
        }
    double ps = scale_for(pm), ns = scale_for(nmx);
    for (size_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            vert[6 * i + k] = to_int((double)wv[6 * i + k] - eye[k], ps);
            vert[6 * i + 3 + k] = to_int((double)wv[6 * i + 3 + k], ns);
        }
}

void lt_sifx_frame_camera(const lt_render_camera *cam, int width, int height, lt_sifx_camera *out)
{
    /* the primary ray of pixel (x, y) (the frame's background rays) = A + x Bx + y By */
    const float *v = cam->raster.view;
    double R[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i * 3 + j] = v[i * 4 + j];
    double th = lt_dm_tan(cam->fov_deg * 3.14159265358979323846 / 360.0), asp = (double)width / (double)height;
    double sx = 2.0 * th * asp / width, sy = 2.0 * th / height, ox = th * asp;
    const double S = 1099511627776.0; /* 2^40 */
    for (int k = 0; k < 3; k++) {
        double a = R[3 * k] * (0.5 * sx - ox) + R[3 * k + 1] * (th - 0.5 * sy) - R[3 * k + 2];
        out->A[k] = (int64_t)floor(a * S + 0.5);
        out->Bx[k] = (int64_t)floor(R[3 * k] * sx * S + 0.5);
        out->By[k] = (int64_t)floor(-R[3 * k + 1] * sy * S + 0.5);
    }
}
