/* test_toeplitz.c: the lattice product y = C x (setae/toeplitz.h): FFT against dense, analytic
 * actions, symmetry, linearity, re-use of a plan, bad input and failed allocations. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "testkit.h"
#include "setae/error.h"
#include "setae/toeplitz.h"
#include "util/fault.h"

/* ---- patches ---- */

typedef struct {
  long *i, *j;
  size_t n, cap;
  long i0, i1, j0, j1;
} sites;

static void sites_add(sites *s, long i, long j) {
  if (s->n == s->cap) {
    s->cap = s->cap ? 2 * s->cap : 64;
    s->i = realloc(s->i, s->cap * sizeof *s->i);
    s->j = realloc(s->j, s->cap * sizeof *s->j);
    if (!s->i || !s->j) abort();
  }
  if (s->n == 0) {
    s->i0 = s->i1 = i;
    s->j0 = s->j1 = j;
  }
  if (i < s->i0) s->i0 = i;
  if (i > s->i1) s->i1 = i;
  if (j < s->j0) s->j0 = j;
  if (j > s->j1) s->j1 = j;
  s->i[s->n] = i;
  s->j[s->n] = j;
  s->n++;
}

static void sites_free(sites *s) {
  free(s->i);
  free(s->j);
  memset(s, 0, sizeof *s);
}

static setae_toeplitz_patch patch_of(const sites *s) {
  setae_toeplitz_patch p = {s->i0, s->i1, s->j0, s->j1, s->n, s->i, s->j};
  return p;
}

/* Lattice position of (i, j) at spacing 1: square (i, j), hexagonal (i + j/2, j sqrt(3)/2). */
static void lattice_xy(int hex, double i, double j, double *x, double *y) {
  *x = hex ? i + 0.5 * j : i;
  *y = hex ? j * 0.8660254037844386 : j;
}

/* The circular patch |x| <= R, in the order of a row scan. */
static sites circle(int hex, double R) {
  sites s = {0};
  long m = (long)ceil(2 * R) + 1;
  for (long i = -m; i <= m; i++)
    for (long j = -m; j <= m; j++) {
      double x, y;
      lattice_xy(hex, (double)i, (double)j, &x, &y);
      if (x * x + y * y <= R * R) sites_add(&s, i, j);
    }
  return s;
}

/* ---- kernels ---- */

typedef struct {
  int hex;
  long calls;
} halfspace_ctx;

/* Boussinesq: c = 1/(pi d), self term 1 (the benchmark's kernel). */
static int halfspace(long di, long dj, void *ctx, double *v) {
  halfspace_ctx *h = ctx;
  h->calls++;
  double x, y;
  lattice_xy(h->hex, (double)di, (double)dj, &x, &y);
  double d = sqrt(x * x + y * y);
  *v = d == 0 ? 1.0 : 1.0 / (3.14159265358979323846 * d);
  return 0;
}

static int identity(long di, long dj, void *ctx, double *v) {
  (void)ctx;
  *v = (di == 0 && dj == 0) ? 1.0 : 0.0;
  return 0;
}

typedef struct {
  double a, b;
} sep_ctx;

/* separable: c = a^|di| b^|dj| */
static int separable(long di, long dj, void *ctx, double *v) {
  const sep_ctx *s = ctx;
  *v = pow(s->a, (double)labs(di)) * pow(s->b, (double)labs(dj));
  return 0;
}

static int returns_nan(long di, long dj, void *ctx, double *v) {
  (void)ctx;
  *v = (di == 1 && dj == 0) ? NAN : 0.5;
  return 0;
}

static int fails_with(long di, long dj, void *ctx, double *v) {
  *v = 1;
  return (di == 0 && dj == 1) ? *(const int *)ctx : 0;
}

/* ---- vectors ---- */

/* uniform in [-1, 1) from the shared generator (the same bits as 2^-52 (x >> 11) - 1) */
static double urand_pm1(void) { return 2 * urand() - 1; }

static double *vec(size_t n) {
  double *v = malloc((n ? n : 1) * sizeof *v);
  if (!v) abort();
  return v;
}

static double *random_vec(size_t n) {
  double *v = vec(n);
  for (size_t k = 0; k < n; k++) v[k] = urand_pm1();
  return v;
}

static double maxabs(const double *v, size_t n) {
  double m = 0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(v[k]));
  return m;
}

static double maxdiff(const double *a, const double *b, size_t n) {
  double m = 0;
  for (size_t k = 0; k < n; k++) m = fmax(m, fabs(a[k] - b[k]));
  return m;
}

static double dot(const double *a, const double *b, size_t n) {
  double s = 0;
  for (size_t k = 0; k < n; k++) s += a[k] * b[k];
  return s;
}

static double worst_fft_vs_dense = 0, worst_over_bound = 0;

/* FFT against dense for the halfspace kernel and random x: max-norm relative error <= 1e-12.
 * Also the ratio to the rounding scale eps log2(PQ) max|C| |x|, with max|C| the largest row sum
 * sum_l |C_kl| (>= ||C||_2 for this symmetric C). */
static void fft_should_match_dense(const char *what, const sites *s, int hex) {
  setae_toeplitz_patch pa = patch_of(s);
  halfspace_ctx h = {hex, 0};
  setae_toeplitz *f = NULL, *d = NULL;
  CHECK(setae_toeplitz_create_fn(&pa, halfspace, &h, 0, &f) == SETAE_OK);
  CHECK(setae_toeplitz_create_fn(&pa, halfspace, &h, SETAE_TOEPLITZ_DENSE, &d) == SETAE_OK);
  if (!f || !d) goto done;
  CHECK(setae_toeplitz_nsites(f) == s->n && !setae_toeplitz_is_dense(f));
  CHECK(setae_toeplitz_is_dense(d));
  size_t n = s->n, P, Q;
  setae_toeplitz_grid(f, &P, &Q);
  CHECK(P >= 2 * (size_t)(s->i1 - s->i0) + 1 && Q >= 2 * (size_t)(s->j1 - s->j0) + 1);
  double *x = random_vec(n), *yf = vec(n), *yd = vec(n);
  CHECK(setae_toeplitz_apply(f, x, yf) == SETAE_OK);
  CHECK(setae_toeplitz_apply(d, x, yd) == SETAE_OK);
  double err = maxdiff(yf, yd, n) / maxabs(yd, n);
  double rowsum = 0; /* the largest row sum of |C| */
  for (size_t k = 0; k < n; k++) {
    double r = 0;
    for (size_t l = 0; l < n; l++)
      r += fabs(setae_toeplitz_kernel(f, s->i[k] - s->i[l], s->j[k] - s->j[l]));
    if (r > rowsum) rowsum = r;
  }
  double bound = DBL_EPSILON * log2(fmax(2.0, (double)(P * Q))) * rowsum * maxabs(x, n);
  double ratio = maxdiff(yf, yd, n) / bound;
  printf("  %-28s N = %6zu  grid %4zu x %-4zu  rel err %.2e  (err / eps log2(PQ) |C| |x| = %.3f)\n",
         what, n, P, Q, err, ratio);
  CHECK(err <= 1e-12);
  if (err > worst_fft_vs_dense) worst_fft_vs_dense = err;
  if (ratio > worst_over_bound) worst_over_bound = ratio;
  free(x);
  free(yf);
  free(yd);
done:
  setae_toeplitz_free(&f);
  setae_toeplitz_free(&d);
}

static void fft_should_match_dense_on_patches(void) {
  printf("FFT against dense, halfspace kernel 1/(pi d), random x in [-1, 1):\n");
  const double radii[] = {0, 1, 2.5, 7, 13.3, 30};
  char what[64];
  for (int hex = 0; hex <= 1; hex++)
    for (size_t r = 0; r < sizeof radii / sizeof *radii; r++) {
      sites s = circle(hex, radii[r]);
      snprintf(what, sizeof what, "%s circle R = %g", hex ? "hexagonal" : "square", radii[r]);
      fft_should_match_dense(what, &s, hex);
      sites_free(&s);
    }
  /* a 1 x N line, an N x 1 column */
  sites line = {0}, col = {0};
  for (long k = 0; k < 500; k++) {
    sites_add(&line, 4, k - 250);
    sites_add(&col, k + 7, -2);
  }
  fft_should_match_dense("line 1 x 500", &line, 0);
  fft_should_match_dense("column 500 x 1", &col, 1);
  sites_free(&line);
  sites_free(&col);
  /* an asymmetric box, a random half of it, in random order, the box wider than the sites */
  sites a = {0};
  for (long i = -3; i <= 9; i++)
    for (long j = 11; j <= 70; j++)
      if (urand_pm1() > 0) sites_add(&a, i, j);
  for (size_t k = a.n - 1; k > 0; k--) { /* shuffle */
    size_t m = (size_t)((urand_pm1() + 1) * 0.5 * (double)(k + 1));
    if (m > k) m = k;
    long ti = a.i[k], tj = a.j[k];
    a.i[k] = a.i[m];
    a.j[k] = a.j[m];
    a.i[m] = ti;
    a.j[m] = tj;
  }
  a.i0 = -5;
  a.j1 = 75;
  fft_should_match_dense("asymmetric box, shuffled", &a, 0);
  fft_should_match_dense("asymmetric box, hexagonal", &a, 1);
  sites_free(&a);
  printf("worst FFT/dense rel err %.2e; worst err / (eps log2(PQ) |C| |x|) %.3f\n",
         worst_fft_vs_dense, worst_over_bound);
}

/* The identity kernel: y = x, bit for bit on the dense path, to FFT rounding on the FFT path. */
static void identity_kernel_should_give_x(void) {
  sites s = circle(1, 17);
  setae_toeplitz_patch pa = patch_of(&s);
  for (unsigned flags = 0; flags <= SETAE_TOEPLITZ_DENSE; flags += SETAE_TOEPLITZ_DENSE) {
    setae_toeplitz *p = NULL;
    CHECK(setae_toeplitz_create_fn(&pa, identity, NULL, flags, &p) == SETAE_OK);
    if (!p) continue;
    double *x = random_vec(s.n), *y = vec(s.n);
    CHECK(setae_toeplitz_apply(p, x, y) == SETAE_OK);
    double err = maxdiff(x, y, s.n) / maxabs(x, s.n);
    printf("identity kernel, %s: max |y - x| / |x| = %.2e\n", flags ? "dense" : "FFT", err);
    if (flags)
      CHECK(err == 0);
    else
      CHECK(err <= 4 * DBL_EPSILON * log2(1e4));
    free(x);
    free(y);
    setae_toeplitz_free(&p);
  }
  sites_free(&s);
}

/* sum_{i'=0}^{n-1} a^|i - i'| in closed form */
static double geom_row(double a, long i, long n) {
  return (1 - pow(a, (double)(i + 1))) / (1 - a) + (1 - pow(a, (double)(n - i))) / (1 - a) - 1;
}

/* The separable kernel a^|di| b^|dj| on a full box with x = 1: y is a product of two geometric
 * sums. A point load at one site: y is the kernel itself. */
static void separable_kernel_should_match_closed_form(void) {
  sep_ctx c = {0.7, -0.45};
  const long ni = 23, nj = 41;
  sites s = {0};
  for (long i = 0; i < ni; i++)
    for (long j = 0; j < nj; j++) sites_add(&s, i + 100, j - 1000);
  setae_toeplitz_patch pa = patch_of(&s);
  for (unsigned flags = 0; flags <= SETAE_TOEPLITZ_DENSE; flags += SETAE_TOEPLITZ_DENSE) {
    setae_toeplitz *p = NULL;
    CHECK(setae_toeplitz_create_fn(&pa, separable, &c, flags, &p) == SETAE_OK);
    if (!p) continue;
    double *x = vec(s.n), *y = vec(s.n), *want = vec(s.n);
    for (size_t k = 0; k < s.n; k++) {
      x[k] = 1;
      want[k] = geom_row(c.a, s.i[k] - 100, ni) * geom_row(c.b, s.j[k] + 1000, nj);
    }
    CHECK(setae_toeplitz_apply(p, x, y) == SETAE_OK);
    double e1 = maxdiff(y, want, s.n) / maxabs(want, s.n);
    size_t k0 = 5 * (size_t)nj + 30; /* the point load at (105, -970) */
    for (size_t k = 0; k < s.n; k++) {
      x[k] = k == k0 ? 1 : 0;
      want[k] = pow(c.a, (double)labs(s.i[k] - 105)) * pow(c.b, (double)labs(s.j[k] + 970));
    }
    CHECK(setae_toeplitz_apply(p, x, y) == SETAE_OK);
    double e2 = maxdiff(y, want, s.n); /* |want| <= 1 */
    printf("separable kernel, %s: x = 1: rel err %.2e; point load: abs err %.2e\n",
           flags ? "dense" : "FFT", e1, e2);
    CHECK(e1 <= 1e-14 && e2 <= 1e-14);
    free(x);
    free(y);
    free(want);
    setae_toeplitz_free(&p);
  }
  sites_free(&s);
}

/* The FFT operator is symmetric, linear, re-usable (the same x gives the same bits after other
 * products) and works in place. */
static void fft_product_should_be_symmetric_linear_and_repeatable(void) {
  sites s = circle(0, 21.5);
  setae_toeplitz_patch pa = patch_of(&s);
  halfspace_ctx h = {0, 0};
  setae_toeplitz *p = NULL;
  CHECK(setae_toeplitz_create_fn(&pa, halfspace, &h, 0, &p) == SETAE_OK);
  if (!p) {
    sites_free(&s);
    return;
  }
  size_t n = s.n;
  double *x = random_vec(n), *z = random_vec(n), *cx = vec(n), *cz = vec(n), *w = vec(n),
         *cw = vec(n), *again = vec(n);
  CHECK(setae_toeplitz_apply(p, x, cx) == SETAE_OK);
  CHECK(setae_toeplitz_apply(p, z, cz) == SETAE_OK);
  double sym = fabs(dot(cx, z, n) - dot(x, cz, n)) / (sqrt(dot(cx, cx, n) * dot(z, z, n)));
  const double al = 0.37, be = -2.5;
  for (size_t k = 0; k < n; k++) w[k] = al * x[k] + be * z[k];
  CHECK(setae_toeplitz_apply(p, w, cw) == SETAE_OK);
  double lin = 0;
  for (size_t k = 0; k < n; k++) lin = fmax(lin, fabs(cw[k] - (al * cx[k] + be * cz[k])));
  lin /= maxabs(cw, n);
  CHECK(setae_toeplitz_apply(p, x, again) == SETAE_OK);
  int same = memcmp(again, cx, n * sizeof *cx) == 0;
  memcpy(again, x, n * sizeof *x);
  CHECK(setae_toeplitz_apply(p, again, again) == SETAE_OK); /* in place */
  int inplace = memcmp(again, cx, n * sizeof *cx) == 0;
  printf("FFT, N = %zu: |(Cx).z - x.(Cz)| / (|Cx||z|) = %.2e; linearity %.2e; repeat %s; "
         "in place %s\n",
         n, sym, lin, same ? "bitwise equal" : "DIFFERS", inplace ? "bitwise equal" : "DIFFERS");
  CHECK(sym <= 1e-14);
  CHECK(lin <= 1e-14);
  CHECK(same);
  CHECK(inplace);
  /* the callback saw each difference pair of its half once */
  size_t T = (2 * (size_t)(s.i1 - s.i0) + 1) * (2 * (size_t)(s.j1 - s.j0) + 1);
  CHECK((size_t)h.calls == (T + 1) / 2);

  /* the dense path in place, FFTW_MEASURE, the table constructor, the matrix export */
  setae_toeplitz *d = NULL, *m = NULL, *t = NULL;
  CHECK(setae_toeplitz_create_fn(&pa, halfspace, &h, SETAE_TOEPLITZ_DENSE, &d) == SETAE_OK);
  CHECK(setae_toeplitz_create_fn(&pa, halfspace, &h, SETAE_TOEPLITZ_MEASURE, &m) == SETAE_OK);
  double *table = vec(T);
  long mi = s.i1 - s.i0, mj = s.j1 - s.j0;
  for (size_t q = 0; q < T; q++)
    table[q] = setae_toeplitz_kernel(p, (long)(q / (size_t)(2 * mj + 1)) - mi,
                                     (long)(q % (size_t)(2 * mj + 1)) - mj);
  CHECK(setae_toeplitz_create_table(&pa, table, 0, &t) == SETAE_OK);
  if (d && m && t) {
    memcpy(again, x, n * sizeof *x);
    CHECK(setae_toeplitz_apply(d, again, again) == SETAE_OK);
    double ed = maxdiff(again, cx, n) / maxabs(cx, n);
    CHECK(setae_toeplitz_apply(m, x, again) == SETAE_OK);
    double em = maxdiff(again, cx, n) / maxabs(cx, n);
    /* (FFTW_ESTIMATE reuses the wisdom of the MEASURE plan above: another algorithm, so the
     * table plan agrees with p to rounding, not bit for bit; its kernel is p's exactly) */
    CHECK(setae_toeplitz_apply(t, x, again) == SETAE_OK);
    double et = maxdiff(again, cx, n) / maxabs(cx, n);
    int same_kernel = 1;
    for (long di = -mi; di <= mi; di++)
      for (long dj = -mj; dj <= mj; dj++)
        same_kernel &= setae_toeplitz_kernel(t, di, dj) == setae_toeplitz_kernel(p, di, dj);
    printf("dense in place vs FFT %.2e; FFTW_MEASURE vs ESTIMATE %.2e; table plan vs callback "
           "plan %.2e, kernel %s\n",
           ed, em, et, same_kernel ? "bitwise equal" : "DIFFERS");
    CHECK(ed <= 1e-12 && em <= 1e-13 && et <= 1e-13 && same_kernel);
    double *C1 = vec(n * n), *C2 = vec(n * n);
    CHECK(setae_toeplitz_dense_matrix(p, C1) == SETAE_OK);
    CHECK(setae_toeplitz_dense_matrix(d, C2) == SETAE_OK);
    CHECK(memcmp(C1, C2, n * n * sizeof *C1) == 0);
    CHECK(C1[0] == 1.0 && C1[1] == setae_toeplitz_kernel(p, s.i[0] - s.i[1], s.j[0] - s.j[1]));
    int symm = 1;
    for (size_t k = 0; k < n; k++)
      for (size_t l = 0; l < k; l++) symm &= C1[k * n + l] == C1[l * n + k];
    CHECK(symm);
    free(C1);
    free(C2);
  }
  CHECK(setae_toeplitz_kernel(p, mi + 1, 0) == 0 && setae_toeplitz_kernel(p, 0, -mj - 1) == 0);
  CHECK(setae_toeplitz_kernel(p, 0, 0) == 1.0);
  free(table);
  setae_toeplitz_free(&d);
  setae_toeplitz_free(&m);
  setae_toeplitz_free(&t);
  setae_toeplitz_free(&p);
  CHECK(p == NULL);
  free(x);
  free(z);
  free(cx);
  free(cz);
  free(w);
  free(cw);
  free(again);
  sites_free(&s);
}

/* create refuses with the documented code and leaves *out NULL */
#define REFUSED_TABLE(pa, tab, flags, code)                                                        \
  do {                                                                                             \
    setae_toeplitz *o_ = (setae_toeplitz *)&o_;                                                    \
    CHECK(setae_toeplitz_create_table(pa, tab, flags, &o_) == (code));                             \
    CHECK(o_ == NULL);                                                                             \
  } while (0)
#define REFUSED_FN(pa, fn, ctx, flags, code)                                                       \
  do {                                                                                             \
    setae_toeplitz *o_ = (setae_toeplitz *)&o_;                                                    \
    CHECK(setae_toeplitz_create_fn(pa, fn, ctx, flags, &o_) == (code));                            \
    CHECK(o_ == NULL);                                                                             \
  } while (0)

static void bad_input_should_be_refused(void) {
  long ii[3] = {0, 1, 1}, jj[3] = {0, 0, 1};
  setae_toeplitz_patch ok = {0, 1, 0, 1, 3, ii, jj};
  double tab[9] = {0.1, 0.2, 0.3, 0.4, 1.0, 0.4, 0.3, 0.2, 0.1}; /* 3 x 3, centrosymmetric */
  setae_toeplitz *p = NULL;
  CHECK(setae_toeplitz_create_table(&ok, tab, 0, &p) == SETAE_OK);
  if (p) { /* the 3 x 3 check by hand: C_01 = c(-1, 0) = tab[1], C_12 = c(0, -1) = tab[3] ... */
    double x[3] = {1, 2, 3}, y[3];
    CHECK(setae_toeplitz_apply(p, x, y) == SETAE_OK);
    CHECK_CLOSE(y[0], 1.0 * 1 + tab[1] * 2 + tab[0] * 3, 1e-15);
    CHECK_CLOSE(y[1], tab[7] * 1 + 1.0 * 2 + tab[3] * 3, 1e-15);
    CHECK_CLOSE(y[2], tab[8] * 1 + tab[5] * 2 + 1.0 * 3, 1e-15);
    CHECK(setae_toeplitz_apply(NULL, x, y) == SETAE_ERR_INVALID);
    CHECK(setae_toeplitz_apply(p, NULL, y) == SETAE_ERR_INVALID);
    CHECK(setae_toeplitz_apply(p, x, NULL) == SETAE_ERR_INVALID);
    CHECK(setae_toeplitz_dense_matrix(p, NULL) == SETAE_ERR_INVALID);
  }
  setae_toeplitz_free(&p);
  setae_toeplitz_free(&p); /* a NULL handle is fine */
  setae_toeplitz_free(NULL);
  CHECK(setae_toeplitz_dense_matrix(NULL, tab) == SETAE_ERR_INVALID);
  CHECK(setae_toeplitz_nsites(NULL) == 0 && setae_toeplitz_kernel(NULL, 0, 0) == 0);

  CHECK(setae_toeplitz_create_table(&ok, tab, 0, NULL) == SETAE_ERR_INVALID);
  REFUSED_TABLE(NULL, tab, 0, SETAE_ERR_INVALID);
  REFUSED_TABLE(&ok, NULL, 0, SETAE_ERR_INVALID);
  REFUSED_FN(&ok, NULL, NULL, 0, SETAE_ERR_INVALID);
  REFUSED_TABLE(&ok, tab, 4u, SETAE_ERR_INVALID); /* unknown flag */
  setae_toeplitz_patch b = ok;
  b.n = 0;
  REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
  b = ok;
  b.i = NULL;
  REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
  b = ok;
  b.j = NULL;
  REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
  b = ok;
  b.i1 = -1; /* empty box */
  REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
  /* a site outside the box, on each side */
  long out_i[4][3] = {{-1, 1, 1}, {0, 2, 1}, {0, 1, 1}, {0, 1, 1}};
  long out_j[4][3] = {{0, 0, 1}, {0, 0, 1}, {0, -1, 1}, {0, 0, 2}};
  for (int s = 0; s < 4; s++) {
    b = ok;
    b.i = out_i[s];
    b.j = out_j[s];
    REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
    REFUSED_TABLE(&b, tab, SETAE_TOEPLITZ_DENSE, SETAE_ERR_INVALID);
  }
  /* duplicate sites */
  long dup_i[3] = {1, 0, 1}, dup_j[3] = {1, 0, 1};
  b = ok;
  b.i = dup_i;
  b.j = dup_j;
  REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
  REFUSED_TABLE(&b, tab, SETAE_TOEPLITZ_DENSE, SETAE_ERR_INVALID);
  /* kernel values: NaN, inf, asymmetric; a callback's NaN and its failure codes */
  double bad[9];
  const double vals[3] = {NAN, INFINITY, -INFINITY};
  for (int v = 0; v < 3; v++) {
    memcpy(bad, tab, sizeof bad);
    bad[2] = bad[6] = vals[v];
    REFUSED_TABLE(&ok, bad, 0, SETAE_ERR_INVALID);
  }
  memcpy(bad, tab, sizeof bad);
  bad[5] = nextafter(bad[5], 1.0); /* c(0, 1) != c(0, -1) by one ulp */
  REFUSED_TABLE(&ok, bad, 0, SETAE_ERR_INVALID);
  REFUSED_FN(&ok, returns_nan, NULL, 0, SETAE_ERR_INVALID);
  REFUSED_FN(&ok, returns_nan, NULL, SETAE_TOEPLITZ_DENSE, SETAE_ERR_INVALID);
  int code = SETAE_ERR_ROOT;
  REFUSED_FN(&ok, fails_with, &code, 0, SETAE_ERR_ROOT); /* passed on */
  code = 3;
  REFUSED_FN(&ok, fails_with, &code, 0, SETAE_ERR_INVALID); /* not a setae failure code */
  /* sizes: a box of every long, a side over the limit, the dense cap */
  b = ok;
  b.i0 = LONG_MIN;
  b.i1 = LONG_MAX;
  REFUSED_TABLE(&b, tab, 0, SETAE_ERR_INVALID);
  b = ok;
  b.j1 = SETAE_TOEPLITZ_SIDE_MAX; /* nj = SIDE_MAX + 1 */
  REFUSED_FN(&b, identity, NULL, 0, SETAE_ERR_INVALID);
  size_t big = SETAE_TOEPLITZ_DENSE_MAX + 1;
  long *bi = calloc(big, sizeof *bi), *bj = malloc(big * sizeof *bj);
  if (!bi || !bj) abort();
  for (size_t k = 0; k < big; k++) bj[k] = (long)k;
  setae_toeplitz_patch line = {0, 0, 0, (long)big - 1, big, bi, bj};
  REFUSED_FN(&line, identity, NULL, SETAE_TOEPLITZ_DENSE, SETAE_ERR_UNSUPPORTED);
  CHECK(setae_toeplitz_create_fn(&line, identity, NULL, 0, &p) == SETAE_OK); /* FFT: fine */
  double *C = malloc(sizeof *C);
  CHECK(setae_toeplitz_dense_matrix(p, C) == SETAE_ERR_UNSUPPORTED);
  free(C);
  setae_toeplitz_free(&p);
  free(bi);
  free(bj);
}

/* Every allocation and FFTW plan of create, failed in turn: SETAE_ERR_NOMEM, nothing leaked
 * (the sanitizer build checks), *out NULL; past the last one the plan is made. */
static void failed_allocations_should_give_nomem(void) {
  sites s = circle(0, 3);
  setae_toeplitz_patch pa = patch_of(&s);
  halfspace_ctx h = {0, 0};
  for (unsigned flags = 0; flags <= SETAE_TOEPLITZ_DENSE; flags += SETAE_TOEPLITZ_DENSE) {
    long k;
    int st = SETAE_ERR_NOMEM;
    for (k = 0; k < 40 && st == SETAE_ERR_NOMEM; k++) {
      setae_fault_reset();
      setae_fault_arm(SETAE_FAULT_ALLOC, k);
      setae_toeplitz *p = (setae_toeplitz *)&p;
      st = setae_toeplitz_create_fn(&pa, halfspace, &h, flags, &p);
      CHECK((st == SETAE_ERR_NOMEM && p == NULL) || (st == SETAE_OK && p != NULL));
      setae_toeplitz_free(&p);
    }
    setae_fault_reset();
    printf("%s path: %ld allocation sites failed in turn, each SETAE_ERR_NOMEM\n",
           flags ? "dense" : "FFT", k - 1);
    CHECK(st == SETAE_OK);
    CHECK(k - 1 >= (flags ? 5 : 10)); /* bo, sorted, plan, table (+ C, xw | off, 4 arrays, 2 plans) */
  }
  sites_free(&s);
}

int main(void) {
  rng_state = 0x9e3779b97f4a7c15u; /* this test's own sequence */
  fft_should_match_dense_on_patches();
  identity_kernel_should_give_x();
  separable_kernel_should_match_closed_form();
  fft_product_should_be_symmetric_linear_and_repeatable();
  bad_input_should_be_refused();
  failed_allocations_should_give_nomem();
  CHECK_DONE();
}
