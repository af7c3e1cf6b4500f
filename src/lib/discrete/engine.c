/* engine.c: the discrete engine's handle (setae/discrete.h): options, the choice of integrator
 * and linear algebra, the automatic patch, the results. */
#define _POSIX_C_SOURCE 200809L /* sysconf */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "discrete/engine_impl.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "util/fault.h"
#include "util/grow.h"
#include "util/numerics.h"

/* AUTO runs the reduced engine under displacement control (issue 19: faster than IDA on the
 * benchmark scene, equal to it at rtol 1e-11 to <= 1e-9) and IDA under force control (the reduced
 * engine has none); IDA was faster than the recurrence at every accuracy measured, and it reaches
 * tight tolerances that the second-order recurrence needs very many steps for; the recurrence
 * also has no force control. */

const char *setae_pillar_state_name(setae_pillar_state s) {
  switch (s) {
  case SETAE_PILLAR_FREE: return "free";
  case SETAE_PILLAR_ATTACHED: return "attached";
  case SETAE_PILLAR_DETACHED: return "detached";
  }
  return "unknown";
}

void dsum_reset(setae_discrete_summary *S) {
  memset(S, 0, sizeof *S);
  S->t_m = S->delta_m = S->Q_m = NAN;
  S->t_inc = S->delta_inc = S->Q_inc = NAN;
  S->t_pulloff = S->Q_pulloff = S->delta_pulloff = NAN;
  S->t_end = S->delta_end = NAN;
  S->t_jump = S->Q_jump = NAN;
  S->t_last = NAN;
  S->dt = S->steps_per_scale = NAN;
  S->r_touch_max = 0;
}

void dsum_q_candidate(setae_discrete_summary *S, const dproblem *pb, double t, double Q,
                      double delta) {
  if (!(t >= pb->t_unload) || !isfinite(Q)) return;
  if (isnan(S->Q_pulloff) || Q < S->Q_pulloff) {
    S->Q_pulloff = Q;
    S->t_pulloff = t;
    S->delta_pulloff = delta;
  }
}

void dsum_event(setae_discrete_summary *S, double t, size_t ns, size_t *ns_prev, size_t ntouch,
                size_t ndet, double delta, double Q) {
  if (ns > S->n_contact_max) S->n_contact_max = ns;
  if (ntouch) S->touch_events++;
  if (ndet) {
    S->detach_events++;
    if (ndet > S->largest_avalanche) S->largest_avalanche = ndet;
    if (isnan(S->t_inc)) {
      S->t_inc = t;
      S->delta_inc = delta;
      S->Q_inc = Q;
    }
  }
  if (ns == 0 && *ns_prev > 0) {
    S->t_end = t;
    S->delta_end = delta;
  }
  *ns_prev = ns;
}

size_t dav_murty(size_t viol, size_t last, size_t *best, size_t *fails) {
  if (viol < *best) {
    *best = viol;
    *fails = 0;
  } else
    ++*fails;
  return *fails >= 3 ? last : (size_t)-1;
}

void dav_net(size_t n, const unsigned char *before, const unsigned char *after, size_t *ntouch,
             size_t *ndet) {
  *ntouch = *ndet = 0;
  for (size_t j = 0; j < n; j++) {
    *ndet += before[j] && !after[j];
    *ntouch += !before[j] && after[j];
  }
}

void dsum_reach(setae_discrete_summary *S, const dproblem *pb, const unsigned char *att) {
  for (size_t j = 0; j < pb->n; j++)
    if (att[j] && pb->r[j] > S->r_touch_max) S->r_touch_max = pb->r[j];
}

int dres_row(dresults *r, double t, double delta, double a, double Q, size_t natt, int is_event) {
  setae_discrete_row *nr = setae_grow(r->rows, &r->caprows, r->nrows, sizeof *r->rows);
  if (!nr) return SETAE_ERR_NOMEM;
  r->rows = nr;
  r->rows[r->nrows++] = (setae_discrete_row){t, delta, a, Q, natt, is_event};
  return SETAE_OK;
}

int dres_pillars(dresults *r, const dproblem *pb, double t, const double *P, const double *w,
                 const unsigned char *state) {
  for (size_t j = 0; j < pb->n; j++) {
    setae_pillar_row *nr = setae_grow(r->prow, &r->capprow, r->nprow, sizeof *r->prow);
    if (!nr) return SETAE_ERR_NOMEM;
    r->prow = nr;
    r->prow[r->nprow++] =
        (setae_pillar_row){t, pb->x[j], pb->y[j], P[j], w[j], (setae_pillar_state)state[j]};
  }
  return SETAE_OK;
}

void dres_free(dresults *r) {
  free(r->rows);
  free(r->prow);
  memset(r, 0, sizeof *r);
}

int setae_discrete_create(const setae_scene *scene, setae_discrete **out, char *msg,
                          size_t msglen) {
  char buf[320];
  if (!msg) {
    msg = buf;
    msglen = sizeof buf;
  }
  setae_numerics_init();
  if (!out || !scene) {
    snprintf(msg, msglen, "NULL scene or handle");
    return SETAE_ERR_INVALID;
  }
  *out = NULL;
  int st = setae_scene_check(scene, msg, msglen);
  if (st != SETAE_OK) return st;
  setae_discrete_array da;
  if (setae_scene_discrete(scene, &da) != SETAE_OK) {
    snprintf(msg, msglen, "the scene's foundation is not discrete ([foundation] type = discrete)");
    return SETAE_ERR_INVALID;
  }
  setae_discrete *d = setae_calloc(1, sizeof *d);
  if (!d) return SETAE_ERR_NOMEM;
  d->scene = setae_scene_clone(scene);
  if (!d->scene) {
    free(d);
    return SETAE_ERR_NOMEM;
  }
  d->rtol = setae_scene_rtol(scene);
  d->method = SETAE_DISCRETE_AUTO;
  d->linalg = SETAE_DISCRETE_LINALG_AUTO;
  d->steps_per_scale = 20;
  d->max_steps = 200000; /* a run of 1e5 pillars takes ~2e3 steps; a law that never lets go
                           * (P_c = 1e20) fails here in seconds, not minutes */
  d->event_rows = 1;
  d->radius = da.radius;
  d->radius_auto = isnan(da.radius);
  if (d->radius_auto) d->radius = dproblem_auto_radius(scene);
  if (!(d->radius > 0) || !isfinite(d->radius)) {
    snprintf(msg, msglen, "no patch radius could be chosen (give [foundation] radius)");
    setae_discrete_free(&d);
    return SETAE_ERR_INVALID;
  }
  double est = setae_lattice_count_estimate(da.array.lattice, da.array.spacing, d->radius);
  if (!(est <= SETAE_LATTICE_N_MAX)) {
    snprintf(msg, msglen,
             "the patch of radius %.6g would need about %.3g pillars (at most %d fit): give a "
             "smaller [foundation] radius or a larger spacing",
             d->radius, est, SETAE_LATTICE_N_MAX);
    setae_discrete_free(&d);
    return SETAE_ERR_INVALID;
  }
  /* memory: per pillar the IDA vectors (y, y', tolerances, id, a work copy: 5 (m(1 + schapery) +
   * 1) doubles), the engine's work arrays (~12 doubles), the lattice (4 words), and the FFT grids
   * (~4.5 doubles on a (2 s^-1 box)^2 grid, about 16 per pillar): refused when over the machine's
   * physical memory, before anything is allocated */
  {
    double m = (double)setae_material_nterms(setae_scene_material(scene));
    double per = 8.0 * (5.0 * (m * (setae_scene_adhesion(scene) == SETAE_ADHESION_SCHAPERY ? 2 : 1) +
                               1) +
                        12 + 4 + 4.5 * 16);
    double need = est * per;
    long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
    double have = pages > 0 && psize > 0 ? (double)pages * (double)psize : INFINITY;
    if (need > have) {
      snprintf(msg, msglen,
               "the patch of radius %.6g would need about %.3g pillars and %.3g GB (this machine "
               "has %.3g GB): give a smaller [foundation] radius or a larger spacing",
               d->radius, est, need / 1e9, have / 1e9);
      setae_discrete_free(&d);
      return SETAE_ERR_INVALID;
    }
  }
  *out = d;
  return SETAE_OK;
}

void setae_discrete_free(setae_discrete **pd) {
  if (!pd || !*pd) return;
  setae_discrete *d = *pd;
  setae_scene_free(&d->scene);
  free(d->t_out);
  free(d->t_pil);
  if (d->have_pb) dproblem_free(&d->pb);
  dres_free(&d->res);
  free(d);
  *pd = NULL;
}

int setae_discrete_set_rtol(setae_discrete *d, double rtol) {
  if (!d || !(rtol >= 1e-14 && rtol <= 1e-2)) return SETAE_ERR_INVALID;
  d->rtol = rtol;
  return SETAE_OK;
}
int setae_discrete_set_method(setae_discrete *d, setae_discrete_method m) {
  if (!d || (m != SETAE_DISCRETE_AUTO && m != SETAE_DISCRETE_IDA && m != SETAE_DISCRETE_RECURRENCE &&
             m != SETAE_DISCRETE_REDUCED))
    return SETAE_ERR_INVALID;
  d->method = m;
  return SETAE_OK;
}
int setae_discrete_set_linalg(setae_discrete *d, setae_discrete_linalg l) {
  if (!d || (l != SETAE_DISCRETE_LINALG_AUTO && l != SETAE_DISCRETE_LINALG_DENSE &&
             l != SETAE_DISCRETE_LINALG_FFT))
    return SETAE_ERR_INVALID;
  d->linalg = l;
  return SETAE_OK;
}
int setae_discrete_set_steps_per_scale(setae_discrete *d, double k) {
  if (!d || !(k >= 1 && k <= 1e9)) return SETAE_ERR_INVALID;
  d->steps_per_scale = k;
  return SETAE_OK;
}
int setae_discrete_set_max_steps(setae_discrete *d, long max_steps) {
  if (!d || max_steps < 1) return SETAE_ERR_INVALID;
  d->max_steps = max_steps;
  return SETAE_OK;
}
int setae_discrete_set_event_rows(setae_discrete *d, int on) {
  if (!d) return SETAE_ERR_INVALID;
  d->event_rows = on != 0;
  return SETAE_OK;
}

static int copy_times(size_t n, const double t[], double **dst, size_t *dn) {
  for (size_t k = 0; k < n; k++)
    if (!isfinite(t[k]) || t[k] < 0 || (k && t[k] < t[k - 1])) return SETAE_ERR_INVALID;
  double *c = NULL;
  if (n) {
    c = setae_malloc(n * sizeof *c);
    if (!c) return SETAE_ERR_NOMEM;
    memcpy(c, t, n * sizeof *c);
  }
  free(*dst);
  *dst = c;
  *dn = n;
  return SETAE_OK;
}

int setae_discrete_set_output_times(setae_discrete *d, size_t n, const double t[]) {
  if (!d || (n && !t)) return SETAE_ERR_INVALID;
  int st = copy_times(n, t, &d->t_out, &d->n_out);
  if (st == SETAE_OK) d->explicit_out = 1;
  return st;
}
int setae_discrete_set_pillar_times(setae_discrete *d, size_t n, const double t[]) {
  if (!d || (n && !t)) return SETAE_ERR_INVALID;
  return copy_times(n, t, &d->t_pil, &d->n_pil);
}

/* The jump at 0+ of the merged terms, in closed form (problem.c, merge_fast): on the attached set
 * of 0+, until it first changes (t_c), every force of the full material is the reduced material's
 * times Psi(t)/Psi_red(t), to the rate part of the bound; free tips are unchanged (W = Phi * dP
 * is the material-free G on a fixed set). Returns 1 when what the jump leaves after t_c,
 * sum g_i |delta0(0+)| e^{-t_c/tau_i} / d_s over the merged terms, with the rate bound, exceeds
 * the budget: then the run must be made with every term. */
static int merge_correct(setae_discrete *d, double merge_tol) {
  dproblem *pb = &d->pb;
  dresults *r = &d->res;
  if (!pb->mat_red) return 0;
  const setae_material *full = setae_scene_material(d->scene), *red = pb->mat_red;
  /* the first change of the set: the first row with another count, or the first detachment */
  size_t kc = r->nrows;
  for (size_t k = 1; k < r->nrows; k++)
    if (r->rows[k].n_attached != r->rows[0].n_attached) {
      kc = k;
      break;
    }
  double t_c = kc < r->nrows ? r->rows[kc - 1].t : INFINITY; /* the last time known unchanged */
  if (r->nrows == 0) t_c = 0;
  if (!isnan(r->S.t_inc)) t_c = fmin(t_c, r->S.t_inc);
  size_t nf = setae_material_nterms(full), nr = setae_material_nterms(red);
  const double *g = setae_material_g(full), *tau = setae_material_tau(full);
  double left = 0;
  for (size_t i = nr; i < nf; i++)
    left += g[i] * pb->d_jump * (isfinite(t_c) ? exp(-t_c / tau[i]) : 0.0) / pb->d_s;
  if (!(pb->merge_bound + left <= merge_tol)) return 1;
  for (size_t k = 0; k < kc; k++) {
    double t = r->rows[k].t;
    r->rows[k].Q *= setae_material_relaxation(full, t) / setae_material_relaxation(red, t);
  }
  double t_end = kc < r->nrows ? r->rows[kc].t : INFINITY;
  for (size_t k = 0; k < r->nprow; k++)
    if (r->prow[k].t < t_end)
      r->prow[k].P *= setae_material_relaxation(full, r->prow[k].t) /
                      setae_material_relaxation(red, r->prow[k].t);
  setae_discrete_summary *S = &r->S;
  if (S->t_m < t_end) S->Q_m *= setae_material_relaxation(full, S->t_m) /
                                setae_material_relaxation(red, S->t_m);
  if (S->t_pulloff < t_end)
    S->Q_pulloff *= setae_material_relaxation(full, S->t_pulloff) /
                    setae_material_relaxation(red, S->t_pulloff);
  S->terms_merged = pb->n_merged;
  S->merge_bound = pb->merge_bound + left;
  return 0;
}

/* One pass on the patch of radius d->radius. */
static int run_once(setae_discrete *d, const double *t_out, size_t n_out) {
  if (d->have_pb) dproblem_free(&d->pb);
  d->have_pb = 0;
  dres_free(&d->res);
  setae_discrete_array da;
  setae_scene_discrete(d->scene, &da);
  double est = setae_lattice_count_estimate(da.array.lattice, da.array.spacing, d->radius);
  setae_discrete_method m = d->method;

  setae_discrete_linalg la = d->linalg;
  if (la == SETAE_DISCRETE_LINALG_AUTO)
    la = est > SETAE_DISCRETE_DENSE_CROSSOVER ? SETAE_DISCRETE_LINALG_FFT
                                              : SETAE_DISCRETE_LINALG_DENSE;
  double merge_tol = d->no_merge ? 0.0 : 0.1 * d->rtol;
  int st = dproblem_init(&d->pb, d->scene, d->radius, la, merge_tol, d->msg, sizeof d->msg);
  if (st != SETAE_OK) return st;
  d->have_pb = 1;
  if (d->pb.control == SETAE_CONTROL_DISPLACEMENT && isfinite(d->pb.f_min)) {
    /* does the punch reach any pillar? */
    size_t nk = setae_protocol_nknots(d->pb.prot);
    const double *v = setae_protocol_knot_values(d->pb.prot);
    double vmax = -INFINITY;
    for (size_t k = 0; k < nk; k++) vmax = fmax(vmax, v[k]);
    if (!(vmax >= d->pb.f_min)) {
      snprintf(d->msg, sizeof d->msg,
               "no pillar touches the punch: its largest approach delta0 = %.6g stays below the "
               "nearest pillar tip (f = %.6g under the punch)",
               vmax, d->pb.f_min);
      return SETAE_ERR_INVALID;
    }
  }
  if (!isfinite(d->pb.f_min)) {
    snprintf(d->msg, sizeof d->msg,
             "no pillar lies under the punch (no pillar of the %zu in the patch of radius %.6g "
             "is covered by the flat punch)",
             d->pb.n, d->radius);
    return SETAE_ERR_INVALID;
  }
  /* AUTO: the reduced engine under displacement control (faster than IDA on the benchmark
   * scene, validation/README issue 19); IDA under force control (the reduced engine has none) */
  if (m == SETAE_DISCRETE_AUTO)
    m = d->pb.control == SETAE_CONTROL_DISPLACEMENT ? SETAE_DISCRETE_REDUCED : SETAE_DISCRETE_IDA;
  dsum_reset(&d->res.S);
  st = m == SETAE_DISCRETE_IDA       ? dsolve_ida(d, t_out, n_out)
       : m == SETAE_DISCRETE_REDUCED ? dsolve_reduced(d, t_out, n_out)
                                     : dsolve_recurrence(d, t_out, n_out);
  d->res.S.method = m;
  d->res.S.linalg = la;
  d->res.S.radius = d->radius;
  d->res.S.radius_auto = d->radius_auto;
  d->res.S.n_pillars = d->pb.n;
  d->res.S.patch_limited = d->res.S.r_touch_max > d->radius - da.array.spacing;
  if (st == SETAE_OK && merge_correct(d, merge_tol)) { /* again, with every term */
    d->no_merge = 1;
    st = run_once(d, t_out, n_out);
    d->no_merge = 0;
  }
  return st;
}

/* The absolute clock (issue 18): IDA's time t carries a rounding of DBL_EPSILON t, so delta0(t)
 * on a piece of rate r is known only to DBL_EPSILON t |r|. Against the largest approach d_s that
 * must stay below 0.05 rtol, or the error test sees the noise (measured on a 61-pillar retraction
 * at t = 10: runs at 0.022 rtol, IDA_TOO_MUCH_WORK at 0.22 rtol). Refused before any step. */
static int clock_check(setae_discrete *d) {
  const setae_protocol *p = setae_scene_protocol(d->scene);
  if (setae_protocol_control(p) != SETAE_CONTROL_DISPLACEMENT) return SETAE_OK;
  size_t nk = setae_protocol_nknots(p);
  const double *tk = setae_protocol_knot_times(p), *vk = setae_protocol_knot_values(p);
  double ds = 0;
  for (size_t k = 0; k < nk; k++) ds = fmax(ds, fabs(vk[k]));
  if (!(ds > 0)) return SETAE_OK;
  for (size_t k = 0; k < nk; k++) {
    /* the piece after knot k ends at the next knot; the tail of step-hold-retract at the
     * retraction's own scale ds/V after t_hold */
    double r = fabs(setae_protocol_rate_on(p, k));
    if (!(r > 0)) continue;
    double t_hi = k + 1 < nk ? tk[k + 1] : tk[k] + ds / r;
    double noise = DBL_EPSILON * t_hi * r / ds;
    if (noise > 0.05 * d->rtol) {
      snprintf(d->msg, sizeof d->msg,
               "the protocol's rate %.3g at t = %.3g moves delta0 by %.3g of its largest value "
               "%.3g within one rounding of the time (DBL_EPSILON t), above 0.05 rtol = %.3g, "
               "which the absolute clock cannot resolve: slow the retraction ([protocol] V), "
               "shorten the times before it, or raise rtol",
               r, tk[k], noise, ds, 0.05 * d->rtol);
      return SETAE_ERR_UNSUPPORTED;
    }
  }
  return SETAE_OK;
}

int setae_discrete_run(setae_discrete *d) {
  if (!d) return SETAE_ERR_INVALID;
  setae_numerics_init();
  d->ran = 0;
  int cst = clock_check(d);
  if (cst != SETAE_OK) return cst;
  setae_discrete_array da;
  setae_scene_discrete(d->scene, &da);
  double s = da.array.spacing;
  /* the output times: explicit, or n equally spaced on [0, t_last] (t_last from a first pass
   * when the run has no known end) */
  size_t n = d->explicit_out ? d->n_out : setae_scene_output_n(d->scene);
  double *grid = NULL;
  int st = SETAE_OK;
  /* the run's own end when it is finite (the table's end or t_stop), else NaN: from a first
   * pass without output (the same for every patch) */
  double tf = setae_protocol_t_final(setae_scene_protocol(d->scene));
  double ts = setae_scene_t_stop(d->scene);
  double t_end_known = isfinite(tf) ? (isnan(ts) ? tf : fmin(tf, ts)) : ts;
  for (int attempt = 0; attempt < 4; attempt++) {
    if (!d->explicit_out && n) {
      double t_last = t_end_known;
      if (isnan(t_last)) {
        st = run_once(d, NULL, 0);
        if (st != SETAE_OK) break;
        t_last = d->res.S.t_last;
      }
      free(grid);
      grid = setae_malloc(n * sizeof *grid);
      if (!grid) {
        snprintf(d->msg, sizeof d->msg, "out of memory for %zu output times", n);
        st = SETAE_ERR_NOMEM;
        break;
      }
      for (size_t k = 0; k < n; k++) grid[k] = n > 1 ? t_last * (double)k / (double)(n - 1) : 0;
    }
    st = d->explicit_out ? run_once(d, d->t_out, d->n_out) : run_once(d, grid, grid ? n : 0);
    if (st != SETAE_OK) break;
    /* an automatic patch must cover the contact with its margin: else enlarge and run again */
    if (!d->radius_auto || d->res.S.r_touch_max <= d->radius - 2 * s) break;
    d->radius = 1.5 * d->res.S.r_touch_max + 2 * s;
    if (attempt == 3) {
      snprintf(d->msg, sizeof d->msg,
               "the automatic patch did not cover the contact after 4 attempts (radius %.6g)",
               d->radius);
      st = SETAE_ERR_SOLVER;
    }
  }
  free(grid);
  if (st == SETAE_OK) {
    if (d->res.S.n_contact_max == 0) {
      snprintf(d->msg, sizeof d->msg,
               "no pillar touches the punch: the punch never reaches a pillar tip (closest "
               "pillar at f = %.6g below the punch apex; the largest approach is %.6g)",
               d->pb.f_min, d->pb.d_s);
      return SETAE_ERR_INVALID;
    }
    d->ran = 1;
  }
  return st;
}

const char *setae_discrete_message(const setae_discrete *d) { return d ? d->msg : ""; }
const setae_discrete_summary *setae_discrete_get_summary(const setae_discrete *d) {
  return d && d->ran ? &d->res.S : NULL;
}
size_t setae_discrete_nrows(const setae_discrete *d) { return d && d->ran ? d->res.nrows : 0; }
const setae_discrete_row *setae_discrete_rows(const setae_discrete *d) {
  return d && d->ran ? d->res.rows : NULL;
}
size_t setae_discrete_npillar_rows(const setae_discrete *d) {
  return d && d->ran ? d->res.nprow : 0;
}
const setae_pillar_row *setae_discrete_pillar_rows(const setae_discrete *d) {
  return d && d->ran ? d->res.prow : NULL;
}
const setae_lattice_sites *setae_discrete_sites(const setae_discrete *d) {
  return d && d->have_pb ? d->pb.L : NULL;
}
