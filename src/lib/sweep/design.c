/* design.c: a sweep's keys, their SPECs, and its design (grid or Latin hypercube). */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene_impl.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "sweep/sweep_impl.h"
#include "util/numerics.h"

static int fail(char *err, size_t errlen, const char *fmt, const char *a, const char *b) {
  if (err && errlen) snprintf(err, errlen, fmt, a ? a : "", b ? b : "");
  return SETAE_ERR_INVALID;
}

/* The count n of a range: an integer >= 1 written as a number (setae_parse_number), at most 1e15.
 */
static int parse_count(const char *t, size_t *n) {
  double v;
  if (setae_parse_number(t, &v) != SETAE_NUMBER_OK || !(v >= 1) || v > 1e15 || v != floor(v))
    return -1;
  *n = (size_t)v;
  return 0;
}

void setae_sweep_spec_clear(setae_sweep_spec *s) {
  if (!s) return;
  free(s->values);
  s->values = NULL;
  s->n = 0;
}

double setae_sweep_spec_value(const setae_sweep_spec *o, size_t k) {
  if (!o || k >= o->n) return NAN;
  if (o->kind == SETAE_SWEEP_LIST) return o->values[k];
  if (k == 0) return o->a;
  if (k == o->n - 1) return o->b;
  double t = (double)k / (double)(o->n - 1);
  return o->kind == SETAE_SWEEP_LOG ? o->a * pow(o->b / o->a, t) : o->a + t * (o->b - o->a);
}

int setae_sweep_spec_parse(const char *spec, setae_sweep_spec *out, char *err, size_t errlen) {
  static const char *expect = "expected a:b:n, a:b:n:log or v1,v2,... (numbers), got '%s'%s";
  if (!spec || !out) return fail(err, errlen, expect, "(null)", NULL);
  char buf[512];
  size_t len = strlen(spec);
  if (len == 0 || len >= sizeof buf)
    return fail(err, errlen, expect, len ? "(too long)" : "", NULL);
  memcpy(buf, spec, len + 1);
  setae_sweep_spec o = {SETAE_SWEEP_LIST, NAN, NAN, 0, NULL};
  if (strchr(buf, ':')) {
    char *part[5];
    size_t np = 0;
    for (char *p = buf; p && np < 5; np++) {
      part[np] = p;
      p = strchr(p, ':');
      if (p) *p++ = 0;
    }
    if (np < 3 || np > 4 || strchr(part[np - 1], ':')) return fail(err, errlen, expect, spec, NULL);
    if (np == 4 && strcmp(part[3], "log") != 0)
      return fail(err, errlen, "expected 'log' after a:b:n, got '%s'%s", part[3], NULL);
    o.kind = np == 4 ? SETAE_SWEEP_LOG : SETAE_SWEEP_LINEAR;
    if (setae_parse_number(part[0], &o.a) != SETAE_NUMBER_OK)
      return fail(err, errlen, "a: expected a finite number, got '%s'%s", part[0], NULL);
    if (setae_parse_number(part[1], &o.b) != SETAE_NUMBER_OK)
      return fail(err, errlen, "b: expected a finite number, got '%s'%s", part[1], NULL);
    if (parse_count(part[2], &o.n))
      return fail(err, errlen, "n: expected an integer >= 1, got '%s'%s", part[2], NULL);
    if (o.kind == SETAE_SWEEP_LOG && !(o.a > 0 && o.b > 0))
      return fail(err, errlen, "a log range needs positive bounds, got %s%s", spec, NULL);
    if (o.kind == SETAE_SWEEP_LOG && !(o.a < o.b))
      return fail(err, errlen, "a log range needs a < b, got %s%s", spec, NULL);
    if (o.kind == SETAE_SWEEP_LINEAR && o.n > 1 && o.a == o.b)
      return fail(err, errlen, "a range of n > 1 values needs a != b, got %s%s", spec, NULL);
  } else {
    size_t n = 1;
    for (const char *p = buf; *p; p++)
      n += *p == ',';
    o.values = malloc(n * sizeof *o.values);
    if (!o.values) return SETAE_ERR_NOMEM;
    char *p = buf;
    for (size_t k = 0; k < n; k++) {
      char *c = strchr(p, ',');
      if (c) *c = 0;
      if (setae_parse_number(p, &o.values[k]) != SETAE_NUMBER_OK) {
        free(o.values);
        return fail(err, errlen,
                    *p ? "list: expected a finite number, got '%s'%s" : "list: an empty value%s%s",
                    p, NULL);
      }
      p = c ? c + 1 : p + strlen(p);
    }
    o.n = n;
    o.a = o.values[0];
    o.b = o.values[n - 1];
  }
  *out = o;
  return SETAE_OK;
}

int setae_sweep_create(const setae_scene *scene, setae_sweep **out) {
  if (!scene || !out) return SETAE_ERR_INVALID;
  *out = NULL;
  if (setae_scene_check(scene, NULL, 0) != SETAE_OK) return SETAE_ERR_INVALID;
  setae_sweep *s = calloc(1, sizeof *s);
  if (!s) return SETAE_ERR_NOMEM;
  s->scene = setae_scene_clone(scene);
  if (!s->scene || pthread_mutex_init(&s->lock, NULL) != 0) {
    setae_scene_free(&s->scene);
    free(s);
    return SETAE_ERR_NOMEM;
  }
  atomic_init(&s->stop, 0);
  *out = s;
  return SETAE_OK;
}

void setae_sweep_free(setae_sweep **sp) {
  if (!sp || !*sp) return;
  setae_sweep *s = *sp;
  for (size_t k = 0; k < s->nkeys; k++) {
    free(s->keys[k]);
    setae_sweep_spec_clear(&s->specs[k]);
  }
  if (s->rows)
    for (size_t i = 0; i < s->npoints; i++)
      setae_sweep_row_free(s->rows[i]);
  free(s->rows);
  free(s->state);
  if (s->spool) fclose(s->spool);
  for (size_t k = 0; k < s->nschemas; k++)
    free(s->schemas[k].keys);
  free(s->schemas);
  free(s->design);
  setae_scene_free(&s->scene);
  pthread_mutex_destroy(&s->lock);
  free(s);
  *sp = NULL;
}

int setae_sweep_add_vary(setae_sweep *s, const char *arg, char *err, size_t errlen) {
  char eb[256];
  if (!s || !arg) return fail(err, errlen, "--vary: NULL argument%s%s", NULL, NULL);
  setae_escape(eb, sizeof eb, arg);
  if (s->prepared) return fail(err, errlen, "%s: the design is already built%s", eb, NULL);
  const char *eq = strchr(arg, '=');
  if (!eq || eq == arg || !eq[1])
    return fail(err, errlen, "%s: expected KEY=SPEC (e.g. protocol.V=0.01:0.1:5)%s", eb, NULL);
  size_t kl = (size_t)(eq - arg);
  char *key = malloc(kl + 1);
  if (!key) return SETAE_ERR_NOMEM;
  memcpy(key, arg, kl);
  key[kl] = 0;
  double v;
  char why[256];
  int st = setae_scene_get_param(s->scene, key, &v, why, sizeof why);
  if (st != SETAE_OK) {
    free(key);
    if (err && errlen) snprintf(err, errlen, "--vary %s: %s", eb, why);
    return SETAE_ERR_INVALID;
  }
  for (size_t k = 0; k < s->nkeys; k++)
    if (!strcmp(s->keys[k], key)) {
      free(key);
      return fail(err, errlen, "--vary %s: this key is varied twice%s", eb, NULL);
    }
  if (s->nkeys == SETAE_SWEEP_KEYS_MAX) {
    free(key);
    if (err && errlen)
      snprintf(err, errlen, "--vary %s: at most %d keys in one sweep", eb, SETAE_SWEEP_KEYS_MAX);
    return SETAE_ERR_INVALID;
  }
  setae_sweep_spec sp;
  st = setae_sweep_spec_parse(eq + 1, &sp, why, sizeof why);
  if (st != SETAE_OK) {
    free(key);
    if (err && errlen) snprintf(err, errlen, "--vary %s: %s", eb, why);
    return st;
  }
  s->keys[s->nkeys] = key;
  s->specs[s->nkeys] = sp;
  s->nkeys++;
  return SETAE_OK;
}

int setae_sweep_set_lhs(setae_sweep *s, size_t samples, unsigned long seed) {
  if (!s || samples < 1 || s->prepared) return SETAE_ERR_INVALID;
  s->lhs = 1;
  s->samples = samples;
  s->seed = seed;
  return SETAE_OK;
}

/* q in [0, 1) onto the spec's range (or list). */
static double lhs_map(const setae_sweep_spec *sp, double q) {
  switch (sp->kind) {
  case SETAE_SWEEP_LOG: return sp->a * pow(sp->b / sp->a, q);
  case SETAE_SWEEP_LINEAR: return sp->a + q * (sp->b - sp->a);
  default: {
    size_t j = (size_t)(q * (double)sp->n);
    return sp->values[j < sp->n ? j : sp->n - 1];
  }
  }
}

static int build_lhs(setae_sweep *s) {
  size_t N = s->samples, d = s->nkeys;
  s->design = malloc(N * d * sizeof *s->design);
  size_t *perm = malloc(N * sizeof *perm);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!s->design || !perm || !r) {
    free(perm);
    if (r) gsl_rng_free(r);
    return SETAE_ERR_NOMEM;
  }
  gsl_rng_set(r, s->seed);
  for (size_t k = 0; k < d; k++) {
    for (size_t i = 0; i < N; i++)
      perm[i] = i;
    gsl_ran_shuffle(r, perm, N, sizeof *perm);
    for (size_t i = 0; i < N; i++) {
      double q = ((double)perm[i] + gsl_rng_uniform(r)) / (double)N;
      if (q >= 1) q = nextafter(1.0, 0.0);
      s->design[i * d + k] = lhs_map(&s->specs[k], q);
    }
  }
  free(perm);
  gsl_rng_free(r);
  return SETAE_OK;
}

int setae_sweep_prepare(setae_sweep *s, int force, char *err, size_t errlen) {
  if (!s) return SETAE_ERR_INVALID;
  if (s->prepared) return SETAE_OK;
  if (s->nkeys == 0) return fail(err, errlen, "no --vary KEY=SPEC given%s%s", NULL, NULL);
  size_t n = 1;
  int overflow = 0;
  if (s->lhs) {
    n = s->samples;
  } else {
    for (size_t k = 0; k < s->nkeys; k++) {
      if (s->specs[k].n > SIZE_MAX / n)
        overflow = 1;
      else
        n *= s->specs[k].n;
    }
  }
  if (overflow || (n > SETAE_SWEEP_POINTS_MAX && (!force || n > SIZE_MAX / sizeof(void *) / 4))) {
    char nb[64];
    if (overflow)
      snprintf(nb, sizeof nb, "more than %zu", (size_t)SIZE_MAX);
    else
      snprintf(nb, sizeof nb, "%zu", n);
    if (err && errlen)
      snprintf(err, errlen, "the %s has %s points, more than %u; give --force to run it%s",
               s->lhs ? "design" : "grid", nb, SETAE_SWEEP_POINTS_MAX,
               overflow || force ? " (too many even so)" : "");
    return SETAE_ERR_INVALID;
  }
  s->npoints = n;
  s->rows = calloc(n, sizeof *s->rows);
  s->state = calloc(n, 1);
  if (!s->rows || !s->state) {
    free(s->rows);
    free(s->state);
    s->rows = NULL;
    s->state = NULL;
    return SETAE_ERR_NOMEM;
  }
  if (s->lhs) {
    setae_numerics_init();
    int st = build_lhs(s);
    if (st) {
      free(s->rows);
      free(s->state);
      s->state = NULL;
      s->rows = NULL;
      free(s->design);
      s->design = NULL;
      return st;
    }
  }
  s->prepared = 1;
  return SETAE_OK;
}

size_t setae_sweep_nkeys(const setae_sweep *s) { return s ? s->nkeys : 0; }
const char *setae_sweep_key(const setae_sweep *s, size_t k) {
  return s && k < s->nkeys ? s->keys[k] : NULL;
}
size_t setae_sweep_dim(const setae_sweep *s, size_t k) {
  if (!s || k >= s->nkeys) return 0;
  return s->lhs ? s->samples : s->specs[k].n;
}
int setae_sweep_is_lhs(const setae_sweep *s) { return s ? s->lhs : 0; }
size_t setae_sweep_npoints(const setae_sweep *s) { return s && s->prepared ? s->npoints : 0; }

int setae_sweep_point(const setae_sweep *s, size_t i, double x[]) {
  if (!s || !s->prepared || i >= s->npoints || !x) return SETAE_ERR_INVALID;
  if (s->lhs) {
    memcpy(x, s->design + i * s->nkeys, s->nkeys * sizeof *x);
    return SETAE_OK;
  }
  /* row-major: the last key varies fastest */
  for (size_t k = s->nkeys; k-- > 0;) {
    size_t n = s->specs[k].n;
    x[k] = setae_sweep_spec_value(&s->specs[k], i % n);
    i /= n;
  }
  return SETAE_OK;
}
