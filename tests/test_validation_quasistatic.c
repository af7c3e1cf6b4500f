/* test_validation_quasistatic.c: the quasi-static limit (Section 5.4). As the retraction slows
 * down (eps1 -> inf after a long dwell), Schapery's criterion tends to the critical-pressure
 * law p(a,t) = -p_c (eq. 63), and that law tends to SLP with the matching critical elongation
 * dl_max = p_c/k_inf (p = k_inf w in the relaxed state). Differences must fall like 1/eps1.
 * Also: an incubation that does not end before t_stop is reported as such, with nan values. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const double KK = 0.02, RR = 3.0, D00 = 0.05, TAU = 1.0, PCBAR = 0.5 * 0.05;

static int run(int law, double eps1, double t_stop, setae_summary *out) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  setae_solver *sv = NULL;
  const double V = D00 / (eps1 * TAU), tm = 30 * TAU;
  int st = setae_material_create_standard_solid(0.2, TAU, &m);
  st = st ? st : setae_scene_create(&sc);
  st = st ? st : setae_scene_set_material(sc, m);
  st = st ? st : setae_scene_set_winkler(sc, KK);
  st = st ? st : setae_scene_set_sphere(sc, RR);
  st = st ? st : setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, D00, tm, V, &p);
  st = st ? st : setae_scene_set_protocol(sc, p);
  if (!st) {
    if (law == 1) st = setae_scene_set_adhesion_slp(sc, PCBAR);
    if (law == 2) st = setae_scene_set_adhesion_pc(sc, PCBAR * KK);
    if (law == 3) st = setae_scene_set_adhesion_schapery(sc, PCBAR * KK);
  }
  st = st ? st : setae_scene_set_output(sc, 11, t_stop);
  st = st ? st : setae_solver_create(sc, &sv);
  st = st ? st : setae_solver_set_rtol(sv, 1e-10);
  st = st ? st : setae_solver_run(sv);
  if (!st) *out = *setae_solver_summary(sv);
  else fprintf(stderr, "run failed: %s\n", sv ? setae_solver_message(sv) : setae_strerror(st));
  setae_solver_free(&sv);
  setae_protocol_free(&p);
  setae_material_free(&m);
  setae_scene_free(&sc);
  return st;
}

static double dif(double a, double b) { return fabs(a - b) / fabs(b); }

int main(void) {
  double prev_sp = INFINITY, prev_ps = INFINITY;
  for (double eps1 = 10; eps1 <= 1e4; eps1 *= 10) {
    setae_summary s1, s2, s3;
    CHECK(run(1, eps1, NAN, &s1) == 0 && run(2, eps1, NAN, &s2) == 0 && run(3, eps1, NAN, &s3) == 0);
    /* compare on the unloading clock t - t_m, in units of the retraction time delta00/V */
    const double T = eps1 * TAU, tm = 30 * TAU;
    double sp = fmax(fabs(s3.t_end - s2.t_end) / T, dif(s3.Q_pulloff, s2.Q_pulloff));
    double ps = fmax(fabs(s2.t_end - s1.t_end) / T, dif(s2.Q_pulloff, s1.Q_pulloff));
    printf("eps1 %-6g: schapery vs pc: t_inc %.6g / %.6g, t_end %.6g / %.6g, Q_off %.6g / %.6g "
           "-> %.2e;  pc vs slp: t_end %.6g / %.6g, Q_off %.6g / %.6g -> %.2e\n",
           eps1, (s3.t_inc - tm) / T, (s2.t_inc - tm) / T, (s3.t_end - tm) / T, (s2.t_end - tm) / T,
           s3.Q_pulloff, s2.Q_pulloff, sp, (s2.t_end - tm) / T, (s1.t_end - tm) / T, s2.Q_pulloff,
           s1.Q_pulloff, ps);
    if (eps1 > 10) {
      CHECK(sp < prev_sp / 4); /* ~ 1/eps1 */
      CHECK(ps < prev_ps / 4);
    }
    prev_sp = sp;
    prev_ps = ps;
  }
  CHECK(prev_sp < 20 / 1e4 && prev_ps < 20 / 1e4); /* ~ 16/eps1 at eps1 = 1e4 */

  /* an incubation that has not ended at t_stop */
  setae_summary s;
  CHECK(run(3, 1.0, 30.2, &s) == 0);
  CHECK(isnan(s.t_inc) && isnan(s.Q_inc) && isnan(s.t_end) && !s.detached);
  CHECK(fabs(s.t_last - 30.2) < 1e-12);
  printf("t_stop inside the incubation: t_inc = %g, detached = %d, t_last = %g\n", s.t_inc,
         s.detached, s.t_last);
  CHECK_DONE();
}
