/* io/json.h: the one JSON writer every JSON file of lutra goes through (bench, error, dump
 * sidecars), so that no string reaches a file unescaped and every file says what made it.
 *
 *   lt_json j;  lt_json_init(&j);
 *   lt_json_object(&j, NULL);               // the top-level object
 *   lt_json_meta(&j, "lutra-bench/2", &(lt_json_meta_info){.scene = "chart", .env = "studio"});
 *   lt_json_array(&j, "results");
 *     lt_json_object(&j, NULL); lt_json_num(&j, "ms", 1.5); lt_json_end(&j);
 *   lt_json_end(&j);  lt_json_end(&j);
 *   lt_json_write_file(&j, "bench.json", err, sizeof err);   // atomic; "-" is stdout
 *
 * Strings: '"' and '\\' are escaped, control bytes (< 0x20 and 0x7f) become \n, \t, ... or \u00XX,
 * valid UTF-8 passes through, and every byte that is not part of a valid UTF-8 sequence (overlong
 * forms, surrogates, code points above U+10FFFF, truncated sequences) becomes U+FFFD, so the
 * output is always valid JSON and valid UTF-8 whatever a path or a scene name holds. Numbers that
 * are not finite are written as null (JSON has no Inf or NaN). Keys are escaped the same way.
 * Nesting is limited to LT_JSON_MAX_DEPTH; deeper calls, an end without a begin, or a failed
 * allocation set j->bad, and lt_json_text then fails instead of returning broken text. */
#ifndef LT_IO_JSON_H
#define LT_IO_JSON_H

#include <stddef.h>
#include <stdint.h>

#define LT_JSON_MAX_DEPTH 16

typedef struct lt_json {
    char *p;
    size_t n, cap;
    int depth;
    int count[LT_JSON_MAX_DEPTH]; /* values written so far at each level (for the commas) */
    char kind[LT_JSON_MAX_DEPTH]; /* '{' or '[' */
    int bad;                      /* out of memory or misuse: the text is not to be trusted */
} lt_json;

void lt_json_init(lt_json *j);
void lt_json_free(lt_json *j);

/* key is NULL inside an array and at the top level, else the member name. */
void lt_json_object(lt_json *j, const char *key);
void lt_json_array(lt_json *j, const char *key);
void lt_json_end(lt_json *j); /* closes the innermost object or array */
void lt_json_str(lt_json *j, const char *key, const char *v); /* v NULL: null */
void lt_json_num(lt_json *j, const char *key, double v);      /* the shortest %.15g..%.17g that round-trips; not finite: null */
void lt_json_numf(lt_json *j, const char *key, double v, int digits); /* %.<digits>g, for tables of figures */
void lt_json_int(lt_json *j, const char *key, long long v);
void lt_json_uint(lt_json *j, const char *key, uint64_t v);
void lt_json_bool(lt_json *j, const char *key, int v);
void lt_json_null(lt_json *j, const char *key);

/* The finished text (NUL-terminated, ending in a newline): NULL while objects are open or after
 * an error. *n (may be NULL) gets its length. */
const char *lt_json_text(lt_json *j, size_t *n);
/* Writes the text atomically to path (io/atomic.h), or to stdout for "-". 0, or -1 with why. */
int lt_json_write_file(lt_json *j, const char *path, char *err, size_t errn);

/* Escapes src (len bytes) as the inside of a JSON string into dst (NUL-terminated, truncated at a
 * character boundary if dstn is too small). Returns the length the whole escape needs. */
size_t lt_json_escape(char *dst, size_t dstn, const char *src, size_t len);

/* What every JSON file of lutra says about where it came from (lt_json_meta). */
typedef struct lt_json_meta_info {
    const char *scene;  /* scene name (or NULL: null) */
    const char *scene_source; /* file or "builtin" (NULL: omitted) */
    const char *env;    /* environment: "studio", a path, or NULL (none) */
    int threads;        /* worker threads (0: null) */
    const char *simd;   /* SIMD backend name (NULL: the active one) */
} lt_json_meta_info;

/* Writes "schema": schema (unless NULL: the caller wrote it) and a "lutra" object: version (LT_VERSION), revision (LT_GITREV), the
 * machine (CPU brand and vendor, architecture, online cores, SIMD backend, threads), the scene
 * and the environment. Inside the top-level object. */
void lt_json_meta(lt_json *j, const char *schema, const lt_json_meta_info *m);

#endif
