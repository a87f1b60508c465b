/* io/env.c: environment selection: file or built-in studio. */
#include "io/env.h"

#include <stdio.h>
#include <string.h>

#include "io/env_cube.h"
#include "tables/env_studio.h"

int lt_io_env_shape_warning(const char *path, int w, int h, char *buf, size_t n)
{
    if (n) buf[0] = 0;
    if ((long long)w == 2LL * h) return 0;
    /* an equirect spans 360 x 180 degrees: a texel is square only at 2:1 */
    snprintf(buf, n,
             "%s is %dx%d, not 2:1: it is read as an equirectangular map (360 x 180 degrees), so each texel spans "
             "%.3g x %.3g degrees instead of a square and what it shows is distorted; if it is a cube map, a cross or "
             "a photograph, convert it to a 2:1 latitude-longitude map first",
             path, w, h, 360.0 / w, 180.0 / h);
    return 1;
}

int lt_io_env_load(const char *spec, lt_image *img, lt_io_image_info *info, char *err, size_t errn)
{
    int w = LT_STUDIO_DEFAULT_W, h = LT_STUDIO_DEFAULT_H;
    int studio = !spec || !spec[0] || strcmp(spec, "studio") == 0;
    if (!studio && strncmp(spec, "studio:", 7) == 0) {
        char tail;
        if (sscanf(spec + 7, "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > LT_IMAGE_MAX_DIM || h > LT_IMAGE_MAX_DIM) {
            snprintf(err, errn, "'%s': expected studio:WxH with W, H in 1..%d", spec, LT_IMAGE_MAX_DIM);
            return -1;
        }
        studio = 1;
    }
    if (!studio) {
        int cube = lt_io_env_load_cube(spec, img, err, errn);
        if (cube < 0) return -1;
        if (cube == 0) { /* resampled into a 2:1 equirect: no shape to warn about */
            if (info) {
                memset(info, 0, sizeof *info);
                snprintf(info->format, sizeof info->format, "%s", spec[1] == 'r' ? "cross" : "cube");
                snprintf(info->decoder, sizeof info->decoder, "lutra cube");
                snprintf(info->compression, sizeof info->compression, "none");
                snprintf(info->level_mode, sizeof info->level_mode, "single");
                snprintf(info->channels, sizeof info->channels, "R:float G:float B:float");
                info->w = img->w, info->h = img->h, info->nchannels = 3, info->levels = 1, info->parts = 1;
            }
            return 0;
        }
        if (lt_io_load_image(spec, img, info, err, errn) != 0) return -1;
        char warn[1400];
        if (lt_io_env_shape_warning(spec, img->w, img->h, warn, sizeof warn)) fprintf(stderr, "lutra: warning: %s\n", warn);
        return 0;
    }
    if (lt_env_studio_make(img, w, h) != 0) {
        snprintf(err, errn, "studio %dx%d: too large or out of memory", w, h);
        return -1;
    }
    if (info) {
        memset(info, 0, sizeof *info);
        strcpy(info->format, "studio");
        strcpy(info->decoder, "built-in");
        strcpy(info->compression, "none");
        strcpy(info->level_mode, "single");
        strcpy(info->channels, "R:float G:float B:float");
        info->w = w;
        info->h = h;
        info->nchannels = 3;
        info->levels = 1;
        info->parts = 1;
    }
    return 0;
}
