/* reduced.c: the discrete engine's reduced integrator, exact between events (issue 19;
 * setae/discrete.h, displacement control).
 *
 * On an interval with the attached set S fixed, a free pillar's internal variables only decay,
 * u_iF(t) = u_iF(t_e) e^{-s/theta_i} (s = t - t_e), so the constraint of S,
 *     C_SS W_S = E (delta0(t) 1 - f_S) - C_SF W_F(t),
 * has the closed-form solution
 *     W_S(t) = E (delta0(t) z - y) - sum_i e^{-s/theta_i} q_i,
 *     C_SS z = 1_S,  C_SS y = f_S,  C_SS q_i = C_SF (h_i u_iF(t_e)),
 * for any delta0(t): n + 2 solves per set (the basis), none inside the interval. With the full
 * vectors Wz = [z; 0], Wy = [y; 0], Wq_i = [-q_i; h_i u_iF(t_e)],
 *     W(t) = E delta0(t) Wz - E Wy + sum_i e^{-s/theta_i} Wq_i
 * on every pillar, and the tips w = C W / E come from the n + 2 products C Wz, C Wy, C Wq_i. Each
 * attached pillar then obeys its own linear ODE, rho P_j = W_j(t) - sum_i h_i u_ij,
 * theta_i u_ij' = P_j - u_ij (and Schapery's theta_i v_ij' = min(P_j, 0)^2 - v_ij), integrated for
 * all pillars at once by CVODE (BDF) at O(N n) a right-hand side, with no product; its Newton
 * systems are block diagonal, the same diagonal-plus-rank-one m x m block per pillar, solved
 * exactly in closed form by a custom SUNDIALS linear solver (MATRIX_EMBEDDED). The root functions
 * of the IDA engine (touch, detachment by the law, Schapery's t0_j, dQ/dt after t_m) are O(N n)
 * from the same closed forms. At an event the avalanche rule re-solves the forces per round (one
 * solve each, engine.c's dav_* helpers), then the basis of the new set is built once. Protocol
 * knots need no solve: the basis holds for any delta0(t). */
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "discrete/engine_impl.h"
#include "setae/error.h"
#include "util/fault.h"

#define BAND 1e-10       /* root functions within this of zero at an event are simultaneous */
#define TOL_STRICT 1e-12 /* strict violation after a consistent solve, relative to the scale */

typedef struct {
  setae_discrete *d;
  dproblem *pb;
  dresults *res;
  dlinsys ls;
  SUNContext ctx;
  void *cv;
  N_Vector y, atol, ytmp;
  SUNLinearSolver LS;
  size_t n, m, off_v, neq, nroots;
  int schap;
  size_t piece;
  int qroot;
  int *rinfo;
  unsigned char *state, *att, *switched, *pre_neg, *nsw, *batt;
  /* the basis of the set batt, built at t_e */
  double t_e;
  int have_basis;
  double *Wz, *Wy, *Wq, *Zt, *Yt, *Gt, *u0;
  double *P, *W, *t1, *t2, *gv, *ex;
  size_t ns_prev;
  int done, initial_phase, inited, cold;
  long steps, rhsevals, nniters, netf, nncf, rtevals, restarts, set_changes, rounds;
  const double *t_out;
  size_t n_out, k_out, k_pil;
  double h_last;
} rrun;

/* ---- the closed forms ------------------------------------------------------------------------ */

static double delta_at(const rrun *R, double t) { return dproblem_value(R->pb, R->piece, t); }

/* e^{-s/theta_i} into R->ex. */
static void decays(rrun *R, double t) {
  double s = t - R->t_e;
  for (size_t i = 0; i < R->m; i++) R->ex[i] = exp(-s / R->pb->theta[i]);
}

/* W_j(t) from the basis (decays() called for t). */
static double w_of(const rrun *R, size_t j, double delta) {
  const dproblem *pb = R->pb;
  double w = pb->E * (delta * R->Wz[j] - R->Wy[j]);
  for (size_t i = 0; i < R->m; i++) w += R->ex[i] * R->Wq[i * R->n + j];
  return w;
}

/* The tip w_j(t) = (C W)_j / E from the basis. */
static double tip_of(const rrun *R, size_t j, double delta) {
  double w = delta * R->Zt[j] - R->Yt[j];
  for (size_t i = 0; i < R->m; i++) w += R->ex[i] * R->Gt[i * R->n + j] / R->pb->E;
  return w;
}

/* The forces P (0 off the set) from u and the basis at t. */
static void forces(rrun *R, double t, const double *y, double *P) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  decays(R, t);
  double delta = delta_at(R, t);
  for (size_t j = 0; j < n; j++) {
    if (!R->att[j]) {
      P[j] = 0;
      continue;
    }
    double w = w_of(R, j, delta);
    for (size_t i = 0; i < R->m; i++) w -= pb->h[i] * y[i * n + j];
    P[j] = w / pb->rho;
  }
}

/* ---- the local ODEs -------------------------------------------------------------------------- */

static int rhsfn(realtype t, N_Vector yy, N_Vector yd, void *ud) {
  rrun *R = ud;
  const dproblem *pb = R->pb;
  if (!isfinite(t) || setae_fault_fire(SETAE_FAULT_RESIDUAL)) return -1;
  const double *y = N_VGetArrayPointer(yy);
  double *dy = N_VGetArrayPointer(yd);
  size_t n = R->n;
  forces(R, t, y, R->P);
  for (size_t i = 0; i < R->m; i++) {
    double it = 1 / pb->theta[i];
    for (size_t k = 0; k < n; k++) dy[i * n + k] = (R->P[k] - y[i * n + k]) * it;
  }
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) {
      double it = 1 / pb->theta[i];
      for (size_t k = 0; k < n; k++) {
        size_t q = R->off_v + i * n + k;
        double pm = R->P[k] < 0 ? R->P[k] : 0;
        dy[q] = (pm * pm - y[q]) * it;
      }
    }
  for (size_t q = 0; q < R->neq; q++)
    if (!isfinite(dy[q])) return 1;
  return 0;
}

/* The Newton system (I - gamma J) x = b, per pillar: d_i x_i + a_i (h . x) = b_i on the u block of
 * an attached pillar (d_i = 1 + gamma/theta_i, a_i = gamma/(rho theta_i)), x_i = b_i/d_i on a free
 * one; Schapery's v block below it: d_i x_v,i - 2 gamma pm (h . x_u)/(rho theta_i) = b_v,i. */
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
static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector xv, N_Vector bv, realtype tol) {
  (void)A;
  (void)tol;
  rrun *R = S->content;
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  double gamma;
  N_Vector ycur;
  if (CVodeGetCurrentGamma(R->cv, &gamma) != CV_SUCCESS ||
      CVodeGetCurrentState(R->cv, &ycur) != CV_SUCCESS)
    return -1;
  const double *b = N_VGetArrayPointer(bv);
  double *x = N_VGetArrayPointer(xv);
  double num = 0, den = 1;
  for (size_t i = 0; i < m; i++) {
    double di = 1 + gamma / pb->theta[i], ai = gamma / (pb->rho * pb->theta[i]);
    den += pb->h[i] * ai / di;
  }
  if (R->schap) {
    double tc;
    if (CVodeGetCurrentTime(R->cv, &tc) != CV_SUCCESS) return -1;
    forces(R, tc, N_VGetArrayPointer(ycur), R->t2);
  }
  for (size_t k = 0; k < n; k++) {
    double sig = 0;
    if (R->att[k]) {
      num = 0;
      for (size_t i = 0; i < m; i++) num += pb->h[i] * b[i * n + k] / (1 + gamma / pb->theta[i]);
      sig = num / den;
    }
    for (size_t i = 0; i < m; i++) {
      double di = 1 + gamma / pb->theta[i], ai = gamma / (pb->rho * pb->theta[i]);
      x[i * n + k] = (b[i * n + k] - (R->att[k] ? ai * sig : 0)) / di;
    }
    if (R->schap)
      for (size_t i = 0; i < m; i++) {
        size_t o = R->off_v + i * n + k;
        double di = 1 + gamma / pb->theta[i];
        double pm = R->att[k] && R->t2[k] < 0 ? R->t2[k] : 0;
        x[o] = (b[o] + 2 * gamma * pm * sig / (pb->rho * pb->theta[i])) / di;
      }
  }
  for (size_t q = 0; q < R->neq; q++)
    if (!isfinite(x[q])) return 1;
  return 0;
}

/* ---- root functions -------------------------------------------------------------------------- */

static double detach_fn(const rrun *R, const double *y, size_t j, double P, double delta) {
  const dproblem *pb = R->pb;
  switch (pb->law) {
  case SETAE_ADHESION_NONE: return -P / pb->P_s;
  case SETAE_ADHESION_SLP: return -(delta - pb->f[j] + pb->dl_max) / pb->d_s;
  case SETAE_ADHESION_PC: return -(P + pb->P_c) / pb->P_s;
  case SETAE_ADHESION_SCHAPERY: {
    double pm = P < 0 ? P : 0, s = pb->rho * pm * pm;
    for (size_t i = 0; i < R->m; i++) s += pb->h[i] * y[R->off_v + i * R->n + j];
    return (s - pb->P_c * pb->P_c) / (pb->P_c * pb->P_c);
  }
  }
  return -1;
}

/* The touch function of a free pillar (decays() called for t). */
static double touch_fn(const rrun *R, size_t j, double delta) {
  const dproblem *pb = R->pb;
  if (!isfinite(pb->f[j])) return -1;
  return (delta - pb->f[j] - tip_of(R, j, delta)) / pb->d_s;
}

/* All root values (P from forces() for t). */
static void root_values(rrun *R, double t, const double *y, double *g) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  double delta = delta_at(R, t);
  for (size_t j = 0; j < n; j++)
    g[j] = R->att[j] ? detach_fn(R, y, j, R->P[j], delta) : touch_fn(R, j, delta);
  size_t o = n;
  if (R->schap) {
    for (size_t j = 0; j < n; j++) g[o + j] = R->att[j] ? -R->P[j] / pb->P_s : -1;
    o += n;
  }
  if (!R->qroot) {
    g[o] = -1;
    return;
  }
  /* dQ/dt = sum_S P_j', rho P_j' = W_j' - sum_i h_i (P_j - u_ij)/theta_i */
  double rate = dproblem_rate(pb, R->piece), dq = 0;
  size_t ns = 0;
  for (size_t j = 0; j < n; j++) {
    if (!R->att[j]) continue;
    ns++;
    double wd = pb->E * rate * R->Wz[j];
    for (size_t i = 0; i < m; i++)
      wd -= R->ex[i] * R->Wq[i * n + j] / pb->theta[i] +
            pb->h[i] * (R->P[j] - y[i * n + j]) / pb->theta[i];
    dq += wd / pb->rho;
  }
  g[o] = dq * pb->t_s / (pb->P_s * (double)(ns ? ns : 1));
}

static int rootfn(realtype t, N_Vector yy, realtype *gout, void *ud) {
  rrun *R = ud;
  if (!isfinite(t) || setae_fault_fire(SETAE_FAULT_ROOT)) return -1;
  const double *y = N_VGetArrayPointer(yy);
  forces(R, t, y, R->P);
  root_values(R, t, y, gout);
  for (size_t q = 0; q < R->nroots; q++)
    if (!isfinite(gout[q])) return -1;
  return 0;
}

/* ---- the basis and the consistent forces ----------------------------------------------------- */

/* The basis of the current set R->att at t from the state y (u at t; the free u exact). */
static int build_basis(rrun *R, double t, const double *y) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  dlinsys *ls = &R->ls;
  /* warm starts (PCG): z and y from the previous set's, q_i from the previous q_i decayed to t
   * (SETAE_DISCRETE_COLD_START in the environment: from 0, for the benchmark's comparison) */
  int warm = R->have_basis && !R->cold;
  if (warm) decays(R, t);
  int st = dls_set_active(ls, R->att);
  for (size_t j = 0; j < n && st == SETAE_OK; j++) R->t1[j] = R->att[j] ? 1.0 : 0.0;
  if (st == SETAE_OK) st = warm ? dls_solve_warm(ls, R->t1, R->Wz) : dls_solve(ls, R->t1, R->Wz);
  for (size_t j = 0; j < n && st == SETAE_OK; j++) R->t1[j] = R->att[j] ? pb->f[j] : 0.0;
  if (st == SETAE_OK) st = warm ? dls_solve_warm(ls, R->t1, R->Wy) : dls_solve(ls, R->t1, R->Wy);
  for (size_t i = 0; i < m && st == SETAE_OK; i++) {
    double *wq = R->Wq + i * n;
    for (size_t j = 0; j < n; j++) R->t1[j] = R->att[j] ? 0.0 : pb->h[i] * y[i * n + j];
    st = dls_product(ls, R->t1, R->t2);
    if (st != SETAE_OK) break;
    if (warm) {
      for (size_t j = 0; j < n; j++) wq[j] = R->batt[j] ? -wq[j] * R->ex[i] : 0.0;
      st = dls_solve_warm(ls, R->t2, wq);
    } else
      st = dls_solve(ls, R->t2, wq);
    if (st != SETAE_OK) break;
    for (size_t j = 0; j < n; j++) wq[j] = R->att[j] ? -wq[j] : R->t1[j];
  }
  if (st == SETAE_OK) st = dls_product(ls, R->Wz, R->Zt);
  if (st == SETAE_OK) st = dls_product(ls, R->Wy, R->Yt);
  for (size_t i = 0; i < m && st == SETAE_OK; i++)
    st = dls_product(ls, R->Wq + i * n, R->Gt + i * n);
  if (st != SETAE_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the basis of the %zu attached pillars at t = %.17g: %s",
             ls->ns, t, ls->msg[0] ? ls->msg : setae_strerror(st));
    return st;
  }
  memcpy(R->batt, R->att, n);
  memcpy(R->u0, y, m * n * sizeof *R->u0);
  R->t_e = t;
  R->have_basis = 1;
  R->set_changes++;
  return SETAE_OK;
}

static int same_set(const rrun *R) {
  return R->have_basis && !memcmp(R->batt, R->att, R->n);
}

/* The free pillars' u at t in closed form from the basis time (exact decay). */
static void free_decay(rrun *R, double t, double *y) {
  size_t n = R->n;
  if (!R->have_basis) return;
  decays(R, t);
  for (size_t i = 0; i < R->m; i++)
    for (size_t j = 0; j < n; j++)
      if (!R->batt[j]) y[i * n + j] = R->u0[i * n + j] * R->ex[i];
}

/* The forces P on the current set at t (and the tips of all pillars into R->W): from the basis
 * when the set is the basis set, else by one solve (an avalanche round). */
static int consistent(rrun *R, double t, const double *y) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  double delta = delta_at(R, t);
  if (same_set(R)) {
    forces(R, t, y, R->P);
    for (size_t j = 0; j < n; j++) R->W[j] = tip_of(R, j, delta);
    return SETAE_OK;
  }
  dlinsys *ls = &R->ls;
  R->rounds++;
  int st = dls_set_active(ls, R->att);
  /* W_F = sum h_i u_iF, then C [0; W_F] */
  for (size_t j = 0; j < n; j++) {
    double s = 0;
    if (!R->att[j])
      for (size_t i = 0; i < m; i++) s += pb->h[i] * y[i * n + j];
    R->t1[j] = s;
  }
  if (st == SETAE_OK) st = dls_product(ls, R->t1, R->t2);
  for (size_t j = 0; j < n; j++)
    R->t2[j] = R->att[j] ? pb->E * (delta - pb->f[j]) - R->t2[j] : 0;
  if (R->have_basis && !R->cold) { /* the guess: W of the basis at t */
    decays(R, t);
    for (size_t j = 0; j < n; j++) R->P[j] = w_of(R, j, delta);
    if (st == SETAE_OK) st = dls_solve_warm(ls, R->t2, R->P); /* W_S into P */
  } else if (st == SETAE_OK)
    st = dls_solve(ls, R->t2, R->P);
  if (st != SETAE_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the forces of the %zu attached pillars at t = %.17g: %s",
             ls->ns, t, ls->msg[0] ? ls->msg : setae_strerror(st));
    return st;
  }
  for (size_t j = 0; j < n; j++) {
    if (R->att[j]) R->t1[j] = R->P[j];
  }
  st = dls_product(ls, R->t1, R->W);
  if (st != SETAE_OK) return st;
  for (size_t j = 0; j < n; j++) {
    R->W[j] /= pb->E;
    if (!R->att[j]) {
      R->P[j] = 0;
      continue;
    }
    double w = R->P[j];
    for (size_t i = 0; i < m; i++) w -= pb->h[i] * y[i * n + j];
    R->P[j] = w / pb->rho;
    if (!isfinite(R->P[j])) {
      snprintf(R->d->msg, sizeof R->d->msg, "non-finite pillar force at t = %.17g", t);
      return SETAE_ERR_SOLVER;
    }
  }
  return SETAE_OK;
}

/* ---- output ---------------------------------------------------------------------------------- */

static void row_values(rrun *R, double t, const double *y, double *delta, double *a, double *Q,
                       size_t *natt) {
  forces(R, t, y, R->t1);
  double q = 0, amax = 0;
  size_t na = 0;
  for (size_t j = 0; j < R->n; j++) {
    q += R->t1[j];
    if (R->att[j]) {
      na++;
      if (R->pb->r[j] > amax) amax = R->pb->r[j];
    }
  }
  *Q = q;
  *a = amax;
  *natt = na;
  *delta = delta_at(R, t);
}

static int emit_row(rrun *R, double t, const double *y, int is_event) {
  if (is_event && !R->d->event_rows) return SETAE_OK;
  double delta, a, Q;
  size_t na;
  row_values(R, t, y, &delta, &a, &Q, &na);
  const dresults *rs = R->res;
  if (is_event && rs->nrows) { /* an event row that repeats the last row adds nothing */
    const setae_discrete_row *l = &rs->rows[rs->nrows - 1];
    if (l->t == t && l->Q == Q && l->n_attached == na) return SETAE_OK;
  }
  return dres_row(R->res, t, delta, a, Q, na, is_event);
}

static int emit_pillars(rrun *R, double t, const double *y) {
  forces(R, t, y, R->t1);
  double delta = delta_at(R, t);
  for (size_t j = 0; j < R->n; j++) R->t2[j] = tip_of(R, j, delta);
  return dres_pillars(R->res, R->pb, t, R->t1, R->t2, R->state);
}

/* Rows and snapshots at the requested times in (.., t1], from CVODE's interpolant (dense) or y. */
static int emit_until(rrun *R, double t1, const double *ynow, int dense) {
  setae_discrete *d = R->d;
  for (int pass = 0; pass < 2; pass++) {
    const double *tt = pass ? d->t_pil : R->t_out;
    size_t nt = pass ? d->n_pil : R->n_out, *k = pass ? &R->k_pil : &R->k_out;
    while (*k < nt && tt[*k] <= t1) {
      const double *yv = ynow;
      if (dense && tt[*k] < t1) {
        if (CVodeGetDky(R->cv, tt[*k], 0, R->ytmp) != CV_SUCCESS) return SETAE_ERR_SOLVER;
        yv = N_VGetArrayPointer(R->ytmp);
      }
      int st = pass ? emit_pillars(R, tt[*k], yv) : emit_row(R, tt[*k], yv, 0);
      if (st != SETAE_OK) return st;
      ++*k;
    }
  }
  return SETAE_OK;
}

/* ---- events ---------------------------------------------------------------------------------- */

static int past_criterion(const rrun *R, const double *y, size_t j, double delta) {
  const dproblem *pb = R->pb;
  double P = R->P[j];
  if (R->initial_phase) return P < -TOL_STRICT * pb->P_s;
  switch (pb->law) {
  case SETAE_ADHESION_NONE: return P < -TOL_STRICT * pb->P_s;
  case SETAE_ADHESION_SLP: return delta - pb->f[j] < -pb->dl_max - TOL_STRICT * pb->d_s;
  case SETAE_ADHESION_PC: return P < -pb->P_c - TOL_STRICT * pb->P_s;
  case SETAE_ADHESION_SCHAPERY: return detach_fn(R, y, j, P, delta) > TOL_STRICT;
  }
  return 0;
}

static void attach(rrun *R, double *y, size_t j) {
  R->att[j] = 1;
  R->state[j] = SETAE_PILLAR_ATTACHED;
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) y[R->off_v + i * R->n + j] = 0;
}
static void detach(rrun *R, double *y, size_t j) {
  R->att[j] = 0;
  R->state[j] = SETAE_PILLAR_DETACHED;
  R->P[j] = 0;
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) y[R->off_v + i * R->n + j] = 0;
}

static int touch_violated(const rrun *R, size_t j, double delta) {
  const dproblem *pb = R->pb;
  return isfinite(pb->f[j]) && delta - pb->f[j] - R->W[j] > TOL_STRICT * pb->d_s;
}

/* Resolves the set at t (the rule of the IDA engine): round 0 switches the pillars flagged
 * (rinfo, may be NULL) or within BAND of their root, then every pillar past its criterion, until
 * none is; then the basis of the new set. Counts the event. */
static int resolve(rrun *R, double t, double *y, const int *rinfo, int initial) {
  dproblem *pb = R->pb;
  setae_discrete_summary *S = &R->res->S;
  size_t n = R->n, ntouch, ndet, best = (size_t)-1, fails = 0;
  double delta = delta_at(R, t);
  memcpy(R->switched, R->att, n);
  memset(R->nsw, 0, n);
  free_decay(R, t, y);
  if (R->have_basis) forces(R, t, y, R->P);
  else memset(R->P, 0, n * sizeof *R->P);
  for (size_t j = 0; j < n; j++) R->pre_neg[j] = R->P[j] < 0;
  if (!initial) {
    decays(R, t);
    double *g = R->gv;
    for (size_t j = 0; j < n; j++)
      g[j] = R->att[j] ? detach_fn(R, y, j, R->P[j], delta) : touch_fn(R, j, delta);
    if (R->schap)
      for (size_t j = 0; j < n; j++)
        if (R->att[j] && rinfo && (rinfo[n + j] > 0 || R->P[j] <= 0) &&
            R->P[j] >= -BAND * pb->P_s)
          for (size_t i = 0; i < R->m; i++) y[R->off_v + i * n + j] = 0;
    for (size_t j = 0; j < n; j++) {
      if (!(rinfo && (rinfo[j] > 0 || g[j] > -BAND))) continue;
      if (R->att[j]) detach(R, y, j);
      else if (isfinite(pb->f[j])) attach(R, y, j);
    }
  }
  for (size_t round = 0;; round++) {
    if (round > 10 * n + 100) {
      snprintf(R->d->msg, sizeof R->d->msg,
               "the avalanche at t = %.17g did not settle after %zu rounds", t, round);
      return SETAE_ERR_SOLVER;
    }
    int st = consistent(R, t, y);
    if (st != SETAE_OK) return st;
    size_t viol = 0, last = n;
    for (size_t j = 0; j < n; j++) {
      int v = R->att[j] ? past_criterion(R, y, j, delta) : touch_violated(R, j, delta);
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
      } else if (touch_violated(R, j, delta)) {
        attach(R, y, j);
        R->nsw[j]++;
      }
    }
  }
  for (size_t j = 0; j < n; j++) { /* held pillars must be degenerate indeed */
    if (R->nsw[j] < 2) continue;
    double P = R->P[j], gap = delta - pb->f[j] - R->W[j];
    int bad = R->att[j] ? past_criterion(R, y, j, delta) &&
                              !(fabs(P) <= 1e-8 * pb->P_s || pb->law != SETAE_ADHESION_NONE)
                        : gap > 1e-8 * pb->d_s;
    if (bad) {
      snprintf(R->d->msg, sizeof R->d->msg,
               "the avalanche at t = %.17g cycles on pillar %zu (P = %.3g, gap %.3g)", t, j, P,
               gap);
      return SETAE_ERR_SOLVER;
    }
  }
  if (R->schap)
    for (size_t j = 0; j < n; j++)
      if (R->att[j] && R->P[j] < 0 && !R->pre_neg[j])
        for (size_t i = 0; i < R->m; i++) y[R->off_v + i * n + j] = 0;
  if (!same_set(R)) {
    int st = build_basis(R, t, y);
    if (st != SETAE_OK) return st;
  }
  dav_net(n, R->switched, R->att, &ntouch, &ndet);
  size_t ns = 0;
  double Q = 0;
  for (size_t j = 0; j < n; j++) {
    ns += R->att[j];
    Q += R->P[j];
  }
  dsum_reach(S, pb, R->att);
  dsum_event(S, t, ns, &R->ns_prev, ntouch, ndet, delta, Q);
  return SETAE_OK;
}

/* ---- driver ---------------------------------------------------------------------------------- */

static void err_handler(int code, const char *module, const char *function, char *msg,
                        void *ud) {
  (void)module;
  (void)function;
  rrun *R = ud;
  if (code == CV_WARNING || !R) return;
  snprintf(R->ls.msg, sizeof R->ls.msg, "%s", msg);
}

static int cv_fail(rrun *R, const char *what, int flag, double t) {
  char *name = CVodeGetReturnFlagName(flag);
  snprintf(R->d->msg, sizeof R->d->msg, "%s returned %s at t = %.17g%s%s", what,
           name ? name : "an unknown flag", t, R->ls.msg[0] ? ": " : "", R->ls.msg);
  free(name);
  return SETAE_ERR_SOLVER;
}

static void collect_stats(rrun *R) {
  if (!R->inited) return;
  long v;
  if (CVodeGetNumSteps(R->cv, &v) == CV_SUCCESS) R->steps += v;
  if (CVodeGetNumRhsEvals(R->cv, &v) == CV_SUCCESS) R->rhsevals += v;
  if (CVodeGetNumNonlinSolvIters(R->cv, &v) == CV_SUCCESS) R->nniters += v;
  if (CVodeGetNumErrTestFails(R->cv, &v) == CV_SUCCESS) R->netf += v;
  if (CVodeGetNumNonlinSolvConvFails(R->cv, &v) == CV_SUCCESS) R->nncf += v;
  if (CVodeGetNumGEvals(R->cv, &v) == CV_SUCCESS) R->rtevals += v;
}

static double next_break(const rrun *R, double t) {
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

static int restart(rrun *R, double t, int jump) {
  R->qroot = t >= R->pb->t_unload;
  int flag;
  if (!R->inited) {
    flag = CVodeInit(R->cv, rhsfn, t, R->y);
    if (flag == CV_SUCCESS) flag = CVodeSVtolerances(R->cv, 0.1 * R->d->rtol, R->atol);
    if (flag == CV_SUCCESS) flag = CVodeSetLinearSolver(R->cv, R->LS, NULL);
    if (flag == CV_SUCCESS) flag = CVodeRootInit(R->cv, (int)R->nroots, rootfn);
    if (flag == CV_SUCCESS) flag = CVodeSetMaxNumSteps(R->cv, 100000);
    if (flag == CV_SUCCESS) flag = CVodeSetUserData(R->cv, R);
    if (flag == CV_SUCCESS) flag = CVodeSetErrHandlerFn(R->cv, err_handler, R);
    if (flag == CV_SUCCESS) {
      int *dir = setae_malloc(R->nroots * sizeof *dir);
      if (!dir) return SETAE_ERR_NOMEM;
      for (size_t q = 0; q < R->nroots; q++) dir[q] = 1;
      flag = CVodeSetRootDirection(R->cv, dir);
      free(dir);
    }
    if (flag != CV_SUCCESS) return cv_fail(R, "CVODE set-up", flag, t);
    R->inited = 1;
  } else {
    collect_stats(R);
    /* after a set change the forces jump and excite the fastest relaxation term: CVODE's own
     * first-step estimate (from y') then, not the last step (which failed its error test 7 times
     * over at an event of the 8-term series, CV_ERR_FAILURE), and so at a knot, where the rate
     * of delta0 jumps; the last step where only a Schapery memory restarted */
    double hl = 0;
    if (CVodeGetLastStep(R->cv, &hl) == CV_SUCCESS && hl > 0) R->h_last = hl;
    flag = CVodeReInit(R->cv, t, R->y);
    if (flag == CV_SUCCESS)
      flag = CVodeSetInitStep(R->cv, !jump && R->h_last > 0 ? R->h_last : 0.0);
    if (flag != CV_SUCCESS) return cv_fail(R, "CVodeReInit", flag, t);
    R->restarts++;
  }
  double tb = next_break(R, t);
  tb = fmin(tb, t + 1e6 * (R->pb->t_s + R->pb->d_s / (R->pb->V > 0 ? R->pb->V : 1)));
  flag = CVodeSetStopTime(R->cv, tb);
  if (flag != CV_SUCCESS) return cv_fail(R, "CVodeSetStopTime", flag, t);
  return SETAE_OK;
}

static void free_run(rrun *R) {
  if (R->cv) CVodeFree(&R->cv);
  if (R->LS) SUNLinSolFree(R->LS);
  N_Vector *vs[] = {&R->y, &R->atol, &R->ytmp};
  for (size_t k = 0; k < sizeof vs / sizeof vs[0]; k++)
    if (*vs[k]) N_VDestroy(*vs[k]);
  dls_free(&R->ls);
  void *ps[] = {R->rinfo, R->state, R->att, R->switched, R->pre_neg, R->nsw, R->batt,
                R->Wz, R->Wy, R->Wq, R->Zt, R->Yt, R->Gt, R->u0, R->P, R->W, R->t1,
                R->t2, R->gv, R->ex};
  for (size_t k = 0; k < sizeof ps / sizeof ps[0]; k++) free(ps[k]);
  if (R->ctx) SUNContext_Free(&R->ctx);
}

static int setup(rrun *R, setae_discrete *d, const double *t_out, size_t n_out) {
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
  R->off_v = m * n;
  R->neq = m * n * (R->schap ? 2 : 1);
  R->nroots = n + (R->schap ? n : 0) + 1;
  if (SUNContext_Create(NULL, &R->ctx) != 0) return SETAE_ERR_NOMEM;
  if (dls_init(&R->ls, pb, R->ctx) != SETAE_OK) return SETAE_ERR_NOMEM;
  /* the basis holds for a whole interval: its solves are tight */
  R->ls.pcg_tol = fmax(1e-13, fmin(1e-10, 1e-2 * d->rtol));
  R->cold = getenv("SETAE_DISCRETE_COLD_START") != NULL;
  sunindextype neq = (sunindextype)(R->neq ? R->neq : 1);
  R->y = N_VNew_Serial(neq, R->ctx);
  R->atol = N_VNew_Serial(neq, R->ctx);
  R->ytmp = N_VNew_Serial(neq, R->ctx);
  R->rinfo = setae_malloc(R->nroots * sizeof *R->rinfo);
  R->gv = setae_malloc(R->nroots * sizeof *R->gv);
  R->state = setae_calloc(n, 1);
  R->att = setae_calloc(n, 1);
  R->switched = setae_calloc(n, 1);
  R->pre_neg = setae_calloc(n, 1);
  R->nsw = setae_calloc(n, 1);
  R->batt = setae_calloc(n, 1);
  size_t mm = m ? m : 1;
  R->Wz = setae_calloc(n, sizeof(double));
  R->Wy = setae_calloc(n, sizeof(double));
  R->Wq = setae_calloc(mm * n, sizeof(double));
  R->Zt = setae_calloc(n, sizeof(double));
  R->Yt = setae_calloc(n, sizeof(double));
  R->Gt = setae_calloc(mm * n, sizeof(double));
  R->u0 = setae_calloc(mm * n, sizeof(double));
  R->P = setae_calloc(n, sizeof(double));
  R->W = setae_calloc(n, sizeof(double));
  R->t1 = setae_calloc(n, sizeof(double));
  R->t2 = setae_calloc(n, sizeof(double));
  R->ex = setae_calloc(mm, sizeof(double));
  if (!R->y || !R->atol || !R->ytmp || !R->rinfo || !R->gv || !R->state || !R->att ||
      !R->switched || !R->pre_neg || !R->nsw || !R->batt || !R->Wz || !R->Wy || !R->Wq ||
      !R->Zt || !R->Yt || !R->Gt || !R->u0 || !R->P || !R->W || !R->t1 || !R->t2 || !R->ex)
    return SETAE_ERR_NOMEM;
  R->cv = CVodeCreate(CV_BDF, R->ctx);
  R->LS = SUNLinSolNewEmpty(R->ctx);
  if (!R->cv || !R->LS) return SETAE_ERR_NOMEM;
  R->LS->content = R;
  R->LS->ops->gettype = ls_gettype;
  R->LS->ops->setup = ls_setup;
  R->LS->ops->solve = ls_solve;
  R->LS->ops->free = ls_free;
  double *at = N_VGetArrayPointer(R->atol);
  double aP = 1e-4 * d->rtol * pb->P_s;
  for (size_t q = 0; q < (size_t)neq; q++) at[q] = q < R->off_v ? aP : aP * pb->P_s;
  N_VConst(0.0, R->y);
  return SETAE_OK;
}

static int initial(rrun *R) {
  dproblem *pb = R->pb;
  double *y = N_VGetArrayPointer(R->y);
  size_t n = R->n;
  R->piece = 0;
  double v0 = dproblem_value(pb, 0, 0), r0 = dproblem_rate(pb, 0);
  for (size_t j = 0; j < n; j++) {
    double h = v0 - pb->f[j];
    if (h > TOL_STRICT * pb->d_s || (fabs(h) <= TOL_STRICT * pb->d_s && r0 > 0)) attach(R, y, j);
  }
  R->initial_phase = 1;
  int st = resolve(R, 0, y, NULL, 1);
  R->initial_phase = 0;
  if (st != SETAE_OK) return st;
  if (!R->have_basis) { /* no pillar at 0+: the empty set's basis (no solve) */
    st = build_basis(R, 0, y);
    if (st != SETAE_OK) return st;
  }
  setae_discrete_summary *S = &R->res->S;
  S->touch_events = S->detach_events = S->largest_avalanche = 0;
  S->t_inc = S->delta_inc = S->Q_inc = S->t_end = S->delta_end = NAN;
  for (size_t j = 0; j < n; j++)
    if (R->state[j] == SETAE_PILLAR_DETACHED) R->state[j] = SETAE_PILLAR_FREE;
  return SETAE_OK;
}

static void mark_end_of_loading(rrun *R, double t, const double *y) {
  setae_discrete_summary *S = &R->res->S;
  double dl, a, Q;
  size_t na;
  row_values(R, t, y, &dl, &a, &Q, &na);
  S->t_m = t;
  S->delta_m = dl;
  S->Q_m = Q;
}

int dsolve_reduced(setae_discrete *d, const double *t_out, size_t n_out) {
  rrun R;
  memset(&R, 0, sizeof R);
  if (d->pb.control != SETAE_CONTROL_DISPLACEMENT) {
    snprintf(d->msg, sizeof d->msg,
             "the reduced engine runs displacement control only (use --method ida)");
    return SETAE_ERR_UNSUPPORTED;
  }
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
  if (st == SETAE_OK) st = restart(&R, t, 1);
  if (st == SETAE_OK) st = emit_until(&R, 0, y, 0);
  long steps_total = 0;
  while (st == SETAE_OK && !R.done) {
    if (t >= pb->t_run_end) break;
    double tret, tout = next_break(&R, t);
    tout = fmin(tout, t + 1e6 * (pb->t_s + pb->d_s / (pb->V > 0 ? pb->V : 1)));
    int flag = CVode(R.cv, tout, R.y, &tret, CV_ONE_STEP);
    if (flag < 0) {
      st = cv_fail(&R, "CVode", flag, t);
      break;
    }
    if (++steps_total > d->max_steps) {
      st = cv_fail(&R, "CVode", CV_TOO_MUCH_WORK, tret);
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
    if (flag == CV_ROOT_RETURN) {
      if (CVodeGetRootInfo(R.cv, R.rinfo) != CV_SUCCESS) {
        st = cv_fail(&R, "CVodeGetRootInfo", CV_MEM_NULL, t);
        break;
      }
      int set_change = 0, reset = 0;
      for (size_t q = 0; q < R.n; q++) set_change |= R.rinfo[q] > 0;
      if (R.schap) /* t0_j: a pillar turning tensile again restarts its memory from 0 */
        for (size_t j = 0; j < R.n; j++)
          if (R.rinfo[R.n + j] > 0)
            for (size_t i = 0; i < R.m; i++) reset |= y[R.off_v + i * R.n + j] != 0;
      if (!set_change) {
        if (reset) {
          for (size_t j = 0; j < R.n; j++)
            if (R.rinfo[R.n + j] > 0)
              for (size_t i = 0; i < R.m; i++) y[R.off_v + i * R.n + j] = 0;
          st = restart(&R, t, 0);
        }
        continue;
      }
      st = emit_row(&R, t, y, 1);
      if (st == SETAE_OK) st = resolve(&R, t, y, R.rinfo, 0);
      if (st == SETAE_OK) st = emit_row(&R, t, y, 1);
      if (st != SETAE_OK) break;
      if (R.ls.ns == 0 && t >= pb->t_unload && pb->shr) R.done = 1;
      if (R.done) break;
      st = restart(&R, t, 1);
    } else if (flag == CV_TSTOP_RETURN) {
      if (t >= pb->t_run_end) break;
      if (fabs(t - pb->t_unload) <= 0) mark_end_of_loading(&R, t, y);
      st = emit_row(&R, t, y, 1);
      R.piece = setae_protocol_segment(pb->prot, t);
      if (st == SETAE_OK) st = resolve(&R, t, y, NULL, 0);
      if (st != SETAE_OK) break;
      st = restart(&R, t, 1);
    }
  }
  if (st == SETAE_OK) {
    if (fabs(t - pb->t_unload) <= 0 && isnan(S->t_m)) mark_end_of_loading(&R, t, y);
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
    S->residual_evals = R.rhsevals;
    S->nonlin_iters = R.nniters;
    S->err_test_fails = R.netf;
    S->nonlin_conv_fails = R.nncf;
    S->root_evals = R.rtevals;
    S->restarts = R.restarts;
    S->lin_solves = R.ls.solves;
    S->krylov_iters = R.ls.krylov_iters;
    S->products = R.ls.products;
    S->unknowns = R.neq;
    S->set_changes = R.set_changes;
    S->avalanche_rounds = R.rounds;
  }
  free_run(&R);
  return st;
}
