/* test_fit_status.c: the scene fit names the GSL driver's outcome (issue 18, item 9). A first
 * iteration with no step that lowers the cost comes back from gsl_multifit_nlinear_driver as
 * GSL_EMAXITER with info = GSL_ENOPROG; the status must say "no progress from the start point",
 * not "exceeded max number of iterations" after 1 of 100. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "models";
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/winkler_slp.ini", dir);
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "%s\n", err);
    return 1;
  }
  /* data during the hold (t < t_hold = 10), made at k_inf = 0.012: Q does not depend on the
   * retraction speed V, so with V alone varied every trial step leaves the cost where it is */
  enum { N = 9 };
  double t[N], Q[N];
  for (int k = 0; k < N; k++) t[k] = 1.0 + k;
  setae_curve c = {SETAE_CURVE_T, N, t, Q, NULL, "", ""};
  const char *const k1[1] = {"foundation.k_inf"};
  const double v1[1] = {0.012};
  CHECK(setae_fit_model(sc, &c, 1, k1, v1, 1e-10, Q, err, sizeof err) == SETAE_OK);
  const char *const keys[1] = {"protocol.V"};
  const double start[1] = {0.02};
  setae_scene_fit_options o = {0};
  o.max_iter = 100;
  setae_scene_fit_result r;
  int st = setae_fit_scene(sc, N, t, Q, 1, keys, start, &o, &r);
  printf("st %d converged %d iterations %zu: %s\n", st, r.converged, r.iterations, r.message);
  CHECK(st == SETAE_OK);
  CHECK(r.converged == 0);
  CHECK(strstr(r.message, "no progress from the start point") != NULL);
  CHECK(strstr(r.message, "exceeded max number of iterations") == NULL);
  CHECK(r.iterations == 0); /* no step was taken */
  CHECK_CLOSE(r.estimate[0], 0.02, 0); /* the start, unchanged */

  /* a fit that does progress still says converged, with its stopping test named */
  const char *const kk[1] = {"foundation.k_inf"};
  const double s2[1] = {0.01};
  st = setae_fit_scene(sc, N, t, Q, 1, kk, s2, &o, &r);
  printf("st %d converged %d iterations %zu: %s\n", st, r.converged, r.iterations, r.message);
  CHECK(st == SETAE_OK && r.converged == 1 && r.iterations >= 1);
  CHECK(strncmp(r.message, "converged (", 11) == 0);
  CHECK_CLOSE(r.estimate[0], 0.012, 1e-6);

  /* the iteration limit itself is named with the limit */
  o.max_iter = 1;
  const double s3[1] = {0.001};
  st = setae_fit_scene(sc, N, t, Q, 1, kk, s3, &o, &r);
  printf("st %d converged %d iterations %zu: %s\n", st, r.converged, r.iterations, r.message);
  CHECK(st == SETAE_OK && r.converged == 0);
  CHECK(strstr(r.message, "limit of 1 iterations was reached") != NULL);
  setae_scene_free(&sc);
  CHECK_DONE();
}
