/* io/env_cube.c: cube maps and crosses into equirects (io/env_cube.h). */
#include "io/env_cube.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/image.h"
#include "platform/mem.h"

int lt_io_cube_lookup(const float d[3], float *s, float *t)
{
    /* OpenGL's lookup of (x, y, z) = (d.x, d.y, -d.z): lutra's right-handed world into the
     * cube map's left-handed one */
    double x = d[0], y = d[1], z = -(double)d[2];
    double ax = fabs(x), ay = fabs(y), az = fabs(z), sc, tc, ma;
    int face;
    if (ax >= ay && ax >= az) {
        face = x >= 0 ? LT_CUBE_PX : LT_CUBE_NX;
        ma = ax, sc = x >= 0 ? -z : z, tc = -y;
    } else if (ay >= az) {
        face = y >= 0 ? LT_CUBE_PY : LT_CUBE_NY;
        ma = ay, sc = x, tc = y >= 0 ? z : -z;
    } else {
        face = z >= 0 ? LT_CUBE_PZ : LT_CUBE_NZ;
        ma = az, sc = z >= 0 ? x : -x, tc = -y;
    }
    if (!(ma > 0)) ma = 1, sc = tc = 0; /* d = 0: any face, its centre */
    *s = (float)(0.5 * (sc / ma + 1.0));
    *t = (float)(0.5 * (tc / ma + 1.0));
    return face;
}

/* Bilinear inside one face, clamped at its edges (the faces' edges meet within half a texel). */
static void face_sample(const float *f, int n, float s, float t, float out[3])
{
    double fx = (double)s * n - 0.5, fy = (double)t * n - 0.5;
    fx = fx < 0 ? 0 : fx > n - 1 ? n - 1 : fx;
    fy = fy < 0 ? 0 : fy > n - 1 ? n - 1 : fy;
    int x0 = (int)fx, y0 = (int)fy, x1 = x0 + 1 < n ? x0 + 1 : x0, y1 = y0 + 1 < n ? y0 + 1 : y0;
    double ax = fx - x0, ay = fy - y0;
    for (int c = 0; c < 3; c++) {
        double a = f[((size_t)y0 * (size_t)n + (size_t)x0) * 3 + (size_t)c], b = f[((size_t)y0 * (size_t)n + (size_t)x1) * 3 + (size_t)c];
        double e = f[((size_t)y1 * (size_t)n + (size_t)x0) * 3 + (size_t)c], g = f[((size_t)y1 * (size_t)n + (size_t)x1) * 3 + (size_t)c];
        out[c] = (float)((a + (b - a) * ax) * (1 - ay) + (e + (g - e) * ax) * ay);
    }
}

int lt_io_cube_to_equirect(const float *const faces[6], int n, lt_image *out, char *err, size_t errn)
{
    memset(out, 0, sizeof *out);
    if (n < 1 || n > LT_IMAGE_MAX_DIM / 4 || (size_t)4 * (size_t)n * 2 * (size_t)n > LT_IMAGE_MAX_PIXELS) {
        snprintf(err, errn, "cube faces of %dx%d make an equirect larger than lutra accepts (%u pixels)", n, n,
                 LT_IMAGE_MAX_PIXELS);
        return -1;
    }
    int w = 4 * n, h = 2 * n;
    if (lt_image_alloc(out, w, h) != 0) {
        snprintf(err, errn, "out of memory for a %dx%d equirect", w, h);
        return -1;
    }
    const double pi = 3.14159265358979323846;
    for (int y = 0; y < h; y++) {
        double th = pi * (y + 0.5) / h;
        for (int x = 0; x < w; x++) {
            double ph = 2 * pi * ((x + 0.5) / w - 0.5);
            float d[3] = {(float)(sin(th) * sin(ph)), (float)cos(th), (float)(-sin(th) * cos(ph))}, s, t;
            int f = lt_io_cube_lookup(d, &s, &t);
            face_sample(faces[f], n, s, t, out->rgb + ((size_t)y * (size_t)w + (size_t)x) * 3);
        }
    }
    return 0;
}

/* Copies the n x n block at block (bx, by) of the cross into dst, turned 180 degrees if asked. */
static void cut(const lt_image *c, int n, int bx, int by, int turn, float *dst)
{
    for (int y = 0; y < n; y++)
        for (int x = 0; x < n; x++) {
            int sx = turn ? n - 1 - x : x, sy = turn ? n - 1 - y : y;
            const float *p = c->rgb + ((size_t)(by * n + sy) * (size_t)c->w + (size_t)(bx * n + sx)) * 3;
            memcpy(dst + ((size_t)y * (size_t)n + (size_t)x) * 3, p, 3 * sizeof(float));
        }
}

int lt_io_cross_to_equirect(const char *name, const lt_image *cross, lt_image *out, char *err, size_t errn)
{
    memset(out, 0, sizeof *out);
    int horiz = 3 * cross->w == 4 * cross->h, vert = 4 * cross->w == 3 * cross->h;
    if (!horiz && !vert) {
        snprintf(err, errn, "%s is %dx%d: a cross is 4:3 (horizontal) or 3:4 (vertical) with square faces", name, cross->w,
                 cross->h);
        return -1;
    }
    int n = horiz ? cross->w / 4 : cross->w / 3;
    /* block (column, row) of each face, GL order +X -X +Y -Y +Z -Z */
    static const int hpos[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
    static const int vpos[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {1, 3}};
    float *buf = lt_malloc((size_t)6 * (size_t)n * (size_t)n * 3 * sizeof(float));
    if (!buf) {
        snprintf(err, errn, "%s: out of memory for its cube faces", name);
        return -1;
    }
    const float *faces[6];
    for (int f = 0; f < 6; f++) {
        float *dst = buf + (size_t)f * (size_t)n * (size_t)n * 3;
        const int *p = horiz ? hpos[f] : vpos[f];
        cut(cross, n, p[0], p[1], vert && f == LT_CUBE_NZ, dst);
        faces[f] = dst;
    }
    int rc = lt_io_cube_to_equirect(faces, n, out, err, errn);
    lt_free(buf);
    return rc;
}

int lt_io_env_load_cube(const char *spec, lt_image *out, char *err, size_t errn)
{
    memset(out, 0, sizeof *out);
    if (strncmp(spec, "cross:", 6) == 0) {
        lt_image c;
        if (lt_io_load_image(spec + 6, &c, NULL, err, errn) != 0) return -1;
        int rc = lt_io_cross_to_equirect(spec + 6, &c, out, err, errn);
        lt_image_free(&c);
        return rc;
    }
    if (strncmp(spec, "cube:", 5) != 0) return 1;
    char list[6 * 1100], *names[6];
    if (snprintf(list, sizeof list, "%s", spec + 5) >= (int)sizeof list) {
        snprintf(err, errn, "'%.60s...': the list of cube faces is too long", spec);
        return -1;
    }
    int k = 0;
    for (char *p = list; k < 6;) {
        names[k++] = p;
        char *comma = strchr(p, ',');
        if (!comma) break;
        *comma = 0;
        p = comma + 1;
    }
    if (k != 6 || strchr(names[5], ',')) {
        snprintf(err, errn, "'%s': expected cube:PX,NX,PY,NY,PZ,NZ (six face files, OpenGL's order), got %d", spec, k);
        return -1;
    }
    lt_image f[6] = {{0}};
    int rc = -1, n = 0;
    for (int i = 0; i < 6; i++) {
        if (lt_io_load_image(names[i], &f[i], NULL, err, errn) != 0) goto done;
        if (f[i].w != f[i].h) {
            snprintf(err, errn, "%s is %dx%d: a cube face must be square", names[i], f[i].w, f[i].h);
            goto done;
        }
        if (i && f[i].w != n) {
            snprintf(err, errn, "%s is %dx%d, but the first face is %dx%d: cube faces must all be the same size", names[i],
                     f[i].w, f[i].h, n, n);
            goto done;
        }
        n = f[i].w;
    }
    const float *faces[6] = {f[0].rgb, f[1].rgb, f[2].rgb, f[3].rgb, f[4].rgb, f[5].rgb};
    rc = lt_io_cube_to_equirect(faces, n, out, err, errn);
done:
    for (int i = 0; i < 6; i++) lt_image_free(&f[i]);
    return rc;
}
