/* test_validation_discrete_reduced_force.c: the reduced engine (issue 19) under FORCE control
 * against the IDA engine (the full-coupling reference, delta0 an algebraic unknown) at rtol 1e-11
 * on every law, every backing, the standard solid and an 8-term Prony series, a force table with
 * unloading, reloading and the tensile pull-off jump, and force-controlled step-hold-retract, on
 * off-axis punches; its count of linear solves; a backing = none closed form with a flat punch
 * (independent pillars share the load equally); and AUTO's choice. On a fixed set the reduced
 * engine's delta0(t) is explicit (reduced.c, expand): rho Q = E (delta0 Zs - Ys) +
 * sum_i e^{-(t - t_e)/theta_i} Qq_i - sum_i h_i U_i, theta_i U_i' = Q - U_i, Q linear. */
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

/* the array of test_validation_discrete_reduced (81 pillars, E_inf* = 1, spacing 2, radius 10) */
static const double E_INF = 1, NU = 0.3, B = 0.5, L = 2, S = 2, RADIUS = 10;
static const double R_SPH = 100, T_HOLD = 2, V_RET = 0.05;
static const double Q1 = 0.6; /* the held force: about 25 pillars in contact */

typedef enum { MAT_SOLID, MAT_PDMS8 } mat_kind;
typedef enum { PR_SHR, PR_TABLE } prot_kind;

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
  prot_kind prot;
  double t_scale;
  double q_end; /* the table's last force (tensile: the pull-off jump) */
  double q4;    /* the force at t = 4 (Q1: a hold after reloading) */
} case_t;

/* The force table: Q1 at 0+, held, unloaded to 0.3 Q1, reloaded to Q1, on to q4, then down to
 * q_end (times in units of t_scale). The comparisons take q4 = 1.1 Q1: with a hold after t_unload
 * (q4 = Q1) the IDA engine's dQ/dt root is identically 0 there and IDA stops with IDA_ILL_INPUT
 * ("Root found at and very near t") at the first restart on it (measured: t = 3.016 and 3.669 on
 * these cases); the reduced engine skips a root within its rounding noise and runs the hold (the
 * closed form below has it). */
static const double TT[6] = {0, 1, 2, 3, 4, 8};

static setae_scene *scene_new(const case_t *c, setae_punch_shape shape, double radius_p) {
  setae_scene *sc = NULL;
  setae_material *m = material(c->mat);
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!m) st = SETAE_ERR_INVALID;
  double ts = c->t_scale;
  if (!st) {
    if (c->prot == PR_TABLE) {
      double t[6], v[6] = {Q1, Q1, 0.3 * Q1, Q1, c->q4, c->q_end};
      for (int k = 0; k < 6; k++) t[k] = TT[k] * ts;
      st = setae_protocol_create_table(SETAE_CONTROL_FORCE, 6, t, v, &p);
    } else {
      st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_FORCE, Q1, T_HOLD * ts,
                                                   V_RET / ts, &p);
    }
  }
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN},
                             {c->bk, c->H, NAN},
                             RADIUS};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  setae_punch pu = {shape, R_SPH, radius_p, NAN, NAN, c->x0, c->y0};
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

static double rel(double a, double b, double scale) {
  if (isnan(a) && isnan(b)) return 0;
  return fabs(a - b) / scale;
}

/* The count of linear solves under force control: n + 2 per set change (the basis), two per
 * avalanche round (its delta0 needs C_SS^{-1} 1_S besides the right-hand side, as the IDA
 * engine's set_forces); exact on a force table, and between one and two per round on a
 * force-controlled step-hold-retract (one per round once its retraction is under displacement
 * control). */
static void check_count(const setae_discrete_summary *Sm, size_t m, int table) {
  long basis = (long)(m + 2) * Sm->set_changes;
  if (table) CHECK(Sm->lin_solves == basis + 2 * Sm->avalanche_rounds);
  else
    CHECK(Sm->lin_solves > basis + Sm->avalanche_rounds &&
          Sm->lin_solves < basis + 2 * Sm->avalanche_rounds);
  CHECK(Sm->set_changes >= 1 &&
        Sm->set_changes <= (long)(Sm->touch_events + Sm->detach_events) + 1);
  CHECK(Sm->avalanche_rounds >= Sm->set_changes - 1);
}

static void compare(const char *name, const case_t *c, setae_discrete_linalg la) {
  setae_scene *sc = scene_new(c, SETAE_PUNCH_SPHERE, NAN);
  CHECK(sc != NULL);
  if (!sc) return;
  double tt[60];
  double t_last = c->prot == PR_TABLE ? TT[5] * c->t_scale : (T_HOLD + 0.6 / V_RET) * c->t_scale;
  for (size_t k = 0; k < 60; k++) tt[k] = t_last * (double)k / 59.0;
  setae_discrete *ref = run(sc, SETAE_DISCRETE_IDA, SETAE_DISCRETE_LINALG_DENSE, 60, tt);
  setae_discrete *red = run(sc, SETAE_DISCRETE_REDUCED, la, 60, tt);
  CHECK(ref != NULL && red != NULL);
  if (ref && red) {
    const setae_discrete_summary *A = setae_discrete_get_summary(ref);
    const setae_discrete_summary *R = setae_discrete_get_summary(red);
    size_t nr = setae_discrete_nrows(ref), nd = setae_discrete_nrows(red);
    const setae_discrete_row *ra = setae_discrete_rows(ref), *rd = setae_discrete_rows(red);
    double qs = 0, ds = 0, eq = 0, ed = 0;
    for (size_t k = 0; k < nr; k++) {
      qs = fmax(qs, fabs(ra[k].Q));
      if (isfinite(ra[k].delta)) ds = fmax(ds, fabs(ra[k].delta));
    }
    CHECK(nr == nd);
    for (size_t k = 0; k < nr && k < nd; k++) {
      CHECK(ra[k].t == rd[k].t);
      CHECK(isnan(ra[k].delta) == isnan(rd[k].delta));
      CHECK(ra[k].n_attached == rd[k].n_attached);
      eq = fmax(eq, rel(rd[k].Q, ra[k].Q, qs));
      ed = fmax(ed, rel(rd[k].delta, ra[k].delta, ds));
    }
    double ts = T_HOLD * c->t_scale;
    double e_inc = rel(R->t_inc, A->t_inc, ts), e_po = rel(R->t_pulloff, A->t_pulloff, ts);
    double e_qpo = rel(R->Q_pulloff, A->Q_pulloff, qs), e_end = rel(R->t_end, A->t_end, ts);
    double e_dinc = rel(R->delta_inc, A->delta_inc, ds), e_jump = rel(R->t_jump, A->t_jump, ts);
    printf("%-30s n %zu, contact %zu/%zu, events %zu+%zu/%zu+%zu, largest %zu/%zu, jump %d/%d; "
           "errors: t_inc %.2g, delta_inc %.2g, t_pulloff %.2g, Q_pulloff %.2g, t_end %.2g, "
           "t_jump %.2g, Q(t) %.2g, delta0(t) %.2g; IDA %ld steps %ld solves, reduced %ld steps "
           "%ld solves (%ld sets, %ld rounds) %ld products\n",
           name, R->n_pillars, R->n_contact_max, A->n_contact_max, R->touch_events,
           R->detach_events, A->touch_events, A->detach_events, R->largest_avalanche,
           A->largest_avalanche, R->force_jump, A->force_jump, e_inc, e_dinc, e_po, e_qpo, e_end,
           e_jump, eq, ed, A->steps, A->lin_solves, R->steps, R->lin_solves, R->set_changes,
           R->avalanche_rounds, R->products);
    CHECK(R->method == SETAE_DISCRETE_REDUCED && A->method == SETAE_DISCRETE_IDA);
    CHECK(R->n_contact_max == A->n_contact_max);
    CHECK(R->touch_events == A->touch_events);
    CHECK(R->detach_events == A->detach_events);
    CHECK(R->largest_avalanche == A->largest_avalanche);
    CHECK(R->detached == A->detached);
    CHECK(R->force_jump == A->force_jump);
    CHECK(A->detach_events > 0);
    CHECK(e_inc <= 1e-9);
    CHECK(e_dinc <= 1e-9);
    CHECK(e_po <= 1e-9);
    CHECK(e_qpo <= 1e-9);
    CHECK(isnan(A->t_end) ? isnan(R->t_end) : e_end <= 1e-9);
    CHECK(isnan(A->t_jump) ? isnan(R->t_jump) : e_jump <= 1e-9);
    CHECK(eq <= 1e-9);
    CHECK(ed <= 1e-9);
    check_count(R, setae_material_nterms(setae_scene_material(sc)), c->prot == PR_TABLE);
  }
  setae_discrete_free(&ref);
  setae_discrete_free(&red);
  setae_scene_free(&sc);
}

/* int_0^t Phi(t - tau) dQ(tau) for the piecewise-linear table (knots tk, values qk, Q(0+) = qk[0]),
 * Phi(t) = 1 - sum_i h_i e^{-t/theta_i}: the step at 0+ gives qk[0] Phi(t), each piece of rate r
 * on [a, b] (b <= t) r [(b - a) - sum_i h_i theta_i (e^{-(t - b)/theta_i} - e^{-(t - a)/theta_i})]. */
static double creep_conv(const setae_material *mat, const double *tk, const double *qk, size_t nk,
                         double t) {
  size_t m = setae_material_nterms(mat);
  const double *h = setae_material_h(mat), *th = setae_material_theta(mat);
  double phi = 1;
  for (size_t i = 0; i < m; i++) phi -= h[i] * exp(-t / th[i]);
  double s = qk[0] * phi;
  for (size_t k = 0; k + 1 < nk && tk[k] < t; k++) {
    double a = tk[k], b = fmin(tk[k + 1], t), r = (qk[k + 1] - qk[k]) / (tk[k + 1] - tk[k]);
    double v = b - a;
    for (size_t i = 0; i < m; i++) v -= h[i] * th[i] * (exp(-(t - b) / th[i]) - exp(-(t - a) / th[i]));
    s += r * v;
  }
  return s;
}

/* Backing none, a flat punch over k pillars (f_j = 0), law pc, a force table into tension: the
 * pillars are independent and equal, so P_j = Q(t)/k, E_inf* (delta0 - 0) = c0 (Phi * dP_j), i.e.
 * delta0(t) = c0 (Phi * dQ)(t) / (E_inf* k), and all k leave together (one avalanche of k: the
 * pull-off jump) when Q(t)/k = -P_c. <= 1e-10 asserted. */
static void none_closed_form(mat_kind mk, const char *name) {
  const double Pc = 0.02, q_end = -0.6;
  case_t c = {SETAE_BACKING_NONE, NAN, SETAE_ADHESION_PC, Pc, mk, 0.3, -0.2, PR_TABLE, 1, q_end, Q1};
  setae_scene *sc = scene_new(&c, SETAE_PUNCH_FLAT, 5.0);
  CHECK(sc != NULL);
  if (!sc) return;
  setae_fibril_array fa = {E_INF, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN};
  double c0;
  CHECK(setae_compliance_c0(&fa, &c0) == SETAE_OK);
  const setae_material *mat = setae_scene_material(sc);
  double tt[50];
  for (size_t k = 0; k < 50; k++) tt[k] = TT[5] * (double)k / 49.0;
  setae_discrete *d = run(sc, SETAE_DISCRETE_REDUCED, SETAE_DISCRETE_LINALG_DENSE, 50, tt);
  CHECK(d != NULL);
  if (d) {
    const setae_lattice_sites *Ls = setae_discrete_sites(d);
    size_t n = setae_lattice_n(Ls), k = 0;
    const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
    for (size_t j = 0; j < n; j++)
      k += hypot(x[j] - c.x0, y[j] - c.y0) <= 5.0;
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    const setae_discrete_row *rows = setae_discrete_rows(d);
    const double qk[6] = {Q1, Q1, 0.3 * Q1, Q1, Q1, q_end};
    double qs = 0, eq = 0, ds = 0, ed = 0;
    size_t nrows = setae_discrete_nrows(d);
    /* the jump: Q(t) = -k P_c on the last piece */
    double t_jump = TT[4] + (TT[5] - TT[4]) * (Q1 + (double)k * Pc) / (Q1 - q_end);
    for (size_t r = 0; r < nrows; r++) {
      double t = rows[r].t, Q = 0, dl = NAN;
      if (t < t_jump) {
        size_t p = 0;
        while (p + 2 < 6 && TT[p + 1] <= t) p++;
        Q = qk[p] + (qk[p + 1] - qk[p]) * (t - TT[p]) / (TT[p + 1] - TT[p]);
        dl = c0 * creep_conv(mat, TT, qk, 6, t) / (E_INF * (double)k);
        ds = fmax(ds, fabs(dl));
        ed = fmax(ed, fabs(rows[r].delta - dl));
      }
      CHECK(isnan(dl) == isnan(rows[r].delta));
      qs = fmax(qs, fabs(Q));
      eq = fmax(eq, fabs(rows[r].Q - Q));
    }
    eq /= qs;
    ed /= ds;
    printf("none/pc flat %-8s n %zu, k %zu, contact %zu: t_jump err %.2g, Q(t) err %.2g, delta0(t) "
           "err %.2g (%zu rows), %ld steps, %ld solves, largest avalanche %zu\n",
           name, n, k, Sm->n_contact_max, fabs(Sm->t_jump - t_jump) / t_jump, eq, ed, nrows,
           Sm->steps, Sm->lin_solves, Sm->largest_avalanche);
    CHECK(k > 10 && Sm->n_contact_max == k);
    CHECK(Sm->force_jump == 1 && Sm->detached == 1);
    CHECK(Sm->largest_avalanche == k && Sm->detach_events == 1 && Sm->touch_events == 0);
    CHECK_CLOSE(Sm->t_jump, t_jump, 1e-10);
    CHECK_CLOSE(Sm->t_end, t_jump, 1e-10);
    CHECK(eq <= 1e-10);
    CHECK(ed <= 1e-10);
    check_count(Sm, setae_material_nterms(mat), 1);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* AUTO runs the reduced engine under force control too; the summary names it. */
static void auto_choice(void) {
  case_t c = {SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_PC, 0.02, MAT_SOLID, 0.7, 0.3, PR_SHR, 1, 0, Q1};
  setae_scene *sc = scene_new(&c, SETAE_PUNCH_SPHERE, NAN);
  CHECK(sc != NULL);
  if (!sc) return;
  double t1 = 1;
  setae_discrete *d = run(sc, SETAE_DISCRETE_AUTO, SETAE_DISCRETE_LINALG_DENSE, 1, &t1);
  CHECK(d != NULL && setae_discrete_get_summary(d)->method == SETAE_DISCRETE_REDUCED);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

int main(void) {
  auto_choice();
  none_closed_form(MAT_SOLID, "solid");
  none_closed_form(MAT_PDMS8, "pdms8");
  const setae_discrete_linalg DN = SETAE_DISCRETE_LINALG_DENSE;
  /* the force table (unloading, reloading, pull-off jump) on the half-space, off-axis sphere */
  case_t c = {SETAE_BACKING_HALFSPACE, NAN, SETAE_ADHESION_NONE, 0, MAT_SOLID, 0.7, 0.3,
              PR_TABLE, 1, -0.6, 1.1 * Q1};
  compare("table halfspace none solid", &c, DN);
  c.law = SETAE_ADHESION_SLP;
  c.param = 0.05;
  compare("table halfspace slp solid", &c, DN);
  c.law = SETAE_ADHESION_PC;
  c.param = 0.02;
  compare("table halfspace pc solid", &c, DN);
  compare("table halfspace pc solid fft", &c, SETAE_DISCRETE_LINALG_FFT);
  c.law = SETAE_ADHESION_SCHAPERY;
  compare("table halfspace schapery solid", &c, DN);
  /* force-controlled step-hold-retract (the retraction under displacement control) */
  c.prot = PR_SHR;
  c.law = SETAE_ADHESION_NONE;
  compare("shr halfspace none solid", &c, DN);
  c.law = SETAE_ADHESION_PC;
  compare("shr halfspace pc solid", &c, DN);
  c.law = SETAE_ADHESION_SCHAPERY;
  compare("shr halfspace schapery solid", &c, DN);
  /* the layer, backing none and the 8-term series (time unit 0.01, as the displacement tests) */
  case_t l = {SETAE_BACKING_LAYER, 4.0, SETAE_ADHESION_PC, 0.02, MAT_PDMS8, -0.9, 0.4, PR_TABLE,
              0.01, -0.6, 1.1 * Q1};
  compare("table layer pc pdms8", &l, DN);
  l.law = SETAE_ADHESION_SCHAPERY;
  compare("table layer schapery pdms8", &l, DN);
  l.prot = PR_SHR;
  l.law = SETAE_ADHESION_SLP;
  l.param = 0.05;
  compare("shr layer slp pdms8", &l, DN);
  l.bk = SETAE_BACKING_NONE;
  l.prot = PR_TABLE;
  l.law = SETAE_ADHESION_PC;
  l.param = 0.02;
  compare("table none pc pdms8", &l, DN);
  CHECK_DONE();
}
