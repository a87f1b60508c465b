/* tests/fuzz/fuzz_image.h: the body of fuzz_exr and fuzz_hdr: one image loader (FUZZ_LOAD) on
 * arbitrary bytes gives an image of sane size with finite, non-negative pixels (the loaders
 * sanitize), or a clean error. */
#include <math.h>

#include "tests/fuzz/fuzz_util.h"

#include "io/image.h"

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
    char err[1024];
    lt_image im;
    lt_io_image_info info;
    if (FUZZ_LOAD(fuzz_file(data, n), &im, &info, err, sizeof err) != 0) {
        FUZZ_CHECK(err[0]);
        return 0;
    }
    FUZZ_CHECK(im.w >= 1 && im.h >= 1 && (uint64_t)im.w * (uint64_t)im.h <= LT_IMAGE_MAX_PIXELS);
    size_t k = (size_t)im.w * (size_t)im.h * 3;
    for (size_t i = 0; i < k; i++) FUZZ_CHECK(isfinite(im.rgb[i]) && im.rgb[i] >= 0.0f);
    lt_image_free(&im);
    return 0;
}
