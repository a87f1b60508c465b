/* render/model_kind.c: the diffuse variants of render/material.h, named and weighted once for
 * every path (is, fis, the si bakes) and every verb. */
#include <string.h>

#include "render/material.h"
#include "shading/model.h"
#include "tables/fbound.h"

static const char *const names[LT_MODEL_COUNT] = {"original", "reduced", "bound", "albedo"};

const char *lt_model_kind_name(lt_model_kind k) { return (unsigned)k < LT_MODEL_COUNT ? names[k] : NULL; }

int lt_model_kind_parse(const char *name)
{
    for (int k = 0; name && k < LT_MODEL_COUNT; k++)
        if (strcmp(name, names[k]) == 0) return k;
    return -1;
}

int lt_model_kind_out_g(lt_model_kind k) { return k == LT_MODEL_ALBEDO || k == LT_MODEL_ORIGINAL; }
int lt_model_kind_in_g(lt_model_kind k) { return k == LT_MODEL_ORIGINAL; }

double lt_model_kind_weight(lt_model_kind k, double r, double g)
{
    switch (k) {
    case LT_MODEL_REDUCED: return lt_model_diffuse_weight_d(g);
    case LT_MODEL_BOUND: return lt_fbound(r, g);
    default: return 1.0;
    }
}
