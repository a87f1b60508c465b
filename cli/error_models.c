/* cli/error_models.c: `lutra error --models LIST`: the diffuse variants of render/material.h
 * against the full Imageworks model, as a viewer sees them (cli/display.h). For each variant,
 * si-f32 rendering it (what the split sum of that variant costs in accuracy) and `is` rendering
 * it at the reference spp (the variant's own model error, with no split sum), both against
 * `is --model original` at the reference spp; and the tone-mapped images, one PNG per variant,
 * for side-by-side viewing. */
#include "cli/error_models.h"

#include <stdio.h>
#include <string.h>

#include "cli/common.h"
#include "cli/display.h"
#include "cli/opts.h"
#include "platform/mem.h"
#include "render/material.h"
#include "io/tonemap.h"

#define VERB "error"

int lt_cli_error_models_parse(const char *verb, const char *list, int kinds[LT_MODEL_COUNT])
{
    char buf[256], *it[16];
    snprintf(buf, sizeof buf, "%s", list);
    int n = lt_opts_split(buf, it, 16);
    if (n == 1 && strcmp(it[0], "all") == 0) {
        for (int k = 0; k < LT_MODEL_COUNT; k++) kinds[k] = k;
        return LT_MODEL_COUNT;
    }
    if (n <= 0 || n > LT_MODEL_COUNT) return lt_cli_error(verb, "--models '%s': expected 'all' or a list of " LT_MODEL_CHOICES, list), -1;
    for (int i = 0; i < n; i++) {
        kinds[i] = lt_model_kind_parse(it[i]);
        if (kinds[i] < 0) return lt_cli_error(verb, "--models: unknown diffuse model '%s' (" LT_MODEL_CHOICES ")", it[i]), -1;
    }
    return n;
}

/* si-f32 rendering model k into a fresh copy (the session's frame keeps its coverage for the
 * measure that follows). */
static float *render_si(lt_session *s, int k, char *err, size_t errn)
{
    lt_session_shade sh = {.path = LT_PATH_SI_F32, .model = (lt_model_kind)k};
    lt_session_times t;
    if (lt_session_select(s, &sh, err, errn) != 0 || lt_session_render(s, 1, &t, err, errn) != 0) return NULL;
    size_t n = (size_t)lt_session_width(s) * (size_t)lt_session_height(s) * 4;
    float *px = lt_malloc(n * sizeof *px);
    if (!px) return snprintf(err, errn, "out of memory"), NULL;
    memcpy(px, lt_session_rgba(s), n * sizeof *px);
    return px;
}

static void cell(FILE *tx, const lt_display_metrics *m, double cap)
{
    fprintf(tx, "  %7.2f%s %7.2f %%", m->psnr, lt_cli_display_capped(m->psnr, cap) ? "*" : " ", 100.0 * m->mre);
}

int lt_cli_error_models(lt_session *s, const lt_cli_error_models_opts *o, FILE *tx, lt_cli_models_result *res)
{
    char err[2048], path[4300];
    float *ref = NULL, *ref2 = NULL, *img = NULL, *isv = NULL;
    int cached = 0, status = 1, W = lt_session_width(s), H = lt_session_height(s);
    lt_cli_display noise, dsi[LT_MODEL_COUNT], dis[LT_MODEL_COUNT];
    double cap = 1e300;
    if (lt_session_reference(s, o->cache, o->refspp, 1, LT_MODEL_ORIGINAL, &ref, &cached, path, sizeof path, err, sizeof err) != 0)
        goto fail;
    fprintf(tx, "reference (is --model original, %d spp, seed 1): %s %s\n", o->refspp, cached ? "cached" : "rendered", path);
    if (!o->no_noise) {
        if (lt_session_reference(s, o->cache, o->refspp, 2, LT_MODEL_ORIGINAL, &ref2, &cached, path, sizeof path, err, sizeof err) != 0)
            goto fail;
        fprintf(tx, "reference, second seed: %s %s\n", cached ? "cached" : "rendered", path);
    }
    for (int i = 0; i < o->n; i++) {
        int k = o->kinds[i];
        /* is of the variant at seed 3: for the original itself this is the reference's noise twice over */
        lt_free(isv);
        isv = NULL;
        if (lt_session_reference(s, o->cache, o->refspp, 3, (lt_model_kind)k, &isv, &cached, path, sizeof path, err, sizeof err) != 0)
            goto fail;
        fprintf(tx, "is --model %s (seed 3): %s %s\n", lt_model_kind_name((lt_model_kind)k), cached ? "cached" : "rendered", path);
        lt_free(img);
        if (!(img = render_si(s, k, err, sizeof err))) goto fail;
        if (lt_cli_display_measure(s, img, ref, &dsi[i], err, sizeof err) != 0) goto fail;
        if (lt_cli_display_measure(s, isv, ref, &dis[i], err, sizeof err) != 0) goto fail;
        char png[4300];
        snprintf(png, sizeof png, "%s/model-%s-si-f32.png", o->out, lt_model_kind_name((lt_model_kind)k));
        if (lt_tonemap_write_png(png, img, W, H, 0, 0.0, err, sizeof err) != 0) goto fail;
    }
    if (ref2) {
        if (lt_cli_display_noise(s, ref2, ref, &noise, err, sizeof err) != 0) goto fail;
        cap = noise.all.psnr;
    }
    fprintf(tx, "\ndiffuse variants against is --model original at %d spp (display PSNR dB, mean relative error; covered pixels):\n",
            o->refspp);
    fprintf(tx, "%-9s  %-20s  %-20s\n", "model", "si-f32", "is (the model alone)");
    for (int i = 0; i < o->n; i++) {
        fprintf(tx, "%-9s", lt_model_kind_name((lt_model_kind)o->kinds[i]));
        cell(tx, &dsi[i].all, cap);
        cell(tx, &dis[i].all, cap);
        fprintf(tx, "\n");
    }
    if (ref2)
        fprintf(tx, "reference noise: %.2f dB, %.2f %% (* at or above it: not measurably better; is rows carry two references' noise)\n",
                noise.all.psnr, 100.0 * noise.all.mre);
    for (int i = 0; o->by_sphere && i < o->n; i++) {
        char t[128];
        snprintf(t, sizeof t, "si-f32 --model %s against is --model original", lt_model_kind_name((lt_model_kind)o->kinds[i]));
        lt_cli_display_print_grid(tx, t, &dsi[i], ref2 ? &noise : NULL);
    }
    fprintf(tx, "images: %s/model-<variant>-si-f32.png\n", o->out);
    if (res) {
        memcpy(res->si, dsi, sizeof dsi);
        memcpy(res->is, dis, sizeof dis);
        res->noise = noise;
        res->have_noise = ref2 != NULL;
    }
    status = 0;
    goto done;
fail:
    lt_cli_error(VERB, "%s", err);
done:
    lt_free(ref);
    lt_free(ref2);
    lt_free(img);
    lt_free(isv);
    return status;
}

void lt_cli_models_html(lt_text *h, const lt_cli_error_models_opts *o, const lt_cli_models_result *r)
{
    lt_text_printf(h, "<h2>Diffuse variants</h2>\n<p>Against <code>is --model original</code> at %d spp (docs/model.md "
                      "section 6): si-f32 rendering each variant, and <code>is</code> rendering it (the variant's own model "
                      "error). Display PSNR / mean relative error over covered pixels.%s</p>\n<table>\n"
                      "<tr><th>model</th><th>si-f32</th><th>is (the model alone)</th></tr>\n",
                   o->refspp, r->have_noise ? "" : " (no noise estimate: --no-noise)");
    for (int i = 0; i < o->n; i++)
        lt_text_printf(h, "<tr><td>%s</td><td>%.2f dB / %.2f %%</td><td>%.2f dB / %.2f %%</td></tr>\n",
                       lt_model_kind_name((lt_model_kind)o->kinds[i]), r->si[i].all.psnr, 100.0 * r->si[i].all.mre,
                       r->is[i].all.psnr, 100.0 * r->is[i].all.mre);
    lt_text_printf(h, "</table>\n");
    if (r->have_noise)
        lt_text_printf(h, "<p>The reference's own noise: %.2f dB / %.2f %%.</p>\n", r->noise.all.psnr, 100.0 * r->noise.all.mre);
    lt_text_printf(h, "<p class=\"pair\">");
    for (int i = 0; i < o->n; i++) {
        const char *n = lt_model_kind_name((lt_model_kind)o->kinds[i]);
        lt_text_printf(h, "<img src=\"model-%s-si-f32.png\" alt=\"si-f32 --model %s\" title=\"%s\">", n, n, n);
    }
    lt_text_printf(h, "</p>\n");
}
