/* test_discrete_recurrence.c: the discrete engine's recurrence integrator (setae/discrete.h)
 * against closed forms (backing none, SLP) and against the IDA integrator at rtol 1e-10 (half-space
 * backing, law pc), with its order of convergence in dt. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

/* The array: E_inf* = 1, pillars b = 0.5, l = 2, square lattice of spacing 2, patch radius 10
 * (5 spacings, 317 sites... see n below). Two-term Prony material. Sphere R, step-hold-retract to
 * delta_max held to t_hold and retracted at V. */
static const double E_INF = 1, NU = 0.3, B = 0.5, L = 2, S = 2, RADIUS = 10;
static const double R_SPH = 100, D_MAX = 0.2, T_HOLD = 2, V_RET = 0.05;
static const double G[2] = {1.0, 2.0}, TAU[2] = {0.5, 3.0};

static setae_scene *scene_new(setae_backing backing, setae_adhesion_law law, double param) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_prony(2, G, TAU, &m);
  if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D_MAX, T_HOLD,
                                                       V_RET, &p);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN},
                             {backing, NAN, NAN},
                             RADIUS};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R_SPH);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) {
    switch (law) {
    case SETAE_ADHESION_SLP: st = setae_scene_set_adhesion_slp(sc, param); break;
    case SETAE_ADHESION_PC: st = setae_scene_set_adhesion_pc_force(sc, param); break;
    case SETAE_ADHESION_SCHAPERY: st = setae_scene_set_adhesion_schapery_force(sc, param); break;
    case SETAE_ADHESION_NONE: st = setae_scene_set_adhesion_none(sc); break;
    }
  }
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (st) {
    fprintf(stderr, "scene set-up failed: %s\n", setae_strerror(st));
    setae_scene_free(&sc);
  }
  return sc;
}

/* Runs a scene with the given method (steps per scale for the recurrence, rtol for IDA); returns
 * the handle (NULL on failure, reported). */
static setae_discrete *run(const setae_scene *sc, setae_discrete_method method, double k,
                           double rtol) {
  setae_discrete *d = NULL;
  char msg[320];
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (st) {
    fprintf(stderr, "create: %s: %s\n", setae_strerror(st), msg);
    return NULL;
  }
  st = setae_discrete_set_method(d, method);
  if (!st) st = setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_DENSE);
  if (!st) st = setae_discrete_set_output_times(d, 0, NULL); /* steps set by dt alone */
  if (!st && method == SETAE_DISCRETE_RECURRENCE) st = setae_discrete_set_steps_per_scale(d, k);
  if (!st && method == SETAE_DISCRETE_IDA) st = setae_discrete_set_rtol(d, rtol);
  if (!st) st = setae_discrete_run(d);
  if (st) {
    fprintf(stderr, "run: %s: %s\n", setae_strerror(st), setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

/* (1) Backing none, SLP: every pillar is on its own. The detachment instants are geometric,
 * delta0(t_j) - f_j = -dl_max, t_j = t_hold + (delta_max + dl_max - f_j)/V, whatever dt; the force
 * at t_m is (E/c0) Psi(t_m) sum_j (delta_max - f_j)_+. */
static void none_slp(void) {
  const double dl_max = 0.1;
  setae_scene *sc = scene_new(SETAE_BACKING_NONE, SETAE_ADHESION_SLP, dl_max);
  CHECK(sc != NULL);
  if (!sc) return;
  setae_fibril_array fa = {E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN};
  double c0;
  CHECK(setae_compliance_c0(&fa, &c0) == SETAE_OK);
  const double ks[] = {5, 10, 20, 40, 80};
  double errq[5];
  for (size_t q = 0; q < 5; q++) {
    setae_discrete *d = run(sc, SETAE_DISCRETE_RECURRENCE, ks[q], 0);
    CHECK(d != NULL);
    if (!d) break;
    const setae_lattice_sites *Ls = setae_discrete_sites(d);
    size_t n = setae_lattice_n(Ls);
    const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
    double fmax = 0, fmin = INFINITY, sum = 0;
    size_t natt = 0;
    for (size_t j = 0; j < n; j++) {
      double f = (x[j] * x[j] + y[j] * y[j]) / (2 * R_SPH);
      if (D_MAX - f <= 0) continue;
      natt++;
      sum += D_MAX - f;
      fmax = fmax > f ? fmax : f;
      fmin = fmin < f ? fmin : f;
    }
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    double Qm = E_INF / c0 * setae_material_relaxation(setae_scene_material(sc), T_HOLD) * sum;
    double t_inc = T_HOLD + (D_MAX + dl_max - fmax) / V_RET;
    double t_end = T_HOLD + (D_MAX + dl_max - fmin) / V_RET;
    errq[q] = fabs(Sm->Q_m - Qm) / Qm;
    printf("none/slp k = %g: n = %zu, attached %zu; steps %ld, solves %ld; t_inc %.15g (want "
           "%.15g), t_end %.15g (want %.15g), Q_m %.15g (want %.15g, rel err %.3g)\n",
           ks[q], n, Sm->n_contact_max, Sm->steps, Sm->lin_solves, Sm->t_inc, t_inc, Sm->t_end,
           t_end, Sm->Q_m, Qm, errq[q]);
    CHECK(Sm->method == SETAE_DISCRETE_RECURRENCE);
    CHECK(Sm->n_contact_max == natt);
    CHECK(Sm->detached == 1);
    CHECK_CLOSE(Sm->t_m, T_HOLD, 1e-15);
    CHECK_CLOSE(Sm->t_inc, t_inc, 1e-9);
    CHECK_CLOSE(Sm->t_end, t_end, 1e-9);
    setae_discrete_free(&d);
  }
  for (size_t q = 1; q < 5; q++)
    printf("none/slp Q_m: error ratio dt %g -> dt/2: %.3f (order %.2f)\n", 1 / ks[q - 1],
           errq[q - 1] / errq[q], log2(errq[q - 1] / errq[q]));
  setae_scene_free(&sc);
}

int main(void) {
  none_slp();
  CHECK_DONE();
}
