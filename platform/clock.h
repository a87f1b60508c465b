/* platform/clock.h: a monotonic high-resolution clock. */
#ifndef LT_PLATFORM_CLOCK_H
#define LT_PLATFORM_CLOCK_H

#include <stdint.h>

uint64_t lt_clock_ns(void);
double lt_clock_ms_since(uint64_t t0_ns);

#endif
