/* material.c: Prony-series materials and their exact relaxation-to-creep interconversion. */
#include "setae/material.h"
#include "setae/error.h"
#include "setae/scene.h" /* the scale range SETAE_SCALE_MIN, SETAE_SCALE_MAX */
#include "util/fault.h"
#include "util/numerics.h"
#include "util/scale.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

struct setae_material {
  size_t n;      /* number of terms (relaxation = retardation) */
  double rho;    /* 1/(1 + sum g) */
  double *block; /* one allocation of 4n doubles, NULL when n == 0 */
  double *g, *tau, *h, *theta;
};

/* ---------------------------------------------------------------------------------------------
 * Retardation times.
 *
 * With s = -lambda, f(lambda) = 1 - sum_i g_i lambda tau_i / (1 - lambda tau_i) decreases
 * strictly between consecutive poles 1/tau_{j-1} < 1/tau_j (1/tau_0 := 0, f(0) = 1) from +inf
 * (or 1) to -inf, so it has exactly one zero there. The interval is split at its arithmetic
 * midpoint in lambda and each half is parametrized by the relative offset from its own end:
 *   RIGHT  (offset from pole b = j):    lambda = (1 - off)/tau_b,   off in (0, off_mid]
 *   LEFT   (offset from pole a = j-1):  lambda = (1 + off)/tau_a,   off in (0, off_mid]
 *   ORIGIN (j = 1, offset from 0):      lambda = off/tau_1,         off in (0, 1/2]
 * Every denominator 1 - lambda tau_i is written as (base_i +- off tau_i)/tau_anchor with
 * base_i = tau_anchor - tau_i taken straight from the data, so neither tiny g_i (roots within
 * 1e-12 of a pole) nor near-coincident tau_i lose accuracy, and on a half interval at most a
 * factor two is lost to cancellation. The anchor pole is removed by multiplying f by off. */

typedef enum { CHART_RIGHT, CHART_LEFT, CHART_ORIGIN } chart_kind;

typedef struct {
  const double *g, *tau;
  size_t n;
  size_t p; /* anchor index: pole b (RIGHT), pole a (LEFT), 0 (ORIGIN) */
  chart_kind kind;
} chart;

/* Working precision of chart_eval. Where a small weight sits at a point where the rest of f
 * nearly vanishes, 1 - S cancels and the residues are ill-conditioned in the rounding of the
 * sum (seen: relative h errors ~1e-13 in double); extended precision, where the platform has
 * it, brings them back to ~1e-16. With long double == double everything still works. */
typedef long double acc_t;

/* Evaluates the pole-free function G(off) of chart c (RIGHT: off f, with G(0+) = -g_b < 0;
 * LEFT: off f, with G(0+) = g_a > 0; ORIGIN: f, with G(0) = 1) and, if h is non-NULL, the
 * residue h = 1/(lambda f'(lambda)) at this point. off must lie inside the chart. */
static double chart_eval(const chart *c, double off, double *h) {
  const acc_t tp = c->tau[c->p], o = off;
  acc_t lam_tp, sgn; /* lambda tau_p, and sign of the off*tau_i part of the denominators */
  switch (c->kind) {
  case CHART_RIGHT:
    lam_tp = 1.0L - o;
    sgn = 1.0L;
    break;
  case CHART_LEFT:
    lam_tp = 1.0L + o;
    sgn = -1.0L;
    break;
  default:
    lam_tp = o;
    sgn = -1.0L;
    break;
  }
  acc_t S = 0.0L, L = 0.0L;
  for (size_t i = 0; i < c->n; i++) {
    if (i == c->p && c->kind != CHART_ORIGIN)
      continue;
    const acc_t ti = c->tau[i];
    const acc_t base = (c->kind == CHART_ORIGIN) ? tp : tp - ti; /* difference of the data */
    const acc_t den = base + sgn * o * ti; /* = tau_p (1 - lambda tau_i) */
    const acc_t r = lam_tp * ti / den;     /* = lambda tau_i / (1 - lambda tau_i) */
    S += c->g[i] * r;
    L += c->g[i] * r * (tp / den); /* lambda tau_i / (1 - lambda tau_i)^2 */
  }
  const acc_t gp = c->g[c->p];
  acc_t G;
  switch (c->kind) {
  case CHART_RIGHT: /* anchor term of f: -g_p (1-off)/off; of lambda f': g_p (1-off)/off^2 */
    G = o * (1.0L - S) - gp * (1.0L - o);
    if (h)
      *h = (double)(o / (gp * (1.0L - o) / o + o * L));
    break;
  case CHART_LEFT: /* anchor term of f: +g_p (1+off)/off; of lambda f': g_p (1+off)/off^2 */
    G = o * (1.0L - S) + gp * (1.0L + o);
    if (h)
      *h = (double)(o / (gp * (1.0L + o) / o + o * L));
    break;
  default:
    G = 1.0L - S;
    if (h)
      *h = (double)(1.0L / L);
    break;
  }
  return (double)G;
}

/* Largest offset of chart c: the midpoint of its interval. */
static double chart_off_mid(const chart *c) {
  const double *tau = c->tau;
  switch (c->kind) {
  case CHART_RIGHT: /* pole b = p, left neighbour p-1 (or the origin) */
    return c->p == 0 ? 0.5 : 0.5 * ((tau[c->p - 1] - tau[c->p]) / tau[c->p - 1]);
  case CHART_LEFT: /* pole a = p, right neighbour p+1 */
    return 0.5 * ((tau[c->p] - tau[c->p + 1]) / tau[c->p + 1]);
  default:
    return 0.5;
  }
}

/* Retardation time and its weight from a chart point. */
static void chart_result(const chart *c, double off, double *theta, double *h) {
  const double tp = c->tau[c->p];
  switch (c->kind) {
  case CHART_RIGHT:
    *theta = tp / (1.0 - off);
    break;
  case CHART_LEFT:
    *theta = tp / (1.0 + off);
    break;
  default:
    *theta = tp / off;
    break;
  }
  (void)chart_eval(c, off, h);
}

typedef struct {
  const chart *c;
  int in_log; /* argument is log(off) rather than off */
} chart_fn_params;

/* gsl_function adaptor for G in log(off) or off. */
static double chart_fn(double x, void *params) {
  const chart_fn_params *pp = params;
  return chart_eval(pp->c, pp->in_log ? exp(x) : x, NULL);
}

/* Brent iterations on [lo, hi] (signs of the function at the ends already verified to
 * differ) until the interval satisfies gsl_root_test_interval(epsabs, epsrel). Returns 0 and
 * *root when converged, -1 otherwise (*root then holds the last estimate). */
static int brent(gsl_root_fsolver *s, gsl_function *F, double lo, double hi, double epsabs,
                 double epsrel, double *root) {
  *root = 0.5 * (lo + hi);
  if (setae_fault_fire(SETAE_FAULT_GSL) || gsl_root_fsolver_set(s, F, lo, hi) != GSL_SUCCESS)
    return -1;
  for (int iter = 0; iter < 200; iter++) {
    if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS)
      return -1;
    *root = gsl_root_fsolver_root(s);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                               epsabs, epsrel) == GSL_SUCCESS)
      return 0;
  }
  return -1;
}

static int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

/* Root of G on (0, off_hi] for chart c, where G(off_hi) has the sign opposite to G(0+) (or
 * is zero). Brackets downward in log(off), solves in log(off), then polishes in off to near
 * machine precision. A zero closer to the anchor than DBL_MIN (relative) is returned as
 * off = DBL_MIN. Returns SETAE_OK or SETAE_ERR_ROOT / SETAE_ERR_NOMEM. */
static int chart_solve(const chart *c, double off_hi, double *off) {
  const int s0 = (c->kind == CHART_RIGHT) ? -1 : 1; /* sign of G(0+) */
  /* Work with exactly the points the solver will see: exp(log(off_hi)) may differ by an ulp. */
  double x_hi = log(off_hi);
  double G_hi = chart_eval(c, exp(x_hi), NULL);
  if (!isfinite(G_hi))
    return SETAE_ERR_ROOT;
  if (G_hi == 0.0 || sign_of(G_hi) == s0) {
    /* zero at off_hi itself, or between exp(log(off_hi)) and off_hi: within an ulp */
    *off = G_hi == 0.0 ? exp(x_hi) : off_hi;
    return SETAE_OK;
  }

  /* Downward bracketing in x = log(off) with doubling steps; x_hi tightens as we go. */
  const double x_floor = log(DBL_MIN);
  double x_lo, step = 1.0, G_lo;
  for (;;) {
    if (x_hi <= x_floor) {
      /* Offset below DBL_MIN (a weight like 1e-300 next to large ones): the zero coincides
       * with the pole in double. Take the floor; theta = tau_p and h underflows (< 1e-300). */
      *off = exp(x_floor);
      return SETAE_OK;
    }
    x_lo = x_hi - step > x_floor ? x_hi - step : x_floor;
    G_lo = chart_eval(c, exp(x_lo), NULL);
    if (!isfinite(G_lo))
      return SETAE_ERR_ROOT;
    if (G_lo == 0.0) {
      *off = exp(x_lo);
      return SETAE_OK;
    }
    if (sign_of(G_lo) == s0)
      break;
    x_hi = x_lo;
    step *= 2.0;
  }

  gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!s)
    return SETAE_ERR_NOMEM;
  chart_fn_params pp = {c, 1};
  gsl_function F = {chart_fn, &pp};
  double x;
  if (brent(s, &F, x_lo, x_hi, 1e-12, 0.0, &x) != 0) {
    gsl_root_fsolver_free(s);
    return SETAE_ERR_ROOT;
  }
  /* Polish in off itself: resolution in log(off) is limited to DBL_EPSILON |log off|. */
  double lo = exp(gsl_root_fsolver_x_lower(s)), hi = exp(gsl_root_fsolver_x_upper(s));
  double r = exp(x);
  double Glo = chart_eval(c, lo, NULL), Ghi = chart_eval(c, hi, NULL);
  if (Glo == 0.0)
    r = lo;
  else if (Ghi == 0.0)
    r = hi;
  else if (sign_of(Glo) != sign_of(Ghi) && lo < hi) {
    pp.in_log = 0;
    double rp;
    (void)brent(s, &F, lo, hi, 0.0, 4.0 * DBL_EPSILON, &rp); /* estimate is usable anyway */
    if (rp >= lo && rp <= hi)
      r = rp;
  }
  gsl_root_fsolver_free(s);
  if (!(r > 0.0) || !isfinite(r))
    return SETAE_ERR_ROOT;
  *off = r;
  return SETAE_OK;
}

/* Retardation time theta and weight h of the zero between pole j-1 (or the origin) and pole j
 * of the sorted, merged, positive spectrum (g, tau) of n terms. */
static int retardation_term(const double *g, const double *tau, size_t n, size_t j,
                            double *theta, double *h) {
  chart right = {g, tau, n, j, CHART_RIGHT};
  chart left = {g, tau, n, j == 0 ? 0 : j - 1, j == 0 ? CHART_ORIGIN : CHART_LEFT};
  const double mid_r = chart_off_mid(&right);
  const double G_r = chart_eval(&right, mid_r, NULL);
  const chart *use = &right;
  double off_hi = mid_r;
  if (G_r < 0.0) { /* f < 0 at the midpoint: the zero is in the left half */
    const double mid_l = chart_off_mid(&left);
    /* The charts can disagree only if the zero sits at the midpoint to rounding; then the
     * right chart's midpoint is the answer (chart_solve returns it when the sign is off). */
    if (!(chart_eval(&left, mid_l, NULL) > 0.0)) {
      use = &left;
      off_hi = mid_l;
    }
  }
  double off;
  int st = chart_solve(use, off_hi, &off);
  if (st != SETAE_OK)
    return st;
  chart_result(use, off, theta, h);
  if (!isfinite(*theta) || !(*theta > 0.0) || !isfinite(*h) || !(*h >= 0.0))
    return SETAE_ERR_ROOT;
  return SETAE_OK;
}

/* ------------------------------------------------------------------------------------------ */

typedef struct {
  double g, tau;
} prony_term;

/* qsort comparator: tau descending. */
static int term_cmp(const void *a, const void *b) {
  const double ta = ((const prony_term *)a)->tau, tb = ((const prony_term *)b)->tau;
  return (ta < tb) - (ta > tb);
}

/* Allocates a material with room for n terms (arrays uninitialized); NULL on failure. */
static setae_material *material_alloc(size_t n) {
  setae_material *m = setae_calloc(1, sizeof *m);
  if (!m)
    return NULL;
  m->n = n;
  m->rho = 1.0;
  if (n > 0) {
    if (n > SIZE_MAX / (4 * sizeof(double))) {
      free(m);
      return NULL;
    }
    m->block = setae_malloc(4 * n * sizeof(double));
    if (!m->block) {
      free(m);
      return NULL;
    }
    m->g = m->block;
    m->tau = m->block + n;
    m->h = m->block + 2 * n;
    m->theta = m->block + 3 * n;
  }
  return m;
}

/* Validates, drops g == 0, merges equal tau, sorts tau descending and computes the creep
 * terms; see material.h. *out is set to NULL on failure. */
int setae_material_create_prony(size_t n, const double g[], const double tau[],
                                setae_material **out) {
  setae_numerics_init();
  if (!out)
    return SETAE_ERR_INVALID;
  *out = NULL;
  if (n > 0 && (!g || !tau))
    return SETAE_ERR_INVALID;
  size_t kept = 0;
  for (size_t i = 0; i < n; i++) {
    if (!(g[i] >= 0.0 && g[i] <= SETAE_SCALE_MAX) || !setae_in_scale(tau[i]))
      return SETAE_ERR_INVALID;
    if (g[i] > 0.0)
      kept++;
  }
  prony_term *terms = NULL;
  if (kept > 0) {
    if (kept > SIZE_MAX / sizeof *terms)
      return SETAE_ERR_NOMEM;
    terms = setae_malloc(kept * sizeof *terms);
    if (!terms)
      return SETAE_ERR_NOMEM;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
      if (g[i] > 0.0)
        terms[k++] = (prony_term){g[i], tau[i]};
    qsort(terms, kept, sizeof *terms, term_cmp);
  }
  size_t m_n = 0; /* merge runs of equal tau in place */
  for (size_t i = 0; i < kept; i++) {
    if (m_n > 0 && terms[m_n - 1].tau == terms[i].tau)
      terms[m_n - 1].g += terms[i].g;
    else
      terms[m_n++] = terms[i];
  }
  double gsum = 0.0;
  for (size_t i = 0; i < m_n; i++)
    gsum += terms[i].g;
  if (!(gsum <= SETAE_SCALE_MAX)) { /* rho = 1/(1 + sum g) >= SETAE_SCALE_MIN */
    free(terms);
    return SETAE_ERR_INVALID;
  }
  setae_material *m = material_alloc(m_n);
  if (!m) {
    free(terms);
    return SETAE_ERR_NOMEM;
  }
  for (size_t i = 0; i < m_n; i++) {
    m->g[i] = terms[i].g;
    m->tau[i] = terms[i].tau;
  }
  free(terms);
  m->rho = 1.0 / (1.0 + gsum);
  for (size_t j = 0; j < m_n; j++) {
    int st = retardation_term(m->g, m->tau, m_n, j, &m->theta[j], &m->h[j]);
    if (st != SETAE_OK) {
      setae_material_free(&m);
      return st;
    }
  }
  *out = m;
  return SETAE_OK;
}

int setae_material_merge_fast(const setae_material *m, const double b[], double tol,
                              size_t min_keep, setae_material **out, size_t *n_merged,
                              double *bound) {
  if (!out || !n_merged || !bound)
    return SETAE_ERR_INVALID;
  *out = NULL;
  *n_merged = 0;
  *bound = 0;
  if (!m || !b)
    return SETAE_ERR_INVALID;
  if (!(tol > 0))
    return SETAE_OK;
  size_t keep = m->n; /* terms are sorted by tau descending: merge from the end */
  double sum = 0;
  while (keep > min_keep) {
    const double bi = b[keep - 1];
    if (!(bi >= 0) || !(sum + bi <= tol))
      break;
    sum += bi;
    keep--;
  }
  if (keep == m->n)
    return SETAE_OK;
  setae_material *red = NULL;
  int st = setae_material_create_prony(keep, m->g, m->tau, &red);
  if (st)
    return st;
  if (setae_material_nterms(red) != keep) {
    setae_material_free(&red);
    return SETAE_OK; /* a term was dropped or merged by the material itself: keep them all */
  }
  *out = red;
  *n_merged = m->n - keep;
  *bound = sum;
  return SETAE_OK;
}

/* One-term material with g = (1-rho)/rho; requires 0 < rho < 1 and finite tau > 0. */
int setae_material_create_standard_solid(double rho, double tau, setae_material **out) {
  if (out)
    *out = NULL;
  if (!out || !(rho >= SETAE_SCALE_MIN && rho < 1.0) ||
      !setae_in_scale(tau))
    return SETAE_ERR_INVALID;
  const double g = (1.0 - rho) / rho;
  return setae_material_create_prony(1, &g, &tau, out);
}

/* Deep copy of m (NULL if m is NULL or allocation fails). */
setae_material *setae_material_clone(const setae_material *m) {
  if (!m)
    return NULL;
  setae_material *c = material_alloc(m->n);
  if (!c)
    return NULL;
  c->rho = m->rho;
  if (m->n > 0)
    memcpy(c->block, m->block, 4 * m->n * sizeof(double));
  return c;
}

/* Releases *m (either may be NULL) and sets *m to NULL. */
void setae_material_free(setae_material **m) {
  if (!m || !*m)
    return;
  free((*m)->block);
  free(*m);
  *m = NULL;
}

/* Accessors: m must be non-NULL. Arrays are NULL when nterms is 0. */
size_t setae_material_nterms(const setae_material *m) { return m->n; }
const double *setae_material_g(const setae_material *m) { return m->g; }
const double *setae_material_tau(const setae_material *m) { return m->tau; }
const double *setae_material_h(const setae_material *m) { return m->h; }
const double *setae_material_theta(const setae_material *m) { return m->theta; }
double setae_material_rho(const setae_material *m) { return m->rho; }

/* Psi(t) = 1 + sum g_i exp(-t/tau_i). The series is evaluated as written for any t. */
double setae_material_relaxation(const setae_material *m, double t) {
  double s = 0.0;
  for (size_t i = 0; i < m->n; i++)
    s += m->g[i] * exp(-t / m->tau[i]);
  return 1.0 + s;
}

/* t + sum g_i tau_i (1 - exp(-t/tau_i)), with expm1 so that small t stays accurate. */
double setae_material_relaxation_integral(const setae_material *m, double t) {
  double s = 0.0;
  for (size_t i = 0; i < m->n; i++)
    s -= m->g[i] * m->tau[i] * expm1(-t / m->tau[i]);
  return t + s;
}

/* Phi(t) = 1 - sum h_k exp(-t/theta_k), evaluated as rho + sum h_k (1 - exp(-t/theta_k))
 * (equal since sum h_k = 1 - rho) so that Phi(0) = rho exactly and small t keeps relative
 * accuracy even for small rho. */
double setae_material_creep(const setae_material *m, double t) {
  double s = 0.0;
  for (size_t k = 0; k < m->n; k++)
    s -= m->h[k] * expm1(-t / m->theta[k]);
  return m->rho + s;
}

/* dPhi/dt = sum h_k/theta_k exp(-t/theta_k). */
double setae_material_creep_rate(const setae_material *m, double t) {
  double s = 0.0;
  for (size_t k = 0; k < m->n; k++)
    s += m->h[k] / m->theta[k] * exp(-t / m->theta[k]);
  return s;
}
