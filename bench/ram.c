/* bench/ram.c: what a si-fixed frame needs in memory, from platform/mem.h's own accounting
 * (bench/ram.sh builds and runs it; core only, no OpenEXR). The smallest table and environment
 * set at a PSNR target is `lutra budget` (cli/cmd_budget.c).
 *
 *   ram [--size WxH]
 *
 * At --size (default 320x240): current-bytes deltas around each step: the source
 * environment (studio 1024x512, float), lt_si_build (si-u16: D slices, f16 L_spec, SH), the frame
 * (colour, the per-worker tile buffers: visibility, colour, scratch), the first si-fixed frame
 * (raster bins, the integer tables, integer vertices, per-worker integer scratch) and the peak. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "platform/mem.h"
#include "render/frame.h"
#include "render/si_fixed.h"
#include "render/chart_scene.h"
#include "tables/env_image.h"
#include "tables/env_studio.h"

static size_t cur(void) { return lt_mem_get_stats().current; }

int main(int argc, char **argv)
{
    int w = 320, h = 240;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--size") && i + 1 < argc && sscanf(argv[i + 1], "%dx%d", &w, &h) == 2 && w > 0 && h > 0 &&
            w <= 16384 && h <= 16384)
            i++;
        else return fprintf(stderr, "ram: bad argument '%s' (usage: ram [--size WxH])\n", argv[i]), 2;
    }
    char err[256];
    lt_chart_scene ch;
    size_t c0 = cur();
    if (lt_chart_scene_make(&ch, 32, w, h) != 0) return 1;
    size_t c_scene = cur() - c0;
    lt_image env = {0};
    c0 = cur();
    if (lt_env_studio_make(&env, LT_STUDIO_DEFAULT_W, LT_STUDIO_DEFAULT_H) != 0) return 1;
    size_t c_env = cur() - c0;
    lt_si_tables si;
    lt_si_opts o = {.dfmt = LT_TAB_U16, .lfmt = (lt_lfmt)-1, .lspec_size = 256};
    c0 = cur();
    lt_mem_reset_peak();
    if (lt_si_build(&si, &env, ch.mats, 49, &o, err, sizeof err) != 0) return 1;
    size_t c_si = cur() - c0, p_si = lt_mem_get_stats().peak - c0;
    c0 = cur();
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = w, .height = h, .workers = 1}, err, sizeof err);
    size_t c_frame = cur() - c0;
    /* a first si-u16 frame grows the raster's per-frame buffers (bins, triangle setup) and the
     * frame's world vertices; the si-fixed frame after it adds only its own integer set */
    lt_path *su = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_U16, .si = &si}, err, sizeof err);
    c0 = cur();
    if (!su || lt_frame_render(fr, &ch.scene, su, NULL, err, sizeof err) != 0) return 1;
    size_t c_raster = cur() - c0;
    lt_path_release(su);
    /* si-fixed's integer set is built by its prepare, and counted with its first frame */
    size_t base = cur();
    lt_mem_reset_peak();
    lt_path *sh = lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_FIXED, .si = &si}, err, sizeof err);
    if (!sh || lt_frame_render(fr, &ch.scene, sh, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    size_t c_first = cur() - base, p_render = lt_mem_get_stats().peak - base;
    lt_mem_reset_peak();
    lt_frame_render(fr, &ch.scene, sh, NULL, err, sizeof err);
    size_t p_second = lt_mem_get_stats().peak - cur();
    lt_frame_stats st = lt_frame_stats_get(fr);
    (void)st;
    /* the integer set si-fixed reads, from its own figures */
    lt_sifx_tables fx;
    lt_sifx_build(&fx, &si, err, sizeof err);
    size_t px = (size_t)w * h;
    printf("RAM, chart %dx%d, si-fixed, 1 worker, tile %d (platform/mem.h accounting, bytes)\n", w, h,
           LT_RASTER_DEFAULT_TILE);
    printf("  scene (chart mesh, 49 draws share one sphere)        %10zu\n", c_scene);
    printf("  source environment (studio 1024x512 float RGB)       %10zu  (build input only)\n", c_env);
    printf("  si-u16 build (D slices %zu, f16 L_spec %zu, SH %zu)  %10zu  (build peak %zu)\n", si.d_bytes, si.lspec.bytes,
           si.sh_bytes, c_si, p_si);
    printf("  frame: lt_frame_create                               %10zu  (float RGBA colour %zu; the visibility buffer is "
           "per tile: %d per worker)\n",
           c_frame, px * 16, 20 * LT_RASTER_DEFAULT_TILE * LT_RASTER_DEFAULT_TILE);
    printf("  first frame: raster bins/setup + world vertices      %10zu  (%d triangles)\n", c_raster, 49 * (int)ch.nt);
    printf("  first si-fixed frame: integer tables, vertices, scratch %7zu  (peak during it %zu; later frames +%zu)\n", c_first,
           p_render, p_second);
    printf("  integer set: D unorm16 %zu + RGBM16 L_spec %zu + SH %zu = %zu; integer vertices %zu\n", fx.d_bytes,
           fx.env_bytes, fx.sh_bytes, lt_sifx_bytes(&fx), (size_t)ch.nv * 49 * 24);
    printf("  total live after the first frame (without the source environment): %zu\n",
           c_scene + c_si + c_frame + c_raster + c_first);
    lt_sifx_free(&fx);
    lt_path_release(sh);
    lt_frame_destroy(fr);
    lt_si_free(&si);
    lt_chart_scene_free(&ch);
    lt_image_free(&env);
    return 0;
}
