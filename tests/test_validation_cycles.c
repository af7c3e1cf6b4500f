/* test_validation_cycles.c: cyclic protocols on the discrete engine and the cyclic steady state
 * (issue 22), against closed forms and an independent method.
 *
 *  1. Independent pillars (backing = none), a standard solid, law slp, retraction to full
 *     detachment: every pillar under the flat punch obeys rho P + h u = k delta0(t) while
 *     attached (k = E_inf* / c0), so u' = (k delta0 - u)/(rho theta) (h + rho = 1), and it leaves
 *     at delta0 = -dl_max; the rest multiplies u by e^{-t_rest/theta}. One cycle is an affine map
 *     of u in closed form: each cycle's Q_m, Q_pulloff and t_pulloff, and the steady state
 *     u* = b/(1 - a), to 1e-10.
 *  2. Full relaxation (t_rest = 200 theta) on a half-space backing, law pc: every cycle equals the
 *     first to 1e-10, and the steady state is the virgin state, found in one cycle.
 *  3. Plain cycling and Newton-Krylov converge to the fixed point Anderson finds.
 *  4. Retraction to delta_min (re-attachment on each approach, law pc, half-space): the chained
 *     reduced runs against IDA on the whole cycle train given as one table.
 *  5. The one-line refusals: IDA on a cyclic scene, --steady-state's library call on a table. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "discrete/engine_impl.h"
#include "io/scene_load.h"
#include "scene/scene_impl.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

static setae_scene *load(const char *text) {
  setae_scene *s = NULL;
  char err[1024];
  if (setae_scene_load_mem("t.ini", text, strlen(text), &s, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "scene: %s\n", err);
    return NULL;
  }
  return s;
}

static setae_discrete *run(const setae_scene *s, setae_discrete_method m) {
  setae_discrete *d = NULL;
  char msg[512];
  if (setae_discrete_create(s, &d, msg, sizeof msg) != SETAE_OK) {
    fprintf(stderr, "create: %s\n", msg);
    return NULL;
  }
  setae_discrete_set_method(d, m);
  int st = setae_discrete_run(d);
  if (st != SETAE_OK) {
    fprintf(stderr, "run: %s: %s\n", setae_strerror(st), setae_discrete_message(d));
    setae_discrete_free(&d);
  }
  return d;
}

/* u after a piece delta0 = a + b s of length T from u0: u' = lam (k delta0 - u) */
static double piece(double u0, double k, double lam, double a, double b, double T) {
  return k * (a + b * T - b / lam) + (u0 - k * (a - b / lam)) * exp(-lam * T);
}

static const char *indep =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
    "lattice = square\nbacking = none\nradius = 9\n"
    "[punch]\nshape = flat\nradius_p = 9\n"
    "[protocol]\ntype = cyclic\ncycles = 6\ndelta_max = 1\nV = 1.5\nt_hold = 0.7\nt_rest = 0.4\n"
    "[adhesion]\nlaw = slp\ndl_max = 2\n"
    "[output]\nn = 2\n[solver]\nrtol = 1e-10\n";

static void independent(void) {
  setae_scene *s = load(indep);
  CHECK(s != NULL);
  if (!s) return;
  setae_discrete *d = run(s, SETAE_DISCRETE_AUTO);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&s);
    return;
  }
  /* the model's constants (inputs of the closed form) */
  const setae_material *mat = setae_scene_material(s);
  CHECK(setae_material_nterms(mat) == 1);
  double h = setae_material_h(mat)[0], th = setae_material_theta(mat)[0];
  double rho = setae_material_rho(mat);
  CHECK_CLOSE(h + rho, 1, 1e-14);
  double k = d->pb.E / d->pb.c0, lam = 1 / (rho * th);
  size_t nc = 0;
  const setae_discrete_cycle *c = setae_discrete_cycles(d, &nc);
  const setae_discrete_summary *S = setae_discrete_get_summary(d);
  CHECK(nc == 6 && c != NULL);
  double N = (double)S->n_contact_max, V = 1.5, dm = 1, L = 2, thold = 0.7, trest = 0.4;
  double ta = dm / V, tr = (dm + L) / V;
  double u = 0, T = 0;
  for (size_t q = 0; q < nc && c; q++) {
    double u1 = piece(u, k, lam, 0, V, ta);
    double u2 = piece(u1, k, lam, dm, 0, thold);
    double u3 = piece(u2, k, lam, dm, -V, tr);
    double Qm = N * (k * dm - h * u2) / rho, Qoff = N * (-k * L - h * u3) / rho;
    /* P falls throughout the retraction (z = u - k delta0 < k V/(h lam)), so the pull-off is at
     * the detachment */
    CHECK(u2 - k * dm < k * V / (h * lam));
    CHECK_CLOSE(c[q].Q_m, Qm, 1e-10);
    CHECK_CLOSE(c[q].Q_pulloff, Qoff, 1e-10);
    CHECK_CLOSE(c[q].t_pulloff, ta + thold + tr, 1e-12);
    CHECK_CLOSE(c[q].t_start, T, 1e-12);
    CHECK(c[q].detach_events == 1 && c[q].largest_avalanche == (size_t)N && c[q].detached);
    T += ta + thold + tr + trest;
    u = u3 * exp(-trest / th);
    CHECK(u < 0); /* the tips stand proud after each cycle: contact at 0+ */
  }
  /* the steady state: u* = a u* + b with a = e^{-lam (ta + th + tr) - t_rest/theta}, b = Pi(0) */
  double b = piece(piece(piece(0, k, lam, 0, V, ta), k, lam, dm, 0, thold), k, lam, dm, -V, tr) *
             exp(-trest / th);
  double a = exp(-lam * (ta + thold + tr) - trest / th), us = b / (1 - a);
  setae_steady_opts o;
  setae_steady_opts_default(&o);
  setae_steady_result r;
  CHECK(setae_discrete_steady_state(d, &o, &r) == SETAE_OK);
  CHECK(r.converged && (!strcmp(r.status, "KIN_SUCCESS") || !strcmp(r.status, "REPEATS")));
  CHECK(r.residual <= o.tol);
  CHECK(r.n == d->pb.n && r.x != NULL);
  for (size_t j = 0; j < r.n && r.x; j++)
    if (isfinite(d->pb.f[j])) CHECK_CLOSE(r.x[j], us, 1e-10);
  double u2s = piece(piece(us, k, lam, 0, V, ta), k, lam, dm, 0, thold);
  double u3s = piece(u2s, k, lam, dm, -V, tr);
  CHECK_CLOSE(r.cycle.Q_m, N * (k * dm - h * u2s) / rho, 1e-10);
  CHECK_CLOSE(r.cycle.Q_pulloff, N * (-k * L - h * u3s) / rho, 1e-10);
  printf("independent pillars: u* = %.15g, Anderson %ld cycles, residual %.3g\n", us, r.cycles,
         r.residual);
  /* plain cycling and Newton-Krylov reach the same state */
  double xa = r.x ? r.x[0] : NAN;
  long na = r.cycles;
  o.method = SETAE_STEADY_PLAIN;
  CHECK(setae_discrete_steady_state(d, &o, &r) == SETAE_OK);
  CHECK(r.converged);
  if (r.x) CHECK_CLOSE(r.x[0], xa, 1e-10);
  printf("  plain cycling: %ld cycles, residual %.3g\n", r.cycles, r.residual);
  CHECK(r.cycles >= na);
  o.method = SETAE_STEADY_NEWTON;
  CHECK(setae_discrete_steady_state(d, &o, &r) == SETAE_OK);
  CHECK(r.converged);
  if (r.x) CHECK_CLOSE(r.x[0], xa, 1e-10);
  printf("  Newton-Krylov: %ld cycles, residual %.3g (%s)\n", r.cycles, r.residual, r.status);
  /* too few cycles allowed: KINSOL's flag, not converged, no state */
  o.method = SETAE_STEADY_ANDERSON;
  o.max_cycles = 1;
  CHECK(setae_discrete_steady_state(d, &o, &r) == SETAE_OK);
  CHECK(!r.converged && r.x == NULL);
  printf("  max_cycles 1: %s, residual %.3g\n", r.status, r.residual);
  CHECK(!strncmp(r.status, "KIN_", 4));
  setae_discrete_free(&d);
  setae_scene_free(&s);
}

static const char *relax =
    "[material]\nmodel = standard-solid\nrho = 0.3\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 3\n"
    "lattice = hexagonal\nbacking = halfspace\nradius = 8\n"
    "[punch]\nshape = sphere\nR = 40\n"
    "[protocol]\ntype = cyclic\ncycles = 3\ndelta_max = 0.6\nV = 0.5\nt_hold = 1\n"
    "t_rest = 700\n"
    "[adhesion]\nlaw = pc\nP_c = 0.05\n[output]\nn = 2\n";

static void full_relaxation(void) {
  setae_scene *s = load(relax);
  CHECK(s != NULL);
  if (!s) return;
  setae_discrete *d = run(s, SETAE_DISCRETE_AUTO);
  CHECK(d != NULL);
  if (d) {
    /* t_rest = 700 >= 200 theta: e^{-t_rest/theta} below 1e-60 */
    CHECK(700 / setae_material_theta(setae_scene_material(s))[0] >= 200);
    size_t nc = 0;
    const setae_discrete_cycle *c = setae_discrete_cycles(d, &nc);
    CHECK(nc == 3);
    for (size_t q = 1; q < nc && c; q++) {
      CHECK_CLOSE(c[q].Q_m, c[0].Q_m, 1e-10);
      CHECK_CLOSE(c[q].Q_pulloff, c[0].Q_pulloff, 1e-10);
      CHECK_CLOSE(c[q].t_pulloff, c[0].t_pulloff, 1e-10);
      CHECK(c[q].detach_events == c[0].detach_events);
      CHECK(c[q].largest_avalanche == c[0].largest_avalanche);
    }
    if (c) printf("full relaxation: Q_m %.12g, Q_pulloff %.12g, %zu detachment events\n",
                  c[0].Q_m, c[0].Q_pulloff, c[0].detach_events);
    CHECK(c && c[0].detach_events > 1); /* a peeling: several events a cycle */
    setae_steady_opts o;
    setae_steady_opts_default(&o);
    setae_steady_result r;
    CHECK(setae_discrete_steady_state(d, &o, &r) == SETAE_OK);
    CHECK(r.converged && r.cycles == 1);
    double xm = 0;
    for (size_t j = 0; j < r.n && r.x; j++) xm = fmax(xm, fabs(r.x[j]));
    CHECK(xm <= 1e-10 * d->pb.P_s);
    if (c) CHECK_CLOSE(r.cycle.Q_pulloff, c[0].Q_pulloff, 1e-10);
    printf("  steady state: %ld cycle(s), max |u*| = %.3g\n", r.cycles, xm);
    setae_discrete_free(&d);
  }
  setae_scene_free(&s);
}

/* The cycle train with delta_min against IDA on the same train as one table. */
static const char *dmin_head =
    "[material]\nmodel = standard-solid\nrho = 0.4\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 3\n"
    "lattice = square\nbacking = halfspace\nradius = 7\n"
    "[punch]\nshape = sphere\nR = 30\n"
    "[adhesion]\nlaw = pc\nP_c = 0.04\n"
    "[output]\nn = 2\n[solver]\nrtol = 1e-10\n";

static void against_ida(void) {
  char text[4096];
  snprintf(text, sizeof text,
           "%s[protocol]\ntype = cyclic\ncycles = 3\ndelta_max = 0.5\ndelta_min = 0.05\nV = 0.4\n"
           "t_hold = 0.8\nt_rest = 0.6\n",
           dmin_head);
  setae_scene *s = load(text);
  CHECK(s != NULL);
  if (!s) return;
  /* the same train as one table */
  double ta = 0.45 / 0.4, th = 0.8, tr = 0.45 / 0.4, tz = 0.6, Tc = ta + th + tr + tz;
  double tt[1 + 3 * 4], vv[1 + 3 * 4];
  size_t nk = 0;
  tt[nk] = 0;
  vv[nk++] = 0.05;
  for (int q = 0; q < 3; q++) {
    double T = q * Tc;
    tt[nk] = T + ta;
    vv[nk++] = 0.5;
    tt[nk] = T + ta + th;
    vv[nk++] = 0.5;
    tt[nk] = T + ta + th + tr;
    vv[nk++] = 0.05;
    tt[nk] = T + Tc;
    vv[nk++] = 0.05;
  }
  /* output times: mid-approach, end of hold, mid-retraction, mid-rest of every cycle */
  double to[12];
  for (int q = 0; q < 3; q++) {
    to[4 * q] = q * Tc + 0.5 * ta;
    to[4 * q + 1] = q * Tc + ta + th;
    to[4 * q + 2] = q * Tc + ta + th + 0.5 * tr;
    to[4 * q + 3] = q * Tc + ta + th + tr + 0.5 * tz;
  }
  setae_scene *st = setae_scene_clone(s);
  setae_protocol *p = NULL;
  CHECK(setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, nk, tt, vv, &p) == SETAE_OK);
  CHECK(setae_scene_set_protocol(st, p) == SETAE_OK);
  setae_protocol_free(&p);
  setae_discrete *dr = NULL, *di = NULL;
  CHECK(setae_discrete_create(s, &dr, NULL, 0) == SETAE_OK);
  CHECK(setae_discrete_create(st, &di, NULL, 0) == SETAE_OK);
  if (dr && di) {
    setae_discrete_set_output_times(dr, 12, to);
    setae_discrete_set_output_times(di, 12, to);
    setae_discrete_set_event_rows(dr, 0);
    setae_discrete_set_event_rows(di, 0);
    setae_discrete_set_method(di, SETAE_DISCRETE_IDA);
    int a = setae_discrete_run(dr), b = setae_discrete_run(di);
    if (a) fprintf(stderr, "reduced: %s\n", setae_discrete_message(dr));
    if (b) fprintf(stderr, "ida: %s\n", setae_discrete_message(di));
    CHECK(a == SETAE_OK && b == SETAE_OK);
    if (a == SETAE_OK && b == SETAE_OK) {
      size_t n1 = setae_discrete_nrows(dr), n2 = setae_discrete_nrows(di);
      CHECK(n1 == 12 && n2 == 12);
      const setae_discrete_row *r1 = setae_discrete_rows(dr), *r2 = setae_discrete_rows(di);
      double Qs = 0, err = 0;
      for (size_t q = 0; q < 12 && q < n1 && q < n2; q++) Qs = fmax(Qs, fabs(r2[q].Q));
      for (size_t q = 0; q < 12 && q < n1 && q < n2; q++) {
        CHECK_CLOSE(r1[q].t, r2[q].t, 1e-14);
        CHECK(r1[q].n_attached == r2[q].n_attached);
        err = fmax(err, fabs(r1[q].Q - r2[q].Q) / Qs);
      }
      CHECK(err <= 1e-7);
      size_t nc = 0;
      const setae_discrete_cycle *c = setae_discrete_cycles(dr, &nc);
      CHECK(nc == 3);
      for (size_t q = 0; q < nc && c && q < n2; q++)
        CHECK(fabs(c[q].Q_m - r2[4 * q + 1].Q) <= 1e-7 * Qs);
      /* the train re-attaches: each cycle detaches pillars and touches them again */
      const setae_discrete_summary *S = setae_discrete_get_summary(dr);
      CHECK(S->detach_events >= 3 && S->touch_events > 0);
      printf("delta_min train: reduced vs IDA, largest |dQ|/max|Q| = %.3g over 12 times, "
             "%zu touch and %zu detachment events\n",
             err, S->touch_events, S->detach_events);
    }
  }
  /* IDA refuses the cyclic scene itself, with one line */
  setae_discrete *dx = NULL;
  CHECK(setae_discrete_create(s, &dx, NULL, 0) == SETAE_OK);
  if (dx) {
    setae_discrete_set_method(dx, SETAE_DISCRETE_IDA);
    CHECK(setae_discrete_run(dx) == SETAE_ERR_UNSUPPORTED);
    CHECK(strstr(setae_discrete_message(dx), "reduced engine") != NULL);
    setae_discrete_free(&dx);
  }
  /* the steady state of a table is refused */
  if (di) {
    setae_steady_result r;
    CHECK(setae_discrete_steady_state(di, NULL, &r) == SETAE_ERR_INVALID);
    CHECK(strstr(setae_discrete_message(di), "cyclic") != NULL);
  }
  setae_discrete_free(&dr);
  setae_discrete_free(&di);
  setae_scene_free(&st);
  setae_scene_free(&s);
}

/* A train whose attached-set sequence changes from cycle to cycle (delta_min = 0.17: the first
 * two cycles end with a pillar still attached, the later ones do not, and the detachment events
 * a cycle go 2, 3, 3, ...): Pi is not smooth across that change. Anderson must still converge
 * to the state plain cycling reaches, which the train's last cycle shows. */
static void nonsmooth(void) {
  char text[4096];
  snprintf(text, sizeof text,
           "%s[protocol]\ntype = cyclic\ncycles = 14\ndelta_max = 0.5\ndelta_min = 0.17\n"
           "V = 0.4\nt_hold = 0.8\nt_rest = 0.6\n",
           dmin_head);
  setae_scene *s = load(text);
  CHECK(s != NULL);
  if (!s) return;
  setae_discrete *d = run(s, SETAE_DISCRETE_AUTO);
  CHECK(d != NULL);
  if (d) {
    size_t nc = 0;
    const setae_discrete_cycle *c = setae_discrete_cycles(d, &nc);
    CHECK(nc == 14);
    if (c && nc == 14) {
      CHECK(!c[0].detached && c[13].detached);
      CHECK(c[0].detach_events != c[13].detach_events);
    }
    setae_steady_opts o;
    setae_steady_opts_default(&o);
    setae_steady_result ra, rp;
    CHECK(setae_discrete_steady_state(d, &o, &ra) == SETAE_OK);
    double qa = ra.cycle.Q_pulloff;
    CHECK(ra.converged);
    o.method = SETAE_STEADY_PLAIN;
    CHECK(setae_discrete_steady_state(d, &o, &rp) == SETAE_OK);
    CHECK(rp.converged);
    CHECK_CLOSE(rp.cycle.Q_pulloff, qa, 1e-10);
    if (c && nc == 14) CHECK_CLOSE(c[13].Q_pulloff, qa, 1e-9);
    CHECK(ra.cycle.detached && ra.cycle.detach_events == 3);
    printf("changing attached sets: Anderson %ld cycles, plain %ld, steady Q_pulloff %.12g\n",
           ra.cycles, rp.cycles, qa);
    setae_discrete_free(&d);
  }
  setae_scene_free(&s);
}

int main(void) {
  independent();
  full_relaxation();
  against_ida();
  nonsmooth();
  CHECK_DONE();
}
