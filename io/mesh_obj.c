/* io/mesh_obj.c: Wavefront OBJ: v, vt, vn and f (polygons become triangle fans; negative
 * indices count back from the latest element). Each distinct (v, vt, vn) corner becomes one
 * vertex. Everything else (o, g, s, usemtl, mtllib, l, ...) is ignored. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/mesh.h"
#include "platform/mem.h"

typedef struct fbuf { float *p; size_t n, cap; } fbuf;
typedef struct ubuf { uint32_t *p; size_t n, cap; } ubuf;

static int fpush(fbuf *b, float x)
{
    if (b->n == b->cap) {
        size_t nc = b->cap ? b->cap * 2 : 1024;
        float *q = lt_realloc(b->p, nc * sizeof *q);
        if (!q) return -1;
        b->p = q;
        b->cap = nc;
    }
    b->p[b->n++] = x;
    return 0;
}

static int upush(ubuf *b, uint32_t x)
{
    if (b->n == b->cap) {
        size_t nc = b->cap ? b->cap * 2 : 1024;
        uint32_t *q = lt_realloc(b->p, nc * sizeof *q);
        if (!q) return -1;
        b->p = q;
        b->cap = nc;
    }
    b->p[b->n++] = x;
    return 0;
}

typedef struct corner { int64_t v, t, n; uint32_t out; int used; } corner;
typedef struct cmap { corner *slot; size_t cap, count; } cmap;

static size_t chash(int64_t v, int64_t t, int64_t n)
{
    uint64_t h = (uint64_t)v * 0x9e3779b97f4a7c15ull ^ (uint64_t)t * 0xc2b2ae3d27d4eb4full ^ (uint64_t)n * 0x165667b19e3779f9ull;
    return (size_t)(h ^ (h >> 29));
}

static int cmap_grow(cmap *m)
{
    size_t nc = m->cap ? m->cap * 2 : 4096;
    corner *s = lt_calloc(nc, sizeof *s);
    if (!s) return -1;
    for (size_t i = 0; i < m->cap; i++) {
        if (!m->slot[i].used) continue;
        size_t j = chash(m->slot[i].v, m->slot[i].t, m->slot[i].n) & (nc - 1);
        while (s[j].used) j = (j + 1) & (nc - 1);
        s[j] = m->slot[i];
    }
    lt_free(m->slot);
    m->slot = s;
    m->cap = nc;
    return 0;
}

typedef struct obj_ctx {
    const char *name;
    char *err;
    size_t errn;
    int line;
    fbuf v, vt, vn;
    fbuf pos, nrm, uv; /* output vertices */
    ubuf has_n;        /* 1 where the vertex got a file normal */
    ubuf vsrc;         /* the v index of each output vertex */
    ubuf idx;
    cmap map;
    int any_vt;
} obj_ctx;

static int fail(obj_ctx *c, const char *fmt, const char *what)
{
    char msg[256];
    snprintf(msg, sizeof msg, fmt, what);
    snprintf(c->err, c->errn, "%s:%d: %s", c->name, c->line, msg);
    return -1;
}

static const char *skip_ws(const char *s, const char *end)
{
    while (s < end && (*s == ' ' || *s == '\t' || *s == '\r')) s++;
    return s;
}

/* One finite number before the end of the line. */
static int read_num(obj_ctx *c, const char **s, const char *end, float *out, const char *what)
{
    const char *p = skip_ws(*s, end);
    if (p >= end) return fail(c, "expected %s", what);
    char tmp[64];
    size_t k = 0;
    while (p < end && *p != ' ' && *p != '\t' && *p != '\r' && k + 1 < sizeof tmp) tmp[k++] = *p++;
    tmp[k] = 0;
    char *e;
    double d = strtod(tmp, &e);
    if (e == tmp || *e) return fail(c, "expected %s", what);
    if (!isfinite(d) || fabs(d) > 3.0e38) return fail(c, "expected %s (a finite float)", what);
    *out = (float)d;
    *s = p;
    return 0;
}

static int resolve(obj_ctx *c, long long i, size_t count, const char *what, int64_t *out)
{
    if (i == 0) return fail(c, "%s index 0 (OBJ indices start at 1)", what);
    long long r = i > 0 ? i - 1 : (long long)count + i;
    if (r < 0 || (size_t)r >= count) {
        char w[64];
        snprintf(w, sizeof w, "%s index %lld", what, i);
        return fail(c, "%s is out of range", w);
    }
    *out = r;
    return 0;
}

static int parse_index(obj_ctx *c, const char **s, const char *end, long long *out, const char *what)
{
    const char *p = *s;
    int neg = 0;
    if (p < end && (*p == '-' || *p == '+')) neg = *p++ == '-';
    if (p >= end || *p < '0' || *p > '9') return fail(c, "expected a %s index", what);
    long long v = 0;
    while (p < end && *p >= '0' && *p <= '9') {
        v = v * 10 + (*p++ - '0');
        if (v > 4000000000LL) return fail(c, "%s index too large", what);
    }
    *out = neg ? -v : v;
    *s = p;
    return 0;
}

static int corner_vertex(obj_ctx *c, int64_t v, int64_t t, int64_t n, uint32_t *out)
{
    if ((c->map.count + 1) * 2 > c->map.cap && cmap_grow(&c->map) != 0) return fail(c, "out of memory%s", "");
    size_t j = chash(v, t, n) & (c->map.cap - 1);
    while (c->map.slot[j].used) {
        corner *k = &c->map.slot[j];
        if (k->v == v && k->t == t && k->n == n) {
            *out = k->out;
            return 0;
        }
        j = (j + 1) & (c->map.cap - 1);
    }
    size_t id = c->pos.n / 3;
    if (id >= LT_MESH_MAX_VERTICES) return fail(c, "more than %s vertices", "2^26 (LT_MESH_MAX_VERTICES)");
    int bad = 0;
    for (int k = 0; k < 3; k++) bad |= fpush(&c->pos, c->v.p[3 * v + k]);
    for (int k = 0; k < 3; k++) bad |= fpush(&c->nrm, n >= 0 ? c->vn.p[3 * n + k] : 0.0f);
    bad |= fpush(&c->uv, t >= 0 ? c->vt.p[2 * t] : 0.0f);
    bad |= fpush(&c->uv, t >= 0 ? c->vt.p[2 * t + 1] : 0.0f);
    bad |= upush(&c->has_n, n >= 0);
    bad |= upush(&c->vsrc, (uint32_t)v);
    if (bad) return fail(c, "out of memory%s", "");
    c->map.slot[j] = (corner){v, t, n, (uint32_t)id, 1};
    c->map.count++;
    *out = (uint32_t)id;
    return 0;
}

static int parse_face(obj_ctx *c, const char *s, const char *end)
{
    uint32_t first = 0, prev = 0;
    int count = 0;
    for (;;) {
        s = skip_ws(s, end);
        if (s >= end) break;
        long long vi, ti = 0, ni = 0;
        int64_t v, t = -1, n = -1;
        if (parse_index(c, &s, end, &vi, "vertex") != 0) return -1;
        if (resolve(c, vi, c->v.n / 3, "vertex", &v) != 0) return -1;
        if (s < end && *s == '/') {
            s++;
            if (s < end && *s != '/') {
                if (parse_index(c, &s, end, &ti, "texture") != 0) return -1;
                if (resolve(c, ti, c->vt.n / 2, "texture coordinate", &t) != 0) return -1;
                c->any_vt = 1;
            }
            if (s < end && *s == '/') {
                s++;
                if (parse_index(c, &s, end, &ni, "normal") != 0) return -1;
                if (resolve(c, ni, c->vn.n / 3, "normal", &n) != 0) return -1;
            }
        }
        if (s < end && *s != ' ' && *s != '\t' && *s != '\r') return fail(c, "expected v, v/vt, v//vn or v/vt/vn, found '%.1s'", s);
        uint32_t id;
        if (corner_vertex(c, v, t, n, &id) != 0) return -1;
        if (count == 0) first = id;
        else if (count >= 2) {
            if (c->idx.n / 3 >= LT_MESH_MAX_TRIANGLES) return fail(c, "more than %s triangles", "2^26 (LT_MESH_MAX_TRIANGLES)");
            if (upush(&c->idx, first) || upush(&c->idx, prev) || upush(&c->idx, id)) return fail(c, "out of memory%s", "");
        }
        prev = id;
        count++;
    }
    if (count < 3) return fail(c, "expected a face of at least 3 vertices%s", "");
    return 0;
}

static void ctx_free(obj_ctx *c)
{
    lt_free(c->v.p);
    lt_free(c->vt.p);
    lt_free(c->vn.p);
    lt_free(c->pos.p);
    lt_free(c->nrm.p);
    lt_free(c->uv.p);
    lt_free(c->has_n.p);
    lt_free(c->vsrc.p);
    lt_free(c->idx.p);
    lt_free(c->map.slot);
}

int lt_mesh_parse_obj(const char *name, const char *data, size_t n, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    obj_ctx c;
    memset(&c, 0, sizeof c);
    c.name = name;
    c.err = err;
    c.errn = errn;
    const char *p = data, *end = data + n;
    int rc = 0;
    while (p < end && rc == 0) {
        c.line++;
        const char *e = memchr(p, '\n', (size_t)(end - p));
        if (!e) e = end;
        const char *s = skip_ws(p, e);
        p = e < end ? e + 1 : end;
        if (s >= e || *s == '#') continue;
        if (memchr(s, '\0', (size_t)(e - s))) {
            rc = fail(&c, "unexpected NUL byte (is this a text OBJ file?)%s", "");
            break;
        }
        const char *k = s;
        while (s < e && *s != ' ' && *s != '\t' && *s != '\r') s++;
        size_t kl = (size_t)(s - k);
        float x[3];
        if (kl == 1 && k[0] == 'v') {
            rc = read_num(&c, &s, e, &x[0], "3 coordinates after 'v'");
            if (!rc) rc = read_num(&c, &s, e, &x[1], "3 coordinates after 'v'");
            if (!rc) rc = read_num(&c, &s, e, &x[2], "3 coordinates after 'v'");
            if (!rc && (fpush(&c.v, x[0]) || fpush(&c.v, x[1]) || fpush(&c.v, x[2]))) rc = fail(&c, "out of memory%s", "");
        } else if (kl == 2 && k[0] == 'v' && k[1] == 'n') {
            rc = read_num(&c, &s, e, &x[0], "3 components after 'vn'");
            if (!rc) rc = read_num(&c, &s, e, &x[1], "3 components after 'vn'");
            if (!rc) rc = read_num(&c, &s, e, &x[2], "3 components after 'vn'");
            if (!rc && (fpush(&c.vn, x[0]) || fpush(&c.vn, x[1]) || fpush(&c.vn, x[2]))) rc = fail(&c, "out of memory%s", "");
        } else if (kl == 2 && k[0] == 'v' && k[1] == 't') {
            rc = read_num(&c, &s, e, &x[0], "a u coordinate after 'vt'");
            x[1] = 0.0f;
            if (!rc && skip_ws(s, e) < e) rc = read_num(&c, &s, e, &x[1], "a v coordinate");
            if (!rc && (fpush(&c.vt, x[0]) || fpush(&c.vt, x[1]))) rc = fail(&c, "out of memory%s", "");
        } else if (kl == 1 && k[0] == 'f') {
            rc = parse_face(&c, s, e);
        }
    }
    if (rc == 0 && c.idx.n == 0) {
        snprintf(err, errn, "%s: no faces (expected 'f' lines)", name);
        rc = -1;
    }
    if (rc != 0) {
        ctx_free(&c);
        return -1;
    }
    m->nv = (uint32_t)(c.pos.n / 3);
    m->nt = (uint32_t)(c.idx.n / 3);
    m->positions = c.pos.p;
    m->normals = c.nrm.p;
    m->indices = c.idx.p;
    c.pos.p = c.nrm.p = NULL;
    c.idx.p = NULL;
    if (c.any_vt) {
        m->uvs = c.uv.p;
        c.uv.p = NULL;
    }
    /* normals the file lacks: area-weighted over the faces sharing the position */
    int missing = 0;
    for (uint32_t i = 0; i < m->nv; i++) missing |= !c.has_n.p[i];
    if (missing) {
        lt_mesh tmp = {c.v.p, lt_calloc(c.v.n, sizeof(float)), NULL, NULL, (uint32_t)(c.v.n / 3), 0, 0};
        uint32_t *pi = lt_malloc(sizeof(uint32_t) * c.idx.n);
        if (!tmp.normals || !pi) {
            lt_free(tmp.normals);
            lt_free(pi);
            ctx_free(&c);
            lt_mesh_free(m);
            snprintf(err, errn, "%s: out of memory for normals", name);
            return -1;
        }
        for (size_t i = 0; i < c.idx.n; i++) pi[i] = c.vsrc.p[m->indices[i]];
        tmp.indices = pi;
        tmp.nt = m->nt;
        lt_mesh_compute_normals(&tmp);
        for (uint32_t i = 0; i < m->nv; i++)
            if (!c.has_n.p[i]) memcpy(&m->normals[3 * i], &tmp.normals[3 * c.vsrc.p[i]], 3 * sizeof(float));
        lt_free(tmp.normals);
        lt_free(pi);
        m->normals_generated = 1;
    }
    /* file normals need not be unit length */
    for (uint32_t i = 0; i < m->nv; i++) {
        float *q = &m->normals[3 * i];
        float l = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (l > 0 && isfinite(l)) {
            q[0] /= l;
            q[1] /= l;
            q[2] /= l;
        }
    }
    ctx_free(&c);
    return 0;
}

int lt_mesh_load_obj(const char *path, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    size_t n;
    unsigned char *buf = lt_mesh_read_file(path, &n, err, errn);
    if (!buf) return -1;
    int rc = lt_mesh_parse_obj(path, (const char *)buf, n, m, err, errn);
    lt_free(buf);
    return rc;
}
