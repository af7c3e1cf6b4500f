/* test_scene_param.c: scene parameters by key (setae_scene_set_param / _get_param), the t,Q
 * curve reader, and a Winkler/SLP fit of k_inf and dl_max (setae/fit.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scene/scene_impl.h"
#include "util/fault.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/solver.h"

static setae_scene *load(const char *dir, const char *name) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) fprintf(stderr, "%s\n", err);
  return sc;
}

static void winkler_keys_should_apply(setae_scene *sc) {
  char err[200];
  double v = 0;
  CHECK(setae_scene_get_param(sc, "foundation.k_inf", &v, err, sizeof err) == SETAE_OK &&
        v == 0.01);
  CHECK(setae_scene_get_param(sc, "adhesion.dl_max", &v, err, sizeof err) == SETAE_OK &&
        v == 0.06666666667);
  CHECK(setae_scene_get_param(sc, "adhesion.p_c", &v, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "adhesion.p_c") == err);
  CHECK(setae_scene_set_param(sc, "adhesion.dl_max", 0.05, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(sc, "adhesion.dl_max", &v, err, sizeof err) == SETAE_OK &&
        v == 0.05);
  CHECK(setae_scene_set_param(sc, "foundation.k_inf", 0.02, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_k_inf(sc) == 0.02);
  CHECK(setae_scene_set_param(sc, "foundation.k_inf", -1, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_k_inf(sc) == 0.02);
  CHECK(setae_scene_set_param(sc, "protocol.t_hold", 5, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(sc, "protocol.t_hold", &v, err, sizeof err) == SETAE_OK && v == 5);
  CHECK(setae_scene_get_param(sc, "protocol.V", &v, err, sizeof err) == SETAE_OK && v == 0.02);
  CHECK(setae_scene_set_param(sc, NULL, 1, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_param(sc, "", 1, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_param(sc, "adhesion.p_c", 1, NULL, 0) == SETAE_ERR_INVALID);
}

static void pc_law_key_should_keep_the_law(const char *dir) {
  setae_scene *sc = load(dir, "pc_winkler.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  char err[200];
  double v = 0;
  CHECK(setae_scene_set_param(sc, "adhesion.p_c", 0.003, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_adhesion(sc) == SETAE_ADHESION_PC);
  CHECK(setae_scene_get_param(sc, "adhesion.p_c", &v, err, sizeof err) == SETAE_OK &&
        v == 0.003);
  setae_scene_free(&sc);
}

static void curve_reader_should_read_and_refuse(void) {
  const char *path = "test_scene_param_curve.csv";
  char err[300];
  setae_curve c;
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fputs("\xEF\xBB\xBF# a comment\n\n t , Q \r\n0,1\n0.5, -2e-3\r\n1,3\n", f);
  fclose(f);
  CHECK(setae_fit_curve_read(path, &c, err, sizeof err) == SETAE_OK);
  CHECK(c.axis == SETAE_CURVE_T && c.n == 3 && c.x && c.Q && !c.sigma && c.x[1] == 0.5 &&
        c.Q[1] == -2e-3 && c.Q[2] == 3);
  setae_curve_free(&c);
  CHECK(c.x == NULL && c.n == 0);
  /* Q(delta) with sigma: delta may fall and rise again, and be negative */
  f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fputs("delta,Q,sigma\n0.02,1,0.1\n0.01,0.5,0.1\n-0.001,-0.2,0.05\n0.005,0.1,0.1\n", f);
  fclose(f);
  CHECK(setae_fit_curve_read(path, &c, err, sizeof err) == SETAE_OK);
  CHECK(c.axis == SETAE_CURVE_DELTA && c.n == 4 && c.sigma && c.sigma[2] == 0.05 &&
        c.x[2] == -0.001 && c.x[3] == 0.005);
  setae_curve_free(&c);
  /* issue 21: equal t with another Q is a jump (kept), extra columns are ignored by name: the
   * refusals are a t that goes back and a second Q column */
  const char *bad[] = {"t,E\n0,1\n",          "t,Q\n1,1\n0,2\n",    "t,Q\n0,nan\n",
                       "t,Q\n0,1,2\n",        "t,Q\n-1,1\n",        "",
                       "delta,Q\n1,1\n1,2\n", "t,Q,sigma\n0,1,0\n", "t,Q,sigma\n0,1\n",
                       "t,Q,Q\n0,1,1\n",      "t,Q\n"};
  const char *want[] = {":1: expected the header", ":3: column t",         ":2: column Q",
                        ":2: expected 2",          ":2: column t",         "no 't,Q' or",
                        ":3: column delta",        ":2: column sigma",     ":2: expected 3",
                        ":1: column 3",            ":1: no data rows"};
  for (int i = 0; i < 11; i++) {
    f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f) return;
    fputs(bad[i], f);
    fclose(f);
    err[0] = 0;
    CHECK(setae_fit_curve_read(path, &c, err, sizeof err) == SETAE_ERR_PARSE);
    CHECK(c.x == NULL && c.Q == NULL && c.n == 0);
    if (!strstr(err, want[i])) fprintf(stderr, "case %d: %s\n", i, err);
    CHECK(strstr(err, want[i]) != NULL && strchr(err, '\n') == NULL);
  }
  remove(path);
  CHECK(setae_fit_curve_read("no/such/file.csv", &c, err, sizeof err) == SETAE_ERR_IO);
}

/* k_inf and dl_max of the SLP scene back from its own unloading, started 2x off */
static void slp_fit_should_recover_k_inf_and_dl_max(const char *dir) {
  setae_scene *sc = load(dir, "winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  enum { N = 100 };
  double t[N], Q[N];
  setae_solver *sv = NULL;
  CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
  CHECK(sv && setae_solver_run(sv) == SETAE_OK);
  const double t_m = sv ? setae_solver_summary(sv)->t_m : NAN;
  const double t_end = sv ? setae_solver_summary(sv)->t_end : NAN;
  setae_solver_free(&sv);
  for (int k = 0; k < N; k++) t[k] = t_m + (t_end - t_m) * (k + 1.0) / (N + 1.0);
  CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
  CHECK(sv && setae_solver_set_rtol(sv, 1e-10) == SETAE_OK);
  CHECK(sv && setae_solver_set_event_rows(sv, 0) == SETAE_OK);
  CHECK(sv && setae_solver_set_output_times(sv, N, t) == SETAE_OK);
  CHECK(sv && setae_solver_run(sv) == SETAE_OK);
  size_t nr = sv ? setae_solver_nrows(sv) : 0;
  for (size_t k = 0; k < N; k++) Q[k] = k < nr ? setae_solver_rows(sv)[k].Q : 0.0;
  setae_solver_free(&sv);
  const char *const keys[2] = {"foundation.k_inf", "adhesion.dl_max"};
  const double start[2] = {0.02, 0.06666666667 / 2};
  setae_scene_fit_result r;
  int st = setae_fit_scene(sc, N, t, Q, 2, keys, start, NULL, &r);
  printf("slp fit: %s; k_inf %.12g dl_max %.12g, %zu runs (%zu failed)\n", r.message,
         r.estimate[0], r.estimate[1], r.runs, r.failed_runs);
  CHECK(st == SETAE_OK && r.converged);
  CHECK_CLOSE(r.estimate[0], 0.01, 1e-6);
  CHECK_CLOSE(r.estimate[1], 0.06666666667, 1e-6);
  setae_scene_free(&sc);
}

/* Every allocation of a fit may fail (fault site ALLOC armed at each k in turn): the fit
 * reports it (never SETAE_OK, always a message) and does not crash; a solver that fails from
 * the start (RESIDUAL armed at 0) is SETAE_ERR_SOLVER naming the start. */
static void fit_should_report_failures(const char *dir) {
  setae_scene *sc = load(dir, "winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  enum { N = 20 };
  double t[N], Q[N];
  for (int k = 0; k < N; k++) {
    t[k] = 10.5 + 0.1 * k;
    Q[k] = 0.01 * (1.0 - 0.04 * k);
  }
  const char *const keys[1] = {"adhesion.dl_max"};
  const double start[1] = {0.05};
  setae_scene_fit_result r;
  setae_fault_reset();
  int st0 = setae_fit_scene(sc, N, t, Q, 1, keys, start, NULL, &r);
  long count = setae_fault_count(SETAE_FAULT_ALLOC);
  CHECK(st0 == SETAE_OK && count > 0);
  long tried = 0;
  for (long k = 0; k < count; k++, tried++) {
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_ALLOC, k);
    int st = setae_fit_scene(sc, N, t, Q, 1, keys, start, NULL, &r);
    setae_fault_reset();
    if (st == SETAE_OK || !r.message[0]) fprintf(stderr, "alloc %ld: status %d\n", k, st);
    CHECK(st != SETAE_OK && r.message[0]);
  }
  printf("alloc faults: %ld allocation sites tried\n", tried);
  setae_fault_arm(SETAE_FAULT_RESIDUAL, 0);
  int st = setae_fit_scene(sc, N, t, Q, 1, keys, start, NULL, &r);
  setae_fault_reset();
  printf("residual fault: %d, %s\n", st, r.message);
  CHECK(st == SETAE_ERR_SOLVER && strstr(r.message, "start") != NULL);
  /* runs that start failing in the middle of the fit: counted, and reported */
  setae_fault_reset();
  (void)setae_fit_scene(sc, N, t, Q, 1, keys, start, NULL, &r);
  long nres = setae_fault_count(SETAE_FAULT_RESIDUAL);
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_RESIDUAL, nres / 2);
  st = setae_fit_scene(sc, N, t, Q, 1, keys, start, NULL, &r);
  setae_fault_reset();
  printf("residual fault mid-fit: %d, %zu of %zu runs failed, %s\n", st, r.failed_runs, r.runs,
         r.message);
  CHECK(st == SETAE_ERR_SOLVER && r.failed_runs > 0 && r.message[0]);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  setae_scene *sc = load(dir, "winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return 1;
  winkler_keys_should_apply(sc);
  setae_scene_free(&sc);
  pc_law_key_should_keep_the_law(dir);
  curve_reader_should_read_and_refuse();
  slp_fit_should_recover_k_inf_and_dl_max(dir);
  fit_should_report_failures(dir);
  CHECK_DONE();
}
