/* setae/fit.h: Prony series from measured moduli (DMA data): reading the data file, the
 * non-negative least-squares solve, the trust-region refinement, and the material file.
 *
 * Model (generalized Maxwell, the moduli in the data's unit, t in s, omega in rad/s):
 *     E(t)      = E_inf + sum_i E_i exp(-t/tau_i)
 *     E'(omega) = E_inf + sum_i E_i (omega tau_i)^2 / (1 + (omega tau_i)^2)
 *     E''(omega)=         sum_i E_i (omega tau_i)   / (1 + (omega tau_i)^2)
 * with E_inf > 0, E_i >= 0, tau_i > 0. In setae's normalization (setae/material.h)
 *     Psi(t) = E(t)/E_inf = 1 + sum_i g_i exp(-t/tau_i),  g_i = E_i/E_inf,
 * and E_0 = E(0) = E_inf + sum E_i = E_inf/rho.
 *
 * Method (setae_fit_prony):
 *  1. fixed relaxation times, log-spaced over the data's span (t_min..t_max, or
 *     1/omega_max..1/omega_min), 2 per decade;
 *  2. the weights E_inf, E_i by non-negative least squares (setae_fit_nnls) on the relative
 *     residuals r_k = (model_k - data_k)/data_k (one per E, or one per E' and one per E'');
 *     the terms it sets to zero are dropped (at most m/2 - 1/2 kept, the largest); with a
 *     fixed number of terms T the closest neighbours (in log tau) are merged, weights summed
 *     at their weight-averaged log time, until at most T remain (fewer when NNLS needs fewer);
 *  3. weights and times refined together with GSL's gsl_multifit_nlinear (trust region,
 *     Levenberg-Marquardt, analytic Jacobian, at most 500 iterations) in the log
 *     parametrization w = log E, s = log tau, so that every weight and time stays positive;
 *  4. auto only (terms = 0): a term whose largest contribution to any data point,
 *     max_k E_i phi_i(x_k)/data_k, is below 1e-6 (it changes no fitted value by more than
 *     1e-6 relative) is dropped, two terms whose times differ by less than 10 % are merged
 *     into one (weights summed, at the weight-averaged log time), and step 3 is run again on
 *     the rest, until nothing changes.
 *     In every mode a term with E_i < 1e-100 E_inf (no stiffness, and below the material
 *     file's number range) is dropped at the end.
 * The refined fit replaces the NNLS one only if its RMS is not larger. */
#ifndef SETAE_FIT_H
#define SETAE_FIT_H

#include <stddef.h>

#include "setae/io.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SETAE_FIT_RELAXATION = 0, /* x = t [s], E = E(t) */
  SETAE_FIT_DYNAMIC = 1     /* x = omega [rad/s], E = E', E2 = E'' */
} setae_fit_kind;

/* Measured data, in SI units (s, rad/s, Pa), x strictly increasing and > 0, moduli > 0.
 * Filled by setae_fit_data_load (then owned: setae_fit_data_clear), or by the caller with
 * arrays of its own (then not passed to setae_fit_data_clear). */
typedef struct {
  setae_fit_kind kind;
  size_t n;         /* number of points */
  double *x;        /* t or omega */
  double *E;        /* E(t) or E'(omega) */
  double *E2;       /* E''(omega); NULL for relaxation data */
  /* where the data came from, for messages (may be NULL / 0) */
  char *source;     /* file name */
  int *line;        /* line of each point */
  char x_name[16];  /* the first column's name as in the header ("t", "f", "omega") */
  double x_scale;   /* x in the file = x / x_scale (2 pi for f in Hz, else 1) */
  double E_scale;   /* moduli in the file = E / E_scale (1e-6 for MPa, ...) */
  /* issue 21: the columns the loader read and those it ignored by name (comma-separated), and
   * the conversion of shear moduli (shear 1: G', G'' or G read, E = 2(1 + nu) G) */
  char columns[128];
  char ignored[128];
  int shear;
  double nu;
} setae_fit_data;

/* Reads a CSV data file. Grammar:
 *   - a UTF-8 byte-order mark, lines starting with '#' and blank lines are ignored, and so is
 *     a carriage return at the end of a line; fields are separated by commas,
 *     blanks around a field are ignored; numbers are setae_parse_number's grammar;
 *   - the first other line is the header: "t,E" (relaxation) or "f,E_storage,E_loss" /
 *     "omega,E_storage,E_loss" (dynamic); each name may carry a unit suffix in brackets:
 *     t[s], f[Hz], f[rad/s], omega[rad/s], omega[Hz], and E, E_storage, E_loss in
 *     [Pa], [kPa], [MPa], [GPa];
 *   - without a suffix a column takes the unit that UNITS declares (NULL or a comma-separated
 *     list such as "Hz,MPa": one frequency unit Hz|rad/s and one modulus unit Pa|kPa|MPa|GPa),
 *     else t in s, f in Hz, omega in rad/s, moduli in Pa; a suffix different from UNITS is an
 *     error;
 *   - every row has one number per column: x > 0 and strictly increasing, moduli > 0.
 * Errors (SETAE_ERR_IO, SETAE_ERR_PARSE, SETAE_ERR_INVALID for a bad UNITS, SETAE_ERR_NOMEM)
 * write one line into err: "FILE:LINE: column NAME: expected ..., got '...'". On success *out
 * holds the data in SI units (the caller's: setae_fit_data_clear). */
int setae_fit_data_load(const char *path, const char *units, setae_fit_data *out, char *err,
                        size_t errlen);
/* issue 21: setae_fit_data_load, extended to the files that instruments and pyvisco write:
 *   - separators: a tab, ';' or ',' (the header's first of tab, ';' decides for the file);
 *   - column names: the time t (or time); the frequency f (freq, frequency: Hz) or omega
 *     (rad/s); the relaxation modulus E (E_relax); the storage modulus E' (E_storage, E_stor);
 *     the loss modulus E'' (E_loss); the loss factor tan_delta (tan(delta), tand); the complex
 *     modulus magnitude |E*| (E*, E_abs); the shear moduli G, G', G'', |G*| and their long
 *     names likewise, converted with E = 2(1 + nu) G (nu in [0, 0.5], required for G, refused
 *     for E: NaN when not given). Dynamic data: E' and E'', or E' and tan_delta (E'' = E' tan),
 *     or |E*| and tan_delta (E' = |E*|/sqrt(1 + tan^2)). Every other column is ignored by name
 *     (listed in d->ignored) and its fields are not read;
 *   - an optional units row right after the header (its first field not a number), one unit
 *     per column (Hz, rad/s, s, ms, Pa, kPa, MPa, GPa; '-', '1' or empty for tan_delta and the
 *     ignored columns, which take anything); a [unit] suffix and the units row must agree;
 *   - x strictly increasing or strictly decreasing (stored increasing).
 * Errors as setae_fit_data_load's, FILE:LINE: column NAME: ... */
int setae_fit_data_load_nu(const char *path, const char *units, double nu, setae_fit_data *out,
                           char *err, size_t errlen);

/* Frees what setae_fit_data_load allocated and zeroes d (NULL accepted). */
void setae_fit_data_clear(setae_fit_data *d);

typedef struct {
  size_t terms; /* at most this many Prony terms; 0: auto (see above) */
} setae_fit_options;

typedef struct {
  setae_fit_kind kind;
  double E_inf;        /* relaxed modulus [Pa] */
  double E_0;          /* E_inf + sum E_i [Pa] */
  size_t n;            /* number of terms */
  double *E;           /* E_i [Pa], n values, tau descending (owned: setae_fit_result_clear) */
  double *tau;         /* tau_i [s] */
  double *g;           /* g_i = E_i/E_inf */
  double rms;          /* RMS of the relative residuals (every E', E'' value counts once) */
  double rms_nnls;     /* the same after step 2 alone */
  size_t worst;        /* index of the point with the largest |relative residual| */
  int worst_loss;      /* 1 if that residual is in E'', else 0 (E or E') */
  double worst_value;  /* that relative residual (signed) */
  size_t iterations;   /* trust-region iterations, summed over the refinements */
  int refined;         /* 1 if the refinement was kept */
  /* issue 21: every tau_i lies in [tau_lo, tau_hi], the data's window widened by
   * SETAE_FIT_TAU_MARGIN decades each side ([t_min, t_max] or [1/omega_max, 1/omega_min]); the
   * standard errors of E_inf and rho = E_inf/E_0 from the covariance of the fit (GSL's
   * gsl_multifit_nlinear_covar at the final parameters, scaled by chi^2/(m - p) of the relative
   * residuals; NaN when m <= p); and the extrapolated limits: E_inf_extrapolated when the
   * data's relaxed end (E' at omega_min, E at t_max) exceeds E_inf by more than
   * SETAE_FIT_EXTRAPOLATION, E_0_extrapolated when E_0 exceeds the glassy end (E' at
   * omega_max, E at t_min) by as much. */
  double tau_lo, tau_hi;
  double E_inf_se, rho_se;
  double E_relaxed_data, E_glassy_data; /* the data at the relaxed and the glassy end [Pa] */
  int E_inf_extrapolated, E_0_extrapolated;
  /* issue 21: the residual tests of the relative residuals (setae_fit_residual_test; the E'
   * and the E'' residuals each in frequency order, two series): misfit = 1 when they are
   * systematic (then the fit is the best Prony series of its terms, but not a description of
   * the data) */
  int misfit;
  int resid_tested;            /* 1: enough residuals for the tests */
  double runs_z, lag1_autocorr, lag1_z;
} setae_fit_result;

#define SETAE_FIT_TAU_MARGIN 1.0     /* decades */
#define SETAE_FIT_EXTRAPOLATION 1.1  /* a limit beyond the data by more than 10 % */

/* Fits a Prony series to d (method above). The data must obey the loader's rules (x > 0
 * strictly increasing, moduli > 0 and finite), else SETAE_ERR_INVALID. Too few residuals for
 * the unknowns (m residuals, terms T: m >= 2T + 1 needed; auto: m >= 3) gives
 * SETAE_ERR_INVALID with "SOURCE:LINE: column X: expected at least K points for T terms, got
 * N" (LINE that of the last point, when d has lines). SETAE_ERR_SOLVER if no finite fit was
 * found, or if the fitted spectrum is outside what setae_material_create_prony accepts.
 * *r is zeroed first; on success it is the caller's (setae_fit_result_clear), on failure it
 * holds nothing. */
int setae_fit_prony(const setae_fit_data *d, const setae_fit_options *opt, setae_fit_result *r,
                    char *err, size_t errlen);

/* The fitted model at x (t or omega): *E1 = E(t) or E'(omega), *E2 = E''(omega) (0 for
 * relaxation). E2 may be NULL. */
void setae_fit_eval(const setae_fit_result *r, double x, double *E1, double *E2);

/* Frees the arrays of r and zeroes it (NULL accepted). */
void setae_fit_result_clear(setae_fit_result *r);

/* Non-negative least squares (Lawson & Hanson, "Solving Least Squares Problems", 1974,
 * chapter 23, algorithm NNLS): x = argmin ||A x - b||_2 subject to x >= 0, A row-major m x n
 * (any m, n >= 1). Active-set method: the passive set grows by the variable with the largest
 * positive gradient component w = A^T (b - A x); each unconstrained solve on the passive set
 * is a Householder QR least-squares solve (gsl_linalg_QR_decomp / _lssolve); an infeasible
 * solution is cut back to the boundary. Returns SETAE_OK (x[n] written, *resnorm =
 * ||A x - b|| if resnorm is not NULL), SETAE_ERR_INVALID (non-finite input, m or n zero),
 * SETAE_ERR_NOMEM, or SETAE_ERR_SOLVER (no convergence in 3n outer iterations). */
int setae_fit_nnls(size_t m, size_t n, const double A[], const double b[], double x[],
                   double *resnorm);

/* Adds the material file PATH ([material] model = prony, g, tau; a comment header with E_inf,
 * E_0, the RMS and COMMENT, which may be NULL) to the output transaction o (setae/io.h). */
int setae_fit_output_add(setae_output *o, const char *path, const setae_fit_result *r,
                         const char *comment, char *err, size_t errlen);

/* ---- Part 2: scene parameters fitted to measured force curves Q(t) or Q(delta) ---- */

struct setae_scene;

/* A scene's scalar parameters by key, each > 0 (all in the scale range of setae/scene.h):
 *   adhesion.p_c      the critical pressure of the pc and schapery laws [pressure]; setting it
 *                     on a Schapery law given by Gc, b, chi replaces that form by p_c itself
 *                     (setae_scene_set_adhesion_schapery);
 *   adhesion.dl_max   the slp law's critical elongation [length];
 *   foundation.k_inf  the Winkler foundation's relaxed stiffness [pressure/length];
 *   material.rho, material.tau   a standard solid (one Prony term), rebuilt with
 *                     setae_material_create_standard_solid (0 < rho < 1);
 *   protocol.t_hold, protocol.V  a step-hold-retract protocol, rebuilt with the same control
 *                     and delta_max (Q_max);
 *   protocol.delta_max (displacement control), protocol.Q_max (force control)  the step of a
 *                     step-hold-retract protocol, rebuilt with the same t_hold and V;
 *   adhesion.P_c      the critical pillar force of the pc and schapery laws on a discrete array
 *                     when given as a force [force];
 *   foundation.E_inf, foundation.b, foundation.l, foundation.spacing   a discrete array's
 *                     relaxed reduced modulus and pillar geometry (setae_scene_set_discrete).
 *   adhesion.m, adhesion.cv, adhesion.seed   the strength law's Weibull modulus, coefficient of
 *                     variation, and seed (an integer; setae_scene_set_strength).
 * An unknown key, or one that does not apply to this scene, gives SETAE_ERR_INVALID and one line
 * "KEY: reason" in err; a value the underlying setter refuses gives its status and
 * "KEY: value V refused (...)". A refused call changes nothing. */
int setae_scene_set_param(struct setae_scene *s, const char *key, double value, char *err,
                          size_t errlen);
/* issue 21: the i-th key setae_scene_set_param knows (i = 0, 1, ...), NULL past the last: every
 * numeric key of a scene file as "section.key" (whether it applies depends on the scene). */
const char *setae_scene_param_name(size_t i);
int setae_scene_get_param(const struct setae_scene *s, const char *key, double *value, char *err,
                          size_t errlen);

/* The most parameters one fit varies (of the keys above), and the most curves one fit takes. */
#define SETAE_SCENE_FIT_MAX 7
#define SETAE_FIT_SETS_MAX 16

/* ---- Measured force curves ----
 * The abscissa: the time t (Q(t), any protocol and control) or the punch displacement delta
 * (Q(delta), displacement control only: each delta is mapped to the time at which the
 * protocol's delta0(t) reaches it, see setae_fit_scenes). */
typedef enum { SETAE_CURVE_T = 0, SETAE_CURVE_DELTA = 1 } setae_curve_axis;
const char *setae_curve_axis_name(setae_curve_axis axis); /* "t" or "delta" */

/* A measured curve: n points (x_k, Q_k) in the scene's units, with an optional standard
 * deviation sigma_k > 0 per point (NULL when the data gave none). t non-decreasing and >= 0
 * (two points at one t are a jump: the force before and after it); delta finite with no two
 * consecutive values equal (it may fall and rise again). */
typedef struct {
  setae_curve_axis axis;
  size_t n;
  double *x, *Q, *sigma;
  /* issue 21: the units the header names for the abscissa and Q ("t[s]", "Q [N]"), "" when it
   * names none; setae_fit_scenes refuses a unit that differs from the scene's [units] */
  char x_unit[32], Q_unit[32];
} setae_curve;

/* Reads a curve: CSV with the header "t,Q" or "delta,Q", optionally with a third column
 * "sigma" ("t,Q,sigma"), then one row per point; '#' lines, blank lines, a UTF-8 byte-order
 * mark and a CR at a line end ignored, blanks around fields ignored, numbers as
 * setae_parse_number reads them. On success the caller owns *out (setae_curve_free); on failure
 * SETAE_ERR_IO, SETAE_ERR_PARSE or SETAE_ERR_NOMEM, *out empty, and one line
 * "FILE:LINE: column NAME: expected ..." in err.
 * Issue 21: the columns are found by name, in any order (t, delta, Q, sigma; t is the abscissa
 * when both t and delta are there), each with an optional unit suffix "[UNIT]" (as `setae run`
 * writes under [units]; the unit is not converted), and any other column (a, phase,
 * n_attached, ...) is ignored by name, unparsed: `setae run`'s CSV reads back in. A row equal
 * to the one before in x, Q (and sigma) is dropped (an event row written at a grid time); a row
 * at the same t with another Q is kept (a jump). */
int setae_fit_curve_read(const char *path, setae_curve *out, char *err, size_t errlen);
/* Frees the arrays of c and empties it (c may be NULL). */
void setae_curve_free(setae_curve *c);

/* ---- Fitting scene parameters to measured curves ---- */

/* The weight of each residual r_k = (Q_model(x_k) - Q_k) / w_k:
 *   SCALE:    w_k = max |Q| of the point's curve (every point of a curve counts alike, and
 *             curves of different amplitude count alike);
 *   SIGMA:    w_k = sigma_k from the data (every curve must have a sigma column);
 *   RELATIVE: w_k = |Q_k| + rel_floor max |Q| of the curve (a relative error, with a floor so
 *             that the points near Q = 0 of a pull-off curve do not dominate);
 *   AUTO:     SIGMA if every curve has sigma, else SCALE. */
typedef enum {
  SETAE_FIT_WEIGHTS_AUTO = 0,
  SETAE_FIT_WEIGHTS_SCALE = 1,
  SETAE_FIT_WEIGHTS_SIGMA = 2,
  SETAE_FIT_WEIGHTS_RELATIVE = 3
} setae_fit_weights;
const char *setae_fit_weights_name(setae_fit_weights w); /* "auto", "scale", "sigma", ... */
/* The weights w[0..c->n-1] of the curve's residuals for the rule wk (AUTO: sigma if c has it,
 * else scale) and the RELATIVE floor rel_floor (0: 0.01). SETAE_ERR_INVALID for SIGMA without
 * sigma or an unknown rule. */
int setae_fit_curve_weights(const setae_curve *c, setae_fit_weights wk, double rel_floor,
                            double w[]);

typedef struct {
  size_t max_iter; /* trust-region iterations (0: 100) */
  double rtol;     /* the solver's rtol for every run (0: 1e-10) */
  double h_rel;    /* forward-difference step, relative in each parameter (0: 1e-6) */
  double xtol;     /* gsl_multifit_nlinear_driver's xtol, gtol, ftol (0: 1e-10, 1e-12, 0) */
  double gtol;
  double ftol;
  double sv_tol;   /* near-singular: s_i < sv_tol s_max of the log-parameter J (0: 1e-8) */
  setae_fit_weights weights; /* (0: AUTO) */
  double rel_floor;          /* RELATIVE weights' floor (0: 0.01) */
  double edge_factor;        /* degenerate limit: see the result's degenerate[] (0: 1e3) */
  int force;                 /* 1: run a discrete fit whose one run is estimated above a minute */
  unsigned threads;          /* summary-curve fits: the sweep's threads (0: 1) */
} setae_scene_fit_options;

typedef struct {
  size_t p;                                 /* parameters varied */
  double estimate[SETAE_SCENE_FIT_MAX];     /* fitted values, in the order of keys[] */
  double se[SETAE_SCENE_FIT_MAX];           /* standard errors (delta method, see below) */
  double corr[SETAE_SCENE_FIT_MAX * SETAE_SCENE_FIT_MAX]; /* correlation, row-major p x p */
  int singular[SETAE_SCENE_FIT_MAX];        /* 1: named by a near-singular direction of J */
  int degenerate[SETAE_SCENE_FIT_MAX];      /* 1: ran to a limit of the model (see below) */
  double sv_ratio;                          /* s_min / s_max of the log-parameter J */
  size_t n;                                 /* data points, all curves */
  size_t nsets;                             /* curves */
  double rms;             /* unweighted residual RMS sqrt(sum (Q_model - Q)^2 / n), Q's unit */
  double rms_scaled;      /* the weighted residual RMS sqrt(SSR / n) (for SCALE: relative to
                           * max |Q|; for SIGMA: sqrt(chi^2 / n)) */
  double chi2_dof;        /* SSR / (n - p): about 1 when SIGMA weights are the true noise */
  double rms_set[SETAE_FIT_SETS_MAX];        /* unweighted RMS of each curve, Q's unit */
  double rms_set_scaled[SETAE_FIT_SETS_MAX]; /* the same divided by that curve's max |Q| */
  double scale;           /* max |Q| over all curves */
  setae_fit_weights weights;                /* the weights used (never AUTO) */
  size_t runs;                              /* solver runs (residual evaluations) */
  size_t failed_runs;                       /* of which failed (trial steps rejected) */
  size_t iterations;                        /* trust-region iterations */
  int converged;                            /* 1: the driver met a tolerance, and no parameter
                                             * ran to a degenerate limit */
  char message[320];                        /* one-line status */
  /* discrete scenes (issue 20): the estimated seconds of the longest run and of the fit
   * (setae_discrete_estimate; 0 when no scene is discrete), and whether the pillars' strengths
   * are random (a strength law with its seed): every run of the fit draws them with that same
   * seed (common random numbers), so the objective is deterministic */
  double est_run_seconds, est_fit_seconds;
  int random_strengths;
  double seed;
  /* issue 21: systematic residuals (setae_fit_residual_test on the weighted residuals, each
   * curve in data order): misfit = 1 when a fit that converged numerically left systematic
   * residuals (the message then starts with "misfit:"; converged stays 1, since the driver
   * did converge). runs_z, lag1_autocorr and lag1_z as in setae_fit_residual_test (NaN when
   * not tested: resid_tested = 0). sign_flipped: the curve (1-based; 0: none) whose data
   * are anti-correlated with the model at the start (cosine of the angle between the two
   * vectors, sign_cosine, below SETAE_FIT_FLIP_COSINE) on a fit that failed or misfit, or
   * whose fitted model does not follow the data either (cosine below 0.9: a summary fit of
   * fewer than SETAE_FIT_RESID_MIN rows cannot be tested into a misfit): the data's Q most likely has the opposite sign convention (setae: Q > 0 in compression);
   * sign_message is then one line that says so. */
  int misfit;
  int resid_tested;
  double runs_z, lag1_autocorr, lag1_z;
  size_t sign_flipped;
  double sign_cosine;
  char sign_message[320];
} setae_scene_fit_result;

/* ---- Systematic residuals (issue 21) ----
 * Two tests of independence on a fit's weighted residuals e_k, in data order, over nsets
 * series (series i: off[i] .. off[i+1]-1, off[nsets] = n); residuals with
 * |e_k| <= 1e-9 max|e| (exact zeros, such as Q = 0 = Q_model past detachment) are left out.
 *  - Wald-Wolfowitz runs test on the signs: R the number of runs (maximal blocks of one sign)
 *    summed over the series; under independence, given n1 positive and n2 negative residuals
 *    of a series (n = n1 + n2), E[R] = 1 + 2 n1 n2 / n and Var[R] = 2 n1 n2 (2 n1 n2 - n) /
 *    (n^2 (n - 1)) (Wald and Wolfowitz 1940); summed over the series, runs_z = (R - E[R]) / sqrt(Var[R])
 *    (no continuity correction: with it the lower tail at -3 is 0.0008 on 100 residuals, not
 *    the nominal 0.00135; without it 0.0013, tests/test_fit_resid_stats.c). Too few runs (long
 *    blocks of one sign: the model misses a trend) give runs_z << 0. A residual set of one
 *    sign throughout (Var = 0) gives runs_z = -inf.
 *  - the lag-1 autocorrelation r1 = sum_k e_k e_{k+1} / sum_k e_k^2 (pairs within a series,
 *    not centred, so that a constant offset counts too); under independence with mean 0,
 *    E[r1] = 0 and Var[r1] = (n - nsets) / n^2 to first order: lag1_z = r1 n / sqrt(n - nsets).
 * Systematic: at least SETAE_FIT_RESID_MIN residuals tested and runs_z < SETAE_FIT_RUNS_Z_MIN
 * or lag1_z > SETAE_FIT_LAG1_Z_MAX (each a one-sided 3-sigma test: a false alarm rate of
 * Phi(-3) = 0.00135 each, at most 0.0027 together, on independent residuals). Returns 1 if
 * systematic, 0 if not, -1 if not tested (fewer residuals; runs_z and the rest NaN). */
#define SETAE_FIT_RUNS_Z_MIN (-3.0)
#define SETAE_FIT_LAG1_Z_MAX 3.0
#define SETAE_FIT_RESID_MIN 10
/* a fit whose residual RMS is below this fraction of the data's scale (max |Q|, or 1 for the
 * relative residuals of a Prony fit) is at the numerical resolution of the model (the solver's
 * rtol, the data's digits): its residuals are not tested for a misfit */
#define SETAE_FIT_MISFIT_FLOOR 1e-6
/* a curve whose cosine with the model at the start is below this is named sign-flipped */
#define SETAE_FIT_FLIP_COSINE (-0.5)
typedef struct {
  size_t n;      /* residuals tested */
  size_t runs;   /* R */
  double runs_mean, runs_var, runs_z;
  double lag1, lag1_z;
} setae_fit_resid_stats;
int setae_fit_residual_test(size_t nsets, const size_t off[], const double e[],
                            setae_fit_resid_stats *out);

/* One curve and the scene it was measured on (the scenes of a joint fit differ in what the
 * experiments changed, for example protocol.V; the varied keys are shared by all). */
typedef struct {
  const struct setae_scene *scene;
  const setae_curve *curve;
} setae_fit_set;

/* Fits the keys[0..nvary-1] (values start[]) of every set's scene, the other parameters as
 * they are, to all the curves together by nonlinear least squares on the residuals
 * r_k = (Q_model(x_k) - Q_k) / w_k (weights above). Q_model of a curve comes from one
 * homogenized run of its scene (setae_solver_run at rtol, event rows off) per evaluation, at
 * the data times, with Q = 0 past full detachment. For a Q(delta) curve each delta_k is mapped
 * to a time on the scene's protocol: walking forward from the time of the point before, the
 * first time on a piece where delta0 changes at which delta0(t) = delta_k (a held piece is
 * skipped; a point at the end of a hold maps to the start of the next piece: on
 * step-hold-retract, delta_max maps to t_hold; a point at the end of the last piece on which
 * delta0 moves, such as the last knot of a table, maps to that end); this is redone for every evaluation, since
 * protocol.V or protocol.t_hold may be varied. A delta the protocol never reaches after the
 * previous point is bad input.
 * Unknowns x_j = log(value_j), so every value stays positive. GSL gsl_multifit_nlinear, trust
 * region with Levenberg-Marquardt steps; the Jacobian by forward differences in x with step
 * h_rel (relative step h_rel in each value), p runs per Jacobian. A run that fails gives
 * residuals of 1e3 each (a cost far above any accepted point), so the trial step is rejected
 * and the trust region shrinks; they are counted (failed_runs). (A GSL error return from f
 * would end gsl_multifit_nlinear_driver instead of shrinking the region.)
 * Statistics at the solution, with J the Jacobian in x:
 *   s^2 = SSR/(n - p),  Cov(x) = s^2 (J^T J)^-1 (gsl_multifit_nlinear_covar),
 *   se_j = value_j sqrt(Cov_jj) (delta method), corr_ij = Cov_ij / sqrt(Cov_ii Cov_jj);
 *   a parameter with Cov_jj = 0 (J does not depend on it: the covariance zeroes it) has
 *   se_j = +inf, singular[j] = 1 and corr_ij = 0 for i != j (corr_jj = 1);
 * near-singular: every singular value s_i of J below sv_tol s_max flags the parameter with the
 * largest |component| of the corresponding right singular vector.
 * Degenerate limit: a parameter that ended more than edge_factor times above or below its
 * start has run off, most often to a limit of the model where the data no longer pin it (the
 * 3x-off start (3 p_c, 3 rho, tau/3) on unloading-only Schapery data runs to rho = 1.5e-4,
 * tau = 3.7e-4: the elastic limit, a local minimum with a residual of 14 % of max |Q|). Such
 * a fit is not converged (converged = 0, degenerate[j] = 1, the message names the parameter,
 * its value and the factor, and asks for a start nearer the answer), whatever the driver said.
 * A start taken from the estimate itself passes the test, so a fit that truly moves that far
 * can be confirmed by a second run.
 * Returns SETAE_OK (result filled; check converged and message), SETAE_ERR_INVALID (bad data,
 * n <= nvary, unknown / inapplicable / repeated key, a start the scene refuses, a Q(delta)
 * curve on a force-controlled scene or beyond the protocol, sigma weights without sigma:
 * message says which), SETAE_ERR_SOLVER (the run at the start failed, or GSL failed, or no
 * statistics at the end point), SETAE_ERR_NOMEM. A discrete scene (issue 20) runs the
 * discrete engine (setae_discrete_run at rtol, event rows off) at the data times; a fit whose
 * longest run is estimated above a minute (setae_discrete_estimate) is refused
 * (SETAE_ERR_INVALID, with the fit's estimated time) unless opt->force. opt may be NULL (defaults). The fit is local:
 * a start in another basin converges there (see rms_scaled). */
int setae_fit_scenes(size_t nsets, const setae_fit_set sets[], size_t nvary,
                     const char *const keys[], const double start[],
                     const setae_scene_fit_options *opt, setae_scene_fit_result *result);

/* One Q(t) curve (t[k], Q[k]) on one scene: setae_fit_scenes with one set. */
int setae_fit_scene(const struct setae_scene *base, size_t n, const double t[], const double Q[],
                    size_t nvary, const char *const keys[], const double start[],
                    const setae_scene_fit_options *opt, setae_scene_fit_result *result);

/* The model curve of scene with keys[] set to values[]: Qm[k] = Q_model at the curve's points
 * (as the fit evaluates it, at rtol; 0 past full detachment). With nvary = 0 the scene as it
 * is. Returns SETAE_OK, or a status and one line in err. */
int setae_fit_model(const struct setae_scene *scene, const setae_curve *curve, size_t nvary,
                    const char *const keys[], const double values[], double rtol, double Qm[],
                    char *err, size_t errlen);

/* The times of a Q(delta) curve's points on scene's protocol (the rule of setae_fit_scenes),
 * t[0..n-1] strictly increasing; or SETAE_ERR_INVALID and one line "point K: ..." in err. */
int setae_fit_delta_times(const struct setae_scene *scene, size_t n, const double delta[],
                          double t[], char *err, size_t errlen);

/* ---- Summary curves (issue 20): each row one experiment ----
 * The data: CSV with the header "XKEY,YKEY" (or "XKEY,YKEY,sigma"), XKEY a scene key
 * (setae_scene_set_param, such as protocol.delta_max or protocol.V) and YKEY a key of the run's
 * summary (such as Q_pulloff), one row per experiment; the rules of setae_fit_curve_read
 * (FILE:LINE: column NAME: expected ...), x in any order. */
int setae_fit_summary_read(const char *path, const char *xkey, const char *ykey,
                           setae_curve *out, char *err, size_t errlen);

typedef struct {
  const struct setae_scene *scene;
  const char *x_key;        /* set to each row's x */
  const char *y_key;        /* the summary key compared with each row's y */
  const setae_curve *data;  /* x: the rows' x, Q: their y, sigma optional */
} setae_fit_summary_problem;

/* Fits keys[0..nvary-1] (values start[]) so that the summary key y_key of the scene run with
 * x_key = x_k matches y_k, by the least squares and statistics of setae_fit_scenes (one "curve";
 * weights from the y column). Each evaluation runs the scene with the keys set as a sweep over
 * x_key = the rows' x (setae/sweep.h: a fresh copy per row, the engine the foundation picks,
 * homogenized or discrete, summary only, on opt->threads threads), at the scene's rtol set to
 * opt->rtol (0: 1e-10). x_key must apply to the scene and not be varied; every row's x must be a
 * value the scene takes; y_key must be a key of the summary (checked on one run at the start:
 * SETAE_ERR_INVALID naming the summary's keys). A summary value that is not a finite number
 * (nan: it does not apply to that run, such as t_end when the punch never detaches) fails the
 * evaluation. A discrete scene whose longest run is estimated (setae_discrete_estimate) above a
 * minute is refused with the fit's estimated time unless opt->force. Random pillar strengths
 * are drawn with the scene's seed in every run (result: random_strengths, seed). Returns as
 * setae_fit_scenes. */
int setae_fit_summary(const setae_fit_summary_problem *pb, size_t nvary,
                      const char *const keys[], const double start[],
                      const setae_scene_fit_options *opt, setae_scene_fit_result *result);

/* The model's y at every row with keys[] = values[] (as the fit evaluates it), into ym[]:
 * SETAE_OK, or a status and one line in err. */
int setae_fit_summary_model(const setae_fit_summary_problem *pb, size_t nvary,
                            const char *const keys[], const double values[],
                            const setae_scene_fit_options *opt, double ym[], char *err,
                            size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
