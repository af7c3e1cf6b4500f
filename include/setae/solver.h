/* setae/solver.h: the time integrator (SUNDIALS IDA) for a scene, with phase-change events.
 *
 * Unknowns: one internal variable per Prony term for each hereditary integral, and the contact
 * area s = a^2 as the algebraic variable. Per Prony term i (rate 1/tau_i, weight g_i):
 *   X_i(t) = int_{0-}^t exp(-(t-u)/tau_i) d delta0(u)         X_i' = -X_i/tau_i + delta0'
 *   M_i(t) = int_0^{s(t)} p_i(v,t) dv / k_inf                  (force moment, v = r^2)
 *            M_i' = -M_i/tau_i + g_i s delta0' + p_i(s,t) s' / k_inf
 * where p_i(v,t)/k_inf = g_i [X_i(t) - exp(-(t - t*(v))/tau_i) X_i(t*(v))] is term i of the
 * pressure at the point that entered the contact at time t*(v) (exact history lookup). Then
 *   Q(t) = pi k_inf [ s delta0 - s^2/(4R) + sum_i M_i ]   (eqs. 3, 25, 41),
 * and the algebraic equation for s is the active phase's condition:
 *   loading  : s = 2 R delta0(t)                      (non-adhesive advance, w(a,t) = 0, eq. 29)
 *   pinned   : s = s_m                                (adhesive, t_m < t < t_inc)
 *   receding : p(a,t) = 0 (law none) | delta0 - s/(2R) = -dl_max (law slp, eq. 5)
 *   detached : a = 0, Q = 0.
 * On a single unloading ramp under displacement control X_i and M_i are known in closed form and
 * their equations become algebraic (setae_solver_set_closed_form_unloading); the summary says
 * which formulation a run used and how many unknowns it had.
 * Events (IDA rootfinding): incubation end, local minima of Q (dQ/dt = 0, rising), full
 * detachment (s = 0). The pull-off force is the global minimum of Q over smooth minima, phase
 * switches (the kink at t_inc), breakpoints and the end of the run. */
#ifndef SETAE_SOLVER_H
#define SETAE_SOLVER_H

#include <stddef.h>

#include "setae/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SETAE_PHASE_LOADING = 0,
  SETAE_PHASE_PINNED = 1,
  SETAE_PHASE_RECEDING = 2,
  SETAE_PHASE_DETACHED = 3,
  SETAE_PHASE_HOLD = 4 /* issue 21: a row of a hold (constant delta0 or Q), the edge not moving;
                        * a row label only (setae_solver_rows), never a phase of the model */
} setae_phase;

/* Static name of a phase: "loading", "pinned", "receding", "detached", "hold". Rows from full
 * detachment on (t >= t_end) are detached; rows on a hold of the protocol whose phase would be
 * loading or pinned are hold. */
const char *setae_phase_name(setae_phase ph);

typedef struct {
  double t, delta, a, Q;
  setae_phase phase;
  int is_event; /* 1 for an event or breakpoint row, 0 for an equally spaced output time */
} setae_row;

/* One point of a pressure profile p(r,t) (eqs. 30, 40): r from 0 to a(t). */
typedef struct {
  double t, r, p;
} setae_pressure_row;

/* Results of one run. Values that do not apply are NaN (e.g. t_inc without adhesion). */
typedef struct {
  double t_m, delta_m, a_m, Q_m;                         /* end of loading (start of unloading) */
  double t_inc, delta_inc, a_inc, Q_inc;                 /* end of incubation (eq. 5 first holds) */
  double t_pulloff, Q_pulloff, delta_pulloff, a_pulloff; /* global minimum of Q */
  int pulloff_at_kink;                                   /* 1 if Q_off = Q(t_inc), 0 if smooth */
  double t_end, delta_end;                               /* full detachment, a = 0 */
  double dt_inc, dt_pulloff, dt_end; /* t_inc, t_pulloff, t_end - t_m, exact on the closed-form
                                      * unloading (the absolute times round to ulp(t_m)) */
  int detached;                                          /* 0 if the run stopped before a = 0 */
  double t_tail; /* force-controlled unloading to Q = 0: from t_tail on, a and delta0 follow the
                  * leading order a^2 ~ sqrt(Q) to t_end (README, "Force control"); NaN otherwise */
  double t_last;                                         /* last time integrated */
  long steps, residual_evals, jac_evals, nonlin_iters, err_test_fails, nonlin_conv_fails;
  long root_evals, events, restarts;
  int closed_form_loading; /* 1 if the loading stage came from its closed form (no steps) */
  int closed_form_unloading; /* 1 if X_i, M_i (and Schapery's memory) came from closed forms
                              * on the unloading ramp, with only a^2 integrated */
  size_t unknowns;         /* size of the DAE that IDA integrated */
  size_t terms;            /* Prony terms of the material */
  size_t terms_merged;     /* fast terms merged into the relaxed modulus on unloading */
  double merge_bound;      /* their bound on |dp| after t_m, relative to k_inf delta_scale */
  int direct_unloading;    /* 1 if the closed-form Schapery unloading was solved point by point
                            * (setae_solver_set_direct_unloading): no IDA; steps then counts its
                            * grid points and residual_evals its evaluations of G */
} setae_summary;

typedef struct setae_solver setae_solver;

/* The solver keeps its own copy of the scene, which must pass setae_scene_check (its status
 * otherwise). SETAE_ERR_UNSUPPORTED for a discrete foundation: setae/discrete.h runs those. */
int setae_solver_create(const setae_scene *scene, setae_solver **out);
void setae_solver_free(setae_solver **s);
/* Replaces the solver's copy of the scene (checked as by create), keeping every setting made on
 * the solver (rtol if set, else the new scene's; output times, summary-only, ...): one handle serves a sweep of scenes. The
 * results of the last run are no longer available. A solver is used by one thread at a time;
 * solvers share no state, so each thread may run its own. */
int setae_solver_set_scene(setae_solver *s, const setae_scene *scene);

/* Overrides the scene's rtol. */
int setae_solver_set_rtol(setae_solver *s, double rtol);
/* Explicit output times (sorted, >= 0), replacing the scene's n equally spaced times. Times past
 * the end of the run are not reported. */
int setae_solver_set_output_times(setae_solver *s, size_t n, const double t[]);
/* Pressure profiles p(r,t) at the times t[] (sorted, >= 0), nr >= 2 points each on [0, a(t)]
 * (a single point r = 0, p = 0 once the contact is lost). Times past the end are not reported. */
int setae_solver_set_pressure_times(setae_solver *s, size_t n, const double t[], size_t nr);
size_t setae_solver_npressure(const setae_solver *s);
const setae_pressure_row *setae_solver_pressure(const setae_solver *s);

/* 1 (default): the loading stage of a displacement protocol (non-adhesive advance, a^2 = 2 R
 * delta0) is evaluated in closed form and IDA starts at t_m; 0: IDA integrates it too. */
int setae_solver_set_closed_form_loading(setae_solver *s, int on);

/* 1 (default): where a displacement protocol unloads in one linear ramp, every internal variable
 * is a closed form of t on it (X_i), or of t and a^2 (M_i, and Schapery's memory integral: see
 * src/lib/schapery_cf.c), so the DAE keeps them as algebraic equations, gets an analytic
 * Jacobian, and only a^2 enters IDA's error test; fast Prony terms may then be merged (below).
 * 0: the internal variables (and the n(n+2) Schapery moments) are integrated, as for every other
 * protocol. */
int setae_solver_set_closed_form_unloading(setae_solver *s, int on);

/* 1 (default): where the unloading is in closed form (above) and the law is Schapery's, a^2 is
 * fixed at each time by an algebraic condition of closed forms (s = s_m pinned, G(s, t) = p_c^2
 * receding), so the unloading stage is solved point by point without IDA: the events are roots
 * of closed-form functions of t (incubation end, detachment G(0, t) = p_c^2, dQ/dt = 0), found to
 * roundoff by Brent's method on a grid of the IDA path's step cap. rtol then no longer limits
 * the event values. 0: IDA integrates a^2 (the closed-form formulation above). */
int setae_solver_set_direct_unloading(setae_solver *s, int on);

/* Budget for merging fast Prony terms into the relaxed modulus on unloading, where the memory is
 * in closed form: the fastest terms are merged while their summed bound on the pressure they
 * add after t_m stays <= tol k_inf delta_scale (delta_scale = the largest |delta0| of the
 * protocol; the bound is in schapery_cf.c). Default: rtol/10. 0 turns merging off. */
int setae_solver_set_merge_tol(setae_solver *s, double tol);

/* Cap on the total number of integrator steps of one run (default 2e6). Exceeding it fails the
 * run with IDA_TOO_MUCH_WORK. */
int setae_solver_set_max_steps(setae_solver *s, long max_steps);
/* 1 (default) to include event and breakpoint rows in the output, 0 to leave them out. */
int setae_solver_set_event_rows(setae_solver *s, int on);
/* 1: summary only, no rows at all (neither output nor event rows; pressure profiles asked for
 * are still made). The integration is the same, so the summary is bitwise the one of a run with
 * rows. 0 (default): rows. */
int setae_solver_set_summary_only(setae_solver *s, int on);

/* Runs the scene. On failure returns SETAE_ERR_SOLVER (or another status) and leaves a one-line
 * message, naming the SUNDIALS flag (e.g. "IDASolve returned IDA_CONV_FAIL at t = ..."), in
 * setae_solver_message; the rows and summary must then not be used. */
int setae_solver_run(setae_solver *s);

const char *setae_solver_message(const setae_solver *s);
const setae_summary *setae_solver_summary(const setae_solver *s);
size_t setae_solver_nrows(const setae_solver *s);
const setae_row *setae_solver_rows(const setae_solver *s);

#ifdef __cplusplus
}
#endif
#endif
