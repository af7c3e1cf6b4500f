/* [foundation] patch = rectangle (issue 20): a finite nx x ny sample on either lattice.
 *  1. the sites: nx ny of them; square at ((k - (nx-1)/2) s, (t - (ny-1)/2) s); hexagonal rows of
 *     nx sites s apart, s sqrt(3)/2 apart, neighbouring rows offset by s/2; the centroid at the
 *     origin; every pair's distance from the positions equals setae_lattice_distance of the index
 *     difference (what the Toeplitz compliance relies on);
 *  2. half-space backing: the FFT product on the rectangle against the direct sum
 *     c0 x_j + sum_k x_k / (pi |x_j - x_k|) over the positions, to 1e-12;
 *  3. a flat punch larger than the sample (the rheometer plate) on backing none: N independent
 *     pillars, Q(t) = N Psi(t) E delta / c0 under a held step, n_pillars = nx ny, and with
 *     radius_p just under the half-diagonal the 4 corners left out; law pc: every pillar lets go
 *     at once at P = -P_c, Q_pulloff = -N P_c;
 *  4. half-space backing: the engine's FFT and dense runs of a hexagonal rectangle agree;
 *  5. the scene file: patch, nx, ny read; radius with rectangle, nx/ny with disc refused at their
 *     line. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/scene_load.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/toeplitz.h"
#include "testkit.h"
#include "adhesion_kit.h"

static const double RHO = 0.5, TAU = 1.0, E = 1.0, NU = 0.5, B = 1.0, L = 4.0, S = 4.0;
static const double S3_2 = 0.86602540378443864676;

static void check_sites(setae_lattice t, long nx, long ny) {
  setae_lattice_sites *Ls = NULL;
  CHECK(setae_lattice_create_rect(t, S, nx, ny, &Ls) == SETAE_OK);
  if (!Ls) return;
  size_t n = setae_lattice_n(Ls);
  CHECK(n == (size_t)(nx * ny));
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  const long *li = setae_lattice_i(Ls), *lj = setae_lattice_j(Ls);
  double mx = 0, my = 0, rmax = 0;
  for (size_t q = 0; q < n; q++) {
    mx += x[q];
    my += y[q];
    rmax = fmax(rmax, hypot(x[q], y[q]));
  }
  CHECK(fabs(mx / (double)n) < 1e-13 * S && fabs(my / (double)n) < 1e-13 * S);
  CHECK_CLOSE(setae_lattice_radius(Ls), n > 1 ? rmax : 0.5 * S, 1e-15);
  for (long r = 0; r < ny; r++)
    for (long k = 0; k < nx; k++) {
      size_t q = (size_t)(r * nx + k);
      double want_y = ((double)r - 0.5 * (double)(ny - 1)) * S * (t == SETAE_LATTICE_SQUARE ? 1 : S3_2);
      CHECK(fabs(y[q] - want_y) <= 1e-13 * S);
      if (t == SETAE_LATTICE_SQUARE) {
        CHECK(fabs(x[q] - ((double)k - 0.5 * (double)(nx - 1)) * S) <= 1e-13 * S);
      } else {
        if (k > 0) CHECK(fabs(x[q] - x[q - 1] - S) <= 1e-13 * S);
        if (r > 0 && k == 0) CHECK(fabs(fabs(x[q] - x[q - (size_t)nx]) - 0.5 * S) <= 1e-13 * S);
        if (r > 1 && k == 0) CHECK(fabs(x[q] - x[q - 2 * (size_t)nx]) <= 1e-13 * S);
      }
    }
  long i0, i1, j0, j1;
  setae_lattice_bounds(Ls, &i0, &i1, &j0, &j1);
  for (size_t a = 0; a < n; a++) {
    CHECK(li[a] >= i0 && li[a] <= i1 && lj[a] >= j0 && lj[a] <= j1);
    for (size_t b = 0; b < n; b += 7) {
      double d = hypot(x[a] - x[b], y[a] - y[b]);
      double w = setae_lattice_distance(t, S, li[a] - li[b], lj[a] - lj[b]);
      if (!(fabs(d - w) <= 1e-12 * S)) {
        CHECK(fabs(d - w) <= 1e-12 * S);
        a = n;
        break;
      }
    }
  }
  setae_lattice_free(&Ls);
}

static void check_product(setae_lattice t, long nx, long ny) {
  setae_lattice_sites *Ls = NULL;
  CHECK(setae_lattice_create_rect(t, S, nx, ny, &Ls) == SETAE_OK);
  if (!Ls) return;
  size_t n = setae_lattice_n(Ls);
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
  setae_toeplitz *plan = NULL;
  CHECK(setae_toeplitz_create_table(&patch, tt, 0u, &plan) == SETAE_OK);
  CHECK(plan && !setae_toeplitz_is_dense(plan));
  double *v = xmalloc(n * sizeof *v), *yf = xmalloc(n * sizeof *yf);
  rng_state = 12345;
  for (size_t q = 0; q < n; q++) v[q] = urand() - 0.3;
  if (plan) CHECK(setae_toeplitz_apply(plan, v, yf) == SETAE_OK);
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  double err = 0, big = 0;
  for (size_t a = 0; a < n; a++) {
    double s = c0 * v[a];
    for (size_t b = 0; b < n; b++)
      if (b != a) s += v[b] / (PI * hypot(x[a] - x[b], y[a] - y[b]));
    err = fmax(err, fabs(yf[a] - s));
    big = fmax(big, fabs(s));
  }
  printf("FFT vs direct product, %s %ld x %ld: max error %.3g of %.3g\n",
         t == SETAE_LATTICE_SQUARE ? "square" : "hexagonal", nx, ny, err, big);
  CHECK(err <= 1e-12 * big);
  setae_toeplitz_free(&plan);
  free(v);
  free(yf);
  free(tl);
  free(tt);
  setae_lattice_free(&Ls);
}

static setae_scene *plate_scene(setae_lattice lat, setae_backing bk, long nx, long ny,
                                double radius_p, setae_protocol *p, setae_adhesion_law law,
                                double crit) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(RHO, TAU, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, S, lat, NAN}, {bk, NAN, NU}, NAN};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_rectangle(sc, nx, ny);
  setae_punch pu = {SETAE_PUNCH_FLAT, NAN, radius_p, NAN, NAN, 0, 0};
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
  setae_discrete_set_rtol(d, 1e-9);
  setae_discrete_set_event_rows(d, 0);
  if (la) setae_discrete_set_linalg(d, la);
  if (nt) setae_discrete_set_output_times(d, nt, t);
  if (setae_discrete_run(d) != SETAE_OK) {
    fprintf(stderr, "run: %s\n", setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

static double c0_of(void) { return 1 / (PI * B * B * (1 - NU * NU) / L) + 1 / (2 * B); }
static double psi(double t) { return 1 + (1 - RHO) / RHO * exp(-t / TAU); }

static void check_plate(setae_lattice lat, long nx, long ny) {
  const double d0 = 0.3;
  double half_diag = 0;
  { /* the sample's half-diagonal from its own sites */
    setae_lattice_sites *Ls = NULL;
    if (setae_lattice_create_rect(lat, S, nx, ny, &Ls) != SETAE_OK) {
      CHECK(0);
      return;
    }
    half_diag = setae_lattice_radius(Ls);
    setae_lattice_free(&Ls);
  }
  double tt[] = {0, 20}, dd[] = {d0, d0};
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, tt, dd, &p) == SETAE_OK);
  setae_scene *sc = plate_scene(lat, SETAE_BACKING_NONE, nx, ny, 1.01 * half_diag, p,
                                SETAE_ADHESION_NONE, 0);
  double to[] = {0.1, 0.5, 1, 2, 5};
  setae_discrete *d = run(sc, 0, 5, to);
  CHECK(d != NULL);
  if (d) {
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    CHECK(Sm->n_pillars == (size_t)(nx * ny));
    CHECK(Sm->n_contact_max == (size_t)(nx * ny));
    CHECK(!Sm->patch_limited); /* the plate covers the whole sample: its edge, not a patch's */
    const setae_discrete_row *rw = setae_discrete_rows(d);
    size_t nr = setae_discrete_nrows(d);
    double N = (double)(nx * ny);
    for (size_t k = 0; k < nr; k++)
      if (rw[k].t > 0) CHECK_CLOSE(rw[k].Q, N * psi(rw[k].t) * E * d0 / c0_of(), 1e-7);
    setae_discrete_free(&d);
  }
  setae_scene_free(&sc);
  if (lat == SETAE_LATTICE_SQUARE && nx > 1 && ny > 1) { /* the corners out */
    CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, tt, dd, &p) == SETAE_OK);
    sc = plate_scene(lat, SETAE_BACKING_NONE, nx, ny, half_diag * (1 - 1e-9), p,
                     SETAE_ADHESION_NONE, 0);
    d = run(sc, 0, 5, to);
    CHECK(d != NULL);
    if (d) CHECK(setae_discrete_get_summary(d)->n_contact_max == (size_t)(nx * ny - 4));
    setae_discrete_free(&d);
    setae_scene_free(&sc);
  }
  /* law pc, step-hold-retract: identical pillars let go together at P = -P_c */
  const double Pc = 0.2;
  CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, d0, 1, 0.1, &p) ==
        SETAE_OK);
  sc = plate_scene(lat, SETAE_BACKING_NONE, nx, ny, 1.01 * half_diag, p, SETAE_ADHESION_PC, Pc);
  d = run(sc, 0, 0, NULL);
  CHECK(d != NULL);
  if (d) {
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    CHECK(Sm->detached);
    CHECK(Sm->detach_events == 1);
    CHECK_CLOSE(Sm->Q_pulloff, -(double)(nx * ny) * Pc, 1e-6);
    setae_discrete_free(&d);
  }
  setae_scene_free(&sc);
}

static void check_fft_dense_run(void) {
  setae_discrete_summary Sd[2];
  for (int k = 0; k < 2; k++) {
    setae_protocol *p = NULL;
    CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 0.3, 1, 0.2, &p) ==
          SETAE_OK);
    setae_scene *sc = plate_scene(SETAE_LATTICE_HEXAGONAL, SETAE_BACKING_HALFSPACE, 12, 9, 100, p,
                                  SETAE_ADHESION_PC, 0.1);
    setae_discrete *d = run(sc, k ? SETAE_DISCRETE_LINALG_FFT : SETAE_DISCRETE_LINALG_DENSE, 0,
                            NULL);
    CHECK(d != NULL);
    int ran = d != NULL;
    if (d) {
      Sd[k] = *setae_discrete_get_summary(d);
      CHECK(Sd[k].linalg == (k ? SETAE_DISCRETE_LINALG_FFT : SETAE_DISCRETE_LINALG_DENSE));
      CHECK(Sd[k].n_pillars == 108);
    }
    setae_discrete_free(&d);
    setae_scene_free(&sc);
    if (!ran) return;
  }
  printf("hexagonal 12 x 9 on a half-space: Q_m %.12g / %.12g, Q_pulloff %.12g / %.12g (dense / "
         "fft)\n",
         Sd[0].Q_m, Sd[1].Q_m, Sd[0].Q_pulloff, Sd[1].Q_pulloff);
  CHECK_CLOSE(Sd[1].Q_m, Sd[0].Q_m, 1e-7);
  CHECK_CLOSE(Sd[1].Q_pulloff, Sd[0].Q_pulloff, 1e-6);
  CHECK(Sd[1].detach_events == Sd[0].detach_events);
}

static const char *BASE =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
    "lattice = hexagonal\nbacking = none\n%s"
    "[punch]\nshape = flat\nradius_p = 100\n"
    "[protocol]\ntype = step-hold-retract\ncontrol = displacement\ndelta_max = 0.5\nt_hold = 1\n"
    "V = 0.5\n[adhesion]\nlaw = pc\nP_c = 0.3\n[output]\nn = 21\n";

static void check_file(const char *lines, int status, const char *want) {
  char text[2048], err[600] = "";
  snprintf(text, sizeof text, BASE, lines);
  setae_scene *s = NULL;
  int rc = setae_scene_load_mem("a.ini", text, strlen(text), &s, err, sizeof err);
  if (status == SETAE_OK) {
    CHECK(rc == SETAE_OK && s);
    long nx = 0, ny = 0;
    if (s) CHECK(setae_scene_rectangle(s, &nx, &ny) == SETAE_OK && nx == 7 && ny == 3);
  } else {
    int ok = rc == status && !s && strncmp(err, want, strlen(want)) == 0 && !strchr(err, '\n');
    if (!ok) fprintf(stderr, "  got '%s' (rc %d)\n  want '%s...'\n", err, rc, want);
    CHECK(ok);
  }
  setae_scene_free(&s);
}

int main(void) {
  const setae_lattice T[2] = {SETAE_LATTICE_SQUARE, SETAE_LATTICE_HEXAGONAL};
  const long dims[][2] = {{1, 1}, {19, 19}, {20, 7}, {1, 6}, {8, 5}};
  for (int t = 0; t < 2; t++)
    for (size_t k = 0; k < sizeof dims / sizeof dims[0]; k++) check_sites(T[t], dims[k][0], dims[k][1]);
  setae_lattice_sites *Lb = NULL;
  CHECK(setae_lattice_create_rect(SETAE_LATTICE_SQUARE, S, 0, 3, &Lb) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_create_rect(SETAE_LATTICE_SQUARE, S, 5000, 5000, &Lb) == SETAE_ERR_INVALID);
  CHECK(setae_lattice_create_rect(SETAE_LATTICE_SQUARE, -1, 3, 3, &Lb) == SETAE_ERR_INVALID);
  CHECK(Lb == NULL);

  check_product(SETAE_LATTICE_SQUARE, 21, 13);
  check_product(SETAE_LATTICE_HEXAGONAL, 19, 19);

  check_plate(SETAE_LATTICE_SQUARE, 19, 19);
  check_plate(SETAE_LATTICE_SQUARE, 6, 4);
  check_plate(SETAE_LATTICE_HEXAGONAL, 11, 10);
  check_fft_dense_run();

  check_file("patch = rectangle\nnx = 7\nny = 3\n", SETAE_OK, "");
  check_file("patch = rectangle\nnx = 7\nny = 3\nradius = 10\n", SETAE_ERR_PARSE,
             "a.ini:17: [foundation] radius: key not used by patch = rectangle");
  check_file("radius = 10\nnx = 7\n", SETAE_ERR_PARSE,
             "a.ini:15: [foundation] nx: key used only with patch = rectangle");
  check_file("patch = disc\nny = 7\n", SETAE_ERR_PARSE,
             "a.ini:15: [foundation] ny: key not used by patch = disc");
  check_file("patch = rectangle\nnx = 7\n", SETAE_ERR_PARSE,
             "a.ini:5: [foundation] ny: missing required key for patch = rectangle");
  check_file("patch = rectangle\nnx = 7.5\nny = 3\n", SETAE_ERR_INVALID,
             "a.ini:15: [foundation] nx: expected a pillar count, an integer >= 1 and <= 2e7, got '7.5'");
  check_file("patch = rectangle\nnx = 7\nny = 0\n", SETAE_ERR_INVALID,
             "a.ini:16: [foundation] ny: expected a pillar count");
  check_file("patch = rectangle\nnx = 10000\nny = 10000\n", SETAE_ERR_INVALID,
             "a.ini:16: [foundation] ny: expected nx ny <= 2e7 pillars");
  check_file("patch = square\n", SETAE_ERR_PARSE, "a.ini:14: [foundation] patch: expected 'disc' or 'rectangle'");
  CHECK_DONE();
}
