/* render/si_fixed_inputs.h: the per-frame integer boundary of si-fixed (render/si_fixed.h), shared
 * by the path (path_si_fixed.c, begin_frame) and by the programs that render the same frame
 * elsewhere from these integers (firmware/gen_frame.c writes them into the firmware's flash).
 * Float allowed: it runs once per frame, outside every per-pixel loop. */
#ifndef LT_RENDER_SI_FIXED_INPUTS_H
#define LT_RENDER_SI_FIXED_INPUTS_H

#include <stddef.h>
#include <stdint.h>

#include "render/frame.h"

typedef struct lt_sifx_camera {
    int64_t A[3], Bx[3], By[3]; /* primary ray of pixel (x, y) = A + x Bx + y By, at 2^40 */
} lt_sifx_camera;

/* vert: 6 int32 per world vertex of wv (6 floats each: position, normal): position - eye and
 * normal, each at one per-frame power-of-two scale (|component| <= 2^29). */
void lt_sifx_frame_verts(const float *wv, size_t nv, const float eye[3], int32_t *vert);
/* The camera of a width x height frame. */
void lt_sifx_frame_camera(const lt_render_camera *cam, int width, int height, lt_sifx_camera *out);

#endif
