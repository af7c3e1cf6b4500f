/* lattice.c: the pillar sites of a patch on a square or hexagonal lattice (setae/lattice.h). */
#include "setae/lattice.h"

#include <float.h>
#include <limits.h>
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "util/fault.h"

struct setae_lattice_sites {
  setae_lattice type;
  double spacing, radius;
  size_t n;
  long *i, *j;
  double *x, *y;
  long imin, imax, jmin, jmax;
};

static const double SQRT3_2 = 0.86602540378443864676; /* sqrt(3)/2 */

static int type_known(setae_lattice type) {
  return type == SETAE_LATTICE_SQUARE || type == SETAE_LATTICE_HEXAGONAL;
}

static double cell_area(setae_lattice type, double s) {
  return type == SETAE_LATTICE_SQUARE ? s * s : SQRT3_2 * s * s;
}

double setae_lattice_count_estimate(setae_lattice type, double spacing, double radius) {
  if (!type_known(type)) return NAN;
  double r = radius / spacing; /* in lattice units first: no overflow of radius^2 for sane ratios */
  return M_PI * r * r / (type == SETAE_LATTICE_SQUARE ? 1.0 : SQRT3_2);
}

/* The patch in lattice units: the integer form q(i, j) <= T, where q = i^2 + j^2 (square) or
 * (2i + j)^2 + 3j^2 (hexagonal, = 4 |x|^2/s^2) and T the matching bound with the rounding slack. */
typedef struct {
  setae_lattice type;
  double T;
  long jmax;
} patch;

static double q_of(const patch *p, long i, long j) {
  if (p->type == SETAE_LATTICE_SQUARE) return (double)i * (double)i + (double)j * (double)j;
  double m = 2.0 * (double)i + (double)j;
  return m * m + 3.0 * (double)j * (double)j;
}

/* Range ilo..ihi of row j inside the patch; ilo > ihi when the row is empty. The exact integer test
 * decides; sqrt only gives the start. */
static void row_range(const patch *p, long j, long *ilo, long *ihi) {
  double jj = (double)j, rem;
  long hi;
  if (p->type == SETAE_LATTICE_SQUARE) {
    rem = p->T - jj * jj;
    hi = rem >= 0 ? (long)floor(sqrt(rem)) : -1;
  } else {
    /* (2i + j)^2 <= T - 3 j^2: 2i + j <= m, i <= (m - j)/2 */
    rem = p->T - 3.0 * jj * jj;
    hi = rem >= 0 ? (long)floor((floor(sqrt(rem)) - jj) / 2.0) : -(labs(j) + 2);
  }
  if (rem < 0) {
    *ilo = 1;
    *ihi = 0;
    return;
  }
  while (q_of(p, hi + 1, j) <= p->T) hi++;
  while (hi >= -labs(j) - 1 && q_of(p, hi, j) > p->T) hi--;
  /* symmetry (i, j) -> (-i, -j) maps row j to row -j; within a row the set is an interval around
   * the centre i = -j/2 (hexagonal) or 0 (square): the lower end mirrors the upper one */
  long lo = p->type == SETAE_LATTICE_SQUARE ? -hi : -hi - j;
  if (q_of(p, hi, j) > p->T) { /* nothing in this row */
    *ilo = 1;
    *ihi = 0;
    return;
  }
  *ilo = lo;
  *ihi = hi;
}

/* The sites' arrays for n sites of a lattice (i, j, x, y; the rest zero), or NULL when out of
 * memory (nothing left allocated). */
static setae_lattice_sites *lattice_alloc(setae_lattice type, double spacing, size_t n) {
  setae_lattice_sites *L = setae_calloc(1, sizeof *L);
  if (!L) return NULL;
  L->i = setae_malloc(n * sizeof *L->i);
  L->j = setae_malloc(n * sizeof *L->j);
  L->x = setae_malloc(n * sizeof *L->x);
  L->y = setae_malloc(n * sizeof *L->y);
  if (!L->i || !L->j || !L->x || !L->y) {
    setae_lattice_free(&L);
    return NULL;
  }
  L->type = type;
  L->spacing = spacing;
  return L;
}

int setae_lattice_create(setae_lattice type, double spacing, double radius,
                         setae_lattice_sites **out) {
  if (!out || !type_known(type) || !isfinite(spacing) || !(spacing > 0) || !isfinite(radius) ||
      !(radius > 0))
    return SETAE_ERR_INVALID;
  double est = setae_lattice_count_estimate(type, spacing, radius);
  if (!(est <= (double)SETAE_LATTICE_N_MAX)) return SETAE_ERR_INVALID; /* before any loop */
  patch p;
  p.type = type;
  double r = radius / spacing;
  p.T = (type == SETAE_LATTICE_SQUARE ? r * r : 4.0 * r * r) * (1.0 + 8.0 * DBL_EPSILON);
  p.jmax = type == SETAE_LATTICE_SQUARE ? (long)floor(sqrt(p.T)) : (long)floor(sqrt(p.T / 3.0));
  /* exact count first */
  size_t n = 0;
  for (long j = -p.jmax; j <= p.jmax; j++) {
    long lo, hi;
    row_range(&p, j, &lo, &hi);
    if (hi >= lo) n += (size_t)(hi - lo + 1);
  }
  if (n > SETAE_LATTICE_N_MAX || n == 0) return SETAE_ERR_INVALID;
  setae_lattice_sites *L = lattice_alloc(type, spacing, n);
  if (!L) return SETAE_ERR_NOMEM;
  L->radius = radius;
  L->n = n;
  L->imin = L->jmin = 0;
  L->imax = L->jmax = 0;
  size_t k = 0;
  double dy = type == SETAE_LATTICE_SQUARE ? spacing : SQRT3_2 * spacing;
  for (long j = -p.jmax; j <= p.jmax; j++) {
    long lo, hi;
    row_range(&p, j, &lo, &hi);
    for (long i = lo; i <= hi; i++, k++) {
      L->i[k] = i;
      L->j[k] = j;
      L->x[k] = type == SETAE_LATTICE_SQUARE ? (double)i * spacing
                                              : ((double)i + 0.5 * (double)j) * spacing;
      L->y[k] = (double)j * dy;
      if (i < L->imin) L->imin = i;
      if (i > L->imax) L->imax = i;
      if (j < L->jmin) L->jmin = j;
      if (j > L->jmax) L->jmax = j;
    }
  }
  *out = L;
  return SETAE_OK;
}

/* A rectangle of nx x ny sites (setae/lattice.h): rows t = 0..ny-1 of nx sites each; square rows
 * are aligned, hexagonal rows alternate by half a spacing (the odd rows shifted by +s/2). The
 * index pairs are (il + k - floor(j/2) [hexagonal], j = jl + t) with il, jl the lower halves, and
 * the positions are those of the lattice moved by the constant that puts the sites' centroid at
 * the origin (only index differences enter the compliance). */
int setae_lattice_create_rect(setae_lattice type, double spacing, long nx, long ny,
                              setae_lattice_sites **out) {
  if (!out || !type_known(type) || !isfinite(spacing) || !(spacing > 0) || nx < 1 || ny < 1 ||
      nx > SETAE_LATTICE_N_MAX || ny > SETAE_LATTICE_N_MAX ||
      (double)nx * (double)ny > (double)SETAE_LATTICE_N_MAX)
    return SETAE_ERR_INVALID;
  size_t n = (size_t)nx * (size_t)ny;
  setae_lattice_sites *L = lattice_alloc(type, spacing, n);
  if (!L) return SETAE_ERR_NOMEM;
  L->n = n;
  int hex = type == SETAE_LATTICE_HEXAGONAL;
  double dy = hex ? SQRT3_2 * spacing : spacing;
  long il = -(nx - 1) / 2, jl = -(ny - 1) / 2;
  /* the centroid in lattice units: x of row t is (il + k + o_t/2), o_t = 1 on odd rows j */
  long n_odd = 0;
  for (long t = 0; t < ny; t++) n_odd += ((jl + t) % 2 != 0);
  double xc = (double)il + 0.5 * (double)(nx - 1) + (hex ? 0.5 * (double)n_odd / (double)ny : 0.0);
  double yc = (double)jl + 0.5 * (double)(ny - 1);
  size_t q = 0;
  double rmax = 0;
  L->imin = L->jmin = LONG_MAX;
  L->imax = L->jmax = LONG_MIN;
  for (long t = 0; t < ny; t++) {
    long j = jl + t;
    long odd = j % 2 != 0;
    long fl = (j - odd) / 2; /* floor(j/2) */
    for (long k = 0; k < nx; k++, q++) {
      long i = il + k - (hex ? fl : 0);
      L->i[q] = i;
      L->j[q] = j;
      L->x[q] = ((double)(il + k) + (hex ? 0.5 * (double)odd : 0.0) - xc) * spacing;
      L->y[q] = ((double)j - yc) * dy;
      rmax = fmax(rmax, hypot(L->x[q], L->y[q]));
      if (i < L->imin) L->imin = i;
      if (i > L->imax) L->imax = i;
      if (j < L->jmin) L->jmin = j;
      if (j > L->jmax) L->jmax = j;
    }
  }
  L->radius = rmax > 0 ? rmax : 0.5 * spacing;
  *out = L;
  return SETAE_OK;
}

void setae_lattice_free(setae_lattice_sites **L) {
  if (!L || !*L) return;
  free((*L)->i);
  free((*L)->j);
  free((*L)->x);
  free((*L)->y);
  free(*L);
  *L = NULL;
}

setae_lattice setae_lattice_type(const setae_lattice_sites *L) { return L->type; }
double setae_lattice_spacing(const setae_lattice_sites *L) { return L->spacing; }
double setae_lattice_radius(const setae_lattice_sites *L) { return L->radius; }
double setae_lattice_cell_area(const setae_lattice_sites *L) {
  return cell_area(L->type, L->spacing);
}
size_t setae_lattice_n(const setae_lattice_sites *L) { return L->n; }
const long *setae_lattice_i(const setae_lattice_sites *L) { return L->i; }
const long *setae_lattice_j(const setae_lattice_sites *L) { return L->j; }
const double *setae_lattice_x(const setae_lattice_sites *L) { return L->x; }
const double *setae_lattice_y(const setae_lattice_sites *L) { return L->y; }

int setae_lattice_site(const setae_lattice_sites *L, size_t k, long *i, long *j, double *x,
                       double *y) {
  if (!L || k >= L->n) return SETAE_ERR_INVALID;
  if (i) *i = L->i[k];
  if (j) *j = L->j[k];
  if (x) *x = L->x[k];
  if (y) *y = L->y[k];
  return SETAE_OK;
}

void setae_lattice_bounds(const setae_lattice_sites *L, long *imin, long *imax, long *jmin,
                          long *jmax) {
  if (imin) *imin = L->imin;
  if (imax) *imax = L->imax;
  if (jmin) *jmin = L->jmin;
  if (jmax) *jmax = L->jmax;
}

double setae_lattice_distance(setae_lattice type, double spacing, long di, long dj) {
  double a = (double)di, b = (double)dj;
  if (type == SETAE_LATTICE_SQUARE) return spacing * sqrt(a * a + b * b);
  if (type == SETAE_LATTICE_HEXAGONAL) return spacing * sqrt(a * a + a * b + b * b);
  return NAN;
}

/* The patch around the lattice site nearest (xc, yc) (issue 18: the automatic patch of an offset
 * punch): the origin's patch moved by that site's index pair, so the site set is the same lattice
 * and the index offsets (hence the compliance table) are those of the origin's patch. */
int setae_lattice_create_around(setae_lattice type, double spacing, double radius, double xc,
                                double yc, setae_lattice_sites **out) {
  if (!out || !type_known(type) || !isfinite(xc) || !isfinite(yc) || !isfinite(spacing) ||
      !(spacing > 0))
    return SETAE_ERR_INVALID;
  double dy = type == SETAE_LATTICE_SQUARE ? spacing : SQRT3_2 * spacing;
  if (!(fabs(xc) <= SETAE_LATTICE_CENTRE_MAX * spacing &&
        fabs(yc) <= SETAE_LATTICE_CENTRE_MAX * spacing))
    return SETAE_ERR_INVALID;
  long i0 = 0, j0 = 0;
  double best = INFINITY;
  long jr = lround(yc / dy);
  for (long j = jr - 1; j <= jr + 1; j++) {
    double shift = type == SETAE_LATTICE_SQUARE ? 0.0 : 0.5 * (double)j;
    long ir = lround(xc / spacing - shift);
    for (long i = ir - 1; i <= ir + 1; i++) {
      double x = ((double)i + shift) * spacing, y = (double)j * dy;
      double d2 = (x - xc) * (x - xc) + (y - yc) * (y - yc);
      if (d2 < best) {
        best = d2;
        i0 = i;
        j0 = j;
      }
    }
  }
  setae_lattice_sites *L = NULL;
  int st = setae_lattice_create(type, spacing, radius, &L);
  if (st != SETAE_OK) return st;
  for (size_t k = 0; k < L->n; k++) {
    long i = L->i[k] + i0, j = L->j[k] + j0;
    L->i[k] = i;
    L->j[k] = j;
    L->x[k] = type == SETAE_LATTICE_SQUARE ? (double)i * spacing
                                            : ((double)i + 0.5 * (double)j) * spacing;
    L->y[k] = (double)j * dy;
  }
  L->imin += i0;
  L->imax += i0;
  L->jmin += j0;
  L->jmax += j0;
  *out = L;
  return SETAE_OK;
}

/* Issue 20: explicit sites (setae/lattice.h). The lattice is anchored at site 0: site k is on it
 * when (x_k - x_0, y_k - y_0) lies within tol spacings of a lattice vector, (i, j) the vector's
 * indices (site 0 at (0, 0)). Off the lattice the nearest vector's indices are kept (they may
 * repeat); only the positions matter there. */
int setae_lattice_create_sites(setae_lattice type, double spacing, size_t n, const double x[],
                               const double y[], double tol, setae_lattice_sites **out,
                               int *on_lattice) {
  if (!out || !on_lattice || !type_known(type) || !isfinite(spacing) || !(spacing > 0) || !x ||
      !y || n == 0 || n > SETAE_LATTICE_N_MAX || !(tol >= 0 && tol < 0.5))
    return SETAE_ERR_INVALID;
  for (size_t k = 0; k < n; k++)
    if (!(fabs(x[k]) <= SETAE_LATTICE_CENTRE_MAX * spacing &&
          fabs(y[k]) <= SETAE_LATTICE_CENTRE_MAX * spacing))
      return SETAE_ERR_INVALID;
  setae_lattice_sites *L = lattice_alloc(type, spacing, n);
  if (!L) return SETAE_ERR_NOMEM;
  L->n = n;
  int hex = type == SETAE_LATTICE_HEXAGONAL, on = 1;
  double dy = hex ? SQRT3_2 * spacing : spacing, rmax = 0, xc = 0, yc = 0;
  for (size_t k = 0; k < n; k++) {
    xc += x[k];
    yc += y[k];
  }
  xc /= (double)n;
  yc /= (double)n;
  L->imin = L->jmin = LONG_MAX;
  L->imax = L->jmax = LONG_MIN;
  for (size_t k = 0; k < n; k++) {
    double u = x[k] - x[0], v = y[k] - y[0];
    long j = lround(v / dy);
    long i = lround(u / spacing - (hex ? 0.5 * (double)j : 0.0));
    double lx = ((double)i + (hex ? 0.5 * (double)j : 0.0)) * spacing, ly = (double)j * dy;
    if (!(hypot(u - lx, v - ly) <= tol * spacing)) on = 0;
    L->i[k] = i;
    L->j[k] = j;
    L->x[k] = x[k];
    L->y[k] = y[k];
    rmax = fmax(rmax, hypot(x[k] - xc, y[k] - yc));
    if (i < L->imin) L->imin = i;
    if (i > L->imax) L->imax = i;
    if (j < L->jmin) L->jmin = j;
    if (j > L->jmax) L->jmax = j;
  }
  L->radius = rmax > 0 ? rmax : 0.5 * spacing;
  *out = L;
  *on_lattice = on;
  return SETAE_OK;
}

/* A cell's hash: the two cell coordinates (doubles, floor(x/dmin)) mixed. */
static uint64_t cell_hash(double cx, double cy) {
  uint64_t a, b;
  cx += 0.0; /* -0 and 0 hash alike */
  cy += 0.0;
  memcpy(&a, &cx, sizeof a);
  memcpy(&b, &cy, sizeof b);
  uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 29);
}

int setae_lattice_sites_close(size_t n, const double x[], const double y[], double dmin,
                              size_t *k, size_t *l) {
  if (!x || !y || !k || !l || !isfinite(dmin) || !(dmin >= 0)) return SETAE_ERR_INVALID;
  for (size_t q = 0; q < n; q++)
    if (!isfinite(x[q]) || !isfinite(y[q])) return SETAE_ERR_INVALID;
  if (n < 2 || dmin == 0) return 0;
  size_t nb = 16;
  while (nb < 2 * n) nb *= 2;
  size_t *head = setae_malloc(nb * sizeof *head), *next = setae_malloc(n * sizeof *next);
  if (!head || !next) {
    free(head);
    free(next);
    return SETAE_ERR_NOMEM;
  }
  for (size_t b = 0; b < nb; b++) head[b] = SIZE_MAX;
  int found = 0;
  for (size_t q = 0; q < n && !found; q++) {
    double cx = floor(x[q] / dmin), cy = floor(y[q] / dmin);
    for (int a = -1; a <= 1 && !found; a++)
      for (int b = -1; b <= 1 && !found; b++) {
        size_t hb = (size_t)(cell_hash(cx + a, cy + b) & (nb - 1));
        for (size_t r = head[hb]; r != SIZE_MAX; r = next[r])
          if (hypot(x[q] - x[r], y[q] - y[r]) < dmin) {
            found = 1;
            *k = q;
            *l = r;
            break;
          }
      }
    size_t hq = (size_t)(cell_hash(cx, cy) & (nb - 1));
    next[q] = head[hq];
    head[hq] = q;
  }
  free(head);
  free(next);
  return found;
}
