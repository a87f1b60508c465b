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
#include "io/env.h"
#include "io/exr_write.h"
#include "io/fb_dump.h"
#include "io/lmap_file.h"
#include "io/scene.h"
#include "io/tonemap.h"
#include "platform/clock.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "render/frame.h"
#include "tables/env_dist.h"
#include "tables/env_mip.h"
#include "tables/lmap_spec.h"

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

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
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

static int write_exr(const char *path, const lt_frame *f, int aovs, int as_float, char *err, size_t errn)
{
    int w = lt_frame_width(f), h = lt_frame_height(f);
    lt_exr_type t = as_float ? LT_EXR_FLOAT : LT_EXR_HALF;
    const float *rgba = lt_frame_rgba(f);
    lt_exr_channel ch[12];
    int n = 0;
    static const char *const rgbaname[4] = {"R", "G", "B", "A"};
    for (int k = 0; k < 4; k++) ch[n++] = (lt_exr_channel){rgbaname[k], t, 0, rgba + k, 16, 0};
    if (aovs & LT_AOV_DEPTH) ch[n++] = (lt_exr_channel){"depth", LT_EXR_FLOAT, 0, lt_frame_depth(f), 4, 0};
    if (aovs & LT_AOV_NORMAL) {
        static const char *const nn[3] = {"N.x", "N.y", "N.z"};
        for (int k = 0; k < 3; k++) ch[n++] = (lt_exr_channel){nn[k], t, 0, lt_frame_normal(f) + k, 12, 0};
    }
    if (aovs & LT_AOV_ID) ch[n++] = (lt_exr_channel){"id", LT_EXR_UINT, 1, lt_frame_id(f), 4, 0};
    if ((aovs & LT_AOV_OVERDRAW) && lt_frame_overdraw(f))
        ch[n++] = (lt_exr_channel){"overdraw", LT_EXR_UINT, 1, lt_frame_overdraw(f), 4, 0};
    lt_exr_write_opts o = {"zip", 0};
    return lt_io_write_exr(path, w, h, ch, n, &o, err, errn);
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
    const char *path_s = "si-u16", *model_s = "reduced", *scene_s = "chart", *env_s = NULL, *out = NULL, *png = NULL;
    const char *dump = NULL, *dump_fmt = "rgba8888", *aov_s = NULL, *lfmt_s = NULL, *reflect_s = "dominant";
    int tile = 0;
    int spp = 16, w = 0, h = 0, as_float = 0, frames = 1, seed = 1, segments = 0, lspec = 0, hash = 0;
    double exposure = 0.0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {
        {"scene", LT_OPT_STRING, &scene_s, "NAME|FILE", "chart (default), bunny, dragon, extremes, or a scene file", .dst2 = NULL},
        {"path", LT_OPT_CHOICE, &path_s, "P", "shading path (default si-u16)", .choices = "is|fis|si-f32|si-f16|si-u16|si-u8|si-fixed", .dst2 = NULL},
        {"spp", LT_OPT_INT, &spp, "N", "samples per pixel for is and fis (default 16)", .min = 1, .max = 1 << 20},
        {"model", LT_OPT_CHOICE, &model_s, "M", "diffuse lobe: reduced (default) or original (is, fis)",
         .choices = "reduced|original"},
        {"env", LT_OPT_STRING, &env_s, "FILE|studio", "environment (default: the scene's, else studio)", .dst2 = NULL},
        {"size", LT_OPT_SIZE, &w, "WxH", "image size (default: the scene's, chart 1280x720)", .dst2 = &h},
        {"seed", LT_OPT_INT, &seed, "S", "random seed for is/fis (default 1)", .min = 0, .max = 2147483647},
        {"exposure", LT_OPT_DOUBLE, &exposure, "E", "stops applied before tone mapping (PNG, 8-bit dumps)", .min = -64,
         .max = 64},
        {"output", LT_OPT_STRING, &out, "F.exr", "EXR output (half; --float for float)", .shortname = 'o'},
        {"float", LT_OPT_FLAG, &as_float, NULL, "store the EXR as float", .dst2 = NULL},
        {"hash", LT_OPT_FLAG, &hash, NULL, "print the FNV-1a 64 of the float framebuffer and of each AOV", .dst2 = NULL},
        {"aov", LT_OPT_STRING, &aov_s, "LIST", "extra EXR layers: depth,normal,id,overdraw", .dst2 = NULL},
        {"png", LT_OPT_STRING, &png, "F.png", "tone-mapped PNG output", .dst2 = NULL},
        {"dump", LT_OPT_STRING, &dump, "F.raw", "framebuffer dump as a device holds it (+ F.raw.json)", .dst2 = NULL},
        {"dump-format", LT_OPT_CHOICE, &dump_fmt, "F", "rgb565|rgba8888 (default)|rgba16f",
         .choices = "rgb565|rgba8888|rgba16f"},
        {"frames", LT_OPT_INT, &frames, "N", "render N frames and report the median ms (default 1)", .min = 1, .max = 10000},
        {"segments", LT_OPT_INT, &segments, "N", "chart/extremes sphere segments (default 32)", .min = 4, .max = 4096},
        LT_CLI_REFLECT_OPT(&reflect_s),
        {"lformat", LT_OPT_CHOICE, &lfmt_s, "F", "si L_spec format f32|f16|rgb9e5 (default: the path's, docs/render.md)",
         .choices = "f32|f16|rgb9e5"},
        {"tile", LT_OPT_INT, &tile, "N", "tile size 32 or 64 (default 32)", .min = 32, .max = 64},
        {"lspec-size", LT_OPT_INT, &lspec, "N", "L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        LT_MODEL_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(VERB, &c) != 0) return 2;
    int aovs;
    if (parse_aovs(aov_s, &aovs) != 0) return 2;
    lt_render_path path = (lt_render_path)lt_render_path_parse(path_s);
    lt_model_kind model = strcmp(model_s, "original") == 0 ? LT_MODEL_ORIGINAL : LT_MODEL_REDUCED;
    if (lt_render_path_is_si(path) && model == LT_MODEL_ORIGINAL) {
        lt_cli_error(VERB, "--model original: the si paths render the reduced model only (use --path is or fis)");
        return 2;
    }
    if (aovs && !out && (png || dump)) {
        lt_cli_error(VERB, "--aov adds EXR layers: name the EXR with -o");
        return 2;
    }

    char err[2048];
    lt_scene sc;
    lt_scene_opts so = {segments, NULL};
    if (lt_scene_load(scene_s, &so, &sc, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        return 1;
    }
    if (w > 0) {
        sc.width = w;
        sc.height = h;
    }
    if (sc.width > LT_RASTER_MAX_SIZE || sc.height > LT_RASTER_MAX_SIZE) {
        lt_cli_error(VERB, "--size %dx%d: each side must be at most %d", sc.width, sc.height, LT_RASTER_MAX_SIZE);
        lt_scene_free(&sc);
        return 2;
    }
    int ret = 1;
    lt_mesh *meshes = NULL;
    lt_image env = {0};
    lt_pool *pool = NULL;
    lt_frame *fr = NULL;
    lt_material *mats = NULL;
    lt_render_draw *draws = NULL;
    lt_raster_draw *rd = NULL;
    lt_si_tables si;
    memset(&si, 0, sizeof si);
    lt_si_lmap bg = {0};
    lt_env_pyramid pyr = {0};
    lt_env_dist dist = {0};
    lt_is_mat *ism = NULL;
    double *ms = NULL;
    char out_exr[1200], out_png[1200];
    if (lt_scene_meshes_load(&sc, &meshes, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    const char *envspec = env_s ? env_s : sc.env;
    lt_io_image_info info;
    if (lt_io_env_load(envspec, &env, &info, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    int threads = lt_cli_threads(&c);
    pool = lt_pool_create(threads);
    if (!pool) {
        lt_cli_error(VERB, "cannot start %d threads", threads);
        goto done;
    }
    mats = lt_calloc((size_t)(sc.nmaterials > 0 ? sc.nmaterials : 1), sizeof *mats);
    draws = lt_calloc((size_t)(sc.ninstances > 0 ? sc.ninstances : 1), sizeof *draws);
    rd = lt_calloc((size_t)(sc.ninstances > 0 ? sc.ninstances : 1), sizeof *rd);
    if (!mats || !draws || !rd) {
        lt_cli_error(VERB, "out of memory");
        goto done;
    }
    for (int i = 0; i < sc.nmaterials; i++) {
        const lt_scene_material *m = &sc.materials[i];
        memcpy(mats[i].rho, m->rho, sizeof mats[i].rho);
        memcpy(mats[i].r, m->r, sizeof mats[i].r);
        memcpy(mats[i].g, m->g, sizeof mats[i].g);
        mats[i].s = m->s;
    }
    lt_scene_draws(&sc, meshes, rd);
    for (int i = 0; i < sc.ninstances; i++) {
        draws[i].raster = rd[i];
        draws[i].normals = meshes[sc.instances[i].mesh].normals;
        draws[i].material = (uint32_t)sc.instances[i].material;
    }
    lt_render_scene rs;
    memset(&rs, 0, sizeof rs);
    rs.draws = draws;
    rs.ndraws = sc.ninstances;
    rs.materials = mats;
    rs.nmaterials = sc.nmaterials;
    lt_scene_camera_matrices(&sc, &rs.camera.raster);
    memcpy(rs.camera.eye, sc.camera.eye, sizeof rs.camera.eye);
    rs.camera.fov_deg = sc.camera.fov_deg;

    lt_render_shading sh = {path, NULL, NULL, NULL, NULL, spp, (uint32_t)seed};
    lt_is_ctx isc = {0};
    uint64_t tprep = lt_clock_ns();
    if (lt_render_path_is_si(path)) {
        lt_si_opts o = {lt_render_path_dfmt(path), lfmt_s ? (lt_lfmt)lt_lfmt_parse(lfmt_s) : (lt_lfmt)-1, lspec, 0, 0, pool,
                        (lt_si_reflect)lt_cli_reflect(reflect_s)};
        if (lt_si_build(&si, &env, mats, sc.nmaterials > 0 ? sc.nmaterials : 0, &o, err, sizeof err) != 0) {
            lt_cli_error(VERB, "%s", err);
            goto done;
        }
        sh.si = &si;
        sh.background = &si.lspec;
    } else {
        if (lt_env_pyramid_build(&pyr, &env) != 0 || (path == LT_PATH_IS && lt_env_dist_build(&dist, &env) != 0)) {
            lt_cli_error(VERB, "out of memory preparing the environment");
            goto done;
        }
        ism = lt_malloc((size_t)(sc.nmaterials > 0 ? sc.nmaterials : 1) * sizeof *ism);
        if (!ism || lt_is_mats_prepare(mats, sc.nmaterials, model, ism) != 0) {
            lt_cli_error(VERB, "out of memory preparing the materials");
            goto done;
        }
        lt_lspec_opts lo = {lspec > 0 ? lspec : 256, 1, 1, pool, NULL, NULL};
        lt_lmap m0;
        if (lt_lspec_build(&m0, &pyr, &lo) != 0) {
            lt_cli_error(VERB, "cannot build the background map");
            goto done;
        }
        rc = lt_si_lmap_from(&bg, &m0, LT_LFMT_F32);
        lt_lmap_free(&m0);
        if (rc != 0) {
            lt_cli_error(VERB, "out of memory");
            goto done;
        }
        isc.env = &env;
        isc.dist = path == LT_PATH_IS ? &dist : NULL;
        isc.pyr = &pyr;
        sh.is = &isc;
        sh.is_mats = ism;
        sh.background = &bg;
    }
    double prep_ms = lt_clock_ms_since(tprep);

    if (tile != 0 && tile != 32 && tile != 64) {
        lt_cli_error(VERB, "--tile %d: expected 32 or 64", tile);
        goto done;
    }
    lt_frame_config fc = {sc.width, sc.height, tile, lt_pool_threads(pool), aovs};
    fr = lt_frame_create(&fc, err, sizeof err);
    if (!fr) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    progress pg = {!c.quiet && isatty(2) && !lt_render_path_is_si(path), 0, frames + (frames > 1), -1};
    if (pg.on) lt_frame_set_progress(fr, progress_cb, &pg);
    ms = lt_malloc((size_t)frames * sizeof *ms);
    if (!ms) goto done;
    lt_frame_stats st = {0}, acc = {0};
    /* with --frames N > 1, one warm-up frame first (caches, page faults), not counted */
    int warm = frames > 1 ? 1 : 0;
    for (int i = -warm; i < frames; i++) {
        pg.frame = i + warm;
        if (lt_frame_render(fr, &rs, &sh, pool, err, sizeof err) != 0) {
            if (pg.on) fputc('\n', stderr);
            lt_cli_error(VERB, "%s", err);
            goto done;
        }
        st = lt_frame_stats_get(fr);
        if (i < 0) continue;
        ms[i] = st.total_ms;
        acc.vertex_ms += st.vertex_ms;
        acc.bin_ms += st.bin_ms;
        acc.raster_ms += st.raster_ms;
        acc.shade_ms += st.shade_ms;
    }
    if (pg.on) {
        pg.frame = pg.frames - 1;
        progress_cb(&pg, 1.0);
        fputc('\n', stderr);
    }
    /* the same check the tests make: nothing non-finite reaches the framebuffer */
    {
        const float *px = lt_frame_rgba(fr);
        size_t n = (size_t)sc.width * sc.height * 4, bad = 0;
        for (size_t i = 0; i < n; i++) bad += !isfinite(px[i]);
        if (bad) {
            lt_cli_error(VERB, "internal error: %zu non-finite framebuffer values", bad);
            goto done;
        }
    }

    if (hash) print_hashes(fr, aovs);

    /* outputs */
    int defaults = !out && !png && !dump;
    if (defaults) {
        if (mkdir_one("out") != 0) goto done;
        snprintf(out_exr, sizeof out_exr, "out/%s.exr", sc.name);
        snprintf(out_png, sizeof out_png, "out/%s.png", sc.name);
        out = out_exr;
        png = out_png;
    }
    if (out && write_exr(out, fr, aovs, as_float, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    if (png && lt_tonemap_write_png(png, lt_frame_rgba(fr), sc.width, sc.height, 0, exposure, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }
    if (dump && lt_fb_dump_write(dump, lt_fb_format_parse(dump_fmt), lt_frame_rgba(fr), sc.width, sc.height, 0, exposure,
                                 0, err, sizeof err) != 0) {
        lt_cli_error(VERB, "%s", err);
        goto done;
    }

    qsort(ms, (size_t)frames, sizeof *ms, cmp_double);
    double med = frames % 2 ? ms[frames / 2] : 0.5 * (ms[frames / 2 - 1] + ms[frames / 2]);
    printf("%s %dx%d %s %s %d thread%s: %.2f ms/frame", sc.name, sc.width, sc.height, lt_render_path_name(path),
           lt_simd_name(lt_simd_active()), lt_pool_threads(pool), lt_pool_threads(pool) == 1 ? "" : "s", med);
    if (frames > 1) printf(" (median of %d after 1 warm-up, min %.2f, max %.2f)", frames, ms[0], ms[frames - 1]);
    printf("\n");
    if (!c.quiet) {
        double k = 1.0 / frames;
        printf("stages (mean): vertex %.2f  bin %.2f  raster %.2f  shade %.2f ms; %llu shaded + %llu background px, "
               "%llu triangles\n",
               acc.vertex_ms * k, acc.bin_ms * k, acc.raster_ms * k, acc.shade_ms * k, (unsigned long long)st.shaded,
               (unsigned long long)st.background, (unsigned long long)st.triangles);
        if (lt_render_path_is_si(path))
            printf("tables: %.1f KB (D slices %.1f KB %s, L_spec %.1f KB %s x %d levels, SH %.1f KB), lobes%s%s%s; "
                   "built in %.0f ms\n",
                   lt_si_bytes(&si) / 1024.0, si.d_bytes / 1024.0, lt_tab_format_name(si.dfmt), si.lspec.bytes / 1024.0,
                   lt_lfmt_name(si.lspec.fmt), si.lspec.levels, si.sh_bytes / 1024.0,
                   (si.lobes & LT_SI_LOBE_SS) ? " ss" : "", (si.lobes & LT_SI_LOBE_MS) ? " ms" : "",
                   (si.lobes & LT_SI_LOBE_D) ? " d" : "", prep_ms);
        else
            printf("%s: %d spp, %s model; prepared in %.0f ms\n", lt_render_path_name(path), spp, model_s, prep_ms);
        if (out) printf("wrote %s\n", out);
        if (png) printf("wrote %s\n", png);
        if (dump) printf("wrote %s (+ %s.json)\n", dump, dump);
    }
    ret = 0;
done:
    lt_free(ms);
    lt_frame_destroy(fr);
    lt_si_free(&si);
    lt_si_lmap_free(&bg);
    lt_env_pyramid_free(&pyr);
    if (dist.p_uv) lt_env_dist_free(&dist);
    lt_free(ism);
    lt_free(rd);
    lt_free(draws);
    lt_free(mats);
    if (pool) lt_pool_destroy(pool);
    lt_image_free(&env);
    if (meshes) lt_scene_meshes_free(meshes, sc.nmeshes);
    lt_scene_free(&sc);
    return ret;
}
