/* test_validation_contact.c: the contact solve (setae/contact.h) at larger N: the FFT-based CG
 * against the dense reference on random gaps over square and hexagonal half-space patches up to
 * N ~ 2000 (with the iteration counts against N), and a sphere on a fine half-space lattice of
 * short stiff pillars against Hertz, Q = (4/3) E* sqrt(R) delta^(3/2), as the spacing/a -> 0. */
#include "check.h"
#include "testkit.h"
#include "setae/contact.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/toeplitz.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  timespec_get(&t, TIME_UTC);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The plan of a lattice patch from the compliance table (lattice.h's layout is dj-major, the
 * plan's di-major: transposed here). */
static setae_toeplitz *plan_of(const setae_lattice_sites *L, double c0, setae_backing type,
                               double H, unsigned flags) {
  long i0, i1, j0, j1;
  setae_lattice_bounds(L, &i0, &i1, &j0, &j1);
  long dim = i1 - i0, djm = j1 - j0;
  size_t ti = (size_t)(2 * dim + 1), tj = (size_t)(2 * djm + 1);
  double *T = xmalloc(ti * tj * sizeof *T), *U = xmalloc(ti * tj * sizeof *U);
  setae_backing_spec bk = {type, H, 0.5};
  if (setae_lattice_compliance_table(L, c0, &bk, dim, djm, T) != SETAE_OK) exit(2);
  for (size_t a = 0; a < ti; a++)
    for (size_t b = 0; b < tj; b++) U[a * tj + b] = T[b * ti + a];
  setae_toeplitz_patch tp = {i0, i1, j0, j1, setae_lattice_n(L), setae_lattice_i(L),
                             setae_lattice_j(L)};
  setae_toeplitz *C = NULL;
  if (setae_toeplitz_create_table(&tp, U, flags, &C) != SETAE_OK) exit(2);
  free(T);
  free(U);
  return C;
}

/* ---- CG (FFT) against the dense reference ------------------------------------------------------ */

static void compare(setae_lattice type, double radius, double tol, double approach, int attach,
                    double H) {
  setae_lattice_sites *L = NULL;
  if (setae_lattice_create(type, 1.0, radius, &L) != SETAE_OK) exit(2);
  size_t n = setae_lattice_n(L);
  const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
  double c0 = 0.6, beta = 1.7;
  setae_backing bt = H > 0 ? SETAE_BACKING_LAYER : SETAE_BACKING_HALFSPACE;
  setae_toeplitz *C = plan_of(L, c0, bt, H, 0);
  double *D = xmalloc(n * n * sizeof *D);
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++)
      D[a * n + b] = a == b ? c0 : 1 / (PI * hypot(x[a] - x[b], y[a] - y[b]));
  if (H > 0 && setae_toeplitz_dense_matrix(C, D) != SETAE_OK) /* the layer: the plan's matrix */
    exit(2);
  double *h = xmalloc(n * sizeof *h), *P = xmalloc(n * sizeof *P), *Q = xmalloc(n * sizeof *Q);
  unsigned char *att = xmalloc(n);
  double R = 2 * radius;
  for (size_t k = 0; k < n; k++) {
    double r2 = x[k] * x[k] + y[k] * y[k];
    h[k] = (approach * radius * radius - r2) / (2 * R) + 0.03 * radius * radius / R * (urand() - 0.5);
    P[k] = 0;
    att[k] = (unsigned char)(attach && urand() < 0.1);
  }
  setae_contact_options o = {tol, 0};
  setae_contact_stats s1, s2;
  double t0 = now();
  int rc = setae_contact_solve(C, n, beta, h, att, &o, P, &s1);
  double t1 = now();
  CHECK(rc == SETAE_OK);
  rc = setae_contact_solve_dense(C, n, beta, h, att, Q, &s2);
  double t2 = now();
  CHECK(rc == SETAE_OK);
  /* complementarity on the matrix built here */
  double hmax = 0, qmax = 0, e = 0, res = 0, rmin = 0, pmin = 0, comp = 0;
  for (size_t k = 0; k < n; k++) {
    hmax = fmax(hmax, fabs(h[k]));
    qmax = fmax(qmax, fabs(Q[k]));
    e = fmax(e, fabs(P[k] - Q[k]));
    if (!att[k]) pmin = fmin(pmin, P[k]);
  }
  for (size_t a = 0; a < n; a++) {
    double s = 0;
    for (size_t b = 0; b < n; b++) s += D[a * n + b] * P[b];
    double r = beta * s - h[a], ap = beta * c0 * P[a];
    if (att[a]) {
      res = fmax(res, fabs(r));
      continue;
    }
    res = fmax(res, fabs(fmin(ap, r)));
    rmin = fmin(rmin, r);
    comp = fmax(comp, fabs(ap * r) / fmax(fmax(ap, fabs(r)), 1e-300));
  }
  res /= hmax;
  CHECK(pmin >= 0);
  CHECK(rmin >= -tol * hmax);
  CHECK(comp <= tol * hmax);
  CHECK(res <= 1.01 * tol);
  CHECK(e <= 100 * tol * qmax);
  CHECK(s1.n_contact == s2.n_contact);
  printf("%s%s n = %5zu: CG %3zu it, %.3f s; dense %zu exch, %.3f s; contact %zu + %zu attached; "
         "residual %.2g, min r/hmax %.2g, |P_cg - P_dense|/max P = %.2g\n",
         type == SETAE_LATTICE_SQUARE ? "square" : "hex   ", H > 0 ? " layer" : "", n, s1.iterations, t1 - t0,
         s2.iterations, t2 - t1, s1.n_contact, s1.n_attached, res, rmin / hmax, e / qmax);
  free(h);
  free(P);
  free(Q);
  free(att);
  free(D);
  setae_toeplitz_free(&C);
  setae_lattice_free(&L);
}

/* ---- Hertz ------------------------------------------------------------------------------------ */

/* A sphere of radius R pressed delta into a square lattice of spacing s = 1 on a half-space
 * (E* = 1, beta = 1), contact radius a = sqrt(R delta); returns sum P / Q_Hertz - 1. */
static double hertz(double a_over_s, double c0, setae_lattice type, size_t *nc, size_t *it) {
  double R = 1000, a = a_over_s, delta = a * a / R;
  setae_lattice_sites *L = NULL;
  if (setae_lattice_create(type, 1.0, 1.4 * a, &L) != SETAE_OK) exit(2);
  size_t n = setae_lattice_n(L);
  const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
  setae_toeplitz *C = plan_of(L, c0, SETAE_BACKING_HALFSPACE, 0, 0);
  double *h = xmalloc(n * sizeof *h), *P = xmalloc(n * sizeof *P);
  for (size_t k = 0; k < n; k++) {
    h[k] = delta - (x[k] * x[k] + y[k] * y[k]) / (2 * R);
    P[k] = 0;
  }
  setae_contact_options o = {1e-10, 0};
  setae_contact_stats st;
  int rc = setae_contact_solve(C, n, 1.0, h, NULL, &o, P, &st);
  CHECK(rc == SETAE_OK);
  double Q = 0;
  for (size_t k = 0; k < n; k++) Q += P[k];
  /* force per pillar = pressure x cell area: sum P approximates the integral of p */
  double QH = 4.0 / 3.0 * sqrt(R) * pow(delta, 1.5);
  *nc = st.n_contact;
  *it = st.iterations;
  free(h);
  free(P);
  setae_toeplitz_free(&C);
  setae_lattice_free(&L);
  return Q / QH - 1;
}

/* Measured: first order in s/a for both self terms (the error halves with s/a), +0.056 s/a with
 * the cell's own self term and -0.35 s/a with c0 = 1/(2b), b = s/4 (the pillar's self compliance
 * replaces the cell's: a local O(s) displacement error over the contact); the first-order
 * Richardson extrapolation 2 e(s) - e(2s) at a/s = 40 is 4e-5 and -1.6e-4 from Hertz. */
static void test_hertz(void) {
  /* c0 of a uniformly loaded square cell at its centre, 4 ln(1 + sqrt 2)/(pi s) (the consistent
   * self term), and c0 = 1/(2b) for pillars of radius b = s/4, lambda_f -> infinity */
  double c_cell = 4 * log(1 + sqrt(2.0)) / PI;
  double cases[2] = {c_cell, 2.0}, bound[2] = {0.1, 0.4};
  const char *names[2] = {"cell self term", "c0 = 1/(2b), b = s/4"};
  double as[4] = {5, 10, 20, 40};
  for (int c = 0; c < 2; c++) {
    double e[4];
    for (int k = 0; k < 4; k++) {
      size_t nc, it;
      e[k] = hertz(as[k], cases[c], SETAE_LATTICE_SQUARE, &nc, &it);
      printf("Hertz, %s: a/s = %4.0f, contact %5zu, CG %3zu it: sum P/Q_H - 1 = %+.5f", names[c],
             as[k], nc, it, e[k]);
      if (k) printf(" (e(2s)/e(s) = %.3f, 2 e(s) - e(2s) = %+.2e)", e[k - 1] / e[k],
                    2 * e[k] - e[k - 1]);
      printf("\n");
      CHECK(fabs(e[k]) <= bound[c] / as[k]);
    }
    CHECK(e[2] / e[3] > 1.8 && e[2] / e[3] < 2.2); /* first order */
    CHECK(fabs(2 * e[3] - e[2]) <= 1e-3);
  }
}

int main(void) {
  rng_state = 0x9E3779B97F4A7C15ull; /* this test's own sequence */
  compare(SETAE_LATTICE_SQUARE, 2.5, 1e-10, 0.5, 0, 0);
  compare(SETAE_LATTICE_HEXAGONAL, 4.5, 1e-10, 0.5, 0, 0);
  compare(SETAE_LATTICE_SQUARE, 9.0, 1e-10, 0.5, 0, 0);
  compare(SETAE_LATTICE_HEXAGONAL, 12.0, 1e-10, 0.5, 0, 0);
  compare(SETAE_LATTICE_SQUARE, 18.0, 1e-10, 0.5, 0, 0);
  compare(SETAE_LATTICE_HEXAGONAL, 24.0, 1e-10, 0.5, 0, 0);
  /* most of the patch in contact, a tenth of the pillars attached (any sign) */
  compare(SETAE_LATTICE_SQUARE, 18.0, 1e-10, 1.2, 1, 0);
  compare(SETAE_LATTICE_HEXAGONAL, 24.0, 1e-8, 1.2, 1, 0);
  compare(SETAE_LATTICE_HEXAGONAL, 24.0, 1e-12, 1.2, 1, 0);
  /* a layer H = 4 s, nu = 1/2: C_jk < 0 beyond d ~ H (not an M-matrix) */
  compare(SETAE_LATTICE_HEXAGONAL, 16.0, 1e-10, 0.4, 0, 4.0);
  compare(SETAE_LATTICE_SQUARE, 16.0, 1e-10, 0.4, 1, 4.0);
  test_hertz();
  CHECK_DONE();
}
