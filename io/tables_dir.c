/* io/tables_dir.c: io/tables_dir.h (docs/tables-format.md is the layout). */
#include "io/tables_dir.h"

#include <stdio.h>
#include <string.h>

#include "io/atomic.h"
#include "io/file.h"
#include "platform/mem.h"

/* Fuzzing builds (tests/fuzz/run.sh defines LT_FUZZING) skip the checksum comparisons, as
 * tables/lut_file.c does: a mutated input almost never matches them. */
#ifdef LT_FUZZING
#define SUM_MISMATCH(stored, computed) ((void)(stored), (void)(computed), 0)
#else
#define SUM_MISMATCH(stored, computed) ((stored) != (computed))
#endif

static const char magic[8] = {'L', 'U', 'T', 'R', 'A', 'S', 'E', 'T'};

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16), p[3] = (unsigned char)(v >> 24);
}
static void put64(unsigned char *p, uint64_t v) { put32(p, (uint32_t)v), put32(p + 4, (uint32_t)(v >> 32)); }
static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static uint64_t get64(const unsigned char *p) { return get32(p) | ((uint64_t)get32(p + 4) << 32); }

static int host_le(void)
{
    const uint32_t one = 1;
    unsigned char c;
    memcpy(&c, &one, 1);
    return c == 1;
}

typedef struct fnv {
    uint64_t h;
} fnv;
static void fnv_init(fnv *f) { f->h = 0xcbf29ce484222325ull; }
static void fnv_add(fnv *f, const void *data, size_t n)
{
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) f->h = (f->h ^ p[i]) * 0x100000001b3ull;
}
static void fnv_u32(fnv *f, uint32_t v)
{
    unsigned char b[4];
    put32(b, v);
    fnv_add(f, b, 4);
}
static void fnv_f32(fnv *f, float x)
{
    uint32_t v;
    memcpy(&v, &x, 4);
    fnv_u32(f, v);
}

uint64_t lt_tables_hash_materials(const lt_material *m, int n)
{
    fnv f;
    fnv_init(&f);
    fnv_u32(&f, (uint32_t)n);
    for (int i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++) fnv_f32(&f, m[i].rho[c]);
        fnv_f32(&f, m[i].s);
        for (int c = 0; c < 3; c++) fnv_f32(&f, m[i].r[c]);
        for (int c = 0; c < 3; c++) fnv_f32(&f, m[i].g[c]);
    }
    return f.h;
}

uint64_t lt_tables_hash_env(const lt_image *env)
{
    fnv f;
    fnv_init(&f);
    fnv_u32(&f, (uint32_t)env->w);
    fnv_u32(&f, (uint32_t)env->h);
    size_t n = (size_t)env->w * (size_t)env->h * 3;
    if (host_le())
        fnv_add(&f, env->rgb, n * sizeof(float));
    else
        for (size_t i = 0; i < n; i++) fnv_f32(&f, env->rgb[i]);
    return f.h;
}

const char *lt_tables_reflect_name(int r)
{
    static const char *const n[] = {"taps", "mirror", "dominant", "centroid", "width"}; /* lt_si_reflect */
    return (unsigned)r < sizeof n / sizeof n[0] ? n[r] : "?";
}

const char *lt_tables_code_version(void) { return "lutra " LT_VERSION " (" LT_GITREV ")"; }

int lt_tables_file(char *out, size_t n, const char *dir, const char *path_name)
{
    int w = snprintf(out, n, "%s/%s.ltset", dir, path_name);
    return w < 0 || (size_t)w >= n ? -1 : 0;
}

static size_t align64(size_t x) { return (x + 63) & ~(size_t)63; }

/* Element i of a blob as little-endian bytes into p. */
static void elem_le(const lt_blob *b, size_t i, unsigned char *p)
{
    if (b->type == LT_BLOB_U16) {
        uint16_t v;
        memcpy(&v, (const unsigned char *)b->data + 2 * i, 2);
        p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8);
    } else {
        uint32_t v;
        memcpy(&v, (const unsigned char *)b->data + 4 * i, 4);
        put32(p, v);
    }
}

int lt_tables_write(const char *file, const lt_tables_key *k, const lt_blobs *b, char *err, size_t errn)
{
    size_t dir_end = LT_TABLES_HEADER_SIZE + (size_t)b->n * LT_TABLES_ENTRY_SIZE, at = align64(dir_end);
    size_t offs[LT_BLOB_MAX];
    for (int i = 0; i < b->n; i++) {
        offs[i] = at;
        at = align64(at + b->b[i].bytes);
    }
    if (at > LT_TABLES_MAX_BYTES) return snprintf(err, errn, "%s: the set would be %zu bytes (at most %zu)", file, at, LT_TABLES_MAX_BYTES), -1;
    unsigned char *buf = lt_calloc(at, 1);
    if (!buf) return snprintf(err, errn, "%s: out of memory", file), -1;
    memcpy(buf, magic, 8);
    put32(buf + 8, LT_TABLES_FILE_VERSION);
    put32(buf + 12, 0x01020304u);
    put32(buf + 16, LT_TABLES_HEADER_SIZE);
    put32(buf + 20, (uint32_t)b->n);
    snprintf((char *)buf + 24, 16, "%s", k->path);
    put32(buf + 40, (uint32_t)k->mu_res);
    put32(buf + 44, (uint32_t)k->lspec_size);
    put32(buf + 48, (uint32_t)k->reflect);
    put32(buf + 52, LT_TABLES_ENTRY_SIZE);
    put64(buf + 56, k->mat_hash);
    put64(buf + 64, k->env_hash);
    snprintf((char *)buf + 72, 64, "%s", k->code);
    put64(buf + 136, (uint64_t)at);
    put32(buf + 144, (uint32_t)k->lfmt);
    put32(buf + 148, (uint32_t)k->model);
    put32(buf + 152, (uint32_t)k->diffuse);
    for (int i = 0; i < b->n; i++) {
        const lt_blob *bl = &b->b[i];
        unsigned char *e = buf + LT_TABLES_HEADER_SIZE + (size_t)i * LT_TABLES_ENTRY_SIZE, *d = buf + offs[i];
        snprintf((char *)e, LT_BLOB_NAME_MAX, "%s", bl->name);
        put32(e + 32, (uint32_t)bl->type);
        put32(e + 36, bl->dims[0]);
        put32(e + 40, bl->dims[1]);
        put32(e + 44, bl->count);
        put64(e + 48, (uint64_t)offs[i]);
        put64(e + 56, (uint64_t)bl->bytes);
        size_t es = lt_blob_elem_size(bl->type);
        for (size_t j = 0; j < bl->count; j++) elem_le(bl, j, d + j * es);
        fnv f;
        fnv_init(&f);
        fnv_add(&f, d, bl->bytes);
        put64(e + 64, f.h);
    }
    fnv f;
    fnv_init(&f);
    fnv_add(&f, buf, 248);
    fnv_add(&f, buf + LT_TABLES_HEADER_SIZE, dir_end - LT_TABLES_HEADER_SIZE);
    put64(buf + 248, f.h);
    int rc = lt_io_atomic_write_file(file, buf, at, err, errn);
    lt_free(buf);
    return rc;
}

static int bad(char *err, size_t errn, const char *file, const char *why)
{
    snprintf(err, errn, "%s: %s", file, why);
    return -1;
}

int lt_tables_read(const char *file, lt_tables_key *k, lt_blobs *b, void **bufp, char *err, size_t errn)
{
    memset(k, 0, sizeof *k);
    memset(b, 0, sizeof *b);
    *bufp = NULL;
    size_t n;
    unsigned char *buf = lt_io_read_file(file, LT_TABLES_MAX_BYTES, "tables file", &n, err, errn);
    if (!buf) return -1;
    const char *why = NULL;
    if (n < 8 || memcmp(buf, magic, 8) != 0) why = "not a lutra tables file (no LUTRASET magic)";
    else if (n < LT_TABLES_HEADER_SIZE) why = "truncated (shorter than the 256-byte header)";
    else if (get32(buf + 8) != LT_TABLES_FILE_VERSION) why = "unsupported file version (this lutra reads version 1)";
    else if (get32(buf + 12) != 0x01020304u) why = "bad endian tag (the file is not little-endian lutra)";
    else if (get32(buf + 16) != LT_TABLES_HEADER_SIZE || get32(buf + 52) != LT_TABLES_ENTRY_SIZE) why = "bad header or entry size";
    else if (get32(buf + 20) > LT_BLOB_MAX) why = "too many blobs";
    else if (get64(buf + 136) != n) why = n < get64(buf + 136) ? "truncated (shorter than its header says)" : "trailing bytes after the data";
    size_t nb = why ? 0 : get32(buf + 20), dir_end = LT_TABLES_HEADER_SIZE + nb * LT_TABLES_ENTRY_SIZE;
    if (!why && dir_end > n) why = "truncated directory";
    if (!why) {
        fnv f;
        fnv_init(&f);
        fnv_add(&f, buf, 248);
        fnv_add(&f, buf + LT_TABLES_HEADER_SIZE, dir_end - LT_TABLES_HEADER_SIZE);
        if (SUM_MISMATCH(get64(buf + 248), f.h)) why = "header checksum mismatch (the header or directory is damaged)";
    }
    for (size_t i = 0; !why && i < nb; i++) {
        const unsigned char *e = buf + LT_TABLES_HEADER_SIZE + i * LT_TABLES_ENTRY_SIZE;
        lt_blob *bl = &b->b[i];
        memcpy(bl->name, e, LT_BLOB_NAME_MAX);
        bl->name[LT_BLOB_NAME_MAX - 1] = 0;
        bl->type = (lt_blob_type)get32(e + 32);
        bl->dims[0] = get32(e + 36);
        bl->dims[1] = get32(e + 40);
        bl->count = get32(e + 44);
        uint64_t off = get64(e + 48), len = get64(e + 56);
        if ((unsigned)bl->type > LT_BLOB_U16 || (uint64_t)bl->dims[0] * bl->dims[1] != bl->count ||
            len != (uint64_t)bl->count * lt_blob_elem_size(bl->type) || off < dir_end || off > n || len > n - off ||
            off % 64) { /* the format's 64-byte alignment: the readers load the data in place, as int32 and float */
            why = "a directory entry is inconsistent (type, dims, bytes or offset)";
            break;
        }
        fnv f;
        fnv_init(&f);
        fnv_add(&f, buf + off, (size_t)len);
        if (SUM_MISMATCH(get64(e + 64), f.h)) {
            snprintf(err, errn, "%s: blob '%s': data checksum mismatch (the file is damaged)", file, bl->name);
            lt_free(buf);
            memset(b, 0, sizeof *b);
            return -1;
        }
        bl->bytes = (size_t)len;
        unsigned char *d = buf + off;
        if (!host_le()) /* to host order in place */
            for (size_t j = 0; j < bl->count; j++) {
                if (bl->type == LT_BLOB_U16) {
                    uint16_t v = (uint16_t)(d[2 * j] | d[2 * j + 1] << 8);
                    memcpy(d + 2 * j, &v, 2);
                } else {
                    uint32_t v = get32(d + 4 * j);
                    memcpy(d + 4 * j, &v, 4);
                }
            }
        bl->data = d;
        b->n++;
    }
    if (why) {
        lt_free(buf);
        memset(b, 0, sizeof *b);
        return bad(err, errn, file, why);
    }
    memcpy(k->path, buf + 24, 16);
    k->path[15] = 0;
    k->mu_res = (int32_t)get32(buf + 40);
    k->lspec_size = (int32_t)get32(buf + 44);
    k->reflect = (int32_t)get32(buf + 48);
    k->lfmt = (int32_t)get32(buf + 144);
    k->model = (int32_t)get32(buf + 148);
    k->diffuse = (int32_t)get32(buf + 152);
    k->mat_hash = get64(buf + 56);
    k->env_hash = get64(buf + 64);
    memcpy(k->code, buf + 72, 64);
    k->code[63] = 0;
    *bufp = buf;
    return 0;
}

int lt_tables_key_check(const char *file, const lt_tables_key *h, const lt_tables_key *w, const char *rebake, char *err,
                        size_t errn)
{
    char what[256];
    if (strcmp(h->path, w->path) != 0)
        snprintf(what, sizeof what, "baked for path %s, not %s", h->path, w->path);
    else if (h->mat_hash != w->mat_hash)
        snprintf(what, sizeof what, "baked for other materials (material hash %016llx, this scene's %016llx)",
                 (unsigned long long)h->mat_hash, (unsigned long long)w->mat_hash);
    else if (h->env_hash != w->env_hash)
        snprintf(what, sizeof what, "baked under another environment (content hash %016llx, this one's %016llx)",
                 (unsigned long long)h->env_hash, (unsigned long long)w->env_hash);
    else if (strcmp(h->code, w->code) != 0)
        snprintf(what, sizeof what, "baked by another code version (%s; this is %s)", h->code, w->code);
    else if (h->mu_res != w->mu_res)
        snprintf(what, sizeof what, "baked at %d mu nodes, not %d", h->mu_res, w->mu_res);
    else if (h->lspec_size != w->lspec_size)
        snprintf(what, sizeof what, "baked with L_spec size %d, not %d", h->lspec_size, w->lspec_size);
    else if (h->lfmt != w->lfmt)
        snprintf(what, sizeof what, "baked with L_spec format %d, not %d (lt_lfmt: 0 f32, 1 f16, 2 rgb9e5)", h->lfmt, w->lfmt);
    else if (h->model != w->model)
        snprintf(what, sizeof what, "baked for --model %s, not %s", lt_model_kind_name((lt_model_kind)h->model) ? lt_model_kind_name((lt_model_kind)h->model) : "?",
                 lt_model_kind_name((lt_model_kind)w->model) ? lt_model_kind_name((lt_model_kind)w->model) : "?");
    else if (h->reflect != w->reflect)
        snprintf(what, sizeof what, "baked with --reflect %s, not %s", lt_tables_reflect_name(h->reflect), lt_tables_reflect_name(w->reflect));
    else if (h->diffuse != w->diffuse)
        snprintf(what, sizeof what, "baked with --env-diffuse %s, not %s", h->diffuse ? "sh9" : "map", w->diffuse ? "sh9" : "map");
    else
        return 0;
    snprintf(err, errn, "%s: %s; re-bake with: %s", file, what, rebake ? rebake : "lutra tables bake");
    return -1;
}
