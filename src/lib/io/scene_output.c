/* scene_output.c: the [output] and [solver] sections. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* [output]: n integer in [2, SETAE_OUTPUT_N_MAX]; t_stop > 0 optional (NaN when absent). */
int sr_read_output(load_state *st, scene_values *v) {
  const double n_max = SETAE_OUTPUT_N_MAX;
  if (!sr_section_present(st, SEC_OUTPUT) || !sr_require(st, K_N, "")) return 0;
  const char *text = sr_scalar_text(st, K_N);
  if (!text) return 0;
  double n = 0;
  num_status ns = sr_parse_number(text, &n);
  if (ns != NUM_OK || !(n >= 2 && n <= n_max && n == floor(n))) {
    sr_fail(st, ns == NUM_OK ? SETAE_ERR_INVALID : SETAE_ERR_PARSE, st->raw[K_N].line,
            "[output] n: expected an integer >= 2 and <= %d (the cap on output rows), got '%s'",
            SETAE_OUTPUT_N_MAX, text);
    return 0;
  }
  v->n = (size_t)n;
  v->t_stop = NAN;
  return !st->raw[K_T_STOP].line || sr_scalar_number(st, K_T_STOP, RANGE_SCALE, &v->t_stop);
}

/* [solver] (optional): rtol in [1e-14, 1e-2]. */
int sr_read_solver(load_state *st, scene_values *v) {
  if (!sr_section_present(st, SEC_SOLVER) || !st->raw[K_RTOL].line) return 1;
  v->has_rtol = 1;
  return sr_scalar_number(st, K_RTOL, RANGE_RTOL, &v->rtol);
}
