/* summary_fit.c: scene parameters fitted to a summary curve (issue 20, part 3): each data row
 * is one experiment, the scene run with the key X at the row's x (a sweep of the scene), its
 * summary key Y compared with the row's y (setae/fit.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fit/fit_impl.h"
#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/scene.h"
#include "setae/sweep.h"
#include "sweep/sweep_impl.h"
#include "util/fault.h"
#include "util/numerics.h"

/* the sweep module's list SPEC holds fewer than 512 characters: longer data run in chunks */
#define SPEC_MAX 480

typedef struct {
  const setae_fit_summary_problem *pb;
  size_t p;
  const char *const *keys;
  double rtol;
  unsigned threads;
  size_t rows; /* the rows run (all, or 1 for the check of the summary key) */
} summary_ctx;

/* the keys of row i's summary, comma-separated, into out (cut off with "..." when too long) */
static void summary_keys(const setae_sweep *sw, size_t i, char *out, size_t outlen) {
  out[0] = 0;
  if (!sw->rows || !sw->rows[i] || sw->rows[i]->schema == SIZE_MAX) return;
  const sweep_schema *sc = &sw->schemas[sw->rows[i]->schema];
  const char *k = sc->keys;
  size_t len = 0, j0 = 0;
  /* the results first: from t_m on (the keys before it echo the scene's inputs) */
  for (size_t j = 0; j < sc->nkeys; j++, k += strlen(k) + 1)
    if (!strcmp(k, "t_m")) {
      j0 = j;
      break;
    }
  if (j0 == 0) k = sc->keys;
  for (size_t j = j0; j < sc->nkeys; j++, k += strlen(k) + 1) {
    size_t kl = strlen(k);
    if (len + kl + 6 >= outlen) {
      snprintf(out + len, outlen - len, "%s...", len ? ", " : "");
      return;
    }
    len += (size_t)snprintf(out + len, outlen - len, "%s%s", len ? ", " : "", k);
  }
}

/* one sweep of the scene s over the rows [r0, r1): their y into out[] */
static int run_chunk(summary_ctx *cx, const setae_scene *s, size_t r0, size_t r1, double out[],
                     char *msg, size_t msglen) {
  const setae_fit_summary_problem *pb = cx->pb;
  char spec[SPEC_MAX + 160], m[1024] = "";
  int len = snprintf(spec, sizeof spec, "%s=", pb->x_key);
  for (size_t i = r0; i < r1 && len > 0 && (size_t)len < sizeof spec; i++) {
    char b[40];
    setae_sweep_format_number(b, sizeof b, pb->data->x[i]);
    len += snprintf(spec + len, sizeof spec - (size_t)len, "%s%s", i > r0 ? "," : "", b);
  }
  setae_sweep *sw = NULL;
  int st = setae_sweep_create(s, &sw);
  if (st != SETAE_OK) snprintf(m, sizeof m, "%s", setae_strerror(st));
  if (st == SETAE_OK) st = setae_sweep_add_vary(sw, spec, m, sizeof m);
  if (st == SETAE_OK) st = setae_sweep_set_threads(sw, cx->threads ? cx->threads : 1);
  if (st == SETAE_OK) st = setae_sweep_prepare(sw, 0, m, sizeof m);
  if (st == SETAE_OK) st = setae_sweep_run(sw, m, sizeof m);
  if (st != SETAE_OK) snprintf(msg, msglen, "sweep: %.180s", m);
  for (size_t i = r0; i < r1 && st == SETAE_OK; i++) {
    const size_t k = i - r0;
    const char *status = setae_sweep_status(sw, k);
    if (!status || strcmp(status, "ok")) {
      snprintf(msg, msglen, "row %zu (%s = %.6g): %s: %.120s", i + 1, pb->x_key, pb->data->x[i],
               status ? status : "no row", status ? setae_sweep_message(sw, k) : "");
      st = SETAE_ERR_SOLVER;
      break;
    }
    const char *cell = setae_sweep_cell(sw, k, pb->y_key);
    if (!cell) {
      char keys[200];
      summary_keys(sw, k, keys, sizeof keys);
      snprintf(msg, msglen, "--y %s: not a key of the summary (its result keys: %s)",
               pb->y_key, keys);
      st = SETAE_ERR_INVALID;
      break;
    }
    char *end;
    out[i] = strtod(cell, &end);
    if (*end || !isfinite(out[i])) {
      snprintf(msg, msglen, "row %zu (%s = %.6g): the summary's %s is %.40s (not a finite number "
                            "for this run)",
               i + 1, pb->x_key, pb->data->x[i], pb->y_key, cell);
      st = SETAE_ERR_SOLVER;
    }
  }
  setae_sweep_free(&sw);
  return st;
}

static int summary_eval(void *ctxp, const double v[], double out[], char *msg, size_t msglen) {
  summary_ctx *cx = ctxp;
  int st;
  setae_scene *s = setae_fit_scene_at(cx->pb->scene, cx->p, cx->keys, v, &st, msg, msglen);
  if (st == SETAE_OK && (st = setae_scene_set_rtol(s, cx->rtol)) != SETAE_OK)
    snprintf(msg, msglen, "rtol %g refused", cx->rtol);
  if (st == SETAE_OK && (st = setae_scene_check(s, msg, msglen)) != SETAE_OK) {
    char m[200];
    snprintf(m, sizeof m, "%s", msg);
    snprintf(msg, msglen, "scene: %.180s", m);
  }
  /* the rows in chunks whose list SPEC fits the sweep module's */
  for (size_t r0 = 0; r0 < cx->rows && st == SETAE_OK;) {
    size_t r1 = r0, len = strlen(cx->pb->x_key) + 1;
    while (r1 < cx->rows) {
      char b[40];
      setae_sweep_format_number(b, sizeof b, cx->pb->data->x[r1]);
      if (r1 > r0 && len + strlen(b) + 1 > SPEC_MAX) break;
      len += strlen(b) + 1;
      r1++;
    }
    st = run_chunk(cx, s, r0, r1, out, msg, msglen);
    r0 = r1;
  }
  setae_scene_free(&s);
  return st;
}

int setae_fit_summary_model(const setae_fit_summary_problem *pb, size_t nvary,
                            const char *const keys[], const double values[],
                            const setae_scene_fit_options *opt, double ym[], char *err,
                            size_t errlen) {
  if (!err) errlen = 0;
  if (!pb || !pb->scene || !pb->x_key || !pb->y_key || !pb->data || !pb->data->n || !ym ||
      (nvary && (!keys || !values))) {
    snprintf(err, errlen, "invalid arguments");
    return SETAE_ERR_INVALID;
  }
  setae_numerics_init();
  summary_ctx cx = {pb, nvary, keys, opt && opt->rtol > 0 ? opt->rtol : 1e-10,
                    opt ? opt->threads : 1, pb->data->n};
  char msg[1024] = "";
  int st = summary_eval(&cx, values, ym, msg, sizeof msg);
  if (st != SETAE_OK) snprintf(err, errlen, "%s", msg);
  return st;
}

int setae_fit_summary(const setae_fit_summary_problem *pb, size_t nvary,
                      const char *const keys[], const double start[],
                      const setae_scene_fit_options *opt, setae_scene_fit_result *r) {
  if (!r) return SETAE_ERR_INVALID;
  memset(r, 0, sizeof *r);
  setae_numerics_init();
  setae_scene_fit_options o = {0};
  if (opt) o = *opt;
  if (!pb || !pb->scene || !pb->x_key || !pb->y_key || !pb->data || !pb->data->x ||
      !pb->data->Q || !keys || !start || nvary == 0 || nvary > SETAE_SCENE_FIT_MAX) {
    snprintf(r->message, sizeof r->message, "invalid arguments (1 to %d keys)",
             SETAE_SCENE_FIT_MAX);
    return SETAE_ERR_INVALID;
  }
  const setae_curve *c = pb->data;
  setae_fit_weights wk = o.weights;
  if ((unsigned)wk > SETAE_FIT_WEIGHTS_RELATIVE) {
    snprintf(r->message, sizeof r->message, "unknown weights %d", (int)wk);
    return SETAE_ERR_INVALID;
  }
  if (wk == SETAE_FIT_WEIGHTS_SIGMA && !c->sigma) {
    snprintf(r->message, sizeof r->message, "sigma weights need a 'sigma' column in the data");
    return SETAE_ERR_INVALID;
  }
  if (wk == SETAE_FIT_WEIGHTS_AUTO) wk = c->sigma ? SETAE_FIT_WEIGHTS_SIGMA : SETAE_FIT_WEIGHTS_SCALE;
  char err[1024];
  double v;
  if (setae_scene_get_param(pb->scene, pb->x_key, &v, err, sizeof err) != SETAE_OK) {
    snprintf(r->message, sizeof r->message, "--x %.280s", err);
    return SETAE_ERR_INVALID;
  }
  double scale = 0;
  for (size_t k = 0; k < c->n; k++) {
    if (!isfinite(c->x[k]) || !isfinite(c->Q[k]) ||
        (c->sigma && !(c->sigma[k] > 0 && isfinite(c->sigma[k])))) {
      snprintf(r->message, sizeof r->message,
               "data row %zu: %s and %s must be finite, sigma > 0", k + 1, pb->x_key, pb->y_key);
      return SETAE_ERR_INVALID;
    }
    scale = fmax(scale, fabs(c->Q[k]));
  }
  if (!(scale > 0)) {
    snprintf(r->message, sizeof r->message, "the data's %s is zero on every row", pb->y_key);
    return SETAE_ERR_INVALID;
  }
  if (c->n <= nvary) {
    snprintf(r->message, sizeof r->message, "%zu rows for %zu parameters: need more", c->n,
             nvary);
    return SETAE_ERR_INVALID;
  }
  for (size_t j = 0; j < nvary; j++) {
    if (!strcmp(keys[j], pb->x_key)) {
      snprintf(r->message, sizeof r->message, "%s: is --x (set by each row), it cannot be varied",
               keys[j]);
      return SETAE_ERR_INVALID;
    }
    for (size_t i = 0; i < j; i++)
      if (!strcmp(keys[i], keys[j])) {
        snprintf(r->message, sizeof r->message, "%s: varied twice", keys[j]);
        return SETAE_ERR_INVALID;
      }
    if (setae_scene_get_param(pb->scene, keys[j], &v, err, sizeof err) != SETAE_OK) {
      snprintf(r->message, sizeof r->message, "%.300s", err);
      return SETAE_ERR_INVALID;
    }
    if (!(start[j] > 0) || !isfinite(start[j])) {
      snprintf(r->message, sizeof r->message, "%s: start must be > 0 and finite", keys[j]);
      return SETAE_ERR_INVALID;
    }
  }
  int st;
  setae_scene *s0 = setae_fit_scene_at(pb->scene, nvary, keys, start, &st, err, sizeof err);
  if (st != SETAE_OK) {
    snprintf(r->message, sizeof r->message, "start: %.290s", err);
    return st;
  }
  /* every row's x is a value the scene takes (a row the setter refuses is bad input) */
  for (size_t k = 0; k < c->n && st == SETAE_OK; k++) {
    setae_scene *sk = setae_scene_clone(s0);
    st = sk ? setae_scene_set_param(sk, pb->x_key, c->x[k], err, sizeof err) : SETAE_ERR_NOMEM;
    if (st == SETAE_OK && setae_scene_foundation(sk) == SETAE_FOUNDATION_DISCRETE) {
      double sec = 0;
      st = setae_fit_discrete_seconds(sk, &sec, err, sizeof err);
      r->est_run_seconds = fmax(r->est_run_seconds, sec);
      r->est_fit_seconds += sec;
    }
    if (st != SETAE_OK)
      snprintf(r->message, sizeof r->message, "data row %zu (%s = %.6g): %.240s", k + 1,
               pb->x_key, c->x[k], sk ? err : "out of memory");
    setae_scene_free(&sk);
  }
  if (st == SETAE_OK && setae_scene_foundation(s0) == SETAE_FOUNDATION_DISCRETE)
    st = setae_fit_check_cost(r->est_run_seconds, r->est_fit_seconds, nvary, o.force, r);
  if (st == SETAE_OK) r->random_strengths = setae_fit_random_strengths(s0, &r->seed);
  setae_scene_free(&s0);
  if (st != SETAE_OK) return st;
  const double est_run = r->est_run_seconds, est_fit = r->est_fit_seconds;
  const int crn = r->random_strengths;
  const double seed = r->seed;
  /* the summary key, on one run at the start (first row): an unknown key is bad input */
  summary_ctx cx = {pb, nvary, keys, o.rtol > 0 ? o.rtol : 1e-10, o.threads, 1};
  double *w = setae_malloc(c->n * sizeof *w), *y0 = setae_malloc(c->n * sizeof *y0);
  if (!w || !y0) {
    free(w);
    free(y0);
    snprintf(r->message, sizeof r->message, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  st = summary_eval(&cx, start, y0, err, sizeof err);
  if (st == SETAE_ERR_INVALID) {
    snprintf(r->message, sizeof r->message, "%.316s", err);
  } else {
    /* a failed run at the start is the core's to report (the run at the start failed) */
    cx.rows = c->n;
    setae_fit_curve_weights(c, wk, o.rel_floor, w);
    const size_t off[2] = {0, c->n};
    st = setae_fit_core(c->n, c->Q, w, 1, off, nvary, keys, start, &o, wk, summary_eval, &cx, r);
    r->est_run_seconds = est_run;
    r->est_fit_seconds = est_fit; /* setae_fit_check_cost's: (p + 1) x 10 evaluations */
    r->random_strengths = crn;
    r->seed = seed;
    if (r->sign_flipped) setae_fit_sign_note(r, 1, pb->y_key); /* the data by their name */
  }
  free(w);
  free(y0);
  return st;
}
