/* cli/cmd_furnace.c: `lutra furnace`: the white furnace of the original and the reduced model,
 * every albedo read from the baked tables as the Split Integral renderer reads them. */
#include <stdio.h>
#include <string.h>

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
    printf("%-9s max %.6f at (mu %g, s %g, r %g, g %g)   min(g=0) %.6f at (mu %g, s %g, r %g)\n", name, s->max_total, s->max_at[0],
           s->max_at[1], s->max_at[2], s->max_at[3], s->min_total_g0, s->min_at[0], s->min_at[1], s->min_at[2]);
}

int lt_cmd_furnace(int argc, char **argv)
{
    static const lt_verb_info v = {
        "furnace", "[--format F] [--res RES] [--grid N] [--tol X]",
        "White furnace. Bakes the tables in --format at --res, then sweeps (mu, s, r, g) on a dense\n"
        "grid (N uniform values each, mostly off the table grid, plus mu = 1e-7, s = 1e-6, r = 0.99)\n"
        "and, with every albedo read from the tables, prints for the original and the reduced model:\n"
        "the maximum total albedo (specular + diffuse at rho = 1) and where, the minimum at rho = 1\n"
        "and g = 0 (1 within the table error), and the loss 1 - E_spec of conductors at rho = 0\n"
        "(r, g >= 0.5). Exits 1 if a total exceeds 1 + tolerance anywhere.",
        "lutra furnace --format u8"};
    const char *fmt_s = "f32", *res_s = NULL;
    int grid = 41;
    double tol = -1.0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"format", LT_OPT_CHOICE, &fmt_s, "F", "table format f32|f16|u16|u8 (default f32)", .choices = "f32|f16|u16|u8"},
                           {"res", LT_OPT_STRING, &res_s, "RES", "table resolution: N, MUxS or mu=32,s=32,r=16,g=16", .dst2 = NULL},
                           {"grid", LT_OPT_INT, &grid, "N", "sweep values per parameter (default 41)", .min = 2, .max = 257},
                           {"tol", LT_OPT_DOUBLE, &tol, "X", "tolerance on total albedo - 1 (default 2e-3 + 2 LSB)", .min = 0, .max = 1},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("furnace", &c) != 0) return 2;
    int res[4];
    if (lt_model_parse_res("furnace", res_s, res) != 0) return 2;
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
    row("original", &fr.orig);
    row("reduced", &fr.reduced);
    printf("conductor loss 1 - E_spec (rho = 0, r >= 0.5, g >= 0.5): max %.4f at (mu %g, s %g, r %g, g %g), mean %.4f; "
           "single scattering alone: max %.4f\n",
           fr.reduced.max_loss, fr.reduced.loss_at[0], fr.reduced.loss_at[1], fr.reduced.loss_at[2], fr.reduced.loss_at[3],
           fr.reduced.mean_loss, fr.reduced.max_loss_ss);
    int bad = 0;
    if (fr.orig.max_total > 1.0 + tol) {
        lt_cli_error("furnace", "original model: total albedo %.6f exceeds 1 + %.3g", fr.orig.max_total, tol);
        bad = 1;
    }
    if (fr.reduced.max_total > 1.0 + tol) {
        lt_cli_error("furnace", "reduced model: total albedo %.6f exceeds 1 + %.3g", fr.reduced.max_total, tol);
        bad = 1;
    }
    if (!bad) printf("ok: every total albedo <= 1 + %.3g\n", tol);
    return bad;
}
