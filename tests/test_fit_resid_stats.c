/* test_fit_resid_stats.c: setae_fit_residual_test (issue 21, a misfit is not converged): the
 * Wald-Wolfowitz runs count and its closed-form mean and variance on hand-counted sign
 * sequences; a trend and an offset detected; and on pure Gaussian noise (GSL RNG, fixed seed,
 * 20000 vectors of 100) the false-alarm rates of the thresholds against their nominal rates:
 * Phi(-3) = 0.00135 (normal) and, for the runs test, the exact lower tail of R (the
 * combinatorial distribution of the runs of n1 + n2 signs, Wald and Wolfowitz 1940). */
#include <math.h>
#include <stdio.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_gamma.h>

#include "check.h"
#include "setae/fit.h"

#define NV 20000
#define LEN 100

/* exact P(R = r) for n1 and n2 signs in random order */
static double runs_pmf(unsigned n1, unsigned n2, unsigned r) {
  double lt = gsl_sf_lnchoose(n1 + n2, n1);
  if (r < 2) return 0;
  unsigned k = r / 2;
  if (r % 2 == 0) {
    if (k > n1 || k > n2) return 0;
    return 2 * exp(gsl_sf_lnchoose(n1 - 1, k - 1) + gsl_sf_lnchoose(n2 - 1, k - 1) - lt);
  }
  double p = 0;
  if (k <= n1 - 1 && k - 1 <= n2 - 1)
    p += exp(gsl_sf_lnchoose(n1 - 1, k) + gsl_sf_lnchoose(n2 - 1, k - 1) - lt);
  if (k - 1 <= n1 - 1 && k <= n2 - 1)
    p += exp(gsl_sf_lnchoose(n1 - 1, k - 1) + gsl_sf_lnchoose(n2 - 1, k) - lt);
  return p;
}

static void hand_counted(void) {
  /* + + - - + (and 5 more: 10 residuals) : + + - - + - + + + - : runs 6, n1 6, n2 4 */
  const double e[10] = {1, 2, -1, -3, 0.5, -2, 1, 1, 4, -1};
  const size_t off[2] = {0, 10};
  setae_fit_resid_stats s;
  int sys = setae_fit_residual_test(1, off, e, &s);
  CHECK(s.n == 10 && s.runs == 6);
  /* E R = 1 + 2*6*4/10 = 5.8; Var = 2*24*(48-10)/(100*9) = 1824/900 */
  CHECK_CLOSE(s.runs_mean, 5.8, 1e-15);
  CHECK_CLOSE(s.runs_var, 1824.0 / 900.0, 1e-15);
  CHECK_CLOSE(s.runs_z, (6 - 5.8) / sqrt(1824.0 / 900.0), 1e-14);
  double ss = 0, lag = 0;
  for (int k = 0; k < 10; k++) ss += e[k] * e[k];
  for (int k = 0; k < 9; k++) lag += e[k] * e[k + 1];
  CHECK_CLOSE(s.lag1, lag / ss, 1e-15);
  CHECK_CLOSE(s.lag1_z, lag / ss * 10 / 3, 1e-14);
  CHECK(sys == 0);
  /* exact zeros left out, two series: runs within each only */
  const double e2[12] = {1, 0, 1, -1, -1, 1, /* series 2 */ -1, -1, 0, 1, 1, -1};
  const size_t off2[3] = {0, 6, 12};
  setae_fit_residual_test(2, off2, e2, &s);
  CHECK(s.n == 10 && s.runs == 6);
  /* series 1: n1 3, n2 2: 1 + 12/5, Var 2*6*7/(25*4); series 2: n1 2, n2 3 the same */
  CHECK_CLOSE(s.runs_mean, 2 * 3.4, 1e-14);
  CHECK_CLOSE(s.runs_var, 2 * 0.84, 1e-14);
  /* too few: not tested */
  CHECK(setae_fit_residual_test(1, (const size_t[]){0, 9}, e, &s) == -1 && isnan(s.runs_z));
  /* a trend: 30 residuals, 15 positive then 15 negative: 2 runs */
  double t[30];
  for (int k = 0; k < 30; k++) t[k] = k < 15 ? 1.0 + 0.01 * k : -1.0 - 0.01 * k;
  CHECK(setae_fit_residual_test(1, (const size_t[]){0, 30}, t, &s) == 1);
  printf("step of 15 + 15: runs %zu, z %.3g, lag-1 %.3g (z %.3g)\n", s.runs, s.runs_z, s.lag1,
         s.lag1_z);
  CHECK(s.runs == 2 && s.runs_z < -4 && s.lag1_z > 4);
  /* one sign throughout: -inf */
  for (int k = 0; k < 30; k++) t[k] = 1 + 0.1 * sin(k);
  CHECK(setae_fit_residual_test(1, (const size_t[]){0, 30}, t, &s) == 1);
  CHECK(isinf(s.runs_z) && s.runs_z < 0);
}

static void noise_false_alarms(void) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 20211);
  static double e[LEN];
  const size_t off[2] = {0, LEN};
  double runs3 = 0, runs2 = 0, lag3 = 0, lag2 = 0, any = 0, sys = 0;
  double zs = 0, zs2 = 0, ls = 0, ls2 = 0;
  /* the exact lower tail at n1 = n2 = 50 (the conditional test): P(runs_z < -3) */
  double exact3 = 0, exact2 = 0;
  {
    const double mu = 1 + 2.0 * 50 * 50 / 100, var = 2.0 * 2500 * (5000 - 100) / (1e4 * 99);
    for (unsigned r = 2; r <= 100; r++) {
      double z = ((double)r - mu) / sqrt(var), p = runs_pmf(50, 50, r);
      if (z < -3) exact3 += p;
      if (z < -2) exact2 += p;
    }
  }
  for (int v = 0; v < NV; v++) {
    for (int k = 0; k < LEN; k++) e[k] = gsl_ran_gaussian(rng, 1.0);
    setae_fit_resid_stats s;
    int st = setae_fit_residual_test(1, off, e, &s);
    sys += st == 1;
    runs3 += s.runs_z < -3;
    runs2 += s.runs_z < -2;
    lag3 += s.lag1_z > 3;
    lag2 += s.lag1_z > 2;
    any += s.runs_z < -3 || s.lag1_z > 3;
    zs += s.runs_z;
    zs2 += s.runs_z * s.runs_z;
    ls += s.lag1_z;
    ls2 += s.lag1_z * s.lag1_z;
  }
  gsl_rng_free(rng);
  const double N = NV, p3 = gsl_cdf_ugaussian_P(-3), p2 = gsl_cdf_ugaussian_P(-2);
  printf("pure noise, %d vectors of %d: runs_z < -3 in %.5f (normal %.5f, exact at 50/50 %.5f), "
         "< -2 in %.4f (normal %.4f, exact %.4f); lag1_z > 3 in %.5f, > 2 in %.4f; misfit in "
         "%.5f (nominal <= %.5f); runs_z mean %.3f sd %.3f; lag1_z mean %.3f sd %.3f\n",
         NV, LEN, runs3 / N, p3, exact3, runs2 / N, p2, exact2, lag3 / N, lag2 / N, sys / N,
         2 * p3, zs / N, sqrt(zs2 / N - zs * zs / N / N), ls / N,
         sqrt(ls2 / N - ls * ls / N / N));
  CHECK(sys == any);
  /* binomial bands (about 4 sd) around the nominal rates; the exact tail of the runs count
   * (discrete) lies near the normal one */
  CHECK(fabs(exact3 - p3) < 0.5 * p3 && fabs(exact2 - p2) < 0.3 * p2);
  CHECK(fabs(runs3 / N - p3) < 4 * sqrt(p3 / N) + 0.3 * p3);
  CHECK(fabs(runs2 / N - p2) < 4 * sqrt(p2 / N) + 0.1 * p2);
  CHECK(fabs(lag3 / N - p3) < 4 * sqrt(p3 / N) + 0.3 * p3);
  CHECK(fabs(lag2 / N - p2) < 4 * sqrt(p2 / N) + 0.1 * p2);
  CHECK(sys / N < 2 * p3 + 4 * sqrt(2 * p3 / N));
  CHECK(fabs(zs / N) < 0.1 && fabs(ls / N) < 0.05);
  CHECK(fabs(sqrt(zs2 / N - zs * zs / N / N) - 1) < 0.05);
  CHECK(fabs(sqrt(ls2 / N - ls * ls / N / N) - 1) < 0.05);
}

int main(void) {
  hand_counted();
  noise_false_alarms();
  CHECK_DONE();
}
