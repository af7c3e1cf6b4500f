/* numerics.c: process-wide set-up of GSL and FFTW (util/numerics.h), each done once. */
#include "util/numerics.h"

#include <fftw3.h>
#include <gsl/gsl_errno.h>
#include <pthread.h>

static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;
static pthread_once_t fftw_once = PTHREAD_ONCE_INIT;
static pthread_once_t fftw_threads_once = PTHREAD_ONCE_INIT;
static int fftw_threads_ok;

/* FFTW's global state (planner, wisdom, the plans' thread count) behind one mutex, which setae
 * takes around every FFTW call but fftw_execute (util/numerics.h). FFTW's own planner lock
 * (fftw_make_planner_thread_safe) does not cover the wisdom calls. */
static pthread_mutex_t fftw_mu = PTHREAD_MUTEX_INITIALIZER;

static void gsl_setup(void) { gsl_set_error_handler_off(); }
static void fftw_setup(void) { fftw_make_planner_thread_safe(); }

void setae_numerics_init(void) { pthread_once(&gsl_once, gsl_setup); }

static void fftw_threads_setup(void) { fftw_threads_ok = fftw_init_threads() != 0; }

int setae_numerics_fft_threads(int k) {
  setae_numerics_threads_init();
  pthread_once(&fftw_threads_once, fftw_threads_setup);
  if (!fftw_threads_ok) return -1;
  setae_fftw_lock();
  fftw_plan_with_nthreads(k);
  setae_fftw_unlock();
  return 0;
}

void setae_numerics_threads_init(void) {
  setae_numerics_init();
  pthread_once(&fftw_once, fftw_setup);
}

void setae_fftw_lock(void) {
  setae_numerics_threads_init();
  pthread_mutex_lock(&fftw_mu);
}

void setae_fftw_unlock(void) { pthread_mutex_unlock(&fftw_mu); }
