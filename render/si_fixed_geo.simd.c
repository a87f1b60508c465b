/* render/si_fixed_geo.simd.c: the si-fixed geometry (render/si_fixed_geo.h) on the int32 lanes of
 * platform/simd.h, compiled once per backend. Each function repeats its scalar twin of
 * si_fixed_px.nofp.c operation for operation (mulshr = lt_vi_mulshr, the shifts by a count per
 * lane = lt_vi_sllv, clz = lt_vi_clz, the table cores = fixedpoint/simd_fx.h's gathers), so
 * every lane gives the scalar bits; lanes where the scalar code branches (zero vectors, the fold)
 * compute both sides and select. No float: scripts/check_nofp.sh disassembles the objects. */
#include "fixedpoint/simd_fx.h"
#include "render/si_fixed_geo.h"
#include "render/si_fixed_lanes.h"

static inline lt_vi mulshr30(lt_vi a, lt_vi b) { return lt_vi_mulshr(a, b, 30); }

/* rsqrt_nr of si_fixed_px.nofp.c */
static inline lt_vi rsqrt_nr(lt_vi m)
{
    lt_vi r = lt_fx_v_rsqrt_m(m);
    lt_vi t = lt_vi_mulshr(lt_vi_srl(m, 1), r, 31);
    return newton_add(r, lt_vi_mulshr(r, lt_vi_sub(k_(ONE30), lt_vi_mulshr(t, r, 30)), 31));
}

/* norm30: returns the mask of the non-zero lanes (o is 0 in the others) */
static lt_vi norm30(const lt_vi c[3], lt_vi o[3])
{
    lt_vi mx = lt_vi_max(lt_vi_max(lt_fx_v_absi(c[0]), lt_fx_v_absi(c[1])), lt_fx_v_absi(c[2]));
    lt_vi nz = nonzero(mx), s = lt_vi_sub(lt_vi_clz(mx), k_(1)); /* zero lanes: 31, harmless */
    lt_vi d[3], L = lt_vi_zero();
    for (int i = 0; i < 3; i++) {
        d[i] = lt_vi_sllv(c[i], s);
        L = lt_vi_add(L, lt_vi_mulshr(d[i], d[i], 32));
    }
    lt_vi k = lt_vi_eq(lt_vi_srl(L, 30), lt_vi_zero());
    lt_vi m = lt_vi_select(nz, lt_vi_select(k, lt_vi_sll(L, 2), L), k_(ONE30)); /* zero: a valid index */
    lt_vi r = rsqrt_nr(m);
    r = lt_vi_select(k, r, lt_vi_srl(lt_vi_add(r, k_(1)), 1));
    for (int i = 0; i < 3; i++) o[i] = lt_vi_mulshr(d[i], r, 31);
    return nz;
}

/* octa_ab: |d|_1 and its clz here (the background's caller has them from dir31) */
static void octa_ab(const lt_vi d[3], lt_vi *A, lt_vi *B)
{
    lt_vi L1 = lt_vi_add(lt_vi_add(lt_fx_v_absi(d[0]), lt_fx_v_absi(d[1])), lt_fx_v_absi(d[2]));
    lt_sifx_v_octa_ab(d, L1, lt_vi_clz(L1), -1, A, B);
}

/* sh_basis, sh9 */
static void sh_basis(lt_vi x, lt_vi y, lt_vi z, lt_vi p[8])
{
    p[0] = y, p[1] = z, p[2] = x;
    p[3] = mulshr30(x, y), p[4] = mulshr30(y, z), p[5] = mulshr30(z, z), p[6] = mulshr30(x, z);
    p[7] = lt_vi_sub(mulshr30(x, x), mulshr30(y, y));
}
static lt_vi sh9(const int32_t co[9], const lt_vi p[8])
{
    lt_vi s = k_(co[0] - co[6]);
    s = lt_vi_add(s, lt_vi_add(mulshr30(k_(co[1]), p[0]), mulshr30(k_(co[2]), p[1])));
    s = lt_vi_add(s, lt_vi_add(mulshr30(k_(co[3]), p[2]), mulshr30(k_(co[4]), p[3])));
    s = lt_vi_add(s, lt_vi_add(mulshr30(k_(co[5]), p[4]), mulshr30(k_(3 * co[6]), p[5])));
    s = lt_vi_add(s, lt_vi_add(mulshr30(k_(co[7]), p[6]), mulshr30(k_(co[8]), p[7])));
    return lt_vi_max(s, lt_vi_zero());
}

/* interp of pixels i .. i + LT_W - 1; lanes at or past k repeat pixel i (valid indices) */
static void interp(const int32_t *vert, const int32_t *tri, const int32_t *b, int i, int k, lt_vi a[6])
{
    lt_vi lane = lt_vi_iota();
    lt_vi p = lt_vi_add(lt_vi_select(lt_vi_lt(lane, k_(k - i)), lane, lt_vi_zero()), k_(i));
    lt_vi p2 = lt_vi_add(p, p), p3 = lt_vi_add(p2, p), six = k_(6);
    lt_vi i0 = lt_vi_mullo(lt_vi_gather(tri, p3), six), i1 = lt_vi_mullo(lt_vi_gather(tri + 1, p3), six);
    lt_vi i2 = lt_vi_mullo(lt_vi_gather(tri + 2, p3), six);
    lt_vi b1 = lt_vi_gather(b, p2), b2 = lt_vi_gather(b + 1, p2);
    for (int q = 0; q < 6; q++) {
        lt_vi v0 = lt_vi_gather(vert + q, i0), v1 = lt_vi_gather(vert + q, i1), v2 = lt_vi_gather(vert + q, i2);
        a[q] = lt_vi_add(v0, lt_vi_add(mulshr30(lt_vi_sub(v1, v0), b1), mulshr30(lt_vi_sub(v2, v0), b2)));
    }
}

/* geo_sh */
static void geo_sh(const lt_sifx_mat *mm, const lt_vi nn[3], int i, lt_sifx_geo *g)
{
    lt_vi p[8];
    sh_basis(nn[0], nn[1], nn[2], p);
    for (int lobe = 0; lobe < 2; lobe++) {
        if (!(mm->lobes & (lobe ? LT_SI_LOBE_D : LT_SI_LOBE_MS))) continue;
        for (int c = 0; c < 3; c++) lt_vi_storeu(g->e[lobe][c] + i, sh9(mm->sh[lobe][c], p));
    }
}

/* geo_one on LT_W pixels from i, stored whole (LT_SIFX_CHUNK is a multiple of LT_W) */
static void geo_vec(const lt_sifx_tables *t, const lt_sifx_mat *mm, const int32_t *vert, const int32_t *tri,
                    const int32_t *b, int i, int k, lt_sifx_geo *g)
{
    lt_vi a[6], v[3], nn[3], zero = lt_vi_zero();
    interp(vert, tri, b, i, k, a);
    lt_vi vv[3] = {lt_vi_sub(zero, a[0]), lt_vi_sub(zero, a[1]), lt_vi_sub(zero, a[2])};
    lt_vi vz = norm30(vv, v);
    v[2] = lt_vi_select(vz, v[2], k_(ONE30)); /* v[0], v[1] are 0 already where vz is off */
    lt_vi nz = norm30(a + 3, nn);
    for (int q = 0; q < 3; q++) nn[q] = lt_vi_select(nz, nn[q], v[q]);
    lt_vi d = lt_vi_add(mulshr30(nn[0], v[0]), lt_vi_add(mulshr30(nn[1], v[1]), mulshr30(nn[2], v[2])));
    lt_vi_storeu(g->cmu + i, lt_vi_mulshr(lt_fx_v_clamp(d, zero, k_(ONE30)), k_(t->mu_res - 1), 14));
    if (mm->lobes & LT_SI_LOBE_SS) {
        lt_vi R[3], oa, ob;
        for (int q = 0; q < 3; q++) R[q] = lt_vi_sub(lt_vi_mulshr(d, nn[q], 29), v[q]);
        if (mm->cen) { /* the centroid weight, as the scalar kernel */
            lt_vi x = lt_vi_mulshr(lt_fx_v_clamp(d, zero, k_(ONE30)), k_(LT_SI_CEN_N - 1), 14);
            lt_vi ci = lt_vi_min(lt_vi_srl(x, 16), k_(LT_SI_CEN_N - 2));
            lt_vi ca = lt_vi_gather(mm->cenw30, ci), cb = lt_vi_gather(mm->cenw30 + 1, ci);
            lt_vi w0 = lt_vi_add(ca, lt_vi_mulshr(lt_vi_sub(cb, ca), lt_vi_sub(x, lt_vi_sll(ci, 16)), 16));
            lt_vi w1 = lt_vi_sub(k_(ONE30), w0);
            for (int q = 0; q < 3; q++) R[q] = lt_vi_add(lt_vi_mulshr(R[q], w1, 30), lt_vi_mulshr(nn[q], w0, 30));
        } else if (mm->dom30) { /* the dominant direction, as the scalar kernel */
            const lt_vi w1 = k_(ONE30 - mm->dom30), w0 = k_(mm->dom30);
            for (int q = 0; q < 3; q++) R[q] = lt_vi_add(lt_vi_mulshr(R[q], w1, 30), lt_vi_mulshr(nn[q], w0, 30));
        }
        octa_ab(R, &oa, &ob);
        const int32_t n0 = t->lvl_n[mm->lvl[0]], n1 = t->lvl_n[mm->lvl[1]];
        lt_vi_storeu(g->x0 + i, texel_of(oa, n0));
        lt_vi_storeu(g->y0 + i, texel_of(ob, n0));
        lt_vi_storeu(g->x1 + i, texel_of(oa, n1));
        lt_vi_storeu(g->y1 + i, texel_of(ob, n1));
    }
    if ((mm->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) && t->diffuse == LT_SI_DIFFUSE_MAP) {
        lt_vi na, nb;
        octa_ab(nn, &na, &nb);
        lt_vi_storeu(g->xn + i, texel_of(na, t->dmap_n));
        lt_vi_storeu(g->yn + i, texel_of(nb, t->dmap_n));
    } else if (mm->lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) {
        geo_sh(mm, nn, i, g);
    }
}

void LT_SIMD_FN(lt_sifx_geo_n)(const lt_sifx_tables *t, int m, int k, const int32_t *vert, const int32_t *tri,
                               const int32_t *b, lt_sifx_geo *g)
{
    for (int i = 0; i < k; i += LT_W) geo_vec(t, &t->mat[m], vert, tri, b, i, k, g);
}
