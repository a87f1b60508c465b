/* render/sampling.h: the sampling helpers of the is and fis paths: integer hashes, a small PCG32
 * (for tests), Owen-scrambled Sobol points (Burley 2020, "Practical Hash-based Owen Scrambling"),
 * Hammersley points, cosine-weighted hemisphere sampling and GGX visible-normal sampling
 * (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").
 *
 * Everything is a pure function of its arguments (no global state), so a pixel's samples depend
 * only on (pixel index, seed, sample index) and never on the thread or tile that shades it.
 * Directions are in a local frame with z = the normal. The direction samplers work in double:
 * at alpha = 1e-12 (s = 1e-6, shading/ggx.h's LT_ALPHA_MIN) GGX densities reach 1e35, which float
 * products overflow. */
#ifndef LT_RENDER_SAMPLING_H
#define LT_RENDER_SAMPLING_H

#include <stdint.h>

/* ---- integers ---- */

/* A 32-bit bijective mixer (Wellons' "lowbias32", bias 0.17). */
uint32_t lt_smp_hash(uint32_t x);
/* Hash of a pair, order-sensitive. */
uint32_t lt_smp_hash2(uint32_t a, uint32_t b);
uint32_t lt_smp_reverse_bits(uint32_t x);
/* [0, 1) from 32 bits: the top 24 bits as a float (never rounds up to 1). */
float lt_smp_u01f(uint32_t x);
/* [0, 1) from 32 bits in double (exact). */
double lt_smp_u01(uint32_t x);

/* PCG32 (O'Neill, XSH-RR): for tests and tools that want a plain stream. */
typedef struct lt_pcg32 {
    uint64_t state, inc;
} lt_pcg32;
void lt_pcg32_seed(lt_pcg32 *r, uint64_t seed, uint64_t stream);
uint32_t lt_pcg32_next(lt_pcg32 *r);
double lt_pcg32_u01(lt_pcg32 *r);

/* ---- point sets ---- */

/* Sobol dimension 0 (van der Corput, the bit reverse of i) and 1 (the (0,2)-sequence partner). */
uint32_t lt_smp_sobol(uint32_t i, int dim);
/* Nested uniform (Owen) scramble of a 32-bit fixed-point value, by hashing (Burley 2020). */
uint32_t lt_smp_owen(uint32_t x, uint32_t seed);
/* Sample `index` of a shuffled, Owen-scrambled 2D Sobol sequence keyed by seed: every seed gives
 * an independent randomisation of the same (0,2)-sequence, so any prefix is well stratified. */
void lt_smp_sobol2(uint32_t index, uint32_t seed, double u[2]);
/* The 1D version (shuffled, scrambled van der Corput). */
double lt_smp_sobol1(uint32_t index, uint32_t seed);
/* Hammersley point i of n: ((i + 0.5)/n, radical inverse of i), both in (0, 1). */
void lt_smp_hammersley(uint32_t i, uint32_t n, double u[2]);

/* ---- directions (local frame, z = normal) ---- */

/* Cosine-weighted hemisphere: pdf mu/pi. */
void lt_smp_cosine(double u1, double u2, double wi[3]);
double lt_smp_cosine_pdf(double mu);

/* The alpha the samplers and pdfs use: alpha clamped to [LT_ALPHA_MIN, 1] as shading/ggx.c does. */
double lt_smp_ggx_alpha(double alpha);
/* Heitz 2018: a microfacet normal h distributed as D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z, for
 * wo in the upper hemisphere (wo.z = 0, the horizon, is allowed). alpha is clamped as above. */
void lt_smp_ggx_vndf(double alpha, const double wo[3], double u1, double u2, double h[3]);
/* Density (per steradian) of wi = reflect(wo, h) with h from lt_smp_ggx_vndf, written without the
 * 0/0 of G1(mu_o)/mu_o at the horizon: p = D(h) / (2 (mu_o + a_o)), a_o = sqrt(mu_o^2 + alpha^2
 * (1 - mu_o^2)). cos_h = n.h of the half vector of (wo, wi). */
double lt_smp_ggx_vndf_pdf(double alpha, double mu_o, double cos_h);
/* Mirror wo about h: 2 (wo.h) h - wo. */
void lt_smp_reflect(const double wo[3], const double h[3], double wi[3]);

/* An orthonormal basis (t, b) completing the unit vector n (Duff et al. 2017). */
void lt_smp_onb(const double n[3], double t[3], double b[3]);

#endif
