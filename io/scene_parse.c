/* io/scene_parse.c: the scene-file parser (docs/scenes.md). One pass, line by line; a line is
 * whitespace-separated tokens, "double quoted" with \" and \\ escapes where a path has spaces,
 * and '#' starts a comment outside quotes. Every error is "FILE:LINE:COL: expected X, got Y" (or
 * what is wrong with the value there), and nothing is left allocated. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/scene.h"
#include "io/scene_internal.h"
#include "io/file.h"
#include "platform/mem.h"

#define MAX_LINE 8192
#define MAX_TOKENS 128
#define COORD_MAX 1e6 /* |eye|, |target|, |translate|, |scale| */

typedef struct tok {
    const char *s; /* NUL-terminated (in the line scratch buffer) */
    int col;       /* 1-based byte column */
    int quoted;
} tok;

typedef struct ctx {
    const char *file;
    const lt_scene_opts *opts;
    int line;
    tok t[MAX_TOKENS];
    int n, i;
    int eol_col;
    char scratch[MAX_LINE + 2];
    char *err;
    size_t errn;
    int first_size, first_env, first_camera, first_cull;
} ctx;

__attribute__((format(printf, 3, 4))) static int fail(ctx *c, int col, const char *fmt, ...)
{
    int k = snprintf(c->err, c->errn, "%s:%d:%d: ", c->file, c->line, col);
    if (k < 0) k = 0;
    if ((size_t)k < c->errn) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(c->err + k, c->errn - (size_t)k, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* What was found, for messages: 'text' (shortened, control characters escaped) or end of line. */
static const char *got(ctx *c, char *buf, size_t n)
{
    if (c->i >= c->n) return "end of line";
    const char *s = c->t[c->i].s;
    size_t k = 0;
    buf[k++] = '\'';
    for (size_t j = 0; s[j] && k + 8 < n; j++) {
        if (j >= 40) {
            memcpy(buf + k, "...", 3);
            k += 3;
            break;
        }
        unsigned char ch = (unsigned char)s[j];
        if (ch < 32 || ch >= 127) k += (size_t)snprintf(buf + k, n - k, "\\x%02x", ch);
        else buf[k++] = (char)ch;
    }
    buf[k++] = '\'';
    buf[k] = 0;
    return buf;
}

static int col_here(ctx *c) { return c->i < c->n ? c->t[c->i].col : c->eol_col; }

/* Splits one line (without its newline) into tokens. */
static int tokenize(ctx *c, const char *line, size_t len)
{
    c->n = c->i = 0;
    if (len > MAX_LINE) return fail(c, MAX_LINE + 1, "line is longer than %d bytes", MAX_LINE);
    char *out = c->scratch;
    size_t p = 0;
    while (p < len) {
        unsigned char ch = (unsigned char)line[p];
        if (ch == ' ' || ch == '\t' || ch == '\r') {
            p++;
            continue;
        }
        if (ch == '#') break;
        if (ch < 32 || ch == 127) return fail(c, (int)p + 1, "unexpected control character 0x%02x", ch);
        if (c->n >= MAX_TOKENS) return fail(c, (int)p + 1, "too many values on one line (at most %d)", MAX_TOKENS);
        tok *t = &c->t[c->n++];
        t->col = (int)p + 1;
        t->s = out;
        t->quoted = ch == '"';
        if (t->quoted) {
            p++;
            for (;;) {
                if (p >= len) return fail(c, t->col, "unterminated quoted string (expected a closing '\"')");
                ch = (unsigned char)line[p];
                if (ch == '"') {
                    p++;
                    break;
                }
                if (ch == '\\' && p + 1 < len && (line[p + 1] == '"' || line[p + 1] == '\\')) ch = (unsigned char)line[++p];
                else if (ch < 32 || ch == 127) return fail(c, (int)p + 1, "unexpected control character 0x%02x", ch);
                *out++ = (char)ch;
                p++;
            }
            if (p < len && line[p] != ' ' && line[p] != '\t' && line[p] != '\r' && line[p] != '#')
                return fail(c, (int)p + 1, "expected a space after the closing '\"'");
        } else {
            while (p < len) {
                ch = (unsigned char)line[p];
                if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '#') break;
                if (ch < 32 || ch == 127) return fail(c, (int)p + 1, "unexpected control character 0x%02x", ch);
                *out++ = (char)ch;
                p++;
            }
        }
        *out++ = 0;
    }
    c->eol_col = (int)len + 1;
    return 0;
}

static int parse_double(const char *s, double *v)
{
    if (!*s) return -1;
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (*end) return -1;
    return 0;
}

static int is_number(ctx *c)
{
    double v;
    return c->i < c->n && !c->t[c->i].quoted && parse_double(c->t[c->i].s, &v) == 0;
}

static int number(ctx *c, const char *what, double *v, int *col)
{
    char b[64];
    *col = col_here(c);
    if (c->i >= c->n || c->t[c->i].quoted || parse_double(c->t[c->i].s, v) != 0)
        return fail(c, *col, "expected a number for %s, got %s", what, got(c, b, sizeof b));
    if (!isfinite(*v)) return fail(c, *col, "expected a finite number for %s, got %s", what, got(c, b, sizeof b));
    c->i++;
    return 0;
}

/* Values are stored as floats, so the range is checked on the float that is stored, not on the
 * double that was parsed: otherwise `fov 1e-50` passes (0, 180) and is stored as 0. */
static int number_in(ctx *c, const char *what, double lo, double hi, int lo_open, int hi_open, double *v)
{
    int col;
    double d;
    if (number(c, what, &d, &col) != 0) return -1;
    float f = fabs(d) <= FLT_MAX ? (float)d : (d < 0 ? -INFINITY : INFINITY), flo = (float)lo, fhi = (float)hi;
    if (f < flo || f > fhi || (lo_open && f <= flo) || (hi_open && f >= fhi)) {
        int double_ok = !(d < lo || d > hi || (lo_open && d <= lo) || (hi_open && d >= hi));
        if (double_ok)
            return fail(c, col, "%s %.9g (stored as the float %.9g) is outside %s%g, %g%s", what, d, (double)f,
                        lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
        return fail(c, col, "%s %.9g is outside %s%g, %g%s", what, d, lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
    }
    *v = (double)f;
    return 0;
}

static int integer(ctx *c, const char *what, long lo, long hi, long *v)
{
    char b[64];
    int col = col_here(c);
    const char *s = c->i < c->n ? c->t[c->i].s : "";
    char *end;
    errno = 0;
    long x = c->i < c->n && !c->t[c->i].quoted && *s ? strtol(s, &end, 10) : 0;
    if (c->i >= c->n || c->t[c->i].quoted || !*s || *end || errno == ERANGE)
        return fail(c, col, "expected an integer for %s, got %s", what, got(c, b, sizeof b));
    if (x < lo || x > hi) return fail(c, col, "%s %ld is outside %ld..%ld", what, x, lo, hi);
    c->i++;
    *v = x;
    return 0;
}

static int vec3(ctx *c, const char *what, double lim, float out[3])
{
    for (int k = 0; k < 3; k++) {
        double v;
        if (number_in(c, what, -lim, lim, 0, 0, &v) != 0) return -1;
        out[k] = (float)v;
    }
    return 0;
}

/* One value (grey) or three (RGB), each in [lo, hi] or [lo, hi). */
static int rgb(ctx *c, const char *what, double lo, double hi, int hi_open, float out[3])
{
    double v;
    if (number_in(c, what, lo, hi, 0, hi_open, &v) != 0) return -1;
    out[0] = out[1] = out[2] = (float)v;
    if (is_number(c)) {
        char w[64];
        snprintf(w, sizeof w, "%s (green; give 1 value for grey or 3 for RGB)", what);
        if (number_in(c, w, lo, hi, 0, hi_open, &v) != 0) return -1;
        out[1] = (float)v;
        snprintf(w, sizeof w, "%s (blue; give 1 value for grey or 3 for RGB)", what);
        if (number_in(c, w, lo, hi, 0, hi_open, &v) != 0) return -1;
        out[2] = (float)v;
    }
    return 0;
}

static int name(ctx *c, const char *what, char out[LT_SCENE_NAME_MAX])
{
    char b[64];
    int col = col_here(c);
    if (c->i >= c->n) return fail(c, col, "expected a name for %s, got end of line", what);
    const char *s = c->t[c->i].s;
    size_t len = strlen(s);
    if (len == 0 || len >= LT_SCENE_NAME_MAX)
        return fail(c, col, "expected a name of 1..%d characters for %s, got %s", LT_SCENE_NAME_MAX - 1, what,
                    got(c, b, sizeof b));
    for (size_t k = 0; k < len; k++) {
        char ch = s[k];
        int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                 ch == '-' || ch == '.';
        if (!ok)
            return fail(c, col + (int)k + (c->t[c->i].quoted ? 1 : 0),
                        "expected a name (letters, digits, '_', '-', '.') for %s, got %s", what, got(c, b, sizeof b));
    }
    memcpy(out, s, len + 1);
    c->i++;
    return 0;
}

static int word_is(ctx *c, const char *w) { return c->i < c->n && !c->t[c->i].quoted && strcmp(c->t[c->i].s, w) == 0; }

/* A property may appear once per line: seen[k] holds the column it was first given at. */
static int once(ctx *c, int *seen, const char *key)
{
    if (*seen) return fail(c, c->t[c->i].col, "duplicate %s (already given at column %d)", key, *seen);
    *seen = c->t[c->i].col;
    c->i++;
    return 0;
}

static int end_of_line(ctx *c, const char *after)
{
    char b[64];
    if (c->i < c->n) return fail(c, col_here(c), "expected end of line after %s, got %s", after, got(c, b, sizeof b));
    return 0;
}

static int unknown_property(ctx *c, const char *what, const char *expected)
{
    char b[64];
    return fail(c, col_here(c), "expected a %s property (%s), got %s", what, expected, got(c, b, sizeof b));
}

/* A file path as written, resolved against the scene file's folder or the data folder. */
static int path_value(ctx *c, const char *what, char spec[LT_SCENE_PATH_MAX], char out[LT_SCENE_PATH_MAX])
{
    int col = col_here(c);
    if (c->i >= c->n) return fail(c, col, "expected a file path for %s, got end of line", what);
    const char *s = c->t[c->i].s;
    if (!*s) return fail(c, col, "expected a file path for %s, got an empty string", what);
    if (strlen(s) >= LT_SCENE_PATH_MAX) return fail(c, col, "%s path is longer than %d bytes", what, LT_SCENE_PATH_MAX - 1);
    strcpy(spec, s);
    char e[LT_SCENE_PATH_MAX + 256];
    if (strncmp(s, "$data/", 6) == 0) {
        if (lt_scene_resolve_data(c->opts, s + 6, out, LT_SCENE_PATH_MAX, e, sizeof e) != 0)
            return fail(c, col, "%s '%s': %s", what, s, e);
    } else {
        const char *slash = strrchr(c->file, '/');
        if (s[0] == '/' || !slash) {
            strcpy(out, s);
        } else {
            int dl = (int)(slash - c->file);
            if (snprintf(out, LT_SCENE_PATH_MAX, "%.*s/%s", dl, c->file, s) >= LT_SCENE_PATH_MAX)
                return fail(c, col, "%s path is too long once resolved", what);
        }
        if (access(out, R_OK) != 0)
            return fail(c, col, "cannot read %s '%s' (resolved to %s): %s", what, s, out, strerror(errno));
    }
    c->i++;
    return 0;
}

static int ends_with_ci(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    if (a < b) return 0;
    for (size_t k = 0; k < b; k++) {
        char ch = s[a - b + k];
        if (ch >= 'A' && ch <= 'Z') ch = (char)(ch - 'A' + 'a');
        if (ch != suf[k]) return 0;
    }
    return 1;
}

/* ---- one keyword each ---- */

static int first_line(ctx *c, int *first, const char *kw)
{
    if (*first) return fail(c, c->t[0].col, "duplicate '%s' (first given at line %d)", kw, *first);
    *first = c->line;
    return 0;
}

static int kw_size(ctx *c, lt_scene *sc)
{
    long w, h;
    if (first_line(c, &c->first_size, "size") != 0) return -1;
    if (integer(c, "the image width", 1, LT_SCENE_MAX_SIZE, &w) != 0) return -1;
    if (integer(c, "the image height", 1, LT_SCENE_MAX_SIZE, &h) != 0) return -1;
    sc->width = (int)w;
    sc->height = (int)h;
    return end_of_line(c, "size W H");
}

static int kw_environment(ctx *c, lt_scene *sc)
{
    if (first_line(c, &c->first_env, "environment") != 0) return -1;
    if (word_is(c, "studio")) {
        strcpy(sc->env, "studio");
        strcpy(sc->env_spec, "studio");
        c->i++;
    } else if (path_value(c, "environment", sc->env_spec, sc->env) != 0) {
        return -1;
    }
    return end_of_line(c, "the environment");
}

static int kw_cull(ctx *c, lt_scene *sc)
{
    char b[64];
    if (first_line(c, &c->first_cull, "cull") != 0) return -1;
    if (word_is(c, "back")) sc->cull_back = 1;
    else if (word_is(c, "none")) sc->cull_back = 0;
    else return fail(c, col_here(c), "expected 'back' or 'none' for cull, got %s", got(c, b, sizeof b));
    c->i++;
    return end_of_line(c, "cull");
}

static double len3(const float v[3]) { return sqrt((double)v[0] * v[0] + (double)v[1] * v[1] + (double)v[2] * v[2]); }

static int kw_camera(ctx *c, lt_scene *sc)
{
    lt_scene_camera *cam = &sc->camera;
    int kwcol = c->t[0].col;
    if (first_line(c, &c->first_camera, "camera") != 0) return -1;
    int seen[7] = {0}; /* eye target up fov near far dir */
    cam->automatic = word_is(c, "auto");
    if (cam->automatic) c->i++;
    while (c->i < c->n) {
        if (!cam->automatic && word_is(c, "eye")) {
            if (once(c, &seen[0], "eye") || vec3(c, "the camera eye", COORD_MAX, cam->eye)) return -1;
        } else if (!cam->automatic && word_is(c, "target")) {
            if (once(c, &seen[1], "target") || vec3(c, "the camera target", COORD_MAX, cam->target)) return -1;
        } else if (word_is(c, "up")) {
            if (once(c, &seen[2], "up") || vec3(c, "the camera up", COORD_MAX, cam->up)) return -1;
        } else if (word_is(c, "fov")) {
            double v;
            if (once(c, &seen[3], "fov") || number_in(c, "fov", 0, 180, 1, 1, &v)) return -1;
            cam->fov_deg = (float)v;
        } else if (!cam->automatic && word_is(c, "near")) {
            double v;
            if (once(c, &seen[4], "near") || number_in(c, "near", 0, COORD_MAX, 1, 0, &v)) return -1;
            cam->znear = (float)v;
        } else if (!cam->automatic && word_is(c, "far")) {
            double v;
            if (once(c, &seen[5], "far") || number_in(c, "far", 0, COORD_MAX * 10, 1, 0, &v)) return -1;
            cam->zfar = (float)v;
        } else if (cam->automatic && word_is(c, "dir")) {
            if (once(c, &seen[6], "dir") || vec3(c, "the camera dir", COORD_MAX, cam->dir)) return -1;
        } else {
            return unknown_property(c, "camera", cam->automatic ? "dir, up, fov" : "eye, target, up, fov, near, far");
        }
    }
    if (cam->automatic) {
        if (len3(cam->dir) < 1e-6) return fail(c, seen[6] ? seen[6] : kwcol, "camera dir must not be zero");
    } else {
        if (!seen[0] || !seen[1])
            return fail(c, c->eol_col, "expected %s for the camera, got end of line (or use 'camera auto')",
                        !seen[0] ? "eye X Y Z" : "target X Y Z");
        float f[3] = {cam->target[0] - cam->eye[0], cam->target[1] - cam->eye[1], cam->target[2] - cam->eye[2]};
        if (len3(f) < 1e-6) return fail(c, seen[1], "the camera target must differ from the eye");
        if (!(cam->zfar > cam->znear))
            return fail(c, seen[5] ? seen[5] : c->eol_col, "far %.9g must be greater than near %.9g", cam->zfar,
                        cam->znear);
        if (cam->zfar / cam->znear > 1e7)
            return fail(c, seen[5] ? seen[5] : c->eol_col, "far/near = %.3g is above 1e7 (depth precision)",
                        cam->zfar / cam->znear);
    }
    /* up must not be parallel to the view direction */
    const float *d = cam->automatic ? cam->dir : (const float[3]){cam->target[0] - cam->eye[0],
                                                                   cam->target[1] - cam->eye[1],
                                                                   cam->target[2] - cam->eye[2]};
    double cx = (double)d[1] * cam->up[2] - (double)d[2] * cam->up[1];
    double cy = (double)d[2] * cam->up[0] - (double)d[0] * cam->up[2];
    double cz = (double)d[0] * cam->up[1] - (double)d[1] * cam->up[0];
    double lu = len3(cam->up), ld = len3(d);
    if (lu < 1e-6 || sqrt(cx * cx + cy * cy + cz * cz) < 1e-6 * lu * ld)
        return fail(c, seen[2] ? seen[2] : kwcol, "camera up (%g %g %g) is zero or parallel to the view direction",
                    cam->up[0], cam->up[1], cam->up[2]);
    return 0;
}

static int kw_material(ctx *c, lt_scene *sc)
{
    char nm[LT_SCENE_NAME_MAX];
    int ncol = col_here(c);
    if (name(c, "the material", nm) != 0) return -1;
    int prev = lt_scene_find_material(sc, nm);
    if (prev >= 0) return fail(c, ncol, "duplicate material '%s'", nm);
    lt_scene_material *m = lt_scene_add_material(sc);
    if (!m) return fail(c, ncol, "too many materials (at most %d) or out of memory", LT_SCENE_MAX_MATERIALS);
    strcpy(m->name, nm);
    int seen[4] = {0};
    while (c->i < c->n) {
        if (word_is(c, "rho")) {
            if (once(c, &seen[0], "rho") || rgb(c, "rho", 0, 1, 0, m->rho)) return -1;
        } else if (word_is(c, "roughness")) {
            double v;
            if (once(c, &seen[1], "roughness") || number_in(c, "roughness", 0, 1, 0, 0, &v)) return -1;
            m->s = (float)v;
        } else if (word_is(c, "reflectivity")) {
            if (once(c, &seen[2], "reflectivity") || rgb(c, "reflectivity", 0, 1, 1, m->r)) return -1;
        } else if (word_is(c, "edgetint")) {
            if (once(c, &seen[3], "edgetint") || rgb(c, "edgetint", 0, 1, 0, m->g)) return -1;
        } else {
            return unknown_property(c, "material", "rho, roughness, reflectivity, edgetint");
        }
    }
    return 0;
}

static int kw_mesh(ctx *c, lt_scene *sc)
{
    char nm[LT_SCENE_NAME_MAX], b[64];
    int ncol = col_here(c);
    if (name(c, "the mesh", nm) != 0) return -1;
    if (lt_scene_find_mesh(sc, nm) >= 0) return fail(c, ncol, "duplicate mesh '%s'", nm);
    lt_scene_mesh tmp;
    memset(&tmp, 0, sizeof tmp);
    strcpy(tmp.name, nm);
    long n;
    if (word_is(c, "sphere")) {
        c->i++;
        int col = col_here(c);
        if (integer(c, "sphere segments", 4, 4096, &n) != 0) return -1;
        if (n & 1) return fail(c, col, "sphere segments %ld must be even", n);
        tmp.kind = LT_SCENE_MESH_SPHERE;
        tmp.n = (int)n;
    } else if (word_is(c, "plane")) {
        c->i++;
        if (integer(c, "plane subdivisions", 1, LT_SCENE_MAX_PLANE_N, &n) != 0) return -1;
        tmp.kind = LT_SCENE_MESH_PLANE;
        tmp.n = (int)n;
    } else if (word_is(c, "file")) {
        c->i++;
        int col = col_here(c);
        if (c->i < c->n && !ends_with_ci(c->t[c->i].s, ".obj") && !ends_with_ci(c->t[c->i].s, ".ply"))
            return fail(c, col, "expected a .obj or .ply file for mesh '%s', got %s", nm, got(c, b, sizeof b));
        if (path_value(c, "mesh file", tmp.spec, tmp.path) != 0) return -1;
        tmp.kind = LT_SCENE_MESH_FILE;
        if (word_is(c, "fit")) {
            tmp.fit = 1;
            c->i++;
        }
    } else {
        return fail(c, col_here(c), "expected 'sphere N', 'plane N' or 'file PATH' for mesh '%s', got %s", nm,
                    got(c, b, sizeof b));
    }
    if (end_of_line(c, "the mesh") != 0) return -1;
    lt_scene_mesh *m = lt_scene_add_mesh(sc);
    if (!m) return fail(c, ncol, "too many meshes (at most %d) or out of memory", LT_SCENE_MAX_MESHES);
    *m = tmp;
    return 0;
}

static int kw_instance(ctx *c, lt_scene *sc)
{
    char me[LT_SCENE_NAME_MAX], ma[LT_SCENE_NAME_MAX];
    int c1 = col_here(c);
    if (name(c, "the instance's mesh", me) != 0) return -1;
    int c2 = col_here(c);
    if (name(c, "the instance's material", ma) != 0) return -1;
    int mi = lt_scene_find_mesh(sc, me), mt = lt_scene_find_material(sc, ma);
    if (mi < 0) return fail(c, c1, "undefined mesh '%s' (define it with a 'mesh' line before this)", me);
    if (mt < 0) return fail(c, c2, "undefined material '%s' (define it with a 'material' line before this)", ma);
    float t[3] = {0, 0, 0}, r[3] = {0, 0, 0}, s[3] = {1, 1, 1};
    int seen[3] = {0};
    while (c->i < c->n) {
        if (word_is(c, "translate")) {
            if (once(c, &seen[0], "translate") || vec3(c, "translate", COORD_MAX, t)) return -1;
        } else if (word_is(c, "rotate")) {
            if (once(c, &seen[1], "rotate") || vec3(c, "rotate (degrees)", 36000, r)) return -1;
        } else if (word_is(c, "scale")) {
            if (once(c, &seen[2], "scale")) return -1;
            for (int k = 0; k < 3; k++) {
                double v;
                int col;
                if (number(c, "scale", &v, &col) != 0) return -1;
                /* checked as the stored float, so the %.9g that `dump scene` writes parses again */
                float f = fabs(v) <= FLT_MAX ? (float)v : INFINITY;
                if (f == 0 || fabsf(f) > (float)COORD_MAX || fabsf(f) < 1e-6f)
                    return fail(c, col, "scale %.9g is outside 1e-6..1e6 in magnitude", v);
                s[k] = f;
                if (k == 0 && !is_number(c)) {
                    s[1] = s[2] = s[0];
                    break;
                }
            }
        } else {
            return unknown_property(c, "instance", "translate, rotate, scale");
        }
    }
    lt_scene_instance *in = lt_scene_add_instance(sc, mi, mt);
    if (!in) return fail(c, c1, "too many instances (at most %d) or out of memory", LT_SCENE_MAX_INSTANCES);
    memcpy(in->translate, t, sizeof t);
    memcpy(in->rotate, r, sizeof r);
    memcpy(in->scale, s, sizeof s);
    lt_scene_instance_matrix(t, r, s, in->model);
    return 0;
}

static int parse_line(ctx *c, lt_scene *sc)
{
    static const struct {
        const char *kw;
        int (*fn)(ctx *, lt_scene *);
    } kws[] = {{"size", kw_size},       {"environment", kw_environment}, {"camera", kw_camera}, {"cull", kw_cull},
               {"material", kw_material}, {"mesh", kw_mesh},             {"instance", kw_instance}};
    if (c->n == 0) return 0;
    char b[64];
    for (size_t k = 0; k < sizeof kws / sizeof kws[0]; k++) {
        if (word_is(c, kws[k].kw)) {
            c->i++;
            return kws[k].fn(c, sc);
        }
    }
    return fail(c, c->t[0].col,
                "expected a keyword (size, environment, camera, cull, material, mesh, instance), got %s",
                got(c, b, sizeof b));
}

int lt_scene_parse(const char *file, const char *text, size_t n, const lt_scene_opts *o, lt_scene *sc, char *err,
                   size_t errn)
{
    if (!file) file = "<scene>";
    const char *base = strrchr(file, '/');
    base = base ? base + 1 : file;
    char nm[LT_SCENE_NAME_MAX];
    snprintf(nm, sizeof nm, "%s", base);
    char *dot = strrchr(nm, '.');
    if (dot && dot != nm) *dot = 0;
    lt_scene_init(sc, nm, file);
    ctx *c = lt_calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errn, "%s: out of memory", file);
        return -1;
    }
    c->file = file;
    c->opts = o;
    c->err = err;
    c->errn = errn;
    int rc = 0;
    size_t p = 0;
    while (p < n && rc == 0) {
        c->line++;
        size_t e = p;
        while (e < n && text[e] != '\n') e++;
        if (memchr(text + p, 0, e - p)) {
            const char *z = memchr(text + p, 0, e - p);
            rc = fail(c, (int)(z - (text + p)) + 1, "unexpected NUL byte (is this a text file?)");
            break;
        }
        rc = tokenize(c, text + p, e - p);
        if (rc == 0) rc = parse_line(c, sc);
        p = e + 1;
    }
    if (rc == 0 && sc->ninstances == 0) {
        snprintf(err, errn, "%s: no instances: expected at least one 'instance MESH MATERIAL' line", file);
        rc = -1;
    }
    lt_free(c);
    if (rc != 0) lt_scene_free(sc);
    return rc;
}

int lt_scene_load_file(const char *path, const lt_scene_opts *o, lt_scene *sc, char *err, size_t errn)
{
    memset(sc, 0, sizeof *sc);
    size_t n;
    /* capped while reading: /dev/zero or a fifo must not grow a buffer before the size check */
    unsigned char *buf = lt_io_read_file(path, LT_IO_MAX_SCENE_FILE, "scene file", &n, err, errn);
    if (!buf) return -1;
    int rc = lt_scene_parse(path, (const char *)buf, n, o, sc, err, errn);
    lt_free(buf);
    return rc;
}
