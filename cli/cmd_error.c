/* cli/cmd_error.c: `lutra error`: image error against a converged `is` reference (cached as EXR),
 * over covered pixels (render/metrics.h), split into its parts (DESIGN.md section 6), with heat
 * maps per path (EXR + false-colour PNG with a scale bar). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/display.h"
#include "cli/error_models.h"
#include "cli/gate.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "io/json.h"
#include "io/tonemap.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "render/metrics.h"

#define VERB "error"

typedef struct img {
    char name[48];   /* "si-u16", "is-1024-reduced", ... */
    float *px;       /* w*h*4 */
    double ms;
    size_t bytes;
} img;

static int render_into(lt_session *s, const lt_session_shade *sh, img *out, const char *name, char *err, size_t errn)
{
    lt_session_times t;
    if (lt_session_select(s, sh, err, errn) != 0 || lt_session_render(s, 1, &t, err, errn) != 0) return -1;
    size_t n = (size_t)lt_session_width(s) * (size_t)lt_session_height(s) * 4;
    out->px = lt_malloc(n * sizeof(float));
    if (!out->px) return snprintf(err, errn, "out of memory"), -1;
    memcpy(out->px, lt_session_rgba(s), n * sizeof(float));
    out->ms = t.total[0];
    out->bytes = lt_session_table_bytes(s);
    snprintf(out->name, sizeof out->name, "%s", name);
    return 0;
}

typedef struct part {
    const char *what;
    const float *a, *b;
    const char *an, *bn;
} part;

typedef struct cmp_row {
    char what[64], a[48], b[48];
    lt_metrics m;
    lt_cli_display d; /* as a viewer sees it */
} cmp_row;

static void print_row(FILE *tx, const cmp_row *r)
{
    fprintf(tx, "%-14s %-18s %-18s %10.3e %8.2f %10.3e %10.3e %8.2f %7.2f\n", r->what, r->a, r->b, r->m.rmse, r->m.psnr,
            r->m.max, r->m.p99, r->d.all.psnr, 100.0 * r->d.all.mre);
}

static void json_metrics(lt_json *j, const lt_metrics *m)
{
    lt_json_uint(j, "pixels", m->pixels);
    lt_json_numf(j, "rmse", m->rmse, 6);
    lt_json_numf(j, "psnr", m->psnr, 6); /* +Inf (identical images) is null */
    lt_json_numf(j, "max", m->max, 6);
    lt_json_numf(j, "p99", m->p99, 6);
}

/* The row's linear figures, then its display figures ("display": overall, rows, cols, cells). */
static void json_row(lt_json *j, const cmp_row *r)
{
    json_metrics(j, &r->m);
    lt_json_numf(j, "display_psnr", r->d.all.psnr, 6);
    lt_json_numf(j, "mean_rel_error", r->d.all.mre, 6);
    lt_cli_display_json(j, "display", &r->d);
}

int lt_cmd_error(int argc, char **argv)
{
    static const lt_verb_info v = {
        VERB, "[--scene S] [--env E] [--reference-spp N] [--paths LIST] [--out DIR] [--json FILE] [--size WxH]",
        "Renders every path once and measures its error against an `is` reference at\n"
        "--reference-spp samples (rendered once, cached as EXR in --cache under a key of scene,\n"
        "environment (path, size, mtime), spp, seed, model, size and code version; \"cached\" or\n"
        "\"rendered\" is printed). Metrics over covered pixels: RMSE, PSNR (peak 1), max and 99th\n"
        "percentile absolute error. The parts: si-f32 vs reference (split-sum error); si-f16, si-u16,\n"
        "si-u8 vs si-f32 (quantization); si-fixed vs si-u16 (arithmetic and lookup: si-fixed reads\n"
        "L_spec as --reflect centroid does, at its material's own levels);\n"
        "is --model reduced vs the (original) reference at the reference spp (the paper's reduction); the\n"
        "reference against a second seed (its own noise). Beside the linear figures, as a viewer sees\n"
        "them: display PSNR (the 8-bit sRGB bytes of the PNG, after its tone map) and the mean relative\n"
        "error, over covered pixels; --by-sphere prints them per chart sphere, roughness row and\n"
        "material column (JSON always has them). The reference's own noise is estimated from the\n"
        "second seed (one reference: PSNR(seed1, seed2) + 3.01 dB; docs/measuring.md); figures at or\n"
        "above it are marked '*': the reference cannot tell them from better. Heat maps of |error| (mean over RGB) per\n"
        "path: DIR/<path>-err.exr and a false-colour DIR/<path>-err.png with a scale bar.\n"
        "--fail-below DB gates a CI job: when any path of --paths is below DB dB PSNR against the\n"
        "reference it prints the path, its PSNR and its worst pixel (x, y, channel, both values) and\n"
        "exits 3 (1 is a run that failed, 2 a usage error).",
        "lutra error --env ../shared/data/envmaps/venice_sunset_1k.hdr --json out/error/error.json"};
    const char *scene = "chart", *env = NULL, *paths_s = NULL, *out = "out/error";
    const char *json = NULL, *cache = NULL;
    const char *models_s = NULL;
    int refspp = LT_CLI_REFERENCE_SPP, spp = 16, w = 640, h = 360, no_noise = 0, segments = 0, lspec = 0, by_sphere = 0;
    double fail_below = NAN;
    const char *reflect_s = "taps";
    lt_cli_common c = {0};
    const char *tables_dir = NULL;
    const lt_opt opts[] = {
        LT_TABLES_OPT(&tables_dir),
        {"scene", LT_OPT_STRING, &scene, "S", "scene name or file (default chart)", .dst2 = NULL},
        {"env", LT_OPT_STRING, &env, "FILE|studio", "environment (default: the scene's)", .dst2 = NULL},
        {"reference-spp", LT_OPT_INT, &refspp, "N", "samples per pixel of the is reference (default " LT_CLI_STR(LT_CLI_REFERENCE_SPP) ")", .min = 1,
         .max = 1 << 20},
        {"paths", LT_OPT_STRING, &paths_s, "LIST", "paths compared with the reference (default every path)", .dst2 = NULL},
        {"spp", LT_OPT_INT, &spp, "N", "samples per pixel of is and fis in --paths (default 16)", .min = 1, .max = 1 << 20},
        {"size", LT_OPT_SIZE, &w, "WxH", "image size (default 640x360)", .dst2 = &h},
        {"segments", LT_OPT_INT, &segments, "N", "chart sphere segments (default 32)", .min = 4, .max = 4096,
         .multiple = 2},
        {"lspec-size", LT_OPT_INT, &lspec, "N", "si L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        {"out", LT_OPT_STRING, &out, "DIR", "images and heat maps (default out/error)", .shortname = 'o'},
        {"cache", LT_OPT_STRING, &cache, "DIR", "reference cache (default out/cache)", .dst2 = NULL},
        {"json", LT_OPT_STRING, &json, "FILE", "write the figures as JSON (- for stdout; the table then goes to stderr)",
         .dst2 = NULL},
        {"fail-below", LT_OPT_DOUBLE, &fail_below, "DB", "exit 3 when a path's PSNR against the reference is below DB",
         .min = -1000, .max = 1000},
        {"no-noise", LT_OPT_FLAG, &no_noise, NULL, "skip the second-seed reference (its noise estimate)", .dst2 = NULL},
        {"models", LT_OPT_STRING, &models_s, "LIST", "compare diffuse variants (all or " LT_MODEL_CHOICES ") with is --model original instead", .dst2 = NULL},
        {"by-sphere", LT_OPT_FLAG, &by_sphere, NULL, "print display PSNR and relative error per chart sphere, row, column",
         .dst2 = NULL},
        LT_CLI_REFLECT_OPT(&reflect_s),
        LT_CLI_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(VERB, &c) != 0) return 2;
    /* with --json - stdout carries the JSON alone: the table goes to stderr */
    FILE *tx = json && strcmp(json, "-") == 0 ? stderr : stdout;
    if (!cache) cache = "out/cache";
    int paths[LT_PATH_COUNT + 4], np = 0;
    if (!paths_s) /* every path the renderer has (si-fixed included once it exists) */
        for (int p = 0; p < LT_PATH_COUNT; p++) paths[np++] = p;
    else {
        char buf[256], *it[16];
        snprintf(buf, sizeof buf, "%s", paths_s);
        int n = lt_opts_split(buf, it, 16);
        if (n <= 0) return lt_cli_error(VERB, "--paths: expected a list such as 'si-u16,is'"), 2;
        for (int i = 0; i < n; i++) {
            int p = lt_render_path_parse(it[i]);
            if (p < 0) return lt_cli_error(VERB, "--paths: unknown path '%s'", it[i]), 2;
            paths[np++] = p;
        }
    }
    char err[2048];
    if (lt_session_mkdirs(out, err, sizeof err) != 0) return lt_cli_error(VERB, "%s", err), 1;
    int reflect = lt_cli_reflect(reflect_s);
    lt_session_opts so = {scene, env, w, h, segments, lt_cli_threads(&c), 0, lspec, NULL, reflect, 0, LT_COLOR_F32, 0, tables_dir};
    lt_cli_error_models_opts mo = {.cache = cache, .out = out, .refspp = refspp, .no_noise = no_noise, .by_sphere = by_sphere};
    if (models_s && (mo.n = lt_cli_error_models_parse(VERB, models_s, mo.kinds)) < 0) return 2;
    lt_session *s = lt_session_open(&so, err, sizeof err);
    if (!s) return lt_cli_error(VERB, "%s", err), 1;
    if (models_s) {
        int rc_m = lt_cli_error_models(s, &mo, tx, NULL);
        lt_session_close(s);
        return rc_m;
    }
    int W = lt_session_width(s), H = lt_session_height(s);
    size_t npx = (size_t)W * (size_t)H;
    int status = 1, nimg = 0;
    img imgs[24];
    memset(imgs, 0, sizeof imgs);
    float *ref = NULL, *ref2 = NULL, *orig = NULL, *heat = lt_malloc(npx * sizeof(float));
    cmp_row rows[40];
    int nrows = 0;
    lt_json js;
    lt_json_init(&js);
    char refpath[4300], b2[4300];
    int cached = 0, cached2 = 0, cached3 = 0;
    if (!heat) goto done;
    if (!c.quiet) {
        fprintf(tx, "lutra error: %s %dx%d under %s, reference is %d spp (seed 1), %s, %d threads\n", lt_session_scene(s)->name,
               W, H, lt_session_env_spec(s), refspp, lt_simd_name(lt_simd_active()), lt_session_threads(s));
        fflush(tx);
    }
    /* the references: is of the default (original) model (seed 1), its second seed, is reduced */
    if (lt_session_reference(s, cache, refspp, 1, LT_MODEL_DEFAULT, &ref, &cached, refpath, sizeof refpath, err, sizeof err) != 0)
        goto fail;
    fprintf(tx, "reference: %s %s\n", cached ? "cached" : "rendered", refpath);
    fflush(tx);
    if (!no_noise) {
        if (lt_session_reference(s, cache, refspp, 2, LT_MODEL_DEFAULT, &ref2, &cached2, b2, sizeof b2, err, sizeof err) != 0)
            goto fail;
        fprintf(tx, "reference, second seed: %s %s\n", cached2 ? "cached" : "rendered", b2);
    }
    if (lt_session_reference(s, cache, refspp, 1, LT_MODEL_REDUCED, &orig, &cached3, b2, sizeof b2, err, sizeof err) != 0)
        goto fail;
    fprintf(tx, "reference, reduced model: %s %s\n", cached3 ? "cached" : "rendered", b2);
    fflush(tx);
    /* the renders: every path asked for, plus the si paths the parts need */
    int need[LT_PATH_COUNT + 4];
    memset(need, 0, sizeof need);
    for (int i = 0; i < np; i++) need[paths[i]] = 1;
    for (int p = 0; p < LT_PATH_COUNT; p++)
        if (lt_render_path_is_si((lt_render_path)p)) need[p] = 1;
    int fixed = lt_render_path_parse("si-fixed");
    int idx[LT_PATH_COUNT + 4];
    for (int p = 0; p < LT_PATH_COUNT; p++) {
        idx[p] = -1;
        if (!need[p]) continue;
        /* seed 3: independent of both references (seeds 1 and 2); at --spp = --reference-spp, seed 1
         * would be the reference itself, measured as +Inf */
        lt_session_shade sh = {.path = (lt_render_path)p, .spp = spp, .seed = 3, .model = LT_MODEL_DEFAULT, .mu_res = 0};
        if (render_into(s, &sh, &imgs[nimg], lt_render_path_name((lt_render_path)p), err, sizeof err) != 0) goto fail;
        idx[p] = nimg++;
    }
    const uint8_t *mask = lt_session_mask(s);
#define IMG(p) (idx[p] >= 0 ? imgs[idx[p]].px : NULL)
    /* the parts */
    part parts[12];
    int npart = 0;
    char refname[48], ref2name[48], origname[48];
    snprintf(refname, sizeof refname, "is-%d", refspp);
    snprintf(ref2name, sizeof ref2name, "is-%d-seed2", refspp);
    snprintf(origname, sizeof origname, "is-%d-reduced", refspp);
    parts[npart++] = (part){"split-sum", IMG(LT_PATH_SI_F32), ref, "si-f32", refname};
    parts[npart++] = (part){"quantization", IMG(LT_PATH_SI_F16), IMG(LT_PATH_SI_F32), "si-f16", "si-f32"};
    parts[npart++] = (part){"quantization", IMG(LT_PATH_SI_U16), IMG(LT_PATH_SI_F32), "si-u16", "si-f32"};
    parts[npart++] = (part){"quantization", IMG(LT_PATH_SI_U8), IMG(LT_PATH_SI_F32), "si-u8", "si-f32"};
    if (fixed >= 0 && fixed < LT_PATH_COUNT + 4 && idx[fixed] >= 0)
        parts[npart++] = (part){"arithmetic", IMG(fixed), IMG(LT_PATH_SI_U16), "si-fixed", "si-u16"};
    parts[npart++] = (part){"reduction", orig, ref, origname, refname};
    if (ref2) parts[npart++] = (part){"ref-noise", ref2, ref, ref2name, refname};
    fprintf(tx, "\n%-14s %-18s %-18s %10s %8s %10s %10s %8s %7s\n", "part", "image", "against", "RMSE", "PSNR", "max", "p99",
            "dispPSNR", "MRE%");
    for (int i = 0; i < npart; i++) {
        cmp_row *r = &rows[nrows];
        snprintf(r->what, sizeof r->what, "%s", parts[i].what);
        snprintf(r->a, sizeof r->a, "%s", parts[i].an);
        snprintf(r->b, sizeof r->b, "%s", parts[i].bn);
        if (lt_metrics_compare(parts[i].a, parts[i].b, W, H, 4, mask, &r->m, heat) != 0) {
            snprintf(err, sizeof err, "%s vs %s: a compared value is not finite", r->a, r->b);
            goto fail;
        }
        if (lt_cli_display_measure(s, parts[i].a, parts[i].b, &r->d, err, sizeof err) != 0) goto fail;
        char pe[4200], pp[4200];
        snprintf(pe, sizeof pe, "%s/part-%s-vs-%s.exr", out, r->a, r->b);
        snprintf(pp, sizeof pp, "%s/part-%s-vs-%s.png", out, r->a, r->b);
        /* scale: twice the p99 (a few sun-glint pixels would otherwise flatten the map; they saturate) */
        float pv = (float)(2.0 * r->m.p99);
        if (lt_session_write_heat(pe, pp, heat, W, H, pv > 0 ? pv : 0, err, sizeof err) != 0) goto fail;
        print_row(tx, r);
        nrows++;
    }
    lt_cli_display noise;
    if (ref2) {
        const cmp_row *nr = &rows[nrows - 1];
        if (lt_cli_display_noise(s, ref2, ref, &noise, err, sizeof err) != 0) goto fail;
        fprintf(tx, "reference noise: the two seeds differ by RMSE %.3e, so one reference carries about %.3e (RMSE / sqrt 2):\n"
                    "  linear %.2f dB, display %.2f dB, mean relative error %.2f %% (docs/measuring.md: PSNR(seed1, seed2) "
                    "+ 3.01 dB, MRE / sqrt 2)\n",
                nr->m.rmse, nr->m.rmse / sqrt(2.0), lt_metrics_noise_psnr(nr->m.psnr), noise.all.psnr, 100.0 * noise.all.mre);
    }
    const lt_cli_display *noisep = ref2 ? &noise : NULL;
    const double dcap = ref2 ? noise.all.psnr : NAN, lcap = ref2 ? lt_metrics_noise_psnr(rows[nrows - 1].m.psnr) : NAN;
    /* each path vs the reference, on one common heat scale (the largest p99) */
    int first_path_row = nrows;
    float vmax = 0;
    for (int i = 0; i < np; i++) {
        cmp_row *r = &rows[nrows++];
        const img *im = &imgs[idx[paths[i]]];
        snprintf(r->what, sizeof r->what, "vs-reference");
        snprintf(r->a, sizeof r->a, "%s", im->name);
        snprintf(r->b, sizeof r->b, "%s", refname);
        if (lt_metrics_compare(im->px, ref, W, H, 4, mask, &r->m, NULL) != 0) {
            snprintf(err, sizeof err, "%s: a compared value is not finite", im->name);
            goto fail;
        }
        if (lt_cli_display_measure(s, im->px, ref, &r->d, err, sizeof err) != 0) goto fail;
        if (r->m.p99 > vmax) vmax = (float)r->m.p99;
    }
    fprintf(tx, "\n%-8s %5s %10s %10s %9s %10s %10s %10s %9s %7s\n", "path", "spp", "ms", "bytes", "PSNR", "RMSE", "max", "p99",
            "dispPSNR", "MRE%");
    for (int i = 0; i < np; i++) {
        cmp_row *r = &rows[first_path_row + i];
        const img *im = &imgs[idx[paths[i]]];
        lt_metrics_compare(im->px, ref, W, H, 4, mask, &r->m, heat);
        char pe[4200], pp[4200], pi[4200];
        snprintf(pe, sizeof pe, "%s/%s-err.exr", out, im->name);
        snprintf(pp, sizeof pp, "%s/%s-err.png", out, im->name);
        snprintf(pi, sizeof pi, "%s/%s.png", out, im->name);
        if (lt_session_write_heat(pe, pp, heat, W, H, vmax, err, sizeof err) != 0 ||
            lt_tonemap_write_png(pi, im->px, W, H, 0, 0.0, err, sizeof err) != 0)
            goto fail;
        fprintf(tx, "%-8s %5d %10.2f %10zu %8.2f%s %10.3e %10.3e %10.3e %8.2f%s %7.2f\n", im->name,
               lt_render_path_is_si((lt_render_path)paths[i]) ? 0 : spp, im->ms, im->bytes, r->m.psnr,
               lt_cli_display_capped(r->m.psnr, lcap) ? "*" : " ", r->m.rmse, r->m.max, r->m.p99, r->d.all.psnr,
               lt_cli_display_capped(r->d.all.psnr, dcap) ? "*" : " ", 100.0 * r->d.all.mre);
    }
    if (ref2)
        fprintf(tx, "(* at or above the reference's own noise, linear %.2f dB / display %.2f dB: not measurably better)\n",
                lcap, dcap);
    if (by_sphere) {
        for (int i = 0; i < np; i++) {
            char t[128];
            snprintf(t, sizeof t, "%s against %s", imgs[idx[paths[i]]].name, refname);
            lt_cli_display_print_grid(tx, t, &rows[first_path_row + i].d, noisep);
        }
        if (noisep) lt_cli_display_print_grid(tx, "the reference's own noise (from the second seed)", noisep, NULL);
    }
    {
        char pi[4200];
        snprintf(pi, sizeof pi, "%s/reference.png", out);
        if (lt_tonemap_write_png(pi, ref, W, H, 0, 0.0, err, sizeof err) != 0) goto fail;
    }
    fprintf(tx, "heat maps: %s/<path>-err.{exr,png} (|error| mean over RGB, common scale 0..%.3g = the largest p99), "
           "%s/part-*.png (each 0..2 x its p99)\n",
           out, vmax, out);
    if (json) {
        lt_json_object(&js, NULL);
        lt_json_meta(&js, "lutra-error/2",
                     &(lt_json_meta_info){.scene = lt_session_scene(s)->name, .scene_source = lt_session_scene(s)->source,
                                          .env = lt_session_env_spec(s), .threads = lt_session_threads(s)});
        lt_json_int(&js, "width", W);
        lt_json_int(&js, "height", H);
        lt_json_object(&js, "reference");
        lt_json_str(&js, "path", "is");
        lt_json_int(&js, "spp", refspp);
        lt_json_int(&js, "seed", 1);
        lt_json_bool(&js, "cached", cached);
        lt_json_str(&js, "file", refpath);
        if (ref2) {
            lt_json_numf(&js, "noise_psnr", lcap, 6);
            lt_json_numf(&js, "noise_display_psnr", dcap, 6);
            lt_json_numf(&js, "noise_mean_rel_error", noise.all.mre, 6);
            lt_cli_display_json(&js, "noise_display", &noise);
        }
        lt_json_end(&js);
        lt_json_array(&js, "parts");
        for (int i = 0; i < first_path_row; i++) {
            lt_json_object(&js, NULL);
            lt_json_str(&js, "part", rows[i].what);
            lt_json_str(&js, "image", rows[i].a);
            lt_json_str(&js, "against", rows[i].b);
            json_row(&js, &rows[i]);
            lt_json_end(&js);
        }
        lt_json_end(&js);
        lt_json_array(&js, "paths");
        for (int i = 0; i < np; i++) {
            const img *im = &imgs[idx[paths[i]]];
            char f[3][80];
            snprintf(f[0], sizeof f[0], "%s-err.exr", im->name);
            snprintf(f[1], sizeof f[1], "%s-err.png", im->name);
            snprintf(f[2], sizeof f[2], "%s.png", im->name);
            lt_json_object(&js, NULL);
            lt_json_str(&js, "path", im->name);
            lt_json_int(&js, "spp", lt_render_path_is_si((lt_render_path)paths[i]) ? 0 : spp);
            lt_json_numf(&js, "ms", im->ms, 6);
            lt_json_uint(&js, "table_bytes", im->bytes);
            json_row(&js, &rows[first_path_row + i]);
            if (ref2) lt_json_bool(&js, "within_reference_noise", lt_cli_display_capped(rows[first_path_row + i].d.all.psnr, dcap));
            lt_json_str(&js, "heat_exr", f[0]);
            lt_json_str(&js, "heat_png", f[1]);
            lt_json_str(&js, "image", f[2]);
            if (!isnan(fail_below)) lt_json_bool(&js, "passes", !(rows[first_path_row + i].m.psnr < fail_below));
            lt_json_end(&js);
        }
        lt_json_end(&js);
        if (!isnan(fail_below)) lt_json_num(&js, "fail_below_db", fail_below);
        lt_json_end(&js);
        if (lt_json_write_file(&js, json, err, sizeof err) != 0) goto fail;
        if (strcmp(json, "-") != 0) fprintf(tx, "wrote %s\n", json);
    }
    status = 0;
    /* the gate, after every output is written: a CI job keeps the figures of a failing run */
    if (!isnan(fail_below)) {
        int below = 0;
        for (int i = 0; i < np; i++) {
            const cmp_row *r = &rows[first_path_row + i];
            if (!(r->m.psnr < fail_below)) continue;
            const img *im = &imgs[idx[paths[i]]];
            lt_cli_worst wp = lt_cli_worst_pixel(im->px, ref, W, H, 4, mask, INFINITY);
            fprintf(stderr, "lutra error: FAIL %s: PSNR %.2f dB is below --fail-below %g dB against %s; ", im->name,
                    r->m.psnr, fail_below, refname);
            lt_cli_worst_print(stderr, &wp);
            fputc('\n', stderr);
            below++;
        }
        if (below) status = LT_CLI_EXIT_BELOW;
        else fprintf(tx, "PASS: every path is at or above %g dB against %s\n", fail_below, refname);
    }
    goto done;
fail:
    lt_cli_error(VERB, "%s", err);
done:
    lt_json_free(&js);
    for (int i = 0; i < nimg; i++) lt_free(imgs[i].px);
    lt_free(ref);
    lt_free(ref2);
    lt_free(orig);
    lt_free(heat);
    lt_session_close(s);
    return status;
}
