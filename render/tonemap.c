/* render/tonemap.c: exposure, the filmic curve, sRGB, 8-bit, and its exact table (render/tonemap.h). */
#include "render/tonemap.h"

#include <math.h>
#include <string.h>


#define HA 0.15
#define HB 0.50
#define HC 0.10
#define HD 0.20
#define HE 0.02
#define HF 0.30

static double hable(double x) { return (x * (HA * x + HC * HB) + HD * HE) / (x * (HA * x + HB) + HD * HF) - HE / HF; }

double lt_tonemap_filmic(double x)
{
    if (!(x > 0)) return 0; /* NaN, negative, zero */
    if (isinf(x)) return 1;
    /* beyond 1e150 the quadratic terms would overflow; the curve is 1 to double precision there */
    if (x > 1e150) return 1;
    double t = 2.0 * x, v;
    if (t < 2.0) {
        v = hable(t) / (1.0 - HE / HF);
    } else {
        /* 1 - v directly: h = 1 - E/F - u with u = (B(1-C) t + D(F-E)) / (t(At + B) + DF), so the
         * result is 1 - u / (1 - E/F), which stays monotonic in double where v -> 1 (the direct
         * quotient wobbles by an ulp there) */
        double u = (HB * (1.0 - HC) * t + HD * (HF - HE)) / (t * (HA * t + HB) + HD * HF);
        v = 1.0 - u / (1.0 - HE / HF);
    }
    if (v < 0) v = 0; /* rounding near 0: h(0) cancels to about 1e-17 */
    if (v > 1) v = 1;
    return v;
}

double lt_tonemap_srgb_oetf(double v)
{
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

double lt_tonemap_srgb_eotf(double v)
{
    if (!(v > 0)) return 0;
    if (v >= 1) return 1;
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static double scale_of(double exposure) { return isfinite(exposure) ? exp2(exposure) : 1.0; }

static uint8_t to8(double x, double scale)
{
    double v = lt_tonemap_srgb_oetf(lt_tonemap_filmic(x * scale));
    int q = (int)(v * 255.0 + 0.5);
    return (uint8_t)(q < 0 ? 0 : q > 255 ? 255 : q);
}

uint8_t lt_tonemap_to_srgb8(double x, double exposure) { return to8(x, scale_of(exposure)); }

static float float_of(uint32_t b)
{
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

/* to8 is non-decreasing in x (exposure, filmic, OETF and rounding all are), so over the floats it
 * is a step function with at most 255 steps: thr[q] is the smallest positive float with
 * to8 >= q, found by bisection over the bit patterns of the positive floats (ordered like their
 * values), and to8(x) is the number of steps at or below x: the very value of the double chain,
 * for every float, at 8 compares instead of a pow(). Entries past 255 are NaN (no compare holds). */
void lt_tonemap_lut_make(lt_tonemap_lut *t, double exposure)
{
    double e = scale_of(exposure);
    for (int q = 0; q < LT_TONEMAP_LUT_N; q++) t->thr[q] = NAN;
    uint32_t lo = 1; /* the thresholds ascend, so each search starts where the last one ended */
    for (int q = 1; q <= 255; q++) {
        uint32_t a = lo, b = 0x7f800000u; /* +Inf maps to 255 */
        while (a < b) {
            uint32_t m = a + (b - a) / 2;
            if (to8(float_of(m), e) >= q) b = m;
            else a = m + 1;
        }
        t->thr[q] = float_of(a);
        lo = a;
    }
    /* the count at the first float of each bucket of 2^16 bit patterns: a lookup starts there and
     * steps over the (rare) thresholds inside its bucket */
    for (uint32_t i = 0; i < 32768; i++) {
        float x = float_of(i << 16);
        unsigned c = 0;
        if (x > 0)
            for (unsigned s = 128; s; s >>= 1)
                if (x >= t->thr[c + s]) c += s;
        t->bucket[i] = (uint8_t)c;
    }
    /* how many thresholds one bucket can hold past its first float: the apply's step count */
    /* (the thresholds ascend, so those of one bucket are consecutive) */
    t->steps = 0;
    uint32_t run_bucket = 0xffffffffu;
    int run = 0;
    for (int q = 1; q <= 255; q++) {
        uint32_t b;
        memcpy(&b, &t->thr[q], sizeof b);
        if ((b & 0xffffu) == 0 || b >= 0x7f800000u) continue; /* a bucket's first float: in bucket[] */
        run = (b >> 16) == run_bucket ? run + 1 : 1;
        run_bucket = b >> 16;
        if (run > t->steps) t->steps = run;
    }
}

/* Rows of pixels: one step (every exposure tried) as a constant the compiler unrolls, else the
 * table's count. */
static inline void rgba8_rows(const uint8_t *bucket, const float *thr, int steps, const float *rgba, int n, uint8_t *dst)
{
    for (int i = 0; i < n; i++) {
        const uint8_t px[4] = {(uint8_t)lt_tonemap_lut_lookup(bucket, thr, steps, rgba[4 * i]),
                               (uint8_t)lt_tonemap_lut_lookup(bucket, thr, steps, rgba[4 * i + 1]),
                               (uint8_t)lt_tonemap_lut_lookup(bucket, thr, steps, rgba[4 * i + 2]), 255};
        memcpy(dst + 4 * i, px, 4);
    }
}

void lt_tonemap_lut_rgba8(const lt_tonemap_lut *t, const float *rgba, int n, uint8_t *dst)
{
    if (t->steps == 1)
        rgba8_rows(t->bucket, t->thr, 1, rgba, n, dst);
    else
        rgba8_rows(t->bucket, t->thr, t->steps, rgba, n, dst);
}
