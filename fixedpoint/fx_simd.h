/* fixedpoint/fx_simd.h: the per-backend array entry points of fixedpoint/fx.simd.c, and
 * dispatch by backend. The lt_fx_*_n functions in lut.h / hdr.h / rsqrt.h use the active
 * backend (lt_simd_active()); the _b forms take one (it must be available). Kernels inside
 * another *.simd.c should call the inline lane functions of fixedpoint/simd_fx.h directly. */
#ifndef LT_FIXEDPOINT_FX_SIMD_H
#define LT_FIXEDPOINT_FX_SIMD_H

#include <stdint.h>

#include "fixedpoint/hdr.h"
#include "fixedpoint/lut.h"
#include "platform/simd_backend.h"

#define LT_FX_DECL(b)                                                                              \
    void lt_fx_lut_fetch_n_##b(const lt_fx_lut *t, int n, const int32_t *const *c, int32_t *out);  \
    void lt_fx_hdr_bilinear_n_##b(const lt_fx_hdrmap *m, int n, const int32_t *x, const int32_t *y, \
                                  int32_t *const *out);                                           \
    void lt_fx_rsqrt_m_n_##b(int n, const uint32_t *m, int32_t *out);                              \
    void lt_fx_rcp_m_n_##b(int n, const uint32_t *m, int32_t *out);                                \
    void lt_fx_normalize3_n_##b(int n, const int32_t *const *v, int32_t *const *out);              \
    void lt_fx_octa_uv_n_##b(int n, const int32_t *const *d, int32_t *u, int32_t *v);              \
    void lt_fx_half_to_q16_n_##b(int n, const uint16_t *h, int32_t *out);                           \
    void lt_fx_reflect_n_##b(int n, const int32_t *const *v, const int32_t *const *nrm, int32_t *const *out);
LT_FX_DECL(scalar)
LT_FX_DECL(sse2)
LT_FX_DECL(avx2)
LT_FX_DECL(neon)
#undef LT_FX_DECL

void lt_fx_lut_fetch_n_b(lt_simd_backend b, const lt_fx_lut *t, int n, const int32_t *const *c, int32_t *out);
void lt_fx_hdr_bilinear_n_b(lt_simd_backend b, const lt_fx_hdrmap *m, int n, const int32_t *x,
                            const int32_t *y, int32_t *const *out);
void lt_fx_rsqrt_m_n_b(lt_simd_backend b, int n, const uint32_t *m, int32_t *out);
void lt_fx_rcp_m_n_b(lt_simd_backend b, int n, const uint32_t *m, int32_t *out);
void lt_fx_normalize3_n_b(lt_simd_backend b, int n, const int32_t *const *v, int32_t *const *out);
void lt_fx_octa_uv_n_b(lt_simd_backend b, int n, const int32_t *const *d, int32_t *u, int32_t *v);
void lt_fx_half_to_q16_n_b(lt_simd_backend b, int n, const uint16_t *h, int32_t *out);
void lt_fx_reflect_n_b(lt_simd_backend b, int n, const int32_t *const *v, const int32_t *const *nrm, int32_t *const *out);

#endif
