/* toeplitz_bench.c: cost of the lattice product y = C x (setae/toeplitz.h) against the number of
 * pillars N, FFT (FFTW_ESTIMATE and FFTW_MEASURE plans) and dense, one thread.
 *
 * Times are this thread's CPU time (CLOCK_THREAD_CPUTIME_ID). FFTW's wisdom is forgotten before
 * every plan, so that no plan inherits a faster algorithm that an earlier MEASURE plan found.
 * Patch: the square lattice, spacing 1, the circular patch of radius R = sqrt(N_target / pi);
 * kernel: the half-space 1/(pi d), self term 1 at (0, 0). Per N: plan time (one create), time per
 * product (the median of repeats after one warm-up product; repeats fill >= 0.3 s, 5 to 1001),
 * for the FFT path at every N and for the dense path up to SETAE_TOEPLITZ_DENSE_MAX; where both
 * run, the max-norm relative difference of their products for one random x.
 * Writes CSV: n_target,N,R,P,Q,fft_plan_s,fft_apply_s,fftm_plan_s,fftm_apply_s,dense_plan_s,
 * dense_apply_s,rel_diff (empty where not run); progress on stderr.
 * Usage: setae_toeplitz_bench OUT_CSV [N_MAX (default 4e6)]
 * Chart: gnuplot -e "csv='validation/toeplitz.csv'; out='validation/fig/toeplitz.png'"
 *        validation/bench/toeplitz.gp */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <fftw3.h>

#include "setae/error.h"
#include "setae/toeplitz.h"

/* this thread's CPU time: the products are single-threaded, and CPU time is less disturbed than
 * wall time by other work on the machine */
static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int halfspace(long di, long dj, void *ctx, double *v) {
  (void)ctx;
  double d = sqrt((double)di * (double)di + (double)dj * (double)dj);
  *v = d == 0 ? 1.0 : 1.0 / (3.14159265358979323846 * d);
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* median seconds per product of p (after one warm-up product) */
static double time_apply(setae_toeplitz *p, const double *x, double *y) {
  setae_toeplitz_apply(p, x, y); /* warm-up: first touch of the work arrays */
  double t0 = now();
  setae_toeplitz_apply(p, x, y);
  double first = now() - t0;
  size_t reps = first > 0 ? (size_t)ceil(0.3 / first) : 1001;
  if (reps < 5) reps = 5;
  if (reps > 1001) reps = 1001;
  double *t = malloc(reps * sizeof *t);
  if (!t) return NAN;
  for (size_t r = 0; r < reps; r++) {
    t0 = now();
    setae_toeplitz_apply(p, x, y);
    t[r] = now() - t0;
  }
  qsort(t, reps, sizeof *t, cmp_double);
  double med = t[reps / 2];
  free(t);
  return med;
}

typedef struct {
  double plan, apply;
  size_t P, Q;
} timing;

/* plan and product times of one path; NAN, NAN when create fails */
static timing run(const setae_toeplitz_patch *pa, unsigned flags, const double *x, double *y) {
  timing tm = {NAN, NAN, 0, 0};
  setae_toeplitz *p = NULL;
  fftw_forget_wisdom(); /* each plan from scratch: no wisdom of an earlier plan of the same size */
  double t0 = now();
  int st = setae_toeplitz_create_fn(pa, halfspace, NULL, flags, &p);
  tm.plan = now() - t0;
  if (st != SETAE_OK) {
    fprintf(stderr, "  create (flags %u): %s\n", flags, setae_strerror(st));
    tm.plan = NAN;
    return tm;
  }
  setae_toeplitz_grid(p, &tm.P, &tm.Q);
  tm.apply = time_apply(p, x, y);
  setae_toeplitz_free(&p);
  return tm;
}

static void put(FILE *f, double v, const char *sep) {
  if (isnan(v))
    fprintf(f, "%s", sep);
  else
    fprintf(f, "%.6g%s", v, sep);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s OUT_CSV [N_MAX]\n", argv[0]);
    return 2;
  }
  double nmax = argc > 2 ? atof(argv[2]) : 4e6;
  FILE *f = fopen(argv[1], "w");
  if (!f) {
    perror(argv[1]);
    return 2;
  }
  fprintf(f, "n_target,N,R,P,Q,fft_plan_s,fft_apply_s,fftm_plan_s,fftm_apply_s,dense_plan_s,"
             "dense_apply_s,rel_diff\n");
  const double targets[] = {1e2, 1.5e2, 2e2, 3e2, 5e2, 1e3, 2e3, 5e3, 1e4, 1.6e4,
                            2e4, 5e4, 1e5, 2e5, 5e5, 1e6, 2e6, 4e6};
  double crossover = NAN;
  uint64_t s = 88172645463325252u;
  for (size_t t = 0; t < sizeof targets / sizeof *targets && targets[t] <= nmax; t++) {
    double R = sqrt(targets[t] / 3.14159265358979323846);
    long m = (long)floor(R); /* the box [-m, m]^2 holds the patch */
    size_t n = 0, cap = (size_t)((2 * m + 1) * (2 * m + 1));
    long *ii = malloc(cap * sizeof *ii), *jj = malloc(cap * sizeof *jj);
    double *x = malloc(cap * sizeof *x), *yf = malloc(cap * sizeof *yf),
           *yd = malloc(cap * sizeof *yd);
    if (!ii || !jj || !x || !yf || !yd) return 3;
    for (long i = -m; i <= m; i++)
      for (long j = -m; j <= m; j++)
        if ((double)(i * i + j * j) <= R * R) {
          ii[n] = i;
          jj[n] = j;
          s ^= s << 13; /* xorshift64: x in [-1, 1) */
          s ^= s >> 7;
          s ^= s << 17;
          x[n] = (double)(s >> 11) * 0x1.0p-52 - 1.0;
          n++;
        }
    setae_toeplitz_patch pa = {-m, m, -m, m, n, ii, jj};
    timing fe = run(&pa, 0, x, yf);
    size_t P = fe.P, Q = fe.Q;
    fprintf(stderr, "N = %zu (R = %.2f, grid %zu x %zu): FFT plan %.3g ms, product %.3g ms\n", n,
            R, P, Q, 1e3 * fe.plan, 1e3 * fe.apply);
    timing fm = run(&pa, SETAE_TOEPLITZ_MEASURE, x, yd);
    fprintf(stderr, "  FFTW_MEASURE: plan %.3g ms, product %.3g ms\n", 1e3 * fm.plan,
            1e3 * fm.apply);
    timing de = {NAN, NAN, 0, 0};
    double diff = NAN;
    if (n <= SETAE_TOEPLITZ_DENSE_MAX) {
      de = run(&pa, SETAE_TOEPLITZ_DENSE, x, yd);
      double e = 0, ymax = 0;
      for (size_t k = 0; k < n; k++) {
        e = fmax(e, fabs(yf[k] - yd[k]));
        ymax = fmax(ymax, fabs(yd[k]));
      }
      diff = e / ymax;
      fprintf(stderr, "  dense: build %.3g ms, product %.3g ms (%.0f MB); FFT/dense rel diff %.2e\n",
              1e3 * de.plan, 1e3 * de.apply, 8e-6 * (double)n * (double)n, diff);
      if (isnan(crossover) && fe.apply < de.apply) crossover = (double)n;
      if (!isnan(crossover) && fe.apply >= de.apply) crossover = NAN; /* lost again: later */
    }
    fprintf(f, "%g,%zu,%.6g,%zu,%zu,", targets[t], n, R, P, Q);
    put(f, fe.plan, ",");
    put(f, fe.apply, ",");
    put(f, fm.plan, ",");
    put(f, fm.apply, ",");
    put(f, de.plan, ",");
    put(f, de.apply, ",");
    put(f, diff, "\n");
    fflush(f);
    free(ii);
    free(jj);
    free(x);
    free(yf);
    free(yd);
  }
  fclose(f);
  if (!isnan(crossover))
    fprintf(stderr, "the FFT product is faster than the dense one from N = %.0f on\n", crossover);
  else
    fprintf(stderr, "no crossover within the dense sizes run\n");
  return 0;
}
