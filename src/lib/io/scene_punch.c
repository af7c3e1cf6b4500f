/* scene_punch.c: the [punch] section. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* [punch]: shape = sphere, R > 0. */
int sr_read_punch(load_state *st, scene_values *v) {
  static const char *const shapes[] = {"sphere"};
  return sr_section_present(st, SEC_PUNCH) && sr_require(st, K_SHAPE, "") &&
         sr_choice(st, K_SHAPE, shapes, 1, "'sphere'") >= 0 && sr_require(st, K_R, "") &&
         sr_scalar_number(st, K_R, RANGE_SCALE, &v->R);
}
