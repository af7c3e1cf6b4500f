/* test_validation_compliance.c: the layer kernel of the discrete engine (setae/lattice.h) against
 * closed forms and an independent high-precision method: K(x) and its small-x limits, A0 against
 * DISCRETE.md's table, the thick limit (half-space, and its first-order correction A0 d/H), the
 * thin compressible limit (Winkler: the plane integral of c) and the incompressible second moment,
 * values of c against 30-digit mpmath quadratures (the script is in validation/README.md), the sign
 * change for nu near 1/2, the cut, refusals and failing quadratures. */
#include "check.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "util/fault.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#define NELEM(a) (sizeof(a) / sizeof((a)[0]))
static const double PI = 3.14159265358979323846;

/* K(x) straight from its definition (fine where nothing overflows and nothing cancels much). */
static double K_naive(double x, double nu) {
  double k = 3 - 4 * nu;
  return (2 * k * sinh(2 * x) - 4 * x) / (2 * k * cosh(2 * x) + 1 + k * k + 4 * x * x);
}

/* Taylor coefficients of K(x) = a1 x + a3 x^3 + ..., from N = 8(1-2nu) x + (8 kappa/3) x^3 and
 * D = (kappa+1)^2 + 4 (kappa+1) x^2 (derived by hand; kappa + 1 = 4 (1 - nu)). */
static double a1_of(double nu) { return (1 - 2 * nu) / (2 * (1 - nu) * (1 - nu)); }
static double a3_of(double nu) {
  double k = 3 - 4 * nu, kp = k + 1;
  return (8 * k / 3) / (kp * kp) - 32 * (1 - 2 * nu) / (kp * kp * kp);
}

static void check_K(void) {
  double nus[] = {0, 0.25, 0.3, 0.45, 0.49, 0.5};
  double worst_naive = 0, worst_a1 = 0, worst_a3 = 0;
  for (size_t n = 0; n < NELEM(nus); n++) {
    double nu = nus[n];
    for (double x = 0.05; x < 15; x *= 1.37) {
      double e = fabs(setae_compliance_layer_K(x, nu) - K_naive(x, nu)) / K_naive(x, nu);
      if (e > worst_naive) worst_naive = e;
      double s = setae_compliance_layer_K(x, nu) + setae_compliance_layer_one_minus_K(x, nu);
      CHECK_CLOSE(s, 1.0, 1e-15);
      CHECK(setae_compliance_layer_K(x, nu) >= 0 && setae_compliance_layer_K(x, nu) < 1);
    }
    /* small x: K/x -> a1 (the Winkler limit), (K - a1 x)/x^3 -> a3 */
    if (nu < 0.5) {
      double x = 1e-6, e = fabs(setae_compliance_layer_K(x, nu) / x - a1_of(nu)) / a1_of(nu);
      if (e > worst_a1) worst_a1 = e;
    }
    double x = 1e-2;
    /* relative, or absolute against a1 where a3 vanishes (nu = 0: a3 = 1/2 - 1/2 = 0) */
    double e3 = fabs((setae_compliance_layer_K(x, nu) - a1_of(nu) * x) / (x * x * x) - a3_of(nu)) /
                fmax(fabs(a3_of(nu)), a1_of(nu));
    if (e3 > worst_a3) worst_a3 = e3;
    /* large x: 1 - K = (1 + kappa^2 + 4x + 4x^2) e^{-2x}/kappa (1 + O(x^2 e^{-2x})), no overflow */
    double k = 3 - 4 * nu;
    for (double xl = 25; xl <= 300; xl *= 2) {
      double want = (1 + k * k + 4 * xl + 4 * xl * xl) * exp(-2 * xl) / k;
      CHECK_CLOSE(setae_compliance_layer_one_minus_K(xl, nu), want, 1e-12);
    }
    CHECK(setae_compliance_layer_K(1e6, nu) == 1.0 && setae_compliance_layer_one_minus_K(1e6, nu) == 0);
    CHECK(setae_compliance_layer_K(0, nu) == 0 && setae_compliance_layer_one_minus_K(0, nu) == 1);
  }
  /* nu = 1/2: K ~ 2x^3/3 with full relative accuracy where the naive form has lost every digit */
  CHECK_CLOSE(setae_compliance_layer_K(1e-5, 0.5) / 1e-15, 2.0 / 3, 1e-9);
  CHECK_CLOSE(a3_of(0.5), 2.0 / 3, 1e-15);
  printf("K: vs the definition %.2e, K/x -> a1 %.2e (x = 1e-6), cubic coefficient %.2e (x = 1e-2)\n",
         worst_naive, worst_a1, worst_a3);
  CHECK(worst_naive <= 1e-13);
  CHECK(worst_a1 <= 1e-9);
  CHECK(worst_a3 <= 1e-3);
  CHECK(isnan(setae_compliance_layer_K(-1, 0.3)));
  CHECK(isnan(setae_compliance_layer_K(1, 0.51)));
  CHECK(isnan(setae_compliance_layer_K(NAN, 0.3)));
  CHECK(isnan(setae_compliance_layer_one_minus_K(INFINITY, 0.3)));
}

/* A0 = int (1 - K) dx: DISCRETE.md's table (4 decimals) and 30-digit mpmath values. */
static void check_A0(void) {
  double nus[] = {0, 0.25, 0.3, 0.4, 0.45, 0.5};
  double table[] = {1.2111, 1.3294, 1.3769, 1.5187, 1.6255, 1.7702};
  double mp[] = {1.21106171849, 1.32941327559, 1.37685416546,
                 1.51870801407, 1.62547061208, 1.77021677337};
  for (size_t k = 0; k < NELEM(nus); k++) {
    double A0 = NAN;
    CHECK(setae_compliance_layer_A0(nus[k], &A0) == SETAE_OK);
    printf("A0(nu = %.2f) = %.12f  (DISCRETE.md %.4f, diff %.1e; mpmath diff %.1e)\n", nus[k], A0,
           table[k], A0 - table[k], A0 - mp[k]);
    CHECK(fabs(A0 - table[k]) <= 1e-4);
    CHECK(fabs(A0 - mp[k]) <= 1e-10);
  }
  double A0;
  CHECK(setae_compliance_layer_A0(0.6, &A0) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer_A0(0.3, NULL) == SETAE_ERR_INVALID);
}

/* Thick layer: c -> 1/(pi d) to 1e-6 at H = 1e7 d, and (1 - c pi d)/(d/H) -> A0 at H = 1e4 d
 * (the remainder is O((d/H)^2) relative). */
static void check_thick(void) {
  double nus[] = {0, 0.3, 0.5};
  for (size_t k = 0; k < NELEM(nus); k++) {
    double d = 3e-6, c = NAN, A0 = NAN;
    CHECK(setae_compliance_layer(d, 1e7 * d, nus[k], &c) == SETAE_OK);
    double e = fabs(c * PI * d - 1);
    CHECK(setae_compliance_layer(d, 1e4 * d, nus[k], &c) == SETAE_OK);
    CHECK(setae_compliance_layer_A0(nus[k], &A0) == SETAE_OK);
    double slope = (1 - c * PI * d) / 1e-4;
    printf("thick, nu = %.1f: |c pi d - 1| = %.2e at H = 1e7 d; (1 - c pi d) H/d = %.10f at H = 1e4 d"
           " (A0 %.10f, rel %.1e)\n",
           nus[k], e, slope, A0, fabs(slope - A0) / A0);
    CHECK(e <= 1e-6);
    CHECK(fabs(slope - A0) <= 1e-7 * A0);
  }
}

/* c pi d against mpmath (30 digits, quadrature between J0 zeros of the split form) */
static void check_values(void) {
  double nus[] = {0, 0.3, 0.5};
  double rhos[] = {1e-3, 0.1, 0.5, 1, 3, 10};
  double ref[3][6] = {{0.9987889387512078, 0.87936171731418257, 0.44797490618117696,
                       0.12503044901477849, -0.0053267002493269801, -1.6931357870437874e-6},
                      {0.99862314646209559, 0.86293949431774404, 0.38243687342054969,
                       0.058336107894539881, -0.0043613369101035355, -1.0429752704107666e-5},
                      {0.99822978418440288, 0.82393173506724618, 0.22215060580862931,
                       -0.12569785312588757, -0.050147211831537011, -0.00054585774867038587}};
  double worst = 0;
  for (size_t n = 0; n < NELEM(nus); n++)
    for (size_t r = 0; r < NELEM(rhos); r++) {
      double g = NAN;
      CHECK(setae_compliance_layer_scaled(rhos[r], nus[n], &g) == SETAE_OK);
      double e = fabs(g * PI * rhos[r] - ref[n][r]);
      if (e > worst) worst = e;
    }
  printf("c pi d vs mpmath at rho = d/H in {1e-3 ... 10}, nu in {0, 0.3, 0.5}: max abs err %.2e\n",
         worst);
  CHECK(worst <= 1e-12);
}

/* DISCRETE.md: c(10b)/c_halfspace ~ -0.12 at H = 10b, nu near 1/2; b is the pillar radius, but the
 * point-load kernel depends on d/H only, so this is g(1) pi at nu = 1/2 (mpmath -0.125697853126). */
static void check_sign_change(void) {
  double b = 2.5e-6, c = NAN, cn = NAN;
  CHECK(setae_compliance_layer(10 * b, 10 * b, 0.5, &c) == SETAE_OK);
  double ratio = c / setae_compliance_halfspace(10 * b);
  CHECK(setae_compliance_layer(10 * b, 10 * b, 0.45, &cn) == SETAE_OK);
  printf("sign change: c(10b)/c_halfspace at H = 10b: %.9f (nu = 0.5), %.9f (nu = 0.45)\n", ratio,
         cn / setae_compliance_halfspace(10 * b));
  CHECK(ratio < -0.12 && ratio > -0.13);
  CHECK(fabs(ratio - -0.12569785312588757) <= 1e-12);
  /* the zero crossing, bracketed: positive at d = H/2, negative at d = H */
  double g;
  CHECK(setae_compliance_layer_scaled(0.5, 0.5, &g) == SETAE_OK && g > 0);
}

/* The plane integrals, from c^(q) = 2 K(qH)/q: int c dA = 2 a1 H and int c r^2 dA = -8 a3 H^3.
 * In rho = r/H: H^-1 int c dA = int 2 pi rho g d rho, H^-3 int c r^2 dA = int 2 pi rho^3 g d rho. */
typedef struct {
  double nu;
  int power;
  int failed;
} moment_par;

static double moment_integrand(double rho, void *vp) {
  moment_par *p = vp;
  double g = 0;
  if (setae_compliance_layer_scaled(rho, p->nu, &g) != SETAE_OK) p->failed = 1;
  return 2 * PI * (p->power == 1 ? rho : rho * rho * rho) * g;
}

/* Up to rho = 40 in pieces of width 2: beyond, |2 pi rho^3 g| < 1e-9 (g decays like e^{-0.739 rho}
 * at nu = 1/2, the slowest), and the computed g is at its quadrature noise, ~1e-16 of 1/(pi rho),
 * which an adaptive rule cannot integrate below ~1e-10 absolute (times rho^3 ~ 4e4 there). */
static double moment(double nu, int power) {
  moment_par p = {nu, power, 0};
  gsl_function F = {moment_integrand, &p};
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(100);
  double sum = 0;
  for (int k = 0; k < 40; k += 2) {
    double r = 0, err = 0;
    int st = gsl_integration_qag(&F, k, k + 2, 1e-9, 1e-11, 100, GSL_INTEG_GAUSS21, w, &r, &err);
    if (st != GSL_SUCCESS)
      fprintf(stderr, "moment nu %g power %d [%d, %d]: %s, err %.2e of %.3e\n", nu, power, k, k + 2,
              gsl_strerror(st), err, r);
    CHECK(st == GSL_SUCCESS);
    sum += r;
  }
  gsl_integration_workspace_free(w);
  CHECK(!p.failed);
  return sum;
}

static void check_winkler(void) {
  double nus[] = {0, 0.25, 0.3, 0.45};
  for (size_t k = 0; k < NELEM(nus); k++) {
    double nu = nus[k], I = moment(nu, 1), want = (1 - 2 * nu) / ((1 - nu) * (1 - nu));
    /* w = (p/E*) int c dA for a smooth load p, so k = E* / (int c dA) = E (1-nu)/((1+nu)(1-2nu) H) */
    double E = 1.0, Estar = E / (1 - nu * nu), H = 1.0;
    double kW = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu) * H);
    printf("Winkler, nu = %.2f: int c dA / H = %.12f, want (1-2nu)/(1-nu)^2 = %.12f (rel %.1e);"
           " E*/int c dA = %.10f vs k = %.10f\n",
           nu, I, want, fabs(I - want) / want, Estar / (I * H), kW);
    CHECK(fabs(I - want) <= 1e-8 * want);
    CHECK_CLOSE(Estar / (I * H), kW, 1e-8);
  }
  double I05 = moment(0.5, 1), M05 = moment(0.5, 3), M03 = moment(0.3, 3);
  printf("incompressible: int c dA / H = %.2e (want 0); int c r^2 dA / H^3 = %.10f (want -16/3 ="
         " %.10f); nu = 0.3: %.10f (want -8 a3 = %.10f)\n",
         I05, M05, -16.0 / 3, M03, -8 * a3_of(0.3));
  CHECK(fabs(I05) <= 1e-9);
  CHECK(fabs(M05 - -16.0 / 3) <= 1e-7 * 16 / 3);
  CHECK(fabs(M03 - -8 * a3_of(0.3)) <= 1e-6 * fabs(8 * a3_of(0.3)));
}

/* The cut: exactly 0 beyond SETAE_LAYER_RHO_CUT, and already negligible just inside it. */
static void check_cut(void) {
  double g = NAN;
  CHECK(setae_compliance_layer_scaled(SETAE_LAYER_RHO_CUT * 1.0001, 0.5, &g) == SETAE_OK && g == 0);
  CHECK(setae_compliance_layer_scaled(SETAE_LAYER_RHO_CUT * 0.9999, 0.5, &g) == SETAE_OK);
  double inside = fabs(g * PI * SETAE_LAYER_RHO_CUT);
  CHECK(setae_compliance_layer_scaled(30, 0.5, &g) == SETAE_OK);
  double at30 = g * PI * 30;
  printf("cut: |c pi d| just inside rho = %.0f: %.1e; at rho = 30: %.3e (e^-0.739 rho decay)\n",
         SETAE_LAYER_RHO_CUT, inside, at30);
  CHECK(inside <= 1e-12);
  CHECK(fabs(at30) < 1e-8);
}

static void check_refusals_and_faults(void) {
  double c;
  CHECK(setae_compliance_layer(0, 1, 0.3, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(1, 0, 0.3, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(1, INFINITY, 0.3, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(NAN, 1, 0.3, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(1, 1, -0.1, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(1, 1, NAN, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(1, 1, 0.3, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_layer(1e-300, 1e300, 0.3, &c) == SETAE_ERR_INVALID); /* d/H underflows */
  CHECK(setae_compliance_layer_scaled(-1, 0.3, &c) == SETAE_ERR_INVALID);
  setae_backing_spec none = {SETAE_BACKING_NONE, NAN, NAN}, hs = {SETAE_BACKING_HALFSPACE, NAN, NAN};
  CHECK(setae_compliance_offdiag(&none, 2, &c) == SETAE_OK && c == 0);
  CHECK(setae_compliance_offdiag(&hs, 2, &c) == SETAE_OK && c == 1 / (2 * PI));
  CHECK(setae_compliance_offdiag(&hs, 0, &c) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_offdiag(NULL, 1, &c) == SETAE_ERR_INVALID);
  CHECK(isnan(setae_compliance_halfspace(0)) && isnan(setae_compliance_halfspace(-1)));
  /* a quadrature that fails at its first piece, or at a later one: SETAE_ERR_SOLVER */
  for (long k = 0; k < 64; k += 21) { /* rho = 1: 64 pieces of width 1/2 */
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_GSL, k);
    CHECK(setae_compliance_layer(1, 1, 0.3, &c) == SETAE_ERR_SOLVER);
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_GSL, k);
    CHECK(setae_compliance_layer_A0(0.3, &c) == SETAE_ERR_SOLVER);
  }
  setae_fault_reset();
}

/* The cost of a layer table (printed, not timed): a hexagonal patch of radius 20 s, H = 2 s. */
static void report_table_cost(void) {
  setae_lattice_sites *L = NULL;
  CHECK(setae_lattice_create(SETAE_LATTICE_HEXAGONAL, 1.0, 20.0, &L) == SETAE_OK);
  if (!L) return;
  long i0, i1, j0, j1;
  setae_lattice_bounds(L, &i0, &i1, &j0, &j1);
  size_t nx = (size_t)(2 * (i1 - i0) + 1), ny = (size_t)(2 * (j1 - j0) + 1);
  double *C = malloc(nx * ny * sizeof *C);
  setae_backing_spec bk = {SETAE_BACKING_LAYER, 2.0, 0.45};
  clock_t t0 = clock();
  CHECK(C && setae_lattice_compliance_table(L, 3.0, &bk, i1 - i0, j1 - j0, C) == SETAE_OK);
  double sec = (double)(clock() - t0) / CLOCKS_PER_SEC;
  printf("layer table: N = %zu sites, grid %zu x %zu, %.2f s\n", setae_lattice_n(L), nx, ny, sec);
  free(C);
  setae_lattice_free(&L);
}

int main(void) {
  check_K();
  check_A0();
  check_thick();
  check_values();
  check_sign_change();
  check_winkler();
  check_cut();
  check_refusals_and_faults();
  report_table_cost();
  CHECK_DONE();
}
