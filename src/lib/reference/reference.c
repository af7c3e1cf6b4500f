/* reference.c: point-by-point detachment reference (CVODE + rootfinding, Brent, quadrature), with
 * its own relaxation-to-creep conversion (Jacobi on the symmetric pencil of the Maxwell arms). */
#include "setae/reference.h"

#include <cvode/cvode.h>
#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdint.h>
#include <stdlib.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "setae/error.h"

/* ---- the creep spectrum (see reference.h) -------------------------------------------------- */

/* Cyclic Jacobi on the symmetric n x n matrix a (row-major, overwritten): eigenvalues lam[k] and
 * eigenvectors as the columns of v. Rotates (p, q) while |a_pq| > eps sqrt(a_pp a_qq), the
 * relative-accuracy test of Demmel & Veselic. 0 on convergence, -1 otherwise. */
static int jacobi_eigen(size_t n, double *a, double *v, double *lam) {
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) v[i * n + j] = i == j;
  for (int sweep = 0; sweep < 60; sweep++) {
    int rotated = 0;
    for (size_t p = 0; p + 1 < n; p++)
      for (size_t q = p + 1; q < n; q++) {
        const double apq = a[p * n + q], app = a[p * n + p], aqq = a[q * n + q];
        if (apq == 0 || fabs(apq) <= DBL_EPSILON * sqrt(app * aqq)) continue;
        rotated = 1;
        const double zeta = (aqq - app) / (2 * apq);
        const double t = (zeta >= 0 ? 1.0 : -1.0) / (fabs(zeta) + hypot(1.0, zeta));
        const double c = 1 / hypot(1.0, t), s = t * c;
        for (size_t k = 0; k < n; k++) {
          if (k == p || k == q) continue;
          const double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = a[p * n + k] = c * akp - s * akq;
          a[k * n + q] = a[q * n + k] = s * akp + c * akq;
        }
        a[p * n + p] = app - t * apq;
        a[q * n + q] = aqq + t * apq;
        a[p * n + q] = a[q * n + p] = 0;
        for (size_t k = 0; k < n; k++) {
          const double vkp = v[k * n + p], vkq = v[k * n + q];
          v[k * n + p] = c * vkp - s * vkq;
          v[k * n + q] = s * vkp + c * vkq;
        }
      }
    if (!rotated) {
      for (size_t i = 0; i < n; i++) lam[i] = a[i * n + i];
      return 0;
    }
  }
  return -1;
}

int setae_reference_creep_spectrum(size_t n, const double g[], const double tau[], double theta[],
                                   double h[], double *rho) {
  if (!rho || (n && (!g || !tau || !theta || !h))) return SETAE_ERR_INVALID;
  double G = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(isfinite(g[i]) && g[i] > 0 && isfinite(tau[i]) && tau[i] > 0)) return SETAE_ERR_INVALID;
    G += g[i];
  }
  if (!isfinite(G)) return SETAE_ERR_INVALID;
  *rho = 1 / (1 + G);
  if (n == 0) return SETAE_OK;
  if (n > SIZE_MAX / sizeof(double) / (2 * n + 3)) return SETAE_ERR_NOMEM;
  double *a = malloc((2 * n * n + 3 * n) * sizeof *a);
  if (!a) return SETAE_ERR_NOMEM;
  double *v = a + n * n, *u = v + n * n, *lam = u + n, *w = lam + n;
  for (size_t i = 0; i < n; i++) u[i] = sqrt(g[i] / ((1 + G) * tau[i]));
  for (size_t i = 0; i < n; i++) {
    double others = 1; /* 1 + G - g_i, summed without the cancellation */
    for (size_t j = 0; j < n; j++)
      if (j != i) others += g[j];
    for (size_t j = 0; j < n; j++) a[i * n + j] = i == j ? others / ((1 + G) * tau[i]) : -u[i] * u[j];
  }
  int st = jacobi_eigen(n, a, v, lam) ? SETAE_ERR_ROOT : SETAE_OK;
  for (size_t k = 0; !st && k < n; k++) {
    double ut = 0;
    for (size_t i = 0; i < n; i++) ut += u[i] * v[i * n + k];
    w[k] = *rho * ut * ut / lam[k];
    if (!(lam[k] > 0) || !isfinite(w[k])) st = SETAE_ERR_ROOT;
  }
  /* theta descending = lambda ascending (selection: n is small) */
  for (size_t k = 0; !st && k < n; k++) {
    size_t best = k;
    for (size_t j = k + 1; j < n; j++)
      if (lam[j] < lam[best]) best = j;
    double tl = lam[k], tw = w[k];
    lam[k] = lam[best], w[k] = w[best];
    lam[best] = tl, w[best] = tw;
    theta[k] = 1 / lam[k];
    h[k] = w[k];
  }
  free(a);
  return st;
}

/* ---- the scene's functions ------------------------------------------------------------------ */

/* The reference with its material data: g_i, tau_i as given, g_i e^(-t_m/tau_i), and the creep
 * spectrum of setae_reference_creep_spectrum. */
typedef struct {
  const setae_reference *r;
  size_t n;
  double rho;
  double *g, *tau, *gm, *theta, *h; /* one block */
} ref_t;

static void ref_free(ref_t *c) { free(c->g); }

static int ref_init(const setae_reference *r, ref_t *c) {
  *c = (ref_t){r, 0, 1, NULL, NULL, NULL, NULL, NULL};
  if (!r || !r->mat) return SETAE_ERR_INVALID;
  const size_t n = setae_material_nterms(r->mat);
  c->n = n;
  if (n == 0) return SETAE_OK;
  if (n > SIZE_MAX / (5 * sizeof(double))) return SETAE_ERR_NOMEM;
  c->g = malloc(5 * n * sizeof(double));
  if (!c->g) return SETAE_ERR_NOMEM;
  c->tau = c->g + n;
  c->gm = c->tau + n;
  c->theta = c->gm + n;
  c->h = c->theta + n;
  const double *g = setae_material_g(r->mat), *tau = setae_material_tau(r->mat);
  for (size_t i = 0; i < n; i++) {
    c->g[i] = g[i];
    c->tau[i] = tau[i];
    c->gm[i] = g[i] * exp(-r->t_m / tau[i]);
  }
  int st = setae_reference_creep_spectrum(n, c->g, c->tau, c->theta, c->h, &c->rho);
  if (st) ref_free(c);
  return st;
}

typedef struct {
  const ref_t *c;
  double v; /* the material point */
} point_t;

/* Time inside: x = t - t_m, the unloading clock, so that a debonding that lasts 1e-9 s after a
 * 10 s dwell is resolved to full precision (t itself carries ulp(t_m) ~ 2e-15 s). */

/* Psi(t_m + x) */
static double ref_psi(const ref_t *c, double x) {
  double psi = 1;
  for (size_t i = 0; i < c->n; i++) psi += c->gm[i] * exp(-x / c->tau[i]);
  return psi;
}

/* int_0^x Psi = x + sum g_i tau_i (1 - e^(-x/tau_i)) */
static double ref_psi_integral(const ref_t *c, double x) {
  double s = 0;
  for (size_t i = 0; i < c->n; i++) s -= c->g[i] * c->tau[i] * expm1(-x / c->tau[i]);
  return x + s;
}

/* p(v, t_m + x)/k_inf on unloading (eq. 55) */
static double ref_p(const ref_t *c, double v, double x) {
  const setae_reference *r = c->r;
  return ref_psi(c, x) * (r->delta00 - v / (2 * r->R)) - r->V * ref_psi_integral(c, x);
}

static double brent(double (*f)(double, void *), void *par, double a, double b, double tol) {
  gsl_function F = {f, par};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return NAN;
  if (gsl_root_fsolver_set(s, &F, a, b) != GSL_SUCCESS) {
    gsl_root_fsolver_free(s);
    return NAN;
  }
  /* the tolerance may lie below the spacing of doubles at the root: then the last iterate of the
   * 300 is the answer, as good as double allows */
  int status = GSL_CONTINUE, bad = 0;
  for (int it = 0; it < 300 && status == GSL_CONTINUE; it++) {
    if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) {
      bad = 1;
      break;
    }
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 0, tol);
  }
  double x = bad ? NAN : gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  return x;
}

struct pfn {
  const ref_t *c;
  double v, off;
};
static double p_fn(double t, void *vp) {
  struct pfn *q = vp;
  return ref_p(q->c, q->v, t) + q->off;
}

/* first x > 0 at which p(v, t_m + x) + off = 0 (p decreases on unloading); NaN if none */
static double p_crossing(const ref_t *c, double v, double off) {
  struct pfn q = {c, v, off};
  double a = 0, b = c->r->delta00 / c->r->V;
  if (p_fn(a, &q) <= 0) return a;
  for (int k = 0; k < 2000 && p_fn(b, &q) > 0; k++) b *= 2;
  return p_fn(b, &q) > 0 ? NAN : brent(p_fn, &q, a, b, 1e-15);
}

static int rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud) {
  point_t *P = ud;
  const ref_t *c = P->c;
  const double p = ref_p(c, P->v, t);
  const double *Y = N_VGetArrayPointer(y);
  double *D = N_VGetArrayPointer(yd);
  for (size_t k = 0; k < c->n; k++) D[k] = -Y[k] / c->theta[k] + c->h[k] / c->theta[k] * p * p;
  return isfinite(p) ? 0 : -1;
}

static int root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud) {
  point_t *P = ud;
  const ref_t *c = P->c;
  const double p = ref_p(c, P->v, t), pc = c->r->p_c / c->r->k_inf;
  double G = c->rho * p * p;
  const double *Y = N_VGetArrayPointer(y);
  for (size_t k = 0; k < c->n; k++) G += Y[k];
  g[0] = G / (pc * pc) - 1;
  return isfinite(g[0]) ? 0 : -1;
}

/* x_d(v): the point's detachment on the unloading clock */
static int detach_x(const ref_t *c, double v, double *t_d) {
  const setae_reference *r = c->r;
  const double pc = r->p_c / r->k_inf;
  if (!r->schapery) {
    *t_d = p_crossing(c, v, pc);
    return isfinite(*t_d) ? SETAE_OK : SETAE_ERR_ROOT;
  }
  const double t0 = p_crossing(c, v, 0.0);
  if (!isfinite(t0)) return SETAE_ERR_ROOT;
  const size_t neq = c->n ? c->n : 1;
  point_t P = {c, v};
  SUNContext ctx;
  if (SUNContext_Create(NULL, &ctx)) return SETAE_ERR_SOLVER;
  N_Vector y = N_VNew_Serial((sunindextype)neq, ctx);
  void *cv = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix((sunindextype)neq, (sunindextype)neq, ctx);
  SUNLinearSolver LS = y && A ? SUNLinSol_Dense(y, A, ctx) : NULL;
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
  ref_t c;
  int st = ref_init(r, &c);
  if (st) return st;
  double x = NAN;
  st = detach_x(&c, v, &x);
  *t_d = r->t_m + x;
  ref_free(&c);
  return st;
}

struct afn {
  const ref_t *c;
  double t;
  int err;
};
static double area_fn(double v, void *vp) {
  struct afn *q = vp;
  double td = NAN;
  if (detach_x(q->c, v, &td)) q->err = 1;
  return td - q->t;
}

/* a^2 at x on the unloading clock */
static int area_x(const ref_t *c, double t, double *s) {
  const double sm = 2 * c->r->R * c->r->delta00;
  double t_inc, t_end;
  int st = detach_x(c, sm, &t_inc);
  if (!st) st = detach_x(c, 0, &t_end);
  if (st) return st;
  if (t <= t_inc) {
    *s = sm;
    return SETAE_OK;
  }
  if (t >= t_end) {
    *s = 0;
    return SETAE_OK;
  }
  struct afn q = {c, t, 0};
  *s = brent(area_fn, &q, 0, sm, 1e-14);
  return q.err || !isfinite(*s) ? SETAE_ERR_SOLVER : SETAE_OK;
}

int setae_reference_area(const setae_reference *r, double t, double *s) {
  ref_t c;
  int st = ref_init(r, &c);
  if (st) return st;
  st = area_x(&c, t - r->t_m, s);
  ref_free(&c);
  return st;
}

struct qfn {
  const ref_t *c;
  double t;
};
static double q_integrand(double v, void *vp) {
  struct qfn *q = vp;
  return ref_p(q->c, v, q->t);
}

/* Q at x on the unloading clock */
static int force_x(const ref_t *c, double t, double *Q) {
  double s;
  int st = area_x(c, t, &s);
  if (st) return st;
  /* p is linear in v at fixed t: 4-point Gauss-Legendre is exact (an independent check of the
   * solver's moment formulation) */
  gsl_integration_glfixed_table *gl = gsl_integration_glfixed_table_alloc(4);
  if (!gl) return SETAE_ERR_NOMEM;
  struct qfn q = {c, t};
  gsl_function F = {q_integrand, &q};
  double res = s > 0 ? gsl_integration_glfixed(&F, 0, s, gl) : 0;
  gsl_integration_glfixed_table_free(gl);
  *Q = M_PI * c->r->k_inf * res;
  return SETAE_OK;
}

int setae_reference_force(const setae_reference *r, double t, double *Q) {
  ref_t c;
  int st = ref_init(r, &c);
  if (st) return st;
  st = force_x(&c, t - r->t_m, Q);
  ref_free(&c);
  return st;
}

struct mfn {
  const ref_t *c;
  int err;
};
static double force_fn(double t, void *vp) {
  struct mfn *q = vp;
  double Q = NAN;
  if (force_x(q->c, t, &Q)) q->err = 1;
  return Q;
}

static int solve(const ref_t *c, setae_reference_events *ev) {
  /* on the unloading clock throughout (ev->x_*), absolute times at the end */
  const setae_reference *r = c->r;
  const double sm = 2 * r->R * r->delta00;
  int st = detach_x(c, sm, &ev->t_inc);
  if (!st) st = detach_x(c, 0, &ev->t_end);
  if (!st) st = force_x(c, ev->t_inc, &ev->Q_inc);
  if (st) return st;
  /* global minimum: scan Q on (t_inc, t_end) uniformly and geometrically towards both ends (weak
   * adhesion puts the minimum just before detachment, a shallow smooth minimum may sit just after
   * t_inc), then Brent's minimizer bracketed by the nearest samples on both sides of the lowest
   * one. The samples are in time order. */
  struct mfn q = {c, 0};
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

int setae_reference_solve(const setae_reference *r, setae_reference_events *ev) {
  ref_t c;
  int st = ref_init(r, &c);
  if (st) return st;
  st = solve(&c, ev);
  ref_free(&c);
  return st;
}
