/* numerics.c: process-wide set-up of GSL (util/numerics.h). */
#include "util/numerics.h"

#include <gsl/gsl_errno.h>

void setae_numerics_init(void) { gsl_set_error_handler_off(); }
