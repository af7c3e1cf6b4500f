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

/* ---- the detachment events (issue 20) ---------------------------------------------------------- */

int dres_av_alloc(dresults *r, size_t n) {
  free(r->av_before);
  free(r->av_idx);
  free(r->av_par);
  r->av_before = setae_malloc(n ? n : 1);
  r->av_idx = setae_malloc((n ? n : 1) * sizeof *r->av_idx);
  r->av_par = setae_malloc((n ? n : 1) * sizeof *r->av_par);
  r->av_calls = 0;
  r->nav = 0;
  return r->av_before && r->av_idx && r->av_par ? SETAE_OK : SETAE_ERR_NOMEM;
}

void dres_av_begin(dresults *r, const dproblem *pb, const double *P, const unsigned char *att) {
  double q = 0;
  for (size_t j = 0; j < pb->n; j++) q += P[j];
  r->av_Qb = q;
  if (r->av_before) memcpy(r->av_before, att, pb->n);
}

/* the lost pillars' index pairs, sorted by (j, i) for the neighbour search */
typedef struct {
  long j, i;
} av_key;

static int av_key_cmp(const void *a, const void *b) {
  const av_key *p = a, *q = b;
  if (p->j != q->j) return p->j < q->j ? -1 : 1;
  return p->i < q->i ? -1 : p->i > q->i;
}

static size_t av_root(size_t *par, size_t a) {
  while (par[a] != a) a = par[a] = par[par[a]];
  return a;
}

/* Connected groups of the m sites key[] (sorted) under nearest-neighbour links: the square
 * lattice's (1, 0), (0, 1); the hexagonal one's also (-1, 1) (x = (i + j/2) s). */
static size_t av_clusters(const av_key *key, size_t m, size_t *par, int hex) {
  static const long off[3][2] = {{1, 0}, {0, 1}, {-1, 1}}; /* (di, dj) */
  size_t noff = hex ? 3 : 2, groups = m;
  for (size_t a = 0; a < m; a++) par[a] = a;
  for (size_t a = 0; a < m; a++)
    for (size_t k = 0; k < noff; k++) {
      av_key want = {key[a].j + off[k][1], key[a].i + off[k][0]};
      const av_key *hit = bsearch(&want, key, m, sizeof *key, av_key_cmp);
      if (!hit) continue;
      size_t ra = av_root(par, a), rb = av_root(par, (size_t)(hit - key));
      if (ra != rb) {
        par[ra] = rb;
        groups--;
      }
    }
  return groups;
}

int dres_avalanche(dresults *r, const dproblem *pb, double t, double delta, double Q,
                   const unsigned char *att) {
  if (!r->av_before) return SETAE_OK; /* no scratch: dres_av_alloc was not called */
  /* the first instant of a run is the contact at 0+, made without adhesion (a pillar of the
   * first guess that is in tension there never bonded): the integrators' summary forgets its
   * counts, and so do these rows */
  if (r->av_calls++ == 0) return SETAE_OK;
  size_t m = 0, natt = 0;
  double rmin = INFINITY, rmax = 0;
  for (size_t j = 0; j < pb->n; j++) {
    natt += att[j] != 0;
    if (r->av_before[j] && !att[j]) {
      r->av_idx[m++] = j;
      if (pb->r[j] < rmin) rmin = pb->r[j];
      if (pb->r[j] > rmax) rmax = pb->r[j];
    }
  }
  if (m == 0) return SETAE_OK;
  av_key *key = setae_malloc(m * sizeof *key);
  if (!key) return SETAE_ERR_NOMEM;
  const long *li = setae_lattice_i(pb->L), *lj = setae_lattice_j(pb->L);
  for (size_t k = 0; k < m; k++) key[k] = (av_key){lj[r->av_idx[k]], li[r->av_idx[k]]};
  qsort(key, m, sizeof *key, av_key_cmp);
  size_t groups =
      av_clusters(key, m, r->av_par, setae_lattice_type(pb->L) == SETAE_LATTICE_HEXAGONAL);
  free(key);
  /* delta0 as in the rows: undefined under force control once no pillar is attached (unless
   * the hold of a step-hold-retract run prescribes it) */
  if (pb->control == SETAE_CONTROL_FORCE && natt == 0 && !(pb->shr && t >= pb->t_hold))
    delta = NAN;
  setae_discrete_avalanche *na = setae_grow(r->av, &r->capav, r->nav, sizeof *r->av);
  if (!na) return SETAE_ERR_NOMEM;
  r->av = na;
  r->av[r->nav++] = (setae_discrete_avalanche){t, delta, r->av_Qb, Q, m, rmin, rmax, groups};
  return SETAE_OK;
}

void dres_free(dresults *r) {
  free(r->rows);
  free(r->prow);
  free(r->av);
  free(r->av_before);
  free(r->av_idx);
  free(r->av_par);
  memset(r, 0, sizeof *r);
}
