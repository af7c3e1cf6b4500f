#define _POSIX_C_SOURCE 200809L
/* discrete_avalanche.c: issue 20, "avalanches as data" (the study the paper's Section 6 asks for):
 * a flat rheometer plate (radius_p far larger than the sample) on a square nx x nx sample of
 * pillars ([foundation] patch = rectangle) on an elastic half-space, law pc, standard solid,
 * step-hold-retract under displacement control. For N = nx^2 = 100, 1024, 10^4: the avalanche
 * sizes (setae_discrete_avalanches) and the pull-off force, for each strength statistics of the
 * table below. A program, not a test:
 *   build/validation/bench/setae_discrete_avalanche validation/discrete_avalanche.csv \
 *     validation/discrete_avalanche_sizes.csv, then
 *   gnuplot -e "sum='validation/discrete_avalanche.csv'; sizes='validation/discrete_avalanche_sizes.csv'; out='validation/fig/discrete_avalanche.png'" \
 *     validation/bench/discrete_avalanche.gp
 * argv[1]: one row per (strength, N): strength,N,nx,Q_pulloff,q_pulloff (= Q_pulloff/(N P_c)),
 * t_pulloff,events,largest,final_size,n_contact_max,wall_s; argv[2]: strength,N,size,count (the
 * size distribution). Progress on stderr. An optional argv[3] caps nx (e.g. 32: a quick run). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"

static const double PC = 0.02; /* the strength scale P_c [force] */

/* The strength statistics: a name and the lines they add to [adhesion]. */
typedef struct {
  const char *name, *lines;
} strength;

static const strength STRENGTHS[] = {
    {"uniform", ""},
    /* Weibull strengths ([adhesion] strength = weibull: P_c times a Weibull sample of scale 1
     * and modulus m, one seed) */
    {"weibull_m2", "strength = weibull\nm = 2\nseed = 1\n"},
    {"weibull_m5", "strength = weibull\nm = 5\nseed = 1\n"},
    {"weibull_m20", "strength = weibull\nm = 20\nseed = 1\n"},
};

static const char *SCENE =
    "[material]\nmodel = standard-solid\nrho = 0.5\ntau = 1\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 4\n"
    "lattice = square\nbacking = halfspace\npatch = rectangle\nnx = %ld\nny = %ld\n"
    "[punch]\nshape = flat\nradius_p = 100000\n"
    "[protocol]\ntype = step-hold-retract\ndelta_max = 0.2\nt_hold = 1\nV = 0.02\n"
    "[adhesion]\nlaw = pc\nP_c = %.17g\n%s"
    "[output]\nn = 11\n";

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int size_cmp(const void *a, const void *b) {
  size_t x = *(const size_t *)a, y = *(const size_t *)b;
  return x < y ? -1 : x > y;
}

/* The scene of an nx x nx sample with the strength lines, through a temporary file (the public
 * reader, so a new [adhesion] key needs no new setter here). NULL on failure (said). */
static setae_scene *make_scene(long nx, const char *lines) {
  char path[] = "/tmp/setae_avalanche_XXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) {
    perror("mkstemp");
    return NULL;
  }
  FILE *f = fdopen(fd, "w");
  if (!f) {
    close(fd);
    unlink(path);
    return NULL;
  }
  fprintf(f, SCENE, nx, nx, PC, lines);
  fclose(f);
  setae_scene *sc = NULL;
  char err[600];
  if (setae_scene_load(path, &sc, err, sizeof err) != SETAE_OK) {
    fprintf(stderr, "discrete_avalanche: %s\n", err);
    sc = NULL;
  }
  unlink(path);
  return sc;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s SUMMARY.csv SIZES.csv [NX_MAX]\n", argv[0]);
    return 2;
  }
  long nx_max = argc > 3 ? atol(argv[3]) : 100;
  FILE *fs = fopen(argv[1], "w"), *fz = fopen(argv[2], "w");
  if (!fs || !fz) {
    perror("discrete_avalanche: output");
    return 2;
  }
  fprintf(fs, "strength,N,nx,Q_pulloff,q_pulloff,t_pulloff,events,largest,final_size,"
              "n_contact_max,wall_s\n");
  fprintf(fz, "strength,N,size,count\n");
  static const long NX[] = {10, 32, 100};
  for (size_t s = 0; s < sizeof STRENGTHS / sizeof STRENGTHS[0]; s++)
    for (size_t k = 0; k < sizeof NX / sizeof NX[0] && NX[k] <= nx_max; k++) {
      long nx = NX[k];
      setae_scene *sc = make_scene(nx, STRENGTHS[s].lines);
      if (!sc) return 1;
      setae_discrete *d = NULL;
      char msg[600] = "";
      int st = setae_discrete_create(sc, &d, msg, sizeof msg);
      double t0 = now();
      if (!st) st = setae_discrete_set_rtol(d, 1e-8);
      if (!st) st = setae_discrete_run(d);
      double wall = now() - t0;
      if (st) {
        fprintf(stderr, "discrete_avalanche: %s, nx = %ld: %s\n", STRENGTHS[s].name, nx,
                d ? setae_discrete_message(d) : msg);
        return 1;
      }
      const setae_discrete_summary *S = setae_discrete_get_summary(d);
      size_t nav = 0, N = S->n_pillars;
      const setae_discrete_avalanche *av = setae_discrete_avalanches(d, &nav);
      size_t *z = malloc((nav ? nav : 1) * sizeof *z);
      if (!z) return 1;
      for (size_t j = 0; j < nav; j++) z[j] = av[j].size;
      qsort(z, nav, sizeof *z, size_cmp);
      for (size_t j = 0; j < nav;) {
        size_t e = j;
        while (e < nav && z[e] == z[j]) e++;
        fprintf(fz, "%s,%zu,%zu,%zu\n", STRENGTHS[s].name, N, z[j], e - j);
        j = e;
      }
      free(z);
      fprintf(fs, "%s,%zu,%ld,%.12g,%.12g,%.12g,%zu,%zu,%zu,%zu,%.3f\n", STRENGTHS[s].name, N,
              nx, S->Q_pulloff, S->Q_pulloff / ((double)N * PC), S->t_pulloff, nav,
              S->largest_avalanche, nav ? av[nav - 1].size : 0, S->n_contact_max, wall);
      fflush(fs);
      fflush(fz);
      fprintf(stderr, "%s N = %zu: %zu events, largest %zu (final %zu), Q_pulloff/(N P_c) = "
                      "%.4f, %.2f s\n", STRENGTHS[s].name, N, nav, S->largest_avalanche,
              nav ? av[nav - 1].size : 0, S->Q_pulloff / ((double)N * PC), wall);
      setae_discrete_free(&d);
      setae_scene_free(&sc);
    }
  fclose(fs);
  fclose(fz);
  return 0;
}
