/* run.c: 'setae run' (the homogenized engine here, the discrete one in run_discrete.c). */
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

static const char *usage_run =
    "usage: setae run FILE [-o|--out CSV] [--rtol X]\n"
    "                 [--pressure-at T1,T2,... --pressure-out CSV [--pressure-points N]]\n"
    "                 [--method ida|recurrence|reduced|auto] [--linalg dense|fft|auto]\n"
    "                 [--pillars-at T1,T2,... --pillars-out CSV] [--format text|json]\n"
    "                 [--steps-per-scale K] [--fft-threads K] [--fft-wisdom FILE]\n"
    "                 [--avalanches-out CSV] [--cycles-out CSV]\n"
    "                 [--steady-state [--max-cycles K]]\n"
    "\n"
    "Solves the scene file FILE (INI format, see README.md) and prints the summary as\n"
    "'key = value' lines on stdout (or one JSON object: --format json). The time history\n"
    "goes to CSV (default: the scene file's name with .csv, in the current directory), with\n"
    "the columns t,delta,a,Q,phase, or for a discrete pillar array ([foundation] type =\n"
    "discrete) t,delta,a,Q,n_attached.\n"
    "\n"
    "  -o, --out CSV  where to write the time history; '-' is standard output (homogenized\n"
    "              scenes; the summary then goes to standard error, and nothing is written\n"
    "              to standard output unless the run and every output succeed)\n"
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
    "  --cycles-out CSV          [protocol] type = cyclic: one row per cycle (columns cycle,\n"
    "                            t_start,Q_m,Q_pulloff,t_pulloff,detach_events,\n"
    "                            largest_avalanche,detached; t_pulloff from the cycle's start);\n"
    "                            where gnuplot is installed, Q_pulloff against the cycle goes\n"
    "                            beside it (CSV with .png for .csv)\n"
    "  --steady-state            type = cyclic: the state a cycle maps onto itself, by KINSOL's\n"
    "                            fixed point with Anderson acceleration from the virgin state;\n"
    "                            prints its cycle's summary, the cycles it took and the\n"
    "                            residual (no file is written); exit 3 when it does not converge\n"
    "  --max-cycles K            the cycles the steady-state solve may take (default 200)\n"
    "\n"
    "Every option that takes a value takes it as --opt=VALUE too.\n"
    "Output files are written to temporary files beside them and renamed into place only when\n"
    "all of them are complete. An existing output that is not a regular file (a symbolic link,\n"
    "FIFO, device or directory), or that is the scene file itself, is refused.\n"
    "\n"
    "Exit status: 0 on success, 2 for bad input (command line, scene file, output path, a\n"
    "scene that no pillar touches), 3 if the integrator failed or gave a value that is not\n"
    "finite. On failure no output file is written or changed.\n";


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
            ESC(b, arg), cli_number_why(st));
    return 1;
  }
  *out = v;
  return 0;
}


/* ---- setae run ------------------------------------------------------------------------ */

/* The command line of 'setae run'. */
typedef struct {
  const char *file, *out;
  const char *pressure_out, *pillars_out;
  double rtol;                    /* NaN: the scene's */
  double steps_per_scale;         /* NaN: the engine's default */
  int fft_threads;                /* --fft-threads, 0: not given */
  const char *fft_wisdom;         /* --fft-wisdom FILE, or NULL */
  const char *avalanches_out;     /* --avalanches-out CSV, or NULL */
  const char *cycles_out;         /* --cycles-out CSV, or NULL (issue 22) */
  int steady;                     /* --steady-state */
  long max_cycles;                /* --max-cycles K (0: not given) */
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
    const char *o = argv[i], *val = NULL;
    int bad = 0, k;
#define OPT(name) cli_opt(argc, argv, &i, (o = name), NULL, &val)
    if (cli_is_help(o)) {
      fputs(usage_run, stdout);
      fputs(usage_run_discrete, stdout);
      return 1;
    } else if (cli_opt(argc, argv, &i, (o = "--out"), "-o", &val) || OPT("--pressure-out") ||
               OPT("--pillars-out")) {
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
    } else if (OPT("--rtol")) {
      bad = cli_parse_rtol("setae run", val, &a->rtol);
    } else if (OPT("--pressure-at")) {
      free(a->pressure_t);
      bad = !(a->npressure_t = cli_parse_times("setae run", o, val, &a->pressure_t));
      if (!a->homogenized_only) a->homogenized_only = o;
    } else if (OPT("--pressure-points")) {
      bad = !(a->pressure_points = parse_points(val));
      if (!a->homogenized_only) a->homogenized_only = o;
    } else if (OPT("--pillars-at")) {
      free(a->pillar_t);
      bad = !(a->npillar_t = cli_parse_times("setae run", o, val, &a->pillar_t));
      if (!a->discrete_only) a->discrete_only = o;
    } else if (cli_flag("setae run", argv[i], (o = "--summary-only"), &bad)) {
      a->summary_only = 1;
      if (!a->homogenized_only) a->homogenized_only = o;
    } else if (OPT("--method")) {
      k = cli_parse_choice("setae run", o, val, methods, 4, "'ida', 'recurrence', 'reduced' or 'auto'");
      if (!(bad = k < 0)) a->method = method_ids[k];
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--avalanches-out")) {
      if (!val) {
        fprintf(stderr, "setae run: --avalanches-out needs a file name\n");
        bad = 1;
      }
      a->avalanches_out = val;
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--cycles-out")) {
      if (!val) {
        fprintf(stderr, "setae run: --cycles-out needs a file name\n");
        bad = 1;
      }
      a->cycles_out = val;
      if (!a->discrete_only) a->discrete_only = o;
    } else if (cli_flag("setae run", argv[i], (o = "--steady-state"), &bad)) {
      a->steady = 1;
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--max-cycles")) {
      bad = cli_parse_whole("setae run", o, val, 1, 1e6, &a->max_cycles);
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--fft-wisdom")) {
      if (!val) {
        fprintf(stderr, "setae run: --fft-wisdom needs a file name\n");
        bad = 1;
      }
      a->fft_wisdom = val;
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--fft-threads")) {
      long nth = 0;
      if (!(bad = cli_parse_whole("setae run", o, val, 1, 64, &nth))) a->fft_threads = (int)nth;
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--steps-per-scale")) {
      bad = parse_steps_per_scale(val, &a->steps_per_scale);
      if (!a->discrete_only) a->discrete_only = o;
    } else if (OPT("--format")) {
      k = cli_parse_format("setae run", val);
      if (!(bad = k < 0)) a->json = k == 1;
    } else if (OPT("--linalg")) {
      k = cli_parse_choice("setae run", o, val, linalgs, 3, "'dense', 'fft' or 'auto'");
      if (!(bad = k < 0)) a->linalg = linalg_ids[k];
      if (!a->discrete_only) a->discrete_only = o;
    } else if ((o = argv[i])[0] == '-' && o[1]) {
      fprintf(stderr, "setae run: unknown option '%s' (see 'setae run --help')\n", ESC(b, o));
      bad = 1;
    } else if (!a->file) {
      a->file = o;
    } else {
      fprintf(stderr, "setae run: one scene file only, got '%s' too\n", ESC(b, o));
      bad = 1;
    }
#undef OPT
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
  /* '-o -': the time history on stdout (buffered: written only when every output is), and the
   * summary on stderr so the two never mix */
  int to_stdout = cli_is_stdout(csv_path);
  cli_stdout so = {0};
  FILE *sum = to_stdout ? stderr : stdout;
  ESC(fb, file);
  if (!csv_path && !a->summary_only) {
    fprintf(stderr, "setae: %s: out of memory\n", fb);
    code = EXIT_SOLVER;
  } else if ((st = cli_preflight(file, (const char *const[]){to_stdout ? NULL : csv_path, pout},
                                 2, err, sizeof err)) != SETAE_OK) {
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
             (to_stdout && (st = cli_stdout_begin(&so, o, err, sizeof err))) ||
             (csv_path && (st = setae_output_add_csv(o, to_stdout ? so.path : csv_path, sv, err,
                                                     sizeof err))) ||
             (pout && (st = setae_output_add_pressure_csv(o, pout, sv, err, sizeof err))) ||
             (a->json && (st = homogenized_json(scene, sv, file, csv_path, pout, &json))) ||
             (to_stdout && (st = cli_stdout_take(&so, o, err, sizeof err))) ||
             (st = setae_output_commit(o, err, sizeof err))) {
    if (st == SETAE_ERR_NOMEM)
      fprintf(stderr, "setae: %s: out of memory\n", fb);
    else
      cli_report("setae", err);
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  } else {
    if (to_stdout && cli_stdout_put(&so)) {
      fprintf(stderr, "setae: %s: cannot write the time history to standard output: %s\n", fb,
              strerror(errno));
      code = EXIT_INPUT;
    } else if (json) {
      fprintf(sum, "%s\n", json);
    } else {
      fprintf(sum, "scene = %s\n", fb);
      if (csv_path) fprintf(sum, "csv = %s\n", ESC(ob, csv_path));
      if (pout) fprintf(sum, "pressure_csv = %s\n", ESC(ob, pout));
      setae_print_summary(sum, scene, sv);
    }
  }
  setae_output_abort(&o);
  cli_stdout_end(&so);
  free(json);
  free(csv);
  setae_solver_free(&sv);
  return code;
}

/* setae run: parse, load the scene, refuse the other engine's options, run on the engine the
 * scene's foundation picks. */
int cli_run(int argc, char **argv) {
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
  } else if (discrete && cli_is_stdout(a.out)) {
    fprintf(stderr, "setae run: --out -: standard output is for homogenized scenes only, and %s "
                    "is a discrete scene: name a file\n", ESC(fb, a.file));
    code = EXIT_INPUT;
  } else {
    if (!isnan(a.rtol)) setae_scene_set_rtol(scene, a.rtol);
    if (discrete) {
      cli_discrete_opts d = {a.file,     a.out,    a.pillars_out, a.pillar_t,
                             a.npillar_t, a.method, a.linalg,      a.steps_per_scale,
                             a.json,     a.fft_threads, a.fft_wisdom, a.avalanches_out,
                             a.cycles_out, a.steady, a.max_cycles};
      code = cli_run_discrete(scene, &d);
    } else {
      code = run_homogenized(scene, &a);
    }
  }
  run_args_free(&a);
  setae_scene_free(&scene);
  return code;
}

