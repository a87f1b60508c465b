/* The framebuffer-dump sidecar (JSON) parser on arbitrary text; a sidecar that parses is written
 * again by lt_fb_sidecar_format, and that text parses to the same fields and formats to the same
 * text (the writer/reader round trip). */
#include "tests/fuzz/fuzz_util.h"

#include "io/fb_dump.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet(2);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char err[512];
    lt_fb_info a, b;
    if (lt_fb_sidecar_parse("f.raw.json", (const char *)data, n, &a, err, sizeof err) != 0) return 0;
    char t1[4096], t2[4096];
    int n1 = lt_fb_sidecar_format(&a, t1, sizeof t1);
    FUZZ_CHECK(n1 > 0);
    if (lt_fb_sidecar_parse("again.raw.json", t1, (size_t)n1, &b, err, sizeof err) != 0) {
        fprintf(fuzz_report, "written sidecar does not parse: %s\n%.*s\n", err, n1, t1);
        FUZZ_CHECK(0);
    }
    FUZZ_CHECK(a.format == b.format && a.width == b.width && a.height == b.height && a.stride == b.stride);
    FUZZ_CHECK(a.exposure == b.exposure && strcmp(a.version, b.version) == 0);
    int n2 = lt_fb_sidecar_format(&b, t2, sizeof t2);
    FUZZ_CHECK(n1 == n2 && memcmp(t1, t2, (size_t)n1) == 0);
    return 0;
}
