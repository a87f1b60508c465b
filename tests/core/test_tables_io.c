/* tests/core/test_tables_io.c: render/path_tables_io.h. The blob list of the si tables rebuilds
 * them exactly (every array byte-equal, the same frame); si-fixed over a view of its blobs and
 * over the pruned levels renders the frame of its run-time build bit for bit; a set lacking a blob
 * or with other dims is refused. The chart's materials are given s in {0, 0.3, 0.7} so the build
 * makes 11 L_spec levels of which 3 are read. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "render/chart_scene.h"
#include "render/frame.h"
#include "render/path.h"
#include "render/path_tables_io.h"
#include "tables/env_studio.h"

#define W 96
#define H 54

typedef struct fix {
    lt_chart_scene ch;
    lt_image env;
    lt_si_tables si;
} fix;

static void fix_make(fix *f)
{
    assert_int_equal(lt_chart_scene_make(&f->ch, 16, W, H), 0);
    static const float s[3] = {0.0f, 0.3f, 0.7f};
    for (int m = 0; m < 49; m++) f->ch.mats[m].s = s[m % 3];
    assert_int_equal(lt_env_studio_make(&f->env, 64, 32), 0);
    lt_si_opts o = {.dfmt = LT_TAB_U16, .lfmt = (lt_lfmt)-1, .lspec_size = 32, .lspec_samples = 8};
    char err[256];
    assert_int_equal(lt_si_build(&f->si, &f->env, f->ch.mats, 49, &o, err, sizeof err), 0);
    assert_int_equal(f->si.lspec.levels, 11);
}

static void fix_free(fix *f)
{
    lt_si_free(&f->si);
    lt_image_free(&f->env);
    lt_chart_scene_free(&f->ch);
}

static float *render(const fix *f, const lt_path_opts *o)
{
    char err[256];
    lt_frame *fr = lt_frame_create(&(lt_frame_config){.width = W, .height = H, .workers = 1, .aovs = LT_AOV_DRAW}, err, sizeof err);
    assert_non_null(fr);
    lt_path *p = lt_path_prepare(o, err, sizeof err);
    assert_non_null(p);
    assert_int_equal(lt_frame_render(fr, &f->ch.scene, p, NULL, err, sizeof err), 0);
    lt_path_release(p);
    float *img = malloc(sizeof(float) * 4 * W * H);
    memcpy(img, lt_frame_rgba(fr), sizeof(float) * 4 * W * H);
    lt_frame_destroy(fr);
    return img;
}

static void same_frame(const fix *f, const lt_path_opts *a, const lt_path_opts *b)
{
    float *x = render(f, a), *y = render(f, b);
    assert_memory_equal(x, y, sizeof(float) * 4 * W * H);
    free(x);
    free(y);
}

static void test_si_roundtrip(void **state)
{
    (void)state;
    fix f;
    fix_make(&f);
    lt_blobs b;
    lt_si_tables t;
    char err[256];
    assert_int_equal(lt_si_to_blobs(&f.si, &b, err, sizeof err), 0);
    assert_int_equal(lt_si_from_blobs(&t, &b, err, sizeof err), 0);
    assert_int_equal(t.nmat, 49);
    assert_int_equal(t.mu_res, f.si.mu_res);
    assert_int_equal(t.lobes, f.si.lobes);
    assert_int_equal(t.d_bytes, f.si.d_bytes);
    assert_memory_equal(t.d, f.si.d, f.si.d_bytes);
    assert_memory_equal(t.mat, f.si.mat, 49 * sizeof *t.mat);
    assert_int_equal(t.lspec.bytes, f.si.lspec.bytes);
    assert_memory_equal(t.lspec.data, f.si.lspec.data, f.si.lspec.bytes);
    assert_memory_equal(t.lspec.off, f.si.lspec.off, sizeof t.lspec.off);
    same_frame(&f, &(lt_path_opts){.path = LT_PATH_SI_U16, .si = &f.si}, &(lt_path_opts){.path = LT_PATH_SI_U16, .si = &t});
    same_frame(&f, &(lt_path_opts){.path = LT_PATH_SI_FIXED, .si = &f.si}, &(lt_path_opts){.path = LT_PATH_SI_FIXED, .si = &t});
    lt_si_free(&t);
    lt_blobs_free(&b);
    fix_free(&f);
}

static void test_sifx_view_and_prune(void **state)
{
    (void)state;
    fix f;
    fix_make(&f);
    char err[256];
    lt_sifx_tables fx, pr, view;
    assert_int_equal(lt_sifx_build(&fx, &f.si, err, sizeof err), 0);
    assert_int_equal(lt_sifx_prune_levels(&pr, &fx, err, sizeof err), 0);
    /* s = 0, 0.3, 0.7 lie on levels 0, 3 and 7 of 11 (s = k / 10) */
    assert_int_equal(pr.levels, 3);
    assert_int_equal(pr.lvl_n[0], fx.lvl_n[0]);
    assert_int_equal(pr.lvl_n[1], fx.lvl_n[3]);
    assert_int_equal(pr.lvl_n[2], fx.lvl_n[7]);
    size_t want = 0;
    for (int k = 0; k < 11; k++)
        if (k == 0 || k == 3 || k == 7) want += (size_t)(fx.lvl_n[k] + 2) * (size_t)(fx.lvl_n[k] + 2) * 8;
    assert_int_equal(pr.env_bytes, want);
    lt_blobs b;
    assert_int_equal(lt_sifx_to_blobs(&pr, &b, err, sizeof err), 0);
    assert_int_equal(lt_sifx_view_blobs(&view, &b, err, sizeof err), 0);
    const lt_path_opts run = {.path = LT_PATH_SI_FIXED, .si = &f.si};
    same_frame(&f, &run, &(lt_path_opts){.path = LT_PATH_SI_FIXED, .sifx = &fx});
    same_frame(&f, &run, &(lt_path_opts){.path = LT_PATH_SI_FIXED, .sifx = &pr});
    same_frame(&f, &run, &(lt_path_opts){.path = LT_PATH_SI_FIXED, .sifx = &view});
    lt_sifx_release_view(&view);
    lt_blobs_free(&b);
    lt_sifx_free(&pr);
    lt_sifx_free(&fx);
    fix_free(&f);
}

static void test_refuses(void **state)
{
    (void)state;
    fix f;
    fix_make(&f);
    char err[256];
    lt_blobs b;
    lt_si_tables t;
    assert_int_equal(lt_si_to_blobs(&f.si, &b, err, sizeof err), 0);
    lt_blob *d = NULL, *dom = NULL;
    for (int i = 0; i < b.n; i++) {
        if (strcmp(b.b[i].name, "si.d") == 0) d = &b.b[i];
        if (strcmp(b.b[i].name, "mat.dom") == 0) dom = &b.b[i];
    }
    assert_non_null(d);
    assert_non_null(dom);
    d->count--, d->dims[0]--;
    assert_int_equal(lt_si_from_blobs(&t, &b, err, sizeof err), -1);
    assert_non_null(strstr(err, "blob 'si.d' holds"));
    d->count++, d->dims[0]++;
    memcpy(dom->name, "mat.xxx", 8);
    assert_int_equal(lt_si_from_blobs(&t, &b, err, sizeof err), -1);
    assert_non_null(strstr(err, "no blob 'mat.dom'"));
    lt_blobs_free(&b);
    fix_free(&f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_si_roundtrip),
        cmocka_unit_test(test_sifx_view_and_prune),
        cmocka_unit_test(test_refuses),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
