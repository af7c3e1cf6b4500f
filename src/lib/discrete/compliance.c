/* compliance.c: the compliance coefficients C_jk of the discrete pillar array (eq. 19): c0 and the
 * backing kernels none / halfspace / layer, pointwise and on the lattice's index grid
 * (setae/lattice.h has the mathematics). */
#include "setae/lattice.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include <gsl/gsl_chebyshev.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include "setae/error.h"
#include "util/fault.h"
#include "util/numerics.h"

/* The layer integrals are cut at x = XMAX: 1 - K(x) < 1e-23 beyond x = 30 for every nu in [0, 1/2]
 * (1 - K <= (1 + kappa^2 + 4x + 4x^2) e^{-2x}/kappa, kappa >= 1), so the tail is below 1e-22. */
#define XMAX 32.0
/* Quadrature pieces are at most this wide (the poles of K nearest the real axis are at distance
 * >= 0.739, so each piece is well inside K's analyticity strip). */
#define PIECE_MAX 0.5
#define QAG_LIMIT 64
#define EPSREL 1e-13

static int nu_ok(double nu) { return nu >= 0 && nu <= 0.5; }

int setae_compliance_c0(const setae_fibril_array *f, double *c0) {
  if (!f || !c0) return SETAE_ERR_INVALID;
  if (!(isfinite(f->b) && f->b > 0 && isfinite(f->l) && f->l > 0 && nu_ok(f->nu)))
    return SETAE_ERR_INVALID;
  if (!isnan(f->lambda_s) && !(isfinite(f->lambda_s) && f->lambda_s > 0)) return SETAE_ERR_INVALID;
  double lambda_f = M_PI * f->b * f->b * (1 - f->nu * f->nu) / f->l; /* eq. 11 */
  double lambda_s = isnan(f->lambda_s) ? 2 * f->b : f->lambda_s;    /* eq. 12 */
  double v = 1 / lambda_f + 1 / lambda_s;                            /* eq. 19 */
  if (!isfinite(v)) return SETAE_ERR_INVALID;
  *c0 = v;
  return SETAE_OK;
}

double setae_compliance_halfspace(double d) {
  if (!(d > 0) || !isfinite(d)) return NAN;
  return 1 / (M_PI * d);
}

/* sinh(y) - y without cancellation: the series for y < 1 (terms y^(2k+1)/(2k+1)!). */
static double sinh_minus_id(double y) {
  if (y >= 1) return sinh(y) - y;
  double term = y * y * y / 6, sum = 0, y2 = y * y;
  for (int k = 1; k < 30 && term > 1e-18 * sum; k++) {
    sum += term;
    term *= y2 / ((2.0 * k + 2) * (2.0 * k + 3));
  }
  return sum;
}

double setae_compliance_layer_one_minus_K(double x, double nu) {
  if (!(x >= 0) || !isfinite(x) || !nu_ok(nu)) return NAN;
  double kappa = 3 - 4 * nu, a = 1 + kappa * kappa;
  if (x <= 20) {
    double num = 2 * kappa * exp(-2 * x) + a + 4 * x + 4 * x * x;
    double den = 2 * kappa * cosh(2 * x) + a + 4 * x * x;
    return num / den;
  }
  /* numerator and denominator divided by kappa e^{2x}: nothing overflows */
  double e2 = exp(-2 * x), e4 = e2 * e2;
  double num = 2 * e4 + (a + 4 * x + 4 * x * x) * e2 / kappa;
  double den = 1 + e4 + (a + 4 * x * x) * e2 / kappa;
  return num / den;
}

double setae_compliance_layer_K(double x, double nu) {
  if (!(x >= 0) || !isfinite(x) || !nu_ok(nu)) return NAN;
  if (x > 1) return 1 - setae_compliance_layer_one_minus_K(x, nu);
  double kappa = 3 - 4 * nu, s = sinh(x);
  /* 2 kappa sinh 2x - 4x = 2 kappa (sinh 2x - 2x) + 4x (kappa - 1), kappa - 1 = 2 (1 - 2 nu);
   * 2 kappa cosh 2x + 1 + kappa^2 = 4 kappa sinh^2 x + (kappa + 1)^2 */
  double num = 2 * kappa * sinh_minus_id(2 * x) + 8 * (1 - 2 * nu) * x;
  double den = 4 * kappa * s * s + (kappa + 1) * (kappa + 1) + 4 * x * x;
  return num / den;
}

/* ---- the layer remainder R(rho) = int_0^inf (1 - K(x)) J0(rho x) dx ------------------------- */

typedef struct {
  double nu, rho;
} rem_par;

static double rem_integrand(double x, void *vp) {
  const rem_par *p = vp;
  double f = setae_compliance_layer_one_minus_K(x, p->nu);
  return p->rho > 0 ? f * gsl_sf_bessel_J0(p->rho * x) : f;
}

/* R(rho) on [0, XMAX], in pieces of width <= min(PIECE_MAX, pi/rho) (each at most half a period of
 * J0), each by adaptive Gauss-Kronrod 21; the absolute error is below ~2e-14 of int |1 - K| dx.
 * rho = 0 gives A0. The GSL_FAULT site makes it fail on purpose in tests. */
static int layer_remainder(double rho, double nu, gsl_integration_workspace *w, double *out) {
  double h = PIECE_MAX;
  if (rho > 0 && M_PI / rho < h) h = M_PI / rho;
  size_t npieces = (size_t)ceil(XMAX / h);
  rem_par par = {nu, rho};
  gsl_function F = {rem_integrand, &par};
  double sum = 0;
  for (size_t k = 0; k < npieces; k++) {
    double a = (double)k * h, b = (double)(k + 1) * h, r, err;
    if (b > XMAX) b = XMAX;
    /* |integrand| <= 1 - K(a) on the piece (1 - K decreases, |J0| <= 1): an absolute tolerance of
     * 2e-14 of that bound on int |f| stays above GSL's round-off floor (50 eps int |f|), so a piece
     * whose integral cancels to ~0 converges instead of reporting GSL_EROUND */
    double tol = 2e-14 * (b - a) * setae_compliance_layer_one_minus_K(a, nu) + 1e-300;
    int st = gsl_integration_qag(&F, a, b, tol, EPSREL, QAG_LIMIT, GSL_INTEG_GAUSS21, w, &r, &err);
    if (st != GSL_SUCCESS || !isfinite(r) || setae_fault_fire(SETAE_FAULT_GSL))
      return SETAE_ERR_SOLVER;
    sum += r;
  }
  *out = sum;
  return SETAE_OK;
}

int setae_compliance_layer_A0(double nu, double *A0) {
  setae_numerics_init();
  if (!A0 || !nu_ok(nu)) return SETAE_ERR_INVALID;
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(QAG_LIMIT);
  if (!w) return SETAE_ERR_NOMEM;
  int st = layer_remainder(0, nu, w, A0);
  gsl_integration_workspace_free(w);
  return st;
}

/* g(rho) = 1/(pi rho) - R(rho)/pi, 0 beyond the cut. */
static int layer_scaled(double rho, double nu, gsl_integration_workspace *w, double *Hc) {
  if (rho > SETAE_LAYER_RHO_CUT) {
    *Hc = 0;
    return SETAE_OK;
  }
  double R;
  int st = layer_remainder(rho, nu, w, &R);
  if (st != SETAE_OK) return st;
  *Hc = (1 / rho - R) / M_PI;
  return SETAE_OK;
}

int setae_compliance_layer_scaled(double rho, double nu, double *Hc) {
  setae_numerics_init();
  if (!Hc || !isfinite(rho) || !(rho > 0) || !nu_ok(nu)) return SETAE_ERR_INVALID;
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(QAG_LIMIT);
  if (!w) return SETAE_ERR_NOMEM;
  int st = layer_scaled(rho, nu, w, Hc);
  gsl_integration_workspace_free(w);
  return st;
}

int setae_compliance_layer(double d, double H, double nu, double *c) {
  if (!c || !isfinite(d) || !(d > 0) || !isfinite(H) || !(H > 0)) return SETAE_ERR_INVALID;
  double rho = d / H, g;
  if (!isfinite(rho) || !(rho > 0)) return SETAE_ERR_INVALID;
  int st = setae_compliance_layer_scaled(rho, nu, &g);
  if (st != SETAE_OK) return st;
  *c = g / H;
  return SETAE_OK;
}

static int backing_ok(const setae_backing_spec *bk) {
  if (!bk) return 0;
  switch (bk->type) {
  case SETAE_BACKING_NONE:
  case SETAE_BACKING_HALFSPACE:
    return 1;
  case SETAE_BACKING_LAYER:
    return isfinite(bk->H) && bk->H > 0 && nu_ok(bk->nu);
  default:
    return 0;
  }
}

int setae_compliance_offdiag(const setae_backing_spec *bk, double d, double *c) {
  if (!c || !backing_ok(bk) || !isfinite(d) || !(d > 0)) return SETAE_ERR_INVALID;
  switch (bk->type) {
  case SETAE_BACKING_NONE:
    *c = 0;
    return SETAE_OK;
  case SETAE_BACKING_HALFSPACE:
    *c = 1 / (M_PI * d);
    return SETAE_OK;
  default:
    return setae_compliance_layer(d, bk->H, bk->nu, c);
  }
}

/* ---- the kernel on the index grid ------------------------------------------------------------ */

/* q = d^2/s^2, an integer: di^2 + dj^2 (square) or di^2 + di dj + dj^2 (hexagonal). */
static uint64_t q_index(setae_lattice type, long di, long dj) {
  int64_t a = di, b = dj;
  int64_t q = a * a + b * b + (type == SETAE_LATTICE_HEXAGONAL ? a * b : 0);
  return (uint64_t)q;
}

/* For a table that needs many distinct distances, R(rho) (smooth: analytic for |Im rho| < 2, since
 * 1 - K decays like e^{-2x}) is interpolated instead: Chebyshev series of order CHEB_ORDER on the
 * panels [k, k+1], k = 0 .. 49 of [0, SETAE_LAYER_RHO_CUT], each built from CHEB_ORDER + 1 direct
 * values on first use (Bernstein ellipse parameter ~8 for a strip of half-width 2: the
 * interpolation error is ~8^-30, below the values' own quadrature noise). Worth it once more than
 * CHEB_MIN distinct distances are needed. tests/test_lattice.c compares both paths. */
#define CHEB_ORDER 30
#define CHEB_PANELS 50
#define CHEB_MIN 1000

typedef struct {
  double nu;
  gsl_integration_workspace *w;
  int status;
} cheb_par;

static double cheb_R(double rho, void *vp) {
  cheb_par *p = vp;
  double R = 0;
  if (p->status == SETAE_OK) p->status = layer_remainder(rho, p->nu, p->w, &R);
  return R;
}

typedef struct {
  gsl_cheb_series *panel[CHEB_PANELS];
  cheb_par par;
} cheb_table;

static void cheb_free(cheb_table *t) {
  for (int k = 0; k < CHEB_PANELS; k++)
    if (t->panel[k]) gsl_cheb_free(t->panel[k]);
}

/* g(rho) for 0 < rho <= SETAE_LAYER_RHO_CUT from the panel that holds rho, built on first use. */
static int cheb_g(cheb_table *t, double rho, double *g) {
  int k = (int)floor(rho);
  if (k >= CHEB_PANELS) k = CHEB_PANELS - 1;
  if (!t->panel[k]) {
    gsl_cheb_series *cs = gsl_cheb_alloc(CHEB_ORDER);
    if (!cs || setae_fault_fire(SETAE_FAULT_ALLOC)) {
      if (cs) gsl_cheb_free(cs);
      return SETAE_ERR_NOMEM;
    }
    gsl_function F = {cheb_R, &t->par};
    int st = gsl_cheb_init(cs, &F, (double)k, (double)(k + 1));
    if (st != GSL_SUCCESS || t->par.status != SETAE_OK) {
      gsl_cheb_free(cs);
      return t->par.status != SETAE_OK ? t->par.status : SETAE_ERR_SOLVER;
    }
    t->panel[k] = cs;
  }
  *g = (1 / rho - gsl_cheb_eval(t->panel[k], rho)) / M_PI;
  return SETAE_OK;
}

int setae_lattice_compliance_table(const setae_lattice_sites *L, double c0,
                                   const setae_backing_spec *bk, long di_max, long dj_max,
                                   double *C) {
  setae_numerics_init();
  if (!L || !C || !isfinite(c0) || !(c0 > 0) || !backing_ok(bk) || di_max < 0 || dj_max < 0)
    return SETAE_ERR_INVALID;
  /* sizes: at most 2^31 per side keeps every product below in range */
  if (di_max > (1L << 30) || dj_max > (1L << 30)) return SETAE_ERR_INVALID;
  size_t nx = 2 * (size_t)di_max + 1, ny = 2 * (size_t)dj_max + 1;
  if (nx > SIZE_MAX / ny || nx * ny > SIZE_MAX / sizeof(double)) return SETAE_ERR_INVALID;
  setae_lattice type = setae_lattice_type(L);
  double s = setae_lattice_spacing(L);

  double *cache = NULL; /* layer: g by q = d^2/s^2, NaN until computed */
  gsl_integration_workspace *w = NULL;
  size_t qcap = 0;
  double Hs = 0;
  if (bk->type == SETAE_BACKING_LAYER) {
    Hs = bk->H / s;
    /* only distances with rho <= the cut need a quadrature: q <= (cut H/s)^2 */
    double qcut = floor(SETAE_LAYER_RHO_CUT * Hs * SETAE_LAYER_RHO_CUT * Hs) + 1;
    /* the largest q of the rectangle is at (di_max, dj_max) (hexagonal: di dj > 0 adds) */
    double qmax = (double)q_index(type, di_max, dj_max) + 1;
    double qc = qcut < qmax ? qcut : qmax;
    /* a cache far larger than the table itself (a long thin rectangle) is not worth it */
    if (qc <= 4.0 * (double)nx * (double)ny + 16) qcap = (size_t)qc + 1;
    if (qcap > 0) cache = setae_malloc(qcap * sizeof *cache);
    w = gsl_integration_workspace_alloc(QAG_LIMIT);
    if ((qcap > 0 && !cache) || !w) {
      free(cache);
      if (w) gsl_integration_workspace_free(w);
      return SETAE_ERR_NOMEM;
    }
    for (size_t q = 0; q < qcap; q++) cache[q] = NAN;
  }

  /* interpolate when many distinct distances lie inside the cut (the number of q <= qc bounds
   * it); the pointwise kernel is direct */
  cheb_table ct;
  int use_cheb = 0;
  if (bk->type == SETAE_BACKING_LAYER) {
    for (int k = 0; k < CHEB_PANELS; k++) ct.panel[k] = NULL;
    ct.par.nu = bk->nu;
    ct.par.w = w;
    ct.par.status = SETAE_OK;
    double qc = floor(SETAE_LAYER_RHO_CUT * Hs * SETAE_LAYER_RHO_CUT * Hs) + 1;
    double inside = qc < (double)nx * (double)ny ? qc : (double)nx * (double)ny;
    use_cheb = inside > CHEB_MIN;
  }
  int st = SETAE_OK;
  for (long dj = -dj_max; dj <= dj_max && st == SETAE_OK; dj++) {
    for (long di = -di_max; di <= di_max; di++) {
      size_t k = (size_t)(dj + dj_max) * nx + (size_t)(di + di_max);
      double v;
      if (di == 0 && dj == 0) {
        v = c0;
      } else if (bk->type == SETAE_BACKING_NONE) {
        v = 0;
      } else if (bk->type == SETAE_BACKING_HALFSPACE) {
        v = 1 / (M_PI * setae_lattice_distance(type, s, di, dj));
      } else {
        /* the same d (exact integer q under the root) and rho = d/H as the pointwise kernel */
        uint64_t q = q_index(type, di, dj);
        double rho = setae_lattice_distance(type, s, di, dj) / bk->H;
        if (rho > SETAE_LAYER_RHO_CUT) {
          v = 0;
        } else {
          double g = q < qcap ? cache[q] : NAN;
          if (isnan(g)) {
            st = use_cheb ? cheb_g(&ct, rho, &g) : layer_scaled(rho, bk->nu, w, &g);
            if (st != SETAE_OK) break;
            if (q < qcap) cache[q] = g;
          }
          v = g / bk->H;
        }
      }
      C[k] = v;
    }
  }
  if (use_cheb) cheb_free(&ct);
  free(cache);
  if (w) gsl_integration_workspace_free(w);
  return st;
}

/* Issue 20: the kernel at m arbitrary distances (off-lattice sites). The layer: direct quadratures
 * up to CHEB_MIN values, else the Chebyshev panels of setae_lattice_compliance_table. */
int setae_compliance_offdiag_array(const setae_backing_spec *bk, size_t m, const double d[],
                                   double c[]) {
  setae_numerics_init();
  if (!backing_ok(bk) || (m > 0 && (!d || !c))) return SETAE_ERR_INVALID;
  for (size_t k = 0; k < m; k++)
    if (!isfinite(d[k]) || !(d[k] > 0)) return SETAE_ERR_INVALID;
  if (bk->type != SETAE_BACKING_LAYER) {
    for (size_t k = 0; k < m; k++) c[k] = bk->type == SETAE_BACKING_NONE ? 0 : 1 / (M_PI * d[k]);
    return SETAE_OK;
  }
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(QAG_LIMIT);
  if (!w) return SETAE_ERR_NOMEM;
  cheb_table ct;
  for (int k = 0; k < CHEB_PANELS; k++) ct.panel[k] = NULL;
  ct.par.nu = bk->nu;
  ct.par.w = w;
  ct.par.status = SETAE_OK;
  int use_cheb = m > CHEB_MIN, st = SETAE_OK;
  for (size_t k = 0; k < m && st == SETAE_OK; k++) {
    double rho = d[k] / bk->H, g = 0;
    if (!(rho > 0) || !isfinite(rho)) st = SETAE_ERR_INVALID;
    else if (rho > SETAE_LAYER_RHO_CUT) g = 0;
    else st = use_cheb ? cheb_g(&ct, rho, &g) : layer_scaled(rho, bk->nu, w, &g);
    c[k] = g / bk->H;
  }
  cheb_free(&ct);
  gsl_integration_workspace_free(w);
  return st;
}
