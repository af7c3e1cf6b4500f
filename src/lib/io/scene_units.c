/* scene_units.c (issue 21): the [units] section of a scene or material file, and the material's
 * modulus E_inf handed to a fibrillar or discrete foundation. The engines are unit-free: a
 * material file's numbers are converted to the scene's units when the file is read, and the
 * scene keeps the unit names for the outputs' labels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

typedef struct {
  const char *name;
  double si;
} unit_info;

static const unit_info lengths[] = {{"m", 1}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6},
                                    {"nm", 1e-9}};
static const unit_info forces[] = {{"N", 1}, {"kN", 1e3}, {"mN", 1e-3}, {"uN", 1e-6},
                                   {"nN", 1e-9}};
static const unit_info times[] = {{"s", 1}, {"ms", 1e-3}, {"us", 1e-6}, {"min", 60},
                                  {"h", 3600}};
static const unit_info stresses[] = {{"Pa", 1},    {"kPa", 1e3},    {"MPa", 1e6},
                                     {"GPa", 1e9}, {"N/m^2", 1},    {"N/mm^2", 1e6},
                                     {"N/um^2", 1e12}};

#define NU(a) (sizeof a / sizeof a[0])

/* key k (present) as one of the n units of tab: its SI factor and name; 0 after a failure */
static int read_unit(load_state *st, int k, const unit_info *tab, size_t n, const char *expected,
                     double *si, char *name, size_t namelen) {
  const char *text = sr_scalar_text(st, k);
  if (!text) return 0;
  for (size_t i = 0; i < n; i++)
    if (!strcmp(text, tab[i].name)) {
      *si = tab[i].si;
      snprintf(name, namelen, "%s", tab[i].name);
      return 1;
    }
  sr_fail(st, SETAE_ERR_PARSE, st->raw[k].line, "[units] %s: expected %s, got '%s'",
          sr_key_desc[k].name, expected, text);
  return 0;
}

/* 1 if a and b (> 0) agree to 1e-12 relative */
static int same(double a, double b) { return fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b)); }

/* See scene_reader.h. */
int sr_read_units(load_state *st, int scene, sr_units *u) {
  memset(u, 0, sizeof *u);
  if (!st->section_line[SEC_UNITS]) return 1;
  u->named = 1;
  if (scene && (!sr_require(st, K_U_LENGTH, " (a scene's [units] names length, force and time)") ||
                !sr_require(st, K_U_FORCE, " (a scene's [units] names length, force and time)") ||
                !sr_require(st, K_U_TIME, " (a scene's [units] names length, force and time)")))
    return 0;
  if (!scene && !sr_require(st, K_U_TIME, " (the unit of tau)")) return 0;
  if (st->raw[K_U_LENGTH].line &&
      !read_unit(st, K_U_LENGTH, lengths, NU(lengths), "m, cm, mm, um or nm", &u->length,
                 u->length_name, sizeof u->length_name))
    return 0;
  if (st->raw[K_U_FORCE].line &&
      !read_unit(st, K_U_FORCE, forces, NU(forces), "N, kN, mN, uN or nN", &u->force,
                 u->force_name, sizeof u->force_name))
    return 0;
  if (!read_unit(st, K_U_TIME, times, NU(times), "s, ms, us, min or h", &u->time, u->time_name,
                 sizeof u->time_name))
    return 0;
  if (st->raw[K_U_STRESS].line &&
      !read_unit(st, K_U_STRESS, stresses, NU(stresses),
                 "Pa, kPa, MPa, GPa, N/m^2, N/mm^2 or N/um^2", &u->stress, u->stress_name,
                 sizeof u->stress_name))
    return 0;
  int k1 = st->raw[K_U_LENGTH].line ? K_U_LENGTH : K_U_FORCE;
  if (!st->raw[K_U_LENGTH].line != !st->raw[K_U_FORCE].line) {
    sr_fail(st, SETAE_ERR_PARSE, st->raw[k1].line,
            "[units] %s: expected length and force together (the stress unit is force/length^2)",
            sr_key_desc[k1].name);
    return 0;
  }
  if (u->length > 0) {
    double derived = u->force / (u->length * u->length);
    if (u->stress > 0 && !same(u->stress, derived)) {
      sr_fail(st, SETAE_ERR_INVALID, st->raw[K_U_STRESS].line,
              "[units] stress: expected force/length^2 = %s/%s^2 = %g Pa (line %d, %d), got '%s' "
              "= %g Pa: the units cannot be made consistent",
              u->force_name, u->length_name, derived, st->raw[K_U_FORCE].line,
              st->raw[K_U_LENGTH].line, u->stress_name, u->stress);
      return 0;
    }
    if (!(u->stress > 0)) {
      u->stress = derived;
      snprintf(u->stress_name, sizeof u->stress_name, "%s/%s^2", u->force_name, u->length_name);
    }
  }
  return 1;
}

/* See scene_reader.h. */
int sr_material_modulus(load_state *st, scene_values *v) {
  if (!(v->mat_E_inf > 0) || !st->raw[K_FTYPE].line) return 1;
  const char *type = st->raw[K_FTYPE].seg[0].text;
  if (strcmp(type, "fibrillar") && strcmp(type, "discrete")) return 1; /* winkler: no E_inf */
  raw_value *rv = &st->raw[K_E_INF];
  if (rv->line) {
    double x = 0;
    if (rv->nseg != 1 || sr_parse_number(rv->seg[0].text, &x) != NUM_OK)
      return 1; /* the foundation's reader reports it */
    if (same(x, v->mat_E_inf)) return 1;
    sr_fail(st, SETAE_ERR_INVALID, rv->line,
            "[foundation] E_inf: '%s' contradicts the material's E_inf = %.10g in the scene's "
            "units (%s): set it in one place, or to the same value",
            rv->seg[0].text, v->mat_E_inf, v->mat_E_where);
    return 0;
  }
  segment *seg = malloc(sizeof *seg);
  char *text = malloc(32);
  if (!seg || !text) {
    free(seg);
    free(text);
    sr_fail(st, SETAE_ERR_NOMEM, -1, "out of memory");
    return 0;
  }
  snprintf(text, 32, "%.17g", v->mat_E_inf);
  seg->text = text;
  seg->line = v->mat_E_line;
  rv->seg = seg;
  rv->nseg = rv->cap = 1;
  rv->line = v->mat_E_line;
  return 1;
}

/* See scene_reader.h. */
double sr_time_si(const char *name) {
  for (size_t i = 0; name && i < NU(times); i++)
    if (!strcmp(name, times[i].name)) return times[i].si;
  return 0;
}
