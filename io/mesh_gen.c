/* io/mesh_gen.c: the UV sphere, normals, bounds and the shared mesh plumbing. */
#include "io/mesh.h"
#include "io/file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "platform/mem.h"
#include "render/chart.h"

void lt_mesh_free(lt_mesh *m)
{
    if (!m) return;
    lt_free(m->positions);
    lt_free(m->normals);
    lt_free(m->uvs);
    lt_free(m->indices);
    memset(m, 0, sizeof *m);
}

int lt_mesh_uv_sphere(int segments, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    if (segments < 4 || segments > 4096 || segments % 2) {
        snprintf(err, errn, "uv sphere: %d segments (expected an even number in 4..4096)", segments);
        return -1;
    }
    const int S = segments;
    const uint32_t nv = lt_chart_sphere_nv(S), nt = lt_chart_sphere_nt(S);
    m->positions = lt_malloc(sizeof(float) * 3 * nv);
    m->normals = lt_malloc(sizeof(float) * 3 * nv);
    m->uvs = lt_malloc(sizeof(float) * 2 * nv);
    m->indices = lt_malloc(sizeof(uint32_t) * 3 * nt);
    if (!m->positions || !m->normals || !m->uvs || !m->indices) {
        lt_mesh_free(m);
        snprintf(err, errn, "uv sphere: out of memory for %d segments", segments);
        return -1;
    }
    /* the chart's own generator (render/chart.h): the same bits on every target */
    uint32_t n = 3 * (uint32_t)lt_chart_sphere(S, m->positions, m->normals, m->uvs, m->indices);
    m->nv = nv;
    m->nt = n / 3;
    return 0;
}

void lt_mesh_compute_normals(lt_mesh *m)
{
    memset(m->normals, 0, sizeof(float) * 3 * m->nv);
    for (uint32_t t = 0; t < m->nt; t++) {
        const uint32_t *ix = &m->indices[3 * t];
        const float *a = &m->positions[3 * ix[0]], *b = &m->positions[3 * ix[1]], *c = &m->positions[3 * ix[2]];
        float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        /* the cross product's length is twice the area: summing it weights by area */
        float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        for (int k = 0; k < 3; k++)
            for (int j = 0; j < 3; j++) m->normals[3 * ix[k] + (uint32_t)j] += n[j];
    }
    for (uint32_t v = 0; v < m->nv; v++) {
        float *n = &m->normals[3 * v];
        float l = sqrtf(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (l > 0 && isfinite(l)) {
            n[0] /= l;
            n[1] /= l;
            n[2] /= l;
        } else {
            n[0] = 0;
            n[1] = 1;
            n[2] = 0;
        }
    }
}

void lt_mesh_bounds(const lt_mesh *m, float lo[3], float hi[3])
{
    for (int k = 0; k < 3; k++) {
        lo[k] = m->nv ? m->positions[k] : 0;
        hi[k] = lo[k];
    }
    for (uint32_t v = 0; v < m->nv; v++)
        for (int k = 0; k < 3; k++) {
            float x = m->positions[3 * v + (uint32_t)k];
            if (x < lo[k]) lo[k] = x;
            if (x > hi[k]) hi[k] = x;
        }
}

unsigned char *lt_mesh_read_file(const char *path, size_t *n, char *err, size_t errn)
{
    return lt_io_read_file(path, LT_IO_MAX_MESH_FILE, "mesh file", n, err, errn);
}

static int ends_with(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    if (a < b) return 0;
    for (size_t i = 0; i < b; i++) {
        char c = s[a - b + i];
        if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
        if (c != suf[i]) return 0;
    }
    return 1;
}

int lt_mesh_load(const char *path, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    if (ends_with(path, ".obj")) return lt_mesh_load_obj(path, m, err, errn);
    if (ends_with(path, ".ply")) return lt_mesh_load_ply(path, m, err, errn);
    snprintf(err, errn, "%s: unknown mesh format (expected a .obj or .ply file)", path);
    return -1;
}
