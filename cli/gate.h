/* cli/gate.h: CI gating for the verbs that measure image error (error, budget): `--fail-below DB`
 * and, as idiff prints it, where the worst pixel is and what both images hold there. */
#ifndef LT_CLI_GATE_H
#define LT_CLI_GATE_H

#include <stdint.h>
#include <stdio.h>

/* The exit code of a run that measured everything and found a figure below --fail-below: apart
 * from 1 (could not run) and 2 (usage), so CI can tell a regression from a broken job. */
#define LT_CLI_EXIT_BELOW 3

typedef struct lt_cli_worst {
    int found;          /* 0: no pixel compared */
    int x, y, channel;  /* channel 0..2 = R, G, B */
    double err;         /* |a - b| there, after the clamp */
    float a[3], b[3];   /* both images' RGB at (x, y), as stored (not clamped) */
} lt_cli_worst;

/* The largest absolute channel error between a and b (channels floats per pixel, the first three
 * compared, as render/metrics.h does) over the pixels whose mask is set (NULL: all), with both
 * clamped to [0, clamp] first (INFINITY: no clamp). Ties go to the first pixel in row order. */
lt_cli_worst lt_cli_worst_pixel(const float *a, const float *b, int w, int h, int channels, const uint8_t *mask,
                                double clamp);

/* "max error E @ (x, y, C): values are a0, a1, a2 vs b0, b1, b2" (idiff's wording). */
void lt_cli_worst_print(FILE *f, const lt_cli_worst *wp);

#endif
