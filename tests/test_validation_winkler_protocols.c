/* test_validation_winkler_protocols.c: non-adhesive unloading (eq. 44) and general tables
 * (ramp loading, eq. 27; ramp + SLP unloading) against closed forms and independent quadrature. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

/* The reference evaluates Psi from its own copy of the standard-solid constants. */
static double RHO = 0.1, TAU = 1.3;
static double psi(double t) { return 1 + (1 - RHO) / RHO * exp(-t / TAU); }
static double ipsi(double x) { return x - (1 - RHO) / RHO * TAU * expm1(-x / TAU); } /* int_0^x */

static setae_solver *solve_p(setae_protocol *p, int slp, double dl, double k_inf, double R,
                             double rtol, size_t nout, const double *tout, size_t npt,
                             const double *tp);
static setae_solver *solve(setae_protocol *p, int slp, double dl, double k_inf, double R,
                           double rtol, size_t nout, const double *tout) {
  return solve_p(p, slp, dl, k_inf, R, rtol, nout, tout, 0, NULL);
}

static setae_solver *solve_p(setae_protocol *p, int slp, double dl, double k_inf, double R,
                             double rtol, size_t nout, const double *tout, size_t npt,
                             const double *tp) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_solver *sv = NULL;
  int st = setae_material_create_standard_solid(RHO, TAU, &m);
  st = st ? st : setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, k_inf);
  st = st ? st : setae_scene_set_sphere(sc, R);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : (slp ? setae_scene_set_adhesion_slp(sc, dl) : setae_scene_set_adhesion_none(sc));
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : (tout ? setae_solver_set_output_times(sv, nout, tout) : 0);
  st = st ? st : (npt ? setae_solver_set_pressure_times(sv, npt, tp, 41) : 0);
  st = st ? st : setae_solver_run(sv);
  if (st) {
    fprintf(stderr, "solve failed: %s %s\n", setae_strerror(st), sv ? setae_solver_message(sv) : "");
    setae_solver_free(&sv);
  }
  setae_material_free(&m);
  setae_scene_free(&sc);
  return sv;
}

/* ---- 1. non-adhesive unloading after a step: eq. 44 and eq. 4 ---- */
static double D00 = 0.2, TM = 8.0, VV = 0.05, RR = 3.0, KK = 2.0;
static double none_arg(double t) { return D00 - VV * ipsi(t - TM) / psi(t); } /* a^2/(2R) */
static double none_fn(double t, void *p) {
  (void)p;
  return none_arg(t);
}

static void test_nonadhesive_step(void) {
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, TM, VV, &p) == 0);
  /* t_end: a = 0, i.e. D00 Psi(t) = V I(t), by Brent on a bracket */
  gsl_function F = {none_fn, NULL};
  gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(rs, &F, TM + 1e-9, TM + 10 * D00 / VV);
  for (int i = 0; i < 200; i++) {
    gsl_root_fsolver_iterate(rs);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs), 0, 1e-15) ==
        GSL_SUCCESS)
      break;
  }
  double t_end = gsl_root_fsolver_root(rs);
  gsl_root_fsolver_free(rs);
  double tout[100];
  for (int k = 0; k < 100; k++) tout[k] = TM + (t_end - TM) * (k + 0.5) / 100.0;
  setae_solver *sv = solve(p, 0, 0, KK, RR, 1e-10, 100, tout);
  CHECK(sv != NULL);
  if (sv) {
    const setae_summary *S = setae_solver_summary(sv);
    CHECK_CLOSE(S->t_end, t_end, 1e-9);
    CHECK(isnan(S->t_inc) && isnan(S->Q_pulloff));
    const setae_row *r = setae_solver_rows(sv);
    double qmax = M_PI * KK * RR * D00 * D00 / RHO, ea = 0, eq = 0;
    for (size_t k = 0; k < setae_solver_nrows(sv); k++) {
      if (r[k].is_event) continue;
      double s = 2 * RR * none_arg(r[k].t), t = r[k].t;
      double q = M_PI * KK * (s * (D00 * psi(t) - VV * ipsi(t - TM)) - s * s * psi(t) / (4 * RR));
      ea = fmax(ea, fabs(r[k].a * r[k].a - s) / (2 * RR * D00));
      eq = fmax(eq, fabs(r[k].Q - q) / qmax);
      CHECK(r[k].phase == SETAE_PHASE_RECEDING);
    }
    printf("non-adhesive step (eq. 44): t_end rel err %.2e, max |a^2| err %.2e, max |Q| err %.2e\n",
           fabs(S->t_end - t_end) / t_end, ea, eq);
    CHECK(ea < 1e-8);
    CHECK(eq < 1e-8);
  }
  setae_solver_free(&sv);
  setae_protocol_free(&p);
}

/* ---- 2 and 3. a table: ramp 0 -> D1 on (0, T1), hold to T2, retract to D3 at T3 ---- */
static const double T1 = 1.5, D1 = 0.2, T2 = 6.0, T3 = 12.0, D3 = -0.1, DL = 0.07;
static double tab_t[4] = {0, 1.5, 6.0, 12.0}, tab_v[4] = {0, 0.2, 0.2, -0.1};

static double tab_delta(double t) {
  for (int k = 0; k < 3; k++)
    if (t <= tab_t[k + 1]) return tab_v[k] + (tab_v[k + 1] - tab_v[k]) * (t - tab_t[k]) / (tab_t[k + 1] - tab_t[k]);
  return tab_v[3];
}
/* p(u,t)/k = int_{t*(u)}^t Psi(t - tau) delta0'(tau) dtau, piecewise closed form per segment */
static double tab_pressure(double u, double t) {
  double ts = (u / (2 * RR)) / D1 * T1; /* entry time on the ramp */
  double p = 0;
  for (int k = 0; k < 3; k++) {
    double lo = fmax(tab_t[k], ts), hi = fmin(tab_t[k + 1], t);
    if (hi <= lo) continue;
    double r = (tab_v[k + 1] - tab_v[k]) / (tab_t[k + 1] - tab_t[k]);
    p += r * (ipsi(t - lo) - ipsi(t - hi));
  }
  return p;
}
struct qp { double t; };
static double q_integrand(double u, void *vp) { return tab_pressure(u, ((struct qp *)vp)->t); }
/* Q(t)/(pi k) = int_0^{s} p(u,t) du by adaptive quadrature */
static double tab_force(double s, double t, gsl_integration_workspace *w) {
  struct qp P = {t};
  gsl_function F = {q_integrand, &P};
  double res, err;
  int st = gsl_integration_qag(&F, 0, s, 1e-16, 1e-12, 1000, GSL_INTEG_GAUSS61, w, &res, &err);
  CHECK(st == GSL_SUCCESS);
  return M_PI * KK * res;
}

static double edge_fn(double u, void *vp) { return tab_pressure(u, *(double *)vp); }
/* the receding edge of non-adhesive unloading: p(s,t) = 0 by Brent, 0 once p(0,t) <= 0 */
static double none_edge(double t) {
  if (tab_pressure(0, t) <= 0) return 0;
  gsl_function F = {edge_fn, &t};
  gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(rs, &F, 0, 2 * RR * D1);
  for (int i = 0; i < 300; i++) {
    gsl_root_fsolver_iterate(rs);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs), 1e-16, 1e-15) ==
        GSL_SUCCESS)
      break;
  }
  double r = gsl_root_fsolver_root(rs);
  gsl_root_fsolver_free(rs);
  return r;
}

static void test_table(int slp) {
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 4, tab_t, tab_v, &p) == 0);
  double tout[120];
  for (int k = 0; k < 120; k++) tout[k] = T3 * (k + 0.5) / 120.0;
  /* pressure profiles during the ramp, the hold and the unloading (eqs. 30, 40) */
  const double tp[] = {0.7, 1.5, 4.0, 6.0, 7.0, 9.5};
  setae_solver *sv = solve_p(p, slp, DL, KK, RR, 1e-10, 120, tout, 6, tp);
  CHECK(sv != NULL);
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
  if (sv) {
    const setae_pressure_row *pr = setae_solver_pressure(sv);
    size_t np = setae_solver_npressure(sv);
    double ep = 0, pmax = KK * D1 / RHO, edge_max = 0, t_det = setae_solver_summary(sv)->t_end;
    size_t want = 0;
    for (int k = 0; k < 6; k++) want += !(tp[k] > t_det) ? 41 : 1; /* one (0, 0) row once detached */
    CHECK(np == want);
    for (size_t k = 0; k < np; k++) {
      if (pr[k].t > t_det) {
        CHECK(pr[k].r == 0 && pr[k].p == 0);
        continue;
      }
      double pref = KK * tab_pressure(pr[k].r * pr[k].r, pr[k].t);
      ep = fmax(ep, fabs(pr[k].p - pref) / pmax);
      /* the last point of each profile is the edge: p = 0 in non-adhesive contact (eq. 26) */
      if (!slp && (k + 1 == np || pr[k + 1].t != pr[k].t)) edge_max = fmax(edge_max, fabs(pr[k].p) / pmax);
    }
    printf("pressure profiles (%s): %zu points, max |p - eq. 30| / p_max %.2e, edge |p|/p_max %.2e\n",
           slp ? "slp" : "none", np, ep, edge_max);
    CHECK(ep < 1e-8);
    CHECK(edge_max < 1e-8);
    const setae_summary *S = setae_solver_summary(sv);
    const double sm = 2 * RR * D1;
    double t_inc = T2 + DL / ((D1 - D3) / (T3 - T2));            /* delta0(t_inc) = D1 - DL */
    double t_end = T2 + (D1 + DL) / ((D1 - D3) / (T3 - T2));     /* delta0(t_end) = -DL */
    if (slp) {
      CHECK_CLOSE(S->t_inc, t_inc, 1e-10);
      CHECK_CLOSE(S->t_end, t_end, 1e-10);
    }
    const setae_row *r = setae_solver_rows(sv);
    double qmax = M_PI * KK * RR * D1 * D1 / RHO, eq = 0, ea = 0;
    size_t nchk = 0;
    for (size_t k = 0; k < setae_solver_nrows(sv); k++) {
      double t = r[k].t, d = tab_delta(t), s;
      if (r[k].is_event || t > T3) continue;
      if (t <= T2) {
        s = 2 * RR * d;                                  /* eq. 29 */
      } else if (!slp) {
        s = none_edge(t);                                /* p(a,t) = 0 at the receding edge */
      } else {
        s = t <= t_inc ? sm : (t < t_end ? 2 * RR * (d + DL) : 0); /* eq. 5 */
      }
      double q = s > 0 ? tab_force(s, t, w) : 0;
      if (t <= T1) { /* eq. 27 by hand for a constant-rate ramp: Q = pi k R 2 c^2 int_0^t Psi(t-x) x dx */
        double c = D1 / T1, g = (1 - RHO) / RHO;
        double q27 = M_PI * KK * RR * 2 * c * c * (t * t / 2 + g * (TAU * t + TAU * TAU * expm1(-t / TAU)));
        CHECK_CLOSE(q27, q, 1e-10); /* the two references agree with each other */
      }
      eq = fmax(eq, fabs(r[k].Q - q) / qmax);
      ea = fmax(ea, fabs(r[k].a * r[k].a - s) / sm);
      nchk++;
    }
    printf("table (%s): %zu points, max |Q| err %.2e, max |a^2| err %.2e\n", slp ? "slp" : "none",
           nchk, eq, ea);
    CHECK(nchk > 50);
    CHECK(eq < 1e-8);
    CHECK(ea < 1e-8);
  }
  gsl_integration_workspace_free(w);
  setae_solver_free(&sv);
  setae_protocol_free(&p);
}

int main(void) {
  gsl_set_error_handler_off();
  test_nonadhesive_step();
  test_table(0);
  test_table(1);
  (void)T1; (void)D1; (void)T2; (void)T3; (void)D3;
  CHECK_DONE();
}
