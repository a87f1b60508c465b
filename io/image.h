/* io/image.h: loading HDR images (OpenEXR, Radiance .hdr) into the core's lt_image.
 *
 * Every loader sanitizes: NaN, -Inf and negative values become 0, +Inf the largest finite float;
 * each kind is counted in info->san and nothing unsanitized is returned. Errors say what failed,
 * where in the file and why: "<path>: <what> (<where>): <why>". */
#ifndef LT_IO_IMAGE_H
#define LT_IO_IMAGE_H

#include <stddef.h>

#include "tables/env_image.h"

typedef struct lt_io_image_info {
    char format[8];        /* "exr" or "hdr" */
    int w, h;
    int nchannels;         /* channels in the part used (all of them, not only those read) */
    char channels[512];    /* "R:half G:half B:half", in stored order */
    char compression[16];  /* "none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab" */
    int tiled, tile_w, tile_h;
    int levels;            /* stored resolution levels (1 for scanline files); level 0 is read */
    char level_mode[16];   /* "single", "mipmap", "ripmap" */
    int parts, part;       /* parts in the file and the one read */
    int grey;              /* 1 when a Y-only image was read as R = G = B = Y */
    char decoder[16];      /* "OpenEXRCore", "ImfCRgbaFile" (DWAA/DWAB fallback) or "stb_image" */
    lt_sanitize_counts san;
} lt_io_image_info;

/* Loads by content (magic bytes), not by extension. info may be NULL. Returns 0, or -1 with a
 * message in err; *img is then empty and nothing is leaked. */
int lt_io_load_image(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn);

int lt_io_load_exr(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn);
int lt_io_load_hdr(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn);

/* The ImfCRgbaFile (C++ OpenEXR) path: RGBA half of level 0, used for DWAA/DWAB, which
 * OpenEXRCore 3.1 does not decode. Fills img and info->decoder only. */
int lt_io_load_exr_rgba(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn);

#endif
