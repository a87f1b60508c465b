/* render/si_dispatch.c: picks the si kernels of the active SIMD backend. */
#include "platform/simd_backend.h"
#include "render/si.h"

#define DECL(b)                                                                                                  \
    void lt_si_shade_k_##b(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3], \
                           const float eye[3], float *const out[3]);                                             \
    void lt_si_background_k_##b(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3]); \
    int lt_si_background_rows_k_##b(const lt_si_lmap *map, const lt_si_bgrect *r);                            \
    void lt_si_shade_rgba_k_##b(const lt_si_tables *t, int m, int n, const float *const p[3],                  \
                                const float *const nrm[3], const float eye[3], const int32_t *pix, float *rgba); \
    void lt_si_interp_k_##b(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2,  \
                            const uint32_t *indices, const float *V, float *const out[6]);                  \
    int lt_si_collect_k_##b(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order,  \
                            uint32_t *one);
DECL(scalar)
#ifdef LT_HAVE_SSE2
DECL(sse2)
#endif
#ifdef LT_HAVE_AVX2
DECL(avx2)
#endif
#ifdef LT_HAVE_NEON
DECL(neon)
#endif

void lt_si_shade(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                 const float eye[3], float *const out[3])
{
    switch (lt_simd_active()) {
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: lt_si_shade_k_sse2(t, m, n, p, nrm, eye, out); return;
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: lt_si_shade_k_avx2(t, m, n, p, nrm, eye, out); return;
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: lt_si_shade_k_neon(t, m, n, p, nrm, eye, out); return;
#endif
    default: lt_si_shade_k_scalar(t, m, n, p, nrm, eye, out); return;
    }
}

void lt_si_background(const lt_si_lmap *map, int n, const float *const d[3], float *const out[3])
{
    switch (lt_simd_active()) {
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: lt_si_background_k_sse2(map, n, d, out); return;
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: lt_si_background_k_avx2(map, n, d, out); return;
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: lt_si_background_k_neon(map, n, d, out); return;
#endif
    default: lt_si_background_k_scalar(map, n, d, out); return;
    }
}

int lt_si_background_rows(const lt_si_lmap *map, const lt_si_bgrect *r)
{
    switch (lt_simd_active()) {
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: return lt_si_background_rows_k_sse2(map, r);
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: return lt_si_background_rows_k_avx2(map, r);
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: return lt_si_background_rows_k_neon(map, r);
#endif
    default: return lt_si_background_rows_k_scalar(map, r);
    }
}

void lt_si_shade_rgba(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                      const float eye[3], const int32_t *pix, float *rgba)
{
    switch (lt_simd_active()) {
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: lt_si_shade_rgba_k_sse2(t, m, n, p, nrm, eye, pix, rgba); return;
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: lt_si_shade_rgba_k_avx2(t, m, n, p, nrm, eye, pix, rgba); return;
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: lt_si_shade_rgba_k_neon(t, m, n, p, nrm, eye, pix, rgba); return;
#endif
    default: lt_si_shade_rgba_k_scalar(t, m, n, p, nrm, eye, pix, rgba); return;
    }
}

void lt_si_interp(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2,
                  const uint32_t *indices, const float *V, float *const out[6])
{
    if (n <= 0) return;
    switch (lt_simd_active()) {
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: lt_si_interp_k_sse2(n, pix, tri, b1, b2, indices, V, out); return;
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: lt_si_interp_k_avx2(n, pix, tri, b1, b2, indices, V, out); return;
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: lt_si_interp_k_neon(n, pix, tri, b1, b2, indices, V, out); return;
#endif
    default: lt_si_interp_k_scalar(n, pix, tri, b1, b2, indices, V, out); return;
    }
}

int lt_si_collect(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order, uint32_t *one)
{
    switch (lt_simd_active()) {
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: return lt_si_collect_k_sse2(draw, stride, x0, y0, x1, y1, order, one);
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: return lt_si_collect_k_avx2(draw, stride, x0, y0, x1, y1, order, one);
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: return lt_si_collect_k_neon(draw, stride, x0, y0, x1, y1, order, one);
#endif
    default: return lt_si_collect_k_scalar(draw, stride, x0, y0, x1, y1, order, one);
    }
}
