/* setae/protocol.h: loading protocols: the prescribed punch displacement delta0(t) (or force Q(t)).
 *
 * Every protocol is a piecewise-linear function of time given by knots (t_k, v_k), k = 0..N-1,
 * with t_0 = 0 and t_k strictly increasing. v(t) = 0 for t <= 0 and v(0+) = v_0, so a nonzero v_0
 * is a jump at 0+ (the step of eq. 34). Between knots v is linear; beyond the last knot v continues
 * with slope `tail_rate` up to `t_final` (which may be +inf). Knots are breakpoints: the integrator
 * stops there and restarts, it never smooths over them.
 *
 * "Step, hold, retract" (eq. 54): delta0(t) = delta_max H(t) - V (t - t_hold)_+, i.e. knots
 * (0, delta_max), (t_hold, delta_max) and tail_rate = -V with t_final = +inf.
 * A table: the knots as given and t_final = the last knot time (tail_rate = 0, unused). */
#ifndef SETAE_PROTOCOL_H
#define SETAE_PROTOCOL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SETAE_CONTROL_DISPLACEMENT = 0, /* v is delta0, the punch displacement (length) */
  SETAE_CONTROL_FORCE = 1         /* v is Q, the contact force, positive in compression */
} setae_control;

typedef struct setae_protocol setae_protocol;

/* The smallest step between consecutive knot times of a table that ends at time t:
 * max(SETAE_SCALE_MIN, SETAE_TABLE_STEP_REL t). Times equal in double (1 and 1.00000000000000001)
 * are not increasing, and a step of a few ulps could not be resolved by the integrator (IDA
 * refuses an output time within 2 ulps of the current one) nor give a finite rate. */
#define SETAE_TABLE_STEP_REL 1e-12
double setae_protocol_min_step(double t);

/* All values below are dimensional and must lie in the scale range of setae/scene.h:
 * 0 where zero is allowed, or a magnitude in [SETAE_SCALE_MIN, SETAE_SCALE_MAX] = [1e-60, 1e60].
 * Anything else (NaN, infinities, 1e-100, 1e100) gives SETAE_ERR_INVALID.
 *
 * delta_max (or Q_max under force control), t_hold and V in [SETAE_SCALE_MIN, SETAE_SCALE_MAX].
 * Under force control the force steps to Q_max at 0+, is held to t_hold, and then the punch
 * retracts at speed V under displacement control (Section 4.2.2). */
int setae_protocol_create_step_hold_retract(setae_control control, double v_max, double t_hold,
                                            double V, setae_protocol **out);

/* n >= 2 knots with t[0] == 0, t[k] <= SETAE_SCALE_MAX and
 * t[k] - t[k-1] >= setae_protocol_min_step(t[k]); each v[k] is 0 or of magnitude in the scale
 * range. */
int setae_protocol_create_table(setae_control control, size_t n, const double t[],
                                const double v[], setae_protocol **out);

setae_protocol *setae_protocol_clone(const setae_protocol *p);
void setae_protocol_free(setae_protocol **p);

setae_control setae_protocol_control(const setae_protocol *p);
/* 1 for step-hold-retract, 0 for a table. */
int setae_protocol_is_step_hold_retract(const setae_protocol *p);
/* Retraction speed V of a step-hold-retract protocol (NaN for tables). */
double setae_protocol_retract_speed(const setae_protocol *p);

size_t setae_protocol_nknots(const setae_protocol *p);
const double *setae_protocol_knot_times(const setae_protocol *p);
const double *setae_protocol_knot_values(const setae_protocol *p);
/* End of the protocol's domain (+inf for step-hold-retract). */
double setae_protocol_t_final(const setae_protocol *p);

/* Index k of the linear piece that holds t: t in [t_k, t_{k+1}) (k = N-1 for the tail).
 * Binary search, O(log N). */
size_t setae_protocol_segment(const setae_protocol *p, double t);
/* Value and slope on piece k, evaluated at t (extrapolated if t lies outside piece k: the solver
 * evaluates on the piece it integrates over, so a breakpoint is never ambiguous). */
double setae_protocol_value_on(const setae_protocol *p, size_t k, double t);
double setae_protocol_rate_on(const setae_protocol *p, size_t k);
/* v(t) for t > 0 on the piece that holds t. */
double setae_protocol_value(const setae_protocol *p, double t);

/* t_m: the end of the loading stage, the last time at which v attains its running maximum before
 * it first decreases (t_hold for step-hold-retract). Returns t_final if v never decreases. */
double setae_protocol_t_unload(const setae_protocol *p);
/* 1 if v is non-decreasing on (0, t_m] and non-increasing after t_m (load, then unload). */
int setae_protocol_is_load_unload(const setae_protocol *p);


/* ---- issue 22: cyclic protocols -------------------------------------------------------------
 * `cycles` repetitions (1 to SETAE_CYCLES_MAX) of one cycle: an approach from delta_min (0 when
 * delta_min is not given) to v_max (delta_max, or Q_max from 0 under force control) lasting
 * t_approach, a hold t_hold, a retraction, a rest t_rest. With delta_min (displacement control
 * only) the retraction goes to delta_min in t_retract and the rest holds delta_min: one cycle is
 * the table (0, delta_min), (t_a, v_max), (t_a + t_h, v_max), (t_a + t_h + t_r, delta_min),
 * (t_a + t_h + t_r + t_rest, delta_min). Without it (delta_min NaN, t_retract NaN) the punch
 * retracts at speed V under displacement control until the last pillar has left, and the rest
 * t_rest is free recovery (no contact): the knots are (0, 0), (t_a, v_max), (t_a + t_h, v_max)
 * with the tail -V and no end. The knots, times and values are those of ONE cycle, every cycle
 * starting at t = 0 of its own clock (the discrete engine runs each cycle from the end state of
 * the one before; setae/discrete.h). Every duration in the scale range (no phase of zero length),
 * delta_min < v_max, delta_min 0 or of magnitude in the scale range. SETAE_ERR_INVALID else. */
#define SETAE_CYCLES_MAX 1000000
int setae_protocol_create_cyclic(setae_control control, size_t cycles, double v_max,
                                 double delta_min, double t_approach, double t_hold,
                                 double t_retract, double V, double t_rest, setae_protocol **out);
/* 1 for a cyclic protocol, 0 otherwise. */
int setae_protocol_is_cyclic(const setae_protocol *p);
/* Its cycles (0 for other protocols), rest (NaN), delta_min (NaN: retraction to detachment, and
 * for other protocols). setae_protocol_retract_speed is V without delta_min. */
size_t setae_protocol_cycles(const setae_protocol *p);
double setae_protocol_t_rest(const setae_protocol *p);
double setae_protocol_delta_min(const setae_protocol *p);
/* 1 when a cycle retracts until full detachment (cyclic without delta_min). */
int setae_protocol_cyclic_to_detachment(const setae_protocol *p);

#ifdef __cplusplus
}
#endif
#endif
