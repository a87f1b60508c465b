/* The model (shading/) and the table layer (tables/): closed forms, the mirror, the Fresnel
 * identities, reciprocity, F_avg by an independent quadrature, every extreme finite, and the
 * tables: quantization <= 0.5 LSB, half conversion, the sampler, small bakes against direct
 * quadrature, determinism across thread counts, slices, and the file format (round trip and
 * every corruption named). Heavier checks (f(g), furnace, full bakes) are in tests/host. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "platform/threads.h"
#include "shading/model.h"
#include "tables/lut.h"
#include "tables/lut_bake.h"
#include "tables/lut_file.h"

#define PI 3.14159265358979323846

static void test_closed_forms_alpha1(void **state)
{
    (void)state;
    static const double mus[] = {1e-7, 1e-3, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
    for (size_t i = 0; i < sizeof mus / sizeof *mus; i++) {
        double mu = mus[i], exact = 1.0 - mu * log(1.0 + 1.0 / mu);
        assert_true(fabs(lt_model_E(mu, 1.0) - exact) < 1e-7);
    }
    assert_true(fabs(lt_model_E(0.0, 1.0) - 1.0) < 1e-12);
    assert_true(fabs(lt_model_E(1.0, 1.0) - (1.0 - log(2.0))) < 1e-12); /* 0.306853 */
    assert_true(fabs(lt_model_Eavg(1.0) - 4.0 / 3.0 * (1.0 - log(2.0))) < 1e-9);
}

static void test_mirror_exact(void **state)
{
    (void)state;
    static const double mus[] = {0.0, 1e-7, 0.3, 1.0};
    for (size_t i = 0; i < 4; i++) {
        double mu = mus[i];
        assert_true(lt_model_E(mu, 0.0) == 1.0);
        assert_true(lt_model_Ess(mu, 0.0, 0.5, 0.7) == lt_fresnel_F(0.5, 0.7, mu));
        assert_true(lt_model_Espec_ex(mu, 0.0, 0.5, 0.7, 1.0) == lt_fresnel_F(0.5, 0.7, mu));
    }
    assert_true(lt_model_Eavg(0.0) == 1.0);
    assert_true(lt_model_Fms_ex(0.3, 1.0) == 0.3 * 0.3);
    /* near-mirror is continuous with the mirror */
    assert_true(fabs(lt_model_E(0.5, 1e-6) - 1.0) < 1e-10);
    assert_true(fabs(lt_model_Ess(0.5, 1e-6, 0.04, 0.0) - lt_fresnel_F(0.04, 0.0, 0.5)) < 1e-9);
}

static void test_fresnel_identities(void **state)
{
    (void)state;
    static const double rs[] = {0.0, 0.02, 0.04, 0.3, 0.5, 0.8, 0.95, LT_R_MAX};
    for (size_t i = 0; i < sizeof rs / sizeof *rs; i++) {
        double r = rs[i];
        assert_true(lt_fresnel_nk(r, 0.0).k == 0.0); /* g = 0: a dielectric */
        assert_true(lt_fresnel_nkf((float)r, 0.0f).k == 0.0f);
        for (double g = 0.0; g <= 1.0; g += 0.125) {
            assert_true(fabs(lt_fresnel_F(r, g, 1.0) - r) < 1e-12);        /* F(1) = r */
            assert_true(fabs(lt_fresnel_F(r, g, 0.0) - 1.0) < 1e-15);      /* F(0) = 1 */
            assert_true(fabsf(lt_fresnel_Ff((float)r, (float)g, 1.0f) - (float)r) < 2e-5f);
            assert_true(fabsf(lt_fresnel_Ff((float)r, (float)g, 0.0f) - 1.0f) < 1e-6f);
            lt_nk nk = lt_fresnel_nk(r, g);
            double n = nk.n, k2 = (r * (n + 1) * (n + 1) - (n - 1) * (n - 1)) / (1 - r); /* Gulbrandsen's form */
            assert_true(fabs(nk.k * nk.k - (k2 > 0 ? k2 : 0)) < 1e-8 * (1 + k2));
        }
    }
    /* r clamp: 1 and beyond behave as LT_R_MAX; NaN as 0 */
    assert_true(lt_fresnel_F(1.0, 0.3, 0.5) == lt_fresnel_F(LT_R_MAX, 0.3, 0.5));
    assert_true(lt_fresnel_F(NAN, 0.3, 0.5) == lt_fresnel_F(0.0, 0.3, 0.5));
}

/* F_avg against composite Simpson on a uniform grid (a different rule from the graded
 * Gauss-Legendre in the code). */
static void test_favg_independent(void **state)
{
    (void)state;
    static const double rg[][2] = {{0.0, 0.0}, {0.04, 0.0}, {0.5, 0.5}, {0.955, 0.9}, {LT_R_MAX, 0.0}, {LT_R_MAX, 1.0}, {0.2, 1.0}};
    for (size_t i = 0; i < sizeof rg / sizeof *rg; i++) {
        const int n = 100000; /* even */
        double h = 1.0 / n, sum = 0.0;
        lt_nk nk = lt_fresnel_nk(rg[i][0], rg[i][1]);
        for (int j = 0; j <= n; j++) {
            double mu = j * h, w = (j == 0 || j == n) ? 1.0 : (j % 2 ? 4.0 : 2.0);
            sum += w * lt_fresnel_conductor(nk, mu) * mu;
        }
        double simpson = 2.0 * sum * h / 3.0;
        assert_true(fabs(lt_fresnel_avg(rg[i][0], rg[i][1]) - simpson) < 1e-9);
    }
}

static void test_ggx_normalised(void **state)
{
    (void)state;
    static const double as[] = {0.05, 0.3, 1.0};
    for (int k = 0; k < 3; k++) { /* 2 pi int D cos sin dtheta = 1, substituting t = tan theta / alpha */
        double a = as[k], sum = 0.0;
        const int n = 50000;
        for (int j = 0; j < n; j++) {
            double u = (j + 0.5) / n, th = atan(a * u / (1 - u)), dth = a / ((1 - u) * (1 - u)) / (1 + pow(a * u / (1 - u), 2));
            sum += lt_ggx_D(a, cos(th)) * cos(th) * sin(th) * dth / n;
        }
        assert_true(fabs(2 * PI * sum - 1.0) < 1e-5);
    }
    assert_true(lt_ggx_D(0.0, 1.0) == 0.0);
}

static lt_vec3f dir(double mu, double phi)
{
    double s = sqrt(1 - mu * mu);
    lt_vec3f v = {(float)(s * cos(phi)), (float)(s * sin(phi)), (float)mu};
    return v;
}

static void test_reciprocity(void **state)
{
    (void)state;
    uint64_t st = 12345;
    for (int i = 0; i < 400; i++) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        double u[5];
        for (int k = 0; k < 5; k++) {
            st = st * 6364136223846793005ull + 1442695040888963407ull;
            u[k] = (double)(st >> 11) / 9007199254740992.0;
        }
        lt_vec3f wo = dir(0.02 + 0.98 * u[0], 6.28 * u[1]), wi = dir(0.02 + 0.98 * u[2], 6.28 * u[3]);
        float s = (float)(0.05 + 0.95 * u[4]);
        lt_nkf nk = lt_fresnel_nkf(0.6f, 0.4f);
        float a = lt_model_fss(wo, wi, s, nk), b = lt_model_fss(wi, wo, s, nk);
        assert_true(isfinite(a) && a >= 0.0f);
        assert_true(fabsf(a - b) <= 1e-5f * (a > b ? a : b) + 1e-30f);
        float Eo = (float)(0.3 + 0.5 * u[0]), Ei = (float)(0.3 + 0.5 * u[2]);
        assert_true(lt_model_fms(0.4f, Eo, Ei, 0.6f) == lt_model_fms(0.4f, Ei, Eo, 0.6f));
        assert_true(lt_model_fd(0.8f, Eo, Ei, 0.6f) == lt_model_fd(0.8f, Ei, Eo, 0.6f));
        assert_true(lt_model_fd_reduced(0.8f, 0.3f, Eo, Ei, 0.6f) == lt_model_fd_reduced(0.8f, 0.3f, Ei, Eo, 0.6f));
    }
}

static int fin01(double x) { return isfinite(x) && x >= -1e-9 && x <= 1.0 + 1e-9; }

static void test_extremes_finite(void **state)
{
    (void)state;
    static const double ss[] = {0.0, 1e-6, 1.0}, mus[] = {0.0, 1e-7, 1.0}, rs[] = {0.0, LT_R_MAX, 1.0}, gs[] = {0.0, 1.0};
    for (int a = 0; a < 3; a++) {
        double s = ss[a], eavg = lt_model_Eavg(s);
        assert_true(fin01(eavg));
        for (int b = 0; b < 3; b++) {
            double mu = mus[b];
            assert_true(fin01(lt_model_E(mu, s)));
            for (int c = 0; c < 3; c++)
                for (int d = 0; d < 2; d++) {
                    double r = rs[c], g = gs[d];
                    double ess = lt_model_Ess(mu, s, r, g), esp = lt_model_Espec_ex(mu, s, r, g, eavg);
                    assert_true(fin01(ess) && fin01(esp) && fin01(1.0 - esp));
                    assert_true(fin01(lt_model_Fms_ex(lt_model_Favg(r, g), eavg)));
                    assert_true(fin01(lt_model_Favg(r, g)));
                    /* float lobes */
                    lt_vec3f wo = dir(mu, 0.0), wi = dir(mu, 3.0), wn = dir(1.0, 0.0);
                    lt_nkf nk = lt_fresnel_nkf((float)r, (float)g);
                    assert_true(isfinite(lt_model_fss(wo, wi, (float)s, nk)));
                    assert_true(isfinite(lt_model_fss(wo, wn, (float)s, nk)));
                    assert_true(isfinite(lt_model_fss(wn, wn, (float)s, nk)));
                    float Ef = (float)lt_model_E(mu, s);
                    assert_true(isfinite(lt_model_fms(1.0f, Ef, Ef, (float)eavg)));
                    assert_true(isfinite(lt_model_fd(1.0f, (float)esp, (float)esp, (float)esp)));
                    assert_true(isfinite(lt_model_fd_reduced(1.0f, (float)g, (float)esp, (float)esp, (float)esp)));
                    assert_true(isfinite(lt_fresnel_Ff((float)r, (float)g, (float)mu)));
                }
            float al = (float)(s * s);
            assert_true(isfinite(lt_ggx_Df(al, (float)mu)) && isfinite(lt_ggx_lambdaf(al, (float)mu)));
            assert_true(isfinite(lt_ggx_G2f(al, (float)mu, (float)mu)) && isfinite(lt_ggx_Vf(al, (float)mu, 1.0f)));
            assert_true(isfinite(lt_ggx_D(s * s, mu)) && isfinite(lt_ggx_lambda(s * s, mu)) && isfinite(lt_ggx_V(s * s, mu, 1.0)));
        }
    }
    assert_true(isfinite(lt_ggx_Df(1e-30f, 1.0f)) && isfinite(lt_ggx_Df(1e-12f, 0.999999f)));
    assert_true(lt_model_fms(1.0f, 1.0f, 1.0f, 1.0f) == 0.0f); /* the 1 - E_avg -> 0 guard */
    assert_true(lt_model_fms(1.0f, 0.9999999f, 0.9999999f, 0.99999999f) == 0.0f);
}

static void test_diffuse_weight(void **state)
{
    (void)state;
    assert_true(lt_model_diffuse_weight(0.0f) == 1.0f && lt_model_diffuse_weight(1.0f) == 0.0f);
    assert_true(fabsf(lt_model_diffuse_weight(0.25f) - 0.75f) < 1e-7f);
}

/* ---- tables ---- */

static void test_half(void **state)
{
    (void)state;
    for (uint32_t h = 0; h < 0x10000u; h++) {
        if ((h & 0x7c00u) == 0x7c00u) continue; /* Inf/NaN */
        float f = lt_tab_half_to_float((uint16_t)h);
        assert_int_equal(lt_tab_half_from_float(f), h);
    }
    assert_int_equal(lt_tab_half_from_float(1e9f), 0x7bff);
    assert_true(lt_tab_half_to_float(lt_tab_half_from_float(1.0f / 3.0f)) - 1.0f / 3.0f < 1e-4f);
}

static void test_quantize_half_lsb(void **state)
{
    (void)state;
    lt_tab_axis ax = {LT_P_MU, LT_MAP_LINEAR, 997, 0.0f, 1.0f};
    double v[997];
    uint64_t st = 99;
    for (int i = 0; i < 997; i++) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        v[i] = 0.2 + 0.7 * (double)(st >> 11) / 9007199254740992.0;
    }
    for (int remap = 0; remap < 2; remap++)
        for (int f = 0; f < LT_TAB_FORMATS; f++) {
            lt_tab t;
            assert_int_equal(lt_tab_alloc(&t, LT_TQ_E, (lt_tab_format)f, 1, &ax), 0);
            lt_tab_store(&t, v, remap);
            for (int i = 0; i < 997; i++) {
                double e = fabs((double)lt_tab_get(&t, (size_t)i) - v[i]), lsb;
                if (f == LT_TAB_F16 || f == LT_TAB_F32) {
                    int ex;
                    frexp((v[i] - t.offset) / t.scale, &ex); /* value in [2^(ex-1), 2^ex) */
                    lsb = t.scale * ldexp(1.0, ex - (f == LT_TAB_F16 ? 11 : 24));
                } else lsb = lt_tab_lsb(&t);
                assert_true(e <= 0.5 * lsb * (1 + 1e-6) + 4e-8); /* + float decode rounding */
            }
            lt_tab_free(&t);
        }
}

static void test_sampler(void **state)
{
    (void)state;
    lt_tab_axis ax[3] = {{LT_P_MU, LT_MAP_LINEAR, 5, 0.0f, 1.0f}, {LT_P_S, LT_MAP_SQUARE, 4, 0.0f, 1.0f}, {LT_P_R, LT_MAP_LINEAR, 3, 0.0f, 0.99f}};
    lt_tab t;
    assert_int_equal(lt_tab_alloc(&t, LT_TQ_D0, LT_TAB_F32, 3, ax), 0);
    assert_true(fabs(lt_tab_node(&ax[1], 1) - 1.0 / 9.0) < 1e-7 && lt_tab_node(&ax[1], 3) == 1.0);
    double v[60];
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 4; j++)
            for (int i = 0; i < 5; i++) { /* linear in mu and r, linear in sqrt(s) */
                double x = lt_tab_node(&ax[0], i), y = sqrt(lt_tab_node(&ax[1], j)), z = lt_tab_node(&ax[2], k);
                v[i + 5 * j + 20 * k] = 0.1 + 0.3 * x + 0.2 * y + 0.25 * z + 0.1 * x * z;
            }
    lt_tab_store(&t, v, 0);
    for (int n = 0; n < 200; n++) {
        float x[3] = {(float)(n % 17) / 16.0f, (float)(n % 13) / 12.0f, 0.99f * (float)(n % 7) / 6.0f};
        double want = 0.1 + 0.3 * x[0] + 0.2 * sqrt(x[1]) + 0.25 * x[2] + 0.1 * x[0] * x[2];
        assert_true(fabs(lt_tab_sample(&t, x, LT_TAB_LINEAR) - want) < 1e-5);
    }
    float out[3] = {-3.0f, 7.0f, NAN}, edge[3] = {0.0f, 1.0f, 0.0f};
    assert_true(lt_tab_sample(&t, out, LT_TAB_LINEAR) == lt_tab_sample(&t, edge, LT_TAB_LINEAR)); /* clamp to edge */
    float node[3] = {0.5f, 1.0f / 9.0f, 0.495f};
    assert_true(fabsf(lt_tab_sample(&t, node, LT_TAB_NEAREST) - (float)v[2 + 5 * 1 + 20 * 1]) < 1e-7f);
    float near[3] = {0.55f, 0.12f, 0.6f};
    assert_true(lt_tab_sample(&t, near, LT_TAB_NEAREST) == lt_tab_get(&t, 2 + 5 * 1 + 20 * 1));
    lt_tab_free(&t);
}

/* Bake small tables; the values must match the direct double evaluation (tolerance 1e-6: the
 * baker merges quadrature nodes in 0.5% bins of w_o.h, see tables/lut_bake.c). */
static void test_bake_vs_direct(void **state)
{
    (void)state;
    lt_pool *pool = lt_pool_create(2);
    char err[256];
    int res[4] = {5, 4, 3, 3};
    lt_tab_spec sp;
    double v[5 * 4 * 3 * 3];
    lt_tab_spec_full(&sp, LT_TQ_ESS, LT_TAB_F32, res);
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    for (int i = 0; i < 5 * 4 * 3 * 3; i++) {
        double p[4];
        int rest = i;
        for (int d = 0; d < 4; d++) p[sp.axis[d].param] = lt_tab_node(&sp.axis[d], rest % sp.axis[d].res), rest /= sp.axis[d].res;
        assert_true(fabs(v[i] - lt_tab_eval(LT_TQ_ESS, p)) < 1e-6);
    }
    lt_tab_spec_full(&sp, LT_TQ_E, LT_TAB_F32, res);
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    for (int i = 0; i < 20; i++) {
        double p[4] = {lt_tab_node(&sp.axis[0], i % 5), lt_tab_node(&sp.axis[1], i / 5), 0, 0};
        assert_true(fabs(v[i] - lt_model_E(p[0], p[1])) < 1e-12);
    }
    lt_tab_spec_full(&sp, LT_TQ_FAVG, LT_TAB_F32, res);
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    assert_true(fabs(v[3 * 2 + 1] - lt_model_Favg(lt_tab_node(&sp.axis[0], 1), lt_tab_node(&sp.axis[1], 2))) < 1e-15);
    lt_pool_destroy(pool);
}

static void test_bake_deterministic_and_slices(void **state)
{
    (void)state;
    char err[256];
    int res[4] = {4, 4, 3, 3};
    lt_tab_spec sp;
    lt_tab_spec_full(&sp, LT_TQ_ESS, LT_TAB_U16, res);
    lt_tab a, b;
    lt_pool *p1 = lt_pool_create(1), *p3 = lt_pool_create(3);
    assert_int_equal(lt_tab_bake(&a, &sp, 1, p1, err, sizeof err), 0);
    assert_int_equal(lt_tab_bake(&b, &sp, 1, p3, err, sizeof err), 0);
    assert_int_equal(a.bytes, b.bytes);
    assert_memory_equal(a.data, b.data, a.bytes);
    /* a (mu, s) slice at r, g on the grid equals the 4D table there */
    lt_tab_spec sl = sp;
    sl.ndims = 2;
    sl.format = LT_TAB_F32;
    sl.fixed[LT_P_R] = (float)lt_tab_node(&sp.axis[2], 1);
    sl.fixed[LT_P_G] = (float)lt_tab_node(&sp.axis[3], 2);
    lt_tab s2, full;
    sp.format = LT_TAB_F32;
    assert_int_equal(lt_tab_bake(&s2, &sl, 1, p3, err, sizeof err), 0);
    assert_int_equal(lt_tab_bake(&full, &sp, 1, p3, err, sizeof err), 0);
    assert_int_equal(s2.ndims, 2);
    assert_int_equal(s2.count, 16);
    for (int i = 0; i < 16; i++) assert_true(fabsf(lt_tab_get(&s2, (size_t)i) - lt_tab_get(&full, (size_t)i + 16 * 1 + 48 * 2)) < 1e-6f);
    lt_tab_free(&s2);
    /* bad specs are named */
    sl.axis[1].param = LT_P_MU;
    assert_int_equal(lt_tab_bake(&s2, &sl, 1, p3, err, sizeof err), -1);
    assert_non_null(strstr(err, "distinct"));
    sl.axis[1].param = LT_P_S;
    sl.axis[1].res = 1;
    assert_int_equal(lt_tab_spec_check(&sl, err, sizeof err), -1);
    assert_non_null(strstr(err, "resolution"));
    lt_tab_free(&a), lt_tab_free(&b), lt_tab_free(&s2), lt_tab_free(&full);
    lt_pool_destroy(p1), lt_pool_destroy(p3);
}

static void expect_decode_error(const unsigned char *buf, size_t len, const char *what)
{
    lt_tab t;
    char err[400];
    assert_int_equal(lt_tab_decode(buf, len, &t, err, sizeof err), -1);
    if (!strstr(err, what)) fail_msg("expected '%s' in '%s'", what, err);
    assert_null(t.data);
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16), p[3] = (unsigned char)(v >> 24);
}

static void test_file_format(void **state)
{
    (void)state;
    lt_tab_axis ax[2] = {{LT_P_MU, LT_MAP_LINEAR, 7, 0.0f, 1.0f}, {LT_P_S, LT_MAP_SQUARE, 5, 0.0f, 1.0f}};
    double v[35];
    for (int i = 0; i < 35; i++) v[i] = 0.01 * i + 0.3;
    for (int f = 0; f < LT_TAB_FORMATS; f++) {
        lt_tab t, u;
        char err[400];
        assert_int_equal(lt_tab_alloc(&t, LT_TQ_E, (lt_tab_format)f, 2, ax), 0);
        t.fixed[LT_P_R] = 0.5f;
        lt_tab_store(&t, v, 1);
        void *buf;
        size_t len;
        assert_int_equal(lt_tab_encode(&t, &buf, &len, err, sizeof err), 0);
        assert_int_equal(len, LT_TAB_HEADER_SIZE + t.bytes);
        assert_int_equal(lt_tab_decode(buf, len, &u, err, sizeof err), 0);
        assert_int_equal(u.quantity, LT_TQ_E);
        assert_int_equal(u.format, f);
        assert_int_equal(u.ndims, 2);
        assert_memory_equal(u.axis, t.axis, sizeof t.axis);
        assert_true(u.scale == t.scale && u.offset == t.offset && u.fixed[LT_P_R] == 0.5f);
        assert_memory_equal(u.data, t.data, t.bytes);
        lt_tab_free(&u);
        unsigned char *b = buf, *c = lt_malloc(len + 8);
        memcpy(c, b, len);
        c[LT_TAB_HEADER_SIZE + 3] ^= 0x40;
        expect_decode_error(c, len, "data checksum");
        memcpy(c, b, len);
        c[130] ^= 1;
        expect_decode_error(c, len, "header checksum");
        expect_decode_error(b, len - 1, "truncated");
        expect_decode_error(b, 100, "truncated header");
        memcpy(c, b, len);
        c[len] = 0;
        expect_decode_error(c, len + 1, "trailing");
        memcpy(c, b, len);
        c[0] = 'X';
        expect_decode_error(c, len, "bad magic");
        memcpy(c, b, len);
        put32(c + 8, 7);
        expect_decode_error(c, len, "version 7");
        memcpy(c, b, len);
        c[12] = 1, c[15] = 4;
        expect_decode_error(c, len, "endianness");
        memcpy(c, b, len); /* a file baked with another r clamp, checksum made valid */
        c[156] ^= 0x10;
        put32(c + 164, lt_tab_crc32(c, 164));
        expect_decode_error(c, len, "model mismatch");
        memcpy(c, b, len); /* axes that disagree with the element count */
        put32(c + 40, 6);
        put32(c + 164, lt_tab_crc32(c, 164));
        expect_decode_error(c, len, "size mismatch");
        lt_free(c);
        lt_free(buf);
        lt_tab_free(&t);
    }
    assert_int_equal(lt_tab_crc32("123456789", 9), 0xcbf43926u); /* the CRC-32 check value */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_forms_alpha1),
        cmocka_unit_test(test_mirror_exact),
        cmocka_unit_test(test_fresnel_identities),
        cmocka_unit_test(test_favg_independent),
        cmocka_unit_test(test_ggx_normalised),
        cmocka_unit_test(test_reciprocity),
        cmocka_unit_test(test_extremes_finite),
        cmocka_unit_test(test_diffuse_weight),
        cmocka_unit_test(test_half),
        cmocka_unit_test(test_quantize_half_lsb),
        cmocka_unit_test(test_sampler),
        cmocka_unit_test(test_bake_vs_direct),
        cmocka_unit_test(test_bake_deterministic_and_slices),
        cmocka_unit_test(test_file_format),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
