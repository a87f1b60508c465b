/* platform/cpu.c: CPUID-based feature detection (x86) and compile-time NEON (ARM). */
#include "platform/cpu.h"

#include <string.h>

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>

static unsigned long long xgetbv0(void)
{
    unsigned int lo, hi;
    __asm__ volatile(".byte 0x0f, 0x01, 0xd0" : "=a"(lo), "=d"(hi) : "c"(0));
    return ((unsigned long long)hi << 32) | lo;
}

static void detect(lt_cpu_features *f)
{
    unsigned int a, b, c, d;
    if (!__get_cpuid(0, &a, &b, &c, &d)) return;
    unsigned int max_leaf = a;
    memcpy(f->vendor + 0, &b, 4);
    memcpy(f->vendor + 4, &d, 4);
    memcpy(f->vendor + 8, &c, 4);
    f->vendor[12] = 0;
    __get_cpuid(1, &a, &b, &c, &d);
    f->sse2 = (d >> 26) & 1;
    f->sse41 = (c >> 19) & 1;
    int osxsave = (c >> 27) & 1, avx = (c >> 28) & 1, fma = (c >> 12) & 1;
    unsigned long long xcr0 = osxsave ? xgetbv0() : 0;
    int os_avx = (xcr0 & 6) == 6, os_avx512 = (xcr0 & 0xe6) == 0xe6;
    if (max_leaf >= 7) {
        __cpuid_count(7, 0, a, b, c, d);
        f->avx2 = avx && os_avx && ((b >> 5) & 1);
        f->avx512f = os_avx512 && ((b >> 16) & 1);
    }
    f->fma = fma && os_avx;
    unsigned int ext = 0;
    __get_cpuid(0x80000000, &ext, &b, &c, &d);
    if (ext >= 0x80000004) {
        unsigned int regs[12];
        for (unsigned int i = 0; i < 3; i++)
            __get_cpuid(0x80000002 + i, &regs[4 * i], &regs[4 * i + 1], &regs[4 * i + 2], &regs[4 * i + 3]);
        memcpy(f->brand, regs, 48);
        f->brand[48] = 0;
        for (int i = 47; i >= 0 && (f->brand[i] == ' ' || f->brand[i] == 0); i--) f->brand[i] = 0;
    }
}
#else
static void detect(lt_cpu_features *f)
{
#if defined(__ARM_NEON) || defined(__ARM_NEON__)
    f->neon = 1;
#endif
    strcpy(f->vendor, "arm");
}
#endif

const lt_cpu_features *lt_cpu_get(void)
{
    static lt_cpu_features f;
    static int done;
    if (!done) {
        detect(&f);
        done = 1;
    }
    return &f;
}
