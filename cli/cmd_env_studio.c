/* cli/cmd_env_studio.c: `lutra env studio`. */
#include "cli/cmd_env.h"
#include "cli/common.h"

int lt_cmd_env_studio(int argc, char **argv)
{
    (void)argc;
    lt_cli_error(argv[0], "not yet");
    return 1;
}
