/* platform/simd_selftest.c: finds the per-backend self-test table (simd_selftest.simd.c). */
#include "platform/simd_selftest.h"

#include <stddef.h>

const lt_simd_selftest *lt_simd_selftest_get(lt_simd_backend b)
{
    switch (b) {
    case LT_SIMD_SCALAR: return &lt_simd_selftest_table_scalar;
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: return &lt_simd_selftest_table_sse2;
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: return &lt_simd_selftest_table_avx2;
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: return &lt_simd_selftest_table_neon;
#endif
    default: return NULL;
    }
}
