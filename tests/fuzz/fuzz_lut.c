/* The .lut decoder on arbitrary bytes; a table that decodes re-encodes to the same bytes (the
 * writer/reader round trip) and samples to finite values. */
#include <math.h>

#include "tests/fuzz/fuzz_util.h"

#include "platform/mem.h"
#include "tables/lut_file.h"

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
    lt_tab t;
    if (lt_tab_decode(data, n, &t, err, sizeof err) != 0) {
        FUZZ_CHECK(err[0] && !t.data);
        return 0;
    }
    void *buf;
    size_t len;
    FUZZ_CHECK(lt_tab_encode(&t, &buf, &len, err, sizeof err) == 0);
    /* the checksums (160..167) are not checked in fuzzing builds, so only they may differ */
    FUZZ_CHECK(len == n && memcmp(buf, data, 160) == 0 && memcmp((uint8_t *)buf + 168, data + 168, n - 168) == 0);
    lt_free(buf);
    float x[LT_TAB_MAX_DIMS] = {0.3f, 0.6f, 0.1f, 0.9f};
    FUZZ_CHECK(isfinite(lt_tab_sample(&t, x, LT_TAB_LINEAR)) && isfinite(lt_tab_sample(&t, x, LT_TAB_NEAREST)));
    lt_tab_free(&t);
    return 0;
}
