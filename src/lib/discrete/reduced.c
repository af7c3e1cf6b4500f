/* reduced.c: the discrete engine's reduced integrator, exact between events (issue 19;
 * setae/discrete.h, displacement and force control).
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
 * on every pillar, and the tips w = C W / E come from the n + 2 products C Wz, C Wy, C Wq_i.
 *
 * Each attached pillar then obeys the same linear ODE u' = A u + b W_j(t),
 * A = -Theta^{-1} (I + 1 h^T / rho), b = Theta^{-1} 1 / rho, with a forcing that is, between two
 * knots, alpha_j + beta_j s + sum_i c_ij e^{-s/theta_i}. A is similar to a symmetric matrix
 * (D^{1/2} (H^{-1} + 1 1^T / rho) D^{1/2}, D = H Theta^{-1}; GSL's symmetric eigensolver, once a
 * run), so u_j(t + s) = Phi(s) u_j(t) + K(s) [alpha_j, beta_j, c_j] exactly, with one m x m Phi and
 * one m x (m + 2) K per time offset (O(m^3)) shared by every pillar, at O(m^2) a pillar. Free
 * pillars decay exactly. Schapery's memory theta_i v_ij' = min(P_j, 0)^2 - v_ij is the only part
 * not in closed form: product integration over each sub-step (the kernel e^{-(s1-s)/theta_i}
 * exact, through incomplete gamma functions; min(P_j, 0)^2 interpolated at 5 Gauss-Legendre
 * nodes; a sign change of P_j inside located by Brent and the tensile part integrated alone).
 *
 * Events: the root functions of the IDA engine (touch, detachment by the law, Schapery's t0_j,
 * dQ/dt after t_m), O(N m) from the same closed forms, are sampled at the ends and the middle of
 * each step; the step is accepted when no function could cross zero unseen (its deviation from
 * the chord at the middle below half its smallest sampled magnitude, plus 100 rtol), and halved
 * otherwise; a rising sign change is then located by GSL's Brent solver to round-off on that
 * pillar's closed form alone. At an event the avalanche rule re-solves the forces per round (one
 * solve each, engine.c's dav_* helpers), then the basis of the new set is built once. Protocol
 * knots need no solve: the basis holds for any delta0(t).
 *
 * Force control: summed over S, rho Q = E (delta0 Zs - Ys) + sum_i e^{-s/theta_i} Qq_i -
 * sum_i h_i U_i with U_i = sum_S u_ij, theta_i U_i' = Q - U_i; Q linear on a piece, so U_i and
 * delta0 are closed forms from an anchor (expand(): delta0 = a + b s + sum_i c_i e^{-s/theta_i}),
 * and the pillars see the same kind of forcing. An avalanche round solves delta0 from sum_S P = Q
 * (two solves: C_SS^{-1} 1_S too); the empty set ends the run (the pull-off jump when Q < 0); a
 * force step-hold-retract retracts under displacement control from t_hold (dpres). */
#include <float.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sundials/sundials_context.h>

#include "discrete/engine_impl.h"
#include "discrete/events.h"
#include "discrete/integrators.h"
#include "setae/error.h"
#include "util/fault.h"

#define BAND 1e-10       /* root functions within this of zero at an event are simultaneous */
#define TOL_STRICT 1e-12 /* strict violation after a consistent solve, relative to the scale */
#define NQ 5             /* Gauss-Legendre nodes of the memory's product integration */

typedef struct {
  double te;
  size_t q;
} rcand;

typedef struct {
  setae_discrete *d;
  dproblem *pb;
  dresults *res;
  dlinsys ls;
  SUNContext ctx;
  size_t n, m, off_v, neq, nroots, npr;
  int schap;
  size_t piece;
  int qroot;
  double qnoise; /* the rounding error of the dQ/dt root's last value (root_values) */
  int *rinfo;
  unsigned char *state, *att, *switched, *pre_neg, *nsw, *batt;
  /* the basis of the set batt, built at t_e */
  double t_e;
  int have_basis;
  double *Wz, *Wy, *Wq, *Zt, *Yt, *Gt, *u0;
  double *P, *W, *t1, *t2, *gv, *ex;
  size_t ns_prev;
  int done, initial_phase, cold, need_mem, have_wr;
  double *Wr;               /* the last avalanche round's W_S, on the set wr_att */
  rcand *cand;              /* the root search's candidates */
  unsigned char *wr_att;
  long steps, rejected, advances, rtevals, events, set_changes, rounds;
  const double *t_out;
  size_t n_out, k_out, k_pil;
  /* the closed form: A = V diag(lam) Vi, bb = Vi b */
  double *lam, *V, *Vi, *bb;
  double *pr;               /* propagators: [Phi (m m) | K (m (m + 2))] at the end and NQ nodes */
  double *prs;              /* one more, for a single pillar's trial times */
  double qx[NQ], qb[NQ][NQ]; /* nodes on [0, 1]; l_k(1 - eta) = sum_p qb[k][p] eta^p */
  double *qw, *qw2;         /* product-integration weights, m x NQ (the step's, a piece's) */
  double *y, *ym, *y1, *ys, *g0, *gm, *g1, *coef;
  double h;
  size_t bj;                /* Brent: the function's index */
  double bt, *by;           /* Brent: from time bt, state by */
  /* force control (fc: Q(t) prescribed; dpres: the retraction of a force-controlled
   * step-hold-retract, delta0 = d_hold - V (t - t_hold)): the basis sums Zs = sum_S z_j,
   * Ys = sum_S y_j, Qq_i = sum_S Wq_ij, and the anchor tA, UA_i = sum_S u_ij(tA) of delta0's
   * closed form; dcur is delta0 of the last consistent state; Zr the round's C_SS^{-1} 1_S */
  int fc, dpres;
  double d_hold, Zs, Ys, tA, dcur;
  double *Qq, *UA, *Zr;
  double xa, xb, *xc;       /* delta0(ta + s) = xa + xb s + sum_i xc_i e^{-s/theta_i} (expand) */
} rrun;

/* ---- the closed forms ------------------------------------------------------------------------ */

/* expm1(x)/x and (expm1(x) - x)/x^2, accurate at small |x| */
static double phi1(double x) { return x == 0 ? 1 : expm1(x) / x; }
static double phi2(double x) {
  if (fabs(x) > 0.1) return (expm1(x) - x) / (x * x);
  double s = 0, term = 0.5; /* sum x^p / (p + 2)! */
  for (int p = 0; p < 14; p++) {
    s += term;
    term *= x / (p + 3);
  }
  return s;
}

/* Force control on a fixed set S: summing rho P_j = W_j - sum_i h_i u_ij over S,
 *     rho Q(t) = E (delta0 Zs - Ys) + sum_i e^{-(t - t_e)/theta_i} Qq_i - sum_i h_i U_i(t),
 * with U_i = sum_S u_ij, theta_i U_i' = Q(t) - U_i. Q is linear on a protocol piece, so U_i has
 * a closed form from the anchor tA, and delta0 is explicit:
 *     E Zs delta0(ta + s) = rho Q(ta + s) + sum_i h_i U_i(ta + s) - sum_i e_i Qq_i + E Ys
 *                         = E Zs (xa + xb s + sum_i xc_i e^{-s/theta_i}).
 * (Zs > 0 on a nonempty set: C_SS is positive definite.) The expansion at ta into R->xa, xb, xc;
 * under displacement control xa = delta0(ta), xb its rate, xc = 0. */
static void expand(const rrun *R, double ta, double *xa, double *xb, double *xc) {
  const dproblem *pb = R->pb;
  size_t m = R->m;
  if (!R->fc) {
    double r = R->dpres ? -pb->V : dproblem_rate(pb, R->piece);
    *xa = R->dpres ? R->d_hold - pb->V * (ta - pb->t_hold) : dproblem_value(pb, R->piece, ta);
    *xb = r;
    for (size_t i = 0; i < m; i++) xc[i] = 0;
    return;
  }
  double r = dproblem_rate(pb, R->piece), QA = dproblem_value(pb, R->piece, R->tA);
  double Qa = dproblem_value(pb, R->piece, ta), EZ = pb->E * R->Zs;
  double a = pb->rho * Qa + pb->E * R->Ys, b = pb->rho * r;
  for (size_t i = 0; i < m; i++) {
    double th = pb->theta[i], x = (ta - R->tA) / th, eA = exp(-x);
    /* U_i(ta) from the anchor: the decay of UA_i plus the response to QA + r (t - tA) */
    double U = R->UA[i] * eA - QA * expm1(-x) + r * th * x * x * phi2(-x);
    double ee = exp(-(ta - R->t_e) / th);
    a += pb->h[i] * (Qa - r * th);
    b += pb->h[i] * r;
    xc[i] = (pb->h[i] * (U - Qa + r * th) - ee * R->Qq[i]) / EZ;
  }
  *xa = a / EZ;
  *xb = b / EZ;
}

/* delta0 at t (force control: of the basis set, from its anchor; NaN on the empty set) */
static double delta_at(const rrun *R, double t) {
  if (R->fc && !(R->Zs > 0)) return NAN;
  double a, b, c[64];
  expand(R, t, &a, &b, c);
  for (size_t i = 0; i < R->m; i++) a += c[i];
  return a;
}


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

int dreduced_applies(size_t m, const double *h, const double *theta, char *why, size_t n) {
  if (m > 64) {
    if (why) snprintf(why, n, "the reduced engine takes at most 64 Prony terms, not %zu", m);
    return 0;
  }
  for (size_t i = 0; i < m; i++)
    if (!(h[i] > 0) || !(theta[i] > 0)) {
      if (why)
        snprintf(why, n, "the reduced engine needs positive Prony terms (h_%zu = %g, theta_%zu = %g)",
                 i, h[i], i, theta[i]);
      return 0;
    }
  return 1;
}

/* ---- the exact propagation of the pillars ---------------------------------------------------- */

/* The symmetric form of A, its eigenvectors (GSL), V and Vi = V^{-1}, bb = Vi b. */
static int modes(rrun *R) {
  const dproblem *pb = R->pb;
  size_t m = R->m;
  if (!m) return SETAE_OK;
  /* positive terms: checked by setup() (dreduced_applies) */
  gsl_matrix *S = gsl_matrix_alloc(m, m), *Q = gsl_matrix_alloc(m, m);
  gsl_vector *ev = gsl_vector_alloc(m);
  gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(m);
  int st = SETAE_ERR_NOMEM;
  if (S && Q && ev && w) {
    for (size_t i = 0; i < m; i++)
      for (size_t k = 0; k < m; k++) {
        double di = pb->h[i] / pb->theta[i], dk = pb->h[k] / pb->theta[k];
        gsl_matrix_set(S, i, k, sqrt(di * dk) * ((i == k ? 1 / pb->h[i] : 0) + 1 / pb->rho));
      }
    st = gsl_eigen_symmv(S, ev, Q, w) == GSL_SUCCESS ? SETAE_OK : SETAE_ERR_SOLVER;
  }
  if (st == SETAE_OK) {
    for (size_t k = 0; k < m; k++) R->lam[k] = -gsl_vector_get(ev, k);
    for (size_t i = 0; i < m; i++) {
      double Ti = 1 / sqrt(pb->h[i] * pb->theta[i]);
      for (size_t k = 0; k < m; k++) {
        R->V[i * m + k] = Ti * gsl_matrix_get(Q, i, k);
        R->Vi[k * m + i] = gsl_matrix_get(Q, i, k) / Ti;
      }
    }
    for (size_t k = 0; k < m; k++) {
      double s = 0;
      for (size_t i = 0; i < m; i++) s += R->Vi[k * m + i] / (pb->rho * pb->theta[i]);
      R->bb[k] = s;
    }
    for (size_t k = 0; k < m; k++)
      if (!(R->lam[k] < 0) || !isfinite(R->lam[k])) st = SETAE_ERR_SOLVER;
    if (st != SETAE_OK)
      snprintf(R->d->msg, sizeof R->d->msg, "the pillar ODE has a non-decaying mode");
  } else if (st == SETAE_ERR_SOLVER)
    snprintf(R->d->msg, sizeof R->d->msg, "gsl_eigen_symmv failed on the pillar ODE");
  gsl_eigen_symmv_free(w);
  gsl_vector_free(ev);
  gsl_matrix_free(Q);
  gsl_matrix_free(S);
  return st;
}

/* Phi(s), K(s) and e^{-s/theta_i} into pr (npr doubles). */
static void propagator(const rrun *R, double s, double *pr) {
  const dproblem *pb = R->pb;
  size_t m = R->m, mc = m + 2;
  double *Phi = pr, *K = pr + m * m;
  for (size_t r = 0; r < m * m; r++) Phi[r] = 0;
  for (size_t r = 0; r < m * mc; r++) K[r] = 0;
  for (size_t i = 0; i < m; i++) K[m * mc + i] = exp(-s / pb->theta[i]);
  for (size_t k = 0; k < m; k++) {
    double l = R->lam[k], ek = exp(l * s), bk = R->bb[k];
    double fk[2 + 64];
    fk[0] = s * phi1(l * s) * bk;
    fk[1] = s * s * phi2(l * s) * bk;
    for (size_t i = 0; i < m; i++) {
      double mu = -1 / pb->theta[i], a = fmax(l, mu), b = fmin(l, mu);
      fk[2 + i] = exp(a * s) * s * phi1((b - a) * s) * bk;
    }
    for (size_t r = 0; r < m; r++) {
      double vr = R->V[r * m + k];
      for (size_t c = 0; c < m; c++) Phi[r * m + c] += vr * ek * R->Vi[k * m + c];
      for (size_t c = 0; c < mc; c++) K[r * mc + c] += vr * fk[c];
    }
  }
}

/* Product-integration weights of the memory over a sub-step of length s, into R->qw. */
static void mem_weights(rrun *R, double s) {
  const dproblem *pb = R->pb;
  for (size_t i = 0; i < R->m; i++) {
    double X = s / pb->theta[i];
    for (size_t k = 0; k < NQ; k++) {
      double w = 0, fact = 1;
      if (X > 0)
        for (size_t p = 0; p < NQ; p++) {
          if (p) fact *= (double)p;
          w += R->qb[k][p] * fact * gsl_sf_gamma_inc_P((double)p + 1, X) / pow(X, (double)p);
        }
      R->qw[i * NQ + k] = w;
    }
  }
}

/* The forcing of attached pillar j from time ta: alpha, beta, c_i into coef (decays() at ta). */
static void forcing(const rrun *R, size_t j, double ta, double *coef) {
  const dproblem *pb = R->pb;
  (void)ta; /* expand(R, ta) called */
  coef[0] = pb->E * (R->xa * R->Wz[j] - R->Wy[j]);
  coef[1] = pb->E * R->xb * R->Wz[j];
  for (size_t i = 0; i < R->m; i++)
    coef[2 + i] = R->Wq[i * R->n + j] * R->ex[i] + pb->E * R->xc[i] * R->Wz[j];
}

/* u of pillar j at ta + s into uo from u at ta (stride n), its force returned. */
static double pillar_at(const rrun *R, const double *pr, const double *u, size_t stride,
                        const double *coef, double s, double *uo) {
  const dproblem *pb = R->pb;
  size_t m = R->m, mc = m + 2;
  const double *Phi = pr, *K = pr + m * m;
  double W = coef[0] + coef[1] * s, hu = 0;
  for (size_t i = 0; i < m; i++) W += coef[2 + i] * K[m * mc + i];
  for (size_t r = 0; r < m; r++) {
    double v = 0;
    for (size_t c = 0; c < m; c++) v += Phi[r * m + c] * u[c * stride];
    for (size_t c = 0; c < mc; c++) v += K[r * mc + c] * coef[c];
    uo[r] = v;
    hu += pb->h[r] * v;
  }
  return (W - hu) / pb->rho;
}

typedef struct {
  const rrun *R;
  const double *u, *coef;
  size_t stride;
  double *pr, *uo;
} pctx;

static double p_brent(double s, void *p) {
  pctx *c = p;
  propagator(c->R, s, c->pr);
  return pillar_at(c->R, c->pr, c->u, c->stride, c->coef, s, c->uo);
}

/* A root of f in [lo, hi] (f(lo), f(hi) of opposite signs or zero) by GSL's Brent solver. */
static double brent(gsl_function *F, double lo, double hi, double flo, double fhi) {
  if (flo == 0) return lo;
  if (fhi == 0) return hi;
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return hi;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  double r = hi;
  if (gsl_root_fsolver_set(s, F, lo, hi) == GSL_SUCCESS) {
    for (int it = 0; it < 200; it++) {
      if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
      double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
      r = b;
      if (gsl_root_test_interval(a, b, 0, 4 * DBL_EPSILON) == GSL_SUCCESS) break;
    }
    /* the side where f has its end value fhi's sign */
    double a = gsl_root_fsolver_x_lower(s), b = gsl_root_fsolver_x_upper(s);
    double fb = GSL_FN_EVAL(F, b);
    r = (fb == 0 || (fb > 0) == (fhi > 0)) ? b : a;
    (void)a;
  }
  gsl_set_error_handler(old);
  gsl_root_fsolver_free(s);
  return r;
}

/* The memory of pillar j over [ta + s0, ta + s1] where it is tensile throughout: v (m values,
 * stride n) in place, from its values at s0. */
static void mem_piece(rrun *R, const double *u, size_t stride, const double *coef, double s0,
                      double s1, double *v, size_t vstride) {
  const dproblem *pb = R->pb;
  double hs = s1 - s0, f[NQ], uo[64];
  if (!(hs > 0)) return;
  for (size_t k = 0; k < NQ; k++) {
    double s = s0 + R->qx[k] * hs;
    propagator(R, s, R->prs);
    double Pk = pillar_at(R, R->prs, u, stride, coef, s, uo);
    double pm = Pk < 0 ? Pk : 0;
    f[k] = pm * pm;
  }
  double *qw = R->qw;
  R->qw = R->qw2; /* the step's weights stay */
  mem_weights(R, hs);
  R->qw = qw;
  for (size_t i = 0; i < R->m; i++) {
    double a = exp(-hs / pb->theta[i]) * v[i * vstride];
    for (size_t k = 0; k < NQ; k++) a += R->qw2[i * NQ + k] * f[k];
    v[i * vstride] = a;
  }
}

/* The propagators at s and at the NQ nodes of [0, s], and the weights at s, for advance(). */
static void prep_step(rrun *R, double s) {
  propagator(R, s, R->pr);
  if (R->schap && R->need_mem) {
    for (size_t k = 0; k < NQ; k++) propagator(R, R->qx[k] * s, R->pr + (k + 1) * R->npr);
    mem_weights(R, s);
  }
}

/* The state ya at ta to yb (a different array) at ta + s, pillars [j0, j1) (prep_step(s)). */
static void advance(rrun *R, double ta, const double *ya, double s, double *yb, size_t j0,
                    size_t j1) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  double ed[64], uo[64];
  for (size_t i = 0; i < m; i++) ed[i] = exp(-s / pb->theta[i]);
  expand(R, ta, &R->xa, &R->xb, R->xc);
  decays(R, ta);
  R->advances++;
  for (size_t j = j0; j < j1; j++) {
    if (!R->att[j]) {
      for (size_t i = 0; i < m; i++) yb[i * n + j] = ya[i * n + j] * ed[i];
      if (R->schap)
        for (size_t i = 0; i < m; i++) yb[R->off_v + i * n + j] = ya[R->off_v + i * n + j] * ed[i];
      continue;
    }
    double *coef = R->coef;
    forcing(R, j, ta, coef);
    double Pb = pillar_at(R, R->pr, ya + j, n, coef, s, uo);
    for (size_t i = 0; i < m; i++) yb[i * n + j] = uo[i];
    if (!R->schap || !R->need_mem) continue;
    /* the memory: P at ta, the nodes and ta + s */
    double hu = 0, W = coef[0];
    for (size_t i = 0; i < m; i++) {
      W += coef[2 + i];
      hu += pb->h[i] * ya[i * n + j];
    }
    double Pa = (W - hu) / pb->rho;
    double Pn[NQ], f[NQ];
    int neg = Pa < 0 || Pb < 0, pos = Pa > 0 || Pb > 0;
    double *vb = yb + R->off_v + j;
    const double *va = ya + R->off_v + j;
    if (!neg) { /* compressive at both ends: throughout, as the step control assumes of every
                 * root function (P crossing 0 downwards is Schapery's root t0_j) */
      for (size_t i = 0; i < m; i++) vb[i * n] = va[i * n] * ed[i];
      continue;
    }
    for (size_t k = 0; k < NQ; k++) {
      Pn[k] = pillar_at(R, R->pr + (k + 1) * R->npr, ya + j, n, coef, R->qx[k] * s, uo);
      double pm = Pn[k] < 0 ? Pn[k] : 0;
      f[k] = pm * pm;
      neg |= Pn[k] < 0;
      pos |= Pn[k] > 0;
    }
    if (!pos) { /* tensile throughout */
      for (size_t i = 0; i < m; i++) {
        double a = ed[i] * va[i * n];
        for (size_t k = 0; k < NQ; k++) a += R->qw[i * NQ + k] * f[k];
        vb[i * n] = a;
      }
      continue;
    }
    /* a sign change inside: the first one, by Brent, and the tensile side alone */
    double ts[NQ + 2], Ps[NQ + 2];
    ts[0] = 0;
    Ps[0] = Pa;
    for (size_t k = 0; k < NQ; k++) {
      ts[k + 1] = R->qx[k] * s;
      Ps[k + 1] = Pn[k];
    }
    ts[NQ + 1] = s;
    Ps[NQ + 1] = Pb;
    size_t k = 0;
    while (k + 1 < NQ + 2 && !((Ps[k] < 0 && Ps[k + 1] >= 0) || (Ps[k] >= 0 && Ps[k + 1] < 0)))
      k++;
    double sc = s;
    if (k + 1 < NQ + 2) {
      pctx c = {R, ya + j, coef, n, R->prs, uo};
      gsl_function F = {p_brent, &c};
      sc = brent(&F, ts[k], ts[k + 1], Ps[k], Ps[k + 1]);
    }
    double vtmp[64];
    for (size_t i = 0; i < m; i++) vtmp[i] = va[i * n];
    if (Ps[k] < 0) { /* tensile before sc, compressive after */
      mem_piece(R, ya + j, n, coef, 0, sc, vtmp, 1);
      for (size_t i = 0; i < m; i++) vb[i * n] = vtmp[i] * exp(-(s - sc) / pb->theta[i]);
    } else { /* compressive before sc, tensile after: Schapery's t0_j = sc, the memory restarts
              * from 0 (it is 0 already when the pillar is tensile for the first time) */
      for (size_t i = 0; i < m; i++) vtmp[i] = 0;
      mem_piece(R, ya + j, n, coef, sc, s, vtmp, 1);
      for (size_t i = 0; i < m; i++) vb[i * n] = vtmp[i];
    }
  }
}

/* ---- root functions -------------------------------------------------------------------------- */

static double detach_fn(const rrun *R, const double *y, size_t j, double P, double delta) {
  const double *v = R->schap ? y + R->off_v + j : NULL;
  return dlaw_detach(R->pb, j, P, delta, v, R->n, 0); /* events.h */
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
  size_t ns = 0;
  if (R->fc) { /* Q(t) prescribed: dQ/dt is the piece's rate */
    for (size_t j = 0; j < n; j++) ns += R->att[j];
    g[o] = dproblem_rate(pb, R->piece) * pb->t_s / (pb->P_s * (double)(ns ? ns : 1));
    R->qnoise = 0;
    return;
  }
  /* dQ/dt = sum_S P_j', rho P_j' = W_j' - sum_i h_i (P_j - u_ij)/theta_i */
  double rate = R->dpres ? -pb->V : dproblem_rate(pb, R->piece), dq = 0, dqa = 0;
  for (size_t j = 0; j < n; j++) {
    if (!R->att[j]) continue;
    ns++;
    double wd = pb->E * rate * R->Wz[j], wa = fabs(wd);
    for (size_t i = 0; i < m; i++) {
      double a1 = R->ex[i] * R->Wq[i * n + j] / pb->theta[i];
      double a2 = pb->h[i] * (R->P[j] - y[i * n + j]) / pb->theta[i];
      wd -= a1 + a2;
      wa += fabs(a1) + pb->h[i] * (fabs(R->P[j]) + fabs(y[i * n + j])) / pb->theta[i];
    }
    dq += wd / pb->rho;
    dqa += wa / pb->rho;
  }
  double sc = pb->t_s / (pb->P_s * (double)(ns ? ns : 1));
  g[o] = dq * sc;
  /* P_j - u_ij cancels once the forces have relaxed far beyond P_s (a retraction to P_c =
   * 1e20): the rate is then rounding noise of this size, which the step control must not try
   * to resolve */
  R->qnoise = 64 * DBL_EPSILON * dqa * sc;
}

/* ---- the basis and the consistent forces ----------------------------------------------------- */

/* The anchor of delta0's closed form under force control at t: U_i = sum_S u_ij (S the basis
 * set), from the state y at t. */
static void reanchor(rrun *R, double t, const double *y) {
  size_t n = R->n;
  R->tA = t;
  for (size_t i = 0; i < R->m; i++) {
    double U = 0;
    for (size_t j = 0; j < n; j++)
      if (R->batt[j]) U += y[i * n + j];
    R->UA[i] = U;
  }
}

/* The basis of the current set R->att at t from the state y (u at t; the free u exact). */
static int build_basis(rrun *R, double t, const double *y) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  dlinsys *ls = &R->ls;
  /* warm starts (PCG, SETAE_DISCRETE_WARM_START): z and y from the previous set's, q_i from the
   * previous q_i decayed to t */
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
  R->Zs = R->Ys = 0;
  for (size_t i = 0; i < m; i++) R->Qq[i] = 0;
  for (size_t j = 0; j < n; j++) {
    if (!R->att[j]) continue;
    R->Zs += R->Wz[j];
    R->Ys += R->Wy[j];
    for (size_t i = 0; i < m; i++) R->Qq[i] += R->Wq[i * n + j];
  }
  reanchor(R, t, y);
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

/* The forces P on the current set at t (and the tips of all pillars into R->W; delta0 into
 * R->dcur): from the basis when the set is the basis set, else by one solve (an avalanche round;
 * two under force control). */
static int consistent(rrun *R, double t, const double *y) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  if (same_set(R)) {
    double delta = delta_at(R, t);
    R->dcur = delta;
    forces(R, t, y, R->P);
    decays(R, t);
    for (size_t j = 0; j < n; j++) R->W[j] = tip_of(R, j, delta);
    return SETAE_OK;
  }
  double delta = R->fc ? 0.0 : delta_at(R, t);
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
  if (R->fc) {
    /* force control: W_S = X0 + E delta0 C_SS^{-1} 1_S, delta0 from sum_S P_j = Q(t) (two
     * solves, as the IDA engine's set_forces; from 0) */
    if (st == SETAE_OK) st = dls_solve(ls, R->t2, R->P);
    for (size_t j = 0; j < n; j++) R->t2[j] = R->att[j] ? 1.0 : 0.0;
    if (st == SETAE_OK) st = dls_solve(ls, R->t2, R->Zr);
    if (st == SETAE_OK) {
      double s0 = 0, s1 = 0, hu = 0;
      for (size_t j = 0; j < n; j++) {
        if (!R->att[j]) continue;
        s0 += R->P[j];
        s1 += R->Zr[j];
        for (size_t i = 0; i < m; i++) hu += pb->h[i] * y[i * n + j];
      }
      delta = (pb->rho * dproblem_value(pb, R->piece, t) + hu - s0) / (pb->E * s1);
      for (size_t j = 0; j < n; j++)
        if (R->att[j]) R->P[j] += pb->E * delta * R->Zr[j];
    }
  } else if (R->have_basis && !R->cold) {
    /* the guess: the previous round's W where the pillar stayed attached, else W of the basis */
    decays(R, t);
    for (size_t j = 0; j < n; j++)
      R->P[j] = R->have_wr && R->wr_att[j] && R->att[j] ? R->Wr[j] : w_of(R, j, delta);
    if (st == SETAE_OK) st = dls_solve_warm(ls, R->t2, R->P); /* W_S into P */
  } else if (st == SETAE_OK)
    st = dls_solve(ls, R->t2, R->P);
  if (st != SETAE_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the forces of the %zu attached pillars at t = %.17g: %s",
             ls->ns, t, ls->msg[0] ? ls->msg : setae_strerror(st));
    return st;
  }
  R->dcur = delta;
  for (size_t j = 0; j < n; j++) {
    if (R->att[j]) R->t1[j] = R->P[j];
  }
  memcpy(R->Wr, R->P, n * sizeof *R->Wr);
  memcpy(R->wr_att, R->att, n);
  R->have_wr = 1;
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
  dres_row_stats(R->pb, R->t1, R->att, Q, a, natt);
  *delta = R->fc && *natt == 0 ? NAN : delta_at(R, t); /* as the IDA engine's rows */
}

static int emit_row(rrun *R, double t, const double *y, int is_event) {
  if (is_event && !R->d->event_rows) return SETAE_OK;
  double delta, a, Q;
  size_t na;
  row_values(R, t, y, &delta, &a, &Q, &na);
  return is_event ? dres_event_row(R->res, t, delta, a, Q, na)
                  : dres_row(R->res, t, delta, a, Q, na, 0);
}

static int emit_pillars(rrun *R, double t, const double *y) {
  forces(R, t, y, R->t1);
  double delta = delta_at(R, t);
  if (isnan(delta)) delta = 0; /* force control, no pillar attached: the tips do not depend on it */
  for (size_t j = 0; j < R->n; j++) R->t2[j] = tip_of(R, j, delta);
  return dres_pillars(R->res, R->pb, t, R->t1, R->t2, R->state);
}

/* ---- events ---------------------------------------------------------------------------------- */

static int past_criterion(const rrun *R, const double *y, size_t j, double delta) {
  const dproblem *pb = R->pb;
  dlaw_tol tol = {TOL_STRICT * pb->P_s, TOL_STRICT * pb->d_s, TOL_STRICT}; /* events.h */
  const double *v = R->schap ? y + R->off_v + j : NULL;
  return dlaw_past(pb, j, R->P[j], delta, v, R->n, &tol, R->initial_phase);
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

/* Under force control with no pillar attached: the free tips C [0; W_F] / E into R->W. */
static int free_tips(rrun *R, const double *y) {
  const dproblem *pb = R->pb;
  size_t n = R->n;
  int st = dls_set_active(&R->ls, R->att);
  for (size_t j = 0; j < n; j++) {
    double s = 0;
    for (size_t i = 0; i < R->m; i++) s += pb->h[i] * y[i * n + j];
    R->t1[j] = s;
  }
  if (st == SETAE_OK) st = dls_product(&R->ls, R->t1, R->W);
  if (st != SETAE_OK) return st;
  for (size_t j = 0; j < n; j++) R->W[j] /= pb->E;
  return SETAE_OK;
}

/* The punch comes down onto the highest tip(s): delta0 = min_j (f_j + w_j) (the IDA engine's
 * attach_nearest). */
static void attach_nearest(rrun *R, double *y) {
  const dproblem *pb = R->pb;
  double best = INFINITY;
  for (size_t j = 0; j < R->n; j++) best = fmin(best, pb->f[j] + R->W[j]);
  for (size_t j = 0; j < R->n; j++) {
    double z = pb->f[j] + R->W[j];
    if (isfinite(z) && z <= best + BAND * pb->d_s) attach(R, y, j);
  }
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
  R->have_wr = 0;
  free_decay(R, t, y);
  if (R->have_basis) forces(R, t, y, R->P);
  else memset(R->P, 0, n * sizeof *R->P);
  for (size_t j = 0; j < n; j++) R->pre_neg[j] = R->P[j] < 0;
  dres_av_begin(R->res, pb, R->P, R->att);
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
    if (R->fc) {
      size_t na = 0;
      for (size_t j = 0; j < n; j++) na += R->att[j];
      if (na == 0) { /* force control with no pillar attached (as the IDA engine) */
        int st = free_tips(R, y);
        if (st != SETAE_OK) return st;
        if (dproblem_value(pb, R->piece, t) > 0) { /* the punch comes down on the highest tips */
          attach_nearest(R, y);
          continue;
        }
        for (size_t j = 0; j < n; j++) R->P[j] = 0;
        break;
      }
    }
    int st = consistent(R, t, y);
    if (st != SETAE_OK) return st;
    delta = R->dcur;
    size_t viol = 0, last = n;
    int fresh = 1;
    for (size_t j = 0; j < n; j++) {
      int v = R->att[j] ? past_criterion(R, y, j, delta) : touch_violated(R, j, delta);
      if (v && R->nsw[j] >= 2) v = 0;
      if (v) {
        viol++;
        last = j;
        fresh &= R->nsw[j] == 0;
      }
    }
    if (!viol) break;
    /* Murty's one-pillar rounds break cycles: a round where every violator switches for the first
     * time at this instant (a cascade, as at pull-off) is no cycle and switches them all (each
     * pillar switches at most twice in any case) */
    size_t only = fresh ? (size_t)-1 : dav_murty(viol, last, &best, &fails);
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
  size_t ns_before = R->ns_prev;
  dsum_reach(S, pb, R->att);
  dsum_event(S, t, ns, &R->ns_prev, ntouch, ndet, delta, Q);
  int sa = dres_avalanche(R->res, pb, t, delta, Q, R->att);
  if (sa != SETAE_OK) return sa;
  if (ns == 0 && ns_before > 0 && R->fc) {
    double Qt = dproblem_value(pb, R->piece, t);
    if (Qt < 0) { /* the remaining pillars could not carry the tensile force: the jump */
      S->force_jump = 1;
      S->t_jump = t;
      S->Q_jump = Qt;
    }
  }
  if (R->d->state_hook) { /* the verification hook (tests): the consistent state */
    decays(R, t);
    for (size_t j = 0; j < n; j++) R->t1[j] = tip_of(R, j, delta);
    dstate_view v = {t, delta, n, R->P, R->t1, R->att, TOL_STRICT * pb->P_s,
                     TOL_STRICT * pb->d_s, pb};
    R->d->state_hook(R->d->state_hook_data, &v);
  }
  return SETAE_OK;
}

/* ---- the event search ------------------------------------------------------------------------ */

/* All root values at ta + s into g and the state into yb, from ya at ta. */
static int sample(rrun *R, double ta, const double *ya, double s, double *yb, double *g) {
  if (setae_fault_fire(SETAE_FAULT_ROOT) || setae_fault_fire(SETAE_FAULT_RESIDUAL)) return -1;
  prep_step(R, s);
  advance(R, ta, ya, s, yb, 0, R->n);
  double t = ta + s;
  forces(R, t, yb, R->P);
  decays(R, t);
  root_values(R, t, yb, g);
  R->rtevals++;
  for (size_t q = 0; q < R->nroots; q++)
    if (!isfinite(g[q])) return 1;
  return 0;
}

/* Root function bj at bt + s from the state by at bt (the one pillar alone where it can). */
static double g_brent(double tt, void *p) {
  rrun *R = p;
  size_t n = R->n, q = R->bj;
  double s = tt - R->bt;
  if (q == R->nroots - 1) { /* dQ/dt: all pillars */
    prep_step(R, s);
    advance(R, R->bt, R->by, s, R->ys, 0, n);
    forces(R, tt, R->ys, R->P);
    decays(R, tt);
    root_values(R, tt, R->ys, R->gv);
    return R->gv[q];
  }
  size_t j = q < n ? q : q - n;
  double delta = delta_at(R, tt);
  if (!R->att[j]) {
    decays(R, tt);
    return q < n ? touch_fn(R, j, delta) : -1;
  }
  R->need_mem = q < n && R->schap;
  prep_step(R, s);
  advance(R, R->bt, R->by, s, R->ys, j, j + 1);
  R->need_mem = 1;
  decays(R, tt);
  double w = w_of(R, j, delta);
  for (size_t i = 0; i < R->m; i++) w -= R->pb->h[i] * R->ys[i * n + j];
  double P = w / R->pb->rho;
  return q < n ? detach_fn(R, R->ys, j, P, delta) : -P / R->pb->P_s;
}

static int cand_cmp(const void *a, const void *b) {
  const rcand *x = a, *y = b;
  return x->te < y->te ? -1 : x->te > y->te ? 1 : (x->q > y->q) - (x->q < y->q);
}

/* One step from t (state R->y, roots R->g0) towards at most tb. Returns 0 (accepted to *tn),
 * 1 (a root at *tn: R->rinfo set) or an error. */
static int step(rrun *R, double t, double tb, double *tn) {
  const dproblem *pb = R->pb;
  size_t nr = R->nroots, n = R->n;
  double gtol = 100 * R->d->rtol, dtol = 0.02 * pow(R->d->rtol / 1e-6, 0.2);
  double hmin = 64 * DBL_EPSILON * fmax(fabs(t), pb->t_s);
  double H = fmin(R->h, tb - t);
  for (;;) {
    int last = H >= tb - t;
    double tend = last ? tb : t + H, tm = t + 0.5 * (tend - t);
    if (sample(R, t, R->y, tm - t, R->ym, R->gm) || sample(R, tm, R->ym, tend - tm, R->y1, R->g1)) {
      snprintf(R->d->msg, sizeof R->d->msg,
               "non-finite pillar state or root function at t = %.17g", tm);
      return SETAE_ERR_SOLVER;
    }
    double r = 0;
    int c1 = 0, c2 = 0;
    for (size_t q = 0; q < nr; q++) {
      double a = R->g0[q], b = R->gm[q], c = R->g1[q];
      /* the dQ/dt root (the last) within its rounding noise: no crossing, no curvature */
      if (R->qroot && q == nr - 1 && fmax(fabs(a), fmax(fabs(b), fabs(c))) <= R->qnoise) continue;
      if (R->schap && q >= n && q < 2 * n) {
        /* Schapery's t0_j: the memory's integration restarts it where P_j turns tensile (no
         * event); P_j itself must be resolved */
        if (!R->att[q - n]) continue;
        double dq = fabs(b - 0.5 * (a + c));
        double rq = dq / dtol;
        if (!((a < 0) != (b < 0) || (b < 0) != (c < 0))) {
          double lo = fmin(fabs(a), fmin(fabs(b), fabs(c)));
          rq = fmax(rq, dq / (0.5 * lo + gtol));
        }
        r = fmax(r, rq);
        continue;
      }
      if (a < 0 && b >= 0) {
        c1 = 1;
        continue;
      }
      if (b < 0 && c >= 0) {
        c2 = 1;
        continue;
      }
      double dq = fabs(b - 0.5 * (a + c));
      double lo = fmin(fabs(a), fmin(fabs(b), fabs(c)));
      r = fmax(r, dq / (0.5 * lo + gtol));
    }
    if (r > 1 && H > hmin) {
      R->rejected++;
      H = fmax(hmin, H * fmax(0.1, 0.9 / sqrt(r)));
      continue;
    }
    double grow = r > 0 ? fmin(4, 0.9 / sqrt(r)) : 4;
    R->h = fmax(hmin, H * fmax(1, grow));
    R->steps++;
    /* the earliest rising sign change: the first half's, else the second's */
    double ttol = 8 * DBL_EPSILON * fmax(fabs(t), pb->t_s), tstar = INFINITY;
    for (int half = 0; half < 2 && !isfinite(tstar); half++) {
      if (!(half ? c2 : c1)) continue;
      const double *ga = half ? R->gm : R->g0, *gb = half ? R->g1 : R->gm;
      double ta = half ? tm : t, tz = half ? tend : tm;
      /* the candidates by their chord's root; after the first root tstar, a later candidate
       * still negative at tstar crosses after it (one crossing a sub-step, as the step control
       * assumes) and needs no search */
      size_t nc = 0;
      for (size_t q = 0; q < nr; q++) {
        R->rinfo[q] = 0;
        if (!(ga[q] < 0 && gb[q] >= 0) || (R->schap && q >= n && q < 2 * n)) continue;
        R->cand[nc].q = q;
        R->cand[nc].te = ta + (tz - ta) * (-ga[q] / (gb[q] - ga[q]));
        nc++;
      }
      qsort(R->cand, nc, sizeof *R->cand, cand_cmp);
      R->bt = ta;
      R->by = half ? R->ym : R->y;
      gsl_function F = {g_brent, R};
      for (size_t c = 0; c < nc; c++) {
        size_t q = R->cand[c].q;
        R->bj = q;
        double hi = tz, ghi = gb[q];
        if (isfinite(tstar)) {
          ghi = g_brent(tstar, R);
          if (ghi < 0) continue;
          hi = tstar;
        }
        double tr = brent(&F, ta, hi, ga[q], ghi);
        if (!half && tr <= t + ttol) continue; /* the root just handled */
        R->rinfo[q] = 1;
        R->gv[q] = tr;
        tstar = fmin(tstar, tr);
      }
      if (isfinite(tstar)) {
        for (size_t q = 0; q < nr; q++)
          if (R->rinfo[q]) R->rinfo[q] = R->gv[q] <= tstar + ttol;
        const double *yfrom = half ? R->ym : R->y;
        if (sample(R, ta, yfrom, tstar - ta, R->y1, R->g1)) {
          snprintf(R->d->msg, sizeof R->d->msg, "non-finite pillar state at t = %.17g", tstar);
          return SETAE_ERR_SOLVER;
        }
      }
    }
    double *sw = R->y;
    R->y = R->y1;
    R->y1 = sw;
    sw = R->g0;
    R->g0 = R->g1;
    R->g1 = sw;
    if (isfinite(tstar)) {
      *tn = tstar;
      return 1;
    }
    *tn = tend;
    return 0;
  }
}

/* The root values at t after an event (the state R->y). */
static void refresh_roots(rrun *R, double t) {
  R->qroot = t >= R->pb->t_unload;
  forces(R, t, R->y, R->P);
  decays(R, t);
  root_values(R, t, R->y, R->g0);
}

/* ---- driver ---------------------------------------------------------------------------------- */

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
  if (!isfinite(tb)) tb = t + 1e6 * (pb->t_s + pb->d_s / (pb->V > 0 ? pb->V : 1));
  return tb;
}

static double next_output(const rrun *R) {
  double t = INFINITY;
  if (R->k_out < R->n_out) t = R->t_out[R->k_out];
  if (R->k_pil < R->d->n_pil) t = fmin(t, R->d->t_pil[R->k_pil]);
  return t;
}

/* Rows and snapshots at the requested times in (.., t1] from the state at t1 (the steps end at
 * every requested time). */
static int emit_until(rrun *R, double t1, const double *y) {
  setae_discrete *d = R->d;
  for (int pass = 0; pass < 2; pass++) {
    const double *tt = pass ? d->t_pil : R->t_out;
    size_t nt = pass ? d->n_pil : R->n_out, *k = pass ? &R->k_pil : &R->k_out;
    while (*k < nt && tt[*k] <= t1) {
      int st = pass ? emit_pillars(R, tt[*k], y) : emit_row(R, tt[*k], y, 0);
      if (st != SETAE_OK) return st;
      ++*k;
    }
  }
  return SETAE_OK;
}

static void free_run(rrun *R) {
  dls_free(&R->ls);
  void *ps[] = {R->rinfo, R->state, R->att, R->switched, R->pre_neg, R->nsw, R->batt, R->Wz,
                R->Wy,    R->Wq,    R->Zt,  R->Yt,       R->Gt,      R->u0,  R->P,    R->W,
                R->t1,    R->t2,    R->gv,  R->ex,       R->lam,     R->V,   R->Vi,   R->bb,
                R->pr,    R->prs,   R->qw,  R->qw2, R->Wr, R->wr_att, R->cand, R->Qq, R->UA, R->xc, R->Zr, R->y,        R->ym,      R->y1,  R->ys,   R->g0,
                R->gm,    R->g1,    R->coef};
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
  char why[160];
  if (!dreduced_applies(m, pb->h, pb->theta, why, sizeof why)) {
    snprintf(d->msg, sizeof d->msg, "%s (use --method ida)", why);
    return SETAE_ERR_UNSUPPORTED;
  }
  R->schap = pb->law == SETAE_ADHESION_SCHAPERY;
  R->off_v = m * n;
  R->neq = m * n * (R->schap ? 2 : 1);
  R->nroots = n + (R->schap ? n : 0) + 1;
  R->npr = m * m + m * (m + 2) + m;
  if (SUNContext_Create(NULL, &R->ctx) != 0) return SETAE_ERR_NOMEM;
  if (dls_init(&R->ls, pb, R->ctx) != SETAE_OK) return SETAE_ERR_NOMEM;
  /* the basis holds for a whole interval: its solves are tight */
  R->ls.pcg_tol = 1e-12;
  R->ls.refine = !pb->dense;
  /* PCG from 0: a warm start (SETAE_DISCRETE_WARM_START in the environment, for the benchmark's
   * comparison) saves half a Krylov iteration a solve but costs one product for its residual */
  R->cold = getenv("SETAE_DISCRETE_WARM_START") == NULL;
  size_t neq = R->neq ? R->neq : 1, mm = m ? m : 1;
  R->rinfo = setae_malloc(R->nroots * sizeof *R->rinfo);
  R->gv = setae_malloc(R->nroots * sizeof *R->gv);
  R->g0 = setae_calloc(R->nroots, sizeof(double));
  R->gm = setae_calloc(R->nroots, sizeof(double));
  R->g1 = setae_calloc(R->nroots, sizeof(double));
  R->y = setae_calloc(neq, sizeof(double));
  R->ym = setae_calloc(neq, sizeof(double));
  R->y1 = setae_calloc(neq, sizeof(double));
  R->ys = setae_calloc(neq, sizeof(double));
  R->state = setae_calloc(n, 1);
  R->att = setae_calloc(n, 1);
  R->switched = setae_calloc(n, 1);
  R->pre_neg = setae_calloc(n, 1);
  R->nsw = setae_calloc(n, 1);
  R->batt = setae_calloc(n, 1);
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
  R->lam = setae_calloc(mm, sizeof(double));
  R->V = setae_calloc(mm * mm, sizeof(double));
  R->Vi = setae_calloc(mm * mm, sizeof(double));
  R->bb = setae_calloc(mm, sizeof(double));
  R->pr = setae_calloc((NQ + 1) * (R->npr ? R->npr : 1), sizeof(double));
  R->prs = setae_calloc(R->npr ? R->npr : 1, sizeof(double));
  R->qw = setae_calloc(mm * NQ, sizeof(double));
  R->qw2 = setae_calloc(mm * NQ, sizeof(double));
  R->Wr = setae_calloc(n, sizeof(double));
  R->cand = setae_calloc(R->nroots, sizeof *R->cand);
  R->wr_att = setae_calloc(n, 1);
  R->coef = setae_calloc(mm + 2, sizeof(double));
  R->Qq = setae_calloc(mm, sizeof(double));
  R->UA = setae_calloc(mm, sizeof(double));
  R->xc = setae_calloc(mm, sizeof(double));
  R->Zr = setae_calloc(n, sizeof(double));
  R->fc = pb->control == SETAE_CONTROL_FORCE;
  if (!R->Qq || !R->UA || !R->xc || !R->Zr) return SETAE_ERR_NOMEM;
  if (!R->rinfo || !R->gv || !R->g0 || !R->gm || !R->g1 || !R->y || !R->ym || !R->y1 || !R->ys ||
      !R->state || !R->att || !R->switched || !R->pre_neg || !R->nsw || !R->batt || !R->Wz ||
      !R->Wy || !R->Wq || !R->Zt || !R->Yt || !R->Gt || !R->u0 || !R->P || !R->W || !R->t1 ||
      !R->t2 || !R->ex || !R->lam || !R->V || !R->Vi || !R->bb || !R->pr || !R->prs || !R->qw || !R->qw2 || !R->Wr || !R->wr_att || !R->cand ||
      !R->coef)
    return SETAE_ERR_NOMEM;
  /* the Gauss-Legendre nodes on [0, 1] and the Lagrange basis l_k(1 - eta) in powers of eta */
  gsl_integration_fixed_workspace *gw =
      gsl_integration_fixed_alloc(gsl_integration_fixed_legendre, NQ, 0, 1, 0, 0);
  if (!gw) return SETAE_ERR_NOMEM;
  memcpy(R->qx, gsl_integration_fixed_nodes(gw), sizeof R->qx);
  gsl_integration_fixed_free(gw);
  for (size_t k = 0; k < NQ; k++) {
    double c[NQ] = {1};
    size_t deg = 0;
    for (size_t l = 0; l < NQ; l++) {
      if (l == k) continue;
      /* times ((1 - x_l) - eta) / (x_k - x_l) */
      double a = (1 - R->qx[l]) / (R->qx[k] - R->qx[l]), b = -1 / (R->qx[k] - R->qx[l]);
      for (size_t p = deg + 2; p-- > 0;) c[p] = a * c[p] + (p ? b * c[p - 1] : 0);
      deg++;
    }
    memcpy(R->qb[k], c, sizeof c);
  }
  R->h = 1e-4 * pb->t_s;
  R->need_mem = 1;
  return modes(R);
}

static int initial(rrun *R) {
  dproblem *pb = R->pb;
  double *y = R->y;
  size_t n = R->n;
  R->piece = 0;
  double v0 = dproblem_value(pb, 0, 0), r0 = dproblem_rate(pb, 0);
  if (!R->fc) {
    for (size_t j = 0; j < n; j++) {
      double h = v0 - pb->f[j];
      if (h > TOL_STRICT * pb->d_s || (fabs(h) <= TOL_STRICT * pb->d_s && r0 > 0)) attach(R, y, j);
    }
  } else if (v0 > 0 || r0 > 0) { /* force control: the punch on the highest tips (IDA's rule) */
    for (size_t j = 0; j < n; j++)
      if (pb->f[j] <= pb->f_min + TOL_STRICT * pb->d_s) attach(R, y, j);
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

/* Issue 22: the start from a given state (a cycle after the first): u, v and the attached set
 * as given, the basis of that set, then the contact at 0+ resolved by the law's own criteria
 * (a free tip the punch has passed attaches, an attached pillar past its criterion leaves; a
 * free tip level with the punch attaches when the punch is approaching). Under force control
 * with no pillar attached the punch comes down on the highest tip, as at a virgin start. */
static int initial_from(rrun *R, const dcstate *s0) {
  dproblem *pb = R->pb;
  double *y = R->y;
  size_t n = R->n, m = R->m;
  if (s0->n != n || s0->m != m) {
    snprintf(R->d->msg, sizeof R->d->msg,
             "the start state has %zu pillars and %zu terms, the problem %zu and %zu", s0->n,
             s0->m, n, m);
    return SETAE_ERR_INVALID;
  }
  R->piece = 0;
  memcpy(y, s0->u, m * n * sizeof *y);
  if (R->schap) {
    if (s0->v) memcpy(y + R->off_v, s0->v, m * n * sizeof *y);
    else memset(y + R->off_v, 0, m * n * sizeof *y);
  }
  size_t na = 0;
  for (size_t j = 0; j < n; j++) {
    R->state[j] = s0->state[j];
    R->att[j] = s0->state[j] == SETAE_PILLAR_ATTACHED;
    na += R->att[j];
  }
  double v0 = dproblem_value(pb, 0, 0), r0 = dproblem_rate(pb, 0);
  int st = build_basis(R, 0, y);
  if (st != SETAE_OK) return st;
  if (R->fc) {
    if (na == 0 && (v0 > 0 || r0 > 0)) {
      st = free_tips(R, y);
      if (st != SETAE_OK) return st;
      attach_nearest(R, y);
    }
  } else if (r0 > 0) {
    st = consistent(R, 0, y); /* the tips R->W of the given set */
    if (st != SETAE_OK) return st;
    for (size_t j = 0; j < n; j++)
      if (!R->att[j] && isfinite(pb->f[j]) && fabs(v0 - pb->f[j] - R->W[j]) <= TOL_STRICT * pb->d_s)
        attach(R, y, j);
  }
  st = resolve(R, 0, y, NULL, 0);
  if (st != SETAE_OK) return st;
  if (!R->have_basis) {
    st = build_basis(R, 0, y);
    if (st != SETAE_OK) return st;
  }
  setae_discrete_summary *S = &R->res->S;
  S->touch_events = S->detach_events = S->largest_avalanche = 0;
  S->t_inc = S->delta_inc = S->Q_inc = S->t_end = S->delta_end = NAN;
  return SETAE_OK;
}

/* The end state into d->cyc_end (allocated on first use). */
static int export_state(rrun *R) {
  dcstate *e = R->d->cyc_end;
  size_t n = R->n, m = R->m;
  if (!e->u || e->n != n || e->m != m || (R->schap && !e->v)) {
    dcstate_free(e);
    if (dcstate_alloc(e, n, m, R->schap) != SETAE_OK) return SETAE_ERR_NOMEM;
  }
  memcpy(e->u, R->y, m * n * sizeof *e->u);
  if (R->schap) memcpy(e->v, R->y + R->off_v, m * n * sizeof *e->v);
  memcpy(e->state, R->state, n);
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
  int st = setup(&R, d, t_out, n_out);
  if (st != SETAE_OK) {
    if (!d->msg[0]) snprintf(d->msg, sizeof d->msg, "out of memory for %zu pillars", d->pb.n);
    free_run(&R);
    return st;
  }
  dproblem *pb = R.pb;
  setae_discrete_summary *S = &R.res->S;
  double t = 0;
  st = d->cyc_start ? initial_from(&R, d->cyc_start) : initial(&R);
  if (st == SETAE_OK) st = emit_until(&R, 0, R.y);
  if (st == SETAE_OK && R.fc && R.ls.ns == 0) R.done = 1; /* force control, no contact at 0+ */
  if (st == SETAE_OK && !R.done) refresh_roots(&R, t);
  while (st == SETAE_OK && !R.done) {
    if (t >= pb->t_run_end) break;
    double tk = next_break(&R, t), tb = fmin(tk, next_output(&R));
    double tn;
    int r = step(&R, t, tb, &tn);
    if (r < 0 || r > 1) {
      st = r;
      break;
    }
    if (R.steps + R.rejected > d->max_steps) {
      snprintf(d->msg, sizeof d->msg, "the reduced engine took more than %ld steps by t = %.17g",
               d->max_steps, tn);
      st = SETAE_ERR_SOLVER;
      break;
    }
    t = tn;
    double *y = R.y;
    st = emit_until(&R, t, y);
    if (st != SETAE_OK) break;
    {
      double dl, a, Q;
      size_t na;
      row_values(&R, t, y, &dl, &a, &Q, &na);
      dsum_q_candidate(S, pb, t, Q, dl);
    }
    if (r == 1) {
      int set_change = 0;
      for (size_t q = 0; q < R.n; q++) set_change |= R.rinfo[q] > 0;
      if (!set_change) {
        if (R.schap) /* t0_j: a pillar turning tensile again restarts its memory from 0 */
          for (size_t j = 0; j < R.n; j++)
            if (R.rinfo[R.n + j] > 0)
              for (size_t i = 0; i < R.m; i++) y[R.off_v + i * R.n + j] = 0;
        refresh_roots(&R, t);
        continue;
      }
      R.events++;
      st = emit_row(&R, t, y, 1);
      if (st == SETAE_OK) st = resolve(&R, t, y, R.rinfo, 0);
      if (st == SETAE_OK) st = emit_row(&R, t, y, 1);
      if (st != SETAE_OK) break;
      if (R.ls.ns == 0 && t >= pb->t_unload && pb->shr) R.done = 1;
      /* force control: the run ends when the contact is lost (the jump, or Q(t) = 0) */
      if (R.ls.ns == 0 && R.fc) R.done = 1;
      if (R.done) break;
      refresh_roots(&R, t);
    } else if (t == tk) {
      if (t >= pb->t_run_end) break;
      if (fabs(t - pb->t_unload) <= 0) mark_end_of_loading(&R, t, y);
      R.events++;
      st = emit_row(&R, t, y, 1);
      if (R.fc && pb->shr && t >= pb->t_hold) {
        /* force-controlled step-hold-retract: the retraction at V under displacement control */
        R.d_hold = delta_at(&R, t);
        R.fc = 0;
        R.dpres = 1;
      }
      R.piece = setae_protocol_segment(pb->prot, t);
      if (R.fc) reanchor(&R, t, y); /* Q(t)'s new piece: delta0's closed form from here */
      if (st == SETAE_OK) st = resolve(&R, t, y, NULL, 0);
      if (st != SETAE_OK) break;
      if (R.ls.ns == 0 && R.fc) break; /* force control, contact lost at a knot: the run ends */
      refresh_roots(&R, t);
    }
  }
  if (st == SETAE_OK) {
    if (fabs(t - pb->t_unload) <= 0 && isnan(S->t_m)) mark_end_of_loading(&R, t, R.y);
    st = emit_row(&R, t, R.y, 1);
  }
  if (st == SETAE_OK) {
    size_t ns = 0;
    for (size_t j = 0; j < R.n; j++) ns += R.att[j];
    S->detached = ns == 0;
    if (!S->detached) S->t_end = S->delta_end = NAN;
    S->t_last = t;
    S->steps = R.steps;
    S->residual_evals = R.advances;
    S->nonlin_iters = 0;
    S->err_test_fails = R.rejected;
    S->nonlin_conv_fails = 0;
    S->root_evals = R.rtevals;
    S->restarts = R.events;
    S->lin_solves = R.ls.solves;
    S->krylov_iters = R.ls.krylov_iters;
    S->products = R.ls.products;
    S->unknowns = R.neq;
    S->set_changes = R.set_changes;
    S->avalanche_rounds = R.rounds;
    if (d->cyc_end) st = export_state(&R);
  }
  free_run(&R);
  return st;
}
