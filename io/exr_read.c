/* io/exr_read.c: OpenEXR reading through OpenEXRCore (openexr.h).
 *
 * Scanline and tiled parts, any channel type (half, float, uint: converted to float by the
 * library's unpacker), channels found by name (R, G, B in any stored order, or Y alone as grey),
 * level 0 of mip/rip-mapped files. DWAA/DWAB, which Core 3.1 answers with
 * EXR_ERR_FEATURE_NOT_IMPLEMENTED, fall back to ImfCRgbaFile (io/exr_rgba.c). */
#include <openexr.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/image.h"

typedef struct {
    char msg[512];
} exr_errbuf;

static void on_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    void *ud = NULL;
    if (exr_get_user_data(ctxt, &ud) == EXR_ERR_SUCCESS && ud) {
        exr_errbuf *e = ud;
        snprintf(e->msg, sizeof e->msg, "%s (%s)", msg ? msg : "", exr_get_error_code_as_string(code));
    }
}

static const char *comp_name(exr_compression_t c)
{
    switch (c) {
    case EXR_COMPRESSION_NONE: return "none";
    case EXR_COMPRESSION_RLE: return "rle";
    case EXR_COMPRESSION_ZIPS: return "zips";
    case EXR_COMPRESSION_ZIP: return "zip";
    case EXR_COMPRESSION_PIZ: return "piz";
    case EXR_COMPRESSION_PXR24: return "pxr24";
    case EXR_COMPRESSION_B44: return "b44";
    case EXR_COMPRESSION_B44A: return "b44a";
    case EXR_COMPRESSION_DWAA: return "dwaa";
    case EXR_COMPRESSION_DWAB: return "dwab";
    default: return "unknown";
    }
}

static const char *type_name(exr_pixel_type_t t)
{
    return t == EXR_PIXEL_HALF ? "half" : t == EXR_PIXEL_FLOAT ? "float" : t == EXR_PIXEL_UINT ? "uint" : "?";
}

static const char *storage_name(exr_storage_t s)
{
    switch (s) {
    case EXR_STORAGE_SCANLINE: return "scanline";
    case EXR_STORAGE_TILED: return "tiled";
    case EXR_STORAGE_DEEP_SCANLINE: return "deep scanline";
    case EXR_STORAGE_DEEP_TILED: return "deep tiled";
    default: return "unknown storage";
    }
}

/* The most one chunk's packed bytes can expand to under each compression (a little above the
 * codec's true limit: deflate's is 1032:1, RLE's 64:1, B44's 32:3). A header can name a data window
 * of 2^28 pixels in a few bytes; the chunks the file really holds bound what it can decode to. */
static uint64_t max_ratio(exr_compression_t c)
{
    switch (c) {
    case EXR_COMPRESSION_NONE: return 1;
    case EXR_COMPRESSION_RLE: return 130;
    case EXR_COMPRESSION_ZIPS:
    case EXR_COMPRESSION_ZIP: return 1100;
    case EXR_COMPRESSION_PXR24: return 1500;
    case EXR_COMPRESSION_B44:
    case EXR_COMPRESSION_B44A: return 16;
    case EXR_COMPRESSION_PIZ: return 4096;
    default: return (uint64_t)1 << 17; /* DWAA/DWAB: zlib over 8x8 DCT blocks */
    }
}

/* Before allocating the image: every level-0 chunk the data window needs must be in the file's
 * offset table and point inside the file, and their packed bytes must be able to hold the
 * window's pixels. Returns 0, or -1 with the reason in err. */
static int check_chunks(exr_const_context_t ctxt, int part, exr_storage_t st, exr_compression_t comp,
                        const exr_attr_box2i_t *dw, const char *path, const exr_errbuf *eb, char *err, size_t errn)
{
    uint64_t packed = 0, unpacked = 0;
    exr_result_t rc = EXR_ERR_SUCCESS;
    char where[96] = "";
    if (st == EXR_STORAGE_SCANLINE) {
        int32_t spc = 1;
        exr_get_scanlines_per_chunk(ctxt, part, &spc);
        if (spc < 1) spc = 1;
        for (int64_t y = dw->min.y; y <= dw->max.y && rc == EXR_ERR_SUCCESS; y += spc) {
            exr_chunk_info_t ci;
            rc = exr_read_scanline_chunk_info(ctxt, part, (int)y, &ci);
            if (rc != EXR_ERR_SUCCESS) snprintf(where, sizeof where, "scanline chunk at y=%lld", (long long)y);
            else packed += ci.packed_size, unpacked += ci.unpacked_size;
        }
    } else {
        int32_t tw = 0, th = 0, lw = 0, lh = 0;
        if (exr_get_tile_sizes(ctxt, part, 0, 0, &tw, &th) != EXR_ERR_SUCCESS ||
            exr_get_level_sizes(ctxt, part, 0, 0, &lw, &lh) != EXR_ERR_SUCCESS || tw <= 0 || th <= 0 || lw <= 0 || lh <= 0) {
            snprintf(err, errn, "%s: bad tile description (tile %dx%d, level 0 %dx%d)", path, tw, th, lw, lh);
            return -1;
        }
        int ntx = (int)(((int64_t)lw + tw - 1) / tw), nty = (int)(((int64_t)lh + th - 1) / th);
        for (int ty = 0; ty < nty && rc == EXR_ERR_SUCCESS; ty++)
            for (int tx = 0; tx < ntx && rc == EXR_ERR_SUCCESS; tx++) {
                exr_chunk_info_t ci;
                rc = exr_read_tile_chunk_info(ctxt, part, tx, ty, 0, 0, &ci);
                if (rc != EXR_ERR_SUCCESS) snprintf(where, sizeof where, "tile (%d, %d) of %dx%d at level 0", tx, ty, ntx, nty);
                else packed += ci.packed_size, unpacked += ci.unpacked_size;
            }
    }
    if (rc != EXR_ERR_SUCCESS) {
        snprintf(err, errn, "%s: truncated or corrupt EXR: %s is missing or outside the file: %s", path, where,
                 eb->msg[0] ? eb->msg : exr_get_default_error_message(rc));
        return -1;
    }
    uint64_t r = max_ratio(comp);
    if (unpacked > packed * r + 65536) {
        snprintf(err, errn,
                 "%s: truncated or corrupt EXR: the data window needs %llu bytes but its chunks hold %llu bytes, more than "
                 "%s compression can expand (%llu:1)",
                 path, (unsigned long long)unpacked, (unsigned long long)packed, comp_name(comp), (unsigned long long)r);
        return -1;
    }
    return 0;
}

/* Which channel slot a name fills: 0,1,2 = R,G,B; 3 = Y; -1 none. */
static int slot_of(const char *name)
{
    if (strcmp(name, "R") == 0) return 0;
    if (strcmp(name, "G") == 0) return 1;
    if (strcmp(name, "B") == 0) return 2;
    if (strcmp(name, "Y") == 0) return 3;
    return -1;
}

typedef struct {
    int has[4];
    int ok; /* RGB or Y */
} chan_scan;

static chan_scan scan_channels(const exr_attr_chlist_t *cl)
{
    chan_scan s = {{0}, 0};
    for (int i = 0; i < cl->num_channels; i++) {
        int k = slot_of(cl->entries[i].name.str);
        if (k >= 0) s.has[k] = 1;
    }
    s.ok = (s.has[0] && s.has[1] && s.has[2]) || s.has[3];
    return s;
}

/* Decodes one chunk into the interleaved float image. x0, y0: chunk origin relative to the data
 * window. Returns an exr_result_t. */
static exr_result_t decode_chunk(exr_context_t ctxt, int part, const exr_chunk_info_t *ci, exr_decode_pipeline_t *dec,
                                 int *inited, lt_image *img, int x0, int y0, int grey)
{
    exr_result_t rc = *inited ? exr_decoding_update(ctxt, part, ci, dec) : exr_decoding_initialize(ctxt, part, ci, dec);
    if (rc != EXR_ERR_SUCCESS) return rc;
    int first = !*inited;
    *inited = 1;
    if (x0 < 0 || y0 < 0 || x0 + ci->width > img->w || y0 + ci->height > img->h) return EXR_ERR_CORRUPT_CHUNK;
    for (int c = 0; c < dec->channel_count; c++) {
        exr_coding_channel_info_t *ch = &dec->channels[c];
        int k = slot_of(ch->channel_name);
        if (grey) k = (k == 3) ? 0 : -1;
        else if (k == 3) k = -1;
        if (k < 0) {
            ch->decode_to_ptr = NULL;
            continue;
        }
        ch->decode_to_ptr = (uint8_t *)(img->rgb + ((size_t)y0 * (size_t)img->w + (size_t)x0) * 3 + (size_t)k);
        ch->user_pixel_stride = 3 * (int32_t)sizeof(float);
        ch->user_line_stride = 3 * (int32_t)sizeof(float) * img->w;
        ch->user_data_type = EXR_PIXEL_FLOAT;
        ch->user_bytes_per_element = 4;
    }
    if (first) {
        rc = exr_decoding_choose_default_routines(ctxt, part, dec);
        if (rc != EXR_ERR_SUCCESS) return rc;
    }
    return exr_decoding_run(ctxt, part, dec);
}

int lt_io_load_exr(const char *path, lt_image *img, lt_io_image_info *info, char *err, size_t errn)
{
    lt_io_image_info tmpinfo;
    if (!info) info = &tmpinfo;
    memset(info, 0, sizeof *info);
    memset(img, 0, sizeof *img);
    strcpy(info->format, "exr");
    strcpy(info->decoder, "OpenEXRCore");

    exr_errbuf eb = {{0}};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = on_error;
    init.user_data = &eb;
    exr_context_t ctxt = NULL;
    exr_result_t rc = exr_start_read(&ctxt, path, &init);
    if (rc != EXR_ERR_SUCCESS) {
        snprintf(err, errn, "%s: cannot read the EXR header: %s", path, eb.msg[0] ? eb.msg : exr_get_default_error_message(rc));
        exr_finish(&ctxt);
        return -1;
    }
    int nparts = 0;
    exr_get_count(ctxt, &nparts);
    info->parts = nparts;
    /* Pick the first part that is not deep and has R,G,B or Y; remember why others were refused. */
    int part = -1;
    char why[256] = "";
    for (int p = 0; p < nparts && part < 0; p++) {
        exr_storage_t st;
        const exr_attr_chlist_t *cl = NULL;
        if (exr_get_storage(ctxt, p, &st) != EXR_ERR_SUCCESS || exr_get_channels(ctxt, p, &cl) != EXR_ERR_SUCCESS || !cl) {
            snprintf(why, sizeof why, "part %d has no readable storage type or channel list", p);
            continue;
        }
        if (st == EXR_STORAGE_DEEP_SCANLINE || st == EXR_STORAGE_DEEP_TILED) {
            if (!why[0]) snprintf(why, sizeof why, "part %d holds deep data (%s), which lutra does not read", p, storage_name(st));
            continue;
        }
        if (!scan_channels(cl).ok) {
            if (!why[0]) {
                size_t o = (size_t)snprintf(why, sizeof why, "part %d has no R,G,B or Y channel (it has:", p);
                for (int i = 0; i < cl->num_channels && o < sizeof why - 8; i++)
                    o += (size_t)snprintf(why + o, sizeof why - o, " %s", cl->entries[i].name.str);
                if (o < sizeof why - 2) snprintf(why + o, sizeof why - o, ")");
            }
            continue;
        }
        part = p;
    }
    if (part < 0) {
        snprintf(err, errn, "%s: no usable image part (%d part%s): %s", path, nparts, nparts == 1 ? "" : "s",
                 why[0] ? why : "empty file");
        exr_finish(&ctxt);
        return -1;
    }
    info->part = part;

    exr_storage_t st;
    exr_get_storage(ctxt, part, &st);
    const exr_attr_chlist_t *cl = NULL;
    exr_get_channels(ctxt, part, &cl);
    chan_scan cs = scan_channels(cl);
    int grey = !(cs.has[0] && cs.has[1] && cs.has[2]);
    info->grey = grey;
    info->nchannels = cl->num_channels;
    {
        size_t o = 0;
        for (int i = 0; i < cl->num_channels && o < sizeof info->channels - 40; i++)
            o += (size_t)snprintf(info->channels + o, sizeof info->channels - o, "%s%s:%s", i ? " " : "",
                                  cl->entries[i].name.str, type_name(cl->entries[i].pixel_type));
    }
    for (int i = 0; i < cl->num_channels; i++) {
        int k = slot_of(cl->entries[i].name.str);
        if (k < 0 || (grey ? k != 3 : k == 3)) continue;
        if (cl->entries[i].x_sampling != 1 || cl->entries[i].y_sampling != 1) {
            snprintf(err, errn, "%s: channel %s is subsampled (%dx%d), which lutra does not read", path,
                     cl->entries[i].name.str, cl->entries[i].x_sampling, cl->entries[i].y_sampling);
            exr_finish(&ctxt);
            return -1;
        }
    }
    exr_compression_t comp = EXR_COMPRESSION_NONE;
    exr_get_compression(ctxt, part, &comp);
    snprintf(info->compression, sizeof info->compression, "%s", comp_name(comp));
    exr_attr_box2i_t dw;
    if (exr_get_data_window(ctxt, part, &dw) != EXR_ERR_SUCCESS) {
        snprintf(err, errn, "%s: no data window in part %d", path, part);
        exr_finish(&ctxt);
        return -1;
    }
    int64_t w64 = (int64_t)dw.max.x - dw.min.x + 1, h64 = (int64_t)dw.max.y - dw.min.y + 1;
    info->levels = 1;
    strcpy(info->level_mode, "single");
    if (st == EXR_STORAGE_TILED) {
        uint32_t tx = 0, ty = 0;
        exr_tile_level_mode_t lm = EXR_TILE_ONE_LEVEL;
        exr_tile_round_mode_t rm = EXR_TILE_ROUND_DOWN;
        exr_get_tile_descriptor(ctxt, part, &tx, &ty, &lm, &rm);
        info->tiled = 1;
        info->tile_w = (int)tx;
        info->tile_h = (int)ty;
        int32_t lx = 1, ly = 1;
        exr_get_tile_levels(ctxt, part, &lx, &ly);
        info->levels = lm == EXR_TILE_RIPMAP_LEVELS ? (int)(lx * ly) : (int)lx;
        strcpy(info->level_mode, lm == EXR_TILE_MIPMAP_LEVELS ? "mipmap" : lm == EXR_TILE_RIPMAP_LEVELS ? "ripmap" : "single");
    }
    if (w64 <= 0 || h64 <= 0 || w64 > LT_IMAGE_MAX_DIM || h64 > LT_IMAGE_MAX_DIM || w64 * h64 > (int64_t)LT_IMAGE_MAX_PIXELS) {
        snprintf(err, errn, "%s: data window %lldx%lld is empty or larger than lutra accepts (%d per side, %u pixels)", path,
                 (long long)w64, (long long)h64, LT_IMAGE_MAX_DIM, LT_IMAGE_MAX_PIXELS);
        exr_finish(&ctxt);
        return -1;
    }
    info->w = (int)w64;
    info->h = (int)h64;
    if (check_chunks(ctxt, part, st, comp, &dw, path, &eb, err, errn) != 0) {
        exr_finish(&ctxt);
        return -1;
    }
    if (comp == EXR_COMPRESSION_DWAA || comp == EXR_COMPRESSION_DWAB) {
        /* Core 3.1 has no DWA codec: go straight to the C++ library. */
        exr_finish(&ctxt);
        return lt_io_load_exr_rgba(path, img, info, err, errn);
    }
    if (lt_image_alloc(img, info->w, info->h) != 0) {
        snprintf(err, errn, "%s: out of memory for %dx%d pixels", path, info->w, info->h);
        exr_finish(&ctxt);
        return -1;
    }

    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    int inited = 0;
    char where[96] = "";
    rc = EXR_ERR_SUCCESS;
    if (st == EXR_STORAGE_SCANLINE) {
        int32_t spc = 1;
        exr_get_scanlines_per_chunk(ctxt, part, &spc);
        if (spc < 1) spc = 1;
        for (int64_t y = dw.min.y; y <= dw.max.y && rc == EXR_ERR_SUCCESS; y += spc) {
            exr_chunk_info_t ci;
            snprintf(where, sizeof where, "scanline chunk at y=%lld of %lld..%d", (long long)y, (long long)dw.min.y, dw.max.y);
            rc = exr_read_scanline_chunk_info(ctxt, part, (int)y, &ci);
            if (rc == EXR_ERR_SUCCESS)
                rc = decode_chunk(ctxt, part, &ci, &dec, &inited, img, ci.start_x - dw.min.x, ci.start_y - dw.min.y, grey);
        }
    } else {
        int32_t tw = 0, th = 0, lw = 0, lh = 0;
        exr_get_tile_sizes(ctxt, part, 0, 0, &tw, &th);
        exr_get_level_sizes(ctxt, part, 0, 0, &lw, &lh);
        if (tw <= 0 || th <= 0 || lw != info->w || lh != info->h) {
            snprintf(err, errn, "%s: bad tile description (tile %dx%d, level 0 %dx%d)", path, tw, th, lw, lh);
            lt_image_free(img);
            exr_finish(&ctxt);
            return -1;
        }
        int ntx = (lw + tw - 1) / tw, nty = (lh + th - 1) / th;
        for (int ty = 0; ty < nty && rc == EXR_ERR_SUCCESS; ty++)
            for (int tx = 0; tx < ntx && rc == EXR_ERR_SUCCESS; tx++) {
                exr_chunk_info_t ci;
                snprintf(where, sizeof where, "tile (%d, %d) of %dx%d at level 0", tx, ty, ntx, nty);
                rc = exr_read_tile_chunk_info(ctxt, part, tx, ty, 0, 0, &ci);
                if (rc == EXR_ERR_SUCCESS) rc = decode_chunk(ctxt, part, &ci, &dec, &inited, img, tx * tw, ty * th, grey);
            }
    }
    if (inited) exr_decoding_destroy(ctxt, &dec);
    exr_finish(&ctxt);
    if (rc == EXR_ERR_FEATURE_NOT_IMPLEMENTED) {
        lt_image_free(img);
        return lt_io_load_exr_rgba(path, img, info, err, errn);
    }
    if (rc != EXR_ERR_SUCCESS) {
        snprintf(err, errn, "%s: EXR decode failed (%s, %s compression): %s", path, where, info->compression,
                 eb.msg[0] ? eb.msg : exr_get_default_error_message(rc));
        lt_image_free(img);
        return -1;
    }
    if (grey) {
        size_t n = (size_t)img->w * (size_t)img->h;
        for (size_t i = 0; i < n; i++) img->rgb[3 * i + 1] = img->rgb[3 * i + 2] = img->rgb[3 * i];
    }
    lt_image_sanitize(img, &info->san);
    return 0;
}
