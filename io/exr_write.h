/* io/exr_write.h: writing OpenEXR through OpenEXRCore: RGBA plus any named float or uint layers
 * (depth, N.x, id, ...), stored half, float or uint, ZIP by default, scanline or tiled, written to
 * a temporary name and renamed (io/atomic.h). Half storage saturates at +-65504 (never Inf).
 * Channels may come in any order: EXR stores them sorted by name, and they are matched by name. */
#ifndef LT_IO_EXR_WRITE_H
#define LT_IO_EXR_WRITE_H

#include <stddef.h>
#include <stdint.h>

#include "io/atomic.h"
#include "tables/env_image.h"

typedef enum lt_exr_type { LT_EXR_HALF = 1, LT_EXR_FLOAT, LT_EXR_UINT } lt_exr_type;

typedef struct lt_exr_channel {
    const char *name;    /* "R", "G", "B", "A", "depth", "N.x", "id", ... */
    lt_exr_type stored;  /* type in the file */
    int src_uint;        /* 1: the source is uint32_t; 0: float */
    const void *data;    /* the source pixel (0, 0) */
    size_t pixel_stride; /* bytes between pixels (0: 4) */
    size_t line_stride;  /* bytes between rows (0: pixel_stride * w) */
} lt_exr_channel;

/* The deflate level of ZIP and ZIPS. Level 1 instead of OpenEXR's default: chart 1280x720 half
 * RGBA, ZIP, 68 ms and 1.27 MB against 161-204 ms and 1.06 MB (docs/outputs.md has the sweep of
 * every compression and level). */
#define LT_IO_EXR_ZIP_LEVEL 1

/* A header attribute beyond the required ones: metadata such as "software", "lutra:spp", the
 * standard worldToCamera / worldToNDC matrices (m44f) and envmap. */
typedef enum lt_exr_attr_kind {
    LT_EXR_ATTR_STRING = 1, /* .s */
    LT_EXR_ATTR_INT,        /* .i */
    LT_EXR_ATTR_FLOAT,      /* .f */
    LT_EXR_ATTR_V3F,        /* .m[0..2] */
    LT_EXR_ATTR_M44F,       /* .m[0..15], stored as given: OpenEXR (Imath) matrices act on row vectors,
                               so a column-major, column-vector matrix (raster/raster.h) is already
                               in the order OpenEXR stores */
    LT_EXR_ATTR_ENVMAP,     /* .i: 0 latlong, 1 cube (OpenEXR's envmap attribute) */
} lt_exr_attr_kind;

typedef struct lt_exr_attr {
    const char *name;
    lt_exr_attr_kind kind;
    const char *s;
    int i;
    float f;
    float m[16];
} lt_exr_attr;

typedef struct lt_exr_write_opts {
    const char *compression; /* NULL or "zip"; none|rle|zips|zip|piz|pxr24|b44|b44a (dwaa|dwab: see below) */
    int tile;                /* 0: scanline; N: tiled N x N, one level */
} lt_exr_write_opts;

/* Returns 0 or -1 with what/where/why in err. */
int lt_io_write_exr(const char *path, int w, int h, const lt_exr_channel *ch, int nch, const lt_exr_write_opts *o,
                    char *err, size_t errn);
/* The same with extra header attributes (attrs may be NULL when nattrs is 0). */
int lt_io_write_exr_attrs(const char *path, int w, int h, const lt_exr_channel *ch, int nch, const lt_exr_write_opts *o,
                          const lt_exr_attr *attrs, int nattrs, char *err, size_t errn);
/* R, G, B (+ A = 1 when with_alpha) from an lt_image, half or float. */
int lt_io_write_exr_image(const char *path, const lt_image *img, lt_exr_type stored, int with_alpha,
                          const lt_exr_write_opts *o, char *err, size_t errn);
/* Compression name -> OpenEXR enum value (exr_compression_t / IMF_*_COMPRESSION agree), or -1. */
int lt_io_exr_compression_parse(const char *name);

/* RGB half through ImfCRgbaFile (C++), the only writer of DWAA/DWAB here. imf_compression is an
 * IMF_*_COMPRESSION value (lt_io_exr_compression_parse gives it). */
int lt_io_write_exr_rgba_half(const char *path, const lt_image *img, int imf_compression, char *err, size_t errn);

#endif
