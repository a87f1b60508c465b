/* cli/cmd_tables_bake.c: `lutra tables bake`: the si tables of a scene under an environment,
 * built exactly as a render builds them (through cli/session.c), written as DIR/<path>.ltset
 * (io/tables_dir.h, docs/tables-format.md) for `lutra render --tables DIR`. */
#include <stdio.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "platform/clock.h"

int lt_cmd_tables_bake(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables bake", "[--scene S] [--env E] [--path P,...] [--lspec-size N] [--lformat F] [--reflect D] [--env-diffuse D] [--model V] -o DIR",
        "Builds the si tables of the scene's materials under the environment, as `lutra render` would,\n"
        "and writes each path's set to DIR/<path>.ltset (docs/tables-format.md). `lutra render --tables DIR`\n"
        "(and bench, error, budget, report) then read them instead of baking, refusing a set baked for\n"
        "other materials, another environment, path, L_spec size or format, or another lutra build.",
        "lutra tables bake --scene bunny --path si-u16,si-fixed -o out/tables/bunny"};
    const char *scene = "chart", *env = NULL, *paths_s = "si-u16", *out = NULL, *reflect_s = "taps", *lfmt_s = NULL, *model_s = "original", *diff_s = NULL;
    int lspec = 0, segments = 0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {
        {"scene", LT_OPT_STRING, &scene, "NAME|FILE", "chart (default), bunny, dragon, extremes, or a scene file", .dst2 = NULL},
        {"env", LT_OPT_STRING, &env, "FILE|studio", "environment (default: the scene's)", .dst2 = NULL},
        {"path", LT_OPT_STRING, &paths_s, "P,...", "si paths to bake (default si-u16)", .dst2 = NULL},
        {"lspec-size", LT_OPT_INT, &lspec, "N", "L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        {"lformat", LT_OPT_CHOICE, &lfmt_s, "F", "si L_spec format (default: the path's)", .choices = "f32|f16|rgb9e5"},
        {"segments", LT_OPT_INT, &segments, "N", "chart/extremes sphere segments (default 32)", .min = 4, .max = 4096},
        LT_CLI_REFLECT_OPT(&reflect_s),
        LT_CLI_DIFFUSE_OPT(&diff_s),
        {"model", LT_OPT_CHOICE, &model_s, "V", "diffuse model the slices are baked for (default original)", .choices = LT_MODEL_CHOICES},
        {"out", LT_OPT_STRING, &out, "DIR", "the folder to write (created)", .shortname = 'o'},
        LT_CLI_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("tables bake", &c) != 0) return 2;
    if (!out) return lt_cli_error("tables bake", "-o DIR is required (the folder for the .ltset files)"), 2;
    char buf[512], *items[LT_PATH_COUNT + 1], err[1024];
    snprintf(buf, sizeof buf, "%s", paths_s);
    int np = lt_opts_split(buf, items, LT_PATH_COUNT + 1);
    lt_render_path paths[LT_PATH_COUNT + 1];
    for (int i = 0; i < np; i++) {
        int p = lt_render_path_parse(items[i]);
        if (p < 0 || !lt_render_path_is_si((lt_render_path)p))
            return lt_cli_error("tables bake", "--path %s: '%s' is not an si path (%s)", paths_s, items[i], lt_render_path_choices()), 2;
        paths[i] = (lt_render_path)p;
    }
    if (lt_session_mkdirs(out, err, sizeof err) != 0) return lt_cli_error("tables bake", "%s", err), 1;
    lt_session_opts so = {scene, env, 0, 0, segments, lt_cli_threads(&c), 0, lspec, NULL, lt_cli_reflect(reflect_s), 0, LT_COLOR_NONE, 1, NULL};
    lt_session *s = lt_session_open(&so, err, sizeof err);
    if (!s) return lt_cli_error("tables bake", "%s", err), 1;
    lt_session_set_diffuse(s, lt_cli_diffuse(diff_s));
    int ret = 0;
    for (int i = 0; i < np && ret == 0; i++) {
        lt_session_shade sh = {.path = paths[i], .lfmt = lfmt_s ? 1 + lt_lfmt_parse(lfmt_s) : 0,
                               .model = (lt_model_kind)lt_model_kind_parse(model_s)};
        uint64_t t0 = lt_clock_ns();
        if (lt_session_select(s, &sh, err, sizeof err) != 0) {
            lt_cli_error("tables bake", "%s: %s", lt_render_path_name(paths[i]), err);
            ret = 1;
            break;
        }
        double ms = lt_clock_ms_since(t0);
        lt_tables_key k;
        lt_session_tables_key(s, &sh, &k);
        lt_blobs bl;
        char file[4096];
        if (lt_tables_file(file, sizeof file, out, lt_render_path_name(paths[i])) != 0 ||
            lt_si_to_blobs(lt_session_si(s), &bl, err, sizeof err) != 0) {
            lt_cli_error("tables bake", "%s: %s", out, err);
            ret = 1;
            break;
        }
        if (lt_tables_write(file, &k, &bl, err, sizeof err) != 0) {
            lt_cli_error("tables bake", "%s", err);
            ret = 1;
        } else if (!c.quiet) {
            size_t bytes = 0;
            for (int j = 0; j < bl.n; j++) bytes += bl.b[j].bytes;
            printf("wrote %s: %d blobs, %zu bytes of tables (built in %.0f ms), materials %016llx, environment %016llx\n", file, bl.n,
                   bytes, ms, (unsigned long long)k.mat_hash, (unsigned long long)k.env_hash);
        }
        lt_blobs_free(&bl);
    }
    lt_session_close(s);
    return ret;
}
