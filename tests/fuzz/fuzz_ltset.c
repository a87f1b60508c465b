/* The .ltset reader (io/tables_dir.c) and the si tables rebuilt from its blobs
 * (render/path_tables_io.c) on arbitrary bytes; a set that reads and rebuilds lists, writes and
 * reads back to the same blobs. */
#include "tests/fuzz/fuzz_util.h"

#include "io/tables_dir.h"
#include "platform/mem.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

static char out_path[64];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet(2);
    snprintf(out_path, sizeof out_path, "/tmp/lutra-fuzz-ltset-%ld.ltset", (long)getpid());
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    char err[512];
    lt_tables_key k, k2;
    lt_blobs b, b2, back;
    void *buf, *buf2;
    if (lt_tables_read(fuzz_file(data, n), &k, &b, &buf, err, sizeof err) != 0) {
        FUZZ_CHECK(err[0] && !buf && b.n == 0);
        return 0;
    }
    lt_si_tables t;
    if (lt_si_from_blobs(&t, &b, err, sizeof err) == 0) {
        FUZZ_CHECK(lt_si_to_blobs(&t, &b2, err, sizeof err) == 0);
        FUZZ_CHECK(lt_tables_write(out_path, &k, &b2, err, sizeof err) == 0);
        FUZZ_CHECK(lt_tables_read(out_path, &k2, &back, &buf2, err, sizeof err) == 0);
        remove(out_path);
        FUZZ_CHECK(back.n == b2.n && strcmp(k.path, k2.path) == 0 && strcmp(k.code, k2.code) == 0 && k.mu_res == k2.mu_res &&
                   k.lspec_size == k2.lspec_size && k.reflect == k2.reflect && k.lfmt == k2.lfmt && k.mat_hash == k2.mat_hash &&
                   k.env_hash == k2.env_hash);
        for (int i = 0; i < back.n; i++)
            FUZZ_CHECK(strcmp(back.b[i].name, b2.b[i].name) == 0 && back.b[i].bytes == b2.b[i].bytes &&
                       memcmp(back.b[i].data, b2.b[i].data, b2.b[i].bytes) == 0);
        lt_free(buf2);
        lt_blobs_free(&b2);
        lt_si_free(&t);
    } else {
        FUZZ_CHECK(err[0]);
    }
    lt_free(buf);
    return 0;
}
