/* tables/env_half.h: IEEE binary16 conversion (no hardware dependence: F16C is not assumed).
 * Float to half rounds to nearest even and saturates finite overflow to +-65504 instead of making
 * Inf, because no stored L map or dump may hold an Inf. NaN stays NaN. */
#ifndef LT_TABLES_ENV_HALF_H
#define LT_TABLES_ENV_HALF_H

#include <stdint.h>

uint16_t lt_half_from_float(float f);
float lt_half_to_float(uint16_t h);

#endif
