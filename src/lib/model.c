/* model.c: residual, exact edge-history lookup and force of the Winkler-type contact DAE. */
#include "model.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>

#include "scene_impl.h"
#include "setae/error.h"

size_t setae_model_neq(const setae_model *m) { return 2 * m->n + 1; }

int setae_model_init(setae_model *m, const setae_scene *scene) {
  const setae_material *mat = scene->material;
  const setae_protocol *p = scene->protocol;
  m->n = setae_material_nterms(mat);
  m->g = setae_material_g(mat);
  m->tau = setae_material_tau(mat);
  m->rho = setae_material_rho(mat);
  m->k_inf = scene->k_inf;
  m->R = scene->R;
  m->law = scene->adhesion;
  m->dl_max = scene->dl_max;
  m->prot = p;
  m->seg = 0;
  m->phase = SETAE_PHASE_LOADING;
  m->t_m = setae_protocol_t_unload(p);

  const size_t nk = setae_protocol_nknots(p);
  const double *tk = setae_protocol_knot_times(p), *vk = setae_protocol_knot_values(p);
  size_t nl = 0;
  while (nl < nk && tk[nl] <= m->t_m) nl++;
  m->nk_load = nl;
  m->X_knot = malloc((nl * m->n + 1) * sizeof *m->X_knot);
  m->E = malloc((m->n + 1) * sizeof *m->E);
  if (!m->X_knot || !m->E) {
    setae_model_free(m);
    return SETAE_ERR_NOMEM;
  }
  /* Exact X_i at the loading knots: X_i(0+) = v_0 (the jump), and on a linear piece of rate r,
   * X_i(t_k + h) = exp(-h/tau) X_i(t_k) + tau r (1 - exp(-h/tau)). */
  for (size_t i = 0; i < m->n; i++) m->X_knot[i] = vk[0];
  for (size_t k = 1; k < nl; k++) {
    double h = tk[k] - tk[k - 1], r = setae_protocol_rate_on(p, k - 1);
    for (size_t i = 0; i < m->n; i++) {
      double e = exp(-h / m->tau[i]);
      m->X_knot[k * m->n + i] = e * m->X_knot[(k - 1) * m->n + i] - m->tau[i] * r * expm1(-h / m->tau[i]);
    }
  }
  double vmax = 0, rmax = 0;
  for (size_t k = 0; k < nk; k++) {
    if (fabs(vk[k]) > vmax) vmax = fabs(vk[k]);
    double r = fabs(setae_protocol_rate_on(p, k));
    if (isfinite(r) && r > rmax) rmax = r;
  }
  if (!(vmax > 0)) vmax = 1.0;
  m->delta_scale = vmax;
  m->s_scale = 2 * m->R * vmax;
  m->red_Q_scale = m->R * vmax * vmax;
  m->t_scale = rmax > 0 ? vmax / rmax : (isfinite(tk[nk - 1]) && tk[nk - 1] > 0 ? tk[nk - 1] : 1.0);
  m->s_m = 2 * m->R * setae_protocol_value_on(p, nl ? nl - 1 : 0, m->t_m);
  return SETAE_OK;
}

void setae_model_free(setae_model *m) {
  free(m->X_knot);
  free(m->E);
  m->X_knot = NULL;
  m->E = NULL;
}

double setae_model_delta(const setae_model *m, double t) {
  return setae_protocol_value_on(m->prot, m->seg, t);
}

double setae_model_rate(const setae_model *m) { return setae_protocol_rate_on(m->prot, m->seg); }

double setae_model_edge_history(setae_model *m, double s, double t) {
  const double *tk = setae_protocol_knot_times(m->prot), *vk = setae_protocol_knot_values(m->prot);
  const double v = s / (2 * m->R);
  const size_t n = m->n;
  if (m->nk_load == 0 || v <= vk[0]) {
    /* inside the instantaneous contact zone: entered at 0+ with w = v_0 - v (eq. 30, 42) */
    for (size_t i = 0; i < n; i++) m->E[i] = exp(-t / m->tau[i]) * v;
    return 0.0;
  }
  /* the loading piece k with v_k < v <= v_{k+1} (values non-decreasing): binary search */
  size_t last = m->nk_load - 1;
  if (v >= vk[last]) {
    /* at (or, by roundoff, above) the maximum depth: the point entered when the maximum was
     * first reached, which is the start of any hold at the maximum */
    size_t j = last;
    while (j > 0 && vk[j - 1] >= vk[last]) j--;
    for (size_t i = 0; i < n; i++) m->E[i] = exp(-(t - tk[j]) / m->tau[i]) * m->X_knot[j * n + i];
    return tk[j];
  }
  size_t lo = 0, hi = last;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (vk[mid] < v)
      lo = mid;
    else
      hi = mid;
  }
  const double r = setae_protocol_rate_on(m->prot, lo);
  const double ts = tk[lo] + (v - vk[lo]) / r;
  for (size_t i = 0; i < n; i++) {
    double ek = exp(-(t - tk[lo]) / m->tau[i]), es = exp(-(t - ts) / m->tau[i]);
    m->E[i] = ek * m->X_knot[lo * n + i] + m->tau[i] * r * (es - ek);
  }
  return ts;
}

double setae_model_edge_pressure(const setae_model *m, const double y[], double t) {
  const size_t n = m->n;
  double p = setae_model_delta(m, t) - y[2 * n] / (2 * m->R);
  for (size_t i = 0; i < n; i++) p += m->g[i] * (y[i] - m->E[i]);
  return p;
}

double setae_model_force(const setae_model *m, const double y[], double t) {
  const size_t n = m->n;
  const double s = y[2 * n];
  double q = s * setae_model_delta(m, t) - s * s / (4 * m->R);
  for (size_t i = 0; i < n; i++) q += y[n + i];
  return M_PI * m->k_inf * q;
}

double setae_model_force_rate(const setae_model *m, const double y[], const double yp[],
                              double t) {
  const size_t n = m->n;
  const double s = y[2 * n], sp = yp[2 * n];
  double q = sp * setae_model_delta(m, t) + s * setae_model_rate(m) - s * sp / (2 * m->R);
  for (size_t i = 0; i < n; i++) q += yp[n + i];
  return M_PI * m->k_inf * q;
}

/* Psi(t - t*) from the terms. */
static double relax(const setae_model *m, double dt) {
  double psi = 1.0;
  for (size_t i = 0; i < m->n; i++) psi += m->g[i] * exp(-dt / m->tau[i]);
  return psi;
}

int setae_model_residual(setae_model *m, double t, const double y[], const double yp[],
                         double F[]) {
  const size_t n = m->n;
  const double r = setae_model_rate(m), s = y[2 * n], sp = yp[2 * n];
  const double d = setae_model_delta(m, t);
  int edge = (m->phase == SETAE_PHASE_RECEDING);
  if (edge) setae_model_edge_history(m, s, t);
  for (size_t i = 0; i < n; i++) {
    F[i] = yp[i] + y[i] / m->tau[i] - r;
    F[n + i] = yp[n + i] + y[n + i] / m->tau[i] - m->g[i] * s * r;
    if (edge) F[n + i] -= m->g[i] * (y[i] - m->E[i]) * sp;
  }
  double res;
  switch (m->phase) {
  case SETAE_PHASE_LOADING: res = s - 2 * m->R * d; break;
  case SETAE_PHASE_PINNED: res = s - m->s_m; break;
  case SETAE_PHASE_RECEDING:
    if (m->law == SETAE_ADHESION_SLP)
      res = 2 * m->R * (d + m->dl_max) - s;
    else
      res = 2 * m->R * setae_model_edge_pressure(m, y, t);
    break;
  default: res = s; break;
  }
  F[2 * n] = res / m->s_scale;
  return 0;
}

struct edge_fn_params {
  setae_model *m;
  double *y;
  double t;
};

static double edge_fn(double s, void *params) {
  struct edge_fn_params *q = params;
  q->y[2 * q->m->n] = s;
  setae_model_edge_history(q->m, s, q->t);
  return setae_model_edge_pressure(q->m, q->y, q->t);
}

/* Solves p(s,t) = 0 for s in [0, s_m] with GSL's Brent solver (p decreases in s, dp/ds =
 * -Psi(t - t*(s))/(2R) < 0, so the root is unique). */
static int solve_edge(setae_model *m, double t, double y[]) {
  struct edge_fn_params q = {m, y, t};
  double lo = 0.0, hi = m->s_m;
  double flo = edge_fn(lo, &q), fhi = edge_fn(hi, &q);
  /* right after t_m the root may lie a rounding error above s_m: widen the bracket there */
  for (double ex = 1e-12; fhi > 0 && ex < 1e-3; ex *= 10) {
    hi = m->s_m * (1 + ex);
    fhi = edge_fn(hi, &q);
  }
  if (fhi > 0) return 1;
  if (flo <= 0) {
    y[2 * m->n] = 0.0;
    return flo < 0 ? 1 : 0;
  }
  gsl_function fn = {edge_fn, &q};
  gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!sv) return 1;
  gsl_root_fsolver_set(sv, &fn, lo, hi);
  int status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
    gsl_root_fsolver_iterate(sv);
    lo = gsl_root_fsolver_x_lower(sv);
    hi = gsl_root_fsolver_x_upper(sv);
    status = gsl_root_test_interval(lo, hi, 1e-16 * m->s_scale, 4e-16);
  }
  y[2 * m->n] = gsl_root_fsolver_root(sv);
  gsl_root_fsolver_free(sv);
  return status == GSL_SUCCESS ? 0 : 1;
}

int setae_model_consistent(setae_model *m, double t, double y[], double yp[]) {
  const size_t n = m->n;
  const double r = setae_model_rate(m), d = setae_model_delta(m, t);
  double s, sp;
  switch (m->phase) {
  case SETAE_PHASE_LOADING:
    s = 2 * m->R * d;
    sp = 2 * m->R * r;
    break;
  case SETAE_PHASE_PINNED:
    s = m->s_m;
    sp = 0;
    break;
  case SETAE_PHASE_RECEDING:
    if (m->law == SETAE_ADHESION_SLP) {
      s = 2 * m->R * (d + m->dl_max);
      sp = 2 * m->R * r;
    } else {
      if (solve_edge(m, t, y)) return 1;
      s = y[2 * n];
      double ts = setae_model_edge_history(m, s, t);
      double pt = r / m->rho; /* dp/dt at fixed s = r/rho - sum p_i / tau_i */
      for (size_t i = 0; i < n; i++) pt -= m->g[i] * (y[i] - m->E[i]) / m->tau[i];
      sp = 2 * m->R * pt / relax(m, t - ts);
    }
    break;
  default:
    s = 0;
    sp = 0;
    break;
  }
  y[2 * n] = s;
  yp[2 * n] = sp;
  int edge = (m->phase == SETAE_PHASE_RECEDING);
  if (edge) setae_model_edge_history(m, s, t);
  for (size_t i = 0; i < n; i++) {
    yp[i] = -y[i] / m->tau[i] + r;
    yp[n + i] = -y[n + i] / m->tau[i] + m->g[i] * s * r;
    if (edge) yp[n + i] += m->g[i] * (y[i] - m->E[i]) * sp;
  }
  return 0;
}
