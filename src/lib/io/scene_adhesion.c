/* scene_adhesion.c: the [adhesion] section: the law and its constants. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* Of the present keys among keys[0..n-1], the one on the second-earliest line fails with "key not
 * used when FIRST is given (line L)". Returns the only present key, or -1 (none, or the failure). */
static int exactly_one(load_state *st, const int keys[], size_t n) {
  int first = sr_first_present(st, keys, n);
  if (first < 0) return -1;
  int rest[4], m = 0;
  for (size_t i = 0; i < n && m < 4; i++)
    if (keys[i] != first) rest[m++] = keys[i];
  int second = sr_first_present(st, rest, (size_t)m);
  if (second < 0) return first;
  sr_fail(st, SETAE_ERR_PARSE, st->raw[second].line,
          "[adhesion] %s: key not used when %s is given (line %d)", sr_key_desc[second].name,
          sr_key_desc[first].name, st->raw[first].line);
  return -1;
}

/* P_c on a homogenized foundation: an error at P_c. Returns 1 if P_c is absent. */
static int no_pillar_force(load_state *st) {
  if (!st->raw[K_P_C_FORCE].line) return 1;
  const char *text = sr_scalar_text(st, K_P_C_FORCE);
  if (!text) return 0;
  sr_fail(st, SETAE_ERR_PARSE, st->raw[K_P_C_FORCE].line,
          "[adhesion] P_c: expected p_c (a pressure) with type = %s (the critical pillar force "
          "P_c needs [foundation] type = discrete), got '%s'",
          st->raw[K_FTYPE].seg[0].text, text);
  return 0;
}

/* issue 21: the Gc form's b is the pillar radius; when the foundation gives the pillar geometry
 * its b is the same quantity, so the two must agree (to 1e-12 relative, as a material file's
 * E_inf must agree with [foundation] E_inf). Returns 1 if they do or the foundation has no b. */
static int same_pillar_radius(load_state *st, const scene_values *v) {
  if (!st->raw[K_B].line || !(v->fib.b > 0)) return 1; /* c0bar: no pillar radius given */
  double a = v->b_adh, b = v->fib.b;
  if (fabs(a - b) <= 1e-12 * fmax(fabs(a), fabs(b))) return 1;
  sr_fail(st, SETAE_ERR_INVALID, st->raw[K_B_ADH].line,
          "[adhesion] b: expected the pillar radius of [foundation] b = %s (line %d), got '%s' "
          "(the same quantity: give it once in [foundation], or the same number here)",
          st->raw[K_B].seg[0].text, st->raw[K_B].line, st->raw[K_B_ADH].seg[0].text);
  return 0;
}

/* law = pc or schapery on a discrete array: exactly one of p_c [pressure; P_c = p_c A_e], P_c
 * [force] and, for schapery only, Gc [energy/area; Kendall's P_c = sqrt(8 pi E_inf Gc b^3) with
 * the pillar radius b of the foundation]. The homogenized Gc form's b and chi are refused. */
static int read_discrete_law(load_state *st, scene_values *v, int schapery) {
  static const int homog_keys[] = {K_B_ADH, K_CHI};
  static const int pc_keys[] = {K_P_C, K_P_C_FORCE, K_GC};
  static const int gc_keys[] = {K_GC, K_B_ADH, K_CHI}; /* not used by law = pc */
  if (!schapery && !sr_forbid_any(st, gc_keys, 3, K_LAW)) return 0;
  int h = sr_first_present(st, homog_keys, 2);
  if (h >= 0) {
    sr_fail(st, SETAE_ERR_PARSE, st->raw[h].line,
            "[adhesion] %s: key not used by type = discrete (Gc is then Kendall's: the foundation "
            "gives the pillar radius b, and chi is not needed)",
            sr_key_desc[h].name);
    return 0;
  }
  int k = exactly_one(st, pc_keys, schapery ? 3 : 2);
  if (st->status != SETAE_OK) return 0;
  if (k < 0) {
    sr_fail(st, SETAE_ERR_PARSE, st->section_line[SEC_ADHESION],
            "[adhesion] p_c: missing required key for law = %s (or P_c%s)",
            schapery ? "schapery" : "pc", schapery ? ", or Gc" : "");
    return 0;
  }
  if (k == K_P_C) return sr_scalar_number(st, K_P_C, RANGE_SCALE, &v->p_c);
  if (k == K_P_C_FORCE) {
    v->force_form = 1;
    return sr_scalar_number(st, K_P_C_FORCE, RANGE_SCALE, &v->P_c);
  }
  v->kendall = 1;
  return sr_scalar_number(st, K_GC, RANGE_SCALE, &v->Gc);
}

/* The law: law = none | slp (dl_max >= 0) | pc (p_c > 0) | schapery (p_c > 0, or Gc > 0,
 * b > 0 and chi > 0 [length^2] instead of p_c; the Gc form needs the fibrillar foundation). On a
 * discrete foundation pc and schapery take the pillar-force forms too (read_discrete_law). */
static int read_law(load_state *st, scene_values *v) {
  static const char *const laws[] = {"none", "slp", "pc", "schapery"};
  static const setae_adhesion_law law_ids[] = {SETAE_ADHESION_NONE, SETAE_ADHESION_SLP,
                                               SETAE_ADHESION_PC, SETAE_ADHESION_SCHAPERY};
  static const int all_keys[] = {K_DL_MAX, K_P_C, K_GC, K_B_ADH, K_CHI, K_P_C_FORCE};
  static const int pc_keys[] = {K_DL_MAX, K_GC, K_B_ADH, K_CHI}; /* not used by law = pc */
  static const int gc_keys[] = {K_GC, K_B_ADH, K_CHI};
  const size_t n_gc = sizeof gc_keys / sizeof gc_keys[0];
  if (!sr_section_present(st, SEC_ADHESION) || !sr_require(st, K_LAW, "")) return 0;
  int l = sr_choice(st, K_LAW, laws, 4, "'none', 'slp', 'pc' or 'schapery'");
  if (l < 0) return 0;
  v->law = law_ids[l];
  switch (v->law) {
  case SETAE_ADHESION_NONE:
    return sr_forbid_any(st, all_keys, sizeof all_keys / sizeof all_keys[0], K_LAW);
  case SETAE_ADHESION_SLP:
    return sr_forbid_any(st, all_keys + 1, sizeof all_keys / sizeof all_keys[0] - 1, K_LAW) &&
           sr_require(st, K_DL_MAX, " for law = slp") &&
           sr_scalar_number(st, K_DL_MAX, RANGE_SCALE0, &v->dl_max);
  case SETAE_ADHESION_PC:
    if (v->discrete) return sr_forbid(st, K_DL_MAX, K_LAW) && read_discrete_law(st, v, 0);
    return sr_forbid_any(st, pc_keys, sizeof pc_keys / sizeof pc_keys[0], K_LAW) &&
           no_pillar_force(st) && sr_require(st, K_P_C, " for law = pc") &&
           sr_scalar_number(st, K_P_C, RANGE_SCALE, &v->p_c);
  case SETAE_ADHESION_SCHAPERY: break;
  }
  if (!sr_forbid(st, K_DL_MAX, K_LAW)) return 0;
  if (v->discrete) return read_discrete_law(st, v, 1);
  if (!no_pillar_force(st)) return 0;
  /* p_c and Gc, b, chi exclude each other: whichever comes second is the one in error */
  int g = sr_first_present(st, gc_keys, n_gc);
  int pcline = st->raw[K_P_C].line;
  if (pcline && g >= 0) {
    if (st->raw[g].line < pcline)
      sr_fail(st, SETAE_ERR_PARSE, pcline,
              "[adhesion] p_c: key not used when Gc, b or chi is given (%s on line %d)",
              sr_key_desc[g].name, st->raw[g].line);
    else /* g is the earliest of Gc, b, chi, and all of them come after p_c */
      sr_fail(st, SETAE_ERR_PARSE, st->raw[g].line,
              "[adhesion] %s: key not used when p_c is given (line %d)", sr_key_desc[g].name,
              pcline);
    return 0;
  }
  if (pcline) return sr_scalar_number(st, K_P_C, RANGE_SCALE, &v->p_c);
  if (g < 0) {
    sr_fail(st, SETAE_ERR_PARSE, st->section_line[SEC_ADHESION],
            "[adhesion] p_c: missing required key for law = schapery (or Gc, b and chi)");
    return 0;
  }
  const char *when = " for law = schapery (unless p_c is given)";
  /* b may be left to the foundation's pillar geometry (the same radius, same_pillar_radius) */
  int b_given = st->raw[K_B_ADH].line != 0;
  if (!sr_require(st, K_GC, when) || (!st->raw[K_B].line && !sr_require(st, K_B_ADH, when)) ||
      !sr_require(st, K_CHI, when))
    return 0;
  if (!v->fibrillar) {
    const char *text = sr_scalar_text(st, K_GC);
    if (!text) return 0;
    sr_fail(st, SETAE_ERR_PARSE, st->raw[K_GC].line,
            "[adhesion] Gc: expected p_c with a Winkler foundation (Gc, b and chi need E_inf: use "
            "type = fibrillar), got '%s'",
            text);
    return 0;
  }
  v->gc_form = 1;
  if (!b_given) v->b_adh = v->fib.b;
  return sr_scalar_number(st, K_GC, RANGE_SCALE, &v->Gc) &&
         (!b_given || sr_scalar_number(st, K_B_ADH, RANGE_SCALE, &v->b_adh)) &&
         sr_scalar_number(st, K_CHI, RANGE_SCALE, &v->chi) && (!b_given || same_pillar_radius(st, v));
}

/* [adhesion] seed: an integer in [0, SETAE_STRENGTH_SEED_MAX] (0 when absent). */
static int read_seed(load_state *st, scene_values *v) {
  v->strength_seed = 0;
  if (!st->raw[K_STRENGTH_SEED].line) return 1;
  const char *text = sr_scalar_text(st, K_STRENGTH_SEED);
  double x = 0;
  if (!text) return 0;
  if (sr_parse_number(text, &x) != NUM_OK || !(x >= 0 && x <= SETAE_STRENGTH_SEED_MAX) ||
      x != floor(x)) {
    sr_fail(st, SETAE_ERR_PARSE, st->raw[K_STRENGTH_SEED].line,
            "[adhesion] seed: expected an integer in [0, 4294967295], got '%s'", text);
    return 0;
  }
  v->strength_seed = (unsigned long)x;
  return 1;
}

/* [adhesion] strength = uniform | weibull (m > 0) | lognormal | normal (cv >= 0), seed: the
 * pillars' strength statistics (scene.h, setae_scene_set_strength). The shape of the law is
 * required, the other law's shape refused; uniform takes neither and no seed; m, cv and seed
 * without strength are refused. Whether the foundation and the law have a strength to scatter is
 * setae_scene_check's (reported at strength). */
static int read_strength(load_state *st, scene_values *v) {
  static const char *const names[] = {"uniform", "weibull", "lognormal", "normal"};
  static const setae_strength_law ids[] = {SETAE_STRENGTH_UNIFORM, SETAE_STRENGTH_WEIBULL,
                                           SETAE_STRENGTH_LOGNORMAL, SETAE_STRENGTH_NORMAL};
  static const int shape_keys[] = {K_STRENGTH_M, K_STRENGTH_CV, K_STRENGTH_SEED};
  v->strength = SETAE_STRENGTH_UNIFORM;
  v->strength_shape = NAN;
  if (!st->raw[K_STRENGTH].line) {
    int k = sr_first_present(st, shape_keys, 3);
    if (k < 0) return 1;
    sr_fail(st, SETAE_ERR_PARSE, st->raw[k].line,
            "[adhesion] %s: key not used without strength = weibull, lognormal or normal",
            sr_key_desc[k].name);
    return 0;
  }
  int l = sr_choice(st, K_STRENGTH, names, 4, "'uniform', 'weibull', 'lognormal' or 'normal'");
  if (l < 0) return 0;
  v->strength = ids[l];
  switch (v->strength) {
  case SETAE_STRENGTH_UNIFORM: return sr_forbid_any(st, shape_keys, 3, K_STRENGTH);
  case SETAE_STRENGTH_WEIBULL:
    return sr_forbid(st, K_STRENGTH_CV, K_STRENGTH) &&
           sr_require(st, K_STRENGTH_M, " for strength = weibull (the Weibull modulus)") &&
           sr_scalar_number(st, K_STRENGTH_M, RANGE_POSITIVE, &v->strength_shape) &&
           read_seed(st, v);
  case SETAE_STRENGTH_LOGNORMAL:
  case SETAE_STRENGTH_NORMAL:
    return sr_forbid(st, K_STRENGTH_M, K_STRENGTH) &&
           sr_require(st, K_STRENGTH_CV,
                      v->strength == SETAE_STRENGTH_NORMAL
                          ? " for strength = normal (the coefficient of variation)"
                          : " for strength = lognormal (the coefficient of variation)") &&
           sr_scalar_number(st, K_STRENGTH_CV, RANGE_WEIGHT, &v->strength_shape) &&
           read_seed(st, v);
  }
  return 0;
}

/* [adhesion]: the law and its constants, then the strength statistics. */
int sr_read_adhesion(load_state *st, scene_values *v) {
  return read_law(st, v) && read_strength(st, v);
}
