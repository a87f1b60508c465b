/* io/lmap_file.c: .ltlm read/write (format in the header). */
#include "io/lmap_file.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "io/atomic.h"
#include "platform/mem.h"

#define HDR 176
static const char magic[8] = {'L', 'T', 'L', 'M', 'A', 'P', 0, 1};

uint64_t lt_fnv1a64(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 0x100000001b3ull;
    return h;
}

static void put32(unsigned char *b, uint32_t v) { for (int i = 0; i < 4; i++) b[i] = (unsigned char)(v >> (8 * i)); }
static void put64(unsigned char *b, uint64_t v) { for (int i = 0; i < 8; i++) b[i] = (unsigned char)(v >> (8 * i)); }
static uint32_t get32(const unsigned char *b) { uint32_t v = 0; for (int i = 3; i >= 0; i--) v = (v << 8) | b[i]; return v; }
static uint64_t get64(const unsigned char *b) { uint64_t v = 0; for (int i = 7; i >= 0; i--) v = (v << 8) | b[i]; return v; }
static void putf(unsigned char *b, float f) { uint32_t v; memcpy(&v, &f, 4); put32(b, v); }
static float getf(const unsigned char *b) { uint32_t v = get32(b); float f; memcpy(&f, &v, 4); return f; }

int lt_io_write_lmap(const char *path, const lt_lmap *m, int kind, float r, char *err, size_t errn)
{
    unsigned char h[HDR];
    memset(h, 0, sizeof h);
    memcpy(h, magic, 8);
    put32(h + 8, (uint32_t)m->fmt);
    put32(h + 12, (uint32_t)m->levels);
    put32(h + 16, (uint32_t)kind);
    putf(h + 20, r);
    for (int k = 0; k < LT_LMAP_MAX_LEVELS; k++) {
        put32(h + 24 + 4 * k, k < m->levels ? (uint32_t)m->size[k] : 0);
        putf(h + 88 + 4 * k, k < m->levels ? m->s[k] : 0.0f);
    }
    size_t bytes = lt_lmap_bytes(m);
    put64(h + 152, m->texels);
    put64(h + 160, bytes);
    put64(h + 168, lt_fnv1a64(m->data, bytes));
    lt_io_atomic a;
    if (lt_io_atomic_open(&a, path, err, errn) != 0) return -1;
    if (fwrite(h, 1, HDR, a.f) != HDR || fwrite(m->data, 1, bytes, a.f) != bytes) {
        snprintf(err, errn, "%s: write failed: %s", path, strerror(errno));
        lt_io_atomic_abort(&a);
        return -1;
    }
    return lt_io_atomic_commit(&a, err, errn);
}

int lt_io_read_lmap(const char *path, lt_lmap *m, int *kind, float *r, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errn, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    unsigned char h[HDR];
    if (fread(h, 1, HDR, f) != HDR) {
        snprintf(err, errn, "%s: truncated header (%d bytes expected)", path, HDR);
        fclose(f);
        return -1;
    }
    if (memcmp(h, magic, 8) != 0) {
        snprintf(err, errn, "%s: not an L-map file (bad magic or version)", path);
        fclose(f);
        return -1;
    }
    uint32_t fmt = get32(h + 8), levels = get32(h + 12), k = get32(h + 16);
    int sizes[LT_LMAP_MAX_LEVELS];
    if (fmt >= LT_LFMT_COUNT || levels < 1 || levels > LT_LMAP_MAX_LEVELS || k > 2) {
        snprintf(err, errn, "%s: bad header (format %u, levels %u, kind %u)", path, fmt, levels, k);
        fclose(f);
        return -1;
    }
    for (uint32_t i = 0; i < levels; i++) {
        uint32_t s = get32(h + 24 + 4 * i);
        if (s < 1 || s > 8192) {
            snprintf(err, errn, "%s: bad size %u at level %u", path, s, i);
            fclose(f);
            return -1;
        }
        sizes[i] = (int)s;
    }
    if (lt_lmap_alloc(m, (lt_lfmt)fmt, (int)levels, sizes) != 0) {
        snprintf(err, errn, "%s: out of memory", path);
        fclose(f);
        return -1;
    }
    for (uint32_t i = 0; i < levels; i++) m->s[i] = getf(h + 88 + 4 * i);
    size_t bytes = lt_lmap_bytes(m);
    if (get64(h + 152) != m->texels || get64(h + 160) != bytes) {
        snprintf(err, errn, "%s: header texel count does not match the level sizes", path);
        lt_lmap_free(m);
        fclose(f);
        return -1;
    }
    size_t got = fread(m->data, 1, bytes, f);
    fclose(f);
    if (got != bytes) {
        snprintf(err, errn, "%s: truncated data (%zu of %zu bytes)", path, got, bytes);
        lt_lmap_free(m);
        return -1;
    }
    if (lt_fnv1a64(m->data, bytes) != get64(h + 168)) {
        snprintf(err, errn, "%s: checksum mismatch: the data is corrupt", path);
        lt_lmap_free(m);
        return -1;
    }
    if (kind) *kind = (int)k;
    if (r) *r = getf(h + 20);
    return 0;
}
