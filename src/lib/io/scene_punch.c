/* scene_punch.c: the [punch] section: the shape, its constants and the centre offset. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"

/* [punch]: shape = sphere (R > 0) | flat (radius_p > 0) | cone (half_angle strictly inside
 * (0, pi/2) [rad]) | power (n > 0, R > 0); x0, y0 optional (0 or of magnitude in the scale range,
 * default 0), for every shape. The keys of another shape are errors. Whether the foundation can
 * take the punch (the homogenized model: a sphere at the origin) is setae_scene_check's. */
int sr_read_punch(load_state *st, scene_values *v) {
  static const char *const shapes[] = {"sphere", "flat", "cone", "power"};
  static const setae_punch_shape ids[] = {SETAE_PUNCH_SPHERE, SETAE_PUNCH_FLAT, SETAE_PUNCH_CONE,
                                          SETAE_PUNCH_POWER};
  /* the keys each shape uses, then those it does not */
  static const int used[4][2] = {{K_R, -1}, {K_RADIUS_P, -1}, {K_HALF_ANGLE, -1},
                                 {K_N_POWER, K_R}};
  static const int unused[4][3] = {{K_RADIUS_P, K_HALF_ANGLE, K_N_POWER},
                                   {K_R, K_HALF_ANGLE, K_N_POWER},
                                   {K_R, K_RADIUS_P, K_N_POWER},
                                   {K_RADIUS_P, K_HALF_ANGLE, -1}};
  static const range ranges[4][2] = {{RANGE_SCALE, RANGE_ANY},
                                     {RANGE_SCALE, RANGE_ANY},
                                     {RANGE_HALF_ANGLE, RANGE_ANY},
                                     {RANGE_POSITIVE, RANGE_SCALE}};
  static const char *const when[4] = {" for shape = sphere", " for shape = flat",
                                      " for shape = cone", " for shape = power"};
  if (!sr_section_present(st, SEC_PUNCH) || !sr_require(st, K_SHAPE, "")) return 0;
  int s = sr_choice(st, K_SHAPE, shapes, 4, "'sphere', 'flat', 'cone' or 'power'");
  if (s < 0) return 0;
  v->punch = (setae_punch){ids[s], NAN, NAN, NAN, NAN, 0, 0};
  size_t n_unused = unused[s][2] < 0 ? 2 : 3;
  if (!sr_forbid_any(st, unused[s], n_unused, K_SHAPE)) return 0;
  for (int i = 0; i < 2 && used[s][i] >= 0; i++)
    if (!sr_require(st, used[s][i], when[s])) return 0;
  for (int i = 0; i < 2 && used[s][i] >= 0; i++) {
    int k = used[s][i];
    double *out = k == K_R ? &v->punch.R
                : k == K_RADIUS_P ? &v->punch.radius_p
                : k == K_HALF_ANGLE ? &v->punch.half_angle
                                    : &v->punch.n;
    if (!sr_scalar_number(st, k, ranges[s][i], out)) return 0;
  }
  if (!((!st->raw[K_X0].line || sr_scalar_number(st, K_X0, RANGE_OFFSET, &v->punch.x0)) &&
        (!st->raw[K_Y0].line || sr_scalar_number(st, K_Y0, RANGE_OFFSET, &v->punch.y0))))
    return 0;
  /* tilt_x, tilt_y (issue 20): the face's slopes, |tilt| <= SETAE_PUNCH_TILT_MAX */
  static const int tilts[2] = {K_TILT_X, K_TILT_Y};
  double *outs[2] = {&v->tilt_x, &v->tilt_y};
  for (int i = 0; i < 2; i++) {
    *outs[i] = 0;
    int k = tilts[i];
    if (!st->raw[k].line) continue;
    if (!sr_scalar_number(st, k, RANGE_ANY, outs[i])) return 0;
    if (!(fabs(*outs[i]) <= SETAE_PUNCH_TILT_MAX)) {
      sr_fail(st, SETAE_ERR_INVALID, st->raw[k].line,
              "[punch] %s: expected a slope of magnitude <= %g (the small-slope model of a "
              "vertical pillar under a tilted face), got '%s'",
              sr_key_desc[k].name, SETAE_PUNCH_TILT_MAX, st->raw[k].seg[0].text);
      return 0;
    }
  }
  return 1;
}
