/* cli/cmd_tables_plan.c: `lutra tables plan`: what a scene's materials require of the si tables
 * (render/si_plan.h), printed or as JSON. The lobes come from the si build itself (its D slices
 * under a tiny grey environment: which lobes a material has does not depend on the environment),
 * so the plan cannot disagree with what the path bakes. */
#include <stdio.h>
#include <string.h>

#include "cli/cmd_model.h"
#include "cli/common.h"
#include "io/json.h"
#include "io/env.h"
#include "io/scene.h"
#include "platform/mem.h"
#include "render/si_plan.h"

static const char *shape(char *buf, size_t n, int nd, const int *param, const int *res)
{
    size_t at = 0;
    buf[0] = 0;
    if (nd == 0) snprintf(buf, n, "-");
    for (int d = 0; d < nd && at < n; d++)
        at += (size_t)snprintf(buf + at, n - at, "%s%s[%d]", d ? " x " : "", lt_tab_param_name(param[d]), res[d]);
    return buf;
}

static const char *lobe_names(char *buf, size_t n, int lobes)
{
    snprintf(buf, n, "%s%s%s", lobes & LT_SI_LOBE_SS ? "ss " : "", lobes & LT_SI_LOBE_MS ? "ms " : "",
             lobes & LT_SI_LOBE_D ? "d" : "");
    size_t l = strlen(buf);
    if (l && buf[l - 1] == ' ') buf[l - 1] = 0;
    if (!buf[0]) snprintf(buf, n, "none");
    return buf;
}

static void print_text(const lt_si_plan *p, const lt_scene *sc, const int *lobes)
{
    char b1[96], b2[96], b3[96];
    printf("plan: scene %s (%d materials), path %s, mu %d nodes, D element %zu bytes, L_spec texel %zu bytes\n", sc->name,
           p->nmat, lt_render_path_name(p->path), p->mu_res, p->elem, p->texel);
    printf("materials (lobes as the si build finds them):\n");
    for (int m = 0; m < p->nmat; m++) {
        const lt_scene_material *sm = &sc->materials[m];
        printf("  %3d %-16s s %-6.4g g %-6.4g rho %-6.4g lobes %s\n", m, sm->name, (double)sm->s, (double)sm->g[0],
               (double)sm->rho[0], lobe_names(b1, sizeof b1, lobes[m]));
    }
    printf("lobes: single scattering %d, multiple scattering %d (s > 0), diffuse %d (rho > 0, g < 1) of %d materials%s%s\n",
           p->n_ss, p->n_ms, p->n_d, p->nmat, p->n_d ? "" : ": no diffuse lobe", p->n_ms ? "" : ": no multiple scattering");
    printf("conductor Fresnel (g > 0): %d materials%s\n", p->n_conductor,
           p->n_conductor ? "" : ": none, E_ss^F collapses to (mu, s, r) and F_avg to (r)");
    printf("D tables, general form (materials varying per pixel; full set vs this scene's):\n");
    printf("  %-10s %-5s %-34s %10s   %-34s %10s\n", "table", "lobe", "full shape", "bytes", "scene shape", "bytes");
    for (int q = 0; q < LT_TQ_COUNT; q++) {
        const lt_si_plan_tab *t = &p->tab[q];
        printf("  %-10s %-5s %-34s %10zu   %-34s %10zu\n", lt_tab_quantity_name(q), lobe_names(b2, sizeof b2, t->lobe),
               shape(b1, sizeof b1, t->nfull, t->param, t->res_full), t->bytes_full,
               t->needed ? shape(b3, sizeof b3, t->nscene, t->param_scene, t->res_scene) : "(not needed)", t->bytes_scene);
    }
    printf("  %-10s %-5s %-34s %10zu   %-34s %10zu\n", "sum", "", "", p->full_d, "", p->scene_d);
    printf("D tables, per material (%d slices = material x lobe x channel):\n", p->slices);
    printf("  2D (mu, s) where (r, g) is fixed per material:   %10zu bytes\n", p->d2_bytes);
    printf("  1D mu where s is fixed too (per draw here):      %10zu bytes  <- chosen; render/si.h already bakes these\n",
           p->d1_bytes);
    printf("environment: L_spec %d levels (texel %zu bytes):\n", p->levels, p->texel);
    for (int k = 0; k < p->levels; k++)
        printf("  level %2d  s %.4f  %4d^2  %9zu bytes  read by %d material%s%s\n", k, (double)p->s[k], p->size[k],
               (size_t)(p->size[k] + 2) * (size_t)(p->size[k] + 2) * p->texel, p->used[k] - (k == 0),
               p->used[k] - (k == 0) == 1 ? "" : "s", k == 0 ? " + the background" : p->used[k] ? "" : "  (not needed)");
    printf("  L_spec: all levels %zu bytes, the levels read %zu bytes%s\n", p->lspec_full, p->lspec_plan,
           p->n_mirror == p->nmat ? " (every material is a mirror: the mirror level only)" : "");
    if (p->dmaps > 0)
        printf("  L_ms, L_d (%d^2 maps, one per distinct kernel): two per material %zu bytes, the %d distinct kernels %zu bytes\n",
               p->dmap_n, p->dmap_full, p->dmaps, p->dmap_plan);
    else
        printf("  L_ms, L_d (SH9, 27 floats per lobe): both lobes of every material %zu bytes, the lobes present %zu bytes\n",
               p->sh_full, p->sh_plan);
    if (p->equi) printf("  the environment itself (mirror level and background): %zu bytes\n", p->equi);
    printf("total: full set %zu bytes; si bakes today %zu bytes; plan %zu bytes (%.1f%% of the full set, %.1f%% of today's)\n",
           p->total_full, p->total_si, p->total_plan, 100.0 * (double)p->total_plan / (double)p->total_full,
           100.0 * (double)p->total_plan / (double)p->total_si);
}

static void axes_json(lt_json *j, const char *key, int nd, const int *param, const int *res)
{
    lt_json_array(j, key);
    for (int d = 0; d < nd; d++) {
        lt_json_object(j, NULL);
        lt_json_str(j, "param", lt_tab_param_name(param[d]));
        lt_json_int(j, "res", res[d]);
        lt_json_end(j);
    }
    lt_json_end(j);
}

static int write_json(const lt_si_plan *p, const lt_scene *sc, const int *lobes, const char *out, char *err, size_t errn)
{
    lt_json j;
    lt_json_init(&j);
    lt_json_object(&j, NULL);
    lt_json_meta(&j, "lutra-tables-plan/1", &(lt_json_meta_info){.scene = sc->name, .scene_source = sc->source});
    lt_json_str(&j, "path", lt_render_path_name(p->path));
    lt_json_int(&j, "mu_res", p->mu_res);
    lt_json_int(&j, "materials", p->nmat);
    lt_json_object(&j, "lobes");
    lt_json_int(&j, "ss", p->n_ss);
    lt_json_int(&j, "ms", p->n_ms);
    lt_json_int(&j, "d", p->n_d);
    lt_json_int(&j, "conductor", p->n_conductor);
    lt_json_int(&j, "mirror", p->n_mirror);
    lt_json_end(&j);
    lt_json_array(&j, "material_lobes");
    for (int m = 0; m < p->nmat; m++) lt_json_int(&j, NULL, lobes[m]);
    lt_json_end(&j);
    lt_json_array(&j, "general_tables");
    for (int q = 0; q < LT_TQ_COUNT; q++) {
        const lt_si_plan_tab *t = &p->tab[q];
        lt_json_object(&j, NULL);
        lt_json_str(&j, "table", lt_tab_quantity_name(q));
        lt_json_bool(&j, "needed", t->needed);
        axes_json(&j, "full", t->nfull, t->param, t->res_full);
        axes_json(&j, "scene", t->nscene, t->param_scene, t->res_scene);
        lt_json_uint(&j, "bytes_full", t->bytes_full);
        lt_json_uint(&j, "bytes_scene", t->bytes_scene);
        lt_json_end(&j);
    }
    lt_json_end(&j);
    lt_json_int(&j, "slices", p->slices);
    lt_json_uint(&j, "d_general_full_bytes", p->full_d);
    lt_json_uint(&j, "d_general_scene_bytes", p->scene_d);
    lt_json_uint(&j, "d_2d_bytes", p->d2_bytes);
    lt_json_uint(&j, "d_1d_bytes", p->d1_bytes);
    lt_json_array(&j, "lspec_levels");
    for (int k = 0; k < p->levels; k++) {
        lt_json_object(&j, NULL);
        lt_json_num(&j, "s", (double)p->s[k]);
        lt_json_int(&j, "size", p->size[k]);
        lt_json_uint(&j, "bytes", (uint64_t)(p->size[k] + 2) * (uint64_t)(p->size[k] + 2) * p->texel);
        lt_json_int(&j, "materials", p->used[k] - (k == 0));
        lt_json_bool(&j, "needed", p->used[k] > 0);
        lt_json_end(&j);
    }
    lt_json_end(&j);
    lt_json_uint(&j, "lspec_full_bytes", p->lspec_full);
    lt_json_uint(&j, "lspec_plan_bytes", p->lspec_plan);
    lt_json_uint(&j, "sh_full_bytes", p->sh_full);
    lt_json_uint(&j, "sh_plan_bytes", p->sh_plan);
    lt_json_uint(&j, "diffuse_maps", (uint64_t)p->dmaps);
    lt_json_uint(&j, "equirect_bytes", p->equi);
    lt_json_uint(&j, "diffuse_map_full_bytes", p->dmap_full);
    lt_json_uint(&j, "diffuse_map_plan_bytes", p->dmap_plan);
    lt_json_uint(&j, "total_full_bytes", p->total_full);
    lt_json_uint(&j, "total_si_bytes", p->total_si);
    lt_json_uint(&j, "total_plan_bytes", p->total_plan);
    lt_json_end(&j);
    int rc = lt_json_write_file(&j, out, err, errn);
    lt_json_free(&j);
    return rc;
}

/* The lobes of every material, from the si build's own test (render/si_build.c) under a 16x8
 * grey environment with an 8x8 L_spec: cheap, and the lobes do not depend on the environment. */
static int find_lobes(const lt_material *mats, int n, lt_render_path path, int *lobes, int *maps, int *mapn, char *err, size_t errn)
{
    lt_image env;
    if (lt_image_alloc(&env, 16, 8) != 0) return snprintf(err, errn, "out of memory"), -1;
    for (int i = 0; i < 16 * 8 * 3; i++) env.rgb[i] = 1.0f;
    lt_si_tables t;
    lt_si_opts o = {path == LT_PATH_SI_FIXED ? LT_TAB_U16 : lt_render_path_dfmt(path), (lt_lfmt)-1, 8, 4, 0, NULL, 0, LT_SI_DIFFUSE_MAP, 0, LT_MODEL_DEFAULT};
    int rc = lt_si_build(&t, &env, mats, n, &o, err, errn);
    lt_image_free(&env);
    if (rc != 0) return -1;
    for (int m = 0; m < n; m++) lobes[m] = t.mat[m].lobes;
    *maps = t.diffuse == LT_SI_DIFFUSE_MAP ? t.ldiff_maps : 0;
    *mapn = t.ldiff_n;
    lt_si_free(&t);
    return 0;
}

int lt_cmd_tables_plan(int argc, char **argv)
{
    static const lt_verb_info v = {
        "tables plan", "[--scene S] [--path P] [--lspec-size N] [--json F|-]",
        "Works out from the scene's materials what its si tables need: the lobes (no diffuse where rho = 0\n"
        "everywhere, no conductor Fresnel where g = 0 everywhere), the D-table shapes (general 4D, 2D (mu, s) per\n"
        "material and channel, 1D mu slices per material: what the si paths bake), the L_spec levels the\n"
        "materials read (the mirror level only where s = 0) and the SH lobes, with bytes per table and the\n"
        "total against the full set. docs/render.md, \"The table plan\".",
        "lutra tables plan --scene bunny --path si-fixed"};
    const char *scene_s = "chart", *path_s = "si-u16", *json = NULL, *env_s = NULL;
    int segments = 0, lspec = 0;
    const lt_opt opts[] = {
        {"lspec-size", LT_OPT_INT, &lspec, "N", "L_spec level-0 size (default 256)", .min = 8, .max = 4096},
        {"scene", LT_OPT_STRING, &scene_s, "NAME|FILE", "chart (default), bunny, dragon, extremes, or a scene file", .dst2 = NULL},
        {"path", LT_OPT_CHOICE, &path_s, "P", "an si path (default si-u16)", .choices = lt_render_path_choices(), .dst2 = NULL},
        {"env", LT_OPT_STRING, &env_s, "FILE|studio", "environment (default: the scene's); the float paths keep it for the mirror level", .dst2 = NULL},
        {"json", LT_OPT_STRING, &json, "F|-", "write the plan as JSON to F (- for stdout) instead of the text", .dst2 = NULL},
        {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    lt_render_path path = (lt_render_path)lt_render_path_parse(path_s);
    if (!lt_render_path_is_si(path))
        return lt_cli_error("tables plan", "--path %s: not an si path (is and fis read the source environment, no tables)", path_s), 2;
    char err[512];
    lt_scene sc;
    lt_scene_opts so = {segments, NULL};
    if (lt_scene_load(scene_s, &so, &sc, err, sizeof err) != 0) return lt_cli_error("tables plan", "%s", err), 1;
    int n = sc.nmaterials, ret = 1;
    lt_material *mats = lt_calloc((size_t)(n > 0 ? n : 1), sizeof *mats);
    int *lobes = lt_calloc((size_t)(n > 0 ? n : 1), sizeof *lobes);
    lt_si_plan p;
    if (!mats || !lobes) {
        lt_cli_error("tables plan", "out of memory");
        goto done;
    }
    for (int i = 0; i < n; i++) {
        const lt_scene_material *m = &sc.materials[i];
        memcpy(mats[i].rho, m->rho, sizeof mats[i].rho);
        memcpy(mats[i].r, m->r, sizeof mats[i].r);
        memcpy(mats[i].g, m->g, sizeof mats[i].g);
        mats[i].s = m->s;
    }
    if (n < 1) {
        lt_cli_error("tables plan", "scene %s has no materials", sc.name);
        goto done;
    }
    int maps = 0, mapn = 0;
    if (find_lobes(mats, n, path, lobes, &maps, &mapn, err, sizeof err) != 0) {
        lt_cli_error("tables plan", "%s", err);
        goto done;
    }
    lt_si_plan_make(&p, path, mats, lobes, n, 0, lspec);
    if (maps > 0) lt_si_plan_diffuse_maps(&p, maps, mapn, path == LT_PATH_SI_FIXED ? 8 : p.texel);
    {
        lt_image env;
        lt_io_image_info info;
        if (lt_io_env_load(env_s ? env_s : sc.env, &env, &info, err, sizeof err) != 0) {
            lt_cli_error("tables plan", "%s", err);
            goto done;
        }
        lt_si_plan_equirect(&p, env.w, env.h);
        lt_image_free(&env);
    }
    if (json) {
        if (write_json(&p, &sc, lobes, json, err, sizeof err) != 0) {
            lt_cli_error("tables plan", "%s", err);
            goto done;
        }
    } else {
        print_text(&p, &sc, lobes);
    }
    ret = 0;
done:
    lt_free(mats);
    lt_free(lobes);
    lt_scene_free(&sc);
    return ret;
}
