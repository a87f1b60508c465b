/* cli/session.c: the set-up-and-render layer of cli/session.h, modelled on cmd_render.c's set-up. */
#include "cli/session.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/env.h"
#include "io/exr_write.h"
#include "io/heatmap.h"
#include "platform/clock.h"
#include "platform/mem.h"
#include "render/si_fixed.h"
#include "shading/fresnel.h"
#include "shading/model.h"
#include "tables/env_dist.h"
#include "tables/env_half.h"
#include "tables/env_mip.h"
#include "tables/lmap_spec.h"
#include "tables/lut_bake.h"
#include "tables/sh_env.h"

#define MAX_SLOTS 8
#define MAX_SI 32

typedef struct slot {
    int threads;
    lt_pool *pool;
    lt_frame *frame;
} slot;

typedef struct si_entry {
    lt_tab_format dfmt;
    int mu_res;
    int lspec_size;   /* L_spec level-0 size it was built with (resolved: never 0) */
    int own_all;      /* 1: built by lt_si_build (lt_si_free); 0: rebaked D slices over a base's L_spec */
    size_t fx_bytes;  /* si-fixed's integer tables built from these (0: not counted yet) */
    lt_si_tables t;
} si_entry;

struct lt_session {
    lt_session_opts o;
    lt_scene sc;
    int have_sc;
    lt_mesh *meshes;
    lt_image env;
    char env_spec[LT_SCENE_PATH_MAX];
    lt_material *mats;
    lt_render_draw *draws;
    lt_raster_draw *rd;
    lt_render_scene rs;
    slot slots[MAX_SLOTS];
    int nslots, cur;
    si_entry si[MAX_SI];
    int nsi;
    /* is / fis, built on first use */
    int is_ready;
    lt_env_pyramid pyr;
    lt_env_dist dist;
    lt_is_mat *ism;
    lt_si_lmap bg;
    lt_is_ctx isc;
    lt_render_shading sh;
    lt_session_shade sel;
    const lt_si_tables *sel_si;
    double prep_ms;
    uint8_t *mask;
    int mask_valid;
    int rendered; /* a frame has been rendered (the mask is defined) */
    double *times;
    int times_cap;
};

static int fail(char *err, size_t errn, const char *fmt, const char *a)
{
    if (err && errn) snprintf(err, errn, fmt, a);
    return -1;
}

lt_session *lt_session_open(const lt_session_opts *o, char *err, size_t errn)
{
    lt_session *s = lt_calloc(1, sizeof *s);
    if (!s) {
        fail(err, errn, "%s", "out of memory");
        return NULL;
    }
    s->o = *o;
    s->sel.path = (lt_render_path)-1;
    lt_scene_opts so = {o->segments, o->data_dir};
    if (lt_scene_load(o->scene ? o->scene : "chart", &so, &s->sc, err, errn) != 0) goto bad;
    s->have_sc = 1;
    if (o->width > 0) {
        s->sc.width = o->width;
        s->sc.height = o->height;
    }
    if (s->sc.width > LT_RASTER_MAX_SIZE || s->sc.height > LT_RASTER_MAX_SIZE || s->sc.width < 1 || s->sc.height < 1) {
        snprintf(err, errn, "size %dx%d: each side must be in 1..%d", s->sc.width, s->sc.height, LT_RASTER_MAX_SIZE);
        goto bad;
    }
    if (lt_scene_meshes_load(&s->sc, &s->meshes, err, errn) != 0) goto bad;
    snprintf(s->env_spec, sizeof s->env_spec, "%s", o->env ? o->env : s->sc.env);
    lt_io_image_info info;
    if (lt_io_env_load(s->env_spec, &s->env, &info, err, errn) != 0) goto bad;
    int nm = s->sc.nmaterials > 0 ? s->sc.nmaterials : 1, ni = s->sc.ninstances > 0 ? s->sc.ninstances : 1;
    s->mats = lt_calloc((size_t)nm, sizeof *s->mats);
    s->draws = lt_calloc((size_t)ni, sizeof *s->draws);
    s->rd = lt_calloc((size_t)ni, sizeof *s->rd);
    s->mask = lt_calloc((size_t)s->sc.width * (size_t)s->sc.height, 1);
    if (!s->mats || !s->draws || !s->rd || !s->mask) {
        fail(err, errn, "%s", "out of memory");
        goto bad;
    }
    for (int i = 0; i < s->sc.nmaterials; i++) {
        const lt_scene_material *m = &s->sc.materials[i];
        memcpy(s->mats[i].rho, m->rho, sizeof s->mats[i].rho);
        memcpy(s->mats[i].r, m->r, sizeof s->mats[i].r);
        memcpy(s->mats[i].g, m->g, sizeof s->mats[i].g);
        s->mats[i].s = m->s;
    }
    lt_scene_draws(&s->sc, s->meshes, s->rd);
    for (int i = 0; i < s->sc.ninstances; i++) {
        s->draws[i].raster = s->rd[i];
        s->draws[i].normals = s->meshes[s->sc.instances[i].mesh].normals;
        s->draws[i].material = (uint32_t)s->sc.instances[i].material;
    }
    s->rs.draws = s->draws;
    s->rs.ndraws = s->sc.ninstances;
    s->rs.materials = s->mats;
    s->rs.nmaterials = s->sc.nmaterials;
    lt_scene_camera_matrices(&s->sc, &s->rs.camera.raster);
    memcpy(s->rs.camera.eye, s->sc.camera.eye, sizeof s->rs.camera.eye);
    s->rs.camera.fov_deg = s->sc.camera.fov_deg;
    if (lt_session_set_threads(s, o->threads > 0 ? o->threads : 1, err, errn) != 0) goto bad;
    return s;
bad:
    lt_session_close(s);
    return NULL;
}

static void si_entry_free(si_entry *e)
{
    if (e->own_all) lt_si_free(&e->t);
    else lt_si_free_d(&e->t);
}

void lt_session_close(lt_session *s)
{
    if (!s) return;
    for (int i = 0; i < s->nslots; i++) {
        lt_frame_destroy(s->slots[i].frame);
        if (s->slots[i].pool) lt_pool_destroy(s->slots[i].pool);
    }
    lt_session_drop_si(s);
    if (s->is_ready) {
        lt_env_pyramid_free(&s->pyr);
        if (s->dist.p_uv) lt_env_dist_free(&s->dist);
        lt_si_lmap_free(&s->bg);
    }
    lt_free(s->ism);
    lt_free(s->times);
    lt_free(s->mask);
    lt_free(s->rd);
    lt_free(s->draws);
    lt_free(s->mats);
    lt_image_free(&s->env);
    if (s->meshes) lt_scene_meshes_free(s->meshes, s->sc.nmeshes);
    if (s->have_sc) lt_scene_free(&s->sc);
    lt_free(s);
}

int lt_session_set_threads(lt_session *s, int threads, char *err, size_t errn)
{
    if (threads < 1) threads = 1;
    for (int i = 0; i < s->nslots; i++)
        if (s->slots[i].threads == threads) {
            s->cur = i;
            return 0;
        }
    if (s->nslots == MAX_SLOTS) return fail(err, errn, "%s", "too many distinct thread counts");
    slot *sl = &s->slots[s->nslots];
    sl->threads = threads;
    sl->pool = lt_pool_create(threads);
    if (!sl->pool) {
        snprintf(err, errn, "cannot start %d threads", threads);
        return -1;
    }
    lt_frame_config fc = {s->sc.width, s->sc.height, 0, lt_pool_threads(sl->pool), s->o.aovs};
    sl->frame = lt_frame_create(&fc, err, errn);
    if (!sl->frame) {
        lt_pool_destroy(sl->pool);
        sl->pool = NULL;
        return -1;
    }
    s->cur = s->nslots++;
    return 0;
}

/* ---- si tables at another mu resolution: lt_si_rebuild_d re-bakes the D slices over the
 * L_spec and SH of the 32-node build, so a resolution sweep does not prefilter L_spec again. */

static const lt_si_tables *si_get(lt_session *s, lt_tab_format f, int N, int L, char *err, size_t errn)
{
    for (int i = 0; i < s->nsi; i++)
        if (s->si[i].dfmt == f && s->si[i].mu_res == N && s->si[i].lspec_size == L) return &s->si[i].t;
    if (s->nsi >= MAX_SI - 1) {
        fail(err, errn, "%s", "too many table variants in one session (lt_session_drop_si frees them)");
        return NULL;
    }
    const lt_si_tables *base = NULL;
    if (N != LT_SI_MU_RES) {
        base = si_get(s, f, LT_SI_MU_RES, L, err, errn);
        if (!base) return NULL;
    }
    si_entry *e = &s->si[s->nsi];
    memset(e, 0, sizeof *e);
    e->dfmt = f;
    e->mu_res = N;
    e->lspec_size = L;
    uint64_t t0 = lt_clock_ns();
    lt_pool *pool = s->slots[s->cur].pool;
    if (!base) {
        lt_si_opts o = {f, (lt_lfmt)-1, L, 0, 0, pool, (lt_si_reflect)s->o.reflect};
        if (lt_si_build(&e->t, &s->env, s->mats, s->sc.nmaterials, &o, err, errn) != 0) return NULL;
        e->own_all = 1;
    } else if (lt_si_rebuild_d(&e->t, base, s->mats, N, pool, err, errn) != 0)
        return NULL;
    s->prep_ms += lt_clock_ms_since(t0);
    s->nsi++;
    return &e->t;
}

void lt_session_drop_si(lt_session *s)
{
    for (int i = s->nsi - 1; i >= 0; i--) si_entry_free(&s->si[i]);
    s->nsi = 0;
    if (s->sel_si) { /* the selection pointed into what was freed: nothing is selected now */
        s->sel_si = NULL;
        s->sel.path = LT_PATH_COUNT;
        memset(&s->sh, 0, sizeof s->sh);
    }
}

static int is_prepare(lt_session *s, char *err, size_t errn)
{
    if (s->is_ready) return 0;
    uint64_t t0 = lt_clock_ns();
    if (lt_env_pyramid_build(&s->pyr, &s->env) != 0) return fail(err, errn, "%s", "out of memory preparing the environment");
    if (lt_env_dist_build(&s->dist, &s->env) != 0) {
        lt_env_pyramid_free(&s->pyr);
        return fail(err, errn, "%s", "out of memory preparing the environment");
    }
    s->ism = lt_malloc((size_t)(s->sc.nmaterials > 0 ? s->sc.nmaterials : 1) * sizeof *s->ism);
    lt_lspec_opts lo = {s->o.lspec_size > 0 ? s->o.lspec_size : 256, 1, 1, s->slots[s->cur].pool, NULL, NULL};
    lt_lmap m0;
    int bad = !s->ism || lt_is_mats_prepare(s->mats, s->sc.nmaterials, LT_MODEL_REDUCED, s->ism) != 0;
    if (!bad && lt_lspec_build(&m0, &s->pyr, &lo) != 0) bad = 1;
    else if (!bad) {
        bad = lt_si_lmap_from(&s->bg, &m0, LT_LFMT_F32) != 0;
        lt_lmap_free(&m0);
    }
    if (bad) {
        lt_env_pyramid_free(&s->pyr);
        lt_env_dist_free(&s->dist);
        lt_free(s->ism);
        s->ism = NULL;
        return fail(err, errn, "%s", "cannot prepare the is/fis materials or the background map");
    }
    s->isc.env = &s->env;
    s->isc.dist = &s->dist;
    s->isc.pyr = &s->pyr;
    s->is_ready = 1;
    s->prep_ms += lt_clock_ms_since(t0);
    return 0;
}

int lt_session_select(lt_session *s, const lt_session_shade *sh, char *err, size_t errn)
{
    if ((unsigned)sh->path >= LT_PATH_COUNT) return fail(err, errn, "%s", "unknown shading path");
    s->prep_ms = 0;
    lt_session_shade sel = *sh;
    if (sel.spp <= 0) sel.spp = 16;
    if (sel.mu_res <= 0) sel.mu_res = LT_SI_MU_RES;
    memset(&s->sh, 0, sizeof s->sh);
    s->sh.path = sel.path;
    s->sh.spp = sel.spp;
    s->sh.seed = sel.seed;
    s->sel_si = NULL;
    if (lt_render_path_is_si(sel.path)) {
        if (sel.model != LT_MODEL_REDUCED)
            return fail(err, errn, "%s", "the si paths render the reduced model only (original: is or fis)");
        if (sel.mu_res < 2 || sel.mu_res > 4096) return fail(err, errn, "%s", "mu resolution out of 2..4096");
        if (sel.lspec_size <= 0) sel.lspec_size = s->o.lspec_size > 0 ? s->o.lspec_size : 256;
        if (sel.lspec_size < 8 || sel.lspec_size > 4096) return fail(err, errn, "%s", "L_spec size out of 8..4096");
        const lt_si_tables *t = si_get(s, lt_render_path_dfmt(sel.path), sel.mu_res, sel.lspec_size, err, errn);
        if (!t) return -1;
        s->sh.si = t;
        s->sh.background = &t->lspec;
        s->sel_si = t;
    } else {
        if (is_prepare(s, err, errn) != 0) return -1;
        for (int i = 0; i < s->sc.nmaterials; i++) lt_is_mat_set_model(&s->ism[i], sel.model);
        s->sh.is = &s->isc;
        s->sh.is_mats = s->ism;
        s->sh.background = &s->bg;
    }
    s->sel = sel;
    return 0;
}

int lt_session_render(lt_session *s, int frames, lt_session_times *t, char *err, size_t errn)
{
    if ((unsigned)s->sel.path >= LT_PATH_COUNT) return fail(err, errn, "%s", "no shading path selected");
    if (frames < 0) frames = 0;
    if (frames * 5 > s->times_cap) {
        lt_free(s->times);
        s->times = lt_malloc((size_t)frames * 5 * sizeof *s->times);
        if (!s->times) {
            s->times_cap = 0;
            return fail(err, errn, "%s", "out of memory");
        }
        s->times_cap = frames * 5;
    }
    slot *sl = &s->slots[s->cur];
    for (int i = 0; i < frames; i++) {
        if (lt_frame_render(sl->frame, &s->rs, &s->sh, sl->pool, err, errn) != 0) return -1;
        lt_frame_stats st = lt_frame_stats_get(sl->frame);
        s->times[i] = st.total_ms;
        s->times[frames + i] = st.vertex_ms;
        s->times[2 * frames + i] = st.bin_ms;
        s->times[3 * frames + i] = st.raster_ms;
        s->times[4 * frames + i] = st.shade_ms;
    }
    if (frames > 0) s->mask_valid = 0, s->rendered = 1;
    if (t) {
        t->frames = frames;
        t->total = s->times;
        t->vertex = s->times + frames;
        t->bin = s->times + 2 * frames;
        t->raster = s->times + 3 * frames;
        t->shade = s->times + 4 * frames;
    }
    return 0;
}

const lt_scene *lt_session_scene(const lt_session *s) { return &s->sc; }
const lt_image *lt_session_env(const lt_session *s) { return &s->env; }
const char *lt_session_env_spec(const lt_session *s) { return s->env_spec; }
int lt_session_width(const lt_session *s) { return s->sc.width; }
int lt_session_height(const lt_session *s) { return s->sc.height; }
int lt_session_threads(const lt_session *s) { return s->slots[s->cur].threads; }
lt_pool *lt_session_pool(const lt_session *s) { return s->slots[s->cur].pool; }
lt_frame *lt_session_frame(const lt_session *s) { return s->slots[s->cur].frame; }
const float *lt_session_rgba(const lt_session *s) { return lt_frame_rgba(s->slots[s->cur].frame); }
lt_frame_stats lt_session_stats(const lt_session *s) { return lt_frame_stats_get(s->slots[s->cur].frame); }
const lt_si_tables *lt_session_si(const lt_session *s) { return s->sel_si; }
double lt_session_prep_ms(const lt_session *s) { return s->prep_ms; }

/* si-fixed builds its integer tables inside the frame from the si-u16 build; its bytes are those
 * of lt_sifx_build on the same tables (built once here, only to count them). */
size_t lt_session_table_bytes(const lt_session *s)
{
    if (!s->sel_si) return 0;
    if (s->sel.path != LT_PATH_SI_FIXED) return lt_si_bytes(s->sel_si);
    for (int i = 0; i < s->nsi; i++)
        if (&s->si[i].t == s->sel_si) {
            si_entry *e = (si_entry *)&s->si[i];
            if (!e->fx_bytes) {
                lt_sifx_tables fx;
                char err[256];
                if (lt_sifx_build(&fx, &e->t, err, sizeof err) == 0) {
                    e->fx_bytes = lt_sifx_bytes(&fx);
                    lt_sifx_free(&fx);
                }
            }
            return e->fx_bytes;
        }
    return 0;
}

const uint8_t *lt_session_mask(lt_session *s)
{
    if (!s->rendered) return NULL; /* a cached reference renders nothing: there is no frame yet */
    if (!s->mask_valid) {
        const uint32_t *d = lt_frame_draw(s->slots[s->cur].frame);
        size_t n = (size_t)s->sc.width * (size_t)s->sc.height;
        for (size_t i = 0; i < n; i++) s->mask[i] = d && d[i] != LT_RASTER_NONE;
        s->mask_valid = 1;
    }
    return s->mask;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double lt_session_median(double *v, int n)
{
    if (n <= 0) return NAN;
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- reference cache ---- */

int lt_session_mkdirs(const char *dir, char *err, size_t errn)
{
    char buf[4096];
    snprintf(buf, sizeof buf, "%s", dir);
    size_t n = strlen(buf);
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != 0) continue;
        char c = buf[i];
        buf[i] = 0;
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            snprintf(err, errn, "cannot create folder %s: %s", buf, strerror(errno));
            return -1;
        }
        struct stat st;
        if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
            snprintf(err, errn, "%s exists and is not a folder", buf);
            return -1;
        }
        buf[i] = c;
    }
    return 0;
}

/* FNV-1a 64 over the key text: the file name; the full key is kept beside it for people. */
static uint64_t fnv64(const char *t)
{
    uint64_t h = 1469598103934665603ull;
    for (; *t; t++) h = (h ^ (unsigned char)*t) * 1099511628211ull;
    return h;
}

int lt_session_reference(lt_session *s, const char *dir, int spp, uint32_t seed, lt_model_kind model, float **out,
                         int *cached, char *path_out, size_t path_n, char *err, size_t errn)
{
    *out = NULL;
    *cached = 0;
    char key[4096], envid[1400];
    struct stat st;
    if (strcmp(s->env_spec, "studio") == 0 || strncmp(s->env_spec, "studio:", 7) == 0 || !s->env_spec[0])
        snprintf(envid, sizeof envid, "%s", s->env_spec[0] ? s->env_spec : "studio");
    else if (stat(s->env_spec, &st) == 0)
        snprintf(envid, sizeof envid, "%s size=%lld mtime=%lld", s->env_spec, (long long)st.st_size,
                 (long long)st.st_mtime);
    else
        snprintf(envid, sizeof envid, "%s", s->env_spec);
    snprintf(key, sizeof key, "scene=%s source=%s segments=%d env=%s %dx%d spp=%d seed=%u model=%s size=%dx%d lspec=%d "
             "version=%s+%s",
             s->sc.name, s->sc.source, s->o.segments > 0 ? s->o.segments : 32, envid, s->env.w, s->env.h, spp, seed,
             model == LT_MODEL_ORIGINAL ? "original" : "reduced", s->sc.width, s->sc.height, s->o.lspec_size,
             LT_VERSION, LT_GITREV);
    if (lt_session_mkdirs(dir, err, errn) != 0) return -1;
    char path[4200];
    snprintf(path, sizeof path, "%s/ref-%s-%dspp-%016llx.exr", dir, s->sc.name, spp, (unsigned long long)fnv64(key));
    if (path_out) snprintf(path_out, path_n, "%s", path);
    int w = s->sc.width, h = s->sc.height;
    size_t n = (size_t)w * h;
    float *px = lt_malloc(n * 4 * sizeof *px);
    if (!px) return fail(err, errn, "%s", "out of memory");
    lt_image img = {0};
    char e2[512];
    if (stat(path, &st) == 0 && lt_io_load_exr(path, &img, NULL, e2, sizeof e2) == 0 && img.w == w && img.h == h) {
        for (size_t i = 0; i < n; i++) {
            px[4 * i] = img.rgb[3 * i];
            px[4 * i + 1] = img.rgb[3 * i + 1];
            px[4 * i + 2] = img.rgb[3 * i + 2];
            px[4 * i + 3] = 1.0f;
        }
        lt_image_free(&img);
        *out = px;
        *cached = 1;
        return 0;
    }
    lt_image_free(&img);
    lt_session_shade keep = s->sel;
    lt_session_shade sh = {.path = LT_PATH_IS, .spp = spp, .seed = seed, .model = model, .mu_res = 0};
    if (lt_session_select(s, &sh, err, errn) != 0 || lt_session_render(s, 1, NULL, err, errn) != 0) {
        lt_free(px);
        return -1;
    }
    memcpy(px, lt_session_rgba(s), n * 4 * sizeof *px);
    if ((unsigned)keep.path < LT_PATH_COUNT) lt_session_select(s, &keep, e2, sizeof e2);
    lt_exr_channel ch[3];
    static const char *const nm[3] = {"R", "G", "B"};
    for (int k = 0; k < 3; k++) ch[k] = (lt_exr_channel){nm[k], LT_EXR_FLOAT, 0, px + k, 16, 0};
    lt_exr_write_opts o = {"zip", 0};
    if (lt_io_write_exr(path, w, h, ch, 3, &o, err, errn) != 0) {
        lt_free(px);
        return -1;
    }
    /* the key in words, beside the image */
    char kpath[4300];
    snprintf(kpath, sizeof kpath, "%s.key", path);
    size_t kl = strlen(key);
    key[kl] = '\n';
    lt_io_atomic_write_file(kpath, key, kl + 1, e2, sizeof e2);
    *out = px;
    return 0;
}

int lt_session_write_heat(const char *exr, const char *png, const float *heat, int w, int h, float vmax, char *err,
                          size_t errn)
{
    if (exr) {
        lt_exr_channel ch = {"Y", LT_EXR_FLOAT, 0, heat, 4, 0};
        lt_exr_write_opts o = {"zip", 0};
        if (lt_io_write_exr(exr, w, h, &ch, 1, &o, err, errn) != 0) return -1;
    }
    if (png && lt_io_write_heatmap_png(png, heat, w, h, vmax, 0, err, errn) != 0) return -1;
    return 0;
}

const char *lt_session_jnum(char *buf, size_t n, double v)
{
    if (isfinite(v)) snprintf(buf, n, "%.6g", v);
    else snprintf(buf, n, "null");
    return buf;
}
