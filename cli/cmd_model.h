/* cli/cmd_model.h: the model and table verbs (`lutra eval`, `lutra tables ...`, `lutra furnace`)
 * and what they share (cmd_model_util.c). */
#ifndef LT_CLI_CMD_MODEL_H
#define LT_CLI_CMD_MODEL_H

#include <stddef.h>

#include "platform/threads.h"
#include "tables/lut.h"
#include "tables/lut_bake.h"

/* LT_CLI_COMMON_OPTS with designated initialisers (its "quiet" entry trips
 * -Wmissing-field-initializers under -Wextra). */
#define LT_MODEL_COMMON_OPTS(c)                                                                               \
    {"simd", LT_OPT_CHOICE, &(c)->simd, "B", "SIMD backend: scalar|sse2|avx2|neon (default: best)",           \
     .choices = "scalar|sse2|avx2|neon"},                                                                     \
        {"threads", LT_OPT_INT, &(c)->threads, "N", "worker threads (default: LUTRA_THREADS, else online cores)", .min = 1, .max = 256}, \
        {"quiet", LT_OPT_FLAG, &(c)->quiet, NULL, "no progress output", .dst2 = NULL}

int lt_cmd_tables_build(int argc, char **argv);
int lt_cmd_tables_info(int argc, char **argv);
int lt_cmd_tables_dump(int argc, char **argv);
int lt_cmd_tables_error(int argc, char **argv);
int lt_cmd_tables_fg(int argc, char **argv);
int lt_cmd_tables_fbound(int argc, char **argv);
int lt_cmd_tables_plan(int argc, char **argv);
int lt_cmd_tables_bake(int argc, char **argv);
int lt_cmd_tables_emit(int argc, char **argv);

/* A growing text buffer for CSV/SVG output, written atomically at the end. */
typedef struct lt_text {
    char *p;
    size_t n, cap;
    int oom;
} lt_text;
void lt_text_printf(lt_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Writes the buffer to path atomically (path "-" is stdout) and frees it. 0 or -1 (message printed). */
int lt_text_write(const char *verb, lt_text *t, const char *path);
void lt_text_free(lt_text *t);

/* Parses a resolution option: "N" (mu and s), "MUxS", or "mu=32,s=32,r=16,g=16" into res[]
 * (0 = default). Returns 0, or -1 after printing an error naming --res. */
int lt_model_parse_res(const char *verb, const char *s, int res[4]);
/* Parses a fixed-parameter list "r=0.04,g=0" into fixed[] and a mask of the fixed params. */
int lt_model_parse_fixed(const char *verb, const char *s, float fixed[4], int *mask);
/* Bakes the full-axis table of every quantity (indexed by lt_tab_quantity) in one format.
 * Prints why on failure. */
int lt_model_bake_all(const char *verb, lt_tab t[LT_TQ_COUNT], lt_tab_format f, const int res[4], int remap, lt_pool *pool);
void lt_model_free_all(lt_tab t[LT_TQ_COUNT]);
/* The double values of one spec (lt_tab_bake_values), freshly allocated; NULL after saying why
 * on stderr ("lutra VERB: baking Q failed: ..."). Free with lt_free. */
double *lt_model_bake_values(const char *verb, const lt_tab_spec *sp, lt_pool *pool);
/* mkdir -p of one level (DIR may exist). 0 or -1 (message printed). */
int lt_model_mkdir(const char *verb, const char *dir);

#endif
