/* test_solver_failure.c: a residual that fails on purpose is reported with IDA's flag name and
 * never yields results; a good run after it still works. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "testkit.h"
#include "setae/error.h"
#include "setae/solver.h"
#include "homogenized/solver_hooks.h"

int main(void) {
  setae_scene *sc = winkler_slp_scene();
  CHECK(setae_scene_check(sc, NULL, 0) == SETAE_OK);
  /* NaN in the residual from t = 12 on (inside the pinned stage) */
  setae_solver *sv = NULL;
  CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
  CHECK(setae_solver_set_fault(sv, 12.0, 0) == SETAE_OK);
  int st = setae_solver_run(sv);
  CHECK(st == SETAE_ERR_SOLVER);
  const char *msg = setae_solver_message(sv);
  printf("NaN residual: %s\n", msg);
  CHECK(strstr(msg, "IDASolve returned IDA_") != NULL);
  CHECK(setae_solver_summary(sv) == NULL);
  CHECK(setae_solver_rows(sv) == NULL && setae_solver_nrows(sv) == 0);
  /* unrecoverable residual error */
  CHECK(setae_solver_set_fault(sv, 3.0, 1) == SETAE_OK);
  CHECK(setae_solver_run(sv) == SETAE_ERR_SOLVER);
  printf("failing residual: %s\n", setae_solver_message(sv));
  CHECK(strstr(setae_solver_message(sv), "IDA_RES_FAIL") != NULL);
  /* the same solver, fault removed, runs and gives results */
  /* too small a step budget */
  CHECK(setae_solver_set_fault(sv, INFINITY, 0) == SETAE_OK);
  CHECK(setae_solver_set_max_steps(sv, 20) == SETAE_OK);
  CHECK(setae_solver_run(sv) == SETAE_ERR_SOLVER);
  printf("step budget: %s\n", setae_solver_message(sv));
  CHECK(strstr(setae_solver_message(sv), "IDA_TOO_MUCH_WORK") != NULL);
  CHECK(setae_solver_set_max_steps(sv, 2000000) == SETAE_OK);
  CHECK(setae_solver_run(sv) == SETAE_OK);
  CHECK(setae_solver_summary(sv) != NULL && setae_solver_summary(sv)->detached == 1);
  setae_solver_free(&sv);
  CHECK(sv == NULL);
  setae_solver_free(NULL);
  /* incomplete scenes are refused before any solve */
  setae_scene *empty = NULL;
  setae_scene_create(&empty);
  CHECK(setae_solver_create(empty, &sv) == SETAE_ERR_INVALID && sv == NULL);
  setae_scene_free(&empty);
  setae_scene_free(&sc);
  CHECK_DONE();
}
