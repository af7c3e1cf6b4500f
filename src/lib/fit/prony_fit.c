/* prony_fit.c: setae_fit_prony, a Prony series fitted to E(t) or to E'(omega), E''(omega) by
 * NNLS on fixed log-spaced times, then a trust-region refinement in log parameters. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "util/fault.h"

/* a GSL allocation through the fault-injection site of allocations (util/fault.h) */
#define FIT_GSL_ALLOC(call) (setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : (call))
#include "setae/material.h"
#include "util/numerics.h"

#define AUTO_PER_DECADE 2.0  /* relaxation times per decade of the data, terms = auto */
#define DROP_REL 1e-6        /* auto: a term that changes no fitted value by this is dropped */
#define MERGE_REL 0.1        /* auto: terms whose times differ by less than 10 % are merged */
#define MAX_ITER 500         /* trust-region iterations per refinement */

/* the problem in units of E_ref (the largest modulus of the data) */
typedef struct {
  const setae_fit_data *d;
  double E_ref;
  size_t m;  /* residuals: n (relaxation) or 2n (dynamic: E' rows, then E'' rows) */
  size_t nt; /* terms */
  /* issue 21: during the refinement log tau = s_c + s_h tanh(z), within the widened window */
  int bounded;
  double s_c, s_h;
} fit_problem;

/* log tau of parameter value v, and d(log tau)/dv */
static double s_param(const fit_problem *p, double v, double *ds) {
  if (!p->bounded) {
    if (ds) *ds = 1;
    return v;
  }
  double t = tanh(v);
  if (ds) *ds = p->s_h * (1 - t * t);
  return p->s_c + p->s_h * t;
}

/* the data value and abscissa of residual k */
static double datum(const fit_problem *p, size_t k, double *x, int *loss) {
  const setae_fit_data *d = p->d;
  size_t i = k < d->n ? k : k - d->n;
  *x = d->x[i];
  *loss = k >= d->n;
  return (*loss ? d->E2[i] : d->E[i]) / p->E_ref;
}

/* Basis value phi of one term of time tau (log tau = s) at residual k, and dphi/ds. Evaluated
 * through u = log(omega tau) so that 30 decades neither overflow nor lose precision:
 * E': 1/(1 + e^{-2u}), E'': 1/(2 cosh u) = e^{-|u|}/(1 + e^{-2|u|}); E(t): exp(-t/tau). */
static double basis(setae_fit_kind kind, int loss, double x, double s, double *dphi) {
  if (kind == SETAE_FIT_RELAXATION) {
    double q = x * exp(-s), phi = exp(-q);
    if (dphi) *dphi = phi * q;
    return phi;
  }
  double u = log(x) + s;
  if (!loss) {
    double phi = u > 0 ? 1 / (1 + exp(-2 * u)) : exp(2 * u) / (1 + exp(2 * u));
    if (dphi) *dphi = 2 * phi * (1 - phi);
    return phi;
  }
  double e = exp(-2 * fabs(u)), psi = sqrt(e) / (1 + e);
  if (dphi) *dphi = -tanh(u) * psi;
  return psi;
}

/* parameters: p[0] = log(E_inf/E_ref), p[1..nt] = log(E_i/E_ref), p[nt+1..2nt] = log tau_i */
static int resid_f(const gsl_vector *pv, void *ctx, gsl_vector *f) {
  const fit_problem *p = ctx;
  size_t nt = p->nt;
  for (size_t k = 0; k < p->m; k++) {
    double x;
    int loss;
    double y = datum(p, k, &x, &loss);
    double v = loss ? 0 : exp(gsl_vector_get(pv, 0));
    for (size_t j = 0; j < nt; j++)
      v += exp(gsl_vector_get(pv, 1 + j)) *
           basis(p->d->kind, loss, x, s_param(p, gsl_vector_get(pv, 1 + nt + j), NULL), NULL);
    gsl_vector_set(f, k, v / y - 1);
  }
  return GSL_SUCCESS;
}

static int resid_df(const gsl_vector *pv, void *ctx, gsl_matrix *J) {
  const fit_problem *p = ctx;
  size_t nt = p->nt;
  for (size_t k = 0; k < p->m; k++) {
    double x;
    int loss;
    double y = datum(p, k, &x, &loss);
    gsl_matrix_set(J, k, 0, loss ? 0 : exp(gsl_vector_get(pv, 0)) / y);
    for (size_t j = 0; j < nt; j++) {
      double dphi, ds, Ej = exp(gsl_vector_get(pv, 1 + j));
      double sj = s_param(p, gsl_vector_get(pv, 1 + nt + j), &ds);
      double phi = basis(p->d->kind, loss, x, sj, &dphi);
      gsl_matrix_set(J, k, 1 + j, Ej * phi / y);
      gsl_matrix_set(J, k, 1 + nt + j, Ej * dphi * ds / y);
    }
  }
  return GSL_SUCCESS;
}

/* RMS of the relative residuals of (E_inf, E[], s[]) (units of E_ref); worst residual too */
static double rms_of(const fit_problem *p, double Einf, const double E[], const double s[],
                     size_t *worst, double *worst_value) {
  double sum = 0, big = -1;
  for (size_t k = 0; k < p->m; k++) {
    double x;
    int loss;
    double y = datum(p, k, &x, &loss), v = loss ? 0 : Einf;
    for (size_t j = 0; j < p->nt; j++) v += E[j] * basis(p->d->kind, loss, x, s[j], NULL);
    double r = v / y - 1;
    sum += r * r;
    if (fabs(r) > big || !isfinite(r)) {
      big = isfinite(r) ? fabs(r) : INFINITY;
      if (worst) *worst = k;
      if (worst_value) *worst_value = r;
    }
  }
  return sqrt(sum / (double)p->m);
}

/* issue 21: the residual tests (setae_fit_residual_test) on the relative residuals, E (or
 * E') in x order and E'' in x order as a second series; misfit when systematic and the RMS
 * is above SETAE_FIT_MISFIT_FLOOR (below it the fit is exact to the data's digits) */
static void resid_tests(const fit_problem *p, double Einf, const double E[], const double s[],
                        setae_fit_result *r) {
  r->runs_z = r->lag1_autocorr = r->lag1_z = NAN;
  double *e = setae_malloc(p->m * sizeof *e);
  if (!e) return; /* the tests are then not run (resid_tested = 0) */
  for (size_t k = 0; k < p->m; k++) {
    double x;
    int loss;
    double y = datum(p, k, &x, &loss), v = loss ? 0 : Einf;
    for (size_t j = 0; j < p->nt; j++) v += E[j] * basis(p->d->kind, loss, x, s[j], NULL);
    e[k] = v / y - 1;
  }
  const size_t off[3] = {0, p->d->n, p->m};
  setae_fit_resid_stats rs;
  const int sys = setae_fit_residual_test(p->m > p->d->n ? 2 : 1, off, e, &rs);
  free(e);
  r->resid_tested = sys >= 0;
  r->runs_z = rs.runs_z;
  r->lag1_autocorr = rs.lag1;
  r->lag1_z = rs.lag1_z;
  r->misfit = sys == 1 && r->rms >= SETAE_FIT_MISFIT_FLOOR;
}

/* Step 2: NNLS weights on the fixed log-times s[nt]: Einf and E[nt] (units of E_ref). */
static int nnls_weights(const fit_problem *p, const double s[], double *Einf, double E[]) {
  size_t nc = p->nt + 1;
  double *A = setae_malloc(p->m * nc * sizeof *A), *b = setae_malloc(p->m * sizeof *b);
  double *x = setae_malloc(nc * sizeof *x);
  int st = A && b && x ? SETAE_OK : SETAE_ERR_NOMEM;
  for (size_t k = 0; k < p->m && !st; k++) {
    double xv;
    int loss;
    double y = datum(p, k, &xv, &loss);
    A[k * nc] = loss ? 0 : 1 / y;
    for (size_t j = 0; j < p->nt; j++)
      A[k * nc + 1 + j] = basis(p->d->kind, loss, xv, s[j], NULL) / y;
    b[k] = 1;
  }
  if (!st) st = setae_fit_nnls(p->m, nc, A, b, x, NULL);
  if (!st) {
    *Einf = x[0];
    for (size_t j = 0; j < p->nt; j++) E[j] = x[1 + j];
  }
  free(A);
  free(b);
  free(x);
  return st;
}

/* Step 3: trust-region refinement of (Einf, E[], s[]) in place (all > 0 on entry). Returns
 * SETAE_OK with the refined values when they are finite and their RMS is not larger, else
 * leaves them unchanged (*kept = 0). */
static int refine(fit_problem *p, double *Einf, double E[], double s[], size_t *iters,
                  int *kept) {
  size_t np = 2 * p->nt + 1;
  *kept = 0;
  if (p->m < np) return SETAE_OK;
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace *w =
      FIT_GSL_ALLOC(gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, p->m, np));
  gsl_vector *p0 = FIT_GSL_ALLOC(gsl_vector_alloc(np));
  if (!w || !p0) {
    if (w) gsl_multifit_nlinear_free(w);
    gsl_vector_free(p0);
    return SETAE_ERR_NOMEM;
  }
  gsl_vector_set(p0, 0, log(*Einf));
  p->bounded = 1;
  for (size_t j = 0; j < p->nt; j++) {
    gsl_vector_set(p0, 1 + j, log(E[j]));
    double u = (s[j] - p->s_c) / p->s_h; /* inside (-1, 1): every s starts in the window */
    u = fmax(-1 + 1e-12, fmin(1 - 1e-12, u));
    gsl_vector_set(p0, 1 + p->nt + j, atanh(u));
  }
  gsl_multifit_nlinear_fdf fdf = {.f = resid_f, .df = resid_df, .fvv = NULL, .n = p->m,
                                  .p = np, .params = p};
  int st = SETAE_OK, info = 0;
  if (setae_fault_fire(SETAE_FAULT_GSL) || gsl_multifit_nlinear_init(p0, &fdf, w) != GSL_SUCCESS) {
    st = SETAE_ERR_SOLVER;
  } else {
    /* GSL_EMAXITER still leaves the best point found: judged by its RMS below. The driver
     * returns GSL_EMAXITER with info = GSL_ENOPROG when its first iteration found no step that
     * lowers the cost (no progress from the start point): that iteration took no step and is not
     * counted */
    const int gs = gsl_multifit_nlinear_driver(MAX_ITER, 1e-14, 1e-15, 1e-15, NULL, NULL, &info, w);
    size_t taken = gsl_multifit_nlinear_niter(w);
    if (gs == GSL_EMAXITER && info == GSL_ENOPROG && taken > 0) taken--;
    *iters += taken;
    const gsl_vector *xv = gsl_multifit_nlinear_position(w);
    double *E1 = setae_malloc(p->nt * sizeof *E1), *s1 = setae_malloc(p->nt * sizeof *s1);
    if (!E1 || !s1) {
      st = SETAE_ERR_NOMEM;
    } else {
      int finite = 1;
      double Einf1 = exp(gsl_vector_get(xv, 0));
      finite &= isfinite(Einf1) && Einf1 > 0;
      for (size_t j = 0; j < p->nt; j++) {
        E1[j] = exp(gsl_vector_get(xv, 1 + j));
        s1[j] = s_param(p, gsl_vector_get(xv, 1 + p->nt + j), NULL);
        finite &= isfinite(E1[j]) && isfinite(s1[j]) && fabs(s1[j]) < 138; /* 1e+-60 */
      }
      double r0 = rms_of(p, *Einf, E, s, NULL, NULL);
      double r1 = finite ? rms_of(p, Einf1, E1, s1, NULL, NULL) : INFINITY;
      if (isfinite(r1) && r1 <= r0) {
        *Einf = Einf1;
        memcpy(E, E1, p->nt * sizeof *E);
        memcpy(s, s1, p->nt * sizeof *s);
        *kept = 1;
      }
    }
    free(E1);
    free(s1);
  }
  p->bounded = 0;
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(p0);
  return st;
}

/* issue 21: the standard errors of E_inf and rho = E_inf/E_0 (relative to E_inf: se/E_inf,
 * and absolute for rho) from the covariance of the parameters (log E_inf, log E_i, log tau_i)
 * at the final fit: C = s2 (J^T J)^-1 by gsl_multifit_nlinear_covar (dependent columns, as
 * its QR finds them with epsrel 1e-12, get zero variance), s2 = sum r^2/(m - p) the variance
 * of the relative residuals; then the delta method, d log E_inf = 1 and drho = rho (1 - rho)
 * d log E_inf - rho sum_i (E_i/E_0) d log E_i. NaN when m <= p or on a failure. */
static void fit_errors(fit_problem *p, double Einf, const double E[], const double s[],
                       double *se_rel_Einf, double *se_rho) {
  *se_rel_Einf = *se_rho = NAN;
  size_t np = 2 * p->nt + 1;
  if (p->m <= np) return;
  gsl_matrix *J = FIT_GSL_ALLOC(gsl_matrix_alloc(p->m, np));
  gsl_matrix *C = FIT_GSL_ALLOC(gsl_matrix_alloc(np, np));
  gsl_vector *v = FIT_GSL_ALLOC(gsl_vector_alloc(np));
  if (J && C && v) {
    gsl_vector_set(v, 0, log(Einf));
    for (size_t j = 0; j < p->nt; j++) {
      gsl_vector_set(v, 1 + j, log(E[j]));
      gsl_vector_set(v, 1 + p->nt + j, s[j]);
    }
    p->bounded = 0;
    resid_df(v, p, J);
    double rms = rms_of(p, Einf, E, s, NULL, NULL);
    double s2 = rms * rms * (double)p->m / (double)(p->m - np);
    if (gsl_multifit_nlinear_covar(J, 1e-12, C) == GSL_SUCCESS) {
      double E0 = Einf;
      for (size_t j = 0; j < p->nt; j++) E0 += E[j];
      double rho = Einf / E0;
      gsl_vector_set_zero(v);
      gsl_vector_set(v, 0, rho * (1 - rho));
      for (size_t j = 0; j < p->nt; j++) gsl_vector_set(v, 1 + j, -rho * E[j] / E0);
      double q = 0;
      for (size_t a = 0; a < np; a++)
        for (size_t b = 0; b < np; b++)
          q += gsl_vector_get(v, a) * gsl_matrix_get(C, a, b) * gsl_vector_get(v, b);
      double c00 = gsl_matrix_get(C, 0, 0);
      if (c00 >= 0 && q >= 0) {
        *se_rel_Einf = sqrt(s2 * c00);
        *se_rho = sqrt(s2 * q);
      }
    }
  }
  if (J) gsl_matrix_free(J);
  if (C) gsl_matrix_free(C);
  gsl_vector_free(v);
}

static void fail(char *err, size_t errlen, const char *fmt, ...) {
  if (!err || !errlen) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
}

/* the data obey the loader's rules */
static int data_ok(const setae_fit_data *d) {
  if (!d->x || !d->E || (d->kind == SETAE_FIT_DYNAMIC && !d->E2)) return 0;
  if (d->kind != SETAE_FIT_RELAXATION && d->kind != SETAE_FIT_DYNAMIC) return 0;
  for (size_t i = 0; i < d->n; i++) {
    if (!(isfinite(d->x[i]) && d->x[i] > 0 && isfinite(d->E[i]) && d->E[i] > 0)) return 0;
    if (i && !(d->x[i] > d->x[i - 1])) return 0;
    if (d->kind == SETAE_FIT_DYNAMIC && !(isfinite(d->E2[i]) && d->E2[i] > 0)) return 0;
  }
  return 1;
}

/* keeps the terms with keep(E_j) (compacting E and s); returns the new count */
static size_t compact(size_t nt, double E[], double s[], double floor_E) {
  size_t k = 0;
  for (size_t j = 0; j < nt; j++)
    if (E[j] > floor_E) {
      E[k] = E[j];
      s[k++] = s[j];
    }
  return k;
}

/* drops the smallest terms until 2 nt + 1 <= m */
static size_t cap_terms(size_t nt, size_t m, double E[], double s[]) {
  while (nt && 2 * nt + 1 > m) {
    size_t jmin = 0;
    for (size_t j = 1; j < nt; j++)
      if (E[j] < E[jmin]) jmin = j;
    for (size_t j = jmin; j + 1 < nt; j++) {
      E[j] = E[j + 1];
      s[j] = s[j + 1];
    }
    nt--;
  }
  return nt;
}

/* Fixed terms: adjacent terms (sorted by s, as the grid is) merged pairwise, the closest pair
 * in log tau first, into one of the summed weight at the weight-averaged log time, until at
 * most `terms` remain. */
static size_t merge_terms(size_t nt, size_t terms, double E[], double s[]) {
  while (nt > terms && nt > 1) {
    size_t k = 0;
    for (size_t j = 1; j + 1 < nt; j++)
      if (s[j + 1] - s[j] < s[k + 1] - s[k]) k = j;
    double Es = E[k] + E[k + 1];
    s[k] = (E[k] * s[k] + E[k + 1] * s[k + 1]) / Es;
    E[k] = Es;
    for (size_t j = k + 1; j + 1 < nt; j++) {
      E[j] = E[j + 1];
      s[j] = s[j + 1];
    }
    nt--;
  }
  return nt;
}

/* Auto: sorts the terms by s, then merges (as merge_terms does) every adjacent pair whose times
 * differ by less than MERGE_REL (the refinement tends to split one relaxation into two close
 * ones); returns the count kept. */
static size_t merge_close(size_t nt, double E[], double s[]) {
  for (size_t a = 1; a < nt; a++)
    for (size_t b = a; b > 0 && s[b - 1] > s[b]; b--) {
      double te = E[b], ts = s[b];
      E[b] = E[b - 1];
      s[b] = s[b - 1];
      E[b - 1] = te;
      s[b - 1] = ts;
    }
  size_t k = 0;
  for (size_t j = 0; j < nt; j++) {
    if (k && s[j] - s[k - 1] < log(1 + MERGE_REL)) {
      double Es = E[k - 1] + E[j];
      s[k - 1] = (E[k - 1] * s[k - 1] + E[j] * s[j]) / Es;
      E[k - 1] = Es;
    } else {
      E[k] = E[j];
      s[k++] = s[j];
    }
  }
  return k;
}

/* Auto: drops every term whose largest contribution to a data point, max_k E_j phi_j(x_k)/y_k,
 * is below DROP_REL (it changes no fitted value by more than that fraction); returns the count
 * kept. */
static size_t prune(const fit_problem *p, double E[], double s[]) {
  size_t keep = 0;
  for (size_t j = 0; j < p->nt; j++) {
    double c = 0;
    for (size_t k = 0; k < p->m; k++) {
      double x;
      int loss;
      double y = datum(p, k, &x, &loss);
      c = fmax(c, E[j] * basis(p->d->kind, loss, x, s[j], NULL) / y);
    }
    if (c >= DROP_REL) {
      E[keep] = E[j];
      s[keep++] = s[j];
    }
  }
  return keep;
}

int setae_fit_prony(const setae_fit_data *d, const setae_fit_options *opt, setae_fit_result *r,
                    char *err, size_t errlen) {
  setae_numerics_init();
  if (r) memset(r, 0, sizeof *r);
  if (!d || !r || !data_ok(d)) {
    fail(err, errlen, "the data are not positive, finite and increasing in %s",
         d && d->x_name[0] ? d->x_name : "x");
    return SETAE_ERR_INVALID;
  }
  size_t terms = opt ? opt->terms : 0;
  fit_problem p = {.d = d, .m = d->kind == SETAE_FIT_DYNAMIC ? 2 * d->n : d->n};
  size_t need_m = terms ? 2 * terms + 1 : 3;
  if (d->n == 0 || p.m < need_m) {
    size_t need = d->kind == SETAE_FIT_DYNAMIC ? (need_m + 1) / 2 : need_m;
    char where[600] = "data: ";
    if (d->source && d->line && d->n)
      snprintf(where, sizeof where, "%s:%d: ", d->source, d->line[d->n - 1]);
    char what[64] = "terms = auto";
    if (terms) snprintf(what, sizeof what, "%zu term%s", terms, terms == 1 ? "" : "s");
    fail(err, errlen, "%scolumn %s: expected at least %zu points for %s, got %zu", where,
         d->x_name[0] ? d->x_name : "x", need, what, d->n);
    return SETAE_ERR_INVALID;
  }
  double Emin = INFINITY, Emax = 0;
  for (size_t i = 0; i < d->n; i++) {
    if (d->E[i] > Emax) Emax = d->E[i];
    if (d->E[i] < Emin) Emin = d->E[i];
    if (d->E2 && d->E2[i] > Emax) Emax = d->E2[i];
  }
  p.E_ref = Emax;
  /* the times' span: t_min..t_max, or 1/omega_max..1/omega_min */
  double lo = d->kind == SETAE_FIT_RELAXATION ? log(d->x[0]) : -log(d->x[d->n - 1]);
  double hi = d->kind == SETAE_FIT_RELAXATION ? log(d->x[d->n - 1]) : -log(d->x[0]);
  size_t ngrid = 1 + (size_t)ceil(AUTO_PER_DECADE * (hi - lo) / log(10.0));
  double *E = setae_calloc(ngrid, sizeof *E), *s = setae_calloc(ngrid, sizeof *s);
  if (!E || !s) {
    free(E);
    free(s);
    fail(err, errlen, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  /* issue 21: the window of the relaxation times, SETAE_FIT_TAU_MARGIN decades beyond the data */
  double margin = SETAE_FIT_TAU_MARGIN * log(10.0);
  p.s_c = 0.5 * (lo + hi);
  p.s_h = 0.5 * (hi - lo) + margin;
  for (size_t j = 0; j < ngrid; j++)
    s[j] = ngrid == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * (double)j / (double)(ngrid - 1);
  p.nt = ngrid;
  double Einf = 0;
  int st = nnls_weights(&p, s, &Einf, E);
  if (st) {
    fail(err, errlen, "the non-negative least-squares solve failed (%s)", setae_strerror(st));
    free(E);
    free(s);
    return st;
  }
  /* setae needs E_inf > 0: a relaxed modulus the data do not reach starts small */
  double Einf_floor = 1e-6 * Emin / p.E_ref;
  if (!(Einf > Einf_floor)) Einf = Einf_floor;
  r->rms_nnls = rms_of(&p, Einf, E, s, NULL, NULL);
  p.nt = compact(p.nt, E, s, 0);
  if (terms) p.nt = merge_terms(p.nt, terms, E, s);
  p.nt = cap_terms(p.nt, p.m, E, s);
  for (;;) {
    int kept = 0;
    st = refine(&p, &Einf, E, s, &r->iterations, &kept);
    if (st) break;
    r->refined |= kept;
    if (terms) break;
    size_t n1 = merge_close(prune(&p, E, s), E, s);
    if (n1 == p.nt) break;
    p.nt = n1;
  }
  /* a weight below 1e-100 E_inf is no stiffness and would not survive the material file's
   * number grammar (no subnormals): dropped in every mode */
  if (!st) p.nt = compact(p.nt, E, s, 1e-100 * Einf);
  if (!st) {
    r->kind = d->kind;
    r->n = p.nt;
    r->E = setae_malloc((p.nt ? p.nt : 1) * sizeof *r->E);
    r->tau = setae_malloc((p.nt ? p.nt : 1) * sizeof *r->tau);
    r->g = setae_malloc((p.nt ? p.nt : 1) * sizeof *r->g);
    if (!r->E || !r->tau || !r->g) st = SETAE_ERR_NOMEM;
  }
  if (!st) {
    r->rms = rms_of(&p, Einf, E, s, &r->worst, &r->worst_value);
    resid_tests(&p, Einf, E, s, r);
    double se_rel = NAN;
    fit_errors(&p, Einf, E, s, &se_rel, &r->rho_se);
    r->E_inf_se = se_rel * Einf * p.E_ref;
    r->tau_lo = exp(p.s_c - p.s_h);
    r->tau_hi = exp(p.s_c + p.s_h);
    r->worst_loss = r->worst >= d->n;
    if (r->worst_loss) r->worst -= d->n;
    /* sorted by tau descending, as setae_material stores them */
    for (size_t a = 0; a < p.nt; a++) {
      size_t jmax = a;
      for (size_t b = a + 1; b < p.nt; b++)
        if (s[b] > s[jmax]) jmax = b;
      double te = E[a], ts = s[a];
      E[a] = E[jmax];
      s[a] = s[jmax];
      E[jmax] = te;
      s[jmax] = ts;
    }
    r->E_inf = Einf * p.E_ref;
    r->E_0 = r->E_inf;
    for (size_t j = 0; j < p.nt; j++) {
      r->E[j] = E[j] * p.E_ref;
      r->tau[j] = exp(s[j]);
      r->g[j] = E[j] / Einf;
      r->E_0 += r->E[j];
    }
    /* the data at the relaxed end (E' at omega_min, E at t_max) and the glassy end */
    int relax = d->kind == SETAE_FIT_RELAXATION;
    r->E_relaxed_data = relax ? d->E[d->n - 1] : d->E[0];
    r->E_glassy_data = relax ? d->E[0] : d->E[d->n - 1];
    r->E_inf_extrapolated = r->E_relaxed_data > SETAE_FIT_EXTRAPOLATION * r->E_inf;
    r->E_0_extrapolated = r->E_0 > SETAE_FIT_EXTRAPOLATION * r->E_glassy_data;
    setae_material *m = NULL;
    int ms = isfinite(r->rms) && isfinite(r->E_0)
                 ? setae_material_create_prony(p.nt, r->g, r->tau, &m)
                 : SETAE_ERR_INVALID;
    setae_material_free(&m);
    if (ms == SETAE_ERR_NOMEM) {
      fail(err, errlen, "out of memory");
      st = ms;
    } else if (ms) {
      fail(err, errlen, "the fitted spectrum is not a valid setae material (%s)",
           setae_strerror(ms));
      st = SETAE_ERR_SOLVER;
    }
  } else {
    fail(err, errlen, "the trust-region refinement failed (%s)", setae_strerror(st));
  }
  free(E);
  free(s);
  if (st) setae_fit_result_clear(r);
  return st;
}

void setae_fit_eval(const setae_fit_result *r, double x, double *E1, double *E2) {
  double v1 = r->kind == SETAE_FIT_RELAXATION || r->kind == SETAE_FIT_DYNAMIC ? r->E_inf : 0;
  double v2 = 0;
  for (size_t j = 0; j < r->n; j++) {
    double s = log(r->tau[j]);
    v1 += r->E[j] * basis(r->kind, 0, x, s, NULL);
    if (r->kind == SETAE_FIT_DYNAMIC) v2 += r->E[j] * basis(r->kind, 1, x, s, NULL);
  }
  if (E1) *E1 = v1;
  if (E2) *E2 = v2;
}

void setae_fit_result_clear(setae_fit_result *r) {
  if (!r) return;
  free(r->E);
  free(r->tau);
  free(r->g);
  memset(r, 0, sizeof *r);
}
