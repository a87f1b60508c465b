/* Thread pool: every index runs exactly once, for any thread count; results are the same for
 * any thread count; the pool survives many jobs in a row. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "platform/mem.h"
#include "platform/threads.h"

typedef struct {
    atomic_int *hits;
    atomic_int bad_worker;
    int threads;
    uint64_t *out;
} job;

static void count_fn(void *ctx, int index, int worker)
{
    job *j = ctx;
    atomic_fetch_add(&j->hits[index], 1);
    if (worker < 0 || worker >= j->threads) atomic_store(&j->bad_worker, 1);
    uint64_t h = (uint64_t)index * 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < (index % 7) * 50; k++) h = h * 6364136223846793005ull + 1442695040888963407ull;
    j->out[index] = h;
}

static void run_once(int threads, int count, uint64_t *out)
{
    lt_pool *p = lt_pool_create(threads);
    assert_non_null(p);
    assert_int_equal(lt_pool_threads(p), threads);
    job j = {0};
    j.hits = calloc((size_t)count + 1, sizeof *j.hits);
    j.threads = threads;
    j.out = out;
    for (int rep = 0; rep < 3; rep++) {
        for (int i = 0; i < count; i++) atomic_store(&j.hits[i], 0);
        lt_pool_for(p, count, count_fn, &j);
        for (int i = 0; i < count; i++) assert_int_equal(atomic_load(&j.hits[i]), 1);
    }
    assert_int_equal(atomic_load(&j.bad_worker), 0);
    free(j.hits);
    lt_pool_destroy(p);
}

static void test_every_index_once(void **state)
{
    (void)state;
    static const int threads[] = {1, 2, 3, 4, 7, 16};
    static const int counts[] = {1, 2, 5, 64, 1000, 3601};
    for (size_t t = 0; t < sizeof threads / sizeof *threads; t++)
        for (size_t c = 0; c < sizeof counts / sizeof *counts; c++) {
            uint64_t *out = calloc((size_t)counts[c], sizeof *out);
            run_once(threads[t], counts[c], out);
            free(out);
        }
}

static void test_deterministic_any_thread_count(void **state)
{
    (void)state;
    enum { N = 2000 };
    uint64_t *ref = calloc(N, sizeof *ref), *got = calloc(N, sizeof *got);
    run_once(1, N, ref);
    for (int t = 2; t <= 8; t *= 2) {
        memset(got, 0, N * sizeof *got);
        run_once(t, N, got);
        assert_memory_equal(ref, got, N * sizeof *got);
    }
    free(ref);
    free(got);
}

static void noop(void *ctx, int index, int worker) { (void)ctx; (void)index; (void)worker; }

static void test_many_jobs_and_empty(void **state)
{
    (void)state;
    lt_pool *p = lt_pool_create(4);
    assert_non_null(p);
    for (int i = 0; i < 2000; i++) lt_pool_for(p, i % 5, noop, NULL); /* includes count 0 */
    lt_pool_destroy(p);
    lt_pool_destroy(NULL);
    assert_true(lt_cpu_online() >= 1);
    p = lt_pool_create(0);
    assert_int_equal(lt_pool_threads(p), lt_cpu_online());
    lt_pool_destroy(p);
}

/* Jobs far apart in time (the workers have gone to sleep) and jobs whose last index outlasts the
 * spin (the caller goes to sleep on the join): each index still runs exactly once, and no job
 * starts before the previous one has ended. */
typedef struct {
    atomic_int hits[8];
    atomic_int running;
    atomic_int overlap;
    int slow;
} slow_job;

static void slow_fn(void *ctx, int index, int worker)
{
    (void)worker;
    slow_job *j = ctx;
    if (atomic_fetch_add(&j->running, 1) < 0) atomic_store(&j->overlap, 1);
    atomic_fetch_add(&j->hits[index], 1);
    if (j->slow && index == 7) {
        struct timespec t = {0, 1000000}; /* 1 ms: five times the spin */
        nanosleep(&t, NULL);
    }
    atomic_fetch_sub(&j->running, 1);
}

static void test_sleep_and_wake(void **state)
{
    (void)state;
    lt_pool *p = lt_pool_create(3);
    assert_non_null(p);
    slow_job j;
    memset(&j, 0, sizeof j);
    for (int rep = 0; rep < 20; rep++) {
        j.slow = rep & 1;
        for (int i = 0; i < 8; i++) atomic_store(&j.hits[i], 0);
        lt_pool_for(p, 8, slow_fn, &j);
        assert_int_equal(atomic_load(&j.running), 0); /* every index ended before lt_pool_for returned */
        for (int i = 0; i < 8; i++) assert_int_equal(atomic_load(&j.hits[i]), 1);
        if (rep % 4 == 0) {
            struct timespec t = {0, 2000000}; /* 2 ms: the workers stop spinning and sleep */
            nanosleep(&t, NULL);
        }
    }
    assert_int_equal(atomic_load(&j.overlap), 0);
    lt_pool_destroy(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_index_once),
        cmocka_unit_test(test_deterministic_any_thread_count),
        cmocka_unit_test(test_many_jobs_and_empty),
        cmocka_unit_test(test_sleep_and_wake),
    };
    return cmocka_run_group_tests_name("threads", tests, NULL, NULL);
}
