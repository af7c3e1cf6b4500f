/* ida_engine.c: the discrete engine's IDA integrator (setae/discrete.h).
 *
 * Unknowns, N pillars and m creep terms: u_ij (m N, differential), v_ij (m N, differential, law
 * schapery only), P_j (N, algebraic) and, under force control, delta0 (1, algebraic). Residual:
 *   u rows   theta_i u_ij' - (P_j - u_ij)
 *   v rows   theta_i v_ij' - (min(P_j, 0)^2 - v_ij)
 *   P rows   attached: ((C W)_j - E (delta0 - f_j))/c0,  W = rho P + sum_i h_i u_i;  free: P_j
 *   delta0   sum_j P_j - Q(t)  (force control), or delta0 - delta0(t) where it is prescribed
 *            (the retraction of a force-controlled step-hold-retract).
 * The Newton matrix J = dF/dy + cj dF/dy' is solved exactly by a custom SUNDIALS linear solver
 * (type MATRIX_EMBEDDED): eliminating x_u = (b_u + x_P)/(1 + cj theta) leaves
 * beta(cj) C_SS x_P,S = c0 b_P,S - (C q)_S (+ E x_delta), beta = rho + sum h_i/(1 + cj theta_i),
 * q = sum_i h_i b_u,i/(1 + cj theta_i) + beta x_P,F, i.e. one product with C and one solve with
 * C_SS (linsys.c: Cholesky, or PCG with FFT products), plus C_SS^{-1} 1_S under force control.
 * This is the preconditioner of the design card taken to its limit: the exact inverse
 * of the Newton matrix, so no outer Krylov iteration is needed.
 * Events: one root function per pillar (touch of a free pillar, detachment of an attached one),
 * one per pillar for Schapery's t0_j (P_j turning tensile: the memory v restarts from 0), and
 * dQ/dt (smooth minima of Q after t_m). At an event the set is updated, the forces recomputed
 * (one linear solve), every pillar then past its criterion goes too (the avalanche), and IDA
 * restarts from the consistent state. */
#include <ida/ida.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "discrete/engine_impl.h"
#include "discrete/events.h"
#include "discrete/integrators.h"
#include "setae/error.h"
#include "util/nvec.h"
#include "util/fault.h"

#define BAND 1e-10   /* root functions within this of zero at an event are simultaneous */
#define TOL_STRICT 1e-12 /* strict violation after a consistent solve, relative to the scale */
/* the floor of the forces' absolute tolerance, relative to P_s: the round-off of a force from
 * the constraint (differences of terms of order P_s) is a few ulps of P_s, and below ~1e-16 P_s
 * IDA's Newton test cannot be met (measured: rtol 1e-12 and P_c = 1e-6 P_s fail with a floor of
 * 1e-16 and run in 1245 steps with 1e-14; issue 18, item 3) */
#define ATOL_FLOOR 1e-14

typedef struct {
  setae_discrete *d;
  dproblem *pb;
  dresults *res;
  dlinsys ls;
  SUNContext ctx;
  void *ida;
  N_Vector y, yp, atol, id, ytmp;
  SUNLinearSolver LS;
  size_t n, m, off_v, off_P, off_d, neq;
  int schap, has_d;
  int dpres;       /* delta0 prescribed now */
  double d_hold;   /* delta0 at t_hold (force SHR) */
  size_t piece;
  int qroot;       /* the dQ/dt root is active on this piece */
  size_t nroots;
  int *rinfo;
  unsigned char *state, *att, *switched, *pre_neg, *nsw, *tens_seen, *neg_seen;
  double *W, *CW, *U, *t1, *t2, *gv;
  double delta; /* delta0 of the last consistent state */
  size_t ns_prev;
  int done, ended_free;
  long steps, resevals, nniters, netf, nncf, rtevals, restarts;
  const double *t_out;
  size_t n_out, k_out, k_pil;
  int inited;
  int initial_phase;
  double newton_tol, state_tol; /* inner PCG tolerances: Newton solves, consistent states */
  double h_last;
  /* the switch tolerances of the current consistent state (issue 18, item 11): a force
   * [force], a tip position [length], and the part of them measured from the solve (the
   * refinement's correction: 0 on the dense path), see consistent() */
  double tolP, tolw, errP;
} irun;

/* ---- protocol ------------------------------------------------------------------------------- */

static double delta_presc(const irun *R, double t) {
  const dproblem *pb = R->pb;
  if (pb->control == SETAE_CONTROL_FORCE) return R->d_hold - pb->V * (t - pb->t_hold);
  return dproblem_value(pb, R->piece, t);
}
static double delta_rate(const irun *R) {
  const dproblem *pb = R->pb;
  if (pb->control == SETAE_CONTROL_FORCE) return -pb->V;
  return dproblem_rate(pb, R->piece);
}
static double q_target(const irun *R, double t) { return dproblem_value(R->pb, R->piece, t); }

static double y_delta(const irun *R, double t, const double *y) {
  return R->dpres ? delta_presc(R, t) : y[R->off_d];
}

/* W = rho P + sum h_i u_i and CW = C W. */
static int compute_cw(irun *R, const double *y) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  const double *P = y + R->off_P;
  for (size_t k = 0; k < n; k++) {
    double w = pb->rho * P[k];
    for (size_t i = 0; i < R->m; i++) w += pb->h[i] * y[i * n + k];
    if (!isfinite(w)) return 1;
    R->W[k] = w;
  }
  return dls_product(&R->ls, R->W, R->CW) == SETAE_OK ? 0 : -1;
}

/* ---- residual ------------------------------------------------------------------------------- */

static int resfn(realtype t, N_Vector yy, N_Vector yyp, N_Vector rr, void *ud) {
  irun *R = ud;
  const dproblem *pb = R->pb;
  if (!isfinite(t) || setae_fault_fire(SETAE_FAULT_RESIDUAL)) return -1;
  const double *y = N_VGetArrayPointer(yy), *yp = N_VGetArrayPointer(yyp);
  double *r = N_VGetArrayPointer(rr);
  size_t n = R->n;
  int st = compute_cw(R, y);
  if (st) return st;
  const double *P = y + R->off_P;
  double delta = y_delta(R, t, y);
  for (size_t i = 0; i < R->m; i++)
    for (size_t k = 0; k < n; k++)
      r[i * n + k] = pb->theta[i] * yp[i * n + k] - (P[k] - y[i * n + k]);
  if (R->schap)
    for (size_t i = 0; i < R->m; i++)
      for (size_t k = 0; k < n; k++) {
        size_t q = R->off_v + i * n + k;
        double pm = P[k] < 0 ? P[k] : 0;
        r[q] = pb->theta[i] * yp[q] - (pm * pm - y[q]);
      }
  for (size_t k = 0; k < n; k++)
    r[R->off_P + k] = R->att[k] ? (R->CW[k] - pb->E * (delta - pb->f[k])) / pb->c0 : P[k];
  if (R->has_d) {
    if (R->dpres) r[R->off_d] = y[R->off_d] - delta_presc(R, t);
    else {
      double Q = 0;
      for (size_t k = 0; k < n; k++) Q += P[k];
      r[R->off_d] = Q - q_target(R, t);
    }
  }
  for (size_t q = 0; q < R->neq; q++)
    if (!isfinite(r[q])) return 1;
  return 0;
}

/* ---- the exact Newton solve (custom linear solver) ------------------------------------------ */

static SUNLinearSolver_Type ls_gettype(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_MATRIX_EMBEDDED;
}
static int ls_setup(SUNLinearSolver S, SUNMatrix A) {
  (void)S;
  (void)A;
  return 0;
}
static int ls_free(SUNLinearSolver S) {
  SUNLinSolFreeEmpty(S);
  return 0;
}

static int ls_solve_set(irun *R, const double *b, double *x, double *Cq, double *q, double beta);

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector xv, N_Vector bv, realtype tol) {
  (void)A;
  (void)tol;
  irun *R = S->content;
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  double cj;
  N_Vector ycur;
  if (IDAGetCurrentCj(R->ida, &cj) != IDA_SUCCESS || IDAGetCurrentY(R->ida, &ycur) != IDA_SUCCESS)
    return -1;
  const double *b = N_VGetArrayPointer(bv), *yc = N_VGetArrayPointer(ycur);
  double *x = N_VGetArrayPointer(xv);
  double beta = pb->rho;
  for (size_t i = 0; i < m; i++) beta += pb->h[i] / (1 + cj * pb->theta[i]);
  double *q = R->t1, *Cq = R->t2;
  for (size_t k = 0; k < n; k++) {
    double z = 0;
    for (size_t i = 0; i < m; i++) z += pb->h[i] * b[i * n + k] / (1 + cj * pb->theta[i]);
    q[k] = z + (R->att[k] ? 0 : beta * b[R->off_P + k]);
  }
  if (dls_product(&R->ls, q, Cq) != SETAE_OK) return -1;
  R->ls.pcg_tol = R->newton_tol;
  int ok = ls_solve_set(R, b, x, Cq, q, beta);
  R->ls.pcg_tol = R->state_tol;
  if (ok) return ok;
  for (size_t i = 0; i < m; i++) {
    double den = 1 + cj * pb->theta[i];
    for (size_t k = 0; k < n; k++) x[i * n + k] = (b[i * n + k] + x[R->off_P + k]) / den;
  }
  if (R->schap)
    for (size_t i = 0; i < m; i++) {
      double den = 1 + cj * pb->theta[i];
      for (size_t k = 0; k < n; k++) {
        size_t o = R->off_v + i * n + k;
        double pk = yc[R->off_P + k];
        x[o] = (b[o] + 2 * (pk < 0 ? pk : 0) * x[R->off_P + k]) / den;
      }
    }
  for (size_t q2 = 0; q2 < R->neq; q2++)
    if (!isfinite(x[q2])) return 1;
  return 0;
}

/* The attached-set part of ls_solve: x_P (and x_delta) from Cq = c0 b_P - (C q)_S. */
static int ls_solve_set(irun *R, const double *b, double *x, double *Cq, double *q, double beta) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  double *xP = x + R->off_P;
  for (size_t k = 0; k < n; k++) Cq[k] = R->att[k] ? pb->c0 * b[R->off_P + k] - Cq[k] : 0;
  double xd = 0;
  if (R->has_d && !R->dpres) {
    const double *y1;
    if (R->ls.ns == 0 || dls_ones(&R->ls, &y1) != SETAE_OK) return -1;
    if (dls_solve(&R->ls, Cq, q) != SETAE_OK) return -1; /* y0 in q */
    double sF = 0, s0 = 0, s1 = 0;
    for (size_t k = 0; k < n; k++) {
      if (R->att[k]) {
        s0 += q[k];
        s1 += y1[k];
      } else
        sF += b[R->off_P + k];
    }
    xd = (beta * (b[R->off_d] - sF) - s0) / (pb->E * s1);
    for (size_t k = 0; k < n; k++)
      xP[k] = R->att[k] ? (q[k] + pb->E * xd * y1[k]) / beta : b[R->off_P + k];
    x[R->off_d] = xd;
  } else {
    if (R->has_d) xd = b[R->off_d];
    for (size_t k = 0; k < n; k++)
      if (R->att[k]) Cq[k] += pb->E * xd;
    if (dls_solve(&R->ls, Cq, q) != SETAE_OK) return -1;
    for (size_t k = 0; k < n; k++) xP[k] = R->att[k] ? q[k] / beta : b[R->off_P + k];
    if (R->has_d) x[R->off_d] = xd;
  }
  return 0;
}

/* ---- root functions ------------------------------------------------------------------------- */

/* The detachment function of attached pillar j (crosses from - to + at the event; events.h),
 * law none's shifted by the force's switch tolerance. */
static double detach_fn(const irun *R, const double *y, size_t j, double delta) {
  const double *v = R->schap ? y + R->off_v + j : NULL;
  return dlaw_detach(R->pb, j, y[R->off_P + j], delta, v, R->n, R->tolP);
}

/* The tip of free pillar j against the punch surface (> 0: inside the punch) [length]. */
static double touch_gap(const irun *R, size_t j, double delta) {
  const dproblem *pb = R->pb;
  return delta - pb->f[j] - R->CW[j] / pb->E;
}

static double touch_fn(const irun *R, size_t j, double delta) {
  const dproblem *pb = R->pb;
  if (!isfinite(pb->f[j])) return -1;
  /* shifted by the switch tolerance, as the avalanche's test: after a resolve every free pillar
   * has touch_fn <= 0, so it sees its rising crossing (unshifted, a pillar left free within the
   * tolerance inside the punch never saw one again) */
  return (touch_gap(R, j, delta) - R->tolw) / pb->d_s;
}

/* All root values into g (CW must be current for y). */
static void root_values(irun *R, double t, const double *y, const double *yp, double *g) {
  size_t n = R->n;
  double delta = y_delta(R, t, y);
  for (size_t j = 0; j < n; j++)
    g[j] = R->att[j] ? detach_fn(R, y, j, delta) : touch_fn(R, j, delta);
  size_t o = n;
  if (R->schap) {
    for (size_t j = 0; j < n; j++)
      g[o + j] = R->att[j] && R->tens_seen[j] ? -y[R->off_P + j] / R->pb->P_s : -1;
    o += n;
  }
  double dq = 0;
  size_t ns = 0;
  for (size_t j = 0; j < n; j++) {
    dq += yp[R->off_P + j];
    ns += R->att[j];
  }
  g[o] = R->qroot ? dq * R->pb->t_s / (R->pb->P_s * (double)(ns ? ns : 1)) : -1;
}

static int rootfn(realtype t, N_Vector yy, N_Vector yyp, realtype *gout, void *ud) {
  irun *R = ud;
  if (!isfinite(t) || setae_fault_fire(SETAE_FAULT_ROOT)) return -1;
  const double *y = N_VGetArrayPointer(yy);
  if (compute_cw(R, y)) return -1;
  root_values(R, t, y, N_VGetArrayPointer(yyp), gout);
  for (size_t q = 0; q < R->nroots; q++)
    if (!isfinite(gout[q])) return -1;
  return 0;
}

/* ---- consistent states ---------------------------------------------------------------------- */

/* U = sum h_i u_i into R->U; CU into R->t2. */
static int hist_product(irun *R, const double *u, double *CU) {
  size_t n = R->n;
  for (size_t k = 0; k < n; k++) {
    double s = 0;
    for (size_t i = 0; i < R->m; i++) s += R->pb->h[i] * u[i * n + k];
    R->U[k] = s;
  }
  return dls_product(&R->ls, R->U, CU);
}

/* The forces X of the constraint rho C_SS X_S = E (d - g)_S - CU_S on the attached set (X = 0
 * off it), with d given (prescribed delta0, or its rate) or, under force control, such that
 * sum X = q (the force, or its rate); d is written to *d_out. g is f for a state, NULL (0) for
 * the derivatives. */
static int set_forces(irun *R, const double *CU, const double *g, double d_given, double q,
                      double *X, double *d_out) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  double *rhs = R->t1;
  int st;
  if (R->has_d && !R->dpres) {
    const double *y1;
    for (size_t k = 0; k < n; k++) rhs[k] = R->att[k] ? -pb->E * (g ? g[k] : 0) - CU[k] : 0;
    st = dls_ones(&R->ls, &y1);
    if (st == SETAE_OK) st = dls_solve(&R->ls, rhs, X);
    if (st != SETAE_OK) return st;
    double s0 = 0, s1 = 0;
    for (size_t k = 0; k < n; k++)
      if (R->att[k]) {
        s0 += X[k];
        s1 += y1[k];
      }
    double d = (pb->rho * q - s0) / (pb->E * s1);
    for (size_t k = 0; k < n; k++) X[k] = R->att[k] ? (X[k] + pb->E * d * y1[k]) / pb->rho : 0;
    *d_out = d;
  } else {
    for (size_t k = 0; k < n; k++)
      rhs[k] = R->att[k] ? pb->E * (d_given - (g ? g[k] : 0)) - CU[k] : 0;
    st = dls_solve(&R->ls, rhs, X);
    if (st != SETAE_OK) return st;
    for (size_t k = 0; k < n; k++) X[k] /= pb->rho;
    *d_out = d_given;
  }
  return SETAE_OK;
}

/* The switch tolerances of a consistent state (CW current). The force: TOL_STRICT P_s, or twice
 * the measured error of the forces where that is larger (FFT path: the largest correction of the
 * refinement step, over rho; under force control delta0's error adds at most as much). The tip:
 * TOL_STRICT d_s, the force tolerance's own tip displacement tolP c0/E, or ten times the largest
 * misfit of an attached tip (the residual of the state, from a fresh product), whichever is
 * largest. Before issue 18 the switch tests used 1e-12 P_s while the PCG forces were solved to
 * a relative residual of 1e-10 (rtol 1e-6): a just-touched pillar's sign was noise. */
static void set_tolerances(irun *R, double delta) {
  const dproblem *pb = R->pb;
  double mis = 0;
  for (size_t k = 0; k < R->n; k++)
    if (R->att[k]) {
      double e = fabs(R->CW[k] / pb->E - (delta - pb->f[k]));
      if (e > mis) mis = e;
    }
  R->errP = 2 * R->ls.err_max / pb->rho;
  R->tolP = fmax(TOL_STRICT * pb->P_s, R->errP);
  R->tolw = fmax(fmax(TOL_STRICT * pb->d_s, R->tolP * pb->c0 / pb->E), 10 * mis);
}

/* A failed attached-set solve at t, named with the linear solver's own message (issue 19: a PCG
 * solve that does not converge is reported with SUNDIALS' flag, its residual and the set size). */
static int solve_failed(irun *R, int st, const char *what, double t) {
  if (!R->d->msg[0])
    snprintf(R->d->msg, sizeof R->d->msg, "%s of the %zu attached pillars at t = %.17g: %s", what,
             R->ls.ns, t, R->ls.msg[0] ? R->ls.msg : setae_strerror(st));
  return st;
}

/* Forces (and delta0 under force control) on the current set, from u at time t; then CW for the
 * tips. y holds u (and v); P and delta are written into y. Under force control with no pillar
 * attached it is not called. */
static int consistent(irun *R, double t, double *y) {
  size_t n = R->n;
  double *P = y + R->off_P, delta;
  int st = dls_set_active(&R->ls, R->att);
  if (st == SETAE_OK) st = hist_product(R, y, R->t2);
  R->ls.refine = !R->pb->dense;
  if (st == SETAE_OK)
    st = set_forces(R, R->t2, R->pb->f, R->dpres ? delta_presc(R, t) : 0,
                    R->has_d && !R->dpres ? q_target(R, t) : 0, P, &delta);
  R->ls.refine = 0;
  if (st != SETAE_OK) return solve_failed(R, st, "the forces", t);
  if (R->has_d) y[R->off_d] = delta;
  R->delta = delta;
  for (size_t k = 0; k < n; k++)
    if (!isfinite(P[k])) {
      snprintf(R->d->msg, sizeof R->d->msg, "non-finite pillar force at t = %.17g", t);
      return SETAE_ERR_SOLVER;
    }
  if (compute_cw(R, y)) return SETAE_ERR_SOLVER;
  set_tolerances(R, delta);
  return SETAE_OK;
}

/* yp from a consistent y: u', v' from their ODEs, P' (and delta0') from the derivative of the
 * constraints (one more solve, to the Newton tolerance: y' is IDA's predictor). */
static int derivatives(irun *R, double t, const double *y, double *yp) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  const double *P = y + R->off_P;
  for (size_t i = 0; i < R->m; i++)
    for (size_t k = 0; k < n; k++)
      yp[i * n + k] = (P[k] - y[i * n + k]) / pb->theta[i];
  if (R->schap)
    for (size_t i = 0; i < R->m; i++)
      for (size_t k = 0; k < n; k++) {
        size_t q = R->off_v + i * n + k;
        double pm = P[k] < 0 ? P[k] : 0;
        yp[q] = (pm * pm - y[q]) / pb->theta[i];
      }
  double dd;
  R->ls.pcg_tol = R->newton_tol;
  int st = hist_product(R, yp, R->t2);
  if (st == SETAE_OK)
    st = set_forces(R, R->t2, NULL, R->dpres ? delta_rate(R) : 0,
                    R->has_d && !R->dpres ? dproblem_rate(pb, R->piece) : 0, yp + R->off_P, &dd);
  R->ls.pcg_tol = R->state_tol;
  if (st != SETAE_OK) return solve_failed(R, st, "the force rates", t);
  if (R->has_d) yp[R->off_d] = dd;
  return st;
}

/* ---- output --------------------------------------------------------------------------------- */

static void row_values(irun *R, double t, const double *y, double *delta, double *a, double *Q,
                       size_t *natt) {
  dres_row_stats(R->pb, y + R->off_P, R->att, Q, a, natt);
  *delta = (R->has_d && !R->dpres && *natt == 0) ? NAN : y_delta(R, t, y);
}

static int emit_row(irun *R, double t, const double *y, int is_event) {
  if (is_event && !R->d->event_rows) return SETAE_OK;
  double delta, a, Q;
  size_t na;
  row_values(R, t, y, &delta, &a, &Q, &na);
  return is_event ? dres_event_row(R->res, t, delta, a, Q, na)
                  : dres_row(R->res, t, delta, a, Q, na, 0);
}

static int emit_pillars(irun *R, double t, const double *y) {
  if (compute_cw(R, y)) return SETAE_ERR_SOLVER;
  for (size_t j = 0; j < R->n; j++) R->t1[j] = R->CW[j] / R->pb->E;
  return dres_pillars(R->res, R->pb, t, y + R->off_P, R->t1, R->state);
}

/* Output rows and pillar snapshots at the requested times in (t0, t1] (t0 < 0: from 0), from
 * IDA's interpolant (dense = 1) or from y itself. */
static int emit_until(irun *R, double t1, const double *ynow, int dense) {
  setae_discrete *d = R->d;
  while (R->k_out < R->n_out && R->t_out[R->k_out] <= t1) {
    const double *yv = ynow;
    if (dense && R->t_out[R->k_out] < t1) {
      if (IDAGetDky(R->ida, R->t_out[R->k_out], 0, R->ytmp) != IDA_SUCCESS) return SETAE_ERR_SOLVER;
      yv = N_VGetArrayPointer(R->ytmp);
    }
    int st = emit_row(R, R->t_out[R->k_out], yv, 0);
    if (st != SETAE_OK) return st;
    R->k_out++;
  }
  while (R->k_pil < d->n_pil && d->t_pil[R->k_pil] <= t1) {
    const double *yv = ynow;
    if (dense && d->t_pil[R->k_pil] < t1) {
      if (IDAGetDky(R->ida, d->t_pil[R->k_pil], 0, R->ytmp) != IDA_SUCCESS) return SETAE_ERR_SOLVER;
      yv = N_VGetArrayPointer(R->ytmp);
    }
    int st = emit_pillars(R, d->t_pil[R->k_pil], yv);
    if (st != SETAE_OK) return st;
    R->k_pil++;
  }
  return SETAE_OK;
}

/* ---- events --------------------------------------------------------------------------------- */

/* The law's criterion (events.h) with the switch tolerances of the consistent state. */
static int past_criterion(const irun *R, const double *y, size_t j, double delta) {
  const dproblem *pb = R->pb;
  dlaw_tol tol = {R->tolP, fmax(TOL_STRICT * pb->d_s, R->tolw), TOL_STRICT};
  if (pb->law == SETAE_ADHESION_SCHAPERY)
    tol.g = fmax(TOL_STRICT, 2 * pb->rho * R->errP / dproblem_crit(pb, j)); /* its own P_c */
  const double *v = R->schap ? y + R->off_v + j : NULL;
  return dlaw_past(pb, j, y[R->off_P + j], delta, v, R->n, &tol, R->initial_phase);
}

static void attach(irun *R, double *y, size_t j) {
  R->att[j] = 1;
  R->tens_seen[j] = R->neg_seen[j] = 0;
  R->state[j] = SETAE_PILLAR_ATTACHED;
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) y[R->off_v + i * R->n + j] = 0;
}
static void detach(irun *R, double *y, size_t j) {
  R->att[j] = 0;
  R->state[j] = SETAE_PILLAR_DETACHED;
  y[R->off_P + j] = 0;
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) y[R->off_v + i * R->n + j] = 0;
}

/* Under force control with no pillar attached and Q(t) > 0: the punch comes down onto the
 * highest tip(s), delta0 = min_j (f_j + w_j). */
static void attach_nearest(irun *R, double *y) {
  size_t n = R->n;
  double best = INFINITY;
  for (size_t j = 0; j < n; j++) {
    double z = R->pb->f[j] + R->CW[j] / R->pb->E;
    if (z < best) best = z;
  }
  for (size_t j = 0; j < n; j++) {
    double z = R->pb->f[j] + R->CW[j] / R->pb->E;
    if (isfinite(z) && z <= best + BAND * R->pb->d_s) attach(R, y, j);
  }
}

/* Resolves the set at time t from y (u, v as they are; P, delta recomputed): round 0 switches
 * the pillars flagged (rinfo, may be NULL) or within BAND of their root, then every pillar past
 * its criterion, until none is. Counts the event. */
/* The time derivatives of the root functions of the first n roots at an event (into out), from
 * IDA's y' there: a pillar within BAND of its root switches in round 0 only when its function
 * rises (a pillar that has just attached has P ~ 0, i.e. it sits on its detachment root, but
 * moves away from it; switching it back was issue 18's spurious detachments). One product. */
static int root_rates(irun *R, const double *y, const double *yp, double *out) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  double dd = R->has_d && !R->dpres ? yp[R->off_d] : delta_rate(R);
  for (size_t k = 0; k < n; k++) {
    double w = pb->rho * yp[R->off_P + k];
    for (size_t i = 0; i < R->m; i++) w += pb->h[i] * yp[i * n + k];
    R->U[k] = w;
  }
  if (dls_product(&R->ls, R->U, R->t1) != SETAE_OK) return SETAE_ERR_SOLVER;
  for (size_t j = 0; j < n; j++) {
    double P = y[R->off_P + j], Pd = yp[R->off_P + j];
    if (!R->att[j]) {
      out[j] = dd - R->t1[j] / pb->E;
      continue;
    }
    switch (pb->law) {
    case SETAE_ADHESION_NONE:
    case SETAE_ADHESION_PC: out[j] = -Pd; break;
    case SETAE_ADHESION_SLP: out[j] = -dd; break;
    case SETAE_ADHESION_SCHAPERY: {
      double sd = 2 * pb->rho * (P < 0 ? P : 0) * Pd;
      for (size_t i = 0; i < R->m; i++) sd += pb->h[i] * yp[R->off_v + i * n + j];
      out[j] = sd;
      break;
    }
    }
  }
  return SETAE_OK;
}

static int resolve(irun *R, double t, double *y, const double *yp, const int *rinfo,
                   int initial) {
  dproblem *pb = R->pb;
  setae_discrete_summary *S = &R->res->S;
  size_t n = R->n, ntouch, ndet, best = (size_t)-1, fails = 0;
  double *g = R->gv;
  memcpy(R->switched, R->att, n);
  memset(R->nsw, 0, n);
  dres_av_begin(R->res, pb, y + R->off_P, R->att);
  /* Schapery: t0_j is the moment P_j turned tensile; a force that jumps from compressive to
   * tensile at this instant (a neighbour left) starts its memory here */
  unsigned char *pre_neg = R->pre_neg;
  for (size_t j = 0; j < n; j++) pre_neg[j] = y[R->off_P + j] < 0;
  if (!initial) {
    if (compute_cw(R, y)) return SETAE_ERR_SOLVER;
    double delta = y_delta(R, t, y);
    for (size_t j = 0; j < n; j++) {
      double gj = R->att[j] ? detach_fn(R, y, j, delta) : touch_fn(R, j, delta);
      g[j] = gj;
    }
    double *gd = R->t2;
    if (rinfo && yp && root_rates(R, y, yp, gd) != SETAE_OK) return SETAE_ERR_SOLVER;
    for (size_t j = 0; j < n; j++) {
      int hit = rinfo && (rinfo[j] > 0 || (g[j] > -BAND && (!yp || gd[j] > 0)));
      if (!hit) continue;
      if (R->att[j])
        detach(R, y, j);
      else if (isfinite(pb->f[j]))
        attach(R, y, j);
    }
    if (R->schap)
      for (size_t j = 0; j < n; j++)
        if (R->att[j] && rinfo && (rinfo[n + j] > 0 || y[R->off_P + j] <= 0))
          for (size_t i = 0; i < R->m; i++)
            if (y[R->off_P + j] >= -BAND * pb->P_s) y[R->off_v + i * n + j] = 0;
  }
  for (size_t round = 0;; round++) {
    if (round > 10 * n + 100) {
      snprintf(R->d->msg, sizeof R->d->msg,
               "the avalanche at t = %.17g did not settle after %zu rounds", t, round);
      return SETAE_ERR_SOLVER;
    }
    size_t ns = 0;
    for (size_t j = 0; j < n; j++) ns += R->att[j];
    if (R->has_d && !R->dpres && ns == 0) {
      double Qt = q_target(R, t);
      if (Qt > 0) {
        int st = dls_set_active(&R->ls, R->att);
        if (st == SETAE_OK) st = hist_product(R, y, R->CW);
        if (st != SETAE_OK) return st;
        /* CW holds C U: tips of free pillars (P = 0) */
        attach_nearest(R, y);
        continue;
      }
      for (size_t j = 0; j < n; j++) y[R->off_P + j] = 0;
      break;
    }
    int st = consistent(R, t, y);
    if (st != SETAE_OK) return st;
    double delta = y_delta(R, t, y);
    /* every pillar past its criterion switches; when the number of them fails to decrease
     * three times in a row (possible under force control, where delta0 moves with the set, and
     * on a layer, whose kernel is not an M-matrix), only the last one switches (Murty's rule,
     * finite for a positive definite C, as in the dense contact solver) */
    size_t viol = 0, last = n;
    for (size_t j = 0; j < n; j++) {
      int v = R->att[j] ? past_criterion(R, y, j, delta)
                        : isfinite(pb->f[j]) && touch_gap(R, j, delta) > R->tolw;
      /* a pillar that has switched back and forth at this instant is degenerate (P and its gap
       * both zero to round-off): it keeps its state (checked below) */
      if (v && R->nsw[j] >= 2) v = 0;
      if (v) {
        viol++;
        last = j;
      }
    }
    if (!viol) break;
    size_t only = dav_murty(viol, last, &best, &fails);
    for (size_t j = 0; j < n; j++) {
      if ((only != (size_t)-1 && j != only) || R->nsw[j] >= 2) continue;
      if (R->att[j]) {
        if (past_criterion(R, y, j, delta)) {
          detach(R, y, j);
          R->nsw[j]++;
        }
      } else if (isfinite(pb->f[j]) && touch_gap(R, j, delta) > R->tolw) {
        attach(R, y, j);
        R->nsw[j]++;
      }
    }
  }
  /* a held free pillar inside the punch beyond the tolerance is attached (left free, it would
   * never see its touch root again: issue 18); the forces are then solved once more */
  for (size_t pass = 0; pass < n; pass++) {
    double delta = y_delta(R, t, y);
    int any = 0;
    for (size_t j = 0; j < n; j++)
      if (!R->att[j] && R->nsw[j] >= 2 && isfinite(pb->f[j]) && touch_gap(R, j, delta) > R->tolw) {
        attach(R, y, j);
        R->nsw[j]++;
        any = 1;
      }
    if (!any) break;
    int st = consistent(R, t, y);
    if (st != SETAE_OK) return st;
  }
  { /* the held pillars must be degenerate indeed: within 1e-8 of both states */
    double delta = y_delta(R, t, y);
    for (size_t j = 0; j < n; j++) {
      if (R->nsw[j] < 2) continue;
      double P = y[R->off_P + j], gap = touch_gap(R, j, delta);
      int bad = R->att[j] ? past_criterion(R, y, j, delta) &&
                                !(fabs(P) <= 1e-8 * pb->P_s || pb->law != SETAE_ADHESION_NONE)
                          : isfinite(pb->f[j]) && gap > R->tolw;
      if (bad) {
        snprintf(R->d->msg, sizeof R->d->msg,
                 "the avalanche at t = %.17g cycles on pillar %zu (P = %.3g, gap %.3g)", t, j, P,
                 gap);
        return SETAE_ERR_SOLVER;
      }
    }
  }
  if (R->schap)
    for (size_t j = 0; j < n; j++) {
      if (R->att[j] && y[R->off_P + j] < 0 && !pre_neg[j])
        for (size_t i = 0; i < R->m; i++) y[R->off_v + i * n + j] = 0;
    }
  /* the event's count: net changes against the set before it */
  dav_net(n, R->switched, R->att, &ntouch, &ndet);
  size_t ns = 0;
  for (size_t j = 0; j < n; j++) ns += R->att[j];
  double Q = 0;
  for (size_t j = 0; j < n; j++) Q += y[R->off_P + j];
  size_t ns_before = R->ns_prev;
  dsum_reach(S, R->pb, R->att);
  dsum_event(S, t, ns, &R->ns_prev, ntouch, ndet, y_delta(R, t, y), Q);
  int sa = dres_avalanche(R->res, pb, t, y_delta(R, t, y), Q, R->att);
  if (sa != SETAE_OK) return sa;
  if (ns == 0 && ns_before > 0 && R->has_d && !R->dpres) {
    double Qt = q_target(R, t);
    if (Qt < 0) { /* the remaining pillars could not carry the tensile force: the jump */
      S->force_jump = 1;
      S->t_jump = t;
      S->Q_jump = Qt;
    }
  }
  return SETAE_OK;
}

/* The verification hook of the engine (tests): the consistent state after a resolve. */
static int state_hook(irun *R, double t, const double *y) {
  setae_discrete *d = R->d;
  if (!d->state_hook) return SETAE_OK;
  if (compute_cw(R, y)) return SETAE_ERR_SOLVER;
  for (size_t j = 0; j < R->n; j++) R->t1[j] = R->CW[j] / R->pb->E;
  dstate_view v = {t, y_delta(R, t, y), R->n, y + R->off_P, R->t1, R->att, R->tolP, R->tolw, R->pb};
  d->state_hook(d->state_hook_data, &v);
  return SETAE_OK;
}

/* IDA's messages: warnings are dropped, errors kept for the failure message. */
static void err_handler(int code, const char *module, const char *function, char *msg,
                        void *ud) {
  (void)module;
  (void)function;
  irun *R = ud;
  if (code == IDA_WARNING || !R) return;
  snprintf(R->ls.msg, sizeof R->ls.msg, "%s", msg);
}

/* ---- driver --------------------------------------------------------------------------------- */

static int ida_fail(irun *R, const char *what, int flag, double t) {
  const char *name = IDAGetReturnFlagName(flag);
  snprintf(R->d->msg, sizeof R->d->msg, "%s returned %s at t = %.17g%s%s", what,
           name ? name : "an unknown flag", t, R->ls.msg[0] ? ": " : "", R->ls.msg);
  free((void *)name);
  return SETAE_ERR_SOLVER;
}

static void collect_stats(irun *R) {
  if (!R->inited) return;
  long v;
  if (IDAGetNumSteps(R->ida, &v) == IDA_SUCCESS) R->steps += v;
  if (IDAGetNumResEvals(R->ida, &v) == IDA_SUCCESS) R->resevals += v;
  if (IDAGetNumNonlinSolvIters(R->ida, &v) == IDA_SUCCESS) R->nniters += v;
  if (IDAGetNumErrTestFails(R->ida, &v) == IDA_SUCCESS) R->netf += v;
  if (IDAGetNumNonlinSolvConvFails(R->ida, &v) == IDA_SUCCESS) R->nncf += v;
  if (IDAGetNumGEvals(R->ida, &v) == IDA_SUCCESS) R->rtevals += v;
}

/* The next breakpoint after t: a protocol knot, t_hold, or the end of the run. */
static double next_break(const irun *R, double t) {
  const dproblem *pb = R->pb;
  size_t nk = setae_protocol_nknots(pb->prot);
  const double *tk = setae_protocol_knot_times(pb->prot);
  double tb = pb->t_run_end;
  for (size_t k = 0; k < nk; k++)
    if (tk[k] > t) {
      tb = fmin(tb, tk[k]);
      break;
    }
  return tb;
}

static int restart(irun *R, double t) {
  double *y = N_VGetArrayPointer(R->y), *yp = N_VGetArrayPointer(R->yp);
  /* Schapery's t0_j: the first time an attached pillar turns tensile its memory integral starts
   * from 0 by itself (min(P, 0)^2 was 0 before), so no event is needed; a pillar that has been
   * tensile gets its reset root armed here, and the driver restarts when an unarmed one turns
   * compressive again (measured: 940 restarts and 11384 root evaluations against 149 events on
   * the N = 1e4 benchmark scene with a root for every first crossing) */
  if (R->schap)
    for (size_t j = 0; j < R->n; j++) {
      /* once armed, armed while attached: a pillar that was tensile, is compressive at another
       * pillar's event and turns tensile later must still restart its memory at that t0_j (the
       * arming used to be dropped at such a restart; the reduced engine found it) */
      R->tens_seen[j] = R->att[j] && (y[R->off_P + j] < 0 || R->neg_seen[j] || R->tens_seen[j]);
      R->neg_seen[j] = 0;
    }
  int st = derivatives(R, t, y, yp);
  if (st != SETAE_OK) return st;
  R->qroot = t >= R->pb->t_unload;
  int flag;
  if (!R->inited) {
    flag = IDAInit(R->ida, resfn, t, R->y, R->yp);
    if (flag == IDA_SUCCESS) flag = IDASVtolerances(R->ida, R->d->rtol, R->atol);
    if (flag == IDA_SUCCESS) flag = IDASetId(R->ida, R->id);
    if (flag == IDA_SUCCESS) flag = IDASetLinearSolver(R->ida, R->LS, NULL);
    if (flag == IDA_SUCCESS) flag = IDARootInit(R->ida, (int)R->nroots, rootfn);
    if (flag == IDA_SUCCESS) flag = IDASetMaxNumSteps(R->ida, 100000);
    if (flag == IDA_SUCCESS) flag = IDASetUserData(R->ida, R);
    if (flag == IDA_SUCCESS) flag = IDASetErrHandlerFn(R->ida, err_handler, R);
    if (flag == IDA_SUCCESS) {
      int *dir = setae_malloc(R->nroots * sizeof *dir);
      if (!dir) return SETAE_ERR_NOMEM;
      for (size_t q = 0; q < R->nroots; q++) dir[q] = 1;
      flag = IDASetRootDirection(R->ida, dir);
      free(dir);
    }
    if (flag != IDA_SUCCESS) return ida_fail(R, "IDA set-up", flag, t);
    R->inited = 1;
  } else {
    collect_stats(R);
    /* restart with the last step size rather than IDA's 1e-3 of the first output interval:
     * the error test shrinks it where the event changed the solution's slope; this halves the
     * steps per event (measured: 513 against 884 steps over 35 events, the events unchanged to
     * 1e-11 relative at rtol 1e-6) */
    double hl = 0;
    if (IDAGetLastStep(R->ida, &hl) == IDA_SUCCESS && hl > 0) R->h_last = hl;
    flag = IDAReInit(R->ida, t, R->y, R->yp);
    if (flag == IDA_SUCCESS && R->h_last > 0) flag = IDASetInitStep(R->ida, fmin(R->h_last, 1e-2 * R->pb->t_s));
    if (flag != IDA_SUCCESS) return ida_fail(R, "IDAReInit", flag, t);
    R->restarts++;
  }
  double tb = next_break(R, t);
  if (!isfinite(tb)) tb = t + 1e6 * (R->pb->t_s + R->pb->d_s / (R->pb->V > 0 ? R->pb->V : 1));
  flag = IDASetStopTime(R->ida, tb);
  if (flag != IDA_SUCCESS) return ida_fail(R, "IDASetStopTime", flag, t);
  return SETAE_OK;
}

static void free_run(irun *R) {
  if (R->ida) IDAFree(&R->ida);
  if (R->LS) SUNLinSolFree(R->LS);
  N_Vector *vs[] = {&R->y, &R->yp, &R->atol, &R->id, &R->ytmp};
  for (size_t k = 0; k < sizeof vs / sizeof vs[0]; k++)
    if (*vs[k]) N_VDestroy(*vs[k]);
  dls_free(&R->ls);
  free(R->rinfo);
  free(R->state);
  free(R->att);
  free(R->switched);
  free(R->pre_neg);
  free(R->nsw);
  free(R->tens_seen);
  free(R->neg_seen);
  free(R->W);
  free(R->CW);
  free(R->U);
  free(R->t1);
  free(R->t2);
  free(R->gv);
  if (R->ctx) SUNContext_Free(&R->ctx);
}

/* The force scale of the absolute tolerances: P_s, or the critical force P_c where that is
 * smaller (laws pc and schapery), so that the criterion's own quantities (P + P_c, and
 * P^2 + sum h v against P_c^2) are resolved to rtol down to the floor ATOL_FLOOR P_s (issue 18,
 * item 3: with atol = 1e-3 rtol P_s the memory v ~ P_c^2 = 1e-20 was below IDA's resolution and
 * the Schapery root fired on noise at every step: 2e5 steps, IDA_TOO_MUCH_WORK) */
static double crit_force_scale(const dproblem *pb) {
  /* the weakest pillar's P_c (issue 20: strengths differ; crit_min = P_c when uniform) */
  if ((pb->law == SETAE_ADHESION_PC || pb->law == SETAE_ADHESION_SCHAPERY) && pb->crit_min < pb->P_s)
    return pb->crit_min;
  return pb->P_s;
}

static int setup(irun *R, setae_discrete *d, const double *t_out, size_t n_out) {
  dproblem *pb = &d->pb;
  R->d = d;
  R->pb = pb;
  R->res = &d->res;
  R->t_out = t_out;
  R->n_out = n_out;
  size_t n = pb->n, m = pb->m;
  R->n = n;
  R->m = m;
  R->schap = pb->law == SETAE_ADHESION_SCHAPERY;
  R->has_d = pb->control == SETAE_CONTROL_FORCE;
  R->dpres = pb->control == SETAE_CONTROL_DISPLACEMENT;
  R->off_v = m * n;
  R->off_P = R->off_v + (R->schap ? m * n : 0);
  R->off_d = R->off_P + n;
  R->neq = R->off_d + (R->has_d ? 1 : 0);
  R->nroots = n + (R->schap ? n : 0) + 1;
  /* inner PCG tolerances (FFT path): the consistent states to 1e-4 rtol (at least 1e-12, at
   * most 1e-9), the Newton corrections and the derivatives y' (a predictor) to rtol/10 (at most
   * 1e-8): IDA's own tests are at rtol; measured on the N = 1e4 benchmark scene, the events
   * moved by < 1e-13 relative against 1e-12 everywhere */
  R->state_tol = fmax(1e-12, fmin(1e-9, 1e-4 * d->rtol));
  R->newton_tol = fmin(1e-8, 0.1 * d->rtol);
  R->tolP = TOL_STRICT * pb->P_s;
  R->tolw = TOL_STRICT * pb->d_s;
  if (SUNContext_Create(NULL, &R->ctx) != 0) return SETAE_ERR_NOMEM;
  if (dls_init(&R->ls, pb, R->ctx) != SETAE_OK) return SETAE_ERR_NOMEM;
  R->ls.pcg_tol = R->state_tol;
  sunindextype neq = (sunindextype)R->neq;
  R->y = setae_nvec_new(neq, R->ctx);
  R->yp = setae_nvec_new(neq, R->ctx);
  R->atol = setae_nvec_new(neq, R->ctx);
  R->id = setae_nvec_new(neq, R->ctx);
  R->ytmp = setae_nvec_new(neq, R->ctx);
  R->rinfo = setae_malloc(R->nroots * sizeof *R->rinfo);
  R->gv = setae_malloc(R->nroots * sizeof *R->gv);
  R->state = setae_calloc(n, 1);
  R->att = setae_calloc(n, 1);
  R->switched = setae_calloc(n, 1);
  R->pre_neg = setae_calloc(n, 1);
  R->nsw = setae_calloc(n, 1);
  R->tens_seen = setae_calloc(n, 1);
  R->neg_seen = setae_calloc(n, 1);
  R->W = setae_malloc(n * sizeof(double));
  R->CW = setae_malloc(n * sizeof(double));
  R->U = setae_malloc(n * sizeof(double));
  R->t1 = setae_malloc(n * sizeof(double));
  R->t2 = setae_malloc(n * sizeof(double));
  if (!R->y || !R->yp || !R->atol || !R->id || !R->ytmp || !R->rinfo || !R->gv || !R->state ||
      !R->att || !R->switched || !R->pre_neg || !R->nsw || !R->tens_seen || !R->neg_seen || !R->W || !R->CW || !R->U || !R->t1 || !R->t2)
    return SETAE_ERR_NOMEM;
  R->ida = IDACreate(R->ctx);
  R->LS = SUNLinSolNewEmpty(R->ctx);
  if (!R->ida || !R->LS) return SETAE_ERR_NOMEM;
  R->LS->content = R;
  R->LS->ops->gettype = ls_gettype;
  R->LS->ops->setup = ls_setup;
  R->LS->ops->solve = ls_solve;
  R->LS->ops->free = ls_free;
  double *at = N_VGetArrayPointer(R->atol), *id = N_VGetArrayPointer(R->id);
  double Pm = crit_force_scale(pb), aP = fmax(1e-3 * d->rtol * Pm, ATOL_FLOOR * pb->P_s);
  for (size_t q = 0; q < R->neq; q++) {
    at[q] = aP;
    id[q] = q < R->off_P ? 1.0 : 0.0;
  }
  if (R->schap)
    for (size_t q = R->off_v; q < R->off_P; q++) at[q] = aP * Pm;
  if (R->has_d) at[R->off_d] = 1e-3 * d->rtol * pb->d_s;
  N_VConst(0.0, R->y);
  N_VConst(0.0, R->yp);
  return SETAE_OK;
}

/* The state at 0+: the punch at delta0(0+) (or the force Q(0+)), all pillars free before. */
static int initial(irun *R) {
  dproblem *pb = R->pb;
  double *y = N_VGetArrayPointer(R->y);
  size_t n = R->n;
  R->piece = 0;
  double v0 = dproblem_value(pb, 0, 0), r0 = dproblem_rate(pb, 0);
  if (pb->control == SETAE_CONTROL_DISPLACEMENT) {
    for (size_t j = 0; j < n; j++) {
      double h = v0 - pb->f[j];
      if (h > TOL_STRICT * pb->d_s || (fabs(h) <= TOL_STRICT * pb->d_s && r0 > 0)) attach(R, y, j);
    }
  } else if (v0 > 0 || r0 > 0) {
    for (size_t j = 0; j < n; j++)
      if (pb->f[j] <= pb->f_min + TOL_STRICT * pb->d_s) attach(R, y, j);
  }
  memset(R->CW, 0, n * sizeof *R->CW);
  R->initial_phase = 1;
  int st = resolve(R, 0, y, NULL, NULL, 1);
  if (st == SETAE_OK) st = state_hook(R, 0, y);
  R->initial_phase = 0;
  if (st != SETAE_OK) return st;
  /* the initial contact is not an event of the summary: the pillars it leaves out were never
   * attached */
  setae_discrete_summary *S = &R->res->S;
  S->touch_events = S->detach_events = S->largest_avalanche = 0;
  S->t_inc = S->delta_inc = S->Q_inc = S->t_end = S->delta_end = NAN;
  for (size_t j = 0; j < n; j++)
    if (R->state[j] == SETAE_PILLAR_DETACHED) R->state[j] = SETAE_PILLAR_FREE;
  return SETAE_OK;
}

int dsolve_ida(setae_discrete *d, const double *t_out, size_t n_out) {
  irun R;
  memset(&R, 0, sizeof R);
  int st = setup(&R, d, t_out, n_out);
  if (st != SETAE_OK) {
    if (!d->msg[0]) snprintf(d->msg, sizeof d->msg, "out of memory for %zu pillars", d->pb.n);
    free_run(&R);
    return st;
  }
  dproblem *pb = R.pb;
  setae_discrete_summary *S = &R.res->S;
  double *y = N_VGetArrayPointer(R.y);
  double t = 0;
  st = initial(&R);
  if (st == SETAE_OK) st = restart(&R, t);
  if (st == SETAE_OK) st = emit_until(&R, 0, y, 0);
  double tout = fmin(next_break(&R, 0), R.pb->t_s);
  int need_first = 1;
  long steps_total = 0;
  while (st == SETAE_OK && !R.done) {
    if (t >= pb->t_run_end) break;
    double tret;
    if (need_first) tout = fmin(next_break(&R, t), t + pb->t_s);
    int flag = IDASolve(R.ida, tout, &tret, R.y, R.yp, IDA_ONE_STEP);
    need_first = 0;
    if (flag < 0) {
      st = ida_fail(&R, "IDASolve", flag, t);
      break;
    }
    if (++steps_total > d->max_steps) {
      st = ida_fail(&R, "IDASolve", IDA_TOO_MUCH_WORK, tret);
      break;
    }
    st = emit_until(&R, tret, y, 1);
    if (st != SETAE_OK) break;
    t = tret;
    {
      double dl, a, Q;
      size_t na;
      row_values(&R, t, y, &dl, &a, &Q, &na);
      dsum_q_candidate(S, pb, t, Q, dl);
    }
    int rearm = 0;
    if (R.schap)
      for (size_t j = 0; j < R.n; j++) {
        if (!R.att[j] || R.tens_seen[j]) continue;
        double Pj = y[R.off_P + j];
        if (Pj < 0) R.neg_seen[j] = 1;
        else if (R.neg_seen[j] && Pj > 0) rearm = 1;
      }
    if (flag == IDA_ROOT_RETURN) {
      if (IDAGetRootInfo(R.ida, R.rinfo) != IDA_SUCCESS) {
        st = ida_fail(&R, "IDAGetRootInfo", IDA_MEM_NULL, t);
        break;
      }
      int set_change = 0;
      for (size_t q = 0; q < R.n; q++) set_change |= R.rinfo[q] > 0;
      /* Schapery: a reset root is armed only for a pillar that has been tensile (see
       * root_values), and then it needs the restart that sets t0_j */
      if (R.schap)
        for (size_t j = 0; j < R.n; j++)
          if (R.rinfo[R.n + j] > 0) set_change = 1;
      if (!set_change) { /* a smooth minimum of Q (recorded above) */
        if (rearm) {
          st = restart(&R, t);
          need_first = 1;
        }
        continue;
      }
      st = emit_row(&R, t, y, 1);
      if (st == SETAE_OK) st = resolve(&R, t, y, N_VGetArrayPointer(R.yp), R.rinfo, 0);
      if (st == SETAE_OK) st = state_hook(&R, t, y);
      if (st == SETAE_OK) st = emit_row(&R, t, y, 1);
      if (st != SETAE_OK) break;
      size_t ns = R.ls.ns;
      if (S->force_jump || (ns == 0 && t >= pb->t_unload &&
                            (pb->shr || pb->control == SETAE_CONTROL_FORCE))) {
        if (ns == 0 && pb->shr) R.done = 1;
        if (S->force_jump) R.done = 1;
      }
      if (ns == 0 && R.has_d && !R.dpres && !R.done) {
        /* force control, contact lost at Q(t) = 0: wait for the force to rise again */
        R.done = 1; /* reloading after full detachment under force control: the run ends */
        R.ended_free = 1;
      }
      if (R.done) break;
      st = restart(&R, t);
      need_first = 1;
      rearm = 0;
    } else if (flag == IDA_TSTOP_RETURN) {
      if (t >= pb->t_run_end) break;
      if (fabs(t - pb->t_unload) <= 0) {
        double dl, a, Q;
        size_t na;
        row_values(&R, t, y, &dl, &a, &Q, &na);
        S->t_m = t;
        S->delta_m = dl;
        S->Q_m = Q;
      }
      R.piece = setae_protocol_segment(pb->prot, t);
      if (pb->control == SETAE_CONTROL_FORCE && pb->shr && t >= pb->t_hold && !R.dpres) {
        R.dpres = 1;
        R.d_hold = y[R.off_d];
      }
      st = emit_row(&R, t, y, 1);
      if (st == SETAE_OK) st = resolve(&R, t, y, NULL, NULL, 0);
      if (st == SETAE_OK) st = state_hook(&R, t, y);
      if (st != SETAE_OK) break;
      if (R.ls.ns == 0 && R.has_d && !R.dpres) {
        R.done = 1;
        R.ended_free = 1;
        break;
      }
      st = restart(&R, t);
      need_first = 1;
      rearm = 0;
    }
    if (rearm && st == SETAE_OK && !R.done) { /* arm the reset root of a pillar that has been
                                               * tensile and is compressive again */
      st = restart(&R, t);
      need_first = 1;
    }
  }
  if (st == SETAE_OK) {
    if (fabs(t - pb->t_unload) <= 0 && isnan(S->t_m)) {
      double dl, a, Q;
      size_t na;
      row_values(&R, t, y, &dl, &a, &Q, &na);
      S->t_m = t;
      S->delta_m = dl;
      S->Q_m = Q;
    }
    st = emit_row(&R, t, y, 1);
  }
  if (st == SETAE_OK) {
    collect_stats(&R);
    size_t ns = 0;
    for (size_t j = 0; j < R.n; j++) ns += R.att[j];
    S->detached = ns == 0;
    if (!S->detached) S->t_end = S->delta_end = NAN;
    S->t_last = t;
    S->steps = R.steps;
    S->residual_evals = R.resevals;
    S->nonlin_iters = R.nniters;
    S->err_test_fails = R.netf;
    S->nonlin_conv_fails = R.nncf;
    S->root_evals = R.rtevals;
    S->restarts = R.restarts;
    S->lin_solves = R.ls.solves;
    S->krylov_iters = R.ls.krylov_iters;
    S->products = R.ls.products;
    S->unknowns = R.neq;
  }
  free_run(&R);
  return st;
}
