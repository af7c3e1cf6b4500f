/* run_discrete.c: 'setae run' on a discrete pillar array (setae/discrete.h): run the engine,
 * write the time history, the pillar snapshots and their force map in one output transaction,
 * print the summary. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "setae/discrete.h"
#include "setae/error.h"
#include "setae/io.h"
#include "setae/protocol.h"
#include "setae/scene.h"

/* At most this many snapshots get a panel each on one page; more go to pages of this many:
 * NAME-1.png, NAME-2.png, ... beside the pillar CSV (issue 21), in place of NAME.png. */
#define MAP_PANELS_MAX 6

/* The force map beside the pillar CSV: NAME.csv -> NAME.png, any other name -> name.png. The
 * caller's; NULL when out of memory. */
static char *map_path(const char *pillars_csv) {
  size_t n = strlen(pillars_csv);
  if (n > 4 && !strcmp(pillars_csv + n - 4, ".csv")) {
    char *s = cli_concat3(pillars_csv, "", "");
    if (s) memcpy(s + n - 4, ".png", 4);
    return s;
  }
  return cli_concat3(pillars_csv, ".png", "");
}

/* --fft-wisdom: FFTW's wisdom after the run, as FFTW writes it */
static int write_wisdom(FILE *f, const void *ctx, char *err, size_t errlen) {
  (void)ctx;
  char *w = setae_discrete_fft_wisdom_text();
  if (!w) {
    snprintf(err, errlen, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  fputs(w, f);
  free(w);
  return SETAE_OK;
}

/* The map: the snapshots [first, first + npanels) of n_per pillar rows each, in the CSV `data`
 * (its header is data line 0), drawn as discs of the pillar radius b coloured by P on the
 * symmetric range [-Pmax, Pmax] (compressive red, tensile blue, 0 light grey). */
typedef struct {
  const char *title;  /* the scene file */
  const char *png;    /* where gnuplot writes */
  const char *data;   /* the pillar CSV gnuplot reads */
  const setae_pillar_row *rows;
  size_t n_per, first, npanels, nsnap;
  double b, extent, Pmax;
  const char *u[3]; /* issue 21: length, force, time of the labels (NULL: unnamed) */
  const char *final; /* the figure's own name (its extension names the format) */
  size_t page, npages; /* this page (1-based) of npages */
} force_map;

static int write_map(FILE *f, const force_map *m);
/* write_map as a cli_script_fn */
static int map_script(FILE *f, const void *ctx) { return write_map(f, ctx) != SETAE_OK; }

static int write_map(FILE *f, const force_map *m) {
  char buf[1100]; /* the title (escaped, < 1024) and the words after it */
  size_t cols = m->npanels < 3 ? m->npanels : 3, nrow = (m->npanels + cols - 1) / cols;
  int bad = 0;
  bad |= cli_figure_open(f, m->final ? m->final : m->png, m->png, (int)(560 * cols),
                         (int)(520 * nrow));
  bad |= fprintf(f, "set datafile separator ','\nset multiplot layout %zu,%zu title ", nrow,
                 cols) < 0;
  if (m->npages > 1)
    snprintf(buf, sizeof buf, "%s: pillar force P, page %zu of %zu (snapshots %zu-%zu of %zu)",
             m->title, m->page, m->npages, m->first + 1, m->first + m->npanels, m->nsnap);
  else
    snprintf(buf, sizeof buf, "%s: pillar force P", m->title);
  bad |= setae_gnuplot_string(f, buf) == EOF;
  char xl[64], yl[64], pl[64];
  cli_axis_label(xl, sizeof xl, "x", m->u[0]);
  cli_axis_label(yl, sizeof yl, "y", m->u[0]);
  cli_axis_label(pl, sizeof pl, "P", m->u[1]);
  bad |= fprintf(f,
                 "\nset size ratio -1\nunset key\nset xlabel '%s'\nset ylabel '%s'\n"
                 "set palette defined (-1 '#2166ac', 0 '#e8e8e8', 1 '#b2182b')\n"
                 "set cbrange [%.17g:%.17g]\nset cblabel '%s'\n"
                 "set xrange [%.17g:%.17g]\nset yrange [%.17g:%.17g]\n",
                 xl, yl, -m->Pmax, m->Pmax, pl, -m->extent, m->extent, -m->extent, m->extent) < 0;
  for (size_t k = m->first; k < m->first + m->npanels && !bad; k++) {
    size_t a = 1 + k * m->n_per, z = (k + 1) * m->n_per; /* data lines, header at 0 */
    bad |= fprintf(f, "set title 't = %.6g%s%s'\nplot ", m->rows[k * m->n_per].t,
                   m->u[2] ? " " : "", m->u[2] ? m->u[2] : "") < 0;
    bad |= setae_gnuplot_path(f, m->data) == EOF;
    bad |= fprintf(f, " every ::%zu::%zu using 2:3:(%.17g):4 with circles lc palette "
                      "fs solid 1.0 border lc rgb 'gray50'\n", a, z, m->b) < 0;
  }
  bad |= fputs("unset multiplot\n", f) == EOF;
  return bad ? SETAE_ERR_IO : SETAE_OK;
}

/* Adds the map to the transaction: reserves PNG and runs gnuplot on the pillar CSV's temporary
 * file. When there is no figure (no gnuplot, no snapshot in the run, gnuplot failed) says so on
 * stderr and drops the PNG. Returns SETAE_OK (figure or not: *figure says) or the status of a
 * failed reserve. */
static int add_map(setae_output *o, const char *png, const char *pillars_csv, const char *title,
                   const setae_discrete *d, const setae_scene *scene, int *figure, char **pages,
                   char *err, size_t errlen) {
  *figure = 0;
  *pages = NULL;
  const setae_discrete_summary *S = setae_discrete_get_summary(d);
  const setae_pillar_row *rows = setae_discrete_pillar_rows(d);
  size_t nrows = setae_discrete_npillar_rows(d), n_per = S->n_pillars;
  const char *tmp_png = NULL;
  int st = setae_output_reserve(o, png, &tmp_png, err, errlen);
  if (st) return st;
  char why[256] = "";
  size_t nsnap = n_per ? nrows / n_per : 0;
  setae_discrete_array da;
  if (nsnap == 0 || setae_scene_discrete(scene, &da) != SETAE_OK) {
    snprintf(why, sizeof why, "no pillar snapshot within the run (it ended at t = %.6g)",
             S->t_last);
  } else {
    force_map m = {title, tmp_png, setae_output_temp_path(o, pillars_csv), rows, n_per, 0,
                   nsnap, nsnap, da.array.b, S->radius + da.array.spacing, 0, {NULL, NULL, NULL},
                   png, 1, 1};
    setae_scene_units(scene, &m.u[0], &m.u[1], &m.u[2]);
    /* one colour scale for every page */
    for (size_t j = 0; j < nsnap * n_per; j++)
      if (fabs(rows[j].P) > m.Pmax) m.Pmax = fabs(rows[j].P);
    if (!(m.Pmax > 0)) m.Pmax = 1;
    if (!m.data) {
      snprintf(why, sizeof why, "out of memory");
    } else if (nsnap <= MAP_PANELS_MAX) {
      cli_draw(map_script, &m, tmp_png, why, sizeof why);
    } else {
      /* pages NAME-1.png, ... of MAP_PANELS_MAX panels, in place of NAME.png */
      st = setae_output_discard(o, png);
      if (st) return st;
      m.npages = (nsnap + MAP_PANELS_MAX - 1) / MAP_PANELS_MAX;
      size_t stem = strlen(png) - 4; /* map_path: NAME.png */
      size_t cap = m.npages * (strlen(png) + 24) + 1, used = 0;
      *pages = malloc(cap);
      if (!*pages) return SETAE_ERR_NOMEM;
      (*pages)[0] = '\0';
      for (size_t g = 0; g < m.npages && !why[0]; g++) {
        char *page = malloc(stem + 24);
        if (!page) return SETAE_ERR_NOMEM;
        snprintf(page, stem + 24, "%.*s-%zu%s", (int)stem, png, g + 1, png + stem);
        st = setae_output_reserve(o, page, &tmp_png, err, errlen);
        if (st) {
          free(page);
          return st;
        }
        m.png = tmp_png;
        m.final = page;
        m.page = g + 1;
        m.first = g * MAP_PANELS_MAX;
        m.npanels = nsnap - m.first < MAP_PANELS_MAX ? nsnap - m.first : MAP_PANELS_MAX;
        cli_draw(map_script, &m, tmp_png, why, sizeof why);
        if (why[0]) {
          /* no map at all: every page reserved so far dropped */
          for (size_t h = 0; h <= g; h++) {
            snprintf(page, stem + 24, "%.*s-%zu%s", (int)stem, png, h + 1, png + stem);
            setae_output_discard(o, page);
          }
        } else {
          used += (size_t)snprintf(*pages + used, cap - used, "%s%s", g ? "," : "", page);
        }
        free(page);
      }
      if (why[0]) {
        free(*pages);
        *pages = NULL;
        char b[1024];
        fprintf(stderr, "setae run: no pillar force map: %s\n", ESC(b, why));
        return SETAE_OK;
      }
      char b[1024];
      fprintf(stderr, "setae run: --pillars-at: %zu snapshots: the pillar force map is in %zu "
                      "pages of at most %d panels: %s\n", nsnap, m.npages, MAP_PANELS_MAX,
              ESC(b, *pages));
      *figure = 1;
      return SETAE_OK;
    }
  }
  if (why[0]) {
    char b[1024];
    fprintf(stderr, "setae run: no pillar force map: %s\n", ESC(b, why));
    return setae_output_discard(o, png);
  }
  *figure = 1;
  return SETAE_OK;
}

/* ---- --avalanches-out: the size distribution ------------------------------------------------ */

/* The number of events of each size, on log-log axes, from the avalanche CSV `data` (its header
 * is data line 0): gnuplot's smooth frequency sums a 1 per row at its size. */
typedef struct {
  const char *title, *png, *data;
  size_t n, smax, cmax; /* events, the largest size, the largest count of one size */
  const char *final;    /* the figure's own name (its extension names the format) */
} size_plot;

static int size_script(FILE *f, const void *ctx) {
  const size_plot *p = ctx;
  char buf[1100];
  int bad = cli_figure_open(f, p->final ? p->final : p->png, p->png, 640, 480);
  bad |= fputs("set datafile separator ','\nset title ", f) == EOF;
  snprintf(buf, sizeof buf, "%s: avalanche sizes (%zu events)", p->title, p->n);
  bad |= setae_gnuplot_string(f, buf) == EOF;
  bad |= fputs(" font ',9'", f) == EOF;
  /* short ranges: ticks at 1, 2, 4, ... (gnuplot's decades alone would show one or two) */
  if (p->smax < 100) bad |= fputs("\nset xtics 1,2", f) == EOF;
  if (p->cmax < 100) bad |= fputs("\nset ytics 1,2", f) == EOF;
  bad |= fprintf(f,
                 "\nset logscale xy\nunset key\nset grid\n"
                 "set xlabel 'size [pillars lost at one instant]'\nset ylabel 'events [count]'\n"
                 "set xrange [0.7:%.17g]\nset yrange [0.7:%.17g]\nplot ",
                 1.5 * (double)p->smax, 1.5 * (double)p->cmax) < 0;
  bad |= setae_gnuplot_path(f, p->data) == EOF;
  bad |= fputs(" every ::1 using 5:(1) smooth frequency with points pt 7 ps 1.2\n", f) == EOF;
  return bad;
}

static int size_cmp(const void *a, const void *b) {
  size_t x = *(const size_t *)a, y = *(const size_t *)b;
  return x < y ? -1 : x > y;
}

/* Adds the size distribution's PNG to the transaction (as add_map: no figure when there is no
 * gnuplot or no detachment, said on stderr). */
static int add_sizes(setae_output *o, const char *png, const char *csv, const char *title,
                     const setae_discrete *d, int *figure, char *err, size_t errlen) {
  *figure = 0;
  size_t n = 0;
  const setae_discrete_avalanche *av = setae_discrete_avalanches(d, &n);
  const char *tmp_png = NULL;
  int st = setae_output_reserve(o, png, &tmp_png, err, errlen);
  if (st) return st;
  char why[256] = "";
  size_t *s = n ? malloc(n * sizeof *s) : NULL;
  if (n == 0) {
    snprintf(why, sizeof why, "no pillar detached within the run");
  } else if (!s) {
    snprintf(why, sizeof why, "out of memory");
  } else {
    size_plot p = {title, tmp_png, setae_output_temp_path(o, csv), n, 0, 0, png};
    for (size_t k = 0; k < n; k++) s[k] = av[k].size;
    qsort(s, n, sizeof *s, size_cmp);
    for (size_t k = 0, c = 0; k < n; k++) {
      c = k && s[k] == s[k - 1] ? c + 1 : 1;
      if (c > p.cmax) p.cmax = c;
    }
    p.smax = s[n - 1];
    if (!p.data)
      snprintf(why, sizeof why, "out of memory");
    else
      cli_draw(size_script, &p, tmp_png, why, sizeof why);
  }
  free(s);
  if (why[0]) {
    char b[1024];
    fprintf(stderr, "setae run: no avalanche size plot: %s\n", ESC(b, why));
    return setae_output_discard(o, png);
  }
  *figure = 1;
  return SETAE_OK;
}

/* The engine with the options of the command line, run. On failure prints one line and
 * returns the exit status (*d may then be set, the caller frees it). */
static int run_engine(const setae_scene *scene, const cli_discrete_opts *opt, const char *fb,
                      setae_discrete **d) {
  char msg[1024], b[1024];
  int st = opt->fft_threads > 1 ? setae_discrete_fft_threads(opt->fft_threads) : SETAE_OK;
  if (st != SETAE_OK) {
    fprintf(stderr, "setae run: %s: FFTW's threads could not be started (%s)\n", fb,
            setae_strerror(st));
    return EXIT_SOLVER;
  }
  struct stat ws;
  if (opt->fft_wisdom && stat(opt->fft_wisdom, &ws) == 0) {
    st = setae_discrete_fft_wisdom_load(opt->fft_wisdom);
    if (st != SETAE_OK) {
      fprintf(stderr, "setae run: --fft-wisdom %s: %s\n", ESC(b, opt->fft_wisdom),
              st == SETAE_ERR_PARSE ? "not FFTW wisdom (fftw_import_wisdom_from_file refused it)"
                                    : "cannot be read");
      return EXIT_INPUT;
    }
  }
  st = setae_discrete_create(scene, d, msg, sizeof msg);
  if (st == SETAE_OK) {
    if ((st = setae_discrete_set_method(*d, opt->method)) ||
        (st = setae_discrete_set_linalg(*d, opt->linalg)) ||
        (!isnan(opt->steps_per_scale) &&
         (st = setae_discrete_set_steps_per_scale(*d, opt->steps_per_scale))) ||
        (opt->npillar_t &&
         (st = setae_discrete_set_pillar_times(*d, opt->npillar_t, opt->pillar_t))))
      snprintf(msg, sizeof msg, "%s", setae_strerror(st));
  } else if (st == SETAE_ERR_NOMEM) {
    snprintf(msg, sizeof msg, "out of memory");
  }
  if (st) {
    fprintf(stderr, "setae: %s: %s\n", fb, ESC(b, msg));
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  {
    /* a run whose estimated cost passes the stated bounds says so before it starts (issue 18;
     * README "Numerics of the discrete engine") */
    setae_discrete_cost c;
    if (setae_discrete_estimate(*d, &c) == SETAE_OK && (c.over_work || c.over_memory) &&
        c.bytes <= c.bytes_limit) /* else refused by the run, with its own message */
      fprintf(stderr,
              "setae run: %s: a large run: about %.3g pillars x %.3g steps = %.3g (bound %.3g) "
              "and %.3g GB (bound %.3g GB); it may take long\n",
              fb, c.pillars, c.steps, c.pillar_steps, SETAE_DISCRETE_WORK_WARN, c.bytes / 1e9,
              SETAE_DISCRETE_MEMORY_WARN / 1e9);
  }
  if ((st = setae_discrete_run(*d)) != SETAE_OK) {
    /* the message names the SUNDIALS flag of a solver failure; "no pillar touches the punch"
     * and other scenes the engine refuses are bad input */
    fprintf(stderr, "setae: %s: %s: %s\n", fb, setae_strerror(st),
            ESC(b, setae_discrete_message(*d)));
    return cli_run_exit_code(st);
  }
  if ((st = setae_discrete_check_finite(*d, scene, msg, sizeof msg)) != SETAE_OK) {
    fprintf(stderr, "setae: %s: %s\n", fb, ESC(b, msg));
    return EXIT_SOLVER;
  }
  /* snapshot times after the end of the run (a jump, full detachment, t_stop) have none */
  size_t n_per = setae_discrete_get_summary(*d)->n_pillars;
  size_t nsnap = n_per ? setae_discrete_npillar_rows(*d) / n_per : 0;
  if (nsnap < opt->npillar_t)
    fprintf(stderr, "setae run: --pillars-at: %zu of the %zu times are after the end of the run "
                    "(t = %.10g); they have no snapshot\n", opt->npillar_t - nsnap,
            opt->npillar_t, setae_discrete_get_summary(*d)->t_last);
  return 0;
}

/* --format json of a discrete run: the keys the text output has, in its order (scene, csv,
 * pillars_csv and pillars_map when written, then the summary's), in *json (the caller's). */
static int discrete_json(const setae_scene *scene, const setae_discrete *d,
                         const cli_discrete_opts *opt, const char *csv, const char *png,
                         const char *av_png, const char *cy_png, int figure, char **json) {
  static const char *const keys[] = {"scene",          "csv",            "pillars_csv",
                                     "pillars_map",    "avalanches_csv", "avalanches_plot",
                                     "cycles_csv",     "cycles_plot"};
  const char *const values[] = {opt->file,           csv,
                                opt->pillars_out,    (figure & 1) ? png : NULL,
                                opt->avalanches_out, (figure & 2) ? av_png : NULL,
                                opt->cycles_out,     (figure & 4) ? cy_png : NULL};
  setae_json *j = NULL;
  int st = cli_json_start(&j, 8, keys, values);
  if (!st) {
    setae_summary_visitor v = setae_json_visitor(j);
    setae_discrete_summary_visit(scene, d, &v);
    st = setae_json_print(j, json);
  }
  setae_json_free(&j);
  return st;
}

/* ---- --cycles-out: one row per cycle and the pull-off against the cycle (issue 22) ----------- */

static int write_cycles(FILE *f, const void *ctx, char *err, size_t errlen) {
  const setae_discrete *d = ctx;
  size_t n = 0;
  const setae_discrete_cycle *c = setae_discrete_cycles(d, &n);
  (void)err;
  (void)errlen;
  fputs("cycle,t_start,Q_m,Q_pulloff,t_pulloff,detach_events,largest_avalanche,detached\n", f);
  for (size_t k = 0; k < n; k++)
    fprintf(f, "%zu,%.15g,%.15g,%.15g,%.15g,%zu,%zu,%d\n", c[k].cycle, c[k].t_start, c[k].Q_m,
            c[k].Q_pulloff, c[k].t_pulloff, c[k].detach_events, c[k].largest_avalanche,
            c[k].detached);
  return SETAE_OK;
}

typedef struct {
  const char *title, *png, *data, *uf;
  size_t n;
} cycle_plot;

static int cycle_script(FILE *f, const void *ctx) {
  const cycle_plot *p = ctx;
  char buf[1100], yl[64];
  int bad = fprintf(f, "set terminal pngcairo size 640,480 noenhanced\nset output ") < 0;
  bad |= setae_gnuplot_path(f, p->png) == EOF;
  bad |= fputs("\nset datafile separator ','\nset title ", f) == EOF;
  snprintf(buf, sizeof buf, "%s: pull-off force by cycle (%zu cycles)", p->title, p->n);
  bad |= setae_gnuplot_string(f, buf) == EOF;
  cli_axis_label(yl, sizeof yl, "Q_pulloff", p->uf);
  bad |= fprintf(f, " font ',9'\nunset key\nset grid\nset xlabel 'cycle'\nset ylabel '%s'\n"
                    "set xrange [0.5:%.17g]\nplot ", yl, (double)p->n + 0.5) < 0;
  bad |= setae_gnuplot_path(f, p->data) == EOF;
  bad |= fputs(" every ::1 using 1:4 with linespoints pt 7 ps 0.8\n", f) == EOF;
  return bad;
}

/* Adds the per-cycle CSV and its PNG (as add_sizes: no figure without gnuplot, said on stderr). */
static int add_cycles(setae_output *o, const char *csv, const char *png, const char *title,
                      const setae_discrete *d, const setae_scene *scene, int *figure, char *err,
                      size_t errlen) {
  *figure = 0;
  int st = setae_output_add(o, csv, write_cycles, d, err, errlen);
  if (st) return st;
  const char *tmp_png = NULL;
  st = setae_output_reserve(o, png, &tmp_png, err, errlen);
  if (st) return st;
  char why[256] = "";
  size_t n = 0;
  setae_discrete_cycles(d, &n);
  cycle_plot p = {title, tmp_png, setae_output_temp_path(o, csv), NULL, n};
  setae_scene_units(scene, NULL, &p.uf, NULL);
  if (!p.data)
    snprintf(why, sizeof why, "out of memory");
  else
    cli_draw(cycle_script, &p, tmp_png, why, sizeof why);
  if (why[0]) {
    char b[1024];
    fprintf(stderr, "setae run: no pull-off plot: %s\n", ESC(b, why));
    return setae_output_discard(o, png);
  }
  *figure = 1;
  return SETAE_OK;
}

/* --steady-state: the solve, its cycle's summary on stdout (nothing is written). */
static int run_steady(const setae_scene *scene, const cli_discrete_opts *opt, const char *fb) {
  char msg[1024], b[1024];
  setae_discrete *d = NULL;
  int st = setae_discrete_create(scene, &d, msg, sizeof msg);
  if (st == SETAE_OK && (st = setae_discrete_set_method(d, opt->method)) == SETAE_OK)
    st = setae_discrete_set_linalg(d, opt->linalg);
  if (st != SETAE_OK) {
    fprintf(stderr, "setae: %s: %s\n", fb, d ? setae_strerror(st) : ESC(b, msg));
    setae_discrete_free(&d);
    return st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  }
  setae_steady_opts so;
  setae_steady_opts_default(&so);
  if (opt->max_cycles > 0) so.max_cycles = opt->max_cycles;
  setae_steady_result r;
  st = setae_discrete_steady_state(d, &so, &r);
  int code = 0;
  if (st != SETAE_OK) {
    fprintf(stderr, "setae: %s: %s: %s\n", fb, setae_strerror(st),
            ESC(b, setae_discrete_message(d)));
    code = cli_run_exit_code(st);
  } else if (!r.converged) {
    fprintf(stderr,
            "setae: %s: the steady state was not found: %s after %ld cycles, last residual "
            "%.3g (tol %.3g)\n",
            fb, r.status, r.cycles, r.residual, so.tol);
    code = EXIT_SOLVER;
  } else {
    const setae_discrete_cycle *c = &r.cycle;
    printf("scene = %s\nsteady_state = converged\nstatus = %s\nsolver = KIN_FP (Anderson, "
           "depth %ld)\ncycles = %ld\niterations = %ld\nrestarts = %ld\nresidual = %.6g\n"
           "tol = %.6g\n"
           "seconds = %.6g\nstate_size = %zu\nQ_m = %.10g\nQ_pulloff = %.10g\n"
           "t_pulloff = %.10g\nt_cycle = %.10g\ndetach_events = %zu\nlargest_avalanche = %zu\n"
           "detached = %s\n",
           fb, r.status, so.maa, r.cycles, r.iterations, r.restarts, r.residual, so.tol,
           r.seconds, r.n,
           c->Q_m, c->Q_pulloff, c->t_pulloff, c->t_length, c->detach_events,
           c->largest_avalanche, c->detached ? "yes" : "no");
  }
  setae_discrete_free(&d);
  return code;
}

int cli_run_discrete(const setae_scene *scene, const cli_discrete_opts *opt) {
  const char *file = opt->file;
  char err[1024], fb[1024], ob[1024];
  ESC(fb, file);
  { /* issue 22: the cycles' options need a cyclic protocol */
    int cyclic = setae_protocol_is_cyclic(setae_scene_protocol(scene));
    const char *need = opt->cycles_out ? "--cycles-out" : opt->steady ? "--steady-state" : NULL;
    if (need && !cyclic) {
      fprintf(stderr, "setae run: %s needs [protocol] type = cyclic, and %s has another protocol\n",
              need, fb);
      return EXIT_INPUT;
    }
    if (opt->max_cycles && !opt->steady) {
      fprintf(stderr, "setae run: --max-cycles applies to --steady-state only\n");
      return EXIT_INPUT;
    }
    if (opt->steady && (opt->out || opt->pillars_out || opt->avalanches_out || opt->cycles_out ||
                        opt->fft_wisdom || opt->json)) {
      fprintf(stderr, "setae run: --steady-state writes no file and prints text: not with --out, "
                      "--pillars-out, --avalanches-out, --cycles-out, --fft-wisdom or --format json\n");
      return EXIT_INPUT;
    }
    if (opt->steady) return run_steady(scene, opt, fb);
  }
  char *csv = NULL, *png = NULL, *av_png = NULL, *cy_png = NULL;
  char *json = NULL; /* --format json: the summary, made before anything is written */
  char *pages = NULL; /* issue 21: the map's pages (comma-separated) when there are more than
                       * MAP_PANELS_MAX snapshots, in place of png */
  if (!opt->out) {
    char *base = cli_base_name(file);
    csv = base ? cli_concat3(base, ".csv", "") : NULL;
    free(base);
  }
  if (opt->pillars_out) png = map_path(opt->pillars_out);
  if (opt->avalanches_out) av_png = map_path(opt->avalanches_out);
  if (opt->cycles_out) cy_png = map_path(opt->cycles_out);
  const char *csv_path = opt->out ? opt->out : csv;
  setae_discrete *d = NULL;
  setae_output *o = NULL;
  int code = 0, st, figure = 0, av_figure = 0, cy_figure = 0;
  const char *paths[8] = {csv_path, opt->pillars_out, png,          opt->fft_wisdom,
                          opt->avalanches_out, av_png, opt->cycles_out, cy_png};
  if (!csv_path || (opt->pillars_out && !png) || (opt->avalanches_out && !av_png) ||
      (opt->cycles_out && !cy_png)) {
    fprintf(stderr, "setae: %s: out of memory\n", fb);
    code = EXIT_SOLVER;
  } else if ((st = cli_preflight(file, paths, 8, err, sizeof err)) != SETAE_OK) {
    if (st == SETAE_ERR_NOMEM)
      fprintf(stderr, "setae: %s: out of memory\n", fb);
    else
      cli_report("setae", err);
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  } else if ((code = run_engine(scene, opt, fb, &d)) != 0) {
    /* reported */
  } else if ((st = setae_output_begin(&o)) || (st = setae_output_set_units(o, scene)) ||
             (st = setae_output_protect(o, file, err, sizeof err)) ||
             (st = setae_output_add_discrete_csv(o, csv_path, d, err, sizeof err)) ||
             (opt->pillars_out &&
              ((st = setae_output_add_pillar_csv(o, opt->pillars_out, d, err, sizeof err)) ||
               (st = add_map(o, png, opt->pillars_out, fb, d, scene, &figure, &pages, err,
                             sizeof err)))) ||
             (opt->avalanches_out &&
              ((st = setae_output_add_avalanche_csv(o, opt->avalanches_out, d, err, sizeof err)) ||
               (st = add_sizes(o, av_png, opt->avalanches_out, fb, d, &av_figure, err,
                               sizeof err)))) ||
             (opt->cycles_out && (st = add_cycles(o, opt->cycles_out, cy_png, fb, d, scene,
                                                  &cy_figure, err, sizeof err))) ||
             (opt->fft_wisdom &&
              (st = setae_output_add(o, opt->fft_wisdom, write_wisdom, NULL, err, sizeof err))) ||
             (opt->json && (st = discrete_json(scene, d, opt, csv_path, pages ? pages : png, av_png,
                                               cy_png, figure | (av_figure << 1) | (cy_figure << 2),
                                               &json))) ||
             (st = setae_output_commit(o, err, sizeof err))) {
    if (st == SETAE_ERR_NOMEM)
      fprintf(stderr, "setae: %s: out of memory\n", fb);
    else
      cli_report("setae", err);
    code = st == SETAE_ERR_NOMEM ? EXIT_SOLVER : EXIT_INPUT;
  } else if (json) {
    printf("%s\n", json);
  } else {
    printf("scene = %s\ncsv = %s\n", fb, ESC(ob, csv_path));
    if (opt->pillars_out) printf("pillars_csv = %s\n", ESC(ob, opt->pillars_out));
    if (figure) printf("pillars_map = %s\n", ESC(ob, pages ? pages : png));
    if (opt->avalanches_out) printf("avalanches_csv = %s\n", ESC(ob, opt->avalanches_out));
    if (av_figure) printf("avalanches_plot = %s\n", ESC(ob, av_png));
    if (opt->cycles_out) printf("cycles_csv = %s\n", ESC(ob, opt->cycles_out));
    if (cy_figure) printf("cycles_plot = %s\n", ESC(ob, cy_png));
    setae_print_discrete_summary(stdout, scene, d);
  }
  setae_output_abort(&o);
  setae_discrete_free(&d);
  free(json);
  free(pages);
  free(csv);
  free(png);
  free(av_png);
  free(cy_png);
  return code;
}
