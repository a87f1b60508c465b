/* bench/cross_render.c: a core-only renderer for the low-end targets (scripts/cross-render.sh).
 * Links only liblutra.a (no OpenEXR): the chart from render/chart_scene.h under the procedural
 * studio environment. Renders si-fixed on every SIMD backend available (they must agree bit for
 * bit) and si-u16, and prints checksums (FNV-1a of the float RGBA bytes), statistics and memory:
 *
 *   cross_render [--size WxH] [--env-size WxH] [--lspec N] [--samples N] [--write-u16 FILE]
 *                [--compare-u16 FILE] [--path P] [--save-tables FILE] [--load-tables FILE]
 *
 * --write-u16 stores the si-u16 image (raw little-endian float RGBA); --compare-u16 reads such a
 * file (from the x86-64 run) and prints the difference. --path renders only P once (for
 * instruction counts, bench/qemu-insn.sh), with P's own tables: --save-tables / --load-tables
 * then store / replace those (so a target may bake small and shade x86-64's tables). --save-tables writes the si-u16 tables this run built; --load-tables
 * shades si-fixed (every backend) from such a file too and prints its checksum: the per-pixel
 * determinism independent of the float table build. Memory figures are platform/mem.h's accounting (lt_mem_get_stats).
 * "part" lines give one checksum per table the si tables come from (studio image, pyramid
 * levels, SH9, L_spec levels, each material's D slices and constants), so a target whose own
 * table build differs from x86-64's shows where (scripts/cross-render.sh diffs them). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "render/frame.h"
#include "render/metrics.h"
#include "render/si_fixed.h"
#include "render/chart_scene.h"
#include "tables/env_image.h"
#include "tables/env_mip.h"
#include "tables/env_studio.h"
#include "tables/sh_env.h"

static uint64_t fnv1a(const void *p, size_t n)
{
    const unsigned char *b = p;
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* The si-u16 tables as raw bytes (every field 4 bytes wide, the same layout on every target), so
 * a target can shade the very tables x86-64 built (the way a small device would ship them). */
static void put32(FILE *f, uint32_t v) { fwrite(&v, 4, 1, f); }
static uint32_t get32(FILE *f)
{
    uint32_t v = 0;
    if (fread(&v, 4, 1, f) != 1) v = 0xffffffffu;
    return v;
}
static int tables_save(const lt_si_tables *t, const char *path)
{
    FILE *f = fopen(path, "wb");
    if (!f) return -1;
    put32(f, 0x53494658u);
    put32(f, (uint32_t)t->nmat), put32(f, (uint32_t)t->mu_res), put32(f, (uint32_t)t->dfmt), put32(f, (uint32_t)t->lobes);
    put32(f, (uint32_t)t->d_bytes);
    fwrite(t->mat, sizeof *t->mat, (size_t)t->nmat, f);
    fwrite(t->d, 1, t->d_bytes, f);
    const lt_si_lmap *l = &t->lspec;
    put32(f, (uint32_t)l->fmt), put32(f, (uint32_t)l->levels), put32(f, (uint32_t)l->bytes);
    fwrite(l->off, 4, LT_LMAP_MAX_LEVELS, f), fwrite(l->n, 4, LT_LMAP_MAX_LEVELS, f), fwrite(l->s, 4, LT_LMAP_MAX_LEVELS, f);
    fwrite(l->data, 1, l->bytes, f);
    return fclose(f) == 0 ? 0 : -1;
}
static int tables_load(lt_si_tables *t, const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    int ok = get32(f) == 0x53494658u && (int)get32(f) == t->nmat && (int)get32(f) == t->mu_res &&
             get32(f) == (uint32_t)t->dfmt;
    t->lobes = (int)get32(f);
    size_t db = get32(f);
    ok = ok && fread(t->mat, sizeof *t->mat, (size_t)t->nmat, f) == (size_t)t->nmat;
    void *d = ok ? lt_malloc_aligned(db + 64, 64) : NULL;
    ok = ok && d && fread(d, 1, db, f) == db;
    lt_si_lmap *l = &t->lspec;
    uint32_t fmt = get32(f), lv = get32(f), lb = get32(f);
    ok = ok && lv <= LT_LMAP_MAX_LEVELS && fread(l->off, 4, LT_LMAP_MAX_LEVELS, f) == LT_LMAP_MAX_LEVELS &&
         fread(l->n, 4, LT_LMAP_MAX_LEVELS, f) == LT_LMAP_MAX_LEVELS && fread(l->s, 4, LT_LMAP_MAX_LEVELS, f) == LT_LMAP_MAX_LEVELS;
    void *ld = ok ? lt_malloc_aligned((size_t)lb + 64, 64) : NULL;
    ok = ok && ld && fread(ld, 1, lb, f) == lb;
    fclose(f);
    if (!ok) {
        if (d) lt_free_aligned(d);
        if (ld) lt_free_aligned(ld);
        return -1;
    }
    memset((char *)d + db, 0, 64);
    memset((char *)ld + lb, 0, 64);
    lt_free_aligned(t->d);
    t->d = d;
    t->d_bytes = db;
    lt_free_aligned(l->data);
    l->data = ld;
    l->bytes = lb;
    l->fmt = (lt_lfmt)fmt;
    l->levels = (int)lv;
    t->build_ms += 1.0; /* a different build for the frame's si-fixed cache */
    return 0;
}

/* One checksum per intermediate the si tables come from (studio image, each pyramid level, the
 * SH9, each L_spec level, each material's D slices and constants): when a target's own table
 * build differs from x86-64's, these lines say where it starts (diff them against x86-64's). */
static void print_parts(const lt_image *env, const lt_si_tables *si)
{
    printf("part env-studio fnv1a %016llx\n", (unsigned long long)fnv1a(env->rgb, (size_t)env->w * env->h * 3 * sizeof(float)));
    lt_env_pyramid pyr;
    if (lt_env_pyramid_build(&pyr, env) == 0) {
        for (int k = 0; k < pyr.levels; k++)
            printf("part env-mip%d fnv1a %016llx\n", k,
                   (unsigned long long)fnv1a(pyr.lv[k].rgb, (size_t)pyr.lv[k].w * pyr.lv[k].h * 3 * sizeof(float)));
        lt_env_pyramid_free(&pyr);
    }
    lt_sh9 sh;
    lt_sh9_project(env, &sh);
    printf("part sh9 fnv1a %016llx\n", (unsigned long long)fnv1a(sh.c, sizeof sh.c));
    const lt_si_lmap *l = &si->lspec;
    size_t tb = l->fmt == LT_LFMT_F32 ? 12 : l->fmt == LT_LFMT_F16 ? 8 : 4;
    for (int k = 0; k < l->levels; k++)
        printf("part lspec%d fnv1a %016llx\n", k,
               (unsigned long long)fnv1a((const char *)l->data + (size_t)l->off[k] * tb, (size_t)(l->n[k] + 2) * (size_t)(l->n[k] + 2) * tb));
    for (int m = 0; m < si->nmat; m++) {
        const lt_si_mat *mm = &si->mat[m];
        size_t end = m + 1 < si->nmat ? (size_t)si->mat[m + 1].dbase : si->d_bytes / 4;
        printf("part mat%d d fnv1a %016llx sh %016llx dec %016llx %016llx\n", m,
               (unsigned long long)fnv1a((const uint32_t *)si->d + mm->dbase, (end - (size_t)mm->dbase) * 4),
               (unsigned long long)fnv1a(mm->sh, sizeof mm->sh), (unsigned long long)fnv1a(mm->doff, sizeof mm->doff),
               (unsigned long long)fnv1a(mm->dscale, sizeof mm->dscale));
    }
}

static int render(lt_frame *fr, const lt_chart_scene *ch, const lt_si_tables *si, lt_render_path p)
{
    char err[256];
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = p, .si = si}, err, sizeof err);
    int rc = sh ? lt_frame_render(fr, &ch->scene, sh, NULL, err, sizeof err) : -1;
    lt_path_release(sh);
    if (rc != 0) {
        fprintf(stderr, "render %s: %s\n", lt_render_path_name(p), err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    int w = 320, h = 180, ew = 256, eh = 128, lspec = 64, samples = 32, segments = 32;
    const char *write_u16 = NULL, *cmp_u16 = NULL, *only = NULL, *save_t = NULL, *load_t = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--size") && i + 1 < argc) sscanf(argv[++i], "%dx%d", &w, &h);
        else if (!strcmp(argv[i], "--env-size") && i + 1 < argc) sscanf(argv[++i], "%dx%d", &ew, &eh);
        else if (!strcmp(argv[i], "--lspec") && i + 1 < argc) lspec = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--samples") && i + 1 < argc) samples = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--segments") && i + 1 < argc) segments = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--write-u16") && i + 1 < argc) write_u16 = argv[++i];
        else if (!strcmp(argv[i], "--compare-u16") && i + 1 < argc) cmp_u16 = argv[++i];
        else if (!strcmp(argv[i], "--path") && i + 1 < argc) only = argv[++i];
        else if (!strcmp(argv[i], "--save-tables") && i + 1 < argc) save_t = argv[++i];
        else if (!strcmp(argv[i], "--load-tables") && i + 1 < argc) load_t = argv[++i];
        else {
            fprintf(stderr, "cross_render: unknown argument '%s'\n", argv[i]);
            return 2;
        }
    }
    char err[256];
    lt_chart_scene ch;
    lt_image env = {0};
    if (lt_chart_scene_make(&ch, segments, w, h) != 0 || lt_env_studio_make(&env, ew, eh) != 0) {
        fprintf(stderr, "cross_render: out of memory\n");
        return 1;
    }
    size_t m0 = lt_mem_get_stats().current;
    lt_mem_reset_peak();
    lt_si_tables si;
    lt_si_opts o = {.dfmt = LT_TAB_U16, .lfmt = (lt_lfmt)-1, .lspec_size = lspec, .lspec_samples = samples};
    /* --path with --load-tables: no bake at all (under qemu it would be nearly all of the run),
     * the file fills every table; the rest of si stays zero */
    const int fetch = only && load_t;
    memset(&si, 0, sizeof si);
    si.nmat = 49, si.mu_res = LT_SI_MU_RES, si.mat = fetch ? lt_calloc(49, sizeof *si.mat) : NULL;
    if (fetch ? !si.mat : lt_si_build(&si, &env, ch.mats, 49, &o, err, sizeof err) != 0) {
        fprintf(stderr, "cross_render: %s\n", err);
        return 1;
    }
    size_t m_si = lt_mem_get_stats().current - m0;
    printf("si-u16 tables build %.1f ms (L_spec %.1f ms)\n", si.build_ms, si.lspec_ms);
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = w, .height = h, .workers = 1, .aovs = LT_AOV_DRAW}, err, sizeof err);
    if (!fr) {
        fprintf(stderr, "cross_render: %s\n", err);
        return 1;
    }
    size_t n = (size_t)w * h * 4;
    int rc = 0;
    if (only) {
        int p = lt_render_path_parse(only);
        if (p < 0 || !lt_render_path_is_si((lt_render_path)p)) {
            fprintf(stderr, "cross_render: --path: an si path\n");
            return 2;
        }
        if (fetch) si.dfmt = lt_render_path_dfmt((lt_render_path)p);
        else if (p != LT_PATH_SI_U16 && p != LT_PATH_SI_FIXED) {
            lt_si_free(&si);
            o.dfmt = lt_render_path_dfmt((lt_render_path)p);
            if (lt_si_build(&si, &env, ch.mats, 49, &o, err, sizeof err) != 0) return 1;
        }
        /* the path's own tables, saved here or loaded (x86-64's, so a target counting instructions
         * shades the same data and need not bake in full) */
        if (save_t && tables_save(&si, save_t) != 0) {
            fprintf(stderr, "cross_render: cannot write %s\n", save_t);
            return 1;
        }
        if (load_t && tables_load(&si, load_t) != 0) {
            fprintf(stderr, "cross_render: cannot load %s (saved for another path?)\n", load_t);
            return 1;
        }
        if (render(fr, &ch, &si, (lt_render_path)p) != 0) return 1;
        lt_frame_stats st = lt_frame_stats_get(fr);
        printf("%s %dx%d: %llu shaded, %llu background px, fnv1a %016llx\n", only, w, h,
               (unsigned long long)st.shaded, (unsigned long long)st.background,
               (unsigned long long)fnv1a(lt_frame_rgba(fr), n * sizeof(float)));
    } else {
        float *fx = malloc(n * sizeof(float));
        uint64_t hfx = 0;
        /* where a difference between targets comes from: the tables, or the shading */
        uint64_t ht = fnv1a(si.d, si.d_bytes) ^ 3 * fnv1a(si.lspec.data, si.lspec.bytes);
        for (int m = 0; m < si.nmat; m++) ht = ht * 31 + fnv1a(&si.mat[m], sizeof si.mat[m]);
        printf("si-u16 tables fnv1a %016llx (D %016llx, L_spec %016llx)\n", (unsigned long long)ht,
               (unsigned long long)fnv1a(si.d, si.d_bytes), (unsigned long long)fnv1a(si.lspec.data, si.lspec.bytes));
        print_parts(&env, &si);
        lt_simd_backend keep = lt_simd_active();
        for (int b = 0; b < LT_SIMD_COUNT; b++) {
            if (!lt_simd_available((lt_simd_backend)b)) continue;
            lt_simd_set((lt_simd_backend)b);
            if (render(fr, &ch, &si, LT_PATH_SI_FIXED) != 0) return 1;
            uint64_t hb = fnv1a(lt_frame_rgba(fr), n * sizeof(float));
            printf("si-fixed %s fnv1a %016llx\n", lt_simd_name((lt_simd_backend)b), (unsigned long long)hb);
            if (!hfx) {
                hfx = hb;
                memcpy(fx, lt_frame_rgba(fr), n * sizeof(float));
            } else if (hb != hfx) {
                printf("FAIL si-fixed differs between backends\n");
                rc = 1;
            }
        }
        lt_simd_set(keep);
        size_t peak = lt_mem_get_stats().peak;
        printf("si-fixed fnv1a %016llx\n", (unsigned long long)hfx);
        {
            uint64_t hc = 1469598103934665603ull, hb = hc;
            const uint32_t *dr = lt_frame_draw(fr);
            for (int i = 0; i < w * h; i++) {
                uint64_t x = fnv1a(fx + 4 * (size_t)i, 16);
                if (dr[i] != 0xffffffffu) hc = hc * 1099511628211ull ^ x;
                else hb = hb * 1099511628211ull ^ x;
            }
            printf("si-fixed covered %016llx background %016llx\n", (unsigned long long)hc, (unsigned long long)hb);
        }
        printf("mem: si-u16 tables %zu B, si-fixed frame peak %zu B (tables + frame + integer tables)\n", m_si, peak);
        if (render(fr, &ch, &si, LT_PATH_SI_U16) != 0) return 1;
        const float *u = lt_frame_rgba(fr);
        uint8_t *mask = malloc((size_t)w * h);
        const uint32_t *d = lt_frame_draw(fr);
        for (int i = 0; i < w * h; i++) mask[i] = d[i] != 0xffffffffu;
        double mean[3] = {0, 0, 0};
        for (int i = 0; i < w * h; i++)
            for (int c = 0; c < 3; c++) mean[c] += u[4 * i + c] / (double)(w * h);
        printf("si-u16 fnv1a %016llx mean %.6f %.6f %.6f\n", (unsigned long long)fnv1a(u, n * sizeof(float)), mean[0],
               mean[1], mean[2]);
        if (save_t && tables_save(&si, save_t) != 0) {
            printf("FAIL cannot write %s\n", save_t);
            rc = 1;
        }
        if (load_t) { /* si-fixed from x86-64's tables, on every backend */
            lt_si_tables st;
            memset(&st, 0, sizeof st);
            if (lt_si_build(&st, &env, ch.mats, 49, &o, err, sizeof err) != 0 || tables_load(&st, load_t) != 0) {
                printf("FAIL cannot load %s\n", load_t);
                rc = 1;
            } else {
                uint64_t h0 = 0;
                for (int b = 0; b < LT_SIMD_COUNT; b++) {
                    if (!lt_simd_available((lt_simd_backend)b)) continue;
                    lt_simd_set((lt_simd_backend)b);
                    if (render(fr, &ch, &st, LT_PATH_SI_FIXED) != 0) return 1;
                    uint64_t hb = fnv1a(lt_frame_rgba(fr), n * sizeof(float));
                    if (!h0) h0 = hb;
                    else if (hb != h0) {
                        printf("FAIL si-fixed (x86-64 tables) differs between backends\n");
                        rc = 1;
                    }
                }
                lt_simd_set(keep);
                printf("si-fixed x86-64-tables fnv1a %016llx\n", (unsigned long long)h0);
            }
            lt_si_free(&st);
            if (render(fr, &ch, &si, LT_PATH_SI_U16) != 0) return 1; /* u again */
        }
        lt_metrics m;
        lt_metrics_compare(fx, u, w, h, 4, mask, &m, NULL);
        printf("si-fixed vs si-u16: PSNR %.2f dB RMSE %.3e max %.3e (%llu covered px)\n", m.psnr, m.rmse, m.max,
               (unsigned long long)m.pixels);
        if (write_u16) {
            FILE *f = fopen(write_u16, "wb");
            if (!f || fwrite(u, sizeof(float), n, f) != n) rc = 1;
            if (f) fclose(f);
        }
        if (cmp_u16) {
            float *r = malloc(n * sizeof(float));
            FILE *f = fopen(cmp_u16, "rb");
            if (!f || fread(r, sizeof(float), n, f) != n) {
                printf("FAIL cannot read %s\n", cmp_u16);
                rc = 1;
            } else {
                lt_metrics_compare(u, r, w, h, 4, mask, &m, NULL);
                printf("si-u16 vs x86-64 si-u16: PSNR %.2f dB RMSE %.3e max %.3e\n", m.psnr, m.rmse, m.max);
            }
            if (f) fclose(f);
            free(r);
        }
        free(mask);
        free(fx);
    }
    lt_frame_destroy(fr);
    lt_si_free(&si);
    lt_image_free(&env);
    lt_chart_scene_free(&ch);
    return rc;
}
