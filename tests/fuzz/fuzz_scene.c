/* fuzz_scene.c: libFuzzer target for the scene loader. Each input is a scene file's bytes, loaded
 * through setae_scene_load_mem (the code setae_scene_load runs on a file). It must never crash,
 * hang or leak (ASan, UBSan), and it aborts on a broken contract: a success without a scene or
 * with a scene that setae_scene_check refuses, a failure that leaves a scene behind, or a message
 * that is not one printable line "fuzz.ini:LINE: ..." (LINE >= 1; no line only for I/O and
 * memory failures), or a loaded scene with a value outside the documented limits (the scale range
 * of setae/scene.h, SETAE_OUTPUT_N_MAX, the punch and discrete-array ranges). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_load.h"
#include "scene/scene_impl.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Prints why and the message, then aborts (libFuzzer saves the input as a crash). */
static void broken(const char *why, const char *err) {
  fprintf(stderr, "fuzz_scene: %s: \"%s\"\n", why, err ? err : "");
  abort();
}

static int in_scale(double v) { return v >= SETAE_SCALE_MIN && v <= SETAE_SCALE_MAX; }
static int in_scale0(double v) { return v == 0 || in_scale(v < 0 ? -v : v); }

/* 1 if every value of the loaded scene s is inside the limits the loader promises. */
static int within_limits(const setae_scene *s) {
  const setae_material *m = setae_scene_material(s);
  const setae_protocol *p = setae_scene_protocol(s);
  setae_punch pu;
  const int discrete = setae_scene_foundation(s) == SETAE_FOUNDATION_DISCRETE;
  int ok = in_scale(setae_scene_k_inf(s)) && setae_scene_punch(s, &pu) == SETAE_OK &&
           in_scale0(pu.x0) && in_scale0(pu.y0) && isfinite(pu.x0) && isfinite(pu.y0) &&
           setae_scene_output_n(s) >= 2 && setae_scene_output_n(s) <= SETAE_OUTPUT_N_MAX &&
           (isnan(setae_scene_t_stop(s)) || in_scale(setae_scene_t_stop(s))) &&
           setae_material_rho(m) >= SETAE_SCALE_MIN && setae_material_rho(m) <= 1;
  switch (pu.shape) {
  case SETAE_PUNCH_SPHERE: ok = ok && in_scale(pu.R) && in_scale(setae_scene_R(s)); break;
  case SETAE_PUNCH_FLAT: ok = ok && in_scale(pu.radius_p); break;
  case SETAE_PUNCH_CONE: ok = ok && pu.half_angle > 0 && pu.half_angle < 1.5707963267948966; break;
  case SETAE_PUNCH_POWER: ok = ok && in_scale(pu.R) && pu.n > 0 && isfinite(pu.n); break;
  default: ok = 0;
  }
  /* a homogenized scene has a sphere at the origin; a discrete one a patch radius, a layer H */
  if (!discrete) ok = ok && pu.shape == SETAE_PUNCH_SPHERE && pu.x0 == 0 && pu.y0 == 0;
  setae_discrete_array da;
  if (discrete)
    ok = ok && setae_scene_discrete(s, &da) == SETAE_OK &&
         (isnan(da.radius) || in_scale(da.radius)) &&
         (da.backing.type != SETAE_BACKING_LAYER || in_scale(da.backing.H)) &&
         da.array.spacing > 2 * da.array.b;
  for (size_t i = 0; i < setae_material_nterms(m); i++)
    ok = ok && in_scale(setae_material_tau(m)[i]) && setae_material_g(m)[i] <= SETAE_SCALE_MAX;
  switch (setae_scene_adhesion(s)) {
  case SETAE_ADHESION_SLP: ok = ok && in_scale0(setae_scene_dl_max(s)); break;
  case SETAE_ADHESION_PC:
  case SETAE_ADHESION_SCHAPERY:
    /* the pressure p_c on a homogenized scene; the pillar force P_c on a discrete one */
    ok = ok && (discrete ? in_scale(setae_scene_P_c(s)) : in_scale(setae_scene_p_c(s)));
    break;
  case SETAE_ADHESION_NONE: break;
  }
  const double *t = setae_protocol_knot_times(p), *v = setae_protocol_knot_values(p);
  for (size_t k = 0; k < setae_protocol_nknots(p); k++) {
    ok = ok && t[k] <= SETAE_SCALE_MAX && in_scale0(v[k]) && isfinite(setae_protocol_rate_on(p, k));
    if (k > 0) ok = ok && t[k] - t[k - 1] >= setae_protocol_min_step(t[k]);
  }
  return ok;
}

/* The fitted-scene writer on a scene that loaded: every parameter key that applies, set to
 * 1.5x its value (a value the setter refuses is skipped), must give a text that loads and reads
 * back (setae_scene_edit_mem checks that itself and must not fail on a scene it can load) */
static void edit_round_trip(const setae_scene *s, const char *data, size_t size) {
  static const char *const all[] = {
      "adhesion.p_c", "adhesion.dl_max", "foundation.k_inf", "material.rho", "material.tau",
      "protocol.t_hold", "protocol.V", "protocol.delta_max", "protocol.Q_max", "adhesion.P_c",
      "foundation.E_inf", "foundation.b", "foundation.l", "foundation.spacing"};
  const char *keys[14];
  double v[14];
  size_t n = 0;
  char err[512];
  setae_scene *c = setae_scene_clone(s);
  if (!c) return;
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
    double x;
    if (setae_scene_get_param(c, all[i], &x, err, sizeof err) != SETAE_OK) continue;
    x *= strcmp(all[i], "material.rho") ? 1.5 : 0.5;
    if (setae_scene_set_param(c, all[i], x, err, sizeof err) != SETAE_OK) continue;
    keys[n] = all[i];
    v[n++] = x;
  }
  setae_scene_free(&c);
  char *text = NULL;
  size_t len = 0;
  int st = setae_scene_edit_mem("fuzz.ini", data, size, NULL, n, keys, v, &text, &len, err,
                                sizeof err);
  if (st == SETAE_ERR_NOMEM) return;
  /* the input loaded only up to a NUL the editor also stops at; an edit of a text that needs
   * what a line-based edit cannot see (a key continued on indented lines of another key, a
   * duplicate section) may fail the read-back: then it must say so in one line, and never
   * hand out a text */
  if (st != SETAE_OK) {
    if (text) broken("edit failed with a text", err);
    if (!memchr(err, '\0', sizeof err) || strchr(err, '\n')) broken("edit message", err);
    return;
  }
  if (!text || strlen(text) != len) broken("edit text", err);
  free(text);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const char name[] = "fuzz.ini";
  char err[512];
  memset(err, 'x', sizeof err); /* the loader must terminate whatever it writes */
  setae_scene *s = NULL;
  int rc = setae_scene_load_mem(name, data, size, &s, err, sizeof err);
  if (memchr(err, '\0', sizeof err) == NULL) broken("message not terminated", NULL);
  if (rc == SETAE_OK) {
    if (!s) broken("success without a scene", err);
    if (setae_scene_check(s, NULL, 0) != SETAE_OK) broken("loaded scene fails the check", err);
    if (!within_limits(s)) broken("loaded scene outside the documented limits", err);
    edit_round_trip(s, (const char *)data, size);
    setae_scene_free(&s);
    return 0;
  }
  if (s) broken("failure with a scene left behind", err);
  for (const unsigned char *c = (const unsigned char *)err; *c; c++)
    if (*c < 0x20 || *c == 0x7F) broken("control byte in the message", err);
  size_t n = strlen(name);
  if (strncmp(err, name, n) != 0 || err[n] != ':') broken("message does not name the file", err);
  if (rc == SETAE_ERR_NOMEM || rc == SETAE_ERR_IO) return 0;
  char *end = NULL;
  long line = strtol(err + n + 1, &end, 10);
  if (end == err + n + 1 || line < 1 || end[0] != ':' || end[1] != ' ')
    broken("message does not name a line >= 1", err);
  return 0;
}
