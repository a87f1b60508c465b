/* cli/cmd_bench.c: `lutra bench`: benchmarks as programs, medians over frames after warm-up.
 *
 * Stages: "frame" (the default: whole frames through cli/session.h, every path x threads x
 * backend, round-robin, optionally against the llvmpipe peer) is cli/cmd_bench_frame.c;
 * "raster" (vertex, bin and raster into the visibility buffer, per backend x tile x threads) is
 * the table `stages[]` here. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/common.h"
#include "io/mesh.h"
#include "platform/clock.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "platform/threads.h"
#include "raster/raster.h"
#include "render/chart.h"

#define MAX_LIST 8

typedef struct bench_scene {
    char name[32];
    lt_mesh mesh;
    lt_raster_draw *draws;
    int ndraws;
    lt_raster_camera cam;
    uint64_t tris;
} bench_scene;

typedef struct bench_cfg {
    int width, height, frames, warmup;
    int threads[MAX_LIST], nthreads;
    int tiles[MAX_LIST], ntiles;
    lt_simd_backend backends[LT_SIMD_COUNT];
    int nbackends;
} bench_cfg;

/* One measured configuration: per-frame medians. */
typedef struct bench_result {
    double vertex_ms, bin_ms, raster_ms, total_ms, total_min, total_max;
    uint64_t fragments, covered, setup_tris, bin_entries;
} bench_result;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- scenes ---- */

/* The chart of DESIGN.md section 6 as render/chart.h defines it (one source of truth for every
 * user): the camera, and the cells' centres. */
static void chart_camera(bench_scene *s, int w, int h)
{
    float eye[3] = {0, 0, LT_CHART_EYE_Z}, at[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(s->cam.view, eye, at, up);
    lt_raster_mat_perspective(s->cam.proj, LT_CHART_FOV_DEG, (double)w / h, LT_CHART_ZNEAR, LT_CHART_ZFAR);
}

static int scene_chart(bench_scene *s, int segments, int w, int h, char *err, size_t errn)
{
    snprintf(s->name, sizeof s->name, "chart%d", segments);
    if (lt_mesh_uv_sphere(segments, &s->mesh, err, errn) != 0) return -1;
    s->ndraws = LT_CHART_ROWS * LT_CHART_COLS;
    s->draws = lt_calloc((size_t)s->ndraws, sizeof *s->draws);
    if (!s->draws) return -1;
    for (int r = 0; r < LT_CHART_ROWS; r++)
        for (int c = 0; c < LT_CHART_COLS; c++) {
            lt_raster_draw *d = &s->draws[r * LT_CHART_COLS + c];
            d->positions = s->mesh.positions;
            d->indices = s->mesh.indices;
            d->nv = s->mesh.nv;
            d->nt = s->mesh.nt;
            d->cull_back = 1;
            float ctr[3];
            lt_chart_centre(r, c, ctr);
            lt_raster_mat_translate_scale(d->model, ctr[0], ctr[1], ctr[2], 1.0f);
        }
    s->tris = (uint64_t)s->ndraws * s->mesh.nt;
    chart_camera(s, w, h);
    return 0;
}

/* A mesh framed to fill the view: its bounding sphere touches the top and bottom. */
static int scene_mesh(bench_scene *s, const char *name, const char *path, int w, int h, char *err, size_t errn)
{
    snprintf(s->name, sizeof s->name, "%s", name);
    if (lt_mesh_load(path, &s->mesh, err, errn) != 0) return -1;
    float lo[3], hi[3];
    lt_mesh_bounds(&s->mesh, lo, hi);
    float c[3] = {0.5f * (lo[0] + hi[0]), 0.5f * (lo[1] + hi[1]), 0.5f * (lo[2] + hi[2])};
    double rad = 0.5 * sqrt((double)(hi[0] - lo[0]) * (hi[0] - lo[0]) + (double)(hi[1] - lo[1]) * (hi[1] - lo[1]) +
                            (double)(hi[2] - lo[2]) * (hi[2] - lo[2]));
    double fov = 40.0, dist = rad / sin(fov * 3.14159265358979 / 360.0);
    float eye[3] = {c[0], c[1], c[2] + (float)dist}, up[3] = {0, 1, 0};
    lt_raster_mat_look_at(s->cam.view, eye, c, up);
    lt_raster_mat_perspective(s->cam.proj, fov, (double)w / h, dist * 0.1, dist * 3.0);
    s->ndraws = 1;
    s->draws = lt_calloc(1, sizeof *s->draws);
    if (!s->draws) return -1;
    s->draws[0] = (lt_raster_draw){s->mesh.positions, s->mesh.indices, s->mesh.nv, s->mesh.nt, {0}, 1};
    lt_raster_mat_identity(s->draws[0].model);
    s->tris = s->mesh.nt;
    return 0;
}

static void scene_free(bench_scene *s)
{
    lt_mesh_free(&s->mesh);
    lt_free(s->draws);
}

/* ---- stages ---- */

typedef int (*stage_fn)(const bench_cfg *cfg, bench_scene *s, lt_simd_backend b, int tile, int threads,
                        bench_result *out, char *err, size_t errn);

static int stage_raster(const bench_cfg *cfg, bench_scene *s, lt_simd_backend b, int tile, int threads,
                        bench_result *out, char *err, size_t errn)
{
    lt_simd_set(b);
    lt_raster_config rc = {cfg->width, cfg->height, tile, threads, 0, 0, 0};
    lt_raster *r = lt_raster_create(&rc, err, errn);
    if (!r) return -1;
    lt_pool *pool = threads > 1 ? lt_pool_create(threads) : NULL;
    if (threads > 1 && !pool) {
        snprintf(err, errn, "cannot start %d threads", threads);
        lt_raster_destroy(r);
        return -1;
    }
    int n = cfg->frames;
    double *v = lt_malloc(sizeof(double) * 4 * (size_t)n);
    if (!v) {
        snprintf(err, errn, "out of memory");
        lt_raster_destroy(r);
        if (pool) lt_pool_destroy(pool);
        return -1;
    }
    int rc2 = 0;
    for (int f = -cfg->warmup; f < n && rc2 == 0; f++) {
        uint64_t t0 = lt_clock_ns();
        if (lt_raster_setup(r, &s->cam, s->draws, s->ndraws, pool) != 0) {
            snprintf(err, errn, "out of memory in setup");
            rc2 = -1;
            break;
        }
        lt_raster_run(r, pool);
        double total = lt_clock_ms_since(t0);
        if (f < 0) continue;
        lt_raster_stats st = lt_raster_stats_get(r);
        v[f] = st.vertex_ms;
        v[n + f] = st.bin_ms;
        v[2 * n + f] = st.raster_ms;
        v[3 * n + f] = total;
        out->fragments = st.fragments;
        out->setup_tris = st.setup_tris;
        out->bin_entries = st.bin_entries;
    }
    if (rc2 == 0) {
        const lt_raster_vis *vis = lt_raster_vis_get(r);
        uint64_t cov = 0;
        for (size_t i = 0; i < (size_t)cfg->width * (size_t)cfg->height; i++) cov += vis->draw[i] != LT_RASTER_NONE;
        out->covered = cov;
        out->vertex_ms = median(v, n);
        out->bin_ms = median(v + n, n);
        out->raster_ms = median(v + 2 * n, n);
        out->total_min = v[3 * n];
        out->total_max = v[3 * n];
        for (int i = 0; i < n; i++) {
            if (v[3 * n + i] < out->total_min) out->total_min = v[3 * n + i];
            if (v[3 * n + i] > out->total_max) out->total_max = v[3 * n + i];
        }
        out->total_ms = median(v + 3 * n, n);
    }
    lt_free(v);
    if (pool) lt_pool_destroy(pool);
    lt_raster_destroy(r);
    return rc2;
}

static const struct {
    const char *name;
    stage_fn run;
    const char *summary;
} stages[] = {
    {"raster", stage_raster, "vertex transform, clip, bin and raster into the visibility buffer (no shading)"},
};

/* ---- the verb ---- */

int lt_bench_frame_main(int argc, char **argv); /* cli/cmd_bench_frame.c */

int lt_cmd_bench(int argc, char **argv)
{
    /* --stage frame (the default) lives in cmd_bench_frame.c; --stage raster is below. */
    int raster_stage = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--stage=raster") == 0 || (strcmp(argv[i], "--stage") == 0 && i + 1 < argc &&
                                                       strcmp(argv[i + 1], "raster") == 0))
            raster_stage = 1;
    }
    if (!raster_stage) return lt_bench_frame_main(argc, argv);
    const char *verb = argv[0];
    const char *stage = "raster", *scenes = "chart32,chart128,dragon", *threads = "1,2", *tiles = "32,64";
    const char *backends = "all", *data = NULL, *scenes_old = NULL, *backends_old = NULL;
    int frames = 15, warmup = 3, w = 1280, h = 720, quiet = 0;
    /* the flags are spelled as `bench --stage frame` spells them (--scene, --simd, lists where a
     * list fits); --scenes and --backends stay as aliases so existing scripts keep working */
    static const lt_verb_info v = {
        "bench", "--stage raster [--scene LIST] [--simd LIST] [--threads LIST] [--tiles LIST] [--frames N]",
        "Measures throughput with medians over --frames frames after --warmup frames, for every\n"
        "combination of scene, SIMD backend, tile size and thread count. Stage 'raster' reports\n"
        "vertex/bin/raster ms per frame, triangles/s, Mpixel/s (viewport pixels resolved into the\n"
        "visibility buffer per second), the triangles set up and the triangle-tile pairs binned.\n"
        "Scenes: chart32, chart128 (DESIGN.md 6: 49 UV spheres, camera at z = 25.5, fov 40, back\n"
        "faces culled), dragon (dragon_100k.obj framed to fill the view).",
        "lutra bench --stage raster --scene chart32,dragon --simd avx2 --threads 1,2"};
    const lt_opt opts[] = {
        {"stage", LT_OPT_CHOICE, &stage, "S", "what to time: raster", .choices = "raster"},
        {"scene", LT_OPT_STRING, &scenes, "LIST", "chart32,chart128,dragon (or chartN for N segments, bunny)", .shortname = 0},
        {"simd", LT_OPT_STRING, &backends, "LIST", "SIMD backends, or 'all' available (default)", .shortname = 0},
        {"threads", LT_OPT_STRING, &threads, "LIST", "thread counts (default 1,2)", .shortname = 0},
        {"tiles", LT_OPT_STRING, &tiles, "LIST", "tile sizes, 32 and/or 64 (default both)", .shortname = 0},
        {"frames", LT_OPT_INT, &frames, "N", "measured frames per configuration (default 15)", .min = 1, .max = 100000},
        {"warmup", LT_OPT_INT, &warmup, "N", "frames run before measuring (default 3)", .min = 0, .max = 1000},
        {"size", LT_OPT_SIZE, &w, "WxH", "viewport (default 1280x720)", .dst2 = &h},
        {"data", LT_OPT_STRING, &data, "DIR", "test data folder holding meshes/ (default $LUTRA_DATA or ../shared/data)", .shortname = 0},
        {"quiet", LT_OPT_FLAG, &quiet, NULL, "no header lines", .shortname = 0},
        {"scenes", LT_OPT_STRING, &scenes_old, "LIST", "old spelling of --scene", .shortname = 0},
        {"backends", LT_OPT_STRING, &backends_old, "LIST", "old spelling of --simd", .shortname = 0},
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(verb, NULL) != 0) return 2;
    if (scenes_old) scenes = scenes_old;
    if (backends_old) backends = backends_old;
    const char *simd_flag = backends_old ? "--backends" : "--simd", *scene_flag = scenes_old ? "--scenes" : "--scene";
    bench_cfg cfg = {.width = w, .height = h, .frames = frames, .warmup = warmup};
    if (w > LT_RASTER_MAX_SIZE || h > LT_RASTER_MAX_SIZE) {
        lt_cli_error(verb, "--size: at most %dx%d", LT_RASTER_MAX_SIZE, LT_RASTER_MAX_SIZE);
        return 2;
    }
    if ((cfg.nthreads = lt_opts_ints(verb, "threads", threads, cfg.threads, MAX_LIST, 1, 256)) < 0) return 2;
    if ((cfg.ntiles = lt_opts_ints(verb, "tiles", tiles, cfg.tiles, MAX_LIST, 32, 64)) < 0) return 2;
    for (int i = 0; i < cfg.ntiles; i++)
        if (cfg.tiles[i] != 32 && cfg.tiles[i] != 64) {
            lt_cli_error(verb, "--tiles: %d is not a tile size (expected 32 or 64)", cfg.tiles[i]);
            return 2;
        }
    if (strcmp(backends, "all") == 0) {
        for (int b = 0; b < LT_SIMD_COUNT; b++)
            if (lt_simd_available((lt_simd_backend)b)) cfg.backends[cfg.nbackends++] = (lt_simd_backend)b;
    } else {
        char buf[128], *items[LT_SIMD_COUNT + 1];
        snprintf(buf, sizeof buf, "%s", backends);
        int n = lt_opts_split(buf, items, LT_SIMD_COUNT);
        for (int i = 0; i < n; i++) {
            char e[160];
            if (lt_simd_set_by_name(items[i], e, sizeof e) != 0) {
                lt_cli_error(verb, "%s: %s", simd_flag, e);
                return 2;
            }
            cfg.backends[cfg.nbackends++] = lt_simd_active();
        }
        if (n <= 0) {
            lt_cli_error(verb, "%s: expected a list such as 'scalar,avx2' or 'all'", simd_flag);
            return 2;
        }
    }
    int si = 0;
    while (strcmp(stages[si].name, stage) != 0) si++;
    if (!data) data = getenv("LUTRA_DATA");
    if (!data || !*data) data = "../shared/data";

    char sbuf[256], *snames[MAX_LIST];
    snprintf(sbuf, sizeof sbuf, "%s", scenes);
    int ns = lt_opts_split(sbuf, snames, MAX_LIST);
    if (ns <= 0) {
        lt_cli_error(verb, "%s: expected a list such as 'chart32,dragon'", scene_flag);
        return 2;
    }
    if (!quiet) {
        printf("lutra bench --stage %s: %s\n", stages[si].name, stages[si].summary);
        printf("%dx%d, median of %d frames after %d warm-up; %s, %d cores online\n", w, h, frames, warmup, LT_ARCH,
               lt_cpu_online());
        printf("%-9s %8s %-7s %4s %3s %8s %8s %8s %8s %8s %8s %9s %9s %8s %9s\n", "scene", "tris", "backend", "tile", "thr",
               "vert_ms", "bin_ms", "rast_ms", "total", "min", "max", "Mtri/s", "Mpix/s", "setup", "pairs");
    }
    int status = 0;
    for (int i = 0; i < ns; i++) {
        bench_scene s;
        memset(&s, 0, sizeof s);
        char err[512];
        int src;
        if (strncmp(snames[i], "chart", 5) == 0 && snames[i][5]) {
            char *e;
            long seg = strtol(snames[i] + 5, &e, 10);
            if (*e || seg < 4 || seg > 4096 || seg % 2) {
                lt_cli_error(verb, "%s: '%s' (chartN needs an even N in 4..4096)", scene_flag, snames[i]);
                return 2;
            }
            src = scene_chart(&s, (int)seg, w, h, err, sizeof err);
        } else if (strcmp(snames[i], "dragon") == 0 || strcmp(snames[i], "bunny") == 0) {
            char path[1024];
            snprintf(path, sizeof path, "%s/meshes/%s", data,
                     snames[i][0] == 'd' ? "dragon_100k.obj" : "bun_zipper_res4.ply");
            src = scene_mesh(&s, snames[i], path, w, h, err, sizeof err);
            if (src != 0) {
                fprintf(stderr, "lutra bench: skipping %s: %s (set --data or LUTRA_DATA)\n", snames[i], err);
                scene_free(&s);
                continue;
            }
        } else {
            lt_cli_error(verb, "%s: unknown scene '%s' (expected chartN, dragon or bunny)", scene_flag, snames[i]);
            return 2;
        }
        if (src != 0) {
            lt_cli_error(verb, "%s: %s", snames[i], err);
            scene_free(&s);
            return 1;
        }
        for (int b = 0; b < cfg.nbackends; b++)
            for (int t = 0; t < cfg.ntiles; t++)
                for (int th = 0; th < cfg.nthreads; th++) {
                    bench_result res = {0};
                    if (stages[si].run(&cfg, &s, cfg.backends[b], cfg.tiles[t], cfg.threads[th], &res, err, sizeof err) != 0) {
                        lt_cli_error(verb, "%s: %s", s.name, err);
                        status = 1;
                        continue;
                    }
                    double sec = res.total_ms / 1e3;
                    printf("%-9s %8llu %-7s %4d %3d %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %9.2f %9.1f %8llu %9llu\n", s.name,
                           (unsigned long long)s.tris, lt_simd_name(cfg.backends[b]), cfg.tiles[t], cfg.threads[th],
                           res.vertex_ms, res.bin_ms, res.raster_ms, res.total_ms, res.total_min, res.total_max,
                           (double)s.tris / sec / 1e6, (double)w * h / sec / 1e6,
                           (unsigned long long)res.setup_tris, (unsigned long long)res.bin_entries);
                    fflush(stdout);
                }
        scene_free(&s);
    }
    return status;
}
