/* test_validation_discrete_reduced.c: the discrete engine's reduced integrator (exact between
 * events, issue 19) against the IDA engine (the full-coupling reference) at rtol 1e-10 on every
 * law, every backing, the standard solid and an 8-term Prony series, off-axis punches and a table
 * with reloading; its count of linear solves; and backing = none against closed forms. */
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
#include "adhesion_kit.h"

/* The array of test_discrete_recurrence: E_inf* = 1, nu = 0.3, b = 0.5, l = 2, square lattice of
 * spacing 2, patch radius 10 (81 pillars); a sphere R = 100 at delta_max = 0.2 (about 25 pillars in
 * contact), held to t_hold = 2, retracted at V = 0.05. */
static const double E_INF = 1, NU = 0.3, B = 0.5, L = 2, S = 2, RADIUS = 10;
static const double R_SPH = 100, D_MAX = 0.2, T_HOLD = 2, V_RET = 0.05;

typedef enum { MAT_SOLID, MAT_PDMS8 } mat_kind;

static setae_material *material(mat_kind k) {
  setae_material *m = NULL;
  if (k == MAT_SOLID) {
    setae_material_create_standard_solid(0.5, 1.0, &m);
  } else { /* models/materials/pdms_8term.ini */
    static const double g[8] = {0.757103, 0.4777, 0.301408, 0.190176,
                                0.119993, 0.0757103, 0.04777, 0.0301408};
    static const double tau[8] = {1e-05, 0.0001, 0.001, 0.01, 0.1, 1, 10, 100};
    setae_material_create_prony(8, g, tau, &m);
  }
  return m;
}

typedef struct {
  setae_backing bk;
  double H;
  setae_adhesion_law law;
  double param;
  mat_kind mat;
  double x0, y0;
  int table; /* 1: a displacement table with unloading and reloading */
  double t_scale; /* the time unit of the protocol (the 8-term series relaxes over 1e-5..100) */
} case_t;

static setae_scene *scene_new(const case_t *c) {
  setae_scene *sc = NULL;
  setae_material *m = material(c->mat);
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!m) st = SETAE_ERR_INVALID;
  double ts = c->t_scale;
  if (!st) {
    if (c->table) {
      const double t[6] = {0, 1 * ts, 2 * ts, 3 * ts, 4 * ts, 8 * ts};
      const double v[6] = {0, D_MAX, 0.3 * D_MAX, D_MAX, D_MAX, -0.8 * D_MAX};
      st = setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 6, t, v, &p);
    } else {
      st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D_MAX, T_HOLD * ts,
                                                   V_RET / ts, &p);
    }
  }
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN},
                             {c->bk, c->H, NAN},
                             RADIUS};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  setae_punch pu = {SETAE_PUNCH_SPHERE, R_SPH, NAN, NAN, NAN, c->x0, c->y0};
  if (!st) st = setae_scene_set_punch(sc, &pu);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = tk_set_adhesion(sc, c->law, c->param);
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (st) {
    fprintf(stderr, "scene set-up failed: %s\n", setae_strerror(st));
    setae_scene_free(&sc);
  }
  return sc;
}

static setae_discrete *run(const setae_scene *sc, setae_discrete_method method,
                           setae_discrete_linalg la, size_t nt, const double *tt) {
  setae_discrete *d = NULL;
  char msg[320];
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (st) {
    fprintf(stderr, "create: %s: %s\n", setae_strerror(st), msg);
    return NULL;
  }
  st = setae_discrete_set_method(d, method);
  if (!st) st = setae_discrete_set_linalg(d, la);
  /* rtol 1e-11: at 1e-10 the table pc case's t_end differs by 1.2e-9 of t_hold, the two engines'
   * own integration error (it falls to 2.7e-11 at 1e-11 and 3.2e-12 at 1e-12), so 1e-9 is
   * asserted one decade tighter in rtol */
  if (!st) st = setae_discrete_set_rtol(d, 1e-11);
  if (!st) st = setae_discrete_set_output_times(d, nt, tt);
  if (!st) st = setae_discrete_set_event_rows(d, 0);
  if (!st) st = setae_discrete_run(d);
  if (st) {
    fprintf(stderr, "run (%d): %s: %s\n", (int)method, setae_strerror(st),
            setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

static double rel(double a, double b, double scale) { return fabs(a - b) / scale; }

/* The count of linear solves: n + 2 per set change (the basis), one per avalanche round; each
 * event instant changes the set at most once, the initial contact once. */
static void check_count(const setae_discrete_summary *Sm, size_t m) {
  CHECK(Sm->lin_solves == (long)(m + 2) * Sm->set_changes + Sm->avalanche_rounds);
  CHECK(Sm->set_changes >= 1 &&
        Sm->set_changes <= (long)(Sm->touch_events + Sm->detach_events) + 1);
  CHECK(Sm->avalanche_rounds >= Sm->set_changes);
}

/* Reduced against IDA on one case: t_inc, t_pulloff, Q_pulloff, t_end, Q at 60 output times to
 * <= 1e-9 (relative; Q against its largest magnitude), the event counts and the largest
 * avalanche equal. */
static void compare_x(const char *name, const case_t *c, setae_discrete_linalg la, int rearm) {
  setae_scene *sc = scene_new(c);
  CHECK(sc != NULL);
  if (!sc) return;
  double tt[60];
  double t_last = c->table ? 8 * c->t_scale : (T_HOLD + (D_MAX + 0.3) / V_RET) * c->t_scale;
  for (size_t k = 0; k < 60; k++) tt[k] = t_last * (double)k / 59.0;
  setae_discrete *ref = run(sc, SETAE_DISCRETE_IDA, SETAE_DISCRETE_LINALG_DENSE, 60, tt);
  setae_discrete *red = run(sc, SETAE_DISCRETE_REDUCED, la, 60, tt);
  CHECK(ref != NULL && red != NULL);
  if (ref && red) {
    const setae_discrete_summary *A = setae_discrete_get_summary(ref);
    const setae_discrete_summary *R = setae_discrete_get_summary(red);
    size_t nr = setae_discrete_nrows(ref), nd = setae_discrete_nrows(red);
    const setae_discrete_row *ra = setae_discrete_rows(ref), *rd = setae_discrete_rows(red);
    double qs = 0, eq = 0;
    for (size_t k = 0; k < nr; k++) qs = fmax(qs, fabs(ra[k].Q));
    CHECK(nr == nd);
    for (size_t k = 0; k < nr && k < nd; k++) {
      CHECK(ra[k].t == rd[k].t);
      eq = fmax(eq, rel(rd[k].Q, ra[k].Q, qs));
    }
    double ts = T_HOLD * c->t_scale;
    double e_inc = rel(R->t_inc, A->t_inc, ts), e_po = rel(R->t_pulloff, A->t_pulloff, ts);
    double e_qpo = rel(R->Q_pulloff, A->Q_pulloff, qs), e_end = rel(R->t_end, A->t_end, ts);
    printf("%-28s n %zu, contact %zu/%zu, events %zu+%zu/%zu+%zu, largest %zu/%zu; errors: t_inc "
           "%.2g, t_pulloff %.2g, Q_pulloff %.2g, t_end %.2g, Q(t) %.2g; IDA %ld steps %ld "
           "solves, reduced %ld steps %ld solves (%ld sets, %ld rounds) %ld products\n",
           name, R->n_pillars, R->n_contact_max, A->n_contact_max, R->touch_events,
           R->detach_events, A->touch_events, A->detach_events, R->largest_avalanche,
           A->largest_avalanche, e_inc, e_po, e_qpo, e_end, eq, A->steps, A->lin_solves, R->steps,
           R->lin_solves, R->set_changes, R->avalanche_rounds, R->products);
    CHECK(R->method == SETAE_DISCRETE_REDUCED && A->method == SETAE_DISCRETE_IDA);
    CHECK(R->n_contact_max == A->n_contact_max);
    CHECK(R->touch_events == A->touch_events);
    CHECK(R->detach_events == A->detach_events);
    CHECK(R->largest_avalanche == A->largest_avalanche);
    CHECK(R->detached == A->detached);
    CHECK(A->detach_events > 0);
    CHECK(e_inc <= 1e-9);
    if (!rearm) {
      CHECK(e_po <= 1e-9);
      CHECK(e_qpo <= 1e-9);
      CHECK(isnan(A->t_end) ? isnan(R->t_end) : e_end <= 1e-9);
    }
    CHECK(eq <= 1e-9);
    check_count(R, setae_material_nterms(setae_scene_material(sc)));
  }
  setae_discrete_free(&ref);
  setae_discrete_free(&red);
  setae_scene_free(&sc);
}

static void compare(const char *name, const case_t *c, setae_discrete_linalg la) {
  compare_x(name, c, la, 0);
}

/* Backing none, law slp: every pillar on its own, P_j = (E/c0) [Psi(t)(delta_max - f_j) -
 * V int_{t_hold}^t Psi(t - tau) dtau] while delta0(t) - f_j >= -dl_max, so Q(t) and the detachment
 * instants t_j = t_hold + (delta_max + dl_max - f_j)/V are closed forms: <= 1e-10 asserted (the
 * solves are exact, the local ODEs in closed form). */
static void none_closed_form(mat_kind mk, const char *name) {
  const double dl_max = 0.1;
  case_t c = {SETAE_BACKING_NONE, NAN, SETAE_ADHESION_SLP, dl_max, mk, 0.3, -0.2, 0, 1};
  setae_scene *sc = scene_new(&c);
  CHECK(sc != NULL);
  if (!sc) return;
  setae_fibril_array fa = {E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN};
  double c0;
  CHECK(setae_compliance_c0(&fa, &c0) == SETAE_OK);
  const setae_material *mat = setae_scene_material(sc);
  double tt[50];
  for (size_t k = 0; k < 50; k++) tt[k] = (T_HOLD + (D_MAX + dl_max) / V_RET) * (double)k / 49.0;
  setae_discrete *d = run(sc, SETAE_DISCRETE_REDUCED, SETAE_DISCRETE_LINALG_DENSE, 50, tt);
  CHECK(d != NULL);
  if (d) {
    const setae_lattice_sites *Ls = setae_discrete_sites(d);
    size_t n = setae_lattice_n(Ls);
    const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    const setae_discrete_row *rows = setae_discrete_rows(d);
    double fhi = 0, flo = INFINITY, qs = 0, eq = 0;
    size_t nrows = setae_discrete_nrows(d);
    for (size_t j = 0; j < n; j++) {
      double f = (pow(x[j] - c.x0, 2) + pow(y[j] - c.y0, 2)) / (2 * R_SPH);
      if (D_MAX - f <= 0) continue;
      fhi = fhi > f ? fhi : f;
      flo = flo < f ? flo : f;
    }
    for (size_t k = 0; k < nrows; k++) {
      double t = rows[k].t, Q = 0;
      double d0 = t <= T_HOLD ? D_MAX : D_MAX - V_RET * (t - T_HOLD);
      double ret = t <= T_HOLD ? 0 : V_RET * setae_material_relaxation_integral(mat, t - T_HOLD);
      for (size_t j = 0; j < n; j++) {
        double f = (pow(x[j] - c.x0, 2) + pow(y[j] - c.y0, 2)) / (2 * R_SPH);
        if (D_MAX - f <= 0 || d0 - f < -dl_max) continue;
        Q += E_INF / c0 * (setae_material_relaxation(mat, t) * (D_MAX - f) - ret);
      }
      qs = fmax(qs, fabs(Q));
      eq = fmax(eq, fabs(rows[k].Q - Q));
    }
    eq /= qs;
    double t_inc = T_HOLD + (D_MAX + dl_max - fhi) / V_RET;
    double t_end = T_HOLD + (D_MAX + dl_max - flo) / V_RET;
    printf("none/slp %-8s n %zu, contact %zu: t_inc err %.2g, t_end err %.2g, Q(t) err %.2g "
           "(%zu rows), %ld steps, %ld solves\n",
           name, n, Sm->n_contact_max, fabs(Sm->t_inc - t_inc) / t_inc,
           fabs(Sm->t_end - t_end) / t_end, eq, nrows, Sm->steps, Sm->lin_solves);
    CHECK(Sm->detached == 1);
    CHECK_CLOSE(Sm->t_inc, t_inc, 1e-10);
    CHECK_CLOSE(Sm->t_end, t_end, 1e-10);
    CHECK(eq <= 1e-10);
    check_count(Sm, setae_material_nterms(mat));
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* AUTO runs the reduced engine under displacement control and under force control (issue 19;
 * test_validation_discrete_reduced_force); the summary names the engine that ran. */
static void auto_choice(void) {
  case_t c = {SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_PC, 0.02, MAT_SOLID, 0.7, 0.3, 0, 1};
  setae_scene *sc = scene_new(&c);
  CHECK(sc != NULL);
  if (!sc) return;
  double t1 = 1;
  setae_discrete *d = run(sc, SETAE_DISCRETE_AUTO, SETAE_DISCRETE_LINALG_DENSE, 1, &t1);
  CHECK(d != NULL && setae_discrete_get_summary(d)->method == SETAE_DISCRETE_REDUCED);
  setae_discrete_free(&d);
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, 1.0, T_HOLD, 0.5, &p) ==
        SETAE_OK);
  CHECK(setae_scene_set_protocol(sc, p) == SETAE_OK);
  setae_protocol_free(&p);
  d = run(sc, SETAE_DISCRETE_AUTO, SETAE_DISCRETE_LINALG_DENSE, 1, &t1);
  CHECK(d != NULL && setae_discrete_get_summary(d)->method == SETAE_DISCRETE_REDUCED);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

int main(void) {
  auto_choice();
  none_closed_form(MAT_SOLID, "solid");
  none_closed_form(MAT_PDMS8, "pdms8");
  const setae_discrete_linalg DN = SETAE_DISCRETE_LINALG_DENSE;
  /* laws on the half-space, off-axis sphere, standard solid */
  case_t c = {SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_NONE, 0, MAT_SOLID, 0.7, 0.3, 0, 1};
  compare("halfspace none solid", &c, DN);
  c.law = SETAE_ADHESION_SLP;
  c.param = 0.05;
  compare("halfspace slp solid", &c, DN);
  c.law = SETAE_ADHESION_PC;
  c.param = 0.02;
  compare("halfspace pc solid", &c, DN);
  compare("halfspace pc solid fft", &c, SETAE_DISCRETE_LINALG_FFT);
  c.law = SETAE_ADHESION_SCHAPERY;
  c.param = 0.02;
  compare("halfspace schapery solid", &c, DN);
  /* the layer and the 8-term series */
  /* on the protocol's time unit 0.01 (the 8-term series spans 1e-5..100): on the unit 0.1 the IDA
   * reference fails with IDA_ERR_FAIL just after an event, restarted at its last step size */
  case_t l = {SETAE_BACKING_LAYER, 4.0, SETAE_ADHESION_PC, 0.02, MAT_PDMS8, -0.9, 0.4, 0, 0.01};
  compare("layer pc pdms8", &l, DN);
  l.law = SETAE_ADHESION_SCHAPERY;
  compare("layer schapery pdms8", &l, DN);
  l.bk = SETAE_BACKING_NONE;
  l.law = SETAE_ADHESION_PC;
  compare("none pc pdms8", &l, DN);
  /* a table with unloading and reloading */
  case_t t = {SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_PC, 0.02, MAT_SOLID, 0.5, 0.5, 1, 1};
  compare("table pc solid", &t, DN);
  /* Schapery on the reloading table: a pillar tensile, then compressive, then tensile again must
   * restart its memory (t0_j). The IDA engine used to disarm that reset root at a restart that
   * found the pillar compressive (ida_engine.c restart()), so it kept the decayed memory: t_pulloff
   * differed by 0.2 t_hold and Q_pulloff by 5e-4. Fixed: the arm is kept while attached. */
  t.law = SETAE_ADHESION_SCHAPERY;
  compare("table schapery solid", &t, DN);
  CHECK_DONE();
}
