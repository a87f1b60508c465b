/* io/exr_rgba.c: the OpenEXR C++ library through its C interface (ImfCRgbaFile.h), for DWAA and
 * DWAB, which OpenEXRCore 3.1 neither decodes nor encodes. It reads level 0 as RGBA half (the
 * library turns Y-only and luminance/chroma images into RGB). Exceptions never cross into C: the
 * C interface catches them and returns 0 with ImfErrorMessage(). */
#include <ImfCRgbaFile.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/exr_write.h"
#include "io/image.h"
#include "platform/mem.h"

/* The C++ library allocates each attribute at the size its header declares before reading it,
 * so a few bytes can make it ask for gigabytes (a fuzzer's find: a 1.8 KB file declaring a
 * 1.7 GB string). Core, which read the header first, does not bound them. So every attribute
 * of every header must fit inside the file before the library sees it. Returns 0, or -1 with why. */
static int attrs_fit(const char *path, char *err, size_t errn)
{
    FILE *f = fopen(path, "rb");
    if (!f) return snprintf(err, errn, "%s: cannot open: %s", path, strerror(errno)), -1;
    long total = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    unsigned char v[8];
    int rc = total < 8 || fseek(f, 0, SEEK_SET) != 0 || fread(v, 1, 8, f) != 8 ? -1 : 0;
    const int multipart = (v[5] & 0x10) != 0; /* version flags: bit 12 */
    for (int header = 0; rc == 0; header++) {
        char name[2][256];
        int attrs = 0;
        for (;;) {
            for (int k = 0; k < 2 && rc == 0; k++) { /* the name, then the type */
                int c = 0, n = 0;
                while ((c = fgetc(f)) > 0 && n < 255) name[k][n++] = (char)c;
                name[k][n] = 0;
                if (c != 0) rc = -1; /* end of file, or longer than the format allows */
                if (k == 0 && n == 0) break;
            }
            if (rc != 0 || !name[0][0]) break;
            unsigned char b[4];
            if (fread(b, 1, 4, f) != 4) { rc = -1; break; }
            int32_t size = (int32_t)((uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24);
            long at = ftell(f);
            if (size < 0 || at < 0 || size > total - at || fseek(f, size, SEEK_CUR) != 0) {
                snprintf(err, errn, "%s: corrupt EXR header: attribute '%s' (%s) declares %ld bytes, more than the file holds",
                         path, name[0], name[1], (long)size);
                fclose(f);
                return -1;
            }
            attrs++;
        }
        if (rc != 0 || !multipart || attrs == 0) break; /* one header, or the empty one ending a multi-part list */
    }
    fclose(f);
    if (rc != 0) return snprintf(err, errn, "%s: corrupt EXR header: truncated or malformed attribute list", path), -1;
    return 0;
}

int lt_io_load_exr_rgba(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn)
{
    memset(img, 0, sizeof *img);
    if (attrs_fit(path, err, errn) != 0) return -1;
    ImfInputFile *in = ImfOpenInputFile(path);
    if (!in) {
        snprintf(err, errn, "%s: OpenEXR (ImfCRgbaFile) cannot open: %s", path, ImfErrorMessage());
        return -1;
    }
    int x0, y0, x1, y1;
    ImfHeaderDataWindow(ImfInputHeader(in), &x0, &y0, &x1, &y1);
    int64_t w = (int64_t)x1 - x0 + 1, h = (int64_t)y1 - y0 + 1;
    if (w <= 0 || h <= 0 || w > LT_IMAGE_MAX_DIM || h > LT_IMAGE_MAX_DIM || w * h > (int64_t)LT_IMAGE_MAX_PIXELS) {
        snprintf(err, errn, "%s: data window %lldx%lld is empty or too large", path, (long long)w, (long long)h);
        ImfCloseInputFile(in);
        return -1;
    }
    ImfRgba *buf = lt_malloc((size_t)w * (size_t)h * sizeof(ImfRgba));
    if (!buf || lt_image_alloc(img, (int)w, (int)h) != 0) {
        snprintf(err, errn, "%s: out of memory for %lldx%lld pixels", path, (long long)w, (long long)h);
        lt_free(buf);
        ImfCloseInputFile(in);
        return -1;
    }
    /* The frame buffer base addresses pixel (0, 0) of the data window's coordinate system. */
    uintptr_t base = (uintptr_t)buf - (uintptr_t)((intptr_t)x0 + (intptr_t)y0 * (intptr_t)w) * sizeof(ImfRgba);
    int ok = ImfInputSetFrameBuffer(in, (ImfRgba *)base, 1, (size_t)w) && ImfInputReadPixels(in, y0, y1);
    if (!ok) {
        snprintf(err, errn, "%s: OpenEXR (ImfCRgbaFile) decode failed (scanlines %d..%d): %s", path, y0, y1, ImfErrorMessage());
        lt_free(buf);
        lt_image_free(img);
        ImfCloseInputFile(in);
        return -1;
    }
    ImfCloseInputFile(in);
    size_t n = (size_t)w * (size_t)h;
    for (size_t i = 0; i < n; i++) {
        img->rgb[3 * i + 0] = ImfHalfToFloat(buf[i].r);
        img->rgb[3 * i + 1] = ImfHalfToFloat(buf[i].g);
        img->rgb[3 * i + 2] = ImfHalfToFloat(buf[i].b);
    }
    lt_free(buf);
    if (info) {
        strcpy(info->decoder, "ImfCRgbaFile");
        lt_image_sanitize(img, &info->san);
    } else {
        lt_image_sanitize(img, NULL);
    }
    return 0;
}

int lt_io_write_exr_rgba_half(const char *path, const lt_image *img, int imf_compression, char *err, size_t errn)
{
    ImfHeader *hdr = ImfNewHeader();
    if (!hdr) {
        snprintf(err, errn, "%s: out of memory", path);
        return -1;
    }
    ImfHeaderSetDataWindow(hdr, 0, 0, img->w - 1, img->h - 1);
    ImfHeaderSetDisplayWindow(hdr, 0, 0, img->w - 1, img->h - 1);
    ImfHeaderSetCompression(hdr, imf_compression);
    size_t n = (size_t)img->w * (size_t)img->h;
    ImfRgba *buf = lt_malloc(n * sizeof(ImfRgba));
    if (!buf) {
        ImfDeleteHeader(hdr);
        snprintf(err, errn, "%s: out of memory", path);
        return -1;
    }
    for (size_t i = 0; i < n; i++) {
        ImfFloatToHalf(img->rgb[3 * i + 0], &buf[i].r);
        ImfFloatToHalf(img->rgb[3 * i + 1], &buf[i].g);
        ImfFloatToHalf(img->rgb[3 * i + 2], &buf[i].b);
        ImfFloatToHalf(1.0f, &buf[i].a);
    }
    char tmp[4200];
    if (lt_io_atomic_tmpname(path, tmp, sizeof tmp) != 0) {
        snprintf(err, errn, "%s: path too long", path);
        lt_free(buf);
        ImfDeleteHeader(hdr);
        return -1;
    }
    ImfOutputFile *out = ImfOpenOutputFile(tmp, hdr, IMF_WRITE_RGB);
    ImfDeleteHeader(hdr);
    int ok = out && ImfOutputSetFrameBuffer(out, buf, 1, (size_t)img->w) && ImfOutputWritePixels(out, img->h);
    if (!ok) snprintf(err, errn, "%s: OpenEXR (ImfCRgbaFile) write failed: %s", path, ImfErrorMessage());
    if (out && !ImfCloseOutputFile(out) && ok) {
        snprintf(err, errn, "%s: OpenEXR (ImfCRgbaFile) close failed: %s", path, ImfErrorMessage());
        ok = 0;
    }
    lt_free(buf);
    if (!ok) {
        remove(tmp);
        return -1;
    }
    return lt_io_atomic_rename(tmp, path, err, errn);
}
