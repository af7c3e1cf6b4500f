/* test_fit_fault.c: every allocation and every GSL solve of the fit module (reading the data,
 * NNLS, the trust-region refinement) made to fail on purpose: each gives SETAE_ERR_NOMEM or
 * SETAE_ERR_SOLVER with a message, frees what it allocated (the ASan build checks), and never
 * a wrong fit. Usage: test_fit_fault MODELS_DIR (reads materials/dma_example.csv). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "util/fault.h"

/* loads and fits; returns the status, the fit in *r (cleared on failure) */
static int load_and_fit(const char *path, setae_fit_result *r, char *err, size_t errlen) {
  setae_fit_data d;
  int st = setae_fit_data_load(path, NULL, &d, err, errlen);
  if (st) return st;
  st = setae_fit_prony(&d, &(setae_fit_options){0}, r, err, errlen);
  setae_fit_data_clear(&d);
  return st;
}

static void every_site_should_fail_cleanly(const char *path, setae_fault_site site, int want) {
  setae_fit_result clean;
  char err[1024];
  setae_fault_reset();
  CHECK(load_and_fit(path, &clean, err, sizeof err) == SETAE_OK);
  long hits = setae_fault_count(site), fired = 0;
  CHECK(hits > 0);
  for (long k = 0; k < hits; k++) {
    setae_fault_reset();
    setae_fault_arm(site, k);
    setae_fit_result r = {0};
    err[0] = '\0';
    int st = load_and_fit(path, &r, err, sizeof err);
    if (st == SETAE_OK) {
      /* a fault the fit recovered from must not change the answer */
      CHECK(r.n == clean.n && fabs(r.E_inf / clean.E_inf - 1) < 1e-12);
      setae_fit_result_clear(&r);
    } else {
      fired++;
      if (st != want) fprintf(stderr, "k = %ld: status %d: %s\n", k, st, err);
      CHECK(st == want);
      CHECK(err[0] != '\0');
      CHECK(r.E == NULL && r.n == 0);
    }
  }
  setae_fault_reset();
  printf("%s: %ld sites hit, %ld failed cleanly\n", setae_fault_name(site), hits, fired);
  CHECK(fired > 0);
  setae_fit_result_clear(&clean);
}

int main(int argc, char **argv) {
  char path[4096];
  snprintf(path, sizeof path, "%s/materials/dma_example.csv", argc > 1 ? argv[1] : "models");
  every_site_should_fail_cleanly(path, SETAE_FAULT_ALLOC, SETAE_ERR_NOMEM);
  every_site_should_fail_cleanly(path, SETAE_FAULT_GSL, SETAE_ERR_SOLVER);
  CHECK_DONE();
}
