/* tests/emit/emit_render.c: renders the chart with si-fixed from the tables `lutra tables emit-c`
 * wrote, linking only liblutra.a (tests/cli/test_tables_emit.sh compiles it with the emitted
 * OUT.c and compares its hash with `lutra render --path si-fixed --hash`). No environment and no
 * table build here: the emitted arrays are everything the path reads.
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
    if (lt_sifx_view_blobs(&fx, &b, err, sizeof err) != 0) return fprintf(stderr, "view: %s\n", err), 1;
    lt_chart_scene ch;
    if (lt_chart_scene_make(&ch, 32, w, h) != 0) return fprintf(stderr, "chart scene\n"), 1;
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = w, .height = h, .workers = 1, .aovs = LT_AOV_DRAW}, err, sizeof err);
    lt_path *p = fr ? lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_FIXED, .sifx = &fx}, err, sizeof err) : NULL;
    if (!p || lt_frame_render(fr, &ch.scene, p, NULL, err, sizeof err) != 0) return fprintf(stderr, "render: %s\n", err), 1;
    const unsigned char *px = (const unsigned char *)lt_frame_rgba(fr);
    uint64_t hh = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < (size_t)w * (size_t)h * 16; i++) hh = (hh ^ px[i]) * 0x100000001b3ull;
    printf("hash rgba %016llx\n", (unsigned long long)hh);
    printf("tables %zu bytes, %d L_spec levels\n", lt_path_bytes(p), fx.levels);
    lt_path_release(p);
    lt_frame_destroy(fr);
    lt_chart_scene_free(&ch);
    lt_sifx_release_view(&fx);
    return 0;
}
