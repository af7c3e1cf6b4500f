#define _POSIX_C_SOURCE 200809L
/* fbm_bursts.c: issue 20, the fibre-bundle check at N >= 1e5 (a program, not a test). Under
 * force control, independent pillars (backing none) under a flat plate share the load equally:
 * the fibre-bundle model. test_validation_strength shows, at N = 1024 on 6 seeds, that the
 * engine's bursts (the drops of n_attached) are exactly the gaps between the records of
 * F_k = (N - k + 1) x_(k) (x_(k) the k-th weakest strength): 618 bursts, none different. A
 * run of the engine at N = 1e6 takes hours (every burst is an event, O(N) each), so this
 * program takes the strengths from setae itself (a Weibull sample of modulus m drawn by the
 * problem set-up, read back through the pillar rows at t = 0 of a run stopped at once) and
 * applies that exact burst rule to them. Hemmer and Hansen (1992): D(Delta)/N ~ Delta^(-5/2).
 * Writes BURSTS.csv (size, count, D/N per unit size in logarithmic bins) and prints the fitted
 * slope of log D against log Delta over 10 <= Delta <= 1000 on stderr and in the CSV's last
 * row. Usage: setae_fbm_bursts BURSTS.csv [NX = 1000] [M = 5] [SEED = 1] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"

static const char *SCENE =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
    "lattice = square\nbacking = none\npatch = rectangle\nnx = %ld\nny = %ld\n"
    "[punch]\nshape = flat\nradius_p = 1e9\n"
    "[protocol]\ntype = step-hold-retract\ndelta_max = 0.2\nt_hold = 1\nV = 0.02\n"
    "[adhesion]\nlaw = pc\nP_c = 1\nstrength = weibull\nm = %.17g\nseed = %lu\n"
    "[output]\nn = 2\nt_stop = 1e-9\n";

static int dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s BURSTS.csv [NX] [M] [SEED]\n", argv[0]);
    return 2;
  }
  long nx = argc > 2 ? atol(argv[2]) : 1000;
  double m = argc > 3 ? atof(argv[3]) : 5;
  unsigned long seed = argc > 4 ? strtoul(argv[4], NULL, 10) : 1;
  char path[] = "/tmp/setae_fbm_XXXXXX";
  int fd = mkstemp(path);
  FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
  if (!f) return 2;
  fprintf(f, SCENE, nx, nx, m, seed);
  fclose(f);
  setae_scene *sc = NULL;
  char err[600];
  int st = setae_scene_load(path, &sc, err, sizeof err);
  unlink(path);
  if (st != SETAE_OK) {
    fprintf(stderr, "fbm_bursts: %s\n", err);
    return 2;
  }
  fprintf(stderr, "fbm_bursts: N = %ld, Weibull m = %g, seed %lu: drawing the strengths ...\n",
          nx * nx, m, seed);
  setae_discrete *d = NULL;
  const double t0[1] = {0};
  if ((st = setae_discrete_create(sc, &d, err, sizeof err)) != SETAE_OK ||
      (st = setae_discrete_set_pillar_times(d, 1, t0)) != SETAE_OK ||
      (st = setae_discrete_run(d)) != SETAE_OK) {
    fprintf(stderr, "fbm_bursts: %s\n", d ? setae_discrete_message(d) : err);
    return 3;
  }
  size_t n = setae_discrete_npillar_rows(d);
  const setae_pillar_row *pr = setae_discrete_pillar_rows(d);
  double *x = malloc(n * sizeof *x);
  size_t *cnt = calloc(n + 2, sizeof *cnt);
  if (!x || !cnt) return 2;
  for (size_t k = 0; k < n; k++) x[k] = pr[k].strength;
  setae_discrete_free(&d);
  setae_scene_free(&sc);
  qsort(x, n, sizeof *x, dcmp);
  /* records of F_k = (N - k) x_(k) (0-based k): a burst is the gap between two records */
  double rec = -1;
  size_t krec = 0, nb = 0;
  for (size_t k = 0; k < n; k++) {
    double F = (double)(n - k) * x[k];
    if (F > rec) {
      if (k > 0) {
        cnt[k - krec]++;
        nb++;
      }
      rec = F;
      krec = k;
    }
  }
  cnt[n - krec]++; /* the last burst: the whole remainder breaks */
  nb++;
  FILE *out = fopen(argv[1], "w");
  if (!out) return 2;
  fprintf(out, "size_lo,size_hi,bursts,D_per_N_per_size\n");
  /* logarithmic bins of ratio 10^0.1; least squares of log D against log Delta on 10..1000 */
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int np = 0;
  for (double lo = 1; lo <= (double)n; lo = ceil(lo * 1.2589254117941673)) {
    double hi = ceil(lo * 1.2589254117941673) - 1;
    size_t c = 0;
    for (size_t s = (size_t)lo; s <= (size_t)hi && s <= n; s++) c += cnt[s];
    if (!c) continue;
    double Dn = (double)c / (double)n / (hi - lo + 1), mid = sqrt(lo * hi);
    fprintf(out, "%.0f,%.0f,%zu,%.10g\n", lo, hi, c, Dn);
    if (lo >= 10 && hi <= 1000) {
      double X = log(mid), Y = log(Dn);
      sx += X, sy += Y, sxx += X * X, sxy += X * Y;
      np++;
    }
  }
  double slope = (np * sxy - sx * sy) / (np * sxx - sx * sx);
  fprintf(out, "# slope over 10..1000: %.4f (%d bins, %zu bursts; Hemmer-Hansen -2.5)\n", slope,
          np, nb);
  fclose(out);
  fprintf(stderr, "fbm_bursts: %zu bursts; log-log slope of D(Delta) over 10..1000: %.4f "
                  "(%d bins; Hemmer-Hansen: -5/2)\n", nb, slope, np);
  free(x);
  free(cnt);
  return 0;
}
