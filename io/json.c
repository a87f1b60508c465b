/* io/json.c: the JSON writer (io/json.h). */
#include "io/json.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/atomic.h"
#include "platform/cpu.h"
#include "platform/simd_backend.h"
#include "platform/threads.h"

void lt_json_init(lt_json *j) { memset(j, 0, sizeof *j); }

void lt_json_free(lt_json *j)
{
    free(j->p);
    memset(j, 0, sizeof *j);
}

static void put(lt_json *j, const char *s, size_t len)
{
    if (j->bad) return;
    if (j->n + len + 1 > j->cap) {
        size_t nc = j->cap ? j->cap : 1024;
        while (nc < j->n + len + 1) nc *= 2;
        char *np = realloc(j->p, nc);
        if (!np) {
            j->bad = 1;
            return;
        }
        j->p = np;
        j->cap = nc;
    }
    memcpy(j->p + j->n, s, len);
    j->n += len;
    j->p[j->n] = 0;
}

static void puts_(lt_json *j, const char *s) { put(j, s, strlen(s)); }

__attribute__((format(printf, 2, 3))) static void putf(lt_json *j, const char *fmt, ...)
{
    char b[64];
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(b, sizeof b, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= sizeof b) j->bad = 1;
    else put(j, b, (size_t)k);
}

/* Length of the valid UTF-8 sequence at s (RFC 3629: no overlongs, no surrogates, <= U+10FFFF),
 * or 0 when the byte there does not start one. */
static size_t utf8_len(const unsigned char *s, size_t len)
{
    unsigned c = s[0];
    size_t k;
    unsigned lo = 0x80, hi = 0xbf;
    if (c < 0x80) return 1;
    if (c >= 0xc2 && c <= 0xdf) k = 2;
    else if (c >= 0xe0 && c <= 0xef) {
        k = 3;
        if (c == 0xe0) lo = 0xa0;      /* overlong */
        if (c == 0xed) hi = 0x9f;      /* surrogates */
    } else if (c >= 0xf0 && c <= 0xf4) {
        k = 4;
        if (c == 0xf0) lo = 0x90;      /* overlong */
        if (c == 0xf4) hi = 0x8f;      /* above U+10FFFF */
    } else
        return 0;
    if (len < k) return 0;
    if (s[1] < lo || s[1] > hi) return 0;
    for (size_t i = 2; i < k; i++)
        if (s[i] < 0x80 || s[i] > 0xbf) return 0;
    return k;
}

size_t lt_json_escape(char *dst, size_t dstn, const char *src, size_t len)
{
    const unsigned char *s = (const unsigned char *)src;
    size_t need = 0, out = 0;
    int full = dstn == 0;
    for (size_t i = 0; i < len;) {
        char e[8];
        size_t el, step = 1;
        const char *piece = e;
        unsigned c = s[i];
        if (c == '"' || c == '\\') e[0] = '\\', e[1] = (char)c, el = 2;
        else if (c == '\n') memcpy(e, "\\n", 2), el = 2;
        else if (c == '\t') memcpy(e, "\\t", 2), el = 2;
        else if (c == '\r') memcpy(e, "\\r", 2), el = 2;
        else if (c == '\b') memcpy(e, "\\b", 2), el = 2;
        else if (c == '\f') memcpy(e, "\\f", 2), el = 2;
        else if (c < 0x20 || c == 0x7f) snprintf(e, sizeof e, "\\u%04x", c), el = 6;
        else {
            step = utf8_len(s + i, len - i);
            if (step == 0) { /* a byte outside any valid sequence: U+REPLACEMENT CHARACTER */
                memcpy(e, "\\ufffd", 6), el = 6;
                step = 1;
            } else {
                piece = (const char *)s + i;
                el = step;
            }
        }
        need += el;
        if (!full && out + el < dstn) {
            memcpy(dst + out, piece, el);
            out += el;
        } else
            full = 1;
        i += step;
    }
    if (dstn) dst[out] = 0;
    return need;
}

static void put_string(lt_json *j, const char *v)
{
    size_t len = strlen(v);
    size_t need = lt_json_escape(NULL, 0, v, len);
    char small[256];
    char *b = need < sizeof small ? small : malloc(need + 1);
    if (!b) {
        j->bad = 1;
        return;
    }
    lt_json_escape(b, need + 1, v, len);
    put(j, "\"", 1);
    put(j, b, need);
    put(j, "\"", 1);
    if (b != small) free(b);
}

static void indent(lt_json *j)
{
    put(j, "\n", 1);
    for (int i = 0; i < j->depth; i++) put(j, "  ", 2);
}

/* The comma, newline, indentation and key before a value. */
static void member(lt_json *j, const char *key)
{
    if (j->bad) return;
    if (j->depth == 0) {
        if (j->n) j->bad = 1; /* one top-level value */
        if (key) j->bad = 1;
        return;
    }
    int in_obj = j->kind[j->depth - 1] == '{';
    if (in_obj != (key != NULL)) { /* a key in an array, or none in an object */
        j->bad = 1;
        return;
    }
    if (j->count[j->depth - 1]++) put(j, ",", 1);
    indent(j);
    if (key) {
        put_string(j, key);
        put(j, ": ", 2);
    }
}

static void open_(lt_json *j, const char *key, char kind)
{
    member(j, key);
    if (j->bad) return;
    if (j->depth >= LT_JSON_MAX_DEPTH) {
        j->bad = 1;
        return;
    }
    put(j, &kind, 1);
    j->kind[j->depth] = kind;
    j->count[j->depth] = 0;
    j->depth++;
}

void lt_json_object(lt_json *j, const char *key) { open_(j, key, '{'); }
void lt_json_array(lt_json *j, const char *key) { open_(j, key, '['); }

void lt_json_end(lt_json *j)
{
    if (j->bad) return;
    if (j->depth == 0) {
        j->bad = 1;
        return;
    }
    j->depth--;
    if (j->count[j->depth]) indent(j);
    put(j, j->kind[j->depth] == '{' ? "}" : "]", 1);
    if (j->depth == 0) put(j, "\n", 1);
}

void lt_json_str(lt_json *j, const char *key, const char *v)
{
    member(j, key);
    if (v) put_string(j, v);
    else puts_(j, "null");
}

void lt_json_num(lt_json *j, const char *key, double v) { lt_json_numf(j, key, v, 17); }

void lt_json_numf(lt_json *j, const char *key, double v, int digits)
{
    member(j, key);
    if (!isfinite(v)) puts_(j, "null");
    else if (v == 0) puts_(j, "0"); /* -0 as 0: some readers reject "-0" as an integer */
    else if (digits >= 17) { /* the shortest of %.15g..%.17g that reads back as v: 0.15, not 0.14999999999999999 */
        char b[40];
        for (int d = 15; d <= 17; d++) {
            snprintf(b, sizeof b, "%.*g", d, v);
            if (strtod(b, NULL) == v) break;
        }
        puts_(j, b);
    } else
        putf(j, "%.*g", digits < 1 ? 1 : digits, v);
}

void lt_json_int(lt_json *j, const char *key, long long v)
{
    member(j, key);
    putf(j, "%lld", v);
}

void lt_json_uint(lt_json *j, const char *key, uint64_t v)
{
    member(j, key);
    putf(j, "%llu", (unsigned long long)v);
}

void lt_json_bool(lt_json *j, const char *key, int v)
{
    member(j, key);
    puts_(j, v ? "true" : "false");
}

void lt_json_null(lt_json *j, const char *key)
{
    member(j, key);
    puts_(j, "null");
}

const char *lt_json_text(lt_json *j, size_t *n)
{
    if (j->bad || j->depth != 0 || !j->n) return NULL;
    if (n) *n = j->n;
    return j->p;
}

int lt_json_write_file(lt_json *j, const char *path, char *err, size_t errn)
{
    size_t n;
    const char *t = lt_json_text(j, &n);
    if (!t) {
        snprintf(err, errn, "%s: %s", path, j->bad ? "out of memory while making the JSON" : "the JSON is unfinished");
        return -1;
    }
    if (strcmp(path, "-") == 0) {
        if (fwrite(t, 1, n, stdout) != n || fflush(stdout) != 0) {
            snprintf(err, errn, "stdout: write failed");
            return -1;
        }
        return 0;
    }
    return lt_io_atomic_write_file(path, t, n, err, errn);
}

void lt_json_meta(lt_json *j, const char *schema, const lt_json_meta_info *m)
{
    static const lt_json_meta_info none = {0};
    if (!m) m = &none;
    const lt_cpu_features *cpu = lt_cpu_get();
    if (schema) lt_json_str(j, "schema", schema);
    lt_json_object(j, "lutra");
    lt_json_str(j, "version", LT_VERSION);
    lt_json_str(j, "revision", LT_GITREV);
    lt_json_object(j, "machine");
    lt_json_str(j, "cpu", cpu->brand[0] ? cpu->brand : NULL);
    lt_json_str(j, "vendor", cpu->vendor[0] ? cpu->vendor : NULL);
    lt_json_str(j, "arch", LT_ARCH);
    lt_json_int(j, "cores_online", lt_cpu_online());
    lt_json_str(j, "simd", m->simd ? m->simd : lt_simd_name(lt_simd_active()));
    if (m->threads > 0) lt_json_int(j, "threads", m->threads);
    else lt_json_null(j, "threads");
    lt_json_end(j);
    lt_json_str(j, "scene", m->scene);
    if (m->scene_source) lt_json_str(j, "scene_source", m->scene_source);
    lt_json_str(j, "environment", m->env);
    lt_json_end(j);
}
