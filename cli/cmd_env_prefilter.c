/* cli/cmd_env_prefilter.c: `lutra env prefilter [FILE] -o DIR`: every L table of an environment. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cmd_env.h"
#include "cli/common.h"
#include "io/atomic.h"
#include "io/env.h"
#include "io/exr_write.h"
#include "io/file.h"
#include "io/lmap_file.h"
#include "platform/clock.h"
#include "platform/mem.h"
#include "platform/threads.h"
#include "tables/env_mip.h"
#include "tables/lmap_diffuse.h"
#include "tables/lmap_spec.h"
#include "tables/sh_env.h"

typedef struct {
    const char *what;
    int shown;
} progress;

static void show_progress(void *ctx, double done)
{
    progress *p = ctx;
    int pct = (int)(done * 100 + 0.5);
    if (pct == p->shown) return;
    p->shown = pct;
    char bar[41];
    int n = (int)(done * 40);
    for (int i = 0; i < 40; i++) bar[i] = i < n ? '#' : '.';
    bar[40] = 0;
    fprintf(stderr, "\r  %-8s [%s] %3d%%", p->what, bar, pct);
    if (pct >= 100) fputc('\n', stderr);
    fflush(stderr);
}

static int write_map(const char *dir, const char *name, const char *fmt, const lt_lmap *m, int kind, float r, FILE *man,
                     const char *verb)
{
    char path[4200], err[1024];
    snprintf(path, sizeof path, "%s/%s.%s.ltlm", dir, name, fmt);
    if (lt_io_write_lmap(path, m, kind, r, err, sizeof err) != 0) {
        lt_cli_error(verb, "%s", err);
        return -1;
    }
    fprintf(man, "%s.%s.ltlm  %zu bytes  fnv1a64 %016llx\n", name, fmt, lt_lmap_bytes(m),
            (unsigned long long)lt_fnv1a64(m->data, lt_lmap_bytes(m)));
    return 0;
}

int lt_cmd_env_prefilter(int argc, char **argv)
{
    lt_cli_common cc = {0};
    const char *out = NULL, *fmt = "all";
    int size = 256, levels = 8, samples = 128, small = 32, nr = 4, exr = 0, zs = 16, zr = 8;
    static const lt_verb_info v = {
        "env prefilter", "[FILE|studio] -o DIR [--format F] [--levels M] [--size N] [--samples S] [--small N]",
        "Builds the Split Integral environment terms of a map (default: the built-in studio):\n"
        "  lspec.F.ltlm    L_spec: GGX-prefiltered octahedral map, M roughness levels (s_k = k/(M-1)),\n"
        "                  level 0 N x N, by filtered importance sampling of the source's mip pyramid;\n"
        "  lms.F.ltlm      L_ms small maps (N_small^2 per level), brute-force K_ms convolution;\n"
        "  ld_rJ.F.ltlm    L_d small maps for r_J = 0.99 J/(R-1), brute-force K_d convolution;\n"
        "  sh9.txt         SH9 of the map and the K_ms(s), K_d(s, r) zonal coefficients A_0..A_2;\n"
        "  manifest.txt    sizes, bytes, checksums, timings, and each format's error against f32.\n"
        "F is f32, f16, rgb9e5 or rgbe8 (--format all writes the four). docs/env.md has the .ltlm layout.",
        "lutra env prefilter ../shared/data/envmaps/venice_sunset_1k.hdr -o venice.l --format f16"};
    const lt_opt opts[] = {{"output", LT_OPT_STRING, &out, "DIR", "output folder (created)", .shortname = 'o'},
                           {"format", LT_OPT_CHOICE, &fmt, "F", "storage format (default all)",
                            .choices = "f32|f16|rgb9e5|rgbe8|all"},
                           {"levels", LT_OPT_INT, &levels, "M", "roughness levels (default 8)", .min = 2, .max = 16},
                           {"size", LT_OPT_INT, &size, "N", "L_spec level-0 size (default 256)", .min = 8, .max = 4096},
                           {"samples", LT_OPT_INT, &samples, "S", "FIS samples per texel (default 128)", .min = 1, .max = 65536},
                           {"small", LT_OPT_INT, &small, "N", "L_ms / L_d map size (default 32)", .min = 4, .max = 256},
                           {"r-levels", LT_OPT_INT, &nr, "R", "L_d maps over r (default 4)", .min = 2, .max = 16},
                           {"sh-s", LT_OPT_INT, &zs, "N", "zonal-coefficient table: s steps (default 16)", .min = 2, .max = 256},
                           {"sh-r", LT_OPT_INT, &zr, "N", "K_d zonal table: r steps (default 8)", .min = 2, .max = 64},
                           {"exr", LT_OPT_FLAG, &exr, NULL, "also write each f32 L_spec level as lspec_K.exr (octahedral)", .min = 0},
                           /* LT_CLI_COMMON_OPTS's last entry trips -Wmissing-field-initializers: spelled out */
                           {"threads", LT_OPT_INT, &cc.threads, "N", "worker threads (default: online cores)", .min = 1, .max = 256},
                           {"quiet", LT_OPT_FLAG, &cc.quiet, NULL, "no progress output", .min = 0},
                           {0}};
    lt_positional pos = {0};
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common(argv[0], &cc) != 0) return 2;
    if (!out) {
        lt_cli_error(argv[0], "missing -o DIR");
        return 2;
    }
    if (pos.count > 1) {
        lt_cli_error(argv[0], "expected at most one FILE, got %d", pos.count);
        return 2;
    }
    if (mkdir(out, 0777) != 0 && errno != EEXIST) {
        lt_cli_error(argv[0], "cannot create %s: %s", out, strerror(errno));
        return 1;
    }
    char err[1024];
    {
        /* EEXIST also means a file of that name: find out now, not after the whole bake */
        char probe[4200];
        snprintf(probe, sizeof probe, "%s/manifest.txt", out);
        const char *outs[1] = {probe};
        if (lt_io_check_outputs(outs, 1, err, sizeof err) != 0) {
            lt_cli_error(argv[0], "%s", err);
            return 1;
        }
    }
    int tty = isatty(2) && !cc.quiet;
    lt_image env;
    lt_io_image_info info;
    uint64_t t0 = lt_clock_ns();
    if (lt_io_env_load(pos.count ? pos.args[0] : NULL, &env, &info, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    if (lt_sanitize_total(&info.san))
        fprintf(stderr, "lutra %s: sanitized %llu NaN, %llu +Inf, %llu -Inf, %llu negative values\n", argv[0],
                (unsigned long long)info.san.nan, (unsigned long long)info.san.pos_inf,
                (unsigned long long)info.san.neg_inf, (unsigned long long)info.san.neg);
    double t_load = lt_clock_ms_since(t0);
    lt_pool *pool = lt_pool_create(lt_cli_threads(&cc));
    lt_env_pyramid pyr = {0};
    lt_lmap spec, ms, *ld = NULL;
    lt_zonal_table zms = {0}, zd = {0};
    lt_conv_src cs = {0};
    int ok = 0;
    memset(&spec, 0, sizeof spec);
    memset(&ms, 0, sizeof ms);
    FILE *man = NULL;
    char manpath[4200], mantmp[4300];
    if (!pool || lt_env_pyramid_build(&pyr, &env) != 0) {
        lt_cli_error(argv[0], "out of memory (pyramid) or no threads");
        goto done;
    }
    t0 = lt_clock_ns();
    progress pg = {"L_spec", -1};
    lt_lspec_opts so = {size, levels, samples, pool, tty ? show_progress : NULL, &pg};
    if (lt_lspec_build(&spec, &pyr, &so) != 0) {
        lt_cli_error(argv[0], "L_spec build failed (out of memory?)");
        goto done;
    }
    double t_spec = lt_clock_ms_since(t0);
    /* the small maps convolve the first pyramid level at most 4 N_small wide */
    int lvl = 0;
    while (lvl + 1 < pyr.levels && pyr.lv[lvl].w > 4 * small) lvl++;
    t0 = lt_clock_ns();
    ld = lt_calloc((size_t)nr, sizeof *ld);
    if (!ld || lt_conv_src_make(&cs, &pyr.lv[lvl]) != 0 || lt_lms_maps(&ms, &cs, small, levels, pool) != 0 ||
        lt_ld_maps(ld, nr, &cs, small, levels, pool) != 0) {
        lt_cli_error(argv[0], "L_ms / L_d map build failed (out of memory?)");
        goto done;
    }
    double t_small = lt_clock_ms_since(t0);
    t0 = lt_clock_ns();
    lt_sh9 sh;
    lt_sh9_project(&env, &sh);
    if (lt_zonal_table_ms(&zms, zs, pool) != 0 || lt_zonal_table_d(&zd, zs, zr, pool) != 0) {
        lt_cli_error(argv[0], "zonal tables: out of memory");
        goto done;
    }
    double t_sh = lt_clock_ms_since(t0);

    snprintf(manpath, sizeof manpath, "%s/manifest.txt", out);
    if (lt_io_atomic_tmpname(manpath, mantmp, sizeof mantmp) != 0 || !(man = fopen(mantmp, "w"))) {
        lt_cli_error(argv[0], "cannot write %s", manpath);
        goto done;
    }
    fprintf(man, "lutra env prefilter %s\nsource: %s %dx%d (%s)\n", LT_VERSION, pos.count ? pos.args[0] : "studio", env.w,
            env.h, info.format);
    fprintf(man, "L_spec: octahedral, %d levels, s_k = k/%d, sizes", levels, levels - 1);
    for (int k = 0; k < levels; k++) fprintf(man, " %d", spec.size[k]);
    fprintf(man, ", %d FIS samples/texel\nL_ms: %d levels of %dx%d; L_d: %d r-levels x %d levels of %dx%d; source level %d (%dx%d)\n",
            samples, levels, small, small, nr, levels, small, small, lvl, pyr.lv[lvl].w, pyr.lv[lvl].h);
    fprintf(man, "time ms: load %.1f, L_spec %.1f, small maps %.1f, SH9 + zonal tables %.1f (%d threads)\n", t_load, t_spec,
            t_small, t_sh, lt_pool_threads(pool));
    fprintf(man, "\nfiles:\n");
    for (int f = 0; f < LT_LFMT_COUNT; f++) {
        const char *fn = lt_lfmt_name((lt_lfmt)f);
        if (strcmp(fmt, "all") != 0 && strcmp(fmt, fn) != 0) continue;
        lt_lmap q;
        if (lt_lmap_convert(&spec, (lt_lfmt)f, &q) != 0) goto done;
        int bad = write_map(out, "lspec", fn, &q, LT_LMAP_KIND_SPEC, 0, man, argv[0]);
        lt_lmap_free(&q);
        if (bad || lt_lmap_convert(&ms, (lt_lfmt)f, &q) != 0) goto done;
        bad = write_map(out, "lms", fn, &q, LT_LMAP_KIND_MS, 0, man, argv[0]);
        lt_lmap_free(&q);
        if (bad) goto done;
        for (int j = 0; j < nr; j++) {
            char name[32];
            snprintf(name, sizeof name, "ld_r%d", j);
            if (lt_lmap_convert(&ld[j], (lt_lfmt)f, &q) != 0) goto done;
            bad = write_map(out, name, fn, &q, LT_LMAP_KIND_D, (float)(0.99 * j / (nr - 1)), man, argv[0]);
            lt_lmap_free(&q);
            if (bad) goto done;
        }
    }
    fprintf(man, "\nL_spec error against f32 over all stored texels (rel RMS, max rel):\n");
    for (int f = 1; f < LT_LFMT_COUNT; f++) {
        lt_lmap q, back;
        double rr, mr;
        if (lt_lmap_convert(&spec, (lt_lfmt)f, &q) != 0) goto done;
        lt_lmap_compare(&q, &spec, &rr, &mr);
        fprintf(man, "  %-7s %7zu bytes  rel RMS %.3e  max rel %.3e\n", lt_lfmt_name((lt_lfmt)f), lt_lmap_bytes(&q), rr, mr);
        (void)back;
        lt_lmap_free(&q);
    }
    fprintf(man, "  %-7s %7zu bytes\n", "f32", lt_lmap_bytes(&spec));
    if (fclose(man) != 0) {
        man = NULL;
        lt_cli_error(argv[0], "write failed: %s", manpath);
        goto done;
    }
    man = NULL;
    if (lt_io_atomic_rename(mantmp, manpath, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        goto done;
    }
    {
        /* sh9.txt */
        char path[4200];
        snprintf(path, sizeof path, "%s/sh9.txt", out);
        lt_io_atomic a;
        if (lt_io_atomic_open(&a, path, err, sizeof err) != 0) {
            lt_cli_error(argv[0], "%s", err);
            goto done;
        }
        fprintf(a.f, "# SH9 of the environment (real orthonormal basis, Y00 = 0.282095), one line per l*l+l+m: R G B\n");
        for (int k = 0; k < 9; k++) fprintf(a.f, "%.9g %.9g %.9g\n", sh.c[k][0], sh.c[k][1], sh.c[k][2]);
        fprintf(a.f, "# K_ms zonal A_0 A_1 A_2 for s = i/%d, i = 0..%d\n", zs - 1, zs - 1);
        for (int i = 0; i < zms.ns; i++) fprintf(a.f, "%.9g %.9g %.9g\n", zms.A[3 * i], zms.A[3 * i + 1], zms.A[3 * i + 2]);
        fprintf(a.f, "# K_d zonal A_0 A_1 A_2 for s = i/%d (outer), r = 0.99 j/%d (inner)\n", zs - 1, zr - 1);
        for (int i = 0; i < zd.ns * zd.nr; i++) fprintf(a.f, "%.9g %.9g %.9g\n", zd.A[3 * i], zd.A[3 * i + 1], zd.A[3 * i + 2]);
        if (lt_io_atomic_commit(&a, err, sizeof err) != 0) {
            lt_cli_error(argv[0], "%s", err);
            goto done;
        }
    }
    if (exr) {
        for (int k = 0; k < levels; k++) {
            lt_image im;
            if (lt_image_alloc(&im, spec.size[k], spec.size[k]) != 0) goto done;
            for (int y = 0; y < spec.size[k]; y++)
                for (int x = 0; x < spec.size[k]; x++) lt_lmap_get(&spec, k, x + 1, y + 1, im.rgb + ((size_t)y * im.w + x) * 3);
            char path[4200];
            snprintf(path, sizeof path, "%s/lspec_%d.exr", out, k);
            int e = lt_io_write_exr_image(path, &im, LT_EXR_FLOAT, 0, NULL, err, sizeof err);
            lt_image_free(&im);
            if (e) {
                lt_cli_error(argv[0], "%s", err);
                goto done;
            }
        }
    }
    if (!cc.quiet)
        fprintf(stderr, "lutra %s: wrote %s (L_spec %.0f ms, small maps %.0f ms, SH %.0f ms)\n", argv[0], out, t_spec, t_small, t_sh);
    ok = 1;
done:
    if (man) {
        fclose(man);
        remove(mantmp);
    }
    lt_lmap_free(&spec);
    lt_lmap_free(&ms);
    if (ld)
        for (int j = 0; j < nr; j++) lt_lmap_free(&ld[j]);
    lt_free(ld);
    lt_conv_src_free(&cs);
    lt_zonal_table_free(&zms);
    lt_zonal_table_free(&zd);
    if (pyr.levels) lt_env_pyramid_free(&pyr);
    if (pool) lt_pool_destroy(pool);
    lt_image_free(&env);
    return ok ? 0 : 1;
}
