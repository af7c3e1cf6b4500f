/* discrete_wp_reduced.c: work against accuracy of the three discrete engines (issue 19; a program,
 * not a test) on the issue-10 scene of discrete_common.h (standard-solid Schapery, P_c = 0.3,
 * half-space, sphere, step-hold-retract to full detachment), at N ~ 1e3 (and any other N given).
 * Knobs: IDA's rtol (1e-4 .. 1e-11), the reduced engine's rtol (1e-2 .. 1e-12: its step control,
 * reduced.c step(): the chord tolerance 100 rtol of the root functions and 0.02 (rtol/1e-6)^0.2 of
 * Schapery's P_j; its solves are at a fixed 1e-12 and its propagation is exact), and the
 * recurrence's steps per scale (5 .. 640). Linear algebra AUTO (FFT above 500 pillars) for all.
 * Reference: IDA at rtol 1e-12 (row "reference"); its mutual difference with the reduced engine at
 * rtol 1e-12 ("ref_reduced") and IDA's self-convergence (rtol 1e-11 against it, "selfconv") are
 * rows of their own. Errors against the reference: |Q_pulloff - ref|/|ref|, the same for t_pulloff
 * and t_end, and max_k |Q(t_k) - Q_ref(t_k)| / max_k |Q_ref(t_k)| on 201 equally spaced output
 * times t_k = k t_end_ref / 201, k < 201 (Q = 0 after a run's own full detachment). Work: CPU time (clock(), the
 * process's; the machine is shared, so wall time includes waiting for a core) and wall time, the
 * minimum of REPEATS runs without output times (one when a run takes more than 5 s; Q(t) from
 * one more run with the output times), and the counts (steps, linear
 * solves, products with C, Krylov iterations). Progress on stderr.
 * Usage: setae_discrete_wp_reduced [CSV] [REPEATS = 3] [N ...] (default N = 1000); then
 *   gnuplot -e "csv='validation/discrete_wp_reduced.csv'; out='validation/fig/discrete_wp_reduced.png'" \
 *     validation/bench/discrete_wp_reduced.gp */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "discrete_common.h"
#include "setae/error.h"

#define NGRID 201

typedef struct {
  double wall, cpu, Q_pulloff, t_pulloff, t_end;
  long steps, lin_solves, products, krylov, set_changes;
  size_t n;
  double Q[NGRID];
  int st;
  char msg[400];
} result;

/* Q at the output times from the rows (the non-event rows, in order); 0 after the run's end. */
static void grid_q(const setae_discrete *d, const double *t_out, double *Q) {
  size_t nr = setae_discrete_nrows(d), k = 0;
  const setae_discrete_row *rw = setae_discrete_rows(d);
  for (size_t i = 0; i < NGRID; i++) Q[i] = 0;
  for (size_t i = 0; i < nr && k < NGRID; i++) {
    if (rw[i].is_event) continue;
    while (k < NGRID && t_out[k] < rw[i].t) k++; /* not emitted: after the end */
    if (k < NGRID && t_out[k] == rw[i].t) Q[k++] = rw[i].Q;
  }
}

static result run_cfg(const setae_scene *sc, setae_discrete_method m, double rtol, double k,
                      int reps, const double *t_out) {
  result r;
  memset(&r, 0, sizeof r);
  r.wall = r.cpu = INFINITY;
  for (int i = 0; i < reps; i++) {
    db_opts o = {m, SETAE_DISCRETE_LINALG_AUTO, rtol, k, t_out ? NGRID : 0, t_out, 0, NULL};
    setae_discrete *d = NULL;
    double w;
    clock_t c0 = clock();
    r.st = db_run(sc, &o, &d, &w, r.msg, sizeof r.msg);
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (r.st != SETAE_OK) return r;
    const setae_discrete_summary *S = setae_discrete_get_summary(d);
    r.Q_pulloff = S->Q_pulloff, r.t_pulloff = S->t_pulloff, r.t_end = S->t_end;
    r.steps = S->steps, r.lin_solves = S->lin_solves, r.products = S->products;
    r.krylov = S->krylov_iters, r.set_changes = S->set_changes, r.n = S->n_pillars;
    if (t_out) grid_q(d, t_out, r.Q);
    if (!S->detached) {
      r.st = SETAE_ERR_SOLVER;
      snprintf(r.msg, sizeof r.msg, "not detached at t = %g", S->t_last);
    }
    setae_discrete_free(&d);
    if (r.st != SETAE_OK) return r;
    if (w < r.wall) r.wall = w;
    if (cpu < r.cpu) r.cpu = cpu;
    if (w > 5) break;
  }
  return r;
}

/* The cost and the event values from runs without output times (min of reps: the output times
 * would cut the reduced engine's and the recurrence's steps), Q(t) from one run with them. */
static result run_one(const setae_scene *sc, setae_discrete_method m, double rtol, double k,
                      int reps, const double *t_out) {
  result r = run_cfg(sc, m, rtol, k, reps, NULL);
  if (r.st != SETAE_OK || !t_out) return r;
  result g = run_cfg(sc, m, rtol, k, 1, t_out);
  if (g.st != SETAE_OK) return g;
  memcpy(r.Q, g.Q, sizeof r.Q);
  return r;
}

/* The reduced engine with rtol: db_run sets rtol for IDA only, so through the scene's rtol (which
 * the handle takes at create), restored afterwards. */
static result run_reduced(setae_scene *sc, double rtol, int reps, const double *t_out) {
  double keep = setae_scene_rtol(sc);
  result r;
  if (setae_scene_set_rtol(sc, rtol) != SETAE_OK) {
    memset(&r, 0, sizeof r);
    r.st = SETAE_ERR_INVALID;
    snprintf(r.msg, sizeof r.msg, "scene rtol %g refused", rtol);
  } else
    r = run_one(sc, SETAE_DISCRETE_REDUCED, rtol, 0, reps, t_out);
  setae_scene_set_rtol(sc, keep);
  return r;
}

static double rel(double x, double ref) { return fabs(x - ref) / fabs(ref); }

static double grid_err(const result *r, const result *ref, size_t *kmax) {
  double e = 0, s = 0;
  *kmax = 0;
  for (size_t k = 0; k < NGRID; k++) {
    if (fabs(r->Q[k] - ref->Q[k]) > e) {
      e = fabs(r->Q[k] - ref->Q[k]);
      *kmax = k;
    }
    s = fmax(s, fabs(ref->Q[k]));
  }
  return e / s;
}

static void row(FILE *out, double nreq, const char *method, double param, const result *r,
                const result *ref) {
  if (r->st != SETAE_OK) {
    char m[400];
    snprintf(m, sizeof m, "%s", r->msg);
    for (char *c = m; *c; c++)
      if (*c == '"') *c = '\'';
    fprintf(out, "%.0f,%s,%.6g,,,,,,,,,,,,,,,,,\"failed: %s\"\n", nreq, method, param, m);
    fprintf(stderr, "N ~ %.0f %s %g: failed: %s\n", nreq, method, param, r->msg);
  } else {
    double eq = rel(r->Q_pulloff, ref->Q_pulloff), etp = rel(r->t_pulloff, ref->t_pulloff);
    size_t kmax;
    double ete = rel(r->t_end, ref->t_end), eg = grid_err(r, ref, &kmax);
    fprintf(out,
            "%.0f,%s,%.6g,%zu,%.6g,%.6g,%ld,%ld,%ld,%ld,%ld,%.15g,%.15g,%.15g,%.3e,%.3e,%.3e,"
            "%.3e,ok\n",
            nreq, method, param, r->n, r->cpu, r->wall, r->steps, r->lin_solves, r->products,
            r->krylov, r->set_changes, r->Q_pulloff, r->t_pulloff, r->t_end, eq, etp, ete, eg);
    fprintf(stderr,
            "N = %zu %-10s %-8g cpu %8.3f s wall %8.3f s steps %6ld products %7ld | err Q_off "
            "%.2e t_off %.2e t_end %.2e Q(t) %.2e (at k = %zu)\n",
            r->n, method, param, r->cpu, r->wall, r->steps, r->products, eq, etp, ete, eg, kmax);
  }
  fflush(out);
}

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  int reps = argc > 2 ? atoi(argv[2]) : 3;
  if (!out || reps < 1) return 2;
  const double Pc = 0.3;
  fprintf(out, "N_req,method,param,N,cpu_s,wall_s,steps,lin_solves,products,krylov_iters,"
               "set_changes,Q_pulloff,t_pulloff,t_end,err_Q_pulloff,err_t_pulloff,err_t_end,"
               "err_Q_grid,status\n");
  int nn = argc > 3 ? argc - 3 : 1;
  for (int a = 0; a < nn; a++) {
    double nreq = argc > 3 ? atof(argv[3 + a]) : 1000;
    double radius = db_radius_for_n(nreq), R = db_sphere_for_radius(radius);
    setae_scene *sc =
        db_make_scene(SETAE_BACKING_HALFSPACE, NAN, radius, R, SETAE_ADHESION_SCHAPERY, Pc);
    if (!sc) return 2;
    /* the reference's end first (no grid), then the grid on [0, t_end_ref] */
    result pre = run_one(sc, SETAE_DISCRETE_IDA, 1e-12, 0, 1, NULL);
    if (pre.st != SETAE_OK) {
      row(out, nreq, "reference", 1e-12, &pre, &pre);
      setae_scene_free(&sc);
      continue;
    }
    double t_out[NGRID];
    /* t_end_ref itself is left out: the row there is on either side of the final detachment */
    for (size_t k = 0; k < NGRID; k++) t_out[k] = pre.t_end * (double)k / NGRID;
    result ref = pre, g = run_cfg(sc, SETAE_DISCRETE_IDA, 1e-12, 0, 1, t_out);
    if (g.st != SETAE_OK) ref = g;
    else memcpy(ref.Q, g.Q, sizeof ref.Q);
    row(out, nreq, "reference", 1e-12, &ref, &ref);
    if (ref.st != SETAE_OK) {
      setae_scene_free(&sc);
      continue;
    }
    result rr = run_reduced(sc, 1e-12, 1, t_out);
    row(out, nreq, "ref_reduced", 1e-12, &rr, &ref);
    result self = run_one(sc, SETAE_DISCRETE_IDA, 1e-11, 0, 1, t_out);
    row(out, nreq, "selfconv", 1e-11, &self, &ref);
    for (int e = 2; e <= 12; e++) {
      result r = run_reduced(sc, pow(10.0, -e), reps, t_out);
      row(out, nreq, "reduced", pow(10.0, -e), &r, &ref);
    }
    for (int e = 4; e <= 11; e++) {
      result r = run_one(sc, SETAE_DISCRETE_IDA, pow(10.0, -e), 0, reps, t_out);
      row(out, nreq, "ida", pow(10.0, -e), &r, &ref);
    }
    for (double k = 5; k <= 640; k *= 2) {
      result r = run_one(sc, SETAE_DISCRETE_RECURRENCE, 0, k, reps, t_out);
      row(out, nreq, "recurrence", k, &r, &ref);
    }
    setae_scene_free(&sc);
  }
  if (out != stdout) fclose(out);
  return 0;
}
