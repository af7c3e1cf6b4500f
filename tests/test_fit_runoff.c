/* test_fit_runoff.c (issue 21): a fitted Prony term may not run off. Synthetic E', E'' over 6
 * decades of frequency (1e-2 .. 1e4 Hz, 5 points per decade) from a known 10-term power-law
 * spectrum (tau 1e-7 .. 1e2 s, g_i ~ tau_i^-0.2, part of it faster than the data reach), with
 * 3 % multiplicative noise from a fixed-seed generator, 11 noisy sets and the clean one. Before
 * the fix the refinement drove a term of set 6 to tau = 1.2e-19 s (rho = 2e-28), of set 10 to
 * 2.7e-9 s (rho = 8.8e-5), with no warning. Checked: every tau_i
 * within the data window widened by one decade each side, [1/(10 omega_max), 10/omega_min];
 * the extrapolated E_0 and E_inf flagged (the spectrum's limits lie beyond the data: E' at
 * omega_min is 1.57 E_inf, E_0 is 3.39 E' at omega_max); rho within a factor 30 of the truth
 * or its standard error larger than itself; the standard errors
 * of E_inf and rho finite and positive; the noise-free fit's E_inf within 3 % of the true one. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"

static unsigned long long lcg = 12345;
static double unif(void) { /* in (0, 1) */
  lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
  return ((double)(lcg >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(void) { return sqrt(-2 * log(unif())) * cos(6.283185307179586 * unif()); }

#define NT 10
static double Ei[NT], ti[NT];
static const double E_inf = 1e5;

static void spectrum(void) {
  for (int i = 0; i < NT; i++) {
    ti[i] = pow(10, -7 + i);
    Ei[i] = E_inf * 0.4 * pow(ti[i] / 100, -0.2);
  }
}

static void make(setae_fit_data *d, double *x, double *E1, double *E2, size_t n, double noise) {
  memset(d, 0, sizeof *d);
  for (size_t k = 0; k < n; k++) {
    double f = pow(10, -2 + 6.0 * (double)k / (double)(n - 1)), w = 6.283185307179586 * f;
    double s = E_inf, l = 0;
    for (int i = 0; i < NT; i++) {
      double u = w * ti[i];
      s += Ei[i] * u * u / (1 + u * u);
      l += Ei[i] * u / (1 + u * u);
    }
    x[k] = w;
    E1[k] = s * (1 + noise * gauss());
    E2[k] = l * (1 + noise * gauss());
  }
  d->kind = SETAE_FIT_DYNAMIC;
  d->n = n;
  d->x = x;
  d->E = E1;
  d->E2 = E2;
  snprintf(d->x_name, sizeof d->x_name, "omega");
  d->x_scale = 1;
  d->E_scale = 1;
}

int main(void) {
  spectrum();
  enum { N = 31 };
  double x[N], E1[N], E2[N];
  double lo = 1 / (10 * 6.283185307179586e4), hi = 10 / 6.283185307179586e-2;
  double E0_true = E_inf;
  for (int i = 0; i < NT; i++) E0_true += Ei[i];
  double rho_true = E_inf / E0_true;
  for (int trial = 0; trial < 12; trial++) {
    setae_fit_data d;
    make(&d, x, E1, E2, N, trial ? 0.03 : 0);
    setae_fit_result r;
    char err[512] = "";
    int st = setae_fit_prony(&d, &(setae_fit_options){0}, &r, err, sizeof err);
    CHECK(st == SETAE_OK);
    if (st) {
      fprintf(stderr, "trial %d: %s\n", trial, err);
      continue;
    }
    double tmin = INFINITY, tmax = 0;
    for (size_t j = 0; j < r.n; j++) tmin = fmin(tmin, r.tau[j]), tmax = fmax(tmax, r.tau[j]);
    printf("trial %d: %zu terms, tau %.3g .. %.3g s, E_inf %.6g (se %.3g), rho %.4g (se %.3g), "
           "rms %.3g, E_0 extrapolated %d, E_inf extrapolated %d\n",
           trial, r.n, tmin, tmax, r.E_inf, r.E_inf_se, r.E_inf / r.E_0, r.rho_se, r.rms,
           r.E_0_extrapolated, r.E_inf_extrapolated);
    CHECK(tmin >= lo * (1 - 1e-9) && tmax <= hi * (1 + 1e-9));
    CHECK(r.tau_lo == lo * 1 || fabs(r.tau_lo / lo - 1) < 1e-12);
    CHECK(r.E_0_extrapolated == 1 && r.E_inf_extrapolated == 1);
    CHECK(isfinite(r.E_inf_se) && r.E_inf_se > 0 && isfinite(r.rho_se) && r.rho_se > 0);
    if (trial == 0) CHECK_CLOSE(r.E_inf, E_inf, 0.03);
    /* rho: within a factor 30 of the truth, or the fit says it does not know: a standard error
     * of rho larger than rho (set 4: the slowest term takes E_inf's place, E_inf -> 1.7e-3
     * with se 4.5e5, both flagged) */
    double rho = r.E_inf / r.E_0;
    CHECK((rho > rho_true / 30 && rho < 30 * rho_true) || (r.rho_se > rho && r.E_inf_se > r.E_inf));
    setae_fit_result_clear(&r);
  }
  printf("true rho %.4g\n", rho_true);
  CHECK_DONE();
}
