/* test_validation_fit_curves.c: setae_fit_scenes beyond one Q(t) curve (issue 11, part 2):
 * Q(delta) curves and their mapping to protocol times (closed form), sigma weights (chi^2 per
 * degree of freedom of the true noise), a joint fit of two retraction speeds, and the fitted
 * scene file (setae_scene_edit) read back. */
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
#include "setae/io.h"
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

/* t_m and t_end of a scene */
static void span(const setae_scene *sc, double *t_m, double *t_end) {
  setae_solver *sv = NULL;
  *t_m = *t_end = NAN;
  if (setae_solver_create(sc, &sv) == SETAE_OK && setae_solver_run(sv) == SETAE_OK) {
    *t_m = setae_solver_summary(sv)->t_m;
    *t_end = setae_solver_summary(sv)->t_end;
  }
  setae_solver_free(&sv);
}

/* 1. delta -> t: step-hold-retract t = t_hold + (delta_max - delta)/V; a table with a loading
 * ramp, a hold and an unloading ramp; force control and an unreached delta refused */
static void delta_times_should_follow_the_protocol(const char *dir) {
  char err[300];
  setae_scene *shr = load(dir, "winkler_slp.ini"), *tab = load(dir, "winkler_table_ramp.ini");
  setae_scene *frc = load(dir, "fibrillar_force_slp.ini");
  CHECK(shr && tab && frc);
  if (!shr || !tab || !frc) return;
  /* delta_max 0.1, t_hold 10, V 0.02 */
  const double d1[5] = {0.1, 0.09, 0.05, -0.02, -0.5};
  double t1[5];
  CHECK(setae_fit_delta_times(shr, 5, d1, t1, err, sizeof err) == SETAE_OK);
  for (int k = 0; k < 5; k++) CHECK_CLOSE(t1[k], 10 + (0.1 - d1[k]) / 0.02, 1e-14);
  /* table 0:0, 2:0.1, 10:0.1, 20:-0.1: up at 0.05/s, held, down at 0.02/s */
  const double d2[6] = {0.02, 0.06, 0.1, 0.08, 0.0, -0.1};
  const double want2[5] = {0.4, 1.2, 10, 11, 15};
  double t2[6];
  int st = setae_fit_delta_times(tab, 5, d2, t2, err, sizeof err);
  CHECK(st == SETAE_OK);
  /* 0.1 is reached at the end of the ramp (t = 2), which is the start of the hold: the next
   * piece where delta changes after the hold starts at t = 10 */
  for (int k = 0; k < 5 && st == SETAE_OK; k++) CHECK_CLOSE(t2[k], want2[k], 1e-14);
  /* -0.1 is the table's very end (t_final): the end of the last moving piece, t = 20; below
   * it, never reached, refused */
  CHECK(setae_fit_delta_times(tab, 6, d2, t2, err, sizeof err) == SETAE_OK);
  CHECK_CLOSE(t2[5], 20.0, 1e-14);
  const double d2b[6] = {0.02, 0.06, 0.1, 0.08, 0.0, -0.1000001};
  err[0] = 0;
  CHECK(setae_fit_delta_times(tab, 6, d2b, t2, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "point 6") != NULL);
  /* down the unloading ramp, then back up: 0.04 is never reached again after 0.03 */
  const double d3[3] = {0.05, 0.03, 0.04};
  err[0] = 0;
  CHECK(setae_fit_delta_times(tab, 3, d3, t2, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK_CLOSE(t2[0], 1.0, 1e-14);
  CHECK_CLOSE(t2[1], 13.5, 1e-14); /* 0.03 on the unloading ramp */
  const double d4[2] = {0.03, 0.05};
  CHECK(setae_fit_delta_times(tab, 2, d4, t2, err, sizeof err) == SETAE_OK); /* both loading */
  const double d5[3] = {0.05, -0.05, 0.0};
  err[0] = 0;
  CHECK(setae_fit_delta_times(tab, 3, d5, t2, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "point 3") != NULL && strstr(err, "not reached") != NULL);
  err[0] = 0;
  CHECK(setae_fit_delta_times(frc, 2, d4, t2, err, sizeof err) == SETAE_ERR_INVALID);
  CHECK(strstr(err, "force") != NULL);
  setae_scene_free(&shr);
  setae_scene_free(&tab);
  setae_scene_free(&frc);
}

/* 2. a Q(delta) pull-off curve of the Schapery scene: p_c and V (which moves the mapping)
 * from 3x off to 1e-6; Q(delta) through setae_fit_model equals Q(t) at the mapped times */
static void delta_curve_fit_should_recover_p_c_and_V(const char *dir) {
  setae_scene *sc = load(dir, "schapery_standard_solid.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  char err[300];
  double t_m, t_end, pc, V, dmax = 0.02;
  span(sc, &t_m, &t_end);
  CHECK(setae_scene_get_param(sc, "adhesion.p_c", &pc, err, sizeof err) == SETAE_OK);
  CHECK(setae_scene_get_param(sc, "protocol.V", &V, err, sizeof err) == SETAE_OK);
  double t[NDATA], d[NDATA], Q[NDATA], Qm[NDATA];
  for (int k = 0; k < NDATA; k++) {
    t[k] = t_m + (t_end - t_m) * 1.1 * (k + 1.0) / NDATA;
    d[k] = dmax - V * (t[k] - t_m);
  }
  CHECK(synth(sc, NDATA, t, Q) == SETAE_OK);
  setae_curve c = {SETAE_CURVE_DELTA, NDATA, d, Q, NULL, "", ""};
  CHECK(setae_fit_model(sc, &c, 0, NULL, NULL, 1e-11, Qm, err, sizeof err) == SETAE_OK);
  double e = 0;
  for (int k = 0; k < NDATA; k++) e = fmax(e, fabs(Qm[k] - Q[k]));
  printf("Q(delta) model against Q(t) at the mapped times: max diff %.2g\n", e);
  CHECK(e <= 1e-13);
  const char *const keys[2] = {"adhesion.p_c", "protocol.V"};
  const double start[2] = {3 * pc, V / 3};
  setae_fit_set set = {sc, &c};
  setae_scene_fit_result r;
  int st = setae_fit_scenes(1, &set, 2, keys, start, NULL, &r);
  printf("Q(delta) fit of p_c, V: %s; p_c %.10g (true %.10g), V %.10g (true %.10g), %zu runs\n",
         r.message, r.estimate[0], pc, r.estimate[1], V, r.runs);
  CHECK(st == SETAE_OK && r.converged && r.weights == SETAE_FIT_WEIGHTS_SCALE);
  CHECK_CLOSE(r.estimate[0], pc, 1e-6);
  CHECK_CLOSE(r.estimate[1], V, 1e-6);
  setae_scene_free(&sc);
}

/* 3. sigma weights: noise of standard deviation sigma_k = 0.005 + 0.02 |Q_k| / max|Q| (in
 * units of max|Q|), fit with those sigma: chi^2/dof near 1 (the 99.9 % band of chi^2 with
 * 148 dof is 0.67..1.43), the estimate within 3.3 se; a curve without sigma refused for
 * SIGMA weights */
static void sigma_weights_should_give_unit_chi2(const char *dir) {
  setae_scene *sc = load(dir, "schapery_standard_solid.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  char err[300];
  double t_m, t_end, pc;
  span(sc, &t_m, &t_end);
  CHECK(setae_scene_get_param(sc, "adhesion.p_c", &pc, err, sizeof err) == SETAE_OK);
  double t[NDATA], Q[NDATA], Qn[NDATA], sg[NDATA], scale = 0;
  for (int k = 0; k < NDATA; k++) t[k] = t_m + (t_end - t_m) * (k + 1.0) / (NDATA + 1.0);
  CHECK(synth(sc, NDATA, t, Q) == SETAE_OK);
  for (int k = 0; k < NDATA; k++) scale = fmax(scale, fabs(Q[k]));
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  CHECK(rng != NULL);
  if (!rng) return;
  gsl_rng_set(rng, 7);
  for (int k = 0; k < NDATA; k++) {
    sg[k] = scale * (0.005 + 0.02 * fabs(Q[k]) / scale);
    Qn[k] = Q[k] + gsl_ran_gaussian(rng, sg[k]);
  }
  gsl_rng_free(rng);
  setae_curve c = {SETAE_CURVE_T, NDATA, t, Qn, sg, "", ""};
  setae_fit_set set = {sc, &c};
  const char *const keys[2] = {"adhesion.p_c", "material.tau"};
  const double start[2] = {2 * pc, 1.0};
  setae_scene_fit_result r;
  int st = setae_fit_scenes(1, &set, 2, keys, start, NULL, &r);
  printf("sigma weights: %s; chi2/dof %.3f, p_c %.6g +- %.2g (true %.6g)\n", r.message,
         r.chi2_dof, r.estimate[0], r.se[0], pc);
  CHECK(st == SETAE_OK && r.converged && r.weights == SETAE_FIT_WEIGHTS_SIGMA);
  CHECK(r.chi2_dof > 0.67 && r.chi2_dof < 1.43);
  CHECK(fabs(r.estimate[0] - pc) < 3.3 * r.se[0]);
  CHECK(fabs(r.estimate[1] - 2.0) < 3.3 * r.se[1]);
  /* relative weights run too, and say so */
  setae_scene_fit_options o = {0};
  o.weights = SETAE_FIT_WEIGHTS_RELATIVE;
  st = setae_fit_scenes(1, &set, 2, keys, start, &o, &r);
  CHECK(st == SETAE_OK && r.converged && r.weights == SETAE_FIT_WEIGHTS_RELATIVE);
  CHECK(fabs(r.estimate[0] - pc) < 0.05 * pc);
  setae_curve c0 = {SETAE_CURVE_T, NDATA, t, Qn, NULL, "", ""};
  setae_fit_set set0 = {sc, &c0};
  o.weights = SETAE_FIT_WEIGHTS_SIGMA;
  CHECK(setae_fit_scenes(1, &set0, 2, keys, start, &o, &r) == SETAE_ERR_INVALID);
  CHECK(strstr(r.message, "sigma") != NULL);
  setae_scene_free(&sc);
}

/* 4. two retraction speeds fitted together: p_c, rho, tau from 3x off to 1e-6; each curve's
 * RMS at the rounding level */
static void joint_fit_should_recover_three_parameters(const char *dir) {
  setae_scene *s1 = load(dir, "schapery_standard_solid.ini");
  CHECK(s1 != NULL);
  if (!s1) return;
  setae_scene *s2 = setae_scene_clone(s1);
  char err[300];
  CHECK(s2 && setae_scene_set_param(s2, "protocol.V", 0.02, err, sizeof err) == SETAE_OK);
  const char *const keys[3] = {"adhesion.p_c", "material.rho", "material.tau"};
  double truth[3];
  for (int j = 0; j < 3; j++)
    CHECK(setae_scene_get_param(s1, keys[j], &truth[j], err, sizeof err) == SETAE_OK);
  double t1[NDATA], Q1[NDATA], t2[NDATA], Q2[NDATA], tm, te;
  span(s1, &tm, &te);
  for (int k = 0; k < NDATA; k++) t1[k] = tm + (te - tm) * (k + 1.0) / NDATA;
  span(s2, &tm, &te);
  for (int k = 0; k < NDATA; k++) t2[k] = tm + (te - tm) * (k + 1.0) / NDATA;
  CHECK(synth(s1, NDATA, t1, Q1) == SETAE_OK && synth(s2, NDATA, t2, Q2) == SETAE_OK);
  setae_curve c1 = {SETAE_CURVE_T, NDATA, t1, Q1, NULL, "", ""},
              c2 = {SETAE_CURVE_T, NDATA, t2, Q2, NULL, "", ""};
  setae_fit_set sets[2] = {{s1, &c1}, {s2, &c2}};
  const double start[3] = {3 * truth[0], truth[1] / 2, 3 * truth[2]};
  setae_scene_fit_result r;
  int st = setae_fit_scenes(2, sets, 3, keys, start, NULL, &r);
  printf("joint fit, V = 0.002 and 0.02: %s; rms per curve %.2g %.2g, %zu runs\n", r.message,
         r.rms_set_scaled[0], r.rms_set_scaled[1], r.runs);
  CHECK(st == SETAE_OK && r.converged && r.nsets == 2 && r.n == 2 * NDATA);
  for (int j = 0; j < 3; j++) CHECK_CLOSE(r.estimate[j], truth[j], 1e-6);
  CHECK(r.rms_set_scaled[0] < 1e-6 && r.rms_set_scaled[1] < 1e-6);
  /* a key one scene lacks: named with its curve */
  setae_scene *w = load(dir, "winkler_slp.ini");
  setae_curve cw = {SETAE_CURVE_T, NDATA, t1, Q1, NULL, "", ""};
  setae_fit_set mix[2] = {{s1, &c1}, {w, &cw}};
  CHECK(w && setae_fit_scenes(2, mix, 3, keys, start, NULL, &r) == SETAE_ERR_INVALID);
  CHECK(strstr(r.message, "curve 2") != NULL);
  setae_scene_free(&w);
  setae_scene_free(&s1);
  setae_scene_free(&s2);
}

/* 5. the fitted scene file: values written in, Gc, b, chi replaced by p_c, read back; a key
 * the file format does not have is refused by the read-back */
static void scene_edit_should_round_trip(const char *dir) {
  char path[1024], err[400];
  snprintf(path, sizeof path, "%s/schapery_standard_solid.ini", dir);
  const char *const keys[4] = {"adhesion.p_c", "material.rho", "material.tau", "protocol.V"};
  const double v[4] = {0.0312345678901234, 0.3141592653589793, 2.718281828459045, 0.0031};
  char *text = NULL;
  size_t len = 0;
  int st = setae_scene_edit(path, "fitted\nby a test", 4, keys, v, &text, &len, err,
                            sizeof err);
  CHECK(st == SETAE_OK && text && len == strlen(text));
  if (st != SETAE_OK) {
    fprintf(stderr, "%s\n", err);
    return;
  }
  CHECK(!strncmp(text, "# fitted\n# by a test\n", 21));
  CHECK(strstr(text, "\n# replaced by the fitted p_c: Gc = 4e-5") != NULL);
  CHECK(strstr(text, "\nrho = 0.31415926535897931\n") != NULL);
  CHECK(strstr(text, "\nn = 601\n") != NULL); /* the rest kept */
  const char *name = "test_fit_curves_edited.ini";
  FILE *f = fopen(name, "w");
  CHECK(f != NULL);
  if (f) {
    fputs(text, f);
    fclose(f);
  }
  setae_scene *sc = NULL;
  CHECK(setae_scene_load(name, &sc, err, sizeof err) == SETAE_OK);
  for (int j = 0; j < 4 && sc; j++) {
    double g;
    CHECK(setae_scene_get_param(sc, keys[j], &g, err, sizeof err) == SETAE_OK);
    CHECK_CLOSE(g, v[j], 1e-15);
  }
  setae_scene_free(&sc);
  remove(name);
  free(text);
  text = NULL;
  const char *const bad[1] = {"material.nu"};
  const double one[1] = {0.3};
  err[0] = 0;
  CHECK(setae_scene_edit(path, NULL, 1, bad, one, &text, &len, err, sizeof err) != SETAE_OK);
  CHECK(text == NULL && strstr(err, "does not load") != NULL);
  CHECK(setae_scene_edit("no/such.ini", NULL, 1, keys, v, &text, &len, err, sizeof err) ==
        SETAE_ERR_IO);
}

/* 6. every shipped homogenized scene: each key that applies, set to a new value, written in
 * and read back */
static void scene_edit_should_cover_the_shipped_scenes(const char *dir) {
  static const char *const names[] = {
      "fibrillar_force_creep.ini", "fibrillar_force_slp.ini", "fibrillar_force_table.ini",
      "fibrillar_ramp.ini", "fibrillar_step.ini", "pc_winkler.ini", "schapery_standard_solid.ini",
      "schapery_winkler.ini", "winkler_none.ini", "winkler_slp.ini", "winkler_table_ramp.ini",
      "slp_standard_solid.ini", "fig2_eps1_5.ini", "fig3_eps0_1.ini",
      "discrete_sphere_halfspace.ini", "discrete_flat_layer.ini"};
  static const char *const all[] = {
      "adhesion.p_c", "adhesion.dl_max", "foundation.k_inf", "material.rho", "material.tau",
      "protocol.t_hold", "protocol.V", "protocol.delta_max", "protocol.Q_max", "adhesion.P_c",
      "foundation.E_inf", "foundation.b", "foundation.l", "foundation.spacing"};
  int edits = 0;
  for (size_t f = 0; f < sizeof names / sizeof names[0]; f++) {
    char path[1024], err[400];
    snprintf(path, sizeof path, "%s/%s", dir, names[f]);
    setae_scene *sc = load(dir, names[f]);
    CHECK(sc != NULL);
    if (!sc) continue;
    const char *keys[14];
    double v[14];
    size_t n = 0;
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
      double x;
      if (setae_scene_get_param(sc, all[i], &x, err, sizeof err) != SETAE_OK) continue;
      keys[n] = all[i];
      v[n++] = strcmp(all[i], "material.rho") ? 1.25 * x : 0.5 * x;
    }
    char *text = NULL;
    size_t len;
    int st = setae_scene_edit(path, "edited", n, keys, v, &text, &len, err, sizeof err);
    if (st != SETAE_OK) fprintf(stderr, "%s: %s\n", names[f], err);
    CHECK(st == SETAE_OK);
    edits += (int)n;
    free(text);
    setae_scene_free(&sc);
  }
  printf("scene edit: %d keys over %zu shipped scenes written and read back\n", edits,
         sizeof names / sizeof names[0]);
  CHECK(edits >= 30);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  delta_times_should_follow_the_protocol(dir);
  delta_curve_fit_should_recover_p_c_and_V(dir);
  sigma_weights_should_give_unit_chi2(dir);
  joint_fit_should_recover_three_parameters(dir);
  scene_edit_should_round_trip(dir);
  scene_edit_should_cover_the_shipped_scenes(dir);
  CHECK_DONE();
}
