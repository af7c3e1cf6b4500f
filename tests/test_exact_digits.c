/* test_exact_digits.c: the exact Section 2 module keeps its digits or refuses with the solver's
 * bound (issue 18, round two). Before: at delta00 = 1e12 it returned SETAE_OK with Q_pulloff =
 * +1.6e23 (the cancellation in delta00 Psi - V I - s Psi/(4R), and the scan's last point 1e-12 of
 * the interval before t_end, farther than the minimum). Expected values: the same module at
 * delta00 = 10, the limit of every larger delta00 (the load has relaxed long before the
 * pull-off, which happens at s ~ 2R (dl_max + lag) whatever delta00). */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "setae/error.h"
#include "setae/exact.h"

int main(void) {
  const double g = 9, tau = 1;
  setae_exact_winkler_slp ex = {1, &g, &tau, 0.01, 5, 10, 10, 0.02, 0.06666666667};
  setae_exact_winkler_slp_events ref, ev;
  char msg[600];
  CHECK(setae_exact_winkler_slp_solve(&ex, &ref) == SETAE_OK);
  printf("delta00 10: Q_pulloff %.12g\n", ref.Q_pulloff);
  CHECK(ref.Q_pulloff < 0);
  /* inside the bound at the default rtol 1e-8 (D/L = 5.6e6 at 1e6) */
  const double ds[] = {1e4, 1e6};
  for (int k = 0; k < 2; k++) {
    ex.delta00 = ds[k];
    CHECK(setae_exact_winkler_slp_solve(&ex, &ev) == SETAE_OK);
    printf("delta00 %g: Q_pulloff %.12g\n", ds[k], ev.Q_pulloff);
    CHECK_CLOSE(ev.Q_pulloff, ref.Q_pulloff, 1e-8);
  }
  /* 1e8 at rtol 1e-8: refused; at rtol 1e-6 kept */
  ex.delta00 = 1e8;
  CHECK(setae_exact_winkler_slp_solve_rtol(&ex, 1e-8, &ev, msg, sizeof msg) ==
        SETAE_ERR_UNSUPPORTED);
  CHECK(strstr(msg, "the bound") != NULL);
  CHECK(setae_exact_winkler_slp_solve_rtol(&ex, 1e-6, &ev, msg, sizeof msg) == SETAE_OK);
  printf("delta00 1e8 at rtol 1e-6: Q_pulloff %.12g\n", ev.Q_pulloff);
  CHECK_CLOSE(ev.Q_pulloff, ref.Q_pulloff, 1e-6);
  /* the case: refused at any rtol, with the solver's words, never +1.6e23 */
  ex.delta00 = 1e12;
  const double rt[] = {1e-8, 1e-2};
  for (int k = 0; k < 2; k++) {
    msg[0] = 0;
    const int st = setae_exact_winkler_slp_solve_rtol(&ex, rt[k], &ev, msg, sizeof msg);
    printf("delta00 1e12 rtol %g: %s: %s\n", rt[k], setae_strerror(st), msg);
    CHECK(st == SETAE_ERR_UNSUPPORTED);
    CHECK(strstr(msg, "DBL_EPSILON D/L") != NULL && strstr(msg, "the bound") != NULL);
  }
  CHECK(setae_exact_winkler_slp_solve(&ex, &ev) == SETAE_ERR_UNSUPPORTED);
  /* a NULL message is allowed */
  CHECK(setae_exact_winkler_slp_solve_rtol(&ex, 1e-2, &ev, NULL, 0) == SETAE_ERR_UNSUPPORTED);
  CHECK_DONE();
}
