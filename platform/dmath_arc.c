/* platform/dmath_arc.c: asin, acos and atan2 (platform/dmath.h), fdlibm's algorithms: a rational
 * approximation of asin on [0, 0.5] (acos and asin near 1 through asin(sqrt((1 - x)/2))), and
 * atan by argument reduction to four breakpoints (7/16, 11/16, 19/16, 39/16) and one polynomial. */
#include "platform/dmath.h"

#include <math.h>

#include "platform/dmath_bits.h"

static const double pi = 3.14159265358979311600e+00, pio2_hi = 1.57079632679489655800e+00,
                    pio2_lo = 6.12323399573676603587e-17, pio4_hi = 7.85398163397448278999e-01,
                    pi_lo = 1.2246467991473531772e-16;

/* (asin(x) - x) / x^3 as p / q in z = x^2 on [0, 0.25]: returns p / q (the caller's r). */
static double asin_r(double z)
{
    static const double pS0 = 1.66666666666666657415e-01, pS1 = -3.25565818622400915405e-01,
                        pS2 = 2.01212532134862925881e-01, pS3 = -4.00555345006794114027e-02,
                        pS4 = 7.91534994289814532176e-04, pS5 = 3.47933107596021167570e-05,
                        qS1 = -2.40339491173441421878e+00, qS2 = 2.02094576023350569471e+00,
                        qS3 = -6.88283971605453293030e-01, qS4 = 7.70381505559019352791e-02;
    double p = z * (pS0 + z * (pS1 + z * (pS2 + z * (pS3 + z * (pS4 + z * pS5)))));
    double q = 1.0 + z * (qS1 + z * (qS2 + z * (qS3 + z * qS4)));
    return p / q;
}

static double absd(double x) { return lt_dm_from_bits(lt_dm_bits(x) & 0x7fffffffffffffffull); }

double lt_dm_asin(double x)
{
    uint32_t ix = lt_dm_hi(x) & 0x7fffffffu;
    if (ix >= 0x3ff00000u) { /* |x| >= 1 */
        if (absd(x) == 1.0) return x * pio2_hi + x * pio2_lo;
        return (x - x) / (x - x); /* NaN (also for NaN in) */
    }
    if (ix < 0x3fe00000u) { /* |x| < 0.5 */
        if (ix < 0x3e500000u) return x; /* |x| < 2^-26: x^3/6 is below half an ulp */
        return x + x * asin_r(x * x);
    }
    double t = (1.0 - absd(x)) * 0.5, s = sqrt(t), r = asin_r(t), v;
    if (ix >= 0x3fef3333u) { /* |x| > 0.975 */
        v = pio2_hi - (2.0 * (s + s * r) - pio2_lo);
    } else { /* sqrt(t) as a 21-bit head w plus the correction c, for a last-bit-accurate 2 s */
        double w = lt_dm_head(s), c = (t - w * w) / (s + w);
        double p = 2.0 * s * r - (pio2_lo - 2.0 * c), q = pio4_hi - 2.0 * w;
        v = pio4_hi - (p - q);
    }
    return x < 0 ? -v : v;
}

double lt_dm_acos(double x)
{
    uint32_t hx = lt_dm_hi(x), ix = hx & 0x7fffffffu;
    if (ix >= 0x3ff00000u) { /* |x| >= 1 */
        if (x == 1.0) return 0.0;
        if (x == -1.0) return pi + 2.0 * pio2_lo;
        return (x - x) / (x - x);
    }
    if (ix < 0x3fe00000u) { /* |x| < 0.5 */
        if (ix <= 0x3c600000u) return pio2_hi + pio2_lo;
        return pio2_hi - (x - (pio2_lo - x * asin_r(x * x)));
    }
    if (hx >> 31) { /* x < -0.5: pi - 2 asin(sqrt((1 + x)/2)) */
        double z = (1.0 + x) * 0.5, s = sqrt(z), w = asin_r(z) * s - pio2_lo;
        return pi - 2.0 * (s + w);
    }
    double z = (1.0 - x) * 0.5, s = sqrt(z), df = lt_dm_head(s), c = (z - df * df) / (s + df);
    double w = asin_r(z) * s + c;
    return 2.0 * (df + w);
}

/* atan(x) for x >= 0 (fdlibm s_atan.c). */
static double atan_pos(double x)
{
    static const double atanhi[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                                     9.82793723247329054082e-01, 1.57079632679489655800e+00};
    static const double atanlo[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                                     1.39033110312309984516e-17, 6.12323399573676603587e-17};
    static const double aT[11] = {3.33333333333329318027e-01, -1.99999999998764832476e-01,
                                  1.42857142725034663711e-01, -1.11111104054623557880e-01,
                                  9.09088713343650656196e-02, -7.69187620504482999495e-02,
                                  6.66107313738753120669e-02, -5.83357013379057348645e-02,
                                  4.97687799461593236017e-02, -3.65315727442169155270e-02,
                                  1.62858201153657823623e-02};
    uint32_t ix = lt_dm_hi(x);
    int id;
    if (ix >= 0x44100000u) return atanhi[3] + atanlo[3]; /* x >= 2^66 (and +inf) */
    if (ix < 0x3fdc0000u) { /* x < 7/16 */
        if (ix < 0x3e400000u) return x; /* x < 2^-27 */
        id = -1;
    } else if (ix < 0x3ff30000u) { /* x < 19/16 */
        if (ix < 0x3fe60000u) { id = 0; x = (2.0 * x - 1.0) / (2.0 + x); }
        else { id = 1; x = (x - 1.0) / (x + 1.0); }
    } else if (ix < 0x40038000u) { /* x < 39/16 */
        id = 2;
        x = (x - 1.5) / (1.0 + 1.5 * x);
    } else {
        id = 3;
        x = -1.0 / x;
    }
    double z = x * x, w = z * z;
    double s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
    double s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
    if (id < 0) return x - x * (s1 + s2);
    return atanhi[id] - ((x * (s1 + s2) - atanlo[id]) - x);
}

double lt_dm_atan2(double y, double x)
{
    if (x != x || y != y) return x + y;
    int m = (int)((lt_dm_hi(y) >> 31) | ((lt_dm_hi(x) >> 30) & 2)); /* 2 * sign(x) + sign(y) */
    double ay = absd(y), ax = absd(x);
    const double inf = (double)INFINITY;
    if (y == 0) return m == 0 || m == 1 ? y : m == 2 ? pi + pi_lo : -pi - pi_lo;
    if (x == 0) return m & 1 ? -pio2_hi - pio2_lo : pio2_hi + pio2_lo;
    if (ax == inf) {
        if (ay == inf) {
            double q = m & 2 ? 3.0 * pio4_hi : pio4_hi;
            return m & 1 ? -q : q;
        }
        double q = m & 2 ? pi + pi_lo : 0.0;
        return m & 1 ? -q : q;
    }
    if (ay == inf) return m & 1 ? -pio2_hi - pio2_lo : pio2_hi + pio2_lo;
    int k = (int)((lt_dm_hi(ay) >> 20) & 0x7ffu) - (int)((lt_dm_hi(ax) >> 20) & 0x7ffu);
    double z;
    if (k > 60) { z = pio2_hi + 0.5 * pi_lo; m &= 1; } /* |y/x| > 2^60 */
    else if ((m & 2) && k < -60) z = 0.0;             /* |y/x| < 2^-60, x < 0 */
    else z = atan_pos(ay / ax);
    switch (m) {
    case 0: return z;
    case 1: return -z;
    case 2: return pi - (z - pi_lo);
    default: return (z - pi_lo) - pi;
    }
}

/* The float forms the prefilter calls per sample: the double function, rounded once. */
float lt_dm_acosf(float x) { return (float)lt_dm_acos((double)x); }
float lt_dm_atan2f(float y, float x) { return (float)lt_dm_atan2((double)y, (double)x); }
