/* cli/cmd_env.c: `lutra env`: info, studio, prefilter, bench (environment maps). */
#include <stdio.h>
#include <string.h>

#include "cli/cmd_env.h"
#include "cli/common.h"

int lt_cmd_env(int argc, char **argv)
{
    static const lt_subverb subs[] = {
        {"info", lt_cmd_env_info, "size, channels, compression, tiling, levels, per-channel mean/max, bad-pixel counts"},
        {"studio", lt_cmd_env_studio, "write the built-in procedural studio environment as an EXR"},
        {"prefilter", lt_cmd_env_prefilter, "build the L_spec / L_ms / L_d tables of a map into a folder"},
        {"bench", lt_cmd_env_bench, "measure L-map sampling cost and seam error per map type, and format errors"},
        {0, 0, 0}};
    return lt_cli_subverbs("env", subs, argc, argv);
}
