/* cli/cmd_tables_fg.c: `lutra tables fg`: the paper's reduction bound f(g) (eq. 3 with the
 * erratum), checked against f'(g) = 1 - g, written as fg.csv and fg.svg (the paper's figure 2). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "shading/model.h"
#include "tables/lut_check.h"

#define W 720
#define H 560

static double px(double g) { return 70.0 + g * (W - 110); }

static void svg(lt_text *o, const lt_fg_row *rows, int n, const double c[4], int res, double mu_min, double s_min)
{
    double top = 50, h1 = 280, top2 = 400, h2 = 110; /* f(g) panel, margin panel */
    double mmax = 0.0;
    for (int i = 0; i < n; i++) {
        double m = rows[i].f - (1.0 - rows[i].g);
        if (fabs(m) > mmax) mmax = fabs(m);
    }
    if (!(mmax > 0.0)) mmax = 1e-6;
    lt_text_printf(o, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
                      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n", W, H, W, H);
    lt_text_printf(o, "<text x=\"%d\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">f(g) = min over (mu, s, r) of D'(mu,s,r,g) / "
                      "D0(mu,s,r), and the reduction's f'(g) = 1 - g</text>\n", W / 2);
    /* panel 1 axes */
    lt_text_printf(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n", px(0), top,
                   px(1) - px(0), h1);
    for (int k = 0; k <= 10; k++) {
        double g = k / 10.0, y = top + h1 - (k / 10.0) * h1 / 1.05;
        lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", px(g), top, px(g), top + h1);
        lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.1f</text>\n", px(g), top + h1 + 16, g);
        lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", px(0), y, px(1), y);
        lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.1f</text>\n", px(0) - 6, y + 4, k / 10.0);
    }
    lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">edgetint g</text>\n", px(0.5), top + h1 + 34);
#define Y1(v) (top + h1 - (v) / 1.05 * h1)
    /* 1 - g */
    lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#d62728\" stroke-width=\"2\" stroke-dasharray=\"7 4\"/>\n",
                   px(0), Y1(1.0), px(1), Y1(0.0));
    /* cubic fit */
    lt_text_printf(o, "<polyline fill=\"none\" stroke=\"#2ca02c\" stroke-width=\"1.5\" stroke-dasharray=\"2 3\" points=\"");
    for (int k = 0; k <= 100; k++) {
        double g = k / 100.0, v = c[0] + g * (c[1] + g * (c[2] + g * c[3]));
        lt_text_printf(o, "%.1f,%.1f ", px(g), Y1(v));
    }
    lt_text_printf(o, "\"/>\n");
    /* f(g) */
    lt_text_printf(o, "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"");
    for (int i = 0; i < n; i++) lt_text_printf(o, "%.1f,%.1f ", px(rows[i].g), Y1(rows[i].f));
    lt_text_printf(o, "\"/>\n");
    for (int i = 0; i < n; i++)
        lt_text_printf(o, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"#1f77b4\"/>\n", px(rows[i].g), Y1(rows[i].f));
    /* legend */
    double lx = px(0.6), ly = top + 20;
    lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#1f77b4\" stroke-width=\"2\"/>"
                      "<text x=\"%.1f\" y=\"%.1f\">f(g), measured</text>\n", lx, ly, lx + 30, ly, lx + 36, ly + 4);
    lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#d62728\" stroke-width=\"2\" stroke-dasharray=\"7 4\"/>"
                      "<text x=\"%.1f\" y=\"%.1f\">1 - g</text>\n", lx, ly + 18, lx + 30, ly + 18, lx + 36, ly + 22);
    lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#2ca02c\" stroke-width=\"2\" stroke-dasharray=\"2 3\"/>"
                      "<text x=\"%.1f\" y=\"%.1f\">cubic fit %.4f %+.4f g %+.4f g^2 %+.4f g^3</text>\n", lx, ly + 36, lx + 30, ly + 36,
                   lx + 36, ly + 40, c[0], c[1], c[2], c[3]);
#undef Y1
    /* panel 2: the margin f(g) - (1 - g) */
    lt_text_printf(o, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n", px(0), top2,
                   px(1) - px(0), h2);
#define Y2(v) (top2 + h2 / 2 - (v) / mmax * (h2 / 2 - 6))
    lt_text_printf(o, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#d62728\" stroke-dasharray=\"7 4\"/>\n", px(0), Y2(0.0),
                   px(1), Y2(0.0));
    lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.1e</text>\n", px(0) - 6, Y2(mmax) + 4, mmax);
    lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">0</text>\n", px(0) - 6, Y2(0.0) + 4);
    lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.1e</text>\n", px(0) - 6, Y2(-mmax) + 4, -mmax);
    lt_text_printf(o, "<polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"");
    for (int i = 0; i < n; i++) lt_text_printf(o, "%.1f,%.1f ", px(rows[i].g), Y2(rows[i].f - (1.0 - rows[i].g)));
    lt_text_printf(o, "\"/>\n");
    for (int i = 0; i < n; i++)
        lt_text_printf(o, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"2.5\" fill=\"#1f77b4\"/>\n", px(rows[i].g), Y2(rows[i].f - (1.0 - rows[i].g)));
    lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\">margin f(g) - (1 - g): must stay >= 0 (the reduction conserves energy)</text>\n", px(0) + 8,
                   top2 - 6);
    if (mu_min > 0.0 || s_min > 0.0)
        lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#555\">lutra tables fg --res %d --mu-min %g --s-min %g: "
                          "mu, s, r on %d-point grids, mu &gt;= %g, s &gt;= %g, r up to 0.99; g step 0.05</text>\n",
                       px(0.5), top2 + h2 + 22, res, mu_min, s_min, res, mu_min, s_min);
    else
        lt_text_printf(o, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\" fill=\"#555\">lutra tables fg --res %d: mu, s, r on %d-point "
                          "grids plus mu = 1e-7, s = 1e-6, r = 0.99 (the clamp); g step 0.05</text>\n",
                       px(0.5), top2 + h2 + 22, res, res);
#undef Y2
    lt_text_printf(o, "</svg>\n");
}

int lt_cmd_tables_fg(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables fg", "[--res N] [-o DIR]",
        "Computes f(g) = min over (mu, s, r) of D'(mu, s, r, g) / D0(mu, s, r) on a dense grid\n"
        "(mu, s, r: N uniform samples each, plus mu = 1e-7 and s = 1e-6; r up to the clamp 0.99),\n"
        "g = 0, 0.05, ..., 1, from the double model. Prints g, f(g), 1-g, the margin and the argmin,\n"
        "fits a cubic, and writes DIR/fg.csv and DIR/fg.svg (the paper's figure 2). Exits 1 if\n"
        "1 - g > f(g) anywhere: the reduced diffuse would then create energy.",
        "lutra tables fg -o docs"};
    int res = 33;
    double mu_min = 0.0, s_min = 0.0;
    const char *out = ".";
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"res", LT_OPT_INT, &res, "N", "samples per mu, s and r axis (default 33)", .min = 2, .max = 257},
                           {"out", LT_OPT_STRING, &out, "DIR", "folder for fg.csv and fg.svg (default .)", .shortname = 'o'},
                           {"mu-min", LT_OPT_DOUBLE, &mu_min, "X", "drop mu < X from the sweep (to look inside the corner)", .min = 0, .max = 1},
                           {"s-min", LT_OPT_DOUBLE, &s_min, "X", "drop s < X from the sweep", .min = 0, .max = 1},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("tables fg", &c) != 0) return 2;
    if (lt_model_mkdir("tables fg", out) != 0) return 1;
    static double st[4][264];
    double *stp[4] = {st[0], st[1], st[2], st[3]};
    int sres[4] = {res, res, res, 21};
    lt_sweep sw;
    lt_sweep_default(&sw, stp, sres, 1);
    for (int p = 0; p < 2; p++) { /* --mu-min, --s-min */
        double lo = p == 0 ? mu_min : s_min;
        int k = 0;
        for (int i = 0; i < sw.n[p]; i++)
            if (st[p][i] >= lo) st[p][k++] = st[p][i];
        if (k == 0) return lt_cli_error("tables fg", "--%s leaves no samples", p ? "s-min" : "mu-min"), 2;
        sw.n[p] = k;
    }
    lt_pool *pool = lt_pool_create(lt_cli_threads(&c));
    if (!pool) return lt_cli_error("tables fg", "cannot start threads"), 1;
    lt_fg_row rows[21];
    rc = lt_fg_compute(&sw, rows, pool);
    lt_pool_destroy(pool);
    if (rc) return lt_cli_error("tables fg", "out of memory"), 1;
    int n = sw.n[LT_P_G], bad = 0, badw = 0;
    double cf[4], minm = INFINITY, ming = 0;
    lt_fg_cubic(rows, n, cf);
    printf("%5s  %10s  %6s  %11s  %8s  %-28s\n", "g", "f(g)", "1-g", "margin", "w(g)", "argmin (mu, s, r)");
    lt_text csv = {0};
    lt_text_printf(&csv, "g,f,one_minus_g,margin,weight,cubic,argmin_mu,argmin_s,argmin_r\n");
    for (int i = 0; i < n; i++) {
        const lt_fg_row *r = &rows[i];
        double m = r->f - (1.0 - r->g), fit = cf[0] + r->g * (cf[1] + r->g * (cf[2] + r->g * cf[3]));
        if (1.0 - r->g > r->f) bad++;
        if (r->weight > r->f) badw++;
        if (r->g > 0.0 && m < minm) minm = m, ming = r->g;
        printf("%5.2f  %10.7f  %6.2f  %+11.3e  %8.4f  (%g, %g, %g)%s\n", r->g, r->f, 1.0 - r->g, m, r->weight, r->mu, r->s, r->r,
               1.0 - r->g > r->f ? "  <-- 1-g > f(g)" : "");
        lt_text_printf(&csv, "%.2f,%.9f,%.2f,%.6e,%.6f,%.9f,%.9g,%.9g,%.9g\n", r->g, r->f, 1.0 - r->g, m, r->weight, fit, r->mu, r->s, r->r);
    }
    printf("cubic fit: f(g) ~ %.6f %+.6f g %+.6f g^2 %+.6f g^3\n", cf[0], cf[1], cf[2], cf[3]);
    printf("min margin f(g) - (1-g) over g > 0: %+.3e at g = %.2f\n", minm, ming);
    char path[4096];
    snprintf(path, sizeof path, "%s/fg.csv", out);
    if (lt_text_write("tables fg", &csv, path) != 0) return 1;
    lt_text s = {0};
    svg(&s, rows, n, cf, res, mu_min, s_min);
    snprintf(path, sizeof path, "%s/fg.svg", out);
    if (lt_text_write("tables fg", &s, path) != 0) return 1;
    printf("wrote %s/fg.csv and %s/fg.svg\n", out, out);
    if (bad) {
        lt_cli_error("tables fg", "1 - g > f(g) at %d of %d values of g: the reduced diffuse (1-g) D0 creates energy there", bad, n);
        return 1;
    }
    if (badw) {
        lt_cli_error("tables fg", "the model's diffuse weight w(g) exceeds f(g) at %d values of g", badw);
        return 1;
    }
    printf("ok: 1 - g <= f(g) for every g\n");
    return 0;
}
