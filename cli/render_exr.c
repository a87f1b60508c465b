/* cli/render_exr.c: the render's EXR (cli/render_exr.h). */
#include "cli/render_exr.h"

#include <stdio.h>
#include <string.h>

#include "io/exr_write.h"
#include "platform/cpu.h"
#include "platform/mem.h"
#include "platform/simd_backend.h"

int lt_cli_render_exr_aovs(int aovs, int alpha) { return aovs | ((aovs & LT_AOV_ID) || alpha ? LT_AOV_DRAW : 0); }

double lt_cli_linear_depth(double wd, double n, double f) { return n * f / (f - wd * (f - n)); }

/* c = a * b, column-major 4x4 in double (the products of float matrices lose nothing here). */
static void mul(double c[16], const double a[16], const double b[16])
{
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double s = 0;
            for (int k = 0; k < 4; k++) s += a[k * 4 + row] * b[col * 4 + k];
            c[col * 4 + row] = s;
        }
}

void lt_cli_exr_camera(const lt_scene *sc, float world_to_camera[16], float world_to_ndc[16])
{
    lt_raster_camera cam;
    lt_scene_camera_matrices(sc, &cam);
    double view[16], proj[16], t[16];
    for (int i = 0; i < 16; i++) view[i] = cam.view[i], proj[i] = cam.proj[i];
    /* lutra's camera space is right-handed looking down -z; OpenEXR's is left-handed looking
     * down +z: flip z */
    static const double flip[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
    mul(t, flip, view);
    for (int i = 0; i < 16; i++) world_to_camera[i] = (float)t[i];
    /* clip -> NDC: x from [-w, w] to [0, w], y likewise but downwards; z and w as they are */
    static const double ndc[16] = {0.5, 0, 0, 0, 0, -0.5, 0, 0, 0, 0, 1, 0, 0.5, 0.5, 0, 1};
    double pv[16], m[16];
    mul(pv, proj, view);
    mul(m, ndc, pv);
    for (int i = 0; i < 16; i++) world_to_ndc[i] = (float)m[i];
}

enum { MAX_CH = 16, MAX_ATTR = 24 };

int lt_cli_render_write_exr(const char *path, const lt_frame *f, int aovs, int as_float, int alpha,
                            const lt_cli_render_meta *m, char *err, size_t errn)
{
    int w = lt_frame_width(f), h = lt_frame_height(f);
    size_t npx = (size_t)w * (size_t)h;
    lt_exr_type t = as_float ? LT_EXR_FLOAT : LT_EXR_HALF;
    const uint32_t *draw = lt_frame_draw(f);
    if ((alpha || (aovs & LT_AOV_ID)) && !draw) {
        snprintf(err, errn, "%s: internal error: the frame kept no draw per pixel (LT_AOV_DRAW)", path);
        return -1;
    }
    const float *rgba = lt_frame_rgba(f);
    float *own = NULL, *z = NULL;
    int rc = -1;
    if (alpha) { /* coverage alpha, premultiplied: the background becomes (0, 0, 0, 0) */
        own = lt_malloc(npx * 16);
        if (!own) goto oom;
        for (size_t i = 0; i < npx; i++) {
            int covered = draw[i] != LT_RASTER_NONE;
            for (int k = 0; k < 3; k++) own[4 * i + (size_t)k] = covered ? rgba[4 * i + (size_t)k] : 0.0f;
            own[4 * i + 3] = covered ? 1.0f : 0.0f;
        }
        rgba = own;
    }
    lt_exr_channel ch[MAX_CH];
    int n = 0;
    static const char *const rgbaname[4] = {"R", "G", "B", "A"};
    for (int k = 0; k < 4; k++) ch[n++] = (lt_exr_channel){rgbaname[k], t, 0, rgba + k, 16, 0};
    const float *wd = lt_frame_depth(f);
    if ((aovs & LT_AOV_DEPTH) && wd) {
        z = lt_malloc(npx * sizeof *z);
        if (!z) goto oom;
        double zn = m->sc->camera.znear, zf = m->sc->camera.zfar;
        for (size_t i = 0; i < npx; i++) z[i] = (float)lt_cli_linear_depth(wd[i], zn, zf);
        ch[n++] = (lt_exr_channel){"Z", LT_EXR_FLOAT, 0, z, 4, 0};
        ch[n++] = (lt_exr_channel){"windowDepth", LT_EXR_FLOAT, 0, wd, 4, 0};
    }
    if ((aovs & LT_AOV_NORMAL) && lt_frame_normal(f)) {
        static const char *const nn[3] = {"N.X", "N.Y", "N.Z"};
        for (int k = 0; k < 3; k++) ch[n++] = (lt_exr_channel){nn[k], t, 0, lt_frame_normal(f) + k, 12, 0};
    }
    if ((aovs & LT_AOV_ID) && lt_frame_id(f)) {
        ch[n++] = (lt_exr_channel){"instanceId", LT_EXR_UINT, 1, draw, 4, 0};
        ch[n++] = (lt_exr_channel){"triangleId", LT_EXR_UINT, 1, lt_frame_id(f), 4, 0};
    }
    if ((aovs & LT_AOV_OVERDRAW) && lt_frame_overdraw(f))
        ch[n++] = (lt_exr_channel){"overdraw", LT_EXR_UINT, 1, lt_frame_overdraw(f), 4, 0};

    const lt_scene *sc = m->sc;
    char software[96];
    snprintf(software, sizeof software, "lutra %s (%s)", LT_VERSION, LT_GITREV);
    const lt_cpu_features *cpu = lt_cpu_get();
    lt_exr_attr a[MAX_ATTR];
    int na = 0;
#define ASTR(nm, v) a[na++] = (lt_exr_attr){.name = (nm), .kind = LT_EXR_ATTR_STRING, .s = (v)}
#define AINT(nm, v) a[na++] = (lt_exr_attr){.name = (nm), .kind = LT_EXR_ATTR_INT, .i = (v)}
#define AFLT(nm, v) a[na++] = (lt_exr_attr){.name = (nm), .kind = LT_EXR_ATTR_FLOAT, .f = (float)(v)}
    ASTR("software", software);
    ASTR("lutra:version", LT_VERSION);
    ASTR("lutra:revision", LT_GITREV);
    ASTR("lutra:path", m->path_name);
    ASTR("lutra:model", m->model);
    AINT("lutra:spp", m->spp);
    AINT("lutra:seed", (int)(m->seed & 0x7fffffffu));
    ASTR("lutra:scene", sc->name);
    ASTR("lutra:sceneSource", sc->source);
    ASTR("lutra:environment", m->env);
    ASTR("lutra:cpu", cpu->brand[0] ? cpu->brand : LT_ARCH);
    /* the backend, since the float paths' bits depend on it; not the thread count, which changes
     * no bit (the EXR of 1 and of 2 threads is the same file) */
    ASTR("lutra:simd", lt_simd_name(lt_simd_active()));
    AFLT("lutra:exposure", m->exposure);
    ASTR("lutra:alpha", alpha ? "coverage, premultiplied" : "the renderer's");
    a[na] = (lt_exr_attr){.name = "worldToCamera", .kind = LT_EXR_ATTR_M44F};
    float ndc[16];
    lt_cli_exr_camera(sc, a[na].m, ndc);
    na++;
    a[na] = (lt_exr_attr){.name = "worldToNDC", .kind = LT_EXR_ATTR_M44F};
    memcpy(a[na].m, ndc, sizeof ndc);
    na++;
    a[na] = (lt_exr_attr){.name = "lutra:eye", .kind = LT_EXR_ATTR_V3F, .m = {sc->camera.eye[0], sc->camera.eye[1], sc->camera.eye[2]}};
    na++;
    AFLT("lutra:fov", sc->camera.fov_deg);
    AFLT("lutra:near", sc->camera.znear);
    AFLT("lutra:far", sc->camera.zfar);
#undef ASTR
#undef AINT
#undef AFLT
    lt_exr_write_opts o = {"zip", 0};
    rc = lt_io_write_exr_attrs(path, w, h, ch, n, &o, a, na, err, errn);
    goto done;
oom:
    snprintf(err, errn, "%s: out of memory for a %dx%d EXR", path, w, h);
done:
    lt_free(own);
    lt_free(z);
    return rc;
}
