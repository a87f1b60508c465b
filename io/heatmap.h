/* io/heatmap.h: error heat maps for people: a false-colour PNG (the "inferno"-like ramp of
 * io/heatmap.c) with a scale bar underneath, labelled with the values at its ends and middle in
 * a built-in 3x5 pixel font (so no font library is needed), drawn 3x (9x15 pixels) on maps 300 pixels
 * wide or more, 2x from 160, so they read at 100 % zoom. */
#ifndef LT_IO_HEATMAP_H
#define LT_IO_HEATMAP_H

#include <stddef.h>

/* heat: w*h values >= 0 (row 0 at the top). The ramp spans [0, vmax] (vmax <= 0: the maximum of
 * heat), linear, or log10 over [vmax/1e4, vmax] when log_scale. Returns 0 or -1 with why in err. */
int lt_io_write_heatmap_png(const char *path, const float *heat, int w, int h, float vmax, int log_scale,
                            char *err, size_t errn);
/* The colour of t in [0,1] on the ramp (for tests and the HTML legend). */
void lt_io_heat_colour(float t, unsigned char rgb[3]);

#endif
