/* scene_fit.c: scene parameters fitted to a force curve Q(t) (issue 11, part 2; setae/fit.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/solver.h"
#include "util/fault.h"
#include "util/numerics.h"

/* GSL allocations through the fault-injection ALLOC site (util/fault.h) */
#define FIT_GSL_ALLOC(call) (setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : (call))

#define FAILED_RESIDUAL 1e3 /* each residual of a failed run: cost n 1e6/2, far above any fit */

typedef struct {
  const setae_scene *base;
  size_t n, p;
  const double *t, *Q;
  const char *const *keys;
  double scale, rtol, h_rel;
  size_t runs, failed;
  char msg[200]; /* the last failure, for the status message */
} scene_problem;

/* Q_model at the data times for the parameters x (log values): SETAE_OK and Qm[n], or a status
 * (msg set). */
static int model_eval(scene_problem *pb, const double x[], double Qm[]) {
  pb->runs++;
  setae_scene *s = setae_scene_clone(pb->base);
  if (!s) {
    snprintf(pb->msg, sizeof pb->msg, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  int st = SETAE_OK;
  for (size_t j = 0; j < pb->p && st == SETAE_OK; j++)
    st = setae_scene_set_param(s, pb->keys[j], exp(x[j]), pb->msg, sizeof pb->msg);
  setae_solver *sv = NULL;
  if (st == SETAE_OK) {
    st = setae_solver_create(s, &sv);
    if (st != SETAE_OK) snprintf(pb->msg, sizeof pb->msg, "solver: %s", setae_strerror(st));
  }
  if (st == SETAE_OK) st = setae_solver_set_rtol(sv, pb->rtol);
  if (st == SETAE_OK) st = setae_solver_set_event_rows(sv, 0);
  if (st == SETAE_OK) st = setae_solver_set_output_times(sv, pb->n, pb->t);
  if (st == SETAE_OK) {
    st = setae_solver_run(sv);
    if (st != SETAE_OK) snprintf(pb->msg, sizeof pb->msg, "run: %s", setae_solver_message(sv));
  }
  if (st == SETAE_OK) {
    const setae_row *rows = setae_solver_rows(sv);
    size_t nr = setae_solver_nrows(sv), k = 0;
    int detached = setae_solver_summary(sv)->detached;
    for (size_t i = 0; i < nr && k < pb->n && st == SETAE_OK; i++) {
      if (rows[i].is_event) continue;
      if (rows[i].t != pb->t[k]) { /* the rows are the output times, in order */
        snprintf(pb->msg, sizeof pb->msg, "run gave a row at t = %.17g for the data time %.17g",
                 rows[i].t, pb->t[k]);
        st = SETAE_ERR_SOLVER;
        break;
      }
      Qm[k++] = rows[i].Q;
    }
    if (st == SETAE_OK && k < pb->n && !detached) {
      snprintf(pb->msg, sizeof pb->msg, "run ended at t = %.6g before the data time %.6g",
               setae_solver_summary(sv)->t_last, pb->t[k]);
      st = SETAE_ERR_SOLVER;
    }
    for (; k < pb->n; k++) Qm[k] = 0.0; /* past full detachment */
    for (k = 0; k < pb->n && st == SETAE_OK; k++)
      if (!isfinite(Qm[k])) {
        snprintf(pb->msg, sizeof pb->msg, "run gave a non-finite force at t = %.6g", pb->t[k]);
        st = SETAE_ERR_SOLVER;
      }
  }
  setae_solver_free(&sv);
  setae_scene_free(&s);
  return st;
}

static int resid_f(const gsl_vector *x, void *params, gsl_vector *f) {
  scene_problem *pb = params;
  double xv[SETAE_SCENE_FIT_MAX];
  for (size_t j = 0; j < pb->p; j++) xv[j] = gsl_vector_get(x, j);
  double *Qm = f->stride == 1 ? f->data : NULL;
  if (!Qm) return GSL_EINVAL;
  int st = model_eval(pb, xv, Qm);
  if (st == SETAE_ERR_NOMEM) return GSL_ENOMEM;
  if (st != SETAE_OK) {
    pb->failed++;
    for (size_t k = 0; k < pb->n; k++) Qm[k] = FAILED_RESIDUAL;
    return GSL_SUCCESS;
  }
  for (size_t k = 0; k < pb->n; k++) Qm[k] = (Qm[k] - pb->Q[k]) / pb->scale;
  return GSL_SUCCESS;
}

/* Forward differences in x = log(value): column j = (f(x + h e_j) - f(x)) / h, h = h_rel
 * (a relative step h_rel in value_j). A failed perturbed run is a GSL error (no Jacobian). */
static int resid_df(const gsl_vector *x, void *params, gsl_matrix *J) {
  scene_problem *pb = params;
  gsl_vector *f0 = FIT_GSL_ALLOC(gsl_vector_alloc(pb->n));
  gsl_vector *f1 = FIT_GSL_ALLOC(gsl_vector_alloc(pb->n));
  gsl_vector *xp = FIT_GSL_ALLOC(gsl_vector_alloc(pb->p));
  int st = (f0 && f1 && xp) ? GSL_SUCCESS : GSL_ENOMEM;
  size_t failed0 = pb->failed;
  if (st == GSL_SUCCESS) st = resid_f(x, pb, f0);
  for (size_t j = 0; j < pb->p && st == GSL_SUCCESS; j++) {
    gsl_vector_memcpy(xp, x);
    double h = pb->h_rel;
    gsl_vector_set(xp, j, gsl_vector_get(x, j) + h);
    st = resid_f(xp, pb, f1);
    for (size_t k = 0; k < pb->n && st == GSL_SUCCESS; k++)
      gsl_matrix_set(J, k, j, (gsl_vector_get(f1, k) - gsl_vector_get(f0, k)) / h);
  }
  if (st == GSL_SUCCESS && pb->failed != failed0) st = GSL_EBADFUNC;
  gsl_vector_free(f0);
  gsl_vector_free(f1);
  gsl_vector_free(xp);
  return st;
}

static double opt_or(double v, double dflt) { return v > 0 ? v : dflt; }

/* The statistics at the solution (see setae/fit.h). */
static int fit_statistics(scene_problem *pb, gsl_multifit_nlinear_workspace *w, double sv_tol,
                          setae_scene_fit_result *r) {
  size_t n = pb->n, p = pb->p;
  const gsl_vector *x = gsl_multifit_nlinear_position(w);
  gsl_matrix *J = FIT_GSL_ALLOC(gsl_matrix_alloc(n, p));
  gsl_matrix *cov = FIT_GSL_ALLOC(gsl_matrix_alloc(p, p));
  gsl_matrix *V = FIT_GSL_ALLOC(gsl_matrix_alloc(p, p));
  gsl_vector *f = FIT_GSL_ALLOC(gsl_vector_alloc(n));
  gsl_vector *S = FIT_GSL_ALLOC(gsl_vector_alloc(p));
  gsl_vector *work = FIT_GSL_ALLOC(gsl_vector_alloc(p));
  int st = (J && cov && V && f && S && work) ? SETAE_OK : SETAE_ERR_NOMEM;
  /* a fresh Jacobian at the solution (the workspace's may be that of a rejected trial) */
  int gs = st == SETAE_OK ? resid_df(x, pb, J) : GSL_SUCCESS;
  if (gs == GSL_SUCCESS && st == SETAE_OK) gs = resid_f(x, pb, f);
  if (gs != GSL_SUCCESS) st = gs == GSL_ENOMEM ? SETAE_ERR_NOMEM : SETAE_ERR_SOLVER;
  double ssr = 0;
  if (st == SETAE_OK) {
    gsl_blas_ddot(f, f, &ssr);
    r->rms_scaled = sqrt(ssr / (double)n);
    r->rms = r->rms_scaled * pb->scale;
    if (gsl_multifit_nlinear_covar(J, 0.0, cov) != GSL_SUCCESS) st = SETAE_ERR_SOLVER;
  }
  if (st == SETAE_OK) {
    double s2 = ssr / (double)(n - p);
    for (size_t i = 0; i < p; i++) {
      double ci = gsl_matrix_get(cov, i, i);
      r->se[i] = r->estimate[i] * sqrt(s2 * ci);
      for (size_t j = 0; j < p; j++) {
        double cj = gsl_matrix_get(cov, j, j);
        r->corr[i * p + j] = gsl_matrix_get(cov, i, j) / sqrt(ci * cj);
      }
    }
    /* J = U S V^T (gsl_linalg_SV_decomp overwrites J with U) */
    if (gsl_linalg_SV_decomp(J, V, S, work) != GSL_SUCCESS) st = SETAE_ERR_SOLVER;
  }
  if (st == SETAE_OK) {
    double smax = gsl_vector_get(S, 0), smin = gsl_vector_get(S, p - 1);
    r->sv_ratio = smax > 0 ? smin / smax : 0.0;
    for (size_t i = 0; i < p; i++) {
      if (!(gsl_vector_get(S, i) < sv_tol * smax)) continue;
      size_t jmax = 0;
      for (size_t j = 1; j < p; j++)
        if (fabs(gsl_matrix_get(V, j, i)) > fabs(gsl_matrix_get(V, jmax, i))) jmax = j;
      r->singular[jmax] = 1;
    }
  }
  gsl_matrix_free(J);
  gsl_matrix_free(cov);
  gsl_matrix_free(V);
  gsl_vector_free(f);
  gsl_vector_free(S);
  gsl_vector_free(work);
  return st;
}

int setae_fit_scene(const setae_scene *base, size_t n, const double t[], const double Q[],
                    size_t nvary, const char *const keys[], const double start[],
                    const setae_scene_fit_options *opt, setae_scene_fit_result *r) {
  if (!r) return SETAE_ERR_INVALID;
  memset(r, 0, sizeof *r);
  setae_numerics_init();
  if (!base || !t || !Q || !keys || !start || nvary == 0 || nvary > SETAE_SCENE_FIT_MAX) {
    snprintf(r->message, sizeof r->message, "invalid arguments (1 to %d keys)",
             SETAE_SCENE_FIT_MAX);
    return SETAE_ERR_INVALID;
  }
  if (n <= nvary) {
    snprintf(r->message, sizeof r->message, "%zu points for %zu parameters: need more", n, nvary);
    return SETAE_ERR_INVALID;
  }
  double scale = 0;
  for (size_t k = 0; k < n; k++) {
    if (!isfinite(t[k]) || !isfinite(Q[k]) || t[k] < 0 || (k > 0 && !(t[k] > t[k - 1]))) {
      snprintf(r->message, sizeof r->message,
               "data point %zu: t must be finite, >= 0 and increasing, Q finite", k + 1);
      return SETAE_ERR_INVALID;
    }
    scale = fmax(scale, fabs(Q[k]));
  }
  if (!(scale > 0)) {
    snprintf(r->message, sizeof r->message, "the data force is zero everywhere");
    return SETAE_ERR_INVALID;
  }
  for (size_t j = 0; j < nvary; j++) {
    double v;
    char err[160];
    if (setae_scene_get_param(base, keys[j], &v, err, sizeof err) != SETAE_OK) {
      snprintf(r->message, sizeof r->message, "%s", err);
      return SETAE_ERR_INVALID;
    }
    for (size_t i = 0; i < j; i++)
      if (strcmp(keys[i], keys[j]) == 0) {
        snprintf(r->message, sizeof r->message, "%s: varied twice", keys[j]);
        return SETAE_ERR_INVALID;
      }
    if (!(start[j] > 0) || !isfinite(start[j])) {
      snprintf(r->message, sizeof r->message, "%s: start must be > 0 and finite", keys[j]);
      return SETAE_ERR_INVALID;
    }
  }
  /* the start must be a valid scene (rho < 1, ...): a bad start is bad input, not a failed run */
  setae_scene *s0 = setae_scene_clone(base);
  if (!s0) {
    snprintf(r->message, sizeof r->message, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  int st0 = SETAE_OK;
  for (size_t j = 0; j < nvary && st0 == SETAE_OK; j++) {
    char err[160];
    st0 = setae_scene_set_param(s0, keys[j], start[j], err, sizeof err);
    if (st0 != SETAE_OK) snprintf(r->message, sizeof r->message, "start: %s", err);
  }
  setae_scene_free(&s0);
  if (st0 != SETAE_OK) return st0;
  setae_scene_fit_options o = {0};
  if (opt) o = *opt;
  scene_problem pb = {.base = base, .n = n, .p = nvary, .t = t, .Q = Q, .keys = keys,
                      .scale = scale, .rtol = opt_or(o.rtol, 1e-10),
                      .h_rel = opt_or(o.h_rel, 1e-6)};
  r->p = nvary;
  r->scale = scale;

  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace *w =
      FIT_GSL_ALLOC(gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, nvary));
  gsl_vector *x0 = FIT_GSL_ALLOC(gsl_vector_alloc(nvary));
  if (!w || !x0) {
    if (w) gsl_multifit_nlinear_free(w);
    gsl_vector_free(x0);
    snprintf(r->message, sizeof r->message, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  for (size_t j = 0; j < nvary; j++) gsl_vector_set(x0, j, log(start[j]));
  gsl_multifit_nlinear_fdf fdf = {
      .f = resid_f, .df = resid_df, .fvv = NULL, .n = n, .p = nvary, .params = &pb};
  int st = SETAE_OK;
  int gs = gsl_multifit_nlinear_init(x0, &fdf, w);
  if (gs == GSL_SUCCESS && pb.failed > 0) gs = GSL_EBADFUNC;
  if (gs != GSL_SUCCESS) {
    st = gs == GSL_ENOMEM ? SETAE_ERR_NOMEM : SETAE_ERR_SOLVER;
    snprintf(r->message, sizeof r->message, "the run at the start failed: %s",
             pb.msg[0] ? pb.msg : gsl_strerror(gs));
  } else {
    int info = 0;
    size_t max_iter = o.max_iter ? o.max_iter : 100;
    gs = gsl_multifit_nlinear_driver(max_iter, opt_or(o.xtol, 1e-10), opt_or(o.gtol, 1e-12),
                                     o.ftol > 0 ? o.ftol : 0.0, NULL, NULL, &info, w);
    r->iterations = gsl_multifit_nlinear_niter(w);
    r->converged = gs == GSL_SUCCESS;
    const gsl_vector *x = gsl_multifit_nlinear_position(w);
    for (size_t j = 0; j < nvary; j++) r->estimate[j] = exp(gsl_vector_get(x, j));
    st = fit_statistics(&pb, w, opt_or(o.sv_tol, 1e-8), r);
    if (st != SETAE_OK)
      snprintf(r->message, sizeof r->message, "no statistics at the solution (GSL: %s): %s",
               gs == GSL_SUCCESS ? "converged" : gsl_strerror(gs),
               pb.msg[0] ? pb.msg : setae_strerror(st));
    if (st == SETAE_OK) {
      int len;
      if (gs == GSL_SUCCESS)
        len = snprintf(r->message, sizeof r->message, "converged (%s) after %zu iterations",
                       info == 1 ? "small step" : info == 2 ? "small gradient" : "small cost",
                       r->iterations);
      else
        len = snprintf(r->message, sizeof r->message, "not converged after %zu iterations: %s",
                       r->iterations, gsl_strerror(gs));
      if (len > 0 && (size_t)len < sizeof r->message)
        len += snprintf(r->message + len, sizeof r->message - (size_t)len,
                        "; residual RMS %.3g of max|Q|", r->rms_scaled);
      for (size_t j = 0; j < nvary && len > 0 && (size_t)len < sizeof r->message; j++)
        if (r->singular[j])
          len += snprintf(r->message + len, sizeof r->message - (size_t)len,
                          "; %s not identifiable (near-singular Jacobian)", keys[j]);
    }
  }
  r->runs = pb.runs;
  r->failed_runs = pb.failed;
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x0);
  return st;
}
