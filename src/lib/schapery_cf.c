/* schapery_cf.c: Schapery's memory integral in closed form, for a displacement-controlled scene
 * whose unloading is one linear piece (step-hold-retract, or a table that unloads in one ramp).
 *
 * On that piece (x = u - t_m, rate r = delta0' < 0) every internal variable is known exactly,
 *   X_i(u) = e^{-x/tau_i} X_i(t_m) + tau_i r (1 - e^{-x/tau_i}),
 * so the pressure of the point v = r^2 that entered the contact during loading is
 *   p(v,u)/k_inf = b0(v) + r x + sum_i d_i(v) e^{-x/tau_i},
 *   b0 = A(t_m) - v/(2R) - sum_i a_i,   d_i = a_i - g_i E_i(v, t_m),   a_i = g_i (X_i(t_m) - tau_i r),
 * a line plus n exponentials. Its square against the creep-rate kernel
 * sum_k (h_k/theta_k) e^{-(t-u)/theta_k} integrates in closed form over [t0(v), t]:
 *   J_m(alpha, lambda; X) = int_0^X e^{-alpha (X - z)} e^{-lambda z} z^m dz,   m = 0, 1, 2,
 * for the line (lambda = 0), the line times one exponential (lambda_i) and the products of two
 * exponentials (lambda_i + lambda_j): n (n + 1)/2 + 2n + 1 terms per creep term, O(n^3) in all
 * but without any state, history lookup or stored step. t0(v), where the point turns tensile,
 * is the root of the closed-form p (safeguarded Newton); G depends on it only at third order. */
#include <math.h>
#include <stdlib.h>

#include "model.h"
#include "setae/error.h"

/* work arrays after a_i: d, D, e^{-X/tau}, e^{-X/theta} */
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
  double sum = 0;
  size_t keep = n; /* terms are sorted by tau descending: merge from the end */
  while (keep > 1) {
    const size_t i = keep - 1;
    const double ta = m->tau[i];
    double em = 0;
    for (size_t k = 0; k < m->nk_load; k++)
      em = fmax(em, exp(-(m->t_m - tk[k]) / ta) * fabs(m->X_knot[k * n + i]));
    const double b = m->g[i] * (fabs(y[i]) + ta * fabs(m->cf_r) + em + ta * rl) / m->delta_scale;
    if (sum + b > m->merge_tol) break;
    sum += b;
    keep--;
  }
  if (keep == n) return SETAE_OK;
  setae_material *red = NULL;
  int st = setae_material_create_prony(keep, m->g, m->tau, &red);
  if (st) return st;
  if (setae_material_nterms(red) != keep) {
    setae_material_free(&red);
    return SETAE_OK; /* a term was dropped or merged by the material itself: keep them all */
  }
  m->red = malloc(3 * n * sizeof *m->red);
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
  m->rho_full = m->rho;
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
  m->cf_Sa = 0;
  for (size_t i = 0; i < n; i++) {
    m->cf_a[i] = m->g[i] * (y[i] - m->tau[i] * m->cf_r);
    m->cf_Sa += m->cf_a[i];
  }
  return SETAE_OK;
}

/* I_m(c) = int_0^1 e^{-c (1 - s)} s^m ds = m! sum_j (-c)^j / (j + m + 1)!, for |c| < 2 */
static double I_series(int mm, double c) {
  double term = 1.0 / (mm + 1), sum = term;
  for (int j = 0; j < 40; j++) {
    term *= -c / (j + mm + 2);
    sum += term;
    if (fabs(term) < 1e-17 * fabs(sum)) break;
  }
  return sum;
}

/* J_0..J_{mmax}(alpha, lambda; X) into J[], given el = e^{-lambda X} and ea = e^{-alpha X} */
static void Jm(int mmax, double alpha, double lambda, double X, double el, double ea, double *J) {
  const double d = alpha - lambda, c = d * X;
  if (fabs(c) < 2) {
    double Xp = X * el;
    for (int mm = 0; mm <= mmax; mm++) {
      J[mm] = Xp * I_series(mm, c);
      Xp *= X;
    }
    return;
  }
  J[0] = (el - ea) / d;
  if (mmax >= 1) J[1] = (X * el - J[0]) / d;
  if (mmax >= 2) J[2] = (X * X * el - 2 * J[1]) / d;
}

/* b0 and d_i of the point v; returns the pressure at t_m */
static double cf_coeffs(setae_model *m, double v, double *b0, double *d) {
  setae_model_edge_history(m, v, m->t_m);
  double p0 = 0;
  *b0 = m->A_m - v / (2 * m->R) - m->cf_Sa;
  p0 = *b0;
  for (size_t i = 0; i < m->n; i++) {
    d[i] = m->cf_a[i] - m->g[i] * m->E[i];
    p0 += d[i];
  }
  return p0;
}

static double cf_p(const setae_model *m, double b0, const double *d, double x, double *dpdx) {
  double p = b0 + m->cf_r * x, dp = m->cf_r;
  for (size_t i = 0; i < m->n; i++) {
    double e = d[i] * exp(-x / m->tau[i]);
    p += e;
    dp -= e / m->tau[i];
  }
  if (dpdx) *dpdx = dp;
  return p;
}

double setae_model_schapery_G_cf(setae_model *m, double t, double v) {
  const size_t n = m->n;
  if (!isfinite(v) || !isfinite(t)) return NAN;
  double *d = CF(m, 1), *D = CF(m, 2), *eX = CF(m, 3);
  double *eK = CF(m, 4);
  double b0;
  const double p0 = cf_coeffs(m, v, &b0, d);
  const double x1 = t - m->t_m;
  if (!(x1 > 0)) return 0.0;
  const double p1 = cf_p(m, b0, d, x1, NULL);
  if (p1 >= 0) return 0.0; /* still in compression */
  /* x0: p(x0) = 0 on [0, x1], p decreasing; safeguarded Newton */
  double x0 = 0;
  if (p0 > 0) {
    double lo = 0, hi = x1, flo = p0, fhi = p1;
    double x = lo + (hi - lo) * flo / (flo - fhi);
    for (int it = 0; it < 100; it++) {
      double dp, f = cf_p(m, b0, d, x, &dp);
      if (f > 0) {
        lo = x;
        flo = f;
      } else {
        hi = x;
        fhi = f;
      }
      double xn = dp < 0 ? x - f / dp : 0.5 * (lo + hi);
      if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
      double step = fabs(xn - x);
      x = xn;
      if (step <= 1e-13 * x1 || hi - lo <= 1e-13 * x1) break;
    }
    (void)flo;
    (void)fhi;
    x0 = x;
  }
  const double X = x1 - x0, r = m->cf_r;
  const double B = b0 + r * x0;
  for (size_t i = 0; i < n; i++) {
    D[i] = d[i] * exp(-x0 / m->tau[i]);
    eX[i] = exp(-X / m->tau[i]);
  }
  for (size_t k = 0; k < n; k++) eK[k] = exp(-X / m->theta[k]);
  double G = m->rho * p1 * p1;
  double J[3];
  for (size_t k = 0; k < n; k++) {
    if (m->h[k] == 0) continue; /* a merged term */
    const double al = 1 / m->theta[k], ea = eK[k];
    Jm(2, al, 0.0, X, 1.0, ea, J);
    double S = B * B * J[0] + 2 * B * r * J[1] + r * r * J[2];
    for (size_t i = 0; i < n; i++) {
      if (D[i] == 0) continue;
      const double li = 1 / m->tau[i];
      Jm(1, al, li, X, eX[i], ea, J);
      S += 2 * D[i] * (B * J[0] + r * J[1]);
      Jm(0, al, 2 * li, X, eX[i] * eX[i], ea, J);
      S += D[i] * D[i] * J[0];
      for (size_t j = i + 1; j < n; j++) {
        if (D[j] == 0) continue;
        const double lam = li + 1 / m->tau[j], el = eX[i] * eX[j], dd = al - lam;
        double J0;
        if (fabs(dd * X) < 2)
          J0 = X * el * I_series(0, dd * X);
        else
          J0 = (el - ea) / dd;
        S += 2 * D[i] * D[j] * J0;
      }
    }
    G += m->h[k] / m->theta[k] * S;
  }
  return G;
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
  for (size_t i = 0; i < n; i++) F[i] = R2 * exp(-m->t_m / m->tau[i]) * 0.5 * vz * vz;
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
