/* render/si_shade_tmp.h: the si kernel's chunk and run loop as one template, included by
 * si_shade.simd.c once per material class (render/si_class.c) with the class's features
 * #defined, the way Mesa's llvmpipe specialises lp_rast_tri_tmp.h: one body, no copies.
 *
 * A feature is either a constant, and then the compiler drops every lookup and branch the
 * class does not need, or an expression of the material (mm) or tables (t), which is what the
 * general kernel passes: it is the same body with every feature read at run time, so a class
 * and the general kernel on that class's material run the same arithmetic in the same order
 * (bit-identical, every format; tests/core/test_si_class.c).
 *
 * Parameters (#undef'd at the end):
 *   SIK_NAME   suffix of the generated names
 *   SIK_BITS   the class's features, LT_SIK_* of render/si.h (left undefined: the general kernel):
 *     MIRROR   s = 0: no MS lobe, one L_spec level read along R from the equirect source; else
 *              L_ms, two lobes' worth of maps, L_spec along the centroid from the octahedral map
 *     D        the diffuse lobe is present
 *     GREY     the SS and MS slices are the same in R, G and B (checked by si_class.c), so one
 *              fetch each serves the three channels
 *   a class without MIRROR reads L_spec the default way: along the centroid, at the lobe's width,
 *   by two taps (LT_SI_LW_TAPS, si_lobe_width.c)
 * From them, the features the body tests (each a constant, or the general kernel's run-time
 * expression): LOBES (LT_SI_LOBE_*), GREY, TWO (the material's two fixed levels lerped), EQUI
 * (level 0 from the source), CEN (L_spec along the centroid), DOM (else along mix(R, n, mm->dom)),
 * LW (the level per pixel from the lobe's width: LT_SI_LW_WIDTH one lookup, LT_SI_LW_TAPS two),
 * MAP (L_ms / L_d from the maps, else SH9).
 * Generates chunk_<NAME> (one chunk of LT_W pixels), shade_rgba_<D>_<L>_<NAME> for the (D format,
 * L format class) pairs (the general kernel: all twelve; a class: the paths' own four), and the
 * table row_<NAME>[4][3] of them (a class's other pairs: the general kernel's). */
#ifndef SIK_BITS /* (LT_SIK_* are enum constants: #if would read them as 0) */
#define SIK_LOBES (mm->lobes)
#define SIK_GREY 0
#define SIK_TWO (mm->lvl_t > 0)
#define SIK_EQUI (mm->equi)
#define SIK_CEN (mm->cen)
#define SIK_DOM (mm->dom > 0)
#define SIK_LW (mm->lw)
#define SIK_MAP (t->diffuse == LT_SI_DIFFUSE_MAP)
#else
#define SIK_MIRROR ((SIK_BITS & LT_SIK_MIRROR) != 0)
#define SIK_LOBES (LT_SI_LOBE_SS | (SIK_MIRROR ? 0 : LT_SI_LOBE_MS) | ((SIK_BITS & LT_SIK_D) ? LT_SI_LOBE_D : 0))
#define SIK_GREY ((SIK_BITS & LT_SIK_GREY) != 0)
#define SIK_TWO 0
#define SIK_EQUI SIK_MIRROR
#define SIK_CEN (!SIK_MIRROR)
#define SIK_DOM 0
#define SIK_LW (SIK_MIRROR ? 0 : LT_SI_LW_TAPS)
#define SIK_MAP 1
#endif
#define SIK_CAT_(a, b) a##b
#define SIK_CAT(a, b) SIK_CAT_(a, b)
#define SIK_FN(x) SIK_CAT(x, SIK_NAME)

/* One chunk of LT_W pixels of material mm from SoA slots [i, i + LT_W).
 * always inlined: as a call it re-made every broadcast per chunk (measured 2.6 % more instructions) */
static inline __attribute__((always_inline)) rgb_v SIK_FN(chunk_)(const lt_si_tables *t, const int df, const int lf,
                                                                 const lt_si_mat *mm, const float *const p[3],
                                                                 const float *const nrm[3], const float eye[3], int i)
{
    const int lobes = SIK_LOBES;
    const int N = t->mu_res;
    /* present-slot index of each lobe's first channel */
    int slot_ss = 0, slot_ms = (lobes & LT_SI_LOBE_SS) ? 3 : 0;
    int slot_d = slot_ms + ((lobes & LT_SI_LOBE_MS) ? 3 : 0);
    const lt_vf ex = lt_vf_set1(eye[0]), ey = lt_vf_set1(eye[1]), ez = lt_vf_set1(eye[2]);
    const lt_vf zero = lt_vf_zero(), one = lt_vf_set1(1.0f);
    lt_vf vx = lt_vf_sub(ex, lt_vf_loadu(p[0] + i));
    lt_vf vy = lt_vf_sub(ey, lt_vf_loadu(p[1] + i));
    lt_vf vz = lt_vf_sub(ez, lt_vf_loadu(p[2] + i));
    normalize_or(&vx, &vy, &vz, zero, zero, one);
    lt_vf nx = lt_vf_loadu(nrm[0] + i), ny = lt_vf_loadu(nrm[1] + i), nz = lt_vf_loadu(nrm[2] + i);
    normalize_or(&nx, &ny, &nz, vx, vy, vz);
    lt_vf d = lt_vf_fma(nx, vx, lt_vf_fma(ny, vy, lt_vf_mul(nz, vz)));
    lt_vf mu = lt_vf_clamp(d, zero, one);
    /* mu slice coordinate */
    lt_vf x = lt_vf_mul(mu, lt_vf_set1((float)(N - 1)));
    lt_vf xf = lt_vf_min(lt_vf_floor(x), lt_vf_set1((float)(N - 2)));
    lt_vi xi = lt_vf_to_vi(xf);
    lt_vf fr = lt_vf_sub(x, xf);
    lt_vf acc_r = zero, acc_g = zero, acc_b = zero;
    if (lobes & LT_SI_LOBE_SS) {
        lt_vf d2 = lt_vf_add(d, d);
        lt_vf rx = lt_vf_sub(lt_vf_mul(d2, nx), vx), ry = lt_vf_sub(lt_vf_mul(d2, ny), vy);
        lt_vf rz = lt_vf_sub(lt_vf_mul(d2, nz), vz);
        lt_vi ci = lt_vi_set1(0); /* the node below mu in the per-material mu tables, and the weight above */
        lt_vf cw = zero;
        if (SIK_CEN) { /* the centroid direction: w(mu) from the material's table */
            const float cn = (float)(LT_SI_CEN_N - 1);
            lt_vf cx = lt_vf_mul(mu, lt_vf_set1(cn));
            lt_vf cf = lt_vf_min(lt_vf_floor(cx), lt_vf_set1(cn - 1.0f));
            ci = lt_vf_to_vi(cf);
            cw = lt_vf_sub(cx, cf);
            lt_vf w = lt_vf_lerp(lt_vf_gather(mm->cenw, ci), lt_vf_gather(mm->cenw, lt_vi_add(ci, lt_vi_set1(1))), cw);
            rx = lt_vf_lerp(rx, nx, w), ry = lt_vf_lerp(ry, ny, w), rz = lt_vf_lerp(rz, nz, w);
        } else if (SIK_DOM) { /* the dominant direction (render/si.h); octa() is scale-invariant */
            lt_vf f = lt_vf_set1(mm->dom);
            rx = lt_vf_lerp(rx, nx, f), ry = lt_vf_lerp(ry, ny, f), rz = lt_vf_lerp(rz, nz, f);
        }
        rgb_v L;
        if (SIK_LW) {
            L = lw_lookup(&t->lspec, lf, mm, SIK_LW, nx, ny, nz, rx, ry, rz, ci, cw);
        } else {
            lt_vf u, v;
            octa(rx, ry, rz, &u, &v);
            L = SIK_EQUI ? equi_bilinear(&t->lspec, lf, rx, ry, rz)
                         : bilinear(&t->lspec, lf, mm->lvl_off[0], mm->lvl_n[0], u, v);
            if (SIK_TWO) {
                const lt_vf lvt = lt_vf_set1(mm->lvl_t);
                rgb_v L1 = bilinear(&t->lspec, lf, mm->lvl_off[1], mm->lvl_n[1], u, v);
                L.r = lt_vf_lerp(L.r, L1.r, lvt);
                L.g = lt_vf_lerp(L.g, L1.g, lvt);
                L.b = lt_vf_lerp(L.b, L1.b, lvt);
            }
        }
        lt_vf e_r = dfetch(t, df, mm, slot_ss + 0, 0, xi, fr);
        lt_vf e_g = SIK_GREY ? e_r : dfetch(t, df, mm, slot_ss + 1, 1, xi, fr);
        lt_vf e_b = SIK_GREY ? e_r : dfetch(t, df, mm, slot_ss + 2, 2, xi, fr);
        acc_r = lt_vf_mul(L.r, e_r);
        acc_g = lt_vf_mul(L.g, e_g);
        acc_b = lt_vf_mul(L.b, e_b);
    }
    lt_vf ms_r = zero, ms_g = zero, ms_b = zero;
    if (lobes & LT_SI_LOBE_MS) {
        ms_r = dfetch(t, df, mm, slot_ms + 0, 3, xi, fr);
        ms_g = SIK_GREY ? ms_r : dfetch(t, df, mm, slot_ms + 1, 4, xi, fr);
        ms_b = SIK_GREY ? ms_r : dfetch(t, df, mm, slot_ms + 2, 5, xi, fr);
    }
    if ((lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) && SIK_MAP) {
        /* the material's own L_ms / L_d maps at n (si_diffuse.c), in L_spec's format */
        lt_vf u, v;
        octa(nx, ny, nz, &u, &v);
        if (lobes & LT_SI_LOBE_MS) {
            rgb_v L = bilinear(&t->ldiff, lf, mm->dmap_off[0], t->ldiff_n, u, v);
            acc_r = lt_vf_fma(L.r, ms_r, acc_r);
            acc_g = lt_vf_fma(L.g, ms_g, acc_g);
            acc_b = lt_vf_fma(L.b, ms_b, acc_b);
        }
        if (lobes & LT_SI_LOBE_D) {
            rgb_v L = bilinear(&t->ldiff, lf, mm->dmap_off[1], t->ldiff_n, u, v);
            acc_r = lt_vf_fma(L.r, dfetch(t, df, mm, slot_d + 0, 6, xi, fr), acc_r);
            acc_g = lt_vf_fma(L.g, dfetch(t, df, mm, slot_d + 1, 7, xi, fr), acc_g);
            acc_b = lt_vf_fma(L.b, dfetch(t, df, mm, slot_d + 2, 8, xi, fr), acc_b);
        }
    } else if (lobes & (LT_SI_LOBE_MS | LT_SI_LOBE_D)) {
        lt_vf b[9];
        b[0] = lt_vf_set1(0.28209479177387814f);
        lt_vf k1 = lt_vf_set1(0.48860251190291992f), k2 = lt_vf_set1(1.0925484305920792f);
        b[1] = lt_vf_mul(k1, ny);
        b[2] = lt_vf_mul(k1, nz);
        b[3] = lt_vf_mul(k1, nx);
        b[4] = lt_vf_mul(k2, lt_vf_mul(nx, ny));
        b[5] = lt_vf_mul(k2, lt_vf_mul(ny, nz));
        b[6] = lt_vf_mul(lt_vf_set1(0.31539156525252005f),
                         lt_vf_sub(lt_vf_mul(lt_vf_set1(3.0f), lt_vf_mul(nz, nz)), one));
        b[7] = lt_vf_mul(k2, lt_vf_mul(nx, nz));
        b[8] = lt_vf_mul(lt_vf_set1(0.54627421529603959f), lt_vf_sub(lt_vf_mul(nx, nx), lt_vf_mul(ny, ny)));
        if (lobes & LT_SI_LOBE_MS) {
            acc_r = lt_vf_fma(sh_dot(mm->sh[0][0], b), ms_r, acc_r);
            acc_g = lt_vf_fma(sh_dot(mm->sh[0][1], b), ms_g, acc_g);
            acc_b = lt_vf_fma(sh_dot(mm->sh[0][2], b), ms_b, acc_b);
        }
        if (lobes & LT_SI_LOBE_D) {
            acc_r = lt_vf_fma(sh_dot(mm->sh[1][0], b), dfetch(t, df, mm, slot_d + 0, 6, xi, fr), acc_r);
            acc_g = lt_vf_fma(sh_dot(mm->sh[1][1], b), dfetch(t, df, mm, slot_d + 1, 7, xi, fr), acc_g);
            acc_b = lt_vf_fma(sh_dot(mm->sh[1][2], b), dfetch(t, df, mm, slot_d + 2, 8, xi, fr), acc_b);
        }
    }
    rgb_v o = {finite_pos(acc_r), finite_pos(acc_g), finite_pos(acc_b)};
    return o;
}

/* The run loop of one (D format, L format class) pair */
#define SIK_LOOP(DF, LF, sfx)                                                                                   \
    static void SIK_FN(SIK_CAT(shade_rgba_##sfx, _))(const lt_si_tables *t, int m, int n, const float *const p[3], \
                                                    const float *const nrm[3], const float eye[3], const int32_t *pix, \
                                                    float *rgba)                                               \
    {                                                                                                          \
        const lt_si_mat *mm = &t->mat[m];                                                                      \
        for (int i = 0; i < n; i += LT_W) {                                                                    \
            rgb_v c = SIK_FN(chunk_)(t, DF, LF, mm, p, nrm, eye, i);                                           \
            store_rgba_scatter(rgba, pix + i, n - i < LT_W ? n - i : LT_W, c);                                 \
        }                                                                                                      \
    }
#define SIK_LOOP_L(DF, dn)                                                                                       \
    SIK_LOOP(DF, LT_LFMT_F32, dn##_lf32)                                                                       \
    SIK_LOOP(DF, LT_LFMT_F16, dn##_lf16)                                                                       \
    SIK_LOOP(DF, LT_LFMT_RGB9E5, dn##_le5)
#ifndef SIK_BITS
SIK_LOOP_L(LT_TAB_F32, f32)
SIK_LOOP_L(LT_TAB_F16, f16)
SIK_LOOP_L(LT_TAB_U16, u16)
SIK_LOOP_L(LT_TAB_U8, u8)
#define SIK_ROW_L(dn) {SIK_FN(shade_rgba_##dn##_lf32_), SIK_FN(shade_rgba_##dn##_lf16_), SIK_FN(shade_rgba_##dn##_le5_)}
static const shade_rgba_fn SIK_FN(row_)[4][3] = {SIK_ROW_L(f32), SIK_ROW_L(f16), SIK_ROW_L(u16), SIK_ROW_L(u8)};
#else
/* A class is instantiated for each path's own L format only (si-f32: f32, si-f16 and si-u16: f16,
 * si-u8: RGB9E5; lt_si_default_lfmt); a --lformat other than the path's takes the general kernel
 * (compile time and code size: 12 x 4 loops instead of 12 x 12). */
SIK_LOOP(LT_TAB_F32, LT_LFMT_F32, f32_lf32)
SIK_LOOP(LT_TAB_F16, LT_LFMT_F16, f16_lf16)
SIK_LOOP(LT_TAB_U16, LT_LFMT_F16, u16_lf16)
SIK_LOOP(LT_TAB_U8, LT_LFMT_RGB9E5, u8_le5)
static const shade_rgba_fn SIK_FN(row_)[4][3] = {
    {SIK_FN(shade_rgba_f32_lf32_), shade_rgba_f32_lf16_general, shade_rgba_f32_le5_general},
    {shade_rgba_f16_lf32_general, SIK_FN(shade_rgba_f16_lf16_), shade_rgba_f16_le5_general},
    {shade_rgba_u16_lf32_general, SIK_FN(shade_rgba_u16_lf16_), shade_rgba_u16_le5_general},
    {shade_rgba_u8_lf32_general, shade_rgba_u8_lf16_general, SIK_FN(shade_rgba_u8_le5_)}};
#endif

#undef SIK_ROW_L
#undef SIK_LOOP_L
#undef SIK_LOOP
#undef SIK_FN
#undef SIK_CAT
#undef SIK_CAT_
#undef SIK_NAME
#undef SIK_BITS
#undef SIK_MIRROR
#undef SIK_LOBES
#undef SIK_GREY
#undef SIK_TWO
#undef SIK_EQUI
#undef SIK_CEN
#undef SIK_DOM
#undef SIK_LW
#undef SIK_MAP
