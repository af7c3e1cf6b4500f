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

/* [protocol]: type = step-hold-retract (delta_max, or Q_max under force control, t_hold, V > 0)
 * | table (points); control = displacement (default) | force. */
int sr_read_protocol(load_state *st, scene_values *v) {
  static const char *const types[] = {"step-hold-retract", "table"};
  static const char *const controls[] = {"displacement", "force"};
  static const int shr_keys[] = {K_DELTA_MAX, K_Q_MAX, K_T_HOLD, K_V};
  if (!sr_section_present(st, SEC_PROTOCOL) || !sr_require(st, K_PTYPE, "")) return 0;
  int t = sr_choice(st, K_PTYPE, types, 2, "'step-hold-retract' or 'table'");
  if (t < 0) return 0;
  v->table = t == 1;
  if (st->raw[K_CONTROL].line) {
    int c = sr_choice(st, K_CONTROL, controls, 2, "'displacement' or 'force'");
    if (c < 0) return 0;
    v->force = c == 1;
  }
  if (v->table)
    return sr_forbid_any(st, shr_keys, sizeof shr_keys / sizeof shr_keys[0], K_PTYPE) &&
           sr_require(st, K_POINTS, " for type = table") && read_points(st, v);
  if (!sr_forbid(st, K_POINTS, K_PTYPE)) return 0;
  int k_max = v->force ? K_Q_MAX : K_DELTA_MAX;
  int k_other = v->force ? K_DELTA_MAX : K_Q_MAX;
  if (st->raw[k_other].line) {
    if (st->raw[K_CONTROL].line) return sr_forbid(st, k_other, K_CONTROL);
    sr_fail(st, SETAE_ERR_PARSE, st->raw[k_other].line,
            "[protocol] %s: key not used by control = displacement (the default; Q_max needs "
            "control = force)",
            sr_key_desc[k_other].name);
    return 0;
  }
  const char *when = v->force ? " for type = step-hold-retract with control = force"
                              : " for type = step-hold-retract";
  return sr_require(st, k_max, when) && sr_require(st, K_T_HOLD, when) &&
         sr_require(st, K_V, when) && sr_scalar_number(st, k_max, RANGE_SCALE, &v->v_max) &&
         sr_scalar_number(st, K_T_HOLD, RANGE_SCALE, &v->t_hold) &&
         sr_scalar_number(st, K_V, RANGE_SCALE, &v->V);
}
