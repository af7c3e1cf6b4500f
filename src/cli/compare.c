/* compare.c: 'setae compare SCENE MATERIAL...': one run per material, a table and a chart. */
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

#include <cjson/cJSON.h>

#include "cli.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/scene.h"
#include "setae/solver.h"
#include "setae/version.h"

extern char **environ;

static const char *usage_compare =
    "usage: setae compare SCENE MATERIAL... [-o|--out-dir DIR] [--rtol X] [--format text|json]\n"
    "\n"
    "Runs the scene file SCENE once for each MATERIAL file (a file with a [material] section, or\n"
    "a scene file whose material is taken). Writes DIR/<material>.csv (t,delta,a,Q,phase) for\n"
    "each, prints one table row per material (t_inc, Q_pulloff, t_end, ...) and, where gnuplot\n"
    "is installed, charts a(t), Q(t) and Q against delta0 together in DIR/compare.png (the\n"
    "script is kept as DIR/compare.gp). Materials whose base names are the same (compared\n"
    "without regard to case) get <name>-2.csv, <name>-3.csv, ... in the order given, and the\n"
    "table shows those names. DIR defaults to compare_<scene name>. Progress goes to stderr.\n"
    "All files are written together at the end, or none (see 'setae run --help'); the exit\n"
    "status is that of 'setae run'.\n"
    "The table's first row is the scene's own material (named by the scene file's base name,\n"
    "source 'scene'; the others have source 'material'), and the table is also written as\n"
    "DIR/compare.csv (material,source,rho,t_inc,Q_pulloff,t_pulloff,t_end,kind,steps; with\n"
    "the scene's [units] in the headers, t_inc[s], Q_pulloff[N], ...; numbers that read back\n"
    "as the same double, nan where a value does not apply).\n"
    "\n"
    "  -o, --out-dir DIR  the directory of the outputs\n"
    "  --rtol X           the integrator's relative tolerance (overrides [solver] rtol)\n"
    "  --format F         text (default) or json: the same keys as one JSON object on one line,\n"
    "                     the table as \"rows\", one object per row with the table's columns\n";

/* one row of the table (row 0: the scene's own material) */
typedef struct {
  const char *name, *source;
  double rho;
  const setae_summary *S;
} table_row;

static const char *row_kind(const setae_summary *S) {
  return isnan(S->Q_pulloff) ? "nan" : (S->pulloff_at_kink ? "kink" : "smooth");
}

/* a CSV field: the escaped name, in double quotes (\" doubled) when it holds ',' or '\"' */
static int csv_field(FILE *f, const char *text) {
  char b[1024];
  ESC(b, text);
  if (!strpbrk(b, ",\"")) return fputs(b, f) == EOF;
  int bad = fputc('"', f) == EOF;
  for (const char *p = b; *p && !bad; p++) bad = (*p == '"' && fputc('"', f) == EOF) || fputc(*p, f) == EOF;
  return bad || fputc('"', f) == EOF;
}

static int csv_num(FILE *f, double v) {
  return (isnan(v) ? fputs(",nan", f) : fprintf(f, ",%.17g", v)) < 0;
}

typedef struct {
  const table_row *rows;
  int n;
  const char *u[3];
} table_csv;

/* DIR/compare.csv: the table with the units in its header */
static int write_table(FILE *f, const void *ctx, char *err, size_t errlen) {
  const table_csv *t = ctx;
  static const char *const names[] = {"material", "source", "rho", "t_inc", "Q_pulloff",
                                      "t_pulloff", "t_end", "kind", "steps"};
  static const char codes[] = {0, 0, 0, 'T', 'F', 'T', 'T', 0, 0};
  int bad = 0;
  for (int i = 0; i < 9 && !bad; i++) {
    bad = fprintf(f, "%s%s", i ? "," : "", names[i]) < 0;
    const char *u = codes[i] == 'T' ? t->u[2] : codes[i] == 'F' ? t->u[1] : NULL;
    if (!bad && u) bad = fprintf(f, "[%s]", u) < 0;
  }
  bad |= fputc('\n', f) == EOF;
  for (int k = 0; k < t->n && !bad; k++) {
    const table_row *r = &t->rows[k];
    bad |= csv_field(f, r->name);
    bad |= fprintf(f, ",%s", r->source) < 0;
    bad |= csv_num(f, r->rho);
    bad |= csv_num(f, r->S->t_inc);
    bad |= csv_num(f, r->S->Q_pulloff);
    bad |= csv_num(f, r->S->t_pulloff);
    bad |= csv_num(f, r->S->t_end);
    bad |= fprintf(f, ",%s,%ld\n", row_kind(r->S), r->S->steps) < 0;
  }
  if (bad) snprintf(err, errlen, "write error");
  return bad ? SETAE_ERR_IO : SETAE_OK;
}

/* --format json: the text's keys in its order: scene, out_dir, table, rows (one object per
 * table row, the table's columns), figure. Returns 0 or EXIT_SOLVER (out of memory). */
static int print_json(const char *scene, const char *dir, const char *table, const table_row *rows,
                      int n, const char *figure) {
  char b[1024];
  cJSON *root = cJSON_CreateObject(), *arr = NULL;
  int ok = root && cJSON_AddStringToObject(root, "scene", ESC(b, scene)) &&
           cJSON_AddStringToObject(root, "out_dir", ESC(b, dir)) &&
           cJSON_AddStringToObject(root, "table", ESC(b, table)) &&
           (arr = cJSON_AddArrayToObject(root, "rows"));
  for (int k = 0; k < n && ok; k++) {
    cli_kv kv;
    char *txt = NULL;
    cli_kv_begin(&kv, NULL, 1);
    cli_kv_text(&kv, "material", rows[k].name);
    cli_kv_text(&kv, "source", rows[k].source);
    cli_kv_num(&kv, "rho", "%.9g", rows[k].rho);
    cli_kv_num(&kv, "t_inc", "%.9g", rows[k].S->t_inc);
    cli_kv_num(&kv, "Q_pulloff", "%.9g", rows[k].S->Q_pulloff);
    cli_kv_num(&kv, "t_pulloff", "%.9g", rows[k].S->t_pulloff);
    cli_kv_num(&kv, "t_end", "%.9g", rows[k].S->t_end);
    cli_kv_text(&kv, "kind", row_kind(rows[k].S));
    cli_kv_int(&kv, "steps", rows[k].S->steps);
    ok = !kv.nomem && setae_json_print(kv.j, &txt) == SETAE_OK;
    cJSON *item = ok ? cJSON_CreateRaw(txt) : NULL;
    ok = item && cJSON_AddItemToArray(arr, item);
    if (!ok) cJSON_Delete(item);
    free(txt);
    setae_json_free(&kv.j);
  }
  if (ok && figure) ok = cJSON_AddStringToObject(root, "figure", ESC(b, figure)) != NULL;
  char *out = ok ? cJSON_PrintUnformatted(root) : NULL;
  cJSON_Delete(root);
  if (!out) {
    fprintf(stderr, "setae compare: out of memory\n");
    return EXIT_SOLVER;
  }
  printf("%s\n", out);
  cJSON_free(out);
  return 0;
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
  const char *final;       /* the chart's own name (its extension names the format) */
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
  bad |= cli_figure_open(f, c->final ? c->final : c->png, c->png, 1500, 560);
  bad |= fputs("set datafile separator ','\nset multiplot layout 1,3 title ", f) == EOF;
  bad |= setae_gnuplot_string(f, ESC(b, c->title)) == EOF;
  /* the legend below the panels, margins round the curves (none on the frame) */
  bad |= fputs("\nset key below\nset grid\n"
               "set offsets graph 0.02, graph 0.02, graph 0.06, graph 0.06\n", f) == EOF;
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
             {NULL, NULL, NULL}, png};
  setae_scene_units(scene, &c.u[0], &c.u[1], &c.u[2]);
  if (!st) st = setae_output_add(o, gp, write_chart, &c, err, errlen);
  const char *tmp_png = NULL;
  if (!st) st = setae_output_reserve(o, png, &tmp_png, err, errlen);
  if (!st) {
    /* the same script, run on the temporary files before anything is renamed */
    for (int k = 0; k < nm; k++) tmp_csv[k] = setae_output_temp_path(o, csv[k]);
    chart run = {scene_path, tmp_png, nm, tmp_csv, (const char *const *)stems, t0,
                 {c.u[0], c.u[1], c.u[2]}, png};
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

int cli_compare(int argc, char **argv) {
  const char *scene_path = NULL, *dir = NULL;
  const char **mats = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *mats);
  int nm = 0;
  double rtol = NAN;
  char b[1024], b2[1024];
  if (!mats) {
    fprintf(stderr, "setae compare: out of memory\n");
    return EXIT_SOLVER;
  }
  int json = 0;
  for (int i = 0; i < argc; i++) {
    const char *a = argv[i], *val = NULL;
    if (cli_is_help(a)) {
      fputs(usage_compare, stdout);
      free(mats);
      return 0;
    } else if (cli_opt(argc, argv, &i, "--out-dir", "-o", &val)) {
      if (!val || cli_is_stdout(val)) {
        fprintf(stderr, "setae compare: --out-dir needs a directory%s\n",
                val ? " (its outputs are several files: '-' does not apply)" : "");
        free(mats);
        return EXIT_INPUT;
      }
      dir = val;
    } else if (cli_opt(argc, argv, &i, "--rtol", NULL, &val)) {
      if (cli_parse_rtol("setae compare", val, &rtol)) {
        free(mats);
        return EXIT_INPUT;
      }
    } else if (cli_opt(argc, argv, &i, "--format", NULL, &val)) {
      if ((json = cli_parse_format("setae compare", val)) < 0) {
        free(mats);
        return EXIT_INPUT;
      }
    } else if (a[0] == '-' && a[1]) {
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
  char *dirbuf = NULL, *table = NULL;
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
  /* the baseline: the scene with its own material, run first (before any material replaces it) */
  setae_solver *own = NULL;
  double own_rho = setae_material_rho(setae_scene_material(scene));
  char *own_name = code ? NULL : cli_base_name(scene_path);
  if (!code && !own_name) {
    fprintf(stderr, "setae compare: out of memory\n");
    code = EXIT_SOLVER;
  }
  if (!code) {
    fprintf(stderr, "[0/%d] %s (the scene's own material)\n", nm, ESC(b, scene_path));
    int st = setae_solver_create(scene, &own);
    if (!st) st = setae_solver_run(own);
    if (st) {
      fprintf(stderr, "setae: %s: %s: %s\n", ESC(b, scene_path), setae_strerror(st),
              own ? ESC(err, setae_solver_message(own)) : "");
      code = cli_run_exit_code(st);
    }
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
    table_row *rows = st ? NULL : malloc((size_t)(nm + 1) * sizeof *rows);
    if (!st && !rows) st = SETAE_ERR_NOMEM;
    if (!st) {
      rows[0] = (table_row){own_name, "scene", own_rho, setae_solver_summary(own)};
      for (int k = 0; k < nm; k++)
        rows[k + 1] = (table_row){stems[k], "material", setae_material_rho(mat[k]),
                                  setae_solver_summary(sv[k])};
      table_csv tc = {rows, nm + 1, {NULL, NULL, NULL}};
      setae_scene_units(scene, &tc.u[0], &tc.u[1], &tc.u[2]);
      if (!(table = cli_concat3(dir, "/", "compare.csv"))) st = SETAE_ERR_NOMEM;
      if (!st) st = setae_output_add(o, table, write_table, &tc, err, sizeof err);
    }
    if (!st)
      st = add_chart(o, dir, scene_path, scene, nm, csv, stems, setae_solver_summary(sv[0])->t_m, &figure,
                     err, sizeof err);
    if (!st) st = setae_output_commit(o, err, sizeof err);
    if (!st && json) {
      char *fig = figure ? cli_concat3(dir, "/", "compare.png") : NULL;
      code = figure && !fig ? (fprintf(stderr, "setae compare: out of memory\n"), EXIT_SOLVER)
                            : print_json(scene_path, dir, table, rows, nm + 1, fig);
      free(fig);
    } else if (!st) {
      printf("scene = %s\nout_dir = %s\n", ESC(b, scene_path), ESC(b2, dir));
      printf("table = %s\n", ESC(b, table));
      printf("%-28s %8s %16s %16s %16s %16s %16s %8s %8s\n", "material", "source", "rho", "t_inc",
             "Q_pulloff", "t_pulloff", "t_end", "kind", "steps");
      for (int k = 0; k <= nm; k++) {
        const setae_summary *S = rows[k].S;
        printf("%-28s %8s", ESC(b, rows[k].name), rows[k].source);
        cell(rows[k].rho);
        cell(S->t_inc);
        cell(S->Q_pulloff);
        cell(S->t_pulloff);
        cell(S->t_end);
        printf(" %8s %8ld\n", row_kind(S), S->steps);
      }
      if (figure) printf("figure = %s/compare.png\n", ESC(b, dir));
    }
    free(rows);
    if (st) {
      if (st == SETAE_ERR_NOMEM) snprintf(err, sizeof err, "out of memory");
      cli_report("setae compare", err);
      code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
    }
  }
  setae_output_abort(&o); /* removes the temporary files of a failed commit */
  if (code && created) rmdir(dir);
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
  free(own_name);
  free(table);
  setae_solver_free(&own);
  setae_scene_free(&scene);
  return code;
}

