/* output.c: the CSV writers (through output transactions, output_txn.c), the finiteness checks
 * of results and the key = value summary. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <gsl/gsl_math.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene/scene_impl.h"
#include "io/summary_kv.h"
#include "setae/error.h"
#include "setae/io.h"
#include "io/output_units.h"
#include "io/output_number.h"

/* The first value of a row that the CSV may not hold, as "row K: NAME = VALUE is not finite". */
static int row_finite(size_t k, const setae_row *r, char *err, size_t errlen) {
  const char *bad = NULL;
  double v = 0;
  if (!isfinite(r->t)) bad = "t", v = r->t;
  else if (!isfinite(r->delta) && !(isnan(r->delta) && r->phase == SETAE_PHASE_DETACHED))
    bad = "delta", v = r->delta;
  else if (!isfinite(r->a)) bad = "a", v = r->a;
  else if (!isfinite(r->Q)) bad = "Q", v = r->Q;
  if (!bad) return SETAE_OK;
  if (err) snprintf(err, errlen, "row %zu: %s = %g is not finite", k + 1, bad, v);
  return SETAE_ERR_INVALID;
}

static int pressure_finite(size_t k, const setae_pressure_row *r, char *err, size_t errlen) {
  const char *bad = !isfinite(r->t) ? "t" : !isfinite(r->r) ? "r" : !isfinite(r->p) ? "p" : NULL;
  if (!bad) return SETAE_OK;
  if (err)
    snprintf(err, errlen, "pressure row %zu: %s = %g is not finite", k + 1, bad,
             bad[0] == 't' ? r->t : bad[0] == 'r' ? r->r : r->p);
  return SETAE_ERR_INVALID;
}

typedef struct {
  size_t n;
  const void *rows;
  const char *u[3]; /* issue 21: the header units (NULL: unnamed) */
} table;

static table make_table(const setae_output *o, size_t n, const void *rows) {
  table tb = {n, rows, {NULL, NULL, NULL}};
  for (int i = 0; i < 3; i++) tb.u[i] = setae_output_unit(o, i);
  return tb;
}

/* one row, every number in its shortest round-trip form (output_number.h) */
static int put_row(FILE *f, const setae_row *r) {
  char b[4][SETAE_NUM_CHARS];
  return fprintf(f, "%s,%s,%s,%s,%s\n", setae_num(b[0], r->t), setae_num(b[1], r->delta),
                 setae_num(b[2], r->a), setae_num(b[3], r->Q), setae_phase_name(r->phase)) < 0;
}

static int same_row(const setae_row *x, const setae_row *y) {
  return x->t == y->t && x->a == y->a && x->Q == y->Q && x->phase == y->phase &&
         (x->delta == y->delta || (isnan(x->delta) && isnan(y->delta)));
}

/* Issue 21: no duplicate rows. The rows at one time t are one row when an event or breakpoint
 * is among them (an event at a grid time: the event's values, located by the integrator's stop
 * or root, and its phase); rows at one t without an event are written each, an exact duplicate
 * of the row before dropped. */
static int write_rows(FILE *f, const void *ctx, char *err, size_t errlen) {
  const table *tb = ctx;
  const setae_row *r = tb->rows;
  for (size_t k = 0; k < tb->n; k++) /* all checked before a byte is written */
    if (row_finite(k, &r[k], err, errlen)) return SETAE_ERR_INVALID;
  static const char *const cols[] = {"t", "delta", "a", "Q", "phase"};
  if (setae_csv_header(f, tb->u, 5, cols, "TLLF")) return SETAE_ERR_IO;
  const setae_row *last = NULL;
  for (size_t k = 0; k < tb->n;) {
    size_t j = k, ev = tb->n;
    for (; j < tb->n && r[j].t == r[k].t; j++)
      if (r[j].is_event) ev = j;
    for (size_t i = ev < tb->n ? ev : k; i < (ev < tb->n ? ev + 1 : j); i++) {
      if (last && same_row(last, &r[i])) continue;
      if (put_row(f, &r[i])) return SETAE_ERR_IO;
      last = &r[i];
    }
    k = j;
  }
  return SETAE_OK;
}

static int write_pressure_rows(FILE *f, const void *ctx, char *err, size_t errlen) {
  const table *tb = ctx;
  const setae_pressure_row *r = tb->rows;
  for (size_t k = 0; k < tb->n; k++)
    if (pressure_finite(k, &r[k], err, errlen)) return SETAE_ERR_INVALID;
  static const char *const cols[] = {"t", "r", "p"};
  if (setae_csv_header(f, tb->u, 3, cols, "TLS")) return SETAE_ERR_IO;
  char b[3][SETAE_NUM_CHARS];
  for (size_t k = 0; k < tb->n; k++)
    if (fprintf(f, "%s,%s,%s\n", setae_num(b[0], r[k].t), setae_num(b[1], r[k].r),
                setae_num(b[2], r[k].p)) < 0)
      return SETAE_ERR_IO;
  return SETAE_OK;
}

int setae_output_add_rows(setae_output *o, const char *path, size_t n, const setae_row rows[],
                          char *err, size_t errlen) {
  if (n && !rows) return SETAE_ERR_INVALID;
  table tb = make_table(o, n, rows);
  return setae_output_add(o, path, write_rows, &tb, err, errlen);
}

int setae_output_add_pressure_rows(setae_output *o, const char *path, size_t n,
                                   const setae_pressure_row rows[], char *err, size_t errlen) {
  if (n && !rows) return SETAE_ERR_INVALID;
  table tb = make_table(o, n, rows);
  return setae_output_add(o, path, write_pressure_rows, &tb, err, errlen);
}

/* "PATH: no results to write" unless s has run successfully */
static int have_results(const setae_solver *s, const char *path, char *err, size_t errlen) {
  if (s && setae_solver_summary(s) && setae_solver_rows(s)) return SETAE_OK;
  if (err) {
    setae_escape(err, errlen, path ? path : "");
    size_t k = strlen(err);
    snprintf(err + k, errlen - k, ": no results to write");
  }
  return SETAE_ERR_STATE;
}

int setae_output_add_csv(setae_output *o, const char *path, const setae_solver *s, char *err,
                         size_t errlen) {
  int st = have_results(s, path, err, errlen);
  if (st) return st;
  return setae_output_add_rows(o, path, setae_solver_nrows(s), setae_solver_rows(s), err, errlen);
}

int setae_output_add_pressure_csv(setae_output *o, const char *path, const setae_solver *s,
                                  char *err, size_t errlen) {
  int st = have_results(s, path, err, errlen);
  if (st) return st;
  return setae_output_add_pressure_rows(o, path, setae_solver_npressure(s),
                                        setae_solver_pressure(s), err, errlen);
}

typedef int (*add_fn)(setae_output *, const char *, const setae_solver *, char *, size_t);

static int write_one(add_fn add, const char *path, const setae_solver *s, char *err,
                     size_t errlen) {
  setae_output *o = NULL;
  int st = setae_output_begin(&o);
  if (!st) st = add(o, path, s, err, errlen);
  if (!st) st = setae_output_commit(o, err, errlen);
  setae_output_abort(&o);
  return st;
}

int setae_write_csv(const char *path, const setae_solver *s, char *err, size_t errlen) {
  return write_one(setae_output_add_csv, path, s, err, errlen);
}

int setae_write_pressure_csv(const char *path, const setae_solver *s, char *err, size_t errlen) {
  return write_one(setae_output_add_pressure_csv, path, s, err, errlen);
}

int setae_summary_check_finite(const setae_summary *S, char *err, size_t errlen) {
  if (!S) return SETAE_ERR_STATE;
  const struct {
    const char *key;
    double v;
  } ev[] = {{"t_m", S->t_m},
            {"delta_m", S->delta_m},
            {"a_m", S->a_m},
            {"Q_m", S->Q_m},
            {"t_inc", S->t_inc},
            {"delta_inc", S->delta_inc},
            {"a_inc", S->a_inc},
            {"Q_inc", S->Q_inc},
            {"t_pulloff", S->t_pulloff},
            {"Q_pulloff", S->Q_pulloff},
            {"delta_pulloff", S->delta_pulloff},
            {"a_pulloff", S->a_pulloff},
            {"t_end", S->t_end},
            {"delta_end", S->delta_end},
            {"dt_inc", S->dt_inc},
            {"dt_pulloff", S->dt_pulloff},
            {"dt_end", S->dt_end},
            {"t_tail", S->t_tail},
            {"t_last", S->t_last},
            {"merge_bound", S->merge_bound}};
  for (size_t k = 0; k < sizeof ev / sizeof ev[0]; k++)
    if (isinf(ev[k].v)) {
      if (err) snprintf(err, errlen, "%s = %g is not finite", ev[k].key, ev[k].v);
      return SETAE_ERR_INVALID;
    }
  return SETAE_OK;
}

int setae_output_check_finite(const setae_solver *s, char *err, size_t errlen) {
  int st = have_results(s, "results", err, errlen);
  if (st) return st;
  st = setae_summary_check_finite(setae_solver_summary(s), err, errlen);
  if (st) return st;
  const setae_row *r = setae_solver_rows(s);
  for (size_t k = 0, n = setae_solver_nrows(s); k < n; k++)
    if ((st = row_finite(k, &r[k], err, errlen))) return st;
  const setae_pressure_row *p = setae_solver_pressure(s);
  for (size_t k = 0, n = setae_solver_npressure(s); k < n; k++)
    if ((st = pressure_finite(k, &p[k], err, errlen))) return st;
  return SETAE_OK;
}



void setae_summary_visit(const setae_scene *sc, const setae_solver *s, const setae_summary_visitor *f) {
  const setae_summary *S = setae_solver_summary(s);
  const setae_protocol *p = sc->protocol;
  const double *vk = setae_protocol_knot_values(p);
  size_t nk = setae_protocol_nknots(p);
  int force = setae_protocol_control(p) == SETAE_CONTROL_FORCE;
  double vmax = 0;
  for (size_t k = 0; k < nk; k++)
    if (vk[k] > vmax) vmax = vk[k];
  /* delta00: the maximum depth, which is the depth at t_m (also under force control) */
  double dmax = force ? S->delta_m : vmax;
  double V = setae_protocol_retract_speed(p);
  double tauR = setae_tau_R_of(sc->material);
  setae_kv_units(f, sc); /* issue 21: only when the scene names its units */
  setae_fibrillar_derived fd;
  if (setae_scene_fibrillar(sc, &fd) == SETAE_OK) {
    setae_ks(f, "foundation", "fibrillar");
    setae_kv(f, "E_inf", fd.E_inf);
    setae_kv(f, "lambda_f", fd.lambda_f);
    setae_kv(f, "lambda_s", fd.lambda_s);
    setae_kv(f, "c0", fd.c0);
    setae_kv(f, "A_e", fd.A_e);
    setae_kv(f, "c0bar", fd.c0bar);
  } else {
    setae_ks(f, "foundation", "winkler");
  }
  setae_kv(f, "k_inf", sc->k_inf);
  setae_kv(f, "R", sc->R);
  setae_kl(f, "prony_terms", (long)setae_material_nterms(sc->material));
  setae_kv(f, "rho", setae_material_rho(sc->material));
  setae_kv(f, "tau_R", tauR);
  setae_ks(f, "control", force ? "force" : "displacement");
  setae_ks(f, "protocol", setae_protocol_is_step_hold_retract(p) ? "step-hold-retract" : "table");
  setae_kv(f, "Q_max", force ? vmax : NAN);
  setae_kv(f, "delta_max", dmax);
  setae_kv(f, "V", V);
  static const char *law_names[] = {"none", "slp", "pc", "schapery"};
  setae_ks(f, "law", law_names[sc->adhesion]);
  setae_kv(f, "dl_max", sc->dl_max);
  setae_kv(f, "p_c", sc->p_c);
  setae_kv(f, "Gc", sc->Gc);
  setae_kv(f, "b", sc->b_adh);
  setae_kv(f, "chi", sc->chi);
  /* the dimensionless critical pressure p_c c0bar/(E_inf delta00) = p_c/(k_inf delta00) */
  setae_kv(f, "pc_bar", sc->p_c / (sc->k_inf * dmax));
  setae_kv(f, "eps0", sc->adhesion == SETAE_ADHESION_SLP ? dmax / sc->dl_max : NAN);
  setae_kv(f, "eps1", setae_protocol_is_step_hold_retract(p) ? dmax / (V * tauR) : NAN);
  setae_kv(f, "t_m", S->t_m);
  setae_kv(f, "delta_m", S->delta_m);
  setae_kv(f, "a_m", S->a_m);
  setae_kv(f, "Q_m", S->Q_m);
  setae_ks(f, "incubation",
          sc->adhesion == SETAE_ADHESION_NONE ? "nan"
          : (isnan(S->t_inc) ? "not ended by the end of the run" : "ended"));
  setae_kv(f, "t_inc", S->t_inc);
  setae_kv(f, "delta_inc", S->delta_inc);
  setae_kv(f, "a_inc", S->a_inc);
  setae_kv(f, "Q_inc", S->Q_inc);
  setae_kv(f, "t_pulloff", S->t_pulloff);
  setae_kv(f, "Q_pulloff", S->Q_pulloff);
  setae_kv(f, "delta_pulloff", S->delta_pulloff);
  setae_kv(f, "a_pulloff", S->a_pulloff);
  setae_ks(f, "pulloff_kind",
          isnan(S->Q_pulloff) ? "nan" : (S->pulloff_at_kink ? "kink" : "smooth"));
  setae_kv(f, "Qbar_pulloff", S->Q_pulloff / (2 * M_PI * sc->R * dmax * dmax * sc->k_inf));
  setae_kv(f, "t_end", S->t_end);
  setae_kv(f, "delta_end", S->delta_end);
  setae_kv(f, "dt_inc", S->dt_inc);
  setae_kv(f, "dt_pulloff", S->dt_pulloff);
  setae_kv(f, "dt_end", S->dt_end);
  setae_kv(f, "t_tail", S->t_tail);
  setae_ks(f, "detached", S->detached ? "yes" : "no");
  /* under force control the run ends where Q can no longer be followed: with law none, at
   * Q -> 0, which is full detachment; nothing is continued past that point */
  setae_ks(f, "end", S->detached ? (force && !setae_protocol_is_step_hold_retract(p)
                                               ? "detached at Q = 0 (force control cannot follow further)"
                                               : "full detachment")
                                        : "end of protocol or t_stop");
  setae_kv(f, "t_last", S->t_last);
  setae_kv(f, "rtol", setae_scene_rtol(sc));
  /* what the scene needed: the stages taken in closed form and the size of the DAE */
  setae_ks(f, "loading_stage", S->closed_form_loading ? "closed form" : "integrated");
  setae_ks(f, "unloading_stage",
           S->direct_unloading        ? "closed forms on one ramp; a^2 solved point by point, no IDA"
           : S->closed_form_unloading ? "closed forms of X_i, M_i on one ramp; a^2 integrated"
                                      : "internal variables integrated");
  setae_kl(f, "direct_unloading", S->direct_unloading ? 1 : 0);
  if (sc->adhesion == SETAE_ADHESION_SCHAPERY)
    setae_ks(f, "schapery_memory",
            S->closed_form_unloading ? "closed form" : "moment states n(n+2)");
  setae_kl(f, "unknowns", (long)S->unknowns);
  if (S->closed_form_unloading) {
    setae_kl(f, "terms_merged", (long)S->terms_merged);
    setae_kv(f, "merge_bound", S->merge_bound);
  }
  setae_kl(f, "steps", S->steps);
  setae_kl(f, "residual_evals", S->residual_evals);
  setae_kl(f, "jac_evals", S->jac_evals);
  setae_kl(f, "nonlin_iters", S->nonlin_iters);
  setae_kl(f, "err_test_fails", S->err_test_fails);
  setae_kl(f, "nonlin_conv_fails", S->nonlin_conv_fails);
  setae_kl(f, "root_evals", S->root_evals);
  setae_kl(f, "events", S->events);
  setae_kl(f, "restarts", S->restarts);
  setae_kv_validity(f, sc, S->a_m); /* issue 21: the model's own conditions, when broken */
}

void setae_print_summary(FILE *f, const setae_scene *sc, const setae_solver *s) {
  setae_summary_visitor v = setae_kv_file(f);
  setae_summary_visit(sc, s, &v);
}
