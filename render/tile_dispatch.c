/* render/tile_dispatch.c: picks the tile helpers of the active SIMD backend (render/tile.h). */
#include "platform/simd_backend.h"
#include "render/tile.h"

#define DECL(b)                                                                                                 \
    void lt_tile_interp_k_##b(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2, \
                              const uint32_t *indices, const float *V, float *const out[6]);                   \
    int lt_tile_collect_k_##b(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order, \
                              uint32_t *one);
LT_SIMD_EACH(DECL)

void lt_tile_interp(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2,
                    const uint32_t *indices, const float *V, float *const out[6])
{
    if (n <= 0) return;
    const lt_simd_backend be = lt_simd_active();
    LT_SIMD_PICK(be, lt_tile_interp_k)(n, pix, tri, b1, b2, indices, V, out);
}

int lt_tile_collect(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order, uint32_t *one)
{
    const lt_simd_backend be = lt_simd_active();
    return LT_SIMD_PICK(be, lt_tile_collect_k)(draw, stride, x0, y0, x1, y1, order, one);
}
