/* cli/cmd_model_util.c: helpers shared by the model and table verbs. */
#include "cli/cmd_model.h"
#include "platform/mem.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/common.h"
#include "io/atomic.h"

void lt_text_printf(lt_text *t, const char *fmt, ...)
{
    if (t->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        size_t room = t->cap - t->n;
        int k = vsnprintf(t->p ? t->p + t->n : NULL, t->p ? room : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            t->oom = 1;
            return;
        }
        if (t->p && (size_t)k < room) {
            t->n += (size_t)k;
            return;
        }
        size_t nc = (t->cap ? t->cap * 2 : 4096) + (size_t)k;
        char *np = realloc(t->p, nc);
        if (!np) {
            t->oom = 1;
            return;
        }
        t->p = np;
        t->cap = nc;
    }
}

void lt_text_free(lt_text *t)
{
    free(t->p);
    memset(t, 0, sizeof *t);
}

int lt_text_write(const char *verb, lt_text *t, const char *path)
{
    int rc = 0;
    char err[512];
    if (t->oom) {
        lt_cli_error(verb, "out of memory while writing %s", path);
        rc = -1;
    } else if (strcmp(path, "-") == 0) {
        if (t->n && fwrite(t->p, 1, t->n, stdout) != t->n) rc = -1;
    } else if (lt_io_atomic_write_file(path, t->p ? t->p : "", t->n, err, sizeof err) != 0) {
        lt_cli_error(verb, "%s", err);
        rc = -1;
    }
    lt_text_free(t);
    return rc;
}

static int param_of(const char *name, size_t len)
{
    static const char *const names[4] = {"mu", "s", "r", "g"};
    for (int p = 0; p < 4; p++)
        if (strlen(names[p]) == len && strncmp(names[p], name, len) == 0) return p;
    return -1;
}

int lt_model_parse_res(const char *verb, const char *s, int res[4])
{
    for (int p = 0; p < 4; p++) res[p] = 0;
    if (!s) return 0;
    char *end;
    long a = strtol(s, &end, 10);
    if (end != s && (*end == 0 || *end == 'x')) {
        long b = a;
        if (*end == 'x') {
            const char *bs = end + 1;
            b = strtol(bs, &end, 10);
            if (end == bs || *end) goto bad;
        }
        if (a < 2 || a > 4096 || b < 2 || b > 4096) goto range;
        res[LT_P_MU] = (int)a, res[LT_P_S] = (int)b;
        return 0;
    }
    for (const char *p = s; *p;) {
        const char *eq = strchr(p, '=');
        if (!eq) goto bad;
        int prm = param_of(p, (size_t)(eq - p));
        if (prm < 0) goto bad;
        long v = strtol(eq + 1, &end, 10);
        if (end == eq + 1 || (*end && *end != ',')) goto bad;
        if (v < 2 || v > 4096) goto range;
        res[prm] = (int)v;
        p = *end ? end + 1 : end;
    }
    return 0;
bad:
    lt_cli_error(verb, "bad value '%s' for --res: expected N, MUxS or a list like mu=32,s=32,r=16,g=16", s);
    return -1;
range:
    lt_cli_error(verb, "bad value '%s' for --res: each resolution must be in 2..4096", s);
    return -1;
}

int lt_model_parse_fixed(const char *verb, const char *s, float fixed[4], int *mask)
{
    *mask = 0;
    for (int p = 0; p < 4; p++) fixed[p] = 0.0f;
    if (!s) return 0;
    char *end;
    for (const char *p = s; *p;) {
        const char *eq = strchr(p, '=');
        int prm = eq ? param_of(p, (size_t)(eq - p)) : -1;
        if (prm < 0) goto bad;
        double v = strtod(eq + 1, &end);
        if (end == eq + 1 || (*end && *end != ',')) goto bad;
        if (!(v >= 0.0 && v <= 1.0)) {
            lt_cli_error(verb, "bad value '%s' for --fixed: %s must be in [0, 1]", s, lt_tab_param_name(prm));
            return -1;
        }
        fixed[prm] = (float)v;
        *mask |= 1 << prm;
        p = *end ? end + 1 : end;
    }
    return 0;
bad:
    lt_cli_error(verb, "bad value '%s' for --fixed: expected a list like r=0.04,g=0 (parameters mu, s, r, g)", s);
    return -1;
}

int lt_model_bake_all(const char *verb, lt_tab t[LT_TQ_COUNT], lt_tab_format f, const int res[4], int remap, lt_pool *pool)
{
    lt_tab_spec sp[LT_TQ_COUNT];
    for (int q = 0; q < LT_TQ_COUNT; q++) {
        lt_tab_spec_full(&sp[q], q, f, res);
        sp[q].remap = remap;
    }
    char err[512];
    if (lt_tab_bake(t, sp, LT_TQ_COUNT, pool, err, sizeof err) != 0) {
        lt_cli_error(verb, "baking failed: %s", err);
        return -1;
    }
    return 0;
}

void lt_model_free_all(lt_tab t[LT_TQ_COUNT])
{
    for (int q = 0; q < LT_TQ_COUNT; q++) lt_tab_free(&t[q]);
}

int lt_model_mkdir(const char *verb, const char *dir)
{
    if (mkdir(dir, 0777) == 0 || errno == EEXIST) {
        struct stat st;
        if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) return 0;
        lt_cli_error(verb, "%s exists and is not a folder", dir);
        return -1;
    }
    lt_cli_error(verb, "cannot create folder %s: %s", dir, strerror(errno));
    return -1;
}

double *lt_model_bake_values(const char *verb, const lt_tab_spec *sp, lt_pool *pool)
{
    char err[600];
    size_t count = 1;
    for (int d = 0; d < sp->ndims; d++) count *= (size_t)sp->axis[d].res;
    double *vals = lt_malloc(count * sizeof *vals);
    if (!vals || lt_tab_bake_values(sp, vals, pool, err, sizeof err) != 0) {
        lt_cli_error(verb, "baking %s failed: %s", lt_tab_quantity_name(sp->quantity), vals ? err : "out of memory");
        lt_free(vals);
        return NULL;
    }
    return vals;
}
