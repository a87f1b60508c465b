/* io/fb_dump.h: the framebuffer as a device would hold it in memory, plus a JSON sidecar that
 * describes it fully enough for a reader that knows nothing of lutra.
 *
 * Each pixel is one little-endian word of bytes_per_pixel bytes (the DRM convention: a DRM fourcc
 * names the word, "[31:0] A:B:G:R" is AB24); each channel is (word >> shift) & (2^bits - 1):
 *   format    fourcc  bytes  in memory      channels
 *   rgb565    RG16    2      word           R 11:5  G 5:6  B 0:5      unorm, tone-mapped sRGB
 *   rgba8888  AB24    4      R G B A        R 0:8 G 8:8 B 16:8 A 24:8  (A = 255)
 *   bgra8888  AR24    4      B G R A        B 0 G 8 R 16 A 24
 *   argb8888  BA24    4      A R G B        A 0 R 8 G 16 B 24
 *   rgb888    BG24    3      R G B          R 0 G 8 B 16
 *   bgr888    RG24    3      B G R          B 0 G 8 R 16
 *   rgba16f   AB4H    8      R G B A        IEEE binary16 each, linear (not tone-mapped); round
 *                                           to nearest even, saturating at +-65504 (no Inf)
 * The names are lutra's and OSMesa's (memory byte order); the fourcc is the standard name.
 * unorm channels come from the tone-mapped 8-bit sRGB q (io/tonemap.h) as round(q (2^bits - 1) / 255).
 *
 * Rows are `stride` bytes apart (>= width * bytes per pixel; padding is zero), top-down (row 0
 * of the image first) or bottom-up (OpenGL's order: the image's last row first), and the file
 * is exactly stride * height bytes. FILE.raw gets FILE.raw.json beside it (docs/outputs.md shows
 * one): format, drm_fourcc, size, stride, byte and row order, each channel's shift, bits and mask,
 * colour space, tone curve and its parameters, and the lutra/machine/scene block of io/json.h.
 * Both files are written atomically (io/atomic.h). */
#ifndef LT_IO_FB_DUMP_H
#define LT_IO_FB_DUMP_H

#include <stddef.h>
#include <stdint.h>

typedef enum lt_fb_format {
    LT_FB_RGB565 = 1,
    LT_FB_RGBA8888,
    LT_FB_RGBA16F,
    LT_FB_BGRA8888,
    LT_FB_ARGB8888,
    LT_FB_RGB888,
    LT_FB_BGR888,
    LT_FB_FORMAT_END /* one past the last */
} lt_fb_format;

/* Every format name, '|'-separated (for option choices), and in prose for messages. */
#define LT_FB_FORMAT_CHOICES "rgb565|rgba8888|bgra8888|argb8888|rgb888|bgr888|rgba16f"
#define LT_FB_FORMAT_LIST "rgb565, rgba8888, bgra8888, argb8888, rgb888, bgr888 or rgba16f"

/* Where a channel lives in the pixel word: (word >> shift) & ((1 << bits) - 1); bits 0: absent. */
typedef struct lt_fb_layout {
    int shift[4], bits[4]; /* R, G, B, A */
    int is_half;           /* channels are IEEE binary16 (else unsigned normalised integers) */
    const char *fourcc;    /* the DRM fourcc */
} lt_fb_layout;

typedef struct lt_fb_info {
    lt_fb_format format;
    int width, height;
    size_t stride;        /* bytes between rows */
    double exposure;      /* stops applied before the tone curve (the unorm formats) */
    int bottom_up;        /* rows stored last row first */
    char version[32];     /* lutra version that wrote it */
} lt_fb_info;

#define LT_FB_MAX_DIM 65536

/* "rgb565" | "rgba8888" | "rgba16f" -> format, or 0 when unknown. */
lt_fb_format lt_fb_format_parse(const char *name);
const char *lt_fb_format_name(lt_fb_format f); /* NULL for an invalid value */
int lt_fb_format_bpp(lt_fb_format f);          /* bytes per pixel, 0 for an invalid value */
const char *lt_fb_colour_space(lt_fb_format f); /* "srgb" or "linear" */
const lt_fb_layout *lt_fb_format_layout(lt_fb_format f); /* NULL for an invalid value */

/* Encodes a linear RGBA float framebuffer (row 0 at the top, src_stride bytes per row, 0: 16 * w)
 * into dst (dst_stride bytes per row, 0: w * bpp; padding bytes are zeroed). */
void lt_fb_encode(lt_fb_format f, const float *rgba, int w, int h, size_t src_stride, double exposure, uint8_t *dst,
                  size_t dst_stride);
/* One value each, as lt_fb_encode packs them. */
uint16_t lt_fb_pack565(uint8_t r8, uint8_t g8, uint8_t b8);
void lt_fb_unpack565(uint16_t v, uint8_t *r8, uint8_t *g8, uint8_t *b8); /* r8 = round(r5 * 255 / 31), ... */

/* Writes FILE.raw and FILE.raw.json, top-down. dst_stride: 0 for tight rows, else >= w * bpp (e.g.
 * a device's row alignment). Returns 0, or -1 with why in err (on failure neither file is left
 * behind). */
int lt_fb_dump_write(const char *path, lt_fb_format f, const float *rgba, int w, int h, size_t src_stride,
                     double exposure, size_t dst_stride, char *err, size_t errn);

struct lt_json_meta_info;
typedef struct lt_fb_write_opts {
    lt_fb_format format;
    double exposure;
    size_t stride;    /* 0: tight */
    int bottom_up;    /* store the last row first */
    const struct lt_json_meta_info *meta; /* scene, environment, threads for the sidecar (may be NULL) */
} lt_fb_write_opts;
/* The same with every option. */
int lt_fb_dump_write_opts(const char *path, const float *rgba, int w, int h, size_t src_stride,
                          const lt_fb_write_opts *o, char *err, size_t errn);

/* Parses a sidecar's text (name is used in messages). Validates every field: all of format, width,
 * height, stride, byte_order, colour_space and lutra_version are required; schema, drm_fourcc,
 * bytes_per_pixel, component_type, row_order, tone_map and exposure are optional but must agree;
 * channels, tone_curve and lutra are descriptions for other readers, checked only as JSON; any
 * other key is an error. Sidecars of lutra 0.1.0 (no schema) parse as they did. */
int lt_fb_sidecar_parse(const char *name, const char *json, size_t n, lt_fb_info *info, char *err, size_t errn);
/* The sidecar text for info into buf; returns its length, or -1 when buf is too small. */
int lt_fb_sidecar_format(const lt_fb_info *info, char *buf, size_t n);
/* The same with the scene/environment block of meta (NULL: none known). */
int lt_fb_sidecar_format_meta(const lt_fb_info *info, const struct lt_json_meta_info *meta, char *buf, size_t n);

/* Reads FILE.raw.json and FILE.raw and checks that the raw size is stride * height. *data is
 * lt_malloc'd (free with lt_free). */
int lt_fb_dump_read(const char *path, lt_fb_info *info, uint8_t **data, char *err, size_t errn);
/* Decodes a dump to linear float RGBA (16 bytes per pixel, tight, row 0 at the top whatever the
 * dump's row order). The unorm formats decode through the sRGB EOTF (display-linear: the tone
 * curve is not inverted); rgba16f is exact. */
void lt_fb_decode_linear(const lt_fb_info *info, const uint8_t *data, float *rgba);
/* Decodes to 8-bit sRGB RGBA for viewing (row 0 at the top): unorm channels widened to 8 bits
 * (round(v 255 / (2^bits - 1)), a missing alpha 255), rgba16f tone-mapped with `exposure` stops. */
void lt_fb_decode_srgb8(const lt_fb_info *info, const uint8_t *data, double exposure, uint8_t *rgba8);

/* FILE.raw (+ sidecar) -> out, by out's extension: .png (lt_fb_decode_srgb8) or .exr (half RGBA
 * of lt_fb_decode_linear, through io/exr_write.h). */
int lt_fb_convert(const char *raw_path, const char *out_path, double exposure, char *err, size_t errn);

#endif
