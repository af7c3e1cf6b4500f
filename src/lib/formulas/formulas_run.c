/* formulas_run.c: the formulas of a scene next to the converged homogenized solver
 * (setae_formulas handle, setae/formulas.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/exact.h"
#include "setae/formulas.h"
#include "setae/solver.h"

enum { NCURVE = 201, CHECK_MAX_STEPS = 20000 };

struct setae_formulas {
  setae_scene *scene; /* a copy, without t_stop */
  double rtol, rtol_check;
  int curves;
  const char *why_none;
  setae_formulas_params p;
  setae_formula_row rows[SETAE_FORMULA_COUNT];
  size_t nrows;
  char msg[512];
};

/* the first reason, in the order of the checks, why no formula applies; NULL if some do */
static const char *why_none_of(const setae_scene *s) {
  if (setae_scene_foundation(s) == SETAE_FOUNDATION_DISCRETE)
    return "the formulas are those of the homogenized model; a discrete pillar array has none "
           "(run it with 'setae run')";
  const setae_protocol *pr = setae_scene_protocol(s);
  if (setae_protocol_control(pr) == SETAE_CONTROL_FORCE)
    return "force control: the formulas of Sections 2 and 5 are stated for the displacement-"
           "controlled step-hold-retract (eq. 54)";
  if (!setae_protocol_is_step_hold_retract(pr))
    return "a table protocol: the formulas of Sections 2 and 5 are stated for the step-hold-"
           "retract protocol (eq. 54)";
  switch (setae_scene_adhesion(s)) {
  case SETAE_ADHESION_NONE:
    return "law none: no adhesion, so no incubation, pull-off or debonding formula applies";
  case SETAE_ADHESION_PC:
    return "law pc: the paper states no closed form for the quasi-static critical pressure "
           "beyond its equivalence with SLP at dl_max = p_c/k_inf in the relaxed state (5.4)";
  default: return NULL;
  }
}

int setae_formulas_create(const setae_scene *scene, setae_formulas **out) {
  if (!scene || !out) return SETAE_ERR_INVALID;
  *out = NULL;
  int st = setae_scene_check(scene, NULL, 0);
  if (st) return st;
  setae_formulas *f = calloc(1, sizeof *f);
  if (!f) return SETAE_ERR_NOMEM;
  f->rtol = 1e-10;
  f->rtol_check = 1e-12;
  f->curves = 1;
  f->why_none = why_none_of(scene);
  if (!f->why_none) {
    f->scene = setae_scene_clone(scene);
    if (!f->scene || setae_scene_set_output(f->scene, 2, NAN)) {
      setae_formulas_free(&f);
      return SETAE_ERR_NOMEM;
    }
    const setae_protocol *pr = setae_scene_protocol(scene);
    const double *kv = setae_protocol_knot_values(pr), *kt = setae_protocol_knot_times(pr);
    const int law = (int)setae_scene_adhesion(scene);
    st = setae_formulas_params_set(
        setae_scene_material(scene), law, setae_scene_k_inf(scene), setae_scene_R(scene), kv[0],
        kt[1], setae_protocol_retract_speed(pr),
        law == SETAE_ADHESION_SLP ? setae_scene_dl_max(scene) : setae_scene_p_c(scene), &f->p);
    if (st) {
      setae_formulas_free(&f);
      return st;
    }
  }
  *out = f;
  return SETAE_OK;
}

void setae_formulas_free(setae_formulas **f) {
  if (!f || !*f) return;
  setae_scene_free(&(*f)->scene);
  free(*f);
  *f = NULL;
}

int setae_formulas_set_rtol(setae_formulas *f, double rtol, double rtol_check) {
  if (!f || !(rtol >= 1e-14 && rtol <= 1e-2) ||
      !(rtol_check == 0 || (rtol_check >= 1e-14 && rtol_check <= 1e-2)))
    return SETAE_ERR_INVALID;
  f->rtol = rtol;
  f->rtol_check = rtol_check;
  return SETAE_OK;
}

int setae_formulas_set_curves(setae_formulas *f, int on) {
  if (!f) return SETAE_ERR_INVALID;
  f->curves = on != 0;
  return SETAE_OK;
}

const char *setae_formulas_message(const setae_formulas *f) { return f ? f->msg : ""; }
const char *setae_formulas_why_none(const setae_formulas *f) { return f ? f->why_none : NULL; }
const setae_formulas_params *setae_formulas_get_params(const setae_formulas *f) {
  return f && !f->why_none ? &f->p : NULL;
}
size_t setae_formulas_nrows(const setae_formulas *f) { return f ? f->nrows : 0; }
const setae_formula_row *setae_formulas_rows(const setae_formulas *f) { return f ? f->rows : NULL; }
double setae_formulas_rtol(const setae_formulas *f) { return f ? f->rtol : NAN; }
double setae_formulas_rtol_check(const setae_formulas *f) { return f ? f->rtol_check : NAN; }

/* what one run gives */
typedef struct {
  setae_summary S;
  double a_h;   /* a(t_h) */
  double gamma; /* least-squares slope of (a_m^2 - a^2)/a_m^2 against V (t - t_inc)/delta00 */
} run_out;

/* One solver run at rtol with the sorted output times t[n], one of which is th = t_h. */
static int run_once(setae_formulas *f, double rtol, size_t n, const double *t, double th,
                    run_out *o, int report) {
  setae_solver *sv = NULL;
  int st = setae_solver_create(f->scene, &sv);
  st = st ? st : setae_solver_set_rtol(sv, rtol);
  /* the check is a convergence check, not a result: capped (a few hundred steps is typical; at
   * rtol 1e-12 IDA can grind through 1e6 steps on a broad spectrum, validation/README.md) */
  st = st ? st : (report ? 0 : setae_solver_set_max_steps(sv, CHECK_MAX_STEPS));
  st = st ? st : setae_solver_set_event_rows(sv, 0);
  st = st ? st : (n ? setae_solver_set_output_times(sv, n, t) : 0);
  st = st ? st : setae_solver_run(sv);
  if (st) {
    if (report)
      snprintf(f->msg, sizeof f->msg, "the solver at rtol %g: %s%s%s", rtol, setae_strerror(st),
               sv && *setae_solver_message(sv) ? ": " : "", sv ? setae_solver_message(sv) : "");
    setae_solver_free(&sv);
    return st ? st : SETAE_ERR_SOLVER;
  }
  o->S = *setae_solver_summary(sv);
  const setae_row *rw = setae_solver_rows(sv);
  const size_t nr = setae_solver_nrows(sv);
  const double sm = f->p.a_m * f->p.a_m;
  o->a_h = o->S.detached && th >= o->S.t_end ? 0 : NAN;
  double sxy = 0, sxx = 0;
  for (size_t k = 0; k < nr; k++) {
    if (rw[k].t == th) o->a_h = rw[k].a;
    if (rw[k].t > o->S.t_inc && rw[k].t < o->S.t_end && rw[k].phase == SETAE_PHASE_RECEDING) {
      const double x = f->p.V * (rw[k].t - o->S.t_inc) / f->p.delta00;
      sxy += x * (1 - rw[k].a * rw[k].a / sm);
      sxx += x * x;
    }
  }
  o->gamma = sxx > 0 ? sxy / sxx : NAN;
  setae_solver_free(&sv);
  return SETAE_OK;
}

static double converged_of(setae_formula_id id, const run_out *o) {
  const setae_summary *S = &o->S;
  switch (id) {
  case SETAE_FORMULA_EQ61:
  case SETAE_FORMULA_EQ69:
  case SETAE_FORMULA_SLP_TINC: return S->dt_inc;
  case SETAE_FORMULA_EQ79:
  case SETAE_FORMULA_SLP_A: return o->a_h;
  case SETAE_FORMULA_EQ85:
  case SETAE_FORMULA_E8:
  case SETAE_FORMULA_SLP_QOFF: return S->Q_pulloff;
  case SETAE_FORMULA_EQ86:
  case SETAE_FORMULA_SLP_QM: return S->Q_m;
  case SETAE_FORMULA_SLP_QINC: return S->Q_inc;
  case SETAE_FORMULA_EQ87: return S->delta_inc;
  case SETAE_FORMULA_SLP_DEND: return S->delta_end;
  case SETAE_FORMULA_EQ89: return S->dt_end - S->dt_inc;
  case SETAE_FORMULA_EQ89_69:
  case SETAE_FORMULA_SLP_TEND: return S->dt_end;
  case SETAE_FORMULA_EQ90:
  case SETAE_FORMULA_SLP_EQ90: return o->gamma;
  default: return NAN;
  }
}

/* the scale of a difference: the converged value, or a_m (a may vanish) and delta00 (delta0 may
 * cross zero) */
static double scale_of(setae_formula_id id, const setae_formulas_params *p, double c) {
  switch (id) {
  case SETAE_FORMULA_EQ79:
  case SETAE_FORMULA_SLP_A: return p->a_m;
  case SETAE_FORMULA_EQ87:
  case SETAE_FORMULA_SLP_DEND: return p->delta00;
  default: return fabs(c);
  }
}

int setae_formulas_run(setae_formulas *f) {
  if (!f) return SETAE_ERR_INVALID;
  f->nrows = 0;
  f->msg[0] = 0;
  if (f->why_none) return SETAE_OK;
  const setae_formulas_params *p = &f->p;
  const setae_material *m = setae_scene_material(f->scene);
  const int slp = p->law == SETAE_ADHESION_SLP;
  setae_formula_id ids[SETAE_FORMULA_COUNT];
  size_t nid = 0;
  for (int i = slp ? SETAE_FORMULA_SLP_TINC : 0;
       i < (slp ? SETAE_FORMULA_COUNT : SETAE_FORMULA_SLP_TINC); i++)
    ids[nid++] = (setae_formula_id)i;
  double value[SETAE_FORMULA_COUNT];
  for (size_t k = 0; k < nid; k++) value[k] = setae_formulas_value(ids[k], p);
  /* the values that need the material */
  if (slp) {
    setae_exact_winkler_slp ex = {setae_material_nterms(m), setae_material_g(m),
                                  setae_material_tau(m), p->k_inf, p->R, p->delta00, p->t_m,
                                  p->V, p->dl_max};
    setae_exact_winkler_slp_events ev;
    char emsg[sizeof f->msg - 32];
    /* refused where its pull-off would lose the digits asked for (the solver's bound) */
    int st = setae_exact_winkler_slp_solve_rtol(&ex, f->rtol, &ev, emsg, sizeof emsg);
    if (st) {
      snprintf(f->msg, sizeof f->msg, "the exact Section 2 solution: %s", emsg);
      return st;
    }
    for (size_t k = 0; k < nid; k++) {
      if (ids[k] == SETAE_FORMULA_SLP_QM) value[k] = ev.Q_m;
      if (ids[k] == SETAE_FORMULA_SLP_QINC) value[k] = ev.Q_inc;
      if (ids[k] == SETAE_FORMULA_SLP_QOFF) value[k] = ev.Q_pulloff;
    }
  } else {
    double D = NAN;
    int st = setae_formulas_eq61(m, p->pbar_c, p->V, &D);
    if (st) {
      snprintf(f->msg, sizeof f->msg, "eq. 61 could not be solved: %s", setae_strerror(st));
      return st;
    }
    value[SETAE_FORMULA_EQ61] = D;
  }
  /* the half-debonding time of the formula (eq. 79 or eq. 6) */
  const double t_h = p->t_m + p->D0 + 0.5 * (slp ? p->delta00 / p->V : p->T);
  run_out hi, ck;
  const double th1[1] = {t_h};
  int st = run_once(f, f->rtol, 1, th1, t_h, &hi, 1);
  if (st == SETAE_ERR_SOLVER) {
    /* the output time itself can trip the integrator (IDAGetDky's IDA_BAD_T right after t_m on
     * a microsecond unloading, validation/README.md): the events without it, a(t_h) NaN */
    char first[sizeof f->msg];
    memcpy(first, f->msg, sizeof first);
    st = run_once(f, f->rtol, 0, NULL, t_h, &hi, 1);
    if (st) memcpy(f->msg, first, sizeof first);
    else hi.a_h = NAN;
  }
  if (st) return st;
  double *tc = NULL;
  size_t nt = 1;
  if (f->curves && hi.S.detached && isfinite(hi.S.t_inc) && isfinite(hi.a_h)) {
    tc = malloc((NCURVE + 1) * sizeof *tc);
    if (!tc) return SETAE_ERR_NOMEM;
    /* interior points of the converged (t_inc, t_end), on the unloading clock, and t_h */
    nt = 0;
    for (size_t k = 1; k <= NCURVE; k++) {
      const double t = p->t_m + hi.S.dt_inc + (hi.S.dt_end - hi.S.dt_inc) * (double)k / (NCURVE + 1);
      if (t != t_h && (nt == 0 || t > tc[nt - 1])) tc[nt++] = t;
    }
    size_t j = nt;
    while (j > 0 && tc[j - 1] > t_h) {
      tc[j] = tc[j - 1];
      j--;
    }
    tc[j] = t_h;
    nt++;
    /* a failed curve run leaves the first run's events, gamma NaN */
    if (run_once(f, f->rtol, nt, tc, t_h, &hi, 0)) {
      free(tc);
      tc = NULL;
      nt = 1;
    }
  }
  int have_ck = 0;
  if (f->rtol_check > 0) {
    if (!tc) have_ck = run_once(f, f->rtol_check, 1, th1, t_h, &ck, 0) == SETAE_OK;
    else have_ck = run_once(f, f->rtol_check, nt, tc, t_h, &ck, 0) == SETAE_OK;
  }
  free(tc);
  for (size_t k = 0; k < nid; k++) {
    setae_formula_row *r = &f->rows[f->nrows++];
    r->id = ids[k];
    r->value = value[k];
    r->converged = converged_of(ids[k], &hi);
    r->check = have_ck ? converged_of(ids[k], &ck) : NAN;
    const double sc = scale_of(ids[k], p, r->converged);
    r->rel_diff = fabs(r->value - r->converged) / sc;
    r->convergence = have_ck ? fabs(r->converged - r->check) / scale_of(ids[k], p, r->check) : NAN;
    r->verdict = setae_formulas_judge(ids[k], p, &r->predicted, &r->reason);
    /* the verdict also follows the measurement: the difference and the convergence check */
    r->verdict = setae_formulas_verdict(r->verdict, r->rel_diff, r->convergence,
                                        f->rtol_check > 0, &r->reason);
  }
  return SETAE_OK;
}
