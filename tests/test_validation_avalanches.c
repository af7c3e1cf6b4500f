/* The detachment events as data (issue 20, setae_discrete_avalanches), on every integrator:
 *  1. bookkeeping, a sphere on an elastic half-space (hexagonal lattice, law pc, step-hold-
 *     retract): the sizes sum to the pillars that were attached at the end of loading (all of
 *     them leave, none re-attaches on the retraction), there are detach_events rows, the largest
 *     is largest_avalanche, Q_before / Q_after are the history's two rows at the event's t; the
 *     pillars leave ring by ring from the outside (the tensile load concentrates at the edge):
 *     each row's r_min, r_max are lattice radii, the bands are disjoint and ordered outside-in,
 *     and each holds every attached pillar of its radii (whole rings), the last one the centre;
 *  2. independent identical pillars (backing none), law pc, an aligned flat punch over the whole
 *     patch: every pillar carries the same force, so all N leave in one row of size N, one
 *     cluster, r_min = 0 and r_max = the patch's largest radius;
 *  3. the peel front of a tilted flat punch (tilt_x only) on independent pillars, law pc,
 *     standard solid, delta0 = D - V t from 0+: pillar j (approach A_j = D - f_j at 0+, f_j =
 *     -tilt_x (x_j - x_p)) carries P_j(t) = (E/c0) (A_j Psi(t) - V Psi_int(t)), Psi(u) = 1 +
 *     (1 - rho)/rho e^{-u/tau}, Psi_int its integral, strictly decreasing, so it leaves at the
 *     one root of P_j(t) = -P_c; pillars of equal height leave together, so the front is the
 *     column x_f(t) = x_p + ((V Psi_int(t) - P_c c0/E)/Psi(t) - D)/tilt_x, one row per column.
 *     The rows' times against the closed form to 1e-8 (the reduced and IDA integrators) and
 *     the front x_f(t_row) against the column's x. */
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

static const char *METHOD_NAME[] = {"auto", "ida", "recurrence", "reduced"};

static setae_discrete *run_scene(setae_scene *sc, setae_discrete_method m, double rtol,
                                 size_t npt, const double *pt) {
  setae_discrete *d = NULL;
  char msg[400] = "";
  int st = setae_discrete_create(sc, &d, msg, sizeof msg);
  if (!st) {
    st = setae_discrete_set_method(d, m);
    if (!st && m != SETAE_DISCRETE_RECURRENCE) st = setae_discrete_set_rtol(d, rtol);
    if (!st && npt) st = setae_discrete_set_pillar_times(d, npt, pt);
    if (!st) st = setae_discrete_run(d);
    if (st) snprintf(msg, sizeof msg, "%s", setae_discrete_message(d));
  }
  if (st) {
    fprintf(stderr, "run (%s): %s (%s)\n", METHOD_NAME[m], setae_strerror(st), msg);
    setae_discrete_free(&d);
  }
  return d;
}

static setae_scene *load(const char *text) {
  setae_scene *s = NULL;
  char err[600] = "";
  if (setae_scene_load_mem("t.ini", text, strlen(text), &s, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "scene: %s\n", err);
    exit(2);
  }
  return s;
}

/* Q_before, Q_after of row k against the history's first and last rows at its t */
static void check_history(const setae_discrete *d, const setae_discrete_avalanche *a, double Ps) {
  const setae_discrete_row *r = setae_discrete_rows(d);
  size_t nr = setae_discrete_nrows(d), first = nr, last = nr;
  for (size_t k = 0; k < nr; k++)
    if (r[k].t == a->t) {
      if (first == nr) first = k;
      last = k;
    }
  CHECK(first < nr && last > first);
  if (!(first < nr && last > first)) return;
  CHECK(fabs(r[first].Q - a->Q_before) <= 1e-12 * Ps);
  CHECK(fabs(r[last].Q - a->Q_after) <= 1e-12 * Ps);
  if (!(fabs(r[first].Q - a->Q_before) <= 1e-12 * Ps && fabs(r[last].Q - a->Q_after) <= 1e-12 * Ps))
    fprintf(stderr, "  t = %.17g: Q_before %.17g / row %.17g, Q_after %.17g / row %.17g\n", a->t,
            a->Q_before, r[first].Q, a->Q_after, r[last].Q);
}

/* The connected groups of the pillars in [r0, r1] attached in p, by positions: two are
 * neighbours when their distance is the spacing s (an independent count from the engine's,
 * which links lattice index pairs). */
static size_t groups_by_distance(const setae_pillar_row *p, size_t n, double r0, double r1,
                                 double s) {
  size_t *id = xmalloc(n * sizeof *id), m = 0;
  for (size_t j = 0; j < n; j++) {
    double r = hypot(p[j].x, p[j].y);
    if (p[j].state == SETAE_PILLAR_ATTACHED && r >= r0 - 1e-9 && r <= r1 + 1e-9) id[m++] = j;
  }
  size_t *par = xmalloc((m ? m : 1) * sizeof *par), groups = m;
  for (size_t a = 0; a < m; a++) par[a] = a;
  for (size_t a = 0; a < m; a++)
    for (size_t b = a + 1; b < m; b++) {
      if (hypot(p[id[a]].x - p[id[b]].x, p[id[a]].y - p[id[b]].y) > 1.001 * s) continue;
      size_t ra = a, rb = b;
      while (par[ra] != ra) ra = par[ra];
      while (par[rb] != rb) rb = par[rb];
      if (ra != rb) {
        par[ra] = rb;
        groups--;
      }
    }
  free(id);
  free(par);
  return groups;
}

/* ---- 1. a sphere on a half-space --------------------------------------------------------------- */

static const char *HALFSPACE =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 2\nnu = 0.5\nb = 1\nl = 4\nspacing = 3\n"
    "lattice = hexagonal\nbacking = halfspace\nradius = 30\n"
    "[punch]\nshape = sphere\nR = 100\n"
    "[protocol]\ntype = step-hold-retract\ndelta_max = 1\nt_hold = 10\nV = 0.1\n"
    "[adhesion]\nlaw = pc\nP_c = 0.15\n[output]\nn = 51\n";

static void check_rings(setae_discrete_method m) {
  setae_scene *sc = load(HALFSPACE);
  const double tm = 10; /* the end of loading: every pillar in contact is attached */
  setae_discrete *d = run_scene(sc, m, 1e-9, 1, &tm);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  const setae_discrete_summary *S = setae_discrete_get_summary(d);
  size_t n = S->n_pillars, nav = 0;
  const setae_discrete_avalanche *a = setae_discrete_avalanches(d, &nav);
  const setae_pillar_row *p = setae_discrete_pillar_rows(d);
  CHECK(setae_discrete_npillar_rows(d) == n);
  size_t natt = 0, sum = 0, largest = 0;
  for (size_t j = 0; j < n; j++) natt += p[j].state == SETAE_PILLAR_ATTACHED;
  for (size_t k = 0; k < nav; k++) {
    sum += a[k].size;
    if (a[k].size > largest) largest = a[k].size;
    check_history(d, &a[k], 1.0);
  }
  CHECK(S->detached == 1);
  CHECK(natt > 30 && sum == natt);
  CHECK(nav == S->detach_events && largest == S->largest_avalanche);
  /* the rings: radii of the attached pillars (the punch centre at the origin) */
  size_t bands_ok = 1;
  for (size_t k = 0; k < nav; k++) {
    int hit_min = 0, hit_max = 0;
    size_t inside = 0;
    for (size_t j = 0; j < n; j++) {
      double r = hypot(p[j].x, p[j].y);
      hit_min |= fabs(r - a[k].r_min) <= 1e-12 * 30;
      hit_max |= fabs(r - a[k].r_max) <= 1e-12 * 30;
      inside += p[j].state == SETAE_PILLAR_ATTACHED && r >= a[k].r_min - 1e-9 &&
                r <= a[k].r_max + 1e-9;
    }
    int ordered = k == 0 || a[k].r_max < a[k - 1].r_min - 1e-9;
    size_t groups = groups_by_distance(p, n, a[k].r_min, a[k].r_max, 3.0);
    if (!(hit_min && hit_max && inside == a[k].size && ordered && a[k].clusters == groups)) {
      fprintf(stderr, "  row %zu: r %.17g..%.17g size %zu (%zu attached in the band), %zu "
                      "clusters (%zu by distance)\n", k, a[k].r_min, a[k].r_max, a[k].size,
              inside, a[k].clusters, groups);
      bands_ok = 0;
    }
  }
  CHECK(bands_ok);
  CHECK(nav > 3 && a[nav - 1].r_min == 0 && a[nav - 1].clusters == 1);
  printf("half-space sphere (%s): %zu pillars attached, %zu events, largest %zu, last band "
         "%.4g..%.4g\n", METHOD_NAME[m], natt, nav, largest, nav ? a[nav - 1].r_min : NAN,
         nav ? a[nav - 1].r_max : NAN);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- 2. an aligned flat punch on independent pillars --------------------------------------------- */

static const char *FLAT =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
    "lattice = square\nbacking = none\nradius = 20\n"
    "[punch]\nshape = flat\nradius_p = 100\n"
    "[protocol]\ntype = step-hold-retract\ndelta_max = 0.5\nt_hold = 1\nV = 0.1\n"
    "[adhesion]\nlaw = pc\nP_c = 0.1\n[output]\nn = 21\n";

static void check_flat(setae_discrete_method m) {
  setae_scene *sc = load(FLAT);
  setae_discrete *d = run_scene(sc, m, 1e-9, 0, NULL);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  const setae_discrete_summary *S = setae_discrete_get_summary(d);
  const setae_lattice_sites *L = setae_discrete_sites(d);
  size_t n = S->n_pillars, nav = 0;
  double rmax = 0;
  for (size_t j = 0; j < n; j++)
    rmax = fmax(rmax, hypot(setae_lattice_x(L)[j], setae_lattice_y(L)[j]));
  const setae_discrete_avalanche *a = setae_discrete_avalanches(d, &nav);
  CHECK(n == 81 && nav == 1);
  if (nav == 1) {
    CHECK(a[0].size == n && a[0].clusters == 1 && S->largest_avalanche == n);
    CHECK(a[0].r_min == 0 && fabs(a[0].r_max - rmax) <= 1e-12 * rmax);
    CHECK(a[0].Q_after == 0 && fabs(a[0].Q_before + (double)n * 0.1) <= 1e-7 * (double)n * 0.1);
    check_history(d, &a[0], 1.0);
    printf("flat punch (%s): one row, %zu of %zu pillars, Q %.10g -> %g at t = %.10g\n",
           METHOD_NAME[m], a[0].size, n, a[0].Q_before, a[0].Q_after, a[0].t);
  }
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

/* ---- 3. the peel front of a tilted flat punch ---------------------------------------------------- */

static const double RHO = 0.5, TAU = 1.0, E = 1.0, NU = 0.5, B = 1.0, LEN = 4.0, SP = 4.0;
static const double D0 = 0.5, V = 0.05, PC = 0.02, TX = 0.01, XP = 1.0, TEND = 40;

static double c0_of(void) { return 1 / (PI * B * B * (1 - NU * NU) / LEN) + 1 / (2 * B); }
static double psi(double u) { return 1 + (1 - RHO) / RHO * exp(-u / TAU); }
static double psi_int(double u) { return u + (1 - RHO) / RHO * TAU * (1 - exp(-u / TAU)); }
/* P_j(t) + P_c for the approach A at 0+ (strictly decreasing in t) */
static double g_of(double A, double t) { return E / c0_of() * (A * psi(t) - V * psi_int(t)) + PC; }

static double t_detach(double A) {
  double lo = 0, hi = 1;
  while (g_of(A, hi) > 0) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
    double mid = 0.5 * (lo + hi);
    if (g_of(A, mid) > 0) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

static double front(double t) {
  return XP + ((V * psi_int(t) - PC * c0_of() / E) / psi(t) - D0) / TX;
}

static void check_peel(setae_discrete_method m, double tol) {
  const long nx = 9, ny = 3;
  setae_scene *sc = NULL;
  setae_material *mat = NULL;
  setae_protocol *pr = NULL;
  double kt[] = {0, TEND}, kv[] = {D0, D0 - V * TEND};
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(RHO, TAU, &mat);
  if (!st) st = setae_scene_set_material(sc, mat);
  setae_discrete_array da = {{E, NU, B, LEN, SP, SETAE_LATTICE_SQUARE, NAN},
                             {SETAE_BACKING_NONE, NAN, NU}, NAN};
  setae_punch pu = {SETAE_PUNCH_FLAT, NAN, 100, NAN, NAN, XP, 0};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_rectangle(sc, nx, ny);
  if (!st) st = setae_scene_set_punch(sc, &pu);
  if (!st) st = setae_scene_set_punch_tilt(sc, TX, 0);
  if (!st) st = setae_protocol_create_table(SETAE_CONTROL_DISPLACEMENT, 2, kt, kv, &pr);
  if (!st) st = setae_scene_set_protocol(sc, pr);
  if (!st) st = setae_scene_set_adhesion_pc_force(sc, PC);
  if (!st) st = setae_scene_set_output(sc, 11, NAN);
  setae_material_free(&mat);
  setae_protocol_free(&pr);
  CHECK(st == SETAE_OK);
  setae_discrete *d = st ? NULL : run_scene(sc, m, 1e-11, 0, NULL);
  CHECK(d != NULL);
  if (!d) {
    setae_scene_free(&sc);
    return;
  }
  const setae_lattice_sites *L = setae_discrete_sites(d);
  size_t nav = 0;
  const setae_discrete_avalanche *a = setae_discrete_avalanches(d, &nav);
  CHECK(nav == (size_t)nx); /* one row per column: the distinct heights */
  double worst = 0, worst_x = 0;
  for (size_t k = 0; k < nav && k < (size_t)nx; k++) {
    /* the columns leave lowest approach first: x ascending (A = D + tilt_x (x - x_p)) */
    double x = (double)((long)k - (nx - 1) / 2) * SP, A = D0 + TX * (x - XP);
    double tk = t_detach(A);
    worst = fmax(worst, fabs(a[k].t - tk));
    worst_x = fmax(worst_x, fabs(front(a[k].t) - x));
    size_t in_col = 0;
    for (size_t j = 0; j < setae_lattice_n(L); j++) in_col += setae_lattice_x(L)[j] == x;
    CHECK(a[k].size == (size_t)ny && in_col == (size_t)ny && a[k].clusters == 1);
    check_history(d, &a[k], 1.0);
  }
  CHECK(worst <= tol);
  CHECK(worst_x <= 1e-6);
  printf("tilted flat punch (%s): %zu columns, detachment times within %.3g of the closed form "
         "(tolerance %.3g), front within %.3g\n", METHOD_NAME[m], nav, worst, tol, worst_x);
  setae_discrete_free(&d);
  setae_scene_free(&sc);
}

int main(void) {
  const setae_discrete_method all[] = {SETAE_DISCRETE_REDUCED, SETAE_DISCRETE_IDA,
                                       SETAE_DISCRETE_RECURRENCE};
  for (int k = 0; k < 3; k++) {
    check_rings(all[k]);
    check_flat(all[k]);
  }
  check_peel(SETAE_DISCRETE_REDUCED, 1e-8);
  check_peel(SETAE_DISCRETE_IDA, 1e-8);
  CHECK_DONE();
}
