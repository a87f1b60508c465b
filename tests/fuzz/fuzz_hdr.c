/* The Radiance .hdr loader (io/hdr.c: lutra's validation, then stb_image). */
#define FUZZ_LOAD lt_io_load_hdr
#include "tests/fuzz/fuzz_image.h"
