/* scene_param.c: a scene's scalar parameters by key ("adhesion.p_c", ...), for fitting and
 * sweeps (setae/fit.h). */
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/fit.h"

typedef enum {
  KEY_P_C = 0,
  KEY_DL_MAX,
  KEY_K_INF,
  KEY_RHO,
  KEY_TAU,
  KEY_T_HOLD,
  KEY_V,
  KEY_DELTA_MAX,
  KEY_Q_MAX,
  KEY_P_C_FORCE,
  KEY_D_E_INF,
  KEY_D_B,
  KEY_D_L,
  KEY_D_SPACING,
  KEY_S_M,    /* issue 20: the Weibull modulus, */
  KEY_S_CV,   /* the coefficient of variation, */
  KEY_S_SEED, /* the strength seed (an integer) */
  KEY_COUNT
} param_key;

static const char *const key_names[KEY_COUNT] = {"adhesion.p_c",    "adhesion.dl_max",
                                                 "foundation.k_inf", "material.rho",
                                                 "material.tau",     "protocol.t_hold",
                                                 "protocol.V",       "protocol.delta_max",
                                                 "protocol.Q_max",   "adhesion.P_c",
                                                 "foundation.E_inf", "foundation.b",
                                                 "foundation.l",     "foundation.spacing",
                                                 "adhesion.m",       "adhesion.cv",
                                                 "adhesion.seed"};

static int key_lookup(const char *key) {
  if (!key) return -1;
  for (int i = 0; i < KEY_COUNT; i++)
    if (strcmp(key, key_names[i]) == 0) return i;
  return -1;
}

static int fail(char *err, size_t errlen, int status, const char *key, const char *why) {
  if (err && errlen) snprintf(err, errlen, "%s: %s", key ? key : "(null)", why);
  return status;
}

/* Whether key k applies to s; if not, the reason. */
static const char *not_applicable(const setae_scene *s, int k) {
  switch (k) {
  case KEY_P_C:
    if ((s->adhesion != SETAE_ADHESION_PC && s->adhesion != SETAE_ADHESION_SCHAPERY) ||
        !isfinite(s->p_c))
      return "applies only to the pc and schapery laws given by a pressure (or Gc, b, chi)";
    return NULL;
  case KEY_DL_MAX:
    return s->adhesion == SETAE_ADHESION_SLP ? NULL : "applies only to the slp law";
  case KEY_K_INF:
    return s->foundation == SETAE_FOUNDATION_WINKLER ? NULL
                                                     : "applies only to a winkler foundation";
  case KEY_RHO:
  case KEY_TAU:
    return (s->material && setae_material_nterms(s->material) == 1)
               ? NULL
               : "applies only to a standard-solid material (one Prony term)";
  case KEY_T_HOLD:
  case KEY_V:
    return (s->protocol && setae_protocol_is_step_hold_retract(s->protocol))
               ? NULL
               : "applies only to a step-hold-retract protocol";
  case KEY_DELTA_MAX:
  case KEY_Q_MAX: {
    int force = k == KEY_Q_MAX;
    if (!s->protocol || !setae_protocol_is_step_hold_retract(s->protocol))
      return "applies only to a step-hold-retract protocol";
    if ((setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE) != force)
      return force ? "applies only under force control (protocol.delta_max under displacement "
                     "control)"
                   : "applies only under displacement control (protocol.Q_max under force "
                     "control)";
    return NULL;
  }
  case KEY_P_C_FORCE:
    return isfinite(s->P_c) && (s->adhesion == SETAE_ADHESION_PC ||
                                s->adhesion == SETAE_ADHESION_SCHAPERY)
               ? NULL
               : "applies only to the pc and schapery laws given by the pillar force P_c";
  case KEY_D_E_INF:
  case KEY_D_B:
  case KEY_D_L:
  case KEY_D_SPACING:
    return s->foundation == SETAE_FOUNDATION_DISCRETE ? NULL
                                                      : "applies only to a discrete foundation";
  case KEY_S_M:
    return s->strength == SETAE_STRENGTH_WEIBULL ? NULL : "applies only to strength = weibull";
  case KEY_S_CV:
    return s->strength == SETAE_STRENGTH_LOGNORMAL || s->strength == SETAE_STRENGTH_NORMAL
               ? NULL
               : "applies only to strength = lognormal or normal";
  case KEY_S_SEED:
    return s->strength != SETAE_STRENGTH_UNIFORM
               ? NULL
               : "applies only to strength = weibull, lognormal or normal";
  default:
    return "unknown key";
  }
}

/* The field of the discrete array that key k names. */
static double *disc_field(setae_discrete_array *d, int k) {
  switch (k) {
  case KEY_D_E_INF: return &d->array.E_inf;
  case KEY_D_B: return &d->array.b;
  case KEY_D_L: return &d->array.l;
  default: return &d->array.spacing;
  }
}

int setae_scene_get_param(const setae_scene *s, const char *key, double *value, char *err,
                          size_t errlen) {
  if (!s || !value) return fail(err, errlen, SETAE_ERR_INVALID, key, "NULL argument");
  int k = key_lookup(key);
  if (k < 0) return fail(err, errlen, SETAE_ERR_INVALID, key, "unknown key");
  const char *why = not_applicable(s, k);
  if (why) return fail(err, errlen, SETAE_ERR_INVALID, key, why);
  switch (k) {
  case KEY_P_C: *value = s->p_c; break;
  case KEY_DL_MAX: *value = s->dl_max; break;
  case KEY_K_INF: *value = s->k_inf; break;
  case KEY_RHO: *value = setae_material_rho(s->material); break;
  case KEY_TAU: *value = setae_material_tau(s->material)[0]; break;
  case KEY_T_HOLD: *value = setae_protocol_knot_times(s->protocol)[1]; break;
  case KEY_V: *value = setae_protocol_retract_speed(s->protocol); break;
  case KEY_DELTA_MAX:
  case KEY_Q_MAX: *value = setae_protocol_knot_values(s->protocol)[0]; break;
  case KEY_P_C_FORCE: *value = s->P_c; break;
  case KEY_S_M:
  case KEY_S_CV: *value = s->strength_shape; break;
  case KEY_S_SEED: *value = (double)s->strength_seed; break;
  default: {
    setae_discrete_array d = s->disc;
    *value = *disc_field(&d, k);
    break;
  }
  }
  return SETAE_OK;
}

int setae_scene_set_param(setae_scene *s, const char *key, double value, char *err,
                          size_t errlen) {
  if (!s) return fail(err, errlen, SETAE_ERR_INVALID, key, "NULL scene");
  int k = key_lookup(key);
  if (k < 0) return fail(err, errlen, SETAE_ERR_INVALID, key, "unknown key");
  const char *why = not_applicable(s, k);
  if (why) return fail(err, errlen, SETAE_ERR_INVALID, key, why);
  int st = SETAE_OK;
  switch (k) {
  case KEY_P_C:
    st = s->adhesion == SETAE_ADHESION_PC ? setae_scene_set_adhesion_pc(s, value)
                                          : setae_scene_set_adhesion_schapery(s, value);
    break;
  case KEY_DL_MAX: st = setae_scene_set_adhesion_slp(s, value); break;
  case KEY_K_INF: st = setae_scene_set_winkler(s, value); break;
  case KEY_RHO:
  case KEY_TAU: {
    double rho = setae_material_rho(s->material), tau = setae_material_tau(s->material)[0];
    if (k == KEY_RHO) rho = value;
    else tau = value;
    setae_material *m = NULL;
    st = setae_material_create_standard_solid(rho, tau, &m);
    if (st == SETAE_OK) st = setae_scene_set_material(s, m);
    setae_material_free(&m);
    break;
  }
  case KEY_P_C_FORCE:
    st = s->adhesion == SETAE_ADHESION_PC ? setae_scene_set_adhesion_pc_force(s, value)
                                          : setae_scene_set_adhesion_schapery_force(s, value);
    break;
  case KEY_D_E_INF:
  case KEY_D_B:
  case KEY_D_L:
  case KEY_D_SPACING: {
    setae_discrete_array d = s->disc;
    *disc_field(&d, k) = value;
    /* the sample stays what it was (issue 20): set_discrete makes the patch a disc again, so a
     * rectangle's counts and explicit sites are put back (sites then checked against the new b) */
    long nx = s->rect_nx, ny = s->rect_ny;
    size_t ns = s->sites_n;
    double *sx = s->sites_x, *sy = s->sites_y, *sc = s->sites_c0, *ss = s->sites_str;
    s->sites_x = s->sites_y = s->sites_c0 = s->sites_str = NULL;
    s->sites_n = 0;
    if (nx > 0 || ns > 0) d.radius = NAN; /* the disc of the sample's area is derived again */
    setae_discrete_array old_disc = s->disc;
    setae_fibrillar_derived old_fib = s->fib;
    double old_k = s->k_inf;
    st = setae_scene_set_discrete(s, &d);
    if (st == SETAE_OK && nx > 0) st = setae_scene_set_rectangle(s, nx, ny);
    if (st == SETAE_OK && ns > 0) st = setae_scene_set_sites(s, ns, sx, sy, sc, ss);
    if (st != SETAE_OK) { /* refused: the scene stays as it was */
      s->disc = old_disc;
      s->fib = old_fib;
      s->k_inf = old_k;
      s->rect_nx = nx;
      s->rect_ny = ny;
    }
    if (st != SETAE_OK && ns > 0) {
      s->sites_n = ns;
      s->sites_x = sx;
      s->sites_y = sy;
      s->sites_c0 = sc;
      s->sites_str = ss;
    } else {
      free(sx);
      free(sy);
      free(sc);
      free(ss);
    }
    break;
  }
  case KEY_S_M:
  case KEY_S_CV: st = setae_scene_set_strength(s, s->strength, value, s->strength_seed); break;
  case KEY_S_SEED: /* an integer in [0, SETAE_STRENGTH_SEED_MAX] */
    st = value >= 0 && value <= SETAE_STRENGTH_SEED_MAX && value == floor(value)
             ? setae_scene_set_strength(s, s->strength, s->strength_shape, (unsigned long)value)
             : SETAE_ERR_INVALID;
    break;
  default: {
    const setae_protocol *p = s->protocol;
    double v_max = setae_protocol_knot_values(p)[0];
    double t_hold = setae_protocol_knot_times(p)[1], V = setae_protocol_retract_speed(p);
    if (k == KEY_T_HOLD) t_hold = value;
    else if (k == KEY_V) V = value;
    else v_max = value;
    setae_protocol *q = NULL;
    st = setae_protocol_create_step_hold_retract(setae_protocol_control(p), v_max, t_hold, V, &q);
    if (st == SETAE_OK) st = setae_scene_set_protocol(s, q);
    setae_protocol_free(&q);
    break;
  }
  }
  if (st != SETAE_OK) {
    if (err && errlen)
      snprintf(err, errlen, "%s: value %.17g refused (%s)", key, value, setae_strerror(st));
    return st;
  }
  return SETAE_OK;
}
