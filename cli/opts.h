/* cli/opts.h: one option parser for every verb, driven by a table of descriptors (sokol style:
 * a zeroed field means the default). It prints `lutra VERB --help` from the same table, and names
 * any unknown or malformed flag with a suggestion, so no verb parses argv by hand.
 *
 *   static const lt_opt opts[] = {
 *       {"size", LT_OPT_SIZE, &o.w, "WxH", "image size", .dst2 = &o.h},
 *       {"threads", LT_OPT_INT, &o.threads, "N", "worker threads", .min = 1, .max = 256},
 *       {0}};
 *   int rc = lt_opts_parse(&verb, opts, argc, argv);   // verb: name, usage line, summary
 */
#ifndef LT_CLI_OPTS_H
#define LT_CLI_OPTS_H

typedef enum lt_opt_kind {
    LT_OPT_FLAG = 1, /* int *, set to 1 */
    LT_OPT_INT,      /* int *, range-checked when min < max; one of .choices ("32|64") when set;
                        a multiple of .multiple when > 1 */
    LT_OPT_DOUBLE,   /* double *, finite, range-checked when min < max */
    LT_OPT_STRING,   /* const char **, points into argv */
    LT_OPT_SIZE,     /* int *w (dst) and int *h (dst2), "WxH", each in 1..max (default
                        LT_RASTER_MAX_SIZE, 16384) */
    LT_OPT_CHOICE,   /* const char **, must be one of the '|'-separated words in .choices */
} lt_opt_kind;

typedef struct lt_opt {
    const char *name; /* long name without dashes */
    lt_opt_kind kind;
    void *dst;
    const char *metavar;
    const char *help;
    void *dst2;
    double min, max;
    const char *choices;
    char shortname; /* e.g. 'o' for -o */
    int multiple;   /* LT_OPT_INT: the value must be a multiple of this (2: even sphere segments) */
} lt_opt;

typedef struct lt_verb_info {
    const char *name;    /* "render" or "tables build" */
    const char *usage;   /* the arguments part of the usage line */
    const char *summary; /* one paragraph */
    const char *example; /* optional example command */
} lt_verb_info;

typedef struct lt_positional {
    int count;
    char *args[32];
} lt_positional;

/* Returns 0 when parsed, 1 when --help was printed (the verb should exit 0), and -1 after
 * printing an error to stderr (the verb should exit 2). Positional arguments are collected into
 * pos (may be NULL when the verb takes none, in which case any positional is an error). */
int lt_opts_parse(const lt_verb_info *verb, const lt_opt *opts, int argc, char **argv, lt_positional *pos);
void lt_opts_help(const lt_verb_info *verb, const lt_opt *opts);

/* Comma-separated list helper: splits s (modified in place) into at most max items. */
int lt_opts_split(char *s, char **items, int max);
/* A comma-separated list of integers in lo..hi into out (at most max, <= 32): returns the count,
 * or -1 after printing "lutra VERB: --OPT: ..." naming the bad item. */
int lt_opts_ints(const char *verb, const char *opt, const char *s, int *out, int max, int lo, int hi);
/* Edit distance, for "did you mean". */
int lt_opts_distance(const char *a, const char *b);

#endif
