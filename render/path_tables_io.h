/* render/path_tables_io.h: the prepared state of the si paths as a list of named blobs (name,
 * element type, dims, bytes), so that io/tables_dir.c can write it as a file and read it back, and
 * `lutra tables emit-c` can write it as C arrays, without either knowing the structs. No IO here.
 *
 * Each blob is a flat array of 2- or 4-byte elements. The per-material fields of lt_si_mat /
 * lt_sifx_mat become one blob each, material-major ([nmat][n]); scalars become 1-element blobs.
 * A new array in the tables joins with one line in the descriptor lists of path_tables_io.c (the
 * readers refuse a set that lacks a blob the code expects, or whose dims differ). */
#ifndef LT_RENDER_PATH_TABLES_IO_H
#define LT_RENDER_PATH_TABLES_IO_H

#include <stddef.h>
#include <stdint.h>

#include "render/si.h"
#include "render/si_fixed.h"

typedef enum lt_blob_type { LT_BLOB_U32 = 0, LT_BLOB_I32 = 1, LT_BLOB_F32 = 2, LT_BLOB_U16 = 3 } lt_blob_type;

#define LT_BLOB_NAME_MAX 32
#define LT_BLOB_MAX 64

typedef struct lt_blob {
    char name[LT_BLOB_NAME_MAX];
    lt_blob_type type;
    uint32_t count;    /* elements */
    uint32_t dims[2];  /* [outer, inner]: count = dims[0] * dims[1] (inner 1 for flat arrays) */
    const void *data;  /* host byte order */
    size_t bytes;      /* count * element size */
    void *own;         /* what lt_blobs_free frees (gathered per-material fields), or NULL */
} lt_blob;

typedef struct lt_blobs {
    int n;
    lt_blob b[LT_BLOB_MAX];
} lt_blobs;

size_t lt_blob_elem_size(lt_blob_type t);
const char *lt_blob_type_name(lt_blob_type t); /* "u32", "i32", "f32", "u16" */
const lt_blob *lt_blobs_find(const lt_blobs *s, const char *name);
void lt_blobs_free(lt_blobs *s);

/* The blobs of float si tables: point into t (which must outlive them) or own gathered copies.
 * Returns 0 or -1 (out of memory, too many blobs) with why. */
int lt_si_to_blobs(const lt_si_tables *t, lt_blobs *out, char *err, size_t errn);
/* Rebuilds tables from blobs (allocating as lt_si_build does; free with lt_si_free). Checks every
 * blob's presence, type and dims against the scalars. Returns 0 or -1 with why. */
int lt_si_from_blobs(lt_si_tables *t, const lt_blobs *in, char *err, size_t errn);

/* The blobs of si-fixed's integer tables (the integer encoding: dense unorm16 slices, Q2.30 decode,
 * Q16.16 SH, RGBM16 L_spec). */
int lt_sifx_to_blobs(const lt_sifx_tables *t, lt_blobs *out, char *err, size_t errn);
/* si-fixed tables over the blobs' data without copying the big arrays (fx->d and fx->env point
 * into the blobs, which must outlive fx and are never written): what a firmware image holding
 * `lutra tables emit-c` arrays calls. Only fx->mat is allocated; free with lt_sifx_release_view. */
int lt_sifx_view_blobs(lt_sifx_tables *fx, const lt_blobs *in, char *err, size_t errn);
void lt_sifx_release_view(lt_sifx_tables *fx);

/* out = in with only the L_spec levels a material with a single-scattering lobe reads, and level
 * 0 (the background's): the plan's environment terms (render/si_plan.h). The levels keep their
 * texels and order; materials' level indices are renumbered. Renders the same bits as in.
 * out owns its arrays (lt_sifx_free). Returns 0 or -1 (out of memory). */
int lt_sifx_prune_levels(lt_sifx_tables *out, const lt_sifx_tables *in, char *err, size_t errn);

#endif
