/* render/tile.simd.c: the frame's per-tile helpers shared by every path, written once against
 * platform/simd.h and compiled per backend: the collection of a tile's covered pixels and the
 * perspective-correct interpolation of a run's world attributes (render/tile.h). */
#include <stddef.h>
#include <stdint.h>

#include "platform/simd.h"
#include "render/tile.h"

void LT_SIMD_FN(lt_tile_interp_k)(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2,
                                  const uint32_t *indices, const float *V, float *const out[6]);
int LT_SIMD_FN(lt_tile_collect_k)(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order,
                                  uint32_t *one);

/* Perspective-correct attributes of n pixels of one draw: slot i gets b0 v0 + b1 v1 + b2 v2 of
 * pixel pix[i] (the scalar reference's operation order, no fusing, so every backend gives the
 * same bits). Lanes past n are neither read nor written. */
void LT_SIMD_FN(lt_tile_interp_k)(int n, const int32_t *pix, const uint32_t *tri, const float *b1, const float *b2,
                                const uint32_t *indices, const float *V, float *const out[6])
{
    const lt_vi first = lt_vi_set1(pix[0]);
    const lt_vf one = lt_vf_set1(1.0f);
    const lt_vi six = lt_vi_set1(6);
    const int32_t *ix = (const int32_t *)indices;
    for (int i = 0; i < n; i += LT_W) {
        int left = n - i;
        lt_vi lane = lt_vi_lt(lt_vi_iota(), lt_vi_set1(left < LT_W ? left : LT_W));
        lt_vi p = lt_vi_select(lane, lt_vi_load_mask(pix + i, lane), first);
        lt_vi t = lt_vi_gather((const int32_t *)tri, p);
        lt_vf c1 = lt_vf_gather(b1, p), c2 = lt_vf_gather(b2, p);
        lt_vf c0 = lt_vf_sub(lt_vf_sub(one, c1), c2);
        lt_vi t3 = lt_vi_add(lt_vi_add(t, t), t);
        lt_vi o0 = lt_vi_mullo(lt_vi_gather(ix, t3), six);
        lt_vi o1 = lt_vi_mullo(lt_vi_gather(ix, lt_vi_add(t3, lt_vi_set1(1))), six);
        lt_vi o2 = lt_vi_mullo(lt_vi_gather(ix, lt_vi_add(t3, lt_vi_set1(2))), six);
        /* each vertex's six floats as two row gathers (words 0..3 and 2..5) */
        lt_vf v[3][6];
        const lt_vi o[3] = {o0, o1, o2};
        for (int j = 0; j < 3; j++) {
            lt_vi a[4], b[4];
            lt_vi_gather4((const int32_t *)V, o[j], a);
            lt_vi_gather4((const int32_t *)V, lt_vi_add(o[j], lt_vi_set1(2)), b);
            for (int k = 0; k < 4; k++) v[j][k] = lt_vi_as_vf(a[k]);
            v[j][4] = lt_vi_as_vf(b[2]);
            v[j][5] = lt_vi_as_vf(b[3]);
        }
        for (int k = 0; k < 6; k++) {
            lt_vf r = lt_vf_add(lt_vf_mul(c0, v[0][k]), lt_vf_mul(c1, v[1][k]));
            r = lt_vf_add(r, lt_vf_mul(c2, v[2][k]));
            if (left >= LT_W)
                lt_vf_storeu(out[k] + i, r);
            else
                lt_vf_store_mask(out[k] + i, lane, r);
        }
    }
}

/* The covered pixels of a rectangle in row order (pixel index y stride + x) into order; returns
 * how many. *one gets their draw when they all share one, else LT_RASTER_NONE (none covered:
 * LT_RASTER_NONE too, with 0 returned). */
int LT_SIMD_FN(lt_tile_collect_k)(const uint32_t *draw, int stride, int x0, int y0, int x1, int y1, int32_t *order,
                                uint32_t *one)
{
    const lt_vi none = lt_vi_set1((int32_t)0xffffffff);
    int nc = 0, mixed = 0;
    uint32_t d0 = 0xffffffffu;
    lt_vi vd0 = none;
    for (int y = y0; y < y1; y++) {
        const int32_t *drow = (const int32_t *)draw + (size_t)y * stride;
        int rowp = y * stride;
        for (int x = x0; x < x1; x += LT_W) {
            int left = x1 - x;
            lt_vi lane = lt_vi_lt(lt_vi_iota(), lt_vi_set1(left < LT_W ? left : LT_W));
            lt_vi d = lt_vi_load_mask(drow + x, lane);
            lt_vi cov = lt_vi_andnot(lt_vi_eq(d, none), lane);
            int mbits = lt_vi_movemask(cov);
            if (!mbits) continue;
            if (d0 == 0xffffffffu) {
                d0 = (uint32_t)drow[x + __builtin_ctz((unsigned)mbits)];
                vd0 = lt_vi_set1((int32_t)d0);
            }
            if (lt_vi_movemask(lt_vi_andnot(lt_vi_eq(d, vd0), cov))) mixed = 1;
            if (mbits == (1 << LT_W) - 1) {
                lt_vi_storeu(order + nc, lt_vi_add(lt_vi_iota(), lt_vi_set1(rowp + x)));
                nc += LT_W;
            } else {
                unsigned mb = (unsigned)mbits;
                while (mb) {
                    order[nc++] = rowp + x + __builtin_ctz(mb);
                    mb &= mb - 1;
                }
            }
        }
    }
    *one = mixed ? 0xffffffffu : d0;
    return nc;
}
