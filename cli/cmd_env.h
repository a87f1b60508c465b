/* cli/cmd_env.h: the `lutra env` subverbs (one file each: cmd_env_*.c). */
#ifndef LT_CLI_CMD_ENV_H
#define LT_CLI_CMD_ENV_H

int lt_cmd_env_info(int argc, char **argv);
int lt_cmd_env_studio(int argc, char **argv);
int lt_cmd_env_prefilter(int argc, char **argv);
int lt_cmd_env_bench(int argc, char **argv);

#endif
