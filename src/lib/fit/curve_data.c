/* curve_data.c: reading a measured force curve Q(t) ("t,Q" CSV) for setae_fit_scene. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "setae/error.h"
#include "setae/fit.h"
#include "setae/io.h"
#include "util/fault.h"

#define CURVE_LINE_MAX 512

/* the field [b, e) without blanks, copied into out (NUL-terminated); 0 if too long */
static int field(const char *b, const char *e, char *out, size_t outlen) {
  while (b < e && (*b == ' ' || *b == '\t')) b++;
  while (e > b && (e[-1] == ' ' || e[-1] == '\t')) e--;
  if ((size_t)(e - b) >= outlen) return 0;
  memcpy(out, b, (size_t)(e - b));
  out[e - b] = 0;
  return 1;
}

int setae_fit_curve_load(const char *path, size_t *n, double **t, double **Q, char *err,
                         size_t errlen) {
  if (!err) errlen = 0;
  if (!path || !n || !t || !Q) return SETAE_ERR_INVALID;
  *n = 0;
  *t = *Q = NULL;
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot open for reading", path);
    return SETAE_ERR_IO;
  }
  char line[CURVE_LINE_MAX + 2], a[CURVE_LINE_MAX], b[CURVE_LINE_MAX];
  int lineno = 0, header = 0, st = SETAE_OK;
  size_t cap = 0;
  while (st == SETAE_OK && fgets(line, sizeof line, f)) {
    lineno++;
    size_t len = strlen(line);
    if (len == sizeof line - 1 && line[len - 1] != '\n') {
      snprintf(err, errlen, "%s:%d: line longer than %d bytes", path, lineno, CURVE_LINE_MAX);
      st = SETAE_ERR_PARSE;
      break;
    }
    while (len && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = 0;
    char *s = line;
    if (lineno == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3;
    while (*s == ' ' || *s == '\t') s++;
    if (!*s || *s == '#') continue;
    char *comma = strchr(s, ',');
    if (!comma || strchr(comma + 1, ',') || !field(s, comma, a, sizeof a) ||
        !field(comma + 1, s + strlen(s), b, sizeof b)) {
      snprintf(err, errlen, "%s:%d: expected two comma-separated fields (t,Q)", path, lineno);
      st = SETAE_ERR_PARSE;
      break;
    }
    if (!header) {
      if (strcmp(a, "t") || strcmp(b, "Q")) {
        snprintf(err, errlen, "%s:%d: expected the header 't,Q'", path, lineno);
        st = SETAE_ERR_PARSE;
      }
      header = 1;
      continue;
    }
    double tv, qv;
    if (setae_parse_number(a, &tv) != SETAE_NUMBER_OK || !(tv >= 0) ||
        (*n > 0 && !(tv > (*t)[*n - 1]))) {
      snprintf(err, errlen, "%s:%d: column t: expected a number >= 0 above the previous t",
               path, lineno);
      st = SETAE_ERR_PARSE;
      break;
    }
    if (setae_parse_number(b, &qv) != SETAE_NUMBER_OK) {
      snprintf(err, errlen, "%s:%d: column Q: expected a finite number", path, lineno);
      st = SETAE_ERR_PARSE;
      break;
    }
    if (*n == cap) {
      size_t nc = cap ? 2 * cap : 256;
      double *nt = setae_realloc(*t, nc * sizeof *nt);
      if (nt) *t = nt;
      double *nq = nt ? setae_realloc(*Q, nc * sizeof *nq) : NULL;
      if (nq) *Q = nq;
      if (!nt || !nq) {
        snprintf(err, errlen, "%s:%d: out of memory", path, lineno);
        st = SETAE_ERR_NOMEM;
        break;
      }
      cap = nc;
    }
    (*t)[*n] = tv;
    (*Q)[*n] = qv;
    (*n)++;
  }
  if (st == SETAE_OK && ferror(f)) {
    snprintf(err, errlen, "%s: read error", path);
    st = SETAE_ERR_IO;
  }
  if (st == SETAE_OK && !header) {
    snprintf(err, errlen, "%s:%d: no 't,Q' header", path, lineno);
    st = SETAE_ERR_PARSE;
  }
  fclose(f);
  if (st != SETAE_OK) {
    free(*t);
    free(*Q);
    *t = *Q = NULL;
    *n = 0;
  }
  return st;
}
