/* tables/lmap.h: run-time L maps (L_spec, and the small L_ms / L_d maps): octahedral, one
 * resolution per roughness level, stored f32, f16, RGB9E5 or RGBE8, sampled trilinearly.
 * docs/env.md has the measurements behind every choice here.
 *
 * Octahedral mapping (fold axis +y): for a direction d, (a, b) = (x, z) / (|x| + |y| + |z|); when
 * y < 0, (a, b) <- ((1 - |b|) sgn a, (1 - |a|) sgn b); uv = (a, b) / 2 + 1/2. Level k is an N_k x N_k
 * grid over uv in [0,1]^2 (texel (i, j) centred at ((i + .5)/N_k, (j + .5)/N_k)) stored with a
 * 1-texel border, (N_k + 2)^2 texels, row-major from padded (0, 0). The border repeats the texel
 * across the fold: padded (i, 0) = interior (N-1-i, 0), likewise on the other edges and corners,
 * so plain bilinear on the padded grid is seamless everywhere (no per-sample edge logic).
 *
 * Levels: s_k = k / (M - 1); a lookup at roughness s reads level position s (M - 1), lerping the
 * two nearest levels, each bilinear on its own grid (trilinear). Texel (i, j) of level k is at
 * data + offset[k] + (j * (N_k + 2) + i) texels of the format's size. */
#ifndef LT_TABLES_LMAP_H
#define LT_TABLES_LMAP_H

#include <stddef.h>
#include <stdint.h>

typedef enum lt_lfmt {
    LT_LFMT_F32 = 0, /* float R, G, B: 12 bytes */
    LT_LFMT_F16,     /* half R, G, B: 6 bytes; saturates at 65504 */
    LT_LFMT_RGB9E5,  /* uint32 shared exponent (GL_EXT_texture_shared_exponent): 4 bytes, max 65408 */
    LT_LFMT_RGBE8,   /* uint8 R, G, B, E (Ward): 4 bytes, range to 2^127 */
    LT_LFMT_COUNT
} lt_lfmt;

#define LT_LMAP_MAX_LEVELS 16

typedef struct lt_lmap {
    lt_lfmt fmt;
    int levels;                          /* M >= 1 */
    int size[LT_LMAP_MAX_LEVELS];        /* N_k, interior */
    size_t offset[LT_LMAP_MAX_LEVELS];   /* first (padded) texel of level k */
    float s[LT_LMAP_MAX_LEVELS];         /* roughness of level k */
    size_t texels;                       /* total stored texels */
    void *data;                          /* texels * lt_lfmt_bytes(fmt) */
} lt_lmap;

const char *lt_lfmt_name(lt_lfmt f);
int lt_lfmt_parse(const char *name); /* "f32", "f16", "rgb9e5", "rgbe8"; -1 otherwise */
size_t lt_lfmt_bytes(lt_lfmt f);
/* Encode / decode one texel (rgb is clamped to >= 0; each format's maximum is as above). */
void lt_lfmt_encode(lt_lfmt f, const float rgb[3], void *texel);
void lt_lfmt_decode(lt_lfmt f, const void *texel, float rgb[3]);
/* RGB9E5 and RGBE8 helpers, exposed for SIMD samplers and tests. */
uint32_t lt_rgb9e5_encode(const float rgb[3]);
void lt_rgb9e5_decode(uint32_t v, float rgb[3]);
void lt_rgbe8_encode(const float rgb[3], uint8_t out[4]);
void lt_rgbe8_decode(const uint8_t in[4], float rgb[3]);
#define LT_RGB9E5_MAX 65408.0f

/* Allocates levels with the given interior sizes and s_k = k/(M-1) (0 for M = 1); texels zero. */
int lt_lmap_alloc(lt_lmap *m, lt_lfmt fmt, int levels, const int *sizes);
void lt_lmap_free(lt_lmap *m);
size_t lt_lmap_bytes(const lt_lmap *m);
/* Re-encodes a map into another format (out is allocated). */
int lt_lmap_convert(const lt_lmap *in, lt_lfmt fmt, lt_lmap *out);
/* Fills level k's border from its interior (call after writing the interior). */
void lt_lmap_fill_border(lt_lmap *m, int k);
/* Texel access by padded coordinates. */
void lt_lmap_get(const lt_lmap *m, int k, int px, int py, float rgb[3]);
void lt_lmap_set(lt_lmap *m, int k, int px, int py, const float rgb[3]);

/* The octahedral map. */
void lt_octa_from_dir(const float d[3], float *u, float *v);
void lt_octa_to_dir(float u, float v, float d[3]); /* unit */

/* Scalar reference samplers. dir need not be unit (must be non-zero). */
void lt_lmap_sample_level(const lt_lmap *m, const float dir[3], float level, float rgb[3]);
void lt_lmap_sample(const lt_lmap *m, const float dir[3], float s, float rgb[3]);

/* Error of map a against ref (same levels and sizes), over interior texels and channels:
 * rel_rms = sqrt(sum (a - ref)^2 / sum ref^2); max_rel = max |a - ref| / (ref + 1e-3 * mean(ref)). */
int lt_lmap_compare(const lt_lmap *a, const lt_lmap *ref, double *rel_rms, double *max_rel);

#endif
