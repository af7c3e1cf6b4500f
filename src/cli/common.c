/* common.c: what the commands share: option values, messages, exit codes, names, JSON. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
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

/* ---- command-line values ---------------------------------------------------------------- */

/* Status of ARG as exactly one number in the scene files' grammar (setae_parse_number), with no
 * blanks around it: SETAE_NUMBER_OK, _MALFORMED, _NONFINITE, or 3 for surrounding blanks. */
int cli_number(const char *arg, double *out) {
  size_t n = strlen(arg);
  if (n && (isspace((unsigned char)arg[0]) || isspace((unsigned char)arg[n - 1]))) return 3;
  return (int)setae_parse_number(arg, out);
}

const char *cli_number_why(int st) {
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
           zero_ok ? " or 0" : "", arg ? ESC(b, arg) : "", cli_number_why(st));
  return 1;
}

/* --rtol: one number in [1e-14, 1e-2]. On error prints one line naming cmd and returns 1. */
int cli_parse_rtol(const char *cmd, const char *arg, double *out) {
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
size_t cli_parse_times(const char *cmd, const char *opt, const char *arg, double **out) {
  static const char *want = "expected times >= 0 separated by commas, in non-decreasing order";
  char b[1024], b2[512];
  *out = NULL;
  if (!arg) {
    fprintf(stderr, "%s: %s needs a value: %s\n", cmd, opt, want);
    return 0;
  }
  size_t len = strlen(arg), cap = 1;
  for (const char *p = arg; *p; p++) cap += *p == ',';
  double *t = malloc(cap * sizeof *t);
  char *copy = malloc(len + 1);
  if (!t || !copy) {
    fprintf(stderr, "%s: %s: out of memory\n", cmd, opt);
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
    const char *why = st ? cli_number_why(st)
                      : v < 0 ? " (negative)"
                      : n && v < t[n - 1] ? " (smaller than the time before it)"
                                          : NULL;
    if (why) {
      fprintf(stderr, "%s: %s: %s, got '%s': time %zu is '%s'%s\n", cmd, opt, want,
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


/* --method / --linalg (OPT): one of the n names; returns its index, or -1 after one line. */
int cli_parse_choice(const char *cmd, const char *opt, const char *arg, const char *const names[], int n,
                        const char *want) {
  char b[1024];
  for (int k = 0; arg && k < n; k++)
    if (!strcmp(arg, names[k])) return k;
  if (!arg)
    fprintf(stderr, "%s: %s needs a value: %s\n", cmd, opt, want);
  else
    fprintf(stderr, "%s: %s: expected %s, got '%s'\n", cmd, opt, want, ESC(b, arg));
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


int cli_json_start(setae_json **j, size_t n, const char *const keys[],
                   const char *const values[]) {
  int st = setae_json_create(j);
  setae_summary_visitor v = st ? (setae_summary_visitor){0} : setae_json_visitor(*j);
  for (size_t k = 0; k < n && !st; k++)
    if (values[k]) v.text(v.ctx, keys[k], values[k]);
  return st;
}

/* Refuses bad output paths before a long run. */
int cli_preflight(const char *scene, const char *const paths[], size_t n, char *err,
                     size_t errlen) {
  setae_output *o = NULL;
  const char *tmp;
  int st = setae_output_begin(&o);
  if (!st) st = setae_output_protect(o, scene, err, errlen);
  for (size_t k = 0; k < n && !st; k++)
    if (paths[k]) st = setae_output_reserve(o, paths[k], &tmp, err, errlen);
  setae_output_abort(&o);
  return st;
}


/* ---- the option scanner ----------------------------------------------------------------- */

int cli_opt(int argc, char **argv, int *i, const char *lng, const char *shrt, const char **val) {
  const char *a = argv[*i];
  size_t n = strlen(lng);
  if (!strncmp(a, lng, n) && (a[n] == '\0' || a[n] == '=')) {
    if (a[n] == '=') {
      *val = a + n + 1;
    } else {
      *val = *i + 1 < argc ? argv[*i + 1] : NULL;
      if (*val) (*i)++;
    }
    return 1;
  }
  size_t m = shrt ? strlen(shrt) : 0;
  if (m && !strncmp(a, shrt, m)) {
    if (a[m]) {
      *val = a + m;
    } else {
      *val = *i + 1 < argc ? argv[*i + 1] : NULL;
      if (*val) (*i)++;
    }
    return 1;
  }
  return 0;
}

int cli_flag(const char *cmd, const char *arg, const char *lng, int *bad) {
  size_t n = strlen(lng);
  if (strncmp(arg, lng, n)) return 0;
  if (arg[n] == '\0') return 1;
  if (arg[n] != '=') return 0;
  char b[1024];
  fprintf(stderr, "%s: %s takes no value, got '%s'\n", cmd, lng, ESC(b, arg));
  *bad = 1;
  return 1;
}

int cli_is_help(const char *arg) { return !strcmp(arg, "-h") || !strcmp(arg, "--help"); }

int cli_is_stdout(const char *path) { return path && !strcmp(path, "-"); }

int cli_parse_format(const char *cmd, const char *arg) {
  static const char *const formats[] = {"text", "json"};
  return cli_parse_choice(cmd, "--format", arg, formats, 2, "'text' or 'json'");
}

/* ---- '-': standard output through a transaction ------------------------------------------ */

int cli_stdout_begin(cli_stdout *s, setae_output *o, char *err, size_t errlen) {
  *s = (cli_stdout){0};
  const char *tmp = getenv("TMPDIR");
  if (!tmp || !*tmp) tmp = "/tmp";
  s->dir = cli_concat3(tmp, "/setae-stdout-", "XXXXXX");
  if (!s->dir) return SETAE_ERR_NOMEM;
  if (!mkdtemp(s->dir)) {
    snprintf(err, errlen, "standard output: cannot create a temporary directory in %.400s: %s",
             tmp, strerror(errno));
    free(s->dir);
    s->dir = NULL;
    return SETAE_ERR_IO;
  }
  s->path = cli_concat3(s->dir, "/stdout", "");
  if (!s->path || setae_output_created_dir(o, s->dir) != SETAE_OK) {
    rmdir(s->dir);
    return SETAE_ERR_NOMEM;
  }
  return SETAE_OK;
}

int cli_stdout_take(cli_stdout *s, setae_output *o, char *err, size_t errlen) {
  const char *tmp = setae_output_temp_path(o, s->path);
  FILE *f = tmp ? fopen(tmp, "rb") : NULL;
  if (!f) {
    snprintf(err, errlen, "standard output: cannot read back its temporary file");
    return SETAE_ERR_IO;
  }
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap);
  int st = buf ? SETAE_OK : SETAE_ERR_NOMEM;
  while (!st) {
    if (len == cap) {
      char *nb = cap < ((size_t)-1) / 2 ? realloc(buf, 2 * cap) : NULL;
      if (!nb) {
        st = SETAE_ERR_NOMEM;
        break;
      }
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0) {
      if (ferror(f)) {
        snprintf(err, errlen, "standard output: cannot read back its temporary file");
        st = SETAE_ERR_IO;
      }
      break;
    }
  }
  fclose(f);
  if (st) {
    free(buf);
    return st;
  }
  s->buf = buf;
  s->len = len;
  setae_output_discard(o, s->path);
  rmdir(s->dir);
  return SETAE_OK;
}

int cli_stdout_put(cli_stdout *s) {
  return s->len && fwrite(s->buf, 1, s->len, stdout) != s->len;
}

void cli_stdout_end(cli_stdout *s) {
  if (s->dir) rmdir(s->dir); /* empty by now (abort or take removed its file) */
  free(s->dir);
  free(s->path);
  free(s->buf);
  *s = (cli_stdout){0};
}

/* ---- key = value or JSON ------------------------------------------------------------------ */

void cli_kv_begin(cli_kv *k, FILE *f, int json) {
  *k = (cli_kv){f, NULL, {0}, 0};
  if (json) {
    if (setae_json_create(&k->j) != SETAE_OK) k->nomem = 1;
    else k->v = setae_json_visitor(k->j);
  }
}

void cli_kv_num(cli_kv *k, const char *key, const char *fmt, double v) {
  if (k->j) {
    k->v.number(k->v.ctx, key, v);
  } else if (!k->nomem) {
    fprintf(k->f, "%s = ", key);
    if (isnan(v)) fputs("nan", k->f);
    else fprintf(k->f, fmt, v);
    fputc('\n', k->f);
  }
}

void cli_kv_int(cli_kv *k, const char *key, long v) {
  if (k->j) k->v.integer(k->v.ctx, key, v);
  else if (!k->nomem) fprintf(k->f, "%s = %ld\n", key, v);
}

void cli_kv_text(cli_kv *k, const char *key, const char *v) {
  char b[2048];
  if (k->j) k->v.text(k->v.ctx, key, v);
  else if (!k->nomem) fprintf(k->f, "%s = %s\n", key, ESC(b, v));
}

void cli_kv_textf(cli_kv *k, const char *key, const char *fmt, ...) {
  char b[2048];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(b, sizeof b, fmt, ap);
  va_end(ap);
  cli_kv_text(k, key, b);
}

int cli_kv_end(cli_kv *k, const char *cmd) {
  int code = 0;
  if (k->j || k->nomem) {
    char *txt = NULL;
    if (k->nomem || setae_json_print(k->j, &txt) != SETAE_OK) {
      fprintf(stderr, "%s: out of memory\n", cmd);
      code = EXIT_SOLVER;
    } else {
      fprintf(k->f, "%s\n", txt);
    }
    free(txt);
  }
  setae_json_free(&k->j);
  return code;
}

cJSON *cli_json_number(double v) {
  if (!isfinite(v)) return cJSON_CreateNull();
  char buf[48];
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  if (!strpbrk(buf, ".eE")) strcat(buf, ".0");
  return cJSON_CreateRaw(buf);
}

int cli_parse_whole(const char *cmd, const char *opt, const char *arg, double lo, double hi,
                    long *out) {
  char b[1024];
  double v = 0;
  int ns = arg ? cli_number(arg, &v) : SETAE_NUMBER_OK;
  if (!arg || ns != SETAE_NUMBER_OK || !(v >= lo && v <= hi) || v != floor(v)) {
    fprintf(stderr, "%s: %s: expected a whole number from %.0f to %.0f, got '%s'%s\n", cmd, opt,
            lo, hi, arg ? ESC(b, arg) : "", arg ? cli_number_why(ns) : " (no value)");
    return 1;
  }
  *out = (long)v;
  return 0;
}
