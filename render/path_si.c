/* render/path_si.c: the float Split Integral paths si-f32, si-f16, si-u16 and si-u8
 * (render/path.h): tables baked for the scene's materials in the path's D format (render/si.h),
 * the frame's interpolated world attributes in, the SIMD kernel's RGBA out. */
#include <stdio.h>
#include <string.h>

#include "platform/mem.h"
#include "render/path_si_tables.h"

static int prepare(lt_path_made *out, const lt_path_opts *o, char *err, size_t errn)
{
    lt_path_si_own *s = lt_calloc(1, sizeof *s);
    if (!s) {
        if (err && errn) snprintf(err, errn, "out of memory");
        return -1;
    }
    if (lt_path_si_tables(s, o, lt_render_path_dfmt(o->path), err, errn) != 0) {
        lt_free(s);
        return -1;
    }
    out->state = s;
    out->si = s->si;
    out->nmat = s->si->nmat;
    out->bytes = lt_si_bytes(s->si);
    return 0;
}

static int background(void *state, const lt_tile_bg *r, void *scratch)
{
    (void)scratch;
    const lt_path_si_own *s = state;
    return lt_tile_background(&s->si->lspec, r);
}

static void shade_run(void *state, const lt_path_run *run)
{
    const lt_path_si_own *s = state;
    lt_si_shade_rgba(s->si, run->material, run->n, run->p, run->nrm, run->eye, run->pix, run->rgba);
}

static void release(void *state)
{
    lt_path_si_tables_free(state);
    lt_free(state);
}

const lt_path_ops lt_path_si_ops = {LT_PATH_WORLD | LT_PATH_SI, 0, prepare, NULL, background, shade_run, release};
