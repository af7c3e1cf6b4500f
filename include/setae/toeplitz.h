/* setae/toeplitz.h: the product y = C x of the block-Toeplitz compliance matrix of a lattice patch
 * (the discrete engine, eq. 19), by zero-padded 2-D FFT or by the dense matrix.
 *
 * Sites. The N pillars sit at lattice index pairs (i_k, j_k), k = 0..N-1, any subset of a box
 * [i0, i1] x [j0, j1] (ni = i1 - i0 + 1 rows, nj = j1 - j0 + 1 columns). On the square lattice the
 * site is (i s, j s); on the hexagonal one it is ((i + j/2) s, j s sqrt(3)/2). Either way the
 * distance between two sites depends only on the index differences, so
 *
 *     C_kl = c(i_k - i_l, j_k - j_l),     c(di, dj) = c(-di, -dj)  (C symmetric),
 *
 * and C is block-Toeplitz in (i, j). This module does not know the lattice or the backing layer:
 * the caller gives c, as a table or as a callback (the compliance kernels live elsewhere). c is in
 * whatever units the caller uses (setae's are compliance x E_inf*, a length^-1); y has the units
 * of c times those of x.
 *
 * FFT path (Hockney's zero padding). The box is embedded in a P x Q grid, P >= 2 ni - 1 and
 * Q >= 2 nj - 1 (the smallest even 2^a 3^b 5^c sizes, or 1), on which the kernel laid out circularly,
 *     g(a, b) = c(a', b'),  a' = a (a < ni), a - P (a > P - ni), b' likewise, 0 elsewhere,
 * turns the aperiodic sum over the box into a circular convolution with no wrap-around. Its DFT
 * g^ is computed once at plan time (FFTW r2c); since g is real and even, g^ is real and only its
 * real part is kept, with the 1/(P Q) of the inverse folded in. A product is then
 *     scatter x into the grid (zero elsewhere), r2c, multiply by g^, c2r, gather y at the sites,
 * O(P Q log(P Q)) work and about 4.5 P Q doubles of memory (input grid, output grid, spectrum,
 * g^), plus the kernel table of (2 ni - 1)(2 nj - 1) doubles.
 * Rounding: |y_fft - y| <~ eps log2(P Q) max|g^| ||x||, with max|g^| = ||C_circ||_2 >= ||C||_2
 * (per entry it is smaller, the errors spread over the grid); the tests measure it.
 *
 * Dense path. The N x N matrix is built from the same kernel (N <= SETAE_TOEPLITZ_DENSE_MAX) and
 * y = C x is a plain O(N^2) matrix-vector product: for small N and as the reference.
 *
 * Reproducibility. One plan gives the same bits for the same x every time. Two plans of the same
 * patch may differ in the last bits: FFTW keeps wisdom per process, so an ESTIMATE plan made after
 * a MEASURE plan of the same size may use the measured algorithm (fftw_forget_wisdom resets it).
 *
 * Threads. setae_toeplitz_apply keeps its work arrays in the plan: it may be called any number of
 * times, from one thread at a time per plan; different plans may be applied concurrently.
 * setae_toeplitz_create and setae_toeplitz_free call FFTW's planner, which is not thread-safe:
 * call them from one thread at a time. */
#ifndef SETAE_TOEPLITZ_H
#define SETAE_TOEPLITZ_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The largest N of the dense path: 2^14 sites, a 2.1 GB matrix. */
#define SETAE_TOEPLITZ_DENSE_MAX 16384u

/* The largest box side ni or nj: the padded sizes must fit FFTW's int. */
#define SETAE_TOEPLITZ_SIDE_MAX 100000000L

/* Flags of setae_toeplitz_create_*, or-ed. 0: FFT path, FFTW_ESTIMATE. */
#define SETAE_TOEPLITZ_DENSE 1u   /* the dense path instead of the FFT (N <= DENSE_MAX) */
#define SETAE_TOEPLITZ_MEASURE 2u /* FFTW_MEASURE: slower planning (seconds), faster products */

/* The patch: n sites (i[k], j[k]), each inside the box [i0, i1] x [j0, j1], no two equal.
 * The arrays are read at create and not kept. */
typedef struct {
  long i0, i1, j0, j1;
  size_t n;
  const long *i;
  const long *j;
} setae_toeplitz_patch;

/* A kernel callback: writes c(di, dj) to *value and returns 0, or returns a nonzero code to
 * stop the plan (a negative setae status is passed on, anything else becomes
 * SETAE_ERR_INVALID). It is called once per difference pair with di > 0, or di == 0 and
 * dj >= 0, for |di| <= ni - 1 and |dj| <= nj - 1; the other half is c(-di, -dj) by symmetry. */
typedef int (*setae_toeplitz_kernel_fn)(long di, long dj, void *ctx, double *value);

typedef struct setae_toeplitz setae_toeplitz;

/* Plan from a table of c over the differences: c(di, dj) =
 *   table[(di + ni - 1) * (2 nj - 1) + (dj + nj - 1)],  |di| <= ni - 1, |dj| <= nj - 1,
 * (row-major, (2 ni - 1) x (2 nj - 1) values), which must be finite and exactly symmetric,
 * table(di, dj) == table(-di, -dj). The table is copied.
 * Returns SETAE_OK and *out, or (with *out = NULL):
 *   SETAE_ERR_INVALID  a NULL pointer, n = 0, i1 < i0 or j1 < j0, a side over
 *                      SETAE_TOEPLITZ_SIDE_MAX, a size that overflows, a site outside the box,
 *                      two equal sites, a non-finite or asymmetric table value, unknown flags;
 *   SETAE_ERR_UNSUPPORTED  SETAE_TOEPLITZ_DENSE with n > SETAE_TOEPLITZ_DENSE_MAX;
 *   SETAE_ERR_NOMEM    an allocation or an FFTW plan failed.
 * The caller frees the plan with setae_toeplitz_free. */
int setae_toeplitz_create_table(const setae_toeplitz_patch *patch, const double table[],
                                unsigned flags, setae_toeplitz **out);

/* Plan from a callback, filled once into the plan's table (see setae_toeplitz_kernel_fn). The
 * same codes as above; a non-finite value is SETAE_ERR_INVALID, a callback's failure its code. */
int setae_toeplitz_create_fn(const setae_toeplitz_patch *patch, setae_toeplitz_kernel_fn c,
                             void *ctx, unsigned flags, setae_toeplitz **out);

/* y = C x for the plan's N sites, in the order of patch.i/patch.j. y may equal x (in place);
 * otherwise they must not overlap. SETAE_ERR_INVALID for a NULL argument. Non-finite values in x
 * are not checked: the FFT path spreads them over every y. */
int setae_toeplitz_apply(setae_toeplitz *p, const double x[], double y[]);

/* Frees the plan (NULL allowed) and sets *p = NULL. */
void setae_toeplitz_free(setae_toeplitz **p);

/* N, the number of sites (0 for NULL). */
size_t setae_toeplitz_nsites(const setae_toeplitz *p);
/* 1 for a dense plan, 0 for an FFT plan (and for NULL). */
int setae_toeplitz_is_dense(const setae_toeplitz *p);
/* The padded FFT grid P x Q (0 x 0 for a dense plan or NULL). Either pointer may be NULL. */
void setae_toeplitz_grid(const setae_toeplitz *p, size_t *P, size_t *Q);
/* c(di, dj) from the plan's table; 0 outside |di| <= ni - 1, |dj| <= nj - 1 (and for NULL). */
double setae_toeplitz_kernel(const setae_toeplitz *p, long di, long dj);
/* Writes the dense N x N matrix, row-major, C[k N + l] = C_kl, into the caller's array of N^2
 * doubles (for a Cholesky path or a preconditioner). SETAE_ERR_INVALID for NULL,
 * SETAE_ERR_UNSUPPORTED for N > SETAE_TOEPLITZ_DENSE_MAX. */
int setae_toeplitz_dense_matrix(const setae_toeplitz *p, double C[]);

/* Issue 20: a per-site diagonal D added to the product, y = C x + D x (C = T + D with T the
 * block-Toeplitz part: pillars whose own compliance c0_k differs, D_k = c0_k - c(0, 0)). d has N
 * finite values (copied; NULL removes D). Both paths add D x after the product; the FFT's spectrum
 * and setae_toeplitz_kernel stay those of T, and setae_toeplitz_dense_matrix gives T + D.
 * SETAE_ERR_INVALID for a NULL plan or a non-finite value, SETAE_ERR_NOMEM. */
int setae_toeplitz_set_diagonal(setae_toeplitz *p, const double d[]);
/* The plan's D (N values), NULL when none. */
const double *setae_toeplitz_diagonal(const setae_toeplitz *p);

/* Issue 20: a dense plan of an explicit N x N matrix (row-major; copied), for sites that are not
 * on a lattice. C must be finite, exactly symmetric, and its diagonal constant (that of T: a
 * per-site part goes through setae_toeplitz_set_diagonal); setae_toeplitz_kernel(p, 0, 0) gives
 * that diagonal, 0 for any other difference. SETAE_ERR_INVALID for NULL, n = 0 or a matrix that
 * is not so; SETAE_ERR_UNSUPPORTED for n > SETAE_TOEPLITZ_DENSE_MAX; SETAE_ERR_NOMEM. */
int setae_toeplitz_create_matrix(size_t n, const double C[], setae_toeplitz **out);

#ifdef __cplusplus
}
#endif
#endif
