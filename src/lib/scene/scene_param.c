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
  /* issue 21: every numeric scene key */
  KEY_NU,
  KEY_LAMBDA_S,
  KEY_C0BAR,
  KEY_H,
  KEY_RADIUS,
  KEY_NX,
  KEY_NY,
  KEY_R,
  KEY_RADIUS_P,
  KEY_HALF_ANGLE,
  KEY_N_POWER,
  KEY_X0,
  KEY_Y0,
  KEY_TILT_X,
  KEY_TILT_Y,
  KEY_GC,
  KEY_B_ADH,
  KEY_CHI,
  KEY_N_OUT,
  KEY_T_STOP,
  KEY_RTOL,
  /* issue 22: a cyclic protocol's numbers (protocol.shares is a list: not a key) */
  KEY_CYCLES,
  KEY_DELTA_MIN,
  KEY_T_REST,
  KEY_T_APPROACH,
  KEY_FREQUENCY,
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
                                                 "adhesion.seed",
                                                 "foundation.nu",    "foundation.lambda_s",
                                                 "foundation.c0bar", "foundation.H",
                                                 "foundation.radius", "foundation.nx",
                                                 "foundation.ny",    "punch.R",
                                                 "punch.radius_p",   "punch.half_angle",
                                                 "punch.n",          "punch.x0",
                                                 "punch.y0",         "punch.tilt_x",
                                                 "punch.tilt_y",     "adhesion.Gc",
                                                 "adhesion.b",       "adhesion.chi",
                                                 "output.n",         "output.t_stop",
                                                 "solver.rtol",
                                                 "protocol.cycles",  "protocol.delta_min",
                                                 "protocol.t_rest",  "protocol.t_approach",
                                                 "protocol.frequency"};

const char *setae_scene_param_name(size_t i) { return i < KEY_COUNT ? key_names[i] : NULL; }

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

/* issue 22: a cyclic protocol's parameters, as setae_protocol_create_cyclic takes them, from
 * its knots (one cycle's): t_retract NaN and V the retraction speed when a cycle retracts to
 * full detachment; delta_min NaN then. */
typedef struct {
  size_t cycles;
  double v_max, delta_min, t_approach, t_hold, t_retract, V, t_rest;
} cyc_params;

static cyc_params cyc_of(const setae_protocol *p) {
  const double *t = setae_protocol_knot_times(p), *v = setae_protocol_knot_values(p);
  cyc_params c = {setae_protocol_cycles(p), v[1], setae_protocol_delta_min(p), t[1], t[2] - t[1],
                  NAN, setae_protocol_retract_speed(p), setae_protocol_t_rest(p)};
  if (!isnan(c.delta_min)) c.t_retract = t[3] - t[2];
  return c;
}

static int cyclic(const setae_scene *s) { return s->protocol && setae_protocol_is_cyclic(s->protocol); }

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
    return (s->protocol && (setae_protocol_is_step_hold_retract(s->protocol) || cyclic(s)))
               ? NULL
               : "applies only to a step-hold-retract or cyclic protocol";
  case KEY_V:
    if (cyclic(s) && setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE &&
        !setae_protocol_cyclic_to_detachment(s->protocol))
      return "does not apply to this cyclic protocol";
    return (s->protocol && (setae_protocol_is_step_hold_retract(s->protocol) || cyclic(s)))
               ? NULL
               : "applies only to a step-hold-retract or cyclic protocol";
  case KEY_CYCLES:
  case KEY_T_REST:
    return cyclic(s) ? NULL : "applies only to a cyclic protocol";
  case KEY_DELTA_MIN:
  case KEY_FREQUENCY:
    return cyclic(s) && !setae_protocol_cyclic_to_detachment(s->protocol)
               ? NULL
               : "applies only to a cyclic protocol with delta_min";
  case KEY_T_APPROACH:
    return cyclic(s) && setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE
               ? NULL
               : "applies only to a cyclic protocol under force control (under displacement "
                 "control the approach runs at protocol.V)";
  case KEY_DELTA_MAX:
  case KEY_Q_MAX: {
    int force = k == KEY_Q_MAX;
    if (!s->protocol || !(setae_protocol_is_step_hold_retract(s->protocol) || cyclic(s)))
      return "applies only to a step-hold-retract or cyclic protocol";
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
    return s->foundation != SETAE_FOUNDATION_WINKLER
               ? NULL
               : "applies only to a fibrillar or discrete foundation (a winkler one has k_inf)";
  case KEY_D_B:
  case KEY_D_L:
  case KEY_D_SPACING:
  case KEY_NU:
  case KEY_LAMBDA_S:
    return s->foundation == SETAE_FOUNDATION_DISCRETE ||
                   (s->foundation == SETAE_FOUNDATION_FIBRILLAR && s->fib_geom_set)
               ? NULL
               : "applies only to a fibrillar or discrete foundation given by its pillar geometry";
  case KEY_C0BAR:
    return s->foundation == SETAE_FOUNDATION_FIBRILLAR && !s->fib_geom_set
               ? NULL
               : "applies only to a fibrillar foundation given by c0bar";
  case KEY_H:
    return s->foundation == SETAE_FOUNDATION_DISCRETE && s->disc.backing.type == SETAE_BACKING_LAYER
               ? NULL
               : "applies only to a discrete foundation with backing = layer";
  case KEY_RADIUS:
    return s->foundation == SETAE_FOUNDATION_DISCRETE && s->rect_nx == 0 && s->sites_n == 0 &&
                   !isnan(s->disc.radius)
               ? NULL
               : "applies only to a discrete disc patch whose radius is given";
  case KEY_NX:
  case KEY_NY:
    return s->foundation == SETAE_FOUNDATION_DISCRETE && s->rect_nx > 0
               ? NULL
               : "applies only to a discrete patch = rectangle";
  case KEY_R:
    return s->has_punch &&
                   (s->punch.shape == SETAE_PUNCH_SPHERE || s->punch.shape == SETAE_PUNCH_POWER)
               ? NULL
               : "applies only to a sphere or power punch";
  case KEY_RADIUS_P:
    return s->has_punch && s->punch.shape == SETAE_PUNCH_FLAT ? NULL
                                                               : "applies only to a flat punch";
  case KEY_HALF_ANGLE:
    return s->has_punch && s->punch.shape == SETAE_PUNCH_CONE ? NULL
                                                               : "applies only to a cone punch";
  case KEY_N_POWER:
    return s->has_punch && s->punch.shape == SETAE_PUNCH_POWER ? NULL
                                                                : "applies only to a power punch";
  case KEY_X0:
  case KEY_Y0:
  case KEY_TILT_X:
  case KEY_TILT_Y:
    return s->has_punch && s->foundation == SETAE_FOUNDATION_DISCRETE
               ? NULL
               : "applies only to a discrete foundation (the homogenized model needs an aligned "
                 "punch at the origin)";
  case KEY_GC:
    return s->adhesion == SETAE_ADHESION_SCHAPERY && (isfinite(s->Gc) || isfinite(s->G_k))
               ? NULL
               : "applies only to the schapery law given by Gc";
  case KEY_B_ADH:
    return s->adhesion == SETAE_ADHESION_SCHAPERY && isfinite(s->Gc) && !s->fib_geom_set
               ? NULL
               : "applies only to the schapery law given by Gc, b and chi on a foundation "
                 "without the pillar geometry (otherwise b is the pillar radius: foundation.b)";
  case KEY_CHI:
    return s->adhesion == SETAE_ADHESION_SCHAPERY && isfinite(s->Gc)
               ? NULL
               : "applies only to the schapery law given by Gc, b and chi";
  case KEY_T_STOP:
    return cyclic(s) ? "does not apply to a cyclic protocol (it would end a cycle, not the train)"
                     : NULL;
  case KEY_N_OUT:
  case KEY_RTOL: return NULL;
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
  case KEY_NU: return &d->array.nu;
  case KEY_LAMBDA_S: return &d->array.lambda_s;
  case KEY_H: return &d->backing.H;
  case KEY_RADIUS: return &d->radius;
  default: return &d->array.spacing;
  }
}

/* The field of the punch that key k names. */
static double *punch_field(setae_punch *p, int k) {
  switch (k) {
  case KEY_R: return &p->R;
  case KEY_RADIUS_P: return &p->radius_p;
  case KEY_HALF_ANGLE: return &p->half_angle;
  case KEY_N_POWER: return &p->n;
  case KEY_X0: return &p->x0;
  default: return &p->y0;
  }
}

/* issue 21: key k of a fibrillar foundation (its geometry, or E_inf and c0bar) set to value; the
 * Gc form's p_c = sqrt(b E_inf Gc/chi) (eq. 63) follows E_inf and the pillar radius b (the Gc
 * form's b is the foundation's when they are the same). A refusal leaves the scene as it was. */
static int set_fibrillar_key(setae_scene *s, int k, double value) {
  setae_scene saved = *s; /* no pointer of s is replaced below */
  int st;
  if (!s->fib_geom_set) {
    double E = s->fib.E_inf, c0bar = s->fib.c0bar;
    if (k == KEY_D_E_INF) E = value;
    else c0bar = value;
    st = setae_scene_set_fibrillar_c0bar(s, E, c0bar);
  } else {
    setae_fibril_array g = s->fib_geom;
    switch (k) {
    case KEY_D_E_INF: g.E_inf = value; break;
    case KEY_D_B: g.b = value; break;
    case KEY_D_L: g.l = value; break;
    case KEY_NU: g.nu = value; break;
    case KEY_LAMBDA_S: g.lambda_s = value; break;
    default: g.spacing = value; break;
    }
    st = setae_scene_set_fibrillar(s, &g);
  }
  if (st == SETAE_OK && saved.adhesion == SETAE_ADHESION_SCHAPERY && isfinite(saved.Gc)) {
    double b = saved.b_adh;
    if (k == KEY_D_B && saved.fib_geom_set && b == saved.fib_geom.b) b = value;
    st = setae_scene_set_adhesion_schapery_gc(s, saved.Gc, b, saved.chi);
  }
  if (st != SETAE_OK) *s = saved;
  return st;
}

/* issue 21: the field of the punch (R, radius, half_angle, n, x0, y0) */
static int set_punch_key(setae_scene *s, int k, double value) {
  setae_punch p = s->punch;
  *punch_field(&p, k) = value;
  return setae_scene_set_punch(s, &p);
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
  case KEY_T_HOLD:
    *value = cyclic(s) ? cyc_of(s->protocol).t_hold : setae_protocol_knot_times(s->protocol)[1];
    break;
  case KEY_V:
    if (cyclic(s)) { /* the speed of the approach (and of the retraction to delta_min) */
      cyc_params c = cyc_of(s->protocol);
      *value = setae_protocol_control(s->protocol) == SETAE_CONTROL_FORCE || isnan(c.delta_min)
                   ? c.V
                   : (c.v_max - c.delta_min) / c.t_approach;
    } else {
      *value = setae_protocol_retract_speed(s->protocol);
    }
    break;
  case KEY_DELTA_MAX:
  case KEY_Q_MAX:
    *value = cyclic(s) ? cyc_of(s->protocol).v_max : setae_protocol_knot_values(s->protocol)[0];
    break;
  case KEY_CYCLES: *value = (double)cyc_of(s->protocol).cycles; break;
  case KEY_DELTA_MIN: *value = cyc_of(s->protocol).delta_min; break;
  case KEY_T_REST: *value = cyc_of(s->protocol).t_rest; break;
  case KEY_T_APPROACH: *value = cyc_of(s->protocol).t_approach; break;
  case KEY_FREQUENCY: {
    cyc_params c = cyc_of(s->protocol);
    *value = 1 / (c.t_approach + c.t_hold + c.t_retract + c.t_rest);
    break;
  }
  case KEY_P_C_FORCE: *value = s->P_c; break;
  case KEY_S_M:
  case KEY_S_CV: *value = s->strength_shape; break;
  case KEY_S_SEED: *value = (double)s->strength_seed; break;
  case KEY_C0BAR: *value = s->fib.c0bar; break;
  case KEY_NX: *value = (double)s->rect_nx; break;
  case KEY_NY: *value = (double)s->rect_ny; break;
  case KEY_R:
  case KEY_RADIUS_P:
  case KEY_HALF_ANGLE:
  case KEY_N_POWER:
  case KEY_X0:
  case KEY_Y0: {
    setae_punch p = s->punch;
    *value = *punch_field(&p, k);
    break;
  }
  case KEY_TILT_X: *value = s->tilt_x; break;
  case KEY_TILT_Y: *value = s->tilt_y; break;
  case KEY_GC: *value = isfinite(s->Gc) ? s->Gc : s->G_k; break;
  case KEY_B_ADH: *value = s->b_adh; break;
  case KEY_CHI: *value = s->chi; break;
  case KEY_N_OUT: *value = (double)s->n_out; break;
  case KEY_T_STOP: *value = s->t_stop; break;
  case KEY_RTOL: *value = s->rtol; break;
  case KEY_D_E_INF: *value = s->fib.E_inf; break;
  case KEY_LAMBDA_S: *value = s->fib.lambda_s; break; /* as used: 2b unless given */
  default: {
    if (s->foundation == SETAE_FOUNDATION_FIBRILLAR) {
      setae_discrete_array d = s->disc;
      d.array = s->fib_geom;
      *value = *disc_field(&d, k);
      break;
    }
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
  case KEY_C0BAR: st = set_fibrillar_key(s, k, value); break;
  case KEY_NX:
  case KEY_NY: /* a pillar count */
    st = value >= 1 && value <= 2e7 && value == floor(value)
             ? setae_scene_set_rectangle(s, k == KEY_NX ? (long)value : s->rect_nx,
                                         k == KEY_NY ? (long)value : s->rect_ny)
             : SETAE_ERR_INVALID;
    break;
  case KEY_R:
  case KEY_RADIUS_P:
  case KEY_HALF_ANGLE:
  case KEY_N_POWER:
  case KEY_X0:
  case KEY_Y0: st = set_punch_key(s, k, value); break;
  case KEY_TILT_X: st = setae_scene_set_punch_tilt(s, value, s->tilt_y); break;
  case KEY_TILT_Y: st = setae_scene_set_punch_tilt(s, s->tilt_x, value); break;
  case KEY_GC:
    st = isfinite(s->Gc) ? setae_scene_set_adhesion_schapery_gc(s, value, s->b_adh, s->chi)
                         : setae_scene_set_adhesion_schapery_kendall(s, value);
    break;
  case KEY_B_ADH: st = setae_scene_set_adhesion_schapery_gc(s, s->Gc, value, s->chi); break;
  case KEY_CHI: st = setae_scene_set_adhesion_schapery_gc(s, s->Gc, s->b_adh, value); break;
  case KEY_N_OUT: /* an integer */
    st = value >= 2 && value <= (double)SETAE_OUTPUT_N_MAX && value == floor(value)
             ? setae_scene_set_output(s, (size_t)value, s->t_stop)
             : SETAE_ERR_INVALID;
    break;
  case KEY_T_STOP: st = setae_scene_set_output(s, s->n_out, value); break;
  case KEY_RTOL: st = setae_scene_set_rtol(s, value); break;
  case KEY_D_E_INF:
  case KEY_D_B:
  case KEY_D_L:
  case KEY_D_SPACING:
  case KEY_NU:
  case KEY_LAMBDA_S:
  case KEY_H:
  case KEY_RADIUS: {
    if (s->foundation == SETAE_FOUNDATION_FIBRILLAR) {
      st = set_fibrillar_key(s, k, value);
      break;
    }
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
    if (cyclic(s)) {
      /* issue 22: one number of the cycle changed, the rest kept. delta_max and delta_min keep
       * the speeds of the approach and the retraction (under displacement control), V sets
       * them, frequency scales every phase to the period 1/f (their shares kept). */
      cyc_params c = cyc_of(p);
      int disp = setae_protocol_control(p) == SETAE_CONTROL_DISPLACEMENT;
      double d0 = isnan(c.delta_min) ? 0 : c.delta_min;
      double va = disp ? (c.v_max - d0) / c.t_approach : NAN; /* approach speed */
      double vr = isnan(c.t_retract) ? NAN : (c.v_max - d0) / c.t_retract;
      int ok = 1;
      switch (k) {
      case KEY_CYCLES:
        ok = value >= 1 && value <= SETAE_CYCLES_MAX && value == floor(value);
        if (ok) c.cycles = (size_t)value;
        break;
      case KEY_T_HOLD: c.t_hold = value; break;
      case KEY_T_REST: c.t_rest = value; break;
      case KEY_T_APPROACH: c.t_approach = value; break;
      case KEY_FREQUENCY: {
        double T = c.t_approach + c.t_hold + c.t_retract + c.t_rest, r = 1 / (value * T);
        ok = value > 0 && isfinite(r);
        c.t_approach *= r, c.t_hold *= r, c.t_retract *= r, c.t_rest *= r;
        break;
      }
      case KEY_V:
        if (disp) va = value;
        if (isnan(c.delta_min)) c.V = value;
        else vr = value;
        break;
      case KEY_DELTA_MIN: c.delta_min = d0 = value; break;
      default: c.v_max = value; break;
      }
      if (k == KEY_V || k == KEY_DELTA_MAX || k == KEY_DELTA_MIN) { /* the speeds kept (or set) */
        if (disp) c.t_approach = (c.v_max - d0) / va;
        if (!isnan(c.delta_min)) c.t_retract = (c.v_max - d0) / vr;
      }
      setae_protocol *q = NULL;
      st = ok ? setae_protocol_create_cyclic(setae_protocol_control(p), c.cycles, c.v_max,
                                             c.delta_min, c.t_approach, c.t_hold, c.t_retract,
                                             c.V, c.t_rest, &q)
              : SETAE_ERR_INVALID;
      if (st == SETAE_OK) st = setae_scene_set_protocol(s, q);
      setae_protocol_free(&q);
      break;
    }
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
