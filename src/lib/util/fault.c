/* fault.c: the counters and triggers of the private fault-injection sites (util/fault.h). */
#include "util/fault.h"

/* Per thread, so that runs on several threads (setae/sweep.h) share no mutable state: a test arms
 * and counts the sites of the runs on its own thread. */
static _Thread_local long hits[SETAE_FAULT_NSITES];
static _Thread_local long armed[SETAE_FAULT_NSITES] = {-1, -1, -1, -1, -1, -1};

void setae_fault_arm(setae_fault_site site, long k) {
  if (site >= 0 && site < SETAE_FAULT_NSITES) armed[site] = k;
}

void setae_fault_reset(void) {
  for (int s = 0; s < SETAE_FAULT_NSITES; s++) {
    hits[s] = 0;
    armed[s] = -1;
  }
}

long setae_fault_count(setae_fault_site site) {
  return site >= 0 && site < SETAE_FAULT_NSITES ? hits[site] : 0;
}

const char *setae_fault_name(setae_fault_site site) {
  static const char *const names[SETAE_FAULT_NSITES] = {"residual", "root", "jacobian",
                                                        "gsl",      "history", "alloc"};
  return site >= 0 && site < SETAE_FAULT_NSITES ? names[site] : "?";
}

int setae_fault_fire(setae_fault_site site) {
  const long k = hits[site]++;
  return armed[site] >= 0 && k >= armed[site];
}
