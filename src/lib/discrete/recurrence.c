/* recurrence.c: the discrete engine's second integrator (setae/discrete.h): the exact exponential
 * recurrence per Prony term on a fixed step, one mixed complementarity solve per time level
 * (setae/contact.h), events located inside the step.
 *
 * The scheme. Phi(t) = 1 - sum_i h_i exp(-t/theta_i). Per pillar j and term i the history
 *     y_ij(t) = int_0^t exp(-(t - s)/theta_i) dP_j(s),   so (Phi * dP_j)(t) = P_j - sum_i h_i y_ij
 * (y = P - u with the u of ida_engine.c). With P linear in s on a step of size dt:
 *     y_i^{n+1} = e_i y_i^n + alpha_i (P^{n+1} - P^n),
 *     e_i = exp(-dt/theta_i),  alpha_i = (theta_i/dt)(1 - e_i)     (e = alpha = 1 for dt = 0),
 *     (Phi * dP)^{n+1} = beta P^{n+1} + hist,
 *     beta = 1 - sum_i h_i alpha_i = rho + sum_i h_i (1 - alpha_i),
 *     hist = -sum_i h_i (e_i y_i^n - alpha_i P^n).
 * The tips are w = C (beta P + hist)/E, so the level is the mixed LCP of setae/contact.h with the
 * factor beta/E and the gaps h_eff = delta0^{n+1} - f - (C hist)/E: attached pillars are
 * equalities (w_j = delta0 - f_j), the others complementarity (P_j >= 0, w_j >= delta0 - f_j).
 * A zero-length level (dt = 0) is the jump at 0+ or the re-solve of an avalanche: beta = rho,
 * hist = sum_i h_i u_i, the consistent state of ida_engine.c.
 * Schapery's memory v_ij = (1/theta_i) int_{t0_j}^t exp(-(t - s)/theta_i) q_j(s) ds,
 * q = min(P, 0)^2, by the same recurrence with q linear on the step:
 *     v^{n+1} = e v^n + (alpha - e) q^n + (1 - alpha) q^{n+1},
 * restarted at 0 at the start of the step in which P_j turns tensile (the error of treating the
 * crossing so is O(dt^3) per crossing, since q = O(dt^2) there), at a touch and at a detachment.
 *
 * Accuracy. The recurrence is exact for P piecewise linear in time; for the true (smooth) P it is
 * the product trapezoidal rule, second order in dt. In particular a hold is not exact: the forces
 * relax like exp(-t/(theta rho)) (one term, no backing), which the linear interpolant does not
 * reproduce (the ratio per step is (e - alpha h)/(1 - alpha h)). The event functions (below) are
 * evaluated on re-solved levels, so the event times are located to round-off for the scheme; their
 * error is the scheme's, O(dt^2). Criteria that depend on delta0 alone (SLP) are linear in t on a
 * protocol piece, and the first regula falsi step lands on them to round-off.
 *
 * Events. Per pillar one event function g_j, negative before and positive after:
 *   attached:     the detachment function of ida_engine.c (law none, slp, pc, schapery);
 *   not attached: (beta c0 P_j / E - r_j)/d_s, r_j = w_j - (delta0 - f_j) the residual gap, i.e.
 *                 -r_j/d_s while the pillar is free and its own-force displacement once the LCP
 *                 presses it (a touch).
 * When a trial level at t_{n+1} has some g_j > TOL_STRICT, the first crossing in (t_n, t_{n+1}] is
 * found by the Illinois variant of regula falsi on re-solved levels (pillar by pillar, the earliest
 * linear-interpolation estimate first; a pillar that turns out to cross before the located time
 * shrinks the bracket); the state advances there and the avalanche rule of ida_engine.c runs:
 * switch the pillars within BAND of their criterion, re-solve at the same instant (dt = 0), switch
 * every pillar past its criterion, repeat.
 *
 * Steps. dt = t_s/steps_per_scale from the last landing point, clipped so that every protocol knot,
 * output time and pillar time, and the end of the run, is a landing point (rows are never
 * interpolated). Displacement control only: under force control the run is refused (use IDA). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "discrete/engine_impl.h"
#include "discrete/events.h"
#include "discrete/integrators.h"
#include "setae/contact.h"
#include "setae/error.h"
#include "util/fault.h"

#define BAND 1e-10       /* event functions within this of zero at an event are simultaneous */
#define TOL_STRICT 1e-12 /* strict violation of a criterion, relative to its scale */
#define TOL_LOC 1e-13    /* the located event function, relative to its scale */
#define LOC_MAX 80       /* regula falsi iterations per located pillar */

/* One time level: forces, histories, tips and event functions (relative to the mask they were
 * solved with). */
typedef struct {
  double *P; /* [n] force */
  double *Y; /* [m n] y_ij, term-major */
  double *V; /* [m n] Schapery v_ij (NULL unless law schapery) */
  double *w; /* [n] tip displacement w_j = (C W)_j / E */
  double *g; /* [n] event functions */
} rlevel;

typedef struct {
  setae_discrete *d;
  dproblem *pb;
  dresults *res;
  size_t n, m;
  int schap;
  rlevel cur, trial;
  double t;     /* time of cur */
  size_t piece; /* protocol piece of the steps from t */
  unsigned char *att, *state;
  double *e, *alpha;               /* [m] */
  double *hist, *Ch, *heff, *W, *gb; /* [n] work */
  double dt;                       /* nominal step */
  double cg_tol;
  size_t ns_prev;
  long steps, solves, cg_iters, products, loc_solves;
  const double *t_out;
  size_t n_out, k_out, k_pil;
} rrun;

/* ---- one time level -------------------------------------------------------------------------- */

static double delta_at(const rrun *R, double t) { return dproblem_value(R->pb, R->piece, t); }

/* e_i, alpha_i of a step dt >= 0; returns beta. */
static double level_coeffs(rrun *R, double dt) {
  const dproblem *pb = R->pb;
  double beta = pb->rho;
  for (size_t i = 0; i < R->m; i++) {
    if (dt > 0) {
      double x = dt / pb->theta[i];
      R->e[i] = exp(-x);
      R->alpha[i] = -expm1(-x) / x;
    } else {
      R->e[i] = 1;
      R->alpha[i] = 1;
    }
    beta += pb->h[i] * (1 - R->alpha[i]);
  }
  return beta;
}

/* The detachment function of attached pillar j at a level (crosses from - to + at the event;
 * events.h). */
static double detach_fn(const rrun *R, const rlevel *L, size_t j, double delta) {
  return dlaw_detach(R->pb, j, L->P[j], delta, L->V ? L->V + j : NULL, R->n, 0);
}

/* The event functions of level L at time t (delta0 = delta), beta of its solve. */
static void event_values(const rrun *R, rlevel *L, double delta, double beta) {
  const dproblem *pb = R->pb;
  for (size_t j = 0; j < R->n; j++) {
    if (R->att[j]) L->g[j] = detach_fn(R, L, j, delta);
    else if (!isfinite(pb->f[j])) L->g[j] = -1;
    else {
      double r = L->w[j] - (delta - pb->f[j]);
      L->g[j] = (beta * pb->c0 * L->P[j] / pb->E - r) / pb->d_s;
    }
  }
}

static int product(rrun *R, const double *x, double *y) {
  R->products++;
  return setae_toeplitz_apply(R->pb->plan, x, y);
}

/* Solves the level at t1 = t + dt from `from` (at t) on the current mask into `to`. */
static int level_solve(rrun *R, const rlevel *from, double dt, double t1, rlevel *to) {
  const dproblem *pb = R->pb;
  size_t n = R->n, m = R->m;
  double beta = level_coeffs(R, dt);
  for (size_t k = 0; k < n; k++) {
    double s = 0;
    for (size_t i = 0; i < m; i++)
      s -= pb->h[i] * (R->e[i] * from->Y[i * n + k] - R->alpha[i] * from->P[k]);
    R->hist[k] = s;
  }
  int st = product(R, R->hist, R->Ch);
  if (st != SETAE_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the history product at t = %.17g failed (%s)", t1,
             setae_strerror(st));
    return st;
  }
  double delta = delta_at(R, t1), hfin = 0;
  for (size_t k = 0; k < n; k++) {
    if (!isfinite(pb->f[k])) continue;
    R->heff[k] = delta - pb->f[k] - R->Ch[k] / pb->E;
    if (fabs(R->heff[k]) > hfin) hfin = fabs(R->heff[k]);
  }
  /* a pillar the punch does not cover: a gap far below any other, so that it stays free */
  for (size_t k = 0; k < n; k++)
    if (!isfinite(pb->f[k])) R->heff[k] = -(2 * hfin + pb->d_s);
  memcpy(to->P, from->P, n * sizeof *to->P); /* the warm start */
  setae_contact_stats cs;
  if (pb->dense)
    st = setae_contact_solve_dense(pb->plan, n, beta / pb->E, R->heff, R->att, to->P, &cs);
  else {
    setae_contact_options opt = {R->cg_tol, 0};
    st = setae_contact_solve(pb->plan, n, beta / pb->E, R->heff, R->att, &opt, to->P, &cs);
    R->cg_iters += (long)cs.iterations;
  }
  R->solves++;
  R->products += (long)cs.products;
  if (st != SETAE_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the contact solve of the level at t = %.17g failed: %s",
             t1, cs.msg[0] ? cs.msg : setae_strerror(st));
    return st;
  }
  for (size_t i = 0; i < m; i++)
    for (size_t k = 0; k < n; k++)
      to->Y[i * n + k] =
          R->e[i] * from->Y[i * n + k] + R->alpha[i] * (to->P[k] - from->P[k]);
  if (R->schap)
    for (size_t k = 0; k < n; k++) {
      double p0 = from->P[k], p1 = to->P[k];
      double q0 = p0 < 0 ? p0 * p0 : 0, q1 = p1 < 0 ? p1 * p1 : 0;
      int restart = !R->att[k] || (p0 >= 0 && p1 < 0);
      for (size_t i = 0; i < m; i++) {
        double v0 = restart ? 0 : from->V[i * n + k];
        to->V[i * n + k] = R->att[k] ? R->e[i] * v0 + (R->alpha[i] - R->e[i]) * q0 +
                                           (1 - R->alpha[i]) * q1
                                     : 0;
      }
    }
  for (size_t k = 0; k < n; k++) R->W[k] = beta * to->P[k] + R->hist[k];
  st = product(R, R->W, to->w);
  if (st != SETAE_OK) {
    snprintf(R->d->msg, sizeof R->d->msg, "the tip product at t = %.17g failed (%s)", t1,
             setae_strerror(st));
    return st;
  }
  for (size_t k = 0; k < n; k++) {
    to->w[k] /= pb->E;
    if (!isfinite(to->P[k]) || !isfinite(to->w[k])) {
      snprintf(R->d->msg, sizeof R->d->msg, "non-finite pillar force or tip at t = %.17g", t1);
      return SETAE_ERR_SOLVER;
    }
  }
  event_values(R, to, delta, beta);
  return SETAE_OK;
}

/* The trial level becomes the current one at time t. */
static void commit(rrun *R, double t) {
  rlevel tmp = R->cur;
  R->cur = R->trial;
  R->trial = tmp;
  R->t = t;
}

/* ---- output --------------------------------------------------------------------------------- */

static void row_values(const rrun *R, double *delta, double *a, double *Q, size_t *natt) {
  dres_row_stats(R->pb, R->cur.P, R->att, Q, a, natt);
  *delta = delta_at(R, R->t);
}

static int emit_row(rrun *R, double t, int is_event) {
  if (is_event && !R->d->event_rows) return SETAE_OK;
  double delta, a, Q;
  size_t na;
  row_values(R, &delta, &a, &Q, &na);
  return dres_row(R->res, t, delta, a, Q, na, is_event);
}

/* Rows and pillar snapshots at the requested times <= t (all landing points, so exact). */
static int emit_until(rrun *R) {
  setae_discrete *d = R->d;
  while (R->k_out < R->n_out && R->t_out[R->k_out] <= R->t) {
    int st = emit_row(R, R->t_out[R->k_out], 0);
    if (st != SETAE_OK) return st;
    R->k_out++;
  }
  while (R->k_pil < d->n_pil && d->t_pil[R->k_pil] <= R->t) {
    int st = dres_pillars(R->res, R->pb, d->t_pil[R->k_pil], R->cur.P, R->cur.w, R->state);
    if (st != SETAE_OK) return st;
    R->k_pil++;
  }
  return SETAE_OK;
}

static void q_candidate(rrun *R) {
  double dl, a, Q;
  size_t na;
  row_values(R, &dl, &a, &Q, &na);
  dsum_q_candidate(&R->res->S, R->pb, R->t, Q, dl);
}

static void record_tm(rrun *R) {
  setae_discrete_summary *S = &R->res->S;
  double dl, a, Q;
  size_t na;
  row_values(R, &dl, &a, &Q, &na);
  S->t_m = R->t;
  S->delta_m = dl;
  S->Q_m = Q;
}

/* ---- events --------------------------------------------------------------------------------- */

static void attach(rrun *R, size_t j) {
  R->att[j] = 1;
  R->state[j] = SETAE_PILLAR_ATTACHED;
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) R->cur.V[i * R->n + j] = 0;
}

/* The force falls to 0 through the next (zero-length) level: the jump enters y with alpha = 1. */
static void detach(rrun *R, size_t j) {
  R->att[j] = 0;
  R->state[j] = SETAE_PILLAR_DETACHED;
  if (R->schap)
    for (size_t i = 0; i < R->m; i++) R->cur.V[i * R->n + j] = 0;
}

/* Resolves the set at the current instant: round 0 switches every pillar within BAND of its
 * criterion (not at the initial instant), then re-solves (dt = 0) and switches every pillar past
 * its criterion, until none is. Counts the event (as ida_engine.c's resolve). */
static int resolve(rrun *R, int initial) {
  const dproblem *pb = R->pb;
  setae_discrete_summary *S = &R->res->S;
  size_t n = R->n, ntouch, ndet, best = (size_t)-1, fails = 0;
  /* the set before the instant (for the net counts) and the switches of each pillar in it */
  unsigned char *before = setae_malloc(2 * n), *nsw = before ? before + n : NULL;
  if (!before) {
    snprintf(R->d->msg, sizeof R->d->msg, "out of memory for the avalanche of %zu pillars", n);
    return SETAE_ERR_NOMEM;
  }
  memcpy(before, R->att, n);
  memset(nsw, 0, n);
  dres_av_begin(R->res, pb, R->cur.P, R->att);
  if (!initial)
    for (size_t j = 0; j < n; j++) {
      if (!(R->cur.g[j] > -BAND)) continue;
      if (R->att[j]) detach(R, j);
      else if (isfinite(pb->f[j])) attach(R, j);
    }
  int st = SETAE_OK;
  for (size_t round = 0;; round++) {
    if (round > 10 * n + 100) {
      snprintf(R->d->msg, sizeof R->d->msg,
               "the avalanche at t = %.17g did not settle after %zu rounds", R->t, round);
      st = SETAE_ERR_SOLVER;
      break;
    }
    st = level_solve(R, &R->cur, 0, R->t, &R->trial);
    if (st != SETAE_OK) break;
    commit(R, R->t);
    /* as ida_engine.c: every pillar past its criterion switches; one at a time (Murty's rule)
     * when their number fails to fall three rounds in a row; a pillar that has switched twice
     * at this instant keeps its state */
    size_t viol = 0, last = n;
    for (size_t j = 0; j < n; j++)
      if (R->cur.g[j] > TOL_STRICT && nsw[j] < 2 && (R->att[j] || isfinite(pb->f[j]))) {
        viol++;
        last = j;
      }
    if (!viol) break;
    size_t only = dav_murty(viol, last, &best, &fails);
    for (size_t j = 0; j < n; j++) {
      if (!(R->cur.g[j] > TOL_STRICT) || nsw[j] >= 2 || (only != (size_t)-1 && j != only))
        continue;
      if (R->att[j]) {
        detach(R, j);
        nsw[j]++;
      } else if (isfinite(pb->f[j])) {
        attach(R, j);
        nsw[j]++;
      }
    }
  }
  dav_net(n, before, R->att, &ntouch, &ndet);
  free(before);
  if (st != SETAE_OK) return st;
  size_t ns = 0;
  for (size_t j = 0; j < n; j++) ns += R->att[j];
  {
    double dl, a, Q;
    size_t na;
    row_values(R, &dl, &a, &Q, &na);
    dsum_reach(S, R->pb, R->att);
    dsum_event(S, R->t, ns, &R->ns_prev, ntouch, ndet, delta_at(R, R->t), Q);
    st = dres_avalanche(R->res, pb, R->t, delta_at(R, R->t), Q, R->att);
  }
  return st;
}

/* Locates the first crossing in (t, t1], given the trial level at t1 with some g_j > TOL_STRICT.
 * Leaves the level at the located time in trial and the time in *tev (== R->t: an event at the
 * current instant, nothing to commit). */
static int locate(rrun *R, double t1, double *tev) {
  size_t n = R->n;
  double a = R->t, b = t1;
  double *gA = R->cur.g, *gB = R->gb;
  memcpy(gB, R->trial.g, n * sizeof *gB);
  double tiny = 1e-15 * fmax(fabs(a), R->pb->t_s);
  for (size_t outer = 0; outer <= n + 5; outer++) {
    /* the earliest estimate of a crossing by linear interpolation */
    size_t k = n;
    double tk = INFINITY;
    for (size_t j = 0; j < n; j++) {
      if (!(gB[j] > TOL_STRICT)) continue;
      double tj = gA[j] < 0 ? a + (b - a) * (-gA[j]) / (gB[j] - gA[j]) : a;
      if (tj < tk) {
        tk = tj;
        k = j;
      }
    }
    if (k == n) break; /* cannot happen: b has a violation */
    if (!(gA[k] < 0) || tk - a <= tiny) {
      *tev = a; /* at the criterion already: an event now */
      return SETAE_OK;
    }
    /* Illinois on g_k over [a, b] */
    double lo = a, glo = gA[k], hi = b, ghi = gB[k], tau = b;
    int side = 0, at_hi = 0;
    for (int it = 0; it < LOC_MAX; it++) {
      tau = (lo * ghi - hi * glo) / (ghi - glo);
      if (!(tau > lo && tau < hi)) tau = 0.5 * (lo + hi);
      int st = level_solve(R, &R->cur, tau - a, tau, &R->trial);
      R->loc_solves++;
      if (st != SETAE_OK) return st;
      double gk = R->trial.g[k];
      at_hi = 0;
      if (fabs(gk) <= TOL_LOC) break;
      if (gk > 0) {
        hi = tau;
        ghi = gk;
        if (side == 1) glo *= 0.5;
        side = 1;
        at_hi = 1;
      } else {
        lo = tau;
        glo = gk;
        if (side == -1) ghi *= 0.5;
        side = -1;
      }
      if (hi - lo <= tiny) break;
    }
    if (R->trial.g[k] < -BAND) { /* not converged from below: take the right end */
      tau = hi;
      if (!at_hi) {
        int st = level_solve(R, &R->cur, tau - a, tau, &R->trial);
        R->loc_solves++;
        if (st != SETAE_OK) return st;
      }
    }
    /* did another pillar cross before tau? then the bracket shrinks to [a, tau] */
    int other = 0;
    for (size_t j = 0; j < n; j++)
      if (j != k && R->trial.g[j] > TOL_STRICT) other = 1;
    if (!other) {
      *tev = tau;
      return SETAE_OK;
    }
    b = tau;
    memcpy(gB, R->trial.g, n * sizeof *gB);
  }
  snprintf(R->d->msg, sizeof R->d->msg, "the event in (%.17g, %.17g] could not be located", a, t1);
  return SETAE_ERR_SOLVER;
}

/* One step from t to t1: the trial level, and the first event inside it if there is one. On
 * return cur is at the new time and *event says whether an event is there. */
static int advance(rrun *R, double t1, int *event) {
  *event = 0;
  int st = level_solve(R, &R->cur, t1 - R->t, t1, &R->trial);
  if (st != SETAE_OK) return st;
  int viol = 0;
  for (size_t j = 0; j < R->n; j++) viol |= R->trial.g[j] > TOL_STRICT;
  if (!viol) {
    commit(R, t1);
    return SETAE_OK;
  }
  double tev;
  st = locate(R, t1, &tev);
  if (st != SETAE_OK) return st;
  if (tev > R->t) commit(R, tev);
  *event = 1;
  return SETAE_OK;
}

/* ---- set-up and driver ----------------------------------------------------------------------- */

static void free_run(rrun *R) {
  rlevel *ls[] = {&R->cur, &R->trial};
  for (size_t q = 0; q < 2; q++) {
    free(ls[q]->P);
    free(ls[q]->Y);
    free(ls[q]->V);
    free(ls[q]->w);
    free(ls[q]->g);
  }
  free(R->att);
  free(R->state);
  free(R->e);
  free(R->alpha);
  free(R->hist);
  free(R->Ch);
  free(R->heff);
  free(R->W);
  free(R->gb);
}

static int alloc_level(rlevel *L, size_t n, size_t m, int schap) {
  size_t mn = m > 0 && n > 0 ? m * n : 1;
  L->P = setae_calloc(n, sizeof(double));
  L->Y = setae_calloc(mn, sizeof(double));
  L->V = schap ? setae_calloc(mn, sizeof(double)) : NULL;
  L->w = setae_calloc(n, sizeof(double));
  L->g = setae_calloc(n, sizeof(double));
  return L->P && L->Y && (L->V || !schap) && L->w && L->g ? SETAE_OK : SETAE_ERR_NOMEM;
}

static int setup(rrun *R, setae_discrete *d, const double *t_out, size_t n_out) {
  dproblem *pb = &d->pb;
  R->d = d;
  R->pb = pb;
  R->res = &d->res;
  R->t_out = t_out;
  R->n_out = n_out;
  R->n = pb->n;
  R->m = pb->m;
  R->schap = pb->law == SETAE_ADHESION_SCHAPERY;
  R->dt = pb->t_s / d->steps_per_scale;
  d->res.S.dt = R->dt;
  d->res.S.steps_per_scale = d->steps_per_scale;
  R->cg_tol = fmax(1e-13, fmin(1e-10, 1e-4 * d->rtol));
  size_t n = R->n, m = R->m ? R->m : 1;
  if (alloc_level(&R->cur, n, R->m, R->schap) != SETAE_OK ||
      alloc_level(&R->trial, n, R->m, R->schap) != SETAE_OK)
    return SETAE_ERR_NOMEM;
  R->att = setae_calloc(n, 1);
  R->state = setae_calloc(n, 1);
  R->e = setae_malloc(m * sizeof(double));
  R->alpha = setae_malloc(m * sizeof(double));
  R->hist = setae_malloc(n * sizeof(double));
  R->Ch = setae_malloc(n * sizeof(double));
  R->heff = setae_malloc(n * sizeof(double));
  R->W = setae_malloc(n * sizeof(double));
  R->gb = setae_malloc(n * sizeof(double));
  if (!R->att || !R->state || !R->e || !R->alpha || !R->hist || !R->Ch || !R->heff || !R->W ||
      !R->gb)
    return SETAE_ERR_NOMEM;
  return SETAE_OK;
}

/* The state at 0+, as ida_engine.c: the non-adhesive contact of the step (the zero-length level
 * from rest is the LCP with every pillar free, so the pillars it presses are those in contact),
 * plus, on a ramp from 0, the pillars the punch just reaches (with P = 0); a pillar bonds only
 * once it has touched. */
static int initial(rrun *R) {
  dproblem *pb = R->pb;
  R->piece = 0;
  R->t = 0;
  double v0 = dproblem_value(pb, 0, 0), r0 = dproblem_rate(pb, 0);
  for (size_t j = 0; j < R->n; j++) {
    double h = v0 - pb->f[j];
    if (fabs(h) <= TOL_STRICT * pb->d_s && r0 > 0) attach(R, j);
  }
  int st = resolve(R, 1);
  setae_discrete_summary *S = &R->res->S; /* the initial contact is not an event */
  S->touch_events = S->detach_events = S->largest_avalanche = 0;
  S->t_inc = S->delta_inc = S->Q_inc = S->t_end = S->delta_end = NAN;
  return st;
}

/* The next landing point after t: t + dt, clipped to the next knot, output time, pillar time and
 * the end of the run. Sets *knot when it is a protocol knot. */
static double next_landing(const rrun *R, int *knot) {
  const dproblem *pb = R->pb;
  double t = R->t, t1 = t + R->dt;
  *knot = 0;
  size_t nk = setae_protocol_nknots(pb->prot);
  const double *tk = setae_protocol_knot_times(pb->prot);
  for (size_t k = 0; k < nk; k++)
    if (tk[k] > t) {
      if (tk[k] <= t1) {
        t1 = tk[k];
        *knot = 1;
      }
      break;
    }
  for (size_t k = R->k_out; k < R->n_out; k++)
    if (R->t_out[k] > t) {
      if (R->t_out[k] < t1) {
        t1 = R->t_out[k];
        *knot = 0;
      }
      break;
    }
  for (size_t k = R->k_pil; k < R->d->n_pil; k++)
    if (R->d->t_pil[k] > t) {
      if (R->d->t_pil[k] < t1) {
        t1 = R->d->t_pil[k];
        *knot = 0;
      }
      break;
    }
  if (pb->t_run_end < t1) {
    t1 = pb->t_run_end;
    *knot = 0;
  }
  return t1;
}

static size_t n_attached(const rrun *R) {
  size_t ns = 0;
  for (size_t j = 0; j < R->n; j++) ns += R->att[j];
  return ns;
}

/* The main loop: steps, events and breakpoints until the run's end (tables), or the full
 * detachment after t_m (step-hold-retract). */
static int run_steps(rrun *R) {
  setae_discrete *d = R->d;
  dproblem *pb = R->pb;
  setae_discrete_summary *S = &R->res->S;
  int st = SETAE_OK;
  while (st == SETAE_OK) {
    if (R->t >= pb->t_run_end) break;
    if (pb->shr && R->t >= pb->t_unload && n_attached(R) == 0) break;
    if (R->steps >= d->max_steps) {
      snprintf(d->msg, sizeof d->msg,
               "the recurrence reached the step cap (%ld steps) at t = %.17g: raise "
               "max_steps or lower steps_per_scale",
               d->max_steps, R->t);
      return SETAE_ERR_SOLVER;
    }
    int knot, event;
    double t1 = next_landing(R, &knot);
    st = advance(R, t1, &event);
    if (st != SETAE_OK) break;
    R->steps++;
    if (R->t < t1) knot = 0;
    st = emit_until(R);
    if (st != SETAE_OK) break;
    q_candidate(R);
    if (knot) {
      if (R->t == pb->t_unload) record_tm(R);
      R->piece = setae_protocol_segment(pb->prot, R->t);
      st = emit_row(R, R->t, 1);
    }
    if (st == SETAE_OK && event) {
      st = emit_row(R, R->t, 1);
      if (st == SETAE_OK) st = resolve(R, 0);
      if (st == SETAE_OK) st = emit_row(R, R->t, 1);
    }
  }
  if (st == SETAE_OK) {
    if (R->t == pb->t_unload && isnan(S->t_m)) record_tm(R);
    st = emit_row(R, R->t, 1);
  }
  return st;
}

int dsolve_recurrence(setae_discrete *d, const double *t_out, size_t n_out) {
  d->msg[0] = '\0';
  if (d->pb.control == SETAE_CONTROL_FORCE) {
    snprintf(d->msg, sizeof d->msg,
             "the recurrence integrator runs displacement control only; under force control "
             "use the IDA integrator (setae_discrete_set_method SETAE_DISCRETE_IDA)");
    return SETAE_ERR_UNSUPPORTED;
  }
  rrun R;
  memset(&R, 0, sizeof R);
  int st = setup(&R, d, t_out, n_out);
  if (st != SETAE_OK) {
    snprintf(d->msg, sizeof d->msg, "out of memory for %zu pillars", d->pb.n);
    free_run(&R);
    return st;
  }
  setae_discrete_summary *S = &R.res->S;
  st = initial(&R);
  if (st == SETAE_OK) st = emit_until(&R);
  if (st == SETAE_OK) st = run_steps(&R);
  if (st == SETAE_OK) {
    S->detached = n_attached(&R) == 0;
    if (!S->detached) S->t_end = S->delta_end = NAN;
    S->t_last = R.t;
    S->steps = R.steps;
    S->root_evals = R.loc_solves;
    S->lin_solves = R.solves;
    S->krylov_iters = R.cg_iters;
    S->products = R.products;
    S->unknowns = R.n * (1 + R.m * (R.schap ? 2 : 1));
  }
  if (st != SETAE_OK && !d->msg[0])
    snprintf(d->msg, sizeof d->msg, "the recurrence stopped at t = %.17g: %s", R.t,
             setae_strerror(st));
  free_run(&R);
  return st;
}
