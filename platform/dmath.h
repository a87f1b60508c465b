/* platform/dmath.h: deterministic elementary functions for the table and environment bakes.
 *
 * Why: si-fixed must give the same bytes on every target from the target's own table build, and
 * the bake calls transcendental functions whose libm implementations differ in the last bits
 * between targets (i386 glibc: x87-based atan2f, acosf, sin, cos, acos, asin, atan2, log, log2 differ
 * from x86-64 / aarch64 / armv7 on 0.03 % to 16 % of arguments; docs/si-fixed.md). These use only
 * IEEE + - * / sqrt and bit manipulation of the representation, which every target rounds the
 * same way (the build has -ffp-contract=off; i386 uses SSE2), so each result is the same double on
 * every target. Algorithms: fdlibm's (Sun Microsystems, freely redistributable; the FreeBSD
 * msun versions), with its Cody-Waite reduction by pi/2 in up to three parts for sin, cos, tan.
 *
 * Accuracy (tests/core/test_dmath.c measures it against libm in long double): within 1 ulp of
 * the exact result for sin, cos, asin, acos, log, log2 (measured max 0.74 to 0.83), 2 ulp for atan2
 * (y / x is rounded first; 1.41) and tan (sin / cos; 1.94), for |x| <= 2^20 in sin, cos, tan
 * (beyond that the reduction loses bits; the bakes stay below 100).
 * The float functions evaluate the double ones and round once: within half a float ulp plus
 * 2^-29 (measured 0.500).
 * Special values follow C99 Annex F where the bakes can meet them: log(0) = -inf, log(x < 0) and
 * acos(|x| > 1) = NaN, atan2 of signed zeros and infinities by quadrant, NaN in -> NaN out. */
#ifndef LT_PLATFORM_DMATH_H
#define LT_PLATFORM_DMATH_H

double lt_dm_sin(double x);
double lt_dm_cos(double x);
double lt_dm_tan(double x);
double lt_dm_asin(double x);
double lt_dm_acos(double x);
double lt_dm_atan2(double y, double x);
double lt_dm_log(double x);
double lt_dm_log2(double x);

float lt_dm_log2f(float x);
float lt_dm_acosf(float x);
float lt_dm_atan2f(float y, float x);

#endif
