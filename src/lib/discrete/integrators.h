/* integrators.h: the discrete engine's three time integrators, which engine.c dispatches to
 * (run_once) and which call down to events.h, linsys.c and problem.c, never back to engine.c:
 * the full-coupling IDA engine (ida_engine.c), the exponential recurrence (recurrence.c) and the
 * reduced engine, exact between events (reduced.c). */
#ifndef SETAE_DISCRETE_INTEGRATORS_H
#define SETAE_DISCRETE_INTEGRATORS_H

#include <stddef.h>

#include "discrete/engine_impl.h"

/* One integration of the problem d->pb into d->res with output times t_out[n_out] (sorted) and
 * the pillar times; returns a status and leaves a message in d->msg. */
int dsolve_ida(setae_discrete *d, const double *t_out, size_t n_out);
int dsolve_recurrence(setae_discrete *d, const double *t_out, size_t n_out);
int dsolve_reduced(setae_discrete *d, const double *t_out, size_t n_out);
/* 1 when the reduced engine takes a material of m Prony terms h_i, theta_i (at most 64, every
 * h_i and theta_i positive); else 0 with the one-line reason in why (n bytes; why may be NULL).
 * AUTO's one rule: run_once asks it of the problem's (merged) terms, the estimate of the
 * scene's. */
int dreduced_applies(size_t m, const double *h, const double *theta, char *why, size_t n);

#endif
