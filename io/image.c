/* io/image.c: format dispatch by magic bytes. */
#include "io/image.h"
#include "io/file.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

int lt_io_load_image(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn)
{
    memset(img, 0, sizeof *img);
    /* a directory opens fine on Linux and reads as empty: say what it is */
    if (lt_io_check_input(path, err, errn) != 0) return -1;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errn, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    unsigned char m[10] = {0};
    size_t n = fread(m, 1, sizeof m, f);
    fclose(f);
    if (n >= 4 && m[0] == 0x76 && m[1] == 0x2f && m[2] == 0x31 && m[3] == 0x01)
        return lt_io_load_exr(path, img, info, err, errn);
    if (n >= 2 && m[0] == '#' && m[1] == '?') return lt_io_load_hdr(path, img, info, err, errn);
    snprintf(err, errn, "%s: not an image lutra reads (%s): expected an OpenEXR or Radiance .hdr file", path,
             n < 4 ? "file shorter than 4 bytes" : "unknown magic bytes");
    return -1;
}
