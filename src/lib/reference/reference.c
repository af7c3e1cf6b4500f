/* reference.c: point-by-point detachment reference (CVODE + rootfinding, Brent, quadrature). */
#include "setae/reference.h"

#include <cvode/cvode.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "setae/error.h"

typedef struct {
  const setae_reference *r;
  double v; /* the material point */
} point_t;

/* Time inside: x = t - t_m, the unloading clock, so that a debonding that lasts 1e-9 s after a
 * 10 s dwell is resolved to full precision (t itself carries ulp(t_m) ~ 2e-15 s). */

/* Psi(t_m + x) */
static double ref_psi(const setae_reference *r, double x) {
  const size_t n = setae_material_nterms(r->mat);
  const double *g = setae_material_g(r->mat), *tau = setae_material_tau(r->mat);
  double psi = 1;
  for (size_t i = 0; i < n; i++) psi += g[i] * exp(-r->t_m / tau[i]) * exp(-x / tau[i]);
  return psi;
}

/* p(v, t_m + x)/k_inf on unloading (eq. 55) */
static double ref_p(const setae_reference *r, double v, double x) {
  return ref_psi(r, x) * (r->delta00 - v / (2 * r->R)) -
         r->V * setae_material_relaxation_integral(r->mat, x);
}

static double brent(double (*f)(double, void *), void *par, double a, double b, double tol) {
  gsl_function F = {f, par};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return NAN;
  gsl_root_fsolver_set(s, &F, a, b);
  int status = GSL_CONTINUE;
  for (int it = 0; it < 300 && status == GSL_CONTINUE; it++) {
    gsl_root_fsolver_iterate(s);
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0, tol);
  }
  double x = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  return x;
}

struct pfn {
  const setae_reference *r;
  double v, off;
};
static double p_fn(double t, void *vp) {
  struct pfn *q = vp;
  return ref_p(q->r, q->v, t) + q->off;
}

/* first x > 0 at which p(v, t_m + x) + off = 0 (p decreases on unloading) */
static double p_crossing(const setae_reference *r, double v, double off) {
  struct pfn q = {r, v, off};
  double a = 0, b = r->delta00 / r->V;
  if (p_fn(a, &q) <= 0) return a;
  while (p_fn(b, &q) > 0) b *= 2;
  return brent(p_fn, &q, a, b, 1e-15);
}

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud) {
  point_t *P = ud;
  const size_t n = setae_material_nterms(P->r->mat);
  const double *h = setae_material_h(P->r->mat), *th = setae_material_theta(P->r->mat);
  const double p = ref_p(P->r, P->v, t);
  const double *Y = N_VGetArrayPointer(y);
  double *D = N_VGetArrayPointer(yd);
  for (size_t k = 0; k < n; k++) D[k] = -Y[k] / th[k] + h[k] / th[k] * p * p;
  return 0;
}

static int root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud) {
  point_t *P = ud;
  const setae_reference *r = P->r;
  const size_t n = setae_material_nterms(r->mat);
  const double p = ref_p(r, P->v, t), pc = r->p_c / r->k_inf;
  double G = setae_material_rho(r->mat) * p * p;
  const double *Y = N_VGetArrayPointer(y);
  for (size_t k = 0; k < n; k++) G += Y[k];
  g[0] = G / (pc * pc) - 1;
  return 0;
}

/* x_d(v): the point's detachment on the unloading clock */
static int detach_x(const setae_reference *r, double v, double *t_d) {
  const double pc = r->p_c / r->k_inf;
  if (!r->schapery) {
    *t_d = p_crossing(r, v, pc);
    return SETAE_OK;
  }
  const double t0 = p_crossing(r, v, 0.0);
  const size_t n = setae_material_nterms(r->mat);
  const size_t neq = n ? n : 1;
  point_t P = {r, v};
  SUNContext ctx;
  if (SUNContext_Create(NULL, &ctx)) return SETAE_ERR_SOLVER;
  N_Vector y = N_VNew_Serial((sunindextype)neq, ctx);
  void *cv = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix((sunindextype)neq, (sunindextype)neq, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, ctx);
  int st = SETAE_OK;
  if (!y || !cv || !A || !LS) {
    st = SETAE_ERR_NOMEM;
    goto out;
  }
  N_VConst(0.0, y);
  /* time scale: the retraction time and the retardation times */
  double T = r->delta00 / r->V;
  if (CVodeInit(cv, rhs, t0, y) < 0 || CVodeSStolerances(cv, r->rtol, r->rtol * pc * pc * 1e-3) < 0 ||
      CVodeSetUserData(cv, &P) < 0 || CVodeSetLinearSolver(cv, LS, A) < 0 ||
      CVodeRootInit(cv, 1, root) < 0 || CVodeSetMaxNumSteps(cv, 1000000) < 0) {
    st = SETAE_ERR_SOLVER;
    goto out;
  }
  int dir = 1;
  CVodeSetRootDirection(cv, &dir);
  CVodeSetNoInactiveRootWarn(cv);
  double tout = t0 + T, tret = t0;
  for (int it = 0; it < 10000; it++) {
    int flag = CVode(cv, tout, y, &tret, CV_NORMAL);
    if (flag == CV_ROOT_RETURN) {
      *t_d = tret;
      goto out;
    }
    if (flag < 0) {
      st = SETAE_ERR_SOLVER;
      goto out;
    }
    tout += T;
  }
  st = SETAE_ERR_SOLVER;
out:
  if (LS) SUNLinSolFree(LS);
  if (A) SUNMatDestroy(A);
  if (cv) CVodeFree(&cv);
  if (y) N_VDestroy(y);
  SUNContext_Free(&ctx);
  return st;
}

int setae_reference_detach_time(const setae_reference *r, double v, double *t_d) {
  double x;
  int st = detach_x(r, v, &x);
  *t_d = r->t_m + x;
  return st;
}

struct afn {
  const setae_reference *r;
  double t;
  int err;
};
static double area_fn(double v, void *vp) {
  struct afn *q = vp;
  double td;
  if (detach_x(q->r, v, &td)) q->err = 1;
  return td - q->t;
}

/* a^2 at x on the unloading clock */
static int area_x(const setae_reference *r, double t, double *s) {
  const double sm = 2 * r->R * r->delta00;
  double t_inc, t_end;
  int st = detach_x(r, sm, &t_inc);
  if (!st) st = detach_x(r, 0, &t_end);
  if (st) return st;
  if (t <= t_inc) {
    *s = sm;
    return SETAE_OK;
  }
  if (t >= t_end) {
    *s = 0;
    return SETAE_OK;
  }
  struct afn q = {r, t, 0};
  *s = brent(area_fn, &q, 0, sm, 1e-14);
  return q.err ? SETAE_ERR_SOLVER : SETAE_OK;
}

int setae_reference_area(const setae_reference *r, double t, double *s) {
  return area_x(r, t - r->t_m, s);
}

struct qfn {
  const setae_reference *r;
  double t;
};
static double q_integrand(double v, void *vp) {
  struct qfn *q = vp;
  return ref_p(q->r, v, q->t);
}

/* Q at x on the unloading clock */
static int force_x(const setae_reference *r, double t, double *Q) {
  double s;
  int st = area_x(r, t, &s);
  if (st) return st;
  /* p is linear in v at fixed t: 4-point Gauss-Legendre is exact (an independent check of the
   * solver's moment formulation) */
  gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(4);
  if (!gl) return SETAE_ERR_NOMEM;
  struct qfn q = {r, t};
  gsl_function F = {q_integrand, &q};
  double res = s > 0 ? gsl_integration_glfixed(&F, 0, s, gl) : 0;
  gsl_integration_glfixed_table_free(gl);
  *Q = M_PI * r->k_inf * res;
  return SETAE_OK;
}

int setae_reference_force(const setae_reference *r, double t, double *Q) {
  return force_x(r, t - r->t_m, Q);
}

struct mfn {
  const setae_reference *r;
  int err;
};
static double force_fn(double t, void *vp) {
  struct mfn *q = vp;
  double Q = NAN;
  if (force_x(q->r, t, &Q)) q->err = 1;
  return Q;
}

int setae_reference_solve(const setae_reference *r, setae_reference_events *ev) {
  /* on the unloading clock throughout (ev->x_*), absolute times at the end */
  const double sm = 2 * r->R * r->delta00;
  int st = detach_x(r, sm, &ev->t_inc);
  if (!st) st = detach_x(r, 0, &ev->t_end);
  if (!st) st = force_x(r, ev->t_inc, &ev->Q_inc);
  if (st) return st;
  /* global minimum: scan Q on (t_inc, t_end) uniformly and geometrically towards both ends (weak
   * adhesion puts the minimum just before detachment, a shallow smooth minimum may sit just after
   * t_inc), then Brent's minimizer bracketed by the nearest samples on both sides of the lowest
   * one. The samples are in time order. */
  struct mfn q = {r, 0};
  enum { NU = 64, NG = 40, NI = 30, NS = NU + NG + NI + 1 };
  double ts[NS], Qs[NS];
  int ns = 0;
  const double L = ev->t_end - ev->t_inc;
  ts[ns++] = ev->t_inc;
  for (int j = NI; j >= 1; j--) ts[ns++] = ev->t_inc + L * ldexp(1.0, -j) / NU;
  for (int k = 1; k < NU; k++) ts[ns++] = ev->t_inc + L * k / NU;
  for (int j = 1; j <= NG; j++) ts[ns++] = ev->t_end - L * ldexp(1.0, -j) / NU;
  ts[ns++] = ev->t_end;
  for (int k = 0; k < ns; k++) Qs[k] = k == 0 ? ev->Q_inc : (k == ns - 1 ? 0.0 : force_fn(ts[k], &q));
  int kbest = 0;
  for (int k = 1; k < ns; k++)
    if (Qs[k] < Qs[kbest]) kbest = k;
  double best_t = ts[kbest], best_Q = Qs[kbest];
  ev->pulloff_at_kink = 1;
  ev->t_pulloff = ev->t_inc;
  ev->Q_pulloff = ev->Q_inc;
  if (kbest > 0 && kbest < ns - 1) {
    double a = ev->t_inc, b = ev->t_end;
    for (int k = 0; k < ns; k++) {
      if (ts[k] < best_t && ts[k] > a) a = ts[k];
      if (ts[k] > best_t && ts[k] < b) b = ts[k];
    }
    gsl_function F = {force_fn, &q};
    double fa = force_fn(a, &q), fb = b < ev->t_end ? force_fn(b, &q) : 0.0;
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!m) return SETAE_ERR_NOMEM;
    /* the bracket must hold strictly, or GSL would call its error handler */
    if (best_Q < fa && best_Q < fb &&
        gsl_min_fminimizer_set_with_values(m, &F, best_t, best_Q, a, fa, b, fb) == GSL_SUCCESS) {
      int status = GSL_CONTINUE;
      for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
        gsl_min_fminimizer_iterate(m);
        status = gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m),
                                       0, 1e-10);
      }
      best_t = gsl_min_fminimizer_x_minimum(m);
      best_Q = gsl_min_fminimizer_f_minimum(m);
    }
    gsl_min_fminimizer_free(m);
    /* smooth only if clearly below the kink: a difference at the level of Q's own noise
     * (1e-12 of |Q_inc|) is no minimum */
    if (best_Q < ev->Q_inc - 1e-12 * fabs(ev->Q_inc)) {
      ev->pulloff_at_kink = 0;
      ev->t_pulloff = best_t;
      ev->Q_pulloff = best_Q;
    }
  }
  ev->x_inc = ev->t_inc;
  ev->x_end = ev->t_end;
  ev->x_pulloff = ev->t_pulloff;
  ev->t_inc += r->t_m;
  ev->t_end += r->t_m;
  ev->t_pulloff += r->t_m;
  return q.err ? SETAE_ERR_SOLVER : SETAE_OK;
}
