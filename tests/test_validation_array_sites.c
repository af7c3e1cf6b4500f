/* [foundation] sites = FILE.csv (issue 20): explicit pillars.
 *  1. the plan's diagonal D (C = T + D): the FFT product with D against the direct sum
 *     c0_j x_j + sum_k x_k/(pi d_jk) over the positions, to 1e-12, on a patch with defects;
 *  2. a site file listing exactly the sites of patch = rectangle: bit-identical runs (FFT and
 *     dense), read from a file written with %.17g;
 *  3. defects (sites removed): the FFT run equals the dense run on the same sites (1e-10);
 *  4. backing none, per-pillar c0, a flat plate over every pillar, held step: Q(t) = Psi(t) E d0
 *     sum_j 1/c0_j (standard solid, Psi = 1 + (1-rho)/rho e^{-t/tau});
 *  5. a jittered (off-lattice) site set: the dense path, and Q(t) = Psi(t) E d0 1' C^{-1} 1 with
 *     C evaluated directly from the positions (Gaussian elimination here);
 *  6. bad input: duplicate sites, sites closer than 2b, non-finite values, strength <= 0,
 *     c0 <= 0, a missing or unknown column, an empty file, sites with patch / radius / nx, a
 *     directory, a missing file, a strength column of another law: refused at the line;
 *     off-lattice sites past the dense limit refused with their count. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/toeplitz.h"
#include "testkit.h"
#include "adhesion_kit.h"
#include "scene/scene_impl.h" /* setae_scene_clone */
#include "scratch.h"

static const double RHO = 0.5, TAU = 1.0, E = 1.0, NU = 0.5, B = 1.0, L = 4.0, S = 4.0;

static double c0_of(void) { return 1 / (PI * B * B * (1 - NU * NU) / L) + 1 / (2 * B); }
static double psi(double t) { return 1 + (1 - RHO) / RHO * exp(-t / TAU); }

/* 1. the diagonal, FFT and dense plans, against the direct sum */
static void check_diagonal(void) {
  setae_lattice_sites *Lr = NULL;
  CHECK(setae_lattice_create_rect(SETAE_LATTICE_HEXAGONAL, S, 9, 7, &Lr) == SETAE_OK);
  if (!Lr) return;
  size_t nr = setae_lattice_n(Lr), n = 0;
  double *x = xmalloc(nr * sizeof *x), *y = xmalloc(nr * sizeof *y);
  for (size_t q = 0; q < nr; q++)
    if (q % 5 != 2) { /* defects */
      x[n] = setae_lattice_x(Lr)[q];
      y[n] = setae_lattice_y(Lr)[q];
      n++;
    }
  setae_lattice_free(&Lr);
  setae_lattice_sites *Ls = NULL;
  int on = 0;
  CHECK(setae_lattice_create_sites(SETAE_LATTICE_HEXAGONAL, S, n, x, y, 1e-6, &Ls, &on) ==
        SETAE_OK);
  CHECK(on == 1);
  if (!Ls) return;
  long i0, i1, j0, j1;
  setae_lattice_bounds(Ls, &i0, &i1, &j0, &j1);
  long di = i1 - i0, dj = j1 - j0;
  size_t ni = (size_t)(2 * di + 1), nj = (size_t)(2 * dj + 1);
  double *tl = xmalloc(ni * nj * sizeof *tl), *tt = xmalloc(ni * nj * sizeof *tt);
  const double c0 = 1.5;
  setae_backing_spec bk = {SETAE_BACKING_HALFSPACE, NAN, NAN};
  CHECK(setae_lattice_compliance_table(Ls, c0, &bk, di, dj, tl) == SETAE_OK);
  for (size_t b = 0; b < nj; b++)
    for (size_t a = 0; a < ni; a++) tt[a * nj + b] = tl[b * ni + a];
  setae_toeplitz_patch patch = {i0, i1, j0, j1, n, setae_lattice_i(Ls), setae_lattice_j(Ls)};
  double *D = xmalloc(n * sizeof *D), *v = xmalloc(n * sizeof *v), *yf = xmalloc(n * sizeof *yf);
  rng_state = 777;
  for (size_t q = 0; q < n; q++) {
    D[q] = c0 * (urand() - 0.5); /* c0_j in [c0/2, 3c0/2] */
    v[q] = urand() - 0.3;
  }
  for (unsigned fl = 0; fl <= SETAE_TOEPLITZ_DENSE; fl += SETAE_TOEPLITZ_DENSE) {
    setae_toeplitz *plan = NULL;
    CHECK(setae_toeplitz_create_table(&patch, tt, fl, &plan) == SETAE_OK);
    if (!plan) continue;
    CHECK(setae_toeplitz_set_diagonal(plan, D) == SETAE_OK);
    CHECK(setae_toeplitz_diagonal(plan) != NULL);
    memcpy(yf, v, n * sizeof *yf);
    CHECK(setae_toeplitz_apply(plan, yf, yf) == SETAE_OK); /* in place */
    double err = 0, big = 0;
    for (size_t a = 0; a < n; a++) {
      double s = (c0 + D[a]) * v[a];
      for (size_t b = 0; b < n; b++)
        if (b != a) s += v[b] / (PI * hypot(x[a] - x[b], y[a] - y[b]));
      err = fmax(err, fabs(yf[a] - s));
      big = fmax(big, fabs(s));
    }
    printf("%s product with D, %zu sites with defects: max error %.3g of %.3g\n",
           fl ? "dense" : "FFT", n, err, big);
    CHECK(err <= 1e-12 * big);
    double *Cm = xmalloc(n * n * sizeof *Cm);
    CHECK(setae_toeplitz_dense_matrix(plan, Cm) == SETAE_OK);
    CHECK(Cm[0] == c0 + D[0] && Cm[n + 1] == c0 + D[1]);
    free(Cm);
    double bad[2] = {NAN, 0};
    if (n >= 2) CHECK(setae_toeplitz_set_diagonal(plan, bad) == SETAE_ERR_INVALID);
    CHECK(setae_toeplitz_set_diagonal(plan, NULL) == SETAE_OK && !setae_toeplitz_diagonal(plan));
    setae_toeplitz_free(&plan);
  }
  /* the explicit-matrix plan: constant diagonal required */
  double M[4] = {2, 0.5, 0.5, 2}, Mb[4] = {2, 0.5, 0.5, 3}, Ma[4] = {2, 0.5, 0.4, 2};
  setae_toeplitz *pm = NULL;
  CHECK(setae_toeplitz_create_matrix(2, M, &pm) == SETAE_OK);
  CHECK(setae_toeplitz_kernel(pm, 0, 0) == 2 && setae_toeplitz_is_dense(pm));
  setae_toeplitz_free(&pm);
  CHECK(setae_toeplitz_create_matrix(2, Mb, &pm) == SETAE_ERR_INVALID);
  CHECK(setae_toeplitz_create_matrix(2, Ma, &pm) == SETAE_ERR_INVALID);
  free(x);
  free(y);
  free(D);
  free(v);
  free(yf);
  free(tl);
  free(tt);
  setae_lattice_free(&Ls);
}

/* a discrete scene without a patch yet (set_discrete gives the default disc) */
static setae_scene *base_scene(setae_lattice lat, setae_backing bk, setae_punch pu,
                               setae_protocol *p, setae_adhesion_law law, double crit) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(RHO, TAU, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, S, lat, NAN}, {bk, NAN, NU}, NAN};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_punch(sc, &pu);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = tk_set_adhesion(sc, law, crit);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (st) {
    fprintf(stderr, "scene set-up failed: %s\n", setae_strerror(st));
    setae_scene_free(&sc);
  }
  return sc;
}

static setae_discrete *run(setae_scene *sc, setae_discrete_linalg la, size_t nt, const double *t) {
  setae_discrete *d = NULL;
  char msg[400];
  if (!sc || setae_discrete_create(sc, &d, msg, sizeof msg) != SETAE_OK) {
    fprintf(stderr, "create: %s\n", sc ? msg : "no scene");
    return NULL;
  }
  setae_discrete_set_rtol(d, 1e-10);
  if (la) setae_discrete_set_linalg(d, la);
  if (nt) setae_discrete_set_output_times(d, nt, t);
  if (setae_discrete_run(d) != SETAE_OK) {
    fprintf(stderr, "run: %s\n", setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

static setae_protocol *shr(void) {
  setae_protocol *p = NULL;
  if (setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.5, 0.5, 0.5, &p))
    return NULL;
  return p;
}

/* rows and summary of two runs: bit-identical (tol 0) or within tol of the largest |Q| */
static void compare(setae_discrete *a, setae_discrete *b, double tol, const char *what) {
  CHECK(a && b);
  if (!a || !b) return;
  size_t na = setae_discrete_nrows(a), nb = setae_discrete_nrows(b);
  CHECK(na == nb);
  const setae_discrete_row *ra = setae_discrete_rows(a), *rb = setae_discrete_rows(b);
  double big = 0, err = 0;
  int same = na == nb;
  for (size_t k = 0; k < na && k < nb; k++) {
    big = fmax(big, fabs(ra[k].Q));
    err = fmax(err, fabs(ra[k].Q - rb[k].Q));
    same &= ra[k].t == rb[k].t && ra[k].Q == rb[k].Q && ra[k].n_attached == rb[k].n_attached;
  }
  const setae_discrete_summary *sa = setae_discrete_get_summary(a),
                               *sb = setae_discrete_get_summary(b);
  printf("%s: %zu rows, max |dQ| %.3g of %.3g, Q_pulloff %.17g / %.17g\n", what, na, err, big,
         sa->Q_pulloff, sb->Q_pulloff);
  if (tol == 0) {
    CHECK(same);
    CHECK(sa->Q_pulloff == sb->Q_pulloff && sa->t_pulloff == sb->t_pulloff);
  } else {
    CHECK(err <= tol * big);
    CHECK(fabs(sa->Q_pulloff - sb->Q_pulloff) <= tol * big);
  }
  CHECK(sa->detach_events == sb->detach_events && sa->n_pillars == sb->n_pillars);
}

static const setae_punch SPHERE = {SETAE_PUNCH_SPHERE, 40, NAN, NAN, NAN, 0.7, -0.4};

/* 2. the rectangle's own sites, from a file, give bit-identical runs */
static void check_rect_identity(setae_lattice lat, setae_discrete_linalg la) {
  const long nx = 8, ny = 7;
  setae_lattice_sites *Lr = NULL;
  CHECK(setae_lattice_create_rect(lat, S, nx, ny, &Lr) == SETAE_OK);
  if (!Lr) return;
  size_t n = setae_lattice_n(Lr);
  FILE *f = fopen(at("rect.csv"), "w");
  CHECK(f != NULL);
  if (!f) return;
  fprintf(f, "# the rectangle's sites\ny, x\n");
  for (size_t q = 0; q < n; q++)
    fprintf(f, "%.17g, %.17g\n", setae_lattice_y(Lr)[q], setae_lattice_x(Lr)[q]);
  fclose(f);
  setae_lattice_free(&Lr);
  setae_scene *sr = base_scene(lat, SETAE_BACKING_HALFSPACE, SPHERE, shr(), SETAE_ADHESION_PC, 0.2);
  CHECK(sr && setae_scene_set_rectangle(sr, nx, ny) == SETAE_OK);
  /* the same scene as a file with sites = rect.csv (relative to the scene's directory) */
  char text[2048];
  snprintf(text, sizeof text,
           "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n[foundation]\n"
           "type = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\nlattice = %s\n"
           "backing = halfspace\nsites = rect.csv\n[punch]\nshape = sphere\nR = 40\nx0 = 0.7\n"
           "y0 = -0.4\n[protocol]\ntype = step-hold-retract\ncontrol = displacement\n"
           "delta_max = 0.5\nt_hold = 0.5\nV = 0.5\n[adhesion]\nlaw = pc\nP_c = 0.2\n"
           "[output]\nn = 2\n",
           lat == SETAE_LATTICE_SQUARE ? "square" : "hexagonal");
  put(at("rect.ini"), text);
  setae_scene *ss = NULL;
  char err[600];
  CHECK(setae_scene_load(at("rect.ini"), &ss, err, sizeof err) == SETAE_OK);
  if (!ss) fprintf(stderr, "%s\n", err);
  size_t ns = 0;
  CHECK(ss && setae_scene_sites(ss, &ns, NULL, NULL, NULL, NULL) == SETAE_OK && ns == n);
  setae_discrete *a = run(sr, la, 0, NULL), *b = run(ss, la, 0, NULL);
  char what[128];
  snprintf(what, sizeof what, "rectangle %ld x %ld %s vs its site file (%s)", nx, ny,
           lat == SETAE_LATTICE_SQUARE ? "square" : "hexagonal",
           la == SETAE_DISCRETE_LINALG_FFT ? "FFT" : "dense");
  compare(a, b, 0, what);
  if (b) CHECK(!setae_discrete_get_summary(b)->patch_limited);
  setae_discrete_free(&a);
  setae_discrete_free(&b);
  setae_scene_free(&sr);
  setae_scene_free(&ss);
}

/* 3. defects: FFT and dense runs on the same sites */
static void check_defects(void) {
  setae_lattice_sites *Lr = NULL;
  CHECK(setae_lattice_create_rect(SETAE_LATTICE_SQUARE, S, 9, 9, &Lr) == SETAE_OK);
  if (!Lr) return;
  size_t nr = setae_lattice_n(Lr), n = 0;
  double *x = xmalloc(nr * sizeof *x), *y = xmalloc(nr * sizeof *y);
  rng_state = 4242;
  for (size_t q = 0; q < nr; q++)
    if (urand() > 0.15) {
      x[n] = setae_lattice_x(Lr)[q];
      y[n] = setae_lattice_y(Lr)[q];
      n++;
    }
  setae_lattice_free(&Lr);
  setae_scene *sc = base_scene(SETAE_LATTICE_SQUARE, SETAE_BACKING_HALFSPACE, SPHERE, shr(),
                               SETAE_ADHESION_PC, 0.2);
  CHECK(sc && setae_scene_set_sites(sc, n, x, y, NULL, NULL) == SETAE_OK);
  setae_discrete *a = run(sc, SETAE_DISCRETE_LINALG_FFT, 0, NULL);
  setae_discrete *b = run(sc, SETAE_DISCRETE_LINALG_DENSE, 0, NULL);
  char what[96];
  snprintf(what, sizeof what, "%zu of %zu sites (defects): FFT vs dense", n, nr);
  compare(a, b, 1e-10, what);
  if (a) CHECK(setae_discrete_get_summary(a)->linalg == SETAE_DISCRETE_LINALG_FFT);
  setae_discrete_free(&a);
  setae_discrete_free(&b);
  setae_scene_free(&sc);
  free(x);
  free(y);
}

/* 4. backing none, per-pillar c0, plate over every pillar, held step */
static void check_c0_closed_form(void) {
  const size_t n = 30;
  double x[30], y[30], c0[30], sum_inv = 0;
  rng_state = 99;
  for (size_t q = 0; q < n; q++) {
    x[q] = (double)(q % 6) * S + 0.5 * S;
    y[q] = (double)(q / 6) * S - 3 * S;
    c0[q] = c0_of() * (0.5 + urand());
    sum_inv += 1 / c0[q];
  }
  const double d0 = 0.3;
  double tt[] = {0, 20}, dd[] = {d0, d0};
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, tt, dd, &p) == SETAE_OK);
  setae_punch plate = {SETAE_PUNCH_FLAT, NAN, 100, NAN, NAN, 0, 0};
  setae_scene *sc = base_scene(SETAE_LATTICE_SQUARE, SETAE_BACKING_NONE, plate, p,
                               SETAE_ADHESION_NONE, 0);
  CHECK(sc && setae_scene_set_sites(sc, n, x, y, c0, NULL) == SETAE_OK);
  double to[] = {0.1, 0.5, 1, 2, 5};
  for (int la = SETAE_DISCRETE_LINALG_DENSE; la <= SETAE_DISCRETE_LINALG_FFT; la++) {
    setae_discrete *d = run(sc, (setae_discrete_linalg)la, 5, to);
    CHECK(d != NULL);
    if (!d) continue;
    const setae_discrete_row *rw = setae_discrete_rows(d);
    double err = 0;
    for (size_t k = 0; k < setae_discrete_nrows(d); k++)
      if (rw[k].t > 0) {
        double want = psi(rw[k].t) * E * d0 * sum_inv;
        err = fmax(err, fabs(rw[k].Q - want) / want);
      }
    printf("per-pillar c0, backing none (%s): Q(t) vs Psi E d0 sum 1/c0_j, max rel. error %.3g\n",
           la == SETAE_DISCRETE_LINALG_FFT ? "FFT" : "dense", err);
    CHECK(err <= 1e-8);
    setae_discrete_free(&d);
  }
  setae_scene_free(&sc);
}

/* solves A z = 1 (n x n, SPD) by Gaussian elimination; returns 1' z */
static double ones_form(size_t n, double *A) {
  double *z = xmalloc(n * sizeof *z);
  for (size_t i = 0; i < n; i++) z[i] = 1;
  for (size_t k = 0; k < n; k++)
    for (size_t i = k + 1; i < n; i++) {
      double f = A[i * n + k] / A[k * n + k];
      for (size_t j = k; j < n; j++) A[i * n + j] -= f * A[k * n + j];
      z[i] -= f * z[k];
    }
  double s = 0;
  for (size_t k = n; k-- > 0;) {
    double r = z[k];
    for (size_t j = k + 1; j < n; j++) r -= A[k * n + j] * z[j];
    z[k] = r / A[k * n + k];
    s += z[k];
  }
  free(z);
  return s;
}

/* 5. off-lattice (jittered) sites, half-space backing, per-pillar c0 */
static void check_off_lattice(void) {
  const size_t n = 40;
  double x[40], y[40], c0[40];
  rng_state = 2024;
  for (size_t q = 0; q < n; q++) {
    x[q] = (double)(q % 8) * S + 0.3 * S * (urand() - 0.5);
    y[q] = (double)(q / 8) * S + 0.3 * S * (urand() - 0.5);
    c0[q] = c0_of() * (0.8 + 0.4 * urand());
  }
  double *A = xmalloc(n * n * sizeof *A);
  for (size_t a = 0; a < n; a++)
    for (size_t b = 0; b < n; b++)
      A[a * n + b] = a == b ? c0[a] : 1 / (PI * hypot(x[a] - x[b], y[a] - y[b]));
  double ones = ones_form(n, A);
  free(A);
  const double d0 = 0.3;
  double tt[] = {0, 20}, dd[] = {d0, d0};
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, tt, dd, &p) == SETAE_OK);
  setae_punch plate = {SETAE_PUNCH_FLAT, NAN, 100, NAN, NAN, 14, 8};
  setae_scene *sc = base_scene(SETAE_LATTICE_SQUARE, SETAE_BACKING_HALFSPACE, plate, p,
                               SETAE_ADHESION_NONE, 0);
  CHECK(sc && setae_scene_set_sites(sc, n, x, y, c0, NULL) == SETAE_OK);
  double to[] = {0.1, 1, 5};
  /* FFT asked for: off the lattice the run is dense all the same */
  setae_discrete *d = run(sc, SETAE_DISCRETE_LINALG_FFT, 3, to);
  CHECK(d != NULL);
  if (d) {
    CHECK(setae_discrete_get_summary(d)->linalg == SETAE_DISCRETE_LINALG_DENSE);
    const setae_discrete_row *rw = setae_discrete_rows(d);
    double err = 0;
    for (size_t k = 0; k < setae_discrete_nrows(d); k++)
      if (rw[k].t > 0) {
        double want = psi(rw[k].t) * E * d0 * ones;
        err = fmax(err, fabs(rw[k].Q - want) / want);
      }
    printf("off-lattice sites (jittered), half-space: Q(t) vs Psi E d0 1'C^-1 1, max rel. error "
           "%.3g\n",
           err);
    CHECK(err <= 1e-8);
    setae_discrete_free(&d);
  }
  setae_scene_free(&sc);
}

/* 6. bad input */
static const char *SCENE_HEAD =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n[foundation]\ntype = discrete\n"
    "E_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\nlattice = square\nbacking = none\n";
static const char *SCENE_TAIL =
    "[punch]\nshape = flat\nradius_p = 100\n[protocol]\ntype = step-hold-retract\n"
    "control = displacement\ndelta_max = 0.5\nt_hold = 0.5\nV = 0.5\n[adhesion]\nlaw = pc\n"
    "P_c = 0.2\n[output]\nn = 2\n";

/* the scene with the extra foundation lines, the site file's text (NULL: not written); the load
 * must fail with every one of the parts in its message */
static void bad(const char *extra, const char *csv, const char *want1, const char *want2) {
  char text[2048];
  snprintf(text, sizeof text, "%s%s%s", SCENE_HEAD, extra, SCENE_TAIL);
  put(at("bad.ini"), text);
  if (csv) put(at("bad.csv"), csv);
  setae_scene *sc = NULL;
  char err[700] = "";
  int st = setae_scene_load(at("bad.ini"), &sc, err, sizeof err);
  int ok = st != SETAE_OK && !sc && strstr(err, want1) && (!want2 || strstr(err, want2)) &&
           !strchr(err, '\n');
  if (!ok) fprintf(stderr, "expected '%s' '%s', got (%d) '%s'\n", want1, want2 ? want2 : "", st,
                   err);
  CHECK(ok);
  setae_scene_free(&sc);
  if (csv) remove(at("bad.csv"));
}

static void check_bad_input(void) {
  const char *S14 = "sites = bad.csv\n"; /* line 14 of the scene */
  bad(S14, "x,y\n0,0\n4,0\n0,0\n", "bad.ini:14: [foundation] sites: bad.csv:4:", "same as on line 2");
  bad(S14, "x,y\n0,0\n1.5,0\n", "bad.csv:3:", "at least 2b");
  bad(S14, "x,y,c0\n0,0,1\n4,0,1e999\n", "bad.csv:3:5: column c0", "finite number");
  bad(S14, "x,y\n0,0\n4,nan\n", "bad.csv:3:3: column y", "finite number");
  bad(S14, "x,y,P_c\n0,0,0.2\n4,0,0\n", "bad.csv:3:5: column P_c", "> 0");
  bad(S14, "x,y,P_c\n0,0,-0.2\n", "bad.csv:2:5: column P_c", "> 0");
  bad(S14, "x,y,c0\n0,0,-1\n", "bad.csv:2:5: column c0", "> 0");
  bad(S14, "x,c0\n0,1\n", "bad.csv:1:", "missing column y");
  bad(S14, "x,y,z\n0,0,1\n", "bad.csv:1:5:", "got 'z'");
  bad(S14, "x,y,P_c,dl_max\n", "bad.csv:1:9:", "one strength column");
  bad(S14, "x,y\n0,0,3\n", "bad.csv:2:", "comma-separated fields");
  bad(S14, "", "bad.csv:", "empty");
  bad(S14, "# only a comment\nx,y\n", "bad.csv:2:", "no sites after the header");
  bad(S14, "x,y,dl_max\n0,0,1\n", "bad.ini:14: [foundation] sites:", "law = slp");
  bad(S14, "x,y\n0,0\x01\n", "bad.csv:2:", "0x01");
  bad("patch = disc\nsites = bad.csv\n", "x,y\n0,0\n", "bad.ini:14: [foundation] patch", "sites");
  bad("sites = bad.csv\nradius = 10\n", "x,y\n0,0\n", "bad.ini:15: [foundation] radius",
      "sites");
  bad("nx = 3\nsites = bad.csv\n", "x,y\n0,0\n", "bad.ini:14: [foundation] nx", "sites");
  bad("sites = missing.csv\n", NULL, "bad.ini:14: [foundation] sites: missing.csv", "cannot open");
  mkdir(at("adir"), 0700);
  bad("sites = adir\n", NULL, "bad.ini:14: [foundation] sites: adir", "");
  rmdir(at("adir"));
  remove(at("bad.ini"));

  /* the setter refuses what the reader refuses */
  setae_scene *sc = base_scene(SETAE_LATTICE_SQUARE, SETAE_BACKING_NONE, SPHERE, shr(),
                               SETAE_ADHESION_NONE, 0);
  double x[2] = {0, 1}, y[2] = {0, 0}, c0[2] = {1, 0}, xs[2] = {0, 4};
  CHECK(sc && setae_scene_set_sites(sc, 2, x, y, NULL, NULL) == SETAE_ERR_INVALID);
  CHECK(sc && setae_scene_set_sites(sc, 2, xs, y, c0, NULL) == SETAE_ERR_INVALID);
  CHECK(sc && setae_scene_set_sites(sc, 0, xs, y, NULL, NULL) == SETAE_ERR_INVALID);
  CHECK(sc && setae_scene_set_sites(sc, 2, xs, y, NULL, NULL) == SETAE_OK);
  setae_scene *cl = sc ? setae_scene_clone(sc) : NULL;
  size_t ncl = 0;
  CHECK(cl && setae_scene_sites(cl, &ncl, NULL, NULL, NULL, NULL) == SETAE_OK && ncl == 2);
  setae_scene_free(&cl);
  /* a parameter edit of the array (sweeps, fits) keeps the sample: sites and rectangle */
  char perr[200];
  CHECK(sc && setae_scene_set_param(sc, "foundation.E_inf", 2, perr, sizeof perr) == SETAE_OK);
  CHECK(sc && setae_scene_sites(sc, &ncl, NULL, NULL, NULL, NULL) == SETAE_OK && ncl == 2);
  /* b = 2.5: the sites 4 apart would overlap; refused, and the scene keeps b and its sites */
  CHECK(sc && setae_scene_set_param(sc, "foundation.b", 2.5, perr, sizeof perr) != SETAE_OK);
  double bnow = 0;
  CHECK(sc && setae_scene_get_param(sc, "foundation.b", &bnow, perr, sizeof perr) == SETAE_OK &&
        bnow == B);
  CHECK(sc && setae_scene_sites(sc, &ncl, NULL, NULL, NULL, NULL) == SETAE_OK && ncl == 2);
  long rx = 0, ry = 0;
  CHECK(sc && setae_scene_set_rectangle(sc, 3, 2) == SETAE_OK &&
        setae_scene_set_param(sc, "foundation.spacing", 5, perr, sizeof perr) == SETAE_OK &&
        setae_scene_rectangle(sc, &rx, &ry) == SETAE_OK && rx == 3 && ry == 2);
  CHECK(sc && setae_scene_set_rectangle(sc, 2, 2) == SETAE_OK &&
        setae_scene_sites(sc, &ncl, NULL, NULL, NULL, NULL) == SETAE_ERR_STATE);
  setae_scene_free(&sc);

  /* off-lattice past the dense limit: refused at the run with the count */
  size_t n = SETAE_TOEPLITZ_DENSE_MAX + 1, side = 129;
  double *bx = xmalloc(n * sizeof *bx), *by = xmalloc(n * sizeof *by);
  for (size_t q = 0; q < n; q++) {
    bx[q] = (double)(q % side) * S + (q == 1 ? 0.25 : 0.0);
    by[q] = (double)(q / side) * S;
  }
  sc = base_scene(SETAE_LATTICE_SQUARE, SETAE_BACKING_HALFSPACE, SPHERE, shr(),
                  SETAE_ADHESION_NONE, 0);
  CHECK(sc && setae_scene_set_sites(sc, n, bx, by, NULL, NULL) == SETAE_OK);
  setae_discrete *d = NULL;
  char msg[400];
  CHECK(sc && setae_discrete_create(sc, &d, msg, sizeof msg) == SETAE_OK);
  if (d) {
    CHECK(setae_discrete_run(d) == SETAE_ERR_UNSUPPORTED);
    CHECK(strstr(setae_discrete_message(d), "16385 sites") != NULL);
    printf("past the dense limit: %s\n", setae_discrete_message(d));
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  free(bx);
  free(by);
}

int main(void) {
  (void)entries;
  (void)holds;
  snprintf(dir, sizeof dir, "/tmp/setae_sites_XXXXXX");
  if (!mkdtemp(dir)) return 2;
  check_diagonal();
  check_rect_identity(SETAE_LATTICE_SQUARE, SETAE_DISCRETE_LINALG_FFT);
  check_rect_identity(SETAE_LATTICE_HEXAGONAL, SETAE_DISCRETE_LINALG_FFT);
  check_rect_identity(SETAE_LATTICE_HEXAGONAL, SETAE_DISCRETE_LINALG_DENSE);
  check_defects();
  check_c0_closed_form();
  check_off_lattice();
  check_bad_input();
  remove(at("rect.csv"));
  remove(at("rect.ini"));
  rmdir(dir);
  CHECK_DONE();
}
