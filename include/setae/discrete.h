/* setae/discrete.h: the discrete pillar-array engine (eq. 19), pillar by pillar, with the backing
 * layer, any punch (setae/scene.h) and any protocol.
 *
 * The model. Pillars at the lattice sites x_j of the patch (setae/lattice.h); with the same
 * material everywhere, E_inf* delta_j(t) = sum_k C_jk (Phi * dP_k)(t) (eq. 19), Phi the normalized
 * creep function Phi(t) = 1 - sum_i h_i exp(-t/theta_i) (setae/material.h). Per pillar and creep
 * term one internal variable,
 *     theta_i u_ij' = P_j - u_ij,   u_ij(0) = 0,   so (Phi * dP_j)(t) = rho P_j + sum_i h_i u_ij,
 * and the tip displacement of pillar j is w_j = (C W)_j / E_inf*, W_k = rho P_k + sum_i h_i u_ik.
 * A pillar is free (P_j = 0, its tip follows its own creep recovery and its neighbours' loads)
 * or attached (its tip is on the punch: w_j = delta0 - f(x_j), P_j of any sign).
 *   touch : a free pillar attaches when delta0 - f(x_j) reaches w_j (rising);
 *   detach: law none  P_j reaches 0;
 *           law slp   delta0 - f(x_j) reaches -dl_max;
 *           law pc    P_j reaches -P_c;
 *           law schapery  rho P_j^2 + sum_i h_i v_ij = P_c^2 with P_j < 0, where
 *                 theta_i v_ij' = min(P_j, 0)^2 - v_ij, v_ij = 0 from the moment t0_j that P_j
 *                 turned tensile (so sum_i h_i v_ij = int_{t0_j}^t Phi'(t - tau) P_j^2 dtau, the
 *                 discrete eq. 53).
 * At an event, the forces are recomputed at the same instant, and every pillar then past its
 * criterion goes too (an avalanche), until none is. Under force control delta0 is one more
 * unknown, with sum_j P_j = Q(t); where the remaining pillars cannot carry Q, the run reports the
 * jump (summary force_jump) and ends there.
 *
 * Three time integrators (setae_discrete_set_method):
 *   IDA        : the DAE above (u, v differential; P and, under force control, delta0 algebraic),
 *                per-pillar rootfinding events, exact Newton solves by eliminating u, v (the
 *                Schur complement beta(cj) C_SS, beta = rho + sum h_i/(1 + cj theta_i)); C_SS by
 *                Cholesky (dense) or by SUNDIALS' PCG with FFT products (setae/toeplitz.h).
 *   RECURRENCE : the exact exponential recurrence per Prony term on a fixed step (the scheme of
 *                FFT contact codes), one mixed complementarity solve per step (setae/contact.h),
 *                events located inside the step.
 *   REDUCED    : exact between events (reduced.c): per attached set the basis C_SS z = 1_S,
 *                C_SS y = f_S, C_SS q_i = C_SF h_i u_iF (n + 2 solves), then each pillar's own
 *                linear ODE in closed form (one small eigenproblem a run, no product inside
 *                an interval), events by Brent on those closed forms; the avalanche rule as
 *                IDA's. Displacement and force control (delta0 explicit on a set); AUTO's choice.
 *
 * Units: those of the scene. Forces are compressive positive, displacements positive into the
 * array. */
#ifndef SETAE_DISCRETE_H
#define SETAE_DISCRETE_H

#include <stddef.h>

#include "setae/lattice.h"
#include "setae/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  SETAE_DISCRETE_AUTO = 0,      /* REDUCED (displacement and force control) */
  SETAE_DISCRETE_IDA = 1,
  SETAE_DISCRETE_RECURRENCE = 2,
  SETAE_DISCRETE_REDUCED = 3    /* exact between events (issue 19): the attached-set basis of
                                 * n + 2 solves per set change, then local ODEs exactly */
} setae_discrete_method;

typedef enum {
  SETAE_DISCRETE_LINALG_AUTO = 0, /* dense up to SETAE_DISCRETE_DENSE_CROSSOVER pillars (the
                                   * benchmark: dense 0.21 s / FFT 0.41 s at N = 293, 5.3 s /
                                   * 2.7 s at N = 997, CPU) */
  SETAE_DISCRETE_LINALG_DENSE = 1,
  SETAE_DISCRETE_LINALG_FFT = 2
} setae_discrete_linalg;

#define SETAE_DISCRETE_DENSE_CROSSOVER 500u

/* Pillar states. */
typedef enum {
  SETAE_PILLAR_FREE = 0,     /* never touched */
  SETAE_PILLAR_ATTACHED = 1, /* on the punch */
  SETAE_PILLAR_DETACHED = 2  /* touched and left (free again; may be touched again) */
} setae_pillar_state;

const char *setae_pillar_state_name(setae_pillar_state s);

/* One output row. a: the largest distance of an attached pillar from the punch axis (0 when none
 * is attached). delta is delta0 (NaN under force control once no pillar is attached). */
typedef struct {
  double t, delta, a, Q;
  size_t n_attached;
  int is_event; /* 1 for an event or breakpoint row */
} setae_discrete_row;

/* One pillar at one of the times of setae_discrete_set_pillar_times. delta: the tip displacement
 * w_j; P the force. */
typedef struct {
  double t, x, y, P, delta;
  setae_pillar_state state;
  double strength; /* issue 20: its criterion constant, P_c,j (pc, schapery) or dl_max,j (slp),
                    * the law's scale times its strength sample; NaN under law none */
} setae_pillar_row;

typedef struct {
  double t_m, delta_m, Q_m;            /* end of loading (setae_protocol_t_unload) */
  double t_inc, delta_inc, Q_inc;      /* the first detachment (NaN: none) */
  double t_pulloff, Q_pulloff, delta_pulloff; /* minimum of Q (just before an avalanche) */
  double t_end, delta_end;             /* the last pillar leaves (NaN: not detached) */
  int detached;                        /* 1 when no pillar is attached at the end */
  int force_jump;                      /* 1: under force control Q could not be followed */
  double t_jump, Q_jump;               /* where (NaN otherwise) */
  double t_last;                       /* last time integrated */
  size_t n_pillars, n_contact_max, touch_events, detach_events, largest_avalanche;
  double radius;                       /* the patch radius used [length] */
  int radius_auto;                     /* 1 when the engine chose it */
  double r_touch_max;                  /* largest |x_j - x_p| of a pillar ever attached */
  int patch_limited;                   /* 1: a pillar within one spacing of the patch edge was
                                        * attached, so a larger patch may change the result
                                        * (only for a given radius: an automatic patch is
                                        * enlarged instead) */
  setae_discrete_method method;        /* the one that ran (IDA, RECURRENCE or REDUCED) */
  setae_discrete_linalg linalg;        /* the one that ran (DENSE or FFT) */
  long steps, residual_evals, nonlin_iters, err_test_fails, nonlin_conv_fails;
  long root_evals, restarts, lin_solves, krylov_iters, products;
  size_t unknowns;
  /* The recurrence's step (NaN for IDA): it steps at dt = t_s/steps_per_scale (t_s the shortest
   * time scale), clipped to land on knots and output times. Its error is second order in dt
   * (tests/test_discrete_recurrence.c measures the order); rtol does not set it. */
  double dt, steps_per_scale;
  /* fast Prony terms merged into the relaxed modulus (issue 18; README "Numerics of the discrete
   * engine"): how many, and the bound of what they could add, relative to the largest approach */
  size_t terms_merged;
  double merge_bound;
  /* REDUCED (0 otherwise): the attached-set bases built (n + 2 solves each) and the avalanche
   * rounds re-solved (one solve each), so lin_solves = (n + 2) set_changes + avalanche_rounds */
  long set_changes, avalanche_rounds;
  /* issue 18: the retraction cap of a step-hold-retract run without t_stop, t_unload + 100 L/V
   * (L = delta_max + dl_max (slp) + P_c (row sum of |C|)/(E_inf* rho) (pc, schapery); NaN
   * otherwise), and 1 when the run ended there with a pillar still attached */
  double t_cap;
  int capped;
  /* issue 19: why AUTO ran the IDA engine and not the reduced one (one line; empty when the
   * reduced engine ran or the method was chosen) */
  char method_note[200];
} setae_discrete_summary;

typedef struct setae_discrete setae_discrete;

/* The engine keeps its own copy of the scene, whose foundation must be discrete.
 * SETAE_ERR_INVALID / SETAE_ERR_UNSUPPORTED with a message for a scene it cannot run (the message
 * is then in *msg when msg is not NULL). */
int setae_discrete_create(const setae_scene *scene, setae_discrete **out, char *msg,
                          size_t msglen);
void setae_discrete_free(setae_discrete **d);

int setae_discrete_set_rtol(setae_discrete *d, double rtol);
int setae_discrete_set_method(setae_discrete *d, setae_discrete_method m);
int setae_discrete_set_linalg(setae_discrete *d, setae_discrete_linalg l);
/* Process-wide: the threads that the FFT plans made from now on may use (FFTW's own setting,
 * fftw_plan_with_nthreads; 1 to 64; default 1). FFTW's planner still chooses one thread where
 * that is faster. Call it before setae_discrete_create, from one thread, and not while a sweep
 * runs (a sweep's workers plan with one thread each). SETAE_ERR_INVALID for k out of range. */
int setae_discrete_fft_threads(int k);
/* Process-wide: FFTW's wisdom (the plans FFTW_MEASURE found, fftw_import_wisdom_from_file)
 * read from the file at path and added to what the process has, so that the plans of a patch
 * of the same size are not measured again (at N = 1e4 the measuring is a third of a reduced
 * run; validation/README, issue 19). With the same wisdom the same plans are made, so runs
 * repeat bit for bit. SETAE_ERR_IO when the file cannot be read, SETAE_ERR_PARSE when it is not
 * FFTW wisdom. From one thread, before setae_discrete_create. */
int setae_discrete_fft_wisdom_load(const char *path);
/* The process's FFTW wisdom as text (fftw_export_wisdom_to_string; release it with free()),
 * for the caller to write where setae_discrete_fft_wisdom_load reads it; NULL when out of
 * memory. */
char *setae_discrete_fft_wisdom_text(void);
/* Recurrence: the number of steps per unit of the shortest time scale (default 20). The cap on
 * the steps of a run, either integrator (default 2e5; exceeding it fails the run with
 * IDA_TOO_MUCH_WORK, or SETAE_ERR_SOLVER with a message for the recurrence). */
int setae_discrete_set_steps_per_scale(setae_discrete *d, double k);
int setae_discrete_set_max_steps(setae_discrete *d, long max_steps);
/* Explicit output times (sorted, >= 0), replacing the scene's n equally spaced ones. */
int setae_discrete_set_output_times(setae_discrete *d, size_t n, const double t[]);
/* 1 (default): event and breakpoint rows in the output too. */
int setae_discrete_set_event_rows(setae_discrete *d, int on);
/* Pillar snapshots at the times t[] (sorted, >= 0). */
int setae_discrete_set_pillar_times(setae_discrete *d, size_t n, const double t[]);

/* Runs. On failure a status and a one-line message (naming the SUNDIALS flag for a solver
 * failure); rows and summary must then not be used. */
int setae_discrete_run(setae_discrete *d);
const char *setae_discrete_message(const setae_discrete *d);
const setae_discrete_summary *setae_discrete_get_summary(const setae_discrete *d);
size_t setae_discrete_nrows(const setae_discrete *d);
const setae_discrete_row *setae_discrete_rows(const setae_discrete *d);
/* issue 21: the phase of row k of a history (the CSV's phase column): "detached" when no pillar is
 * attached after one was (to the end of a run, or through a cycle's rest), else from the
 * prescribed value (delta0, or Q under force control, force != 0) between this row's time and
 * the next later one (the last row: the one before it): "loading" where it rises, "hold" where
 * it is constant, "unloading" where it falls. NULL for k >= n. */
const char *setae_discrete_rows_phase(const setae_discrete_row rows[], size_t n, int force,
                                      size_t k);
/* The same for row k of d's run, under its scene's control; NULL before a run or past the end. */
const char *setae_discrete_row_phase(const setae_discrete *d, size_t k);
size_t setae_discrete_npillar_rows(const setae_discrete *d);
const setae_pillar_row *setae_discrete_pillar_rows(const setae_discrete *d);
/* The estimated cost of a run (issue 18), before it: from the patch radius, the material, the
 * protocol and its time scales, with the integrator and linear algebra the run would choose.
 *   pillars   the patch's estimated count pi radius^2 / A_e;
 *   unknowns  pillars (m (1 + schapery) + 1) (+ 1 under force control), m the Prony terms;
 *   bytes     the memory of the run: the integrator's vectors, the engine's work arrays, the
 *             lattice, the FFT grids or the dense matrix and its factor (2 N^2 doubles);
 *   steps     the recurrence: its fixed steps T K / t_s exactly (T the end of the run, t_s the
 *             shortest time scale, K steps_per_scale); IDA and REDUCED: a model fitted to the
 *             measured runs (validation/README): (knots + 2 rings + log10(1 + T/t_s)) *
 *             10 (1 + log10(1/rtol)/2), rings = the contact radius at the largest approach over
 *             the spacing, + 1 (a factor ~3 either way on the scenes measured);
 *   pillar_steps  pillars * steps, the work bound's measure;
 *   over_work / over_memory  1 when pillar_steps > SETAE_DISCRETE_WORK_WARN or bytes >
 *             SETAE_DISCRETE_MEMORY_WARN (setae run then warns on stderr before the run; a run
 *             over the machine's physical memory is refused by create and by run). */
#define SETAE_DISCRETE_WORK_WARN 2e7   /* pillars x steps: about a minute of CPU (2.3 us each on
                                        * the N = 1e4 benchmark scene) */
#define SETAE_DISCRETE_MEMORY_WARN 1e9 /* bytes */
typedef struct {
  double pillars, unknowns, bytes, steps, pillar_steps, t_end;
  setae_discrete_method method;
  setae_discrete_linalg linalg;
  int over_work, over_memory;
  double bytes_limit; /* the machine's physical memory: a run above it is refused */
} setae_discrete_cost;
int setae_discrete_estimate(const setae_discrete *d, setae_discrete_cost *est);

/* One detachment event (issue 20, "avalanches as data"): an event instant at which pillars left
 * the punch (the contact at 0+ and instants with touches only have none; the final avalanche is
 * one). t and delta (delta0 after the instant; NaN under force control once no pillar is
 * attached, as in the rows); Q_before / Q_after the force just before and just after it (the
 * history's two rows at t); size the pillars attached before and free after it (net: a pillar
 * that left and re-attached at the instant is not counted); r_min, r_max the band of their
 * distances |x_j - x_p| from the punch centre [length]; clusters the number of connected groups
 * they form on the lattice (nearest neighbours: the 4 of the square lattice, the 6 of the
 * hexagonal one, by the sites' index pairs). The sizes sum to the detachments of the run, there
 * are summary.detach_events of them, and the largest is summary.largest_avalanche. */
typedef struct {
  double t, delta, Q_before, Q_after;
  size_t size;
  double r_min, r_max;
  size_t clusters;
} setae_discrete_avalanche;

/* The detachment events of the last run, in time order, their number in *n (NULL and 0 before a
 * successful run). */
const setae_discrete_avalanche *setae_discrete_avalanches(const setae_discrete *d, size_t *n);

/* The patch (valid after create). */
const setae_lattice_sites *setae_discrete_sites(const setae_discrete *d);


/* ---- issue 22: cyclic protocols (setae/protocol.h, setae_protocol_create_cyclic) -------------
 * A scene whose protocol is cyclic runs its cycles one after another on the reduced integrator
 * (AUTO or REDUCED; IDA and the recurrence refuse it with a message), each cycle one run of the
 * one-cycle protocol from the state the cycle before left: every pillar's internal variables,
 * Schapery's memories and the attached set. A cycle that retracts to full detachment ends at the
 * last pillar's detachment and then rests t_rest in free recovery (closed form: each u_ij decays
 * by e^{-t_rest/theta_i}); with delta_min the rest is part of the cycle's table. Fast Prony terms
 * are not merged (their state carries over). The rows, pillar snapshots (at times on the train's
 * clock; none during a rest without contact) and detachment events are those of every cycle on
 * the train's clock; the summary is the last cycle's, its times on the train's clock, its counts
 * (touch_events, detach_events, steps, solves, ...) summed over the cycles and its maxima
 * (largest_avalanche, n_contact_max, r_touch_max) over them. */
typedef struct {
  size_t cycle;          /* 1, 2, ... */
  double t_start;        /* its start on the train's clock */
  double t_length;       /* its run and its rest: the next cycle starts at t_start + t_length */
  double Q_m;            /* Q at the end of its hold */
  double Q_pulloff;      /* the minimum of Q on its retraction and rest (summary Q_pulloff) */
  double t_pulloff;      /* when, from the cycle's start */
  size_t detach_events, largest_avalanche;
  int detached;          /* 1 when no pillar is attached at its end */
} setae_discrete_cycle;

/* The cycles of the last run of a cyclic scene, their number in *n (NULL and 0 otherwise). */
const setae_discrete_cycle *setae_discrete_cycles(const setae_discrete *d, size_t *n);

/* The cyclic steady state: the state x at the start of a cycle (every pillar's internal
 * variables and Schapery memories; the attached set carried from one evaluation to the next)
 * that one cycle Pi maps onto itself, x = Pi(x), from the virgin state. Solvers:
 *   ANDERSON  KINSOL's fixed-point iteration (KIN_FP) with Anderson acceleration (KINSetMAA,
 *             depth maa);
 *   PLAIN     plain cycling x_{k+1} = Pi(x_k);
 *   NEWTON    KINSOL's Newton-Krylov (KIN_LINESEARCH, SPGMR, difference-quotient J v) on
 *             F(x) = Pi(x) - x (for a Pi that is smooth).
 * The residual is max_j |Pi(x) - x|_j / P_s (P_s the engine's force scale, E_inf* d_s / c0);
 * after the solve Pi(x*) is evaluated once more and x* is reported only when that residual is
 * within tol and the attached set repeats. */
typedef enum {
  SETAE_STEADY_ANDERSON = 0,
  SETAE_STEADY_PLAIN = 1,
  SETAE_STEADY_NEWTON = 2
} setae_steady_method;

typedef struct {
  setae_steady_method method;
  long max_cycles; /* evaluations of Pi allowed (default 200) */
  double tol;      /* on the residual (default 1e-12) */
  long maa;        /* Anderson's depth (default 5) */
} setae_steady_opts;

void setae_steady_opts_default(setae_steady_opts *o);

typedef struct {
  int converged;        /* 1: x* repeats (residual <= tol, the same attached set) */
  char status[48];      /* REPEATS (an evaluated state repeated, the solve stopped there),
                         * KIN_SUCCESS (KINSOL's own test), KINSOL's flag name of a failure
                         * (with " (max cycles)" when the evaluations reached max_cycles),
                         * PLAIN_MAXITER, ATTACHED_SET_CHANGES (the attached set does not
                         * repeat) or RESIDUAL_ABOVE_TOL (KINSOL stopped, its x does not) */
  long cycles;          /* evaluations of Pi by the solver (not counted: the virgin cycle that
                         * sets the patch up first, and a check of KINSOL's own iterate) */
  long iterations;      /* the solver's iterations */
  long restarts;        /* Anderson's restarts from its best state (its residual grew tenfold) */
  double residual;      /* of the check, max_j |Pi(x*) - x*|_j / P_s (the last one on failure) */
  double seconds;       /* wall time of the solve and its check */
  setae_discrete_cycle cycle; /* the steady cycle (t_start 0) */
  size_t n;             /* the state: n_pillars * m u's (then as many v's under schapery) */
  const double *x;      /* x* (valid until the next run or free; NULL unless converged) */
} setae_steady_result;

/* Runs the solve on a cyclic scene (SETAE_ERR_INVALID with a message otherwise); SETAE_OK when
 * it ran (converged or not: out->converged says), else a run's failure. */
int setae_discrete_steady_state(setae_discrete *d, const setae_steady_opts *o,
                                setae_steady_result *out);

#ifdef __cplusplus
}
#endif
#endif
