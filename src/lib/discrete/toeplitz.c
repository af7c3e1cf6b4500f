/* toeplitz.c: y = C x for the block-Toeplitz compliance matrix of a lattice patch (setae/toeplitz.h):
 * zero-padded 2-D FFT (FFTW3) or the dense matrix. */
#include "setae/toeplitz.h"
#include "util/numerics.h"

#include <fftw3.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "util/fault.h"

struct setae_toeplitz {
  size_t n;            /* N sites */
  size_t ni, nj;       /* the box */
  size_t ti, tj;       /* the table: ti = 2 ni - 1 rows, tj = 2 nj - 1 columns */
  double *table;       /* c(di, dj) at [(di + ni - 1) tj + dj + nj - 1] */
  int dense;           /* 1: the dense path */
  double *diag;        /* issue 20: the additive diagonal D (n), NULL when none: y = C x + D x */
  /* dense path */
  double *C;           /* N x N, row-major */
  double *xw;          /* copy of x, so that y may equal x */
  /* FFT path */
  size_t P, Q, Qh;     /* grid P x Q, spectrum P x Qh, Qh = Q/2 + 1 */
  size_t *off;         /* grid offset of site k: (i_k - i0) Q + (j_k - j0) */
  double *xg;          /* input rows 0..ni-1 of the grid: zero except at the sites (the row
                        * transforms preserve it) */
  double *yg;          /* output rows 0..ni-1 */
  fftw_complex *spec;  /* spectrum work array, P x Qh */
  double *ghat;        /* Re DFT of the embedded kernel, times 1/(P Q) */
  /* the 2-D transform as its two passes, pruned (see setae_toeplitz_apply): r2c of the ni rows
   * that hold sites, complex DFTs of the Qh columns forward and back, c2r of the ni rows that
   * are read */
  fftw_plan rows_fwd, cols_fwd, cols_inv, rows_inv;
};

/* ---- allocation through the fault site (util/fault.h), so tests can fail each one ---- */

static void *tz_fftw_malloc(size_t bytes) {
  return setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : fftw_malloc(bytes);
}

/* a * b, or 0 when it would exceed SIZE_MAX / elem (so that a * b * elem fits) */
static size_t tz_mul(size_t a, size_t b, size_t elem) {
  if (a == 0 || b == 0) return 0;
  if (a > SIZE_MAX / elem / b) return 0;
  return a * b;
}

/* The smallest even 2^a 3^b 5^c >= n (1 for n = 1): FFTW's fast sizes. Measured here (FFTW 3.3.10,
 * ESTIMATE): odd sizes and factors of 7 cost up to 2x (70 x 70: 53 us, 72 x 72: 27 us). */
static size_t tz_fft_size(size_t n) {
  for (size_t m = n;; m++) {
    size_t r = m;
    while (r % 2 == 0) r /= 2;
    while (r % 3 == 0) r /= 3;
    while (r % 5 == 0) r /= 5;
    if (r == 1 && (m % 2 == 0 || m == 1)) return m;
  }
}

void setae_toeplitz_free(setae_toeplitz **pp) {
  if (!pp || !*pp) return;
  setae_toeplitz *p = *pp;
  setae_fftw_lock();
  if (p->rows_fwd) fftw_destroy_plan(p->rows_fwd);
  if (p->cols_fwd) fftw_destroy_plan(p->cols_fwd);
  if (p->cols_inv) fftw_destroy_plan(p->cols_inv);
  if (p->rows_inv) fftw_destroy_plan(p->rows_inv);
  setae_fftw_unlock();
  fftw_free(p->xg);
  fftw_free(p->yg);
  fftw_free(p->spec);
  fftw_free(p->ghat);
  free(p->off);
  free(p->C);
  free(p->xw);
  free(p->table);
  free(p->diag);
  free(p);
  *pp = NULL;
}

static int tz_cmp_size(const void *a, const void *b) {
  size_t x = *(const size_t *)a, y = *(const size_t *)b;
  return (x > y) - (x < y);
}

/* Checks the patch and the flags; allocates the plan with its box and table sizes and the
 * sites' box offsets (i - i0) nj + (j - j0) in *boxoff (caller frees). */
static int tz_begin(const setae_toeplitz_patch *patch, unsigned flags, setae_toeplitz **out,
                    size_t **boxoff) {
  if (!patch || !out || !patch->i || !patch->j || patch->n == 0) return SETAE_ERR_INVALID;
  if (flags & ~(SETAE_TOEPLITZ_DENSE | SETAE_TOEPLITZ_MEASURE)) return SETAE_ERR_INVALID;
  if (patch->i1 < patch->i0 || patch->j1 < patch->j0) return SETAE_ERR_INVALID;
  /* the side lengths, without signed overflow for any pair of longs */
  unsigned long wi = (unsigned long)patch->i1 - (unsigned long)patch->i0;
  unsigned long wj = (unsigned long)patch->j1 - (unsigned long)patch->j0;
  if (wi >= (unsigned long)SETAE_TOEPLITZ_SIDE_MAX || wj >= (unsigned long)SETAE_TOEPLITZ_SIDE_MAX)
    return SETAE_ERR_INVALID;
  size_t ni = (size_t)wi + 1, nj = (size_t)wj + 1;
  size_t ti = 2 * ni - 1, tj = 2 * nj - 1;
  if (!tz_mul(ti, tj, sizeof(double)) || !tz_mul(ni, nj, 1)) return SETAE_ERR_INVALID;
  if (patch->n > SIZE_MAX / sizeof(size_t)) return SETAE_ERR_INVALID;
  if ((flags & SETAE_TOEPLITZ_DENSE) && patch->n > SETAE_TOEPLITZ_DENSE_MAX)
    return SETAE_ERR_UNSUPPORTED;

  for (size_t k = 0; k < patch->n; k++)
    if (patch->i[k] < patch->i0 || patch->i[k] > patch->i1 || patch->j[k] < patch->j0 ||
        patch->j[k] > patch->j1)
      return SETAE_ERR_INVALID;

  size_t *bo = setae_malloc(patch->n * sizeof *bo);
  if (!bo) return SETAE_ERR_NOMEM;
  for (size_t k = 0; k < patch->n; k++)
    bo[k] = (size_t)(patch->i[k] - patch->i0) * nj + (size_t)(patch->j[k] - patch->j0);
  /* duplicates: sort a copy */
  size_t *sorted = setae_malloc(patch->n * sizeof *sorted);
  if (!sorted) {
    free(bo);
    return SETAE_ERR_NOMEM;
  }
  memcpy(sorted, bo, patch->n * sizeof *sorted);
  qsort(sorted, patch->n, sizeof *sorted, tz_cmp_size);
  int dup = 0;
  for (size_t k = 1; k < patch->n && !dup; k++) dup = sorted[k] == sorted[k - 1];
  free(sorted);
  if (dup) {
    free(bo);
    return SETAE_ERR_INVALID;
  }

  setae_toeplitz *p = setae_calloc(1, sizeof *p);
  if (!p) {
    free(bo);
    return SETAE_ERR_NOMEM;
  }
  p->n = patch->n;
  p->ni = ni;
  p->nj = nj;
  p->ti = ti;
  p->tj = tj;
  p->dense = (flags & SETAE_TOEPLITZ_DENSE) != 0;
  p->table = setae_malloc(ti * tj * sizeof *p->table);
  if (!p->table) {
    free(bo);
    setae_toeplitz_free(&p);
    return SETAE_ERR_NOMEM;
  }
  *out = p;
  *boxoff = bo;
  return SETAE_OK;
}

static double tz_at(const setae_toeplitz *p, size_t a, size_t b) { return p->table[a * p->tj + b]; }

/* The dense matrix: C_kl = c(i_k - i_l, j_k - j_l); the table index of a difference is
 * (di + ni - 1, dj + nj - 1) = (ai_k - ai_l + ni - 1, ...), with (ai, aj) = the box offsets. */
static void tz_fill_dense(const setae_toeplitz *p, const size_t *boxoff, double *C) {
  size_t n = p->n, nj = p->nj;
  for (size_t k = 0; k < n; k++) {
    size_t ak = boxoff[k] / nj, bk = boxoff[k] % nj;
    double *row = C + k * n;
    for (size_t l = 0; l < n; l++) {
      size_t al = boxoff[l] / nj, bl = boxoff[l] % nj;
      row[l] = tz_at(p, ak + p->ni - 1 - al, bk + nj - 1 - bl);
    }
  }
}

static int tz_setup_dense(setae_toeplitz *p, const size_t *boxoff) {
  p->C = setae_malloc(p->n * p->n * sizeof *p->C); /* n <= DENSE_MAX: no overflow */
  p->xw = setae_malloc(p->n * sizeof *p->xw);
  if (!p->C || !p->xw) return SETAE_ERR_NOMEM;
  tz_fill_dense(p, boxoff, p->C);
  return SETAE_OK;
}

/* The FFT path: grid sizes, buffers, FFTW plans, and the kernel spectrum g^. */
static int tz_setup_fft_locked(setae_toeplitz *p, const size_t *boxoff, unsigned flags) {
  size_t P = tz_fft_size(p->ti), Q = tz_fft_size(p->tj), Qh = Q / 2 + 1, ni = p->ni;
  if (P > INT_MAX || Q > INT_MAX) return SETAE_ERR_INVALID;
  size_t M = tz_mul(P, Q, sizeof(double)), Mh = tz_mul(P, Qh, sizeof(fftw_complex));
  size_t Mr = tz_mul(ni, Q, sizeof(double));
  if (!M || !Mh || !Mr) return SETAE_ERR_INVALID;
  p->P = P;
  p->Q = Q;
  p->Qh = Qh;
  p->off = setae_malloc(p->n * sizeof *p->off);
  if (!p->off) return SETAE_ERR_NOMEM;
  for (size_t k = 0; k < p->n; k++) p->off[k] = (boxoff[k] / p->nj) * Q + boxoff[k] % p->nj;
  p->xg = tz_fftw_malloc(Mr * sizeof *p->xg);
  p->yg = tz_fftw_malloc(Mr * sizeof *p->yg);
  p->spec = tz_fftw_malloc(Mh * sizeof *p->spec);
  p->ghat = tz_fftw_malloc(Mh * sizeof *p->ghat);
  if (!p->xg || !p->yg || !p->spec || !p->ghat) return SETAE_ERR_NOMEM;

  /* plans first: FFTW_MEASURE overwrites the arrays while it plans */
  unsigned rigor = (flags & SETAE_TOEPLITZ_MEASURE) ? FFTW_MEASURE : FFTW_ESTIMATE;
  int q = (int)Q, pp = (int)P, rows = (int)ni, qh = (int)Qh;
  if (!setae_fault_fire(SETAE_FAULT_ALLOC))
    p->rows_fwd = fftw_plan_many_dft_r2c(1, &q, rows, p->xg, NULL, 1, q, p->spec, NULL, 1, qh,
                                         rigor | FFTW_PRESERVE_INPUT);
  if (!p->rows_fwd) return SETAE_ERR_NOMEM;
  if (!setae_fault_fire(SETAE_FAULT_ALLOC))
    p->cols_fwd = fftw_plan_many_dft(1, &pp, qh, p->spec, NULL, qh, 1, p->spec, NULL, qh, 1,
                                     FFTW_FORWARD, rigor);
  if (!p->cols_fwd) return SETAE_ERR_NOMEM;
  if (!setae_fault_fire(SETAE_FAULT_ALLOC))
    p->cols_inv = fftw_plan_many_dft(1, &pp, qh, p->spec, NULL, qh, 1, p->spec, NULL, qh, 1,
                                     FFTW_BACKWARD, rigor);
  if (!p->cols_inv) return SETAE_ERR_NOMEM;
  if (!setae_fault_fire(SETAE_FAULT_ALLOC))
    p->rows_inv = fftw_plan_many_dft_c2r(1, &q, rows, p->spec, NULL, 1, qh, p->yg, NULL, 1, q,
                                         rigor | FFTW_DESTROY_INPUT);
  if (!p->rows_inv) return SETAE_ERR_NOMEM;

  /* the kernel laid out circularly on the whole grid, g(a, b) = c(a', b'), a' = a or a - P, and
   * its DFT, once, by a full 2-D plan on a grid of its own */
  double *g = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : fftw_malloc(M * sizeof *g);
  if (!g) return SETAE_ERR_NOMEM;
  fftw_plan kp = setae_fault_fire(SETAE_FAULT_ALLOC)
                     ? NULL
                     : fftw_plan_dft_r2c_2d(pp, q, g, p->spec, FFTW_ESTIMATE | FFTW_DESTROY_INPUT);
  if (!kp) {
    fftw_free(g);
    return SETAE_ERR_NOMEM;
  }
  memset(g, 0, M * sizeof *g);
  size_t nj = p->nj;
  for (size_t a = 0; a < P; a++) {
    size_t ta; /* table row of a' = a (a < ni) or a - P (a > P - ni) */
    if (a < ni)
      ta = a + ni - 1;
    else if (a > P - ni)
      ta = a + ni - 1 - P; /* a - P + ni - 1 >= 0 */
    else
      continue;
    double *row = g + a * Q;
    for (size_t b = 0; b < nj; b++) row[b] = tz_at(p, ta, b + nj - 1);
    for (size_t b = Q - nj + 1; b < Q; b++) row[b] = tz_at(p, ta, b + nj - 1 - Q);
  }
  fftw_execute(kp);
  fftw_destroy_plan(kp);
  fftw_free(g);
  /* g is real and even (c(-d) = c(d)), so g^ is real: the imaginary part is rounding noise */
  double scale = 1.0 / ((double)P * (double)Q);
  for (size_t m = 0; m < P * Qh; m++) p->ghat[m] = p->spec[m][0] * scale;
  memset(p->xg, 0, Mr * sizeof *p->xg); /* the input rows stay zero off the sites */
  return SETAE_OK;
}

/* tz_setup_fft_locked under FFTW's process-wide mutex (util/numerics.h): its plans are made and
 * destroyed there, safe on threads of the caller's own */
static int tz_setup_fft(setae_toeplitz *p, const size_t *boxoff, unsigned flags) {
  setae_fftw_lock();
  int st = tz_setup_fft_locked(p, boxoff, flags);
  setae_fftw_unlock();
  return st;
}

static int tz_finish(setae_toeplitz *p, size_t *boxoff, unsigned flags, setae_toeplitz **out) {
  int st = p->dense ? tz_setup_dense(p, boxoff) : tz_setup_fft(p, boxoff, flags);
  free(boxoff);
  if (st != SETAE_OK) {
    setae_toeplitz_free(&p);
    *out = NULL;
    return st;
  }
  *out = p;
  return SETAE_OK;
}

int setae_toeplitz_create_table(const setae_toeplitz_patch *patch, const double table[],
                                unsigned flags, setae_toeplitz **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!table) return SETAE_ERR_INVALID;
  setae_toeplitz *p = NULL;
  size_t *boxoff = NULL;
  int st = tz_begin(patch, flags, &p, &boxoff);
  if (st != SETAE_OK) return st;
  size_t T = p->ti * p->tj;
  for (size_t m = 0; m < T; m++) {
    /* (di, dj) at m and (-di, -dj) at T - 1 - m: the table is centrosymmetric */
    if (!isfinite(table[m]) || table[m] != table[T - 1 - m]) {
      free(boxoff);
      setae_toeplitz_free(&p);
      return SETAE_ERR_INVALID;
    }
  }
  memcpy(p->table, table, T * sizeof *table);
  return tz_finish(p, boxoff, flags, out);
}

int setae_toeplitz_create_fn(const setae_toeplitz_patch *patch, setae_toeplitz_kernel_fn c,
                             void *ctx, unsigned flags, setae_toeplitz **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!c) return SETAE_ERR_INVALID;
  setae_toeplitz *p = NULL;
  size_t *boxoff = NULL;
  int st = tz_begin(patch, flags, &p, &boxoff);
  if (st != SETAE_OK) return st;
  size_t T = p->ti * p->tj;
  long mi = (long)p->ni - 1, mj = (long)p->nj - 1;
  /* the half di > 0 or (di == 0, dj >= 0): the entries m >= (T - 1)/2, the centre included */
  for (size_t m = (T - 1) / 2; m < T && st == SETAE_OK; m++) {
    long di = (long)(m / p->tj) - mi, dj = (long)(m % p->tj) - mj;
    double v = NAN;
    int rc = c(di, dj, ctx, &v);
    if (rc != 0)
      st = rc < 0 ? rc : SETAE_ERR_INVALID;
    else if (!isfinite(v))
      st = SETAE_ERR_INVALID;
    else
      p->table[m] = p->table[T - 1 - m] = v;
  }
  if (st != SETAE_OK) {
    free(boxoff);
    setae_toeplitz_free(&p);
    return st;
  }
  return tz_finish(p, boxoff, flags, out);
}

int setae_toeplitz_apply(setae_toeplitz *p, const double x[], double y[]) {
  if (!p || !x || !y) return SETAE_ERR_INVALID;
  size_t n = p->n;
  if (p->dense) {
    memcpy(p->xw, x, n * sizeof *x);
    const double *xw = p->xw;
    for (size_t k = 0; k < n; k++) {
      const double *row = p->C + k * n;
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      size_t l = 0;
      for (; l + 4 <= n; l += 4) {
        s0 += row[l] * xw[l];
        s1 += row[l + 1] * xw[l + 1];
        s2 += row[l + 2] * xw[l + 2];
        s3 += row[l + 3] * xw[l + 3];
      }
      for (; l < n; l++) s0 += row[l] * xw[l];
      y[k] = (s0 + s1) + (s2 + s3);
    }
    if (p->diag)
      for (size_t k = 0; k < n; k++) y[k] += p->diag[k] * xw[k];
    return SETAE_OK;
  }
  const size_t *off = p->off;
  double *xg = p->xg, *yg = p->yg;
  /* The 2-D DFT of the P x Q grid is a DFT of each row, then of each column. Only the first ni
   * rows of the input are not zero (the sites' box), so the row pass transforms those and the
   * spectrum's other rows are zero; after the column passes and the kernel's multiplication only
   * the first ni rows of the output are read, so the inverse row pass transforms those: 2 ni row
   * transforms where the full 2-D transforms take 2 P >= 4 ni - 2 (validation/README, "Vector
   * operations and the pruned product": 26 % less time a product at N = 1e4). */
  for (size_t k = 0; k < n; k++) xg[off[k]] = x[k];
  fftw_execute(p->rows_fwd);
  size_t Qh = p->Qh, Mh = p->P * Qh, Mr = p->ni * Qh;
  fftw_complex *s = p->spec;
  memset(s + Mr, 0, (Mh - Mr) * sizeof *s);
  fftw_execute(p->cols_fwd);
  const double *gh = p->ghat;
  for (size_t m = 0; m < Mh; m++) {
    s[m][0] *= gh[m];
    s[m][1] *= gh[m];
  }
  fftw_execute(p->cols_inv);
  fftw_execute(p->rows_inv);
  if (p->diag) /* x[k] is read before y[k] is written: y may equal x */
    for (size_t k = 0; k < n; k++) y[k] = yg[off[k]] + p->diag[k] * x[k];
  else
    for (size_t k = 0; k < n; k++) y[k] = yg[off[k]];
  return SETAE_OK;
}

size_t setae_toeplitz_nsites(const setae_toeplitz *p) { return p ? p->n : 0; }

int setae_toeplitz_is_dense(const setae_toeplitz *p) { return p ? p->dense : 0; }

void setae_toeplitz_grid(const setae_toeplitz *p, size_t *P, size_t *Q) {
  if (P) *P = p ? p->P : 0;
  if (Q) *Q = p ? p->Q : 0;
}

double setae_toeplitz_kernel(const setae_toeplitz *p, long di, long dj) {
  if (!p) return 0;
  long mi = (long)p->ni - 1, mj = (long)p->nj - 1;
  if (di < -mi || di > mi || dj < -mj || dj > mj) return 0;
  return tz_at(p, (size_t)(di + mi), (size_t)(dj + mj));
}

/* C += D on the diagonal (issue 20), when the plan has one */
static void tz_add_diag(const setae_toeplitz *p, double *C) {
  if (!p->diag) return;
  for (size_t k = 0; k < p->n; k++) C[k * p->n + k] += p->diag[k];
}

int setae_toeplitz_dense_matrix(const setae_toeplitz *p, double C[]) {
  if (!p || !C) return SETAE_ERR_INVALID;
  if (p->n > SETAE_TOEPLITZ_DENSE_MAX) return SETAE_ERR_UNSUPPORTED;
  if (p->dense) {
    memcpy(C, p->C, p->n * p->n * sizeof *C);
    tz_add_diag(p, C);
    return SETAE_OK;
  }
  /* the sites' box offsets from their grid offsets */
  size_t *bo = setae_calloc(p->n, sizeof *bo);
  if (!bo) return SETAE_ERR_NOMEM;
  for (size_t k = 0; k < p->n; k++) bo[k] = (p->off[k] / p->Q) * p->nj + p->off[k] % p->Q;
  tz_fill_dense(p, bo, C);
  free(bo);
  tz_add_diag(p, C);
  return SETAE_OK;
}

/* ---- issue 20: the per-site diagonal and the plan of an explicit matrix -------------------- */

int setae_toeplitz_set_diagonal(setae_toeplitz *p, const double d[]) {
  if (!p) return SETAE_ERR_INVALID;
  if (!d) {
    free(p->diag);
    p->diag = NULL;
    return SETAE_OK;
  }
  for (size_t k = 0; k < p->n; k++)
    if (!isfinite(d[k])) return SETAE_ERR_INVALID;
  double *c = p->diag ? p->diag : setae_malloc(p->n * sizeof *c);
  if (!c) return SETAE_ERR_NOMEM;
  memcpy(c, d, p->n * sizeof *c);
  p->diag = c;
  return SETAE_OK;
}

const double *setae_toeplitz_diagonal(const setae_toeplitz *p) { return p ? p->diag : NULL; }

int setae_toeplitz_create_matrix(size_t n, const double C[], setae_toeplitz **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!C || n == 0) return SETAE_ERR_INVALID;
  if (n > SETAE_TOEPLITZ_DENSE_MAX) return SETAE_ERR_UNSUPPORTED;
  for (size_t k = 0; k < n; k++) {
    if (C[k * n + k] != C[0]) return SETAE_ERR_INVALID;
    for (size_t l = 0; l <= k; l++)
      if (!isfinite(C[k * n + l]) || C[k * n + l] != C[l * n + k]) return SETAE_ERR_INVALID;
  }
  setae_toeplitz *p = setae_calloc(1, sizeof *p);
  if (!p) return SETAE_ERR_NOMEM;
  p->n = n;
  p->ni = p->nj = p->ti = p->tj = 1; /* the table: c(0, 0), the constant diagonal */
  p->dense = 1;
  p->table = setae_malloc(sizeof *p->table);
  p->C = setae_malloc(n * n * sizeof *p->C); /* n <= DENSE_MAX: no overflow */
  p->xw = setae_malloc(n * sizeof *p->xw);
  if (!p->table || !p->C || !p->xw) {
    setae_toeplitz_free(&p);
    return SETAE_ERR_NOMEM;
  }
  p->table[0] = C[0];
  memcpy(p->C, C, n * n * sizeof *C);
  *out = p;
  return SETAE_OK;
}
