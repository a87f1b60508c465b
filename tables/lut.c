/* tables/lut.c: table storage, quantization and the scalar reference sampler. */
#include "tables/lut.h"

#include <math.h>
#include <string.h>

#include "platform/mem.h"

static const char *const fmt_names[LT_TAB_FORMATS] = {"f32", "f16", "u16", "u8"};
static const char *const q_names[LT_TQ_COUNT] = {"E", "Eavg", "Favg", "Ess", "D0", "Espec0avg"};
static const char *const p_names[LT_P_COUNT] = {"mu", "s", "r", "g"};

const char *lt_tab_format_name(lt_tab_format f) { return (unsigned)f < LT_TAB_FORMATS ? fmt_names[f] : "?"; }
const char *lt_tab_quantity_name(int q) { return (unsigned)q < LT_TQ_COUNT ? q_names[q] : "?"; }
const char *lt_tab_param_name(int p) { return (unsigned)p < LT_P_COUNT ? p_names[p] : "?"; }

static int lower_eq(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        char x = *a >= 'A' && *a <= 'Z' ? (char)(*a - 'A' + 'a') : *a;
        char y = *b >= 'A' && *b <= 'Z' ? (char)(*b - 'A' + 'a') : *b;
        if (x != y) return 0;
    }
    return *a == *b;
}

int lt_tab_format_parse(const char *s)
{
    if (!s) return -1;
    for (int i = 0; i < LT_TAB_FORMATS; i++)
        if (lower_eq(s, fmt_names[i])) return i;
    if (lower_eq(s, "unorm16")) return LT_TAB_U16;
    if (lower_eq(s, "unorm8")) return LT_TAB_U8;
    return -1;
}

int lt_tab_quantity_parse(const char *s)
{
    if (!s) return -1;
    for (int i = 0; i < LT_TQ_COUNT; i++)
        if (lower_eq(s, q_names[i])) return i;
    return -1;
}

size_t lt_tab_format_size(lt_tab_format f)
{
    switch (f) {
    case LT_TAB_F32: return 4;
    case LT_TAB_F16:
    case LT_TAB_U16: return 2;
    case LT_TAB_U8: return 1;
    default: return 0;
    }
}

int lt_tab_alloc(lt_tab *t, int quantity, lt_tab_format format, int ndims, const lt_tab_axis *axes)
{
    memset(t, 0, sizeof *t);
    t->scale = 1.0f;
    if (ndims < 1 || ndims > LT_TAB_MAX_DIMS || (unsigned)format >= LT_TAB_FORMATS || (unsigned)quantity >= LT_TQ_COUNT)
        return -1;
    size_t count = 1;
    for (int d = 0; d < ndims; d++) {
        if (axes[d].res < 2 || axes[d].res > 65535 || (unsigned)axes[d].param >= LT_P_COUNT ||
            (unsigned)axes[d].map > LT_MAP_SQUARE_HI || !(axes[d].hi > axes[d].lo))
            return -1;
        if (lt_size_mul(count, (size_t)axes[d].res, &count) != 0) return -1;
    }
    size_t bytes;
    if (lt_size_mul(count, lt_tab_format_size(format), &bytes) != 0 || bytes > ((size_t)1 << 31)) return -1;
    void *p = lt_malloc_aligned(bytes, 64);
    if (!p) return -1;
    memset(p, 0, bytes);
    t->quantity = quantity;
    t->format = format;
    t->ndims = ndims;
    size_t st = 1;
    for (int d = 0; d < ndims; d++) {
        t->axis[d] = axes[d];
        t->stride[d] = st;
        st *= (size_t)axes[d].res;
    }
    t->count = count;
    t->bytes = bytes;
    t->data = p;
    return 0;
}

void lt_tab_free(lt_tab *t)
{
    if (t->data) lt_free_aligned(t->data);
    t->data = NULL;
    t->count = t->bytes = 0;
}

double lt_tab_node(const lt_tab_axis *a, int i)
{
    double u = (double)i / (double)(a->res - 1);
    if (i >= a->res - 1) return a->hi; /* exact end points */
    if (i <= 0) return a->lo;
    if (a->map == LT_MAP_SQUARE_HI) return a->hi - ((double)a->hi - a->lo) * (1.0 - u) * (1.0 - u);
    if (a->map == LT_MAP_SQUARE) u *= u;
    return a->lo + ((double)a->hi - a->lo) * u;
}

float lt_tab_coord(const lt_tab_axis *a, float x)
{
    float u = (x - a->lo) / (a->hi - a->lo);
    if (!(u > 0.0f)) u = 0.0f; /* NaN too */
    if (u > 1.0f) u = 1.0f;
    if (a->map == LT_MAP_SQUARE) u = sqrtf(u);
    else if (a->map == LT_MAP_SQUARE_HI) u = 1.0f - sqrtf(1.0f - u);
    return u * (float)(a->res - 1);
}

/* ---- half ---- */

uint16_t lt_tab_half_from_float(float f)
{
    uint32_t x;
    memcpy(&x, &f, 4);
    uint32_t sign = (x >> 16) & 0x8000u, ax = x & 0x7fffffffu;
    if (ax > 0x7f800000u) return (uint16_t)(sign | 0x7e00u);                   /* NaN */
    if (ax >= 0x477ff000u) return (uint16_t)(sign | 0x7bffu);                  /* >= 65520 rounds up: saturate */
    if (ax < 0x38800000u) {                                                    /* subnormal half or 0 */
        if (ax < 0x33000000u) return (uint16_t)sign;                           /* < 2^-25: rounds to 0 */
        uint32_t m = (ax & 0x7fffffu) | 0x800000u;
        int e = (int)(ax >> 23);                                               /* 102..112 */
        int shift = 126 - e;                                                   /* 14..24 */
        uint32_t h = m >> shift, rem = m & ((1u << shift) - 1u), half = 1u << (shift - 1);
        if (rem > half || (rem == half && (h & 1u))) h++;
        return (uint16_t)(sign | h);
    }
    uint32_t h = ((ax - 0x38000000u) >> 13), rem = ax & 0x1fffu;
    if (rem > 0x1000u || (rem == 0x1000u && (h & 1u))) h++;
    if (h > 0x7bffu) h = 0x7bffu;
    return (uint16_t)(sign | h);
}

float lt_tab_half_to_float(uint16_t h)
{
    uint32_t sign = (uint32_t)(h & 0x8000u) << 16, e = (h >> 10) & 0x1fu, m = h & 0x3ffu, x;
    if (e == 0) {
        if (m == 0) x = sign;
        else {
            float f = (float)m * (1.0f / 16777216.0f); /* m * 2^-24 */
            memcpy(&x, &f, 4);
            x |= sign;
        }
    } else if (e == 31) x = sign | 0x7f800000u | (m << 13);
    else x = sign | ((e + 112u) << 23) | (m << 13);
    float f;
    memcpy(&f, &x, 4);
    return f;
}

/* ---- quantize ---- */

static float dec(const lt_tab *t, size_t i)
{
    switch (t->format) {
    case LT_TAB_F32: return ((const float *)t->data)[i];
    case LT_TAB_F16: return lt_tab_half_to_float(((const uint16_t *)t->data)[i]);
    case LT_TAB_U16: return (float)((const uint16_t *)t->data)[i] * (1.0f / 65535.0f);
    case LT_TAB_U8: return (float)((const uint8_t *)t->data)[i] * (1.0f / 255.0f);
    default: return 0.0f;
    }
}

float lt_tab_get(const lt_tab *t, size_t i) { return t->offset + t->scale * dec(t, i); }

double lt_tab_lsb(const lt_tab *t)
{
    switch (t->format) {
    case LT_TAB_F32: return t->scale * ldexp(1.0, -24);
    case LT_TAB_F16: return t->scale * ldexp(1.0, -11);
    case LT_TAB_U16: return t->scale / 65535.0;
    case LT_TAB_U8: return t->scale / 255.0;
    default: return 0.0;
    }
}

void lt_tab_store(lt_tab *t, const double *v, int remap)
{
    double lo = 0.0, hi = 1.0;
    if (remap && t->count) {
        lo = hi = v[0];
        for (size_t i = 1; i < t->count; i++) {
            if (v[i] < lo) lo = v[i];
            if (v[i] > hi) hi = v[i];
        }
        if (!(hi > lo)) hi = lo + 1.0;
        t->offset = (float)lo;
        t->scale = (float)(hi - lo);
        /* Decode in float must reach both ends: recompute the range from the float pair. */
        lo = t->offset;
        hi = (double)t->offset + t->scale;
    } else {
        t->offset = 0.0f;
        t->scale = 1.0f;
    }
    double inv = 1.0 / ((double)t->scale);
    for (size_t i = 0; i < t->count; i++) {
        double x = (v[i] - t->offset) * inv;
        if (!(x == x)) x = 0.0;
        switch (t->format) {
        case LT_TAB_F32: ((float *)t->data)[i] = (float)x; break;
        case LT_TAB_F16: ((uint16_t *)t->data)[i] = lt_tab_half_from_float((float)x); break;
        case LT_TAB_U16:
            x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
            ((uint16_t *)t->data)[i] = (uint16_t)floor(x * 65535.0 + 0.5);
            break;
        case LT_TAB_U8:
            x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
            ((uint8_t *)t->data)[i] = (uint8_t)floor(x * 255.0 + 0.5);
            break;
        default: break;
        }
    }
    (void)hi;
}

/* ---- sample ---- */

float lt_tab_sample(const lt_tab *t, const float *x, lt_tab_filter filter)
{
    if (!t->data || t->ndims < 1) return 0.0f;
    size_t i0[LT_TAB_MAX_DIMS] = {0};
    float f[LT_TAB_MAX_DIMS] = {0};
    for (int d = 0; d < t->ndims; d++) {
        float u = lt_tab_coord(&t->axis[d], x[d]);
        if (filter == LT_TAB_NEAREST) {
            i0[d] = (size_t)(u + 0.5f);
            if (i0[d] > (size_t)(t->axis[d].res - 1)) i0[d] = (size_t)(t->axis[d].res - 1);
            f[d] = 0.0f;
        } else {
            int i = (int)u;
            if (i > t->axis[d].res - 2) i = t->axis[d].res - 2;
            i0[d] = (size_t)i;
            f[d] = u - (float)i;
        }
    }
    if (filter == LT_TAB_NEAREST) {
        size_t idx = 0;
        for (int d = 0; d < t->ndims; d++) idx += i0[d] * t->stride[d];
        return lt_tab_get(t, idx);
    }
    float sum = 0.0f;
    int corners = 1 << t->ndims;
    for (int c = 0; c < corners; c++) {
        size_t idx = 0;
        float w = 1.0f;
        for (int d = 0; d < t->ndims; d++) {
            int hi = (c >> d) & 1;
            idx += (i0[d] + (size_t)hi) * t->stride[d];
            w *= hi ? f[d] : 1.0f - f[d];
        }
        if (w != 0.0f) sum += w * dec(t, idx);
    }
    return t->offset + t->scale * sum;
}
