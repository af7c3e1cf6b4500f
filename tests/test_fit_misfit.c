/* test_fit_misfit.c: a fit whose residuals are systematic is a misfit, not converged (issue 21,
 * "results that tell the truth"), on setae_fit_scenes and setae_fit_prony:
 *  (a) data the model cannot represent give misfit = 1: a Schapery pull-off curve (tau = 2)
 *      fitted by p_c alone on the scene with tau = 0.5; the same curve with a smooth bias of
 *      3 % of max|Q| added; a two-term relaxation E(t) (taus 1e-3 and 1 s, a closed form) fitted
 *      with one Prony term;
 *  (b) data from the model itself with independent Gaussian noise (GSL RNG, fixed seeds) give
 *      converged with misfit = 0 on every seed;
 *  (c) the curve with Q negated (tension positive) is named sign-flipped;
 *  (d) an exact fit (residuals at the rounding level) is not tested into a misfit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "check.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/scene.h"
#include "setae/solver.h"

#define NDATA 150

static setae_scene *load(const char *dir, const char *name) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) fprintf(stderr, "%s\n", err);
  return sc;
}

/* Q at times t[] of scene sc, rtol 1e-11, 0 past detachment (the solver directly) */
static int synth(const setae_scene *sc, size_t n, const double t[], double Q[]) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  if (st == SETAE_OK) st = setae_solver_set_rtol(sv, 1e-11);
  if (st == SETAE_OK) st = setae_solver_set_event_rows(sv, 0);
  if (st == SETAE_OK) st = setae_solver_set_output_times(sv, n, t);
  if (st == SETAE_OK) st = setae_solver_run(sv);
  if (st == SETAE_OK) {
    size_t nr = setae_solver_nrows(sv);
    const setae_row *r = setae_solver_rows(sv);
    for (size_t k = 0; k < n; k++) Q[k] = k < nr ? r[k].Q : 0.0;
  }
  setae_solver_free(&sv);
  return st;
}

static void span(const setae_scene *sc, double *t_m, double *t_end) {
  setae_solver *sv = NULL;
  *t_m = *t_end = NAN;
  if (setae_solver_create(sc, &sv) == SETAE_OK && setae_solver_run(sv) == SETAE_OK) {
    *t_m = setae_solver_summary(sv)->t_m;
    *t_end = setae_solver_summary(sv)->t_end;
  }
  setae_solver_free(&sv);
}

/* the unloading curve of the Schapery scene (p_c 0.028, rho 0.25, tau 2) with noise of
 * sigma = 0.005 max|Q| (seed), plus bias * max|Q| sin(pi k/NDATA), sign sgn; sigma in sg */
static double t_[NDATA], Q0_[NDATA];
static double scale_;
static void curve(const setae_scene *sc, unsigned long seed, double bias, double sgn,
                  double Q[], double sg[]) {
  static int made = 0;
  if (!made) {
    double t_m, t_end;
    span(sc, &t_m, &t_end);
    for (int k = 0; k < NDATA; k++) t_[k] = t_m + (t_end - t_m) * (k + 1.0) / (NDATA + 1.0);
    CHECK(synth(sc, NDATA, t_, Q0_) == SETAE_OK);
    scale_ = 0;
    for (int k = 0; k < NDATA; k++) scale_ = fmax(scale_, fabs(Q0_[k]));
    made = 1;
  }
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (int k = 0; k < NDATA; k++) {
    sg[k] = 0.005 * scale_;
    Q[k] = sgn * (Q0_[k] + bias * scale_ * sin(3.14159265358979323846 * k / NDATA) +
                  gsl_ran_gaussian(rng, sg[k]));
  }
  gsl_rng_free(rng);
}

static int fit_pc(const setae_scene *sc, double Q[], double sg[], setae_scene_fit_result *r) {
  setae_curve c = {SETAE_CURVE_T, NDATA, t_, Q, sg, "", ""};
  setae_fit_set set = {sc, &c};
  const char *const keys[1] = {"adhesion.p_c"};
  const double start[1] = {0.05};
  return setae_fit_scenes(1, &set, 1, keys, start, NULL, r);
}

static void scene_fits(const char *dir) {
  setae_scene *sc = load(dir, "schapery_standard_solid.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  double Q[NDATA], sg[NDATA];
  setae_scene_fit_result r;
  /* (b) the model itself plus noise: converged, no misfit, on every seed */
  int alarms = 0;
  for (unsigned long seed = 1; seed <= 8; seed++) {
    curve(sc, seed, 0, 1, Q, sg);
    int st = fit_pc(sc, Q, sg, &r);
    printf("model + noise, seed %lu: %s; runs z %.3g, lag-1 %.3g (z %.3g), chi2/dof %.3f\n",
           seed, r.message, r.runs_z, r.lag1_autocorr, r.lag1_z, r.chi2_dof);
    CHECK(st == SETAE_OK && r.converged && r.resid_tested);
    alarms += r.misfit;
    CHECK(strncmp(r.message, "converged", 9) == 0 || r.misfit);
    CHECK(r.sign_flipped == 0);
  }
  CHECK(alarms == 0);
  /* (a) a smooth bias of 3 % max|Q| (6 sigma at its peak): misfit, converged numerically */
  curve(sc, 3, 0.03, 1, Q, sg);
  int st = fit_pc(sc, Q, sg, &r);
  printf("model + 3%% bias: %s\n", r.message);
  CHECK(st == SETAE_OK && r.converged && r.misfit);
  CHECK(strncmp(r.message, "misfit: systematic residuals", 28) == 0);
  CHECK(r.runs_z < SETAE_FIT_RUNS_Z_MIN || r.lag1_z > SETAE_FIT_LAG1_Z_MAX);
  CHECK(r.sign_flipped == 0);
  /* (a) a different model: tau = 0.5 where the data have tau = 2 */
  setae_scene *wrong = setae_scene_clone(sc);
  char err[300];
  CHECK(wrong && setae_scene_set_param(wrong, "material.tau", 0.5, err, sizeof err) == SETAE_OK);
  curve(sc, 4, 0, 1, Q, sg);
  st = fit_pc(wrong, Q, sg, &r);
  printf("tau 0.5 model on tau 2 data: %s\n", r.message);
  CHECK(st == SETAE_OK && r.converged && r.misfit && r.runs_z < SETAE_FIT_RUNS_Z_MIN);
  /* (c) Q negated (tension positive): the fit cannot follow, and the data are named */
  curve(sc, 5, 0, -1, Q, sg);
  st = fit_pc(sc, Q, sg, &r);
  printf("negated data: %s; %s\n", r.message, r.sign_message);
  CHECK(st == SETAE_OK && (!r.converged || r.misfit));
  CHECK(r.sign_flipped == 1 && r.sign_cosine < SETAE_FIT_FLIP_COSINE);
  CHECK(strstr(r.sign_message, "data Q looks sign-flipped") != NULL);
  CHECK(strstr(r.sign_message, "setae's convention is Q > 0 in compression") != NULL);
  /* (d) exact data (no noise, no sigma: scale weights): the residuals are the solver's error,
   * below the floor, so not a misfit whatever their pattern */
  setae_curve c = {SETAE_CURVE_T, NDATA, t_, Q0_, NULL, "", ""};
  setae_fit_set set = {sc, &c};
  const char *const keys[1] = {"adhesion.p_c"};
  const double start[1] = {0.05};
  st = setae_fit_scenes(1, &set, 1, keys, start, NULL, &r);
  printf("exact data: %s; rms/scale %.3g, runs z %.3g, lag-1 z %.3g\n", r.message,
         r.rms / r.scale, r.runs_z, r.lag1_z);
  CHECK(st == SETAE_OK && r.converged && !r.misfit && r.rms < SETAE_FIT_MISFIT_FLOOR * r.scale);
  setae_scene_free(&wrong);
  setae_scene_free(&sc);
}

/* E(t) = 1 + sum g_i exp(-t/tau_i) [MPa] at 60 points over 1e-5..1e3 s, times (1 + noise) */
static void prony_fits(void) {
  enum { N = 60 };
  double x[N], E[N];
  setae_fit_data d = {0};
  d.kind = SETAE_FIT_RELAXATION;
  d.n = N;
  d.x = x;
  d.E = E;
  snprintf(d.x_name, sizeof d.x_name, "t");
  d.x_scale = d.E_scale = 1;
  for (int k = 0; k < N; k++) x[k] = pow(10.0, -5 + 8.0 * k / (N - 1));
  setae_fit_result r;
  char err[300];
  /* (a) two terms a decade and more apart, fitted with one */
  for (int k = 0; k < N; k++) E[k] = 1e6 * (1 + 5 * exp(-x[k] / 1e-3) + 10 * exp(-x[k] / 1.0));
  setae_fit_options one = {1};
  int st = setae_fit_prony(&d, &one, &r, err, sizeof err);
  printf("two-term E(t), one term: rms %.3g, runs z %.3g, lag-1 %.3g (z %.3g), misfit %d\n",
         r.rms, r.runs_z, r.lag1_autocorr, r.lag1_z, r.misfit);
  CHECK(st == SETAE_OK && r.resid_tested && r.misfit);
  setae_fit_result_clear(&r);
  /* (d) the same with terms = auto: exact, below the floor, no misfit */
  setae_fit_options autot = {0};
  st = setae_fit_prony(&d, &autot, &r, err, sizeof err);
  printf("two-term E(t), auto: %zu terms, rms %.3g, misfit %d\n", r.n, r.rms, r.misfit);
  CHECK(st == SETAE_OK && !r.misfit);
  setae_fit_result_clear(&r);
  /* (b) one term plus 0.5 % independent noise, fitted with one term: no misfit, any seed */
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  int alarms = 0;
  for (unsigned long seed = 1; seed <= 10; seed++) {
    gsl_rng_set(rng, seed);
    for (int k = 0; k < N; k++)
      E[k] = 1e6 * (1 + 9 * exp(-x[k] / 0.1)) * (1 + gsl_ran_gaussian(rng, 0.005));
    st = setae_fit_prony(&d, &one, &r, err, sizeof err);
    CHECK(st == SETAE_OK && r.resid_tested);
    if (r.misfit)
      printf("one-term E(t) + noise, seed %lu: false alarm, runs z %.3g, lag-1 z %.3g\n", seed,
             r.runs_z, r.lag1_z);
    alarms += r.misfit;
    setae_fit_result_clear(&r);
  }
  printf("one-term E(t) + 0.5%% noise, one term: %d misfits in 10 seeds\n", alarms);
  CHECK(alarms == 0);
  gsl_rng_free(rng);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  scene_fits(dir);
  prony_fits();
  CHECK_DONE();
}
