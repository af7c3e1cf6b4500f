/* throughput.c: sweep throughput of the homogenized solver (issue 12, part 2) on the
 * standard-solid Schapery scene (models/schapery_standard_solid.ini) at rtol 1e-6, summary only:
 * K scenes, the retraction speed V varied over [0.5, 1.5] times the scene's (so that nothing is
 * cached between scenes), each on one solver handle per thread (setae_solver_set_scene), on 1 and
 * on 2 threads (pthreads), for the direct unloading (the default: no IDA on the closed-form
 * Schapery unloading) and for IDA (setae_solver_set_direct_unloading 0). Cost: the minimum over
 * repeats of the summed thread CPU time and of the wall time. Accuracy: t_inc, Q_pulloff,
 * t_pulloff and t_end against IDA at rtol 1e-12 (direct unloading off: an independent
 * integration) on every (K/NREF)-th scene, the largest relative difference.
 *
 * Usage: setae_throughput SRC_DIR OUT_CSV [K [REPEATS]]   (defaults 10000, 3)
 * CSV: engine,threads,ranks,scenes,repeats,wall_s,cpu_s,us_per_scene,scenes_per_s_per_core,
 *      scenes_per_s,speedup,err_t_inc,err_Q_pulloff,err_t_pulloff,err_t_end
 * ranks is 1 here; rows for 2 MPI ranks come from 'setae sweep' (validation/README.md).
 * Plot: gnuplot -e "csv='validation/throughput.csv'; out='validation/fig/throughput.png'"
 *       validation/bench/throughput.gp */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "setae/error.h"
#include "setae/io.h"
#include "setae/protocol.h"
#include "setae/scene.h"
#include "setae/solver.h"

#define NREF 100 /* scenes with a reference */

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double thread_cpu(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static const char *g_path; /* the scene file: each thread loads its own copy */
static double g_V0, g_dmax, g_thold;
static size_t g_K;

/* the k-th scene's retraction speed */
static double speed(size_t k) {
  return g_V0 * (0.5 + (g_K > 1 ? (double)k / (double)(g_K - 1) : 0.5));
}

/* sets scene sc to the k-th scene (its own protocol) */
static int scene_k(setae_scene *sc, size_t k) {
  setae_protocol *p = NULL;
  int st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, g_dmax, g_thold,
                                                   speed(k), &p);
  if (!st) st = setae_scene_set_protocol(sc, p);
  setae_protocol_free(&p);
  return st;
}

typedef struct {
  int direct, tid, nthreads;
  double cpu, sum; /* CPU seconds; sum of Q_pulloff (keeps the work observable) */
  size_t done;
  int status;
  setae_summary *out; /* NULL, or K summaries */
} job;

static void *worker(void *arg) {
  job *J = arg;
  setae_scene *sc = NULL;
  setae_solver *sv = NULL;
  char err[512];
  J->status = setae_scene_load(g_path, &sc, err, sizeof err);
  if (!J->status) J->status = setae_solver_create(sc, &sv);
  if (!J->status) J->status = setae_solver_set_rtol(sv, 1e-6);
  if (!J->status) J->status = setae_solver_set_summary_only(sv, 1);
  if (!J->status) J->status = setae_solver_set_direct_unloading(sv, J->direct);
  const double c0 = thread_cpu();
  for (size_t k = (size_t)J->tid; k < g_K && !J->status; k += (size_t)J->nthreads) {
    J->status = scene_k(sc, k);
    if (!J->status) J->status = setae_solver_set_scene(sv, sc);
    if (!J->status) J->status = setae_solver_run(sv);
    if (J->status) {
      fprintf(stderr, "scene %zu: %s\n", k, setae_solver_message(sv));
      break;
    }
    const setae_summary *S = setae_solver_summary(sv);
    J->sum += S->Q_pulloff;
    if (J->out) J->out[k] = *S;
    J->done++;
  }
  J->cpu = thread_cpu() - c0;
  setae_solver_free(&sv);
  setae_scene_free(&sc);
  return NULL;
}

/* one timed sweep: wall and summed CPU seconds; 0 on success */
static int sweep(int direct, int nthreads, double *wall, double *cpu, setae_summary *out) {
  job J[2];
  pthread_t th[2];
  const double w0 = wall_now();
  for (int t = 0; t < nthreads; t++) {
    J[t] = (job){.direct = direct, .tid = t, .nthreads = nthreads, .out = out};
    if (pthread_create(&th[t], NULL, worker, &J[t])) return 1;
  }
  int bad = 0;
  *cpu = 0;
  for (int t = 0; t < nthreads; t++) {
    pthread_join(th[t], NULL);
    bad |= J[t].status != 0;
    *cpu += J[t].cpu;
  }
  *wall = wall_now() - w0;
  return bad;
}

static double relerr(double a, double b) {
  if (isnan(a) && isnan(b)) return 0;
  return fabs(a - b) / fabs(b);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: setae_throughput SRC_DIR OUT_CSV [K [REPEATS]]\n");
    return 2;
  }
  g_K = argc > 3 ? (size_t)strtoul(argv[3], NULL, 10) : 10000;
  const int repeats = argc > 4 ? atoi(argv[4]) : 3;
  if (g_K < NREF || repeats < 1) {
    fprintf(stderr, "setae_throughput: K >= %d and REPEATS >= 1\n", NREF);
    return 2;
  }
  char path[1024], err[512];
  snprintf(path, sizeof path, "%s/models/schapery_standard_solid.ini", argv[1]);
  setae_scene *base = NULL;
  if (setae_scene_load(path, &base, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  const setae_protocol *p0 = setae_scene_protocol(base);
  g_V0 = setae_protocol_retract_speed(p0);
  g_dmax = setae_protocol_knot_values(p0)[0];
  g_thold = setae_protocol_t_unload(p0);
  g_path = path;
  /* the reference: IDA at rtol 1e-12 on every (K/NREF)-th scene */
  fprintf(stderr, "reference: IDA at rtol 1e-12 on %d of %zu scenes (V = %g .. %g)\n", NREF, g_K,
          speed(0), speed(g_K - 1));
  setae_summary *ref = calloc(NREF, sizeof *ref);
  setae_summary *got = calloc(g_K, sizeof *got);
  if (!ref || !got) return 2;
  setae_scene *sc = base;
  setae_solver *sv = NULL;
  int st = setae_solver_create(sc, &sv);
  if (!st) st = setae_solver_set_rtol(sv, 1e-12);
  if (!st) st = setae_solver_set_summary_only(sv, 1);
  if (!st) st = setae_solver_set_direct_unloading(sv, 0);
  for (size_t j = 0; j < NREF && !st; j++) {
    st = scene_k(sc, j * (g_K / NREF));
    if (!st) st = setae_solver_set_scene(sv, sc);
    if (!st) st = setae_solver_run(sv);
    if (!st) ref[j] = *setae_solver_summary(sv);
  }
  if (st) {
    fprintf(stderr, "reference run failed: %s\n", sv ? setae_solver_message(sv) : "");
    return 1;
  }
  setae_solver_free(&sv);
  FILE *f = fopen(argv[2], "w");
  if (!f) {
    fprintf(stderr, "cannot write %s\n", argv[2]);
    return 2;
  }
  fprintf(f, "engine,threads,ranks,scenes,repeats,wall_s,cpu_s,us_per_scene,"
             "scenes_per_s_per_core,scenes_per_s,speedup,err_t_inc,err_Q_pulloff,"
             "err_t_pulloff,err_t_end\n");
  for (int direct = 1; direct >= 0; direct--) {
    const char *name = direct ? "direct" : "ida";
    double wall1 = NAN;
    for (int nt = 1; nt <= 2; nt++) {
      double wbest = INFINITY, cbest = INFINITY;
      for (int r = 0; r < repeats; r++) {
        double w, c;
        if (sweep(direct, nt, &w, &c, got)) {
          fprintf(stderr, "%s: a run failed\n", name);
          return 1;
        }
        wbest = fmin(wbest, w);
        cbest = fmin(cbest, c);
        fprintf(stderr, "%-6s %d thread%s, repeat %d/%d: %.3f s wall, %.3f s CPU, %.2f us/scene\n",
                name, nt, nt > 1 ? "s" : " ", r + 1, repeats, w, c, 1e6 * c / (double)g_K);
      }
      if (nt == 1) wall1 = wbest;
      double e[4] = {0, 0, 0, 0};
      for (size_t j = 0; j < NREF; j++) {
        const setae_summary *A = &got[j * (g_K / NREF)], *B = &ref[j];
        e[0] = fmax(e[0], relerr(A->t_inc, B->t_inc));
        e[1] = fmax(e[1], relerr(A->Q_pulloff, B->Q_pulloff));
        e[2] = fmax(e[2], relerr(A->t_pulloff, B->t_pulloff));
        e[3] = fmax(e[3], relerr(A->t_end, B->t_end));
      }
      for (int q = 0; q < 4; q++)
        if (!isfinite(e[q])) {
          fprintf(stderr, "%s: a summary value is not finite\n", name);
          return 1;
        }
      fprintf(f, "%s,%d,1,%zu,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.3g,%.3g,%.3g,%.3g\n", name, nt,
              g_K, repeats, wbest, cbest, 1e6 * cbest / (double)g_K, (double)g_K / cbest,
              (double)g_K / wbest, wall1 / wbest, e[0], e[1], e[2], e[3]);
      fprintf(stderr, "%-6s %d thread%s: %.2f us/scene, %.0f scenes/s per core, %.0f scenes/s, "
                      "speedup %.2f; errors t_inc %.1e Q_off %.1e t_off %.1e t_end %.1e\n",
              name, nt, nt > 1 ? "s" : " ", 1e6 * cbest / (double)g_K, (double)g_K / cbest,
              (double)g_K / wbest, wall1 / wbest, e[0], e[1], e[2], e[3]);
    }
  }
  free(ref);
  free(got);
  setae_scene_free(&base);
  if (fclose(f)) {
    fprintf(stderr, "cannot write %s\n", argv[2]);
    return 2;
  }
  return 0;
}
