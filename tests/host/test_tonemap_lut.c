/* tests/host/test_tonemap_lut.c: the tone map's threshold table (io/tonemap.h) gives exactly the
 * double chain lt_tonemap_to_srgb8, value by value: at every threshold and its neighbouring
 * floats, on 2 million random float bit patterns (NaN, Inf, negative and denormal included), and
 * at several exposures. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "io/tonemap.h"

static float float_of(uint32_t b)
{
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

static uint32_t bits_of(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

static uint64_t state = 0x9e3779b97f4a7c15ull;
static uint32_t rnd(void)
{
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return (uint32_t)(state >> 16);
}

static void test_lut_exact(void **st)
{
    (void)st;
    static const double exposures[] = {0.0, -3.5, 2.0, 10.0, -40.0};
    long bad = 0;
    for (size_t e = 0; e < sizeof exposures / sizeof exposures[0]; e++) {
        lt_tonemap_lut t;
        lt_tonemap_lut_make(&t, exposures[e]);
        for (int q = 1; q <= 255; q++) {
            uint32_t b = bits_of(t.thr[q]);
            for (int d = -2; d <= 2; d++) {
                float x = float_of(b + (uint32_t)d);
                bad += lt_tonemap_lut_apply(&t, x) != lt_tonemap_to_srgb8(x, exposures[e]);
            }
        }
        for (int i = 0; i < 400000; i++) {
            float x = float_of(rnd() | (rnd() & 1u) << 31);
            if (i & 1) x = (float)(rnd() % 100000) * 1e-3f; /* the visible range, densely */
            bad += lt_tonemap_lut_apply(&t, x) != lt_tonemap_to_srgb8(x, exposures[e]);
        }
        const float special[] = {0.0f, -0.0f, NAN, INFINITY, -INFINITY, 1e-45f, 3.4e38f, 0.18f, 1.0f};
        for (size_t k = 0; k < sizeof special / sizeof special[0]; k++)
            bad += lt_tonemap_lut_apply(&t, special[k]) != lt_tonemap_to_srgb8(special[k], exposures[e]);
    }
    assert_int_equal(bad, 0);
}

/* The apply takes a fixed number of steps past its bucket (t.steps, counted by the make): over a
 * sweep of exposures, every threshold and its neighbours still give the double chain's value. */
static void test_lut_steps_sweep(void **st)
{
    (void)st;
    long bad = 0;
    int most = 0;
    for (double e = -30.0; e <= 30.0; e += 0.37) {
        lt_tonemap_lut t;
        lt_tonemap_lut_make(&t, e);
        if (t.steps > most) most = t.steps;
        for (int q = 1; q <= 255; q++) {
            uint32_t b = bits_of(t.thr[q]);
            for (int d = -3; d <= 3; d++) {
                float x = float_of(b + (uint32_t)d);
                bad += lt_tonemap_lut_apply(&t, x) != lt_tonemap_to_srgb8(x, e);
            }
        }
    }
    print_message("most thresholds inside one bucket over the sweep: %d\n", most);
    assert_true(most >= 1);
    assert_int_equal(bad, 0);
}

/* A table that is off by one step somewhere must be caught: move one threshold by one float. */
static void test_lut_detects_shift(void **st)
{
    (void)st;
    lt_tonemap_lut t;
    lt_tonemap_lut_make(&t, 0.0);
    float x = t.thr[128];
    assert_int_equal(lt_tonemap_lut_apply(&t, x), lt_tonemap_to_srgb8(x, 0.0));
    t.thr[128] = float_of(bits_of(x) + 1);
    assert_true(lt_tonemap_lut_apply(&t, x) != lt_tonemap_to_srgb8(x, 0.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_lut_exact), cmocka_unit_test(test_lut_steps_sweep),
                                       cmocka_unit_test(test_lut_detects_shift)};
    return cmocka_run_group_tests_name("test_tonemap_lut", tests, NULL, NULL);
}
