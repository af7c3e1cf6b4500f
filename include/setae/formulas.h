/* setae/formulas.h: the paper's closed-form results next to the converged numerics, with a
 * verdict on whether each can be trusted at the scene's parameters (issue 13).
 *
 * Scope: a homogenized scene (Winkler or fibrillar foundation, k_inf [pressure/length]) with a
 * sphere R, the step-hold-retract protocol under displacement control (eq. 54: a step delta00 held
 * to t_m, retracted at speed V) and either
 *   law slp      : the exact results of Section 2 (eqs. 4-6, 9, 90 with gamma = 1), any material;
 *   law schapery : the fast-unloading asymptotics of Section 5 (eqs. 61-90), with the critical
 *                  pressure p_c and pbar_c = p_c/k_inf [length] (b Gc/(chi E_inf) = (p_c/E_inf)^2,
 *                  chi an area: validation/ERRATA.md E3).
 * Every other scene (law none or pc, force control, a table, a discrete array) has no formula;
 * setae_formulas_create then succeeds and setae_formulas_nrows is 0, with the reason in
 * setae_formulas_why_none.
 *
 * The Section 5 formulas as used here (Q_s = pi k_inf R delta00^2, a_m^2 = 2 R delta00,
 * D = t_inc - t_m, D0 = sqrt(rho) pbar_c/V, T = rho delta00/V):
 *   eq. 61  int_0^D Phi(D - u) Psi(u) int_0^u Psi du = pbar_c^2/(2 V^2)   (exact; Phi(t_inc - tau),
 *           ERRATA E5), solved by GSL quadrature and Brent;
 *   eq. 69  D = D0 (eps read as eps1, ERRATA E7);
 *   eq. 79  a^2 = a_m^2 (1 - V (t - t_inc)/(rho delta00)), t_inc from eq. 69; compared at the
 *           half-debonding time t_h = t_m + D0 + T/2 of the formula (a = a_m/sqrt 2);
 *   eq. 85  Q_off = Q(t_inc) = Q(t_m) - pi a_m^2 p_c/sqrt(rho), with eq. 86 Q(t_m) = Q_s: the
 *           pull-off force only for pbar_c >= sqrt(rho) delta00 (ERRATA E8);
 *   E8      below that threshold the pull-off is smooth, Q_off = -pi k_inf R pbar_c^2/rho (derived
 *           in ERRATA E8, not in the paper);
 *   eq. 87  delta0(t_inc) = delta00 - sqrt(rho) pbar_c;
 *   eq. 89  t_end - t_inc = T; with eq. 69, t_end - t_m = D0 + T;
 *   eq. 90  gamma = 1/rho, the slope of (a_m^2 - a^2)/a_m^2 against V (t - t_inc)/delta00
 *           (least squares over the converged (t_inc, t_end)).
 * Prony materials: every formula above is stated in terms of rho = Phi(0) = 1/Psi(0) only, and
 * eq. 61 takes the spectrum's Phi and Psi, so they are used as they stand. Eq. 65's eta (stated
 * only for the standard solid, "1/eta proportional to tau_R") is read as the spectrum's initial
 * slope eta = -Psi'(0)/Psi(0) = Phi'(0)/Phi(0) = rho sum g_i/tau_i (= (1 - rho)/tau_R for the
 * standard solid), and tau_R as sum g_i tau_i/sum g_i (the summary's tau_R).
 *
 * The validity criterion (measured in validation/README.md, "Issue 13", from the maps of
 * validation/bench/formulas_map.c; tested by tests/test_validation_formulas.c). Small parameters:
 *   eps1 = delta00/(V tau_R) (eq. 10);
 *   etaD0 = eta D0 (= (1 - rho) sqrt(rho) (pbar_c/delta00) eps1 for the standard solid);
 *   mu_inc = 1 - rho Psi(D0), the fraction of the glassy modulus relaxed over the incubation
 *            (= etaD0 to first order; smaller for broad spectra, whose fast terms saturate);
 *   mu_end = 1 - rho Psi(D0 + T), the same over incubation and debonding;
 *   dwell = Psi(t_m) - 1 = sum g_i exp(-t_m/tau_i), the long-dwell error (ERRATA E9).
 * The predicted error E of each formula: a first-order estimate E1 in the relaxed fractions
 * (mu_deb = mu_end - mu_inc; for the standard solid each E1 is the exact first-order error, fitted
 * on the maps to 1e-3), amplified beyond first order as A_k(E1, mu) = E1/(1 - k mu) (infinite for
 * k mu >= 1, where no estimate is given), plus the dwell floor:
 *   eq. 69        A_2(mu_inc/3, mu_inc)            (D = D0 (1 + eta D0/3), ERRATA E7)
 *   eq. 87        sqrt(rho) P A_2(mu_inc/3, mu_inc) (P = pbar_c/delta00; difference over delta00)
 *   eq. 85        A_2.5((mu_inc/6) 2x/(2x - 1) + 0.15 mu_deb, mu_end) + 1.5 dwell, x = P/sqrt(rho);
 *                 below the threshold x < 1: "does not apply: below the strong-adhesion threshold"
 *   E8            A_2(mu_inc/3, mu_end) + 1.5 dwell (below the threshold only)
 *   eq. 89        A_2(mu_inc + mu_deb/2, mu_end) + 1.5 dwell
 *   eq. 89 + 69   (D0 E69 + T E89)/(D0 + T), dwell as eq. 89
 *   eq. 79        A_2(x mu_inc/3 + (mu_inc + mu_deb/2)/2, mu_end)/sqrt(2) + 1.5 dwell (difference
 *                 in a(t_h) over a_m)
 *   eq. 90        as eq. 89
 *   eq. 86        dwell/(1 + dwell)                 (exact: Q(t_m) = Q_s Psi(t_m))
 *   eq. 61 and the Section 2 results: exact (E = 0).
 * Verdict: "holds" if E <= 1e-2, "rough" if E <= 1e-1, else "does not apply", with the reason:
 * the larger contribution to E ("outside the fast-unloading regime" for mu, "short dwell" for
 * dwell), or the threshold. On the maps (4437 points, three materials, rho = 0.01, 0.1, 0.5) the
 * criterion never puts a formula in a better class than its true error, and agrees with the
 * true class at 95-100 % of the points (eq. 87 on the Prony spectra: 65-80 %, conservative);
 * validation/README.md, "Issue 13". */
#ifndef SETAE_FORMULAS_H
#define SETAE_FORMULAS_H

#include <stddef.h>

#include "setae/material.h"
#include "setae/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  /* Section 5, law schapery */
  SETAE_FORMULA_EQ61 = 0,  /* t_inc - t_m, exact quadrature */
  SETAE_FORMULA_EQ69,      /* t_inc - t_m = sqrt(rho) pbar_c/V */
  SETAE_FORMULA_EQ79,      /* a(t_h) = a_m/sqrt(2) */
  SETAE_FORMULA_EQ85,      /* Q_off = Q_s - pi a_m^2 p_c/sqrt(rho) */
  SETAE_FORMULA_E8,        /* Q_off = -pi k_inf R pbar_c^2/rho (below the threshold) */
  SETAE_FORMULA_EQ86,      /* Q(t_m) = Q_s */
  SETAE_FORMULA_EQ87,      /* delta0(t_inc) = delta00 - sqrt(rho) pbar_c */
  SETAE_FORMULA_EQ89,      /* t_end - t_inc = rho delta00/V */
  SETAE_FORMULA_EQ89_69,   /* t_end - t_m = (sqrt(rho) pbar_c + rho delta00)/V */
  SETAE_FORMULA_EQ90,      /* gamma = 1/rho */
  /* Section 2, law slp: exact */
  SETAE_FORMULA_SLP_TINC,  /* eqs. 5, 9: t_inc - t_m = dl_max/V */
  SETAE_FORMULA_SLP_QM,    /* eq. 4 at t_m: Q(t_m) = Q_s Psi(t_m) */
  SETAE_FORMULA_SLP_QINC,  /* eq. 4 at t_inc */
  SETAE_FORMULA_SLP_QOFF,  /* eq. 4: the global minimum of Q (kink or smooth) */
  SETAE_FORMULA_SLP_A,     /* eq. 6: a(t_h) = a_m/sqrt(2), t_h = t_inc + delta00/(2V) */
  SETAE_FORMULA_SLP_TEND,  /* t_end - t_m = (dl_max + delta00)/V */
  SETAE_FORMULA_SLP_DEND,  /* delta0(t_end) = -dl_max */
  SETAE_FORMULA_SLP_EQ90,  /* gamma = 1 */
  SETAE_FORMULA_COUNT
} setae_formula_id;

typedef enum {
  SETAE_VERDICT_HOLDS = 0,         /* predicted error <= 1 % */
  SETAE_VERDICT_ROUGH = 1,         /* <= 10 % */
  SETAE_VERDICT_DOES_NOT_APPLY = 2, /* > 10 %, or outside the formula's statement */
  SETAE_VERDICT_UNVERIFIED = 3     /* the converged answer is not confirmed: its convergence
                                    * check failed or moved it too far, or it has no value */
} setae_verdict;

/* Static name: "holds", "rough", "does not apply", "unverified". */
const char *setae_verdict_name(setae_verdict v);

/* The parameters the formulas and the criterion need (times, lengths, forces in the scene's
 * units). */
typedef struct {
  int law;          /* SETAE_ADHESION_SCHAPERY or SETAE_ADHESION_SLP */
  double k_inf, R;  /* [pressure/length], [length] */
  double delta00, t_m, V;
  double p_c;       /* schapery [pressure] (NaN for slp) */
  double dl_max;    /* slp [length] (NaN for schapery) */
  /* derived */
  double rho, tau_R, eta;        /* eta = rho sum g_i/tau_i [1/time] */
  double pbar_c, P;              /* p_c/k_inf [length], pbar_c/delta00 */
  double threshold;              /* sqrt(rho): the strong-adhesion threshold of P (eq. 85) */
  double eps1, D0, T, etaD0;     /* eq. 10; sqrt(rho) pbar_c/V; rho delta00/V; eta D0 */
  double mu_inc, mu_end, dwell;  /* see the header comment */
  double a_m, Q_s;               /* sqrt(2 R delta00), pi k_inf R delta00^2 */
  /* issue 21, law schapery: the terms that relax before t_inc (the fast terms: tau_i <
   * D0_r/SETAE_FORMULAS_FAST, with D0_r = sqrt(rho_r) pbar_c/V of the relaxed rho_r below, found
   * by iterating from no fast term), their weight g_fast = sum g_i, and the relaxed problem the
   * unloading then sees: rho_r = 1/(1/rho - g_fast), D0_r, T_r = rho_r delta00/V, and the slow
   * terms' mu_inc_r, mu_end_r and eta_r (with rho_r). lag_fast = rho_r sum_fast g_i (tau_i/D0_r)
   * (1 - exp(-D0_r/tau_i)) is what the fast terms have not yet relaxed, averaged over the
   * incubation. With
   * n_fast > 0 the predicted error of a Section 5 formula is (setae_formulas_judge)
   *   E = (|f(rho) - f(rho_r)|/s + E_r)/(1 - E_r),
   * f the formula (eq. 79: f(rho_r) is the relaxed a at the formula's own t_h), s its scale
   * (|f(rho_r)|, a_m for eq. 79, delta00 for eq. 87), E_r the
   * criterion of the header comment on the relaxed problem, its mu_inc and mu_end raised by
   * lag_fast (what the fast terms have not relaxed acts as relaxation). n_fast = 0: rho_r = rho and the
   * criterion as it was. */
  size_t n_fast;
  double g_fast, rho_r, D0_r, T_r, mu_inc_r, mu_end_r, eta_r, lag_fast;
} setae_formulas_params;

/* A Prony term is fast when tau_i < (the incubation D0_r)/SETAE_FORMULAS_FAST, and only while a
 * slow term remains (a spectrum all of whose terms are fast is left to the criterion as it was:
 * far outside the fast-unloading regime). Factor 1, not 10: on the bimodal family of
 * tests/test_formulas_fast_terms.c the first-order criterion is optimistic already for
 * D0/tau_i = 2..7 (eq. 69 at tau_f = 1e-3: predicted 0.88 %, true 1.02 %), where the relaxed
 * problem with the lag bounds it (validation/README.md, "Issue 21: fast terms"). */
#define SETAE_FORMULAS_FAST 1.0

/* The parameters of a step-hold-retract, displacement-controlled Schapery (p_c [pressure]) or
 * SLP (dl_max [length]) problem with material m; out is filled (derived fields included).
 * SETAE_ERR_INVALID for a NULL or non-finite argument or a value out of range. */
int setae_formulas_params_set(const setae_material *m, int law, double k_inf, double R,
                              double delta00, double t_m, double V, double p_c_or_dl_max,
                              setae_formulas_params *out);

/* The closed-form value of formula id (not eq. 61; see setae_formulas_eq61) at p, in the unit of
 * setae_formulas_unit(id). NaN if id does not belong to p's law. */
double setae_formulas_value(setae_formula_id id, const setae_formulas_params *p);

/* Eq. 61 (read with Phi(t_inc - tau), ERRATA E5): D = t_inc - t_m from
 * int_0^D Phi(D-u) Psi(u) int_0^u Psi dv du = pbar_c^2/(2 V^2), by GSL's adaptive quadrature
 * (relative tolerance 1e-13) and Brent's method on log D (bracket from the bounds rho D^2/2 <= F
 * <= D^2/(2 rho^2), ERRATA E6). Thread-safe (no static state). SETAE_ERR_ROOT if the root or the
 * quadrature failed, SETAE_ERR_NOMEM. */
int setae_formulas_eq61(const setae_material *m, double pbar_c, double V, double *D);
/* The left side F(D) of eq. 61 (same quadrature); NaN on failure. */
double setae_formulas_eq61_F(const setae_material *m, double D);

/* The criterion: the predicted relative error of formula id at p (0 for the exact results),
 * the verdict, and a static reason (never NULL). For eq. 85 below the threshold and E8 above it
 * the verdict is "does not apply" whatever the error. */
setae_verdict setae_formulas_judge(setae_formula_id id, const setae_formulas_params *p,
                                   double *predicted, const char **reason);

/* The verdict of a printed row, from the criterion's verdict `predicted` (setae_formulas_judge),
 * the measured difference rel_diff from the converged answer and the convergence check
 * (convergence; checked = 0 when no check was asked for). Never better than the measured class
 * (rel_diff <= 1e-2 holds, <= 1e-1 rough, else does not apply) nor than the prediction; a
 * predicted "does not apply" stays. "unverified" when the converged answer has no value, or a
 * check was asked for and failed (convergence NaN) or moved the answer by more than a tenth of
 * max(rel_diff, 1e-2). *reason (if not NULL) is set to a static string when the measurement
 * decides, and left alone otherwise. */
setae_verdict setae_formulas_verdict(setae_verdict predicted, double rel_diff, double convergence,
                                     int checked, const char **reason);

/* Static strings of a formula: its equation label ("61", "69", ..., "E8", "2:5"), the quantity
 * ("t_inc - t_m"), and its unit ("time", "length", "force", "1"). */
const char *setae_formulas_label(setae_formula_id id);
const char *setae_formulas_quantity(setae_formula_id id);
const char *setae_formulas_unit(setae_formula_id id);

/* The small parameters that control formula id, as a mask of these bits (0 for the exact rows:
 * eq. 61, the Section 2 results). */
enum {
  SETAE_SMALL_EPS1 = 1,   /* eps1 (eq. 10) */
  SETAE_SMALL_ETAD0 = 2,  /* eta D0 */
  SETAE_SMALL_MU_INC = 4, /* mu_inc */
  SETAE_SMALL_MU_END = 8, /* mu_end */
  SETAE_SMALL_DWELL = 16, /* Psi(t_m) - 1 */
  SETAE_SMALL_P = 32      /* pbar_c/delta00 against the threshold sqrt(rho) */
};
unsigned setae_formulas_controls(setae_formula_id id);

/* One printed row. */
typedef struct {
  setae_formula_id id;
  double value;      /* the formula */
  double converged;  /* the solver at rtol */
  double check;      /* the solver at rtol_check (NaN if not run or failed) */
  double rel_diff;   /* |value - converged|/scale: scale = |converged|, a_m for a(t_h), delta00
                      * for delta0(t_inc) and delta0(t_end) (quantities that vanish or change sign) */
  double convergence;/* |converged - check|/|check|, the numerical uncertainty (NaN: not run) */
  double predicted;  /* the criterion's predicted error */
  setae_verdict verdict;
  const char *reason;
} setae_formula_row;

typedef struct setae_formulas setae_formulas;

/* A handle for scene (copied). Always SETAE_OK for a scene that passes setae_scene_check (its
 * status otherwise); when no formula applies, nrows stays 0 after run and why_none says why. */
int setae_formulas_create(const setae_scene *scene, setae_formulas **out);
void setae_formulas_free(setae_formulas **f);
/* rtol of the converged run (default 1e-10) and of the convergence check (default 1e-12; 0 runs
 * no check). Each in [1e-14, 1e-2] (or 0 for the check). */
int setae_formulas_set_rtol(setae_formulas *f, double rtol, double rtol_check);
/* 1 (default): also the run with output times that eqs. 79 and 90 need; 0: those rows get NaN
 * converged values (the map of validation/bench runs only the summary). */
int setae_formulas_set_curves(setae_formulas *f, int on);
/* Evaluates the formulas and runs the solver. SETAE_ERR_SOLVER (message in setae_formulas_message)
 * if the converged run failed; a failed check run (capped at 20000 IDA steps) only leaves check
 * and convergence NaN. */
int setae_formulas_run(setae_formulas *f);
const char *setae_formulas_message(const setae_formulas *f);
/* NULL when formulas apply, else a static one-line reason ("law none: ..."). */
const char *setae_formulas_why_none(const setae_formulas *f);
const setae_formulas_params *setae_formulas_get_params(const setae_formulas *f);
size_t setae_formulas_nrows(const setae_formulas *f);
const setae_formula_row *setae_formulas_rows(const setae_formulas *f);
/* rtol used for the converged run and the check. */
double setae_formulas_rtol(const setae_formulas *f);
double setae_formulas_rtol_check(const setae_formulas *f);

#ifdef __cplusplus
}
#endif
#endif
