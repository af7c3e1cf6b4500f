/* setae/io.h: scene files (INI, parsed with libinih), CSV output (all-or-nothing output
 * transactions) and the key = value summary. */
#ifndef SETAE_IO_H
#define SETAE_IO_H

#include <stddef.h>
#include <stdio.h>

#include "setae/discrete.h"
#include "setae/scene.h"
#include "setae/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The number grammar of every setae input (scene files and command-line values): one decimal
 * floating-point number [+-]digits[.digits][(e|E)[+-]digits], surrounding whitespace allowed.
 * NaN, infinities and values outside the range of double (overflow, or underflow to a
 * subnormal or zero) give SETAE_NUMBER_NONFINITE; anything else that is not exactly one number
 * (empty, '1.2.3', '1e', hex, trailing text) gives SETAE_NUMBER_MALFORMED. *out is written only
 * on SETAE_NUMBER_OK. */
typedef enum {
  SETAE_NUMBER_OK = 0,
  SETAE_NUMBER_MALFORMED = 1,
  SETAE_NUMBER_NONFINITE = 2
} setae_number_status;
setae_number_status setae_parse_number(const char *text, double *out);

/* Reads a scene file. On failure returns SETAE_ERR_IO / SETAE_ERR_PARSE / SETAE_ERR_INVALID /
 * SETAE_ERR_UNSUPPORTED (a combination the solver cannot do), or a setter's status, and
 * writes one line "FILE:LINE: [section] key: what was expected" into err. *out is owned by the
 * caller (setae_scene_free). */
int setae_scene_load(const char *path, setae_scene **out, char *err, size_t errlen);

/* The text of the scene file PATH with each parameter keys[i] ("section.key", the names of
 * setae_scene_set_param in setae/fit.h) set to values[i] (%.17g): the key's line in its
 * section is replaced (with its continuation lines), or added at the end of the section, or
 * the section is added; every other line is kept as it was. Setting adhesion.p_c on a
 * Schapery law given by Gc, b, chi comments those three lines out (p_c replaces them,
 * eq. 63). comment (may be NULL) goes first, each of its lines as a '#' line. The text is read
 * back before it is returned: it must load as a scene and give every value (to 1e-14
 * relative; rho is stored through g). On success *text (NUL-terminated, the caller's: free())
 * and *len; else a status and one line in err. */
int setae_scene_edit(const char *path, const char *comment, size_t nkeys,
                     const char *const keys[], const double values[], char **text, size_t *len,
                     char *err, size_t errlen);
/* The same on the scene text data[0..data_len) (up to a NUL), named path in messages. */
int setae_scene_edit_mem(const char *path, const char *data, size_t data_len,
                         const char *comment, size_t nkeys, const char *const keys[],
                         const double values[], char **text, size_t *len, char *err,
                         size_t errlen);

/* Reads the [material] section of FILE (a material file, or a whole scene file whose other
 * sections are checked for syntax only), with the same one-line errors. *out is the caller's. */
int setae_material_load(const char *path, setae_material **out, char *err, size_t errlen);
/* issue 21: setae_material_load for use in scene: when both the file ([units] time) and the
 * scene (setae_scene_units) name their time unit, the relaxation times are converted to the
 * scene's; otherwise they are taken as they are (scene NULL: as setae_material_load). */
int setae_material_load_for(const char *path, const setae_scene *scene, setae_material **out,
                            char *err, size_t errlen);

/* ---- Output ------------------------------------------------------------------------------
 * Every file setae writes goes through an output transaction: each target is first written to
 * its own temporary file beside it (mkstemp, same directory, so the final rename cannot cross
 * file systems), and only when every file of the transaction has been written completely are
 * they renamed into place. On any failure the temporary files are removed and every target that
 * existed before is left untouched. A target is refused (one-line message naming it) when it
 * exists and is not a regular file (symbolic link, FIFO, directory, device, socket), when it is
 * the same file as one of the protected inputs (same st_dev and st_ino), or when the same
 * target is named twice in one transaction. Just before the renames each target is checked
 * again (still absent, or still the same regular file). The renames are not one atomic step, so
 * each existing target first gets a hard link beside it (NAME.old-XXXXXX), and if a rename fails
 * the ones before it are undone (the original files renamed back, new files removed); only on a
 * file system without hard links can an existing target then not be put back, and the message
 * says so.
 * Error messages escape the names they echo (setae_escape). A transaction is not thread-safe;
 * creating a temporary file reads the umask (umask(2) is called twice), so the files get the
 * mode 0666 & ~umask that fopen would give them. */
typedef struct setae_output setae_output;

/* Starts an empty transaction, owned by the caller (setae_output_abort frees it). */
int setae_output_begin(setae_output **out);
/* issue 21: the CSV tables added to o after this call carry the units of scene in their headers
 * (t[s], delta[mm], Q[N], p[N/mm^2], ...) when the scene names them (setae_scene_units); with
 * unnamed units (the default) the headers stay bare. */
int setae_output_set_units(setae_output *o, const setae_scene *scene);

/* Marks the existing file PATH (followed if it is a symbolic link) as an input: no target of
 * this transaction may be the same file. SETAE_ERR_IO if it cannot be stat'ed. */
int setae_output_protect(setae_output *o, const char *path, char *err, size_t errlen);

/* Writes the contents of one target: returns SETAE_OK or a status with a message in err (the
 * message need not name the file; the transaction prefixes "PATH: "). Stream errors are
 * checked by the transaction too. */
typedef int (*setae_output_writer)(FILE *f, const void *ctx, char *err, size_t errlen);

/* Checks the target PATH, creates its temporary file and calls write(f, ctx) on it; the
 * temporary file is complete and closed on return. On failure the transaction is unchanged
 * (the caller then usually aborts it). */
int setae_output_add(setae_output *o, const char *path, setae_output_writer write,
                     const void *ctx, char *err, size_t errlen);

/* Like setae_output_add for a target that another program writes: creates the (empty)
 * temporary file and gives its name in *tmp (owned by o, valid until commit or abort). */
int setae_output_reserve(setae_output *o, const char *path, const char **tmp, char *err,
                         size_t errlen);

/* The temporary file of the target PATH added before (for a program that reads it before the
 * commit), or NULL if PATH is not a target of o. */
const char *setae_output_temp_path(const setae_output *o, const char *path);

/* Drops the target PATH from the transaction and removes its temporary file. SETAE_ERR_INVALID
 * if PATH is not a target of o. */
int setae_output_discard(setae_output *o, const char *path);

/* Renames every temporary file onto its target (see above). After the commit, successful or
 * not, only setae_output_abort may be called. */
int setae_output_commit(setae_output *o, char *err, size_t errlen);

/* Removes the temporary files not committed, frees *o and sets it to NULL (NULL accepted). */
void setae_output_abort(setae_output **o);

/* Signals. While any transaction is open, a handler of its own is installed for SIGHUP, SIGINT,
 * SIGQUIT, SIGTERM, SIGPIPE and SIGXFSZ (those not ignored when the first transaction began; the
 * previous actions are put back when the last one ends, unless the program has replaced the
 * handler meanwhile). A signal whose previous action was a handler of the program's goes on to
 * that handler (install it before the first transaction begins); one whose action was the
 * default first kills and reaps the children started by setae_output_spawnp, removes the
 * temporary file of every target of every open transaction, and then ends the program by the
 * same signal with its default action. The commit runs with these signals blocked, so a
 * signal never leaves it half done: it acts when the commit has ended, after the renames (then
 * there is no temporary file left) or after their undoing. The same signals are blocked while a
 * temporary file is created or removed, so that none exists that a handler would not see.
 * Handlers run on the thread the signal is delivered to; a program whose other threads do not
 * block these signals may have the handler read the registry while a transaction is changed.
 *
 * setae_output_signal_exit(SIG) does the second case from a handler of the program's (for a
 * program whose handler decides, e.g. a second SIGINT): async-signal-safe, does not return. */
void setae_output_signal_exit(int sig);

/* DIR was just created (mkdir) to hold targets of o: it is removed (rmdir, so only while empty)
 * when o ends without a successful commit (setae_output_abort, or a signal as above). */
int setae_output_created_dir(setae_output *o, const char *dir);

/* Starts FILE (looked up on PATH as execvp does, no shell) with ARGV, its standard input from
 * the descriptor in_fd (-1: /dev/null), standard output and error to /dev/null, and the signal
 * mask of the caller; 0 and *pid, or an errno value. Until setae_output_waitpid reaps it, a
 * signal that ends the program (above) kills it before the temporary files are removed, so a
 * program that draws into a temporary file (gnuplot) cannot write it again afterwards. */
int setae_output_spawnp(const char *file, char *const argv[], int in_fd, long *pid);
/* Waits for the child pid of setae_output_spawnp to end (EINTR retried) and reaps it: 0 and its
 * wait status in *status, or -1 with errno. */
int setae_output_waitpid(long pid, int *status);

/* Writers for a transaction. The time history t,delta,a,Q,phase with a header; every value must
 * be finite, except delta on a detached row, which may be NaN (after detachment under a force
 * table delta does not apply). Anything else non-finite gives SETAE_ERR_INVALID before a byte
 * is written ("row K: Q = inf is not finite"). */
int setae_output_add_rows(setae_output *o, const char *path, size_t n, const setae_row rows[],
                          char *err, size_t errlen);
int setae_output_add_csv(setae_output *o, const char *path, const setae_solver *s, char *err,
                         size_t errlen);
/* t,r,p of the pressure profiles (setae_solver_set_pressure_times), every value finite. */
int setae_output_add_pressure_rows(setae_output *o, const char *path, size_t n,
                                   const setae_pressure_row rows[], char *err, size_t errlen);
int setae_output_add_pressure_csv(setae_output *o, const char *path, const setae_solver *s,
                                  char *err, size_t errlen);

/* One-file transactions: write the CSV to PATH, all or nothing, with the rules above. */
int setae_write_csv(const char *path, const setae_solver *s, char *err, size_t errlen);
int setae_write_pressure_csv(const char *path, const setae_solver *s, char *err, size_t errlen);

/* SETAE_OK if every event value of S is finite or NaN (NaN: does not apply), and every row and
 * pressure row of s obeys the writers' rules above; else SETAE_ERR_INVALID and one line naming
 * the first bad value ("Q_pulloff = -inf is not finite"). */
int setae_summary_check_finite(const setae_summary *S, char *err, size_t errlen);
int setae_output_check_finite(const setae_solver *s, char *err, size_t errlen);

/* A summary's keys, one call per key in the printed order: a number (NaN: does not apply), an
 * integer, or a text value. The same list feeds the key = value printout, JSON output and the
 * columns of a sweep, so they can never disagree. */
typedef struct {
  void (*number)(void *ctx, const char *key, double v);
  void (*integer)(void *ctx, const char *key, long v);
  void (*text)(void *ctx, const char *key, const char *v);
  void *ctx;
} setae_summary_visitor;

/* The homogenized summary of a run of s on scene, key by key to v (the keys of
 * setae_print_summary). */
void setae_summary_visit(const setae_scene *scene, const setae_solver *s,
                         const setae_summary_visitor *v);

/* key = value lines: the scene's derived parameters, the events and the solver statistics
 * (numbers with %.10g, NaN as "nan"). */
void setae_print_summary(FILE *f, const setae_scene *scene, const setae_solver *s);

/* ---- The discrete engine's outputs (setae/discrete.h) ---------------------------------------
 * The time history t,delta,a,Q,n_attached with a header (delta, a, Q as in setae_discrete_row):
 * every value finite, except delta on a row with no pillar attached, which may be NaN (delta0
 * does not apply there under force control) and is written as "nan", as the homogenized writer
 * writes it. Anything else non-finite gives SETAE_ERR_INVALID before a byte is written
 * ("row K: Q = inf is not finite"). */
int setae_output_add_discrete_rows(setae_output *o, const char *path, size_t n,
                                   const setae_discrete_row rows[], char *err, size_t errlen);
/* The pillar snapshots t,x,y,P,delta,state (setae_discrete_set_pillar_times; state by
 * setae_pillar_state_name), every value finite. */
int setae_output_add_pillar_rows(setae_output *o, const char *path, size_t n,
                                 const setae_pillar_row rows[], char *err, size_t errlen);
/* The same from a run of d (SETAE_ERR_STATE, "PATH: no results to write", unless d has run
 * successfully). */
int setae_output_add_discrete_csv(setae_output *o, const char *path, const setae_discrete *d,
                                  char *err, size_t errlen);
int setae_output_add_pillar_csv(setae_output *o, const char *path, const setae_discrete *d,
                                char *err, size_t errlen);
/* The detachment events (setae_discrete_avalanches) as t,delta,Q_before,Q_after,size,r_min,
 * r_max,clusters with a header, one row per event (%.17g: they read back as the same double);
 * delta may be "nan" (force control with no pillar attached after the event), every other value
 * finite (SETAE_ERR_INVALID before a byte is written: "avalanche row K: Q_after = inf is not
 * finite"). A run without detachment writes the header alone. */
int setae_output_add_avalanche_rows(setae_output *o, const char *path, size_t n,
                                    const setae_discrete_avalanche rows[], char *err,
                                    size_t errlen);
int setae_output_add_avalanche_csv(setae_output *o, const char *path, const setae_discrete *d,
                                   char *err, size_t errlen);

/* SETAE_OK if every value of the discrete summary S of a run of SCENE is finite where it
 * applies and NaN only where it does not (t_inc, t_pulloff, t_end, t_jump and the values of
 * their events are NaN when the event did not happen; delta at an event may be NaN under force
 * control; Q_jump may be NaN); else SETAE_ERR_INVALID and one line naming the first bad value.
 * setae_discrete_check_finite checks the summary, every row and every pillar row of d. */
int setae_discrete_summary_check_finite(const setae_discrete_summary *S, const setae_scene *scene,
                                        char *err, size_t errlen);
int setae_discrete_check_finite(const setae_discrete *d, const setae_scene *scene, char *err,
                                size_t errlen);

/* key = value lines of a discrete run of SCENE: the array and the scene's parameters, the events,
 * the patch (radius_auto = 1 with the rule when the engine chose it), the pillar counts, the
 * integrator and linear algebra that ran, and the solver statistics. The keys the homogenized
 * summary also has mean the same; a value that does not apply is "nan". */
void setae_print_discrete_summary(FILE *f, const setae_scene *scene, const setae_discrete *d);
/* The same keys to a visitor. */
void setae_discrete_summary_visit(const setae_scene *scene, const setae_discrete *d,
                                  const setae_summary_visitor *v);

/* ---- The summary as JSON ------------------------------------------------------------------
 * One JSON object on one line, built from the visitor above, so it has the keys of the
 * key = value summary in the same order:
 *   number   a JSON number that reads back as the same double (the shortest of %.15g, %.16g,
 *            %.17g that does), always with a fraction or an exponent ("1.0", "2.5e-07"); NaN
 *            (does not apply), and any other non-finite value, is null, never a number;
 *   integer  a JSON integer, exact ("%ld");
 *   text     a JSON string of the text escaped as on the key = value line (setae_escape: valid
 *            UTF-8, control bytes as \n, \xHH), so the two outputs agree to the byte.
 * The decimal point is '.' whatever the locale. A setae_json collects such keys; its visitor
 * lets a program add its own (the CLI adds scene and csv) before a summary's. */
typedef struct setae_json setae_json;

/* An empty object, owned by the caller (setae_json_free). SETAE_ERR_NOMEM. */
int setae_json_create(setae_json **out);
/* The visitor that appends each key it is given to j (ctx is j, valid while j is). An
 * allocation failure on the way is remembered and reported by setae_json_print. A key given
 * again (a second warning line, one fitted_scene per scene) becomes one array of its values in
 * the order given, at the place of the first: the object never holds a key twice. */
setae_summary_visitor setae_json_visitor(setae_json *j);
/* The object as text, without a newline, in *out (from malloc: the caller frees it with free).
 * SETAE_ERR_NOMEM if an append or the printing ran out of memory; *out is then NULL. */
int setae_json_print(const setae_json *j, char **out);
/* Frees *j and sets it to NULL (NULL accepted). */
void setae_json_free(setae_json **j);

/* The summary of a run of s on scene (the keys of setae_print_summary) / of a discrete run of d
 * (the keys of setae_print_discrete_summary) as one JSON object in *out (the caller frees it).
 * SETAE_ERR_STATE unless the run succeeded, SETAE_ERR_NOMEM. */
int setae_summary_json(const setae_scene *scene, const setae_solver *s, char **out);
int setae_discrete_summary_json(const setae_scene *scene, const setae_discrete *d, char **out);

/* Copies TEXT into buf (buflen >= 4) for a message or a key = value line: every control
 * character (bytes 0x00-0x1f and 0x7f, and the C1 controls U+0080-U+009F) and every byte that
 * is not part of valid UTF-8 is written as an escape (\n, \t, \r, else \xHH), so an echoed
 * name stays on one line and cannot drive the terminal. Backslashes are kept as they are, so
 * text that was escaped before comes through unchanged. Cut with "..." when it does not fit.
 * Returns buf; NULL text gives "(null)". */
const char *setae_escape(char *buf, size_t buflen, const char *text);

/* Writes TEXT to f as a gnuplot string literal that gnuplot reads back as exactly TEXT: single
 * quotes with ' doubled when TEXT has no control byte (gnuplot does no substitution inside
 * single quotes), else double quotes with every byte other than [A-Za-z0-9 ._,/+-] as an octal
 * escape \ooo (so no backquote, @ or $ ever reaches gnuplot's scanner). Returns 0 or EOF. */
int setae_gnuplot_string(FILE *f, const char *text);

/* The same for a file name: a relative name gets a leading "./", so that gnuplot never takes it
 * for one of its special files ('<command', '|command', '-', '+', '~/...'). */
int setae_gnuplot_path(FILE *f, const char *path);

/* issue 23: setae_scene_load on the len bytes at data (need not be NUL-terminated; a NUL byte is
 * refused like any control byte), reported under the file name `name` in the messages; relative
 * file names in the text (material = FILE, sites = FILE) are taken from the directory of name.
 * Same statuses and one-line messages as setae_scene_load; *out is the caller's. */
int setae_scene_load_mem(const char *name, const void *data, size_t len, setae_scene **out,
                         char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
