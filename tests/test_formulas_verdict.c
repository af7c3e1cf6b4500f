/* test_formulas_verdict.c: the formulas' verdict follows the measurement (issue 18, item 6): a
 * row whose formula differs from the converged answer by 1e25 is never "holds", and a failed
 * convergence check leaves a row "unverified", whatever the criterion predicts. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/formulas.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static void rules(void) {
  const char *why = "criterion";
  const setae_verdict H = SETAE_VERDICT_HOLDS, R = SETAE_VERDICT_ROUGH,
                      D = SETAE_VERDICT_DOES_NOT_APPLY, U = SETAE_VERDICT_UNVERIFIED;
  /* the audit's row: rel_diff 1.5e34 with a failed check */
  CHECK(setae_formulas_verdict(H, 1.5e34, NAN, 1, &why) == U);
  CHECK(setae_formulas_verdict(H, 1.5e34, 0, 1, &why) == D);
  CHECK(setae_formulas_verdict(H, 1.5e34, NAN, 0, &why) == D); /* no check asked for */
  CHECK(setae_formulas_verdict(H, 0.05, 1e-4, 1, &why) == R);
  CHECK(setae_formulas_verdict(H, 1e-5, 1e-9, 1, &why) == H);
  CHECK(setae_formulas_verdict(H, 1e-5, 5e-3, 1, &why) == U); /* not converged */
  CHECK(setae_formulas_verdict(H, 0.5, 0.03, 1, &why) == D);  /* converged enough to say so */
  CHECK(setae_formulas_verdict(H, NAN, 0, 1, &why) == U);     /* no converged value */
  CHECK(setae_formulas_verdict(H, INFINITY, 0, 1, &why) == U);
  CHECK(setae_formulas_verdict(R, 1e-5, 0, 1, &why) == R);    /* the prediction still counts */
  CHECK(setae_formulas_verdict(D, 1e-5, 0, 1, &why) == D);
  why = "criterion";
  CHECK(setae_formulas_verdict(H, 1e-5, 0, 1, &why) == H && why[0] == 'c');
  CHECK(setae_formulas_verdict(H, 1e3, 0, 1, &why) == D && why[0] != 'c');
}

/* The Section 2 scene of models/winkler_slp.ini with delta00 = 1e12 = 1.5e13 dl_max: the exact
 * solution's own pull-off loses every digit to the cancellation delta0 - a^2/(2R) there (its
 * Q_pulloff is some +1e23 against the converged -0.00956), while the criterion predicts 0 (the
 * Section 2 results are exact). Before issue 18 that row said "holds". */
static void huge_delta(void) {
  setae_material *m = NULL;
  setae_protocol *pr = NULL;
  setae_scene *sc = NULL;
  setae_formulas *f = NULL;
  int st = setae_material_create_standard_solid(0.1, 1.0, &m);
  st = st ? st : setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, 0.01);
  st = st ? st : setae_scene_set_sphere(sc, 5.0);
  st = st ? st
          : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 1e12, 10, 0.02,
                                                    &pr);
  st = st ? st : setae_scene_set_protocol(sc, pr);
  st = st ? st : setae_scene_set_adhesion_slp(sc, 0.06666666667);
  st = st ? st : setae_formulas_create(sc, &f);
  CHECK(st == SETAE_OK);
  for (int pass = 0; pass < 2 && !st; pass++) {
    /* rtol 1e-2 (the solver refuses tighter ones at this delta00), with and without a check */
    CHECK(setae_formulas_set_rtol(f, 1e-2, pass ? 0 : 1e-12) == SETAE_OK);
    st = setae_formulas_run(f);
    /* issue 18, round two: the exact module now refuses with the solver's digits bound (its
     * +1.6e23 is never a value), and the run reports the refusal, not rows */
    printf("pass %d: %s\n", pass, setae_formulas_message(f));
    CHECK(st == SETAE_ERR_UNSUPPORTED);
    CHECK(strstr(setae_formulas_message(f), "exact Section 2") != NULL);
    CHECK(strstr(setae_formulas_message(f), "the bound") != NULL);
    CHECK(setae_formulas_nrows(f) == 0);
    if (st) {
      st = SETAE_OK;
      continue;
    }
    const setae_formula_row *r = setae_formulas_rows(f);
    for (size_t k = 0; k < setae_formulas_nrows(f); k++) {
      printf("pass %d formula %-8s rel_diff %-10.3g convergence %-10.3g predicted %-8.3g %s (%s)\n",
             pass, setae_formulas_label(r[k].id), r[k].rel_diff, r[k].convergence, r[k].predicted,
             setae_verdict_name(r[k].verdict), r[k].reason);
      if (r[k].verdict == SETAE_VERDICT_HOLDS) CHECK(r[k].rel_diff <= 1e-2);
      if (r[k].verdict == SETAE_VERDICT_ROUGH) CHECK(r[k].rel_diff <= 1e-1);
      if (r[k].id == SETAE_FORMULA_SLP_QOFF) {
        CHECK(!(r[k].rel_diff <= 1e-1));
        CHECK(r[k].verdict != SETAE_VERDICT_HOLDS);
      }
    }
  }
  setae_formulas_free(&f);
  setae_scene_free(&sc);
  setae_protocol_free(&pr);
  setae_material_free(&m);
}

int main(void) {
  rules();
  huge_delta();
  CHECK(setae_verdict_name(SETAE_VERDICT_UNVERIFIED)[0] == 'u');
  CHECK_DONE();
}
