/* bench/shade_repeat.c: for bench/qemu-insn.sh's difference method. Linked into bench/cross_render
 * with -Wl,--wrap=lt_si_shade_rgba,--wrap=lt_sifx_shade_px, it makes every call the frame makes
 * to its shading entry (render/path_si.c -> lt_si_shade_rgba, render/path_si_fixed.c ->
 * lt_sifx_shade_px) run 1 + K times on the very same inputs, K from the environment variable
 * LT_SHADE_REPEAT (default 0). Both entries only write their outputs from const inputs, so the
 * image is unchanged and the extra guest instructions are exactly K times the entries' inclusive
 * count, plus this loop's few instructions per call (a call shades one run of a tile's pixels). */
#include <stdint.h>
#include <stdlib.h>

#include "render/si.h"
#include "render/si_fixed.h"

void __real_lt_si_shade_rgba(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                             const float eye[3], const int32_t *pix, float *rgba);
void __wrap_lt_si_shade_rgba(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                             const float eye[3], const int32_t *pix, float *rgba);
void __real_lt_sifx_shade_px(const lt_sifx_tables *t, int m, int n, const int32_t *vert, const int32_t *tri,
                             const int32_t *b, int32_t *out);
void __wrap_lt_sifx_shade_px(const lt_sifx_tables *t, int m, int n, const int32_t *vert, const int32_t *tri,
                             const int32_t *b, int32_t *out);

static int repeat(void)
{
    static int k = -1;
    if (k < 0) {
        const char *e = getenv("LT_SHADE_REPEAT");
        k = e ? atoi(e) : 0;
        if (k < 0) k = 0;
    }
    return k;
}

void __wrap_lt_si_shade_rgba(const lt_si_tables *t, int m, int n, const float *const p[3], const float *const nrm[3],
                             const float eye[3], const int32_t *pix, float *rgba)
{
    for (int i = 0, k = repeat(); i <= k; i++) __real_lt_si_shade_rgba(t, m, n, p, nrm, eye, pix, rgba);
}

void __wrap_lt_sifx_shade_px(const lt_sifx_tables *t, int m, int n, const int32_t *vert, const int32_t *tri,
                             const int32_t *b, int32_t *out)
{
    for (int i = 0, k = repeat(); i <= k; i++) __real_lt_sifx_shade_px(t, m, n, vert, tri, b, out);
}
