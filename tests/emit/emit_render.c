/* tests/emit/emit_render.c: renders the chart from the tables `lutra tables emit-c` wrote, linking
 * only liblutra.a (tests/cli/test_tables_emit.sh compiles it with the emitted OUT.c and compares
 * its hash with `lutra render --path P --hash`): with si-fixed from its integer blobs (emit-c's
 * default), or with the float si path whose D format the blobs hold (emit-c --path si-u16). No
 * environment and no table build here: the emitted arrays are everything the path reads.
 *   emit_render WIDTH HEIGHT   -> "hash rgba %016llx" (FNV-1a 64 of the float RGBA, as --hash) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/chart_scene.h"
#include "render/frame.h"
#include "render/path.h"
#include "render/path_tables_io.h"
#include "render/si_fixed.h"
#include EMITTED_H

int main(int argc, char **argv)
{
    int w = argc > 2 ? atoi(argv[1]) : 96, h = argc > 2 ? atoi(argv[2]) : 64;
    char err[512];
    lt_blobs b;
    memset(&b, 0, sizeof b);
    b.n = EMITTED_N;
    memcpy(b.b, EMITTED_BLOBS, sizeof(lt_blob) * (size_t)EMITTED_N);
    lt_sifx_tables fx;
    lt_si_tables si;
    memset(&fx, 0, sizeof fx);
    memset(&si, 0, sizeof si);
    lt_path_opts po = {.path = LT_PATH_SI_FIXED, .sifx = &fx};
    const int fixed = lt_blobs_find(&b, "fx.nmat") != NULL;
    if (fixed) {
        if (lt_sifx_view_blobs(&fx, &b, err, sizeof err) != 0) return fprintf(stderr, "view: %s\n", err), 1;
    } else {
        /* the float set: copied out of the const arrays, lent to the path of its D format */
        if (lt_si_from_blobs(&si, &b, err, sizeof err) != 0) return fprintf(stderr, "read: %s\n", err), 1;
        po = (lt_path_opts){.path = LT_PATH_COUNT, .si = &si, .model = si.model};
        for (int k = 0; k < LT_PATH_COUNT; k++)
            if (k != LT_PATH_SI_FIXED && lt_render_path_is_si((lt_render_path)k) && lt_render_path_dfmt((lt_render_path)k) == si.dfmt)
                po.path = (lt_render_path)k;
        if (po.path == LT_PATH_COUNT) return fprintf(stderr, "no si path reads D format %d\n", (int)si.dfmt), 1;
        printf("path %s\n", lt_render_path_name(po.path));
    }
    lt_chart_scene ch;
    if (lt_chart_scene_make(&ch, 32, w, h) != 0) return fprintf(stderr, "chart scene\n"), 1;
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = w, .height = h, .workers = 1, .aovs = LT_AOV_DRAW}, err, sizeof err);
    lt_path *p = fr ? lt_path_prepare(&po, err, sizeof err) : NULL;
    if (!p || lt_frame_render(fr, &ch.scene, p, NULL, err, sizeof err) != 0) return fprintf(stderr, "render: %s\n", err), 1;
    const unsigned char *px = (const unsigned char *)lt_frame_rgba(fr);
    uint64_t hh = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < (size_t)w * (size_t)h * 16; i++) hh = (hh ^ px[i]) * 0x100000001b3ull;
    printf("hash rgba %016llx\n", (unsigned long long)hh);
    printf("tables %zu bytes, %d L_spec levels\n", lt_path_bytes(p), fixed ? fx.levels : si.lspec.levels);
    lt_path_release(p);
    lt_frame_destroy(fr);
    lt_chart_scene_free(&ch);
    if (fixed) lt_sifx_release_view(&fx);
    else lt_si_free(&si);
    return 0;
}
