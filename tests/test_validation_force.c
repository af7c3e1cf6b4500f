/* test_validation_force.c: force control against closed forms: step-force creep (eqs. 31-33),
 * SLP retraction after a force hold, non-adhesive unloading after a force step (eqs. 45-47). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>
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

static const double KK = 0.8, RR = 4.0, Q0 = 0.05, TH = 6.0, VV = 0.04;

static setae_solver *solve(const setae_material *m, int law, double dl, double rtol, size_t nout,
                           const double *tout) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st : setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, Q0, TH, VV, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : (law ? setae_scene_set_adhesion_slp(sc, dl) : setae_scene_set_adhesion_none(sc));
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : (tout ? setae_solver_set_output_times(sv, nout, tout) : 0);
  return finish_run(st, sv, &p, &sc);
}

/* Phi(t) of the reference: the standard solid's closed form theta = tau/rho, h = 1 - rho */
static double RHO = 0.2, TAU = 0.9;
static double phi_ss(double t) { return 1 - (1 - RHO) * exp(-t * RHO / TAU); }
static double psi_ss(double t) { return 1 + (1 - RHO) / RHO * exp(-t / TAU); }
static double ipsi_ss(double x) { return x - (1 - RHO) / RHO * TAU * expm1(-x / TAU); }
static double d_load(double t) { return sqrt(Q0 * phi_ss(t) / (M_PI * KK * RR)); } /* eq. 32 */
static double dd_load(double t) { /* its rate */
  return 0.5 * Q0 * (1 - RHO) * RHO / TAU * exp(-t * RHO / TAU) / (M_PI * KK * RR * d_load(t));
}

static void test_creep(const setae_material *m, const char *name, double (*phi)(const setae_material *, double)) {
  double tout[61];
  tout[0] = 0; /* the state at 0+ */
  for (int k = 1; k < 61; k++) tout[k] = TH * (k - 0.5) / 60.0;
  setae_solver *sv = solve(m, 0, 0, 1e-10, 61, tout);
  CHECK(sv != NULL);
  if (!sv) return;
  const setae_row *r = setae_solver_rows(sv);
  double ea = 0, ed = 0, eq = 0;
  size_t nchk = 0;
  for (size_t k = 0; k < setae_solver_nrows(sv); k++) {
    if (r[k].t >= TH || r[k].t <= 0 || r[k].is_event) continue;
    double Phi = phi(m, r[k].t);
    double d = sqrt(Q0 * Phi / (M_PI * KK * RR));               /* eq. 32 */
    double a = pow(4 * RR * Q0 * Phi / (M_PI * KK), 0.25);      /* eq. 33 */
    ed = fmax(ed, fabs(r[k].delta - d) / d);
    ea = fmax(ea, fabs(r[k].a - a) / a);
    eq = fmax(eq, fabs(r[k].Q - Q0) / Q0);
    CHECK(r[k].phase == SETAE_PHASE_HOLD); /* issue 21: Q held at Q0 on (0, t_hold) */
    nchk++;
  }
  /* a(0+) and the growth towards a(inf) */
  double a0 = pow(4 * RR * Q0 * setae_material_rho(m) / (M_PI * KK), 0.25);
  CHECK_CLOSE(r[0].a, a0, 1e-10);
  printf("%s step-force creep: %zu points, max rel err delta %.2e, a %.2e, Q %.2e\n", name, nchk, ed,
         ea, eq);
  CHECK(nchk == 60);
  CHECK(ed < 1e-8 && ea < 1e-8 && eq < 1e-8);
  setae_solver_free(&sv);
}

static double phi_mat(const setae_material *m, double t) { return setae_material_creep(m, t); }

/* Non-adhesive unloading after the force step: reference from eqs. 45-47 by quadrature. */
static double ref_t; /* current time for the integrands */
static double inner_fn(double tau, void *p) { (void)p; return psi_ss(ref_t - tau) * dd_load(tau); }
static gsl_integration_workspace *W;
/* int_{t1}^{TH} Psi(t - tau) delta0'(tau) dtau, the creep part of the history */
static double creep_part(double t1, double t) {
  ref_t = t;
  gsl_function F = {inner_fn, NULL};
  double res = 0, err;
  if (t1 < TH) gsl_integration_qag(&F, t1, TH, 1e-15, 1e-13, 1000, GSL_INTEG_GAUSS61, W, &res, &err);
  return res;
}
/* int_{t1}^{t2} Psi(t - tau) delta0'(tau) dtau during the creep stage */
static double creep_part_to(double t1, double t2, double t) {
  ref_t = t;
  gsl_function F = {inner_fn, NULL};
  double res = 0, err;
  if (t1 < t2) gsl_integration_qag(&F, t1, t2, 1e-15, 1e-13, 1000, GSL_INTEG_GAUSS61, W, &res, &err);
  return res;
}

/* p(u,t)/k for t > TH, u = r^2 (eq. 45 with the retraction at speed V after TH) */
static double p_ref(double u, double t) {
  double d0 = d_load(0), ret = -VV * ipsi_ss(t - TH);
  if (u <= 2 * RR * d0) /* entered at 0+ */
    return psi_ss(t) * (d0 - u / (2 * RR)) + creep_part(0, t) + ret;
  /* entry time t1: 2 R delta0(t1) = u, i.e. Phi(t1) = (u/2R)^2 pi k R / Q0 */
  double ph = pow(u / (2 * RR), 2) * M_PI * KK * RR / Q0;
  double t1 = -TAU / RHO * log((1 - ph) / (1 - RHO));
  return creep_part(t1, t) + ret;
}
static double edge_fn(double u, void *vp) { return p_ref(u, *(double *)vp); }
static double a2_ref(double t) {
  double umax = 2 * RR * d_load(TH);
  if (p_ref(0, t) <= 0) return 0;
  gsl_function F = {edge_fn, &t};
  gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(rs, &F, 0, umax);
  for (int i = 0; i < 200; i++) {
    gsl_root_fsolver_iterate(rs);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(rs), gsl_root_fsolver_x_upper(rs), 1e-17,
                               1e-14) == GSL_SUCCESS)
      break;
  }
  double u = gsl_root_fsolver_root(rs);
  gsl_root_fsolver_free(rs);
  return u;
}

static void test_unload_none(const setae_material *m) {
  double tend_guess = TH + 0.45;
  double tout[40];
  for (int k = 0; k < 40; k++) tout[k] = TH + (tend_guess - TH) * (k + 0.5) / 40.0;
  setae_solver *sv = solve(m, 0, 0, 1e-10, 40, tout);
  CHECK(sv != NULL);
  if (!sv) return;
  const setae_row *r = setae_solver_rows(sv);
  double ea = 0, sm = 2 * RR * d_load(TH);
  size_t nchk = 0, nin = 0;
  for (size_t k = 0; k < setae_solver_nrows(sv); k++) {
    if (r[k].t <= TH || r[k].is_event) continue;
    double u = a2_ref(r[k].t);
    ea = fmax(ea, fabs(r[k].a * r[k].a - u) / sm);
    nchk++;
    if (u > 2 * RR * d_load(0)) nin++;
  }
  printf("non-adhesive unloading after a force step (eqs. 45-47): %zu points (%zu in the creep "
         "zone), max |a^2 - ref|/a_m^2 %.2e, t_end %.10g\n",
         nchk, nin, ea, setae_solver_summary(sv)->t_end);
  CHECK(nchk > 10 && nin > 3);
  CHECK(ea < 1e-8);
  setae_solver_free(&sv);
}

/* Pressure during creep (eq. 30 with the creep history) and after the retraction starts. */
static void test_pressure_force(const setae_material *m) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  const double tp[] = {0.5, 3.0, TH, TH + 0.1, TH + 0.25};
  int st = setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st : setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, Q0, TH, VV, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, 1e-10);
  st = st ? st : setae_solver_set_pressure_times(sv, 5, tp, 31);
  st = st ? st : setae_solver_run(sv);
  CHECK(st == SETAE_OK);
  if (!st) {
    const setae_pressure_row *pr = setae_solver_pressure(sv);
    size_t np = setae_solver_npressure(sv);
    CHECK(np == 5 * 31);
    double ep = 0, pmax = KK * d_load(0) / RHO, edge = 0;
    for (size_t k = 0; k < np; k++) {
      double u = pr[k].r * pr[k].r, t = pr[k].t, pref;
      if (t <= TH) { /* loading: p/k = int_{t*}^t Psi(t - tau) d delta0, with the jump at 0+ */
        double d0 = d_load(0);
        if (u <= 2 * RR * d0)
          pref = psi_ss(t) * (d0 - u / (2 * RR)) + creep_part_to(0, t, t);
        else {
          double ph = pow(u / (2 * RR), 2) * M_PI * KK * RR / Q0;
          pref = creep_part_to(-TAU / RHO * log((1 - ph) / (1 - RHO)), t, t);
        }
      } else {
        pref = p_ref(u, t);
      }
      ep = fmax(ep, fabs(pr[k].p - KK * pref) / pmax);
      if (k % 31 == 30) edge = fmax(edge, fabs(pr[k].p) / pmax);
    }
    printf("pressure under force control: max |p - ref|/p_max %.2e, edge |p|/p_max %.2e\n", ep, edge);
    CHECK(ep < 1e-8 && edge < 1e-8);
  }
  setae_solver_free(&sv);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
}

/* Displacement control fed the force-controlled delta0(t) as a table returns Q(t) = Q0 up to the
 * table's interpolation error, which must fall as O(N^-2). */
static void test_force_vs_displacement(const setae_material *m) {
  double prev = INFINITY;
  for (int N = 50; N <= 800; N *= 4) {
    double *tt = malloc((size_t)(N + 1) * sizeof *tt), *vv = malloc((size_t)(N + 1) * sizeof *vv);
    for (int k = 0; k <= N; k++) {
      tt[k] = TH * k / N;
      vv[k] = d_load(tt[k] > 0 ? tt[k] : 0); /* the jump at 0+ is the first value */
    }
    setae_scene *sc = NULL;
    setae_protocol *p = NULL;
    setae_solver *sv = NULL;
    int st = setae_scene_create(&sc);
    st = st ? st : setae_scene_set_material(sc, m);
    st = st ? st : setae_scene_set_winkler(sc, KK);
    st = st ? st : setae_scene_set_sphere(sc, RR);
    st = st ? st : setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, (size_t)N + 1, tt, vv, &p);
    st = st ? st : setae_scene_set_protocol(sc, p);
    st = st ? st : setae_scene_set_output(sc, 301, NAN);
    st = st ? st : setae_solver_create(sc, &sv);
    st = st ? st : setae_solver_set_rtol(sv, 1e-11);
    st = st ? st : setae_solver_run(sv);
    CHECK(st == SETAE_OK);
    double e = 0;
    if (!st) {
      const setae_row *r = setae_solver_rows(sv);
      for (size_t k = 0; k < setae_solver_nrows(sv); k++)
        if (r[k].t > 0) e = fmax(e, fabs(r[k].Q - Q0) / Q0);
    }
    printf("displacement table of the force run's delta0, N = %d: max |Q - Q0|/Q0 = %.3e\n", N, e);
    CHECK(e < prev / 8); /* O(N^-2): a factor 16 per refinement by 4, with margin */
    prev = e;
    setae_solver_free(&sv);
    setae_protocol_free(&p);
    setae_scene_free(&sc);
    free(tt);
    free(vv);
  }
  CHECK(prev < 1e-4);
}

static void test_slp_after_force(const setae_material *m) {
  const double dl = 0.01;
  setae_solver *sv = solve(m, 1, dl, 1e-10, 0, NULL);
  CHECK(sv != NULL);
  if (!sv) return;
  const setae_summary *S = setae_solver_summary(sv);
  double dh = sqrt(Q0 * setae_material_creep(m, TH) / (M_PI * KK * RR));
  CHECK_CLOSE(S->delta_m, dh, 1e-9);
  CHECK_CLOSE(S->t_inc, TH + dl / VV, 1e-9);           /* eq. 5 with a_m^2 = 2 R delta0(t_hold) */
  CHECK_CLOSE(S->t_end, TH + (dh + dl) / VV, 1e-9);    /* delta0(t_end) = -dl */
  CHECK_CLOSE(S->delta_end, -dl, 1e-8);
  printf("SLP retraction after a force hold: t_inc %.12g, t_end %.12g (exact %.12g, %.12g)\n",
         S->t_inc, S->t_end, TH + dl / VV, TH + (dh + dl) / VV);
  setae_solver_free(&sv);
}

int main(void) {
  gsl_set_error_handler_off();
  W = gsl_integration_workspace_alloc(1000);
  setae_material *ss = NULL, *pr = NULL;
  CHECK(setae_material_create_standard_solid(RHO, TAU, &ss) == SETAE_OK);
  const double g[] = {0.3, 1.5, 2.0}, tau[] = {20.0, 1.0, 0.05};
  CHECK(setae_material_create_prony(3, g, tau, &pr) == SETAE_OK);
  test_creep(ss, "standard solid", phi_mat);
  test_creep(pr, "3-term Prony", phi_mat);
  /* the creep reference for the standard solid by hand as well */
  CHECK_CLOSE(setae_material_creep(ss, 1.7), phi_ss(1.7), 1e-14);
  test_slp_after_force(ss);
  test_slp_after_force(pr);
  test_unload_none(ss);
  test_pressure_force(ss);
  test_force_vs_displacement(ss);
  setae_material_free(&ss);
  setae_material_free(&pr);
  gsl_integration_workspace_free(W);
  CHECK_DONE();
}
