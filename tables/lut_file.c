/* tables/lut_file.c: table files, written with plain stdio (temporary name + rename). */
#include "tables/lut_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "platform/mem.h"
#include "shading/fresnel.h"

/* Fuzzing builds (tests/fuzz/run.sh defines LT_FUZZING) skip the two checksum comparisons: a
 * mutated input almost never has matching CRCs, so nothing behind them would be explored.
 * Everything else, the value checks included, runs as in production. */
#ifdef LT_FUZZING
#define CRC_MISMATCH(stored, computed) ((void)(stored), (void)(computed), 0)
#else
#define CRC_MISMATCH(stored, computed) ((stored) != (computed))
#endif

static const char magic[8] = {'L', 'U', 'T', 'R', 'A', 'T', 'A', 'B'};

uint32_t lt_tab_crc32(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return ~c;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16), p[3] = (unsigned char)(v >> 24);
}
static void put64(unsigned char *p, uint64_t v) { put32(p, (uint32_t)v), put32(p + 4, (uint32_t)(v >> 32)); }
static void putf(unsigned char *p, float f)
{
    uint32_t v;
    memcpy(&v, &f, 4);
    put32(p, v);
}
static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static uint64_t get64(const unsigned char *p) { return get32(p) | ((uint64_t)get32(p + 4) << 32); }
static float getf(const unsigned char *p)
{
    uint32_t v = get32(p);
    float f;
    memcpy(&f, &v, 4);
    return f;
}

/* Data in little-endian element order. */
static void data_to_le(const lt_tab *t, unsigned char *out)
{
    size_t es = lt_tab_format_size(t->format);
    for (size_t i = 0; i < t->count; i++) {
        const unsigned char *e = (const unsigned char *)t->data + i * es;
        if (es == 4) {
            uint32_t v;
            memcpy(&v, e, 4);
            put32(out + 4 * i, v);
        } else if (es == 2) {
            uint16_t v;
            memcpy(&v, e, 2);
            out[2 * i] = (unsigned char)v, out[2 * i + 1] = (unsigned char)(v >> 8);
        } else out[i] = e[0];
    }
}

static void data_from_le(lt_tab *t, const unsigned char *in)
{
    size_t es = lt_tab_format_size(t->format);
    for (size_t i = 0; i < t->count; i++) {
        unsigned char *e = (unsigned char *)t->data + i * es;
        if (es == 4) {
            uint32_t v = get32(in + 4 * i);
            memcpy(e, &v, 4);
        } else if (es == 2) {
            uint16_t v = (uint16_t)(in[2 * i] | (in[2 * i + 1] << 8));
            memcpy(e, &v, 2);
        } else e[0] = in[i];
    }
}

/* The domain of each parameter (an axis range or a fixed value), and of every decoded value:
 * the tabulated quantities are albedos and energies, within [0, 1] up to quantisation and
 * quadrature error; LT_TAB_VALUE_MIN..MAX leaves room for that and refuses the absurd. */
static int check_values(const lt_tab *t, char *err, size_t errlen)
{
    static const float phi[LT_P_COUNT] = {1.0f, 1.0f, 1.0f, 1.0f};
    for (int d = 0; d < t->ndims; d++) {
        const lt_tab_axis *a = &t->axis[d];
        if (!(a->lo >= 0.0f && a->hi <= phi[a->param]))
            return snprintf(err, errlen, "axis %d (%s) range %g..%g is outside 0..%g", d, lt_tab_param_name(a->param),
                            (double)a->lo, (double)a->hi, (double)phi[a->param]), -1;
    }
    for (int i = 0; i < LT_P_COUNT; i++)
        if (!(t->fixed[i] >= 0.0f && t->fixed[i] <= phi[i]))
            return snprintf(err, errlen, "fixed %s = %g is outside 0..%g", lt_tab_param_name(i), (double)t->fixed[i],
                            (double)phi[i]), -1;
    if (!isfinite(t->scale) || !isfinite(t->offset) || !(t->scale > 0.0f) || fabsf(t->offset) > LT_TAB_VALUE_MAX ||
        t->scale > 2.0f * LT_TAB_VALUE_MAX)
        return snprintf(err, errlen, "decode scale %g / offset %g is not finite or out of range", (double)t->scale,
                        (double)t->offset), -1;
    for (size_t i = 0; i < t->count; i++) {
        float v = lt_tab_get(t, i);
        if (!(v >= LT_TAB_VALUE_MIN && v <= LT_TAB_VALUE_MAX))
            return snprintf(err, errlen, "element %zu decodes to %g, outside %g..%g (NaN, Inf or not a %s value)", i, (double)v,
                            (double)LT_TAB_VALUE_MIN, (double)LT_TAB_VALUE_MAX, lt_tab_quantity_name(t->quantity)), -1;
    }
    return 0;
}

int lt_tab_encode(const lt_tab *t, void **buf, size_t *len, char *err, size_t errlen)
{
    if (!t->data || t->ndims < 1 || t->ndims > LT_TAB_MAX_DIMS) return snprintf(err, errlen, "table is empty"), -1;
    size_t n = LT_TAB_HEADER_SIZE + t->bytes;
    unsigned char *p = lt_calloc(1, n);
    if (!p) return snprintf(err, errlen, "out of memory (%zu bytes)", n), -1;
    memcpy(p, magic, 8);
    put32(p + 8, LT_TAB_FILE_VERSION);
    p[12] = 0x04, p[13] = 0x03, p[14] = 0x02, p[15] = 0x01;
    put32(p + 16, LT_TAB_HEADER_SIZE);
    put32(p + 20, (uint32_t)t->quantity);
    put32(p + 24, (uint32_t)t->format);
    put32(p + 28, (uint32_t)t->ndims);
    for (int d = 0; d < t->ndims; d++) {
        unsigned char *a = p + 32 + 20 * d;
        put32(a, (uint32_t)t->axis[d].param), put32(a + 4, (uint32_t)t->axis[d].map), put32(a + 8, (uint32_t)t->axis[d].res);
        putf(a + 12, t->axis[d].lo), putf(a + 16, t->axis[d].hi);
    }
    for (int i = 0; i < LT_P_COUNT; i++) putf(p + 112 + 4 * i, t->fixed[i]);
    putf(p + 128, t->scale), putf(p + 132, t->offset);
    put64(p + 136, t->count), put64(p + 144, t->bytes);
    put32(p + 152, LT_TAB_MODEL_VERSION), putf(p + 156, (float)LT_R_MAX);
    data_to_le(t, p + LT_TAB_HEADER_SIZE);
    put32(p + 160, lt_tab_crc32(p + LT_TAB_HEADER_SIZE, t->bytes));
    put32(p + 164, lt_tab_crc32(p, 164));
    *buf = p;
    *len = n;
    return 0;
}

int lt_tab_decode(const void *buf, size_t len, lt_tab *t, char *err, size_t errlen)
{
    const unsigned char *p = buf;
    memset(t, 0, sizeof *t);
    if (len < 16 || memcmp(p, magic, 8) != 0) return snprintf(err, errlen, "not a lutra table file (bad magic)"), -1;
    if (get32(p + 8) != LT_TAB_FILE_VERSION)
        return snprintf(err, errlen, "table file version %u, this build reads version %d", get32(p + 8), LT_TAB_FILE_VERSION), -1;
    if (!(p[12] == 0x04 && p[13] == 0x03 && p[14] == 0x02 && p[15] == 0x01))
        return snprintf(err, errlen, "bad endianness tag %02x %02x %02x %02x (expected little-endian 04 03 02 01)", p[12], p[13], p[14],
                        p[15]), -1;
    if (len < LT_TAB_HEADER_SIZE) return snprintf(err, errlen, "truncated header (%zu of %d bytes)", len, LT_TAB_HEADER_SIZE), -1;
    if (get32(p + 16) != LT_TAB_HEADER_SIZE) return snprintf(err, errlen, "header size %u, expected %d", get32(p + 16), LT_TAB_HEADER_SIZE), -1;
    if (CRC_MISMATCH(get32(p + 164), lt_tab_crc32(p, 164))) return snprintf(err, errlen, "header checksum mismatch (corrupt header)"), -1;
    if (get32(p + 152) != LT_TAB_MODEL_VERSION || getf(p + 156) != (float)LT_R_MAX)
        return snprintf(err, errlen, "model mismatch: baked by model version %u with r clamp %g; this build is version %d with r clamp %g",
                        get32(p + 152), (double)getf(p + 156), LT_TAB_MODEL_VERSION, (double)(float)LT_R_MAX), -1;
    uint32_t q = get32(p + 20), f = get32(p + 24), nd = get32(p + 28);
    if (q >= LT_TQ_COUNT) return snprintf(err, errlen, "unknown quantity %u", q), -1;
    if (f >= LT_TAB_FORMATS) return snprintf(err, errlen, "unknown format %u", f), -1;
    if (nd < 1 || nd > LT_TAB_MAX_DIMS) return snprintf(err, errlen, "bad dimension count %u", nd), -1;
    lt_tab_axis ax[LT_TAB_MAX_DIMS];
    memset(ax, 0, sizeof ax);
    for (uint32_t d = 0; d < nd; d++) {
        const unsigned char *a = p + 32 + 20 * d;
        ax[d].param = (int)get32(a), ax[d].map = (int)get32(a + 4), ax[d].res = (int)get32(a + 8);
        ax[d].lo = getf(a + 12), ax[d].hi = getf(a + 16);
        if (get32(a) >= LT_P_COUNT || get32(a + 4) > LT_MAP_SQUARE_HI || get32(a + 8) < 2 || get32(a + 8) > 65535 || !(ax[d].hi > ax[d].lo))
            return snprintf(err, errlen, "axis %u is invalid (param %u, map %u, res %u)", d, get32(a), get32(a + 4), get32(a + 8)), -1;
    }
    /* the format says unused axis slots are zero: junk there means a writer we do not know */
    for (uint32_t k = 32 + 20 * nd; k < 112; k++)
        if (p[k]) return snprintf(err, errlen, "unused axis %u is not zero (byte %u)", (k - 32) / 20, k), -1;
    uint64_t count = get64(p + 136), bytes = get64(p + 144), want = 1;
    for (uint32_t d = 0; d < nd; d++) want *= (uint64_t)ax[d].res; /* <= 65535^4 < 2^64 */
    if (count != want || bytes != want * lt_tab_format_size((lt_tab_format)f))
        return snprintf(err, errlen, "size mismatch: header says %llu elements / %llu bytes, the axes give %llu / %llu",
                        (unsigned long long)count, (unsigned long long)bytes, (unsigned long long)want,
                        (unsigned long long)(want * lt_tab_format_size((lt_tab_format)f))), -1;
    if ((uint64_t)len < LT_TAB_HEADER_SIZE + bytes) /* before allocating what the header claims */
        return snprintf(err, errlen, "truncated: %zu bytes, expected %llu", len, (unsigned long long)(LT_TAB_HEADER_SIZE + bytes)), -1;
    if (lt_tab_alloc(t, (int)q, (lt_tab_format)f, (int)nd, ax) != 0)
        return snprintf(err, errlen, "table too large or invalid axes"), -1;
    if (count != t->count || bytes != t->bytes) {
        lt_tab_free(t);
        return snprintf(err, errlen, "size mismatch: header says %llu elements / %llu bytes, the axes give %zu / %zu", (unsigned long long)count,
                        (unsigned long long)bytes, t->count, t->bytes), -1;
    }
    if (len < LT_TAB_HEADER_SIZE + t->bytes) {
        size_t need = LT_TAB_HEADER_SIZE + t->bytes;
        lt_tab_free(t);
        return snprintf(err, errlen, "truncated: %zu bytes, expected %zu", len, need), -1;
    }
    if (len > LT_TAB_HEADER_SIZE + t->bytes) {
        size_t need = LT_TAB_HEADER_SIZE + t->bytes;
        lt_tab_free(t);
        return snprintf(err, errlen, "%zu trailing bytes after the data (expected %zu bytes)", len - need, need), -1;
    }
    if (CRC_MISMATCH(get32(p + 160), lt_tab_crc32(p + LT_TAB_HEADER_SIZE, t->bytes))) {
        lt_tab_free(t);
        return snprintf(err, errlen, "data checksum mismatch (corrupt data)"), -1;
    }
    for (int i = 0; i < LT_P_COUNT; i++) t->fixed[i] = getf(p + 112 + 4 * i);
    t->scale = getf(p + 128), t->offset = getf(p + 132);
    data_from_le(t, p + LT_TAB_HEADER_SIZE);
    /* Checksums prove the bytes are as written, not that they make sense: a file made by another
     * tool (or edited and re-summed) must still hold a table the renderer can use. */
    if (check_values(t, err, errlen) != 0) {
        lt_tab_free(t);
        return -1;
    }
    return 0;
}

int lt_tab_write(const char *path, const lt_tab *t, char *err, size_t errlen)
{
    void *buf;
    size_t len;
    if (lt_tab_encode(t, &buf, &len, err, errlen) != 0) return -1;
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) {
        lt_free(buf);
        return snprintf(err, errlen, "%s: path too long", path), -1;
    }
    FILE *f = fopen(tmp, "wb");
    if (!f) {
        lt_free(buf);
        return snprintf(err, errlen, "%s: %s", tmp, strerror(errno)), -1;
    }
    int ok = fwrite(buf, 1, len, f) == len;
    ok &= fflush(f) == 0;
    ok &= fclose(f) == 0;
    lt_free(buf);
    if (!ok || rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        return snprintf(err, errlen, "%s: write failed: %s", path, strerror(e)), -1;
    }
    return 0;
}

/* Reads at most header + the data bytes the header claims (capped at LT_TAB_MAX_BYTES) + 1, so
 * /dev/zero or a huge file cannot grow the buffer: the decoder then names what is wrong. */
int lt_tab_read(const char *path, lt_tab *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "rb");
    if (!f) return snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno)), -1;
    unsigned char head[LT_TAB_HEADER_SIZE];
    size_t len = fread(head, 1, sizeof head, f);
    uint64_t claimed = len == sizeof head ? get64(head + 144) : 0;
    if (claimed > LT_TAB_MAX_BYTES) claimed = 0; /* the decoder reports the size mismatch */
    size_t cap = LT_TAB_HEADER_SIZE + (size_t)claimed + 1;
    /* grow towards cap as bytes arrive: a 168-byte header claiming 2 GiB costs no more than it holds */
    size_t have = cap < ((size_t)1 << 16) ? cap : (size_t)1 << 16;
    unsigned char *buf = lt_malloc(have);
    if (!buf) {
        fclose(f);
        return snprintf(err, errlen, "%s: out of memory (%zu bytes)", path, have), -1;
    }
    memcpy(buf, head, len);
    if (len == sizeof head) {
        for (;;) {
            size_t got = fread(buf + len, 1, have - len, f);
            len += got;
            if (len < have || have == cap) break;
            size_t nh = have * 2 < cap ? have * 2 : cap;
            unsigned char *nb = lt_realloc(buf, nh);
            if (!nb) {
                lt_free(buf);
                fclose(f);
                return snprintf(err, errlen, "%s: out of memory (%zu bytes)", path, nh), -1;
            }
            buf = nb;
            have = nh;
        }
    }
    int rd_err = ferror(f), e = errno;
    fclose(f);
    if (rd_err) {
        lt_free(buf);
        return snprintf(err, errlen, "%s: read error: %s", path, e == EISDIR ? "is a directory, expected a table file" : strerror(e)), -1;
    }
    char why[400];
    int rc = lt_tab_decode(buf, len, t, why, sizeof why);
    lt_free(buf);
    if (rc) snprintf(err, errlen, "%s: %s", path, why);
    return rc;
}
