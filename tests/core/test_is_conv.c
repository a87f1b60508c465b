/* Convergence of the is and fis paths on a fixed configuration (the numbers in docs/is.md):
 * the studio environment at 256x128, three materials (a rough dielectric, copper, a sharp
 * dielectric), 32 normals on a ring seen from +z. The reference is is with the power heuristic at
 * 8192 sample pairs under another seed. Prints RMSE (over pixels and channels) against spp for is
 * (power, balance) and fis (fixed and rotated Hammersley), and checks that is converges at better
 * than the Monte Carlo rate and that fis stays near the reference. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "platform/clock.h"
#include "render/fis.h"
#include "render/is.h"
#include "tables/env_studio.h"

#define NPX 32
#define NMAT 3

static void test_convergence(void **st)
{
    (void)st;
    lt_image im;
    lt_env_dist dist;
    lt_env_pyramid pyr;
    assert_int_equal(lt_env_studio_make(&im, 256, 128), 0);
    assert_int_equal(lt_env_dist_build(&dist, &im), 0);
    assert_int_equal(lt_env_pyramid_build(&pyr, &im), 0);
    lt_material ms[NMAT] = {
        {{0.8f, 0.8f, 0.8f}, 0.3f, {0.04f, 0.04f, 0.04f}, {0, 0, 0}},
        {{0, 0, 0}, 0.5f, {0.955f, 0.638f, 0.538f}, {0.9f, 0.6f, 0.5f}},
        {{0.8f, 0.8f, 0.8f}, 0.1f, {0.04f, 0.04f, 0.04f}, {0, 0, 0}},
    };
    static lt_is_mat pm[NMAT];
    assert_int_equal(lt_is_mats_prepare(ms, NMAT, LT_MODEL_REDUCED, pm), 0);
    lt_is_ctx c;
    memset(&c, 0, sizeof c);
    c.env = &im, c.dist = &dist, c.pyr = &pyr;
    float nrm[NPX][3], v[3] = {0, 0, 1};
    for (int i = 0; i < NPX; i++) {
        double a = 2.0 * 3.14159265358979 * (i + 0.5) / NPX, t = 0.9; /* normals tilted 52 deg off +z */
        nrm[i][0] = (float)(sin(t) * cos(a)), nrm[i][1] = (float)(sin(t) * sin(a)), nrm[i][2] = (float)cos(t);
    }
    static float ref[NMAT][NPX][3];
    uint64_t t0 = lt_clock_ns();
    for (int m = 0; m < NMAT; m++)
        for (int i = 0; i < NPX; i++) lt_is_shade(&c, nrm[i], v, &pm[m], (uint32_t)i, 999u, 8192, ref[m][i]);
    double tref = lt_clock_ms_since(t0) * 1e-3;
    static const int spps[] = {4, 16, 64, 256};
    double rmse[4][4]; /* [estimator][spp] */
    for (int e = 0; e < 4; e++)
        for (int k = 0; k < 4; k++) {
            c.mis = e == 1 ? LT_IS_MIS_BALANCE : LT_IS_MIS_POWER;
            c.fis_rotate = e == 3;
            double se = 0.0;
            for (int m = 0; m < NMAT; m++)
                for (int i = 0; i < NPX; i++) {
                    float o[3];
                    if (e < 2) lt_is_shade(&c, nrm[i], v, &pm[m], (uint32_t)i, 1u, spps[k], o);
                    else lt_fis_shade(&c, nrm[i], v, &pm[m], (uint32_t)i, 1u, spps[k], o);
                    for (int ch = 0; ch < 3; ch++) se += (o[ch] - ref[m][i][ch]) * (o[ch] - ref[m][i][ch]);
                }
            rmse[e][k] = sqrt(se / (NMAT * NPX * 3));
        }
    double mean = 0.0;
    for (int m = 0; m < NMAT; m++)
        for (int i = 0; i < NPX; i++) mean += (ref[m][i][0] + ref[m][i][1] + ref[m][i][2]) / (3.0 * NMAT * NPX);
    print_message("studio 256x128, %d materials x %d normals, mean radiance %.4f; reference 8192 spp in %.2f s\n", NMAT,
                  NPX, mean, tref);
    print_message("RMSE vs spp           4        16       64       256\n");
    static const char *nm[] = {"is power     ", "is balance   ", "fis          ", "fis rotated  "};
    for (int e = 0; e < 4; e++)
        print_message("%s %8.5f %8.5f %8.5f %8.5f\n", nm[e], rmse[e][0], rmse[e][1], rmse[e][2], rmse[e][3]);
    /* Monte Carlo alone would give 1/8 from 4 to 256 spp; the scrambled Sobol sets do better. */
    assert_true(rmse[0][3] < rmse[0][0] / 8.0);
    assert_true(rmse[1][3] < rmse[1][0] / 8.0);
    assert_true(rmse[2][3] < 0.1 * mean); /* fis: filtering bias, bounded */
    lt_env_pyramid_free(&pyr);
    lt_env_dist_free(&dist);
    lt_image_free(&im);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_convergence)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
