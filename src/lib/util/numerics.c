/* numerics.c: process-wide set-up of GSL and FFTW (util/numerics.h), each done once. */
#include "util/numerics.h"

#include <fftw3.h>
#include <gsl/gsl_errno.h>
#include <pthread.h>

static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;
static pthread_once_t fftw_once = PTHREAD_ONCE_INIT;

static void gsl_setup(void) { gsl_set_error_handler_off(); }
static void fftw_setup(void) { fftw_make_planner_thread_safe(); }

void setae_numerics_init(void) { pthread_once(&gsl_once, gsl_setup); }

void setae_numerics_threads_init(void) {
  setae_numerics_init();
  pthread_once(&fftw_once, fftw_setup);
}
