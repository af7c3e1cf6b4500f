/* summary_kv.c: the key = value lines of the summaries (io/summary_kv.h). */
#include "io/summary_kv.h"

#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "scene/scene_impl.h"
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

/* appends ", " or "; " and the clause to buf */
static void add_clause(char *buf, size_t len, int *n, const char *clause) {
  size_t used = strlen(buf);
  if (used + 1 >= len) return;
  snprintf(buf + used, len - used, "%s%s", *n ? "; " : "", clause);
  (*n)++;
}

int setae_validity_notes(const struct setae_scene *sc, double a_m, char *buf, size_t len) {
  if (!buf || !len) return 0;
  buf[0] = 0;
  if (!sc || sc->foundation != SETAE_FOUNDATION_FIBRILLAR || !sc->fib_geom_set) return 0;
  const setae_fibril_array *g = &sc->fib_geom;
  char c[320];
  int n = 0;
  double r = a_m / g->spacing;
  if (r < SETAE_VALID_A_SPACING) { /* NaN: no contact radius, nothing to say */
    snprintf(c, sizeof c,
             "a_m/spacing = %.3g < %g: the contact radius is not >> the pillar spacing (about "
             "%.3g pillars in contact; the homogenized model needs many, paper Section 6)",
             r, SETAE_VALID_A_SPACING, M_PI * a_m * a_m / sc->fib.A_e);
    add_clause(buf, len, &n, c);
  }
  r = g->l / g->b;
  if (r < SETAE_VALID_L_B) {
    snprintf(c, sizeof c,
             "l/b = %.3g < %g: the pillars are not slender (eq. 11's one-dimensional pillar, "
             "lambda_f = pi b^2 (1 - nu^2)/l, is for relatively long pillars, paper Section 3)",
             r, SETAE_VALID_L_B);
    add_clause(buf, len, &n, c);
  }
  r = sc->R / sqrt(sc->fib.A_e / M_PI);
  if (r < SETAE_VALID_R_CELL) { /* NaN for a punch without R: nothing to say */
    snprintf(c, sizeof c,
             "R/sqrt(A_e/pi) = %.3g < %g: the punch is not shallow against the periodic cell "
             "(pillar bending is negligible only for R >> sqrt(A_e/pi), paper Section 6)",
             r, SETAE_VALID_R_CELL);
    add_clause(buf, len, &n, c);
  }
  return n;
}

void setae_kv_validity(const setae_summary_visitor *f, const struct setae_scene *sc, double a_m) {
  char buf[1100];
  if (setae_validity_notes(sc, a_m, buf, sizeof buf)) setae_ks(f, "warning", buf);
}
