/* scene_fit.c: 'setae fit', scene parameters fitted to a measured force curve (setae/fit.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "setae/scene.h"

static const char *usage_fit =
    "usage: setae fit SCENE DATA.csv --vary KEY[,KEY...] [--start V[,V...]] [--rtol X]\n"
    "\n"
    "Fits the scene's parameters KEY to the force curve in DATA.csv (header 't,Q', one row per\n"
    "point, '#' lines and blank lines ignored) by nonlinear least squares on the relative\n"
    "residuals (Q_model - Q)/max|Q| (trust region, finite-difference Jacobian, one homogenized\n"
    "run per evaluation, parameters in log so they stay positive). Keys: adhesion.p_c,\n"
    "adhesion.dl_max, foundation.k_inf, material.rho, material.tau (standard solid),\n"
    "protocol.t_hold, protocol.V (step-hold-retract).\n"
    "\n"
    "  --vary KEYS    the parameters to fit (comma-separated, at most 7; required)\n"
    "  --start VALUES their start values (default: the scene's own)\n"
    "  --rtol X       the solver's relative tolerance per run (default 1e-10)\n"
    "\n"
    "Prints 'key = value' lines: each estimate, its standard error (KEY.se, from the\n"
    "covariance scaled by the residual variance), the correlations (corr.KEY1.KEY2), the\n"
    "residual RMS, the runs used and the status. Exit status 2 for bad input, 3 if the fit\n"
    "failed or did not converge.\n";

/* Splits list at commas into at most max pieces (list is modified); the count, or 0 */
static size_t split(char *list, char *out[], size_t max) {
  size_t k = 0;
  for (char *p = list; p; k++) {
    if (k == max) return 0;
    out[k] = p;
    p = strchr(p, ',');
    if (p) *p++ = 0;
    if (!*out[k]) return 0;
  }
  return k;
}

int cli_fit(int argc, char **argv) {
  char b[1024], err[512];
  const char *pos[2] = {NULL, NULL}, *vary = NULL, *start_s = NULL;
  double rtol = 0;
  size_t npos = 0;
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
      fputs(usage_fit, stdout);
      return 0;
    }
    if (!strcmp(o, "--vary") || !strcmp(o, "--start") || !strcmp(o, "--rtol")) {
      if (!val) {
        fprintf(stderr, "setae fit: %s needs a value (see 'setae fit --help')\n", o);
        return EXIT_INPUT;
      }
      i++;
      if (!strcmp(o, "--vary")) vary = val;
      else if (!strcmp(o, "--start")) start_s = val;
      else if (setae_parse_number(val, &rtol) != SETAE_NUMBER_OK || !(rtol >= 1e-14) ||
               !(rtol <= 1e-2)) {
        fprintf(stderr, "setae fit: --rtol: expected a number in [1e-14, 1e-2], got '%s'\n",
                ESC(b, val));
        return EXIT_INPUT;
      }
    } else if (o[0] == '-' && o[1]) {
      fprintf(stderr, "setae fit: unknown option '%s' (see 'setae fit --help')\n", ESC(b, o));
      return EXIT_INPUT;
    } else if (npos < 2) {
      pos[npos++] = o;
    } else {
      fprintf(stderr, "setae fit: unexpected argument '%s'\n", ESC(b, o));
      return EXIT_INPUT;
    }
  }
  if (npos != 2 || !vary) {
    fprintf(stderr, "setae fit: expected SCENE DATA.csv --vary KEY[,KEY...] "
                    "(see 'setae fit --help')\n");
    return EXIT_INPUT;
  }
  char vbuf[512], sbuf[512];
  char *keys[SETAE_SCENE_FIT_MAX], *starts[SETAE_SCENE_FIT_MAX];
  if (strlen(vary) >= sizeof vbuf || (start_s && strlen(start_s) >= sizeof sbuf)) {
    fprintf(stderr, "setae fit: --vary or --start too long\n");
    return EXIT_INPUT;
  }
  strcpy(vbuf, vary);
  size_t p = split(vbuf, keys, SETAE_SCENE_FIT_MAX);
  if (!p) {
    fprintf(stderr, "setae fit: --vary: expected 1 to %d comma-separated keys, got '%s'\n",
            SETAE_SCENE_FIT_MAX, ESC(b, vary));
    return EXIT_INPUT;
  }
  setae_scene *sc = NULL;
  int st = setae_scene_load(pos[0], &sc, err, sizeof err);
  if (st != SETAE_OK) {
    cli_report("setae fit", err);
    return EXIT_INPUT;
  }
  double start[SETAE_SCENE_FIT_MAX];
  for (size_t j = 0; j < p; j++) {
    if (setae_scene_get_param(sc, keys[j], &start[j], err, sizeof err) != SETAE_OK) {
      cli_report("setae fit: --vary", err);
      setae_scene_free(&sc);
      return EXIT_INPUT;
    }
  }
  if (start_s) {
    strcpy(sbuf, start_s);
    size_t ns = split(sbuf, starts, SETAE_SCENE_FIT_MAX);
    for (size_t j = 0; j < ns && ns == p; j++)
      if (setae_parse_number(starts[j], &start[j]) != SETAE_NUMBER_OK || !(start[j] > 0)) ns = 0;
    if (ns != p) {
      fprintf(stderr, "setae fit: --start: expected %zu positive numbers, got '%s'\n", p,
              ESC(b, start_s));
      setae_scene_free(&sc);
      return EXIT_INPUT;
    }
  }
  size_t n = 0;
  double *t = NULL, *Q = NULL;
  st = setae_fit_curve_load(pos[1], &n, &t, &Q, err, sizeof err);
  if (st != SETAE_OK) {
    cli_report("setae fit", err);
    setae_scene_free(&sc);
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  setae_scene_fit_options opt = {0};
  opt.rtol = rtol;
  setae_scene_fit_result r;
  st = setae_fit_scene(sc, n, t, Q, p, (const char *const *)keys, start, &opt, &r);
  free(t);
  free(Q);
  setae_scene_free(&sc);
  if (st != SETAE_OK) {
    cli_report("setae fit", r.message);
    return st == SETAE_ERR_INVALID ? EXIT_INPUT : EXIT_SOLVER;
  }
  for (size_t j = 0; j < p; j++) printf("%s = %.10g\n", keys[j], r.estimate[j]);
  for (size_t j = 0; j < p; j++) printf("%s.se = %.4g\n", keys[j], r.se[j]);
  for (size_t i = 0; i < p; i++)
    for (size_t j = i + 1; j < p; j++)
      printf("corr.%s.%s = %.4f\n", keys[i], keys[j], r.corr[i * p + j]);
  for (size_t j = 0; j < p; j++)
    if (r.singular[j]) printf("%s.identifiable = no\n", keys[j]);
  printf("points = %zu\nrms = %.4g\nrms_relative = %.4g\nruns = %zu\nfailed_runs = %zu\n"
         "iterations = %zu\nstatus = %s\n",
         n, r.rms, r.rms_scaled, r.runs, r.failed_runs, r.iterations, r.message);
  return r.converged ? 0 : EXIT_SOLVER;
}
