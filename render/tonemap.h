/* render/tonemap.h: linear HDR -> display 8-bit, for the frame's display buffer, PNG output and
 * the rgb565/rgba8888 dumps (io/tonemap.h writes the files).
 *
 *   v = exposure scale 2^E * x  ->  filmic(v)  ->  sRGB OETF  ->  round(255 * .)
 *
 * The filmic curve is Hable's "Uncharted 2" rational curve h(x) with an exposure bias of 2,
 * normalised by its asymptote h(inf) = 1 - E/F instead of by a white point:
 *   filmic(x) = h(2x) / (1 - E/F),  h(x) = (x(Ax + CB) + DE) / (x(Ax + B) + DF) - E/F,
 *   A = 0.15, B = 0.50, C = 0.10, D = 0.20, E = 0.02, F = 0.30.
 * Why this one: it maps 0 to 0 exactly, is strictly increasing on [0, inf) and stays below 1 for
 * every finite input, so it never clips and highlights keep their ordering (ACES-fitted curves
 * overshoot 1 near x = 7 and need a clamp, which flattens them). docs/outputs.md has the numbers.
 * NaN and negative inputs give 0; +Inf gives 1. Everything is evaluated in double. */
#ifndef LT_RENDER_TONEMAP_H
#define LT_RENDER_TONEMAP_H

#include <stdint.h>
#include <string.h>

/* The curve alone: [0, inf] -> [0, 1]; NaN and x <= 0 -> 0. */
double lt_tonemap_filmic(double x);
/* sRGB OETF (IEC 61966-2-1) of v clamped to [0, 1]; NaN -> 0. */
double lt_tonemap_srgb_oetf(double v);
/* Inverse of the OETF (sRGB-encoded [0,1] -> linear [0,1]). */
double lt_tonemap_srgb_eotf(double v);
/* The whole chain for one linear value: exposure, filmic, sRGB, round to 0..255. */
uint8_t lt_tonemap_to_srgb8(double x, double exposure);

/* The whole chain as a table for one exposure: the float thresholds of the 255 steps of the
 * 8-bit result, so lt_tonemap_lut_apply(t, x) == lt_tonemap_to_srgb8(x, exposure) for every float
 * x (test_tonemap_lut) at a table load and a compare instead of a pow(). Making one costs about
 * 8000 evaluations of the chain. 33 KB: allocate it, or keep it static, on small stacks. */
#define LT_TONEMAP_LUT_N 384 /* the make's binary search reads thr[255 + 128] */
typedef struct lt_tonemap_lut {
    float thr[LT_TONEMAP_LUT_N]; /* [q]: smallest float with result >= q (q = 1..255); NaN elsewhere */
    uint8_t bucket[32768];       /* the result at the first positive float of each 2^16 bit patterns */
    int steps;                   /* the most thresholds inside one bucket (1 for every exposure tried) */
} lt_tonemap_lut;
void lt_tonemap_lut_make(lt_tonemap_lut *t, double exposure);
/* The lookup with the table's pieces as arguments: lt_tonemap_lut_rgba8 passes them in locals
 * and a constant step count (the byte stores it makes could alias t's fields, and reloading them
 * per value cost more than the lookup). Branch-free but for a loop of a fixed count: a
 * data-dependent loop mispredicted often enough to cost more than the arithmetic
 * (docs/render.md). */
static inline unsigned lt_tonemap_lut_lookup(const uint8_t *bucket, const float *thr, int steps, float x)
{
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    /* positive, +Inf included; zero, negatives and NaN give 0 */
    const unsigned ok = b - 1u < 0x7f800000u;
    unsigned c = bucket[(b >> 16) & 0x7fffu];
    for (int k = 0; k < steps; k++) c += x >= thr[c + 1]; /* thr[256] is NaN: stops at 255 */
    return ok ? c : 0u;
}
/* Inline: the display buffer applies it to every channel of every pixel. */
static inline uint8_t lt_tonemap_lut_apply(const lt_tonemap_lut *t, float x)
{
    return (uint8_t)lt_tonemap_lut_lookup(t->bucket, t->thr, t->steps, x);
}

/* n RGBA float pixels to 8-bit sRGB RGBA (alpha 255), each channel lt_tonemap_lut_apply. */
void lt_tonemap_lut_rgba8(const lt_tonemap_lut *t, const float *rgba, int n, uint8_t *dst);

#endif
