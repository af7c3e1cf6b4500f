/* scene_fit.c: 'setae fit', scene parameters fitted to measured force curves (setae/fit.h). */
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
    "usage: setae fit SCENE DATA.csv [SCENE2 DATA2.csv ...] --vary KEY[,KEY...]\n"
    "                 [--start V[,V...]] [--weights auto|scale|sigma|relative] [--rtol X]\n"
    "                 [--plot FIT.png] [-o|--out FITTED.ini[,FITTED2.ini...]] [--force]\n"
    "                 [--format text|json]\n"
    "       setae fit SCENE DATA.csv --x KEY --y SUMMARY_KEY --vary KEY[,KEY...] [--threads K]\n"
    "                 [...the options above]\n"
    "\n"
    "Fits the parameters KEY, shared by every pair, to the force curves: each DATA.csv was\n"
    "measured on its SCENE (for example the same scene at two retraction speeds). A curve is\n"
    "Q(t) (header 't,Q') or Q(delta) (header 'delta,Q', displacement control), optionally with\n"
    "a third column 'sigma' (the standard deviation of each Q). Nonlinear least squares on\n"
    "the weighted residuals (Q_model - Q)/w (trust region, finite-difference Jacobian, one\n"
    "homogenized run per curve and evaluation, parameters in log so they stay positive).\n"
    "Keys: every numeric key of a scene file as SECTION.KEY (protocol.V, punch.R, adhesion.Gc,\n"
    "foundation.spacing, ...; 'setae help keys' lists them all). A discrete scene ([foundation] type = discrete) runs the\n"
    "discrete engine; when one run is estimated above a minute the fit is refused with its\n"
    "estimated time (--force to run it). Random pillar strengths are drawn with the scene's\n"
    "seed in every run (common random numbers: the objective is deterministic).\n"
    "\n"
    "Summary curves (--x, --y): each row of DATA.csv (header 'KEY,SUMMARY_KEY', optional\n"
    "'sigma') is one experiment: every evaluation runs the scene once per row with KEY set to\n"
    "the row's x, as 'setae sweep' does, and compares the summary's SUMMARY_KEY (for example\n"
    "Q_pulloff) with the row's y. Homogenized or discrete scenes.\n"
    "\n"
    "  --vary KEYS     the parameters to fit (comma-separated, at most 7; required)\n"
    "  --start VALUES  their start values (default: the first scene's own)\n"
    "  --weights W     scale: w = max|Q| of the curve; sigma: w = the data's sigma;\n"
    "                  relative: w = |Q| + 0.01 max|Q|; auto (default): sigma if every curve\n"
    "                  has it, else scale\n"
    "  --rtol X        the solver's relative tolerance per run (default 1e-10)\n"
    "  --plot FIT.png  the data, the fitted curves and the weighted residuals (gnuplot)\n"
    "  --out FILES     the fitted scene files, one per SCENE: the scene with the estimates\n"
    "                  written in, read back and checked; with one SCENE, '-' is standard\n"
    "                  output (the summary then goes to standard error)\n"
    "  --format F      the summary as text (default) or json: one JSON object on one line,\n"
    "                  the same keys in the same order, numbers that read back as the same\n"
    "                  double, nan as null\n"
    "  --x KEY, --y SUMMARY_KEY  a summary-curve fit (above)\n"
    "  --threads K     a summary-curve fit's threads (the sweep's; default 1)\n"
    "  --force         run a discrete fit whose one run is estimated above a minute\n"
    "\n"
    "Prints 'key = value' lines: each estimate, its standard error (KEY.se, from the\n"
    "covariance scaled by the residual variance), the correlations (corr.KEY1.KEY2), the\n"
    "residual RMS (all curves and each) in the unit of Q (rms_unit), chi2_dof (only with\n"
    "sigma weights: without measured sigma it would be a number with no meaning), the runs\n"
    "used and the status. A parameter that the data cannot determine is named\n"
    "(KEY.identifiable = no); one that ran off to a limit of the model fails the fit.\n";

/* issue 21 (a second literal: one string of the help would pass C99's 4095 characters) */
static const char *usage_fit_status =
    "\n"
    "The weighted residuals, each curve in data order, are tested for independence: the\n"
    "runs test on their signs (runs_z, Wald-Wolfowitz: too few sign changes) and their lag-1\n"
    "autocorrelation (lag1_autocorr, lag1_z = lag1_autocorr n / sqrt(n - curves)). With at\n"
    "least 10 residuals, runs_z < -3 or lag1_z > 3 (each a 0.13 % false alarm on independent\n"
    "noise) is a misfit, unless the residual RMS is below 1e-6 max|Q| (the model's numerical\n"
    "resolution): the fit converged, but the model does not describe the data. A failed fit\n"
    "or a misfit whose data are anti-correlated with the model at the start is named\n"
    "('data Q looks sign-flipped': setae's Q > 0 is compression).\n"
    "\n"
    "Exit status: 0 for a converged fit; 2 for bad input; 3 if the fit failed or did not\n"
    "converge (its status on stderr, no key = value lines, no fitted scene; the figure is\n"
    "still drawn, at the last estimate, with the status in its title); 4 for a misfit (the\n"
    "key = value lines with 'status = misfit: ...', the figure, and the fitted scenes, whose\n"
    "comment says misfit).\n";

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

typedef struct {
  const char *scene_path[SETAE_FIT_SETS_MAX], *data_path[SETAE_FIT_SETS_MAX];
  size_t nsets;
  const char *vary, *start, *plot, *out, *weights_s, *xkey, *ykey;
  double rtol;
  int force;
  unsigned threads;
  setae_fit_weights weights;
  int json; /* --format json */
} fit_args;

/* 1: help printed; 0: parsed; else the exit status */
static int parse_args(int argc, char **argv, fit_args *a) {
  char b[1024];
  const char *pos[2 * SETAE_FIT_SETS_MAX + 1];
  size_t npos = 0;
  memset(a, 0, sizeof *a);
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i], *val = NULL;
    int bad = 0;
    if (cli_is_help(o)) {
      fputs(usage_fit, stdout);
      fputs(usage_fit_status, stdout);
      return 1;
    }
    if (cli_flag("setae fit", o, "--force", &bad)) {
      if (bad) return EXIT_INPUT;
      a->force = 1;
      continue;
    }
#define OPT(name, shrt) cli_opt(argc, argv, &i, (o = name), shrt, &val)
    if (OPT("--vary", NULL) || OPT("--start", NULL) || OPT("--rtol", NULL) ||
        OPT("--plot", NULL) || OPT("--out", "-o") || OPT("--weights", NULL) ||
        OPT("--x", NULL) || OPT("--y", NULL) || OPT("--threads", NULL) || OPT("--format", NULL)) {
#undef OPT
      if (!val) {
        fprintf(stderr, "setae fit: %s needs a value (see 'setae fit --help')\n", o);
        return EXIT_INPUT;
      }
      if (!strcmp(o, "--vary")) a->vary = val;
      else if (!strcmp(o, "--x")) a->xkey = val;
      else if (!strcmp(o, "--y")) a->ykey = val;
      else if (!strcmp(o, "--format")) {
        if ((a->json = cli_parse_format("setae fit", val)) < 0) return EXIT_INPUT;
      }
      else if (!strcmp(o, "--threads")) {
        double t;
        if (setae_parse_number(val, &t) != SETAE_NUMBER_OK || !(t >= 1 && t <= 256) ||
            t != floor(t)) {
          fprintf(stderr, "setae fit: --threads: expected an integer 1 to 256, got '%s'\n",
                  ESC(b, val));
          return EXIT_INPUT;
        }
        a->threads = (unsigned)t;
      }
      else if (!strcmp(o, "--start")) a->start = val;
      else if (!strcmp(o, "--plot")) a->plot = val;
      else if (!strcmp(o, "--out")) a->out = val;
      else if (!strcmp(o, "--weights")) {
        static const char *names[] = {"auto", "scale", "sigma", "relative"};
        int k = 0;
        while (k < 4 && strcmp(val, names[k])) k++;
        if (k == 4) {
          fprintf(stderr, "setae fit: --weights: expected auto, scale, sigma or relative, got "
                          "'%s'\n", ESC(b, val));
          return EXIT_INPUT;
        }
        a->weights = (setae_fit_weights)k;
      } else if (cli_parse_tol("--rtol", val, 0, &a->rtol, b, sizeof b)) {
        fprintf(stderr, "setae fit: %s\n", b);
        return EXIT_INPUT;
      }
    } else if ((o = argv[i])[0] == '-' && o[1]) {
      fprintf(stderr, "setae fit: unknown option '%s' (see 'setae fit --help')\n", ESC(b, o));
      return EXIT_INPUT;
    } else if (npos < 2 * SETAE_FIT_SETS_MAX) {
      pos[npos++] = o;
    } else {
      fprintf(stderr, "setae fit: at most %d SCENE DATA pairs, got '%s' too\n",
              SETAE_FIT_SETS_MAX, ESC(b, o));
      return EXIT_INPUT;
    }
  }
  if (npos < 2 || npos % 2 || !a->vary) {
    fprintf(stderr, "setae fit: expected SCENE DATA.csv [SCENE2 DATA2.csv ...] --vary "
                    "KEY[,KEY...] (see 'setae fit --help')\n");
    return EXIT_INPUT;
  }
  if (!a->xkey != !a->ykey) {
    fprintf(stderr, "setae fit: a summary-curve fit needs both --x KEY and --y SUMMARY_KEY\n");
    return EXIT_INPUT;
  }
  if (a->xkey && npos != 2) {
    fprintf(stderr, "setae fit: a summary-curve fit (--x, --y) takes one SCENE DATA.csv pair\n");
    return EXIT_INPUT;
  }
  if (cli_figure_check("setae fit", "--plot", a->plot)) return EXIT_INPUT;
  a->nsets = npos / 2;
  for (size_t i = 0; i < a->nsets; i++) {
    a->scene_path[i] = pos[2 * i];
    a->data_path[i] = pos[2 * i + 1];
  }
  return 0;
}

/* the figure: data and fit above, weighted residuals below, one colour per curve */
typedef struct {
  const char *png;
  const char *title; /* issue 21: the varied keys and the fit's status */
  const fit_args *a;
  const setae_curve *curves;
  double *const *Qm;
  const double *const *w;
  const char *final;                  /* the figure's own name (its extension: the format) */
  const setae_scene_fit_result *r;    /* issue 21: the estimates +- se in the title */
  char *const *keys;
  const char *u[3];                   /* the scene's units (NULL: unnamed) */
} fit_plot;

/* "KEY = EST +- SE, ..." of the fit (its status when it did not converge), the title */
static void fit_title(char *t, size_t n, const fit_plot *p) {
  size_t used = 0;
  t[0] = '\0';
  for (size_t j = 0; p->r && j < p->r->p && used < n; j++) {
    char lb[256];
    cli_key_label(lb, sizeof lb, p->keys[j], p->u);
    used += (size_t)snprintf(t + used, n - used, "%s%s = %.6g +- %.2g", j ? ", " : "", lb,
                             p->r->estimate[j], p->r->se[j]);
  }
  if (p->r && !p->r->converged && used < n)
    snprintf(t + used, n - used, " (not converged)");
}

static int fit_plot_script(FILE *f, const void *ctx) {
  const fit_plot *p = ctx;
  char b[1024];
  int bad = 0;
  setae_curve_axis ax = p->curves[0].axis;
  int mixed = 0;
  for (size_t i = 0; i < p->a->nsets; i++) mixed |= p->curves[i].axis != ax;
  bad |= cli_figure_open(f, p->final ? p->final : p->png, p->png, 1000, 860);
  for (size_t i = 0; i < p->a->nsets && !bad; i++) {
    const setae_curve *c = &p->curves[i];
    bad |= fprintf(f, "$d%zu << EOD\n", i) < 0;
    for (size_t k = 0; k < c->n && !bad; k++)
      bad |= fprintf(f, "%.10g %.10g %.10g %.10g\n", c->x[k], c->Q[k], p->Qm[i][k],
                     (p->Qm[i][k] - c->Q[k]) / p->w[i][k]) < 0;
    bad |= fputs("EOD\n", f) == EOF;
  }
  char ftitle[1200];
  fit_title(ftitle, sizeof ftitle, p);
  bad |= fputs("set multiplot layout 2,1 title ", f) == EOF;
  {
    /* the estimates +- se, then the fit's status (p->title) */
    char full[2000];
    snprintf(full, sizeof full, "%s%s%s", ftitle, p->title && ftitle[0] ? "; " : "",
             p->title ? p->title : "");
    bad |= setae_gnuplot_string(f, full[0] ? full : ESC(b, p->a->vary)) == EOF;
  }
  /* the key right of the data, margins round the curves */
  bad |= fputs("\nset grid\nset key outside right top\nset lmargin 12\n"
               "set offsets graph 0.02, graph 0.02, graph 0.06, graph 0.06\n", f) == EOF;
  {
    char xl[256], yl[256];
    const char *xk = p->a->xkey ? p->a->xkey : mixed ? NULL : ax == SETAE_CURVE_T ? "t" : "delta";
    if (xk) cli_key_label(xl, sizeof xl, xk, p->u);
    else {
      char tl[64], dl[64];
      cli_key_label(tl, sizeof tl, "t", p->u);
      cli_key_label(dl, sizeof dl, "delta", p->u);
      snprintf(xl, sizeof xl, "%s or %s", tl, dl);
    }
    cli_key_label(yl, sizeof yl, p->a->ykey ? p->a->ykey : "Q", p->u);
    bad |= fputs("set xlabel ", f) == EOF;
    bad |= setae_gnuplot_string(f, xl) == EOF;
    bad |= fputs("\nset ylabel ", f) == EOF;
    bad |= setae_gnuplot_string(f, yl) == EOF;
    bad |= fputs("\n", f) == EOF;
  }
  for (int panel = 0; panel < 2 && !bad; panel++) {
    if (panel == 1)
      bad |= fprintf(f, "set ylabel 'residual (Q_fit - Q)/w [-] (weights: %s)'\n",
                     setae_fit_weights_name(p->a->weights)) < 0;
    bad |= fputs("plot ", f) == EOF;
    for (size_t i = 0; i < p->a->nsets && !bad; i++) {
      char title[64];
      snprintf(title, sizeof title, "curve %zu", i + 1);
      if (panel == 0) {
        bad |= fprintf(f, "%s$d%zu using 1:2 with points pt 7 ps 0.5 lc %zu title ",
                       i ? ", " : "", i, i + 1) < 0;
        bad |= setae_gnuplot_string(f, ESC(b, p->a->data_path[i])) == EOF;
        bad |= fprintf(f, ", $d%zu using 1:3 with %s lw 2 lc %zu title '%s fit'", i,
                       p->a->xkey ? "linespoints pt 6" : "lines", i + 1, title) < 0;
      } else {
        bad |= fprintf(f, "%s$d%zu using 1:4 with points pt 7 ps 0.4 lc %zu title '%s'",
                       i ? ", " : "", i, i + 1, title) < 0;
      }
    }
    bad |= fputs("\n", f) == EOF;
  }
  bad |= fputs("unset multiplot\n", f) == EOF;
  return bad;
}

/* the fitted scene files: one writer per scene (its edited text) */
static int write_text(FILE *f, const void *ctx, char *err, size_t errlen) {
  const char *text = ctx;
  if (fputs(text, f) == EOF) {
    snprintf(err, errlen, "write error");
    return SETAE_ERR_IO;
  }
  return SETAE_OK;
}

/* The summary, key by key through k (text or JSON: the same keys in the same order); unit:
 * the residuals' unit (rms_unit). */
static void print_result(cli_kv *k, const fit_args *a, char *const keys[],
                         const setae_scene_fit_result *r, int figure, char *const outs[],
                         const char *unit) {
  char key[256];
  size_t p = r->p;
  for (size_t j = 0; j < p; j++) cli_kv_num(k, keys[j], "%.10g", r->estimate[j]);
  for (size_t j = 0; j < p; j++) {
    snprintf(key, sizeof key, "%s.se", keys[j]);
    cli_kv_num(k, key, "%.4g", r->se[j]);
  }
  for (size_t i = 0; i < p; i++)
    for (size_t j = i + 1; j < p; j++) {
      snprintf(key, sizeof key, "corr.%s.%s", keys[i], keys[j]);
      cli_kv_num(k, key, "%.4f", r->corr[i * p + j]);
    }
  for (size_t j = 0; j < p; j++)
    if (r->singular[j]) {
      snprintf(key, sizeof key, "%s.identifiable", keys[j]);
      cli_kv_text(k, key, "no");
    }
  for (size_t j = 0; j < p; j++)
    if (r->degenerate[j]) {
      snprintf(key, sizeof key, "%s.degenerate", keys[j]);
      cli_kv_text(k, key, "yes");
    }
  cli_kv_int(k, "curves", (long)r->nsets);
  cli_kv_int(k, "points", (long)r->n);
  cli_kv_text(k, "weights", setae_fit_weights_name(r->weights));
  cli_kv_num(k, "rms", "%.4g", r->rms);
  cli_kv_text(k, "rms_unit", unit);
  cli_kv_num(k, "rms_weighted", "%.4g", r->rms_scaled);
  /* issue 21: chi^2 per degree of freedom only when the weights are measured sigma */
  if (r->weights == SETAE_FIT_WEIGHTS_SIGMA) cli_kv_num(k, "chi2_dof", "%.4g", r->chi2_dof);
  if (r->resid_tested) {
    cli_kv_num(k, "runs_z", "%.4g", r->runs_z);
    cli_kv_num(k, "lag1_autocorr", "%.4g", r->lag1_autocorr);
    cli_kv_num(k, "lag1_z", "%.4g", r->lag1_z);
  } else {
    cli_kv_textf(k, "residual_tests", "not applied (fewer than %d nonzero residuals)",
                 SETAE_FIT_RESID_MIN);
  }
  for (size_t i = 0; i < r->nsets && r->nsets > 1; i++) {
    snprintf(key, sizeof key, "curve%zu.rms", i + 1);
    cli_kv_num(k, key, "%.4g", r->rms_set[i]);
    snprintf(key, sizeof key, "curve%zu.rms_relative", i + 1);
    cli_kv_num(k, key, "%.4g", r->rms_set_scaled[i]);
  }
  cli_kv_num(k, "rms_relative", "%.4g", r->rms / r->scale);
  cli_kv_int(k, "runs", (long)r->runs);
  cli_kv_int(k, "failed_runs", (long)r->failed_runs);
  cli_kv_int(k, "iterations", (long)r->iterations);
  if (a->xkey) {
    cli_kv_text(k, "x", a->xkey);
    cli_kv_text(k, "y", a->ykey);
  }
  if (r->est_run_seconds > 0) {
    cli_kv_num(k, "est_run_seconds", "%.3g", r->est_run_seconds);
    cli_kv_num(k, "est_fit_seconds", "%.3g", r->est_fit_seconds);
  }
  if (r->random_strengths)
    cli_kv_textf(k, "random_strengths", "fixed seed %.17g (common random numbers)", r->seed);
  if (figure) cli_kv_text(k, "figure", a->plot);
  for (size_t i = 0; outs && i < a->nsets; i++) cli_kv_text(k, "fitted_scene", outs[i]);
  if (r->sign_flipped) cli_kv_text(k, "warning", r->sign_message);
  cli_kv_text(k, "status", r->message);
}

/* issue 21: the unit of the residuals: Q's (the scene's force unit), or a summary key's */
static void rms_unit(const setae_scene *sc, const char *ykey, char *out, size_t outlen) {
  const char *L = NULL, *F = NULL, *T = NULL;
  const int named = setae_scene_units(sc, &L, &F, &T);
  const char *dim = "force", *u = F;
  if (ykey) {
    if (strstr(ykey, "bar")) dim = "1";
    else if (ykey[0] == 'Q') dim = "force";
    else if (!strncmp(ykey, "t_", 2) || !strncmp(ykey, "dt_", 3)) dim = "time", u = T;
    else if (!strncmp(ykey, "delta", 5) || !strncmp(ykey, "a_", 2)) dim = "length", u = L;
    else dim = NULL;
  }
  char b[256];
  if (!dim) snprintf(out, outlen, "that of %s", ESC(b, ykey));
  else if (!strcmp(dim, "1")) snprintf(out, outlen, "1 (dimensionless)");
  else if (named && u) snprintf(out, outlen, "%s", ESC(b, u));
  else snprintf(out, outlen, "%s (the scene's unit; no [units])", dim);
}

int cli_fit(int argc, char **argv) {
  char b[1024], err[600];
  fit_args a;
  int code = parse_args(argc, argv, &a);
  if (code) return code == 1 ? 0 : code;
  char vbuf[512], sbuf[512], obuf[2048];
  char *keys[SETAE_SCENE_FIT_MAX], *starts[SETAE_SCENE_FIT_MAX], *outs[SETAE_FIT_SETS_MAX];
  if (strlen(a.vary) >= sizeof vbuf || (a.start && strlen(a.start) >= sizeof sbuf) ||
      (a.out && strlen(a.out) >= sizeof obuf)) {
    fprintf(stderr, "setae fit: --vary, --start or --out too long\n");
    return EXIT_INPUT;
  }
  strcpy(vbuf, a.vary);
  size_t p = split(vbuf, keys, SETAE_SCENE_FIT_MAX);
  if (!p) {
    fprintf(stderr, "setae fit: --vary: expected 1 to %d comma-separated keys, got '%s'\n",
            SETAE_SCENE_FIT_MAX, ESC(b, a.vary));
    return EXIT_INPUT;
  }
  if (a.out) {
    strcpy(obuf, a.out);
    if (split(obuf, outs, SETAE_FIT_SETS_MAX) != a.nsets) {
      fprintf(stderr, "setae fit: --out: expected %zu comma-separated file names (one per "
                      "SCENE), got '%s'\n", a.nsets, ESC(b, a.out));
      return EXIT_INPUT;
    }
    for (size_t i = 0; i < a.nsets && a.nsets > 1; i++)
      if (cli_is_stdout(outs[i])) {
        fprintf(stderr, "setae fit: --out: '-' (standard output) takes one fitted scene, and "
                        "there are %zu\n", a.nsets);
        return EXIT_INPUT;
      }
  }
  cli_stdout so = {0};
  setae_scene *sc[SETAE_FIT_SETS_MAX] = {NULL};
  setae_curve cv[SETAE_FIT_SETS_MAX];
  memset(cv, 0, sizeof cv);
  setae_fit_set sets[SETAE_FIT_SETS_MAX];
  double *Qm[SETAE_FIT_SETS_MAX] = {NULL}, *wts[SETAE_FIT_SETS_MAX] = {NULL};
  char *texts[SETAE_FIT_SETS_MAX] = {NULL};
  setae_output *o = NULL;
  double start[SETAE_SCENE_FIT_MAX];
  setae_scene_fit_result r;
  int failed = 0; /* issue 21: a fit that did not converge, with its last estimate */
  char nofig[300] = "";
  code = 0;
  for (size_t i = 0; i < a.nsets && !code; i++) {
    int st = setae_scene_load(a.scene_path[i], &sc[i], err, sizeof err);
    double xv;
    if (st == SETAE_OK && a.xkey &&
        setae_scene_get_param(sc[i], a.xkey, &xv, err, sizeof err) != SETAE_OK) {
      /* the keys that apply to this scene */
      char e2[1900], ok[800] = "";
      size_t ol = 0;
      const char *kn;
      for (size_t j = 0; (kn = setae_scene_param_name(j)) != NULL; j++)
        if (setae_scene_get_param(sc[i], kn, &xv, NULL, 0) == SETAE_OK && ol < sizeof ok)
          ol += (size_t)snprintf(ok + ol, sizeof ok - ol, "%s%s", ol ? ", " : "", kn);
      snprintf(e2, sizeof e2, "--x %s (the keys of this scene: %s)", err, ok);
      cli_report("setae fit", e2);
      code = EXIT_INPUT;
      break;
    }
    if (st == SETAE_OK)
      st = a.xkey ? setae_fit_summary_read(a.data_path[i], a.xkey, a.ykey, &cv[i], err, sizeof err)
                  : setae_fit_curve_read(a.data_path[i], &cv[i], err, sizeof err);
    if (st != SETAE_OK) {
      cli_report("setae fit", err);
      code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
    }
    sets[i].scene = sc[i];
    sets[i].curve = &cv[i];
  }
  for (size_t j = 0; j < p && !code; j++)
    if (setae_scene_get_param(sc[0], keys[j], &start[j], err, sizeof err) != SETAE_OK) {
      cli_report("setae fit: --vary", err);
      code = EXIT_INPUT;
    }
  if (!code && a.start) {
    strcpy(sbuf, a.start);
    size_t ns = split(sbuf, starts, SETAE_SCENE_FIT_MAX);
    for (size_t j = 0; j < ns && ns == p; j++)
      if (setae_parse_number(starts[j], &start[j]) != SETAE_NUMBER_OK || !(start[j] > 0)) ns = 0;
    if (ns != p) {
      fprintf(stderr, "setae fit: --start: expected %zu positive numbers, got '%s'\n", p,
              ESC(b, a.start));
      code = EXIT_INPUT;
    }
  }
  if (!code) {
    setae_scene_fit_options opt = {0};
    opt.rtol = a.rtol;
    opt.weights = a.weights;
    opt.force = a.force;
    opt.threads = a.threads ? a.threads : 1;
    setae_fit_summary_problem sp = {sc[0], a.xkey, a.ykey, &cv[0]};
    int st = a.xkey ? setae_fit_summary(&sp, p, (const char *const *)keys, start, &opt, &r)
                    : setae_fit_scenes(a.nsets, sets, p, (const char *const *)keys, start, &opt,
                                       &r);
    if (st != SETAE_OK) {
      /* the message names a curve ("curve K: ...", or the only one): name its files */
      size_t k = a.nsets == 1 ? 1 : 0;
      int used = 0;
      if (a.nsets > 1 && sscanf(r.message, "curve %zu: %n", &k, &used) >= 1 && used > 0 &&
          k >= 1 && k <= a.nsets) {
      } else if (a.nsets > 1) {
        k = 0;
        used = 0;
      }
      if (k) {
        char m[sizeof r.message + 64], b2[1024];
        snprintf(m, sizeof m, "%s", r.message + used);
        fprintf(stderr, "setae fit: %s (on %s): ", ESC(b, a.data_path[k - 1]),
                ESC(b2, a.scene_path[k - 1]));
        fprintf(stderr, "%s\n", ESC(b, m));
      } else {
        cli_report("setae fit", r.message);
      }
      code = st == SETAE_ERR_INVALID || st == SETAE_ERR_UNSUPPORTED ? EXIT_INPUT : EXIT_SOLVER;
    } else if (!r.converged) {
      /* a fit that failed is not a result: no fitted scene and no key = value lines, only the
       * status (which names a parameter that ran off, with its value), after the figure */
      failed = 1;
      code = EXIT_SOLVER;
    }
  }
  int figure = 0;
  if ((!code || failed) && (a.plot || (a.out && !failed))) {
    int st = setae_output_begin(&o);
    for (size_t i = 0; i < a.nsets && st == SETAE_OK; i++) {
      st = setae_output_protect(o, a.data_path[i], err, sizeof err);
      if (st == SETAE_OK) st = setae_output_protect(o, a.scene_path[i], err, sizeof err);
    }
    if (st == SETAE_ERR_NOMEM) snprintf(err, sizeof err, "out of memory");
    for (size_t i = 0; a.out && !failed && i < a.nsets && st == SETAE_OK; i++) {
      char comment[1024];
      /* the data file's base name (a scene line holds at most 199 characters) */
      const char *base = strrchr(a.data_path[i], '/');
      base = base ? base + 1 : a.data_path[i];
      int len = snprintf(comment, sizeof comment, "%sfitted by setae fit to %.60s:",
                         r.misfit ? "MISFIT (systematic residuals): " : "", ESC(b, base));
      for (size_t j = 0; j < p && len > 0 && (size_t)len < sizeof comment; j++)
        len += snprintf(comment + len, sizeof comment - (size_t)len, " %s = %.10g (se %.3g)",
                        keys[j], r.estimate[j], r.se[j]);
      if (strlen(comment) > 190) strcpy(comment + 187, "...");
      size_t tl;
      st = setae_scene_edit(a.scene_path[i], comment, p, (const char *const *)keys, r.estimate,
                            &texts[i], &tl, err, sizeof err);
      if (st == SETAE_OK && cli_is_stdout(outs[i]))
        st = cli_stdout_begin(&so, o, err, sizeof err);
      if (st == SETAE_OK)
        st = setae_output_add(o, cli_is_stdout(outs[i]) ? so.path : outs[i], write_text, texts[i],
                              err, sizeof err);
    }
    for (size_t i = 0; a.plot && i < a.nsets && st == SETAE_OK; i++) {
      Qm[i] = malloc(cv[i].n * sizeof *Qm[i]);
      wts[i] = malloc(cv[i].n * sizeof *wts[i]);
      if (!Qm[i] || !wts[i]) {
        st = SETAE_ERR_NOMEM;
        snprintf(err, sizeof err, "out of memory");
        break;
      }
      if (a.xkey) {
        setae_scene_fit_options mo = {0};
        mo.rtol = a.rtol;
        mo.threads = a.threads ? a.threads : 1;
        setae_fit_summary_problem sp = {sc[0], a.xkey, a.ykey, &cv[0]};
        st = setae_fit_summary_model(&sp, p, (const char *const *)keys, r.estimate, &mo, Qm[i],
                                     err, sizeof err);
      } else {
        st = setae_fit_model(sc[i], &cv[i], p, (const char *const *)keys, r.estimate, a.rtol,
                             Qm[i], err, sizeof err);
      }
      if (st == SETAE_OK) st = setae_fit_curve_weights(&cv[i], r.weights, 0, wts[i]);
    }
    if (a.plot && st == SETAE_OK) {
      const char *tmp = NULL;
      st = setae_output_reserve(o, a.plot, &tmp, err, sizeof err);
      if (st == SETAE_OK) {
        char why[256] = "";
        a.weights = r.weights;
        char title[700];
        int ran_off = 0;
        for (size_t j = 0; j < p; j++) ran_off |= r.degenerate[j];
        const char *word = failed ? (ran_off ? "FAILED (a parameter ran off)" : "NOT CONVERGED")
                           : r.misfit ? "MISFIT" : "converged";
        if (r.resid_tested)
          snprintf(title, sizeof title, "%.400s: %s (runs z = %.3g, lag-1 autocorrelation %.3g)",
                   ESC(b, a.vary), word, r.runs_z, r.lag1_autocorr);
        else
          snprintf(title, sizeof title, "%.400s: %s", ESC(b, a.vary), word);
        fit_plot fp = {tmp, title, &a, cv, Qm, (const double *const *)wts, a.plot, &r, keys,
                       {NULL, NULL, NULL}};
        setae_scene_units(sc[0], &fp.u[0], &fp.u[1], &fp.u[2]);
        cli_draw(fit_plot_script, &fp, tmp, why, sizeof why);
        if (why[0]) {
          /* a failed fit says it in its one status line */
          if (failed) snprintf(nofig, sizeof nofig, "; no figure: %.250s", why);
          else fprintf(stderr, "setae fit: no figure: %s\n", ESC(b, why));
          st = setae_output_discard(o, a.plot);
        } else {
          figure = 1;
        }
      }
    }
    if (st == SETAE_OK && so.path) st = cli_stdout_take(&so, o, err, sizeof err);
    if (st == SETAE_OK) st = setae_output_commit(o, err, sizeof err);
    if (st == SETAE_OK && so.path && cli_stdout_put(&so)) {
      snprintf(err, sizeof err, "cannot write the fitted scene to standard output");
      st = SETAE_ERR_IO;
    }
    if (st != SETAE_OK && failed) {
      /* the figure of a failed fit could not be drawn (its model run fails, say): said in the
       * status line, and the fit's own failure stays the exit status */
      snprintf(nofig, sizeof nofig, "; no figure: %.250s", err);
    } else if (st != SETAE_OK) {
      cli_report("setae fit", err);
      code = st == SETAE_ERR_NOMEM || st == SETAE_ERR_SOLVER ? EXIT_SOLVER : EXIT_INPUT;
    }
  }
  if (failed) {
    if (r.sign_flipped) cli_report("setae fit", r.sign_message);
    char m[sizeof r.message + 1100];
    snprintf(m, sizeof m, "%s%s%.700s%s", r.message, figure ? "; figure = " : "",
             figure ? a.plot : "", nofig); /* cli_report escapes it */
    cli_report("setae fit", m);
  }
  setae_output_abort(&o);
  if (!code) {
    char unit[300];
    rms_unit(sc[0], a.xkey ? a.ykey : NULL, unit, sizeof unit);
    cli_kv k;
    cli_kv_begin(&k, so.path ? stderr : stdout, a.json);
    print_result(&k, &a, keys, &r, figure, a.out ? outs : NULL, unit);
    code = cli_kv_end(&k, "setae fit");
    if (!code && r.misfit) code = EXIT_MISFIT;
  }
  cli_stdout_end(&so);
  for (size_t i = 0; i < SETAE_FIT_SETS_MAX; i++) {
    setae_scene_free(&sc[i]);
    setae_curve_free(&cv[i]);
    free(Qm[i]);
    free(wts[i]);
    free(texts[i]);
  }
  return code;
}
