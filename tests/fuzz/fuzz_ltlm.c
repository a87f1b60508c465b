/* The .ltlm reader on arbitrary bytes; a map that reads writes back to the same bytes. */
#include "tests/fuzz/fuzz_util.h"

#include "io/lmap_file.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

static char out_path[64];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet(2);
    snprintf(out_path, sizeof out_path, "/tmp/lutra-fuzz-ltlm-%ld.ltlm", (long)getpid());
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char err[512];
    lt_lmap m;
    int kind = -1;
    float r = -1;
    if (lt_io_read_lmap(fuzz_file(data, n), &m, &kind, &r, err, sizeof err) != 0) {
        FUZZ_CHECK(err[0] && !m.data);
        return 0;
    }
    FUZZ_CHECK(lt_io_write_lmap(out_path, &m, kind, r, err, sizeof err) == 0);
    FILE *f = fopen(out_path, "rb");
    FUZZ_CHECK(f);
    uint8_t *back = malloc(n + 1);
    size_t got = fread(back, 1, n + 1, f);
    fclose(f);
    remove(out_path);
    /* the header's unused level slots are not kept, and the checksum (168..175) is not checked in
     * fuzzing builds: compare what the format defines */
    size_t lv = 4 * (size_t)m.levels;
    FUZZ_CHECK(got == n && memcmp(back, data, 24 + lv) == 0 && memcmp(back + 88, data + 88, lv) == 0 &&
               memcmp(back + 152, data + 152, 16) == 0 && memcmp(back + 176, data + 176, n - 176) == 0);
    free(back);
    lt_lmap_free(&m);
    return 0;
}
