/* events.c: what the discrete engine's integrators share (events.h): the adhesion law's criteria
 * of a pillar, the avalanche rule of an event instant, the summary's bookkeeping and the result
 * rows. It calls nothing above it (no integrator, not engine.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "discrete/events.h"
#include "setae/error.h"
#include "util/grow.h"

/* ---- the adhesion law of one pillar ----------------------------------------------------------- */

double dlaw_detach(const dproblem *pb, size_t j, double P, double delta, const double *v,
                   size_t stride, double tolP) {
  switch (pb->law) {
  case SETAE_ADHESION_NONE: return -(P + tolP) / pb->P_s;
  case SETAE_ADHESION_SLP: return -(delta - pb->f[j] + dproblem_crit(pb, j)) / pb->d_s;
  case SETAE_ADHESION_PC: return -(P + dproblem_crit(pb, j)) / pb->P_s;
  case SETAE_ADHESION_SCHAPERY: {
    /* summed in this order (rho P-^2 first, then term by term): every integrator's rounding */
    double pm = P < 0 ? P : 0, s = pb->rho * pm * pm, pc = dproblem_crit(pb, j);
    for (size_t i = 0; i < pb->m; i++) s += pb->h[i] * v[i * stride];
    return (s - pc * pc) / (pc * pc);
  }
  }
  return -1;
}

int dlaw_past(const dproblem *pb, size_t j, double P, double delta, const double *v,
              size_t stride, const dlaw_tol *tol, int initial) {
  if (initial) return P < -tol->P;
  switch (pb->law) {
  case SETAE_ADHESION_NONE: return P < -tol->P;
  case SETAE_ADHESION_SLP: return delta - pb->f[j] < -dproblem_crit(pb, j) - tol->w;
  case SETAE_ADHESION_PC: return P < -dproblem_crit(pb, j) - tol->P;
  case SETAE_ADHESION_SCHAPERY: return dlaw_detach(pb, j, P, delta, v, stride, 0) > tol->g;
  }
  return 0;
}

/* ---- the avalanche rule of an event instant --------------------------------------------------- */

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

/* ---- the summary ------------------------------------------------------------------------------ */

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
  S->t_cap = NAN;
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

void dsum_reach(setae_discrete_summary *S, const dproblem *pb, const unsigned char *att) {
  for (size_t j = 0; j < pb->n; j++)
    if (att[j] && pb->r[j] > S->r_touch_max) S->r_touch_max = pb->r[j];
}

/* ---- the result rows -------------------------------------------------------------------------- */

const char *setae_pillar_state_name(setae_pillar_state s) {
  switch (s) {
  case SETAE_PILLAR_FREE: return "free";
  case SETAE_PILLAR_ATTACHED: return "attached";
  case SETAE_PILLAR_DETACHED: return "detached";
  }
  return "unknown";
}

int dres_row(dresults *r, double t, double delta, double a, double Q, size_t natt, int is_event) {
  setae_discrete_row *nr = setae_grow(r->rows, &r->caprows, r->nrows, sizeof *r->rows);
  if (!nr) return SETAE_ERR_NOMEM;
  r->rows = nr;
  r->rows[r->nrows++] = (setae_discrete_row){t, delta, a, Q, natt, is_event};
  return SETAE_OK;
}

int dres_event_row(dresults *r, double t, double delta, double a, double Q, size_t natt) {
  if (r->nrows) {
    const setae_discrete_row *l = &r->rows[r->nrows - 1];
    if (l->t == t && l->Q == Q && l->n_attached == natt) return SETAE_OK;
  }
  return dres_row(r, t, delta, a, Q, natt, 1);
}

void dres_row_stats(const dproblem *pb, const double *P, const unsigned char *att, double *Q,
                    double *a, size_t *natt) {
  double q = 0, amax = 0;
  size_t na = 0;
  for (size_t j = 0; j < pb->n; j++) {
    q += P[j];
    if (att[j]) {
      na++;
      if (pb->r[j] > amax) amax = pb->r[j];
    }
  }
  *Q = q;
  *a = amax;
  *natt = na;
}

int dres_pillars(dresults *r, const dproblem *pb, double t, const double *P, const double *w,
                 const unsigned char *state) {
  for (size_t j = 0; j < pb->n; j++) {
    setae_pillar_row *nr = setae_grow(r->prow, &r->capprow, r->nprow, sizeof *r->prow);
    if (!nr) return SETAE_ERR_NOMEM;
    r->prow = nr;
    r->prow[r->nprow++] =
        (setae_pillar_row){t, pb->x[j], pb->y[j], P[j], w[j], (setae_pillar_state)state[j],
                           pb->law == SETAE_ADHESION_NONE ? NAN : dproblem_crit(pb, j)};
  }
  return SETAE_OK;
}

void dres_free(dresults *r) {
  free(r->rows);
  free(r->prow);
  memset(r, 0, sizeof *r);
}
