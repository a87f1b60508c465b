/* render/si_fixed_frame.c: the frame's si-fixed hook (render/si_fixed.h). This unit is the
 * integer boundary: once per frame it converts the world vertices and the camera to integers;
 * once per pixel it converts the raster's float barycentrics (b1, b2) to Q0.30 while it gathers
 * the tile. The shading itself is lt_sifx_shade_px / lt_sifx_background_px (si_fixed_px.nofp.c,
 * integer only), and the tile's Q16.16 result is converted to the float RGBA framebuffer once per
 * tile, after shading. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fixedpoint/out.h"
#include "platform/dmath.h"
#include "platform/mem.h"
#include "raster/raster.h"
#include "render/frame.h"
#include "render/si_fixed.h"

typedef struct fx_worker {
    int32_t *tri, *b, *out, *pix, *xy, *order;
    uint32_t *mat, *distinct, *count;
    int32_t *start;
    float *fout;
} fx_worker;

struct lt_sifx_frame {
    lt_sifx_tables t;
    int built;
    const lt_si_tables *key_si; /* the si build the integer tables came from */
    const void *key_d, *key_l;
    double key_ms;
    int key_nmat;
    int32_t *vert;
    size_t vcap;
    const float *wv;
    int64_t A[3], Bx[3], By[3];
    fx_worker *w;
    int nw, ts, nmat_cap, width;
};

const lt_sifx_tables *lt_sifx_frame_tables(const lt_sifx_frame *fx) { return fx ? &fx->t : NULL; }

static void workers_free(lt_sifx_frame *fx)
{
    for (int i = 0; i < fx->nw; i++) {
        fx_worker *w = &fx->w[i];
        lt_free(w->tri), lt_free(w->b), lt_free(w->out), lt_free(w->pix), lt_free(w->xy), lt_free(w->order);
        lt_free(w->mat), lt_free(w->distinct), lt_free(w->count), lt_free(w->start), lt_free(w->fout);
    }
    lt_free(fx->w);
    fx->w = NULL;
    fx->nw = 0;
}

void lt_sifx_frame_free(lt_sifx_frame *fx)
{
    if (!fx) return;
    lt_sifx_free(&fx->t);
    workers_free(fx);
    lt_free(fx->vert);
    lt_free(fx);
}

static int fail(char *err, unsigned long errn, const char *msg)
{
    if (err && errn) snprintf(err, errn, "si-fixed: %s", msg);
    return -1;
}

/* the power of two that brings max |x| below 2^29 */
static double scale_for(double mx)
{
    if (!(mx > 0) || !isfinite(mx)) return 1.0;
    int e;
    frexp(mx, &e); /* mx < 2^e */
    return ldexp(1.0, 29 - e);
}

static int32_t to_int(double x, double s)
{
    double v = floor(x * s + 0.5);
    if (!(v > -536870912.0)) v = v < 0 ? -536870912.0 : 0.0; /* NaN -> 0 */
    if (v > 536870912.0) v = 536870912.0;
    return (int32_t)v;
}

int lt_sifx_frame_begin(lt_sifx_frame **fp, const lt_si_tables *si, const lt_render_scene *sc, const float *wv,
                        size_t nv, int workers, int tile, int width, int height, char *err, unsigned long errn)
{
    lt_sifx_frame *fx = *fp;
    if (!fx) {
        fx = lt_calloc(1, sizeof *fx);
        if (!fx) return fail(err, errn, "out of memory");
        *fp = fx;
    }
    if (!fx->built || fx->key_si != si || fx->key_d != si->d || fx->key_l != si->lspec.data || fx->key_ms != si->build_ms ||
        fx->key_nmat != si->nmat) {
        lt_sifx_free(&fx->t);
        fx->built = 0;
        char e2[200];
        if (lt_sifx_build(&fx->t, si, e2, sizeof e2) != 0) return fail(err, errn, e2);
        fx->built = 1;
        fx->key_si = si, fx->key_d = si->d, fx->key_l = si->lspec.data, fx->key_ms = si->build_ms, fx->key_nmat = si->nmat;
    }
    int ts = tile * tile;
    int nm = sc->nmaterials > 0 ? sc->nmaterials : 1;
    if (fx->nw != workers || fx->ts != ts || fx->nmat_cap < nm) {
        workers_free(fx);
        fx->w = lt_calloc((size_t)workers, sizeof *fx->w);
        if (!fx->w) return fail(err, errn, "out of memory");
        fx->nw = workers;
        fx->ts = ts;
        fx->nmat_cap = nm;
        for (int i = 0; i < workers; i++) {
            fx_worker *w = &fx->w[i];
            size_t n = (size_t)ts;
            w->tri = lt_malloc(n * 3 * sizeof(int32_t));
            w->b = lt_malloc(n * 2 * sizeof(int32_t));
            w->out = lt_malloc(n * 3 * sizeof(int32_t));
            w->pix = lt_malloc(n * sizeof(int32_t));
            w->xy = lt_malloc(n * 2 * sizeof(int32_t));
            w->order = lt_malloc(n * sizeof(int32_t));
            w->mat = lt_malloc(n * sizeof(uint32_t));
            w->distinct = lt_malloc(n * sizeof(uint32_t));
            w->count = lt_calloc((size_t)nm, sizeof(uint32_t));
            w->start = lt_malloc((size_t)nm * sizeof(int32_t));
            w->fout = lt_malloc(n * 3 * sizeof(float));
            if (!w->tri || !w->b || !w->out || !w->pix || !w->xy || !w->order || !w->mat || !w->distinct || !w->count ||
                !w->start || !w->fout) {
                workers_free(fx);
                return fail(err, errn, "out of memory");
            }
        }
    }
    if (nv > fx->vcap) {
        int32_t *v = lt_realloc(fx->vert, nv * 6 * sizeof(int32_t));
        if (!v) return fail(err, errn, "out of memory");
        fx->vert = v;
        fx->vcap = nv;
    }
    /* vertices: position - eye and normal, each at one power-of-two scale for the frame */
    const float *eye = sc->camera.eye;
    double pm = 0, nmx = 0;
    for (size_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            double p = fabs((double)wv[6 * i + k] - eye[k]), q = fabs((double)wv[6 * i + 3 + k]);
            if (p > pm && isfinite(p)) pm = p;
            if (q > nmx && isfinite(q)) nmx = q;
        }
    double ps = scale_for(pm), ns = scale_for(nmx);
    for (size_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            fx->vert[6 * i + k] = to_int((double)wv[6 * i + k] - eye[k], ps);
            fx->vert[6 * i + 3 + k] = to_int((double)wv[6 * i + 3 + k], ns);
        }
    fx->wv = wv;
    fx->width = width;
    /* camera: the primary ray of pixel (x, y) (render/frame.c's background rays) = A + x Bx + y By */
    const float *v = sc->camera.raster.view;
    double R[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i * 3 + j] = v[i * 4 + j];
    double th = lt_dm_tan(sc->camera.fov_deg * 3.14159265358979323846 / 360.0), asp = (double)width / (double)height;
    double sx = 2.0 * th * asp / width, sy = 2.0 * th / height, ox = th * asp;
    const double S = 1099511627776.0; /* 2^40 */
    for (int k = 0; k < 3; k++) {
        double a = R[3 * k] * (0.5 * sx - ox) + R[3 * k + 1] * (th - 0.5 * sy) - R[3 * k + 2];
        fx->A[k] = (int64_t)floor(a * S + 0.5);
        fx->Bx[k] = (int64_t)floor(R[3 * k] * sx * S + 0.5);
        fx->By[k] = (int64_t)floor(-R[3 * k + 1] * sy * S + 0.5);
    }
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

void lt_sifx_tile(lt_sifx_frame *fx, int wi, const lt_raster_vis *vis, const lt_render_scene *sc, const size_t *voff,
                  int x0, int y0, int x1, int y1, float *rgba, float *depth, float *normal, uint64_t *shaded,
                  uint64_t *background)
{
    fx_worker *w = &fx->w[wi];
    const lt_sifx_tables *t = &fx->t;
    const int W = fx->width;
    /* background */
    int nb = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            int p = y * W + x;
            if (vis->draw[p] != LT_RASTER_NONE) continue;
            w->xy[2 * nb] = x;
            w->xy[2 * nb + 1] = y;
            w->pix[nb++] = p;
        }
    if (nb) {
        lt_sifx_background_px(t, fx->A, fx->Bx, fx->By, nb, w->xy, w->out);
        lt_fx_out_float(w->out, (size_t)nb * 3, w->fout);
        put_rgb(rgba, w->pix, w->fout, nb);
        for (int i = 0; i < nb; i++) {
            if (depth) depth[w->pix[i]] = 1.0f;
            if (normal) memset(normal + (size_t)w->pix[i] * 3, 0, 3 * sizeof(float));
        }
    }
    /* covered pixels, grouped per material */
    int nc = 0, nd = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            int p = y * W + x;
            uint32_t d = vis->draw[p];
            if (d == LT_RASTER_NONE) continue;
            uint32_t m = sc->draws[d].material;
            if (w->count[m]++ == 0) w->distinct[nd++] = m;
            w->mat[nc] = m;
            w->order[nc++] = p;
        }
    int32_t s = 0;
    for (int k = 0; k < nd; k++) {
        uint32_t m = w->distinct[k];
        w->start[m] = s;
        s += (int32_t)w->count[m];
    }
    for (int i = 0; i < nc; i++) {
        int p = w->order[i];
        int slot = w->start[w->mat[i]]++;
        uint32_t d = vis->draw[p], tr = vis->tri[p];
        const uint32_t *ix = sc->draws[d].raster.indices + 3 * (size_t)tr;
        for (int k = 0; k < 3; k++) w->tri[3 * slot + k] = (int32_t)(voff[d] + ix[k]);
        /* the integer boundary: the raster's float barycentrics -> Q0.30 */
        float bb[2] = {vis->b1[p], vis->b2[p]};
        for (int k = 0; k < 2; k++) {
            float c = bb[k] > 0 ? (bb[k] < 1 ? bb[k] : 1) : 0;
            w->b[2 * slot + k] = (int32_t)lrintf(c * 1073741824.0f);
        }
        w->pix[slot] = p;
        if (depth) depth[p] = (float)vis->depth[p] * (1.0f / (float)LT_RASTER_DEPTH_ONE);
        if (normal) {
            float b1 = vis->b1[p], b2 = vis->b2[p], b0 = 1.0f - b1 - b2, nn[3];
            const float *V = fx->wv;
            for (int k = 0; k < 3; k++)
                nn[k] = b0 * V[6 * (voff[d] + ix[0]) + 3 + k] + b1 * V[6 * (voff[d] + ix[1]) + 3 + k] +
                        b2 * V[6 * (voff[d] + ix[2]) + 3 + k];
            float l = sqrtf(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
            for (int k = 0; k < 3; k++) normal[(size_t)p * 3 + k] = l > 0 && isfinite(l) ? nn[k] / l : 0.0f;
        }
    }
    int32_t base = 0;
    for (int k = 0; k < nd; k++) {
        uint32_t m = w->distinct[k];
        int n = (int)w->count[m];
        w->count[m] = 0;
        lt_sifx_shade_px(t, (int)m, n, fx->vert, w->tri + 3 * base, w->b + 2 * base, w->out + 3 * base);
        base += n;
    }
    /* once per tile, after shading: Q16.16 -> the float framebuffer */
    lt_fx_out_float(w->out, (size_t)nc * 3, w->fout);
    put_rgb(rgba, w->pix, w->fout, nc);
    *shaded += (uint64_t)nc;
    *background += (uint64_t)nb;
}
