/* material_fit.c: 'setae material fit', a Prony material file from DMA data (setae/fit.h). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"

static const char *usage_material =
    "usage: setae material fit DATA.csv -o|--out MATERIAL.ini [--terms N|auto] [--plot FIT.png]\n"
    "                          [--units LIST] [--nu NU] [--format text|json]\n"
    "\n"
    "Also read (issue 21): tab or ';' separators; the names E', E'', E_stor, E_loss, E_relax,\n"
    "tan_delta (with E' or |E*|), |E*|, and the shear moduli G, G', G'', G_storage, G_loss,\n"
    "|G*| (converted with E = 2(1 + nu) G: --nu required); a units row after the header\n"
    "(e.g. 'Hz, MPa, MPa'); frequencies or times in decreasing order; every other column is\n"
    "ignored by name (listed as ignored_columns in the summary).\n"
    "\n"
    "Fits a Prony series (generalized Maxwell model) to measured moduli and writes it as a\n"
    "material file ([material] model = prony) that 'setae run' and 'setae compare' read.\n"
    "DATA.csv has a header and one row per point; '#' lines and blank lines are ignored:\n"
    "  t,E                      relaxation modulus E(t), t in s\n"
    "  f,E_storage,E_loss       storage and loss moduli, f in Hz\n"
    "  omega,E_storage,E_loss   the same against omega in rad/s\n"
    "A column name may carry its unit in brackets: t[s], f[Hz], f[rad/s], omega[rad/s],\n"
    "omega[Hz], E[Pa], E_storage[MPa], E_loss[kPa], ... (Pa, kPa, MPa, GPa). Moduli default\n"
    "to Pa. t or the frequency must be > 0 and strictly increasing, moduli > 0.\n"
    "\n"
    "  -o, --out FILE the material file to write (required); '-': standard output (the\n"
    "                 summary then goes to standard error)\n"
    "  --format F     the summary as text (default) or json: one JSON object on one line, the\n"
    "                 same keys in the same order, numbers that read back as the same double\n"
    "  --terms N|auto at most N Prony terms (1 to 200), or auto (default): 2 relaxation times\n"
    "                 per decade of the data, terms that change no fitted value by 1e-6 dropped\n"
    "  --plot PNG     where gnuplot is installed, the data and the fit on log-log axes with the\n"
    "                 relative residuals below\n"
    "  --units LIST   the units of the columns that have no [unit] suffix: a frequency unit\n"
    "                 (Hz or rad/s) and/or a modulus unit (Pa, kPa, MPa, GPa), comma-separated,\n"
    "                 e.g. --units Hz,MPa; a suffix that disagrees is an error\n"
    "  --nu NU        Poisson's ratio (0 to 0.5) converting shear moduli G to E = 2(1 + nu) G\n"
    "\n"
    "The fit minimizes the relative error (in E, or in E' and E'' together): non-negative\n"
    "least squares on fixed log-spaced times, then a trust-region refinement of weights and\n"
    "times in log parameters (every weight positive). The summary ('key = value' on stdout)\n"
    "gives E_inf and E_0 in Pa, the terms, the RMS relative error and the worst point. The\n"
    "material is normalized by E_inf: Psi(t) = E(t)/E_inf = 1 + sum g_i exp(-t/tau_i).\n"
    "Outputs are written all together or not at all; exit status 2 for bad input, 3 if no\n"
    "fit was found.\n"
    "\n"
    "The relative residuals (E, or E' and E'' each in frequency order) are tested for\n"
    "independence: the runs test on their signs (runs_z, Wald-Wolfowitz) and their lag-1\n"
    "autocorrelation (lag1_autocorr, lag1_z). runs_z < -3 or lag1_z > 3 (each a 0.13 %\n"
    "false alarm on independent noise), with a residual RMS above 1e-6, is a misfit: the\n"
    "series of these terms does not describe the data (try more --terms). A misfit prints\n"
    "'status = misfit: ...', writes the material file (its header says misfit) and the\n"
    "figure, and exits with status 4.\n";

typedef struct {
  const char *data, *out, *plot, *units;
  size_t terms;
  double nu; /* issue 21: NaN unless --nu */
  int json;  /* --format json */
} fit_args;

/* 0, 1 after the help, or EXIT_INPUT after one line */
static int parse_fit_args(int argc, char **argv, fit_args *a) {
  char b[1024];
  *a = (fit_args){0};
  a->nu = NAN;
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i], *val = NULL;
    if (cli_is_help(o)) {
      fputs(usage_material, stdout);
      return 1;
    }
#define OPT(name, shrt) cli_opt(argc, argv, &i, (o = name), shrt, &val)
    if (OPT("--out", "-o") || OPT("--plot", NULL) || OPT("--units", NULL) ||
        OPT("--terms", NULL) || OPT("--nu", NULL) || OPT("--format", NULL)) {
#undef OPT
      if (!val) {
        fprintf(stderr, "setae material fit: %s needs a value (see 'setae material --help')\n", o);
        return EXIT_INPUT;
      }
      if (!strcmp(o, "--out")) a->out = val;
      else if (!strcmp(o, "--plot")) a->plot = val;
      else if (!strcmp(o, "--units")) a->units = val;
      else if (!strcmp(o, "--format")) {
        if ((a->json = cli_parse_format("setae material fit", val)) < 0) return EXIT_INPUT;
      }
      else if (!strcmp(o, "--nu")) {
        if (setae_parse_number(val, &a->nu) != SETAE_NUMBER_OK || !(a->nu >= 0 && a->nu <= 0.5)) {
          fprintf(stderr, "setae material fit: --nu: expected a Poisson ratio from 0 to 0.5, got "
                          "'%s'\n", ESC(b, val));
          return EXIT_INPUT;
        }
      }
      else if (!strcmp(val, "auto")) a->terms = 0;
      else {
        long v = 0;
        const char *p = val;
        for (; *p >= '0' && *p <= '9' && v <= 200; p++) v = 10 * v + (*p - '0');
        if (p == val || *p || v < 1 || v > 200) {
          fprintf(stderr, "setae material fit: --terms: expected an integer from 1 to 200 or "
                          "'auto', got '%s'\n", ESC(b, val));
          return EXIT_INPUT;
        }
        a->terms = (size_t)v;
      }
    } else if ((o = argv[i])[0] == '-' && o[1]) {
      fprintf(stderr, "setae material fit: unknown option '%s' (see 'setae material --help')\n",
              ESC(b, o));
      return EXIT_INPUT;
    } else if (!a->data) {
      a->data = o;
    } else {
      fprintf(stderr, "setae material fit: one data file only, got '%s' too\n", ESC(b, o));
      return EXIT_INPUT;
    }
  }
  if (!a->data || !a->out) {
    if (a->data) fprintf(stderr, "setae material fit: --out MATERIAL.ini is required\n");
    else fputs(usage_material, stderr);
    return EXIT_INPUT;
  }
  if (cli_figure_check("setae material fit", "--plot", a->plot)) return EXIT_INPUT;
  return 0;
}

/* The gnuplot script of the figure: the data and the fit (a smooth curve of 400 points over
 * the data's span) as inline data blocks, so no data file name reaches gnuplot; the png's
 * name goes in through setae_gnuplot_path. Returns 0 or 1 (stream error). */
static int write_fit_plot(FILE *f, const char *final, const char *png, const char *title,
                          const setae_fit_data *d, const setae_fit_result *r) {
  char b[1024];
  int dyn = d->kind == SETAE_FIT_DYNAMIC, bad = 0;
  bad |= cli_figure_open(f, final ? final : png, png, 1000, 860);
  bad |= fputs("$data << EOD\n", f) == EOF;
  for (size_t i = 0; i < d->n && !bad; i++) {
    double f1, f2;
    setae_fit_eval(r, d->x[i], &f1, &f2);
    bad |= fprintf(f, "%.10g %.10g %.10g %.10g %.10g\n", d->x[i], d->E[i], dyn ? d->E2[i] : 1,
                   f1 / d->E[i] - 1, dyn ? f2 / d->E2[i] - 1 : 0) < 0;
  }
  bad |= fputs("EOD\n$curve << EOD\n", f) == EOF;
  double lo = log(d->x[0]), hi = log(d->x[d->n - 1]);
  for (int k = 0; k < 400 && !bad; k++) {
    double x = exp(lo + (hi - lo) * k / 399.0), f1, f2;
    setae_fit_eval(r, x, &f1, &f2);
    bad |= fprintf(f, "%.10g %.10g %.10g\n", x, f1, dyn ? f2 : 1) < 0;
  }
  bad |= fputs("EOD\nset multiplot layout 2,1 title ", f) == EOF;
  {
    /* issue 21: the estimates +- their standard errors (NaN: too few points) */
    double E0 = r->E_0, rho = E0 > 0 ? r->E_inf / E0 : NAN;
    char t[1400];
    snprintf(t, sizeof t, "%s: %zu terms, E_inf = %.4g +- %.2g Pa, rho = E_inf/E_0 = %.4g +- %.2g",
             ESC(b, title), r->n, r->E_inf, r->E_inf_se, rho, r->rho_se);
    bad |= setae_gnuplot_string(f, t) == EOF;
  }
  /* the key right of the data, margins round the curves */
  bad |= fprintf(f,
                 "\nset grid\nset key outside right top\nset logscale xy\nset format y '%%g'\n"
                 "set offsets graph 0.02, graph 0.02, graph 0.06, graph 0.06\n"
                 "set xlabel '%s'\nset ylabel 'modulus [Pa]'\n",
                 dyn ? "omega [rad/s]" : "t [s]") < 0;
  if (dyn)
    bad |= fputs("plot $data using 1:2 with points pt 7 ps 0.6 title \"E' data\", "
                 "$curve using 1:2 with lines lw 2 title \"E' fit\", "
                 "$data using 1:3 with points pt 5 ps 0.6 title \"E'' data\", "
                 "$curve using 1:3 with lines lw 2 title \"E'' fit\"\n", f) == EOF;
  else
    bad |= fputs("plot $data using 1:2 with points pt 7 ps 0.6 title 'E data', "
                 "$curve using 1:2 with lines lw 2 title 'E fit'\n", f) == EOF;
  bad |= fputs("unset logscale y\nset format y '%.1e'\nset ylabel 'relative residual [-]'\n", f) ==
         EOF;
  if (dyn)
    bad |= fputs("plot $data using 1:4 with linespoints pt 7 ps 0.5 title \"E'\", "
                 "$data using 1:5 with linespoints pt 5 ps 0.5 title \"E''\"\n", f) == EOF;
  else
    bad |= fputs("plot $data using 1:4 with linespoints pt 7 ps 0.5 title 'E'\n", f) == EOF;
  bad |= fputs("unset multiplot\n", f) == EOF;
  return bad;
}

/* write_fit_plot as a cli_script_fn */
typedef struct {
  const char *png, *title;
  const setae_fit_data *d;
  const setae_fit_result *r;
  const char *final; /* the figure's own name (its extension names the format) */
} fit_plot;
static int fit_plot_script(FILE *f, const void *ctx) {
  const fit_plot *p = ctx;
  return write_fit_plot(f, p->final, p->png, p->title, p->d, p->r) != 0;
}

/* Reserves PNG in o and draws it with gnuplot; when gnuplot cannot, says why on stderr and
 * drops the target. *figure = 1 if drawn. Returns the status of a failed reserve/discard. */
static int add_plot(setae_output *o, const char *png, const fit_args *a, const setae_fit_data *d,
                    const setae_fit_result *r, int *figure, char *err, size_t errlen) {
  const char *tmp = NULL;
  *figure = 0;
  int st = setae_output_reserve(o, png, &tmp, err, errlen);
  if (st) return st;
  char why[256] = "";
  /* issue 21: the status in the title */
  char title[1200];
  snprintf(title, sizeof title, "%.1000s: %s", a->data, r->misfit ? "MISFIT (systematic residuals)"
                                                                  : "fitted");
  fit_plot fp = {tmp, title, d, r, png};
  cli_draw(fit_plot_script, &fp, tmp, why, sizeof why);
  if (why[0]) {
    char b[1024];
    fprintf(stderr, "setae material fit: no figure: %s\n", ESC(b, why));
    return setae_output_discard(o, png);
  }
  *figure = 1;
  return SETAE_OK;
}

/* The summary, key by key through k (text or JSON: the same keys in the same order). */
static void print_fit_summary(cli_kv *k, const fit_args *a, const setae_fit_data *d,
                              const setae_fit_result *r, int figure) {
  int dyn = d->kind == SETAE_FIT_DYNAMIC;
  char key[64];
  cli_kv_text(k, "data", a->data);
  cli_kv_text(k, "kind", dyn ? "dynamic" : "relaxation");
  cli_kv_int(k, "points", (long)d->n);
  cli_kv_text(k, "columns", d->columns);
  if (d->ignored[0]) cli_kv_text(k, "ignored_columns", d->ignored);
  if (d->shear) cli_kv_textf(k, "shear_conversion", "E = 2(1 + nu) G, nu = %.10g", d->nu);
  cli_kv_num(k, "E_inf", "%.10g", r->E_inf);
  cli_kv_num(k, "E_0", "%.10g", r->E_0);
  cli_kv_text(k, "modulus_unit", "Pa");
  cli_kv_num(k, "rho", "%.10g", r->E_inf / r->E_0);
  /* issue 21: the standard errors (covariance of the fit) and the window of the times */
  cli_kv_num(k, "E_inf_se", "%.6g", r->E_inf_se);
  cli_kv_num(k, "rho_se", "%.6g", r->rho_se);
  cli_kv_textf(k, "tau_window", "%.6g..%.6g", r->tau_lo, r->tau_hi);
  cli_kv_int(k, "terms", (long)r->n);
  cli_kv_num(k, "rms_rel", "%.6g", r->rms);
  cli_kv_num(k, "rms_rel_nnls", "%.6g", r->rms_nnls);
  cli_kv_int(k, "refined", r->refined);
  cli_kv_int(k, "iterations", (long)r->iterations);
  cli_kv_int(k, "worst_point", (long)r->worst + 1);
  if (d->line) cli_kv_int(k, "worst_line", d->line[r->worst]);
  cli_kv_text(k, "worst_column", dyn ? (r->worst_loss ? "E_loss" : "E_storage") : "E");
  snprintf(key, sizeof key, "worst_%s", d->x_name);
  cli_kv_num(k, key, "%.10g", d->x[r->worst] / d->x_scale);
  cli_kv_num(k, "worst_rel", "%.6g", r->worst_value);
  cli_kv_text(k, "material", a->out);
  if (figure) cli_kv_text(k, "figure", a->plot);
  const char *xs = dyn ? "E' at the lowest frequency" : "E at the longest time";
  const char *xg = dyn ? "E' at the highest frequency" : "E at the shortest time";
  if (r->E_inf_extrapolated)
    cli_kv_textf(k, "warning", "E_inf = %.6g Pa is extrapolated beyond the data: %s is %.6g Pa "
                 "(%.3g times E_inf)", r->E_inf, xs, r->E_relaxed_data, r->E_relaxed_data / r->E_inf);
  /* issue 21: the residual tests, and the status */
  if (r->resid_tested) {
    cli_kv_num(k, "runs_z", "%.4g", r->runs_z);
    cli_kv_num(k, "lag1_autocorr", "%.4g", r->lag1_autocorr);
    cli_kv_num(k, "lag1_z", "%.4g", r->lag1_z);
  } else {
    cli_kv_textf(k, "residual_tests", "not applied (fewer than %d residuals)", SETAE_FIT_RESID_MIN);
  }
  if (r->misfit)
    cli_kv_textf(k, "status", "misfit: systematic residuals (runs test z = %.3g, threshold %.3g; "
                 "lag-1 autocorrelation %.3g, z = %.3g, threshold %.3g): %zu term%s not describe "
                 "the data", r->runs_z, SETAE_FIT_RUNS_Z_MIN, r->lag1_autocorr, r->lag1_z,
                 SETAE_FIT_LAG1_Z_MAX, r->n, r->n == 1 ? " does" : "s do");
  else
    cli_kv_textf(k, "status", "fitted (RMS relative error %.3g)", r->rms);
  if (r->E_0_extrapolated)
    cli_kv_textf(k, "warning", "E_0 = %.6g Pa is extrapolated beyond the data: %s is %.6g Pa "
                 "(E_0 is %.3g times it)", r->E_0, xg, r->E_glassy_data, r->E_0 / r->E_glassy_data);
}

static int cmd_material_fit(int argc, char **argv) {
  fit_args a;
  int code = parse_fit_args(argc, argv, &a);
  if (code) return code == 1 ? 0 : code;
  char err[1024] = "";
  setae_fit_data d;
  int st = setae_fit_data_load_nu(a.data, a.units, a.nu, &d, err, sizeof err);
  if (st) {
    cli_report("setae", err);
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  setae_fit_result r = {0};
  setae_fit_options opt = {a.terms};
  st = setae_fit_prony(&d, &opt, &r, err, sizeof err);
  if (st) {
    cli_report("setae", err);
    setae_fit_data_clear(&d);
    return st == SETAE_ERR_INVALID ? EXIT_INPUT : EXIT_SOLVER;
  }
  char *comment = cli_concat3("fitted to ", a.data, "");
  setae_output *o = NULL;
  int figure = 0;
  /* '-o -': the material file on stdout (buffered until every output is written), the summary
   * on stderr */
  int to_stdout = cli_is_stdout(a.out);
  cli_stdout so = {0};
  st = comment ? setae_output_begin(&o) : SETAE_ERR_NOMEM;
  if (!st) st = setae_output_protect(o, a.data, err, sizeof err);
  if (!st && to_stdout) st = cli_stdout_begin(&so, o, err, sizeof err);
  if (!st) st = setae_fit_output_add(o, to_stdout ? so.path : a.out, &r, comment, err, sizeof err);
  if (!st && a.plot) st = add_plot(o, a.plot, &a, &d, &r, &figure, err, sizeof err);
  if (!st && to_stdout) st = cli_stdout_take(&so, o, err, sizeof err);
  if (!st) st = setae_output_commit(o, err, sizeof err);
  if (!st && to_stdout && cli_stdout_put(&so)) {
    snprintf(err, sizeof err, "cannot write the material to standard output");
    st = SETAE_ERR_IO;
  }
  if (st) {
    if (st == SETAE_ERR_NOMEM) snprintf(err, sizeof err, "out of memory");
    cli_report("setae material fit", err);
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  setae_output_abort(&o);
  cli_stdout_end(&so);
  if (!code) {
    cli_kv k;
    cli_kv_begin(&k, to_stdout ? stderr : stdout, a.json);
    print_fit_summary(&k, &a, &d, &r, figure);
    code = cli_kv_end(&k, "setae material fit");
  }
  if (!code && r.misfit) code = EXIT_MISFIT;
  free(comment);
  setae_fit_result_clear(&r);
  setae_fit_data_clear(&d);
  return code;
}

int cli_material(int argc, char **argv) {
  char b[1024];
  if (argc < 1) {
    fputs(usage_material, stderr);
    return EXIT_INPUT;
  }
  if (cli_is_help(argv[0])) {
    fputs(usage_material, stdout);
    return 0;
  }
  if (!strcmp(argv[0], "fit")) return cmd_material_fit(argc - 1, argv + 1);
  fprintf(stderr, "setae material: unknown subcommand '%s' (only 'fit'; see 'setae material "
                  "--help')\n", ESC(b, argv[0]));
  return EXIT_INPUT;
}
