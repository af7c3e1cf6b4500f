/* test_validation_force_table_start.c: a force table that starts from Q = 0 (delta0 ~ sqrt(t),
 * singular at t = 0) is solved at every rtol setae accepts, and converges to the closed form.
 * Standard solid, normalized creep Phi(t) = 1 - (1 - rho) e^{-t/theta}, theta = tau/rho; on
 * loading (eq. 28) pi k_inf R delta0^2 = int_0^t Phi(t - u) dQ(u), a^2 = 2 R delta0 (eq. 29).
 * Ramp Q = c u on [0, t1], then a hold at Q1 = c t1: with I(x) = x - (1 - rho) theta (1 - e^{-x/theta}),
 *   pi k_inf R delta0(t)^2 = c [I(t) - I(t - t1)^+]. */
#include <gsl/gsl_math.h> /* M_PI */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "setae/error.h"
#include "setae/scene.h"
#include "setae/solver.h"

static const double rho = 0.25, tau = 2, k_inf = 1.0 / 0.53, R = 5, t1 = 5, Q1 = 0.01;

static double I(double x) {
  const double th = tau / rho;
  return x > 0 ? x + (1 - rho) * th * expm1(-x / th) : 0.0;
}

static double a_exact(double t) {
  const double c = Q1 / t1, d2 = c * (I(t) - I(t - t1)) / (M_PI * k_inf * R);
  return sqrt(2 * R * sqrt(d2));
}

int main(void) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  const double tk[] = {0, t1, 20, 30}, qk[] = {0, Q1, Q1, 0.002};
  CHECK(setae_scene_create(&sc) == SETAE_OK);
  CHECK(setae_material_create_standard_solid(rho, tau, &m) == SETAE_OK);
  CHECK(setae_protocol_create_table(SETAE_CONTROL_FORCE, 4, tk, qk, &p) == SETAE_OK);
  CHECK(setae_scene_set_material(sc, m) == SETAE_OK);
  CHECK(setae_scene_set_fibrillar_c0bar(sc, 1.0, 0.53) == SETAE_OK);
  CHECK(setae_scene_set_sphere(sc, R) == SETAE_OK);
  CHECK(setae_scene_set_protocol(sc, p) == SETAE_OK);
  CHECK(setae_scene_set_adhesion_none(sc) == SETAE_OK);
  const double tout[] = {1e-9, 1e-6, 1e-3, 0.1, 1, 5, 8, 12, 20};
  const int nt = sizeof tout / sizeof *tout;
  const double rtols[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9,
                          1e-10, 1e-11, 1e-12, 1e-13, 1e-14};
  for (int r = 0; r < 13; r++) {
    setae_solver *sv = NULL;
    CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
    CHECK(setae_solver_set_rtol(sv, rtols[r]) == SETAE_OK);
    CHECK(setae_solver_set_event_rows(sv, 0) == SETAE_OK);
    CHECK(setae_solver_set_output_times(sv, nt, tout) == SETAE_OK);
    int st = setae_solver_run(sv);
    if (st) printf("rtol %g: %s\n", rtols[r], setae_solver_message(sv));
    CHECK(st == SETAE_OK);
    double worst = 0;
    if (st == SETAE_OK && setae_solver_nrows(sv) == (size_t)nt) {
      const setae_row *rw = setae_solver_rows(sv);
      for (int k = 0; k < nt; k++)
        worst = fmax(worst, fabs(rw[k].a - a_exact(tout[k])) / a_exact(tout[k]));
      /* the glassy start at t0 = 1e-14 min(tau, t1) costs O(t0/tau) ~ 1e-14; measured: at most
       * 0.22 rtol down to 1e-13 */
      const double tol = fmax(2 * rtols[r], 1e-12);
      printf("rtol %-6g: max rel. error of a(t) %.3g (tolerance %.1g)\n", rtols[r], worst, tol);
      CHECK(worst <= tol);
    } else {
      CHECK(0);
    }
    setae_solver_free(&sv);
  }
  setae_material_free(&m);
  setae_protocol_free(&p);
  setae_scene_free(&sc);
  CHECK_DONE();
}
