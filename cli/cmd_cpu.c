/* cli/cmd_cpu.c: `lutra cpu`, the detected features and the backend chosen. */
#include <stdio.h>

#include "cli/common.h"
#include "platform/cpu.h"
#include "platform/simd_backend.h"
#include "platform/threads.h"

int lt_cmd_cpu(int argc, char **argv)
{
    lt_cli_common c = {0};
    static const lt_verb_info v = {"cpu", "[--simd B]",
                                   "Prints the CPU's SIMD features (CPUID on x86, compile time on ARM), the\n"
                                   "backends this build holds, and the one lutra would use.",
                                   "LUTRA_SIMD=scalar lutra cpu"};
    const lt_opt opts[] = {{"simd", LT_OPT_CHOICE, &c.simd, "B", "pretend this backend was asked for",
                            .choices = "scalar|sse2|avx2|neon"},
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("cpu", &c) != 0) return 2;
    const lt_cpu_features *f = lt_cpu_get();
    printf("arch:     %s\n", LT_ARCH);
    if (f->vendor[0]) printf("vendor:   %s\n", f->vendor);
    if (f->brand[0]) printf("model:    %s\n", f->brand);
    printf("features:%s%s%s%s%s%s\n", f->sse2 ? " SSE2" : "", f->sse41 ? " SSE4.1" : "", f->avx2 ? " AVX2" : "",
           f->fma ? " FMA" : "", f->avx512f ? " AVX-512F" : "", f->neon ? " NEON" : "");
    printf("cores:    %d online\n", lt_cpu_online());
    printf("backends:");
    for (int b = 0; b < LT_SIMD_COUNT; b++)
        if (lt_simd_compiled((lt_simd_backend)b))
            printf(" %s%s", lt_simd_name((lt_simd_backend)b), lt_simd_available((lt_simd_backend)b) ? "" : "(unsupported)");
    printf("\n");
    lt_simd_backend a = lt_simd_active();
    printf("backend:  %s (%d lanes)\n", lt_simd_name(a), lt_simd_lanes(a));
    return 0;
}
