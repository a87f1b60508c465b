/* The option parser (cli/opts.c) on arbitrary argument vectors: the input is split at NUL bytes
 * into argv. Every kind of option is in the table; a parse that succeeds leaves each value within
 * its descriptor's limits. */
#include "tests/fuzz/fuzz_util.h"

#include "cli/opts.h"
#include "raster/raster.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    fuzz_quiet(3); /* --help prints the table to stdout */
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t n)
{
    if (n > 4096) return 0;
    char buf[4098];
    memcpy(buf, data, n);
    buf[n] = 0;
    char *argv[64];
    int argc = 0;
    argv[argc++] = "fuzz";
    for (size_t i = 0; i <= n && argc < 63;) {
        argv[argc++] = buf + i;
        i += strlen(buf + i) + 1;
    }
    argv[argc] = NULL;
    int flag = 0, spp = 16, tile = 32, seg = 32, w = 0, h = 0, big = 0;
    double ex = 0;
    const char *s = NULL, *ch = NULL;
    const lt_opt opts[] = {{"flag", LT_OPT_FLAG, &flag, NULL, "a flag", .shortname = 'f'},
                           {"spp", LT_OPT_INT, &spp, "N", "int", .min = 1, .max = 1 << 20},
                           {"tile", LT_OPT_INT, &tile, "N", "int choice", .choices = "32|64"},
                           {"segments", LT_OPT_INT, &seg, "N", "even int", .min = 4, .max = 4096, .multiple = 2},
                           {"big", LT_OPT_INT, &big, "N", "unbounded int", .dst2 = NULL},
                           {"exposure", LT_OPT_DOUBLE, &ex, "E", "double", .min = -64, .max = 64},
                           {"name", LT_OPT_STRING, &s, "S", "string", .shortname = 'o'},
                           {"mode", LT_OPT_CHOICE, &ch, "M", "choice", .choices = "a|bb|ccc"},
                           {"size", LT_OPT_SIZE, &w, "WxH", "size", .dst2 = &h},
                           {0}};
    static const lt_verb_info v = {"fuzz", "[ARGS]", "the fuzz verb", NULL};
    lt_positional pos;
    int rc = lt_opts_parse(&v, opts, argc, argv, (data[0] & 1) ? &pos : NULL);
    if (rc != 0) return 0;
    FUZZ_CHECK(spp >= 1 && spp <= 1 << 20);
    FUZZ_CHECK(tile == 32 || tile == 64);
    FUZZ_CHECK(seg >= 4 && seg <= 4096 && seg % 2 == 0);
    FUZZ_CHECK(ex >= -64 && ex <= 64);
    FUZZ_CHECK(!ch || !strcmp(ch, "a") || !strcmp(ch, "bb") || !strcmp(ch, "ccc"));
    FUZZ_CHECK((w == 0 && h == 0) || (w >= 1 && h >= 1 && w <= LT_RASTER_MAX_SIZE && h <= LT_RASTER_MAX_SIZE));
    FUZZ_CHECK(!s || *s);
    return 0;
}
