/* test_validation_winkler_slp.c: IDA solver vs the exact Section 2 solution (eqs. 4-10). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "setae/error.h"
#include "setae/exact.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

typedef struct {
  double err_tinc, err_tend, err_qoff, err_Q, err_a, err_tpo;
  int kink_ok;
  long steps;
} errs_t;

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

/* Runs one scene with the material m at rtol and compares with the exact solution.
 * Dimensional parameters are chosen from the dimensionless eps0 and eps1 (eq. 10). */
/* 1: integrate the internal variables on unloading instead of their closed forms */
static int g_integrate_unloading = 0;

static int run_case(const setae_material *m, double tau_R, double eps0, double eps1, double rtol,
                    errs_t *e) {
  const double k_inf = 3.0, R = 2.5, delta00 = 0.04;
  const double t_m = 10 * tau_R, V = delta00 / (eps1 * tau_R), dl = delta00 / eps0;
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, k_inf);
  st = st ? st : setae_scene_set_sphere(sc, R);
  st = st ? st : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, delta00, t_m, V, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : setae_scene_set_adhesion_slp(sc, dl);
  st = st ? st : setae_scene_set_output(sc, 201, NAN);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_closed_form_unloading(sv, !g_integrate_unloading);
  st = st ? st : setae_solver_run(sv);
  if (st) {
    fprintf(stderr, "run failed: %s: %s\n", setae_strerror(st), sv ? setae_solver_message(sv) : "");
    setae_solver_free(&sv);
    setae_protocol_free(&p);
    setae_scene_free(&sc);
    return st;
  }
  setae_exact_winkler_slp ex = {setae_material_nterms(m), setae_material_g(m), setae_material_tau(m),
                                k_inf, R, delta00, t_m, V, dl};
  setae_exact_winkler_slp_events ev;
  CHECK(setae_exact_winkler_slp_solve(&ex, &ev) == SETAE_OK);
  const setae_summary *S = setae_solver_summary(sv);
  e->err_tinc = rel(S->t_inc, ev.t_inc);
  e->err_tend = rel(S->t_end, ev.t_end);
  e->err_qoff = rel(S->Q_pulloff, ev.Q_pulloff);
  e->err_tpo = rel(S->t_pulloff, ev.t_pulloff);
  e->kink_ok = S->pulloff_at_kink == ev.pulloff_at_kink;
  e->steps = S->steps;
  /* curve errors in the max norm, relative to max |Q| and a_m */
  double qmax = setae_exact_winkler_slp_force(&ex, 1e-300), eQ = 0, ea = 0; /* Q(0+) = max Q */
  size_t nr = setae_solver_nrows(sv);
  const setae_row *rows = setae_solver_rows(sv);
  for (size_t k = 0; k < nr; k++) {
    double t = rows[k].t;
    if (t <= 0) continue;
    double qe = setae_exact_winkler_slp_force(&ex, t), ae = setae_exact_winkler_slp_radius(&ex, t);
    /* the exact a(t) has a square-root end; compare a^2 there */
    double dq = fabs(rows[k].Q - qe) / qmax;
    double da = fabs(rows[k].a * rows[k].a - ae * ae) / (ev.a_m * ev.a_m);
    if (dq > eQ) eQ = dq;
    if (da > ea) ea = da;
  }
  e->err_Q = eQ;
  e->err_a = ea;
  setae_solver_free(&sv);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
  return 0;
}

int main(void) {
  const double rhos[] = {0.01, 0.1, 0.5, 0.9};
  const double eps0s[] = {0.2, 1.0, 5.0};
  const double eps1s[] = {0.01, 0.1, 1.0, 10.0, 100.0};
  const double tau_R = 0.7;
  double worst = 0;
  for (size_t i = 0; i < sizeof rhos / sizeof *rhos; i++) {
    setae_material *m = NULL;
    CHECK(setae_material_create_standard_solid(rhos[i], tau_R, &m) == SETAE_OK);
    for (size_t j = 0; j < sizeof eps0s / sizeof *eps0s; j++)
      for (size_t k = 0; k < sizeof eps1s / sizeof *eps1s; k++) {
        errs_t e = {0};
        int st = run_case(m, tau_R, eps0s[j], eps1s[k], 1e-10, &e);
        CHECK(st == 0);
        if (st) continue;
        double w = fmax(fmax(e.err_tinc, e.err_tend), fmax(e.err_qoff, fmax(e.err_Q, e.err_a)));
        if (w > worst) worst = w;
        if (w > 1e-8 || !e.kink_ok)
          fprintf(stderr, "rho=%g eps0=%g eps1=%g: tinc %.2e tend %.2e qoff %.2e Q %.2e a %.2e kink_ok %d\n",
                  rhos[i], eps0s[j], eps1s[k], e.err_tinc, e.err_tend, e.err_qoff, e.err_Q, e.err_a, e.kink_ok);
        CHECK(e.err_tinc <= 1e-8);
        CHECK(e.err_tend <= 1e-8);
        CHECK(e.err_qoff <= 1e-8);
        CHECK(e.err_Q <= 1e-8);
        CHECK(e.err_a <= 1e-8);
        CHECK(e.kink_ok);
      }
    setae_material_free(&m);
  }
  printf("standard solid grid: worst relative error %.3e at rtol 1e-10\n", worst);

  /* a 4-term Prony material over 5 decades */
  {
    const double g[] = {0.5, 1.0, 2.0, 4.0}, tau[] = {100.0, 1.0, 0.1, 0.001};
    setae_material *m = NULL;
    CHECK(setae_material_create_prony(4, g, tau, &m) == SETAE_OK);
    errs_t e = {0};
    CHECK(run_case(m, 1.0, 1.0, 0.5, 1e-10, &e) == 0);
    printf("prony: tinc %.2e tend %.2e qoff %.2e Q %.2e a %.2e\n", e.err_tinc, e.err_tend, e.err_qoff,
           e.err_Q, e.err_a);
    CHECK(e.err_tinc <= 1e-8 && e.err_tend <= 1e-8 && e.err_qoff <= 1e-8 && e.err_Q <= 1e-8 &&
          e.err_a <= 1e-8);
    setae_material_free(&m);
  }

  /* a table with a jump at 0+ is the same protocol as step-hold-retract */
  {
    setae_material *m = NULL;
    setae_scene *sc = NULL;
    setae_protocol *p = NULL;
    setae_solver *sv = NULL;
    CHECK(setae_material_create_standard_solid(0.2, 2.0, &m) == SETAE_OK);
    const double d = 0.3, tm = 20, V = 0.1, dl = 0.2, R = 4, k = 1.5;
    const double tt[3] = {0, tm, tm + 2 * (d + dl) / V}, vv[3] = {d, d, d - 2 * (d + dl)};
    int st = setae_scene_create(&sc);
    st = st ? st : setae_scene_set_material(sc, m);
    st = st ? st : setae_scene_set_winkler(sc, k);
    st = st ? st : setae_scene_set_sphere(sc, R);
    st = st ? st : setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 3, tt, vv, &p);
    st = st ? st : setae_scene_set_protocol(sc, p);
    st = st ? st : setae_scene_set_adhesion_slp(sc, dl);
    st = st ? st : setae_solver_create(sc, &sv);
    st = st ? st : setae_solver_set_rtol(sv, 1e-10);
    st = st ? st : setae_solver_run(sv);
    CHECK(st == SETAE_OK);
    if (!st) {
      setae_exact_winkler_slp ex = {1, setae_material_g(m), setae_material_tau(m), k, R, d, tm, V, dl};
      setae_exact_winkler_slp_events ev;
      CHECK(setae_exact_winkler_slp_solve(&ex, &ev) == SETAE_OK);
      const setae_summary *S = setae_solver_summary(sv);
      printf("table with jump: t_inc %.2e t_end %.2e Q_off %.2e\n", rel(S->t_inc, ev.t_inc),
             rel(S->t_end, ev.t_end), rel(S->Q_pulloff, ev.Q_pulloff));
      CHECK(rel(S->t_inc, ev.t_inc) < 1e-8 && rel(S->t_end, ev.t_end) < 1e-8 &&
            rel(S->Q_pulloff, ev.Q_pulloff) < 1e-8 && rel(S->delta_end, -dl) < 1e-8);
    }
    setae_solver_free(&sv);
    setae_protocol_free(&p);
    setae_scene_free(&sc);
    setae_material_free(&m);
  }

  /* on one unloading ramp setae uses the closed forms, exact at every rtol; with the internal
   * variables integrated instead, the error falls as rtol falls */
  {
    setae_material *m = NULL;
    CHECK(setae_material_create_standard_solid(0.1, tau_R, &m) == SETAE_OK);
    const double rtols[] = {1e-4, 1e-6, 1e-8, 1e-10};
    for (int integ = 0; integ < 2; integ++) {
      g_integrate_unloading = integ;
      double prev = INFINITY;
      for (size_t i = 0; i < 4; i++) {
        errs_t e = {0};
        CHECK(run_case(m, tau_R, 1.0, 1.0, rtols[i], &e) == 0);
        double w = fmax(e.err_Q, e.err_qoff);
        printf("%s rtol %.0e: err_Q %.3e err_qoff %.3e steps %ld\n",
               integ ? "integrated " : "closed form", rtols[i], e.err_Q, e.err_qoff, e.steps);
        if (integ)
          CHECK(w < prev);
        else
          CHECK(w < 1e-12);
        prev = w;
      }
    }
    g_integrate_unloading = 0;
    setae_material_free(&m);
  }
  CHECK_DONE();
}
