/* cli/error_models.h: `lutra error --models LIST` (cli/error_models.c). */
#ifndef LT_CLI_ERROR_MODELS_H
#define LT_CLI_ERROR_MODELS_H

#include <stdio.h>

#include "cli/display.h"
#include "cli/session.h"
#include "render/material.h"

typedef struct lt_cli_error_models_opts {
    int kinds[LT_MODEL_COUNT], n;
    const char *cache, *out;
    int refspp, no_noise, by_sphere;
} lt_cli_error_models_opts;

/* "all" or a list of variant names into kinds; the count, or -1 after saying why. */
int lt_cli_error_models_parse(const char *verb, const char *list, int kinds[LT_MODEL_COUNT]);
/* What was measured: per variant (o->kinds order) si-f32 and is of it against is --model original. */
typedef struct lt_cli_models_result {
    lt_cli_display si[LT_MODEL_COUNT], is[LT_MODEL_COUNT], noise;
    int have_noise;
} lt_cli_models_result;

/* Measures and prints (res may be NULL); 0, or 1 after saying why. */
int lt_cli_error_models(lt_session *s, const lt_cli_error_models_opts *o, FILE *tx, lt_cli_models_result *res);
/* The result as an HTML section with the side-by-side images (for lutra report). */
void lt_cli_models_html(lt_text *h, const lt_cli_error_models_opts *o, const lt_cli_models_result *r);

#endif
