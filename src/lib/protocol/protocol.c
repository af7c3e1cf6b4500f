/* protocol.c: piecewise-linear loading protocols with a jump at 0+ and exact breakpoints. */
#include "setae/protocol.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "util/scale.h"
#include "setae/scene.h" /* the scale range SETAE_SCALE_MIN, SETAE_SCALE_MAX */

/* 1 if v > 0 lies in the scale range (see setae/scene.h); 0 for NaN. */
/* 1 if v is 0 or its magnitude lies in the scale range. */

double setae_protocol_min_step(double t) {
  double rel = SETAE_TABLE_STEP_REL * fabs(t);
  return rel > SETAE_SCALE_MIN ? rel : SETAE_SCALE_MIN;
}

struct setae_protocol {
  setae_control control;
  int shr;          /* step-hold-retract */
  double V;         /* retraction speed (shr) */
  size_t n;         /* number of knots */
  double *t, *v;    /* knots */
  double tail_rate; /* slope after the last knot */
  double t_final;   /* end of the domain */
  /* issue 22: cyclic (setae_protocol_create_cyclic) */
  int cyclic;
  size_t cycles;
  double t_rest, delta_min;
};

static int protocol_alloc(setae_control control, size_t n, setae_protocol **out) {
  setae_protocol *p = calloc(1, sizeof *p);
  if (!p) return SETAE_ERR_NOMEM;
  p->t = malloc(n * sizeof *p->t);
  p->v = malloc(n * sizeof *p->v);
  if (!p->t || !p->v) {
    free(p->t);
    free(p->v);
    free(p);
    return SETAE_ERR_NOMEM;
  }
  p->control = control;
  p->n = n;
  *out = p;
  return SETAE_OK;
}

int setae_protocol_create_step_hold_retract(setae_control control, double v_max, double t_hold,
                                            double V, setae_protocol **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!(setae_in_scale(v_max) && setae_in_scale(t_hold) && setae_in_scale(V))) return SETAE_ERR_INVALID;
  if (control != SETAE_CONTROL_DISPLACEMENT && control != SETAE_CONTROL_FORCE)
    return SETAE_ERR_INVALID;
  setae_protocol *p;
  int st = protocol_alloc(control, 2, &p);
  if (st) return st;
  p->shr = 1;
  p->V = V;
  p->t[0] = 0.0;
  p->v[0] = v_max;
  p->t[1] = t_hold;
  p->v[1] = v_max;
  p->tail_rate = -V;
  p->t_final = INFINITY;
  p->t_rest = p->delta_min = NAN;
  *out = p;
  return SETAE_OK;
}

int setae_protocol_create_cyclic(setae_control control, size_t cycles, double v_max,
                                 double delta_min, double t_approach, double t_hold,
                                 double t_retract, double V, double t_rest, setae_protocol **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (control != SETAE_CONTROL_DISPLACEMENT && control != SETAE_CONTROL_FORCE)
    return SETAE_ERR_INVALID;
  if (cycles < 1 || cycles > SETAE_CYCLES_MAX) return SETAE_ERR_INVALID;
  if (!(setae_in_scale(v_max) && setae_in_scale(t_approach) && setae_in_scale(t_hold) &&
        setae_in_scale(t_rest)))
    return SETAE_ERR_INVALID;
  int to_det = isnan(delta_min);
  if (to_det ? !setae_in_scale(V) || !isnan(t_retract)
             : control != SETAE_CONTROL_DISPLACEMENT || !setae_in_scale0(delta_min) ||
                   !(delta_min < v_max) || !setae_in_scale(t_retract))
    return SETAE_ERR_INVALID;
  double t[5] = {0, t_approach, t_approach + t_hold, 0, 0};
  t[3] = t[2] + (to_det ? 0 : t_retract);
  t[4] = t[3] + t_rest;
  double d0 = to_det ? 0.0 : delta_min, v[5] = {d0, v_max, v_max, d0, d0};
  size_t n = to_det ? 3 : 5;
  for (size_t k = 1; k < n; k++)
    if (!(t[k] <= SETAE_SCALE_MAX) || !(t[k] - t[k - 1] >= setae_protocol_min_step(t[k])))
      return SETAE_ERR_INVALID;
  setae_protocol *p;
  int st = protocol_alloc(control, n, &p);
  if (st) return st;
  memcpy(p->t, t, n * sizeof *t);
  memcpy(p->v, v, n * sizeof *v);
  p->cyclic = 1;
  p->cycles = cycles;
  p->t_rest = t_rest;
  p->delta_min = delta_min;
  p->V = to_det ? V : NAN;
  p->tail_rate = to_det ? -V : 0.0;
  p->t_final = to_det ? INFINITY : t[n - 1];
  *out = p;
  return SETAE_OK;
}

int setae_protocol_is_cyclic(const setae_protocol *p) { return p && p->cyclic; }
size_t setae_protocol_cycles(const setae_protocol *p) { return p && p->cyclic ? p->cycles : 0; }
double setae_protocol_t_rest(const setae_protocol *p) { return p && p->cyclic ? p->t_rest : NAN; }
double setae_protocol_delta_min(const setae_protocol *p) {
  return p && p->cyclic ? p->delta_min : NAN;
}
int setae_protocol_cyclic_to_detachment(const setae_protocol *p) {
  return p && p->cyclic && isnan(p->delta_min);
}

int setae_protocol_create_table(setae_control control, size_t n, const double t[],
                                const double v[], setae_protocol **out) {
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (n < 2 || !t || !v) return SETAE_ERR_INVALID;
  if (control != SETAE_CONTROL_DISPLACEMENT && control != SETAE_CONTROL_FORCE)
    return SETAE_ERR_INVALID;
  if (t[0] != 0.0) return SETAE_ERR_INVALID;
  for (size_t k = 0; k < n; k++) {
    if (!(t[k] <= SETAE_SCALE_MAX) || !setae_in_scale0(v[k])) return SETAE_ERR_INVALID;
    if (k > 0 && !(t[k] - t[k - 1] >= setae_protocol_min_step(t[k]))) return SETAE_ERR_INVALID;
  }
  setae_protocol *p;
  int st = protocol_alloc(control, n, &p);
  if (st) return st;
  memcpy(p->t, t, n * sizeof *t);
  memcpy(p->v, v, n * sizeof *v);
  p->V = NAN;
  p->tail_rate = 0.0;
  p->t_final = t[n - 1];
  p->t_rest = p->delta_min = NAN;
  *out = p;
  return SETAE_OK;
}

setae_protocol *setae_protocol_clone(const setae_protocol *p) {
  if (!p) return NULL;
  setae_protocol *c;
  if (protocol_alloc(p->control, p->n, &c)) return NULL;
  double *ct = c->t, *cv = c->v;
  *c = *p;
  c->t = ct;
  c->v = cv;
  memcpy(c->t, p->t, p->n * sizeof *p->t);
  memcpy(c->v, p->v, p->n * sizeof *p->v);
  return c;
}

void setae_protocol_free(setae_protocol **p) {
  if (!p || !*p) return;
  free((*p)->t);
  free((*p)->v);
  free(*p);
  *p = NULL;
}

setae_control setae_protocol_control(const setae_protocol *p) { return p->control; }
int setae_protocol_is_step_hold_retract(const setae_protocol *p) { return p->shr; }
double setae_protocol_retract_speed(const setae_protocol *p) { return p->V; }
size_t setae_protocol_nknots(const setae_protocol *p) { return p->n; }
const double *setae_protocol_knot_times(const setae_protocol *p) { return p->t; }
const double *setae_protocol_knot_values(const setae_protocol *p) { return p->v; }
double setae_protocol_t_final(const setae_protocol *p) { return p->t_final; }

size_t setae_protocol_segment(const setae_protocol *p, double t) {
  /* largest k with t_k <= t */
  size_t lo = 0, hi = p->n - 1;
  if (t >= p->t[hi]) return hi;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (p->t[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

double setae_protocol_rate_on(const setae_protocol *p, size_t k) {
  if (k + 1 >= p->n) return p->tail_rate;
  return (p->v[k + 1] - p->v[k]) / (p->t[k + 1] - p->t[k]);
}

double setae_protocol_value_on(const setae_protocol *p, size_t k, double t) {
  if (k + 1 >= p->n) return p->v[p->n - 1] + p->tail_rate * (t - p->t[p->n - 1]);
  /* interpolate from the nearer knot to keep the knot values exact */
  double r = setae_protocol_rate_on(p, k);
  if (t - p->t[k] <= p->t[k + 1] - t) return p->v[k] + r * (t - p->t[k]);
  return p->v[k + 1] - r * (p->t[k + 1] - t);
}

double setae_protocol_value(const setae_protocol *p, double t) {
  if (t <= 0) return 0.0;
  return setae_protocol_value_on(p, setae_protocol_segment(p, t), t);
}

double setae_protocol_t_unload(const setae_protocol *p) {
  for (size_t k = 0; k < p->n; k++)
    if (setae_protocol_rate_on(p, k) < 0) return p->t[k];
  return p->t_final;
}

int setae_protocol_is_load_unload(const setae_protocol *p) {
  int down = 0;
  for (size_t k = 0; k < p->n; k++) {
    double r = setae_protocol_rate_on(p, k);
    if (k + 1 >= p->n && !isfinite(p->t_final)) r = p->tail_rate;
    else if (k + 1 >= p->n) break;
    if (r < 0) down = 1;
    if (down && r > 0) return 0;
  }
  return 1;
}
