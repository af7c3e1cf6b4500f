/* test_pulloff_end.c: the pull-off just before detachment (issue 18, round two). With a small
 * p_c the contact keeps a positive force until its last moments: the edge holds p = -p_e (p_e =
 * p_c for law pc, p_c sqrt(Psi(0)) for Schapery when the failure is fast) and the pressure of a
 * step-loaded contact is linear in r^2 with slope k_inf Psi(t)/(2R), so Q = pi s (-p_e + k_inf
 * Psi s/(4R)) is least, -pi R p_e^2/(k_inf Psi(t)), at s = 2 R p_e/(k_inf Psi), within ~1e-5 s
 * of t_end. Before the fix the direct Schapery unloading cut its search at 0.999 of the last
 * interval and reported the kink +Q_m (refused as "not a tension"); the integrated force path
 * printed pc's pull-off 330 times too large with exit 0. Also: the direct unloading is
 * closed-form, its events independent of rtol (item 3). */
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

/* Winkler k_inf 0.01, R 5, standard solid rho 0.1 tau 1, step delta 0.1 (or Q_max 1e-3), hold
 * 10, retraction V 0.02; law pc or schapery with p_c */
static setae_scene *scene(int schapery, double pc, int force) {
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
                force ? SETAE_CONTROL_FORCE : SETAE_CONTROL_DISPLACEMENT, force ? 1e-3 : 0.1, 10,
                0.02, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  st = st ? st
          : (schapery ? setae_scene_set_adhesion_schapery(sc, pc)
                      : setae_scene_set_adhesion_pc(sc, pc));
  CHECK(st == SETAE_OK);
  setae_material_free(&m);
  setae_protocol_free(&p);
  return sc;
}

typedef struct {
  int st;
  setae_summary S;
  char msg[600];
} result;

static result run(setae_scene *sc, double rtol, int direct) {
  result r;
  memset(&r, 0, sizeof r);
  setae_solver *sv = NULL;
  r.st = setae_solver_create(sc, &sv);
  r.st = r.st ? r.st : setae_solver_set_rtol(sv, rtol);
  r.st = r.st ? r.st : setae_solver_set_direct_unloading(sv, direct);
  r.st = r.st ? r.st : setae_solver_run(sv);
  if (!r.st) r.S = *setae_solver_summary(sv);
  snprintf(r.msg, sizeof r.msg, "%s", sv ? setae_solver_message(sv) : "");
  if (r.st) printf("  -> %s: %s\n", setae_strerror(r.st), r.msg);
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return r;
}

/* the small-p_c limit at the run's own t_pulloff */
static double limit(int schapery, double pc, double t) {
  const double pe2 = pc * pc * (schapery ? 10.0 : 1.0); /* Psi(0) = 1/rho = 10 */
  return -M_PI * 5 * pe2 / (0.01 * (1 + 9 * exp(-t)));
}

int main(void) {
  /* Schapery, displacement: direct and IDA (closed-form unloading); the deviation from the limit
   * is first order in p_c, so two p_c extrapolate to ~0 (a convergence study, not a tolerance) */
  for (int direct = 1; direct >= 0; direct--) {
    double dev[2];
    const double pcs[2] = {2e-9, 2e-8};
    for (int k = 0; k < 2; k++) {
      result r = run(scene(1, pcs[k], 0), 1e-10, direct);
      CHECK(r.st == SETAE_OK);
      if (r.st) continue;
      const double L = limit(1, pcs[k], r.S.t_pulloff);
      dev[k] = r.S.Q_pulloff / L - 1;
      printf("schapery direct %d p_c %g: Q_pulloff %.12g limit %.12g dev %.3g (t_end - t_pulloff "
             "%.3g)\n",
             direct, pcs[k], r.S.Q_pulloff, L, dev[k], r.S.t_end - r.S.t_pulloff);
      CHECK(r.S.Q_pulloff < 0 && !r.S.pulloff_at_kink && r.S.detached);
      CHECK(r.S.direct_unloading == direct);
      CHECK(fabs(dev[k]) < 1e-5 * pcs[k] / 2e-9);
      CHECK(r.S.t_pulloff < r.S.t_end && r.S.t_end - r.S.t_pulloff < 1e-4);
    }
    const double dev0 = dev[0] - (dev[1] - dev[0]) / 9; /* Richardson, first order */
    printf("  extrapolated to p_c -> 0: %.3g\n", dev0);
    CHECK(fabs(dev0) < (direct ? 1e-8 : 1e-7)); /* IDA: its own 2e-9 at rtol 1e-10 */
  }
  /* law pc, displacement (IDA, closed-form unloading): the limit is exact up to Psi's drift */
  {
    result r = run(scene(0, 2e-9, 0), 1e-10, 1);
    CHECK(r.st == SETAE_OK);
    if (!r.st) {
      const double L = limit(0, 2e-9, r.S.t_pulloff);
      printf("pc p_c 2e-9: Q_pulloff %.12g limit %.12g\n", r.S.Q_pulloff, L);
      CHECK(r.S.Q_pulloff < 0);
      CHECK_CLOSE(r.S.Q_pulloff, L, 1e-6);
    }
  }
  /* force control: the internal variables are integrated and Q carries ~1e-2 rtol of its
   * scale, (D/L)^2 times the pull-off: refused where rtol (D/L)^2 > 1 (pc at 2e-9 printed
   * -2.08e-12 against -6.28e-15; Schapery +3.2e-10), kept inside */
  for (int law = 0; law < 2; law++) {
    result r = run(scene(law, 2e-9, 1), 1e-10, 1);
    CHECK(r.st == SETAE_ERR_UNSUPPORTED && strstr(r.msg, "the bound") != NULL);
  }
  {
    result r = run(scene(0, 2e-5, 1), 1e-10, 1);
    CHECK(r.st == SETAE_OK);
    if (!r.st) {
      const double L = limit(0, 2e-5, r.S.t_pulloff);
      printf("pc force p_c 2e-5: Q_pulloff %.12g limit %.12g\n", r.S.Q_pulloff, L);
      CHECK_CLOSE(r.S.Q_pulloff, L, 1e-4);
    }
  }
  /* item 3: the direct unloading is closed-form to roundoff: rtol 1e-4 and 1e-10 give the same
   * events (no fast term to merge in this material), and the summary says which phase it was */
  {
    result a = run(scene(1, 5e-4, 0), 1e-4, 1), b = run(scene(1, 5e-4, 0), 1e-10, 1);
    CHECK(a.st == SETAE_OK && b.st == SETAE_OK);
    CHECK(a.S.direct_unloading == 1 && b.S.direct_unloading == 1);
    CHECK(a.S.terms_merged == 0 && b.S.terms_merged == 0);
    printf("direct at rtol 1e-4 / 1e-10: Q_pulloff %.17g / %.17g, t_end %.17g / %.17g\n",
           a.S.Q_pulloff, b.S.Q_pulloff, a.S.t_end, b.S.t_end);
    CHECK(a.S.Q_pulloff == b.S.Q_pulloff && a.S.t_pulloff == b.S.t_pulloff);
    CHECK(a.S.t_inc == b.S.t_inc && a.S.t_end == b.S.t_end);
    /* and IDA on the same DAE converges to it */
    result c = run(scene(1, 5e-4, 0), 1e-11, 0);
    CHECK(c.st == SETAE_OK);
    if (!c.st) {
      printf("IDA at rtol 1e-11: Q_pulloff %.17g\n", c.S.Q_pulloff);
      CHECK_CLOSE(c.S.Q_pulloff, b.S.Q_pulloff, 1e-9);
    }
  }
  CHECK_DONE();
}
