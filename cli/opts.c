/* cli/opts.c: table-driven option parsing and help. */
#include "cli/opts.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "raster/raster.h"

int lt_opts_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    int d[64][64];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            int del = d[i - 1][j] + 1, ins = d[i][j - 1] + 1;
            d[i][j] = c < del ? (c < ins ? c : ins) : (del < ins ? del : ins);
        }
    return d[la][lb];
}

static const lt_opt *find(const lt_opt *opts, const char *name, size_t len, char shortname)
{
    for (const lt_opt *o = opts; o && o->name; o++) {
        if (shortname && o->shortname == shortname) return o;
        if (!shortname && strlen(o->name) == len && strncmp(o->name, name, len) == 0) return o;
    }
    return NULL;
}

static void suggest(const lt_verb_info *v, const lt_opt *opts, const char *given)
{
    const char *best = NULL;
    int bd = 3;
    for (const lt_opt *o = opts; o && o->name; o++) {
        int d = lt_opts_distance(given, o->name);
        if (d < bd) { bd = d; best = o->name; }
    }
    if (best) fprintf(stderr, "  did you mean --%s?\n", best);
    fprintf(stderr, "  see 'lutra %s --help'\n", v->name);
}

static int in_choices(const char *choices, const char *val)
{
    size_t n = strlen(val);
    for (const char *p = choices; p && *p;) {
        const char *e = strchr(p, '|');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && strncmp(p, val, n) == 0) return 1;
        p = e ? e + 1 : p + len;
    }
    return 0;
}

static int bad_value(const lt_verb_info *v, const lt_opt *o, const char *val, const char *why)
{
    fprintf(stderr, "lutra %s: bad value '%s' for --%s: %s\n  see 'lutra %s --help'\n", v->name, val,
            o->name, why, v->name);
    return -1;
}

static int set_value(const lt_verb_info *v, const lt_opt *o, const char *val)
{
    char *end;
    char why[160];
    switch (o->kind) {
    case LT_OPT_INT: {
        errno = 0;
        long x = strtol(val, &end, 10);
        if (errno || end == val || *end) return bad_value(v, o, val, "expected a whole number");
        /* limits print as integers: %g would show 1 << 20 as 1.04858e+06 */
        if (o->min < o->max && (x < o->min || x > o->max)) {
            snprintf(why, sizeof why, "must be in %.0f..%.0f", o->min, o->max);
            return bad_value(v, o, val, why);
        }
        if (x < INT_MIN || x > INT_MAX) return bad_value(v, o, val, "out of range");
        if (o->choices) {
            char canon[32];
            snprintf(canon, sizeof canon, "%ld", x);
            if (!in_choices(o->choices, canon)) {
                snprintf(why, sizeof why, "expected one of %s", o->choices);
                return bad_value(v, o, val, why);
            }
        }
        if (o->multiple > 1 && x % o->multiple != 0) {
            snprintf(why, sizeof why, "must be a multiple of %d", o->multiple);
            return bad_value(v, o, val, why);
        }
        *(int *)o->dst = (int)x;
        return 0;
    }
    case LT_OPT_DOUBLE: {
        errno = 0;
        double x = strtod(val, &end);
        if (errno || end == val || *end || !isfinite(x)) return bad_value(v, o, val, "expected a finite number");
        if (o->min < o->max && (x < o->min || x > o->max)) {
            snprintf(why, sizeof why, "must be in %.10g..%.10g", o->min, o->max);
            return bad_value(v, o, val, why);
        }
        *(double *)o->dst = x;
        return 0;
    }
    case LT_OPT_STRING:
        if (!*val) return bad_value(v, o, val, "must not be empty");
        *(const char **)o->dst = val;
        return 0;
    case LT_OPT_CHOICE:
        if (!in_choices(o->choices, val)) {
            snprintf(why, sizeof why, "expected one of %s", o->choices);
            return bad_value(v, o, val, why);
        }
        *(const char **)o->dst = val;
        return 0;
    case LT_OPT_SIZE: {
        errno = 0;
        long w = strtol(val, &end, 10);
        if (errno || end == val || (*end != 'x' && *end != 'X')) return bad_value(v, o, val, "expected WxH, e.g. 1280x720");
        const char *hs = end + 1;
        long h = strtol(hs, &end, 10);
        if (errno || end == hs || *end) return bad_value(v, o, val, "expected WxH, e.g. 1280x720");
        /* the real limit of what the value is used for: the rasterizer's unless the verb says */
        long lim = o->max > 0 ? (long)o->max : LT_RASTER_MAX_SIZE;
        if (w < 1 || h < 1 || w > lim || h > lim) {
            snprintf(why, sizeof why, "each side must be in 1..%ld", lim);
            return bad_value(v, o, val, why);
        }
        *(int *)o->dst = (int)w;
        *(int *)o->dst2 = (int)h;
        return 0;
    }
    default: return -1;
    }
}

int lt_opts_parse(const lt_verb_info *v, const lt_opt *opts, int argc, char **argv, lt_positional *pos)
{
    if (pos) pos->count = 0;
    int only_pos = 0;
    for (int i = 1; i < argc; i++) {
        char *a = argv[i];
        if (!only_pos && strcmp(a, "--") == 0) { only_pos = 1; continue; }
        if (!only_pos && (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0)) {
            lt_opts_help(v, opts);
            return 1;
        }
        if (only_pos || a[0] != '-' || a[1] == 0 || (a[1] >= '0' && a[1] <= '9')) {
            if (!pos) {
                fprintf(stderr, "lutra %s: unexpected argument '%s'\n  see 'lutra %s --help'\n", v->name, a, v->name);
                return -1;
            }
            if (pos->count >= (int)(sizeof pos->args / sizeof pos->args[0])) {
                fprintf(stderr, "lutra %s: too many arguments\n", v->name);
                return -1;
            }
            pos->args[pos->count++] = a;
            continue;
        }
        const lt_opt *o;
        const char *val = NULL;
        if (a[1] == '-') {
            const char *name = a + 2, *eq = strchr(name, '=');
            size_t len = eq ? (size_t)(eq - name) : strlen(name);
            o = find(opts, name, len, 0);
            if (eq) val = eq + 1;
            if (!o) {
                char given[64];
                snprintf(given, sizeof given, "%.*s", (int)(len < 60 ? len : 60), name);
                fprintf(stderr, "lutra %s: unknown option '--%s'\n", v->name, given);
                suggest(v, opts, given);
                return -1;
            }
        } else {
            o = a[2] == 0 ? find(opts, NULL, 0, a[1]) : NULL;
            if (!o) {
                fprintf(stderr, "lutra %s: unknown option '%s'\n  see 'lutra %s --help'\n", v->name, a, v->name);
                return -1;
            }
        }
        if (o->kind == LT_OPT_FLAG) {
            if (val) {
                fprintf(stderr, "lutra %s: --%s takes no value\n", v->name, o->name);
                return -1;
            }
            *(int *)o->dst = 1;
            continue;
        }
        if (!val) {
            if (i + 1 >= argc) {
                fprintf(stderr, "lutra %s: --%s needs a value (%s)\n  see 'lutra %s --help'\n", v->name, o->name,
                        o->metavar ? o->metavar : "VALUE", v->name);
                return -1;
            }
            val = argv[++i];
        }
        if (set_value(v, o, val) != 0) return -1;
    }
    return 0;
}

void lt_opts_help(const lt_verb_info *v, const lt_opt *opts)
{
    printf("usage: lutra %s%s%s\n\n%s\n", v->name, v->usage ? " " : "", v->usage ? v->usage : "", v->summary);
    if (opts && opts->name) printf("\noptions:\n");
    for (const lt_opt *o = opts; o && o->name; o++) {
        char left[64];
        const char *mv = o->kind == LT_OPT_FLAG ? "" : (o->metavar ? o->metavar : (o->choices ? o->choices : "VALUE"));
        if (o->shortname)
            snprintf(left, sizeof left, "-%c, --%s%s%s", o->shortname, o->name, *mv ? " " : "", mv);
        else
            snprintf(left, sizeof left, "    --%s%s%s", o->name, *mv ? " " : "", mv);
        printf("  %-30s %s\n", left, o->help ? o->help : "");
    }
    printf("  %-30s %s\n", "-h, --help", "show this help");
    if (v->example) printf("\nexample:\n  %s\n", v->example);
}

int lt_opts_ints(const char *verb, const char *opt, const char *s, int *out, int max, int lo, int hi)
{
    char buf[256], *items[32];
    snprintf(buf, sizeof buf, "%s", s);
    int n = lt_opts_split(buf, items, max < 32 ? max : 32);
    if (n <= 0) {
        fprintf(stderr, "lutra %s: --%s: expected a comma-separated list, got '%s'\n", verb, opt, s);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        char *e;
        long v = strtol(items[i], &e, 10);
        if (*e || e == items[i] || v < lo || v > hi) {
            fprintf(stderr, "lutra %s: --%s: '%s' is not an integer in %d..%d\n", verb, opt, items[i], lo, hi);
            return -1;
        }
        out[i] = (int)v;
    }
    return n;
}

int lt_opts_split(char *s, char **items, int max)
{
    int n = 0;
    for (char *p = s; p && *p && n < max;) {
        char *c = strchr(p, ',');
        if (c) *c = 0;
        if (*p) items[n++] = p;
        p = c ? c + 1 : NULL;
    }
    return n;
}
