/* cli/cmd_eval.c: `lutra eval Q`: one model quantity at one point, integrated directly in double
 * (--format ref) or read from the baked table in a storage format. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "shading/model.h"
#include "tables/lut_check.h"
#include "tables/lut_file.h"

enum { Q_E, Q_EAVG, Q_FAVG, Q_ESS, Q_ESPEC, Q_D0, Q_DPRIME, Q_FG, Q_N };
static const char *const qnames[Q_N] = {"E", "Eavg", "Favg", "Ess", "Espec", "D0", "Dprime", "fg"};

/* f(g) from the double model on the default dense sweep, g in {0, g}. */
static double fg_ref(double g, lt_pool *pool)
{
    double st0[64], st1[64], st2[64], gv[2] = {0.0, g};
    double *st[4] = {st0, st1, st2, gv};
    int res[4] = {17, 17, 17, 2};
    lt_sweep sw;
    lt_sweep_default(&sw, st, res, 0);
    gv[0] = 0.0, gv[1] = g;
    sw.n[LT_P_G] = g > 0.0 ? 2 : 1;
    sw.v[LT_P_G] = gv;
    lt_fg_row rows[2];
    if (lt_fg_compute(&sw, rows, pool) != 0) return NAN;
    return rows[sw.n[LT_P_G] - 1].f;
}

static int load(const char *verb, lt_tab *t, int q, lt_tab_format f, const int res[4], const char *dir, lt_pool *pool)
{
    char err[600];
    if (dir) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s.%s.lut", dir, lt_tab_quantity_name(q), lt_tab_format_name(f));
        if (lt_tab_read(path, t, err, sizeof err) != 0) {
            lt_cli_error(verb, "--tables: %s", err);
            return -1;
        }
        return 0;
    }
    lt_tab_spec sp;
    lt_tab_spec_full(&sp, q, f, res);
    if (lt_tab_bake(t, &sp, 1, pool, err, sizeof err) != 0) {
        lt_cli_error(verb, "baking %s failed: %s", lt_tab_quantity_name(q), err);
        return -1;
    }
    return 0;
}

int lt_cmd_eval(int argc, char **argv)
{
    static const lt_verb_info v = {
        "eval", "Q [--mu X] [--roughness S] [--r R] [--g G] [--format ref|f32|f16|u16|u8]",
        "Prints one number: the quantity Q of the model at one point. Q is one of\n"
        "  E       albedo of f_ss with F = 1                 (mu, s)\n"
        "  Eavg    2 int E mu dmu                           (s)\n"
        "  Favg    2 int F mu dmu                           (r, g)\n"
        "  Ess     albedo of f_ss with the AFF Fresnel      (mu, s, r, g)\n"
        "  Espec   Ess + F_ms (1 - E)                       (mu, s, r, g)\n"
        "  D0      1 - Espec at g = 0                       (mu, s, r)\n"
        "  Dprime  1 - Espec, the original diffuse albedo   (mu, s, r, g)\n"
        "  fg      min over (mu, s, r) of Dprime / D0        (g)\n"
        "--format ref integrates directly in double; f32|f16|u16|u8 bake the table at --res\n"
        "(default: DESIGN.md section 2) in that format, or read it from --tables DIR, and\n"
        "sample it multilinearly (Espec, Dprime combine the tables as the renderer does).",
        "lutra eval E --mu 1 --roughness 1 --format ref"};
    double mu = 1.0, s = 0.5, r = 0.04, g = 0.0;
    const char *format = "ref", *res_s = NULL, *dir = NULL;
    int digits = 4, nearest = 0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"mu", LT_OPT_DOUBLE, &mu, "X", "cosine n.w in [0,1] (default 1)", .min = 0, .max = 1},
                           {"roughness", LT_OPT_DOUBLE, &s, "S", "roughness s in [0,1], alpha = s^2 (default 0.5)", .min = 0, .max = 1},
                           {"r", LT_OPT_DOUBLE, &r, "R", "reflectivity in [0,1], clamped to 0.99 (default 0.04)", .min = 0, .max = 1},
                           {"g", LT_OPT_DOUBLE, &g, "G", "edgetint in [0,1] (default 0)", .min = 0, .max = 1},
                           {"format", LT_OPT_CHOICE, &format, "F", "ref|f32|f16|u16|u8 (default ref)", .choices = "ref|f32|f16|u16|u8"},
                           {"res", LT_OPT_STRING, &res_s, "RES", "table resolution: N, MUxS or mu=32,s=32,r=16,g=16", .dst2 = NULL},
                           {"tables", LT_OPT_STRING, &dir, "DIR", "read DIR/<Q>.<format>.lut instead of baking", .dst2 = NULL},
                           {"nearest", LT_OPT_FLAG, &nearest, NULL, "nearest instead of multilinear sampling", .dst2 = NULL},
                           {"digits", LT_OPT_INT, &digits, "N", "decimals printed (default 4)", .min = 0, .max = 17},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    lt_positional pos;
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("eval", &c) != 0) return 2;
    if (pos.count != 1) {
        lt_cli_error("eval", "expected one quantity (E, Eavg, Favg, Ess, Espec, D0, Dprime or fg), got %d arguments; see 'lutra eval --help'",
                     pos.count);
        return 2;
    }
    int q = -1;
    for (int i = 0; i < Q_N; i++)
        if (strcmp(pos.args[0], qnames[i]) == 0) q = i;
    if (q < 0) {
        lt_cli_error("eval", "unknown quantity '%s': expected E, Eavg, Favg, Ess, Espec, D0, Dprime or fg", pos.args[0]);
        return 2;
    }
    int res[4];
    if (lt_model_parse_res("eval", res_s, res) != 0) return 2;
    lt_pool *pool = lt_pool_create(lt_cli_threads(&c));
    if (!pool) {
        lt_cli_error("eval", "cannot start threads");
        return 1;
    }
    double out = NAN;
    if (strcmp(format, "ref") == 0) {
        switch (q) {
        case Q_E: out = lt_model_E(mu, s); break;
        case Q_EAVG: out = lt_model_Eavg(s); break;
        case Q_FAVG: out = lt_model_Favg(r, g); break;
        case Q_ESS: out = lt_model_Ess(mu, s, r, g); break;
        case Q_ESPEC: out = lt_model_Espec(mu, s, r, g); break;
        case Q_D0: out = lt_model_D0(mu, s, r); break;
        case Q_DPRIME: out = lt_model_Dprime(mu, s, r, g); break;
        case Q_FG: out = fg_ref(g, pool); break;
        default: break;
        }
    } else {
        lt_tab_format f = (lt_tab_format)lt_tab_format_parse(format);
        lt_tab_filter filt = nearest ? LT_TAB_NEAREST : LT_TAB_LINEAR;
        lt_tab t[LT_TQ_COUNT];
        memset(t, 0, sizeof t);
        int need[LT_TQ_COUNT] = {0};
        switch (q) {
        case Q_E: need[LT_TQ_E] = 1; break;
        case Q_EAVG: need[LT_TQ_EAVG] = 1; break;
        case Q_FAVG: need[LT_TQ_FAVG] = 1; break;
        case Q_ESS: need[LT_TQ_ESS] = 1; break;
        case Q_D0: need[LT_TQ_D0] = 1; break;
        case Q_FG: need[LT_TQ_D0] = 1; /* fall through */
        default: need[LT_TQ_E] = need[LT_TQ_EAVG] = need[LT_TQ_FAVG] = need[LT_TQ_ESS] = 1; break;
        }
        for (int k = 0; k < LT_TQ_COUNT; k++)
            if (need[k] && load("eval", &t[k], k, f, res, dir, pool) != 0) {
                lt_model_free_all(t);
                lt_pool_destroy(pool);
                return 1;
            }
        float x2[2] = {(float)mu, (float)s}, x1[1] = {(float)s}, xrg[2] = {(float)r, (float)g};
        float x3[3] = {(float)mu, (float)s, (float)r}, x4[4] = {(float)mu, (float)s, (float)r, (float)g};
        switch (q) {
        case Q_E: out = lt_tab_sample(&t[LT_TQ_E], x2, filt); break;
        case Q_EAVG: out = lt_tab_sample(&t[LT_TQ_EAVG], x1, filt); break;
        case Q_FAVG: out = lt_tab_sample(&t[LT_TQ_FAVG], xrg, filt); break;
        case Q_ESS: out = lt_tab_sample(&t[LT_TQ_ESS], x4, filt); break;
        case Q_D0: out = lt_tab_sample(&t[LT_TQ_D0], x3, filt); break;
        case Q_ESPEC:
        case Q_DPRIME: {
            float fms = lt_model_Fmsf(lt_tab_sample(&t[LT_TQ_FAVG], xrg, filt), lt_tab_sample(&t[LT_TQ_EAVG], x1, filt));
            double spec = lt_tab_sample(&t[LT_TQ_ESS], x4, filt) + (double)fms * (1.0 - lt_tab_sample(&t[LT_TQ_E], x2, filt));
            out = q == Q_ESPEC ? spec : 1.0 - spec;
            break;
        }
        case Q_FG: { /* min over the D0 grid nodes of D'/D0, all from tables */
            const lt_tab *d0 = &t[LT_TQ_D0];
            out = INFINITY;
            for (int i = 0; i < d0->axis[0].res; i++)
                for (int j = 0; j < d0->axis[1].res; j++)
                    for (int k = 0; k < d0->axis[2].res; k++) {
                        float xm = (float)lt_tab_node(&d0->axis[0], i), xs = (float)lt_tab_node(&d0->axis[1], j);
                        float xr = (float)lt_tab_node(&d0->axis[2], k);
                        float y1[1] = {xs}, y2[2] = {xm, xs}, yrg[2] = {xr, (float)g}, y4[4] = {xm, xs, xr, (float)g};
                        double D0 = lt_tab_get(d0, (size_t)i + d0->stride[1] * (size_t)j + d0->stride[2] * (size_t)k);
                        if (!(D0 >= 1e-6)) continue;
                        float fms = lt_model_Fmsf(lt_tab_sample(&t[LT_TQ_FAVG], yrg, filt), lt_tab_sample(&t[LT_TQ_EAVG], y1, filt));
                        double dp = 1.0 - (lt_tab_sample(&t[LT_TQ_ESS], y4, filt) + (double)fms * (1.0 - lt_tab_sample(&t[LT_TQ_E], y2, filt)));
                        if (dp / D0 < out) out = dp / D0;
                    }
            break;
        }
        default: break;
        }
        lt_model_free_all(t);
    }
    lt_pool_destroy(pool);
    if (!isfinite(out)) {
        lt_cli_error("eval", "%s is not finite at this point", qnames[q]);
        return 1;
    }
    printf("%.*f\n", digits, out);
    return 0;
}
