/* platform/cpu.h: what the CPU can do. x86 features come from CPUID (and XGETBV for the OS
 * saving AVX state); NEON on ARM is known at compile time. */
#ifndef LT_PLATFORM_CPU_H
#define LT_PLATFORM_CPU_H

typedef struct lt_cpu_features {
    int sse2, sse41, avx2, fma, avx512f; /* x86 */
    int neon;                            /* ARM */
    char vendor[16];
    char brand[64];
} lt_cpu_features;

/* Detects once and caches; thread-safe after the first call from the main thread. */
const lt_cpu_features *lt_cpu_get(void);

#endif
