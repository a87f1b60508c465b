/* io/lmap_file.c: .ltlm read/write (format in the header). */
#include "io/lmap_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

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
    /* Everything the header claims is checked against the file before allocating it: a 178-byte
     * file naming 16 levels of 8192^2 would otherwise cost about 900 MB of zeroed memory. */
    uint64_t texels = 0;
    for (uint32_t i = 0; i < levels; i++) texels += (uint64_t)(sizes[i] + 2) * (uint64_t)(sizes[i] + 2);
    uint64_t want = texels * lt_lfmt_bytes((lt_lfmt)fmt);
    if (get64(h + 152) != texels || get64(h + 160) != want) {
        snprintf(err, errn, "%s: header texel count does not match the level sizes", path);
        fclose(f);
        return -1;
    }
    struct stat fs;
    /* only a regular file's size bounds the allocation: a pipe or device could claim 12 GB */
    if (fstat(fileno(f), &fs) != 0 || !S_ISREG(fs.st_mode)) {
        snprintf(err, errn, "%s: not a regular file (an L map is read only from one)", path);
        fclose(f);
        return -1;
    }
    if ((uint64_t)fs.st_size != HDR + want) {
        snprintf(err, errn, "%s: %s data (%llu of %llu bytes after the header)", path,
                 (uint64_t)fs.st_size < HDR + want ? "truncated" : "trailing bytes after the", (unsigned long long)fs.st_size - HDR,
                 (unsigned long long)want);
        fclose(f);
        return -1;
    }
    float rr = getf(h + 20);
    if (!(rr >= 0.0f && rr <= 1.0f)) {
        snprintf(err, errn, "%s: bad header: reflectivity %g is not in [0, 1]", path, (double)rr);
        fclose(f);
        return -1;
    }
    for (uint32_t i = 0; i < levels; i++) {
        float sk = getf(h + 88 + 4 * i);
        if (!(sk >= 0.0f && sk <= 1.0f)) {
            snprintf(err, errn, "%s: bad header: roughness %g of level %u is not in [0, 1]", path, (double)sk, i);
            fclose(f);
            return -1;
        }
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
#ifndef LT_FUZZING /* fuzzing builds skip the checksum so mutations reach the checks after it */
    if (lt_fnv1a64(m->data, bytes) != get64(h + 168)) {
        snprintf(err, errn, "%s: checksum mismatch: the data is corrupt", path);
        lt_lmap_free(m);
        return -1;
    }
#endif
    /* a valid checksum only says the bytes are as written: NaN or negative radiance is refused */
    size_t tb = lt_lfmt_bytes(m->fmt);
    for (size_t i = 0; i < m->texels; i++) {
        float rgb[3];
        lt_lfmt_decode(m->fmt, (const unsigned char *)m->data + i * tb, rgb);
        if (!(rgb[0] >= 0.0f && rgb[1] >= 0.0f && rgb[2] >= 0.0f) || !isfinite(rgb[0] + rgb[1] + rgb[2])) {
            snprintf(err, errn, "%s: texel %zu is not a finite non-negative radiance (%g %g %g)", path, i, (double)rgb[0],
                     (double)rgb[1], (double)rgb[2]);
            lt_lmap_free(m);
            return -1;
        }
    }
    if (kind) *kind = (int)k;
    if (r) *r = getf(h + 20);
    return 0;
}
