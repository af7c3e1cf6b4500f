/* contact_bench.c: cost of the contact solve (setae/contact.h) against N (a program, not a test):
 * a sphere on a square half-space patch of short stiff pillars (c0 = 2/s, i.e. b = s/4), contact
 * radius a = 0.7 x patch radius. Per N: FFT plan time, the CG from a cold start (iterations,
 * products, seconds), the CG warm-started from that solution for the next step (delta + 1 %), and
 * the dense reference up to N_dense. Writes CSV to argv[1] (stdout if absent); argv[2] is the
 * largest N (default 1e6), argv[3] the largest dense N (default 4000). */
#include "setae/contact.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/toeplitz.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec t;
  timespec_get(&t, TIME_UTC);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static setae_toeplitz *plan_of(const setae_lattice_sites *L, double c0) {
  long i0, i1, j0, j1;
  setae_lattice_bounds(L, &i0, &i1, &j0, &j1);
  long dim = i1 - i0, djm = j1 - j0;
  size_t ti = (size_t)(2 * dim + 1), tj = (size_t)(2 * djm + 1);
  double *T = malloc(ti * tj * sizeof *T), *U = malloc(ti * tj * sizeof *U);
  setae_backing_spec bk = {SETAE_BACKING_HALFSPACE, 0, 0};
  setae_toeplitz *C = NULL;
  if (T && U && setae_lattice_compliance_table(L, c0, &bk, dim, djm, T) == SETAE_OK) {
    for (size_t a = 0; a < ti; a++)
      for (size_t b = 0; b < tj; b++) U[a * tj + b] = T[b * ti + a];
    setae_toeplitz_patch tp = {i0, i1, j0, j1, setae_lattice_n(L), setae_lattice_i(L),
                               setae_lattice_j(L)};
    if (setae_toeplitz_create_table(&tp, U, 0, &C) != SETAE_OK) C = NULL;
  }
  free(T);
  free(U);
  return C;
}

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  double nmax = argc > 2 ? atof(argv[2]) : 1e6, ndense = argc > 3 ? atof(argv[3]) : 4000;
  if (!out) return 2;
  fprintf(out, "N,n_contact,plan_s,cg_iter,cg_products,cg_s,warm_iter,warm_s,dense_exch,dense_s,"
               "max_diff_rel\n");
  const double radii[] = {5.5, 9, 12.5, 18, 28, 40, 56, 90, 126, 180, 285, 400, 565};
  for (size_t k = 0; k < sizeof radii / sizeof radii[0]; k++) {
    double rp = radii[k];
    if (3.14159 * rp * rp > 1.05 * nmax) break;
    setae_lattice_sites *L = NULL;
    if (setae_lattice_create(SETAE_LATTICE_SQUARE, 1.0, rp, &L) != SETAE_OK) return 2;
    size_t n = setae_lattice_n(L);
    const double *x = setae_lattice_x(L), *y = setae_lattice_y(L);
    double t0 = now();
    setae_toeplitz *C = plan_of(L, 2.0);
    double tplan = now() - t0;
    double *h = malloc(n * sizeof *h), *P = calloc(n, sizeof *P), *Q = malloc(n * sizeof *Q);
    if (!C || !h || !P || !Q) return 2;
    double a = 0.7 * rp, R = 100 * rp, delta = a * a / R;
    for (size_t j = 0; j < n; j++) h[j] = delta - (x[j] * x[j] + y[j] * y[j]) / (2 * R);
    setae_contact_options o = {1e-10, 0};
    setae_contact_stats s1, s2, s3;
    t0 = now();
    int rc = setae_contact_solve(C, n, 1.0, h, NULL, &o, P, &s1);
    double tcg = now() - t0;
    if (rc != SETAE_OK) fprintf(stderr, "N = %zu: %s\n", n, s1.msg);
    for (size_t j = 0; j < n; j++) h[j] += 0.01 * delta;
    t0 = now();
    rc = setae_contact_solve(C, n, 1.0, h, NULL, &o, P, &s2);
    double twarm = now() - t0;
    if (rc != SETAE_OK) fprintf(stderr, "N = %zu warm: %s\n", n, s2.msg);
    double tden = NAN, diff = NAN;
    s3.iterations = 0;
    if ((double)n <= ndense) {
      t0 = now();
      rc = setae_contact_solve_dense(C, n, 1.0, h, NULL, Q, &s3);
      tden = now() - t0;
      double m = 0, e = 0;
      for (size_t j = 0; j < n; j++) {
        m = fmax(m, fabs(Q[j]));
        e = fmax(e, fabs(P[j] - Q[j]));
      }
      diff = e / m;
    }
    fprintf(out, "%zu,%zu,%.4g,%zu,%zu,%.4g,%zu,%.4g,%zu,%.4g,%.3g\n", n, s2.n_contact, tplan,
            s1.iterations, s1.products, tcg, s2.iterations, twarm, s3.iterations, tden, diff);
    fflush(out);
    free(h);
    free(P);
    free(Q);
    setae_toeplitz_free(&C);
    setae_lattice_free(&L);
  }
  if (out != stdout) fclose(out);
  return 0;
}
