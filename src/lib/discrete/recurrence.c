/* recurrence.c: placeholder until the recurrence integrator lands. */
#include <stdio.h>

#include "discrete/engine_impl.h"
#include "setae/error.h"

int dsolve_recurrence(setae_discrete *d, const double *t_out, size_t n_out) {
  (void)t_out;
  (void)n_out;
  snprintf(d->msg, sizeof d->msg, "the recurrence integrator is not built yet");
  return SETAE_ERR_UNSUPPORTED;
}
