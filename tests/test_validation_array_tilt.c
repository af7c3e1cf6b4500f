/* [punch] tilt_x, tilt_y (issue 20): a misaligned punch. f_j gains -(tilt_x (x_j - x0) +
 * tilt_y (y_j - y0)).
 *  1. a tilted flat plate over a 9 x 5 sample on independent pillars (backing none), displacement
 *     ramp delta0 = V t, standard solid: pillar j touches at t_j = f_j / V, f_j = tilt_x (x0 - x_j)
 *     + tilt_y (y0 - y_j) (the plate's centre at the sample's top right corner, so f_j >= 0), and
 *     then carries P_j = (E V / c0) Psi_int(t - t_j), Psi_int(u) = u + (1 - rho)/rho tau
 *     (1 - e^{-u/tau}). Q(t) = sum of the touched P_j and the number in contact
 *     #{j : f_j <= V t} at every output time, for every shape's tilt handling (a sphere whose
 *     curvature is negligible is not used: the flat face is the closed form);
 *  2. the same with a sphere: the tilted paraboloid is the same sphere moved by R tilt, with the
 *     apex deeper by R |tilt|^2 / 2: f_j = |x_j - x_p - R t|^2/(2R) - R |t|^2/2, checked pillar by
 *     pillar through the contact count at each time;
 *  3. bad input: |tilt| > 0.1, a non-finite tilt; the homogenized model refuses any tilt. */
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
#include "testkit.h"
#include "adhesion_kit.h"

static const double RHO = 0.5, TAU = 1.0, E = 1.0, NU = 0.5, B = 1.0, L = 4.0, S = 4.0;
static const double V = 0.1, TEND = 20;

static double c0_of(void) { return 1 / (PI * B * B * (1 - NU * NU) / L) + 1 / (2 * B); }
static double psi_int(double u) { return u + (1 - RHO) / RHO * TAU * (1 - exp(-u / TAU)); }

static setae_discrete *run_tilted(const setae_punch *pu, double tx, double ty, long nx, long ny,
                                  size_t nt, const double *t) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  double kt[] = {0, TEND}, kv[] = {0, V * TEND};
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(RHO, TAU, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN},
                             {SETAE_BACKING_NONE, NAN, NU}, NAN};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_rectangle(sc, nx, ny);
  if (!st) st = setae_scene_set_punch(sc, pu);
  if (!st) st = setae_scene_set_punch_tilt(sc, tx, ty);
  if (!st) st = setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, kt, kv, &p);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = setae_scene_set_adhesion_none(sc);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_material_free(&m);
  setae_protocol_free(&p);
  setae_discrete *d = NULL;
  char msg[400] = "";
  if (!st) st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (!st) {
    setae_discrete_set_rtol(d, 1e-9);
    setae_discrete_set_event_rows(d, 0);
    setae_discrete_set_output_times(d, nt, t);
    st = setae_discrete_run(d);
    if (st) snprintf(msg, sizeof msg, "%s", setae_discrete_message(d));
  }
  if (st) {
    fprintf(stderr, "tilted run: %s (%s)\n", setae_strerror(st), msg);
    setae_discrete_free(&d);
  }
  setae_scene_free(&sc);
  return d;
}

/* the sample's sites (the rectangle's own layout, checked in test_validation_array_rect) */
static size_t sites(long nx, long ny, double **x, double **y) {
  setae_lattice_sites *Ls = NULL;
  if (setae_lattice_create_rect(SETAE_LATTICE_SQUARE, S, nx, ny, &Ls) != SETAE_OK) exit(2);
  size_t n = setae_lattice_n(Ls);
  *x = xmalloc(n * sizeof **x);
  *y = xmalloc(n * sizeof **y);
  memcpy(*x, setae_lattice_x(Ls), n * sizeof **x);
  memcpy(*y, setae_lattice_y(Ls), n * sizeof **y);
  setae_lattice_free(&Ls);
  return n;
}

static void check_flat(void) {
  const long nx = 9, ny = 5;
  const double tx = 0.02, ty = 0.01, X = 16, Y = 8; /* half-extents (nx-1) s/2, (ny-1) s/2 */
  setae_punch pu = {SETAE_PUNCH_FLAT, NAN, 60, NAN, NAN, X, Y};
  const double t[] = {0.3, 1.1, 2.9, 4.5, 5.3, 7.7, 10.1, 15.05};
  const size_t nt = sizeof t / sizeof t[0];
  setae_discrete *d = run_tilted(&pu, tx, ty, nx, ny, nt, t);
  CHECK(d != NULL);
  if (!d) return;
  double *x, *y;
  size_t n = sites(nx, ny, &x, &y);
  const setae_discrete_row *rw = setae_discrete_rows(d);
  size_t nr = setae_discrete_nrows(d), seen = 0;
  for (size_t k = 0; k < nr; k++) {
    double tk = rw[k].t, Q = 0;
    size_t nc = 0;
    if (!(tk > 0)) continue;
    for (size_t j = 0; j < n; j++) {
      double fj = tx * (X - x[j]) + ty * (Y - y[j]), tj = fj / V;
      if (tj <= tk) {
        nc++;
        Q += E * V / c0_of() * psi_int(tk - tj);
      }
    }
    CHECK(rw[k].n_attached == nc);
    CHECK_CLOSE(rw[k].Q, Q, 1e-7);
    if (rw[k].n_attached != nc)
      fprintf(stderr, "t = %g: %zu attached, closed form %zu\n", tk, rw[k].n_attached, nc);
    seen++;
  }
  CHECK(seen == nt);
  printf("tilted plate: %zu output times, contact %zu -> %zu of %zu pillars\n", seen,
         nr ? rw[0].n_attached : 0, nr ? rw[nr - 1].n_attached : 0, n);
  free(x);
  free(y);
  setae_discrete_free(&d);
}

static void check_sphere(void) {
  const long nx = 15, ny = 15;
  const double R = 200, tx = -0.05, ty = 0.03;
  setae_punch pu = {SETAE_PUNCH_SPHERE, R, NAN, NAN, NAN, 2, -1};
  const double t[] = {2.1, 4.3, 6.5, 9.9};
  const size_t nt = sizeof t / sizeof t[0];
  setae_discrete *d = run_tilted(&pu, tx, ty, nx, ny, nt, t);
  CHECK(d != NULL);
  if (!d) return;
  double *x, *y;
  size_t n = sites(nx, ny, &x, &y);
  const setae_discrete_row *rw = setae_discrete_rows(d);
  size_t nr = setae_discrete_nrows(d);
  for (size_t k = 0; k < nr; k++) {
    if (!(rw[k].t > 0)) continue;
    size_t nc = 0;
    for (size_t j = 0; j < n; j++) {
      double ex = x[j] - 2 - R * tx, ey = y[j] + 1 - R * ty;
      double fj = (ex * ex + ey * ey) / (2 * R) - R * (tx * tx + ty * ty) / 2;
      /* f_j < 0: pressed at 0+ */
      if (fj <= V * rw[k].t) nc++;
    }
    CHECK(rw[k].n_attached == nc);
    if (rw[k].n_attached != nc)
      fprintf(stderr, "sphere t = %g: %zu attached, closed form %zu\n", rw[k].t,
              rw[k].n_attached, nc);
  }
  free(x);
  free(y);
  setae_discrete_free(&d);
}

static const char *BASE =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = %s\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
    "lattice = square\n%s"
    "[punch]\nshape = sphere\nR = 100\n%s"
    "[protocol]\ntype = step-hold-retract\ncontrol = displacement\ndelta_max = 0.5\nt_hold = 1\n"
    "V = 0.5\n[adhesion]\nlaw = %s\n[output]\nn = 21\n";

static void check_file(int discrete, const char *lines, int status, const char *want) {
  char text[2048], err[600] = "";
  snprintf(text, sizeof text, BASE, discrete ? "discrete" : "fibrillar",
           discrete ? "backing = none\n" : "", lines,
           discrete ? "pc\nP_c = 0.3" : "pc\np_c = 0.01");
  setae_scene *s = NULL;
  int rc = setae_scene_load_mem("t.ini", text, strlen(text), &s, err, sizeof err);
  if (status == SETAE_OK) {
    double tx = NAN, ty = NAN;
    CHECK(rc == SETAE_OK && s && setae_scene_punch_tilt(s, &tx, &ty) == SETAE_OK);
    CHECK(tx == 0.1 && ty == -0.05);
  } else {
    int ok = rc == status && !s && strncmp(err, want, strlen(want)) == 0 && !strchr(err, '\n');
    if (!ok) fprintf(stderr, "  got '%s' (rc %d)\n  want '%s...'\n", err, rc, want);
    CHECK(ok);
  }
  setae_scene_free(&s);
}

int main(void) {
  check_flat();
  check_sphere();
  check_file(1, "tilt_x = 0.1\ntilt_y = -0.05\n", SETAE_OK, "");
  check_file(1, "tilt_x = 0.2\n", SETAE_ERR_INVALID,
             "t.ini:17: [punch] tilt_x: expected a slope of magnitude <= 0.1");
  check_file(1, "tilt_y = -0.1000001\n", SETAE_ERR_INVALID,
             "t.ini:17: [punch] tilt_y: expected a slope of magnitude <= 0.1");
  check_file(1, "tilt_x = nan\n", SETAE_ERR_PARSE, "t.ini:17: [punch] tilt_x:");
  check_file(0, "tilt_y = 0.01\n", SETAE_ERR_UNSUPPORTED,
             "t.ini:16: [punch] tilt_y: the homogenized model needs an aligned punch (tilt 0)");
  setae_scene *sc = NULL;
  CHECK(setae_scene_create(&sc) == SETAE_OK);
  CHECK(setae_scene_set_punch_tilt(sc, INFINITY, 0) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_punch_tilt(sc, 0, NAN) == SETAE_ERR_INVALID);
  CHECK(setae_scene_set_punch_tilt(sc, 0.1, -0.1) == SETAE_OK);
  setae_scene_free(&sc);
  CHECK_DONE();
}
