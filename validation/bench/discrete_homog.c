#define _POSIX_C_SOURCE 200809L
/* discrete_homog.c: issue 10, check 1: the discrete array without backing converges to the
 * homogenized model as spacing/a -> 0. Scene: standard solid (rho = 0.5, tau = 1), E_inf* = 1,
 * nu = 0.5, b = 1, l = 4, square lattice of spacing s, backing none, sphere R, step-hold-retract
 * delta00 = 1, t_m = 10, V = 0.1, SLP dl_max = 0.5. The homogenized reference is the exact
 * Section 2 solution (setae/exact.h) with k_inf = E_inf* / (c0 s^2); a_m = sqrt(2 R delta00). R is
 * varied at fixed s, so that s/a_m = s/sqrt(2R) spans 0.5 .. 0.04 (the pillar geometry, hence c0,
 * stays fixed). Writes CSV (stdout or argv[1]): s_over_a, N_contact, t_inc, t_end, Q_off, their
 * homogenized values and relative errors, and the fitted orders on stderr. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/exact.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

int main(int argc, char **argv) {
  FILE *out = argc > 1 ? fopen(argv[1], "w") : stdout;
  if (!out) {
    fprintf(stderr, "discrete_homog: cannot open %s\n", argv[1]);
    return 2;
  }
  const double rho = 0.5, tau = 1, E = 1, nu = 0.5, b = 1, l = 4, s = 4;
  const double d00 = 1, tm = 10, V = 0.1, dl = 0.5;
  const double lf = 3.14159265358979323846 * b * b * (1 - nu * nu) / l, c0 = 1 / lf + 1 / (2 * b);
  fprintf(out, "s_over_a,n_contact,t_inc,t_end,Q_off,t_inc_h,t_end_h,Q_off_h,err_t_inc,err_t_end,"
               "err_Q_off,seconds\n");
  const double ratios[] = {0.5, 0.35, 0.25, 0.18, 0.125, 0.09, 0.0625, 0.045};
  for (size_t k = 0; k < sizeof ratios / sizeof ratios[0]; k++) {
    double a = s / ratios[k], R = a * a / (2 * d00);
    setae_scene *sc = NULL;
    setae_material *m = NULL;
    setae_protocol *p = NULL;
    int st = setae_scene_create(&sc);
    if (!st) st = setae_material_create_standard_solid(rho, tau, &m);
    if (!st) st = setae_protocol_create_step_hold_retract(SETAE_CONTROL_DISPLACEMENT, d00, tm, V, &p);
    if (!st) st = setae_scene_set_material(sc, m);
    setae_discrete_array da = {{E, nu, b, l, s, SETAE_LATTICE_SQUARE, NAN},
                               {SETAE_BACKING_NONE, NAN, nu}, a + s};
    if (!st) st = setae_scene_set_discrete(sc, &da);
    if (!st) st = setae_scene_set_sphere(sc, R);
    if (!st) st = setae_scene_set_protocol(sc, p);
    if (!st) st = setae_scene_set_adhesion_slp(sc, dl);
    if (!st) st = setae_scene_set_output(sc, 2, NAN);
    setae_discrete *d = NULL;
    char msg[400];
    if (!st) st = setae_discrete_create(sc, &d, msg, sizeof msg);
    if (!st) st = setae_discrete_set_method(d, SETAE_DISCRETE_IDA);
    if (!st) st = setae_discrete_set_rtol(d, 1e-10);
    if (!st) st = setae_discrete_set_output_times(d, 0, NULL);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    if (!st) st = setae_discrete_run(d);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    if (st) {
      fprintf(stderr, "s/a = %g: %s\n", ratios[k], d ? setae_discrete_message(d) : "set-up failed");
      return 1;
    }
    const setae_discrete_summary *S = setae_discrete_get_summary(d);
    double g = (1 - rho) / rho;
    setae_exact_winkler_slp ex = {1, &g, &tau, E / (c0 * s * s), R, d00, tm, V, dl};
    setae_exact_winkler_slp_events ev;
    char emsg[600];
    if (setae_exact_winkler_slp_solve_rtol(&ex, 1e-8, &ev, emsg, sizeof emsg) != SETAE_OK) {
      fprintf(stderr, "s/a = %g: the exact solution: %s\n", ratios[k], emsg); /* refused */
      return 1;
    }
    double sec = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    fprintf(out, "%.6g,%zu,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g,%.6e,%.6e,%.6e,%.3f\n", ratios[k],
            S->n_contact_max, S->t_inc, S->t_end, S->Q_pulloff, ev.t_inc, ev.t_end, ev.Q_pulloff,
            fabs(S->t_inc - ev.t_inc) / ev.t_inc, fabs(S->t_end - ev.t_end) / ev.t_end,
            fabs(S->Q_pulloff - ev.Q_pulloff) / fabs(ev.Q_pulloff), sec);
    fflush(out);
    fprintf(stderr, "s/a = %g: N_contact = %zu, %.2f s\n", ratios[k], S->n_contact_max, sec);
    setae_discrete_free(&d);
    setae_scene_free(&sc);
    setae_material_free(&m);
    setae_protocol_free(&p);
  }
  if (out != stdout) fclose(out);
  return 0;
}
