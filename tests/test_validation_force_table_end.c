/* test_validation_force_table_end.c: a force table that unloads to Q = 0 (models/
 * fibrillar_force_table.ini: 0 -> 0.01 N ramp, hold, linear unloading to 0 at t_e = 30 s, law
 * none) is solved at every rtol setae accepts. The contact is lost exactly where Q = 0 (a
 * contact that carries no force has no area); a(t) on the unloading converges with rtol; and
 * the approach to t_e follows the leading order a^2 ~ sqrt(Q) (eq. 41 with p(a) = 0: Q ~ pi k
 * s^2 / (4R) times a memory factor), checked on the integrated part against the tail. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/solver.h"

#define NT 9
static const double tout[NT] = {21, 24, 27, 29, 29.5, 29.9, 29.95, 29.99, 29.999};

static int solve(const setae_scene *sc, double rtol, double a[NT], double Q[NT], double *t_end) {
  setae_solver *sv = NULL;
  CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
  CHECK(setae_solver_set_rtol(sv, rtol) == SETAE_OK);
  CHECK(setae_solver_set_event_rows(sv, 0) == SETAE_OK);
  CHECK(setae_solver_set_output_times(sv, NT, tout) == SETAE_OK);
  int st = setae_solver_run(sv);
  if (st) printf("rtol %g: %s\n", rtol, setae_solver_message(sv));
  if (st == SETAE_OK && setae_solver_nrows(sv) == NT) {
    const setae_row *r = setae_solver_rows(sv);
    for (int k = 0; k < NT; k++) {
      a[k] = r[k].a;
      Q[k] = r[k].Q;
    }
    *t_end = setae_solver_summary(sv)->detached ? setae_solver_summary(sv)->t_end : NAN;
  } else {
    st = st ? st : SETAE_ERR_SOLVER;
  }
  setae_solver_free(&sv);
  return st;
}

int main(int argc, char **argv) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/fibrillar_force_table.ini", argc > 1 ? argv[1] : "models");
  setae_scene *sc = NULL;
  CHECK(setae_scene_load(path, &sc, err, sizeof err) == SETAE_OK);
  if (!sc) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  double aref[NT], Qref[NT], te;
  CHECK(solve(sc, 1e-12, aref, Qref, &te) == SETAE_OK);
  CHECK(te == 30.0);
  const double rtols[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9,
                          1e-10, 1e-11, 1e-12, 1e-13, 1e-14};
  for (int r = 0; r < 13; r++) {
    double a[NT], Q[NT];
    if (solve(sc, rtols[r], a, Q, &te) != SETAE_OK) {
      CHECK(0);
      continue;
    }
    CHECK(te == 30.0); /* Q = 0 there, exactly */
    /* on the unloading down to t = 29 (Q = 10 % of Q_k; the integrated part for rtol < 1e-6):
     * converged, the global error ~ 20 rtol Q_k of the force moments showing as ~ 50 rtol in a */
    double worst = 0;
    for (int k = 0; k < 4; k++) worst = fmax(worst, fabs(a[k] - aref[k]) / aref[k]);
    const double tol = fmax(50 * rtols[r], 1e-9);
    printf("rtol %-6g: t_end %.17g, max rel. change of a(t <= 29) %.3g (tolerance %.1g)\n",
           rtols[r], te, worst, tol);
    CHECK(worst <= tol);
    /* near t_e, every point (integrated or tail) follows a^4 / Q = const to the order of the
     * first correction (sqrt(t_e - t) relative, measured < 1e-4 here) */
    if (rtols[r] <= 1e-6) {
      const double c = pow(a[4], 4) / Q[4];
      for (int k = 5; k < NT; k++) {
        const double e = fabs(pow(a[k], 4) / Q[k] - c) / c;
        if (!(e <= 2e-3)) printf("  t = %g: a^4/Q off by %.3g\n", tout[k], e);
        CHECK(e <= 2e-3);
      }
    }
  }
  setae_scene_free(&sc);
  CHECK_DONE();
}
