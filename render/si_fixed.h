/* render/si_fixed.h: the si-fixed path, Split Integral shading in integers only (DESIGN.md
 * section 3). docs/si-fixed.md has the formats, the integer boundary, errors and costs.
 *
 * Tables: built from the si-u16 build of the scene (render/si.h, dfmt U16) by
 * lt_sifx_build (si_fixed_build.c, float allowed: it runs once per scene):
 *   - D slices: the very unorm16 codes of si-u16, stored dense (mu_res codes per slice) and read by
 *     fixedpoint/lut.h's multilinear fetch (Q16w weights); the per-slice decode off + range * u
 *     is in Q2.30 (off30, rng30).
 *   - L_spec: the f16 map of si-u16 re-encoded as RGBM16 (fixedpoint/hdr.h; exact Q16.16 decode,
 *     range 0..32767.5, so the venice_sunset sun ~6500 and the studio sun 5000 fit).
 *   - L_ms, L_d: si-u16's small maps (render/si.h LT_SI_DIFFUSE_MAP, the default) re-encoded as
 *     RGBM16 like L_spec and read bilinearly at n's octahedral texel; or, with --env-diffuse sh9,
 *     the per-material SH9 of si-u16 with the SH constants folded in, Q16.16 (clamped to +-2^27,
 *     i.e. +-2048: far above any projected environment here).
 *
 * Integer boundary (per frame, outside the per-pixel loop, float allowed in path_si_fixed.c):
 *   - every world vertex: position relative to the eye and normal, each scaled by one per-frame
 *     power of two into int32 (|component| < 2^29);
 *   - the camera: primary-ray direction of pixel (x, y) = A + x Bx + y By, int64 at 2^40;
 *   - per pixel only the raster's perspective-correct barycentrics (b1, b2), which the raster
 *     stores as float: each is converted once to Q0.30 when the tile's pixels are gathered.
 * Everything after that, per pixel (interpolation, normalisation, reflect, octahedral map, table
 * and map fetches, SH, the sum), is integer code: si_fixed_px.nofp.c, compiled with
 * -mgeneral-regs-only, and the same geometry on the int32 SIMD lanes in si_fixed_geo.simd.c
 * (render/si_fixed_geo.h; bit-identical, float-free by disassembly). The tile's Q16.16 RGB is converted to the frame's float RGBA once per
 * tile after shading (lt_fx_out_float), or to rgba8888 / rgb565 by fixedpoint/out.h. */
#ifndef LT_RENDER_SI_FIXED_H
#define LT_RENDER_SI_FIXED_H

#include <stddef.h>
#include <stdint.h>

#include "fixedpoint/hdr.h"
#include "fixedpoint/lut.h"
#include "platform/simd_backend.h"
#include "render/si.h"

typedef struct lt_sifx_mat {
    lt_fx_lut d[LT_SI_Q];     /* present slices, [lobe * 3 + channel] (absent: data NULL) */
    int32_t off30[LT_SI_Q];   /* slice value = off30 + rng30 * u, Q2.30 (u the fetch in Q16w) */
    int32_t rng30[LT_SI_Q];
    int32_t sh[2][3][9];      /* [ms|d][channel][basis]: coefficient of polynomial basis j, Q16.16 */
    int32_t lvl[2];           /* the two L_spec levels read */
    int32_t lvl_t;            /* Q16w weight of the second (0: one level) */
    int32_t dom30;            /* dominant-direction weight (lt_si_mat.dom) in Q1.30: R' = R + dom (n - R) */
    int lobes;                /* LT_SI_LOBE_* */
    lt_fx_hdrmap dmap[2];     /* LT_SI_DIFFUSE_MAP: the RGBM16 [ms|d] maps read at n */
    int cen;                  /* --reflect centroid: R' = R + w(mu) (n - R), w from cenw30 (Q1.30) */
    int32_t cenw30[LT_SI_CEN_N];
} lt_sifx_mat;

typedef struct lt_sifx_tables {
    int nmat, mu_res, lobes;
    lt_sifx_mat *mat;
    uint16_t *d;        /* dense unorm16 slices */
    size_t d_bytes;
    uint16_t *env;      /* RGBM16 L_spec, all levels, padded octahedral (tables/lmap.h) */
    size_t env_bytes;
    int levels;
    lt_fx_hdrmap lvl[LT_LMAP_MAX_LEVELS];
    int32_t lvl_n[LT_LMAP_MAX_LEVELS]; /* interior size N of each level */
    size_t sh_bytes;
    int diffuse;        /* lt_si_diffuse of the si-u16 build */
    uint16_t *denv;     /* LT_SI_DIFFUSE_MAP: the L_ms / L_d maps in RGBM16, si's ldiff layout */
    size_t denv_bytes;
    int32_t dmap_n;     /* their interior size */
} lt_sifx_tables;

/* From an si build with dfmt LT_TAB_U16 (its L_spec in any format). Returns 0 or -1 (err). */
int lt_sifx_build(lt_sifx_tables *fx, const lt_si_tables *si, char *err, size_t errn);
void lt_sifx_free(lt_sifx_tables *fx);
size_t lt_sifx_bytes(const lt_sifx_tables *fx); /* D slices + RGBM16 L_spec + SH or L_ms / L_d maps */

/* ---- the per-pixel kernels (si_fixed_px.nofp.c): integers in, Q16.16 RGB out ----
 * vert: per vertex 6 int32 (position - eye, normal), each at one per-frame scale.
 * tri: 3 vertex indices per pixel (into vert), b: 2 barycentrics per pixel (b1, b2) in Q0.30.
 * out: 3 Q16.16 per pixel (linear radiance, >= 0, saturating at INT32_MAX). */
void lt_sifx_shade_px(const lt_sifx_tables *t, int m, int n, const int32_t *vert, const int32_t *tri,
                      const int32_t *b, int32_t *out);
/* Background: pixel (x, y) (2 int32 per pixel) -> level 0 of L_spec along A + x Bx + y By
 * (int64, A includes the half-pixel offset; any common scale < 2^60). */
void lt_sifx_background_px(const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3], const int64_t By[3],
                           int n, const int32_t *xy, int32_t *out);
/* The same bits on the int32 lanes (si_fixed_bg.simd.c), once per backend, for every input where
 * the scalar kernel's int64 sum A + x Bx + y By does not overflow: _n_<backend> the lanes of one
 * backend (compiled in), _lanes the lanes of be (the scalar lanes included), _run what the path
 * should call (the lanes, or lt_sifx_background_px on the scalar backend). Vectors whose pixels
 * are one row run (x, x + 1, ... at one y, the order a tile's background is collected in) cost
 * least. */
#define LT_SIFX_BG_DECL(be)                                                                              \
    void lt_sifx_background_n_##be(const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3], \
                                   const int64_t By[3], int n, const int32_t *xy, int32_t *out);
LT_SIFX_BG_DECL(scalar)
LT_SIFX_BG_DECL(sse2)
LT_SIFX_BG_DECL(avx2)
LT_SIFX_BG_DECL(neon)
#undef LT_SIFX_BG_DECL
void lt_sifx_background_lanes(lt_simd_backend be, const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3],
                              const int64_t By[3], int n, const int32_t *xy, int32_t *out);
void lt_sifx_background_run(lt_simd_backend be, const lt_sifx_tables *t, const int64_t A[3], const int64_t Bx[3],
                            const int64_t By[3], int n, const int32_t *xy, int32_t *out);
/* The octahedral texel coordinates (Q16.16, padded level of interior size N: u N + 1/2) of an
 * int64 direction (any non-zero vector with components < 2^61): the map of the kernel, after
 * rounding the direction to |d0| + |d1| + |d2| < 2^30 (relative error ~2^-29 before the final
 * rounding; within 0.511 Q16 LSB of the double map, test_si_fixed). */
void lt_sifx_octa_texel(const int64_t d[3], int32_t N, int32_t *x, int32_t *y);

#endif
