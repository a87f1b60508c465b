/* cli/common.h: what every verb shares: the --simd and --threads options, error reporting,
 * and the subverb dispatcher. */
#ifndef LT_CLI_COMMON_H
#define LT_CLI_COMMON_H

#include <stddef.h>

#include "cli/opts.h"

#define LT_VERB(name, fn, summary) int fn(int argc, char **argv);
#include "cli/verbs.def"
#undef LT_VERB

typedef struct lt_cli_common {
    const char *simd; /* NULL: LUTRA_SIMD or the best available */
    int threads;      /* 0: online cores */
    int quiet;
} lt_cli_common;

/* Option-table entries for the common options; splice into a verb's table with
 * LT_CLI_COMMON_OPTS(&common). */
#define LT_CLI_COMMON_OPTS(c)                                                                   \
    {.name = "simd", .kind = LT_OPT_CHOICE, .dst = &(c)->simd, .metavar = "B",                  \
     .help = "SIMD backend: scalar|sse2|avx2|neon (default: best)", .choices = "scalar|sse2|avx2|neon"}, \
    {.name = "threads", .kind = LT_OPT_INT, .dst = &(c)->threads, .metavar = "N",               \
     .help = "worker threads (default: LUTRA_THREADS, else online cores)", .min = 1, .max = 256},                   \
    {.name = "quiet", .kind = LT_OPT_FLAG, .dst = &(c)->quiet, .help = "no progress output"}

/* The --reflect option of the verbs that build si tables (render, error, budget, report, bench,
 * tables): how L_spec is read (render/si.h lt_si_reflect). var: const char ** defaulting to "taps". */
#define LT_CLI_REFLECT_OPT(var)                                                                 \
    {.name = "reflect", .kind = LT_OPT_CHOICE, .dst = (var), .metavar = "D",                    \
     .help = "si: L_spec read along the lobe's centroid at its width by two taps (taps), by one (width), "  \
             "at the material's level along the centroid, the dominant direction or the mirror one",      \
     .choices = "taps|width|centroid|dominant|mirror"}
/* lt_si_reflect of that option's value (NULL: the default, taps). */
int lt_cli_reflect(const char *s);
/* The --env-diffuse option (render/si.h lt_si_diffuse): L_ms and L_d from small maps or SH9.
 * var: const char ** defaulting to "map". */
#define LT_CLI_DIFFUSE_OPT(var)                                                                 \
    {.name = "env-diffuse", .kind = LT_OPT_CHOICE, .dst = (var), .metavar = "D",                \
     .help = "si: L_ms and L_d from small prefiltered maps (default) or SH9", .choices = "map|sh9"}
int lt_cli_diffuse(const char *s); /* lt_si_diffuse of that value (NULL: map) */

/* Applies --simd (or LUTRA_SIMD) and checks LUTRA_THREADS. Returns 0, or prints why to stderr and
 * returns -1 (a usage error: exit 2). */
int lt_cli_apply_common(const char *verb, const lt_cli_common *c);
/* Threads to use: --threads, else LUTRA_THREADS, else the online core count. */
int lt_cli_threads(const lt_cli_common *c);
#define LT_CLI_MAX_THREADS 256
/* LUTRA_THREADS: 0 when unset or empty, the count when it is a whole number in
 * 1..LT_CLI_MAX_THREADS, else -1 with why in err. */
int lt_cli_env_threads(char *err, size_t errn);

/* Prints "lutra VERB: message" to stderr. */
void lt_cli_error(const char *verb, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

typedef struct lt_subverb {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *summary;
} lt_subverb;
/* Dispatches argv[1] to a subverb ("lutra tables build ..."); argv passed on starts at the
 * subverb, whose argv[0] becomes "tables build". Unknown subverbs get an error naming them. */
int lt_cli_subverbs(const char *verb, const lt_subverb *subs, int argc, char **argv);

#endif
