/* render/si_fixed_geo.h: the per-pixel geometry of si-fixed (render/si_fixed.h), the part of
 * lt_sifx_shade_px before the table and map fetches, for a chunk of up to LT_SIFX_CHUNK pixels:
 * interpolation of position and normal, the Q1.30 normalisations, n.v, reflect, the octahedral
 * texel coordinates of both L_spec levels and of n in the L_ms / L_d maps, or the SH9 sums.
 *
 * Two implementations compute the same int32 values bit for bit (tests/core/test_si_fixed_geo.c):
 *   - lt_sifx_geo_px (si_fixed_px.nofp.c): scalar, -mgeneral-regs-only, the fallback;
 *   - lt_sifx_geo_n_<backend> (si_fixed_geo.simd.c): the int32 lanes of platform/simd.h.
 * Both are written with one primitive for every product: mulshr(a, b, n), the low 32 bits of the
 * int64 a b / 2^n rounded half up (platform/simd.h lt_vi_mulshr), so each product is rounded on
 * its own and every intermediate is an int32; docs/si-fixed.md has the formats. */
#ifndef LT_RENDER_SI_FIXED_GEO_H
#define LT_RENDER_SI_FIXED_GEO_H

#include <stdint.h>

#include "platform/simd_backend.h"
#include "render/si_fixed.h"

#define LT_SIFX_CHUNK 64 /* a multiple of every LT_W: the lanes store whole vectors */

typedef struct lt_sifx_geo {
    int32_t cmu[LT_SIFX_CHUNK];              /* mu (mu_res - 1), Q16.16: the D-slice coordinate */
    int32_t x0[LT_SIFX_CHUNK], y0[LT_SIFX_CHUNK]; /* texel coordinates of R, level mat.lvl[0] */
    int32_t x1[LT_SIFX_CHUNK], y1[LT_SIFX_CHUNK]; /* and level mat.lvl[1] */
    int32_t e[2][3][LT_SIFX_CHUNK];          /* [ms|d][channel] SH9 irradiance, Q16.16, >= 0 (SH9) */
    int32_t xn[LT_SIFX_CHUNK], yn[LT_SIFX_CHUNK]; /* texel coordinates of n in the L_ms / L_d maps (maps) */
} lt_sifx_geo;

/* Pixels 0..k-1 (k <= LT_SIFX_CHUNK) of material m: tri 3 vertex indices and b 2 Q0.30
 * barycentrics per pixel, as lt_sifx_shade_px. Only the outputs of the material's lobes are
 * written (x, y for LT_SI_LOBE_SS; for MS | D, xn, yn with the small maps, e with SH9; cmu
 * always). */
void lt_sifx_geo_px(const lt_sifx_tables *t, int m, int k, const int32_t *vert, const int32_t *tri,
                    const int32_t *b, lt_sifx_geo *g);

#define LT_SIFX_GEO_DECL(be)                                                                           \
    void lt_sifx_geo_n_##be(const lt_sifx_tables *t, int m, int k, const int32_t *vert, const int32_t *tri, \
                            const int32_t *b, lt_sifx_geo *g);
LT_SIFX_GEO_DECL(scalar)
LT_SIFX_GEO_DECL(sse2)
LT_SIFX_GEO_DECL(avx2)
LT_SIFX_GEO_DECL(neon)
#undef LT_SIFX_GEO_DECL

/* The lane version of backend be (compiled and available), the scalar lanes included. */
void lt_sifx_geo_lanes(lt_simd_backend be, const lt_sifx_tables *t, int m, int k, const int32_t *vert,
                       const int32_t *tri, const int32_t *b, lt_sifx_geo *g);
/* What lt_sifx_shade_px runs: the lanes of be, or lt_sifx_geo_px when be is scalar (plain
 * integer code beats four emulated lanes there). */
void lt_sifx_geo_run(lt_simd_backend be, const lt_sifx_tables *t, int m, int k, const int32_t *vert,
                     const int32_t *tri, const int32_t *b, lt_sifx_geo *g);

#endif
