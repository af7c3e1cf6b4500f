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

#include "fit/fit_impl.h"
#include "scene/scene_impl.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/solver.h"
#include "util/fault.h"
#include "util/numerics.h"

/* GSL allocations through the fault-injection ALLOC site (util/fault.h) */
#define FIT_GSL_ALLOC(call) (setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : (call))

static double opt_or(double v, double dflt) { return v > 0 ? v : dflt; }

/* The stopping test that gsl_multifit_nlinear_driver reports in info on GSL_SUCCESS: 1, 2, 3, or
 * GSL_ETOLX, GSL_ETOLG, GSL_ETOLF (that quantity reached machine precision first). */
static const char *setae_fit_driver_info_name(int info) {
  switch (info) {
  case 1: return "small step";
  case 2: return "small gradient";
  case 3: return "small cost change";
  case GSL_ETOLX: return "step at machine precision";
  case GSL_ETOLG: return "gradient at machine precision";
  case GSL_ETOLF: return "cost change at machine precision";
  default: return "tolerance met";
  }
}

int setae_fit_residual_test(size_t nsets, const size_t off[], const double e[],
                            setae_fit_resid_stats *out) {
  setae_fit_resid_stats z = {0, 0, NAN, NAN, NAN, NAN, NAN};
  if (!out) return -1;
  *out = z;
  if (!off || !e || nsets == 0) return -1;
  double emax = 0;
  for (size_t k = off[0]; k < off[nsets]; k++)
    if (isfinite(e[k])) emax = fmax(emax, fabs(e[k]));
  const double zero = 1e-9 * emax;
  double mean = 0, var = 0, ss = 0, lag = 0;
  size_t n = 0, runs = 0, pairs = 0;
  for (size_t i = 0; i < nsets; i++) {
    size_t n1 = 0, n2 = 0;
    int last = 0; /* the sign of the previous tested residual of this series */
    double prev = 0;
    for (size_t k = off[i]; k < off[i + 1]; k++) {
      if (!isfinite(e[k])) return -1;
      if (!(fabs(e[k]) > zero)) continue;
      const int sg = e[k] > 0 ? 1 : -1;
      if (sg != last) runs++;
      if (last) {
        lag += prev * e[k];
        pairs++;
      }
      last = sg;
      prev = e[k];
      ss += e[k] * e[k];
      if (sg > 0) n1++;
      else n2++;
    }
    const double a = (double)n1, b = (double)n2, m = a + b;
    if (m > 0) mean += 1 + 2 * a * b / m;
    if (m > 1) var += 2 * a * b * (2 * a * b - m) / (m * m * (m - 1));
    n += n1 + n2;
  }
  out->n = n;
  if (n < SETAE_FIT_RESID_MIN) return -1;
  out->runs = runs;
  out->runs_mean = mean;
  out->runs_var = var;
  /* the normal approximation without continuity correction (its rates: setae/fit.h) */
  out->runs_z = var > 0 ? ((double)runs - mean) / sqrt(var) : -INFINITY;
  out->lag1 = ss > 0 ? lag / ss : 0.0;
  out->lag1_z = pairs > 0 ? out->lag1 * (double)n / sqrt((double)pairs) : 0.0;
  return out->runs_z < SETAE_FIT_RUNS_Z_MIN || out->lag1_z > SETAE_FIT_LAG1_Z_MAX;
}

#define FAILED_RESIDUAL 1e3 /* each residual of a failed run: cost n 1e6/2, far above any fit */

const char *setae_fit_weights_name(setae_fit_weights w) {
  switch (w) {
  case SETAE_FIT_WEIGHTS_AUTO: return "auto";
  case SETAE_FIT_WEIGHTS_SCALE: return "scale";
  case SETAE_FIT_WEIGHTS_SIGMA: return "sigma";
  case SETAE_FIT_WEIGHTS_RELATIVE: return "relative";
  }
  return "?";
}

int setae_fit_curve_weights(const setae_curve *c, setae_fit_weights wk, double rel_floor,
                            double w[]) {
  if (!c || !c->Q || !w || (wk == SETAE_FIT_WEIGHTS_SIGMA && !c->sigma) ||
      (unsigned)wk > SETAE_FIT_WEIGHTS_RELATIVE)
    return SETAE_ERR_INVALID;
  if (wk == SETAE_FIT_WEIGHTS_AUTO) wk = c->sigma ? SETAE_FIT_WEIGHTS_SIGMA : SETAE_FIT_WEIGHTS_SCALE;
  const double fl = opt_or(rel_floor, 0.01);
  double scale = 0;
  for (size_t k = 0; k < c->n; k++) scale = fmax(scale, fabs(c->Q[k]));
  for (size_t k = 0; k < c->n; k++)
    w[k] = wk == SETAE_FIT_WEIGHTS_SIGMA      ? c->sigma[k]
           : wk == SETAE_FIT_WEIGHTS_RELATIVE ? fabs(c->Q[k]) + fl * scale
                                              : scale;
  return SETAE_OK;
}

typedef struct {
  size_t nsets, n, p;
  const double *y;                    /* the data, all groups one after another */
  size_t off[SETAE_FIT_SETS_MAX + 1]; /* the residuals of set i: off[i] .. off[i+1]-1 */
  const double *w;                    /* the weight of each residual */
  /* the residuals of the last successful evaluation, at cache_x: the Jacobian's base point is
   * the point GSL has just evaluated (an accepted trial step), so it is not run again */
  double *cache_f, cache_x[SETAE_SCENE_FIT_MAX];
  int cache_ok;
  setae_fit_eval_fn eval;
  void *ctx;
  double h_rel;
  size_t runs, failed;
  char msg[200]; /* the last failure, for the status message */
  double *fit_model; /* issue 21: the model at the solution (fit_statistics) */
} scene_problem;

/* the curve fits' model: one run per set */
typedef struct {
  size_t nsets, p;
  const setae_fit_set *sets;
  const size_t *off;
  const char *const *keys;
  double rtol;
  double *tbuf; /* a Q(delta) curve's times, largest curve */
} curves_ctx;

int setae_fit_delta_times(const setae_scene *sc, size_t n, const double delta[], double t[],
                          char *err, size_t errlen) {
  if (!err) errlen = 0;
  const setae_protocol *pr = sc->protocol;
  if (setae_protocol_control(pr) != SETAE_CONTROL_DISPLACEMENT) {
    snprintf(err, errlen, "a Q(delta) curve needs a displacement-controlled scene (under force "
                          "control delta is a result: fit Q(t))");
    return SETAE_ERR_INVALID;
  }
  const size_t nk = setae_protocol_nknots(pr);
  const double *tk = setae_protocol_knot_times(pr);
  const double tf = setae_protocol_t_final(pr);
  const double *vk = setae_protocol_knot_values(pr);
  /* the last piece on which delta0 moves: its end (the end of a table, or the start of a final
   * hold) is reached by no later piece, so a point there maps to that end */
  size_t last_moving = nk;
  for (size_t i = 0; i < nk; i++) {
    const double tb = i + 1 < nk ? tk[i + 1] : tf;
    if (setae_protocol_rate_on(pr, i) != 0 && tb > tk[i]) last_moving = i;
  }
  size_t k = 0;        /* the piece of the previous point */
  double tprev = 0.0;  /* its time */
  for (size_t j = 0; j < n; j++) {
    int found = 0;
    for (; k < nk && !found; k++) {
      const double ta = fmax(tk[k], tprev), tb = k + 1 < nk ? tk[k + 1] : tf;
      const double rate = setae_protocol_rate_on(pr, k);
      if (!(rate != 0) || !(tb > ta) || (j > 0 && !(tb > tprev))) continue;
      const double va = setae_protocol_value_on(pr, k, ta);
      double tj = ta + (delta[j] - va) / rate;
      if (k == last_moving && k + 1 < nk && delta[j] == vk[k + 1] && (j == 0 || tb > tprev))
        tj = tb; /* at the end: the knot itself (not before or after it by rounding) */
      const int end_ok = k == last_moving && k + 1 < nk && tj == tb;
      /* on the piece: at or after its start (strictly after the previous point), before its
       * end (the end of a piece is the start of the next) */
      if (tj >= ta && (tj < tb || end_ok) && (j == 0 || tj > tprev) && isfinite(tj)) {
        t[j] = tj;
        tprev = tj;
        found = 1;
        break;
      }
    }
    if (!found) {
      snprintf(err, errlen,
               "point %zu: delta = %.6g is not reached by the protocol after t = %.6g", j + 1,
               delta[j], tprev);
      return SETAE_ERR_INVALID;
    }
  }
  return SETAE_OK;
}

/* Both engines' end of a model curve: k of the n data times t[] have their Q in Qm. A run that
 * ended before the rest without full detachment is a failure; past full detachment Q is 0; every
 * Q must be finite. SETAE_OK, or SETAE_ERR_SOLVER and the reason in msg. */
static int curve_tail(size_t n, const double t[], size_t k, int detached, double t_last,
                      double Qm[], char *msg, size_t msglen) {
  if (k < n && !detached) {
    snprintf(msg, msglen, "run ended at t = %.6g before the data time %.6g", t_last, t[k]);
    return SETAE_ERR_SOLVER;
  }
  for (; k < n; k++) Qm[k] = 0.0; /* past full detachment */
  for (k = 0; k < n; k++)
    if (!isfinite(Qm[k])) {
      snprintf(msg, msglen, "run gave a non-finite force at t = %.6g", t[k]);
      return SETAE_ERR_SOLVER;
    }
  return SETAE_OK;
}

/* Q of the discrete scene s at the curve's times t[] (the discrete engine, event rows off, at
 * rtol): SETAE_OK and Qm[n] (0 past full detachment), or a status (msg). */
static int run_curve_discrete(const setae_scene *s, const setae_curve *c, const double *t,
                              double rtol, double Qm[], char *msg, size_t msglen) {
  setae_discrete *d = NULL;
  char m[200] = "";
  int st = setae_discrete_create(s, &d, m, sizeof m);
  if (st != SETAE_OK) snprintf(msg, msglen, "discrete engine: %s", m[0] ? m : setae_strerror(st));
  if (st == SETAE_OK) st = setae_discrete_set_rtol(d, rtol);
  if (st == SETAE_OK) st = setae_discrete_set_event_rows(d, 0);
  if (st == SETAE_OK) st = setae_discrete_set_output_times(d, c->n, t);
  if (st == SETAE_OK && (st = setae_discrete_run(d)) != SETAE_OK)
    snprintf(msg, msglen, "run: %s", setae_discrete_message(d));
  if (st == SETAE_OK) {
    const setae_discrete_row *rows = setae_discrete_rows(d);
    const setae_discrete_summary *S = setae_discrete_get_summary(d);
    size_t nr = setae_discrete_nrows(d), k = 0;
    for (size_t i = 0; i < nr && k < c->n && st == SETAE_OK; i++) {
      if (rows[i].is_event) continue;
      if (rows[i].t != t[k]) {
        snprintf(msg, msglen, "run gave a row at t = %.17g for the data time %.17g", rows[i].t,
                 t[k]);
        st = SETAE_ERR_SOLVER;
        break;
      }
      Qm[k++] = rows[i].Q;
    }
    if (st == SETAE_OK) st = curve_tail(c->n, t, k, S->detached, S->t_last, Qm, msg, msglen);
  }
  setae_discrete_free(&d);
  return st;
}

/* Q of the scene s at the curve's points (times tt[]): SETAE_OK and Qm[n], or a status (msg). */
static int run_curve(const setae_scene *s, const setae_curve *c, double rtol, double *tt,
                     double Qm[], char *msg, size_t msglen) {
  const double *t = c->x;
  int st = SETAE_OK;
  if (c->axis == SETAE_CURVE_DELTA) {
    st = setae_fit_delta_times(s, c->n, c->x, tt, msg, msglen);
    t = tt;
  }
  if (st == SETAE_OK && setae_scene_foundation(s) == SETAE_FOUNDATION_DISCRETE)
    return run_curve_discrete(s, c, t, rtol, Qm, msg, msglen);
  setae_solver *sv = NULL;
  if (st == SETAE_OK) {
    st = setae_solver_create(s, &sv);
    if (st != SETAE_OK) snprintf(msg, msglen, "solver: %s", setae_strerror(st));
  }
  if (st == SETAE_OK) st = setae_solver_set_rtol(sv, rtol);
  if (st == SETAE_OK) st = setae_solver_set_event_rows(sv, 0);
  if (st == SETAE_OK) st = setae_solver_set_output_times(sv, c->n, t);
  if (st == SETAE_OK) {
    st = setae_solver_run(sv);
    if (st != SETAE_OK) snprintf(msg, msglen, "run: %s", setae_solver_message(sv));
  }
  if (st == SETAE_OK) {
    const setae_row *rows = setae_solver_rows(sv);
    size_t nr = setae_solver_nrows(sv), k = 0;
    int detached = setae_solver_summary(sv)->detached;
    for (size_t i = 0; i < nr && k < c->n && st == SETAE_OK; i++) {
      if (rows[i].is_event) continue;
      if (rows[i].t != t[k]) { /* the rows are the output times, in order */
        snprintf(msg, msglen, "run gave a row at t = %.17g for the data time %.17g", rows[i].t,
                 t[k]);
        st = SETAE_ERR_SOLVER;
        break;
      }
      Qm[k++] = rows[i].Q;
    }
    if (st == SETAE_OK)
      st = curve_tail(c->n, t, k, detached, setae_solver_summary(sv)->t_last, Qm, msg, msglen);
  }
  setae_solver_free(&sv);
  return st;
}

int setae_fit_random_strengths(const setae_scene *s, double *seed) {
  /* the strength law's seed is a scene key when the scene draws random strengths (issue 20,
   * [adhesion] strength = weibull ..., seed = S); every run of a fit clones the scene, so every
   * run draws the same strengths: common random numbers */
  double v = 0;
  if (setae_scene_foundation(s) != SETAE_FOUNDATION_DISCRETE ||
      setae_scene_get_param(s, "adhesion.seed", &v, NULL, 0) != SETAE_OK)
    return 0;
  *seed = v;
  return 1;
}

int setae_fit_discrete_seconds(const setae_scene *s, double *seconds, char *msg,
                               size_t msglen) {
  setae_discrete *d = NULL;
  setae_discrete_cost c;
  char m[200] = "";
  int st = setae_discrete_create(s, &d, m, sizeof m);
  if (st == SETAE_OK) st = setae_discrete_estimate(d, &c);
  if (st != SETAE_OK)
    snprintf(msg, msglen, "discrete engine: %s", m[0] ? m : setae_strerror(st));
  else
    *seconds = c.pillar_steps / SETAE_DISCRETE_WORK_WARN * 60.0;
  setae_discrete_free(&d);
  return st;
}

int setae_fit_check_cost(double run_s, double total_run_s, size_t nvary, int force,
                         setae_scene_fit_result *r) {
  /* a fit of p parameters: (p + 1) evaluations per iteration, some 10 iterations */
  r->est_run_seconds = run_s;
  r->est_fit_seconds = total_run_s * (double)(nvary + 1) * 10.0;
  if (run_s <= 60.0 || force) return SETAE_OK;
  snprintf(r->message, sizeof r->message,
           "one run of the discrete scene is estimated at %.3g s (more than a minute; "
           "setae_discrete_estimate), so the fit would take some %.3g h ((%zu + 1) x 10 "
           "evaluations); give --force to run it anyway",
           run_s, r->est_fit_seconds / 3600.0, nvary);
  return SETAE_ERR_INVALID;
}

/* the scene of set i with the keys at the values v[] (clone; NULL and msg on failure) */
setae_scene *setae_fit_scene_at(const setae_scene *base, size_t p, const char *const keys[],
                                const double v[], int *st, char *msg, size_t msglen) {
  setae_scene *s = setae_scene_clone(base);
  if (!s) {
    snprintf(msg, msglen, "out of memory");
    *st = SETAE_ERR_NOMEM;
    return NULL;
  }
  *st = SETAE_OK;
  for (size_t j = 0; j < p && *st == SETAE_OK; j++)
    *st = setae_scene_set_param(s, keys[j], v[j], msg, msglen);
  if (*st != SETAE_OK) setae_scene_free(&s);
  return s;
}

int setae_fit_model(const setae_scene *scene, const setae_curve *c, size_t nvary,
                    const char *const keys[], const double values[], double rtol, double Qm[],
                    char *err, size_t errlen) {
  char msg[200] = "";
  if (!err) errlen = 0;
  if (!scene || !c || !c->x || !c->Q || c->n == 0 || !Qm || (nvary && (!keys || !values))) {
    snprintf(err, errlen, "invalid arguments");
    return SETAE_ERR_INVALID;
  }
  setae_numerics_init();
  int st;
  setae_scene *s = setae_fit_scene_at(scene, nvary, keys, values, &st, msg, sizeof msg);
  double *tt = s && c->axis == SETAE_CURVE_DELTA ? setae_malloc(c->n * sizeof *tt) : NULL;
  if (s && c->axis == SETAE_CURVE_DELTA && !tt) {
    st = SETAE_ERR_NOMEM;
    snprintf(msg, sizeof msg, "out of memory");
  }
  if (st == SETAE_OK) st = run_curve(s, c, rtol > 0 ? rtol : 1e-10, tt, Qm, msg, sizeof msg);
  if (st != SETAE_OK) snprintf(err, errlen, "%s", msg);
  free(tt);
  setae_scene_free(&s);
  return st;
}

/* the curve fits' model at the values v[]: one run per set */
static int curves_eval(void *ctxp, const double v[], double Qm[], char *msg, size_t msglen) {
  curves_ctx *cx = ctxp;
  int st = SETAE_OK;
  for (size_t i = 0; i < cx->nsets && st == SETAE_OK; i++) {
    setae_scene *s = setae_fit_scene_at(cx->sets[i].scene, cx->p, cx->keys, v, &st, msg, msglen);
    if (st == SETAE_OK)
      st = run_curve(s, cx->sets[i].curve, cx->rtol, cx->tbuf, Qm + cx->off[i], msg, msglen);
    if (st != SETAE_OK && cx->nsets > 1) {
      char m[200];
      snprintf(m, sizeof m, "%s", msg);
      m[sizeof m - 24] = 0; /* room for the prefix */
      snprintf(msg, msglen, "curve %zu: %.170s", i + 1, m);
    }
    setae_scene_free(&s);
  }
  return st;
}

/* the model at the parameters x (log values): SETAE_OK and Qm[n], or a status (msg set) */
static int model_eval(scene_problem *pb, const double x[], double Qm[]) {
  pb->runs++;
  double v[SETAE_SCENE_FIT_MAX];
  for (size_t j = 0; j < pb->p; j++) v[j] = exp(x[j]);
  return pb->eval(pb->ctx, v, Qm, pb->msg, sizeof pb->msg);
}

static int resid_f(const gsl_vector *x, void *params, gsl_vector *f) {
  scene_problem *pb = params;
  double xv[SETAE_SCENE_FIT_MAX];
  for (size_t j = 0; j < pb->p; j++) xv[j] = gsl_vector_get(x, j);
  double *Qm = f->stride == 1 ? f->data : NULL;
  if (!Qm) return GSL_EINVAL;
  if (pb->cache_ok && !memcmp(xv, pb->cache_x, pb->p * sizeof *xv)) {
    memcpy(Qm, pb->cache_f, pb->n * sizeof *Qm);
    return GSL_SUCCESS;
  }
  int st = model_eval(pb, xv, Qm);
  if (st == SETAE_ERR_NOMEM) return GSL_ENOMEM;
  if (st != SETAE_OK) {
    pb->failed++;
    for (size_t k = 0; k < pb->n; k++) Qm[k] = FAILED_RESIDUAL;
    return GSL_SUCCESS;
  }
  for (size_t k = 0; k < pb->n; k++) Qm[k] = (Qm[k] - pb->y[k]) / pb->w[k];
  memcpy(pb->cache_x, xv, pb->p * sizeof *xv);
  memcpy(pb->cache_f, Qm, pb->n * sizeof *Qm);
  pb->cache_ok = 1;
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
  /* f first: the Jacobian's base point then comes from the cache (resid_f) */
  int gs = st == SETAE_OK ? resid_f(x, pb, f) : GSL_SUCCESS;
  if (gs == GSL_SUCCESS && st == SETAE_OK) gs = resid_df(x, pb, J);
  if (gs != GSL_SUCCESS) st = gs == GSL_ENOMEM ? SETAE_ERR_NOMEM : SETAE_ERR_SOLVER;
  double ssr = 0;
  if (st == SETAE_OK) {
    gsl_blas_ddot(f, f, &ssr);
    r->rms_scaled = sqrt(ssr / (double)n);
    r->chi2_dof = ssr / (double)(n - p);
    double all = 0;
    for (size_t i = 0; i < pb->nsets; i++) {
      double si = 0, qmax = 0;
      for (size_t k = pb->off[i]; k < pb->off[i + 1]; k++) {
        const double d = gsl_vector_get(f, k) * pb->w[k];
        si += d * d;
        qmax = fmax(qmax, fabs(pb->y[k]));
      }
      all += si;
      r->rms_set[i] = sqrt(si / (double)(pb->off[i + 1] - pb->off[i]));
      r->rms_set_scaled[i] = r->rms_set[i] / qmax;
    }
    r->rms = sqrt(all / (double)n);
    /* issue 21: systematic residuals, each curve in data order (setae_fit_residual_test) */
    setae_fit_resid_stats rs;
    const int sys = setae_fit_residual_test(pb->nsets, pb->off, f->data, &rs);
    r->resid_tested = sys >= 0;
    r->runs_z = rs.runs_z;
    r->lag1_autocorr = rs.lag1;
    r->lag1_z = rs.lag1_z;
    r->misfit = sys == 1 && r->rms >= SETAE_FIT_MISFIT_FLOOR * r->scale;
    for (size_t k = 0; k < n; k++) pb->fit_model[k] = gsl_vector_get(f, k) * pb->w[k] + pb->y[k];
    if (gsl_multifit_nlinear_covar(J, 0.0, cov) != GSL_SUCCESS) st = SETAE_ERR_SOLVER;
  }
  if (st == SETAE_OK) {
    double s2 = ssr / (double)(n - p);
    /* a zero (or not positive) variance: gsl_multifit_nlinear_covar zeroes the rows and
     * columns of the parameters J does not determine; their se is unbounded, not 0, and a
     * correlation with them is 0 (not 0/0) */
    for (size_t i = 0; i < p; i++) {
      double ci = gsl_matrix_get(cov, i, i);
      const int ok_i = ci > 0 && isfinite(ci);
      r->se[i] = ok_i ? r->estimate[i] * sqrt(s2 * ci) : INFINITY;
      if (!ok_i) r->singular[i] = 1;
      for (size_t j = 0; j < p; j++) {
        double cj = gsl_matrix_get(cov, j, j);
        const int ok_j = cj > 0 && isfinite(cj);
        r->corr[i * p + j] = i == j ? 1.0
                             : ok_i && ok_j ? gsl_matrix_get(cov, i, j) / sqrt(ci * cj)
                                            : 0.0;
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

/* the checks of the arguments and the data; SETAE_OK or SETAE_ERR_INVALID (message set) */
static int check_input(size_t nsets, const setae_fit_set sets[], size_t nvary,
                       const char *const keys[], const double start[], setae_fit_weights weights,
                       setae_scene_fit_result *r) {
  if (!sets || !keys || !start || nvary == 0 || nvary > SETAE_SCENE_FIT_MAX || nsets == 0 ||
      nsets > SETAE_FIT_SETS_MAX) {
    snprintf(r->message, sizeof r->message, "invalid arguments (1 to %d keys, 1 to %d curves)",
             SETAE_SCENE_FIT_MAX, SETAE_FIT_SETS_MAX);
    return SETAE_ERR_INVALID;
  }
  size_t n = 0;
  for (size_t i = 0; i < nsets; i++) {
    const setae_curve *c = sets[i].curve;
    char cn[32] = "";
    if (nsets > 1) snprintf(cn, sizeof cn, "curve %zu: ", i + 1);
    if (!sets[i].scene || !c || !c->x || !c->Q || c->n == 0) {
      snprintf(r->message, sizeof r->message, "%sno scene or no data", cn);
      return SETAE_ERR_INVALID;
    }
    double scale = 0;
    for (size_t k = 0; k < c->n; k++) {
      const double x = c->x[k];
      int ok = isfinite(x) && isfinite(c->Q[k]) && (!c->sigma || (c->sigma[k] > 0 &&
                                                                  isfinite(c->sigma[k])));
      if (c->axis == SETAE_CURVE_T) ok = ok && x >= 0 && (k == 0 || x >= c->x[k - 1]); /* = : a jump */
      else ok = ok && (k == 0 || x != c->x[k - 1]);
      if (!ok) {
        snprintf(r->message, sizeof r->message,
                 "%sdata point %zu: %s must be finite%s, Q finite, sigma > 0", cn, k + 1,
                 setae_curve_axis_name(c->axis),
                 c->axis == SETAE_CURVE_T ? ", >= 0 and non-decreasing" : " and change");
        return SETAE_ERR_INVALID;
      }
      scale = fmax(scale, fabs(c->Q[k]));
    }
    /* issue 21: a unit the data's header names must be the scene's ([units]); nothing is
     * converted, so a curve in ms fitted to a scene in s would fit the wrong numbers */
    for (int q = 0; q < 2; q++) {
      const char *du = q ? c->Q_unit : c->x_unit;
      if (!du[0]) continue;
      const char *L = NULL, *F = NULL, *T = NULL;
      int named = setae_scene_units(sets[i].scene, &L, &F, &T);
      const char *col = q ? "Q" : setae_curve_axis_name(c->axis);
      const char *dim = q ? "force" : c->axis == SETAE_CURVE_T ? "time" : "length";
      const char *su = q ? F : c->axis == SETAE_CURVE_T ? T : L;
      if (!named) {
        snprintf(r->message, sizeof r->message,
                 "%sthe data's column %s[%.31s] names a unit and the scene names none: expected "
                 "a [units] section with %s = %.31s in the scene (nothing is converted)", cn, col,
                 du, dim, du);
        return SETAE_ERR_INVALID;
      }
      if (strcmp(du, su)) {
        snprintf(r->message, sizeof r->message,
                 "%sthe data's column %s[%.31s] is not in the scene's %s unit: expected [%s] "
                 "([units] %s = %s; nothing is converted)", cn, col, du, dim, su, dim, su);
        return SETAE_ERR_INVALID;
      }
    }
    if (!(scale > 0)) {
      snprintf(r->message, sizeof r->message, "%sthe data force is zero everywhere", cn);
      return SETAE_ERR_INVALID;
    }
    if (weights == SETAE_FIT_WEIGHTS_SIGMA && !c->sigma) {
      snprintf(r->message, sizeof r->message,
               "%ssigma weights need a 'sigma' column in the data", cn);
      return SETAE_ERR_INVALID;
    }
    n += c->n;
  }
  if (n <= nvary) {
    snprintf(r->message, sizeof r->message, "%zu points for %zu parameters: need more", n, nvary);
    return SETAE_ERR_INVALID;
  }
  for (size_t j = 0; j < nvary; j++) {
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
  /* every key applies to every scene, and the start is a valid scene (rho < 1, ...) whose
   * Q(delta) points the protocol reaches: a bad start is bad input, not a failed run */
  for (size_t i = 0; i < nsets; i++) {
    char err[200], cn[32] = "";
    if (nsets > 1) snprintf(cn, sizeof cn, "curve %zu: ", i + 1);
    for (size_t j = 0; j < nvary; j++) {
      double v;
      if (setae_scene_get_param(sets[i].scene, keys[j], &v, err, sizeof err) != SETAE_OK) {
        snprintf(r->message, sizeof r->message, "%s%s", cn, err);
        return SETAE_ERR_INVALID;
      }
    }
    int st;
    setae_scene *s0 = setae_fit_scene_at(sets[i].scene, nvary, keys, start, &st, err, sizeof err);
    if (st != SETAE_OK) {
      snprintf(r->message, sizeof r->message, "%sstart: %s", cn, err);
      return st;
    }
    const setae_curve *c = sets[i].curve;
    if (c->axis == SETAE_CURVE_DELTA) {
      double *tt = setae_malloc(c->n * sizeof *tt);
      st = tt ? setae_fit_delta_times(s0, c->n, c->x, tt, err, sizeof err) : SETAE_ERR_NOMEM;
      if (st != SETAE_OK)
        snprintf(r->message, sizeof r->message, "%s%s", cn, tt ? err : "out of memory");
      free(tt);
    }
    setae_scene_free(&s0);
    if (st != SETAE_OK) return st;
  }
  return SETAE_OK;
}

/* The degenerate limits (setae/fit.h): flags and a message suffix; 1 if any. */
static int degenerate(setae_scene_fit_result *r, size_t p, const char *const keys[],
                      const double start[], double factor, int *len) {
  int any = 0;
  for (size_t j = 0; j < p; j++) {
    const double q = r->estimate[j] / start[j];
    if (!(q > factor || q < 1.0 / factor)) continue;
    r->degenerate[j] = 1;
    any = 1;
    if (*len > 0 && (size_t)*len < sizeof r->message)
      *len += snprintf(r->message + *len, sizeof r->message - (size_t)*len,
                       "; %s ran off to %.3g (%.3g times its start): a limit of the model "
                       "(such as rho, tau -> 0, the elastic limit) or a start too far off, not "
                       "an answer; start nearer (from this estimate, to accept it)",
                       keys[j], r->estimate[j], q);
  }
  return any;
}

int setae_fit_scenes(size_t nsets, const setae_fit_set sets[], size_t nvary,
                     const char *const keys[], const double start[],
                     const setae_scene_fit_options *opt, setae_scene_fit_result *r) {
  if (!r) return SETAE_ERR_INVALID;
  memset(r, 0, sizeof *r);
  setae_numerics_init();
  setae_scene_fit_options o = {0};
  if (opt) o = *opt;
  setae_fit_weights wk = o.weights;
  if ((unsigned)wk > SETAE_FIT_WEIGHTS_RELATIVE) {
    snprintf(r->message, sizeof r->message, "unknown weights %d", (int)wk);
    return SETAE_ERR_INVALID;
  }
  int st = check_input(nsets, sets, nvary, keys, start, wk, r);
  if (st != SETAE_OK) return st;
  /* a discrete scene: the cost of its runs (one per curve and evaluation) before any run */
  double run_max = 0, run_all = 0;
  int any_discrete = 0;
  for (size_t i = 0; i < nsets && st == SETAE_OK; i++) {
    if (setae_scene_foundation(sets[i].scene) != SETAE_FOUNDATION_DISCRETE) continue;
    any_discrete = 1;
    char m[200];
    double sec = 0;
    setae_scene *s0 = setae_fit_scene_at(sets[i].scene, nvary, keys, start, &st, m, sizeof m);
    if (st == SETAE_OK) st = setae_fit_discrete_seconds(s0, &sec, m, sizeof m);
    setae_scene_free(&s0);
    if (st != SETAE_OK) {
      char cn[32] = "";
      if (nsets > 1) snprintf(cn, sizeof cn, "curve %zu: ", i + 1);
      snprintf(r->message, sizeof r->message, "%s%.280s", cn, m);
      return st;
    }
    run_max = fmax(run_max, sec);
    run_all += sec;
  }
  if (any_discrete) {
    st = setae_fit_check_cost(run_max, run_all, nvary, o.force, r);
    if (st != SETAE_OK) return st;
  }
  for (size_t i = 0; i < nsets && !r->random_strengths; i++)
    r->random_strengths = setae_fit_random_strengths(sets[i].scene, &r->seed);
  if (wk == SETAE_FIT_WEIGHTS_AUTO) {
    wk = SETAE_FIT_WEIGHTS_SIGMA;
    for (size_t i = 0; i < nsets; i++)
      if (!sets[i].curve->sigma) wk = SETAE_FIT_WEIGHTS_SCALE;
  }
  size_t off[SETAE_FIT_SETS_MAX + 1], n = 0, nmax = 0;
  for (size_t i = 0; i < nsets; i++) {
    off[i] = n;
    n += sets[i].curve->n;
    if (sets[i].curve->n > nmax) nmax = sets[i].curve->n;
  }
  off[nsets] = n;
  double *w = setae_malloc(n * sizeof *w), *y = setae_malloc(n * sizeof *y);
  curves_ctx cx = {nsets, nvary, sets, off, keys, opt_or(o.rtol, 1e-10),
                   setae_malloc(nmax * sizeof(double))};
  if (!w || !y || !cx.tbuf) {
    st = SETAE_ERR_NOMEM;
    snprintf(r->message, sizeof r->message, "out of memory");
  } else {
    for (size_t i = 0; i < nsets; i++) {
      const setae_curve *c = sets[i].curve;
      memcpy(y + off[i], c->Q, c->n * sizeof *y);
      setae_fit_curve_weights(c, wk, o.rel_floor, w + off[i]);
    }
    st = setae_fit_core(n, y, w, nsets, off, nvary, keys, start, &o, wk, curves_eval, &cx, r);
  }
  free(w);
  free(y);
  free(cx.tbuf);
  return st;
}

int setae_fit_core(size_t n, const double y[], const double wt[], size_t nsets,
                   const size_t off[], size_t nvary, const char *const keys[],
                   const double start[], const setae_scene_fit_options *opt, setae_fit_weights wk,
                   setae_fit_eval_fn eval, void *ctx, setae_scene_fit_result *r) {
  setae_scene_fit_options o = *opt;
  int st = SETAE_OK;
  scene_problem pb = {.nsets = nsets, .n = n, .p = nvary, .y = y, .w = wt, .eval = eval,
                      .ctx = ctx, .h_rel = opt_or(o.h_rel, 1e-6)};
  memcpy(pb.off, off, (nsets + 1) * sizeof *off);
  pb.cache_f = setae_malloc(n * sizeof *pb.cache_f);
  pb.fit_model = setae_malloc(n * sizeof *pb.fit_model);
  double *start_model = setae_malloc(n * sizeof *start_model);
  if (!pb.cache_f || !pb.fit_model || !start_model) {
    free(pb.cache_f);
    free(pb.fit_model);
    free(start_model);
    snprintf(r->message, sizeof r->message, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  r->runs_z = r->lag1_autocorr = r->lag1_z = NAN;
  for (size_t k = 0; k < n; k++) pb.fit_model[k] = NAN; /* until fit_statistics fills it */
  int have_start = 0;
  for (size_t k = 0; k < n; k++) r->scale = fmax(r->scale, fabs(y[k]));
  r->p = nvary;
  r->n = n;
  r->nsets = nsets;
  r->weights = wk;

  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  par.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace *w =
      FIT_GSL_ALLOC(gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, nvary));
  gsl_vector *x0 = FIT_GSL_ALLOC(gsl_vector_alloc(nvary));
  if (!w || !x0) {
    if (w) gsl_multifit_nlinear_free(w);
    gsl_vector_free(x0);
    free(pb.cache_f);
    free(pb.fit_model);
    free(start_model);
    snprintf(r->message, sizeof r->message, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  for (size_t j = 0; j < nvary; j++) gsl_vector_set(x0, j, log(start[j]));
  gsl_multifit_nlinear_fdf fdf = {
      .f = resid_f, .df = resid_df, .fvv = NULL, .n = n, .p = nvary, .params = &pb};
  int gs = gsl_multifit_nlinear_init(x0, &fdf, w);
  if (gs == GSL_SUCCESS && pb.failed > 0) gs = GSL_EBADFUNC;
  if (gs != GSL_SUCCESS) {
    st = gs == GSL_ENOMEM ? SETAE_ERR_NOMEM : SETAE_ERR_SOLVER;
    snprintf(r->message, sizeof r->message, "the run at the start failed: %s",
             pb.msg[0] ? pb.msg : gsl_strerror(gs));
  } else {
    /* the model at the start (for the sign check): the residuals init evaluated there */
    const gsl_vector *f0 = gsl_multifit_nlinear_residual(w);
    for (size_t k = 0; k < n; k++) start_model[k] = gsl_vector_get(f0, k) * wt[k] + y[k];
    have_start = 1;
    int info = 0;
    size_t max_iter = o.max_iter ? o.max_iter : 100;
    gs = gsl_multifit_nlinear_driver(max_iter, opt_or(o.xtol, 1e-10), opt_or(o.gtol, 1e-12),
                                     o.ftol > 0 ? o.ftol : 0.0, NULL, NULL, &info, w);
    /* gsl_multifit_nlinear_driver returns GSL_EMAXITER with info = GSL_ENOPROG when its first
     * iteration found no step that lowers the cost (16 trial steps rejected): no iteration was
     * taken, whatever the limit */
    const int noprog = gs == GSL_EMAXITER && info == GSL_ENOPROG;
    r->iterations = gsl_multifit_nlinear_niter(w);
    if (noprog && r->iterations > 0) r->iterations--;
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
                       setae_fit_driver_info_name(info), r->iterations);
      else if (noprog)
        len = snprintf(r->message, sizeof r->message,
                       "not converged: no progress from the start point (GSL_ENOPROG: no trial "
                       "step lowered the cost; the start is a minimum, or the cost is flat or "
                       "noisy there)");
      else if (gs == GSL_EMAXITER)
        len = snprintf(r->message, sizeof r->message,
                       "not converged: the limit of %zu iterations was reached (GSL_EMAXITER)",
                       max_iter);
      else
        len = snprintf(r->message, sizeof r->message, "not converged after %zu iterations: %s",
                       r->iterations, gsl_strerror(gs));
      if (len > 0 && (size_t)len < sizeof r->message)
        len += snprintf(r->message + len, sizeof r->message - (size_t)len,
                        "; weighted residual RMS %.3g", r->rms_scaled);
      if (degenerate(r, nvary, keys, start, opt_or(o.edge_factor, 1e3), &len)) {
        r->converged = 0;
      } else {
        if (r->converged && r->misfit) {
          /* the driver converged, but on residuals that are systematic: a misfit */
          char m[sizeof r->message];
          snprintf(m, sizeof m, "%s", r->message);
          snprintf(r->message, sizeof r->message,
                   "misfit: systematic residuals (runs test z = %.3g, threshold %.3g; lag-1 "
                   "autocorrelation %.3g, z = %.3g, threshold %.3g); %.120s",
                   r->runs_z, SETAE_FIT_RUNS_Z_MIN, r->lag1_autocorr, r->lag1_z,
                   SETAE_FIT_LAG1_Z_MAX, m);
          len = (int)strlen(r->message);
        }
        for (size_t j = 0; j < nvary && len > 0 && (size_t)len < sizeof r->message; j++)
          if (r->singular[j])
            len += snprintf(r->message + len, sizeof r->message - (size_t)len,
                            "; %s not identifiable (near-singular Jacobian)", keys[j]);
      }
    }
  }
  r->runs = pb.runs;
  r->failed_runs = pb.failed;
  r->misfit = r->misfit && r->converged;
  if (have_start) setae_fit_sign_check(r, nsets, off, y, start_model, pb.fit_model);
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x0);
  free(pb.cache_f);
  free(pb.fit_model);
  free(start_model);
  return st;
}

/* the cosine of the angle between y and m over [a, b) (NaN for a zero vector) */
static double cosine(const double y[], const double m[], size_t a, size_t b) {
  double dm = 0, mm = 0, yy = 0;
  for (size_t k = a; k < b; k++) {
    dm += y[k] * m[k];
    mm += m[k] * m[k];
    yy += y[k] * y[k];
  }
  return mm > 0 && yy > 0 ? dm / sqrt(mm * yy) : NAN;
}

void setae_fit_sign_check(setae_scene_fit_result *r, size_t nsets, const size_t off[],
                          const double y[], const double start_model[],
                          const double fit_model[]) {
  r->sign_flipped = 0;
  r->sign_cosine = NAN;
  r->sign_message[0] = 0;
  /* a fit that converged with no misfit and follows the data (cosine >= 0.9) is not named,
   * whatever its start */
  const int good = r->converged && !r->misfit;
  for (size_t i = 0; i < nsets; i++) {
    const double c = cosine(y, start_model, off[i], off[i + 1]);
    if (good && cosine(y, fit_model, off[i], off[i + 1]) >= 0.9) continue;
    if (c < SETAE_FIT_FLIP_COSINE && !(r->sign_cosine <= c)) {
      r->sign_flipped = i + 1;
      r->sign_cosine = c;
    }
  }
  if (r->sign_flipped) setae_fit_sign_note(r, nsets, "Q");
}

void setae_fit_sign_note(setae_scene_fit_result *r, size_t nsets, const char *yname) {
  char cn[32] = "";
  if (nsets > 1) snprintf(cn, sizeof cn, "curve %zu's ", r->sign_flipped);
  snprintf(r->sign_message, sizeof r->sign_message,
           "data %.32s looks sign-flipped: %s%.32s is anti-correlated with the model at the "
           "start (cosine %.3f); setae's convention is Q > 0 in compression and Q < 0 in "
           "tension (pull-off): negate the data",
           yname, cn, yname, r->sign_cosine);
}

int setae_fit_scene(const setae_scene *base, size_t n, const double t[], const double Q[],
                    size_t nvary, const char *const keys[], const double start[],
                    const setae_scene_fit_options *opt, setae_scene_fit_result *r) {
  setae_curve c = {SETAE_CURVE_T, n, (double *)t, (double *)Q, NULL, "", ""};
  setae_fit_set set = {base, &c};
  if (!base || !t || !Q) {
    if (r) {
      memset(r, 0, sizeof *r);
      snprintf(r->message, sizeof r->message, "invalid arguments");
    }
    return SETAE_ERR_INVALID;
  }
  setae_scene_fit_options o = {0};
  if (opt) o = *opt;
  if (o.weights == SETAE_FIT_WEIGHTS_AUTO) o.weights = SETAE_FIT_WEIGHTS_SCALE;
  return setae_fit_scenes(1, &set, nvary, keys, start, &o, r);
}
