/* cli/gate.c: the worst pixel of a comparison (cli/gate.h). */
#include "cli/gate.h"

#include <math.h>
#include <stddef.h>

static double clampv(double v, double c) { return v < 0 ? 0 : v > c ? c : v; }

lt_cli_worst lt_cli_worst_pixel(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                                double clamp)
{
    lt_cli_worst r = {0};
    r.err = -1;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            size_t i = (size_t)y * (size_t)w + (size_t)x;
            if (mask && !mask[i]) continue;
            const float *pa = a + i * (size_t)channels, *pb = b + i * (size_t)channels;
            for (int c = 0; c < 3; c++) {
                double e = isinf(clamp) ? fabs((double)pa[c] - pb[c]) : fabs(clampv(pa[c], clamp) - clampv(pb[c], clamp));
                if (e > r.err) {
                    r.found = 1, r.x = x, r.y = y, r.channel = c, r.err = e;
                    for (int k = 0; k < 3; k++) r.a[k] = pa[k], r.b[k] = pb[k];
                }
            }
        }
    if (!r.found) r.err = 0;
    return r;
}

void lt_cli_worst_print(FILE *f, const lt_cli_worst *wp)
{
    if (!wp->found) {
        fprintf(f, "no pixel compared");
        return;
    }
    fprintf(f, "max error %.6g @ (%d, %d, %c): values are %.6g, %.6g, %.6g vs %.6g, %.6g, %.6g", wp->err, wp->x, wp->y,
            "RGB"[wp->channel], wp->a[0], wp->a[1], wp->a[2], wp->b[0], wp->b[1], wp->b[2]);
}
