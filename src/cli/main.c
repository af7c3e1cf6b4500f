/* main.c: the setae command line, a thin client of libsetae (parse arguments, call, print). */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "setae/version.h"

extern char **environ;

/* The exit status of a failed setae_solver_run: a failed numerical solve (or memory) is the
 * solver's; a scene the solver refuses before integrating (a scale it cannot resolve, a DAE too
 * large) is bad input. A run that succeeds has passed the library's finiteness check of every
 * result (setae_solver_run), so nothing here checks it again. */
int cli_run_exit_code(int st) {
  return st == SETAE_ERR_SOLVER || st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
}

/* One line on stderr: "PREFIX: MESSAGE" with the whole message escaped (library messages
 * already escape what they echo; escaping again changes nothing there). */
void cli_report(const char *prefix, const char *msg) {
  char b[2048];
  fprintf(stderr, "%s: %s\n", prefix, ESC(b, msg));
}

static const char *usage_main =
    "usage: setae COMMAND [ARGS]\n"
    "\n"
    "Viscoelastic adhesive contact of a rigid punch with a fibrillar (Winkler-type) surface.\n"
    "\n"
    "commands:\n"
    "  run FILE [--out CSV] [--rtol X] [--pressure-at T1,T2,... --pressure-out CSV]\n"
    "           [--method M] [--linalg L] [--pillars-at T1,T2,... --pillars-out CSV]\n"
    "           [--format text|json]\n"
    "                                    solve the scene in FILE, print the summary\n"
    "  compare SCENE MATERIAL... [--out-dir DIR]\n"
    "                                    run SCENE once per material file, tabulate and chart\n"
    "  material fit DATA.csv --out MATERIAL.ini [--terms N|auto] [--plot PNG] [--units LIST]\n"
    "                                    fit a Prony material to E(t) or E', E'' (DMA) data\n"
    "  fit SCENE DATA.csv [SCENE2 DATA2.csv ...] --vary KEY[,KEY...] [--start V[,V...]]\n"
    "      [--weights W] [--rtol X] [--plot PNG] [--out FITTED.ini[,...]]\n"
    "                                    fit scene parameters to force curves Q(t) or Q(delta)\n"
    "  sweep SCENE --vary KEY=SPEC [--vary ...] --out MAP.csv [--plot PNG]\n"
    "                                    run SCENE over a grid of parameters, one row per point\n"
    "  formulas SCENE [--format text|json]\n"
    "                                    the paper's closed forms, the converged answer, a verdict\n"
    "\n"
    "options:\n"
    "  -h, --help      this help; 'setae run --help' for the run command, 'setae material\n"
    "                  --help' for the material fit\n"
    "  --version       print the version\n";

static const char *usage_run =
    "usage: setae run FILE [--out CSV] [--rtol X]\n"
    "                 [--pressure-at T1,T2,... --pressure-out CSV [--pressure-points N]]\n"
    "                 [--method ida|recurrence|reduced|auto] [--linalg dense|fft|auto]\n"
    "                 [--pillars-at T1,T2,... --pillars-out CSV] [--format text|json]\n"
    "                 [--steps-per-scale K] [--fft-threads K] [--fft-wisdom FILE]\n"
    "                 [--avalanches-out CSV]\n"
    "\n"
    "Solves the scene file FILE (INI format, see README.md) and prints the summary as\n"
    "'key = value' lines on stdout (or one JSON object: --format json). The time history\n"
    "goes to CSV (default: the scene file's name with .csv, in the current directory), with\n"
    "the columns t,delta,a,Q,phase, or for a discrete pillar array ([foundation] type =\n"
    "discrete) t,delta,a,Q,n_attached.\n"
    "\n"
    "  --out CSV   where to write the time history\n"
    "  --rtol X    relative tolerance of the integrator (overrides [solver] rtol), one number\n"
    "              in [1e-14, 1e-2] written as in scene files (no hex, no blanks)\n"
    "  --format F  text (default): 'key = value' lines; json: the same keys in the same order\n"
    "              as one JSON object on one line: numbers as JSON numbers that read back as\n"
    "              the same double, nan as null, integers as integers, text as strings\n"
    "\n"
    "Homogenized scenes (winkler, fibrillar) only:\n"
    "  --pressure-at T1,T2,...   times >= 0, non-decreasing, at which to write the pressure\n"
    "                            profile p(r,t)\n"
    "  --pressure-out CSV        where to write them (columns t,r,p; r from 0 to a(t))\n"
    "  --pressure-points N       points per profile, 2 to 1000000 (default 101)\n"
    "  --summary-only            the summary alone: no time history is stored or written\n"
    "                            (no CSV; not with --out)\n"
    "\n"
    ;
/* the second half of usage_run (one string literal may hold at most 4095 characters in C99) */
static const char *usage_run_discrete =
    "Discrete scenes only:\n"
    "  --method M                the time integrator: ida, recurrence, reduced or auto (default)\n"
    "  --linalg L                the attached-set solves: dense, fft or auto (default)\n"
    "  --steps-per-scale K       --method recurrence only: its fixed step dt = t_s/K (t_s the\n"
    "                            shortest time scale; default 20, K in [1, 1e9]); its error is\n"
    "                            second order in dt, and --rtol does not apply to it\n"
    "  --fft-threads K           threads of the FFT products (1 to 64, default 1; FFTW still\n"
    "                            picks one where that is faster; see README, Speed)\n"
    "  --fft-wisdom FILE         FFTW's measured plans: read from FILE when it exists, and\n"
    "                            FILE written (with this run's plans added) when the run\n"
    "                            succeeds; a run of the same patch size then does not measure\n"
    "                            them again, and runs with the same FILE repeat bit for bit\n"
    "  --pillars-at T1,T2,...    times >= 0, non-decreasing, at which to write every pillar\n"
    "  --pillars-out CSV         where to write them (columns t,x,y,P,delta,state,strength:\n"
    "                            strength the pillar's P_c or dl_max); where gnuplot is\n"
    "                            installed, a map of the pillar forces P goes\n"
    "                            beside it (CSV with .png for .csv): one panel per time (the\n"
    "                            last time only for more than 6)\n"
    "  --avalanches-out CSV      one row per detachment event (columns t,delta,Q_before,\n"
    "                            Q_after,size,r_min,r_max,clusters: the force just before and\n"
    "                            after, the pillars lost, their radius band from the punch\n"
    "                            centre and their connected groups on the lattice); where\n"
    "                            gnuplot is installed, the size distribution on log-log axes\n"
    "                            goes beside it (CSV with .png for .csv)\n"
    "\n"
    "Output files are written to temporary files beside them and renamed into place only when\n"
    "all of them are complete. An existing output that is not a regular file (a symbolic link,\n"
    "FIFO, device or directory), or that is the scene file itself, is refused.\n"
    "\n"
    "Exit status: 0 on success, 2 for bad input (command line, scene file, output path, a\n"
    "scene that no pillar touches), 3 if the integrator failed or gave a value that is not\n"
    "finite. On failure no output file is written or changed.\n";

static const char *usage_compare =
    "usage: setae compare SCENE MATERIAL... [--out-dir DIR] [--rtol X]\n"
    "\n"
    "Runs the scene file SCENE once for each MATERIAL file (a file with a [material] section, or\n"
    "a scene file whose material is taken). Writes DIR/<material>.csv (t,delta,a,Q,phase) for\n"
    "each, prints one table row per material (t_inc, Q_pulloff, t_end, ...) and, where gnuplot\n"
    "is installed, charts a(t), Q(t) and Q against delta0 together in DIR/compare.png (the\n"
    "script is kept as DIR/compare.gp). Materials whose base names are the same (compared\n"
    "without regard to case) get <name>-2.csv, <name>-3.csv, ... in the order given, and the\n"
    "table shows those names. DIR defaults to compare_<scene name>. Progress goes to stderr.\n"
    "All files are written together at the end, or none (see 'setae run --help'); the exit\n"
    "status is that of 'setae run'.\n";

/* ---- command-line values ---------------------------------------------------------------- */

/* Status of ARG as exactly one number in the scene files' grammar (setae_parse_number), with no
 * blanks around it: SETAE_NUMBER_OK, _MALFORMED, _NONFINITE, or 3 for surrounding blanks. */
static int cli_number(const char *arg, double *out) {
  size_t n = strlen(arg);
  if (n && (isspace((unsigned char)arg[0]) || isspace((unsigned char)arg[n - 1]))) return 3;
  return (int)setae_parse_number(arg, out);
}

static const char *number_why(int st) {
  return st == 3                        ? " (blanks around it)"
         : st == SETAE_NUMBER_NONFINITE ? " (not a finite number)"
         : st == SETAE_NUMBER_MALFORMED ? " (not a number)"
                                        : " (out of range)";
}

int cli_parse_tol(const char *opt, const char *arg, int zero_ok, double *out, char *msg,
                  size_t msglen) {
  char b[1024];
  double v = 0;
  int st = arg ? cli_number(arg, &v) : SETAE_NUMBER_MALFORMED;
  if (st == SETAE_NUMBER_OK && ((v >= 1e-14 && v <= 1e-2) || (zero_ok && v == 0))) {
    *out = v;
    return 0;
  }
  snprintf(msg, msglen, "%s: expected one number in [1e-14, 1e-2]%s, got '%s'%s", opt,
           zero_ok ? " or 0" : "", arg ? ESC(b, arg) : "", number_why(st));
  return 1;
}

/* --rtol: one number in [1e-14, 1e-2]. On error prints one line naming cmd and returns 1. */
static int parse_rtol(const char *cmd, const char *arg, double *out) {
  char msg[1200];
  if (!arg) {
    fprintf(stderr, "%s: --rtol needs a value: a number in [1e-14, 1e-2]\n", cmd);
    return 1;
  }
  if (cli_parse_tol("--rtol", arg, 0, out, msg, sizeof msg)) {
    fprintf(stderr, "%s: %s\n", cmd, msg);
    return 1;
  }
  return 0;
}

/* --pressure-at / --pillars-at (OPT) "T1,T2,...": finite times >= 0 in non-decreasing order.
 * Returns the count and the list in *out (the caller's), or 0 after printing one line. */
static size_t parse_times(const char *opt, const char *arg, double **out) {
  static const char *want = "expected times >= 0 separated by commas, in non-decreasing order";
  char b[1024], b2[512];
  *out = NULL;
  if (!arg) {
    fprintf(stderr, "setae run: %s needs a value: %s\n", opt, want);
    return 0;
  }
  size_t len = strlen(arg), cap = 1;
  for (const char *p = arg; *p; p++) cap += *p == ',';
  double *t = malloc(cap * sizeof *t);
  char *copy = malloc(len + 1);
  if (!t || !copy) {
    fprintf(stderr, "setae run: %s: out of memory\n", opt);
    free(t);
    free(copy);
    return 0;
  }
  memcpy(copy, arg, len + 1);
  size_t n = 0;
  char *p = copy;
  for (;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    double v = 0;
    int st = cli_number(p, &v);
    const char *why = st ? number_why(st)
                      : v < 0 ? " (negative)"
                      : n && v < t[n - 1] ? " (smaller than the time before it)"
                                          : NULL;
    if (why) {
      fprintf(stderr, "setae run: %s: %s, got '%s': time %zu is '%s'%s\n", opt, want,
              ESC(b, arg), n + 1, ESC(b2, p), why);
      free(t);
      free(copy);
      return 0;
    }
    t[n++] = v;
    if (!comma) break;
    p = comma + 1;
  }
  free(copy);
  *out = t;
  return n;
}

/* --pressure-points: digits only, 2 to 1000000. Returns 0 after printing one line. */
static long parse_points(const char *arg) {
  char b[1024];
  long v = 0;
  const char *p = arg;
  for (; p && *p >= '0' && *p <= '9' && v <= 1000000; p++) v = 10 * v + (*p - '0');
  if (!arg || p == arg || *p || v < 2 || v > 1000000) {
    if (!arg)
      fprintf(stderr, "setae run: --pressure-points needs a value: an integer from 2 to 1000000\n");
    else
      fprintf(stderr, "setae run: --pressure-points: expected an integer from 2 to 1000000 "
                      "(digits only), got '%s'\n", ESC(b, arg));
    return 0;
  }
  return v;
}

/* --steps-per-scale: a number in [1, 1e9] written as in scene files. On error prints one line
 * and returns 1. */
static int parse_steps_per_scale(const char *arg, double *out) {
  char b[1024];
  double v = 0;
  int st;
  if (!arg) {
    fprintf(stderr, "setae run: --steps-per-scale needs a value: a number in [1, 1e9]\n");
    return 1;
  }
  st = cli_number(arg, &v);
  if (st != SETAE_NUMBER_OK || !(v >= 1 && v <= 1e9)) {
    fprintf(stderr, "setae run: --steps-per-scale: expected one number in [1, 1e9], got '%s'%s\n",
            ESC(b, arg), number_why(st));
    return 1;
  }
  *out = v;
  return 0;
}

/* --method / --linalg (OPT): one of the n names; returns its index, or -1 after one line. */
static int parse_choice(const char *opt, const char *arg, const char *const names[], int n,
                        const char *want) {
  char b[1024];
  for (int k = 0; arg && k < n; k++)
    if (!strcmp(arg, names[k])) return k;
  if (!arg)
    fprintf(stderr, "setae run: %s needs a value: %s\n", opt, want);
  else
    fprintf(stderr, "setae run: %s: expected %s, got '%s'\n", opt, want, ESC(b, arg));
  return -1;
}

/* The last component of path without its extension (a leading dot is kept); the caller's. */
char *cli_base_name(const char *path) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  size_t n = strlen(b);
  const char *dot = strrchr(b, '.');
  if (dot && dot != b) n = (size_t)(dot - b);
  char *out = malloc(n + 1);
  if (!out) return NULL;
  memcpy(out, b, n);
  out[n] = '\0';
  return out;
}

/* a + b as a new string (the caller's), NULL when out of memory */
char *cli_concat3(const char *a, const char *b, const char *c) {
  size_t na = strlen(a), nb = strlen(b), nc = strlen(c);
  char *s = malloc(na + nb + nc + 1);
  if (!s) return NULL;
  memcpy(s, a, na);
  memcpy(s + na, b, nb);
  memcpy(s + na + nb, c, nc + 1);
  return s;
}

/* ---- setae run ------------------------------------------------------------------------ */

/* Refuses bad output paths before a long run: a transaction that reserves them and is then
 * abandoned (the same checks as the real one after the run, which makes them again). */
static int preflight(const char *scene, const char *csv, const char *pout, char *err,
                     size_t errlen) {
  setae_output *o = NULL;
  const char *tmp;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_protect(o, scene, err, errlen);
  if (!st && csv) st = setae_output_reserve(o, csv, &tmp, err, errlen);
  if (!st && pout) st = setae_output_reserve(o, pout, &tmp, err, errlen);
  setae_output_abort(&o);
  return st;
}

/* The command line of 'setae run'. */
typedef struct {
  const char *file, *out;
  const char *pressure_out, *pillars_out;
  double rtol;                    /* NaN: the scene's */
  double steps_per_scale;         /* NaN: the engine's default */
  int fft_threads;                /* --fft-threads, 0: not given */
  const char *fft_wisdom;         /* --fft-wisdom FILE, or NULL */
  const char *avalanches_out;     /* --avalanches-out CSV, or NULL */
  double *pressure_t, *pillar_t;  /* owned (run_args_free) */
  size_t npressure_t, npillar_t;
  long pressure_points;
  setae_discrete_method method;
  setae_discrete_linalg linalg;
  const char *homogenized_only;   /* the first option given that only that engine has */
  const char *discrete_only;      /* the same for the discrete engine */
  int json;                       /* --format json */
  int summary_only;               /* --summary-only: no rows, no CSV */
} run_args;

static void run_args_free(run_args *a) {
  free(a->pressure_t);
  free(a->pillar_t);
  a->pressure_t = a->pillar_t = NULL;
}

/* Parses the options of 'setae run' into a (freed by the caller in every case): 0, 1 when the
 * help was printed, or EXIT_INPUT after one line on stderr. */
static int parse_run_args(int argc, char **argv, run_args *a) {
  static const char *const methods[] = {"auto", "ida", "recurrence", "reduced"};
  static const setae_discrete_method method_ids[] = {SETAE_DISCRETE_AUTO, SETAE_DISCRETE_IDA,
                                                     SETAE_DISCRETE_RECURRENCE,
                                                     SETAE_DISCRETE_REDUCED};
  static const char *const linalgs[] = {"auto", "dense", "fft"};
  static const setae_discrete_linalg linalg_ids[] = {
      SETAE_DISCRETE_LINALG_AUTO, SETAE_DISCRETE_LINALG_DENSE, SETAE_DISCRETE_LINALG_FFT};
  char b[1024];
  *a = (run_args){.rtol = NAN, .steps_per_scale = NAN, .pressure_points = 101};
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
    int bad = 0, k;
    if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
      fputs(usage_run, stdout);
      fputs(usage_run_discrete, stdout);
      return 1;
    } else if (!strcmp(o, "--out") || !strcmp(o, "--pressure-out") ||
               !strcmp(o, "--pillars-out")) {
      if (!val) {
        fprintf(stderr, "setae run: %s needs a file name\n", o);
        bad = 1;
      } else if (!strcmp(o, "--out")) {
        a->out = val;
      } else if (!strcmp(o, "--pressure-out")) {
        a->pressure_out = val;
        if (!a->homogenized_only) a->homogenized_only = o;
      } else {
        a->pillars_out = val;
        if (!a->discrete_only) a->discrete_only = o;
      }
      i++;
    } else if (!strcmp(o, "--rtol")) {
      bad = parse_rtol("setae run", val, &a->rtol);
      i++;
    } else if (!strcmp(o, "--pressure-at")) {
      free(a->pressure_t);
      bad = !(a->npressure_t = parse_times(o, val, &a->pressure_t));
      if (!a->homogenized_only) a->homogenized_only = o;
      i++;
    } else if (!strcmp(o, "--pressure-points")) {
      bad = !(a->pressure_points = parse_points(val));
      if (!a->homogenized_only) a->homogenized_only = o;
      i++;
    } else if (!strcmp(o, "--pillars-at")) {
      free(a->pillar_t);
      bad = !(a->npillar_t = parse_times(o, val, &a->pillar_t));
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (!strcmp(o, "--summary-only")) {
      a->summary_only = 1;
      if (!a->homogenized_only) a->homogenized_only = o;
    } else if (!strcmp(o, "--method")) {
      k = parse_choice(o, val, methods, 4, "'ida', 'recurrence', 'reduced' or 'auto'");
      if (!(bad = k < 0)) a->method = method_ids[k];
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (!strcmp(o, "--avalanches-out")) {
      if (!val) {
        fprintf(stderr, "setae run: --avalanches-out needs a file name\n");
        bad = 1;
      }
      a->avalanches_out = val;
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (!strcmp(o, "--fft-wisdom")) {
      if (!val) {
        fprintf(stderr, "setae run: --fft-wisdom needs a file name\n");
        bad = 1;
      }
      a->fft_wisdom = val;
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (!strcmp(o, "--fft-threads")) {
      double v = 0;
      int ns = val ? cli_number(val, &v) : SETAE_NUMBER_OK;
      if (!val || ns != SETAE_NUMBER_OK || !(v >= 1 && v <= 64) || v != floor(v)) {
        fprintf(stderr, "setae run: --fft-threads: expected a whole number from 1 to 64, got "
                        "'%s'%s\n", val ? ESC(b, val) : "", val ? number_why(ns) : " (no value)");
        bad = 1;
      } else {
        a->fft_threads = (int)v;
      }
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (!strcmp(o, "--steps-per-scale")) {
      bad = parse_steps_per_scale(val, &a->steps_per_scale);
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (!strcmp(o, "--format")) {
      static const char *const formats[] = {"text", "json"};
      k = parse_choice(o, val, formats, 2, "'text' or 'json'");
      if (!(bad = k < 0)) a->json = k == 1;
      i++;
    } else if (!strcmp(o, "--linalg")) {
      k = parse_choice(o, val, linalgs, 3, "'dense', 'fft' or 'auto'");
      if (!(bad = k < 0)) a->linalg = linalg_ids[k];
      if (!a->discrete_only) a->discrete_only = o;
      i++;
    } else if (o[0] == '-') {
      fprintf(stderr, "setae run: unknown option '%s' (see 'setae run --help')\n", ESC(b, o));
      bad = 1;
    } else if (!a->file) {
      a->file = o;
    } else {
      fprintf(stderr, "setae run: one scene file only, got '%s' too\n", ESC(b, o));
      bad = 1;
    }
    if (bad) return EXIT_INPUT;
  }
  if (!a->file) {
    fputs(usage_run, stderr);
    fputs(usage_run_discrete, stderr);
    return EXIT_INPUT;
  }
  if (!a->npressure_t != !a->pressure_out) {
    fprintf(stderr, "setae run: --pressure-at and --pressure-out go together\n");
    return EXIT_INPUT;
  }
  if (a->summary_only && a->out) {
    fprintf(stderr, "setae run: --summary-only writes no time history, so not with --out\n");
    return EXIT_INPUT;
  }
  if (!a->npillar_t != !a->pillars_out) {
    fprintf(stderr, "setae run: --pillars-at and --pillars-out go together\n");
    return EXIT_INPUT;
  }
  /* the recurrence steps at a fixed dt: a tolerance it would not use is refused, not printed */
  if (a->method == SETAE_DISCRETE_RECURRENCE && !isnan(a->rtol)) {
    fprintf(stderr, "setae run: --rtol does not apply to --method recurrence, which steps at the "
                    "fixed dt = t_s/K (second order in dt): set K with --steps-per-scale\n");
    return EXIT_INPUT;
  }
  if (a->method != SETAE_DISCRETE_RECURRENCE && !isnan(a->steps_per_scale)) {
    fprintf(stderr, "setae run: --steps-per-scale sets the step of --method recurrence only "
                    "(IDA adapts its step to --rtol)\n");
    return EXIT_INPUT;
  }
  return 0;
}

int cli_json_start(setae_json **j, size_t n, const char *const keys[],
                   const char *const values[]) {
  int st = setae_json_create(j);
  setae_summary_visitor v = st ? (setae_summary_visitor){0} : setae_json_visitor(*j);
  for (size_t k = 0; k < n && !st; k++)
    if (values[k]) v.text(v.ctx, keys[k], values[k]);
  return st;
}

/* --format json of a homogenized run: the keys the text output has, in its order (scene, csv,
 * pressure_csv when written, then the summary's), in *json (the caller's). */
static int homogenized_json(const setae_scene *scene, const setae_solver *sv, const char *file,
                            const char *csv, const char *pout, char **json) {
  static const char *const keys[] = {"scene", "csv", "pressure_csv"};
  const char *const values[] = {file, csv, pout};
  setae_json *j = NULL;
  int st = cli_json_start(&j, 3, keys, values);
  if (!st) {
    setae_summary_visitor v = setae_json_visitor(j);
    setae_summary_visit(scene, sv, &v);
    st = setae_json_print(j, json);
  }
  setae_json_free(&j);
  return st;
}

/* 'setae run' on a homogenized (Winkler or fibrillar) scene. */
static int run_homogenized(const setae_scene *scene, const run_args *a) {
  const char *file = a->file, *out = a->out, *pout = a->pressure_out;
  char err[1024];
  char *csv = out || a->summary_only ? NULL : cli_base_name(file);
  if (csv) {
    char *c = cli_concat3(csv, ".csv", "");
    free(csv);
    csv = c;
  }
  const char *csv_path = out ? out : csv; /* NULL with --summary-only */
  setae_solver *sv = NULL;
  setae_output *o = NULL;
  int code = 0, st;
  char fb[1024], ob[1024];
  char *json = NULL; /* --format json: the summary, made before anything is written */
  ESC(fb, file);
  if (!csv_path && !a->summary_only) {
    fprintf(stderr, "setae: %s: out of memory\n", fb);
    code = EXIT_SOLVER;
  } else if ((st = preflight(file, csv_path, pout, err, sizeof err)) != SETAE_OK) {
    if (st == SETAE_ERR_NOMEM)
      fprintf(stderr, "setae: %s: out of memory\n", fb);
    else
      cli_report("setae", err);
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  } else if ((st = setae_solver_create(scene, &sv)) != SETAE_OK ||
             (st = setae_solver_set_summary_only(sv, a->summary_only)) != SETAE_OK ||
             (a->npressure_t && (st = setae_solver_set_pressure_times(
                                     sv, a->npressure_t, a->pressure_t,
                                     (size_t)a->pressure_points)))) {
    fprintf(stderr, "setae: %s: %s\n", fb, setae_strerror(st));
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  } else if ((st = setae_solver_run(sv)) != SETAE_OK) {
    fprintf(stderr, "setae: %s: %s: %s\n", fb, setae_strerror(st),
            ESC(ob, setae_solver_message(sv)));
    code = cli_run_exit_code(st);
  } else if ((st = setae_output_begin(&o)) || (st = setae_output_set_units(o, scene)) ||
             (st = setae_output_protect(o, file, err, sizeof err)) ||
             (csv_path && (st = setae_output_add_csv(o, csv_path, sv, err, sizeof err))) ||
             (pout && (st = setae_output_add_pressure_csv(o, pout, sv, err, sizeof err))) ||
             (a->json && (st = homogenized_json(scene, sv, file, csv_path, pout, &json))) ||
             (st = setae_output_commit(o, err, sizeof err))) {
    if (st == SETAE_ERR_NOMEM)
      fprintf(stderr, "setae: %s: out of memory\n", fb);
    else
      cli_report("setae", err);
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  } else if (json) {
    printf("%s\n", json);
  } else {
    fprintf(stdout, "scene = %s\n", fb);
    if (csv_path) fprintf(stdout, "csv = %s\n", ESC(ob, csv_path));
    if (pout) fprintf(stdout, "pressure_csv = %s\n", ESC(ob, pout));
    setae_print_summary(stdout, scene, sv);
  }
  setae_output_abort(&o);
  free(json);
  free(csv);
  setae_solver_free(&sv);
  return code;
}

/* setae run: parse, load the scene, refuse the other engine's options, run on the engine the
 * scene's foundation picks. */
static int cmd_run(int argc, char **argv) {
  run_args a;
  int code = parse_run_args(argc, argv, &a);
  if (code) {
    run_args_free(&a);
    return code == 1 ? 0 : code;
  }
  char err[1024], fb[1024];
  setae_scene *scene = NULL;
  if (setae_scene_load(a.file, &scene, err, sizeof err)) {
    cli_report("setae", err);
    run_args_free(&a);
    return EXIT_INPUT;
  }
  int discrete = setae_scene_foundation(scene) == SETAE_FOUNDATION_DISCRETE;
  if (discrete && a.homogenized_only) {
    fprintf(stderr, "setae run: %s applies to the homogenized engine only, and %s is a discrete "
                    "scene ([foundation] type = discrete)\n", a.homogenized_only, ESC(fb, a.file));
    code = EXIT_INPUT;
  } else if (!discrete && a.discrete_only) {
    fprintf(stderr, "setae run: %s applies to discrete scenes only ([foundation] type = "
                    "discrete), and %s is not one\n", a.discrete_only, ESC(fb, a.file));
    code = EXIT_INPUT;
  } else {
    if (!isnan(a.rtol)) setae_scene_set_rtol(scene, a.rtol);
    if (discrete) {
      cli_discrete_opts d = {a.file,     a.out,    a.pillars_out, a.pillar_t,
                             a.npillar_t, a.method, a.linalg,      a.steps_per_scale,
                             a.json,     a.fft_threads, a.fft_wisdom, a.avalanches_out};
      code = cli_run_discrete(scene, &d);
    } else {
      code = run_homogenized(scene, &a);
    }
  }
  run_args_free(&a);
  setae_scene_free(&scene);
  return code;
}

/* ---- setae compare -------------------------------------------------------------------- */

/* the summary's value, printed as the run command prints it */
static void cell(double v) {
  if (isnan(v))
    printf(" %16s", "nan");
  else
    printf(" %16.9g", v);
}

static int stem_taken(int k, char *const stems[], const char *stem) {
  for (int j = 0; j < k; j++)
    if (!strcasecmp(stems[j], stem)) return 1;
  return 0;
}

/* The CSV stems of the materials: each path's base name; the n-th material (n >= 2) whose base
 * name equals an earlier one (ignoring case, for case-insensitive file systems) gets NAME-n, or
 * the next free number when that stem is taken too. Says so on stderr. Returns 0, or 1 when out
 * of memory. */
static int material_stems(int nm, const char *const paths[], char *stems[]) {
  char b1[512], b2[512], b3[512];
  char **base = calloc((size_t)nm, sizeof *base);
  int fail = !base;
  for (int k = 0; k < nm && !fail; k++) {
    base[k] = cli_base_name(paths[k]);
    if (base[k] && !*base[k]) {
      free(base[k]);
      base[k] = cli_concat3("material", "", "");
    }
    if (!base[k]) {
      fail = 1;
      break;
    }
    unsigned long v = 1; /* this is the v-th material of its base name */
    int first = -1;
    for (int j = 0; j < k; j++)
      if (!strcasecmp(base[j], base[k])) {
        if (first < 0) first = j;
        v++;
      }
    char *stem = cli_concat3(base[k], "", "");
    while (stem && stem_taken(k, stems, stem)) {
      char num[32];
      if (v < 2) v = 2;
      snprintf(num, sizeof num, "-%lu", v++);
      free(stem);
      stem = cli_concat3(base[k], num, "");
    }
    if (!stem) {
      fail = 1;
      break;
    }
    stems[k] = stem;
    if (strcmp(stem, base[k]) && first >= 0)
      fprintf(stderr, "setae compare: %s has the base name of %s; its CSV is %s.csv\n",
              ESC(b1, paths[k]), ESC(b2, paths[first]), ESC(b3, stem));
    else if (strcmp(stem, base[k]))
      fprintf(stderr, "setae compare: the CSV name of %s is taken by an earlier material; its CSV "
                      "is %s.csv\n", ESC(b1, paths[k]), ESC(b3, stem));
  }
  for (int k = 0; base && k < nm; k++) free(base[k]);
  free(base);
  return fail;
}

typedef struct {
  const char *title;       /* the scene file */
  const char *png;         /* where gnuplot writes the chart */
  int nm;
  const char *const *csv;  /* the data files */
  const char *const *names;
  double t0;               /* the unloading stage starts a little before this time */
  const char *u[3];        /* issue 21: length, force, time of the axis labels (NULL: unnamed) */
} chart;

/* The gnuplot script of the chart. Every name goes in as a gnuplot string literal
 * (setae_gnuplot_string / _path): nothing of a file name is ever read as gnuplot code. */
static int write_chart(FILE *f, const void *ctx, char *err, size_t errlen);
/* write_chart as a cli_script_fn (its messages are not needed there) */
static int chart_script(FILE *f, const void *ctx) { return write_chart(f, ctx, NULL, 0); }

static int write_chart(FILE *f, const void *ctx, char *err, size_t errlen) {
  const chart *c = ctx;
  char b[1024];
  int bad = 0;
  bad |= fputs("set terminal pngcairo size 1500,500 noenhanced\nset output ", f) == EOF;
  bad |= setae_gnuplot_path(f, c->png) == EOF;
  bad |= fputs("\nset datafile separator ','\nset multiplot layout 1,3 title ", f) == EOF;
  bad |= setae_gnuplot_string(f, ESC(b, c->title)) == EOF;
  bad |= fputs("\nset key top right\nset grid\n", f) == EOF;
  /* the unloading stage, where the materials differ (the glassy spike at 0+ would flatten it) */
  double t0 = isfinite(c->t0) ? c->t0 - 0.05 * fabs(c->t0) : 0; /* no t_m: the whole run */
  bad |= fprintf(f, "T0 = %.17g\n", t0) < 0;
  static const char *panels[3][3] = {{"t", "a", "1:($1 >= T0 ? $3 : 1/0)"},
                                     {"t", "Q", "1:($1 >= T0 ? $4 : 1/0)"},
                                     {"delta0", "Q", "2:($1 >= T0 ? $4 : 1/0)"}};
  static const int unit_of[3][2] = {{2, 0}, {2, 1}, {0, 1}}; /* issue 21: t, a; t, Q; delta0, Q */
  for (int q = 0; q < 3 && !bad; q++) {
    char xl[64], yl[64];
    cli_axis_label(xl, sizeof xl, panels[q][0], c->u[unit_of[q][0]]);
    cli_axis_label(yl, sizeof yl, panels[q][1], c->u[unit_of[q][1]]);
    bad |= fprintf(f, "set xlabel '%s'\nset ylabel '%s'\nplot", xl, yl) < 0;
    for (int k = 0; k < c->nm && !bad; k++) {
      bad |= fputs(k ? ", \\\n  " : " ", f) == EOF;
      bad |= setae_gnuplot_path(f, c->csv[k]) == EOF;
      bad |= fprintf(f, " every ::1 using %s with lines lw 2 title ", panels[q][2]) < 0;
      bad |= setae_gnuplot_string(f, ESC(b, c->names[k])) == EOF;
    }
    bad |= fputs("\n", f) == EOF;
  }
  bad |= fputs("unset multiplot\n", f) == EOF;
  if (bad && err) snprintf(err, errlen, "cannot write the gnuplot script");
  return bad ? SETAE_ERR_IO : SETAE_OK;
}

/* Runs gnuplot (looked up on PATH, no shell) with the script on its standard input, its
 * output to /dev/null. Returns 0 if it exited with status 0, else 1 with the reason in why. */
int cli_run_gnuplot(const char *script, size_t len, char *why, size_t whylen) {
  int fd[2];
  if (pipe(fd) != 0) {
    snprintf(why, whylen, "cannot create a pipe: %s", strerror(errno));
    return 1;
  }
  if (fcntl(fd[1], F_SETFD, FD_CLOEXEC) != 0) {
    snprintf(why, whylen, "cannot set up the pipe: %s", strerror(errno));
    close(fd[0]);
    close(fd[1]);
    return 1;
  }
  /* started through the output transactions, so a signal that ends setae ends gnuplot first
   * (before the temporary figure it draws is removed) */
  char arg0[] = "gnuplot";
  char *args[] = {arg0, NULL};
  long pid = -1;
  int rc = setae_output_spawnp("gnuplot", args, fd[0], &pid);
  close(fd[0]);
  if (rc) {
    snprintf(why, whylen, rc == ENOENT ? "gnuplot not found on PATH" : "cannot start gnuplot: %s",
             strerror(rc));
    close(fd[1]);
    return 1;
  }
  /* a gnuplot that exits early must not kill us with SIGPIPE */
  struct sigaction ign, old;
  memset(&ign, 0, sizeof ign);
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  int restore = sigaction(SIGPIPE, &ign, &old) == 0;
  size_t done = 0;
  while (done < len) {
    ssize_t w = write(fd[1], script + done, len - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    done += (size_t)w;
  }
  close(fd[1]);
  if (restore) sigaction(SIGPIPE, &old, NULL);
  int status = 0;
  if (setae_output_waitpid(pid, &status) != 0) {
    snprintf(why, whylen, "cannot wait for gnuplot: %s", strerror(errno));
    return 1;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && done == len) return 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
    snprintf(why, whylen, "gnuplot not found on PATH");
  else if (WIFEXITED(status))
    snprintf(why, whylen, "gnuplot failed (exit status %d)", WEXITSTATUS(status));
  else
    snprintf(why, whylen, "gnuplot was killed by signal %d", WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return 1;
}

int cli_draw(cli_script_fn script, const void *ctx, const char *png, char *why, size_t whylen) {
  char *text = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&text, &len);
  int ok = m && script(m, ctx) == 0;
  if (m && fclose(m) != 0) ok = 0;
  int bad = 0;
  struct stat sb;
  if (!ok) {
    snprintf(why, whylen, "out of memory");
    bad = 1;
  } else if (cli_run_gnuplot(text, len, why, whylen) != 0) {
    bad = 1;
  } else if (!(stat(png, &sb) == 0 && sb.st_size > 0)) {
    snprintf(why, whylen, "gnuplot wrote no figure");
    bad = 1;
  }
  free(text);
  return bad;
}

/* Adds DIR/compare.gp (the chart's script, naming the final files) and, where gnuplot can draw
 * it from the temporary CSVs, DIR/compare.png, to the transaction o. Returns SETAE_OK (figure
 * or not: *figure says) or the status of a failed add. */
static int add_chart(setae_output *o, const char *dir, const char *scene_path,
                     const setae_scene *scene, int nm, char *const csv[], char *const stems[],
                     double t0, int *figure, char *err, size_t errlen) {
  *figure = 0;
  char *gp = cli_concat3(dir, "/", "compare.gp"), *png = cli_concat3(dir, "/", "compare.png");
  const char **tmp_csv = malloc((size_t)nm * sizeof *tmp_csv);
  int st = gp && png && tmp_csv ? SETAE_OK : SETAE_ERR_NOMEM;
  chart c = {scene_path, png, nm, (const char *const *)csv, (const char *const *)stems, t0,
             {NULL, NULL, NULL}};
  setae_scene_units(scene, &c.u[0], &c.u[1], &c.u[2]);
  if (!st) st = setae_output_add(o, gp, write_chart, &c, err, errlen);
  const char *tmp_png = NULL;
  if (!st) st = setae_output_reserve(o, png, &tmp_png, err, errlen);
  if (!st) {
    /* the same script, run on the temporary files before anything is renamed */
    for (int k = 0; k < nm; k++) tmp_csv[k] = setae_output_temp_path(o, csv[k]);
    chart run = {scene_path, tmp_png, nm, tmp_csv, (const char *const *)stems, t0,
                 {c.u[0], c.u[1], c.u[2]}};
    char why[256] = "";
    cli_draw(chart_script, &run, tmp_png, why, sizeof why);
    if (why[0]) {
      char b[1024];
      fprintf(stderr, "setae compare: no figure: %s\n", ESC(b, why));
      st = setae_output_discard(o, png);
    } else {
      *figure = 1;
    }
  }
  free(gp);
  free(png);
  free(tmp_csv);
  return st;
}

static int cmd_compare(int argc, char **argv) {
  const char *scene_path = NULL, *dir = NULL;
  const char **mats = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *mats);
  int nm = 0;
  double rtol = NAN;
  char b[1024], b2[1024];
  if (!mats) {
    fprintf(stderr, "setae compare: out of memory\n");
    return EXIT_SOLVER;
  }
  for (int i = 0; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      fputs(usage_compare, stdout);
      free(mats);
      return 0;
    } else if (!strcmp(a, "--out-dir")) {
      if (++i >= argc) {
        fprintf(stderr, "setae compare: --out-dir needs a directory\n");
        free(mats);
        return EXIT_INPUT;
      }
      dir = argv[i];
    } else if (!strcmp(a, "--rtol")) {
      if (parse_rtol("setae compare", ++i < argc ? argv[i] : NULL, &rtol)) {
        free(mats);
        return EXIT_INPUT;
      }
    } else if (a[0] == '-') {
      fprintf(stderr, "setae compare: unknown option '%s' (see 'setae compare --help')\n",
              ESC(b, a));
      free(mats);
      return EXIT_INPUT;
    } else if (!scene_path) {
      scene_path = a;
    } else {
      mats[nm++] = a;
    }
  }
  if (!scene_path || nm == 0) {
    fputs(usage_compare, stderr);
    free(mats);
    return EXIT_INPUT;
  }
  char err[1024];
  setae_scene *scene = NULL;
  if (setae_scene_load(scene_path, &scene, err, sizeof err)) {
    cli_report("setae", err);
    free(mats);
    return EXIT_INPUT;
  }
  if (!isnan(rtol)) setae_scene_set_rtol(scene, rtol);
  int code = 0, created = 0, figure = 0;
  setae_material **mat = calloc((size_t)nm, sizeof *mat);
  setae_solver **sv = calloc((size_t)nm, sizeof *sv);
  char **stems = calloc((size_t)nm, sizeof *stems), **csv = calloc((size_t)nm, sizeof *csv);
  char *dirbuf = NULL;
  setae_output *o = NULL;
  if (!mat || !sv || !stems || !csv) {
    fprintf(stderr, "setae compare: out of memory\n");
    code = EXIT_SOLVER;
  }
  /* every material must load before anything runs or is written */
  for (int k = 0; k < nm && !code; k++)
    if (setae_material_load_for(mats[k], scene, &mat[k], err, sizeof err)) {
      cli_report("setae", err);
      code = EXIT_INPUT;
    }
  if (!code && material_stems(nm, mats, stems)) {
    fprintf(stderr, "setae compare: out of memory\n");
    code = EXIT_SOLVER;
  }
  for (int k = 0; k < nm && !code; k++) {
    fprintf(stderr, "[%d/%d] %s\n", k + 1, nm, ESC(b, mats[k]));
    int st = setae_scene_set_material(scene, mat[k]);
    if (!st) st = setae_solver_create(scene, &sv[k]);
    if (!st) st = setae_solver_run(sv[k]);
    if (st) {
      fprintf(stderr, "setae: %s with %s: %s: %s\n", ESC(b, scene_path), ESC(b2, mats[k]),
              setae_strerror(st), sv[k] ? ESC(err, setae_solver_message(sv[k])) : "");
      code = cli_run_exit_code(st);
    }
  }
  if (!code && !dir) {
    char *sb = cli_base_name(scene_path);
    dir = dirbuf = sb ? cli_concat3("compare_", sb, "") : NULL;
    free(sb);
    if (!dir) {
      fprintf(stderr, "setae compare: out of memory\n");
      code = EXIT_SOLVER;
    }
  }
  int st = SETAE_OK;
  if (!code && ((st = setae_output_begin(&o)) || (st = setae_output_set_units(o, scene)))) {
    fprintf(stderr, "setae compare: out of memory\n");
    code = EXIT_SOLVER;
  }
  if (!code) {
    /* a directory made here goes with the transaction: removed unless it commits (a signal too) */
    struct stat sb;
    if (mkdir(dir, 0777) == 0) {
      created = 1;
      if (setae_output_created_dir(o, dir) != SETAE_OK) {
        fprintf(stderr, "setae compare: out of memory\n");
        code = EXIT_SOLVER;
      }
    } else if (errno != EEXIST || stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
      fprintf(stderr, "setae compare: %s: cannot create the directory: %s\n", ESC(b, dir),
              strerror(errno == EEXIST ? ENOTDIR : errno));
      code = EXIT_INPUT;
    }
  }
  if (!code) {
    st = setae_output_protect(o, scene_path, err, sizeof err);
    for (int k = 0; k < nm && !st; k++) st = setae_output_protect(o, mats[k], err, sizeof err);
    for (int k = 0; k < nm && !st; k++) {
      if (!(csv[k] = cli_concat3(dir, "/", stems[k]))) st = SETAE_ERR_NOMEM;
      char *c = st ? NULL : cli_concat3(csv[k], ".csv", "");
      free(csv[k]);
      if (!(csv[k] = c)) st = SETAE_ERR_NOMEM;
      if (!st) st = setae_output_add_csv(o, csv[k], sv[k], err, sizeof err);
    }
    if (!st)
      st = add_chart(o, dir, scene_path, scene, nm, csv, stems, setae_solver_summary(sv[0])->t_m, &figure,
                     err, sizeof err);
    if (!st) st = setae_output_commit(o, err, sizeof err);
    if (st) {
      if (st == SETAE_ERR_NOMEM) snprintf(err, sizeof err, "out of memory");
      cli_report("setae compare", err);
      code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
    }
  }
  setae_output_abort(&o); /* removes the temporary files of a failed commit */
  if (code && created) rmdir(dir);
  if (!code) {
    printf("scene = %s\nout_dir = %s\n", ESC(b, scene_path), ESC(b2, dir));
    printf("%-28s %16s %16s %16s %16s %16s %8s %8s\n", "material", "rho", "t_inc", "Q_pulloff",
           "t_pulloff", "t_end", "kind", "steps");
    for (int k = 0; k < nm; k++) {
      const setae_summary *S = setae_solver_summary(sv[k]);
      printf("%-28s", ESC(b, stems[k]));
      cell(setae_material_rho(mat[k]));
      cell(S->t_inc);
      cell(S->Q_pulloff);
      cell(S->t_pulloff);
      cell(S->t_end);
      printf(" %8s %8ld\n", isnan(S->Q_pulloff) ? "nan" : (S->pulloff_at_kink ? "kink" : "smooth"),
             S->steps);
    }
    if (figure) printf("figure = %s/compare.png\n", ESC(b, dir));
  }
  for (int k = 0; k < nm; k++) {
    if (sv) setae_solver_free(&sv[k]);
    if (mat) setae_material_free(&mat[k]);
    if (stems) free(stems[k]);
    if (csv) free(csv[k]);
  }
  free(sv);
  free(mat);
  free(stems);
  free(csv);
  free(dirbuf);
  free(mats);
  setae_scene_free(&scene);
  return code;
}

int main(int argc, char **argv) {
  char b[1024];
  if (argc < 2) {
    fputs(usage_main, stderr);
    return EXIT_INPUT;
  }
  if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
    fputs(usage_main, stdout);
    return 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("setae %s\n", setae_version());
    return 0;
  }
  int code;
  if (!strcmp(argv[1], "run")) {
    code = cmd_run(argc - 2, argv + 2);
  } else if (!strcmp(argv[1], "compare")) {
    code = cmd_compare(argc - 2, argv + 2);
  } else if (!strcmp(argv[1], "material")) {
    code = cli_material(argc - 2, argv + 2);
  } else if (!strcmp(argv[1], "fit")) {
    code = cli_fit(argc - 2, argv + 2);
  } else if (!strcmp(argv[1], "sweep")) {
    code = cli_sweep(argc - 2, argv + 2);
  } else if (!strcmp(argv[1], "formulas")) {
    code = cli_formulas(argc - 2, argv + 2);
  } else {
    fprintf(stderr, "setae: unknown command '%s' (see 'setae --help')\n", ESC(b, argv[1]));
    return EXIT_INPUT;
  }
  /* a summary lost on a full or closed stdout is a failure, not a success */
  if (fflush(stdout) != 0 || ferror(stdout)) {
    fprintf(stderr, "setae: cannot write the summary to standard output: %s\n", strerror(errno));
    return code ? code : EXIT_INPUT;
  }
  return code;
}
