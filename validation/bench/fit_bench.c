/* fit_bench.c: the speed of one scene fit (issue 11: three parameters, a 500-point curve, under
 * 1 s on the homogenized model). The Schapery scene models/schapery_standard_solid.ini, its
 * unloading sampled at n points with 1 % Gaussian noise, fitted for p_c, rho, tau from a start
 * 1.5x off (rho x 0.75), at the fit's default rtol 1e-10 and at 1e-8. For each n and rtol, REPS
 * fits (different noise seeds): the median wall time of a fit, the runs it took and the time
 * of one run, and the largest error of the estimates against the truth in standard errors.
 * A program, not a test. Usage: setae_fit_bench MODELS_DIR OUT.csv [REPS = 5]
 * Progress on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/solver.h"

static double now(void) {
  struct timespec ts;
  timespec_get(&ts, TIME_UTC);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: setae_fit_bench MODELS_DIR OUT.csv [REPS]\n");
    return 2;
  }
  const int reps = argc > 3 ? atoi(argv[3]) : 5;
  if (reps < 1 || reps > 100) {
    fprintf(stderr, "setae_fit_bench: REPS must be 1 to 100\n");
    return 2;
  }
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/schapery_standard_solid.ini", argv[1]);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  const char *const keys[3] = {"adhesion.p_c", "material.rho", "material.tau"};
  double truth[3];
  for (int j = 0; j < 3; j++) setae_scene_get_param(sc, keys[j], &truth[j], err, sizeof err);
  setae_solver *sv = NULL;
  if (setae_solver_create(sc, &sv) || setae_solver_run(sv)) {
    fprintf(stderr, "setae_fit_bench: the truth run failed\n");
    return 1;
  }
  const double t_m = setae_solver_summary(sv)->t_m, t_end = setae_solver_summary(sv)->t_end;
  setae_solver_free(&sv);
  FILE *out = fopen(argv[2], "w");
  if (!out) {
    fprintf(stderr, "setae_fit_bench: cannot write %s\n", argv[2]);
    return 1;
  }
  fprintf(out, "# setae_fit_bench: one 3-parameter fit (p_c, rho, tau) of the Schapery scene, "
               "median of %d\n", reps);
  fprintf(out, "n,rtol,fit_s_median,fit_s_max,runs_median,run_us,max_err_over_se,converged\n");
  const size_t ns[] = {100, 200, 500, 1000, 2000};
  const double rtols[] = {1e-10, 1e-8};
  const double start[3] = {1.5 * truth[0], 0.75 * truth[1], 1.5 * truth[2]};
  for (size_t ir = 0; ir < 2; ir++)
    for (size_t in = 0; in < sizeof ns / sizeof ns[0]; in++) {
      const size_t n = ns[in];
      double *t = malloc(n * sizeof *t), *Q = malloc(n * sizeof *Q), *Qn = malloc(n * sizeof *Qn);
      double times[100], runs[100], worst = 0;
      int conv = 0;
      if (!t || !Q || !Qn) return 1;
      for (size_t k = 0; k < n; k++) t[k] = t_m + (t_end - t_m) * ((double)k + 1.0) / ((double)n + 1.0);
      setae_curve c0 = {SETAE_CURVE_T, n, t, Q, NULL, "", ""};
      if (setae_fit_model(sc, &c0, 0, NULL, NULL, 1e-11, Q, err, sizeof err)) return 1;
      double qmax = 0;
      for (size_t k = 0; k < n; k++) qmax = fmax(qmax, fabs(Q[k]));
      gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
      if (!rng) return 1;
      for (int rep = 0; rep < reps; rep++) {
        gsl_rng_set(rng, 100 + (unsigned long)rep);
        for (size_t k = 0; k < n; k++) Qn[k] = Q[k] + gsl_ran_gaussian(rng, 0.01 * qmax);
        setae_curve c = {SETAE_CURVE_T, n, t, Qn, NULL, "", ""};
        setae_fit_set set = {sc, &c};
        setae_scene_fit_options o = {0};
        o.rtol = rtols[ir];
        setae_scene_fit_result r;
        double t0 = now();
        int st = setae_fit_scenes(1, &set, 3, keys, start, &o, &r);
        times[rep] = now() - t0;
        runs[rep] = (double)r.runs;
        if (st == SETAE_OK && r.converged) {
          conv++;
          for (int j = 0; j < 3; j++) worst = fmax(worst, fabs(r.estimate[j] - truth[j]) / r.se[j]);
        }
      }
      gsl_rng_free(rng);
      double tmax = 0;
      for (int rep = 0; rep < reps; rep++) tmax = fmax(tmax, times[rep]);
      gsl_sort(times, 1, (size_t)reps);
      gsl_sort(runs, 1, (size_t)reps);
      const double tmed = times[reps / 2], rmed = runs[reps / 2];
      fprintf(out, "%zu,%.0e,%.6f,%.6f,%.0f,%.1f,%.3f,%d\n", n, rtols[ir], tmed, tmax, rmed,
              1e6 * tmed / rmed, worst, conv);
      fprintf(stderr, "n = %4zu rtol %.0e: median %.4f s a fit (max %.4f), %.0f runs, %.1f us a "
                      "run, worst |err|/se %.2f, %d/%d converged\n",
              n, rtols[ir], tmed, tmax, rmed, 1e6 * tmed / rmed, worst, conv, reps);
      free(t);
      free(Q);
      free(Qn);
    }
  setae_scene_free(&sc);
  return fclose(out) ? 1 : 0;
}
