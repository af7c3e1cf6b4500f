/* fit_impl.h: the least-squares core shared by the curve fits (scene_fit.c) and the summary-curve
 * fits (summary_fit.c); private to src/lib/fit. */
#ifndef SETAE_FIT_IMPL_H
#define SETAE_FIT_IMPL_H

#include <stddef.h>

#include "setae/fit.h"

struct setae_scene;

/* The model at the parameter values v[] (not logs): SETAE_OK and out[0..n-1], or a status and
 * one line in msg (a failed run: the trial step is rejected). */
typedef int (*setae_fit_eval_fn)(void *ctx, const double v[], double out[], char *msg,
                                 size_t msglen);

/* Nonlinear least squares on (out_k - y_k)/w_k over nsets groups of residuals (group i:
 * off[i] .. off[i+1]-1, off[nsets] = n), the statistics of setae_fit_scenes. The caller has
 * checked its input. */
int setae_fit_core(size_t n, const double y[], const double w[], size_t nsets,
                   const size_t off[], size_t nvary, const char *const keys[],
                   const double start[], const setae_scene_fit_options *o, setae_fit_weights wk,
                   setae_fit_eval_fn eval, void *ctx, setae_scene_fit_result *r);

/* The scene base with keys[0..p-1] set to v[] (a clone; NULL, *st and msg on failure). */
struct setae_scene *setae_fit_scene_at(const struct setae_scene *base, size_t p,
                                       const char *const keys[], const double v[], int *st,
                                       char *msg, size_t msglen);

/* The random pillar strengths of a discrete scene: 1 and the seed (*seed) when the scene draws
 * them (a strength law with a seed: adhesion.seed), else 0. */
int setae_fit_random_strengths(const struct setae_scene *s, double *seed);

/* The estimated cost of one discrete run of s: its seconds (SETAE_DISCRETE_WORK_WARN pillar
 * steps taken as 60 s); SETAE_OK, or a status and msg (the engine refused the scene). */
int setae_fit_discrete_seconds(const struct setae_scene *s, double *seconds, char *msg,
                               size_t msglen);

/* The refusal of a fit whose one discrete run is estimated above a minute (without force):
 * SETAE_ERR_INVALID and the message in r, or SETAE_OK. runs_per_eval: the runs of one
 * evaluation; run_s: the longest of them [s]. */
int setae_fit_check_cost(double run_s, double total_run_s, size_t nvary, int force,
                         setae_scene_fit_result *r);

/* issue 21: the sign check: the cosine of each set's data y with the model at the start; the
 * most negative below SETAE_FIT_FLIP_COSINE names the set (r->sign_flipped, sign_cosine) and
 * writes r->sign_message (setae_fit_sign_note, the data named "Q"), unless the fit converged
 * with no misfit and its model at the solution (fit_model, NaN when none) has a cosine of at
 * least 0.9 with the set's data. */
void setae_fit_sign_check(setae_scene_fit_result *r, size_t nsets, const size_t off[],
                          const double y[], const double start_model[],
                          const double fit_model[]);
/* r->sign_message for the data named yname (set r->sign_flipped and sign_cosine first) */
void setae_fit_sign_note(setae_scene_fit_result *r, size_t nsets, const char *yname);

#endif
