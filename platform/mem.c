/* platform/mem.c: accounting allocator. Each block carries a small header with its size so frees
 * can be counted; the counters are atomics because the thread pool allocates from workers. */
#include "platform/mem.h"

#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifndef LT_MALLOC
#define LT_MALLOC(n) malloc(n)
#define LT_FREE(p) free(p)
#endif

#define HDR 32 /* keeps 16-byte alignment of the user pointer and room for the aligned offset */

static atomic_size_t cur, peak;
static atomic_uint_fast64_t nallocs;

static void account(size_t n, int sign)
{
    if (sign > 0) {
        size_t now = atomic_fetch_add(&cur, n) + n;
        size_t p = atomic_load(&peak);
        while (now > p && !atomic_compare_exchange_weak(&peak, &p, now)) {}
        atomic_fetch_add(&nallocs, 1);
    } else {
        atomic_fetch_sub(&cur, n);
    }
}

void *lt_malloc(size_t n)
{
    if (n > SIZE_MAX - HDR) return NULL;
    unsigned char *b = LT_MALLOC(n + HDR);
    if (!b) return NULL;
    memcpy(b, &n, sizeof n);
    account(n, 1);
    return b + HDR;
}

void *lt_calloc(size_t count, size_t size)
{
    size_t n;
    if (lt_size_mul(count, size, &n) != 0) return NULL;
    void *p = lt_malloc(n);
    if (p) memset(p, 0, n);
    return p;
}

void lt_free(void *p)
{
    if (!p) return;
    unsigned char *b = (unsigned char *)p - HDR;
    size_t n;
    memcpy(&n, b, sizeof n);
    account(n, -1);
    LT_FREE(b);
}

void *lt_realloc(void *p, size_t n)
{
    if (!p) return lt_malloc(n);
    size_t old;
    memcpy(&old, (unsigned char *)p - HDR, sizeof old);
    void *q = lt_malloc(n);
    if (!q) return NULL;
    memcpy(q, p, old < n ? old : n);
    lt_free(p);
    return q;
}

void *lt_malloc_aligned(size_t n, size_t align)
{
    if (align < sizeof(void *) || (align & (align - 1))) return NULL;
    if (n > SIZE_MAX - align) return NULL;
    unsigned char *raw = lt_malloc(n + align);
    if (!raw) return NULL;
    uintptr_t u = ((uintptr_t)raw + align) & ~(uintptr_t)(align - 1);
    unsigned char *p = (unsigned char *)u;
    memcpy(p - sizeof raw, &raw, sizeof raw); /* at least align >= sizeof(void*) bytes before p */
    return p;
}

void lt_free_aligned(void *p)
{
    if (!p) return;
    unsigned char *raw;
    memcpy(&raw, (unsigned char *)p - sizeof raw, sizeof raw);
    lt_free(raw);
}

lt_mem_stats lt_mem_get_stats(void)
{
    lt_mem_stats s = {atomic_load(&cur), atomic_load(&peak), (uint64_t)atomic_load(&nallocs)};
    return s;
}

void lt_mem_reset_peak(void) { atomic_store(&peak, atomic_load(&cur)); }

int lt_size_mul(size_t a, size_t b, size_t *out)
{
    if (a && b > SIZE_MAX / a) return -1;
    *out = a * b;
    return 0;
}

int lt_arena_init(lt_arena *a, size_t size)
{
    memset(a, 0, sizeof *a);
    a->base = lt_malloc_aligned(size ? size : 64, 64);
    if (!a->base) return -1;
    a->size = size;
    return 0;
}

void lt_arena_free(lt_arena *a)
{
    lt_free_aligned(a->base);
    memset(a, 0, sizeof *a);
}

void *lt_arena_alloc(lt_arena *a, size_t n)
{
    size_t start = (a->used + 63) & ~(size_t)63;
    if (start > a->size || n > a->size - start) return NULL;
    a->used = start + n;
    if (a->used > a->high) a->high = a->used;
    return a->base + start;
}

void lt_arena_reset(lt_arena *a) { a->used = 0; }
