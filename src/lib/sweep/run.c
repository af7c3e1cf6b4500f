/* run.c: one point of a sweep (a fresh scene copy, one run, its summary as a row), the rows'
 * store, and the threaded runner with dynamic scheduling (setae/sweep.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/output_signals.h"
#include "scene/scene_impl.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/solver.h"
#include "sweep/sweep_impl.h"
#include "util/fault.h"
#include "util/numerics.h"

const char *setae_sweep_status_name(int status) {
  switch (status) {
  case SETAE_OK: return "ok";
  case SETAE_ERR_NOMEM: return "nomem";
  case SETAE_ERR_INVALID: return "invalid";
  case SETAE_ERR_ROOT: return "root";
  case SETAE_ERR_IO: return "io";
  case SETAE_ERR_PARSE: return "parse";
  case SETAE_ERR_SOLVER: return "solver";
  case SETAE_ERR_UNSUPPORTED: return "unsupported";
  case SETAE_ERR_STATE: return "state";
  default: return "unknown";
  }
}

/* ---- a row being built: NUL-terminated strings one after another ---- */
typedef struct {
  char *p;
  size_t len, cap;
  int oom;
  char bad[96]; /* the first number of the summary that is infinite ("" if none) */
} strbuf;

static void sb_put(strbuf *b, const char *t) {
  size_t n = strlen(t) + 1;
  if (b->oom) return;
  if (b->len + n > b->cap) {
    size_t c = b->cap ? 2 * b->cap : 1024;
    while (c < b->len + n)
      c *= 2;
    char *q = realloc(b->p, c);
    if (!q) {
      b->oom = 1;
      return;
    }
    b->p = q;
    b->cap = c;
  }
  memcpy(b->p + b->len, t, n);
  b->len += n;
}

/* %.15g when that reads back as v (the short form of a value given in a few digits, such as a
 * varied 0.0002), else %.17g (which always reads back); NaN: "nan". Either way the text is a
 * function of the bits alone, so equal text means equal bits. (The shortest of %.15g, %.16g,
 * %.17g cost up to three printf and three strtod a value: a third of a sweep.) */
static void format_number(char *out, size_t outlen, double v) {
  if (isnan(v)) {
    snprintf(out, outlen, "nan");
    return;
  }
  snprintf(out, outlen, "%.15g", v);
  if (strtod(out, NULL) != v) snprintf(out, outlen, "%.17g", v);
}

void setae_sweep_format_number(char *out, size_t outlen, double v) {
  format_number(out, outlen, v);
}

static void v_number(void *ctx, const char *key, double v) {
  char b[40];
  strbuf *sb = ctx;
  if (isinf(v) && !sb->bad[0])
    snprintf(sb->bad, sizeof sb->bad, "%.60s = %s is not finite", key, v > 0 ? "inf" : "-inf");
  format_number(b, sizeof b, v);
  sb_put(ctx, key);
  sb_put(ctx, b);
}
static void v_integer(void *ctx, const char *key, long v) {
  char b[32];
  snprintf(b, sizeof b, "%ld", v);
  sb_put(ctx, key);
  sb_put(ctx, b);
}
static void v_text(void *ctx, const char *key, const char *v) {
  char b[512];
  sb_put(ctx, key);
  sb_put(ctx, setae_escape(b, sizeof b, v));
}

/* A failed point's row: status and message, no cells. */
static int failed_row(strbuf *b, int st, const char *msg) {
  char e[1024];
  b->len = 0;
  b->oom = 0;
  sb_put(b, setae_sweep_status_name(st));
  sb_put(b, setae_escape(e, sizeof e, msg && *msg ? msg : setae_strerror(st)));
  return b->oom ? SETAE_ERR_NOMEM : SETAE_OK;
}

/* One run of sc (the point's scene) into b. */
static int run_scene(const setae_scene *sc, strbuf *b) {
  static const double t0[1] = {0};
  char msg[1024];
  setae_summary_visitor v = {v_number, v_integer, v_text, b};
  msg[0] = 0;
  if (setae_scene_foundation(sc) == SETAE_FOUNDATION_DISCRETE) {
    setae_discrete *d = NULL;
    int st = setae_discrete_create(sc, &d, msg, sizeof msg);
    if (!st) st = setae_discrete_set_output_times(d, 1, t0);
    if (!st) st = setae_discrete_set_event_rows(d, 0);
    if (!st && (st = setae_discrete_run(d)) != SETAE_OK)
      snprintf(msg, sizeof msg, "%s", setae_discrete_message(d));
    if (!st)
      st = setae_discrete_summary_check_finite(setae_discrete_get_summary(d), sc, msg, sizeof msg);
    if (!st) {
      sb_put(b, "ok");
      sb_put(b, "");
      setae_discrete_summary_visit(sc, d, &v);
      if (b->bad[0]) {
        st = SETAE_ERR_INVALID;
        snprintf(msg, sizeof msg, "%s", b->bad);
      }
    }
    setae_discrete_free(&d);
    return st ? failed_row(b, st, msg) : (b->oom ? SETAE_ERR_NOMEM : SETAE_OK);
  }
  setae_solver *sv = NULL;
  int st = setae_scene_check(sc, msg, sizeof msg);
  if (!st) st = setae_solver_create(sc, &sv);
  if (!st) st = setae_solver_set_summary_only(sv, 1); /* one pass, no rows stored */
  if (!st && (st = setae_solver_run(sv)) != SETAE_OK)
    snprintf(msg, sizeof msg, "%s", setae_solver_message(sv));
  if (!st) st = setae_summary_check_finite(setae_solver_summary(sv), msg, sizeof msg);
  if (!st) {
    sb_put(b, "ok");
    sb_put(b, "");
    setae_summary_visit(sc, sv, &v);
    if (b->bad[0]) {
      st = SETAE_ERR_INVALID;
      snprintf(msg, sizeof msg, "%s", b->bad);
    }
  }
  setae_solver_free(&sv);
  return st ? failed_row(b, st, msg) : (b->oom ? SETAE_ERR_NOMEM : SETAE_OK);
}

int setae_sweep_run_point(const setae_sweep *s, size_t i, char **buf, size_t *len) {
  if (!s || !s->prepared || i >= s->npoints || !buf || !len) return SETAE_ERR_INVALID;
  *buf = NULL;
  *len = 0;
  double x[SETAE_SWEEP_KEYS_MAX];
  setae_sweep_point(s, i, x);
  strbuf b = {NULL, 0, 0, 0, ""};
  int st = SETAE_OK;
  setae_scene *sc = setae_scene_clone(s->scene);
  if (!sc) {
    st = failed_row(&b, SETAE_ERR_NOMEM, "out of memory (scene copy)");
  } else {
    char err[512];
    int set = SETAE_OK;
    for (size_t k = 0; k < s->nkeys && set == SETAE_OK; k++)
      set = setae_scene_set_param(sc, s->keys[k], x[k], err, sizeof err);
    st = set ? failed_row(&b, set, err) : run_scene(sc, &b);
    setae_scene_free(&sc);
  }
  if (st != SETAE_OK || b.oom) {
    free(b.p);
    return SETAE_ERR_NOMEM;
  }
  *buf = b.p;
  *len = b.len;
  return SETAE_OK;
}

/* ---- the rows' store ---- */

void setae_sweep_row_free(sweep_row *r) {
  if (!r) return;
  free(r->status);
  free(r->message);
  free(r->values);
  free(r);
}

static char *dup_n(const char *p, size_t n) {
  char *q = setae_malloc(n ? n : 1);
  if (q && n) memcpy(q, p, n);
  return q;
}

/* The schema of the key sequence keys[0..len) (found or added), or SIZE_MAX when out of memory. */
static size_t find_schema(setae_sweep *s, size_t i, const char *keys, size_t len,
                          size_t nkeys) {
  for (size_t k = 0; k < s->nschemas; k++)
    if (s->schemas[k].len == len && !memcmp(s->schemas[k].keys, keys, len)) {
      if (i < s->schemas[k].first) s->schemas[k].first = i;
      return k;
    }
  if (s->nschemas == s->cap_schemas) {
    size_t c = s->cap_schemas ? 2 * s->cap_schemas : 4;
    sweep_schema *q = setae_realloc(s->schemas, c * sizeof *q);
    if (!q) return SIZE_MAX;
    s->schemas = q;
    s->cap_schemas = c;
  }
  char *kc = dup_n(keys, len);
  if (!kc) return SIZE_MAX;
  s->schemas[s->nschemas] = (sweep_schema){kc, len, nkeys, i};
  return s->nschemas++;
}

/* ---- the spool: rows written out in grid order as soon as their predecessors are, and then
 * freed, so the rows held in memory are only those that finished ahead of an earlier point (a
 * reorder buffer). A record: the point, the schema (SIZE_MAX: none), the byte count, then the
 * status, the message and the values, each NUL-terminated. ---- */

static size_t row_bytes(const sweep_row *r) {
  size_t n = strlen(r->status) + 1 + strlen(r->message) + 1;
  const char *v = r->values;
  for (size_t j = 0; j < r->nvalues; j++) {
    size_t c = strlen(v) + 1;
    n += c;
    v += c;
  }
  return n;
}

static int spool_put(FILE *f, size_t i, const sweep_row *r) {
  size_t head[3] = {i, r->schema, row_bytes(r)};
  size_t a = strlen(r->status) + 1, b = strlen(r->message) + 1, c = head[2] - a - b;
  return fwrite(head, sizeof head, 1, f) == 1 && fwrite(r->status, 1, a, f) == a &&
                 fwrite(r->message, 1, b, f) == b && (c == 0 || fwrite(r->values, 1, c, f) == c)
             ? 0
             : -1;
}

/* Writes the held rows that follow the spooled ones without a gap (the caller holds the lock). */
static void spool_drain(setae_sweep *s) {
  if (!s->spool || s->spool_errno) return;
  while (s->next_spool < s->npoints && s->state[s->next_spool] == POINT_HELD) {
    size_t i = s->next_spool;
    errno = 0;
    if (spool_put(s->spool, i, s->rows[i]) != 0) {
      s->spool_errno = errno ? errno : EIO;
      atomic_store(&s->stop, 1);
      return;
    }
    setae_sweep_row_free(s->rows[i]);
    s->rows[i] = NULL;
    s->state[i] = POINT_SPOOLED;
    s->next_spool++;
  }
}

int setae_sweep_spool(setae_sweep *s, const char *beside, char *err, size_t errlen) {
  if (!s || !s->prepared || !beside || s->spool) return SETAE_ERR_INVALID;
  const char *slash = strrchr(beside, '/');
  size_t dl = slash ? (size_t)(slash - beside) + 1 : 0;
  char *name = malloc(dl + 32);
  if (!name) return SETAE_ERR_NOMEM;
  memcpy(name, beside, dl);
  memcpy(name + dl, ".setae-spool-XXXXXX", 20);
  /* the name exists only between mkstemp and unlink, with the signals that would end the
   * program blocked: nothing is left whatever happens */
  sigset_t m;
  setae_output_block_signals(&m);
  int fd = mkstemp(name);
  int e = errno;
  if (fd >= 0) unlink(name);
  setae_output_restore_signals(&m);
  free(name);
  FILE *f = fd >= 0 ? fdopen(fd, "w+b") : NULL;
  if (!f) {
    if (fd >= 0) {
      e = errno;
      close(fd);
    }
    if (err && errlen) snprintf(err, errlen, "cannot create a scratch file for the rows: %s", strerror(e));
    return SETAE_ERR_IO;
  }
  pthread_mutex_lock(&s->lock);
  s->spool = f;
  spool_drain(s);
  pthread_mutex_unlock(&s->lock);
  return SETAE_OK;
}

int setae_sweep_foreach(setae_sweep *s, setae_sweep_row_fn fn, void *ctx) {
  if (!s || !s->prepared || !fn) return SETAE_ERR_INVALID;
  int st = SETAE_OK;
  if (s->spool && (fflush(s->spool) != 0 || fseek(s->spool, 0, SEEK_SET) != 0)) st = SETAE_ERR_IO;
  for (size_t i = 0; i < s->npoints && !st; i++) {
    if (s->state[i] == POINT_HELD) {
      st = fn(ctx, s, i);
      continue;
    }
    if (s->state[i] != POINT_SPOOLED) continue;
    size_t head[3];
    sweep_row *r = calloc(1, sizeof *r);
    char *bytes = NULL;
    if (!r) {
      st = SETAE_ERR_NOMEM;
      break;
    }
    if (fread(head, sizeof head, 1, s->spool) != 1 || head[0] != i || head[2] < 2 ||
        !(bytes = malloc(head[2])) || fread(bytes, 1, head[2], s->spool) != head[2] ||
        bytes[head[2] - 1] != 0) {
      st = bytes || head[0] != i ? SETAE_ERR_IO : SETAE_ERR_NOMEM;
      free(bytes);
      free(r);
      break;
    }
    /* the status, message and values in one block: the row's strings point into it */
    r->status = bytes;
    r->message = bytes + strlen(bytes) + 1;
    r->values = r->message + strlen(r->message) + 1;
    r->schema = head[1];
    r->nvalues = head[1] == SIZE_MAX ? 0 : s->schemas[head[1]].nkeys;
    s->rows[i] = r;
    st = fn(ctx, s, i);
    s->rows[i] = NULL;
    free(bytes);
    free(r);
  }
  if (s->spool) fseek(s->spool, 0, SEEK_END);
  return st;
}

/* Stores the serialized row as point i's (the caller holds the lock or is the only thread). */
static int store_locked(setae_sweep *s, size_t i, const char *buf, size_t len) {
  if (!buf || len == 0 || buf[len - 1] != 0) return SETAE_ERR_INVALID;
  const char *end = buf + len, *p = buf;
  const char *status = p;
  p += strlen(p) + 1;
  if (p >= end) return SETAE_ERR_INVALID;
  const char *message = p;
  p += strlen(p) + 1;
  /* the cells: key, value pairs */
  size_t ncell = 0, klen = 0, vlen = 0;
  for (const char *q = p; q < end;) {
    size_t a = strlen(q) + 1;
    if (q + a >= end) return SETAE_ERR_INVALID; /* a key without a value */
    size_t c = strlen(q + a) + 1;
    klen += a;
    vlen += c;
    ncell++;
    q += a + c;
  }
  if (s->state[i] == POINT_SPOOLED) return SETAE_ERR_STATE; /* written already */
  sweep_row *r = setae_calloc(1, sizeof *r);
  char *keys = ncell ? setae_malloc(klen) : NULL;
  if (!r || (ncell && !keys)) {
    free(r);
    free(keys);
    return SETAE_ERR_NOMEM;
  }
  r->status = dup_n(status, strlen(status) + 1);
  r->message = dup_n(message, strlen(message) + 1);
  r->values = ncell ? setae_malloc(vlen) : NULL;
  r->nvalues = ncell;
  r->schema = SIZE_MAX;
  if (!r->status || !r->message || (ncell && !r->values)) {
    free(keys);
    setae_sweep_row_free(r);
    return SETAE_ERR_NOMEM;
  }
  size_t ko = 0, vo = 0;
  for (const char *q = p; q < end;) {
    size_t a = strlen(q) + 1, c = strlen(q + a) + 1;
    memcpy(keys + ko, q, a);
    memcpy(r->values + vo, q + a, c);
    ko += a;
    vo += c;
    q += a + c;
  }
  if (ncell) {
    r->schema = find_schema(s, i, keys, klen, ncell);
    free(keys);
    if (r->schema == SIZE_MAX) {
      setae_sweep_row_free(r);
      return SETAE_ERR_NOMEM;
    }
  }
  int failed = strcmp(r->status, "ok") != 0;
  if (s->rows[i]) {
    s->nfailed -= strcmp(s->rows[i]->status, "ok") != 0;
    s->ndone--;
    setae_sweep_row_free(s->rows[i]);
  }
  s->rows[i] = r;
  s->state[i] = POINT_HELD;
  s->ndone++;
  s->nfailed += (size_t)failed;
  spool_drain(s);
  return SETAE_OK;
}

int setae_sweep_store_row(setae_sweep *s, size_t i, const char *buf, size_t len) {
  if (!s || !s->prepared || i >= s->npoints) return SETAE_ERR_INVALID;
  pthread_mutex_lock(&s->lock);
  int st = store_locked(s, i, buf, len);
  pthread_mutex_unlock(&s->lock);
  return st;
}

/* ---- the threaded runner ---- */

typedef struct {
  setae_sweep *s;
  atomic_size_t next;
  atomic_int nomem;
} runner;

static void *worker(void *arg) {
  runner *R = arg;
  setae_sweep *s = R->s;
  for (;;) {
    if (atomic_load(&s->stop) || atomic_load(&R->nomem)) break;
    size_t i = atomic_fetch_add(&R->next, 1);
    if (i >= s->npoints) break;
    pthread_mutex_lock(&s->lock);
    int done = s->state[i] != POINT_NONE;
    pthread_mutex_unlock(&s->lock);
    if (done) continue;
    char *buf = NULL;
    size_t len = 0;
    int st = setae_sweep_run_point(s, i, &buf, &len);
    pthread_mutex_lock(&s->lock);
    if (!st) st = store_locked(s, i, buf, len);
    if (st) s->out_of_memory = 1;
    if (!st && s->progress) s->progress(s->progress_ctx, s->ndone, s->nfailed, s->npoints);
    pthread_mutex_unlock(&s->lock);
    free(buf);
    if (st) atomic_store(&R->nomem, 1);
  }
  return NULL;
}

int setae_sweep_set_threads(setae_sweep *s, unsigned n) {
  if (!s) return SETAE_ERR_INVALID;
  s->threads = n;
  return SETAE_OK;
}

void setae_sweep_set_progress(setae_sweep *s, setae_sweep_progress_fn fn, void *ctx) {
  if (!s) return;
  s->progress = fn;
  s->progress_ctx = ctx;
}

void setae_sweep_request_stop(setae_sweep *s) {
  if (s) atomic_store(&s->stop, 1);
}
int setae_sweep_stop_requested(const setae_sweep *s) {
  return s ? atomic_load(&((setae_sweep *)s)->stop) : 0;
}

int setae_sweep_run(setae_sweep *s, char *err, size_t errlen) {
  if (!s || !s->prepared) {
    if (err && errlen) snprintf(err, errlen, "the sweep's design is not built");
    return SETAE_ERR_STATE;
  }
  unsigned nt = s->threads;
  if (nt == 0) {
    long c = sysconf(_SC_NPROCESSORS_ONLN);
    nt = c > 0 ? (unsigned)c : 1;
  }
  size_t left = s->npoints - s->ndone;
  if (nt > left) nt = left ? (unsigned)left : 1;
  setae_numerics_threads_init();
  runner R;
  R.s = s;
  atomic_init(&R.next, 0);
  atomic_init(&R.nomem, 0);
  if (nt == 1) {
    worker(&R);
  } else {
    pthread_t *th = malloc(nt * sizeof *th);
    unsigned started = 0;
    /* the workers leave the signals that end the program to this thread (setae/io.h) */
    sigset_t m;
    setae_output_block_signals(&m);
    if (th)
      for (; started < nt; started++)
        if (pthread_create(&th[started], NULL, worker, &R) != 0) break;
    setae_output_restore_signals(&m);
    if (started == 0) worker(&R); /* no thread could start: run on this one */
    for (unsigned k = 0; k < started; k++)
      pthread_join(th[k], NULL);
    free(th);
  }
  if (s->spool_errno) {
    if (err && errlen)
      snprintf(err, errlen, "cannot write the rows' scratch file: %s", strerror(s->spool_errno));
    return SETAE_ERR_IO;
  }
  if (atomic_load(&R.nomem)) {
    if (err && errlen)
      snprintf(err, errlen, "out of memory storing a point's row (%zu of %zu points finished)",
               s->ndone, s->npoints);
    return SETAE_ERR_NOMEM;
  }
  if (s->ndone < s->npoints) {
    if (err && errlen)
      snprintf(err, errlen, "stopped: %zu of %zu points finished", s->ndone, s->npoints);
    return SETAE_ERR_STATE;
  }
  return SETAE_OK;
}

/* ---- results ---- */

size_t setae_sweep_ndone(const setae_sweep *s) { return s ? s->ndone : 0; }
size_t setae_sweep_nfailed(const setae_sweep *s) { return s ? s->nfailed : 0; }
int setae_sweep_point_done(const setae_sweep *s, size_t i) {
  return s && s->prepared && i < s->npoints && s->state[i] != POINT_NONE;
}
/* a row in memory: held, or a spooled one read back for setae_sweep_foreach */
static int row_here(const setae_sweep *s, size_t i) {
  return s && s->prepared && i < s->npoints && s->rows[i] != NULL;
}
const char *setae_sweep_status(const setae_sweep *s, size_t i) {
  return row_here(s, i) ? s->rows[i]->status : NULL;
}
const char *setae_sweep_message(const setae_sweep *s, size_t i) {
  return row_here(s, i) ? s->rows[i]->message : NULL;
}
const char *setae_sweep_cell(const setae_sweep *s, size_t i, const char *key) {
  if (!row_here(s, i) || !key) return NULL;
  const sweep_row *r = s->rows[i];
  if (r->schema == SIZE_MAX) return NULL;
  const char *k = s->schemas[r->schema].keys, *v = r->values;
  for (size_t j = 0; j < r->nvalues; j++) {
    if (!strcmp(k, key)) return v;
    k += strlen(k) + 1;
    v += strlen(v) + 1;
  }
  return NULL;
}
