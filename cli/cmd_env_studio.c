/* cli/cmd_env_studio.c: `lutra env studio [--size WxH] -o studio.exr`. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_env.h"
#include "cli/common.h"
#include "io/exr_write.h"
#include "io/file.h"
#include "tables/env_studio.h"

int lt_cmd_env_studio(int argc, char **argv)
{
    int w = LT_STUDIO_DEFAULT_W, h = LT_STUDIO_DEFAULT_H, half = 0;
    const char *out = NULL, *comp = "zip";
    static const lt_verb_info v = {"env studio", "[--size WxH] [--half] [--compression C] -o FILE.exr",
                                   "Writes the built-in procedural studio environment (sky gradient, ground, four\n"
                                   "softboxes of radiance 10..40, a sun of radiance ~5000 and radius 0.75 deg) as an\n"
                                   "equirectangular EXR (float by default, ZIP). It is the default environment of every\n"
                                   "verb; the sun's energy is the same at every size.",
                                   "lutra env studio --size 2048x1024 -o studio.exr"};
    const lt_opt opts[] = {{"size", LT_OPT_SIZE, &w, "WxH", "equirect size (default 1024x512)", .dst2 = &h,
                            .max = LT_IMAGE_MAX_DIM},
                           {"half", LT_OPT_FLAG, &half, NULL, "store half floats (the sun still fits: < 65504)", .min = 0},
                           {"compression", LT_OPT_CHOICE, &comp, "C", "EXR compression (default zip)",
                            .choices = "none|rle|zips|zip|piz|pxr24|b44|b44a"},
                           {"output", LT_OPT_STRING, &out, "FILE", "output EXR", .shortname = 'o'},
                           {0}};
    int rc = lt_opts_parse(&v, opts, argc, argv, NULL);
    if (rc) return rc > 0 ? 0 : 2;
    if (!out) {
        lt_cli_error(argv[0], "missing -o FILE.exr");
        return 2;
    }
    if ((uint64_t)w * (uint64_t)h > LT_IMAGE_MAX_PIXELS) {
        lt_cli_error(argv[0], "bad value '%dx%d' for --size: at most %u pixels (2^28)", w, h, LT_IMAGE_MAX_PIXELS);
        return 2;
    }
    char err[1024];
    const char *outs[1] = {out};
    if (lt_io_check_outputs(outs, 1, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    lt_image img;
    if (lt_env_studio_make(&img, w, h) != 0) {
        lt_cli_error(argv[0], "cannot make a %dx%d studio: out of memory", w, h);
        return 1;
    }
    lt_exr_write_opts o = {comp, 0};
    lt_exr_type t = half ? LT_EXR_HALF : LT_EXR_FLOAT;
    size_t ls = 12 * (size_t)img.w;
    const lt_exr_channel ch[3] = {{"R", t, 0, img.rgb + 0, 12, ls}, {"G", t, 0, img.rgb + 1, 12, ls},
                                  {"B", t, 0, img.rgb + 2, 12, ls}};
    char software[96];
    snprintf(software, sizeof software, "lutra %s (%s)", LT_VERSION, LT_GITREV);
    /* envmap latlong: OpenEXR's latitude-longitude map, whose centre is +z where lutra's is -z
     * (DESIGN.md Conventions): the same image read by an OpenEXR tool is turned 180 degrees about
     * +y, which lutra:envmapConvention says (docs/outputs.md) */
    const lt_exr_attr attrs[] = {
        {.name = "software", .kind = LT_EXR_ATTR_STRING, .s = software},
        {.name = "envmap", .kind = LT_EXR_ATTR_ENVMAP, .i = 0},
        {.name = "lutra:envmapConvention", .kind = LT_EXR_ATTR_STRING,
         .s = "centre -z, +x right of it, top row +y: OpenEXR's latlong turned 180 degrees about +y"},
        {.name = "lutra:environment", .kind = LT_EXR_ATTR_STRING, .s = "studio"},
    };
    rc = lt_io_write_exr_attrs(out, img.w, img.h, ch, 3, &o, attrs, (int)(sizeof attrs / sizeof attrs[0]), err, sizeof err);
    lt_image_free(&img);
    if (rc != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    printf("wrote %s (%dx%d, %s)\n", out, w, h, half ? "half" : "float");
    return 0;
}
