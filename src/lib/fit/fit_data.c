/* fit_data.c: setae_fit_data_load, the CSV of measured moduli (grammar in setae/fit.h). */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "util/fault.h"
#include "util/lines.h"
#include "setae/io.h"

#define MAXCOL 3
#define FIELD_MAX 4096

typedef struct {
  const char *path;
  char *err;
  size_t errlen;
} loader;

static int lfail(const loader *L, int st, int line, const char *fmt, ...) {
  char b[1024];
  int k = snprintf(L->err, L->errlen, "%s:%d: ", setae_escape(b, sizeof b, L->path), line);
  if (k >= 0 && (size_t)k < L->errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(L->err + k, L->errlen - (size_t)k, fmt, ap);
    va_end(ap);
  }
  return st;
}

/* blanks stripped in place */
static char *trim(char *s) {
  while (*s == ' ' || *s == '\t') s++;
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r' || s[n - 1] == '\n'))
    s[--n] = '\0';
  return s;
}

typedef struct {
  const char *name;
  double scale; /* SI value = file value * scale */
  int freq;     /* 1: a frequency unit, 0: a modulus unit */
} unit_def;

static const unit_def units_known[] = {
    {"Hz", 2 * 3.14159265358979323846, 1}, {"rad/s", 1, 1}, {"Pa", 1, 0},
    {"kPa", 1e3, 0}, {"MPa", 1e6, 0}, {"GPa", 1e9, 0}};

static const unit_def *find_unit(const char *u) {
  for (size_t k = 0; k < sizeof units_known / sizeof *units_known; k++)
    if (!strcmp(u, units_known[k].name)) return &units_known[k];
  return NULL;
}

void setae_fit_data_clear(setae_fit_data *d) {
  if (!d) return;
  free(d->x);
  free(d->E);
  free(d->E2);
  free(d->source);
  free(d->line);
  memset(d, 0, sizeof *d);
}

/* appends one point (growing the arrays) */
static int push(setae_fit_data *d, size_t *cap, const double v[], int ncol, int line) {
  if (d->n == *cap) {
    size_t c = *cap ? 2 * *cap : 64;
    double *x = setae_realloc(d->x, c * sizeof *x);
    if (x) d->x = x;
    double *E = x ? setae_realloc(d->E, c * sizeof *E) : NULL;
    if (E) d->E = E;
    double *E2 = E && ncol == 3 ? setae_realloc(d->E2, c * sizeof *E2) : NULL;
    if (E2) d->E2 = E2;
    int *ln = E && (ncol == 2 || E2) ? setae_realloc(d->line, c * sizeof *ln) : NULL;
    if (!ln) return SETAE_ERR_NOMEM;
    d->line = ln;
    *cap = c;
  }
  d->x[d->n] = v[0];
  d->E[d->n] = v[1];
  if (ncol == 3) d->E2[d->n] = v[2];
  d->line[d->n++] = line;
  return SETAE_OK;
}

/* The header: column names and units. Returns SETAE_OK or a failure (message written). */
static int read_header(const loader *L, char *text, int line, const unit_def *ufreq,
                       const unit_def *umod, setae_fit_data *d, char names[MAXCOL][64],
                       double scale[MAXCOL], int *ncol) {
  static const char *want = "expected the header t,E or f,E_storage,E_loss or "
                            "omega,E_storage,E_loss (with optional [unit] suffixes)";
  char b[512];
  int nc = 0;
  char *p = text;
  for (;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    char *f = trim(p);
    if (nc == MAXCOL)
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: %s, got %d or more columns",
                   setae_escape(b, sizeof b, f), want, nc + 1);
    char *br = strchr(f, '[');
    const char *unit = NULL;
    if (br) {
      size_t n = strlen(br);
      if (n < 3 || br[n - 1] != ']')
        return lfail(L, SETAE_ERR_PARSE, line, "column %d: expected NAME[UNIT], got '%s'",
                     nc + 1, setae_escape(b, sizeof b, f));
      br[n - 1] = '\0';
      *br = '\0';
      unit = br + 1;
      f = trim(f);
    }
    static const char *const expect[2][MAXCOL] = {{"t", "E", ""}, {"f", "E_storage", "E_loss"}};
    int ok = 0;
    if (nc == 0) ok = !strcmp(f, "t") || !strcmp(f, "f") || !strcmp(f, "omega");
    else ok = !strcmp(f, expect[names[0][0] != 't'][nc]);
    if (!ok || strlen(f) >= 64)
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: %s, got '%s'",
                   setae_escape(b, sizeof b, f), want, setae_escape(b, sizeof b, f));
    strcpy(names[nc], f);
    int is_freq = nc == 0 && f[0] != 't';
    const unit_def *dflt = nc == 0 ? (is_freq ? ufreq : NULL) : umod;
    double sc = 1;
    if (unit) {
      const unit_def *u = find_unit(unit);
      int fits = u && (nc == 0 ? (is_freq ? u->freq : 0) : !u->freq);
      if (nc == 0 && !is_freq && !strcmp(unit, "s")) fits = 1, u = NULL;
      if (!fits)
        return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected the unit %s, got '%s'", f,
                     nc == 0 ? (is_freq ? "[Hz] or [rad/s]" : "[s]")
                             : "[Pa], [kPa], [MPa] or [GPa]",
                     setae_escape(b, sizeof b, unit));
      if (u && dflt && u != dflt)
        return lfail(L, SETAE_ERR_PARSE, line,
                     "column %s: expected the unit %s (as --units declares), got '%s'", f,
                     dflt->name, u->name);
      sc = u ? u->scale : 1;
    } else if (dflt) {
      sc = dflt->scale;
    } else if (is_freq) {
      sc = !strcmp(f, "f") ? units_known[0].scale : 1;
    }
    scale[nc++] = sc;
    if (!comma) break;
    p = comma + 1;
  }
  if (nc != (names[0][0] == 't' ? 2 : 3))
    return lfail(L, SETAE_ERR_PARSE, line, "column %d: %s, got %d column%s", nc + 1, want, nc,
                 nc == 1 ? "" : "s");
  *ncol = nc;
  d->kind = names[0][0] == 't' ? SETAE_FIT_RELAXATION : SETAE_FIT_DYNAMIC;
  snprintf(d->x_name, sizeof d->x_name, "%.15s", names[0]);
  d->x_scale = scale[0];
  d->E_scale = scale[1];
  return SETAE_OK;
}

/* --units: "U1,U2" with at most one frequency and one modulus unit */
static int parse_units(const char *units, const unit_def **uf, const unit_def **um, char *err,
                       size_t errlen) {
  *uf = *um = NULL;
  if (!units) return SETAE_OK;
  char buf[256], b[512];
  if (strlen(units) >= sizeof buf) {
    snprintf(err, errlen, "--units: expected Hz|rad/s and/or Pa|kPa|MPa|GPa, got '%s'",
             setae_escape(b, sizeof b, units));
    return SETAE_ERR_INVALID;
  }
  strcpy(buf, units);
  char *p = buf;
  for (;;) {
    char *comma = strchr(p, ',');
    if (comma) *comma = '\0';
    const unit_def *u = find_unit(p);
    const unit_def **slot = u ? (u->freq ? uf : um) : NULL;
    if (!u || *slot) {
      snprintf(err, errlen,
               "--units: expected one frequency unit (Hz or rad/s) and/or one modulus unit "
               "(Pa, kPa, MPa or GPa) separated by a comma, got '%s'",
               setae_escape(b, sizeof b, units));
      return SETAE_ERR_INVALID;
    }
    *slot = u;
    if (!comma) break;
    p = comma + 1;
  }
  return SETAE_OK;
}

int setae_fit_data_load(const char *path, const char *units, setae_fit_data *out, char *err,
                        size_t errlen) {
  char b[512];
  loader L = {path, err, errlen};
  memset(out, 0, sizeof *out);
  const unit_def *uf, *um;
  int st = parse_units(units, &uf, &um, err, errlen);
  if (st) return st;
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open: %s", setae_escape(b, sizeof b, path), strerror(errno));
    return SETAE_ERR_IO;
  }
  setae_fit_data d = {0};
  d.source = setae_malloc(strlen(path) + 1);
  if (!d.source) {
    fclose(f);
    snprintf(err, errlen, "out of memory");
    return SETAE_ERR_NOMEM;
  }
  strcpy(d.source, path);
  char names[MAXCOL][64] = {{0}};
  double scale[MAXCOL] = {1, 1, 1};
  int ncol = 0, line = 0, have_header = 0, prev_line = 0;
  size_t cap = 0;
  char text[FIELD_MAX];
  setae_lines rd;
  setae_lines_file(&rd, f);
  while (!st) {
    /* the shared line reader (util/lines.h): a NUL or control byte, or an over-long line, is
     * refused with its line, never cut off or split into lines that fgets() would hand on */
    setae_lines_status rs = setae_lines_next(&rd, text, FIELD_MAX - 2, NULL);
    line = rd.lineno;
    if (rs == SETAE_LINES_END) break;
    if (rs != SETAE_LINES_OK) {
      char msg[400];
      setae_lines_message(&rd, rs, text, FIELD_MAX - 2, msg, sizeof msg);
      if (rs == SETAE_LINES_IO) {
        snprintf(err, errlen, "%s: %s", setae_escape(b, sizeof b, path), msg);
        st = SETAE_ERR_IO;
      } else {
        st = lfail(&L, SETAE_ERR_PARSE, line, "%s", msg);
      }
      break;
    }
    char *s = text;
    if (line == 1 && !strncmp(s, "\xef\xbb\xbf", 3)) s += 3; /* a UTF-8 byte-order mark */
    s = trim(s);
    if (!*s || *s == '#') continue;
    if (!have_header) {
      st = read_header(&L, s, line, uf, um, &d, names, scale, &ncol);
      have_header = 1;
      continue;
    }
    double v[MAXCOL];
    int c = 0;
    char *p = s;
    for (;;) {
      char *comma = strchr(p, ',');
      if (comma) *comma = '\0';
      char *fld = trim(p);
      if (c == ncol) {
        st = lfail(&L, SETAE_ERR_PARSE, line, "column %d: expected %d columns, got '%s'", c + 1,
                   ncol, setae_escape(b, sizeof b, fld));
        break;
      }
      int sn = (int)setae_parse_number(fld, &v[c]);
      const char *want = c > 0                              ? "a modulus > 0"
                         : d.kind == SETAE_FIT_RELAXATION ? "a time > 0"
                                                          : "a frequency > 0";
      if (sn) {
        st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected %s, got '%s'%s", names[c],
                   want, setae_escape(b, sizeof b, fld),
                   sn == SETAE_NUMBER_NONFINITE ? " (not a finite number)" : " (not a number)");
        break;
      }
      if (!(v[c] > 0)) {
        st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected %s, got '%s'", names[c], want,
                   setae_escape(b, sizeof b, fld));
        break;
      }
      v[c] *= scale[c];
      if (!isfinite(v[c]) || v[c] == 0) {
        st = lfail(&L, SETAE_ERR_PARSE, line,
                   "column %s: expected %s whose value in SI units is finite, got '%s'", names[c],
                   want, setae_escape(b, sizeof b, fld));
        break;
      }
      if (c == 0 && d.n && !(v[0] > d.x[d.n - 1])) {
        st = lfail(&L, SETAE_ERR_PARSE, line,
                   "column %s: expected a value greater than the one on line %d (%s strictly "
                   "increasing), got '%s'",
                   names[0], prev_line, names[0], setae_escape(b, sizeof b, fld));
        break;
      }
      c++;
      if (!comma) break;
      p = comma + 1;
    }
    if (st) break;
    if (c < ncol) {
      st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected %s, got '' (missing)",
                 names[c], c == 0 ? "a number" : "a modulus > 0");
      break;
    }
    if ((st = push(&d, &cap, v, ncol, line))) {
      snprintf(err, errlen, "out of memory");
      break;
    }
    prev_line = line;
  }
  fclose(f);
  if (!st && !have_header)
    st = lfail(&L, SETAE_ERR_PARSE, line ? line : 1,
               "column 1: expected the header t,E or f,E_storage,E_loss or "
               "omega,E_storage,E_loss, got an empty file");
  if (!st && d.n == 0)
    st = lfail(&L, SETAE_ERR_PARSE, line,
               "column %s: expected data rows after the header, got none", names[0]);
  if (st) {
    setae_fit_data_clear(&d);
    return st;
  }
  *out = d;
  return SETAE_OK;
}
