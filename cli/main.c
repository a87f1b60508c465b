/* cli/main.c: the lutra command: dispatches to the verbs listed in cli/verbs.def. */
#include <stdio.h>
#include <string.h>

#include "cli/common.h"

typedef struct { const char *name; int (*fn)(int, char **); const char *summary; } verb;

static const verb verbs[] = {
#define LT_VERB(name, fn, summary) {name, fn, summary},
#include "cli/verbs.def"
#undef LT_VERB
};
static const int nverbs = (int)(sizeof verbs / sizeof verbs[0]);

static void usage(FILE *out)
{
    fprintf(out, "usage: lutra <verb> [options]\n\n"
                 "lutra is a tile-based CPU software rasterizer that shades the Imageworks model\n"
                 "under environment lighting, by Split Integral tables or by importance sampling,\n"
                 "and measures the speed/accuracy trade between them.\n\nverbs:\n");
    for (int i = 0; i < nverbs; i++) fprintf(out, "  %-10s %s\n", verbs[i].name, verbs[i].summary);
    fprintf(out, "\n'lutra <verb> --help' shows a verb's options. 'lutra --version' prints the version.\n"
                 "LUTRA_SIMD=scalar|sse2|avx2|neon overrides the SIMD backend, as --simd does.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("lutra %s (%s, %s)\n", LT_VERSION, LT_GITREV, LT_ARCH);
        return 0;
    }
    for (int i = 0; i < nverbs; i++)
        if (strcmp(argv[1], verbs[i].name) == 0) return verbs[i].fn(argc - 1, argv + 1);
    fprintf(stderr, "lutra: unknown verb '%s'\n", argv[1]);
    for (int i = 0; i < nverbs; i++)
        if (lt_opts_distance(argv[1], verbs[i].name) <= 2) fprintf(stderr, "  did you mean '%s'?\n", verbs[i].name);
    fprintf(stderr, "  see 'lutra --help'\n");
    return 2;
}
