/* summary_kv.c: the key = value lines of the summaries (io/summary_kv.h). */
#include "io/summary_kv.h"

#include <math.h>

void setae_kv(FILE *f, const char *key, double v) {
  if (isnan(v))
    fprintf(f, "%s = nan\n", key);
  else
    fprintf(f, "%s = %.10g\n", key, v);
}

void setae_kl(FILE *f, const char *key, long v) { fprintf(f, "%s = %ld\n", key, v); }

double setae_tau_R_of(const setae_material *m) {
  size_t n = setae_material_nterms(m);
  const double *g = setae_material_g(m), *tau = setae_material_tau(m);
  double a = 0, b = 0;
  for (size_t i = 0; i < n; i++) {
    a += g[i] * tau[i];
    b += g[i];
  }
  return b > 0 ? a / b : NAN;
}
