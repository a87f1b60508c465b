/* The model's energy checks and the table files end to end: f(g) >= 1 - g on a dense sweep with
 * the extremes, the white furnace from baked tables (tolerance 2e-3 + 2 LSB, as `lutra furnace`),
 * the averaged tables against direct quadrature, baked-table quantization <= 0.5 LSB, and table
 * files on disk: round trip, truncated, corrupt, missing. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "platform/mem.h"
#include "platform/threads.h"
#include "shading/model.h"
#include "tables/fbound.h"
#include "tables/lut.h"
#include "tables/lut_bake.h"
#include "tables/lut_check.h"
#include "tables/lut_file.h"

static lt_pool *pool;

static int setup(void **state)
{
    (void)state;
    pool = lt_pool_create(2);
    return pool ? 0 : -1;
}
static int teardown(void **state)
{
    (void)state;
    lt_pool_destroy(pool);
    return 0;
}

static void test_fg_bound(void **state)
{
    (void)state;
    double st[4][40];
    double *stp[4] = {st[0], st[1], st[2], st[3]};
    int res[4] = {9, 9, 9, 21};
    lt_sweep sw;
    lt_sweep_default(&sw, stp, res, 1);
    assert_int_equal(sw.n[LT_P_G], 21);
    assert_true(sw.v[LT_P_MU][1] == 1e-7 && sw.v[LT_P_S][1] == 1e-6 && sw.v[LT_P_R][sw.n[LT_P_R] - 1] == LT_R_MAX);
    lt_fg_row rows[21];
    assert_int_equal(lt_fg_compute(&sw, rows, pool), 0);
    for (int i = 0; i < 21; i++) {
        assert_true(fabs(rows[i].g - i / 20.0) < 1e-15);
        if (!(rows[i].f >= 1.0 - rows[i].g)) fail_msg("f(%g) = %.9f < 1 - g", rows[i].g, rows[i].f);
        assert_true(rows[i].weight <= rows[i].f);
        assert_true(isfinite(rows[i].f));
    }
    assert_true(rows[0].f == 1.0);
    double c[4];
    lt_fg_cubic(rows, 21, c);
    assert_true(fabs(c[0] + c[1] + c[2] + c[3] - rows[20].f) < 1e-3);
}

static void test_furnace(void **state)
{
    (void)state;
    lt_tab t[LT_TQ_COUNT];
    lt_tab_spec sp[LT_TQ_COUNT];
    int res[4] = {16, 16, 0, 0};
    char err[256];
    for (int q = 0; q < LT_TQ_COUNT; q++) lt_tab_spec_full(&sp[q], q, LT_TAB_F32, res);
    assert_int_equal(lt_tab_bake(t, sp, LT_TQ_COUNT, pool, err, sizeof err), 0);
    double st[4][40];
    double *stp[4] = {st[0], st[1], st[2], st[3]};
    int sres[4] = {13, 13, 7, 7};
    lt_sweep sw;
    lt_sweep_default(&sw, stp, sres, 0);
    lt_furnace f;
    assert_int_equal(lt_furnace_run(&sw, t, &f, pool), 0);
    double tol = 2e-3 + 2 * 5.96e-8; /* as lutra furnace */
    assert_true(f.orig.max_total <= 1.0 + tol);
    assert_true(f.reduced.max_total <= 1.0 + tol);
    assert_true(fabs(f.reduced.min_total_g0 - 1.0) <= 5e-3); /* 1 within the table error */
    assert_true(f.orig.min_total_g0 >= 1.0 - 1e-6);
    assert_true(f.reduced.max_loss <= f.reduced.max_loss_ss + 1e-6); /* multiple scattering only adds */
    assert_true(f.reduced.points == (long)sw.n[0] * sw.n[1] * sw.n[2] * sw.n[3]);
    /* the variants: bound conserves and keeps more than reduced; the exact albedos total 1 */
    assert_true(f.bound.max_total <= 1.0 + tol);
    assert_true(f.bound.mean_total > f.reduced.mean_total + 0.02);
    assert_true(f.bound.min_total > f.reduced.min_total);
    assert_true(f.albedo.min_total >= 1.0 - 1e-6 && f.albedo.max_total <= 1.0 + 1e-6);
    assert_true(fabs(f.orig.mean_total - 1.0) < 1e-6);
    assert_true(f.reduced.min_total <= f.reduced.min_total_g0);
    for (int q = 0; q < LT_TQ_COUNT; q++) lt_tab_free(&t[q]);
    /* the exact model: E_spec + (1 - g) D0 <= 1 at a few corners */
    static const double pts[][4] = {{1e-7, 1e-6, LT_R_MAX, 0.95}, {0.0, 0.3, LT_R_MAX, 0.5}, {0.5, 1.0, 0.9, 0.8}, {1.0, 0.0, 0.5, 0.2}};
    for (int i = 0; i < 4; i++) {
        double eavg = lt_model_Eavg(pts[i][1]);
        double spec = lt_model_Espec_ex(pts[i][0], pts[i][1], pts[i][2], pts[i][3], eavg);
        double d0 = 1.0 - lt_model_Espec_ex(pts[i][0], pts[i][1], pts[i][2], 0.0, eavg);
        assert_true(spec + lt_model_diffuse_weight_d(pts[i][3]) * d0 <= 1.0 + 1e-9);
    }
}

/* The shipped f(r, g) table (tables/fbound_table.c) at three nodes, recomputed here directly:
 * min over the table's (mu, s) sweep of D'/D0 from lt_model_Espec_ex, not from the node sums of
 * tables/lut_check.c. Within float rounding (the table rounds down). */
static void test_fbound_nodes(void **state)
{
    (void)state;
    double st[4][40];
    double *stp[4] = {st[0], st[1], st[2], st[3]};
    lt_sweep sw;
    lt_fbound_sweep(&sw, stp);
    const int ir = 8, gs[3] = {4, 8, 16};
    double r = sw.v[LT_P_R][ir], fmin[3] = {INFINITY, INFINITY, INFINITY};
    for (int is = 0; is < sw.n[LT_P_S]; is++) {
        double s = sw.v[LT_P_S][is], eavg = lt_model_Eavg(s);
        for (int im = 0; im < sw.n[LT_P_MU]; im++) {
            double mu = sw.v[LT_P_MU][im], d0 = 1.0 - lt_model_Espec_ex(mu, s, r, 0.0, eavg);
            if (!(d0 >= 1e-9)) continue;
            for (int k = 0; k < 3; k++) {
                double ratio = (1.0 - lt_model_Espec_ex(mu, s, r, sw.v[LT_P_G][gs[k]], eavg)) / d0;
                fmin[k] = ratio < fmin[k] ? ratio : fmin[k];
            }
        }
    }
    for (int k = 0; k < 3; k++) {
        double have = lt_fbound_table[gs[k] * LT_FBOUND_NR + ir];
        if (!(fabs(have - fmin[k]) < 2e-6)) fprintf(stderr, "f(r %g, g %g): table %.8f, direct %.8f\n", r, sw.v[LT_P_G][gs[k]], have, fmin[k]);
        assert_true(fabs(have - fmin[k]) < 2e-6);
        assert_true(have <= fmin[k] + 1e-7);
    }
}

/* D0 and E_spec0,avg bakes against direct quadrature (tolerance 1e-6, the node merging). */
static void test_bake_averaged_vs_direct(void **state)
{
    (void)state;
    char err[256];
    int res[4] = {4, 4, 3, 0};
    lt_tab_spec sp;
    double v[48];
    lt_tab_spec_full(&sp, LT_TQ_D0, LT_TAB_F32, res);
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    for (int j = 0; j < 4; j++) {
        double s = lt_tab_node(&sp.axis[1], j), eavg = lt_model_Eavg(s);
        for (int i = 0; i < 4; i++)
            for (int k = 0; k < 3; k++) {
                double mu = lt_tab_node(&sp.axis[0], i), r = lt_tab_node(&sp.axis[2], k);
                assert_true(fabs(v[i + 4 * j + 16 * k] - (1.0 - lt_model_Espec_ex(mu, s, r, 0.0, eavg))) < 1e-6);
            }
    }
    int res2[4] = {0, 3, 3, 0};
    lt_tab_spec_full(&sp, LT_TQ_ESPEC0AVG, LT_TAB_F32, res2);
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) {
            double s = lt_tab_node(&sp.axis[0], j), r = lt_tab_node(&sp.axis[1], k);
            assert_true(fabs(v[j + 3 * k] - lt_model_Espec0avg(s, r)) < 1e-6);
        }
    lt_tab_spec_full(&sp, LT_TQ_EAVG, LT_TAB_F32, res2);
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    assert_true(v[0] == 1.0 && fabs(v[2] - 4.0 / 3.0 * (1.0 - log(2.0))) < 1e-9);
}

static void test_baked_quantization(void **state)
{
    (void)state;
    char err[256];
    int res[4] = {16, 16, 0, 0};
    lt_tab_spec sp;
    lt_tab_spec_full(&sp, LT_TQ_E, LT_TAB_F32, res);
    double v[256];
    assert_int_equal(lt_tab_bake_values(&sp, v, pool, err, sizeof err), 0);
    for (int remap = 0; remap < 2; remap++)
        for (int f = LT_TAB_U16; f <= LT_TAB_U8; f++) {
            lt_tab t;
            assert_int_equal(lt_tab_alloc(&t, LT_TQ_E, (lt_tab_format)f, 2, sp.axis), 0);
            lt_tab_store(&t, v, remap);
            for (int i = 0; i < 256; i++) assert_true(fabs(lt_tab_get(&t, (size_t)i) - v[i]) <= 0.5 * lt_tab_lsb(&t) + 4e-8);
            lt_tab_free(&t);
        }
}

static void test_table_files(void **state)
{
    (void)state;
    char dir[] = "/tmp/lutra-test-XXXXXX", path[256], err[600];
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/E.u16.lut", dir);
    lt_tab_spec sp;
    int res[4] = {6, 5, 0, 0};
    lt_tab_spec_full(&sp, LT_TQ_E, LT_TAB_U16, res);
    lt_tab t, u;
    assert_int_equal(lt_tab_bake(&t, &sp, 1, pool, err, sizeof err), 0);
    assert_int_equal(lt_tab_write(path, &t, err, sizeof err), 0);
    assert_int_equal(lt_tab_read(path, &u, err, sizeof err), 0);
    assert_int_equal(u.count, t.count);
    assert_memory_equal(u.data, t.data, t.bytes);
    float x[2] = {0.3f, 0.7f};
    assert_true(lt_tab_sample(&u, x, LT_TAB_LINEAR) == lt_tab_sample(&t, x, LT_TAB_LINEAR));
    lt_tab_free(&u);
    /* truncate */
    FILE *f = fopen(path, "r+b");
    assert_non_null(f);
    assert_int_equal(ftruncate(fileno(f), (off_t)(LT_TAB_HEADER_SIZE + t.bytes - 2)), 0);
    fclose(f);
    assert_int_equal(lt_tab_read(path, &u, err, sizeof err), -1);
    assert_non_null(strstr(err, "truncated"));
    assert_non_null(strstr(err, path));
    /* corrupt a data byte */
    assert_int_equal(lt_tab_write(path, &t, err, sizeof err), 0);
    f = fopen(path, "r+b");
    fseek(f, LT_TAB_HEADER_SIZE + 5, SEEK_SET);
    fputc(0x5a, f);
    fclose(f);
    assert_int_equal(lt_tab_read(path, &u, err, sizeof err), -1);
    assert_non_null(strstr(err, "checksum"));
    /* not a table / missing */
    f = fopen(path, "wb");
    fputs("hello", f);
    fclose(f);
    assert_int_equal(lt_tab_read(path, &u, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a lutra table"));
    remove(path);
    assert_int_equal(lt_tab_read(path, &u, err, sizeof err), -1);
    assert_non_null(strstr(err, "No such file"));
    /* no temporary left behind by a good write, and an unwritable place fails cleanly */
    snprintf(path, sizeof path, "%s/none/x.lut", dir);
    assert_int_equal(lt_tab_write(path, &t, err, sizeof err), -1);
    snprintf(path, sizeof path, "%s/E.u16.lut.tmp", dir);
    assert_int_not_equal(access(path, F_OK), 0);
    lt_tab_free(&t);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fg_bound),
        cmocka_unit_test(test_furnace),
        cmocka_unit_test(test_fbound_nodes),
        cmocka_unit_test(test_bake_averaged_vs_direct),
        cmocka_unit_test(test_baked_quantization),
        cmocka_unit_test(test_table_files),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
