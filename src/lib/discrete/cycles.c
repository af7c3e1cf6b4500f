/* cycles.c: cyclic protocols on the discrete engine (issue 22; setae/discrete.h): the cycle
 * train, each cycle one run of the reduced integrator from the state the cycle before left, and
 * the cyclic steady state x = Pi(x) by KINSOL (fixed point with Anderson acceleration, or
 * Newton-Krylov) or by plain cycling.
 *
 * The state at a cycle's start is every pillar's u_ij (m n), Schapery's v_ij (m n, under that law)
 * and the pillar states (the attached set). A cycle that retracts to full detachment ends at the
 * last pillar's detachment; the rest that follows is free recovery, theta_i u_ij' = -u_ij, in
 * closed form u_ij e^{-t_rest/theta_i} (v_ij too; it is 0 on every free pillar already). With
 * delta_min the rest is the last piece of the cycle's table and the run covers it. */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "discrete/engine_impl.h"
#include "discrete/events.h"
#include "discrete/integrators.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "util/fault.h"
#include "util/grow.h"

int dcstate_alloc(dcstate *s, size_t n, size_t m, int schap) {
  memset(s, 0, sizeof *s);
  size_t mn = m * n > 0 ? m * n : 1;
  s->u = setae_calloc(mn, sizeof(double));
  s->v = schap ? setae_calloc(mn, sizeof(double)) : NULL;
  s->state = setae_calloc(n ? n : 1, 1);
  if (!s->u || (schap && !s->v) || !s->state) {
    dcstate_free(s);
    return SETAE_ERR_NOMEM;
  }
  s->n = n;
  s->m = m;
  return SETAE_OK;
}

void dcstate_free(dcstate *s) {
  free(s->u);
  free(s->v);
  free(s->state);
  memset(s, 0, sizeof *s);
}

int dcstate_copy(dcstate *dst, const dcstate *src) {
  if (!dst->u || dst->n != src->n || dst->m != src->m || !dst->v != !src->v) {
    dcstate_free(dst);
    if (dcstate_alloc(dst, src->n, src->m, src->v != NULL) != SETAE_OK) return SETAE_ERR_NOMEM;
  }
  size_t mn = src->m * src->n;
  memcpy(dst->u, src->u, mn * sizeof *dst->u);
  if (src->v) memcpy(dst->v, src->v, mn * sizeof *dst->v);
  memcpy(dst->state, src->state, src->n);
  return SETAE_OK;
}

/* Cycles run on the reduced integrator only: SETAE_OK, or a message and UNSUPPORTED. */
static int cyc_method(setae_discrete *d) {
  if (d->method == SETAE_DISCRETE_IDA || d->method == SETAE_DISCRETE_RECURRENCE) {
    snprintf(d->msg, sizeof d->msg,
             "type = cyclic runs on the reduced engine (each cycle from the state the one before "
             "left); with --method %s give the cycle train as a table",
             d->method == SETAE_DISCRETE_IDA ? "ida" : "recurrence");
    return SETAE_ERR_UNSUPPORTED;
  }
  const setae_material *mat = setae_scene_material(d->scene);
  char why[160];
  if (!dreduced_applies(setae_material_nterms(mat), setae_material_h(mat),
                        setae_material_theta(mat), why, sizeof why)) {
    snprintf(d->msg, sizeof d->msg, "type = cyclic runs on the reduced engine, but %s", why);
    return SETAE_ERR_UNSUPPORTED;
  }
  d->method = SETAE_DISCRETE_REDUCED;
  return SETAE_OK;
}

/* One cycle from start (NULL: the virgin state) into end, its record in rec (t_start 0); rows at
 * the output times t_out (on the cycle's clock). */
static int one_cycle_out(setae_discrete *d, const dcstate *start, dcstate *end,
                         setae_discrete_cycle *rec, const double *t_out, size_t n_out) {
  const setae_protocol *p = setae_scene_protocol(d->scene);
  int to_det = setae_protocol_cyclic_to_detachment(p);
  double t_rest = setae_protocol_t_rest(p);
  d->cyc_start = start;
  d->cyc_end = end;
  int st = dengine_run_once(d, t_out, n_out);
  d->cyc_start = NULL;
  d->cyc_end = NULL;
  if (st != SETAE_OK) return st;
  const setae_discrete_summary *S = &d->res.S;
  if (to_det && !S->detached) {
    snprintf(d->msg, sizeof d->msg,
             "the cycle's retraction did not reach full detachment by t = %.6g (the retraction "
             "cap t_unload + 100 L/V): lower [adhesion] P_c or dl_max, or give delta_min",
             S->t_last);
    return SETAE_ERR_UNSUPPORTED;
  }
  if (to_det) { /* the rest: free recovery in closed form */
    const dproblem *pb = &d->pb;
    for (size_t i = 0; i < pb->m; i++) {
      double e = exp(-t_rest / pb->theta[i]);
      for (size_t j = 0; j < pb->n; j++) {
        end->u[i * pb->n + j] *= e;
        if (end->v) end->v[i * pb->n + j] *= e;
      }
    }
  }
  memset(rec, 0, sizeof *rec);
  rec->t_start = 0;
  rec->t_length = S->t_last + (to_det ? t_rest : 0.0);
  rec->Q_m = S->Q_m;
  rec->Q_pulloff = S->Q_pulloff;
  rec->t_pulloff = S->t_pulloff;
  rec->detach_events = S->detach_events;
  rec->largest_avalanche = S->largest_avalanche;
  rec->detached = S->detached;
  return SETAE_OK;
}

static int one_cycle(setae_discrete *d, const dcstate *start, dcstate *end,
                     setae_discrete_cycle *rec) {
  return one_cycle_out(d, start, end, rec, NULL, 0);
}

/* The train's summary: the last cycle's with its times shifted by T, counts summed, maxima. */
static void sum_cycle(setae_discrete_summary *A, const setae_discrete_summary *S, double T,
                      int first) {
  setae_discrete_summary prev = *A;
  *A = *S;
  double *times[] = {&A->t_m, &A->t_inc, &A->t_pulloff, &A->t_end, &A->t_jump, &A->t_last};
  for (size_t k = 0; k < sizeof times / sizeof times[0]; k++) *times[k] += T;
  if (first) return;
  A->touch_events += prev.touch_events;
  A->detach_events += prev.detach_events;
  A->steps += prev.steps;
  A->residual_evals += prev.residual_evals;
  A->nonlin_iters += prev.nonlin_iters;
  A->err_test_fails += prev.err_test_fails;
  A->nonlin_conv_fails += prev.nonlin_conv_fails;
  A->root_evals += prev.root_evals;
  A->restarts += prev.restarts;
  A->lin_solves += prev.lin_solves;
  A->krylov_iters += prev.krylov_iters;
  A->products += prev.products;
  A->set_changes += prev.set_changes;
  A->avalanche_rounds += prev.avalanche_rounds;
  if (prev.largest_avalanche > A->largest_avalanche) A->largest_avalanche = prev.largest_avalanche;
  if (prev.n_contact_max > A->n_contact_max) A->n_contact_max = prev.n_contact_max;
  if (prev.r_touch_max > A->r_touch_max) A->r_touch_max = prev.r_touch_max;
  A->patch_limited |= prev.patch_limited;
  A->capped |= prev.capped;
}

/* Appends the last run's rows, events and snapshots to acc, their times shifted by T. */
static int append_run(dresults *acc, const dresults *r, double T) {
  for (size_t k = 0; k < r->nrows; k++) {
    setae_discrete_row *nr = setae_grow(acc->rows, &acc->caprows, acc->nrows, sizeof *nr);
    if (!nr) return SETAE_ERR_NOMEM;
    acc->rows = nr;
    acc->rows[acc->nrows] = r->rows[k];
    acc->rows[acc->nrows++].t += T;
  }
  for (size_t k = 0; k < r->nav; k++) {
    setae_discrete_avalanche *na = setae_grow(acc->av, &acc->capav, acc->nav, sizeof *na);
    if (!na) return SETAE_ERR_NOMEM;
    acc->av = na;
    acc->av[acc->nav] = r->av[k];
    acc->av[acc->nav++].t += T;
  }
  for (size_t k = 0; k < r->nprow; k++) {
    setae_pillar_row *np = setae_grow(acc->prow, &acc->capprow, acc->nprow, sizeof *np);
    if (!np) return SETAE_ERR_NOMEM;
    acc->prow = np;
    acc->prow[acc->nprow] = r->prow[k];
    acc->prow[acc->nprow++].t += T;
  }
  return SETAE_OK;
}

/* Prefixes d->msg with the cycle's number. */
static void cycle_msg(setae_discrete *d, size_t k) {
  char b[sizeof d->msg];
  snprintf(b, sizeof b, "%s", d->msg);
  snprintf(d->msg, sizeof d->msg, "cycle %zu: %.280s", k + 1, b);
}

/* The automatic patch covers the contact with its margin (engine.c's rule), else it grows. */
static int patch_short(setae_discrete *d, double r_touch_max) {
  setae_discrete_array da;
  setae_scene_discrete(d->scene, &da);
  if (!d->radius_auto || r_touch_max + d->pb.c_off <= d->radius - 2 * da.array.spacing) return 0;
  d->radius = 1.5 * (r_touch_max + d->pb.c_off) + 2 * da.array.spacing;
  d->keep_pb = 0;
  return 1;
}

int dcycles_run(setae_discrete *d) {
  const setae_protocol *p = setae_scene_protocol(d->scene);
  size_t ncyc = setae_protocol_cycles(p);
  setae_discrete_method saved = d->method;
  int st = cyc_method(d);
  if (st != SETAE_OK) return st;
  int saved_merge = d->no_merge;
  d->no_merge = 1;
  double *t_pil = d->t_pil, *tp = NULL, *to = NULL;
  size_t n_pil = d->n_pil, n_to = d->explicit_out ? d->n_out : 0;
  d->cyc = setae_calloc(ncyc, sizeof *d->cyc);
  if (n_pil) tp = setae_malloc(n_pil * sizeof *tp);
  if (n_to) to = setae_malloc(n_to * sizeof *to);
  if (!d->cyc || (n_pil && !tp) || (n_to && !to)) {
    free(tp);
    free(to);
    free(d->cyc);
    d->cyc = NULL;
    d->method = saved;
    d->no_merge = saved_merge;
    snprintf(d->msg, sizeof d->msg, "out of memory for %zu cycles", ncyc);
    return SETAE_ERR_NOMEM;
  }
  dresults acc;
  dcstate A = {0}, B = {0};
  setae_discrete_summary SA;
  for (int attempt = 0; attempt < 4; attempt++) {
    memset(&acc, 0, sizeof acc);
    memset(&SA, 0, sizeof SA);
    d->keep_pb = 0;
    double T = 0, rmax = 0;
    size_t k0 = 0, o0 = 0; /* the first snapshot and output times not yet passed */
    for (size_t k = 0; k < ncyc && st == SETAE_OK; k++) {
      while (k0 < n_pil && t_pil[k0] < T) k0++;
      for (size_t q = k0; q < n_pil; q++) tp[q - k0] = t_pil[q] - T;
      while (o0 < n_to && d->t_out[o0] < T) o0++;
      for (size_t q = o0; q < n_to; q++) to[q - o0] = d->t_out[q] - T;
      d->t_pil = tp;
      d->n_pil = n_pil - k0;
      setae_discrete_cycle rec;
      st = one_cycle_out(d, k ? &A : NULL, &B, &rec, to, n_to - o0);
      d->t_pil = t_pil;
      d->n_pil = n_pil;
      if (st != SETAE_OK) {
        cycle_msg(d, k);
        break;
      }
      d->keep_pb = 1;
      st = append_run(&acc, &d->res, T);
      if (st != SETAE_OK) {
        snprintf(d->msg, sizeof d->msg, "out of memory for the rows of %zu cycles", k + 1);
        break;
      }
      sum_cycle(&SA, &d->res.S, T, k == 0);
      if (d->res.S.r_touch_max > rmax) rmax = d->res.S.r_touch_max;
      rec.cycle = k + 1;
      rec.t_start = T;
      d->cyc[k] = rec;
      T += rec.t_length;
      dcstate tmp = A;
      A = B;
      B = tmp;
    }
    if (st != SETAE_OK || !patch_short(d, rmax)) break;
    dres_free(&acc);
    if (attempt == 3) {
      snprintf(d->msg, sizeof d->msg,
               "the automatic patch did not cover the contact after 4 attempts (radius %.6g)",
               d->radius);
      st = SETAE_ERR_SOLVER;
    }
  }
  dcstate_free(&A);
  dcstate_free(&B);
  free(tp);
  free(to);
  d->keep_pb = 0;
  d->method = saved;
  d->no_merge = saved_merge;
  if (st != SETAE_OK) {
    dres_free(&acc);
    free(d->cyc);
    d->cyc = NULL;
    return st;
  }
  dres_free(&d->res);
  d->res = acc;
  d->res.S = SA;
  d->ncyc = ncyc;
  if (SA.n_contact_max == 0) {
    snprintf(d->msg, sizeof d->msg, "no pillar touches the punch in any cycle");
    return SETAE_ERR_INVALID;
  }
  return SETAE_OK;
}

/* ---- the steady state ------------------------------------------------------------------------ */

void setae_steady_opts_default(setae_steady_opts *o) {
  if (!o) return;
  o->method = SETAE_STEADY_ANDERSON;
  o->max_cycles = 200;
  o->tol = 1e-12;
  o->maa = 5;
}

typedef struct {
  setae_discrete *d;
  dcstate in, out;
  size_t nu, nx; /* u's, all unknowns */
  long evals, max_evals;
  double scale;  /* P_s */
  double last_res;
  /* the evaluated state of smallest residual: x, whether its attached set repeated, its cycle */
  double *best_x, best_res;
  int best_same;
  setae_discrete_cycle best_rec;
  int failed;    /* a run failed (its status) */
  int newton;    /* F(x) = Pi(x) - x, else G(x) = Pi(x) */
  int capped;    /* the evaluations reached max_cycles */
  int restart;   /* Anderson's residual grew tenfold: restart from the best state */
  int done, last_same; /* an evaluated state repeated (the last evaluation's attached set did) */
  long bad_states;      /* proposed states a cycle could not run from */
  double tol;
  unsigned char *best_mask; /* the attached set best_x started from */
  setae_discrete_cycle rec;
} steady_ctx;

/* Pi(x) into gx (NULL: into c->out only); the attached set from the last evaluation. */
static int pi_eval(steady_ctx *c, const double *x, double *gx) {
  memcpy(c->in.u, x, c->nu * sizeof *x);
  if (c->in.v) memcpy(c->in.v, x + c->nu, c->nu * sizeof *x);
  int st = one_cycle(c->d, &c->in, &c->out, &c->rec);
  c->evals++;
  if (st != SETAE_OK) return st;
  double r = 0;
  for (size_t k = 0; k < c->nx; k++) {
    double g = k < c->nu ? c->out.u[k] : c->out.v[k - c->nu];
    if (gx) gx[k] = g;
    double e = fabs(g - x[k]) / c->scale;
    if (isnan(e)) r = NAN; /* a NaN residual stays NaN: never the best */
    else if (e > r) r = e;
  }
  c->last_res = r;
  int same = 1;
  for (size_t j = 0; j < c->in.n; j++)
    same &= (c->in.state[j] == SETAE_PILLAR_ATTACHED) == (c->out.state[j] == SETAE_PILLAR_ATTACHED);
  c->last_same = same;
  /* the best: a repeating attached set first, then the smaller residual */
  if (!isnan(r) && (!(c->best_res >= 0) || (same && !c->best_same) ||
                    (same == c->best_same && r < c->best_res))) {
    c->best_res = r;
    c->best_same = same;
    c->best_rec = c->rec;
    memcpy(c->best_x, x, c->nx * sizeof *x);
    memcpy(c->best_mask, c->in.state, c->in.n);
  }
  return SETAE_OK;
}

static int kin_fn(N_Vector x, N_Vector g, void *ud) {
  steady_ctx *c = ud;
  if (c->failed) return -1;
  if (c->evals >= c->max_evals + (c->newton ? 0 : 2)) { /* Newton's J v products count too */
    c->capped = 1;
    return -1;
  }
  double *xv = N_VGetArrayPointer(x), *gv = N_VGetArrayPointer(g);
  /* the next evaluation keeps the attached set this one started from unless the cycle moved it */
  double best = c->best_res;
  int st = pi_eval(c, xv, gv);
  if (st != SETAE_OK && st != SETAE_ERR_NOMEM && best >= 0) {
    /* a state the solver proposed that one cycle cannot run from (an extrapolation far from the
     * physical states: no detachment by the retraction cap, say): restart from the best state */
    c->restart = 1;
    c->bad_states++;
    c->d->msg[0] = '\0';
    return -1;
  }
  if (st != SETAE_OK) {
    c->failed = st;
    return -1;
  }
  if (c->last_res <= c->tol && c->last_same) {
    c->done = 1; /* an evaluated state repeats: no need for KINSOL's own test */
    return -1;
  }
  if (!c->newton && best >= 0 && !(c->last_res <= 10 * best)) {
    c->restart = 1; /* cycles.c's restart from the best state */
    return -1;
  }
  if (c->newton)
    for (size_t k = 0; k < c->nx; k++) gv[k] -= xv[k];
  memcpy(c->in.state, c->out.state, c->in.n);
  return 0;
}

static double wall(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The patch and the state's size from the virgin first cycle (the automatic patch grown until
 * that cycle's contact fits). */
static int steady_setup(setae_discrete *d, steady_ctx *c) {
  for (int attempt = 0; attempt < 4; attempt++) {
    d->keep_pb = 0;
    setae_discrete_cycle rec;
    int st = one_cycle(d, NULL, &c->out, &rec);
    if (st != SETAE_OK) {
      cycle_msg(d, 0);
      return st;
    }
    if (!patch_short(d, d->res.S.r_touch_max)) {
      d->keep_pb = 1;
      size_t n = d->pb.n, m = d->pb.m;
      int schap = d->pb.law == SETAE_ADHESION_SCHAPERY;
      if (dcstate_alloc(&c->in, n, m, schap) != SETAE_OK) return SETAE_ERR_NOMEM;
      c->nu = n * m;
      c->nx = c->nu * (schap ? 2 : 1);
      c->scale = d->pb.P_s;
      for (size_t j = 0; j < n; j++) c->in.state[j] = SETAE_PILLAR_FREE;
      return SETAE_OK;
    }
  }
  snprintf(d->msg, sizeof d->msg,
           "the automatic patch did not cover the contact after 4 attempts (radius %.6g)",
           d->radius);
  return SETAE_ERR_SOLVER;
}

/* KINSOL's messages stay quiet: its flag is reported instead */
static void kin_quiet(int code, const char *module, const char *fn, char *msg, void *ud) {
  (void)code;
  (void)module;
  (void)fn;
  (void)msg;
  (void)ud;
}

int setae_discrete_steady_state(setae_discrete *d, const setae_steady_opts *o,
                                setae_steady_result *out) {
  if (!d || !out) return SETAE_ERR_INVALID;
  memset(out, 0, sizeof *out);
  setae_steady_opts def;
  setae_steady_opts_default(&def);
  if (!o) o = &def;
  d->msg[0] = '\0';
  d->ran = 0;
  if (!setae_protocol_is_cyclic(setae_scene_protocol(d->scene))) {
    snprintf(d->msg, sizeof d->msg,
             "the steady state needs [protocol] type = cyclic (the state a cycle maps onto itself)");
    return SETAE_ERR_INVALID;
  }
  if (o->max_cycles < 1 || !(o->tol > 0) || o->maa < 0 ||
      (o->method != SETAE_STEADY_ANDERSON && o->method != SETAE_STEADY_PLAIN &&
       o->method != SETAE_STEADY_NEWTON)) {
    snprintf(d->msg, sizeof d->msg, "invalid steady-state options");
    return SETAE_ERR_INVALID;
  }
  setae_discrete_method saved = d->method;
  int st = cyc_method(d);
  if (st != SETAE_OK) return st;
  int saved_merge = d->no_merge;
  size_t n_pil = d->n_pil;
  d->no_merge = 1;
  d->n_pil = 0;
  double t0 = wall();
  steady_ctx c;
  memset(&c, 0, sizeof c);
  c.d = d;
  c.max_evals = o->max_cycles;
  c.tol = o->tol;
  SUNContext ctx = NULL;
  N_Vector x = NULL, us = NULL, fs = NULL;
  void *kmem = NULL;
  SUNLinearSolver LS = NULL;
  double *xv = NULL, *gx = NULL;
  st = steady_setup(d, &c);
  if (st == SETAE_OK) {
    xv = setae_calloc(c.nx ? c.nx : 1, sizeof *xv);
    gx = setae_calloc(c.nx ? c.nx : 1, sizeof *gx);
    c.best_x = setae_calloc(c.nx ? c.nx : 1, sizeof *c.best_x);
    c.best_mask = setae_calloc(c.in.n ? c.in.n : 1, 1);
    c.best_res = -1;
    if (!xv || !gx || !c.best_x || !c.best_mask) st = SETAE_ERR_NOMEM;
  }
  snprintf(out->status, sizeof out->status, "KIN_SUCCESS");
  if (st == SETAE_OK && o->method == SETAE_STEADY_PLAIN) {
    /* plain cycling from the virgin state: x_{k+1} = Pi(x_k) until the step is within tol */
    long it = 0;
    for (;;) {
      if (c.evals >= c.max_evals) {
        snprintf(out->status, sizeof out->status, "PLAIN_MAXITER");
        break;
      }
      st = pi_eval(&c, xv, gx);
      if (st != SETAE_OK) break;
      it++;
      memcpy(c.in.state, c.out.state, c.in.n);
      memcpy(xv, gx, c.nx * sizeof *xv);
      if (c.last_res <= o->tol) {
        snprintf(out->status, sizeof out->status, "REPEATS");
        break;
      }
    }
    out->iterations = it;
  } else if (st == SETAE_OK) {
    /* KINSOL; Anderson restarted from the best state when its residual grew tenfold (the least
     * squares of a history that has lost rank: identical pillars make the state few-dimensional,
     * and near the fixed point the differences are round-off) */
    if (SUNContext_Create(NULL, &ctx) != 0) st = SETAE_ERR_NOMEM;
    if (st == SETAE_OK) {
      x = N_VMake_Serial((sunindextype)c.nx, xv, ctx);
      us = N_VNew_Serial((sunindextype)c.nx, ctx);
      fs = N_VNew_Serial((sunindextype)c.nx, ctx);
      if (!x || !us || !fs) st = SETAE_ERR_NOMEM;
    }
    c.newton = o->method == SETAE_STEADY_NEWTON;
    for (int pass = 0; st == SETAE_OK; pass++) {
      long flag = 0;
      kmem = KINCreate(ctx);
      if (!kmem) {
        st = SETAE_ERR_NOMEM;
        break;
      }
      N_VConst(1 / c.scale, us);
      N_VConst(1 / c.scale, fs);
      c.restart = 0;
      if (!c.newton) flag = KINSetMAA(kmem, o->maa);
      if (flag == 0) flag = KINInit(kmem, kin_fn, x);
      if (flag == 0) flag = KINSetUserData(kmem, &c);
      if (flag == 0) flag = KINSetNumMaxIters(kmem, o->max_cycles);
      if (flag == 0) flag = KINSetFuncNormTol(kmem, o->tol);
      if (flag == 0) flag = KINSetScaledStepTol(kmem, o->tol * 1e-3);
      if (flag == 0) flag = KINSetErrHandlerFn(kmem, kin_quiet, NULL);
      if (flag == 0 && c.newton) {
        if (!LS) LS = SUNLinSol_SPGMR(x, SUN_PREC_NONE, 20, ctx);
        flag = LS ? KINSetLinearSolver(kmem, LS, NULL) : -1;
        if (flag == 0) flag = KINSetMaxSetupCalls(kmem, 1);
      }
      if (flag != 0) {
        char *name = KINGetReturnFlagName(flag);
        snprintf(d->msg, sizeof d->msg, "KINSOL could not be set up (%s)", name ? name : "?");
        free(name);
        st = SETAE_ERR_SOLVER;
        break;
      }
      flag = KINSol(kmem, x, c.newton ? KIN_LINESEARCH : KIN_FP, us, fs);
      long nni = 0;
      KINGetNumNonlinSolvIters(kmem, &nni);
      out->iterations += nni;
      KINFree(&kmem);
      if (c.failed) {
        st = c.failed;
        cycle_msg(d, (size_t)c.evals - 1);
        break;
      }
      if (c.done) { /* stopped at an evaluated state that repeats (checked below) */
        snprintf(out->status, sizeof out->status, "REPEATS");
        break;
      }
      if (c.restart && !c.capped && c.evals < c.max_evals) {
        out->restarts++;
        memcpy(xv, c.best_x, c.nx * sizeof *xv);
        memcpy(c.in.state, c.best_mask, c.in.n);
        continue;
      }
      char *name = KINGetReturnFlagName(flag);
      snprintf(out->status, sizeof out->status, "%s%s", name ? name : "KIN_UNKNOWN",
               c.capped || (c.restart && c.evals >= c.max_evals) ? " (max cycles)" : "");
      free(name);
      if (flag < 0) out->converged = -1; /* not converged: no check */
      break;
    }
  }
  out->cycles = c.evals;
  int solved = st == SETAE_OK && out->converged == 0 && strcmp(out->status, "PLAIN_MAXITER") != 0;
  if (solved && !(c.best_res <= o->tol && c.best_same)) {
    /* the solver's own iterate, when no evaluated state repeats yet (Anderson's last mixing
     * step is not evaluated by KINSOL): one more cycle, the check's, not the solver's */
    int finite = 1;
    for (size_t k = 0; k < c.nx; k++) finite &= isfinite(xv[k]);
    if (finite) {
      st = pi_eval(&c, xv, gx);
      c.evals--;
    }
  }
  if (solved && st == SETAE_OK) {
    /* x* is the evaluated state of smallest residual: Pi(x*) is known, so x* is reported only
     * when it repeats (residual within tol, the same attached set) */
    out->converged = c.best_res <= o->tol && c.best_same;
    if (!out->converged)
      snprintf(out->status, sizeof out->status, "%s",
               c.best_same ? "RESIDUAL_ABOVE_TOL" : "ATTACHED_SET_CHANGES");
    out->residual = out->converged ? c.best_res : c.last_res;
    out->cycle = c.best_rec;
    if (out->converged) memcpy(xv, c.best_x, c.nx * sizeof *xv);
  } else {
    out->residual = c.last_res;
    out->converged = 0;
  }
  if (out->converged < 0) out->converged = 0;
  out->seconds = wall() - t0;
  if (st == SETAE_OK && out->converged) {
    free(d->steady_x);
    /* x* lives in the handle until the next solve or free */
    d->steady_x = xv;
    xv = NULL;
    out->x = d->steady_x;
    out->n = c.nx;
  }
  if (kmem) KINFree(&kmem);
  if (LS) SUNLinSolFree(LS);
  if (x) N_VDestroy(x);
  if (us) N_VDestroy(us);
  if (fs) N_VDestroy(fs);
  if (ctx) SUNContext_Free(&ctx);
  free(xv);
  free(gx);
  free(c.best_x);
  free(c.best_mask);
  dcstate_free(&c.in);
  dcstate_free(&c.out);
  d->keep_pb = 0;
  d->method = saved;
  d->no_merge = saved_merge;
  d->n_pil = n_pil;
  return st;
}
