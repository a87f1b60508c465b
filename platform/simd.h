/* platform/simd.h: the SIMD abstraction. float32 lanes (lt_vf) and int32 lanes (lt_vi).
 *
 * Include this only from a *.simd.c translation unit: the Makefile compiles such a unit once per
 * backend with -DLT_SIMD_BACKEND_<NAME>=1 and that backend's -m flags. Write the kernel once;
 * name its entry points with LT_SIMD_FN(name), which appends the backend suffix (_scalar, _sse2,
 * _avx2, _neon), and pick the right one at run time with lt_simd_active() (simd_backend.h).
 *
 * Semantics every backend must give bit for bit (tests/core/test_simd.c checks them op by op):
 *  - masks are lt_vi lanes of all ones (true) or zero (false); select, masked load/store and
 *    gather_mask take only such masks (backends test the sign bit or all bits). Float compares
 *    are IEEE (any compare with NaN is false, except ne which is true).
 *  - min(a,b) = a < b ? a : b and max(a,b) = a > b ? a : b, lane by lane (x86 semantics: when
 *    either is NaN the result is b).
 *  - float->int conversion truncates (lt_vf_to_vi) or rounds to nearest even (lt_vf_round_vi);
 *    NaN and out-of-range give INT32_MIN (x86 "integer indefinite").
 *  - int add/sub/mul wrap modulo 2^32; shifts take a count 0..31, constant or run-time.
 *  - sllv(a, n) = a << n and srav(a, n) = floor(a / 2^n) with a count per lane, n in 0..31
 *    (avx2 vpsllvd/vpsravd, neon vshl by a vector; sse2 and scalar in five conditional steps).
 *  - clz(a): leading zero bits of a as uint32, 32 for 0 (neon vclz; elsewhere a binary search).
 *  - mulshr(a, b, n) = the low 32 bits of floor((a * b + 2^(n-1)) / 2^n) with the product in
 *    int64 (exact: |a b| <= 2^62), i.e. a * b / 2^n rounded half up; n in 1..32, constant or
 *    run-time. The result wraps when it does not fit an int32 (e.g. INT32_MIN^2 >> 31).
 *  - fma(a,b,c) = a*b + c, fused where the ISA has it (avx2, neon on aarch64): results may differ
 *    from an unfused backend by the rounding of a*b.
 *  - rcp and rsqrt are the hardware estimate refined by Newton steps (one on x86 from its 12-bit
 *    estimate, two on NEON from its 8-bit one): relative error < 2^-21 (measured about 2^-22.5)
 *    on normal inputs with normal results, so rcp(2) need not be exactly 0.5. The edges are
 *    exact: rcp(±0) = ±Inf, rcp(±Inf) = ±0, rsqrt(+0) = +Inf, rsqrt(-0) = -Inf,
 *    rsqrt(+Inf) = 0, rsqrt(x < 0) = NaN, NaN -> NaN. The estimates may read a denormal input
 *    as a zero of its sign and flush a denormal result to zero; the scalar backend computes
 *    1/x and 1/sqrt(x) exactly rounded.
 *  - sqrt and div are IEEE (on armv7 through VFP lane by lane, so they keep denormals).
 *  - floor is IEEE floorf (floor(-0) = -0); round_vi rounds to nearest even (x86 reads MXCSR,
 *    which lutra leaves at its default).
 *  - min, max, clamp, abs, neg, select, as_vi/as_vf, loads, stores and gathers are exact to the
 *    bit, NaN payloads included; arithmetic that yields NaN may yield any NaN.
 *  - armv7 NEON flushes denormals to zero in vector arithmetic (the ISA does), so on armv7 the
 *    neon backend may differ from scalar when an input or the result is denormal (or rounds up
 *    to ±FLT_MIN from below); aarch64 does not.
 *  - hsum adds lane i to lane i + n/2, halving n, so 4-lane and 8-lane backends sum in a
 *    different order; everything else is lane by lane and independent of the width.
 *  - masked load reads only the lanes whose mask is set (others become 0); masked store writes
 *    only those lanes. Lanes that are off are never touched, so a vector may run past the end
 *    of a buffer (or start before it) into unmapped memory.
 *  - gather reads base[idx[i]] per lane; lt_vf_gather_mask reads only masked lanes (others 0),
 *  - lt_vi_gather4(base, idx, out) reads the four consecutive words base[idx[i] + k], k < 4, of
 *    each lane into out[k] (a row gather: 16-byte loads and a transpose where the ISA has them);
 *    all four must be in bounds
 *    so off lanes may hold any index.
 * docs/simd.md has the whole story, with an example kernel.
 */
#ifndef LT_PLATFORM_SIMD_H
#define LT_PLATFORM_SIMD_H

#include <stdint.h>

#define LT_SIMD_CAT2(a, b) a##_##b
#define LT_SIMD_CAT(a, b) LT_SIMD_CAT2(a, b)
#define LT_SIMD_FN(name) LT_SIMD_CAT(name, LT_SIMD_BACKEND)

#if defined(LT_SIMD_BACKEND_AVX2)
#include "platform/simd_avx2.h"
#elif defined(LT_SIMD_BACKEND_SSE2)
#include "platform/simd_sse2.h"
#elif defined(LT_SIMD_BACKEND_NEON)
#include "platform/simd_neon.h"
#elif defined(LT_SIMD_BACKEND_SCALAR)
#include "platform/simd_scalar.h"
#else
#error "platform/simd.h is for *.simd.c units; the Makefile defines LT_SIMD_BACKEND_<NAME>"
#endif

/* Helpers every backend gets from the primitives above. */

/* The lanes of mask (bit i = lane i, as lt_vi_movemask gives) moved to the front in lane order;
 * the lanes past popcount(mask) hold anything. A permute where the ISA has one (avx2), else
 * through memory. For left-packing: store the result, advance by the popcount. */
#ifndef LT_SIMD_HAVE_COMPRESS
static inline lt_vi lt_vi_compress(lt_vi v, int mask)
{
    int32_t in[LT_W], out[LT_W] = {0};
    lt_vi_storeu(in, v);
    int n = 0;
    for (int i = 0; i < LT_W; i++)
        if (mask >> i & 1) out[n++] = in[i];
    return lt_vi_loadu(out);
}
#endif
static inline lt_vf lt_vf_compress(lt_vf v, int mask) { return lt_vi_as_vf(lt_vi_compress(lt_vf_as_vi(v), mask)); }
static inline lt_vf lt_vf_clamp(lt_vf x, lt_vf lo, lt_vf hi) { return lt_vf_min(lt_vf_max(x, lo), hi); }
static inline lt_vf lt_vf_lerp(lt_vf a, lt_vf b, lt_vf t) { return lt_vf_fma(t, lt_vf_sub(b, a), a); }
static inline int lt_vi_any(lt_vi m) { return lt_vi_movemask(m) != 0; }
static inline int lt_vi_all(lt_vi m) { return lt_vi_movemask(m) == (1 << LT_W) - 1; }

#endif
