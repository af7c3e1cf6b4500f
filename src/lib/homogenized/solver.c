/* solver.c: drives SUNDIALS IDA through the protocol pieces and the contact phases (events). */
#include "setae/solver.h"

#include <ida/ida.h>
#include <float.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "util/grow.h"
#include "homogenized/digits.h"
#include "homogenized/model.h"
#include "homogenized/solver_hooks.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "util/nvec.h"
#include "util/fault.h"
#include "util/grid.h"
#include "util/numerics.h"

struct setae_solver {
  setae_scene *scene;
  double rtol;
  int rtol_set; /* rtol from setae_solver_set_rtol (else the scene's) */
  size_t n_req;
  double *t_req; /* explicit output times, or NULL */
  int event_rows;
  int summary_only; /* no rows at all */
  int direct;       /* the closed-form Schapery unloading point by point (default 1) */
  char msg[512];
  setae_summary sum;
  setae_row *rows;
  size_t nrows, caprows;
  int ok;
  long max_steps;
  int closed_form; /* loading stage of a displacement protocol from its closed form (default) */
  int cf_unloading; /* closed-form unloading stage where it applies (default) */
  double merge_tol; /* < 0: rtol / 10 */
  size_t n_pt, n_pr;
  double *t_pt; /* pressure times */
  setae_pressure_row *prows;
  size_t nprows, capprows;
  double t_fault; /* test hook (solver_hooks.h) */
  int fault_mode, fault_hit;
};

const char *setae_phase_name(setae_phase ph) {
  switch (ph) {
  case SETAE_PHASE_LOADING: return "loading";
  case SETAE_PHASE_PINNED: return "pinned";
  case SETAE_PHASE_RECEDING: return "receding";
  case SETAE_PHASE_DETACHED: return "detached";
  case SETAE_PHASE_HOLD: return "hold";
  }
  return "unknown";
}

int setae_solver_create(const setae_scene *scene, setae_solver **out) {
  setae_numerics_init();
  if (!out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (!scene) return SETAE_ERR_INVALID;
  int st = setae_scene_check(scene, NULL, 0);
  if (st) return st;
  /* the pillar-by-pillar array is the discrete engine's (setae/discrete.h), not this one's */
  if (setae_scene_foundation(scene) == SETAE_FOUNDATION_DISCRETE) return SETAE_ERR_UNSUPPORTED;
  setae_solver *s = setae_calloc(1, sizeof *s);
  if (!s) return SETAE_ERR_NOMEM;
  s->scene = setae_scene_clone(scene);
  if (!s->scene) {
    free(s);
    return SETAE_ERR_NOMEM;
  }
  s->rtol = scene->rtol;
  s->event_rows = 1;
  s->t_fault = INFINITY;
  s->max_steps = 2000000;
  s->closed_form = 1;
  s->cf_unloading = 1;
  s->merge_tol = -1;
  s->direct = 1;
  *out = s;
  return SETAE_OK;
}

int setae_solver_set_scene(setae_solver *s, const setae_scene *scene) {
  if (!s || !scene) return SETAE_ERR_INVALID;
  int st = setae_scene_check(scene, NULL, 0);
  if (st) return st;
  if (setae_scene_foundation(scene) == SETAE_FOUNDATION_DISCRETE) return SETAE_ERR_UNSUPPORTED;
  setae_scene *c = setae_scene_clone(scene);
  if (!c) return SETAE_ERR_NOMEM;
  setae_scene_free(&s->scene);
  s->scene = c;
  if (!s->rtol_set) s->rtol = c->rtol;
  s->ok = 0; /* the last run's results belong to the old scene */
  return SETAE_OK;
}

void setae_solver_free(setae_solver **s) {
  if (!s || !*s) return;
  setae_scene_free(&(*s)->scene);
  free((*s)->t_req);
  free((*s)->rows);
  free((*s)->t_pt);
  free((*s)->prows);
  free(*s);
  *s = NULL;
}

int setae_solver_set_rtol(setae_solver *s, double rtol) {
  if (!s || !(rtol >= 1e-14 && rtol <= 1e-2)) return SETAE_ERR_INVALID;
  s->rtol = rtol;
  s->rtol_set = 1;
  return SETAE_OK;
}

/* Validates sorted finite times >= 0 and replaces *dst with a copy (NULL for n = 0). */
static int copy_times(size_t n, const double t[], double **dst) {
  if (n && !t) return SETAE_ERR_INVALID;
  for (size_t k = 0; k < n; k++)
    if (!(isfinite(t[k]) && t[k] >= 0 && (k == 0 || t[k] >= t[k - 1]))) return SETAE_ERR_INVALID;
  double *c = NULL;
  if (n) {
    c = setae_malloc(n * sizeof *c);
    if (!c) return SETAE_ERR_NOMEM;
    memcpy(c, t, n * sizeof *t);
  }
  free(*dst);
  *dst = c;
  return SETAE_OK;
}

int setae_solver_set_output_times(setae_solver *s, size_t n, const double t[]) {
  if (!s) return SETAE_ERR_INVALID;
  int st = copy_times(n, t, &s->t_req);
  if (!st) s->n_req = n;
  return st;
}

int setae_solver_set_pressure_times(setae_solver *s, size_t n, const double t[], size_t nr) {
  if (!s || nr < 2) return SETAE_ERR_INVALID;
  int st = copy_times(n, t, &s->t_pt);
  if (!st) {
    s->n_pt = n;
    s->n_pr = nr;
  }
  return st;
}

size_t setae_solver_npressure(const setae_solver *s) { return s->ok ? s->nprows : 0; }
const setae_pressure_row *setae_solver_pressure(const setae_solver *s) {
  return s->ok ? s->prows : NULL;
}

static int add_prow(setae_solver *sv, double t, double r, double p) {
  setae_pressure_row *grown = setae_grow(sv->prows, &sv->capprows, sv->nprows, sizeof *grown);
  if (!grown) return SETAE_ERR_NOMEM;
  sv->prows = grown;
  setae_pressure_row *q = &sv->prows[sv->nprows++];
  q->t = t;
  q->r = r;
  q->p = p;
  return SETAE_OK;
}

int setae_solver_set_closed_form_loading(setae_solver *s, int on) {
  if (!s) return SETAE_ERR_INVALID;
  s->closed_form = on ? 1 : 0;
  return SETAE_OK;
}

int setae_solver_set_closed_form_unloading(setae_solver *s, int on) {
  if (!s) return SETAE_ERR_INVALID;
  s->cf_unloading = on ? 1 : 0;
  return SETAE_OK;
}

int setae_solver_set_merge_tol(setae_solver *s, double tol) {
  if (!s || !(tol >= 0 && tol <= 1e-2)) return SETAE_ERR_INVALID;
  s->merge_tol = tol;
  return SETAE_OK;
}

int setae_solver_set_max_steps(setae_solver *s, long max_steps) {
  if (!s || max_steps < 1) return SETAE_ERR_INVALID;
  s->max_steps = max_steps;
  return SETAE_OK;
}

int setae_solver_set_fault(setae_solver *s, double t_fault, int mode) {
  if (!s || isnan(t_fault)) return SETAE_ERR_INVALID;
  s->t_fault = t_fault;
  s->fault_hit = 0;
  s->fault_mode = mode;
  return SETAE_OK;
}

int setae_solver_set_direct_unloading(setae_solver *s, int on) {
  if (!s) return SETAE_ERR_INVALID;
  s->direct = on ? 1 : 0;
  return SETAE_OK;
}

int setae_solver_set_summary_only(setae_solver *s, int on) {
  if (!s) return SETAE_ERR_INVALID;
  s->summary_only = on ? 1 : 0;
  return SETAE_OK;
}

int setae_solver_set_event_rows(setae_solver *s, int on) {
  if (!s) return SETAE_ERR_INVALID;
  s->event_rows = on ? 1 : 0;
  return SETAE_OK;
}

const char *setae_solver_message(const setae_solver *s) { return s->msg; }
const setae_summary *setae_solver_summary(const setae_solver *s) { return s->ok ? &s->sum : NULL; }
size_t setae_solver_nrows(const setae_solver *s) { return s->ok ? s->nrows : 0; }
const setae_row *setae_solver_rows(const setae_solver *s) { return s->ok ? s->rows : NULL; }

/* ---------------------------------------------------------------------------------------------
 * One pass: integrate from 0+ to the end of the run, emitting rows at the requested times. */

enum { ROOT_INC = 0, ROOT_DETACH = 1, ROOT_QMIN = 2 };

/* A deferred emission of output rows: the requested times t with t < hi (or t <= hi when incl)
 * that earlier items have not taken, evaluated by the item's kind in the model context it was
 * recorded in; ITEM_ROW is an event row, computed when it happened. */
enum { ITEM_ROW = 0, ITEM_IDA, ITEM_LOAD, ITEM_TAIL, ITEM_DIRECT };
typedef struct {
  int kind, incl;
  double hi; /* absolute */
  /* the model context of the rows */
  setae_phase phase;
  size_t seg;
  int seg_force, clock_sq;
  double t_off, clk_te, clk_u0;
  /* ITEM_IDA: IDA's interpolating polynomial of the step, components n..2n (and d under force
   * control), as Taylor coefficients at tref on IDA's clock */
  double tref;
  int q;
  size_t off;
  /* ITEM_TAIL: the tail's leading order from the stop (finish_tail) */
  double Ts, ss, ds, dps;
  setae_row row; /* ITEM_ROW */
} defer_item;

typedef struct {
  setae_solver *sv;
  setae_model m;
  void *ida;
  SUNContext ctx;
  N_Vector yy, yp, atol, id, ytmp;
  SUNMatrix A;
  SUNLinearSolver LS;
  const double *tout;
  size_t nout, iout, ipt;
  int emit;
  /* one pass with the output times not known before the end (the run ends at detachment): the
   * rows are deferred, each emission of output rows recorded as an item (its kind, upper time
   * bound and the model context it needs), and evaluated at the equally spaced times over
   * [0, t_last] once t_last is known (replay_items); event rows are computed on the way */
  int defer;
  defer_item *items;
  size_t nitems, capitems;
  double *dcoef; /* Taylor coefficients of the IDA steps the IDA items use */
  size_t ndcoef, capdcoef;
  double d_tn, d_hu; /* the step the last stored coefficients belong to */
  int d_q;
  size_t d_off;
  long d_restarts;
  double *tout_own; /* the output times of the deferred rows */
  int direct;       /* the unloading stage by direct_unloading, without IDA */
  long d_evals, d_points; /* its evaluations of Schapery's functional, its grid points */
  double d_T, d_sv, d_sp; /* the last receding point solved with its slope ds/dT */
  double d_gv;            /* and the slope of the edge condition in v there */
  int roots[3]; /* root kinds active, in IDA's order */
  int nroots;
  double cand_t, cand_Q, cand_d, cand_a; /* running global minimum of Q on unloading */
  double cand_dt;                        /* its time since t_m */
  int cand_kink;
  double *scratch; /* 2 neq: y, y' filled from the closed forms (root functions, closed-form
                    * unloading), or y' on the integrator's clock (the residual on the
                    * square-root clock): the two formulations never meet in one pass */
  char ida_msg[256];
  /* the walk through the protocol pieces */
  double t_run_end; /* absolute */
  double t;         /* the integrator's time (clock T, see tabs) */
  double *Mk;       /* M_i at the loading knots (closed-form loading), or NULL */
  size_t k_start;   /* first protocol piece the integrator walks */
  int skip;         /* the loading stage came from its closed form */
  int unloading_started, finished;
  int fresh;        /* IDA was just (re)started: the next IDASolve takes a near tout */
  double atol_start; /* < 1: absolute tolerances scaled down on the first piece (force table) */
  double T_tail;     /* > 0: on the square-root clock, where the integration stops (tail) */
  long nsteps;
} pass_t;

static void ida_err_handler(int code, const char *module, const char *function, char *msg,
                            void *user) {
  pass_t *P = user;
  (void)code;
  snprintf(P->ida_msg, sizeof P->ida_msg, "%s: %s: %s", module, function, msg);
}

/* Dense Jacobian of the closed-form formulation (the DQ Jacobian elsewhere). */
static int jac_fn(sunrealtype t, sunrealtype cj, N_Vector y, N_Vector yp, N_Vector rr, SUNMatrix J,
                  void *user, N_Vector t1, N_Vector t2, N_Vector t3) {
  pass_t *P = user;
  (void)t1;
  (void)t2;
  (void)t3;
  if (!(isfinite(t) && isfinite(cj)) || setae_fault_fire(SETAE_FAULT_JACOBIAN)) return 1;
  const size_t neq = (size_t)SM_ROWS_D(J);
  double *Jd = SM_DATA_D(J);
  if (setae_model_jacobian_cf(&P->m, t, cj, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
                              N_VGetArrayPointer(rr), Jd, neq))
    return 1;
  for (size_t k = 0; k < neq * neq; k++) /* a non-finite entry: recoverable, never used */
    if (!isfinite(Jd[k])) return 1;
  return 0;
}

/* IDA residual. A non-finite residual is a recoverable error (IDA retries with a smaller step and
 * reports IDA_REP_RES_ERR or IDA_CONV_FAIL if it persists); it is never integrated over. */
static int res_fn(sunrealtype t, N_Vector y, N_Vector yp, N_Vector F, void *user) {
  pass_t *P = user;
  double *f = N_VGetArrayPointer(F);
  if (!isfinite(t)) return 1;
  if (setae_model_residual_clock(&P->m, t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), f,
                                 P->scratch))
    return 1;
  const size_t neq = setae_model_neq(&P->m);
  if (setae_model_abs_t(&P->m, t) >= P->sv->t_fault) P->sv->fault_hit = 1; /* once hit, the model stays broken */
  if (P->sv->fault_hit) {
    if (P->sv->fault_mode == 1) return -1;
    f[0] = NAN;
  }
  if (setae_fault_fire(SETAE_FAULT_RESIDUAL)) return 1;
  for (size_t i = 0; i < neq; i++)
    if (!isfinite(f[i])) return 1;
  return 0;
}

/* Root functions, each scaled to order 1 (SUNDIALS 6.4 multiplies the bracket values). A
 * non-finite t, state or value is an error (IDA_RTFUNC_FAIL), never a value: SUNDIALS' root loop
 * does not end on a NaN. */
static int root_fn(sunrealtype t, N_Vector y, N_Vector yp, sunrealtype *gout, void *user) {
  pass_t *P = user;
  setae_model *m = &P->m;
  if (!isfinite(t)) return 1;
  const int poison = setae_fault_fire(SETAE_FAULT_ROOT); /* injected: a NaN value */
  const double *Y = N_VGetArrayPointer(y), *YP = N_VGetArrayPointer(yp);
  if (m->cf) { /* IDA's interpolated y, y' of the closed-form parts replaced by the closed forms */
    const size_t neq = setae_model_neq(m);
    memcpy(P->scratch, Y, neq * sizeof *Y);
    memcpy(P->scratch + neq, YP, neq * sizeof *YP);
    setae_model_cf_fill(m, t, P->scratch, P->scratch + neq);
    Y = P->scratch;
    YP = P->scratch + neq;
  }
  for (int k = 0; k < P->nroots; k++) {
    switch (P->roots[k]) {
    case ROOT_INC: /* the active law's incubation condition, decreasing through 0 */
      gout[k] = setae_model_incubation_fn(m, Y, t);
      break;
    case ROOT_DETACH: gout[k] = Y[2 * m->n] / m->s_scale; break;
    default: /* dQ/dt, rising through 0 at a smooth minimum */
      gout[k] = setae_model_force_rate(m, Y, YP, t) * m->t_scale /
                (M_PI * m->k_inf * m->red_Q_scale);
      break;
    }
    if (poison) gout[k] = NAN;
    if (!isfinite(gout[k])) return 1;
  }
  return 0;
}

static int fail(pass_t *P, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(P->sv->msg, sizeof P->sv->msg, fmt, ap);
  va_end(ap);
  return SETAE_ERR_SOLVER;
}

/* t is absolute; IDA's own message counts time on its clock, from t_off (t_m, where the
 * unloading is in closed form), which the message then says */
static int ida_fail(pass_t *P, const char *fn, int flag, double t) {
  char *name = IDAGetReturnFlagName(flag), clock[64] = "";
  if (P->m.t_off != 0 && P->ida_msg[0])
    snprintf(clock, sizeof clock, "; IDA's clock starts at t = %.10g", P->m.t_off);
  int st = fail(P, "%s returned %s at t = %.10g%s%s%s", fn, name ? name : "?", t,
                P->ida_msg[0] ? " (" : "", P->ida_msg[0] ? P->ida_msg : "", clock);
  if (P->ida_msg[0]) strncat(P->sv->msg, ")", sizeof P->sv->msg - strlen(P->sv->msg) - 1);
  free(name);
  return st;
}

static int add_row(setae_solver *sv, double t, double d, double a, double Q, setae_phase ph,
                   int is_event) {
  setae_row *grown = setae_grow(sv->rows, &sv->caprows, sv->nrows, sizeof *grown);
  if (!grown) return SETAE_ERR_NOMEM;
  sv->rows = grown;
  setae_row *r = &sv->rows[sv->nrows++];
  r->t = t;
  r->delta = d;
  r->a = a;
  r->Q = Q;
  r->phase = ph;
  r->is_event = is_event;
  return SETAE_OK;
}

/* Times: T is the integrator's clock (model functions take it), t_abs the time reported
 * (T + t_off, or the requested output time itself). */
static double tabs(const pass_t *P, double T) { return setae_model_abs_t(&P->m, T); }

/* A new item for a deferred emission, with the model's context now; NULL when out of memory. */
static defer_item *push_item(pass_t *P, int kind, double hi, int incl) {
  defer_item *grown = setae_grow(P->items, &P->capitems, P->nitems, sizeof *grown);
  if (!grown) return NULL;
  P->items = grown;
  defer_item *it = &P->items[P->nitems++];
  const setae_model *m = &P->m;
  memset(it, 0, sizeof *it);
  it->kind = kind;
  it->hi = hi;
  it->incl = incl;
  it->phase = m->phase;
  it->seg = m->seg;
  it->seg_force = m->seg_force;
  it->clock_sq = m->clock_sq;
  it->t_off = m->t_off;
  it->clk_te = m->clk_te;
  it->clk_u0 = m->clk_u0;
  return it;
}

static void ctx_load(setae_model *m, const defer_item *c) {
  m->phase = c->phase;
  m->seg = c->seg;
  m->seg_force = c->seg_force;
  m->clock_sq = c->clock_sq;
  m->t_off = c->t_off;
  m->clk_te = c->clk_te;
  m->clk_u0 = c->clk_u0;
}

/* A row: added, or recorded as an item while the rows are deferred. */
static int put_row(pass_t *P, double t, double d, double a, double Q, setae_phase ph,
                   int is_event) {
  if (!P->defer) return add_row(P->sv, t, d, a, Q, ph, is_event);
  defer_item *it = push_item(P, ITEM_ROW, t, 1);
  if (!it) return SETAE_ERR_NOMEM;
  it->row = (setae_row){.t = t, .delta = d, .a = a, .Q = Q, .phase = ph, .is_event = is_event};
  return SETAE_OK;
}

static int row_from_state(pass_t *P, double T, double t_abs, const double *y, int is_event) {
  setae_model *m = &P->m;
  double s = y[2 * m->n];
  return put_row(P, t_abs, setae_model_delta(m, y, T), sqrt(s > 0 ? s : 0),
                 setae_model_force(m, y, T), m->phase, is_event);
}

/* the components an output row needs: M_i and s (n..2n), and d under force control */
static size_t row_nv(const setae_model *m) { return m->n + 1 + (m->force ? 1 : 0); }

/* The IDA item's polynomial: the last step's, as Taylor coefficients at its end from IDAGetDky
 * (the same polynomial IDAGetDky evaluates in the step; shared by the items of one step). */
static int store_step(pass_t *P, defer_item *it) {
  const setae_model *m = &P->m;
  double tn, hu;
  int q;
  if (IDAGetCurrentTime(P->ida, &tn) < 0 || IDAGetLastStep(P->ida, &hu) < 0 ||
      IDAGetLastOrder(P->ida, &q) < 0)
    return fail(P, "IDAGetCurrentTime/IDAGetLastStep failed");
  if (P->ndcoef && tn == P->d_tn && hu == P->d_hu && q == P->d_q &&
      P->sv->sum.restarts == P->d_restarts) {
    it->tref = tn;
    it->q = q;
    it->off = P->d_off;
    return SETAE_OK;
  }
  const size_t nv = row_nv(m), need = (size_t)(q + 1) * nv;
  while (P->ndcoef + need > P->capdcoef) {
    double *grown = setae_grow(P->dcoef, &P->capdcoef, P->capdcoef, sizeof *grown);
    if (!grown) return SETAE_ERR_NOMEM;
    P->dcoef = grown;
  }
  double *c = P->dcoef + P->ndcoef, fact = 1;
  for (int k = 0; k <= q; k++) {
    if (k > 0) fact *= k;
    int flag = IDAGetDky(P->ida, tn, k, P->ytmp);
    if (flag < 0) return ida_fail(P, "IDAGetDky", flag, tabs(P, tn));
    const double *d = N_VGetArrayPointer(P->ytmp) + m->n;
    for (size_t v = 0; v < nv; v++) c[(size_t)k * nv + v] = d[v] / fact;
  }
  it->tref = P->d_tn = tn;
  it->q = P->d_q = q;
  it->off = P->d_off = P->ndcoef;
  P->d_hu = hu;
  P->d_restarts = P->sv->sum.restarts;
  P->ndcoef += need;
  return SETAE_OK;
}

/* y (components n..2n, and d) at T from the item's polynomial */
static void eval_step(const pass_t *P, const defer_item *it, double T, double *y) {
  const size_t nv = row_nv(&P->m);
  const double *c = P->dcoef + it->off, x = T - it->tref;
  for (size_t v = 0; v < nv; v++) {
    double val = c[(size_t)it->q * nv + v];
    for (int k = it->q - 1; k >= 0; k--) val = val * x + c[(size_t)k * nv + v];
    y[P->m.n + v] = val;
  }
}

/* Output rows at the requested times in (.., hi) (or (.., hi] when incl) from IDA's dense output
 * of the current step (it NULL), or from the item's stored polynomial. */
static int rows_ida(pass_t *P, double hi, int incl, const defer_item *it) {
  while (P->iout < P->nout && (P->tout[P->iout] < hi || (incl && P->tout[P->iout] == hi))) {
    double to = P->tout[P->iout], To = setae_model_clock_T(&P->m, to);
    double *y = N_VGetArrayPointer(P->ytmp);
    if (it) {
      eval_step(P, it, To, y);
    } else {
      int flag = IDAGetDky(P->ida, To, 0, P->ytmp);
      if (flag < 0) return ida_fail(P, "IDAGetDky", flag, to);
    }
    setae_model_cf_fill(&P->m, To, y, NULL);
    int st = row_from_state(P, To, to, y, 0);
    if (st) return st;
    P->iout++;
  }
  return SETAE_OK;
}

/* Pressure profile at t from the state y (edge-history lookup for every r). */
static int pressure_profile(pass_t *P, double t, double t_abs, const double *y) {
  setae_model *m = &P->m;
  double s = y[2 * m->n];
  if (m->phase == SETAE_PHASE_DETACHED || !(s > 0)) return add_prow(P->sv, t_abs, 0.0, 0.0);
  size_t nr = P->sv->n_pr;
  double a = sqrt(s);
  for (size_t j = 0; j < nr; j++) {
    double r = a * (double)j / (double)(nr - 1), u = r * r;
    setae_model_edge_history(m, u, t);
    int st = add_prow(P->sv, t_abs, r, m->k_inf * setae_model_pressure_at(m, y, t, u));
    if (st) return st;
  }
  return SETAE_OK;
}

/* Emits requested output times in (.., tret] from IDA's dense output. */
static int emit_until(pass_t *P, double Tret, int inclusive) {
  if (!P->emit) return SETAE_OK;
  const double tret = tabs(P, Tret);
  while (P->ipt < P->sv->n_pt &&
         (P->sv->t_pt[P->ipt] < tret || (inclusive && P->sv->t_pt[P->ipt] == tret))) {
    double to = P->sv->t_pt[P->ipt], To = setae_model_clock_T(&P->m, to);
    int flag = IDAGetDky(P->ida, To, 0, P->ytmp);
    if (flag < 0) return ida_fail(P, "IDAGetDky", flag, to);
    setae_model_cf_fill(&P->m, To, N_VGetArrayPointer(P->ytmp), NULL);
    int st = pressure_profile(P, To, to, N_VGetArrayPointer(P->ytmp));
    if (st) return st;
    P->ipt++;
  }
  if (P->defer) {
    defer_item *it = push_item(P, ITEM_IDA, tret, inclusive);
    if (!it) return SETAE_ERR_NOMEM;
    return store_step(P, it);
  }
  return rows_ida(P, tret, inclusive, NULL);
}

static int event_rows_on(const pass_t *P) {
  return P->emit && P->sv->event_rows && !P->sv->summary_only;
}

static int emit_event(pass_t *P, double t, const double *y) {
  if (!event_rows_on(P)) return SETAE_OK;
  return row_from_state(P, t, tabs(P, t), y, 1);
}

static void consider_min(pass_t *P, double t, const double *y, int kink) {
  setae_model *m = &P->m;
  if (m->law == SETAE_ADHESION_NONE || m->phase == SETAE_PHASE_LOADING) return;
  double Q = setae_model_force(m, y, t);
  if (isnan(P->cand_Q) || Q < P->cand_Q) {
    double s = y[2 * m->n];
    P->cand_Q = Q;
    P->cand_t = tabs(P, t);
    P->cand_dt = setae_model_cf_x(m, t);
    P->cand_d = setae_model_delta(m, y, t);
    P->cand_a = sqrt(s > 0 ? s : 0);
    P->cand_kink = kink;
  }
}

static void accumulate_stats(pass_t *P) {
  long v;
  setae_summary *S = &P->sv->sum;
  if (!P->ida) return; /* the unloading solved point by point: no IDA */
  if (IDAGetNumSteps(P->ida, &v) == IDA_SUCCESS) S->steps += v;
  if (IDAGetNumResEvals(P->ida, &v) == IDA_SUCCESS) S->residual_evals += v;
  if (IDAGetNumLinResEvals(P->ida, &v) == IDA_SUCCESS) S->residual_evals += v;
  if (IDAGetNumJacEvals(P->ida, &v) == IDA_SUCCESS) S->jac_evals += v;
  if (IDAGetNumNonlinSolvIters(P->ida, &v) == IDA_SUCCESS) S->nonlin_iters += v;
  if (IDAGetNumErrTestFails(P->ida, &v) == IDA_SUCCESS) S->err_test_fails += v;
  if (IDAGetNumNonlinSolvConvFails(P->ida, &v) == IDA_SUCCESS) S->nonlin_conv_fails += v;
  if (IDAGetNumGEvals(P->ida, &v) == IDA_SUCCESS) S->root_evals += v;
}

/* (Re)starts IDA at t with consistent values for the active phase and its root functions. */
static int restart(pass_t *P, double t, int first) {
  setae_model *m = &P->m;
  double *y = N_VGetArrayPointer(P->yy), *yp = N_VGetArrayPointer(P->yp);
  if (setae_model_consistent(m, t, y, yp))
    return fail(P, "no consistent contact radius for phase %s at t = %.10g",
                setae_phase_name(m->phase), tabs(P, t));
  int flag;
  if (first) {
    flag = IDAInit(P->ida, res_fn, t, P->yy, P->yp);
    if (flag < 0) return ida_fail(P, "IDAInit", flag, tabs(P, t));
  } else {
    accumulate_stats(P);
    P->sv->sum.restarts++;
    flag = IDAReInit(P->ida, t, P->yy, P->yp);
    if (flag < 0) return ida_fail(P, "IDAReInit", flag, tabs(P, t));
  }
  if (m->cf && m->t_off != 0 && m->phase == SETAE_PHASE_RECEDING) {
    /* only a^2 is in the error test: IDA's own first step, 0.5/||y'||, is of order rtol times
     * the receding time and takes ~log2(1/rtol)/2 doublings to grow; a first-order step with a
     * local error of about rtol s (s'' ~ s'/T, T = s/|s'|) is h ~ sqrt(rtol) T */
    const double s = y[2 * m->n], sp = fabs(yp[2 * m->n]);
    if (s > 0 && sp > 0) {
      double h0 = 0.5 * sqrt(P->sv->rtol) * s / sp;
      if (h0 > 0.05 * m->t_scale) h0 = 0.05 * m->t_scale;
      if ((flag = IDASetInitStep(P->ida, h0)) < 0) return ida_fail(P, "IDASetInitStep", flag, tabs(P, t));
    }
  } else if ((flag = IDASetInitStep(P->ida, 0.0)) < 0) { /* 0: IDA's own estimate */
    return ida_fail(P, "IDASetInitStep", flag, tabs(P, t));
  }
  int dirs[3];
  P->nroots = 0;
  if (m->phase == SETAE_PHASE_PINNED) {
    P->roots[P->nroots] = ROOT_INC;
    dirs[P->nroots++] = -1;
  }
  if (m->phase == SETAE_PHASE_RECEDING) {
    P->roots[P->nroots] = ROOT_DETACH;
    dirs[P->nroots++] = -1;
  }
  if (m->law != SETAE_ADHESION_NONE &&
      (m->phase == SETAE_PHASE_PINNED || m->phase == SETAE_PHASE_RECEDING)) {
    P->roots[P->nroots] = ROOT_QMIN;
    dirs[P->nroots++] = +1;
  }
  flag = IDARootInit(P->ida, P->nroots, P->nroots ? root_fn : NULL);
  if (flag < 0) return ida_fail(P, "IDARootInit", flag, tabs(P, t));
  P->fresh = 1;
  if (P->nroots) {
    flag = IDASetRootDirection(P->ida, dirs);
    if (flag < 0) return ida_fail(P, "IDASetRootDirection", flag, tabs(P, t));
  }
  return SETAE_OK;
}

static void record_event(double *dst_t, double *dst_d, double *dst_a, double *dst_Q, pass_t *P,
                         double t, const double *y) {
  setae_model *m = &P->m;
  double s = y[2 * m->n];
  *dst_t = tabs(P, t);
  *dst_d = setae_model_delta(m, y, t);
  *dst_a = sqrt(s > 0 ? s : 0);
  *dst_Q = setae_model_force(m, y, t);
}

/* The loading stage of a displacement protocol in closed form. On a linear piece of rate r from
 * t_k, with s = 2 R delta0 (eq. 29):
 *   X_i(t_k + h) = e^{-h/tau} X_i(t_k) + tau r (1 - e^{-h/tau}),
 *   M_i(t_k + h) = e^{-h/tau} M_i(t_k) + 2 R g_i r [v_k tau (1 - e^{-h/tau}) + r tau (h - tau (1 - e^{-h/tau}))],
 * from X_i(0+) = v_0 and M_i(0+) = g_i R v_0^2. Mk holds M_i at the loading knots. */
static void loading_state(const setae_model *m, const double *Mk, double t, double *y) {
  const setae_protocol *p = m->prot;
  const double *tk = setae_protocol_knot_times(p), *vk = setae_protocol_knot_values(p);
  const size_t n = m->n;
  size_t k = setae_protocol_segment(p, t);
  if (k > m->nk_load - 1) k = m->nk_load - 1;
  if (k + 1 < m->nk_load && t >= tk[k + 1]) k++;
  const double h = t - tk[k], r = k + 1 < m->nk_load ? setae_protocol_rate_on(p, k) : 0.0;
  for (size_t i = 0; i < n; i++) {
    const double ta = m->tau[i], em = -expm1(-h / ta), e = exp(-h / ta);
    y[i] = e * m->X_knot[k * n + i] + ta * r * em;
    y[n + i] = e * Mk[k * n + i] + 2 * m->R * m->g[i] * r * (vk[k] * ta * em + r * ta * (h - ta * em));
  }
  y[2 * n] = 2 * m->R * (vk[k] + r * h);
  for (size_t v = m->iz; v < setae_model_neq(m); v++) y[v] = 0.0;
}

/* Force-controlled loading: stores the step just taken as IDA's own interpolating polynomial
 * (Taylor coefficients from IDAGetDky), for the exact edge-history lookup on unloading. */
static int push_history(pass_t *P) {
  setae_model *m = &P->m;
  double tn, hu;
  int q;
  if (IDAGetCurrentTime(P->ida, &tn) < 0 || IDAGetLastStep(P->ida, &hu) < 0 ||
      IDAGetLastOrder(P->ida, &q) < 0)
    return fail(P, "IDAGetCurrentTime/IDAGetLastStep failed");
  if (m->nhist && tn <= m->hist[m->nhist - 1].t1) return SETAE_OK;
  double coef[6 * 64];
  double *c = coef;
  size_t nv = m->n + 1, need = (size_t)(q + 1) * nv;
  if (need > sizeof coef / sizeof *coef) {
    c = setae_malloc(need * sizeof *c);
    if (!c) return SETAE_ERR_NOMEM;
  }
  double fact = 1;
  for (int k = 0; k <= q; k++) {
    if (k > 0) fact *= k;
    int flag = IDAGetDky(P->ida, tn, k, P->ytmp);
    if (flag < 0) {
      if (c != coef) free(c);
      return ida_fail(P, "IDAGetDky", flag, tn);
    }
    const double *d = N_VGetArrayPointer(P->ytmp);
    c[(size_t)k * nv] = d[2 * m->n] / fact;
    for (size_t i = 0; i < m->n; i++) c[(size_t)k * nv + 1 + i] = d[i] / fact;
  }
  int st = setae_model_hist_push(m, tn - hu, tn, q, c);
  if (c != coef) free(c);
  return st;
}

/* Schapery law on unloading: stores the step just taken as IDA's polynomial of
 * Ah = A - A(t_m) and of the moments, for the lookup of the memory integral's lower limit. */
static int push_unloading_history(pass_t *P) {
  setae_model *m = &P->m;
  double tn, hu;
  int q;
  if (IDAGetCurrentTime(P->ida, &tn) < 0 || IDAGetLastStep(P->ida, &hu) < 0 ||
      IDAGetLastOrder(P->ida, &q) < 0)
    return fail(P, "IDAGetCurrentTime/IDAGetLastStep failed");
  if (m->nuh && tn <= m->uh[m->nuh - 1].t1) return SETAE_OK;
  const size_t nv = 1 + m->nmom;
  double *c = setae_malloc((size_t)(q + 1) * nv * sizeof *c);
  if (!c) return SETAE_ERR_NOMEM;
  double fact = 1;
  for (int k = 0; k <= q; k++) {
    if (k > 0) fact *= k;
    int flag = IDAGetDky(P->ida, tn, k, P->ytmp);
    if (flag < 0) {
      free(c);
      return ida_fail(P, "IDAGetDky", flag, tn);
    }
    const double *d = N_VGetArrayPointer(P->ytmp);
    /* A^(k) = delta0^(k) + sum g_i X_i^(k); delta0 is linear on the piece (displacement control) */
    double A = m->force ? d[setae_model_id(m)] : 0.0;
    if (!m->force) A = k == 0 ? setae_model_delta(m, d, tn) : (k == 1 ? setae_model_rate(m, NULL) : 0.0);
    for (size_t i = 0; i < m->n; i++) A += m->g[i] * d[i];
    if (k == 0) A -= m->A_m;
    c[(size_t)k * nv] = A / fact;
    for (size_t v = 0; v < m->nmom; v++) c[(size_t)k * nv + 1 + v] = d[m->iz + v] / fact;
  }
  int st = setae_model_uhist_push(m, tn - hu, tn, q, c);
  free(c);
  return st;
}

/* Switches from loading to the unloading phase at t_m (the state y is continuous). */
static int begin_unloading(pass_t *P, double t, const double *y) {
  setae_model *m = &P->m;
  setae_summary *S = &P->sv->sum;
  record_event(&S->t_m, &S->delta_m, &S->a_m, &S->Q_m, P, t, y);
  m->s_m = y[2 * m->n];
  if (m->force) {
    m->d_hold = y[setae_model_id(m)];
    m->s0 = fmin(m->s0, m->s_m);
  }
  m->A_m = setae_model_A(m, y, t);
  if (m->cf) {
    int st = setae_model_cf_begin(m, y);
    if (st) return st;
    S->terms_merged = m->n_merged;
    S->merge_bound = m->merge_bound;
  }
  if (m->law != SETAE_ADHESION_NONE) {
    m->phase = SETAE_PHASE_PINNED;
    if (m->law == SETAE_ADHESION_SLP && m->dl_max <= 0) { /* eq. 5 holds at once */
      m->phase = SETAE_PHASE_RECEDING;
      record_event(&S->t_inc, &S->delta_inc, &S->a_inc, &S->Q_inc, P, t, y);
      S->dt_inc = 0.0;
      consider_min(P, t, y, 1);
    }
  } else {
    m->phase = SETAE_PHASE_RECEDING;
  }
  return SETAE_OK;
}

static void pass_free(pass_t *P) {
  if (P->ida) IDAFree(&P->ida);
  if (P->LS) SUNLinSolFree(P->LS);
  if (P->A) SUNMatDestroy(P->A);
  if (P->yy) N_VDestroy(P->yy);
  if (P->yp) N_VDestroy(P->yp);
  if (P->atol) N_VDestroy(P->atol);
  if (P->id) N_VDestroy(P->id);
  if (P->ytmp) N_VDestroy(P->ytmp);
  if (P->ctx) SUNContext_Free(&P->ctx);
  free(P->scratch);
  free(P->items);
  free(P->dcoef);
  free(P->tout_own);
  setae_model_free(&P->m);
}

/* The largest DAE the dense direct solver is given: neq^2 doubles of Jacobian and O(neq^3) work
 * per factorization. 500 unknowns (20 Prony terms with Schapery's n(n+2) moment states, the
 * broadest spectrum the benchmarks run in that formulation) cost 2 MB and ~40 ms per
 * factorization; the audit's 60-term scene (3841 unknowns) took more than 20 s. */
#define SETAE_DENSE_MAX 500

/* The digits the double-precision model keeps (issue 18, item 5; validation/README.md). The
 * contact's geometry and memory are differences of numbers of the size of the displacement scale
 * D (m->delta_scale: the largest |delta0| of a displacement protocol, sqrt(Q_max/(pi k_inf R))
 * under force control): the edge elongation s/(2R) - delta0, the pressure delta0 - v/(2R) +
 * sum g_i (X_i - E_i), and the force pi k_inf (s delta0 - s^2/(4R) + sum M_i). Each carries an
 * absolute rounding error of ~DBL_EPSILON D, while the answer lives on the law's own length:
 * dl_max (slp), p_c/k_inf (pc, schapery), or for law none the retraction lag V sum g_i tau_i.
 * The pull-off force then has a relative error of about DBL_EPSILON D / L (measured: 0.05 to 0.8
 * times that on winkler_slp from D/L = 1.5e9 to 1.5e15; the sign is lost at 1.5e17), so a run is
 * refused where DBL_EPSILON D / L > rtol, the digits asked for. On the absolute clock (every
 * unloading but the closed-form one, which counts t - t_m exactly) delta0 also carries
 * DBL_EPSILON t_m r, r = D/t_scale the unloading rate, refused in the same way. */
static int digits_check(pass_t *P) {
  const setae_model *m = &P->m;
  const setae_scene *sc = P->sv->scene;
  const double rtol = P->sv->rtol, D = m->delta_scale;
  double L = NAN;
  const char *what = NULL, *key = NULL;
  char lbuf[96];
  /* the retraction lag V sum g_i tau_i: the viscous part of the pressure under steady
   * unloading, on which a slow pull-off happens whatever the law (and law none detaches) */
  const double rate = m->shr ? m->V : D / m->t_scale;
  double lag = 0;
  for (size_t i = 0; i < m->n; i++) lag += m->g[i] * m->tau[i];
  lag *= rate;
  if (m->law == SETAE_ADHESION_SLP && m->dl_max > 0) {
    L = m->dl_max;
    what = "max(dl_max, the retraction lag V sum g_i tau_i)";
    key = "dl_max";
  } else if (m->law == SETAE_ADHESION_PC || m->law == SETAE_ADHESION_SCHAPERY) {
    L = m->pc;
    what = "max(p_c/k_inf, the retraction lag V sum g_i tau_i)";
    key = "p_c";
  } else {
    L = 0;
    what = "the retraction lag V sum g_i tau_i";
    key = "V";
  }
  if (!(L >= lag)) L = lag;
  if (!(L > 0) || !what) return SETAE_OK; /* no length of its own: every answer is on D's scale */
  const double lim = rtol / DBL_EPSILON; /* the largest D/L (or t_m r/L) kept to rtol */
  snprintf(lbuf, sizeof lbuf, "%s = %.3g", what, L);
  if (m->law == SETAE_ADHESION_SCHAPERY) {
    /* Schapery's G = p_c^2 compares squares: DBL_EPSILON (D/L)^2, and the receding edge is lost
     * altogether (a positive pull-off at the kink) from D/L = 1.4e4 to 4e4 whatever rtol
     * (measured on schapery_winkler at p_c/k_inf = 0.05 and 0.5): the bound is never looser than
     * DBL_EPSILON (D/L)^2 <= 1e-9, D/L <= 2.1e3 */
    const double lim2 = sqrt(fmin(rtol, 1e-9) / DBL_EPSILON);
    if (!(D / L <= lim2)) {
      snprintf(P->sv->msg, sizeof P->sv->msg,
               "the displacement scale D = %.3g is %.3g times %s: Schapery's criterion G = p_c^2 "
               "compares squared pressures of size (k_inf D)^2, which keep only DBL_EPSILON "
               "(D/L)^2 = %.3g of p_c^2, above min(rtol, 1e-9) = %.3g (the bound: D/L <= "
               "sqrt(min(rtol, 1e-9)/DBL_EPSILON) = %.3g, D <= %.3g): reduce %s or enlarge p_c",
               D, D / L, lbuf, DBL_EPSILON * (D / L) * (D / L), fmin(rtol, 1e-9), lim2, lim2 * L,
               m->force ? "Q_max" : "delta_max");
      return SETAE_ERR_UNSUPPORTED;
    }
  }
  if ((m->law == SETAE_ADHESION_PC || m->law == SETAE_ADHESION_SCHAPERY) && !m->cf &&
      m->pc > 0 && !(rtol * (D / m->pc) * (D / m->pc) <= 1)) {
    /* a critical-pressure law pulls off at the end of contact, Q_off ~ -pi k_inf R L^2 (L =
     * p_c/k_inf; the edge tensile by ~p_c, the contact radius ~ sqrt(2 R L)), (L/D)^2 of the
     * force scale; with the internal variables integrated, Q carries ~1e-2 rtol of its scale
     * (measured, issue 18 round two), so the pull-off keeps ~1e-2 rtol (D/L)^2 of itself */
    snprintf(P->sv->msg, sizeof P->sv->msg,
             "the displacement scale D = %.3g is %.3g times p_c/k_inf = %.3g: the pull-off of a "
             "critical-pressure law is (L/D)^2 = %.3g of the force scale, below rtol = %.3g, the "
             "accuracy of the integrated force (the bound: rtol (D/L)^2 <= 1, D <= %.3g): "
             "reduce %s, enlarge p_c, or tighten rtol",
             D, D / m->pc, m->pc, (m->pc / D) * (m->pc / D), rtol, m->pc / sqrt(rtol),
             m->force ? "Q_max" : "delta_max");
    return SETAE_ERR_UNSUPPORTED;
  }
  int st = setae_digits_bound(D, L, lbuf, rtol, m->force ? "Q_max" : "delta_max", key,
                              P->sv->msg, sizeof P->sv->msg);
  if (st) return st;
  const double tu = setae_protocol_t_unload(sc->protocol), r = D / m->t_scale;
  if (!m->cf && isfinite(tu) && tu > 0 && r > 0 && !(tu * r / L <= lim)) {
    snprintf(P->sv->msg, sizeof P->sv->msg,
             "the unloading starts at t_unload = %.3g, where the absolute clock resolves time to "
             "DBL_EPSILON t_unload and delta0 (rate %.3g) to %.3g, which is %.3g of %s, above "
             "rtol = %.3g (the bound: t_unload <= rtol L/(DBL_EPSILON rate) = %.3g): shorten the "
             "hold, or loosen rtol",
             tu, r, DBL_EPSILON * tu * r, DBL_EPSILON * tu * r / L, lbuf, rtol, lim * L / r);
    return SETAE_ERR_UNSUPPORTED;
  }
  return SETAE_OK;
}

/* Step 1: the model, the SUNDIALS context, the vectors and the IDA memory. Every constructor is
 * checked for NULL before its result is passed on; the ALLOC fault site reaches them all. */
static int pass_open(pass_t *P) {
  setae_solver *sv = P->sv;
  setae_summary *S = &sv->sum;
  int st = setae_model_init(&P->m, sv->scene, sv->cf_unloading ? 0 : SETAE_MODEL_INTEGRATED);
  if (st) return st;
  S->closed_form_unloading = P->m.cf;
  S->terms = P->m.n;
  P->m.merge_tol = sv->merge_tol < 0 ? 0.1 * sv->rtol : sv->merge_tol;
  const size_t neq = setae_model_neq(&P->m);
  S->unknowns = neq;
  if (neq > SETAE_DENSE_MAX) {
    /* the most terms that fit: neq = iz + nmom with iz = 2n + 1 (+ n + 1 under force control)
     * and nmom = n (n + 2) */
    size_t nfit = 0;
    while ((nfit + 1) * (nfit + 3) + (P->m.force ? 3 : 2) * (nfit + 1) + 1 <= SETAE_DENSE_MAX)
      nfit++;
    fail(P, "the DAE of this scene has %zu unknowns, above the dense solver's limit of %d "
                   "(%zu Prony terms; Schapery's memory needs n(n+2) = %zu moment states "
                   "because the unloading is not one displacement ramp): fit at most %zu Prony "
                   "terms, or unload in one displacement ramp (closed form, no moment states)",
                neq, SETAE_DENSE_MAX, P->m.n, P->m.nmom, nfit);
    return SETAE_ERR_UNSUPPORTED; /* refused before anything is allocated */
  }
  if (P->m.law == SETAE_ADHESION_SCHAPERY && !(P->m.pc >= 1e-6 * P->m.delta_scale)) {
    /* G = p_c^2 is then below the rounding noise of Schapery's functional (~1e-16 of
     * (k_inf delta)^2, cancellation in the memory integral) and the receding edge condition is
     * degenerate; to this order the law is law = none */
    snprintf(P->sv->msg, sizeof P->sv->msg,
             "p_c = %.3g is below 1e-6 of the pressure scale k_inf delta = %.3g, where Schapery's "
             "criterion cannot be resolved in double precision and equals law = none to that "
             "order: use law = none, or a larger p_c",
             P->m.pc * P->m.k_inf, P->m.k_inf * P->m.delta_scale);
    return SETAE_ERR_UNSUPPORTED;
  }
  if ((st = digits_check(P))) return st; /* refused before anything is allocated */
  if (setae_fault_fire(SETAE_FAULT_ALLOC) || SUNContext_Create(NULL, &P->ctx)) {
    P->ctx = NULL;
    return SETAE_ERR_NOMEM;
  }
  N_Vector *v[5] = {&P->yy, &P->yp, &P->atol, &P->id, &P->ytmp};
  for (int k = 0; k < 5; k++) {
    *v[k] = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : setae_nvec_new((sunindextype)neq, P->ctx);
    if (!*v[k]) return SETAE_ERR_NOMEM;
  }
  P->scratch = setae_malloc(2 * neq * sizeof *P->scratch);
  if (!P->scratch) return SETAE_ERR_NOMEM;
  return SETAE_OK;
}

/* Step 2: the state at 0+ (the jump enters every internal variable exactly), the absolute
 * tolerances on each variable's own scale and the differential/algebraic split. Returns the
 * start time t0 in *t0 (0, or a tiny t0 for a force table from Q = 0). */
static void initial_state(pass_t *P, double *t0_out) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  const size_t n = m->n;
  const setae_protocol *prot = sv->scene->protocol;
  double *y = N_VGetArrayPointer(P->yy);
  double *at = N_VGetArrayPointer(P->atol), *idv = N_VGetArrayPointer(P->id);
  const double v0 = setae_protocol_knot_values(prot)[0];
  double d0 = v0, t0 = 0.0;
  if (m->force) {
    d0 = sqrt(v0 * m->rho / (M_PI * m->k_inf * m->R)); /* eq. 32 at 0+: Phi(0) = rho */
    if (!(v0 > 0)) {
      /* a force table from Q = 0: delta0 ~ sqrt(t) is singular at 0; start at a tiny t0 with
       * the glassy small-time solution (relative error O(t0/tau_min)) */
      double c = setae_protocol_rate_on(prot, 0), tmin = INFINITY;
      for (size_t i = 0; i < n; i++) tmin = fmin(tmin, m->tau[i]);
      if (!isfinite(tmin)) tmin = setae_protocol_knot_times(prot)[1];
      t0 = 1e-14 * fmin(tmin, setae_protocol_knot_times(prot)[1]);
      d0 = sqrt(c * t0 * m->rho / (M_PI * m->k_inf * m->R));
    }
  }
  for (size_t i = 0; i < n; i++) {
    y[i] = d0;
    y[n + i] = m->g[i] * m->R * d0 * d0;
    at[i] = sv->rtol * m->delta_scale;
    at[n + i] = sv->rtol * m->red_Q_scale;
    idv[i] = idv[n + i] = 1.0;
  }
  y[2 * n] = 2 * m->R * d0;
  at[2 * n] = sv->rtol * m->s_scale;
  idv[2 * n] = 0.0;
  for (size_t v = 0; v < m->nmom; v++) {
    size_t k = v / (n + 2), j = v % (n + 2);
    y[m->iz + v] = 0.0;
    at[m->iz + v] = sv->rtol * m->theta[k] * m->delta_scale * (j == 0 ? m->delta_scale : 1.0);
    idv[m->iz + v] = 1.0;
  }
  if (m->force) {
    size_t id = setae_model_id(m);
    y[id] = d0;
    at[id] = sv->rtol * m->delta_scale;
    idv[id] = 1.0;
    for (size_t k = 0; k < n; k++) {
      y[id + 1 + k] = t0 > 0 ? setae_protocol_rate_on(prot, 0) * t0 : v0;
      at[id + 1 + k] = sv->rtol * m->Q_scale;
      idv[id + 1 + k] = 1.0;
    }
  }
  if (t0 > 0) {
    /* delta0 ~ sqrt(t) from ~1e-7 of its scale at t0: with the absolute tolerances of the
     * variables' full scales the first decades would be below them, uncontrolled, and the
     * Newton matrix (d/d delta0 of pi k R delta0^2, proportional to delta0) would collapse with
     * them; keep the error test relative on the first piece (the atol is restored at t_1) */
    P->atol_start = fmax(1e-3 * d0 / m->delta_scale, 1e-300);
    for (size_t v = 0; v < setae_model_neq(m); v++) at[v] *= P->atol_start;
  }
  m->seg = 0;
  m->phase = SETAE_PHASE_LOADING;
  *t0_out = t0;
}

/* Output rows at the requested times <= hi on the closed-form loading stage. */
static int rows_load(pass_t *P, double hi) {
  setae_model *m = &P->m;
  double *yt = N_VGetArrayPointer(P->ytmp);
  while (P->iout < P->nout && P->tout[P->iout] <= hi) {
    const double to = P->tout[P->iout];
    loading_state(m, P->Mk, to, yt);
    m->seg = setae_protocol_segment(m->prot, to);
    int st = row_from_state(P, to, to, yt, 0);
    if (st) return st;
    P->iout++;
  }
  return SETAE_OK;
}

static int emit_load(pass_t *P, double hi) {
  if (!P->emit) return SETAE_OK;
  if (!P->defer) return rows_load(P, hi);
  return push_item(P, ITEM_LOAD, hi, 1) ? SETAE_OK : SETAE_ERR_NOMEM;
}

/* Step 3: the loading stage of a displacement protocol from its closed form (no integration
 * there): the rows and pressure profiles it covers, and the state at its end, where the
 * integrator starts (P->t, P->k_start). */
static int closed_form_loading(pass_t *P) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  const size_t n = m->n, nl = m->nk_load;
  const setae_protocol *prot = sv->scene->protocol;
  const double *tk = setae_protocol_knot_times(prot), *vk = setae_protocol_knot_values(prot);
  double *y = N_VGetArrayPointer(P->yy);
  int st;
  double *Mk = P->Mk = setae_malloc(nl * n * sizeof *Mk);
  if (!Mk) return SETAE_ERR_NOMEM;
  for (size_t i = 0; i < n; i++) Mk[i] = m->g[i] * m->R * vk[0] * vk[0];
  for (size_t k = 1; k < nl; k++) {
    m->seg = k - 1;
    const double h = tk[k] - tk[k - 1], r = setae_protocol_rate_on(prot, k - 1);
    for (size_t i = 0; i < n; i++) {
      const double ta = m->tau[i], em = -expm1(-h / ta), e = exp(-h / ta);
      Mk[k * n + i] = e * Mk[(k - 1) * n + i] +
                      2 * m->R * m->g[i] * r * (vk[k - 1] * ta * em + r * ta * (h - ta * em));
    }
  }
  const double t_skip = tk[nl - 1];
  double *yt = N_VGetArrayPointer(P->ytmp);
  /* the output rows up to each inner knot, then the knot's breakpoint row: in time order */
  for (size_t j = 1; j + 1 < nl; j++) {
    if ((st = emit_load(P, tk[j]))) return st;
    if (!event_rows_on(P)) continue;
    loading_state(m, Mk, tk[j], yt);
    m->seg = j;
    if ((st = emit_event(P, tk[j], yt))) return st;
  }
  if ((st = emit_load(P, t_skip))) return st;
  while (P->emit && P->ipt < sv->n_pt && sv->t_pt[P->ipt] <= t_skip) {
    loading_state(m, Mk, sv->t_pt[P->ipt], yt);
    m->seg = setae_protocol_segment(prot, sv->t_pt[P->ipt]);
    if ((st = pressure_profile(P, sv->t_pt[P->ipt], sv->t_pt[P->ipt], yt))) return st;
    P->ipt++;
  }
  loading_state(m, Mk, t_skip, y);
  m->seg = nl - 2; /* the last loading piece, which ends at t_skip */
  P->t = t_skip;
  P->k_start = nl - 1;
  sv->sum.closed_form_loading = 1;
  return SETAE_OK;
}

/* Step 4: IDA's first start, the dense linear solver (analytic Jacobian in the closed-form
 * formulation), the error-test split and the tolerances. */
static int ida_setup(pass_t *P) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  const size_t n = m->n, neq = setae_model_neq(m);
  double *idv = N_VGetArrayPointer(P->id);
  int st, flag;
  P->ida = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : IDACreate(P->ctx);
  if (!P->ida) return SETAE_ERR_NOMEM;
  if ((flag = IDASetErrHandlerFn(P->ida, ida_err_handler, P)) < 0)
    return ida_fail(P, "IDASetErrHandlerFn", flag, 0);
  if ((st = restart(P, P->t, 1))) return st;
  P->A = setae_fault_fire(SETAE_FAULT_ALLOC)
             ? NULL
             : SUNDenseMatrix((sunindextype)neq, (sunindextype)neq, P->ctx);
  if (!P->A) return SETAE_ERR_NOMEM; /* checked before SUNLinSol_Dense may see it */
  P->LS = setae_fault_fire(SETAE_FAULT_ALLOC) ? NULL : SUNLinSol_Dense(P->yy, P->A, P->ctx);
  if (!P->LS) return SETAE_ERR_NOMEM;
  if ((flag = IDASetLinearSolver(P->ida, P->LS, P->A)) < 0)
    return ida_fail(P, "IDASetLinearSolver", flag, 0);
  if (m->cf && (flag = IDASetJacFn(P->ida, jac_fn)) < 0) return ida_fail(P, "IDASetJacFn", flag, 0);
  if (m->cf && P->skip) {
    /* from t_m on X_i and M_i are closed forms of t and s: only s is an approximation, so only
     * s enters the local error test (IDA's suppressalg leaves out the components with id 0;
     * the id vector serves nothing else here, IDACalcIC is not used) */
    for (size_t v = 0; v < neq; v++) idv[v] = 0.0;
    idv[2 * n] = 1.0;
    if ((flag = IDASetSuppressAlg(P->ida, SUNTRUE)) < 0)
      return ida_fail(P, "IDASetSuppressAlg", flag, 0);
  }
  if ((flag = IDASVtolerances(P->ida, sv->rtol, P->atol)) < 0 ||
      (flag = IDASetUserData(P->ida, P)) < 0 || (flag = IDASetId(P->ida, P->id)) < 0 ||
      (flag = IDASetMaxNumSteps(P->ida, 1000000)) < 0)
    return ida_fail(P, "IDA setup", flag, 0);
  if ((flag = IDASetNoInactiveRootWarn(P->ida)) < 0)
    return ida_fail(P, "IDASetNoInactiveRootWarn", flag, 0);
  return SETAE_OK;
}

/* The roots IDA reported at t: detachment ends the run, the end of incubation switches the edge
 * to receding (and restarts IDA), a smooth minimum of Q is a pull-off candidate. */
static int handle_roots(pass_t *P) {
  setae_model *m = &P->m;
  setae_summary *S = &P->sv->sum;
  const double t = P->t, *y = N_VGetArrayPointer(P->yy);
  int st, info[3] = {0, 0, 0};
  int flag = IDAGetRootInfo(P->ida, info);
  if (flag < 0) return ida_fail(P, "IDAGetRootInfo", flag, tabs(P, t));
  S->events++;
  int detach = 0, inc = 0;
  for (int r = 0; r < P->nroots; r++) {
    if (!info[r]) continue;
    if (P->roots[r] == ROOT_DETACH) detach = 1;
    if (P->roots[r] == ROOT_INC) inc = 1;
    if (P->roots[r] == ROOT_QMIN) consider_min(P, t, y, 0);
  }
  if ((st = emit_event(P, t, y))) return st;
  if (detach) {
    S->t_end = tabs(P, t);
    S->dt_end = setae_model_cf_x(m, t);
    S->delta_end = setae_model_delta(m, y, t);
    S->detached = 1;
    m->phase = SETAE_PHASE_DETACHED;
    P->finished = 1;
    return SETAE_OK;
  }
  if (inc) {
    record_event(&S->t_inc, &S->delta_inc, &S->a_inc, &S->Q_inc, P, t, y);
    S->dt_inc = setae_model_cf_x(m, t);
    consider_min(P, t, y, 1);
    m->phase = SETAE_PHASE_RECEDING;
    if ((st = restart(P, t, 0))) return st;
  }
  return SETAE_OK;
}

/* Output rows at the requested times <= te (= it->hi) on the tail (finish_tail). */
static int rows_tail(pass_t *P, const defer_item *it) {
  setae_model *m = &P->m;
  const double u0 = m->clk_u0, te = it->hi;
  while (P->iout < P->nout && P->tout[P->iout] <= te) {
    const double to = P->tout[P->iout++], To = setae_model_clock_T(m, to);
    const double sT = it->ss * (u0 - To) / (u0 - it->Ts);
    int st = add_row(P->sv, to, it->ds + it->dps * (To - it->Ts), sqrt(sT > 0 ? sT : 0),
                     setae_model_Qprescribed(m, To), to < te ? m->phase : SETAE_PHASE_DETACHED, 0);
    if (st) return st;
  }
  return SETAE_OK;
}

/* The tail of a force-controlled unloading to Q = 0 (see integrate_piece): from the stop at
 * T_s to t_e, s = s_s (u0 - T)/(u0 - T_s) and delta0 = delta0_s + delta0'(T_s) (T - T_s), the
 * leading order of a^2 ~ sqrt(Q), with Q itself the prescribed force; the contact is lost at
 * t_e exactly, where Q = 0 (a contact that carries no force has no area, law none). */
static int finish_tail(pass_t *P) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  setae_summary *S = &sv->sum;
  const double *y = N_VGetArrayPointer(P->yy), *yp = N_VGetArrayPointer(P->yp);
  const double Ts = P->t, ss = y[2 * m->n], ds = setae_model_delta(m, y, Ts), dps = yp[setae_model_id(m)];
  const double u0 = m->clk_u0, te = m->clk_te;
  int st;
  if (P->emit) {
    defer_item tail = {.hi = te, .Ts = Ts, .ss = ss, .ds = ds, .dps = dps};
    defer_item *it = P->defer ? push_item(P, ITEM_TAIL, te, 1) : &tail;
    if (!it) return SETAE_ERR_NOMEM;
    it->Ts = Ts;
    it->ss = ss;
    it->ds = ds;
    it->dps = dps;
    if (!P->defer && (st = rows_tail(P, it))) return st;
  }
  while (P->emit && P->ipt < sv->n_pt && sv->t_pt[P->ipt] <= te) /* p ~ 0 on a vanishing disc */
    if ((st = add_prow(sv, sv->t_pt[P->ipt++], 0.0, 0.0))) return st;
  S->t_end = te;
  S->dt_end = te - m->t_m;
  S->t_tail = setae_model_abs_t(m, Ts);
  S->delta_end = ds + dps * (u0 - Ts);
  S->detached = 1;
  m->phase = SETAE_PHASE_DETACHED;
  P->t = u0;
  P->finished = 1;
  if (event_rows_on(P)) return put_row(P, te, S->delta_end, 0.0, 0.0, SETAE_PHASE_DETACHED, 1);
  return SETAE_OK;
}

/* ---------------------------------------------------------------------------------------------
 * The closed-form Schapery unloading solved point by point. On one displacement ramp after a
 * closed-form loading, X_i, M_i and Schapery's functional G(v, t) of every point are closed forms
 * (model_cf.c, schapery_cf.c), so the DAE that IDA would integrate has one unknown, a^2 = s, fixed
 * by an algebraic condition at each time: s = s_m while pinned, G(s, t) = p_c^2 while receding.
 * Every quantity is then a function of t that can be evaluated exactly, and the events are roots
 * of such functions: the end of incubation G(s_m, t) = p_c^2, detachment G(0, t) = p_c^2 (the
 * centre fails), the smooth minima of Q, dQ/dt = Q_t + Q_s s' = 0 with s' = -G_t/G_s. They are
 * bracketed on a grid of the step cap the IDA path uses (0.05 t_scale, or a quarter of the time
 * since t_m: IDA's steps, within which its root search sees one sign change, are no longer) and
 * located by Brent's method to roundoff. No IDA memory is created. */

/* Brent's zeroin on [a, b], f(a) fa and f(b) fb of opposite signs (or one of them 0): the root to
 * tol + 4 eps |x| (or the point an interpolation step below that tolerance reaches). NaN when f
 * is not finite or 200 iterations do not converge. */
static double zeroin(double (*f)(double, void *), void *par, double a, double b, double fa,
                     double fb, double tol) {
  if (fa == 0) return a;
  if (fb == 0) return b;
  if (!(isfinite(fa) && isfinite(fb)) || (fa > 0) == (fb > 0)) return NAN;
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; it++) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (fabs(fc) < fabs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tl = 2 * DBL_EPSILON * fabs(b) + 0.5 * tol, xm = 0.5 * (c - b);
    if (fabs(xm) <= tl || fb == 0) return b;
    if (fabs(e) >= tl && fabs(fa) > fabs(fb)) {
      double p, q, r, sr = fb / fa;
      if (a == c) {
        p = 2 * xm * sr;
        q = 1 - sr;
      } else {
        q = fa / fc;
        r = fb / fc;
        p = sr * (2 * xm * q * (q - r) - (b - a) * (r - 1));
        q = (q - 1) * (r - 1) * (sr - 1);
      }
      if (p > 0) q = -q;
      else p = -p;
      if (2 * p < fmin(3 * xm * q - fabs(tl * q), fabs(e * q))) {
        e = d;
        d = p / q;
        /* an interpolation step (inside the bracket) below the tolerance: its error is of a
         * higher order than the step (superlinear convergence), so b + d is the root; the
         * bisections that would shrink the bracket's far end are not needed */
        if (fabs(d) <= tl) return b + d;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    b += fabs(d) > tl ? d : (xm > 0 ? tl : -tl);
    fb = f(b, par);
    if (!isfinite(fb)) return NAN;
  }
  return NAN;
}

typedef struct {
  pass_t *P;
  double T, v, s_hi;
  int pinned, fail;
} dpar;

/* G(v, T)/p_c^2 - 1: the receding edge's condition (negative inside the contact) */
static double d_edge(pass_t *P, double T, double v) {
  P->d_evals++;
  const double pc2 = P->m.pc * P->m.pc;
  return setae_model_schapery_G_cf(&P->m, T, v) / pc2 - 1;
}
static double d_edge_v(double v, void *vp) {
  dpar *q = vp;
  return d_edge(q->P, q->T, v);
}
static double d_edge_T(double T, void *vp) {
  dpar *q = vp;
  return d_edge(q->P, T, q->v);
}

/* s at T on the receding branch below s_hi (s(T) <= s_hi, the contact only recedes): 0 once the
 * centre has failed; NaN on a failure. The root is bracketed from the prediction of the last
 * solved point and its slope (P->d_T, d_sv, d_sp), expanding the step until the sign changes,
 * and then located by Brent's method on the bracket. */
static double d_s(pass_t *P, double T, double s_hi) {
  dpar q = {.P = P, .T = T};
  const double tol = 1e-15 * P->m.s_m;
  double g = P->d_sv + (isfinite(P->d_sp) ? P->d_sp * (T - P->d_T) : 0.0);
  double h0 = NAN; /* the centre's condition, evaluated when the bracket reaches it */
  if (!(g > 0 && g < s_hi)) {
    h0 = d_edge(P, T, 0.0);
    if (!(h0 < 0)) return isfinite(h0) ? 0.0 : NAN;
    const double hh = d_edge(P, T, s_hi);
    if (!isfinite(hh)) return NAN;
    if (hh <= 0) return s_hi; /* the edge holds where it is */
    return zeroin(d_edge_v, &q, 0.0, s_hi, h0, hh, tol);
  }
  double hg = d_edge(P, T, g);
  if (!isfinite(hg)) return NAN;
  if (hg == 0) return g;
  /* secant iterations from the prediction, started with the slope dG/dv of the last point: a
   * few evaluations; the bracket below when they leave (0, s_hi) or do not settle */
  if (isfinite(P->d_gv) && P->d_gv > 0) {
    double x = g, hx = hg, slope = P->d_gv;
    for (int it = 0; it < 8; it++) {
      const double xn = x - hx / slope;
      if (!(xn > 0 && xn < s_hi)) break;
      if (fabs(xn - x) <= tol + 4 * DBL_EPSILON * xn) return xn;
      const double hn = d_edge(P, T, xn);
      if (!isfinite(hn)) return NAN;
      if (hn == 0) return xn;
      if (hn != hx) slope = (hn - hx) / (xn - x);
      if (!(slope > 0)) break;
      x = xn;
      hx = hn;
    }
    g = x;
    hg = hx;
  }
  double step = fmax(1e-6 * P->m.s_m, 0.1 * fabs(g - P->d_sv));
  for (int it = 0; it < 60; it++) {
    /* hg > 0: the point g has failed, the edge lies below it; else above */
    double g2 = hg > 0 ? g - step : g + step;
    if (hg > 0 && !(g2 > 0)) {
      h0 = d_edge(P, T, 0.0);
      if (!(h0 < 0)) return isfinite(h0) ? 0.0 : NAN;
      return zeroin(d_edge_v, &q, 0.0, g, h0, hg, tol);
    }
    if (hg < 0 && !(g2 < s_hi)) {
      const double hh = d_edge(P, T, s_hi);
      if (!isfinite(hh)) return NAN;
      if (hh <= 0) return s_hi;
      return zeroin(d_edge_v, &q, g, s_hi, hg, hh, tol);
    }
    const double h2 = d_edge(P, T, g2);
    if (!isfinite(h2)) return NAN;
    if ((h2 > 0) != (hg > 0) || h2 == 0)
      return g2 < g ? zeroin(d_edge_v, &q, g2, g, h2, hg, tol)
                    : zeroin(d_edge_v, &q, g, g2, hg, h2, tol);
    g = g2;
    hg = h2;
    step *= 4;
  }
  return NAN;
}

/* y (and y' with s' = sp, if yp) at T with contact area s, from the closed forms */
static void d_state(pass_t *P, double T, double s, double sp, double *y, double *yp) {
  y[2 * P->m.n] = s;
  if (yp) yp[2 * P->m.n] = sp;
  setae_model_cf_fill(&P->m, T, y, yp);
}

/* dQ/dT at T with contact area s (scaled as IDA's root function): s' = 0 pinned, else
 * -G_t/G_s, G_t in closed form (schapery_cf.c) and G_s from differences on [0, s_m] (step
 * ~ eps^(1/3) of s_m: central where they fit, else one-sided of second order; error ~ 1e-10) */
static double d_qrate(pass_t *P, double T, double s, int pinned) {
  setae_model *m = &P->m;
  double sp = 0;
  if (!pinned && s > 0) {
    const double ev = 6e-6 * m->s_m;
    double GT;
    P->d_evals++;
    setae_model_schapery_G_cf_dt(m, T, s, &GT);
    const double gT = GT / (m->pc * m->pc);
    /* G is evaluated only on [0, s_m], the points that have been in contact: at and just
     * after the end of incubation s + ev would reach beyond a_m^2, where G has a kink (those
     * points were never compressed), and a central difference across it gets dG/dv, and with
     * it the sign of dQ/dt, wrong: a smooth minimum of Q just after t_inc was then missed */
    double gv;
    if (s + ev <= m->s_m && s - ev > 0)
      gv = (d_edge(P, T, s + ev) - d_edge(P, T, s - ev)) / (2 * ev);
    else if (s + ev > m->s_m && s - 2 * ev > 0) /* one-sided, second order, from below */
      gv = (3 * d_edge(P, T, s) - 4 * d_edge(P, T, s - ev) + d_edge(P, T, s - 2 * ev)) /
           (2 * ev);
    else /* near the centre: one-sided, second order, from above */
      gv = (-3 * d_edge(P, T, s) + 4 * d_edge(P, T, s + ev) - d_edge(P, T, s + 2 * ev)) /
           (2 * ev);
    sp = gv != 0 ? -gT / gv : NAN;
    P->d_T = T; /* the prediction of the next d_s */
    P->d_sv = s;
    P->d_sp = sp;
    P->d_gv = gv;
  }
  double *y = P->scratch, *yp = P->scratch + setae_model_neq(m);
  d_state(P, T, s, sp, y, yp);
  return setae_model_force_rate(m, y, yp, T) * m->t_scale / (M_PI * m->k_inf * m->red_Q_scale);
}

static double d_qrate_fn(double T, void *vp) {
  dpar *q = vp;
  double s = q->pinned ? q->P->m.s_m : d_s(q->P, T, q->s_hi);
  if (!(s > 0)) {
    q->fail = 1;
    return NAN;
  }
  return d_qrate(q->P, T, s, q->pinned);
}

static double d_inc_fn(double T, void *vp) {
  dpar *q = vp;
  return -d_edge(q->P, T, q->P->m.s_m); /* decreasing through 0 at the end of incubation */
}

/* Output rows (and pressure profiles) at the requested times in (.., hi) or (.., hi] (absolute),
 * from the closed forms in the active phase, s below s_hi */
static int rows_direct(pass_t *P, double hi, int incl, double s_hi) {
  setae_model *m = &P->m;
  double *y = N_VGetArrayPointer(P->ytmp);
  /* the rows' evaluations are not the run's: neither counted nor in the cache (so that the
   * run is the same with and without rows) */
  const long evals = P->d_evals;
  const int cache = m->cf_cache_on;
  m->cf_cache_on = 0;
  while (P->iout < P->nout && (P->tout[P->iout] < hi || (incl && P->tout[P->iout] == hi))) {
    const double to = P->tout[P->iout], To = setae_model_clock_T(m, to);
    const double s = m->phase == SETAE_PHASE_PINNED ? m->s_m : d_s(P, To, s_hi);
    if (isnan(s)) return fail(P, "no contact radius for the receding edge at t = %.10g", to);
    d_state(P, To, s, 0, y, NULL);
    int st = row_from_state(P, To, to, y, 0);
    if (st) return st;
    P->iout++;
  }
  P->d_evals = evals;
  m->cf_cache_on = cache;
  return SETAE_OK;
}

static int emit_direct(pass_t *P, double Thi, int incl, double s_hi) {
  if (!P->emit) return SETAE_OK;
  setae_model *m = &P->m;
  const double hi = tabs(P, Thi);
  double *y = N_VGetArrayPointer(P->ytmp);
  const long evals = P->d_evals;
  const int cache = m->cf_cache_on;
  m->cf_cache_on = 0;
  while (P->ipt < P->sv->n_pt &&
         (P->sv->t_pt[P->ipt] < hi || (incl && P->sv->t_pt[P->ipt] == hi))) {
    const double to = P->sv->t_pt[P->ipt], To = setae_model_clock_T(m, to);
    const double s = m->phase == SETAE_PHASE_PINNED ? m->s_m : d_s(P, To, s_hi);
    if (isnan(s)) return fail(P, "no contact radius for the receding edge at t = %.10g", to);
    d_state(P, To, s, 0, y, NULL);
    int st = pressure_profile(P, To, to, y);
    if (st) return st;
    P->ipt++;
  }
  P->d_evals = evals;
  m->cf_cache_on = cache;
  if (!P->defer) return rows_direct(P, hi, incl, s_hi);
  defer_item *it = push_item(P, ITEM_DIRECT, hi, incl);
  if (!it) return SETAE_ERR_NOMEM;
  it->ss = s_hi;
  return SETAE_OK;
}

/* The unloading piece from T = 0 (t_m) to T_end (integrator clock), as IDA's path would walk
 * it: the same events, candidates, rows and summary entries. */
static int direct_unloading(pass_t *P, double T_end) {
  setae_model *m = &P->m;
  setae_summary *S = &P->sv->sum;
  double *y = N_VGetArrayPointer(P->yy), *yp = N_VGetArrayPointer(P->yp);
  const double tolT = 1e-15 * m->t_scale;
  double T = P->t, s = m->s_m;
  int st;
  d_state(P, T, s, 0, y, yp);
  consider_min(P, T, y, 0);
  if ((st = emit_event(P, T, y))) return st;
  int pinned = m->phase == SETAE_PHASE_PINNED;
  double fi = -d_edge(P, T, m->s_m), q = d_qrate(P, T, s, pinned);
  for (;;) {
    if (++P->d_points > P->sv->max_steps)
      return fail(P, "the direct unloading took more than %ld points at t = %.10g",
                  P->sv->max_steps, tabs(P, T));
    const double T1 = fmin(T + fmax(0.05 * m->t_scale, 0.25 * T), T_end);
    dpar par = {.P = P, .s_hi = s, .pinned = pinned};
    double s1 = s, fi1 = fi, T_ev = INFINITY, T_det = INFINITY;
    if (pinned) {
      fi1 = -d_edge(P, T1, m->s_m);
      if (!isfinite(fi1))
        return fail(P, "Schapery's functional is not finite at t = %.10g", tabs(P, T1));
      if (fi > 0 && fi1 <= 0) T_ev = zeroin(d_inc_fn, &par, T, T1, fi, fi1, tolT);
    } else {
      const double h0 = d_edge(P, T1, 0.0);
      if (!isfinite(h0))
        return fail(P, "Schapery's functional is not finite at t = %.10g", tabs(P, T1));
      if (h0 >= 0) { /* the centre fails in (T, T1]: detachment */
        par.v = 0.0;
        T_det = zeroin(d_edge_T, &par, T, T1, d_edge(P, T, 0.0), h0, tolT);
        s1 = 0;
      } else {
        s1 = d_s(P, T1, s);
      }
    }
    if (isnan(T_ev) || isnan(T_det) || isnan(s1))
      return fail(P, "no root of the direct unloading's conditions near t = %.10g", tabs(P, T));
    /* a smooth minimum of Q before the other events of (T, T1] */
    const double T_top = fmin(T1, fmin(T_ev, T_det));
    double Tq_hi = T_top;
    if (T_top > T && T_det <= T1) Tq_hi = T + 0.999 * (T_det - T); /* s > 0 there */
    double q1 = q, T_q = INFINITY;
    if (Tq_hi == T1 && !pinned) q1 = s1 > 0 ? d_qrate(P, T1, s1, 0) : NAN;
    else if (Tq_hi > T) q1 = d_qrate_fn(Tq_hi, &par);
    if (par.fail || !isfinite(q1))
      return fail(P, "dQ/dt is not finite near t = %.10g", tabs(P, Tq_hi));
    double Tq_lo = T, q_lo = q;
    if (T_det <= T1 && q1 < 0 && Tq_hi > T) {
      /* Q still falls at 0.999 of the way to detachment: the contact ends at Q = 0 with a
       * tensile edge (Q ~ pi s (p_edge + k_inf Psi s/(4R)) < 0 for small s), so the least Q is
       * a smooth minimum later still, at s ~ 2R p_c sqrt(Psi(0))/(k_inf Psi) -- for a small p_c
       * within 1e-4 of the interval of T_det (validation/README.md, issue 18 round two). Walk
       * towards T_det in steps of 1e-3 of the rest until dQ/dt turns; the last tensile state
       * is a candidate where it never does. */
      double gap = T_det - Tq_hi;
      Tq_lo = Tq_hi;
      q_lo = q1;
      while (gap > tolT) {
        gap *= 1e-3;
        const double Tn = T_det - gap;
        if (!(Tn > Tq_lo)) break;
        const double qn = d_qrate_fn(Tn, &par);
        if (par.fail || !isfinite(qn)) { /* no contact left to evaluate: the end is here */
          par.fail = 0;
          break;
        }
        if (qn >= 0) {
          Tq_hi = Tn;
          q1 = qn;
          break;
        }
        Tq_lo = Tn;
        q_lo = qn;
      }
      if (q1 < 0) { /* no turn found: the last state evaluated, the last tensile one */
        const double sl = d_s(P, Tq_lo, s);
        if (sl > 0) {
          d_state(P, Tq_lo, sl, 0, y, yp);
          consider_min(P, Tq_lo, y, 0);
        }
      }
    }
    if (q_lo < 0 && q1 >= 0) {
      T_q = zeroin(d_qrate_fn, &par, Tq_lo, Tq_hi, q_lo, q1, 1e4 * tolT);
      if (isnan(T_q) || par.fail) return fail(P, "no root of dQ/dt near t = %.10g", tabs(P, T));
    }
    if (T_q < T_top || (T_q == T1 && T_ev > T1 && T_det > T1)) {
      const double sq = pinned ? m->s_m : d_s(P, T_q, s);
      if (!(sq > 0))
        return fail(P, "no contact radius at the minimum of Q near t = %.10g", tabs(P, T_q));
      if ((st = emit_direct(P, T_q, 1, s))) return st;
      d_state(P, T_q, sq, 0, y, yp);
      S->events++;
      consider_min(P, T_q, y, 0);
      if ((st = emit_event(P, T_q, y))) return st;
      T = T_q;
      s = sq;
      fi = pinned ? -d_edge(P, T, m->s_m) : fi;
      q = 0.0; /* the root just handled does not fire again */
      continue;
    }
    if (T_ev <= T1) { /* the end of incubation */
      if ((st = emit_direct(P, T_ev, 1, s))) return st;
      d_state(P, T_ev, m->s_m, 0, y, yp);
      S->events++;
      if ((st = emit_event(P, T_ev, y))) return st;
      record_event(&S->t_inc, &S->delta_inc, &S->a_inc, &S->Q_inc, P, T_ev, y);
      S->dt_inc = setae_model_cf_x(m, T_ev);
      consider_min(P, T_ev, y, 1);
      m->phase = SETAE_PHASE_RECEDING;
      pinned = 0;
      T = T_ev;
      s = m->s_m;
      P->d_T = T;
      P->d_sv = s;
      P->d_sp = P->d_gv = NAN;
      q = d_qrate(P, T, s, 0);
      continue;
    }
    if (T_det <= T1) {
      if ((st = emit_direct(P, T_det, 1, s))) return st;
      d_state(P, T_det, 0.0, 0, y, yp);
      S->events++;
      if ((st = emit_event(P, T_det, y))) return st;
      S->t_end = tabs(P, T_det);
      S->dt_end = setae_model_cf_x(m, T_det);
      S->delta_end = setae_model_delta(m, y, T_det);
      S->detached = 1;
      m->phase = SETAE_PHASE_DETACHED;
      P->finished = 1;
      P->t = T_det;
      break;
    }
    const int last = T1 >= T_end;
    if ((st = emit_direct(P, T1, last, s))) return st;
    T = T1;
    s = s1;
    fi = fi1;
    q = q1;
    if (last) {
      d_state(P, T, s, 0, y, yp);
      P->t = T;
      break;
    }
  }
  S->steps += P->d_points;
  S->residual_evals += P->d_evals;
  return SETAE_OK;
}

/* direct_unloading; when it fails (SETAE_ERR_SOLVER: a root it cannot bracket, a non-finite
 * value), everything recorded since t_m is put back and IDA is set up to take the piece from
 * t_m: returns 1 then, else direct_unloading's status. */
static int direct_try(pass_t *P, double T_end) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  const size_t neq = setae_model_neq(m), nrows = sv->nrows, nprows = sv->nprows;
  const size_t nitems = P->nitems, iout = P->iout, ipt = P->ipt;
  const setae_summary S0 = sv->sum;
  const double cand[6] = {P->cand_t, P->cand_Q, P->cand_d, P->cand_a, P->cand_dt, P->t};
  const int kink = P->cand_kink;
  const setae_phase ph = m->phase;
  double *y0 = setae_malloc(2 * neq * sizeof *y0);
  if (!y0) return SETAE_ERR_NOMEM;
  memcpy(y0, N_VGetArrayPointer(P->yy), neq * sizeof *y0);
  memcpy(y0 + neq, N_VGetArrayPointer(P->yp), neq * sizeof *y0);
  m->cf_cache_on = 1;
  int st = direct_unloading(P, T_end);
  m->cf_cache_on = 0;
  if (st == SETAE_ERR_SOLVER) {
    sv->nrows = nrows;
    sv->nprows = nprows;
    P->nitems = nitems;
    P->iout = iout;
    P->ipt = ipt;
    sv->sum = S0;
    sv->sum.direct_unloading = 0;
    sv->sum.unknowns = neq;
    P->cand_t = cand[0];
    P->cand_Q = cand[1];
    P->cand_d = cand[2];
    P->cand_a = cand[3];
    P->cand_dt = cand[4];
    P->t = cand[5];
    P->cand_kink = kink;
    P->finished = 0;
    m->phase = ph;
    memcpy(N_VGetArrayPointer(P->yy), y0, neq * sizeof *y0);
    memcpy(N_VGetArrayPointer(P->yp), y0 + neq, neq * sizeof *y0);
    P->direct = 0;
    P->d_points = P->d_evals = 0;
    sv->msg[0] = '\0';
    st = ida_setup(P);
    if (st == SETAE_OK) st = 1;
  }
  free(y0);
  return st;
}

/* Step 5, per protocol piece k: switch to the piece (and to unloading at t_m), restart IDA there
 * and step to the piece's end (an IDA stop time), handling roots and emitting output on the
 * way. */
static int integrate_piece(pass_t *P, size_t k) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  const size_t n = m->n;
  const setae_protocol *prot = sv->scene->protocol;
  const size_t nk = setae_protocol_nknots(prot);
  const double *tk = setae_protocol_knot_times(prot);
  double *y = N_VGetArrayPointer(P->yy);
  int st, flag;
  double t_seg_end = (k + 1 < nk) ? tk[k + 1] : P->t_run_end;
  if (t_seg_end > P->t_run_end) t_seg_end = P->t_run_end;
  if (!(t_seg_end > tabs(P, P->t))) {
    if (tabs(P, P->t) >= P->t_run_end) P->finished = 1;
    return SETAE_OK;
  }
  if (k > 0) {
    m->seg = k;
    m->seg_force = m->force && !(m->shr && k >= 1);
    if (!P->unloading_started && tk[k] >= m->t_m) {
      P->unloading_started = 1;
      if ((st = begin_unloading(P, P->t, y))) return st;
      if (m->cf && P->skip) { /* from here on the integrator's clock starts at t_m */
        m->t_off = P->t;
        P->t = 0.0;
      }
    }
    const double *qk = setae_protocol_knot_values(prot);
    if (m->force && m->seg_force && k + 1 < nk && qk[k + 1] == 0 && qk[k] > 0) {
      /* unloading to Q = 0 under force control: the square-root clock (model.h) */
      m->clock_sq = 1;
      m->clk_te = tk[k + 1];
      m->clk_u0 = sqrt(tk[k + 1] - tk[k]);
      P->t = 0.0;
      /* Q is the small difference of O(a^2) terms there (s delta0 + sum M_i ~ s^2), so the
       * integrated M_i carry an absolute error ~ rtol Q_scale into it, and the numerical contact
       * would vanish at Q ~ (3 - 20) rtol Q_k, before t_e, where the DAE turns singular
       * (measured on models/fibrillar_force_table.ini, rtol 1e-2 to 1e-12; near rtol 1e-13
       * roundoff makes the steps explode below Q ~ 1e-3 Q_k). The integration stops at
       * Q = q_stop = Q_k min(0.1, max(1e-3, 100 rtol, min(1e6 rtol, 0.1 tau_min/(t_e - t_k)))):
       * above where the integration fails (~20 rtol), where the noise would cost ~1e-4 of Q if
       * the tail may last that long, but at most 10 % of the fastest relaxation time (the
       * leading order holds for t_e - t << tau_min); the tail to t_e follows from the
       * leading order a^2 ~ sqrt(Q) ~ (u0 - T): s and delta0 linear in T from the stop
       * (finish_tail; validation/README.md measures its error). sqrt(Q) is linear in T, so the
       * stop is a known time. */
      double tmin = INFINITY;
      for (size_t i = 0; i < n; i++) tmin = fmin(tmin, m->tau[i]);
      const double q_mem = 0.1 * tmin / (tk[k + 1] - tk[k]); /* tail within 10 % of tau_min */
      const double q_safe = 100 * sv->rtol, q_acc = fmin(1e6 * sv->rtol, q_mem);
      const double q_stop = qk[k] * fmin(0.1, fmax(1e-3, fmax(q_safe, q_acc)));
      P->T_tail = m->clk_u0 * (1 - sqrt(q_stop / qk[k]));
    }
    if (P->direct && m->cf && P->unloading_started &&
        (st = direct_try(P, setae_model_clock_T(m, t_seg_end))) != 1)
      return st; /* else IDA takes the piece from t_m */
    if ((st = restart(P, P->t, 0))) return st;
    if (P->atol_start > 0) { /* the first piece is over: back to the variables' own scales */
      double *at = N_VGetArrayPointer(P->atol);
      for (size_t v = 0; v < setae_model_neq(m); v++) at[v] /= P->atol_start;
      P->atol_start = 0;
      if ((flag = IDASVtolerances(P->ida, sv->rtol, P->atol)) < 0)
        return ida_fail(P, "IDASVtolerances", flag, tabs(P, P->t));
    }
    consider_min(P, P->t, y, 0);
    if ((st = emit_event(P, P->t, y))) return st;
  }
  /* the piece's end on the integrator's clock */
  const double T_end = m->clock_sq && t_seg_end == m->clk_te ? P->T_tail
                                                             : setae_model_clock_T(m, t_seg_end);
  if ((flag = IDASetStopTime(P->ida, T_end)) < 0)
    return ida_fail(P, "IDASetStopTime", flag, tabs(P, P->t));
  for (;;) {
    double tret;
    if (++P->nsteps > sv->max_steps) /* IDA's mxstep, which IDA_ONE_STEP calls never reach */
      return fail(P, "IDASolve returned IDA_TOO_MUCH_WORK at t = %.10g (more than %ld steps)",
                  tabs(P, P->t), sv->max_steps);
    /* IDA sizes its first step (and so the first root search) from tout - t: right after a
     * (re)start tout is one time scale ahead, not the end of the piece, which may be 1e18 s
     * away; in IDA_ONE_STEP mode tout has no other effect (the stop time bounds the piece) */
    double tout = T_end;
    if (P->fresh && !m->clock_sq) {
      const double near = P->t + m->t_scale;
      if (near > P->t && near < T_end) tout = near;
      P->fresh = 0;
    }
    flag = IDASolve(P->ida, tout, &tret, P->yy, P->yp, IDA_ONE_STEP);
    if (flag < 0) return ida_fail(P, "IDASolve", flag, tabs(P, P->t));
    P->t = tret;
    setae_model_cf_fill(m, P->t, y, N_VGetArrayPointer(P->yp));
    if (m->t_off > 0) {
      /* a^2 may be exactly linear (SLP) or constant (pinned), where the error test lets the
       * step grow without bound: keep it below a quarter of the time since t_m, so that no
       * two roots of a root function share a step */
      int fl = IDASetMaxStep(P->ida, fmax(0.05 * m->t_scale, 0.25 * P->t));
      if (fl < 0) return ida_fail(P, "IDASetMaxStep", fl, tabs(P, P->t));
    }
    if (m->force && m->phase == SETAE_PHASE_LOADING && (st = push_history(P)) != SETAE_OK)
      return st;
    if (m->nmom && (m->phase == SETAE_PHASE_PINNED || m->phase == SETAE_PHASE_RECEDING) &&
        (st = push_unloading_history(P)) != SETAE_OK)
      return st;
    if (flag == IDA_ROOT_RETURN) {
      if ((st = emit_until(P, tret, 1))) return st;
      if ((st = handle_roots(P))) return st;
      if (P->finished) return SETAE_OK;
      continue;
    }
    if ((st = emit_until(P, tret, flag == IDA_TSTOP_RETURN))) return st;
    if (flag == IDA_TSTOP_RETURN || tret >= T_end) {
      if (m->clock_sq && T_end == P->T_tail) return finish_tail(P);
      /* loading knots: keep the integrator's own X_i for the edge-history lookup, so that the
       * history and the state agree exactly at t_m */
      if (k + 1 < m->nk_load)
        for (size_t i = 0; i < n; i++) m->X_knot[(k + 1) * n + i] = y[i];
      return SETAE_OK;
    }
  }
}

/* The deferred rows: the n equally spaced output times over [0, t_last], taken by the items in
 * the order they were recorded, each in its own model context (restored after). */
static int replay_items(pass_t *P, double t_last) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  const size_t nout = sv->scene->n_out;
  double *tout = P->tout_own = setae_malloc(nout * sizeof *tout);
  if (!tout) return SETAE_ERR_NOMEM;
  for (size_t k = 0; k < nout; k++) tout[k] = setae_grid_time(0, t_last, k, nout); /* issue 21 */
  tout[nout - 1] = t_last;
  P->tout = tout;
  P->nout = nout;
  P->iout = 0;
  P->defer = 0;
  defer_item now = {0};
  now.phase = m->phase;
  now.seg = m->seg;
  now.seg_force = m->seg_force;
  now.clock_sq = m->clock_sq;
  now.t_off = m->t_off;
  now.clk_te = m->clk_te;
  now.clk_u0 = m->clk_u0;
  int st = SETAE_OK;
  for (size_t j = 0; j < P->nitems && !st; j++) {
    const defer_item *it = &P->items[j];
    ctx_load(m, it);
    switch (it->kind) {
    case ITEM_ROW:
      st = add_row(sv, it->row.t, it->row.delta, it->row.a, it->row.Q, it->row.phase,
                   it->row.is_event);
      break;
    case ITEM_IDA: st = rows_ida(P, it->hi, it->incl, it); break;
    case ITEM_LOAD: st = rows_load(P, it->hi); break;
    case ITEM_DIRECT: st = rows_direct(P, it->hi, it->incl, it->ss); break;
    default: st = rows_tail(P, it); break;
    }
  }
  ctx_load(m, &now);
  return st;
}

/* Step 6: rows past the end of contact (a = 0, Q = 0 exactly), the pull-off force (the global
 * minimum of Q over the candidates) and the solver statistics. */
static int finish_pass(pass_t *P) {
  setae_solver *sv = P->sv;
  setae_model *m = &P->m;
  setae_summary *S = &sv->sum;
  const setae_protocol *prot = sv->scene->protocol;
  int st;
  if (!S->detached) consider_min(P, P->t, N_VGetArrayPointer(P->yy), 0);
  S->t_last = tabs(P, P->t);
  if (P->defer && (st = replay_items(P, S->t_last))) return st;
  if (P->emit && S->detached) {
    while (P->ipt < sv->n_pt && sv->t_pt[P->ipt] <= P->t_run_end)
      if ((st = add_prow(sv, sv->t_pt[P->ipt++], 0.0, 0.0))) return st;
    /* after detachment delta0 is the protocol's under displacement control and the retraction
     * under force-then-displacement control; under force-controlled unloading (a force table)
     * the punch position is not determined once contact is lost: delta = nan there */
    while (P->iout < P->nout && P->tout[P->iout] <= P->t_run_end) {
      double to = P->tout[P->iout++];
      double dd = !m->force ? setae_protocol_value(prot, to)
                            : (m->shr ? m->d_hold - m->V * (to - m->t_m) : NAN);
      if ((st = add_row(sv, to, dd, 0.0, 0.0, SETAE_PHASE_DETACHED, 0))) return st;
    }
  }
  if (!isnan(P->cand_Q)) {
    S->t_pulloff = P->cand_t;
    S->dt_pulloff = P->cand_dt;
    S->Q_pulloff = P->cand_Q;
    S->delta_pulloff = P->cand_d;
    S->a_pulloff = P->cand_a;
    S->pulloff_at_kink = P->cand_kink;
  }
  accumulate_stats(P);
  return SETAE_OK;
}

static void summary_clear(setae_summary *S) {
  memset(S, 0, sizeof *S);
  S->t_m = S->delta_m = S->a_m = S->Q_m = NAN;
  S->t_inc = S->delta_inc = S->a_inc = S->Q_inc = NAN;
  S->t_pulloff = S->Q_pulloff = S->delta_pulloff = S->a_pulloff = NAN;
  S->t_end = S->delta_end = NAN;
  S->dt_inc = S->dt_pulloff = S->dt_end = NAN;
  S->t_tail = NAN;
}

/* Runs one pass to t_run_end: open, state at 0+, closed-form loading where it applies, IDA
 * set-up, then the protocol pieces one by one, and the finish. With emit, rows at tout[] and
 * events are recorded. */
static int run_pass(setae_solver *sv, double t_run_end, const double *tout, size_t nout, int emit,
                    int defer) {
  pass_t P;
  memset(&P, 0, sizeof P);
  P.sv = sv;
  P.tout = tout;
  P.nout = nout;
  P.emit = emit;
  P.defer = defer;
  P.cand_Q = NAN;
  P.t_run_end = t_run_end;
  summary_clear(&sv->sum);
  sv->nrows = 0;
  sv->nprows = 0;
  setae_model *m = &P.m;
  const setae_protocol *prot = sv->scene->protocol;
  const double *tk = setae_protocol_knot_times(prot);
  int st = pass_open(&P);
  if (st) goto done;
  initial_state(&P, &P.t);
  if (m->t_m <= 0) {
    P.unloading_started = 1;
    if ((st = begin_unloading(&P, 0.0, N_VGetArrayPointer(P.yy)))) goto done;
  }
  P.skip = !m->force && sv->closed_form && !P.unloading_started && m->nk_load >= 2 &&
           tk[m->nk_load - 1] <= t_run_end && m->n > 0;
  if (P.skip && (st = closed_form_loading(&P))) goto done;
  /* the closed-form Schapery unloading solved point by point (direct_unloading), or IDA */
  P.direct = sv->direct && P.skip && m->cf && m->law == SETAE_ADHESION_SCHAPERY &&
             !isfinite(sv->t_fault);
  if (P.direct) sv->sum.direct_unloading = 1, sv->sum.unknowns = 1;
  else if ((st = ida_setup(&P))) goto done;
  /* the row at t = 0 is the state at 0+ */
  if (!P.skip && (st = emit_until(&P, P.t, 1)) != SETAE_OK) goto done;
  for (size_t k = P.k_start; k < setae_protocol_nknots(prot) && !P.finished; k++)
    if ((st = integrate_piece(&P, k))) goto done;
  st = finish_pass(&P);
done:
  free(P.Mk);
  pass_free(&P);
  return st;
}

/* The end of the run on the absolute clock. A step-hold-retract protocol without t_stop runs to
 * detachment, with a generous cap: 100 L/V after t_unload, L the largest retraction that can
 * matter. A retraction that the absolute clock cannot resolve (L/V below 1e-12 of t_unload:
 * t_unload + L/V rounds to within a few thousand ulps of t_unload, or to t_unload itself) is
 * refused with a message rather than run with events that collapse onto t_unload. */
static int run_end(setae_solver *sv, double *t_run_end) {
  const setae_scene *sc = sv->scene;
  const setae_protocol *prot = sc->protocol;
  double te = setae_protocol_t_final(prot);
  if (!isnan(sc->t_stop) && sc->t_stop < te) te = sc->t_stop;
  if (!isfinite(te)) {
    const double *vk = setae_protocol_knot_values(prot);
    double L = vk[0] + (sc->adhesion == SETAE_ADHESION_SLP ? sc->dl_max : 0.0) +
               (isnan(sc->p_c) ? 0.0 : sc->p_c / sc->k_inf / setae_material_rho(sc->material));
    if (setae_protocol_control(prot) == SETAE_CONTROL_FORCE)
      L = sqrt(vk[0] / (M_PI * sc->k_inf * sc->R)) + L - vk[0];
    const double tu = setae_protocol_t_unload(prot), V = setae_protocol_retract_speed(prot);
    const double T = L / V;
    te = tu + 100.0 * T;
    if (!(isfinite(T) && T > 0 && isfinite(te)) || !(T >= 1e-12 * tu)) {
      snprintf(sv->msg, sizeof sv->msg,
               "the retraction time scale L/V = %.3g (L = %.3g, V = %.3g) is below 1e-12 of "
               "t_unload = %.3g, which the absolute time cannot resolve: shorten t_hold or "
               "slow the retraction (or rescale the time unit)", T, L, V, tu);
      return SETAE_ERR_UNSUPPORTED;
    }
  }
  *t_run_end = te;
  return SETAE_OK;
}

/* After a run: every number that will be printed is finite, or NaN where the summary documents
 * "does not apply" (an event that did not happen, delta after detachment under force-controlled
 * unloading). Anything else (an inf, a NaN where a value must exist) fails the run. */
static int check_finite(setae_solver *sv) {
  const setae_summary *S = &sv->sum;
  const int force_unloading = setae_protocol_control(sv->scene->protocol) == SETAE_CONTROL_FORCE &&
                              !setae_protocol_is_step_hold_retract(sv->scene->protocol);
  for (size_t k = 0; k < sv->nrows; k++) {
    const setae_row *r = &sv->rows[k];
    const int delta_ok = isfinite(r->delta) ||
                         (isnan(r->delta) && force_unloading && r->phase == SETAE_PHASE_DETACHED);
    if (!(isfinite(r->t) && isfinite(r->a) && isfinite(r->Q) && delta_ok)) {
      snprintf(sv->msg, sizeof sv->msg,
               "non-finite result in output row %zu: t = %g, delta = %g, a = %g, Q = %g", k, r->t,
               r->delta, r->a, r->Q);
      return SETAE_ERR_SOLVER;
    }
  }
  for (size_t k = 0; k < sv->nprows; k++) {
    const setae_pressure_row *r = &sv->prows[k];
    if (!(isfinite(r->t) && isfinite(r->r) && isfinite(r->p))) {
      snprintf(sv->msg, sizeof sv->msg,
               "non-finite result in the pressure profile at t = %g: r = %g, p = %g", r->t, r->r,
               r->p);
      return SETAE_ERR_SOLVER;
    }
  }
  /* events: each group is all finite or all NaN (did not happen); nothing is infinite */
  const struct {
    const char *name;
    double v[4];
    int nv, required;
  } groups[] = {
      {"t_m", {S->t_m, S->delta_m, S->a_m, S->Q_m}, 4, 0},
      {"t_inc", {S->t_inc, S->delta_inc, S->a_inc, S->Q_inc}, 4, 0},
      {"t_pulloff", {S->t_pulloff, S->Q_pulloff, S->delta_pulloff, S->a_pulloff}, 4, 0},
      {"t_end", {S->t_end, S->delta_end, S->dt_end, 0}, 3, S->detached},
      {"dt_inc", {S->dt_inc, S->t_inc, 0, 0}, 2, 0},
      {"dt_pulloff", {S->dt_pulloff, S->t_pulloff, 0, 0}, 2, 0},
      {"t_last", {S->t_last, S->merge_bound, 0, 0}, 2, 1},
  };
  for (size_t g = 0; g < sizeof groups / sizeof *groups; g++) {
    int nfin = 0, nnan = 0;
    for (int j = 0; j < groups[g].nv; j++) {
      if (isfinite(groups[g].v[j])) nfin++;
      else if (isnan(groups[g].v[j])) nnan++;
    }
    if (nfin + nnan != groups[g].nv || (nfin && nnan) || (groups[g].required && nnan)) {
      snprintf(sv->msg, sizeof sv->msg, "non-finite result: %s and its values (%g, %g, %g, %g)",
               groups[g].name, groups[g].v[0], groups[g].v[1], groups[g].v[2], groups[g].v[3]);
      return SETAE_ERR_SOLVER;
    }
  }
  /* an adhesive law pulls: the least force of a run that detached is a tension (the contact
   * ends at Q = 0 after a tensile edge), so a positive pull-off is a lost sign, never a result */
  if (S->detached && sv->scene->adhesion != SETAE_ADHESION_NONE && S->Q_pulloff > 0) {
    snprintf(sv->msg, sizeof sv->msg,
             "the pull-off force Q_pulloff = %.3g is not a tension: the adhesive contact lost "
             "its sign (at t = %.10g)",
             S->Q_pulloff, S->t_pulloff);
    return SETAE_ERR_SOLVER;
  }
  if (!isnan(S->t_m) && !(S->a_m > 0)) { /* unloading started from a contact */
    snprintf(sv->msg, sizeof sv->msg, "no contact at the start of unloading (a_m = %g)", S->a_m);
    return SETAE_ERR_SOLVER;
  }
  return SETAE_OK;
}

/* 1 if the protocol holds its value (delta0 or Q) at t > 0: t inside or at the end of a piece
 * between two knots of equal value */
static int protocol_holds(const setae_protocol *p, double t) {
  const size_t nk = setae_protocol_nknots(p);
  const double *kt = setae_protocol_knot_times(p), *kv = setae_protocol_knot_values(p);
  if (!(t > 0) || nk < 2) return 0;
  size_t k = setae_protocol_segment(p, t);
  if (k + 1 < nk && kv[k + 1] == kv[k] && t > kt[k]) return 1;
  return k > 0 && k < nk && t == kt[k] && kv[k - 1] == kv[k];
}

/* Issue 21, the rows' phases as the CSV tells them: from full detachment on (t >= t_end) the
 * rows are detached (the row at t_end has a = 0: the detachment root, before it was labelled
 * receding); a row on a hold of the protocol (constant delta0 or Q) whose contact edge does
 * not move, loading or pinned, is hold (a receding edge on a hold stays receding: delayed
 * detachment). The model's own phase drives the equations and is not changed. */
static void label_rows(setae_solver *sv) {
  const setae_summary *S = &sv->sum;
  for (size_t k = 0; k < sv->nrows; k++) {
    setae_row *r = &sv->rows[k];
    if (S->detached && r->t >= S->t_end) r->phase = SETAE_PHASE_DETACHED;
    else if ((r->phase == SETAE_PHASE_LOADING || r->phase == SETAE_PHASE_PINNED) &&
             protocol_holds(sv->scene->protocol, r->t))
      r->phase = SETAE_PHASE_HOLD;
  }
}

static int run_all(setae_solver *sv) {
  const setae_scene *sc = sv->scene;
  const setae_protocol *prot = sc->protocol;
  double t_run_end;
  int st = run_end(sv, &t_run_end);
  if (st) return st;
  double *tout = NULL;
  size_t nout = sv->n_req;
  int defer = 0;
  if (sv->summary_only) {
    nout = 0; /* no rows at all (the pressure profiles asked for are still made) */
  } else if (sv->t_req) {
    tout = sv->t_req;
  } else if (isnan(sc->t_stop) && !isfinite(setae_protocol_t_final(prot))) {
    /* the output spans [0, t_end], the end of contact: the rows wait for it (one pass) */
    defer = 1;
    nout = 0;
  } else {
    double t_last = t_run_end;
    nout = sc->n_out;
    tout = setae_malloc(nout * sizeof *tout);
    if (!tout) return SETAE_ERR_NOMEM;
    for (size_t k = 0; k < nout; k++) tout[k] = setae_grid_time(0, t_last, k, nout); /* issue 21 */
    tout[nout - 1] = t_last;
  }
  st = run_pass(sv, t_run_end, tout, nout, 1, defer);
  if (tout != sv->t_req) free(tout);
  if (st == SETAE_OK) label_rows(sv);
  if (st == SETAE_OK) st = check_finite(sv);
  return st;
}

int setae_solver_run(setae_solver *sv) {
  if (!sv) return SETAE_ERR_INVALID;
  sv->ok = 0;
  sv->msg[0] = '\0';
  sv->fault_hit = 0;
  setae_numerics_init();
  int st = run_all(sv);
  if (st == SETAE_OK) sv->ok = 1;
  else if (!sv->msg[0]) snprintf(sv->msg, sizeof sv->msg, "%s", setae_strerror(st));
  return st;
}
