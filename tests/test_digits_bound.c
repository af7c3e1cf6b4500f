/* test_digits_bound.c: no homogenized run prints a pull-off that has lost its digits (issue 18,
 * item 5). delta0 - a^2/(2R), the pressure and the force moments are differences of numbers of
 * the displacement scale D; beyond D/L = rtol/DBL_EPSILON (L the law's length or the retraction
 * lag; squared for Schapery) the run is refused with the bound, and inside it the pull-off
 * agrees with Section 2's exact solution to rtol. Before the fix winkler_slp at delta_max = 1e40
 * printed Q_pulloff = +1.57e79 with exit 0. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/exact.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

/* winkler_slp.ini (or its laws) with delta_max = d; control force: Q_max = d */
static setae_scene *scene(int law, double d, double t_hold, int force) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  st = st ? st : setae_material_create_standard_solid(0.1, 1.0, &m);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, 0.01);
  st = st ? st : setae_scene_set_sphere(sc, 5);
  st = st ? st
          : setae_protocol_create_step_hold_retract(
                force ? SETAE_CONTROL_FORCE : SETAE_CONTROL_DISPLACEMENT, d, t_hold, 0.02, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  if (!st) {
    if (law == SETAE_ADHESION_SLP) st = setae_scene_set_adhesion_slp(sc, 0.06666666667);
    else if (law == SETAE_ADHESION_PC) st = setae_scene_set_adhesion_pc(sc, 0.0005);
    else if (law == SETAE_ADHESION_SCHAPERY) st = setae_scene_set_adhesion_schapery(sc, 0.0005);
    else st = setae_scene_set_adhesion_none(sc);
  }
  CHECK(st == SETAE_OK);
  setae_material_free(&m);
  setae_protocol_free(&p);
  return sc;
}

/* runs; SETAE_OK and *Q the pull-off, or the status (message printed) */
static int run(setae_scene *sc, double rtol, double *Q, char *msg, size_t len) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  st = st ? st : setae_solver_set_summary_only(sv, 1);
  st = st ? st : setae_solver_run(sv);
  if (!st) *Q = setae_solver_summary(sv)->Q_pulloff;
  snprintf(msg, len, "%s", sv ? setae_solver_message(sv) : "");
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return st;
}

static void refused(const char *what, setae_scene *sc, double rtol) {
  char msg[600];
  double Q = NAN;
  int st = run(sc, rtol, &Q, msg, sizeof msg);
  printf("%-34s rtol %-6g -> %s: %s\n", what, rtol, setae_strerror(st), msg);
  CHECK(st == SETAE_ERR_UNSUPPORTED);
  CHECK(strstr(msg, "the bound") != NULL);
}

int main(void) {
  /* Section 2's exact pull-off at delta_max = 10 (a slow, smooth pull-off, the limit of every
   * larger delta_max: the load has relaxed long before it) */
  const double g = 9, tau = 1;
  setae_exact_winkler_slp ex = {1, &g, &tau, 0.01, 5, 10, 10, 0.02, 0.06666666667};
  setae_exact_winkler_slp_events ev;
  CHECK(setae_exact_winkler_slp_solve(&ex, &ev) == SETAE_OK);
  printf("exact Q_pulloff %.12g\n", ev.Q_pulloff);
  CHECK(ev.Q_pulloff < 0);
  char msg[600];
  /* inside the bound (D/L = 5.6e6 of L = lag 0.18 at rtol 1e-8: 4.5e7): digits kept */
  const double ds[] = {10, 1e4, 1e6};
  for (int k = 0; k < 3; k++) {
    double Q = NAN;
    CHECK(run(scene(SETAE_ADHESION_SLP, ds[k], 10, 0), 1e-8, &Q, msg, sizeof msg) == SETAE_OK);
    printf("delta_max %-6g Q_pulloff %.12g\n", ds[k], Q);
    CHECK_CLOSE(Q, ev.Q_pulloff, 1e-8);
  }
  /* beyond it: refused, never a number (1e40 gave +1.57e79, 1e16 +3.5e3 with exit 0) */
  refused("slp delta_max 1e40", scene(SETAE_ADHESION_SLP, 1e40, 10, 0), 1e-8);
  refused("slp delta_max 1e16", scene(SETAE_ADHESION_SLP, 1e16, 10, 0), 1e-2);
  refused("slp delta_max 1e8", scene(SETAE_ADHESION_SLP, 1e8, 10, 0), 1e-8);
  refused("slp delta_max 1e6 at rtol 1e-12", scene(SETAE_ADHESION_SLP, 1e6, 10, 0), 1e-12);
  refused("pc delta_max 1e14", scene(SETAE_ADHESION_PC, 1e14, 10, 0), 1e-2);
  refused("none delta_max 1e20", scene(SETAE_ADHESION_NONE, 1e20, 10, 0), 1e-2);
  /* Schapery: squares; 3e3 gave Q_pulloff = +1.4e6 (the receding edge lost) at any rtol */
  refused("schapery delta_max 3e3", scene(SETAE_ADHESION_SCHAPERY, 3e3, 10, 0), 1e-4);
  /* force control: Q_max 1e30 (D = 8e13), and the absolute clock after a hold of 1e9 */
  refused("slp force Q_max 1e30", scene(SETAE_ADHESION_SLP, 1e30, 10, 1), 1e-8);
  refused("slp force t_hold 1e9", scene(SETAE_ADHESION_SLP, 0.01, 1e9, 1), 1e-8);
  {
    double Q = NAN;
    CHECK(run(scene(SETAE_ADHESION_SCHAPERY, 100, 10, 0), 1e-8, &Q, msg, sizeof msg) == SETAE_OK);
    CHECK(Q < 0);
    CHECK(run(scene(SETAE_ADHESION_SLP, 0.01, 1e4, 1), 1e-8, &Q, msg, sizeof msg) == SETAE_OK);
    CHECK(Q < 0);
  }
  CHECK_DONE();
}
