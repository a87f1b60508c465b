/* cli/cmd_dump.c: `lutra dump`: device framebuffer dumps (convert, info, pattern) and scene
 * descriptions (scene). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/common.h"
#include "io/atomic.h"
#include "io/fb_dump.h"
#include "io/file.h"
#include "io/scene.h"
#include "platform/mem.h"

static int one_input(const char *verb, const lt_positional *pos, const char *what)
{
    if (pos->count == 0) {
        lt_cli_error(verb, "missing the %s argument", what);
        return -1;
    }
    if (pos->count > 1) {
        lt_cli_error(verb, "expected one %s, got %d arguments", what, pos->count);
        return -1;
    }
    return 0;
}

static int ends_with_ci(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    if (a < b) return 0;
    for (size_t k = 0; k < b; k++) {
        char c = s[a - b + k];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != suf[k]) return 0;
    }
    return 1;
}

static int cmd_convert(int argc, char **argv)
{
    const char *out = NULL;
    double exposure = 0;
    lt_positional pos = {0};
    static const lt_verb_info v = {
        "dump convert", "FILE.raw -o OUT.png|OUT.exr [--exposure E]",
        "Reads a framebuffer dump and its FILE.raw.json sidecar, checks them against each other, and\n"
        "writes a PNG or an EXR (by the extension). rgb565 and rgba8888 hold display sRGB: the PNG\n"
        "gets those values (565 widened to 8 bits), the EXR their sRGB-decoded linear values.\n"
        "rgba16f holds linear radiance: the EXR gets it exactly (half RGBA), the PNG tone-mapped\n"
        "with --exposure.",
        "lutra dump convert frame.raw -o frame.png"};
    const lt_opt opts[] = {{"output", LT_OPT_STRING, &out, "FILE", "output .png or .exr", .shortname = 'o'},
                           {"exposure", LT_OPT_DOUBLE, &exposure, "E", "stops, for rgba16f -> PNG (default 0)",
                            .min = -64, .max = 64},
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (one_input(argv[0], &pos, "FILE.raw") != 0) return 2;
    if (!out) {
        lt_cli_error(argv[0], "missing -o OUT.png|OUT.exr");
        return 2;
    }
    char err[1024];
    if (!ends_with_ci(out, ".png") && !ends_with_ci(out, ".exr")) { /* a usage error: before reading anything */
        lt_cli_error(argv[0], "%s: unknown output type (expected a .png or .exr file)", out);
        return 2;
    }
    const char *outs[1] = {out};
    if (lt_io_check_outputs(outs, 1, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    if (lt_fb_convert(pos.args[0], out, exposure, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    printf("wrote %s\n", out);
    return 0;
}

static int cmd_info(int argc, char **argv)
{
    lt_positional pos = {0};
    static const lt_verb_info v = {"dump info", "FILE.raw",
                                   "Validates a framebuffer dump against its sidecar and prints the layout.", NULL};
    const lt_opt opts[] = {{0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (one_input(argv[0], &pos, "FILE.raw") != 0) return 2;
    lt_fb_info in;
    uint8_t *data;
    char err[1024];
    if (lt_fb_dump_read(pos.args[0], &in, &data, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    lt_free(data);
    const lt_fb_layout *l = lt_fb_format_layout(in.format);
    printf("format:       %s (DRM fourcc %s, %s)\n", lt_fb_format_name(in.format), l->fourcc,
           l->is_half ? "float16 channels" : "unorm channels");
    printf("size:         %dx%d\n", in.width, in.height);
    printf("stride:       %zu bytes (%d bytes per pixel)\n", in.stride, lt_fb_format_bpp(in.format));
    printf("row order:    %s\n", in.bottom_up ? "bottom-up" : "top-down");
    printf("colour space: %s\n", lt_fb_colour_space(in.format));
    printf("exposure:     %g\n", in.exposure);
    printf("written by:   lutra %s\n", in.version);
    return 0;
}

/* A known image for bringing up a display: an HDR ramp 0..8 in red left to right, green 0..1
 * top to bottom, blue a 16-pixel checker of 0 and 0.18 (mid grey). */
static int cmd_pattern(int argc, char **argv)
{
    const char *out = NULL, *format = "rgb565", *rows = "top-down";
    int w = 320, h = 240, stride = 0;
    double exposure = 0;
    static const lt_verb_info v = {
        "dump pattern", "-o FILE.raw [--format F] [--size WxH] [--stride BYTES] [--row-order R] [--exposure E]",
        "Writes a test pattern as a framebuffer dump with its sidecar: red ramps 0..8 (HDR) left to\n"
        "right, green 0..1 top to bottom, blue a 16-pixel checker of 0 and 0.18.",
        "lutra dump pattern --format rgba16f -o p.raw && lutra dump convert p.raw -o p.png"};
    const lt_opt opts[] = {{"output", LT_OPT_STRING, &out, "FILE", "output .raw (FILE.raw.json is written beside it)",
                            .shortname = 'o'},
                           {"format", LT_OPT_CHOICE, &format, "F", LT_FB_FORMAT_CHOICES " (default rgb565)",
                            .choices = LT_FB_FORMAT_CHOICES},
                           {"row-order", LT_OPT_CHOICE, &rows, "R", "top-down (default) or bottom-up (OpenGL's)",
                            .choices = "top-down|bottom-up"},
                           {"size", LT_OPT_SIZE, &w, "WxH", "size (default 320x240)", .dst2 = &h, .max = LT_FB_MAX_DIM},
                           {"stride", LT_OPT_INT, &stride, "BYTES", "row stride (default: tight)", .min = 0,
                            .max = 1 << 20},
                           {"exposure", LT_OPT_DOUBLE, &exposure, "E", "stops before the tone curve", .min = -64,
                            .max = 64},
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (!out) {
        lt_cli_error(argv[0], "missing -o FILE.raw");
        return 2;
    }
    float *px = lt_malloc(16 * (size_t)w * (size_t)h);
    if (!px) {
        lt_cli_error(argv[0], "out of memory for %dx%d", w, h);
        return 1;
    }
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            float *p = px + 4 * ((size_t)y * (size_t)w + (size_t)x);
            p[0] = w > 1 ? 8.0f * (float)x / (float)(w - 1) : 0;
            p[1] = h > 1 ? (float)y / (float)(h - 1) : 0;
            p[2] = ((x / 16 + y / 16) & 1) ? 0.18f : 0.0f;
            p[3] = 1;
        }
    char err[1024];
    lt_fb_write_opts o = {lt_fb_format_parse(format), exposure, (size_t)stride, strcmp(rows, "bottom-up") == 0, NULL};
    rc = lt_fb_dump_write_opts(out, px, w, h, 0, &o, err, sizeof err);
    lt_free(px);
    if (rc != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    printf("wrote %s (+ %s.json)\n", out, out);
    return 0;
}

static int cmd_scene(int argc, char **argv)
{
    int segments = 0, load = 0;
    const char *out = NULL;
    lt_positional pos = {0};
    static const lt_verb_info v = {
        "dump scene", "NAME|FILE [--segments N] [--load] [-o FILE.scene]",
        "Validates a scene (a built-in: chart, bunny, dragon, extremes; or a scene file) and prints it\n"
        "in the scene-file format (docs/scenes.md). --load also loads its meshes, resolves an automatic\n"
        "camera and reports triangle counts on stderr. Built-ins that need the shared data folder\n"
        "look for it in $LUTRA_DATA, <exe>/../../shared/data, then ../shared/data.",
        "lutra dump scene chart -o my.scene"};
    const lt_opt opts[] = {{"segments", LT_OPT_INT, &segments, "N", "sphere segments of chart/extremes (default 32)",
                            .min = 4, .max = 4096, .multiple = 2},
                           {"load", LT_OPT_FLAG, &load, NULL, "load the meshes and frame an automatic camera", .min = 0},
                           {"output", LT_OPT_STRING, &out, "FILE", "write here instead of stdout", .shortname = 'o'},
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (one_input(argv[0], &pos, "scene NAME|FILE") != 0) return 2;
    char err[2048];
    lt_scene sc;
    lt_scene_opts so = {segments, NULL};
    if (lt_scene_load(pos.args[0], &so, &sc, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    if (load) {
        lt_mesh *ms;
        if (lt_scene_meshes_load(&sc, &ms, err, sizeof err) != 0) {
            lt_cli_error(argv[0], "%s", err);
            lt_scene_free(&sc);
            return 1;
        }
        uint64_t tris = 0;
        for (int i = 0; i < sc.ninstances; i++) tris += ms[sc.instances[i].mesh].nt;
        fprintf(stderr, "%s: %d materials, %d meshes, %d instances, %llu triangles\n", sc.name, sc.nmaterials,
                sc.nmeshes, sc.ninstances, (unsigned long long)tris);
        sc.camera.automatic = 0; /* print the framed camera */
        lt_scene_meshes_free(ms, sc.nmeshes);
    }
    if (!out) {
        rc = lt_scene_write(stdout, &sc);
        lt_scene_free(&sc);
        if (rc != 0 || fflush(stdout) != 0) {
            lt_cli_error(argv[0], "write to stdout failed");
            return 1;
        }
        return 0;
    }
    lt_io_atomic a;
    rc = lt_io_atomic_open(&a, out, err, sizeof err);
    if (rc == 0) {
        if (lt_scene_write(a.f, &sc) != 0) {
            snprintf(err, sizeof err, "%s: write failed", out);
            lt_io_atomic_abort(&a);
            rc = -1;
        } else {
            rc = lt_io_atomic_commit(&a, err, sizeof err);
        }
    }
    lt_scene_free(&sc);
    if (rc != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    printf("wrote %s\n", out);
    return 0;
}

int lt_cmd_dump(int argc, char **argv)
{
    static const lt_subverb subs[] = {
        {"convert", cmd_convert, "framebuffer dump (.raw + .raw.json) -> PNG or EXR"},
        {"info", cmd_info, "validate a framebuffer dump against its sidecar and print its layout"},
        {"pattern", cmd_pattern, "write a test pattern as a framebuffer dump (" LT_FB_FORMAT_LIST ")"},
        {"scene", cmd_scene, "validate a scene (built-in or file) and print it in the scene-file format"},
        {0, 0, 0}};
    return lt_cli_subverbs("dump", subs, argc, argv);
}
