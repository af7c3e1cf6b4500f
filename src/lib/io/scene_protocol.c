/* scene_protocol.c: the [protocol] section: step-hold-retract or a table of points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"
#include "setae/protocol.h"
#include "util/grow.h"

/* Records the line of the point about to be appended to v->pt (v->pline[v->pt.n] = line). */
static int push_line(load_state *st, scene_values *v, int line) {
  int *p = setae_grow(v->pline, &v->pline_cap, v->pt.n, sizeof *p);
  if (!p) {
    sr_fail(st, SETAE_ERR_NOMEM, line, "out of memory");
    return 0;
  }
  v->pline = p;
  v->pline[v->pt.n] = line;
  return 1;
}

/* points = t:delta, ... (t:Q under force control): at least 2 pairs, t_0 = 0, t increasing by
 * resolvable steps (setae_protocol_min_step) up to SETAE_SCALE_MAX, values 0 or of magnitude in
 * the scale range; a force table starts at Q >= 0. */
static int read_points(load_state *st, scene_values *v) {
  const char *pair = v->force ? "t:Q" : "t:delta";
  list_iter it = {&st->raw[K_POINTS], 0, NULL};
  char item[256];
  int line = 0;
  while (sr_list_next(&it, item, sizeof item, &line)) {
    char *colon = strchr(item, ':');
    double t = 0, d = 0;
    num_status a = NUM_MALFORMED, b = NUM_MALFORMED;
    if (colon) {
      *colon = '\0';
      a = sr_parse_number(item, &t);
      b = sr_parse_number(colon + 1, &d);
      *colon = ':';
    }
    if (a != NUM_OK || b != NUM_OK) {
      int nonfinite =
          (a == NUM_NONFINITE && b != NUM_MALFORMED) || (b == NUM_NONFINITE && a != NUM_MALFORMED);
      sr_fail(st, SETAE_ERR_PARSE, line,
              "[protocol] points: expected a pair %s of %snumbers, got '%s'", pair,
              nonfinite ? "finite " : "", item);
      return 0;
    }
    if (v->pt.n == 0 && t != 0) {
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[protocol] points: expected the first time to be 0, got '%s'", item);
      return 0;
    }
    if (v->pt.n == 0 && v->force && d < 0) {
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[protocol] points: expected a force table that starts at Q >= 0, got '%s'", item);
      return 0;
    }
    if (v->pt.n > 0 && !(t - v->pt.v[v->pt.n - 1] >= setae_protocol_min_step(t))) {
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[protocol] points: expected times strictly increasing, by steps the integrator "
              "can resolve, t - t_prev >= max(" SR_MIN
              ", " SR_XSTR(SETAE_TABLE_STEP_REL) " t) (after t = %.17g), got '%s'",
              v->pt.v[v->pt.n - 1], item);
      return 0;
    }
    if (!(t <= SETAE_SCALE_MAX) || !sr_in_scale0(d)) {
      sr_fail(st, SETAE_ERR_INVALID, line,
              "[protocol] points: expected times <= " SR_MAX
              " and values 0 or of magnitude in [" SR_MIN ", " SR_MAX "], got '%s'",
              item);
      return 0;
    }
    if (!push_line(st, v, line) || !sr_dvec_push(st, &v->pt, t) || !sr_dvec_push(st, &v->pd, d))
      return 0;
  }
  if (v->pt.n < 2) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[K_POINTS].line,
            "[protocol] points: expected at least 2 pairs %s, got %zu", pair, v->pt.n);
    return 0;
  }
  return 1;
}

/* The number of cycles: an integer from 1 to SETAE_CYCLES_MAX. */
static int read_cycles(load_state *st, scene_values *v) {
  const char *text = sr_scalar_text(st, K_CYCLES);
  if (!text) return 0;
  double c = NAN;
  num_status a = sr_parse_number(text, &c);
  if (a != NUM_OK || !(c >= 1 && c <= SETAE_CYCLES_MAX) || c != floor(c)) {
    sr_fail(st, a == NUM_OK ? SETAE_ERR_INVALID : SETAE_ERR_PARSE, st->raw[K_CYCLES].line,
            "[protocol] cycles: expected an integer from 1 to " SR_XSTR(SETAE_CYCLES_MAX)
            ", got '%s'",
            text);
    return 0;
  }
  v->cycles = (size_t)c;
  return 1;
}

/* A phase's duration (key k): of magnitude in the scale range, so no phase has zero length. */
static int read_phase(load_state *st, int k, double *out) {
  const char *text = sr_scalar_text(st, k);
  if (!text) return 0;
  double x = NAN;
  if (sr_parse_number(text, &x) == NUM_OK && x == 0) {
    sr_fail(st, SETAE_ERR_INVALID, st->raw[k].line,
            "[protocol] %s: expected a phase of nonzero length (a duration in [" SR_MIN ", " SR_MAX
            "]), got '%s'",
            sr_key_desc[k].name, text);
    return 0;
  }
  return sr_scalar_number(st, k, RANGE_SCALE, out);
}

/* The peak key of the other control (Q_max under displacement control, delta_max under force
 * control) is refused: naming the control line when there is one, else the default. 1 when
 * absent. */
static int forbid_other_max(load_state *st, int k_other) {
  if (!st->raw[k_other].line) return 1;
  if (st->raw[K_CONTROL].line) return sr_forbid(st, k_other, K_CONTROL);
  sr_fail(st, SETAE_ERR_PARSE, st->raw[k_other].line,
          "[protocol] %s: key not used by control = displacement (the default; Q_max needs "
          "control = force)",
          sr_key_desc[k_other].name);
  return 0;
}

/* type = cyclic (issue 22): cycles, delta_max (Q_max), and either V, t_hold, t_rest (force
 * control: also t_approach) or frequency and shares = approach, hold, retract, rest (fractions of
 * the period 1/frequency, each > 0, summing to 1; displacement control with delta_min only);
 * delta_min optional under displacement control (retraction to it, else to full detachment). */
static int read_cyclic(load_state *st, scene_values *v) {
  int k_max = v->force ? K_Q_MAX : K_DELTA_MAX;
  int k_other = v->force ? K_DELTA_MAX : K_Q_MAX;
  const char *when = v->force ? " for type = cyclic with control = force" : " for type = cyclic";
  v->cyclic = 1;
  v->delta_min = v->t_retract = v->t_approach = v->V = NAN;
  /* t_stop would end each cycle, not the train */
  if (!sr_forbid(st, K_POINTS, K_PTYPE) || !sr_forbid(st, K_T_STOP, K_PTYPE) ||
      !sr_require(st, K_CYCLES, when) || !read_cycles(st, v))
    return 0;
  if (!forbid_other_max(st, k_other)) return 0;
  if (!sr_require(st, k_max, when) || !sr_scalar_number(st, k_max, RANGE_SCALE, &v->v_max))
    return 0;
  if (st->raw[K_DELTA_MIN].line) {
    if (v->force) return sr_forbid(st, K_DELTA_MIN, K_CONTROL);
    if (!sr_scalar_number(st, K_DELTA_MIN, RANGE_OFFSET, &v->delta_min)) return 0;
    if (!(v->delta_min < v->v_max)) {
      sr_fail(st, SETAE_ERR_INVALID, st->raw[K_DELTA_MIN].line,
              "[protocol] delta_min: expected a value below delta_max = %.17g, got %.17g",
              v->v_max, v->delta_min);
      return 0;
    }
  }
  double d0 = isnan(v->delta_min) ? 0.0 : v->delta_min;
  if (st->raw[K_FREQUENCY].line) {
    static const int per_keys[] = {K_V, K_T_HOLD, K_T_REST, K_T_APPROACH};
    if (!sr_forbid_any(st, per_keys, sizeof per_keys / sizeof per_keys[0], K_FREQUENCY))
      return 0;
    if (v->force) return sr_forbid(st, K_FREQUENCY, K_CONTROL);
    if (isnan(v->delta_min)) {
      sr_fail(st, SETAE_ERR_PARSE, st->raw[K_FREQUENCY].line,
              "[protocol] frequency: expected delta_min too (a cycle of fixed period retracts to "
              "delta_min; without it give V, t_hold and t_rest)");
      return 0;
    }
    double f = NAN;
    dvec sh = {0};
    int ok = sr_scalar_number(st, K_FREQUENCY, RANGE_SCALE, &f) &&
             sr_require(st, K_SHARES, " with frequency") &&
             sr_number_list(st, K_SHARES, RANGE_ANY, &sh);
    double sum = 0;
    int pos = 1;
    for (size_t k = 0; ok && k < sh.n; k++) {
      sum += sh.v[k];
      pos &= sh.v[k] > 0;
    }
    if (ok && (sh.n != 4 || !pos || !(fabs(sum - 1) <= 1e-9))) {
      sr_fail(st, SETAE_ERR_INVALID, st->raw[K_SHARES].line,
              "[protocol] shares: expected 4 fractions approach, hold, retract, rest of the period, "
              "each > 0, summing to 1, got %zu summing to %.17g",
              sh.n, sum);
      ok = 0;
    }
    if (ok) {
      double T = 1 / f;
      v->t_approach = sh.v[0] * T;
      v->t_hold = sh.v[1] * T;
      v->t_retract = sh.v[2] * T;
      v->t_rest = sh.v[3] * T;
    }
    free(sh.v);
    return ok;
  }
  if (!sr_forbid(st, K_SHARES, K_PTYPE)) return 0;
  if (!sr_require(st, K_V, when) || !sr_require(st, K_T_HOLD, when) ||
      !sr_require(st, K_T_REST, when) || !sr_scalar_number(st, K_V, RANGE_SCALE, &v->V) ||
      !read_phase(st, K_T_HOLD, &v->t_hold) || !read_phase(st, K_T_REST, &v->t_rest))
    return 0;
  if (v->force) {
    if (!sr_require(st, K_T_APPROACH, when) || !read_phase(st, K_T_APPROACH, &v->t_approach))
      return 0;
  } else {
    if (st->raw[K_T_APPROACH].line) {
      sr_fail(st, SETAE_ERR_PARSE, st->raw[K_T_APPROACH].line,
              "[protocol] t_approach: key not used by control = displacement (the approach runs "
              "at V; t_approach is the force ramp's duration under control = force)");
      return 0;
    }
    v->t_approach = (v->v_max - d0) / v->V;
    if (!isnan(v->delta_min)) {
      v->t_retract = (v->v_max - v->delta_min) / v->V;
      v->V = NAN;
    }
  }
  return 1;
}

/* [protocol]: type = step-hold-retract (delta_max, or Q_max under force control, t_hold, V > 0)
 * | table (points); control = displacement (default) | force. */
int sr_read_protocol(load_state *st, scene_values *v) {
  static const char *const types[] = {"step-hold-retract", "table", "cyclic"};
  static const int cyc_keys[] = {K_CYCLES, K_DELTA_MIN, K_T_REST, K_T_APPROACH, K_FREQUENCY,
                                 K_SHARES};
  static const char *const controls[] = {"displacement", "force"};
  static const int shr_keys[] = {K_DELTA_MAX, K_Q_MAX, K_T_HOLD, K_V};
  if (!sr_section_present(st, SEC_PROTOCOL) || !sr_require(st, K_PTYPE, "")) return 0;
  int t = sr_choice(st, K_PTYPE, types, 3, "'step-hold-retract', 'table' or 'cyclic'");
  if (t < 0) return 0;
  v->table = t == 1;
  if (st->raw[K_CONTROL].line) {
    int c = sr_choice(st, K_CONTROL, controls, 2, "'displacement' or 'force'");
    if (c < 0) return 0;
    v->force = c == 1;
  }
  if (t == 2) return read_cyclic(st, v);
  if (!sr_forbid_any(st, cyc_keys, sizeof cyc_keys / sizeof cyc_keys[0], K_PTYPE)) return 0;
  if (v->table)
    return sr_forbid_any(st, shr_keys, sizeof shr_keys / sizeof shr_keys[0], K_PTYPE) &&
           sr_require(st, K_POINTS, " for type = table") && read_points(st, v);
  if (!sr_forbid(st, K_POINTS, K_PTYPE)) return 0;
  int k_max = v->force ? K_Q_MAX : K_DELTA_MAX;
  int k_other = v->force ? K_DELTA_MAX : K_Q_MAX;
  if (!forbid_other_max(st, k_other)) return 0;
  const char *when = v->force ? " for type = step-hold-retract with control = force"
                              : " for type = step-hold-retract";
  return sr_require(st, k_max, when) && sr_require(st, K_T_HOLD, when) &&
         sr_require(st, K_V, when) && sr_scalar_number(st, k_max, RANGE_SCALE, &v->v_max) &&
         sr_scalar_number(st, K_T_HOLD, RANGE_SCALE, &v->t_hold) &&
         sr_scalar_number(st, K_V, RANGE_SCALE, &v->V);
}
