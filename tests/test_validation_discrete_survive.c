/* Issue 18, "the discrete engine must survive ordinary physics": reproducers and their expected
 * values from the independent reference (setae/discrete_reference.h: forces eliminated, CVODE,
 * its own creep spectrum) or from a convergence study.
 *  1. a fast Prony term (tau = 1e-3 .. 1e-12 of the hold): the run succeeds, and as tau -> 0 it
 *     converges to the elastic solution with the RELAXED modulus E_inf* (a term much faster than
 *     the protocol has relaxed), the limit taken from the reference on an elastic material;
 *  2. retraction at V = 1e4 and 1e5 (a retraction 1e5 .. 1e6 times faster than the hold): the run
 *     succeeds and agrees with the reference;
 *  3. a 100-term series whose 99 fast terms are in equilibrium equals the 1-term solid that remains
 *     (the reference on that solid).
 * Before the fix each of these ended in IDA_ERR_FAIL (exit 3) at the first restart after the hold
 * or at the first detachments. */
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

static const double E = 1, NU = 0.5, B = 1, L = 4, S = 4, R = 120, RAD = 17;
static const double D00 = 1, TM = 10, PC = 0.3;

typedef struct {
  double Q_m, t_inc, t_end, Q_off;
  long steps;
} res;

static double rel(double a, double b) { return fabs(a - b) / (fabs(b) > 1 ? fabs(b) : 1); }

static setae_scene *scene_of(const setae_material *m, double V) {
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, TM, V, &p);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{E, NU, B, L, S, SETAE_LATTICE_SQUARE, NAN},
                             {SETAE_BACKING_HALFSPACE, NAN, NU}, RAD};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) st = setae_scene_set_adhesion_pc_force(sc, PC);
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_protocol_free(&p);
  CHECK(st == SETAE_OK);
  if (st) setae_scene_free(&sc);
  return sc;
}

/* The engine on material m; 0 on success. */
static int engine_rtol(const setae_material *m, double V, double rtol, res *r, const char *name) {
  setae_scene *sc = scene_of(m, V);
  if (!sc) return 1;
  setae_discrete *d = NULL;
  char msg[400];
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (!st) st = setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_DENSE);
  if (!st) st = setae_discrete_set_rtol(d, rtol);
  if (!st) st = setae_discrete_set_output_times(d, 0, NULL);
  if (!st) st = setae_discrete_run(d);
  if (st) fprintf(stderr, "%s: engine: %s\n", name, d ? setae_discrete_message(d) : msg);
  const setae_discrete_summary *Se = st ? NULL : setae_discrete_get_summary(d);
  if (Se) {
    *r = (res){Se->Q_m, Se->t_inc, Se->t_end, Se->Q_pulloff, Se->steps};
    printf("%-28s engine     Q_m %.12f t_inc %.12f t_end %.12f Q_off %.12f steps %ld\n", name,
           r->Q_m, r->t_inc, r->t_end, r->Q_off, r->steps);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  return st;
}

static int engine(const setae_material *m, double V, res *r, const char *name) {
  return engine_rtol(m, V, 1e-10, r, name);
}

/* The reference on material m (same sites, profile and compliance as the engine's patch). */
static int reference(const setae_material *m, double V, res *r, const char *name) {
  setae_scene *sc = scene_of(m, V);
  if (!sc) return 1;
  setae_discrete *d = NULL;
  char msg[400];
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  /* the patch is laid out by a run (the sites are then the engine's) */
  if (!st) st = setae_discrete_set_output_times(d, 0, NULL);
  if (!st) st = setae_discrete_run(d);
  if (st) fprintf(stderr, "%s: engine (for the sites): %s\n", name, d ? setae_discrete_message(d) : msg);
  CHECK(st == SETAE_OK);
  if (st) {
    setae_discrete_free(&d);
    setae_scene_free(&sc);
    return st;
  }
  const setae_lattice_sites *Ls = setae_discrete_sites(d);
  size_t n = setae_lattice_n(Ls);
  const double *x = setae_lattice_x(Ls), *y = setae_lattice_y(Ls);
  const long *ii = setae_lattice_i(Ls), *jj = setae_lattice_j(Ls);
  double c0 = 1 / (3.14159265358979323846 * B * B * (1 - NU * NU) / L) + 1 / (2 * B);
  double *C = xmalloc(n * n * sizeof *C), *f = xmalloc(n * sizeof *f);
  setae_backing_spec spec = {SETAE_BACKING_HALFSPACE, NAN, NU};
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
  setae_discrete_reference in = {n, x, y, f, c0, C, E, m, setae_scene_protocol(sc),
                                 SETAE_ADHESION_PC, PC, NAN, 1e-12, NAN, 0, NULL};
  setae_discrete_reference_summary Sr;
  st = setae_discrete_reference_run(&in, &Sr, NULL, NULL);
  CHECK(st == SETAE_OK);
  if (!st) {
    *r = (res){Sr.Q_m, Sr.t_inc, Sr.t_end, Sr.Q_pulloff, Sr.steps};
    printf("%-28s reference  Q_m %.12f t_inc %.12f t_end %.12f Q_off %.12f (N = %zu)\n", name,
           r->Q_m, r->t_inc, r->t_end, r->Q_off, n);
  }
  free(C);
  free(f);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  return st;
}

static double dist(const res *a, const res *b) {
  double e = rel(a->Q_m, b->Q_m);
  e = fmax(e, rel(a->t_inc, b->t_inc));
  e = fmax(e, rel(a->t_end, b->t_end));
  return fmax(e, rel(a->Q_off, b->Q_off));
}

/* 1: the standard solid rho = 1/2 with tau -> 0 against the elastic solution with E_inf* (the
 * reference on rho = 1 - 1e-13, tau = 1: the same to 1e-13). */
static void fast_term(void) {
  setae_material *el = NULL;
  CHECK(setae_material_create_standard_solid(1 - 1e-13, 1.0, &el) == SETAE_OK);
  res ref;
  if (reference(el, 0.1, &ref, "elastic E_inf (tau -> 0)")) goto out;
  static const double taus[] = {1e-2, 1e-3, 1e-4, 1e-6, 1e-9, 1e-12};
  double err[6];
  for (size_t k = 0; k < 6; k++) {
    setae_material *m = NULL;
    CHECK(setae_material_create_standard_solid(0.5, taus[k], &m) == SETAE_OK);
    char name[64];
    snprintf(name, sizeof name, "standard solid tau = %g", taus[k]);
    res r;
    int st = engine(m, 0.1, &r, name);
    CHECK(st == SETAE_OK);
    err[k] = st ? INFINITY : dist(&r, &ref);
    printf("  tau = %-6g  distance to the elastic limit %.3e\n", taus[k], err[k]);
    setae_material_free(&m);
  }
  /* first order in tau down to the tolerance's floor, then at the floor */
  CHECK(err[1] <= 0.2 * err[0]);
  CHECK(err[2] <= 0.2 * err[1]);
  CHECK(err[3] <= 1e-6);
  CHECK(err[4] <= 1e-7 && err[5] <= 1e-7);
out:
  setae_material_free(&el);
}

/* 2: fast retraction against the reference on the same material, at rtol 1e-8 (the clock noise
 * DBL_EPSILON t_hold V / delta_max is 2.2e-3 and 2.2e-2 of rtol); V = 1e6 (0.22 rtol) is refused
 * before any step, naming V. */
static void fast_retraction(void) {
  setae_material *m = NULL;
  CHECK(setae_material_create_standard_solid(0.25, 1.0, &m) == SETAE_OK);
  static const double Vs[] = {1e4, 1e5};
  for (size_t k = 0; k < 2; k++) {
    char name[64];
    snprintf(name, sizeof name, "retraction V = %g", Vs[k]);
    res r, ref;
    int st = engine_rtol(m, Vs[k], 1e-8, &r, name);
    CHECK(st == SETAE_OK);
    if (st || reference(m, Vs[k], &ref, name)) continue;
    /* event times on the absolute clock: t_hold = 10 plus a retraction of ~1e-4 */
    CHECK(fabs(r.t_inc - ref.t_inc) <= 1e-6 * (ref.t_inc - TM));
    CHECK(fabs(r.t_end - ref.t_end) <= 1e-6 * (ref.t_end - TM));
    CHECK(rel(r.Q_off, ref.Q_off) <= 1e-6);
    CHECK(rel(r.Q_m, ref.Q_m) <= 1e-6);
  }
  setae_scene *sc = scene_of(m, 1e6);
  setae_discrete *d = NULL;
  char msg[400];
  int st = sc ? setae_discrete_create(sc, &d, msg, sizeof msg) : 1;
  if (!st) st = setae_discrete_set_rtol(d, 1e-8);
  if (!st) st = setae_discrete_run(d);
  printf("retraction V = 1e6: %s\n", d ? setae_discrete_message(d) : "");
  CHECK(st == SETAE_ERR_UNSUPPORTED);
  CHECK(d && strstr(setae_discrete_message(d), "[protocol] V"));
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  setae_material_free(&m);
}

/* 3: 100 terms, 99 of them with tau = 1e-18 .. 1e-16 (weights summing to 3; below the clock's
 * resolution at t = 10, so they must be merged), one slow term g = 1,
 * tau = 1; their limit is the standard solid with g = 1 alone (rho = 1/2), from the reference. */
static void hundred_terms(void) {
  enum { NT = 100 };
  double g[NT], tau[NT];
  for (size_t k = 0; k + 1 < NT; k++) {
    g[k] = 3.0 / (NT - 1);
    tau[k] = 1e-18 * pow(100.0, (double)k / (NT - 2));
  }
  g[NT - 1] = 1;
  tau[NT - 1] = 1;
  setae_material *m = NULL, *one = NULL;
  CHECK(setae_material_create_prony(NT, g, tau, &m) == SETAE_OK);
  CHECK(setae_material_create_standard_solid(0.5, 1.0, &one) == SETAE_OK);
  res r, ref;
  int st = engine(m, 0.1, &r, "100 terms (99 fast)");
  CHECK(st == SETAE_OK);
  if (!st && !reference(one, 0.1, &ref, "the 1 slow term alone")) {
    printf("  distance %.3e\n", dist(&r, &ref));
    CHECK(dist(&r, &ref) <= 1e-6);
  }
  setae_material_free(&m);
  setae_material_free(&one);
}

int main(void) {
  fast_term();
  fast_retraction();
  hundred_terms();
  CHECK_DONE();
}
