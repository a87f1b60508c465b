/* platform/threads.h: a pthreads worker pool with a dynamic parallel-for.
 *
 * lt_pool_for hands out indices 0..count-1 one at a time from an atomic counter, so threads take
 * tiles as they free up. Each index runs exactly once. Results are deterministic for any thread
 * count as long as the callback writes only to data owned by its index (a tile), which is how
 * every caller in lutra uses it. The calling thread works too, as worker 0. */
#ifndef LT_PLATFORM_THREADS_H
#define LT_PLATFORM_THREADS_H

typedef struct lt_pool lt_pool;

/* fn(ctx, index, worker): worker is in 0..threads-1, handy for per-thread scratch. */
typedef void (*lt_pool_fn)(void *ctx, int index, int worker);

/* threads <= 0 means the number of online cores. Returns NULL if threads cannot start. */
lt_pool *lt_pool_create(int threads);
void lt_pool_destroy(lt_pool *p);
int lt_pool_threads(const lt_pool *p);
void lt_pool_for(lt_pool *p, int count, lt_pool_fn fn, void *ctx);
int lt_cpu_online(void);

#endif
