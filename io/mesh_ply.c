/* io/mesh_ply.c: Stanford PLY, ASCII and binary (little- and big-endian). Reads element
 * "vertex" (x, y, z; nx, ny, nz; u/v, s/t or texture_u/texture_v, any numeric type) and
 * element "face" (list vertex_indices or vertex_index; polygons become fans); other elements
 * and properties are skipped. Counts are checked against the bytes left before anything is
 * allocated, so an absurd header fails with a message instead of a huge allocation. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/mesh.h"
#include "platform/mem.h"

enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };
enum { FMT_ASCII, FMT_LE, FMT_BE };
#define MAX_PROPS 32
#define MAX_ELEMS 16

typedef struct prop { char name[32]; int type, list_count_type; } prop;
typedef struct elem { char name[32]; uint64_t count; prop props[MAX_PROPS]; int nprops; } elem;

typedef struct ply {
    const char *name;
    const unsigned char *p, *end;
    int fmt, line, in_body;
    const unsigned char *base;
    char *err;
    size_t errn;
} ply;

static int type_of(const char *s)
{
    static const struct { const char *n; int t; } tab[] = {
        {"char", T_I8}, {"int8", T_I8}, {"uchar", T_U8}, {"uint8", T_U8}, {"short", T_I16}, {"int16", T_I16},
        {"ushort", T_U16}, {"uint16", T_U16}, {"int", T_I32}, {"int32", T_I32}, {"uint", T_U32}, {"uint32", T_U32},
        {"float", T_F32}, {"float32", T_F32}, {"double", T_F64}, {"float64", T_F64}};
    for (size_t i = 0; i < sizeof tab / sizeof tab[0]; i++)
        if (strcmp(s, tab[i].n) == 0) return tab[i].t;
    return T_NONE;
}
static size_t type_size(int t) { return t == T_I8 || t == T_U8 ? 1 : t == T_I16 || t == T_U16 ? 2 : t == T_F64 ? 8 : 4; }

static int perr(ply *c, const char *msg)
{
    if (c->fmt == FMT_ASCII || !c->in_body)
        snprintf(c->err, c->errn, "%s:%d: %s", c->name, c->line, msg);
    else
        snprintf(c->err, c->errn, "%s: byte %zu: %s", c->name, (size_t)(c->p - c->base), msg);
    return -1;
}

/* binary reads */
static int bin_read(ply *c, int t, double *out, const unsigned char *base)
{
    size_t n = type_size(t);
    if ((size_t)(c->end - c->p) < n) {
        char msg[96];
        snprintf(msg, sizeof msg, "file truncated at byte %zu (expected %zu more bytes)", (size_t)(c->p - base), n);
        snprintf(c->err, c->errn, "%s: %s", c->name, msg);
        return -1;
    }
    unsigned char b[8];
    for (size_t i = 0; i < n; i++) b[i] = c->p[c->fmt == FMT_BE ? n - 1 - i : i];
    c->p += n;
    switch (t) {
    case T_I8: *out = (int8_t)b[0]; break;
    case T_U8: *out = b[0]; break;
    case T_I16: { int16_t v; memcpy(&v, b, 2); *out = v; break; }
    case T_U16: { uint16_t v; memcpy(&v, b, 2); *out = v; break; }
    case T_I32: { int32_t v; memcpy(&v, b, 4); *out = v; break; }
    case T_U32: { uint32_t v; memcpy(&v, b, 4); *out = v; break; }
    case T_F32: { float v; memcpy(&v, b, 4); *out = v; break; }
    default: { double v; memcpy(&v, b, 8); *out = v; break; }
    }
    return 0;
}

/* ascii: the next token, across line breaks (counted) */
static int ascii_read(ply *c, double *out, const char *what)
{
    while (c->p < c->end && (*c->p == ' ' || *c->p == '\t' || *c->p == '\r' || *c->p == '\n')) {
        if (*c->p == '\n') c->line++;
        c->p++;
    }
    char tmp[64];
    size_t k = 0;
    while (c->p < c->end && *c->p != ' ' && *c->p != '\t' && *c->p != '\r' && *c->p != '\n' && k + 1 < sizeof tmp)
        tmp[k++] = (char)*c->p++;
    tmp[k] = 0;
    char msg[128];
    if (k == 0) {
        snprintf(msg, sizeof msg, "file ends early: expected %s", what);
        return perr(c, msg);
    }
    char *e;
    *out = strtod(tmp, &e);
    if (*e) {
        snprintf(msg, sizeof msg, "expected %s, found '%s'", what, tmp);
        return perr(c, msg);
    }
    return 0;
}

static int read_val(ply *c, int t, double *out, const char *what, const unsigned char *base)
{
    return c->fmt == FMT_ASCII ? ascii_read(c, out, what) : bin_read(c, t, out, base);
}

static int header_line(ply *c, char *buf, size_t n)
{
    if (c->p >= c->end) return perr(c, "header ends early (expected 'end_header')");
    const unsigned char *e = memchr(c->p, '\n', (size_t)(c->end - c->p));
    if (!e) return perr(c, "header ends early (expected 'end_header')");
    size_t len = (size_t)(e - c->p);
    if (len && c->p[len - 1] == '\r') len--;
    if (len >= n) return perr(c, "header line too long");
    memcpy(buf, c->p, len);
    buf[len] = 0;
    c->p = e + 1;
    c->line++;
    return 0;
}

static int find_prop(const elem *e, const char *const *names)
{
    for (int i = 0; i < e->nprops; i++)
        for (const char *const *n = names; *n; n++)
            if (strcmp(e->props[i].name, *n) == 0) return i;
    return -1;
}

int lt_mesh_parse_ply(const char *name, const unsigned char *data, size_t n, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    ply c = {name, data, data + n, FMT_ASCII, 0, 0, data, err, errn};
    char line[256], msg[160];
    elem el[MAX_ELEMS];
    int nel = 0;
    if (header_line(&c, line, sizeof line) != 0 || strcmp(line, "ply") != 0) {
        snprintf(err, errn, "%s:1: expected 'ply' (not a PLY file)", name);
        return -1;
    }
    int have_format = 0;
    for (;;) {
        if (header_line(&c, line, sizeof line) != 0) return -1;
        char w0[32] = "", w1[32] = "", w2[32] = "", w3[32] = "", w4[32] = "";
        int nw = sscanf(line, "%31s %31s %31s %31s %31s", w0, w1, w2, w3, w4);
        if (nw <= 0) continue;
        if (strcmp(w0, "end_header") == 0) break;
        if (strcmp(w0, "comment") == 0 || strcmp(w0, "obj_info") == 0) continue;
        if (strcmp(w0, "format") == 0) {
            if (nw < 3 || strcmp(w2, "1.0") != 0) return perr(&c, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            if (strcmp(w1, "ascii") == 0) c.fmt = FMT_ASCII;
            else if (strcmp(w1, "binary_little_endian") == 0) c.fmt = FMT_LE;
            else if (strcmp(w1, "binary_big_endian") == 0) c.fmt = FMT_BE;
            else return perr(&c, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
            have_format = 1;
        } else if (strcmp(w0, "element") == 0) {
            if (nel == MAX_ELEMS) return perr(&c, "too many elements");
            char *e;
            errno = 0;
            unsigned long long cnt = strtoull(w2, &e, 10);
            /* strtoull saturates at ULLONG_MAX with ERANGE: a count past 2^64 is an error, not 2^64 - 1 */
            if (nw < 3 || *e || e == w2 || w2[0] == '-' || w2[0] == '+' || errno == ERANGE)
                return perr(&c, "expected 'element NAME COUNT'");
            if (cnt > LT_MESH_MAX_ELEMENTS) {
                snprintf(msg, sizeof msg, "element '%.31s' count %.31s is more than lutra reads (%u)", w1, w2,
                         (unsigned)LT_MESH_MAX_ELEMENTS);
                return perr(&c, msg);
            }
            elem *x = &el[nel++];
            memset(x, 0, sizeof *x);
            snprintf(x->name, sizeof x->name, "%s", w1);
            x->count = cnt;
        } else if (strcmp(w0, "property") == 0) {
            if (!nel) return perr(&c, "'property' before any 'element'");
            elem *x = &el[nel - 1];
            if (x->nprops == MAX_PROPS) return perr(&c, "too many properties");
            prop *p = &x->props[x->nprops];
            if (strcmp(w1, "list") == 0) {
                if (nw < 5 || type_of(w2) == T_NONE || type_of(w3) == T_NONE || type_of(w2) >= T_F32)
                    return perr(&c, "expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
                p->list_count_type = type_of(w2);
                p->type = type_of(w3);
                snprintf(p->name, sizeof p->name, "%s", w4);
            } else {
                if (nw < 3 || type_of(w1) == T_NONE) {
                    snprintf(msg, sizeof msg, "expected 'property TYPE NAME' with a known type, found '%s'", w1);
                    return perr(&c, msg);
                }
                p->type = type_of(w1);
                snprintf(p->name, sizeof p->name, "%s", w2);
            }
            x->nprops++;
        } else {
            snprintf(msg, sizeof msg, "unexpected header keyword '%s'", w0);
            return perr(&c, msg);
        }
    }
    if (!have_format) return perr(&c, "no 'format' line in the header");
    int ev = -1, ef = -1;
    for (int i = 0; i < nel; i++) {
        if (strcmp(el[i].name, "vertex") == 0) ev = i;
        if (strcmp(el[i].name, "face") == 0) ef = i;
    }
    if (ev < 0 || ef < 0) return perr(&c, "expected elements 'vertex' and 'face'");
    static const char *const nx[] = {"x", NULL}, *const ny[] = {"y", NULL}, *const nz[] = {"z", NULL};
    static const char *const nnx[] = {"nx", NULL}, *const nny[] = {"ny", NULL}, *const nnz[] = {"nz", NULL};
    static const char *const nu[] = {"u", "s", "texture_u", NULL}, *const nvv[] = {"v", "t", "texture_v", NULL};
    static const char *const nfi[] = {"vertex_indices", "vertex_index", NULL};
    int px = find_prop(&el[ev], nx), py = find_prop(&el[ev], ny), pz = find_prop(&el[ev], nz);
    int pnx = find_prop(&el[ev], nnx), pny = find_prop(&el[ev], nny), pnz = find_prop(&el[ev], nnz);
    int pu = find_prop(&el[ev], nu), pv = find_prop(&el[ev], nvv);
    int pf = find_prop(&el[ef], nfi);
    if (px < 0 || py < 0 || pz < 0) return perr(&c, "element 'vertex' needs properties x, y and z");
    if (pf < 0 || !el[ef].props[pf].list_count_type) return perr(&c, "element 'face' needs a list property 'vertex_indices'");
    int has_n = pnx >= 0 && pny >= 0 && pnz >= 0, has_uv = pu >= 0 && pv >= 0;
    /* every element needs at least one byte (binary: its fixed part) per item */
    c.in_body = 1;
    if (c.fmt == FMT_ASCII) c.line++; /* the body starts on the line after end_header */
    size_t left = (size_t)(c.end - c.p);
    for (int i = 0; i < nel; i++) {
        size_t min = 0;
        for (int k = 0; k < el[i].nprops; k++)
            min += el[i].props[k].list_count_type ? type_size(el[i].props[k].list_count_type) : type_size(el[i].props[k].type);
        if (c.fmt == FMT_ASCII) min = 2 * (size_t)el[i].nprops;
        /* an element without properties occupies no bytes, but its items would still be looped
         * over one by one: with a huge count that is a hang, so it must be small */
        if (!min && el[i].count > 0) {
            snprintf(msg, sizeof msg, "element '%s' has %llu items but no properties", el[i].name,
                     (unsigned long long)el[i].count);
            return perr(&c, msg);
        }
        if (min && el[i].count > left / min) {
            snprintf(msg, sizeof msg, "element '%s' count %llu does not fit in the %zu bytes after the header", el[i].name,
                     (unsigned long long)el[i].count, left);
            return perr(&c, msg);
        }
    }
    if (el[ev].count > LT_MESH_MAX_VERTICES) return perr(&c, "too many vertices");
    if (el[ef].count > LT_MESH_MAX_TRIANGLES) return perr(&c, "too many faces");
    uint32_t nv = (uint32_t)el[ev].count;
    m->nv = nv;
    m->positions = lt_malloc(sizeof(float) * 3 * (nv ? nv : 1));
    m->normals = lt_calloc((size_t)3 * (nv ? nv : 1), sizeof(float));
    if (has_uv) m->uvs = lt_malloc(sizeof(float) * 2 * (nv ? nv : 1));
    size_t icap = 3 * (size_t)el[ef].count + 3, nidx = 0;
    m->indices = lt_malloc(sizeof(uint32_t) * icap);
    if (!m->positions || !m->normals || (has_uv && !m->uvs) || !m->indices) {
        lt_mesh_free(m);
        snprintf(err, errn, "%s: out of memory", name);
        return -1;
    }
    int rc = 0;
    for (int i = 0; i < nel && rc == 0; i++) {
        for (uint64_t it = 0; it < el[i].count && rc == 0; it++) {
            for (int k = 0; k < el[i].nprops && rc == 0; k++) {
                const prop *p = &el[i].props[k];
                double val;
                if (!p->list_count_type) {
                    char what[80];
                    snprintf(what, sizeof what, "%.31s property '%.31s'", el[i].name, p->name);
                    if ((rc = read_val(&c, p->type, &val, what, data)) != 0) break;
                    if (i == ev) {
                        /* out-of-range double to float is undefined in C: saturate to infinity first */
                        float f = fabs(val) <= FLT_MAX ? (float)val : val < 0 ? -INFINITY : INFINITY;
                        /* checked as the stored float: 1e39 is a finite double but an infinite float;
                         * a NaN normal or uv would shade as NaN, so they are refused like positions */
                        int used = k == px || k == py || k == pz || (has_n && (k == pnx || k == pny || k == pnz)) ||
                                   (has_uv && (k == pu || k == pv));
                        if (used && !isfinite(f)) {
                            snprintf(msg, sizeof msg, "vertex %llu: %s is not a finite float", (unsigned long long)it,
                                     k == px || k == py || k == pz ? "coordinate" : k == pu || k == pv ? "texture coordinate" : "normal");
                            rc = perr(&c, msg);
                            break;
                        }
                        if (k == px) m->positions[3 * it] = f;
                        if (k == py) m->positions[3 * it + 1] = f;
                        if (k == pz) m->positions[3 * it + 2] = f;
                        if (k == pnx) m->normals[3 * it] = f;
                        if (k == pny) m->normals[3 * it + 1] = f;
                        if (k == pnz) m->normals[3 * it + 2] = f;
                        /* uvs exist only when both u and v do (has_uv) */
                        if (has_uv && k == pu) m->uvs[2 * it] = f;
                        if (has_uv && k == pv) m->uvs[2 * it + 1] = f;
                    }
                    continue;
                }
                if ((rc = read_val(&c, p->list_count_type, &val, "a list count", data)) != 0) break;
                if (val < 0 || val > 1000000 || val != floor(val)) {
                    rc = perr(&c, "expected a list count in 0..1000000");
                    break;
                }
                uint32_t cnt = (uint32_t)val, first = 0, prev = 0;
                if (i == ef && k == pf && cnt < 3) {
                    snprintf(msg, sizeof msg, "face %llu has %u vertices (expected at least 3)", (unsigned long long)it, cnt);
                    rc = perr(&c, msg);
                    break;
                }
                for (uint32_t j = 0; j < cnt && rc == 0; j++) {
                    if ((rc = read_val(&c, p->type, &val, "a list item", data)) != 0) break;
                    if (!(i == ef && k == pf)) continue;
                    if (!(val >= 0 && val < (double)nv) || val != floor(val)) {
                        snprintf(msg, sizeof msg, "face %llu: vertex index %.0f out of range (%u vertices)",
                                 (unsigned long long)it, val, nv);
                        rc = perr(&c, msg);
                        break;
                    }
                    uint32_t id = (uint32_t)val;
                    if (j == 0) first = id;
                    if (j >= 2) {
                        if (nidx + 3 > 3 * (size_t)LT_MESH_MAX_TRIANGLES) {
                            snprintf(msg, sizeof msg, "more than %u triangles", (unsigned)LT_MESH_MAX_TRIANGLES);
                            rc = perr(&c, msg);
                            break;
                        }
                        if (nidx + 3 > icap) {
                            size_t nc = icap * 2;
                            uint32_t *q = lt_realloc(m->indices, nc * sizeof *q);
                            if (!q) {
                                rc = perr(&c, "out of memory");
                                break;
                            }
                            m->indices = q;
                            icap = nc;
                        }
                        m->indices[nidx++] = first;
                        m->indices[nidx++] = prev;
                        m->indices[nidx++] = id;
                    }
                    prev = id;
                }
            }
        }
    }
    if (rc == 0 && nidx == 0) rc = perr(&c, "no faces");
    if (rc != 0) {
        lt_mesh_free(m);
        return -1;
    }
    m->nt = (uint32_t)(nidx / 3);
    if (!has_n) {
        lt_mesh_compute_normals(m);
        m->normals_generated = 1;
    } else {
        for (uint32_t i = 0; i < nv; i++) {
            float *q = &m->normals[3 * i];
            float l = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
            if (l > 0 && isfinite(l)) {
                q[0] /= l;
                q[1] /= l;
                q[2] /= l;
            }
        }
    }
    return 0;
}

int lt_mesh_load_ply(const char *path, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    size_t n;
    unsigned char *buf = lt_mesh_read_file(path, &n, err, errn);
    if (!buf) return -1;
    int rc = lt_mesh_parse_ply(path, buf, n, m, err, errn);
    lt_free(buf);
    return rc;
}
