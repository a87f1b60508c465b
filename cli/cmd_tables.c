/* cli/cmd_tables.c: `lutra tables build|info|dump|error|fg|plan|bake|emit-c` (error and fg have their own files). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "platform/mem.h"
#include "shading/model.h"
#include "tables/lut_file.h"

int lt_cmd_tables(int argc, char **argv)
{
    static const lt_subverb subs[] = {
        {"build", lt_cmd_tables_build, "bake the directional-albedo tables into table files"},
        {"info", lt_cmd_tables_info, "describe a table file (axes, sample positions, format, checksums, range)"},
        {"dump", lt_cmd_tables_dump, "print a table (a file, or baked on the fly) as CSV"},
        {"error", lt_cmd_tables_error, "measure table error per table x format x resolution against double quadrature"},
        {"fg", lt_cmd_tables_fg, "compute f(g) of the paper's diffuse reduction, check 1-g <= f(g), plot figure 2"},
        {"fbound", lt_cmd_tables_fbound, "compute the bound variant's f(r, g) table and check the compiled-in one"},
        {"bake", lt_cmd_tables_bake, "bake a scene's si tables into DIR/<path>.ltset for render --tables DIR"},
        {"emit-c", lt_cmd_tables_emit, "write si-fixed's integer tables of a scene as C arrays + header for firmware"},
        {"plan", lt_cmd_tables_plan, "what the scene's materials need of the si tables: lobes, shapes, L_spec levels, bytes vs the full set"},
        {0, 0, 0}};
    return lt_cli_subverbs("tables", subs, argc, argv);
}

/* Parses "E,Ess" or "all" into a mask of quantities. */
static int parse_only(const char *verb, const char *s, int *mask)
{
    *mask = 0;
    if (!s || strcmp(s, "all") == 0) {
        *mask = (1 << LT_TQ_COUNT) - 1;
        return 0;
    }
    char buf[256], *items[16];
    snprintf(buf, sizeof buf, "%s", s);
    int n = lt_opts_split(buf, items, 16);
    for (int i = 0; i < n; i++) {
        int q = lt_tab_quantity_parse(items[i]);
        if (q < 0) {
            lt_cli_error(verb, "bad value '%s' for --only: unknown table '%s' (E, Eavg, Favg, Ess, D0, Espec0avg or all)", s, items[i]);
            return -1;
        }
        *mask |= 1 << q;
    }
    return 0;
}

static int parse_formats(const char *verb, const char *s, int *mask)
{
    *mask = 0;
    if (!s) {
        *mask = 1 << LT_TAB_F32;
        return 0;
    }
    if (strcmp(s, "all") == 0) {
        *mask = (1 << LT_TAB_FORMATS) - 1;
        return 0;
    }
    char buf[256], *items[16];
    snprintf(buf, sizeof buf, "%s", s);
    int n = lt_opts_split(buf, items, 16);
    for (int i = 0; i < n; i++) {
        int f = lt_tab_format_parse(items[i]);
        if (f < 0) {
            lt_cli_error(verb, "bad value '%s' for --format: unknown format '%s' (f32, f16, u16, u8 or all)", s, items[i]);
            return -1;
        }
        *mask |= 1 << f;
    }
    return 0;
}

/* The spec of quantity q with the fixed parameters in fmask removed from its axes. Returns 0, or
 * 1 when every parameter would be fixed (a single value: no table). */
static int make_spec(lt_tab_spec *sp, int q, lt_tab_format f, const int res[4], const float fixed[4], int fmask, int remap)
{
    lt_tab_spec full;
    lt_tab_spec_full(&full, q, f, res);
    *sp = full;
    sp->ndims = 0;
    for (int d = 0; d < full.ndims; d++)
        if (!(fmask & (1 << full.axis[d].param))) sp->axis[sp->ndims++] = full.axis[d];
    for (int p = 0; p < 4; p++) sp->fixed[p] = fixed[p];
    sp->remap = remap;
    return sp->ndims == 0;
}

int lt_cmd_tables_build(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables build", "[--res RES] [--format F,...] [--only T,...] [--fixed r=R,g=G] [--remap] -o DIR",
        "Bakes the directional-albedo tables (E, Eavg, Favg, Ess, D0, Espec0avg) in double and\n"
        "writes one table file per table and format: DIR/<table>.<format>.lut. --fixed bakes\n"
        "slices for a scene whose materials fix some parameters (e.g. --fixed r=0.04,g=0 gives a\n"
        "2D (mu, s) Ess instead of the 4D one). Parameterisation: docs/model.md.",
        "lutra tables build --format f32,u16 -o tables-out"};
    const char *res_s = NULL, *fmt_s = NULL, *only_s = NULL, *fixed_s = NULL, *out = NULL;
    int remap = 0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"res", LT_OPT_STRING, &res_s, "RES", "N, MUxS or mu=32,s=32,r=16,g=16 (default: DESIGN.md section 2)", .dst2 = NULL},
                           {"format", LT_OPT_STRING, &fmt_s, "F,...", "f32|f16|u16|u8|all (default f32)", .dst2 = NULL},
                           {"only", LT_OPT_STRING, &only_s, "T,...", "tables to bake (default all)", .dst2 = NULL},
                           {"fixed", LT_OPT_STRING, &fixed_s, "P=V,...", "bake slices at these fixed parameter values", .dst2 = NULL},
                           {"remap", LT_OPT_FLAG, &remap, NULL, "store unorm codes over each table's own [min, max]", .dst2 = NULL},
                           {"out", LT_OPT_STRING, &out, "DIR", "output folder (created)", .shortname = 'o'},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("tables build", &c) != 0) return 2;
    if (!out) {
        lt_cli_error("tables build", "-o DIR is required; see 'lutra tables build --help'");
        return 2;
    }
    int res[4], qmask, fmask, pmask;
    float fixed[4];
    if (lt_model_parse_res("tables build", res_s, res) || parse_formats("tables build", fmt_s, &fmask) ||
        parse_only("tables build", only_s, &qmask) || lt_model_parse_fixed("tables build", fixed_s, fixed, &pmask))
        return 2;
    if (lt_model_mkdir("tables build", out) != 0) return 1;
    lt_pool *pool = lt_pool_create(lt_cli_threads(&c));
    if (!pool) return lt_cli_error("tables build", "cannot start threads"), 1;
    size_t total = 0;
    int status = 0;
    for (int q = 0; q < LT_TQ_COUNT && !status; q++) {
        if (!(qmask & (1 << q))) continue;
        lt_tab_spec sp;
        if (make_spec(&sp, q, LT_TAB_F32, res, fixed, pmask, remap)) {
            if (!c.quiet) printf("%-10s skipped: every parameter is fixed\n", lt_tab_quantity_name(q));
            continue;
        }
        char err[600];
        double *vals = lt_model_bake_values("tables build", &sp, pool);
        if (!vals) {
            status = 1;
            break;
        }
        for (int f = 0; f < LT_TAB_FORMATS; f++) {
            if (!(fmask & (1 << f))) continue;
            lt_tab t;
            if (lt_tab_alloc(&t, q, (lt_tab_format)f, sp.ndims, sp.axis) != 0) {
                lt_cli_error("tables build", "%s: cannot allocate", lt_tab_quantity_name(q));
                status = 1;
                break;
            }
            for (int p = 0; p < 4; p++) t.fixed[p] = (pmask & (1 << p)) ? fixed[p] : 0.0f;
            lt_tab_store(&t, vals, remap);
            char path[4096];
            snprintf(path, sizeof path, "%s/%s.%s.lut", out, lt_tab_quantity_name(q), lt_tab_format_name((lt_tab_format)f));
            if (lt_tab_write(path, &t, err, sizeof err) != 0) {
                lt_cli_error("tables build", "%s", err);
                status = 1;
            } else if (!c.quiet) {
                printf("%-10s %-4s", lt_tab_quantity_name(q), lt_tab_format_name((lt_tab_format)f));
                for (int d = 0; d < t.ndims; d++) printf("%s%s %d", d ? " x " : " ", lt_tab_param_name(t.axis[d].param), t.axis[d].res);
                printf("  %zu bytes  %s\n", t.bytes, path);
            }
            total += t.bytes;
            lt_tab_free(&t);
        }
        lt_free(vals);
    }
    if (!status && !c.quiet) printf("total %zu bytes of table data\n", total);
    lt_pool_destroy(pool);
    return status;
}

int lt_cmd_tables_info(int argc, char **argv)
{
    static const lt_verb_info v = {"tables info", "FILE", "Describes a table file: quantity, format, axes and exact sample positions, fixed\n"
                                                          "parameters, range remap, bytes, checksums and the stored value range.",
                                   "lutra tables info tables-out/E.f32.lut"};
    const lt_opt opts[] = {{0}};
    lt_positional pos;
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (pos.count != 1) return lt_cli_error("tables info", "expected one table file; see 'lutra tables info --help'"), 2;
    lt_tab t;
    char err[600];
    if (lt_tab_read(pos.args[0], &t, err, sizeof err) != 0) return lt_cli_error("tables info", "%s", err), 1;
    printf("file:       %s\n", pos.args[0]);
    printf("table:      %s\n", lt_tab_quantity_name(t.quantity));
    printf("format:     %s (%zu bytes per value)\n", lt_tab_format_name(t.format), lt_tab_format_size(t.format));
    printf("dims:       %d\n", t.ndims);
    for (int d = 0; d < t.ndims; d++) {
        const lt_tab_axis *a = &t.axis[d];
        if (a->map == LT_MAP_SQUARE_HI)
            printf("axis %d:     %-2s %4d samples, square-hi: x_i = %g - %g * (1 - i/(n-1))^2, i = 0..%d\n", d, lt_tab_param_name(a->param),
                   a->res, (double)a->hi, (double)a->hi - a->lo, a->res - 1);
        else
            printf("axis %d:     %-2s %4d samples, %s: x_i = %g + %g * %s, i = 0..%d\n", d, lt_tab_param_name(a->param), a->res,
                   a->map == LT_MAP_SQUARE ? "square" : "linear", (double)a->lo, (double)a->hi - a->lo,
                   a->map == LT_MAP_SQUARE ? "(i/(n-1))^2" : "i/(n-1)", a->res - 1);
    }
    int pset[4], np = lt_tab_quantity_params(t.quantity, pset);
    for (int i = 0; i < np; i++) {
        int on = 0;
        for (int d = 0; d < t.ndims; d++) on |= t.axis[d].param == pset[i];
        if (!on) printf("fixed:      %s = %g\n", lt_tab_param_name(pset[i]), (double)t.fixed[pset[i]]);
    }
    printf("decode:     value = %g + %g * %s\n", (double)t.offset, (double)t.scale,
           t.format == LT_TAB_U16 ? "q/65535" : t.format == LT_TAB_U8 ? "q/255" : "q");
    printf("lsb:        %.3g\n", lt_tab_lsb(&t));
    float lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < t.count; i++) {
        float x = lt_tab_get(&t, i);
        if (x < lo) lo = x;
        if (x > hi) hi = x;
    }
    printf("values:     %zu in [%.6g, %.6g]\n", t.count, (double)lo, (double)hi);
    printf("bytes:      %zu data + %d header\n", t.bytes, LT_TAB_HEADER_SIZE);
    void *buf;
    size_t len;
    if (lt_tab_encode(&t, &buf, &len, err, sizeof err) == 0) {
        const unsigned char *b = buf;
        unsigned dc = (unsigned)b[160] | (unsigned)b[161] << 8 | (unsigned)b[162] << 16 | (unsigned)b[163] << 24;
        unsigned hc = (unsigned)b[164] | (unsigned)b[165] << 8 | (unsigned)b[166] << 16 | (unsigned)b[167] << 24;
        printf("checksum:   crc32 data %08x, header %08x (both verified on read)\n", dc, hc);
        printf("encoding:   little-endian, file version %d, model version %d, r clamp %g\n", LT_TAB_FILE_VERSION,
               LT_TAB_MODEL_VERSION, (double)(float)LT_R_MAX);
        lt_free(buf);
    }
    lt_tab_free(&t);
    return 0;
}

int lt_cmd_tables_dump(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables dump", "NAME|FILE [--csv] [--res RES] [--format F] [--fixed P=V,...] [-o FILE]",
        "Prints a table as CSV: one row per sample, the axis parameters then the value. NAME is a\n"
        "table (E, Eavg, Favg, Ess, D0, Espec0avg), baked now at --res in --format; a path to a\n"
        ".lut file is read instead.",
        "lutra tables dump E --csv --res 8"};
    const char *res_s = NULL, *fmt_s = "f32", *fixed_s = NULL, *out = "-";
    int csv = 0;
    lt_cli_common c = {0};
    const lt_opt opts[] = {{"csv", LT_OPT_FLAG, &csv, NULL, "CSV output (the only format; accepted for clarity)", .dst2 = NULL},
                           {"res", LT_OPT_STRING, &res_s, "RES", "N, MUxS or mu=32,s=32,r=16,g=16", .dst2 = NULL},
                           {"format", LT_OPT_CHOICE, &fmt_s, "F", "f32|f16|u16|u8 (default f32)", .choices = "f32|f16|u16|u8"},
                           {"fixed", LT_OPT_STRING, &fixed_s, "P=V,...", "bake a slice at these fixed parameter values", .dst2 = NULL},
                           {"out", LT_OPT_STRING, &out, "FILE", "write to FILE (default stdout)", .shortname = 'o'},
                           LT_MODEL_COMMON_OPTS(&c),
                           {0}};
    lt_positional pos;
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (lt_cli_apply_common("tables dump", &c) != 0) return 2;
    if (pos.count != 1) return lt_cli_error("tables dump", "expected one table name or file; see 'lutra tables dump --help'"), 2;
    lt_tab t;
    char err[600];
    int q = lt_tab_quantity_parse(pos.args[0]);
    if (q < 0) {
        if (!strstr(pos.args[0], ".lut") && !strchr(pos.args[0], '/'))
            return lt_cli_error("tables dump", "unknown table '%s': expected E, Eavg, Favg, Ess, D0, Espec0avg or a .lut file", pos.args[0]), 2;
        if (lt_tab_read(pos.args[0], &t, err, sizeof err) != 0) return lt_cli_error("tables dump", "%s", err), 1;
    } else {
        int res[4], pmask;
        float fixed[4];
        if (lt_model_parse_res("tables dump", res_s, res) || lt_model_parse_fixed("tables dump", fixed_s, fixed, &pmask)) return 2;
        lt_tab_spec sp;
        if (make_spec(&sp, q, (lt_tab_format)lt_tab_format_parse(fmt_s), res, fixed, pmask, 0))
            return lt_cli_error("tables dump", "--fixed fixes every parameter of %s: nothing to tabulate", pos.args[0]), 2;
        lt_pool *pool = lt_pool_create(lt_cli_threads(&c));
        if (!pool) return lt_cli_error("tables dump", "cannot start threads"), 1;
        rc = lt_tab_bake(&t, &sp, 1, pool, err, sizeof err);
        lt_pool_destroy(pool);
        if (rc) return lt_cli_error("tables dump", "baking failed: %s", err), 1;
    }
    lt_text o = {0};
    for (int d = 0; d < t.ndims; d++) lt_text_printf(&o, "%s,", lt_tab_param_name(t.axis[d].param));
    lt_text_printf(&o, "%s\n", lt_tab_quantity_name(t.quantity));
    for (size_t i = 0; i < t.count; i++) {
        size_t rest = i;
        for (int d = 0; d < t.ndims; d++) {
            int k = (int)(rest % (size_t)t.axis[d].res);
            rest /= (size_t)t.axis[d].res;
            lt_text_printf(&o, "%.9g,", lt_tab_node(&t.axis[d], k));
        }
        lt_text_printf(&o, "%.9g\n", (double)lt_tab_get(&t, i));
    }
    lt_tab_free(&t);
    if (lt_text_write("tables dump", &o, out) != 0) return 1;
    if (strcmp(out, "-") != 0) printf("wrote %s\n", out);
    return 0;
}
