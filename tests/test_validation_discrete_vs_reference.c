/* Issue 10, check 5: the discrete engine (IDA DAE, forces algebraic, setae/discrete.h) against
 * the independent reference (forces eliminated, CVODE, its own creep spectrum and dense Cholesky,
 * setae/discrete_reference.h) on small arrays with a backing layer, for the laws none, slp, pc and
 * schapery: t_inc, t_end and Q_off agree to 1e-8, and the event counts exactly. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/discrete_reference.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "testkit.h"
#include "adhesion_kit.h"

static const double E = 1, NU = 0.5, B = 1, L = 4, S = 4, R = 120, RAD = 17;
static const double D00 = 1, TM = 10, V = 0.1;

static double ref_rel(double a, double b) {
  return fabs(a - b) / (fabs(b) > 1 ? fabs(b) : 1);
}

static void compare(setae_backing bk, double H, setae_adhesion_law law, double crit,
                    const char *name) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(0.25, 1.0, &m);
  if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, TM, V, &p);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN}, {bk, H, NU}, RAD};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = tk_set_adhesion(sc, law, crit);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  CHECK(st == SETAE_OK);
  setae_discrete *d = NULL;
  char msg[400];
  if (!st) st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (!st) st = setae_discrete_set_method(d, SETAE_DISCRETE_IDA);
  if (!st) st = setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_DENSE);
  if (!st) st = setae_discrete_set_rtol(d, 1e-11);
  if (!st) st = setae_discrete_set_output_times(d, 0, NULL);
  if (!st) st = setae_discrete_run(d);
  if (st) fprintf(stderr, "%s: engine: %s\n", name, d ? setae_discrete_message(d) : msg);
  CHECK(st == SETAE_OK);
  const setae_discrete_summary *Se = d ? setae_discrete_get_summary(d) : NULL;
  if (!Se) goto out;
  /* the reference gets the same sites, profile and compliance matrix */
  const setae_lattice_sites *Ls = setae_discrete_sites(d);
  size_t n = setae_lattice_n(Ls);
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  const long *ii = setae_lattice_i(Ls), *jj = setae_lattice_j(Ls);
  double c0 = 1 / (PI * B * B * (1 - NU * NU) / L) + 1 / (2 * B);
  double *C = xmalloc(n * n * sizeof *C), *f = xmalloc(n * sizeof *f);
  setae_backing_spec spec = {bk, H, NU};
  for (size_t a = 0; a < n; a++) {
    f[a] = (x[a] * x[a] + y[a] * y[a]) / (2 * R);
    for (size_t b2 = 0; b2 < n; b2++) {
      double c = c0;
      if (a != b2) {
        double dist = setae_lattice_distance(SETAE_LATTICE_SQUARE, S, ii[a] - ii[b2], jj[a] - jj[b2]);
        CHECK(setae_compliance_offdiag(&spec, dist, &c) == SETAE_OK);
      }
      C[a * n + b2] = c;
    }
  }
  setae_discrete_reference in = {n, x, y, f, c0, C, E, m, p, law,
                                 law == SETAE_ADHESION_PC || law == SETAE_ADHESION_SCHAPERY ? crit : NAN,
                                 law == SETAE_ADHESION_SLP ? crit : NAN, 1e-12, NAN, 0, NULL};
  setae_discrete_reference_summary Sr;
  st = setae_discrete_reference_run(&in, &Sr, NULL, NULL);
  CHECK(st == SETAE_OK);
  if (st == SETAE_OK) {
    printf("%-22s N = %3zu  contact %3zu  t_inc %.12f / %.12f  t_end %.12f / %.12f  Q_off %.12f / "
           "%.12f  instants %zu / %zu  avalanche %zu / %zu\n",
           name, n, Se->n_contact_max, Se->t_inc, Sr.t_inc, Se->t_end, Sr.t_end, Se->Q_pulloff,
           Sr.Q_pulloff, Se->detach_events, Sr.detach_instants, Se->largest_avalanche,
           Sr.largest_avalanche);
    CHECK(ref_rel(Se->t_inc, Sr.t_inc) <= 1e-8);
    CHECK(ref_rel(Se->t_end, Sr.t_end) <= 1e-8);
    CHECK(ref_rel(Se->Q_pulloff, Sr.Q_pulloff) <= 1e-8);
    CHECK(ref_rel(Se->Q_m, Sr.Q_m) <= 1e-8);
    CHECK(Se->n_contact_max == Sr.n_contact_max);
    CHECK(Se->detach_events == Sr.detach_instants);
    CHECK(Se->largest_avalanche == Sr.largest_avalanche);
  }
  free(C);
  free(f);
out:
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  setae_material_free(&m);
  setae_protocol_free(&p);
}

int main(void) {
  compare(SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_NONE, 0, "halfspace none");
  compare(SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_SLP, 0.4, "halfspace slp");
  compare(SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_PC, 0.3, "halfspace pc");
  compare(SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_SCHAPERY, 0.3, "halfspace schapery");
  compare(SETAE_BACKING_LAYER, 8.0, SETAE_ADHESION_PC, 0.3, "layer H=8 pc");
  compare(SETAE_BACKING_LAYER, 8.0, SETAE_ADHESION_SCHAPERY, 0.3, "layer H=8 schapery");
  compare(SETAE_BACKING_NONE, NAN, SETAE_ADHESION_SCHAPERY, 0.3, "none schapery");
  CHECK_DONE();
}
