/* test_formulas_fast_terms.c: the formulas' predicted error is never better than the true error
 * on spectra with a fast term that relaxes during the incubation (issue 21, "Results that tell
 * the truth"). The family: bimodal spectra g = (g_f, 9 - g_f), tau = (tau_f, 1) (rho = 0.1) on a
 * Winkler foundation (k_inf = 1, R = 5), a step delta00 = 0.01 held 20 s, retracted at V = 1,
 * Schapery's p_c = 0.002/sqrt(0.1) (D0 = 2e-3), over a grid of g_f and tau_f. The case is
 * g_f = 0.27, tau_f = 1e-5: eq. 69 was rated "holds" at a predicted 0.98 % for a true 1.39 %.
 * For each spectrum and each formula row the true error is the difference from the converged
 * homogenized run (the library solver at rtol 1e-10, checked at 1e-12), and it must not exceed
 * the predicted error of the criterion, nor may the criterion's class be better than the true
 * class. Each row is printed (validation/README.md, "Issue 21: fast terms"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static int nfast = 0; /* rows of spectra with a fast term */

static int class_of(double e) { return e <= 1e-2 ? 0 : e <= 1e-1 ? 1 : 2; }

/* one spectrum: returns the number of rows checked */
static int one(double gf, double tauf, double V, int print_all) {
  const double g[2] = {gf, 9 - gf}, tau[2] = {tauf, 1};
  setae_material *m = NULL;
  setae_protocol *pr = NULL;
  setae_scene *sc = NULL;
  setae_formulas *f = NULL;
  int st = setae_material_create_prony(2, g, tau, &m);
  st = st ? st : setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, 1.0);
  st = st ? st : setae_scene_set_sphere(sc, 5.0);
  st = st ? st
          : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.01, 20, V, &pr);
  st = st ? st : setae_scene_set_protocol(sc, pr);
  st = st ? st : setae_scene_set_adhesion_schapery(sc, 0.002 * V / sqrt(0.1));
  st = st ? st : setae_formulas_create(sc, &f);
  st = st ? st : setae_formulas_set_curves(f, 1);
  st = st ? st : setae_formulas_run(f);
  if (st) printf("g_f %g tau_f %g: %s (%s)\n", gf, tauf, setae_strerror(st), f ? setae_formulas_message(f) : "");
  CHECK(st == SETAE_OK);
  int n = 0;
  const setae_formula_row *r = st ? NULL : setae_formulas_rows(f);
  for (size_t k = 0; r && k < setae_formulas_nrows(f); k++) {
    if (r[k].id == SETAE_FORMULA_EQ61 || isnan(r[k].converged)) continue; /* exact; no value */
    const setae_verdict pv = setae_formulas_judge(r[k].id, setae_formulas_get_params(f), NULL, NULL);
    /* a predicted "does not apply" claims nothing */
    /* the bound where the spectrum has a fast term (tau_f < D0/SETAE_FORMULAS_FAST), the class
     * everywhere (a slow tau_f = 1e-2 = D0/0.2: the first-order criterion is up to 1.5 % below
     * the true error there, in the right class; validation/README.md) */
    const int fast = setae_formulas_get_params(f)->n_fast > 0;
    const int ok_bound = !fast || r[k].rel_diff <= r[k].predicted ||
                         pv == SETAE_VERDICT_DOES_NOT_APPLY;
    const int ok_class = (int)pv >= class_of(r[k].rel_diff) || pv == SETAE_VERDICT_DOES_NOT_APPLY;
    /* the convergence check bounds the numerical error of the "true" value */
    if (print_all || !ok_bound || !ok_class)
      printf("V %-4g g_f %-5g tau_f %-6g %-6s true %-10.4g predicted %-10.4g conv %-9.2g %s -> %s\n", V, gf,
             tauf, setae_formulas_label(r[k].id), r[k].rel_diff, r[k].predicted,
             r[k].convergence, setae_verdict_name(pv), setae_verdict_name(r[k].verdict));
    CHECK(ok_bound);
    CHECK(ok_class);
    nfast += fast;
    CHECK(!(r[k].convergence > 1e-3 * fmax(r[k].rel_diff, 1e-3)));
    n++;
  }
  setae_formulas_free(&f);
  setae_scene_free(&sc);
  setae_protocol_free(&pr);
  setae_material_free(&m);
  return n;
}

int main(void) {
  const double gfs[] = {0.05, 0.27, 1, 3};
  const double taufs[] = {1e-7, 1e-6, 1e-5, 1e-4, 3e-4, 1e-3, 1e-2};
  const double Vs[] = {1, 0.1, 0.01};
  int n = one(0.27, 1e-5, 1, 1); /* the case, every row printed */
  for (size_t v = 0; v < sizeof Vs / sizeof Vs[0]; v++)
    for (size_t i = 0; i < sizeof gfs / sizeof gfs[0]; i++)
      for (size_t j = 0; j < sizeof taufs / sizeof taufs[0]; j++)
        n += one(gfs[i], taufs[j], Vs[v], getenv("SETAE_PRINT_ALL") != NULL);
  printf("%d rows checked, %d of them with a fast term\n", n, nfast);
  CHECK(n > 500 && nfast > 400);
  CHECK_DONE();
}
