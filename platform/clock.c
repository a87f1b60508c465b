/* platform/clock.c: CLOCK_MONOTONIC, which NTP slews but never steps. */
#include "platform/clock.h"

#include <time.h>

uint64_t lt_clock_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

double lt_clock_ms_since(uint64_t t0_ns) { return (double)(lt_clock_ns() - t0_ns) * 1e-6; }
