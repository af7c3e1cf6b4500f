/* model.c: residual, exact edge-history lookup and force of the Winkler-type contact DAE. */
#include "homogenized/model.h"

#include "util/grow.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene_impl.h"
#include "setae/error.h"

#define IX(i) (i)
#define IM(m, i) ((m)->n + (i))
#define IS(m) (2 * (m)->n)
#define ID(m) (2 * (m)->n + 1)
#define IY(m, k) (2 * (m)->n + 2 + (k))

size_t setae_model_neq(const setae_model *m) { return m->iz + m->nmom; }

/* closed-form unloading: X_i, M_i are algebraic after t_m (schapery_cf.c) */
static int cf_moments(const setae_model *m) { return m->cf && m->phase != SETAE_PHASE_LOADING; }
size_t setae_model_id(const setae_model *m) { return ID(m); }

int setae_model_init(setae_model *m, const setae_scene *scene, int flags) {
  memset(m, 0, sizeof *m);
  const setae_material *mat = scene->material;
  const setae_protocol *p = scene->protocol;
  m->n = setae_material_nterms(mat);
  m->g = setae_material_g(mat);
  m->tau = setae_material_tau(mat);
  m->h = setae_material_h(mat);
  m->theta = setae_material_theta(mat);
  m->rho = setae_material_rho(mat);
  m->k_inf = scene->k_inf;
  m->R = scene->R;
  m->law = scene->adhesion;
  m->dl_max = scene->dl_max;
  m->prot = p;
  m->force = setae_protocol_control(p) == SETAE_CONTROL_FORCE;
  m->shr = setae_protocol_is_step_hold_retract(p);
  m->V = setae_protocol_retract_speed(p);
  m->d_hold = NAN;
  m->seg = 0;
  m->seg_force = m->force;
  m->phase = SETAE_PHASE_LOADING;
  m->t_m = setae_protocol_t_unload(p);
  m->pc = scene->p_c / scene->k_inf;
  m->iz = m->force ? 3 * m->n + 2 : 2 * m->n + 1;
  m->nmom = m->law == SETAE_ADHESION_SCHAPERY ? m->n * (m->n + 2) : 0;
  m->A_m = NAN;

  const size_t nk = setae_protocol_nknots(p);
  const double *tk = setae_protocol_knot_times(p), *vk = setae_protocol_knot_values(p);
  size_t nl = 0;
  while (nl < nk && tk[nl] <= m->t_m) nl++;
  m->nk_load = nl;
  m->X_knot = setae_malloc((nl * m->n + 1) * sizeof *m->X_knot);
  m->E = setae_malloc((m->n + 1) * sizeof *m->E);
  m->cwork = setae_malloc((m->n + 3 * m->nmom + 4) * sizeof *m->cwork);
  if (!m->X_knot || !m->E || !m->cwork) {
    setae_model_free(m);
    return SETAE_ERR_NOMEM;
  }
  double vmax = 0, rmax = 0;
  for (size_t k = 0; k < nk; k++) {
    if (fabs(vk[k]) > vmax) vmax = fabs(vk[k]);
    double r = fabs(setae_protocol_rate_on(p, k));
    if (isfinite(r) && r > rmax && !(m->force && m->shr && k + 1 >= nk)) rmax = r;
  }
  if (!(vmax > 0)) vmax = 1.0;
  double T = isfinite(tk[nk - 1]) && tk[nk - 1] > 0 ? tk[nk - 1] : 1.0;
  if (m->force) {
    /* force control: the relaxed depth under the largest force sets the length scale */
    m->Q_scale = vmax;
    m->delta_scale = sqrt(vmax / (M_PI * m->k_inf * m->R));
    m->t_scale = m->shr ? m->delta_scale / m->V : (rmax > 0 ? vmax / rmax : T);
    double q0 = vk[0] > 0 ? vk[0] : 0;
    m->s0 = 2 * m->R * sqrt(q0 * m->rho / (M_PI * m->k_inf * m->R)); /* eq. 32 at 0+ */
    m->s_m = NAN;                                                    /* known at t_m */
  } else {
    m->delta_scale = vmax;
    m->t_scale = rmax > 0 ? vmax / rmax : T;
    m->s0 = 2 * m->R * (vk[0] > 0 ? vk[0] : 0);
    m->s_m = 2 * m->R * setae_protocol_value_on(p, nl ? nl - 1 : 0, m->t_m);
    /* exact X_i at the loading knots (replaced by the integrator's values as they are reached):
     * X_i(0+) = v_0, and on a piece of rate r, X_i(t_k + h) = e^{-h/tau} X_i(t_k) + tau r (1 - e^{-h/tau}) */
    for (size_t i = 0; i < m->n; i++) m->X_knot[i] = vk[0];
    for (size_t k = 1; k < nl; k++) {
      double hh = tk[k] - tk[k - 1], r = setae_protocol_rate_on(p, k - 1);
      for (size_t i = 0; i < m->n; i++)
        m->X_knot[k * m->n + i] = exp(-hh / m->tau[i]) * m->X_knot[(k - 1) * m->n + i] -
                                  m->tau[i] * r * expm1(-hh / m->tau[i]);
    }
  }
  m->cf = !(flags & SETAE_MODEL_INTEGRATED) && setae_model_cf_eligible(m);
  if (m->cf) {
    m->nmom = 0;
    m->cf_a = setae_malloc(8 * m->n * sizeof *m->cf_a);
    m->cf_slow = setae_calloc(m->n, 1);
    m->cf_cache = setae_malloc(SETAE_CF_CACHE * (m->n + 3) * sizeof *m->cf_cache);
    if (!m->cf_a || !m->cf_slow || !m->cf_cache) {
      setae_model_free(m);
      return SETAE_ERR_NOMEM;
    }
  }
  m->s_scale = 2 * m->R * m->delta_scale;
  m->red_Q_scale = m->R * m->delta_scale * m->delta_scale;
  if (!m->force) m->Q_scale = M_PI * m->k_inf * m->red_Q_scale;
  return SETAE_OK;
}

void setae_model_free(setae_model *m) {
  free(m->X_knot);
  free(m->E);
  for (size_t j = 0; j < m->nhist; j++) free(m->hist[j].c);
  free(m->hist);
  for (size_t j = 0; j < m->nuh; j++) free(m->uh[j].c);
  free(m->uh);
  free(m->cwork);
  free(m->cf_a);
  m->cf_a = NULL;
  free(m->cf_slow);
  m->cf_slow = NULL;
  free(m->cf_cache);
  m->cf_cache = NULL;
  free(m->red);
  m->red = NULL;
  m->uh = NULL;
  m->cwork = NULL;
  m->nuh = m->capuh = 0;
  m->X_knot = NULL;
  m->E = NULL;
  m->hist = NULL;
  m->nhist = m->caphist = 0;
}

static int push_step(setae_hist_step **h, size_t *nh, size_t *cap, size_t nv, double t0, double t1,
                     int q, const double *coef) {
  setae_hist_step *grown = setae_grow(*h, cap, *nh, sizeof *grown);
  if (!grown) return SETAE_ERR_NOMEM;
  *h = grown;
  size_t ncoef = (size_t)(q + 1) * nv;
  double *c = setae_malloc(ncoef * sizeof *c);
  if (!c) return SETAE_ERR_NOMEM;
  memcpy(c, coef, ncoef * sizeof *c);
  setae_hist_step *st = &(*h)[(*nh)++];
  st->t0 = t0;
  st->t1 = t1;
  st->q = q;
  st->c = c;
  return SETAE_OK;
}

int setae_model_hist_push(setae_model *m, double t0, double t1, int q, const double *coef) {
  return push_step(&m->hist, &m->nhist, &m->caphist, m->n + 1, t0, t1, q, coef);
}

int setae_model_uhist_push(setae_model *m, double t0, double t1, int q, const double *coef) {
  return push_step(&m->uh, &m->nuh, &m->capuh, 1 + m->nmom, t0, t1, q, coef);
}

/* variable v of an unloading-history step at t */
static double uh_eval(const setae_model *m, const setae_hist_step *st, size_t v, double t) {
  const double x = t - st->t1;
  const size_t nv = 1 + m->nmom;
  double r = 0;
  for (int k = st->q; k >= 0; k--) r = r * x + st->c[(size_t)k * nv + v];
  return r;
}

/* Brent's method (GSL) on [a, b], where f changes sign; tolerances abs and rel as in
 * gsl_root_test_interval. Every GSL status is checked: when f is not finite at an end, the ends
 * do not bracket a root, an iteration fails or 200 iterations do not converge, the result is
 * NaN (and *ok, which may be NULL, is 0), so that the caller's residual reports a recoverable
 * error instead of using a wrong value. */
static double brent_root(double (*f)(double, void *), void *par, double a, double b, double abs,
                         double rel, int *ok) {
  if (ok) *ok = 0;
  if (setae_fault_fire(SETAE_FAULT_GSL) || !(isfinite(a) && isfinite(b) && a < b)) return NAN;
  /* gsl_root_fsolver_set evaluates f at both ends and reports a non-finite value (GSL_EBADFUNC)
   * or ends of one sign (GSL_EINVAL) as a status: GSL's abort handler is off
   * (setae_numerics_init), so the ends need no evaluation of their own here */
  gsl_function F = {f, par};
  gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!sv) return NAN;
  int status = gsl_root_fsolver_set(sv, &F, a, b);
  if (status == GSL_SUCCESS) status = GSL_CONTINUE;
  for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
    if ((status = gsl_root_fsolver_iterate(sv)) != GSL_SUCCESS) break;
    status = gsl_root_test_interval(gsl_root_fsolver_x_lower(sv), gsl_root_fsolver_x_upper(sv),
                                    abs, rel);
  }
  const double r = gsl_root_fsolver_root(sv);
  gsl_root_fsolver_free(sv);
  if (status != GSL_SUCCESS || !isfinite(r)) return NAN;
  if (ok) *ok = 1;
  return r;
}

/* value of history variable v (0: s, 1+i: X_i) of step j at time t (Horner in t - t1) */
static double hist_eval(const setae_model *m, const setae_hist_step *st, size_t v, double t) {
  const double x = t - st->t1;
  double r = 0;
  for (int k = st->q; k >= 0; k--) r = r * x + st->c[(size_t)k * (m->n + 1) + v];
  return r;
}

struct hist_root {
  const setae_model *m;
  const setae_hist_step *st;
  double u;
};

static double hist_root_fn(double t, void *vp) {
  const struct hist_root *q = vp;
  return hist_eval(q->m, q->st, 0, t) - q->u;
}

double setae_model_delta(const setae_model *m, const double y[], double t) {
  if (m->force) return y[ID(m)];
  if (cf_moments(m)) return m->cf_dm + m->cf_r * setae_model_cf_x(m, t);
  return setae_protocol_value_on(m->prot, m->seg, setae_model_abs_t(m, t));
}

double setae_model_rate(const setae_model *m, const double yp[]) {
  if (m->force) return yp[ID(m)];
  return setae_protocol_rate_on(m->prot, m->seg);
}

double setae_model_Qprescribed(const setae_model *m, double t) {
  return setae_protocol_value_on(m->prot, m->seg, setae_model_abs_t(m, t));
}

/* Displacement control: the entry time of the point at depth v = u/(2R) from the knots. */
static double edge_history_knots(setae_model *m, double v, double t) {
  const double *tk = setae_protocol_knot_times(m->prot), *vk = setae_protocol_knot_values(m->prot);
  const size_t n = m->n;
  size_t last = m->nk_load - 1;
  if (v >= vk[last]) {
    /* at (or, by roundoff, above) the maximum depth: the point entered when the maximum was
     * first reached, which is the start of any hold at the maximum */
    size_t j = last;
    while (j > 0 && vk[j - 1] >= vk[last]) j--;
    if (j == last && j > 0 && v > vk[last]) {
      /* the maximum is reached by a ramp that ends at t_m: continue that ramp, so that
       * dp/ds = -Psi(t - t*)/(2R) stays continuous across s_m */
      const double r = setae_protocol_rate_on(m->prot, j - 1);
      const double ts = tk[j] + (v - vk[j]) / r;
      for (size_t i = 0; i < n; i++) {
        double ek = exp(-(t - tk[j - 1]) / m->tau[i]), es = exp(-(t - ts) / m->tau[i]);
        m->E[i] = ek * m->X_knot[(j - 1) * n + i] + m->tau[i] * r * (es - ek);
      }
      return ts;
    }
    for (size_t i = 0; i < n; i++) m->E[i] = exp(-(t - tk[j]) / m->tau[i]) * m->X_knot[j * n + i];
    return tk[j];
  }
  /* the loading piece lo with v_lo < v <= v_{lo+1} (values non-decreasing): binary search */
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

/* Force control: the entry time from the stored step polynomials (s is non-decreasing). */
static double edge_history_steps(setae_model *m, double u, double t) {
  const size_t n = m->n;
  if (m->nhist == 0) {
    for (size_t i = 0; i < n; i++) m->E[i] = exp(-t / m->tau[i]) * u / (2 * m->R);
    return 0.0;
  }
  size_t last = m->nhist - 1;
  const setae_hist_step *st;
  double ts;
  if (u >= hist_eval(m, &m->hist[last], 0, m->hist[last].t1)) {
    /* beyond the deepest point reached (only by a rounding error, or a Newton trial): continue
     * the last step's polynomial forward, so that dp/ds = -Psi(t - t*)/(2R) stays continuous */
    st = &m->hist[last];
    ts = st->t1;
    double hh = st->t1 - st->t0, fa = hist_eval(m, st, 0, st->t1) - u;
    double fb = hist_eval(m, st, 0, st->t1 + hh) - u;
    if (!(isfinite(fa) && isfinite(fb))) {
      ts = NAN;
    } else if (fa < 0 && fb > 0) {
      struct hist_root q = {m, st, u};
      ts = brent_root(hist_root_fn, &q, st->t1, st->t1 + hh, 0, 4e-16, NULL);
    }
  } else {
    /* first step whose end value reaches u: binary search on s(t1_j) */
    size_t lo = 0, hi = last;
    while (lo < hi) {
      size_t mid = lo + (hi - lo) / 2;
      if (hist_eval(m, &m->hist[mid], 0, m->hist[mid].t1) < u)
        lo = mid + 1;
      else
        hi = mid;
    }
    st = &m->hist[lo];
    double a = st->t0, b = st->t1;
    double fa = hist_eval(m, st, 0, a) - u, fb = hist_eval(m, st, 0, b) - u;
    if (!(isfinite(fa) && isfinite(fb)))
      ts = NAN;
    else if (fa >= 0)
      ts = a;
    else if (fb <= 0)
      ts = b;
    else {
      struct hist_root q = {m, st, u};
      ts = brent_root(hist_root_fn, &q, a, b, 0, 4e-16, NULL);
    }
  }
  for (size_t i = 0; i < n; i++)
    m->E[i] = exp(-(t - ts) / m->tau[i]) * hist_eval(m, st, 1 + i, ts);
  return ts;
}

double setae_model_edge_history(setae_model *m, double u, double T) {
  if (m->t_off != 0 && cf_moments(m)) {
    /* on the closed-form unloading: E_i(u, t) = e^{-(t - t_m)/tau_i} E_i(u, t_m) */
    const double ts = setae_model_edge_history_abs(m, u, m->t_m), x = setae_model_cf_x(m, T);
    for (size_t i = 0; i < m->n; i++) m->E[i] *= exp(-x / m->tau[i]);
    return ts;
  }
  return setae_model_edge_history_abs(m, u, setae_model_abs_t(m, T));
}

double setae_model_edge_history_abs(setae_model *m, double u, double t) {
  const double v = u / (2 * m->R);
  if (!isfinite(u) || !isfinite(t) || setae_fault_fire(SETAE_FAULT_HISTORY)) {
    /* a trial value gone bad (or an injected fault): poison, never call GSL */
    for (size_t i = 0; i < m->n; i++) m->E[i] = NAN;
    return NAN;
  }
  if (u <= m->s0 || (!m->force && m->nk_load == 0)) {
    /* inside the instantaneous contact zone: entered at 0+ with w = delta0(0+) - v (eq. 30) */
    for (size_t i = 0; i < m->n; i++) m->E[i] = exp(-t / m->tau[i]) * v;
    return 0.0;
  }
  return m->force ? edge_history_steps(m, u, t) : edge_history_knots(m, v, t);
}

double setae_model_pressure_at(const setae_model *m, const double y[], double t, double v) {
  double p = setae_model_delta(m, y, t) - v / (2 * m->R);
  for (size_t i = 0; i < m->n; i++) p += m->g[i] * (y[IX(i)] - m->E[i]);
  return p;
}

double setae_model_force(const setae_model *m, const double y[], double t) {
  const size_t n = m->n;
  const double s = y[IS(m)];
  double q = s * setae_model_delta(m, y, t) - s * s / (4 * m->R);
  for (size_t i = 0; i < n; i++) q += y[IM(m, i)];
  return M_PI * m->k_inf * q;
}

double setae_model_force_rate(const setae_model *m, const double y[], const double yp[],
                              double t) {
  const size_t n = m->n;
  const double s = y[IS(m)], sp = yp[IS(m)];
  double q = sp * setae_model_delta(m, y, t) + s * setae_model_rate(m, yp) - s * sp / (2 * m->R);
  for (size_t i = 0; i < n; i++) q += yp[IM(m, i)];
  return M_PI * m->k_inf * q;
}


double setae_model_A(const setae_model *m, const double y[], double t) {
  double A = setae_model_delta(m, y, t);
  for (size_t i = 0; i < m->n; i++) A += m->g[i] * y[IX(i)];
  return A;
}

static double *cf_Fwork(setae_model *m) { return m->cf_a + 5 * m->n; }
/* X_i on the unloading ramp: e^{-x/tau} X_i(t_m) + tau r (1 - e^{-x/tau}), x = t - t_m */
/* the same from e = e^{-x/tau_i} (one exp shared with the other closed forms at t) */
static double cf_X_e(const setae_model *m, size_t i, double x, double e) {
  const double z = x / m->tau[i];
  return e * m->X_knot[(m->nk_load - 1) * m->n + i] -
         m->tau[i] * m->cf_r * (z < 0.5 ? expm1(-z) : e - 1);
}


void setae_model_cf_fill(setae_model *m, double t, double y[], double yp[]) {
  if (!cf_moments(m)) return;
  const size_t n = m->n;
  const double s = y[IS(m)], sp = yp ? yp[IS(m)] : 0.0, dp = m->cf_r;
  double *Fs = cf_Fwork(m);
  const double x = setae_model_cf_x(m, t);
  setae_model_cf_F(m, s, Fs);
  if (yp) setae_model_edge_history_abs(m, s, m->t_m); /* E_i(s, t_m); times e below */
  for (size_t i = 0; i < n; i++) {
    const double e = exp(-x / m->tau[i]), X = cf_X_e(m, i, x, e);
    const double Xp = -X / m->tau[i] + dp;
    y[IX(i)] = X;
    y[IM(m, i)] = m->g[i] * (s * X - e * Fs[i]);
    if (yp) {
      yp[IX(i)] = Xp;
      yp[IM(m, i)] = m->g[i] * (sp * (X - e * m->E[i]) + s * Xp + e * Fs[i] / m->tau[i]);
    }
  }
}

/* int_0^x exp(-alpha (x - z) - beta z) dz, stably for any alpha, beta >= 0 */
static double expint2(double x, double alpha, double beta) {
  double lo = alpha < beta ? alpha : beta, d = fabs(alpha - beta);
  if (d * x < 1e-300) return x * exp(-lo * x);
  return exp(-lo * x) * (-expm1(-d * x)) / d;
}

#define PIDX(m, k) ((k) * ((m)->n + 2))        /* P_k within the moments */
#define LIDX(m, k) ((k) * ((m)->n + 2) + 1)    /* L_k */
#define NIDX(m, k, i) ((k) * ((m)->n + 2) + 2 + (i)) /* N_ki */

/* the point v's pressure at time u from the unloading history: Ah(u) + beta - sum c_i e_i(u) */
static double uh_pressure(const setae_model *m, const setae_hist_step *st, double u, double beta,
                          const double *c) {
  double p = uh_eval(m, st, 0, u) + beta;
  for (size_t i = 0; i < m->n; i++) p -= c[i] * exp(-(u - m->t_m) / m->tau[i]);
  return p;
}

struct t0_params {
  const setae_model *m;
  const setae_hist_step *st;
  double beta;
  const double *c;
};
static double t0_fn(double u, void *vp) {
  const struct t0_params *q = vp;
  return uh_pressure(q->m, q->st, u, q->beta, q->c);
}

/* t0(v): when the point's pressure turned tensile (p = 0), by binary search over the stored
 * unloading steps (the pressure of a point decreases on unloading) and Brent inside the step.
 * Returns the step in *stp (NULL: t0 = t_m, before any stored step). */
static double find_t0(const setae_model *m, double beta, const double *c, const setae_hist_step **stp) {
  *stp = NULL;
  if (m->nuh == 0) return m->t_m;
  size_t lo = 0, hi = m->nuh - 1;
  const setae_hist_step *last = &m->uh[hi];
  const double p_last = uh_pressure(m, last, last->t1, beta, c);
  if (!isfinite(p_last) || setae_fault_fire(SETAE_FAULT_HISTORY)) return NAN;
  if (p_last > 0) {
    /* not yet tensile at the last stored time: continue the last polynomial forward */
    *stp = last;
    double a = last->t1, b = last->t1 + 4 * (last->t1 - last->t0);
    const double fb = uh_pressure(m, last, b, beta, c);
    if (!isfinite(fb)) return NAN;
    if (fb > 0) return b;
    lo = hi; /* bracket [a, b] below */
    struct t0_params q = {m, last, beta, c};
    return brent_root(t0_fn, &q, a, b, 0, 4e-16, NULL);
  }
  while (lo < hi) { /* first step whose end pressure is <= 0 */
    size_t mid = lo + (hi - lo) / 2;
    if (uh_pressure(m, &m->uh[mid], m->uh[mid].t1, beta, c) > 0)
      lo = mid + 1;
    else
      hi = mid;
  }
  const setae_hist_step *st = &m->uh[lo];
  *stp = st;
  double fa = uh_pressure(m, st, st->t0, beta, c);
  if (!isfinite(fa)) return NAN;
  if (fa <= 0) return st->t0;
  struct t0_params q = {m, st, beta, c};
  return brent_root(t0_fn, &q, st->t0, st->t1, 0, 4e-16, NULL);
}

double setae_model_schapery_G(setae_model *m, const double y[], double t, double v, int incubation) {
  const size_t n = m->n;
  double *c = m->cwork;
  if (m->cf) return setae_model_schapery_G_cf(m, t, v);
  if (!isfinite(v) || !isfinite(t)) return NAN;
  setae_model_edge_history(m, v, m->t_m);
  for (size_t i = 0; i < n; i++) c[i] = m->g[i] * m->E[i];
  const double beta = m->A_m - v / (2 * m->R);
  const double Ah = setae_model_A(m, y, t) - m->A_m;
  double p = Ah + beta;
  for (size_t i = 0; i < n; i++) p -= c[i] * exp(-(t - m->t_m) / m->tau[i]);
  if (p >= 0) return 0.0; /* still in compression: the criterion does not apply yet */
  double t0 = m->t_m;
  const setae_hist_step *st = NULL;
  if (!incubation) t0 = find_t0(m, beta, c, &st);
  if (t0 > t) t0 = t;
  const double x = t - t0;
  const double *Z = y + m->iz;
  double *ei0 = c + n; /* e_i(t0), once per call */
  for (size_t i = 0; i < n; i++) ei0[i] = exp(-(t0 - m->t_m) / m->tau[i]);
  double G = m->rho * p * p;
  for (size_t k = 0; k < n; k++) {
    const double th = m->theta[k], D = exp(-x / th);
    double dP = Z[PIDX(m, k)], dL = Z[LIDX(m, k)];
    if (st) {
      dP -= D * uh_eval(m, st, 1 + PIDX(m, k), t0);
      dL -= D * uh_eval(m, st, 1 + LIDX(m, k), t0);
    }
    double M2 = dP + 2 * beta * dL + beta * beta * expint2(x, 1 / th, 0);
    for (size_t i = 0; i < n; i++) {
      double dN = Z[NIDX(m, k, i)];
      if (st) dN -= D * uh_eval(m, st, 1 + NIDX(m, k, i), t0);
      M2 += -2 * c[i] * dN - 2 * beta * c[i] * ei0[i] * expint2(x, 1 / th, 1 / m->tau[i]);
      /* the (i,j) and (j,i) products are equal: sum j >= i once */
      M2 += c[i] * c[i] * ei0[i] * ei0[i] * expint2(x, 1 / th, 2 / m->tau[i]);
      for (size_t j = i + 1; j < n; j++)
        M2 += 2 * c[i] * c[j] * ei0[i] * ei0[j] * expint2(x, 1 / th, 1 / m->tau[i] + 1 / m->tau[j]);
    }
    G += m->h[k] / th * M2;
  }
  return G;
}

double setae_model_incubation_fn(setae_model *m, const double y[], double t) {
  switch (m->law) {
  case SETAE_ADHESION_SLP: /* eq. 5: delta0 - a_m^2/(2R) + dl_max, decreasing through 0 */
    return (setae_model_delta(m, y, t) - m->s_m / (2 * m->R) + m->dl_max) / m->delta_scale;
  case SETAE_ADHESION_PC: /* eq. 63: p(a_m,t) + p_c, decreasing through 0 */
    setae_model_edge_history(m, m->s_m, t);
    return (setae_model_pressure_at(m, y, t, m->s_m) + m->pc) / m->pc;
  case SETAE_ADHESION_SCHAPERY: /* eq. 61: G(a_m, t) - p_c^2, decreasing through 0 as written */
    return (m->pc * m->pc - setae_model_schapery_G(m, y, t, m->s_m, 1)) / (m->pc * m->pc);
  default: return 1.0;
  }
}

/* Psi(dt) from the terms. */
static double relax(const setae_model *m, double dt) {
  double psi = 1.0;
  for (size_t i = 0; i < m->n; i++) psi += m->g[i] * exp(-dt / m->tau[i]);
  return psi;
}

/* delta0 of the displacement-controlled retraction after a force hold (Section 4.2.2) */
static double retract_delta(const setae_model *m, double t) { return m->d_hold - m->V * (t - m->t_m); }

/* The algebraic equation for s of the active phase (scaled by s_scale), with delta0 = d; the
 * edge history of s at t must be in m->E for the pc and none laws while receding. */
static double s_row(setae_model *m, double t, const double y[], double d) {
  const double s = y[IS(m)];
  double res;
  switch (m->phase) {
  case SETAE_PHASE_LOADING: res = s - 2 * m->R * d; break;
  case SETAE_PHASE_PINNED: res = s - m->s_m; break;
  case SETAE_PHASE_RECEDING:
    if (m->law == SETAE_ADHESION_SLP)
      res = 2 * m->R * (d + m->dl_max) - s;
    else if (m->law == SETAE_ADHESION_PC)
      res = 2 * m->R * (setae_model_pressure_at(m, y, t, s) + m->pc);
    else if (m->law == SETAE_ADHESION_SCHAPERY)
      res = m->s_scale * (setae_model_schapery_G(m, y, t, s, 0) / (m->pc * m->pc) - 1);
    else
      res = 2 * m->R * setae_model_pressure_at(m, y, t, s);
    break;
  default: res = s; break;
  }
  return res / m->s_scale;
}

int setae_model_residual(setae_model *m, double t, const double y[], const double yp[],
                         double F[]) {
  const size_t n = m->n;
  const double s = y[IS(m)], sp = yp[IS(m)];
  const double d = setae_model_delta(m, y, t), dp = setae_model_rate(m, yp);
  const int cfm = cf_moments(m);
  const int edge = (m->phase == SETAE_PHASE_RECEDING) && !cfm;
  if (m->phase == SETAE_PHASE_RECEDING && !(cfm && m->law == SETAE_ADHESION_SCHAPERY))
    setae_model_edge_history(m, s, t); /* the M_i rows, or p at the edge (pc, none) */
  double sumM = 0, *Fs = cfm ? cf_Fwork(m) : NULL;
  if (cfm) setae_model_cf_F(m, s, Fs);
  for (size_t i = 0; i < n; i++) {
    if (cfm) { /* algebraic: the closed forms on the unloading ramp */
      const double x = setae_model_cf_x(m, t), e = exp(-x / m->tau[i]);
      F[IX(i)] = y[IX(i)] - cf_X_e(m, i, x, e);
      F[IM(m, i)] = y[IM(m, i)] - m->g[i] * (s * y[IX(i)] - e * Fs[i]);
    } else {
      F[IX(i)] = yp[IX(i)] + y[IX(i)] / m->tau[i] - dp;
      F[IM(m, i)] = yp[IM(m, i)] + y[IM(m, i)] / m->tau[i] - m->g[i] * s * dp;
    }
    if (edge) F[IM(m, i)] -= m->g[i] * (y[IX(i)] - m->E[i]) * sp;
    sumM += y[IM(m, i)];
  }
  F[IS(m)] = s_row(m, t, y, d);
  if (m->nmom) {
    /* Schapery moments, running from t_m (zero before) */
    const int on = m->phase != SETAE_PHASE_LOADING;
    const double Ah = on ? setae_model_A(m, y, t) - m->A_m : 0.0;
    const double *Z = y + m->iz, *Zp = yp + m->iz;
    double *FZ = F + m->iz;
    for (size_t k = 0; k < n; k++) {
      const double th = m->theta[k];
      FZ[PIDX(m, k)] = Zp[PIDX(m, k)] + Z[PIDX(m, k)] / th - Ah * Ah;
      FZ[LIDX(m, k)] = Zp[LIDX(m, k)] + Z[LIDX(m, k)] / th - Ah;
      for (size_t i = 0; i < n; i++)
        FZ[NIDX(m, k, i)] = Zp[NIDX(m, k, i)] + Z[NIDX(m, k, i)] / th -
                            (on ? Ah * exp(-(t - m->t_m) / m->tau[i]) : 0.0);
    }
  }
  if (m->force) {
    const double Qr = m->seg_force ? setae_protocol_rate_on(m->prot, m->seg) : 0.0;
    double sumhY = 0;
    for (size_t k = 0; k < n; k++) {
      F[IY(m, k)] = yp[IY(m, k)] + y[IY(m, k)] / m->theta[k] - Qr;
      sumhY += m->h[k] * y[IY(m, k)];
    }
    double rd;
    if (!m->seg_force)
      rd = (d - retract_delta(m, t)) / m->delta_scale;
    else if (m->phase == SETAE_PHASE_LOADING) /* eq. 28: pi k R delta0^2 = int Phi dQ */
      rd = (M_PI * m->k_inf * m->R * d * d - (setae_model_Qprescribed(m, t) - sumhY)) / m->Q_scale;
    else if (!m->clock_sq) /* receding under force control: the force balance (eq. 41) */
      rd = (M_PI * m->k_inf * (s * d - s * s / (4 * m->R) + sumM) - setae_model_Qprescribed(m, t)) /
           m->Q_scale;
    else {
      /* the same balance as sqrt(F) = sqrt(Q) on the way to Q = 0: F ~ c s^2 there, so that
       * d/ds of F - Q vanishes with s (a singular Newton matrix) but that of sqrt(F) does not */
      const double Fq = M_PI * m->k_inf * (s * d - s * (s / (4 * m->R)) + sumM);
      const double Qp = setae_model_Qprescribed(m, t);
      rd = (copysign(sqrt(fabs(Fq)), Fq) - sqrt(Qp > 0 ? Qp : 0)) / sqrt(m->Q_scale);
    }
    F[ID(m)] = rd;
  }
  return 0;
}

int setae_model_jacobian_cf(setae_model *m, double t, double cj, const double y[], const double yp[],
                            const double rr[], double *J, size_t ld) {
  const size_t n = m->n, is = IS(m);
  const double s = y[is], dp = setae_model_rate(m, yp);
  for (size_t c = 0; c < setae_model_neq(m); c++)
    for (size_t r = 0; r < setae_model_neq(m); r++) J[c * ld + r] = 0.0;
  /* only the closed-form formulation calls this: M_i are ODEs on loading (no edge term there)
   * and algebraic from t_m on */
  const int cfm = cf_moments(m);
  if (cfm) setae_model_edge_history(m, s, t);
  for (size_t i = 0; i < n; i++) {
    J[IX(i) * ld + IX(i)] = cfm ? 1.0 : cj + 1 / m->tau[i];
    if (cfm) { /* M_i - g_i (s X_i - e^{-(t-t_m)/tau_i} F_i(s)), dF_i/ds = E_i(s, t_m) */
      J[IM(m, i) * ld + IM(m, i)] = 1.0;
      J[IX(i) * ld + IM(m, i)] = -m->g[i] * s;
      J[is * ld + IM(m, i)] = -m->g[i] * (y[IX(i)] - m->E[i]);
      continue;
    }
    J[IM(m, i) * ld + IM(m, i)] = cj + 1 / m->tau[i];
    J[is * ld + IM(m, i)] = -m->g[i] * dp;
  }
  double jss = 1 / m->s_scale;
  if (m->phase == SETAE_PHASE_RECEDING && m->law == SETAE_ADHESION_SCHAPERY) {
    /* the s row, G(s,t)/p_c^2 - 1, depends on s alone: one difference (rr holds G(s)) */
    const double hs = 1e-7 * (s > 0 ? s : m->s_scale);
    const double G1 = setae_model_schapery_G_cf(m, t, s + hs), G0 = (rr[is] + 1) * m->pc * m->pc;
    jss = (G1 - G0) / (hs * m->pc * m->pc);
  } else if (m->phase == SETAE_PHASE_RECEDING && m->law == SETAE_ADHESION_SLP) {
    jss = -1 / m->s_scale;
  } else if (m->phase == SETAE_PHASE_RECEDING) {
    /* pc, none: 2 R p(s,t)/s_scale (+ const), p = delta0 - s/(2R) + sum g_i (X_i - E_i(s,t)) */
    const double hs = 1e-7 * (s > 0 ? s : m->s_scale);
    double *E1 = m->cwork, sum = 0;
    setae_model_edge_history(m, s + hs, t);
    for (size_t i = 0; i < n; i++) E1[i] = m->E[i];
    setae_model_edge_history(m, s, t);
    for (size_t i = 0; i < n; i++) sum += m->g[i] * (E1[i] - m->E[i]) / hs;
    jss = 2 * m->R * (-1 / (2 * m->R) - sum) / m->s_scale;
    for (size_t i = 0; i < n; i++) J[IX(i) * ld + is] = 2 * m->R * m->g[i] / m->s_scale;
  }
  if (!isfinite(jss)) return 1;
  J[is * ld + is] = jss;
  return 0;
}

struct edge_fn_params {
  setae_model *m;
  double *y;
  double t;
};

/* the receding-edge condition of the active law as a function of s, increasing... decreasing in s:
 * none: p(s,t); pc: p(s,t) + p_c; schapery: 1 - G(s,t)/p_c^2 */
static double edge_fn(double s, void *params) {
  struct edge_fn_params *q = params;
  setae_model *m = q->m;
  q->y[IS(m)] = s;
  if (m->law == SETAE_ADHESION_SCHAPERY)
    return 1 - setae_model_schapery_G(m, q->y, q->t, s, 0) / (m->pc * m->pc);
  setae_model_edge_history(m, s, q->t);
  double p = setae_model_pressure_at(m, q->y, q->t, s);
  return m->law == SETAE_ADHESION_PC ? p + m->pc : p;
}

/* Solves the receding-edge condition for s in [0, s_m] with GSL's Brent solver (p decreases in
 * s, dp/ds = -Psi(t - t*(s))/(2R) < 0; the Schapery functional increases in s). */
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
    y[IS(m)] = 0.0;
    return flo < 0 ? 1 : 0;
  }
  int ok;
  const double root = brent_root(edge_fn, &q, lo, hi, 1e-16 * m->s_scale, 4e-16, &ok);
  y[IS(m)] = root;
  return ok ? 0 : 1;
}

/* Receding under force control: Newton on the two constraints p(s,t) = 0 and the force balance
 * for (s, delta0); Jacobian [[dp/ds, 1], [pi k (d - s/(2R)), pi k s]]. */
static int solve_force_edge(setae_model *m, double t, double y[]) {
  const size_t n = m->n;
  double sumM = 0;
  for (size_t i = 0; i < n; i++) sumM += y[IM(m, i)];
  const double Q = setae_model_Qprescribed(m, t), pk = M_PI * m->k_inf;
  for (int it = 0; it < 30; it++) {
    double s = y[IS(m)], d = y[ID(m)];
    setae_model_edge_history(m, s, t);
    double r1 = setae_model_pressure_at(m, y, t, s);
    double r2 = pk * (s * d - s * s / (4 * m->R) + sumM) - Q;
    /* dp/ds by a difference quotient: -Psi(t - t*)/(2R) inside the history, -1/(2R) past it */
    double hs = 1e-7 * m->s_scale;
    y[IS(m)] = s + hs;
    setae_model_edge_history(m, s + hs, t);
    double a11 = (setae_model_pressure_at(m, y, t, s + hs) - r1) / hs;
    y[IS(m)] = s;
    double a12 = 1, a21 = pk * (d - s / (2 * m->R)), a22 = pk * s;
    double det = a11 * a22 - a12 * a21;
    if (!(fabs(det) > 0)) return 1;
    double ds = (r1 * a22 - a12 * r2) / det, dd = (a11 * r2 - a21 * r1) / det;
    y[IS(m)] = s - ds;
    y[ID(m)] = d - dd;
    if (fabs(ds) <= 1e-15 * m->s_scale && fabs(dd) <= 1e-15 * m->delta_scale) return 0;
  }
  return 1;
}

/* y' of the Schapery moments (zero on loading). */
static void schapery_moment_rates(setae_model *m, double t, const double y[], double yp[]) {
  if (!m->nmom) return;
  const int on = m->phase != SETAE_PHASE_LOADING;
  const double Ah = on ? setae_model_A(m, y, t) - m->A_m : 0.0;
  const double *Z = y + m->iz;
  double *Zp = yp + m->iz;
  for (size_t k = 0; k < m->n; k++) {
    const double th = m->theta[k];
    Zp[PIDX(m, k)] = -Z[PIDX(m, k)] / th + Ah * Ah;
    Zp[LIDX(m, k)] = -Z[LIDX(m, k)] / th + Ah;
    for (size_t i = 0; i < m->n; i++)
      Zp[NIDX(m, k, i)] = -Z[NIDX(m, k, i)] / th + (on ? Ah * exp(-(t - m->t_m) / m->tau[i]) : 0.0);
  }
}

int setae_model_residual_clock(setae_model *m, double T, const double y[], const double yp[],
                               double F[], double *work) {
  if (!m->clock_sq) return setae_model_residual(m, T, y, yp, F);
  /* dy/dt = (dy/dT) / (dt/dT); dt/dT = 2 (u0 - T) > 0 on the integrated part (the tail stops
   * the integration before u0) */
  const size_t neq = setae_model_neq(m);
  const double w2 = setae_model_clock_rate(m, T);
  if (!(w2 > 0)) return 1;
  for (size_t v = 0; v < neq; v++) work[v] = yp[v] / w2;
  if (setae_model_residual(m, T, y, work, F)) return 1;
  for (size_t r = 0; r < neq; r++)
    if (r != IS(m) && r != ID(m)) F[r] *= w2; /* algebraic rows (no y') stay as they are */
  return 0;
}

int setae_model_consistent(setae_model *m, double t, double y[], double yp[]) {
  const size_t n = m->n;
  double d, dp;
  int force_recede = m->force && m->seg_force && m->phase == SETAE_PHASE_RECEDING;
  if (m->force) {
    const double Qr = m->seg_force ? setae_protocol_rate_on(m->prot, m->seg) : 0.0;
    double sumhY = 0, sumhYp = 0;
    for (size_t k = 0; k < n; k++) {
      yp[IY(m, k)] = -y[IY(m, k)] / m->theta[k] + Qr;
      sumhY += m->h[k] * y[IY(m, k)];
      sumhYp += m->h[k] * yp[IY(m, k)];
    }
    if (!m->seg_force) {
      d = retract_delta(m, t);
      dp = -m->V;
    } else if (m->phase == SETAE_PHASE_LOADING) {
      double z = (setae_model_Qprescribed(m, t) - sumhY) / (M_PI * m->k_inf * m->R);
      d = sqrt(z > 0 ? z : 0);
      dp = d > 0 ? (Qr - sumhYp) / (2 * M_PI * m->k_inf * m->R * d) : 0;
    } else {
      if (solve_force_edge(m, t, y)) return 1;
      d = y[ID(m)];
      double sumMt = 0;
      for (size_t i = 0; i < n; i++) sumMt += y[IM(m, i)] / m->tau[i];
      double s = y[IS(m)];
      dp = s > 0 ? m->rho * (Qr / (M_PI * m->k_inf) + sumMt) / s : 0; /* from the force balance */
    }
    y[ID(m)] = d;
    yp[ID(m)] = dp;
  } else {
    d = setae_model_delta(m, y, t);
    dp = setae_protocol_rate_on(m->prot, m->seg);
  }
  double s, sp;
  switch (m->phase) {
  case SETAE_PHASE_LOADING:
    s = 2 * m->R * d;
    sp = 2 * m->R * dp;
    break;
  case SETAE_PHASE_PINNED:
    s = m->s_m;
    sp = 0;
    break;
  case SETAE_PHASE_RECEDING:
    if (m->law == SETAE_ADHESION_SLP) {
      s = 2 * m->R * (d + m->dl_max);
      sp = 2 * m->R * dp;
    } else if (m->law == SETAE_ADHESION_SCHAPERY) {
      /* at the end of incubation s = s_m already satisfies G = p_c^2 (that is the event):
       * solve only when it does not */
      const double g0 = setae_model_schapery_G(m, y, t, y[IS(m)], 0) / (m->pc * m->pc) - 1;
      if (!(fabs(g0) <= 1e-13) && solve_edge(m, t, y)) return 1;
      s = y[IS(m)];
      /* s' = -G_t / G_s by central differences; G depends on t through X, delta0 and the
       * moments, whose rates do not involve s' */
      for (size_t i = 0; i < n; i++) yp[IX(i)] = -y[IX(i)] / m->tau[i] + dp;
      schapery_moment_rates(m, t, y, yp);
      const size_t neq = setae_model_neq(m);
      double *yy = setae_calloc(neq, sizeof *yy);
      if (!yy) return 1;
      const double ht = 1e-6 * m->t_scale, hs = 1e-6 * s;
      double Gp, Gm;
      for (size_t v = 0; v < neq; v++) yy[v] = y[v] + ht * yp[v];
      Gp = setae_model_schapery_G(m, yy, t + ht, s, 0);
      for (size_t v = 0; v < neq; v++) yy[v] = y[v] - ht * yp[v];
      Gm = setae_model_schapery_G(m, yy, t - ht, s, 0);
      const double Gt = (Gp - Gm) / (2 * ht);
      Gp = setae_model_schapery_G(m, y, t, s + hs, 0);
      Gm = setae_model_schapery_G(m, y, t, s - hs, 0);
      const double Gs = (Gp - Gm) / (2 * hs);
      free(yy);
      sp = Gs != 0 ? -Gt / Gs : 0;
    } else {
      if (!force_recede && solve_edge(m, t, y)) return 1;
      s = y[IS(m)];
      double ts = setae_model_edge_history(m, s, t);
      double pt = dp / m->rho; /* dp/dt at fixed s = delta0'/rho - sum p_i / tau_i */
      for (size_t i = 0; i < n; i++) pt -= m->g[i] * (y[IX(i)] - m->E[i]) / m->tau[i];
      sp = 2 * m->R * pt / relax(m, setae_model_abs_t(m, t) - ts);
    }
    break;
  default:
    s = 0;
    sp = 0;
    break;
  }
  y[IS(m)] = s;
  yp[IS(m)] = sp;
  int edge = (m->phase == SETAE_PHASE_RECEDING);
  if (cf_moments(m)) {
    setae_model_cf_fill(m, t, y, yp);
    return 0;
  }
  if (edge) setae_model_edge_history(m, s, t);
  for (size_t i = 0; i < n; i++) {
    yp[IX(i)] = -y[IX(i)] / m->tau[i] + dp;
    yp[IM(m, i)] = -y[IM(m, i)] / m->tau[i] + m->g[i] * s * dp;
    if (edge) yp[IM(m, i)] += m->g[i] * (y[IX(i)] - m->E[i]) * sp;
  }
  schapery_moment_rates(m, t, y, yp);
  if (m->clock_sq) { /* rates on the integrator's clock: dy/dT = (dt/dT) dy/dt */
    const double w2 = setae_model_clock_rate(m, t);
    for (size_t v = 0; v < setae_model_neq(m); v++) yp[v] *= w2;
  }
  return 0;
}
