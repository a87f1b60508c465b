/* cli/cmd_bench_frame.c: `lutra bench --stage frame` (the default): whole frames (vertex, bin,
 * raster, shade) through cli/session.h for every path x thread count x SIMD backend, run
 * round-robin (each round renders a slice of every configuration's frames in turn, so machine
 * drift is spread over all of them), plus, with --peer, the llvmpipe peer of
 * ../shared/peer/llvmpipe interleaved into the same rounds at 32 and 128 segments. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "io/file.h"
#include "io/json.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"

#define VERB "bench"
#define MAXL 8

int lt_bench_frame_main(int argc, char **argv);

enum { NSTAGE = 6 }; /* vertex, bin, raster, background, shade, output */

typedef struct cfgrow {
    int seg_i;           /* index into the segment list */
    int path;            /* lt_render_path, or -1 for the peer */
    int threads;
    lt_simd_backend simd;
    double *ms, *st[NSTAGE];  /* per measured frame (peer: one median per round) */
    int n;
    double pmin, pmax;   /* peer: min/max over its rounds */
    uint64_t shaded;
    int failed;
} cfgrow;

static int parse_list(const char *opt, const char *s, char **items, char *buf, size_t bn)
{
    snprintf(buf, bn, "%s", s);
    int n = lt_opts_split(buf, items, MAXL);
    if (n <= 0) lt_cli_error(VERB, "--%s: expected a comma-separated list, got '%s'", opt, s);
    return n;
}

/* ---- the peer ---- */

static int peer_paths(char *src, size_t sn, char *bin, size_t bn, const char *dir)
{
    const char *e = getenv("LUTRA_PEER_SRC");
    if (e && *e) snprintf(src, sn, "%s", e);
    else {
        char data[1024], err[2048];
        if (lt_scene_data_dir(data, sizeof data, err, sizeof err) != 0) snprintf(data, sizeof data, "../shared/data");
        size_t l = strlen(data);
        if (l >= 5 && strcmp(data + l - 5, "/data") == 0) data[l - 5] = 0;
        snprintf(src, sn, "%s/peer/llvmpipe/peer_llvmpipe.c", data);
    }
    snprintf(bin, bn, "%.1900s/peer_llvmpipe", dir);
    return 0;
}

/* Builds the peer out of tree (the shared folder is read-only). 0, or -1 with why printed. */
static int peer_build(const char *src, const char *bin, const char *dir)
{
    struct stat ss, sb;
    if (stat(src, &ss) != 0) {
        lt_cli_error(VERB, "--peer: no peer source at %s (set LUTRA_PEER_SRC)", src);
        return -1;
    }
    if (stat(bin, &sb) == 0 && sb.st_mtime >= ss.st_mtime) return 0;
    char err[512];
    if (lt_session_mkdirs(dir, err, sizeof err) != 0) {
        lt_cli_error(VERB, "--peer: %s", err);
        return -1;
    }
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "cc -O2 -std=gnu11 '%s' -o '%s' -lOSMesa -lm 2>'%s.log'", src, bin, bin);
    fprintf(stderr, "lutra bench: building the peer: %s\n", cmd);
    if (system(cmd) != 0) {
        lt_cli_error(VERB,
                     "--peer: cannot build the llvmpipe peer (is OSMesa installed? `sh scripts/deps.sh peer` installs "
                     "libosmesa6-dev); compiler output in %s.log",
                     bin);
        return -1;
    }
    return 0;
}

static double field(const char *line, const char *name)
{
    const char *p = strstr(line, name);
    return p ? atof(p + strlen(name)) : NAN;
}

/* One peer run: n frames after 1 warm-up. Fills median/min/max ms and the covered pixels. */
static int peer_run(const char *bin, int threads, int seg, int w, int h, int n, double *med, double *mn, double *mx,
                    uint64_t *covered)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "GALLIUM_DRIVER=llvmpipe LP_NUM_THREADS=%d '%s' -w %d -h %d -n %d -warm 1 -seg %d 2>&1",
             threads, bin, w, h, n, seg);
    FILE *p = popen(cmd, "r");
    if (!p) return -1;
    char line[1024];
    int ok = 0;
    while (fgets(line, sizeof line, p))
        if (strncmp(line, "RESULT", 6) == 0) {
            *med = field(line, "median_ms=");
            *mn = field(line, "min_ms=");
            *mx = field(line, "max_ms=");
            double c = field(line, "covered=");
            *covered = isfinite(c) ? (uint64_t)c : 0;
            ok = isfinite(*med);
        }
    int rc = pclose(p);
    return ok && rc == 0 ? 0 : -1;
}

static double vmin(const double *v, int n)
{
    double m = v[0];
    for (int i = 1; i < n; i++) m = v[i] < m ? v[i] : m;
    return m;
}
static double vmax(const double *v, int n)
{
    double m = v[0];
    for (int i = 1; i < n; i++) m = v[i] > m ? v[i] : m;
    return m;
}

int lt_bench_frame_main(int argc, char **argv)
{
    static const lt_verb_info v = {
        "bench", "[--stage frame|raster] [--scene S] [--paths LIST] [--frames N] [--threads LIST] [--simd LIST] [--json F] [--peer]",
        "Stage 'frame' (default) times whole frames through the renderer: ms per frame (median,\n"
        "min, max over --frames frames after --warmup), the stage breakdown (vertex, bin, raster,\n"
        "shade; medians), shaded Mpixel/s, for every path x thread count x SIMD backend, run\n"
        "round-robin in --rounds rounds so machine drift spreads over every configuration. --peer\n"
        "builds ../shared/peer/llvmpipe out of tree (peer/ beside the lutra executable, the checkout's\n"
        "build/peer, whatever the current folder) and runs it in the same rounds at\n"
        "1 and 2 threads and 32 and 128 segments (lutra's chart at the same segments), and prints\n"
        "the lutra/llvmpipe speed ratio. Stage 'raster' is `lutra bench --stage raster --help`.",
        "lutra bench --paths si-u16,si-u8 --threads 1,2 --frames 10 --peer --json bench.json"};
    const char *stage = "frame", *scene = "chart", *paths_s = "si-f32,si-f16,si-u16,si-u8,si-fixed", *threads_s = "1,2";
    const char *simd_s = "all", *json = NULL, *env = NULL, *seg_s = NULL, *peer_dir = NULL, *color = "f32";
    int frames = 10, warmup = 2, rounds = 3, peer = 0, spp = 4, w = 0, h = 0, quiet = 0;
    const char *tables_dir = NULL;
    const lt_opt opts[] = {
        LT_TABLES_OPT(&tables_dir),
        {"stage", LT_OPT_CHOICE, &stage, "S", "frame (default) or raster", .choices = "frame|raster"},
        {"scene", LT_OPT_STRING, &scene, "S", "scene name or file (default chart)", .dst2 = NULL},
        {"env", LT_OPT_STRING, &env, "FILE|studio", "environment (default: the scene's)", .dst2 = NULL},
        {"paths", LT_OPT_STRING, &paths_s, "LIST", "shading paths (default si-f32,si-f16,si-u16,si-u8,si-fixed)", .dst2 = NULL},
        {"spp", LT_OPT_INT, &spp, "N", "samples per pixel of is and fis (default 4)", .min = 1, .max = 65536},
        {"frames", LT_OPT_INT, &frames, "N", "measured frames per configuration (default 10)", .min = 1, .max = 100000},
        {"warmup", LT_OPT_INT, &warmup, "N", "frames per configuration before measuring (default 2)", .min = 0, .max = 1000},
        {"rounds", LT_OPT_INT, &rounds, "N", "round-robin rounds the frames are split into (default 3)", .min = 1, .max = 1000},
        {"threads", LT_OPT_STRING, &threads_s, "LIST", "thread counts (default 1,2)", .dst2 = NULL},
        {"simd", LT_OPT_STRING, &simd_s, "LIST", "SIMD backends, or 'all' available (default)", .dst2 = NULL},
        {"segments", LT_OPT_STRING, &seg_s, "LIST", "chart sphere segments (default 32; with --peer 32,128)", .dst2 = NULL},
        {"size", LT_OPT_SIZE, &w, "WxH", "image size (default: the scene's, chart 1280x720)", .dst2 = &h},
        {"color", LT_OPT_CHOICE, &color, "F", "the frames' colour buffer: f32 float RGBA (default) or none", .choices = "f32|none"},
        {"json", LT_OPT_STRING, &json, "FILE", "also write the results as JSON (- for stdout; the table then goes to stderr)", .dst2 = NULL},
        {"peer", LT_OPT_FLAG, &peer, NULL, "also run the llvmpipe peer (needs OSMesa) and print the ratio", .dst2 = NULL},
        {"peer-dir", LT_OPT_STRING, &peer_dir, "DIR", "where the peer is built (default: peer/ beside the lutra executable, build/peer)", .dst2 = NULL},
        {"quiet", LT_OPT_FLAG, &quiet, NULL, "no header lines", .dst2 = NULL},
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(VERB, NULL) != 0) return 2;
    /* with --json - stdout carries the JSON alone: the table goes to stderr */
    FILE *tx = json && strcmp(json, "-") == 0 ? stderr : stdout;

    int paths[LT_PATH_COUNT + 2], np = 0, thr[MAXL], nt, segs[MAXL], nseg;
    lt_simd_backend simd[LT_SIMD_COUNT];
    int nsimd = 0;
    {
        char buf[256], *it[MAXL];
        int n = parse_list("paths", paths_s, it, buf, sizeof buf);
        if (n <= 0) return 2;
        for (int i = 0; i < n; i++) {
            int p = lt_render_path_parse(it[i]);
            if (p < 0) {
                lt_cli_error(VERB, "--paths: unknown path '%s' (expected is, fis, si-f32, si-f16, si-u16, si-u8, si-fixed)", it[i]);
                return 2;
            }
            paths[np++] = p;
        }
    }
    if ((nt = lt_opts_ints(VERB, "threads", threads_s, thr, MAXL, 1, 256)) < 0) return 2;
    if ((nseg = lt_opts_ints(VERB, "segments", seg_s ? seg_s : peer ? "32,128" : "32", segs, MAXL, 4, 4096)) < 0) return 2;
    for (int i = 0; i < nseg; i++)
        if (segs[i] & 1) {
            lt_cli_error(VERB, "--segments %d: sphere segments must be even", segs[i]);
            return 2;
        }
    if (strcmp(simd_s, "all") == 0) {
        for (int b = 0; b < LT_SIMD_COUNT; b++)
            if (lt_simd_available((lt_simd_backend)b)) simd[nsimd++] = (lt_simd_backend)b;
    } else {
        char buf[128], *it[MAXL];
        int n = parse_list("simd", simd_s, it, buf, sizeof buf);
        if (n <= 0) return 2;
        for (int i = 0; i < n && i < LT_SIMD_COUNT; i++) {
            char e[160];
            if (lt_simd_set_by_name(it[i], e, sizeof e) != 0) {
                lt_cli_error(VERB, "--simd: %s", e);
                return 2;
            }
            simd[nsimd++] = lt_simd_active();
        }
    }
    lt_simd_backend best = simd[0];
    for (int i = 0; i < nsimd; i++)
        if (lt_simd_lanes(simd[i]) > lt_simd_lanes(best)) best = simd[i];

    char err[2048], psrc[2048], pbin[2048];
    int peer_ok = 0, status = 0;
    char peer_dflt[2048];
    if (peer && !peer_dir) {
        char e2[2100];
        if (lt_io_exe_dir(psrc, sizeof psrc, e2, sizeof e2) != 0) {
            lt_cli_error(VERB, "--peer: %s; name the build folder with --peer-dir", e2);
            return 1;
        }
        snprintf(peer_dflt, sizeof peer_dflt, "%.2000s/peer", psrc);
        peer_dir = peer_dflt;
    }
    if (peer) {
        peer_paths(psrc, sizeof psrc, pbin, sizeof pbin, peer_dir);
        peer_ok = peer_build(psrc, pbin, peer_dir) == 0;
        if (!peer_ok) {
            fprintf(stderr, "lutra bench: --peer: skipping the llvmpipe rows; the exit status will be 1\n");
            status = 1;
        }
    }

    lt_session *sess[MAXL] = {0};
    for (int i = 0; i < nseg; i++) {
        /* the frames write their colour and nothing else: no coverage mask, no AOV */
        lt_session_opts so = {scene, env, w, h, segs[i], thr[0], 0, 0, NULL, 0, 0,
                              strcmp(color, "none") == 0 ? LT_COLOR_NONE : LT_COLOR_F32, 1, tables_dir};
        sess[i] = lt_session_open(&so, err, sizeof err);
        if (!sess[i]) {
            lt_cli_error(VERB, "%s", err);
            for (int k = 0; k < i; k++) lt_session_close(sess[k]);
            return 1;
        }
    }
    int W = lt_session_width(sess[0]), H = lt_session_height(sess[0]);

    int ncfg = nseg * (np * nt * nsimd + (peer_ok ? nt : 0));
    cfgrow *cfg = lt_calloc((size_t)ncfg, sizeof *cfg);
    int per = (frames + rounds - 1) / rounds;
    int k = 0;
    for (int si = 0; si < nseg; si++) {
        for (int p = 0; p < np; p++)
            for (int b = 0; b < nsimd; b++)
                for (int t = 0; t < nt; t++) cfg[k++] = (cfgrow){si, paths[p], thr[t], simd[b], NULL, {0}, 0, 0, 0, 0, 0};
        if (peer_ok)
            for (int t = 0; t < nt; t++) cfg[k++] = (cfgrow){si, -1, thr[t], best, NULL, {0}, 0, INFINITY, 0, 0, 0};
    }
    for (int i = 0; i < ncfg; i++) {
        cfg[i].ms = lt_calloc((size_t)(per * rounds) * (NSTAGE + 1), sizeof(double));
        for (int j = 0; j < NSTAGE; j++) cfg[i].st[j] = cfg[i].ms + (size_t)(j + 1) * (size_t)(per * rounds);
    }
    if (!quiet) {
        fprintf(tx, "lutra bench --stage frame: %s %dx%d, %d frames per configuration (%d rounds of %d) after %d warm-up; "
               "%s, %d cores online, %s+%s\n",
               lt_session_scene(sess[0])->name, W, H, per * rounds, rounds, per, warmup, LT_ARCH, lt_cpu_online(),
               LT_VERSION, LT_GITREV);
        fflush(tx);
    }
    /* warm-up: builds every path's tables (outside the timing) and warms caches */
    for (int i = 0; i < ncfg && !status; i++) {
        cfgrow *c = &cfg[i];
        if (c->path < 0) continue;
        lt_session *s = sess[c->seg_i];
        lt_simd_set(c->simd);
        lt_session_shade sh = {.path = (lt_render_path)c->path, .spp = spp, .seed = 1, .model = LT_MODEL_DEFAULT, .mu_res = 0};
        if (lt_session_set_threads(s, c->threads, err, sizeof err) != 0 || lt_session_select(s, &sh, err, sizeof err) != 0 ||
            lt_session_render(s, warmup, NULL, err, sizeof err) != 0) {
            lt_cli_error(VERB, "%s %s: %s", lt_session_scene(s)->name, lt_render_path_name(sh.path), err);
            c->failed = 1;
            status = 1;
        }
    }
    for (int r = 0; r < rounds; r++)
        for (int i = 0; i < ncfg; i++) {
            cfgrow *c = &cfg[i];
            if (c->failed) continue;
            if (c->path < 0) {
                double md = 0, mn = 0, mx = 0;
                uint64_t cov = 0;
                if (peer_run(pbin, c->threads, segs[c->seg_i], W, H, per, &md, &mn, &mx, &cov) != 0) {
                    lt_cli_error(VERB, "--peer: %s did not print a RESULT line (GALLIUM_DRIVER=llvmpipe)", pbin);
                    c->failed = 1;
                    status = 1;
                    continue;
                }
                c->ms[c->n++] = md;
                c->pmin = mn < c->pmin ? mn : c->pmin;
                c->pmax = mx > c->pmax ? mx : c->pmax;
                c->shaded = cov;
                continue;
            }
            lt_session *s = sess[c->seg_i];
            lt_simd_set(c->simd);
            lt_session_shade sh = {.path = (lt_render_path)c->path, .spp = spp, .seed = 1, .model = LT_MODEL_DEFAULT, .mu_res = 0};
            lt_session_times tm;
            if (lt_session_set_threads(s, c->threads, err, sizeof err) != 0 || lt_session_select(s, &sh, err, sizeof err) != 0 ||
                lt_session_render(s, 1, NULL, err, sizeof err) != 0 || lt_session_render(s, per, &tm, err, sizeof err) != 0) {
                lt_cli_error(VERB, "%s", err);
                c->failed = 1;
                status = 1;
                continue;
            }
            for (int f = 0; f < per; f++) {
                c->ms[c->n] = tm.total[f];
                c->st[0][c->n] = tm.vertex[f];
                c->st[1][c->n] = tm.bin[f];
                c->st[2][c->n] = tm.raster[f];
                c->st[3][c->n] = tm.background[f];
                c->st[4][c->n] = tm.shade[f];
                c->st[5][c->n] = tm.output[f];
                c->n++;
            }
            c->shaded = lt_session_stats(s).shaded;
        }

    /* report */
    if (!quiet)
        fprintf(tx, "%-8s %-8s %-7s %3s %9s %9s %9s %8s %8s %8s %8s %8s %8s %9s\n", "scene", "path", "simd", "thr", "median_ms",
               "min_ms", "max_ms", "vertex", "bin", "raster", "bg", "shade", "out", "Mpix/s");
    lt_json js;
    lt_json_init(&js);
    lt_json_object(&js, NULL);
    lt_json_meta(&js, "lutra-bench/2",
                 &(lt_json_meta_info){.scene = lt_session_scene(sess[0])->name, .scene_source = lt_session_scene(sess[0])->source,
                                      .env = lt_session_env_spec(sess[0]), .simd = strcmp(simd_s, "all") == 0 ? "all" : simd_s});
    lt_json_object(&js, "config");
    lt_json_int(&js, "width", W);
    lt_json_int(&js, "height", H);
    lt_json_int(&js, "frames", per * rounds);
    lt_json_int(&js, "rounds", rounds);
    lt_json_int(&js, "warmup", warmup);
    lt_json_str(&js, "threads", threads_s);
    lt_json_str(&js, "colour", color);
    lt_json_end(&js);
    lt_json_array(&js, "results");
    double *med = lt_calloc((size_t)ncfg, sizeof *med);
    for (int i = 0; i < ncfg; i++) {
        cfgrow *c = &cfg[i];
        if (c->failed || c->n == 0) continue;
        double mn = c->path < 0 ? c->pmin : vmin(c->ms, c->n), mx = c->path < 0 ? c->pmax : vmax(c->ms, c->n);
        double st[NSTAGE] = {NAN, NAN, NAN, NAN, NAN, NAN};
        if (c->path >= 0)
            for (int j = 0; j < NSTAGE; j++) st[j] = lt_session_median(c->st[j], c->n);
        double m = lt_session_median(c->ms, c->n);
        med[i] = m;
        double mpix = (double)c->shaded / (m * 1e3);
        char sname[96];
        snprintf(sname, sizeof sname, "%s%d", lt_session_scene(sess[c->seg_i])->name, segs[c->seg_i]);
        const char *pname = c->path < 0 ? "llvmpipe" : lt_render_path_name((lt_render_path)c->path);
        const char *bname = c->path < 0 ? "llvm" : lt_simd_name(c->simd);
        fprintf(tx, "%-8s %-8s %-7s %3d %9.2f %9.2f %9.2f %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f %9.2f\n", sname, pname, bname,
               c->threads, m, mn, mx, st[0], st[1], st[2], st[3], st[4], st[5], mpix);
        lt_json_object(&js, NULL);
        lt_json_str(&js, "scene", lt_session_scene(sess[c->seg_i])->name);
        lt_json_int(&js, "segments", segs[c->seg_i]);
        lt_json_str(&js, "path", pname);
        lt_json_int(&js, "threads", c->threads);
        lt_json_str(&js, "simd", bname);
        lt_json_int(&js, "width", W);
        lt_json_int(&js, "height", H);
        lt_json_int(&js, "frames", c->path < 0 ? c->n * per : c->n);
        if (c->path < 0) lt_json_null(&js, "spp");
        else lt_json_int(&js, "spp", lt_render_path_is_si((lt_render_path)c->path) ? 0 : spp);
        lt_json_numf(&js, "median_ms", m, 6);
        lt_json_numf(&js, "min_ms", mn, 6);
        lt_json_numf(&js, "max_ms", mx, 6);
        lt_json_numf(&js, "mpix_s", mpix, 6);
        lt_json_uint(&js, "shaded_px", c->shaded);
        static const char *const stage_names[NSTAGE] = {"vertex", "bin", "raster", "background", "shade", "output"};
        lt_json_object(&js, "stages"); /* each null for the peer, which reports none */
        for (int j = 0; j < NSTAGE; j++) lt_json_numf(&js, stage_names[j], st[j], 6);
        lt_json_end(&js);
        lt_json_end(&js);
    }
    lt_json_end(&js);
    lt_json_end(&js);
    if (!quiet)
        fprintf(tx, "stage columns: medians in ms (raster, bg = background, shade = covered pixels and out = the tiles into "
               "the frame's %s colour: summed over workers / worker count); Mpix/s: shaded "
               "(covered) pixels / median frame time; llvmpipe: median of its %d round medians\n",
               color, rounds);
    if (peer_ok) {
        fprintf(tx, "\nlutra/llvmpipe speed ratio (llvmpipe ms / lutra ms, same size and segments, %s, same rounds):\n",
               lt_simd_name(best));
        fprintf(tx, "%-4s %3s %11s", "seg", "thr", "llvmpipe_ms");
        for (int p = 0; p < np; p++) fprintf(tx, " %9s", lt_render_path_name((lt_render_path)paths[p]));
        fprintf(tx, "\n");
        for (int i = 0; i < ncfg; i++) {
            cfgrow *c = &cfg[i];
            if (c->path >= 0 || c->failed || !c->n) continue;
            fprintf(tx, "%-4d %3d %11.2f", segs[c->seg_i], c->threads, med[i]);
            for (int p = 0; p < np; p++) {
                double r = NAN;
                for (int j = 0; j < ncfg; j++)
                    if (cfg[j].seg_i == c->seg_i && cfg[j].path == paths[p] && cfg[j].threads == c->threads &&
                        cfg[j].simd == best && !cfg[j].failed && med[j] > 0)
                        r = med[i] / med[j];
                fprintf(tx, " %8.2fx", r);
            }
            fprintf(tx, "\n");
        }
        fprintf(tx, "targets (issue 12): si-u16 on avx2 with 2 threads at <= 0.15x llvmpipe's ms at 32 segments (ratio >= 6.7x, "
               "goal 10x), <= 0.2x at 128 (>= 5x) (ratios above: %s)\n",
               lt_simd_name(best));
    }
    if (json) {
        if (lt_json_write_file(&js, json, err, sizeof err) != 0) {
            lt_cli_error(VERB, "%s", err);
            status = 1;
        } else if (strcmp(json, "-") != 0)
            fprintf(tx, "wrote %s\n", json);
    }
    lt_json_free(&js);
    lt_free(med);
    for (int i = 0; i < ncfg; i++) lt_free(cfg[i].ms);
    lt_free(cfg);
    for (int i = 0; i < nseg; i++) lt_session_close(sess[i]);
    return status;
}
