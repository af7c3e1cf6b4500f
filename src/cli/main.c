/* main.c: the setae command line, a thin client of libsetae (parse arguments, call, print). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <sys/stat.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"

#define EXIT_INPUT 2  /* bad command line or scene file */
#define EXIT_SOLVER 3 /* the integrator failed */

static const char *usage_main =
    "usage: setae COMMAND [ARGS]\n"
    "\n"
    "Viscoelastic adhesive contact of a rigid punch with a fibrillar (Winkler-type) surface.\n"
    "\n"
    "commands:\n"
    "  run FILE [--out CSV] [--rtol X] [--pressure-at T1,T2,... --pressure-out CSV]\n"
    "                                    solve the scene in FILE, print the summary\n"
    "  compare SCENE MATERIAL... [--out-dir DIR]\n"
    "                                    run SCENE once per material file, tabulate and chart\n"
    "\n"
    "options:\n"
    "  -h, --help      this help; 'setae run --help' for the run command\n"
    "  --version       print the version\n";

static const char *usage_run =
    "usage: setae run FILE [--out CSV] [--rtol X] [--pressure-at T1,T2,... --pressure-out CSV\n"
    "                 [--pressure-points N]]\n"
    "\n"
    "Solves the scene file FILE (INI format, see README.md) and prints the summary as\n"
    "'key = value' lines on stdout. The time history goes to CSV (default: the scene file's\n"
    "name with .csv, in the current directory), with the columns t,delta,a,Q,phase.\n"
    "\n"
    "  --out CSV   where to write the time history\n"
    "  --rtol X    relative tolerance of the integrator (overrides [solver] rtol)\n"
    "  --pressure-at T1,T2,...   times at which to write the pressure profile p(r,t)\n"
    "  --pressure-out CSV        where to write them (columns t,r,p; r from 0 to a(t))\n"
    "  --pressure-points N       points per profile (default 101)\n"
    "\n"
    "Exit status: 0 on success, 2 for bad input, 3 if the integrator failed. On failure no\n"
    "CSV file is written.\n";

static char *default_csv(const char *scene) {
  const char *base = strrchr(scene, '/');
  base = base ? base + 1 : scene;
  size_t n = strlen(base);
  const char *dot = strrchr(base, '.');
  if (dot && dot != base) n = (size_t)(dot - base);
  char *out = malloc(n + 5);
  if (!out) return NULL;
  memcpy(out, base, n);
  memcpy(out + n, ".csv", 5);
  return out;
}

/* Parses the value of --rtol (arg may be NULL when it is missing) into *out, a number in
 * [1e-14, 1e-2]. On error prints one line naming cmd and returns nonzero. */
static int parse_rtol(const char *cmd, const char *arg, double *out) {
  if (!arg) {
    fprintf(stderr, "%s: --rtol needs a number\n", cmd);
    return 1;
  }
  char *end;
  errno = 0;
  double v = strtod(arg, &end);
  if (errno || end == arg || *end || !(v >= 1e-14 && v <= 1e-2)) {
    fprintf(stderr, "%s: --rtol: expected a number in [1e-14, 1e-2], got '%s'\n", cmd, arg);
    return 1;
  }
  *out = v;
  return 0;
}

/* Parses "T1,T2,..." into a sorted list of finite times >= 0. Returns the count, 0 on error. */
static size_t parse_times(const char *arg, double **out) {
  size_t cap = 8, n = 0;
  double *t = malloc(cap * sizeof *t);
  const char *p = arg;
  while (t && *p) {
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    if (errno || end == p || !isfinite(v) || v < 0 || (n && v < t[n - 1])) {
      free(t);
      return 0;
    }
    if (n == cap) {
      double *nt = realloc(t, 2 * cap * sizeof *t);
      if (!nt) {
        free(t);
        return 0;
      }
      t = nt;
      cap *= 2;
    }
    t[n++] = v;
    p = end;
    if (*p == ',') {
      p++;
      if (!*p) {
        free(t);
        return 0;
      }
    } else if (*p) {
      free(t);
      return 0;
    }
  }
  *out = t;
  return t ? n : 0;
}

static int cmd_run(int argc, char **argv) {
  const char *file = NULL, *out = NULL, *pout = NULL;
  double rtol = NAN, *pt = NULL;
  size_t npt = 0;
  long npr = 101;
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      fputs(usage_run, stdout);
      return 0;
    } else if (!strcmp(argv[i], "--out")) {
      if (++i >= argc) {
        fprintf(stderr, "setae run: --out needs a file name\n");
        return EXIT_INPUT;
      }
      out = argv[i];
    } else if (!strcmp(argv[i], "--rtol")) {
      if (parse_rtol("setae run", ++i < argc ? argv[i] : NULL, &rtol)) {
        free(pt);
        return EXIT_INPUT;
      }
    } else if (!strcmp(argv[i], "--pressure-at")) {
      if (++i >= argc || !(npt = parse_times(argv[i], &pt))) {
        fprintf(stderr, "setae run: --pressure-at: expected increasing times >= 0 separated by "
                        "commas, got '%s'\n", i < argc ? argv[i] : "");
        free(pt);
        return EXIT_INPUT;
      }
    } else if (!strcmp(argv[i], "--pressure-out")) {
      if (++i >= argc) {
        fprintf(stderr, "setae run: --pressure-out needs a file name\n");
        free(pt);
        return EXIT_INPUT;
      }
      pout = argv[i];
    } else if (!strcmp(argv[i], "--pressure-points")) {
      char *end;
      if (++i >= argc || (npr = strtol(argv[i], &end, 10)) < 2 || *end || npr > 1000000) {
        fprintf(stderr, "setae run: --pressure-points: expected an integer >= 2, got '%s'\n",
                i < argc ? argv[i] : "");
        free(pt);
        return EXIT_INPUT;
      }
    } else if (argv[i][0] == '-') {
      free(pt);
      fprintf(stderr, "setae run: unknown option '%s' (see 'setae run --help')\n", argv[i]);
      return EXIT_INPUT;
    } else if (!file) {
      file = argv[i];
    } else {
      fprintf(stderr, "setae run: one scene file only, got '%s' too\n", argv[i]);
      return EXIT_INPUT;
    }
  }
  if (!file || (npt && !pout) || (pout && !npt)) {
    if (file) fprintf(stderr, "setae run: --pressure-at and --pressure-out go together\n");
    else fputs(usage_run, stderr);
    free(pt);
    return EXIT_INPUT;
  }
  char err[1024];
  setae_scene *scene = NULL;
  int st = setae_scene_load(file, &scene, err, sizeof err);
  if (st) {
    fprintf(stderr, "setae: %s\n", err);
    free(pt);
    return EXIT_INPUT;
  }
  if (!isnan(rtol)) setae_scene_set_rtol(scene, rtol);
  char *csv = out ? NULL : default_csv(file);
  setae_solver *sv = NULL;
  int code = 0;
  st = setae_solver_create(scene, &sv);
  if (!st && npt) st = setae_solver_set_pressure_times(sv, npt, pt, (size_t)npr);
  if (st) {
    fprintf(stderr, "setae: %s: %s\n", file, setae_strerror(st));
    code = EXIT_INPUT;
  } else if ((st = setae_solver_run(sv)) != SETAE_OK) {
    fprintf(stderr, "setae: %s: %s: %s\n", file, setae_strerror(st), setae_solver_message(sv));
    code = EXIT_SOLVER;
  } else if ((st = setae_write_csv(out ? out : csv, sv, err, sizeof err)) != SETAE_OK) {
    fprintf(stderr, "setae: %s\n", err);
    code = EXIT_INPUT;
  } else if (pout && (st = setae_write_pressure_csv(pout, sv, err, sizeof err)) != SETAE_OK) {
    fprintf(stderr, "setae: %s\n", err);
    remove(out ? out : csv); /* no partial output */
    code = EXIT_INPUT;
  } else {
    fprintf(stdout, "scene = %s\ncsv = %s\n", file, out ? out : csv);
    if (pout) fprintf(stdout, "pressure_csv = %s\n", pout);
    setae_print_summary(stdout, scene, sv);
  }
  free(csv);
  free(pt);
  setae_solver_free(&sv);
  setae_scene_free(&scene);
  return code;
}

static const char *usage_compare =
    "usage: setae compare SCENE MATERIAL... [--out-dir DIR] [--rtol X]\n"
    "\n"
    "Runs the scene file SCENE once for each MATERIAL file (a file with a [material] section, or\n"
    "a scene file whose material is taken). Writes DIR/<material>.csv (t,delta,a,Q,phase) for\n"
    "each, prints one table row per material (t_inc, Q_pulloff, t_end, ...) and, where gnuplot\n"
    "is installed, charts a(t), Q(t) and Q against delta0 together in DIR/compare.png.\n"
    "DIR defaults to compare_<scene name>. Progress goes to stderr.\n";

static const char *base_name(const char *path, char *buf, size_t n) {
  const char *b = strrchr(path, '/');
  b = b ? b + 1 : path;
  snprintf(buf, n, "%s", b);
  char *dot = strrchr(buf, '.');
  if (dot && dot != buf) *dot = '\0';
  return buf;
}

/* the summary's value, printed as the run command prints it */
static void cell(double v) {
  if (isnan(v))
    printf(" %16s", "nan");
  else
    printf(" %16.9g", v);
}

static int cmd_compare(int argc, char **argv) {
  const char *scene_path = NULL, *dir = NULL;
  const char *mats[256];
  int nm = 0;
  double rtol = NAN;
  for (int i = 0; i < argc; i++) {
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      fputs(usage_compare, stdout);
      return 0;
    } else if (!strcmp(argv[i], "--out-dir")) {
      if (++i >= argc) {
        fprintf(stderr, "setae compare: --out-dir needs a directory\n");
        return EXIT_INPUT;
      }
      dir = argv[i];
    } else if (!strcmp(argv[i], "--rtol")) {
      if (parse_rtol("setae compare", ++i < argc ? argv[i] : NULL, &rtol)) return EXIT_INPUT;
    } else if (argv[i][0] == '-') {
      fprintf(stderr, "setae compare: unknown option '%s' (see 'setae compare --help')\n", argv[i]);
      return EXIT_INPUT;
    } else if (!scene_path) {
      scene_path = argv[i];
    } else if (nm < 256) {
      mats[nm++] = argv[i];
    }
  }
  if (!scene_path || nm == 0) {
    fputs(usage_compare, stderr);
    return EXIT_INPUT;
  }
  char err[1024], name[256], dirbuf[512], path[1024];
  setae_scene *scene = NULL;
  if (setae_scene_load(scene_path, &scene, err, sizeof err)) {
    fprintf(stderr, "setae: %s\n", err);
    return EXIT_INPUT;
  }
  if (!isnan(rtol)) setae_scene_set_rtol(scene, rtol);
  /* every material must load before anything runs or is written */
  setae_material *mat[256];
  for (int k = 0; k < nm; k++) {
    if (setae_material_load(mats[k], &mat[k], err, sizeof err)) {
      fprintf(stderr, "setae: %s\n", err);
      for (int j = 0; j < k; j++) setae_material_free(&mat[j]);
      setae_scene_free(&scene);
      return EXIT_INPUT;
    }
  }
  if (!dir) {
    snprintf(dirbuf, sizeof dirbuf, "compare_%s", base_name(scene_path, name, sizeof name));
    dir = dirbuf;
  }
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "setae compare: %s: cannot create: %s\n", dir, strerror(errno));
    for (int j = 0; j < nm; j++) setae_material_free(&mat[j]);
    setae_scene_free(&scene);
    return EXIT_INPUT;
  }
  setae_solver **sv = calloc((size_t)nm, sizeof *sv);
  int code = 0;
  for (int k = 0; k < nm && !code; k++) {
    fprintf(stderr, "[%d/%d] %s\n", k + 1, nm, mats[k]);
    int st = setae_scene_set_material(scene, mat[k]);
    if (!st) st = setae_solver_create(scene, &sv[k]);
    if (!st) st = setae_solver_run(sv[k]);
    if (st) {
      fprintf(stderr, "setae: %s with %s: %s: %s\n", scene_path, mats[k], setae_strerror(st),
              sv[k] ? setae_solver_message(sv[k]) : "");
      code = st == SETAE_ERR_SOLVER ? EXIT_SOLVER : EXIT_INPUT;
    }
  }
  for (int k = 0; k < nm && !code; k++) {
    snprintf(path, sizeof path, "%s/%s.csv", dir, base_name(mats[k], name, sizeof name));
    if (setae_write_csv(path, sv[k], err, sizeof err)) {
      fprintf(stderr, "setae: %s\n", err);
      code = EXIT_INPUT;
    }
  }
  if (!code) {
    printf("scene = %s\nout_dir = %s\n", scene_path, dir);
    printf("%-28s %16s %16s %16s %16s %16s %8s %8s\n", "material", "rho", "t_inc", "Q_pulloff",
           "t_pulloff", "t_end", "kind", "steps");
    for (int k = 0; k < nm; k++) {
      const setae_summary *S = setae_solver_summary(sv[k]);
      printf("%-28s", base_name(mats[k], name, sizeof name));
      cell(setae_material_rho(mat[k]));
      cell(S->t_inc);
      cell(S->Q_pulloff);
      cell(S->t_pulloff);
      cell(S->t_end);
      printf(" %8s %8ld\n", isnan(S->Q_pulloff) ? "nan" : (S->pulloff_at_kink ? "kink" : "smooth"),
             S->steps);
    }
    /* the chart, where gnuplot is installed */
    snprintf(path, sizeof path, "%s/compare.gp", dir);
    FILE *gp = fopen(path, "w");
    if (gp) {
      fprintf(gp, "set terminal pngcairo size 1500,500 noenhanced\nset output '%s/compare.png'\n"
                  "set datafile separator ','\nset multiplot layout 1,3 title '%s'\n"
                  "set key top right\nset grid\n",
              dir, scene_path);
      /* the unloading stage, where the materials differ (the glassy spike at 0+ would flatten it) */
      double t0 = setae_solver_summary(sv[0])->t_m;
      fprintf(gp, "T0 = %.17g\n", t0 - 0.05 * fabs(t0));
      const char *panels[3][3] = {{"t", "a", "1:($1 >= T0 ? $3 : 1/0)"},
                                  {"t", "Q", "1:($1 >= T0 ? $4 : 1/0)"},
                                  {"delta0", "Q", "2:($1 >= T0 ? $4 : 1/0)"}};
      for (int q = 0; q < 3; q++) {
        fprintf(gp, "set xlabel '%s'\nset ylabel '%s'\nplot", panels[q][0], panels[q][1]);
        for (int k = 0; k < nm; k++)
          fprintf(gp, "%s '%s/%s.csv' every ::1 using %s with lines lw 2 title '%s'",
                  k ? ", \\\n  " : " ", dir, base_name(mats[k], name, sizeof name), panels[q][2], name);
        fprintf(gp, "\n");
      }
      fprintf(gp, "unset multiplot\n");
      fclose(gp);
      char cmd[1200];
      snprintf(cmd, sizeof cmd, "command -v gnuplot >/dev/null 2>&1 && gnuplot '%s' 2>/dev/null", path);
      if (system(cmd) == 0) printf("figure = %s/compare.png\n", dir);
    }
  }
  for (int k = 0; k < nm; k++) {
    setae_solver_free(&sv[k]);
    setae_material_free(&mat[k]);
  }
  free(sv);
  setae_scene_free(&scene);
  return code;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fputs(usage_main, stderr);
    return EXIT_INPUT;
  }
  if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
    fputs(usage_main, stdout);
    return 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("setae 0.1.0\n");
    return 0;
  }
  if (!strcmp(argv[1], "run")) return cmd_run(argc - 2, argv + 2);
  if (!strcmp(argv[1], "compare")) return cmd_compare(argc - 2, argv + 2);
  fprintf(stderr, "setae: unknown command '%s' (see 'setae --help')\n", argv[1]);
  return EXIT_INPUT;
}
