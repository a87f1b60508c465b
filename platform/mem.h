/* platform/mem.h: allocation with accounting, aligned allocation, and a per-frame arena.
 *
 * Every lutra allocation goes through lt_malloc/lt_calloc/lt_free (or the aligned pair), so the
 * library can report what a frame needs (lt_mem_stats) and a firmware build can route memory to
 * its own allocator by defining LT_MALLOC, LT_FREE before building platform/mem.c, as stb does.
 * Per-frame loops take memory from an lt_arena, reset once per frame, never from malloc. */
#ifndef LT_PLATFORM_MEM_H
#define LT_PLATFORM_MEM_H

#include <stddef.h>
#include <stdint.h>

void *lt_malloc(size_t n);
void *lt_calloc(size_t count, size_t size);
void *lt_realloc(void *p, size_t n);
void lt_free(void *p);
/* align must be a power of two; the result is freed with lt_free_aligned. */
void *lt_malloc_aligned(size_t n, size_t align);
void lt_free_aligned(void *p);

typedef struct lt_mem_stats {
    size_t current;    /* bytes live now */
    size_t peak;       /* most bytes live at once since the last reset */
    uint64_t allocs;   /* allocation calls */
} lt_mem_stats;
lt_mem_stats lt_mem_get_stats(void);
void lt_mem_reset_peak(void);

/* A bump allocator over one aligned block. Allocations are 64-byte aligned (a cache line, and
 * enough for any SIMD width here). */
typedef struct lt_arena {
    unsigned char *base;
    size_t size, used, high;
} lt_arena;

int lt_arena_init(lt_arena *a, size_t size);
void lt_arena_free(lt_arena *a);
/* Returns NULL when the arena is full; the caller sizes the arena up front. */
void *lt_arena_alloc(lt_arena *a, size_t n);
void lt_arena_reset(lt_arena *a);

/* Overflow-checked size arithmetic: returns 0 and sets *out, or -1 on overflow. */
int lt_size_mul(size_t a, size_t b, size_t *out);

#endif
