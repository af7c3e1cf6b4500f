/* fuzz_fitdata.c: libFuzzer target for the DMA / relaxation data reader, the Prony fit and the
 * t,Q force-curve reader of setae fit (setae/fit.h). Every input is a data file (written to a scratch file: the reader takes a
 * path). One that loads (at most 60 points, so that a run stays fast) is fitted with terms
 * auto; a fit that succeeds must give a positive E_inf, non-negative weights, positive times and
 * a finite RMS; a refusal must leave a one-line message. Nothing may crash, hang or trip a
 * sanitizer. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "setae/error.h"
#include "setae/fit.h"

static void must(int ok, const char *what) {
  if (!ok) {
    fprintf(stderr, "fuzz_fitdata: %s\n", what);
    abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[] = "/tmp/setae_fuzz_fitdata_XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) return 0;
  size_t off = 0;
  while (off < size) {
    ssize_t w = write(fd, data + off, size - off);
    if (w <= 0) break;
    off += (size_t)w;
  }
  close(fd);
  char err[512] = "";
  /* the same bytes as a force curve Q(t) or Q(delta) (setae fit) */
  setae_curve cq;
  int sq = setae_fit_curve_read(path, &cq, err, sizeof err);
  if (sq == SETAE_OK) {
    must(cq.n > 0, "curve without points");
    for (size_t k = 0; k < cq.n; k++)
      must(isfinite(cq.x[k]) && isfinite(cq.Q[k]) && (!cq.sigma || cq.sigma[k] > 0),
           "curve value");
    /* issue 21: t non-decreasing (an equal t is a jump, with another Q: duplicates dropped) */
    for (size_t k = 1; k < cq.n; k++)
      must(cq.axis == SETAE_CURVE_T
               ? cq.x[k] > cq.x[k - 1] ||
                     (cq.x[k] == cq.x[k - 1] &&
                      (cq.Q[k] != cq.Q[k - 1] || (cq.sigma && cq.sigma[k] != cq.sigma[k - 1])))
               : cq.x[k] != cq.x[k - 1],
           "curve abscissa not increasing / repeated");
  } else {
    must(err[0] != '\0' && strchr(err, '\n') == NULL, "curve error is not one line");
    must(cq.x == NULL && cq.Q == NULL && cq.sigma == NULL && cq.n == 0, "curve not emptied");
  }
  setae_curve_free(&cq);
  err[0] = '\0';
  setae_fit_data d;
  memset(&d, 0, sizeof d);
  int st = setae_fit_data_load(path, NULL, &d, err, sizeof err);
  unlink(path);
  if (st != SETAE_OK) {
    must(err[0] != '\0' && strchr(err, '\n') == NULL, "load error is not one line");
    return 0;
  }
  if (d.n <= 60) {
    setae_fit_options opt = {0};
    setae_fit_result r;
    memset(&r, 0, sizeof r);
    err[0] = '\0';
    st = setae_fit_prony(&d, &opt, &r, err, sizeof err);
    if (st == SETAE_OK) {
      must(isfinite(r.E_inf) && r.E_inf > 0 && isfinite(r.rms), "fit result");
      for (size_t i = 0; i < r.n; i++)
        must(isfinite(r.E[i]) && r.E[i] >= 0 && isfinite(r.tau[i]) && r.tau[i] > 0, "term");
    } else {
      must(err[0] != '\0' && strchr(err, '\n') == NULL, "fit error is not one line");
    }
    setae_fit_result_clear(&r);
  }
  setae_fit_data_clear(&d);
  return 0;
}
