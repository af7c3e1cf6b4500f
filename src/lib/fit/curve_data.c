/* curve_data.c: reading a measured force curve ("t,Q" or "delta,Q" CSV, optional sigma column)
 * for setae_fit_scenes (setae/fit.h). Issue 21: the columns are found by name, so `setae run`'s
 * own CSV (t,delta,a,Q,phase or t,delta,a,Q,n_attached, with [unit] suffixes under [units])
 * reads back in; exact duplicate rows are one point, and a jump (equal t, another Q) two. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "util/fault.h"
#include "util/lines.h"

#define CURVE_LINE_MAX 512
#define CURVE_FIELDS_MAX 64

/* splits s at commas into at most CURVE_FIELDS_MAX + 1 fields; the count, 0 on a too long one */
static int split(const char *s, char out[][CURVE_LINE_MAX]) {
  int nf = 0;
  const char *b = s;
  for (;;) {
    const char *c = strchr(b, ',');
    const char *e = c ? c : b + strlen(b);
    if (nf == CURVE_FIELDS_MAX + 1 || !setae_lines_field(b, e, out[nf], CURVE_LINE_MAX)) return 0;
    nf++;
    if (!c) return nf;
    b = c + 1;
  }
}

void setae_curve_free(setae_curve *c) {
  if (!c) return;
  free(c->x);
  free(c->Q);
  free(c->sigma);
  memset(c, 0, sizeof *c);
}

const char *setae_curve_axis_name(setae_curve_axis axis) {
  return axis == SETAE_CURVE_DELTA ? "delta" : "t";
}

static int grow(setae_curve *c, size_t *cap, int with_sigma) {
  if (c->n < *cap) return 1;
  size_t nc = *cap ? 2 * *cap : 256;
  double *nx = setae_realloc(c->x, nc * sizeof *nx);
  if (!nx) return 0;
  c->x = nx;
  double *nq = setae_realloc(c->Q, nc * sizeof *nq);
  if (!nq) return 0;
  c->Q = nq;
  if (with_sigma) {
    double *ns = setae_realloc(c->sigma, nc * sizeof *ns);
    if (!ns) return 0;
    c->sigma = ns;
  }
  *cap = nc;
  return 1;
}

typedef struct {
  int t, delta, q, sigma; /* the column of each name, -1 if none */
  int x;                  /* the abscissa: t if there is one, else delta */
  char x_unit[32], q_unit[32]; /* their [UNIT] suffixes, "" for none */
} curve_cols;

/* The header of a curve: columns by name (t, delta, Q, sigma), each with an optional unit
 * suffix "[UNIT]" (blanks before it allowed), any other column ignored by name. SETAE_OK and
 * the columns, or SETAE_ERR_PARSE and one line in err. The field texts lose their suffix. */
static int curve_header(char fl[][CURVE_LINE_MAX], int nf, const char *path, int lineno,
                        curve_cols *c, char *err, size_t errlen) {
  static const char *const want =
      "expected the header 't,Q' or 'delta,Q' (with an optional third column 'sigma'; columns "
      "found by name, in any order, with optional [unit] suffixes, others ignored)";
  if (nf == 0) {
    snprintf(err, errlen, "%s:%d: %s", path, lineno, want);
    return SETAE_ERR_PARSE;
  }
  *c = (curve_cols){-1, -1, -1, -1, -1, "", ""};
  char unit[CURVE_FIELDS_MAX + 1][32];
  for (int k = 0; k < nf; k++) {
    char *f = fl[k], *br = strchr(f, '[');
    unit[k][0] = '\0';
    if (br) {
      size_t n = strlen(br);
      char *e = br;
      while (e > f && (e[-1] == ' ' || e[-1] == '\t')) e--;
      if (n < 3 || br[n - 1] != ']' || memchr(br + 1, '[', n - 2) || memchr(br + 1, ']', n - 2) ||
          e == f) {
        char b[128];
        snprintf(err, errlen, "%s:%d: column %d: expected NAME or NAME[UNIT], got '%s'", path,
                 lineno, k + 1, setae_escape(b, sizeof b, f));
        return SETAE_ERR_PARSE;
      }
      snprintf(unit[k], sizeof unit[k], "%.*s", (int)(n - 2), br + 1);
      *e = 0;
    }
    int *slot = !strcmp(f, "t")       ? &c->t
                : !strcmp(f, "delta") ? &c->delta
                : !strcmp(f, "Q")     ? &c->q
                : !strcmp(f, "sigma") ? &c->sigma
                                      : NULL;
    if (!slot) continue;
    if (*slot >= 0) {
      snprintf(err, errlen, "%s:%d: column %d: expected one column named %s, got a second "
               "(column %d is the first)", path, lineno, k + 1, f, *slot + 1);
      return SETAE_ERR_PARSE;
    }
    *slot = k;
  }
  c->x = c->t >= 0 ? c->t : c->delta;
  if (c->x < 0 || c->q < 0) {
    snprintf(err, errlen, "%s:%d: %s", path, lineno, want);
    return SETAE_ERR_PARSE;
  }
  snprintf(c->x_unit, sizeof c->x_unit, "%s", unit[c->x]);
  snprintf(c->q_unit, sizeof c->q_unit, "%s", unit[c->q]);
  return SETAE_OK;
}

/* xcol NULL: a curve (header t,Q or delta,Q); else a summary curve (header XCOL,YCOL) */
static int read_data(const char *file, const char *xcol, const char *ycol, setae_curve *out,
                     char *err, size_t errlen) {
  if (!err) errlen = 0;
  if (!file || !out) return SETAE_ERR_INVALID;
  char path[512]; /* the name in messages, escaped: a message stays one printable line */
  setae_escape(path, sizeof path, file);
  memset(out, 0, sizeof *out);
  FILE *f = fopen(file, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open for reading", path);
    return SETAE_ERR_IO;
  }
  char(*fl)[CURVE_LINE_MAX] = setae_malloc((CURVE_FIELDS_MAX + 1) * sizeof *fl);
  char line[CURVE_LINE_MAX + 1];
  int lineno = 0, header = 0, nfields = 0, st = SETAE_OK;
  size_t cap = 0;
  const char *xname = "t";
  curve_cols cols = {-1, -1, -1, -1, -1, "", ""};
  if (!fl) {
    snprintf(err, errlen, "%s: out of memory", path);
    st = SETAE_ERR_NOMEM;
  }
  setae_lines rd;
  setae_lines_file(&rd, f);
  while (st == SETAE_OK) {
    /* the shared line reader (util/lines.h): a NUL or control byte, or an over-long line, is
     * refused with its line, never cut off or split into lines that fgets() would hand on */
    setae_lines_status rs = setae_lines_next(&rd, line, CURVE_LINE_MAX, NULL);
    lineno = rd.lineno;
    if (rs == SETAE_LINES_END) break;
    if (rs != SETAE_LINES_OK) {
      char msg[400];
      setae_lines_message(&rd, rs, line, CURVE_LINE_MAX, msg, sizeof msg);
      if (rs == SETAE_LINES_IO)
        snprintf(err, errlen, "%s: %s", path, msg);
      else
        snprintf(err, errlen, "%s:%d: %s", path, lineno, msg);
      st = rs == SETAE_LINES_IO ? SETAE_ERR_IO : SETAE_ERR_PARSE;
      break;
    }
    char *s = line;
    if (lineno == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3;
    while (*s == ' ' || *s == '\t') s++;
    if (!*s || *s == '#') continue;
    int nf = split(s, fl);
    if (!header && xcol) {
      if ((nf != 2 && nf != 3) || strcmp(fl[0], xcol) || strcmp(fl[1], ycol) ||
          (nf == 3 && strcmp(fl[2], "sigma"))) {
        char xe[128], ye[128];
        snprintf(err, errlen,
                 "%s:%d: expected the header '%s,%s' (the --x key and the --y summary key, "
                 "with an optional third column 'sigma')",
                 path, lineno, setae_escape(xe, sizeof xe, xcol),
                 setae_escape(ye, sizeof ye, ycol));
        st = SETAE_ERR_PARSE;
        break;
      }
      header = 1;
      nfields = nf;
      out->axis = SETAE_CURVE_T;
      xname = xcol;
      continue;
    }
    if (!header) {
      if (!(st = curve_header(fl, nf, path, lineno, &cols, err, errlen))) {
        header = 1;
        nfields = nf;
        out->axis = cols.x == cols.t ? SETAE_CURVE_T : SETAE_CURVE_DELTA;
        xname = setae_curve_axis_name(out->axis);
        memcpy(out->x_unit, cols.x_unit, sizeof out->x_unit);
        memcpy(out->Q_unit, cols.q_unit, sizeof out->Q_unit);
      }
      continue;
    }
    if (xcol) {
      cols.x = 0, cols.q = 1, cols.sigma = nfields == 3 ? 2 : -1;
    }
    const int with_sigma = cols.sigma >= 0;
    if (nf != nfields) {
      if (xcol)
        snprintf(err, errlen, "%s:%d: expected %d comma-separated fields (%.100s,%.100s%s)", path,
                 lineno, nfields, xname, ycol, nfields == 3 ? ",sigma" : "");
      else
        snprintf(err, errlen, "%s:%d: expected %d comma-separated fields, as in the header, got %d",
                 path, lineno, nfields, nf);
      st = SETAE_ERR_PARSE;
      break;
    }
    double xv, qv, sv = 1;
    const size_t n = out->n;
    if (setae_parse_number(fl[cols.x], &xv) != SETAE_NUMBER_OK) {
      snprintf(err, errlen, "%s:%d: column %.100s: expected a finite number", path, lineno,
               xname);
      st = SETAE_ERR_PARSE;
      break;
    }
    if (!xcol && out->axis == SETAE_CURVE_T && (!(xv >= 0) || (n > 0 && !(xv >= out->x[n - 1])))) {
      snprintf(err, errlen,
               "%s:%d: column t: expected a number >= 0, not below the previous t (an equal t "
               "with another Q is a jump)",
               path, lineno);
      st = SETAE_ERR_PARSE;
      break;
    }
    if (setae_parse_number(fl[cols.q], &qv) != SETAE_NUMBER_OK) {
      snprintf(err, errlen, "%s:%d: column %.100s: expected a finite number", path, lineno,
               xcol ? ycol : "Q");
      st = SETAE_ERR_PARSE;
      break;
    }
    if (with_sigma &&
        (setae_parse_number(fl[cols.sigma], &sv) != SETAE_NUMBER_OK || !(sv > 0) || !isfinite(sv))) {
      snprintf(err, errlen, "%s:%d: column sigma: expected a finite number > 0", path, lineno);
      st = SETAE_ERR_PARSE;
      break;
    }
    /* an exact duplicate of the point before (an event row written at a grid time): one point */
    if (!xcol && n > 0 && xv == out->x[n - 1] && qv == out->Q[n - 1] &&
        (!with_sigma || sv == out->sigma[n - 1]))
      continue;
    if (!xcol && out->axis == SETAE_CURVE_DELTA && n > 0 && xv == out->x[n - 1]) {
      snprintf(err, errlen,
               "%s:%d: column delta: the same delta as the line before (a held displacement "
               "has no place on a Q(delta) curve: fit Q(t) instead)",
               path, lineno);
      st = SETAE_ERR_PARSE;
      break;
    }
    if (!grow(out, &cap, with_sigma)) {
      snprintf(err, errlen, "%s:%d: out of memory", path, lineno);
      st = SETAE_ERR_NOMEM;
      break;
    }
    out->x[n] = xv;
    out->Q[n] = qv;
    if (with_sigma) out->sigma[n] = sv;
    out->n = n + 1;
  }
  free(fl);
  if (st == SETAE_OK && !header) {
    if (xcol)
      snprintf(err, errlen, "%s:%d: no '%.100s,%.100s' header", path, lineno, xcol, ycol);
    else
      snprintf(err, errlen, "%s:%d: no 't,Q' or 'delta,Q' header", path, lineno);
    st = SETAE_ERR_PARSE;
  }
  if (st == SETAE_OK && out->n == 0) {
    snprintf(err, errlen, "%s:%d: no data rows after the header", path, lineno);
    st = SETAE_ERR_PARSE;
  }
  fclose(f);
  if (st != SETAE_OK) setae_curve_free(out);
  return st;
}

int setae_fit_curve_read(const char *file, setae_curve *out, char *err, size_t errlen) {
  return read_data(file, NULL, NULL, out, err, errlen);
}

int setae_fit_summary_read(const char *file, const char *xkey, const char *ykey,
                           setae_curve *out, char *err, size_t errlen) {
  if (!xkey || !ykey) return SETAE_ERR_INVALID;
  return read_data(file, xkey, ykey, out, err, errlen);
}
