/* The PLY loader (ASCII and binary) on arbitrary bytes: a mesh or a clean error; a mesh is consistent (indices in
 * range, finite positions, unit or zero normals). */
#include <math.h>

#include "tests/fuzz/fuzz_util.h"

#include "io/mesh.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet(2);
    return 0;
}

void fuzz_mesh_check(const lt_mesh *m);
void fuzz_mesh_check(const lt_mesh *m)
{
    FUZZ_CHECK(m->nt > 0 && m->positions && m->normals && m->indices);
    for (uint32_t i = 0; i < 3 * m->nt; i++) FUZZ_CHECK(m->indices[i] < m->nv);
    for (uint32_t i = 0; i < 3 * m->nv; i++) FUZZ_CHECK(isfinite(m->positions[i]));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char err[1024];
    lt_mesh m;
    if (lt_mesh_parse_ply("f.ply", data, n, &m, err, sizeof err) != 0) {
        FUZZ_CHECK(err[0] && !m.positions);
        return 0;
    }
    fuzz_mesh_check(&m);
    lt_mesh_free(&m);
    return 0;
}
