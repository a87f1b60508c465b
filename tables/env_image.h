/* tables/env_image.h: the core's image type for environment maps, and the equirectangular
 * direction convention of DESIGN.md (Conventions).
 *
 * An lt_image is plain interleaved linear RGB float, row 0 at the top, so io/ can fill it and
 * every prefilter and sampler in tables/ reads it without knowing where it came from.
 *
 * Equirect: texel column u in [0,1) left to right, row v in [0,1] top to bottom,
 * phi = 2*pi*(u - 0.5), theta = pi*v, d = (sin(theta) sin(phi), cos(theta), -sin(theta) cos(phi)).
 * So the map centre is -z and the top row is +y. */
#ifndef LT_TABLES_ENV_IMAGE_H
#define LT_TABLES_ENV_IMAGE_H

#include <stdint.h>
#include <stddef.h>

typedef struct lt_image {
    int w, h;
    float *rgb; /* w*h*3 floats, interleaved, row-major, row 0 = top */
} lt_image;

/* Counts of the pixel values the sanitizer replaced, per channel value (not per pixel). */
typedef struct lt_sanitize_counts {
    uint64_t nan;     /* NaN -> 0 */
    uint64_t pos_inf; /* +Inf -> FLT_MAX, the largest finite float */
    uint64_t neg_inf; /* -Inf -> 0 */
    uint64_t neg;     /* finite negative -> 0 (also -0 is left alone: it is not negative) */
} lt_sanitize_counts;

/* The largest image lutra accepts (w, h <= 65536 and w*h <= 2^28 pixels): io/ checks file headers
 * against it before allocating. */
#define LT_IMAGE_MAX_DIM 65536
#define LT_IMAGE_MAX_PIXELS (1u << 28)

/* Returns 0, or -1 for a bad size or out of memory (im is then zeroed). Pixels are zero. */
int lt_image_alloc(lt_image *im, int w, int h);
void lt_image_free(lt_image *im);
/* Replaces NaN, Inf and negative values as counted in lt_sanitize_counts; adds to *c if c. */
void lt_image_sanitize(lt_image *im, lt_sanitize_counts *c);
uint64_t lt_sanitize_total(const lt_sanitize_counts *c);

/* Rec. 709 luminance. */
static inline double lt_luminance(double r, double g, double b) { return 0.2126 * r + 0.7152 * g + 0.0722 * b; }

/* Equirect convention. (u, v) in texture coordinates (texel x has u = (x + 0.5)/w). */
void lt_env_dir_from_uv(double u, double v, double d[3]);
/* d need not be normalised (zero gives the map centre). u in [0,1), v in [0,1]. */
void lt_env_uv_from_dir(const double d[3], double *u, double *v);
/* Exact solid angle of any texel in row y of an equirect map of size w x h (sr). */
double lt_env_texel_solid_angle(int w, int h, int y);

#endif
