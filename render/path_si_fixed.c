/* render/path_si_fixed.c: the si-fixed path (render/path.h, render/si_fixed.h). This unit is the
 * integer boundary: once per frame (begin_frame) it converts the world vertices and the camera to
 * integers; once per pixel it converts the raster's float barycentrics (b1, b2) to Q0.30 while it
 * gathers a run. The shading itself is lt_sifx_shade_px / lt_sifx_background_px
 * (si_fixed_px.nofp.c, integer only; the background on the int32 lanes, si_fixed_bg.simd.c), and each run's Q16.16 result is converted to the float
 * framebuffer after shading. Its integer tables are built once, in prepare, from the si-u16
 * build of the scene. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixedpoint/out.h"
#include "platform/dmath.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"
#include "render/frame.h"
#include "render/path_si_tables.h"
#include "render/si_fixed.h"
#include "render/si_fixed_inputs.h"

typedef struct fx_state {
    lt_path_si_own si;
    lt_sifx_tables t;
    int32_t *vert; /* per frame: 6 int32 per world vertex (position - eye, normal) */
    size_t vcap;
    int64_t A[3], Bx[3], By[3];
    int width;
    int lent; /* t is o->sifx's (not freed here) */
} fx_state;

/* The worker's scratch, per tile pixel: xy 2, pix 1, tri 3, b 2, out 3 int32 and fout 3 floats. */
#define SCRATCH_WORDS 14

typedef struct fx_scratch {
    int32_t *xy, *pix, *tri, *b, *out;
    float *fout;
} fx_scratch;

static fx_scratch scratch_of(void *base, int n)
{
    int32_t *w = base;
    size_t N = (size_t)n;
    fx_scratch s = {w, w + 2 * N, w + 3 * N, w + 6 * N, w + 8 * N, (float *)(w + 11 * N)};
    return s;
}

static void release(void *state)
{
    fx_state *s = state;
    if (!s) return;
    if (!s->lent) lt_sifx_free(&s->t);
    lt_path_si_tables_free(&s->si);
    lt_free(s->vert);
    lt_free(s);
}

static int prepare(lt_path_made *out, const lt_path_opts *o, char *err, size_t errn)
{
    fx_state *s = lt_calloc(1, sizeof *s);
    if (!s) {
        if (err && errn) snprintf(err, errn, "out of memory");
        return -1;
    }
    char e2[200];
    if (o->sifx) { /* lent integer tables: nothing to build */
        s->t = *o->sifx;
        s->lent = 1;
    } else if (lt_path_si_tables(&s->si, o, LT_TAB_U16, err, errn) != 0) {
        lt_free(s);
        return -1;
    }
    if (!s->lent && lt_sifx_build(&s->t, s->si.si, e2, sizeof e2) != 0) {
        if (err && errn) snprintf(err, errn, "si-fixed: %s", e2);
        release(s);
        return -1;
    }
    out->state = s;
    out->si = s->si.si;
    out->nmat = s->t.nmat;
    out->bytes = lt_sifx_bytes(&s->t);
    return 0;
}

static int begin_frame(void *state, const lt_path_frame *f, char *err, size_t errn)
{
    fx_state *s = state;
    const lt_render_scene *sc = f->scene;
    const float *wv = f->wv;
    size_t nv = f->nv;
    if (nv > s->vcap) {
        int32_t *v = lt_realloc(s->vert, nv * 6 * sizeof(int32_t));
        if (!v) {
            if (err && errn) snprintf(err, errn, "si-fixed: out of memory");
            return -1;
        }
        s->vert = v;
        s->vcap = nv;
    }
    lt_sifx_frame_verts(wv, nv, sc->camera.eye, s->vert);
    s->width = f->width;
    lt_sifx_camera c;
    lt_sifx_frame_camera(&sc->camera, f->width, f->height, &c);
    memcpy(s->A, c.A, sizeof c.A);
    memcpy(s->Bx, c.Bx, sizeof c.Bx);
    memcpy(s->By, c.By, sizeof c.By);
    return 0;
}

static void put_rgb(float *rgba, const int32_t *pix, const float *f, int n)
{
    for (int i = 0; i < n; i++) {
        float *px = rgba + (size_t)pix[i] * 4;
        px[0] = f[3 * i];
        px[1] = f[3 * i + 1];
        px[2] = f[3 * i + 2];
        px[3] = 1.0f;
    }
}

static int background(void *state, const lt_tile_bg *r, void *scratch)
{
    const fx_state *s = state;
    fx_scratch w = scratch_of(scratch, (r->x1 - r->x0) * (r->y1 - r->y0));
    int nb = 0;
    for (int y = r->y0; y < r->y1; y++)
        for (int x = r->x0; x < r->x1; x++) {
            int p = (y - r->y0) * r->stride + (x - r->x0);
            if (r->draw[p] != LT_RASTER_NONE) continue;
            w.xy[2 * nb] = x;
            w.xy[2 * nb + 1] = y;
            w.pix[nb++] = p;
        }
    if (nb) {
        lt_sifx_background_run(lt_simd_active(), &s->t, s->A, s->Bx, s->By, nb, w.xy, w.out);
        lt_fx_out_float(w.out, (size_t)nb * 3, w.fout);
        put_rgb(r->rgba, w.pix, w.fout, nb);
    }
    return nb;
}

static void shade_run(void *state, const lt_path_run *run)
{
    const fx_state *s = state;
    fx_scratch w = scratch_of(run->scratch, run->n);
    for (int i = 0; i < run->n; i++) {
        int p = run->pix[i];
        const uint32_t *ix = run->indices + 3 * (size_t)run->tri[p];
        for (int k = 0; k < 3; k++) w.tri[3 * i + k] = (int32_t)(run->vfirst + ix[k]);
        /* the integer boundary: the raster's float barycentrics -> Q0.30 */
        float bb[2] = {run->b1[p], run->b2[p]};
        for (int k = 0; k < 2; k++) {
            float c = bb[k] > 0 ? (bb[k] < 1 ? bb[k] : 1) : 0;
            w.b[2 * i + k] = (int32_t)lrintf(c * 1073741824.0f);
        }
    }
    lt_sifx_shade_px(&s->t, run->material, run->n, s->vert, w.tri, w.b, w.out);
    lt_fx_out_float(w.out, (size_t)run->n * 3, w.fout);
    put_rgb(run->rgba, run->pix, w.fout, run->n);
}

const lt_path_ops lt_path_si_fixed_ops = {LT_PATH_SI, SCRATCH_WORDS * sizeof(int32_t), prepare, begin_frame, background,
                                          shade_run, release};
