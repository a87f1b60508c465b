/* io/png.h: an RGBA8 PNG writer (stb_image_write), atomic (temporary name, then rename). Tone
 * mapping is the caller's: this takes display-ready 8-bit pixels, row 0 at the top. */
#ifndef LT_IO_PNG_H
#define LT_IO_PNG_H

#include <stddef.h>
#include <stdint.h>

/* stride: bytes between rows (0: 4*w). Returns 0, or -1 with why in err. */
int lt_io_write_png_rgba8(const char *path, int w, int h, const uint8_t *rgba, size_t stride, char *err, size_t errn);

#endif
