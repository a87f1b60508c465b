/* io/env_cube.h: cube-map environments (six face images, or one cross), resampled into the
 * equirectangular lt_image every lutra path reads (DESIGN.md Conventions), so the core keeps one
 * map type.
 *
 * Faces follow OpenGL's cube-map convention (the GL spec's table of major axis, sc, tc), each image
 * row 0 at the top as files store it: +X, -X, +Y, -Y, +Z, -Z. That convention is left-handed; lutra's
 * world is right-handed with the default camera looking along -z, so a lutra direction d is looked
 * up as (d.x, d.y, -d.z): the +Z face is what the default camera sees, un-mirrored, like the centre
 * of a cross. Crosses (what cmgen and HDRShop write):
 *
 *   horizontal, 4:3        vertical, 3:4
 *      +Y                     +Y
 *   -X +Z +X -Z            -X +Z +X
 *      -Y                     -Y
 *                             -Z  (turned 180 degrees)
 */
#ifndef LT_IO_ENV_CUBE_H
#define LT_IO_ENV_CUBE_H

#include <stddef.h>

#include "tables/env_image.h"

enum { LT_CUBE_PX, LT_CUBE_NX, LT_CUBE_PY, LT_CUBE_NY, LT_CUBE_PZ, LT_CUBE_NZ };

/* The face and its (s, t) in [0, 1] (t = 0 the top row) of a lutra world direction d. */
int lt_io_cube_lookup(const float d[3], float *s, float *t);

/* Six square faces of n x n texels (rgb, 3 floats per texel, row 0 at the top) into a new
 * 4n x 2n equirect (bilinear within each face). Returns 0 or -1 with why. */
int lt_io_cube_to_equirect(const float *const faces[6], int n, lt_image *out, char *err, size_t errn);

/* Cuts the faces out of a cross image (4:3 horizontal or 3:4 vertical, see above) and resamples
 * it. name is used in messages. */
int lt_io_cross_to_equirect(const char *name, const lt_image *cross, lt_image *out, char *err, size_t errn);

/* spec "cross:FILE" (an EXR or .hdr cross) or "cube:PX,NX,PY,NY,PZ,NZ" (six EXR or .hdr files):
 * loaded and resampled into out. Returns 1 when spec is neither (nothing done), 0 when loaded,
 * -1 with why. */
int lt_io_env_load_cube(const char *spec, lt_image *out, char *err, size_t errn);

#endif
