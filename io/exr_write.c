/* io/exr_write.c: OpenEXRCore writer. Each chunk is converted by lutra into the stored type
 * (so no reliance on the library's conversions), then encoded. */
#include "io/exr_write.h"

#include <openexr.h>
#include <stdio.h>
#include <string.h>

#include "platform/mem.h"
#include "tables/env_half.h"

static const char *const comp_names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};

int lt_io_exr_compression_parse(const char *name)
{
    if (!name) return EXR_COMPRESSION_ZIP;
    for (int i = 0; i < 10; i++)
        if (strcmp(name, comp_names[i]) == 0) return i; /* the enum values are the names' order */
    return -1;
}

typedef struct {
    char msg[512];
} errbuf;

static void on_error(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    void *ud = NULL;
    if (exr_get_user_data(ctxt, &ud) == EXR_ERR_SUCCESS && ud)
        snprintf(((errbuf *)ud)->msg, sizeof ((errbuf *)ud)->msg, "%s (%s)", msg ? msg : "", exr_get_error_code_as_string(code));
}

static exr_pixel_type_t ptype(lt_exr_type t)
{
    return t == LT_EXR_HALF ? EXR_PIXEL_HALF : t == LT_EXR_UINT ? EXR_PIXEL_UINT : EXR_PIXEL_FLOAT;
}

/* Converts the chunk's pixels of one channel into dst (packed, stored type). */
static void convert(const lt_exr_channel *c, int w, int x0, int y0, int cw, int chh, uint8_t *dst)
{
    size_t ps = c->pixel_stride ? c->pixel_stride : 4, ls = c->line_stride ? c->line_stride : ps * (size_t)w;
    for (int y = 0; y < chh; y++)
        for (int x = 0; x < cw; x++) {
            const uint8_t *s = (const uint8_t *)c->data + (size_t)(y0 + y) * ls + (size_t)(x0 + x) * ps;
            float f;
            uint32_t u;
            if (c->src_uint) { memcpy(&u, s, 4); f = (float)u; }
            else { memcpy(&f, s, 4); u = f > 0 ? (f < 4294967040.0f ? (uint32_t)f : 0xffffffffu) : 0u; }
            size_t i = (size_t)y * (size_t)cw + (size_t)x;
            if (c->stored == LT_EXR_HALF) { uint16_t hv = lt_half_from_float(f); memcpy(dst + 2 * i, &hv, 2); }
            else if (c->stored == LT_EXR_UINT) memcpy(dst + 4 * i, &u, 4);
            else memcpy(dst + 4 * i, &f, 4);
        }
}

static exr_result_t set_attr(exr_context_t ctxt, int part, const lt_exr_attr *a)
{
    switch (a->kind) {
    case LT_EXR_ATTR_STRING: return exr_attr_set_string(ctxt, part, a->name, a->s ? a->s : "");
    case LT_EXR_ATTR_INT: return exr_attr_set_int(ctxt, part, a->name, a->i);
    case LT_EXR_ATTR_FLOAT: return exr_attr_set_float(ctxt, part, a->name, a->f);
    case LT_EXR_ATTR_V3F: {
        exr_attr_v3f_t v = {.x = a->m[0], .y = a->m[1], .z = a->m[2]};
        return exr_attr_set_v3f(ctxt, part, a->name, &v);
    }
    case LT_EXR_ATTR_M44F: {
        exr_attr_m44f_t m;
        memcpy(m.m, a->m, sizeof m.m);
        return exr_attr_set_m44f(ctxt, part, a->name, &m);
    }
    case LT_EXR_ATTR_ENVMAP: return exr_attr_set_envmap(ctxt, part, a->name, (exr_envmap_t)a->i);
    }
    return EXR_ERR_INVALID_ARGUMENT;
}

int lt_io_write_exr(const char *path, int w, int h, const lt_exr_channel *ch, int nch, const lt_exr_write_opts *o,
                    char *err, size_t errn)
{
    return lt_io_write_exr_attrs(path, w, h, ch, nch, o, NULL, 0, err, errn);
}

int lt_io_write_exr_attrs(const char *path, int w, int h, const lt_exr_channel *ch, int nch, const lt_exr_write_opts *o,
                          const lt_exr_attr *attrs, int nattrs, char *err, size_t errn)
{
    lt_exr_write_opts dflt = {0};
    if (!o) o = &dflt;
    int comp = lt_io_exr_compression_parse(o->compression);
    if (comp < 0) {
        snprintf(err, errn, "%s: unknown EXR compression '%s'", path, o->compression);
        return -1;
    }
    if (comp == EXR_COMPRESSION_DWAA || comp == EXR_COMPRESSION_DWAB) {
        snprintf(err, errn, "%s: OpenEXRCore 3.1 cannot encode %s; use lt_io_write_exr_rgba_half", path, comp_names[comp]);
        return -1;
    }
    if (nattrs < 0 || (nattrs > 0 && !attrs)) {
        snprintf(err, errn, "%s: bad attribute list (%d attributes)", path, nattrs);
        return -1;
    }
    if (w <= 0 || h <= 0 || nch <= 0 || nch > 64) {
        snprintf(err, errn, "%s: bad image (%dx%d, %d channels)", path, w, h, nch);
        return -1;
    }
    char tmp[4200];
    if (lt_io_atomic_tmpname(path, tmp, sizeof tmp) != 0) {
        snprintf(err, errn, "%s: path too long", path);
        return -1;
    }
    errbuf eb = {{0}};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = on_error;
    init.user_data = &eb;
    exr_context_t ctxt = NULL;
    int part = 0;
    const char *stage = "create";
    exr_result_t rc = exr_start_write(&ctxt, tmp, EXR_WRITE_FILE_DIRECTLY, &init);
    uint8_t *bufs[64] = {0};
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int enc_inited = 0;
    if (rc == EXR_ERR_SUCCESS) {
        stage = "header";
        rc = exr_add_part(ctxt, "", o->tile > 0 ? EXR_STORAGE_TILED : EXR_STORAGE_SCANLINE, &part);
    }
    if (rc == EXR_ERR_SUCCESS) rc = exr_initialize_required_attr_simple(ctxt, part, w, h, (exr_compression_t)comp);
    if (rc == EXR_ERR_SUCCESS && (comp == EXR_COMPRESSION_ZIP || comp == EXR_COMPRESSION_ZIPS))
        rc = exr_set_zip_compression_level(ctxt, part, LT_IO_EXR_ZIP_LEVEL);
    if (rc == EXR_ERR_SUCCESS && o->tile > 0)
        rc = exr_set_tile_descriptor(ctxt, part, (uint32_t)o->tile, (uint32_t)o->tile, EXR_TILE_ONE_LEVEL, EXR_TILE_ROUND_DOWN);
    if (rc == EXR_ERR_SUCCESS) stage = "attribute";
    for (int a = 0; a < nattrs && rc == EXR_ERR_SUCCESS; a++) rc = set_attr(ctxt, part, &attrs[a]);
    if (rc == EXR_ERR_SUCCESS) stage = "header";
    for (int c = 0; c < nch && rc == EXR_ERR_SUCCESS; c++)
        rc = exr_add_channel(ctxt, part, ch[c].name, ptype(ch[c].stored), EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1);
    if (rc == EXR_ERR_SUCCESS) rc = exr_write_header(ctxt);
    /* chunk geometry */
    int32_t spc = 1, tw = o->tile, th = o->tile;
    if (rc == EXR_ERR_SUCCESS && o->tile <= 0) rc = exr_get_scanlines_per_chunk(ctxt, part, &spc);
    int cw_max = o->tile > 0 ? tw : w, ch_max = o->tile > 0 ? th : spc;
    for (int c = 0; c < nch && rc == EXR_ERR_SUCCESS; c++) {
        bufs[c] = lt_malloc((size_t)cw_max * (size_t)ch_max * 4);
        if (!bufs[c]) rc = EXR_ERR_OUT_OF_MEMORY;
    }
    int nx = o->tile > 0 ? (w + tw - 1) / tw : 1, ny = o->tile > 0 ? (h + th - 1) / th : (h + spc - 1) / spc;
    for (int cy = 0; cy < ny && rc == EXR_ERR_SUCCESS; cy++)
        for (int cx = 0; cx < nx && rc == EXR_ERR_SUCCESS; cx++) {
            stage = "pixels";
            exr_chunk_info_t ci;
            rc = o->tile > 0 ? exr_write_tile_chunk_info(ctxt, part, cx, cy, 0, 0, &ci)
                             : exr_write_scanline_chunk_info(ctxt, part, cy * spc, &ci);
            if (rc != EXR_ERR_SUCCESS) break;
            rc = enc_inited ? exr_encoding_update(ctxt, part, &ci, &enc) : exr_encoding_initialize(ctxt, part, &ci, &enc);
            if (rc != EXR_ERR_SUCCESS) break;
            int first = !enc_inited;
            enc_inited = 1;
            int x0 = o->tile > 0 ? cx * tw : 0, y0 = o->tile > 0 ? cy * th : cy * spc;
            for (int e = 0; e < enc.channel_count; e++) {
                exr_coding_channel_info_t *ec = &enc.channels[e];
                int k = -1;
                for (int c = 0; c < nch; c++)
                    if (strcmp(ch[c].name, ec->channel_name) == 0) k = c;
                if (k < 0) { rc = EXR_ERR_INVALID_ARGUMENT; break; }
                convert(&ch[k], w, x0, y0, ci.width, ci.height, bufs[k]);
                int bpe = ch[k].stored == LT_EXR_HALF ? 2 : 4;
                ec->encode_from_ptr = bufs[k];
                ec->user_pixel_stride = bpe;
                ec->user_line_stride = bpe * ci.width;
                ec->user_data_type = (uint16_t)ptype(ch[k].stored);
                ec->user_bytes_per_element = (int16_t)bpe;
            }
            if (rc == EXR_ERR_SUCCESS && first) rc = exr_encoding_choose_default_routines(ctxt, part, &enc);
            if (rc == EXR_ERR_SUCCESS) rc = exr_encoding_run(ctxt, part, &enc);
        }
    if (enc_inited) exr_encoding_destroy(ctxt, &enc);
    for (int c = 0; c < nch; c++) lt_free(bufs[c]);
    if (rc == EXR_ERR_SUCCESS) {
        stage = "finish";
        rc = exr_finish(&ctxt);
    } else {
        exr_finish(&ctxt);
    }
    if (rc != EXR_ERR_SUCCESS) {
        snprintf(err, errn, "%s: EXR write failed (%s, %s compression): %s", path, stage, comp_names[comp],
                 eb.msg[0] ? eb.msg : exr_get_default_error_message(rc));
        remove(tmp);
        return -1;
    }
    return lt_io_atomic_rename(tmp, path, err, errn);
}

int lt_io_write_exr_image(const char *path, const lt_image *img, lt_exr_type stored, int with_alpha,
                          const lt_exr_write_opts *o, char *err, size_t errn)
{
    size_t ls = 12 * (size_t)img->w;
    lt_exr_channel c[4] = {
        {"R", stored, 0, img->rgb + 0, 12, ls},
        {"G", stored, 0, img->rgb + 1, 12, ls},
        {"B", stored, 0, img->rgb + 2, 12, ls},
        {"A", stored, 0, NULL, 4, 0},
    };
    float *alpha = NULL;
    if (with_alpha) {
        size_t n = (size_t)img->w * (size_t)img->h;
        alpha = lt_malloc(n * sizeof(float));
        if (!alpha) {
            snprintf(err, errn, "%s: out of memory", path);
            return -1;
        }
        for (size_t i = 0; i < n; i++) alpha[i] = 1.0f;
        c[3].data = alpha;
    }
    int rc = lt_io_write_exr(path, img->w, img->h, c, with_alpha ? 4 : 3, o, err, errn);
    lt_free(alpha);
    return rc;
}
