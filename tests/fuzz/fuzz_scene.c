/* The scene parser on arbitrary text; when a scene parses, what lt_scene_write makes of it must
 * parse again to the same text (the `dump scene` round trip). */
#include "tests/fuzz/fuzz_util.h"

#include "io/scene.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet(2);
    return 0;
}

static char *write_scene(const lt_scene *sc, size_t *n)
{
    char *text = NULL;
    FILE *f = open_memstream(&text, n);
    FUZZ_CHECK(f);
    FUZZ_CHECK(lt_scene_write(f, sc) == 0);
    fclose(f);
    return text;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char err[1024];
    lt_scene sc;
    /* the scene's folder anchors relative paths: one that holds nothing */
    if (lt_scene_parse("/nonexistent/f.scene", (const char *)data, n, NULL, &sc, err, sizeof err) != 0) return 0;
    size_t n1, n2;
    char *t1 = write_scene(&sc, &n1);
    lt_scene again;
    if (lt_scene_parse("/nonexistent/f.scene", t1, n1, NULL, &again, err, sizeof err) != 0) {
        fprintf(fuzz_report, "written scene does not parse again: %s\n%s\n", err, t1);
        FUZZ_CHECK(0);
    }
    char *t2 = write_scene(&again, &n2);
    FUZZ_CHECK(n1 == n2 && memcmp(t1, t2, n1) == 0);
    FUZZ_CHECK(again.ninstances == sc.ninstances && again.nmaterials == sc.nmaterials && again.nmeshes == sc.nmeshes);
    free(t1);
    free(t2);
    lt_scene_free(&again);
    lt_scene_free(&sc);
    return 0;
}
