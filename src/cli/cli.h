/* cli.h: what the commands of the setae program share (src/cli only; not part of libsetae). */
#ifndef SETAE_CLI_H
#define SETAE_CLI_H

#include <stdio.h>

#include <stddef.h>

#include "setae/discrete.h"
#include "setae/io.h"
#include "setae/scene.h"

#define EXIT_INPUT 2  /* bad command line, scene file or output path */
#define EXIT_SOLVER 3 /* the integrator failed, or gave no finite answer */
#define EXIT_MISFIT 4 /* issue 21: a fit converged on systematic residuals (fit, material fit) */

/* Every message and every line of stdout that echoes input goes through ESC (setae_escape):
 * control bytes are shown as \n, \x1b, ..., so one message stays one line. */
#define ESC(buf, text) setae_escape(buf, sizeof buf, text)

/* --rtol and its kin (OPT): ARG as exactly one number in the scene files' grammar, no blanks
 * around it, in [1e-14, 1e-2] (or 0 when zero_ok). 0 and *out on success; else 1 and the line
 * "OPT: expected one number in [1e-14, 1e-2], got 'ARG' (why)" in msg (ARG escaped). */
int cli_parse_tol(const char *opt, const char *arg, int zero_ok, double *out, char *msg,
                  size_t msglen);

/* One line on stderr: "PREFIX: MESSAGE", the message escaped. */
void cli_report(const char *prefix, const char *msg);

/* The exit status of a failed run: the solver's (3) for a failed solve or memory, else bad
 * input (2). */
int cli_run_exit_code(int st);

/* The last component of path without its extension (a leading dot is kept); the caller's. */
char *cli_base_name(const char *path);
/* a + b + c as a new string (the caller's), NULL when out of memory */
char *cli_concat3(const char *a, const char *b, const char *c);

/* Runs gnuplot (looked up on PATH, no shell) with the script on its standard input, its
 * output to /dev/null. Returns 0 if it exited with status 0, else 1 with the reason in why. */
int cli_run_gnuplot(const char *script, size_t len, char *why, size_t whylen);

/* Draws the figure PNG (a temporary file of an output transaction): the gnuplot script that
 * script(f, ctx) writes (0: written) is run by cli_run_gnuplot, and PNG must then exist and not
 * be empty. Returns 0, or 1 with the reason in why ("out of memory", gnuplot's failure, "gnuplot
 * wrote no figure"). */
typedef int (*cli_script_fn)(FILE *f, const void *ctx);
int cli_draw(cli_script_fn script, const void *ctx, const char *png, char *why, size_t whylen);

/* What 'setae run' passes to the discrete engine (src/cli/run_discrete.c). */
typedef struct {
  const char *file;        /* the scene file (protected: no output may replace it) */
  const char *out;         /* the time history CSV, or NULL: FILE's base name .csv */
  const char *pillars_out; /* the pillar snapshots CSV, or NULL (then npillar_t = 0) */
  const double *pillar_t;  /* the snapshot times */
  size_t npillar_t;
  setae_discrete_method method;
  setae_discrete_linalg linalg;
  double steps_per_scale;  /* the recurrence's step, or NaN: the engine's default */
  int json;                /* --format json: the summary as one JSON object */
  int fft_threads;         /* --fft-threads: FFTW's threads (0: the default, one) */
  const char *fft_wisdom;  /* --fft-wisdom: FFTW's wisdom read (if it exists) and written, or NULL */
  const char *avalanches_out; /* --avalanches-out: the detachment events CSV (and its size
                               * distribution's PNG beside it), or NULL */
  const char *cycles_out;  /* --cycles-out: the per-cycle CSV (and its PNG), or NULL (issue 22) */
  int steady;              /* --steady-state */
  long max_cycles;         /* --max-cycles (0: the default) */
} cli_discrete_opts;

/* For 'setae run --format json': a new JSON object (setae_json_free) holding the text keys
 * keys[k] = values[k] (those with values[k] NULL left out), for the summary's keys to follow
 * through its visitor. SETAE_OK or SETAE_ERR_NOMEM. */
int cli_json_start(setae_json **j, size_t n, const char *const keys[],
                   const char *const values[]);

/* 'setae run' on a scene whose foundation is discrete (scene is the caller's, rtol already
 * applied). Prints the summary on stdout, messages on stderr; returns the exit status. */
int cli_run_discrete(const setae_scene *scene, const cli_discrete_opts *opt);

/* 'setae material SUBCOMMAND ...' (src/cli/material_fit.c): ARGV after "material". Returns the
 * exit status. */
int cli_material(int argc, char **argv);

/* 'setae fit SCENE DATA.csv --vary KEYS ...' (src/cli/scene_fit.c): ARGV after "fit".
 * Returns the exit status. */
int cli_fit(int argc, char **argv);

/* 'setae sweep SCENE --vary KEY=SPEC ... --out MAP.csv' (src/cli/sweep.c): ARGV after "sweep".
 * Returns the exit status. */
int cli_sweep(int argc, char **argv);

/* 'setae formulas SCENE [--format text|json]' (src/cli/formulas.c): ARGV after "formulas".
 * Returns the exit status. */
int cli_formulas(int argc, char **argv);

/* issue 21: "NAME [UNIT]" into buf, or NAME alone when unit is NULL (unnamed units). */
static inline void cli_axis_label(char *buf, size_t n, const char *name, const char *unit) {
  if (unit) snprintf(buf, n, "%s [%s]", name, unit);
  else snprintf(buf, n, "%s", name);
}

/* ---- common.c: option values ------------------------------------------------------------ */

/* Status of ARG as exactly one number in the scene files' grammar (setae_parse_number), with no
 * blanks around it: SETAE_NUMBER_OK, _MALFORMED, _NONFINITE, or 3 for surrounding blanks. */
int cli_number(const char *arg, double *out);
/* " (why)" for a cli_number status that is not SETAE_NUMBER_OK */
const char *cli_number_why(int st);
/* --rtol: one number in [1e-14, 1e-2]. On error prints one line naming cmd and returns 1. */
int cli_parse_rtol(const char *cmd, const char *arg, double *out);
/* OPT "T1,T2,...": finite times >= 0 in non-decreasing order. Returns the count and the list in
 * *out (the caller's), or 0 after printing one line naming cmd. */
size_t cli_parse_times(const char *cmd, const char *opt, const char *arg, double **out);
/* OPT: a whole number in [lo, hi] in the scene files' grammar (1e3 too) into *out: 0, or 1 after
 * one line naming cmd */
int cli_parse_whole(const char *cmd, const char *opt, const char *arg, double lo, double hi,
                    long *out);
/* OPT: one of the n names; returns its index, or -1 after one line naming cmd (want: the
 * names as the message lists them). */
int cli_parse_choice(const char *cmd, const char *opt, const char *arg, const char *const names[],
                     int n, const char *want);
/* Refuses bad output paths before a long run: a transaction that protects SCENE, reserves the
 * n paths (NULL ones skipped) and is then abandoned (the real one after the run checks again).
 * SETAE_OK, or the status with the message in err. */
int cli_preflight(const char *scene, const char *const paths[], size_t n, char *err,
                  size_t errlen);

/* ---- the commands (ARGV after the command's name; each returns the exit status) ---------- */
int cli_run(int argc, char **argv);     /* run.c */
int cli_compare(int argc, char **argv); /* compare.c */

/* ---- common.c: the option scanner (GNU conventions, issue 21) ----------------------------
 * cli_opt: does argv[*i] name the option LONG (e.g. "--out") or its short alias SHORT (e.g.
 * "-o", NULL: none)? "--out=V" and "-oV" give V; "--out V" and "-o V" take the next argument
 * (advancing *i), or give NULL when there is none. 1 when it matched (*val set), else 0.
 * cli_flag: the same for an option without a value ("--force"); "--force=V" is refused with
 * one line naming cmd (then *bad = 1). */
int cli_opt(int argc, char **argv, int *i, const char *lng, const char *shrt, const char **val);
int cli_flag(const char *cmd, const char *arg, const char *lng, int *bad);
/* "-h" or "--help" */
int cli_is_help(const char *arg);
/* the name "-": standard output */
int cli_is_stdout(const char *path);

/* ---- common.c: '-' as a transaction's target (standard output) --------------------------
 * The target goes to a file in a private temporary directory (mkdtemp in $TMPDIR or /tmp, made
 * part of o with setae_output_created_dir), so its writer is the one a file gets; just before the
 * commit cli_stdout_take reads it into memory and drops it from o, and cli_stdout_put writes
 * it to stdout after the commit succeeded: a failed run writes nothing to stdout. */
typedef struct {
  char *dir, *path; /* the directory and the target's name in it ("DIR/stdout") */
  char *buf;        /* the contents, after cli_stdout_take */
  size_t len;
} cli_stdout;
int cli_stdout_begin(cli_stdout *s, setae_output *o, char *err, size_t errlen);
int cli_stdout_take(cli_stdout *s, setae_output *o, char *err, size_t errlen);
/* writes the contents taken to stdout (0, or 1 on a write error) */
int cli_stdout_put(cli_stdout *s);
void cli_stdout_end(cli_stdout *s);

/* ---- common.c: a summary as 'key = value' lines or one JSON object (--format json) -------
 * One call per key in the printed order, so that the two formats can never disagree: text
 * prints "key = value" (a number with FMT, e.g. "%.10g", nan as "nan"; text escaped) on f;
 * JSON collects the keys (setae_json: numbers that read back as the same double, nan as null)
 * and cli_kv_end prints the object on one line. cli_kv_end returns 0, or EXIT_SOLVER after
 * "CMD: out of memory" on stderr. */
typedef struct {
  FILE *f;
  setae_json *j; /* NULL: text */
  setae_summary_visitor v;
  int nomem;
} cli_kv;
void cli_kv_begin(cli_kv *k, FILE *f, int json);
void cli_kv_num(cli_kv *k, const char *key, const char *fmt, double v);
void cli_kv_int(cli_kv *k, const char *key, long v);
void cli_kv_text(cli_kv *k, const char *key, const char *v);
void cli_kv_textf(cli_kv *k, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int cli_kv_end(cli_kv *k, const char *cmd);
/* --format text|json (OPT's value ARG): 0 text, 1 json, -1 after one line naming cmd */
int cli_parse_format(const char *cmd, const char *arg);

/* A JSON number in the style of setae_json (the shortest of %.15g..%.17g that reads back as v,
 * with a fraction or an exponent; non-finite as null), for output that nests (compare,
 * formulas); NULL when out of memory. The setae program runs in the C locale. */
struct cJSON;
struct cJSON *cli_json_number(double v);


/* ---- figures.c: the figures' format, labels and palette (issue 21) ----------------------- */
/* The one rule from a figure file's extension (any case) to its gnuplot terminal: .png
 * pngcairo, .pdf pdfcairo, .svg svg; NULL for any other name. cli_draw then checks the file's
 * first bytes (the PNG signature, %PDF-, <svg or <?xml). */
const char *cli_figure_terminal(const char *path);
/* The check each command makes on its figure option before any run: 0 for NULL or a name
 * cli_figure_terminal knows; else EXIT_INPUT after one line "CMD: OPT FILE: expected a figure
 * file ending in .png, .pdf or .svg" (none when cmd is NULL). */
int cli_figure_check(const char *cmd, const char *opt, const char *path);
/* The script's first lines: the terminal of FINAL's format at w x h pixels (PDF: 96 pixels an
 * inch) and "set output TMP" (the transaction's temporary file). 0, or 1 on a stream error. */
int cli_figure_open(FILE *f, const char *final, const char *tmp, int w, int h);
/* A perceptual palette (viridis) as explicit gnuplot palette points. 0 or 1. */
int cli_figure_palette(FILE *f);
/* "KEY [UNIT]" into buf for a scene key or a summary quantity of known dimension (punch.R
 * [mm], adhesion.p_c [N/mm^2], Q_pulloff [N], material.rho [-]) when u (length, force, time)
 * names the units; else KEY alone. Returns 1 if a unit was given. KEY is escaped. */
int cli_key_label(char *buf, size_t n, const char *key, const char *const u[3]);

#endif
