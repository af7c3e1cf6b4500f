/* summary_kv.c: the key = value lines of the summaries (io/summary_kv.h). */
#include "io/summary_kv.h"

#include <math.h>

void setae_kv(const setae_summary_visitor *f, const char *key, double v) {
  if (f->number) f->number(f->ctx, key, v);
}
void setae_kl(const setae_summary_visitor *f, const char *key, long v) {
  if (f->integer) f->integer(f->ctx, key, v);
}
void setae_ks(const setae_summary_visitor *f, const char *key, const char *v) {
  if (f->text) f->text(f->ctx, key, v);
}

static void file_number(void *ctx, const char *key, double v) {
  if (isnan(v))
    fprintf(ctx, "%s = nan\n", key);
  else
    fprintf(ctx, "%s = %.10g\n", key, v);
}
static void file_integer(void *ctx, const char *key, long v) { fprintf(ctx, "%s = %ld\n", key, v); }
static void file_text(void *ctx, const char *key, const char *v) {
  fprintf(ctx, "%s = %s\n", key, v);
}

setae_summary_visitor setae_kv_file(FILE *f) {
  setae_summary_visitor v = {file_number, file_integer, file_text, f};
  return v;
}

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
