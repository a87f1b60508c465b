/* The frame renderer and the si paths: white furnace for every si path, finite output at every
 * material and environment extreme, "model only what a scene requires" (lobes, bytes),
 * determinism (same bytes twice, 1 vs 2 threads) and every SIMD backend against scalar.
 * Small frames (48 x 48) and small L maps, so each test stays well under a second natively. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "platform/threads.h"
#include "render/frame.h"
#include "render/tonemap.h"
#include "tables/env_image.h"

#define PI_D 3.14159265358979323846
#define W 48
#define H 48

/* Stated tolerances (docs/render.md): white furnace |L - 1| per channel. */
static double furnace_tol(lt_render_path p)
{
    switch (p) {
    case LT_PATH_SI_U8: return 6e-3;  /* three 8-bit slices, each within half a code (1/510) of its range */
    case LT_PATH_SI_F16: return 1e-3; /* three f16 slices, each within half an ulp at 1 (2.4e-4) */
    case LT_PATH_SI_U16: return 5e-5; /* three 16-bit slices (1/131070 each); f16 L of 1 is exact */
    default: return 1e-5;             /* f32: float rounding of the sums */
    }
}

typedef struct sphere {
    float *pos, *nrm;
    uint32_t *idx;
    uint32_t nv, nt;
} sphere;

static void sphere_make(sphere *s, int seg)
{
    int rows = seg / 2;
    s->nv = (uint32_t)((rows + 1) * (seg + 1));
    s->nt = (uint32_t)(2 * seg * rows);
    s->pos = malloc(sizeof(float) * 3 * s->nv);
    s->nrm = malloc(sizeof(float) * 3 * s->nv);
    s->idx = malloc(sizeof(uint32_t) * 3 * s->nt);
    for (int r = 0; r <= rows; r++)
        for (int c = 0; c <= seg; c++) {
            double th = PI_D * r / rows, ph = 2 * PI_D * c / seg;
            float *p = s->pos + 3 * (r * (seg + 1) + c);
            p[0] = (float)(sin(th) * sin(ph));
            p[1] = (float)cos(th);
            p[2] = (float)(sin(th) * cos(ph));
            memcpy(s->nrm + 3 * (r * (seg + 1) + c), p, 3 * sizeof(float));
        }
    uint32_t *t = s->idx;
    for (int r = 0; r < rows; r++)
        for (int c = 0; c < seg; c++) {
            uint32_t a = (uint32_t)(r * (seg + 1) + c), b = a + 1, d = a + (uint32_t)(seg + 1), e = d + 1;
            /* counter-clockwise seen from outside */
            *t++ = a, *t++ = d, *t++ = b;
            *t++ = b, *t++ = d, *t++ = e;
        }
}

static void sphere_free(sphere *s)
{
    free(s->pos);
    free(s->nrm);
    free(s->idx);
}

typedef struct fixture {
    sphere sp;
    lt_render_draw draws[2];
    lt_render_scene sc;
    lt_image env;
} fixture;

/* One or two spheres (materials 0 and 1) seen from (0, 0, 3.2); a second sphere grazes the view. */
static void fixture_make(fixture *f, const lt_material *mats, int nmat, float env_value)
{
    memset(f, 0, sizeof *f);
    sphere_make(&f->sp, 24);
    for (int i = 0; i < 2; i++) {
        lt_render_draw *d = &f->draws[i];
        d->raster.positions = f->sp.pos;
        d->raster.indices = f->sp.idx;
        d->raster.nv = f->sp.nv;
        d->raster.nt = f->sp.nt;
        d->raster.cull_back = 1;
        d->normals = f->sp.nrm;
        d->material = (uint32_t)(i < nmat ? i : 0);
        float s = i ? 0.6f : 1.0f;
        lt_raster_mat_translate_scale(d->raster.model, i ? 1.1f : -0.3f, i ? 0.9f : -0.2f, i ? -0.5f : 0.0f, s);
    }
    f->sc.draws = f->draws;
    f->sc.ndraws = nmat > 1 ? 2 : 1;
    f->sc.materials = mats;
    f->sc.nmaterials = nmat;
    float eye[3] = {0, 0, 3.2f}, at[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(f->sc.camera.raster.view, eye, at, up);
    lt_raster_mat_perspective(f->sc.camera.raster.proj, 50.0, 1.0, 0.1, 100.0);
    memcpy(f->sc.camera.eye, eye, sizeof eye);
    f->sc.camera.fov_deg = 50;
    assert_int_equal(lt_image_alloc(&f->env, 32, 16), 0);
    for (int i = 0; i < 32 * 16 * 3; i++) f->env.rgb[i] = env_value;
}

static void fixture_free(fixture *f)
{
    sphere_free(&f->sp);
    lt_image_free(&f->env);
}

static void build(lt_si_tables *t, const fixture *f, lt_render_path p, lt_pool *pool)
{
    lt_si_opts o = {.dfmt = lt_render_path_dfmt(p), .lfmt = (lt_lfmt)-1, .lspec_size = 16, .lspec_samples = 16, .pool = pool};
    char err[256];
    int rc = lt_si_build(t, &f->env, f->sc.materials, f->sc.nmaterials, &o, err, sizeof err);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
}

static lt_frame *render(const fixture *f, const lt_si_tables *t, lt_render_path p, lt_pool *pool)
{
    char err[256];
    lt_frame_config fc = {W, H, 32, pool ? lt_pool_threads(pool) : 1, LT_AOV_DRAW | LT_AOV_ID, LT_COLOR_F32, 0};
    lt_frame *fr = lt_frame_create(&fc, err, sizeof err);
    assert_non_null(fr);
    lt_path *pa = lt_path_prepare(&(lt_path_opts){.path = p, .si = t}, err, sizeof err);
    assert_non_null(pa);
    int rc = lt_frame_render(fr, &f->sc, pa, pool, err, sizeof err);
    lt_path_release(pa);
    if (rc) fprintf(stderr, "%s\n", err);
    assert_int_equal(rc, 0);
    return fr;
}

static void assert_finite(const lt_frame *fr)
{
    const float *px = lt_frame_rgba(fr);
    for (int i = 0; i < W * H * 4; i++) {
        if (!isfinite(px[i]) || px[i] < 0) fail_msg("pixel %d channel %d = %g", i / 4, i % 4, (double)px[i]);
    }
}

static void test_furnace(void **state)
{
    (void)state;
    /* rho = 1, g = 0: E_ss^F + F_ms (1 - E) + D0 = 1 exactly in the reduced model */
    lt_material m[2] = {{{1, 1, 1}, 0.5f, {0.04f, 0.04f, 0.04f}, {0, 0, 0}},
                        {{1, 1, 1}, 0.0f, {0.5f, 0.7f, 0.9f}, {0, 0, 0}}};
    fixture f;
    fixture_make(&f, m, 2, 1.0f);
    for (int p = LT_PATH_SI_F32; p <= LT_PATH_SI_U8; p++) {
        lt_si_tables t;
        build(&t, &f, (lt_render_path)p, NULL);
        lt_frame *fr = render(&f, &t, (lt_render_path)p, NULL);
        const float *px = lt_frame_rgba(fr);
        const uint32_t *dr = lt_frame_draw(fr);
        double worst = 0;
        int shaded = 0;
        for (int i = 0; i < W * H; i++) {
            for (int c = 0; c < 3; c++) {
                double e = fabs(px[4 * i + c] - 1.0);
                if (e > worst) worst = e;
            }
            shaded += dr[i] != LT_RASTER_NONE;
        }
        assert_true(shaded > W * H / 4);
        print_message("%s: white furnace max |L - 1| = %.3g\n", lt_render_path_name((lt_render_path)p), worst);
        if (worst > furnace_tol((lt_render_path)p))
            fail_msg("%s: white furnace off by %g (tolerance %g)", lt_render_path_name((lt_render_path)p), worst,
                     furnace_tol((lt_render_path)p));
        lt_frame_destroy(fr);
        lt_si_free(&t);
    }
    fixture_free(&f);
}

static void test_extremes_finite(void **state)
{
    (void)state;
    static const float ss[3] = {0.0f, 1e-6f, 1.0f};
    static const float rr[3] = {0.0f, 0.99f, 1.0f};
    lt_material m[36];
    int n = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int g = 0; g < 2; g++)
                for (int rho = 0; rho < 2; rho++)
                    m[n++] = (lt_material){{(float)rho, (float)rho, (float)rho}, ss[a], {rr[b], rr[b], rr[b]},
                                           {(float)g, (float)g, (float)g}};
    fixture f;
    fixture_make(&f, m, 2, 1.0f);
    /* an environment with the extreme values a sanitized map can hold */
    for (int i = 0; i < 32 * 16 * 3; i++) f.env.rgb[i] = (i % 7 == 0) ? 3.4e38f : (i % 5 == 0) ? 65504.0f : (i % 3 == 0) ? 0.0f : 1e-30f;
    /* one table set per path holds all 36 materials; the two spheres step through them in pairs */
    f.sc.nmaterials = n;
    for (int p = LT_PATH_SI_F32; p <= LT_PATH_SI_U8; p++) {
        lt_si_tables t;
        build(&t, &f, (lt_render_path)p, NULL);
        for (int k = 0; k < n; k += 2) {
            f.draws[0].material = (uint32_t)k;
            f.draws[1].material = (uint32_t)k + 1;
            lt_frame *fr = render(&f, &t, (lt_render_path)p, NULL);
            assert_finite(fr);
            lt_frame_destroy(fr);
        }
        lt_si_free(&t);
    }
    fixture_free(&f);
}

static void test_lobes_and_bytes(void **state)
{
    (void)state;
    /* a mirror metal with rho = 0: no diffuse lobe, no multiple scattering (s = 0) */
    lt_material metal = {{0, 0, 0}, 0.0f, {0.9f, 0.8f, 0.7f}, {0.5f, 0.5f, 0.5f}};
    lt_material rough = {{0.5f, 0.5f, 0.5f}, 0.5f, {0.04f, 0.04f, 0.04f}, {0, 0, 0}};
    fixture f;
    fixture_make(&f, &metal, 1, 1.0f);
    lt_si_tables a, b;
    build(&a, &f, LT_PATH_SI_U16, NULL);
    assert_int_equal(a.lobes, LT_SI_LOBE_SS);
    assert_int_equal(a.sh_bytes, 0);
    assert_int_equal(a.lspec.levels, 2); /* s = 0 lies on a level of the smallest level count */
    f.sc.materials = &rough;
    build(&b, &f, LT_PATH_SI_U16, NULL);
    assert_int_equal(b.lobes, LT_SI_LOBE_SS | LT_SI_LOBE_MS | LT_SI_LOBE_D);
    assert_int_equal(b.d_bytes, 3 * a.d_bytes);
    assert_int_equal(a.d_bytes, 3 * (LT_SI_MU_RES - 1) * 4);
    lt_si_free(&a);
    lt_si_free(&b);
    lt_material chart[2] = {rough, metal};
    chart[0].s = 1.0f / 6.0f;
    chart[1].s = 5.0f / 6.0f;
    assert_int_equal(lt_si_choose_levels(chart, 2), 7);
    fixture_free(&f);
}

static lt_material demo_mats[2] = {{{0.8f, 0.5f, 0.3f}, 0.35f, {0.04f, 0.04f, 0.04f}, {0, 0, 0}},
                                   {{0, 0, 0}, 0.2f, {0.955f, 0.638f, 0.538f}, {0.9f, 0.6f, 0.5f}}};

static void studio_like(lt_image *env)
{
    for (int y = 0; y < env->h; y++)
        for (int x = 0; x < env->w; x++)
            for (int c = 0; c < 3; c++)
                env->rgb[3 * (y * env->w + x) + c] = (y < env->h / 2 ? 1.5f : 0.3f) + (x == 5 && y == 4 ? 500.0f : 0.0f) + 0.1f * c;
}

static void test_determinism_threads(void **state)
{
    (void)state;
    fixture f;
    fixture_make(&f, demo_mats, 2, 1.0f);
    studio_like(&f.env);
    lt_pool *p1 = lt_pool_create(1), *p2 = lt_pool_create(2);
    assert_non_null(p1);
    assert_non_null(p2);
    for (int p = LT_PATH_SI_F32; p <= LT_PATH_SI_U8; p++) {
        lt_si_tables t1, t2;
        build(&t1, &f, (lt_render_path)p, p1);
        build(&t2, &f, (lt_render_path)p, p2);
        assert_int_equal(t1.d_bytes, t2.d_bytes);
        assert_memory_equal(t1.d, t2.d, t1.d_bytes);
        assert_memory_equal(t1.lspec.data, t2.lspec.data, t1.lspec.bytes);
        lt_frame *a = render(&f, &t1, (lt_render_path)p, p1);
        lt_frame *b = render(&f, &t2, (lt_render_path)p, p2);
        lt_frame *c = render(&f, &t2, (lt_render_path)p, p2);
        assert_memory_equal(lt_frame_rgba(a), lt_frame_rgba(b), W * H * 4 * sizeof(float));
        assert_memory_equal(lt_frame_rgba(b), lt_frame_rgba(c), W * H * 4 * sizeof(float));
        lt_frame_destroy(a);
        lt_frame_destroy(b);
        lt_frame_destroy(c);
        lt_si_free(&t1);
        lt_si_free(&t2);
    }
    lt_pool_destroy(p1);
    lt_pool_destroy(p2);
    fixture_free(&f);
}

/* Backends: the integer raster is identical (same draw/tri per pixel); the float si kernels agree
 * with scalar within 2e-5 relative (measured 3e-6) (+ 1e-6 absolute): FMA contraction and the rcp/rsqrt
 * estimates (2^-22) are the only differences. */
#define BACKEND_REL 2e-5

static void test_backends(void **state)
{
    (void)state;
    fixture f;
    fixture_make(&f, demo_mats, 2, 1.0f);
    studio_like(&f.env);
    lt_simd_backend saved = lt_simd_active();
    for (int p = LT_PATH_SI_F32; p <= LT_PATH_SI_U8; p++) {
        lt_si_tables t;
        build(&t, &f, (lt_render_path)p, NULL);
        lt_simd_set(LT_SIMD_SCALAR);
        lt_frame *ref = render(&f, &t, (lt_render_path)p, NULL);
        for (int b = 1; b < LT_SIMD_COUNT; b++) {
            if (!lt_simd_available((lt_simd_backend)b)) continue;
            lt_simd_set((lt_simd_backend)b);
            lt_frame *fr = render(&f, &t, (lt_render_path)p, NULL);
            assert_memory_equal(lt_frame_draw(ref), lt_frame_draw(fr), W * H * sizeof(uint32_t));
            assert_memory_equal(lt_frame_id(ref), lt_frame_id(fr), W * H * sizeof(uint32_t));
            const float *x = lt_frame_rgba(ref), *y = lt_frame_rgba(fr);
            double worst = 0;
            for (int i = 0; i < W * H * 4; i++) {
                double e = fabs((double)x[i] - y[i]) / (fabs(x[i]) + 1e-2);
                if (e > worst) worst = e;
            }
            print_message("%s %s vs scalar: max relative difference %.3g\n", lt_render_path_name((lt_render_path)p),
                          lt_simd_name((lt_simd_backend)b), worst);
            if (worst > BACKEND_REL)
                fail_msg("%s on %s differs from scalar by %g relative", lt_render_path_name((lt_render_path)p),
                         lt_simd_name((lt_simd_backend)b), worst);
            lt_frame_destroy(fr);
        }
        lt_frame_destroy(ref);
        lt_si_free(&t);
    }
    lt_simd_set(saved);
    fixture_free(&f);
}

static void test_bad_input(void **state)
{
    (void)state;
    fixture f;
    fixture_make(&f, demo_mats, 2, 1.0f);
    lt_si_tables t;
    build(&t, &f, LT_PATH_SI_F32, NULL);
    char err[256];
    lt_frame_config fc = {W, H, 32, 1, LT_AOV_DEPTH | LT_AOV_NORMAL | LT_AOV_OVERDRAW | LT_AOV_DRAW, LT_COLOR_F32, 0};
    lt_frame *fr = lt_frame_create(&fc, err, sizeof err);
    assert_non_null(fr);
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_F32, .si = &t}, err, sizeof err);
    assert_non_null(sh);
    /* tables lent in another D format than the path's are refused, with why */
    assert_null(lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_U16, .si = &t}, err, sizeof err));
    assert_non_null(strstr(err, "D format"));
    f.draws[1].material = 7;
    assert_int_equal(lt_frame_render(fr, &f.sc, sh, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "material"));
    f.draws[1].material = 1;
    assert_int_equal(lt_frame_render(fr, &f.sc, NULL, NULL, err, sizeof err), -1);
    /* a path prepared for fewer materials than the scene has */
    f.sc.nmaterials = t.nmat + 1;
    assert_int_equal(lt_frame_render(fr, &f.sc, sh, NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "materials"));
    f.sc.nmaterials = t.nmat;
    assert_int_equal(lt_frame_render(fr, &f.sc, sh, NULL, err, sizeof err), 0);
    lt_path_release(sh);
    /* AOVs: depth in [0, 1] with 1 on the background; unit normals on covered pixels */
    const float *d = lt_frame_depth(fr), *n = lt_frame_normal(fr);
    const uint32_t *dr = lt_frame_draw(fr), *od = lt_frame_overdraw(fr);
    assert_non_null(od);
    for (int i = 0; i < W * H; i++) {
        assert_true(d[i] >= 0 && d[i] <= 1);
        if (dr[i] == LT_RASTER_NONE) {
            assert_true(d[i] == 1.0f);
        } else {
            double l = sqrt(n[3 * i] * n[3 * i] + n[3 * i + 1] * n[3 * i + 1] + n[3 * i + 2] * n[3 * i + 2]);
            assert_true(fabs(l - 1) < 1e-4);
            assert_true(od[i] >= 1);
        }
    }
    lt_frame_destroy(fr);
    lt_si_free(&t);
    fixture_free(&f);
}

/* lt_si_rebuild_d: at the build's own resolution it reproduces the build's slices to the bit; at
 * another it keeps the layout (slice ends are the same mu = 0 and mu = 1 samples). */
static void test_rebuild_d(void **state)
{
    (void)state;
    fixture f;
    fixture_make(&f, demo_mats, 2, 1.0f);
    static const lt_render_path paths[] = {LT_PATH_SI_F32, LT_PATH_SI_U16, LT_PATH_SI_U8};
    for (int p = 0; p < 3; p++) {
        lt_si_tables base, same, low;
        char err[256];
        build(&base, &f, paths[p], NULL);
        assert_int_equal(lt_si_rebuild_d(&same, &base, f.sc.materials, LT_SI_MU_RES, NULL, err, sizeof err), 0);
        assert_int_equal(same.d_bytes, base.d_bytes);
        assert_memory_equal(same.d, base.d, base.d_bytes);
        assert_memory_equal(same.mat, base.mat, (size_t)base.nmat * sizeof *base.mat);
        assert_int_equal(lt_si_rebuild_d(&low, &base, f.sc.materials, 8, NULL, err, sizeof err), 0);
        assert_int_equal(low.mu_res, 8);
        if (paths[p] == LT_PATH_SI_F32) {
            assert_int_equal(low.d_bytes * (LT_SI_MU_RES), base.d_bytes * 8);
            const float *a = base.d, *b = low.d;
            size_t na = base.d_bytes / 4 / LT_SI_MU_RES;
            for (size_t q = 0; q < na; q++) {
                assert_true(a[q * LT_SI_MU_RES] == b[q * 8]);
                assert_true(a[q * LT_SI_MU_RES + LT_SI_MU_RES - 1] == b[q * 8 + 7]);
            }
        } else {
            assert_int_equal(low.d_bytes * (LT_SI_MU_RES - 1), base.d_bytes * 7);
        }
        assert_int_equal(lt_si_rebuild_d(&low, &base, f.sc.materials, 1, NULL, err, sizeof err), -1);
        lt_si_free_d(&same);
        lt_si_free_d(&low);
        lt_si_free(&base);
    }
    fixture_free(&f);
}

/* The frame's memory is counted before anything is allocated, and a frame over the cap is refused
 * with why (a 16384^2 frame with every AOV needs 11 GB). The visibility buffer is per tile: only
 * the colour and the AOVs asked for are frame-sized. */
static void test_frame_memory_cap(void **state)
{
    (void)state;
    lt_frame_config a = {1280, 720, 0, 1, 0, LT_COLOR_F32, 0};
    assert_true(lt_frame_bytes(&a) == (size_t)1280 * 720 * 16);
    lt_frame_config none = {1280, 720, 0, 1, 0, LT_COLOR_NONE, 0};
    assert_true(lt_frame_bytes(&none) == 0);
    lt_frame_config b = {1280, 720, 0, 1, LT_AOV_DEPTH | LT_AOV_NORMAL | LT_AOV_OVERDRAW, LT_COLOR_F32, 0};
    assert_true(lt_frame_bytes(&b) == (size_t)1280 * 720 * 36);
    const int all = LT_AOV_DEPTH | LT_AOV_NORMAL | LT_AOV_OVERDRAW | LT_AOV_ID | LT_AOV_DRAW;
    lt_frame_config c = {1280, 720, 0, 1, all, LT_COLOR_F32, 0};
    assert_true(lt_frame_bytes(&c) == (size_t)1280 * 720 * 44);
    char err[256] = "";
    lt_frame_config big = {16384, 16384, 0, 1, all, LT_COLOR_F32, 0};
    assert_true(lt_frame_bytes(&big) > LT_FRAME_MAX_BYTES);
    assert_null(lt_frame_create(&big, err, sizeof err));
    assert_non_null(strstr(err, "cap"));
    lt_frame *f = lt_frame_create(&a, err, sizeof err);
    assert_non_null(f);
    lt_frame_destroy(f);
}

/* The visibility buffer lives in the tile: every output the frame writes from it (colour, the
 * display buffer, every AOV) is the same for tile sizes 32 (four tiles, three of them partial at
 * 48 x 48) and 64 (one), for 1 and 2 threads, and the id and draw AOVs equal the raster's own
 * frame-sized visibility buffer. A frame without a colour buffer writes the same display buffer,
 * which is the tone map of the float colour pixel by pixel (lt_tonemap_to_srgb8, in double). */
static void test_tile_local_outputs(void **state)
{
    (void)state;
    fixture f;
    fixture_make(&f, demo_mats, 2, 1.0f);
    lt_si_tables t;
    build(&t, &f, LT_PATH_SI_F32, NULL);
    char err[256];
    const int all = LT_AOV_DEPTH | LT_AOV_NORMAL | LT_AOV_OVERDRAW | LT_AOV_ID | LT_AOV_DRAW;
    lt_path *pa = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_F32, .si = &t}, err, sizeof err);
    assert_non_null(pa);
    lt_pool *pool = lt_pool_create(2);
    assert_non_null(pool);
    lt_frame *fr[3];
    const lt_frame_config cf[3] = {{W, H, 32, 2, all, LT_COLOR_F32, 0}, {W, H, 64, 2, all, LT_COLOR_F32, 0},
                                   {W, H, 32, 2, 0, LT_COLOR_NONE, 0}};
    for (int i = 0; i < 3; i++) {
        fr[i] = lt_frame_create(&cf[i], err, sizeof err);
        assert_non_null(fr[i]);
        assert_int_equal(lt_frame_set_display(fr[i], 0.0, err, sizeof err), 0);
        assert_int_equal(lt_frame_render(fr[i], &f.sc, pa, i == 1 ? NULL : pool, err, sizeof err), 0);
    }
    const size_t n = (size_t)W * H;
    assert_memory_equal(lt_frame_rgba(fr[0]), lt_frame_rgba(fr[1]), n * 4 * sizeof(float));
    assert_memory_equal(lt_frame_depth(fr[0]), lt_frame_depth(fr[1]), n * sizeof(float));
    assert_memory_equal(lt_frame_normal(fr[0]), lt_frame_normal(fr[1]), n * 3 * sizeof(float));
    assert_memory_equal(lt_frame_id(fr[0]), lt_frame_id(fr[1]), n * sizeof(uint32_t));
    assert_memory_equal(lt_frame_draw(fr[0]), lt_frame_draw(fr[1]), n * sizeof(uint32_t));
    assert_memory_equal(lt_frame_overdraw(fr[0]), lt_frame_overdraw(fr[1]), n * sizeof(uint32_t));
    assert_memory_equal(lt_frame_srgb8(fr[0]), lt_frame_srgb8(fr[1]), n * 4);
    assert_memory_equal(lt_frame_srgb8(fr[0]), lt_frame_srgb8(fr[2]), n * 4);
    assert_null(lt_frame_rgba(fr[2]));
    assert_null(lt_frame_draw(fr[2]));
    const float *px = lt_frame_rgba(fr[0]);
    const uint8_t *d8 = lt_frame_srgb8(fr[0]);
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 4; c++) {
            uint8_t want = c == 3 ? 255 : lt_tonemap_to_srgb8(px[4 * i + c], 0.0);
            if (d8[4 * i + c] != want) fail_msg("pixel %zu channel %d: display %u, tone map %u", i, c, d8[4 * i + c], want);
        }
    /* against the raster alone, into its frame-sized buffer */
    lt_raster *r = lt_raster_create(&(lt_raster_config){W, H, 32, 1, 0, 0, 0}, err, sizeof err);
    assert_non_null(r);
    lt_raster_draw rd[2] = {f.draws[0].raster, f.draws[1].raster};
    assert_int_equal(lt_raster_setup(r, &f.sc.camera.raster, rd, f.sc.ndraws, NULL), 0);
    lt_raster_run(r, NULL);
    const lt_raster_vis *v = lt_raster_vis_get(r);
    assert_memory_equal(v->tri, lt_frame_id(fr[0]), n * sizeof(uint32_t));
    assert_memory_equal(v->draw, lt_frame_draw(fr[0]), n * sizeof(uint32_t));
    int covered = 0;
    for (size_t i = 0; i < n; i++) covered += v->draw[i] != LT_RASTER_NONE;
    assert_true(covered > W * H / 4 && covered < W * H);
    lt_raster_destroy(r);
    for (int i = 0; i < 3; i++) lt_frame_destroy(fr[i]);
    lt_pool_destroy(pool);
    lt_path_release(pa);
    lt_si_free(&t);
    fixture_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_furnace),         cmocka_unit_test(test_extremes_finite),
        cmocka_unit_test(test_lobes_and_bytes), cmocka_unit_test(test_determinism_threads),
        cmocka_unit_test(test_tile_local_outputs),
        cmocka_unit_test(test_backends),        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_frame_memory_cap),
        cmocka_unit_test(test_rebuild_d),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
