/* io/scene_mesh.c: turning a scene's mesh definitions into lt_mesh (files through io/mesh.h, the
 * UV sphere, the plane), fitting, and the automatic camera. */
#include <math.h>
#include <string.h>

#include "io/scene.h"
#include "io/scene_internal.h"
#include "platform/mem.h"

int lt_scene_mesh_plane(int n, lt_mesh *m, char *err, size_t errn)
{
    memset(m, 0, sizeof *m);
    if (n < 1 || n > LT_SCENE_MAX_PLANE_N) {
        snprintf(err, errn, "plane subdivisions %d: expected 1..%d", n, LT_SCENE_MAX_PLANE_N);
        return -1;
    }
    uint32_t side = (uint32_t)n + 1, nv = side * side, nt = 2u * (uint32_t)n * (uint32_t)n;
    m->positions = lt_malloc(sizeof(float) * 3 * nv);
    m->normals = lt_malloc(sizeof(float) * 3 * nv);
    m->uvs = lt_malloc(sizeof(float) * 2 * nv);
    m->indices = lt_malloc(sizeof(uint32_t) * 3 * nt);
    if (!m->positions || !m->normals || !m->uvs || !m->indices) {
        lt_mesh_free(m);
        snprintf(err, errn, "out of memory for a plane of %d x %d quads", n, n);
        return -1;
    }
    m->nv = nv;
    m->nt = nt;
    for (uint32_t j = 0; j < side; j++) {
        for (uint32_t i = 0; i < side; i++) {
            uint32_t v = j * side + i;
            float u = (float)i / (float)n, w = (float)j / (float)n;
            m->positions[3 * v + 0] = 2 * u - 1;
            m->positions[3 * v + 1] = 0;
            m->positions[3 * v + 2] = 2 * w - 1;
            m->normals[3 * v + 0] = 0;
            m->normals[3 * v + 1] = 1;
            m->normals[3 * v + 2] = 0;
            m->uvs[2 * v + 0] = u;
            m->uvs[2 * v + 1] = w;
        }
    }
    /* counter-clockwise seen from +y: (x, z) -> (x, z+1) -> (x+1, z) */
    uint32_t *ix = m->indices;
    for (uint32_t j = 0; j < (uint32_t)n; j++) {
        for (uint32_t i = 0; i < (uint32_t)n; i++) {
            uint32_t a = j * side + i, b = a + 1, c = a + side, d = c + 1;
            *ix++ = a, *ix++ = c, *ix++ = b;
            *ix++ = b, *ix++ = c, *ix++ = d;
        }
    }
    return 0;
}

/* Centre the bounds at the origin and scale the largest side to 2. */
static void fit(lt_mesh *m)
{
    float lo[3], hi[3];
    lt_mesh_bounds(m, lo, hi);
    double ext = 0, c[3];
    for (int k = 0; k < 3; k++) {
        c[k] = 0.5 * ((double)lo[k] + hi[k]);
        if (hi[k] - lo[k] > ext) ext = (double)hi[k] - lo[k];
    }
    double s = ext > 0 ? 2.0 / ext : 1.0;
    for (uint32_t v = 0; v < m->nv; v++)
        for (int k = 0; k < 3; k++) {
            float *p = &m->positions[3 * v + (uint32_t)k];
            *p = (float)((*p - c[k]) * s);
        }
}

void lt_scene_meshes_free(lt_mesh *meshes, int n)
{
    if (!meshes) return;
    for (int i = 0; i < n; i++) lt_mesh_free(&meshes[i]);
    lt_free(meshes);
}

void lt_scene_frame(lt_scene *sc, const float lo[3], const float hi[3])
{
    lt_scene_camera *c = &sc->camera;
    double ctr[3], h[3], f[3], dl = 0;
    for (int k = 0; k < 3; k++) {
        ctr[k] = 0.5 * ((double)lo[k] + hi[k]);
        h[k] = 0.5 * ((double)hi[k] - lo[k]);
        if (!(h[k] >= 0)) h[k] = 0;
        dl += (double)c->dir[k] * c->dir[k];
    }
    dl = sqrt(dl);
    if (!(dl > 0)) {
        c->dir[0] = 0, c->dir[1] = 0, c->dir[2] = 1;
        dl = 1;
    }
    for (int k = 0; k < 3; k++) f[k] = -c->dir[k] / dl; /* view direction, eye -> target */
    /* camera right = f x up, true up = right x f (as the look-at builds them) */
    double r[3] = {f[1] * c->up[2] - f[2] * c->up[1], f[2] * c->up[0] - f[0] * c->up[2], f[0] * c->up[1] - f[1] * c->up[0]};
    double rl = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (!(rl > 0)) rl = 1;
    for (int k = 0; k < 3; k++) r[k] /= rl;
    double u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
    /* the box's half extents along the camera axes */
    double ex = 0, ey = 0, ez = 0;
    for (int k = 0; k < 3; k++) {
        ex += fabs(r[k]) * h[k];
        ey += fabs(u[k]) * h[k];
        ez += fabs(f[k]) * h[k];
    }
    if (!(ex > 0 || ey > 0 || ez > 0)) ex = ey = ez = 1;
    const double PI = 3.14159265358979323846;
    double tv = tan(c->fov_deg * PI / 360.0), th = tv * sc->width / sc->height;
    /* the front face of the box (at distance dist - ez) fits both fields of view, 8% margin */
    double dist = 1.08 * (ex / th > ey / tv ? ex / th : ey / tv) + ez;
    for (int k = 0; k < 3; k++) {
        c->target[k] = (float)ctr[k];
        c->eye[k] = (float)(ctr[k] - f[k] * dist);
    }
    double R = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    double nearv = 0.5 * (dist - R), farv = 2.0 * (dist + R);
    if (nearv < dist * 1e-3) nearv = dist * 1e-3;
    c->znear = (float)nearv;
    c->zfar = (float)farv;
}

int lt_scene_meshes_load(lt_scene *sc, lt_mesh **out, char *err, size_t errn)
{
    *out = NULL;
    lt_mesh *ms = lt_calloc(sc->nmeshes ? (size_t)sc->nmeshes : 1, sizeof *ms);
    if (!ms) {
        snprintf(err, errn, "%s: out of memory for meshes", sc->source);
        return -1;
    }
    for (int i = 0; i < sc->nmeshes; i++) {
        const lt_scene_mesh *d = &sc->meshes[i];
        int rc;
        if (d->kind == LT_SCENE_MESH_SPHERE) rc = lt_mesh_uv_sphere(d->n, &ms[i], err, errn);
        else if (d->kind == LT_SCENE_MESH_PLANE) rc = lt_scene_mesh_plane(d->n, &ms[i], err, errn);
        else rc = lt_mesh_load(d->path, &ms[i], err, errn);
        if (rc == 0 && ms[i].nt == 0) {
            snprintf(err, errn, "%s: mesh '%s' has no triangles", d->kind == LT_SCENE_MESH_FILE ? d->path : sc->source,
                     d->name);
            rc = -1;
        }
        if (rc != 0) {
            lt_scene_meshes_free(ms, i + 1);
            return -1;
        }
        if (d->fit) fit(&ms[i]);
    }
    if (sc->camera.automatic) {
        float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (int i = 0; i < sc->ninstances; i++) {
            const lt_scene_instance *in = &sc->instances[i];
            float ml[3], mh[3];
            lt_mesh_bounds(&ms[in->mesh], ml, mh);
            for (int corner = 0; corner < 8; corner++) {
                float p[3] = {corner & 1 ? mh[0] : ml[0], corner & 2 ? mh[1] : ml[1], corner & 4 ? mh[2] : ml[2]};
                for (int r = 0; r < 3; r++) {
                    double w = in->model[12 + r];
                    for (int k = 0; k < 3; k++) w += (double)in->model[k * 4 + r] * p[k];
                    if (w < lo[r]) lo[r] = (float)w;
                    if (w > hi[r]) hi[r] = (float)w;
                }
            }
        }
        lt_scene_frame(sc, lo, hi);
    }
    *out = ms;
    return 0;
}
