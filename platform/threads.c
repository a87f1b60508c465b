/* platform/threads.c: the worker pool. One job at a time; between jobs workers spin briefly, then
 * sleep on a condition variable, and the caller joins in, so a pool of 1 runs everything on the
 * calling thread. */
#include "platform/threads.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "platform/mem.h"

/* Between jobs a worker spins on the job counter for up to LT_POOL_SPIN_NS before it sleeps on
 * the condition variable, and the caller spins the same while it waits for the last worker: a
 * frame runs several jobs back to back, and waking a sleeping core cost 16-136 us per job here
 * (docs/render.md), as much as a whole job of a small frame. */
#ifndef LT_POOL_SPIN_NS
#define LT_POOL_SPIN_NS 200000
#endif

struct lt_pool {
    int threads;
    pthread_t *tid;
    pthread_mutex_t lock;
    pthread_cond_t wake, done;
    atomic_ulong generation; /* bumped (release) after the job's fields are set */
    atomic_int quit;
    atomic_int busy;         /* workers still inside the current job */
    int sleepers;            /* workers waiting on wake (under lock) */
    int caller_waiting;      /* the caller waits on done (under lock) */
    lt_pool_fn fn;
    void *ctx;
    int count;
    atomic_int next;
};

typedef struct {
    lt_pool *p;
    int worker;
} worker_arg;

static void run_indices(lt_pool *p, lt_pool_fn fn, void *ctx, int count, int worker)
{
    for (;;) {
        int i = atomic_fetch_add_explicit(&p->next, 1, memory_order_relaxed);
        if (i >= count) break;
        fn(ctx, i, worker);
    }
}

static inline void cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__) || (defined(__arm__) && __ARM_ARCH >= 7)
    __asm__ __volatile__("yield");
#endif
}

static uint64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

/* Spins until the generation differs from seen, quit is set, or the spin time is over. */
static unsigned long spin_for_job(lt_pool *p, unsigned long seen)
{
    uint64_t t0 = now_ns();
    for (unsigned n = 0;; n++) {
        unsigned long g = atomic_load_explicit(&p->generation, memory_order_acquire);
        if (g != seen || atomic_load_explicit(&p->quit, memory_order_relaxed)) return g;
        cpu_relax();
        if ((n & 63) == 63 && now_ns() - t0 > LT_POOL_SPIN_NS) return g;
    }
}

static void *worker_main(void *arg)
{
    worker_arg wa = *(worker_arg *)arg;
    lt_free(arg);
    lt_pool *p = wa.p;
    unsigned long seen = 0;
    for (;;) {
        unsigned long g = spin_for_job(p, seen);
        if (g == seen && !atomic_load(&p->quit)) {
            pthread_mutex_lock(&p->lock);
            p->sleepers++;
            while (!atomic_load(&p->quit) && atomic_load_explicit(&p->generation, memory_order_acquire) == seen)
                pthread_cond_wait(&p->wake, &p->lock);
            p->sleepers--;
            pthread_mutex_unlock(&p->lock);
        }
        if (atomic_load(&p->quit)) break;
        seen = atomic_load_explicit(&p->generation, memory_order_acquire);
        run_indices(p, p->fn, p->ctx, p->count, wa.worker);
        if (atomic_fetch_sub_explicit(&p->busy, 1, memory_order_acq_rel) == 1) { /* the last one out */
            pthread_mutex_lock(&p->lock);
            if (p->caller_waiting) pthread_cond_signal(&p->done);
            pthread_mutex_unlock(&p->lock);
        }
    }
    return NULL;
}

int lt_cpu_online(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

lt_pool *lt_pool_create(int threads)
{
    if (threads <= 0) threads = lt_cpu_online();
    lt_pool *p = lt_calloc(1, sizeof *p);
    if (!p) return NULL;
    p->threads = threads;
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->wake, NULL);
    pthread_cond_init(&p->done, NULL);
    atomic_init(&p->next, 0);
    atomic_init(&p->generation, 0);
    atomic_init(&p->quit, 0);
    atomic_init(&p->busy, 0);
    if (threads > 1) {
        p->tid = lt_calloc((size_t)threads, sizeof *p->tid);
        if (!p->tid) { lt_pool_destroy(p); return NULL; }
    }
    for (int w = 1; w < threads; w++) {
        worker_arg *wa = lt_malloc(sizeof *wa);
        if (!wa) { p->threads = w; lt_pool_destroy(p); return NULL; }
        wa->p = p;
        wa->worker = w;
        if (pthread_create(&p->tid[w], NULL, worker_main, wa) != 0) {
            lt_free(wa);
            p->threads = w;
            lt_pool_destroy(p);
            return NULL;
        }
    }
    return p;
}

void lt_pool_destroy(lt_pool *p)
{
    if (!p) return;
    pthread_mutex_lock(&p->lock);
    atomic_store(&p->quit, 1);
    pthread_cond_broadcast(&p->wake);
    pthread_mutex_unlock(&p->lock);
    for (int w = 1; w < p->threads; w++) pthread_join(p->tid[w], NULL);
    pthread_mutex_destroy(&p->lock);
    pthread_cond_destroy(&p->wake);
    pthread_cond_destroy(&p->done);
    lt_free(p->tid);
    lt_free(p);
}

int lt_pool_threads(const lt_pool *p) { return p ? p->threads : 1; }

void lt_pool_for(lt_pool *p, int count, lt_pool_fn fn, void *ctx)
{
    if (count <= 0) return;
    if (!p || p->threads == 1 || count == 1) {
        for (int i = 0; i < count; i++) fn(ctx, i, 0);
        return;
    }
    p->fn = fn;
    p->ctx = ctx;
    p->count = count;
    atomic_store_explicit(&p->next, 0, memory_order_relaxed);
    atomic_store_explicit(&p->busy, p->threads - 1, memory_order_relaxed);
    /* a worker that reads the new generation (acquire) sees the fields above */
    atomic_fetch_add_explicit(&p->generation, 1, memory_order_release);
    pthread_mutex_lock(&p->lock);
    if (p->sleepers) pthread_cond_broadcast(&p->wake);
    pthread_mutex_unlock(&p->lock);
    run_indices(p, fn, ctx, count, 0);
    uint64_t t0 = now_ns();
    for (unsigned n = 0; atomic_load_explicit(&p->busy, memory_order_acquire) > 0; n++) {
        cpu_relax();
        if ((n & 63) == 63 && now_ns() - t0 > LT_POOL_SPIN_NS) {
            pthread_mutex_lock(&p->lock);
            p->caller_waiting = 1;
            while (atomic_load_explicit(&p->busy, memory_order_acquire) > 0) pthread_cond_wait(&p->done, &p->lock);
            p->caller_waiting = 0;
            pthread_mutex_unlock(&p->lock);
            break;
        }
    }
}
