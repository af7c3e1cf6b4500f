/* numerics.h: process-wide set-up of the numerical libraries setae calls (private). */
#ifndef SETAE_NUMERICS_H
#define SETAE_NUMERICS_H

/* Turns GSL's default error handler (which aborts the process) off, so that every GSL failure
 * comes back as a status that setae checks. Idempotent; called by every public entry point that
 * may reach GSL (material creation, solver and reference runs, the exact solution). */
void setae_numerics_init(void);

#endif
