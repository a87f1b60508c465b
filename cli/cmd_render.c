/* cli/cmd_render.c: `lutra render`, the main job: a scene, an environment and a shading path
 * into out/<scene>.exr and out/<scene>.png (or the files named), with ms per frame. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/render_exr.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "platform/clock.h"
#include "platform/mem.h"
#include "io/exr_write.h"
#include "io/fb_dump.h"
#include "io/json.h"
#include "io/file.h"
#include "io/png.h"
#include "io/lmap_file.h"
#include "io/tonemap.h"
#include "platform/simd_backend.h"
#include "render/frame.h"

#define VERB "render"

typedef struct progress {
    int on;
    int frame, frames;
    int last;
} progress;

static void progress_cb(void *ctx, double done)
{
    progress *p = ctx;
    double all = ((double)p->frame + done) / p->frames;
    int pct = (int)(all * 100.0);
    if (pct == p->last) return;
    p->last = pct;
    int bar = (int)(all * 40.0);
    char b[41];
    for (int i = 0; i < 40; i++) b[i] = i < bar ? '#' : '.';
    b[40] = 0;
    fprintf(stderr, "\r[%s] %3d%%", b, pct);
    fflush(stderr);
}

static int mkdir_one(const char *dir)
{
    if (mkdir(dir, 0777) == 0 || errno == EEXIST) {
        struct stat st;
        if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) return 0;
        lt_cli_error(VERB, "%s exists and is not a folder", dir);
        return -1;
    }
    lt_cli_error(VERB, "cannot create folder %s: %s", dir, strerror(errno));
    return -1;
}

static int parse_aovs(const char *s, int *aovs)
{
    *aovs = 0;
    if (!s) return 0;
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    char *items[8];
    int n = lt_opts_split(buf, items, 8);
    for (int i = 0; i < n; i++) {
        if (strcmp(items[i], "depth") == 0) *aovs |= LT_AOV_DEPTH;
        else if (strcmp(items[i], "normal") == 0) *aovs |= LT_AOV_NORMAL;
        else if (strcmp(items[i], "id") == 0) *aovs |= LT_AOV_ID;
        else if (strcmp(items[i], "overdraw") == 0) *aovs |= LT_AOV_OVERDRAW;
        else {
            lt_cli_error(VERB, "--aov: unknown layer '%s' (expected depth, normal, id, overdraw)", items[i]);
            return -1;
        }
    }
    return 0;
}

/* Bytes of the frame's buffers, for checking that a change leaves every image as it was. */
static void print_hashes(const lt_frame *f, int aovs)
{
    size_t n = (size_t)lt_frame_width(f) * (size_t)lt_frame_height(f);
    printf("hash rgba %016llx\n", (unsigned long long)lt_fnv1a64(lt_frame_rgba(f), n * 4 * sizeof(float)));
    if (aovs & LT_AOV_DEPTH)
        printf("hash depth %016llx\n", (unsigned long long)lt_fnv1a64(lt_frame_depth(f), n * sizeof(float)));
    if (aovs & LT_AOV_NORMAL)
        printf("hash normal %016llx\n", (unsigned long long)lt_fnv1a64(lt_frame_normal(f), n * 3 * sizeof(float)));
    if (aovs & LT_AOV_ID) printf("hash id %016llx\n", (unsigned long long)lt_fnv1a64(lt_frame_id(f), n * sizeof(uint32_t)));
}

int lt_cmd_render(int argc, char **argv)
{
    static const lt_verb_info v = {
        VERB, "[--scene NAME|FILE] [--path P] [--spp N] [--env FILE|studio] [--size WxH] [-o F.exr] [--png F.png] ...",
        "Renders a scene (built-in chart, bunny, dragon, extremes, or a scene file) under an\n"
        "environment with one shading path, and prints ms per frame, the resolution, the path and\n"
        "the SIMD backend. With no output named it writes out/<scene>.exr (half) and\n"
        "out/<scene>.png (tone-mapped). Paths: is (Monte Carlo reference), fis (filtered importance\n"
        "sampling), si-f32|si-f16|si-u16|si-u8 (Split Integral tables in that format; the default\n"
        "si-u16), si-fixed (integers only per pixel, from the si-u16 tables: docs/si-fixed.md).\n"
        "docs/render.md has the pipeline, the tables and the timings.",
        "lutra render --scene chart --path si-u8 --size 640x360 --png chart.png"};
    const char *path_s = "si-u16", *model_s = "original", *scene_s = "chart", *env_s = NULL, *out = NULL, *png = NULL;
    const char *dump_rows = "top-down", *raster_s = "float";
    const char *dump = NULL, *dump_fmt = "rgba8888", *aov_s = NULL, *lfmt_s = NULL, *reflect_s = "taps", *diffuse_s = "map";
    int tile = 0;
    int alpha = 0;
    int spp = 16, w = 0, h = 0, as_float = 0, frames = 1, seed = 1, segments = 0, lspec = 0, hash = 0;
    double exposure = 0.0;
    lt_cli_common c = {0};
    const char *tables_dir = NULL;
    const lt_opt opts[] = {
        LT_TABLES_OPT(&tables_dir),
        {"scene", LT_OPT_STRING, &scene_s, "NAME|FILE", "chart (default), bunny, dragon, extremes, or a scene file", .dst2 = NULL},
        {"path", LT_OPT_CHOICE, &path_s, "P", "shading path (default si-u16)", .choices = lt_render_path_choices(), .dst2 = NULL},
        {"spp", LT_OPT_INT, &spp, "N", "samples per pixel for is and fis (default 16)", .min = 1, .max = 1 << 20},
        {"model", LT_OPT_CHOICE, &model_s, "M", "diffuse lobe: original (default, Imageworks), reduced (the paper), bound or albedo (docs/model.md)",
         .choices = LT_MODEL_CHOICES},
        {"env", LT_OPT_STRING, &env_s, "FILE|studio", "environment (default: the scene's, else studio)", .dst2 = NULL},
        {"size", LT_OPT_SIZE, &w, "WxH", "image size (default: the scene's, chart 1280x720)", .dst2 = &h},
        {"seed", LT_OPT_INT, &seed, "S", "random seed for is/fis (default 1)", .min = 0, .max = 2147483647},
        {"exposure", LT_OPT_DOUBLE, &exposure, "E", "stops applied before tone mapping (PNG, 8-bit dumps)", .min = -64,
         .max = 64},
        {"output", LT_OPT_STRING, &out, "F.exr", "EXR output (half; --float for float)", .shortname = 'o'},
        {"float", LT_OPT_FLAG, &as_float, NULL, "store the EXR as float", .dst2 = NULL},
        {"alpha", LT_OPT_FLAG, &alpha, NULL, "EXR alpha = coverage: 0 and black on the background (premultiplied)",
         .dst2 = NULL},
        {"hash", LT_OPT_FLAG, &hash, NULL, "print the FNV-1a 64 of the float framebuffer and of each AOV", .dst2 = NULL},
        {"aov", LT_OPT_STRING, &aov_s, "LIST", "extra EXR layers: depth (Z, windowDepth), normal (N.X/Y/Z), id (instanceId, triangleId), overdraw", .dst2 = NULL},
        {"png", LT_OPT_STRING, &png, "F.png", "tone-mapped PNG output", .dst2 = NULL},
        {"dump", LT_OPT_STRING, &dump, "F.raw", "framebuffer dump as a device holds it (+ F.raw.json)", .dst2 = NULL},
        {"dump-format", LT_OPT_CHOICE, &dump_fmt, "F", LT_FB_FORMAT_CHOICES " (default rgba8888)",
         .choices = LT_FB_FORMAT_CHOICES},
        {"dump-row-order", LT_OPT_CHOICE, &dump_rows, "R", "top-down (default) or bottom-up (OpenGL's)",
         .choices = "top-down|bottom-up"},
        {"frames", LT_OPT_INT, &frames, "N", "render N frames and report the median ms (default 1)", .min = 1, .max = 10000},
        {"segments", LT_OPT_INT, &segments, "N", "chart/extremes sphere segments (default 32)", .min = 4, .max = 4096,
         .multiple = 2},
        LT_CLI_REFLECT_OPT(&reflect_s),
        LT_CLI_DIFFUSE_OPT(&diffuse_s),
        {"lformat", LT_OPT_CHOICE, &lfmt_s, "F", "si L_spec format f32|f16|rgb9e5 (default: the path's, docs/render.md)",
         .choices = "f32|f16|rgb9e5"},
        {"tile", LT_OPT_INT, &tile, "N", "tile size 32 or 64 (default 32)", .choices = "32|64"},
        {"raster", LT_OPT_CHOICE, &raster_s, "R", "float (default) or fixed: the integer raster a firmware runs (docs/firmware.md)",
         .choices = "float|fixed"},
        {"lspec-size", LT_OPT_INT, &lspec, "N", "L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        LT_MODEL_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(VERB, &c) != 0) return 2;
    int aovs;
    if (parse_aovs(aov_s, &aovs) != 0) return 2;
    lt_render_path path = (lt_render_path)lt_render_path_parse(path_s);
    lt_model_kind model = (lt_model_kind)lt_model_kind_parse(model_s);
    if ((aovs || alpha) && !out && (png || dump)) {
        lt_cli_error(VERB, "%s: name the EXR with -o", aovs ? "--aov adds EXR layers" : "--alpha is the EXR's alpha");
        return 2;
    }

    if (w > LT_RASTER_MAX_SIZE || h > LT_RASTER_MAX_SIZE) {
        lt_cli_error(VERB, "--size %dx%d: each side must be at most %d", w, h, LT_RASTER_MAX_SIZE);
        return 2;
    }
    const int raster_fixed = strcmp(raster_s, "fixed") == 0;
    if (raster_fixed && (w > LT_RFX_MAX_SIZE || h > LT_RFX_MAX_SIZE)) {
        lt_cli_error(VERB, "--raster fixed: --size %dx%d, each side must be at most %d (the integer raster's products must fit int64)",
                     w, h, LT_RFX_MAX_SIZE);
        return 2;
    }
    if (raster_fixed && aovs & LT_AOV_OVERDRAW) {
        lt_cli_error(VERB, "--raster fixed: the integer raster counts no overdraw (drop overdraw from --aov)");
        return 2;
    }

    char err[2048];
    int ret = 1;
    lt_session_times tm = {0};
    char out_exr[1200], out_png[1200];
    /* the frame writes float colour only for what reads it (the EXR, a dump, --hash); a PNG alone
     * takes the 8-bit display buffer the tiles write */
    const int png_only = png && !out && !dump && !hash;
    lt_session_opts so = {scene_s, env_s, w, h, segments, lt_cli_threads(&c), lt_cli_render_exr_aovs(aovs, alpha), lspec, NULL, lt_cli_reflect(reflect_s),
                          tile, png_only ? LT_COLOR_NONE : LT_COLOR_F32, 1, tables_dir};
    lt_session *s = lt_session_open(&so, err, sizeof err);
    if (!s) {
        lt_cli_error(VERB, "%s", err);
        return 1;
    }
    lt_session_set_diffuse(s, lt_cli_diffuse(diffuse_s));
    const lt_scene *sc = lt_session_scene(s);
    if (raster_fixed && (sc->width > LT_RFX_MAX_SIZE || sc->height > LT_RFX_MAX_SIZE)) {
        lt_cli_error(VERB, "--raster fixed: the scene's %dx%d is larger than %d a side: give --size", sc->width, sc->height,
                     LT_RFX_MAX_SIZE);
        lt_session_close(s);
        return 2;
    }
    if (lt_session_set_raster_fixed(s, raster_fixed, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        lt_session_close(s);
        return 1;
    }
    /* the outputs are named (out/ made) and checked before any table is built or frame rendered: a
     * run that cannot write one of them fails at once and leaves nothing behind; the PNG also
     * decides the display buffer */
    int defaults = !out && !png && !dump;
    if (defaults) {
        if (mkdir_one("out") != 0) goto done;
        snprintf(out_exr, sizeof out_exr, "out/%s.exr", sc->name);
        snprintf(out_png, sizeof out_png, "out/%s.png", sc->name);
        out = out_exr;
        png = out_png;
    }
    char dump_side[1300] = "";
    if (dump) snprintf(dump_side, sizeof dump_side, "%s.json", dump);
    const char *outs[4] = {out, png, dump, dump ? dump_side : NULL};
    if (lt_io_check_outputs(outs, 4, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    lt_session_shade sel = {.path = path, .spp = spp, .seed = (uint32_t)seed, .model = model,
                            .lfmt = lfmt_s ? 1 + lt_lfmt_parse(lfmt_s) : 0};
    if (lt_session_select(s, &sel, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    double prep_ms = lt_session_prep_ms(s);

    lt_frame *fr = lt_session_frame(s);
    /* a PNG takes the display buffer the tiles write (render/tonemap.h), not a pass afterwards */
    if (png && lt_frame_set_display(fr, exposure, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    progress pg = {!c.quiet && isatty(2) && !lt_render_path_is_si(path), 0, frames + (frames > 1), -1};
    if (pg.on) lt_frame_set_progress(fr, progress_cb, &pg);
    /* with --frames N > 1, one warm-up frame first (caches, page faults), not counted */
    if (frames > 1 && lt_session_render(s, 1, NULL, err, sizeof err) != 0) {
        if (pg.on) fputc('\n', stderr);
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    pg.frame = frames > 1;
    if (lt_session_render(s, frames, &tm, err, sizeof err) != 0) {
        if (pg.on) fputc('\n', stderr);
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    lt_frame_set_progress(fr, NULL, NULL);
    lt_frame_stats st = lt_session_stats(s), acc = {0};
    for (int i = 0; i < frames; i++) {
        acc.vertex_ms += tm.vertex[i];
        acc.bin_ms += tm.bin[i];
        acc.raster_ms += tm.raster[i];
        acc.background_ms += tm.background[i];
        acc.shade_ms += tm.shade[i];
        acc.output_ms += tm.output[i];
    }
    if (pg.on) {
        pg.frame = pg.frames - 1;
        progress_cb(&pg, 1.0);
        fputc('\n', stderr);
    }
    /* the same check the tests make: nothing non-finite reaches the framebuffer */
    {
        const float *px = lt_frame_rgba(fr);
        size_t n = px ? (size_t)sc->width * (size_t)sc->height * 4 : 0, bad = 0;
        for (size_t i = 0; i < n; i++) bad += (size_t)!isfinite(px[i]);
        if (bad) {
            lt_cli_error(VERB, "internal error: %zu non-finite framebuffer values", bad);
            goto done;
        }
    }

    if (hash) print_hashes(fr, aovs);

    /* outputs */
    /* each output timed apart: they can cost more than the frame */
    double exr_ms = 0, png_ms = 0, dump_ms = 0;
    uint64_t to = lt_clock_ns();
    lt_cli_render_meta meta = {sc, lt_session_env_spec(s), lt_render_path_name(path), model_s,
                               lt_render_path_is_si(path) ? 0 : spp, (uint32_t)seed, exposure};
    if (out && lt_cli_render_write_exr(out, fr, aovs, as_float, alpha, &meta, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    exr_ms = lt_clock_ms_since(to);
    to = lt_clock_ns();
    if (png && lt_io_write_png_rgba8(png, sc->width, sc->height, lt_frame_srgb8(fr), 0, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    png_ms = lt_clock_ms_since(to);
    to = lt_clock_ns();
    lt_json_meta_info dmeta = {sc->name, sc->source, lt_session_env_spec(s), lt_session_threads(s), NULL};
    lt_fb_write_opts dopt = {lt_fb_format_parse(dump_fmt), exposure, 0, strcmp(dump_rows, "bottom-up") == 0, &dmeta};
    if (dump && lt_fb_dump_write_opts(dump, lt_frame_rgba(fr), sc->width, sc->height, 0, &dopt, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    dump_ms = lt_clock_ms_since(to);

    int threads = lt_session_threads(s);
    double med = lt_session_median(tm.total, frames), mn = tm.total[0], mx = tm.total[frames - 1]; /* sorted */
    printf("%s %dx%d %s %s %d thread%s: %.2f ms/frame", sc->name, sc->width, sc->height, lt_render_path_name(path),
           lt_simd_name(lt_simd_active()), threads, threads == 1 ? "" : "s", med);
    if (frames > 1) printf(" (median of %d after 1 warm-up, min %.2f, max %.2f)", frames, mn, mx);
    else printf(" (one cold frame: --frames N for the warm median)");
    printf("\n");
    if (!c.quiet) {
        double k = 1.0 / frames;
        printf("stages (mean): vertex %.2f  bin %.2f  raster %.2f  background %.2f  shade %.2f  output %.2f ms; %llu "
               "shaded + %llu background px, %llu triangles\n",
               acc.vertex_ms * k, acc.bin_ms * k, acc.raster_ms * k, acc.background_ms * k, acc.shade_ms * k,
               acc.output_ms * k, (unsigned long long)st.shaded, (unsigned long long)st.background,
               (unsigned long long)st.triangles);
        printf("frame outputs (the tiles' output stage, inside the frame time):%s%s%s; files (after the frame):",
               lt_frame_rgba(fr) ? " float RGBA" : "", lt_frame_srgb8(fr) ? " 8-bit display" : "", aovs ? " AOVs" : "");
        if (out) printf(" exr %.2f ms", exr_ms);
        if (png) printf(" png %.2f ms", png_ms);
        if (dump) printf(" dump %.2f ms", dump_ms);
        printf("\n");
        const lt_si_tables *si = lt_session_si(s);
        if (si) {
            char dif[96];
            if (si->diffuse == LT_SI_DIFFUSE_SH9)
                snprintf(dif, sizeof dif, "SH %.1f KB", (double)si->sh_bytes / 1024.0);
            else
                snprintf(dif, sizeof dif, "L_ms/L_d %.1f KB %d maps %dx%d", (double)si->ldiff.bytes / 1024.0, si->ldiff_maps,
                         si->ldiff_n, si->ldiff_n);
            printf("tables: %.1f KB (D slices %.1f KB %s, L_spec %.1f KB %s x %d levels + its %dx%d source %.1f KB, %s), lobes%s%s%s",
                   (double)lt_si_bytes(si) / 1024.0, (double)si->d_bytes / 1024.0, lt_tab_format_name(si->dfmt), (double)si->lspec.bytes / 1024.0,
                   lt_lfmt_name(si->lspec.fmt), si->lspec.levels, si->lspec.equi_w, si->lspec.equi_h,
                   (double)si->lspec.equi_bytes / 1024.0, dif,
                   (si->lobes & LT_SI_LOBE_SS) ? " ss" : "", (si->lobes & LT_SI_LOBE_MS) ? " ms" : "",
                   (si->lobes & LT_SI_LOBE_D) ? " d" : "");
            if (path == LT_PATH_SI_FIXED) printf("; si-fixed reads its integer set of %.1f KB", (double)lt_session_table_bytes(s) / 1024.0);
            printf("; built in %.0f ms\n", prep_ms);
        } else
            printf("%s: %d spp, %s model; prepared in %.0f ms\n", lt_render_path_name(path), spp, model_s, prep_ms);
        lt_frame_config fcfg = {sc->width, sc->height, 0, threads, so.aovs, so.color, 0};
        printf("memory: frame %.1f MB (colour, AOVs; display buffer %.1f MB), tables %.1f KB; "
               "peak of all lutra's allocations %.1f MB\n",
               (double)lt_frame_bytes(&fcfg) / 1048576.0, lt_frame_srgb8(fr) ? sc->width * (double)sc->height * 4 / 1048576.0 : 0.0,
               (double)lt_session_table_bytes(s) / 1024.0, (double)lt_mem_get_stats().peak / 1048576.0);
        if (out) printf("wrote %s\n", out);
        if (png) printf("wrote %s\n", png);
        if (dump) printf("wrote %s (+ %s.json)\n", dump, dump);
    }
    ret = 0;
done:
    lt_session_close(s);
    return ret;
}
