/* cli/render_exr.h: the EXR `lutra render` writes, named and described as compositors expect:
 * R, G, B, A; Z (linear camera depth) beside windowDepth; N.X, N.Y, N.Z; instanceId (the draw)
 * beside triangleId; overdraw; and header attributes that say what made it (software, version,
 * revision, path, spp, seed, scene, environment, camera: the standard worldToCamera and
 * worldToNDC). docs/outputs.md lists every channel and attribute. */
#ifndef LT_CLI_RENDER_EXR_H
#define LT_CLI_RENDER_EXR_H

#include <stddef.h>
#include <stdint.h>

#include "io/scene.h"
#include "render/frame.h"

typedef struct lt_cli_render_meta {
    const lt_scene *sc;    /* the scene as rendered (size, camera resolved) */
    const char *env;       /* the environment: "studio" or a path */
    const char *path_name; /* shading path */
    const char *model;     /* lt_model_kind_name: "original", "reduced", "bound", "albedo" */
    int spp;               /* is/fis samples (0 for si paths) */
    uint32_t seed;
    double exposure;
} lt_cli_render_meta;

/* The LT_AOV_* the frame must keep for these outputs (LT_AOV_DRAW for the instance id and for
 * coverage alpha). */
int lt_cli_render_exr_aovs(int aovs, int alpha);

/* Writes the frame. aovs: LT_AOV_* layers asked for; as_float: colour and normals as float (Z and
 * windowDepth are float always, ids uint); alpha: A is coverage (1 covered, 0 background) and the
 * background's RGB is 0, so the image is premultiplied as OpenEXR defines; else A is the frame's.
 * Returns 0 or -1 with why. */
int lt_cli_render_write_exr(const char *path, const lt_frame *f, int aovs, int as_float, int alpha,
                            const lt_cli_render_meta *m, char *err, size_t errn);

/* Linear camera depth (distance along the view axis) of a window depth wd in [0, 1] under an
 * OpenGL perspective with planes n < f: n f / (f - wd (f - n)); wd = 1 (background) gives f. */
double lt_cli_linear_depth(double wd, double n, double f);

/* OpenEXR's worldToCamera (left-handed, +z the view direction) and worldToNDC ((0, 0) the top-left
 * of the display window, (1, 1) the bottom-right) of the scene's camera, in OpenEXR's order. */
void lt_cli_exr_camera(const lt_scene *sc, float world_to_camera[16], float world_to_ndc[16]);

#endif
