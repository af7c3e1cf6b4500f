/* sweep.c: 'setae sweep', a parameter map (setae/sweep.h): arguments, progress, SIGINT, the map
 * file, its figure, and (built with SETAE_MPI) the points handed out over MPI ranks. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#ifdef SETAE_HAVE_MPI
#include <mpi.h>
#endif

#include "cli.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/sweep.h"

#define EXIT_INTERRUPTED 130 /* as a shell reports a command ended by SIGINT */

static const char *usage_sweep =
    "usage: setae sweep SCENE --vary KEY=SPEC [--vary KEY=SPEC ...] --out MAP.csv\n"
    "                   [--plot MAP.png] [--samples N [--seed S]] [--threads N] [--rtol X]\n"
    "                   [--force] [--progress] [--format text|json]\n"
    "\n"
    "Runs SCENE once per point of a grid (or of a Latin hypercube) of scene parameters and\n"
    "writes one CSV row per point: the varied values, status, message, then every key of the\n"
    "summary that 'setae run' prints. A point that fails keeps its status (the error's name)\n"
    "and message and has no other cell; the sweep goes on.\n"
    "\n"
    "  --vary KEY=SPEC  a parameter and its values; SPEC is a:b:n (n values, linear), a:b:n:log\n"
    "                   (n values, geometric, 0 < a < b) or v1,v2,... Several --vary make a grid,\n"
    "                   the first key varying slowest. Keys: every numeric key of a scene\n"
    "                   file as SECTION.KEY (protocol.V, punch.R, adhesion.Gc, ...; 'setae help\n"
    "                   keys' lists them all)\n"
    "  -o, --out MAP.csv  the map file (written whole or not at all; a file, not '-')\n"
    "  --plot MAP.png   one key: the summary's Q_pulloff, t_inc, t_pulloff, t_end against it;\n"
    "                   two keys: a heat map of Q_pulloff with contours, failed points marked\n"
    "  --samples N      a Latin hypercube of N points over the ranges instead of the grid\n"
    "  --seed S         its seed (an integer >= 0, default 1)\n"
    "  --threads N      worker threads (default: every core)\n"
    "  --rtol X         the integrator's relative tolerance for every point\n"
    "  --force          run a design of more than 10000000 points\n"
    "  --progress       show progress on stderr even when it is not a terminal\n"
    "  --format F       the closing summary (map, plot, points, points_done, points_failed)\n"
    "                   as text (default) or json: one JSON object on one line, the same keys\n"
    "\n"
    "SIGINT stops the sweep: the points running finish, and the map holds the points finished,\n"
    "with a last line '# partial: K of N points finished (stopped)' (no file when none\n"
    "finished); exit status 130. A second SIGINT ends the program at once (the map is then not\n"
    "written), as SIGINT or SIGTERM does while the map or the figure is written: no file is left.\n"
    "The rows go, in grid order as they finish, to a scratch file beside the map (unlinked at\n"
    "once), so memory holds only the rows ahead of an unfinished point; when a row cannot be\n"
    "stored for lack of memory, the map holds the points finished, marked '(stopped: out of\n"
    "memory)', and the exit status is 3. Built with -DSETAE_MPI=ON, 'mpirun -n K setae sweep\n"
    "...' hands the points out to ranks 1..K-1 and rank 0 writes the map; without mpirun it\n"
    "runs here, with a note.\n"
    "Exit status 0 when the map was written (failed points included), 2 for bad input or an\n"
    "output that cannot be written, 3 out of memory, 130 when interrupted.\n";

typedef struct {
  const char *scene, *out, *plot;
  const char *vary[SETAE_SWEEP_KEYS_MAX + 1];
  size_t nvary;
  size_t samples;
  unsigned long seed;
  unsigned threads;
  double rtol;
  int force, progress;
  int json; /* --format json: the closing summary as one JSON object */
} sweep_args;

/* An integer in [lo, hi] written as a number. */
static int parse_uint(const char *t, double lo, double hi, double *v) {
  return setae_parse_number(t, v) == SETAE_NUMBER_OK && *v >= lo && *v <= hi && *v == floor(*v)
             ? 0
             : -1;
}

/* 0, 1 when the help was printed, or EXIT_INPUT after one line on stderr. */
static int parse_args(int argc, char **argv, sweep_args *a, int quiet) {
  char b[1024];
  memset(a, 0, sizeof *a);
  a->seed = 1;
  a->rtol = NAN;
  int seed_given = 0;
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i], *val = NULL;
    double v;
    int fbad = 0;
#define OPT(name, shrt) cli_opt(argc, argv, &i, (o = name), shrt, &val)
    if (cli_is_help(o)) {
      if (!quiet) fputs(usage_sweep, stdout);
      return 1;
    } else if (cli_flag("setae sweep", o, "--force", &fbad)) {
      if (fbad) return EXIT_INPUT;
      a->force = 1;
    } else if (cli_flag("setae sweep", o, "--progress", &fbad)) {
      if (fbad) return EXIT_INPUT;
      a->progress = 1;
    } else if (OPT("--vary", NULL) || OPT("--out", "-o") || OPT("--plot", NULL) ||
               OPT("--samples", NULL) || OPT("--seed", NULL) || OPT("--threads", NULL) ||
               OPT("--rtol", NULL) || OPT("--format", NULL)) {
#undef OPT
      if (!val) {
        if (!quiet)
          fprintf(stderr, "setae sweep: %s needs a value (see 'setae sweep --help')\n", o);
        return EXIT_INPUT;
      }
      if (!strcmp(o, "--format")) {
        a->json = !strcmp(val, "json");
        if (!a->json && strcmp(val, "text")) {
          if (!quiet) cli_parse_format("setae sweep", val);
          return EXIT_INPUT;
        }
        continue;
      }
      if (!strcmp(o, "--out") && cli_is_stdout(val)) {
        if (!quiet)
          fprintf(stderr, "setae sweep: --out -: the map's rows go to a scratch file beside it "
                          "as they finish, so the map is a file: name one\n");
        return EXIT_INPUT;
      }
      const char *bad = NULL;
      char vmsg[1200];
      if (!strcmp(o, "--vary")) {
        if (a->nvary == SETAE_SWEEP_KEYS_MAX)
          bad = "at most 8 keys in one sweep";
        else
          a->vary[a->nvary++] = val;
      } else if (!strcmp(o, "--out")) {
        a->out = val;
      } else if (!strcmp(o, "--plot")) {
        a->plot = val;
      } else if (!strcmp(o, "--samples")) {
        if (parse_uint(val, 1, 1e15, &v))
          bad = "expected an integer >= 1";
        else
          a->samples = (size_t)v;
      } else if (!strcmp(o, "--seed")) {
        if (parse_uint(val, 0, 4294967295.0, &v))
          bad = "expected an integer in [0, 4294967295]";
        else
          a->seed = (unsigned long)v, seed_given = 1;
      } else if (!strcmp(o, "--threads")) {
        if (parse_uint(val, 1, 4096, &v))
          bad = "expected an integer in [1, 4096]";
        else
          a->threads = (unsigned)v;
      } else if (cli_parse_tol("--rtol", val, 0, &a->rtol, vmsg, sizeof vmsg)) {
        if (!quiet) fprintf(stderr, "setae sweep: %s\n", vmsg);
        return EXIT_INPUT;
      }
      if (bad) {
        char vb[512];
        if (!quiet) fprintf(stderr, "setae sweep: %s: %s, got '%s'\n", o, bad, ESC(vb, val));
        return EXIT_INPUT;
      }
    } else if ((o = argv[i])[0] == '-' && o[1]) {
      if (!quiet)
        fprintf(stderr, "setae sweep: unknown option '%s' (see 'setae sweep --help')\n", ESC(b, o));
      return EXIT_INPUT;
    } else if (!a->scene) {
      a->scene = o;
    } else {
      if (!quiet) fprintf(stderr, "setae sweep: unexpected argument '%s'\n", ESC(b, o));
      return EXIT_INPUT;
    }
  }
  const char *missing = !a->scene   ? "a SCENE file"
                        : !a->nvary ? "--vary KEY=SPEC"
                        : !a->out   ? "--out MAP.csv"
                                    : NULL;
  if (missing) {
    if (!quiet)
      fprintf(stderr, "setae sweep: %s is required (see 'setae sweep --help')\n", missing);
    return EXIT_INPUT;
  }
  if (seed_given && !a->samples) {
    if (!quiet) fprintf(stderr, "setae sweep: --seed applies to --samples N only\n");
    return EXIT_INPUT;
  }
  if (cli_figure_check(quiet ? NULL : "setae sweep", "--plot", a->plot)) return EXIT_INPUT;
  if (a->plot && a->nvary > 2) {
    if (!quiet)
      fprintf(stderr, "setae sweep: --plot draws one or two varied keys, and %zu are given\n",
              a->nvary);
    return EXIT_INPUT;
  }
  return 0;
}

/* ---- progress on stderr ---- */
typedef struct {
  int on, tty;
  double t0, last;
} progress;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void progress_show(void *ctx, size_t done, size_t failed, size_t total) {
  progress *p = ctx;
  if (!p->on) return;
  double t = now_s();
  /* a terminal line at most 10 times a second, a log line once every 2 s, and the last */
  if (done < total && t - p->last < (p->tty ? 0.1 : 2.0)) return;
  p->last = t;
  double el = t - p->t0, rate = el > 0 ? (double)done / el : 0;
  char eta[32] = "?";
  if (rate > 0) snprintf(eta, sizeof eta, "%.0f s", (double)(total - done) / rate);
  fprintf(stderr, "%ssetae sweep: %zu/%zu points done, %zu failed, %.3g points/s, ETA %s%s",
          p->tty ? "\r" : "", done, total, failed, rate, eta, p->tty ? "\033[K" : "\n");
  fflush(stderr);
}

static void progress_end(progress *p) {
  if (p->on && p->tty) fputc('\n', stderr);
}

/* ---- SIGINT ----
 * Installed before the first output transaction begins and kept to the end, so a transaction's
 * handler (setae/io.h) passes SIGINT on to it. While the points run, the first SIGINT stops the
 * sweep (the points running finish, the map holds the points finished); any other SIGINT (a
 * second one, or one before or after the points, while the map or the figure is written) ends
 * the program as the default action would, after the temporary files are removed and gnuplot is
 * killed (setae_output_signal_exit). */
static setae_sweep *volatile g_sweep;
static volatile sig_atomic_t g_interrupted, g_running;

static void on_sigint(int sig) {
  if (g_running && !g_interrupted) {
    g_interrupted = 1;
    if (g_sweep) setae_sweep_request_stop(g_sweep);
    return;
  }
  setae_output_signal_exit(sig);
}

static void install_sigint(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
}

static void catch_sigint(setae_sweep *s) {
  g_sweep = s;
  g_running = 1;
}

static void release_sigint(void) {
  g_running = 0;
  g_sweep = NULL;
}

/* ---- the figure ---- */
/* What the figure needs of each point, gathered in one pass over the rows (setae_sweep_foreach:
 * most rows are no longer in memory): Q_pulloff, t_inc, t_pulloff, t_end (NaN where a point has
 * none), and whether the point failed. */
static const char *const plot_keys[4] = {"Q_pulloff", "t_inc", "t_pulloff", "t_end"};
typedef struct {
  double *q;              /* 4 per point */
  unsigned char *failed;  /* 1 per point */
} plot_data;

typedef struct {
  const setae_sweep *s;
  const char *png;
  int log_x, log_y; /* keys given as a:b:n:log */
  const char *final; /* the figure's own name (its extension names the format) */
  const plot_data *d;
} map_plot;

static int gather(void *ctx, const setae_sweep *s, size_t i) {
  plot_data *d = ctx;
  const char *st = setae_sweep_status(s, i);
  d->failed[i] = st && strcmp(st, "ok") != 0;
  for (int k = 0; k < 4; k++) {
    const char *c = setae_sweep_cell(s, i, plot_keys[k]);
    double v;
    d->q[4 * i + (size_t)k] = c && setae_parse_number(c, &v) == SETAE_NUMBER_OK ? v : NAN;
  }
  return 0;
}

static double cell_number(const map_plot *m, size_t i, int k) { return m->d->q[4 * i + (size_t)k]; }

static int failed_point(const map_plot *m, size_t i) { return m->d->failed[i]; }

static void put_num(FILE *f, double v) {
  if (isfinite(v))
    fprintf(f, "%.10g", v);
  else
    fputs("NaN", f);
}

/* issue 21: the scene's units for the figure's labels (set after the scene is read; NULL:
 * unnamed) */
static const char *plot_units[3];

/* The figure's title: QTY, the points, and "partial map" with the failed and missing counts
 * when some point has no value (as the 2-D map's key says, failed points are marked). */
static void map_title(FILE *f, const map_plot *m, const char *what) {
  const setae_sweep *s = m->s;
  size_t n = setae_sweep_npoints(s), nfail = 0, nmiss = 0;
  for (size_t i = 0; i < n; i++) {
    if (!setae_sweep_point_done(s, i)) nmiss++;
    else if (failed_point(m, i)) nfail++;
  }
  char t[512];
  if (nfail || nmiss)
    snprintf(t, sizeof t, "%s: partial map, %zu of %zu points without a value (%zu failed, %zu "
                          "missing)", what, nfail + nmiss, n, nfail, nmiss);
  else
    snprintf(t, sizeof t, "%s: %zu points", what, n);
  setae_gnuplot_string(f, t);
}

static int plot_1d(FILE *f, const map_plot *m) {
  const setae_sweep *s = m->s;
  size_t n = setae_sweep_npoints(s), nfail = 0;
  char b[512];
  double x;
  fputs("$data << EOD\n", f);
  for (size_t i = 0; i < n; i++) {
    if (!setae_sweep_point_done(s, i) || failed_point(m, i)) continue;
    setae_sweep_point(s, i, &x);
    put_num(f, x);
    for (int k = 0; k < 4; k++) {
      fputc(' ', f);
      put_num(f, cell_number(m, i, k));
    }
    fputc('\n', f);
  }
  fputs("EOD\n", f);
  for (size_t i = 0; i < n; i++) {
    if (!failed_point(m, i) || nfail++ >= 500) continue;
    setae_sweep_point(s, i, &x);
    fprintf(f, "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead lc rgb '#d62728' dt 2\n",
            x, x);
  }
  fputs("set multiplot layout 2,2 title ", f);
  map_title(f, m, "summary against the varied key");
  /* margins: no curve on the frame; the key below the data */
  fputs("\nset grid\nset key below\nset offsets graph 0.03, graph 0.03, graph 0.08, graph 0.08\n"
        "set xlabel ",
        f);
  cli_key_label(b, sizeof b, setae_sweep_key(s, 0), plot_units);
  setae_gnuplot_string(f, b);
  fputc('\n', f);
  if (m->log_x) fputs("set logscale x\n", f);
  const char *style = setae_sweep_is_lhs(s) ? "points pt 7 ps 0.7" : "linespoints pt 7 ps 0.7 lw 2";
  for (int k = 0; k < 4; k++) {
    cli_key_label(b, sizeof b, plot_keys[k], plot_units);
    fputs("set ylabel ", f);
    setae_gnuplot_string(f, b);
    fprintf(f, "\nplot $data using 1:%d with %s lc rgb '#3b528b' title '%s'", k + 2, style,
            plot_keys[k]);
    if (nfail) fputs(", 1/0 with lines lc rgb '#d62728' dt 2 title 'failed point'", f);
    fputc('\n', f);
  }
  fputs("unset multiplot\n", f);
  return ferror(f) ? 1 : 0;
}

/* The edges of the cells centred on the n values v (in any order: a list need not be sorted):
 * the midpoints between neighbours in value, geometric on a log axis; the outer edges mirror
 * the inner ones; a single value gets +-10 % (+-0.5 at 0). ord: n indices of scratch. */
static void cell_edges(const double *v, size_t n, int log_axis, double *lo, double *hi,
                       size_t *ord) {
  for (size_t k = 0; k < n; k++) ord[k] = k;
  for (size_t k = 1; k < n; k++) /* insertion sort: the axes are short */
    for (size_t j = k; j > 0 && v[ord[j - 1]] > v[ord[j]]; j--) {
      size_t t = ord[j];
      ord[j] = ord[j - 1];
      ord[j - 1] = t;
    }
  for (size_t r = 0; r < n; r++) {
    size_t k = ord[r];
    double left, right;
    if (n == 1) {
      double h = v[0] != 0 ? 0.1 * fabs(v[0]) : 0.5;
      left = log_axis ? v[0] / 1.25 : v[0] - h;
      right = log_axis ? v[0] * 1.25 : v[0] + h;
    } else {
      double ml = NAN, mr = NAN;
      if (r > 0) {
        double w = v[ord[r - 1]];
        ml = log_axis ? sqrt(w * v[k]) : 0.5 * (w + v[k]);
      }
      if (r + 1 < n) {
        double w = v[ord[r + 1]];
        mr = log_axis ? sqrt(w * v[k]) : 0.5 * (w + v[k]);
      }
      if (isnan(ml)) ml = log_axis ? v[k] * v[k] / mr : 2 * v[k] - mr;
      if (isnan(mr)) mr = log_axis ? v[k] * v[k] / ml : 2 * v[k] - ml;
      left = ml;
      right = mr;
    }
    lo[k] = left;
    hi[k] = right;
  }
}

/* ticks at the grid's values when there are few (a short log axis has no decade inside) */
static void grid_tics(FILE *f, const char *axis, const double *v, size_t n) {
  if (n > 12) return;
  fprintf(f, "set %stics (", axis);
  for (size_t k = 0; k < n; k++) fprintf(f, "%s'%.4g' %.10g", k ? ", " : "", v[k], v[k]);
  fputs(")\n", f);
}

static int plot_2d(FILE *f, const map_plot *m) {
  const setae_sweep *s = m->s;
  size_t n = setae_sweep_npoints(s), n1 = setae_sweep_dim(s, 1), nfail = 0;
  size_t n0 = n1 ? n / n1 : 0;
  int lhs = setae_sweep_is_lhs(s);
  char b[512];
  double x[2];
  double *v0 = NULL, *v1 = NULL, *e = NULL;
  size_t *ord = NULL;
  if (!lhs) {
    v0 = malloc((n0 + n1) * sizeof *v0);
    e = malloc(2 * (n0 + n1) * sizeof *e);
    ord = malloc((n0 + n1) * sizeof *ord);
    if (!v0 || !e || !ord) {
      free(v0);
      free(e);
      free(ord);
      return 1;
    }
    v1 = v0 + n0;
    for (size_t i = 0; i < n0; i++) setae_sweep_point(s, i * n1, x), v0[i] = x[0];
    for (size_t j = 0; j < n1; j++) setae_sweep_point(s, j, x), v1[j] = x[1];
    cell_edges(v0, n0, m->log_x, e, e + n0, ord);
    cell_edges(v1, n1, m->log_y, e + 2 * n0, e + 2 * n0 + n1, ord);
  }
  /* $grid: x y Q (the grid's rows for the contours); $cells: x y xlo xhi ylo yhi Q of the points
   * with a value */
  fputs("$grid << EOD\n", f);
  for (size_t i = 0; i < n; i++) {
    if (!lhs && i > 0 && i % n1 == 0) fputc('\n', f);
    setae_sweep_point(s, i, x);
    double qv = setae_sweep_point_done(s, i) ? cell_number(m, i, 0) : NAN;
    if (lhs && !isfinite(qv)) continue;
    fprintf(f, "%.10g %.10g ", x[0], x[1]);
    put_num(f, qv);
    fputc('\n', f);
  }
  fputs("EOD\n", f);
  if (!lhs) {
    fputs("$cells << EOD\n", f);
    for (size_t i = 0; i < n; i++) {
      double qv = setae_sweep_point_done(s, i) ? cell_number(m, i, 0) : NAN;
      if (!isfinite(qv)) continue;
      size_t r = i / n1, c = i % n1;
      fprintf(f, "%.10g %.10g %.10g %.10g %.10g %.10g %.10g\n", v0[r], v1[c], e[r], e[n0 + r],
              e[2 * n0 + c], e[2 * n0 + n1 + c], qv);
    }
    fputs("EOD\n", f);
  }
  fputs("$failed << EOD\n", f);
  for (size_t i = 0; i < n; i++) {
    if (!failed_point(m, i)) continue;
    setae_sweep_point(s, i, x);
    fprintf(f, "%.10g %.10g", x[0], x[1]);
    if (!lhs) {
      size_t r = i / n1, c = i % n1;
      fprintf(f, " %.10g %.10g %.10g %.10g", e[r], e[n0 + r], e[2 * n0 + c], e[2 * n0 + n1 + c]);
    }
    fputc('\n', f);
    nfail++;
  }
  fputs("EOD\nset xlabel ", f);
  cli_key_label(b, sizeof b, setae_sweep_key(s, 0), plot_units);
  setae_gnuplot_string(f, b);
  fputs("\nset ylabel ", f);
  cli_key_label(b, sizeof b, setae_sweep_key(s, 1), plot_units);
  setae_gnuplot_string(f, b);
  fputs("\nset title ", f);
  map_title(f, m, "Q_pulloff");
  cli_key_label(b, sizeof b, "Q_pulloff", plot_units);
  fputs("\nset cblabel ", f);
  setae_gnuplot_string(f, b);
  fputc('\n', f);
  cli_figure_palette(f);
  fputs("set key below horizontal height 1\nset grid front\n", f);
  if (lhs) {
    /* samples scattered over the box: one disc per point, margins round them */
    if (m->log_x) fputs("set logscale x\n", f);
    if (m->log_y) fputs("set logscale y\n", f);
    fputs("set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n", f);
    fprintf(f, "plot $grid using 1:2:3 with points pt 7 ps 1.5 lc palette title 'Q_pulloff (one "
               "sample)'%s\n",
            nfail ? ", $failed using 1:2 with points pt 2 ps 2 lw 2 lc rgb '#d62728' "
                    "title 'failed point'"
                  : "");
  } else {
    /* the contours of the grid as a table (in the data's coordinates), then one box per point
     * from the midpoints to its neighbours, the failed cells grey with a cross, the contours
     * labelled with their level */
    fputs("set contour base\nset cntrparam levels auto 8\nunset surface\nset table $cont\n"
          "splot $grid using 1:2:3 with lines notitle\nunset table\nunset contour\n",
          f);
    if (m->log_x) fputs("set logscale x\n", f);
    if (m->log_y) fputs("set logscale y\n", f);
    fputs("set autoscale fix\nset style fill solid 1.0 noborder\n", f);
    grid_tics(f, "x", v0, n0);
    grid_tics(f, "y", v1, n1);
    fputs("plot $cells using 1:2:3:4:5:6:7 with boxxyerror lc palette notitle, \\\n"
          "  $cont using 1:2 with lines lc rgb 'black' lw 1 title 'contours of Q_pulloff', \\\n"
          "  $cont every 1000::1 using 1:2:(sprintf('%.3g', $3)) with labels font ',8' "
          "textcolor rgb 'black' boxed notitle",
          f);
    if (nfail)
      fputs(", \\\n  $failed using 1:2:3:4:5:6 with boxxyerror fs solid 1.0 lc rgb 'gray70' "
            "title 'failed point', \\\n  $failed using 1:2 with points pt 2 ps 2 lw 2 "
            "lc rgb '#d62728' notitle",
            f);
    fputc('\n', f);
  }
  free(v0);
  free(e);
  free(ord);
  return ferror(f) ? 1 : 0;
}

static int map_script(FILE *f, const void *ctx) {
  const map_plot *m = ctx;
  if (cli_figure_open(f, m->final, m->png, 1000, 860)) return 1;
  return setae_sweep_nkeys(m->s) == 1 ? plot_1d(f, m) : plot_2d(f, m);
}

/* Whether the k-th --vary argument is a log range (its SPEC ends in ":log"). */
static int is_log(const char *arg) {
  size_t n = strlen(arg);
  return n > 4 && !strcmp(arg + n - 4, ":log");
}

/* Writes the map (and its figure) through one transaction. 0 or an exit status. */
static int write_outputs(const sweep_args *a, setae_sweep *s, int *drawn) {
  char err[1024];
  setae_output *o = NULL;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_protect(o, a->scene, err, sizeof err);
  if (!st) st = setae_output_add_sweep(o, a->out, s, err, sizeof err);
  int figure = 0;
  if (!st && a->plot) {
    const char *tmp = NULL;
    st = setae_output_reserve(o, a->plot, &tmp, err, sizeof err);
    if (!st) {
      char why[256] = "";
      size_t n = setae_sweep_npoints(s);
      plot_data d = {calloc(4 * n, sizeof *d.q), calloc(n, 1)};
      map_plot m = {s, tmp, is_log(a->vary[0]), a->nvary > 1 && is_log(a->vary[1]), a->plot, &d};
      if (!d.q || !d.failed)
        snprintf(why, sizeof why, "out of memory");
      else if (setae_sweep_foreach(s, gather, &d) != SETAE_OK)
        snprintf(why, sizeof why, "cannot read the rows back");
      else
        cli_draw(map_script, &m, tmp, why, sizeof why);
      free(d.q);
      free(d.failed);
      if (why[0]) {
        char b[512];
        fprintf(stderr, "setae sweep: no figure: %s\n", ESC(b, why));
        st = setae_output_discard(o, a->plot);
      } else {
        figure = 1;
      }
    }
  }
  if (!st) st = setae_output_commit(o, err, sizeof err);
  setae_output_abort(&o);
  if (st) {
    if (st == SETAE_ERR_NOMEM) snprintf(err, sizeof err, "out of memory writing the map");
    cli_report("setae sweep", err);
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  *drawn = figure;
  return 0;
}

/* The closing summary (text or --format json, the same keys): map, plot, and the point counts
 * when the sweep ended normally (counts 0: a map written after running out of memory). */
static int print_summary(const sweep_args *a, int figure, int counts, size_t n, size_t done,
                         size_t failed) {
  cli_kv k;
  cli_kv_begin(&k, stdout, a->json);
  cli_kv_text(&k, "map", a->out);
  if (figure) cli_kv_text(&k, "plot", a->plot);
  if (counts) {
    cli_kv_int(&k, "points", (long)n);
    cli_kv_int(&k, "points_done", (long)done);
    cli_kv_int(&k, "points_failed", (long)failed);
  }
  return cli_kv_end(&k, "setae sweep");
}

/* Loads the scene and builds the design; 0 or an exit status after one line (unless quiet). */
static int build(const sweep_args *a, setae_scene **scene, setae_sweep **sw, int quiet) {
  char err[1024];
  if (setae_scene_load(a->scene, scene, err, sizeof err)) {
    if (!quiet) cli_report("setae sweep", err);
    return EXIT_INPUT;
  }
  if (!isnan(a->rtol)) setae_scene_set_rtol(*scene, a->rtol);
  int st = setae_sweep_create(*scene, sw);
  if (st) {
    if (!quiet) {
      char m[512] = "";
      setae_scene_check(*scene, m, sizeof m);
      fprintf(stderr, "setae sweep: %s: %s\n", ESC(err, a->scene), m[0] ? m : setae_strerror(st));
    }
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  for (size_t k = 0; k < a->nvary && !st; k++)
    st = setae_sweep_add_vary(*sw, a->vary[k], err, sizeof err);
  if (!st && a->samples) st = setae_sweep_set_lhs(*sw, a->samples, a->seed);
  if (!st) st = setae_sweep_prepare(*sw, a->force, err, sizeof err);
  if (!st && a->threads) st = setae_sweep_set_threads(*sw, a->threads);
  if (st) {
    if (!quiet) {
      if (st == SETAE_ERR_NOMEM)
        fprintf(stderr, "setae sweep: out of memory\n");
      else
        cli_report("setae sweep", err);
    }
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  return 0;
}

/* The map and the figure can be written: checked before the points run (and nothing is left). */
static int preflight(const sweep_args *a) {
  char err[1024];
  setae_output *o = NULL;
  const char *tmp;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_protect(o, a->scene, err, sizeof err);
  if (!st) st = setae_output_reserve(o, a->out, &tmp, err, sizeof err);
  if (!st && a->plot) st = setae_output_reserve(o, a->plot, &tmp, err, sizeof err);
  setae_output_abort(&o);
  if (st) {
    if (st == SETAE_ERR_NOMEM) snprintf(err, sizeof err, "out of memory");
    cli_report("setae sweep", err);
    return EXIT_INPUT;
  }
  return 0;
}

/* After the points: the note on failed points, the map, the exit status. Out of memory, the
 * points finished are written all the same (marked partial), and the exit status is 3. */
static int finish(const sweep_args *a, setae_sweep *s, int run_st, const char *run_err) {
  size_t done = setae_sweep_ndone(s), n = setae_sweep_npoints(s), failed = setae_sweep_nfailed(s);
  char b[1024];
  if (run_st == SETAE_ERR_IO) { /* the rows' scratch file beside the map */
    fprintf(stderr, "setae sweep: %s: %s; no map written\n", ESC(b, a->out), run_err);
    return EXIT_INPUT;
  }
  if (run_st == SETAE_ERR_NOMEM) {
    cli_report("setae sweep", run_err);
    if (done == 0) return EXIT_SOLVER;
    int figure = 0, code = write_outputs(a, s, &figure);
    if (!code) code = print_summary(a, figure, 0, n, done, failed);
    if (!code)
      fprintf(stderr, "setae sweep: %s holds the %zu of %zu points finished (marked partial)\n",
              ESC(b, a->out), done, n);
    return code ? code : EXIT_SOLVER;
  }
  if (done == 0) {
    fprintf(stderr, "setae sweep: interrupted before any point finished; no map written\n");
    return EXIT_INTERRUPTED;
  }
  int figure = 0, code = write_outputs(a, s, &figure);
  if (!code) code = print_summary(a, figure, 1, n, done, failed);
  if (code) return code;
  if (failed)
    fprintf(stderr,
            "setae sweep: %zu of %zu points failed (their status and message are in the "
            "map)\n",
            failed, done);
  if (done < n) {
    fprintf(stderr, "setae sweep: interrupted: %s holds %zu of %zu points (marked partial)\n",
            ESC(b, a->out), done, n);
    return EXIT_INTERRUPTED;
  }
  return 0;
}

static int run_here(const sweep_args *a, setae_sweep *s) {
  progress p = {a->progress || isatty(2), isatty(2), now_s(), 0};
  setae_sweep_set_progress(s, progress_show, &p);
  char err[512] = "";
  catch_sigint(s);
  progress_show(&p, setae_sweep_ndone(s), setae_sweep_nfailed(s), setae_sweep_npoints(s));
  int st = setae_sweep_run(s, err, sizeof err);
  release_sigint();
  progress_end(&p);
  return finish(a, s, st, err);
}

#ifdef SETAE_HAVE_MPI
/* ---- over MPI: rank 0 hands out point indices, ranks 1.. run them and send the rows back;
 * rank 0 runs points itself while no row is waiting ---- */
enum { TAG_WORK = 1, TAG_ROW = 2, TAG_STOP = 3 };

static int mpi_worker(const setae_sweep *s) {
  signal(SIGINT, SIG_IGN); /* rank 0 decides when to stop */
  for (;;) {
    unsigned long long i;
    MPI_Status ms;
    MPI_Recv(&i, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &ms);
    if (ms.MPI_TAG == TAG_STOP) return 0;
    char *buf = NULL;
    size_t len = 0;
    if (setae_sweep_run_point(s, (size_t)i, &buf, &len) != SETAE_OK || len > (size_t)1 << 30) {
      free(buf);
      buf = NULL;
      len = 0; /* an empty row: rank 0 reports it */
    }
    MPI_Send(buf ? buf : "", (int)len, MPI_CHAR, 0, TAG_ROW, MPI_COMM_WORLD);
    free(buf);
  }
}

static int mpi_master(const sweep_args *a, setae_sweep *s, int size) {
  size_t n = setae_sweep_npoints(s), next = 0;
  int busy = 0, nomem = 0;
  /* each worker has up to AHEAD points queued (MPI keeps the order of one sender's messages),
   * so it starts its next point while rank 0 is busy; its rows come back in that order */
  enum { AHEAD = 2 };
  size_t *assigned = calloc((size_t)size * AHEAD, sizeof *assigned);
  int *queued = calloc((size_t)size, sizeof *queued);
  progress p = {a->progress || isatty(2), isatty(2), now_s(), 0};
  catch_sigint(s);
  progress_show(&p, 0, 0, n);
  if (!assigned || !queued) nomem = 1;
  for (int k = 0; k < AHEAD; k++)
    for (int r = 1; r < size && !nomem; r++) {
      if (next < n && !setae_sweep_stop_requested(s)) {
        unsigned long long i = next;
        assigned[(size_t)r * AHEAD + (size_t)queued[r]++] = next++;
        MPI_Send(&i, 1, MPI_UNSIGNED_LONG_LONG, r, TAG_WORK, MPI_COMM_WORLD);
        busy++;
      }
    }
  while (busy > 0 || (!nomem && next < n && !setae_sweep_stop_requested(s))) {
    MPI_Status ms;
    int len = 0, flag = 0;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_ROW, MPI_COMM_WORLD, &flag, &ms);
    if (!flag && !nomem && next < n && !setae_sweep_stop_requested(s)) {
      /* no row waiting: rank 0 runs the next point itself (a worker waits at most one point) */
      char *row = NULL;
      size_t rl = 0;
      size_t i = next++;
      if (setae_sweep_run_point(s, i, &row, &rl) != SETAE_OK ||
          setae_sweep_store_row(s, i, row, rl) != SETAE_OK)
        nomem = 1;
      free(row);
      progress_show(&p, setae_sweep_ndone(s), setae_sweep_nfailed(s), n);
      continue;
    }
    if (busy == 0) break;
    if (!flag) MPI_Probe(MPI_ANY_SOURCE, TAG_ROW, MPI_COMM_WORLD, &ms);
    MPI_Get_count(&ms, MPI_CHAR, &len);
    char *buf = malloc(len > 0 ? (size_t)len : 1);
    int r = ms.MPI_SOURCE;
    if (!buf) {
      MPI_Recv(NULL, 0, MPI_CHAR, r, TAG_ROW, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      nomem = 1;
    } else {
      MPI_Recv(buf, len, MPI_CHAR, r, TAG_ROW, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      size_t *q = assigned + (size_t)r * AHEAD;
      if (len == 0 || setae_sweep_store_row(s, q[0], buf, (size_t)len) != SETAE_OK) nomem = 1;
      for (int k = 1; k < queued[r]; k++) q[k - 1] = q[k]; /* the oldest point came back */
      queued[r]--;
      free(buf);
    }
    busy--;
    progress_show(&p, setae_sweep_ndone(s), setae_sweep_nfailed(s), n);
    if (!nomem && next < n && !setae_sweep_stop_requested(s)) {
      unsigned long long i = next;
      assigned[(size_t)r * AHEAD + (size_t)queued[r]++] = next++;
      MPI_Send(&i, 1, MPI_UNSIGNED_LONG_LONG, r, TAG_WORK, MPI_COMM_WORLD);
      busy++;
    }
  }
  release_sigint();
  progress_end(&p);
  for (int r = 1; r < size; r++) {
    unsigned long long z = 0;
    MPI_Send(&z, 1, MPI_UNSIGNED_LONG_LONG, r, TAG_STOP, MPI_COMM_WORLD);
  }
  free(assigned);
  free(queued);
  if (nomem) return finish(a, s, SETAE_ERR_NOMEM, "out of memory, or a rank could not run a point");
  return finish(a, s, SETAE_OK, "");
}

/* Started by mpirun (or another launcher that sets its rank variables)? */
static int under_mpi_launcher(void) {
  static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE",
                                     "MPI_LOCALNRANKS"};
  for (size_t k = 0; k < sizeof vars / sizeof vars[0]; k++)
    if (getenv(vars[k])) return 1;
  return 0;
}
#endif

int cli_sweep(int argc, char **argv) {
  sweep_args a;
  int rank = 0, size = 1, mpi = 0;
#ifdef SETAE_HAVE_MPI
  if (under_mpi_launcher()) {
    int prov;
    if (MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &prov) == MPI_SUCCESS) {
      mpi = 1;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
  }
#endif
  int code = parse_args(argc, argv, &a, rank != 0);
  struct sigaction old_int;
  int restore_int = 0;
  if (rank == 0) restore_int = sigaction(SIGINT, NULL, &old_int) == 0, install_sigint();
  setae_scene *scene = NULL;
  setae_sweep *s = NULL;
  if (!code) code = build(&a, &scene, &s, rank != 0);
  if (!code) setae_scene_units(scene, &plot_units[0], &plot_units[1], &plot_units[2]);
  if (!code && rank == 0) code = preflight(&a);
  if (!code && rank == 0) {
    /* the rows go to a scratch file beside the map as they finish in grid order (memory holds
     * only those ahead of an unfinished point) */
    char err[1024];
    int st = setae_sweep_spool(s, a.out, err, sizeof err);
    if (st) {
      char b[1024];
      fprintf(stderr, "setae sweep: %s: %s\n", ESC(b, a.out),
              st == SETAE_ERR_NOMEM ? "out of memory" : err);
      code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
    }
  }
#ifdef SETAE_HAVE_MPI
  if (mpi) {
    /* every rank learns whether rank 0 goes on (its checks are the ones reported) */
    int any = code, worst = 0;
    MPI_Allreduce(&any, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (worst && !code) {
      if (rank == 0)
        fprintf(stderr, "setae sweep: another rank could not read the scene or build the "
                        "design\n");
      code = worst;
    }
  }
  if (!code && mpi && size > 1) {
    code = rank == 0 ? mpi_master(&a, s, size) : mpi_worker(s);
  } else
#endif
  {
    if (!code && rank == 0) {
#ifdef SETAE_HAVE_MPI
      if (!mpi)
        fprintf(stderr, "setae sweep: note: not started by mpirun; running on this machine's "
                        "threads\n");
#endif
      code = run_here(&a, s);
    }
  }
  setae_sweep_free(&s);
  setae_scene_free(&scene);
  if (restore_int) sigaction(SIGINT, &old_int, NULL);
#ifdef SETAE_HAVE_MPI
  if (mpi) MPI_Finalize();
#endif
  (void)mpi;
  (void)size;
  return code == 1 ? 0 : code;
}
