/* io/mesh.h: triangle meshes for the rasterizer: OBJ and PLY loading, the chart's UV sphere.
 *
 * A loaded mesh is indexed triangles over one vertex array; a vertex is a unique
 * (position, uv, normal) combination of the file. Normals are always present: where the file has
 * none they are generated, area-weighted over the faces that share a position. Errors name the
 * file, the line (text formats) or byte offset (binary PLY), and what was expected; truncated or
 * absurd files (counts beyond the file size, indices out of range) fail cleanly. */
#ifndef LT_IO_MESH_H
#define LT_IO_MESH_H

#include <stddef.h>
#include <stdint.h>

/* Caps checked before anything is allocated (docs/errors.md): vertices and triangles of one
 * mesh, and the item count of any one PLY element. A file is also capped at LT_IO_MAX_MESH_FILE
 * bytes (io/file.h). */
#define LT_MESH_MAX_VERTICES (1u << 26)
#define LT_MESH_MAX_TRIANGLES (1u << 26)
#define LT_MESH_MAX_ELEMENTS (1u << 30)

typedef struct lt_mesh {
    float *positions;  /* 3 * nv */
    float *normals;    /* 3 * nv, unit length */
    float *uvs;        /* 2 * nv, or NULL when the file has no texture coordinates */
    uint32_t *indices; /* 3 * nt, counter-clockwise front faces */
    uint32_t nv, nt;
    int normals_generated; /* 1 when some normals were computed rather than read */
} lt_mesh;

/* By extension (.obj or .ply, any case). Returns 0, or -1 with a message in err. */
int lt_mesh_load(const char *path, lt_mesh *m, char *err, size_t errn);
int lt_mesh_load_obj(const char *path, lt_mesh *m, char *err, size_t errn);
int lt_mesh_load_ply(const char *path, lt_mesh *m, char *err, size_t errn);
/* The same from memory; name is used in messages. */
int lt_mesh_parse_obj(const char *name, const char *data, size_t n, lt_mesh *m, char *err, size_t errn);
int lt_mesh_parse_ply(const char *name, const unsigned char *data, size_t n, lt_mesh *m, char *err, size_t errn);
void lt_mesh_free(lt_mesh *m);

/* UV sphere of radius 1 centred at the origin, as DESIGN.md section 6 and the llvmpipe peer
 * build it: `segments` longitude segments (even, 4..4096) and segments/2 latitude rows,
 * (segments/2 + 1) * (segments + 1) vertices; the pole rows are triangle fans, so it has
 * segments * (segments - 2) triangles. Normals equal positions; uv = (column/S, row/(S/2)). */
int lt_mesh_uv_sphere(int segments, lt_mesh *m, char *err, size_t errn);

/* Area-weighted vertex normals: sum of the face cross products at each vertex, normalized. */
void lt_mesh_compute_normals(lt_mesh *m);
void lt_mesh_bounds(const lt_mesh *m, float lo[3], float hi[3]);

/* Reads a whole file (for the loaders); NULL with a message on failure. *n gets the size. */
unsigned char *lt_mesh_read_file(const char *path, size_t *n, char *err, size_t errn);

#endif
