/* fixedpoint/fx_dispatch.c: picks the backend's array entry point (fixedpoint/fx_simd.h). */
#include "fixedpoint/fx_simd.h"

/* every entry below: the backend-b twin of the array kernel (platform/simd_backend.h) */
#define LT_FX_PICK(fn, b, ...) LT_SIMD_PICK(b, fn)(__VA_ARGS__)

void lt_fx_lut_fetch_n_b(lt_simd_backend b, const lt_fx_lut *t, int n, const int32_t *const *c, int32_t *out)
{ LT_FX_PICK(lt_fx_lut_fetch_n, b, t, n, c, out); }
void lt_fx_hdr_bilinear_n_b(lt_simd_backend b, const lt_fx_hdrmap *m, int n, const int32_t *x,
                            const int32_t *y, int32_t *const *out)
{ LT_FX_PICK(lt_fx_hdr_bilinear_n, b, m, n, x, y, out); }
void lt_fx_rsqrt_m_n_b(lt_simd_backend b, int n, const uint32_t *m, int32_t *out)
{ LT_FX_PICK(lt_fx_rsqrt_m_n, b, n, m, out); }
void lt_fx_rcp_m_n_b(lt_simd_backend b, int n, const uint32_t *m, int32_t *out)
{ LT_FX_PICK(lt_fx_rcp_m_n, b, n, m, out); }
void lt_fx_normalize3_n_b(lt_simd_backend b, int n, const int32_t *const *v, int32_t *const *out)
{ LT_FX_PICK(lt_fx_normalize3_n, b, n, v, out); }
void lt_fx_octa_uv_n_b(lt_simd_backend b, int n, const int32_t *const *d, int32_t *u, int32_t *v)
{ LT_FX_PICK(lt_fx_octa_uv_n, b, n, d, u, v); }
void lt_fx_half_to_q16_n_b(lt_simd_backend b, int n, const uint16_t *h, int32_t *out)
{ LT_FX_PICK(lt_fx_half_to_q16_n, b, n, h, out); }
void lt_fx_reflect_n_b(lt_simd_backend b, int n, const int32_t *const *v, const int32_t *const *nrm, int32_t *const *out)
{ LT_FX_PICK(lt_fx_reflect_n, b, n, v, nrm, out); }

void lt_fx_lut_fetch_n(const lt_fx_lut *t, int n, const int32_t *const *c, int32_t *out)
{ lt_fx_lut_fetch_n_b(lt_simd_active(), t, n, c, out); }
void lt_fx_hdr_bilinear_n(const lt_fx_hdrmap *m, int n, const int32_t *x, const int32_t *y, int32_t *const *out)
{ lt_fx_hdr_bilinear_n_b(lt_simd_active(), m, n, x, y, out); }
