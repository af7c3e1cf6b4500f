/* setae/exact.h: closed-form references (kept apart from the solver; they share no code with it
 * but the digits bound, homogenized/digits.c, so that both refuse alike).
 *
 * Section 2, Winkler foundation + SLP criterion, step-hold-retract protocol (eq. 54):
 *   loading 0 < t < t_m:  a^2 = 2 R delta00,  Q = pi k_inf R delta00^2 Psi(t)            (eq. 35)
 *   unloading t > t_m:    Q/(pi k_inf) = a^2 (delta00 Psi(t) - V I(t)) - a^4 Psi(t)/(4R)   (eq. 4)
 *                         with I(t) = int_{t_m}^t Psi(t - u) du = int_0^{t-t_m} Psi,
 *   a = a_m on (t_m, t_inc), t_inc = t_m + dl_max/V;   a^2 = a_m^2 (1 - V (t - t_inc)/delta00)
 *   on (t_inc, t_end) (eq. 6), t_end = t_m + (dl_max + delta00)/V, delta0(t_end) = -dl_max.
 * The pull-off force is the global minimum of Q on [t_m, t_end]: either the kink at t_inc or the
 * smooth minimum where dQ/dt = 0 on (t_inc, t_end), found with GSL's Brent solver on the
 * closed-form derivative. */
#ifndef SETAE_EXACT_H
#define SETAE_EXACT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  size_t n;                 /* Prony terms of Psi(t) = 1 + sum g_i exp(-t/tau_i) */
  const double *g, *tau;
  double k_inf, R;          /* foundation stiffness, punch radius */
  double delta00, t_m, V;   /* step depth, hold time, retraction speed */
  double dl_max;            /* SLP critical elongation */
} setae_exact_winkler_slp;

typedef struct {
  double a_m, Q_m;                          /* at t_m */
  double t_inc, delta_inc, Q_inc;
  double t_pulloff, Q_pulloff, delta_pulloff, a_pulloff;
  int pulloff_at_kink;
  double t_end, delta_end;
} setae_exact_winkler_slp_events;

/* Events of the exact solution. Returns 0 (SETAE_OK) or a negative setae status. */
int setae_exact_winkler_slp_solve(const setae_exact_winkler_slp *p,
                                  setae_exact_winkler_slp_events *ev);
/* The same with the digits asked for: where the pull-off would keep fewer than rtol of its
 * digits (DBL_EPSILON D/L > min(rtol, 1e-6), D = V t_end, L = max(dl_max, V sum g_i tau_i); the
 * homogenized solver's bound and words) it returns SETAE_ERR_UNSUPPORTED with the bound in msg
 * (msg may be NULL); never a pull-off of the wrong sign (SETAE_ERR_SOLVER). The call above is
 * this one at rtol 1e-8. */
int setae_exact_winkler_slp_solve_rtol(const setae_exact_winkler_slp *p, double rtol,
                                       setae_exact_winkler_slp_events *ev, char *msg,
                                       size_t len);
/* a(t), delta0(t) and Q(t) of the exact solution for t > 0 (a = Q = 0 after t_end). */
double setae_exact_winkler_slp_radius(const setae_exact_winkler_slp *p, double t);
double setae_exact_winkler_slp_delta(const setae_exact_winkler_slp *p, double t);
double setae_exact_winkler_slp_force(const setae_exact_winkler_slp *p, double t);

#ifdef __cplusplus
}
#endif
#endif
