/* platform/simd_backend.h: which SIMD backends this build holds, which the CPU can run, and
 * the one in use. The active backend is the best available unless LUTRA_SIMD or
 * lt_simd_set() (the --simd flag) overrides it. */
#ifndef LT_PLATFORM_SIMD_BACKEND_H
#define LT_PLATFORM_SIMD_BACKEND_H

typedef enum lt_simd_backend {
    LT_SIMD_SCALAR = 0,
    LT_SIMD_SSE2,
    LT_SIMD_AVX2,
    LT_SIMD_NEON,
    LT_SIMD_COUNT
} lt_simd_backend;

const char *lt_simd_name(lt_simd_backend b);
/* Parses "scalar", "sse2", "avx2" or "neon"; returns -1 for anything else. */
int lt_simd_parse(const char *name);
int lt_simd_lanes(lt_simd_backend b);
/* Compiled into this build. */
int lt_simd_compiled(lt_simd_backend b);
/* Compiled in and runnable on this CPU. */
int lt_simd_available(lt_simd_backend b);
lt_simd_backend lt_simd_best(void);
/* The backend in use: LUTRA_SIMD if set (checked on first call), else the best. */
lt_simd_backend lt_simd_active(void);
/* Overrides the active backend. Returns 0, or -1 with a message in err (size n) if the name is
 * unknown or the backend is not available here. */
int lt_simd_set_by_name(const char *name, char *err, unsigned long n);
void lt_simd_set(lt_simd_backend b);
/* Reads LUTRA_SIMD; returns 0 or -1 with a message (bad value) in err. */
int lt_simd_init_from_env(char *err, unsigned long n);

/* LT_SIMD_PICK(b, fn): the backend-b twin of a kernel compiled once per backend (a *.simd.c
 * entry point fn_scalar, fn_sse2, fn_avx2, fn_neon), as a function designator, falling back to
 * fn_scalar for a backend this build lacks:  LT_SIMD_PICK(be, lt_si_shade_k)(t, m, n, ...).
 * Only the backends of the build (LT_HAVE_*) are named, so the others need not exist; b is
 * evaluated up to three times, so pass a variable. */
#define LT_SIMD_PICK(b, fn) (LT_SIMD_PICK_SSE2_(b, fn) LT_SIMD_PICK_AVX2_(b, fn) LT_SIMD_PICK_NEON_(b, fn)((void)(b), fn##_scalar))
#ifdef LT_HAVE_SSE2
#define LT_SIMD_PICK_SSE2_(b, fn) (b) == LT_SIMD_SSE2 ? fn##_sse2:
#else
#define LT_SIMD_PICK_SSE2_(b, fn)
#endif
#ifdef LT_HAVE_AVX2
#define LT_SIMD_PICK_AVX2_(b, fn) (b) == LT_SIMD_AVX2 ? fn##_avx2:
#else
#define LT_SIMD_PICK_AVX2_(b, fn)
#endif
#ifdef LT_HAVE_NEON
#define LT_SIMD_PICK_NEON_(b, fn) (b) == LT_SIMD_NEON ? fn##_neon:
#else
#define LT_SIMD_PICK_NEON_(b, fn)
#endif

/* LT_SIMD_EACH(X): X(scalar) X(sse2) ... for the backends of this build, e.g. the declarations a
 * dispatcher needs of each twin:  #define DECL(b) void lt_x_k_##b(int n);  LT_SIMD_EACH(DECL) */
#define LT_SIMD_EACH(X) X(scalar) LT_SIMD_EACH_SSE2_(X) LT_SIMD_EACH_AVX2_(X) LT_SIMD_EACH_NEON_(X)
#ifdef LT_HAVE_SSE2
#define LT_SIMD_EACH_SSE2_(X) X(sse2)
#else
#define LT_SIMD_EACH_SSE2_(X)
#endif
#ifdef LT_HAVE_AVX2
#define LT_SIMD_EACH_AVX2_(X) X(avx2)
#else
#define LT_SIMD_EACH_AVX2_(X)
#endif
#ifdef LT_HAVE_NEON
#define LT_SIMD_EACH_NEON_(X) X(neon)
#else
#define LT_SIMD_EACH_NEON_(X)
#endif

#endif
