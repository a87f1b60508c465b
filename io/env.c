/* io/env.c: environment selection: file or built-in studio. */
#include "io/env.h"

#include <stdio.h>
#include <string.h>

#include "tables/env_studio.h"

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
    if (!studio) return lt_io_load_image(spec, img, info, err, errn);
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
