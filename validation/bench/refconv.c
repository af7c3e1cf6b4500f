/* refconv.c: self-convergence of the independent Schapery reference (setae/reference.h) as the
 * CVODE tolerance falls, printed as a markdown table, for a standard solid and a 4-term Prony
 * material, next to setae's IDA result at rtol 1e-10. Usage: setae_refconv. */
#include <math.h>
#include <stdio.h>

#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/reference.h"
#include "setae/scene.h"
#include "setae/solver.h"

static void table(const char *name, const setae_material *m, double tm, double V, double pc) {
  const double K = 0.02, R = 3.0, D = 0.05;
  printf("\n%s (k_inf = %g, R = %g, delta00 = %g, t_m = %g, V = %g, p_c = %g)\n\n", name, K, R, D, tm,
         V, pc);
  printf("| CVODE rtol | t_inc | t_end | Q_inc | Q_off |\n|---|---|---|---|---|\n");
  for (double rt = 1e-9; rt >= 0.99e-13; rt /= 10) {
    setae_reference r = {m, K, R, D, tm, V, 1, pc, rt};
    setae_reference_events ev;
    if (setae_reference_solve(&r, &ev)) {
      printf("| %.0e | failed | | | |\n", rt);
      continue;
    }
    printf("| %.0e | %.15g | %.15g | %.15g | %.15g |\n", rt, ev.t_inc, ev.t_end, ev.Q_inc, ev.Q_pulloff);
    fflush(stdout);
  }
  setae_scene *sc = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  setae_scene_create(&sc);
  setae_scene_set_material(sc, m);
  setae_scene_set_winkler(sc, K);
  setae_scene_set_sphere(sc, R);
  setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D, tm, V, &p);
  setae_scene_set_protocol(sc, p);
  setae_scene_set_adhesion_schapery(sc, pc);
  setae_solver_create(sc, &sv);
  setae_solver_set_rtol(sv, 1e-10);
  if (setae_solver_run(sv) == 0) {
    const setae_summary *S = setae_solver_summary(sv);
    printf("| setae IDA, rtol 1e-10 | %.15g | %.15g | %.15g | %.15g |\n", S->t_inc, S->t_end, S->Q_inc,
           S->Q_pulloff);
  }
  setae_solver_free(&sv);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
}

int main(void) {
  setae_material *ss = NULL, *pr = NULL;
  setae_material_create_standard_solid(0.1, 1.0, &ss);
  const double g[] = {0.5, 1.0, 2.0, 3.0}, tau[] = {30.0, 3.0, 0.3, 0.03};
  setae_material_create_prony(4, g, tau, &pr);
  table("Standard solid, rho = 0.1, tau = 1", ss, 10, 0.05, 0.001);
  table("4-term Prony, tau = 30 .. 0.03", pr, 30, 0.05 / 3, 0.0005);
  setae_material_free(&ss);
  setae_material_free(&pr);
  return 0;
}
