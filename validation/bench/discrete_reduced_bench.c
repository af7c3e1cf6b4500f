/* discrete_reduced_bench.c: the reduced engine (exact between events, issue 19) against the IDA
 * engine on the issue-10 speed scene (discrete_common.h: standard-solid Schapery, half-space,
 * sphere, step-hold-retract to full detachment; a program, not a test). For N = 1e3, 1e4, 1e5
 * (and up to N_MAX): reduced with warm-started PCG (SETAE_DISCRETE_WARM_START), reduced cold (the default),
 * and IDA while its projected time stays under the cap. One run each (the machine is shared:
 * cpu_s is the process CPU time, wall_s includes waiting for a core); maxrss_mb is the process's
 * peak resident set so far (a bound for the run). Progress on stderr.
 * Every run but "cold+wisdom" starts with FFTW's wisdom forgotten (fftw_forget_wisdom), so it
 * pays its own FFT planning (FFTW_MEASURE), as a single 'setae run' does; "cold+wisdom" repeats
 * the cold run with the plans it measured, as a run with --fft-wisdom FILE after the first. FFT_THREADS (default 1) goes to
 * setae_discrete_fft_threads.
 * Usage: setae_discrete_reduced_bench [CSV] [N_MAX = 1e5] [CAP_S = 120] [P_C = 0.3]
 *   [FFT_THREADS = 1]; then
 *   gnuplot -e "csv='validation/discrete_reduced.csv'; out='validation/fig/discrete_reduced.png'" \
 *     validation/bench/discrete_reduced.gp */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include <fftw3.h>

#include "discrete_common.h"
#include "setae/error.h"

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  double nmax = argc > 2 ? atof(argv[2]) : 1e5, cap = argc > 3 ? atof(argv[3]) : 120;
  double Pc = argc > 4 ? atof(argv[4]) : 0.3;
  int threads = argc > 5 ? atoi(argv[5]) : 1;
  if (!out) return 2;
  if (setae_discrete_fft_threads(threads) != SETAE_OK) return 2;
  fprintf(out, "N,method,start,fft_threads,wall_s,cpu_s,maxrss_mb,steps,set_changes,avalanche_rounds,"
               "lin_solves,krylov_iters,products,krylov_per_set,products_per_set,"
               "detach_events,largest_avalanche,n_contact_max,Q_pulloff,t_inc,t_end,status\n");
  fflush(out);
  const double ns[] = {1e3, 1e4, 1e5, 1e6};
  double ida_last_n = 0, ida_last_s = 0;
  for (size_t k = 0; k < sizeof ns / sizeof ns[0] && ns[k] <= nmax * 1.0001; k++) {
    double radius = db_radius_for_n(ns[k]), R = db_sphere_for_radius(radius);
    setae_scene *sc =
        db_make_scene(SETAE_BACKING_HALFSPACE, NAN, radius, R, SETAE_ADHESION_SCHAPERY, Pc);
    if (!sc) return 2;
    /* 0: warm PCG starts, 1: cold (the default), 2: cold again with the FFT plans of 1 kept
     * (FFTW's wisdom in memory: what --fft-wisdom FILE gives a second run), 3: IDA */
    for (int variant = 0; variant < 4; variant++) {
      setae_discrete_method m = variant < 3 ? SETAE_DISCRETE_REDUCED : SETAE_DISCRETE_IDA;
      const char *start = variant == 0   ? "warm"
                          : variant == 1 ? "cold"
                          : variant == 2 ? "cold+wisdom"
                                         : "-";
      if (variant == 0 && ns[k] > 1e4) continue; /* warm only where it is quick */
      if (variant == 3 && ida_last_n > 0 && ida_last_s * pow(ns[k] / ida_last_n, 1.3) > cap) {
        fprintf(out, "%.0f,ida,-,%d,,,,,,,,,,,,,,,,,,\"skipped: projected %.0f s > cap %.0f s\"\n",
                ns[k], threads, ida_last_s * pow(ns[k] / ida_last_n, 1.3), cap);
        fflush(out);
        continue;
      }
      if (variant == 0) setenv("SETAE_DISCRETE_WARM_START", "1", 1);
      else unsetenv("SETAE_DISCRETE_WARM_START");
      db_opts o = {m, SETAE_DISCRETE_LINALG_AUTO, 1e-6, 0, 0, NULL, 0, NULL};
      setae_discrete *d = NULL;
      double w;
      char msg[400];
      fprintf(stderr, "N ~ %.0f %s %s ...", ns[k], db_method_name(m), start);
      if (variant != 2) fftw_forget_wisdom();
      clock_t c0 = clock();
      int st = db_run(sc, &o, &d, &w, msg, sizeof msg);
      double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
      struct rusage ru;
      getrusage(RUSAGE_SELF, &ru);
      if (st != SETAE_OK) {
        fprintf(stderr, " %s: %s\n", setae_strerror(st), msg);
        for (char *c = msg; *c; c++)
          if (*c == '"') *c = '\'';
        fprintf(out, "%.0f,%s,%s,%d,,,,,,,,,,,,,,,,,,\"%s: %s\"\n", ns[k], db_method_name(m), start, threads,
                setae_strerror(st), msg);
        fflush(out);
        continue;
      }
      const setae_discrete_summary *S = setae_discrete_get_summary(d);
      double sets = S->set_changes > 0 ? (double)S->set_changes : (double)S->restarts + 1;
      fprintf(stderr,
              " N = %zu, %.3f s wall, %.3f s cpu, %ld steps (%ld rejected, %ld samples, %ld "
              "advances), %ld solves, Q_off %.10g\n",
              S->n_pillars, w, cpu, S->steps, S->err_test_fails, S->root_evals, S->residual_evals,
              S->lin_solves, S->Q_pulloff);
      fprintf(out, "%zu,%s,%s,%d,%.4f,%.4f,%.1f,%ld,%ld,%ld,%ld,%ld,%ld,%.2f,%.2f,%zu,%zu,%zu,%.12g,%.12g,"
                   "%.12g,ok\n",
              S->n_pillars, db_method_name(m), start, threads, w, cpu, (double)ru.ru_maxrss / 1024.0,
              S->steps, S->set_changes, S->avalanche_rounds, S->lin_solves, S->krylov_iters,
              S->products, (double)S->krylov_iters / sets, (double)S->products / sets,
              S->detach_events, S->largest_avalanche, S->n_contact_max, S->Q_pulloff, S->t_inc,
              S->t_end);
      fflush(out);
      if (m == SETAE_DISCRETE_IDA) {
        ida_last_n = ns[k];
        ida_last_s = w;
      }
      setae_discrete_free(&d);
    }
    unsetenv("SETAE_DISCRETE_WARM_START");
    setae_scene_free(&sc);
  }
  if (out != stdout) fclose(out);
  return 0;
}
