/* platform/threads.c: the worker pool. One job at a time; workers sleep on a condition variable
 * between jobs, and the caller joins in, so a pool of 1 runs everything on the calling thread. */
#include "platform/threads.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <unistd.h>

#include "platform/mem.h"

struct lt_pool {
    int threads;
    pthread_t *tid;
    pthread_mutex_t lock;
    pthread_cond_t wake, done;
    unsigned long generation; /* bumped for each job, under lock */
    int quit;
    int busy;                 /* workers still inside the current job */
    lt_pool_fn fn;
    void *ctx;
    int count;
    atomic_int next;
};

typedef struct { lt_pool *p; int worker; } worker_arg;

static void run_indices(lt_pool *p, lt_pool_fn fn, void *ctx, int count, int worker)
{
    for (;;) {
        int i = atomic_fetch_add_explicit(&p->next, 1, memory_order_relaxed);
        if (i >= count) break;
        fn(ctx, i, worker);
    }
}

static void *worker_main(void *arg)
{
    worker_arg wa = *(worker_arg *)arg;
    lt_free(arg);
    lt_pool *p = wa.p;
    unsigned long seen = 0;
    pthread_mutex_lock(&p->lock);
    for (;;) {
        while (!p->quit && p->generation == seen) pthread_cond_wait(&p->wake, &p->lock);
        if (p->quit) break;
        seen = p->generation;
        lt_pool_fn fn = p->fn;
        void *ctx = p->ctx;
        int count = p->count;
        pthread_mutex_unlock(&p->lock);
        run_indices(p, fn, ctx, count, wa.worker);
        pthread_mutex_lock(&p->lock);
        if (--p->busy == 0) pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->lock);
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
    p->quit = 1;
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
    pthread_mutex_lock(&p->lock);
    p->fn = fn;
    p->ctx = ctx;
    p->count = count;
    atomic_store_explicit(&p->next, 0, memory_order_relaxed);
    p->busy = p->threads - 1;
    p->generation++;
    pthread_cond_broadcast(&p->wake);
    pthread_mutex_unlock(&p->lock);
    run_indices(p, fn, ctx, count, 0);
    pthread_mutex_lock(&p->lock);
    while (p->busy > 0) pthread_cond_wait(&p->done, &p->lock);
    pthread_mutex_unlock(&p->lock);
}
