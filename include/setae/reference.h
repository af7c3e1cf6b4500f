/* setae/reference.h: an independent reference for adhesive unloading under the Schapery and
 * critical-pressure laws, by a different method than the solver (kept apart from it).
 *
 * Scene: Winkler-type foundation (k_inf, Prony material), paraboloid R, displacement step
 * delta00 held to t_m and retracted at speed V (eq. 54). Every material point v = r^2 < a_m^2
 * has the closed-form pressure history (eq. 55)
 *     p(v,t)/k_inf = Psi(t) (delta00 - v/(2R)) - V int_0^{t - t_m} Psi,      t > t_m,
 * and detaches at its own time t_d(v):
 *   pc:       p(v, t_d) = -p_c                              (Brent on the closed form);
 *   schapery: rho p^2 + sum_k W_k = (p_c/k_inf)^2 with W_k' = -W_k/theta_k + (h_k/theta_k) p^2
 *             from t0(v) (p(v,t0) = 0), integrated by CVODE with rootfinding (eqs. 58-59).
 * The contact radius is the inverse map, a(t)^2 = v with t_d(v) = t (Brent), and
 * Q(t) = pi k_inf int_0^{a^2} p(v,t) dv by Gauss-Legendre (p is linear in v). Internally time is
 * counted from t_m, so that short debonding after a long dwell keeps full precision.
 *
 * The reference takes only the relaxation data (g_i, tau_i) from the material. Its creep function
 * Phi(t) = 1 - sum_k h_k exp(-t/theta_k), Psi, int Psi and rho are its own
 * (setae_reference_creep_spectrum), so that an error in the library's interconversion
 * (setae/material.h: roots of the secular function) cannot cancel against the solver's use of
 * it. The method is a different one: with internal strains q_i of the Maxwell arms
 * (tau_i q_i' = eps - q_i) and the stress sigma = (1 + G) eps - sum g_i q_i, G = sum g_i, a creep
 * test (sigma = 1) is M q' = -K q + g/(1 + G), M = diag(g_i tau_i), K = diag(g_i) - g g^T/(1 + G),
 * a symmetric-definite pencil. With y = M^(1/2) q it is y' = -A y + u/sqrt(1 + G),
 *     A = diag(1/tau_i) - u u^T,   u_i = sqrt(g_i/((1 + G) tau_i)),
 * symmetric positive definite, and eps = rho (1 + sqrt(1 + G) u^T y). Hence the retardation rates
 * 1/theta_k are the eigenvalues lambda_k of A and, with its orthonormal eigenvectors v_k,
 *     h_k = rho (u^T v_k)^2 / lambda_k,        sum_k h_k = 1 - rho.
 * A is graded (its diagonal spans the decades of the spectrum), but D^(-1/2) A D^(-1/2) =
 * I - z z^T (D = diag A, |z|^2 <= 1 - rho) has condition number <= 1/rho. The eigenvalues come from
 * cyclic Jacobi with the stopping test |a_pq| <= eps sqrt(a_pp a_qq), which for such matrices
 * gives every eigenvalue to a relative error of order n eps/rho (Demmel & Veselic 1992), also the
 * small ones 12 decades below the largest, where a QR-based solver (absolute error eps |A|) would
 * lose them. It is the less accurate of the two conversions for very soft solids (for rho = 3.6e-5
 * its slowest theta differs from a 60-digit evaluation by 3e-12, the library's by 4e-17), within
 * that bound; tests/test_validation_interconversion.c compares them. */
#ifndef SETAE_REFERENCE_H
#define SETAE_REFERENCE_H

#include "setae/material.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  const setae_material *mat;
  double k_inf, R, delta00, t_m, V;
  int schapery; /* 1: Schapery, 0: critical pressure */
  double p_c;   /* [pressure] */
  double rtol;  /* CVODE relative tolerance (e.g. 1e-12) */
} setae_reference;

typedef struct {
  double t_inc, Q_inc, t_pulloff, Q_pulloff, t_end;
  double x_inc, x_pulloff, x_end; /* the same times on the unloading clock, t - t_m, exactly */
  int pulloff_at_kink;
} setae_reference_events;

/* The reference's own relaxation-to-creep conversion (above) of n terms g_i > 0, tau_i > 0:
 * writes theta[n] (descending), h[n] and *rho = 1/(1 + sum g). 0 on success, SETAE_ERR_INVALID
 * on bad data, SETAE_ERR_NOMEM, or SETAE_ERR_ROOT if Jacobi did not converge. */
int setae_reference_creep_spectrum(size_t n, const double g[], const double tau[], double theta[],
                                   double h[], double *rho);

/* t_d(v) for 0 <= v <= a_m^2. 0 on success, a negative setae status otherwise. */
int setae_reference_detach_time(const setae_reference *r, double v, double *t_d);
/* a(t)^2 for t >= t_m (a_m^2 before t_inc, 0 after t_end). */
int setae_reference_area(const setae_reference *r, double t, double *s);
/* Q(t) for t >= t_m. */
int setae_reference_force(const setae_reference *r, double t, double *Q);
/* t_inc = t_d(a_m^2), t_end = t_d(0), and the global minimum of Q on [t_m, t_end]. */
int setae_reference_solve(const setae_reference *r, setae_reference_events *ev);

#ifdef __cplusplus
}
#endif
#endif
