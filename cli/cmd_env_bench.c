/* cli/cmd_env_bench.c: `lutra env bench`. */
#include "cli/cmd_env.h"
#include "cli/common.h"

int lt_cmd_env_bench(int argc, char **argv)
{
    (void)argc;
    lt_cli_error(argv[0], "not yet");
    return 1;
}
