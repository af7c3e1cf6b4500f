/* fault.c: the counters and triggers of the private fault-injection sites (util/fault.h). */
#include "util/fault.h"

/* Per thread, so that runs on several threads (setae/sweep.h) share no mutable state: a test arms
 * and counts the sites of the runs on its own thread. */
static _Thread_local long hits[SETAE_FAULT_NSITES];
/* the hit a site fails from, plus one; 0 (every site's initial value): unarmed */
static _Thread_local long armed1[SETAE_FAULT_NSITES];

void setae_fault_arm(setae_fault_site site, long k) {
  if (site >= 0 && site < SETAE_FAULT_NSITES) armed1[site] = k >= 0 ? k + 1 : 0;
}

void setae_fault_reset(void) {
  for (int s = 0; s < SETAE_FAULT_NSITES; s++) {
    hits[s] = 0;
    armed1[s] = 0;
  }
}

long setae_fault_count(setae_fault_site site) {
  return site >= 0 && site < SETAE_FAULT_NSITES ? hits[site] : 0;
}

const char *setae_fault_name(setae_fault_site site) {
  static const char *const names[SETAE_FAULT_NSITES] = {"residual", "root", "jacobian",
                                                        "gsl",      "history", "alloc",
                                                        "krylov"};
  return site >= 0 && site < SETAE_FAULT_NSITES ? names[site] : "?";
}

int setae_fault_fire(setae_fault_site site) {
  const long k = hits[site]++;
  return armed1[site] > 0 && k >= armed1[site] - 1;
}
