/* platform/dmath_bits.h: the representation access platform/dmath_*.c share (internal). */
#ifndef LT_PLATFORM_DMATH_BITS_H
#define LT_PLATFORM_DMATH_BITS_H

#include <stdint.h>
#include <string.h>

static inline uint64_t lt_dm_bits(double x)
{
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    return u;
}

static inline double lt_dm_from_bits(uint64_t u)
{
    double x;
    memcpy(&x, &u, sizeof x);
    return x;
}

/* The high 32 bits (sign, exponent, top 20 mantissa bits), as fdlibm's GET_HIGH_WORD. */
static inline uint32_t lt_dm_hi(double x) { return (uint32_t)(lt_dm_bits(x) >> 32); }

/* x with its low 32 mantissa bits cleared: a 21-bit head whose square is exact. */
static inline double lt_dm_head(double x) { return lt_dm_from_bits(lt_dm_bits(x) & 0xffffffff00000000ull); }

#endif
