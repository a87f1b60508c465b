/* cli/cmd_report.c: `lutra report -o DIR`: the speed/accuracy trade in one run (DESIGN.md section
 * 6): every path, is/fis sample counts, si table resolutions and formats; trade.csv, a Pareto
 * plot (SVG), the LUT error table (`lutra tables error`), images and heat maps side by side, and
 * the equal-error figures, all linked from DIR/index.html. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/display.h"
#include "cli/error_models.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "io/svgplot.h"
#include "io/tonemap.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "render/metrics.h"

#define VERB "report"
#define MAXC 64

typedef struct conf {
    int path, spp, res;
    char name[48]; /* file stem: si-u16-r32, is-16 */
    double *ms;
    int n;
    double med;
    size_t bytes;
    lt_metrics m;
    lt_display_metrics d; /* as a viewer sees it: the plot's and the front's axis */
    int pareto;
} conf;

/* The spp at which a path's PSNR reaches target, interpolating PSNR linearly in log2 spp between
 * measured points (sorted by spp); ms at that spp interpolated in log-log. Returns 1 when reached
 * (spp_out, ms_out), 0 when not within the measured spp, -1 when already above at the first point. */
/* by: 0 linear PSNR, 1 p99 (negated: larger is better), 2 display PSNR */
static double score(const conf *c, int by) { return by == 1 ? -c->m.p99 : by == 2 ? c->d.psnr : c->m.psnr; }

static int equal_error(const conf *c, const int *ix, int n, double target, int by, double *spp_out, double *ms_out)
{
    if (n == 0) return 0;
    if (score(&c[ix[0]], by) >= target) {
        *spp_out = c[ix[0]].spp;
        *ms_out = c[ix[0]].med;
        return -1;
    }
    for (int i = 0; i + 1 < n; i++) {
        const conf *a = &c[ix[i]], *b = &c[ix[i + 1]];
        double sa = score(a, by), sb = score(b, by);
        if (sb >= target && sb > sa) {
            double t = (target - sa) / (sb - sa);
            double ls = log2(a->spp) + t * (log2(b->spp) - log2(a->spp));
            *spp_out = exp2(ls);
            *ms_out = exp(log(a->med) + t * (log(b->med) - log(a->med)));
            return 1;
        }
    }
    return 0;
}

/* Runs `lutra tables error` in-process into csv (its table on stdout is silenced). */
static int lut_error_table(const char *csv, int samples, int threads, int quick)
{
    char sbuf[32], tbuf[32], cbuf[4400];
    snprintf(sbuf, sizeof sbuf, "%d", samples);
    snprintf(tbuf, sizeof tbuf, "%d", threads);
    snprintf(cbuf, sizeof cbuf, "%s", csv);
    /* --quick: the cheap tables only (E and Favg at 8); the full table costs ~30 s of CPU at 2000 points */
    char *av[] = {"tables error", "--samples", sbuf, "--csv", cbuf, "--threads", tbuf, "--res-list",
                  quick ? "8" : "8,16,32,64", "--only", quick ? "E,Favg" : "all", NULL};
    fflush(stdout);
    int saved = dup(1);
    FILE *nul = fopen("/dev/null", "w");
    if (nul && saved >= 0) dup2(fileno(nul), 1);
    int rc = lt_cmd_tables_error(11, av);
    fflush(stdout);
    if (nul && saved >= 0) dup2(saved, 1);
    if (saved >= 0) close(saved);
    if (nul) fclose(nul);
    return rc;
}

static void html_csv_table(lt_text *h, const char *csv_path, int max_rows)
{
    FILE *f = fopen(csv_path, "r");
    if (!f) {
        lt_text_printf(h, "<p>(no %s)</p>\n", csv_path);
        return;
    }
    char line[2048];
    int row = 0;
    lt_text_printf(h, "<table>\n");
    while (fgets(line, sizeof line, f) && row <= max_rows) {
        line[strcspn(line, "\r\n")] = 0;
        lt_text_printf(h, "<tr>");
        char *save = NULL;
        for (char *t = strtok_r(line, ",", &save); t; t = strtok_r(NULL, ",", &save))
            lt_text_printf(h, row ? "<td>%s</td>" : "<th>%s</th>", t);
        lt_text_printf(h, "</tr>\n");
        row++;
    }
    lt_text_printf(h, "</table>\n");
    fclose(f);
}

/* One trade plot: x ms per frame, y display PSNR; a series per path (si_only: the si paths,
 * linear x, the noise line only when a point reaches it, so the zoom stays), the Pareto front
 * joined, the reference's display noise as the ceiling. */
static int write_plot(const char *path, const conf *cf, int nc, int si_only, const char *title, double dcap, char *err,
                      size_t errn)
{
    static double xs[LT_PATH_COUNT + 1][MAXC], ys[LT_PATH_COUNT + 1][MAXC];
    static char lab[LT_PATH_COUNT + 1][MAXC][16];
    static const char *labp[LT_PATH_COUNT + 1][MAXC];
    static lt_svg_plot pl;
    memset(&pl, 0, sizeof pl);
    char t2[300];
    snprintf(t2, sizeof t2, "%s%s", title, si_only ? " (si paths)" : "");
    pl.title = t2;
    pl.xlabel = si_only ? "ms per frame (median)" : "ms per frame (median, log)";
    pl.ylabel = "display PSNR dB (covered pixels)";
    pl.log_x = !si_only;
    pl.has_cap = isfinite(dcap);
    pl.y_cap = dcap;
    pl.cap_label = "reference noise";
    int reach = 0;
    for (int p = 0; p < LT_PATH_COUNT; p++) {
        int si = lt_render_path_is_si((lt_render_path)p), n = 0;
        if (si_only && !si) continue;
        for (int i = 0; i < nc; i++)
            if (cf[i].path == p && isfinite(cf[i].d.psnr)) {
                xs[p][n] = cf[i].med;
                ys[p][n] = cf[i].d.psnr;
                reach |= cf[i].d.psnr >= dcap;
                snprintf(lab[p][n], 16, si ? "r%d" : "%d", cf[i].res ? cf[i].res : cf[i].spp);
                labp[p][n] = lab[p][n];
                n++;
            }
        if (n) pl.series[pl.nseries++] = (lt_svg_series){lt_render_path_name((lt_render_path)p), xs[p], ys[p], labp[p], n, !si};
    }
    if (si_only) pl.has_cap = pl.has_cap && reach;
    else {
        int n = 0, order[MAXC];
        for (int i = 0; i < nc; i++)
            if (cf[i].pareto && isfinite(cf[i].d.psnr)) order[n++] = i;
        for (int a = 1; a < n; a++)
            for (int b = a; b > 0 && cf[order[b]].med < cf[order[b - 1]].med; b--) {
                int t = order[b];
                order[b] = order[b - 1];
                order[b - 1] = t;
            }
        for (int k = 0; k < n; k++) {
            xs[LT_PATH_COUNT][k] = cf[order[k]].med;
            ys[LT_PATH_COUNT][k] = cf[order[k]].d.psnr;
        }
        pl.series[pl.nseries++] = (lt_svg_series){"Pareto front", xs[LT_PATH_COUNT], ys[LT_PATH_COUNT], NULL, n, 1};
    }
    return lt_svg_write(path, &pl, err, errn);
}

int lt_cmd_report(int argc, char **argv)
{
    static const lt_verb_info v = {
        VERB, "-o DIR [--scene S] [--env E] [--size WxH] [--frames N] [--reference-spp N] [--quick]",
        "One sweep in one run: is and fis at --spp-list samples, the si paths in every table format\n"
        "at --res-list mu nodes, every image compared with an is reference (cached as in `lutra\n"
        "error`) over covered pixels, and timed by --frames frames per configuration round-robin\n"
        "(is/fis configurations slower than 2 s per frame are timed by their one image frame).\n"
        "Error as a viewer sees it beside the linear figures: display PSNR (the PNG's 8-bit bytes) and\n"
        "mean relative error, per chart sphere, row and column for si-u16. The reference's own noise\n"
        "(from a second seed, docs/measuring.md) is printed and drawn as a ceiling: nothing closer to\n"
        "the reference than it is plotted as better.\n"
        "Writes DIR/trade.csv, DIR/pareto.svg (ms per frame, log axis, against display PSNR; the Pareto\n"
        "front joined), DIR/pareto-si.svg (the si points alone, zoomed), DIR/lut-error.csv (`lutra tables error`), tone-mapped images and heat maps,\n"
        "and DIR/index.html linking all of it, with the equal-error figures: the spp is and fis need\n"
        "to reach si-u16's PSNR (log-spp interpolation) and the time ratio there.",
        "lutra report -o out/report --env ../shared/data/envmaps/venice_sunset_1k.hdr"};
    const char *out = NULL, *scene = "chart", *env = NULL, *cache = NULL, *spp_s = NULL, *res_s = NULL;
    int w = 0, h = 0, frames = 3, refspp = 0, quick = 0, lut_samples = 0, no_lut = 0, segments = 0, lspec = 0;
    lt_cli_common c = {0};
    const char *tables_dir = NULL;
    const char *models_s = NULL;
    lt_cli_error_models_opts mo = {0};
    lt_cli_models_result mres;
    const lt_opt opts[] = {
        LT_TABLES_OPT(&tables_dir),
        {"output", LT_OPT_STRING, &out, "DIR", "the report folder (required)", .shortname = 'o'},
        {"scene", LT_OPT_STRING, &scene, "S", "scene name or file (default chart)", .dst2 = NULL},
        {"env", LT_OPT_STRING, &env, "FILE|studio", "environment (default: the scene's)", .dst2 = NULL},
        {"size", LT_OPT_SIZE, &w, "WxH", "image size (default 480x270; --quick 96x54)", .dst2 = &h},
        {"segments", LT_OPT_INT, &segments, "N", "chart sphere segments (default 32)", .min = 4, .max = 4096,
         .multiple = 2},
        {"lspec-size", LT_OPT_INT, &lspec, "N", "si L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        {"frames", LT_OPT_INT, &frames, "N", "timed frames per configuration (default 3; --quick 1)", .min = 1, .max = 1000},
        {"reference-spp", LT_OPT_INT, &refspp, "N", "is reference samples (default " LT_CLI_STR(LT_CLI_REFERENCE_SPP) "; --quick 16)", .min = 1, .max = 1 << 20},
        {"spp-list", LT_OPT_STRING, &spp_s, "LIST", "is/fis samples (default 1,4,16,64,256; --quick 1,4)", .dst2 = NULL},
        {"res-list", LT_OPT_STRING, &res_s, "LIST", "si mu resolutions (default 8,16,32,64; --quick 8,32)", .dst2 = NULL},
        {"cache", LT_OPT_STRING, &cache, "DIR", "reference cache (default out/cache)", .dst2 = NULL},
        {"lut-samples", LT_OPT_INT, &lut_samples, "N", "random points of the LUT error table (default 2000)", .min = 10,
         .max = 10000000},
        {"no-lut", LT_OPT_FLAG, &no_lut, NULL, "skip the LUT error table", .dst2 = NULL},
        {"models", LT_OPT_STRING, &models_s, "LIST", "add the diffuse variants (all or " LT_MODEL_CHOICES ") against is --model original, with images", .dst2 = NULL},
        {"quick", LT_OPT_FLAG, &quick, NULL, "a small sweep for tests (sizes, lists and spp as above)", .dst2 = NULL},
        LT_CLI_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(VERB, &c) != 0) return 2;
    if (!out) return lt_cli_error(VERB, "name the report folder with -o DIR"), 2;
    if (models_s && (mo.n = lt_cli_error_models_parse(VERB, models_s, mo.kinds)) < 0) return 2;
    if (quick) frames = frames == 3 ? 1 : frames;
    if (!w) {
        w = quick ? 96 : 480;
        h = quick ? 54 : 270;
    }
    if (!refspp) refspp = quick ? 16 : LT_CLI_REFERENCE_SPP;
    if (!lut_samples) lut_samples = quick ? 200 : 2000;
    if (!cache) cache = "out/cache";
    int spps[16], nspp, ress[16], nres;
    if ((nspp = lt_opts_ints(VERB, "spp-list", spp_s ? spp_s : quick ? "1,4" : "1,4,16,64,256", spps, 16, 1, 1 << 20)) < 0) return 2;
    if ((nres = lt_opts_ints(VERB, "res-list", res_s ? res_s : quick ? "8,32" : "8,16,32,64", ress, 16, 2, 4096)) < 0) return 2;

    char err[2048];
    if (lt_session_mkdirs(out, err, sizeof err) != 0) return lt_cli_error(VERB, "%s", err), 1;
    char imgdir[4200];
    snprintf(imgdir, sizeof imgdir, "%s/img", out);
    if (lt_session_mkdirs(imgdir, err, sizeof err) != 0) return lt_cli_error(VERB, "%s", err), 1;
    lt_session_opts so = {scene, env, w, h, segments, lt_cli_threads(&c), 0, lspec, NULL, 0, 0, LT_COLOR_F32, 0, tables_dir};
    lt_session *s = lt_session_open(&so, err, sizeof err);
    if (!s) return lt_cli_error(VERB, "%s", err), 1;
    int W = lt_session_width(s), H = lt_session_height(s);
    size_t npx = (size_t)W * H;

    conf cf[MAXC];
    int nc = 0;
    memset(cf, 0, sizeof cf);
    for (int p = 0; p < LT_PATH_COUNT; p++) {
        if (lt_render_path_is_si((lt_render_path)p))
            for (int r = 0; r < nres && nc < MAXC; r++) {
                cf[nc] = (conf){p, 0, ress[r], "", NULL, 0, 0, 0, {0}, {0}, 0};
                snprintf(cf[nc].name, sizeof cf[nc].name, "%s-r%d", lt_render_path_name((lt_render_path)p), ress[r]);
                nc++;
            }
        else
            for (int k = 0; k < nspp && nc < MAXC; k++) {
                cf[nc] = (conf){p, spps[k], 0, "", NULL, 0, 0, 0, {0}, {0}, 0};
                snprintf(cf[nc].name, sizeof cf[nc].name, "%s-%d", lt_render_path_name((lt_render_path)p), spps[k]);
                nc++;
            }
    }
    int status = 1;
    float *ref = NULL, *ref2 = NULL, *heat = lt_malloc(npx * sizeof(float));
    float **pix = lt_calloc((size_t)nc, sizeof *pix);
    lt_text csv = {0}, html = {0};
    int cached = 0, cached2 = 0;
    char refpath[4300], refpath2[4300];
    static lt_cli_display noise, u16d;
    double lcap = NAN, dcap = NAN;
    if (!heat || !pix) goto done;
    for (int i = 0; i < nc; i++) cf[i].ms = lt_calloc((size_t)frames + 1, sizeof(double));
    printf("lutra report: %s %dx%d under %s, %d configurations, reference is %d spp, %d timed frames each, %s, %d "
           "threads\n",
           lt_session_scene(s)->name, W, H, lt_session_env_spec(s), nc, refspp, frames, lt_simd_name(lt_simd_active()),
           lt_session_threads(s));
    fflush(stdout);
    if (lt_session_reference(s, cache, refspp, 1, LT_MODEL_DEFAULT, &ref, &cached, refpath, sizeof refpath, err, sizeof err) != 0)
        goto fail;
    printf("reference: %s %s\n", cached ? "cached" : "rendered", refpath);
    if (lt_session_reference(s, cache, refspp, 2, LT_MODEL_DEFAULT, &ref2, &cached2, refpath2, sizeof refpath2, err,
                             sizeof err) != 0)
        goto fail;
    printf("reference, second seed: %s %s\n", cached2 ? "cached" : "rendered", refpath2);
    fflush(stdout);
    /* the image frame of every configuration (is/fis use seed 3: independent of both references) */
    for (int i = 0; i < nc; i++) {
        lt_session_shade sh = {.path = (lt_render_path)cf[i].path, .spp = cf[i].spp, .seed = 3, .model = LT_MODEL_DEFAULT, .mu_res = cf[i].res};
        lt_session_times t;
        if (lt_session_select(s, &sh, err, sizeof err) != 0 || lt_session_render(s, 1, &t, err, sizeof err) != 0) goto fail;
        cf[i].ms[cf[i].n++] = t.total[0];
        cf[i].bytes = lt_session_table_bytes(s);
        pix[i] = lt_malloc(npx * 4 * sizeof(float));
        if (!pix[i]) goto fail;
        memcpy(pix[i], lt_session_rgba(s), npx * 4 * sizeof(float));
        if (lt_metrics_compare(pix[i], ref, W, H, 4, lt_session_mask(s), &cf[i].m, NULL) != 0) {
            snprintf(err, sizeof err, "%s: a compared value is not finite", cf[i].name);
            goto fail;
        }
        if (lt_metrics_display(pix[i], ref, W, H, 4, lt_session_mask(s), 0.0, &cf[i].d) != 0) {
            snprintf(err, sizeof err, "%s: a compared value is not finite", cf[i].name);
            goto fail;
        }
        if (i == 0) { /* the reference's noise, over the covered pixels of the first frame */
            lt_metrics nm;
            if (lt_metrics_compare(ref2, ref, W, H, 4, lt_session_mask(s), &nm, NULL) != 0 ||
                lt_cli_display_noise(s, ref2, ref, &noise, err, sizeof err) != 0)
                goto fail;
            lcap = lt_metrics_noise_psnr(nm.psnr);
            dcap = noise.all.psnr;
            printf("reference noise (one reference, from the second seed): linear %.2f dB, display %.2f dB, mean relative "
                   "error %.2f %%\n",
                   lcap, dcap, 100.0 * noise.all.mre);
        }
        printf("  %-12s %9.2f ms  PSNR %6.2f  display %6.2f%s  MRE %6.2f %%\n", cf[i].name, t.total[0], cf[i].m.psnr,
               cf[i].d.psnr, lt_cli_display_capped(cf[i].d.psnr, dcap) ? "*" : " ", 100.0 * cf[i].d.mre);
        fflush(stdout);
    }
    /* timing: round-robin over the configurations (the image frame was the warm-up) */
    for (int r = 0; r < frames; r++)
        for (int i = 0; i < nc; i++) {
            if (!lt_render_path_is_si((lt_render_path)cf[i].path) && cf[i].ms[0] > 2000.0) continue;
            lt_session_shade sh = {.path = (lt_render_path)cf[i].path, .spp = cf[i].spp, .seed = 3, .model = LT_MODEL_DEFAULT, .mu_res = cf[i].res};
            lt_session_times t;
            /* si-fixed converts its tables inside the frame whenever they change: one uncounted frame */
            int warm = cf[i].path == LT_PATH_SI_FIXED;
            if (lt_session_select(s, &sh, err, sizeof err) != 0 || lt_session_render(s, warm, NULL, err, sizeof err) != 0 ||
                lt_session_render(s, 1, &t, err, sizeof err) != 0)
                goto fail;
            if (r == 0) cf[i].n = 0; /* timed frames replace the image frame */
            cf[i].ms[cf[i].n++] = t.total[0];
        }
    for (int i = 0; i < nc; i++) cf[i].med = lt_session_median(cf[i].ms, cf[i].n);
    /* Pareto front by display PSNR: no other configuration is at least as fast and at least as
     * accurate, and better in one. (Above the reference's noise the ranking is not measured; the
     * plot draws such points on the noise line.) */
    for (int i = 0; i < nc; i++) {
        cf[i].pareto = 1;
        for (int j = 0; j < nc && cf[i].pareto; j++)
            if (j != i && cf[j].med <= cf[i].med && cf[j].d.psnr >= cf[i].d.psnr &&
                (cf[j].med < cf[i].med || cf[j].d.psnr > cf[i].d.psnr))
                cf[i].pareto = 0;
    }
    /* heat maps on one scale: the largest p99 among the si configurations */
    float vmax = 0;
    for (int i = 0; i < nc; i++)
        if (lt_render_path_is_si((lt_render_path)cf[i].path) && cf[i].m.p99 > vmax) vmax = (float)cf[i].m.p99;
    const uint8_t *mask = lt_session_mask(s);
    for (int i = 0; i < nc; i++) {
        char pi[4400], pe[4400], ph[4400];
        snprintf(pi, sizeof pi, "%s/%s.png", imgdir, cf[i].name);
        snprintf(ph, sizeof ph, "%s/%s-err.png", imgdir, cf[i].name);
        snprintf(pe, sizeof pe, "%s/%s-err.exr", imgdir, cf[i].name);
        lt_metrics tmp;
        lt_metrics_compare(pix[i], ref, W, H, 4, mask, &tmp, heat);
        if (lt_tonemap_write_png(pi, pix[i], W, H, 0, 0.0, err, sizeof err) != 0 ||
            lt_session_write_heat(pe, ph, heat, W, H, vmax, err, sizeof err) != 0)
            goto fail;
    }
    {
        char pi[4400];
        snprintf(pi, sizeof pi, "%s/reference.png", imgdir);
        if (lt_tonemap_write_png(pi, ref, W, H, 0, 0.0, err, sizeof err) != 0) goto fail;
    }
    /* trade.csv */
    lt_text_printf(&csv, "path,spp,res,format,table_bytes,frames,ms_median,psnr,rmse,max,p99,pareto,image,heat,display_psnr,"
                         "mean_rel_error,within_reference_noise\n");
    for (int i = 0; i < nc; i++) {
        int si = lt_render_path_is_si((lt_render_path)cf[i].path);
        char b[6][40];
        lt_text_printf(&csv, "%s,%d,%d,%s,%zu,%d,%.3f,%s,%s,%s,%s,%d,img/%s.png,img/%s-err.png,%s,%s,%d\n",
                       lt_render_path_name((lt_render_path)cf[i].path), cf[i].spp, cf[i].res,
                       si ? lt_tab_format_name(lt_render_path_dfmt((lt_render_path)cf[i].path)) : "float", cf[i].bytes,
                       cf[i].n, cf[i].med, lt_session_jnum(b[0], 40, cf[i].m.psnr), lt_session_jnum(b[1], 40, cf[i].m.rmse),
                       lt_session_jnum(b[2], 40, cf[i].m.max), lt_session_jnum(b[3], 40, cf[i].m.p99), cf[i].pareto,
                       cf[i].name, cf[i].name, lt_session_jnum(b[4], 40, cf[i].d.psnr), lt_session_jnum(b[5], 40, cf[i].d.mre),
                       lt_cli_display_capped(cf[i].d.psnr, dcap));
    }
    char path[4400];
    snprintf(path, sizeof path, "%s/trade.csv", out);
    if (lt_text_write(VERB, &csv, path) != 0) goto done;
    /* the plots: pareto.svg every path and the front; pareto-si.svg the si points alone, zoomed
     * (on the full plot they sit within a fraction of a dB and a few ms: one blob) */
    char title[256];
    snprintf(title, sizeof title, "%s %dx%d, %s: ms per frame vs display PSNR against is %d spp", lt_session_scene(s)->name,
             W, H, strrchr(lt_session_env_spec(s), '/') ? strrchr(lt_session_env_spec(s), '/') + 1 : lt_session_env_spec(s),
             refspp);
    for (int si_only = 0; si_only < 2; si_only++) {
        snprintf(path, sizeof path, "%s/%s", out, si_only ? "pareto-si.svg" : "pareto.svg");
        if (write_plot(path, cf, nc, si_only, title, dcap, err, sizeof err) != 0) goto fail;
    }
    /* equal error */
    int u16 = -1;
    for (int i = 0; i < nc; i++)
        if (cf[i].path == LT_PATH_SI_U16 && (cf[i].res == LT_SI_MU_RES || u16 < 0)) u16 = i;
    char eq[6][512];
    for (int k = 0; k < 6; k++) {
        /* k / 2: 0 display PSNR, 1 linear PSNR, 2 p99 */
        int p = k & 1 ? LT_PATH_FIS : LT_PATH_IS, ix[16], n = 0, by = k < 2 ? 2 : k < 4 ? 0 : 1;
        const char *mn = by == 1 ? "p99" : by == 2 ? "display PSNR" : "linear PSNR";
        double tgt = u16 >= 0 ? score(&cf[u16], by) : 0, shown = by == 1 ? -tgt : tgt;
        const char *unit = by == 1 ? "" : " dB";
        for (int i = 0; i < nc && n < 16; i++)
            if (cf[i].path == p) ix[n++] = i;
        double sp = 0, ms = 0;
        if (u16 < 0) snprintf(eq[k], sizeof eq[k], "%s: no si-u16 configuration in the sweep", lt_render_path_name(p));
        else {
            int r = equal_error(cf, ix, n, tgt, by, &sp, &ms);
            if (r > 0)
                snprintf(eq[k], sizeof eq[k], "%s reaches si-u16's %s %.4g%s at %.1f spp (log-spp interpolation), "
                         "%.1f ms per frame: %.1fx si-u16's %.2f ms",
                         lt_render_path_name(p), mn, shown, unit, sp, ms, ms / cf[u16].med, cf[u16].med);
            else if (r < 0)
                snprintf(eq[k], sizeof eq[k], "%s is already at or better than si-u16's %s %.4g%s at %d spp (%.1f ms: %.1fx "
                         "si-u16's %.2f ms)",
                         lt_render_path_name(p), mn, shown, unit, (int)sp, ms, ms / cf[u16].med, cf[u16].med);
            else
                snprintf(eq[k], sizeof eq[k], "%s does not reach si-u16's %s %.4g%s within %d spp (%.4g at %d spp, "
                         "%.1f ms: %.1fx si-u16's %.2f ms)",
                         lt_render_path_name(p), mn, shown, unit, n ? cf[ix[n - 1]].spp : 0,
                         n ? (by == 1 ? cf[ix[n - 1]].m.p99 : score(&cf[ix[n - 1]], by)) : NAN, n ? cf[ix[n - 1]].spp : 0,
                         n ? cf[ix[n - 1]].med : NAN, n ? cf[ix[n - 1]].med / cf[u16].med : NAN, cf[u16].med);
        }
        if (u16 >= 0 && by == 2 && lt_cli_display_capped(tgt, dcap))
            snprintf(eq[k] + strlen(eq[k]), sizeof eq[k] - strlen(eq[k]),
                     " (si-u16 is within the reference's noise, %.1f dB: not measured)", dcap);
        printf("equal error: %s\n", eq[k]);
    }
    /* where si-u16's error lives, per sphere (its image frame, against the reference) */
    if (u16 >= 0 && lt_cli_display_measure(s, pix[u16], ref, &u16d, err, sizeof err) != 0) goto fail;
    /* the LUT error table */
    snprintf(path, sizeof path, "%s/lut-error.csv", out);
    if (!no_lut && lut_error_table(path, lut_samples, lt_session_threads(s), quick) != 0) {
        snprintf(err, sizeof err, "the LUT error table (lutra tables error) failed");
        goto fail;
    }
    /* index.html */
    lt_text_printf(&html, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>lutra report: %s</title>\n"
                          "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
                          "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
                          ".pair img{margin:2px}.front{font-weight:bold}.capped{color:#999}</style>\n</head>\n<body>\n",
                   lt_session_scene(s)->name);
    lt_text_printf(&html, "<h1>lutra report: %s %dx%d</h1>\n<p>Environment: %s. Reference: is, %d spp, seed 1 (%s). "
                          "Sweep images: is/fis seed 3. Version %s+%s, %s, %d threads. Error over covered pixels: display PSNR "
                          "(the 8-bit sRGB bytes of the PNG after its tone map), mean relative error (MRE), and linear PSNR "
                          "with peak 1. ms: median of %d frame(s), round-robin.</p>\n"
                          "<p><b>The reference's own noise</b> (estimated from a second seed: PSNR(seed 1, seed 2) + 3.01 dB, "
                          "MRE / &radic;2; docs/measuring.md): display %.2f dB, MRE %.2f %%, linear %.2f dB. A figure at or "
                          "above it cannot be told from better by this reference: marked * in the tables, drawn hollow on "
                          "the dashed line in the plots.</p>\n",
                   lt_session_scene(s)->name, W, H, lt_session_env_spec(s), refspp, cached ? "cached" : "rendered", LT_VERSION,
                   LT_GITREV, lt_simd_name(lt_simd_active()), lt_session_threads(s), frames, dcap, 100.0 * noise.all.mre, lcap);
    lt_text_printf(&html, "<h2>Equal error</h2>\n<ul>\n");
    for (int k = 0; k < 6; k++) lt_text_printf(&html, "<li>%s</li>\n", eq[k]);
    lt_text_printf(&html, "</ul>\n<p>By display PSNR (what a viewer sees), by linear PSNR (RMSE: dominated by the few "
                          "largest errors, e.g. mirror images of a sun) and by the 99th-percentile error (the bulk of the "
                          "pixels).</p>\n");
    lt_text_printf(&html, "<h2>Speed against error</h2>\n<p><img src=\"pareto.svg\" alt=\"Pareto plot\"></p>\n"
                          "<p>The si points alone, zoomed (on the plot above they overlap):</p>\n"
                          "<p><img src=\"pareto-si.svg\" alt=\"si paths, zoomed\"></p>\n");
    if (u16 >= 0) {
        char t[128];
        snprintf(t, sizeof t, "Where the error lives: %s against the reference, per sphere", cf[u16].name);
        lt_cli_display_html(&html, t, &u16d, &noise);
    }
    lt_text_printf(&html, "<h2>Trade table</h2>\n<p><a href=\"trade.csv\">trade.csv</a>; bold: on the Pareto front.</p>\n"
                          "<table>\n<tr><th>config</th><th>path</th><th>spp</th><th>res</th><th>table bytes</th><th>frames</th>"
                          "<th>ms</th><th>display PSNR</th><th>MRE %%</th><th>PSNR</th><th>RMSE</th><th>max</th><th>p99</th></tr>\n");
    for (int i = 0; i < nc; i++)
        lt_text_printf(&html, "<tr%s><td>%s</td><td>%s</td><td>%d</td><td>%d</td><td>%zu</td><td>%d</td><td>%.2f</td>"
                              "<td%s>%.2f%s</td><td>%.2f</td><td%s>%.2f%s</td><td>%.3e</td><td>%.3e</td><td>%.3e</td></tr>\n",
                       cf[i].pareto ? " class=\"front\"" : "", cf[i].name, lt_render_path_name((lt_render_path)cf[i].path),
                       cf[i].spp, cf[i].res, cf[i].bytes, cf[i].n, cf[i].med,
                       lt_cli_display_capped(cf[i].d.psnr, dcap) ? " class=\"capped\"" : "", cf[i].d.psnr,
                       lt_cli_display_capped(cf[i].d.psnr, dcap) ? " *" : "", 100.0 * cf[i].d.mre,
                       lt_cli_display_capped(cf[i].m.psnr, lcap) ? " class=\"capped\"" : "", cf[i].m.psnr,
                       lt_cli_display_capped(cf[i].m.psnr, lcap) ? " *" : "", cf[i].m.rmse, cf[i].m.max, cf[i].m.p99);
    lt_text_printf(&html, "</table>\n<h2>Images and error heat maps</h2>\n<p>Left: tone-mapped image; right: |error| (mean "
                          "over RGB) against the reference, one scale 0..%.3g (the largest si p99; larger errors saturate). "
                          "Float maps: img/*-err.exr.</p>\n<p class=\"pair\"><img src=\"img/reference.png\" alt=\"reference\"> "
                          "reference</p>\n",
                   vmax);
    for (int i = 0; i < nc; i++)
        lt_text_printf(&html, "<p class=\"pair\"><img src=\"img/%s.png\" alt=\"%s\"><img src=\"img/%s-err.png\" alt=\"%s "
                              "error\"> %s: display PSNR %.2f dB%s, MRE %.2f %%, PSNR %.2f dB, %.2f ms</p>\n",
                       cf[i].name, cf[i].name, cf[i].name, cf[i].name, cf[i].name, cf[i].d.psnr,
                       lt_cli_display_capped(cf[i].d.psnr, dcap) ? " (within the reference's noise)" : "", 100.0 * cf[i].d.mre,
                       cf[i].m.psnr, cf[i].med);
    if (!no_lut) {
        lt_text_printf(&html, "<h2>LUT error table</h2>\n<p>From <code>lutra tables error --samples %d%s</code>: D "
                              "tables x formats x resolutions (mu and s) against double quadrature; "
                              "<a href=\"lut-error.csv\">lut-error.csv</a>.</p>\n",
                       lut_samples, quick ? " --res-list 8 --only E,Favg" : "");
        html_csv_table(&html, path, 400);
    }
    if (models_s) {
        mo.cache = cache, mo.out = out, mo.refspp = refspp;
        if (lt_cli_error_models(s, &mo, stdout, &mres) != 0) goto done;
        lt_cli_models_html(&html, &mo, &mres);
    }
    lt_text_printf(&html, "</body>\n</html>\n");
    snprintf(path, sizeof path, "%s/index.html", out);
    if (lt_text_write(VERB, &html, path) != 0) goto done;
    printf("wrote %s (trade.csv, pareto.svg, pareto-si.svg, lut-error.csv, img/)\n", path);
    status = 0;
    goto done;
fail:
    lt_cli_error(VERB, "%s", err);
done:
    lt_text_free(&csv);
    lt_text_free(&html);
    for (int i = 0; i < nc; i++) {
        lt_free(cf[i].ms);
        if (pix) lt_free(pix[i]);
    }
    lt_free(pix);
    lt_free(ref);
    lt_free(ref2);
    lt_free(heat);
    lt_session_close(s);
    return status;
}
