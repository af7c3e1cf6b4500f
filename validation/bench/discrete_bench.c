/* discrete_bench.c: cost of the discrete pillar-array engine against N (issue 10; a program, not
 * a test). The speed scene of discrete_common.h (standard solid, halfspace backing, sphere,
 * Schapery law with pillar critical force P_c, step-hold-retract to full detachment), the patch
 * radius r = s sqrt(N / pi) for N = 1e2, 3e2, 1e3, ... up to the largest N given, the sphere
 * R = (0.8 r)^2 / 2 (contact radius ~ 0.8 r). For each N and each method/linalg pair
 * (ida/dense, ida/fft, recurrence/dense, recurrence/fft): wall time (minimum of the repeats,
 * repeats only while a run takes under 5 s), the engine's counters, time per step, Q_pulloff,
 * t_inc, t_end. A pair is skipped (with a note in the CSV) for an N where its run is projected
 * over the time cap from its last two runs, dense above N_dense, and a method that returns
 * SETAE_ERR_UNSUPPORTED (the recurrence until it lands) is noted in the CSV for every N, so that
 * the program can be rerun unchanged once it lands. cpu_s is the process CPU time of the same
 * run (the machine is shared: wall_s includes waiting for a core).
 * Usage: setae_discrete_bench [CSV] [N_MAX = 1e4] [CAP_S = 180] [REPEATS = 3] [N_DENSE = 3000]
 *        [P_C = 0.3]. Progress on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "discrete_common.h"
#include "setae/error.h"

typedef struct {
  setae_discrete_method m;
  setae_discrete_linalg l;
  double last_n, last_s, prev_n, prev_s; /* the two last runs (for the projection) */
} pair;

/* The wall time projected at n from the pair's last two runs (slope >= 1 in log-log), or from
 * the last one with slope 1.5 (dense: 3). */
static double projected(const pair *p, double n) {
  if (!(p->last_n > 0)) return 0;
  double slope = p->l == SETAE_DISCRETE_LINALG_DENSE ? 3 : 1.5;
  if (p->prev_n > 0 && p->prev_s > 0 && p->last_s > 0.05) {
    double k = log(p->last_s / p->prev_s) / log(p->last_n / p->prev_n);
    if (isfinite(k)) slope = k > 1 ? k : 1;
  }
  return p->last_s * pow(n / p->last_n, slope);
}

static void csv_skip(FILE *out, double n_target, const pair *p, const char *why) {
  fprintf(out, "%.0f,,%s,%s,", n_target, db_method_name(p->m), db_linalg_name(p->l));
  for (int k = 0; k < 19; k++) fputc(',', out); /* radius .. residual_evals */
  fprintf(out, "\"%s\"\n", why);
  fflush(out);
}

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  double nmax = argc > 2 ? atof(argv[2]) : 1e4, cap = argc > 3 ? atof(argv[3]) : 180;
  int reps = argc > 4 ? atoi(argv[4]) : 3;
  double ndense = argc > 5 ? atof(argv[5]) : 3000, Pc = argc > 6 ? atof(argv[6]) : 0.3;
  if (!out || reps < 1) return 2;
  fprintf(out, "N_target,N,method,linalg,radius,R,wall_s,cpu_s,repeats,steps,restarts,products,"
               "krylov_iters,lin_solves,detach_events,largest_avalanche,n_contact_max,"
               "s_per_step,krylov_per_solve,Q_pulloff,t_inc,t_end,residual_evals,status\n");
  fflush(out);
  pair pairs[] = {{SETAE_DISCRETE_IDA, SETAE_DISCRETE_LINALG_DENSE, 0, 0, 0, 0},
                  {SETAE_DISCRETE_IDA, SETAE_DISCRETE_LINALG_FFT, 0, 0, 0, 0},
                  {SETAE_DISCRETE_RECURRENCE, SETAE_DISCRETE_LINALG_DENSE, 0, 0, 0, 0},
                  {SETAE_DISCRETE_RECURRENCE, SETAE_DISCRETE_LINALG_FFT, 0, 0, 0, 0}};
  const size_t npairs = sizeof pairs / sizeof pairs[0];
  const double ns[] = {1e2, 3e2, 1e3, 3e3, 1e4, 3e4, 1e5, 3e5, 1e6};
  for (size_t k = 0; k < sizeof ns / sizeof ns[0] && ns[k] <= nmax * 1.0001; k++) {
    double radius = db_radius_for_n(ns[k]), R = db_sphere_for_radius(radius);
    setae_scene *sc =
        db_make_scene(SETAE_BACKING_HALFSPACE, NAN, radius, R, SETAE_ADHESION_SCHAPERY, Pc);
    if (!sc) return 2;
    for (size_t q = 0; q < npairs; q++) {
      pair *p = &pairs[q];
      char why[600];
      if (p->l == SETAE_DISCRETE_LINALG_DENSE && ns[k] > ndense) {
        snprintf(why, sizeof why, "skipped: dense above N_dense = %.0f", ndense);
        csv_skip(out, ns[k], p, why);
        continue;
      }
      double proj = projected(p, ns[k]);
      if (proj > cap) {
        snprintf(why, sizeof why, "skipped: projected %.0f s > cap %.0f s", proj, cap);
        csv_skip(out, ns[k], p, why);
        fprintf(stderr, "N ~ %.0f %s/%s: %s\n", ns[k], db_method_name(p->m),
                db_linalg_name(p->l), why);
        continue;
      }
      db_opts o = {p->m, p->l, 1e-6, 0, 0, NULL, 0, NULL};
      double best = INFINITY, best_cpu = INFINITY;
      int done = 0, st = SETAE_OK;
      char msg[400];
      setae_discrete_summary S;
      memset(&S, 0, sizeof S);
      for (int r = 0; r < reps; r++) {
        setae_discrete *d = NULL;
        double w;
        fprintf(stderr, "N ~ %.0f %s/%s run %d ...", ns[k], db_method_name(p->m),
                db_linalg_name(p->l), r + 1);
        clock_t c0 = clock();
        st = db_run(sc, &o, &d, &w, msg, sizeof msg);
        double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
        if (st != SETAE_OK) {
          fprintf(stderr, " %s: %s\n", setae_strerror(st), msg);
          break;
        }
        S = *setae_discrete_get_summary(d);
        setae_discrete_free(&d);
        fprintf(stderr, " N = %zu, %.3f s, %ld steps\n", S.n_pillars, w, S.steps);
        if (w < best) best = w;
        if (cpu < best_cpu) best_cpu = cpu;
        done++;
        if (w > 5) break;
      }
      if (st == SETAE_ERR_UNSUPPORTED) {
        for (char *c = msg; *c; c++)
          if (*c == '"') *c = '\'';
        snprintf(why, sizeof why, "skipped: %s (SETAE_ERR_UNSUPPORTED)", msg);
        csv_skip(out, ns[k], p, why);
        continue;
      }
      if (st != SETAE_OK) {
        for (char *c = msg; *c; c++)
          if (*c == '"') *c = '\'';
        snprintf(why, sizeof why, "failed: %s", msg);
        csv_skip(out, ns[k], p, why);
        p->prev_n = p->last_n, p->prev_s = p->last_s;
        p->last_n = ns[k], p->last_s = 2 * cap; /* do not try larger */
        continue;
      }
      p->prev_n = p->last_n, p->prev_s = p->last_s;
      p->last_n = ns[k], p->last_s = best;
      double kps = S.lin_solves > 0 ? (double)S.krylov_iters / (double)S.lin_solves : NAN;
      fprintf(out,
              "%.0f,%zu,%s,%s,%.6g,%.6g,%.6g,%.6g,%d,%ld,%ld,%ld,%ld,%ld,%zu,%zu,%zu,%.6g,%.6g,"
              "%.12g,%.12g,%.12g,%ld,%s\n",
              ns[k], S.n_pillars, db_method_name(S.method), db_linalg_name(S.linalg), radius, R,
              best, best_cpu, done, S.steps, S.restarts, S.products, S.krylov_iters, S.lin_solves,
              S.detach_events, S.largest_avalanche, S.n_contact_max,
              S.steps > 0 ? best / (double)S.steps : NAN, kps, S.Q_pulloff, S.t_inc, S.t_end,
              S.residual_evals, S.detached ? "ok" : "\"not detached\"");
      fflush(out);
    }
    setae_scene_free(&sc);
  }
  if (out != stdout) fclose(out);
  return 0;
}
