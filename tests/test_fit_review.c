/* test_fit_review.c: edge cases of the scene fit found in review (setae/fit.h, setae/io.h):
 * the statistics of a parameter the data do not depend on, Q(delta) points at knots, and the
 * scene editor on INI inputs it must not get wrong. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"

static setae_scene *load(const char *dir, const char *name) {
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) fprintf(stderr, "%s\n", err);
  return sc;
}

/* Data only during the hold (t < t_hold): Q does not depend on the retraction speed V at all,
 * so its column of J is zero, Cov_VV = 0 (gsl_multifit_nlinear_covar zeroes it). Its standard
 * error is then unbounded, not 0, it is flagged not identifiable, and no correlation with it is
 * a NaN. */
static void unused_parameter_should_not_get_se_zero(const char *dir) {
  setae_scene *sc = load(dir, "winkler_slp.ini");
  CHECK(sc != NULL);
  if (!sc) return;
  enum { N = 9 };
  double t[N], Q[N];
  for (int k = 0; k < N; k++) t[k] = 1.0 + k;
  setae_curve c = {SETAE_CURVE_T, N, t, Q, NULL};
  const char *const k1[1] = {"foundation.k_inf"};
  const double v1[1] = {0.012};
  char err[300];
  CHECK(setae_fit_model(sc, &c, 1, k1, v1, 1e-10, Q, err, sizeof err) == SETAE_OK);
  const char *const keys[2] = {"foundation.k_inf", "protocol.V"};
  const double start[2] = {0.01, 0.02};
  setae_scene_fit_result r;
  int st = setae_fit_scene(sc, N, t, Q, 2, keys, start, NULL, &r);
  printf("unused V: st %d, %s; se %g %g corr %g\n", st, r.message, r.se[0], r.se[1], r.corr[1]);
  CHECK(st == SETAE_OK);
  CHECK_CLOSE(r.estimate[0], 0.012, 1e-6);
  CHECK(r.singular[1] == 1);
  CHECK(!(r.se[1] < INFINITY)); /* unbounded, never 0 */
  CHECK(!isnan(r.corr[1]) && !isnan(r.corr[2]) && !isnan(r.corr[3]));
  CHECK(isfinite(r.se[0]) && r.corr[0] == 1.0);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  unused_parameter_should_not_get_se_zero(dir);
  CHECK_DONE();
}
