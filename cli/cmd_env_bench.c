/* cli/cmd_env_bench.c: `lutra env bench`: the measurements behind docs/env.md.
 *  1. L-map type: ns per bilinear sample and reconstruction error (everywhere, and near each
 *     type's seams or poles) for equirect, cube (per-face bilinear, no cross-face filtering) and
 *     octahedral (1-texel fold border) maps of about the same texel count, storing a smooth
 *     analytic function, so the error is the map type's alone.
 *  2. Storage formats: L_spec of the environment in f32/f16/RGB9E5/RGBE8, error against f32 and
 *     ns per trilinear sample.
 *  3. L_ms and L_d: SH9 and small maps against brute-force convolution with the same kernel. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli/cmd_env.h"
#include "cli/common.h"
#include "io/env.h"
#include "platform/clock.h"
#include "platform/mem.h"
#include "platform/threads.h"
#include "tables/env_mip.h"
#include "tables/lmap_diffuse.h"
#include "tables/lmap_spec.h"
#include "tables/sh_env.h"

#define PI 3.14159265358979323846

static uint64_t rs = 0x9E3779B97F4A7C15ull;
static double rnd(void)
{
    rs = rs * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rs >> 11) * (1.0 / 9007199254740992.0);
}
static void rnd_dir(float d[3])
{
    double z = 2 * rnd() - 1, p = 2 * PI * rnd(), r = sqrt(fmax(0, 1 - z * z));
    d[0] = (float)(r * cos(p));
    d[1] = (float)z;
    d[2] = (float)(r * sin(p));
}

/* the smooth test signal: low-order but not linear, so bilinear error is visible */
static void signal(const float d[3], float rgb[3])
{
    rgb[0] = 1.0f + 0.5f * d[0] + 0.3f * d[1] * d[1];
    rgb[1] = 1.0f + 0.4f * d[2] * d[0];
    rgb[2] = 1.5f + 0.5f * sinf(3.0f * d[1]);
}

/* ---- a minimal cube map (only for this measurement) ---- */
typedef struct {
    int n;
    float *rgb; /* 6 * n * n * 3 */
} cube;

static void cube_face_uv(const float d[3], int *face, float *u, float *v)
{
    float ax = fabsf(d[0]), ay = fabsf(d[1]), az = fabsf(d[2]), ma, sc, tc;
    if (ax >= ay && ax >= az) { *face = d[0] > 0 ? 0 : 1; ma = ax; sc = d[0] > 0 ? -d[2] : d[2]; tc = -d[1]; }
    else if (ay >= az) { *face = d[1] > 0 ? 2 : 3; ma = ay; sc = d[0]; tc = d[1] > 0 ? d[2] : -d[2]; }
    else { *face = d[2] > 0 ? 4 : 5; ma = az; sc = d[2] > 0 ? d[0] : -d[0]; tc = -d[1]; }
    *u = 0.5f * (sc / ma + 1.0f);
    *v = 0.5f * (tc / ma + 1.0f);
}

static void cube_dir(int face, float u, float v, float d[3])
{
    float a = 2 * u - 1, b = 2 * v - 1;
    switch (face) {
    case 0: d[0] = 1; d[1] = -b; d[2] = -a; break;
    case 1: d[0] = -1; d[1] = -b; d[2] = a; break;
    case 2: d[0] = a; d[1] = 1; d[2] = b; break;
    case 3: d[0] = a; d[1] = -1; d[2] = -b; break;
    case 4: d[0] = a; d[1] = -b; d[2] = 1; break;
    default: d[0] = -a; d[1] = -b; d[2] = -1; break;
    }
    float r = sqrtf(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int i = 0; i < 3; i++) d[i] /= r;
}

static void cube_sample(const cube *c, const float d[3], float rgb[3])
{
    int f;
    float u, v;
    cube_face_uv(d, &f, &u, &v);
    int n = c->n;
    float fx = u * (float)n - 0.5f, fy = v * (float)n - 0.5f;
    float flx = floorf(fx), fly = floorf(fy), tx = fx - flx, ty = fy - fly;
    int x0 = (int)flx, y0 = (int)fly, x1 = x0 + 1, y1 = y0 + 1;
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > n - 1) x1 = n - 1;
    if (y1 > n - 1) y1 = n - 1;
    const float *base = c->rgb + (size_t)f * n * n * 3;
    const float *a = base + ((size_t)y0 * n + x0) * 3, *b = base + ((size_t)y0 * n + x1) * 3;
    const float *cc = base + ((size_t)y1 * n + x0) * 3, *dd = base + ((size_t)y1 * n + x1) * 3;
    for (int k = 0; k < 3; k++) {
        float t = a[k] + (b[k] - a[k]) * tx, bo = cc[k] + (dd[k] - cc[k]) * tx;
        rgb[k] = t + (bo - t) * ty;
    }
}

typedef struct {
    double rms, max, rms_seam, max_seam, ns;
} mres;

static int n_dirs = 1000000;

static void measure_types_at(int ew, int eh, int cn, int on, int header)
{
    lt_image eq;
    lt_image_alloc(&eq, ew, eh);
    for (int y = 0; y < eh; y++)
        for (int x = 0; x < ew; x++) {
            double dd[3];
            lt_env_dir_from_uv((x + 0.5) / ew, (y + 0.5) / eh, dd);
            float d[3] = {(float)dd[0], (float)dd[1], (float)dd[2]};
            signal(d, eq.rgb + ((size_t)y * ew + x) * 3);
        }
    cube cb = {cn, lt_malloc((size_t)6 * cn * cn * 3 * sizeof(float))};
    for (int f = 0; f < 6; f++)
        for (int y = 0; y < cn; y++)
            for (int x = 0; x < cn; x++) {
                float d[3];
                cube_dir(f, (x + 0.5f) / cn, (y + 0.5f) / cn, d);
                signal(d, cb.rgb + (((size_t)f * cn + y) * cn + x) * 3);
            }
    lt_lmap oc;
    int sz[1] = {on};
    lt_lmap_alloc(&oc, LT_LFMT_F32, 1, sz);
    for (int y = 0; y < on; y++)
        for (int x = 0; x < on; x++) {
            float d[3], rgb[3];
            lt_octa_to_dir((x + 0.5f) / on, (y + 0.5f) / on, d);
            signal(d, rgb);
            lt_lmap_set(&oc, 0, x + 1, y + 1, rgb);
        }
    lt_lmap_fill_border(&oc, 0);
    float *dirs = lt_malloc((size_t)n_dirs * 3 * sizeof(float));
    for (int i = 0; i < n_dirs; i++) rnd_dir(dirs + 3 * i);
    const char *names[3] = {"equirect", "cube", "octahedral"};
    size_t texels[3] = {(size_t)ew * eh, (size_t)6 * cn * cn, (size_t)(on + 2) * (on + 2)};
    if (header) {
        printf("1. map type (smooth signal, %d random directions; seam = within 1.5 texels of a pole (equirect), a face\n"
               "   edge (cube) or the fold edge (octahedral); jump = largest change between two lookups 1e-4 rad apart,\n"
               "   i.e. a visible discontinuity; ns = best of 3 passes)\n", n_dirs);
        printf("   %-11s %7s %9s %10s %10s %10s %10s %10s\n", "type", "texels", "ns/sample", "RMS err", "max err", "seam RMS",
               "seam max", "jump");
    }
    for (int t = 0; t < 3; t++) {
        float sink = 0;
        double ns = 1e30;
        for (int rep = 0; rep < 3; rep++) {
            uint64_t t0 = lt_clock_ns();
            for (int i = 0; i < n_dirs; i++) {
                float rgb[3], u, v;
                const float *d = dirs + 3 * i;
                if (t == 0) { lt_env_uv_from_dirf(d, &u, &v); lt_env_bilinear(&eq, u, v, rgb); }
                else if (t == 1) cube_sample(&cb, d, rgb);
                else lt_lmap_sample_level(&oc, d, 0, rgb);
                sink += rgb[0];
            }
            double x = (double)(lt_clock_ns() - t0) / n_dirs;
            if (x < ns) ns = x;
        }
        double jump = 0;
        for (int i = 0; i < n_dirs; i++) {
            const float *d = dirs + 3 * i;
            float e[3] = {d[0] + 1e-4f * d[1], d[1] - 1e-4f * d[0], d[2] + 0.7e-4f}, a[3], b[3], u, v;
            if (t == 0) {
                lt_env_uv_from_dirf(d, &u, &v); lt_env_bilinear(&eq, u, v, a);
                lt_env_uv_from_dirf(e, &u, &v); lt_env_bilinear(&eq, u, v, b);
            } else if (t == 1) { cube_sample(&cb, d, a); cube_sample(&cb, e, b); }
            else { lt_lmap_sample_level(&oc, d, 0, a); lt_lmap_sample_level(&oc, e, 0, b); }
            for (int c = 0; c < 3; c++) jump = fmax(jump, fabs(a[c] - b[c]));
        }
        double se = 0, mx = 0, ses = 0, mxs = 0;
        long nseam = 0;
        for (int i = 0; i < n_dirs; i++) {
            float rgb[3], ref[3], u, v;
            const float *d = dirs + 3 * i;
            int seam;
            if (t == 0) {
                lt_env_uv_from_dirf(d, &u, &v);
                lt_env_bilinear(&eq, u, v, rgb);
                seam = v < 1.5f / eh || v > 1 - 1.5f / eh;
            } else if (t == 1) {
                int f;
                cube_face_uv(d, &f, &u, &v);
                cube_sample(&cb, d, rgb);
                seam = u < 1.5f / cn || u > 1 - 1.5f / cn || v < 1.5f / cn || v > 1 - 1.5f / cn;
            } else {
                lt_octa_from_dir(d, &u, &v);
                lt_lmap_sample_level(&oc, d, 0, rgb);
                seam = u < 1.5f / on || u > 1 - 1.5f / on || v < 1.5f / on || v > 1 - 1.5f / on;
            }
            signal(d, ref);
            for (int c = 0; c < 3; c++) {
                double e = fabs(rgb[c] - ref[c]);
                se += e * e;
                if (e > mx) mx = e;
                if (seam) {
                    ses += e * e;
                    if (e > mxs) mxs = e;
                }
            }
            nseam += seam;
        }
        printf("   %-11s %7zu %9.1f %10.2e %10.2e %10.2e %10.2e %10.2e%s\n", names[t], texels[t], ns, sqrt(se / (3.0 * n_dirs)),
               mx, nseam ? sqrt(ses / (3.0 * nseam)) : 0, mxs, jump, sink == 12345 ? "!" : "");
    }
    lt_free(dirs);
    lt_free(cb.rgb);
    lt_lmap_free(&oc);
    lt_image_free(&eq);
}

static void measure_types(void)
{
    measure_types_at(256, 128, 73, 179, 1); /* ~32k texels: a sharp level */
    measure_types_at(28, 14, 8, 18, 0);     /* ~400 texels: a rough level */
}

static void measure_formats(const lt_env_pyramid *p, lt_pool *pool, int size, int levels, int samples)
{
    lt_lmap f32;
    lt_lspec_opts o = {size, levels, samples, pool, NULL, NULL};
    uint64_t t0 = lt_clock_ns();
    lt_lspec_build(&f32, p, &o);
    double ms = lt_clock_ms_since(t0);
    printf("\n2. L_spec storage formats (N=%d, M=%d, S=%d; built in %.0f ms on %d threads)\n", size, levels, samples, ms,
           lt_pool_threads(pool));
    printf("   %-7s %9s %11s %11s %13s %13s %9s\n", "format", "bytes", "texel RMS", "texel max", "sampled RMS", "sampled max",
           "ns/sample");
    enum { NS = 300000 };
    float *dirs = lt_malloc((size_t)NS * 4 * sizeof(float));
    for (int i = 0; i < NS; i++) {
        rnd_dir(dirs + 4 * i);
        dirs[4 * i + 3] = (float)rnd();
    }
    for (int f = 0; f < LT_LFMT_COUNT; f++) {
        lt_lmap q;
        lt_lmap_convert(&f32, (lt_lfmt)f, &q);
        double rr = 0, mr = 0;
        lt_lmap_compare(&q, &f32, &rr, &mr);
        double se = 0, sr = 0, mx = 0;
        for (int i = 0; i < NS; i++) {
            float a[3], b[3];
            lt_lmap_sample(&q, dirs + 4 * i, dirs[4 * i + 3], a);
            lt_lmap_sample(&f32, dirs + 4 * i, dirs[4 * i + 3], b);
            for (int c = 0; c < 3; c++) {
                double e = fabs((double)a[c] - b[c]);
                se += e * e;
                sr += (double)b[c] * b[c];
                double rel = e / (b[c] + 1e-3);
                if (rel > mx) mx = rel;
            }
        }
        float sink = 0;
        t0 = lt_clock_ns();
        for (int i = 0; i < NS; i++) {
            float a[3];
            lt_lmap_sample(&q, dirs + 4 * i, dirs[4 * i + 3], a);
            sink += a[1];
        }
        double ns = (double)(lt_clock_ns() - t0) / NS;
        printf("   %-7s %9zu %11.3e %11.3e %13.3e %13.3e %9.1f%s\n", lt_lfmt_name((lt_lfmt)f), lt_lmap_bytes(&q), rr, mr,
               sqrt(se / sr), mx, ns, sink == 12345 ? "!" : "");
        lt_lmap_free(&q);
    }
    lt_free(dirs);
    lt_lmap_free(&f32);
}

static void measure_diffuse(const lt_image *env, const lt_env_pyramid *p, lt_pool *pool, int small)
{
    int ref_l = 0, sm_l = 0;
    while (ref_l + 1 < p->levels && p->lv[ref_l].w > 512) ref_l++;
    while (sm_l + 1 < p->levels && p->lv[sm_l].w > 4 * small) sm_l++;
    lt_conv_src ref, sm;
    lt_conv_src_make(&ref, &p->lv[ref_l]);
    lt_conv_src_make(&sm, &p->lv[sm_l]);
    lt_sh9 sh;
    lt_sh9_project(env, &sh);
    enum { M = 5, NR = 3 };
    lt_lmap ms, ld[NR];
    lt_lms_maps(&ms, &sm, small, M, pool);
    lt_ld_maps(ld, NR, &sm, small, M, pool);
    printf("\n3. L_ms / L_d against brute force (same kernel, %dx%d source level), 400 normals, luminance:\n"
           "   SH9 (27 floats) vs small octahedral maps (%dx%d per s level, M=%d, from the %dx%d level)\n",
           p->lv[ref_l].w, p->lv[ref_l].h, small, small, M, p->lv[sm_l].w, p->lv[sm_l].h);
    printf("   %-5s %5s %5s %11s %11s %11s %11s\n", "term", "s", "r", "SH9 RMS", "SH9 max", "map RMS", "map max");
    const float svals[3] = {0.25f, 0.5f, 1.0f};
    for (int kind = 0; kind < 2; kind++)
        for (int si = 0; si < 3; si++)
            for (int ri = 0; ri < (kind ? 2 : 1); ri++) {
                float s = svals[si], r = kind ? (ri ? 0.99f : 0.0f) : 0.0f;
                lt_ktab kt;
                if (kind) lt_ktab_d(&kt, s, r);
                else lt_ktab_ms(&kt, s);
                double A[3];
                lt_ktab_coeffs(&kt, A);
                float Af[3] = {(float)A[0], (float)A[1], (float)A[2]};
                double se1 = 0, se2 = 0, sr = 0, m1 = 0, m2 = 0;
                for (int i = 0; i < 400; i++) {
                    float n[3], a[3], b[3], c[3];
                    rnd_dir(n);
                    lt_conv_brute(&ref, &kt, n, a);
                    lt_sh9_eval(&sh, Af, n, b);
                    if (kind) lt_ld_sample(ld, NR, n, s, r, c);
                    else lt_lmap_sample(&ms, n, s, c);
                    double la = lt_luminance(a[0], a[1], a[2]), lb = lt_luminance(b[0], b[1], b[2]), lc = lt_luminance(c[0], c[1], c[2]);
                    se1 += (lb - la) * (lb - la);
                    se2 += (lc - la) * (lc - la);
                    sr += la * la;
                    m1 = fmax(m1, fabs(lb - la) / la);
                    m2 = fmax(m2, fabs(lc - la) / la);
                }
                printf("   %-5s %5.2f %5.2f %11.4f %11.4f %11.4f %11.4f\n", kind ? "L_d" : "L_ms", s, r, sqrt(se1 / sr), m1,
                       sqrt(se2 / sr), m2);
            }
    lt_lmap_free(&ms);
    for (int j = 0; j < NR; j++) lt_lmap_free(&ld[j]);
    lt_conv_src_free(&ref);
    lt_conv_src_free(&sm);
}

int lt_cmd_env_bench(int argc, char **argv)
{
    int threads = 0, size = 256, levels = 8, samples = 128, small = 32;
    const char *what = "all";
    static const lt_verb_info v = {"env bench", "[FILE|studio] [--only types|formats|diffuse]",
                                   "Measures the L-map type choice (ns/sample, error, seam error), the storage formats'\n"
                                   "error against f32 and their sampling cost, and SH9 against small maps for L_ms and\n"
                                   "L_d, on the given environment (default: the studio). Prints tables; docs/env.md\n"
                                   "quotes them.",
                                   "lutra env bench ../shared/data/envmaps/venice_sunset_1k.hdr"};
    const lt_opt opts[] = {{"only", LT_OPT_CHOICE, &what, "W", "one part: types|formats|diffuse", .choices = "types|formats|diffuse|all"},
                           {"size", LT_OPT_INT, &size, "N", "L_spec size (default 256)", .min = 8, .max = 4096},
                           {"levels", LT_OPT_INT, &levels, "M", "L_spec levels (default 8)", .min = 2, .max = 16},
                           {"samples", LT_OPT_INT, &samples, "S", "FIS samples (default 128)", .min = 1, .max = 65536},
                           {"small", LT_OPT_INT, &small, "N", "small map size (default 32)", .min = 4, .max = 256},
                           {"dirs", LT_OPT_INT, &n_dirs, "N", "random directions for the map-type part (default 1e6)", .min = 1000, .max = 100000000},
                           {"threads", LT_OPT_INT, &threads, "N", "worker threads (default: online cores)", .min = 1, .max = 256},
                           {0}};
    lt_positional pos = {0};
    int rc = lt_opts_parse(&v, opts, argc, argv, &pos);
    if (rc) return rc > 0 ? 0 : 2;
    if (pos.count > 1) {
        lt_cli_error(argv[0], "expected at most one FILE");
        return 2;
    }
    int all = strcmp(what, "all") == 0;
    if (all || strcmp(what, "types") == 0) measure_types();
    if (!all && strcmp(what, "types") == 0) return 0;
    lt_image env;
    char err[1024];
    if (lt_io_env_load(pos.count ? pos.args[0] : NULL, &env, NULL, err, sizeof err) != 0) {
        lt_cli_error(argv[0], "%s", err);
        return 1;
    }
    printf("\nenvironment: %s (%dx%d)\n", pos.count ? pos.args[0] : "studio", env.w, env.h);
    lt_env_pyramid p;
    lt_pool *pool = lt_pool_create(threads);
    if (!pool || lt_env_pyramid_build(&p, &env) != 0) {
        lt_cli_error(argv[0], "out of memory");
        lt_image_free(&env);
        if (pool) lt_pool_destroy(pool);
        return 1;
    }
    if (all || strcmp(what, "formats") == 0) measure_formats(&p, pool, size, levels, samples);
    if (all || strcmp(what, "diffuse") == 0) measure_diffuse(&env, &p, pool, small);
    lt_env_pyramid_free(&p);
    lt_pool_destroy(pool);
    lt_image_free(&env);
    return 0;
}
