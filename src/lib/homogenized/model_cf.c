/* model_cf.c: the closed-form unloading stage of the contact model, for a displacement-controlled
 * scene whose unloading is one linear piece (step-hold-retract, or a table that unloads in one
 * ramp): when it applies, the fast-term merge, the coefficients at t_m, each point's pressure
 * coefficients from the loading history, Schapery's functional through schapery_cf.c, and the
 * memory part F_i of the force moments. See schapery_cf.c for the closed forms. */
#include <math.h>
#include <stdlib.h>

#include "homogenized/model.h"
#include "homogenized/schapery_cf.h"
#include "setae/error.h"
#include "util/fault.h"

/* work arrays after a_i: d, D, e^{-X/tau}, e^{-X/theta}, F_i (model.c), e^{-t_m/tau}, 1/tau */
#define CF(m, j) ((m)->cf_a + (size_t)(j) * (m)->n)

int setae_model_cf_eligible(const setae_model *m) {
  if (m->force || m->n == 0) return 0;
  const size_t nk = setae_protocol_nknots(m->prot);
  if (m->nk_load < 1 || !(m->t_m > 0)) return 0;
  /* one unloading piece: the tail of step-hold-retract, or the last piece of a table */
  if (m->shr) return m->nk_load == nk;
  return m->nk_load + 1 == nk;
}

/* Fast terms whose whole contribution to the pressure on unloading is below the budget are
 * merged into the relaxed modulus (dropped: their weight is already relaxed). For t >= t_m term i
 * adds g_i (X_i(t) - E_i(v,t)) to p/k_inf, with X_i(t) = e^{-x/tau} X_i(t_m) + tau r (1 - e^{-x/tau})
 * and E_i(v,t) = e^{-x/tau} E_i(v,t_m), so at every point and every time after t_m
 *   |dp_i| / k_inf <= g_i [ |X_i(t_m)| + tau_i |r| + max_k e^{-(t_m - t_k)/tau_i} |X_i(t_k)|
 *                          + tau_i max |r_load| ]  =: g_i b_i,
 * the last two bounding E_i(v, t_m) over the loading pieces (knots t_k). Terms are taken from the
 * fastest while sum g_i b_i <= merge_tol * delta_scale; the creep spectrum of the remaining terms
 * (exact interconversion) then serves Schapery's functional. */
static int cf_merge(setae_model *m, const double y[]) {
  const size_t n = m->n;
  m->n_merged = 0;
  m->merge_bound = 0;
  if (!(m->merge_tol > 0) || n < 2) return SETAE_OK;
  const double *tk = setae_protocol_knot_times(m->prot);
  double rl = 0;
  for (size_t k = 0; k + 1 < m->nk_load; k++) rl = fmax(rl, fabs(setae_protocol_rate_on(m->prot, k)));
  double *b = setae_malloc(n * sizeof *b);
  if (!b) return SETAE_ERR_NOMEM;
  for (size_t i = 0; i < n; i++) {
    const double ta = m->tau[i];
    double em = 0;
    for (size_t k = 0; k < m->nk_load; k++)
      em = fmax(em, exp(-(m->t_m - tk[k]) / ta) * fabs(m->X_knot[k * n + i]));
    b[i] = m->g[i] * (fabs(y[i]) + ta * fabs(m->cf_r) + em + ta * rl) / m->delta_scale;
  }
  setae_material *red = NULL, *full = NULL;
  size_t merged = 0;
  double sum = 0;
  int st = setae_material_create_prony(n, m->g, m->tau, &full);
  if (!st) st = setae_material_merge_fast(full, b, m->merge_tol, 1, &red, &merged, &sum);
  setae_material_free(&full);
  free(b);
  if (st) return st;
  if (!red) return SETAE_OK;
  const size_t keep = n - merged;
  m->red = setae_malloc(3 * n * sizeof *m->red);
  if (!m->red) {
    setae_material_free(&red);
    return SETAE_ERR_NOMEM;
  }
  double *g = m->red, *h = m->red + n, *th = m->red + 2 * n;
  for (size_t i = 0; i < n; i++) {
    g[i] = i < keep ? setae_material_g(red)[i] : 0.0;
    h[i] = i < keep ? setae_material_h(red)[i] : 0.0; /* no creep term: skipped */
    th[i] = i < keep ? setae_material_theta(red)[i] : 1.0;
  }
  m->rho = setae_material_rho(red);
  m->g = g;
  m->h = h;
  m->theta = th;
  setae_material_free(&red);
  m->n_merged = n - keep;
  m->merge_bound = sum;
  return SETAE_OK;
}

int setae_model_cf_begin(setae_model *m, const double y[]) {
  const size_t n = m->n;
  if (!m->cf_a) return SETAE_ERR_INVALID;
  m->cf_r = setae_protocol_rate_on(m->prot, m->nk_load - 1);
  int st = cf_merge(m, y);
  if (st) return st;
  m->A_m = setae_model_A(m, y, m->t_m); /* with the terms that remain */
  m->cf_dm = setae_model_delta(m, y, m->t_m);
  for (size_t k = 0; k < SETAE_CF_CACHE; k++) m->cf_cache[k * (n + 3)] = NAN; /* empty */
  m->cf_x0_hint = NAN;
  for (size_t i = 0; i < n; i++) {
    m->cf_a[i] = m->g[i] * (y[i] - m->tau[i] * m->cf_r);
    CF(m, 6)[i] = exp(-m->t_m / m->tau[i]); /* for F_i */
    CF(m, 7)[i] = 1 / m->tau[i];
  }
  return SETAE_OK;
}

/* d_i of the point v and its pressure at t_m, p0 = delta_m - v/(2R) + sum g_i (X_i(t_m) - E_i) */
static double cf_coeffs(setae_model *m, double v, double *d) {
  setae_model_edge_history_abs(m, v, m->t_m);
  const double *Xm = m->X_knot + (m->nk_load - 1) * m->n;
  double p0 = m->cf_dm - v / (2 * m->R);
  for (size_t i = 0; i < m->n; i++) {
    d[i] = m->cf_a[i] - m->g[i] * m->E[i];
    p0 += m->g[i] * (Xm[i] - m->E[i]);
  }
  return p0;
}

double setae_model_schapery_G_cf(setae_model *m, double t, double v) {
  return setae_model_schapery_G_cf_dt(m, t, v, NULL);
}

double setae_model_schapery_G_cf_dt(setae_model *m, double t, double v, double *dGdt) {
  if (dGdt) *dGdt = NAN;
  if (!isfinite(v) || !isfinite(t)) return NAN;
  const setae_cf_memory c = {m->n, m->tau, CF(m, 7), m->h, m->theta, m->rho, m->cf_r,
                             CF(m, 2), CF(m, 3), CF(m, 4), m->cf_slow};
  if (m->cf_cache_on) {
    const size_t w = m->n + 3;
    double *slot = NULL;
    for (size_t k = 0; k < SETAE_CF_CACHE && !slot; k++)
      if (m->cf_cache[k * w] == v) slot = m->cf_cache + k * w;
    if (!slot) {
      size_t k = v == 0 ? 0 : (v == m->s_m ? 1 : 2 + m->cf_cache_next++ % (SETAE_CF_CACHE - 2));
      slot = m->cf_cache + k * w;
      slot[0] = v;
      slot[1] = cf_coeffs(m, v, slot + 3);
      slot[2] = NAN;
    }
    const double G = setae_cf_schapery_G_dx(&c, slot[1], slot + 3, setae_model_cf_x(m, t),
                                            slot + 2, m->cf_x0_hint, dGdt);
    if (slot[2] > 0) m->cf_x0_hint = slot[2]; /* the next point's start */
    return G;
  }
  double *d = CF(m, 1);
  const double p0 = cf_coeffs(m, v, d);
  return setae_cf_schapery_G_dx(&c, p0, d, setae_model_cf_x(m, t), NULL, NAN, dGdt);
}

/* F_i(u) = int_0^u E_i(w, t_m) dw (w = r^2): the memory part of the force moment of term i over
 * the disc of area pi u, in closed form over the loading pieces (each point's entry time is
 * linear in its depth v = w/(2R) on a ramp). Then, on unloading (no point re-enters),
 *   M_i(t) = g_i [ s X_i(t) - e^{-(t - t_m)/tau_i} F_i(s) ]. */
void setae_model_cf_F(const setae_model *m, double u, double *F) {
  const double *tk = setae_protocol_knot_times(m->prot), *vk = setae_protocol_knot_values(m->prot);
  const size_t n = m->n, last = m->nk_load - 1;
  const double R2 = 2 * m->R, v = u / R2, v0 = vk[0] > 0 ? vk[0] : 0;
  const double vz = v < v0 ? v : v0; /* the instantaneous zone, entered at 0+ with w = v0 - depth */
  const double *etm = CF(m, 6); /* e^{-t_m/tau_i} */
  for (size_t i = 0; i < n; i++) F[i] = R2 * etm[i] * 0.5 * vz * vz;
  for (size_t k = 0; k < last && vk[k] < v; k++) {
    const double r = setae_protocol_rate_on(m->prot, k);
    if (!(r > 0)) continue;
    const double ve = v < vk[k + 1] ? v : vk[k + 1], w = ve - vk[k];
    const double ts = tk[k] + w / r;
    for (size_t i = 0; i < n; i++) {
      const double ta = m->tau[i], ek = exp(-(m->t_m - tk[k]) / ta), es = exp(-(m->t_m - ts) / ta);
      F[i] += R2 * (ek * m->X_knot[k * n + i] * w + ta * r * (r * ta * (es - ek) - ek * w));
    }
  }
  /* past the deepest loading point (a rounding error, or a Newton trial above s_m): the points
   * there entered at t_m itself with E = X_i(t_m) */
  if (v > vk[last])
    for (size_t i = 0; i < n; i++) F[i] += R2 * m->X_knot[last * n + i] * (v - vk[last]);
}
