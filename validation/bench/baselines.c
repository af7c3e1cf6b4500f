/* baselines.c: the two benchmark baselines of baselines.h (not part of libsetae).
 *
 * Both treat the step-hold-retract scene of baselines.h: delta0 = delta00 on (0, t_m],
 * delta00 - V (t - t_m) after. Every point v = r^2 <= s_m = a_m^2 = 2 R delta00 entered the
 * contact at 0+, so its reduced pressure is p(v,t) = J(t) - Psi(t) v/(2R), with
 * J(t) = int_{0-}^t Psi(t-u) d delta0(u) = delta00 Psi(t) - V int_{t_m}^t Psi(t-u) du, and
 * Q/(pi k_inf) = s J - s^2 Psi/(4R) (eqs. 3-4). The unloading laws (SLP, Schapery) and the events
 * (t_inc, pull-off = global minimum of Q on [t_m, t_end], t_end) are those of setae.
 *
 * bl_volterra: uniform grid t_j = j h. At every step the hereditary integral is a direct
 *   trapezoidal sum over all past grid points (nodes t_m, the grid points after t_m, t_j), and the
 *   Schapery memory integral G(v,t_j) = rho p^2 + int_{t0(v)}^{t_j} Phi'(t_j-u) p(v,u)^2 du a
 *   direct trapezoidal sum over the stored history J_k, Psi_k (p(v,t_k) = J_k - Psi_k v/(2R)),
 *   with t0(v) by linear interpolation of the sign change of p(v,.). The kernels are tabulated by
 *   lag once (Psi(l h), Phi'(l h), the grid is uniform); rhs_evals counts every kernel value that
 *   enters one of the sums (O(N^2) in total), plus the few off-grid kernel evaluations.
 *   s_j from the active condition (Brent on G(s,t_j) = pc^2 for Schapery). Events by linear
 *   interpolation of their condition between grid points (SLP: delta0 - a_m^2/(2R) + dl_max and
 *   s; Schapery: pc^2 - G(a_m^2,t) and pc^2 - G(0,t)); Q(t_inc) from a direct trapezoidal sum at
 *   t_inc. Q_off: the smallest of Q(t_m), Q(t_inc) and the grid values on [t_m, t_end], the grid
 *   minimum refined by the parabola through three neighbouring points of the same smooth branch.
 *   Outputs by linear interpolation of Q and s = a^2 (a = sqrt(s)) between the grid points and
 *   the event points t_m, t_inc, t_end.
 *
 * bl_explicit: GSL rk8pd, gsl_odeiv2_evolve with gsl_odeiv2_control_standard_new(rtol, rtol, 1, 0)
 *   on the variables divided by their scales (so atol = rtol x scale per variable). Variables:
 *   X_i, M_i (setae's, see src/lib/solver.h) and for Schapery the moments P_k, L_k, N_ki of
 *   src/lib/model.h. s from the active condition inside the right-hand side (Brent on
 *   G(s,t) = pc^2 for Schapery, G through the moments). s' (needed by M_i') is -G_t/G_s with both
 *   partial derivatives in closed form through the moments: G_t = 2 rho p p_t +
 *   sum_k (h_k/theta_k) (p^2 - M2_k/theta_k) and G_s from d/dv of the moment expression (the t0
 *   dependence drops out since p(v,t0) = 0). The edge history t0(v) is found in the stored
 *   accepted-step history (t, full state) by binary search on the sign of p(v, t_k) and linear
 *   interpolation between the bracketing points. With BL_T0_REFINE = 0 (the literal scheme) the
 *   moments at t0 are linearly interpolated too, which limits the accuracy to O(H^2) in the step
 *   size H; with BL_T0_REFINE = 1 (default) the linear guess is refined by Newton, each iterate
 *   being one rk8pd step (gsl_odeiv2_step_apply) of the s-independent subsystem X_i from the
 *   stored point t_a below t0, which also carries int_{t_a}^{t0} e^{-(t0-u)/theta} p^2 du and its
 *   v-derivative; the memory integral is then the moment expression from the stored point t_a
 *   minus that piece, accurate to the integrator's tolerance.
 *   Phases: loading to t_m, pinned, receding (restart at t_m and t_inc). Events t_inc, dQ/dt = 0
 *   (rising: local minimum of Q) and t_end (SLP: s = 0, Schapery: G(0,t) = pc^2) by bisection, each
 *   midpoint re-integrated from the last accepted point, until the interval is below 1e-14
 *   relative (at most 60 halvings). Outputs by re-integration from the last accepted point.
 *   steps counts the accepted steps of the main integration, rhs_evals every call of the
 *   right-hand side (main integration, re-integrations, event functions); the cost of one
 *   Schapery right-hand side includes its Brent solve and t0 lookups (not counted separately).
 *
 * Both: outputs are Q = a = 0 at t <= 0 (as setae/exact.h) and after t_end, NaN past t_final;
 * events not reached are NaN; on any failure status != 0, msg says why (naming the GSL status)
 * and every result is NaN. GSL's error handler is off inside both functions and restored. */
#include "baselines.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_odeiv2.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef BL_T0_REFINE
#define BL_T0_REFINE 1
#endif

/* step budget of the explicit method; bl_set_max_steps changes it (default 1e7) */
static long BL_MAX_STEPS = 10000000L;
void bl_set_max_steps(long n) { BL_MAX_STEPS = n > 0 ? n : 10000000L; }

/* ------------------------------------------------------------------------------------------ */
/* common */

static double bl_psi(const bl_scene *sc, double t) {
  double v = 1.0;
  for (size_t i = 0; i < sc->n; i++) v += sc->g[i] * exp(-t / sc->tau[i]);
  return v;
}

static double bl_phid(const bl_scene *sc, double t) {
  double v = 0.0;
  for (size_t k = 0; k < sc->n; k++) v += sc->h[k] / sc->theta[k] * exp(-t / sc->theta[k]);
  return v;
}

static void bl_res_init(bl_result *res) {
  res->t_inc = res->Q_off = res->t_end = NAN;
  for (size_t k = 0; k < res->nout; k++) {
    if (res->Q) res->Q[k] = NAN;
    if (res->a) res->a[k] = NAN;
  }
  res->steps = 0;
  res->rhs_evals = 0;
  res->status = 0;
  res->msg[0] = '\0';
}

/* marks the result failed: events and outputs NaN */
static void bl_fail(bl_result *res, int status, const char *msg) {
  res->t_inc = res->Q_off = res->t_end = NAN;
  for (size_t k = 0; k < res->nout; k++) {
    if (res->Q) res->Q[k] = NAN;
    if (res->a) res->a[k] = NAN;
  }
  res->status = status ? status : -1;
  snprintf(res->msg, sizeof res->msg, "%s", msg);
}

static int bl_check_scene(const bl_scene *sc, double t_final, bl_result *res) {
  if (!res) return 1;
  if (!sc || (res->nout && (!res->tout || !res->Q || !res->a))) {
    bl_fail(res, -1, "invalid arguments (NULL scene or output arrays)");
    return 1;
  }
  int ok = isfinite(sc->k_inf) && sc->k_inf > 0 && isfinite(sc->R) && sc->R > 0 &&
           isfinite(sc->delta00) && sc->delta00 > 0 && isfinite(sc->t_m) && sc->t_m > 0 &&
           isfinite(sc->V) && sc->V > 0 && isfinite(t_final) && t_final > 0 &&
           isfinite(sc->rho) && sc->rho > 0 && sc->rho <= 1;
  if (ok && sc->n && (!sc->g || !sc->tau)) ok = 0;
  for (size_t i = 0; ok && i < sc->n; i++)
    if (!(sc->g[i] >= 0 && isfinite(sc->g[i]) && sc->tau[i] > 0 && isfinite(sc->tau[i]))) ok = 0;
  if (ok && sc->schapery) {
    if (!(sc->p_c > 0 && isfinite(sc->p_c))) ok = 0;
    if (ok && sc->n && (!sc->h || !sc->theta)) ok = 0;
    for (size_t k = 0; ok && k < sc->n; k++)
      if (!(sc->h[k] >= 0 && isfinite(sc->h[k]) && sc->theta[k] > 0 && isfinite(sc->theta[k])))
        ok = 0;
  } else if (ok && !(sc->dl_max >= 0 && isfinite(sc->dl_max))) {
    ok = 0;
  }
  if (!ok) {
    bl_fail(res, -1, "invalid scene parameters");
    return 1;
  }
  return 0;
}

/* one Brent solve of f on [lo, hi] (f(lo), f(hi) of opposite signs, checked by the caller) */
static int bl_brent(gsl_root_fsolver *sv, gsl_function *F, double lo, double hi, double epsabs,
                    double *root) {
  if (gsl_root_fsolver_set(sv, F, lo, hi) != GSL_SUCCESS) return 1;
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
    if (gsl_root_fsolver_iterate(sv) != GSL_SUCCESS) return 1;
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(sv), gsl_root_fsolver_x_upper(sv),
                                    epsabs, 4e-16);
  }
  *root = gsl_root_fsolver_root(sv);
  return isfinite(*root) ? 0 : 1;
}

/* ------------------------------------------------------------------------------------------ */
/* bl_volterra */

typedef struct {
  const bl_scene *sc;
  size_t N, jm; /* jm: last grid index at or before t_m */
  double h, tm, twoR, pc2;
  double *psil, *phil; /* Psi(l h), Phi'(l h) */
  double *J, *Ps;      /* J(t_k), Psi(t_k) */
  double Jm, Psm;      /* at t_m */
  long kev;            /* kernel values used */
  size_t j;            /* step of the current G evaluations */
} vctx;

/* int_{t_m}^{t_j} Psi(t_j - u) du, trapezoidal rule on the nodes t_m, t_{jm+1}, ..., t_j */
static double v_hered(vctx *c, size_t j) {
  const size_t j1 = c->jm + 1;
  const double d = (double)j1 * c->h - c->tm; /* first (partial) interval, in (0, h] */
  const double tj = (double)j * c->h;
  double I = 0.5 * d * (bl_psi(c->sc, tj - c->tm) + c->psil[j - j1]);
  if (j > j1) {
    double sum = 0.5 * (c->psil[j - j1] + c->psil[0]);
    for (size_t k = j1 + 1; k < j; k++) sum += c->psil[j - k];
    I += c->h * sum;
  }
  c->kev += (long)(j - j1 + 2);
  return I;
}

/* the same integral at an arbitrary time T > t_m (nodes t_m, the grid points in (t_m, T), T),
 * the kernel evaluated directly at the off-grid lags */
static double v_hered_at(vctx *c, double T) {
  double pt = c->tm, pf = bl_psi(c->sc, T - c->tm), I = 0;
  for (size_t k = c->jm + 1; (double)k * c->h < T; k++) {
    const double tk = (double)k * c->h, f = bl_psi(c->sc, T - tk);
    I += 0.5 * (tk - pt) * (pf + f);
    pt = tk;
    pf = f;
    c->kev++;
  }
  I += 0.5 * (T - pt) * (pf + bl_psi(c->sc, 0.0));
  c->kev += 2;
  return I;
}

/* Schapery G(v, t_j) (reduced, / k_inf^2) from the stored history, j > jm */
static double v_G(vctx *c, size_t j, double v) {
  const bl_scene *sc = c->sc;
  const double w = v / c->twoR, h = c->h;
  const double *J = c->J, *Ps = c->Ps, *phil = c->phil;
  const double pj = J[j] - Ps[j] * w;
  if (!(pj < 0)) return 0.0; /* still in compression: the criterion does not apply */
  /* p(v, t_k) decreases in k after t_m: first k in [jm+1, j] with p < 0 */
  size_t lo = c->jm + 1, hi = j;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (J[mid] - Ps[mid] * w < 0)
      hi = mid;
    else
      lo = mid + 1;
  }
  const size_t k0 = lo;
  double tp, pp;
  if (k0 == c->jm + 1) {
    tp = c->tm;
    pp = c->Jm - c->Psm * w;
  } else {
    tp = (double)(k0 - 1) * h;
    pp = J[k0 - 1] - Ps[k0 - 1] * w;
  }
  const double tk0 = (double)k0 * h, pk0 = J[k0] - Ps[k0] * w;
  double I = 0;
  double t0 = tp;
  if (pp > 0)
    t0 = tp + (tk0 - tp) * pp / (pp - pk0); /* linear interpolation of the sign change */
  else if (pp < 0) {                        /* v > a_m^2: tensile from t_m on */
    I += 0.5 * (tk0 - t0) * bl_phid(sc, (double)j * h - t0) * pp * pp;
    c->kev++;
  }
  /* trapezoid on the nodes t0 (p = 0), t_k0, ..., t_j */
  double sum = 0;
  for (size_t k = k0; k <= j; k++) {
    const double p = J[k] - Ps[k] * w;
    sum += phil[j - k] * p * p;
  }
  const double fk0 = phil[j - k0] * pk0 * pk0, fj = phil[0] * pj * pj;
  I += 0.5 * (tk0 - t0) * fk0 + h * (sum - 0.5 * (fk0 + fj));
  c->kev += (long)(j - k0 + 1);
  return sc->rho * pj * pj + I;
}

static double v_G_fn(double s, void *params) {
  vctx *c = params;
  return v_G(c, c->j, s) / c->pc2 - 1.0;
}

/* vertex of the parabola through (t_a,q_a), (t_a+h,q_b), (t_a+2h,q_c): 0 if not convex */
static int v_parabola(double ta, double h, double qa, double qb, double qc, double *tv, double *qv) {
  const double curv = qa - 2 * qb + qc;
  if (!(curv > 0)) return 0;
  const double x = 0.5 * h * (qa - qc) / curv; /* offset from the middle point */
  *tv = ta + h + x;
  *qv = qb - (qc - qa) * (qc - qa) / (8 * curv);
  return 1;
}

/* The start of a baseline run: GSL's error handler off (restored by the caller on every return,
 * or here when the run cannot start), the result cleared and the scene checked. 1: do not run. */
static int bl_begin(const bl_scene *sc, double t_final, bl_result *res, gsl_error_handler_t **old) {
  *old = gsl_set_error_handler_off();
  if (!res) {
    gsl_set_error_handler(*old);
    return 1;
  }
  bl_res_init(res);
  if (bl_check_scene(sc, t_final, res)) {
    gsl_set_error_handler(*old);
    return 1;
  }
  return 0;
}

void bl_volterra(const bl_scene *sc, size_t N, double t_final, bl_result *res) {
  gsl_error_handler_t *old;
  if (bl_begin(sc, t_final, res, &old)) return;
  if (N < 2) {
    bl_fail(res, -1, "bl_volterra: N < 2");
    gsl_set_error_handler(old);
    return;
  }
  vctx c;
  memset(&c, 0, sizeof c);
  c.sc = sc;
  c.N = N;
  c.h = t_final / (double)N;
  c.tm = sc->t_m;
  c.twoR = 2 * sc->R;
  c.pc2 = sc->schapery ? (sc->p_c / sc->k_inf) * (sc->p_c / sc->k_inf) : 0;
  const double h = c.h, sm = c.twoR * sc->delta00, pk = M_PI * sc->k_inf;
  {
    double r = c.tm / h * (1 + 1e-12);
    c.jm = r >= (double)N ? N : (size_t)floor(r);
  }
  c.psil = malloc((N + 1) * sizeof *c.psil);
  c.phil = malloc((N + 1) * sizeof *c.phil);
  c.J = malloc((N + 1) * sizeof *c.J);
  c.Ps = malloc((N + 1) * sizeof *c.Ps);
  double *S = malloc((N + 1) * sizeof *S), *Q = malloc((N + 1) * sizeof *Q);
  int *br = malloc((N + 1) * sizeof *br); /* branch: 0 loading, 1 pinned, 2 receding, 3 off */
  gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!c.psil || !c.phil || !c.J || !c.Ps || !S || !Q || !br || !sv) {
    bl_fail(res, -1, "bl_volterra: out of memory");
    goto done;
  }
  for (size_t l = 0; l <= N; l++) {
    c.psil[l] = bl_psi(sc, (double)l * h);
    c.phil[l] = sc->schapery ? bl_phid(sc, (double)l * h) : 0.0;
  }
  c.Psm = bl_psi(sc, c.tm);
  c.Jm = sc->delta00 * c.Psm;
  const double Q_m = pk * sc->R * sc->delta00 * sc->delta00 * c.Psm;

  int phase = 0;
  double t_inc = NAN, Q_inc = NAN, t_end = NAN;
  double cprev = NAN, tprev = NAN; /* condition at the previous node */
  size_t jlast = N;                /* last grid point computed as attached */
  gsl_function F = {v_G_fn, &c};
  for (size_t j = 0; j <= N; j++) {
    const double t = (double)j * h;
    c.Ps[j] = c.psil[j];
    if (phase == 3) {
      c.J[j] = NAN;
      S[j] = 0;
      Q[j] = 0;
      br[j] = 3;
      continue;
    }
    if (j <= c.jm) { /* loading: the step at 0+ only */
      c.J[j] = sc->delta00 * c.Ps[j];
      c.kev++;
      S[j] = sm;
      Q[j] = pk * (sm * c.J[j] - sm * sm * c.Ps[j] / (4 * sc->R));
      br[j] = 0;
      continue;
    }
    if (phase == 0) {
      phase = 1;
      tprev = c.tm;
      cprev = sc->schapery ? 1.0 : sc->dl_max / sc->delta00;
    }
    c.J[j] = sc->delta00 * c.Ps[j] - sc->V * v_hered(&c, j);
    c.kev++;
    const double d0 = sc->delta00 - sc->V * (t - c.tm);
    double s = sm;
    if (phase == 1) {
      const double cj = sc->schapery ? 1.0 - v_G(&c, j, sm) / c.pc2
                                     : (d0 - sm / c.twoR + sc->dl_max) / sc->delta00;
      if (cj <= 0) { /* end of incubation in (tprev, t] */
        t_inc = cprev > 0 ? tprev + (t - tprev) * cprev / (cprev - cj) : tprev;
        const double Jinc = sc->delta00 * bl_psi(sc, t_inc) - sc->V * v_hered_at(&c, t_inc);
        Q_inc = pk * (sm * Jinc - sm * sm * bl_psi(sc, t_inc) / (4 * sc->R));
        c.kev += 2;
        phase = 2;
        tprev = t_inc;
        cprev = 1.0; /* the detachment condition below, at t_inc (attached) */
      } else {
        tprev = t;
        cprev = cj;
      }
    }
    if (phase == 2) {
      double ce; /* detachment condition: > 0 attached */
      if (!sc->schapery) {
        ce = (d0 + sc->dl_max) / sc->delta00;
        s = c.twoR * (d0 + sc->dl_max);
      } else {
        c.j = j;
        ce = -v_G_fn(0.0, &c);
        if (ce > 0) {
          double fhi = v_G_fn(sm, &c);
          if (!(fhi >= 0)) { /* cannot happen after incubation; be safe */
            s = sm;
          } else if (bl_brent(sv, &F, 0.0, sm, 1e-16 * sm, &s)) {
            bl_fail(res, -2, "bl_volterra: Brent failed on G(s, t_j) = pc^2");
            goto done;
          }
        }
      }
      if (ce <= 0) {
        /* detached in (tprev, t]: the condition at the previous node */
        double cp = cprev > 0 ? cprev : 0;
        t_end = cp > 0 ? tprev + (t - tprev) * cp / (cp - ce) : tprev;
        phase = 3;
        S[j] = 0;
        Q[j] = 0;
        br[j] = 3;
        jlast = j - 1;
        continue;
      }
      tprev = t;
      cprev = ce;
    }
    S[j] = s;
    Q[j] = pk * (s * c.J[j] - s * s * c.Ps[j] / (4 * sc->R));
    br[j] = phase;
  }
  res->t_inc = t_inc;
  res->t_end = t_end;

  /* pull-off: global minimum over [t_m, t_end] */
  {
    double qoff = c.jm < N ? Q_m : NAN;
    if (isfinite(Q_inc) && !(Q_inc >= qoff)) qoff = Q_inc;
    size_t jmin = N + 1;
    for (size_t j = c.jm + 1; j <= jlast && j <= N; j++)
      if (br[j] == 1 || br[j] == 2) {
        if (jmin > N || Q[j] < Q[jmin]) jmin = j;
      }
    if (jmin <= N) {
      if (!(Q[jmin] >= qoff)) qoff = Q[jmin];
      /* parabola through three points of the same branch around jmin */
      const int b = br[jmin];
#define INB(k) ((k) <= N && br[k] == b)
      size_t ja = N + 1; /* first of the three points */
      if (jmin >= 1 && INB(jmin - 1) && INB(jmin + 1))
        ja = jmin - 1; /* centred */
      else if (!(jmin >= 1 && INB(jmin - 1)) && INB(jmin + 1) && INB(jmin + 2))
        ja = jmin; /* jmin first of its branch */
      else if (jmin >= 2 && INB(jmin - 1) && INB(jmin - 2))
        ja = jmin - 2; /* jmin last of its branch */
#undef INB
      if (ja <= N) {
        double tv, qv;
        const double ta = (double)ja * h;
        if (v_parabola(ta, h, Q[ja], Q[ja + 1], Q[ja + 2], &tv, &qv)) {
          double lo = ta, hi = ta + 2 * h;
          const double blo = b == 1 ? c.tm : t_inc, bhi = b == 1 ? t_inc : t_end;
          if (ja == 0 || br[ja - 1] != b) lo = blo; /* extend to the branch ends */
          if (ja + 3 > N || br[ja + 3] != b) hi = isfinite(bhi) ? bhi : hi;
          if (tv >= lo && tv <= hi && qv < qoff) qoff = qv;
        }
      }
    }
    res->Q_off = qoff;
  }

  /* outputs: linear interpolation of Q and s on the grid plus the event points */
  for (size_t m = 0; m < res->nout; m++) {
    const double t = res->tout[m];
    double q, s;
    if (!(t > 0)) {
      q = 0;
      s = 0;
    } else if (isfinite(t_end) && t >= t_end) {
      q = 0;
      s = 0;
    } else if (t > t_final * (1 + 1e-14)) {
      q = NAN;
      s = NAN;
    } else {
      size_t k = (size_t)floor(t / h);
      if (k >= N) k = N - 1;
      double nt[5], nq[5], ns[5];
      size_t nn = 0;
      const double tk = (double)k * h, tk1 = (double)(k + 1) * h;
      nt[nn] = tk, nq[nn] = Q[k], ns[nn] = S[k], nn++;
      if (c.tm > tk && c.tm < tk1) nt[nn] = c.tm, nq[nn] = Q_m, ns[nn] = sm, nn++;
      if (isfinite(t_inc) && t_inc > tk && t_inc < tk1)
        nt[nn] = t_inc, nq[nn] = Q_inc, ns[nn] = sm, nn++;
      if (isfinite(t_end) && t_end > tk && t_end < tk1) nt[nn] = t_end, nq[nn] = 0, ns[nn] = 0, nn++;
      nt[nn] = tk1, nq[nn] = Q[k + 1], ns[nn] = S[k + 1], nn++;
      size_t i = 0;
      while (i + 2 < nn && t > nt[i + 1]) i++;
      const double dt = nt[i + 1] - nt[i], x = dt > 0 ? (t - nt[i]) / dt : 0;
      q = nq[i] + x * (nq[i + 1] - nq[i]);
      s = ns[i] + x * (ns[i + 1] - ns[i]);
    }
    res->Q[m] = q;
    res->a[m] = isfinite(s) ? sqrt(s > 0 ? s : 0) : NAN;
  }
  res->steps = (long)N;
  res->rhs_evals = c.kev;

done:
  gsl_root_fsolver_free(sv);
  free(c.psil);
  free(c.phil);
  free(c.J);
  free(c.Ps);
  free(S);
  free(Q);
  free(br);
  gsl_set_error_handler(old);
}

/* ------------------------------------------------------------------------------------------ */
/* bl_explicit */

typedef struct {
  const bl_scene *sc;
  size_t n, dim, iz; /* iz: first Schapery moment */
  int phase;         /* 0 loading, 1 pinned, 2 receding */
  double s_m, A_m, pc2, twoR, pk;
  double *scale; /* dim */
  double *gam;   /* g_i exp(-t_m/tau_i) */
  double *y;     /* unscaled state work */
  double *yb;    /* unscaled work for the conditions */
  double *dzw;   /* dim work */
  double *zint;  /* dim work: interpolated moments */
  /* unloading history (Schapery): accepted points from t_m on */
  size_t nh, caph;
  double *ht, *hy, *he, *hAh; /* t, unscaled state (dim), e_i(t) (n), Ah */
  /* aux of the last right-hand side evaluation */
  double s, sp, d0, dQ, Q;
  long nrhs;
  /* Brent */
  gsl_root_fsolver *brent;
  double Gt_t;
  const double *Gt_y;
  /* sub-integrator for the t0 refinement: X_i, W_k, U_k */
  gsl_odeiv2_step *sub;
  double *sy, *syerr, sub_w;
  /* re-integration */
  gsl_odeiv2_step *st2;
  gsl_odeiv2_evolve *ev2;
  gsl_odeiv2_control *ctrl;
  double *zr;
  int last_status;
} ectx;

#define EPIDX(c, k) ((c)->iz + (k) * ((c)->n + 2))
#define ELIDX(c, k) ((c)->iz + (k) * ((c)->n + 2) + 1)
#define ENIDX(c, k, i) ((c)->iz + (k) * ((c)->n + 2) + 2 + (i))

static double ex_delta(const ectx *c, double t) {
  return c->phase == 0 ? c->sc->delta00 : c->sc->delta00 - c->sc->V * (t - c->sc->t_m);
}
static double ex_rate(const ectx *c) { return c->phase == 0 ? 0.0 : -c->sc->V; }

/* int_0^x exp(-alpha (x - z) - beta z) dz, stably for alpha, beta >= 0 */
static double ex_expint2(double x, double alpha, double beta) {
  double lo = alpha < beta ? alpha : beta, d = fabs(alpha - beta);
  if (d * x < 1e-300) return x * exp(-lo * x);
  return exp(-lo * x) * (-expm1(-d * x)) / d;
}

/* the subsystem X_i, W_k = int e^{-(u'-u)/theta_k} p^2, U_k = int e^{..} 2 p p_v (unloading) */
static int ex_sub_rhs(double u, const double y[], double dy[], void *params) {
  ectx *c = params;
  const bl_scene *sc = c->sc;
  const size_t n = c->n;
  const double dp = -sc->V, d0 = sc->delta00 - sc->V * (u - sc->t_m);
  double A = d0, Ps = 1.0;
  for (size_t i = 0; i < n; i++) {
    dy[i] = -y[i] / sc->tau[i] + dp;
    A += sc->g[i] * y[i];
    Ps += sc->g[i] * exp(-u / sc->tau[i]);
  }
  const double p = A - Ps * c->sub_w, pv = -Ps / c->twoR;
  for (size_t k = 0; k < n; k++) {
    dy[n + k] = -y[n + k] / sc->theta[k] + p * p;
    dy[2 * n + k] = -y[2 * n + k] / sc->theta[k] + 2 * p * pv;
  }
  return GSL_SUCCESS;
}

/* one rk8pd step of the subsystem from the history point a to u: fills c->sy */
static int ex_sub_step(ectx *c, size_t a, double u) {
  const size_t n = c->n;
  for (size_t i = 0; i < n; i++) c->sy[i] = c->hy[a * c->dim + i];
  for (size_t k = 0; k < 2 * n; k++) c->sy[n + k] = 0.0;
  const double dt = u - c->ht[a];
  if (!(dt > 0)) return 0;
  gsl_odeiv2_system sys = {ex_sub_rhs, NULL, 3 * n, c};
  gsl_odeiv2_step_reset(c->sub);
  return gsl_odeiv2_step_apply(c->sub, c->ht[a], dt, c->sy, c->syerr, NULL, NULL, &sys);
}

typedef struct {
  double G, Gv, Gt;
} ex_gval;

/* Schapery G(v,t) (reduced), with dG/dv and dG/dt at fixed v, through the moments of y.
 * incub: t0 = t_m without a lookup (the point a_m^2 during incubation). */
static int ex_G(ectx *c, double t, const double *y, double v, int incub, ex_gval *out) {
  const bl_scene *sc = c->sc;
  const size_t n = c->n, dim = c->dim;
  const double w = v / c->twoR, dp = ex_rate(c);
  double A = ex_delta(c, t), Ap = dp, Ps = 1.0, Psp = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double e = exp(-t / sc->tau[i]);
    A += sc->g[i] * y[i];
    Ap += sc->g[i] * (-y[i] / sc->tau[i] + dp);
    Ps += sc->g[i] * e;
    Psp -= sc->g[i] * e / sc->tau[i];
  }
  const double p = A - Ps * w;
  out->G = out->Gv = out->Gt = 0.0;
  if (!isfinite(p)) return 1;
  if (!(p < 0)) return 0; /* still in compression */
  const double beta = c->A_m - w, betav = -1.0 / c->twoR;
  /* base point of the moment expression: tb with moments Zb, e_i(tb) = eb; correction piece
   * over [tb, t0] (refined lookup) */
  double tb = sc->t_m, t0 = sc->t_m;
  const double *Zb = NULL; /* NULL: zero moments (t_m) */
  double eb_buf[64], *eb = n <= 64 ? eb_buf : NULL;
  double *Zint;
  int corr = 0;
  if (!eb) return 1;
  for (size_t i = 0; i < n; i++) eb[i] = 1.0;
  if (!incub && c->nh > 0) {
    /* first node with p(v, t_k) < 0: nodes 0..nh-1 stored, nh the current point */
    size_t lo = 0, hi = c->nh;
    while (lo < hi) {
      size_t mid = lo + (hi - lo) / 2;
      double pm = c->hAh[mid] + beta;
      for (size_t i = 0; i < n; i++) pm -= c->gam[i] * w * c->he[mid * n + i];
      if (pm < 0)
        hi = mid;
      else
        lo = mid + 1;
    }
    if (lo > 0) {
      const size_t a = lo - 1;
      const int cur = lo == c->nh;
      const double ta = c->ht[a], tbb = cur ? t : c->ht[lo];
      double pa = c->hAh[a] + beta;
      for (size_t i = 0; i < n; i++) pa -= c->gam[i] * w * c->he[a * n + i];
      double pb;
      if (cur)
        pb = p;
      else {
        pb = c->hAh[lo] + beta;
        for (size_t i = 0; i < n; i++) pb -= c->gam[i] * w * c->he[lo * n + i];
      }
      double tl = ta;
      if (tbb > ta && pa > pb) tl = ta + (tbb - ta) * pa / (pa - pb);
      if (!BL_T0_REFINE) {
        /* literal scheme: t0 and the moments at t0 by linear interpolation */
        const double x = tbb > ta ? (tl - ta) / (tbb - ta) : 0.0;
        const double *Za = c->hy + a * dim, *Zc = cur ? y : c->hy + lo * dim;
        Zint = c->zint;
        for (size_t m = c->iz; m < dim; m++) Zint[m] = Za[m] + x * (Zc[m] - Za[m]);
        Zb = Zint;
        tb = t0 = tl;
        for (size_t i = 0; i < n; i++) eb[i] = exp(-(tl - sc->t_m) / sc->tau[i]);
      } else {
        /* Newton on p(v,u) = 0 from the linear guess, X(u) by one rk8pd step from t_a */
        c->sub_w = w;
        double u = tl, ustep = NAN;
        for (int it = 0; it < 12 && tbb > ta; it++) {
          if (ex_sub_step(c, a, u)) return 1;
          ustep = u;
          double Au = sc->delta00 - sc->V * (u - sc->t_m), Aup = -sc->V, Pu = 1.0, Pup = 0.0;
          for (size_t i = 0; i < n; i++) {
            const double e = exp(-u / sc->tau[i]);
            Au += sc->g[i] * c->sy[i];
            Aup += sc->g[i] * (-c->sy[i] / sc->tau[i] - sc->V);
            Pu += sc->g[i] * e;
            Pup -= sc->g[i] * e / sc->tau[i];
          }
          const double pu = Au - Pu * w, pup = Aup - Pup * w;
          if (!(pup < 0)) break;
          double un = u - pu / pup;
          if (un < ta) un = ta;
          if (un > tbb) un = tbb;
          const int conv = fabs(un - u) <= 1e-15 * (fabs(u) + (tbb - ta));
          u = un;
          if (conv) break;
        }
        if (!(u == ustep) && ex_sub_step(c, a, u)) return 1;
        t0 = u;
        tb = ta;
        Zb = c->hy + a * dim;
        for (size_t i = 0; i < n; i++) eb[i] = c->he[a * n + i];
        corr = 1;
      }
    }
  }
  if (t0 > t) t0 = t;
  if (tb > t) tb = t;
  const double x = t - tb;
  double G = sc->rho * p * p, Gv = 2 * sc->rho * p * (-Ps / c->twoR);
  double Gt = 2 * sc->rho * p * (Ap - Psp * w);
  for (size_t k = 0; k < n; k++) {
    const double th = sc->theta[k], D = exp(-x / th);
    double dP = y[EPIDX(c, k)], dL = y[ELIDX(c, k)];
    if (Zb) {
      dP -= D * Zb[EPIDX(c, k)];
      dL -= D * Zb[ELIDX(c, k)];
    }
    const double I0 = ex_expint2(x, 1 / th, 0);
    double M2 = dP + 2 * beta * dL + beta * beta * I0;
    double M2v = 2 * betav * dL + 2 * beta * betav * I0;
    for (size_t i = 0; i < n; i++) {
      double dN = y[ENIDX(c, k, i)];
      if (Zb) dN -= D * Zb[ENIDX(c, k, i)];
      const double ci = c->gam[i] * w, civ = c->gam[i] / c->twoR;
      const double Ii = eb[i] * ex_expint2(x, 1 / th, 1 / sc->tau[i]);
      M2 += -2 * ci * dN - 2 * beta * ci * Ii;
      M2v += -2 * civ * dN - 2 * betav * ci * Ii - 2 * beta * civ * Ii;
      for (size_t j = 0; j < n; j++) {
        const double cj = c->gam[j] * w;
        const double Iij = eb[i] * eb[j] * ex_expint2(x, 1 / th, 1 / sc->tau[i] + 1 / sc->tau[j]);
        M2 += ci * cj * Iij;
        M2v += 2 * civ * cj * Iij;
      }
    }
    if (corr) {
      const double E0 = exp(-(t - t0) / th);
      M2 -= E0 * c->sy[n + k];
      M2v -= E0 * c->sy[2 * n + k];
    }
    const double wk = sc->h[k] / th;
    G += wk * M2;
    Gv += wk * M2v;
    Gt += wk * (p * p - M2 / th);
  }
  out->G = G;
  out->Gv = Gv;
  out->Gt = Gt;
  return isfinite(G) ? 0 : 1;
}

static double ex_G_fn(double v, void *params) {
  ectx *c = params;
  ex_gval g;
  if (ex_G(c, c->Gt_t, c->Gt_y, v, 0, &g)) return NAN;
  return g.G / c->pc2 - 1.0;
}

/* receding Schapery edge: s from G(s,t) = pc^2 (Brent), s' = -G_t/G_s */
static int ex_solve_s(ectx *c, double t, const double *y, double *s, double *sp) {
  c->Gt_t = t;
  c->Gt_y = y;
  const double sm = c->s_m;
  double hi = sm, fhi = ex_G_fn(hi, c);
  for (double ex = 1e-12; isfinite(fhi) && fhi < 0 && ex <= 1.0; ex *= 10) {
    hi = sm * (1 + ex);
    fhi = ex_G_fn(hi, c);
  }
  if (!(fhi >= 0)) return 1;
  double lo = 0.0, flo = ex_G_fn(lo, c);
  /* past t_end the root is negative: the same expressions continue smoothly to v < 0 */
  for (double ex = 0.25; isfinite(flo) && flo >= 0 && ex <= 4.0; ex *= 2) {
    lo = -ex * sm;
    flo = ex_G_fn(lo, c);
  }
  if (!(flo < 0)) return 1;
  double r;
  if (fhi == 0)
    r = hi;
  else {
    gsl_function F = {ex_G_fn, c};
    if (bl_brent(c->brent, &F, lo, hi, 1e-16 * sm, &r)) return 1;
  }
  ex_gval g;
  if (ex_G(c, t, y, r, 0, &g)) return 1;
  *s = r;
  *sp = g.Gv != 0 ? -g.Gt / g.Gv : 0.0;
  return isfinite(*sp) ? 0 : 1;
}

static int ex_rhs(double t, const double z[], double dz[], void *params) {
  ectx *c = params;
  const bl_scene *sc = c->sc;
  const size_t n = c->n;
  double *y = c->y;
  c->nrhs++;
  for (size_t v = 0; v < c->dim; v++) y[v] = z[v] * c->scale[v];
  const double d0 = ex_delta(c, t), dp = ex_rate(c);
  double s, sp;
  if (c->phase < 2) {
    s = c->s_m;
    sp = 0.0;
  } else if (!sc->schapery) {
    s = c->twoR * (d0 + sc->dl_max);
    sp = c->twoR * dp;
  } else if (ex_solve_s(c, t, y, &s, &sp)) {
    return GSL_EDOM; /* the step is retried smaller */
  }
  double sumM = 0, sumMp = 0;
  for (size_t i = 0; i < n; i++) {
    const double X = y[i], M = y[n + i];
    const double Xp = -X / sc->tau[i] + dp;
    const double Mp = -M / sc->tau[i] + sc->g[i] * s * dp +
                      sc->g[i] * (X - exp(-t / sc->tau[i]) * s / c->twoR) * sp;
    dz[i] = Xp / c->scale[i];
    dz[n + i] = Mp / c->scale[n + i];
    sumM += M;
    sumMp += Mp;
  }
  if (sc->schapery) {
    double Ah = 0;
    if (c->phase > 0) {
      Ah = d0 - c->A_m;
      for (size_t i = 0; i < n; i++) Ah += sc->g[i] * y[i];
    }
    for (size_t k = 0; k < n; k++) {
      const double th = sc->theta[k];
      dz[EPIDX(c, k)] = (-y[EPIDX(c, k)] / th + Ah * Ah) / c->scale[EPIDX(c, k)];
      dz[ELIDX(c, k)] = (-y[ELIDX(c, k)] / th + Ah) / c->scale[ELIDX(c, k)];
      for (size_t i = 0; i < n; i++) {
        const double e = c->phase > 0 ? exp(-(t - sc->t_m) / sc->tau[i]) : 0.0;
        dz[ENIDX(c, k, i)] = (-y[ENIDX(c, k, i)] / th + Ah * e) / c->scale[ENIDX(c, k, i)];
      }
    }
  }
  c->s = s;
  c->sp = sp;
  c->d0 = d0;
  c->Q = c->pk * (s * d0 - s * s / (2 * c->twoR) + sumM);
  c->dQ = c->pk * (sp * d0 + s * dp - s * sp / c->twoR + sumMp);
  return GSL_SUCCESS;
}

/* conditions at (t, z): evaluates the right-hand side (aux s, Q, dQ) and
 * cinc (> 0 before the end of incubation), cend (> 0 while attached) */
typedef struct {
  double s, Q, dQ, cinc, cend;
} ex_cond;

static int ex_conditions(ectx *c, double t, const double *z, ex_cond *cd) {
  const bl_scene *sc = c->sc;
  if (ex_rhs(t, z, c->dzw, c) != GSL_SUCCESS) return 1;
  cd->s = c->s;
  cd->Q = c->Q;
  cd->dQ = c->dQ;
  cd->cinc = cd->cend = 1.0;
  if (c->phase == 0) return 0;
  if (!sc->schapery) {
    cd->cinc = (c->d0 - c->s_m / c->twoR + sc->dl_max) / sc->delta00;
    cd->cend = c->s / c->s_m;
    return 0;
  }
  for (size_t v = 0; v < c->dim; v++) c->yb[v] = z[v] * c->scale[v];
  ex_gval g;
  if (c->phase == 1) {
    if (ex_G(c, t, c->yb, c->s_m, 1, &g)) return 1;
    cd->cinc = 1.0 - g.G / c->pc2;
  } else {
    if (ex_G(c, t, c->yb, 0.0, 0, &g)) return 1;
    cd->cend = 1.0 - g.G / c->pc2;
  }
  return 0;
}

static int ex_push(ectx *c, double t, const double *z) {
  if (!c->sc->schapery) return 0;
  const size_t n = c->n, dim = c->dim;
  if (c->nh == c->caph) {
    size_t nc = c->caph ? 2 * c->caph : 1024;
    double *a1 = realloc(c->ht, nc * sizeof *a1);
    if (!a1) return 1;
    c->ht = a1;
    double *a2 = realloc(c->hy, nc * dim * sizeof *a2);
    if (!a2) return 1;
    c->hy = a2;
    double *a3 = realloc(c->he, (nc * n + 1) * sizeof *a3);
    if (!a3) return 1;
    c->he = a3;
    double *a4 = realloc(c->hAh, nc * sizeof *a4);
    if (!a4) return 1;
    c->hAh = a4;
    c->caph = nc;
  }
  const size_t k = c->nh;
  c->ht[k] = t;
  double A = ex_delta(c, t);
  for (size_t v = 0; v < dim; v++) c->hy[k * dim + v] = z[v] * c->scale[v];
  for (size_t i = 0; i < n; i++) {
    A += c->sc->g[i] * c->hy[k * dim + i];
    c->he[k * n + i] = exp(-(t - c->sc->t_m) / c->sc->tau[i]);
  }
  c->hAh[k] = k == 0 ? 0.0 : A - c->A_m;
  c->nh++;
  return 0;
}

/* re-integrates from (ta, za) to tt into zout; GSL status */
static int ex_reint(ectx *c, double ta, const double *za, double tt, double *zout) {
  memcpy(zout, za, c->dim * sizeof *zout);
  if (!(tt > ta)) return GSL_SUCCESS;
  gsl_odeiv2_system sys = {ex_rhs, NULL, c->dim, c};
  gsl_odeiv2_evolve_reset(c->ev2);
  gsl_odeiv2_step_reset(c->st2);
  double t = ta, h = tt - ta;
  long k = 0;
  while (t < tt) {
    int st = gsl_odeiv2_evolve_apply(c->ev2, c->ctrl, c->st2, &sys, &t, tt, &h, zout);
    if (st != GSL_SUCCESS) return st;
    if (++k > BL_MAX_STEPS) return GSL_EMAXITER;
  }
  return GSL_SUCCESS;
}

/* bisection of a condition (which: 0 cinc, 1 cend, 2 -dQ) positive at ta, <= 0 at tb */
static double ex_cval(const ex_cond *cd, int which) {
  return which == 0 ? cd->cinc : which == 1 ? cd->cend : -cd->dQ;
}
static int ex_bisect(ectx *c, int which, double ta, const double *za, double tb, double *tev,
                     double *zev, ex_cond *cev) {
  double lo = ta, hi = tb;
  double *zm = c->zr;
  ex_cond cm;
  int have = 0;
  for (int it = 0; it < 60; it++) {
    if (hi - lo <= 1e-14 * fmax(fabs(hi), 1e-300)) break;
    const double mid = 0.5 * (lo + hi);
    int st = ex_reint(c, ta, za, mid, zm);
    if (st != GSL_SUCCESS) return st;
    if (ex_conditions(c, mid, zm, &cm)) return GSL_EDOM;
    if (ex_cval(&cm, which) > 0)
      lo = mid;
    else {
      hi = mid;
      memcpy(zev, zm, c->dim * sizeof *zev);
      *cev = cm;
      have = 1;
    }
  }
  if (!have) { /* the end point itself */
    int st = ex_reint(c, ta, za, hi, zev);
    if (st != GSL_SUCCESS) return st;
    if (ex_conditions(c, hi, zev, cev)) return GSL_EDOM;
  }
  *tev = hi;
  return GSL_SUCCESS;
}

static void ex_free(ectx *c) {
  free(c->scale);
  free(c->gam);
  free(c->y);
  free(c->yb);
  free(c->dzw);
  free(c->zint);
  free(c->zr);
  free(c->ht);
  free(c->hy);
  free(c->he);
  free(c->hAh);
  free(c->sy);
  free(c->syerr);
  if (c->brent) gsl_root_fsolver_free(c->brent);
  if (c->sub) gsl_odeiv2_step_free(c->sub);
  if (c->st2) gsl_odeiv2_step_free(c->st2);
  if (c->ev2) gsl_odeiv2_evolve_free(c->ev2);
}

void bl_explicit(const bl_scene *sc, double rtol, double t_final, bl_result *res) {
  gsl_error_handler_t *old;
  if (bl_begin(sc, t_final, res, &old)) return;
  if (!(rtol > 0 && rtol < 1)) {
    bl_fail(res, -1, "bl_explicit: rtol out of (0, 1)");
    gsl_set_error_handler(old);
    return;
  }
  char msg[160];
  ectx c;
  memset(&c, 0, sizeof c);
  c.sc = sc;
  c.n = sc->n;
  c.iz = 2 * c.n;
  c.dim = c.iz + (sc->schapery ? c.n * (c.n + 2) : 0);
  c.twoR = 2 * sc->R;
  c.s_m = c.twoR * sc->delta00;
  c.pk = M_PI * sc->k_inf;
  c.pc2 = sc->schapery ? (sc->p_c / sc->k_inf) * (sc->p_c / sc->k_inf) : 1.0;
  const size_t n = c.n, dim = c.dim, ad = dim ? dim : 1, an = n ? n : 1;
  c.scale = malloc(ad * sizeof *c.scale);
  c.gam = malloc(an * sizeof *c.gam);
  c.y = malloc(ad * sizeof *c.y);
  c.yb = malloc(ad * sizeof *c.yb);
  c.dzw = malloc(ad * sizeof *c.dzw);
  c.zint = malloc(ad * sizeof *c.zint);
  c.zr = malloc(ad * sizeof *c.zr);
  c.sy = malloc(3 * an * sizeof *c.sy);
  c.syerr = malloc(3 * an * sizeof *c.syerr);
  double *z = malloc(ad * sizeof *z), *za = malloc(ad * sizeof *za);
  double *zev = malloc(ad * sizeof *zev), *zo = malloc(ad * sizeof *zo);
  c.brent = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  c.sub = n ? gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 3 * n) : NULL;
  gsl_odeiv2_step *st = dim ? gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim) : NULL;
  gsl_odeiv2_evolve *ev = dim ? gsl_odeiv2_evolve_alloc(dim) : NULL;
  c.st2 = dim ? gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, dim) : NULL;
  c.ev2 = dim ? gsl_odeiv2_evolve_alloc(dim) : NULL;
  c.ctrl = gsl_odeiv2_control_standard_new(rtol, rtol, 1.0, 0.0);
  if (!c.scale || !c.gam || !c.y || !c.yb || !c.dzw || !c.zint || !c.zr || !c.sy || !c.syerr || !z || !za ||
      !zev || !zo || !c.brent || !c.ctrl || (n && (!c.sub || !st || !ev || !c.st2 || !c.ev2))) {
    bl_fail(res, -1, "bl_explicit: out of memory");
    goto done;
  }
  if (n == 0 || n > 64) {
    bl_fail(res, -1, "bl_explicit: needs 1 to 64 Prony terms");
    goto done;
  }
  /* scales and the state at 0+: X_i = delta00, M_i = g_i R delta00^2, moments 0 */
  for (size_t i = 0; i < n; i++) {
    c.gam[i] = sc->g[i] * exp(-sc->t_m / sc->tau[i]);
    c.scale[i] = sc->delta00;
    c.scale[n + i] = sc->R * sc->delta00 * sc->delta00;
    z[i] = 1.0;
    z[n + i] = sc->g[i] * sc->R * sc->delta00 * sc->delta00 / c.scale[n + i];
  }
  if (sc->schapery)
    for (size_t k = 0; k < n; k++) {
      const double th = sc->theta[k];
      c.scale[EPIDX(&c, k)] = th * sc->delta00 * sc->delta00;
      c.scale[ELIDX(&c, k)] = th * sc->delta00;
      for (size_t i = 0; i < n; i++) c.scale[ENIDX(&c, k, i)] = th * sc->delta00;
      for (size_t m = 0; m < n + 2; m++) z[EPIDX(&c, k) + m] = 0.0;
    }

  gsl_odeiv2_system sys = {ex_rhs, NULL, dim, &c};
  double tmin_tau = sc->tau[0];
  for (size_t i = 1; i < n; i++) tmin_tau = fmin(tmin_tau, sc->tau[i]);
  double t = 0.0, hstep = 1e-4 * fmin(tmin_tau, sc->t_m);
  double Qoff = NAN, t_inc = NAN, t_end = NAN, t_reached = 0.0;
  int detached = 0;
  /* outputs at t <= 0 (before the step) */
  for (size_t m = 0; m < res->nout; m++)
    if (!(res->tout[m] > 0)) res->Q[m] = res->a[m] = 0.0;

  for (int phase = 0; phase < 3 && !detached; phase++) {
    if (phase > 0 && t >= t_final) break;
    c.phase = phase;
    const double t_stop = phase == 0 ? fmin(sc->t_m, t_final) : t_final;
    if (phase == 1) {
      /* start of unloading: A(t_m), the first history point, Q(t_m) */
      c.A_m = sc->delta00;
      for (size_t i = 0; i < n; i++) c.A_m += sc->g[i] * z[i] * c.scale[i];
      if (ex_push(&c, t, z)) {
        bl_fail(res, -1, "bl_explicit: out of memory");
        goto done;
      }
    }
    gsl_odeiv2_evolve_reset(ev);
    gsl_odeiv2_step_reset(st);
    ex_cond ca, cb, cev;
    if (ex_conditions(&c, t, z, &ca)) {
      snprintf(msg, sizeof msg, "bl_explicit: edge condition failed at t = %.17g", t);
      bl_fail(res, -2, msg);
      goto done;
    }
    if (phase == 1 && !(Qoff <= ca.Q)) Qoff = ca.Q;           /* Q(t_m) */
    if (phase == 2 && !(Qoff <= ca.Q)) Qoff = ca.Q;           /* Q(t_inc) */
    if (phase == 2 && !(ca.cend > 0)) { /* detached at once */
      t_end = t;
      detached = 1;
      break;
    }
    while (t < t_stop) {
      const double ta = t;
      memcpy(za, z, dim * sizeof *z);
      int stt = gsl_odeiv2_evolve_apply(ev, c.ctrl, st, &sys, &t, t_stop, &hstep, z);
      if (stt != GSL_SUCCESS) {
        snprintf(msg, sizeof msg, "gsl_odeiv2_evolve_apply returned %s (%d) at t = %.17g",
                 gsl_strerror(stt), stt, t);
        bl_fail(res, stt, msg);
        goto done;
      }
      if (++res->steps > BL_MAX_STEPS) {
        snprintf(msg, sizeof msg, "bl_explicit: more than %ld steps (%s) at t = %.17g",
                 BL_MAX_STEPS, gsl_strerror(GSL_EMAXITER), t);
        bl_fail(res, GSL_EMAXITER, msg);
        goto done;
      }
      if (ex_conditions(&c, t, z, &cb)) {
        snprintf(msg, sizeof msg, "bl_explicit: edge condition failed at t = %.17g (%s)", t,
                 gsl_strerror(GSL_EDOM));
        bl_fail(res, GSL_EDOM, msg);
        goto done;
      }
      double thi = t;
      int ended = 0;
      ex_cond chi = cb;
      const int which = phase == 1 ? 0 : 1;
      if (phase > 0 && ex_cval(&ca, which) > 0 && !(ex_cval(&cb, which) > 0)) {
        double tev;
        stt = ex_bisect(&c, which, ta, za, t, &tev, zev, &cev);
        if (stt != GSL_SUCCESS) {
          snprintf(msg, sizeof msg, "bisection for %s failed: %s (%d) near t = %.17g",
                   which ? "t_end" : "t_inc", gsl_strerror(stt), stt, t);
          bl_fail(res, stt, msg);
          goto done;
        }
        ended = 1;
        thi = tev;
        chi = cev;
      }
      /* a local minimum of Q (dQ/dt rising through 0) in (ta, thi] */
      if (phase > 0 && ca.dQ < 0 && !(chi.dQ < 0)) {
        double tq;
        stt = ex_bisect(&c, 2, ta, za, thi, &tq, zo, &cev);
        if (stt != GSL_SUCCESS) {
          snprintf(msg, sizeof msg, "bisection for dQ/dt = 0 failed: %s (%d) near t = %.17g",
                   gsl_strerror(stt), stt, t);
          bl_fail(res, stt, msg);
          goto done;
        }
        if (!(Qoff <= cev.Q)) Qoff = cev.Q;
      }
      /* outputs in (ta, thi] */
      for (size_t m = 0; m < res->nout; m++) {
        const double to = res->tout[m];
        if (!(to > ta && to <= thi)) continue;
        ex_cond co;
        stt = ex_reint(&c, ta, za, to, zo);
        if (stt == GSL_SUCCESS && ex_conditions(&c, to, zo, &co)) stt = GSL_EDOM;
        if (stt != GSL_SUCCESS) {
          snprintf(msg, sizeof msg, "re-integration to the output t = %.17g failed: %s (%d)", to,
                   gsl_strerror(stt), stt);
          bl_fail(res, stt, msg);
          goto done;
        }
        res->Q[m] = co.Q;
        res->a[m] = sqrt(co.s > 0 ? co.s : 0);
      }
      if (ended) {
        t = thi;
        memcpy(z, zev, dim * sizeof *z);
        if (phase == 1) {
          t_inc = t;
          if (ex_push(&c, t, z)) {
            bl_fail(res, -1, "bl_explicit: out of memory");
            goto done;
          }
        } else {
          t_end = t;
          detached = 1;
        }
        break;
      }
      if (phase > 0 && ex_push(&c, t, z)) {
        bl_fail(res, -1, "bl_explicit: out of memory");
        goto done;
      }
      ca = cb;
    }
    t_reached = t;
  }
  if (detached) {
    if (!(Qoff <= 0)) Qoff = fmin(Qoff, 0.0);
    for (size_t m = 0; m < res->nout; m++)
      if (res->tout[m] >= t_end) res->Q[m] = res->a[m] = 0.0;
  } else if (t_reached >= sc->t_m) {
    /* end of the run: Q there */
    ex_cond ce;
    if (!ex_conditions(&c, t, z, &ce) && !(Qoff <= ce.Q)) Qoff = ce.Q;
  }
  res->t_inc = t_inc;
  res->t_end = t_end;
  res->Q_off = Qoff;

done:
  res->rhs_evals = c.nrhs;
  if (st) gsl_odeiv2_step_free(st);
  if (ev) gsl_odeiv2_evolve_free(ev);
  if (c.ctrl) gsl_odeiv2_control_free(c.ctrl);
  ex_free(&c);
  free(z);
  free(za);
  free(zev);
  free(zo);
  gsl_set_error_handler(old);
}
