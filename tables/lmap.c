/* tables/lmap.c: L-map storage, the octahedral mapping, the border and the scalar samplers. */
#include "tables/lmap.h"

#include <math.h>
#include <string.h>

#include "platform/mem.h"

int lt_lmap_alloc(lt_lmap *m, lt_lfmt fmt, int levels, const int *sizes)
{
    memset(m, 0, sizeof *m);
    if (levels < 1 || levels > LT_LMAP_MAX_LEVELS || (unsigned)fmt >= LT_LFMT_COUNT) return -1;
    size_t t = 0;
    for (int k = 0; k < levels; k++) {
        if (sizes[k] < 1 || sizes[k] > 8192) return -1;
        m->size[k] = sizes[k];
        m->offset[k] = t;
        m->s[k] = levels > 1 ? (float)k / (float)(levels - 1) : 0.0f;
        t += (size_t)(sizes[k] + 2) * (size_t)(sizes[k] + 2);
    }
    m->data = lt_calloc(t, lt_lfmt_bytes(fmt));
    if (!m->data) {
        memset(m, 0, sizeof *m);
        return -1;
    }
    m->fmt = fmt;
    m->levels = levels;
    m->texels = t;
    return 0;
}

void lt_lmap_free(lt_lmap *m)
{
    if (!m) return;
    lt_free(m->data);
    memset(m, 0, sizeof *m);
}

size_t lt_lmap_bytes(const lt_lmap *m) { return m->texels * lt_lfmt_bytes(m->fmt); }

int lt_lmap_convert(const lt_lmap *in, lt_lfmt fmt, lt_lmap *out)
{
    if (lt_lmap_alloc(out, fmt, in->levels, in->size) != 0) return -1;
    memcpy(out->s, in->s, sizeof out->s);
    size_t bi = lt_lfmt_bytes(in->fmt), bo = lt_lfmt_bytes(fmt);
    for (size_t i = 0; i < in->texels; i++) {
        float rgb[3];
        lt_lfmt_decode(in->fmt, (const unsigned char *)in->data + i * bi, rgb);
        lt_lfmt_encode(fmt, rgb, (unsigned char *)out->data + i * bo);
    }
    return 0;
}

static size_t tex_index(const lt_lmap *m, int k, int px, int py)
{
    return m->offset[k] + (size_t)py * (size_t)(m->size[k] + 2) + (size_t)px;
}

void lt_lmap_get(const lt_lmap *m, int k, int px, int py, float rgb[3])
{
    size_t b = lt_lfmt_bytes(m->fmt);
    lt_lfmt_decode(m->fmt, (const unsigned char *)m->data + tex_index(m, k, px, py) * b, rgb);
}

void lt_lmap_set(lt_lmap *m, int k, int px, int py, const float rgb[3])
{
    size_t b = lt_lfmt_bytes(m->fmt);
    lt_lfmt_encode(m->fmt, rgb, (unsigned char *)m->data + tex_index(m, k, px, py) * b);
}

void lt_lmap_fill_border(lt_lmap *m, int k)
{
    int n = m->size[k];
    size_t b = lt_lfmt_bytes(m->fmt);
    unsigned char *d = m->data;
    for (int py = 0; py < n + 2; py++)
        for (int px = 0; px < n + 2; px++) {
            if (px > 0 && px <= n && py > 0 && py <= n) continue;
            int ix = px - 1, iy = py - 1;
            /* across the top/bottom edge the map continues mirrored in x, across the left/right
             * edge mirrored in y (the octahedral fold) */
            if (iy < 0) { iy = 0; ix = n - 1 - ix; }
            else if (iy > n - 1) { iy = n - 1; ix = n - 1 - ix; }
            if (ix < 0) { ix = 0; iy = n - 1 - iy; }
            else if (ix > n - 1) { ix = n - 1; iy = n - 1 - iy; }
            memcpy(d + tex_index(m, k, px, py) * b, d + tex_index(m, k, ix + 1, iy + 1) * b, b);
        }
}

static float sgn(float x) { return x < 0 ? -1.0f : 1.0f; }

void lt_octa_from_dir(const float d[3], float *u, float *v)
{
    float l1 = fabsf(d[0]) + fabsf(d[1]) + fabsf(d[2]);
    float a = l1 > 0 ? d[0] / l1 : 0.0f, b = l1 > 0 ? d[2] / l1 : 0.0f;
    if (d[1] < 0) {
        float ta = (1.0f - fabsf(b)) * sgn(a), tb = (1.0f - fabsf(a)) * sgn(b);
        a = ta;
        b = tb;
    }
    *u = a * 0.5f + 0.5f;
    *v = b * 0.5f + 0.5f;
}

void lt_octa_to_dir(float u, float v, float d[3])
{
    float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
    float y = 1.0f - fabsf(a) - fabsf(b), x = a, z = b;
    if (y < 0) {
        x = (1.0f - fabsf(b)) * sgn(a);
        z = (1.0f - fabsf(a)) * sgn(b);
    }
    float r = sqrtf(x * x + y * y + z * z);
    d[0] = x / r;
    d[1] = y / r;
    d[2] = z / r;
}

static void bilinear(const lt_lmap *m, int k, float u, float v, float rgb[3])
{
    int n = m->size[k];
    float fx = u * (float)n + 0.5f, fy = v * (float)n + 0.5f;
    float flx = floorf(fx), fly = floorf(fy);
    int x0 = (int)flx, y0 = (int)fly;
    float tx = fx - flx, ty = fy - fly;
    if (x0 < 0) { x0 = 0; tx = 0; }
    if (x0 > n) { x0 = n; tx = 1; }
    if (y0 < 0) { y0 = 0; ty = 0; }
    if (y0 > n) { y0 = n; ty = 1; }
    if (m->fmt == LT_LFMT_F32) { /* the common case, without per-texel decode dispatch */
        const float *base = (const float *)m->data + m->offset[k] * 3;
        size_t st = (size_t)(n + 2) * 3;
        const float *a = base + (size_t)y0 * st + (size_t)x0 * 3, *c = a + st;
        for (int i = 0; i < 3; i++) {
            float top = a[i] + (a[i + 3] - a[i]) * tx, bot = c[i] + (c[i + 3] - c[i]) * tx;
            rgb[i] = top + (bot - top) * ty;
        }
        return;
    }
    float a[3], b[3], c[3], d[3];
    lt_lmap_get(m, k, x0, y0, a);
    lt_lmap_get(m, k, x0 + 1, y0, b);
    lt_lmap_get(m, k, x0, y0 + 1, c);
    lt_lmap_get(m, k, x0 + 1, y0 + 1, d);
    for (int i = 0; i < 3; i++) {
        float top = a[i] + (b[i] - a[i]) * tx, bot = c[i] + (d[i] - c[i]) * tx;
        rgb[i] = top + (bot - top) * ty;
    }
}

void lt_lmap_sample_level(const lt_lmap *m, const float dir[3], float level, float rgb[3])
{
    float u, v;
    lt_octa_from_dir(dir, &u, &v);
    if (!(level > 0)) level = 0;
    float mx = (float)(m->levels - 1);
    if (level > mx) level = mx;
    int l0 = (int)level;
    float t = level - (float)l0;
    bilinear(m, l0, u, v, rgb);
    if (t > 0 && l0 + 1 < m->levels) {
        float b[3];
        bilinear(m, l0 + 1, u, v, b);
        for (int i = 0; i < 3; i++) rgb[i] = rgb[i] + (b[i] - rgb[i]) * t;
    }
}

void lt_lmap_sample(const lt_lmap *m, const float dir[3], float s, float rgb[3])
{
    lt_lmap_sample_level(m, dir, s * (float)(m->levels - 1), rgb);
}

int lt_lmap_compare(const lt_lmap *a, const lt_lmap *ref, double *rel_rms, double *max_rel)
{
    if (a->levels != ref->levels) return -1;
    for (int k = 0; k < a->levels; k++)
        if (a->size[k] != ref->size[k]) return -1;
    double se = 0, sr = 0, sum = 0, mx = 0;
    size_t cnt = 0;
    for (int k = 0; k < a->levels; k++)
        for (int y = 1; y <= a->size[k]; y++)
            for (int x = 1; x <= a->size[k]; x++) {
                float r[3];
                lt_lmap_get(ref, k, x, y, r);
                for (int c = 0; c < 3; c++) sum += r[c];
                cnt += 3;
            }
    double floor_ = 1e-3 * (cnt ? sum / (double)cnt : 1.0) + 1e-30;
    for (int k = 0; k < a->levels; k++)
        for (int y = 1; y <= a->size[k]; y++)
            for (int x = 1; x <= a->size[k]; x++) {
                float p[3], r[3];
                lt_lmap_get(a, k, x, y, p);
                lt_lmap_get(ref, k, x, y, r);
                for (int c = 0; c < 3; c++) {
                    double d = (double)p[c] - r[c];
                    se += d * d;
                    sr += (double)r[c] * r[c];
                    double e = fabs(d) / (r[c] + floor_);
                    if (e > mx) mx = e;
                }
            }
    *rel_rms = sr > 0 ? sqrt(se / sr) : 0;
    *max_rel = mx;
    return 0;
}
