/* io/scene.h: what the renderer draws: camera, image size, environment, materials, meshes and
 * instances. A plain struct, filled from a built-in (chart, bunny, dragon, extremes) or from a
 * scene file (docs/scenes.md has the grammar, the errors and the data-folder search order).
 *
 *   lt_scene sc;
 *   if (lt_scene_load("chart", NULL, &sc, err, sizeof err) != 0) ...   // a name or a file
 *   lt_mesh *meshes;
 *   if (lt_scene_meshes_load(&sc, &meshes, err, sizeof err) != 0) ...   // also resolves `camera auto`
 *   lt_raster_camera cam;  lt_scene_camera_matrices(&sc, &cam);
 *   lt_raster_draw *draws = ...[sc.ninstances];  lt_scene_draws(&sc, meshes, draws);
 *   material of draw i: sc.materials[sc.instances[i].material]
 *   ...
 *   lt_scene_meshes_free(meshes, sc.nmeshes);  lt_scene_free(&sc);
 *
 * Conventions (DESIGN.md, Conventions): right-handed world, +y up; the camera looks along -z of
 * its own frame; matrices are raster/raster.h's: float[16] column-major, m[col*4 + row],
 * OpenGL-style clip space (visible where -w <= z <= w), front faces counter-clockwise. */
#ifndef LT_IO_SCENE_H
#define LT_IO_SCENE_H

#include <stddef.h>
#include <stdio.h>

#include "io/mesh.h"
#include "raster/raster.h"

#define LT_SCENE_NAME_MAX 64      /* names of materials and meshes, including the NUL */
#define LT_SCENE_PATH_MAX 1024    /* file paths, including the NUL */
#define LT_SCENE_MAX_MATERIALS 4096
#define LT_SCENE_MAX_MESHES 4096
#define LT_SCENE_MAX_INSTANCES 65536
#define LT_SCENE_MAX_SIZE LT_RASTER_MAX_SIZE
#define LT_SCENE_MAX_PLANE_N 1024 /* plane subdivisions per side */

typedef struct lt_scene_camera {
    int automatic;         /* 1: frame the instances' world bounds (resolved by lt_scene_meshes_load) */
    float eye[3], target[3], up[3];
    float dir[3];          /* automatic only: from the target towards the eye (need not be unit) */
    float fov_deg;         /* vertical field of view, degrees, in (0, 180) */
    float znear, zfar;     /* 0 < near < far */
} lt_scene_camera;

typedef struct lt_scene_material {
    char name[LT_SCENE_NAME_MAX];
    float rho[3]; /* base colour, [0,1] */
    float s;      /* roughness, [0,1], alpha = s^2 */
    float r[3];   /* reflectivity, [0,1) (the model clamps further to LT_R_MAX) */
    float g[3];   /* edgetint, [0,1] */
} lt_scene_material;

typedef enum lt_scene_mesh_kind {
    LT_SCENE_MESH_FILE = 1, /* OBJ or PLY through io/mesh.h */
    LT_SCENE_MESH_SPHERE,   /* lt_mesh_uv_sphere(n): radius 1 at the origin */
    LT_SCENE_MESH_PLANE,    /* the square [-1,1] x [-1,1] in y = 0, normal +y, n x n quads */
} lt_scene_mesh_kind;

typedef struct lt_scene_mesh {
    char name[LT_SCENE_NAME_MAX];
    lt_scene_mesh_kind kind;
    int n;                        /* sphere segments or plane subdivisions */
    char path[LT_SCENE_PATH_MAX]; /* FILE: the resolved path to open */
    char spec[LT_SCENE_PATH_MAX]; /* FILE: as written ("$data/meshes/x.ply", "x.obj"), for lt_scene_write */
    int fit;                      /* FILE: moved and scaled at load so its bounds are centred at the
                                     origin with the largest side 2 (like the unit sphere) */
} lt_scene_mesh;

typedef struct lt_scene_instance {
    int mesh, material;  /* indices into meshes[] and materials[] */
    float translate[3];
    float rotate[3];     /* degrees about x, then y, then z */
    float scale[3];      /* non-zero */
    float model[16];     /* T * Rz * Ry * Rx * S, column-major (lt_scene_instance_matrix) */
} lt_scene_instance;

typedef struct lt_scene {
    char name[LT_SCENE_NAME_MAX];       /* "chart", or the file's base name */
    char source[LT_SCENE_PATH_MAX];     /* the file it came from, or "builtin" */
    int width, height;
    char env[LT_SCENE_PATH_MAX];        /* "studio" or a resolved file path (for lt_io_env_load) */
    char env_spec[LT_SCENE_PATH_MAX];   /* as written */
    int cull_back;                      /* 1: back faces are culled */
    lt_scene_camera camera;
    lt_scene_material *materials;
    lt_scene_mesh *meshes;
    lt_scene_instance *instances;
    int nmaterials, nmeshes, ninstances;
} lt_scene;

/* Options for the built-ins (NULL: defaults). */
typedef struct lt_scene_opts {
    int segments;         /* chart / extremes sphere segments; 0: 32 */
    const char *data_dir; /* the shared data folder; NULL: lt_scene_data_dir's search */
} lt_scene_opts;

/* Built-in names, NULL-terminated: chart, bunny, dragon, extremes. */
extern const char *const lt_scene_builtin_names[];

/* A built-in by name. bunny and dragon need the data folder: when it or the mesh is missing the
 * error names every path tried. Returns 0 or -1 with why in err. */
int lt_scene_builtin(const char *name, const lt_scene_opts *o, lt_scene *sc, char *err, size_t errn);
/* Scene text; `file` names it in errors and anchors relative paths. Errors read
 * "FILE:LINE:COL: what was expected, got what". */
int lt_scene_parse(const char *file, const char *text, size_t n, const lt_scene_opts *o, lt_scene *sc, char *err,
                   size_t errn);
int lt_scene_load_file(const char *path, const lt_scene_opts *o, lt_scene *sc, char *err, size_t errn);
/* A built-in name, else a file path. */
int lt_scene_load(const char *name_or_file, const lt_scene_opts *o, lt_scene *sc, char *err, size_t errn);
void lt_scene_free(lt_scene *sc);

/* Writes sc in the scene-file format: floats round-trip exactly, file paths as written (spec), so
 * parsing the output from the same folder gives the same scene. Returns 0 or -1 on a write error. */
int lt_scene_write(FILE *f, const lt_scene *sc);

/* Checks one material against DESIGN.md section 1 ranges; returns NULL or what is wrong
 * ("roughness 1.5 is outside [0, 1]") in buf. */
const char *lt_scene_material_check(const lt_scene_material *m, char *buf, size_t n);

/* The shared data folder (holding meshes/ and envmaps/). Search order: $LUTRA_DATA when set (and
 * then only it: a missing folder there is an error), else <dir of the executable>/../../shared/data,
 * else ../shared/data relative to the current folder. Returns 0 with the first folder that
 * exists, or -1 with every path tried in err. */
int lt_scene_data_dir(char *out, size_t n, char *err, size_t errn);

/* Loads meshes[i] for every sc->meshes[i] (files, spheres, planes) into a new array of
 * sc->nmeshes, and resolves an automatic camera from the instances' world bounds. */
int lt_scene_meshes_load(lt_scene *sc, lt_mesh **meshes, char *err, size_t errn);
void lt_scene_meshes_free(lt_mesh *meshes, int n);
/* The plane primitive (see LT_SCENE_MESH_PLANE), n in 1..LT_SCENE_MAX_PLANE_N. */
int lt_scene_mesh_plane(int n, lt_mesh *m, char *err, size_t errn);
/* Frames the world box [lo, hi] with sc->camera.dir and fov: eye, target, up, near, far. */
void lt_scene_frame(lt_scene *sc, const float lo[3], const float hi[3]);

/* Matrices. model = T * Rz * Ry * Rx * S (rotations in degrees, right-handed). */
void lt_scene_instance_matrix(const float translate[3], const float rotate_deg[3], const float scale[3],
                              float model[16]);
/* view = look-at(eye, target, up); proj = perspective(fov, width/height, near, far), OpenGL clip. */
void lt_scene_camera_matrices(const lt_scene *sc, lt_raster_camera *cam);
/* One draw per instance, in order: positions/indices of its mesh, its model matrix, cull flag. */
void lt_scene_draws(const lt_scene *sc, const lt_mesh *meshes, lt_raster_draw *draws);

#endif
