/* solver_hooks.h: private test hook, so tests can make the residual fail on purpose. */
#ifndef SETAE_SOLVER_HOOKS_H
#define SETAE_SOLVER_HOOKS_H

#include "setae/solver.h"

/* From time t_fault on, the residual returns NaN (mode 0) or an unrecoverable error (mode 1).
 * NaN or +inf disables the fault. For tests only. */
int setae_solver_set_fault(setae_solver *s, double t_fault, int mode);

#endif
