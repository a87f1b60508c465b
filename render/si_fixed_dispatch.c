/* render/si_fixed_dispatch.c: picks the si-fixed geometry kernel (render/si_fixed_geo.h) and the
 * background kernel (render/si_fixed.h). */
#include "render/si_fixed_geo.h"

void lt_sifx_geo_lanes(lt_simd_backend be, const lt_sifx_tables *t, int m, int k, const int32_t *vert,
                       const int32_t *tri, const int32_t *b, lt_sifx_geo *g)
{
    LT_SIMD_PICK(be, lt_sifx_geo_n)(t, m, k, vert, tri, b, g);
}

void lt_sifx_geo_run(lt_simd_backend be, const lt_sifx_tables *t, int m, int k, const int32_t *vert,
                     const int32_t *tri, const int32_t *b, lt_sifx_geo *g)
{
    if (be == LT_SIMD_SCALAR) lt_sifx_geo_px(t, m, k, vert, tri, b, g);
    else lt_sifx_geo_lanes(be, t, m, k, vert, tri, b, g);
}

void lt_sifx_background_lanes(lt_simd_backend be, const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3],
                              const int64_t By[3], int n, const int32_t *xy, int32_t *out)
{
    LT_SIMD_PICK(be, lt_sifx_background_n)(t, A, Bx, By, n, xy, out);
}

void lt_sifx_background_run(lt_simd_backend be, const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3],
                            const int64_t By[3], int n, const int32_t *xy, int32_t *out)
{
    if (be == LT_SIMD_SCALAR) lt_sifx_background_px(t, A, Bx, By, n, xy, out);
    else lt_sifx_background_lanes(be, t, A, Bx, By, n, xy, out);
}
