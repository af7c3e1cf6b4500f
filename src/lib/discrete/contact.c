/* contact.c: the contact solve of one time level of the pillar array (setae/contact.h): the
 * Polonsky-Keer constrained CG (matrix-free) and the dense block principal pivoting reference. */
#include "setae/contact.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "util/fault.h"
#include "util/numerics.h"

/* The exchanges the dense solver allows before it gives up (finite, but Murty's rule may be slow). */
#define CT_DENSE_CAP(n) (10 * (n) + 100)
/* Sign tolerance of the dense solver, relative to the scale (max|h|, max|h|/(beta c0)). */
#define CT_DENSE_TOL 1e-12

static void ct_msg(setae_contact_stats *st, const char *fmt, ...) {
  if (!st) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(st->msg, sizeof st->msg, fmt, ap);
  va_end(ap);
}

static int ct_att(const unsigned char *att, size_t j) { return att != NULL && att[j] != 0; }

/* Common checks. On success *a0 = beta c0 and *hmax = max|h_j|. */
static int ct_begin(setae_toeplitz *C, size_t n, double beta, const double h[],
                    const unsigned char att[], const double P[], setae_contact_stats *st,
                    double *a0, double *hmax) {
  if (st) {
    memset(st, 0, sizeof *st);
    st->p_min_attached = INFINITY;
  }
  if (!C || !h || !P) {
    ct_msg(st, "NULL plan, gap or force array");
    return SETAE_ERR_INVALID;
  }
  if (n == 0 || n != setae_toeplitz_nsites(C)) {
    ct_msg(st, "n = %zu but the plan has %zu sites", n, setae_toeplitz_nsites(C));
    return SETAE_ERR_INVALID;
  }
  if (!isfinite(beta) || !(beta > 0)) {
    ct_msg(st, "beta = %g is not finite and > 0", beta);
    return SETAE_ERR_INVALID;
  }
  double c0 = setae_toeplitz_kernel(C, 0, 0);
  if (!(c0 > 0) || !isfinite(beta * c0)) {
    ct_msg(st, "the diagonal compliance c0 = %g is not > 0", c0);
    return SETAE_ERR_INVALID;
  }
  double m = 0;
  for (size_t j = 0; j < n; j++) {
    if (!isfinite(h[j]) || !isfinite(P[j])) {
      ct_msg(st, "pillar %zu: gap %g or force %g not finite", j, h[j], P[j]);
      return SETAE_ERR_INVALID;
    }
    if (fabs(h[j]) > m) m = fabs(h[j]);
  }
  if (st)
    for (size_t j = 0; j < n; j++) st->n_attached += (size_t)ct_att(att, j);
  *a0 = beta * c0;
  *hmax = m;
  return SETAE_OK;
}

/* max_j |phi_j| / hmax (setae/contact.h); hmax > 0. NaN propagates. */
static double ct_residual(size_t n, double a0, double hmax, const unsigned char att[],
                          const double P[], const double r[]) {
  double m = 0;
  for (size_t j = 0; j < n; j++) {
    double phi = ct_att(att, j) ? r[j] : fmin(a0 * P[j], r[j]);
    double a = fabs(phi);
    if (!(a <= m)) m = a; /* NaN wins */
  }
  return m / hmax;
}

static void ct_finish(setae_contact_stats *st, size_t n, const unsigned char att[],
                      const double P[], double res) {
  if (!st) return;
  st->residual = res;
  st->n_contact = 0;
  st->p_min_attached = INFINITY;
  for (size_t j = 0; j < n; j++) {
    if (ct_att(att, j)) {
      if (P[j] < st->p_min_attached) st->p_min_attached = P[j];
    } else if (P[j] > 0) {
      st->n_contact++;
    }
  }
}

/* y = beta C x - h (h may be NULL: y = beta C x) */
static int ct_product(setae_toeplitz *C, size_t n, double beta, const double x[], const double h[],
                      double y[], setae_contact_stats *st) {
  int rc = setae_toeplitz_apply(C, x, y);
  if (rc != SETAE_OK) return rc;
  if (st) st->products++;
  for (size_t j = 0; j < n; j++) y[j] = beta * y[j] - (h ? h[j] : 0.0);
  return SETAE_OK;
}

int setae_contact_gap(setae_toeplitz *C, size_t n, double beta, const double h[],
                      const unsigned char attached[], const double P[], double r[],
                      double *res) {
  setae_numerics_init();
  double a0, hmax;
  int rc = ct_begin(C, n, beta, h, attached, P, NULL, &a0, &hmax);
  if (rc != SETAE_OK) return rc;
  if (!r) return SETAE_ERR_INVALID;
  rc = ct_product(C, n, beta, P, h, r, NULL);
  if (rc != SETAE_OK) return rc;
  if (res) {
    if (hmax > 0) {
      *res = ct_residual(n, a0, hmax, attached, P, r);
    } else {
      double m = 0; /* h = 0: the residual relative to 1 length unit */
      for (size_t j = 0; j < n; j++) {
        double phi = ct_att(attached, j) ? r[j] : fmin(a0 * P[j], r[j]);
        m = fmax(m, fabs(phi));
      }
      *res = m;
    }
  }
  return SETAE_OK;
}

/* ---- Polonsky-Keer constrained conjugate gradient ------------------------------------------- */

int setae_contact_solve(setae_toeplitz *C, size_t n, double beta, const double h[],
                        const unsigned char att[], const setae_contact_options *opt, double P[],
                        setae_contact_stats *st) {
  setae_numerics_init();
  double a0, hmax;
  int rc = ct_begin(C, n, beta, h, att, P, st, &a0, &hmax);
  if (rc != SETAE_OK) return rc;
  if (!opt || !(opt->tol > 0 && opt->tol < 1)) {
    ct_msg(st, "tolerance not in (0, 1)");
    return SETAE_ERR_INVALID;
  }
  size_t cap = opt->max_iter ? opt->max_iter : 10 * n + 100;
  if (hmax == 0) { /* the unique solution is P = 0 */
    for (size_t j = 0; j < n; j++) P[j] = 0;
    ct_finish(st, n, att, P, 0);
    return SETAE_OK;
  }

  double *w = setae_malloc(3 * n * sizeof *w);
  if (!w) {
    ct_msg(st, "out of memory (%zu pillars)", n);
    return SETAE_ERR_NOMEM;
  }
  double *r = w, *t = w + n, *q = w + 2 * n;
  memset(t, 0, n * sizeof *t); /* 0 * t must be 0 in the first (unconjugated) direction */

  /* the warm start, projected; an all-zero P starts from the uncoupled solution */
  int any = 0;
  for (size_t j = 0; j < n; j++) {
    if (!ct_att(att, j) && P[j] < 0) P[j] = 0;
    any |= P[j] != 0;
  }
  if (!any)
    for (size_t j = 0; j < n; j++) P[j] = ct_att(att, j) ? h[j] / a0 : fmax(0.0, h[j]) / a0;

  rc = ct_product(C, n, beta, P, h, r, st);
  double G_old = 1, res = NAN;
  int delta = 0;
  size_t it = 0;
  for (; rc == SETAE_OK; it++) {
    res = ct_residual(n, a0, hmax, att, P, r);
    if (!isfinite(res)) {
      ct_msg(st, "non-finite residual at iteration %zu", it);
      rc = SETAE_ERR_SOLVER;
      break;
    }
    if (res <= opt->tol) break;
    if (it >= cap) {
      ct_msg(st, "not converged: residual %.3g > tol %.3g after %zu iterations", res, opt->tol,
             it);
      rc = SETAE_ERR_SOLVER;
      break;
    }
    /* the contact set I_c = attached or P_j > 0, and G = sum over I_c of r_j^2 */
    double G = 0;
    size_t nc = 0;
    for (size_t j = 0; j < n; j++)
      if (ct_att(att, j) || P[j] > 0) {
        G += r[j] * r[j];
        nc++;
      }
    if (nc == 0 || G == 0) {
      /* no direction on the contact set (empty, or at equilibrium while free pillars overlap):
       * the overlapping pillars enter with their uncoupled force, and the conjugation restarts */
      for (size_t j = 0; j < n; j++)
        if (!ct_att(att, j) && !(P[j] > 0) && r[j] < 0) P[j] = -r[j] / a0;
      delta = 0;
    } else {
      double ratio = delta ? G / G_old : 0;
      for (size_t j = 0; j < n; j++)
        t[j] = (ct_att(att, j) || P[j] > 0) ? r[j] + ratio * t[j] : 0;
      G_old = G;
      rc = ct_product(C, n, beta, t, NULL, q, st);
      if (rc != SETAE_OK) break;
      double num = 0, den = 0;
      for (size_t j = 0; j < n; j++)
        if (t[j] != 0) {
          num += r[j] * t[j];
          den += q[j] * t[j];
        }
      if (!(den > 0)) {
        ct_msg(st, "C is not positive definite: t.Ct = %.3g <= 0 at iteration %zu", den, it);
        rc = SETAE_ERR_SOLVER;
        break;
      }
      double tau = num / den;
      size_t entered = 0;
      for (size_t j = 0; j < n; j++) {
        if (ct_att(att, j)) {
          P[j] -= tau * t[j];
        } else if (P[j] > 0) {
          P[j] -= tau * t[j];
          if (P[j] < 0) P[j] = 0;
        } else if (r[j] < 0) {
          P[j] = -tau * r[j];
          entered++;
        }
      }
      delta = entered == 0;
    }
    rc = ct_product(C, n, beta, P, h, r, st);
  }
  if (st) st->iterations = it;
  ct_finish(st, n, att, P, res);
  free(w);
  return rc;
}

/* ---- dense block principal pivoting (the reference) ------------------------------------------ */

int setae_contact_solve_dense(setae_toeplitz *C, size_t n, double beta, const double h[],
                              const unsigned char att[], double P[], setae_contact_stats *st) {
  setae_numerics_init();
  double a0, hmax;
  if (!P) {
    if (st) {
      memset(st, 0, sizeof *st);
      ct_msg(st, "NULL force array");
    }
    return SETAE_ERR_INVALID;
  }
  /* P is output only: check the rest with h in its place */
  int rc = ct_begin(C, n, beta, h, att, h ? h : P, st, &a0, &hmax);
  if (rc != SETAE_OK) return rc;
  if (n > SETAE_TOEPLITZ_DENSE_MAX) {
    ct_msg(st, "n = %zu exceeds the dense limit %u", n, SETAE_TOEPLITZ_DENSE_MAX);
    return SETAE_ERR_UNSUPPORTED;
  }
  if (hmax == 0) {
    for (size_t j = 0; j < n; j++) P[j] = 0;
    ct_finish(st, n, att, P, 0);
    return SETAE_OK;
  }
  double *A = setae_malloc(n * n * sizeof *A);
  double *M = setae_malloc(n * n * sizeof *M);
  double *x = setae_malloc(3 * n * sizeof *x);
  size_t *S = setae_malloc(n * sizeof *S);
  unsigned char *in = setae_malloc(n);
  if (!A || !M || !x || !S || !in) {
    free(A);
    free(M);
    free(x);
    free(S);
    free(in);
    ct_msg(st, "out of memory (%zu pillars, dense)", n);
    return SETAE_ERR_NOMEM;
  }
  double *r = x + n, *b = x + 2 * n;
  rc = setae_toeplitz_dense_matrix(C, A);
  for (size_t k = 0; rc == SETAE_OK && k < n * n; k++) A[k] *= beta;
  for (size_t j = 0; j < n; j++) in[j] = (unsigned char)(ct_att(att, j) || h[j] > 0);

  double tolr = CT_DENSE_TOL * hmax, tolp = CT_DENSE_TOL * hmax / a0;
  size_t best = n + 1, exch = 0, cap = CT_DENSE_CAP(n);
  int backup = 3;
  for (; rc == SETAE_OK; exch++) {
    if (exch > cap) {
      ct_msg(st, "principal pivoting did not terminate in %zu exchanges", cap);
      rc = SETAE_ERR_SOLVER;
      break;
    }
    /* solve A_SS P_S = h_S */
    size_t m = 0;
    for (size_t j = 0; j < n; j++)
      if (in[j]) S[m++] = j;
    for (size_t j = 0; j < n; j++) P[j] = 0;
    if (m > 0) {
      for (size_t a = 0; a < m; a++) {
        const double *row = A + S[a] * n;
        for (size_t c = 0; c < m; c++) M[a * m + c] = row[S[c]];
        b[a] = h[S[a]];
      }
      gsl_matrix_view Mv = gsl_matrix_view_array(M, m, m);
      gsl_vector_view bv = gsl_vector_view_array(b, m);
      int gs = gsl_linalg_cholesky_decomp1(&Mv.matrix);
      if (gs == GSL_SUCCESS) gs = gsl_linalg_cholesky_svx(&Mv.matrix, &bv.vector);
      if (gs != GSL_SUCCESS) {
        ct_msg(st, "C is not positive definite: Cholesky of %zu contact pillars failed (%s)", m,
               gsl_strerror(gs));
        rc = SETAE_ERR_SOLVER;
        break;
      }
      for (size_t a = 0; a < m; a++) P[S[a]] = b[a];
    }
    /* r = A P - h over the sites, from the columns of S */
    for (size_t j = 0; j < n; j++) {
      const double *row = A + j * n;
      double s = 0;
      for (size_t a = 0; a < m; a++) s += row[S[a]] * P[S[a]];
      r[j] = s - h[j];
    }
    /* the infeasible pillars */
    size_t ninf = 0, last = 0;
    for (size_t j = 0; j < n; j++) {
      if (ct_att(att, j)) continue;
      if ((in[j] && P[j] < -tolp) || (!in[j] && r[j] < -tolr)) {
        ninf++;
        last = j;
      }
    }
    if (ninf == 0) break;
    if (ninf < best) {
      best = ninf;
      backup = 3;
    } else if (backup > 0) {
      backup--;
    } else {
      in[last] = (unsigned char)!in[last]; /* Murty: the largest index only */
      continue;
    }
    for (size_t j = 0; j < n; j++) {
      if (ct_att(att, j)) continue;
      if ((in[j] && P[j] < -tolp) || (!in[j] && r[j] < -tolr)) in[j] = (unsigned char)!in[j];
    }
  }
  double res = NAN;
  if (rc == SETAE_OK) {
    for (size_t j = 0; j < n; j++)
      if (!ct_att(att, j) && P[j] < 0) P[j] = 0; /* degenerate pillars, |P_j| <= tolp */
    for (size_t j = 0; j < n; j++) {
      const double *row = A + j * n;
      double s = 0;
      for (size_t k = 0; k < n; k++) s += row[k] * P[k];
      r[j] = s - h[j];
    }
    res = ct_residual(n, a0, hmax, att, P, r);
    if (!isfinite(res)) {
      ct_msg(st, "non-finite solution");
      rc = SETAE_ERR_SOLVER;
    }
  }
  if (st) st->iterations = exch + (rc == SETAE_OK ? 1 : 0);
  ct_finish(st, n, att, P, res);
  free(A);
  free(M);
  free(x);
  free(S);
  free(in);
  return rc;
}
