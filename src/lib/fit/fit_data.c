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

/* ---- columns (issue 21: instrument and pyvisco files) ------------------------------------ */

enum { R_IGNORE, R_TIME, R_FREQ, R_RELAX, R_STORE, R_LOSS, R_TAN, R_ABS, R_COUNT };
#define NCOL_MAX 64

typedef struct {
  int role, shear;
  double scale;      /* SI value = file value * scale */
  const char *unit;  /* the unit as given (suffix; points into unit_text), NULL if none */
  char unit_text[32];
  char name[64];
} column;

static const struct {
  const char *name;
  int role, shear;
} names_known[] = {
    {"t", R_TIME, 0},           {"f", R_FREQ, 0},          {"freq", R_FREQ, 0},
    {"frequency", R_FREQ, 0},   {"omega", R_FREQ, 0},      {"E", R_RELAX, 0},
    {"E_relax", R_RELAX, 0},    {"G", R_RELAX, 1},         {"G_relax", R_RELAX, 1},
    {"E'", R_STORE, 0},         {"E_storage", R_STORE, 0}, {"E_stor", R_STORE, 0},
    {"G'", R_STORE, 1},         {"G_storage", R_STORE, 1}, {"G_stor", R_STORE, 1},
    {"E''", R_LOSS, 0},         {"E_loss", R_LOSS, 0},     {"G''", R_LOSS, 1},
    {"G_loss", R_LOSS, 1},      {"tan_delta", R_TAN, 0},   {"tan(delta)", R_TAN, 0},
    {"tand", R_TAN, 0},         {"|E*|", R_ABS, 0},        {"E*", R_ABS, 0},
    {"E_abs", R_ABS, 0},        {"|G*|", R_ABS, 1},        {"G*", R_ABS, 1},
    {"G_abs", R_ABS, 1}};

static const char *const header_want =
    "expected the header t,E or f,E_storage,E_loss or omega,E_storage,E_loss (with optional "
    "[unit] suffixes; E', E'', G', G'', tan_delta, |E*| and other names: see 'setae material "
    "--help')";

/* the separator of the file: the header's tab, else ';', else ',' */
static char separator_of(const char *header) {
  return strchr(header, '\t') ? '\t' : strchr(header, ';') ? ';' : ',';
}

/* splits s in place at sep into at most max trimmed fields (surrounding double quotes removed);
 * returns the count, or max + 1 if there are more (fields[max] then holds the first extra) */
static int split(char *s, char sep, char *fields[], int max) {
  int n = 0;
  for (char *p = s;;) {
    char *q = strchr(p, sep);
    if (q) *q = '\0';
    char *f = trim(p);
    size_t len = strlen(f);
    if (len >= 2 && f[0] == '"' && f[len - 1] == '"') {
      f[len - 1] = '\0';
      f = trim(f + 1);
    }
    if (n <= max) fields[n] = f;
    n++;
    if (n > max || !q) break;
    p = q + 1;
  }
  return n;
}

/* the unit u for a column of role r: its scale, or 0 if u does not fit r */
static double unit_scale(int r, const char *u) {
  if (r == R_IGNORE) return 1;
  if (r == R_TAN) return !*u || !strcmp(u, "-") || !strcmp(u, "1") ? 1 : 0;
  if (r == R_TIME) return !strcmp(u, "s") ? 1 : !strcmp(u, "ms") ? 1e-3 : 0;
  const unit_def *d = find_unit(u);
  if (!d) return 0;
  return (r == R_FREQ) == (d->freq != 0) ? d->scale : 0;
}

static const char *unit_want(int r) {
  return r == R_TIME ? "[s] or [ms]" : r == R_FREQ ? "[Hz] or [rad/s]"
         : r == R_TAN ? "[-], [1] or none" : "[Pa], [kPa], [MPa] or [GPa]";
}

typedef struct {
  column col[NCOL_MAX];
  int ncol;
  int at[R_COUNT]; /* the column of each role, -1 if none */
  char sep;
} layout;

/* The header: columns by name, their units, the kind of data. SETAE_OK or a failure. */
static int read_header(const loader *L, char *text, int line, const unit_def *ufreq,
                       const unit_def *umod, double nu, setae_fit_data *d, layout *lay) {
  char b[512];
  lay->sep = separator_of(text);
  char *fields[NCOL_MAX + 1];
  int nc = split(text, lay->sep, fields, NCOL_MAX);
  if (nc > NCOL_MAX)
    return lfail(L, SETAE_ERR_PARSE, line, "column %d: expected at most %d columns, got more",
                 NCOL_MAX + 1, NCOL_MAX);
  lay->ncol = nc;
  for (int r = 0; r < R_COUNT; r++) lay->at[r] = -1;
  for (int k = 0; k < nc; k++) {
    column *c = &lay->col[k];
    char *f = fields[k];
    char *br = strchr(f, '[');
    c->unit = NULL;
    if (br) {
      size_t n = strlen(br);
      if (n < 3 || br[n - 1] != ']')
        return lfail(L, SETAE_ERR_PARSE, line, "column %d: expected NAME[UNIT], got '%s'", k + 1,
                     setae_escape(b, sizeof b, f));
      br[n - 1] = '\0';
      *br = '\0';
      snprintf(c->unit_text, sizeof c->unit_text, "%s", br + 1);
      c->unit = c->unit_text;
      f = trim(f);
    }
    snprintf(c->name, sizeof c->name, "%s", f);
    c->role = R_IGNORE;
    c->shear = 0;
    for (size_t i = 0; i < sizeof names_known / sizeof *names_known; i++)
      if (!strcmp(f, names_known[i].name)) c->role = names_known[i].role, c->shear = names_known[i].shear;
    if (c->role != R_IGNORE && lay->at[c->role] >= 0) {
      int x = c->role == R_TIME || c->role == R_FREQ;
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected one %s column, got a second "
                   "(column %d is %s)", setae_escape(b, sizeof b, f), x ? "time or frequency" : "such",
                   lay->at[c->role] + 1, lay->col[lay->at[c->role]].name);
    }
    if (c->role != R_IGNORE) lay->at[c->role] = k;
    if ((c->role == R_TIME && lay->at[R_FREQ] >= 0) || (c->role == R_FREQ && lay->at[R_TIME] >= 0))
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected one time or frequency column, "
                   "got both t and a frequency", setae_escape(b, sizeof b, f));
  }
  int ix = lay->at[R_TIME] >= 0 ? lay->at[R_TIME] : lay->at[R_FREQ];
  if (ix < 0)
    return lfail(L, SETAE_ERR_PARSE, line, "column %s: %s, got no time or frequency column",
                 setae_escape(b, sizeof b, lay->col[0].name), header_want);
  int relax = lay->at[R_TIME] >= 0;
  /* the moduli that make the data */
  static const int dyn_roles[] = {R_STORE, R_LOSS, R_TAN, R_ABS};
  if (relax) {
    for (int i = 0; i < 4; i++)
      if (lay->at[dyn_roles[i]] >= 0)
        return lfail(L, SETAE_ERR_PARSE, line, "column %s: %s, got a dynamic modulus with t",
                     lay->col[lay->at[dyn_roles[i]]].name, header_want);
    if (lay->at[R_RELAX] < 0)
      return lfail(L, SETAE_ERR_PARSE, line, "column %d: %s, got no relaxation modulus E",
                   nc + 1, header_want);
  } else {
    if (lay->at[R_RELAX] >= 0)
      return lfail(L, SETAE_ERR_PARSE, line,
                   "column %s: %s, got a relaxation modulus with a frequency",
                   lay->col[lay->at[R_RELAX]].name, header_want);
    int st_ = lay->at[R_STORE] >= 0, lo = lay->at[R_LOSS] >= 0, ta = lay->at[R_TAN] >= 0,
        ab = lay->at[R_ABS] >= 0;
    if (st_ && lo) {
      if (ta) lay->col[lay->at[R_TAN]].role = R_IGNORE, lay->at[R_TAN] = -1; /* E'' given */
      if (ab) lay->col[lay->at[R_ABS]].role = R_IGNORE, lay->at[R_ABS] = -1;
    } else if (st_ && ta) {
      if (ab) lay->col[lay->at[R_ABS]].role = R_IGNORE, lay->at[R_ABS] = -1;
    } else if (!(ab && ta) || st_ || lo) {
      return lfail(L, SETAE_ERR_PARSE, line,
                   "column %d: %s, got no complete pair (E' and E'', E' and tan_delta, or |E*| "
                   "and tan_delta)", nc + 1, header_want);
    }
  }
  /* shear or tensile, never both */
  int shear = -1;
  for (int k = 0; k < nc; k++) {
    column *c = &lay->col[k];
    if (c->role < R_RELAX || c->role == R_TAN) continue;
    if (shear >= 0 && c->shear != shear)
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected moduli of one kind (all E or "
                   "all G), got E and G", c->name);
    shear = c->shear;
  }
  if (shear == 1 && isnan(nu))
    return lfail(L, SETAE_ERR_INVALID, line, "column %s: expected --nu (shear moduli are "
                 "converted with E = 2(1 + nu) G), got no --nu",
                 lay->col[lay->at[relax ? R_RELAX : R_STORE] >= 0 ? lay->at[relax ? R_RELAX : R_STORE]
                                                                  : lay->at[R_ABS]].name);
  if (shear == 0 && !isnan(nu))
    return lfail(L, SETAE_ERR_INVALID, line, "column %s: --nu converts shear moduli (G', G'', G), "
                 "got tensile moduli", lay->col[lay->at[relax ? R_RELAX : R_STORE] >= 0
                                                    ? lay->at[relax ? R_RELAX : R_STORE]
                                                    : lay->at[R_ABS]].name);
  d->shear = shear == 1;
  d->nu = nu;
  /* units: the suffix, else --units, else t s, f Hz, omega rad/s, moduli Pa */
  d->columns[0] = d->ignored[0] = '\0';
  for (int k = 0; k < nc; k++) {
    column *c = &lay->col[k];
    char *list = c->role == R_IGNORE ? d->ignored : d->columns;
    size_t used = strlen(list);
    snprintf(list + used, sizeof d->columns - used, "%s%s", used ? "," : "", c->name);
    const unit_def *dflt = c->role == R_FREQ ? ufreq : c->role >= R_RELAX && c->role != R_TAN ? umod : NULL;
    if (c->role == R_IGNORE) {
      c->scale = 1;
    } else if (c->unit) {
      c->scale = unit_scale(c->role, c->unit);
      if (!(c->scale > 0))
        return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected the unit %s, got '%s'",
                     c->name, unit_want(c->role), setae_escape(b, sizeof b, c->unit));
      const unit_def *u = find_unit(c->unit);
      if (u && dflt && u != dflt)
        return lfail(L, SETAE_ERR_PARSE, line,
                     "column %s: expected the unit %s (as --units declares), got '%s'", c->name,
                     dflt->name, u->name);
    } else if (dflt) {
      c->scale = dflt->scale;
    } else {
      c->scale = c->role == R_FREQ && strcmp(c->name, "omega") ? units_known[0].scale : 1;
    }
  }
  d->kind = relax ? SETAE_FIT_RELAXATION : SETAE_FIT_DYNAMIC;
  snprintf(d->x_name, sizeof d->x_name, "%.15s", lay->col[ix].name);
  return SETAE_OK;
}

/* A units row (after the header): one unit per column; a column's suffix must agree. Returns
 * SETAE_OK or a failure. */
static int read_units_row(const loader *L, char *fields[], int n, int line, const unit_def *ufreq,
                          const unit_def *umod, layout *lay, setae_fit_data *d) {
  char b[512];
  if (n != lay->ncol)
    return lfail(L, SETAE_ERR_PARSE, line, "column %d: expected a units row of %d fields (one "
                 "per column), got %d", n < lay->ncol ? n + 1 : lay->ncol + 1, lay->ncol, n);
  for (int k = 0; k < n; k++) {
    column *c = &lay->col[k];
    char *u = fields[k];
    size_t len = strlen(u);
    if (len >= 2 && u[0] == '[' && u[len - 1] == ']') u[len - 1] = '\0', u++;
    if (c->role == R_IGNORE) continue;
    double sc = unit_scale(c->role, u);
    if (!(sc > 0) || (!*u && c->role != R_TAN))
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected the unit %s in the units row, "
                   "got '%s'", c->name, unit_want(c->role), setae_escape(b, sizeof b, u));
    if (c->unit && strcmp(c->unit, u))
      return lfail(L, SETAE_ERR_PARSE, line, "column %s: expected the unit [%s] of the header, "
                   "got '%s' in the units row", c->name, c->unit, setae_escape(b, sizeof b, u));
    const unit_def *fu = find_unit(u);
    const unit_def *dflt = c->role == R_FREQ ? ufreq : c->role >= R_RELAX && c->role != R_TAN ? umod : NULL;
    if (fu && dflt && fu != dflt)
      return lfail(L, SETAE_ERR_PARSE, line,
                   "column %s: expected the unit %s (as --units declares), got '%s'", c->name,
                   dflt->name, fu->name);
    c->scale = sc;
  }
  (void)d;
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
  return setae_fit_data_load_nu(path, units, NAN, out, err, errlen);
}

/* reverses the points of d (read in decreasing x) */
static void reverse(setae_fit_data *d) {
  for (size_t i = 0, j = d->n ? d->n - 1 : 0; i < j; i++, j--) {
    double t = d->x[i];
    d->x[i] = d->x[j], d->x[j] = t;
    t = d->E[i], d->E[i] = d->E[j], d->E[j] = t;
    if (d->E2) t = d->E2[i], d->E2[i] = d->E2[j], d->E2[j] = t;
    int l = d->line[i];
    d->line[i] = d->line[j], d->line[j] = l;
  }
}

int setae_fit_data_load_nu(const char *path, const char *units, double nu, setae_fit_data *out,
                           char *err, size_t errlen) {
  char b[512];
  loader L = {path, err, errlen};
  memset(out, 0, sizeof *out);
  const unit_def *uf, *um;
  int st = parse_units(units, &uf, &um, err, errlen);
  if (st) return st;
  if (!isnan(nu) && !(nu >= 0 && nu <= 0.5)) {
    snprintf(err, errlen, "--nu: expected a Poisson ratio in [0, 0.5], got %g", nu);
    return SETAE_ERR_INVALID;
  }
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
  layout lay;
  memset(&lay, 0, sizeof lay);
  int line = 0, have_header = 0, rows = 0, prev_line = 0, dir = 0; /* dir: +1 up, -1 down */
  size_t cap = 0;
  char text[FIELD_MAX];
  setae_lines rd;
  setae_lines_file(&rd, f);
  int ncol = 0;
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
      st = read_header(&L, s, line, uf, um, nu, &d, &lay);
      ncol = d.kind == SETAE_FIT_RELAXATION ? 2 : 3;
      have_header = 1;
      continue;
    }
    char *fld[NCOL_MAX + 1];
    int n = split(s, lay.sep, fld, NCOL_MAX);
    /* a units row: the first row after the header whose time or frequency is not a number */
    double probe;
    int ix = lay.at[R_TIME] >= 0 ? lay.at[R_TIME] : lay.at[R_FREQ];
    if (rows == 0 && d.n == 0 && ix < n && ix <= NCOL_MAX &&
        setae_parse_number(fld[ix], &probe) == SETAE_NUMBER_MALFORMED) {
      rows = 1; /* the units row */
      st = read_units_row(&L, fld, n > NCOL_MAX ? NCOL_MAX + 1 : n, line, uf, um, &lay, &d);
      continue;
    }
    rows = 1;
    if (n > lay.ncol) {
      st = lfail(&L, SETAE_ERR_PARSE, line, "column %d: expected %d columns, got '%s'",
                 lay.ncol + 1, lay.ncol, setae_escape(b, sizeof b, fld[lay.ncol]));
      break;
    }
    double raw[R_COUNT] = {0};
    for (int k = 0; k < lay.ncol && !st; k++) {
      const column *c = &lay.col[k];
      if (c->role == R_IGNORE) continue;
      const char *want = c->role == R_TIME ? "a time > 0" : c->role == R_FREQ ? "a frequency > 0"
                         : c->role == R_TAN ? "a loss factor > 0" : "a modulus > 0";
      if (k >= n) {
        st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected %s, got '' (missing)", c->name,
                   c->role == R_TIME || c->role == R_FREQ ? "a number" : want);
        break;
      }
      double v = 0;
      int sn = (int)setae_parse_number(fld[k], &v);
      if (sn) {
        st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected %s, got '%s'%s", c->name, want,
                   setae_escape(b, sizeof b, fld[k]),
                   sn == SETAE_NUMBER_NONFINITE ? " (not a finite number)" : " (not a number)");
        break;
      }
      if (!(v > 0)) {
        st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected %s, got '%s'", c->name, want,
                   setae_escape(b, sizeof b, fld[k]));
        break;
      }
      v *= c->scale;
      if (c->shear) v *= 2 * (1 + nu);
      if (!isfinite(v) || v == 0) {
        st = lfail(&L, SETAE_ERR_PARSE, line,
                   "column %s: expected %s whose value in SI units is finite, got '%s'", c->name,
                   want, setae_escape(b, sizeof b, fld[k]));
        break;
      }
      if ((c->role == R_TIME || c->role == R_FREQ) && d.n) {
        double last = d.x[d.n - 1];
        int up = v > last, down = v < last;
        if (d.n == 1 && down) dir = -1;
        if (d.n == 1 && up) dir = 1;
        if (dir == 0 || (dir > 0 && !up) || (dir < 0 && !down)) {
          st = lfail(&L, SETAE_ERR_PARSE, line,
                     "column %s: expected a value %s than the one on line %d (%s strictly "
                     "%s), got '%s'",
                     c->name, dir < 0 ? "smaller" : "greater", prev_line, c->name,
                     dir < 0 ? "decreasing" : "increasing", setae_escape(b, sizeof b, fld[k]));
          break;
        }
      }
      raw[c->role] = v;
    }
    if (st) break;
    double v[MAXCOL] = {0, 0, 0};
    v[0] = raw[R_TIME] > 0 ? raw[R_TIME] : raw[R_FREQ];
    if (d.kind == SETAE_FIT_RELAXATION) {
      v[1] = raw[R_RELAX];
    } else if (lay.at[R_LOSS] >= 0) {
      v[1] = raw[R_STORE], v[2] = raw[R_LOSS];
    } else if (lay.at[R_STORE] >= 0) {
      v[1] = raw[R_STORE], v[2] = raw[R_STORE] * raw[R_TAN];
    } else {
      v[1] = raw[R_ABS] / sqrt(1 + raw[R_TAN] * raw[R_TAN]), v[2] = v[1] * raw[R_TAN];
    }
    if (!(v[1] > 0 && (ncol == 2 || (v[2] > 0 && isfinite(v[2]))))) {
      st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected moduli whose E' and E'' are "
                 "finite and > 0, got E' = %g, E'' = %g", lay.col[lay.at[R_TAN] >= 0 ? lay.at[R_TAN] : 0].name,
                 v[1], ncol == 3 ? v[2] : 0);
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
    st = lfail(&L, SETAE_ERR_PARSE, line, "column %s: expected data rows after the header, got none",
               d.x_name);
  if (st) {
    setae_fit_data_clear(&d);
    return st;
  }
  int ix = lay.at[R_TIME] >= 0 ? lay.at[R_TIME] : lay.at[R_FREQ];
  d.x_scale = lay.col[ix].scale;
  for (int k = 0; k < lay.ncol; k++)
    if (lay.col[k].role >= R_RELAX && lay.col[k].role != R_TAN) {
      d.E_scale = lay.col[k].scale;
      break;
    }
  if (dir < 0) reverse(&d);
  *out = d;
  return SETAE_OK;
}
