/* Issue 19, bad input: a PCG solve that does not converge is reported with SUNDIALS' own flag,
 * its residual and the set size, and never printed as a result. The KRYLOV fault site
 * (util/fault.h) runs one attached-set solve with a single PCG iteration allowed, so the failure
 * is SUNDIALS' PCG's own (SUNLS_RES_REDUCED or SUNLS_CONV_FAIL). On the FFT path, for the reduced
 * engine (its first solve, one a third and one half way through) and for the IDA engine: the run
 * returns SETAE_ERR_SOLVER, its message is one line naming the flag, "attached pillars" and the
 * residual, and the results are empty (no summary, no rows). The unarmed run succeeds. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "util/fault.h"

static int runs_checked = 0;

static void one(const setae_scene *sc, setae_discrete_method m, const char *name) {
  setae_discrete *d = NULL;
  char msg[512];
  CHECK(setae_discrete_create(sc, &d, msg, sizeof msg) == SETAE_OK);
  if (!d) return;
  CHECK(setae_discrete_set_method(d, m) == SETAE_OK);
  CHECK(setae_discrete_set_linalg(d, SETAE_DISCRETE_LINALG_FFT) == SETAE_OK);
  setae_fault_reset();
  CHECK(setae_discrete_run(d) == SETAE_OK);
  long hits = setae_fault_count(SETAE_FAULT_KRYLOV);
  printf("%s: %ld PCG solves in the unarmed run\n", name, hits);
  CHECK(hits > 2);
  /* not the last solves: with one or two pillars left PCG converges in one iteration anyway */
  const long at[3] = {0, hits / 3, hits / 2};
  for (int k = 0; k < 3; k++) {
    setae_fault_reset();
    setae_fault_arm(SETAE_FAULT_KRYLOV, at[k]);
    int st = setae_discrete_run(d);
    setae_fault_reset();
    const char *why = setae_discrete_message(d);
    printf("  fault at solve %ld: status %d: %s\n", at[k], st, why);
    CHECK(st == SETAE_ERR_SOLVER);
    CHECK(strstr(why, "SUNLinSol_PCG returned SUNLS_") != NULL);
    CHECK(strstr(why, "attached pillars") != NULL && strstr(why, "residual") != NULL);
    CHECK(strchr(why, '\n') == NULL);
    CHECK(setae_discrete_get_summary(d) == NULL && setae_discrete_nrows(d) == 0 &&
          setae_discrete_rows(d) == NULL);
    runs_checked++;
  }
  /* and it runs again once the fault is gone */
  CHECK(setae_discrete_run(d) == SETAE_OK && setae_discrete_get_summary(d) != NULL);
  setae_discrete_free(&d);
}

int main(int argc, char **argv) {
  (void)argc;
  (void)argv;
  setae_scene *sc = NULL;
  char err[512];
  /* tests/inputs/, next to this source file */
  char path[1024];
  const char *slash = strrchr(__FILE__, '/');
  snprintf(path, sizeof path, "%.*s/inputs/scene_discrete_halfspace.ini",
           slash ? (int)(slash - __FILE__) : 1, slash ? __FILE__ : ".");
  CHECK(setae_scene_load(path, &sc, err, sizeof err) == SETAE_OK);
  if (!sc) {
    fprintf(stderr, "%s\n", err);
    CHECK_DONE();
  }
  one(sc, SETAE_DISCRETE_REDUCED, "reduced");
  one(sc, SETAE_DISCRETE_IDA, "ida");
  setae_scene_free(&sc);
  printf("%d failing runs checked\n", runs_checked);
  CHECK_DONE();
}
