/* output_avalanche.c: the discrete engine's detachment events as CSV (setae/io.h, issue 20):
 * one row per event instant, t,delta,Q_before,Q_after,size,r_min,r_max,clusters. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"

/* "avalanche row K: NAME = VALUE is not finite": delta may be NaN (force control, no pillar
 * attached after the event), nothing else */
static int av_finite(size_t k, const setae_discrete_avalanche *r, char *err, size_t errlen) {
  const char *bad = NULL;
  double v = 0;
  if (!isfinite(r->t)) bad = "t", v = r->t;
  else if (isinf(r->delta)) bad = "delta", v = r->delta;
  else if (!isfinite(r->Q_before)) bad = "Q_before", v = r->Q_before;
  else if (!isfinite(r->Q_after)) bad = "Q_after", v = r->Q_after;
  else if (!isfinite(r->r_min)) bad = "r_min", v = r->r_min;
  else if (!isfinite(r->r_max)) bad = "r_max", v = r->r_max;
  if (!bad) return SETAE_OK;
  if (err) snprintf(err, errlen, "avalanche row %zu: %s = %g is not finite", k + 1, bad, v);
  return SETAE_ERR_INVALID;
}

typedef struct {
  size_t n;
  const setae_discrete_avalanche *rows;
} av_table;

static int write_av(FILE *f, const void *ctx, char *err, size_t errlen) {
  const av_table *tb = ctx;
  const setae_discrete_avalanche *r = tb->rows;
  for (size_t k = 0; k < tb->n; k++) /* all checked before a byte is written */
    if (av_finite(k, &r[k], err, errlen)) return SETAE_ERR_INVALID;
  if (fputs("t,delta,Q_before,Q_after,size,r_min,r_max,clusters\n", f) == EOF) return SETAE_ERR_IO;
  for (size_t k = 0; k < tb->n; k++)
    if (fprintf(f, "%.17g,%.17g,%.17g,%.17g,%zu,%.17g,%.17g,%zu\n", r[k].t, r[k].delta,
                r[k].Q_before, r[k].Q_after, r[k].size, r[k].r_min, r[k].r_max,
                r[k].clusters) < 0)
      return SETAE_ERR_IO;
  return SETAE_OK;
}

int setae_output_add_avalanche_rows(setae_output *o, const char *path, size_t n,
                                    const setae_discrete_avalanche rows[], char *err,
                                    size_t errlen) {
  if (n && !rows) return SETAE_ERR_INVALID;
  av_table tb = {n, rows};
  return setae_output_add(o, path, write_av, &tb, err, errlen);
}

int setae_output_add_avalanche_csv(setae_output *o, const char *path, const setae_discrete *d,
                                   char *err, size_t errlen) {
  if (!(d && setae_discrete_get_summary(d))) {
    if (err) {
      setae_escape(err, errlen, path ? path : "");
      size_t k = strlen(err);
      snprintf(err + k, errlen - k, ": no results to write");
    }
    return SETAE_ERR_STATE;
  }
  size_t n = 0;
  const setae_discrete_avalanche *r = setae_discrete_avalanches(d, &n);
  return setae_output_add_avalanche_rows(o, path, n, r, err, errlen);
}
