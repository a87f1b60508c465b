/* The EXR wrapper (io/exr_read.c: OpenEXRCore, and the ImfCRgbaFile path for DWAA/DWAB). */
#define FUZZ_LOAD lt_io_load_exr
#include "tests/fuzz/fuzz_image.h"
