/* events.h: what the discrete engine's integrators (ida_engine.c, recurrence.c, reduced.c) share,
 * below them and below engine.c (events.c): the adhesion law's criteria of a pillar, the
 * avalanche rule of an event instant, the summary's bookkeeping, and the result rows. Pure
 * functions of the problem and of the values passed; none calls an integrator or engine.c. */
#ifndef SETAE_DISCRETE_EVENTS_H
#define SETAE_DISCRETE_EVENTS_H

#include <stddef.h>

#include "discrete/engine_impl.h"

/* ---- the adhesion law of one pillar ----------------------------------------------------------- */

/* The detachment function of attached pillar j under the problem's law: negative while it holds,
 * crossing to positive at its detachment. P is its force [force], delta its approach delta0
 * [length] (the punch surface over it at delta - f_j); under law schapery v[i * stride] is its
 * memory v_ij, i < pb->m (term-major; v unused, may be NULL, under the other laws), and the
 * value is (rho min(P, 0)^2 + sum_i h_i v_ij - P_c^2)/P_c^2. P_c and dl_max are pillar j's own
 * (dproblem_crit: the law's scale times its strength sample, issue 20). tolP [force] shifts law none's
 * function by a switch tolerance, -(P + tolP)/P_s (0: none); the other laws ignore it. */
double dlaw_detach(const dproblem *pb, size_t j, double P, double delta, const double *v,
                   size_t stride, double tolP);

/* The tolerances of a past-criterion test: a force P [force] (laws none, pc), a tip position
 * w [length] (slp), and a value of the detachment function g (schapery). */
typedef struct {
  double P, w, g;
} dlaw_tol;

/* 1 when attached pillar j is past its law's criterion by more than the tolerances (the
 * avalanche's test after a consistent solve): none P < -tol.P; slp delta - f_j < -dl_max -
 * tol.w; pc P < -P_c - tol.P; schapery dlaw_detach > tol.g. initial: the contact at 0+, made
 * without adhesion (the Signorini problem of the step: a pillar only bonds once it has touched),
 * so law none's test whatever the law. */
int dlaw_past(const dproblem *pb, size_t j, double P, double delta, const double *v,
              size_t stride, const dlaw_tol *tol, int initial);

/* ---- the avalanche rule of an event instant --------------------------------------------------- */

/* Murty's safeguard of one avalanche round: viol > 0 pillars are past their criterion, the last
 * of them at index last. Returns the only pillar to switch in this round when their number has
 * failed to fall three rounds in a row (finite for a positive definite C, as in the dense
 * contact solver), else (size_t)-1: switch them all. */
size_t dav_murty(size_t viol, size_t last, size_t *best, size_t *fails);
/* The net touches and detachments of an instant, from the attached sets before and after. */
void dav_net(size_t n, const unsigned char *before, const unsigned char *after, size_t *ntouch,
             size_t *ndet);

/* ---- the summary ------------------------------------------------------------------------------ */

/* Q-minimum bookkeeping and the summary's event fields: every field unknown (NaN) or 0. */
void dsum_reset(setae_discrete_summary *S);
/* The summary's bookkeeping of one event instant: ns pillars attached after it (*ns_prev before),
 * ntouch / ndet net touches and detachments, delta0 and Q after it (Q_inc is the force once the
 * first detachment has happened). */
void dsum_event(setae_discrete_summary *S, double t, size_t ns, size_t *ns_prev, size_t ntouch,
                size_t ndet, double delta, double Q);
/* r_touch_max over the pillars attached after an event (not the ones an avalanche round tried
 * and dropped: under force control a first round can attach the whole reach of a huge delta0). */
void dsum_reach(setae_discrete_summary *S, const dproblem *pb, const unsigned char *att);
/* A candidate for the pull-off (t >= t_unload only). */
void dsum_q_candidate(setae_discrete_summary *S, const dproblem *pb, double t, double Q,
                      double delta);

/* ---- the result rows -------------------------------------------------------------------------- */

int dres_row(dresults *r, double t, double delta, double a, double Q, size_t natt, int is_event);
/* An event row, unless it repeats the last row (same t, Q and attached count): it adds nothing. */
int dres_event_row(dresults *r, double t, double delta, double a, double Q, size_t natt);
/* The row values of the forces P on the attached set att: Q = sum_j P_j, a = the largest r_j of
 * an attached pillar (0 when none), natt = the attached count. The one rule of every
 * integrator's rows. */
void dres_row_stats(const dproblem *pb, const double *P, const unsigned char *att, double *Q,
                    double *a, size_t *natt);
/* One pillar row per pillar at time t: force P, tip w, state (setae_pillar_state). */
int dres_pillars(dresults *r, const dproblem *pb, double t, const double *P, const double *w,
                 const unsigned char *state);
/* The detachment events (setae_discrete_avalanches): dres_av_alloc makes the scratch of n
 * pillars (engine.c, before a pass); every integrator's resolve of an instant calls
 * dres_av_begin first, with the forces P and the attached set att before the instant, and
 * dres_avalanche last, with delta0, the force Q and the attached set att after it: a row when
 * pillars left (net of re-attachment), with their ring r_min..r_max and clusters. The first
 * dres_avalanche after dres_av_alloc is the contact at 0+ (every integrator's first resolve)
 * and records nothing, as the summary forgets that instant's counts. */
int dres_av_alloc(dresults *r, size_t n);
void dres_av_begin(dresults *r, const dproblem *pb, const double *P, const unsigned char *att);
int dres_avalanche(dresults *r, const dproblem *pb, double t, double delta, double Q,
                   const unsigned char *att);
void dres_free(dresults *r);

#endif
