/* test_lattice.c: the pillar sites of a patch against a brute-force enumeration (counts, the site
 * set, positions, order, bounds), the hexagonal and square neighbour shells, the symmetries of the
 * site set, refusals (bad input, the size cap before any allocation, failed allocations), c0, and
 * the compliance table's symmetries and entries against positions computed here. */
#include "check.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "util/fault.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define NELEM(a) (sizeof(a) / sizeof((a)[0]))
static const double PI = 3.14159265358979323846;
static const double S3_2 = 0.86602540378443864676;

/* ---- an independent reference: a bitmap of (i, j) over a box, filled by brute force ---------- */

typedef struct {
  long B; /* |i|, |j| <= B */
  unsigned char *in;
  size_t n;
} ref_set;

static size_t ref_at(const ref_set *r, long i, long j) {
  return (size_t)(j + r->B) * (size_t)(2 * r->B + 1) + (size_t)(i + r->B);
}

static int ref_has(const ref_set *r, long i, long j) {
  if (labs(i) > r->B || labs(j) > r->B) return 0;
  return r->in[ref_at(r, i, j)];
}

/* Position from the formulas. */
static void ref_pos(setae_lattice t, double s, long i, long j, double *x, double *y) {
  if (t == SETAE_LATTICE_SQUARE) {
    *x = (double)i * s;
    *y = (double)j * s;
  } else {
    *x = ((double)i + (double)j / 2) * s;
    *y = (double)j * s * sqrt(3.0) / 2;
  }
}

/* Every (i, j) of a box of half-width B = 2 radius/s + 3, kept when hypot(x, y) <= radius(1+1e-12). */
static ref_set ref_build(setae_lattice t, double s, double radius) {
  ref_set r;
  r.B = (long)(2 * radius / s) + 3;
  r.n = 0;
  size_t side = (size_t)(2 * r.B + 1);
  r.in = calloc(side * side, 1);
  if (!r.in) {
    fprintf(stderr, "out of memory in the test\n");
    exit(2);
  }
  for (long j = -r.B; j <= r.B; j++)
    for (long i = -r.B; i <= r.B; i++) {
      double x, y;
      ref_pos(t, s, i, j, &x, &y);
      if (hypot(x, y) <= radius * (1 + 1e-12)) {
        r.in[ref_at(&r, i, j)] = 1;
        r.n++;
      }
    }
  return r;
}

/* ---- sites against the brute force ----------------------------------------------------------- */

static void check_sites(setae_lattice t, double s, double radius) {
  setae_lattice_sites *L = NULL;
  int st = setae_lattice_create(t, s, radius, &L);
  CHECK(st == SETAE_OK);
  if (st != SETAE_OK) return;
  ref_set r = ref_build(t, s, radius);
  size_t n = setae_lattice_n(L);
  if (n != r.n)
    fprintf(stderr, "lattice %d s %g radius %g: N = %zu, brute force %zu\n", (int)t, s, radius, n,
            r.n);
  CHECK(n == r.n);
  const long *I = setae_lattice_i(L), *J = setae_lattice_j(L);
  const double *X = setae_lattice_x(L), *Y = setae_lattice_y(L);
  int origin = 0, bad_member = 0, bad_pos = 0, bad_order = 0, dup = 0;
  long imin = 0, imax = 0, jmin = 0, jmax = 0;
  unsigned char *seen = calloc((size_t)(2 * r.B + 1) * (size_t)(2 * r.B + 1), 1);
  CHECK(seen != NULL);
  for (size_t k = 0; k < n && seen; k++) {
    if (I[k] == 0 && J[k] == 0) origin++;
    if (!ref_has(&r, I[k], J[k])) {
      bad_member++;
      continue;
    }
    if (seen[ref_at(&r, I[k], J[k])]++) dup++;
    double x, y;
    ref_pos(t, s, I[k], J[k], &x, &y);
    if (fabs(X[k] - x) > 1e-14 * (radius + s) || fabs(Y[k] - y) > 1e-14 * (radius + s)) bad_pos++;
    if (k > 0 && !(J[k] > J[k - 1] || (J[k] == J[k - 1] && I[k] > I[k - 1]))) bad_order++;
    if (I[k] < imin) imin = I[k];
    if (I[k] > imax) imax = I[k];
    if (J[k] < jmin) jmin = J[k];
    if (J[k] > jmax) jmax = J[k];
    long gi, gj;
    double gx, gy;
    CHECK(setae_lattice_site(L, k, &gi, &gj, &gx, &gy) == SETAE_OK && gi == I[k] && gj == J[k] &&
          gx == X[k] && gy == Y[k]);
  }
  CHECK(origin == 1);
  CHECK(bad_member == 0);
  CHECK(dup == 0);
  CHECK(bad_pos == 0);
  CHECK(bad_order == 0);
  long bi0, bi1, bj0, bj1;
  setae_lattice_bounds(L, &bi0, &bi1, &bj0, &bj1);
  CHECK(bi0 == imin && bi1 == imax && bj0 == jmin && bj1 == jmax);
  CHECK(bi0 == -bi1 && bj0 == -bj1);
  CHECK(setae_lattice_site(L, n, NULL, NULL, NULL, NULL) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_type(L) == t && setae_lattice_spacing(L) == s &&
        setae_lattice_radius(L) == radius);
  CHECK_CLOSE(setae_lattice_cell_area(L), t == SETAE_LATTICE_SQUARE ? s * s : S3_2 * s * s, 1e-15);

  /* symmetries of the site set, through positions mapped back to indices */
  int asym = 0;
  for (size_t k = 0; k < n; k++) {
    double x = X[k], y = Y[k];
    /* point reflection, mirror y -> -y, mirror x -> -x, rotation by 90 (square) or 60 degrees */
    double img[4][2] = {{-x, -y}, {x, -y}, {-x, y}, {0, 0}};
    if (t == SETAE_LATTICE_SQUARE) {
      img[3][0] = -y;
      img[3][1] = x;
    } else {
      img[3][0] = 0.5 * x - S3_2 * y;
      img[3][1] = S3_2 * x + 0.5 * y;
    }
    for (int m = 0; m < 4; m++) {
      long jj, ii;
      if (t == SETAE_LATTICE_SQUARE) {
        jj = lround(img[m][1] / s);
        ii = lround(img[m][0] / s);
      } else {
        jj = lround(img[m][1] / (s * S3_2));
        ii = lround(img[m][0] / s - (double)jj / 2);
      }
      double px, py;
      ref_pos(t, s, ii, jj, &px, &py);
      int found = fabs(px - img[m][0]) < 1e-9 * s && fabs(py - img[m][1]) < 1e-9 * s && seen &&
                  labs(ii) <= r.B && labs(jj) <= r.B && seen[ref_at(&r, ii, jj)];
      if (!found) asym++;
    }
  }
  if (asym) fprintf(stderr, "lattice %d radius %g: %d symmetry images missing\n", (int)t, radius, asym);
  CHECK(asym == 0);

  /* the neighbour shell: every site at least s from the patch edge has exactly 6 (hexagonal) or 4
   * (square) sites at distance s and none closer (checked on small patches, O(N^2)) */
  if (n <= 3000) {
    int bad_shell = 0, too_close = 0;
    for (size_t a = 0; a < n; a++) {
      if (hypot(X[a], Y[a]) > radius - s * (1 + 1e-9)) continue;
      int nb = 0;
      for (size_t b = 0; b < n; b++) {
        if (b == a) continue;
        double d = hypot(X[a] - X[b], Y[a] - Y[b]);
        if (fabs(d - s) <= 1e-12 * s) nb++;
        else if (d < s) too_close++;
      }
      if (nb != (t == SETAE_LATTICE_SQUARE ? 4 : 6)) bad_shell++;
    }
    CHECK(bad_shell == 0);
    CHECK(too_close == 0);
  }
  free(seen);
  free(r.in);
  setae_lattice_free(&L);
  CHECK(L == NULL);
}

/* Closed-form counts: Gauss's circle N(5) = 81 (the 12 sites (±3,±4),(±4,±3),(±5,0),(0,±5) on the
 * circle are inside), hexagonal shells 1 + 6 = 7 (radius s), 13 (s sqrt 3), 19 (2 s), 37 (3 s). */
static void check_known_counts(void) {
  struct {
    setae_lattice t;
    double radius;
    size_t n;
  } c[] = {{SETAE_LATTICE_SQUARE, 5.0, 81},       {SETAE_LATTICE_SQUARE, 0.99, 1},
           {SETAE_LATTICE_SQUARE, 1.0, 5},        {SETAE_LATTICE_SQUARE, sqrt(2.0), 9},
           {SETAE_LATTICE_HEXAGONAL, 1.0, 7},     {SETAE_LATTICE_HEXAGONAL, sqrt(3.0), 13},
           {SETAE_LATTICE_HEXAGONAL, 2.0, 19},    {SETAE_LATTICE_HEXAGONAL, 3.0, 37},
           {SETAE_LATTICE_HEXAGONAL, 0.5, 1}};
  for (size_t k = 0; k < NELEM(c); k++) {
    for (int sc = 0; sc < 3; sc++) { /* s = 1, 0.1, 3e-6: the same count in any unit */
      double s = sc == 0 ? 1.0 : sc == 1 ? 0.1 : 3e-6;
      setae_lattice_sites *L = NULL;
      CHECK(setae_lattice_create(c[k].t, s, c[k].radius * s, &L) == SETAE_OK);
      if (!L) continue;
      if (setae_lattice_n(L) != c[k].n)
        fprintf(stderr, "type %d radius %g s %g: N = %zu, want %zu\n", (int)c[k].t, c[k].radius, s,
                setae_lattice_n(L), c[k].n);
      CHECK(setae_lattice_n(L) == c[k].n);
      setae_lattice_free(&L);
    }
  }
}

static void check_refusals(void) {
  setae_lattice_sites *sentinel = (setae_lattice_sites *)&check_failures; /* never dereferenced */
  setae_lattice_sites *L = sentinel;
  double bad[] = {0.0, -1.0, NAN, INFINITY, -INFINITY};
  for (size_t k = 0; k < NELEM(bad); k++) {
    CHECK(setae_lattice_create(SETAE_LATTICE_SQUARE, bad[k], 10, &L) == SETAE_ERR_INVALID);
    CHECK(setae_lattice_create(SETAE_LATTICE_HEXAGONAL, 1, bad[k], &L) == SETAE_ERR_INVALID);
  }
  CHECK(setae_lattice_create((setae_lattice)7, 1, 10, &L) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_create(SETAE_LATTICE_SQUARE, 1, 10, NULL) == SETAE_ERR_INVALID);
  /* the cap, refused before anything is allocated or looped over (radius/s = 1e12 would be a
   * 1e24-site patch: returning at all shows the estimate came first) */
  CHECK(setae_lattice_create(SETAE_LATTICE_SQUARE, 1, 1e12, &L) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_create(SETAE_LATTICE_HEXAGONAL, 1e-300, 1e300, &L) == SETAE_ERR_INVALID);
  double rcap = sqrt((double)SETAE_LATTICE_N_MAX / PI); /* estimate = N_MAX on the square lattice */
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_ALLOC, 0); /* any allocation would fail: INVALID must come first */
  CHECK(setae_lattice_create(SETAE_LATTICE_SQUARE, 1, rcap * 1.01, &L) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_create(SETAE_LATTICE_HEXAGONAL, 1, rcap, &L) == SETAE_ERR_INVALID);
  CHECK(setae_fault_count(SETAE_FAULT_ALLOC) == 0);
  setae_fault_reset();
  CHECK(L == sentinel); /* untouched by every refusal */
  CHECK_CLOSE(setae_lattice_count_estimate(SETAE_LATTICE_SQUARE, 2, 20), PI * 100, 1e-15);
  CHECK_CLOSE(setae_lattice_count_estimate(SETAE_LATTICE_HEXAGONAL, 2, 20), PI * 100 / S3_2, 1e-15);
  CHECK(isnan(setae_lattice_count_estimate((setae_lattice)9, 2, 20)));

  /* failed allocations: NOMEM, nothing leaks (the sanitizer build checks), out untouched */
  for (long k = 0; k < 5; k++) {
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_ALLOC, k);
    L = sentinel;
    int st = setae_lattice_create(SETAE_LATTICE_HEXAGONAL, 1, 4.5, &L);
    if (k < 5 && setae_fault_count(SETAE_FAULT_ALLOC) > k) {
      CHECK(st == SETAE_ERR_NOMEM);
      CHECK(L == sentinel);
    }
    if (st == SETAE_OK) setae_lattice_free(&L);
  }
  setae_fault_reset();
  setae_lattice_free(NULL);
  L = NULL;
  setae_lattice_free(&L);
  CHECK(L == NULL);
}

static void check_distance(void) {
  CHECK_CLOSE(setae_lattice_distance(SETAE_LATTICE_SQUARE, 2, 3, 4), 10, 1e-15);
  for (long di = -4; di <= 4; di++)
    for (long dj = -4; dj <= 4; dj++) {
      double x, y;
      ref_pos(SETAE_LATTICE_HEXAGONAL, 0.7, di, dj, &x, &y);
      CHECK_CLOSE(setae_lattice_distance(SETAE_LATTICE_HEXAGONAL, 0.7, di, dj), hypot(x, y), 1e-14);
    }
  CHECK(isnan(setae_lattice_distance((setae_lattice)5, 1, 1, 1)));
}

static void check_c0(void) {
  /* b = 2, l = 10, nu = 0.3: lambda_f = pi 4 0.91 / 10, lambda_s = 4 */
  setae_fibril_array f = {1.0, 0.3, 2.0, 10.0, 5.0, SETAE_LATTICE_SQUARE, NAN};
  double c0 = 0;
  CHECK(setae_compliance_c0(&f, &c0) == SETAE_OK);
  CHECK_CLOSE(c0, 10.0 / (PI * 4 * 0.91) + 0.25, 1e-15);
  f.lambda_s = 3.0;
  CHECK(setae_compliance_c0(&f, &c0) == SETAE_OK);
  CHECK_CLOSE(c0, 10.0 / (PI * 4 * 0.91) + 1.0 / 3, 1e-15);
  setae_fibril_array g = f;
  g.lambda_s = -1;
  CHECK(setae_compliance_c0(&g, &c0) == SETAE_ERR_INVALID);
  g = f;
  g.nu = 0.51;
  CHECK(setae_compliance_c0(&g, &c0) == SETAE_ERR_INVALID);
  g = f;
  g.b = 0;
  CHECK(setae_compliance_c0(&g, &c0) == SETAE_ERR_INVALID);
  g = f;
  g.l = INFINITY;
  CHECK(setae_compliance_c0(&g, &c0) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_c0(NULL, &c0) == SETAE_ERR_INVALID);
  CHECK(setae_compliance_c0(&f, NULL) == SETAE_ERR_INVALID);
}

/* The table: centre c0, C(di,dj) = C(-di,-dj) exactly, the lattice's symmetries exactly, halfspace
 * entries against 1/(pi |x_j - x_k|) from the sites' own positions, layer entries against the
 * pointwise kernel, none = 0. */
static void check_table(setae_lattice t) {
  double s = 1.5, c0 = 2.75;
  setae_lattice_sites *L = NULL;
  CHECK(setae_lattice_create(t, s, 6.2 * s, &L) == SETAE_OK);
  if (!L) return;
  long i0, i1, j0, j1;
  setae_lattice_bounds(L, &i0, &i1, &j0, &j1);
  long dim = i1 - i0, djm = j1 - j0;
  size_t nx = (size_t)(2 * dim + 1), ny = (size_t)(2 * djm + 1);
  double *C = malloc(nx * ny * sizeof *C);
  CHECK(C != NULL);
  if (!C) return;
#define AT(di, dj) C[(size_t)((dj) + djm) * nx + (size_t)((di) + dim)]
  setae_backing_spec bks[3] = {{SETAE_BACKING_NONE, NAN, NAN},
                               {SETAE_BACKING_HALFSPACE, NAN, NAN},
                               {SETAE_BACKING_LAYER, 2.0 * s, 0.45}};
  for (int b = 0; b < 3; b++) {
    CHECK(setae_lattice_compliance_table(L, c0, &bks[b], dim, djm, C) == SETAE_OK);
    CHECK(AT(0, 0) == c0);
    int asym = 0, bad = 0;
    for (long dj = -djm; dj <= djm; dj++)
      for (long di = -dim; di <= dim; di++) {
        double v = AT(di, dj);
        if (v != AT(-di, -dj)) asym++;
        if (labs(dj) <= dim && labs(di) <= djm && v != AT(dj, di)) asym++; /* mirror x = y */
        if (t == SETAE_LATTICE_SQUARE) {
          if (v != AT(-di, dj)) asym++;
        } else {
          /* mirror y -> -y: (di, dj) -> (di + dj, -dj); rotation by 60: (di, dj) -> (-dj, di + dj) */
          if (labs(di + dj) <= dim && v != AT(di + dj, -dj)) asym++;
          if (labs(dj) <= dim && labs(di + dj) <= djm && v != AT(-dj, di + dj)) asym++;
        }
        if (b == 0 && !(di == 0 && dj == 0) && v != 0) bad++;
        if (b == 2 && !(di == 0 && dj == 0)) {
          double w = NAN;
          if (setae_compliance_offdiag(&bks[b], setae_lattice_distance(t, s, di, dj), &w) !=
                  SETAE_OK ||
              !(fabs(v - w) <= 1e-15 * fabs(w) + 1e-300))
            bad++;
        }
      }
    CHECK(asym == 0);
    CHECK(bad == 0);
  }
  /* halfspace, against every pair of sites' positions */
  CHECK(setae_lattice_compliance_table(L, c0, &bks[1], dim, djm, C) == SETAE_OK);
  size_t n = setae_lattice_n(L);
  const long *I = setae_lattice_i(L), *J = setae_lattice_j(L);
  const double *X = setae_lattice_x(L), *Y = setae_lattice_y(L);
  double worst = 0;
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++) {
      double want = a == b ? c0 : 1 / (PI * hypot(X[a] - X[b], Y[a] - Y[b]));
      double e = fabs(AT(I[a] - I[b], J[a] - J[b]) - want) / want;
      if (e > worst) worst = e;
    }
  printf("table type %d: N = %zu, grid %zu x %zu, halfspace entries vs positions: %.2e\n", (int)t, n,
         nx, ny, worst);
  CHECK(worst <= 1e-14);
  /* refusals */
  CHECK(setae_lattice_compliance_table(L, 0, &bks[1], dim, djm, C) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_compliance_table(L, NAN, &bks[1], dim, djm, C) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_compliance_table(L, c0, &bks[1], -1, djm, C) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_compliance_table(L, c0, NULL, dim, djm, C) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_compliance_table(NULL, c0, &bks[1], dim, djm, C) == SETAE_ERR_INVALID);
  setae_backing_spec bad = {SETAE_BACKING_LAYER, -1, 0.3};
  CHECK(setae_lattice_compliance_table(L, c0, &bad, dim, djm, C) == SETAE_ERR_INVALID);
  bad.H = 1;
  bad.nu = 0.6;
  CHECK(setae_lattice_compliance_table(L, c0, &bad, dim, djm, C) == SETAE_ERR_INVALID);
  bad.type = (setae_backing)11;
  CHECK(setae_lattice_compliance_table(L, c0, &bad, dim, djm, C) == SETAE_ERR_INVALID);
  /* a failing quadrature and a failing allocation come back as statuses */
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_GSL, 3);
  CHECK(setae_lattice_compliance_table(L, c0, &bks[2], dim, djm, C) == SETAE_ERR_SOLVER);
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_ALLOC, 0);
  CHECK(setae_lattice_compliance_table(L, c0, &bks[2], dim, djm, C) == SETAE_ERR_NOMEM);
  setae_fault_reset();
#undef AT
  free(C);
  setae_lattice_free(&L);
}

/* A layer table large enough to be interpolated (more than a thousand distinct distances inside
 * the cut) against the direct pointwise kernel, on a sample of entries: the error relative to the
 * half-space value 1/(pi d), and exact zeros beyond the cut. */
static void check_table_interpolated(setae_lattice t, double H, double nu) {
  double s = 1.0;
  setae_lattice_sites *L = NULL;
  CHECK(setae_lattice_create(t, s, 40 * s, &L) == SETAE_OK);
  if (!L) return;
  long i0, i1, j0, j1;
  setae_lattice_bounds(L, &i0, &i1, &j0, &j1);
  long dim = i1 - i0, djm = j1 - j0;
  size_t nx = (size_t)(2 * dim + 1), ny = (size_t)(2 * djm + 1);
  double *C = malloc(nx * ny * sizeof *C);
  CHECK(C != NULL);
  setae_backing_spec bk = {SETAE_BACKING_LAYER, H, nu};
  CHECK(C && setae_lattice_compliance_table(L, 1.0, &bk, dim, djm, C) == SETAE_OK);
  double worst = 0;
  int bad_cut = 0, bad = 0;
  size_t sampled = 0;
  for (size_t k = 0; C && k < nx * ny; k += 37) {
    long di = (long)(k % nx) - dim, dj = (long)(k / nx) - djm;
    if (di == 0 && dj == 0) continue;
    double d = setae_lattice_distance(t, s, di, dj), w = NAN;
    if (d / H > SETAE_LAYER_RHO_CUT) {
      if (C[k] != 0) bad_cut++;
      continue;
    }
    if (setae_compliance_offdiag(&bk, d, &w) != SETAE_OK) bad++;
    double e = fabs(C[k] - w) * PI * d;
    if (e > worst) worst = e;
    sampled++;
  }
  printf("interpolated layer table, type %d, H = %g s, nu = %g: %zu entries sampled, max |C - c| pi d"
         " = %.2e\n",
         (int)t, H, nu, sampled, worst);
  CHECK(bad == 0 && bad_cut == 0);
  CHECK(worst <= 1e-13);
  /* the interpolated path's failures: a quadrature inside a panel, the panel's allocation */
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_GSL, 100);
  CHECK(C && setae_lattice_compliance_table(L, 1.0, &bk, dim, djm, C) == SETAE_ERR_SOLVER);
  setae_fault_reset();
  setae_fault_arm(SETAE_FAULT_ALLOC, 1); /* 0: the cache, 1: the first panel */
  CHECK(C && setae_lattice_compliance_table(L, 1.0, &bk, dim, djm, C) == SETAE_ERR_NOMEM);
  setae_fault_reset();
  free(C);
  setae_lattice_free(&L);
}

int main(void) {
  double radii[] = {0.3, 1.0, 2.5, 5.0, 7.3, 12.05, 20.2, 57.9};
  for (size_t k = 0; k < NELEM(radii); k++) {
    check_sites(SETAE_LATTICE_SQUARE, 1.0, radii[k]);
    check_sites(SETAE_LATTICE_HEXAGONAL, 1.0, radii[k]);
    check_sites(SETAE_LATTICE_SQUARE, 0.37e-6, radii[k] * 0.37e-6);
    check_sites(SETAE_LATTICE_HEXAGONAL, 2.9e3, radii[k] * 2.9e3);
  }
  check_sites(SETAE_LATTICE_HEXAGONAL, 1.0, 150.3); /* ~8e4 sites */
  check_known_counts();
  check_refusals();
  check_distance();
  check_c0();
  check_table(SETAE_LATTICE_SQUARE);
  check_table(SETAE_LATTICE_HEXAGONAL);
  check_table_interpolated(SETAE_LATTICE_SQUARE, 4.0, 0.5);
  check_table_interpolated(SETAE_LATTICE_HEXAGONAL, 0.9, 0.3);
  CHECK_DONE();
}
