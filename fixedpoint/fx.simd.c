/* fixedpoint/fx.simd.c: array entry points of the SIMD integer kernels (fixedpoint/simd_fx.h),
 * compiled once per backend. A partial last vector is padded by repeating lane 0's inputs (so
 * every gather index is valid) and its extra lanes are not stored. */
#include <string.h>

#include "fixedpoint/fx_simd.h"
#include "fixedpoint/simd_fx.h"

static lt_vi load_pad(const int32_t *p, int k)
{
    if (k == LT_W) return lt_vi_loadu(p);
    int32_t t[LT_W];
    for (int i = 0; i < LT_W; i++) t[i] = p[i < k ? i : 0];
    return lt_vi_loadu(t);
}
static void store_part(int32_t *p, int k, lt_vi v)
{
    if (k == LT_W) {
        lt_vi_storeu(p, v);
        return;
    }
    int32_t t[LT_W];
    lt_vi_storeu(t, v);
    memcpy(p, t, sizeof(int32_t) * (size_t)k);
}

void LT_SIMD_FN(lt_fx_lut_fetch_n)(const lt_fx_lut *t, int n, const int32_t *const *c, int32_t *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi v[LT_FX_LUT_MAX_DIMS];
        for (int d = 0; d < t->ndims; d++) v[d] = load_pad(c[d] + i, k);
        store_part(out + i, k, lt_fx_v_lut_fetch(t, v));
    }
}

void LT_SIMD_FN(lt_fx_hdr_bilinear_n)(const lt_fx_hdrmap *m, int n, const int32_t *x, const int32_t *y,
                                      int32_t *const *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi r[3];
        lt_fx_v_hdr_bilinear(m, load_pad(x + i, k), load_pad(y + i, k), r);
        for (int ch = 0; ch < 3; ch++) store_part(out[ch] + i, k, r[ch]);
    }
}

void LT_SIMD_FN(lt_fx_rsqrt_m_n)(int n, const uint32_t *m, int32_t *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        store_part(out + i, k, lt_fx_v_rsqrt_m(load_pad((const int32_t *)(const void *)(m + i), k)));
    }
}

void LT_SIMD_FN(lt_fx_rcp_m_n)(int n, const uint32_t *m, int32_t *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        store_part(out + i, k, lt_fx_v_rcp_m(load_pad((const int32_t *)(const void *)(m + i), k)));
    }
}

void LT_SIMD_FN(lt_fx_normalize3_n)(int n, const int32_t *const *v, int32_t *const *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi a[3] = {load_pad(v[0] + i, k), load_pad(v[1] + i, k), load_pad(v[2] + i, k)}, r[3];
        lt_fx_v_normalize3(a, r);
        for (int ch = 0; ch < 3; ch++) store_part(out[ch] + i, k, r[ch]);
    }
}

void LT_SIMD_FN(lt_fx_octa_uv_n)(int n, const int32_t *const *d, int32_t *u, int32_t *v)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi a[3] = {load_pad(d[0] + i, k), load_pad(d[1] + i, k), load_pad(d[2] + i, k)}, ru, rv;
        lt_fx_v_octa_uv(a, &ru, &rv);
        store_part(u + i, k, ru);
        store_part(v + i, k, rv);
    }
}

void LT_SIMD_FN(lt_fx_half_to_q16_n)(int n, const uint16_t *h, int32_t *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        int32_t t[LT_W];
        for (int j = 0; j < LT_W; j++) t[j] = h[i + (j < k ? j : 0)];
        store_part(out + i, k, lt_fx_v_half_to_q16(lt_vi_loadu(t)));
    }
}

void LT_SIMD_FN(lt_fx_reflect_n)(int n, const int32_t *const *v, const int32_t *const *nrm, int32_t *const *out)
{
    for (int i = 0; i < n; i += LT_W) {
        int k = n - i < LT_W ? n - i : LT_W;
        lt_vi a[3], b[3], r[3];
        for (int c = 0; c < 3; c++) {
            a[c] = load_pad(v[c] + i, k);
            b[c] = load_pad(nrm[c] + i, k);
        }
        lt_fx_v_reflect(a, b, r);
        for (int c = 0; c < 3; c++) store_part(out[c] + i, k, r[c]);
    }
}
