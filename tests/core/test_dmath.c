/* platform/dmath.h: accuracy against an independent evaluation (libm in long double where it is
 * wider than double, else libm's double with one more ulp allowed for its own error), identities,
 * special values, and a checksum of the results over a fixed argument set that must be the same
 * on every target (the reason the module exists; cross-test runs this under qemu). */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "platform/dmath.h"

static uint64_t rng = 0x2545f4914f6cdd1dull;
static double urand(void) /* [0, 1) */
{
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return (double)(rng >> 11) * 0x1p-53;
}
static double urange(double lo, double hi) { return lo + (hi - lo) * urand(); }
/* log-uniform magnitude in [2^e0, 2^e1), random sign when sgn */
static double wide(int e0, int e1, int sgn)
{
    double m = 1.0 + urand(); /* one call per statement: argument order is unspecified */
    double x = ldexp(m, e0 + (int)(urand() * (e1 - e0)));
    return sgn && urand() < 0.5 ? -x : x;
}

#if LDBL_MANT_DIG > DBL_MANT_DIG
#define WIDE_REF 1
typedef long double ref_t;
#define R(f) f##l
#else
#define WIDE_REF 0
typedef double ref_t;
#define R(f) f
#endif
/* The reference's own error, in ulps of the result: libm in long double is far below 1/1000 ulp
 * of a double; libm in double is within 1 ulp (glibc's documented bound for these). */
#define REF_SLACK (WIDE_REF ? 0.001 : 1.0)

/* |got - ref| in units of the double ulp at ref. */
static double ulps(double got, ref_t ref)
{
    if (isnan(got) || isnan((double)ref)) return isnan(got) && isnan((double)ref) ? 0 : 1e30;
    if (got == ref) return 0;
    int e;
    (void)frexp((double)ref, &e);
    double u = ldexp(1.0, (e - 53) < -1074 ? -1074 : e - 53);
    return (double)(R(fabs)((ref_t)got - ref) / (ref_t)u);
}
static double ulpsf(float got, ref_t ref)
{
    if (isnan(got) || isnan((double)ref)) return isnan(got) && isnan((double)ref) ? 0 : 1e30;
    int e;
    (void)frexp((double)ref, &e);
    double u = ldexp(1.0, (e - 24) < -149 ? -149 : e - 24);
    return (double)(R(fabs)((ref_t)got - ref) / (ref_t)u);
}

typedef struct {
    double worst, at;
} acc;
static void track(acc *a, double e, double x)
{
    if (e > a->worst) a->worst = e, a->at = x;
}
static void report(const char *name, const acc *a, double bound)
{
    printf("dmath %-6s max %.3f ulp (at %.17g; bound %.2f, reference %s)\n", name, a->worst, a->at, bound,
           WIDE_REF ? "long double libm" : "double libm");
    assert_true(a->worst <= bound);
}

#define NRAND 20000

static void test_sin_cos_tan(void **state)
{
    (void)state;
    acc s = {0, 0}, c = {0, 0}, t = {0, 0};
    for (int i = 0; i < 4 * NRAND; i++) {
        double x;
        switch (i & 3) {
        case 0: x = urange(-8, 8); break;                /* the bakes: angles within +-4 pi */
        case 1: x = wide(-30, 20, 1); break;             /* tiny to 2^20 */
        case 2: x = (double)(int)urange(-4e5, 4e5) * (3.14159265358979323846 / 2); break; /* near k pi/2 */
        default: x = urange(-1e3, 1e3); break;
        }
        track(&s, ulps(lt_dm_sin(x), R(sin)((ref_t)x)), x);
        track(&c, ulps(lt_dm_cos(x), R(cos)((ref_t)x)), x);
        track(&t, ulps(lt_dm_tan(x), R(tan)((ref_t)x)), x);
    }
    report("sin", &s, 1.0 + REF_SLACK);
    report("cos", &c, 1.0 + REF_SLACK);
    report("tan", &t, 2.0 + REF_SLACK);
}

static void test_inverse_trig(void **state)
{
    (void)state;
    acc as = {0, 0}, ac = {0, 0}, at = {0, 0};
    for (int i = 0; i < 2 * NRAND; i++) {
        double x = i & 1 ? urange(-1, 1) : (1.0 - wide(-50, -1, 0)) * (i & 2 ? -1 : 1); /* and near +-1 */
        track(&as, ulps(lt_dm_asin(x), R(asin)((ref_t)x)), x);
        track(&ac, ulps(lt_dm_acos(x), R(acos)((ref_t)x)), x);
    }
    for (int i = 0; i < 2 * NRAND; i++) {
        double y = i & 1 ? urange(-1, 1) : wide(-80, 80, 1), x = i & 2 ? urange(-1, 1) : wide(-80, 80, 1);
        track(&at, ulps(lt_dm_atan2(y, x), R(atan2)((ref_t)y, (ref_t)x)), y);
    }
    report("asin", &as, 1.0 + REF_SLACK);
    report("acos", &ac, 1.0 + REF_SLACK);
    report("atan2", &at, 2.0 + REF_SLACK); /* y / x is rounded first */
}

static void test_logs(void **state)
{
    (void)state;
    acc l = {0, 0}, l2 = {0, 0};
    for (int i = 0; i < 2 * NRAND; i++) {
        double x;
        switch (i & 3) {
        case 0: x = wide(-1074, 1023, 0); break;       /* every exponent, subnormals too */
        case 1: x = 1.0 + wide(-52, -1, 1); break;      /* near 1, where cancellation would show */
        case 2: x = urange(0.5, 2.0); break;
        default: x = wide(-40, 40, 0); break;
        }
        track(&l, ulps(lt_dm_log(x), R(log)((ref_t)x)), x);
        track(&l2, ulps(lt_dm_log2(x), R(log2)((ref_t)x)), x);
    }
    report("log", &l, 1.0 + REF_SLACK);
    report("log2", &l2, 1.0 + REF_SLACK);
}

static void test_float_forms(void **state)
{
    (void)state;
    acc l = {0, 0}, ac = {0, 0}, at = {0, 0};
    for (int i = 0; i < 2 * NRAND; i++) {
        float x = (float)wide(-149, 127, 0), c = (float)urange(-1, 1);
        float ya = (float)urange(-1, 1), xa = (float)urange(-1, 1);
        track(&l, ulpsf(lt_dm_log2f(x), R(log2)((ref_t)x)), x);
        track(&ac, ulpsf(lt_dm_acosf(c), R(acos)((ref_t)c)), c);
        track(&at, ulpsf(lt_dm_atan2f(ya, xa), R(atan2)((ref_t)ya, (ref_t)xa)), ya);
    }
    /* rounded once from a double within 1 double ulp: within half a float ulp plus 2^-29 */
    report("log2f", &l, 0.501);
    report("acosf", &ac, 0.501);
    report("atan2f", &at, 0.501);
}

static void test_identities(void **state)
{
    (void)state;
    double worst = 0;
    for (int i = 0; i < NRAND; i++) {
        double x = urange(-20, 20), s = lt_dm_sin(x), c = lt_dm_cos(x);
        double e = fabs(s * s + c * c - 1.0);
        worst = e > worst ? e : worst;
        /* odd and even */
        assert_true(lt_dm_sin(-x) == -s);
        assert_true(lt_dm_cos(-x) == c);
        /* asin and acos are inverses of sin and cos on their principal ranges */
        double y = urange(-1, 1);
        assert_true(fabs(lt_dm_sin(lt_dm_asin(y)) - y) <= 4 * DBL_EPSILON);
        assert_true(fabs(lt_dm_cos(lt_dm_acos(y)) - y) <= 4 * DBL_EPSILON);
        assert_true(fabs(lt_dm_asin(y) + lt_dm_acos(y) - 1.57079632679489661923) <= 4 * DBL_EPSILON);
    }
    printf("dmath sin^2 + cos^2 - 1: max %.3g\n", worst);
    assert_true(worst <= 4 * DBL_EPSILON);
    /* log2 of powers of two is exact, log of 1 is 0 */
    for (int k = -1074; k <= 1023; k++) assert_true(lt_dm_log2(ldexp(1.0, k)) == (double)k);
    assert_true(lt_dm_log(1.0) == 0.0 && lt_dm_log2f(1.0f) == 0.0f && lt_dm_log2f(0x1p-149f) == -149.0f);
    assert_true(fabs(lt_dm_log(2.718281828459045) - 1.0) <= DBL_EPSILON);
    /* atan2 quadrants and the axes */
    const double pi = 3.14159265358979323846;
    assert_true(lt_dm_atan2(1, 1) == pi / 4 && lt_dm_atan2(1, -1) == 3 * pi / 4);
    assert_true(lt_dm_atan2(-1, -1) == -3 * pi / 4 && lt_dm_atan2(-1, 1) == -pi / 4);
    assert_true(lt_dm_atan2(1, 0) == pi / 2 && lt_dm_atan2(-1, 0) == -pi / 2);
    assert_true(lt_dm_atan2(0.0, -1) == pi && lt_dm_atan2(-0.0, -1) == -pi);
    assert_true(lt_dm_atan2(0.0, 1) == 0.0 && signbit(lt_dm_atan2(-0.0, 1)));
    assert_true(lt_dm_atan2(0.0, -0.0) == pi && lt_dm_atan2(0.0, 0.0) == 0.0);
    assert_true(lt_dm_atan2(INFINITY, INFINITY) == pi / 4 && lt_dm_atan2(-INFINITY, -INFINITY) == -3 * pi / 4);
    assert_true(lt_dm_atan2(1, INFINITY) == 0.0 && lt_dm_atan2(1, -INFINITY) == pi);
    assert_true(isnan(lt_dm_atan2(NAN, 1)) && isnan(lt_dm_atan2(1, NAN)));
    /* acos and asin at the ends, and outside */
    assert_true(lt_dm_acos(1.0) == 0.0 && lt_dm_acos(-1.0) == pi && lt_dm_acos(0.0) == pi / 2);
    assert_true(lt_dm_asin(1.0) == pi / 2 && lt_dm_asin(-1.0) == -pi / 2 && lt_dm_asin(0.0) == 0.0);
    assert_true(lt_dm_acosf(1.0f) == 0.0f && lt_dm_acosf(-1.0f) == (float)pi);
    assert_true(isnan(lt_dm_acos(1.0000000000000002)) && isnan(lt_dm_asin(-2.0)) && isnan(lt_dm_acos(NAN)));
    /* logs at the edges */
    assert_true(lt_dm_log(0.0) == -INFINITY && lt_dm_log2(0.0) == -INFINITY && lt_dm_log2f(0.0f) == -INFINITY);
    assert_true(isnan(lt_dm_log(-1.0)) && isnan(lt_dm_log2(-0x1p-1074)) && isnan(lt_dm_log2(NAN)));
    assert_true(lt_dm_log(INFINITY) == INFINITY && lt_dm_log2(INFINITY) == INFINITY);
    /* sin, cos, tan at 0 and not finite */
    assert_true(lt_dm_sin(0.0) == 0.0 && signbit(lt_dm_sin(-0.0)) && lt_dm_cos(0.0) == 1.0 && lt_dm_tan(0.0) == 0.0);
    assert_true(isnan(lt_dm_sin(INFINITY)) && isnan(lt_dm_cos(-INFINITY)) && isnan(lt_dm_tan(NAN)));
}

/* The same bits on every target: FNV-1a of every result over a fixed argument set. The constant
 * is x86-64's; a target whose arithmetic or compiler changes one result in one bit fails here. */
static void test_same_bits_everywhere(void **state)
{
    (void)state;
    uint64_t h = 1469598103934665603ull;
    rng = 0x9e3779b97f4a7c15ull;
    for (int i = 0; i < 4096; i++) {
        double x = urange(-10, 10), p = wide(-60, 60, 0), u = urange(-1, 1), v = urange(-1, 1);
        double r[9] = {lt_dm_sin(x), lt_dm_cos(x), lt_dm_tan(x), lt_dm_asin(u), lt_dm_acos(u), lt_dm_atan2(u, v),
                       lt_dm_log(p), lt_dm_log2(p),
                       (double)lt_dm_log2f((float)p) + (double)lt_dm_acosf((float)u) + (double)lt_dm_atan2f((float)u, (float)v)};
        const unsigned char *b = (const unsigned char *)r;
        for (size_t k = 0; k < sizeof r; k++) h = (h ^ b[k]) * 1099511628211ull;
    }
    printf("dmath results fnv1a %016llx\n", (unsigned long long)h);
    assert_true(h == 0x0b2d6103ac9ecd40ull);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sin_cos_tan),
        cmocka_unit_test(test_inverse_trig),
        cmocka_unit_test(test_logs),
        cmocka_unit_test(test_float_forms),
        cmocka_unit_test(test_identities),
        cmocka_unit_test(test_same_bits_everywhere),
    };
    return cmocka_run_group_tests_name("dmath", tests, NULL, NULL);
}
