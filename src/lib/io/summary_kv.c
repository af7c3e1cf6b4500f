/* summary_kv.c: the key = value lines of the summaries (io/summary_kv.h). */
#include "io/summary_kv.h"

#include <math.h>
#include <stdio.h>

#include "setae/scene.h"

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

void setae_kv_units(const setae_summary_visitor *f, const struct setae_scene *sc) {
  const char *L, *F, *T;
  if (!setae_scene_units(sc, &L, &F, &T)) return;
  char stress[40];
  snprintf(stress, sizeof stress, "%s/%s^2", F, L);
  setae_ks(f, "unit_length", L);
  setae_ks(f, "unit_force", F);
  setae_ks(f, "unit_time", T);
  setae_ks(f, "unit_stress", stress);
}
