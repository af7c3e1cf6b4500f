/* test_fault_injection.c: every failure site of the solver, made to fail on purpose in every
 * shipped scene (those of the homogenized solver; discrete ones are skipped), gives a clear
 * failure (a status, a message, no results) or, where the fault cannot matter, the clean run's
 * results; never a crash, a hang or a wrong number.
 * Usage: test_fault_injection MODELS_DIR */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/solver.h"
#include "util/fault.h"

static int cmp_names(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* relative difference, 0 for two NaNs */
static double rel(double a, double b) {
  if (isnan(a) && isnan(b)) return 0;
  return fabs(a - b) / fmax(fabs(b), 1e-300);
}

static int runs, failures_clean, successes_same;

/* path: a scene; mat: NULL, or a material file that replaces the scene's material (Prony
 * spectra reach the fast-term merge and its interconversion inside the run) */
static void one_scene(const char *path, const char *mat) {
  char err[512];
  setae_scene *sc = NULL;
  if (setae_scene_load(path, &sc, err, sizeof err)) {
    fprintf(stderr, "cannot load %s: %s\n", path, err);
    CHECK(0);
    return;
  }
  if (setae_scene_foundation(sc) == SETAE_FOUNDATION_DISCRETE) {
    setae_scene_free(&sc); /* the discrete engine's (setae/discrete.h), not this solver's */
    return;
  }
  if (mat) {
    setae_material *m = NULL;
    CHECK(setae_material_load(mat, &m, err, sizeof err) == SETAE_OK);
    CHECK(m && setae_scene_set_material(sc, m) == SETAE_OK);
    setae_material_free(&m);
  }
  const double pt[2] = {1.0, 1e300};
  setae_solver *sv = NULL;
  CHECK(setae_solver_create(sc, &sv) == SETAE_OK);
  CHECK(setae_solver_set_pressure_times(sv, 1, pt, 5) == SETAE_OK);
  setae_fault_reset();
  CHECK(setae_solver_run(sv) == SETAE_OK);
  long count[SETAE_FAULT_NSITES];
  for (int s = 0; s < SETAE_FAULT_NSITES; s++) count[s] = setae_fault_count((setae_fault_site)s);
  const setae_summary ref = *setae_solver_summary(sv);
  const size_t nrows = setae_solver_nrows(sv);
  for (int s = 0; s < SETAE_FAULT_NSITES; s++) {
    if (count[s] == 0) continue;
    const long at[3] = {0, count[s] / 2, count[s] - 1};
    for (int j = 0; j < 3; j++) {
      setae_fault_reset();
      setae_fault_arm((setae_fault_site)s, at[j]);
      int st = setae_solver_run(sv);
      setae_fault_reset();
      runs++;
      if (st != SETAE_OK) {
        /* a clear failure: a status, a one-line message, no results */
        const char *msg = setae_solver_message(sv);
        CHECK(st < 0);
        if (!(msg[0] != 0 && strchr(msg, 10) == NULL)) fprintf(stderr, "%s: %s at %ld: bad message [%s]\n", path, setae_fault_name((setae_fault_site)s), at[j], msg);
        CHECK(msg[0] != '\0' && strchr(msg, '\n') == NULL);
        CHECK(setae_solver_summary(sv) == NULL && setae_solver_rows(sv) == NULL &&
              setae_solver_nrows(sv) == 0 && setae_solver_npressure(sv) == 0);
        failures_clean++;
        continue;
      }
      /* the fault did not matter (a recoverable error IDA stepped around, or a site that no
       * printed number depends on): the clean run's answers, and only finite numbers */
      const setae_summary *S = setae_solver_summary(sv);
      const setae_row *rw = setae_solver_rows(sv);
      double worst = fmax(rel(S->t_end, ref.t_end), rel(S->Q_pulloff, ref.Q_pulloff));
      worst = fmax(worst, fmax(rel(S->t_inc, ref.t_inc), rel(S->Q_m, ref.Q_m)));
      if (!(worst <= 1e-5) || setae_solver_nrows(sv) != nrows) {
        fprintf(stderr, "%s: %s fault at hit %ld: run succeeded with different results "
                        "(worst rel. diff %.3g)\n", path, setae_fault_name((setae_fault_site)s),
                at[j], worst);
        CHECK(0);
      }
      for (size_t k = 0; k < setae_solver_nrows(sv); k++)
        CHECK(isfinite(rw[k].t) && isfinite(rw[k].a) && isfinite(rw[k].Q));
      successes_same++;
    }
  }
  /* and the solver works again once the faults are gone */
  CHECK(setae_solver_run(sv) == SETAE_OK);
  CHECK(setae_solver_summary(sv) != NULL && rel(setae_solver_summary(sv)->t_last, ref.t_last) == 0);
  setae_solver_free(&sv);
  setae_scene_free(&sc);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_fault_injection MODELS_DIR\n");
    return 2;
  }
  DIR *d = opendir(argv[1]);
  CHECK(d != NULL);
  if (!d) return 1;
  char *names[256];
  size_t nn = 0;
  for (struct dirent *e; (e = readdir(d)) && nn < 256;) {
    size_t l = strlen(e->d_name);
    if (l > 4 && !strcmp(e->d_name + l - 4, ".ini")) names[nn++] = strdup(e->d_name);
  }
  closedir(d);
  qsort(names, nn, sizeof *names, cmp_names);
  CHECK(nn >= 10);
  for (size_t k = 0; k < nn; k++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", argv[1], names[k]);
    one_scene(path, NULL);
    free(names[k]);
  }
  const char *mats[] = {"pdms_8term.ini", "acrylic_psa_10term.ini", "broad_20term.ini"};
  for (int k = 0; k < 3; k++) {
    char sp[1024], mp[1024];
    snprintf(sp, sizeof sp, "%s/schapery_winkler.ini", argv[1]);
    snprintf(mp, sizeof mp, "%s/materials/%s", argv[1], mats[k]);
    one_scene(sp, mp);
    nn++;
  }
  printf("fault injection: %zu scenes, %d faulty runs: %d failed cleanly, %d unaffected\n", nn,
         runs, failures_clean, successes_same);
  CHECK(failures_clean > 0);
  CHECK_DONE();
}
