/* discrete_common.c: scene and timed run for the discrete-engine benchmarks (discrete_common.h). */
#include "discrete_common.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "setae/error.h"
#include "setae/material.h"
#include "setae/protocol.h"

double db_now(void) {
  struct timespec t;
  timespec_get(&t, TIME_UTC);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double db_radius_for_n(double n) { return DB_S * sqrt(n / 3.14159265358979323846); }

double db_sphere_for_radius(double radius) {
  double a = 0.8 * radius;
  return a * a / (2 * DB_DMAX);
}

setae_scene *db_make_scene(setae_backing bk, double H, double radius, double R,
                           setae_adhesion_law law, double crit) {
  setae_scene *sc = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int st = setae_scene_create(&sc);
  if (!st) st = setae_material_create_standard_solid(DB_RHO, DB_TAU, &m);
  if (!st) st = setae_scene_set_material(sc, m);
  setae_discrete_array da = {{DB_E, DB_NU, DB_B, DB_L, DB_S, SETAE_LATTICE_SQUARE, NAN},
                             {bk, bk == SETAE_BACKING_LAYER ? H : NAN, DB_NU},
                             radius};
  if (!st) st = setae_scene_set_discrete(sc, &da);
  if (!st) st = setae_scene_set_sphere(sc, R);
  if (!st)
    st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, DB_DMAX, DB_THOLD,
                                                 DB_V, &p);
  if (!st) st = setae_scene_set_protocol(sc, p);
  if (!st) {
    switch (law) {
    case SETAE_ADHESION_NONE: st = setae_scene_set_adhesion_none(sc); break;
    case SETAE_ADHESION_SLP: st = setae_scene_set_adhesion_slp(sc, crit); break;
    case SETAE_ADHESION_PC: st = setae_scene_set_adhesion_pc_force(sc, crit); break;
    case SETAE_ADHESION_SCHAPERY: st = setae_scene_set_adhesion_schapery_force(sc, crit); break;
    }
  }
  if (!st) st = setae_scene_set_output(sc, 2, NAN);
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (st) {
    fprintf(stderr, "scene set-up failed: %s\n", setae_strerror(st));
    setae_scene_free(&sc);
  }
  return sc;
}

int db_run(const setae_scene *sc, const db_opts *o, setae_discrete **out, double *wall,
           char *msg, size_t msglen) {
  setae_discrete *d = NULL;
  static const double t0[1] = {0};
  *out = NULL;
  *wall = NAN;
  if (msglen) msg[0] = '\0';
  int st = setae_discrete_create(sc, &d, msg, msglen);
  if (st != SETAE_OK) return st;
  if (!st) st = setae_discrete_set_method(d, o->method);
  if (!st) st = setae_discrete_set_linalg(d, o->linalg);
  if (!st && o->method == SETAE_DISCRETE_IDA) st = setae_discrete_set_rtol(d, o->rtol);
  if (!st && o->method == SETAE_DISCRETE_RECURRENCE && o->steps_per_scale > 0)
    st = setae_discrete_set_steps_per_scale(d, o->steps_per_scale);
  if (!st) st = setae_discrete_set_event_rows(d, 1);
  if (!st) st = o->n_out ? setae_discrete_set_output_times(d, o->n_out, o->t_out)
                         : setae_discrete_set_output_times(d, 1, t0);
  if (!st && o->n_pil) st = setae_discrete_set_pillar_times(d, o->n_pil, o->t_pil);
  if (st) {
    snprintf(msg, msglen, "setting up the engine: %s", setae_strerror(st));
    setae_discrete_free(&d);
    return st;
  }
  double t = db_now();
  st = setae_discrete_run(d);
  *wall = db_now() - t;
  if (st != SETAE_OK) {
    snprintf(msg, msglen, "%s", setae_discrete_message(d));
    setae_discrete_free(&d);
    return st;
  }
  *out = d;
  return SETAE_OK;
}

const char *db_method_name(setae_discrete_method m) {
  return m == SETAE_DISCRETE_IDA         ? "ida"
         : m == SETAE_DISCRETE_RECURRENCE ? "recurrence"
         : m == SETAE_DISCRETE_REDUCED    ? "reduced"
                                          : "auto";
}
const char *db_linalg_name(setae_discrete_linalg l) {
  return l == SETAE_DISCRETE_LINALG_DENSE ? "dense" : l == SETAE_DISCRETE_LINALG_FFT ? "fft"
                                                                                       : "auto";
}
const char *db_backing_name(setae_backing b) {
  return b == SETAE_BACKING_NONE ? "none" : b == SETAE_BACKING_HALFSPACE ? "halfspace" : "layer";
}
const char *db_law_name(setae_adhesion_law l) {
  switch (l) {
  case SETAE_ADHESION_NONE: return "none";
  case SETAE_ADHESION_SLP: return "slp";
  case SETAE_ADHESION_PC: return "pc";
  case SETAE_ADHESION_SCHAPERY: return "schapery";
  }
  return "?";
}
