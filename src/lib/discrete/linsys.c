/* linsys.c: solves with C_SS, the compliance of the attached pillars (engine_impl.h).
 * Dense path: the Cholesky factor of C_SS (GSL), recomputed when the set changes.
 * FFT path: SUNDIALS' PCG on the masked operator M C M + (I - M) (M the attached mask), whose
 * products are FFT products (setae/toeplitz.h); it is symmetric positive definite when C is, and
 * with the right-hand side zero off S its solution is C_SS^{-1} b_S, zero off S, so all vectors
 * keep the full length N while the set changes. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_pcg.h>

#include "discrete/engine_impl.h"
#include "setae/error.h"
#include "util/fault.h"

#define DLS_PCG_TOL 1e-12 /* relative 2-norm residual of an inner PCG solve */

static int dls_atimes(void *data, N_Vector v, N_Vector z) {
  dlinsys *ls = data;
  const double *vv = N_VGetArrayPointer(v);
  double *zz = N_VGetArrayPointer(z);
  size_t n = ls->n;
  for (size_t j = 0; j < n; j++) ls->work[j] = ls->att[j] ? vv[j] : 0.0;
  if (setae_toeplitz_apply(ls->pb->plan, ls->work, ls->work2) != SETAE_OK) return -1;
  ls->products++;
  for (size_t j = 0; j < n; j++) {
    double val = ls->att[j] ? ls->work2[j] : vv[j];
    if (!isfinite(val)) return -1;
    zz[j] = val;
  }
  return 0;
}

int dls_init(dlinsys *ls, dproblem *pb, void *sunctx) {
  memset(ls, 0, sizeof *ls);
  ls->pb = pb;
  size_t n = pb->n;
  ls->n = n;
  ls->sunctx = sunctx;
  ls->att = setae_calloc(n, 1);
  ls->idx = setae_malloc(n * sizeof *ls->idx);
  ls->ones = setae_malloc(n * sizeof *ls->ones);
  ls->work = setae_malloc(n * sizeof *ls->work);
  ls->work2 = setae_malloc(n * sizeof *ls->work2);
  if (!ls->att || !ls->idx || !ls->ones || !ls->work || !ls->work2) goto nomem;
  ls->fac_version = ls->ones_version = -1;
  ls->pcg_tol = DLS_PCG_TOL;
  if (pb->dense) {
    ls->fac = setae_malloc(n * n * sizeof *ls->fac);
    if (!ls->fac) goto nomem;
  } else {
    ls->vx = N_VNew_Serial((sunindextype)n, (SUNContext)sunctx);
    ls->vb = ls->vx ? N_VNew_Serial((sunindextype)n, (SUNContext)sunctx) : NULL;
    if (!ls->vb) goto nomem;
    SUNLinearSolver S = SUNLinSol_PCG((N_Vector)ls->vx, SUN_PREC_NONE,
                                      (int)(n < 100000 ? n + 10 : 100000), (SUNContext)sunctx);
    if (!S) goto nomem;
    ls->pcg = S;
    if (SUNLinSolSetATimes(S, ls, dls_atimes) != SUNLS_SUCCESS ||
        SUNLinSolInitialize(S) != SUNLS_SUCCESS || SUNLinSolSetup(S, NULL) != SUNLS_SUCCESS)
      goto nomem;
  }
  return SETAE_OK;
nomem:
  snprintf(ls->msg, sizeof ls->msg, "out of memory for the linear algebra of %zu pillars", n);
  dls_free(ls);
  return SETAE_ERR_NOMEM;
}

void dls_free(dlinsys *ls) {
  if (!ls) return;
  free(ls->att);
  free(ls->idx);
  free(ls->ones);
  free(ls->work);
  free(ls->work2);
  free(ls->fac);
  if (ls->pcg) SUNLinSolFree((SUNLinearSolver)ls->pcg);
  if (ls->vx) N_VDestroy((N_Vector)ls->vx);
  if (ls->vb) N_VDestroy((N_Vector)ls->vb);
  ls->att = NULL;
  ls->idx = NULL;
  ls->ones = ls->work = ls->work2 = ls->fac = NULL;
  ls->pcg = ls->vx = ls->vb = NULL;
}

int dls_set_active(dlinsys *ls, const unsigned char *att) {
  size_t ns = 0;
  for (size_t j = 0; j < ls->n; j++) {
    ls->att[j] = att[j] ? 1 : 0;
    if (att[j]) ls->idx[ns++] = j;
  }
  ls->ns = ns;
  ls->version++;
  return SETAE_OK;
}

int dls_product(dlinsys *ls, const double *x, double *y) {
  ls->products++;
  int st = setae_toeplitz_apply(ls->pb->plan, x, y);
  if (st != SETAE_OK) snprintf(ls->msg, sizeof ls->msg, "compliance product failed");
  return st;
}

static int dls_factor(dlinsys *ls) {
  size_t ns = ls->ns, n = ls->n;
  const double *C = ls->pb->Cd;
  for (size_t a = 0; a < ns; a++)
    for (size_t b = 0; b <= a; b++) ls->fac[a * ns + b] = C[ls->idx[a] * n + ls->idx[b]];
  gsl_matrix_view A = gsl_matrix_view_array(ls->fac, ns, ns);
  int gs = setae_fault_fire(SETAE_FAULT_GSL) ? GSL_EDOM : gsl_linalg_cholesky_decomp1(&A.matrix);
  if (gs != GSL_SUCCESS) {
    snprintf(ls->msg, sizeof ls->msg,
             "the compliance of the %zu attached pillars is not positive definite (GSL "
             "cholesky: %s)",
             ns, gsl_strerror(gs));
    return SETAE_ERR_SOLVER;
  }
  ls->fac_version = ls->version;
  return SETAE_OK;
}

int dls_solve(dlinsys *ls, const double *b, double *x) {
  size_t ns = ls->ns, n = ls->n;
  ls->solves++;
  if (ns == 0) {
    for (size_t j = 0; j < n; j++) x[j] = 0;
    return SETAE_OK;
  }
  if (ls->pb->dense) {
    if (ls->fac_version != ls->version) {
      int st = dls_factor(ls);
      if (st != SETAE_OK) return st;
    }
    for (size_t a = 0; a < ns; a++) ls->work[a] = b[ls->idx[a]];
    gsl_matrix_view A = gsl_matrix_view_array(ls->fac, ns, ns);
    gsl_vector_view v = gsl_vector_view_array(ls->work, ns);
    int gs = gsl_linalg_cholesky_svx(&A.matrix, &v.vector);
    if (gs != GSL_SUCCESS) {
      snprintf(ls->msg, sizeof ls->msg, "GSL cholesky_svx: %s", gsl_strerror(gs));
      return SETAE_ERR_SOLVER;
    }
    for (size_t j = 0; j < n; j++) x[j] = 0;
    for (size_t a = 0; a < ns; a++) {
      if (!isfinite(ls->work[a])) {
        snprintf(ls->msg, sizeof ls->msg, "non-finite value in the attached-set solve");
        return SETAE_ERR_SOLVER;
      }
      x[ls->idx[a]] = ls->work[a];
    }
    return SETAE_OK;
  }
  SUNLinearSolver S = ls->pcg;
  double *bb = N_VGetArrayPointer((N_Vector)ls->vb);
  double *xx = N_VGetArrayPointer((N_Vector)ls->vx);
  double nb = 0;
  for (size_t j = 0; j < n; j++) {
    bb[j] = ls->att[j] ? b[j] : 0.0;
    nb += bb[j] * bb[j];
    xx[j] = 0;
  }
  nb = sqrt(nb);
  if (nb == 0) {
    for (size_t j = 0; j < n; j++) x[j] = 0;
    return SETAE_OK;
  }
  SUNLinSolSetZeroGuess(S, SUNTRUE);
  int flag = SUNLinSolSolve(S, NULL, (N_Vector)ls->vx, (N_Vector)ls->vb, ls->pcg_tol * nb);
  ls->krylov_iters += SUNLinSolNumIters(S);
  if (flag != SUNLS_SUCCESS) {
    snprintf(ls->msg, sizeof ls->msg,
             "SUNLinSol_PCG returned %s (%d) on the %zu attached pillars after %d iterations",
             flag == SUNLS_RES_REDUCED ? "SUNLS_RES_REDUCED"
             : flag == SUNLS_CONV_FAIL ? "SUNLS_CONV_FAIL"
             : flag == SUNLS_ATIMES_FAIL_UNREC ? "SUNLS_ATIMES_FAIL_UNREC"
                                              : "a failure",
             flag, ns, SUNLinSolNumIters(S));
    return SETAE_ERR_SOLVER;
  }
  for (size_t j = 0; j < n; j++) {
    if (!isfinite(xx[j])) {
      snprintf(ls->msg, sizeof ls->msg, "non-finite value in the attached-set solve");
      return SETAE_ERR_SOLVER;
    }
    x[j] = ls->att[j] ? xx[j] : 0.0;
  }
  return SETAE_OK;
}

int dls_ones(dlinsys *ls, const double **y) {
  if (ls->ones_version != ls->version) {
    for (size_t j = 0; j < ls->n; j++) ls->work2[j] = ls->att[j] ? 1.0 : 0.0;
    /* dls_solve uses work (dense) and work/work2 (FFT products): copy b first */
    double *b = setae_malloc(ls->n * sizeof *b);
    if (!b) return SETAE_ERR_NOMEM;
    memcpy(b, ls->work2, ls->n * sizeof *b);
    double tol = ls->pcg_tol;
    ls->pcg_tol = DLS_PCG_TOL; /* cached for the consistent states too: always tight */
    int st = dls_solve(ls, b, ls->ones);
    ls->pcg_tol = tol;
    free(b);
    if (st != SETAE_OK) return st;
    ls->ones_version = ls->version;
  }
  *y = ls->ones;
  return SETAE_OK;
}
