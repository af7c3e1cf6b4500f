/* output_discrete.c: the discrete engine's CSV writers (time history, pillar snapshots), the
 * finiteness checks of its results and its key = value summary (setae/io.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "setae/discrete.h"
#include "io/summary_kv.h"
#include "setae/error.h"
#include "setae/io.h"
#include "io/output_units.h"
#include "io/output_number.h"
#include "setae/material.h"
#include "setae/protocol.h"

/* The patch rule of the engine's automatic radius (src/lib/discrete/problem.c, engine.c). */
static const char *const radius_rule =
    "1.2 x the punch reach at the largest approach + 2 spacings, around the lattice site nearest "
    "the punch centre (enlarged to 1.5 x the largest contact radius + 2 spacings when the contact "
    "came within 2 spacings of the edge)";

/* The first value of a row that the CSV may not hold, as "row K: NAME = VALUE is not finite":
 * delta may be NaN only on a row with no pillar attached (force control, delta0 undefined). */
static int row_finite(size_t k, const setae_discrete_row *r, char *err, size_t errlen) {
  const char *bad = NULL;
  double v = 0;
  if (!isfinite(r->t)) bad = "t", v = r->t;
  else if (!isfinite(r->delta) && !(isnan(r->delta) && r->n_attached == 0))
    bad = "delta", v = r->delta;
  else if (!isfinite(r->a)) bad = "a", v = r->a;
  else if (!isfinite(r->Q)) bad = "Q", v = r->Q;
  if (!bad) return SETAE_OK;
  if (err) snprintf(err, errlen, "row %zu: %s = %g is not finite", k + 1, bad, v);
  return SETAE_ERR_INVALID;
}

static int pillar_finite(size_t k, const setae_pillar_row *r, char *err, size_t errlen) {
  const char *bad = NULL;
  double v = 0;
  if (!isfinite(r->t)) bad = "t", v = r->t;
  else if (!isfinite(r->x)) bad = "x", v = r->x;
  else if (!isfinite(r->y)) bad = "y", v = r->y;
  else if (!isfinite(r->P)) bad = "P", v = r->P;
  else if (!isfinite(r->delta)) bad = "delta", v = r->delta;
  else if (isinf(r->strength)) bad = "strength", v = r->strength; /* NaN: law none */
  if (!bad) return SETAE_OK;
  if (err) snprintf(err, errlen, "pillar row %zu: %s = %g is not finite", k + 1, bad, v);
  return SETAE_ERR_INVALID;
}

typedef struct {
  size_t n;
  const void *rows;
  const char *u[3]; /* issue 21: the header units (NULL: unnamed) */
  const setae_discrete *d; /* the run whose history this is (its control names the phases), or
                            * NULL: rows alone, displacement control */
} table;

static table make_table(const setae_output *o, size_t n, const void *rows) {
  table tb = {n, rows, {NULL, NULL, NULL}, NULL};
  for (int i = 0; i < 3; i++) tb.u[i] = setae_output_unit(o, i);
  return tb;
}

static int write_rows(FILE *f, const void *ctx, char *err, size_t errlen) {
  const table *tb = ctx;
  const setae_discrete_row *r = tb->rows;
  for (size_t k = 0; k < tb->n; k++) /* all checked before a byte is written */
    if (row_finite(k, &r[k], err, errlen)) return SETAE_ERR_INVALID;
  static const char *const cols[] = {"t", "delta", "a", "Q", "n_attached", "phase"};
  static const char codes[6] = {'T', 'L', 'L', 'F', 0, 0}; /* n_attached, phase: no unit */
  if (setae_csv_header(f, tb->u, 6, cols, codes)) return SETAE_ERR_IO;
  /* issue 21: every number in its shortest round-trip form; an exact duplicate of the row before
   * (an event row at a grid time) dropped; two rows at one t with other values are a jump (an
   * avalanche: the force before and after it), both kept */
  char b[4][SETAE_NUM_CHARS];
  for (size_t k = 0; k < tb->n; k++) {
    const setae_discrete_row *x = &r[k], *y = k ? &r[k - 1] : NULL;
    if (y && x->t == y->t && x->a == y->a && x->Q == y->Q && x->n_attached == y->n_attached &&
        (x->delta == y->delta || (isnan(x->delta) && isnan(y->delta))))
      continue;
    const char *ph = tb->d ? setae_discrete_row_phase(tb->d, k)
                           : setae_discrete_rows_phase(r, tb->n, 0, k);
    if (fprintf(f, "%s,%s,%s,%s,%zu,%s\n", setae_num(b[0], x->t), setae_num(b[1], x->delta),
                setae_num(b[2], x->a), setae_num(b[3], x->Q), x->n_attached, ph ? ph : "") < 0)
      return SETAE_ERR_IO;
  }
  return SETAE_OK;
}

static int write_pillar_rows(FILE *f, const void *ctx, char *err, size_t errlen) {
  const table *tb = ctx;
  const setae_pillar_row *r = tb->rows;
  for (size_t k = 0; k < tb->n; k++)
    if (pillar_finite(k, &r[k], err, errlen)) return SETAE_ERR_INVALID;
  /* strength: the criterion's constant, a force (pc, schapery) or a length (slp): no unit named */
  static const char *const cols[] = {"t", "x", "y", "P", "delta", "state", "strength"};
  static const char codes[7] = {'T', 'L', 'L', 'F', 'L', 0, 0};
  if (setae_csv_header(f, tb->u, 7, cols, codes)) return SETAE_ERR_IO;
  char b[6][SETAE_NUM_CHARS];
  for (size_t k = 0; k < tb->n; k++) /* every number exactly (shortest round trip), issue 21 */
    if (fprintf(f, "%s,%s,%s,%s,%s,%s,%s\n", setae_num(b[0], r[k].t), setae_num(b[1], r[k].x),
                setae_num(b[2], r[k].y), setae_num(b[3], r[k].P), setae_num(b[4], r[k].delta),
                setae_pillar_state_name(r[k].state), setae_num(b[5], r[k].strength)) < 0)
      return SETAE_ERR_IO;
  return SETAE_OK;
}

int setae_output_add_discrete_rows(setae_output *o, const char *path, size_t n,
                                   const setae_discrete_row rows[], char *err, size_t errlen) {
  if (n && !rows) return SETAE_ERR_INVALID;
  table tb = make_table(o, n, rows);
  return setae_output_add(o, path, write_rows, &tb, err, errlen);
}

int setae_output_add_pillar_rows(setae_output *o, const char *path, size_t n,
                                 const setae_pillar_row rows[], char *err, size_t errlen) {
  if (n && !rows) return SETAE_ERR_INVALID;
  table tb = make_table(o, n, rows);
  return setae_output_add(o, path, write_pillar_rows, &tb, err, errlen);
}

/* "PATH: no results to write" unless d has run successfully */
static int have_results(const setae_discrete *d, const char *path, char *err, size_t errlen) {
  if (d && setae_discrete_get_summary(d) && setae_discrete_rows(d)) return SETAE_OK;
  if (err) {
    setae_escape(err, errlen, path ? path : "");
    size_t k = strlen(err);
    snprintf(err + k, errlen - k, ": no results to write");
  }
  return SETAE_ERR_STATE;
}

int setae_output_add_discrete_csv(setae_output *o, const char *path, const setae_discrete *d,
                                  char *err, size_t errlen) {
  int st = have_results(d, path, err, errlen);
  if (st) return st;
  size_t n = setae_discrete_nrows(d);
  const setae_discrete_row *rows = setae_discrete_rows(d);
  if (n && !rows) return SETAE_ERR_INVALID;
  table tb = make_table(o, n, rows);
  tb.d = d;
  return setae_output_add(o, path, write_rows, &tb, err, errlen);
}

int setae_output_add_pillar_csv(setae_output *o, const char *path, const setae_discrete *d,
                                char *err, size_t errlen) {
  int st = have_results(d, path, err, errlen);
  if (st) return st;
  return setae_output_add_pillar_rows(o, path, setae_discrete_npillar_rows(d),
                                      setae_discrete_pillar_rows(d), err, errlen);
}

/* ---- finiteness ---------------------------------------------------------------------------- */

typedef struct {
  const char *key;
  double v;
  int may_be_nan; /* 1: NaN means "does not apply" even when the event happened */
} value;

/* An event: its time t (NaN: did not happen) and its values. Every value is refused when
 * infinite; when the event happened, each value must be finite unless may_be_nan. */
static int event_finite(const value *ev, size_t n, char *err, size_t errlen) {
  for (size_t k = 0; k < n; k++) {
    int happened = !isnan(ev[0].v);
    if (isinf(ev[k].v) || (happened && isnan(ev[k].v) && !ev[k].may_be_nan)) {
      if (err) snprintf(err, errlen, "%s = %g is not finite", ev[k].key, ev[k].v);
      return SETAE_ERR_INVALID;
    }
  }
  return SETAE_OK;
}

int setae_discrete_summary_check_finite(const setae_discrete_summary *S, const setae_scene *scene,
                                        char *err, size_t errlen) {
  if (!S || !scene) return SETAE_ERR_STATE;
  int force = setae_protocol_control(setae_scene_protocol(scene)) == SETAE_CONTROL_FORCE;
  /* always there: t_last and the patch (an "event" that always happens) */
  const value run[] = {{"t_last", S->t_last, 0}, {"radius", S->radius, 0},
                       {"r_touch_max", S->r_touch_max, 0}};
  const value m[] = {{"t_m", S->t_m, 0}, {"delta_m", S->delta_m, 0}, {"Q_m", S->Q_m, 0}};
  const value inc[] = {{"t_inc", S->t_inc, 0}, {"delta_inc", S->delta_inc, force},
                       {"Q_inc", S->Q_inc, 0}};
  const value po[] = {{"t_pulloff", S->t_pulloff, 0}, {"Q_pulloff", S->Q_pulloff, 0},
                      {"delta_pulloff", S->delta_pulloff, force}};
  const value end[] = {{"t_end", S->t_end, 0}, {"delta_end", S->delta_end, force}};
  /* Q_jump: the engine may leave it NaN (the force that could not be carried) */
  const value jump[] = {{"t_jump", S->t_jump, 0}, {"Q_jump", S->Q_jump, 1}};
  if (isnan(S->t_last)) {
    if (err) snprintf(err, errlen, "t_last = nan is not finite");
    return SETAE_ERR_INVALID;
  }
  int st = event_finite(run, 3, err, errlen);
  if (!st) st = event_finite(m, 3, err, errlen);
  if (!st) st = event_finite(inc, 3, err, errlen);
  if (!st) st = event_finite(po, 3, err, errlen);
  if (!st) st = event_finite(end, 2, err, errlen);
  if (!st) st = event_finite(jump, 2, err, errlen);
  if (st) return st;
  /* the flags and their events agree */
  const char *bad = S->detached && isnan(S->t_end)        ? "t_end"
                    : S->force_jump && isnan(S->t_jump)   ? "t_jump"
                                                          : NULL;
  if (bad) {
    if (err) snprintf(err, errlen, "%s = nan is not finite", bad);
    return SETAE_ERR_INVALID;
  }
  return SETAE_OK;
}

int setae_discrete_check_finite(const setae_discrete *d, const setae_scene *scene, char *err,
                                size_t errlen) {
  int st = have_results(d, "results", err, errlen);
  if (st) return st;
  st = setae_discrete_summary_check_finite(setae_discrete_get_summary(d), scene, err, errlen);
  if (st) return st;
  const setae_discrete_row *r = setae_discrete_rows(d);
  for (size_t k = 0, n = setae_discrete_nrows(d); k < n; k++)
    if ((st = row_finite(k, &r[k], err, errlen))) return st;
  const setae_pillar_row *p = setae_discrete_pillar_rows(d);
  for (size_t k = 0, n = setae_discrete_npillar_rows(d); k < n; k++)
    if ((st = pillar_finite(k, &p[k], err, errlen))) return st;
  return SETAE_OK;
}

/* ---- summary ------------------------------------------------------------------------------- */

static void kz(const setae_summary_visitor *f, const char *key, size_t v) { setae_kl(f, key, (long)v); }


/* the array, the backing layer and the punch */
static void print_geometry(const setae_summary_visitor *f, const setae_scene *sc) {
  static const char *const lattices[] = {"square", "hexagonal"};
  static const char *const backings[] = {"none", "halfspace", "layer"};
  static const char *const shapes[] = {"sphere", "flat", "cone", "power"};
  setae_discrete_array da;
  setae_punch pu;
  setae_ks(f, "foundation", "discrete");
  if (setae_scene_discrete(sc, &da) == SETAE_OK) {
    setae_kv(f, "E_inf", da.array.E_inf);
    setae_kv(f, "nu", da.array.nu);
    setae_kv(f, "b", da.array.b);
    setae_kv(f, "l", da.array.l);
    setae_kv(f, "spacing", da.array.spacing);
    setae_ks(f, "lattice", lattices[da.array.lattice == SETAE_LATTICE_HEXAGONAL]);
    setae_ks(f, "backing", (unsigned)da.backing.type < 3 ? backings[da.backing.type] : "?");
    setae_kv(f, "H", da.backing.type == SETAE_BACKING_LAYER ? da.backing.H : NAN);
  }
  if (setae_scene_punch(sc, &pu) == SETAE_OK) {
    setae_ks(f, "punch", (unsigned)pu.shape < 4 ? shapes[pu.shape] : "?");
    setae_kv(f, "R", pu.R);
    setae_kv(f, "radius_p", pu.radius_p);
    setae_kv(f, "half_angle", pu.half_angle);
    setae_kv(f, "punch_n", pu.n);
    setae_kv(f, "x0", pu.x0);
    setae_kv(f, "y0", pu.y0);
    double tx = 0, ty = 0;
    setae_scene_punch_tilt(sc, &tx, &ty);
    setae_kv(f, "tilt_x", tx);
    setae_kv(f, "tilt_y", ty);
  }
}

void setae_discrete_summary_visit(const setae_scene *sc, const setae_discrete *d,
                                  const setae_summary_visitor *f) {
  const setae_discrete_summary *S = setae_discrete_get_summary(d);
  if (!S) return;
  const setae_protocol *p = setae_scene_protocol(sc);
  const setae_material *mat = setae_scene_material(sc);
  const double *vk = setae_protocol_knot_values(p);
  size_t nk = setae_protocol_nknots(p);
  int force = setae_protocol_control(p) == SETAE_CONTROL_FORCE;
  int shr = setae_protocol_is_step_hold_retract(p);
  double vmax = 0;
  for (size_t k = 0; k < nk; k++)
    if (vk[k] > vmax) vmax = vk[k];
  double dmax = force ? S->delta_m : vmax; /* delta00, as in setae_print_summary */
  double V = setae_protocol_retract_speed(p);
  double tauR = setae_tau_R_of(mat);
  setae_adhesion_law law = setae_scene_adhesion(sc);
  static const char *const law_names[] = {"none", "slp", "pc", "schapery"};

  setae_kv_units(f, sc); /* issue 21: only when the scene names its units */
  print_geometry(f, sc);
  setae_kl(f, "prony_terms", (long)setae_material_nterms(mat));
  setae_kv(f, "rho", setae_material_rho(mat));
  setae_kv(f, "tau_R", tauR);
  setae_ks(f, "control", force ? "force" : "displacement");
  setae_ks(f, "protocol", shr ? "step-hold-retract"
                         : setae_protocol_is_cyclic(setae_scene_protocol(sc)) ? "cyclic"
                                                                              : "table");
  setae_kv(f, "Q_max", force ? vmax : NAN);
  setae_kv(f, "delta_max", dmax);
  setae_kv(f, "V", V);
  setae_ks(f, "law", (unsigned)law < 4 ? law_names[law] : "?");
  setae_kv(f, "dl_max", law == SETAE_ADHESION_SLP ? setae_scene_dl_max(sc) : NAN);
  setae_kv(f, "P_c", setae_scene_P_c(sc));
  { /* issue 20: the strength statistics (the law's scale above times a sample per pillar) */
    double shape;
    unsigned long seed;
    setae_strength_law sl = setae_scene_strength(sc, &shape, &seed);
    setae_ks(f, "strength", setae_strength_law_name(sl));
    setae_kv(f, "strength_m", sl == SETAE_STRENGTH_WEIBULL ? shape : NAN);
    setae_kv(f, "strength_cv",
             sl == SETAE_STRENGTH_LOGNORMAL || sl == SETAE_STRENGTH_NORMAL ? shape : NAN);
    setae_kl(f, "strength_seed", sl == SETAE_STRENGTH_UNIFORM ? 0 : (long)seed);
  }
  /* eps0 = delta00/dl_max (nan for dl_max = 0: no length to compare with) */
  double dl = setae_scene_dl_max(sc);
  setae_kv(f, "eps0", law == SETAE_ADHESION_SLP && dl > 0 ? dmax / dl : NAN);
  setae_kv(f, "eps1", shr ? dmax / (V * tauR) : NAN);

  setae_kv(f, "t_m", S->t_m);
  setae_kv(f, "delta_m", S->delta_m);
  setae_kv(f, "Q_m", S->Q_m);
  setae_ks(f, "incubation",
          law == SETAE_ADHESION_NONE ? "nan"
          : (isnan(S->t_inc) ? "not ended by the end of the run" : "ended"));
  setae_kv(f, "t_inc", S->t_inc);
  setae_kv(f, "delta_inc", S->delta_inc);
  setae_kv(f, "Q_inc", S->Q_inc);
  setae_kv(f, "t_pulloff", S->t_pulloff);
  setae_kv(f, "Q_pulloff", S->Q_pulloff);
  setae_kv(f, "delta_pulloff", S->delta_pulloff);
  setae_kv(f, "t_end", S->t_end);
  setae_kv(f, "delta_end", S->delta_end);
  setae_ks(f, "detached", S->detached ? "yes" : "no");
  setae_ks(f, "force_jump", S->force_jump ? "yes" : "no");
  setae_kv(f, "t_jump", S->t_jump);
  /* the force that could not be carried: Q(t_jump) of the protocol where the engine left it */
  setae_kv(f, "Q_jump", S->force_jump && isnan(S->Q_jump) ? setae_protocol_value(p, S->t_jump)
                                                    : S->Q_jump);
  setae_ks(f, "end",
          S->force_jump ? "pull-off jump: under force control Q could not be followed past t_jump"
          : S->detached ? "full detachment"
          : S->capped   ? "retraction cap t_cap = t_unload + 100 L/V reached, still attached"
                        : "end of protocol or t_stop");
  setae_kv(f, "t_last", S->t_last);
  /* the tolerance that ran: IDA's rtol, or the recurrence's fixed step (its error is second
   * order in dt, and rtol does not set it: never print a tolerance that was not used) */
  if (S->method == SETAE_DISCRETE_RECURRENCE) {
    setae_kv(f, "steps_per_scale", S->steps_per_scale);
    setae_kv(f, "dt", S->dt);
  } else {
    setae_kv(f, "rtol", setae_scene_rtol(sc));
  }

  kz(f, "n_pillars", S->n_pillars);
  setae_kv(f, "radius", S->radius);
  setae_kl(f, "radius_auto", (long)(S->radius_auto ? 1 : 0));
  long rnx = 0, rny = 0;
  int rect = setae_scene_rectangle(sc, &rnx, &rny) == SETAE_OK;
  size_t nsites = 0; /* issue 20: explicit sites are, like a rectangle, the whole sample */
  int sites = setae_scene_sites(sc, &nsites, NULL, NULL, NULL, NULL) == SETAE_OK;
  setae_ks(f, "radius_rule", S->radius_auto ? radius_rule
                             : sites ? "explicit sites ([foundation] sites): the disc of their area"
                             : rect ? "a rectangle ([foundation] patch): the disc of its area"
                                    : "given ([foundation] radius)");
  rect = rect || sites;
  setae_kv(f, "r_touch_max", S->r_touch_max);
  /* a given patch whose edge the contact reached: a larger one may change the result (a
   * rectangle is the whole sample: its edge is the sample's, never a limit of the model) */
  setae_kl(f, "patch_limited", (long)(S->patch_limited && !rect ? 1 : 0));
  setae_ks(f, "patch", sites ? "sites" : rect ? "rectangle" : "disc");
  setae_kl(f, "nx", rect ? rnx : 0);
  setae_kl(f, "ny", rect ? rny : 0);
  kz(f, "n_contact_max", S->n_contact_max);
  kz(f, "touch_events", S->touch_events);
  kz(f, "detach_events", S->detach_events);
  kz(f, "largest_avalanche", S->largest_avalanche);
  setae_ks(f, "method", S->method == SETAE_DISCRETE_RECURRENCE ? "recurrence"
                       : S->method == SETAE_DISCRETE_REDUCED  ? "reduced"
                                                              : "ida");
  if (S->method_note[0]) setae_ks(f, "method_note", S->method_note);
  setae_ks(f, "linalg", S->linalg == SETAE_DISCRETE_LINALG_FFT ? "fft" : "dense");
  kz(f, "unknowns", S->unknowns);
  setae_kl(f, "steps", S->steps);
  setae_kl(f, "residual_evals", S->residual_evals);
  setae_kl(f, "nonlin_iters", S->nonlin_iters);
  setae_kl(f, "err_test_fails", S->err_test_fails);
  setae_kl(f, "nonlin_conv_fails", S->nonlin_conv_fails);
  setae_kl(f, "root_evals", S->root_evals);
  setae_kl(f, "restarts", S->restarts);
  setae_kl(f, "lin_solves", S->lin_solves);
  setae_kl(f, "krylov_iters", S->krylov_iters);
  setae_kl(f, "products", S->products);
  if (S->method == SETAE_DISCRETE_REDUCED) { /* its bases and avalanche re-solves */
    setae_kl(f, "set_changes", S->set_changes);
    setae_kl(f, "avalanche_rounds", S->avalanche_rounds);
  }
  /* issue 18: the fast Prony terms merged into the relaxed modulus and their bound, and the
   * retraction cap of a step-hold-retract run without t_stop */
  kz(f, "terms_merged", S->terms_merged);
  setae_kv(f, "merge_bound", S->merge_bound);
  setae_kv(f, "t_cap", S->t_cap);
}

void setae_print_discrete_summary(FILE *f, const setae_scene *sc, const setae_discrete *d) {
  setae_summary_visitor v = setae_kv_file(f);
  setae_discrete_summary_visit(sc, d, &v);
}
