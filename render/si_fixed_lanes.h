/* render/si_fixed_lanes.h: the lane helpers that si-fixed's geometry (si_fixed_geo.simd.c) and
 * background (si_fixed_bg.simd.c) share, each the lane twin of its scalar namesake in
 * si_fixed_px.nofp.c (the same operations, so the same bits). Include only from a *.simd.c unit,
 * after fixedpoint/simd_fx.h. Integer lane ops only: both units are checked float-free. */
#ifndef LT_RENDER_SI_FIXED_LANES_H
#define LT_RENDER_SI_FIXED_LANES_H

#include "fixedpoint/simd_fx.h"

#define ONE30 ((int32_t)1 << 30)

static inline lt_vi k_(int32_t x) { return lt_vi_set1(x); }
static inline lt_vi neg_if(lt_vi c, lt_vi x) { return lt_vi_select(c, lt_vi_sub(lt_vi_zero(), x), x); }
static inline lt_vi nonzero(lt_vi x) { return lt_vi_andnot(lt_vi_eq(x, lt_vi_zero()), k_(-1)); }

/* newton_add, rcp_nr */
static inline lt_vi newton_add(lt_vi r, lt_vi step) { return lt_vi_add(r, lt_vi_min(step, lt_vi_sub(k_(INT32_MAX), r))); }
static inline lt_vi rcp_nr(lt_vi m)
{
    lt_vi r = lt_fx_v_rcp_m(m);
    return newton_add(r, lt_vi_mulshr(r, lt_vi_sub(k_(ONE30), lt_vi_mulshr(lt_vi_srl(m, 1), r, 31)), 30));
}

/* x << n by a count per lane, or by the one count n1 >= 0 that every lane shares (one
 * instruction where per-lane counts are emulated) */
static inline lt_vi shl(lt_vi x, lt_vi n, int n1) { return n1 >= 0 ? lt_vi_sll(x, n1) : lt_vi_sllv(x, n); }

/* octa_ab of the direction d, given L1 = |d|_1 and clz(L1) (k1 = clz - 1, k11 its common value
 * or -1): the folded octahedral (a, b) in Q1.30 */
static inline void lt_sifx_v_octa_ab(const lt_vi d[3], lt_vi L1, lt_vi clz, int k11, lt_vi *A, lt_vi *B)
{
    lt_vi nz = nonzero(L1);
    lt_vi k1 = lt_vi_sub(clz, k_(1)); /* k - 1; zero lanes: 31 */
    lt_vi m = lt_vi_select(nz, lt_vi_sll(shl(L1, k1, k11), 1), k_(INT32_MIN)); /* zero: a valid index */
    lt_vi r = rcp_nr(m);
    lt_vi a = lt_vi_mulshr(shl(d[0], k1, k11), r, 31), b = lt_vi_mulshr(shl(d[2], k1, k11), r, 31);
    lt_vi fa = neg_if(lt_vi_lt(a, lt_vi_zero()), lt_vi_sub(k_(ONE30), lt_fx_v_absi(b)));
    lt_vi fb = neg_if(lt_vi_lt(b, lt_vi_zero()), lt_vi_sub(k_(ONE30), lt_fx_v_absi(a)));
    lt_vi fold = lt_vi_lt(d[1], lt_vi_zero());
    *A = lt_fx_v_clamp(lt_vi_select(fold, fa, a), k_(-ONE30), k_(ONE30));
    *B = lt_fx_v_clamp(lt_vi_select(fold, fb, b), k_(-ONE30), k_(ONE30));
}

static inline lt_vi texel_of(lt_vi a, int32_t N) { return lt_vi_add(lt_vi_mulshr(a, k_(N), 15), k_(N * 32768 + 32768)); }

#endif
