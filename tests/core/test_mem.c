/* Accounting allocator, aligned allocation, arena and overflow checks. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdint.h>
#include <string.h>

#include "platform/clock.h"
#include "platform/mem.h"

static void test_accounting(void **state)
{
    (void)state;
    lt_mem_stats s0 = lt_mem_get_stats();
    void *a = lt_malloc(1000), *b = lt_calloc(10, 100);
    assert_non_null(a);
    assert_non_null(b);
    for (int i = 0; i < 1000; i++) assert_int_equal(((unsigned char *)b)[i], 0);
    lt_mem_stats s1 = lt_mem_get_stats();
    assert_int_equal(s1.current - s0.current, 2000);
    assert_true(s1.peak >= s1.current);
    a = lt_realloc(a, 5000);
    assert_int_equal(lt_mem_get_stats().current - s0.current, 6000);
    lt_free(a);
    lt_free(b);
    assert_int_equal(lt_mem_get_stats().current, s0.current);
    assert_null(lt_calloc(SIZE_MAX / 2, 4));
    assert_null(lt_malloc(SIZE_MAX));
}

static void test_aligned(void **state)
{
    (void)state;
    size_t before = lt_mem_get_stats().current;
    for (size_t al = 8; al <= 4096; al *= 2) {
        unsigned char *p = lt_malloc_aligned(777, al);
        assert_non_null(p);
        assert_int_equal((uintptr_t)p % al, 0);
        memset(p, 0xab, 777);
        lt_free_aligned(p);
    }
    assert_null(lt_malloc_aligned(16, 3));
    assert_int_equal(lt_mem_get_stats().current, before);
}

static void test_arena(void **state)
{
    (void)state;
    lt_arena a;
    assert_int_equal(lt_arena_init(&a, 1000), 0);
    void *p = lt_arena_alloc(&a, 100), *q = lt_arena_alloc(&a, 100);
    assert_non_null(p);
    assert_non_null(q);
    assert_int_equal((uintptr_t)p % 64, 0);
    assert_int_equal((uintptr_t)q % 64, 0);
    assert_true((unsigned char *)q >= (unsigned char *)p + 100);
    assert_null(lt_arena_alloc(&a, 2000));
    assert_null(lt_arena_alloc(&a, SIZE_MAX));
    lt_arena_reset(&a);
    assert_ptr_equal(lt_arena_alloc(&a, 10), p);
    assert_true(a.high >= 228);
    lt_arena_free(&a);
    size_t out;
    assert_int_equal(lt_size_mul(SIZE_MAX, 2, &out), -1);
    assert_int_equal(lt_size_mul(1 << 20, 1 << 10, &out), 0);
    assert_int_equal(out, (size_t)1 << 30);
}

static void test_clock_monotonic(void **state)
{
    (void)state;
    uint64_t t0 = lt_clock_ns(), prev = t0;
    for (int i = 0; i < 10000; i++) {
        uint64_t t = lt_clock_ns();
        assert_true(t >= prev);
        prev = t;
    }
    assert_true(lt_clock_ms_since(t0) >= 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_accounting),
        cmocka_unit_test(test_aligned),
        cmocka_unit_test(test_arena),
        cmocka_unit_test(test_clock_monotonic),
    };
    return cmocka_run_group_tests_name("mem", tests, NULL, NULL);
}
