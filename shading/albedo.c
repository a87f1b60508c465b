/* shading/albedo.c: directional albedos of the specular lobes by deterministic quadrature in
 * double. The parameterisation is chosen so the integrand is smooth on every cell:
 *
 *   E^F(mu_o) = int F(o.h) D(h) G2 (o.h) / (mu_o cos th_h) dw_h        (w_i = reflect(o, h))
 *
 * h = (sin th cos ph, sin th sin ph, cos th). The GGX CDF u = 1 - p^2 with
 * tan^2 th = alpha^2 (1 - p^2) / p^2 turns D cos th dw_h into (2/pi) p dp dph over p in [0,1],
 * ph in [0,pi] (the lobe is symmetric in ph), so D never appears and any alpha > 0 works. The
 * integrand, with p/cos th = m = sqrt(p^2 + alpha^2 (1 - p^2)) and G2 in its cancellation-free form,
 *   I = (4/pi) mu_i (o.h) m / (mu_i a_o + mu_o a_i) F(o.h),  mu_i = 2 (o.h) cos th - mu_o,
 * is bounded, also at mu_o = 0. w_i is above the horizon exactly when
 *   th < th2 = pi/4 + th_o/2, and for all ph when th < th1 = max(0, pi/4 - th_o/2);
 * between them, for ph < ph_max(th) = acos(c*) with c* = (mu_o/(2 cos th) - mu_o cos th)/(sin th_o sin th).
 * So region A (th < th1) integrates ph over [0, pi] and region B (th1..th2) over [0, ph_max]:
 * the horizon is a cell boundary, never inside a cell. Region B is substituted p = p2 + (p1 - p2)
 * (3t^2 - 2t^3), which removes the (th - th_i)^(3/2) end behaviour. Composite Gauss-Legendre on
 * panels graded geometrically towards the fast-varying ends (p ~ alpha, and the horizon at scale
 * alpha mu_o), down to 1e-9. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "platform/dmath.h"

#include "shading/model.h"
#include "shading/quad.h"

#define PI_D 3.14159265358979323846
#define NP 20 /* nodes per p panel */
#define NF 8  /* nodes per ph panel */

typedef struct ctx {
    double mu, so, alpha, a2, ao;
    const lt_nk *nk;
    lt_gl gp, gf;
    double sum;          /* accumulated albedo */
    double *nc, *nw;     /* optional node sink (lt_model_ss_nodes) */
    size_t n, cap;
} ctx;

static void emit(ctx *c, double oh, double w)
{
    if (c->nc) {
        if (c->n < c->cap) c->nc[c->n] = oh, c->nw[c->n] = w;
        c->n++;
        return;
    }
    if (c->nk) w *= lt_fresnel_conductor(*c->nk, oh);
    c->sum += w;
}

static int depth(double len, double feature, double floor)
{
    if (feature < floor) feature = floor;
    if (!(len > feature)) return 0;
    int j = (int)ceil(lt_dm_log2(len / feature));
    return j > 34 ? 34 : j;
}

/* Panel j of a graded split of [0,1] into J+1 panels towards 0: [0,2^-J], [2^-J,2^-J+1], ...,
 * [1/2,1]. For towards-1 use 1 - (mirror). */
static void panel(int J, int j, double *lo, double *hi)
{
    *lo = j == 0 ? 0.0 : ldexp(1.0, j - 1 - J);
    *hi = ldexp(1.0, j - J);
}

/* Adds the node (p, cos ph) with quadrature weight wq. */
static void node(ctx *c, double p, double cph, double wq)
{
    double m = sqrt(p * p + c->a2 * (1.0 - p * p));
    double ct = p / m, st = c->alpha * sqrt(1.0 - p * p) / m;
    double oh = c->so * st * cph + c->mu * ct;
    double mi = 2.0 * oh * ct - c->mu;
    if (!(mi > 0.0) || !(oh > 0.0)) return;
    if (mi > 1.0) mi = 1.0;
    if (oh > 1.0) oh = 1.0;
    double ai = sqrt(mi * mi + c->a2 * (1.0 - mi * mi));
    double d = mi * c->ao + c->mu * ai;
    emit(c, oh, wq * (4.0 / PI_D) * mi * oh * m / d);
}

/* Integral over ph in [0, phmax] with outer weight wo, graded towards phmax with feature `feat`. */
static void inner(ctx *c, double p, double phmax, double feat, double wo)
{
    int J = depth(phmax, feat, 1e-9);
    if (J < 1) J = 1;
    for (int j = 0; j <= J; j++) {
        double lo, hi;
        panel(J, j, &lo, &hi);
        /* towards phmax: ph = phmax (1 - t) */
        double a = phmax * (1.0 - hi), b = phmax * (1.0 - lo);
        for (int q = 0; q < c->gf.n; q++) node(c, p, lt_dm_cos(a + (b - a) * c->gf.x[q]), wo * (b - a) * c->gf.w[q]);
    }
}

static double p_of(double alpha, double th)
{
    double ct = lt_dm_cos(th), st = lt_dm_sin(th);
    return alpha * ct / sqrt(alpha * alpha * ct * ct + st * st);
}

static void th_of(const ctx *c, double p, double *ct, double *st)
{
    double m = sqrt(p * p + c->a2 * (1.0 - p * p));
    *ct = p / m;
    *st = c->alpha * sqrt(1.0 - p * p) / m;
}

/* Runs the quadrature for 0 < s <= 1 into c (sum or node sink). */
static void ss_run(ctx *c, double mu, double s)
{
    c->alpha = s * s;
    if (c->alpha < LT_ALPHA_MIN) c->alpha = LT_ALPHA_MIN;
    c->a2 = c->alpha * c->alpha;
    c->mu = mu;
    c->so = sqrt(1.0 - mu * mu);
    c->ao = sqrt(mu * mu + c->a2 * (1.0 - mu * mu));
    lt_gl_init(&c->gp, NP);
    lt_gl_init(&c->gf, NF);
    double tho = lt_dm_acos(mu);
    double th1 = PI_D / 4 - tho / 2, th2 = PI_D / 4 + tho / 2;
    if (th1 < 0.0) th1 = 0.0;
    double p1 = th1 > 0.0 ? p_of(c->alpha, th1) : 1.0, p2 = p_of(c->alpha, th2);
    if (th2 >= PI_D / 2) p2 = 0.0;
    /* The horizon feature: G2 ~ mu_i / (mu_i a_o + mu_o a_i) turns over at mu_i ~ alpha mu_o. At
     * mu_o = 0 the integrand is smooth (no feature). */
    double hfeat = mu > 0.0 ? c->alpha * mu : 1.0;

    /* Region A: p in [p1, 1], ph in [0, pi]; graded towards p1. */
    if (p1 < 1.0) {
        int J = depth(1.0 - p1, c->alpha, 1e-7);
        if (J < 1) J = 1;
        for (int j = 0; j <= J; j++) {
            double lo, hi;
            panel(J, j, &lo, &hi);
            double a = p1 + (1.0 - p1) * lo, b = p1 + (1.0 - p1) * hi;
            for (int q = 0; q < c->gp.n; q++) {
                double p = a + (b - a) * c->gp.x[q], ct, st;
                th_of(c, p, &ct, &st);
                /* lowest mu_i over ph (at ph = pi) is cos(th_o + 2 th) */
                double mimin = mu * (2 * ct * ct - 1) - c->so * 2 * st * ct;
                double feat = mimin > hfeat ? mimin : hfeat;
                inner(c, p, PI_D, feat, (b - a) * c->gp.w[q]);
            }
        }
    }
    /* Region B: p in [p2, p1], ph in [0, ph_max(p)]. */
    if (p1 > p2 && c->so > 0.0) {
        int J = depth(1.0, hfeat / (p1 - p2 > 1e-300 ? p1 - p2 : 1e-300), 1e-9);
        if (J < 1) J = 1;
        for (int j = 0; j <= J; j++) {
            double lo, hi;
            panel(J, j, &lo, &hi);
            for (int q = 0; q < c->gp.n; q++) {
                double t = lo + (hi - lo) * c->gp.x[q];
                double S = t * t * (3.0 - 2.0 * t), dS = 6.0 * t * (1.0 - t);
                double p = p2 + (p1 - p2) * S, ct, st;
                th_of(c, p, &ct, &st);
                double cs;
                if (mu == 0.0) cs = 0.0;
                else if (!(st > 0.0) || !(ct > 0.0)) continue;
                else cs = (mu / (2.0 * ct) - mu * ct) / (c->so * st);
                if (cs >= 1.0) continue;
                if (cs < -1.0) cs = -1.0;
                inner(c, p, lt_dm_acos(cs), hfeat, (hi - lo) * (p1 - p2) * dS * c->gp.w[q]);
            }
        }
    }
}

static double clampmu(double mu) { return !(mu > 0.0) ? 0.0 : (mu > 1.0 ? 1.0 : mu); }

static double ss_albedo(double mu, double s, const lt_nk *nk)
{
    mu = clampmu(mu);
    if (!(s > 0.0)) return nk ? lt_fresnel_conductor(*nk, mu) : 1.0; /* exact mirror */
    if (s > 1.0) s = 1.0;
    ctx c;
    memset(&c, 0, sizeof c);
    c.nk = nk;
    ss_run(&c, mu, s);
    return c.sum;
}

size_t lt_model_ss_nodes(double mu, double s, double *cos_oh, double *weight, size_t cap)
{
    mu = clampmu(mu);
    if (!(s > 0.0)) {
        if (cap >= 1) cos_oh[0] = mu, weight[0] = 1.0;
        return 1;
    }
    if (s > 1.0) s = 1.0;
    ctx c;
    memset(&c, 0, sizeof c);
    c.nc = cos_oh;
    c.nw = weight;
    c.cap = cap;
    ss_run(&c, mu, s);
    return c.n;
}

double lt_model_E(double mu, double s) { return ss_albedo(mu, s, NULL); }

double lt_model_Ess(double mu, double s, double r, double g)
{
    lt_nk nk = lt_fresnel_nk(r, g);
    return ss_albedo(mu, s, &nk);
}

/* 2 int_0^1 f(mu) mu dmu over panels graded towards mu = 0. E(mu) ~ 1 - mu ln(1/mu) near 0
 * (alpha = 1); the weight mu leaves mu^2 ln mu, so grading to 2^-10 gives ~1e-11. */
#define AVG_J 10
#define AVG_N 8

int lt_model_avg_nodes(double *mu, double *w, int cap)
{
    lt_gl g;
    lt_gl_init(&g, AVG_N);
    int n = 0;
    for (int j = 0; j <= AVG_J; j++) {
        double lo, hi;
        panel(AVG_J, j, &lo, &hi);
        for (int q = 0; q < g.n; q++, n++)
            if (n < cap) {
                mu[n] = lo + (hi - lo) * g.x[q];
                w[n] = 2.0 * (hi - lo) * g.w[q] * mu[n];
            }
    }
    return n;
}

typedef double (*mu_fn)(double mu, void *u);

static double cosine_avg(mu_fn f, void *u)
{
    double mu[LT_MODEL_AVG_NODES], w[LT_MODEL_AVG_NODES], sum = 0.0;
    int n = lt_model_avg_nodes(mu, w, LT_MODEL_AVG_NODES);
    for (int i = 0; i < n; i++) sum += w[i] * f(mu[i], u);
    return sum;
}

typedef struct sp {
    double s, r, g, Eavg;
    int which; /* 0: E, 1: Espec */
} sp;

static double mu_E(double mu, void *u) { return lt_model_E(mu, ((sp *)u)->s); }
static double mu_Espec(double mu, void *u)
{
    sp *p = u;
    return lt_model_Espec_ex(mu, p->s, p->r, p->g, p->Eavg);
}

double lt_model_Eavg(double s)
{
    if (!(s > 0.0)) return 1.0;
    sp p = {s, 0, 0, 0, 0};
    return cosine_avg(mu_E, &p);
}

double lt_model_Favg(double r, double g) { return lt_fresnel_avg(r, g); }

double lt_model_Fms_ex(double Favg, double Eavg)
{
    double d = 1.0 - Favg * (1.0 - Eavg);
    return d > 0.0 ? Favg * Favg * Eavg / d : 0.0;
}

double lt_model_Fms(double r, double g, double s) { return lt_model_Fms_ex(lt_model_Favg(r, g), lt_model_Eavg(s)); }

double lt_model_Espec_ex(double mu, double s, double r, double g, double Eavg)
{
    double ess = lt_model_Ess(mu, s, r, g);
    if (!(s > 0.0)) return ess;
    double fms = lt_model_Fms_ex(lt_model_Favg(r, g), Eavg);
    return ess + fms * (1.0 - lt_model_E(mu, s));
}

double lt_model_Espec(double mu, double s, double r, double g)
{
    return lt_model_Espec_ex(mu, s, r, g, lt_model_Eavg(s));
}

double lt_model_Espec0(double mu, double s, double r) { return lt_model_Espec(mu, s, r, 0.0); }

double lt_model_Especavg(double s, double r, double g)
{
    sp p = {s, r, g, lt_model_Eavg(s), 1};
    return cosine_avg(mu_Espec, &p);
}

double lt_model_Espec0avg(double s, double r) { return lt_model_Especavg(s, r, 0.0); }

double lt_model_Dprime(double mu, double s, double r, double g) { return 1.0 - lt_model_Espec(mu, s, r, g); }

double lt_model_D0(double mu, double s, double r) { return lt_model_Dprime(mu, s, r, 0.0); }

double lt_model_ratio(double Dprime, double D0)
{
    if (!(D0 > 1e-300)) return 1.0;
    return Dprime / D0;
}
