/* bench/ram.c: what a si-fixed frame needs in memory, from platform/mem.h's own accounting, and
 * the smallest L_spec for the chart that keeps PSNR >= 40 dB (scripts/ram.sh builds and runs it;
 * core only, no OpenEXR).
 *
 *   ram [--size WxH] [--ref-spp N] [--ref-size WxH] [--sizes N,N,...]
 *
 * Part 1 (at --size, default 320x240): current-bytes deltas around each step: the source
 * environment (studio 1024x512, float), lt_si_build (si-u16: D slices, f16 L_spec, SH), the frame
 * (colour, depth-free visibility buffer, raster tiles, worker scratch), the first si-fixed frame
 * (raster bins, the integer tables, integer vertices, per-worker integer scratch) and the peak.
 * Part 2 (at --ref-size, default 160x90): an is reference at --ref-spp (default 256) and a second
 * seed (its noise), then si-fixed with L_spec level 0 at each of --sizes, each against the
 * reference and against si-f32 at 256. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "render/frame.h"
#include "render/metrics.h"
#include "render/si_fixed.h"
#include "render/si_fixed_chart.h"
#include "tables/env_dist.h"
#include "tables/env_image.h"
#include "tables/env_mip.h"
#include "tables/env_studio.h"
#include "tables/lmap_spec.h"

static size_t cur(void) { return lt_mem_get_stats().current; }

static float *grab(lt_frame *fr, int w, int h)
{
    float *o = malloc(sizeof(float) * 4 * (size_t)w * h);
    memcpy(o, lt_frame_rgba(fr), sizeof(float) * 4 * (size_t)w * h);
    return o;
}

static uint8_t *mask_of(lt_frame *fr, int w, int h)
{
    uint8_t *m = malloc((size_t)w * h);
    const uint32_t *d = lt_frame_draw(fr);
    for (int i = 0; i < w * h; i++) m[i] = d[i] != 0xffffffffu;
    return m;
}

static double psnr(const float *a, const float *b, int w, int h, const uint8_t *mask)
{
    lt_metrics m;
    lt_metrics_compare(a, b, w, h, 4, mask, &m, NULL);
    return m.psnr;
}

int main(int argc, char **argv)
{
    int w = 320, h = 240, rw = 160, rh = 90, spp = 256;
    char sizes_s[128] = "8,16,32,64,128,256";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--size") && i + 1 < argc) sscanf(argv[++i], "%dx%d", &w, &h);
        else if (!strcmp(argv[i], "--ref-size") && i + 1 < argc) sscanf(argv[++i], "%dx%d", &rw, &rh);
        else if (!strcmp(argv[i], "--ref-spp") && i + 1 < argc) spp = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--sizes") && i + 1 < argc) snprintf(sizes_s, sizeof sizes_s, "%s", argv[++i]);
        else return 2;
    }
    char err[256];
    /* ---- part 1: memory ---- */
    lt_sifx_chart ch;
    size_t c0 = cur();
    if (lt_sifx_chart_make(&ch, 32, w, h) != 0) return 1;
    size_t c_scene = cur() - c0;
    lt_image env = {0};
    c0 = cur();
    if (lt_env_studio_make(&env, LT_STUDIO_DEFAULT_W, LT_STUDIO_DEFAULT_H) != 0) return 1;
    size_t c_env = cur() - c0;
    lt_si_tables si;
    lt_si_opts o = {LT_TAB_U16, (lt_lfmt)-1, 256, 0, 0, NULL};
    c0 = cur();
    lt_mem_reset_peak();
    if (lt_si_build(&si, &env, ch.mats, 49, &o, err, sizeof err) != 0) return 1;
    size_t c_si = cur() - c0, p_si = lt_mem_get_stats().peak - c0;
    c0 = cur();
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = w, .height = h, .workers = 1}, err, sizeof err);
    size_t c_frame = cur() - c0;
    /* a first si-u16 frame grows the raster's per-frame buffers (bins, triangle setup) and the
     * frame's world vertices; the si-fixed frame after it adds only its own integer set */
    lt_render_shading su = {LT_PATH_SI_U16, &si, &si.lspec, NULL, NULL, 1, 0};
    c0 = cur();
    if (lt_frame_render(fr, &ch.scene, &su, NULL, err, sizeof err) != 0) return 1;
    size_t c_raster = cur() - c0;
    lt_render_shading sh = {LT_PATH_SI_FIXED, &si, &si.lspec, NULL, NULL, 1, 0};
    size_t base = cur();
    lt_mem_reset_peak();
    if (lt_frame_render(fr, &ch.scene, &sh, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    size_t c_first = cur() - base, p_render = lt_mem_get_stats().peak - base;
    lt_mem_reset_peak();
    lt_frame_render(fr, &ch.scene, &sh, NULL, err, sizeof err);
    size_t p_second = lt_mem_get_stats().peak - cur();
    lt_frame_stats st = lt_frame_stats_get(fr);
    (void)st;
    /* the integer set si-fixed reads, from its own figures */
    lt_sifx_tables fx;
    lt_sifx_build(&fx, &si, err, sizeof err);
    size_t px = (size_t)w * h;
    printf("RAM, chart %dx%d, si-fixed, 1 worker, tile 64 (platform/mem.h accounting, bytes)\n", w, h);
    printf("  scene (chart mesh, 49 draws share one sphere)        %10zu\n", c_scene);
    printf("  source environment (studio 1024x512 float RGB)       %10zu  (build input only)\n", c_env);
    printf("  si-u16 build (D slices %zu, f16 L_spec %zu, SH %zu)  %10zu  (build peak %zu)\n", si.d_bytes, si.lspec.bytes,
           si.sh_bytes, c_si, p_si);
    printf("  frame: lt_frame_create                               %10zu  (float RGBA colour %zu, visibility buffer %zu)\n",
           c_frame, px * 16, px * 20);
    printf("  first frame: raster bins/setup + world vertices      %10zu  (%d triangles)\n", c_raster, 49 * (int)ch.nt);
    printf("  first si-fixed frame: integer tables, vertices, scratch %7zu  (peak during it %zu; later frames +%zu)\n", c_first,
           p_render, p_second);
    printf("  integer set: D unorm16 %zu + RGBM16 L_spec %zu + SH %zu = %zu; integer vertices %zu\n", fx.d_bytes,
           fx.env_bytes, fx.sh_bytes, lt_sifx_bytes(&fx), (size_t)ch.nv * 49 * 24);
    printf("  total live after the first frame (without the source environment): %zu\n",
           c_scene + c_si + c_frame + c_raster + c_first);
    lt_sifx_free(&fx);
    lt_frame_destroy(fr);
    lt_si_free(&si);
    lt_sifx_chart_free(&ch);

    /* ---- part 2: the smallest L_spec ---- */
    if (lt_sifx_chart_make(&ch, 32, rw, rh) != 0) return 1;
    fr = lt_frame_create(&(lt_frame_config){.width = rw, .height = rh, .workers = 1}, err, sizeof err);
    lt_env_pyramid pyr;
    lt_env_dist dist;
    lt_is_mat ism[49];
    if (lt_env_pyramid_build(&pyr, &env) != 0 || lt_env_dist_build(&dist, &env) != 0 ||
        lt_is_mats_prepare(ch.mats, 49, LT_MODEL_REDUCED, ism) != 0)
        return 1;
    lt_lspec_opts lo = {256, 1, 1, NULL, NULL, NULL};
    lt_lmap m0;
    lt_si_lmap bg;
    if (lt_lspec_build(&m0, &pyr, &lo) != 0 || lt_si_lmap_from(&bg, &m0, LT_LFMT_F32) != 0) return 1;
    lt_lmap_free(&m0);
    lt_is_ctx isc;
    memset(&isc, 0, sizeof isc);
    isc.env = &env;
    isc.dist = &dist;
    isc.pyr = &pyr;
    lt_render_shading rs = {LT_PATH_IS, NULL, &bg, &isc, ism, spp, 1};
    if (lt_frame_render(fr, &ch.scene, &rs, NULL, err, sizeof err) != 0) return 1;
    float *ref = grab(fr, rw, rh);
    uint8_t *mask = mask_of(fr, rw, rh);
    rs.seed = 2;
    lt_frame_render(fr, &ch.scene, &rs, NULL, err, sizeof err);
    float *ref2 = grab(fr, rw, rh);
    printf("\nchart %dx%d against is %d spp: reference noise (seed 2 vs 1) PSNR %.2f dB\n", rw, rh, spp,
           psnr(ref2, ref, rw, rh, mask));
    lt_si_opts of = {LT_TAB_F32, (lt_lfmt)-1, 256, 0, 0, NULL};
    lt_si_build(&si, &env, ch.mats, 49, &of, err, sizeof err);
    lt_render_shading s32 = {LT_PATH_SI_F32, &si, &si.lspec, NULL, NULL, 1, 0};
    lt_frame_render(fr, &ch.scene, &s32, NULL, err, sizeof err);
    float *f32 = grab(fr, rw, rh);
    printf("si-f32 L_spec 256: vs is %.2f dB\n", psnr(f32, ref, rw, rh, mask));
    lt_si_free(&si);
    printf("%-8s %8s %10s %12s %12s %12s\n", "L_spec", "levels", "RGBM16 B", "set bytes", "vs is dB", "vs f32 dB");
    for (char *s = strtok(sizes_s, ","); s; s = strtok(NULL, ",")) {
        int n = atoi(s);
        lt_si_opts ou = {LT_TAB_U16, (lt_lfmt)-1, n, 0, 0, NULL};
        if (lt_si_build(&si, &env, ch.mats, 49, &ou, err, sizeof err) != 0) {
            printf("%-8d build failed: %s\n", n, err);
            continue;
        }
        lt_render_shading sx = {LT_PATH_SI_FIXED, &si, &si.lspec, NULL, NULL, 1, 0};
        lt_frame_render(fr, &ch.scene, &sx, NULL, err, sizeof err);
        float *img = grab(fr, rw, rh);
        lt_sifx_build(&fx, &si, err, sizeof err);
        printf("%-8d %8d %10zu %12zu %12.2f %12.2f\n", n, si.lspec.levels, fx.env_bytes, lt_sifx_bytes(&fx),
               psnr(img, ref, rw, rh, mask), psnr(img, f32, rw, rh, mask));
        lt_sifx_free(&fx);
        free(img);
        lt_si_free(&si);
    }
    free(ref), free(ref2), free(f32), free(mask);
    lt_si_lmap_free(&bg);
    lt_frame_destroy(fr);
    lt_env_dist_free(&dist);
    lt_env_pyramid_free(&pyr);
    lt_image_free(&env);
    lt_sifx_chart_free(&ch);
    return 0;
}
