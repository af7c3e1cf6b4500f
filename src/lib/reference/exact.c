/* exact.c: closed-form Section 2 solution (Winkler + SLP, step-hold-retract), eqs. 4-10. */
#include "setae/exact.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>

#include "homogenized/digits.h"
#include "setae/error.h"
#include "util/numerics.h"

/* Psi(t), Psi'(t) and int_0^t Psi, evaluated here independently of the material module. */
static double ex_psi(const setae_exact_winkler_slp *p, double t) {
  double v = 1.0;
  for (size_t i = 0; i < p->n; i++) v += p->g[i] * exp(-t / p->tau[i]);
  return v;
}
static double ex_dpsi(const setae_exact_winkler_slp *p, double t) {
  double v = 0.0;
  for (size_t i = 0; i < p->n; i++) v -= p->g[i] / p->tau[i] * exp(-t / p->tau[i]);
  return v;
}
static double ex_ipsi(const setae_exact_winkler_slp *p, double t) {
  double v = t;
  for (size_t i = 0; i < p->n; i++) v -= p->g[i] * p->tau[i] * expm1(-t / p->tau[i]);
  return v;
}

static double t_inc_of(const setae_exact_winkler_slp *p) { return p->t_m + p->dl_max / p->V; }
static double t_end_of(const setae_exact_winkler_slp *p) {
  return p->t_m + (p->dl_max + p->delta00) / p->V;
}

/* a^2 and its rate */
static double ex_s(const setae_exact_winkler_slp *p, double t, double *ds) {
  double sm = 2 * p->R * p->delta00;
  double ti = t_inc_of(p);
  if (t <= ti) {
    if (ds) *ds = 0;
    return sm;
  }
  if (t >= t_end_of(p)) {
    if (ds) *ds = 0;
    return 0;
  }
  if (ds) *ds = -sm * p->V / p->delta00;
  return sm * (1 - p->V * (t - ti) / p->delta00);
}

double setae_exact_winkler_slp_delta(const setae_exact_winkler_slp *p, double t) {
  if (t <= 0) return 0;
  if (t <= p->t_m) return p->delta00;
  return p->delta00 - p->V * (t - p->t_m);
}

double setae_exact_winkler_slp_radius(const setae_exact_winkler_slp *p, double t) {
  if (t <= 0) return 0;
  return sqrt(ex_s(p, t, NULL));
}

double setae_exact_winkler_slp_force(const setae_exact_winkler_slp *p, double t) {
  if (t <= 0) return 0;
  if (t <= p->t_m) return M_PI * p->k_inf * p->R * p->delta00 * p->delta00 * ex_psi(p, t);
  double s = ex_s(p, t, NULL);
  double psi = ex_psi(p, t);
  return M_PI * p->k_inf *
         (s * (p->delta00 * psi - p->V * ex_ipsi(p, t - p->t_m)) - s * s * psi / (4 * p->R));
}

/* dQ/dt on unloading, t > t_m */
static double ex_dforce(double t, void *vp) {
  const setae_exact_winkler_slp *p = vp;
  double ds, s = ex_s(p, t, &ds);
  double psi = ex_psi(p, t), dpsi = ex_dpsi(p, t);
  double J = p->delta00 * psi - p->V * ex_ipsi(p, t - p->t_m);
  double dJ = p->delta00 * dpsi - p->V * ex_psi(p, t - p->t_m);
  return M_PI * p->k_inf * (ds * J + s * dJ - (2 * s * ds * psi + s * s * dpsi) / (4 * p->R));
}

/* Refines a sign change of dQ/dt on [lo, hi] with Brent; returns the root. */
static double refine(const setae_exact_winkler_slp *p, double lo, double hi) {
  gsl_function F = {ex_dforce, (void *)p};
  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s) return NAN;
  if (gsl_root_fsolver_set(s, &F, lo, hi) != GSL_SUCCESS) {
    gsl_root_fsolver_free(s);
    return NAN;
  }
  int status = GSL_CONTINUE;
  for (int it = 0; it < 300 && status == GSL_CONTINUE; it++) {
    if ((status = gsl_root_fsolver_iterate(s)) != GSL_SUCCESS) break;
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                    0, 1e-15);
  }
  double r = gsl_root_fsolver_root(s);
  gsl_root_fsolver_free(s);
  return status == GSL_SUCCESS ? r : NAN;
}

/* Scans (a, b) for minima of Q (dQ/dt rising through 0) and updates the running minimum. */
static void scan_minima(const setae_exact_winkler_slp *p, double a, double b,
                        setae_exact_winkler_slp_events *ev) {
  const int N = 4000;
  double tprev = a + (b - a) * 1e-12, fprev = ex_dforce(tprev, (void *)p);
  for (int k = 1; k <= N; k++) {
    double t = a + (b - a) * (double)k / N;
    if (k == N) t = b - (b - a) * 1e-12;
    double f = ex_dforce(t, (void *)p);
    if (fprev < 0 && f >= 0) {
      double r = f > 0 ? refine(p, tprev, t) : t;
      double Q = setae_exact_winkler_slp_force(p, r);
      if (Q < ev->Q_pulloff) {
        ev->Q_pulloff = Q;
        ev->t_pulloff = r;
        ev->pulloff_at_kink = 0;
      }
    }
    tprev = t;
    fprev = f;
  }
}

int setae_exact_winkler_slp_solve(const setae_exact_winkler_slp *p,
                                  setae_exact_winkler_slp_events *ev) {
  return setae_exact_winkler_slp_solve_rtol(p, 1e-8, ev, NULL, 0);
}

int setae_exact_winkler_slp_solve_rtol(const setae_exact_winkler_slp *p, double rtol,
                                       setae_exact_winkler_slp_events *ev, char *msg,
                                       size_t len) {
  char own[600];
  if (!msg || len == 0) {
    msg = own;
    len = sizeof own;
  }
  msg[0] = '\0';
  setae_numerics_init();
  if (!p || !ev || !(p->k_inf > 0 && p->R > 0 && p->delta00 > 0 && p->t_m > 0 && p->V > 0 &&
                     p->dl_max >= 0) || !(rtol > 0)) {
    snprintf(msg, len, "the exact Section 2 solution needs k_inf, R, delta00, t_m, V, rtol > 0 "
                       "and dl_max >= 0");
    return SETAE_ERR_INVALID;
  }
  /* The digits (issue 18): Q = pi k_inf s (delta00 Psi - V I - s Psi/(4R)) is a difference of
   * numbers of size D = V t_end (the depth and the absolute clock's displacement), the pull-off
   * lives on L = max(dl_max, V sum g_i tau_i) near the end of contact, at a fraction ~L/D of the
   * receding interval. The solver's bound, with rtol at most 1e-6: beyond D/L ~ 1e10 the
   * minimum lies closer to t_end than the scan's last point (1e-12 of the interval), and the
   * kink (a positive force, +1.6e23 at delta00 = 1e12) was reported. */
  double lag = 0;
  for (size_t i = 0; i < p->n; i++) lag += p->g[i] * p->tau[i];
  lag *= p->V;
  const double L = fmax(p->dl_max, lag), D = p->V * t_end_of(p);
  if (L > 0) {
    char what[96];
    snprintf(what, sizeof what, "max(dl_max, the retraction lag V sum g_i tau_i) = %.3g", L);
    int st = setae_digits_bound(D, L, what, fmin(rtol, 1e-6), "delta00 (or t_m V)", "dl_max",
                                msg, len);
    if (st) return st;
  }
  ev->a_m = sqrt(2 * p->R * p->delta00);
  ev->Q_m = setae_exact_winkler_slp_force(p, p->t_m);
  ev->t_inc = t_inc_of(p);
  ev->delta_inc = setae_exact_winkler_slp_delta(p, ev->t_inc);
  ev->Q_inc = setae_exact_winkler_slp_force(p, ev->t_inc);
  ev->t_end = t_end_of(p);
  ev->delta_end = -p->dl_max;
  /* global minimum: the kink at t_inc, smooth minima in the pinned and receding stages */
  ev->Q_pulloff = ev->Q_inc;
  ev->t_pulloff = ev->t_inc;
  ev->pulloff_at_kink = 1;
  if (ev->t_inc > p->t_m) scan_minima(p, p->t_m, ev->t_inc, ev);
  scan_minima(p, ev->t_inc, ev->t_end, ev);
  if (ev->pulloff_at_kink == 0 && ev->t_pulloff < ev->t_inc) ev->pulloff_at_kink = 0;
  ev->delta_pulloff = setae_exact_winkler_slp_delta(p, ev->t_pulloff);
  ev->a_pulloff = setae_exact_winkler_slp_radius(p, ev->t_pulloff);
  /* a tensile edge (L > 0) ends the contact at Q = 0 from below: the least Q is a tension */
  if (L > 0 && !(ev->Q_pulloff < 0)) {
    snprintf(msg, len, "the exact Section 2 pull-off Q_pulloff = %.3g is not a tension (at t = "
                       "%.10g): its minimum before t_end was not resolved",
             ev->Q_pulloff, ev->t_pulloff);
    return SETAE_ERR_SOLVER;
  }
  return SETAE_OK;
}
