/* cli/cmd_env_info.c: `lutra env info FILE`. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_env.h"
#include "cli/common.h"
#include "io/env.h"
#include "io/image.h"

int lt_cmd_env_info(int argc, char **argv)
{
    static const lt_verb_info v = {"env info", "FILE",
                                   "Loads an environment map (OpenEXR or Radiance .hdr; cross:FILE or cube:PX,NX,PY,NY,PZ,NZ\n"
                                   "for a cube map) as lutra does and prints its\n"
                                   "size, channels, compression, tiling and levels, the mean and max of R, G and B over\n"
                                   "all pixels of level 0 (after sanitizing), and how many NaN, Inf and negative values\n"
                                   "were replaced.",
                                   "lutra env info ../shared/data/envmaps/venice_sunset_1k_piz_half.exr"};
    const lt_opt opts[] = {{0}};
    lt_positional pos = {0};
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (pos.count != 1) {
        lt_cli_error(argv[0], "expected one FILE, got %d arguments; see 'lutra env info --help'", pos.count);
        return 2;
    }
    lt_image img;
    lt_io_image_info in;
    char err[1024];
    const char *arg = pos.args[0];
    int cube = strncmp(arg, "cross:", 6) == 0 || strncmp(arg, "cube:", 5) == 0;
    if ((cube ? lt_io_env_load(arg, &img, &in, err, sizeof err) : lt_io_load_image(arg, &img, &in, err, sizeof err)) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    double sum[3] = {0, 0, 0}, mx[3] = {0, 0, 0};
    size_t n = (size_t)img.w * (size_t)img.h;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            double x = img.rgb[3 * i + (size_t)c];
            sum[c] += x;
            if (x > mx[c]) mx[c] = x;
        }
    printf("file:        %s\n", pos.args[0]);
    printf("format:      %s (decoded by %s)\n", in.format, in.decoder);
    printf("size:        %dx%d\n", in.w, in.h);
    char warn[1400];
    if (cube)
        printf("projection:  cube map, resampled into this %dx%d equirect (io/env_cube.h)\n", in.w, in.h);
    else if (lt_io_env_shape_warning(pos.args[0], in.w, in.h, warn, sizeof warn)) {
        printf("projection:  not 2:1: lutra would read it as a stretched equirect\n");
        fprintf(stderr, "lutra env info: warning: %s\n", warn);
    } else
        printf("projection:  2:1, read as an equirectangular map (DESIGN.md Conventions)\n");
    printf("channels:    %d: %s%s\n", in.nchannels, in.channels, in.grey ? " (Y read as grey)" : "");
    printf("compression: %s\n", in.compression);
    if (in.tiled) printf("tiling:      tiled %dx%d\n", in.tile_w, in.tile_h);
    else printf("tiling:      scanline\n");
    printf("levels:      %d (%s; level 0 read)\n", in.levels, in.level_mode);
    if (in.parts > 1) printf("parts:       %d (part %d read)\n", in.parts, in.part);
    printf("mean RGB:    %.4f %.4f %.4f\n", sum[0] / (double)n, sum[1] / (double)n, sum[2] / (double)n);
    printf("max RGB:     %.6g %.6g %.6g\n", mx[0], mx[1], mx[2]);
    printf("sanitized:   %llu NaN, %llu +Inf, %llu -Inf, %llu negative\n", (unsigned long long)in.san.nan,
           (unsigned long long)in.san.pos_inf, (unsigned long long)in.san.neg_inf, (unsigned long long)in.san.neg);
    lt_image_free(&img);
    return 0;
}
