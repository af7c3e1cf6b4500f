/* test_validation_direct_grid.c: the closed-form Schapery unloading solved point by point
 * (the default, setae_solver_set_direct_unloading) against IDA on the same closed-form DAE at
 * rtol 1e-11 (direct off: its events are IDA's root functions, an independent way to find them),
 * over a grid of materials (standard solid rho 0.1 and 0.5, the shipped 8- and 20-term Prony
 * spectra), eps1 = delta00/(V tau) from 0.1 to 1000 and pbar_c/delta00 from 0.1 to 10, on the
 * Winkler scene of validation/bench/stability.c. The same kind of pull-off (kink or smooth
 * minimum), and Q_off, t_inc and t_end (on the unloading clock) within 1e-8 at rtol 1e-10, and
 * within the tolerance at rtol 1e-6 (where fast Prony terms are merged).
 * Before the fix of its dG/dv at a = a_m, the direct solve missed the smooth minimum of Q just
 * after t_inc on the 20-term spectrum (Q_off off by 1.4e-4 at eps1 = 100), which this checks. */
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const double K = 0.02, R = 3.0, D = 0.05;

static int run(const setae_scene *sc, int direct, double rtol, setae_summary *out) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  if (!st) st = setae_solver_set_rtol(sv, rtol);
  if (!st) st = setae_solver_set_direct_unloading(sv, direct);
  if (!st) st = setae_solver_set_summary_only(sv, 1);
  if (!st) st = setae_solver_run(sv);
  if (!st) *out = *setae_solver_summary(sv);
  setae_solver_free(&sv);
  return st;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  char path[1024], err[300];
  setae_material *mats[4] = {NULL};
  const char *names[4] = {"standard solid rho 0.1", "standard solid rho 0.5", "pdms_8term",
                          "broad_20term"};
  setae_material_create_standard_solid(0.1, 1.0, &mats[0]);
  setae_material_create_standard_solid(0.5, 1.0, &mats[1]);
  snprintf(path, sizeof path, "%s/materials/pdms_8term.ini", dir);
  if (setae_material_load(path, &mats[2], err, sizeof err)) fprintf(stderr, "%s\n", err);
  snprintf(path, sizeof path, "%s/materials/broad_20term.ini", dir);
  if (setae_material_load(path, &mats[3], err, sizeof err)) fprintf(stderr, "%s\n", err);
  const double eps1s[5] = {0.1, 1, 10, 100, 1000}, pcs[3] = {0.1, 1, 10};
  int n = 0, direct_used = 0, smooth = 0;
  double worst = 0, worst6 = 0;
  for (int im = 0; im < 4; im++) {
    CHECK(mats[im] != NULL);
    if (!mats[im]) continue;
    for (int ie = 0; ie < 5; ie++)
      for (int ip = 0; ip < 3; ip++) {
        const double t_m = 10, V = D / eps1s[ie];
        setae_scene *sc = NULL;
        setae_protocol *p = NULL;
        setae_scene_create(&sc);
        setae_scene_set_material(sc, mats[im]);
        setae_scene_set_winkler(sc, K);
        setae_scene_set_sphere(sc, R);
        setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D, t_m, V, &p);
        setae_scene_set_protocol(sc, p);
        setae_scene_set_adhesion_schapery(sc, pcs[ip] * K * D);
        setae_summary a, b, c;
        memset(&a, 0, sizeof a);
        memset(&b, 0, sizeof b);
        memset(&c, 0, sizeof c);
        int sa = run(sc, 1, 1e-10, &a), sb = run(sc, 0, 1e-11, &b), sc6 = run(sc, 1, 1e-6, &c);
        CHECK(sa == SETAE_OK && sb == SETAE_OK && sc6 == SETAE_OK);
        if (sa == SETAE_OK && sb == SETAE_OK && sc6 == SETAE_OK) {
          n++;
          direct_used += a.direct_unloading;
          smooth += !b.pulloff_at_kink;
          const double qs = fmax(fabs(b.Q_pulloff), M_PI * K * R * D * D);
          const double e = fmax(fabs(a.Q_pulloff - b.Q_pulloff) / qs,
                                fmax(fabs(a.dt_inc - b.dt_inc), fabs(a.dt_end - b.dt_end)) /
                                    fabs(b.dt_end));
          worst = fmax(worst, e);
          if (!(e <= 1e-8) || a.pulloff_at_kink != b.pulloff_at_kink)
            fprintf(stderr, "%s eps1 %g pbar_c %g: direct Q_off %.12g (%s), IDA %.12g (%s), "
                            "error %.3g\n",
                    names[im], eps1s[ie], pcs[ip], a.Q_pulloff,
                    a.pulloff_at_kink ? "kink" : "smooth", b.Q_pulloff,
                    b.pulloff_at_kink ? "kink" : "smooth", e);
          CHECK(e <= 1e-8);
          CHECK(a.pulloff_at_kink == b.pulloff_at_kink);
          /* at rtol 1e-6 the fast Prony terms merged into the relaxed modulus (budget rtol/10)
           * are the only difference: within the tolerance */
          const double e6 = fmax(fabs(c.Q_pulloff - b.Q_pulloff) / qs,
                                 fmax(fabs(c.dt_inc - b.dt_inc), fabs(c.dt_end - b.dt_end)) /
                                     fabs(b.dt_end));
          worst6 = fmax(worst6, e6);
          CHECK(e6 <= 1e-6 && c.pulloff_at_kink == b.pulloff_at_kink);
        }
        setae_protocol_free(&p);
        setae_scene_free(&sc);
      }
  }
  printf("%d scenes (%d solved directly, %d with a smooth pull-off): worst difference %.3g at "
         "rtol 1e-10, %.3g at rtol 1e-6\n", n, direct_used, smooth, worst, worst6);
  CHECK(n == 60 && direct_used >= 50 && smooth >= 5);
  for (int im = 0; im < 4; im++) setae_material_free(&mats[im]);
  CHECK_DONE();
}
