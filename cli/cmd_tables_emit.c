/* cli/cmd_tables_emit.c: `lutra tables emit-c`: si-fixed's integer tables of a scene under an
 * environment (the very tables a si-fixed render builds: the session's si-u16 build through
 * lt_sifx_build) as C source, OUT.h and OUT.c: one const array per blob of
 * render/path_tables_io.h (64-byte aligned, with zero slack after each for the SIMD gathers)
 * and a blob list naming them. A program linking only liblutra.a renders with them:
 *
 *   lt_blobs b = {.n = PREFIX_NBLOBS}; memcpy(b.b, PREFIX_blobs, sizeof PREFIX_blobs);
 *   lt_sifx_view_blobs(&fx, &b, err, sizeof err);
 *   lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_FIXED, .sifx = &fx}, err, sizeof err);
 *
 * Only the L_spec levels some material reads (and level 0, the background's) are emitted (the
 * plan's environment terms, render/si_plan.h): lt_sifx_prune_levels.
 *
 * --path si-u16 (or any float si path) writes that path's tables instead, the blobs of
 * lt_si_to_blobs (the .ltset's), every level; the program reads them with lt_si_from_blobs and
 * lends them to lt_path_prepare (.path = the path, .si = &t). */
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "cli/session.h"
#include "cli/session_tables.h"
#include "io/atomic.h"
#include "platform/mem.h"

/* The C identifier of OUT's file name: "out/tables_chart" -> "tables_chart". */
static void ident_of(const char *out, char *id, size_t n)
{
    const char *b = strrchr(out, '/');
    b = b ? b + 1 : out;
    size_t k = 0;
    if (!isalpha((unsigned char)*b) && *b != '_' && k + 1 < n) id[k++] = '_';
    for (; *b && k + 1 < n; b++) id[k++] = isalnum((unsigned char)*b) ? *b : '_';
    id[k] = 0;
}

static int write_c(const char *file, const char *hname, const char *id, const lt_blobs *bl, const char *about, char *err, size_t errn)
{
    lt_io_atomic a;
    if (lt_io_atomic_open(&a, file, err, errn) != 0) return -1;
    FILE *f = a.f;
    fprintf(f, "/* %s: emitted by `lutra tables emit-c` (%s); do not edit.\n%s */\n#include \"%s\"\n\n", file,
            lt_tables_code_version(), about, hname);
    for (int i = 0; i < bl->n; i++) {
        const lt_blob *b = &bl->b[i];
        const int u16 = b->type == LT_BLOB_U16;
        const size_t slack = u16 ? 32 : 16; /* 64 bytes of zeros: a gather may read past the last element */
        fprintf(f, "/* %s: %s [%u][%u] */\nstatic const _Alignas(64) %s %s_b%d[%zu] = {", b->name, lt_blob_type_name(b->type),
                b->dims[0], b->dims[1], u16 ? "uint16_t" : "uint32_t", id, i, (size_t)b->count + slack);
        for (uint32_t j = 0; j < b->count; j++) {
            if (j % 12 == 0) fputs("\n   ", f);
            if (u16) {
                uint16_t v;
                memcpy(&v, (const unsigned char *)b->data + 2 * (size_t)j, 2);
                fprintf(f, " 0x%04x,", v);
            } else {
                uint32_t v;
                memcpy(&v, (const unsigned char *)b->data + 4 * (size_t)j, 4);
                fprintf(f, " 0x%08x,", v);
            }
        }
        fputs("\n};\n", f);
    }
    fprintf(f, "\nconst lt_blob %s_blobs[%d] = {\n", id, bl->n);
    static const char *const tn[] = {"LT_BLOB_U32", "LT_BLOB_I32", "LT_BLOB_F32", "LT_BLOB_U16"};
    for (int i = 0; i < bl->n; i++) {
        const lt_blob *b = &bl->b[i];
        fprintf(f, "    {\"%s\", %s, %uu, {%uu, %uu}, %s_b%d, %zu, NULL},\n", b->name, tn[b->type], b->count, b->dims[0], b->dims[1], id, i,
                b->bytes);
    }
    fputs("};\n", f);
    return lt_io_atomic_commit(&a, err, errn);
}

static int write_h(const char *file, const char *id, int n, const char *about, int fixed, char *err, size_t errn)
{
    char up[256];
    size_t k = 0;
    for (; id[k] && k + 1 < sizeof up; k++) up[k] = (char)toupper((unsigned char)id[k]);
    up[k] = 0;
    lt_io_atomic a;
    if (lt_io_atomic_open(&a, file, err, errn) != 0) return -1;
    fprintf(a.f,
            "/* %s: emitted by `lutra tables emit-c` (%s); do not edit.\n%s\n"
            " * The %s tables as blobs (docs/tables-format.md, \"%s\"): copy\n"
            " * %s_blobs into an lt_blobs and call %s (render/path_tables_io.h). */\n"
            "#ifndef %s_H\n#define %s_H\n\n#include <stdint.h>\n\n#include \"render/path_tables_io.h\"\n\n"
            "#define %s_NBLOBS %d\nextern const lt_blob %s_blobs[%s_NBLOBS];\n\n#endif\n",
            file, lt_tables_code_version(), about, fixed ? "si-fixed" : "float si", fixed ? "si-fixed's integer blobs" : "The float si blobs",
            id, fixed ? "lt_sifx_view_blobs" : "lt_si_from_blobs", up, up, up, n, id, up);
    return lt_io_atomic_commit(&a, err, errn);
}

int lt_cmd_tables_emit(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables emit-c", "[--scene S] [--env E] [--path P] [--lspec-size N] [--reflect D] -o OUT",
        "Writes si-fixed's integer tables of the scene under the environment (the tables a si-fixed\n"
        "render builds, with only the L_spec levels the materials read) as OUT.h and OUT.c: const\n"
        "arrays and a blob list a program linking only liblutra.a renders from (docs/tables-format.md).\n"
        "--path si-u16 (or another float si path) writes that path's tables instead (every level).",
        "lutra tables emit-c --scene chart -o out/tables_chart"};
    const char *scene = "chart", *env = NULL, *out = NULL, *reflect_s = "taps", *path_s = "si-fixed";
    int lspec = 0, segments = 0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {
        {"scene", LT_OPT_STRING, &scene, "NAME|FILE", "chart (default), bunny, dragon, extremes, or a scene file", .dst2 = NULL},
        {"env", LT_OPT_STRING, &env, "FILE|studio", "environment (default: the scene's)", .dst2 = NULL},
        {"path", LT_OPT_STRING, &path_s, "P", "si-fixed (default) or a float si path: si-f32|si-f16|si-u16|si-u8", .dst2 = NULL},
        {"lspec-size", LT_OPT_INT, &lspec, "N", "L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        {"segments", LT_OPT_INT, &segments, "N", "chart/extremes sphere segments (default 32)", .min = 4, .max = 4096},
        LT_CLI_REFLECT_OPT(&reflect_s),
        {"out", LT_OPT_STRING, &out, "OUT", "writes OUT.h and OUT.c", .shortname = 'o'},
        LT_CLI_COMMON_OPTS(&c),
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("tables emit-c", &c) != 0) return 2;
    if (!out) return lt_cli_error("tables emit-c", "-o OUT is required (writes OUT.h and OUT.c)"), 2;
    const int path = lt_render_path_parse(path_s);
    if (path < 0 || !lt_render_path_is_si((lt_render_path)path))
        return lt_cli_error("tables emit-c", "--path %s: emit-c writes an si path's tables (si-fixed, si-f32, si-f16, si-u16 or si-u8)", path_s), 2;
    const int fixed = path == LT_PATH_SI_FIXED;
    char id[128], hfile[4096], cfile[4096], err[1024], about[4096];
    ident_of(out, id, sizeof id);
    if (snprintf(hfile, sizeof hfile, "%s.h", out) >= (int)sizeof hfile || snprintf(cfile, sizeof cfile, "%s.c", out) >= (int)sizeof cfile)
        return lt_cli_error("tables emit-c", "-o %s: too long", out), 2;
    const char *hbase = strrchr(hfile, '/');
    hbase = hbase ? hbase + 1 : hfile;
    lt_session_opts so = {scene, env, 0, 0, segments, lt_cli_threads(&c), 0, lspec, NULL, lt_cli_reflect(reflect_s), 0, LT_COLOR_NONE, 1, NULL};
    lt_session *s = lt_session_open(&so, err, sizeof err);
    if (!s) return lt_cli_error("tables emit-c", "%s", err), 1;
    int ret = 1;
    lt_sifx_tables fx, pr;
    lt_blobs bl;
    memset(&fx, 0, sizeof fx);
    memset(&pr, 0, sizeof pr);
    memset(&bl, 0, sizeof bl);
    lt_session_shade sh = {.path = (lt_render_path)path};
    if (lt_session_select(s, &sh, err, sizeof err) != 0 ||
        (fixed ? lt_sifx_build(&fx, lt_session_si(s), err, sizeof err) != 0 || lt_sifx_prune_levels(&pr, &fx, err, sizeof err) != 0 ||
                     lt_sifx_to_blobs(&pr, &bl, err, sizeof err) != 0
               : lt_si_to_blobs(lt_session_si(s), &bl, err, sizeof err) != 0)) {
        lt_cli_error("tables emit-c", "%s", err);
        goto done;
    }
    lt_tables_key k;
    lt_session_tables_key(s, &sh, &k);
    snprintf(about, sizeof about,
             " * scene %s (%s), environment %s, L_spec size %d, reflect %s: material hash %016llx, environment hash %016llx.\n"
             " * %zu bytes: D slices %zu, RGBM16 L_spec %zu (%d of %d levels), SH %zu.",
             lt_session_scene(s)->name, lt_session_scene(s)->source, lt_session_env_spec(s), k.lspec_size, lt_tables_reflect_name(k.reflect),
             (unsigned long long)k.mat_hash, (unsigned long long)k.env_hash, lt_sifx_bytes(&pr), pr.d_bytes, pr.env_bytes, pr.levels,
             fx.levels, pr.sh_bytes);
    if (!fixed) {
        const lt_si_tables *t = lt_session_si(s);
        snprintf(about, sizeof about,
                 " * scene %s (%s), environment %s, path %s, L_spec size %d, reflect %s: material hash %016llx, environment hash %016llx.\n"
                 " * %zu bytes: D slices %zu, L_spec %zu (%d levels), its equirect source %zu, L_ms/L_d maps %zu, SH %zu.",
                 lt_session_scene(s)->name, lt_session_scene(s)->source, lt_session_env_spec(s), lt_render_path_name((lt_render_path)path),
                 k.lspec_size, lt_tables_reflect_name(k.reflect), (unsigned long long)k.mat_hash, (unsigned long long)k.env_hash,
                 lt_si_bytes(t), t->d_bytes, t->lspec.bytes, t->lspec.levels, t->lspec.equi_bytes, t->ldiff.bytes, t->sh_bytes);
    }
    if (write_c(cfile, hbase, id, &bl, about, err, sizeof err) != 0 || write_h(hfile, id, bl.n, about, fixed, err, sizeof err) != 0) {
        lt_cli_error("tables emit-c", "%s", err);
        goto done;
    }
    if (!c.quiet && !fixed)
        printf("wrote %s and %s: %d blobs, %zu bytes of %s tables (every level)\n", hfile, cfile, bl.n, lt_si_bytes(lt_session_si(s)),
               lt_render_path_name((lt_render_path)path));
    else if (!c.quiet)
        printf("wrote %s and %s: %d blobs, %zu bytes of tables (D %zu, L_spec %zu in %d of %d levels, SH %zu; all levels: %zu)\n", hfile,
               cfile, bl.n, lt_sifx_bytes(&pr), pr.d_bytes, pr.env_bytes, pr.levels, fx.levels, pr.sh_bytes, lt_sifx_bytes(&fx));
    ret = 0;
done:
    lt_blobs_free(&bl);
    lt_sifx_free(&pr);
    lt_sifx_free(&fx);
    lt_session_close(s);
    return ret;
}
