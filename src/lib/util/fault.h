/* fault.h: private fault injection, so that tests can make any failure site fail on purpose.
 *
 * Each site counts its hits. A site armed at k fails at its k-th hit (0-based) and at every hit
 * after it, until setae_fault_reset. Failing means what that site's real failure means: an
 * allocation returns NULL, a residual, root or Jacobian function reports an error, a GSL solve
 * reports non-convergence, an edge-history lookup gives NaN. For tests only (production code
 * never arms a site, and an unarmed site costs one
 * increment and one compare). The counters and triggers are thread-local: a site armed on one
 * thread fires only in the runs of that thread, and the counts of one thread are its own. */
#ifndef SETAE_FAULT_H
#define SETAE_FAULT_H

#include <stddef.h>
#include <stdlib.h>

typedef enum {
  SETAE_FAULT_RESIDUAL = 0, /* IDA residual: recoverable error */
  SETAE_FAULT_ROOT,         /* IDA root functions: a NaN value (must become IDA_RTFUNC_FAIL) */
  SETAE_FAULT_JACOBIAN,     /* analytic Jacobian: recoverable error */
  SETAE_FAULT_GSL,          /* GSL root solves: not converged */
  SETAE_FAULT_HISTORY,      /* edge-history lookups: NaN */
  SETAE_FAULT_ALLOC,        /* allocations (setae's own and the SUNDIALS constructors): NULL */
  SETAE_FAULT_KRYLOV,       /* the discrete engine's PCG solves: run with one iteration allowed,
                             * so that SUNDIALS' PCG itself reports its non-convergence */
  SETAE_FAULT_NSITES
} setae_fault_site;

void setae_fault_arm(setae_fault_site site, long k);
void setae_fault_reset(void);
long setae_fault_count(setae_fault_site site);
const char *setae_fault_name(setae_fault_site site);
/* At a site: counts the hit; 1 when the site must fail. */
int setae_fault_fire(setae_fault_site site);

/* Allocation through the ALLOC site. */
static inline void *setae_malloc(size_t n) {
  return setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : malloc(n);
}
static inline void *setae_calloc(size_t n, size_t size) {
  return setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : calloc(n, size);
}
static inline void *setae_realloc(void *p, size_t n) {
  return setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : realloc(p, n);
}

#endif
