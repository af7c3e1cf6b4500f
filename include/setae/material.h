/* setae/material.h: linear viscoelastic materials as Prony series (generalized Maxwell model).
 *
 * Normalized relaxation function (normalized by the relaxed modulus):
 *     Psi(t) = 1 + sum_i g_i exp(-t/tau_i),     g_i >= 0, tau_i > 0,
 * so Psi(0) = 1 + sum g_i = 1/rho and Psi(inf) = 1.
 * Normalized creep function, exact Laplace-domain interconversion (s Psi^(s) * s Phi^(s) = 1):
 *     Phi(t) = 1 - sum_k h_k exp(-t/theta_k),   Phi(0) = rho, Phi(inf) = 1.
 * The retardation times interlace the relaxation times: theta_1 > tau_1 > theta_2 > ... > tau_n
 * (taus sorted descending), and each one is found by a GSL bracketing root solver on its own
 * interval, in terms of its offset from the neighbouring pole so that tiny g_i stay accurate.
 *
 * The standard solid (Section 2 of the paper) is the one-term case with g = (1-rho)/rho and
 * tau = tau_R; its creep function has theta = tau_R/rho and h = 1 - rho.
 *
 * Times are in the user's time unit; everything here is dimensionless otherwise. */
#ifndef SETAE_MATERIAL_H
#define SETAE_MATERIAL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct setae_material setae_material;

/* Creates a Prony material from n terms. Terms with g_i == 0 are dropped, terms with equal
 * tau_i are merged (their g_i summed); terms are stored sorted by tau descending.
 * Errors: SETAE_ERR_INVALID for n == 0 after dropping is allowed (purely elastic: Psi = Phi = 1),
 * but g_i outside [0, 1e60], tau_i outside [SETAE_SCALE_MIN, SETAE_SCALE_MAX] = [1e-60, 1e60]
 * (setae/scene.h), sum g_i > 1e60 (rho < 1e-60) or any non-finite value give SETAE_ERR_INVALID.
 * SETAE_ERR_ROOT if a retardation time could not be found. On success *out is owned by the
 * caller and must be released with setae_material_free. */
int setae_material_create_prony(size_t n, const double g[], const double tau[],
                                setae_material **out);

/* Standard solid: Psi(t) = 1 + (1-rho)/rho exp(-t/tau), 0 < rho < 1, tau > 0. */
int setae_material_create_standard_solid(double rho, double tau, setae_material **out);

/* Deep copy; NULL on allocation failure. */
setae_material *setae_material_clone(const setae_material *m);

/* Accepts NULL; sets *m to NULL. */
void setae_material_free(setae_material **m);

/* Number of relaxation terms (after dropping/merging). Equal to the number of retardation terms. */
size_t setae_material_nterms(const setae_material *m);
/* Arrays of length nterms, sorted by time descending; owned by the material. */
const double *setae_material_g(const setae_material *m);
const double *setae_material_tau(const setae_material *m);
const double *setae_material_h(const setae_material *m);
const double *setae_material_theta(const setae_material *m);

/* rho = Psi(inf)/Psi(0) = 1/(1 + sum g_i), the relaxed/instantaneous modulus ratio. */
double setae_material_rho(const setae_material *m);

/* The fast-term merge shared by the engines (homogenized closed-form unloading, discrete): a
 * relaxation term much faster than the protocol has relaxed, so it is dropped from Psi (its weight
 * is already in the relaxed modulus) and the creep spectrum of the terms that remain is computed
 * again by the exact interconversion. b[i] >= 0 is the caller's bound on what term i (in m's order,
 * tau descending) can contribute, in the caller's relative units; terms are taken from the fastest
 * while the sum of their bounds stays <= tol, keeping at least min_keep terms. On success
 * *n_merged terms were merged with the bound sum *bound, and *out is the reduced material, or NULL
 * when nothing was merged (also when the interconversion would drop or merge a remaining term
 * itself). Errors as setae_material_create_prony; *out NULL then. */
int setae_material_merge_fast(const setae_material *m, const double b[], double tol,
                              size_t min_keep, setae_material **out, size_t *n_merged,
                              double *bound);

/* Psi(t) for t >= 0. */
double setae_material_relaxation(const setae_material *m, double t);
/* integral_0^t Psi(s) ds = t + sum g_i tau_i (1 - exp(-t/tau_i)), computed with expm1. */
double setae_material_relaxation_integral(const setae_material *m, double t);
/* Phi(t) for t >= 0. */
double setae_material_creep(const setae_material *m, double t);
/* dPhi/dt = sum h_k/theta_k exp(-t/theta_k). */
double setae_material_creep_rate(const setae_material *m, double t);

#ifdef __cplusplus
}
#endif
#endif
