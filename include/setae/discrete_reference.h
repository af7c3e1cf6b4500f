/* setae/discrete_reference.h: an independent reference for the discrete pillar array (eq. 19) at
 * small N, by a different method than the engine of setae/discrete.h (and kept apart from it).
 *
 * The model is the engine's (eq. 19): pillars j = 0..n-1, E_inf* w_j(t) = sum_k C_jk
 * (Phi * dP_k)(t), Phi(t) = 1 - sum_i h_i exp(-t/theta_i), rho = Phi(0) = 1 - sum_i h_i. A pillar
 * is free (P_j = 0) or attached (w_j = g_j(t) = delta0(t) - f_j). Forces are compressive positive,
 * displacements positive into the array.
 *
 * The method. Per pillar and creep term the hereditary variable
 *     u_ik(t) = int_0^t (1 - exp(-(t - s)/theta_i)) dP_k(s),   theta_i u_ik' = P_k - u_ik,
 * which is continuous across the jumps of P at events, so that (Phi * dP_k) = rho P_k + U_k with
 * U_k = sum_i h_i u_ik, and E_inf* w = C W, W_k = rho P_k + U_k. On a fixed attached set S (F the
 * others, P_F = 0, W_F = U_F) the forces are ELIMINATED: the rows S of eq. 19 give
 *     C_SS W_S = E_inf* g_S - C_SF U_F,          P_S = (W_S - U_S)/rho,
 * one dense Cholesky solve (GSL) with C_SS, refactored at every change of S. Between events the
 * u_ik then obey a linear constant-coefficient ODE with a forcing linear in t on each protocol
 * piece; it is integrated by CVODE (BDF, dense direct linear solver, rtol as given, atol
 * rtol 1e-2 P_s on the scale P_s = E_inf* L/c0 of one pillar's force, L the largest |delta0| of the
 * protocol knots) with CVODE's rootfinding on one scaled function per pillar, all of them oriented
 * so that an event is a RISING crossing:
 *   free pillar      touch     (g_j - w_j)/L,  w_j = (C W)_j/E_inf*;
 *   attached pillar  none      -P_j/P_s;
 *                    slp       -(g_j + dl_max)/L;
 *                    pc        -(P_j + P_c)/P_c;
 *                    schapery  (rho P_j^2 + sum_i h_i v_ij)/P_c^2 - 1 while P_j < 0, else -1,
 *                              theta_i v_ij' = min(P_j, 0)^2 - v_ij (extra ODE states), v_j
 *                              reset to 0 at t0_j, the moment P_j turns tensile (a further root
 *                              -P_j/P_s per pillar, or a jump at an event), so that
 *                              sum_i h_i v_ij = int_{t0_j}^t Phi'(t - tau) P_j(tau)^2 dtau
 *                              (when that root fires, t0_j is its instant even if P_j there is
 *                              exactly 0, as CVODE often returns it; at an event the memory is
 *                              kept only for a pillar tensile at t-, from the state, not a flag);
 * plus, on unloading (t >= t_m), dQ/dt (Q = sum P_j, dQ/dt from the same elimination
 * differentiated in t), whose rising zeros are the smooth minima of Q. Protocol knots are stop
 * times. Pillars with f_j = +inf (outside a flat punch) are inert.
 * The engine instead integrates a DAE with the forces as algebraic unknowns (IDA); nothing of its
 * code (src/lib/discrete/engine*, setae/discrete.h) is used here, and the creep spectrum is the
 * reference's own (setae_reference_creep_spectrum of setae/reference.h, from the material's g_i,
 * tau_i only), so that neither the DAE formulation nor the library's interconversion can cancel.
 *
 * Events. At an instant t_e (a root, or a step of delta0 at 0+) the rule of eq. 19 is applied with
 * the hereditary state held: the forces are recomputed, every pillar then past its criterion (the
 * one whose root fired, and every other one within EV_TOL = 1e-10 of its threshold in the scaled
 * units above, so that the members of a symmetric ring go together) detaches or touches, the
 * forces are recomputed on the new set, and so on until no pillar is past (an avalanche; a pillar
 * that left at t_e does not touch again at t_e). The step at 0+ is swept elastically (u = 0): on a
 * fixed set every force and tip displacement is linear in delta0, so the sweep from 0 to
 * delta0(0+) goes exactly from one event value of delta0 to the next (the schapery criterion at
 * 0+ has no memory: P_j = -P_c/sqrt(rho)).
 *
 * Outputs: Q_m = Q(t_m-), t_m = setae_protocol_t_unload; t_inc the first detachment instant, with
 * Q_inc = Q(t_inc-); Q_pulloff the minimum of Q(t) over t >= t_m, taken over the values just
 * before and just after every event, the protocol knots and the smooth minima (dQ/dt = 0);
 * t_end the instant at which the last attached pillar leaves on unloading. Q and P at requested
 * times are right-continuous (after the events at that instant; Q(0) is Q(0+)).
 *
 * The run ends at t_stop, at the last knot of a table, or, once t >= t_m with no pillar attached
 * while the protocol only retracts from then on (step-hold-retract, or a load-unload table), at
 * that moment (outputs after it are 0: no force without contact).
 *
 * Accuracy (tests/test_validation_discrete_reference.c): CVODE's global error is about 100 rtol,
 * and P = (W - U)/rho loses a further factor up to 1/(rho Psi(t)) late in a hold. Measured with
 * rho = 1/8: forces to ~1e-11 of P(0+) at rtol 1e-12 (one pillar) and to 9e-11 of P(0+), 6e-10 of
 * the present force, at rtol 1e-14 (37 pillars on a half-space); event times to ~3e-12. A closed
 * form (eigen-decomposition of the constant matrix on each piece) would do better; not done here.
 *
 * Cost: O(n^3) per change of set and O(n^2 (terms + 1)) per right-hand side: n up to ~200. */
#ifndef SETAE_DISCRETE_REFERENCE_H
#define SETAE_DISCRETE_REFERENCE_H

#include <stddef.h>

#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h" /* setae_adhesion_law */

#ifdef __cplusplus
extern "C" {
#endif

/* The input (nothing is retained after the call; the caller owns every array). */
typedef struct {
  size_t n;            /* pillars, 1 <= n <= 2000 */
  const double *x, *y; /* site positions [length] (may be NULL; used for r_contact_max only) */
  const double *f;     /* punch profile over each pillar [length]: >= 0 finite, or +inf (never
                          reached, e.g. outside a flat punch) */
  double c0;           /* diagonal compliance per unit E_inf* [1/length], > 0 */
  const double *C;     /* n*n row-major compliance per unit E_inf* [1/length], symmetric to 1e-12
                          relative; C[j n + j] is ignored (c0 is used); C_SS must be positive
                          definite for every set S that occurs */
  double E_inf;        /* E_inf* [pressure] > 0 */
  const setae_material *mat;      /* relaxation data g_i, tau_i only */
  const setae_protocol *protocol; /* displacement control */
  setae_adhesion_law law;
  double P_c;    /* pc, schapery: critical pillar force > 0 [force] */
  double dl_max; /* slp: >= 0 [length] */
  double rtol;   /* CVODE relative tolerance in [1e-14, 1e-6]; 0: 1e-12 */
  double t_stop; /* end of the run (NaN or 0: see above) */
  size_t n_times;      /* output times (sorted, >= 0), may be 0 */
  const double *times;
} setae_discrete_reference;

typedef struct {
  double t_m, Q_m;
  double t_inc, Q_inc;         /* NaN: no detachment */
  double t_pulloff, Q_pulloff; /* NaN when t_m is never passed */
  int pulloff_at_event;        /* 1: the minimum is the value just before (or after) an event */
  double t_end;                /* NaN: still attached at the end */
  int detached;                /* 1: no pillar attached at the end */
  size_t detach_instants;      /* instants with at least one detachment */
  size_t detach_events;        /* pillar detachments in all */
  size_t largest_avalanche;    /* most pillars detached at one instant */
  size_t touch_events, n_contact_max;
  double r_contact_max;        /* largest |x_j| of a pillar ever attached (NaN without x, y) */
  double t_last;               /* last time reached */
  long steps, restarts;        /* CVODE steps in all, CVODE (re)starts */
} setae_discrete_reference_summary;

/* Runs the reference. Q[n_times] (may be NULL) receives Q(t_k), P[n_times * n] (may be NULL) the
 * pillar forces P_j(t_k) at P[k n + j]. 0 on success; SETAE_ERR_INVALID for bad input (NULL
 * pointers, sizes, an asymmetric C, f < 0, a force-control protocol, unsorted times, a law
 * parameter out of range), SETAE_ERR_NOMEM, SETAE_ERR_ROOT (creep spectrum), SETAE_ERR_SOLVER
 * (a CVODE failure, a C_SS that is not positive definite, or an avalanche that does not settle in
 * 2n + 4 rounds). On failure *out and the outputs hold no meaningful values. */
int setae_discrete_reference_run(const setae_discrete_reference *in,
                                 setae_discrete_reference_summary *out, double *Q, double *P);

#ifdef __cplusplus
}
#endif
#endif
