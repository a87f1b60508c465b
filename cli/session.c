/* cli/session.c: the set-up-and-render layer of cli/session.h, modelled on cmd_render.c's set-up. */
#include "cli/session.h"
#include "cli/session_tables.h"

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
#include "render/path_is_env.h"
#include "shading/fresnel.h"
#include "shading/model.h"
#include "tables/env_dist.h"
#include "tables/env_half.h"
#include "tables/env_mip.h"
#include "tables/lmap_spec.h"
#include "tables/lut_bake.h"
#include "tables/sh_env.h"

#define MAX_SLOTS 8
#define MAX_PATHS 48

typedef struct slot {
    int threads;
    lt_pool *pool;
    lt_frame *frame;
} slot;

/* A prepared path, kept for the session's life (or until lt_session_drop_si for si paths). */
typedef struct path_entry {
    lt_session_shade key; /* resolved: no zero defaults */
    lt_path *p;
} path_entry;

struct lt_session {
    lt_session_opts o;
    int diffuse; /* lt_si_diffuse of the si paths (lt_session_set_diffuse) */
    int raster_fixed; /* the frames' raster mode (lt_session_set_raster_fixed) */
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
    path_entry paths[MAX_PATHS];
    int npaths;
    /* what every is / fis path reads besides its materials, built on first use */
    int is_ready;
    lt_path_is_env is_env;
    const lt_path *sel_path;
    lt_session_shade sel;
    double prep_ms;
    uint8_t *mask;
    int mask_valid;
    int rendered; /* a frame has been rendered (the mask is defined) */
    double *times;
    int times_cap;
    lt_baked *baked; /* --tables DIR: the sets read so far */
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

void lt_session_close(lt_session *s)
{
    if (!s) return;
    for (int i = 0; i < s->nslots; i++) {
        lt_frame_destroy(s->slots[i].frame);
        if (s->slots[i].pool) lt_pool_destroy(s->slots[i].pool);
    }
    for (int i = 0; i < s->npaths; i++) lt_path_release(s->paths[i].p);
    if (s->is_ready) lt_path_is_env_free(&s->is_env);
    if (s->baked) lt_baked_free(s->baked);
    lt_free(s->baked);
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
    lt_frame_config fc = {s->sc.width, s->sc.height, s->o.tile, lt_pool_threads(sl->pool),
                          s->o.aovs | (s->o.no_mask ? 0 : LT_AOV_DRAW), s->o.color, s->raster_fixed};
    sl->frame = lt_frame_create(&fc, err, errn);
    if (!sl->frame) {
        lt_pool_destroy(sl->pool);
        sl->pool = NULL;
        return -1;
    }
    s->cur = s->nslots++;
    return 0;
}

/* ---- prepared paths, cached by their resolved options. The session only decides what to
 * lend: an si path at another mu resolution re-bakes the D slices over the LT_SI_MU_RES build
 * (no second L_spec prefilter), si-fixed reads the si-u16 build, and every is / fis path reads
 * one environment preparation. */

static lt_session_shade resolve(const lt_session *s, const lt_session_shade *sh)
{
    lt_session_shade k = *sh;
    int si = lt_render_path_is_si(k.path);
    if (k.spp <= 0) k.spp = LT_PATH_SPP;
    if (k.mu_res <= 0) k.mu_res = LT_SI_MU_RES;
    if (k.lspec_size <= 0) k.lspec_size = s->o.lspec_size > 0 ? s->o.lspec_size : LT_LSPEC_DEFAULT_SIZE;
    if (si) k.spp = 0, k.seed = 0; /* the si paths take no samples */
    else k.mu_res = 0, k.lfmt = 0;
    return k;
}

static int same_key(const lt_session_shade *a, const lt_session_shade *b)
{
    return a->path == b->path && a->spp == b->spp && a->seed == b->seed && a->model == b->model && a->mu_res == b->mu_res &&
           a->lspec_size == b->lspec_size && a->lfmt == b->lfmt;
}

static const lt_path *path_get(lt_session *s, const lt_session_shade *key, char *err, size_t errn);

static int is_env_ready(lt_session *s, char *err, size_t errn)
{
    if (s->is_ready) return 0;
    int L = s->o.lspec_size > 0 ? s->o.lspec_size : LT_LSPEC_DEFAULT_SIZE;
    uint64_t t0 = lt_clock_ns();
    if (lt_path_is_env_build(&s->is_env, &s->env, L, 1, s->slots[s->cur].pool, err, errn) != 0) return -1;
    s->prep_ms += lt_clock_ms_since(t0);
    s->is_ready = 1;
    return 0;
}

void lt_session_tables_key(const lt_session *s, const lt_session_shade *sh, lt_tables_key *k)
{
    lt_session_shade r = resolve(s, sh);
    lt_baked_want(k, r.path, s->mats, s->sc.nmaterials, &s->env, r.mu_res, r.lspec_size, r.lfmt, s->o.reflect, r.model, s->diffuse);
}

/* --tables DIR: the si tables come from the baked set of the path, checked against this session. */
static int lend_baked(lt_session *s, const lt_session_shade *k, lt_path_opts *o, char *err, size_t errn)
{
    if (!s->baked && !(s->baked = lt_calloc(1, sizeof *s->baked))) return fail(err, errn, "%s", "out of memory");
    lt_tables_key want;
    lt_session_tables_key(s, k, &want);
    char rebake[2400];
    char lsz[32] = "";
    if (k->lspec_size != LT_LSPEC_DEFAULT_SIZE) snprintf(lsz, sizeof lsz, " --lspec-size %d", k->lspec_size);
    char mdl[64] = "", rfl[48] = "";
    if (s->o.reflect != LT_SI_REFLECT_TAPS) snprintf(rfl, sizeof rfl, " --reflect %s", lt_tables_reflect_name(s->o.reflect));
    if (s->diffuse != LT_SI_DIFFUSE_MAP) snprintf(rfl + strlen(rfl), sizeof rfl - strlen(rfl), " --env-diffuse sh9");
    if (k->model != LT_MODEL_DEFAULT) snprintf(mdl, sizeof mdl, " --model %s", lt_model_kind_name(k->model));
    snprintf(rebake, sizeof rebake, "lutra tables bake --scene %s --env %s --path %s%s%s%s -o %s",
             s->sc.source[0] && strcmp(s->sc.source, "builtin") ? s->sc.source : s->sc.name, s->env_spec,
             lt_render_path_name(k->path), lsz, rfl, mdl, s->o.tables_dir);
    return lt_baked_get(s->baked, s->o.tables_dir, &want, k->path, rebake, &o->si, err, errn);
}

/* What the path with this key may borrow from paths already prepared (preparing them first). */
static int lend(lt_session *s, const lt_session_shade *k, lt_path_opts *o, char *err, size_t errn)
{
    if (!lt_render_path_is_si(k->path)) {
        if (is_env_ready(s, err, errn) != 0) return -1;
        o->is = &s->is_env.ctx;
        o->background = &s->is_env.bg;
        return 0;
    }
    if (s->o.tables_dir) return lend_baked(s, k, o, err, errn);
    if (k->path == LT_PATH_SI_FIXED) { /* the very tables of si-u16 */
        lt_session_shade u = *k;
        u.path = LT_PATH_SI_U16;
        const lt_path *p = path_get(s, &u, err, errn);
        if (!p) return -1;
        o->si = lt_path_si(p);
    } else if (k->mu_res != LT_SI_MU_RES) {
        lt_session_shade b = *k;
        b.mu_res = LT_SI_MU_RES;
        const lt_path *p = path_get(s, &b, err, errn);
        if (!p) return -1;
        o->si_base = lt_path_si(p);
    }
    return 0;
}

static const lt_path *path_get(lt_session *s, const lt_session_shade *k, char *err, size_t errn)
{
    for (int i = 0; i < s->npaths; i++)
        if (same_key(&s->paths[i].key, k)) return s->paths[i].p;
    if (s->npaths >= MAX_PATHS - 2) {
        fail(err, errn, "%s", "too many prepared paths in one session (lt_session_drop_si frees the si ones)");
        return NULL;
    }
    lt_path_opts o = {.path = k->path, .env = &s->env, .mats = s->mats, .nmat = s->sc.nmaterials,
                      .pool = s->slots[s->cur].pool, .spp = k->spp, .seed = k->seed, .model = k->model,
                      .mu_res = k->mu_res, .lspec_size = k->lspec_size, .lfmt = k->lfmt,
                      .reflect = (lt_si_reflect)s->o.reflect, .diffuse = (lt_si_diffuse)s->diffuse};
    if (lend(s, k, &o, err, errn) != 0) return NULL;
    lt_path *p = lt_path_prepare(&o, err, errn);
    if (!p) return NULL;
    s->prep_ms += lt_path_prep_ms(p);
    s->paths[s->npaths].key = *k;
    s->paths[s->npaths++].p = p;
    return p;
}

void lt_session_drop_si(lt_session *s)
{
    int n = 0;
    for (int i = 0; i < s->npaths; i++) {
        if (!lt_render_path_is_si(s->paths[i].key.path)) {
            s->paths[n++] = s->paths[i];
            continue;
        }
        if (s->sel_path == s->paths[i].p) { /* the selection is freed: nothing is selected now */
            s->sel_path = NULL;
            s->sel.path = LT_PATH_COUNT;
        }
        lt_path_release(s->paths[i].p);
    }
    /* release in reverse order of preparation would matter only for lent tables; every lender of
     * an si path is an si path too, and all of them go here together */
    s->npaths = n;
}

int lt_session_set_raster_fixed(lt_session *s, int fixed, char *err, size_t errn)
{
    fixed = fixed != 0;
    if (fixed == s->raster_fixed) return 0;
    s->raster_fixed = fixed;
    /* the mode is the frames': remake them (and their pools) at the current thread count */
    int threads = s->nslots ? s->slots[s->cur].threads : 1;
    for (int i = 0; i < s->nslots; i++) {
        lt_frame_destroy(s->slots[i].frame);
        if (s->slots[i].pool) lt_pool_destroy(s->slots[i].pool);
    }
    s->nslots = s->cur = 0;
    s->rendered = 0;
    return lt_session_set_threads(s, threads, err, errn);
}

void lt_session_set_diffuse(lt_session *s, int diffuse)
{
    if (diffuse == s->diffuse) return;
    lt_session_drop_si(s);
    s->diffuse = diffuse;
}

int lt_session_select(lt_session *s, const lt_session_shade *sh, char *err, size_t errn)
{
    if ((unsigned)sh->path >= LT_PATH_COUNT) return fail(err, errn, "%s", "unknown shading path");
    s->prep_ms = 0;
    lt_session_shade k = resolve(s, sh);
    const lt_path *p = path_get(s, &k, err, errn);
    if (!p) return -1;
    s->sel_path = p;
    s->sel = k;
    return 0;
}

int lt_session_render(lt_session *s, int frames, lt_session_times *t, char *err, size_t errn)
{
    enum { NT = 7 }; /* total, vertex, bin, raster, background, shade, display */
    if (!s->sel_path) return fail(err, errn, "%s", "no shading path selected");
    if (frames < 0) frames = 0;
    if (frames * NT > s->times_cap) {
        lt_free(s->times);
        s->times = lt_malloc((size_t)frames * NT * sizeof *s->times);
        if (!s->times) {
            s->times_cap = 0;
            return fail(err, errn, "%s", "out of memory");
        }
        s->times_cap = frames * NT;
    }
    slot *sl = &s->slots[s->cur];
    for (int i = 0; i < frames; i++) {
        if (lt_frame_render(sl->frame, &s->rs, s->sel_path, sl->pool, err, errn) != 0) return -1;
        lt_frame_stats st = lt_frame_stats_get(sl->frame);
        const double v[NT] = {st.total_ms, st.vertex_ms, st.bin_ms, st.raster_ms, st.background_ms, st.shade_ms,
                              st.output_ms};
        for (int k = 0; k < NT; k++) s->times[k * frames + i] = v[k];
    }
    if (frames > 0) s->mask_valid = 0, s->rendered = 1;
    if (t) {
        t->frames = frames;
        t->total = s->times;
        t->vertex = s->times + frames;
        t->bin = s->times + 2 * frames;
        t->raster = s->times + 3 * frames;
        t->background = s->times + 4 * frames;
        t->shade = s->times + 5 * frames;
        t->output = s->times + 6 * frames;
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
const lt_si_tables *lt_session_si(const lt_session *s) { return s->sel_path ? lt_path_si(s->sel_path) : NULL; }
const lt_path *lt_session_path(const lt_session *s) { return s->sel_path; }
double lt_session_prep_ms(const lt_session *s) { return s->prep_ms; }

size_t lt_session_table_bytes(const lt_session *s) { return s->sel_path ? lt_path_bytes(s->sel_path) : 0; }

const uint8_t *lt_session_mask(lt_session *s)
{
    if (!s->rendered) return NULL; /* a cached reference renders nothing: there is no frame yet */
    if (!s->mask_valid) {
        const uint32_t *d = lt_frame_draw(s->slots[s->cur].frame);
        if (!d) return NULL; /* opened with no_mask */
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
             lt_model_kind_name(model), s->sc.width, s->sc.height, s->o.lspec_size,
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
