/* render/si_dispatch.c: picks the si kernels of the active SIMD backend. */
#include "platform/simd_backend.h"
#include "render/si.h"

#define DECL(b)                                                                                                  \
    void lt_si_shade_k_##b(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3], \
                           const float eye[3], float *const out[3]);                                             \
    void lt_si_background_k_##b(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3]); \
    int lt_tile_background_k_##b(const lt_si_lmap *map, const lt_tile_bg *r);                                 \
    void lt_si_shade_rgba_k_##b(const lt_si_tables *t, int m, int n, const float *const p[3],                  \
                                const float *const nrm[3], const float eye[3], const int32_t *pix, float *rgba);
LT_SIMD_EACH(DECL)

void lt_si_shade(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                 const float eye[3], float *const out[3])
{
    const lt_simd_backend be = lt_simd_active();
    LT_SIMD_PICK(be, lt_si_shade_k)(t, m, n, p, nrm, eye, out);
}

void lt_si_background(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3])
{
    const lt_simd_backend be = lt_simd_active();
    LT_SIMD_PICK(be, lt_si_background_k)(map, n, d, out);
}

int lt_tile_background(const lt_si_lmap *map, const lt_tile_bg *r)
{
    const lt_simd_backend be = lt_simd_active();
    return LT_SIMD_PICK(be, lt_tile_background_k)(map, r);
}

void lt_si_shade_rgba(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                      const float eye[3], const int32_t *pix, float *rgba)
{
    const lt_simd_backend be = lt_simd_active();
    LT_SIMD_PICK(be, lt_si_shade_rgba_k)(t, m, n, p, nrm, eye, pix, rgba);
}
