/* The discrete engine (IDA) against references that share no code with it (issue 10, checks 1,
 * 2 and 6):
 *  1. backing none, SLP, step-hold-retract: every pillar is its own Winkler point, with the closed
 *     form P_j = (E/c0)[Psi(t)(delta00 - f_j) - V int_0^{t - t_m} Psi] and the geometric
 *     detachment t_j = t_m + (delta00 - f_j + dl_max)/V; Q, t_inc, t_end and Q_off (Q just before
 *     a detachment: Q falls between them) to 1e-8;
 *  2. correspondence (loading, any backing): a displacement step held gives P(t) = Psi(t) P^e with
 *     P^e the elastic solution at E_inf* (setae_contact_solve_dense, block principal pivoting);
 *     halfspace and layer, forces per pillar and the contact count to 1e-8. Under force control
 *     (backing none, and half-space with a contact that grows by creep) the displacements at t
 *     are the elastic ones at the load Phi(t) Q_max: delta0(t) to 1e-8, the contact set exactly;
 *  6. a load-unload-reload table with halfspace backing and law pc: at every output time no free
 *     pillar is above the punch surface, no free pillar carries a force, and no attached one is
 *     below -P_c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/contact.h"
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

static setae_scene *make_scene(setae_backing bk, double H, double radius, double R,
                               setae_protocol *p, setae_adhesion_law law, double crit) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(RHO, TAU, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN}, {bk, H, NU}, radius};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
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

static setae_discrete *run(setae_scene *sc, double rtol, size_t nt, const double *t, int pillars) {
  setae_discrete *d = NULL;
  char msg[400];
  if (setae_discrete_create(sc, &d, msg, sizeof msg) != SETAE_OK) {
    fprintf(stderr, "create: %s\n", msg);
    return NULL;
  }
  setae_discrete_set_method(d, SETAE_DISCRETE_IDA);
  setae_discrete_set_rtol(d, rtol);
  setae_discrete_set_event_rows(d, 0);
  if (nt) setae_discrete_set_output_times(d, nt, t);
  if (pillars && nt) setae_discrete_set_pillar_times(d, nt, t);
  if (setae_discrete_run(d) != SETAE_OK) {
    fprintf(stderr, "run: %s\n", setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

static double c0_of(void) {
  double lf = PI * B * B * (1 - NU * NU) / L, ls = 2 * B; /* eqs. 11-12 */
  return 1 / lf + 1 / ls;
}
static double psi(double t) { return 1 + (1 - RHO) / RHO * exp(-t / TAU); }
static double psi_int(double t) { return t + (1 - RHO) / RHO * TAU * (1 - exp(-t / TAU)); }

/* ---- 1: backing none, SLP ------------------------------------------------------------------- */
static void check_none_slp(void) {
  const double d00 = 1, tm = 10, V = 0.1, dl = 0.5, R = 190, rad = 30;
  setae_protocol *p = NULL;
  setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, d00, tm, V, &p);
  setae_scene *sc = make_scene(SETAE_BACKING_NONE, NAN, rad, R, p, SETAE_ADHESION_SLP, dl);
  CHECK(sc != NULL);
  if (!sc) return;
  double times[40];
  for (int k = 0; k < 40; k++) times[k] = 0.7 * k;
  setae_discrete *d = run(sc, 1e-10, 40, times, 0);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  /* the pillars under the punch: square lattice, s = 4, f = r^2/(2R) < d00 */
  double f[400];
  size_t np = 0;
  for (int i = -8; i <= 8; i++)
    for (int j = -8; j <= 8; j++) {
      double r2 = S * S * (i * i + j * j);
      if (sqrt(r2) <= rad && r2 / (2 * R) < d00) f[np++] = r2 / (2 * R);
    }
  double c0 = c0_of(), fmax = 0;
  for (size_t k = 0; k < np; k++) fmax = fmax > f[k] ? fmax : f[k];
  double t_inc = tm + (d00 - fmax + dl) / V, t_end = tm + (d00 + dl) / V;
  /* Q at t, pillars attached while delta0 - f > -dl */
  double qmin = INFINITY;
  const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
  CHECK(Sm != NULL);
  for (size_t k = 0; k < np; k++) { /* just before pillar k goes */
    double tk = tm + (d00 - f[k] + dl) / V, q = 0;
    for (size_t j = 0; j < np; j++) {
      double tj = tm + (d00 - f[j] + dl) / V;
      if (tj >= tk) q += E / c0 * (psi(tk) * (d00 - f[j]) - V * psi_int(tk - tm));
    }
    if (q < qmin) qmin = q;
  }
  if (Sm) {
    CHECK(Sm->n_contact_max == np);
    CHECK_CLOSE(Sm->t_inc, t_inc, 1e-10);
    CHECK_CLOSE(Sm->t_end, t_end, 1e-10);
    CHECK_CLOSE(Sm->Q_pulloff, qmin, 1e-8);
    CHECK(Sm->detached == 1);
  }
  size_t nr = setae_discrete_nrows(d);
  const setae_discrete_row *rw = setae_discrete_rows(d);
  size_t nchk = 0;
  for (size_t r = 0; r < nr; r++) {
    double t = rw[r].t, q = 0;
    size_t na = 0;
    for (size_t j = 0; j < np; j++) {
      double tj = tm + (d00 - f[j] + dl) / V;
      if (t < tj) {
        na++;
        q += E / c0 * (psi(t) * (d00 - f[j]) - (t > tm ? V * psi_int(t - tm) : 0));
      }
    }
    if (fabs(t - t_inc) < 1e-6 || t > t_end) continue;
    CHECK_CLOSE(rw[r].Q, q, 1e-8 * (1 + fabs(q)) / (fabs(q) > 1 ? fabs(q) : 1));
    CHECK(rw[r].n_attached == na);
    nchk++;
  }
  CHECK(nchk >= 30);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* The dense plan of the engine's own sites with the backing's kernel (tested in
 * test_validation_compliance.c), for the elastic references. NULL on failure. */
static setae_toeplitz *dense_plan(const setae_lattice_sites *Ls, setae_backing bk, double H) {
  size_t n = setae_lattice_n(Ls);
  long imin, imax, jmin, jmax;
  setae_lattice_bounds(Ls, &imin, &imax, &jmin, &jmax);
  long di = imax - imin, dj = jmax - jmin;
  size_t ni = (size_t)(2 * di + 1), nj = (size_t)(2 * dj + 1);
  double *tl = xmalloc(ni * nj * sizeof *tl), *tab = xmalloc(ni * nj * sizeof *tab);
  setae_backing_spec spec = {bk, H, NU};
  setae_toeplitz *plan = NULL;
  if (setae_lattice_compliance_table(Ls, c0_of(), &spec, di, dj, tl) == SETAE_OK) {
    for (size_t b2 = 0; b2 < nj; b2++)
      for (size_t a = 0; a < ni; a++) tab[a * nj + b2] = tl[b2 * ni + a];
    setae_toeplitz_patch patch = {imin, imax, jmin, jmax, n, setae_lattice_i(Ls),
                                  setae_lattice_j(Ls)};
    if (setae_toeplitz_create_table(&patch, tab, SETAE_TOEPLITZ_DENSE, &plan) != SETAE_OK)
      plan = NULL;
  }
  free(tl);
  free(tab);
  return plan;
}

/* ---- 2: correspondence under a held step ---------------------------------------------------- */
static void check_step_correspondence(setae_backing bk, double H) {
  const double d00 = 1, R = 190, rad = 26;
  setae_protocol *p = NULL;
  /* a table: the step at 0+ held to t = 8 (loading only) */
  double tt[2] = {0, 8}, vv[2] = {d00, d00};
  setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, tt, vv, &p);
  setae_scene *sc = make_scene(bk, H, rad, R, p, SETAE_ADHESION_PC, 10.0);
  CHECK(sc != NULL);
  if (!sc) return;
  double times[5] = {0, 0.5, 1.5, 4, 8};
  setae_discrete *d = run(sc, 1e-11, 5, times, 1);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  /* the elastic solution at E_inf*: the LCP with beta = 1/E on the same sites, solved densely */
  const setae_lattice_sites *Ls = setae_discrete_sites(d);
  size_t n = setae_lattice_n(Ls);
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  setae_toeplitz *plan = dense_plan(Ls, bk, H);
  CHECK(plan != NULL);
  double *h = xmalloc(n * sizeof *h), *Pe = xmalloc(n * sizeof *Pe);
  for (size_t j = 0; j < n; j++) h[j] = d00 - (x[j] * x[j] + y[j] * y[j]) / (2 * R);
  setae_contact_stats cs;
  CHECK(setae_contact_solve_dense(plan, n, 1 / E, h, NULL, Pe, &cs) == SETAE_OK);
  size_t ne = 0;
  double Qe = 0;
  for (size_t j = 0; j < n; j++) {
    ne += Pe[j] > 0;
    Qe += Pe[j];
  }
  size_t nr = setae_discrete_nrows(d), npr = setae_discrete_npillar_rows(d);
  const setae_discrete_row *rw = setae_discrete_rows(d);
  const setae_pillar_row *pr = setae_discrete_pillar_rows(d);
  CHECK(nr == 5);
  CHECK(npr == 5 * n);
  for (size_t r = 0; r < nr && r < 5; r++) {
    CHECK_CLOSE(rw[r].Q, psi(rw[r].t) * Qe, 1e-9);
    CHECK(rw[r].n_attached == ne);
  }
  double worst = 0, pmax = 0;
  for (size_t k = 0; k < npr && k < 5 * n; k++) {
    size_t j = k % n;
    double want = psi(pr[k].t) * Pe[j];
    if (fabs(pr[k].P - want) > worst) worst = fabs(pr[k].P - want);
    if (fabs(want) > pmax) pmax = fabs(want);
  }
  CHECK(worst <= 1e-9 * pmax);
  printf("step correspondence, backing %d: %zu pillars, %zu in contact, Q^e = %.12g, worst "
         "pillar error %.3g of %.3g\n",
         (int)bk, n, ne, Qe, worst, pmax);
  free(h);
  free(Pe);
  setae_toeplitz_free(&plan);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- 2b: force control, backing none: delta0(t) = elastic depth at the load Phi(t) Q_max ------ */
static double elastic_depth(const double *f, size_t np, double c0, double Q) {
  double lo = 0, hi = 10;
  for (int it = 0; it < 200; it++) {
    double mid = 0.5 * (lo + hi), q = 0;
    for (size_t j = 0; j < np; j++)
      if (mid > f[j]) q += E / c0 * (mid - f[j]);
    if (q < Q) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

static void check_force_creep(void) {
  const double Q0 = 20, R = 190, rad = 34;
  double tt[2] = {0, 12}, vv[2] = {Q0, Q0};
  setae_protocol *p = NULL;
  setae_protocol_create_table(SETAE_CONTROL_FORCE, 2, tt, vv, &p);
  setae_scene *sc = make_scene(SETAE_BACKING_NONE, NAN, rad, R, p, SETAE_ADHESION_NONE, 0);
  CHECK(sc != NULL);
  if (!sc) return;
  double times[13];
  for (int k = 0; k < 13; k++) times[k] = k;
  setae_discrete *d = run(sc, 1e-10, 13, times, 0);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  double f[600];
  size_t np = 0;
  for (int i = -9; i <= 9; i++)
    for (int j = -9; j <= 9; j++) {
      double r2 = S * S * (i * i + j * j);
      if (sqrt(r2) <= rad) f[np++] = r2 / (2 * R);
    }
  double c0 = c0_of();
  size_t nr = setae_discrete_nrows(d);
  const setae_discrete_row *rw = setae_discrete_rows(d);
  CHECK(nr == 13);
  for (size_t r = 0; r < nr; r++) {
    double t = rw[r].t, phi = 1 - (1 - RHO) * exp(-t * RHO / TAU); /* theta = tau/rho */
    double dw = elastic_depth(f, np, c0, phi * Q0);
    CHECK_CLOSE(rw[r].delta, dw, 1e-8);
    CHECK_CLOSE(rw[r].Q, Q0, 1e-10);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- 2c: force control with half-space backing: a growing contact set. The displacements at t
 * are the elastic ones (E_inf*, non-adhesive LCP) at the load Phi(t) Q0 (the elastic forces are
 * then Phi * dP, not P: P is their relaxation convolution, checked on the held step above); the
 * elastic depth for a load is found by bisection on delta0 over dense LCP solves (Q^e(delta0) is
 * continuous and increasing). delta0(t) to 1e-8 and the contact count exactly. -------------- */
static double lcp_force(setae_toeplitz *plan, size_t n, const double *f, double d, double *P) {
  double *h = xmalloc(n * sizeof *h);
  memset(h, 0, n * sizeof *h);
  for (size_t j = 0; j < n; j++) h[j] = d - f[j];
  setae_contact_stats cs;
  int st = setae_contact_solve_dense(plan, n, 1 / E, h, NULL, P, &cs);
  free(h);
  if (st != SETAE_OK) return NAN;
  double q = 0;
  for (size_t j = 0; j < n; j++) q += P[j];
  return q;
}

static void check_force_creep_halfspace(void) {
  const double Q0 = 12, R = 190, rad = 30;
  double tt[2] = {0, 12}, vv[2] = {Q0, Q0};
  setae_protocol *p = NULL;
  setae_protocol_create_table(SETAE_CONTROL_FORCE, 2, tt, vv, &p);
  setae_scene *sc = make_scene(SETAE_BACKING_HALFSPACE, NAN, rad, R, p, SETAE_ADHESION_NONE, 0);
  CHECK(sc != NULL);
  if (!sc) return;
  double times[7] = {0, 1, 2, 4, 6, 9, 12};
  setae_discrete *d = run(sc, 1e-11, 7, times, 1);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  const setae_lattice_sites *Ls = setae_discrete_sites(d);
  size_t n = setae_lattice_n(Ls);
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  setae_toeplitz *plan = dense_plan(Ls, SETAE_BACKING_HALFSPACE, NAN);
  CHECK(plan != NULL);
  if (!plan) {
    setae_discrete_free(&d);
    setae_scene_free(&sc);
    return;
  }
  double *f = xmalloc(n * sizeof *f), *Pe = xmalloc(n * sizeof *Pe);
  for (size_t j = 0; j < n; j++) f[j] = (x[j] * x[j] + y[j] * y[j]) / (2 * R);
  const setae_discrete_row *rw = setae_discrete_rows(d);
  const setae_pillar_row *pr = setae_discrete_pillar_rows(d);
  size_t nr = setae_discrete_nrows(d);
  CHECK(nr == 7 && setae_discrete_npillar_rows(d) == 7 * n);
  size_t n0 = 0, n1 = 0;
  for (size_t r = 0; r < nr && r < 7; r++) {
    double phi = 1 - (1 - RHO) * exp(-rw[r].t * RHO / TAU), Qe = phi * Q0;
    double lo = 0, hi = 1;
    while (lcp_force(plan, n, f, hi, Pe) < Qe) hi *= 2;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
      double mid = 0.5 * (lo + hi);
      if (lcp_force(plan, n, f, mid, Pe) < Qe) lo = mid;
      else hi = mid;
    }
    lcp_force(plan, n, f, 0.5 * (lo + hi), Pe);
    size_t ne = 0, na = 0;
    for (size_t j = 0; j < n; j++) {
      ne += Pe[j] > 1e-12;
      na += pr[r * n + j].state == SETAE_PILLAR_ATTACHED && (Pe[j] > 1e-12);
    }
    CHECK_CLOSE(rw[r].delta, 0.5 * (lo + hi), 1e-8);
    CHECK(rw[r].n_attached == ne);
    CHECK(na == ne); /* the same pillars */
    CHECK_CLOSE(rw[r].Q, Q0, 1e-10);
    if (r == 0) n0 = ne;
    n1 = ne;
  }
  CHECK(n1 > n0); /* the contact grew by creep */
  printf("force creep, half-space: contact %zu -> %zu pillars, delta0 and the set as the elastic "
         "path\n",
         n0, n1);
  free(f);
  free(Pe);
  setae_toeplitz_free(&plan);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- 6: load - unload - reload, no penetration, no force of the wrong sign ---------------- */
static void check_cycles(void) {
  const double Pc = 0.3;
  double tt[7] = {0, 5, 8, 10, 14, 20, 24}, vv[7] = {0, 1, 0.2, 0.2, 1.2, -1, 0.5};
  setae_protocol *p = NULL;
  setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 7, tt, vv, &p);
  setae_scene *sc = make_scene(SETAE_BACKING_HALFSPACE, NAN, 30, 190, p, SETAE_ADHESION_PC, Pc);
  CHECK(sc != NULL);
  if (!sc) return;
  double times[97];
  for (int k = 0; k < 97; k++) times[k] = 0.25 * k;
  setae_discrete *d = run(sc, 1e-8, 97, times, 1);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
  size_t npr = setae_discrete_npillar_rows(d);
  const setae_pillar_row *pr = setae_discrete_pillar_rows(d);
  setae_protocol *pp = NULL;
  setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 7, tt, vv, &pp);
  size_t bad_pen = 0, bad_sign = 0, n_att_rows = 0, n_free_rows = 0;
  double tol = 1e-7;
  for (size_t k = 0; k < npr; k++) {
    double d0 = pr[k].t > 0 ? setae_protocol_value(pp, pr[k].t) : 0;
    double surf = d0 - (pr[k].x * pr[k].x + pr[k].y * pr[k].y) / (2 * 190.0);
    if (pr[k].state == SETAE_PILLAR_ATTACHED) {
      n_att_rows++;
      if (pr[k].P < -Pc * (1 + tol)) bad_sign++;
      if (fabs(pr[k].delta - surf) > tol) bad_pen++;
    } else {
      n_free_rows++;
      if (pr[k].P != 0) bad_sign++;
      if (surf > pr[k].delta + tol) bad_pen++;
    }
  }
  CHECK(bad_pen == 0);
  CHECK(bad_sign == 0);
  CHECK(n_att_rows > 0 && n_free_rows > 0);
  CHECK(Sm && Sm->touch_events > 0 && Sm->detach_events > 0);
  printf("cycles: %zu pillar rows (%zu attached), %zu touch and %zu detachment events\n", npr,
         n_att_rows, Sm ? Sm->touch_events : 0, Sm ? Sm->detach_events : 0);
  setae_protocol_free(&pp);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- force control to tension: the pull-off jump is reported, and Q is followed until then -- */
static void check_force_jump(void) {
  const double Pc = 0.3;
  double tt[3] = {0, 5, 25}, vv[3] = {20, 20, -40};
  setae_protocol *p = NULL;
  setae_protocol_create_table(SETAE_CONTROL_FORCE, 3, tt, vv, &p);
  setae_protocol *pp = setae_protocol_clone(p);
  setae_scene *sc = make_scene(SETAE_BACKING_HALFSPACE, NAN, 30, 190, p, SETAE_ADHESION_PC, Pc);
  CHECK(sc != NULL && pp != NULL);
  if (!sc || !pp) return;
  double times[101];
  for (int k = 0; k < 101; k++) times[k] = 0.25 * k;
  setae_discrete *d = run(sc, 1e-9, 101, times, 0);
  CHECK(d != NULL);
  if (d) {
    const setae_discrete_summary *Sm = setae_discrete_get_summary(d);
    CHECK(Sm->force_jump == 1 && Sm->detached == 1);
    CHECK(isfinite(Sm->t_jump) && Sm->t_jump > 5 && Sm->t_jump < 25);
    CHECK(Sm->t_end == Sm->t_jump);
    CHECK_CLOSE(Sm->Q_jump, setae_protocol_value(pp, Sm->t_jump), 1e-12);
    /* until the jump the force is the table's; the tensile force carried just before it is at
     * most n_contact_max P_c */
    size_t nr = setae_discrete_nrows(d), nq = 0;
    const setae_discrete_row *rw = setae_discrete_rows(d);
    for (size_t r = 0; r < nr; r++) {
      if (rw[r].t <= 0 || rw[r].t >= Sm->t_jump) continue;
      CHECK_CLOSE(rw[r].Q, setae_protocol_value(pp, rw[r].t), 1e-9);
      nq++;
    }
    CHECK(nq > 20);
    CHECK(-Sm->Q_jump <= (double)Sm->n_contact_max * Pc * (1 + 1e-9));
    printf("force jump: t_jump = %.12g, Q_jump = %.12g, %zu detach events, largest avalanche %zu\n",
           Sm->t_jump, Sm->Q_jump, Sm->detach_events, Sm->largest_avalanche);
  }
  setae_protocol_free(&pp);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- the automatic patch covers the contact: the same run on a patch 1.4 times as large gives the
 * same events (the pillars beyond carry nothing), under displacement and force control -------- */
static void check_auto_patch(setae_control control, double v) {
  setae_protocol *p1 = NULL, *p2 = NULL;
  setae_protocol_create_step_hold_retract(control, v, 10, 0.1, &p1);
  setae_protocol_create_step_hold_retract(control, v, 10, 0.1, &p2);
  setae_scene *sa = make_scene(SETAE_BACKING_HALFSPACE, NAN, NAN, 190, p1, SETAE_ADHESION_PC, 0.3);
  CHECK(sa != NULL);
  if (!sa) {
    setae_protocol_free(&p2);
    return;
  }
  setae_discrete *da = run(sa, 1e-10, 0, NULL, 0);
  CHECK(da != NULL);
  const setae_discrete_summary *Sa = da ? setae_discrete_get_summary(da) : NULL;
  if (Sa) {
    CHECK(Sa->radius_auto == 1 && !Sa->patch_limited);
    CHECK(Sa->r_touch_max <= Sa->radius - 2 * S);
    setae_scene *sb = make_scene(SETAE_BACKING_HALFSPACE, NAN, 1.4 * Sa->radius, 190, p2,
                                 SETAE_ADHESION_PC, 0.3);
    p2 = NULL;
    setae_discrete *db = sb ? run(sb, 1e-10, 0, NULL, 0) : NULL;
    const setae_discrete_summary *Sb = db ? setae_discrete_get_summary(db) : NULL;
    CHECK(Sb != NULL);
    if (Sb) {
      printf("automatic patch (%s control): radius %.6g (%zu pillars) against %.6g (%zu): Q_off "
             "%.12g / %.12g\n",
             control == SETAE_CONTROL_FORCE ? "force" : "displacement", Sa->radius, Sa->n_pillars,
             Sb->radius, Sb->n_pillars, Sa->Q_pulloff, Sb->Q_pulloff);
      CHECK((double)Sb->n_pillars > 1.8 * (double)Sa->n_pillars);
      /* the far pillars change the half-space sums only through their zero forces: equal to the
       * integration error */
      CHECK_CLOSE(Sa->t_inc, Sb->t_inc, 1e-8);
      CHECK_CLOSE(Sa->t_end, Sb->t_end, 1e-8);
      CHECK_CLOSE(Sa->Q_pulloff, Sb->Q_pulloff, 1e-8);
      CHECK(Sa->n_contact_max == Sb->n_contact_max);
    }
    setae_discrete_free(&db);
    setae_scene_free(&sb);
  }
  setae_protocol_free(&p2);
  setae_discrete_free(&da);
  setae_scene_free(&sa);
}

/* ---- patches that cannot be run are refused at create, with the pillar count -------------- */
static void check_refusals(void) {
  char msg[400];
  setae_protocol *p = NULL;
  setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 1, 10, 0.1, &p);
  setae_scene *sc = make_scene(SETAE_BACKING_HALFSPACE, NAN, 1e6, 190, p, SETAE_ADHESION_PC, 0.3);
  CHECK(sc != NULL);
  setae_discrete *d = NULL;
  msg[0] = 0;
  if (sc) {
    CHECK(setae_discrete_create(sc, &d, msg, sizeof msg) == SETAE_ERR_INVALID && d == NULL);
    CHECK(strstr(msg, "would need about 1.96e+11 pillars") != NULL);
    printf("refused: %s\n", msg);
  }
  setae_scene_free(&sc);
  /* under the site cap but over the memory of any machine this runs on (a 20-term material,
   * Schapery: about 2.3 kB a pillar, 45 GB) */
  double g[20], tau[20];
  for (int k = 0; k < 20; k++) {
    g[k] = 0.1;
    tau[k] = pow(10.0, k - 10);
  }
  setae_material *m = NULL;
  setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, 1, 10, 0.1, &p);
  sc = make_scene(SETAE_BACKING_HALFSPACE, NAN, 4 * sqrt(1.9e7 / PI), 190, p,
                  SETAE_ADHESION_SCHAPERY, 0.3);
  CHECK(sc && setae_material_create_prony(20, g, tau, &m) == SETAE_OK &&
        setae_scene_set_material(sc, m) == SETAE_OK);
  if (sc) {
    msg[0] = 0;
    int st = setae_discrete_create(sc, &d, msg, sizeof msg);
    if (st == SETAE_OK) {
      printf("note: this machine has the memory for 1.9e7 pillars of 20 terms; not run\n");
      setae_discrete_free(&d);
    } else {
      CHECK(st == SETAE_ERR_INVALID && d == NULL);
      CHECK(strstr(msg, "pillars") != NULL && strstr(msg, "GB") != NULL);
      printf("refused: %s\n", msg);
    }
  }
  setae_material_free(&m);
  setae_scene_free(&sc);
}

int main(void) {
  check_refusals();
  check_auto_patch(SETAE_CONTROL_DISPLACEMENT, 1.0);
  check_auto_patch(SETAE_CONTROL_FORCE, 8.0);
  check_force_jump();
  check_none_slp();
  check_step_correspondence(SETAE_BACKING_HALFSPACE, NAN);
  check_step_correspondence(SETAE_BACKING_LAYER, 10.0);
  check_force_creep();
  check_force_creep_halfspace();
  check_cycles();
  CHECK_DONE();
}
