/* shading/quad.c: Gauss-Legendre nodes by Newton iteration on the Legendre recurrence. */
#include "shading/quad.h"

#include <math.h>

#include "platform/dmath.h"

void lt_gl_init(lt_gl *gl, int n)
{
    if (n < 1) n = 1;
    if (n > LT_GL_MAX) n = LT_GL_MAX;
    gl->n = n;
    for (int i = 0; i < (n + 1) / 2; i++) {
        double z = lt_dm_cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            if (n == 1) p0 = 1.0, p1 = z;
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16) break;
        }
        {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; k++) {
                double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
        }
        double w = 2.0 / ((1.0 - z * z) * dp * dp);
        gl->x[i] = 0.5 * (1.0 - z);
        gl->x[n - 1 - i] = 0.5 * (1.0 + z);
        gl->w[i] = gl->w[n - 1 - i] = 0.5 * w;
    }
}
