/* io/fb_dump.h: the framebuffer as a device would hold it in memory, plus a JSON sidecar.
 *
 *   rgb565   2 bytes/pixel, little-endian u16 = r5 << 11 | g6 << 5 | b5, from the tone-mapped
 *            8-bit sRGB value q (io/tonemap.h) as r5 = round(q * 31 / 255), g6 = round(q * 63 / 255)
 *   rgba8888 4 bytes/pixel R, G, B, A in memory order, tone-mapped 8-bit sRGB, A = 255
 *   rgba16f  8 bytes/pixel, 4 little-endian IEEE binary16 R, G, B, A, linear (not tone-mapped);
 *            round to nearest even; beyond the half range the value saturates to +-65504 (no Inf);
 *            a NaN (which never reaches the framebuffer) would be written as 0
 *
 * Rows are top-down (row 0 first), `stride` bytes apart (>= width * bytes per pixel; padding is
 * zero), and the file is exactly stride * height bytes. FILE.raw gets FILE.raw.json beside it:
 *   {"format": "rgb565", "width": W, "height": H, "stride": S, "bytes_per_pixel": 2,
 *    "byte_order": "little-endian", "row_order": "top-down", "colour_space": "srgb",
 *    "tone_map": "lutra-filmic", "exposure": 0, "lutra_version": "0.1.0"}
 * docs/outputs.md is the full reference. Both files are written atomically (io/atomic.h). */
#ifndef LT_IO_FB_DUMP_H
#define LT_IO_FB_DUMP_H

#include <stddef.h>
#include <stdint.h>

typedef enum lt_fb_format { LT_FB_RGB565 = 1, LT_FB_RGBA8888, LT_FB_RGBA16F } lt_fb_format;

typedef struct lt_fb_info {
    lt_fb_format format;
    int width, height;
    size_t stride;        /* bytes between rows */
    double exposure;      /* stops applied before the tone curve (rgb565, rgba8888) */
    char version[32];     /* lutra version that wrote it */
} lt_fb_info;

#define LT_FB_MAX_DIM 65536

/* "rgb565" | "rgba8888" | "rgba16f" -> format, or 0 when unknown. */
lt_fb_format lt_fb_format_parse(const char *name);
const char *lt_fb_format_name(lt_fb_format f); /* NULL for an invalid value */
int lt_fb_format_bpp(lt_fb_format f);          /* bytes per pixel, 0 for an invalid value */
const char *lt_fb_colour_space(lt_fb_format f); /* "srgb" or "linear" */

/* Encodes a linear RGBA float framebuffer (row 0 at the top, src_stride bytes per row, 0: 16 * w)
 * into dst (dst_stride bytes per row, 0: w * bpp; padding bytes are zeroed). */
void lt_fb_encode(lt_fb_format f, const float *rgba, int w, int h, size_t src_stride, double exposure, uint8_t *dst,
                  size_t dst_stride);
/* One value each, as lt_fb_encode packs them. */
uint16_t lt_fb_pack565(uint8_t r8, uint8_t g8, uint8_t b8);
void lt_fb_unpack565(uint16_t v, uint8_t *r8, uint8_t *g8, uint8_t *b8); /* r8 = round(r5 * 255 / 31), ... */

/* Writes FILE.raw and FILE.raw.json. dst_stride: 0 for tight rows, else >= w * bpp (e.g. a device's
 * row alignment). Returns 0, or -1 with why in err (on failure neither file is left behind). */
int lt_fb_dump_write(const char *path, lt_fb_format f, const float *rgba, int w, int h, size_t src_stride,
                     double exposure, size_t dst_stride, char *err, size_t errn);

/* Parses a sidecar's text (name is used in messages). Validates every field: all of format, width,
 * height, stride, byte_order, colour_space and lutra_version are required; bytes_per_pixel,
 * row_order, tone_map and exposure are optional but must agree; any other key is an error. */
int lt_fb_sidecar_parse(const char *name, const char *json, size_t n, lt_fb_info *info, char *err, size_t errn);
/* The sidecar text for info into buf; returns its length, or -1 when buf is too small. */
int lt_fb_sidecar_format(const lt_fb_info *info, char *buf, size_t n);

/* Reads FILE.raw.json and FILE.raw and checks that the raw size is stride * height. *data is
 * lt_malloc'd (free with lt_free). */
int lt_fb_dump_read(const char *path, lt_fb_info *info, uint8_t **data, char *err, size_t errn);
/* Decodes a dump to linear float RGBA (16 bytes per pixel, tight). rgb565 and rgba8888 decode
 * through the sRGB EOTF (display-linear: the tone curve is not inverted); rgba16f is exact. */
void lt_fb_decode_linear(const lt_fb_info *info, const uint8_t *data, float *rgba);
/* Decodes to 8-bit sRGB RGBA for viewing: rgb565 bits widened, rgba8888 as is, rgba16f tone-mapped
 * with `exposure` stops. */
void lt_fb_decode_srgb8(const lt_fb_info *info, const uint8_t *data, double exposure, uint8_t *rgba8);

/* FILE.raw (+ sidecar) -> out, by out's extension: .png (lt_fb_decode_srgb8) or .exr (half RGBA
 * of lt_fb_decode_linear, through io/exr_write.h). */
int lt_fb_convert(const char *raw_path, const char *out_path, double exposure, char *err, size_t errn);

#endif
