/* cycles_bench.c: the cyclic steady state (issue 22), Anderson-accelerated fixed point (KINSOL
 * KIN_FP, depth 5) against plain cycling and Newton-Krylov (KIN_LINESEARCH, difference-quotient
 * J v), for t_rest/theta from 0.01 to 10: cycles of the engine needed, wall time, residual, the
 * steady pull-off. A program, not a test:
 *   build/validation/bench/setae_cycles_bench validation/cycles.csv
 *   gnuplot -e "csv='validation/cycles.csv'; out='validation/fig/cycles.png'" validation/bench/cycles.gp
 * The scene: models/discrete_cyclic.ini's sphere on a half-space-backed hexagonal array (61
 * pillars, law pc), with a slow material (tau = 20: the relaxation outlasts a cycle). Progress on
 * stderr. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, fdopen */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/lattice.h"
#include "setae/material.h"
#include "setae/scene.h"

static const char *scene_fmt =
    "[material]\nmodel = standard-solid\nrho = 0.3\ntau = %.17g\n"
    "[foundation]\ntype = discrete\nE_inf = 1\nnu = 0.5\nb = 1\nl = 4\nspacing = 3\n"
    "lattice = hexagonal\nbacking = halfspace\nradius = %.17g\n"
    "[punch]\nshape = sphere\nR = %.17g\n"
    "[protocol]\ntype = cyclic\ncycles = 1\ndelta_max = 0.8\nV = 0.5\nt_hold = 1\n"
    "t_rest = %.17g\n"
    "[adhesion]\nlaw = pc\nP_c = 0.05\n[output]\nn = 2\n";

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s OUT.csv\n", argv[0]);
    return 2;
  }
  FILE *out = fopen(argv[1], "w");
  if (!out) return 2;
  fprintf(out, "pillars,t_rest_over_theta,method,converged,status,cycles,restarts,seconds,"
               "residual,Q_pulloff\n");
  const double tau = 20, ratios[] = {0.01, 0.03, 0.1, 0.3, 1, 3, 10};
  const char *names[] = {"anderson", "plain", "newton"};
  const double radii[] = {12, 24}, Rs[] = {40, 160}; /* 61 and 241 pillars */
  for (size_t g = 0; g < 2; g++)
  for (size_t k = 0; k < sizeof ratios / sizeof ratios[0]; k++) {
    /* theta of the standard solid from the material itself */
    char text[2048];
    snprintf(text, sizeof text, scene_fmt, tau, radii[g], Rs[g], 1.0);
    setae_scene *s = NULL;
    char err[512];
    /* load through a temporary file (the public loader) */
    char path[] = "/tmp/setae_cycles_benchXXXXXX";
    int fd = mkstemp(path);
    if (fd < 0) return 2;
    FILE *f = fdopen(fd, "w");
    if (!f) return 2;
    fputs(text, f);
    fclose(f);
    if (setae_scene_load(path, &s, err, sizeof err)) {
      fprintf(stderr, "%s\n", err);
      return 2;
    }
    double theta = setae_material_theta(setae_scene_material(s))[0];
    setae_scene_free(&s);
    snprintf(text, sizeof text, scene_fmt, tau, radii[g], Rs[g], ratios[k] * theta);
    f = fopen(path, "w");
    if (!f) return 2;
    fputs(text, f);
    fclose(f);
    int st = setae_scene_load(path, &s, err, sizeof err);
    remove(path);
    if (st) {
      fprintf(stderr, "%s\n", err);
      return 2;
    }
    for (int m = 0; m < 3; m++) {
      setae_discrete *d = NULL;
      if (setae_discrete_create(s, &d, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
      }
      setae_steady_opts o;
      setae_steady_opts_default(&o);
      o.method = m == 0 ? SETAE_STEADY_ANDERSON : m == 1 ? SETAE_STEADY_PLAIN : SETAE_STEADY_NEWTON;
      o.max_cycles = 5000;
      setae_steady_result r;
      st = setae_discrete_steady_state(d, &o, &r);
      if (st) fprintf(stderr, "%s\n", setae_discrete_message(d));
      size_t np = 0;
      if (setae_discrete_sites(d)) np = setae_lattice_n(setae_discrete_sites(d));
      fprintf(out, "%zu,%.6g,%s,%d,%s,%ld,%ld,%.6g,%.3g,%.12g\n", np, ratios[k], names[m], r.converged,
              r.status, r.cycles, r.restarts, r.seconds, r.residual, r.cycle.Q_pulloff);
      fprintf(stderr, "N = %zu t_rest/theta = %-5g %-8s %s: %ld cycles, %ld restarts, %.3g s, residual %.2g, "
                      "Q_pulloff %.12g\n",
              np, ratios[k], names[m], r.converged ? "converged" : r.status, r.cycles, r.restarts,
              r.seconds, r.residual, r.cycle.Q_pulloff);
      setae_discrete_free(&d);
    }
    setae_scene_free(&s);
  }
  fclose(out);
  return 0;
}
