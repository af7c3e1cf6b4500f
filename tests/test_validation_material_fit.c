/* test_validation_material_fit.c: setae_fit_prony (setae/fit.h) recovers known Prony spectra.
 *
 * The reference spectrum: 5 terms, E_inf = 1 MPa, tau = 3e-4, 1.2e-2, 0.5, 17, 900 s (off any
 * log grid the fit starts from), E_i = 40, 12, 6, 2.5, 0.8 MPa.
 *  1. exact E(t) at 81 points log-spaced over 1e-5..1e5 s (10 decades), terms = auto and
 *     terms = 5: the fitted E agrees with the data to 1e-6 relative at every point, and the
 *     fit finds the 5 terms themselves (E_inf, E_i, tau_i to 1e-6 relative);
 *  2. exact E'(omega), E''(omega) at 81 frequencies over 8 decades (1e-3..1e5 rad/s, the
 *     reference times scaled by 1e-2 into them): the same checks;
 *  3. 1 % multiplicative noise (E (1 + 0.01 sqrt(3)(2u - 1)), u uniform: standard deviation
 *     sigma = 1 %), fixed seed: the RMS relative residual of the fit is at most 1.5 sigma, the
 *     fitted curve stays within 3 sigma of the exact one at every point, and no weight is
 *     negative (every E_i, tau_i > 0, E_inf > 0);
 *  4. E', E'' of a 31-term spectrum over 30 decades (1e-15..1e15 rad/s, one term per decade,
 *     E_i ~ tau^-0.3, tau_i = 10^(j - 15.37) off the fit's grid; the width of WLF-shifted
 *     master curves): every value finite, every weight positive, RMS <= 1e-3, and the
 *     material file written by setae_fit_output_add reads back (setae_material_load) with the
 *     same rho to 1e-12. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "testkit.h"

#define NPT 81

static const double tau5[5] = {3e-4, 1.2e-2, 0.5, 17, 900};
static const double E5[5] = {40e6, 12e6, 6e6, 2.5e6, 0.8e6};
static const double Einf5 = 1e6;

static void model(size_t nt, const double tau[], const double E[], double Einf, int dyn, double x,
                  double *e1, double *e2) {
  *e1 = Einf;
  *e2 = 0;
  for (size_t j = 0; j < nt; j++) {
    if (!dyn) {
      *e1 += E[j] * exp(-x / tau[j]);
    } else {
      double u = x * tau[j];
      *e1 += E[j] * u * u / (1 + u * u);
      *e2 += E[j] * u / (1 + u * u);
    }
  }
}

/* the largest relative deviation of the fit from the exact model at the data points */
static double max_dev(const setae_fit_result *r, const setae_fit_data *d, size_t nt,
                      const double tau[], const double E[], double Einf) {
  double worst = 0;
  for (size_t i = 0; i < d->n; i++) {
    double f1, f2, e1, e2;
    setae_fit_eval(r, d->x[i], &f1, &f2);
    model(nt, tau, E, Einf, d->kind == SETAE_FIT_DYNAMIC, d->x[i], &e1, &e2);
    worst = fmax(worst, fabs(f1 / e1 - 1));
    if (d->kind == SETAE_FIT_DYNAMIC) worst = fmax(worst, fabs(f2 / e2 - 1));
  }
  return worst;
}

static int weights_positive(const setae_fit_result *r) {
  int ok = isfinite(r->E_inf) && r->E_inf > 0 && isfinite(r->E_0);
  for (size_t j = 0; j < r->n; j++)
    ok &= isfinite(r->E[j]) && r->E[j] > 0 && isfinite(r->tau[j]) && r->tau[j] > 0 &&
          isfinite(r->g[j]) && r->g[j] >= 0;
  return ok;
}

static void make_data(setae_fit_data *d, int dyn, double lo, double hi, size_t nt,
                      const double tau[], const double E[], double Einf, double noise) {
  d->kind = dyn ? SETAE_FIT_DYNAMIC : SETAE_FIT_RELAXATION;
  d->n = NPT;
  d->x = xmalloc(NPT * sizeof *d->x);
  d->E = xmalloc(NPT * sizeof *d->E);
  d->E2 = dyn ? xmalloc(NPT * sizeof *d->E2) : NULL;
  for (size_t i = 0; i < NPT; i++) {
    d->x[i] = pow(10, lo + (hi - lo) * (double)i / (NPT - 1));
    double e1, e2;
    model(nt, tau, E, Einf, dyn, d->x[i], &e1, &e2);
    d->E[i] = e1 * (1 + noise * sqrt(3.0) * (2 * urand() - 1));
    if (dyn) d->E2[i] = e2 * (1 + noise * sqrt(3.0) * (2 * urand() - 1));
  }
  snprintf(d->x_name, sizeof d->x_name, "%s", dyn ? "omega" : "t");
}

static void fit_should_recover_five_terms(int dyn, size_t terms) {
  setae_fit_data d = {0};
  double tau[5];
  /* dynamic: the times scaled into 1e-3..1e5 rad/s (reciprocals 1e-5..1e3 s) */
  for (int j = 0; j < 5; j++) tau[j] = dyn ? tau5[j] * 1e-2 : tau5[j];
  make_data(&d, dyn, dyn ? -3 : -5, 5, 5, tau, E5, Einf5, 0);
  setae_fit_result r;
  char err[512] = "";
  setae_fit_options opt = {terms};
  int st = setae_fit_prony(&d, &opt, &r, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (st) {
    fprintf(stderr, "%s\n", err);
  } else {
    double dev = max_dev(&r, &d, 5, tau, E5, Einf5);
    printf("exact %s, terms %s: n = %zu, rms = %.3g (nnls %.3g), max dev = %.3g, E_inf = %.9g,"
           " E_0 = %.9g, iterations = %zu\n",
           dyn ? "E',E'' 8 decades" : "E(t) 10 decades", terms ? "5" : "auto", r.n, r.rms,
           r.rms_nnls, dev, r.E_inf, r.E_0, r.iterations);
    CHECK(dev <= 1e-6);
    CHECK(weights_positive(&r));
    /* exact data: the spectrum itself comes back (sorted by tau descending) */
    CHECK(r.n == 5);
    for (size_t j = 0; j < 5 && r.n == 5; j++) {
      CHECK_CLOSE(r.tau[j], tau[4 - j], 1e-6);
      CHECK_CLOSE(r.E[j], E5[4 - j], 1e-6);
    }
    CHECK_CLOSE(r.E_inf, Einf5, 1e-6);
  }
  setae_fit_result_clear(&r);
  free(d.x);
  free(d.E);
  free(d.E2);
}

static void fit_should_stay_within_the_noise_band(int dyn) {
  const double sigma = 0.01;
  rng_state = 20261216u;
  setae_fit_data d = {0};
  make_data(&d, dyn, -3, 5, 5, tau5, E5, Einf5, sigma);
  setae_fit_result r;
  char err[512] = "";
  int st = setae_fit_prony(&d, &(setae_fit_options){0}, &r, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (st) {
    fprintf(stderr, "%s\n", err);
  } else {
    double dev = max_dev(&r, &d, 5, tau5, E5, Einf5);
    printf("1%% noise %s: n = %zu, rms = %.4g (<= %.4g), max dev from exact = %.4g (<= %.4g)\n",
           dyn ? "E',E''" : "E(t)", r.n, r.rms, 1.5 * sigma, dev, 3 * sigma);
    CHECK(r.rms <= 1.5 * sigma);
    CHECK(dev <= 3 * sigma);
    CHECK(weights_positive(&r));
  }
  setae_fit_result_clear(&r);
  free(d.x);
  free(d.E);
  free(d.E2);
}

static void fit_should_span_thirty_decades(void) {
  enum { NT = 31 };
  double tau[NT], E[NT];
  for (int j = 0; j < NT; j++) {
    tau[j] = pow(10, -15.37 + j); /* between the fit's grid points */
    E[j] = 1e6 * pow(tau[j], -0.3) * 1e-3;
  }
  setae_fit_data d = {0};
  make_data(&d, 1, -15, 15, NT, tau, E, 1e5, 0);
  setae_fit_result r;
  char err[512] = "";
  int st = setae_fit_prony(&d, &(setae_fit_options){0}, &r, err, sizeof err);
  CHECK(st == SETAE_OK);
  if (st) {
    fprintf(stderr, "%s\n", err);
  } else {
    double dev = max_dev(&r, &d, NT, tau, E, 1e5);
    printf("30 decades: n = %zu, rms = %.3g (nnls %.3g), max dev = %.3g, E_inf = %.6g, E_0 = "
           "%.6g, iterations = %zu, refined = %d\n",
           r.n, r.rms, r.rms_nnls, dev, r.E_inf, r.E_0, r.iterations, r.refined);
    CHECK(weights_positive(&r));
    CHECK(r.rms <= 1e-3);
    /* the material file round trip */
    char dir[64] = "/tmp/setae_fit_XXXXXX", ini[96];
    CHECK(mkdtemp(dir) != NULL);
    snprintf(ini, sizeof ini, "%s/fit30.ini", dir);
    setae_output *o = NULL;
    CHECK(setae_output_begin(&o) == SETAE_OK);
    CHECK(setae_fit_output_add(o, ini, &r, "30 decades", err, sizeof err) == SETAE_OK);
    CHECK(setae_output_commit(o, err, sizeof err) == SETAE_OK);
    setae_output_abort(&o);
    setae_material *m = NULL;
    st = setae_material_load(ini, &m, err, sizeof err);
    CHECK(st == SETAE_OK);
    if (st) fprintf(stderr, "%s\n", err);
    if (m) CHECK_CLOSE(setae_material_rho(m), r.E_inf / r.E_0, 1e-12);
    if (m) CHECK(setae_material_nterms(m) == r.n);
    setae_material_free(&m);
    remove(ini);
    rmdir(dir);
  }
  setae_fit_result_clear(&r);
  free(d.x);
  free(d.E);
  free(d.E2);
}

int main(void) {
  fit_should_recover_five_terms(0, 0);
  fit_should_recover_five_terms(0, 5);
  fit_should_recover_five_terms(1, 0);
  fit_should_recover_five_terms(1, 5);
  fit_should_stay_within_the_noise_band(0);
  fit_should_stay_within_the_noise_band(1);
  fit_should_span_thirty_decades();
  CHECK_DONE();
}
