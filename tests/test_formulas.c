/* test_formulas.c: setae/formulas.h against values computed here independently: the standard
 * solid's closed forms of the small parameters, the Section 5 formulas written out by hand,
 * eq. 61 against a composite Simpson quadrature of its own left side and against its small-D
 * expansion D = D0 (1 + eta D0/3), the bounds of ERRATA E6, the criterion's thresholds and
 * gates, the exact Section 2 rows, and the scenes that have no formula. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_math.h>

#include "check.h"
#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

/* the standard solid by hand: Psi = 1 + c e^{-t/tau}, c = (1-rho)/rho; Phi = 1 - (1-rho) e^{-rho t/tau} */
static double psi(double rho, double tau, double t) { return 1 + (1 - rho) / rho * exp(-t / tau); }
static double ipsi(double rho, double tau, double t) {
  return t + (1 - rho) / rho * tau * (1 - exp(-t / tau));
}
static double phi(double rho, double tau, double t) { return 1 - (1 - rho) * exp(-rho * t / tau); }

/* F(D) of eq. 61 by composite Simpson with n (even) panels */
static double simpson_F(double rho, double tau, double D, int n) {
  double h = D / n, s = 0;
  for (int k = 0; k <= n; k++) {
    double u = k * h, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
    s += w * phi(rho, tau, D - u) * psi(rho, tau, u) * ipsi(rho, tau, u);
  }
  return s * h / 3;
}

static setae_scene *scene_of(const setae_material *m, int law, double c, setae_control ctl,
                             int table) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, 0.02);
  st = st ? st : setae_scene_set_sphere(sc, 3.0);
  if (table) {
    const double t[] = {0, 30, 31}, v[] = {0.05, 0.05, 0};
    st = st ? st : setae_protocol_create_table(ctl, 3, t, v, &p);
  } else {
    st = st ? st : setae_protocol_create_step_hold_retract(ctl, 0.05, 30, 0.5, &p);
  }
  st = st ? st : setae_scene_set_protocol(sc, p);
  if (law == SETAE_ADHESION_SCHAPERY) st = st ? st : setae_scene_set_adhesion_schapery(sc, c);
  else if (law == SETAE_ADHESION_SLP) st = st ? st : setae_scene_set_adhesion_slp(sc, c);
  else if (law == SETAE_ADHESION_PC) st = st ? st : setae_scene_set_adhesion_pc(sc, c);
  else st = st ? st : setae_scene_set_adhesion_none(sc);
  setae_protocol_free(&p);
  if (st) setae_scene_free(&sc);
  return sc;
}

static const setae_formula_row *row_of(const setae_formulas *f, setae_formula_id id) {
  const setae_formula_row *r = setae_formulas_rows(f);
  for (size_t k = 0; k < setae_formulas_nrows(f); k++)
    if (r[k].id == id) return &r[k];
  return NULL;
}

int main(void) {
  const double rho = 0.1, tau = 2.0, K = 0.02, R = 3.0, d = 0.05, tm = 30, V = 0.5;
  const double pc = 0.002; /* pbar_c = 0.1 mm, P = 2 */
  setae_material *m = NULL;
  CHECK(setae_material_create_standard_solid(rho, tau, &m) == SETAE_OK);

  /* ---- the parameters ---- */
  setae_formulas_params p;
  CHECK(setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, K, R, d, tm, V, pc, &p) == 0);
  const double pbar = pc / K, D0 = sqrt(rho) * pbar / V, eta = (1 - rho) / tau;
  CHECK_CLOSE(p.pbar_c, pbar, 1e-15);
  CHECK_CLOSE(p.P, 2.0, 1e-15);
  CHECK_CLOSE(p.threshold, sqrt(rho), 1e-15);
  CHECK_CLOSE(p.eps1, d / (V * tau), 1e-15);
  CHECK_CLOSE(p.eta, eta, 1e-14);
  CHECK_CLOSE(p.D0, D0, 1e-15);
  CHECK_CLOSE(p.etaD0, (1 - rho) * sqrt(rho) * p.P * p.eps1, 1e-14); /* the form */
  CHECK_CLOSE(p.T, rho * d / V, 1e-15);
  CHECK_CLOSE(p.mu_inc, 1 - rho * psi(rho, tau, D0), 1e-13);
  CHECK_CLOSE(p.mu_end, 1 - rho * psi(rho, tau, D0 + rho * d / V), 1e-13);
  CHECK_CLOSE(p.dwell, psi(rho, tau, tm) - 1, 1e-9);
  CHECK_CLOSE(p.a_m, sqrt(2 * R * d), 1e-15);
  CHECK_CLOSE(p.Q_s, M_PI * K * R * d * d, 1e-15);
  CHECK(setae_formulas_params_set(NULL, SETAE_ADHESION_SCHAPERY, K, R, d, tm, V, pc, &p) ==
        SETAE_ERR_INVALID);
  CHECK(setae_formulas_params_set(m, SETAE_ADHESION_PC, K, R, d, tm, V, pc, &p) ==
        SETAE_ERR_INVALID);
  CHECK(setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, K, R, d, tm, -V, pc, &p) ==
        SETAE_ERR_INVALID);
  CHECK(setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, K, R, NAN, tm, V, pc, &p) ==
        SETAE_ERR_INVALID);
  CHECK(setae_formulas_params_set(m, SETAE_ADHESION_SCHAPERY, K, R, d, tm, V, pc, &p) == 0);

  /* ---- the Section 5 formulas, written out here ---- */
  const double am2 = 2 * R * d, Qs = M_PI * K * R * d * d;
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ69, &p), d / (V * tau) * tau * sqrt(rho) * pbar / d,
              1e-14);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ79, &p), sqrt(am2 / 2), 1e-15);
  /* eq. 85 in the paper's form: Q(t_m) - pi E a_m^2 sqrt(b Gc/(rho chi E)) / c0bar with
   * b Gc/(chi E) = (p_c/E)^2: Q_s - pi a_m^2 p_c/sqrt(rho) = Q_s (1 - 2 P/sqrt(rho)) */
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ85, &p), Qs * (1 - 2 * 2.0 / sqrt(rho)), 1e-14);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_E8, &p), -Qs * 4.0 / rho, 1e-14);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ86, &p), M_PI * K * am2 * am2 / (4 * R), 1e-14);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ87, &p), d * (1 - sqrt(rho) * 2.0), 1e-14);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ89, &p), rho * d / V, 1e-15);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ89_69, &p), (sqrt(rho) * pbar + rho * d) / V,
              1e-14);
  CHECK_CLOSE(setae_formulas_value(SETAE_FORMULA_EQ90, &p), 1 / rho, 1e-15);
  CHECK(isnan(setae_formulas_value(SETAE_FORMULA_SLP_TINC, &p))); /* another law's row */
  CHECK(isnan(setae_formulas_value(SETAE_FORMULA_EQ61, &p)));      /* needs the material */

  /* ---- eq. 61 ---- */
  double D = NAN;
  CHECK(setae_formulas_eq61(m, pbar, V, &D) == SETAE_OK);
  CHECK_CLOSE(simpson_F(rho, tau, D, 4000), pbar * pbar / (2 * V * V), 1e-11);
  CHECK_CLOSE(setae_formulas_eq61_F(m, D), simpson_F(rho, tau, D, 4000), 1e-11);
  /* small D: D = D0 (1 + eta D0/3 + O((eta D0)^2)) */
  {
    const double Vf = 2000; /* eta D0 = 2e-5 */
    double Df = NAN, D0f = sqrt(rho) * pbar / Vf, x = eta * D0f;
    CHECK(setae_formulas_eq61(m, pbar, Vf, &Df) == SETAE_OK);
    CHECK(fabs(Df / D0f - 1 - x / 3) < 0.5 * x * x);
    CHECK(fabs(Df / D0f - 1 - x / 3) > 0); /* not the expansion itself */
  }
  /* ERRATA E6: rho D^2/2 <= F <= D^2/(2 rho) for the standard solid, at several D */
  for (double Dt = 1e-4; Dt < 2e3; Dt *= 10) {
    double F = setae_formulas_eq61_F(m, Dt);
    CHECK(F >= rho * Dt * Dt / 2 && F <= Dt * Dt / (2 * rho));
  }
  CHECK(setae_formulas_eq61(m, -1, V, &D) == SETAE_ERR_INVALID);
  CHECK(isnan(setae_formulas_eq61_F(m, 0)));

  /* ---- the criterion ---- */
  {
    double E = NAN;
    const char *why = NULL;
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ61, &p, &E, &why) == SETAE_VERDICT_HOLDS && E == 0);
    /* eq. 69: E = (mu_inc/3)/(1 - 2 mu_inc) */
    setae_formulas_params q = p;
    q.mu_inc = q.mu_end = 0.015; /* E = 0.00515 */
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ69, &q, &E, &why) == SETAE_VERDICT_HOLDS);
    CHECK_CLOSE(E, 0.005 / 0.97, 1e-14);
    q.mu_inc = q.mu_end = 0.1; /* E = 0.0417 */
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ69, &q, &E, &why) == SETAE_VERDICT_ROUGH);
    q.mu_inc = q.mu_end = 0.3; /* E = 0.25 */
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ69, &q, &E, &why) == SETAE_VERDICT_DOES_NOT_APPLY);
    CHECK(why && why[0] == 'o'); /* "outside the fast-unloading regime" */
    q.mu_inc = q.mu_end = 0.6;
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ69, &q, &E, &why) == SETAE_VERDICT_DOES_NOT_APPLY);
    CHECK(isinf(E));
    /* short dwell: eq. 86 is exact up to Psi(t_m) - 1 */
    q = p;
    q.dwell = 0.05;
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ86, &q, &E, &why) == SETAE_VERDICT_ROUGH);
    CHECK_CLOSE(E, 0.05 / 1.05, 1e-14);
    q.mu_inc = q.mu_end = 1e-6;
    q.dwell = 0.2;
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ89, &q, &E, &why) == SETAE_VERDICT_DOES_NOT_APPLY);
    CHECK(why && why[0] == 's'); /* "short dwell" */
    /* the threshold: eq. 85 only for P >= sqrt(rho), E8 only below it */
    q = p;
    q.mu_inc = q.mu_end = 1e-6;
    q.dwell = 0;
    q.P = 0.9 * sqrt(rho);
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ85, &q, &E, &why) == SETAE_VERDICT_DOES_NOT_APPLY);
    CHECK(why && why[0] == 'b');
    CHECK(setae_formulas_judge(SETAE_FORMULA_E8, &q, &E, &why) == SETAE_VERDICT_HOLDS);
    q.P = 1.1 * sqrt(rho);
    CHECK(setae_formulas_judge(SETAE_FORMULA_EQ85, &q, &E, &why) == SETAE_VERDICT_HOLDS);
    CHECK(setae_formulas_judge(SETAE_FORMULA_E8, &q, &E, &why) == SETAE_VERDICT_DOES_NOT_APPLY);
    CHECK(why && why[0] == 'a');
    CHECK(setae_formulas_judge(SETAE_FORMULA_COUNT, &q, &E, &why) == SETAE_VERDICT_DOES_NOT_APPLY);
    CHECK(isnan(E));
    CHECK(setae_formulas_judge(SETAE_FORMULA_SLP_QOFF, &q, &E, &why) == SETAE_VERDICT_HOLDS);
  }

  /* ---- the handle: a Schapery scene ---- */
  {
    setae_scene *sc = scene_of(m, SETAE_ADHESION_SCHAPERY, pc, SETAE_CONTROL_DISPLACEMENT, 0);
    setae_formulas *f = NULL;
    CHECK(sc && setae_formulas_create(sc, &f) == SETAE_OK);
    CHECK(setae_formulas_why_none(f) == NULL);
    CHECK(setae_formulas_set_rtol(f, 1e-15, 0) == SETAE_ERR_INVALID);
    CHECK(setae_formulas_run(f) == SETAE_OK);
    CHECK(setae_formulas_nrows(f) == SETAE_FORMULA_SLP_TINC);
    const setae_formula_row *r61 = row_of(f, SETAE_FORMULA_EQ61);
    CHECK(r61 && fabs(r61->value - D) <= 1e-13 * D);
    CHECK(r61 && r61->rel_diff < 1e-9); /* eq. 61 is exact: the solver agrees */
    CHECK(r61 && r61->convergence < 1e-9);
    const setae_formula_row *r86 = row_of(f, SETAE_FORMULA_EQ86);
    /* the converged Q(t_m) = Q_s Psi(t_m), the loading closed form (eq. 35) */
    CHECK(r86 && fabs(r86->converged - Qs * psi(rho, tau, tm)) < 1e-9 * Qs);
    setae_formulas_free(&f);
    CHECK(f == NULL);
    setae_formulas_free(NULL);
    setae_scene_free(&sc);
  }

  /* ---- the handle: SLP, Section 2 exact ---- */
  {
    const double dl = 0.03;
    setae_scene *sc = scene_of(m, SETAE_ADHESION_SLP, dl, SETAE_CONTROL_DISPLACEMENT, 0);
    setae_formulas *f = NULL;
    CHECK(sc && setae_formulas_create(sc, &f) == SETAE_OK);
    CHECK(setae_formulas_run(f) == SETAE_OK);
    CHECK(setae_formulas_nrows(f) == SETAE_FORMULA_COUNT - SETAE_FORMULA_SLP_TINC);
    const setae_formula_row *r = setae_formulas_rows(f);
    for (size_t k = 0; k < setae_formulas_nrows(f); k++) {
      CHECK(r[k].verdict == SETAE_VERDICT_HOLDS);
      CHECK(r[k].rel_diff < 1e-8);
    }
    const setae_formula_row *rt = row_of(f, SETAE_FORMULA_SLP_TINC);
    const setae_formula_row *re = row_of(f, SETAE_FORMULA_SLP_TEND);
    const setae_formula_row *rm = row_of(f, SETAE_FORMULA_SLP_QM);
    const setae_formula_row *ri = row_of(f, SETAE_FORMULA_SLP_QINC);
    CHECK(rt && fabs(rt->value - dl / V) < 1e-15);
    CHECK(re && fabs(re->value - (dl + d) / V) < 1e-15);
    CHECK(rm && fabs(rm->value - Qs * psi(rho, tau, tm)) < 1e-14 * Qs);
    /* eq. 4 at t_inc by hand: a = a_m, Q/(pi k) = a_m^2 (d Psi(t_inc) - V I) - a_m^4 Psi/(4R) */
    const double ti = tm + dl / V, Ps = psi(rho, tau, ti), I = ipsi(rho, tau, dl / V);
    CHECK(ri && fabs(ri->value - M_PI * K * (am2 * (d * Ps - V * I) - am2 * am2 * Ps / (4 * R))) <
                    1e-12 * Qs);
    setae_formulas_free(&f);
    setae_scene_free(&sc);
  }

  /* ---- scenes without a formula: no rows, a reason ---- */
  {
    struct {
      int law, table;
      setae_control ctl;
    } cases[] = {{SETAE_ADHESION_NONE, 0, SETAE_CONTROL_DISPLACEMENT},
                 {SETAE_ADHESION_PC, 0, SETAE_CONTROL_DISPLACEMENT},
                 {SETAE_ADHESION_SLP, 1, SETAE_CONTROL_DISPLACEMENT},
                 {SETAE_ADHESION_SLP, 0, SETAE_CONTROL_FORCE}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
      setae_scene *sc = scene_of(m, cases[k].law, cases[k].law == SETAE_ADHESION_PC ? pc : 0.03,
                                 cases[k].ctl, cases[k].table);
      setae_formulas *f = NULL;
      CHECK(sc && setae_formulas_create(sc, &f) == SETAE_OK);
      CHECK(setae_formulas_why_none(f) != NULL);
      CHECK(setae_formulas_run(f) == SETAE_OK && setae_formulas_nrows(f) == 0);
      CHECK(setae_formulas_get_params(f) == NULL);
      setae_formulas_free(&f);
      setae_scene_free(&sc);
    }
    /* an incomplete scene is refused with the scene check's status */
    setae_scene *sc = NULL;
    setae_formulas *f = NULL;
    CHECK(setae_scene_create(&sc) == SETAE_OK);
    CHECK(setae_formulas_create(sc, &f) != SETAE_OK && f == NULL);
    setae_scene_free(&sc);
  }
  CHECK(!strcmp(setae_verdict_name(SETAE_VERDICT_ROUGH), "rough"));
  CHECK(setae_formulas_controls(SETAE_FORMULA_EQ61) == 0);
  CHECK(setae_formulas_controls(SETAE_FORMULA_SLP_QOFF) == 0);
  CHECK(setae_formulas_controls(SETAE_FORMULA_EQ86) == SETAE_SMALL_DWELL);
  CHECK(setae_formulas_controls(SETAE_FORMULA_EQ85) & SETAE_SMALL_P);
  CHECK(setae_formulas_controls(SETAE_FORMULA_EQ69) & SETAE_SMALL_ETAD0);
  CHECK(!strcmp(setae_formulas_label(SETAE_FORMULA_EQ89_69), "89+69"));
  setae_material_free(&m);
  CHECK_DONE();
}
