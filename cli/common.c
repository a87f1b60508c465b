/* cli/common.c: shared verb plumbing. */
#include "cli/common.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/simd_backend.h"
#include "platform/threads.h"
#include "render/si.h"

void lt_cli_error(const char *verb, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "lutra %s: ", verb);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int lt_cli_env_threads(char *err, size_t errn)
{
    const char *e = getenv("LUTRA_THREADS");
    if (!e || !*e) return 0;
    char *end;
    errno = 0;
    long v = strtol(e, &end, 10);
    if (errno || end == e || *end || v < 1 || v > LT_CLI_MAX_THREADS) {
        snprintf(err, errn, "LUTRA_THREADS='%.40s': expected a whole number of threads in 1..%d (or leave it unset)", e,
                 LT_CLI_MAX_THREADS);
        return -1;
    }
    return (int)v;
}

int lt_cli_apply_common(const char *verb, const lt_cli_common *c)
{
    char err[256];
    if (lt_cli_env_threads(err, sizeof err) < 0) {
        lt_cli_error(verb, "%s", err);
        return -1;
    }
    if (lt_simd_init_from_env(err, sizeof err) != 0) {
        lt_cli_error(verb, "%s", err);
        return -1;
    }
    if (c && c->simd && lt_simd_set_by_name(c->simd, err, sizeof err) != 0) {
        lt_cli_error(verb, "--simd: %s", err);
        return -1;
    }
    return 0;
}

int lt_cli_threads(const lt_cli_common *c)
{
    if (c && c->threads > 0) return c->threads;
    char err[160];
    int e = lt_cli_env_threads(err, sizeof err); /* a bad value was refused by lt_cli_apply_common */
    return e > 0 ? e : lt_cpu_online();
}

int lt_cli_subverbs(const char *verb, const lt_subverb *subs, int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        FILE *out = argc < 2 ? stderr : stdout;
        fprintf(out, "usage: lutra %s <subverb> [options]\n\nsubverbs:\n", verb);
        for (const lt_subverb *s = subs; s->name; s++) fprintf(out, "  %-12s %s\n", s->name, s->summary);
        fprintf(out, "\n'lutra %s <subverb> --help' shows each one's options.\n", verb);
        return argc < 2 ? 2 : 0;
    }
    for (const lt_subverb *s = subs; s->name; s++) {
        if (strcmp(argv[1], s->name) == 0) {
            char name[64];
            snprintf(name, sizeof name, "%s %s", verb, s->name);
            argv[1] = name;
            return s->fn(argc - 1, argv + 1);
        }
    }
    lt_cli_error(verb, "unknown subverb '%s'; see 'lutra %s --help'", argv[1], verb);
    return 2;
}

int lt_cli_reflect(const char *s)
{
    if (s && strcmp(s, "mirror") == 0) return LT_SI_REFLECT_MIRROR;
    if (s && strcmp(s, "dominant") == 0) return LT_SI_REFLECT_DOMINANT;
    if (s && strcmp(s, "centroid") == 0) return LT_SI_REFLECT_CENTROID;
    if (s && strcmp(s, "width") == 0) return LT_SI_REFLECT_WIDTH;
    return LT_SI_REFLECT_TAPS;
}
int lt_cli_diffuse(const char *s) { return s && strcmp(s, "sh9") == 0 ? LT_SI_DIFFUSE_SH9 : LT_SI_DIFFUSE_MAP; }
