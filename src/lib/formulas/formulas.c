/* formulas.c: the closed forms of Sections 2 and 5, eq. 61 by quadrature, and the validity
 * criterion (setae/formulas.h). Mathematics only: no solver runs here (formulas_run.c). */
#include "setae/formulas.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>

#include "setae/error.h"
#include "setae/exact.h"
#include "util/numerics.h"

const char *setae_verdict_name(setae_verdict v) {
  switch (v) {
  case SETAE_VERDICT_HOLDS: return "holds";
  case SETAE_VERDICT_ROUGH: return "rough";
  case SETAE_VERDICT_UNVERIFIED: return "unverified";
  default: return "does not apply";
  }
}

static const struct {
  const char *label, *quantity, *unit;
} META[SETAE_FORMULA_COUNT] = {
    {"61", "t_inc - t_m", "time"},
    {"69", "t_inc - t_m", "time"},
    {"79", "a(t_h)", "length"},
    {"85", "Q_pulloff", "force"},
    {"E8", "Q_pulloff", "force"},
    {"86", "Q(t_m)", "force"},
    {"87", "delta0(t_inc)", "length"},
    {"89", "t_end - t_inc", "time"},
    {"89+69", "t_end - t_m", "time"},
    {"90", "gamma", "1"},
    {"5", "t_inc - t_m", "time"},
    {"4:t_m", "Q(t_m)", "force"},
    {"4:t_inc", "Q(t_inc)", "force"},
    {"4:pulloff", "Q_pulloff", "force"},
    {"6", "a(t_h)", "length"},
    {"9:t_end", "t_end - t_m", "time"},
    {"5:t_end", "delta0(t_end)", "length"},
    {"90:slp", "gamma", "1"},
};

static int valid_id(setae_formula_id id) { return (int)id >= 0 && id < SETAE_FORMULA_COUNT; }
const char *setae_formulas_label(setae_formula_id id) {
  return valid_id(id) ? META[id].label : "?";
}
const char *setae_formulas_quantity(setae_formula_id id) {
  return valid_id(id) ? META[id].quantity : "?";
}
const char *setae_formulas_unit(setae_formula_id id) { return valid_id(id) ? META[id].unit : "?"; }

static int is_slp_id(setae_formula_id id) { return id >= SETAE_FORMULA_SLP_TINC; }

unsigned setae_formulas_controls(setae_formula_id id) {
  const unsigned rate = SETAE_SMALL_EPS1 | SETAE_SMALL_ETAD0 | SETAE_SMALL_MU_INC;
  switch (id) {
  case SETAE_FORMULA_EQ69: return rate;
  case SETAE_FORMULA_EQ87: return rate | SETAE_SMALL_P;
  case SETAE_FORMULA_EQ85:
  case SETAE_FORMULA_E8:
  case SETAE_FORMULA_EQ79: return rate | SETAE_SMALL_MU_END | SETAE_SMALL_DWELL | SETAE_SMALL_P;
  case SETAE_FORMULA_EQ89:
  case SETAE_FORMULA_EQ89_69:
  case SETAE_FORMULA_EQ90: return rate | SETAE_SMALL_MU_END | SETAE_SMALL_DWELL;
  case SETAE_FORMULA_EQ86: return SETAE_SMALL_DWELL;
  default: return 0;
  }
}

/* Psi(t) - 1 = sum g_i exp(-t/tau_i), without the cancellation of Psi(t) - 1 */
static double psi_minus_1(const setae_material *m, double t) {
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  double s = 0;
  for (size_t i = 0; i < n; i++) s += g[i] * exp(-t / tau[i]);
  return s;
}

/* 1 - rho Psi(t) = rho sum g_i (1 - exp(-t/tau_i)), the relaxed fraction, with expm1 */
static double relaxed_fraction(const setae_material *m, double t) {
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  double s = 0;
  for (size_t i = 0; i < n; i++) s += g[i] * -expm1(-t / tau[i]);
  return setae_material_rho(m) * s;
}

static int finite_pos(double x) { return isfinite(x) && x > 0; }

/* issue 21: the fast terms of a Schapery problem and the relaxed problem (setae/formulas.h).
 * A term with tau_i << t_inc - t_m has relaxed before the incubation ends, so that the unloading
 * sees the material without it: rho_r = 1/(1/rho - g_fast). Which terms are fast depends on the
 * incubation, which grows with rho_r (D0_r = sqrt(rho_r) pbar_c/V): iterated from no fast term,
 * the set only grows, so it is settled after at most n rounds. */
static void fast_terms(const setae_material *m, setae_formulas_params *p) {
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  p->n_fast = 0;
  p->g_fast = 0;
  p->rho_r = p->rho;
  p->D0_r = p->D0;
  p->T_r = p->T;
  p->mu_inc_r = p->mu_inc;
  p->mu_end_r = p->mu_end;
  p->eta_r = p->eta;
  p->lag_fast = 0;
  if (p->law != SETAE_ADHESION_SCHAPERY) return;
  double rho_r = p->rho, D = p->D0, gf = 0;
  size_t nf = 0;
  for (size_t round = 0; round <= n; round++) {
    size_t k = 0;
    double s = 0;
    for (size_t i = 0; i < n; i++)
      if (tau[i] < D / SETAE_FORMULAS_FAST) {
        k++;
        s += g[i];
      }
    if (k == nf) break;
    nf = k;
    gf = s;
    rho_r = 1 / (1 / p->rho - gf);
    D = sqrt(rho_r) * p->pbar_c / p->V;
  }
  /* every term fast: the whole spectrum relaxes within the incubation, far outside the
   * fast-unloading regime, which the criterion as it was already says */
  if (nf == 0 || nf == n) return;
  p->n_fast = nf;
  p->g_fast = gf;
  p->rho_r = rho_r;
  p->D0_r = D;
  p->T_r = rho_r * p->delta00 / p->V;
  double si = 0, se = 0, sgi = 0, lag = 0;
  for (size_t i = 0; i < n; i++) {
    if (tau[i] < D / SETAE_FORMULAS_FAST) {
      lag += g[i] * tau[i] * -expm1(-D / tau[i]);
      continue;
    }
    si += g[i] * -expm1(-D / tau[i]);
    se += g[i] * -expm1(-(D + p->T_r) / tau[i]);
    sgi += g[i] / tau[i];
  }
  p->mu_inc_r = rho_r * si;
  p->mu_end_r = rho_r * se;
  p->eta_r = rho_r * sgi;
  p->lag_fast = rho_r * lag / D;
}

int setae_formulas_params_set(const setae_material *m, int law, double k_inf, double R,
                              double delta00, double t_m, double V, double c,
                              setae_formulas_params *o) {
  if (!m || !o || (law != SETAE_ADHESION_SCHAPERY && law != SETAE_ADHESION_SLP) ||
      !finite_pos(k_inf) || !finite_pos(R) || !finite_pos(delta00) || !finite_pos(t_m) ||
      !finite_pos(V) || !isfinite(c) || c < 0 || (law == SETAE_ADHESION_SCHAPERY && !(c > 0)))
    return SETAE_ERR_INVALID;
  setae_formulas_params p;
  p.law = law;
  p.k_inf = k_inf;
  p.R = R;
  p.delta00 = delta00;
  p.t_m = t_m;
  p.V = V;
  p.p_c = law == SETAE_ADHESION_SCHAPERY ? c : NAN;
  p.dl_max = law == SETAE_ADHESION_SLP ? c : NAN;
  p.rho = setae_material_rho(m);
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  double sg = 0, sgt = 0, sgi = 0;
  for (size_t i = 0; i < n; i++) {
    sg += g[i];
    sgt += g[i] * tau[i];
    sgi += g[i] / tau[i];
  }
  p.tau_R = sg > 0 ? sgt / sg : NAN;
  p.eta = p.rho * sgi;
  p.eps1 = delta00 / (V * p.tau_R);
  p.threshold = sqrt(p.rho);
  p.T = p.rho * delta00 / V;
  p.a_m = sqrt(2 * R * delta00);
  p.Q_s = M_PI * k_inf * R * delta00 * delta00;
  p.dwell = psi_minus_1(m, t_m);
  if (law == SETAE_ADHESION_SCHAPERY) {
    p.pbar_c = c / k_inf;
    p.P = p.pbar_c / delta00;
    p.D0 = sqrt(p.rho) * p.pbar_c / V;
  } else {
    p.pbar_c = p.P = NAN;
    p.D0 = c / V;
  }
  p.etaD0 = p.eta * p.D0;
  p.mu_inc = relaxed_fraction(m, p.D0);
  p.mu_end = relaxed_fraction(m, p.D0 + (law == SETAE_ADHESION_SLP ? delta00 / V : p.T));
  fast_terms(m, &p);
  *o = p;
  return SETAE_OK;
}

/* ------------------------------------------------------------------------------------------ */
/* eq. 61 */

typedef struct {
  const setae_material *m;
  double D;
} q61_t;

static double q61_integrand(double u, void *vp) {
  const q61_t *q = vp;
  return setae_material_creep(q->m, q->D - u) * setae_material_relaxation(q->m, u) *
         setae_material_relaxation_integral(q->m, u);
}

enum { Q61_LIMIT = 2000 };

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* F(D) with the workspace w; the relaxation and retardation times inside (0, D), seen from
 * both ends, are break points (boundary layers of the fast terms) */
static int eq61_F_ws(const setae_material *m, double D, gsl_integration_workspace *w, double *F) {
  size_t n = setae_material_nterms(m);
  const double *tau = setae_material_tau(m), *theta = setae_material_theta(m);
  double *pts = malloc((4 * n + 2) * sizeof *pts);
  if (!pts) return SETAE_ERR_NOMEM;
  size_t k = 0;
  pts[k++] = 0;
  for (size_t i = 0; i < n; i++) {
    const double c[2] = {tau[i], theta[i]};
    for (int j = 0; j < 2; j++) {
      if (c[j] < D * (1 - 1e-9)) pts[k++] = c[j];
      if (D - c[j] > D * 1e-9) pts[k++] = D - c[j];
    }
  }
  pts[k++] = D;
  qsort(pts, k, sizeof *pts, cmp_double);
  size_t u = 1; /* drop duplicates */
  for (size_t i = 1; i < k; i++)
    if (pts[i] > pts[u - 1]) pts[u++] = pts[i];
  q61_t q = {m, D};
  gsl_function f = {q61_integrand, &q};
  double r = NAN, err = NAN;
  int st = u >= 2 ? gsl_integration_qagp(&f, pts, u, 0, 1e-13, Q61_LIMIT, w, &r, &err) : GSL_EDOM;
  free(pts);
  if (st && st != GSL_EROUND) return SETAE_ERR_ROOT;
  if (!isfinite(r)) return SETAE_ERR_ROOT;
  *F = r;
  return SETAE_OK;
}

double setae_formulas_eq61_F(const setae_material *m, double D) {
  if (!m || !(D > 0) || !isfinite(D)) return NAN;
  setae_numerics_init();
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(Q61_LIMIT);
  if (!w) return NAN;
  double F = NAN;
  if (eq61_F_ws(m, D, w, &F)) F = NAN;
  gsl_integration_workspace_free(w);
  return F;
}

typedef struct {
  const setae_material *m;
  gsl_integration_workspace *w;
  double log_rhs;
  int failed;
} s61_t;

static double s61_fn(double lnD, void *vp) {
  s61_t *s = vp;
  double F = NAN;
  if (eq61_F_ws(s->m, exp(lnD), s->w, &F) || !(F > 0)) {
    s->failed = 1;
    return NAN;
  }
  return log(F) - s->log_rhs;
}

int setae_formulas_eq61(const setae_material *m, double pbar_c, double V, double *D) {
  if (!m || !D || !finite_pos(pbar_c) || !finite_pos(V)) return SETAE_ERR_INVALID;
  setae_numerics_init();
  const double rho = setae_material_rho(m), s2 = pbar_c / V; /* sqrt(2 rhs) */
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(Q61_LIMIT);
  gsl_root_fsolver *so = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!w || !so) {
    if (w) gsl_integration_workspace_free(w);
    if (so) gsl_root_fsolver_free(so);
    return SETAE_ERR_NOMEM;
  }
  /* rho D^2/2 <= F(D) <= D^2/(2 rho^2): the root lies in [rho s2, s2/sqrt(rho)] */
  s61_t s = {m, w, 2 * log(s2) - log(2.0), 0};
  gsl_function F = {s61_fn, &s};
  double lo = log(rho * s2) - 1e-3, hi = log(s2 / sqrt(rho)) + 1e-3;
  int st = gsl_root_fsolver_set(so, &F, lo, hi), status = GSL_CONTINUE;
  for (int it = 0; !st && !s.failed && it < 300 && status == GSL_CONTINUE; it++) {
    st = gsl_root_fsolver_iterate(so);
    /* on log D: 1e-14 absolute is a relative 1e-14 in D, and stays above ulp(log D) */
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(so), gsl_root_fsolver_x_upper(so),
                                    1e-14, 4e-16);
  }
  double x = gsl_root_fsolver_root(so);
  gsl_root_fsolver_free(so);
  gsl_integration_workspace_free(w);
  if (st || s.failed || status != GSL_SUCCESS || !isfinite(x)) return SETAE_ERR_ROOT;
  *D = exp(x);
  return SETAE_OK;
}

/* ------------------------------------------------------------------------------------------ */
/* the closed forms */

double setae_formulas_value(setae_formula_id id, const setae_formulas_params *p) {
  if (!p || !valid_id(id)) return NAN;
  if (is_slp_id(id) != (p->law == SETAE_ADHESION_SLP)) return NAN;
  const double sr = sqrt(p->rho), d = p->delta00, V = p->V;
  switch (id) {
  case SETAE_FORMULA_EQ69: return p->D0;
  case SETAE_FORMULA_EQ79: return p->a_m / sqrt(2.0);
  case SETAE_FORMULA_EQ85: return p->Q_s - M_PI * p->a_m * p->a_m * p->p_c / sr;
  case SETAE_FORMULA_E8: return -M_PI * p->k_inf * p->R * p->pbar_c * p->pbar_c / p->rho;
  case SETAE_FORMULA_EQ86: return p->Q_s;
  case SETAE_FORMULA_EQ87: return d - sr * p->pbar_c;
  case SETAE_FORMULA_EQ89: return p->T;
  case SETAE_FORMULA_EQ89_69: return p->D0 + p->T;
  case SETAE_FORMULA_EQ90: return 1 / p->rho;
  case SETAE_FORMULA_SLP_TINC: return p->dl_max / V;
  case SETAE_FORMULA_SLP_A: return p->a_m / sqrt(2.0);
  case SETAE_FORMULA_SLP_TEND: return (p->dl_max + d) / V;
  case SETAE_FORMULA_SLP_DEND: return -p->dl_max;
  case SETAE_FORMULA_SLP_EQ90: return 1;
  default: return NAN; /* eq. 61 and the SLP forces need the material: formulas_run.c */
  }
}

/* ------------------------------------------------------------------------------------------ */
/* the criterion */

static const char *R_EXACT5 = "exact for step-hold-retract at any rate and dwell (ERRATA E4, E5)";
static const char *R_EXACT2 = "exact (Section 2: eqs. 4-6, any material, rate and dwell)";
static const char *R_EXACT86 = "exact up to the dwell term: Q(t_m) = Q_s Psi(t_m)";
static const char *R_FAST = "leading order of fast unloading after a long dwell";
static const char *R_REGIME = "outside the fast-unloading regime (relaxation during the unloading)";
static const char *R_DWELL = "short dwell: Psi(t_m) - 1 not small (ERRATA E9)";
static const char *R_BELOW = "below the strong-adhesion threshold pbar_c < sqrt(rho) delta00: "
                             "the pull-off is a smooth minimum (ERRATA E8; see row E8)";
static const char *R_ABOVE = "above the strong-adhesion threshold: the pull-off is at the kink "
                             "t_inc (see row 85)";

/* first-order error estimates E1 (the coefficients of mu measured on the maps: exact at first
 * order for the standard solid) amplified by 1/(1 - 2 mu) beyond first order (no estimate once
 * mu >= 1/2), and the dwell floor */
static double amplify_k(double e1, double mu, double k) {
  return k * mu < 1 ? e1 / (1 - k * mu) : INFINITY;
}
static double amplify(double e1, double mu) { return amplify_k(e1, mu, 2); }

static setae_verdict judge_relaxed(setae_formula_id id, const setae_formulas_params *p,
                                   double *predicted, const char **reason);

static const char *R_FAST_TERMS =
    "the spectrum's fast terms (tau_i < (t_inc - t_m)/10) relax during the incubation: the "
    "error is that of rho against the relaxed rho' = 1/(1/rho - g_fast), plus the criterion at rho'";

setae_verdict setae_formulas_judge(setae_formula_id id, const setae_formulas_params *p,
                                   double *predicted, const char **reason) {
  if (p && valid_id(id) && p->law == SETAE_ADHESION_SCHAPERY && p->n_fast > 0 &&
      id != SETAE_FORMULA_EQ61 && id != SETAE_FORMULA_EQ86)
    return judge_relaxed(id, p, predicted, reason);
  double e_mu = 0, e_dw = 0;
  const char *why = R_FAST;
  int gate = 0; /* outside the formula's statement */
  if (!p || !valid_id(id)) {
    if (predicted) *predicted = NAN;
    if (reason) *reason = "unknown formula";
    return SETAE_VERDICT_DOES_NOT_APPLY;
  }
  const double sr = sqrt(p->rho), dw = p->dwell, mi = p->mu_inc, me = p->mu_end;
  const double md = fmax(me - mi, 0), x = p->P / sr;
  const double e89 = amplify(mi + md / 2, me); /* the debonding duration, eq. 89 */
  switch (id) {
  case SETAE_FORMULA_EQ61: why = R_EXACT5; break;
  case SETAE_FORMULA_EQ69: e_mu = amplify(mi / 3, mi); break;
  case SETAE_FORMULA_EQ87: e_mu = sr * p->P * amplify(mi / 3, mi); break;
  case SETAE_FORMULA_EQ85:
    gate = p->P < sr;
    if (gate) why = R_BELOW;
    e_mu = amplify_k(mi / 6 * 2 * x / fabs(2 * x - 1) + 0.15 * md, me, 2.5);
    e_dw = 1.5 * dw;
    break;
  case SETAE_FORMULA_E8:
    gate = p->P >= sr;
    if (gate) why = R_ABOVE;
    e_mu = amplify(mi / 3, me);
    e_dw = 1.5 * dw;
    break;
  case SETAE_FORMULA_EQ86:
    e_dw = dw / (1 + dw);
    why = R_EXACT86;
    break;
  case SETAE_FORMULA_EQ89:
    e_mu = e89;
    e_dw = 1.5 * dw;
    break;
  case SETAE_FORMULA_EQ89_69:
    e_mu = (p->D0 * amplify(mi / 3, mi) + p->T * e89) / (p->D0 + p->T);
    e_dw = 1.5 * dw;
    break;
  case SETAE_FORMULA_EQ79:
    /* a^2 at t_h: the shift of t_inc, (x mu_inc/3) of a_m^2, and half the slope's error; the
     * difference in a is that in a^2 over 2 a(t_h)/a_m = sqrt 2 */
    e_mu = amplify(x * mi / 3 + (mi + md / 2) / 2, me) / sqrt(2.0);
    e_dw = 1.5 * dw;
    break;
  case SETAE_FORMULA_EQ90:
    e_mu = e89;
    e_dw = 1.5 * dw;
    break;
  default: why = R_EXACT2; break; /* Section 2 */
  }
  const double E = e_mu + e_dw;
  if (predicted) *predicted = E;
  setae_verdict v = gate ? SETAE_VERDICT_DOES_NOT_APPLY
                    : E <= 1e-2 ? SETAE_VERDICT_HOLDS
                    : E <= 1e-1 ? SETAE_VERDICT_ROUGH
                                : SETAE_VERDICT_DOES_NOT_APPLY;
  if (!gate && v != SETAE_VERDICT_HOLDS) why = e_dw > e_mu ? R_DWELL : R_REGIME;
  if (reason) *reason = why;
  return v;
}

static setae_verdict class_of(double e) {
  return e <= 1e-2 ? SETAE_VERDICT_HOLDS : e <= 1e-1 ? SETAE_VERDICT_ROUGH : SETAE_VERDICT_DOES_NOT_APPLY;
}

setae_verdict setae_formulas_verdict(setae_verdict predicted, double rel_diff, double convergence,
                                     int checked, const char **reason) {
  if (predicted == SETAE_VERDICT_DOES_NOT_APPLY) return predicted;
  if (!(rel_diff >= 0 && rel_diff < INFINITY)) {
    if (reason) *reason = "no converged value to compare the formula with";
    return SETAE_VERDICT_UNVERIFIED;
  }
  if (checked && isnan(convergence)) {
    if (reason)
      *reason = "the convergence check failed, so the converged answer is not confirmed";
    return SETAE_VERDICT_UNVERIFIED;
  }
  if (checked && !(convergence <= 0.1 * fmax(rel_diff, 1e-2))) {
    if (reason)
      *reason = "the converged answer is not converged: rtol and rtol_check differ by more than "
                "a tenth of max(rel_diff, 1e-2)";
    return SETAE_VERDICT_UNVERIFIED;
  }
  const setae_verdict vm = class_of(rel_diff);
  if (vm > predicted) {
    if (reason)
      *reason = "the measured difference from the converged answer is larger than the "
                "criterion predicts";
    return vm;
  }
  return predicted;
}

/* issue 21: the criterion with fast terms (setae/formulas.h, n_fast): the formula at rho against
 * the same formula at the relaxed rho_r, plus the criterion on the relaxed problem and the fast
 * terms' lag. A relaxed problem outside the formula's statement (eq. 85 below the threshold
 * sqrt(rho_r), E8 above it) makes it "does not apply" with that reason. */
static setae_verdict judge_relaxed(setae_formula_id id, const setae_formulas_params *p,
                                   double *predicted, const char **reason) {
  setae_formulas_params r = *p;
  r.n_fast = 0;
  r.rho = p->rho_r;
  r.threshold = sqrt(p->rho_r);
  r.D0 = p->D0_r;
  r.T = p->T_r;
  /* what the fast terms have not relaxed yet acts as relaxation during the unloading */
  r.mu_inc = p->mu_inc_r + p->lag_fast;
  r.mu_end = p->mu_end_r + p->lag_fast;
  r.eta = p->eta_r;
  r.etaD0 = p->eta_r * p->D0_r;
  const char *why_r = NULL;
  double e_r = NAN;
  setae_verdict vr = setae_formulas_judge(id, &r, &e_r, &why_r);
  const int gate_p = (id == SETAE_FORMULA_EQ85 && p->P < sqrt(p->rho)) ||
                     (id == SETAE_FORMULA_E8 && p->P >= sqrt(p->rho));
  const int gate_r = (id == SETAE_FORMULA_EQ85 && r.P < r.threshold) ||
                     (id == SETAE_FORMULA_E8 && r.P >= r.threshold);
  const double v = setae_formulas_value(id, p);
  double vr_val = setae_formulas_value(id, &r);
  if (id == SETAE_FORMULA_EQ79) {
    /* a(t_h) is compared at the formula's t_h = t_m + D0 + T/2 (rho's), where the relaxed eq. 79
     * gives a^2/a_m^2 = 1 - V (t_h - t_m - D0_r)/(rho_r delta00) */
    const double q = 1 - p->V * (p->D0 + 0.5 * p->T - p->D0_r) / (p->rho_r * p->delta00);
    vr_val = p->a_m * sqrt(fmax(q, 0));
  }
  const double s = id == SETAE_FORMULA_EQ79 ? p->a_m
                   : id == SETAE_FORMULA_EQ87 ? p->delta00
                                              : fabs(vr_val);
  const double den = 1 - e_r;
  const double E = den > 0 ? (fabs(v - vr_val) / s + e_r) / den : INFINITY;
  if (predicted) *predicted = E;
  if (gate_p || gate_r) {
    if (reason) *reason = why_r;
    (void)vr;
    return SETAE_VERDICT_DOES_NOT_APPLY;
  }
  if (reason) *reason = R_FAST_TERMS;
  return E <= 1e-2 ? SETAE_VERDICT_HOLDS : E <= 1e-1 ? SETAE_VERDICT_ROUGH
                                                    : SETAE_VERDICT_DOES_NOT_APPLY;
}
