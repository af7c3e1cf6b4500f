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
#include "util/fault.h"
#include "adhesion_kit.h"

/* The array: E_inf* = 1, nu = 0.3, pillars b = 0.5, l = 2, square lattice of spacing 2, patch
 * radius 10 (5 spacings, 81 pillars). Two-term Prony material. Sphere R = 100 (29 pillars overlap
 * it at delta_max = 0.2, 25 are in contact after the non-adhesive solve at 0+), step-hold-retract
 * held to t_hold = 2 and retracted at V = 0.05. */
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
  if (!st) st = tk_set_adhesion(sc, law, param);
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
static setae_discrete *run_la(const setae_scene *sc, setae_discrete_method method, double k,
                              double rtol, setae_discrete_linalg la) {
  setae_discrete *d = NULL;
  char msg[320];
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (st) {
    fprintf(stderr, "create: %s: %s\n", setae_strerror(st), msg);
    return NULL;
  }
  st = setae_discrete_set_method(d, method);
  if (!st) st = setae_discrete_set_linalg(d, la);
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
static setae_discrete *run(const setae_scene *sc, setae_discrete_method method, double k,
                           double rtol) {
  return run_la(sc, method, k, rtol, SETAE_DISCRETE_LINALG_DENSE);
}

/* (1) Backing none, SLP: every pillar is on its own. The detachment instants are geometric,
 * delta0(t_j) - f_j = -dl_max, t_j = t_hold + (delta_max + dl_max - f_j)/V, whatever dt: to
 * round-off (1e-12 asserted). The force at t_m is (E/c0) Psi(t_m) sum_j (delta_max - f_j)_+. The
 * recurrence is not exact on the hold: it is exact for P piecewise linear, and the relaxing force
 * is a sum of exponentials, so Q_m has the scheme's second-order error (measured: 2.2e-4 at
 * dt = t_s/5, 9e-7 at t_s/80, ratio 4.00 per halving). Asserted: the observed order in [1.9, 2.1]
 * and the error at the finest dt below 1.5 times Richardson's estimate |Q_h - Q_2h|/3. */
static void none_slp(void) {
  const double dl_max = 0.1;
  setae_scene *sc = scene_new(SETAE_BACKING_NONE, SETAE_ADHESION_SLP, dl_max);
  CHECK(sc != NULL);
  if (!sc) return;
  setae_fibril_array fa = {E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN};
  double c0;
  CHECK(setae_compliance_c0(&fa, &c0) == SETAE_OK);
  const double ks[] = {5, 10, 20, 40, 80};
  double errq[5], qm[5], Qm = NAN;
  for (size_t q = 0; q < 5; q++) {
    setae_discrete *d = run(sc, SETAE_DISCRETE_RECURRENCE, ks[q], 0);
    CHECK(d != NULL);
    if (!d) break;
    const setae_lattice_sites *Ls = setae_discrete_sites(d);
    size_t n = setae_lattice_n(Ls);
    const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
    double fmax = 0, fmin = INFINITY, sum = 0;
    size_t natt = 0, nrings = 0;
    for (size_t j = 0; j < n; j++) {
      double f = (x[j] * x[j] + y[j] * y[j]) / (2 * R_SPH);
      if (D_MAX - f <= 0) continue;
      natt++;
      int seen = 0; /* one detachment event per ring of equal f (the lattice's symmetry) */
      for (size_t k = 0; k < j; k++) {
        double fk = (x[k] * x[k] + y[k] * y[k]) / (2 * R_SPH);
        seen |= fabs(fk - f) < 1e-12;
      }
      nrings += !seen;
      sum += D_MAX - f;
      fmax = fmax > f ? fmax : f;
      fmin = fmin < f ? fmin : f;
    }
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    Qm = E_INF / c0 * setae_material_relaxation(setae_scene_material(sc), T_HOLD) * sum;
    double t_inc = T_HOLD + (D_MAX + dl_max - fmax) / V_RET;
    double t_end = T_HOLD + (D_MAX + dl_max - fmin) / V_RET;
    errq[q] = fabs(Sm->Q_m - Qm) / Qm;
    printf("none/slp k = %g: n = %zu, attached %zu; steps %ld, solves %ld; t_inc %.15g (want "
           "%.15g), t_end %.15g (want %.15g), Q_m %.15g (want %.15g, rel err %.3g)\n",
           ks[q], n, Sm->n_contact_max, Sm->steps, Sm->lin_solves, Sm->t_inc, t_inc, Sm->t_end,
           t_end, Sm->Q_m, Qm, errq[q]);
    CHECK(Sm->method == SETAE_DISCRETE_RECURRENCE);
    CHECK(Sm->n_contact_max == natt);
    CHECK(Sm->detach_events == nrings);
    CHECK(Sm->detached == 1);
    CHECK_CLOSE(Sm->t_m, T_HOLD, 1e-15);
    CHECK_CLOSE(Sm->t_inc, t_inc, 1e-12);
    CHECK_CLOSE(Sm->t_end, t_end, 1e-12);
    qm[q] = Sm->Q_m;
    setae_discrete_free(&d);
  }
  for (size_t q = 1; q < 5; q++) {
    double order = log2(errq[q - 1] / errq[q]);
    printf("none/slp Q_m: order dt = t_s/%g -> t_s/%g: %.3f\n", ks[q - 1], ks[q], order);
    CHECK(order >= 1.9 && order <= 2.1);
  }
  double bound = 1.5 * fabs(qm[4] - qm[3]) / 3;
  printf("none/slp Q_m: error at t_s/80 %.3g, bound %.3g\n", fabs(qm[4] - Qm), bound);
  CHECK(fabs(qm[4] - Qm) <= bound);
  setae_scene_free(&sc);
}

/* (2), (3) Half-space backing: t_inc, Q_pulloff and t_end of the recurrence at dt, dt/2, dt/4,
 * dt/8 (dt = t_s/10) against IDA at rtol 1e-10. The recurrence is the product trapezoidal rule
 * (P linear on a step), second order, and the events are located to round-off on re-solved levels,
 * so the event times and the force minimum (at an avalanche) are second order too: the error must
 * fall by 4 per halving (asserted: an observed order in [1.8, 2.2]). The bound at the finest dt is
 * Richardson's a-posteriori estimate of a second-order error, |x_h - x_{2h}|/3, with a factor 1.5
 * of margin, plus 1e-9 relative for the reference's own error (rtol 1e-10). The events themselves
 * (count, largest avalanche, contact size) must be those of IDA at every dt. */
static void converge(setae_adhesion_law law, double P_c, const char *name) {
  setae_scene *sc = scene_new(SETAE_BACKING_HALFSPACE, law, P_c);
  CHECK(sc != NULL);
  if (!sc) return;
  setae_discrete *ref = run(sc, SETAE_DISCRETE_IDA, 0, 1e-10);
  CHECK(ref != NULL);
  if (!ref) {
    setae_scene_free(&sc);
    return;
  }
  const setae_discrete_summary *R = setae_discrete_get_summary(ref);
  printf("%s IDA: n %zu, contact %zu, t_inc %.15g, Q_pulloff %.15g at %.15g, t_end %.15g, "
         "detach events %zu, largest %zu, steps %ld\n",
         name, R->n_pillars, R->n_contact_max, R->t_inc, R->Q_pulloff, R->t_pulloff, R->t_end,
         R->detach_events, R->largest_avalanche, R->steps);
  CHECK(R->detached == 1 && R->detach_events > 1);
  const double ks[] = {10, 20, 40, 80};
  double x[4][3], want[3] = {R->t_inc, R->Q_pulloff, R->t_end};
  const char *what[3] = {"t_inc", "Q_pulloff", "t_end"};
  size_t nk = 0;
  for (size_t q = 0; q < 4; q++) {
    setae_discrete *d = run(sc, SETAE_DISCRETE_RECURRENCE, ks[q], 0);
    CHECK(d != NULL);
    if (!d) break;
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    x[q][0] = Sm->t_inc;
    x[q][1] = Sm->Q_pulloff;
    x[q][2] = Sm->t_end;
    printf("%s recurrence dt = t_s/%g: t_inc err %.3g, Q_pulloff err %.3g, t_end err %.3g; "
           "events %zu, largest %zu, steps %ld, solves %ld (%ld locating)\n",
           name, ks[q], x[q][0] - want[0], x[q][1] - want[1], x[q][2] - want[2],
           Sm->detach_events, Sm->largest_avalanche, Sm->steps, Sm->lin_solves, Sm->root_evals);
    CHECK(Sm->detached == 1);
    CHECK(Sm->n_contact_max == R->n_contact_max);
    CHECK(Sm->detach_events == R->detach_events);
    CHECK(Sm->largest_avalanche == R->largest_avalanche);
    CHECK_CLOSE(Sm->t_m, R->t_m, 1e-15);
    setae_discrete_free(&d);
    nk++;
  }
  if (nk == 4)
    for (size_t c = 0; c < 3; c++) {
      for (size_t q = 1; q < 4; q++) {
        double order = log2(fabs(x[q - 1][c] - want[c]) / fabs(x[q][c] - want[c]));
        printf("%s %s: order dt/%g -> dt/%g: %.3f\n", name, what[c], ks[q - 1], ks[q], order);
        CHECK(order >= 1.8 && order <= 2.2);
      }
      double bound = 1.5 * fabs(x[3][c] - x[2][c]) / 3 + 1e-9 * fabs(want[c]);
      printf("%s %s: error at dt/8 %.3g, bound %.3g\n", name, what[c], fabs(x[3][c] - want[c]),
             bound);
      CHECK(fabs(x[3][c] - want[c]) <= bound);
    }
  setae_discrete_free(&ref);
  setae_scene_free(&sc);
}

/* (4) The CG path (FFT products) gives the dense path's answer; rows land on the requested times
 * exactly; pillar snapshots. */
static void cg_and_rows(void) {
  setae_scene *sc = scene_new(SETAE_BACKING_HALFSPACE, SETAE_ADHESION_PC, 0.02);
  CHECK(sc != NULL);
  if (!sc) return;
  const double tout[] = {0, 1, 2.5, 3.3, 4.2}, tpil[] = {2};
  setae_discrete *dd = NULL, *dc = NULL;
  int st = SETAE_OK;
  for (int pass = 0; pass < 2 && st == SETAE_OK; pass++) {
    setae_discrete **d = pass ? &dc : &dd;
    st = setae_discrete_create(sc, d, NULL, 0);
    if (!st) st = setae_discrete_set_method(*d, SETAE_DISCRETE_RECURRENCE);
    if (!st)
      st = setae_discrete_set_linalg(*d, pass ? SETAE_DISCRETE_LINALG_FFT
                                              : SETAE_DISCRETE_LINALG_DENSE);
    if (!st) st = setae_discrete_set_steps_per_scale(*d, 20);
    if (!st) st = setae_discrete_set_output_times(*d, 5, tout);
    if (!st) st = setae_discrete_set_pillar_times(*d, 1, tpil);
    if (!st) st = setae_discrete_run(*d);
    if (st) fprintf(stderr, "run: %s: %s\n", setae_strerror(st), setae_discrete_message(*d));
  }
  CHECK(st == SETAE_OK && dd != NULL);
  if (st == SETAE_OK && dd) {
    const setae_discrete_summary *A = setae_discrete_get_summary(dd),
                                 *C = setae_discrete_get_summary(dc);
    printf("dense vs CG: t_inc %.15g / %.15g, Q_pulloff %.15g / %.15g; CG iterations %ld, "
           "products %ld, solves %ld\n",
           A->t_inc, C->t_inc, A->Q_pulloff, C->Q_pulloff, C->krylov_iters, C->products,
           C->lin_solves);
    CHECK(C->linalg == SETAE_DISCRETE_LINALG_FFT && C->krylov_iters > 0);
    /* the CG stops at a relative residual of 1e-12 (rtol 1e-8): the same levels to ~1e-12 */
    CHECK_CLOSE(C->t_inc, A->t_inc, 1e-10);
    CHECK_CLOSE(C->Q_pulloff, A->Q_pulloff, 1e-10);
    CHECK_CLOSE(C->t_end, A->t_end, 1e-10);
    CHECK(C->detach_events == A->detach_events);
    /* every requested time is a row of its own, in order, not an event row */
    const setae_discrete_row *rw = setae_discrete_rows(dc);
    size_t nr = setae_discrete_nrows(dc), k = 0, nev = 0;
    for (size_t r = 0; r < nr; r++) {
      if (r) CHECK(rw[r].t >= rw[r - 1].t);
      if (rw[r].is_event) nev++;
      else {
        CHECK(k < 5 && rw[r].t == tout[k]);
        k++;
      }
    }
    CHECK(k == 5);
    CHECK(nev >= 2 * C->detach_events);
    /* the row at t = 1 (hold): delta0 = delta_max */
    for (size_t r = 0; r < nr; r++)
      if (!rw[r].is_event && rw[r].t == 1) CHECK_CLOSE(rw[r].delta, D_MAX, 1e-15);
    CHECK(setae_discrete_npillar_rows(dc) == C->n_pillars);
    const setae_pillar_row *pr = setae_discrete_pillar_rows(dc);
    double Q = 0;
    for (size_t j = 0; j < setae_discrete_npillar_rows(dc); j++) {
      Q += pr[j].P;
      if (pr[j].state == SETAE_PILLAR_ATTACHED)
        CHECK_CLOSE(pr[j].delta, D_MAX - (pr[j].x * pr[j].x + pr[j].y * pr[j].y) / (2 * R_SPH),
                    1e-8);
    }
    CHECK(pr[0].t == 2);
    CHECK_CLOSE(Q, C->Q_m, 1e-12); /* t = 2 is t_m */
  }
  setae_discrete_free(&dd);
  setae_discrete_free(&dc);
  setae_scene_free(&sc);
}

/* (5) Force control is refused with a message. */
static void force_refused(void) {
  setae_scene *sc = scene_new(SETAE_BACKING_NONE, SETAE_ADHESION_NONE, 0);
  setae_protocol *p = NULL;
  CHECK(sc != NULL);
  if (!sc) return;
  int st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, 1.0, T_HOLD, V_RET, &p);
  if (!st) st = setae_scene_set_protocol(sc, p);
  setae_protocol_free(&p);
  CHECK(st == SETAE_OK);
  setae_discrete *d = NULL;
  if (!st) st = setae_discrete_create(sc, &d, NULL, 0);
  if (!st) st = setae_discrete_set_method(d, SETAE_DISCRETE_RECURRENCE);
  if (!st) st = setae_discrete_run(d);
  CHECK(st == SETAE_ERR_UNSUPPORTED);
  CHECK(d && strstr(setae_discrete_message(d), "force control") != NULL);
  CHECK(setae_discrete_get_summary(d) == NULL);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* (6) Any allocation of a run may fail: the run reports SETAE_ERR_NOMEM (with a message) and
 * leaks nothing (under the sanitizer build); once no site fails it succeeds. Every one of the
 * first 100 allocation sites is failed (set-up, first levels), then every 7th (about 400 in all),
 * each with the dense and the FFT path. */
static void alloc_faults(void) {
  setae_scene *sc = scene_new(SETAE_BACKING_HALFSPACE, SETAE_ADHESION_SCHAPERY, 0.02);
  CHECK(sc != NULL);
  if (!sc) return;
  int ok = 0;
  long k = 0;
  for (; k < 5000 && !ok; k += k < 200 ? 1 : (k % 2 ? 13 : 1)) {
    setae_discrete *d = NULL;
    setae_fault_reset(); /* the count starts at the run */
    int st = setae_discrete_create(sc, &d, NULL, 0);
    if (!st) st = setae_discrete_set_method(d, SETAE_DISCRETE_RECURRENCE);
    if (!st) st = setae_discrete_set_linalg(d, k % 2 ? SETAE_DISCRETE_LINALG_FFT
                                                      : SETAE_DISCRETE_LINALG_DENSE);
    if (!st) st = setae_discrete_set_steps_per_scale(d, 2);
    CHECK(st == SETAE_OK);
    if (st) break;
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_ALLOC, k / 2);
    st = setae_discrete_run(d);
    setae_fault_reset();
    if (st == SETAE_OK) ok = 1;
    else {
      if (st != SETAE_ERR_NOMEM)
        fprintf(stderr, "fault %ld: %s: %s\n", k / 2, setae_strerror(st),
                setae_discrete_message(d));
      CHECK(st == SETAE_ERR_NOMEM);
      if (!setae_discrete_message(d)[0]) fprintf(stderr, "fault %ld: no message\n", k / 2);
      CHECK(setae_discrete_message(d)[0] != '\0');
      CHECK(setae_discrete_get_summary(d) == NULL);
    }
    setae_discrete_free(&d);
  }
  printf("allocation faults: the run succeeds from fault site %ld on\n", k / 2);
  CHECK(ok);
  setae_scene_free(&sc);
}

int main(void) {
  none_slp();
  converge(SETAE_ADHESION_PC, 0.02, "pc");
  converge(SETAE_ADHESION_SCHAPERY, 0.02, "schapery");
  cg_and_rows();
  force_refused();
  alloc_faults();
  CHECK_DONE();
}
