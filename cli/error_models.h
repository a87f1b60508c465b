/* cli/error_models.h: `lutra error --models LIST` (cli/error_models.c). */
#ifndef LT_CLI_ERROR_MODELS_H
#define LT_CLI_ERROR_MODELS_H

#include <stdio.h>

#include "cli/session.h"
#include "render/material.h"

typedef struct lt_cli_error_models_opts {
    int kinds[LT_MODEL_COUNT], n;
    const char *cache, *out;
    int refspp, no_noise, by_sphere;
} lt_cli_error_models_opts;

/* "all" or a list of variant names into kinds; the count, or -1 after saying why. */
int lt_cli_error_models_parse(const char *list, int kinds[LT_MODEL_COUNT]);
/* Measures and prints; 0, or 1 after saying why. */
int lt_cli_error_models(lt_session *s, const lt_cli_error_models_opts *o, FILE *tx);

#endif
