/* io/scene.c: the scene struct: built-ins, validation, matrices, writing, the data folder. The
 * parser is io/scene_parse.c, mesh loading and automatic framing io/scene_mesh.c. */
#include "io/scene.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/scene_internal.h"
#include "platform/mem.h"
#include "render/chart.h"

const char *const lt_scene_builtin_names[] = {"chart", "bunny", "dragon", "extremes", NULL};

void lt_scene_free(lt_scene *sc)
{
    if (!sc) return;
    lt_free(sc->materials);
    lt_free(sc->meshes);
    lt_free(sc->instances);
    memset(sc, 0, sizeof *sc);
}

void lt_scene_init(lt_scene *sc, const char *name, const char *source)
{
    memset(sc, 0, sizeof *sc);
    snprintf(sc->name, sizeof sc->name, "%s", name);
    snprintf(sc->source, sizeof sc->source, "%s", source);
    sc->width = 1280;
    sc->height = 720;
    strcpy(sc->env, "studio");
    strcpy(sc->env_spec, "studio");
    sc->cull_back = 1;
    lt_scene_camera *c = &sc->camera;
    c->automatic = 1;
    c->dir[0] = 0, c->dir[1] = 0.25f, c->dir[2] = 1;
    c->up[1] = 1;
    c->fov_deg = 40;
    c->znear = 0.1f;
    c->zfar = 100;
}

/* Arrays grow by doubling; counts are capped by the LT_SCENE_MAX_* limits before this. */
static int grow(void **p, int n, size_t elem)
{
    if (n != 0 && (n < 8 || (n & (n - 1)))) return 0; /* capacity is max(8, next power of two) */
    size_t cap = n ? 2 * (size_t)n : 8;
    void *q = lt_realloc(*p, cap * elem);
    if (!q) return -1;
    *p = q;
    return 0;
}

lt_scene_material *lt_scene_add_material(lt_scene *sc)
{
    if (sc->nmaterials >= LT_SCENE_MAX_MATERIALS) return NULL;
    if (grow((void **)&sc->materials, sc->nmaterials, sizeof *sc->materials) != 0) return NULL;
    lt_scene_material *m = &sc->materials[sc->nmaterials++];
    memset(m, 0, sizeof *m);
    for (int k = 0; k < 3; k++) m->rho[k] = 0.8f, m->r[k] = 0.04f;
    m->s = 0.5f;
    return m;
}

lt_scene_mesh *lt_scene_add_mesh(lt_scene *sc)
{
    if (sc->nmeshes >= LT_SCENE_MAX_MESHES) return NULL;
    if (grow((void **)&sc->meshes, sc->nmeshes, sizeof *sc->meshes) != 0) return NULL;
    lt_scene_mesh *m = &sc->meshes[sc->nmeshes++];
    memset(m, 0, sizeof *m);
    return m;
}

lt_scene_instance *lt_scene_add_instance(lt_scene *sc, int mesh, int material)
{
    if (sc->ninstances >= LT_SCENE_MAX_INSTANCES) return NULL;
    if (grow((void **)&sc->instances, sc->ninstances, sizeof *sc->instances) != 0) return NULL;
    lt_scene_instance *in = &sc->instances[sc->ninstances++];
    memset(in, 0, sizeof *in);
    in->mesh = mesh;
    in->material = material;
    in->scale[0] = in->scale[1] = in->scale[2] = 1;
    lt_scene_instance_matrix(in->translate, in->rotate, in->scale, in->model);
    return in;
}

int lt_scene_find_material(const lt_scene *sc, const char *name)
{
    for (int i = 0; i < sc->nmaterials; i++)
        if (strcmp(sc->materials[i].name, name) == 0) return i;
    return -1;
}

int lt_scene_find_mesh(const lt_scene *sc, const char *name)
{
    for (int i = 0; i < sc->nmeshes; i++)
        if (strcmp(sc->meshes[i].name, name) == 0) return i;
    return -1;
}

static const char *check3(const char *what, const float v[3], double lo, double hi, int hi_open, char *buf,
                          size_t n)
{
    for (int k = 0; k < 3; k++) {
        double x = v[k];
        if (!isfinite(x)) {
            snprintf(buf, n, "%s is not finite", what);
            return buf;
        }
        if (x < lo || x > hi || (hi_open && x >= hi)) {
            snprintf(buf, n, "%s %.9g is outside [%g, %g%s", what, x, lo, hi, hi_open ? ")" : "]");
            return buf;
        }
    }
    return NULL;
}

const char *lt_scene_material_check(const lt_scene_material *m, char *buf, size_t n)
{
    const char *e;
    if ((e = check3("rho", m->rho, 0, 1, 0, buf, n))) return e;
    float s3[3] = {m->s, m->s, m->s};
    if ((e = check3("roughness", s3, 0, 1, 0, buf, n))) return e;
    if ((e = check3("reflectivity", m->r, 0, 1, 1, buf, n))) return e;
    if ((e = check3("edgetint", m->g, 0, 1, 0, buf, n))) return e;
    return NULL;
}

/* ---- matrices ---- */

void lt_scene_instance_matrix(const float translate[3], const float rotate_deg[3], const float scale[3],
                              float model[16])
{
    const double d2r = 3.14159265358979323846 / 180.0;
    double cx = cos(rotate_deg[0] * d2r), sx = sin(rotate_deg[0] * d2r);
    double cy = cos(rotate_deg[1] * d2r), sy = sin(rotate_deg[1] * d2r);
    double cz = cos(rotate_deg[2] * d2r), sz = sin(rotate_deg[2] * d2r);
    /* R = Rz * Ry * Rx, row-major R[row][col] */
    double R[3][3] = {
        {cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx},
        {sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx},
        {-sy, cy * sx, cy * cx},
    };
    for (int col = 0; col < 3; col++) {
        for (int row = 0; row < 3; row++) model[col * 4 + row] = (float)(R[row][col] * scale[col]);
        model[col * 4 + 3] = 0;
    }
    model[12] = translate[0];
    model[13] = translate[1];
    model[14] = translate[2];
    model[15] = 1;
}

void lt_scene_camera_matrices(const lt_scene *sc, lt_raster_camera *cam)
{
    const lt_scene_camera *c = &sc->camera;
    lt_raster_mat_look_at(cam->view, c->eye, c->target, c->up);
    lt_raster_mat_perspective(cam->proj, c->fov_deg, (double)sc->width / sc->height, c->znear, c->zfar);
}

void lt_scene_draws(const lt_scene *sc, const lt_mesh *meshes, lt_raster_draw *draws)
{
    for (int i = 0; i < sc->ninstances; i++) {
        const lt_scene_instance *in = &sc->instances[i];
        const lt_mesh *m = &meshes[in->mesh];
        lt_raster_draw *d = &draws[i];
        memset(d, 0, sizeof *d);
        d->positions = m->positions;
        d->indices = m->indices;
        d->nv = m->nv;
        d->nt = m->nt;
        memcpy(d->model, in->model, sizeof d->model);
        d->cull_back = sc->cull_back;
    }
}

/* ---- the data folder ---- */

static int is_dir(const char *p) { return access(p, R_OK | X_OK) == 0; }

int lt_scene_data_dir(char *out, size_t n, char *err, size_t errn)
{
    char tried[3][LT_SCENE_PATH_MAX];
    int nt = 0;
    const char *env = getenv("LUTRA_DATA");
    if (env && *env) {
        /* an explicit folder is not second-guessed: missing is an error, not a fallback */
        if (is_dir(env)) {
            snprintf(out, n, "%s", env);
            return 0;
        }
        snprintf(err, errn, "LUTRA_DATA=%s: %s (it should name the shared data folder holding meshes/)", env,
                 strerror(errno));
        return -1;
    }
    char exe[LT_SCENE_PATH_MAX];
    ssize_t k = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (k > 0) {
        exe[k] = 0;
        char *slash = strrchr(exe, '/');
        if (slash) {
            *slash = 0;
            char p[LT_SCENE_PATH_MAX];
            if (snprintf(p, sizeof p, "%s/../../shared/data", exe) < (int)sizeof p) {
                snprintf(tried[nt], sizeof tried[nt], "%s", p);
                nt++;
                if (is_dir(p)) {
                    snprintf(out, n, "%s", p);
                    return 0;
                }
            }
        }
    }
    snprintf(tried[nt], sizeof tried[nt], "../shared/data (from the current folder)");
    nt++;
    if (is_dir("../shared/data")) {
        snprintf(out, n, "../shared/data");
        return 0;
    }
    size_t used = (size_t)snprintf(err, errn, "the shared data folder was not found; tried");
    for (int i = 0; i < nt && used < errn; i++)
        used += (size_t)snprintf(err + used, errn - used, "%s %s", i ? "," : "", tried[i]);
    if (used < errn) snprintf(err + used, errn - used, "; set LUTRA_DATA to the folder holding meshes/");
    return -1;
}

int lt_scene_resolve_data(const lt_scene_opts *o, const char *rel, char *out, size_t n, char *err, size_t errn)
{
    char dir[LT_SCENE_PATH_MAX];
    if (o && o->data_dir) {
        if (!is_dir(o->data_dir)) {
            snprintf(err, errn, "the data folder %s does not exist", o->data_dir);
            return -1;
        }
        snprintf(dir, sizeof dir, "%s", o->data_dir);
    } else if (lt_scene_data_dir(dir, sizeof dir, err, errn) != 0) {
        return -1;
    }
    if (snprintf(out, n, "%s/%s", dir, rel) >= (int)n) {
        snprintf(err, errn, "path too long: %s/%s", dir, rel);
        return -1;
    }
    if (access(out, R_OK) != 0) {
        snprintf(err, errn, "%s: cannot read: %s (data folder %s)", out, strerror(errno), dir);
        return -1;
    }
    return 0;
}

/* ---- built-ins ---- */

static void set3(float d[3], float a, float b, float c) { d[0] = a, d[1] = b, d[2] = c; }

static lt_scene_material *mat(lt_scene *sc, const char *name, float rho, float s, float r, float g)
{
    lt_scene_material *m = lt_scene_add_material(sc);
    if (!m) return NULL;
    snprintf(m->name, sizeof m->name, "%s", name);
    set3(m->rho, rho, rho, rho);
    m->s = s;
    set3(m->r, r, r, r);
    set3(m->g, g, g, g);
    return m;
}

static lt_scene_instance *inst(lt_scene *sc, int mesh, int material, float x, float y, float z, float scale)
{
    lt_scene_instance *in = lt_scene_add_instance(sc, mesh, material);
    if (!in) return NULL;
    set3(in->translate, x, y, z);
    set3(in->scale, scale, scale, scale);
    lt_scene_instance_matrix(in->translate, in->rotate, in->scale, in->model);
    return in;
}

static int prim(lt_scene *sc, const char *name, lt_scene_mesh_kind kind, int n)
{
    lt_scene_mesh *m = lt_scene_add_mesh(sc);
    if (!m) return -1;
    snprintf(m->name, sizeof m->name, "%s", name);
    m->kind = kind;
    m->n = n;
    return sc->nmeshes - 1;
}

static int segments_of(const lt_scene_opts *o, char *err, size_t errn)
{
    int s = o && o->segments ? o->segments : LT_CHART_SEGMENTS;
    if (s < 4 || s > 4096 || (s & 1)) {
        snprintf(err, errn, "sphere segments %d: expected an even number in 4..4096", s);
        return -1;
    }
    return s;
}

/* DESIGN.md section 6: 7x7 spheres, s = row/6, t = col/6 blends dielectric -> copper. */
static int build_chart(lt_scene *sc, const lt_scene_opts *o, char *err, size_t errn)
{
    int seg = segments_of(o, err, errn);
    if (seg < 0) return -1;
    sc->width = LT_CHART_WIDTH;
    sc->height = LT_CHART_HEIGHT;
    lt_scene_camera *c = &sc->camera;
    c->automatic = 0;
    set3(c->eye, 0, 0, LT_CHART_EYE_Z);
    set3(c->target, 0, 0, 0);
    set3(c->up, 0, 1, 0);
    set3(c->dir, 0, 0, 0);
    c->fov_deg = (float)LT_CHART_FOV_DEG;
    c->znear = (float)LT_CHART_ZNEAR;
    c->zfar = (float)LT_CHART_ZFAR;
    int sphere = prim(sc, "sphere", LT_SCENE_MESH_SPHERE, seg);
    if (sphere < 0) goto oom;
    for (int row = 0; row < LT_CHART_ROWS; row++) {
        for (int col = 0; col < LT_CHART_COLS; col++) {
            char name[32];
            snprintf(name, sizeof name, "r%dc%d", row, col);
            lt_scene_material *m = lt_scene_add_material(sc);
            if (!m) goto oom;
            snprintf(m->name, sizeof m->name, "%s", name);
            lt_material cm;
            lt_chart_material(row, col, &cm);
            m->s = cm.s;
            memcpy(m->rho, cm.rho, sizeof m->rho);
            memcpy(m->r, cm.r, sizeof m->r);
            memcpy(m->g, cm.g, sizeof m->g);
            float ctr[3];
            lt_chart_centre(row, col, ctr);
            if (!inst(sc, sphere, sc->nmaterials - 1, ctr[0], ctr[1], ctr[2], 1))
                goto oom;
        }
    }
    return 0;
oom:
    snprintf(err, errn, "out of memory building the chart");
    return -1;
}

/* DESIGN.md section 7: every corner (s, r, g, rho) on a 6 x 6 wall of spheres, above a mirror
 * floor and a rough white floor seen at grazing angles from a low camera. r = 1 is not a valid
 * material (r in [0,1)), so its corner is the largest float below 1, which the model clamps. */
static int build_extremes(lt_scene *sc, const lt_scene_opts *o, char *err, size_t errn)
{
    int seg = segments_of(o, err, errn);
    if (seg < 0) return -1;
    static const float S[3] = {0.0f, 1e-6f, 1.0f};
    const float R[3] = {0.0f, (float)LT_SCENE_R_CLAMP, nextafterf(1.0f, 0.0f)};
    static const float G[2] = {0.0f, 1.0f}, RHO[2] = {0.0f, 1.0f};
    int sphere = prim(sc, "sphere", LT_SCENE_MESH_SPHERE, seg);
    int plane = prim(sc, "plane", LT_SCENE_MESH_PLANE, 16);
    if (sphere < 0 || plane < 0) goto oom;
    /* 36 materials: rows = (s, g) pairs, columns = (r, rho) pairs */
    for (int row = 0; row < 6; row++) {
        for (int col = 0; col < 6; col++) {
            int is = row / 2, ig = row % 2, ir = col / 2, ip = col % 2;
            char name[48];
            snprintf(name, sizeof name, "s%d_g%d_r%d_rho%d", is, ig, ir, ip);
            if (!mat(sc, name, RHO[ip], S[is], R[ir], G[ig])) goto oom;
            if (!inst(sc, sphere, sc->nmaterials - 1, (float)((col - 2.5) * 2.5), (float)((2.5 - row) * 2.5), 0, 1))
                goto oom;
        }
    }
    /* floors just below the wall: left half a sharp conductor mirror, right half rough white */
    if (!mat(sc, "floor_mirror", 0.0f, 0.0f, (float)LT_SCENE_R_CLAMP, 1.0f)) goto oom;
    lt_scene_instance *in = inst(sc, plane, sc->nmaterials - 1, -100, -8.5f, 0, 100);
    if (!in) goto oom;
    if (!mat(sc, "floor_rough", 1.0f, 1.0f, 0.0f, 0.0f)) goto oom;
    if (!(in = inst(sc, plane, sc->nmaterials - 1, 100, -8.5f, 0, 100))) goto oom;
    lt_scene_camera *c = &sc->camera;
    c->automatic = 0;
    /* 1.5 above the floor: the floor recedes to the horizon, mu -> 0 */
    set3(c->eye, 0, -7.0f, 20);
    set3(c->target, 0, -0.5f, 0);
    set3(c->up, 0, 1, 0);
    c->fov_deg = 50;
    c->znear = 0.1f;
    c->zfar = 300;
    return 0;
oom:
    snprintf(err, errn, "out of memory building extremes");
    return -1;
}

/* A real mesh framed automatically: a few instances side by side with distinct materials. */
static int build_mesh_scene(lt_scene *sc, const lt_scene_opts *o, const char *rel, char *err, size_t errn)
{
    lt_scene_mesh *m = lt_scene_add_mesh(sc);
    if (!m) goto oom;
    snprintf(m->name, sizeof m->name, "%s", sc->name);
    m->kind = LT_SCENE_MESH_FILE;
    snprintf(m->spec, sizeof m->spec, "$data/%s", rel);
    if (lt_scene_resolve_data(o, rel, m->path, sizeof m->path, err, errn) != 0) return -1;
    if (!mat(sc, "gold", 0.0f, 0.3f, 0.0f, 0.0f)) goto oom;
    set3(sc->materials[0].r, 0.944f, 0.776f, 0.373f);
    set3(sc->materials[0].g, 0.998f, 0.981f, 0.751f);
    if (!mat(sc, "plastic", 0.8f, 0.4f, 0.04f, 0.0f)) goto oom;
    set3(sc->materials[1].rho, 0.7f, 0.1f, 0.1f);
    if (!mat(sc, "copper_rough", 0.0f, 0.7f, 0.0f, 0.0f)) goto oom;
    set3(sc->materials[2].r, 0.955f, 0.638f, 0.538f);
    set3(sc->materials[2].g, 0.9f, 0.6f, 0.5f);
    m->fit = 1;
    /* three copies of the fitted mesh (largest side 2), turned a little each; automatic framing
     * places the camera from the bounds once the mesh is loaded */
    for (int i = 0; i < 3; i++) {
        lt_scene_instance *in = lt_scene_add_instance(sc, 0, i);
        if (!in) goto oom;
        in->translate[0] = (float)(2.5 * (i - 1));
        in->rotate[1] = (float)(-30 * (i - 1));
        lt_scene_instance_matrix(in->translate, in->rotate, in->scale, in->model);
    }
    sc->camera.automatic = 1;
    return 0;
oom:
    snprintf(err, errn, "out of memory building %s", sc->name);
    return -1;
}

int lt_scene_builtin(const char *name, const lt_scene_opts *o, lt_scene *sc, char *err, size_t errn)
{
    memset(sc, 0, sizeof *sc);
    int rc;
    lt_scene_init(sc, name ? name : "", "builtin");
    if (!name) name = "";
    if (strcmp(name, "chart") == 0) rc = build_chart(sc, o, err, errn);
    else if (strcmp(name, "extremes") == 0) rc = build_extremes(sc, o, err, errn);
    else if (strcmp(name, "bunny") == 0) rc = build_mesh_scene(sc, o, "meshes/bun_zipper_res4.ply", err, errn);
    else if (strcmp(name, "dragon") == 0) rc = build_mesh_scene(sc, o, "meshes/dragon_100k.obj", err, errn);
    else {
        snprintf(err, errn, "unknown built-in scene '%s' (built-ins: chart, bunny, dragon, extremes)", name);
        rc = -1;
    }
    if (rc != 0) lt_scene_free(sc);
    return rc;
}

static int is_builtin(const char *s)
{
    for (int i = 0; lt_scene_builtin_names[i]; i++)
        if (strcmp(s, lt_scene_builtin_names[i]) == 0) return 1;
    return 0;
}

int lt_scene_load(const char *name_or_file, const lt_scene_opts *o, lt_scene *sc, char *err, size_t errn)
{
    if (!name_or_file || !*name_or_file) name_or_file = "chart";
    if (is_builtin(name_or_file)) return lt_scene_builtin(name_or_file, o, sc, err, errn);
    if (!strchr(name_or_file, '/') && !strchr(name_or_file, '.') && access(name_or_file, R_OK) != 0) {
        memset(sc, 0, sizeof *sc);
        snprintf(err, errn, "'%s' is neither a built-in scene (chart, bunny, dragon, extremes) nor a file",
                 name_or_file);
        return -1;
    }
    return lt_scene_load_file(name_or_file, o, sc, err, errn);
}

/* ---- writing ---- */

static void w3(FILE *f, const char *key, const float v[3])
{
    if (v[0] == v[1] && v[1] == v[2]) fprintf(f, " %s %.9g", key, v[0]);
    else fprintf(f, " %s %.9g %.9g %.9g", key, v[0], v[1], v[2]);
}

static void wpath(FILE *f, const char *p)
{
    int plain = *p != 0;
    for (const char *q = p; *q; q++)
        if (*q == ' ' || *q == '\t' || *q == '"' || *q == '#' || *q == '\\') plain = 0;
    if (plain) {
        fputs(p, f);
        return;
    }
    fputc('"', f);
    for (const char *q = p; *q; q++) {
        if (*q == '"' || *q == '\\') fputc('\\', f);
        fputc(*q, f);
    }
    fputc('"', f);
}

int lt_scene_write(FILE *f, const lt_scene *sc)
{
    const lt_scene_camera *c = &sc->camera;
    fprintf(f, "# lutra scene '%s'\n", sc->name);
    fprintf(f, "size %d %d\n", sc->width, sc->height);
    fprintf(f, "environment ");
    wpath(f, sc->env_spec[0] ? sc->env_spec : sc->env);
    fprintf(f, "\ncull %s\n", sc->cull_back ? "back" : "none");
    if (c->automatic) {
        fprintf(f, "camera auto dir %.9g %.9g %.9g up %.9g %.9g %.9g fov %.9g\n", c->dir[0], c->dir[1], c->dir[2],
                c->up[0], c->up[1], c->up[2], c->fov_deg);
    } else {
        fprintf(f, "camera eye %.9g %.9g %.9g target %.9g %.9g %.9g up %.9g %.9g %.9g fov %.9g near %.9g far %.9g\n",
                c->eye[0], c->eye[1], c->eye[2], c->target[0], c->target[1], c->target[2], c->up[0], c->up[1],
                c->up[2], c->fov_deg, c->znear, c->zfar);
    }
    for (int i = 0; i < sc->nmaterials; i++) {
        const lt_scene_material *m = &sc->materials[i];
        fprintf(f, "material %s", m->name);
        w3(f, "rho", m->rho);
        fprintf(f, " roughness %.9g", m->s);
        w3(f, "reflectivity", m->r);
        w3(f, "edgetint", m->g);
        fputc('\n', f);
    }
    for (int i = 0; i < sc->nmeshes; i++) {
        const lt_scene_mesh *m = &sc->meshes[i];
        fprintf(f, "mesh %s ", m->name);
        if (m->kind == LT_SCENE_MESH_SPHERE) fprintf(f, "sphere %d", m->n);
        else if (m->kind == LT_SCENE_MESH_PLANE) fprintf(f, "plane %d", m->n);
        else {
            fputs("file ", f);
            wpath(f, m->spec[0] ? m->spec : m->path);
            if (m->fit) fputs(" fit", f);
        }
        fputc('\n', f);
    }
    for (int i = 0; i < sc->ninstances; i++) {
        const lt_scene_instance *in = &sc->instances[i];
        fprintf(f, "instance %s %s", sc->meshes[in->mesh].name, sc->materials[in->material].name);
        if (in->translate[0] != 0 || in->translate[1] != 0 || in->translate[2] != 0)
            fprintf(f, " translate %.9g %.9g %.9g", in->translate[0], in->translate[1], in->translate[2]);
        if (in->rotate[0] != 0 || in->rotate[1] != 0 || in->rotate[2] != 0)
            fprintf(f, " rotate %.9g %.9g %.9g", in->rotate[0], in->rotate[1], in->rotate[2]);
        if (in->scale[0] != 1 || in->scale[1] != 1 || in->scale[2] != 1) w3(f, "scale", in->scale);
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}
