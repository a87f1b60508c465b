/* firmware/gen_frame.c: a host program that writes the firmware's frame into C (FRAME.c, FRAME.h):
 * the chart at W x H with S sphere segments, rendered on the host through the raster's integer
 * mode with si-fixed from the tables `lutra tables emit-c` wrote (linked in, as
 * tests/emit/emit_render.c), and the integers that frame read:
 *   - per draw: the snapped integer vertices of the raster (lt_raster_fixed_verts), its index
 *     buffer (shared ones once), vertex count, cull flag and material;
 *   - si-fixed's per-frame boundary: 6 int32 per world vertex and the primary-ray camera
 *     (render/si_fixed_inputs.h, the very calls path_si_fixed.c makes);
 *   - the display code: the 255 Q16.16 thresholds at which the dump's 8-bit sRGB code steps,
 *     found by bisection over the integers through the float chain the dump runs
 *     (lt_fx_out_float, then lt_tonemap_lut_apply at exposure 0; both non-decreasing, so the
 *     integer count of thresholds <= q is that chain, exactly).
 * Everything float happens here, once, on the host; the firmware's frame is integer only.
 *   gen_frame W H S OUT      (OUT.c, OUT.h; symbols fw_*) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixedpoint/out.h"
#include "render/chart_scene.h"
#include "render/frame.h"
#include "render/path.h"
#include "render/path_tables_io.h"
#include "render/si_fixed.h"
#include "render/si_fixed_inputs.h"
#include "render/tonemap.h"
#include EMITTED_H

static lt_tonemap_lut lut;

static int code8(int32_t q)
{
    float f;
    lt_fx_out_float(&q, 1, &f);
    return lt_tonemap_lut_apply(&lut, f);
}

static void put_i32(FILE *f, const char *type, const char *name, const int32_t *v, size_t n)
{
    fprintf(f, "const %s %s[%zu] = {", type, name, n ? n : 1);
    for (size_t i = 0; i < n; i++) fprintf(f, "%s%ld,", i % 12 ? " " : "\n    ", (long)v[i]);
    fprintf(f, "%s\n};\n", n ? "" : "0");
}

int main(int argc, char **argv)
{
    if (argc != 5) return fprintf(stderr, "usage: gen_frame W H SEGMENTS OUT\n"), 2;
    const int w = atoi(argv[1]), h = atoi(argv[2]), seg = atoi(argv[3]);
    char err[512], path[1024];
    lt_blobs b;
    memset(&b, 0, sizeof b);
    b.n = EMITTED_N;
    memcpy(b.b, EMITTED_BLOBS, sizeof(lt_blob) * (size_t)EMITTED_N);
    lt_sifx_tables fx;
    if (lt_sifx_view_blobs(&fx, &b, err, sizeof err) != 0) return fprintf(stderr, "gen_frame: tables: %s\n", err), 1;
    lt_chart_scene ch;
    if (lt_chart_scene_make(&ch, seg, w, h) != 0) return fprintf(stderr, "gen_frame: chart %dx%d, %d segments\n", w, h, seg), 1;
    lt_frame_config fc = {.width = w, .height = h, .workers = 1, .aovs = LT_AOV_DRAW, .raster_fixed = 1};
    lt_frame *fr = lt_frame_create(&fc, err, sizeof err);
    lt_path *p = fr ? lt_path_prepare(&(lt_path_opts){.path = LT_PATH_SI_FIXED, .sifx = &fx}, err, sizeof err) : NULL;
    if (!p || lt_frame_render(fr, &ch.scene, p, NULL, err, sizeof err) != 0)
        return fprintf(stderr, "gen_frame: render: %s\n", err), 1;
    const lt_render_scene *sc = &ch.scene;
    size_t nfx = 0, nwv = 0;
    const lt_rfx_vert *fxv = lt_raster_fixed_verts(lt_frame_raster(fr), &nfx);
    const float *wv = lt_frame_world(fr, &nwv);
    if (!fxv || nfx != nwv) return fprintf(stderr, "gen_frame: %zu raster vertices, %zu world vertices\n", nfx, nwv), 1;
    int32_t *v6 = malloc(nwv * 6 * sizeof *v6);
    if (!v6) return 1;
    lt_sifx_frame_verts(wv, nwv, sc->camera.eye, v6);
    lt_sifx_camera cam;
    lt_sifx_frame_camera(&sc->camera, w, h, &cam);
    lt_tonemap_lut_make(&lut, 0.0);
    int32_t thr[256];
    thr[0] = 0;
    for (int k = 1; k < 256; k++) { /* smallest q with code8(q) >= k; INT32_MAX when none */
        int64_t lo = thr[k - 1], hi = INT32_MAX;
        if (code8(INT32_MAX) < k) {
            thr[k] = INT32_MAX;
            continue;
        }
        while (lo < hi) {
            int64_t m = lo + (hi - lo) / 2;
            if (code8((int32_t)m) >= k) hi = m;
            else lo = m + 1;
        }
        thr[k] = (int32_t)lo;
    }

    snprintf(path, sizeof path, "%s.c", argv[4]);
    FILE *f = fopen(path, "w");
    if (!f) return fprintf(stderr, "gen_frame: cannot write %s\n", path), 1;
    fprintf(f, "/* %s: written by firmware/gen_frame.c (chart %dx%d, %d segments); do not edit. */\n", path, w, h, seg);
    fprintf(f, "#include \"fw_frame.h\"\n\n");
    /* index buffers: each distinct one once */
    int ib[64], nib = 0;
    if (sc->ndraws > 64) return fprintf(stderr, "gen_frame: more than 64 draws\n"), 1;
    for (int d = 0; d < sc->ndraws; d++) {
        int j = 0;
        while (j < nib && sc->draws[ib[j]].raster.indices != sc->draws[d].raster.indices) j++;
        if (j == nib) {
            ib[nib++] = d;
            char nm[32];
            snprintf(nm, sizeof nm, "fw_idx%d", j);
            const lt_raster_draw *rd = &sc->draws[d].raster;
            fprintf(f, "static ");
            put_i32(f, "uint32_t", nm, (const int32_t *)(const void *)rd->indices, 3 * (size_t)rd->nt);
        }
    }
    fprintf(f, "const lt_rfx_vert fw_verts[%zu] = {", nfx ? nfx : 1);
    for (size_t i = 0; i < nfx; i++)
        fprintf(f, "%s{%ld, %ld, %ld, %ld},", i % 4 ? " " : "\n    ", (long)fxv[i].x, (long)fxv[i].y, (long)fxv[i].z,
                (long)fxv[i].iw);
    fprintf(f, "%s\n};\n", nfx ? "" : "{0, 0, 0, 0}");
    put_i32(f, "int32_t", "fw_vert6", v6, 6 * nwv);
    int64_t c9[9];
    for (int k = 0; k < 3; k++) c9[k] = cam.A[k], c9[3 + k] = cam.Bx[k], c9[6 + k] = cam.By[k];
    fprintf(f, "const int64_t fw_cam[9] = {");
    for (int k = 0; k < 9; k++) fprintf(f, "%lldLL, ", (long long)c9[k]);
    fprintf(f, "};\n");
    put_i32(f, "int32_t", "fw_thr8", thr, 256);
    fprintf(f, "const fw_draw fw_draws[%d] = {\n", sc->ndraws);
    size_t vo = 0;
    for (int d = 0; d < sc->ndraws; d++) {
        const lt_raster_draw *rd = &sc->draws[d].raster;
        int j = 0;
        while (sc->draws[ib[j]].raster.indices != rd->indices) j++;
        fprintf(f, "    {fw_idx%d, %zuu, %uu, %uu, %d, %uu},\n", j, vo, (unsigned)rd->nv, (unsigned)rd->nt, rd->cull_back,
                (unsigned)sc->draws[d].material);
        vo += rd->nv;
    }
    fprintf(f, "};\n");
    fclose(f);

    snprintf(path, sizeof path, "%s.h", argv[4]);
    f = fopen(path, "w");
    if (!f) return fprintf(stderr, "gen_frame: cannot write %s\n", path), 1;
    fprintf(f, "/* %s: written by firmware/gen_frame.c; do not edit. */\n#ifndef FW_FRAME_H\n#define FW_FRAME_H\n\n"
               "#include <stdint.h>\n\n#include \"raster/fixed.h\"\n\n#define FW_W %d\n#define FW_H %d\n#define FW_NDRAWS %d\n#define FW_NVERTS %zu\n\n"
               "typedef struct fw_draw {\n    const uint32_t *idx;\n    uint32_t vfirst, nv, nt;\n    int cull;\n"
               "    uint32_t material;\n} fw_draw;\n\n"
               "extern const lt_rfx_vert fw_verts[FW_NVERTS]; /* the raster's snapped vertices */\n"
               "extern const int32_t fw_vert6[6 * FW_NVERTS];\nextern const int64_t fw_cam[9]; /* A, Bx, By */\n"
               "extern const int32_t fw_thr8[256];\nextern const fw_draw fw_draws[FW_NDRAWS];\n\n#endif\n",
            path, w, h, sc->ndraws, nwv);
    fclose(f);
    printf("gen_frame: chart %dx%d, %d segments: %d draws, %zu vertices, %u triangles each\n", w, h, seg, sc->ndraws, nwv,
           (unsigned)sc->draws[0].raster.nt);
    free(v6);
    lt_path_release(p);
    lt_frame_destroy(fr);
    lt_chart_scene_free(&ch);
    lt_sifx_release_view(&fx);
    return 0;
}
