/* io/env.h: the environment every verb lights with: a file, or the built-in studio. */
#ifndef LT_IO_ENV_H
#define LT_IO_ENV_H

#include <stddef.h>

#include "io/image.h"

/* spec: NULL, "" or "studio" (the built-in studio at 1024x512), "studio:WxH", or a file path
 * (EXR or .hdr). info is filled for files and, with format "studio", for the built-in one. */
int lt_io_env_load(const char *spec, lt_image *img, lt_io_image_info *info, char *err, size_t errn);

#endif
