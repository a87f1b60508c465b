/* firmware/fw_platform.c: the platform/ pieces a bare-metal build replaces (docs/firmware.md), by
 * link substitution: platform/mem.c and platform/simd_backend.c are not linked.
 *   - allocation: a static arena, bump only (lt_free does nothing): the core's only allocation on
 *     the firmware is lt_sifx_view_blobs' per-material records, made once; nothing calls malloc;
 *   - SIMD: the scalar backend, always (no CPU detection, no environment);
 *   - threads: none (the firmware calls the per-pixel kernels itself, platform/threads.c is not
 *     linked);
 *   - start-up: the vector table and the reset handler (.bss cleared here; .data is loaded by
 *     qemu's ELF loader at its address), then main and its status through semihosting;
 *   - output: ARM semihosting calls (console, file, exit), made here directly (see below). */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "fw_platform.h"

#ifndef FW_ARENA_BYTES
#define FW_ARENA_BYTES (64 * 1024) /* figures.sh subtracts it from .bss */
#endif
static _Alignas(64) unsigned char arena[FW_ARENA_BYTES];
static size_t used;

size_t fw_arena_used(void);
size_t fw_arena_used(void) { return used; }

void *lt_malloc_aligned(size_t n, size_t align)
{
    if (align < 8) align = 8;
    size_t o = (used + align - 1) & ~(align - 1);
    if (o > sizeof arena || n > sizeof arena - o) return NULL;
    used = o + n;
    return arena + o;
}
void *lt_malloc(size_t n) { return lt_malloc_aligned(n, 8); }
void *lt_calloc(size_t count, size_t size)
{
    if (size && count > (size_t)-1 / size) return NULL;
    void *p = lt_malloc(count * size);
    if (p) memset(p, 0, count * size);
    return p;
}
void lt_free(void *p) { (void)p; }
void lt_free_aligned(void *p) { (void)p; }

lt_simd_backend lt_simd_active(void) { return LT_SIMD_SCALAR; }

/* ---- ARM semihosting (the debugger's, or qemu's, file and console calls) ----
 * Called directly, not through newlib's rdimon: rdimon's _write and _close set up newlib's stdio
 * first (__sinit), which allocates its FILE records with malloc. */
static int semi(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
void fw_puts(const char *s) { semi(0x04, s); } /* SYS_WRITE0 */
int fw_create(const char *path)
{
    const uint32_t a[3] = {(uint32_t)(uintptr_t)path, 5 /* "wb" */, (uint32_t)strlen(path)};
    return semi(0x01, a); /* SYS_OPEN: a handle, or -1 */
}
int fw_write(int fd, const void *p, size_t n)
{
    const uint32_t a[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)p, (uint32_t)n};
    return semi(0x05, a) == 0 ? 0 : -1; /* SYS_WRITE returns the bytes not written */
}
int fw_close(int fd)
{
    const uint32_t a[1] = {(uint32_t)fd};
    return semi(0x02, a);
}
void fw_exit(int status)
{
    const uint32_t a[2] = {0x20026u /* ADP_Stopped_ApplicationExit */, (uint32_t)status};
    semi(0x20, a); /* SYS_EXIT_EXTENDED: qemu exits with status */
    for (;;) {
    }
}

/* No heap: newlib's malloc takes its memory from _sbrk, so this one proves at run time that
 * nothing allocated (libc's snprintf is linked for the core's error messages, and with it malloc). */
void *_sbrk(ptrdiff_t incr);
void *_sbrk(ptrdiff_t incr)
{
    (void)incr;
    fw_puts("fw: FAIL: something called malloc (_sbrk)\n");
    fw_exit(3);
    return (void *)-1;
}

/* ---- start-up ---- */
extern int main(void);
extern unsigned char __bss_start__[], __bss_end__[], __stack_top[], __stack_bottom[];
void fw_reset(void);
void fw_fault(void);
size_t fw_stack_used(void);

#define PAINT 0x5au
/* the stack's high-water mark: the bytes below the top that no longer hold the paint */
size_t fw_stack_used(void)
{
    const unsigned char *p = __stack_bottom;
    while (p < __stack_top && *p == PAINT) p++;
    return (size_t)(__stack_top - p);
}

void fw_reset(void)
{
    memset(__bss_start__, 0, (size_t)(__bss_end__ - __bss_start__));
    /* paint the stack below this frame (256 bytes of margin for memset's and this one) */
    volatile unsigned char here = 0;
    uintptr_t sp = (uintptr_t)&here - 256;
    memset(__stack_bottom, PAINT, (size_t)(sp - (uintptr_t)__stack_bottom));
    fw_exit(main());
}
void fw_fault(void)
{
    for (;;) {
    }
}

/* initial SP, reset, NMI, HardFault, MemManage, BusFault, UsageFault */
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)__stack_top, fw_reset, fw_fault, fw_fault, fw_fault, fw_fault, fw_fault,
};
