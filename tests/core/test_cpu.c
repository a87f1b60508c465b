/* CPU features and SIMD backend selection: names, availability, the LUTRA_SIMD override. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "platform/cpu.h"
#include "platform/simd_backend.h"

static void test_best_is_available(void **state)
{
    (void)state;
    lt_simd_backend best = lt_simd_best();
    assert_true(lt_simd_available(best));
    assert_true(lt_simd_compiled(best));
    assert_true(lt_simd_available(LT_SIMD_SCALAR));
    /* no available backend has more lanes than the best, except when it is the same width */
    for (int b = 0; b < LT_SIMD_COUNT; b++)
        if (lt_simd_available((lt_simd_backend)b)) assert_true(lt_simd_lanes((lt_simd_backend)b) <= lt_simd_lanes(best));
#if defined(__x86_64__)
    assert_true(lt_cpu_get()->sse2); /* part of x86-64 */
#if defined(LT_HAVE_SSE2)
    assert_true(lt_simd_available(LT_SIMD_SSE2));
    assert_int_not_equal(best, LT_SIMD_SCALAR);
#endif
#endif
#if defined(LT_HAVE_NEON)
    assert_true(lt_cpu_get()->neon);
    assert_int_equal(best, LT_SIMD_NEON);
#endif
#if defined(LT_HAVE_AVX2)
    if (lt_cpu_get()->avx2 && lt_cpu_get()->fma) assert_int_equal(best, LT_SIMD_AVX2);
#endif
}

static void test_names_round_trip(void **state)
{
    (void)state;
    static const int lanes[LT_SIMD_COUNT] = {4, 4, 8, 4};
    for (int b = 0; b < LT_SIMD_COUNT; b++) {
        const char *name = lt_simd_name((lt_simd_backend)b);
        assert_non_null(name);
        assert_int_equal(lt_simd_parse(name), b);
        assert_int_equal(lt_simd_lanes((lt_simd_backend)b), lanes[b]);
    }
    assert_string_equal(lt_simd_name(LT_SIMD_SCALAR), "scalar");
    assert_string_equal(lt_simd_name(LT_SIMD_AVX2), "avx2");
    assert_int_equal(lt_simd_parse("bogus"), -1);
    assert_int_equal(lt_simd_parse(""), -1);
    assert_int_equal(lt_simd_parse("SSE2"), -1);
    assert_int_equal(lt_simd_parse(NULL), -1);
    assert_string_equal(lt_simd_name(LT_SIMD_COUNT), "?");
    assert_int_equal(lt_simd_lanes(LT_SIMD_COUNT), 0);
    assert_false(lt_simd_compiled(LT_SIMD_COUNT));
}

/* A backend this build cannot run: one of sse2 or neon is never compiled for one target. */
static lt_simd_backend unavailable(void)
{
    for (int b = 0; b < LT_SIMD_COUNT; b++)
        if (!lt_simd_available((lt_simd_backend)b)) return (lt_simd_backend)b;
    fail_msg("every backend is available, which no single architecture allows");
    return LT_SIMD_SCALAR;
}

static void test_env_override(void **state)
{
    (void)state;
    char err[256];
    lt_simd_backend best = lt_simd_best();

    setenv("LUTRA_SIMD", "scalar", 1);
    assert_int_equal(lt_simd_init_from_env(err, sizeof err), 0);
    assert_int_equal(lt_simd_active(), LT_SIMD_SCALAR);

    setenv("LUTRA_SIMD", lt_simd_name(best), 1);
    assert_int_equal(lt_simd_init_from_env(err, sizeof err), 0);
    assert_int_equal(lt_simd_active(), best);

    /* an unknown name: an error naming the variable and the choices; the active one stays */
    setenv("LUTRA_SIMD", "mmx", 1);
    err[0] = 0;
    assert_int_equal(lt_simd_init_from_env(err, sizeof err), -1);
    assert_non_null(strstr(err, "LUTRA_SIMD"));
    assert_non_null(strstr(err, "mmx"));
    assert_non_null(strstr(err, "scalar"));
    assert_int_equal(lt_simd_active(), best);

    /* a real backend this build or CPU cannot run */
    lt_simd_backend no = unavailable();
    setenv("LUTRA_SIMD", lt_simd_name(no), 1);
    err[0] = 0;
    assert_int_equal(lt_simd_init_from_env(err, sizeof err), -1);
    assert_non_null(strstr(err, lt_simd_name(no)));
    assert_true(strstr(err, "not compiled") || strstr(err, "not supported"));
    assert_int_equal(lt_simd_active(), best);

    /* unset or empty: no change, no error */
    lt_simd_set(LT_SIMD_SCALAR);
    setenv("LUTRA_SIMD", "", 1);
    assert_int_equal(lt_simd_init_from_env(err, sizeof err), 0);
    unsetenv("LUTRA_SIMD");
    assert_int_equal(lt_simd_init_from_env(err, sizeof err), 0);
    assert_int_equal(lt_simd_active(), LT_SIMD_SCALAR);

    /* the --simd path */
    assert_int_equal(lt_simd_set_by_name(lt_simd_name(best), err, sizeof err), 0);
    assert_int_equal(lt_simd_active(), best);
    assert_int_equal(lt_simd_set_by_name(lt_simd_name(no), err, sizeof err), -1);
    assert_int_equal(lt_simd_set_by_name("nonsense", err, sizeof err), -1);
    assert_int_equal(lt_simd_active(), best);
}

static void test_features_sane(void **state)
{
    (void)state;
    const lt_cpu_features *f = lt_cpu_get();
    assert_ptr_equal(f, lt_cpu_get()); /* cached */
    assert_true(strlen(f->vendor) < sizeof f->vendor);
    assert_true(strlen(f->brand) < sizeof f->brand);
    if (f->avx2) assert_true(f->sse2);
#if defined(__x86_64__) || defined(__i386__)
    assert_false(f->neon);
#else
    assert_false(f->sse2 || f->avx2);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_best_is_available),
        cmocka_unit_test(test_names_round_trip),
        cmocka_unit_test(test_env_override),
        cmocka_unit_test(test_features_sane),
    };
    return cmocka_run_group_tests_name("cpu", tests, NULL, NULL);
}
