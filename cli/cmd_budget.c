/* cli/cmd_budget.c: `lutra budget`: the smallest table and environment set that keeps an image
 * within a PSNR target. Sweeps the si paths (each its D-table and L-map format) over L_spec
 * level-0 sizes and mu resolutions, and measures every image against two references: the is
 * reference (the model itself; cached as in `lutra error`) and the converged split-sum (si-f32
 * with the largest tables of the sweep), so the floor the split-sum approximation sets is apart
 * from what the tables cost. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/display.h"
#include "cli/gate.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "render/metrics.h"

#define VERB "budget"
#define MAXL 16
#define MAXROWS 512

typedef struct row {
    int path, lspec, res;
    size_t bytes;
    lt_metrics vs_ref, vs_conv;
    lt_display_metrics d_ref, d_conv; /* as a viewer sees it */
} row;

typedef struct sweep {
    int paths[LT_PATH_COUNT], np;
    int lspec[MAXL], nl;
    int res[MAXL], nr;
    int conv_lspec, conv_res;
    double clamp; /* compare radiance clamped to [0, clamp] (INFINITY: as it is) */
    double dcap;  /* the reference's display noise (NAN: not measured): figures at or above it get '*' */
} sweep;

/* Renders the selected configuration once into a copy (lt_malloc). */
static float *render_copy(lt_session *s, const lt_session_shade *sh, char *err, size_t errn)
{
    if (lt_session_select(s, sh, err, errn) != 0 || lt_session_render(s, 1, NULL, err, errn) != 0) return NULL;
    size_t n = (size_t)lt_session_width(s) * (size_t)lt_session_height(s) * 4;
    float *o = lt_malloc(n * sizeof(float));
    if (!o) return snprintf(err, errn, "out of memory"), NULL;
    memcpy(o, lt_session_rgba(s), n * sizeof(float));
    return o;
}

static int parse_paths(const char *s, sweep *w)
{
    char buf[256], *it[LT_PATH_COUNT];
    snprintf(buf, sizeof buf, "%s", s);
    int n = lt_opts_split(buf, it, LT_PATH_COUNT);
    if (n <= 0) return lt_cli_error(VERB, "--paths: expected a list such as 'si-u16,si-fixed'"), -1;
    for (int i = 0; i < n; i++) {
        int p = lt_render_path_parse(it[i]);
        if (p < 0 || !lt_render_path_is_si((lt_render_path)p))
            return lt_cli_error(VERB, "--paths: '%s' is not a si path (si-f32, si-f16, si-u16, si-u8, si-fixed)", it[i]), -1;
        w->paths[w->np++] = p;
    }
    return 0;
}

static void row_name(const row *r, char *b, size_t n)
{
    snprintf(b, n, "%s L%d r%d", lt_render_path_name((lt_render_path)r->path), r->lspec, r->res);
}

/* Every configuration of the sweep, L_spec size outermost (its tables are dropped after it). */
static int run_sweep(lt_session *s, const sweep *w, const float *ref, const float *conv, row *rows, int *nrows, int quiet,
                     char *err, size_t errn)
{
    int W = lt_session_width(s), H = lt_session_height(s);
    const uint8_t *mask = lt_session_mask(s); /* run_sweep follows the converged render */
    for (int l = 0; l < w->nl; l++) {
        for (int p = 0; p < w->np; p++)
            for (int r = 0; r < w->nr && *nrows < MAXROWS; r++) {
                row *o = &rows[(*nrows)++];
                memset(o, 0, sizeof *o);
                o->path = w->paths[p], o->lspec = w->lspec[l], o->res = w->res[r];
                lt_session_shade sh = {.path = (lt_render_path)o->path, .model = LT_MODEL_DEFAULT, .mu_res = o->res,
                                       .lspec_size = o->lspec};
                float *img = render_copy(s, &sh, err, errn);
                if (!img) return -1;
                o->bytes = lt_session_table_bytes(s);
                int bad = lt_metrics_compare_clamped(img, ref, W, H, 4, mask, w->clamp, &o->vs_ref, NULL) != 0 ||
                          lt_metrics_compare_clamped(img, conv, W, H, 4, mask, w->clamp, &o->vs_conv, NULL) != 0 ||
                          lt_metrics_display(img, ref, W, H, 4, mask, 0.0, &o->d_ref) != 0 ||
                          lt_metrics_display(img, conv, W, H, 4, mask, 0.0, &o->d_conv) != 0;
                lt_free(img);
                if (bad) return snprintf(err, errn, "non-finite pixels or out of memory comparing images"), -1;
                if (!quiet) {
                    char nm[64];
                    row_name(o, nm, sizeof nm);
                    printf("%-22s %10zu %9.2f %9.2f %10.3e %8.2f%s %7.2f %8.2f\n", nm, o->bytes, o->vs_ref.psnr, o->vs_conv.psnr,
                           o->vs_ref.p99, o->d_ref.psnr, lt_cli_display_capped(o->d_ref.psnr, w->dcap) ? "*" : " ",
                           100.0 * o->d_ref.mre, o->d_conv.psnr);
                    fflush(stdout);
                }
            }
        lt_session_drop_si(s);
    }
    return 0;
}

/* The row with the fewest bytes whose PSNR (against ref, or against conv) reaches target, among
 * the rows of `path` (-1: any path); -1 when none. *best: the row of the highest PSNR. */
static int smallest(const row *rows, int n, int path, int against_conv, double target, int *best)
{
    int k = -1;
    *best = -1;
    for (int i = 0; i < n; i++) {
        if (path >= 0 && rows[i].path != path) continue;
        double q = against_conv ? rows[i].vs_conv.psnr : rows[i].vs_ref.psnr;
        if (*best < 0 || q > (against_conv ? rows[*best].vs_conv.psnr : rows[*best].vs_ref.psnr)) *best = i;
        if (q >= target && (k < 0 || rows[i].bytes < rows[k].bytes)) k = i;
    }
    return k;
}

static void summary(const row *rows, int n, const sweep *w, double target, double floor_db)
{
    static const char *what[2] = {"the is reference", "the converged split-sum"};
    for (int a = 0; a < 2; a++) {
        printf("\nsmallest set with PSNR >= %.1f dB against %s:\n", target, what[a]);
        for (int p = -1; p < w->np; p++) {
            int best, k = smallest(rows, n, p < 0 ? -1 : w->paths[p], a, target, &best);
            char nm[64];
            const char *label = p < 0 ? "any path" : lt_render_path_name((lt_render_path)w->paths[p]);
            if (k >= 0) {
                row_name(&rows[k], nm, sizeof nm);
                printf("  %-9s %-22s %10zu bytes  %.2f dB\n", label, nm, rows[k].bytes,
                       a ? rows[k].vs_conv.psnr : rows[k].vs_ref.psnr);
            } else if (best >= 0) {
                row_name(&rows[best], nm, sizeof nm);
                printf("  %-9s none; the best is %s at %.2f dB\n", label, nm, a ? rows[best].vs_conv.psnr : rows[best].vs_ref.psnr);
            }
        }
    }
    if (floor_db < target)
        printf("\nThe converged split-sum itself is %.2f dB from the is reference: no table set can pass %.1f dB against\n"
               "it, because the error is the split-sum approximation, not the tables (docs/si-fixed.md).\n",
               floor_db, target);
}

static int write_csv(const char *path, const row *rows, int n)
{
    lt_text t = {0};
    lt_text_printf(&t, "path,lspec,mu_res,bytes,psnr_ref,rmse_ref,p99_ref,psnr_conv,rmse_conv,p99_conv,display_psnr_ref,"
                       "mean_rel_error_ref,display_psnr_conv,mean_rel_error_conv\n");
    for (int i = 0; i < n; i++) {
        const row *r = &rows[i];
        lt_text_printf(&t, "%s,%d,%d,%zu,%.4f,%.6e,%.6e,%.4f,%.6e,%.6e,%.4f,%.6e,%.4f,%.6e\n",
                       lt_render_path_name((lt_render_path)r->path), r->lspec, r->res, r->bytes, r->vs_ref.psnr,
                       r->vs_ref.rmse, r->vs_ref.p99, r->vs_conv.psnr, r->vs_conv.rmse, r->vs_conv.p99, r->d_ref.psnr,
                       r->d_ref.mre, r->d_conv.psnr, r->d_conv.mre);
    }
    return lt_text_write(VERB, &t, path);
}

/* The reference against a second seed: no image can be measured closer to the model than this.
 * *dcap: one reference's display noise PSNR (lt_metrics_noise_psnr). */
static int reference_noise(lt_session *s, const char *cache, int spp, double clamp, const float *ref, double *dcap,
                           char *err, size_t errn)
{
    float *ref2 = NULL;
    int cached = 0;
    char path[4300];
    lt_metrics m;
    if (lt_session_reference(s, cache, spp, 2, LT_MODEL_DEFAULT, &ref2, &cached, path, sizeof path, err, errn) != 0) return -1;
    lt_display_metrics d;
    int bad = lt_metrics_compare_clamped(ref2, ref, lt_session_width(s), lt_session_height(s), 4, lt_session_mask(s),
                                         clamp, &m, NULL) != 0 ||
              lt_metrics_display(ref2, ref, lt_session_width(s), lt_session_height(s), 4, lt_session_mask(s), 0.0, &d) != 0;
    lt_free(ref2);
    if (bad) return snprintf(err, errn, "non-finite pixels or out of memory comparing the references"), -1;
    *dcap = lt_metrics_noise_psnr(d.psnr);
    printf("reference noise: seed 2 against seed 1 %.2f dB (RMSE %.3e), %s %s\n", m.psnr, m.rmse,
           cached ? "cached" : "rendered", path);
    printf("  one reference's own noise (docs/measuring.md): linear %.2f dB, display %.2f dB, mean relative error %.2f %%\n",
           lt_metrics_noise_psnr(m.psnr), *dcap, 100.0 * lt_metrics_noise_mre(d.mre));
    return 0;
}

/* --fail-below: every path of the sweep must have a configuration at or above db against the
 * chosen reference; for each that has none, its best configuration is rendered again to show
 * where its worst pixel is. Returns how many paths fail, or -1 with why. */
static int gate(lt_session *s, const sweep *w, const row *rows, int n, int against_conv, double db, const float *ref,
                const float *conv, char *err, size_t errn)
{
    int failed = 0;
    for (int p = 0; p < w->np; p++) {
        int best;
        if (smallest(rows, n, w->paths[p], against_conv, db, &best) >= 0 || best < 0) continue;
        const row *r = &rows[best];
        lt_session_shade sh = {.path = (lt_render_path)r->path, .model = LT_MODEL_DEFAULT, .mu_res = r->res,
                               .lspec_size = r->lspec};
        float *img = render_copy(s, &sh, err, errn);
        if (!img) return -1;
        lt_cli_worst wp = lt_cli_worst_pixel(img, against_conv ? conv : ref, lt_session_width(s), lt_session_height(s), 4,
                                             lt_session_mask(s), w->clamp);
        lt_free(img);
        char nm[64];
        row_name(r, nm, sizeof nm);
        fprintf(stderr, "lutra budget: FAIL %s: no configuration reaches --fail-below %g dB against %s; the best, %s, is "
                        "%.2f dB; ",
                lt_render_path_name((lt_render_path)r->path), db, against_conv ? "the converged split-sum" : "the is reference",
                nm, against_conv ? r->vs_conv.psnr : r->vs_ref.psnr);
        lt_cli_worst_print(stderr, &wp);
        fputc('\n', stderr);
        failed++;
    }
    return failed;
}

static int max_of(const int *v, int n)
{
    int m = v[0];
    for (int i = 1; i < n; i++) m = v[i] > m ? v[i] : m;
    return m;
}

int lt_cmd_budget(int argc, char **argv)
{
    static const lt_verb_info v = {
        VERB, "[--scene S] [--env E] [--size WxH] [--target-db DB] [--paths LIST] [--lspec-list LIST] [--res-list LIST]",
        "The smallest table and environment set that keeps PSNR (peak 1, covered pixels) at --target-db\n"
        "or better. Renders every si path of --paths at every L_spec level-0 size of --lspec-list and\n"
        "every mu resolution of --res-list, and compares each image with the is reference at\n"
        "--reference-spp (cached as in `lutra error`) and with the converged split-sum: si-f32 at\n"
        "--converged-lspec and --converged-res (default: the largest of the lists). Bytes are the\n"
        "path's whole set: D slices, L_spec in the path's format and the SH coefficients (si-fixed:\n"
        "its integer set). Prints each configuration, then the smallest set per path against each\n"
        "reference; --csv writes every row. The reference's own noise (a second seed against the\n"
        "first, + 3.01 dB for one reference: docs/measuring.md) is printed too: it caps the PSNR any image\n"
        "can reach against it, and rows at or above it are marked '*'. Beside the linear PSNR: display\n"
        "PSNR (the PNG's 8-bit bytes) and mean relative error, in the table and the CSV. --clamp V\n"
        "compares radiance clamped to [0, V]: a sub-pixel sun glint (thousands, point-sampled by every\n"
        "path) then weighs as one saturated pixel instead of deciding the figure. --fail-below DB gates a\n"
        "CI job: when some path has no configuration at DB or above (against the converged split-sum,\n"
        "or the is reference with --fail-against is) it prints that path's best configuration and its\n"
        "worst pixel and exits 3.",
        "lutra budget --env ../shared/data/envmaps/venice_sunset_1k.hdr --csv out/budget.csv"};
    const char *scene = "chart", *env = NULL, *cache = "out/cache", *csv = NULL;
    const char *paths_s = "si-u8,si-u16,si-f16,si-f32,si-fixed", *lspec_s = "16,32,64,128,256,512,1024", *res_s = "8,16,32,64";
    int w = 320, h = 180, refspp = LT_CLI_REFERENCE_SPP, segments = 0, conv_l = 0, conv_r = 0, no_noise = 0;
    double target = 40, clamp = 0, fail_below = NAN;
    const char *fail_against = "converged";
    const char *reflect_s = "taps";
    lt_cli_common c = {0};
    const char *tables_dir = NULL;
    const lt_opt opts[] = {
        LT_TABLES_OPT(&tables_dir),
        {"scene", LT_OPT_STRING, &scene, "S", "scene name or file (default chart)", .dst2 = NULL},
        {"env", LT_OPT_STRING, &env, "FILE|studio", "environment (default: the scene's)", .dst2 = NULL},
        {"size", LT_OPT_SIZE, &w, "WxH", "image size (default 320x180)", .dst2 = &h},
        {"segments", LT_OPT_INT, &segments, "N", "chart sphere segments (default 32)", .min = 4, .max = 4096,
         .multiple = 2},
        {"reference-spp", LT_OPT_INT, &refspp, "N", "is reference samples (default " LT_CLI_STR(LT_CLI_REFERENCE_SPP) ")", .min = 1, .max = 1 << 20},
        {"target-db", LT_OPT_DOUBLE, &target, "DB", "the PSNR to keep (default 40)", .min = 0, .max = 200},
        {"paths", LT_OPT_STRING, &paths_s, "LIST", "si paths (default si-u8,si-u16,si-f16,si-f32,si-fixed)", .dst2 = NULL},
        {"lspec-list", LT_OPT_STRING, &lspec_s, "LIST", "L_spec level-0 sizes (default 16,32,...,1024)", .dst2 = NULL},
        {"res-list", LT_OPT_STRING, &res_s, "LIST", "mu resolutions of the D slices (default 8,16,32,64)", .dst2 = NULL},
        {"converged-lspec", LT_OPT_INT, &conv_l, "N", "L_spec size of the converged split-sum", .min = 8, .max = 4096},
        {"converged-res", LT_OPT_INT, &conv_r, "N", "mu resolution of the converged split-sum", .min = 2, .max = 4096},
        {"clamp", LT_OPT_DOUBLE, &clamp, "V", "compare radiance clamped to [0, V] (default: unclamped)", .min = 1e-6,
         .max = 1e30},
        {"cache", LT_OPT_STRING, &cache, "DIR", "reference cache (default out/cache)", .dst2 = NULL},
        {"csv", LT_OPT_STRING, &csv, "FILE", "write every configuration as CSV", .dst2 = NULL},
        {"fail-below", LT_OPT_DOUBLE, &fail_below, "DB", "exit 3 when a path has no configuration at DB or above",
         .min = -1000, .max = 1000},
        {"fail-against", LT_OPT_CHOICE, &fail_against, "R", "the reference of --fail-below: converged (default) or is",
         .choices = "converged|is"},
        {"no-noise", LT_OPT_FLAG, &no_noise, NULL, "skip the second-seed reference (its noise estimate)", .dst2 = NULL},
        LT_CLI_REFLECT_OPT(&reflect_s),
        LT_CLI_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(VERB, &c) != 0) return 2;
    sweep sw = {0};
    if (parse_paths(paths_s, &sw) != 0) return 2;
    if ((sw.nl = lt_opts_ints(VERB, "lspec-list", lspec_s, sw.lspec, MAXL, 8, 4096)) < 0) return 2;
    if ((sw.nr = lt_opts_ints(VERB, "res-list", res_s, sw.res, MAXL, 2, 4096)) < 0) return 2;
    sw.conv_lspec = conv_l ? conv_l : max_of(sw.lspec, sw.nl);
    sw.conv_res = conv_r ? conv_r : max_of(sw.res, sw.nr);
    sw.clamp = clamp > 0 ? clamp : INFINITY;
    sw.dcap = NAN;

    char err[2048], refpath[4300];
    int reflect = lt_cli_reflect(reflect_s);
    lt_session_opts so = {scene, env, w, h, segments, lt_cli_threads(&c), 0, 0, NULL, reflect, 0, LT_COLOR_F32, 0, tables_dir};
    lt_session *s = lt_session_open(&so, err, sizeof err);
    if (!s) return lt_cli_error(VERB, "%s", err), 1;
    int W = lt_session_width(s), H = lt_session_height(s), cached = 0, nrows = 0, status = 1;
    float *ref = NULL, *conv = NULL;
    row *rows = lt_calloc(MAXROWS, sizeof *rows);
    if (!rows) goto fail_oom;
    printf("lutra budget: %s %dx%d under %s, target %.1f dB, %d configurations, %s, %d threads\n",
           lt_session_scene(s)->name, W, H, lt_session_env_spec(s), target, sw.np * sw.nl * sw.nr,
           lt_simd_name(lt_simd_active()), lt_session_threads(s));
    if (clamp > 0) printf("PSNR over radiance clamped to [0, %g] (the displayable range at that white)\n", clamp);
    else printf("PSNR over linear radiance, unclamped (peak 1)\n");
    fflush(stdout);
    if (lt_session_reference(s, cache, refspp, 1, LT_MODEL_DEFAULT, &ref, &cached, refpath, sizeof refpath, err, sizeof err) != 0)
        goto fail;
    printf("reference: is %d spp, %s %s\n", refspp, cached ? "cached" : "rendered", refpath);
    lt_session_shade cs = {.path = LT_PATH_SI_F32, .model = LT_MODEL_DEFAULT, .mu_res = sw.conv_res, .lspec_size = sw.conv_lspec};
    if (!(conv = render_copy(s, &cs, err, sizeof err))) goto fail;
    lt_metrics floor_m;
    lt_display_metrics floor_d;
    if (lt_metrics_compare_clamped(conv, ref, W, H, 4, lt_session_mask(s), sw.clamp, &floor_m, NULL) != 0 ||
        lt_metrics_display(conv, ref, W, H, 4, lt_session_mask(s), 0.0, &floor_d) != 0)
        goto fail_oom;
    if (!no_noise && reference_noise(s, cache, refspp, sw.clamp, ref, &sw.dcap, err, sizeof err) != 0) goto fail;
    lt_session_drop_si(s);
    printf("converged split-sum: si-f32 L_spec %d, %d mu nodes; against the reference %.2f dB (RMSE %.3e, p99 %.3e)\n",
           sw.conv_lspec, sw.conv_res, floor_m.psnr, floor_m.rmse, floor_m.p99);
    printf("  as a viewer sees it: display PSNR %.2f dB, mean relative error %.2f %%", floor_d.psnr, 100.0 * floor_d.mre);
    if (!isnan(sw.dcap))
        printf("; the reference's noise is %.2f dB above it (%s)", sw.dcap - floor_d.psnr,
               sw.dcap - floor_d.psnr >= 10 ? "at least 10: the floor is measured" : "below 10 dB: raise --reference-spp");
    printf("\n\n");
    if (!c.quiet)
        printf("%-22s %10s %9s %9s %10s %9s %7s %8s\n", "configuration", "bytes", "vs ref", "vs conv", "p99 ref", "disp ref",
               "MRE%", "disp conv");
    if (run_sweep(s, &sw, ref, conv, rows, &nrows, c.quiet, err, sizeof err) != 0) goto fail;
    summary(rows, nrows, &sw, target, floor_m.psnr);
    if (csv && write_csv(csv, rows, nrows) != 0) goto done;
    if (csv) printf("wrote %s\n", csv);
    status = 0;
    if (!isnan(fail_below)) {
        int against_conv = strcmp(fail_against, "converged") == 0;
        int nf = gate(s, &sw, rows, nrows, against_conv, fail_below, ref, conv, err, sizeof err);
        if (nf < 0) goto fail;
        if (nf) status = LT_CLI_EXIT_BELOW;
        else printf("PASS: every path has a configuration at or above %g dB against %s\n", fail_below,
                    against_conv ? "the converged split-sum" : "the is reference");
    }
    goto done;
fail_oom:
    snprintf(err, sizeof err, "out of memory or non-finite pixels");
fail:
    lt_cli_error(VERB, "%s", err);
done:
    lt_free(rows);
    lt_free(ref);
    lt_free(conv);
    lt_session_close(s);
    return status;
}
