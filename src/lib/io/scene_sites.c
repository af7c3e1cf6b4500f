/* scene_sites.c: [foundation] sites = FILE.csv (issue 20): explicit pillars, read through the one
 * line reader (util/lines.h) and the one number grammar (setae_parse_number).
 *
 * The file: a header naming the columns (any order, by name), then one row per pillar. Columns:
 *   x, y    the site [length] (required), |x|, |y| <= SETAE_LATTICE_CENTRE_MAX spacings;
 *   c0      the pillar's own compliance per unit E_inf* [1/length] (setae_compliance_c0's), > 0;
 *   P_c | dl_max | p_c   the pillar's strength, at most one of them, by law: P_c [force] or p_c
 *           [pressure] (P_c = p_c A_e) for laws pc and schapery, dl_max [length] for slp; > 0.
 * Blank lines and lines starting with '#' are skipped; a UTF-8 byte-order mark is allowed. Every
 * error names the scene's line, then FILE:LINE:COLUMN of the site file. The path is relative to
 * the scene file's directory (absolute paths as they are). */
#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/scene_reader.h"
#include "setae/error.h"
#include "setae/lattice.h"
#include "util/fault.h"
#include "util/grow.h"
#include "util/lines.h"

#define SITES_LINE_MAX 4096
#define SITES_COLS 6

enum { COL_X, COL_Y, COL_C0, COL_P_C, COL_DL_MAX, COL_PC_PRESSURE };
static const char *const col_names[SITES_COLS] = {"x", "y", "c0", "P_c", "dl_max", "p_c"};

void sr_sites_free(scene_values *v) {
  free(v->sites_x);
  free(v->sites_y);
  free(v->sites_c0);
  free(v->sites_str);
  free(v->sites_line);
  v->sites_x = v->sites_y = v->sites_c0 = v->sites_str = NULL;
  v->sites_line = NULL;
  v->sites_n = 0;
}

typedef struct {
  load_state *st;
  int line;        /* the scene's line of the key */
  const char *name; /* the site file as written in the scene */
} sites_ctx;

/* A failure at the scene's key: "[foundation] sites: FILE:LINE:COL: what" (fline 0: FILE: ...). */
static void sfail(sites_ctx *c, int status, int fline, size_t col, const char *fmt, ...)
    SETAE_PRINTF(5, 6);
static void sfail(sites_ctx *c, int status, int fline, size_t col, const char *fmt, ...) {
  char what[700], where[64];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  if (fline <= 0)
    where[0] = '\0';
  else if (col == 0)
    snprintf(where, sizeof where, ":%d", fline);
  else
    snprintf(where, sizeof where, ":%d:%zu", fline, col);
  sr_fail(c->st, status, c->line, "[foundation] sites: %.300s%s: %s", c->name, where, what);
}

/* The path of the site file: name itself when absolute or when the scene's path has no
 * directory, else the scene's directory joined with name. NULL when out of memory. */
static char *resolve(const char *scene_path, const char *name) {
  const char *slash = scene_path ? strrchr(scene_path, '/') : NULL;
  size_t dl = name[0] == '/' || !slash ? 0 : (size_t)(slash - scene_path) + 1;
  size_t nl = strlen(name);
  char *p = setae_malloc(dl + nl + 1);
  if (!p) return NULL;
  memcpy(p, scene_path, dl);
  memcpy(p + dl, name, nl + 1);
  return p;
}

int sr_read_sites(load_state *st, scene_values *v) {
  const char *name = sr_scalar_text(st, K_SITES);
  if (!name) return 0;
  sites_ctx c = {st, st->raw[K_SITES].line, name};
  if (!name[0]) {
    sfail(&c, SETAE_ERR_PARSE, 0, 0, "expected the name of a CSV file of sites");
    return 0;
  }
  char *path = resolve(st->path, name);
  if (!path) {
    sfail(&c, SETAE_ERR_NOMEM, 0, 0, "out of memory");
    return 0;
  }
  FILE *f = fopen(path, "r");
  free(path);
  if (!f) {
    sfail(&c, SETAE_ERR_IO, 0, 0, "cannot open: %s", strerror(errno));
    return 0;
  }
  char *line = setae_malloc(SITES_LINE_MAX + 1);
  char(*fl)[SITES_LINE_MAX + 1] = setae_malloc(SITES_COLS * sizeof *fl);
  size_t cap = 0, n = 0, ccol[SITES_COLS];
  int colof[SITES_COLS]; /* the file column (0-based) of each known column, -1 absent */
  int ncols = 0, header = 0, ok = 1, lineno = 0;
  double spacing = v->fib.spacing, lim = SETAE_LATTICE_CENTRE_MAX * spacing;
  double *X = NULL, *Y = NULL, *C0 = NULL, *S = NULL;
  int *LN = NULL;
  int strcol = -1;
  for (int q = 0; q < SITES_COLS; q++) colof[q] = -1;
  if (!line || !fl) {
    sfail(&c, SETAE_ERR_NOMEM, 0, 0, "out of memory");
    ok = 0;
  }
  setae_lines rd;
  setae_lines_file(&rd, f);
  while (ok) {
    setae_lines_status rs = setae_lines_next(&rd, line, SITES_LINE_MAX, NULL);
    lineno = rd.lineno;
    if (rs == SETAE_LINES_END) break;
    if (rs != SETAE_LINES_OK) {
      char msg[400];
      setae_lines_message(&rd, rs, line, SITES_LINE_MAX, msg, sizeof msg);
      if (rs == SETAE_LINES_IO)
        sfail(&c, SETAE_ERR_IO, 0, 0, "%s", msg);
      else
        sfail(&c, SETAE_ERR_PARSE, lineno, 0, "%s", msg);
      ok = 0;
      break;
    }
    char *s = line;
    if (lineno == 1 && !strncmp(s, "\xEF\xBB\xBF", 3)) s += 3;
    const char *t = s;
    while (*t == ' ' || *t == '\t') t++;
    if (!*t || *t == '#') continue;
    /* split at commas, remembering each field's 1-based column */
    int nf = 0;
    size_t fcol[SITES_COLS + 1];
    const char *b = s;
    for (;;) {
      const char *cm = strchr(b, ',');
      const char *e = cm ? cm : b + strlen(b);
      if (nf == SITES_COLS || !setae_lines_field(b, e, fl[nf], SITES_LINE_MAX + 1)) {
        nf = -1;
        break;
      }
      const char *fb = b;
      while (fb < e && (*fb == ' ' || *fb == '\t')) fb++;
      fcol[nf] = (size_t)(fb - line) + 1;
      nf++;
      if (!cm) break;
      b = cm + 1;
    }
    if (!header) {
      if (nf < 0) {
        sfail(&c, SETAE_ERR_PARSE, lineno, 0,
              "expected a header of at most %d columns (x, y, c0 and one of P_c, dl_max, p_c)",
              SITES_COLS);
        ok = 0;
        break;
      }
      for (int q = 0; q < nf && ok; q++) {
        int id = -1;
        for (int u = 0; u < SITES_COLS; u++)
          if (!strcmp(fl[q], col_names[u])) id = u;
        if (id < 0) {
          sfail(&c, SETAE_ERR_PARSE, lineno, fcol[q],
                "expected a column name x, y, c0, P_c, dl_max or p_c, got '%.200s'", fl[q]);
          ok = 0;
        } else if (colof[id] >= 0) {
          sfail(&c, SETAE_ERR_PARSE, lineno, fcol[q], "column %s given twice", col_names[id]);
          ok = 0;
        } else if (id >= COL_P_C && strcol >= 0) {
          sfail(&c, SETAE_ERR_PARSE, lineno, fcol[q],
                "column %s: one strength column only (%s is given)", col_names[id],
                col_names[strcol]);
          ok = 0;
        } else {
          colof[id] = q;
          ccol[id] = fcol[q];
          if (id >= COL_P_C) strcol = id;
        }
      }
      if (!ok) break;
      for (int u = COL_X; u <= COL_Y && ok; u++)
        if (colof[u] < 0) {
          sfail(&c, SETAE_ERR_PARSE, lineno, 0, "missing column %s in the header",
                col_names[u]);
          ok = 0;
        }
      if (!ok) break;
      (void)ccol;
      ncols = nf;
      header = lineno;
      continue;
    }
    if (nf != ncols) {
      sfail(&c, SETAE_ERR_PARSE, lineno, 0, "expected %d comma-separated fields, as the header",
            ncols);
      ok = 0;
      break;
    }
    if (n >= SETAE_LATTICE_N_MAX) {
      sfail(&c, SETAE_ERR_INVALID, lineno, 0, "more than %d sites", SETAE_LATTICE_N_MAX);
      ok = 0;
      break;
    }
    double val[SITES_COLS];
    for (int u = 0; u < SITES_COLS && ok; u++) {
      if (colof[u] < 0) continue;
      const char *txt = fl[colof[u]];
      size_t col = fcol[colof[u]];
      num_status ns = sr_parse_number(txt, &val[u]);
      if (ns != NUM_OK) {
        sfail(&c, SETAE_ERR_PARSE, lineno, col, "column %s: expected a finite number, got '%.200s'",
              col_names[u], txt);
        ok = 0;
      } else if (u <= COL_Y && !(fabs(val[u]) <= lim)) {
        sfail(&c, SETAE_ERR_INVALID, lineno, col,
              "column %s: expected |%s| <= %.0e spacings = %.6g, got '%.200s'", col_names[u],
              col_names[u], SETAE_LATTICE_CENTRE_MAX, lim, txt);
        ok = 0;
      } else if (u > COL_Y && !sr_in_scale(val[u])) {
        sfail(&c, SETAE_ERR_INVALID, lineno, col,
              "column %s: expected a number > 0 in [" SR_MIN ", " SR_MAX "], got '%.200s'",
              col_names[u], txt);
        ok = 0;
      }
    }
    if (!ok) break;
    size_t c1 = cap, c2 = cap, c3 = cap, c4 = cap, c5 = cap;
    double *nx = setae_grow(X, &c1, n, sizeof *X);
    if (nx) X = nx;
    double *ny = nx ? setae_grow(Y, &c2, n, sizeof *Y) : NULL;
    if (ny) Y = ny;
    double *nc = ny && colof[COL_C0] >= 0 ? setae_grow(C0, &c3, n, sizeof *C0) : NULL;
    if (nc) C0 = nc;
    double *nsv = ny && strcol >= 0 ? setae_grow(S, &c4, n, sizeof *S) : NULL;
    if (nsv) S = nsv;
    int *nl = ny ? setae_grow(LN, &c5, n, sizeof *LN) : NULL;
    if (nl) LN = nl;
    if (!nx || !ny || !nl || (colof[COL_C0] >= 0 && !nc) || (strcol >= 0 && !nsv)) {
      sfail(&c, SETAE_ERR_NOMEM, lineno, 0, "out of memory");
      ok = 0;
      break;
    }
    cap = c1;
    X[n] = val[COL_X];
    Y[n] = val[COL_Y];
    if (C0) C0[n] = val[COL_C0];
    if (S) S[n] = val[strcol];
    LN[n] = lineno;
    n++;
  }
  fclose(f);
  free(line);
  free(fl);
  if (ok && !header) {
    sfail(&c, SETAE_ERR_PARSE, 0, 0, "empty: expected a header naming the columns x, y");
    ok = 0;
  }
  if (ok && n == 0) {
    sfail(&c, SETAE_ERR_PARSE, header, 0, "no sites after the header");
    ok = 0;
  }
  if (ok) {
    size_t a = 0, b = 0;
    double dmin = 2 * v->fib.b;
    int rc = setae_lattice_sites_close(n, X, Y, dmin, &a, &b);
    if (rc < 0) {
      sfail(&c, rc, 0, 0, "%s", setae_strerror(rc));
      ok = 0;
    } else if (rc == 1) {
      if (X[a] == X[b] && Y[a] == Y[b])
        sfail(&c, SETAE_ERR_INVALID, LN[a], 0, "site (%.15g, %.15g) is the same as on line %d",
              X[a], Y[a], LN[b]);
      else
        sfail(&c, SETAE_ERR_INVALID, LN[a], 0,
              "site (%.15g, %.15g) is %.6g from the site on line %d: expected at least 2b = "
              "%.15g (pillars of radius b must not overlap)",
              X[a], Y[a], hypot(X[a] - X[b], Y[a] - Y[b]), LN[b], dmin);
      ok = 0;
    }
  }
  if (!ok) {
    free(X);
    free(Y);
    free(C0);
    free(S);
    free(LN);
    return 0;
  }
  v->sites_n = n;
  v->sites_x = X;
  v->sites_y = Y;
  v->sites_c0 = C0;
  v->sites_str = S;
  v->sites_line = LN;
  v->sites_str_kind = strcol < 0 ? 0 : strcol - COL_P_C + 1; /* 1 P_c, 2 dl_max, 3 p_c */
  return 1;
}
