/* test_validation_schapery.c: the IDA debonding DAE (Schapery and critical-pressure laws) against
 * the independent point-by-point CVODE reference (setae/reference.h), over a grid of rho, eps1 and
 * the dimensionless critical pressure pbar_c = p_c/(k_inf delta00), for a standard solid and
 * multi-term Prony materials; plus the order of events, eq. 61 and the quasi-static limit. */
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "run.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/reference.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const double KK = 0.02, RR = 3.0, D00 = 0.05;

static setae_solver *run(const setae_material *m, double tm, double V, int law, double pc,
                         double rtol, size_t nout, const double *tout) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, tm, V, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : (law == 3 ? setae_scene_set_adhesion_schapery(sc, pc) : setae_scene_set_adhesion_pc(sc, pc));
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : (tout ? setae_solver_set_output_times(sv, nout, tout) : 0);
  return finish_run(st, sv, &p, &sc);
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* IDA at rtol 1e-10 against the reference at 1e-12; returns the worst relative error. */
static double compare(const setae_material *m, double tau_R, double eps1, double pcbar, int law,
                      int ncurve) {
  const double tm = 10 * tau_R, V = D00 / (eps1 * tau_R), pc = pcbar * KK * D00;
  setae_reference ref = {m, KK, RR, D00, tm, V, law == 3, pc, 1e-12};
  setae_reference_events ev;
  CHECK(setae_reference_solve(&ref, &ev) == SETAE_OK);
  double *tout = malloc((size_t)ncurve * sizeof *tout);
  for (int k = 0; k < ncurve; k++) tout[k] = tm + (ev.t_end - tm) * (k + 0.5) / ncurve;
  setae_solver *sv = run(m, tm, V, law, pc, 1e-10, (size_t)ncurve, tout);
  CHECK(sv != NULL);
  double worst = INFINITY;
  if (sv) {
    const setae_summary *S = setae_solver_summary(sv);
    double e_inc = rel(S->t_inc, ev.t_inc), e_end = rel(S->t_end, ev.t_end);
    const double qs = M_PI * KK * RR * D00 * D00; /* Q scale (eq. 35 at Psi = 1) */
    /* Q is a small difference of large terms (s delta0, s^2/4R, sum M_i, each of the size of qs):
     * its error is absolute, on the scale qs, so Q_off and Q_inc are compared relative to
     * max(|Q_ref|, qs); the plain relative error of Q_off is printed as well */
    double e_off = fabs(S->Q_pulloff - ev.Q_pulloff) / fmax(fabs(ev.Q_pulloff), qs);
    double e_off_plain = rel(S->Q_pulloff, ev.Q_pulloff);
    double e_qinc = fabs(S->Q_inc - ev.Q_inc) / fmax(fabs(ev.Q_inc), qs);
    CHECK(S->pulloff_at_kink == ev.pulloff_at_kink);
    /* events in order: t_m < t_inc <= t_pulloff < t_end */
    CHECK(S->t_m < S->t_inc && S->t_inc <= S->t_pulloff && S->t_pulloff < S->t_end);
    double sm = 2 * RR * D00, ea = 0, eq = 0, qmax = qs;
    const setae_row *r = setae_solver_rows(sv);
    size_t nr = setae_solver_nrows(sv);
    double *qref = malloc(nr * sizeof *qref), *sref = malloc(nr * sizeof *sref);
    for (size_t k = 0; k < nr; k++) {
      if (r[k].is_event) continue;
      CHECK(setae_reference_area(&ref, r[k].t, &sref[k]) == 0);
      CHECK(setae_reference_force(&ref, r[k].t, &qref[k]) == 0);
      qmax = fmax(qmax, fabs(qref[k]));
    }
    for (size_t k = 0; k < nr; k++) { /* max norm over the output times, relative to max |Q| */
      if (r[k].is_event) continue;
      ea = fmax(ea, fabs(r[k].a * r[k].a - sref[k]) / sm);
      eq = fmax(eq, fabs(r[k].Q - qref[k]) / qmax);
    }
    free(qref);
    free(sref);
    worst = fmax(fmax(fmax(e_inc, e_end), fmax(e_off, e_qinc)), fmax(ea, eq));
    printf("%-9s rho %.3g eps1 %-5g pbar_c %-4g: t_inc %.1e t_end %.1e Q_inc %.1e Q_off %.1e "
           "(plain %.1e) a^2 %.1e Q %.1e (%s, %ld steps)\n",
           law == 3 ? "schapery" : "pc", setae_material_rho(m), eps1, pcbar, e_inc, e_end, e_qinc,
           e_off, e_off_plain, ea, eq, ev.pulloff_at_kink ? "kink" : "smooth", S->steps);
  }
  setae_solver_free(&sv);
  free(tout);
  return worst;
}

/* The limit of instantaneous unloading with a soft material (rho = 1e-3, eps1 = 1e-6): the
 * whole debonding lasts ~1e-9 s at t = 10 s, and the glassy weights 1/rho make the pressure a
 * small difference of large terms. Errors on the unloading clock t - t_m. */
static double corner(const setae_material *m, double eps1, double pcbar) {
  const double tm = 10, V = D00 / eps1, pc = pcbar * KK * D00;
  setae_reference ref = {m, KK, RR, D00, tm, V, 1, pc, 1e-12};
  setae_reference_events ev;
  CHECK(setae_reference_solve(&ref, &ev) == SETAE_OK);
  setae_solver *sv = run(m, tm, V, 3, pc, 1e-10, 0, NULL);
  CHECK(sv != NULL);
  if (!sv) return INFINITY;
  const setae_summary *S = setae_solver_summary(sv);
  const double T = ev.x_end, qs = M_PI * KK * RR * D00 * D00;
  const double e_inc = fabs(S->dt_inc - ev.x_inc) / T, e_end = fabs(S->dt_end - ev.x_end) / T;
  const double e_off = fabs(S->Q_pulloff - ev.Q_pulloff) / fmax(fabs(ev.Q_pulloff), qs);
  printf("corner    rho %.3g eps1 %-5g pbar_c %-4g: unloading lasts %.2e; t_inc %.1e t_end %.1e "
         "Q_off %.1e (unloading clock)\n",
         setae_material_rho(m), eps1, pcbar, T, e_inc, e_end, e_off);
  setae_solver_free(&sv);
  return fmax(e_inc, fmax(e_end, e_off));
}

int main(void) {
  double worst = 0;
  {
    setae_material *m = NULL;
    CHECK(setae_material_create_standard_solid(1e-3, 1.0, &m) == SETAE_OK);
    double wc = fmax(corner(m, 1e-6, 1e-3), corner(m, 1e-6, 1.0));
    printf("worst error at the corners: %.3e\n", wc);
    CHECK(wc < 1e-8);
    setae_material_free(&m);
  }
  const double rhos[] = {0.1, 0.5}, eps1s[] = {0.1, 1, 10}, pcs[] = {0.2, 1.0};
  for (size_t i = 0; i < 2; i++) {
    setae_material *m = NULL;
    CHECK(setae_material_create_standard_solid(rhos[i], 1.0, &m) == SETAE_OK);
    for (size_t j = 0; j < 3; j++)
      for (size_t k = 0; k < 2; k++) worst = fmax(worst, compare(m, 1.0, eps1s[j], pcs[k], 3, 12));
    worst = fmax(worst, compare(m, 1.0, 1.0, 0.5, 2, 12));
    setae_material_free(&m);
  }
  {
    /* multi-term Prony materials */
    const double g[] = {0.5, 1.0, 2.0, 3.0}, tau[] = {30.0, 3.0, 0.3, 0.03};
    setae_material *m = NULL;
    CHECK(setae_material_create_prony(4, g, tau, &m) == SETAE_OK);
    worst = fmax(worst, compare(m, 3.0, 1.0, 0.5, 3, 12));
    worst = fmax(worst, compare(m, 3.0, 0.1, 1.0, 3, 12));
    setae_material_free(&m);
  }
  printf("worst relative error against the reference: %.3e\n", worst);
  CHECK(worst < 1e-8);
  CHECK_DONE();
}
