/* nnls.c: Lawson-Hanson non-negative least squares on GSL's Householder QR (setae/fit.h). */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "util/fault.h"

/* a GSL allocation through the fault-injection site of allocations (util/fault.h) */
#define FIT_GSL_ALLOC(call) (setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : (call))
#include "util/numerics.h"

/* z = argmin ||A_P z - b|| over the passive columns P (np of them, np <= m), other z_j = 0.
 * SETAE_OK, SETAE_ERR_NOMEM or SETAE_ERR_SOLVER. */
static int passive_solve(size_t m, size_t n, const double A[], const double b[],
                         const size_t P[], size_t np, double z[]) {
  gsl_matrix *Q = FIT_GSL_ALLOC(gsl_matrix_alloc(m, np));
  gsl_vector *tau = FIT_GSL_ALLOC(gsl_vector_alloc(np < m ? np : m));
  gsl_vector *bv = FIT_GSL_ALLOC(gsl_vector_alloc(m));
  gsl_vector *xv = FIT_GSL_ALLOC(gsl_vector_alloc(np));
  gsl_vector *res = FIT_GSL_ALLOC(gsl_vector_alloc(m));
  int st = Q && tau && bv && xv && res ? SETAE_OK : SETAE_ERR_NOMEM;
  if (!st) {
    for (size_t i = 0; i < m; i++) {
      gsl_vector_set(bv, i, b[i]);
      for (size_t k = 0; k < np; k++) gsl_matrix_set(Q, i, k, A[i * n + P[k]]);
    }
    if (setae_fault_fire(SETAE_FAULT_GSL) || gsl_linalg_QR_decomp(Q, tau) != GSL_SUCCESS ||
        gsl_linalg_QR_lssolve(Q, tau, bv, xv, res) != GSL_SUCCESS)
      st = SETAE_ERR_SOLVER;
  }
  if (!st) {
    for (size_t j = 0; j < n; j++) z[j] = 0;
    for (size_t k = 0; k < np; k++) {
      double v = gsl_vector_get(xv, k);
      if (!isfinite(v)) st = SETAE_ERR_SOLVER;
      z[P[k]] = v;
    }
  }
  gsl_matrix_free(Q);
  gsl_vector_free(tau);
  gsl_vector_free(bv);
  gsl_vector_free(xv);
  gsl_vector_free(res);
  return st;
}

/* w = A^T (b - A x); returns ||b - A x|| */
static double gradient(size_t m, size_t n, const double A[], const double b[], const double x[],
                       double r[], double w[]) {
  double s = 0;
  for (size_t i = 0; i < m; i++) {
    double v = b[i];
    for (size_t j = 0; j < n; j++) v -= A[i * n + j] * x[j];
    r[i] = v;
    s += v * v;
  }
  for (size_t j = 0; j < n; j++) {
    double v = 0;
    for (size_t i = 0; i < m; i++) v += A[i * n + j] * r[i];
    w[j] = v;
  }
  return sqrt(s);
}

/* See setae/fit.h. Notation of Lawson & Hanson (1974), ch. 23: P the passive set (x_j free,
 * kept > 0), Z the active set (x_j = 0); steps numbered as there. */
int setae_fit_nnls(size_t m, size_t n, const double A[], const double b[], double x[],
                   double *resnorm) {
  setae_numerics_init();
  if (!m || !n || !A || !b || !x) return SETAE_ERR_INVALID;
  double anorm = 0; /* max column 1-norm, for the tolerance */
  for (size_t j = 0; j < n; j++) {
    double c = 0;
    for (size_t i = 0; i < m; i++) {
      if (!isfinite(A[i * n + j])) return SETAE_ERR_INVALID;
      c += fabs(A[i * n + j]);
    }
    if (c > anorm) anorm = c;
  }
  double bnorm = 0;
  for (size_t i = 0; i < m; i++) {
    if (!isfinite(b[i])) return SETAE_ERR_INVALID;
    bnorm += fabs(b[i]);
  }
  double *w = setae_malloc(n * sizeof *w), *z = setae_malloc(n * sizeof *z);
  double *r = setae_malloc(m * sizeof *r);
  size_t *P = setae_malloc(n * sizeof *P);
  unsigned char *inP = setae_calloc(n, 1);
  int st = w && z && r && P && inP ? SETAE_OK : SETAE_ERR_NOMEM;
  const double tol = 10 * DBL_EPSILON * anorm * (bnorm > 0 ? bnorm : 1) * (double)(m > n ? m : n);
  size_t np = 0, outer = 0;
  if (!st) {
    for (size_t j = 0; j < n; j++) x[j] = 0; /* step 1 */
    for (;;) {
      gradient(m, n, A, b, x, r, w); /* step 2 */
      size_t t = n;                  /* steps 3-4: the largest w_j, j in Z */
      for (size_t j = 0; j < n; j++)
        if (!inP[j] && w[j] > tol && (t == n || w[j] > w[t])) t = j;
      if (t == n || np >= m) break; /* Kuhn-Tucker conditions hold (or P is full) */
      if (++outer > 3 * n) {
        st = SETAE_ERR_SOLVER;
        break;
      }
      inP[t] = 1; /* step 5 */
      P[np++] = t;
      for (;;) {
        if ((st = passive_solve(m, n, A, b, P, np, z))) break; /* step 6 */
        int feasible = 1;
        for (size_t k = 0; k < np; k++)
          if (z[P[k]] <= 0) feasible = 0;
        if (feasible) { /* step 7 */
          memcpy(x, z, n * sizeof *x);
          break;
        }
        double alpha = 1; /* steps 8-9: back to the boundary */
        for (size_t k = 0; k < np; k++) {
          size_t j = P[k];
          if (z[j] <= 0) {
            double a = x[j] / (x[j] - z[j]);
            if (a < alpha) alpha = a;
          }
        }
        for (size_t j = 0; j < n; j++) x[j] += alpha * (z[j] - x[j]);
        size_t keep = 0; /* step 11: the variables at zero go back to Z */
        for (size_t k = 0; k < np; k++) {
          size_t j = P[k];
          if (x[j] <= tol * DBL_EPSILON || (z[j] <= 0 && x[j] <= 0)) {
            x[j] = 0;
            inP[j] = 0;
          } else {
            P[keep++] = j;
          }
        }
        if (keep == np) { /* rounding: force the variable that limited alpha out */
          size_t kmin = 0;
          for (size_t k = 1; k < np; k++)
            if (x[P[k]] < x[P[kmin]]) kmin = k;
          x[P[kmin]] = 0;
          inP[P[kmin]] = 0;
          P[kmin] = P[--keep];
        }
        np = keep;
        if (np == 0) break;
      }
      if (st) break;
    }
  }
  if (!st && resnorm) *resnorm = gradient(m, n, A, b, x, r, w);
  free(w);
  free(z);
  free(r);
  free(P);
  free(inP);
  return st;
}
