/* platform/dmath_log.c: log, log2 and log2f (platform/dmath.h; log2f is the double log2 rounded
 * once). log is fdlibm's e_log.c; log2 is FreeBSD's e_log2.c: the same log(1 + f) kernel with
 * f - f^2/2 split into a 21-bit head and a tail before scaling by 1/ln 2, so log2 of a power of
 * two is exact. */
#include "platform/dmath.h"

#include <math.h>

#include "platform/dmath_bits.h"

/* x = 2^k (1 + f) with sqrt(2)/2 <= 1 + f < sqrt(2), for finite x > 0 (subnormals too). */
static double split(double x, int *k)
{
    uint64_t u = lt_dm_bits(x);
    int e = 0;
    if (u < 0x0010000000000000ull) { /* subnormal: scale by 2^54 first */
        u = lt_dm_bits(x * 0x1p54);
        e = -54;
    }
    uint32_t hx = (uint32_t)(u >> 32);
    e += (int)(hx >> 20) - 1023;
    hx &= 0x000fffffu;
    uint32_t i = (hx + 0x95f64u) & 0x100000u; /* 1 when the mantissa is >= sqrt(2) */
    e += (int)(i >> 20);
    *k = e;
    u = ((uint64_t)(hx | (i ^ 0x3ff00000u)) << 32) | (u & 0xffffffffull);
    return lt_dm_from_bits(u) - 1.0;
}

/* The tail of log(1 + f) - (f - f^2/2) as s (f^2/2 + R), s = f / (2 + f) (fdlibm k_log.h). */
static double log1p_tail(double f)
{
    static const double Lg1 = 6.666666666666735130e-01, Lg2 = 3.999999999940941908e-01,
                        Lg3 = 2.857142874366239149e-01, Lg4 = 2.222219843214978396e-01,
                        Lg5 = 1.818357216161805012e-01, Lg6 = 1.531383769920937332e-01,
                        Lg7 = 1.479819860511658591e-01;
    double hfsq = 0.5 * f * f, s = f / (2.0 + f), z = s * s, w = z * z;
    double t1 = w * (Lg2 + w * (Lg4 + w * Lg6)), t2 = z * (Lg1 + w * (Lg3 + w * (Lg5 + w * Lg7)));
    return s * (hfsq + (t2 + t1));
}

/* NaN, -inf or +inf for the arguments the polynomial cannot take; 0 when x is finite and > 0. */
static int special(double x, double *out)
{
    if (x != x) { *out = x + x; return 1; }
    if (x == 0) { *out = -(double)INFINITY; return 1; }
    if (x < 0) { *out = (x - x) / (x - x); return 1; }
    if (x == (double)INFINITY) { *out = x; return 1; }
    return 0;
}

double lt_dm_log(double x)
{
    static const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    double out;
    if (special(x, &out)) return out;
    int k;
    double f = split(x, &k), dk = k, hfsq = 0.5 * f * f;
    return dk * ln2_hi - ((hfsq - (log1p_tail(f) + dk * ln2_lo)) - f);
}

double lt_dm_log2(double x)
{
    static const double ivln2hi = 0x1.71547652p+0, ivln2lo = 0x1.705fc2eefa2p-33; /* 1/ln 2 */
    double out;
    if (special(x, &out)) return out;
    int k;
    double f = split(x, &k), hfsq = 0.5 * f * f, r = log1p_tail(f);
    double hi = lt_dm_head(f - hfsq), lo = (f - hi) - hfsq + r;
    double val_hi = hi * ivln2hi, val_lo = (lo + hi) * ivln2lo + lo * ivln2hi;
    double y = k, w = y + val_hi;
    val_lo += (y - w) + val_hi;
    return val_lo + w;
}

float lt_dm_log2f(float x) { return (float)lt_dm_log2((double)x); }
