/* discrete_wp.c: work-precision of the discrete pillar-array engine (issue 10; a program, not a
 * test). A small halfspace scene (discrete_common.h; N ~ 200 pillars, sphere R = (0.8 r)^2 / 2,
 * step-hold-retract) under law pc and under law schapery (P_c = 0.3). The reference is IDA at
 * rtol 1e-12; its self-convergence is the row "selfconv" (IDA at rtol 1e-11 against it). Then
 * IDA at rtol 1e-3 .. 1e-10 and the recurrence at steps_per_scale 5 .. 640 (skipped with a note
 * while it returns SETAE_ERR_UNSUPPORTED): relative errors in t_inc, t_end and Q_pulloff against
 * the reference, and the cost (wall and CPU time: minimum of 3 runs; steps). Dense linear algebra
 * throughout (N is small).
 * Usage: setae_discrete_wp [CSV] [N = 200] [REPEATS = 3]. Progress on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "discrete_common.h"
#include "setae/error.h"

typedef struct {
  double wall, cpu, t_inc, t_end, Q_pulloff;
  long steps, restarts;
  size_t n;
  int st;
  char msg[400];
} result;

static result run_one(const setae_scene *sc, setae_discrete_method m, double rtol, double k,
                      int reps) {
  result r;
  memset(&r, 0, sizeof r);
  r.wall = r.cpu = INFINITY;
  for (int i = 0; i < reps; i++) {
    db_opts o = {m, SETAE_DISCRETE_LINALG_DENSE, rtol, k, 0, NULL, 0, NULL};
    setae_discrete *d = NULL;
    double w;
    clock_t c0 = clock();
    r.st = db_run(sc, &o, &d, &w, r.msg, sizeof r.msg);
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (r.st != SETAE_OK) return r;
    const setae_discrete_summary *S = setae_discrete_get_summary(d);
    r.t_inc = S->t_inc, r.t_end = S->t_end, r.Q_pulloff = S->Q_pulloff;
    r.steps = S->steps, r.restarts = S->restarts, r.n = S->n_pillars;
    if (!S->detached) {
      r.st = SETAE_ERR_SOLVER;
      snprintf(r.msg, sizeof r.msg, "not detached at t = %g", S->t_last);
    }
    setae_discrete_free(&d);
    if (w < r.wall) r.wall = w;
    if (cpu < r.cpu) r.cpu = cpu;
    if (w > 5) break;
  }
  return r;
}

static double rel(double x, double ref) { return fabs(x - ref) / fabs(ref); }

static void row(FILE *out, const char *law, const char *method, double param, const result *r,
                const result *ref) {
  if (r->st != SETAE_OK) {
    char m[400];
    snprintf(m, sizeof m, "%s", r->msg);
    for (char *c = m; *c; c++)
      if (*c == '"') *c = '\'';
    fprintf(out, "%s,%s,%.6g,,,,,,,,,,,,\"%s: %s\"\n", law, method, param,
            r->st == SETAE_ERR_UNSUPPORTED ? "skipped" : "failed", m);
  } else {
    fprintf(out, "%s,%s,%.6g,%zu,%.6g,%.6g,%ld,%ld,%.15g,%.15g,%.15g,%.3e,%.3e,%.3e,ok\n", law,
            method, param, r->n, r->wall, r->cpu, r->steps, r->restarts, r->t_inc, r->t_end,
            r->Q_pulloff, rel(r->t_inc, ref->t_inc), rel(r->t_end, ref->t_end),
            rel(r->Q_pulloff, ref->Q_pulloff));
  }
  fflush(out);
  fprintf(stderr, "%s %s %g: %s\n", law, method, param, r->st == SETAE_OK ? "ok" : r->msg);
}

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  double n = argc > 2 ? atof(argv[2]) : 200;
  int reps = argc > 3 ? atoi(argv[3]) : 3;
  if (!out || reps < 1) return 2;
  const double Pc = 0.3;
  double radius = db_radius_for_n(n), R = db_sphere_for_radius(radius);
  fprintf(out, "law,method,param,N,wall_s,cpu_s,steps,restarts,t_inc,t_end,Q_pulloff,"
               "err_t_inc,err_t_end,err_Q_pulloff,status\n");
  const setae_adhesion_law laws[] = {SETAE_ADHESION_PC, SETAE_ADHESION_SCHAPERY};
  for (size_t il = 0; il < 2; il++) {
    const char *law = db_law_name(laws[il]);
    setae_scene *sc = db_make_scene(SETAE_BACKING_HALFSPACE, NAN, radius, R, laws[il], Pc);
    if (!sc) return 2;
    result ref = run_one(sc, SETAE_DISCRETE_IDA, 1e-12, 0, 1);
    if (ref.st != SETAE_OK) {
      fprintf(stderr, "%s: reference failed: %s\n", law, ref.msg);
      row(out, law, "reference", 1e-12, &ref, &ref);
      setae_scene_free(&sc);
      continue;
    }
    row(out, law, "reference", 1e-12, &ref, &ref);
    result self = run_one(sc, SETAE_DISCRETE_IDA, 1e-11, 0, 1);
    row(out, law, "selfconv", 1e-11, &self, &ref);
    for (int e = 3; e <= 10; e++) {
      double rtol = pow(10.0, -e);
      result r = run_one(sc, SETAE_DISCRETE_IDA, rtol, 0, reps);
      row(out, law, "ida", rtol, &r, &ref);
    }
    for (double k = 5; k <= 640; k *= 2) {
      result r = run_one(sc, SETAE_DISCRETE_RECURRENCE, 0, k, reps);
      row(out, law, "recurrence", k, &r, &ref);
    }
    setae_scene_free(&sc);
  }
  if (out != stdout) fclose(out);
  return 0;
}
