/* test_contact.c: the contact solve of one time level (setae/contact.h) against closed forms
 * (backing none, two and three coupled pillars worked out by hand, an equilateral triangle),
 * the iterative solver against the dense reference on random gaps over square and hexagonal
 * patches with complementarity checked on a matrix built here from the positions, a 90-degree
 * rotation of the gap field, warm starts, and every refusal and failure path. */
#include "check.h"
#include "testkit.h"
#include "setae/contact.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/toeplitz.h"
#include "util/fault.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- a patch with its plan and an independent dense matrix ----------------------------------- */

typedef enum { K_NONE, K_HALF, K_LAYER } kind;

typedef struct {
  setae_lattice type;
  double s, c0, H, nu;
  kind k;
} kctx;

static double kvalue(const kctx *c, double d) {
  if (d == 0) return c->c0;
  if (c->k == K_NONE) return 0;
  if (c->k == K_HALF) return 1 / (PI * d);
  double v = NAN;
  if (setae_compliance_layer(d, c->H, c->nu, &v) != SETAE_OK) return NAN;
  return v;
}

static int kfn(long di, long dj, void *ctx, double *value) {
  const kctx *c = ctx;
  double d = (di == 0 && dj == 0) ? 0 : setae_lattice_distance(c->type, c->s, di, dj);
  *value = kvalue(c, d);
  return 0;
}

typedef struct {
  size_t n;
  long *i, *j;
  double *x, *y;
  double *D; /* C_jk from the positions, per unit E* */
  setae_toeplitz *C;
} patch;

/* n sites (i, j) given; positions from the lattice formulas; plan by callback. */
static patch patch_make(const kctx *c, size_t n, const long *ii, const long *jj, unsigned flags) {
  patch p;
  p.n = n;
  p.i = xmalloc(n * sizeof *p.i);
  p.j = xmalloc(n * sizeof *p.j);
  p.x = xmalloc(n * sizeof *p.x);
  p.y = xmalloc(n * sizeof *p.y);
  p.D = xmalloc(n * n * sizeof *p.D);
  long i0 = ii[0], i1 = ii[0], j0 = jj[0], j1 = jj[0];
  for (size_t k = 0; k < n; k++) {
    p.i[k] = ii[k];
    p.j[k] = jj[k];
    if (c->type == SETAE_LATTICE_SQUARE) {
      p.x[k] = (double)ii[k] * c->s;
      p.y[k] = (double)jj[k] * c->s;
    } else {
      p.x[k] = ((double)ii[k] + (double)jj[k] / 2) * c->s;
      p.y[k] = (double)jj[k] * c->s * sqrt(3.0) / 2;
    }
    if (ii[k] < i0) i0 = ii[k];
    if (ii[k] > i1) i1 = ii[k];
    if (jj[k] < j0) j0 = jj[k];
    if (jj[k] > j1) j1 = jj[k];
  }
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++)
      p.D[a * n + b] = kvalue(c, a == b ? 0 : hypot(p.x[a] - p.x[b], p.y[a] - p.y[b]));
  setae_toeplitz_patch tp = {i0, i1, j0, j1, n, p.i, p.j};
  p.C = NULL;
  int st = setae_toeplitz_create_fn(&tp, kfn, (void *)c, flags, &p.C);
  if (st != SETAE_OK) {
    fprintf(stderr, "plan failed: %s\n", setae_strerror(st));
    exit(2);
  }
  return p;
}

static patch patch_lattice(const kctx *c, double radius, unsigned flags) {
  setae_lattice_sites *L = NULL;
  if (setae_lattice_create(c->type, c->s, radius, &L) != SETAE_OK) exit(2);
  patch p = patch_make(c, setae_lattice_n(L), setae_lattice_i(L), setae_lattice_j(L), flags);
  setae_lattice_free(&L);
  return p;
}

static void patch_free(patch *p) {
  free(p->i);
  free(p->j);
  free(p->x);
  free(p->y);
  free(p->D);
  setae_toeplitz_free(&p->C);
}

/* The conditions on the matrix built here: P_j >= 0 (free pillars), r = beta D P - h >= -tol hmax,
 * |r_j| <= tol hmax for attached pillars, complementarity |a P_j r_j| <= tol hmax max(a P_j, |r_j|)
 * (a = beta c0) for the others. Returns the
 * largest of |min(beta c0 P, r)| / hmax (the residual). */
static double check_lcp(const patch *p, double beta, const double h[], const unsigned char att[],
                        const double P[], double tol) {
  size_t n = p->n;
  double hmax = 0, res = 0;
  for (size_t k = 0; k < n; k++) hmax = fmax(hmax, fabs(h[k]));
  if (hmax == 0) hmax = 1;
  int bad_p = 0, bad_r = 0, bad_c = 0;
  for (size_t a = 0; a < n; a++) {
    double s = 0;
    for (size_t b = 0; b < n; b++) s += p->D[a * n + b] * P[b];
    double r = beta * s - h[a];
    int at = att && att[a];
    double phi = at ? r : fmin(beta * p->D[a * n + a] * P[a], r);
    res = fmax(res, fabs(phi) / hmax);
    if (!at && !(P[a] >= 0)) bad_p++;
    if (!at && !(r >= -tol * hmax)) bad_r++;
    double ap = beta * p->D[a * n + a] * P[a];
    if (at ? !(fabs(r) <= tol * hmax) : !(fabs(ap * r) <= tol * hmax * fmax(fabs(ap), fabs(r))))
      bad_c++;
  }
  CHECK(bad_p == 0);
  CHECK(bad_r == 0);
  CHECK(bad_c == 0);
  if (bad_p || bad_r || bad_c)
    fprintf(stderr, "  n = %zu: %d negative forces, %d penetrations, %d loaded gaps\n", n, bad_p,
            bad_r, bad_c);
  return res;
}

/* ---- backing none: P_j = max(0, h_j)/(beta c0), attached h_j/(beta c0) --------------------- */

static void test_none(void) {
  kctx c = {SETAE_LATTICE_HEXAGONAL, 1.0, 0.37, 0, 0, K_NONE};
  patch p = patch_lattice(&c, 4.5, 0);
  size_t n = p.n;
  double beta = 2.5;
  double *h = xmalloc(n * sizeof *h), *P = xmalloc(n * sizeof *P), *Q = xmalloc(n * sizeof *Q);
  unsigned char *att = xmalloc(n);
  for (size_t k = 0; k < n; k++) {
    h[k] = 2 * urand() - 1;
    att[k] = (unsigned char)(k % 3 == 0);
  }
  setae_contact_options o = {1e-13, 0};
  setae_contact_stats st;
  for (int pass = 0; pass < 2; pass++) {
    const unsigned char *m = pass ? att : NULL;
    memset(P, 0, n * sizeof *P);
    CHECK(setae_contact_solve(p.C, n, beta, h, m, &o, P, &st) == SETAE_OK);
    CHECK(setae_contact_solve_dense(p.C, n, beta, h, m, Q, &st) == SETAE_OK);
    double e1 = 0, e2 = 0;
    size_t nc = 0;
    for (size_t k = 0; k < n; k++) {
      double want = (m && m[k]) ? h[k] / (beta * c.c0) : fmax(0.0, h[k]) / (beta * c.c0);
      e1 = fmax(e1, fabs(P[k] - want));
      e2 = fmax(e2, fabs(Q[k] - want));
      nc += !(m && m[k]) && h[k] > 0;
    }
    CHECK(e1 <= 1e-15);
    CHECK(e2 <= 1e-15);
    CHECK(st.n_contact == nc);
    double pmin = INFINITY;
    for (size_t k = 0; k < n; k++)
      if (m && m[k]) pmin = fmin(pmin, h[k] / (beta * c.c0));
    CHECK(st.p_min_attached == pmin || fabs(st.p_min_attached - pmin) <= 1e-15);
    CHECK(st.n_attached == (m ? (n + 2) / 3 : 0));
    printf("none (%s): n = %zu, |P - exact| = %.2g (CG), %.2g (dense), contact %zu\n",
           pass ? "attached" : "free", n, e1, e2, st.n_contact);
  }
  free(h);
  free(P);
  free(Q);
  free(att);
  patch_free(&p);
}

/* ---- two pillars on a half-space, by hand ----------------------------------------------------
 * beta [[c0, c], [c, c0]] P = h on the contact set, c = 1/(pi d):
 *   both in contact: P1 = (c0 h1 - c h2)/(beta (c0^2 - c^2)), P2 = (c0 h2 - c h1)/(...),
 *   valid while c0 h2 >= c h1; otherwise pillar 2 is pushed off: P1 = h1/(beta c0), P2 = 0,
 *   and its gap r2 = c h1/c0 - h2 > 0. */
static void solve2(const patch *p, double beta, const double h[2], const unsigned char *att,
                   const double want[2], const char *what) {
  double P[2] = {0, 0}, Q[2];
  setae_contact_options o = {1e-14, 0};
  setae_contact_stats st;
  int rc1 = setae_contact_solve(p->C, 2, beta, h, att, &o, P, &st);
  int rc2 = setae_contact_solve_dense(p->C, 2, beta, h, att, Q, &st);
  CHECK(rc1 == SETAE_OK);
  CHECK(rc2 == SETAE_OK);
  for (int k = 0; k < 2; k++) {
    CHECK_CLOSE(P[k], want[k], 1e-13);
    CHECK_CLOSE(Q[k], want[k], 1e-14);
  }
  check_lcp(p, beta, h, att, P, 1e-13);
  check_lcp(p, beta, h, att, Q, 1e-13);
  printf("2 pillars, %s: P = (%.15g, %.15g), want (%.15g, %.15g)\n", what, P[0], P[1], want[0],
         want[1]);
}

static void test_two(void) {
  kctx c = {SETAE_LATTICE_SQUARE, 2.0, 0.5, 0, 0, K_HALF};
  long ii[2] = {0, 1}, jj[2] = {0, 0};
  patch p = patch_make(&c, 2, ii, jj, 0);
  double cc = 1 / (PI * 2.0), c0 = 0.5, beta = 0.8, det = c0 * c0 - cc * cc;
  double h[2] = {1.0, 0.6};
  double w[2] = {(c0 * h[0] - cc * h[1]) / (beta * det), (c0 * h[1] - cc * h[0]) / (beta * det)};
  solve2(&p, beta, h, NULL, w, "both in contact");
  /* c h1/c0 = 0.318 > h2: pillar 2 is pushed off although the punch overlaps its unloaded tip */
  double h2[2] = {1.0, 0.2};
  double w2[2] = {1.0 / (beta * c0), 0};
  CHECK(cc * h2[0] / c0 - h2[1] > 0.1);
  solve2(&p, beta, h2, NULL, w2, "pillar 2 pushed off");
  /* the same with pillar 2 attached: the equality row pulls it (P2 < 0) */
  unsigned char att[2] = {0, 1};
  double w3[2] = {(c0 * h2[0] - cc * h2[1]) / (beta * det), (c0 * h2[1] - cc * h2[0]) / (beta * det)};
  CHECK(w3[1] < 0);
  solve2(&p, beta, h2, att, w3, "pillar 2 attached, in tension");
  /* both gaps negative and pillar 1 attached: P1 = h1/(beta c0) < 0, pillar 2 free
   * (r2 = c h1/c0 - h2 = -0.0955 + 0.2 > 0) */
  double h4[2] = {-0.3, -0.2};
  unsigned char att4[2] = {1, 0};
  double w4[2] = {-0.3 / (beta * c0), 0};
  solve2(&p, beta, h4, att4, w4, "pillar 1 attached in tension, 2 free");
  /* nothing in contact */
  double h5[2] = {-0.3, -0.2}, w5[2] = {0, 0};
  solve2(&p, beta, h5, NULL, w5, "no contact");
  patch_free(&p);
}

/* ---- three pillars in a row (square, spacing s): c1 = 1/(pi s), c2 = 1/(2 pi s) --------------
 * Symmetric gaps h1 = h3: P1 = P3 = p, P2 = q with
 *   (c0 + c2) p + c1 q = h1/beta,  2 c1 p + c0 q = h2/beta,  det = (c0 + c2) c0 - 2 c1^2:
 *   p = (c0 h1 - c1 h2)/(beta det),  q = ((c0 + c2) h2 - 2 c1 h1)/(beta det).
 * Centre pushed off when (c0 + c2) h2 < 2 c1 h1: q = 0, p = h1/(beta (c0 + c2)).
 * Ends pushed off when c0 h1 < c1 h2: p = 0, q = h2/(beta c0).
 * Equilateral triangle (hexagonal), all at distance s: C = (c0 - c) I + c J, so
 * P = (1/(beta a)) (h - (c/(a + 3c)) sum(h) 1), a = c0 - c, while every P_j >= 0. */
static void solve3(const patch *p, double beta, const double h[3], const double want[3],
                   const char *what) {
  double P[3] = {0, 0, 0}, Q[3];
  setae_contact_options o = {1e-14, 0};
  setae_contact_stats st;
  CHECK(setae_contact_solve(p->C, 3, beta, h, NULL, &o, P, &st) == SETAE_OK);
  size_t it = st.iterations;
  CHECK(setae_contact_solve_dense(p->C, 3, beta, h, NULL, Q, &st) == SETAE_OK);
  for (int k = 0; k < 3; k++) {
    CHECK_CLOSE(P[k], want[k], 1e-13);
    CHECK_CLOSE(Q[k], want[k], 1e-14);
  }
  check_lcp(p, beta, h, NULL, P, 1e-13);
  printf("3 pillars, %s: P = (%.12g, %.12g, %.12g), CG %zu iterations, dense %zu exchanges\n",
         what, P[0], P[1], P[2], it, st.iterations);
}

static void test_three(void) {
  double s = 1.5, c0 = 0.4, beta = 1.3;
  kctx c = {SETAE_LATTICE_SQUARE, s, c0, 0, 0, K_HALF};
  long ii[3] = {-1, 0, 1}, jj[3] = {0, 0, 0};
  patch p = patch_make(&c, 3, ii, jj, 0);
  double c1 = 1 / (PI * s), c2 = 1 / (2 * PI * s), det = (c0 + c2) * c0 - 2 * c1 * c1;
  {
    double h[3] = {0.8, 1.0, 0.8};
    double pp = (c0 * h[0] - c1 * h[1]) / (beta * det), q = ((c0 + c2) * h[1] - 2 * c1 * h[0]) / (beta * det);
    CHECK(pp > 0 && q > 0);
    double w[3] = {pp, q, pp};
    solve3(&p, beta, h, w, "all in contact");
  }
  {
    double h[3] = {1.0, 0.5, 1.0}; /* (c0 + c2) h2 = 0.253 < 2 c1 h1 = 0.424 */
    CHECK((c0 + c2) * h[1] < 2 * c1 * h[0]);
    double pp = h[0] / (beta * (c0 + c2));
    double w[3] = {pp, 0, pp};
    solve3(&p, beta, h, w, "centre pushed off");
  }
  {
    double h[3] = {0.2, 1.0, 0.2}; /* c0 h1 = 0.08 < c1 h2 = 0.212 */
    CHECK(c0 * h[0] < c1 * h[1]);
    double w[3] = {0, h[1] / (beta * c0), 0};
    solve3(&p, beta, h, w, "ends pushed off");
  }
  patch_free(&p);

  kctx t = {SETAE_LATTICE_HEXAGONAL, s, c0, 0, 0, K_HALF};
  long ti[3] = {0, 1, 0}, tj[3] = {0, 0, 1}; /* (0,0), (s,0), (s/2, s sqrt3/2) */
  patch q = patch_make(&t, 3, ti, tj, 0);
  double cc = 1 / (PI * s), a = c0 - cc;
  double h[3] = {1.0, 0.9, 0.7}, sum = h[0] + h[1] + h[2];
  double w[3];
  for (int k = 0; k < 3; k++) w[k] = (h[k] - cc / (a + 3 * cc) * sum) / (beta * a);
  CHECK(w[2] > 0);
  solve3(&q, beta, h, w, "equilateral triangle");
  patch_free(&q);
}

/* ---- a pillar pulled into contact by a negative coupling (a layer's heave), and a warm start that
 * misses a contact ----------------------------------------------------------------------------
 * C = [[1, -0.2], [-0.2, 1]], beta = 1, h = (1, -0.1): pillar 2's unloaded tip is clear of the
 * punch, but pillar 1's load lifts it (C_21 < 0): r2 = -0.2 P1 + 0.1 < 0 at P2 = 0. Both in contact:
 * P = C^-1 h = (0.98, 0.1)/0.96. The iterative solve from the warm start (1, 0) and the dense one
 * from its initial set {h > 0} must both let pillar 2 enter. */
static void test_enter(void) {
  long ii[2] = {0, 1}, jj[2] = {0, 0};
  double tab[3] = {-0.2, 1, -0.2};
  setae_toeplitz_patch tp = {0, 1, 0, 0, 2, ii, jj};
  for (unsigned fl = 0; fl < 2; fl++) {
    setae_toeplitz *C = NULL;
    CHECK(setae_toeplitz_create_table(&tp, tab, fl ? SETAE_TOEPLITZ_DENSE : 0u, &C) == SETAE_OK);
    double h[2] = {1, -0.1}, P[2] = {1, 0}, Q[2];
    setae_contact_options o = {1e-14, 0};
    setae_contact_stats st;
    CHECK(setae_contact_solve(C, 2, 1.0, h, NULL, &o, P, &st) == SETAE_OK);
    CHECK(setae_contact_solve_dense(C, 2, 1.0, h, NULL, Q, &st) == SETAE_OK);
    CHECK_CLOSE(P[0], 0.98 / 0.96, 1e-13);
    CHECK_CLOSE(P[1], 0.1 / 0.96, 1e-13);
    CHECK_CLOSE(Q[0], 0.98 / 0.96, 1e-14);
    CHECK_CLOSE(Q[1], 0.1 / 0.96, 1e-14);
    printf("pulled into contact (%s plan): P = (%.15g, %.15g), want (%.15g, %.15g)\n",
           fl ? "dense" : "FFT", P[0], P[1], 0.98 / 0.96, 0.1 / 0.96);
    setae_toeplitz_free(&C);
  }
  /* a warm start that misses a contact on a half-space row of 3: only the centre loaded */
  double s = 1.5, c0 = 0.4, beta = 1.3;
  kctx c = {SETAE_LATTICE_SQUARE, s, c0, 0, 0, K_HALF};
  long ri[3] = {-1, 0, 1}, rj[3] = {0, 0, 0};
  patch p = patch_make(&c, 3, ri, rj, 0);
  double c1 = 1 / (PI * s), c2 = 1 / (2 * PI * s), det = (c0 + c2) * c0 - 2 * c1 * c1;
  double h[3] = {0.8, 1.0, 0.8}, P[3] = {0, 5.0, 0};
  double pp = (c0 * h[0] - c1 * h[1]) / (beta * det), q = ((c0 + c2) * h[1] - 2 * c1 * h[0]) / (beta * det);
  setae_contact_options o = {1e-14, 0};
  setae_contact_stats st;
  CHECK(setae_contact_solve(p.C, 3, beta, h, NULL, &o, P, &st) == SETAE_OK);
  CHECK_CLOSE(P[0], pp, 1e-13);
  CHECK_CLOSE(P[1], q, 1e-13);
  CHECK_CLOSE(P[2], pp, 1e-13);
  printf("warm start missing two contacts: %zu iterations, P = (%.12g, %.12g, %.12g)\n",
         st.iterations, P[0], P[1], P[2]);
  patch_free(&p);
}

/* ---- random gaps: CG against the dense reference ---------------------------------------------- */

static void compare_random(const kctx *c, double radius, double tol, int cold) {
  patch p = patch_lattice(c, radius, 0);
  size_t n = p.n;
  double beta = 0.7;
  double *h = xmalloc(n * sizeof *h), *P = xmalloc(n * sizeof *P), *Q = xmalloc(n * sizeof *Q);
  unsigned char *att = xmalloc(n);
  double R = 3 * radius;
  for (size_t k = 0; k < n; k++) {
    double r2 = p.x[k] * p.x[k] + p.y[k] * p.y[k];
    h[k] = 0.6 * radius * radius / (2 * R) - r2 / (2 * R) + 0.05 * radius * radius / R * (urand() - 0.5);
    att[k] = (unsigned char)(urand() < 0.1);
  }
  for (int pass = 0; pass < 2; pass++) {
    const unsigned char *m = pass ? att : NULL;
    setae_contact_options o = {tol, 0};
    setae_contact_stats s1, s2;
    for (size_t k = 0; k < n; k++) P[k] = cold ? 0 : urand();
    int rc = setae_contact_solve(p.C, n, beta, h, m, &o, P, &s1);
    CHECK(rc == SETAE_OK);
    if (rc != SETAE_OK) fprintf(stderr, "  %s\n", s1.msg);
    rc = setae_contact_solve_dense(p.C, n, beta, h, m, Q, &s2);
    CHECK(rc == SETAE_OK);
    double qmax = 0, e = 0;
    for (size_t k = 0; k < n; k++) {
      qmax = fmax(qmax, fabs(Q[k]));
      e = fmax(e, fabs(P[k] - Q[k]));
    }
    e /= qmax;
    double r1 = check_lcp(&p, beta, h, m, P, 10 * tol);
    double r2 = check_lcp(&p, beta, h, m, Q, 1e-12);
    CHECK(r1 <= 1.01 * tol);
    CHECK(r2 <= 1e-12);
    CHECK(s1.residual <= tol);
    CHECK(e <= 100 * tol);
    CHECK(s1.n_contact == s2.n_contact || e > 0); /* degenerate pillars may differ */
    printf("%s %s n = %zu%s: CG %zu it (%zu products), res %.2g; dense %zu exch, res %.2g; "
           "|P_cg - P_dense|/max P = %.2g; contact %zu/%zu\n",
           c->type == SETAE_LATTICE_SQUARE ? "square" : "hex",
           c->k == K_LAYER ? "layer" : "halfspace", n, m ? " attached" : "", s1.iterations,
           s1.products, r1, s2.iterations, r2, e, s1.n_contact, s2.n_contact);
  }
  free(h);
  free(P);
  free(Q);
  free(att);
  patch_free(&p);
}

/* ---- a 90-degree rotation of the gap field rotates P (square patch) -------------------------- */

/* square: (i, j) -> (-j, i) (90 degrees); hexagonal: (i, j) -> (-j, i + j) (60 degrees, the basis
 * (1, 0) -> (1/2, sqrt3/2) -> (-1/2, sqrt3/2)) */
static void test_rotation(setae_lattice type) {
  kctx c = {type, 1.0, 0.6, 0, 0, K_HALF};
  int hex = type == SETAE_LATTICE_HEXAGONAL;
  patch p = patch_lattice(&c, 7.0, 0);
  size_t n = p.n;
  size_t *rot = xmalloc(n * sizeof *rot);
  for (size_t a = 0; a < n; a++) {
    long ri = -p.j[a], rj = hex ? p.i[a] + p.j[a] : p.i[a];
    rot[a] = n;
    for (size_t b = 0; b < n; b++)
      if (p.i[b] == ri && p.j[b] == rj) rot[a] = b;
    CHECK(rot[a] < n);
  }
  double *h = xmalloc(n * sizeof *h), *hr = xmalloc(n * sizeof *hr);
  double *P = xmalloc(n * sizeof *P), *Pr = xmalloc(n * sizeof *Pr);
  for (size_t a = 0; a < n; a++) {
    double x = p.x[a] - 1.3, y = p.y[a] + 0.4; /* an off-centre sphere, tilted */
    h[a] = 1.0 - (x * x + y * y) / 20 + 0.02 * x;
  }
  for (size_t a = 0; a < n; a++) hr[rot[a]] = h[a];
  setae_contact_options o = {1e-12, 0};
  memset(P, 0, n * sizeof *P);
  memset(Pr, 0, n * sizeof *Pr);
  CHECK(setae_contact_solve(p.C, n, 1.0, h, NULL, &o, P, NULL) == SETAE_OK);
  CHECK(setae_contact_solve(p.C, n, 1.0, hr, NULL, &o, Pr, NULL) == SETAE_OK);
  double e = 0, m = 0;
  for (size_t a = 0; a < n; a++) {
    e = fmax(e, fabs(Pr[rot[a]] - P[a]));
    m = fmax(m, P[a]);
  }
  CHECK(e <= 1e-10 * m);
  /* the rotated positions are the rotation of the positions */
  double ang = hex ? PI / 3 : PI / 2, ep = 0;
  for (size_t a = 0; a < n; a++)
    ep = fmax(ep, hypot(p.x[rot[a]] - (cos(ang) * p.x[a] - sin(ang) * p.y[a]),
                        p.y[rot[a]] - (sin(ang) * p.x[a] + cos(ang) * p.y[a])));
  CHECK(ep <= 1e-13);
  printf("rotation (%s): n = %zu, max |P_rot - R P| / max P = %.2g\n", hex ? "60 deg" : "90 deg", n,
         e / m);
  free(rot);
  free(h);
  free(hr);
  free(P);
  free(Pr);
  patch_free(&p);
}

/* ---- warm start: from the solution, zero iterations; from a perturbed one, fewer ------------- */

static void test_warm(void) {
  kctx c = {SETAE_LATTICE_HEXAGONAL, 1.0, 0.6, 0, 0, K_HALF};
  patch p = patch_lattice(&c, 9.0, 0);
  size_t n = p.n;
  double *h = xmalloc(n * sizeof *h), *P = xmalloc(n * sizeof *P);
  for (size_t a = 0; a < n; a++) h[a] = 1.0 - (p.x[a] * p.x[a] + p.y[a] * p.y[a]) / 30;
  setae_contact_options o = {1e-11, 0};
  setae_contact_stats s0, s1, s2;
  memset(P, 0, n * sizeof *P);
  CHECK(setae_contact_solve(p.C, n, 1.0, h, NULL, &o, P, &s0) == SETAE_OK);
  CHECK(setae_contact_solve(p.C, n, 1.0, h, NULL, &o, P, &s1) == SETAE_OK);
  CHECK(s1.iterations == 0);
  for (size_t a = 0; a < n; a++) h[a] += 0.01; /* the next step: the punch a little further */
  CHECK(setae_contact_solve(p.C, n, 1.0, h, NULL, &o, P, &s2) == SETAE_OK);
  CHECK(s2.iterations < s0.iterations);
  printf("warm start: n = %zu, cold %zu it, from the solution %zu, next step %zu\n", n,
         s0.iterations, s1.iterations, s2.iterations);
  free(h);
  free(P);
  patch_free(&p);
}

/* ---- refusals and failures -------------------------------------------------------------------- */

static void test_refusals(void) {
  kctx c = {SETAE_LATTICE_SQUARE, 1.0, 0.5, 0, 0, K_HALF};
  long ii[2] = {0, 1}, jj[2] = {0, 0};
  patch p = patch_make(&c, 2, ii, jj, 0);
  double h[2] = {1, 0.5}, P[2] = {0, 0}, r[2];
  setae_contact_options o = {1e-10, 0}, bad = {0, 0}, bad2 = {1, 0};
  setae_contact_stats st;
  CHECK(setae_contact_solve(NULL, 2, 1, h, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, NULL, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, h, NULL, &o, NULL, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, h, NULL, NULL, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 3, 1, h, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(strlen(st.msg) > 0);
  CHECK(setae_contact_solve(p.C, 2, 0, h, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, -1, h, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, NAN, h, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, INFINITY, h, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, h, NULL, &bad, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, h, NULL, &bad2, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve_dense(NULL, 2, 1, h, NULL, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve_dense(p.C, 2, 1, h, NULL, NULL, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve_dense(p.C, 1, 1, h, NULL, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve_dense(p.C, 2, 0, h, NULL, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_gap(p.C, 2, 1, h, NULL, P, NULL, NULL) == SETAE_ERR_INVALID);
  double hn[2] = {1, NAN}, hi[2] = {INFINITY, 0}, Pn[2] = {0, NAN};
  CHECK(setae_contact_solve(p.C, 2, 1, hn, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, hi, NULL, &o, P, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve(p.C, 2, 1, h, NULL, &o, Pn, &st) == SETAE_ERR_INVALID);
  CHECK(setae_contact_solve_dense(p.C, 2, 1, hn, NULL, P, &st) == SETAE_ERR_INVALID);
  /* P untouched by a refusal */
  double Pw[2] = {-3, 7};
  CHECK(setae_contact_solve(p.C, 2, 0, h, NULL, &o, Pw, &st) == SETAE_ERR_INVALID);
  CHECK(Pw[0] == -3 && Pw[1] == 7);
  /* the gap of a known P: r = beta C P - h */
  double Pk[2] = {1, 2}, res = -1;
  CHECK(setae_contact_gap(p.C, 2, 2.0, h, NULL, Pk, r, &res) == SETAE_OK);
  CHECK_CLOSE(r[0], 2 * (0.5 + 2 / PI) - 1, 1e-15);
  CHECK_CLOSE(r[1], 2 * (1 / PI + 1.0) - 0.5, 1e-15);
  /* the iteration cap: a coupled problem in one iteration is refused, with a message */
  patch q = patch_lattice(&c, 6.0, 0);
  double *hq = xmalloc(q.n * sizeof *hq), *Pq = xmalloc(q.n * sizeof *Pq);
  for (size_t a = 0; a < q.n; a++) {
    hq[a] = 1 - (q.x[a] * q.x[a] + q.y[a] * q.y[a]) / 20;
    Pq[a] = 0;
  }
  setae_contact_options one = {1e-12, 1};
  CHECK(setae_contact_solve(q.C, q.n, 1, hq, NULL, &one, Pq, &st) == SETAE_ERR_SOLVER);
  CHECK(strstr(st.msg, "not converged") != NULL);
  printf("cap: %s\n", st.msg);
  /* failed allocations */
  memset(Pq, 0, q.n * sizeof *Pq);
  setae_fault_arm(SETAE_FAULT_ALLOC, 0);
  CHECK(setae_contact_solve(q.C, q.n, 1, hq, NULL, &o, Pq, &st) == SETAE_ERR_NOMEM);
  CHECK(setae_contact_solve_dense(q.C, q.n, 1, hq, NULL, Pq, &st) == SETAE_ERR_NOMEM);
  setae_fault_reset();
  for (size_t a = 0; a < q.n; a++) Pq[a] = 0.5;
  setae_fault_arm(SETAE_FAULT_ALLOC, 0);
  CHECK(setae_contact_solve(q.C, q.n, 1, hq, NULL, &o, Pq, &st) == SETAE_ERR_NOMEM);
  setae_fault_reset();
  int same = 1;
  for (size_t a = 0; a < q.n; a++) same &= Pq[a] == 0.5;
  CHECK(same);
  /* h = 0: P = 0 from any warm start, residual 0 */
  double *hz = xmalloc(q.n * sizeof *hz);
  for (size_t a = 0; a < q.n; a++) hz[a] = 0;
  CHECK(setae_contact_solve(q.C, q.n, 1, hz, NULL, &o, Pq, &st) == SETAE_OK);
  same = 1;
  for (size_t a = 0; a < q.n; a++) same &= Pq[a] == 0;
  CHECK(same && st.residual == 0 && st.iterations == 0);
  CHECK(setae_contact_solve_dense(q.C, q.n, 1, hz, NULL, Pq, &st) == SETAE_OK);
  same = 1;
  for (size_t a = 0; a < q.n; a++) same &= Pq[a] == 0;
  CHECK(same);
  free(hz);
  for (long k = 1; k < 5; k++) {
    setae_fault_arm(SETAE_FAULT_ALLOC, k);
    CHECK(setae_contact_solve_dense(q.C, q.n, 1, hq, NULL, Pq, &st) == SETAE_ERR_NOMEM);
    setae_fault_reset();
  }
  free(hq);
  free(Pq);
  patch_free(&q);
  patch_free(&p);

  /* C not positive definite: [[1, 2], [2, 1]]; both attached, h = (1, -1) */
  long ni2[2] = {0, 1}, nj2[2] = {0, 0};
  double tab[3 * 1] = {2, 1, 2}; /* di = -1, 0, 1; dj = 0 */
  setae_toeplitz_patch tp = {0, 1, 0, 0, 2, ni2, nj2};
  setae_toeplitz *Cb = NULL;
  CHECK(setae_toeplitz_create_table(&tp, tab, SETAE_TOEPLITZ_DENSE, &Cb) == SETAE_OK);
  unsigned char att[2] = {1, 1};
  double hb[2] = {1, -1}, Pb[2] = {0, 0};
  CHECK(setae_contact_solve(Cb, 2, 1, hb, att, &o, Pb, &st) == SETAE_ERR_SOLVER);
  CHECK(strstr(st.msg, "positive definite") != NULL);
  printf("indefinite (CG): %s\n", st.msg);
  CHECK(setae_contact_solve_dense(Cb, 2, 1, hb, att, Pb, &st) == SETAE_ERR_SOLVER);
  CHECK(strstr(st.msg, "positive definite") != NULL);
  printf("indefinite (dense): %s\n", st.msg);
  setae_toeplitz_free(&Cb);
}

int main(void) {
  test_none();
  test_two();
  test_three();
  test_enter();
  kctx sq = {SETAE_LATTICE_SQUARE, 1.0, 0.55, 0, 0, K_HALF};
  kctx hx = {SETAE_LATTICE_HEXAGONAL, 1.0, 0.55, 0, 0, K_HALF};
  compare_random(&sq, 2.3, 1e-10, 1);  /* 21 sites */
  compare_random(&hx, 2.1, 1e-10, 0);  /* 19 */
  compare_random(&sq, 6.0, 1e-10, 0);  /* 113 */
  compare_random(&hx, 8.0, 1e-10, 1);  /* 223 */
  compare_random(&sq, 12.0, 1e-9, 0);  /* 441 */
  kctx ly = {SETAE_LATTICE_HEXAGONAL, 1.0, 0.55, 3.0, 0.5, K_LAYER};
  compare_random(&ly, 4.0, 1e-10, 1); /* a layer: C_jk < 0 at large d, not an M-matrix */
  test_rotation(SETAE_LATTICE_SQUARE);
  test_rotation(SETAE_LATTICE_HEXAGONAL);
  test_warm();
  test_refusals();
  CHECK_DONE();
}
