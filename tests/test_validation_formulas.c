/* test_validation_formulas.c: the validity criterion of setae/formulas.h against the true error.
 * For each mapped formula (eqs. 69, 85, 89, and 87, 89+69, E8, 79, 90) and each contour (1 % and
 * 10 %), the retraction speed is set so that the criterion's predicted error is a factor 3 below
 * and a factor 3 above the contour (found from the criterion alone, no solver), and the true error
 * (the formula against the solver at rtol 1e-10) must fall in the same class: holds (<= 1 %),
 * rough (<= 10 %), beyond. On the standard solid at rho = 0.01, 0.1, 0.5 and on the shipped
 * 8-term Prony material (scaled to rho = 0.1). Then the two gates: the strong-adhesion threshold
 * (eq. 85 off by more than 10 % below it, E8 off by more than 10 % above it) and the dwell (a
 * short dwell makes eq. 89 "does not apply: short dwell" and its true error exceeds 10 %). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static const double KK = 0.02, RR = 3.0, D00 = 0.05;

static int cls(double e) { return e <= 1e-2 ? 0 : e <= 1e-1 ? 1 : 2; }

static int params_at(const setae_material *m, double P, double eps1, double tm,
                     setae_formulas_params *p) {
  setae_formulas_params q;
  if (setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, KK, RR, D00, tm, 1, P * D00 * KK, &q))
    return 1;
  return setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, KK, RR, D00, tm,
                                   D00 / (eps1 * q.tau_R), P * D00 * KK, p);
}

static double predicted(const setae_material *m, setae_formula_id id, double P, double eps1,
                        double tm) {
  setae_formulas_params p;
  double E = NAN;
  if (params_at(m, P, eps1, tm, &p)) return NAN;
  setae_formulas_judge(id, &p, &E, NULL);
  return E;
}

/* eps1 with predicted(eps1) = target (the prediction grows with eps1), by bisection in log */
static double eps1_for(const setae_material *m, setae_formula_id id, double P, double tm,
                       double target) {
  double lo = -14, hi = 3;
  if (!(predicted(m, id, P, pow(10, lo), tm) < target) ||
      !(predicted(m, id, P, pow(10, hi), tm) > target))
    return NAN;
  for (int it = 0; it < 80; it++) {
    double mid = 0.5 * (lo + hi);
    if (predicted(m, id, P, pow(10, mid), tm) < target) lo = mid;
    else hi = mid;
  }
  return pow(10, 0.5 * (lo + hi));
}

/* the true error of formula id (and its verdict) at (P, eps1, t_m); 1 on failure */
static int true_error(const setae_material *m, setae_formula_id id, double P, double eps1,
                      double tm, double *err, setae_verdict *v, const char **why) {
  setae_formulas_params q;
  if (params_at(m, P, eps1, tm, &q)) return 1;
  setae_scene *sc = NULL;
  setae_protocol *pr = NULL;
  setae_formulas *f = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st
          : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, tm, q.V, &pr);
  st = st ? st : setae_scene_set_protocol(sc, pr);
  st = st ? st : setae_scene_set_adhesion_schapery(sc, P * D00 * KK);
  st = st ? st : setae_formulas_create(sc, &f);
  st = st ? st : setae_formulas_set_rtol(f, 1e-10, 0);
  st = st ? st : setae_formulas_run(f);
  if (!st) {
    const setae_formula_row *r = setae_formulas_rows(f);
    *err = r[id].rel_diff;
    *v = r[id].verdict;
    if (why) *why = r[id].reason;
  } else {
    fprintf(stderr, "run failed: %s\n", f ? setae_formulas_message(f) : setae_strerror(st));
  }
  setae_formulas_free(&f);
  setae_protocol_free(&pr);
  setae_scene_free(&sc);
  return st != 0;
}

static int npoints = 0;

/* both sides of both contours for formula id at P (long dwell: 40 tau_max): predicted errors a
 * factor 3 from each contour, except outside the 10 % contour of eqs. 85, 87 and E8, where the
 * criterion is conservative (their true errors grow slowly there, validation/README.md) and the
 * point is at 3 times the eps1 at which the prediction reaches 1 */
static void contours(const char *name, const setae_material *m, setae_formula_id id, double P) {
  const double tm = 40 * setae_material_tau(m)[0];
  const int cons = id == SETAE_FORMULA_EQ85 || id == SETAE_FORMULA_EQ87 || id == SETAE_FORMULA_E8;
  const double targets[] = {1e-2 / 3, 3e-2, 1e-1 / 3, cons ? 1.0 : 3e-1};
  for (int k = 0; k < 4; k++) {
    double e1 = eps1_for(m, id, P, tm, targets[k]), err = NAN;
    if (cons && k == 3) e1 *= 3;
    setae_verdict v = SETAE_VERDICT_DOES_NOT_APPLY;
    CHECK(isfinite(e1));
    if (!isfinite(e1)) continue;
    CHECK(true_error(m, id, P, e1, tm, &err, &v, NULL) == 0);
    npoints++;
    int want = cls(targets[k]);
    printf("%-16s eq %-5s P %-6g eps1 %-11.4g predicted %-9.3g true %-9.3g %s\n", name,
           setae_formulas_label(id), P, e1, predicted(m, id, P, e1, tm), err,
           setae_verdict_name(v));
    CHECK((int)v == want); /* the verdict is the predicted class */
    /* and the true error is in it; issue 21: beyond the 10 % contour of a spectrum with terms
     * that relax during the incubation (fast terms, formulas.h) the criterion may be
     * conservative (a fast term switches the prediction to the relaxed rho' bound) */
    setae_formulas_params q;
    const int fast = k == 3 && params_at(m, P, e1, tm, &q) == 0 && q.n_fast > 0;
    if (fast) CHECK(cls(err) <= want);
    else CHECK(cls(err) == want);
  }
}

int main(int argc, char **argv) {
  const char *models = argc > 1 ? argv[1] : "models";
  char path[4096], err[512];
  setae_material *ss[3] = {NULL, NULL, NULL}, *pd = NULL, *pdb = NULL;
  const double rhos[3] = {0.01, 0.1, 0.5};
  for (int r = 0; r < 3; r++) CHECK(setae_material_create_standard_solid(rhos[r], 1.0, &ss[r]) == 0);
  snprintf(path, sizeof path, "%s/materials/pdms_8term.ini", models);
  if (setae_material_load(path, &pdb, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  { /* the 8-term spectrum scaled to rho = 0.1 (shape and tau_R kept) */
    size_t n = setae_material_nterms(pdb);
    const double *g = setae_material_g(pdb), *tau = setae_material_tau(pdb);
    double sg = 0, gs[16];
    for (size_t i = 0; i < n; i++) sg += g[i];
    for (size_t i = 0; i < n && i < 16; i++) gs[i] = g[i] * (1 / 0.1 - 1) / sg;
    CHECK(n <= 16 && setae_material_create_prony(n, gs, tau, &pd) == 0);
  }
  /* eqs. 69, 85, 89 (the maps), and 87, 89+69, 79, 90 on the standard solid, rho = 0.1 */
  for (int r = 0; r < 3; r++) {
    char name[64];
    snprintf(name, sizeof name, "standard rho %g", rhos[r]);
    const double sr = sqrt(rhos[r]);
    contours(name, ss[r], SETAE_FORMULA_EQ69, 1.0);
    contours(name, ss[r], SETAE_FORMULA_EQ85, 10 * sr);
    contours(name, ss[r], SETAE_FORMULA_EQ89, 1.0);
  }
  contours("standard rho 0.1", ss[1], SETAE_FORMULA_EQ87, 3.0);
  contours("standard rho 0.1", ss[1], SETAE_FORMULA_EQ89_69, 1.0);
  contours("standard rho 0.1", ss[1], SETAE_FORMULA_E8, 0.8 * sqrt(0.1));
  contours("standard rho 0.1", ss[1], SETAE_FORMULA_EQ79, 1.0);
  contours("standard rho 0.1", ss[1], SETAE_FORMULA_EQ90, 1.0);
  contours("pdms8 rho 0.1", pd, SETAE_FORMULA_EQ69, 1.0);
  contours("pdms8 rho 0.1", pd, SETAE_FORMULA_EQ85, 10 * sqrt(0.1));
  contours("pdms8 rho 0.1", pd, SETAE_FORMULA_EQ89, 1.0);

  /* the threshold, in fast unloading (eps1 = 1e-4, long dwell) */
  {
    double e = NAN;
    setae_verdict v;
    const char *why = NULL;
    const double sr = sqrt(0.1), tm = 40;
    CHECK(true_error(ss[1], SETAE_FORMULA_EQ85, 0.5 * sr, 1e-4, tm, &e, &v, &why) == 0);
    CHECK(v == SETAE_VERDICT_DOES_NOT_APPLY && why && strstr(why, "below"));
    CHECK(e > 0.1);
    printf("threshold: eq 85 at P = 0.5 sqrt(rho): true error %.3g (%s)\n", e, why);
    CHECK(true_error(ss[1], SETAE_FORMULA_E8, 0.5 * sr, 1e-4, tm, &e, &v, &why) == 0);
    CHECK(v == SETAE_VERDICT_HOLDS && e <= 1e-2);
    CHECK(true_error(ss[1], SETAE_FORMULA_E8, 2 * sr, 1e-4, tm, &e, &v, &why) == 0);
    CHECK(v == SETAE_VERDICT_DOES_NOT_APPLY && why && strstr(why, "above"));
    CHECK(e > 0.1);
    printf("threshold: eq E8 at P = 2 sqrt(rho): true error %.3g (%s)\n", e, why);
    CHECK(true_error(ss[1], SETAE_FORMULA_EQ85, 2 * sr, 1e-4, tm, &e, &v, &why) == 0);
    CHECK(v == SETAE_VERDICT_HOLDS && e <= 1e-2);
  }
  /* the dwell: rho = 0.1, fast unloading; t_m = 3 tau_R (Psi(t_m) - 1 = 0.45) and 5 tau_R
   * (0.061, "rough" for eq. 89 by 1.5 dwell = 0.091) against 40 tau_R */
  {
    double e = NAN;
    setae_verdict v;
    const char *why = NULL;
    CHECK(true_error(ss[1], SETAE_FORMULA_EQ89, 1.0, 1e-4, 3.0, &e, &v, &why) == 0);
    printf("dwell 3 tau_R: eq 89 true error %.3g, %s (%s)\n", e, setae_verdict_name(v), why);
    CHECK(v == SETAE_VERDICT_DOES_NOT_APPLY && why && strstr(why, "short dwell"));
    CHECK(e > 0.1);
    CHECK(true_error(ss[1], SETAE_FORMULA_EQ89, 1.0, 1e-4, 5.0, &e, &v, &why) == 0);
    printf("dwell 5 tau_R: eq 89 true error %.3g, %s (%s)\n", e, setae_verdict_name(v), why);
    CHECK(v == SETAE_VERDICT_ROUGH && cls(e) == 1);
    CHECK(true_error(ss[1], SETAE_FORMULA_EQ86, 1.0, 1e-4, 3.0, &e, &v, &why) == 0);
    CHECK(fabs(e - 9 * exp(-3.0) / (1 + 9 * exp(-3.0))) < 1e-8); /* Q_s Psi(t_m), exact */
    CHECK(true_error(ss[1], SETAE_FORMULA_EQ89, 1.0, 1e-4, 40.0, &e, &v, &why) == 0);
    CHECK(v == SETAE_VERDICT_HOLDS && e <= 1e-2);
  }
  printf("%d contour points\n", npoints);
  for (int r = 0; r < 3; r++) setae_material_free(&ss[r]);
  setae_material_free(&pd);
  setae_material_free(&pdb);
  CHECK_DONE();
}
