/* cli/cmd_tables_error.c: `lutra tables error`: measured error of every table x format x
 * resolution against double-precision quadrature, at the grid points and at random off-grid
 * points (quantization plus interpolation). */
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "platform/mem.h"
#include "shading/model.h"

/* splitmix64: a fixed, portable stream. */
static uint64_t rng_next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double rng_u(uint64_t *s) { return (double)(rng_next(s) >> 11) * (1.0 / 9007199254740992.0); }

typedef struct refset {
    int q;
    long n;
    double *p; /* n x 4 parameters */
    double *v; /* n reference values */
    /* grouping for the shared-quadrature references */
    int groups, per;  /* groups of `per` points sharing (mu, s) or s */
    atomic_int fail;
} refset;

/* Uncompressed quadrature nodes (the reference uses the full node set). */
static size_t full_nodes(double mu, double s, double **c, double **w, size_t *cap)
{
    for (;;) {
        size_t n = lt_model_ss_nodes(mu, s, *c, *w, *cap);
        if (n <= *cap) return n;
        size_t nc = n + 1024;
        double *a = lt_realloc(*c, nc * sizeof **c), *b = a ? lt_realloc(*w, nc * sizeof **w) : NULL;
        if (a) *c = a;
        if (b) *w = b;
        if (!a || !b) return 0;
        *cap = nc;
    }
}

static double fsum(lt_nk nk, const double *c, const double *w, size_t n)
{
    double s = 0.0;
    for (size_t j = 0; j < n; j++) s += w[j] * lt_fresnel_conductor(nk, c[j]);
    return s;
}

static void ref_point(void *ctx, int i, int worker)
{
    (void)worker;
    refset *r = ctx;
    r->v[i] = lt_tab_eval(r->q, &r->p[4 * (size_t)i]);
}

/* Ess: group i = one (mu, s) and `per` (r, g). D0: one (mu, s) with `per` r; its s is shared by
 * blocks of 10 groups whose E_avg was computed first (stored in v[] of the block's first point,
 * see below). */
typedef struct grpctx {
    refset *r;
    const double *eavg; /* per group (D0) */
} grpctx;

static void ref_group(void *ctx, int gi, int worker)
{
    (void)worker;
    grpctx *g = ctx;
    refset *r = g->r;
    size_t cap = 8192;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w);
    const double *p0 = &r->p[4 * (size_t)gi * r->per];
    size_t n = c && w ? full_nodes(p0[LT_P_MU], p0[LT_P_S], &c, &w, &cap) : 0;
    if (!n) {
        atomic_store(&r->fail, 1);
        lt_free(c), lt_free(w);
        return;
    }
    double E = 0.0;
    for (size_t j = 0; j < n; j++) E += w[j];
    for (int k = 0; k < r->per; k++) {
        size_t i = (size_t)gi * r->per + k;
        const double *p = &r->p[4 * i];
        if (r->q == LT_TQ_ESS) r->v[i] = fsum(lt_fresnel_nk(p[LT_P_R], p[LT_P_G]), c, w, n);
        else {
            double ess = fsum(lt_fresnel_nk(p[LT_P_R], 0.0), c, w, n);
            double ms = p[LT_P_S] > 0.0 ? lt_model_Fms_ex(lt_model_Favg(p[LT_P_R], 0.0), g->eavg[gi]) * (1.0 - E) : 0.0;
            r->v[i] = 1.0 - (ess + ms);
        }
    }
    lt_free(c), lt_free(w);
}

/* Espec0avg: group i = one s with `per` r. */
static void ref_savg(void *ctx, int gi, int worker)
{
    (void)worker;
    refset *r = ctx;
    double mu[LT_MODEL_AVG_NODES], mw[LT_MODEL_AVG_NODES], Ei[LT_MODEL_AVG_NODES];
    int nm = lt_model_avg_nodes(mu, mw, LT_MODEL_AVG_NODES);
    size_t cap = 8192;
    double *c = lt_malloc(cap * sizeof *c), *w = lt_malloc(cap * sizeof *w);
    double *acc = lt_calloc((size_t)r->per, sizeof *acc);
    const double s = r->p[4 * (size_t)gi * r->per + LT_P_S];
    double Eavg = 0.0;
    if (!c || !w || !acc) goto fail;
    for (int i = 0; i < nm; i++) {
        size_t n = full_nodes(mu[i], s, &c, &w, &cap);
        if (!n) goto fail;
        Ei[i] = 0.0;
        for (size_t j = 0; j < n; j++) Ei[i] += w[j];
        Eavg += mw[i] * Ei[i];
        for (int k = 0; k < r->per; k++)
            acc[k] += mw[i] * fsum(lt_fresnel_nk(r->p[4 * ((size_t)gi * r->per + k) + LT_P_R], 0.0), c, w, n);
    }
    for (int k = 0; k < r->per; k++) {
        size_t idx = (size_t)gi * r->per + k;
        double fms = lt_model_Fms_ex(lt_model_Favg(r->p[4 * idx + LT_P_R], 0.0), Eavg), m = 0.0;
        for (int i = 0; i < nm; i++) m += mw[i] * (1.0 - Ei[i]);
        r->v[idx] = acc[k] + fms * m;
    }
    lt_free(c), lt_free(w), lt_free(acc);
    return;
fail:
    atomic_store(&r->fail, 1);
    lt_free(c), lt_free(w), lt_free(acc);
}

static void eavg_job(void *ctx, int i, int worker)
{
    (void)worker;
    double *e = ctx;
    e[i] = lt_model_Eavg(e[i]);
}

/* Random points and their double references for quantity q. */
static int make_refs(refset *r, int q, long samples, uint64_t seed, lt_pool *pool)
{
    memset(r, 0, sizeof *r);
    r->q = q;
    atomic_init(&r->fail, 0);
    uint64_t st = seed * 0x1000193ull + (uint64_t)q;
    int per = 1;
    long n = samples;
    if (q == LT_TQ_EAVG) n = samples < 256 ? samples : 256;
    if (q == LT_TQ_ESS || q == LT_TQ_D0) per = samples >= 1000 ? 100 : 10;
    if (q == LT_TQ_ESPEC0AVG) {
        per = samples >= 1000 ? 100 : 10;
        n = samples / 30 < 3200 ? samples / 30 : 3200;
        if (n < per) n = per;
    }
    r->groups = (int)((n + per - 1) / per);
    r->per = per;
    r->n = n = (long)r->groups * per;
    r->p = lt_calloc((size_t)n * 4, sizeof *r->p);
    r->v = lt_calloc((size_t)n, sizeof *r->v);
    if (!r->p || !r->v) return -1;
    for (int gi = 0; gi < r->groups; gi++) {
        double mu = rng_u(&st), s = rng_u(&st);
        if (q == LT_TQ_D0 && gi % 10) s = r->p[4 * ((size_t)(gi - gi % 10) * per) + LT_P_S]; /* 10 groups share s */
        for (int k = 0; k < per; k++) {
            double *p = &r->p[4 * ((size_t)gi * per + k)];
            p[LT_P_MU] = per > 1 && q != LT_TQ_ESPEC0AVG ? mu : rng_u(&st);
            p[LT_P_S] = per > 1 ? s : rng_u(&st);
            p[LT_P_R] = rng_u(&st) * LT_R_MAX;
            p[LT_P_G] = q == LT_TQ_D0 || q == LT_TQ_ESPEC0AVG ? 0.0 : rng_u(&st);
        }
    }
    if (q == LT_TQ_ESS || q == LT_TQ_D0) {
        double *eavg = NULL;
        if (q == LT_TQ_D0) {
            int nb = (r->groups + 9) / 10;
            double *es = lt_malloc((size_t)nb * sizeof *es);
            eavg = lt_malloc((size_t)r->groups * sizeof *eavg);
            if (!es || !eavg) return lt_free(es), lt_free(eavg), -1;
            for (int b = 0; b < nb; b++) es[b] = r->p[4 * ((size_t)b * 10 * per) + LT_P_S];
            lt_pool_for(pool, nb, eavg_job, es);
            for (int gi = 0; gi < r->groups; gi++) eavg[gi] = es[gi / 10];
            lt_free(es);
        }
        grpctx g = {r, eavg};
        lt_pool_for(pool, r->groups, ref_group, &g);
        lt_free(eavg);
    } else if (q == LT_TQ_ESPEC0AVG) lt_pool_for(pool, r->groups, ref_savg, r);
    else lt_pool_for(pool, (int)n, ref_point, r);
    return atomic_load(&r->fail) ? -1 : 0;
}

static void free_refs(refset *r)
{
    lt_free(r->p), lt_free(r->v);
    r->p = r->v = NULL;
}

int lt_cmd_tables_error(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables error", "[--res-list N,...] [--format F,...] [--only T,...] [--samples N] [--csv FILE]",
        "For every table x format x resolution (N along mu and s; along r and g for Favg), prints the\n"
        "maximum and RMS absolute error against double-precision quadrature, at the grid points and\n"
        "at random off-grid points (quantization plus multilinear interpolation), the same in LSBs\n"
        "of the format, and the bytes. Random points: --samples for E, Favg, Ess, D0 (Ess and D0 in\n"
        "groups of 100 sharing (mu, s)), 256 for Eavg, samples/30 (<= 3200) for Espec0avg. Fixed\n"
        "seed: the same numbers every run.",
        "lutra tables error --csv tables-error.csv"};
    const char *res_s = "8,16,32,64", *fmt_s = "all", *only_s = "all", *csv_path = NULL, *mumap = "square";
    int samples = 100000, seed = 1;
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"res-list", LT_OPT_STRING, &res_s, "N,...", "resolutions along mu and s (default 8,16,32,64)", .dst2 = NULL},
                           {"format", LT_OPT_STRING, &fmt_s, "F,...", "formats (default all)", .dst2 = NULL},
                           {"only", LT_OPT_STRING, &only_s, "T,...", "tables (default all)", .dst2 = NULL},
                           {"samples", LT_OPT_INT, &samples, "N", "random off-grid points (default 100000)", .min = 10, .max = 10000000},
                           {"seed", LT_OPT_INT, &seed, "N", "random seed (default 1)", .min = 0, .max = 1 << 30},
                           {"csv", LT_OPT_STRING, &csv_path, "FILE", "also write the table as CSV (- for stdout)", .dst2 = NULL},
                           {"mu-map", LT_OPT_CHOICE, &mumap, "M", "mu node map: square (default) or linear", .choices = "square|linear"},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("tables error", &c) != 0) return 2;
    int resl[16], nres = 0, fmask = 0, qmask = 0;
    {
        char buf[256], *items[16];
        snprintf(buf, sizeof buf, "%s", res_s);
        int n = lt_opts_split(buf, items, 16);
        for (int i = 0; i < n; i++) {
            char *end;
            long x = strtol(items[i], &end, 10);
            if (end == items[i] || *end || x < 2 || x > 512)
                return lt_cli_error("tables error", "bad value '%s' for --res-list: '%s' is not a resolution in 2..512", res_s, items[i]), 2;
            resl[nres++] = (int)x;
        }
        if (!nres) return lt_cli_error("tables error", "bad value '%s' for --res-list: empty", res_s), 2;
        snprintf(buf, sizeof buf, "%s", fmt_s);
        n = lt_opts_split(buf, items, 16);
        for (int i = 0; i < n; i++) {
            int f = strcmp(items[i], "all") == 0 ? -2 : lt_tab_format_parse(items[i]);
            if (f == -1) return lt_cli_error("tables error", "bad value '%s' for --format: unknown format '%s'", fmt_s, items[i]), 2;
            fmask |= f == -2 ? (1 << LT_TAB_FORMATS) - 1 : 1 << f;
        }
        snprintf(buf, sizeof buf, "%s", only_s);
        n = lt_opts_split(buf, items, 16);
        for (int i = 0; i < n; i++) {
            int q = strcmp(items[i], "all") == 0 ? -2 : lt_tab_quantity_parse(items[i]);
            if (q == -1) return lt_cli_error("tables error", "bad value '%s' for --only: unknown table '%s'", only_s, items[i]), 2;
            qmask |= q == -2 ? (1 << LT_TQ_COUNT) - 1 : 1 << q;
        }
    }
    lt_pool *pool = lt_pool_create(lt_cli_threads(&c));
    if (!pool) return lt_cli_error("tables error", "cannot start threads"), 1;
    lt_text csv = {0};
    lt_text_printf(&csv, "table,format,res,bytes,grid_max,grid_rms,grid_max_lsb,grid_rms_lsb,rand_max,rand_rms,rand_max_lsb,rand_rms_lsb,"
                         "rand_points\n");
    printf("%-9s %-4s %-14s %8s | %9s %9s %8s | %9s %9s %8s %7s\n", "table", "fmt", "res", "bytes", "grid max", "grid rms", "max LSB",
           "rand max", "rand rms", "max LSB", "points");
    int status = 0;
    for (int q = 0; q < LT_TQ_COUNT && !status; q++) {
        if (!(qmask & (1 << q))) continue;
        refset ref;
        if (make_refs(&ref, q, samples, (uint64_t)seed, pool) != 0) {
            lt_cli_error("tables error", "%s: out of memory computing references", lt_tab_quantity_name(q));
            free_refs(&ref);
            status = 1;
            break;
        }
        for (int ri = 0; ri < nres && !status; ri++) {
            int res[4] = {0, 0, 0, 0};
            if (q == LT_TQ_FAVG) res[LT_P_R] = res[LT_P_G] = resl[ri];
            else res[LT_P_MU] = res[LT_P_S] = resl[ri];
            lt_tab_spec sp;
            lt_tab_spec_full(&sp, q, LT_TAB_F32, res);
            for (int d = 0; d < sp.ndims; d++)
                if (sp.axis[d].param == LT_P_MU) sp.axis[d].map = strcmp(mumap, "linear") == 0 ? LT_MAP_LINEAR : LT_MAP_SQUARE;
            size_t count = 1;
            char dims[64] = "";
            for (int d = 0; d < sp.ndims; d++) {
                count *= (size_t)sp.axis[d].res;
                snprintf(dims + strlen(dims), sizeof dims - strlen(dims), "%s%d", d ? "x" : "", sp.axis[d].res);
            }
            double *vals = lt_model_bake_values("tables error", &sp, pool);
            if (!vals) {
                status = 1;
                break;
            }
            for (int f = 0; f < LT_TAB_FORMATS; f++) {
                if (!(fmask & (1 << f))) continue;
                lt_tab t;
                if (lt_tab_alloc(&t, q, (lt_tab_format)f, sp.ndims, sp.axis) != 0) {
                    status = 1;
                    break;
                }
                lt_tab_store(&t, vals, 0);
                double gmax = 0, gss = 0, rmax = 0, rss = 0, lsb = lt_tab_lsb(&t);
                for (size_t i = 0; i < count; i++) {
                    double e = fabs((double)lt_tab_get(&t, i) - vals[i]);
                    if (e > gmax) gmax = e;
                    gss += e * e;
                }
                for (long i = 0; i < ref.n; i++) {
                    float x[4];
                    for (int d = 0; d < t.ndims; d++) x[d] = (float)ref.p[4 * i + t.axis[d].param];
                    double e = fabs((double)lt_tab_sample(&t, x, LT_TAB_LINEAR) - ref.v[i]);
                    if (e > rmax) rmax = e;
                    rss += e * e;
                }
                double grms = sqrt(gss / (double)count), rrms = sqrt(rss / (double)ref.n);
                printf("%-9s %-4s %-14s %8zu | %9.2e %9.2e %8.2f | %9.2e %9.2e %8.1f %7ld\n", lt_tab_quantity_name(q),
                       lt_tab_format_name((lt_tab_format)f), dims, t.bytes, gmax, grms, gmax / lsb, rmax, rrms, rmax / lsb, ref.n);
                fflush(stdout);
                lt_text_printf(&csv, "%s,%s,%s,%zu,%.4e,%.4e,%.4f,%.4f,%.4e,%.4e,%.3f,%.3f,%ld\n", lt_tab_quantity_name(q),
                               lt_tab_format_name((lt_tab_format)f), dims, t.bytes, gmax, grms, gmax / lsb, grms / lsb, rmax, rrms,
                               rmax / lsb, rrms / lsb, ref.n);
                lt_tab_free(&t);
            }
            lt_free(vals);
        }
        free_refs(&ref);
    }
    lt_pool_destroy(pool);
    if (csv_path && !status) {
        if (lt_text_write("tables error", &csv, csv_path) != 0) status = 1;
        else if (strcmp(csv_path, "-") != 0) printf("wrote %s\n", csv_path);
    } else lt_text_free(&csv);
    printf("LSB: 1/255 (u8), 1/65535 (u16), 2^-11 (f16) and 2^-24 (f32): the code step in [0.5, 1)\n");
    return status;
}
