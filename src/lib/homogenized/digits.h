/* digits.h: the digits bound of the homogenized model (issue 18, item 5), shared by the solver
 * (digits_check in solver.c) and the exact Section 2 module (reference/exact.c), so that both
 * refuse with the same rule and the same words. */
#ifndef SETAE_DIGITS_H
#define SETAE_DIGITS_H

#include <stddef.h>

/* delta0 - a^2/(2R), the pressure and the force moments are differences of numbers of the
 * displacement scale D, each with an absolute rounding error ~DBL_EPSILON D, while the pull-off
 * lives on the length L (what = "<name of L> = <value>"). SETAE_OK where DBL_EPSILON D/L <=
 * rtol; else SETAE_ERR_UNSUPPORTED and a one-line message in msg naming the bound, dkey (the
 * key that sets D: delta_max, Q_max, delta00) and lkey (the key that sets L). */
int setae_digits_bound(double D, double L, const char *what, double rtol, const char *dkey,
                       const char *lkey, char *msg, size_t len);

#endif
