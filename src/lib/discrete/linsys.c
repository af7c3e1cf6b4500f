/* linsys.c: solves with C_SS, the compliance of the attached pillars (engine_impl.h).
 * Dense path: the Cholesky factor of C_SS (GSL), recomputed when the set changes.
 * FFT path: SUNDIALS' PCG on the masked operator M C M + (I - M) (M the attached mask), whose
 * products are FFT products (setae/toeplitz.h); it is symmetric positive definite when C is, and
 * with the right-hand side zero off S its solution is C_SS^{-1} b_S, zero off S, so all vectors
 * keep the full length N while the set changes.
 * Its preconditioner is T. Chan's optimal circulant of C on the index box of the patch (P x Q
 * sites, the box's own size, no padding), applied to the attached pillars:
 *     z = M F^{-1} (F(M r) / lambda) + (I - M) r,
 *     lambda(q) = sum_d c(d) w(d) e^{-i q.d},  w(d) = (P - |d_i|)(Q - |d_j|)/(P Q),
 * the Rayleigh quotients of the box's block-Toeplitz matrix at the Fourier vectors, so lambda > 0
 * for a positive definite C (checked; the preconditioner is dropped otherwise). It is the
 * inverse of the whole box's compliance up to the circulant's wrap-around: on a large compact
 * contact set it carries the long-range part of the kernel (1/(pi d) on a half-space), which is
 * what makes C_SS ill-conditioned as the contact grows, at a quarter of a product's FFT size.
 * Measured in validation/README (discrete engine). */
#include <fftw3.h>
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
#include "util/nvec.h"
#include "util/fault.h"
#include "util/numerics.h"

#define DLS_PCG_TOL 1e-12 /* relative 2-norm residual of an inner PCG solve */
/* the refinement's correction is solved to pcg_tol of its own residual, but not below
 * DLS_REFINE_FLOOR |b|: 1e-16 |b| (the rounding of the product itself) took 12 % more products
 * at N = 1e4 for no change in any output (validation/README, "The pruned product, the vector
 * operations and the refinement floor") */
#define DLS_REFINE_FLOOR 1e-14

static int dls_psolve(void *data, N_Vector r, N_Vector z, realtype tol, int lr) {
  (void)tol;
  (void)lr;
  dlinsys *ls = data;
  const double *rr = N_VGetArrayPointer(r);
  double *zz = N_VGetArrayPointer(z);
  const setae_lattice_sites *L = ls->pb->L;
  const long *li = setae_lattice_i(L), *lj = setae_lattice_j(L);
  size_t P = ls->pc_P, Q = ls->pc_Q, n = ls->n;
  /* issue 20: with per-pillar c0 (C = T + D) the circulant of T preconditions the symmetrically
   * scaled S^-1/2 C S^-1/2, S = diag(c0_j/c0), whose diagonal is T's: z = S^-1/2 M^-1 S^-1/2 r
   * (validation/README, "Explicit sites": PCG iterations per solve with and without) */
  const double *sc = ls->pc_scale;
  memset(ls->pc_grid, 0, P * Q * sizeof *ls->pc_grid);
  for (size_t k = 0; k < n; k++)
    if (ls->att[k])
      ls->pc_grid[(size_t)(li[k] - ls->pc_i0) * Q + (size_t)(lj[k] - ls->pc_j0)] =
          sc ? rr[k] * sc[k] : rr[k];
  fftw_execute((fftw_plan)ls->pc_fwd);
  fftw_complex *sp = ls->pc_spec;
  size_t Qh = Q / 2 + 1;
  for (size_t a = 0; a < P * Qh; a++) {
    sp[a][0] *= ls->pc_lam[a];
    sp[a][1] *= ls->pc_lam[a];
  }
  fftw_execute((fftw_plan)ls->pc_inv);
  for (size_t k = 0; k < n; k++) {
    double v = ls->att[k] ? ls->pc_grid[(size_t)(li[k] - ls->pc_i0) * Q + (size_t)(lj[k] - ls->pc_j0)]
                          : rr[k];
    if (sc && ls->att[k]) v *= sc[k];
    if (!isfinite(v)) return -1;
    zz[k] = v;
  }
  return 0;
}

/* The smallest 2^a 3^b 5^c >= n (FFTW is slow on large prime sizes: the box of a patch of
 * radius 113 s is 227 = prime). */
static size_t good_size(size_t n) {
  for (size_t m = n;; m++) {
    size_t k = m;
    while (k % 2 == 0) k /= 2;
    while (k % 3 == 0) k /= 3;
    while (k % 5 == 0) k /= 5;
    if (k == 1) return m;
  }
}

/* Builds the circulant preconditioner (FFT path). Returns SETAE_OK also when it is not used
 * (precond = 0: a non-positive eigenvalue, or SETAE_DISCRETE_NO_PRECOND in the environment for
 * the benchmark's comparison). */
static int dls_precond_init(dlinsys *ls) {
  const dproblem *pb = ls->pb;
  long imin, imax, jmin, jmax;
  setae_lattice_bounds(pb->L, &imin, &imax, &jmin, &jmax);
  /* the box is P0 x Q0; the torus P x Q is the next FFT-friendly size: the folded sequence's DFT
   * at q = 2 pi k/P is still the Rayleigh quotient f_q^* T f_q / (P0 Q0) > 0 */
  size_t P0 = (size_t)(imax - imin + 1), Q0 = (size_t)(jmax - jmin + 1);
  size_t P = good_size(P0), Q = good_size(Q0), Qh = Q / 2 + 1;
  ls->pc_P = P;
  ls->pc_Q = Q;
  ls->pc_i0 = imin;
  ls->pc_j0 = jmin;
  if (getenv("SETAE_DISCRETE_NO_PRECOND")) return SETAE_OK;
  ls->pc_grid = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : fftw_malloc(P * Q * sizeof(double));
  ls->pc_spec = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : fftw_malloc(P * Qh * sizeof(fftw_complex));
  ls->pc_lam = setae_malloc(P * Qh * sizeof *ls->pc_lam);
  if (!ls->pc_grid || !ls->pc_spec || !ls->pc_lam) return SETAE_ERR_NOMEM;
  if (pb->c0j) { /* the scaling of the per-pillar c0, once (dls_psolve applies it twice a call) */
    ls->pc_scale = setae_malloc(pb->n * sizeof *ls->pc_scale);
    if (!ls->pc_scale) return SETAE_ERR_NOMEM;
    for (size_t k = 0; k < pb->n; k++) ls->pc_scale[k] = sqrt(pb->c0 / pb->c0j[k]);
  }
  unsigned rigor = pb->n > 4000 ? FFTW_MEASURE : FFTW_ESTIMATE; /* as the product's plan */
  setae_fftw_lock(); /* FFTW's planner is process-wide (util/numerics.h) */
  ls->pc_fwd = fftw_plan_dft_r2c_2d((int)P, (int)Q, ls->pc_grid, ls->pc_spec, rigor);
  ls->pc_inv = fftw_plan_dft_c2r_2d((int)P, (int)Q, ls->pc_spec, ls->pc_grid, rigor);
  setae_fftw_unlock();
  if (!ls->pc_fwd || !ls->pc_inv) return SETAE_ERR_NOMEM;
  /* the weighted kernel folded onto the P x Q torus */
  memset(ls->pc_grid, 0, P * Q * sizeof *ls->pc_grid);
  for (long di = -(long)P0 + 1; di <= (long)P0 - 1; di++)
    for (long dj = -(long)Q0 + 1; dj <= (long)Q0 - 1; dj++) {
      double w = (double)(P0 - (size_t)labs(di)) * (double)(Q0 - (size_t)labs(dj)) /
                 ((double)P0 * (double)Q0);
      size_t a = (size_t)((di % (long)P + (long)P) % (long)P);
      size_t b = (size_t)((dj % (long)Q + (long)Q) % (long)Q);
      ls->pc_grid[a * Q + b] += w * setae_toeplitz_kernel(pb->plan, di, dj);
    }
  fftw_execute((fftw_plan)ls->pc_fwd);
  fftw_complex *sp = ls->pc_spec;
  double scale = 1.0 / ((double)P * (double)Q);
  for (size_t a = 0; a < P * Qh; a++) {
    double lam = sp[a][0];
    if (!(lam > 0) || !isfinite(lam)) return SETAE_OK; /* not positive: no preconditioner */
    ls->pc_lam[a] = scale / lam;
  }
  ls->precond = 1;
  return SETAE_OK;
}

/* PCG's iteration limit for n unknowns (set at creation, restored after a starved solve) */
static int pcg_maxl(size_t n) { return (int)(n < 100000 ? n + 10 : 100000); }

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
  ls->xsave = pb->dense ? NULL : setae_malloc(n * sizeof *ls->xsave);
  if (!ls->att || !ls->idx || !ls->ones || !ls->work || !ls->work2 || (!pb->dense && !ls->xsave))
    goto nomem;
  ls->fac_version = ls->ones_version = -1;
  ls->pcg_tol = DLS_PCG_TOL;
  if (pb->dense) {
    ls->fac = setae_malloc(n * n * sizeof *ls->fac);
    if (!ls->fac) goto nomem;
  } else {
    ls->vx = setae_nvec_new((sunindextype)n, (SUNContext)sunctx);
    ls->vb = ls->vx ? setae_nvec_new((sunindextype)n, (SUNContext)sunctx) : NULL;
    if (!ls->vb) goto nomem;
    if (dls_precond_init(ls) != SETAE_OK) goto nomem;
    SUNLinearSolver S = SUNLinSol_PCG((N_Vector)ls->vx, ls->precond ? SUN_PREC_LEFT : SUN_PREC_NONE,
                                      pcg_maxl(n), (SUNContext)sunctx);
    if (!S) goto nomem;
    ls->pcg = S;
    if ((ls->precond && SUNLinSolSetPreconditioner(S, ls, NULL, dls_psolve) != SUNLS_SUCCESS) ||
        SUNLinSolSetATimes(S, ls, dls_atimes) != SUNLS_SUCCESS ||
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
  free(ls->xsave);
  ls->xsave = NULL;
  free(ls->fac);
  if (ls->pcg) SUNLinSolFree((SUNLinearSolver)ls->pcg);
  if (ls->vx) N_VDestroy((N_Vector)ls->vx);
  if (ls->vb) N_VDestroy((N_Vector)ls->vb);
  setae_fftw_lock();
  if (ls->pc_fwd) fftw_destroy_plan((fftw_plan)ls->pc_fwd);
  if (ls->pc_inv) fftw_destroy_plan((fftw_plan)ls->pc_inv);
  setae_fftw_unlock();
  if (ls->pc_grid) fftw_free(ls->pc_grid);
  if (ls->pc_spec) fftw_free(ls->pc_spec);
  free(ls->pc_lam);
  free(ls->pc_scale);
  ls->pc_scale = NULL;
  ls->pc_fwd = ls->pc_inv = ls->pc_spec = NULL;
  ls->pc_grid = ls->pc_lam = NULL;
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

/* The FFT path's PCG solve of C_SS x_S = b_S (full length; x = 0 off S), from x = 0 or, with
 * warm, from the caller's x (its values off S ignored; x must not alias b then), with the
 * refinement step of ls->refine. Failures name the SUNDIALS flag, the set size and the residual. */
static int pcg_solve(dlinsys *ls, const double *b, double *x, int warm) {
  size_t n = ls->n;
  SUNLinearSolver S = ls->pcg;
  double *bb = N_VGetArrayPointer((N_Vector)ls->vb);
  double *xx = N_VGetArrayPointer((N_Vector)ls->vx);
  double nb = 0;
  for (size_t j = 0; j < n; j++) {
    bb[j] = ls->att[j] ? b[j] : 0.0;
    nb += bb[j] * bb[j];
    xx[j] = warm && ls->att[j] && isfinite(x[j]) ? x[j] : 0.0;
  }
  nb = sqrt(nb);
  if (nb == 0) {
    for (size_t j = 0; j < n; j++) x[j] = 0;
    return SETAE_OK;
  }
  ls->err_max = 0;
  SUNLinSolSetZeroGuess(S, warm ? SUNFALSE : SUNTRUE);
  int starve = setae_fault_fire(SETAE_FAULT_KRYLOV); /* tests: PCG's own failure, one iteration */
  if (starve) SUNLinSol_PCGSetMaxl(S, 1);
  int flag = SUNLinSolSolve(S, NULL, (N_Vector)ls->vx, (N_Vector)ls->vb, ls->pcg_tol * nb);
  if (starve) SUNLinSol_PCGSetMaxl(S, pcg_maxl(n));
  ls->krylov_iters += SUNLinSolNumIters(S);
  if (flag == SUNLS_SUCCESS && ls->refine) {
    /* one step of iterative refinement: r = b - C_SS x0 from a fresh product, C_SS e = r to the
     * same relative tolerance, x = x0 + e; max|e| measures the error of x0, and the error left
     * in x is about pcg_tol cond(C_SS) times smaller (a correction that PCG only reduces is
     * still used: it is smaller than the one it replaces) */
    for (size_t j = 0; j < n; j++) ls->work[j] = ls->att[j] ? xx[j] : 0.0;
    if (dls_product(ls, ls->work, ls->work2) != SETAE_OK) return SETAE_ERR_SOLVER;
    double nr = 0;
    for (size_t j = 0; j < n; j++) {
      ls->xsave[j] = xx[j];
      bb[j] = ls->att[j] ? b[j] - ls->work2[j] : 0.0;
      nr += bb[j] * bb[j];
      xx[j] = 0;
    }
    nr = sqrt(nr);
    if (nr > 0) {
      SUNLinSolSetZeroGuess(S, SUNTRUE);
      int f2 = SUNLinSolSolve(S, NULL, (N_Vector)ls->vx, (N_Vector)ls->vb,
                              fmax(ls->pcg_tol * nr, DLS_REFINE_FLOOR * nb));
      ls->krylov_iters += SUNLinSolNumIters(S);
      if (f2 != SUNLS_SUCCESS && f2 != SUNLS_RES_REDUCED) flag = f2;
    }
    for (size_t j = 0; j < n && flag == SUNLS_SUCCESS; j++) {
      double e = ls->att[j] ? xx[j] : 0.0;
      if (fabs(e) > ls->err_max) ls->err_max = fabs(e);
      xx[j] = ls->xsave[j] + e;
    }
  }
  if (flag != SUNLS_SUCCESS) {
    snprintf(ls->msg, sizeof ls->msg,
             "SUNLinSol_PCG returned %s (%d) on the %zu attached pillars after %d iterations "
             "(residual %.3g of %.3g)",
             flag == SUNLS_RES_REDUCED ? "SUNLS_RES_REDUCED"
             : flag == SUNLS_CONV_FAIL ? "SUNLS_CONV_FAIL"
             : flag == SUNLS_ATIMES_FAIL_UNREC ? "SUNLS_ATIMES_FAIL_UNREC"
                                              : "a failure",
             flag, ls->ns, SUNLinSolNumIters(S), SUNLinSolResNorm(S), nb);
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
  return pcg_solve(ls, b, x, 0);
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

/* dls_solve from the initial guess x (full length; its values off S are ignored): PCG starts from
 * it (a warm start, issue 19: the reduced engine's bases change by a ring of pillars per event);
 * the dense path solves directly. x is overwritten with the solution; b must not alias x. */
int dls_solve_warm(dlinsys *ls, const double *b, double *x) {
  if (ls->pb->dense || ls->ns == 0) return dls_solve(ls, b, x);
  ls->solves++;
  return pcg_solve(ls, b, x, 1);
}
