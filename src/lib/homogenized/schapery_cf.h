/* schapery_cf.h: Schapery's memory integral in closed form on one linear unloading ramp
 * (private; the mathematics only, no model state).
 *
 * On the ramp (x = u - t_m, rate r = delta0' < 0) the pressure of a material point is
 *   p(x) = p0 + r x - sum_i d_i (1 - e^{-x/tau_i})                      [length, p/k_inf]
 * and Schapery's functional (eq. 59, normalized creep Phi = 1 - sum h_k e^{-t/theta_k}, Phi(0)
 * = rho) at x1 is
 *   G = rho p(x1)^2 + sum_k (h_k/theta_k) int_{x0}^{x1} e^{-(x1 - u)/theta_k} p(u)^2 du,
 * with x0 the zero of p on [0, x1] (the moment the point turned tensile; 0 if p(0) <= 0). */
#ifndef SETAE_SCHAPERY_CF_H
#define SETAE_SCHAPERY_CF_H

#include <stddef.h>

typedef struct {
  size_t n;
  const double *tau, *rtau;  /* relaxation times and their reciprocals */
  const double *h, *theta;   /* creep spectrum (h_k = 0: a merged term, skipped) */
  double rho;                /* Phi(0) */
  double r;                  /* the unloading rate delta0' */
  double *D, *eX, *eK;       /* work, n each */
  unsigned char *slow;       /* work, n: term i Taylor-expanded in this evaluation */
} setae_cf_memory;

/* p(x) and, if dpdx is not NULL, dp/dx. */
double setae_cf_pressure(const setae_cf_memory *c, double p0, const double *d, double x,
                         double *dpdx);
/* G at x1 (0 while the point is in compression); NaN for non-finite input. x0: NULL, or the
 * point's tensile onset (which does not depend on x1) if finite, else set to it once found;
 * hint: where the search for it starts (a neighbouring point's onset), or NaN. */
double setae_cf_schapery_G(const setae_cf_memory *c, double p0, const double *d, double x1,
                           double *x0, double hint);
/* The same, and dG/dx1 in *dGdx (0 where G is 0). */
double setae_cf_schapery_G_dx(const setae_cf_memory *c, double p0, const double *d, double x1,
                              double *x0, double hint, double *dGdx);

#endif
