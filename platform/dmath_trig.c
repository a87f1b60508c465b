/* platform/dmath_trig.c: sin, cos and tan (platform/dmath.h): fdlibm's kernels on [-pi/4, pi/4]
 * after a Cody-Waite reduction by pi/2 in up to three 33-bit parts (151 bits of pi/2). */
#include "platform/dmath.h"

#include "platform/dmath_bits.h"

#define PIO4 7.85398163397448278999e-01
#define INVPIO2 6.36619772367581382433e-01
static const double pio2_1 = 1.57079632673412561417e+00,  /* first 33 bits of pi/2 */
    pio2_1t = 6.07710050650619224932e-11,                 /* pi/2 - pio2_1 */
    pio2_2 = 6.07710050630396597660e-11,                  /* next 33 bits */
    pio2_2t = 2.02226624879595063154e-21,                 /* pi/2 - (pio2_1 + pio2_2) */
    pio2_3 = 2.02226624871116645580e-21,                  /* next 33 bits */
    pio2_3t = 8.47842766036889956997e-32;                 /* pi/2 - (pio2_1 + pio2_2 + pio2_3) */

static int expo(double x) { return (int)((lt_dm_hi(x) >> 20) & 0x7ffu); }

/* x = n pi/2 + (y0 + y1), |y0 + y1| <= ~pi/4; returns n mod 4 (fdlibm's medium-size case of
 * __ieee754_rem_pio2). For |x| <= 2^20, n has at most 20 bits, so n times each 33-bit part is
 * exact and x - n pio2_1 is exact (Sterbenz); a further part of pi/2 is subtracted only when
 * the result has cancelled by more than 16 (then 49) bits, which keeps ~85 good bits in y0 + y1
 * wherever x lies. The branches depend on the values only, so they too are the same everywhere. */
static int reduce(double x, double *y0, double *y1)
{
    if (x >= -PIO4 && x <= PIO4) {
        *y0 = x;
        *y1 = 0;
        return 0;
    }
    const double shift = 0x1.8p52; /* adding and removing it rounds to an integer (ties to even) */
    double fn = (x * INVPIO2 + shift) - shift;
    double r = x - fn * pio2_1, w = fn * pio2_1t, t;
    int j = expo(x);
    *y0 = r - w;
    if (j - expo(*y0) > 16) {
        t = r;
        w = fn * pio2_2;
        r = t - w;
        w = fn * pio2_2t - ((t - r) - w);
        *y0 = r - w;
        if (j - expo(*y0) > 49) {
            t = r;
            w = fn * pio2_3;
            r = t - w;
            w = fn * pio2_3t - ((t - r) - w);
            *y0 = r - w;
        }
    }
    *y1 = (r - *y0) - w;
    return (int)((int64_t)fn & 3);
}

/* fdlibm __kernel_sin: sin(x + y), |x| <= pi/4, y the tail of x. */
static double ksin(double x, double y)
{
    static const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                        S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                        S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
    double z = x * x, v = z * x, r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

/* fdlibm __kernel_cos (FreeBSD's, with the exact 1 - z/2 split): cos(x + y), |x| <= pi/4. */
static double kcos(double x, double y)
{
    static const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                        C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                        C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
    double z = x * x, w = z * z;
    double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    double hz = 0.5 * z;
    w = 1.0 - hz;
    return w + (((1.0 - w) - hz) + (z * r - x * y));
}

static int finite(double x) { return (lt_dm_hi(x) & 0x7ff00000u) != 0x7ff00000u; }

double lt_dm_sin(double x)
{
    if (!finite(x)) return x - x;
    double y0, y1;
    switch (reduce(x, &y0, &y1)) {
    case 0: return ksin(y0, y1);
    case 1: return kcos(y0, y1);
    case 2: return -ksin(y0, y1);
    default: return -kcos(y0, y1);
    }
}

double lt_dm_cos(double x)
{
    if (!finite(x)) return x - x;
    double y0, y1;
    switch (reduce(x, &y0, &y1)) {
    case 0: return kcos(y0, y1);
    case 1: return -ksin(y0, y1);
    case 2: return -kcos(y0, y1);
    default: return ksin(y0, y1);
    }
}

double lt_dm_tan(double x)
{
    if (!finite(x)) return x - x;
    double y0, y1;
    int n = reduce(x, &y0, &y1);
    double s = ksin(y0, y1), c = kcos(y0, y1);
    return (n & 1) ? -c / s : s / c;
}
