/* setae/sweep.h: parameter sweeps, one run of a scene per point of a grid or of a Latin
 * hypercube, on several threads, with one summary row per point (setae sweep).
 *
 * A sweep varies scene parameters by key, the keys of setae_scene_set_param (setae/fit.h:
 * adhesion.p_c, adhesion.dl_max, adhesion.P_c, foundation.k_inf, foundation.E_inf, foundation.b,
 * foundation.l, foundation.spacing, material.rho, material.tau, protocol.t_hold, protocol.V,
 * protocol.delta_max, protocol.Q_max). Each key takes a SPEC:
 *   a:b:n       n >= 1 values a + (b - a) k/(n - 1), k = 0..n-1 (n = 1: a alone; b = a allowed
 *               only then; a > b runs downwards);
 *   a:b:n:log   n >= 1 values a (b/a)^(k/(n-1)), 0 < a < b;
 *   v1,v2,...   the values as listed (at least one).
 * Numbers are setae_parse_number's grammar. Several keys make a grid, in row-major order: the
 * first key varies slowest, the last fastest, so point i has the index tuple of i in the mixed
 * radix (n_1, ..., n_d). A Latin hypercube of N samples (setae_sweep_set_lhs) instead takes, per
 * key, a random permutation pi of 0..N-1 and a uniform u in [0, 1) per sample (GSL's MT19937
 * seeded with the given seed, keys in the order given, per key first the permutation, then the
 * N offsets): q_i = (pi(i) + u_i)/N, mapped onto [a, b] linearly (a:b:n), as a (b/a)^q_i
 * (a:b:n:log),
 * or onto the list index floor(q_i len) (a list); the n of a range is not used. So every one of
 * the N equal strata of each range holds exactly one sample, and the same seed gives the same
 * design on every machine.
 *
 * Each point runs on a fresh copy of the scene with the keys set (in the order given), on the
 * engine the scene's foundation picks (homogenized or discrete), asking for no time history: one
 * output time, t = 0, and no event rows, so only the summary is computed (the summary's events
 * come from the integrator's rootfinding, not from the output times; its last digits may still
 * differ from those of 'setae run' with the scene's output times, which shape the integrator's
 * steps, by a few rtol). Its row holds the status ("ok", or the error's name: "invalid",
 * "solver", "unsupported", ...), the message (empty for "ok"), and every key of the summary
 * visitor (setae_summary_visit / setae_discrete_summary_visit): numbers as %.17g (so a value
 * reads back as the same double), NaN (does not apply) as "nan", integers and text as printed.
 * A point that fails (a value a setter refuses, a scene check, a solver failure, a non-finite
 * summary) has its status and message and no other cell: a failed point never shows a number.
 *
 * Threads: the library holds no global mutable state (the fault-injection counters are
 * thread-local, GSL's and FFTW's set-up are done once), and every solver has its own SUNDIALS
 * context, so points run on threads of their own; a worker takes the next point from one atomic
 * counter (dynamic scheduling). The rows do not depend on the number of threads or on the order
 * in which points finish, bit for bit, except for a discrete scene large enough (> 4000 pillars)
 * that FFTW plans by measurement (FFTW_MEASURE), whose plans, and so last bits, can vary from run
 * to run whatever the threads.
 *
 * A sweep is not itself thread-safe (one thread calls its functions), except
 * setae_sweep_request_stop, which may be called from any thread or a signal handler. */
#ifndef SETAE_SWEEP_H
#define SETAE_SWEEP_H

#include <stddef.h>
#include <stdio.h>

#include "setae/io.h"
#include "setae/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The most keys one sweep varies, and the most points it runs without force (setae_sweep_prepare):
 * a larger design is refused up front, as a typo such as 1:2:1e5 twice would be. */
#define SETAE_SWEEP_KEYS_MAX 8
#define SETAE_SWEEP_POINTS_MAX 10000000u

typedef enum {
  SETAE_SWEEP_LINEAR = 0, /* a:b:n */
  SETAE_SWEEP_LOG = 1,    /* a:b:n:log */
  SETAE_SWEEP_LIST = 2    /* v1,v2,... */
} setae_sweep_spec_kind;

/* One parsed SPEC. */
typedef struct {
  setae_sweep_spec_kind kind;
  double a, b;    /* the range (LINEAR, LOG); the first and last listed value (LIST) */
  size_t n;       /* the number of values */
  double *values; /* LIST: the n values (owned: setae_sweep_spec_clear); NULL for a range */
} setae_sweep_spec;

/* The k-th value of the spec (k < n; NaN otherwise): the list's, or a + (b - a) k/(n-1), or
 * a (b/a)^(k/(n-1)); the ends are a and b exactly. */
double setae_sweep_spec_value(const setae_sweep_spec *s, size_t k);

/* Parses SPEC (grammar above) into *out. SETAE_ERR_INVALID with one line in err naming what was
 * expected ("expected a:b:n, a:b:n:log or v1,v2,...", "n must be an integer >= 1, got '0'",
 * "a log range needs 0 < a < b, got 2:1"), SETAE_ERR_NOMEM. *out is the caller's on success. */
int setae_sweep_spec_parse(const char *spec, setae_sweep_spec *out, char *err, size_t errlen);
void setae_sweep_spec_clear(setae_sweep_spec *s);

typedef struct setae_sweep setae_sweep;

/* A sweep over a copy of SCENE (which must pass setae_scene_check). The caller's (free). */
int setae_sweep_create(const setae_scene *scene, setae_sweep **out);
void setae_sweep_free(setae_sweep **s);

/* Adds "KEY=SPEC". SETAE_ERR_INVALID with one line in err "KEY=SPEC: ..." for a malformed
 * argument, an unknown key or one that does not apply to the scene (setae_scene_get_param), a key
 * given twice, more than SETAE_SWEEP_KEYS_MAX keys, or a bad SPEC. */
int setae_sweep_add_vary(setae_sweep *s, const char *arg, char *err, size_t errlen);

/* A Latin hypercube of samples >= 1 points with this seed instead of the grid. */
int setae_sweep_set_lhs(setae_sweep *s, size_t samples, unsigned long seed);

/* Builds the design: at least one key, and at most SETAE_SWEEP_POINTS_MAX points unless force
 * (SETAE_ERR_INVALID, "the grid has N points, more than 10000000; give --force to run it"; a
 * count that overflows size_t is refused even with force). SETAE_ERR_NOMEM. After it, no key can
 * be added. */
int setae_sweep_prepare(setae_sweep *s, int force, char *err, size_t errlen);

size_t setae_sweep_nkeys(const setae_sweep *s);
const char *setae_sweep_key(const setae_sweep *s, size_t k);
/* The grid's size along key k (the LHS: the sample count for every key). */
size_t setae_sweep_dim(const setae_sweep *s, size_t k);
int setae_sweep_is_lhs(const setae_sweep *s);
size_t setae_sweep_npoints(const setae_sweep *s);
/* The nkeys values of point i (after prepare) into x[]; SETAE_ERR_INVALID out of range. */
int setae_sweep_point(const setae_sweep *s, size_t i, double x[]);

/* Worker threads for setae_sweep_run: n >= 1, or 0 for every online core (the default). */
int setae_sweep_set_threads(setae_sweep *s, unsigned n);

/* Called after each finished point, under the sweep's lock (so calls never overlap), from a
 * worker thread: the points done so far (failed ones included), those failed, the total. */
typedef void (*setae_sweep_progress_fn)(void *ctx, size_t done, size_t failed, size_t total);
void setae_sweep_set_progress(setae_sweep *s, setae_sweep_progress_fn fn, void *ctx);

/* Asks setae_sweep_run to stop: no worker takes a new point, and the points running finish.
 * Async-signal-safe (one lock-free atomic store). */
void setae_sweep_request_stop(setae_sweep *s);
int setae_sweep_stop_requested(const setae_sweep *s);

/* Runs every point not yet done on the threads, and returns SETAE_OK when every point has a row
 * (failed points included: a failed point is a row, not a failure of the sweep), SETAE_ERR_STATE
 * when a stop was requested first (the finished points keep their rows), SETAE_ERR_NOMEM when a
 * row could not be stored or a thread not started (then with a message in err). Call prepare
 * first. */
int setae_sweep_run(setae_sweep *s, char *err, size_t errlen);

/* ---- Points one at a time (for a driver of its own, e.g. over MPI) ----
 * setae_sweep_run_point runs point i and gives its row serialized in *buf (*len bytes, the
 * caller's: free): the status, the message and the key/value cells, each NUL-terminated. It
 * depends on nothing but the scene and the point, so any process with the same scene and design
 * computes the same bytes. setae_sweep_store_row stores such a row as point i's result (a row
 * already stored is replaced); SETAE_ERR_INVALID for a malformed buffer, SETAE_ERR_NOMEM. */
int setae_sweep_run_point(const setae_sweep *s, size_t i, char **buf, size_t *len);
int setae_sweep_store_row(setae_sweep *s, size_t i, const char *buf, size_t len);

/* Results. */
size_t setae_sweep_ndone(const setae_sweep *s);
size_t setae_sweep_nfailed(const setae_sweep *s);
int setae_sweep_point_done(const setae_sweep *s, size_t i);
/* "ok" or the error's name; NULL when point i has no row. */
const char *setae_sweep_status(const setae_sweep *s, size_t i);
const char *setae_sweep_message(const setae_sweep *s, size_t i);
/* The text of the cell KEY (a summary key) of point i, NULL where the row has none (a failed
 * point, a key this point's summary does not print, or no row). */
const char *setae_sweep_cell(const setae_sweep *s, size_t i, const char *key);

/* ---- Streaming the rows ----
 * setae_sweep_spool makes the sweep write each row, as soon as every point before it in grid
 * order has one, to an anonymous scratch file in the directory of BESIDE (the map's: created and
 * unlinked at once, so nothing is left whatever happens), and free it: the rows in memory are
 * then only those that finished ahead of an earlier point. Call it after prepare, before run.
 * A failed write to it stops the sweep (setae_sweep_run: SETAE_ERR_IO and the errno's text).
 * Afterwards setae_sweep_status, _message and _cell give NULL for a spooled row outside
 * setae_sweep_foreach, which calls fn(ctx, s, i) for every finished point in grid order with its
 * row readable by those three (read back from the file one at a time); a nonzero return of fn
 * stops it and is returned (SETAE_ERR_IO when the file cannot be read back). The map writer
 * reads the rows this way. SETAE_ERR_IO with a message in err when the file cannot be made. */
int setae_sweep_spool(setae_sweep *s, const char *beside, char *err, size_t errlen);
typedef int (*setae_sweep_row_fn)(void *ctx, const setae_sweep *s, size_t i);
int setae_sweep_foreach(setae_sweep *s, setae_sweep_row_fn fn, void *ctx);

/* The status's name as a sweep writes it: "ok", "nomem", "invalid", "root", "io", "parse",
 * "solver", "unsupported", "state", or "unknown". */
const char *setae_sweep_status_name(int status);

/* ---- The map file ----
 * CSV with a header: the varied keys (as given), status, message, then every summary key that
 * any finished point's row has, in the summary's order (the ordered union of the rows' keys, in
 * grid order, so it depends on the design and not on the threads). One row per finished point,
 * in grid order: the point's values (%.17g), its status and message, and its cells (empty where
 * it has none). A field holding a comma, a double quote, a CR or LF, or leading/trailing blanks
 * is quoted as RFC 4180 says (double quotes, inner ones doubled). When some points have no row
 * (a stopped sweep), the rows that exist are written and a last line
 *   # partial: K of N points finished (stopped)
 * marks the file as partial; when the sweep stopped because a row could not be stored for lack
 * of memory (setae_sweep_run's SETAE_ERR_NOMEM), the line is
 *   # partial: K of N points finished (stopped: out of memory)
 * and the rows that finished are written all the same. Through an output transaction, so the
 * file is whole or absent. */
int setae_output_add_sweep(setae_output *o, const char *path, const setae_sweep *s, char *err,
                           size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
