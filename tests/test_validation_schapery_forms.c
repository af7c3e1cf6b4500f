/* test_validation_schapery_forms.c: the closed-form Schapery memory (one unloading ramp) against
 * the moment-state formulation, two independent ways of evaluating the memory integral (closed-
 * form exponential integrals of the exact pressure history, versus n(n+2) moment ODEs with the
 * lower limit looked up in IDA's step polynomials), on tables whose loading is ramped, so that the
 * receding edge meets points that entered at different times (the force moments' closed form
 * F_i(s) sums over the loading pieces). Also: which formulation each protocol gets. */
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

#define NOUT 201

static setae_solver *run(const setae_material *m, size_t nk, const double *tk, const double *vk,
                         double pc, int cf, double rtol, const double *tout) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, 0.02);
  st = st ? st : setae_scene_set_sphere(sc, 3.0);
  st = st ? st : setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, nk, tk, vk, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : setae_scene_set_adhesion_schapery(sc, pc);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_closed_form_unloading(sv, cf);
  st = st ? st : (tout ? setae_solver_set_output_times(sv, NOUT, tout) : 0);
  st = st ? st : setae_solver_set_event_rows(sv, 0);
  return finish_run(st, sv, &p, &sc);
}

/* cf against moments on one table; returns the worst difference (times relative, Q relative to
 * max |Q|, a^2 relative to a_m^2) */
static double compare(const char *name, const setae_material *m, size_t nk, const double *tk,
                      const double *vk, double pc) {
  setae_solver *probe = run(m, nk, tk, vk, pc, 1, 1e-11, NULL);
  CHECK(probe != NULL);
  if (!probe) return INFINITY;
  const setae_summary *P = setae_solver_summary(probe);
  CHECK(P->closed_form_unloading == 1);
  CHECK(P->detached == 1);
  double tout[NOUT];
  for (int k = 0; k < NOUT; k++) tout[k] = P->t_end * (k + 0.5) / NOUT;
  setae_solver_free(&probe);
  /* the moment formulation at 1e-10: tighter, its a -> 0 end costs steps (see validation/) */
  setae_solver *a = run(m, nk, tk, vk, pc, 1, 1e-11, tout);
  setae_solver *b = run(m, nk, tk, vk, pc, 0, 1e-10, tout);
  CHECK(a && b);
  if (!a || !b) return INFINITY;
  const setae_summary *A = setae_solver_summary(a), *B = setae_solver_summary(b);
  CHECK(A->closed_form_unloading == 1 && B->closed_form_unloading == 0);
  CHECK(A->unknowns < B->unknowns);
  CHECK(A->pulloff_at_kink == B->pulloff_at_kink);
  const double qs = fmax(fabs(B->Q_m), fabs(B->Q_pulloff));
  double e_inc = fabs(A->t_inc - B->t_inc) / B->t_inc, e_end = fabs(A->t_end - B->t_end) / B->t_end;
  double e_off = fabs(A->Q_pulloff - B->Q_pulloff) / qs, e_tof = fabs(A->t_pulloff - B->t_pulloff) / B->t_pulloff;
  double e_q = 0, e_a = 0;
  const setae_row *ra = setae_solver_rows(a), *rb = setae_solver_rows(b);
  CHECK(setae_solver_nrows(a) == NOUT && setae_solver_nrows(b) == NOUT);
  const double sm = B->a_m * B->a_m;
  for (size_t k = 0; k < NOUT && k < setae_solver_nrows(a) && k < setae_solver_nrows(b); k++) {
    e_q = fmax(e_q, fabs(ra[k].Q - rb[k].Q) / qs);
    e_a = fmax(e_a, fabs(ra[k].a * ra[k].a - rb[k].a * rb[k].a) / sm);
  }
  /* a kink pull-off is Q(t_inc); a smooth one sits where dQ/dt = 0, so its time is known only
   * to the square root of the accuracy of Q */
  if (A->pulloff_at_kink) CHECK(e_tof < 1e-8);
  printf("%-22s unknowns %zu vs %zu: t_inc %.1e t_end %.1e Q_off %.1e Q(t) %.1e a^2(t) %.1e (%s)\n",
         name, A->unknowns, B->unknowns, e_inc, e_end, e_off, e_q, e_a,
         A->pulloff_at_kink ? "kink" : "smooth");
  double w = fmax(fmax(e_inc, e_end), fmax(e_off, fmax(e_q, e_a)));
  setae_solver_free(&a);
  setae_solver_free(&b);
  return w;
}

int main(void) {
  setae_material *ss = NULL, *pr = NULL;
  CHECK(setae_material_create_standard_solid(0.2, 1.0, &ss) == SETAE_OK);
  const double g[] = {2.0, 1.0, 0.5, 0.25}, tau[] = {0.05, 0.5, 5.0, 50.0};
  CHECK(setae_material_create_prony(4, g, tau, &pr) == SETAE_OK);
  /* ramp to 0.05 in 2 s, hold to 10 s, retract at 0.01/s */
  const double t1[] = {0, 2, 10, 30}, v1[] = {0, 0.05, 0.05, -0.15};
  /* a jump, two ramps of different rates ending at t_m (no hold), then the retraction */
  const double t2[] = {0, 1, 4, 20}, v2[] = {0.01, 0.03, 0.05, -0.1};
  double worst = 0;
  worst = fmax(worst, compare("ramp-hold, solid", ss, 4, t1, v1, 0.2 * 0.02 * 0.05));
  worst = fmax(worst, compare("ramp-hold, prony4", pr, 4, t1, v1, 0.5 * 0.02 * 0.05));
  worst = fmax(worst, compare("jump-ramps, solid", ss, 4, t2, v2, 0.2 * 0.02 * 0.05));
  worst = fmax(worst, compare("jump-ramps, prony4", pr, 4, t2, v2, 1.0 * 0.02 * 0.05));
  printf("worst difference between the formulations: %.3e\n", worst);
  CHECK(worst < 3e-8);

  /* two unloading pieces: the closed form does not apply, the moments are used */
  const double t3[] = {0, 10, 15, 40}, v3[] = {0.05, 0.05, 0.02, -0.2};
  setae_solver *sv = run(ss, 4, t3, v3, 0.2 * 0.02 * 0.05, 1, 1e-8, NULL);
  CHECK(sv != NULL);
  if (sv) {
    CHECK(setae_solver_summary(sv)->closed_form_unloading == 0);
    setae_solver_free(&sv);
  }
  setae_material_free(&ss);
  setae_material_free(&pr);
  CHECK_DONE();
}
