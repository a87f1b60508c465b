/* platform/simd_backend.c: backend availability and selection. */
#include "platform/simd_backend.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/cpu.h"

static const char *const names[LT_SIMD_COUNT] = {"scalar", "sse2", "avx2", "neon"};
static const int lanes[LT_SIMD_COUNT] = {4, 4, 8, 4};
static int active = -1;

const char *lt_simd_name(lt_simd_backend b) { return (unsigned)b < LT_SIMD_COUNT ? names[b] : "?"; }
int lt_simd_lanes(lt_simd_backend b) { return (unsigned)b < LT_SIMD_COUNT ? lanes[b] : 0; }

int lt_simd_parse(const char *name)
{
    for (int i = 0; i < LT_SIMD_COUNT; i++)
        if (name && strcmp(name, names[i]) == 0) return i;
    return -1;
}

int lt_simd_compiled(lt_simd_backend b)
{
    switch (b) {
    case LT_SIMD_SCALAR: return 1;
#ifdef LT_HAVE_SSE2
    case LT_SIMD_SSE2: return 1;
#endif
#ifdef LT_HAVE_AVX2
    case LT_SIMD_AVX2: return 1;
#endif
#ifdef LT_HAVE_NEON
    case LT_SIMD_NEON: return 1;
#endif
    default: return 0;
    }
}

int lt_simd_available(lt_simd_backend b)
{
    const lt_cpu_features *f = lt_cpu_get();
    if (!lt_simd_compiled(b)) return 0;
    switch (b) {
    case LT_SIMD_SCALAR: return 1;
    case LT_SIMD_SSE2: return f->sse2;
    case LT_SIMD_AVX2: return f->avx2 && f->fma;
    case LT_SIMD_NEON: return f->neon;
    default: return 0;
    }
}

lt_simd_backend lt_simd_best(void)
{
    static const lt_simd_backend order[] = {LT_SIMD_AVX2, LT_SIMD_NEON, LT_SIMD_SSE2};
    for (size_t i = 0; i < sizeof order / sizeof order[0]; i++)
        if (lt_simd_available(order[i])) return order[i];
    return LT_SIMD_SCALAR;
}

int lt_simd_set_by_name(const char *name, char *err, unsigned long n)
{
    int b = lt_simd_parse(name);
    if (b < 0) {
        snprintf(err, n, "unknown SIMD backend '%s' (expected scalar, sse2, avx2 or neon)", name);
        return -1;
    }
    if (!lt_simd_available((lt_simd_backend)b)) {
        snprintf(err, n, "SIMD backend '%s' is not %s", name,
                 lt_simd_compiled((lt_simd_backend)b) ? "supported by this CPU" : "compiled into this build");
        return -1;
    }
    active = b;
    return 0;
}

void lt_simd_set(lt_simd_backend b) { active = (int)b; }

int lt_simd_init_from_env(char *err, unsigned long n)
{
    const char *e = getenv("LUTRA_SIMD");
    if (!e || !*e) return 0;
    if (lt_simd_set_by_name(e, err, n) != 0) {
        char tmp[256];
        snprintf(tmp, sizeof tmp, "LUTRA_SIMD: %s", err);
        snprintf(err, n, "%s", tmp);
        return -1;
    }
    return 0;
}

lt_simd_backend lt_simd_active(void)
{
    if (active < 0) {
        char err[256];
        if (lt_simd_init_from_env(err, sizeof err) != 0 || active < 0) active = (int)lt_simd_best();
    }
    return (lt_simd_backend)active;
}
