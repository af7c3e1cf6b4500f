/* io_scene.c: setae_scene_load, the INI scene-file reader (libinih), with FILE:LINE errors. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ini.h>

#include "setae/error.h"
#include "setae/io.h"
#include "setae/material.h"
#include "setae/protocol.h"
#include "setae/scene.h"

#if defined(__GNUC__)
#define SETAE_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define SETAE_PRINTF(f, a)
#endif

/* ---- sections and keys -------------------------------------------------------------------- */

enum {
  SEC_MATERIAL,
  SEC_FOUNDATION,
  SEC_PUNCH,
  SEC_PROTOCOL,
  SEC_ADHESION,
  SEC_OUTPUT,
  SEC_SOLVER,
  SEC_COUNT
};

static const struct {
  const char *name;
  int required;
} section_desc[SEC_COUNT] = {
    [SEC_MATERIAL] = {"material", 1}, [SEC_FOUNDATION] = {"foundation", 1},
    [SEC_PUNCH] = {"punch", 1},       [SEC_PROTOCOL] = {"protocol", 1},
    [SEC_ADHESION] = {"adhesion", 1}, [SEC_OUTPUT] = {"output", 1},
    [SEC_SOLVER] = {"solver", 0},
};

enum {
  K_MODEL,
  K_RHO,
  K_TAU,
  K_G,
  K_FTYPE,
  K_K_INF,
  K_E_INF,
  K_NU,
  K_B,
  K_L,
  K_SPACING,
  K_LATTICE,
  K_LAMBDA_S,
  K_C0BAR,
  K_SHAPE,
  K_R,
  K_PTYPE,
  K_CONTROL,
  K_DELTA_MAX,
  K_Q_MAX,
  K_T_HOLD,
  K_V,
  K_POINTS,
  K_LAW,
  K_DL_MAX,
  K_P_C,
  K_GC,
  K_B_ADH,
  K_CHI,
  K_N,
  K_T_STOP,
  K_RTOL,
  K_COUNT
};

/* list: the key may continue on indented lines (its value is a comma-separated list). */
static const struct {
  int section;
  const char *name;
  int list;
} key_desc[K_COUNT] = {
    [K_MODEL] = {SEC_MATERIAL, "model", 0},        [K_RHO] = {SEC_MATERIAL, "rho", 0},
    [K_TAU] = {SEC_MATERIAL, "tau", 1},            [K_G] = {SEC_MATERIAL, "g", 1},
    [K_FTYPE] = {SEC_FOUNDATION, "type", 0},       [K_K_INF] = {SEC_FOUNDATION, "k_inf", 0},
    [K_E_INF] = {SEC_FOUNDATION, "E_inf", 0},      [K_NU] = {SEC_FOUNDATION, "nu", 0},
    [K_B] = {SEC_FOUNDATION, "b", 0},              [K_L] = {SEC_FOUNDATION, "l", 0},
    [K_SPACING] = {SEC_FOUNDATION, "spacing", 0},  [K_LATTICE] = {SEC_FOUNDATION, "lattice", 0},
    [K_LAMBDA_S] = {SEC_FOUNDATION, "lambda_s", 0}, [K_C0BAR] = {SEC_FOUNDATION, "c0bar", 0},
    [K_SHAPE] = {SEC_PUNCH, "shape", 0},           [K_R] = {SEC_PUNCH, "R", 0},
    [K_PTYPE] = {SEC_PROTOCOL, "type", 0},         [K_CONTROL] = {SEC_PROTOCOL, "control", 0},
    [K_DELTA_MAX] = {SEC_PROTOCOL, "delta_max", 0}, [K_Q_MAX] = {SEC_PROTOCOL, "Q_max", 0},
    [K_T_HOLD] = {SEC_PROTOCOL, "t_hold", 0},
    [K_V] = {SEC_PROTOCOL, "V", 0},                [K_POINTS] = {SEC_PROTOCOL, "points", 1},
    [K_LAW] = {SEC_ADHESION, "law", 0},            [K_DL_MAX] = {SEC_ADHESION, "dl_max", 0},
    [K_P_C] = {SEC_ADHESION, "p_c", 0},            [K_GC] = {SEC_ADHESION, "Gc", 0},
    [K_B_ADH] = {SEC_ADHESION, "b", 0},            [K_CHI] = {SEC_ADHESION, "chi", 0},
    [K_N] = {SEC_OUTPUT, "n", 0},                  [K_T_STOP] = {SEC_OUTPUT, "t_stop", 0},
    [K_RTOL] = {SEC_SOLVER, "rtol", 0},
};

/* ---- loader state ------------------------------------------------------------------------- */

/* One physical line's share of a value: the key line itself or one continuation line. */
typedef struct {
  char *text;
  int line;
} segment;

/* Raw text of one key as collected by the handler; line == 0 means the key is absent. */
typedef struct {
  int line;
  size_t nseg, cap;
  segment *seg;
} raw_value;

typedef enum { LINE_BLANK, LINE_COMMENT, LINE_CONT, LINE_SECTION, LINE_KEY } line_kind;

typedef struct {
  FILE *f;
  const char *path;
  char *err;
  size_t errlen;
  int status;              /* first failure; SETAE_OK until then */
  int lineno;              /* physical line last handed to inih */
  line_kind kind;          /* how inih will treat that line */
  int section;             /* current section id, -1 before the first header */
  int key_open;            /* a key line was seen since the last header (inih's prev_name) */
  int last_key;            /* id of the key the continuation lines belong to, -1 if none */
  int section_line[SEC_COUNT]; /* line of each section header, 0 if absent */
  raw_value raw[K_COUNT];
} load_state;

/* Growable array of doubles. */
typedef struct {
  double *v;
  size_t n, cap;
} dvec;

/* Everything the file says, validated, before any setae object is built. */
typedef struct {
  int prony;
  double rho, tau;
  dvec g, taus;
  double k_inf, R;
  int fibrillar;               /* type = fibrillar */
  int from_c0bar;              /* fibrillar given by E_inf and c0bar instead of the geometry */
  setae_fibril_array fib;      /* E_inf and the pillar geometry (lambda_s NaN: 2b) */
  double c0bar;
  int table;
  int force;                   /* control = force: v_max is Q_max, the points hold t:Q */
  double v_max, t_hold, V;     /* delta_max or Q_max */
  dvec pt, pd;
  setae_adhesion_law law;
  double dl_max;
  int gc_form;                 /* law = schapery given by Gc, b and chi instead of p_c */
  double p_c, Gc, b_adh, chi;
  size_t n;
  double t_stop;
  int has_rtol;
  double rtol;
} scene_values;

/* Records the first failure: status and the message "FILE:LINE: ..." (line < 0: "FILE: ...").
 * Later failures are ignored so the message always describes the first problem found. */
static void fail(load_state *st, int status, int line, const char *fmt, ...) SETAE_PRINTF(4, 5);
static void fail(load_state *st, int status, int line, const char *fmt, ...) {
  if (st->status != SETAE_OK) return;
  st->status = status;
  if (!st->err || st->errlen == 0) return;
  int n = line >= 0 ? snprintf(st->err, st->errlen, "%s:%d: ", st->path, line)
                    : snprintf(st->err, st->errlen, "%s: ", st->path);
  if (n >= 0 && (size_t)n < st->errlen) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->err + n, st->errlen - (size_t)n, fmt, ap);
    va_end(ap);
  }
}

/* Returns p advanced over ASCII whitespace. */
static const char *skip_space(const char *p) {
  while (*p && isspace((unsigned char)*p)) p++;
  return p;
}

/* Copies [b, e) trimmed of whitespace into buf (truncated to buflen - 1 characters). */
static void copy_trimmed(char *buf, size_t buflen, const char *b, const char *e) {
  while (b < e && isspace((unsigned char)*b)) b++;
  while (e > b && isspace((unsigned char)e[-1])) e--;
  size_t len = (size_t)(e - b);
  if (len >= buflen) len = buflen - 1;
  memcpy(buf, b, len);
  buf[len] = '\0';
}

/* ---- reader: fgets with line counting, over-long line detection and line classification ---- */

/* Classifies the line the way inih r55 will treat it (comment, continuation, section header or
 * key = value), records section headers and reports lines inih would reject, with their text. */
static void classify(load_state *st, const char *line) {
  const char *s = line;
  if (st->lineno == 1 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
      (unsigned char)s[2] == 0xBF)
    s += 3;
  const char *first = s;
  s = skip_space(s);
  char text[256];
  copy_trimmed(text, sizeof text, s, s + strlen(s));
  if (*s == '\0') {
    st->kind = LINE_BLANK;
  } else if (*s == ';' || *s == '#') {
    st->kind = LINE_COMMENT;
  } else if (st->key_open && s > first) {
    st->kind = LINE_CONT;
  } else if (*s == '[') {
    st->kind = LINE_SECTION;
    const char *p = s + 1;
    int was_space = 0;
    while (*p && *p != ']' && !(was_space && *p == ';')) {
      was_space = isspace((unsigned char)*p) != 0;
      p++;
    }
    if (*p != ']') {
      fail(st, SETAE_ERR_PARSE, st->lineno, "expected ']' closing the section header, got '%s'",
           text);
      return;
    }
    const char *rest = skip_space(p + 1);
    if (*rest && *rest != ';' && *rest != '#') {
      fail(st, SETAE_ERR_PARSE, st->lineno,
           "expected nothing but a comment after ']', got '%s'", text);
      return;
    }
    size_t len = (size_t)(p - (s + 1));
    int id = -1;
    for (int i = 0; i < SEC_COUNT; i++)
      if (strlen(section_desc[i].name) == len && strncmp(section_desc[i].name, s + 1, len) == 0)
        id = i;
    int shown = len > 64 ? 64 : (int)len;
    if (id < 0) {
      fail(st, SETAE_ERR_PARSE, st->lineno,
           "[%.*s]: unknown section, expected material, foundation, punch, protocol, adhesion, "
           "output or solver",
           shown, s + 1);
      return;
    }
    if (st->section_line[id]) {
      fail(st, SETAE_ERR_PARSE, st->lineno, "[%s]: duplicate section (first on line %d)",
           section_desc[id].name, st->section_line[id]);
      return;
    }
    st->section = id;
    st->section_line[id] = st->lineno;
    st->key_open = 0;
    st->last_key = -1;
  } else {
    st->kind = LINE_KEY;
    const char *p = s;
    int was_space = 0;
    while (*p && *p != '=' && *p != ':' && !(was_space && *p == ';')) {
      was_space = isspace((unsigned char)*p) != 0;
      p++;
    }
    if (*p != '=' && *p != ':') {
      fail(st, SETAE_ERR_PARSE, st->lineno,
           "expected 'key = value', '[section]' or a comment, got '%s'", text);
      return;
    }
    st->key_open = 1;
  }
}

/* ini_reader: fgets that counts lines, rejects lines longer than the buffer inih gives it
 * (instead of letting inih split them silently) and stops the parse after the first failure. */
static char *reader(char *buf, int num, void *stream) {
  load_state *st = stream;
  if (st->status != SETAE_OK) return NULL;
  errno = 0;
  if (!fgets(buf, num, st->f)) {
    if (ferror(st->f))
      fail(st, SETAE_ERR_IO, -1, "cannot read: %s", strerror(errno ? errno : EIO));
    return NULL;
  }
  st->lineno++;
  size_t len = strlen(buf);
  if (num > 1 && len + 1 == (size_t)num && buf[len - 1] != '\n') {
    int c = getc(st->f);
    if (c != '\n' && c != EOF) {
      char head[48];
      copy_trimmed(head, sizeof head, buf, buf + len);
      fail(st, SETAE_ERR_PARSE, st->lineno,
           "line too long: expected at most %d characters, got '%s...'", num - 1, head);
      return NULL;
    }
  }
  classify(st, buf);
  return st->status == SETAE_OK ? buf : NULL;
}

/* ---- handler: collects raw values with their lines ---------------------------------------- */

/* Appends one segment (a copy of value with inline '#'/';' comments removed) to raw value rv. */
static int append_segment(load_state *st, raw_value *rv, const char *value, int line) {
  if (rv->nseg == rv->cap) {
    size_t cap = rv->cap ? 2 * rv->cap : 2;
    segment *seg = realloc(rv->seg, cap * sizeof *seg);
    if (!seg) {
      fail(st, SETAE_ERR_NOMEM, line, "out of memory");
      return 0;
    }
    rv->seg = seg;
    rv->cap = cap;
  }
  const char *end = value;
  int was_space = 1;
  while (*end && !(was_space && (*end == ';' || *end == '#'))) {
    was_space = isspace((unsigned char)*end) != 0;
    end++;
  }
  size_t len = (size_t)(end - value);
  char *text = malloc(len + 1);
  if (!text) {
    fail(st, SETAE_ERR_NOMEM, line, "out of memory");
    return 0;
  }
  copy_trimmed(text, len + 1, value, end);
  rv->seg[rv->nseg].text = text;
  rv->seg[rv->nseg].line = line;
  rv->nseg++;
  return 1;
}

/* Writes "a, b or c", the keys of section sec, into buf. */
static void key_list(int sec, char *buf, size_t buflen) {
  int total = 0, done = 0;
  for (int k = 0; k < K_COUNT; k++) total += key_desc[k].section == sec;
  buf[0] = '\0';
  for (int k = 0; k < K_COUNT; k++) {
    if (key_desc[k].section != sec) continue;
    size_t used = strlen(buf);
    const char *sep = done == 0 ? "" : done == total - 1 ? " or " : ", ";
    snprintf(buf + used, buflen - used, "%s%s", sep, key_desc[k].name);
    done++;
  }
}

/* ini_handler: files name = value under the current section; continuation lines are appended
 * to the key they continue. Returns 0 (and records the failure) on an unknown, duplicated or
 * misplaced key. */
static int handler(void *user, const char *section, const char *name, const char *value) {
  load_state *st = user;
  (void)section; /* the reader tracks the section itself, with its line */
  if (st->status != SETAE_OK) return 0;
  int line = st->lineno;
  if (st->section < 0) {
    fail(st, SETAE_ERR_PARSE, line,
         "%s: expected a [section] header before the first key, got '%s'", name, value);
    return 0;
  }
  const char *sec = section_desc[st->section].name;
  if (st->kind == LINE_CONT) {
    int k = st->last_key;
    if (k < 0 || strcmp(key_desc[k].name, name) != 0) {
      fail(st, SETAE_ERR_PARSE, line, "[%s] %s: unexpected continuation line, got '%s'", sec, name,
           value);
      return 0;
    }
    if (!key_desc[k].list) {
      fail(st, SETAE_ERR_PARSE, line,
           "[%s] %s: expected a single line (only lists continue on indented lines), got '%s'",
           sec, name, value);
      return 0;
    }
    return append_segment(st, &st->raw[k], value, line);
  }
  int k = -1;
  for (int i = 0; i < K_COUNT; i++)
    if (key_desc[i].section == st->section && strcmp(key_desc[i].name, name) == 0) k = i;
  if (k < 0) {
    char keys[128];
    key_list(st->section, keys, sizeof keys);
    fail(st, SETAE_ERR_PARSE, line, "[%s] %s: unknown key, expected %s", sec, name, keys);
    return 0;
  }
  if (st->raw[k].line) {
    fail(st, SETAE_ERR_PARSE, line, "[%s] %s: duplicate key (first set on line %d), got '%s'",
         sec, name, st->raw[k].line, value);
    return 0;
  }
  st->raw[k].line = line;
  st->last_key = k;
  return append_segment(st, &st->raw[k], value, line);
}

/* ---- numbers ------------------------------------------------------------------------------ */

/* the one number grammar: setae_parse_number (number.c) */
typedef setae_number_status num_status;
#define NUM_OK SETAE_NUMBER_OK
#define NUM_MALFORMED SETAE_NUMBER_MALFORMED
#define NUM_NONFINITE SETAE_NUMBER_NONFINITE
static num_status parse_number(const char *s, double *out) { return setae_parse_number(s, out); }

typedef enum {
  RANGE_ANY,
  RANGE_POSITIVE,
  RANGE_NONNEGATIVE,
  RANGE_UNIT_OPEN,
  RANGE_POISSON,
  RANGE_RTOL
} range;

/* Text that follows "a number" in messages about a value restricted to r. */
static const char *range_text(range r) {
  switch (r) {
  case RANGE_POSITIVE: return " > 0";
  case RANGE_NONNEGATIVE: return " >= 0";
  case RANGE_UNIT_OPEN: return " in (0,1)";
  case RANGE_POISSON: return " in [0, 0.5]";
  case RANGE_RTOL: return " in [1e-14, 1e-2]";
  case RANGE_ANY: break;
  }
  return "";
}

/* 1 if v lies in r. */
static int in_range(double v, range r) {
  switch (r) {
  case RANGE_POSITIVE: return v > 0;
  case RANGE_NONNEGATIVE: return v >= 0;
  case RANGE_UNIT_OPEN: return v > 0 && v < 1;
  case RANGE_POISSON: return v >= 0 && v <= 0.5;
  case RANGE_RTOL: return v >= 1e-14 && v <= 1e-2;
  case RANGE_ANY: break;
  }
  return 1;
}

/* Parses text (of key k, on line) as a finite number in r. Returns 1, or 0 after recording
 * SETAE_ERR_PARSE (not a finite number) or SETAE_ERR_INVALID (out of range). */
static int number_in(load_state *st, int k, const char *text, int line, range r, double *out) {
  const char *sec = section_desc[key_desc[k].section].name;
  const char *what = range_text(r);
  double v = 0;
  switch (parse_number(text, &v)) {
  case NUM_MALFORMED:
    fail(st, SETAE_ERR_PARSE, line, "[%s] %s: expected a number%s, got '%s'", sec,
         key_desc[k].name, what, text);
    return 0;
  case NUM_NONFINITE:
    fail(st, SETAE_ERR_PARSE, line, "[%s] %s: expected a finite number%s, got '%s'", sec,
         key_desc[k].name, what, text);
    return 0;
  case NUM_OK: break;
  }
  if (!in_range(v, r)) {
    fail(st, SETAE_ERR_INVALID, line,
         "[%s] %s: expected a number%s, got '%s'", sec, key_desc[k].name, what, text);
    return 0;
  }
  *out = v;
  return 1;
}

/* ---- raw value access --------------------------------------------------------------------- */

/* The single-line text of key k (present); 0 and a failure if it continues on further lines. */
static const char *scalar_text(load_state *st, int k) {
  const raw_value *rv = &st->raw[k];
  if (rv->nseg > 1) {
    fail(st, SETAE_ERR_PARSE, rv->seg[1].line,
         "[%s] %s: expected a single value on one line, got continuation '%s'",
         section_desc[key_desc[k].section].name, key_desc[k].name, rv->seg[1].text);
    return NULL;
  }
  return rv->seg[0].text;
}

/* Key k as a number in r; the key must be present. */
static int scalar_number(load_state *st, int k, range r, double *out) {
  const char *text = scalar_text(st, k);
  return text && number_in(st, k, text, st->raw[k].line, r, out);
}

/* Fails with "missing required key" (at the section header) if key k is absent; `when` names
 * the variant that needs it ("" if always required). Returns 1 if present. */
static int require(load_state *st, int k, const char *when) {
  if (st->raw[k].line) return 1;
  int sec = key_desc[k].section;
  fail(st, SETAE_ERR_PARSE, st->section_line[sec], "[%s] %s: missing required key%s",
       section_desc[sec].name, key_desc[k].name, when);
  return 0;
}

/* Fails with "key not used by DISC = VALUE" if key k is present. Returns 1 if absent. */
static int forbid(load_state *st, int k, int disc) {
  if (!st->raw[k].line) return 1;
  fail(st, SETAE_ERR_PARSE, st->raw[k].line, "[%s] %s: key not used by %s = %s",
       section_desc[key_desc[k].section].name, key_desc[k].name, key_desc[disc].name,
       st->raw[disc].seg[0].text);
  return 0;
}

/* The key of keys[0..n-1] that is present on the earliest line, or -1 if none is present. */
static int first_present(const load_state *st, const int keys[], size_t n) {
  int best = -1;
  for (size_t i = 0; i < n; i++)
    if (st->raw[keys[i]].line && (best < 0 || st->raw[keys[i]].line < st->raw[best].line))
      best = keys[i];
  return best;
}

/* forbid() for the earliest present key of keys[0..n-1]. Returns 1 if none is present. */
static int forbid_any(load_state *st, const int keys[], size_t n, int disc) {
  int k = first_present(st, keys, n);
  return k < 0 || forbid(st, k, disc);
}

/* Matches the (present) key k against names[0..count-1]; returns the index, or -1 after a
 * SETAE_ERR_PARSE failure that lists `expected`. */
static int choice(load_state *st, int k, const char *const names[], int count,
                  const char *expected) {
  const char *text = scalar_text(st, k);
  if (!text) return -1;
  for (int i = 0; i < count; i++)
    if (strcmp(text, names[i]) == 0) return i;
  fail(st, SETAE_ERR_PARSE, st->raw[k].line, "[%s] %s: expected %s, got '%s'",
       section_desc[key_desc[k].section].name, key_desc[k].name, expected, text);
  return -1;
}

/* Iterator over the comma-separated items of a list value, across its continuation lines. */
typedef struct {
  const raw_value *rv;
  size_t seg;
  const char *p; /* NULL: at the start of segment seg */
} list_iter;

/* Stores the next item (trimmed) in buf with its line and returns 1; returns 0 at the end.
 * A line may end with ',' (or be empty, as in "g =") when the list continues on the next line. */
static int list_next(list_iter *it, char *buf, size_t buflen, int *line) {
  while (it->seg < it->rv->nseg) {
    const segment *sg = &it->rv->seg[it->seg];
    const char *b = it->p ? it->p : sg->text;
    const char *comma = strchr(b, ',');
    const char *e = comma ? comma : b + strlen(b);
    if (comma) {
      it->p = comma + 1;
    } else {
      it->seg++;
      it->p = NULL;
    }
    copy_trimmed(buf, buflen, b, e);
    if (!comma && buf[0] == '\0' && it->seg < it->rv->nseg) continue;
    *line = sg->line;
    return 1;
  }
  return 0;
}

/* Appends x to v; 0 and a failure on allocation failure. */
static int dvec_push(load_state *st, dvec *v, double x) {
  if (v->n == v->cap) {
    size_t cap = v->cap ? 2 * v->cap : 8;
    double *p = realloc(v->v, cap * sizeof *p);
    if (!p) {
      fail(st, SETAE_ERR_NOMEM, 0, "out of memory");
      return 0;
    }
    v->v = p;
    v->cap = cap;
  }
  v->v[v->n++] = x;
  return 1;
}

/* List key k (present) as numbers in r, appended to out. */
static int number_list(load_state *st, int k, range r, dvec *out) {
  list_iter it = {&st->raw[k], 0, NULL};
  char item[256];
  int line = 0;
  while (list_next(&it, item, sizeof item, &line)) {
    double v = 0;
    if (!number_in(st, k, item, line, r, &v) || !dvec_push(st, out, v)) return 0;
  }
  return 1;
}

/* ---- sections ----------------------------------------------------------------------------- */

/* Fails with "missing required section" (line 0) if the header of section sec was not seen. */
static int section_present(load_state *st, int sec) {
  if (st->section_line[sec]) return 1;
  if (section_desc[sec].required)
    fail(st, SETAE_ERR_PARSE, 0, "[%s]: missing required section", section_desc[sec].name);
  return 0;
}

/* [material]: model = standard-solid (rho, tau) | prony (g, tau lists of equal length). */
static int read_material(load_state *st, scene_values *v) {
  static const char *const models[] = {"standard-solid", "prony"};
  if (!section_present(st, SEC_MATERIAL) || !require(st, K_MODEL, "")) return 0;
  int m = choice(st, K_MODEL, models, 2, "'standard-solid' or 'prony'");
  if (m < 0) return 0;
  v->prony = m == 1;
  if (!v->prony) {
    return forbid(st, K_G, K_MODEL) && require(st, K_RHO, " for model = standard-solid") &&
           require(st, K_TAU, " for model = standard-solid") &&
           scalar_number(st, K_RHO, RANGE_UNIT_OPEN, &v->rho) &&
           scalar_number(st, K_TAU, RANGE_POSITIVE, &v->tau);
  }
  if (!forbid(st, K_RHO, K_MODEL) || !require(st, K_G, " for model = prony") ||
      !require(st, K_TAU, " for model = prony") ||
      !number_list(st, K_G, RANGE_NONNEGATIVE, &v->g) ||
      !number_list(st, K_TAU, RANGE_POSITIVE, &v->taus))
    return 0;
  if (v->g.n != v->taus.n) {
    fail(st, SETAE_ERR_INVALID, st->raw[K_TAU].line,
         "[material] tau: expected %zu values (as many as g), got %zu", v->g.n, v->taus.n);
    return 0;
  }
  return 1;
}

/* [foundation]: type = winkler (k_inf > 0) | fibrillar (E_inf > 0 and either the pillar
 * geometry nu in [0, 0.5], b > 0, l > 0, spacing > 2b, lattice = square | hexagonal and the
 * optional lambda_s > 0, or c0bar > 0 instead of the geometry). */
static int read_foundation(load_state *st, scene_values *v) {
  static const char *const types[] = {"winkler", "fibrillar"};
  static const char *const lattices[] = {"square", "hexagonal"};
  static const int fib_keys[] = {K_E_INF, K_NU,      K_B,        K_L,
                                 K_SPACING, K_LATTICE, K_LAMBDA_S, K_C0BAR};
  static const int geom_keys[] = {K_NU, K_B, K_L, K_SPACING, K_LATTICE, K_LAMBDA_S};
  const size_t n_geom = sizeof geom_keys / sizeof geom_keys[0];
  if (!section_present(st, SEC_FOUNDATION) || !require(st, K_FTYPE, "")) return 0;
  int t = choice(st, K_FTYPE, types, 2, "'winkler' or 'fibrillar'");
  if (t < 0) return 0;
  if (t == 0)
    return forbid_any(st, fib_keys, sizeof fib_keys / sizeof fib_keys[0], K_FTYPE) &&
           require(st, K_K_INF, "") && scalar_number(st, K_K_INF, RANGE_POSITIVE, &v->k_inf);

  v->fibrillar = 1;
  if (!forbid(st, K_K_INF, K_FTYPE)) return 0;
  /* c0bar and the geometry exclude each other: whichever comes second is the one in error */
  int g = first_present(st, geom_keys, n_geom);
  int c0line = st->raw[K_C0BAR].line;
  if (c0line && g >= 0) {
    if (st->raw[g].line < c0line)
      fail(st, SETAE_ERR_PARSE, c0line,
           "[foundation] c0bar: key not used when the pillar geometry is given (%s on line %d)",
           key_desc[g].name, st->raw[g].line);
    else
      fail(st, SETAE_ERR_PARSE, st->raw[g].line,
           "[foundation] %s: key not used when c0bar is given (line %d)", key_desc[g].name,
           c0line);
    return 0;
  }
  if (!require(st, K_E_INF, " for type = fibrillar")) return 0;
  if (c0line) {
    v->from_c0bar = 1;
    return scalar_number(st, K_E_INF, RANGE_POSITIVE, &v->fib.E_inf) &&
           scalar_number(st, K_C0BAR, RANGE_POSITIVE, &v->c0bar);
  }
  const char *when = " for type = fibrillar (unless c0bar is given)";
  if (!require(st, K_NU, when) || !require(st, K_B, when) || !require(st, K_L, when) ||
      !require(st, K_SPACING, when) || !require(st, K_LATTICE, when) ||
      !scalar_number(st, K_E_INF, RANGE_POSITIVE, &v->fib.E_inf) ||
      !scalar_number(st, K_NU, RANGE_POISSON, &v->fib.nu) ||
      !scalar_number(st, K_B, RANGE_POSITIVE, &v->fib.b) ||
      !scalar_number(st, K_L, RANGE_POSITIVE, &v->fib.l) ||
      !scalar_number(st, K_SPACING, RANGE_POSITIVE, &v->fib.spacing))
    return 0;
  if (!(v->fib.spacing > 2 * v->fib.b)) {
    fail(st, SETAE_ERR_INVALID, st->raw[K_SPACING].line,
         "[foundation] spacing: expected a number > 2b = %.15g (pillars of radius b = %s must "
         "not overlap), got '%s'",
         2 * v->fib.b, st->raw[K_B].seg[0].text, st->raw[K_SPACING].seg[0].text);
    return 0;
  }
  int lat = choice(st, K_LATTICE, lattices, 2, "'square' or 'hexagonal'");
  if (lat < 0) return 0;
  v->fib.lattice = lat == 0 ? SETAE_LATTICE_SQUARE : SETAE_LATTICE_HEXAGONAL;
  v->fib.lambda_s = NAN;
  return !st->raw[K_LAMBDA_S].line ||
         scalar_number(st, K_LAMBDA_S, RANGE_POSITIVE, &v->fib.lambda_s);
}

/* [punch]: shape = sphere, R > 0. */
static int read_punch(load_state *st, scene_values *v) {
  static const char *const shapes[] = {"sphere"};
  return section_present(st, SEC_PUNCH) && require(st, K_SHAPE, "") &&
         choice(st, K_SHAPE, shapes, 1, "'sphere'") >= 0 && require(st, K_R, "") &&
         scalar_number(st, K_R, RANGE_POSITIVE, &v->R);
}

/* points = t:delta, ... (t:Q under force control): at least 2 pairs, t_0 = 0, t strictly
 * increasing; a force table starts at Q >= 0. */
static int read_points(load_state *st, scene_values *v) {
  const char *pair = v->force ? "t:Q" : "t:delta";
  list_iter it = {&st->raw[K_POINTS], 0, NULL};
  char item[256];
  int line = 0;
  while (list_next(&it, item, sizeof item, &line)) {
    char *colon = strchr(item, ':');
    double t = 0, d = 0;
    num_status a = NUM_MALFORMED, b = NUM_MALFORMED;
    if (colon) {
      *colon = '\0';
      a = parse_number(item, &t);
      b = parse_number(colon + 1, &d);
      *colon = ':';
    }
    if (a != NUM_OK || b != NUM_OK) {
      int nonfinite = (a == NUM_NONFINITE && b != NUM_MALFORMED) ||
                      (b == NUM_NONFINITE && a != NUM_MALFORMED);
      fail(st, SETAE_ERR_PARSE, line, "[protocol] points: expected a pair %s of %snumbers, got '%s'",
           pair, nonfinite ? "finite " : "", item);
      return 0;
    }
    if (v->pt.n == 0 && t != 0) {
      fail(st, SETAE_ERR_INVALID, line,
           "[protocol] points: expected the first time to be 0, got '%s'", item);
      return 0;
    }
    if (v->pt.n == 0 && v->force && d < 0) {
      fail(st, SETAE_ERR_INVALID, line,
           "[protocol] points: expected a force table that starts at Q >= 0, got '%s'", item);
      return 0;
    }
    if (v->pt.n > 0 && !(t > v->pt.v[v->pt.n - 1])) {
      fail(st, SETAE_ERR_INVALID, line,
           "[protocol] points: expected times strictly increasing (after t = %.17g), got '%s'",
           v->pt.v[v->pt.n - 1], item);
      return 0;
    }
    if (!dvec_push(st, &v->pt, t) || !dvec_push(st, &v->pd, d)) return 0;
  }
  if (v->pt.n < 2) {
    fail(st, SETAE_ERR_INVALID, st->raw[K_POINTS].line,
         "[protocol] points: expected at least 2 pairs %s, got %zu", pair, v->pt.n);
    return 0;
  }
  return 1;
}

/* [protocol]: type = step-hold-retract (delta_max, or Q_max under force control, t_hold, V > 0)
 * | table (points); control = displacement (default) | force. */
static int read_protocol(load_state *st, scene_values *v) {
  static const char *const types[] = {"step-hold-retract", "table"};
  static const char *const controls[] = {"displacement", "force"};
  static const int shr_keys[] = {K_DELTA_MAX, K_Q_MAX, K_T_HOLD, K_V};
  if (!section_present(st, SEC_PROTOCOL) || !require(st, K_PTYPE, "")) return 0;
  int t = choice(st, K_PTYPE, types, 2, "'step-hold-retract' or 'table'");
  if (t < 0) return 0;
  v->table = t == 1;
  if (st->raw[K_CONTROL].line) {
    int c = choice(st, K_CONTROL, controls, 2, "'displacement' or 'force'");
    if (c < 0) return 0;
    v->force = c == 1;
  }
  if (v->table)
    return forbid_any(st, shr_keys, sizeof shr_keys / sizeof shr_keys[0], K_PTYPE) &&
           require(st, K_POINTS, " for type = table") && read_points(st, v);
  if (!forbid(st, K_POINTS, K_PTYPE)) return 0;
  int k_max = v->force ? K_Q_MAX : K_DELTA_MAX;
  int k_other = v->force ? K_DELTA_MAX : K_Q_MAX;
  if (st->raw[k_other].line) {
    if (st->raw[K_CONTROL].line) return forbid(st, k_other, K_CONTROL);
    fail(st, SETAE_ERR_PARSE, st->raw[k_other].line,
         "[protocol] %s: key not used by control = displacement (the default; Q_max needs "
         "control = force)",
         key_desc[k_other].name);
    return 0;
  }
  const char *when = v->force ? " for type = step-hold-retract with control = force"
                              : " for type = step-hold-retract";
  return require(st, k_max, when) && require(st, K_T_HOLD, when) && require(st, K_V, when) &&
         scalar_number(st, k_max, RANGE_POSITIVE, &v->v_max) &&
         scalar_number(st, K_T_HOLD, RANGE_POSITIVE, &v->t_hold) &&
         scalar_number(st, K_V, RANGE_POSITIVE, &v->V);
}

/* [adhesion]: law = none | slp (dl_max >= 0) | pc (p_c > 0) | schapery (p_c > 0, or Gc > 0,
 * b > 0 and chi > 0 [length^2] instead of p_c; the Gc form needs the fibrillar foundation). */
static int read_adhesion(load_state *st, scene_values *v) {
  static const char *const laws[] = {"none", "slp", "pc", "schapery"};
  static const setae_adhesion_law law_ids[] = {SETAE_ADHESION_NONE, SETAE_ADHESION_SLP,
                                               SETAE_ADHESION_PC, SETAE_ADHESION_SCHAPERY};
  static const int all_keys[] = {K_DL_MAX, K_P_C, K_GC, K_B_ADH, K_CHI};
  static const int pc_keys[] = {K_DL_MAX, K_GC, K_B_ADH, K_CHI}; /* not used by law = pc */
  static const int gc_keys[] = {K_GC, K_B_ADH, K_CHI};
  const size_t n_gc = sizeof gc_keys / sizeof gc_keys[0];
  if (!section_present(st, SEC_ADHESION) || !require(st, K_LAW, "")) return 0;
  int l = choice(st, K_LAW, laws, 4, "'none', 'slp', 'pc' or 'schapery'");
  if (l < 0) return 0;
  v->law = law_ids[l];
  switch (v->law) {
  case SETAE_ADHESION_NONE:
    return forbid_any(st, all_keys, sizeof all_keys / sizeof all_keys[0], K_LAW);
  case SETAE_ADHESION_SLP:
    return forbid_any(st, all_keys + 1, sizeof all_keys / sizeof all_keys[0] - 1, K_LAW) &&
           require(st, K_DL_MAX, " for law = slp") &&
           scalar_number(st, K_DL_MAX, RANGE_NONNEGATIVE, &v->dl_max);
  case SETAE_ADHESION_PC:
    return forbid_any(st, pc_keys, sizeof pc_keys / sizeof pc_keys[0], K_LAW) &&
           require(st, K_P_C, " for law = pc") &&
           scalar_number(st, K_P_C, RANGE_POSITIVE, &v->p_c);
  case SETAE_ADHESION_SCHAPERY: break;
  }
  if (!forbid(st, K_DL_MAX, K_LAW)) return 0;
  /* p_c and Gc, b, chi exclude each other: whichever comes second is the one in error */
  int g = first_present(st, gc_keys, n_gc);
  int pcline = st->raw[K_P_C].line;
  if (pcline && g >= 0) {
    if (st->raw[g].line < pcline)
      fail(st, SETAE_ERR_PARSE, pcline,
           "[adhesion] p_c: key not used when Gc, b or chi is given (%s on line %d)",
           key_desc[g].name, st->raw[g].line);
    else /* g is the earliest of Gc, b, chi, and all of them come after p_c */
      fail(st, SETAE_ERR_PARSE, st->raw[g].line,
           "[adhesion] %s: key not used when p_c is given (line %d)", key_desc[g].name, pcline);
    return 0;
  }
  if (pcline) return scalar_number(st, K_P_C, RANGE_POSITIVE, &v->p_c);
  if (g < 0) {
    fail(st, SETAE_ERR_PARSE, st->section_line[SEC_ADHESION],
         "[adhesion] p_c: missing required key for law = schapery (or Gc, b and chi)");
    return 0;
  }
  const char *when = " for law = schapery (unless p_c is given)";
  if (!require(st, K_GC, when) || !require(st, K_B_ADH, when) || !require(st, K_CHI, when))
    return 0;
  if (!v->fibrillar) {
    const char *text = scalar_text(st, K_GC);
    if (!text) return 0;
    fail(st, SETAE_ERR_PARSE, st->raw[K_GC].line,
         "[adhesion] Gc: expected p_c with a Winkler foundation (Gc, b and chi need E_inf: use "
         "type = fibrillar), got '%s'",
         text);
    return 0;
  }
  v->gc_form = 1;
  return scalar_number(st, K_GC, RANGE_POSITIVE, &v->Gc) &&
         scalar_number(st, K_B_ADH, RANGE_POSITIVE, &v->b_adh) &&
         scalar_number(st, K_CHI, RANGE_POSITIVE, &v->chi);
}

/* [output]: n integer >= 2; t_stop > 0 optional (NaN when absent). */
static int read_output(load_state *st, scene_values *v) {
  const double n_max = 9007199254740992.0; /* 2^53: every integer up to here is exact */
  if (!section_present(st, SEC_OUTPUT) || !require(st, K_N, "")) return 0;
  const char *text = scalar_text(st, K_N);
  if (!text) return 0;
  double n = 0;
  num_status ns = parse_number(text, &n);
  if (ns != NUM_OK || !(n >= 2 && n <= n_max && n == floor(n))) {
    fail(st, ns == NUM_OK ? SETAE_ERR_INVALID : SETAE_ERR_PARSE, st->raw[K_N].line,
         "[output] n: expected an integer >= 2, got '%s'", text);
    return 0;
  }
  v->n = (size_t)n;
  v->t_stop = NAN;
  return !st->raw[K_T_STOP].line || scalar_number(st, K_T_STOP, RANGE_POSITIVE, &v->t_stop);
}

/* [solver] (optional): rtol in [1e-14, 1e-2]. */
static int read_solver(load_state *st, scene_values *v) {
  if (!section_present(st, SEC_SOLVER) || !st->raw[K_RTOL].line) return 1;
  v->has_rtol = 1;
  return scalar_number(st, K_RTOL, RANGE_RTOL, &v->rtol);
}

/* ---- building the scene ------------------------------------------------------------------- */

/* Reports a setter's failure status rc at the line of key k. Returns 0 if rc failed. */
static int setter_ok(load_state *st, int rc, int k, const char *what) {
  if (rc == SETAE_OK) return 1;
  fail(st, rc, st->raw[k].line, "[%s] %s: %s: %s", section_desc[key_desc[k].section].name,
       key_desc[k].name, what, setae_strerror(rc));
  return 0;
}

/* Builds the scene from validated values through the public setters and checks it. On failure
 * records the status and frees everything; on success *out owns the scene. */
static void build(load_state *st, const scene_values *v, setae_scene **out) {
  setae_scene *scene = NULL;
  setae_material *m = NULL;
  setae_protocol *p = NULL;
  int rc = setae_scene_create(&scene);
  if (rc != SETAE_OK) {
    fail(st, rc, 0, "cannot create the scene: %s", setae_strerror(rc));
    return;
  }
  rc = v->prony ? setae_material_create_prony(v->g.n, v->g.v, v->taus.v, &m)
                : setae_material_create_standard_solid(v->rho, v->tau, &m);
  int ok = setter_ok(st, rc, K_MODEL, "cannot create the material");
  ok = ok && setter_ok(st, setae_scene_set_material(scene, m), K_MODEL, "cannot set the material");
  if (ok && !v->fibrillar)
    ok = setter_ok(st, setae_scene_set_winkler(scene, v->k_inf), K_K_INF, "rejected");
  else if (ok && v->from_c0bar)
    ok = setter_ok(st, setae_scene_set_fibrillar_c0bar(scene, v->fib.E_inf, v->c0bar), K_C0BAR,
                   "rejected");
  else if (ok)
    ok = setter_ok(st, setae_scene_set_fibrillar(scene, &v->fib), K_E_INF, "rejected");
  if (ok && v->fibrillar) {
    /* valid inputs can still over- or underflow: 1e300 / 1e-300, b^2 = 0, ... */
    double k = setae_scene_k_inf(scene);
    if (!(isfinite(k) && k > 0)) {
      fail(st, SETAE_ERR_INVALID, st->raw[K_E_INF].line,
           "[foundation] E_inf: expected values that give a finite stiffness k_inf = E_inf/c0bar "
           "> 0, got k_inf = %g",
           k);
      ok = 0;
    }
  }
  ok = ok && setter_ok(st, setae_scene_set_sphere(scene, v->R), K_R, "rejected");
  if (ok) {
    setae_control control = v->force ? SETAE_CONTROL_FORCE : SETAE_CONTROL_DISPLACEMENT;
    rc = v->table ? setae_protocol_create_table(control, v->pt.n, v->pt.v, v->pd.v, &p)
                  : setae_protocol_create_step_hold_retract(control, v->v_max, v->t_hold, v->V,
                                                            &p);
    ok = setter_ok(st, rc, K_PTYPE, "cannot create the protocol");
  }
  ok = ok && setter_ok(st, setae_scene_set_protocol(scene, p), K_PTYPE, "cannot set the protocol");
  if (ok) {
    switch (v->law) {
    case SETAE_ADHESION_NONE:
      ok = setter_ok(st, setae_scene_set_adhesion_none(scene), K_LAW, "rejected");
      break;
    case SETAE_ADHESION_SLP:
      ok = setter_ok(st, setae_scene_set_adhesion_slp(scene, v->dl_max), K_DL_MAX, "rejected");
      break;
    case SETAE_ADHESION_PC:
      ok = setter_ok(st, setae_scene_set_adhesion_pc(scene, v->p_c), K_P_C, "rejected");
      break;
    case SETAE_ADHESION_SCHAPERY:
      if (!v->gc_form) {
        ok = setter_ok(st, setae_scene_set_adhesion_schapery(scene, v->p_c), K_P_C, "rejected");
        break;
      }
      rc = setae_scene_set_adhesion_schapery_gc(scene, v->Gc, v->b_adh, v->chi);
      if (rc == SETAE_ERR_INVALID) {
        /* valid inputs can still over- or underflow: 1e300 * 1e300, 1e-300 / 1e300, ... */
        fail(st, rc, st->raw[K_GC].line,
             "[adhesion] Gc: expected values that give a finite critical pressure "
             "p_c = sqrt(b E_inf Gc / chi) > 0, got Gc = %s, b = %s, chi = %s",
             st->raw[K_GC].seg[0].text, st->raw[K_B_ADH].seg[0].text,
             st->raw[K_CHI].seg[0].text);
        ok = 0;
      } else {
        ok = setter_ok(st, rc, K_GC, "rejected");
      }
      break;
    }
  }
  ok = ok && setter_ok(st, setae_scene_set_output(scene, v->n, v->t_stop), K_N, "rejected");
  if (ok && v->has_rtol)
    ok = setter_ok(st, setae_scene_set_rtol(scene, v->rtol), K_RTOL, "rejected");
  if (ok) {
    char msg[512] = "";
    rc = setae_scene_check(scene, msg, sizeof msg);
    const char *why = msg[0] ? msg : setae_strerror(rc);
    if (rc == SETAE_ERR_UNSUPPORTED && v->force && v->table && v->law != SETAE_ADHESION_NONE)
      /* the only combination check rejects for the law: adhesive force-controlled unloading */
      fail(st, rc, st->raw[K_LAW].line,
           "[adhesion] law: expected law = none with a force table that unloads (%s), got '%s'",
           why, st->raw[K_LAW].seg[0].text);
    else if (rc != SETAE_OK)
      fail(st, rc, 0, "scene: %s", why);
    ok = rc == SETAE_OK;
  }
  setae_material_free(&m);
  setae_protocol_free(&p);
  if (ok)
    *out = scene;
  else
    setae_scene_free(&scene);
}

/* ---- entry point -------------------------------------------------------------------------- */

/* Reads the file into st (raw values with their lines). 0 on success. */
static int parse_file(load_state *st, const char *path, char *err, size_t errlen) {
  memset(st, 0, sizeof *st);
  st->path = path;
  st->err = err;
  st->errlen = errlen;
  st->status = SETAE_OK;
  st->section = -1;
  st->last_key = -1;
  st->f = fopen(path, "r");
  if (!st->f) {
    fail(st, SETAE_ERR_IO, -1, "cannot open: %s", strerror(errno));
    return st->status;
  }
  int rc = ini_parse_stream(reader, st, handler, st);
  fclose(st->f);
  if (st->status == SETAE_OK && rc == -2) fail(st, SETAE_ERR_NOMEM, -1, "out of memory");
  if (st->status == SETAE_OK && rc != 0)
    fail(st, SETAE_ERR_PARSE, rc, "malformed line (rejected by the INI parser)");
  return st->status;
}

/* Frees what parse_file and the readers allocated; makes err one line. */
static void finish(load_state *st, scene_values *v, char *err) {
  for (int k = 0; k < K_COUNT; k++) {
    for (size_t i = 0; i < st->raw[k].nseg; i++) free(st->raw[k].seg[i].text);
    free(st->raw[k].seg);
  }
  free(v->g.v);
  free(v->taus.v);
  free(v->pt.v);
  free(v->pd.v);
  if (st->status != SETAE_OK && err) /* exactly one line, whatever the path or values held */
    for (char *c = err; *c; c++)
      if (*c == '\n' || *c == '\r') *c = '?';
}

int setae_scene_load(const char *path, setae_scene **out, char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (out) *out = NULL;
  if (!path || !out) {
    if (err && errlen) snprintf(err, errlen, "setae_scene_load: path and out must not be NULL");
    return SETAE_ERR_INVALID;
  }
  load_state st;
  scene_values v;
  memset(&v, 0, sizeof v);
  if (parse_file(&st, path, err, errlen) == SETAE_OK && read_material(&st, &v) &&
      read_foundation(&st, &v) && read_punch(&st, &v) && read_protocol(&st, &v) &&
      read_adhesion(&st, &v) && read_output(&st, &v) && read_solver(&st, &v))
    build(&st, &v, out);
  finish(&st, &v, err);
  return st.status;
}

int setae_material_load(const char *path, setae_material **out, char *err, size_t errlen) {
  if (err && errlen) err[0] = '\0';
  if (out) *out = NULL;
  if (!path || !out) {
    if (err && errlen) snprintf(err, errlen, "setae_material_load: path and out must not be NULL");
    return SETAE_ERR_INVALID;
  }
  load_state st;
  scene_values v;
  memset(&v, 0, sizeof v);
  if (parse_file(&st, path, err, errlen) == SETAE_OK && read_material(&st, &v)) {
    int rc = v.prony ? setae_material_create_prony(v.g.n, v.g.v, v.taus.v, out)
                     : setae_material_create_standard_solid(v.rho, v.tau, out);
    setter_ok(&st, rc, K_MODEL, "cannot create the material");
  }
  finish(&st, &v, err);
  if (st.status != SETAE_OK) setae_material_free(out);
  return st.status;
}
