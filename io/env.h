/* io/env.h: the environment every verb lights with: a file, or the built-in studio. */
#ifndef LT_IO_ENV_H
#define LT_IO_ENV_H

#include <stddef.h>

#include "io/image.h"

/* spec: NULL, "" or "studio" (the built-in studio at 1024x512), "studio:WxH", "cross:FILE" (a
 * cube-map cross), "cube:PX,NX,PY,NY,PZ,NZ" (six face files; io/env_cube.h: both resampled into a
 * 4n x 2n equirect), or a file path (EXR or .hdr, an equirect). info is filled for files, with
 * format "studio" for the built-in one and "cross" or "cube" for cube maps. A file that is not 2:1
 * is loaded, and the warning of lt_io_env_shape_warning goes to stderr. */
int lt_io_env_load(const char *spec, lt_image *img, lt_io_image_info *info, char *err, size_t errn);

/* lutra reads every environment as an equirectangular map (DESIGN.md Conventions), which is 2:1.
 * Returns 1 and a one-line warning in buf (naming the file, its size and how a 2:1 reading
 * stretches it) when w:h is not 2:1, else 0 (buf ""). */
int lt_io_env_shape_warning(const char *path, int w, int h, char *buf, size_t n);

#endif
