/* baselines.h: the benchmark's baseline methods (not part of libsetae): a direct Volterra
 * discretization (product trapezoidal rule on a uniform grid, O(N^2)) and an explicit GSL
 * integrator (rk8pd) on setae's internal-variable equations with events found by bisection.
 *
 * Scene: Winkler-type foundation, stiffness k_inf, normalized Prony relaxation
 * Psi(t) = 1 + sum g_i exp(-t/tau_i) (creep Phi = 1 - sum h_k exp(-t/theta_k)), paraboloid R,
 * displacement step delta00 at 0+, held to t_m, retracted at speed V (eq. 54), unloading law
 * SLP (dl_max) or Schapery (p_c). All quantities in the same consistent units. */
#ifndef SETAE_BENCH_BASELINES_H
#define SETAE_BENCH_BASELINES_H

#include <stddef.h>

typedef struct {
  size_t n;                     /* Prony terms */
  const double *g, *tau;        /* relaxation */
  const double *h, *theta;      /* creep (for Schapery) */
  double rho;                   /* 1/(1 + sum g) */
  double k_inf, R, delta00, t_m, V;
  int schapery;                 /* 0: SLP with dl_max, 1: Schapery with p_c */
  double dl_max, p_c;
} bl_scene;

typedef struct {
  double t_inc, Q_off, t_end;   /* events (NaN if not found) */
  size_t nout;                  /* output times given by the caller */
  const double *tout;
  double *Q, *a;                /* caller-allocated, nout each: Q(t), a(t) at tout */
  long steps;                   /* grid steps (volterra) or accepted steps (explicit) */
  long rhs_evals;               /* kernel sums (volterra) or RHS evaluations (explicit) */
  int status;                   /* 0 ok, nonzero: failed (see msg) */
  char msg[160];
} bl_result;

/* Direct Volterra discretization with N uniform steps on [0, t_final]: the hereditary integrals
 * are product-trapezoidal sums over the whole history at every step (O(N^2)); the contact area
 * at each step comes from the active condition; events are located by linear interpolation of
 * their condition between grid points; outputs by linear interpolation. */
void bl_volterra(const bl_scene *sc, size_t N, double t_final, bl_result *res);

/* GSL rk8pd (gsl_odeiv2 driver, rtol = atol scaled) on the same internal variables as setae,
 * with the algebraic contact area solved inside the right-hand side; event times by bisection
 * on re-integrations from the last accepted output. */
void bl_explicit(const bl_scene *sc, double rtol, double t_final, bl_result *res);

/* The explicit method's step budget (default 1e7 steps); exceeding it is a reported failure. */
void bl_set_max_steps(long n);

#endif
