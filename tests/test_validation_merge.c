/* test_validation_merge.c: merging fast Prony terms into the relaxed modulus on unloading.
 * On the broad 20-term spectrum (1e-8 .. 1e4 s) the merged run is compared with the run that
 * keeps every term (both at rtol 1e-11): the pressure at the centre of the contact, the one point
 * that stays in contact to the end in both runs, must differ by no more than the stated bound
 * (plus the integrators' own error), and the results by no more than a few times that bound. */
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "run.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const double G20[] = {35.0084, 22.6307, 14.6293, 9.45695, 6.11333, 3.95188, 2.55464,
                             1.65142, 1.06754, 0.690095, 0.446103, 0.288378, 0.186418,
                             0.120508, 0.0779006, 0.0503578, 0.0325532, 0.0210436, 0.0136034,
                             0.00879371};
static const double T20[] = {1e-08, 4.28133e-08, 1.83298e-07, 7.8476e-07, 3.35982e-06,
                             1.43845e-05, 6.15848e-05, 0.000263665, 0.00112884, 0.00483293,
                             0.0206914, 0.0885867, 0.379269, 1.62378, 6.95193, 29.7635,
                             127.427, 545.559, 2335.72, 10000};
static const double K = 0.01, DMAX = 0.1;
#define NP 6

static setae_solver *run(const setae_material *m, double merge_tol, const double *tp) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, K);
  st = st ? st : setae_scene_set_sphere(sc, 5.0);
  st = st ? st : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, DMAX, 10.0, 0.02, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : setae_scene_set_adhesion_schapery(sc, 5e-4);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, 1e-11);
  st = st ? st : setae_solver_set_merge_tol(sv, merge_tol);
  st = st ? st : (tp ? setae_solver_set_pressure_times(sv, NP, tp, 3) : 0);
  return finish_run(st, sv, &p, &sc);
}

/* the pressure at r = 0 at each of the NP times (the first point of each profile) */
static void centre(const setae_solver *sv, double *pc) {
  const setae_pressure_row *pr = setae_solver_pressure(sv);
  size_t n = setae_solver_npressure(sv), j = 0;
  for (size_t k = 0; k < n && j < NP; k++)
    if (pr[k].r == 0 && (k == 0 || pr[k].t != pr[k - 1].t)) pc[j++] = pr[k].p;
  for (; j < NP; j++) pc[j] = NAN;
}

int main(void) {
  setae_material *m = NULL;
  CHECK(setae_material_create_prony(20, G20, T20, &m) == SETAE_OK);
  if (!m) CHECK_DONE();
  setae_solver *full = run(m, 0.0, NULL);
  CHECK(full != NULL);
  if (!full) CHECK_DONE();
  const setae_summary *F = setae_solver_summary(full);
  CHECK(F->terms == 20 && F->terms_merged == 0 && F->merge_bound == 0);
  double tp[NP];
  for (int k = 0; k < NP; k++) tp[k] = F->t_m + (F->t_end - F->t_m) * (k + 0.5) / NP;
  setae_solver_free(&full);
  full = run(m, 0.0, tp);
  const double tols[] = {1e-7, 1e-6, 1e-5};
  size_t last = 0;
  for (int it = 0; it < 3; it++) {
    setae_solver *mg = run(m, tols[it], tp);
    CHECK(mg != NULL && full != NULL);
    if (!mg || !full) break;
    F = setae_solver_summary(full);
    const setae_summary *M = setae_solver_summary(mg);
    CHECK(M->terms_merged > last); /* a larger budget merges more terms */
    CHECK(M->merge_bound > 0 && M->merge_bound <= tols[it]);
    last = M->terms_merged;
    double pf[NP], pm[NP], dp = 0;
    centre(full, pf);
    centre(mg, pm);
    for (int k = 0; k < NP; k++) dp = fmax(dp, fabs(pm[k] - pf[k]) / (K * DMAX));
    const double qs = M_PI * K * 5.0 * DMAX * DMAX;
    const double e_end = fabs(M->t_end - F->t_end) / F->t_end;
    const double e_off = fabs(M->Q_pulloff - F->Q_pulloff) / qs;
    printf("merge_tol %.0e: %zu terms merged, bound %.2e; centre pressure %.2e, t_end %.2e, "
           "Q_off %.2e (relative to pi k R delta^2)\n",
           tols[it], M->terms_merged, M->merge_bound, dp, e_end, e_off);
    CHECK(dp <= M->merge_bound + 1e-9); /* the bound, plus the integrators' error */
    CHECK(e_end <= 10 * M->merge_bound && e_off <= 10 * M->merge_bound);
    setae_solver_free(&mg);
  }
  setae_solver_free(&full);
  setae_material_free(&m);
  CHECK_DONE();
}
