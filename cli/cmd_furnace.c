/* cli/cmd_furnace.c: `lutra furnace`: the white furnace of every diffuse variant,
 * every albedo read from the baked tables as the Split Integral renderer reads them. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/material.h"

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "shading/model.h"
#include "tables/lut_check.h"

/* Stated tolerance: 2e-3 + 2 LSB of the format. The exact model never exceeds 1 (f(g) >= 1 - g,
 * `lutra tables fg`), so any excess here is table error: the D0 table and the specular tables
 * (E_ss^F, F_avg, E_avg, E) interpolate 1 - E_spec and E_spec independently. At g = 0, where the
 * reduced model is exact, that inconsistency measures 1.0e-3 at the default resolution (f32);
 * the tolerance is twice that, plus 2 LSB for the quantized tables summed into the total. */
double lt_furnace_default_tol(lt_tab_format f);
double lt_furnace_default_tol(lt_tab_format f)
{
    static const double lsb[LT_TAB_FORMATS] = {5.96e-8, 4.88e-4, 1.53e-5, 3.92e-3};
    return 2e-3 + 2.0 * lsb[f];
}

static void row(const char *name, const lt_furnace_stat *s)
{
    printf("%-9s max %.6f at (mu %g, s %g, r %g, g %g)   min %.6f at (mu %g, s %g, r %g, g %g)   mean %.6f\n", name,
           s->max_total, s->max_at[0], s->max_at[1], s->max_at[2], s->max_at[3], s->min_total, s->min_all_at[0],
           s->min_all_at[1], s->min_all_at[2], s->min_all_at[3], s->mean_total);
}

static const lt_furnace_stat *stat_of(const lt_furnace *f, lt_model_kind k)
{
    switch (k) {
    case LT_MODEL_ORIGINAL: return &f->orig;
    case LT_MODEL_BOUND: return &f->bound;
    case LT_MODEL_ALBEDO: return &f->albedo;
    default: return &f->reduced;
    }
}

/* The total albedo at rho = 1 of variant k at one point, from the double model (no tables). */
static double exact_total(lt_model_kind k, double mu, double s, double r, double g)
{
    double spec = lt_model_Espec(mu, s, r, g);
    double d = lt_model_kind_out_g(k) ? lt_model_Dprime(mu, s, r, g) : lt_model_D0(mu, s, r);
    return spec + lt_model_kind_weight(k, r, g) * d;
}

/* "MU,S,R,G;MU,S,R,G..." into pts (4 per point). Returns the count, or -1 after saying why. */
static int parse_points(const char *txt, double pts[][4], int cap)
{
    int n = 0;
    const char *p = txt;
    while (*p) {
        if (n == cap) return lt_cli_error("furnace", "--points: at most %d points", cap), -1;
        char *end;
        for (int k = 0; k < 4; k++) {
            double v = strtod(p, &end);
            if (end == p || !(v >= 0.0 && v <= 1.0))
                return lt_cli_error("furnace", "--points '%s': point %d needs 4 numbers MU,S,R,G in [0, 1]", txt, n + 1), -1;
            pts[n][k] = v;
            p = end;
            if (k < 3) {
                if (*p != ',')
                    return lt_cli_error("furnace", "--points '%s': point %d needs 4 numbers MU,S,R,G, comma-separated", txt, n + 1), -1;
                p++;
            }
        }
        n++;
        if (*p == ';') p++;
        else if (*p) return lt_cli_error("furnace", "--points '%s': expected ';' between points", txt), -1;
    }
    return n;
}

static void points_table(double pts[][4], int n)
{
    printf("\ntotal albedo at rho = 1 from the double model (no tables):\n    mu     s     r     g ");
    for (int k = 0; k < LT_MODEL_COUNT; k++) printf(" %9s", lt_model_kind_name((lt_model_kind)k));
    printf("\n");
    for (int i = 0; i < n; i++) {
        printf(" %5.3g %5.3g %5.3g %5.3g ", pts[i][0], pts[i][1], pts[i][2], pts[i][3]);
        for (int k = 0; k < LT_MODEL_COUNT; k++)
            printf(" %9.4f", exact_total((lt_model_kind)k, pts[i][0], pts[i][1], pts[i][2], pts[i][3]));
        printf("\n");
    }
}

/* The `albedo` variant's f_d(o, i) ~ (1 - E_spec,o)(1 - E_spec0,i) is not symmetric: its largest
 * relative asymmetry |f(o,i) - f(i,o)| / max(f(o,i), f(i,o)) over mu_o, mu_i at each point's
 * (s, r, g), from the double model. The original is symmetric by construction. */
static void reciprocity(double pts[][4], int n)
{
    static const double mus[] = {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0};
    enum { NM = sizeof mus / sizeof *mus };
    printf("\nalbedo variant, reciprocity: max |f(o,i) - f(i,o)| / max over mu_o, mu_i in {0.02 .. 1} (original: 0)\n");
    for (int p = 0; p < n; p++) {
        double s = pts[p][1], r = pts[p][2], g = pts[p][3], eavg = lt_model_Eavg(s), dg[NM], d0[NM], worst = 0, wo = 0, wi = 0;
        for (int k = 0; k < NM; k++) {
            dg[k] = 1.0 - lt_model_Espec_ex(mus[k], s, r, g, eavg);
            d0[k] = 1.0 - lt_model_Espec_ex(mus[k], s, r, 0.0, eavg);
        }
        for (int a = 0; a < NM; a++)
            for (int b = 0; b < NM; b++) {
                double f1 = dg[a] * d0[b], f2 = dg[b] * d0[a], m = f1 > f2 ? f1 : f2;
                double rel = m > 1e-12 ? fabs(f1 - f2) / m : 0.0;
                if (rel > worst) worst = rel, wo = mus[a], wi = mus[b];
            }
        printf("  s %.3g r %.3g g %.3g: %.4f at (mu_o %.2g, mu_i %.2g)\n", s, r, g, worst, wo, wi);
    }
}

int lt_cmd_furnace(int argc, char **argv)
{
    static const lt_verb_info v = {
        "furnace", "[--model V] [--format F] [--res RES] [--grid N] [--tol X] [--points LIST]",
        "White furnace of the diffuse variants (render/material.h, docs/model.md). Bakes the tables in\n"
        "--format at --res, then sweeps (mu, s, r, g) on a dense grid (N uniform values each, mostly off\n"
        "the table grid, plus mu = 1e-7, s = 1e-6, r = 0.99) and, with every albedo read from the tables,\n"
        "prints per variant the maximum, minimum and mean total albedo (specular + diffuse at rho = 1)\n"
        "and where, and the loss 1 - E_spec of conductors at rho = 0 (r, g >= 0.5). Then the totals at\n"
        "--points from the double model. Exits 1 if a total exceeds 1 + tolerance anywhere.",
        "lutra furnace --model bound --format u8"};
    const char *fmt_s = "f32", *res_s = NULL, *model_s = NULL;
    const char *points_s = "0.7,0.6,0.5,0.5;0.7,0.6,0.2,0.8;0.7,0.6,0.04,0.5;0.7,0.6,0.8,0.3";
    int grid = 41;
    double tol = -1.0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"model", LT_OPT_CHOICE, &model_s, "V", "one variant (default: every one)", .choices = LT_MODEL_CHOICES},
                           {"format", LT_OPT_CHOICE, &fmt_s, "F", "table format f32|f16|u16|u8 (default f32)", .choices = "f32|f16|u16|u8"},
                           {"res", LT_OPT_STRING, &res_s, "RES", "table resolution: N, MUxS or mu=32,s=32,r=16,g=16", .dst2 = NULL},
                           {"grid", LT_OPT_INT, &grid, "N", "sweep values per parameter (default 41)", .min = 2, .max = 257},
                           {"tol", LT_OPT_DOUBLE, &tol, "X", "tolerance on total albedo - 1 (default 2e-3 + 2 LSB)", .min = 0, .max = 1},
                           {"points", LT_OPT_STRING, &points_s, "LIST", "MU,S,R,G;... for the double-model table (default: issue 19's)", .dst2 = NULL},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("furnace", &c) != 0) return 2;
    int res[4];
    if (lt_model_parse_res("furnace", res_s, res) != 0) return 2;
    double pts[16][4];
    int npts = parse_points(points_s, pts, 16);
    if (npts < 0) return 2;
    lt_tab_format f = (lt_tab_format)lt_tab_format_parse(fmt_s);
    if (tol < 0.0) tol = lt_furnace_default_tol(f);
    lt_pool *pool = lt_pool_create(lt_cli_threads(&c));
    if (!pool) return lt_cli_error("furnace", "cannot start threads"), 1;
    lt_tab t[LT_TQ_COUNT];
    if (lt_model_bake_all("furnace", t, f, res, 0, pool) != 0) {
        lt_pool_destroy(pool);
        return 1;
    }
    static double st[4][264];
    double *stp[4] = {st[0], st[1], st[2], st[3]};
    int sres[4] = {grid, grid, grid / 2 + 1, grid / 2 + 1};
    lt_sweep sw;
    lt_sweep_default(&sw, stp, sres, 0);
    lt_furnace fr;
    rc = lt_furnace_run(&sw, t, &fr, pool);
    lt_model_free_all(t);
    lt_pool_destroy(pool);
    if (rc) return lt_cli_error("furnace", "out of memory"), 1;
    printf("white furnace: %s tables, E %dx%d (mu x s), sampled multilinearly at %ld points (%d mu x %d s x %d r x %d g)\n", fmt_s,
           res[0] ? res[0] : 32, res[1] ? res[1] : 32, fr.orig.points, sw.n[0], sw.n[1], sw.n[2], sw.n[3]);
    printf("tolerance: total albedo <= 1 + %.3g\n", tol);
    int bad = 0, only = model_s ? lt_model_kind_parse(model_s) : -1;
    for (int k = 0; k < LT_MODEL_COUNT; k++) {
        if (only >= 0 && k != only) continue;
        const lt_furnace_stat *s = stat_of(&fr, (lt_model_kind)k);
        row(lt_model_kind_name((lt_model_kind)k), s);
        if (s->max_total > 1.0 + tol) {
            lt_cli_error("furnace", "%s model: total albedo %.6f exceeds 1 + %.3g", lt_model_kind_name((lt_model_kind)k), s->max_total, tol);
            bad = 1;
        }
    }
    printf("conductor loss 1 - E_spec (rho = 0, r >= 0.5, g >= 0.5): max %.4f at (mu %g, s %g, r %g, g %g), mean %.4f; "
           "single scattering alone: max %.4f\n",
           fr.reduced.max_loss, fr.reduced.loss_at[0], fr.reduced.loss_at[1], fr.reduced.loss_at[2], fr.reduced.loss_at[3],
           fr.reduced.mean_loss, fr.reduced.max_loss_ss);
    points_table(pts, npts);
    reciprocity(pts, npts);
    if (!bad) printf("ok: every total albedo <= 1 + %.3g\n", tol);
    return bad;
}
