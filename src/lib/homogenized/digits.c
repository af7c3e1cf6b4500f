/* digits.c: the digits bound (digits.h). */
#include "homogenized/digits.h"

#include <float.h>
#include <stdio.h>

#include "setae/error.h"

int setae_digits_bound(double D, double L, const char *what, double rtol, const char *dkey,
                       const char *lkey, char *msg, size_t len) {
  const double lim = rtol / DBL_EPSILON; /* the largest D/L kept to rtol */
  if (D / L <= lim) return SETAE_OK;
  snprintf(msg, len,
           "the displacement scale D = %.3g is %.3g times %s: delta0 - a^2/(2R), the pressure "
           "and the force moments are differences of numbers of size D, which keep only "
           "DBL_EPSILON D/L = %.3g of the pull-off's scale, above rtol = %.3g (the bound: D/L <= "
           "rtol/DBL_EPSILON = %.3g, D <= %.3g): reduce %s, enlarge %s, or loosen rtol",
           D, D / L, what, DBL_EPSILON * D / L, rtol, lim, lim * L, dkey, lkey);
  return SETAE_ERR_UNSUPPORTED;
}
