/* tables/env_studio.h: the built-in procedural HDR "studio" environment, the default of every
 * verb, so nothing needs a file.
 *
 * Analytic: a sky gradient over a darker ground, four rectangular softboxes (radiance 10..40) and
 * a small sun (radius 0.75 deg, radiance 5000). Rasterized to an equirect of any size with 4x4
 * supersampling per texel for the smooth parts; the sun is splatted as many equal-energy points
 * over its disc, each divided by its texel's exact solid angle, so the sun's energy
 * (L * solid angle) is the same at every resolution and prefilters do not depend on it. */
#ifndef LT_TABLES_ENV_STUDIO_H
#define LT_TABLES_ENV_STUDIO_H

#include "tables/env_image.h"

#define LT_STUDIO_DEFAULT_W 1024
#define LT_STUDIO_DEFAULT_H 512

/* The sun: unit direction, angular radius (radians), radiance (RGB). */
void lt_env_studio_sun(double dir[3], double *radius, double rgb[3]);
/* Radiance along a unit direction, without the sun (include_sun = 0) or with it (1). */
void lt_env_studio_radiance(const double d[3], int include_sun, double rgb[3]);
/* Fills an equirect of w x h (w, h >= 1). Returns 0 or -1 (bad size / memory). */
int lt_env_studio_make(lt_image *img, int w, int h);

#endif
