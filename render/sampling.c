/* render/sampling.c: hashes, PCG32, Owen-scrambled Sobol, Hammersley, cosine and GGX VNDF. */
#include "render/sampling.h"

#include <math.h>

#include "shading/ggx.h"

#define PI_D 3.14159265358979323846

uint32_t lt_smp_hash(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

uint32_t lt_smp_hash2(uint32_t a, uint32_t b) { return lt_smp_hash(a ^ lt_smp_hash(b + 0x9e3779b9u)); }

uint32_t lt_smp_reverse_bits(uint32_t x)
{
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
    return (x >> 16) | (x << 16);
}

float lt_smp_u01f(uint32_t x) { return (float)(x >> 8) * (1.0f / 16777216.0f); }
double lt_smp_u01(uint32_t x) { return (double)x * (1.0 / 4294967296.0); }

void lt_pcg32_seed(lt_pcg32 *r, uint64_t seed, uint64_t stream)
{
    r->state = 0u;
    r->inc = (stream << 1u) | 1u;
    (void)lt_pcg32_next(r);
    r->state += seed;
    (void)lt_pcg32_next(r);
}

uint32_t lt_pcg32_next(lt_pcg32 *r)
{
    uint64_t old = r->state;
    r->state = old * 6364136223846793005ull + r->inc;
    uint32_t xs = (uint32_t)(((old >> 18u) ^ old) >> 27u), rot = (uint32_t)(old >> 59u);
    return (xs >> rot) | (xs << ((32u - rot) & 31u));
}

double lt_pcg32_u01(lt_pcg32 *r) { return lt_smp_u01(lt_pcg32_next(r)); }

uint32_t lt_smp_sobol(uint32_t i, int dim)
{
    if (dim == 0) return lt_smp_reverse_bits(i);
    uint32_t v = 1u << 31, x = 0;
    for (; i; i >>= 1, v ^= v >> 1)
        if (i & 1u) x ^= v;
    return x;
}

/* Burley's improved Laine-Karras permutation: bits only flow from low to high, so on the reversed
 * value it is a nested uniform scramble. */
static uint32_t lk_permute(uint32_t x, uint32_t seed)
{
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

uint32_t lt_smp_owen(uint32_t x, uint32_t seed)
{
    return lt_smp_reverse_bits(lk_permute(lt_smp_reverse_bits(x), seed));
}

void lt_smp_sobol2(uint32_t index, uint32_t seed, double u[2])
{
    uint32_t i = lt_smp_owen(index, lt_smp_hash2(seed, 0xa511e9b3u));
    u[0] = lt_smp_u01(lt_smp_owen(lt_smp_sobol(i, 0), lt_smp_hash2(seed, 0x63d83595u)));
    u[1] = lt_smp_u01(lt_smp_owen(lt_smp_sobol(i, 1), lt_smp_hash2(seed, 0x1b873593u)));
}

double lt_smp_sobol1(uint32_t index, uint32_t seed)
{
    uint32_t i = lt_smp_owen(index, lt_smp_hash2(seed, 0x2c1b3c6du));
    return lt_smp_u01(lt_smp_owen(lt_smp_sobol(i, 0), lt_smp_hash2(seed, 0x297a2d39u)));
}

void lt_smp_hammersley(uint32_t i, uint32_t n, double u[2])
{
    if (n == 0) n = 1;
    u[0] = ((double)i + 0.5) / (double)n;
    u[1] = lt_smp_u01(lt_smp_reverse_bits(i)) + 0.5 / 4294967296.0;
}

void lt_smp_cosine(double u1, double u2, double wi[3])
{
    double r = sqrt(u1), ph = 2.0 * PI_D * u2;
    wi[0] = r * cos(ph);
    wi[1] = r * sin(ph);
    double z = 1.0 - u1;
    wi[2] = z > 0.0 ? sqrt(z) : 0.0;
}

double lt_smp_cosine_pdf(double mu) { return mu > 0.0 ? mu / PI_D : 0.0; }

double lt_smp_ggx_alpha(double alpha)
{
    if (!(alpha > LT_ALPHA_MIN)) return LT_ALPHA_MIN;
    return alpha > 1.0 ? 1.0 : alpha;
}

void lt_smp_ggx_vndf(double alpha, const double wo[3], double u1, double u2, double h[3])
{
    double a = lt_smp_ggx_alpha(alpha);
    /* stretch the view to the hemisphere configuration */
    double vx = a * wo[0], vy = a * wo[1], vz = wo[2] > 0.0 ? wo[2] : 0.0;
    double l = sqrt(vx * vx + vy * vy + vz * vz);
    if (!(l > 0.0)) vx = 0.0, vy = 0.0, vz = 1.0, l = 1.0;
    vx /= l, vy /= l, vz /= l;
    double lensq = vx * vx + vy * vy, t1x = 1.0, t1y = 0.0;
    if (lensq > 0.0) {
        double il = 1.0 / sqrt(lensq);
        t1x = -vy * il, t1y = vx * il;
    }
    /* T2 = V x T1 with T1 = (t1x, t1y, 0) */
    double t2x = -vz * t1y, t2y = vz * t1x, t2z = vx * t1y - vy * t1x;
    double r = sqrt(u1), ph = 2.0 * PI_D * u2;
    double p1 = r * cos(ph), p2 = r * sin(ph);
    double sw = 0.5 * (1.0 + vz);
    double q = 1.0 - p1 * p1;
    p2 = (1.0 - sw) * (q > 0.0 ? sqrt(q) : 0.0) + sw * p2;
    double pz = 1.0 - p1 * p1 - p2 * p2;
    pz = pz > 0.0 ? sqrt(pz) : 0.0;
    double nx = p1 * t1x + p2 * t2x + pz * vx;
    double ny = p1 * t1y + p2 * t2y + pz * vy;
    double nz = p2 * t2z + pz * vz;
    /* unstretch */
    nx *= a, ny *= a;
    if (nz < 0.0) nz = 0.0;
    double ln = sqrt(nx * nx + ny * ny + nz * nz);
    if (!(ln > 0.0)) {
        h[0] = 0.0, h[1] = 0.0, h[2] = 1.0;
        return;
    }
    h[0] = nx / ln, h[1] = ny / ln, h[2] = nz / ln;
}

double lt_smp_ggx_vndf_pdf(double alpha, double mu_o, double cos_h)
{
    double a = lt_smp_ggx_alpha(alpha);
    double mo = mu_o > 0.0 ? (mu_o < 1.0 ? mu_o : 1.0) : 0.0;
    double ao = sqrt(mo * mo + a * a * (1.0 - mo * mo));
    return lt_ggx_D(a, cos_h) / (2.0 * (mo + ao));
}

void lt_smp_reflect(const double wo[3], const double h[3], double wi[3])
{
    double d = 2.0 * (wo[0] * h[0] + wo[1] * h[1] + wo[2] * h[2]);
    wi[0] = d * h[0] - wo[0];
    wi[1] = d * h[1] - wo[1];
    wi[2] = d * h[2] - wo[2];
}

void lt_smp_onb(const double n[3], double t[3], double b[3])
{
    double sign = n[2] >= 0.0 ? 1.0 : -1.0;
    double a = -1.0 / (sign + n[2]), bb = n[0] * n[1] * a;
    t[0] = 1.0 + sign * n[0] * n[0] * a;
    t[1] = sign * bb;
    t[2] = -sign * n[0];
    b[0] = bb;
    b[1] = sign + n[1] * n[1] * a;
    b[2] = -n[1];
}
