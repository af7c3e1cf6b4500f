/* grid.h (issue 21): the output grids. Time k of n equally spaced times on [t0, t1] is
 * t0 + k dt with dt = (t1 - t0)/(n - 1) taken exactly: the double nearest to it, computed from k
 * and the ends (never by adding dt up, never through a rounded dt), so a grid of dt = 0.05
 * writes 9.95, not 9.950000000000001, and time n - 1 is t1 itself. Private to src/lib. */
#ifndef SETAE_GRID_H
#define SETAE_GRID_H

#include <math.h>
#include <stddef.h>

/* the exact residual k T - q N (k, N < 2^26 integers as doubles; T, q finite): p = k T rounded
 * and its error e = k T - p are exact (fma), q N - p is exact (a small multiple of ulp(q)) */
static inline double setae_grid_resid(double q, double N, double k, double T) {
  const double p = k * T, e = fma(k, T, -p);
  return fma(q, N, -p) - e;
}

/* t0 + k (t1 - t0)/(n - 1), rounded once (n >= 2, k <= n - 1) */
static inline double setae_grid_time(double t0, double t1, size_t k, size_t n) {
  if (n < 2 || k == 0) return t0;
  if (k >= n - 1) return t1;
  const double T = t1 - t0, N = (double)(n - 1), K = (double)k;
  double q = K * T / N; /* within an ulp or two of the nearest double; pick the nearest */
  double best = q, rb = fabs(setae_grid_resid(q, N, K, T));
  for (int step = 0; step < 2; step++) {
    const double c[2] = {nextafter(best, -INFINITY), nextafter(best, INFINITY)};
    for (int i = 0; i < 2; i++) {
      const double r = fabs(setae_grid_resid(c[i], N, K, T));
      if (r < rb) best = c[i], rb = r;
    }
  }
  return t0 + best; /* t0 = 0 for every grid of the engines: exact */
}

#endif
