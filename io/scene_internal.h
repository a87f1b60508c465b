/* io/scene_internal.h: helpers shared by io/scene.c, io/scene_parse.c and io/scene_mesh.c. */
#ifndef LT_IO_SCENE_INTERNAL_H
#define LT_IO_SCENE_INTERNAL_H

#include "io/scene.h"
#include "shading/fresnel.h"

/* The model's reflectivity clamp (DESIGN.md section 1), the "clamp" corner of extremes. */
#define LT_SCENE_R_CLAMP LT_R_MAX

/* Defaults: 1280x720, studio, back faces culled, automatic camera (dir (0, 0.25, 1), fov 40). */
void lt_scene_init(lt_scene *sc, const char *name, const char *source);
/* NULL when a limit (LT_SCENE_MAX_*) is reached or memory runs out. A new material is the
 * default one (rho 0.8, s 0.5, r 0.04, g 0); a new instance has the identity transform. */
lt_scene_material *lt_scene_add_material(lt_scene *sc);
lt_scene_mesh *lt_scene_add_mesh(lt_scene *sc);
lt_scene_instance *lt_scene_add_instance(lt_scene *sc, int mesh, int material);
int lt_scene_find_material(const lt_scene *sc, const char *name);
int lt_scene_find_mesh(const lt_scene *sc, const char *name);
/* <data folder>/rel into out; -1 with the paths tried when the folder or the file is missing. */
int lt_scene_resolve_data(const lt_scene_opts *o, const char *rel, char *out, size_t n, char *err, size_t errn);

#endif
