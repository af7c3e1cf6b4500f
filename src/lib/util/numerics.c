/* numerics.c: process-wide set-up of GSL and FFTW (util/numerics.h), each done once. */
#include "util/numerics.h"

#include <fftw3.h>
#include <gsl/gsl_errno.h>
#include <pthread.h>

static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;
static pthread_once_t fftw_once = PTHREAD_ONCE_INIT;
static pthread_once_t fftw_threads_once = PTHREAD_ONCE_INIT;
static int fftw_threads_ok;

static void gsl_setup(void) { gsl_set_error_handler_off(); }
static void fftw_setup(void) { fftw_make_planner_thread_safe(); }

void setae_numerics_init(void) { pthread_once(&gsl_once, gsl_setup); }

static void fftw_threads_setup(void) { fftw_threads_ok = fftw_init_threads() != 0; }

int setae_numerics_fft_threads(int k) {
  setae_numerics_threads_init();
  pthread_once(&fftw_threads_once, fftw_threads_setup);
  if (!fftw_threads_ok) return -1;
  fftw_plan_with_nthreads(k);
  return 0;
}

void setae_numerics_threads_init(void) {
  setae_numerics_init();
  pthread_once(&fftw_once, fftw_setup);
}
