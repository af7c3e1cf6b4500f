/* test_validation_interconversion.c: the library's relaxation-to-creep conversion (setae/material.h:
 * a bracketing root solver per interval of the secular function, residues for the weights)
 * against the reference's own (setae/reference.h: Jacobi eigenvalues of the symmetric pencil of the
 * Maxwell arms, weights from the eigenvectors), and both against closed forms (issue 9, item 21).
 *
 * Closed forms: the standard solid, Psi = 1 + g e^(-t/tau), has theta = tau (1 + g) = tau/rho and
 * h = 1 - rho; two terms give the 2x2 pencil, whose eigenvalues are lambda_+- =
 * (tr +- sqrt((a11 - a22)^2 + 4 a12^2))/2 with lambda_- = det/lambda_+ (no cancellation), and
 * det = rho/(tau_1 tau_2), tr = ((1 + g2)/tau_1 + (1 + g1)/tau_2) rho.
 *
 * Tolerances follow the conditioning. The eigenvalues of A = diag(1/tau) - u u^T are determined
 * to a relative n eps kappa by the entries (kappa <= 1/rho, the condition of the scaled matrix
 * I - z z^T), which Jacobi attains; the library's roots are of order eps. So theta agrees to
 * TOL_THETA = 8 n eps/rho. A weight h_k is a squared projection, (u^T v_k)^2, whose eigenvector
 * error is eps kappa over the relative gap to the neighbouring eigenvalues; the tests bound
 * the absolute error, relative to sum h = 1 - rho, by the same 8 n eps/rho, and the creep
 * function Phi(t) = 1 - sum h e^(-t/theta), whose error is at most sum |dh| + sum h |dtheta|/theta
 * (t/theta e^(-t/theta) <= 1/e), by 2 (1 - rho) TOL_THETA. Weights far above the rounding of the
 * others (h_k > 1e-8 (1 - rho)) must also agree in relative terms, to 1e4 TOL_THETA.
 * A third check depends on neither conversion: s Psi^(s) s Phi^(s) = 1 for s > 0. For large s,
 * s Phi^ -> Phi(0+) = 1 - sum h = rho is a difference of O(1) weights whose absolute errors are
 * of order TOL_THETA, so the product is accurate to TOL_THETA/rho, the tolerance used.
 *
 * The checks can fail: the test perturbs one g of the 20-term spectrum by 1e-9 relative and
 * requires the comparison to see the change (theta or Phi beyond tolerance). */
#include <float.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/reference.h"

enum { NMAX = 64 };

typedef struct {
  double theta, h, phi, h_rel; /* worst: relative theta, |dh|/(1-rho), |dPhi|/(1-rho), relative h */
  double lap, lap_lib;         /* max |s Psi^ s Phi^ - 1| over s > 0: reference, library */
} diff_t;

/* Phi(t) = rho + sum h (1 - e^(-t/theta)) */
static double phi_of(size_t n, const double *th, const double *h, double rho, double t) {
  double s = rho;
  for (size_t k = 0; k < n; k++) s -= h[k] * expm1(-t / th[k]);
  return s;
}

/* library against reference for the spectrum (g, tau); prints and returns the worst differences */
static diff_t compare(const char *name, size_t n, const double *g, const double *tau, int verbose) {
  diff_t d = {0, 0, 0, 0, 0, 0};
  setae_material *m = NULL;
  double th[NMAX], h[NMAX], rho = NAN;
  CHECK(setae_material_create_prony(n, g, tau, &m) == SETAE_OK);
  CHECK(setae_reference_creep_spectrum(n, g, tau, th, h, &rho) == SETAE_OK);
  if (!m) return (diff_t){1, 1, 1, 1, 1, 1};
  CHECK(setae_material_nterms(m) == n); /* distinct taus here: nothing merged */
  const double *lt = setae_material_theta(m), *lh = setae_material_h(m);
  CHECK_CLOSE(setae_material_rho(m), rho, 4 * DBL_EPSILON);
  const double c = 1 - rho;
  double tmin = INFINITY, tmax = 0, hs = 0;
  for (size_t k = 0; k < n && k < setae_material_nterms(m); k++) {
    d.theta = fmax(d.theta, fabs(lt[k] - th[k]) / th[k]);
    d.h = fmax(d.h, fabs(lh[k] - h[k]) / c);
    if (h[k] > 1e-8 * c) d.h_rel = fmax(d.h_rel, fabs(lh[k] - h[k]) / h[k]);
    tmin = fmin(tmin, th[k]);
    tmax = fmax(tmax, th[k]);
    hs += h[k];
  }
  CHECK_CLOSE(hs, c, 8 * (double)n * DBL_EPSILON / rho); /* sum h = 1 - rho */
  /* a third check, independent of both: s Psi^(s) * s Phi^(s) = 1 on the real axis s > 0 */
  double lap = 0, lap_lib = 0;
  for (double sv = 1e-3 / tmax; sv <= 1e3 / tmin; sv *= 1.25) {
    double a = 1, b = 1, bl = 1;
    for (size_t i = 0; i < n; i++) a += g[i] * sv * tau[i] / (1 + sv * tau[i]);
    for (size_t k = 0; k < n; k++) b -= h[k] * sv * th[k] / (1 + sv * th[k]);
    for (size_t k = 0; k < n; k++) bl -= lh[k] * sv * lt[k] / (1 + sv * lt[k]);
    lap = fmax(lap, fabs(a * b - 1));
    lap_lib = fmax(lap_lib, fabs(a * bl - 1));
  }
  d.lap = lap;
  d.lap_lib = lap_lib;
  for (double t = tmin * 1e-3; t <= tmax * 1e3; t *= 1.25) {
    const double a = setae_material_creep(m, t), b = phi_of(n, th, h, rho, t);
    d.phi = fmax(d.phi, fabs(a - b) / c);
  }
  if (verbose)
    printf("%-34s n = %2zu rho = %-9.3g theta %.2e  h %.2e (rel. %.2e)  Phi %.2e  [tol %.1e]  "
           "Laplace: ref %.1e lib %.1e [tol %.1e]\n",
           name, n, rho, d.theta, d.h, d.h_rel, d.phi, 8 * (double)n * DBL_EPSILON / rho, d.lap, d.lap_lib,
           8 * (double)n * DBL_EPSILON / (rho * rho));
  setae_material_free(&m);
  return d;
}

static void check_pair(const char *name, size_t n, const double *g, const double *tau) {
  double G = 0;
  for (size_t i = 0; i < n; i++) G += g[i];
  const double rho = 1 / (1 + G), tol = 8 * (double)n * DBL_EPSILON / rho;
  diff_t d = compare(name, n, g, tau, 1);
  CHECK(d.theta <= tol);
  CHECK(d.h <= tol);
  CHECK(d.phi <= 2 * tol);
  CHECK(d.h_rel <= 1e4 * tol);
  CHECK(d.lap <= tol / rho);
  CHECK(d.lap_lib <= tol / rho);
}

/* ---- closed forms ---------------------------------------------------------------------------- */

static void standard_solids(void) {
  const double rhos[] = {1e-4, 1e-3, 0.1, 0.25, 0.5, 0.9, 0.999};
  const double taus[] = {1e-8, 1, 1e8};
  double worst_t = 0, worst_h = 0, worst_lib = 0;
  for (size_t i = 0; i < sizeof rhos / sizeof *rhos; i++)
    for (size_t j = 0; j < 3; j++) {
      const double g = (1 - rhos[i]) / rhos[i], tau = taus[j];
      double th, h, rho;
      CHECK(setae_reference_creep_spectrum(1, &g, &tau, &th, &h, &rho) == SETAE_OK);
      const double hx = g / (1 + g); /* 1 - rho of this g, without the cancellation */
      CHECK_CLOSE(rho, 1 / (1 + g), DBL_EPSILON);
      worst_t = fmax(worst_t, fabs(th - tau * (1 + g)) / (tau * (1 + g)));
      worst_h = fmax(worst_h, fabs(h - hx) / hx);
      setae_material *m = NULL;
      CHECK(setae_material_create_prony(1, &g, &tau, &m) == SETAE_OK);
      if (m) {
        worst_lib = fmax(worst_lib, fabs(setae_material_theta(m)[0] - tau * (1 + g)) / (tau * (1 + g)));
        worst_lib = fmax(worst_lib, fabs(setae_material_h(m)[0] - hx) / hx);
      }
      setae_material_free(&m);
    }
  printf("standard solid, closed form theta = tau/rho, h = 1 - rho: reference %.2e / %.2e, library %.2e\n",
         worst_t, worst_h, worst_lib);
  CHECK(worst_t <= 4 * DBL_EPSILON);
  CHECK(worst_h <= 4 * DBL_EPSILON);
  CHECK(worst_lib <= 4 * DBL_EPSILON);
}

/* two terms: eigenvalues of the 2x2 pencil in closed form */
static void two_terms(void) {
  const double cases[][4] = {{1, 1, 1, 1e-3}, {9, 10, 0.5, 1e-6}, {1e-12, 1, 5, 1e-4},
                             {3, 1e4, 2, 1e-8}, {0.3, 2, 0.2, 1.999}};
  double worst = 0;
  for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
    const double g[2] = {cases[c][0], cases[c][2]}, tau[2] = {cases[c][1], cases[c][3]};
    const double G = g[0] + g[1], rho = 1 / (1 + G);
    const double a11 = (1 + g[1]) * rho / tau[0], a22 = (1 + g[0]) * rho / tau[1];
    const double a12 = -sqrt(g[0] * g[1] * rho * rho / (tau[0] * tau[1]));
    const double lp = 0.5 * (a11 + a22 + sqrt((a11 - a22) * (a11 - a22) + 4 * a12 * a12));
    const double lm = rho / (tau[0] * tau[1]) / lp;
    double th[2], h[2], r;
    CHECK(setae_reference_creep_spectrum(2, g, tau, th, h, &r) == SETAE_OK);
    setae_material *m = NULL;
    CHECK(setae_material_create_prony(2, g, tau, &m) == SETAE_OK);
    if (!m) continue;
    const double want[2] = {1 / lm, 1 / lp};
    for (int k = 0; k < 2; k++) {
      worst = fmax(worst, fabs(th[k] - want[k]) / want[k]);
      worst = fmax(worst, fabs(setae_material_theta(m)[k] - want[k]) / want[k]);
    }
    setae_material_free(&m);
  }
  printf("two terms, closed-form eigenvalues of the 2x2 pencil: worst relative theta error %.2e\n", worst);
  CHECK(worst <= 16 * DBL_EPSILON * 1e3); /* kappa <= 1/rho, rho >= 1e-3 in these cases */
}

/* ---- broad spectra --------------------------------------------------------------------------- */

static void material_files(void) {
  char dir[4096];
  snprintf(dir, sizeof dir, "%s", __FILE__);
  char *slash = strrchr(dir, '/');
  if (!slash) return;
  const char *files[] = {"standard_solid", "pdms_8term", "acrylic_psa_10term", "broad_20term"};
  for (size_t f = 0; f < 4; f++) {
    snprintf(slash, sizeof dir - (size_t)(slash - dir), "/../models/materials/%s.ini", files[f]);
    setae_material *m = NULL;
    char err[512];
    const int st = setae_material_load(dir, &m, err, sizeof err);
    CHECK(st == SETAE_OK);
    if (st) {
      fprintf(stderr, "%s\n", err);
      continue;
    }
    const size_t n = setae_material_nterms(m);
    double g[NMAX], tau[NMAX];
    memcpy(g, setae_material_g(m), n * sizeof *g);
    memcpy(tau, setae_material_tau(m), n * sizeof *tau);
    setae_material_free(&m);
    check_pair(files[f], n, g, tau);
  }
}

static void synthetic(void) {
  double g[NMAX], tau[NMAX];
  /* 15 decades, 31 terms, power-law weights */
  for (int i = 0; i < 31; i++) {
    tau[i] = pow(10, -9 + 0.5 * i);
    g[i] = 3 * pow(tau[i], -0.25);
  }
  check_pair("15 decades, 31 terms", 31, g, tau);
  /* tiny weights between ordinary ones */
  for (int i = 0; i < 12; i++) {
    tau[i] = pow(10, -6 + i);
    g[i] = i % 3 == 1 ? 1e-12 : (i % 3 == 2 ? 1e-9 : 2.0);
  }
  check_pair("tiny g 1e-12 and 1e-9, 12 decades", 12, g, tau);
  /* near-coincident relaxation times */
  const double tc[] = {10, 10 * (1 + 1e-6), 1, 1 + 1e-9, 1e-3};
  const double gc[] = {0.5, 0.7, 1.0, 1e-3, 4.0};
  check_pair("near-coincident tau (1e-6, 1e-9)", 5, gc, tc);
  /* a very soft solid, rho ~ 1e-5 */
  for (int i = 0; i < 10; i++) {
    tau[i] = pow(10, -4 + i);
    g[i] = 1e4 * pow(tau[i], -0.1) / 4;
  }
  check_pair("glassy/rubbery 1e5, 10 terms", 10, g, tau);
  /* 20 decades, 1e-10 .. 1e10 s */
  for (int i = 0; i < 21; i++) {
    tau[i] = pow(10, -10 + i);
    g[i] = 0.5;
  }
  check_pair("20 decades, 21 equal weights", 21, g, tau);
}

/* the comparison sees a 1e-9 change of one weight */
static void can_fail(void) {
  double g[20], tau[20];
  for (int i = 0; i < 20; i++) {
    tau[i] = 1e-8 * pow(1e12, i / 19.0);
    g[i] = 35.0084 * pow(tau[i] / 1e-8, -0.3);
  }
  setae_material *m = NULL;
  CHECK(setae_material_create_prony(20, g, tau, &m) == SETAE_OK);
  if (!m) return;
  double th[20], h[20], rho;
  g[7] *= 1 + 1e-9;
  CHECK(setae_reference_creep_spectrum(20, g, tau, th, h, &rho) == SETAE_OK);
  double dt = 0, dphi = 0;
  for (int k = 0; k < 20; k++) dt = fmax(dt, fabs(setae_material_theta(m)[k] - th[k]) / th[k]);
  for (double t = 1e-9; t < 1e6; t *= 1.25)
    dphi = fmax(dphi, fabs(setae_material_creep(m, t) - phi_of(20, th, h, rho, t)));
  const double tol = 8 * 20 * DBL_EPSILON / rho;
  printf("a 1e-9 change of g_8 shows as theta %.2e, Phi %.2e against the tolerance %.2e\n", dt, dphi, tol);
  CHECK(dt > tol || dphi > 2 * tol * (1 - rho));
  setae_material_free(&m);
}

int main(void) {
  gsl_set_error_handler_off();
  standard_solids();
  two_terms();
  material_files();
  synthetic();
  can_fail();
  /* bad input is refused */
  double th, h, rho, gb = -1, tb = 1;
  CHECK(setae_reference_creep_spectrum(1, &gb, &tb, &th, &h, &rho) == SETAE_ERR_INVALID);
  CHECK_DONE();
}
