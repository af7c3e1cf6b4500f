/* test_validation_scene_fit.c: scene parameters recovered from a synthetic Schapery pull-off
 * curve (issue 11, part 2): p_c, rho, tau without noise from a start 3x off, and one parameter
 * with 1 % noise whose 95 % interval must cover the truth. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "check.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/solver.h"

#define NDATA 200

/* Q at the times t[] for the scene sc (rtol 1e-10, no event rows; 0 past detachment). */
static int synth(const setae_scene *sc, size_t n, const double t[], double Q[]) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  if (st == SETAE_OK) st = setae_solver_set_rtol(sv, 1e-10);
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

static double now(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The keys of the shipped scene: what applies, what does not, and refused values. */
static void check_keys(setae_scene *sc) {
  char err[200];
  double v = 0;
  CHECK(setae_scene_get_param(sc, "material.rho", &v, err, sizeof err) == SETAE_OK && v == 0.25);
  CHECK(setae_scene_get_param(sc, "material.tau", &v, err, sizeof err) == SETAE_OK && v == 2.0);
  CHECK(setae_scene_get_param(sc, "protocol.t_hold", &v, err, sizeof err) == SETAE_OK &&
        v == 20.0);
  CHECK(setae_scene_get_param(sc, "protocol.V", &v, err, sizeof err) == SETAE_OK && v == 0.002);
  CHECK(setae_scene_get_param(sc, "adhesion.p_c", &v, err, sizeof err) == SETAE_OK);
  CHECK_CLOSE(v, sqrt(0.005 * 1.0 * 4e-5 / 0.000254647909), 1e-14); /* eq. 63 */
  err[0] = 0;
  CHECK(setae_scene_get_param(sc, "adhesion.dl_max", &v, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "adhesion.dl_max") != NULL);
  CHECK(setae_scene_get_param(sc, "foundation.k_inf", &v, err, sizeof err) ==
        SETAE_ERR_INVALID);
  CHECK(strstr(err, "foundation.k_inf") != NULL);
  CHECK(setae_scene_set_param(sc, "foundation.k_inf", 1.0, err, sizeof err) ==
        SETAE_ERR_INVALID);
  CHECK(setae_scene_set_param(sc, "material.nu", 0.3, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "material.nu") != NULL && strchr(err, '\n') == NULL);
  /* a refused value changes nothing */
  CHECK(setae_scene_set_param(sc, "material.rho", 1.5, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_get_param(sc, "material.rho", &v, err, sizeof err) == SETAE_OK && v == 0.25);
  /* set then get round-trips, and the other parameter of the rebuilt part is kept */
  setae_scene *c = setae_scene_clone(sc);
  CHECK(c != NULL);
  if (!c) return;
  CHECK(setae_scene_set_param(c, "material.tau", 3.0, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(c, "material.tau", &v, err, sizeof err) == SETAE_OK && v == 3.0);
  CHECK(setae_scene_get_param(c, "material.rho", &v, err, sizeof err) == SETAE_OK);
  CHECK_CLOSE(v, 0.25, 1e-15);
  CHECK(setae_scene_set_param(c, "protocol.V", 0.004, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(c, "protocol.t_hold", &v, err, sizeof err) == SETAE_OK &&
        v == 20.0);
  CHECK(setae_scene_set_param(c, "adhesion.p_c", 0.03, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(c, "adhesion.p_c", &v, err, sizeof err) == SETAE_OK && v == 0.03);
  CHECK(setae_scene_check(c, err, sizeof err) == SETAE_OK);
  setae_scene_free(&c);
}

int main(int argc, char **argv) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/schapery_standard_solid.ini", argc > 1 ? argv[1] : "models");
  setae_scene *sc = NULL;
  CHECK(setae_scene_load(path, &sc, err, sizeof err) == SETAE_OK);
  if (!sc) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  check_keys(sc);

  const char *const keys[3] = {"adhesion.p_c", "material.rho", "material.tau"};
  double truth[3];
  for (int j = 0; j < 3; j++)
    CHECK(setae_scene_get_param(sc, keys[j], &truth[j], err, sizeof err) == SETAE_OK);

  /* the unloading of the true scene: t_m to t_end */
  setae_solver *sv = NULL;
  CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
  CHECK(sv && setae_solver_run(sv) == SETAE_OK);
  const double t_m = sv ? setae_solver_summary(sv)->t_m : NAN;
  const double t_end = sv ? setae_solver_summary(sv)->t_end : NAN;
  setae_solver_free(&sv);
  CHECK(isfinite(t_m) && isfinite(t_end) && t_end > t_m);
  double t[NDATA], Q[NDATA], Qn[NDATA];
  for (int k = 0; k < NDATA; k++) t[k] = t_m + (t_end - t_m) * (k + 1.0) / (NDATA + 1.0);
  CHECK(synth(sc, NDATA, t, Q) == SETAE_OK);
  printf("data: %d points on (t_m, t_end) = (%.6g, %.6g)\n", NDATA, t_m, t_end);

  /* 1. three parameters, no noise, start (3 p_c, rho/2, 3 tau) */
  const double start[3] = {3 * truth[0], 0.5 * truth[1], 3 * truth[2]};
  setae_scene_fit_result r;
  double t0 = now();
  int st = setae_fit_scene(sc, NDATA, t, Q, 3, keys, start, NULL, &r);
  double dt = now() - t0;
  printf("3-parameter fit: %s (status %d), %zu runs (%zu failed), %.3f s\n", r.message, st,
         r.runs, r.failed_runs, dt);
  CHECK(st == SETAE_OK && r.converged);
  for (int j = 0; j < 3; j++) {
    printf("  %-14s true %.10g start %.6g fit %.10g (rel err %.2g) se %.3g\n", keys[j],
           truth[j], start[j], r.estimate[j], fabs(r.estimate[j] / truth[j] - 1), r.se[j]);
    CHECK_CLOSE(r.estimate[j], truth[j], 1e-6);
    CHECK(!r.singular[j]);
  }
  printf("  rms %.3g (scaled %.3g), s_min/s_max %.3g, corr(p_c,rho) %.3f corr(p_c,tau) %.3f "
         "corr(rho,tau) %.3f\n",
         r.rms, r.rms_scaled, r.sv_ratio, r.corr[1], r.corr[2], r.corr[5]);
  CHECK(r.rms_scaled < 1e-6);
  for (int j = 0; j < 3; j++) CHECK(fabs(r.corr[j * 3 + j] - 1) < 1e-12);
  CHECK(fabs(r.corr[1] - r.corr[3]) < 1e-12);

  /* every corner of the 3x box: p_c and tau x3 or /3, rho x3 (<1), /3 or /2. One start,
   * (3 p_c, 3 rho, tau/3), falls into the elastic limit rho, tau -> 0 (a local minimum of the
   * unloading-only data): it must show as a poor fit (RMS > 5 % of max |Q|) that fails by
   * name (converged = 0, rho or tau degenerate), never as a silent wrong answer; all the others
   * recover the truth to 1e-6. */
  const double fac[2] = {3, 1.0 / 3}, rfac[3] = {3, 1.0 / 3, 0.5};
  int recovered = 0;
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 3; b++)
      for (int c = 0; c < 2; c++) {
        const double s3[3] = {truth[0] * fac[a], truth[1] * rfac[b], truth[2] * fac[c]};
        st = setae_fit_scene(sc, NDATA, t, Q, 3, keys, s3, NULL, &r);
        double e = 0;
        for (int j = 0; j < 3; j++) e = fmax(e, fabs(r.estimate[j] / truth[j] - 1));
        printf("  start (%.3g, %.3g, %.3g) x truth: max rel err %.2g, rms %.2g, %zu runs "
               "(%zu failed): %s\n",
               fac[a], rfac[b], fac[c], e, r.rms_scaled, r.runs, r.failed_runs, r.message);
        CHECK(st == SETAE_OK);
        if (e <= 1e-6) recovered++;
        else {
          printf("    not recovered: p_c %.4g rho %.4g tau %.4g; singular %d %d %d, degenerate "
                 "%d %d %d, s_min/s_max %.3g, converged %d\n",
                 r.estimate[0], r.estimate[1], r.estimate[2], r.singular[0], r.singular[1],
                 r.singular[2], r.degenerate[0], r.degenerate[1], r.degenerate[2], r.sv_ratio,
                 r.converged);
          /* never a silent wrong answer: a poor fit, and it fails by name */
          CHECK(r.rms_scaled > 0.05);
          CHECK(!r.converged && (r.degenerate[1] || r.degenerate[2]));
          CHECK(strstr(r.message, "ran off") != NULL);
        }
      }
  CHECK(recovered >= 11);

  /* the near-singular flag names a parameter (threshold raised above s_min/s_max on purpose) */
  setae_scene_fit_options o = {0};
  o.sv_tol = 0.5;
  st = setae_fit_scene(sc, NDATA, t, Q, 3, keys, start, &o, &r);
  CHECK(st == SETAE_OK && r.singular[0] + r.singular[1] + r.singular[2] >= 1);
  CHECK(strstr(r.message, "not identifiable") != NULL);
  printf("  sv_tol 0.5: %s\n", r.message);

  /* 2. p_c alone with 1 % Gaussian noise (sigma = 0.01 max|Q|, seed 11): the 95 % interval
   * estimate +- 1.96 se must cover the truth */
  double scale = 0;
  for (int k = 0; k < NDATA; k++) scale = fmax(scale, fabs(Q[k]));
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  CHECK(rng != NULL);
  if (!rng) return 1;
  gsl_rng_set(rng, 11);
  for (int k = 0; k < NDATA; k++) Qn[k] = Q[k] + gsl_ran_gaussian(rng, 0.01 * scale);
  gsl_rng_free(rng);
  const double start1[1] = {3 * truth[0]};
  t0 = now();
  st = setae_fit_scene(sc, NDATA, t, Qn, 1, keys, start1, NULL, &r);
  dt = now() - t0;
  printf("1-parameter fit, 1 %% noise: %s, %zu runs, %.2f s\n", r.message, r.runs, dt);
  printf("  p_c true %.10g fit %.10g se %.3g, |err|/se %.3f, rms/scale %.4g\n", truth[0],
         r.estimate[0], r.se[0], fabs(r.estimate[0] - truth[0]) / r.se[0], r.rms_scaled);
  CHECK(st == SETAE_OK && r.converged);
  CHECK(r.se[0] > 0 && fabs(r.estimate[0] - truth[0]) <= 1.96 * r.se[0]);
  CHECK(fabs(r.rms_scaled - 0.01) < 0.002); /* the residual is the noise */

  /* 3. coverage: 100 replicates of 1 % noise (seed 2024), all three parameters from the
   * truth; each 95 % interval must cover the truth in 90 % to 99 % of the fits that converge
   * (and they all must converge) */
  enum { NREP = 100 };
  int cover[3] = {0, 0, 0}, conv = 0;
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  CHECK(rng != NULL);
  if (!rng) return 1;
  gsl_rng_set(rng, 2024);
  t0 = now();
  size_t runs = 0;
  for (int rep = 0; rep < NREP; rep++) {
    for (int k = 0; k < NDATA; k++) Qn[k] = Q[k] + gsl_ran_gaussian(rng, 0.01 * scale);
    st = setae_fit_scene(sc, NDATA, t, Qn, 3, keys, truth, NULL, &r);
    runs += r.runs;
    if (st != SETAE_OK || !r.converged) continue;
    conv++;
    for (int j = 0; j < 3; j++) cover[j] += fabs(r.estimate[j] - truth[j]) <= 1.96 * r.se[j];
  }
  gsl_rng_free(rng);
  dt = now() - t0;
  printf("coverage over %d replicates (%d converged, %zu runs, %.2f s): p_c %d, rho %d, "
         "tau %d\n", NREP, conv, runs, dt, cover[0], cover[1], cover[2]);
  CHECK(conv == NREP);
  for (int j = 0; j < 3; j++) CHECK(cover[j] >= 90 && cover[j] <= 99);

  /* bad input: an inapplicable key, a repeated key, too few points */
  const char *const bad[2] = {"foundation.k_inf", "material.rho"};
  CHECK(setae_fit_scene(sc, NDATA, t, Q, 1, bad, start, NULL, &r) == SETAE_ERR_INVALID);
  CHECK(strstr(r.message, "foundation.k_inf") != NULL);
  const char *const twice[2] = {"material.rho", "material.rho"};
  CHECK(setae_fit_scene(sc, NDATA, t, Q, 2, twice, start, NULL, &r) == SETAE_ERR_INVALID);
  CHECK(setae_fit_scene(sc, 2, t, Q, 2, keys, start, NULL, &r) == SETAE_ERR_INVALID);
  const double rho_bad[1] = {1.5}; /* a start outside the model: bad input, named */
  CHECK(setae_fit_scene(sc, NDATA, t, Q, 1, keys + 1, rho_bad, NULL, &r) == SETAE_ERR_INVALID);
  CHECK(strstr(r.message, "start: material.rho") != NULL);

  setae_scene_free(&sc);
  CHECK_DONE();
}
